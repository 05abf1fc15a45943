/* benchmarks/bench_pose_spread.c — how far the co-simulation's duty-cycled
 * spin run (bench_pose's spin9: psi0 = 0, P = 20 mm, d = 0.5, a 20000 deg/s
 * motor of 0.07 N m, 9 s; or with --run spin9deep the same in the bulk, at
 * 95 mm, 16.5 V and a 0.13 N m motor) moves under a small change of its
 * input, and the pose-dependent reduced model against that spread
 * (docs/reduced-models.md, the pose-dependent needle, *The spin run's own
 * spread*).
 *
 * Per weight mode, the run at nine spin periods P = 19.6, 19.7, ... 20.4 mm:
 * each co-simulation and each reduced run, and the nine co-simulations' mean
 * nose path (at equal times, up to the earliest of their ends). Per P, each
 * distance is the largest nose distance at equal times over the first path's
 * nose path length, in % (what bench_pose and `burrow compare` report), and in
 * brackets the same at whole strokes only over the path through those samples:
 *
 *   cosim_vs_P20    the co-simulation at P against the one at P = 20 mm
 *   mean_vs_run     the nine-run mean path against the co-simulation at P
 *   reduced_vs_run  the reduced model at P against the co-simulation at P
 *   reduced_vs_mean the reduced model at P against the nine-run mean
 *   reduced_vs_P20  the reduced model at P against the reduced model at P = 20
 *
 * and the co-simulation's end (spin9 breaches under bearing). Cost: nine
 * co-simulations and nine reduced runs with their pose cells per weight mode,
 * about 4 minutes for all three of spin9 on a shared 2-core machine (held 6 s,
 * balance 83 s, bearing 145 s, most of it the pose cells). One core.
 *
 *   bench_pose_spread [--run spin9|spin9deep] [--weight held|balance|bearing]...
 *                     [--set section.key=value]... [--json FILE]
 *
 * --quick: bearing only, P = 19.9, 20, 20.1 mm, 4 s. */
#include "bench.h"

#include <stdlib.h>

#include "cosim.h"
#include "pose_runs.h"

enum { NP = 9, MID = 4, MAXSET = 32 };

/* t's nose as a path of its own: the nose's position at every sample, the
 * orientation the identity (compared at the point 0) */
static bw_status nose_path(const bw_traj *t, double px, bw_traj *o, char *err, size_t errlen) {
  bw_status st = bw_traj_alloc(o, t->n, err, errlen);
  if (st != BW_OK) return st;
  for (int i = 0; i < t->n; ++i) {
    o->t[i] = t->t[i];
    bw_traj_point(t, i, px, &o->pos[3 * i]);
    o->quat[4 * i] = 1.0;
  }
  o->n = t->n;
  return BW_OK;
}

/* a's distance from b in % of a's path: at equal times (e) and at whole
 * strokes (es) */
typedef struct {
  double e, es;
} spread;

