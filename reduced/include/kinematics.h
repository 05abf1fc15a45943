/* reduced/kinematics.h — the reduced kinematic models (paper §III-A, ref. [14]):
 * the 2D bicycle of eq. (3) and the 3D needle model of Webster et al. (2006) on
 * SE(3). Both take piecewise-constant inputs and propagate in closed form (exact
 * arcs and screw motions), so a sampled pose carries no integration error.
 *
 * Schedules are plain arrays of (time, value) points: the value of point i holds
 * on [t_i, t_{i+1}); before the first point the first value holds, after the
 * last the last. Times in s, angles in rad (degrees exist only at the edge:
 * "steering.schedule = 0:0, 30:180" becomes {{0, 0}, {30, BW_PI}}). */
#ifndef BW_ROBOT_KINEMATICS_H
#define BW_ROBOT_KINEMATICS_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* one point of a piecewise-constant schedule */
typedef struct {
  double t_s;   /* time from which value holds, s */
  double value; /* held value: steering sign (bicycle) or roll angle psi, rad (needle) */
} bw_kin_point;

/* ---- 2D bicycle, eq. (3): xdot = v cos th, ydot = v sin th, thdot = v tan(phi)/L ---- */

typedef struct {
  double wheelbase_m; /* L, distance between the two no-slip points, m (default 0.2, Table II) */
  double steer_rad;   /* phi0, steering angle magnitude, rad, in [0, pi/2) (default 22 deg) */
  double speed_m_s;   /* forward speed v of the rear point, m/s, any sign (default 1e-3) */
  double x0_m, y0_m;  /* start of the rear point, m (default 0, 0) */
  double theta0_rad;  /* start heading from +x toward +y, rad (default 0) */
} bw_bicycle_def;

typedef struct {
  double t_s;       /* sample time, s */
  double x_m, y_m;  /* rear point, m */
  double theta_rad; /* heading, rad (continuous, not wrapped) */
  int sign;         /* steering sign in force at t_s: +1 turns toward +y (left), -1 right */
} bw_bicycle_pose;

/* defaults above: Table II's L = 0.2 m and phi0 = 22 deg, R = L/tan(phi0) = 0.495 m */
BW_API bw_bicycle_def bw_bicycle_default(void);

/* turning radius of the rear point, m: R = L / tan(phi0) (fig. 3); +inf for phi0 = 0 */
BW_API double bw_bicycle_radius(const bw_bicycle_def *def);

/* Sample the bicycle path at times t_s[0..nt-1] (nondecreasing, >= 0, s) under the
 * binary steering schedule sched[0..nsched-1] (times strictly increasing; value > 0
 * steers +phi0, value < 0 steers -phi0, 0 is rejected: the paper's steering has no
 * straight). Each segment is an exact circular arc. out has nt entries.
 * Returns BW_OK, or BW_EINPUT with a message in err (may be NULL). */
BW_API bw_status bw_bicycle_sample(const bw_bicycle_def *def, const bw_kin_point *sched, int nsched,
                                   const double *t_s, int nt, bw_bicycle_pose *out, char *err,
                                   size_t errlen);

/* Turn per-segment distances into a time schedule for bw_bicycle_sample: segment i
 * covers dist_m[i] (> 0, m) of rear-point travel with sign value[i], at speed
 * speed_m_s (!= 0). out[i].t_s = sum_{j<i} dist_m[j] / |speed|. out has n entries. */
BW_API bw_status bw_bicycle_schedule_from_distances(const double *dist_m, const double *value, int n,
                                                    double speed_m_s, bw_kin_point *out, char *err,
                                                    size_t errlen);

/* The bicycle's steering sign for a bevel roll angle psi (rad): +1 if cos(psi) > 0
 * (psi near 0 turns toward +y), -1 if cos(psi) < 0, 0 when |cos(psi)| < 1e-9 (a
 * roll of +-90 deg pitches and has no planar counterpart). */
BW_API int bw_bicycle_sign_from_roll(double psi_rad);

