/* reduced/kinematics.c — closed-form propagation of the bicycle (eq. 3) and the
 * needle model (Webster et al. 2006) under piecewise-constant inputs. */
#include "kinematics.h"
#include "kinematics_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>


static const double deg = BW_PI / 180.0;

/* ---- schedule checks shared by both models ---- */

static bw_status check_schedule(const bw_kin_point *s, int n, int need_one, const char *what,
                                char *err, size_t errlen) {
  if (n < 0 || (n > 0 && !s))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: %d points but no array", what, n);
  if (need_one && n == 0)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: needs at least one point", what);
  for (int i = 0; i < n; ++i) {
    if (!isfinite(s[i].t_s) || !isfinite(s[i].value))
      return bw_errorf(BW_EINPUT, err, errlen, "%s: point %d is not finite", what, i);
    if (i > 0 && !(s[i].t_s > s[i - 1].t_s))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "%s: times must increase strictly (point %d at %g s after %g s)", what,
                       i, s[i].t_s, s[i - 1].t_s);
  }
  return BW_OK;
}

static bw_status check_samples(const double *t, int nt, const void *out, char *err,
                               size_t errlen) {
  if (nt < 0 || (nt > 0 && (!t || !out)))
    return bw_errorf(BW_EINPUT, err, errlen, "samples: %d times but no array", nt);
  for (int i = 0; i < nt; ++i) {
    if (!isfinite(t[i]) || t[i] < 0)
      return bw_errorf(BW_EINPUT, err, errlen, "sample time %d = %g s: must be finite and >= 0",
                       i, t[i]);
    if (i > 0 && t[i] < t[i - 1])
      return bw_errorf(BW_EINPUT, err, errlen,
                       "sample times must not decrease (%d: %g s after %g s)", i, t[i],
                       t[i - 1]);
  }
  return BW_OK;
}

/* index of the schedule point in force at t (the first one before it) */
static int sched_index(const bw_kin_point *s, int n, double t) {
  int j = 0;
  while (j + 1 < n && s[j + 1].t_s <= t) ++j;
  return j;
}

/* sin(h)/h without cancellation near 0 */
static double sinc(double h) {
  if (fabs(h) < 1e-4) return 1.0 - h * h / 6.0;
  return sin(h) / h;
}

/* ---- bicycle ---- */

bw_bicycle_def bw_bicycle_default(void) {
  bw_bicycle_def d;
  d.wheelbase_m = 0.2;
  d.steer_rad = 22.0 * deg;
  d.speed_m_s = 1e-3;
  d.x0_m = 0.0;
  d.y0_m = 0.0;
  d.theta0_rad = 0.0;
  return d;
}

double bw_bicycle_radius(const bw_bicycle_def *def) {
  if (def->steer_rad == 0.0) return INFINITY;
  return def->wheelbase_m / tan(def->steer_rad);
}

int bw_bicycle_sign_from_roll(double psi_rad) {
  double c = cos(psi_rad);
  if (fabs(c) < 1e-9) return 0;
  return c > 0 ? 1 : -1;
}

static bw_status check_bicycle(const bw_bicycle_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "bicycle: no def");
  if (!(d->wheelbase_m > 0) || !isfinite(d->wheelbase_m))
    return bw_errorf(BW_EINPUT, err, errlen, "bicycle: wheelbase_m = %g: must be > 0",
                     d->wheelbase_m);
  if (!(d->steer_rad >= 0 && d->steer_rad < 0.5 * BW_PI))
    return bw_errorf(BW_EINPUT, err, errlen, "bicycle: steer_rad = %g: must be in [0, pi/2)",
                     d->steer_rad);
  if (!isfinite(d->speed_m_s) || !isfinite(d->x0_m) || !isfinite(d->y0_m) ||
      !isfinite(d->theta0_rad))
    return bw_errorf(BW_EINPUT, err, errlen, "bicycle: speed and start pose must be finite");
  return BW_OK;
}

/* exact arc of curvature k over arc length ds (eq. 3 with constant phi) */
static void bicycle_arc(double k, double ds, double *x, double *y, double *th) {
  double half = 0.5 * k * ds;
  double chord = ds * sinc(half);
  *x += chord * cos(*th + half);
  *y += chord * sin(*th + half);
  *th += 2.0 * half;
}

bw_status bw_bicycle_sample(const bw_bicycle_def *def, const bw_kin_point *sched, int nsched,
                            const double *t_s, int nt, bw_bicycle_pose *out, char *err,
                            size_t errlen) {
  bw_status st = check_bicycle(def, err, errlen);
  if (st == BW_OK) st = check_schedule(sched, nsched, 1, "bicycle schedule", err, errlen);
  if (st == BW_OK) st = check_samples(t_s, nt, out, err, errlen);
  if (st != BW_OK) return st;
  for (int i = 0; i < nsched; ++i)
    if (sched[i].value == 0.0)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "bicycle schedule: point %d has steering 0; binary steering is +-phi0",
                       i);

  const double k0 = tan(def->steer_rad) / def->wheelbase_m; /* 1/m */
  double x = def->x0_m, y = def->y0_m, th = def->theta0_rad, tc = 0.0;
  int j = sched_index(sched, nsched, 0.0);
  for (int i = 0; i < nt; ++i) {
    while (tc < t_s[i]) {
      double tb = t_s[i];
      if (j + 1 < nsched && sched[j + 1].t_s < tb) tb = sched[j + 1].t_s;
      double k = sched[j].value > 0 ? k0 : -k0;
      bicycle_arc(k, def->speed_m_s * (tb - tc), &x, &y, &th);
      tc = tb;
      while (j + 1 < nsched && sched[j + 1].t_s <= tc) ++j;
    }
    out[i].t_s = t_s[i];
    out[i].x_m = x;
    out[i].y_m = y;
    out[i].theta_rad = th;
    out[i].sign = sched[j].value > 0 ? 1 : -1;
  }
  return BW_OK;
}

bw_status bw_bicycle_schedule_from_distances(const double *dist_m, const double *value, int n,
                                             double speed_m_s, bw_kin_point *out, char *err,
                                             size_t errlen) {
  if (n < 1 || !dist_m || !value || !out)
    return bw_errorf(BW_EINPUT, err, errlen, "distance schedule: needs at least one segment");
  if (!(speed_m_s != 0.0) || !isfinite(speed_m_s))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "distance schedule: speed %g m/s: must be finite and != 0", speed_m_s);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!(dist_m[i] > 0) || !isfinite(dist_m[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "distance schedule: segment %d length %g m: "
                       "must be > 0", i, dist_m[i]);
    out[i].t_s = t;
    out[i].value = value[i];
    t += dist_m[i] / fabs(speed_m_s);
  }
  return BW_OK;
}