static int distance(const bw_traj *a, const bw_traj *b, double f, spread *out) {
  char err[512];
  bw_path_diff d;
  if (bw_path_compare(a, b, 0.0, NULL, NULL, &d, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double es, ls;
  pose_stroke_error(a, b, 0.0, f, &es, &ls);
  out->e = 100 * d.max_m / d.point_length_m;
  out->es = ls > 0 ? 100 * es / ls : 0.0;
  return 0;
}

/* the mean of the n paths p at the samples of the first up to the earliest
 * end (the co-simulations share their time step and sample rate) */
static int mean_path(const bw_traj *p, int n, bw_traj *m) {
  char err[512];
  int ns = p[0].n;
  for (int k = 1; k < n; ++k) ns = p[k].n < ns ? p[k].n : ns;
  /* a run that breaches ends on a sample at the crossing, off the grid */
  for (int k = 1; k < n; ++k)
    for (int i = 0; i < ns; ++i)
      if (fabs(p[k].t[i] - p[0].t[i]) > 1e-9) ns = i;
  if (ns < 2) {
    fprintf(stderr, "the runs share fewer than two samples\n");
    return 1;
  }
  if (bw_traj_alloc(m, ns, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  for (int i = 0; i < ns; ++i) {
    m->t[i] = p[0].t[i];
    m->quat[4 * i] = 1.0;
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < n; ++k) s += p[k].pos[3 * i + c];
      m->pos[3 * i + c] = s / n;
    }
  }
  m->n = ns;
  return 0;
}

static void range(const spread *v, int n, int skip, const char *what, const char *tag, bw_bench *b) {
  double lo = INFINITY, hi = -INFINITY, los = INFINITY, his = -INFINITY, sum = 0.0;
  int cnt = 0;
  for (int k = 0; k < n; ++k) {
    if (k == skip) continue;
    lo = fmin(lo, v[k].e), hi = fmax(hi, v[k].e);
    los = fmin(los, v[k].es), his = fmax(his, v[k].es);
    sum += v[k].e;
    ++cnt;
  }
  printf("  %-16s %5.2f-%5.2f (%5.2f-%5.2f) %%, mean %5.2f %%\n", what, lo, hi, los, his, sum / cnt);
  char name[64], metric[64];
  snprintf(name, sizeof name, "pose_spread_%s", tag);
  snprintf(metric, sizeof metric, "%s_max", what);
  bw_bench_record(b, name, metric, hi, "%", cnt, "largest over the periods, equal times");
  snprintf(metric, sizeof metric, "%s_mean", what);
  bw_bench_record(b, name, metric, sum / cnt, "%", cnt, "mean over the periods, equal times");
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  int want_w[POSE_NW] = {0}, any_w = 0, nset = 0, run = POSE_SPIN9;
  const char *extra[MAXSET];
  for (int i = 1; i + 1 < argc; ++i) {
    if (strcmp(argv[i], "--run") == 0) {
      if (strcmp(argv[i + 1], pose_runs[POSE_SPIN9].name) == 0) run = POSE_SPIN9;
      else if (strcmp(argv[i + 1], pose_runs[POSE_SPIN9DEEP].name) == 0) run = POSE_SPIN9DEEP;
      else {
        fprintf(stderr, "--run %s: expected spin9 or spin9deep (the duty-cycled spin runs)\n", argv[i + 1]);
        return 2;
      }
    } else if (strcmp(argv[i], "--weight") == 0) {
      for (int w = 0; w < POSE_NW; ++w)
        if (strcmp(argv[i + 1], pose_weights[w]) == 0) want_w[w] = any_w = 1;
    } else if (strcmp(argv[i], "--set") == 0 && nset < MAXSET) {
      extra[nset++] = argv[i + 1];
    }
  }
  if (quick && !any_w) want_w[2] = any_w = 1;
  int np = quick ? 3 : NP, mid = quick ? 1 : MID;
  char err[2048];
  for (int w = 0; w < POSE_NW; ++w) {
    if (any_w && !want_w[w]) continue;
    static bw_traj cn[NP], rn[NP];
    double period_mm[NP], tend[NP], wall = 0.0, f = 0.0;
    for (int k = 0; k < np; ++k) {
      period_mm[k] = 20.0 + 0.1 * (k - mid);
      static bw_spec s;
      const char *sets[MAXSET + 2];
      char kv[64];
      int n = 0;
      snprintf(kv, sizeof kv, "steering.spin_period_m=%.4f", 1e-3 * period_mm[k]);
      sets[n++] = kv;
      if (quick) sets[n++] = "sim.duration_s=4";
      for (int j = 0; j < nset; ++j) sets[n++] = extra[j];
      const int bad = pose_spec(&s, run, w, sets, n);
      if (bad) return bad;
      bw_traj tc, tr;
      bw_run_summary sc, sr;
      bw_cosim *c = NULL;
      const double t0 = bw_bench_now();
      bw_status st = bw_spec_cosim_create(&s, &c, err, sizeof err);
      if (st == BW_OK) st = bw_cosim_run(c, &tc, &sc, NULL, err, sizeof err);
      bw_cosim_free(c);
      if (st != BW_OK) {
        fprintf(stderr, "%s %s P = %.1f mm: cosim: %s\n", pose_runs[run].name, pose_weights[w], period_mm[k],
                err);
        return 1;
      }
      st = bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err);
      if (st != BW_OK) {
        fprintf(stderr, "%s %s P = %.1f mm: reduced: %s\n", pose_runs[run].name, pose_weights[w], period_mm[k],
                err);
        return 1;
      }
      wall += bw_bench_now() - t0;
      const double px = bw_spec_path_point_x(&s);
      f = s.actuator.freq_hz;
      if (nose_path(&tc, px, &cn[k], err, sizeof err) != BW_OK ||
          nose_path(&tr, px, &rn[k], err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      tend[k] = tc.t[tc.n - 1];
      bw_traj_free(&tc);
      bw_traj_free(&tr);
    }
    bw_traj mean;
    if (mean_path(cn, np, &mean)) return 1;
    spread vc[NP], vm[NP], vr[NP], vrm[NP], vrr[NP], rmean;
    int bad = 0;
    for (int k = 0; k < np; ++k) {
      bad |= distance(&cn[mid], &cn[k], f, &vc[k]);
      bad |= distance(&cn[k], &mean, f, &vm[k]);
      bad |= distance(&cn[k], &rn[k], f, &vr[k]);
      bad |= distance(&mean, &rn[k], f, &vrm[k]);
      bad |= distance(&rn[mid], &rn[k], f, &vrr[k]);
    }
    if (bad) return 1;
    rmean = vrm[mid];
    printf("%s under %s: %d spin periods, the mean path to %.2f s, %.1f s of wall time\n", pose_runs[run].name,
           pose_weights[w], np, mean.t[mean.n - 1], wall);
    printf("%6s %8s %16s %16s %16s %16s %16s\n", "P_mm", "cosim_s", "cosim_vs_P20_%", "mean_vs_run_%",
           "reduced_vs_run_%", "reduced_vs_mean", "reduced_vs_P20_%");
    for (int k = 0; k < np; ++k)
      printf("%6.1f %8.2f %7.2f (%6.2f) %7.2f (%6.2f) %7.2f (%6.2f) %7.2f (%6.2f) %7.2f (%6.2f)\n", period_mm[k],
             tend[k], vc[k].e, vc[k].es, vm[k].e, vm[k].es, vr[k].e, vr[k].es, vrm[k].e, vrm[k].es, vrr[k].e,
             vrr[k].es);
    /* the records of spin9 keep their names (pose_spread_WEIGHT) */
    char tag[64];
    snprintf(tag, sizeof tag, "%s%s%s", run == POSE_SPIN9 ? "" : pose_runs[run].name, run == POSE_SPIN9 ? "" : "_",
             pose_weights[w]);
    range(vc, np, mid, "cosim_vs_P20", tag, &b);
    range(vm, np, -1, "mean_vs_run", tag, &b);
    range(vr, np, -1, "reduced_vs_run", tag, &b);
    range(vrr, np, mid, "reduced_vs_P20", tag, &b);
    printf("  reduced (P = 20 mm) against the mean path: %.2f (%.2f) %%\n", rmean.e, rmean.es);
    char name[64];
    snprintf(name, sizeof name, "pose_spread_%s", tag);
    bw_bench_record(&b, name, "reduced_P20_vs_mean", rmean.e, "%", 1, "equal times");
    bw_bench_record(&b, name, "reduced_P20_vs_mean_strokes", rmean.es, "%", 1, "at whole strokes");
    bw_bench_record(&b, name, "wall", wall, "s", 1, "the co-simulations and reduced runs");
    fflush(stdout);
    for (int k = 0; k < np; ++k) {
      bw_traj_free(&cn[k]);
      bw_traj_free(&rn[k]);
    }
    bw_traj_free(&mean);
  }
  bw_bench_close(&b);
  return 0;
}
