/* engine/engine.h — the rigid-body engine: worlds, bodies, joints, motors,
 * stick/slip rows against the medium, static obstacles and container walls,
 * save/restore and divergence checks. It wraps ODE; no ODE type appears
 * here and nothing here knows about granular media.
 *
 * Conventions: SI units; world frame z up; quaternions (w, x, y, z) rotate
 * body-frame vectors into the world frame; a body's frame is the caller's
 * (e.g. the shell's rear-centre), its centre of mass (COM) is given in that
 * frame. Handles are small typed ids valid for the world that made them.
 *
 * Threads: call bw_engine_init() once (any thread), bw_engine_thread_init()
 * in every other thread that creates or steps a world, bw_engine_shutdown()
 * after all threads are done. A world is used by one thread at a time;
 * different worlds may be stepped concurrently, with results bit-identical
 * to a serial run (dWorldStep; QuickStep worlds are serialised by a lock
 * around ODE's process-global random generator). */
#ifndef BW_ENGINE_H
#define BW_ENGINE_H

#include <stddef.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- process and thread set-up ---- */

/* initialise ODE for the process (reference counted; safe from any thread)
 * and for the calling thread */
BW_API bw_status bw_engine_init(char *err, size_t errlen);
/* prepare the calling thread (e.g. an OpenMP worker) to use worlds; cheap
 * and idempotent; thread data is released automatically at thread exit */
BW_API bw_status bw_engine_thread_init(char *err, size_t errlen);
/* undo one bw_engine_init; the last call closes ODE (all worlds must be
 * destroyed and worker threads finished with them) */
BW_API void bw_engine_shutdown(void);

/* ---- handles ---- */
typedef struct bw_engine bw_engine; /* one world with its own threading */
typedef struct { int id; } bw_engine_body;
typedef struct { int id; } bw_engine_joint;
typedef struct { int id; } bw_engine_stick;
typedef struct { int id; } bw_engine_obstacle;
/* the static world, as body2 of a joint */
#define BW_ENGINE_WORLD ((bw_engine_body){-1})

typedef enum {
  BW_ENGINE_WORLDSTEP = 0, /* dWorldStep: direct LCP, deterministic (default) */
  BW_ENGINE_QUICKSTEP = 1  /* iterative; needs quickstep_iters and a seed */
} bw_engine_stepper;

/* the container: an open-top box of inward-facing walls (floor + 4 sides),
 * each an ODE half-space (infinite plane): exact contacts, no tunnelling,
 * but a body outside the box counts as inside a wall */
typedef struct {
  int enabled;          /* 0 (default): no walls */
  double size_m[3];     /* inner size x, y, z; default 0.5 x 0.3 x 0.8 (the paper's box) */
  double top_m[3];      /* centre of the open top, world; default (0,0,0):
                           the box spans z in [-0.8, 0] below a surface at z = 0 */
  double mu;            /* wall friction coefficient; default 0.5 */
} bw_engine_container_def;

typedef struct {
  double gravity_m_s2[3];      /* default (0, 0, -9.81) */
  double dt_s;                 /* time step; default 1e-4 s */
  bw_engine_stepper stepper;   /* default BW_ENGINE_WORLDSTEP */
  int quickstep_iters;         /* QuickStep iterations; must be > 0 for QuickStep (default 0) */
  unsigned long quickstep_seed;/* QuickStep random seed, part of the world state; default 0 */
  double erp;                  /* joint error reduction, 0..1; default 0.2 */
  double cfm;                  /* joint constraint force mixing; default 1e-10 */
  /* contacts with obstacles and walls: a spring-damper through ERP/CFM */
  double contact_stiffness_n_m; /* default 1e6 N/m (a 0.5 kg robot at 1 m/s: ~0.7 mm) */
  double contact_damping_n_s_m; /* default 200 N s/m */
  int max_contacts_per_pair;    /* default 8 (1..64) */
  int max_contacts;             /* per step, whole world; default 256 */
  /* divergence limits checked after every step */
  double max_speed_m_s;         /* COM speed; default 50 m/s */
  double max_omega_rad_s;       /* angular speed; default 1e4 rad/s */
  double max_energy_gain_j;     /* kinetic energy gain within one step; default 10 J */
  double max_penetration_m;     /* contact depth; default 0.01 m */
  bw_engine_container_def container;
} bw_engine_def;

