/* benchmarks/bench_robot.c — the robot built in the engine (robot/include/assembly.h):
 *   1. step cost of the 3-body robot (shell, inner mass on its slider, tip on
 *      its hinge; solenoid at 10 Hz, tip spinning), us per robot step, with the
 *      inner friction as the slider's motor row in the LCP (bw_robot_step) and
 *      without inner friction (mu1 = 0, a plain bw_engine_step), each without
 *      and with the shell's stick rows (3 linear + 3 angular, the axial bound
 *      low enough that the shell sticks and slips);
 *   2. 1-D check mode against the reduced model's exact event-driven
 *      integrator: wall time per simulated 10 Hz cycle, and their ratio.
 * All side by side in one run; median of several repeats. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "robot.h"

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}
static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* seconds for nstep steps of a 3D robot: stick = hold the shell with stick
 * rows; plain = no inner friction and bw_engine_step instead of bw_robot_step */
static double time_3d(int stick, int plain, long nstep) {
  char err[256];
  bw_engine_def ed = bw_engine_default();
  ed.dt_s = 1e-4;
  bw_engine *e = bw_engine_create(&ed, err, sizeof err);
  bw_robot_def d = bw_robot_default();
  if (plain) d.inner_friction = 0.0; /* no motor row on the slider */
  d.roll.mode = BW_NEEDLE_ROLL_SPIN;
  d.roll.spin_rate_rad_s = BW_PI;
  bw_robot *r = NULL;
  if (!e || bw_robot_build(e, &d, &r, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_robot: %s\n", err);
    exit(1);
  }
  if (stick) {
    bw_engine_stick_bounds b;
    memset(&b, 0, sizeof b);
    b.nlin = b.nang = 3;
    for (int i = 0; i < 3; ++i) {
      b.lin_axis[i][i] = b.ang_axis[i][i] = 1.0;
      b.lin_fwd_n[i] = b.lin_back_n[i] = i == 0 ? 1.0 : 10.0;
      b.ang_fwd_nm[i] = b.ang_back_nm[i] = 1.0;
    }
    bw_robot_set_stick(r, &b, err, sizeof err);
  } else {
    bw_robot_stick_enable(r, 0);
  }
  double t0 = bw_bench_now();
  for (long i = 0; i < nstep; ++i) {
    bw_status st = bw_robot_pre_step(r, err, sizeof err);
    if (st == BW_OK)
      st = plain ? bw_engine_step(e, err, sizeof err) : bw_robot_step(r, err, sizeof err);
    if (st != BW_OK) {
      fprintf(stderr, "bench_robot: %s\n", err);
      exit(1);
    }
  }
  double t = bw_bench_now() - t0;
  bw_robot_free(r);
  bw_engine_destroy(e);
  return t;
}

/* seconds for `cycles` cycles of the 1-D check mode at step dt */
static double time_check(double dt, int cycles, double *disp) {
  char err[256];
  bw_engine_def ed = bw_engine_default();
  ed.dt_s = dt;
  bw_engine *e = bw_engine_create(&ed, err, sizeof err);
  bw_robot_def d = bw_robot_default();
  d.check_1d = 1;
  bw_robot *r = NULL;
  if (!e || bw_robot_build(e, &d, &r, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_robot: %s\n", err);
    exit(1);
  }
  long n = lround(cycles / d.solenoid.freq_hz / dt);
  double t0 = bw_bench_now();
  if (bw_robot_advance(r, n, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_robot: %s\n", err);
    exit(1);
  }
  double t = bw_bench_now() - t0;
  bw_robot_snapshot s;
  bw_robot_get_snapshot(r, &s);
  *disp = s.s1_m;
  bw_robot_free(r);
  bw_engine_destroy(e);
  return t;
}

static double time_reduced(int cycles, int reps, double *disp) {
  char err[256];
  bw_thrust_def td = bw_thrust_default();
  bw_robot_def d = bw_robot_default();
  td.drag_fwd_n = d.check_fwd_n;
  td.drag_back_n = d.check_back_n;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = cycles;
  bw_thrust_summary sm;
  double t0 = bw_bench_now();
  for (int k = 0; k < reps; ++k)
    if (bw_thrust_run(&td, &o, &sm, err, sizeof err) != BW_OK) {
      fprintf(stderr, "bench_robot: %s\n", err);
      exit(1);
    }
  *disp = sm.net_displacement_m;
  return (bw_bench_now() - t0) / reps;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  const int reps = quick ? 1 : 5;
  const long nstep = quick ? 2000 : 20000;
  char err[256];
  if (bw_engine_init(err, sizeof err) != BW_OK) return fprintf(stderr, "%s\n", err), 1;

  /* 1. step cost */
  const char *names[4] = {"robot_step_free", "robot_step_stick", "engine_step_free",
                          "engine_step_stick"};
  double us[4];
  for (int c = 0; c < 4; ++c) {
    double v[5];
    for (int k = 0; k < reps; ++k) v[k] = time_3d(c % 2, c >= 2, nstep) / nstep * 1e6;
    us[c] = median(v, reps);
    bw_bench_record(&b, names[c], "wall time per step", us[c], "us", reps,
                    c < 2 ? "bw_robot_step: inner friction as the slider's motor row (one LCP)"
                          : "bw_engine_step, mu1 = 0: no inner friction");
  }
  bw_bench_record(&b, "robot_stick_vs_free", "ratio of step cost", us[1] / us[0], "x", reps,
                  "stick rows 3 lin + 3 ang on the shell");
  bw_bench_record(&b, "robot_vs_engine_step", "ratio of step cost (free)", us[0] / us[2], "x",
                  reps, "cost of the inner friction solve");

  /* 2. 1-D check mode vs the exact reduced model, per simulated cycle */
  const int cycles = quick ? 2 : 20;
  double dref, d1, d2, v[5];
  for (int k = 0; k < reps; ++k) v[k] = time_reduced(cycles, quick ? 10 : 100, &dref) / cycles;
  double tred = median(v, reps);
  for (int k = 0; k < reps; ++k) v[k] = time_check(2e-5, cycles, &d1) / cycles;
  double tchk = median(v, reps);
  for (int k = 0; k < reps; ++k) v[k] = time_check(1e-4, cycles, &d2) / cycles;
  double tchk4 = median(v, reps);
  char note[160];
  bw_bench_record(&b, "reduced_exact", "wall time per cycle", tred * 1e6, "us", reps,
                  "bw_thrust_run, Table II, 10 Hz");
  snprintf(note, sizeof note, "dt 2e-5 s (needed for 1 %%); net %+.4g mm vs exact %+.4g mm",
           d1 * 1e3, dref * 1e3);
  bw_bench_record(&b, "check1d_dt2e-5", "wall time per cycle", tchk * 1e6, "us", reps, note);
  snprintf(note, sizeof note, "dt 1e-4 s; net %+.4g mm vs exact %+.4g mm", d2 * 1e3, dref * 1e3);
  bw_bench_record(&b, "check1d_dt1e-4", "wall time per cycle", tchk4 * 1e6, "us", reps, note);
  bw_bench_record(&b, "check1d_vs_reduced", "ratio of wall time per cycle (dt 2e-5)",
                  tchk / tred, "x", reps, "3D engine in 1-D check mode / exact integrator");
  bw_engine_shutdown();
  bw_bench_close(&b);
  return 0;
}
