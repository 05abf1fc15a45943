/* robot/include/assembly.h — the robot built in the engine (docs/robot.md).
 *
 * Three bodies:
 *   shell  the fixed shell part with its front face (body frame = geometry.h's:
 *          origin on the axis at the rear face, +x the robot axis e to the tip);
 *   inner  the inner mass, a solid cylinder on a slider along the shell axis
 *          (body frame: its centre, axes parallel to the shell's);
 *   tip    the rotating bevel tip (+ fin) on a hinge about the shell axis through
 *          the shell origin (body frame: the shell frame rolled by psi about +x,
 *          so the tip mesh in geometry coordinates is the tip's body-frame mesh).
 * Internal forces act along the CURRENT slider axis every step: the springs
 * -k1 x - J k2 (x - b) and the solenoid F of eq. (7) on the shell, their
 * opposites on the inner mass, with x = s1 - s2 the shell minus the inner
 * position along e (0 as built), J = [x > x_c], b = x_c (stop at the rear) or
 * J = [-x > x_c], b = -x_c (front): the impact spring acts from contact, exactly
 * as the reduced thrust model (thrust.h); with x_c = 0 it is -(k1 + J k2) x.
 * The inner mass's Coulomb friction mu1 m2 g on the relative velocity is solved
 * per step as a bounded impulse, the slider's motor (see bw_robot_step). The tip motor is the
 * engine's hinge motor driven by the DC-motor position loop (actuator.h); its
 * torque reacts on the shell.
 *
 * Each step the caller does:
 *   bw_robot_pre_step(r, ...)         actuator and controller forces for this step;
 *   medium wrenches (bw_robot_add_wrench) and shell stick bounds (bw_robot_set_stick)
 *                                     for this step (cosim/);
 *   bw_robot_step(r, ...)             the engine step(s) with the inner friction.
 * Call bw_robot_step, not bw_engine_step, for a world holding a robot.
 *
 * 1-D check mode (def.check_1d): the shell rides on a slider to the world along
 * its initial axis, so the robot moves only along e; build sets the shell's
 * stick row along e with bounds [-check_fwd_n, +check_back_n] (held below them,
 * sliding against exactly them), and no medium wrench is applied. The robot
 * then is the reduced thrust model discretised in time (error O(dt)). */
#ifndef BW_ROBOT_ASSEMBLY_H
#define BW_ROBOT_ASSEMBLY_H

#include <stddef.h>

#include "actuator.h"
#include "core.h"
#include "engine.h"
#include "geometry.h"
#include "media.h"