/* ---- 3D needle model (Webster et al. 2006) ----
 * Body (shell) frame: +x the robot axis e (rear -> tip), the bevel plane at roll
 * psi = 0 containing +y. The tip bends the path with curvature kappa toward the
 * body direction cos(psi) y + sin(psi) z: psi = 0 turns toward +y, 180 deg toward
 * -y, +90 deg toward +z (with a level start and z up this pitches UP), -90 deg
 * pitches down. The tip frame is the body frame rolled by psi about x; in it the
 * body twist is constant on each input segment,
 *   v = (u1, 0, 0),  w = (psidot, 0, kappa u1),
 * so each segment is the SE(3) exponential of that twist (a circle for psidot = 0,
 * a helix otherwise), evaluated in closed form. The body frame does not roll with
 * the tip: R_body = R_tip Rx(-psi). */

typedef enum {
  BW_NEEDLE_ROLL_HOLD = 0, /* psi(t) = the roll schedule, held between points */
  BW_NEEDLE_ROLL_SPIN,     /* psi(t) = schedule + spin_rate * t */
  BW_NEEDLE_ROLL_DUTY      /* duty-cycled spinning on top of the schedule (below) */
} bw_needle_roll_mode;

/* what a duty cycle's period counts: time, or distance slid forward along
 * the axis (toward the nose: the needle literature's duty cycle over
 * insertion depth) */
typedef enum {
  BW_NEEDLE_DUTY_TIME = 0,
  BW_NEEDLE_DUTY_DISTANCE
} bw_needle_duty_basis;

/* one row of a turn table (the tabulated needle model, below): the body's
 * axial speed and lateral twist per metre slid forward while the tip is held
 * at roll psi */
typedef struct {
  double psi_rad;  /* tip roll, rad */
  double speed;    /* axial speed at this roll as a multiple of the def's speed_m_s (>= 0) */
  double slip[2];  /* lateral velocity of the body origin along body +y, +z per unit
                      axial speed (sideslip, 1) */
  double turn[2];  /* turn rates about body +y, +z per metre slid, rad/m: the axis turns
                      toward turn[1] y - turn[0] z */
} bw_needle_twist;

/* The pose-dependent needle model's row: the body's twist per unit axial
 * speed (as a turn table row, speed a multiple of the def's speed_m_s) with
 * the body at pos_m (its origin, world, m) and rotation R (body -> world,
 * row-major 3x3) and the tip at roll psi_rad. It cannot fail: a model whose
 * rows can keeps its own status (bw_pose_grid). */
typedef void (*bw_needle_row_fn)(void *user, const double pos_m[3], const double R[9],
                                 double psi_rad, bw_needle_twist *row);
/* the speed a distance-based duty cycle counts at a pose (same arguments):
 * the distance slid forward per unit time, the strokes' slides back not
 * subtracted, as a multiple of the def's speed_m_s (>= 0) */
typedef double (*bw_needle_speed_fn)(void *user, const double pos_m[3], const double R[9],
                                     double psi_rad);

