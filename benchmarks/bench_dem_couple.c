/* benchmarks/bench_dem_couple.c — the robot in a DEM bed: wall seconds per
 * simulated second against the bead count (the wall clearance) and the ranks
 * (1, 2), and the coupling's share of a step: of a step's wall time, the bed's
 * own DEM loop (LIGGGHTS' "Loop time"), the coupling's overhead (the request,
 * the variables, the run's set-up: the rest of the provider's time) and the
 * engine. Projects the 2 s run of the paper's robot at 45 mm (target: under
 * 5 minutes on 2 cores). Needs burrow-dem-bed; prints why not otherwise.
 *   bench_dem_couple [--quick] [--json FILE] */
#define _POSIX_C_SOURCE 200809L
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dem_couple.h"

#ifndef BW_DEM_BED
#define BW_DEM_BED ""
#endif

/* the sum of LIGGGHTS' loop times after the coupling began (the bed's own
 * steps), s */
static double loop_time(const char *dir, long couplings) {
  char path[1200], line[512];
  snprintf(path, sizeof path, "%s/log.liggghts", dir);
  FILE *f = fopen(path, "r");
  if (!f) return NAN;
  /* the last `couplings` loops are the coupling steps */
  double *t = calloc((size_t)couplings + 1, sizeof *t);
  long n = 0;
  while (t && fgets(line, sizeof line, f)) {
    double v;
    if (sscanf(line, "Loop time of %lf", &v) == 1) t[n++ % (couplings + 1)] = v;
  }
  fclose(f);
  double s = 0;
  long m = n < couplings ? n : couplings;
  for (long i = 0; i < m; ++i) s += t[(n - 1 - i) % (couplings + 1)];
  free(t);
  return s;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  bw_dem_couple_def probe = bw_dem_couple_default();
  snprintf(probe.server, sizeof probe.server, "%s", BW_DEM_BED);
  if (!BW_DEM_BED[0] || !bw_dem_couple_available(&probe, NULL, 0)) {
    printf("bench_dem_couple: burrow-dem-bed is not built (scripts/install-deps --dem, rebuild)\n");
    bw_bench_close(&b);
    return 0;
  }
  char tmp[512];
  snprintf(tmp, sizeof tmp, "%s/bw_bench_dem_XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  if (!mkdtemp(tmp)) return 1;
  const double clearance[3] = {0.01, 0.02, 0.03};
  const double sim_s = quick ? 0.005 : 0.05;
  for (int ci = quick ? 2 : 0; ci < 3; ++ci)
    for (int ranks = 1; ranks <= 2; ++ranks) {
      bw_cosim_def d = bw_cosim_default();
      d.robot.stop_side = BW_ROBOT_STOP_FRONT;
      d.robot.solenoid.freq_hz = 5.0;
      d.robot.solenoid.volts = 11.5;
      d.duration_s = sim_s;
      d.sample_hz = 200;
      bw_dem_couple_def dd = bw_dem_couple_default();
      bw_dem_couple_report rep;
      dd.dem.wall_clearance_m = clearance[ci];
      dd.snapshots = 0;
      dd.duration_s = sim_s;
      dd.ranks = ranks;
      dd.report = &rep;
      snprintf(dd.server, sizeof dd.server, "%s", BW_DEM_BED);
      snprintf(dd.dir, sizeof dd.dir, "%s/c%d_r%d", tmp, ci, ranks);
      mkdir(dd.dir, 0755);
      char err[1024] = "";
      bw_cosim_model *m = NULL;
      bw_cosim_data *data = NULL;
      if (bw_dem_couple_plan(&dd, &d.robot, d.medium.surface_z_m, &d.engine.container, err, sizeof err) != BW_OK ||
          (d.engine.dt_s = dd.dem.dt_s, d.provider = bw_dem_couple_provider(), d.provider_user = &dd,
           bw_cosim_model_create(&d, &m, NULL, NULL, err, sizeof err)) != BW_OK ||
          bw_cosim_data_create(m, &data, err, sizeof err) != BW_OK) {
        printf("bench_dem_couple: %s\n", err);
        bw_cosim_model_free(m);
        continue;
      }
      /* the first step pours the bed: timed apart */
      double t0 = bw_bench_now();
      bw_status st = bw_cosim_step(m, data, 1, err, sizeof err);
      double t1 = bw_bench_now();
      while (st == BW_OK && bw_cosim_done(data) == BW_COSIM_RUNNING) st = bw_cosim_step(m, data, 50, err, sizeof err);
      double t2 = bw_bench_now();
      bw_cosim_profile p;
      bw_cosim_data_profile(data, &p);
      long steps = rep.couplings - 1;
      double loop = loop_time(dd.dir, steps);
      bw_cosim_data_free(data);
      bw_cosim_model_free(m);
      if (st != BW_OK || steps < 1) {
        printf("bench_dem_couple: %s\n", err);
        continue;
      }
      char name[64], note[256];
      snprintf(name, sizeof name, "dem_%ldbeads_%drank", rep.beads, ranks);
      const double per = (t2 - t1) / steps, wall_per_s = (t2 - t1) / (sim_s - d.engine.dt_s);
      const double overhead = (rep.couple_wall_s - loop) / rep.couplings;
      snprintf(note, sizeof note, "clearance %g m, %ld steps", clearance[ci], steps);
      bw_bench_record(&b, name, "wall s per simulated s", wall_per_s, "s/s", 1, note);
      bw_bench_record(&b, name, "wall per step", 1e3 * per, "ms", 1, note);
      bw_bench_record(&b, name, "bed's DEM loop share", loop / steps / per, "", 1,
                      "LIGGGHTS' loop time / step wall time");
      bw_bench_record(&b, name, "coupling overhead share", overhead / per, "", 1,
                      "provider time outside LIGGGHTS' loop / step wall time");
      bw_bench_record(&b, name, "engine share", (p.engine_s / (double)p.steps) / per, "", 1,
                      "ODE step / step wall time");
      bw_bench_record(&b, name, "pour and settle", t1 - t0, "s", 1, note);
      if (ci == 2) {
        snprintf(note, sizeof note, "projected: pour + 40000 steps; target < 300 s on 2 cores");
        bw_bench_record(&b, name, "2 s run at 45 mm", (t1 - t0) + 40000 * per, "s", 1, note);
      }
    }
  bw_bench_close(&b);
  return 0;
}
