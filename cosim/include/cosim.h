/* cosim/include/cosim.h — the co-simulation library's doorway: the robot in
 * the engine, the granular medium integrated over its surface every step, the
 * disturbed-soil map (docs/cosim.md, docs/library.md), on top of the reduced
 * models, their pipeline and the trajectories and summaries both produce
 * (reduced.h, traj.h). It knows no scenario file: a co-simulation is built
 * from a bw_cosim_def.
 *
 * Model and data (MuJoCo's mjModel / mjData): a bw_cosim_model is built once
 * from a def and is read-only afterwards, so any number of bw_cosim_data (one
 * run each: the engine world, the robot's state, the disturbed map, the
 * medium's scratch, the trajectory) may share it, on different threads, with
 * results bit-identical to serial runs. bw_cosim_step advances a data by
 * engine steps; between steps the state can be read and the controls changed
 * (the tip's roll target or spin, the solenoid); bw_cosim_reset returns to the
 * start. bw_cosim_run is the loop over the step for the def's duration.
 *
 * Each engine step, in this order:
 *   1. the actuators set the internal forces (bw_robot_pre_step);
 *   2. the medium provider gives each part's (shell, tip) wrench and, for a
 *      rate-independent law, its axial resistance and holding bounds;
 *   3. the shell's stick rows get the bounds (axial: the medium's resistance,
 *      which is also the kinetic resistance; lateral and angular: holding
 *      bounds) and the bodies the drive wrench (bw_robot_set_stick,
 *      bw_robot_add_wrench); the engine steps with stick/slip in its LCP
 *      (bw_robot_step); a state-dependent medium (a DEM bed) instead gives the
 *      wrench of the present motion, applied explicitly, with no stick rows;
 *   4. the disturbed-soil map follows the shell once it moved a voxel;
 *   5. samples at def.sample_hz. */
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
BW_API const char *bw_cosim_weight_name(bw_cosim_weight w);
BW_API bw_status bw_cosim_weight_parse(const char *name, bw_cosim_weight *out);
BW_API const char *bw_cosim_axial_name(bw_cosim_axial a);
BW_API bw_status bw_cosim_axial_parse(const char *name, bw_cosim_axial *out);

/* ---- the medium as an interface ----
 * The loop asks a medium provider for the wrench on each medium-facing part
 * (shell, tip) and, for rate-independent laws, for the bounds the stick rows
 * hold with. The facet kernel under the def's medium law (paper or rft) is the
 * default provider; another (a DEM bed, a test medium) plugs in through
 * bw_cosim_def.provider without changing the loop. A provider's model part
 * (user) is read-only and shared by all runs; open() makes the per-run
 * instance that its other functions get. Under robot.check_1d a state-
 * dependent provider's wrench acts on the robot on its rail (the rail holds
 * every motion but the axial one and its stick row holds nothing). */
enum {
  BW_COSIM_PART_SHELL = 0, /* the fixed shell without the face it shares with the tip */
  BW_COSIM_PART_TIP = 1,   /* the rotating tip (and fin) */
  BW_COSIM_NPART = 2
};

/* what a provider's run instance is opened with (valid for the run) */
typedef struct {
  const bw_mesh *mesh[BW_COSIM_NPART]; /* medium-facing meshes, body frames */
  const bw_medium_def *medium;         /* the def's medium (surface, gravity, law) */
  bw_disturbed *map;                   /* the run's disturbed-soil map */
  double dt_s;                         /* the engine step, s */
  const double *gravity_m_s2;          /* world gravity (3) */
} bw_medium_setup;

/* capabilities (bits of bw_medium_provider.caps) */
enum {
  BW_MEDIUM_RATE_INDEPENDENT = 1, /* the wrench depends on the pose and the direction of
                                     motion only, so eval answers probe twists: the loop
                                     takes stick bounds, drive and steering from them */
  BW_MEDIUM_STEERS = 2            /* (with RATE_INDEPENDENT) lateral resistance that steers:
                                     the quasi-static steering balance runs (rft) */
};

