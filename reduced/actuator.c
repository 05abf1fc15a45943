/* reduced/actuator.c — solenoid eq. (7), roll target, tip motor loop */
#include "actuator.h"

#include <math.h>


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