/* ---- needle ---- */

bw_needle_def bw_needle_default(void) {
  bw_needle_def d;
  d.curvature_per_m = tan(22.0 * deg) / 0.2;
  d.speed_m_s = 1e-3;
  d.mode = BW_NEEDLE_ROLL_HOLD;
  d.spin_rate_rad_s = 0.0;
  d.duty_period_s = 1.0;
  d.duty = 0.5;
  d.duty_turns = 1;
  d.duty_basis = BW_NEEDLE_DUTY_TIME;
  d.duty_period_m = 0.02;
  for (int i = 0; i < 3; ++i) d.pos0_m[i] = 0.0;
  d.quat0[0] = 1.0;
  d.quat0[1] = d.quat0[2] = d.quat0[3] = 0.0;
  d.table = NULL;
  d.ntable = 0;
  d.table_scale = 1.0;
  d.row = NULL;
  d.row_user = NULL;
  d.row_step_m = 0.002;
  d.row_forward = NULL;
  d.row_roll = NULL;
  d.tip_rate_rad_s = 0.0;
  d.tip_gain_per_s = 50.0;
  d.start_gain = NULL;
  d.start_forward_gain = NULL;
  d.start_own = 0;
  d.start_lateral = NULL;
  d.nstart = 0;
  d.start_dt_s = 0.0;
  return d;
}

/* bw_needle_twist_at on a checked table (check_table) */
static void twist_at(const bw_needle_def *def, double psi_rad, bw_needle_twist *out) {
  const bw_needle_twist *t = def->table;
  int n = def->ntable;
  *out = t[0];
  out->psi_rad = psi_rad;
  if (n == 1) return;
  /* psi into [psi_0, psi_0 + 2 pi), then the row at or before it */
  double a = psi_rad - t[0].psi_rad, per = 2.0 * BW_PI;
  a -= per * floor(a / per);
  if (a >= per) a = 0.0;
  double x = t[0].psi_rad + a;
  int i = 0;
  while (i + 1 < n && t[i + 1].psi_rad <= x) ++i;
  const bw_needle_twist *lo = &t[i], *hi = &t[(i + 1) % n];
  double x1 = i + 1 < n ? hi->psi_rad : t[0].psi_rad + per;
  double u = (x - lo->psi_rad) / (x1 - lo->psi_rad);
  out->speed = (1.0 - u) * lo->speed + u * hi->speed;
  for (int k = 0; k < 2; ++k) {
    out->slip[k] = (1.0 - u) * lo->slip[k] + u * hi->slip[k];
    out->turn[k] = (1.0 - u) * lo->turn[k] + u * hi->turn[k];
  }
}

/* the turn table of d (set): rows, their fields, psi increasing over less
 * than 2 pi, the scale */
static bw_status check_table(const bw_needle_def *d, char *err, size_t errlen) {
  if (d->ntable < 1)
    return bw_errorf(BW_EINPUT, err, errlen, "needle: turn table with %d rows: at least 1", d->ntable);
  if (!isfinite(d->table_scale) || d->table_scale < 0)
    return bw_errorf(BW_EINPUT, err, errlen, "needle: table_scale = %g: must be finite and >= 0",
                     d->table_scale);
  for (int i = 0; i < d->ntable; ++i) {
    const bw_needle_twist *r = &d->table[i];
    const struct {
      const char *name;
      double v;
    } f[] = {{"psi_rad", r->psi_rad}, {"slip[0]", r->slip[0]}, {"slip[1]", r->slip[1]},
             {"turn[0]", r->turn[0]}, {"turn[1]", r->turn[1]}, {"speed", r->speed}};
    for (int k = 0; k < (int)(sizeof f / sizeof f[0]); ++k)
      if (!isfinite(f[k].v))
        return bw_errorf(BW_EINPUT, err, errlen, "needle: turn table row %d: %s = %g: must be finite",
                         i, f[k].name, f[k].v);
    if (r->speed < 0)
      return bw_errorf(BW_EINPUT, err, errlen, "needle: turn table row %d: speed = %g: must be >= 0",
                       i, r->speed);
    if (i > 0 && !(r->psi_rad > d->table[i - 1].psi_rad))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "needle: turn table row %d: psi_rad = %g: must be above row %d's %g", i,
                       r->psi_rad, i - 1, d->table[i - 1].psi_rad);
  }
  if (!(d->table[d->ntable - 1].psi_rad < d->table[0].psi_rad + 2.0 * BW_PI))
    return bw_errorf(BW_EINPUT, err, errlen, "needle: turn table spans 2 pi or more");
  return BW_OK;
}

bw_status bw_needle_twist_at(const bw_needle_def *def, double psi_rad, bw_needle_twist *out,
                             char *err, size_t errlen) {
  if (!def || !out) return bw_errorf(BW_EINPUT, err, errlen, "needle: NULL");
  if (!def->table) return bw_errorf(BW_EINPUT, err, errlen, "needle: no turn table");
  if (!isfinite(psi_rad)) return bw_errorf(BW_EINPUT, err, errlen, "needle: psi = %g: must be finite", psi_rad);
  bw_status st = check_table(def, err, errlen);
  if (st == BW_OK) twist_at(def, psi_rad, out);
  return st;
}

bw_status bw_needle_roll_check(const bw_needle_def *d, const char *who, char *err,
                               size_t errlen) {
  if (d->mode != BW_NEEDLE_ROLL_HOLD && d->mode != BW_NEEDLE_ROLL_SPIN &&
      d->mode != BW_NEEDLE_ROLL_DUTY)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: unknown roll mode %d", who, (int)d->mode);
  if (d->mode == BW_NEEDLE_ROLL_SPIN && !isfinite(d->spin_rate_rad_s))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: spin_rate_rad_s must be finite", who);
  if (d->mode != BW_NEEDLE_ROLL_DUTY) return BW_OK;
  const int dist = d->duty_basis == BW_NEEDLE_DUTY_DISTANCE;
  if (!dist && d->duty_basis != BW_NEEDLE_DUTY_TIME)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: unknown duty basis %d", who,
                     (int)d->duty_basis);
  if (!dist && !(isfinite(d->duty_period_s) && d->duty_period_s > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: duty_period_s = %g: must be > 0", who,
                     d->duty_period_s);
  if (dist && !(isfinite(d->duty_period_m) && d->duty_period_m > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: duty_period_m = %g: must be > 0", who,
                     d->duty_period_m);
  if (!(isfinite(d->duty) && d->duty >= 0.0 && d->duty <= 1.0))
    return bw_errorf(BW_EINPUT, err, errlen, "%s: duty = %g: must be in [0, 1]", who, d->duty);
  if (d->duty_turns < 1)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: duty_turns = %d: must be >= 1", who,
                     d->duty_turns);
  return BW_OK;
}

