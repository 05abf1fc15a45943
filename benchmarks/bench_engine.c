/* benchmarks/bench_engine.c — engine step cost (us/step) of a 3-body robot:
 * shell, inner mass on a slider (spring + square-wave force), tip on a hinge
 * with a rate-limited position controller; with and without the stick rows
 * (3 linear + 3 angular) on the shell; dWorldStep vs QuickStep, side by side
 * in one run. Median of several repeats. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"


typedef struct {
  bw_engine *e;
  bw_engine_body shell, inner, tip;
  bw_engine_joint slider, hinge;
} robot3;

static int build(robot3 *r, bw_engine_stepper stepper, int iters, int stick) {
  char err[256];
  bw_engine_def d = bw_engine_default();
  d.dt_s = 1e-4;
  d.stepper = stepper;
  d.quickstep_iters = iters;
  d.quickstep_seed = 1;
  r->e = bw_engine_create(&d, err, sizeof err);
  if (!r->e) return fprintf(stderr, "bench_engine: %s\n", err), 1;
  const double qy[4] = {sqrt(0.5), 0, sqrt(0.5), 0}; /* cylinders' local z along world x */
  bw_engine_body_def b = bw_engine_body_default();
  memcpy(b.quat, qy, sizeof qy);
  b.name = "shell";
  bw_engine_mass_cylinder(0.164, 0.016, 0.2, 2, &b.mass);
  int bad = bw_engine_body_create(r->e, &b, &r->shell, err, sizeof err) != BW_OK;
  b.name = "inner";
  bw_engine_mass_cylinder(0.3, 0.01, 0.05, 2, &b.mass);
  b.pos_m[0] = 0.01;
  bad |= bw_engine_body_create(r->e, &b, &r->inner, err, sizeof err) != BW_OK;
  b.name = "tip";
  bw_engine_mass_cylinder(0.02, 0.016, 0.03, 2, &b.mass);
  b.pos_m[0] = 0.115;
  bad |= bw_engine_body_create(r->e, &b, &r->tip, err, sizeof err) != BW_OK;
  const double ax[3] = {1, 0, 0}, anchor[3] = {0.1, 0, 0};
  bad |= bw_engine_slider_create(r->e, r->shell, r->inner, ax, &r->slider, err, sizeof err) != BW_OK;
  bad |= bw_engine_hinge_create(r->e, r->tip, r->shell, anchor, ax, &r->hinge, err, sizeof err) != BW_OK;
  if (stick) {
    bw_engine_stick s;
    bad |= bw_engine_stick_create(r->e, r->shell, &s, err, sizeof err) != BW_OK;
    bw_engine_stick_bounds bd;
    memset(&bd, 0, sizeof bd);
    bd.nlin = bd.nang = 3;
    for (int i = 0; i < 3; ++i) {
      bd.lin_axis[i][i] = bd.ang_axis[i][i] = 1;
      bd.lin_fwd_n[i] = bd.lin_back_n[i] = i == 0 ? 1.0 : 10.0;
      bd.ang_fwd_nm[i] = bd.ang_back_nm[i] = 1.0;
    }
    bd.lin_back_n[0] = 0.6;
    if (!bad) bad |= bw_engine_stick_set(r->e, s, &bd, err, sizeof err) != BW_OK;
  }
  if (bad) fprintf(stderr, "bench_engine: %s\n", err);
  return bad;
}

/* one step of the robot's actuators, then the engine step */
static int step(robot3 *r) {
  char err[256];
  double t = bw_engine_time(r->e), x, ang;
  bw_engine_slider_position(r->e, r->slider, &x, NULL);
  double f = (fmod(t * 5.0, 1.0) < 0.5 ? 2.0 : 0.0) - 100.0 * x;
  bw_engine_slider_add_force(r->e, r->slider, f);
  bw_engine_hinge_angle(r->e, r->hinge, &ang, NULL);
  double v = fmax(-5.0, fmin(5.0, 50.0 * remainder(remainder(2.0 * t, 2 * BW_PI) - ang, 2 * BW_PI)));
  bw_engine_hinge_motor(r->e, r->hinge, v, 0.05);
  if (bw_engine_step(r->e, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_engine: %s\n", err);
    return 1;
  }
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  int quick = bw_bench_quick(argc, argv);
  int nsteps = quick ? 2000 : 20000, reps = quick ? 3 : 7;
  char err[256];
  if (bw_engine_init(err, sizeof err) != BW_OK) return fprintf(stderr, "%s\n", err), 1;
  struct {
    const char *name;
    bw_engine_stepper stepper;
    int iters, stick;
  } cases[] = {
      {"worldstep", BW_ENGINE_WORLDSTEP, 0, 0},
      {"worldstep+stick", BW_ENGINE_WORLDSTEP, 0, 1},
      {"quickstep20", BW_ENGINE_QUICKSTEP, 20, 0},
      {"quickstep20+stick", BW_ENGINE_QUICKSTEP, 20, 1},
  };
  enum { NC = sizeof cases / sizeof cases[0] };
  double med[NC];
  double *t = malloc(sizeof(double) * (size_t)reps * NC);
  if (!t) return 1;
  /* interleave the cases within each repeat so machine load hits all alike */
  for (int rep = 0; rep < reps; ++rep)
    for (int c = 0; c < NC; ++c) {
      robot3 r;
      if (build(&r, cases[c].stepper, cases[c].iters, cases[c].stick)) return 1;
      for (int i = 0; i < 200; ++i) /* warm ODE's step memory */
        if (step(&r)) return 1;
      double t0 = bw_bench_now();
      for (int i = 0; i < nsteps; ++i)
        if (step(&r)) return 1;
      t[c * reps + rep] = (bw_bench_now() - t0) / nsteps * 1e6;
      bw_engine_destroy(r.e);
    }
  for (int c = 0; c < NC; ++c) {
    qsort(t + c * reps, (size_t)reps, sizeof(double), cmp_double);
    med[c] = t[c * reps + reps / 2];
    bw_bench_record(&b, "engine_step", cases[c].name, med[c], "us/step", reps,
                    "3 bodies, slider + hinge, median");
  }
  bw_bench_record(&b, "engine_step", "ratio stick/no-stick (worldstep)", med[1] / med[0], "x", reps, "");
  bw_bench_record(&b, "engine_step", "ratio quickstep/worldstep", med[2] / med[0], "x", reps, "");
  bw_bench_record(&b, "engine_step", "ratio quickstep/worldstep +stick", med[3] / med[1], "x", reps, "");
  free(t);
  bw_engine_shutdown();
  bw_bench_close(&b);
  return 0;
}
