/* reduced/actuator.h — the robot's actuators and controllers, shared by the
 * reduced models and the robot built in the engine:
 *   - the solenoid of eq. (7), F = eta(t) (F_max - alpha_s x), with its square
 *     wave eta(t), optional saturation to [0, F_max] and an optional voltage
 *     interface giving F_max;
 *   - the tip roll target psi(t): a schedule of (time, angle) points, held,
 *     plus constant spin or duty-cycled spinning. psi(t) is evaluated by
 *     bw_needle_roll_at (kinematics.h), so the needle model and the 3D robot
 *     share one definition of the roll;
 *   - the tip motor: a DC-motor position controller with a rate limit.
 * SI units; angles in rad (degrees only where a name says _deg). */
#ifndef BW_ROBOT_ACTUATOR_H
#define BW_ROBOT_ACTUATOR_H

#include <stddef.h>

#include "core.h"
#include "kinematics.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- solenoid, eq. (7) ---- */

#define BW_SOLENOID_TABLE_MAX 16 /* points of a volts -> F_max table */

typedef struct {
  double fmax_n;           /* F_max, N (default 2, the paper's fig. 5); used when volts = 0 */
  double coeff_n_m;        /* alpha_s of eq. (7), N/m, >= 0 (default 200, Table II) */
  double freq_hz;          /* square-wave frequency f, Hz, > 0 (default 10) */
  double duty;             /* on fraction of each period, (0, 1) (default 0.5); on at t = 0 */
  int saturate;            /* 1 (default): F limited to [0, F_max]; 0: the linear law */
  int softening;           /* 0 (default): eq. (7) as printed, F_max - alpha_s x;
                              1: F_max + alpha_s x (bw_thrust_eq7_sign) */
  /* voltage interface (the paper ran 8.5 / 10 / 11.5 V but gives no force map):
   * with volts > 0, F_max = volts * newtons_per_volt if table_n == 0, else F_max is
   * interpolated linearly in the table (held constant outside it) */
  double volts;            /* supply voltage, V, >= 0 (default 0: use fmax_n) */
  double newtons_per_volt; /* N/V, >= 0 (default 0.2: 10 V gives the paper's 2 N) */
  int table_n;             /* points in the table, 0 or 2..BW_SOLENOID_TABLE_MAX (default 0) */
  double table_volts[BW_SOLENOID_TABLE_MAX];  /* strictly increasing, V */
  double table_fmax_n[BW_SOLENOID_TABLE_MAX]; /* F_max at those voltages, N, >= 0 */
} bw_solenoid_def;

/* the defaults above */
BW_API bw_solenoid_def bw_solenoid_default(void);

/* BW_OK, or BW_EINPUT naming the bad field; err may be NULL */
BW_API bw_status bw_solenoid_check(const bw_solenoid_def *d, char *err, size_t errlen);

/* the effective F_max, N: fmax_n, or from volts through the map or table */
BW_API double bw_solenoid_fmax(const bw_solenoid_def *d);

/* the square wave eta(t) in {0, 1}: 1 on [k T, (k + D) T), T = 1/f, t in s */
BW_API int bw_solenoid_eta(const bw_solenoid_def *d, double t_s);

/* eq. (7): the force on the shell (+e; the inner mass feels its opposite), N,
 * at time t_s (s) and relative position x_m = s1 - s2 (m): eta (F_max - alpha_s x)
 * (softening: eta (F_max + alpha_s x)),
 * clamped to [0, F_max] when saturate is on */
BW_API double bw_solenoid_force(const bw_solenoid_def *d, double t_s, double x_m);

/* ---- tip roll target psi(t) ---- */

#define BW_ROLL_SCHEDULE_MAX 256 /* points of steering.schedule: the one limit of every model */

typedef struct {
  int nsched;              /* schedule points, 0..BW_ROLL_SCHEDULE_MAX (default 0: psi = 0) */
  bw_kin_point sched[BW_ROLL_SCHEDULE_MAX]; /* (t_s, psi rad), times strictly increasing,
                                               each value held until the next */
  bw_needle_roll_mode mode; /* HOLD (default), SPIN (constant rate) or DUTY */
  double spin_rate_rad_s;   /* SPIN: roll rate, rad/s (default 0) */
  double duty_period_s;     /* DUTY: period T, s, > 0 (default 1) */
  double duty;              /* DUTY: spinning fraction in [0, 1] (default 0.5) */
  int duty_turns;           /* DUTY: full turns per spin phase, >= 1 (default 1) */
  bw_needle_duty_basis duty_basis; /* DUTY: the period in time (default) or in distance
                                      slid forward (kinematics.h) */
  double duty_period_m;     /* DUTY by distance: period P, m slid forward, > 0 (default 0.02) */
} bw_roll_def;

BW_API bw_roll_def bw_roll_default(void);

/* BW_OK, or BW_EINPUT naming the bad field */
BW_API bw_status bw_roll_check(const bw_roll_def *d, char *err, size_t errlen);

/* the roll target psi, rad, not wrapped (spin accumulates), at time t_s
 * after slid_m metres slid forward: the held schedule
 * value plus the spin part, through bw_needle_roll_at_slid (a time-based
 * roll ignores slid_m) */
BW_API double bw_roll_at(const bw_roll_def *d, double t_s, double slid_m);

