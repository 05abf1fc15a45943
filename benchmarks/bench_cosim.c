/* benchmarks/bench_cosim.c — the co-simulation's speed: the realtime factor of
 * scenarios/s_curve.ini on one core at the default mesh and dt (paper law as
 * the file says, and under rft, the law that steers), its breakdown by phase,
 * the cost per step against the facet count (500 to 32,000 facets) and the
 * parallel efficiency of independent runs on 2 threads (a sweep's shape).
 * Options: --quick (shorter runs), --json FILE. */
#include "bench.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>

#include "cosim.h"
#include "scenario.h"
#include "spec_defs.h"
#include "engine.h"

#ifndef BW_SOURCE_DIR
#define BW_SOURCE_DIR "."
#endif

static char err[2048];

static int load(bw_spec *s, const char *law, double duration_s) {
  bw_spec_default(s);
  if (bw_scenario_load(BW_SOURCE_DIR "/scenarios/s_curve.ini", s, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", err);
    return 1;
  }
  char a[128];
  snprintf(a, sizeof a, "medium.law=%s", law);
  bw_scenario_set(s, a, err, sizeof err);
  s->sim.duration_s = duration_s;
  return 0;
}

/* one run; wall time, s (negative on failure) */
static double run(const bw_spec *s, bw_cosim_profile *prof, bw_run_summary *sum, int *facets) {
  bw_cosim *c = NULL;
  char e2[512];
  if (bw_spec_cosim_create(s, &c, e2, sizeof e2) != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", e2);
    return -1;
  }
  bw_traj t;
  bw_run_summary sm;
  double t0 = bw_bench_now();
  bw_status st = bw_cosim_run(c, &t, &sm, NULL, e2, sizeof e2);
  double w = bw_bench_now() - t0;
  if (prof) bw_cosim_get_profile(c, prof);
  if (facets) *facets = bw_cosim_facet_count(c);
  if (sum) *sum = sm;
  bw_traj_free(&t);
  bw_cosim_free(c);
  if (st != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", e2);
    return -1;
  }
  return w;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  int quick = bw_bench_quick(argc, argv);
  if (bw_engine_init(err, sizeof err) != BW_OK) return 1;
  double dur = quick ? 10.0 : 60.0;

  /* 1. realtime factor of s_curve, one core, defaults; phases */
  const char *laws[2] = {"paper", "rft"};
  for (int l = 0; l < 2; ++l) {
    bw_spec s;
    if (load(&s, laws[l], dur)) return 1;
    bw_cosim_profile p;
    bw_run_summary sum;
    int nf = 0;
    double w = run(&s, &p, &sum, &nf);
    if (w < 0) return 1;
    char name[64], note[160];
    snprintf(name, sizeof name, "s_curve_%s", laws[l]);
    snprintf(note, sizeof note, "%.0f s simulated, dt %g s, mesh edge %g m, %d facets", dur,
             s.sim.dt_s, s.cosim.mesh_edge_m, nf);
    bw_bench_record(&b, name, "realtime factor", dur / w, "x", 1, note);
    bw_bench_record(&b, name, "wall time", w, "s", 1, "");
    double us = 1e6 / (double)p.steps;
    bw_bench_record(&b, name, "per step: total", p.total_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: medium", p.medium_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: engine", p.engine_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: disturbed map", p.disturbed_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: output", p.output_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "net displacement", sum.net_displacement_m, "m", 1, "");
  }

  /* 2. cost per step vs facet count: rft, the medium evaluated every step
   * (cosim.medium_every = 1) so the kernel's share is the largest */
  const double edges[] = {0.016, 0.010, 0.006, 0.004, 0.0028, 0.002, 0.0014};
  const int nedge = (int)(sizeof edges / sizeof edges[0]);
  double base = 0;
  for (int k = 0; k < nedge; ++k) {
    bw_spec s;
    if (load(&s, "rft", quick ? 0.05 : 0.2)) return 1;
    s.cosim.mesh_edge_m = edges[k];
    s.cosim.medium_every = 1;
    int nf = 0, reps = quick ? 1 : 3;
    double best = INFINITY;
    bw_cosim_profile p;
    for (int r = 0; r < reps; ++r) {
      double w = run(&s, &p, NULL, &nf);
      if (w < 0) return 1;
      best = fmin(best, w / (double)p.steps * 1e6);
    }
    char metric[64], note[96];
    snprintf(metric, sizeof metric, "%d facets", nf);
    snprintf(note, sizeof note, "mesh edge %g m; %.3g ns per facet-step", edges[k],
             best * 1e3 / nf);
    bw_bench_record(&b, "step_vs_facets", metric, best, "us/step", reps, note);
    if (k == 0) base = best / nf;
    if (k == nedge - 1) bw_bench_record(&b, "step_vs_facets", "(us/facet) largest / smallest",
                                        (best / nf) / base, "x", reps, "1 = linear");
  }

  /* 3. independent runs on 2 threads vs the same runs one after the other
   * (best of several repeats: the machine is shared) */
  {
    bw_spec s;
    if (load(&s, "rft", quick ? 2.0 : 6.0)) return 1;
    int reps = quick ? 1 : 3, bad = 0;
    double serial = INFINITY, par = INFINITY;
    for (int r = 0; r < reps; ++r) {
      double t0 = bw_bench_now();
      for (int k = 0; k < 2; ++k)
        if (run(&s, NULL, NULL, NULL) < 0) return 1;
      serial = fmin(serial, bw_bench_now() - t0);
      t0 = bw_bench_now();
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(+ : bad)
      for (int k = 0; k < 2; ++k) {
        char e2[256];
        bw_engine_thread_init(e2, sizeof e2);
        bad += run(&s, NULL, NULL, NULL) < 0;
      }
      par = fmin(par, bw_bench_now() - t0);
      if (bad) return 1;
    }
    bw_bench_record(&b, "parallel_runs", "serial, 2 runs", serial, "s", reps, "best of repeats");
    bw_bench_record(&b, "parallel_runs", "2 threads, 2 runs", par, "s", reps, "best of repeats");
    bw_bench_record(&b, "parallel_runs", "parallel efficiency", serial / (2.0 * par), "1", reps,
                    "target >= 0.85; the machine's other load counts against it");
  }
  bw_engine_shutdown();
  bw_bench_close(&b);
  return 0;
}
