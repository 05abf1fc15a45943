/* app/output/include/cosim_cmd.h — running the 3D co-simulation for the command line */
#ifndef BW_COSIM_CMD_H
#define BW_COSIM_CMD_H

#include <signal.h>

#include "cosim.h"
#include "run_files.h"
#include "scenario.h"
#include "spec_defs.h"

/* Run the co-simulation of s with a progress line (terminal or forced), VTP
 * snapshots (robot_NNNNNN.vtp + robot.pvd, written on the snapshot writer's
 * thread), path.vtp, obstacles.vtp and disturbed.bt in dir; profile prints
 * the time per step by phase on stderr, prof (may be NULL) receives it. traj
 * and sum are filled (free traj with bw_traj_free, also after an error); on
 * BW_EDIVERGED and BW_EINTERRUPTED they hold what was computed and the files
 * are written. */
bw_status bw_cosim_command_run(const bw_spec *s, const char *dir, int progress, int profile,
                               volatile sig_atomic_t *stop, bw_traj *traj, bw_run_summary *sum,
                               bw_cosim_profile *prof, char *err, size_t errlen);

/* the same with the def changed by edit before create (bw_spec_cosim_create_with) */
bw_status bw_cosim_command_run_with(const bw_spec *s, bw_spec_cosim_edit edit, void *user,
                                    const char *dir, int progress, int profile,
                                    volatile sig_atomic_t *stop, bw_traj *traj,
                                    bw_run_summary *sum, bw_cosim_profile *prof, char *err,
                                    size_t errlen);

#endif
