/* cosim/coupling.h — the co-simulation: the robot in the engine, the granular
 * medium integrated over its surface every step, the disturbed-soil map
 * (docs/cosim.md).
 *
 * Each step of bw_cosim_run, in this order:
 *   1. the actuators set the internal forces (bw_robot_pre_step);
 *   2. shell and tip facets go to the world with their poses and twists and the
 *      medium returns each body's wrench and axial resistance (bw_medium_eval);
 *   3. the shell's stick rows get the bounds (axial: the medium's resistance,
 *      which is also the kinetic resistance; lateral and angular: holding
 *      bounds) and the bodies the drive wrench (bw_robot_set_stick,
 *      bw_robot_add_wrench); the engine steps with stick/slip in its LCP
 *      (bw_robot_step);
 *   4. the disturbed-soil map follows the shell once it moved a voxel;
 *   5. samples at sim.sample_hz.
 * The model (spec, meshes, medium) is fixed at create; a run owns its world
 * and map, so runs on different threads are independent and bit-identical to
 * serial ones. */
#ifndef BW_COUPLING_H
#define BW_COUPLING_H

#include <signal.h>
#include <stddef.h>

#include "core.h"
#include "media.h"
#include "robot.h"
#include "run.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bw_cosim bw_cosim;

/* one medium-facing part of the robot at a snapshot */
typedef struct {
  const char *name;            /* "shell" or "tip" */
  const bw_mesh *mesh;         /* body-frame mesh */
  bw_pose pose;                /* body frame -> world */
  const double *facet_force_n; /* per-facet medium force, world, N (nfacet x 3) */
} bw_cosim_part;

/* what a snapshot callback sees (valid during the call only) */
typedef struct {
  double t_s;       /* simulated time, s */
  int sample;       /* index of the sample it belongs to */
  int npart;        /* 2: shell, tip */
  bw_cosim_part part[2];
} bw_cosim_snapshot;

/* optional callbacks of a run; every member may be NULL / 0 */
typedef struct {
  void *user;                     /* passed to every callback */
  /* after sample i was written into traj; a status other than BW_OK ends the
   * run with that status */
  bw_status (*sample)(void *user, const bw_traj *traj, int i);
  /* about every 1 % of the run and at its end: simulated time t_s of t_end_s */
  void (*progress)(void *user, double t_s, double t_end_s);
  /* every snapshot_every samples (from sample 0); 0 = none */
  int snapshot_every;
  bw_status (*snapshot)(void *user, const bw_cosim_snapshot *snap);
  /* checked every step: non-zero ends the run with BW_EINTERRUPTED */
  volatile sig_atomic_t *stop;
} bw_cosim_hooks;

/* wall time by phase over the steps run so far, s */
typedef struct {
  long steps;
  double medium_s;    /* facet kernel: wrenches and bounds */
  double engine_s;    /* actuators, stick rows, engine step(s) */
  double disturbed_s; /* disturbed-soil map */
  double output_s;    /* samples, hooks */
  double total_s;
} bw_cosim_profile;

/* Build a co-simulation from a resolved scenario: the engine world (dt =
 * sim.dt_s, gravity -medium.gravity_m_s2 along z), the robot (masses,
 * springs, stop side, solenoid, roll schedule / spin / duty, geometry meshed
 * at cosim.mesh_edge_m, or robot.mesh + robot.tip_mesh) with its axis along
 * +x at robot.depth_m below medium.surface_z_m, the medium and the disturbed
 * map (cosim.disturbed_res_m). cosim.check_1d builds the 1-D check mode with
 * the reduced model's drag (bw_spec_thrust_def). Calls bw_engine_init (undone
 * by bw_cosim_free). *out is NULL on failure; BW_EINPUT names the key. */
bw_status bw_cosim_create(const bw_spec *s, bw_cosim **out, char *err, size_t errlen);

/* free everything create made; NULL ok */
void bw_cosim_free(bw_cosim *c);

/* Run sim.duration_s at sim.dt_s from the built state (once per bw_cosim).
 * traj is allocated here (free with bw_traj_free, also after an error) and
 * gets a sample at t = 0 and every 1/sim.sample_hz; sum is filled (model
 * "cosim", net displacement = integral of the shell's axial velocity, path
 * fits, disturbed volume, steps, wall time, realtime factor). hooks may be
 * NULL. BW_EDIVERGED (time and body named) and BW_EINTERRUPTED leave traj and
 * sum valid up to the last sample (sum->diverged set for the former). */
bw_status bw_cosim_run(bw_cosim *c, bw_traj *traj, bw_run_summary *sum,
                       const bw_cosim_hooks *hooks, char *err, size_t errlen);

/* the phase timings so far */
void bw_cosim_get_profile(const bw_cosim *c, bw_cosim_profile *out);

/* the disturbed-soil map (for bw_disturbed_write); owned by c */
bw_disturbed *bw_cosim_disturbed(bw_cosim *c);

/* the robot in the world (poses, status, meshes); owned by c */
bw_robot *bw_cosim_robot(bw_cosim *c);

/* the axial stick bounds of the last medium evaluation (shell + tip), N:
 * resistance to forward and to backward motion (before the run: at the
 * initial pose); either pointer may be NULL */
bw_status bw_cosim_axial_bounds(bw_cosim *c, double *fwd_n, double *back_n, char *err,
                                size_t errlen);

/* facets of the meshes the medium sees (shell + tip) */
int bw_cosim_facet_count(const bw_cosim *c);

#ifdef __cplusplus
}
#endif
#endif
