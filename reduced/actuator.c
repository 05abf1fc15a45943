/* reduced/actuator.c — solenoid eq. (7), roll target, tip motor loop */
#include "actuator.h"

#include <math.h>
#include <string.h>


bw_solenoid_def bw_solenoid_default(void) {
  bw_solenoid_def d = {0};
  d.fmax_n = 2.0;
  d.coeff_n_m = 200.0;
  d.freq_hz = 10.0;
  d.duty = 0.5;
  d.saturate = 1;
  d.volts = 0.0;
  d.newtons_per_volt = 0.2;
  d.table_n = 0;
  return d;
}

static int bad_nonneg(double v) { return !(isfinite(v) && v >= 0.0); }

bw_status bw_solenoid_check(const bw_solenoid_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "solenoid: no def");
  if (bad_nonneg(d->fmax_n))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: fmax_n = %g: must be >= 0", d->fmax_n);
  if (bad_nonneg(d->coeff_n_m))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: coeff_n_m = %g: must be >= 0",
                     d->coeff_n_m);
  if (d->softening != 0 && d->softening != 1)
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: softening = %d: must be 0 or 1",
                     d->softening);
  if (!(isfinite(d->freq_hz) && d->freq_hz > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: freq_hz = %g: must be > 0", d->freq_hz);
  if (!(isfinite(d->duty) && d->duty > 0.0 && d->duty < 1.0))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: duty = %g: must be in (0, 1)", d->duty);
  if (bad_nonneg(d->volts))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: volts = %g: must be >= 0", d->volts);
  if (bad_nonneg(d->newtons_per_volt))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: newtons_per_volt = %g: must be >= 0",
                     d->newtons_per_volt);
  if (d->table_n != 0 && (d->table_n < 2 || d->table_n > BW_SOLENOID_TABLE_MAX))
    return bw_errorf(BW_EINPUT, err, errlen, "solenoid: table_n = %d: must be 0 or 2..%d",
                     d->table_n, BW_SOLENOID_TABLE_MAX);
  for (int i = 0; i < d->table_n; ++i) {
    if (bad_nonneg(d->table_volts[i]) || bad_nonneg(d->table_fmax_n[i]))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "solenoid: table point %d (%g V, %g N): must be finite and >= 0", i,
                       d->table_volts[i], d->table_fmax_n[i]);
    if (i > 0 && !(d->table_volts[i] > d->table_volts[i - 1]))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "solenoid: table volts must increase strictly (point %d: %g V)", i,
                       d->table_volts[i]);
  }
  return BW_OK;
}

double bw_solenoid_fmax(const bw_solenoid_def *d) {
  if (!(d->volts > 0.0)) return d->fmax_n;
  if (d->table_n < 2) return d->volts * d->newtons_per_volt;
  const double *v = d->table_volts, *f = d->table_fmax_n;
  int n = d->table_n;
  if (d->volts <= v[0]) return f[0];
  if (d->volts >= v[n - 1]) return f[n - 1];
  int i = 0;
  while (d->volts > v[i + 1]) ++i;
  double s = (d->volts - v[i]) / (v[i + 1] - v[i]);
  return f[i] + s * (f[i + 1] - f[i]);
}

int bw_solenoid_eta(const bw_solenoid_def *d, double t_s) {
  /* phase within the period; the guard keeps an edge time that rounds just
   * below k T (e.g. 0.1 * 3) in the right half */
  double p = t_s * d->freq_hz;
  double ph = p - floor(p);
  if (ph > 1.0 - 1e-12) ph = 0.0;
  return ph < d->duty - 1e-12 ? 1 : 0;
}

double bw_solenoid_force(const bw_solenoid_def *d, double t_s, double x_m) {
  if (!bw_solenoid_eta(d, t_s)) return 0.0;
  double fm = bw_solenoid_fmax(d);
  /* eq. (7): the force falls off linearly with the gap change x */
  double f = fm + (d->softening ? 1.0 : -1.0) * d->coeff_n_m * x_m;
  if (d->saturate) f = fmin(fm, fmax(0.0, f));
  return f;
}

