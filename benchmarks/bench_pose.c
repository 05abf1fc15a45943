/* benchmarks/bench_pose.c — the pose-dependent reduced model
 * (reduced.kinematics = pose) against the co-simulation, unfitted, on the
 * S-curve robot (docs/reduced-models.md): the schedule 0:0, 10:90, 20:180
 * (30 s) and scaled to 0:0, 3:90, 6:180 (9 s), and a duty cycle by distance
 * (psi0 = 0, P = 20 mm, d = 0.5, a 20000 deg/s motor of 0.07 N m, 9 s), each
 * under the three weight modes. Per run: the largest nose error at equal
 * times over the nose's path length (what `burrow compare` reports), the same
 * at whole strokes only (t = k / actuator.freq_hz: the matched phase of a
 * stroke-averaged model) over the path of those samples, the shell's roll at
 * the end and its largest difference, the cells the model solved and the
 * wall times. One core.
 *
 *   bench_pose [--run scurve30|scurve9|spin9]... [--weight held|balance|bearing]...
 *              [--set section.key=value]... [--csv FILE] [--json FILE]
 *
 * --csv writes both models' samples of the last run selected (time, nose,
 * shell roll, pitch, depth of the axis centre, psi). --quick: the spin run
 * under bearing only, shortened to 4 s. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>

#include "cosim.h"
#include "scenario.h"
#include "spec_defs.h"

typedef struct {
  const char *name;
  const char *sets[6];
} run_def;

static const run_def runs[] = {
    {"scurve30", {"steering.schedule=0:0, 10:90, 20:180", "sim.duration_s=30", NULL}},
    {"scurve9", {"steering.schedule=0:0, 3:90, 6:180", "sim.duration_s=9", NULL}},
    {"spin9",
     {"steering.schedule=0:0", "steering.spin_period_m=0.02", "steering.spin_duty=0.5",
      "actuator.tip_rate_deg_s=20000", "actuator.tip_torque_nm=0.07", "sim.duration_s=9"}},
};
static const char *const weights[] = {"held", "balance", "bearing"};
enum { NRUN = 3, NW = 3, MAXSET = 32 };

static int set(bw_spec *s, const char *kv) {
  char err[1024];
  if (bw_scenario_set(s, kv, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s: %s\n", kv, err);
    return 1;
  }
  return 0;
}

/* the largest nose error at whole strokes (a's samples at t = k / f, b
 * interpolated linearly in time) and the length of a's nose path through
 * those samples */
static void stroke_error(const bw_traj *a, const bw_traj *b, double px, double f, double *emax,
                         double *len) {
  *emax = 0.0;
  *len = 0.0;
  double last[3];
  int have = 0, j = 0;
  const double tend = fmin(a->t[a->n - 1], b->t[b->n - 1]);
  for (int i = 0; i < a->n && a->t[i] <= tend + 1e-12; ++i) {
    double k = a->t[i] * f;
    if (fabs(k - floor(k + 0.5)) > 1e-6) continue;
    double pa[3], p0[3], p1[3], q[3];
    bw_traj_point(a, i, px, pa);
    while (j + 1 < b->n - 1 && b->t[j + 1] <= a->t[i]) ++j;
    double u = b->n > 1 && b->t[j + 1] > b->t[j] ? (a->t[i] - b->t[j]) / (b->t[j + 1] - b->t[j]) : 0.0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    bw_traj_point(b, j, px, p0);
    bw_traj_point(b, b->n > 1 ? j + 1 : j, px, p1);
    for (int c = 0; c < 3; ++c) q[c] = (1 - u) * p0[c] + u * p1[c];
    *emax = fmax(*emax, bw_dist3(pa, q));
    if (have) *len += bw_dist3(pa, last);
    for (int c = 0; c < 3; ++c) last[c] = pa[c];
    have = 1;
  }
}

/* the shell's roll of b at a's sample i (b's nearest earlier sample) */
static double roll_at(const bw_traj *b, double t) {
  int lo = 0, hi = b->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (b->t[mid] <= t) lo = mid;
    else hi = mid;
  }
  return b->rpy[3 * lo];
}

