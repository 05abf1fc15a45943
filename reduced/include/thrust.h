/* reduced/thrust.h — the reduced hybrid stick-slip thrust model (paper §III-B, D).
 *
 * Two bodies on the body axis e (rear -> tip, forward = +e): shell s1 (mass m1)
 * and inner mass s2 (m2), x = s1 - s2.
 *   m1 s1'' = -k1 x - J k2 (x - b) + F - Fi + Fm    m2 s2'' = -(same spring and F) + Fi
 * J = [x > x_c], b = x_c (the inequality s2 - s1 < 0, alias rear) or
 * J = [-x > x_c], b = -x_c (the Heaviside notation J(s2 - s1), alias front). With x_c = 0 this is -(k1 + J k2) x; with a
 * gap the impact spring acts from contact on (the literal -(k1 + J k2) x would
 * make the force jump by k2 x_c at the stop and chatter there without end);
 * F = eta(t) (F_max - alpha_s x), eq. (7) as printed (or F_max + alpha_s x, the
 * softening reading), optionally clamped to [0, F_max];
 * Fi: Coulomb friction mu1 m2 g of the inner mass on the relative velocity;
 * Fm: the medium holds the shell with any force in [-f_fwd, +f_back] and
 * resists sliding with -f_fwd (forward) or +f_back (backward).
 * Four states (shell first): Stick-Stick, Slip-Stick, Stick-Slip, Slip-Slip;
 * the transitions of Table I consistent, or its Slip-Slip row as printed.
 *
 * bw_thrust_run() integrates it exactly (closed form between events);
 * bw_thrust_run_cvode() is an independent CVODE cross-check. */
#ifndef BW_THRUST_H
#define BW_THRUST_H

#include <signal.h>
#include <stddef.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* which reading of §III-B's one sentence "The hybrid spring condition is
 * s2 - s1 < 0, denoted J(s2 - s1), a Heaviside step function" puts the stop */
typedef enum {
  BW_THRUST_STOP_INEQUALITY = 0, /* J = 1 while s2 - s1 < 0: J = [x > x_c] (alias rear) */
  BW_THRUST_STOP_HEAVISIDE = 1,  /* J = H(s2 - s1), 1 while s2 - s1 > 0: J = [-x > x_c]
                                    (alias front) */
  BW_THRUST_STOP_REAR = BW_THRUST_STOP_INEQUALITY,
  BW_THRUST_STOP_FRONT = BW_THRUST_STOP_HEAVISIDE
} bw_thrust_stop_side;

/* the sign of alpha in eq. (7), F = eta (F_max - alpha (s1 - s2)) */
typedef enum {
  BW_THRUST_EQ7_AS_PRINTED = 0, /* F = eta (F_max - alpha_s x): with eq. (4) the
                                   stiffness k1 + alpha_s along the stroke */
  BW_THRUST_EQ7_SOFTENING = 1   /* F = eta (F_max + alpha_s x): the force grows as x
                                   grows, stiffness k1 - alpha_s (needs alpha_s < k1) */
} bw_thrust_eq7_sign;

/* which transition table (Table I) the exact and CVODE integrators follow */
typedef enum {
  BW_THRUST_TABLE_CONSISTENT = 0, /* the contact whose velocity reaches zero sticks
                                     (if its bound holds) */
  BW_THRUST_TABLE_AS_PRINTED = 1  /* the Slip-Slip row as printed: shell velocity zero
                                     -> Slip-Stick, relative velocity zero -> Stick-Slip;
                                     the named stuck contact is arrested impulsively */
} bw_thrust_table;

/* which body gets which of Table II's masses (0.164 kg, 0.3 kg) */
typedef enum {
  BW_THRUST_MASSES_TEXT = 0, /* the symbols and text: m1 = 0.164 kg is the shell */
  BW_THRUST_MASSES_TABLE = 1 /* Table II's descriptions: the outer body (shell) 0.3 kg,
                                the inner body 0.164 kg */
} bw_thrust_masses;

/* the four states of Table I (shell first) */
typedef enum {
  BW_THRUST_STICK_STICK = 0,
  BW_THRUST_SLIP_STICK = 1,
  BW_THRUST_STICK_SLIP = 2,
  BW_THRUST_SLIP_SLIP = 3
} bw_thrust_state;