static bw_status check_needle(const bw_needle_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "needle: no def");
  if (!isfinite(d->curvature_per_m) || d->curvature_per_m < 0)
    return bw_errorf(BW_EINPUT, err, errlen, "needle: curvature_per_m = %g: must be >= 0",
                     d->curvature_per_m);
  if (!isfinite(d->speed_m_s))
    return bw_errorf(BW_EINPUT, err, errlen, "needle: speed_m_s must be finite");
  bw_status st = bw_needle_roll_check(d, "needle", err, errlen);
  if (st != BW_OK) return st;
  double qn = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!isfinite(d->quat0[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "needle: quat0 must be finite");
    qn += d->quat0[i] * d->quat0[i];
  }
  if (fabs(sqrt(qn) - 1.0) > 1e-6)
    return bw_errorf(BW_EINPUT, err, errlen, "needle: quat0 has norm %g: must be a unit "
                     "quaternion", sqrt(qn));
  for (int i = 0; i < 3; ++i)
    if (!isfinite(d->pos0_m[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "needle: pos0_m must be finite");
  if (d->row && !(d->table && isfinite(d->row_step_m) && d->row_step_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "needle: a pose-dependent row needs a table and row_step_m > 0 (%g m)",
                     d->row_step_m);
  if (!(isfinite(d->tip_rate_rad_s) && d->tip_rate_rad_s >= 0) ||
      (d->tip_rate_rad_s > 0 && !(isfinite(d->tip_gain_per_s) && d->tip_gain_per_s > 0)))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "needle: tip_rate_rad_s = %g must be >= 0, tip_gain_per_s = %g > 0",
                     d->tip_rate_rad_s, d->tip_gain_per_s);
  if (d->start_gain) {
    int ok = d->nstart >= 1 && isfinite(d->start_dt_s) && d->start_dt_s > 0;
    for (int k = 0; ok && k < d->nstart; ++k)
      ok = isfinite(d->start_gain[k]) &&
           (!d->start_forward_gain ||
            (isfinite(d->start_forward_gain[k]) && d->start_forward_gain[k] >= 0));
    if (!ok)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "needle: a start profile needs nstart >= 1 (%d) finite gains (forward "
                       "gains >= 0) over "
                       "start_dt_s > 0 (%g s)",
                       d->nstart, d->start_dt_s);
  }
  if (d->start_own) {
    /* the first cycle's own motion: its axial speed, forward sliding and
     * lateral twist, all finite */
    int ok = d->start_gain && d->start_forward_gain && d->start_lateral;
    for (int k = 0; ok && k < d->nstart; ++k)
      for (int q = 0; q < 4; ++q) ok = ok && isfinite(d->start_lateral[k][q]);
    if (!ok)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "needle: start_own needs start_gain, start_forward_gain and a finite "
                       "start_lateral");
  }
  if (d->table) return check_table(d, err, errlen);
  return BW_OK;
}

/* the lagging tip (bw_needle_def.tip_rate_rad_s) from psi toward target
 * over at most h: the piece's rate and length (at the rate limit until the
 * error is lim / gain, then the position loop's exponential in pieces of at
 * most BW_NEEDLE_TABLE_DPSI or 1 / gain); *psi_end the exact roll at its
 * end */
static double lag_piece(const bw_needle_def *d, double psi, double target, double h,
                        double *rate, double *psi_end) {
  const double lim = d->tip_rate_rad_s, g = d->tip_gain_per_s, e = target - psi;
  const double ae = fabs(e), sg = e > 0 ? 1.0 : -1.0;
  if (ae <= 1e-12) {
    *rate = 0.0;
    *psi_end = target;
    return h;
  }
  if (ae > (1.0 + 1e-9) * lim / g) {
    const double tl = (ae - lim / g) / lim;
    if (tl < h) h = tl, *psi_end = target - sg * lim / g;
    else *psi_end = psi + sg * lim * h;
    *rate = sg * lim;
    return h;
  }
  double hx = 1.0 / g;
  if (ae > BW_NEEDLE_TABLE_DPSI) hx = fmin(hx, -log(1.0 - BW_NEEDLE_TABLE_DPSI / ae) / g);
  if (hx < h) h = hx;
  *psi_end = target - e * exp(-g * h);
  *rate = (*psi_end - psi) / h;
  return h;
}

/* the spin part of psi for the SPIN and DUTY modes at time t after slid
 * metres slid, rad: a duty cycle counts its period in time or distance */
static double spin_part(const bw_needle_def *d, double t, double slid) {
  if (d->mode == BW_NEEDLE_ROLL_SPIN) return d->spin_rate_rad_s * t;
  if (d->mode != BW_NEEDLE_ROLL_DUTY || d->duty == 0.0) return 0.0;
  const int dist = d->duty_basis == BW_NEEDLE_DUTY_DISTANCE;
  double x = dist ? slid : t, T = dist ? d->duty_period_m : d->duty_period_s;
  double k = floor(x / T), ph = (x - k * T) / (d->duty * T);
  return 2.0 * BW_PI * d->duty_turns * (k + fmin(ph, 1.0));
}

double bw_needle_roll_at_slid(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                              double t_s, double slid_m) {
  double base = nroll > 0 && roll ? roll[sched_index(roll, nroll, t_s)].value : 0.0;
  return base + spin_part(def, t_s, slid_m);
}

double bw_needle_roll_at(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                         double t_s) {
  return bw_needle_roll_at_slid(def, roll, nroll, t_s, fmax(def->speed_m_s, 0.0) * t_s);
}