static void write_csv(const char *path, const bw_spec *s, const bw_traj *a, const bw_traj *b) {
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "%s: cannot write\n", path);
    return;
  }
  const double px = bw_spec_path_point_x(s), L = s->robot.length_m;
  fprintf(f, "model,t_s,nose_x_m,nose_y_m,nose_z_m,roll_deg,pitch_deg,depth_m,psi_deg\n");
  for (int m = 0; m < 2; ++m) {
    const bw_traj *t = m ? b : a;
    for (int i = 0; i < t->n; ++i) {
      double p[3], c[3];
      bw_traj_point(t, i, px, p);
      bw_traj_point(t, i, 0.5 * L, c);
      fprintf(f, "%s,%.6f,%.9g,%.9g,%.9g,%.6g,%.6g,%.9g,%.6g\n", m ? "reduced" : "cosim", t->t[i], p[0],
              p[1], p[2], t->rpy[3 * i] / BW_DEG, t->rpy[3 * i + 1] / BW_DEG,
              s->medium.surface_z_m - c[2], t->psi ? t->psi[i] / BW_DEG : 0.0);
    }
  }
  fclose(f);
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  int want_run[NRUN] = {0}, want_w[NW] = {0}, any_run = 0, any_w = 0, nset = 0;
  const char *extra[MAXSET], *csv = NULL;
  for (int i = 1; i + 1 < argc; ++i) {
    if (strcmp(argv[i], "--run") == 0) {
      for (int r = 0; r < NRUN; ++r)
        if (strcmp(argv[i + 1], runs[r].name) == 0) want_run[r] = any_run = 1;
    } else if (strcmp(argv[i], "--weight") == 0) {
      for (int w = 0; w < NW; ++w)
        if (strcmp(argv[i + 1], weights[w]) == 0) want_w[w] = any_w = 1;
    } else if (strcmp(argv[i], "--set") == 0 && nset < MAXSET) {
      extra[nset++] = argv[i + 1];
    } else if (strcmp(argv[i], "--csv") == 0) {
      csv = argv[i + 1];
    }
  }
  if (quick && !any_run && !any_w) want_run[2] = want_w[2] = any_run = any_w = 1;
  printf("%-9s %-8s %9s %9s %10s %10s %9s %9s %9s %6s %8s %8s %s\n", "run", "weight", "nose_mm",
         "err_%", "stroke_%", "stroke_mm", "roll_c", "roll_r", "droll", "cells", "cosim_s",
         "pose_s", "stopped");
  char path[512], err[2048];
  snprintf(path, sizeof path, "%s/scenarios/s_curve.ini", BW_SOURCE_DIR);
  for (int r = 0; r < NRUN; ++r) {
    if (any_run && !want_run[r]) continue;
    for (int w = 0; w < NW; ++w) {
      if (any_w && !want_w[w]) continue;
      static bw_spec s;
      bw_spec_default(&s);
      if (bw_scenario_load(path, &s, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      char kv[64];
      snprintf(kv, sizeof kv, "cosim.weight=%s", weights[w]);
      int bad = set(&s, kv) || set(&s, "reduced.kinematics=pose");
      for (int k = 0; k < 6 && runs[r].sets[k]; ++k) bad |= set(&s, runs[r].sets[k]);
      if (quick) bad |= set(&s, "sim.duration_s=4");
      for (int k = 0; k < nset; ++k) bad |= set(&s, extra[k]);
      if (bad || bw_spec_validate(&s, err, sizeof err) != BW_OK) {
        if (!bad) fprintf(stderr, "%s\n", err);
        return 2;
      }
      bw_traj tc, tr;
      bw_run_summary sc, sr;
      bw_cosim *c = NULL;
      double t0 = bw_bench_now();
      bw_status st = bw_spec_cosim_create(&s, &c, err, sizeof err);
      if (st == BW_OK) st = bw_cosim_run(c, &tc, &sc, NULL, err, sizeof err);
      bw_cosim_free(c);
      const double tcos = bw_bench_now() - t0;
      if (st != BW_OK) {
        fprintf(stderr, "%s %s: cosim: %s\n", runs[r].name, weights[w], err);
        return 1;
      }
      t0 = bw_bench_now();
      st = bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err);
      const double tpose = bw_bench_now() - t0;
      if (st != BW_OK) {
        fprintf(stderr, "%s %s: reduced: %s\n", runs[r].name, weights[w], err);
        return 1;
      }
      const double px = bw_spec_path_point_x(&s), plen = bw_traj_point_length(&tc, px);
      bw_path_diff d;
      if (bw_path_compare(&tc, &tr, px, NULL, NULL, &d, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      double es, ls;
      stroke_error(&tc, &tr, px, s.actuator.freq_hz, &es, &ls);
      double droll = 0.0;
      for (int i = 0; i < tc.n && tc.t[i] <= d.t_end_s + 1e-12; ++i) {
        double a = tc.rpy[3 * i] - roll_at(&tr, tc.t[i]);
        a -= 2.0 * BW_PI * floor(a / (2.0 * BW_PI) + 0.5);
        droll = fmax(droll, fabs(a));
      }
      const double rc = tc.rpy[3 * (tc.n - 1)] / BW_DEG, rr = tr.rpy[3 * (tr.n - 1)] / BW_DEG;
      char stopped[32];
      snprintf(stopped, sizeof stopped, "%s%s", sc.stopped ? "cosim " : "", sr.stopped ? "reduced" : "");
      printf("%-9s %-8s %9.2f %9.2f %10.2f %10.2f %9.2f %9.2f %9.2f %6ld %8.1f %8.1f %s\n", runs[r].name,
             weights[w], 1e3 * plen, 100 * d.max_m / plen, 100 * es / ls, 1e3 * ls, rc, rr, droll / BW_DEG,
             sr.pose_cells, tcos, tpose, stopped);
      fflush(stdout);
      char name[64];
      snprintf(name, sizeof name, "pose_%s_%s", runs[r].name, weights[w]);
      bw_bench_record(&b, name, "nose_error_of_path", 100 * d.max_m / plen, "%", 1, "equal times, every sample");
      bw_bench_record(&b, name, "nose_error_of_path_strokes", 100 * es / ls, "%", 1, "at whole strokes");
      bw_bench_record(&b, name, "roll_error_max", droll / BW_DEG, "deg", 1, "the shell's roll");
      bw_bench_record(&b, name, "pose_cells", (double)sr.pose_cells, "cells", 1, "");
      bw_bench_record(&b, name, "pose_wall", tpose, "s", 1, "reduced run with its cells");
      if (csv) write_csv(csv, &s, &tc, &tr);
      bw_traj_free(&tc);
      bw_traj_free(&tr);
    }
  }
  bw_bench_close(&b);
  return 0;
}