typedef struct {
  double curvature_per_m; /* kappa = tan(phi0)/L, 1/m (default tan(22 deg)/0.2 = 2.0203) */
  double speed_m_s;       /* u1, forward speed along +x body, m/s, any sign (default 1e-3) */
  bw_needle_roll_mode mode; /* how psi(t) is made (default BW_NEEDLE_ROLL_HOLD) */
  double spin_rate_rad_s; /* BW_NEEDLE_ROLL_SPIN: constant roll rate, rad/s (default 0) */
  double duty_period_s;   /* BW_NEEDLE_ROLL_DUTY: period T, s (default 1) */
  double duty;            /* BW_NEEDLE_ROLL_DUTY: spinning fraction d in [0, 1] (default 0.5);
                             each period spins for d T first, then holds (1 - d) T, so the
                             effective curvature is (1 - d) kappa toward the held angle */
  int duty_turns;         /* BW_NEEDLE_ROLL_DUTY: full turns per spin phase, >= 1 (default 1);
                             the spin rate is 2 pi turns / (d T) */
  bw_needle_duty_basis duty_basis; /* BW_NEEDLE_ROLL_DUTY: what the period counts (default
                             TIME: duty_period_s); DISTANCE: duty_period_m slid forward, the
                             tip spinning for the first d of it, so at the speed u > 0 the
                             period in time is duty_period_m / u (u <= 0: no spin) */
  double duty_period_m;   /* BW_NEEDLE_ROLL_DUTY, DISTANCE: period P, m slid, > 0 (default 0.02) */
  double pos0_m[3];       /* start position of the body origin, world, m (default 0) */
  double quat0[4];        /* start orientation body -> world, (w, x, y, z) (default identity) */
  /* The tabulated needle model: with table set, the body (which does not roll with
   * the tip) moves with the body twist, per unit axial speed u = speed_m_s speed(psi),
   *   v = (1, lambda slip_y(psi), lambda slip_z(psi)),  w = (0, lambda turn_y(psi), lambda turn_z(psi))
   * instead of the circle kappa toward psi (curvature_per_m is then unused).
   * The rows are linear in psi between table points, periodic in 2 pi. Held psi
   * gives one screw motion per segment (a circle when slip . turn = 0, else a
   * helix); while psi turns, the segment is split so psi moves at most
   * BW_NEEDLE_TABLE_DPSI per piece, each piece at its mid-psi twist. The plain
   * needle is the table speed = 1, slip = 0, turn = kappa (-sin psi, cos psi). */
  const bw_needle_twist *table; /* NULL (default): the circle kappa */
  int ntable;             /* rows, >= 1; psi strictly increasing over less than 2 pi */
  double table_scale;     /* lambda, scales slip and turn together, so the point without
                             sideslip stays where it is (default 1) */
  /* The pose-dependent model: with row set (and a table, which then only
   * gives the speed that times a distance-based duty cycle's phases unless
   * row_forward is set), the
   * twist comes from row at the body's present pose instead of the table's
   * row at psi; each segment is split into pieces of at most row_step_m
   * slid (and BW_NEEDLE_TABLE_DPSI of psi), each moved by the row at the
   * pose halfway along it (the explicit midpoint rule), lambda applied. */
  bw_needle_row_fn row;   /* NULL (default) */
  void *row_user;
  double row_step_m;      /* m slid per piece, > 0 (default 0.002) */
  /* with row set: the clock of a distance-based duty cycle, the forward
   * sliding at the present pose (row_user's), walked in steps of at most
   * row_step_m; NULL (default): the table's speed at psi */
  bw_needle_speed_fn row_forward;
  /* with row and row_forward set: the shell's roll about its own axis per
   * metre slid forward at the present pose, rad/m (the tip motor's reaction
   * past the shell's hold while it turns the tip, bw_roll_rotor_run), so
   * the body turns about +x at row_roll x the forward sliding and the bevel's
   * roll in the world is the shell's plus psi; NULL (default): no roll */
  bw_needle_speed_fn row_roll;
  /* the tip motor's lag (BW_NEEDLE_ROLL_HOLD only): > 0, psi follows each
   * step of the schedule as the co-simulation's motor loop does, psidot =
   * clamp(tip_gain_per_s (target - psi), +-tip_rate_rad_s) (the rate
   * limit, then the position loop's exponential approach; torque assumed
   * sufficient), from psi(0) = the first target; 0 (default): at once */
  double tip_rate_rad_s;
  double tip_gain_per_s;  /* > 0 when tip_rate_rad_s > 0 (default 50, the motor's) */
  /* the first stroke from rest (the thrust model's first cycle, the spring
   * starting unloaded, slides further than its steady ones): over
   * [k start_dt_s, (k + 1) start_dt_s), k < nstart, the speed is speed_m_s x
   * start_gain[k] (< 0: sliding back), then speed_m_s; NULL (default): none */
  const double *start_gain;
  /* with start_gain, row and row_forward set: the distance-based duty
   * cycle's clock over the same intervals, the forward sliding over
   * interval k as start_forward_gain[k] (>= 0) x speed_m_s x row_forward
   * (a first stroke that slides back as well as forward is not counted by
   * its net); NULL (default): start_gain[k] */
  const double *start_forward_gain;
  /* with start_gain, start_forward_gain, row and row_forward set, on a
   * distance-based duty cycle: 1 when the two are the first cycle's own axial
   * speed and forward sliding per unit time over interval k (multiples of
   * speed_m_s), not gains on the row's at the present pose: a first stroke whose tip turns while it slides sweeps
   * the rolls, and its motion is not that of any one roll's row (the shell's
   * roll stays its per metre slid forward); 0 (default): gains */
  int start_own;
  /* with start_own (required, finite): the first cycle's own lateral twist
   * over interval k, start_lateral[k] = (slip y, slip z, turn y, turn z) per
   * unit time in the body frame, multiples of speed_m_s (m/s, rad/s per m/s;
   * times table_scale as the rows'); NULL (default) without start_own */
  const double (*start_lateral)[4];
  int nstart;             /* >= 1 with start_gain */
  double start_dt_s;      /* > 0 with start_gain */
} bw_needle_def;

