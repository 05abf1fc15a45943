/* app/output/include/output.h — result files: CSV with a units header, JSON, PNG plots,
 * progress on a terminal. Every file is written under a temporary name and
 * renamed when complete. */
#ifndef BW_OUTPUT_H
#define BW_OUTPUT_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "core.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* join dir and name into buf */
void bw_path_join(char *buf, size_t len, const char *dir, const char *name);

/* write a cJSON tree (pretty-printed, trailing newline) atomically */
bw_status bw_json_write(const cJSON *root, const char *path, char *err, size_t errlen);
/* a whole file as a NUL-terminated string (free it); NULL with BW_EIO (cannot
 * open or read) or BW_ENOMEM in err */
char *bw_read_text(const char *path, char *err, size_t errlen);

/* the full resolved scenario as a JSON object {section: {key: value}} */
cJSON *bw_spec_to_json(const bw_spec *s);

/* add a number; non-finite values become null (JSON has no NaN) */
cJSON *bw_json_num(cJSON *obj, const char *name, double v);

/* ---- plots (PLplot, pngcairo). Not thread-safe: plot from one thread. ---- */
typedef struct {
  const double *x, *y; /* n points */
  int n;
  const char *label;   /* legend text (NULL = no legend entry) */
  int color;           /* PLplot cmap0 index: 1 red, 3 green, 9 blue, 15 black ... */
  int style;           /* 0 line, 1 points, 2 dashed line, 3 markers (open circles) */
} bw_series;

typedef struct {
  const char *title, *xlabel, *ylabel;
  int equal_aspect;    /* 1: same scale on both axes (paths) */
  int width_px, height_px; /* 0 = 900 x 650 */
  double min_yspan;    /* bw_plot_lines: the ordinate spans at least this much, centred
                          on the data, in its units (0: the data's range): a path's
                          depth noise of microns is not drawn across the whole panel */
} bw_plot_def;

/* one panel of line series; a legend of the labelled series (if more than one)
 * where bw_plot_legend_place puts it */
bw_status bw_plot_lines(const char *path, const bw_plot_def *d, const bw_series *s, int ns,
                        char *err, size_t errlen);

/* where bw_plot_lines puts a legend box w x h (fractions of the window's
 * width and height) among the series s in the window win (xlo, xhi, ylo, yhi):
 * the inside corner (0 top right, 1 top left, 2 bottom right, 3 bottom left)
 * that hides the least of them, points and markers before lines, a line
 * counting each segment that crosses the corner, top right first when tied.
 * When every corner hides some and grow is set, the window's top is raised
 * (*yhi) until the box above the data hides nothing, and the corner is 0
 * (not for a box half the window's height or more: the data would be
 * squeezed below it); otherwise *yhi = win[3]. A degenerate window or box
 * (not finite, not positive) gives corner 0 and *yhi = win[3]. */
int bw_plot_legend_place(const bw_series *s, int ns, const double win[4], double w, double h,
                         int grow, double *yhi);

/* a line series in 3D (x, y, z: n points each) */
typedef struct {
  const double *x, *y, *z;
  int n;
  const char *label;
  int color, style;    /* as bw_series (style 1 is drawn as a line) */
} bw_series3;

/* one 3D perspective panel (PLplot plw3d, plline3): the series in a cube of
 * equal scale on the three axes, seen from altitude alt_deg and azimuth
 * az_deg, each start marked */
bw_status bw_plot_lines3d(const char *path, const bw_plot_def *d, const char *zlabel,
                          const bw_series3 *s, int ns, double alt_deg, double az_deg, char *err,
                          size_t errlen);

/* filled contour map of z (nx x ny, z[i * ny + j] at x[i], y[j]) on a
 * diverging blue-white-red scale, white at 0, each sign's half scaled to
 * that sign's extreme (so both signs show whatever their sizes), the zero
 * contour drawn, and points with mark[i * ny + j] = 1 (stalled) or 2
 * (diverged or failed) shown as symbols
 * (mark may be NULL); non-finite z are left blank */
bw_status bw_plot_map(const char *path, const bw_plot_def *d, const double *x, int nx,
                      const double *y, int ny, const double *z, const unsigned char *mark,
                      const char *zlabel, char *err, size_t errlen);

/* ---- progress on stderr ---- */
typedef struct {
  double total;      /* simulated seconds (or points) to do */
  double start_wall; /* wall clock at start, s */
  double last_wall;  /* last redraw */
  int enabled;       /* terminal, or forced */
  int shown;         /* something was drawn (needs a final newline) */
  const char *unit;  /* "s" or "points" */
} bw_progress;

/* enabled when stderr is a terminal or force; shows nothing for the first 2 s */
void bw_progress_begin(bw_progress *p, double total, const char *unit, int force);
void bw_progress_update(bw_progress *p, double done);
void bw_progress_end(bw_progress *p);

#ifdef __cplusplus
}
#endif
#endif
