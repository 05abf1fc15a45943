/* cosim/app/sweep.h — parameter sweeps: a grid of independent points.
 *
 * A point is identified by its grid index and fully described by its resolved
 * scenario; its result depends on nothing else. The executor maps indices to
 * results (OpenMP threads), results are stored by index so the CSV is the
 * same whatever ran them, and finished points are recorded so an interrupted
 * sweep resumes instead of starting over. */
#ifndef BW_SWEEP_H
#define BW_SWEEP_H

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
  BW_POINT_OK = 0,       /* metrics valid */
  BW_POINT_STUCK = 1,    /* metrics valid, the robot never moved */
  BW_POINT_DIVERGED = 2, /* no metric is reported */
  BW_POINT_FAILED = 3    /* the run failed for another reason */
} bw_point_status;

typedef struct {
  int status;                            /* bw_point_status */
  double metric[BW_SWEEP_MAX_METRICS];   /* in the model's metric order */
} bw_sweep_result;

/* a model a sweep can run: its metrics and its evaluation of one point */
typedef struct {
  const char *name;                          /* "thrust", ... */
  int nmetric;
  const char *metric[BW_SWEEP_MAX_METRICS];  /* metric names (with unit suffixes) */
  /* evaluate one point; thread-safe; BW_OK with res->status set */
  bw_status (*eval)(const bw_spec *point, bw_sweep_result *res, char *err, size_t errlen);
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

/* run every point not yet in the record file (may be NULL: no resume) with
 * nthreads workers (0 = all cores); results[npoints]. progress: show a
 * progress line on stderr (terminal or forced) */
bw_status bw_sweep_run(const bw_sweep *sw, int nthreads, const char *record_path, int progress,
                       bw_sweep_result *results, int *nresumed, char *err, size_t errlen);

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