#define BW_NEEDLE_TABLE_DPSI (0.25 * BW_PI / 180.0)

/* the table's row at psi (rad), linear between rows, periodic; the scale not
 * applied. BW_EINPUT (out untouched) without def, out or a table, or when the
 * table is one the sampler refuses (rows, finite fields, speed >= 0, psi
 * increasing over less than 2 pi, table_scale >= 0). */
BW_API bw_status bw_needle_twist_at(const bw_needle_def *def, double psi_rad, bw_needle_twist *out,
                                    char *err, size_t errlen);

typedef struct {
  double t_s;       /* sample time, s */
  double pos_m[3];  /* body origin, world, m */
  double quat[4];   /* body -> world rotation (w, x, y, z), w >= 0 */
  double roll_rad;  /* R = Rz(yaw) Ry(pitch) Rx(roll), as every roll-pitch-yaw in
                       burrow: roll about the body axis, rad */
  double pitch_rad; /* standard pitch: > 0 tilts the axis below the horizontal (nose
                       down, z up), i.e. minus its elevation, rad */
  double yaw_rad;   /* heading of the axis from +x toward +y, rad, (-pi, pi] */
  double psi_rad;   /* tip roll angle in force at t_s, rad (spin included, not wrapped) */
} bw_needle_pose;

/* defaults above (Table II: L = 0.2 m, phi0 = 22 deg) */
BW_API bw_needle_def bw_needle_default(void);

/* the roll's part of a def (mode, spin rate, duty cycle) checked: BW_OK or
 * BW_EINPUT with a message starting "who: " (the needle model's and the
 * robot's tip roll share this rule) */
BW_API bw_status bw_needle_roll_check(const bw_needle_def *d, const char *who, char *err,
                                      size_t errlen);

/* the tip roll angle psi(t), rad, for the given def and roll schedule (may be
 * NULL with nroll = 0: psi = 0 plus spin) */
BW_API double bw_needle_roll_at(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                                double t_s);

/* the same after slid_m metres slid forward (>= 0): the schedule and a
 * time-based spin by t_s, a distance-based duty cycle by slid_m
 * (bw_needle_roll_at is this with slid_m = max(speed_m_s, 0) t_s) */
BW_API double bw_needle_roll_at_slid(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                                     double t_s, double slid_m);

/* Sample the needle path at times t_s[0..nt-1] (nondecreasing, >= 0, s) under the
 * roll schedule roll[0..nroll-1] (angles in rad, times strictly increasing; roll
 * may be NULL with nroll = 0, meaning psi = 0). Segments are split at schedule
 * points, duty-phase edges and sample times; each is one closed-form screw motion.
 * out has nt entries. Returns BW_OK, or BW_EINPUT with a message in err (may be NULL). */