typedef struct {
  const char *name; /* "kernel", "dem", ... (summary and messages) */
  /* BW_MEDIUM_* bits for this model part */
  unsigned (*caps)(const void *user);
  /* make the run instance (*inst); BW_ENOMEM, or a status naming the failure */
  bw_status (*open)(const void *user, const bw_medium_setup *setup, void **inst, char *err,
                    size_t errlen);
  void (*close)(void *inst); /* NULL-safe */
  /* RATE_INDEPENDENT: part's result at pose for n twists (v of ref, omega; world),
   * moments about ref: n = 0 at rest (tw unused), else out[0..n-1]
   * (n <= BW_MEDIUM_MAX_TWISTS); flags and facet_force_n (nfacet x 3, may be
   * NULL) as bw_medium_eval's, n <= 1 only */
  bw_status (*eval)(void *inst, int part, const bw_pose *pose, int n, const bw_twist *tw,
                    const double ref_m[3], unsigned flags, double *facet_force_n,
                    bw_medium_result *out, char *err, size_t errlen);
  /* RATE_INDEPENDENT | STEERS: the part's static (Coulomb) friction bound at
   * pose, the lithostatic holding a rate-independent law lacks, N (NULL: none) */
  bw_status (*holding)(void *inst, int part, const bw_pose *pose, const double ref_m[3],
                       double *friction_bound_n, char *err, size_t errlen);
  /* state-dependent providers (no RATE_INDEPENDENT): the bed advanced over the
   * coming step [t_s, t_s + dt_s] with the parts at poses pose[] moving with
   * twists tw[] (about ref_m), and the wrench it puts on each part over that
   * step (world, moments about ref_m), applied explicitly */
  bw_status (*advance)(void *inst, double t_s, double dt_s, const bw_pose pose[],
                       const bw_twist tw[], const double ref_m[3],
                       double force_n[][3], double moment_nm[][3], char *err, size_t errlen);
} bw_medium_provider;

/* the default provider: the facet kernel (media.h) under bw_cosim_def.medium's
 * law, with its model part made by the model (bw_cosim_def.provider NULL);
 * for reading its name and caps, not for plugging in by hand */
BW_API const bw_medium_provider *bw_medium_provider_kernel(void);

/* Everything a co-simulation is made of (Box2D style: fill bw_cosim_default(),
 * change what differs, pass to bw_cosim_create, which copies what it keeps). */
typedef struct {
  double gravity_m_s2[3]; /* the run's one gravity, world, m/s^2 (default (0, 0, -9.81)):
                             create sets the engine's gravity to it and the robot's
                             (inner friction) and the medium's g to its length; their own
                             gravity fields are not read. A weightless run (0) keeps the
                             medium def's g, which its stress law needs (> 0) */
  bw_engine_def engine;   /* dt_s, the container walls (container); gravity: above */
  bw_robot_def robot;     /* the robot: shape, masses, actuators, roll, initial pose,
                             check_1d; gravity: above */
  bw_medium_def medium;   /* the granular medium (bw_medium_init at create); g: above */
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
  double disturbed_max_bytes; /* the map may grow to this many bytes (its nodes at
                                 BW_DISTURBED_NODE_BYTES); past it the run stops
                                 with what it has ("stopped"); 0 = no limit (default) */
  double constraint_length_m; /* L of R = L / tan(phi0) in the segment fits, m, > 0
                                 (default 0.2) */
  bw_cosim_weight weight;     /* default BW_COSIM_WEIGHT_BALANCE: the mode the robot in a DEM
                                 bed supports (docs/dem-cosim.md) */
  bw_cosim_axial axial_resistance; /* default BW_COSIM_AXIAL_PURE */
  /* the medium provider: NULL (default) = the facet kernel under medium.law;
   * else provider with its model part provider_user (must outlive the model) */
  const bw_medium_provider *provider;
  const void *provider_user;
} bw_cosim_def;

/* the defaults: bw_engine_default with the scenario's default dt_s (5e-4 s),
 * gravity (0, 0, -9.81), bw_robot_default, bw_medium_default, no
 * obstacles, the loop settings above (the scenario keys' defaults) */
BW_API bw_cosim_def bw_cosim_default(void);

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
  /* counts (machine-independent): medium refreshes, those the tip's roll
   * triggered (cosim.medium_every_deg), steering-balance solves and the
   * medium evaluations the solves made; of the solves, those that ended
   * converged (|G| below 1 mN), those that ended above the kink floor
   * (|G| above 10 mN: not converged), and the warm solves that were trapped
   * there and redone from the cold starts (docs/cosim.md, The solve) */
  long refreshes, roll_refreshes, balance_solves, balance_evals;
  long balance_converged, balance_above_floor, balance_restarts;
} bw_cosim_profile;

/* ---- model and data ---- */
typedef struct bw_cosim_model bw_cosim_model;
typedef struct bw_cosim_data bw_cosim_data;