/* defaults as documented above */
BW_API bw_engine_def bw_engine_default(void);

/* make a world; NULL and a message in err on bad input (err may be NULL) */
BW_API bw_engine *bw_engine_create(const bw_engine_def *def, char *err, size_t errlen);
/* destroy a world and everything in it; NULL is ignored */
BW_API void bw_engine_destroy(bw_engine *e);
/* the world's simulated time, s */
BW_API double bw_engine_time(const bw_engine *e);
/* the world's time step, s */
BW_API double bw_engine_dt(const bw_engine *e);

/* ---- mass properties ---- */
typedef struct {
  double mass_kg;
  double com_m[3];     /* centre of mass, body frame */
  double inertia[6];   /* about the COM, body axes: Ixx Iyy Izz Ixy Ixz Iyz, kg m^2
                          (Ixy = -∫xy dm etc., i.e. the tensor's off-diagonals) */
} bw_engine_mass;

/* solid cylinder of total mass along body axis `axis` (0 = x, 1 = y, 2 = z),
 * centred at the origin */
BW_API void bw_engine_mass_cylinder(double mass_kg, double radius_m, double length_m, int axis,
                                    bw_engine_mass *out);
/* solid box with full side lengths, centred at the origin */
BW_API void bw_engine_mass_box(double mass_kg, const double sides_m[3], bw_engine_mass *out);
/* solid sphere, centred at the origin */
BW_API void bw_engine_mass_sphere(double mass_kg, double radius_m, bw_engine_mass *out);

/* ---- bodies ---- */
typedef struct {
  const char *name;     /* copied (up to 47 chars); named in divergence messages */
  bw_engine_mass mass;  /* default: 1 kg solid sphere of radius 1 m (I = 0.4 kg m^2), COM at origin */
  double pos_m[3];      /* body-frame origin, world; default 0 */
  double quat[4];       /* orientation (w,x,y,z); default identity */
  double vel_m_s[3];    /* COM velocity, world; default 0 */
  double omega_rad_s[3];/* angular velocity, world; default 0 */
  int gravity;          /* 1 (default): gravity acts on the body */
} bw_engine_body_def;

BW_API bw_engine_body_def bw_engine_body_default(void);

/* add a body; mass must be > 0 and the inertia positive definite */
BW_API bw_status bw_engine_body_create(bw_engine *e, const bw_engine_body_def *def,
                                       bw_engine_body *out, char *err, size_t errlen);

/* a body's kinematic state, copied out */
typedef struct {
  double pos_m[3];      /* body-frame origin, world */
  double com_m[3];      /* centre of mass, world */
  double quat[4];       /* (w,x,y,z) */
  double rot[9];        /* rotation matrix, row-major: world = rot * body */
  double vel_m_s[3];    /* COM velocity, world */
  double omega_rad_s[3];/* angular velocity, world */
} bw_engine_body_state;

BW_API bw_status bw_engine_body_get(const bw_engine *e, bw_engine_body b, bw_engine_body_state *out);
/* set pose: origin position (world, m) and quaternion (w,x,y,z; normalised here) */
BW_API bw_status bw_engine_body_set_pose(bw_engine *e, bw_engine_body b, const double pos_m[3],
                                         const double quat[4]);
/* set COM velocity (m/s) and angular velocity (rad/s), both world frame */
BW_API bw_status bw_engine_body_set_velocity(bw_engine *e, bw_engine_body b, const double vel_m_s[3],
                                             const double omega_rad_s[3]);
/* velocity of a world point moving with the body, m/s */
BW_API bw_status bw_engine_body_point_velocity(const bw_engine *e, bw_engine_body b,
                                               const double point_m[3], double out_m_s[3]);
/* add a force (world, N) at a world point (m) for the next step only;
 * point may be NULL for the COM. Non-finite values are not refused here:
 * the step's divergence check reports them with the body's name */
BW_API bw_status bw_engine_body_add_force(bw_engine *e, bw_engine_body b, const double force_n[3],
                                          const double point_m[3]);
/* add a torque (world, N m) for the next step only */
BW_API bw_status bw_engine_body_add_torque(bw_engine *e, bw_engine_body b, const double torque_nm[3]);
/* the body's mass properties as given */
BW_API bw_status bw_engine_body_mass(const bw_engine *e, bw_engine_body b, bw_engine_mass *out);
/* the body's name; never NULL ("" for a bad handle) */
BW_API const char *bw_engine_body_name(const bw_engine *e, bw_engine_body b);
BW_API int bw_engine_body_count(const bw_engine *e);

