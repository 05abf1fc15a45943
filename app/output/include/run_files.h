/* app/output/include/run_files.h — a run's files (trajectory.csv, summary.json, plots) */
#ifndef BW_RUN_FILES_H
#define BW_RUN_FILES_H

#include <cjson/cJSON.h>

#include "cosim.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the path of the point every path is plotted and compared at
 * (bw_spec_path_point_x: the nose) over t's samples, into x, y, z (t->n each) */
void bw_spec_path_points(const bw_spec *s, const bw_traj *t, double *x, double *y, double *z);

/* plots of the path of the nose (bw_spec_path_points) from above and from the
 * side: DIR/<stem>_top.png and
 * DIR/<stem>_side.png, with overlay (may be NULL) drawn beside it; with
 * all_views also from the front (y-z, DIR/<stem>_front.png) and in a 3D
 * perspective (DIR/<stem>_3d.png) */
bw_status bw_run_plot_paths(const char *dir, const char *stem, const bw_spec *s, const bw_traj *t,
                           const bw_traj *overlay, int all_views, char *err, size_t errlen);
/* the same with the legend's labels of t and of overlay */
bw_status bw_run_plot_paths_as(const char *dir, const char *stem, const bw_spec *s, const bw_traj *t,
                               const char *label, const bw_traj *overlay, const char *overlay_label,
                               int all_views, char *err, size_t errlen);

/* NaN or infinite results are never written as numbers: the trajectory is
 * cut before its first non-finite sample, sum (may be NULL) marked diverged,
 * and BW_EDIVERGED names the time and `what` produced it; BW_OK if all finite */
bw_status bw_traj_check_finite(bw_traj *t, bw_run_summary *sum, const char *what, char *err,
                               size_t errlen);

/* "completed", "diverged" or "interrupted" (summary.json's status) */
const char *bw_run_status_name(const bw_run_summary *sum);
/* the time of the trajectory's last sample, s (summary.json's stopped_at_s) */
double bw_run_stopped_at(const bw_traj *t);

/* write trajectory.csv, summary.json and the plots into dir; overlay (may be
 * NULL) is a second trajectory drawn beside the first (e.g. the reduced path) */
bw_status bw_run_write(const char *dir, const bw_spec *s, const bw_traj *t,
                       const bw_run_summary *sum, const bw_traj *overlay, char *err,
                       size_t errlen);
/* the same with extra (may be NULL; taken over, freed here) added to
 * summary.json under extra_key */
bw_status bw_run_write_extra(const char *dir, const bw_spec *s, const bw_traj *t,
                             const bw_run_summary *sum, const bw_traj *overlay,
                             const char *extra_key, cJSON *extra, char *err, size_t errlen);

/* A run written by bw_run_write read back from dir: trajectory.csv into t
 * (free with bw_traj_free) and from summary.json the model ("cosim", "dem",
 * "reduced": static strings), the mean axial speed, net displacement, path
 * length, depth change, final roll/pitch/yaw and the stop message. BW_EIO
 * when a file is missing, BW_EINPUT naming file and line of a bad one. */
bw_status bw_run_read(const char *dir, bw_traj *t, bw_run_summary *sum, char *err, size_t errlen);

/* the first warning of each kind the run counted, one line each on stderr,
 * prefixed by label (may be NULL) */
void bw_run_print_warnings(const char *label, const bw_run_summary *sum);

/* print a note on stderr when the run stopped early (breached the surface,
 * left the container), went backward overall or stalled (bw_run_progress) */
void bw_run_print_notes(const char *label, const bw_traj *t, const bw_run_summary *sum);

#ifdef __cplusplus
}
#endif
#endif