BW_API bw_status bw_needle_sample(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                                  const double *t_s, int nt, bw_needle_pose *out, char *err,
                                  size_t errlen);

/* Where the needle may go: the robot's axis from the body origin to
 * length_m ahead of it along +x body must stay below the free surface and
 * inside the container box. A path that crosses either stops there. */
typedef struct {
  double length_m;     /* the axis segment checked, m, >= 0 (default 0.2) */
  int surface;         /* 1: check the free surface (default 1) */
  double surface_z_m;  /* its height, world z, m (default 0) */
  int container;       /* 1: check the box (default 0) */
  double box_min_m[3], box_max_m[3]; /* the box, world, m */
} bw_needle_bounds;

typedef enum {
  BW_NEEDLE_INSIDE = 0,   /* the path stayed inside to the last sample */
  BW_NEEDLE_BREACHED = 1, /* a point of the axis rose above the free surface */
  BW_NEEDLE_LEFT_BOX = 2  /* a point of the axis left the container */
} bw_needle_exit;

typedef struct {
  bw_needle_exit exit; /* why the path stopped */
  double t_s;          /* when (to 1e-12 s of the crossing), s; the end time if INSIDE */
  int nvalid;          /* samples before the stop; the rest hold the pose at the stop */
  double pos_m[3];     /* the point of the axis that crossed, world, m */
} bw_needle_stop;

BW_API bw_needle_bounds bw_needle_bounds_default(void);

/* bw_needle_sample within bounds (may be NULL: no bounds): a segment whose end
 * is outside is cut at the crossing (bisection on the closed-form segment;
 * the axis is a straight segment, so an end point crosses first), the samples
 * from then on get the pose at the crossing, and *stop (may be NULL) says why
 * and when. The start pose must be inside (else BW_EINPUT). */
BW_API bw_status bw_needle_sample_bounded(const bw_needle_def *def, const bw_needle_bounds *bounds,
                                          const bw_kin_point *roll, int nroll, const double *t_s, int nt,
                                          bw_needle_pose *out, bw_needle_stop *stop, char *err,
                                          size_t errlen);

/* ---- the pose table: the balance at a pose, cached on a grid ----
 * A cell is the row of the robot held level in roll at pitch, with its axis
 * centre at depth below the free surface and its tip at absolute roll psi
 * (the shell's roll plus the tip's on it; the medium sees only their sum,
 * the shell being round), in that cell's body frame. Cells are solved on
 * first use (so a path pays only for the cells it passes) on a grid aligned
 * with a reference pose (pitch0, depth0), and a row at any pose is the
 * trilinear interpolation in (psi, pitch, depth) of the eight cells around
 * it, psi periodic, pitch and depth clamped to the grid (counted), its
 * lateral vectors turned from the cell frame into the body's rolled one.
 * A cell also gives its forward sliding (*forward, the row's speed units:
 * the distance slid forward per unit time, slides back not subtracted) and,
 * with solve_roll, the shell's roll per metre slid forward (*roll, rad/m).
 * Engine-free: the solver is the caller's (the co-simulation's balance). */
typedef bw_status (*bw_pose_cell_fn)(void *user, double psi_rad, double pitch_rad,
                                     double depth_m, bw_needle_twist *row, double *forward,
                                     char *err, size_t errlen);
/* the same with the shell's roll about its axis per metre slid forward
 * there (*roll, rad/m: bw_needle_def.row_roll) */
typedef bw_status (*bw_pose_cell_roll_fn)(void *user, double psi_rad, double pitch_rad,
                                          double depth_m, bw_needle_twist *row, double *forward,
                                          double *roll, char *err, size_t errlen);

