/* reduced/include/reduced.h — the reduced models' doorway: everything here
 * needs no rigid-body engine and no medium (core, SUNDIALS, GSL only):
 *   - the hybrid stick-slip thrust model, exact and its CVODE twin (thrust.h);
 *   - the bicycle, needle and tabulated needle kinematics on SE(3)
 *     (kinematics.h);
 *   - the actuator laws and the roll schedule both the reduced models and the
 *     3D robot use (actuator.h);
 *   - trajectories, summaries and segment fits, shared with the 3D run
 *     (traj.h);
 *   - the reduced pipeline (thrust speed -> needle path), comparing two paths
 *     and fitting the needle model to a path (below). */
#ifndef BW_REDUCED_H
#define BW_REDUCED_H

#include <signal.h>
#include <stddef.h>

#include "core.h"
#include "actuator.h"
#include "kinematics.h"
#include "thrust.h"
#include "traj.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the reduced pipeline ---- */

/* The stroke-resolved pose model's medium at a pose: what a robot there,
 * its tip at roll psi on the shell, meets in one stroke (the co-simulation's
 * quasi-static answers, engine-free here) */
typedef struct {
  double fwd_n, back_n;    /* the axial stick bounds: resistance to sliding forward, back, N */
  double fwd[4], back[4];  /* the lateral twist per metre slid forward, per metre slid back:
                              slip along body +y, +z of the rear face centre (1) and turn
                              rates about body +y, +z (rad/m), the body frame rolled with
                              the shell (as a turn table row's) */
  double tip_resist_nm[2]; /* the medium's hold on the tip's roll, rolling +e, -e, N m */
  double roll_per_m;       /* the shell's roll about body +x per metre slid forward, rad/m */
} bw_stroke_row;

/* the stroke row with the body at pos_m (world, m) and rotation R (body ->
 * world, row-major) and the tip at psi_rad on the shell: BW_OK or a status
 * with a message in err */
typedef bw_status (*bw_stroke_row_fn)(void *user, const double pos_m[3], const double R[9],
                                      double psi_rad, bw_stroke_row *row, char *err, size_t errlen);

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
  /* The stroke-resolved pose model (reduced.pose_strokes = resolved): with
   * stroke_row set, the thrust model runs over the whole duration with
   * moving bounds (bw_thrust_run_opts.bounds, pieces of at most
   * stroke_dt_s), read at the body's present pose and the tip's present
   * roll, and carries the body: each piece's net axial sliding along body
   * +x, its forward sliding by the row's forward twist and its sliding back
   * by the backward one (table_scale applied), the shell rolled by the
   * row's roll_per_m times the forward sliding (a row that is not finite,
   * or negative bounds or hold, is BW_EINPUT). A run that leaves the
   * bounds stops at the crossing, its net displacement the thrust model's
   * there; the run ends at duration_s (the thrust run's last cycle is cut
   * there), and its net displacement, mean axial speed and thrust mean
   * velocity are the thrust model's own sliding to the end or the
   * crossing (over that time); d->speed_m_s is not used.
   * The tip's roll on the shell is the motor's (the rotor, its shell held):
   * it lags a target that moves with the forward sliding. The weight's part
   * along the pitched axis is the thrust model's axial field. Without
   * stroke_row (default) the thrust model gives one mean speed and the
   * needle model the path. */
  bw_stroke_row_fn stroke_row;
  void *stroke_user;
  double stroke_dt_s;          /* > 0 with stroke_row (the engine's step) */
  bw_roll_rotor_def rotor;     /* with stroke_row: the tip's rotor, its inertia and motor
                                  (the shell's inertia and hold and dt_s are not used: the
                                  shell is held, the steps are the pieces; the tip's
                                  resistance comes from the rows) */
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
  double k_max;            /* the bound of kappa (1/m: 1 / the robot's length) or of lambda
                              (BW_FIT_TABLE_SCALE_MAX); the lower bound is 0 */
  double v_max_m_s;        /* the bound of |u1|: twice |v0|, u1 keeping v0's sign, m/s */
  int at_bound;            /* the result lies at a bound (within 0.1 % of its range) */
} bw_needle_fit;

#define BW_FIT_TABLE_SCALE_MAX 10.0

/* The needle model's curvature (or, with d->needle.table set, the tabulated
 * model's scale lambda) and speed fitted to the path ref by nonlinear least
 * squares over the whole 3D path (GSL gsl_multifit_nlinear, trust region,
 * finite-difference Jacobian): minimises sum_i |p_needle(t_i) - p_ref(t_i)|^2
 * over ref's samples, p the material point point_x_m ahead of the shell origin
 * on the axis (bw_traj_point) in both, the needle def d->needle (its roll mode,
 * start pose) under d's roll schedule; starts from k0 (kappa, 1/m, or
 * lambda) and v0. Bounded (each parameter through a cosine map of its
 * interval, so the iteration never leaves it): kappa in [0, 1 / L] with L the
 * robot's length (d->bounds.length_m; a turn tighter than the robot's own
 * length is not a needle's), lambda in [0, BW_FIT_TABLE_SCALE_MAX], u1 between 0
 * and 2 v0. BW_EINPUT for fewer than 3 samples or a bad guess. */
BW_API bw_status bw_needle_fit_path(const bw_reduced_def *d, const bw_traj *ref, double point_x_m,
                                    double k0, double v0, bw_needle_fit *out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