#ifdef __cplusplus
extern "C" {
#endif

/* which side the impact spring k2 is on (same values as bw_thrust_stop_side) */
typedef enum {
  BW_ROBOT_STOP_REAR = 0, /* J = [x > x_c], the inequality s2 - s1 < 0 (bw_thrust_stop_side) */
  BW_ROBOT_STOP_FRONT = 1 /* J = [-x > x_c] */
} bw_robot_stop_side;

/* the three bodies */
typedef enum {
  BW_ROBOT_SHELL = 0,
  BW_ROBOT_INNER = 1,
  BW_ROBOT_TIP = 2,
  BW_ROBOT_NBODY
} bw_robot_body;

typedef struct {
  /* shape: the parametric geometry, or meshes from files */
  bw_robot_geometry_def geometry; /* bw_robot_geometry_default() */
  const char *mesh_path;      /* robot.mesh: STL/OBJ of the fixed shell part, body frame;
                                 NULL (default) = the parametric shell. Path copied at build */
  const char *tip_mesh_path;  /* robot.tip_mesh: the rotating part; required with mesh_path */
  double mesh_scale_m_per_unit; /* file units -> m, > 0 (default 1) */
  bw_robot_mass_model mass_model; /* how shell_mass_kg spreads (default BW_ROBOT_MASS_SHELL:
                                     a thin wall, the robot is a hollow tube) */
  /* Table II */
  double shell_mass_kg;       /* m1, shell incl. tip, kg (default 0.164) */
  double inner_mass_kg;       /* m2, kg (default 0.3) */
  double inner_friction;      /* mu1, inner vs shell (default 0.05) */
  double spring_n_m;          /* k1, N/m (default 244) */
  double impact_spring_n_m;   /* k2, N/m (default 2500) */
  double impact_gap_m;        /* x_c, m, >= 0 (default 0) */
  bw_robot_stop_side stop_side; /* default BW_ROBOT_STOP_REAR */
  double gravity_m_s2;        /* g in the inner friction bound mu1 m2 g, m/s^2 (default
                                 9.81; the normal load is taken constant, as in the
                                 reduced model, whatever the robot's attitude) */
  /* the inner mass: a solid cylinder on the axis */
  double inner_radius_m;      /* m, > 0, < shell radius (default 0.012) */
  double inner_length_m;      /* m, > 0 (default 0.05) */
  double inner_centre_x_m;    /* its centre on the axis as built (x = 0), body frame, m;
                                 0 (default) = the middle of the fixed shell part */
  double diverge_x_m;         /* |x| beyond this ends the run with BW_EDIVERGED naming the
                                 inner mass, m, > 0 (default 0.1, half the body, as the
                                 reduced model's diverge_x_m) */
  /* actuators and controllers */
  bw_solenoid_def solenoid;   /* bw_solenoid_default() */
  bw_roll_def roll;           /* bw_roll_default(): psi = 0 */
  bw_tipmotor_def tip_motor;  /* bw_tipmotor_default() */
  /* initial pose of the shell frame (rear-face centre), world */
  double pos_m[3];            /* m (default (0, 0, -0.045): the axis 45 mm deep) */
  double quat[4];             /* (w, x, y, z) (default identity: axis along world +x) */
  /* collision with obstacles and walls */
  int collide;                /* 1 (default): convex hulls of shell and tip collide */
  /* 1-D check mode */
  int check_1d;               /* 0 (default) */
  double check_fwd_n;         /* f_fwd, N, >= 0 (default 1.4475: the paper law's axial
                                 friction on the default shape, mu2 gamma rho g d A with
                                 Table II, d = 0.045 m, A = 2 pi R L + 2 pi R^2) */
  double check_back_n;        /* f_back, N, >= 0 (default the same) */
} bw_robot_def;

/* the defaults above */
BW_API bw_robot_def bw_robot_default(void);

/* BW_OK, or BW_EINPUT naming the bad field (files are not read here) */
BW_API bw_status bw_robot_check(const bw_robot_def *def, char *err, size_t errlen);

typedef struct bw_robot bw_robot;

/* Build the robot in engine e (made by the caller, which keeps owning it and
 * must outlive the robot): meshes (parametric, or loaded with bw_mesh_load:
 * BW_EIO unreadable, BW_EMESH not a closed outward surface), mass properties
 * of shell and tip from the meshes, the inner cylinder, the slider, the hinge,
 * the shell's (disabled) stick constraint, collision hulls, and in check_1d the
 * slider to the world. *out is NULL on failure. */
BW_API bw_status bw_robot_build(bw_engine *e, const bw_robot_def *def, bw_robot **out, char *err,
                                size_t errlen);

/* free the robot's own memory (the engine bodies stay in the engine); NULL ok */
BW_API void bw_robot_free(bw_robot *r);

/* Actuator and controller forces for the coming step at the engine's time t:
 * springs and solenoid along the current slider axis, the tip motor's commanded
 * rate and torque limit (the motor holds its setting until the next call). */
BW_API bw_status bw_robot_pre_step(bw_robot *r, char *err, size_t errlen);

/* One engine step with the inner mass's Coulomb friction as a bounded impulse:
 * the slider's motor (bw_engine_slider_motor: rate 0, |force| <= mu1 m2 g)
 * is solved by the engine's LCP together with the joints and the stick rows,
 * so the inner mass is held while the force that holds it is below the bound
 * and slides against the bound otherwise, in one step. BW_EDIVERGED from the
 * engine names the time and the body; also when |x| exceeds def.diverge_x_m
 * (the inner mass has left its travel). */
BW_API bw_status bw_robot_step(bw_robot *r, char *err, size_t errlen);

/* pre_step + step, n times (no medium; check mode or free-space runs) */
BW_API bw_status bw_robot_advance(bw_robot *r, long nsteps, char *err, size_t errlen);

/* The surfaces the medium sees: shell and tip without the facets of the plane
 * where they touch (x = the shell's largest x = the tip's smallest x, within
 * the vertices' rounding; shell facets there facing +x, tip facets -x). Those
 * faces touch no sand: their pressures cancel between the two bodies, but
 * their friction bound and RFT resistance would count 2 pi R^2 of surface that
 * is inside the robot. If the two parts do not meet in such a plane the
 * meshes are copied as they are. The vertices' precision is kept. */
BW_API bw_status bw_robot_facing_meshes(const bw_mesh *shell, const bw_mesh *tip, bw_mesh *shell_out,
                                        bw_mesh *tip_out, char *err, size_t errlen);

/* ---- what the co-simulation needs ---- */

/* the engine and the bodies */
BW_API bw_engine *bw_robot_engine(bw_robot *r);
BW_API bw_engine_body bw_robot_engine_body(const bw_robot *r, bw_robot_body b);

/* the medium's view of a body: its mesh in its body frame (the tip mesh holds
 * tip + fin; NULL for the inner mass, which does not touch the medium) */
BW_API const bw_mesh *bw_robot_body_mesh(const bw_robot *r, bw_robot_body b);

/* a body's pose (body frame -> world) and twist (v of the body-frame origin and
 * omega, world); either output may be NULL */
BW_API bw_status bw_robot_body_pose(const bw_robot *r, bw_robot_body b, bw_pose *pose,
                                    bw_twist *twist);

/* add a world wrench for the coming step: force_n (N) acting at ref_m (world, m)
 * plus moment_nm (N m, about ref_m); moment may be NULL */
BW_API bw_status bw_robot_add_wrench(bw_robot *r, bw_robot_body b, const double force_n[3],
                                     const double moment_nm[3], const double ref_m[3]);

/* the shell's stick constraint against the medium (engine stick rows, world
 * axes) for the coming step(s), or switch it off; in check_1d build set it to
 * the check bounds (changing it there changes the check) */
BW_API bw_status bw_robot_set_stick(bw_robot *r, const bw_engine_stick_bounds *bd, char *err,
                                    size_t errlen);
BW_API bw_status bw_robot_stick_enable(bw_robot *r, int on);
/* the tip's stick constraint against the medium (world axes; e.g. one angular
 * row about the axis with the medium's roll resistance of the tip), for the
 * coming step(s); off until first set */
BW_API bw_status bw_robot_set_tip_stick(bw_robot *r, const bw_engine_stick_bounds *bd, char *err,
                                        size_t errlen);
/* the engine stick handle of the shell (for bw_engine_stick_force) */
BW_API bw_engine_stick bw_robot_stick(const bw_robot *r);

/* ---- controls (from the next pre_step on) ---- */

/* the def the robot was built from, with the controls changed since */
BW_API const bw_robot_def *bw_robot_get_def(const bw_robot *r);
/* the tip's roll target definition (bw_roll_check; times absolute, a distance
 * duty cycle continues from the distance slid so far) */
BW_API bw_status bw_robot_set_roll(bw_robot *r, const bw_roll_def *roll, char *err, size_t errlen);
/* the solenoid's definition (bw_solenoid_check) and whether it is driven
 * (on = 0: no solenoid force, the springs and friction act as before) */
BW_API bw_status bw_robot_set_solenoid(bw_robot *r, const bw_solenoid_def *s, int on, char *err,
                                       size_t errlen);
/* 1 while the solenoid is driven (the default), 0 when switched off */
BW_API int bw_robot_solenoid_on(const bw_robot *r);

/* ---- state ---- */

/* the reduced model's four states, shell first (same values as bw_thrust_state) */
typedef enum {
  BW_ROBOT_STICK_STICK = 0,
  BW_ROBOT_SLIP_STICK = 1,
  BW_ROBOT_STICK_SLIP = 2,
  BW_ROBOT_SLIP_SLIP = 3
} bw_robot_state_code;

/* a kinematic snapshot of the robot (named apart from bw_status, the error
 * codes): where it is, how it moves, what its actuators did last */
typedef struct {
  double t_s;             /* engine time, s */
  double axis[3];         /* the shell axis e, world, unit */
  double s1_m;            /* shell origin's displacement along the initial axis e0 from
                             its initial position, m */
  double v1_m_s;          /* shell velocity along e, m/s */
  double x_m;             /* x = s1 - s2 along e (0 as built), m */
  double xdot_m_s;        /* its rate, m/s */
  double solenoid_n;      /* eq. (7) force applied in the last pre_step, N */
  int eta;                /* square wave in the last pre_step */
  int impact;             /* J in the last pre_step */
  double inner_friction_n;/* friction on the shell from the inner mass in the last step, N */
  double psi_rad;         /* tip roll relative to the shell, unwrapped, rad */
  double psi_target_rad;  /* the controller's target in the last pre_step, rad */
  double slid_m;          /* distance the shell slid forward (+e) so far, m (kept for a
                             roll duty cycle counted in distance; 0 otherwise) */
  int shell_stuck;        /* 1: shell velocity along e is zero (|v1| <= 1e-12 m/s) */
  int inner_stuck;        /* 1: the inner mass stuck to the shell in the last step */
  bw_robot_state_code code;
} bw_robot_snapshot;

BW_API bw_status bw_robot_get_snapshot(const bw_robot *r, bw_robot_snapshot *out);

/* the tip's roll relative to the shell, unwrapped, rad (the snapshot's
 * psi_rad without the rest of it); 0 for NULL */
BW_API double bw_robot_tip_roll(const bw_robot *r);

/* robot + engine state save/restore (the robot's own state: unwrapped psi,
 * stuck flags, controller memory, plus bw_engine_save) */
BW_API size_t bw_robot_state_size(const bw_robot *r); /* doubles */
BW_API bw_status bw_robot_save(const bw_robot *r, double *buf, size_t n, char *err, size_t errlen);
BW_API bw_status bw_robot_restore(bw_robot *r, const double *buf, size_t n, char *err,
                                  size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