/* C = A Rx(ang) */
static void mul_rx(const double *A, double ang, double *C) {
  double c = cos(ang), s = sin(ang);
  double Rx[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  bw_mat3_mul(A, Rx, C);
}

/* Gram-Schmidt on the columns: many composed segments must stay a rotation */
void bw_kin_orthonormalise(double *R) {
  double x[3] = {R[0], R[3], R[6]}, y[3] = {R[1], R[4], R[7]};
  double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  for (int i = 0; i < 3; ++i) x[i] /= n;
  double d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  for (int i = 0; i < 3; ++i) y[i] -= d * x[i];
  n = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  for (int i = 0; i < 3; ++i) y[i] /= n;
  double z[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  for (int i = 0; i < 3; ++i) {
    R[3 * i] = x[i];
    R[3 * i + 1] = y[i];
    R[3 * i + 2] = z[i];
  }
}

/* the normalised quaternion's matrix (core's spatial unit) */
void bw_needle_quat_to_mat(const double q[4], double R[9]) {
  double u[4] = {q[0], q[1], q[2], q[3]};
  bw_quat_normalize(q, u);
  bw_quat_to_mat(u, R);
}

void bw_kin_fill_pose(const double R[9], const double p[3], double t, double psi,
                      bw_needle_pose *o) {
  o->t_s = t;
  for (int i = 0; i < 3; ++i) o->pos_m[i] = p[i];
  bw_mat_to_quat(R, o->quat);
  double rpy[3];
  bw_mat_to_rpy(R, rpy);
  o->roll_rad = rpy[0];
  o->pitch_rad = rpy[1];
  o->yaw_rad = rpy[2];
  o->psi_rad = psi;
}

/* the tabulated model's segment: the body twist of the table in the body
 * frame, psi stepped by at most BW_NEEDLE_TABLE_DPSI per piece; own: NULL,
 * or the axial speed and the forward sliding per unit time, m/s, and the
 * lateral twist per unit time (slip y, z, turn y, z; NaN: the row's) that
 * replace the row's (bw_needle_def.start_own: a row's per metre is the net
 * travel's of steady strokes, which a first stroke's own slide is not) */
static void move_by(const bw_needle_def *d, const bw_needle_twist *r, const double *own, double wx,
                    double h, double R[9], double p[3]) {
  double lam = d->table_scale, u = d->speed_m_s * r->speed;
  double v[3] = {own ? own[0] : u, lam * u * r->slip[0], lam * u * r->slip[1]};
  double w[3] = {wx, lam * u * r->turn[0], lam * u * r->turn[1]};
  if (own && !isnan(own[2])) {
    v[1] = lam * own[2], v[2] = lam * own[3];
    w[1] = lam * own[4], w[2] = lam * own[5];
  }
  double dR[9], dp[3];
  bw_se3_exp(v, w, h, dR, dp);
  for (int k = 0; k < 3; ++k) p[k] += R[3 * k] * dp[0] + R[3 * k + 1] * dp[1] + R[3 * k + 2] * dp[2];
  bw_mat3_mul(R, dR, R);
  bw_kin_orthonormalise(R);
}

/* the shell's roll rate about body +x at a pose, rad/s: its roll per metre
 * slid forward times the forward sliding there (own's, when given) */
static double shell_roll_rate(const bw_needle_def *d, const double p[3], const double R[9],
                              double psi, const double *own) {
  if (!d->row_roll || !d->row_forward) return 0.0;
  const double rho = d->row_roll(d->row_user, p, R, psi);
  if (rho == 0.0) return 0.0;
  return rho * fmax(own ? own[1] : d->speed_m_s * d->row_forward(d->row_user, p, R, psi), 0.0);
}

/* the pose-dependent model's segment: pieces of at most row_step_m slid and
 * BW_NEEDLE_TABLE_DPSI of psi, each by the row at its midpoint pose */
static void row_segment(const bw_needle_def *d, double psi0, double psidot, double dt,
                        const double *own, double R[9], double p[3]) {
  int n = (int)ceil(fabs(psidot * dt) / BW_NEEDLE_TABLE_DPSI - 1e-12);
  bw_needle_twist r;
  d->row(d->row_user, p, R, psi0, &r);
  int ns = (int)ceil(fabs((own ? own[0] : d->speed_m_s * r.speed) * dt) / d->row_step_m - 1e-12);
  if (ns > n) n = ns;
  if (n < 1) n = 1;
  const double h = dt / n;
  for (int j = 0; j < n; ++j) {
    double psi = psi0 + psidot * (j + 0.5) * h, Rm[9], pm[3];
    d->row(d->row_user, p, R, psi, &r);
    memcpy(Rm, R, sizeof Rm);
    memcpy(pm, p, sizeof pm);
    move_by(d, &r, own, shell_roll_rate(d, p, R, psi, own), 0.5 * h, Rm, pm);
    d->row(d->row_user, pm, Rm, psi, &r);
    move_by(d, &r, own, shell_roll_rate(d, pm, Rm, psi, own), h, R, p);
  }
}

static void table_segment(const bw_needle_def *d, double psi0, double psidot, double dt,
                          const double *own, double R[9], double p[3]) {
  if (d->row) {
    row_segment(d, psi0, psidot, dt, own, R, p);
    return;
  }
  int n = (int)ceil(fabs(psidot * dt) / BW_NEEDLE_TABLE_DPSI - 1e-12);
  if (n < 1) n = 1;
  double h = dt / n, lam = d->table_scale;
  for (int j = 0; j < n; ++j) {
    bw_needle_twist r;
    twist_at(d, psi0 + psidot * (j + 0.5) * h, &r);
    double u = d->speed_m_s * r.speed;
    double v[3] = {u, lam * u * r.slip[0], lam * u * r.slip[1]};
    double w[3] = {0.0, lam * u * r.turn[0], lam * u * r.turn[1]};
    double dR[9], dp[3];
    bw_se3_exp(v, w, h, dR, dp);
    for (int k = 0; k < 3; ++k) p[k] += R[3 * k] * dp[0] + R[3 * k + 1] * dp[1] + R[3 * k + 2] * dp[2];
    bw_mat3_mul(R, dR, R);
    bw_kin_orthonormalise(R);
  }
}

/* one constant-input segment: body pose (R, p) with roll psi0 and roll rate
 * psidot over dt (own: move_by's, the pose-dependent rows only); returns the
 * new body pose (R, p) */
static void needle_segment(const bw_needle_def *d, double psi0, double psidot, double dt,
                           const double *own, double R[9], double p[3]) {
  if (d->table) {
    table_segment(d, psi0, psidot, dt, own, R, p);
    return;
  }
  double u = d->speed_m_s;
  double v[3] = {u, 0.0, 0.0}, w[3] = {psidot, 0.0, d->curvature_per_m * u};
  double dR[9], dp[3], Rt[9];
  bw_se3_exp(v, w, dt, dR, dp);
  mul_rx(R, psi0, Rt); /* tip frame */
  for (int r = 0; r < 3; ++r)
    p[r] += Rt[3 * r] * dp[0] + Rt[3 * r + 1] * dp[1] + Rt[3 * r + 2] * dp[2];
  bw_mat3_mul(Rt, dR, Rt);
  mul_rx(Rt, -(psi0 + psidot * dt), R);
  bw_kin_orthonormalise(R);
}

bw_needle_bounds bw_needle_bounds_default(void) {
  bw_needle_bounds b;
  memset(&b, 0, sizeof b);
  b.length_m = 0.2;
  b.surface = 1;
  b.surface_z_m = 0.0;
  b.container = 0;
  return b;
}

/* the first end of the axis (rear, front) outside the bounds: 0 inside, else
 * the exit reason with the point in p */
bw_needle_exit bw_kin_outside(const bw_needle_bounds *b, const double R[9], const double pos[3],
                              double p[3]) {
  if (!b) return BW_NEEDLE_INSIDE;
  for (int e = 0; e < 2; ++e) {
    double q[3];
    for (int i = 0; i < 3; ++i) q[i] = pos[i] + (e ? b->length_m * R[3 * i] : 0.0);
    int left = 0;
    if (b->container)
      for (int i = 0; i < 3; ++i) left |= q[i] < b->box_min_m[i] || q[i] > b->box_max_m[i];
    bw_needle_exit x = b->surface && q[2] > b->surface_z_m ? BW_NEEDLE_BREACHED
                       : left                               ? BW_NEEDLE_LEFT_BOX
                                                            : BW_NEEDLE_INSIDE;
    if (x != BW_NEEDLE_INSIDE) {
      memcpy(p, q, sizeof q);
      return x;
    }
  }
  return BW_NEEDLE_INSIDE;
}

bw_status bw_needle_sample(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                           const double *t_s, int nt, bw_needle_pose *out, char *err,
                           size_t errlen) {
  return bw_needle_sample_bounded(def, NULL, roll, nroll, t_s, nt, out, NULL, err, errlen);
}

bw_status bw_needle_sample_bounded(const bw_needle_def *def, const bw_needle_bounds *bounds,
                                   const bw_kin_point *roll, int nroll, const double *t_s, int nt,
                                   bw_needle_pose *out, bw_needle_stop *stop, char *err,
                                   size_t errlen) {
  bw_status st = check_needle(def, err, errlen);
  if (st == BW_OK) st = check_schedule(roll, nroll, 0, "roll schedule", err, errlen);
  if (st == BW_OK) st = check_samples(t_s, nt, out, err, errlen);
  if (st != BW_OK) return st;

  if (bounds && !(bounds->length_m >= 0 && isfinite(bounds->length_m) &&
                  isfinite(bounds->surface_z_m)))
    return bw_errorf(BW_EINPUT, err, errlen, "needle bounds: length %g m, surface %g m",
                     bounds->length_m, bounds->surface_z_m);
  double R[9], p[3], q0[4];
  bw_quat_normalize(def->quat0, q0); /* a unit norm within 1e-6 (check_needle) */
  bw_quat_to_mat(q0, R);
  for (int i = 0; i < 3; ++i) p[i] = def->pos0_m[i];
  bw_needle_stop sp;
  memset(&sp, 0, sizeof sp);
  sp.exit = BW_NEEDLE_INSIDE;
  sp.nvalid = nt;
  sp.t_s = nt > 0 ? t_s[nt - 1] : 0.0;
  if (bw_kin_outside(bounds, R, p, sp.pos_m) != BW_NEEDLE_INSIDE)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "needle: the start pose is outside (point (%g, %g, %g) m above the surface "
                     "or out of the container)",
                     sp.pos_m[0], sp.pos_m[1], sp.pos_m[2]);
  int stopped = 0;
  double stop_R[9], stop_p[3], stop_psi = 0.0;

  /* duty phase kept as a counter so phase edges are never re-derived by floor() */
  /* a distance-based period P is P / u in time at the constant speed u > 0
   * (u <= 0: nothing is slid forward, the tip does not spin) */
  const int by_dist = def->duty_basis == BW_NEEDLE_DUTY_DISTANCE;
  const int duty = def->mode == BW_NEEDLE_ROLL_DUTY && def->duty > 0.0 &&
                   !(by_dist && !(def->speed_m_s > 0.0));
  const double T = !by_dist ? def->duty_period_s
                   : duty    ? def->duty_period_m / def->speed_m_s
                             : INFINITY;
  const double turn = 2.0 * BW_PI * def->duty_turns;
  const double spin_fast = duty ? turn / (def->duty * T) : 0.0;
  long k = 0;              /* current duty period */
  int spinning = duty;     /* in the spin phase of period k */
  double edge = duty ? (def->duty < 1.0 ? def->duty * T : INFINITY) : INFINITY;
  double spin_acc = 0.0;   /* DUTY: spin part of psi at tc, rad */
  /* a distance-based duty cycle under a turn table, whose speed depends on
   * psi: the phases are walked in distance slid forward (s_acc, the next
   * edge at edge_s), each segment at the speed of its psi, and while
   * spinning psi moves at most BW_NEEDLE_TABLE_DPSI per segment at the rate
   * that keeps it linear in distance */
  const int walk = duty && by_dist && def->table;
  const double P = def->duty_period_m;
  double s_acc = 0.0, edge_s = def->duty < 1.0 ? def->duty * P : INFINITY;
  if (walk) edge = INFINITY;

  /* the first stroke from rest: the same def at start_gain[ks] x the speed
   * over the profile's interval ks, which ends at start_edge */
  bw_needle_def start_def = *def;
  const bw_needle_def *const steady_def = def;
  int ks = 0;
  double start_edge = def->start_gain ? def->start_dt_s : INFINITY;

  double tc = 0.0;
  int j = nroll > 0 ? sched_index(roll, nroll, 0.0) : 0;
  /* the lagging tip: its roll, from the first target */
  const int lag = def->mode == BW_NEEDLE_ROLL_HOLD && def->tip_rate_rad_s > 0;
  double psi_lag = nroll > 0 ? roll[j].value : 0.0, lag_end = 0.0;
  for (int i = 0; i < nt; ++i) {
    if (stopped) {
      bw_kin_fill_pose(stop_R, stop_p, t_s[i], stop_psi, &out[i]);
      continue;
    }
    while (tc < t_s[i]) {
      double tb = t_s[i], u_walk = 0.0;
      const int in_start = steady_def->start_gain && ks < steady_def->nstart;
      if (in_start) {
        start_def.speed_m_s = steady_def->speed_m_s * steady_def->start_gain[ks];
        if (start_edge < tb) tb = start_edge;
      }
      /* (the def of this segment: the start profile's or the steady one) */
      const bw_needle_def *def = in_start ? &start_def : steady_def;
      if (nroll > 0 && j + 1 < nroll && roll[j + 1].t_s < tb) tb = roll[j + 1].t_s;
      double base = nroll > 0 ? roll[j].value : 0.0, psi0, rate, own_v[6];
      const double *own = NULL;
      if (walk) {
        /* the speed at the segment's psi (mid-psi of a full spinning step) */
        bw_needle_twist tw;
        const double psi_w = base + spin_acc + (spinning ? 0.5 * BW_NEEDLE_TABLE_DPSI : 0.0);
        twist_at(def, psi_w, &tw);
        u_walk = fmax(def->speed_m_s * tw.speed, 0.0);
        double u_step = 0.0;
        if (def->row && def->row_forward) {
          /* the forward sliding at the present pose, re-read every
           * row_step_m the body moves or the clock walks */
          const double gf = in_start && steady_def->start_forward_gain
                                ? steady_def->speed_m_s * steady_def->start_forward_gain[ks]
                                : def->speed_m_s;
          u_walk = fmax(gf * def->row_forward(def->row_user, p, R, psi_w), 0.0);
          def->row(def->row_user, p, R, psi_w, &tw);
          u_step = fmax(u_walk, fabs(def->speed_m_s * tw.speed));
          if (in_start && steady_def->start_own && steady_def->start_forward_gain) {
            /* the first stroke's own motion, whatever the roll's row says */
            own_v[0] = steady_def->speed_m_s * steady_def->start_gain[ks];
            own_v[1] = steady_def->speed_m_s * steady_def->start_forward_gain[ks];
            for (int q = 0; q < 4; ++q)
              own_v[2 + q] = steady_def->start_lateral ? steady_def->speed_m_s * steady_def->start_lateral[ks][q]
                                                       : NAN;
            own = own_v;
            u_walk = own_v[1];
            u_step = fmax(u_walk, fabs(own_v[0]));
          }
        }
        double c = turn / (def->duty * P), w = spinning ? c * u_walk : 0.0;
        edge = u_walk > 0.0 ? tc + (edge_s - s_acc) / u_walk : INFINITY;
        if (w > 0.0 && tc + BW_NEEDLE_TABLE_DPSI / w < tb) tb = tc + BW_NEEDLE_TABLE_DPSI / w;
        if (u_step > 0.0 && tc + def->row_step_m / u_step < tb) tb = tc + def->row_step_m / u_step;
      }
      if (edge < tb) tb = edge;
      if (tb < tc) tb = tc; /* an edge lost to rounding: never step back */
      if (walk) {
        psi0 = base + spin_acc;
        rate = spinning ? turn / (def->duty * P) * u_walk : 0.0;
      } else if (def->mode == BW_NEEDLE_ROLL_SPIN) {
        psi0 = base + def->spin_rate_rad_s * tc;
        rate = def->spin_rate_rad_s;
      } else if (duty) {
        psi0 = base + spin_acc;
        rate = spinning ? spin_fast : 0.0;
      } else if (lag) {
        psi0 = psi_lag;
        tb = tc + lag_piece(def, psi_lag, base, tb - tc, &rate, &lag_end);
      } else {
        psi0 = base;
        rate = 0.0;
      }
      double R0[9], p0[3];
      memcpy(R0, R, sizeof R0);
      memcpy(p0, p, sizeof p0);
      needle_segment(def, psi0, rate, tb - tc, own, R, p);
      double q[3];
      bw_needle_exit x = bw_kin_outside(bounds, R, p, q);
      if (x != BW_NEEDLE_INSIDE) {
        /* cut the segment at the crossing: bisection on its duration */
        double lo = 0.0, hi = tb - tc;
        for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
          double mid = 0.5 * (lo + hi), Rm[9], pm[3], qm[3];
          memcpy(Rm, R0, sizeof Rm);
          memcpy(pm, p0, sizeof pm);
          needle_segment(def, psi0, rate, mid, own, Rm, pm);
          if (bw_kin_outside(bounds, Rm, pm, qm) != BW_NEEDLE_INSIDE) hi = mid;
          else lo = mid;
        }
        memcpy(stop_R, R0, sizeof stop_R);
        memcpy(stop_p, p0, sizeof stop_p);
        needle_segment(def, psi0, rate, hi, own, stop_R, stop_p);
        x = bw_kin_outside(bounds, stop_R, stop_p, q);
        stop_psi = psi0 + rate * hi;
        sp.exit = x;
        sp.t_s = tc + hi;
        sp.nvalid = i;
        memcpy(sp.pos_m, q, sizeof q);
        stopped = 1;
        break;
      }
      if (lag) psi_lag = lag_end;
      else spin_acc += rate * (tb - tc);
      s_acc += u_walk * (tb - tc);
      tc = tb;
      while (steady_def->start_gain && ks < steady_def->nstart && tc >= start_edge)
        start_edge = (double)(++ks + 1) * steady_def->start_dt_s;
      while (nroll > 0 && j + 1 < nroll && roll[j + 1].t_s <= tc) ++j;
      if (tc >= edge) {
        /* snap the spin part to whole turns at each phase edge (and a walk's
         * distance to its edge; its time edge is recomputed per segment) */
        if (walk) s_acc = edge_s;
        const double per = walk ? P : T;
        double next;
        if (spinning) {
          spin_acc = turn * (double)(k + 1);
          spinning = 0;
          next = (double)(k + 1) * per;
        } else {
          ++k;
          spin_acc = turn * (double)k;
          spinning = 1;
          next = ((double)k + def->duty) * per;
        }
        if (walk) edge_s = next;
        else edge = next;
      }
    }
    if (stopped) {
      bw_kin_fill_pose(stop_R, stop_p, t_s[i], stop_psi, &out[i]);
      continue;
    }
    bw_kin_fill_pose(R, p, t_s[i],
              walk  ? (nroll > 0 ? roll[j].value : 0.0) + spin_acc
              : lag ? psi_lag
                    : bw_needle_roll_at(def, roll, nroll, t_s[i]),
              &out[i]);
  }
  if (stop) *stop = sp;
  return BW_OK;
}