/* ---- collision shapes on bodies (they collide with obstacles and walls only) ----
 * Contacts are ODE contact joints (friction pyramid mu * normal force, a
 * spring-damper normal from contact_stiffness/damping), regenerated every
 * step in creation order. Where ODE's colliders give one contact per pair
 * the engine adds the missing ones: a capsule also collides its two end
 * spheres; a hull body on a box or hull obstacle adds a contact per vertex
 * inside it. Round shapes' contact points are put back on the line through
 * their centre or axis (libccd's MPR places them tens of um off). A cylinder
 * lying on a hull obstacle still gets a single libccd contact and may rock:
 * prefer a capsule or hull for such shells. */
typedef enum {
  BW_ENGINE_SHAPE_SPHERE = 0,  /* radius_m */
  BW_ENGINE_SHAPE_BOX = 1,     /* sides_m (full lengths) */
  BW_ENGINE_SHAPE_CAPSULE = 2, /* radius_m, length_m of the cylindrical part, along local z */
  BW_ENGINE_SHAPE_CYLINDER = 3,/* radius_m, length_m, along local z */
  BW_ENGINE_SHAPE_HULL = 4     /* convex hull of points (npoints x 3, shape frame) */
} bw_engine_shape_type;

typedef struct {
  bw_engine_shape_type type;
  double radius_m;
  double length_m;
  double sides_m[3];
  const double *points_m; /* HULL only: npoints x 3, copied; at most 256 points */
  int npoints;
  double pos_m[3];        /* shape frame in the body (or obstacle) frame; default 0 */
  double quat[4];         /* default identity */
} bw_engine_shape_def;

BW_API bw_engine_shape_def bw_engine_shape_default(bw_engine_shape_type type);

/* attach a collision shape to a body */
BW_API bw_status bw_engine_body_add_shape(bw_engine *e, bw_engine_body b, const bw_engine_shape_def *s,
                                          char *err, size_t errlen);

/* ---- joints (between two bodies; body2 may be BW_ENGINE_WORLD) ---- */

/* slider: body2 moves relative to body1 along axis (world, at creation; then
 * fixed in body1); position 0 at creation */
BW_API bw_status bw_engine_slider_create(bw_engine *e, bw_engine_body body1, bw_engine_body body2,
                                         const double axis[3], bw_engine_joint *out, char *err,
                                         size_t errlen);
/* slider extension (m) and its rate (m/s) along the current axis: body1
 * relative to body2, as ODE measures it */
BW_API bw_status bw_engine_slider_position(const bw_engine *e, bw_engine_joint j, double *pos_m,
                                           double *rate_m_s);
/* the slider's current axis, world, unit */
BW_API bw_status bw_engine_slider_axis(const bw_engine *e, bw_engine_joint j, double axis[3]);
/* add +f along the current axis on body1 and -f on body2 for the next step
 * (internal force: no net force on the pair), N */
BW_API bw_status bw_engine_slider_add_force(bw_engine *e, bw_engine_joint j, double force_n);
/* motor: drive the slider rate toward vel_m_s with at most |force| <= max_force_n
 * (0 switches it off); stays until changed. The LCP solves it with the other
 * constraints in one step (CFM 0): with vel 0 it is Coulomb friction between
 * the two bodies, holding them exactly while the force it needs is below the
 * bound and sliding against the bound otherwise */
BW_API bw_status bw_engine_slider_motor(bw_engine *e, bw_engine_joint j, double vel_m_s,
                                        double max_force_n);
/* the motor's force on body1 along the axis in the last step, N (its opposite
 * acts on body2; from the joint feedback) */
BW_API bw_status bw_engine_slider_motor_force(const bw_engine *e, bw_engine_joint j, double *force_n);

/* hinge: about axis (world) through anchor (world, m); angle 0 at creation */
BW_API bw_status bw_engine_hinge_create(bw_engine *e, bw_engine_body body1, bw_engine_body body2,
                                        const double anchor_m[3], const double axis[3],
                                        bw_engine_joint *out, char *err, size_t errlen);
/* hinge angle (rad, body1 relative to body2 about the axis, in (-pi, pi]) and
 * rate (rad/s): (omega1 - omega2) . axis, as ODE measures it */
