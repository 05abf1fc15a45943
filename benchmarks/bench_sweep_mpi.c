/* benchmarks/bench_sweep_mpi.c — `burrow sweep` over MPI ranks on this machine,
 * and the numbers the scaling model of docs/cluster.md is built from:
 *  1. the 60 x 60 thrust map (1-20 Hz x 0.2-5 N, 500 cycles per point) and a
 *     6 x 6 cosim sweep (robot.depth_m x robot.bevel_deg on s_curve.ini) on
 *     1 and 2 ranks of one thread each: wall time of the sweep (sweep.json)
 *     and of the whole job (mpirun to exit), parallel efficiency, and whether
 *     the two sweep.csv are byte-identical;
 *  2. the per-point CPU cost of each sweep measured in one process (mean,
 *     largest, coefficient of variation: the imbalance a dynamic schedule
 *     absorbs); CPU time, so that a loaded machine does not inflate it;
 *  3. rank 0's master time per point the other ranks computed (receive the
 *     result, record it, reply with the next index: sweep.json master_busy_s),
 *     CPU time, which bounds the points per second one master can serve; the launch
 *     cost of a job; and the cost per point of writing sweep.csv on rank 0
 *     (the gather at the end).
 * Options: --quick (a 20 x 20 map of 100 cycles, a 3 x 3 cosim sweep), --json FILE. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "sweep.h"
#include "sweep_internal.h"

#ifndef BW_SOURCE_DIR
#define BW_SOURCE_DIR "."
#endif

static char dir[256];
static char err[2048];

static int write_text(const char *name, const char *text, char *path, size_t len) {
  snprintf(path, len, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp) return 1;
  fputs(text, fp);
  return fclose(fp) != 0;
}

/* run `burrow sweep` (under mpirun with np ranks; np = 0: no mpirun);
 * the job's wall time, the sweep's wall time from sweep.json */
static double master_busy_s, points_by_other_ranks;

static double json_number(const char *buf, const char *key) {
  char k[64];
  snprintf(k, sizeof k, "\"%s\":", key);
  const char *w = strstr(buf, k);
  return w ? strtod(w + strlen(k), NULL) : NAN;
}

static int run_sweep(const char *ini, int np, const char *out, double *job_s, double *sweep_s) {
  char cmd[2048];
  if (np > 0)
    snprintf(cmd, sizeof cmd, "%s --oversubscribe --bind-to none -np %d %s sweep %s --threads 1 --quiet --out %s/%s",
             BW_MPIEXEC, np, BW_BURROW, ini, dir, out);
  else
    snprintf(cmd, sizeof cmd, "%s sweep %s --threads 1 --quiet --out %s/%s", BW_BURROW, ini, dir, out);
  double t0 = bw_bench_now();
  int rc = system(cmd);
  *job_s = bw_bench_now() - t0;
  if (rc != 0) {
    fprintf(stderr, "bench_sweep_mpi: '%s' failed (%d)\n", cmd, rc);
    return 1;
  }
  char path[512], buf[65536];
  snprintf(path, sizeof path, "%s/%s/sweep.json", dir, out);
  FILE *fp = fopen(path, "r");
  size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
  if (fp) fclose(fp);
  buf[n] = '\0';
  *sweep_s = json_number(buf, "wall_time_s");
  master_busy_s = json_number(buf, "master_busy_s");
  points_by_other_ranks = json_number(buf, "points_by_other_ranks");
  return 0;
}

static int same_csv(const char *a, const char *b) {
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "cmp -s %s/%s/sweep.csv %s/%s/sweep.csv", dir, a, dir, b);
  return system(cmd) == 0;
}

/* the sweep of a file, or NULL (the reason on stderr) */
static bw_sweep *load_sweep(const char *ini) {
  bw_sweep *sw = malloc(sizeof *sw);
  if (sw && bw_sweep_load(ini, sw, err, sizeof err) == BW_OK) return sw;
  fprintf(stderr, "bench_sweep_mpi: %s\n", sw ? err : "out of memory");
  free(sw);
  return NULL;
}

/* CPU time of this thread: a point's cost on a core of its own, whatever
 * else the machine runs */