/* ---- the pose table ---- */

bw_pose_grid_def bw_pose_grid_default(void) {
  bw_pose_grid_def d;
  memset(&d, 0, sizeof d);
  d.psi_step_rad = 15.0 * deg;
  d.pitch_step_rad = 5.0 * deg;
  d.pitch_max_rad = 60.0 * deg;
  d.depth_step_m = 0.01;
  d.depth_min_m = 0.02;
  d.depth_max_m = 0.5;
  d.centre_x_m = 0.1;
  d.speed_ref = 1.0;
  return d;
}

struct bw_pose_grid {
  bw_pose_grid_def d;
  int npsi, npitch, ndepth;
  int jlo, klo;           /* index of the first pitch and depth node from the reference */
  bw_needle_twist *cell;  /* npsi x npitch x ndepth, psi fastest */
  double *fwd;            /* the cells' forward sliding (same layout) */
  double *roll;           /* the cells' shell roll per metre slid forward (same layout) */
  unsigned char *have;    /* 1: solved */
  bw_status st;
  char err[512];
  long cells, rows, clamped;
  double solve_s;
};

bw_status bw_pose_grid_create(const bw_pose_grid_def *d, bw_pose_grid **out, char *err,
                              size_t errlen) {
  *out = NULL;
  double m = d->psi_step_rad > 0 ? 2.0 * BW_PI / d->psi_step_rad : 0.0;
  if (!(m >= 1.0 && fabs(m - floor(m + 0.5)) < 1e-9) || !(d->pitch_step_rad > 0) ||
      !(d->pitch_max_rad >= 0 && d->pitch_max_rad < 0.5 * BW_PI) || !(d->depth_step_m > 0) ||
      !(d->depth_min_m <= d->depth0_m && d->depth0_m <= d->depth_max_m) ||
      !(fabs(d->pitch0_rad) <= d->pitch_max_rad) || !(d->solve || d->solve_roll) ||
      !(d->speed_ref > 0) ||
      !isfinite(d->surface_z_m) || !isfinite(d->centre_x_m))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "pose table: psi step %g deg (360 / it whole), pitch step %g deg up to %g, "
                     "depth step %g m over [%g, %g] holding the reference %g m, pitch %g deg, "
                     "a solver and speed_ref > 0 (%g)",
                     d->psi_step_rad / deg, d->pitch_step_rad / deg, d->pitch_max_rad / deg,
                     d->depth_step_m, d->depth_min_m, d->depth_max_m, d->depth0_m,
                     d->pitch0_rad / deg, d->speed_ref);
  bw_pose_grid *g = calloc(1, sizeof *g);
  if (!g) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  g->d = *d;
  g->npsi = (int)floor(m + 0.5);
  g->jlo = (int)floor((d->pitch0_rad + d->pitch_max_rad) / d->pitch_step_rad + 1e-9);
  int jhi = (int)floor((d->pitch_max_rad - d->pitch0_rad) / d->pitch_step_rad + 1e-9);
  g->npitch = g->jlo + jhi + 1;
  g->klo = (int)floor((d->depth0_m - d->depth_min_m) / d->depth_step_m + 1e-9);
  int khi = (int)floor((d->depth_max_m - d->depth0_m) / d->depth_step_m + 1e-9);
  g->ndepth = g->klo + khi + 1;
  size_t n = (size_t)g->npsi * (size_t)g->npitch * (size_t)g->ndepth;
  g->cell = calloc(n, sizeof *g->cell);
  g->fwd = calloc(n, sizeof *g->fwd);
  g->roll = calloc(n, sizeof *g->roll);
  g->have = calloc(n, 1);
  if (!g->cell || !g->fwd || !g->roll || !g->have) {
    bw_pose_grid_free(g);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for a pose table of %zu cells", n);
  }
  g->st = BW_OK;
  *out = g;
  return BW_OK;
}