typedef struct {
  double psi_step_rad;    /* > 0, 2 pi / it a whole number of rows (default 15 deg) */
  double pitch_step_rad;  /* > 0 (default 5 deg) */
  double pitch_max_rad;   /* |pitch| covered, rad (default 60 deg) */
  double depth_step_m;    /* > 0 (default 0.01) */
  double depth_min_m, depth_max_m; /* depths covered, m (default 0.02, 0.5) */
  double pitch0_rad, depth0_m;     /* a node of the grid (the start pose's) */
  double surface_z_m;     /* the free surface, world z, m (default 0) */
  double centre_x_m;      /* the axis point whose depth counts, body x, m (default 0.1) */
  double speed_ref;       /* the cells' speeds are divided by this (default 1) */
  bw_pose_cell_fn solve;
  bw_pose_cell_roll_fn solve_roll; /* NULL (default), else used instead of solve */
  void *user;
} bw_pose_grid_def;

BW_API bw_pose_grid_def bw_pose_grid_default(void);

typedef struct bw_pose_grid bw_pose_grid;

/* a grid (no cell solved yet); BW_EINPUT for a bad def */
BW_API bw_status bw_pose_grid_create(const bw_pose_grid_def *d, bw_pose_grid **out, char *err,
                              size_t errlen);
BW_API void bw_pose_grid_free(bw_pose_grid *g); /* NULL ok */
/* the row at a pose (bw_needle_row_fn; user = the grid). A cell solve that
 * fails gives zero rows from then on; bw_pose_grid_status says why. */
BW_API void bw_pose_grid_row(void *grid, const double pos_m[3], const double R[9], double psi_rad,
                      bw_needle_twist *row);
/* the forward sliding at a pose (bw_needle_speed_fn; user = the grid): the
 * cells' *forward interpolated as the rows' speed, over speed_ref */
BW_API double bw_pose_grid_forward(void *grid, const double pos_m[3], const double R[9],
                                   double psi_rad);
/* the shell's roll per metre slid forward at a pose (bw_needle_speed_fn;
 * user = the grid): the cells' *roll interpolated as the rows' speed (0
 * without solve_roll) */
BW_API double bw_pose_grid_roll(void *grid, const double pos_m[3], const double R[9],
                                double psi_rad);
/* BW_OK, or the first failed cell's status with its message in err */
BW_API bw_status bw_pose_grid_status(const bw_pose_grid *g, char *err, size_t errlen);
/* cells solved, rows asked for, rows clamped to the grid's pitch or depth
 * range, wall time in the solves (s); any may be NULL */
BW_API void bw_pose_grid_stats(const bw_pose_grid *g, long *cells, long *rows, long *clamped,
                        double *solve_s);
/* the speed reference (bw_pose_grid_def.speed_ref) changed */
BW_API void bw_pose_grid_set_speed_ref(bw_pose_grid *g, double speed_ref);

/* A cache of solved cells (what a caller keeps between runs): the grid's
 * cells are indexed i = (depth node * npitch + pitch node) * npsi + psi
 * node, n of them (dims: npsi, npitch, ndepth; may be NULL). */
BW_API size_t bw_pose_grid_size(const bw_pose_grid *g, int dims[3]);
/* cell i's pose (psi, pitch, depth) */
BW_API void bw_pose_grid_node(const bw_pose_grid *g, size_t i, double *psi_rad, double *pitch_rad,
                              double *depth_m);
/* cell i as solved (its fields in the solver's units, before speed_ref): 1,
 * or 0 when not solved or its solve failed (fields untouched) */
BW_API int bw_pose_grid_get(const bw_pose_grid *g, size_t i, bw_needle_twist *row, double *forward,
                            double *roll);
/* cell i unsolved again */
BW_API void bw_pose_grid_forget(bw_pose_grid *g, size_t i);
/* cell i given (solved elsewhere: not counted as solved here) */
BW_API void bw_pose_grid_put(bw_pose_grid *g, size_t i, const bw_needle_twist *row, double forward,
                             double roll);

/* the rotation (body -> world, row-major) of a unit quaternion (w, x, y, z) */
BW_API void bw_needle_quat_to_mat(const double q[4], double R[9]);

#ifdef __cplusplus
}
#endif
#endif
