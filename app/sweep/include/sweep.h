/* app/sweep/include/sweep.h — parameter sweeps: a grid of independent points.
 *
 * A point is identified by its grid index and fully described by its resolved
 * scenario; its result depends on nothing else. The executor maps indices to
 * results (OpenMP threads), results are stored by index so the CSV is the
 * same whatever ran them, and finished points are recorded so an interrupted
 * sweep resumes instead of starting over. */
#ifndef BW_SWEEP_H
#define BW_SWEEP_H

#include <signal.h>

#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BW_SWEEP_MAX_AXES 4
#define BW_SWEEP_MAX_METRICS 16

typedef struct {
  int key;                 /* index into the key table */
  double start, stop;      /* inclusive range, key units */
  int count;               /* number of points */
  int log;                 /* logarithmic spacing */
  int line;                /* line of the sweep file that defined it */
} bw_sweep_axis;

/* what a model reports for one point */
typedef enum {
  BW_POINT_OK = 0,        /* metrics valid, the robot moved forward overall */
  BW_POINT_STALLED = 1,   /* metrics valid, the robot never moved (thrust: never slid;
                             runs: below BW_STALL_SPEED_M_S on average) */
  BW_POINT_DIVERGED = 2,  /* no metric is reported */
  BW_POINT_FAILED = 3,    /* the run failed for another reason */
  BW_POINT_BREACHED = 4,  /* metrics valid up to where the robot left the sand */
  BW_POINT_LEFT = 5,      /* metrics valid up to where the robot left the container */
  BW_POINT_BACKWARD = 6,  /* metrics valid, the robot went backward overall */
  BW_POINT_NSTATUS = 7
} bw_point_status;

/* "ok", "stalled", "diverged", "failed", "breached", "left_container",
 * "backward" (sweep.csv's status column and sweep.json's counts) */
const char *bw_point_status_name(int status);
/* "N ok, N stalled, N diverged, N failed" and the other statuses where not 0 */
void bw_point_counts(const int count[BW_POINT_NSTATUS], char *buf, size_t len);

typedef struct {
  int status;                            /* bw_point_status */
  double metric[BW_SWEEP_MAX_METRICS];   /* in the model's metric order */
} bw_sweep_result;

/* a model a sweep can run: its metrics and its evaluation of one point */
typedef struct {
  const char *name;                          /* "thrust", ... */
  int nmetric;
  const char *metric[BW_SWEEP_MAX_METRICS];  /* metric names (with unit suffixes) */
  /* evaluate one point; thread-safe; BW_OK with res->status set.
   * stop (may be NULL): once set, a long point (cosim, reduced) stops and
   * returns BW_EINTERRUPTED, which is no result; a thrust point finishes */
  bw_status (*eval)(const bw_spec *point, volatile sig_atomic_t *stop, bw_sweep_result *res,
                    char *err, size_t errlen);
  /* build the point's model without running it (the thrust model's def, the
   * reduced pipeline's def with its turn table, the co-simulation's model):
   * what eval would refuse before it runs, refused before the sweep makes its
   * output folder */
  bw_status (*check)(const bw_spec *point, char *err, size_t errlen);
  /* the memory one point's run is estimated to need, bytes (the maps, meshes
   * and samples bw_spec_check_budget counts; 0 when it needs none to speak
   * of): what a sweep multiplies by its threads */
  double (*need)(const bw_spec *point);
} bw_sweep_model;

typedef struct {
  const bw_sweep_model *model;
  char base[512];             /* base scenario file ("" = defaults) */
  int naxis;
  bw_sweep_axis axis[BW_SWEEP_MAX_AXES];
  int nsel;                   /* metrics recorded: indices into model->metric */
  int sel[BW_SWEEP_MAX_METRICS];
  int npoints;                /* product of the axis counts */
  bw_spec spec;               /* base scenario with the sweep file's overrides */
  char path[512];             /* the sweep file */
} bw_sweep;

/* the models sweeps can run, and a lookup by name (NULL if unknown) */
const bw_sweep_model *bw_sweep_models(int *n);

/* parse a sweep file ([sweep] with model, base, axis.N, metrics; other
 * sections override the base scenario). Errors name file:line. */
bw_status bw_sweep_load(const char *path, bw_sweep *sw, char *err, size_t errlen);

/* the value of axis a at its index i */
double bw_sweep_axis_value(const bw_sweep_axis *a, int i);

/* the grid indices of point p (last axis fastest) */
void bw_sweep_unravel(const bw_sweep *sw, int p, int *idx);

/* the resolved scenario of point p */
bw_status bw_sweep_point(const bw_sweep *sw, int p, bw_spec *out, char *err, size_t errlen);

/* the threads a sweep may run at once within its memory: threads runs of
 * the points' largest estimate (bw_sweep_model.need, over the first 100000
 * points; a point that does not fit alone is left out: its own budget check
 * makes it a failed point) must fit in budget_bytes. *fit: threads, or fewer
 * (at least 1); *worst_bytes and *worst_point: that estimate and its point.
 * 0 when no point fits alone. */
