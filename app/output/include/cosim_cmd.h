/* app/output/include/cosim_cmd.h — running the 3D co-simulation for the command line */
#ifndef BW_COSIM_CMD_H
#define BW_COSIM_CMD_H

#include <signal.h>

#include "cosim.h"
#include "run_files.h"
#include "scenario.h"
#include "spec_defs.h"

/* Run c, the co-simulation of s (bw_spec_cosim_create: built before the
 * output folder is made, so that input it refuses leaves no folder), with a progress line (terminal or forced), VTP
 * snapshots (robot_NNNNNN.vtp + robot.pvd, written on the snapshot writer's
 * thread), path.vtp, obstacles.vtp and disturbed.bt in dir; profile prints
 * the time per step by phase on stderr, prof (may be NULL) receives it. traj
 * and sum are filled (free traj with bw_traj_free, also after an error); on
 * BW_EDIVERGED and BW_EINTERRUPTED they hold what was computed and the files
 * are written. c is freed (also after an error). */
bw_status bw_cosim_command_run(const bw_spec *s, bw_cosim *c, const char *dir, int progress,
                               int profile, volatile sig_atomic_t *stop, bw_traj *traj,
                               bw_run_summary *sum, bw_cosim_profile *prof, char *err,
                               size_t errlen);

#endif