/* what ended a segment */
typedef enum {
  BW_THRUST_EV_ETA = 0,     /* square-wave edge (eta switches on or off) */
  BW_THRUST_EV_STOP,        /* J switch: x crosses the stop position */
  BW_THRUST_EV_SATURATION,  /* F enters or leaves its clamp (x = 0 or F_max/alpha_s) */
  BW_THRUST_EV_SHELL_ZERO,  /* shell velocity reaches zero */
  BW_THRUST_EV_REL_ZERO,    /* relative velocity v1 - v2 reaches zero */
  BW_THRUST_EV_BOUND,       /* force holding the stuck shell reaches -f_fwd or +f_back */
  BW_THRUST_EV_PIECE        /* moving bounds (bw_thrust_run_opts.bounds): a piece ended and
                               the bounds were read again */
} bw_thrust_event_kind;

/* model parameters; defaults (bw_thrust_default) are Table II of the paper with
 * m1 = shell, m2 = inner (the paper's symbols and text) */
typedef struct {
  double shell_mass_kg;       /* m1, 0.164 */
  double inner_mass_kg;       /* m2, 0.3 */
  double inner_friction;      /* mu1, inner vs shell, 0.05 */
  double spring_n_m;          /* k1, 244 */
  double impact_spring_n_m;   /* k2, 2500 */
  double impact_gap_m;        /* x_c, >= 0, 0: free travel before the stop engages */
  bw_thrust_stop_side stop_side; /* inequality */
  double freq_hz;             /* square-wave frequency f, 10 */
  double fmax_n;              /* F_max, 2 */
  double duty;                /* on fraction of each period, (0,1), 0.5 */
  double solenoid_coeff_n_m;  /* alpha_s in eq. (7), >= 0, 200 */
  bw_thrust_eq7_sign eq7_sign; /* as_printed */
  int saturate;               /* 1: F limited to [0, F_max]; 0: linear law */
  bw_thrust_table table;      /* Table I reading, consistent */
  double drag_fwd_n;          /* f_fwd, bw_thrust_cylinder_drag of the defaults (1.4475 N:
                                 mantle and both ends at d = 0.045 m) */
  double drag_back_n;         /* f_back, same */
  double gravity_m_s2;        /* g, 9.81 */
  double axial_accel_m_s2;    /* a uniform field along +e on both bodies, m/s^2, 0: the
                                 weight's part along a pitched axis, g sin(pitch) (> 0
                                 pulls forward, nose down). Exact: the shell's bounds
                                 shift by (m1 + m2) a (f_fwd - M a, f_back + M a, both
                                 must stay >= 0) and the inner mass's share m2 a acts
                                 on x as a constant internal force, whose potential is
                                 booked in spring_change_j */
  double diverge_x_m;         /* divergence bound on |x|, 0.1 (half the 0.2 m body,
                                 ~12 F_max/k1); beyond it the run is diverged */
} bw_thrust_def;

/* Table II defaults (see the field comments) */
BW_API bw_thrust_def bw_thrust_default(void);

/* set d->axial_accel_m_s2 to the axial pull accel_m_s2 (e.g. g . e, the
 * weight's part along the axis), held just inside the bounds the drags allow
 * (a pull that alone would slide the robot past f_fwd or f_back is held at the
 * bound it would pass), so that bw_thrust_run accepts it */
BW_API void bw_thrust_set_axial_pull(bw_thrust_def *d, double accel_m_s2);

/* Table II's two masses under a reading: shell and inner mass, kg */
BW_API void bw_thrust_paper_masses(bw_thrust_masses reading, double *shell_kg, double *inner_kg);

/* names of the readings ("inequality", "as_printed", "consistent", "text", ...;
 * never NULL) */
BW_API const char *bw_thrust_stop_side_name(bw_thrust_stop_side s);
BW_API const char *bw_thrust_eq7_sign_name(bw_thrust_eq7_sign s);
BW_API const char *bw_thrust_table_name(bw_thrust_table t);
BW_API const char *bw_thrust_masses_name(bw_thrust_masses m);

/* Table I of a reading: the state a segment in state `from` enters when the
 * shell velocity (shell_zero = 1) or the relative velocity (shell_zero = 0)
 * reaches zero */
BW_API bw_thrust_state bw_thrust_table_target(bw_thrust_table t, bw_thrust_state from, int shell_zero);