static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* per-point CPU costs in this process: mean, max, coefficient of variation */
static int point_costs(const char *ini, double *mean, double *max, double *cv, int *npoints) {
  bw_sweep *sw = load_sweep(ini);
  if (!sw) return 1;
  double s = 0, s2 = 0, mx = 0;
  for (int p = 0; p < sw->npoints; ++p) {
    bw_sweep_result r;
    char msg[1024];
    double t0 = cpu_now();
    bw_sweep_eval(sw, p, NULL, &r, msg, sizeof msg);
    double t = cpu_now() - t0;
    s += t;
    s2 += t * t;
    mx = fmax(mx, t);
  }
  *npoints = sw->npoints;
  *mean = s / sw->npoints;
  *max = mx;
  *cv = sqrt(fmax(0.0, s2 / sw->npoints - *mean * *mean)) / *mean;
  free(sw);
  return 0;
}

/* rank 0's cost of writing sweep.csv, per point */
static double csv_cost(const char *ini) {
  bw_sweep *sw = load_sweep(ini);
  if (!sw) return NAN;
  bw_sweep_result *res = calloc((size_t)sw->npoints, sizeof *res);
  for (int p = 0; res && p < sw->npoints; ++p)
    for (int m = 0; m < sw->model->nmetric; ++m) res[p].metric[m] = 0.1234567890123 * (p + m);
  char path[512];
  snprintf(path, sizeof path, "%s/csv_cost.csv", dir);
  double best = INFINITY;
  for (int r = 0; res && r < 3; ++r) {
    double t0 = cpu_now();
    bw_sweep_write_csv(sw, res, path, err, sizeof err);
    best = fmin(best, cpu_now() - t0);
  }
  double n = sw->npoints;
  free(res);
  free(sw);
  return best / n;
}

/* rank 0's cost of taking a result through the feed and appending its
 * record line, per point, one thread (no contention, no messages) */
static double record_cost(const char *ini) {
  bw_sweep *sw = load_sweep(ini);
  if (!sw) return NAN;
  bw_sweep_result *res = calloc((size_t)sw->npoints, sizeof *res);
  char rec[512];
  snprintf(rec, sizeof rec, "%s/cost.record", dir);
  bw_sweep_opts o = bw_sweep_opts_default();
  o.record = rec;
  bw_sweep_local L;
  double t = NAN;
  if (res && bw_sweep_local_begin(&L, sw, &o, res, NULL, err, sizeof err) == BW_OK) {
    bw_sweep_result r;
    memset(&r, 0, sizeof r);
    for (int m = 0; m < sw->model->nmetric; ++m) r.metric[m] = 0.1234567890123 * (m + 1);
    const double t0 = cpu_now();
    for (int p = 0; p < sw->npoints; ++p) bw_sweep_local_next(&L, p, &r, 1);
    t = (cpu_now() - t0) / sw->npoints;
    bw_sweep_local_end(&L, err, sizeof err);
  }
  bw_sweep_record_remove(rec);
  free(res);
  free(sw);
  return t;
}

