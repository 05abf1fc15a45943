/* cosim/app/run_files.h — a run's files (trajectory.csv, summary.json, plots) */
#ifndef BW_RUN_FILES_H
#define BW_RUN_FILES_H

#include "cosim.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* plots of the path from above and from the side: DIR/<stem>_top.png and
 * DIR/<stem>_side.png, with overlay (may be NULL) drawn beside it; with
 * all_views also from the front (y-z, DIR/<stem>_front.png) and in a 3D
 * perspective (DIR/<stem>_3d.png) */
bw_status bw_run_plot_paths(const char *dir, const char *stem, const bw_spec *s, const bw_traj *t,
                           const bw_traj *overlay, int all_views, char *err, size_t errlen);

/* write trajectory.csv, summary.json and the plots into dir; overlay (may be
 * NULL) is a second trajectory drawn beside the first (e.g. the reduced path) */
bw_status bw_run_write(const char *dir, const bw_spec *s, const bw_traj *t,
                       const bw_run_summary *sum, const bw_traj *overlay, char *err,
                       size_t errlen);

/* the first warning of each kind the run counted, one line each on stderr,
 * prefixed by label (may be NULL) */
void bw_run_print_warnings(const char *label, const bw_run_summary *sum);

#ifdef __cplusplus
}
#endif
#endif