/* Build a model from d (copied, with the obstacles, their hull points and the
 * mesh paths): the def checked, the medium initialised, the robot built once
 * in a scratch world for its medium-facing meshes and masses. *out is NULL on
 * failure, and then *part (may be NULL) says which part of d was refused and
 * *index (may be NULL) which obstacle. Calls bw_engine_init (undone by
 * bw_cosim_model_free). */
BW_API bw_status bw_cosim_model_create(const bw_cosim_def *d, bw_cosim_model **out,
                                       bw_cosim_def_part *part, int *index, char *err, size_t errlen);
/* NULL ok; every data made from m must be freed first */
BW_API void bw_cosim_model_free(bw_cosim_model *m);
/* the def the model was built from (obstacle and path pointers are the model's copies) */
BW_API const bw_cosim_def *bw_cosim_model_def(const bw_cosim_model *m);

/* a run on model m at its start: its own world, robot, map and medium
 * instance; *out NULL on failure */
BW_API bw_status bw_cosim_data_create(const bw_cosim_model *m, bw_cosim_data **out, char *err,
                                      size_t errlen);
/* the same with the robot starting elsewhere: its shell's origin at pos_m,
 * its orientation quat (w, x, y, z; unit to 1e-9, where a def accepts any
 * non-zero one), the tip's roll def roll (NULL: the model's), at rest: what
 * bw_cosim_data_create gives on the model of a def with those in its robot,
 * bit for bit, without building the model again (meshes, the medium's
 * facets). Only what cosim derives itself follows the pose: a model of the
 * 1-D check (its rail's drag was the def's at its start) or of a
 * state-dependent medium (a bed laid out around the def's start) is refused
 * (BW_EINPUT), as is a pose that is not finite or not a unit quaternion.
 * bw_cosim_reset returns the data to this start. *out NULL on failure. */
BW_API bw_status bw_cosim_data_create_at(const bw_cosim_model *m, const double pos_m[3],
                                         const double quat[4], const bw_roll_def *roll,
                                         bw_cosim_data **out, char *err, size_t errlen);
BW_API void bw_cosim_data_free(bw_cosim_data *d); /* NULL ok */
/* back to the start (t = 0, the def's controls, an empty trajectory and map;
 * a placed data to its own start pose and roll): what bw_cosim_data_create
 * (or bw_cosim_data_create_at) gave; the hooks are kept */
BW_API bw_status bw_cosim_reset(const bw_cosim_model *m, bw_cosim_data *d, char *err, size_t errlen);
/* the run's callbacks and stop flag (copied; NULL: none), for the steps to come */
BW_API void bw_cosim_set_hooks(bw_cosim_data *d, const bw_cosim_hooks *hooks);

/* Up to nsteps engine steps of def.engine.dt_s. The first call records the
 * sample at t = 0 (nsteps = 0 does only that); samples follow every
 * 1/def.sample_hz into the data's trajectory. Fewer steps are taken when the
 * run ends: the duration reached, the robot breached the surface (BW_OK,
 * the summary's stop message), a failure or the stop flag (its status; the
 * trajectory stays valid up to the last sample). After the end it returns
 * BW_OK and does nothing (check bw_cosim_done). */
BW_API bw_status bw_cosim_step(const bw_cosim_model *m, bw_cosim_data *d, long nsteps, char *err,
                               size_t errlen);

/* how a run stands */
typedef enum {
  BW_COSIM_RUNNING = 0,
  BW_COSIM_FINISHED = 1, /* def.duration_s reached */
  BW_COSIM_STOPPED = 2,  /* ended early, validly: breached the surface */
  BW_COSIM_FAILED = 3    /* a step failed (diverged) or was interrupted */
} bw_cosim_run_state;
BW_API bw_cosim_run_state bw_cosim_done(const bw_cosim_data *d);

/* the samples so far (owned by d, valid until the next step, reset or free) */
BW_API const bw_traj *bw_cosim_traj(const bw_cosim_data *d);

/* the summary of the run so far (model "cosim", net displacement = integral
 * of the shell's axial velocity, path fits under the roll actually commanded,
 * disturbed volume, steps, wall time inside the steps, warnings) */
BW_API bw_status bw_cosim_summary(const bw_cosim_model *m, bw_cosim_data *d, bw_run_summary *sum,
                                  char *err, size_t errlen);