typedef struct {
  const char *name, *what;
  char ini[512];
} sweep_case;

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv);
  if (getuid() == 0) { /* OpenMPI refuses root without these */
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  snprintf(dir, sizeof dir, "/tmp/bench_sweep_mpi.XXXXXX");
  if (!mkdtemp(dir)) return 1;
  const int nf = quick ? 20 : 60, cycles = quick ? 100 : 500, nc = quick ? 3 : 6;
  char text[2048];
  sweep_case cases[2] = {{"sweep_mpi_thrust_map", "", ""}, {"sweep_mpi_cosim", "", ""}};
  snprintf(text, sizeof text,
           "[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 1:20:%d\naxis.2 = actuator.fmax_n: "
           "0.2:5:%d\n[sim]\ncycles = %d\nskip_cycles = %d\n[output]\nplots = false\n",
           nf, nf, cycles, cycles / 5);
  if (write_text("map.ini", text, cases[0].ini, sizeof cases[0].ini)) return 1;
  snprintf(text, sizeof text,
           "[sweep]\nmodel = cosim\nbase = %s/scenarios/s_curve.ini\naxis.1 = robot.depth_m: "
           "0.03:0.065:%d\naxis.2 = robot.bevel_deg: 20:60:%d\n[sim]\nduration_s = %g\n[cosim]\n"
           "snapshot_every = 0\n[output]\nplots = false\n",
           BW_SOURCE_DIR, nc, nc, quick ? 0.5 : 2.0);
  if (write_text("cosim.ini", text, cases[1].ini, sizeof cases[1].ini)) return 1;
  char note[256];
  int all_same = 1;
  for (int c = 0; c < 2; ++c) {
    double job[3], sweep[3];
    char o1[64], o2[64];
    snprintf(o1, sizeof o1, "%s_1", cases[c].name);
    snprintf(o2, sizeof o2, "%s_2", cases[c].name);
    if (run_sweep(cases[c].ini, 1, o1, &job[1], &sweep[1]) ||
        run_sweep(cases[c].ini, 2, o2, &job[2], &sweep[2]))
      return 1;
    const double busy = master_busy_s, remote = points_by_other_ranks;
    const int same = same_csv(o1, o2);
    all_same &= same;
    double mean, max, cv;
    int np;
    if (point_costs(cases[c].ini, &mean, &max, &cv, &np)) return 1;
    snprintf(note, sizeof note, "%d points, 1 thread per rank", np);
    bw_bench_record(&b, cases[c].name, "sweep wall time, 1 rank", sweep[1], "s", 1, note);
    bw_bench_record(&b, cases[c].name, "sweep wall time, 2 ranks", sweep[2], "s", 1, note);
    bw_bench_record(&b, cases[c].name, "parallel efficiency, 2 ranks", sweep[1] / (2 * sweep[2]),
                    "-", 1, "sweep phase (sweep.json wall_time_s)");
    bw_bench_record(&b, cases[c].name, "job wall time, 1 rank", job[1], "s", 1,
                    "mpirun start to exit: launch, load, run, outputs");
    bw_bench_record(&b, cases[c].name, "job wall time, 2 ranks", job[2], "s", 1,
                    "mpirun start to exit: launch, load, run, outputs");
    bw_bench_record(&b, cases[c].name, "parallel efficiency of the job, 2 ranks",
                    job[1] / (2 * job[2]), "-", 1, "launch and outputs included");
    bw_bench_record(&b, cases[c].name, "sweep.csv identical, 1 and 2 ranks", same, "bool", 1, "cmp");
    snprintf(note, sizeof note, "2 ranks: receive, record, reply; %.0f points by rank 1", remote);
    bw_bench_record(&b, cases[c].name, "master CPU time per remote point", 1e6 * busy / remote, "us",
                    (int)remote, note);
    bw_bench_record(&b, cases[c].name, "CPU cost per point, mean", 1e3 * mean, "ms", np, "one process");
    bw_bench_record(&b, cases[c].name, "CPU cost per point, largest", 1e3 * max, "ms", np, "one process");
    bw_bench_record(&b, cases[c].name, "CPU cost per point, coefficient of variation", cv, "-", np,
                    "std / mean");
  }
  double jl, sl;
  snprintf(text, sizeof text,
           "[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 1:20:2\n[sim]\ncycles = 1\n"
           "skip_cycles = 0\n[output]\nplots = false\n");
  char tiny_ini[512];
  if (write_text("tiny.ini", text, tiny_ini, sizeof tiny_ini)) return 1;
  if (run_sweep(tiny_ini, 2, "tiny", &jl, &sl)) return 1;
  bw_bench_record(&b, "sweep_mpi_launch", "job wall time of a 2-point sweep, 2 ranks", jl, "s", 1,
                  "mpirun launch, MPI_Init, load, finalize");
  bw_bench_record(&b, "sweep_mpi_master", "record a result and hand out the next, CPU per point",
                  1e6 * record_cost(cases[0].ini), "us", 1, "one thread, no messages, no contention");
  bw_bench_record(&b, "sweep_mpi_gather", "rank 0 writing sweep.csv, CPU per point",
                  1e6 * csv_cost(cases[0].ini), "us", 3, "thrust map rows (11 columns)");
  bw_bench_close(&b);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "bench_sweep_mpi: could not remove %s\n", dir);
  return all_same ? 0 : 1;
}
