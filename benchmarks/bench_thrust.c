/* benchmarks/bench_thrust.c — the reduced thrust model:
 *  1. cost per simulated cycle, exact event-driven vs CVODE (rtol 1e-10) on
 *     the same parameter sets, and their ratio;
 *  2. the 60 x 60 (1-20 Hz x 0.2-5 N, 500 cycles per point) map, wall time on
 *     1 and 2 OpenMP threads, parallel efficiency, and whether the two results
 *     are byte-identical. */
#include "bench.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>

#include "reduced.h"

static double uniform(uint64_t *s, double a, double b) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return a + (b - a) * (double)(*s >> 11) / 9007199254740992.0;
}

/* one map point: mean velocity or NaN when diverged, and its flags */
typedef struct {
  double v;
  double net;
  size_t events;
  int status;
} point;

static void run_map(int nf, int na, int cycles, point *res) {
#pragma omp parallel for schedule(dynamic, 4)
  for (int k = 0; k < nf * na; ++k) {
    const int i = k % nf, j = k / nf;
    bw_thrust_def d = bw_thrust_default();
    d.freq_hz = 1.0 + 19.0 * (double)i / (double)(nf - 1);
    d.fmax_n = 0.2 + 4.8 * (double)j / (double)(na - 1);
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = cycles;
    o.skip_cycles = cycles / 5;
    bw_thrust_summary s;
    char err[256];
    const bw_status st = bw_thrust_run(&d, &o, &s, err, sizeof err);
    res[k].v = st == BW_OK ? s.mean_velocity_m_s : NAN;
    res[k].net = s.net_displacement_m;
    res[k].events = s.events;
    res[k].status = (int)st;
  }
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);

  /* ---- 1. exact vs CVODE per simulated cycle ---- */
  enum { NSET = 16 };
  bw_thrust_def sets[NSET];
  uint64_t seed = 2024;
  for (int k = 0; k < NSET; ++k) {
    bw_thrust_def d = bw_thrust_default();
    if (k > 0) {
      d.stop_side = (bw_thrust_stop_side)(k & 1);
      d.freq_hz = uniform(&seed, 1.0, 20.0);
      d.fmax_n = uniform(&seed, 0.2, 5.0);
      d.inner_friction = uniform(&seed, 0.02, 0.2);
      d.drag_back_n = uniform(&seed, 0.5, 2.0);
    }
    sets[k] = d;
  }
  const int cycles = quick ? 20 : 200, reps = quick ? 1 : 5;
  double best_ex = INFINITY, best_cv = INFINITY;
  double worst_rel = 0.0;
  size_t events = 0;
  for (int r = 0; r < reps; ++r) {
    for (int pass = 0; pass < 2; ++pass) {
      const double t0 = bw_bench_now();
      for (int k = 0; k < NSET; ++k) {
        bw_thrust_run_opts o = bw_thrust_run_default();
        o.cycles = cycles;
        bw_thrust_summary s;
        char err[256];
        if (pass == 0)
          bw_thrust_run(&sets[k], &o, &s, err, sizeof err);
        else
          bw_thrust_run_cvode(&sets[k], &o, &s, err, sizeof err);
        if (pass == 0 && r == 0) events += s.events;
      }
      const double dt = bw_bench_now() - t0;
      if (pass == 0) best_ex = fmin(best_ex, dt);
      else best_cv = fmin(best_cv, dt);
    }
  }
  for (int k = 0; k < NSET; ++k) { /* accuracy on the same sets */
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = cycles;
    bw_thrust_summary a, c;
    char err[256];
    bw_thrust_run(&sets[k], &o, &a, err, sizeof err);
    bw_thrust_run_cvode(&sets[k], &o, &c, err, sizeof err);
    const double den = fmax(fabs(a.net_displacement_m), fabs(c.net_displacement_m));
    if (den > 0.0) worst_rel = fmax(worst_rel, fabs(a.net_displacement_m - c.net_displacement_m) / den);
  }
  const double ncyc = (double)NSET * cycles;
  char note[128];
  snprintf(note, sizeof note, "%d sets x %d cycles, %.1f events/cycle", NSET, cycles,
           (double)events / ncyc);
  bw_bench_record(&b, "thrust_exact", "time per simulated cycle", 1e6 * best_ex / ncyc, "us",
                  reps, note);
  bw_bench_record(&b, "thrust_cvode", "time per simulated cycle (rtol 1e-10)",
                  1e6 * best_cv / ncyc, "us", reps, note);
  bw_bench_record(&b, "thrust_exact_vs_cvode", "speed ratio cvode/exact", best_cv / best_ex,
                  "x", reps, "target >= 30");
  bw_bench_record(&b, "thrust_exact_vs_cvode", "worst relative net displacement difference",
                  worst_rel, "-", 1, note);

  /* ---- 2. the fig. 6/7 map on 1 and 2 threads ---- */
  const int nf = quick ? 20 : 60, na = quick ? 20 : 60, mc = quick ? 100 : 500;
  point *r1 = calloc((size_t)nf * na, sizeof *r1), *r2 = calloc((size_t)nf * na, sizeof *r2);
  if (!r1 || !r2) return 1;
  double tw[3] = {INFINITY, INFINITY, INFINITY};
  const int mreps = quick ? 1 : 3;
  for (int r = 0; r < mreps; ++r) {
    for (int nt = 1; nt <= 2; ++nt) {
      omp_set_num_threads(nt);
      const double t0 = bw_bench_now();
      run_map(nf, na, mc, nt == 1 ? r1 : r2);
      tw[nt] = fmin(tw[nt], bw_bench_now() - t0);
    }
  }
  int fwd = 0, rev = 0, stuck = 0, div = 0, other = 0;
  for (int k = 0; k < nf * na; ++k) {
    if (r1[k].status == BW_EDIVERGED) ++div;
    else if (r1[k].status != BW_OK) ++other;
    else if (r1[k].v > 0.0) ++fwd;
    else if (r1[k].v < 0.0) ++rev;
    else ++stuck;
  }
  const int same = memcmp(r1, r2, (size_t)nf * na * sizeof *r1) == 0;
  snprintf(note, sizeof note, "%dx%d points, %d cycles; fwd %d rev %d stuck %d diverged %d err %d",
           nf, na, mc, fwd, rev, stuck, div, other);
  bw_bench_record(&b, "thrust_map", "wall time, 1 thread", tw[1], "s", mreps, note);
  bw_bench_record(&b, "thrust_map", "wall time, 2 threads", tw[2], "s", mreps, "target <= 6 s");
  bw_bench_record(&b, "thrust_map", "parallel efficiency, 2 threads", tw[1] / (2.0 * tw[2]),
                  "-", mreps, "target >= 0.85");
  bw_bench_record(&b, "thrust_map", "results identical for 1 and 2 threads", same, "bool", 1,
                  "memcmp of the per-point results");
  free(r1);
  free(r2);
  bw_bench_close(&b);
  return same ? 0 : 1;
}
