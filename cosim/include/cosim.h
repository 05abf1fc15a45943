/* cosim/include/cosim.h — the co-simulation library's doorway: the robot in
 * the engine, the granular medium integrated over its surface every step, the
 * disturbed-soil map (docs/cosim.md); the reduced pipeline; the trajectories
 * and summaries both produce (traj.h). It knows no scenario file: a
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
#include "robot.h"
#include "traj.h"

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
} bw_cosim_profile;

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

/* The same balance (forward motion) as a row of the tabulated needle model
 * (kinematics.h): the lateral velocity of the shell origin (the rear face
 * centre) per unit axial speed along the shell's body y and z, s2 - x_ref k3 and
 * s3 + x_ref k2 with x_ref the balance's reference point on the axis, and the
 * turn rates (k2, k3) about body y, z. row->psi_rad is the tip's roll now,
 * row->speed 1 (the balance says nothing about the axial speed). */
BW_API bw_status bw_cosim_steer_row(bw_cosim *c, bw_needle_twist *row, double *residual_n, char *err,
                                    size_t errlen);

/* facets of the meshes the medium sees (shell + tip) */
BW_API int bw_cosim_facet_count(const bw_cosim *c);

/* ---- the reduced pipeline ---- */
typedef struct {
  bw_thrust_def thrust;       /* the hybrid thrust model (bw_thrust_default()) */
  bw_needle_def needle;       /* the needle model (bw_needle_default()); its speed_m_s is
                                 set from the thrust model's mean velocity */
  int nroll;                  /* roll schedule points for bw_needle_sample (default 1) */
  const bw_kin_point *roll;   /* nroll points; NULL (default) = psi 0 from t = 0 */
  double duration_s;          /* s, > 0 (default 60) */
  double sample_hz;           /* samples per second, > 0 (default 1000) */
  int skip_cycles;            /* thrust cycles left out of the mean velocity (default 50) */
  double radius_m, length_m;  /* the shell, for the swept (disturbed) volume, m
                                 (default 0.016, 0.2) */
  double constraint_length_m; /* L in the segment fits' phi0 = atan(L / R), m (default 0.2) */
  const char *drag_source;    /* where thrust's drag came from, copied into the summary */
  double speed_m_s;           /* the needle's speed, m/s; NaN (default) = the thrust model's
                                 mean velocity */
  int bounded;                /* 1: stop where the path leaves bounds (default 0) */
  bw_needle_bounds bounds;    /* the free surface and the container (bw_needle_bounds_default) */
  volatile sig_atomic_t *stop; /* NULL (default) or a flag: once set, the thrust model stops
                                  and bw_reduced_run returns BW_EINTERRUPTED */
} bw_reduced_def;

BW_API bw_reduced_def bw_reduced_default(void);

/* the thrust model's cycles in a reduced run of duration_s at freq_hz: whole
 * cycles covering the duration (at least 1), *skip of them (skip_cycles, at
 * most all but the last) left out of the mean velocity */
BW_API void bw_reduced_cycles(double duration_s, double freq_hz, int skip_cycles, int *cycles, int *skip);

/* the thrust model over whole cycles covering the duration gives the mean
 * axial speed (cycles from skip_cycles on; or d->speed_m_s), the needle model
 * turns it into a path under the roll inputs; samples at sample_hz. With
 * d->bounded a path that breaches the free surface or leaves the container
 * stops there: BW_OK, sum->stopped and stop_msg set, traj up to the crossing
 * (its last sample at the crossing time). traj is allocated here
 * (free with bw_traj_free). A diverged thrust run gives BW_EDIVERGED with
 * traj and sum valid up to the divergence. */
BW_API bw_status bw_reduced_run(const bw_reduced_def *d, bw_traj *traj, bw_run_summary *sum, char *err,
                                size_t errlen);

/* ---- comparing two paths (burrow compare) ---- */
typedef struct {
  int n;                  /* common samples compared (b interpolated onto a's times) */
  double max_m;           /* largest |p_a(t) - p_b(t)|, m */
  double max_t_s;         /* when, s */
  double final_m;         /* at the last common sample, m */
  double rms_m;           /* RMS over the common samples, m */
  double heading_max_deg; /* largest angle between the two axes (body +x), deg */
  double heading_final_deg;
  double t_end_s;         /* time of the last common sample, s */
  /* the same point at equal distance along the two paths instead of equal
   * time (the speeds taken out: what is left is the paths' shape) */
  int dist_n;             /* a's samples within b's path length */
  double dist_max_m;      /* largest distance to b's point at the same arc length, m */
  double dist_rms_m;      /* RMS over those samples, m */
  double point_length_m;  /* the length of a's point's path over all its samples, m
                             (bw_traj_point_length) */
} bw_path_diff;

/* Position and heading error of path b against path a at a's sample times
 * up to the end of the shorter one (b linearly interpolated in time, its axis
 * from the nearer sample's orientation interpolated linearly and normalised).
 * The position is that of one material point of the robot, point_x_m ahead of
 * the shell origin on its axis (bw_traj_point; 0: the shell origin itself).
 * err_m and heading_deg (may be NULL) get out->n values. The dist_* fields
 * compare the point at equal arc length of the two polylines (b's linearly
 * interpolated), for a's samples up to b's length. */
BW_API bw_status bw_path_compare(const bw_traj *a, const bw_traj *b, double point_x_m, double *err_m,
                                 double *heading_deg, bw_path_diff *out, char *err, size_t errlen);

typedef struct {
  int tabulated;           /* 1: the tabulated model's scale was fitted (d->needle.table set),
                              0: the plain needle's curvature */
  double curvature_per_m;  /* fitted kappa, 1/m (plain; NaN when tabulated) */
  double table_scale;      /* fitted lambda (tabulated; NaN when plain) */
  double speed_m_s;        /* fitted u1, m/s */
  double curvature0_per_m, table_scale0, speed0_m_s; /* the starting guess (NaN: unused) */
  double rms0_m;           /* RMS position residual at the guess, m */
  double rms_m;            /* after the fit, m */
  double max_m;            /* largest position residual after the fit, m */
  int iterations;
  int converged;           /* 1: GSL's convergence test met */
} bw_needle_fit;

/* The needle model's curvature (or, with d->needle.table set, the tabulated
 * model's scale lambda) and speed fitted to the path ref by nonlinear least
 * squares over the whole 3D path (GSL gsl_multifit_nlinear, trust region,
 * finite-difference Jacobian): minimises sum_i |p_needle(t_i) - p_ref(t_i)|^2
 * over ref's samples, p the material point point_x_m ahead of the shell origin
 * on the axis (bw_traj_point) in both, the needle def d->needle (its roll mode,
 * start pose) under d's roll schedule, without bounds; starts from k0 (kappa,
 * 1/m, or lambda) and v0. Curvature and scale are kept >= 0. BW_EINPUT for
 * fewer than 3 samples or a bad guess. */
BW_API bw_status bw_needle_fit_path(const bw_reduced_def *d, const bw_traj *ref, double point_x_m,
                                    double k0, double v0, bw_needle_fit *out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