void bw_pose_grid_free(bw_pose_grid *g) {
  if (!g) return;
  free(g->cell);
  free(g->fwd);
  free(g->roll);
  free(g->have);
  free(g);
}

static const bw_needle_twist *grid_cell(bw_pose_grid *g, int i, int j, int k) {
  size_t at = ((size_t)k * (size_t)g->npitch + (size_t)j) * (size_t)g->npsi + (size_t)i;
  if (!g->have[at] && g->st == BW_OK) {
    double t0 = bw_wall_time();
    bw_needle_twist r;
    memset(&r, 0, sizeof r);
    double psi = i * g->d.psi_step_rad, fwd = 0.0, roll = 0.0;
    double pitch = g->d.pitch0_rad + (j - g->jlo) * g->d.pitch_step_rad;
    double depth = g->d.depth0_m + (k - g->klo) * g->d.depth_step_m;
    bw_status st = g->d.solve_roll ? g->d.solve_roll(g->d.user, psi, pitch, depth, &r, &fwd, &roll,
                                                     g->err, sizeof g->err)
                                   : g->d.solve(g->d.user, psi, pitch, depth, &r, &fwd, g->err,
                                                sizeof g->err);
    g->solve_s += bw_wall_time() - t0;
    if (st != BW_OK) {
      g->st = st;
      memset(&r, 0, sizeof r);
      fwd = roll = 0.0;
    }
    g->cell[at] = r;
    g->fwd[at] = fwd;
    g->roll[at] = roll;
    g->have[at] = st == BW_OK ? 1 : 2; /* 2: failed, zero rows (never cached) */
    ++g->cells;
  }
  return &g->cell[at];
}