/* axial Coulomb resistance of a fully buried horizontal cylinder with flat ends
 * under sigma = gamma rho g d: mu gamma rho g d (2 pi R L + 2 pi R^2), N.
 * mu: friction coefficient, gamma: -, rho_kg_m3, g (m/s^2), depth_m of the axis,
 * radius_m, length_m. */
BW_API double bw_thrust_cylinder_drag(double mu, double gamma, double rho_kg_m3, double g,
                                      double depth_m, double radius_m, double length_m);

/* BW_OK, or BW_EINPUT with a message naming the bad field. err may be NULL. */
BW_API bw_status bw_thrust_validate(const bw_thrust_def *d, char *err, size_t errlen);

/* one sample on the sample grid t = i / sample_hz */
typedef struct {
  double t;            /* s */
  double s1, s2;       /* shell and inner positions along e, m */
  double v1, v2;       /* velocities, m/s */
  double force;        /* solenoid force F on the shell, N */
  bw_thrust_state state;
} bw_thrust_sample;

typedef struct {
  double t;                    /* s */
  bw_thrust_event_kind kind;
  bw_thrust_state before, after;
} bw_thrust_event;

/* moving bounds: the medium's resistance to the shell sliding forward
 * (*fwd_n) and back (*back_n), N, >= 0, and the axial field (*accel_m_s2,
 * as bw_thrust_def.axial_accel_m_s2, held at the bounds as
 * bw_thrust_set_axial_pull holds it) at time t_s with the shell at s1_m,
 * having slid forward_m forward so far (its slides back not subtracted):
 * e.g. a robot
 * whose pose changes along its path and whose tip's roll follows the
 * forward sliding; BW_OK or a status with a message in err */
typedef bw_status (*bw_thrust_bounds_fn)(void *user, double t_s, double s1_m, double forward_m,
                                         double *fwd_n, double *back_n, double *accel_m_s2,
                                         char *err, size_t errlen);

/* what to run and where to put the results; bw_thrust_run_default() gives
 * 20 cycles, no skip, no samples, no events stored, rtol 1e-10 */
typedef struct {
  int cycles;                  /* square-wave periods to simulate, > 0 */
  int skip_cycles;             /* first cycles left out of the mean velocity, [0, cycles) */
  double sample_hz;            /* sample rate, Hz (per unit tau in dimensionless runs); 0 = none */
  bw_thrust_sample *samples;   /* caller's array or NULL */
  size_t sample_cap;           /* its capacity; samples beyond it are counted, not stored */
  bw_thrust_event *events;     /* caller's array or NULL */
  size_t event_cap;            /* its capacity */
  double rtol;                 /* CVODE relative tolerance (cross-check only) */
  volatile sig_atomic_t *stop; /* NULL (default) or a flag (e.g. set by SIGINT): once it is
                                  set the run returns BW_EINTERRUPTED at the next segment
                                  (segments are microseconds of work) */
  /* moving bounds (the exact integrator only): NULL (default), else read at
   * the start and at every event, and segments are cut into pieces of at
   * most bounds_dt_s (> 0), each closed form at the bounds read at its
   * start; they replace the def's drag_fwd_n, drag_back_n and
   * axial_accel_m_s2 */
  bw_thrust_bounds_fn bounds;
  void *bounds_user;
  double bounds_dt_s;
} bw_thrust_run_opts;

BW_API bw_thrust_run_opts bw_thrust_run_default(void);

/* energy bookkeeping over the run, J: solenoid_work = shell_dissipation +
 * inner_dissipation + kinetic_change + spring_change */
typedef struct {
  double solenoid_work_j;
  double shell_dissipation_j;  /* medium friction on the sliding shell (and, with Table I
                                  as printed, the kinetic energy of its arrests) */
  double inner_dissipation_j;  /* inner vs shell friction (as printed: and the plastic
                                  locks of the inner mass) */
  double kinetic_change_j;
  double spring_change_j;      /* k1 and k2 springs */
} bw_thrust_energy;