BW_API bw_status bw_engine_hinge_angle(const bw_engine *e, bw_engine_joint j, double *angle_rad,
                                       double *rate_rad_s);
/* motor: drive the hinge rate toward vel_rad_s with at most |torque| <= max_torque_nm
 * (0 switches the motor off); stays until changed. A DC-motor position
 * controller sets vel_rad_s from the angle error each step */
BW_API bw_status bw_engine_hinge_motor(bw_engine *e, bw_engine_joint j, double vel_rad_s,
                                       double max_torque_nm);
/* add torque about the current axis on body1 (+) and body2 (-) for the next step, N m */
BW_API bw_status bw_engine_hinge_add_torque(bw_engine *e, bw_engine_joint j, double torque_nm);
/* the hinge's current axis, world, unit */
BW_API bw_status bw_engine_hinge_axis(const bw_engine *e, bw_engine_joint j, double axis[3]);

/* fixed joint: holds the current relative pose */
BW_API bw_status bw_engine_fixed_create(bw_engine *e, bw_engine_body body1, bw_engine_body body2,
                                        bw_engine_joint *out, char *err, size_t errlen);
/* enable (1) or disable (0) a joint from the next step */
BW_API bw_status bw_engine_joint_enable(bw_engine *e, bw_engine_joint j, int on);

/* constraint force/torque (world, N and N m, about each COM) a joint applied
 * in the last step, on body1 and on body2 (zeros for the world) */
typedef struct {
  double f1_n[3], t1_nm[3];
  double f2_n[3], t2_nm[3];
} bw_engine_feedback;
BW_API bw_status bw_engine_joint_feedback(const bw_engine *e, bw_engine_joint j, bw_engine_feedback *out);

/* ---- stick/slip of a body against the medium (docs/engine-stick.md) ----
 * Up to 3 linear and 3 angular world axes. Along each axis a, the medium can
 * hold the body with a force in [-fwd, +back] (it resists motion along +a
 * with up to `fwd` and along -a with up to `back`): the LCP solves it as a
 * velocity row v.a = 0 with symmetric bound (fwd+back)/2 and CFM = 0, plus a
 * constant force (back-fwd)/2 along a. Along linear axes a stuck body stays
 * exactly still (angular rows cancel to rounding, ~1e-16 rad per step);
 * sliding bodies feel exactly the bound. */
typedef struct {
  int nlin;                 /* linear axes, 0..3 */
  double lin_axis[3][3];    /* world, unit (normalised here), mutually orthogonal */
  double lin_fwd_n[3];      /* resistance to motion along +axis, N, >= 0 */
  double lin_back_n[3];     /* resistance to motion along -axis, N, >= 0 */
  int nang;                 /* angular axes, 0..3 */
  double ang_axis[3][3];
  double ang_fwd_nm[3];     /* N m, >= 0 */
  double ang_back_nm[3];
} bw_engine_stick_bounds;

/* add a (disabled) stick constraint on a body */
BW_API bw_status bw_engine_stick_create(bw_engine *e, bw_engine_body b, bw_engine_stick *out,
                                        char *err, size_t errlen);
/* new axes and bounds for the next step(s); enables the constraint */
BW_API bw_status bw_engine_stick_set(bw_engine *e, bw_engine_stick s, const bw_engine_stick_bounds *bd,
                                     char *err, size_t errlen);
/* enable (1) or disable (0) from the next step */
BW_API bw_status bw_engine_stick_enable(bw_engine *e, bw_engine_stick s, int on);
/* the medium's holding force/torque on the body in the last step, world
 * (constraint part plus the constant asymmetric part; zeros if disabled);
 * either pointer may be NULL */
BW_API bw_status bw_engine_stick_force(const bw_engine *e, bw_engine_stick s, double force_n[3],
                                       double torque_nm[3]);

/* ---- static obstacles ---- */
typedef struct {
  const char *name;       /* copied (up to 47 chars) */
  bw_engine_shape_def shape; /* SPHERE, BOX or HULL; pose in the world */
  double mu;              /* friction coefficient; default 0.5 */
} bw_engine_obstacle_def;

BW_API bw_engine_obstacle_def bw_engine_obstacle_default(bw_engine_shape_type type);
BW_API bw_status bw_engine_obstacle_create(bw_engine *e, const bw_engine_obstacle_def *def,
                                           bw_engine_obstacle *out, char *err, size_t errlen);
BW_API int bw_engine_obstacle_count(const bw_engine *e);