bw_roll_def bw_roll_default(void) {
  bw_roll_def d;
  d.nsched = 0;
  for (int i = 0; i < BW_ROLL_SCHEDULE_MAX; ++i) d.sched[i].t_s = d.sched[i].value = 0.0;
  d.mode = BW_NEEDLE_ROLL_HOLD;
  d.spin_rate_rad_s = 0.0;
  d.duty_period_s = 1.0;
  d.duty = 0.5;
  d.duty_turns = 1;
  d.duty_basis = BW_NEEDLE_DUTY_TIME;
  d.duty_period_m = 0.02;
  return d;
}

bw_status bw_roll_check(const bw_roll_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "roll: no def");
  if (d->nsched < 0 || d->nsched > BW_ROLL_SCHEDULE_MAX)
    return bw_errorf(BW_EINPUT, err, errlen, "roll: nsched = %d: must be in 0..%d", d->nsched,
                     BW_ROLL_SCHEDULE_MAX);
  for (int i = 0; i < d->nsched; ++i) {
    if (!isfinite(d->sched[i].t_s) || !isfinite(d->sched[i].value))
      return bw_errorf(BW_EINPUT, err, errlen, "roll: schedule point %d is not finite", i);
    if (i > 0 && !(d->sched[i].t_s > d->sched[i - 1].t_s))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "roll: schedule times must increase strictly (point %d: %g s)", i,
                       d->sched[i].t_s);
  }
  if (!isfinite(d->spin_rate_rad_s))
    return bw_errorf(BW_EINPUT, err, errlen, "roll: spin_rate_rad_s is not finite");
  /* the mode and the duty cycle: the needle model's own rule (one schedule) */
  bw_needle_def n = bw_needle_default();
  bw_roll_to_needle(d, &n);
  return bw_needle_roll_check(&n, "roll", err, errlen);
}

void bw_roll_to_needle(const bw_roll_def *d, bw_needle_def *needle) {
  needle->mode = d->mode;
  needle->spin_rate_rad_s = d->spin_rate_rad_s;
  needle->duty_period_s = d->duty_period_s;
  needle->duty = d->duty;
  needle->duty_turns = d->duty_turns;
  needle->duty_basis = d->duty_basis;
  needle->duty_period_m = d->duty_period_m;
}

void bw_roll_from_needle(const bw_needle_def *needle, const bw_kin_point *roll, int nroll,
                         bw_roll_def *out) {
  *out = bw_roll_default();
  out->nsched = roll && nroll > 0 ? (nroll < BW_ROLL_SCHEDULE_MAX ? nroll : BW_ROLL_SCHEDULE_MAX) : 0;
  if (out->nsched > 0) memcpy(out->sched, roll, sizeof *roll * (size_t)out->nsched);
  out->mode = needle->mode;
  out->spin_rate_rad_s = needle->spin_rate_rad_s;
  out->duty_period_s = needle->duty_period_s;
  out->duty = needle->duty;
  out->duty_turns = needle->duty_turns;
  out->duty_basis = needle->duty_basis;
  out->duty_period_m = needle->duty_period_m;
}

double bw_roll_at(const bw_roll_def *d, double t_s, double slid_m) {
  bw_needle_def n = bw_needle_default();
  bw_roll_to_needle(d, &n);
  return bw_needle_roll_at_slid(&n, d->nsched > 0 ? d->sched : NULL, d->nsched, t_s, slid_m);
}

bw_tipmotor_def bw_tipmotor_default(void) {
  bw_tipmotor_def d;
  d.rate_limit_deg_s = 360.0;
  d.gain_per_s = 50.0;
  d.max_torque_nm = 0.2;
  return d;
}