typedef struct {
  double mean_velocity_m_s;    /* shell, over cycles [skip_cycles, cycles) */
  double net_displacement_m;   /* shell position at the end (starts at 0) */
  double state_fraction[4];    /* time fractions over [skip_cycles, cycles), by bw_thrust_state */
  size_t events;               /* events in the run (all, also those not stored) */
  size_t samples;              /* samples on the grid (all, also those not stored) */
  int diverged;                /* 1 when the run stopped on divergence */
  double diverge_time_s;       /* when it stopped (or NaN) */
  double t_end_s;              /* time reached */
  double forward_m;            /* distance the shell slid forward over the run, slides back
                                  not subtracted (>= net_displacement_m) */
  double s1, s2, v1, v2;       /* final state, m, m/s */
  bw_thrust_state state;       /* final state */
  bw_thrust_energy energy;     /* exact integrator only; zero from CVODE */
} bw_thrust_summary;

/* exact event-driven integration from rest (x = 0, t = 0, eta on) for
 * o->cycles cycles. Stores samples/events into the caller's arrays (may be
 * NULL); allocates nothing. Returns BW_OK; BW_EDIVERGED (summary filled,
 * diverged = 1) when |x| exceeds d->diverge_x_m or a value is not finite;
 * BW_EINPUT for bad input; BW_ESOLVER when no or several stick/slip modes
 * are consistent at an event. out must not be NULL; err may be NULL. */
BW_API bw_status bw_thrust_run(const bw_thrust_def *d, const bw_thrust_run_opts *o,
                               bw_thrust_summary *out, char *err, size_t errlen);

/* the same model integrated by CVODE (Adams, rtol o->rtol) with root functions
 * for the same events; same outputs except the energy terms. Allocates the
 * solver (once per run). */
BW_API bw_status bw_thrust_run_cvode(const bw_thrust_def *d, const bw_thrust_run_opts *o,
                                     bw_thrust_summary *out, char *err, size_t errlen);

/* ---- corrected dimensionless form ----
 * chi = s k1 / F_max, tau = t omega_n, omega_n = sqrt(k1 / m1):
 *   chi1'' = -(1 + J kappa) chi + eta(Omega tau / 2 pi) phi(chi) - beta sgn + alpha
 *   mu chi2'' = (1 + J kappa) chi - eta phi(chi) + beta sgn
 * phi(chi) = 1 - a_s chi (clamped to [0, 1] when saturated). */
typedef struct {
  double mu;           /* m2 / m1 */
  double kappa;        /* k2 / k1 */
  double alpha_fwd;    /* f_fwd / F_max */
  double alpha_back;   /* f_back / F_max */
  double beta;         /* mu1 m2 g / F_max (inner friction) */
  double a_s;          /* alpha_s / k1 */
  double omega;        /* Omega = 2 pi f / omega_n */
  double duty;         /* D */
  double gap;          /* chi_c = x_c k1 / F_max */
  double diverge_chi;  /* diverge_x_m k1 / F_max */
  bw_thrust_stop_side stop_side;
  bw_thrust_eq7_sign eq7_sign;
  int saturate;
  bw_thrust_table table;
} bw_thrust_nondim;

/* the dimensional scales that the groups drop */
typedef struct {
  double shell_mass_kg, spring_n_m, fmax_n, gravity_m_s2;
} bw_thrust_scales;

/* def -> groups and scales (BW_EINPUT on an invalid def) */
BW_API bw_status bw_thrust_to_nondim(const bw_thrust_def *d, bw_thrust_nondim *nd,
                                     bw_thrust_scales *sc, char *err, size_t errlen);
/* groups and scales -> def (BW_EINPUT on bad groups) */
BW_API bw_status bw_thrust_from_nondim(const bw_thrust_nondim *nd, const bw_thrust_scales *sc,
                                       bw_thrust_def *d, char *err, size_t errlen);

/* exact run in dimensionless variables: times in tau, positions in chi,
 * velocities in dchi/dtau, o->sample_hz in samples per unit tau; energies in
 * units of F_max^2 / k1. */
BW_API bw_status bw_thrust_run_nondim(const bw_thrust_nondim *nd, const bw_thrust_run_opts *o,
                                      bw_thrust_summary *out, char *err, size_t errlen);

/* names for output: "stick_stick" ..., "eta" ... (never NULL) */
BW_API const char *bw_thrust_state_name(bw_thrust_state s);
BW_API const char *bw_thrust_event_name(bw_thrust_event_kind k);

#ifdef __cplusplus
}
#endif
#endif