/* the state between steps */
typedef struct {
  double t_s;                        /* simulated time, s */
  long step;                         /* engine steps taken */
  bw_cosim_run_state run;
  /* bodies in bw_robot_body order (shell, inner, tip): pose of the body frame
   * (the shell's origin is its rear face centre, trajectory.csv's x, y, z), its
   * orientation as a unit quaternion (w, x, y, z) and its twist (v of the
   * body origin, omega; world) */
  bw_pose pose[BW_ROBOT_NBODY];
  double quat[BW_ROBOT_NBODY][4];
  bw_twist twist[BW_ROBOT_NBODY];
  double rpy_rad[3];                 /* the shell's roll, pitch, yaw (trajectory.csv's) */
  double tip_roll_rad;               /* psi, the tip's roll on the shell, unwrapped */
  double tip_roll_target_rad;        /* the motor's target in the last step */
  bw_robot_state_code stick;         /* stick/slip state of shell and inner mass */
  double rel_m;                      /* s2 - s1: inner mass relative to the shell, m */
  double v_axial_m_s;                /* shell velocity along its axis, m/s */
  double solenoid_n;                 /* eq. (7) force in the last step, N */
  int solenoid_on;                   /* the drive is switched on */
  double slid_m;                     /* distance slid forward so far, m (distance duty) */
  double net_m;                      /* integral of v_axial so far, m */
  /* the medium's wrench on shell and tip (BW_COSIM_PART_*), world, moments
   * about ref_m: a rate-independent law's for the direction of the last
   * step's motion at its last refresh (the axial part included; the stick
   * rows' holding is stick_force_n); a state-dependent provider's for the
   * last step */
  double medium_force_n[BW_COSIM_NPART][3];
  double medium_moment_nm[BW_COSIM_NPART][3];
  double ref_m[3];                   /* the reference point on the axis, world, m */
  double stick_force_n[3];           /* the shell's stick rows in the last step, world, N */
  double stick_moment_nm[3];         /* N m (about the shell's centre of mass) */
} bw_cosim_state;
BW_API bw_status bw_cosim_get_state(const bw_cosim_model *m, const bw_cosim_data *d,
                                    bw_cosim_state *out, char *err, size_t errlen);

/* ---- controls between steps (they replace the def's for the rest of the run) ----
 * The tip motor feeds the target's rate forward over each step from the
 * target at its end: a schedule point at time t already acts in the step
 * ending at t. A control set "now" acts from the next step; to reproduce a
 * schedule exactly, set it before its time with at_s. */
/* hold the roll target psi_rad (absolute, unwrapped, rad) from time at_s
 * (NaN or <= now: from now; later: the current target until then, which
 * needs a held roll, not a spin) */
BW_API bw_status bw_cosim_set_roll(const bw_cosim_model *m, bw_cosim_data *d, double psi_rad,
                                   double at_s, char *err, size_t errlen);
/* spin the target at rate_rad_s from now, continuing from the current target */
BW_API bw_status bw_cosim_set_spin(const bw_cosim_model *m, bw_cosim_data *d, double rate_rad_s,
                                   char *err, size_t errlen);
/* the whole roll definition (bw_roll_check; times absolute, a distance duty
 * cycle counts the distance slid so far) */
BW_API bw_status bw_cosim_set_roll_def(const bw_cosim_model *m, bw_cosim_data *d,
                                       const bw_roll_def *roll, char *err, size_t errlen);
/* the solenoid on (1) or off (0: no force) and, with volts > 0, its supply
 * voltage (F_max through the def's volts -> force map) */
BW_API bw_status bw_cosim_set_actuator(const bw_cosim_model *m, bw_cosim_data *d, int on, double volts,
                                       char *err, size_t errlen);

/* the phase timings of a data so far */
BW_API void bw_cosim_data_profile(const bw_cosim_data *d, bw_cosim_profile *out);
/* a data's robot (poses, meshes) and disturbed map; owned by d */
BW_API bw_robot *bw_cosim_data_robot(bw_cosim_data *d);
BW_API bw_disturbed *bw_cosim_data_map(bw_cosim_data *d);

/* ---- one model with one data, run once (the command line's run) ---- */
/* Build a co-simulation from d: the engine world (d->engine), the obstacles,
 * the robot (d->robot; robot.check_1d builds the 1-D check mode with its
 * check bounds), the medium and the disturbed map. Calls bw_engine_init
 * (undone by bw_cosim_free). *out is NULL on failure, and then *part (may be
 * NULL) says which part of d was refused and *index (may be NULL) which
 * obstacle. */