int bw_sweep_threads_in_memory(const bw_sweep *sw, int threads, double budget_bytes, int *fit,
                               double *worst_bytes, int *worst_point);

/* point p's model built and freed (bw_sweep_model.check), its message
 * naming the point: BW_EINPUT and the like when the model refuses it */
bw_status bw_sweep_check_point(const bw_sweep *sw, int p, char *err, size_t errlen);

/* how a process runs its part of a sweep */
typedef struct {
  int threads;         /* worker threads (0 = every core the process may use) */
  const char *record;  /* resume record (NULL = none): see bw_sweep_record_name */
  int shard, nshard;   /* run the points p with p % nshard == shard (nshard 1: all) */
  int progress;        /* progress line on stderr (terminal or forced) */
  volatile sig_atomic_t *stop; /* NULL or a flag (SIGINT): once set no point is handed
                                * out, points in flight finish or stop (see eval) */
} bw_sweep_opts;

/* worker threads for nthreads (0 = every core this process may use) */
int bw_sweep_threads(int nthreads);

/* one process, every point, no record, threads from sim.threads */
bw_sweep_opts bw_sweep_opts_default(void);

/* run this shard's points not yet in the record with o->threads workers;
 * results[npoints] (only this shard's points are set). A point that fails is
 * recorded as failed and never run again from this record. BW_EINTERRUPTED
 * when o->stop stopped it before every point was done ("interrupted after N
 * of M points (K this run)"; the points stopped in flight are not recorded,
 * the record holds every finished one). BW_EINPUT when
 * the record belongs to another sweep; BW_EIO when it is locked by another
 * process or cannot be written. */
bw_status bw_sweep_run(const bw_sweep *sw, const bw_sweep_opts *o, bw_sweep_result *results,
                       int *nresumed, char *err, size_t errlen);

/* the sweep's identity (FNV-1a): model, resolved base scenario with
 * obstacles, axes. A record resumes only the sweep with the same hash. */
unsigned long long bw_sweep_hash(const bw_sweep *sw);

/* the record of shard K of N in dir ("sweep.record" for N = 1) */
void bw_sweep_record_name(char *buf, size_t len, const char *dir, int shard, int nshard);

/* delete a record (and its lock) once the sweep's outputs are written */
void bw_sweep_record_remove(const char *path);

/* fill results from the complete shard records (sweep-shard-K-of-N.record)
 * found in dirs; *nshard = N. BW_EINPUT naming the shard when one is missing,
 * incomplete, of another sweep, or two copies of it disagree. */
bw_status bw_sweep_merge(const bw_sweep *sw, const char *const *dirs, int ndirs,
                         bw_sweep_result *results, int *nshard, char *err, size_t errlen);

/* ---- MPI (sweep_mpi.c): every function is collective over the ranks ---- */

/* a description of the MPI library built in ("Open MPI v4.1.4"), or NULL */
const char *bw_sweep_mpi_library(void);

/* the number of ranks an MPI launcher (mpirun, srun) started this process
 * among, read from its environment; 0 when not started by one */
int bw_sweep_mpi_launched(void);

/* MPI_Init_thread; *rank, *size. BW_EINPUT when built without MPI */
bw_status bw_sweep_mpi_init(int *rank, int *size, char *err, size_t errlen);
void bw_sweep_mpi_finalize(void);

/* the largest of v over all ranks */
int bw_sweep_mpi_max(int v);

/* rank 0's value of v on every rank */
int bw_sweep_mpi_bcast(int v);

/* does every rank have the same v (e.g. the sweep's hash) */
int bw_sweep_mpi_agree(unsigned long long v);

/* bw_sweep_run over every rank: rank 0 hands point indices out one at a time
 * to the worker threads of every rank (its own included), receives each
 * result as it finishes and records it; results (rank 0 only; NULL elsewhere)
 * and *nresumed and *stats (may be NULL) on rank 0. The status is the same on every rank. */
typedef struct {
  int remote_points;   /* points computed by the other ranks */
  double master_busy_s; /* CPU time of rank 0's master receiving, recording, replying */
} bw_sweep_mpi_stats;
bw_status bw_sweep_run_mpi(const bw_sweep *sw, const bw_sweep_opts *o, bw_sweep_result *results,
                           int *nresumed, bw_sweep_mpi_stats *stats, char *err, size_t errlen);

/* write sweep.csv (grid order, %.17g) atomically */
bw_status bw_sweep_write_csv(const bw_sweep *sw, const bw_sweep_result *results,
                             const char *path, char *err, size_t errlen);

/* can the sweep be drawn: 1 axis of >= 2 points, or a first two axes of >= 2 each */
int bw_sweep_plottable(const bw_sweep *sw);

/* plot: 1-D line of the first selected metric, 2-D contour map of it */
bw_status bw_sweep_plot(const bw_sweep *sw, const bw_sweep_result *results, const char *path,
                        char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