/* an obstacle described for drawing: type, name, pose, size; for HULL the
 * given points (obstacle frame, nvert x 3; interior points included) and the
 * hull's triangles into them (ntri x 3, counter-clockwise seen from outside)
 * are copied into verts_m / tris when those are non-NULL and hold at least
 * vert_cap >= nvert points / tri_cap >= ntri triangles */
typedef struct {
  bw_engine_shape_type type;
  char name[48];
  double pos_m[3], quat[4];
  double radius_m;
  double sides_m[3];
  int nvert, ntri;        /* HULL: vertex and triangle counts */
} bw_engine_obstacle_info;
BW_API bw_status bw_engine_obstacle_describe(const bw_engine *e, bw_engine_obstacle o,
                                             bw_engine_obstacle_info *out, double *verts_m,
                                             size_t vert_cap, int *tris, size_t tri_cap);
/* the container as configured (enabled flag, size, top centre) */
BW_API bw_engine_container_def bw_engine_container(const bw_engine *e);

/* ---- contacts of the last step, in generation order ---- */
typedef struct {
  double pos_m[3];      /* contact point, world */
  double normal[3];     /* unit, pointing from the obstacle into the body */
  double depth_m;       /* penetration at the start of the step */
  double force_n[3];    /* contact force on the body in the step, world */
  int body;             /* body id */
  int obstacle;         /* obstacle id, or -1..-5 for container walls
                           (floor, -x, +x, -y, +y) */
} bw_engine_contact;
BW_API int bw_engine_contact_count(const bw_engine *e);
/* contacts found but not stored since creation because the step's buffer held
 * max_contacts already (a diagnostic: not part of the saved state) */
BW_API long bw_engine_contacts_dropped(const bw_engine *e);
BW_API bw_status bw_engine_contact_get(const bw_engine *e, int i, bw_engine_contact *out);

/* ---- stepping ---- */

/* advance by dt: collide, solve, integrate; then check for divergence.
 * BW_EDIVERGED names the time and the body (NaN/inf state, speed or
 * angular speed over the limit, kinetic energy jump, deep penetration,
 * non-finite applied forces, checked before the step); the world then keeps
 * its diverged state.
 *
 * Engine failures: ODE's error and debug handlers (installed once for the
 * process by bw_engine_init; ODE's internal assertions such as a zero or NaN
 * quaternion arrive there) never abort inside a step: the step returns
 * BW_EDIVERGED with "engine failure in the step from t = ... s (step N):
 * body '...': ODE ...". ODE stopped half-way through its step, so the world
 * is then marked failed: every later step and restore returns the same
 * BW_EDIVERGED, while the getters still read the (partly updated) state and
 * bw_engine_destroy works. Callers end the run there and keep the files
 * written so far; bw_engine_failed tells them why. Outside bw_engine_step,
 * an ODE error still aborts (as ODE itself does): the engine's other calls
 * check their inputs before they reach ODE. */
BW_API bw_status bw_engine_step(bw_engine *e, char *err, size_t errlen);

/* 1 once an engine failure ended a step (see bw_engine_step), with its
 * message in *why (may be NULL; "" when not failed) */
BW_API int bw_engine_failed(const bw_engine *e, const char **why);
/* ODE messages (its warnings, e.g. "LCP internal error") issued during this
 * world's steps, and the first of them in *first (may be NULL); they are
 * counted here, not printed */
BW_API long bw_engine_messages(const bw_engine *e, const char **first);
/* contacts the colliders returned without a usable normal (libccd gives a
 * zero normal at zero depth) and the engine dropped, since creation */
BW_API long bw_engine_degenerate_contacts(const bw_engine *e);

/* kinetic energy of all bodies, J */
BW_API double bw_engine_kinetic_energy(const bw_engine *e);

/* ---- save / restore ----
 * The state: time, step count, QuickStep seed, every body's pose, velocities
 * and pending forces, joint enable flags and motor settings, stick bounds.
 * Restoring into the same world (or one built by the same calls) and
 * stepping reproduces the same bytes. */
BW_API size_t bw_engine_state_size(const bw_engine *e); /* number of doubles */
BW_API bw_status bw_engine_save(const bw_engine *e, double *buf, size_t n, char *err, size_t errlen);
BW_API bw_status bw_engine_restore(bw_engine *e, const double *buf, size_t n, char *err,
                                   size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
