/* benchmarks/bench_step.c — the step API's cost: scenarios/s_curve.ini (20 s,
 * rft, weight held) run once through bw_cosim_run and through bw_cosim_step
 * called with 1, 100 and all steps at a time, side by side, best of several
 * repeats each, on one core. Reports the realtime factor of each and the
 * step's overhead over the one-shot run (target <= 2 %). The model is built
 * once; each repeat is a reset data (what a user's loop does).
 * Options: --quick (fewer repeats, a 5 s run), --json FILE, --only WAY (run, 1,
 * 100 or all: that way once, nothing printed; for instruction counts, e.g.
 * valgrind --tool=callgrind bench_step --quick --only 1). */
#include "bench.h"

#include <math.h>
#include <stdlib.h>

#include "cosim.h"
#include "scenario.h"
#include "spec_defs.h"

#ifndef BW_SOURCE_DIR
#define BW_SOURCE_DIR "."
#endif

static char err[2048];

/* the wall time of one run of m's duration stepped n at a time on data d
 * (n = 0: bw_cosim_run's way, all in one call), s; negative on failure */
static double stepped(const bw_cosim_model *m, bw_cosim_data *d, long n) {
  if (bw_cosim_reset(m, d, err, sizeof err) != BW_OK) return -1.0;
  long all = lround(bw_cosim_model_def(m)->duration_s / bw_cosim_model_def(m)->engine.dt_s);
  double t0 = bw_bench_now();
  while (bw_cosim_done(d) == BW_COSIM_RUNNING)
    if (bw_cosim_step(m, d, n > 0 ? n : all, err, sizeof err) != BW_OK) return -1.0;
  return bw_bench_now() - t0;
}

/* the one-shot: create (model + data), run, free; only the run is timed */
static double one_shot(const bw_cosim_def *def) {
  bw_cosim *c = NULL;
  if (bw_cosim_create(def, &c, NULL, NULL, err, sizeof err) != BW_OK) return -1.0;
  bw_traj t;
  bw_run_summary s;
  double t0 = bw_bench_now();
  bw_status st = bw_cosim_run(c, &t, &s, NULL, err, sizeof err);
  double w = bw_bench_now() - t0;
  bw_traj_free(&t);
  bw_cosim_free(c);
  return st == BW_OK ? w : -1.0;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  const int reps = quick ? 2 : 5;
  const char *only = NULL;
  for (int i = 1; i + 1 < argc; ++i)
    if (strcmp(argv[i], "--only") == 0) only = argv[i + 1];
  bw_spec s;
  bw_spec_default(&s);
  if (bw_scenario_load(BW_SOURCE_DIR "/scenarios/s_curve.ini", &s, err, sizeof err) != BW_OK)
    return fprintf(stderr, "bench_step: %s\n", err), 1;
  if (quick) s.sim.duration_s = 5.0;
  static bw_spec_cosim defs; /* large: hull points of every obstacle */
  if (bw_spec_cosim_def(&s, &defs, err, sizeof err) != BW_OK)
    return fprintf(stderr, "bench_step: %s\n", err), 1;
  bw_cosim_model *m = NULL;
  bw_cosim_data *d = NULL;
  if (bw_cosim_model_create(&defs.def, &m, NULL, NULL, err, sizeof err) != BW_OK ||
      bw_cosim_data_create(m, &d, err, sizeof err) != BW_OK)
    return fprintf(stderr, "bench_step: %s\n", err), 1;
  if (only) {
    double w = strcmp(only, "run") == 0 ? one_shot(&defs.def)
                                        : stepped(m, d, strcmp(only, "all") == 0 ? 0 : atol(only));
    bw_cosim_data_free(d);
    bw_cosim_model_free(m);
    if (w < 0) return fprintf(stderr, "bench_step: %s\n", err), 1;
    return 0;
  }
  /* the four ways, interleaved so a change in the machine's load hits all */
  const long chunk[3] = {1, 100, 0};
  double best_run = INFINITY, best[3] = {INFINITY, INFINITY, INFINITY};
  for (int r = 0; r < reps; ++r) {
    double w = one_shot(&defs.def);
    if (w < 0) return fprintf(stderr, "bench_step: %s\n", err), 1;
    best_run = fmin(best_run, w);
    for (int k = 0; k < 3; ++k) {
      w = stepped(m, d, chunk[k]);
      if (w < 0) return fprintf(stderr, "bench_step: %s\n", err), 1;
      best[k] = fmin(best[k], w);
    }
  }
  const double dur = s.sim.duration_s;
  char note[160];
  snprintf(note, sizeof note, "s_curve.ini, %g s simulated, best of %d", dur, reps);
  bw_bench_record(&b, "s_curve run", "realtime factor", dur / best_run, "x", reps, note);
  const char *names[3] = {"s_curve step(1)", "s_curve step(100)", "s_curve step(all)"};
  for (int k = 0; k < 3; ++k) {
    bw_bench_record(&b, names[k], "realtime factor", dur / best[k], "x", reps, note);
    bw_bench_record(&b, names[k], "overhead over bw_cosim_run", 100.0 * (best[k] / best_run - 1.0),
                    "%", reps, "target <= 2 %");
  }
  bw_cosim_data_free(d);
  bw_cosim_model_free(m);
  bw_bench_close(&b);
  return 0;
}