/* index and fraction of x on nodes x0 + (i - lo) h, i in [0, n), clamped */
static int grid_axis(double x, double x0, double h, int lo, int n, double *f, int *clamped) {
  double a = (x - x0) / h + lo;
  if (a < 0) a = 0, *clamped = 1;
  if (a > n - 1) a = n - 1, *clamped = 1;
  int i = (int)floor(a);
  if (i >= n - 1) i = n > 1 ? n - 2 : 0;
  *f = n > 1 ? a - i : 0.0;
  return i;
}

/* the eight cells around a pose (solved on first use), their trilinear
 * weights and the body's roll: psi periodic, pitch and depth clamped */
static double grid_around(bw_pose_grid *g, const double pos_m[3], const double R[9],
                          double psi_rad, size_t at[8], double w[8]) {
  /* R = Rz(yaw) Ry(pitch) Rx(roll): the axis (R0, R3, R6) */
  double roll = atan2(R[7], R[8]);
  double pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
  double depth = g->d.surface_z_m - (pos_m[2] + g->d.centre_x_m * R[6]);
  double a = (psi_rad + roll) / g->d.psi_step_rad;
  int i0 = (int)floor(a);
  double fi = a - i0;
  i0 %= g->npsi;
  if (i0 < 0) i0 += g->npsi;
  int i1 = (i0 + 1) % g->npsi, clamped = 0;
  double fj, fk;
  int j0 = grid_axis(pitch, g->d.pitch0_rad, g->d.pitch_step_rad, g->jlo, g->npitch, &fj, &clamped);
  int k0 = grid_axis(depth, g->d.depth0_m, g->d.depth_step_m, g->klo, g->ndepth, &fk, &clamped);
  g->clamped += clamped;
  for (int c = 0; c < 8; ++c) {
    int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    w[c] = (di ? fi : 1 - fi) * (dj ? fj : 1 - fj) * (dk ? fk : 1 - fk);
    int i = di ? i1 : i0, j = g->npitch > 1 ? j0 + dj : 0, k = g->ndepth > 1 ? k0 + dk : 0;
    at[c] = ((size_t)k * (size_t)g->npitch + (size_t)j) * (size_t)g->npsi + (size_t)i;
    if (w[c] != 0.0) grid_cell(g, i, j, k);
  }
  return roll;
}