BW_API bw_status bw_cosim_create(const bw_cosim_def *d, bw_cosim **out, bw_cosim_def_part *part,
                                 int *index, char *err, size_t errlen);

/* free everything create made; NULL ok */
BW_API void bw_cosim_free(bw_cosim *c);
/* the one-shot wrapper on a model of the caller's (borrowed: it must outlive
 * *out, and bw_cosim_free leaves it), its run started as
 * bw_cosim_data_create_at starts it (refused as it refuses): many
 * co-simulations of one robot at different poses without building its
 * meshes each time. Calls bw_engine_init (undone by bw_cosim_free); *out is
 * NULL on failure. */
BW_API bw_status bw_cosim_create_at(const bw_cosim_model *m, const double pos_m[3],
                                    const double quat[4], const bw_roll_def *roll, bw_cosim **out,
                                    char *err, size_t errlen);

/* its model and data, for the step API (the data owned by c, the model too
 * unless bw_cosim_create_at borrowed it) */
BW_API const bw_cosim_model *bw_cosim_get_model(const bw_cosim *c);
BW_API bw_cosim_data *bw_cosim_get_data(bw_cosim *c);

/* Run def.duration_s at engine.dt_s from the built state (once per bw_cosim):
 * bw_cosim_step until the run ends, then its trajectory and summary.
 * traj is allocated here (free with bw_traj_free, also after an error) and
 * gets a sample at t = 0 and every 1/def.sample_hz; sum is filled (model
 * "cosim", net displacement = integral of the shell's axial velocity, path
 * fits, disturbed volume, steps, wall time, realtime factor). hooks may be
 * NULL. BW_EDIVERGED (time and body named) and BW_EINTERRUPTED leave traj and
 * sum valid up to the last sample (sum->diverged set for the former). A robot
 * whose axis leaves the sand (a point of it above medium.surface_z_m) ends the
 * run there with BW_OK and sum->stopped set ("breached the surface at t = ...
 * s"), traj valid up to then. */
BW_API bw_status bw_cosim_run(bw_cosim *c, bw_traj *traj, bw_run_summary *sum,
                              const bw_cosim_hooks *hooks, char *err, size_t errlen);

/* the phase timings so far */
BW_API void bw_cosim_get_profile(const bw_cosim *c, bw_cosim_profile *out);

/* the disturbed-soil map (for bw_disturbed_write); owned by c */
BW_API bw_disturbed *bw_cosim_disturbed(bw_cosim *c);

/* the robot in the world (poses, status, meshes); owned by c */
BW_API bw_robot *bw_cosim_robot(bw_cosim *c);

/* the axial stick bounds of the last medium evaluation (shell + tip), N:
 * resistance to forward and to backward motion (before the run: at the
 * initial pose); either pointer may be NULL */
BW_API bw_status bw_cosim_axial_bounds(bw_cosim *c, double *fwd_n, double *back_n, char *err,
                                       size_t errlen);

/* The steering balance at the current state (before a run: the start pose,
 * the tip at the roll's first angle), solved cold in the def's weight mode for
 * forward (backward = 0) or backward motion: r = (s2, s3, k2, k3), sideslip
 * along e2, e3 and turn rates about e2, e3 per unit axial speed (held: s3 =
 * k2 = 0), and |G| the balance's residual there (N). rft only (BW_EINPUT
 * otherwise). The nose turns toward k3 e2 - k2 e3 per metre slid. */
BW_API bw_status bw_cosim_steer_now(bw_cosim *c, int backward, double r[4], double *residual_n,
                                    char *err, size_t errlen);

/* The same balance solved warm from guess = (s2, s3, k2, k3) (a root of it
 * at a neighbouring state, as a moving robot's solve starts from its last
 * step's; held: s3 and k2 are ignored): the root the continuation reaches,
 * which may be another branch than the cold solve's where the balance has
 * several (docs/cosim.md, The solve), in up to 40 Newton steps. A guess of
 * zeros is the law's corner, tested first as the cold solve tests it; a
 * solve that is trapped above |G| = 10 mN is redone from the cold starts
 * and the better kept. residual_n (may be NULL) gets |G| there. A guess
 * that is not finite is BW_EINPUT. */
BW_API bw_status bw_cosim_steer_from(bw_cosim *c, int backward, const double guess[4], double r[4],
                                     double *residual_n, char *err, size_t errlen);

