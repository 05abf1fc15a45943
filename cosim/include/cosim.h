/* cosim/include/cosim.h — the co-simulation library's doorway: the robot in
 * the engine, the granular medium integrated over its surface every step, the
 * disturbed-soil map (docs/cosim.md), on top of the reduced models, their
 * pipeline and the trajectories and summaries both produce (reduced.h,
 * traj.h). It knows no scenario file: a
 * co-simulation is built from a bw_cosim_def.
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
 *   5. samples at def.sample_hz.
 * The model (def, meshes, medium) is fixed at create; a run owns its world
 * and map, so runs on different threads are independent and bit-identical to
 * serial ones. */
#ifndef BW_COSIM_H
#define BW_COSIM_H

#include <signal.h>
#include <stddef.h>

#include "core.h"
#include "engine.h"
#include "media.h"
#include "reduced.h"
#include "robot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bw_cosim bw_cosim;

/* how the robot's weight is carried while it slides under rft (granular RFT
 * has no static part; docs/cosim.md §Weight and depth) */
typedef enum {
  BW_COSIM_WEIGHT_HELD = 0,    /* heave and pitch held by the bed's rows up to their
                                  bounds; the balance is planar (sideslip, yaw) */
  BW_COSIM_WEIGHT_BEARING = 1, /* the bed carries the weight statically up to its
                                  holding bounds; the motion's forces move the robot
                                  in every direction (four unknowns) */
  BW_COSIM_WEIGHT_BALANCE = 2  /* the weight enters the four-unknown balance */
} bw_cosim_weight;

/* the axial row's resistance while the shell slides (docs/cosim.md) */
typedef enum {
  BW_COSIM_AXIAL_PURE = 0, /* the law's resistance to pure axial motion */
  BW_COSIM_AXIAL_TWIST = 1 /* the law's axial resistance at the solved steering twist */
} bw_cosim_axial;

/* names of the modes ("held", ...; "axial", "twist") and their parsers
 * (BW_EINPUT for an unknown name) */
const char *bw_cosim_weight_name(bw_cosim_weight w);
bw_status bw_cosim_weight_parse(const char *name, bw_cosim_weight *out);
const char *bw_cosim_axial_name(bw_cosim_axial a);
bw_status bw_cosim_axial_parse(const char *name, bw_cosim_axial *out);

/* Everything a co-simulation is made of (Box2D style: fill bw_cosim_default(),
 * change what differs, pass to bw_cosim_create, which copies what it keeps). */
typedef struct {
  bw_engine_def engine;   /* dt_s, gravity, the container walls (container) */
  bw_robot_def robot;     /* the robot: shape, masses, actuators, roll, initial pose,
                             check_1d; its gravity_m_s2 should match engine's */
  bw_medium_def medium;   /* the granular medium (bw_medium_init at create) */
  int nobstacle;          /* static obstacles, created in the engine at create */
  const bw_engine_obstacle_def *obstacle; /* nobstacle defs, read at create only */
  /* the loop */
  double duration_s;      /* simulated time, s, > 0 (default 60) */
  double sample_hz;       /* trajectory samples per second, > 0 (default 1000) */
  int medium_every;       /* steps between medium refreshes (axial bounds, drive), >= 1
                             (default 40) */
  double medium_every_deg; /* and whenever the tip's roll moved by this much since the
                             last refresh, deg, > 0 (default 2) */
  int bounds_every;       /* steps between lateral/angular bound refreshes, >= 1
                             (default 400) */
  double hold_n;          /* paper law: lateral holding bound, N, >= 0 (default 100) */
  double hold_nm;         /* paper law: angular holding bound, N m, >= 0 (default 10) */
  double disturbed_res_m; /* disturbed-soil map voxel, m, > 0 (default 0.002) */
  double constraint_length_m; /* L of R = L / tan(phi0) in the segment fits, m, > 0
                                 (default 0.2) */
  bw_cosim_weight weight;     /* default BW_COSIM_WEIGHT_BEARING */
  bw_cosim_axial axial_resistance; /* default BW_COSIM_AXIAL_PURE */
} bw_cosim_def;