/* the same roll as the needle model's inputs: copies mode, spin and duty
 * fields into *needle (its other fields are left as they are) */
BW_API void bw_roll_to_needle(const bw_roll_def *d, bw_needle_def *needle);

/* the inverse: the roll of a needle model's mode, spin and duty fields
 * under the schedule roll[0..nroll-1] (at most BW_ROLL_SCHEDULE_MAX points
 * are kept; NULL with nroll = 0: psi = 0) */
BW_API void bw_roll_from_needle(const bw_needle_def *needle, const bw_kin_point *roll, int nroll,
                                bw_roll_def *out);

/* ---- tip motor: DC-motor position control of psi ----
 * The commanded roll rate is w = clamp(dpsi_target/dt + gain (psi_target - psi),
 * +-rate_limit): a proportional position loop with the target's rate fed
 * forward, limited by the motor's no-load speed. The engine's hinge motor then
 * drives the hinge rate to w with at most max_torque (the stall torque); the
 * torque reacts on the shell through the hinge. */
typedef struct {
  double rate_limit_deg_s; /* actuator.tip_rate_deg_s, deg/s, > 0 (default 360; the
                              paper does not give its motor's speed) */
  double gain_per_s;       /* position gain, 1/s, > 0 (default 50) */
  double max_torque_nm;    /* actuator.tip_torque_nm: stall torque, N m, > 0 (default 0.2;
                              the paper gives no motor: below about 0.055 N m the tip of
                              the paper's scenarios stalls under rft) */
} bw_tipmotor_def;

BW_API bw_tipmotor_def bw_tipmotor_default(void);

BW_API bw_status bw_tipmotor_check(const bw_tipmotor_def *d, char *err, size_t errlen);

/* the commanded roll rate, rad/s: psi and psi_target in rad, target_rate in
 * rad/s (the feed-forward, may be 0) */
BW_API double bw_tipmotor_rate(const bw_tipmotor_def *d, double psi_rad, double psi_target_rad,
                               double target_rate_rad_s);

/* ---- the roll about the axis: shell and tip against the motor ----
 * Two rotors about the robot's axis: the shell with the inner mass (which
 * cannot turn on its slider) and the tip on its hinge. The motor drives the
 * hinge rate psidot toward the commanded rate (bw_tipmotor_rate of the roll
 * target) with at most max_torque_nm, its reaction on the shell; the medium
 * holds the shell's roll with at most shell_hold_nm (its static friction)
 * and resists the tip's (absolute) roll with at most tip_resist_nm. Each
 * step of dt is the engine's velocity-level problem of these three bounded
 * rows (each either meets its target rate or pushes at a bound), solved
 * exactly over its active sets, then positions by the new rates. A motor
 * whose torque exceeds the shell's hold turns the shell while it
 * accelerates or brakes the tip; a hold above the motor's torque keeps the
 * shell exactly still. */
typedef struct {
  double shell_inertia_kg_m2; /* > 0 */
  double tip_inertia_kg_m2;   /* > 0 */
  double shell_hold_nm[2];    /* the shell's roll held rolling +e, -e, N m, >= 0 */
  double tip_resist_nm[2];    /* the tip's roll resisted rolling +e, -e, N m, >= 0 */
  bw_tipmotor_def motor;
  double dt_s;                /* step, s, > 0 (the engine's) */
} bw_roll_rotor_def;

/* the rotors' state between steps */
typedef struct {
  double shell_rad_s, tip_rad_s; /* the shell's and the tip's roll rates, +e, rad/s */
  double shell_roll_rad;         /* the shell's roll from the start, rad */
  double psi_rad;                /* the tip's roll on the shell, rad, unwrapped */
  double slid_m;                 /* the distance slid forward so far, m */
  double t_s;                    /* s */
  int set;                       /* the last step's active set (a hint) */
} bw_roll_rotor_state;

/* at rest at t = 0: shell roll 0, psi at the roll target's start */
BW_API void bw_roll_rotor_start(const bw_roll_def *roll, bw_roll_rotor_state *s);

/* one step of dt_s (> 0; d->dt_s is not used) in which the shell slides
 * dslid_m (>= 0) forward (a distance-based duty cycle's target moves with
 * it); d's holds and resistances may change from step to step. d and roll
 * are not checked here (bw_roll_rotor_run checks them): BW_ESOLVER when no
 * active set is consistent */
BW_API bw_status bw_roll_rotor_step(const bw_roll_rotor_def *d, const bw_roll_def *roll,
                                    bw_roll_rotor_state *s, double dt_s, double dslid_m, char *err,
                                    size_t errlen);

/* The rotors from rest (shell roll 0, psi at the target's start) under the
 * roll target *roll (a distance-based duty cycle counts the forward sliding
 * of the shell's axial velocity u_m_s[k] over step k, k < n): the shell's
 * roll at the end (rad, +e right-handed), the distance slid forward (m) and
 * the tip's roll on the shell (rad, unwrapped); any output may be NULL.
 * BW_EINPUT for a bad def. */
BW_API bw_status bw_roll_rotor_run(const bw_roll_rotor_def *d, const bw_roll_def *roll,
                                   const double *u_m_s, int n, double *shell_roll_rad,
                                   double *slid_m, double *psi_rad, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