bw_status bw_tipmotor_check(const bw_tipmotor_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "tip motor: no def");
  if (!(isfinite(d->rate_limit_deg_s) && d->rate_limit_deg_s > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "tip motor: rate_limit_deg_s = %g: must be > 0",
                     d->rate_limit_deg_s);
  if (!(isfinite(d->gain_per_s) && d->gain_per_s > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "tip motor: gain_per_s = %g: must be > 0",
                     d->gain_per_s);
  if (!(isfinite(d->max_torque_nm) && d->max_torque_nm > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "tip motor: max_torque_nm = %g: must be > 0",
                     d->max_torque_nm);
  return BW_OK;
}

double bw_tipmotor_rate(const bw_tipmotor_def *d, double psi_rad, double psi_target_rad,
                        double target_rate_rad_s) {
  const double lim = d->rate_limit_deg_s * (BW_PI / 180.0);
  double w = target_rate_rad_s + d->gain_per_s * (psi_target_rad - psi_rad);
  return fmin(lim, fmax(-lim, w));
}

/* ---- shell and tip rolling against the motor ---- */

/* The bounded rows' impulses x (lo <= x <= hi) with w = A x + b: w = 0
 * where lo < x < hi, w >= 0 at lo, w <= 0 at hi. Three rows: every active
 * set is tried (free rows solved by elimination), the first consistent one
 * taken; with the motor and the tip's and shell's rows dependent (three rows
 * on two rotors) a set of three free rows is singular and skipped, and the
 * rates, not the impulses, are unique. Returns 0 when no set is consistent. */
static int box_lcp3(const double A[9], const double b[3], const double lo[3], const double hi[3],
                    int *last, double x[3]) {
  /* the last step's active set first: it nearly always holds again */
  for (int trial = 0; trial < 28; ++trial) {
    const int code = trial == 0 ? *last : trial - 1;
    if (trial > 0 && code == *last) continue;
    int set[3], c = code, nfree = 0, fr[3];
    for (int i = 0; i < 3; ++i, c /= 3) {
      set[i] = c % 3; /* 0 free, 1 at lo, 2 at hi */
      if (set[i] == 0) fr[nfree++] = i;
      x[i] = set[i] == 1 ? lo[i] : set[i] == 2 ? hi[i] : 0.0;
    }
    if (nfree == 3) continue;
    /* the free rows: A_ff x_f = -(b_f + A_fb x_b) */
    double M[2][2], r[2];
    for (int p = 0; p < nfree; ++p) {
      int i = fr[p];
      r[p] = -b[i];
      for (int j = 0; j < 3; ++j)
        if (set[j] != 0) r[p] -= A[3 * i + j] * x[j];
      for (int q = 0; q < nfree; ++q) M[p][q] = A[3 * i + fr[q]];
    }
    if (nfree == 1) {
      if (!(fabs(M[0][0]) > 0)) continue;
      x[fr[0]] = r[0] / M[0][0];
    } else if (nfree == 2) {
      double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
      if (!(fabs(det) > 1e-12 * fabs(M[0][0] * M[1][1]))) continue;
      x[fr[0]] = (r[0] * M[1][1] - M[0][1] * r[1]) / det;
      x[fr[1]] = (M[0][0] * r[1] - M[1][0] * r[0]) / det;
    }
    int ok = 1;
    for (int i = 0; i < 3 && ok; ++i) {
      double w = b[i], scale = fabs(b[i]);
      for (int j = 0; j < 3; ++j) w += A[3 * i + j] * x[j], scale += fabs(A[3 * i + j] * x[j]);
      const double tol = 1e-9 * (scale + 1e-12), xtol = 1e-12 * (fabs(lo[i]) + fabs(hi[i]) + 1e-30);
      if (set[i] == 0) ok = x[i] >= lo[i] - xtol && x[i] <= hi[i] + xtol;
      else if (set[i] == 1) ok = w >= -tol;
      else ok = w <= tol;
    }
    if (ok) {
      *last = code;
      return 1;
    }
  }
  return 0;
}

void bw_roll_rotor_start(const bw_roll_def *roll, bw_roll_rotor_state *s) {
  memset(s, 0, sizeof *s);
  s->psi_rad = bw_roll_at(roll, 0.0, 0.0);
}

bw_status bw_roll_rotor_step(const bw_roll_rotor_def *d, const bw_roll_def *roll,
                             bw_roll_rotor_state *s, double dt, double dslid_m, char *err,
                             size_t errlen) {
  /* rows: the motor (hinge rate psidot = wt - ws), the shell's roll (ws),
   * the tip's (wt); A = J M^-1 J^T */
  const double Is = d->shell_inertia_kg_m2, It = d->tip_inertia_kg_m2;
  const double A[9] = {1 / Is + 1 / It, -1 / Is, 1 / It, -1 / Is, 1 / Is, 0.0, 1 / It, 0.0, 1 / It};
  const double tm = d->motor.max_torque_nm * dt;
  const double lo[3] = {-tm, -d->shell_hold_nm[0] * dt, -d->tip_resist_nm[0] * dt};
  const double hi[3] = {tm, d->shell_hold_nm[1] * dt, d->tip_resist_nm[1] * dt};
  const double tgt = bw_roll_at(roll, s->t_s, s->slid_m);
  const double tgt1 = bw_roll_at(roll, s->t_s + dt, s->slid_m + dslid_m);
  const double w = bw_tipmotor_rate(&d->motor, s->psi_rad, tgt, (tgt1 - tgt) / dt);
  const double b[3] = {s->tip_rad_s - s->shell_rad_s - w, s->shell_rad_s, s->tip_rad_s};
  double x[3];
  if (!box_lcp3(A, b, lo, hi, &s->set, x))
    return bw_errorf(BW_ESOLVER, err, errlen, "roll rotor: no consistent rows at t = %g s", s->t_s);
  s->shell_rad_s += (x[1] - x[0]) / Is;
  s->tip_rad_s += (x[2] + x[0]) / It;
  s->shell_roll_rad += s->shell_rad_s * dt;
  s->psi_rad += (s->tip_rad_s - s->shell_rad_s) * dt;
  s->slid_m += dslid_m;
  s->t_s += dt;
  return BW_OK;
}

bw_status bw_roll_rotor_run(const bw_roll_rotor_def *d, const bw_roll_def *roll,
                            const double *u_m_s, int n, double *shell_roll_rad, double *slid_m,
                            double *psi_rad, char *err, size_t errlen) {
  if (!d || !roll || (n > 0 && !u_m_s)) return bw_errorf(BW_EINPUT, err, errlen, "roll rotor: NULL");
  bw_status st = bw_tipmotor_check(&d->motor, err, errlen);
  if (st == BW_OK) st = bw_roll_check(roll, err, errlen);
  if (st != BW_OK) return st;
  const double Is = d->shell_inertia_kg_m2, It = d->tip_inertia_kg_m2, dt = d->dt_s;
  if (!(Is > 0 && It > 0 && dt > 0 && isfinite(Is) && isfinite(It) && isfinite(dt)) ||
      !(d->shell_hold_nm[0] >= 0 && d->shell_hold_nm[1] >= 0 && d->tip_resist_nm[0] >= 0 &&
        d->tip_resist_nm[1] >= 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "roll rotor: inertias %g, %g kg m^2 and dt %g s must be > 0, the bounds >= 0",
                     Is, It, dt);
  bw_roll_rotor_state s;
  bw_roll_rotor_start(roll, &s);
  for (int k = 0; k < n && st == BW_OK; ++k) {
    st = bw_roll_rotor_step(d, roll, &s, dt, fmax(u_m_s[k], 0.0) * dt, err, errlen);
    s.t_s = (k + 1) * dt; /* no sum of dt's rounding */
  }
  if (st != BW_OK) return st;
  if (shell_roll_rad) *shell_roll_rad = s.shell_roll_rad;
  if (slid_m) *slid_m = s.slid_m;
  if (psi_rad) *psi_rad = s.psi_rad;
  return BW_OK;
}