/* the defaults: bw_engine_default with the scenario's default dt_s (5e-4 s),
 * bw_robot_default, bw_medium_default (gravity 9.81 everywhere), no
 * obstacles, the loop settings above (the scenario keys' defaults) */
bw_cosim_def bw_cosim_default(void);

/* which part of a def a failed bw_cosim_create refused (for callers that map
 * def fields back to their own inputs) */
typedef enum {
  BW_COSIM_DEF_NONE = 0,
  BW_COSIM_DEF_ENGINE,    /* engine (e.g. dt_s) */
  BW_COSIM_DEF_MEDIUM,    /* medium */
  BW_COSIM_DEF_OBSTACLE,  /* obstacle[*index] */
  BW_COSIM_DEF_ROBOT,     /* robot */
  BW_COSIM_DEF_LOOP,      /* a loop setting */
  BW_COSIM_DEF_DISTURBED  /* disturbed_res_m */
} bw_cosim_def_part;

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
  double post_s;      /* after the step: steering projection, warnings, breach check */
  double disturbed_s; /* disturbed-soil map (bw_disturbed_track alone) */
  double output_s;    /* samples, hooks */
  double total_s;
} bw_cosim_profile;

/* Build a co-simulation from d: the engine world (d->engine), the obstacles,
 * the robot (d->robot; robot.check_1d builds the 1-D check mode with its
 * check bounds), the medium and the disturbed map. Calls bw_engine_init
 * (undone by bw_cosim_free). *out is NULL on failure, and then *part (may be
 * NULL) says which part of d was refused and *index (may be NULL) which
 * obstacle. */
bw_status bw_cosim_create(const bw_cosim_def *d, bw_cosim **out, bw_cosim_def_part *part,
                          int *index, char *err, size_t errlen);

/* free everything create made; NULL ok */
void bw_cosim_free(bw_cosim *c);

/* Run def.duration_s at engine.dt_s from the built state (once per bw_cosim).
 * traj is allocated here (free with bw_traj_free, also after an error) and
 * gets a sample at t = 0 and every 1/def.sample_hz; sum is filled (model
 * "cosim", net displacement = integral of the shell's axial velocity, path
 * fits, disturbed volume, steps, wall time, realtime factor). hooks may be
 * NULL. BW_EDIVERGED (time and body named) and BW_EINTERRUPTED leave traj and
 * sum valid up to the last sample (sum->diverged set for the former). A robot
 * whose axis leaves the sand (a point of it above medium.surface_z_m) ends the
 * run there with BW_OK and sum->stopped set ("breached the surface at t = ...
 * s"), traj valid up to then. */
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

/* The steering balance at the current state (before a run: the start pose,
 * the tip at the roll's first angle), solved cold in the def's weight mode for
 * forward (backward = 0) or backward motion: r = (s2, s3, k2, k3), sideslip
 * along e2, e3 and turn rates about e2, e3 per unit axial speed (held: s3 =
 * k2 = 0), and |G| the balance's residual there (N). rft only (BW_EINPUT
 * otherwise). The nose turns toward k3 e2 - k2 e3 per metre slid. */
bw_status bw_cosim_steer_now(bw_cosim *c, int backward, double r[4], double *residual_n,
                             char *err, size_t errlen);

/* The same balance (forward motion) as a row of the tabulated needle model
 * (kinematics.h): the lateral velocity of the shell origin (the rear face
 * centre) per unit axial speed along the shell's body y and z, s2 - x_ref k3 and
 * s3 + x_ref k2 with x_ref the balance's reference point on the axis, and the
 * turn rates (k2, k3) about body y, z. row->psi_rad is the tip's roll now,
 * row->speed 1 (the balance says nothing about the axial speed). */
bw_status bw_cosim_steer_row(bw_cosim *c, bw_needle_twist *row, double *residual_n, char *err,
                             size_t errlen);

/* facets of the meshes the medium sees (shell + tip) */
int bw_cosim_facet_count(const bw_cosim *c);

#ifdef __cplusplus
}
#endif
#endif
