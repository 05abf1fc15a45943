/* benchmarks/bench_pose.c — the pose-dependent reduced model
 * (reduced.kinematics = pose) against the co-simulation, unfitted, on the
 * S-curve robot (docs/reduced-models.md): the schedule 0:0, 10:90, 20:180
 * (30 s) and scaled to 0:0, 3:90, 6:180 (9 s), a duty cycle by distance
 * (psi0 = 0, P = 20 mm, d = 0.5, a 20000 deg/s motor of 0.07 N m, 9 s), and
 * the same in the bulk (from 95 mm, 16.5 V, a 0.13 N m motor), each under
 * the three weight modes. Per run: the largest nose error at equal
 * times over the nose's path length (what `burrow compare` reports), the same
 * at whole strokes only (t = k / actuator.freq_hz: the matched phase of a
 * stroke-averaged model) over the path of those samples, the shell's roll at
 * the end and its largest difference, the cells the model solved and the
 * wall times. One core.
 *
 *   bench_pose [--run scurve30|scurve9|spin9|spin9deep]... [--weight held|balance|bearing]...
 *              [--set section.key=value]... [--csv FILE] [--json FILE]
 *
 * --csv writes both models' samples of the last run selected (time, nose,
 * shell roll, pitch, depth of the axis centre, psi). --quick: the spin run
 * under bearing only, shortened to 4 s. */
#include "bench.h"

#include <stdlib.h>

#include "cosim.h"
#include "pose_runs.h"

enum { MAXSET = 32 };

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
  int want_run[POSE_NRUN] = {0}, want_w[POSE_NW] = {0}, any_run = 0, any_w = 0, nset = 0;
  const char *extra[MAXSET], *csv = NULL;
  for (int i = 1; i + 1 < argc; ++i) {
    if (strcmp(argv[i], "--run") == 0) {
      for (int r = 0; r < POSE_NRUN; ++r)
        if (strcmp(argv[i + 1], pose_runs[r].name) == 0) want_run[r] = any_run = 1;
    } else if (strcmp(argv[i], "--weight") == 0) {
      for (int w = 0; w < POSE_NW; ++w)
        if (strcmp(argv[i + 1], pose_weights[w]) == 0) want_w[w] = any_w = 1;
    } else if (strcmp(argv[i], "--set") == 0 && nset < MAXSET) {
      extra[nset++] = argv[i + 1];
    } else if (strcmp(argv[i], "--csv") == 0) {
      csv = argv[i + 1];
    }
  }
  if (quick && !any_run && !any_w) want_run[POSE_SPIN9] = want_w[2] = any_run = any_w = 1;
  printf("%-9s %-8s %9s %9s %10s %10s %9s %9s %9s %6s %8s %8s %s\n", "run", "weight", "nose_mm",
         "err_%", "stroke_%", "stroke_mm", "roll_c", "roll_r", "droll", "cells", "cosim_s",
         "pose_s", "stopped");
  char err[2048];
  for (int r = 0; r < POSE_NRUN; ++r) {
    if (any_run && !want_run[r]) continue;
    for (int w = 0; w < POSE_NW; ++w) {
      if (any_w && !want_w[w]) continue;
      static bw_spec s;
      const char *sets[MAXSET + 1];
      int n = 0;
      if (quick) sets[n++] = "sim.duration_s=4";
      for (int k = 0; k < nset; ++k) sets[n++] = extra[k];
      const int bad = pose_spec(&s, r, w, sets, n);
      if (bad) return bad;
      bw_traj tc, tr;
      bw_run_summary sc, sr;
      bw_cosim *c = NULL;
      double t0 = bw_bench_now();
      bw_status st = bw_spec_cosim_create(&s, &c, err, sizeof err);
      if (st == BW_OK) st = bw_cosim_run(c, &tc, &sc, NULL, err, sizeof err);
      bw_cosim_free(c);
      const double tcos = bw_bench_now() - t0;
      if (st != BW_OK) {
        fprintf(stderr, "%s %s: cosim: %s\n", pose_runs[r].name, pose_weights[w], err);
        return 1;
      }
      t0 = bw_bench_now();
      st = bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err);
      const double tpose = bw_bench_now() - t0;
      if (st != BW_OK) {
        fprintf(stderr, "%s %s: reduced: %s\n", pose_runs[r].name, pose_weights[w], err);
        return 1;
      }
      const double px = bw_spec_path_point_x(&s), plen = bw_traj_point_length(&tc, px);
      bw_path_diff d;
      if (bw_path_compare(&tc, &tr, px, NULL, NULL, &d, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      double es, ls;
      pose_stroke_error(&tc, &tr, px, s.actuator.freq_hz, &es, &ls);
      double droll = 0.0;
      for (int i = 0; i < tc.n && tc.t[i] <= d.t_end_s + 1e-12; ++i) {
        double a = tc.rpy[3 * i] - roll_at(&tr, tc.t[i]);
        a -= 2.0 * BW_PI * floor(a / (2.0 * BW_PI) + 0.5);
        droll = fmax(droll, fabs(a));
      }
      const double rc = tc.rpy[3 * (tc.n - 1)] / BW_DEG, rr = tr.rpy[3 * (tr.n - 1)] / BW_DEG;
      char stopped[32];
      snprintf(stopped, sizeof stopped, "%s%s", sc.stopped ? "cosim " : "", sr.stopped ? "reduced" : "");
      printf("%-9s %-8s %9.2f %9.2f %10.2f %10.2f %9.2f %9.2f %9.2f %6ld %8.1f %8.1f %s\n", pose_runs[r].name,
             pose_weights[w], 1e3 * plen, 100 * d.max_m / plen, 100 * es / ls, 1e3 * ls, rc, rr, droll / BW_DEG,
             sr.pose_cells, tcos, tpose, stopped);
      fflush(stdout);
      char name[64];
      snprintf(name, sizeof name, "pose_%s_%s", pose_runs[r].name, pose_weights[w]);
      bw_bench_record(&b, name, "nose_error_of_path", 100 * d.max_m / plen, "%", 1, "equal times, every sample");
      bw_bench_record(&b, name, "nose_error_of_path_strokes", 100 * es / ls, "%", 1, "at whole strokes");
      bw_bench_record(&b, name, "roll_error_max", droll / BW_DEG, "deg", 1, "the shell's roll");
      bw_bench_record(&b, name, "pose_cells", (double)sr.pose_cells, "cells", 1, "");
      bw_bench_record(&b, name, "pose_above_floor", (double)sr.pose_above_floor, "cells", 1,
                      "a balance above |G| = 10 mN");
      bw_bench_record(&b, name, "pose_wall", tpose, "s", 1, "reduced run with its cells");
      if (csv) write_csv(csv, &s, &tc, &tr);
      bw_traj_free(&tc);
      bw_traj_free(&tr);
    }
  }
  bw_bench_close(&b);
  return 0;
}