void bw_pose_grid_row(void *grid, const double pos_m[3], const double R[9], double psi_rad,
                      bw_needle_twist *row) {
  bw_pose_grid *g = grid;
  ++g->rows;
  if (!(isfinite(pos_m[2]) && isfinite(R[6]) && isfinite(R[7]) && isfinite(R[8]) &&
        isfinite(psi_rad))) {
    /* no pose: no row (and no cell solved) */
    const bw_needle_twist bad = {psi_rad, NAN, {NAN, NAN}, {NAN, NAN}};
    *row = bad;
    return;
  }
  size_t at[8];
  double w[8];
  const double roll = grid_around(g, pos_m, R, psi_rad, at, w);
  double sp = 0, sl[2] = {0, 0}, tu[2] = {0, 0}, sl0[2] = {0, 0}, tu0[2] = {0, 0};
  for (int c = 0; c < 8; ++c) {
    if (w[c] == 0.0) continue;
    const bw_needle_twist *r = &g->cell[at[c]];
    sp += w[c] * r->speed;
    /* the lateral twist per unit time (speed x row) is what varies smoothly
     * where a cell's net speed passes through zero */
    for (int q = 0; q < 2; ++q) {
      sl[q] += w[c] * r->speed * r->slip[q], tu[q] += w[c] * r->speed * r->turn[q];
      sl0[q] += w[c] * r->slip[q], tu0[q] += w[c] * r->turn[q];
    }
  }
  if (fabs(sp) > 1e-12) {
    for (int q = 0; q < 2; ++q) sl[q] /= sp, tu[q] /= sp;
  } else {
    for (int q = 0; q < 2; ++q) sl[q] = sl0[q], tu[q] = tu0[q];
  }
  /* from the cell's frame (level in roll) into the body's, rolled by roll */
  double c = cos(roll), s = sin(roll);
  row->psi_rad = psi_rad;
  row->speed = sp / g->d.speed_ref;
  row->slip[0] = c * sl[0] + s * sl[1];
  row->slip[1] = -s * sl[0] + c * sl[1];
  row->turn[0] = c * tu[0] + s * tu[1];
  row->turn[1] = -s * tu[0] + c * tu[1];
}

/* one per-cell field of the grid interpolated at the pose (the clamping is
 * counted by the rows, not here) */
static double grid_field(bw_pose_grid *g, const double *field, const double pos_m[3],
                         const double R[9], double psi_rad) {
  size_t at[8];
  double w[8], f = 0.0;
  if (!(isfinite(pos_m[2]) && isfinite(R[6]) && isfinite(R[7]) && isfinite(R[8]) &&
        isfinite(psi_rad)))
    return NAN;
  const long clamped = g->clamped;
  grid_around(g, pos_m, R, psi_rad, at, w);
  g->clamped = clamped;
  for (int c = 0; c < 8; ++c)
    if (w[c] != 0.0) f += w[c] * field[at[c]];
  return f;
}

double bw_pose_grid_forward(void *grid, const double pos_m[3], const double R[9], double psi_rad) {
  bw_pose_grid *g = grid;
  return grid_field(g, g->fwd, pos_m, R, psi_rad) / g->d.speed_ref;
}

double bw_pose_grid_roll(void *grid, const double pos_m[3], const double R[9], double psi_rad) {
  bw_pose_grid *g = grid;
  return grid_field(g, g->roll, pos_m, R, psi_rad);
}

bw_status bw_pose_grid_status(const bw_pose_grid *g, char *err, size_t errlen) {
  if (g->st == BW_OK) return BW_OK;
  return bw_errorf(g->st, err, errlen, "%s", g->err);
}

void bw_pose_grid_stats(const bw_pose_grid *g, long *cells, long *rows, long *clamped,
                        double *solve_s) {
  if (cells) *cells = g->cells;
  if (rows) *rows = g->rows;
  if (clamped) *clamped = g->clamped;
  if (solve_s) *solve_s = g->solve_s;
}

void bw_pose_grid_set_speed_ref(bw_pose_grid *g, double speed_ref) { g->d.speed_ref = speed_ref; }

size_t bw_pose_grid_size(const bw_pose_grid *g, int dims[3]) {
  if (dims) dims[0] = g->npsi, dims[1] = g->npitch, dims[2] = g->ndepth;
  return (size_t)g->npsi * (size_t)g->npitch * (size_t)g->ndepth;
}

void bw_pose_grid_node(const bw_pose_grid *g, size_t i, double *psi_rad, double *pitch_rad,
                       double *depth_m) {
  const size_t np = (size_t)g->npsi, nj = (size_t)g->npitch;
  *psi_rad = (double)(i % np) * g->d.psi_step_rad;
  *pitch_rad = g->d.pitch0_rad + ((double)(i / np % nj) - g->jlo) * g->d.pitch_step_rad;
  *depth_m = g->d.depth0_m + ((double)(i / np / nj) - g->klo) * g->d.depth_step_m;
}

int bw_pose_grid_get(const bw_pose_grid *g, size_t i, bw_needle_twist *row, double *forward,
                     double *roll) {
  if (i >= bw_pose_grid_size(g, NULL) || g->have[i] != 1) return 0;
  *row = g->cell[i];
  *forward = g->fwd[i];
  *roll = g->roll[i];
  return 1;
}

void bw_pose_grid_put(bw_pose_grid *g, size_t i, const bw_needle_twist *row, double forward,
                      double roll) {
  if (i >= bw_pose_grid_size(g, NULL)) return;
  g->cell[i] = *row;
  g->fwd[i] = forward;
  g->roll[i] = roll;
  g->have[i] = 1;
}

void bw_pose_grid_forget(bw_pose_grid *g, size_t i) {
  if (i < bw_pose_grid_size(g, NULL)) g->have[i] = 0;
}