/* The same balance (forward motion) as a row of the tabulated needle model
 * (kinematics.h): the lateral velocity of the shell origin (the rear face
 * centre) per unit axial speed along the shell's body y and z, s2 - x_ref k3 and
 * s3 + x_ref k2 with x_ref the balance's reference point on the axis, and the
 * turn rates (k2, k3) about body y, z. row->psi_rad is the tip's roll now,
 * row->speed 1 (the balance says nothing about the axial speed). */
BW_API bw_status bw_cosim_steer_row(bw_cosim *c, bw_needle_twist *row, double *residual_n, char *err,
                                    size_t errlen);

/* What holds the robot's roll about its axis at the current state (before
 * a run: the start pose; rft only, BW_EINPUT otherwise): the moments of
 * inertia about the axis of the shell with the inner mass (which cannot turn
 * on its slider) and of the tip, kg m^2; the bounds of the shell's roll row
 * rolling +e, -e, N m (its static friction at lever arm R plus the law's own,
 * docs/cosim.md §The roll of shell and tip); the tip's roll resistance
 * rolling +e, -e, N m. */
typedef struct {
  double shell_inertia_kg_m2;
  double tip_inertia_kg_m2;
  double shell_hold_nm[2];
  double tip_resist_nm[2];
} bw_cosim_roll_props;
BW_API bw_status bw_cosim_roll_hold(bw_cosim *c, bw_cosim_roll_props *out, char *err,
                                    size_t errlen);

/* facets of the meshes the medium sees (shell + tip) */
BW_API int bw_cosim_facet_count(const bw_cosim *c);

/* ---- the turn table of the tabulated needle model (turn_table.c) ---- */
typedef struct {
  double step_deg;            /* the rows' roll step, deg, in (0, 360]: rows at psi = i step
                                 below 360 deg (default 10). In degrees, as the table is
                                 given, so a row lands exactly on 90 or 180 deg */
  double psi0_rad;            /* the roll the speeds are relative to when speed_ref_m_s
                                 is 0: where the reduced pipeline's own speed applies
                                 (default 0) */
  double speed_ref_m_s;       /* > 0: the speed the rows are relative to instead (the
                                 reduced pipeline's own, the thrust model at the start
                                 pose's drag), so a row's speed times it is the row's
                                 own; 0 (default): the row interpolated at psi0_rad */
  bw_thrust_def thrust;       /* the thrust model giving each row's speed (bw_thrust_default) */
  bw_thrust_run_opts run;     /* its cycles (bw_thrust_run_default) */
  int fixed_drag_fwd;         /* 1: keep thrust.drag_fwd_n instead of the co-simulation's
                                 forward axial resistance at each roll (default 0) */
  int fixed_drag_back;        /* the same for drag_back_n (default 0) */
} bw_turn_table_def;

BW_API bw_turn_table_def bw_turn_table_default(void);

/* what a failed bw_cosim_turn_table refused: the row (-1: none) and, when its
 * co-simulation was refused, which part of the def and obstacle (as
 * bw_cosim_create reports them); not_forward: the thrust model does not move
 * forward at psi0 or speed_ref_m_s is not above 0 (no speed to be relative to) */
typedef struct {
  int row;
  bw_cosim_def_part part;
  int index;
  int not_forward;
} bw_turn_table_fail;

/* The turn table of the tabulated needle model (docs/reduced-models.md): for
 * each roll psi_i = i t->step_deg below 360 deg, the co-simulation of d (rft:
 * medium.law must steer) built with the tip held at psi_i from the start (the
 * def's roll schedule and spin replaced), its quasi-static steering balance
 * at the start pose as a row (bw_cosim_steer_row), and the row's speed: the
 * thrust model t->thrust over t->run's cycles with the co-simulation's axial
 * resistance at that roll as its drag (unless fixed) and the weight's part
 * along the start pose's axis (a pitched start; none level), divided by
 * t->speed_ref_m_s when set, else by the speed interpolated at t->psi0_rad
 * (negative speeds count 0). rows: cap entries;
 * *n rows written (0 on failure). fail (may be NULL) says what was refused;
 * err names the row ("turn table row at psi = 30 deg: ..."). */
BW_API bw_status bw_cosim_turn_table(const bw_cosim_def *d, const bw_turn_table_def *t,
                                     bw_needle_twist *rows, int cap, int *n, bw_turn_table_fail *fail,
                                     char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
