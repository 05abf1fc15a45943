/* tests/test_thrust.c — the reduced hybrid stick-slip thrust model: analytic
 * segments, exact stick, energy balance, exact vs CVODE, dimensional vs
 * dimensionless, sample grid, divergence. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "reduced.h"


/* small deterministic generator for parameter sets */
static double uniform(uint64_t *s, double a, double b) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return a + (b - a) * (double)(*s >> 11) / 9007199254740992.0;
}

static void test_defaults_and_validation(void **state) {
  (void)state;
  bw_thrust_def d = bw_thrust_default();
  assert_true(d.shell_mass_kg == 0.164 && d.inner_mass_kg == 0.3);
  assert_true(d.spring_n_m == 244.0 && d.impact_spring_n_m == 2500.0);
  assert_true(d.solenoid_coeff_n_m == 200.0 && d.fmax_n == 2.0 && d.freq_hz == 10.0);
  assert_int_equal(d.stop_side, BW_THRUST_STOP_REAR);
  assert_int_equal(d.saturate, 1);
  /* mu gamma rho g d (2 pi R L + 2 pi R^2) for R = 16 mm, L = 0.2 m, d = 45 mm */
  const double f = 0.2 * 0.5 * 1510.0 * 9.81 * 0.045 * (2 * BW_PI * 0.016 * 0.2 + 2 * BW_PI * 0.016 * 0.016);
  assert_true(fabs(d.drag_fwd_n - f) <= 1e-14 * f && d.drag_back_n == d.drag_fwd_n);
  assert_true(d.drag_fwd_n > 1.0 && d.drag_fwd_n < 2.0);
  char err[256];
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_OK);
  d.inner_mass_kg = -0.3;
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "inner_mass_kg"));
  d = bw_thrust_default();
  d.duty = 1.0;
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "duty"));
  d = bw_thrust_default();
  d.drag_back_n = NAN;
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "drag_back_n"));
  d = bw_thrust_default();
  d.stop_side = (bw_thrust_stop_side)7;
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "stop_side"));
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.skip_cycles = o.cycles;
  bw_thrust_summary s;
  d = bw_thrust_default();
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "skip_cycles"));
}

/* shell held by the medium from the start: the inner mass slides from x = 0
 * with J = 1 (inequality stop, gap 0): x = xe (1 - cos w t),
 * w^2 = (k1 + k2 -+ as)/m2 (eq. (7) as printed / softening), xe = (F_max -
 * mu1 m2 g) / (k1 + k2 -+ as); the relative velocity is zero again at t = pi / w.
 * As printed the default (saturated) law stays in its linear part here; the
 * softening law would sit on its F_max clamp for x > 0, so it runs linear. */
static void first_segment_analytic(bw_thrust_eq7_sign sign) {
  bw_thrust_def d = bw_thrust_default();
  d.eq7_sign = sign;
  if (sign == BW_THRUST_EQ7_SOFTENING) d.saturate = 0;
  d.fmax_n = 0.5;
  d.freq_hz = 2.0; /* the on-phase (0.25 s) is longer than the half oscillation */
  bw_thrust_event ev[8];
  bw_thrust_sample smp[64];
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 1;
  o.events = ev;
  o.event_cap = 8;
  o.sample_hz = 1000.0;
  o.samples = smp;
  o.sample_cap = 64;
  bw_thrust_summary s;
  char err[256];
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
  const double sg = sign == BW_THRUST_EQ7_SOFTENING ? 1.0 : -1.0;
  const double ke = d.spring_n_m + d.impact_spring_n_m - sg * d.solenoid_coeff_n_m;
  const double w = sqrt(ke / d.inner_mass_kg);
  const double xe = (d.fmax_n - d.inner_friction * d.inner_mass_kg * d.gravity_m_s2) / ke;
  assert_true(s.events >= 1);
  assert_int_equal(ev[0].kind, BW_THRUST_EV_REL_ZERO);
  assert_int_equal(ev[0].before, BW_THRUST_STICK_SLIP);
  assert_true(fabs(ev[0].t - BW_PI / w) <= 1e-14 * (BW_PI / w));
  for (int i = 0; i < 60 && smp[i].t < ev[0].t; ++i) {
    const double x = smp[i].s1 - smp[i].s2;
    assert_true(smp[i].t == (double)i / 1000.0);
    assert_true(fabs(x - xe * (1.0 - cos(w * smp[i].t))) <= 1e-15);
    assert_true(smp[i].s1 == 0.0);
    assert_true(fabs(smp[i].force - (d.fmax_n + sg * d.solenoid_coeff_n_m * x)) <= 1e-14);
    if (i > 0) assert_true(sg > 0 ? smp[i].force > d.fmax_n : smp[i].force < d.fmax_n);
  }
}

static void test_first_segment_analytic(void **state) {
  (void)state;
  first_segment_analytic(BW_THRUST_EQ7_AS_PRINTED);
}

/* below the breakaway load the shell never moves: exactly 0.0 */
static void test_stick_exact(void **state) {
  (void)state;
  static bw_thrust_sample smp[30001];
  for (int side = 0; side < 2; ++side) {
    bw_thrust_def d = bw_thrust_default();
    d.stop_side = (bw_thrust_stop_side)side;
    d.fmax_n = 0.3; /* |G| + mu1 m2 g stays below f_fwd = f_back ~ 1.45 N */
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 30;
    o.sample_hz = 1000.0;
    o.samples = smp;
    o.sample_cap = 30001;
    bw_thrust_summary s;
    char err[256];
    assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
    assert_int_equal(s.samples, 3001);
    double s2max = 0.0;
    for (size_t i = 0; i < s.samples; ++i) {
      assert_true(smp[i].s1 == 0.0 && smp[i].v1 == 0.0);
      s2max = fmax(s2max, fabs(smp[i].s2));
    }
    assert_true(s2max > 1e-4); /* the inner mass does move */
    assert_true(s.net_displacement_m == 0.0 && s.mean_velocity_m_s == 0.0);
    assert_true(s.state_fraction[BW_THRUST_SLIP_STICK] == 0.0 &&
                s.state_fraction[BW_THRUST_SLIP_SLIP] == 0.0);
    assert_true(s.energy.shell_dissipation_j == 0.0);
    /* and at the paper's 2 N it does move */
    d.fmax_n = 2.0;
    o.samples = NULL;
    assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
    assert_true(fabs(s.net_displacement_m) > 1e-4);
  }
}

/* solenoid work = dissipation + change of kinetic and spring energy */
static void test_energy_balance(void **state) {
  (void)state;
  double seen[4] = {0, 0, 0, 0};
  for (int k = 0; k < 10; ++k) {
    bw_thrust_def d = bw_thrust_default();
    switch (k) {
      case 0: break;
      case 1: d.stop_side = BW_THRUST_STOP_FRONT; d.shell_mass_kg = 0.3; d.inner_mass_kg = 0.164; break;
      case 2: d.inner_friction = 0.4; break;                                   /* stick-stick */
      case 3: d.inner_friction = 0.6; d.fmax_n = 5.0; d.drag_fwd_n = 0.3; d.drag_back_n = 0.2; break;
      case 4: d.impact_gap_m = 0.002; d.drag_back_n = 0.6; break;              /* stop with a gap */
      case 5: d.saturate = 0; d.freq_hz = 5.0; break;                          /* linear law */
      case 6: d.freq_hz = 1.5; d.fmax_n = 4.0; d.duty = 0.3; break;
      case 7: d.stop_side = BW_THRUST_STOP_FRONT; d.impact_gap_m = 0.001; d.freq_hz = 17.0; break;
      /* an axial field (a pitched axis), nose up and down: its potential
       * on x is booked with the springs */
      case 8: d.stop_side = BW_THRUST_STOP_FRONT; d.axial_accel_m_s2 = -2.2; break;
      case 9: d.axial_accel_m_s2 = 1.7; d.drag_back_n = 2.0; break;
    }
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 40;
    bw_thrust_summary s;
    char err[256];
    assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
    const bw_thrust_energy e = s.energy;
    const double rhs = e.shell_dissipation_j + e.inner_dissipation_j + e.kinetic_change_j +
                       e.spring_change_j;
    const double scale = fabs(e.solenoid_work_j) + e.shell_dissipation_j + e.inner_dissipation_j;
    assert_true(e.shell_dissipation_j >= 0.0 && e.inner_dissipation_j >= 0.0);
    assert_true(scale > 0.0);
    assert_true(fabs(e.solenoid_work_j - rhs) <= 1e-9 * scale);
    for (int i = 0; i < 4; ++i) seen[i] += s.state_fraction[i];
  }
  for (int i = 0; i < 4; ++i) assert_true(seen[i] > 1e-3); /* every state took part */
}

/* an axial field a (the weight's part along a pitched axis) on both masses:
 * with the drive off, no inner friction and the shell held (bounds above the
 * field), the inner mass swings about x_e = -m2 a / k1 as x_e (1 - cos w t),
 * w = sqrt(k1 / m2), the shell still; a field beyond a bound is refused, and
 * so is one in the dimensionless form */
static void test_axial_field(void **state) {
  (void)state;
  static bw_thrust_sample smp[2001];
  bw_thrust_def d = bw_thrust_default();
  d.fmax_n = 0.0;
  d.inner_friction = 0.0;
  d.drag_fwd_n = d.drag_back_n = 5.0;
  d.axial_accel_m_s2 = 3.0;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 10;
  o.skip_cycles = 0;
  o.sample_hz = 2000.0;
  o.samples = smp;
  o.sample_cap = 2001;
  bw_thrust_summary a;
  char err[256];
  assert_int_equal(bw_thrust_run(&d, &o, &a, err, sizeof err), BW_OK);
  const double xe = -d.inner_mass_kg * d.axial_accel_m_s2 / d.spring_n_m;
  const double w = sqrt(d.spring_n_m / d.inner_mass_kg);
  double worst = 0.0;
  for (size_t i = 0; i < a.samples; ++i) {
    assert_true(smp[i].s1 == 0.0 && smp[i].v1 == 0.0);
    worst = fmax(worst, fabs(-smp[i].s2 - xe * (1.0 - cos(w * smp[i].t))));
  }
  assert_true(a.samples == 2001 && worst <= 1e-12 * fabs(xe));
  /* its potential closes the energy balance: no work in, none dissipated */
  assert_true(fabs(a.energy.kinetic_change_j + a.energy.spring_change_j) <= 1e-15);
  /* refused: beyond the forward bound, beyond the backward one, not finite,
   * in the dimensionless form */
  bw_thrust_def b = d;
  b.axial_accel_m_s2 = 1.01 * b.drag_fwd_n / (b.shell_mass_kg + b.inner_mass_kg);
  assert_int_equal(bw_thrust_run(&b, &o, &a, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "axial_accel_m_s2"));
  b.axial_accel_m_s2 = -1.01 * b.drag_back_n / (b.shell_mass_kg + b.inner_mass_kg);
  assert_int_equal(bw_thrust_validate(&b, err, sizeof err), BW_EINPUT);
  b.axial_accel_m_s2 = NAN;
  assert_int_equal(bw_thrust_validate(&b, err, sizeof err), BW_EINPUT);
  bw_thrust_nondim nd;
  assert_int_equal(bw_thrust_to_nondim(&d, &nd, NULL, err, sizeof err), BW_EINPUT);
  /* bw_thrust_set_axial_pull: a pull inside the bounds is set as it is; one
   * past either bound is held just inside it, and the run takes it */
  b = d;
  bw_thrust_set_axial_pull(&b, 1.5);
  assert_true(b.axial_accel_m_s2 == 1.5);
  const double M = b.shell_mass_kg + b.inner_mass_kg;
  for (int side = 0; side < 2; ++side) {
    bw_thrust_set_axial_pull(&b, side ? -1e3 : 1e3);
    const double bound = side ? -b.drag_back_n / M : b.drag_fwd_n / M;
    assert_true(fabs(b.axial_accel_m_s2) < fabs(bound) &&
                fabs(b.axial_accel_m_s2 - bound) < 1e-8 * fabs(bound));
    assert_int_equal(bw_thrust_run(&b, &o, &a, err, sizeof err), BW_OK);
  }
}

/* moving bounds (bw_thrust_run_opts.bounds): the def's own bounds and field
 * returned by the callback give the run without it (segments cut into
 * pieces, each closed form: to round-off); bounds varying with the forward
 * sliding converge at first order in the piece length and keep the energy
 * balance exact; the forward sliding of a run is the medium's dissipation
 * identity f_fwd D_f + f_back D_b with D_f - D_b the net displacement */
typedef struct {
  const bw_thrust_def *d;
  double wave_m; /* 0: the def's bounds; else varying with the forward sliding */
  int calls;
  double last_s1, last_fwd;
} moving;

static bw_status moving_bounds(void *user, double t, double s1, double fwd, double *f, double *b,
                               double *a, char *err, size_t errlen) {
  (void)t, (void)err, (void)errlen;
  moving *m = user;
  ++m->calls;
  m->last_s1 = s1;
  m->last_fwd = fwd;
  const double g = m->wave_m > 0 ? 1.0 + 0.5 * sin(2.0 * BW_PI * fwd / m->wave_m) : 1.0;
  *f = g * m->d->drag_fwd_n;
  *b = (2.0 - g) * m->d->drag_back_n;
  *a = m->d->axial_accel_m_s2;
  if (m->wave_m < 0) *f = -1.0; /* refused */
  return BW_OK;
}

static double energy_gap(const bw_thrust_summary *s) {
  const bw_thrust_energy e = s->energy;
  const double rhs = e.shell_dissipation_j + e.inner_dissipation_j + e.kinetic_change_j + e.spring_change_j;
  const double scale = fabs(e.solenoid_work_j) + e.shell_dissipation_j + e.inner_dissipation_j;
  return fabs(e.solenoid_work_j - rhs) / scale;
}

static void test_moving_bounds(void **state) {
  (void)state;
  char err[256];
  for (int k = 0; k < 3; ++k) {
    bw_thrust_def d = bw_thrust_default();
    if (k == 1) d.drag_fwd_n = 0.6, d.drag_back_n = 0.9, d.axial_accel_m_s2 = -0.5;
    if (k == 2) d.drag_fwd_n = 0.9, d.drag_back_n = 0.7;
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 20;
    bw_thrust_summary a, b;
    assert_int_equal(bw_thrust_run(&d, &o, &a, err, sizeof err), BW_OK);
    /* the forward sliding against the dissipation identity (bounds shifted
     * by the field) */
    const double M = d.shell_mass_kg + d.inner_mass_kg;
    const double ff = d.drag_fwd_n - M * d.axial_accel_m_s2, fb = d.drag_back_n + M * d.axial_accel_m_s2;
    const double df = (a.energy.shell_dissipation_j + fb * a.net_displacement_m) / (ff + fb);
    print_message("moving bounds, set %d: net %.6g mm, forward %.6g mm (identity %.6g)\n", k,
                  1e3 * a.net_displacement_m, 1e3 * a.forward_m, 1e3 * df);
    assert_true(a.forward_m >= a.net_displacement_m && a.forward_m > 0);
    assert_true(fabs(a.forward_m - df) <= 1e-9 * a.forward_m);
    moving m = {&d, 0.0, 0, 0.0, 0.0};
    o.bounds = moving_bounds;
    o.bounds_user = &m;
    o.bounds_dt_s = 1e-3;
    assert_int_equal(bw_thrust_run(&d, &o, &b, err, sizeof err), BW_OK);
    assert_true(m.calls > o.cycles * 200 / d.freq_hz / 10); /* at least every piece */
    assert_true(fabs(b.net_displacement_m - a.net_displacement_m) <= 1e-9 * fabs(a.net_displacement_m));
    assert_true(fabs(b.forward_m - a.forward_m) <= 1e-9 * a.forward_m);
    assert_true(fabs(b.energy.shell_dissipation_j - a.energy.shell_dissipation_j) <=
                1e-9 * a.energy.shell_dissipation_j);
    assert_true(m.last_s1 == b.s1 || fabs(m.last_s1 - b.s1) <= 1e-9 * fabs(b.s1) + 1e-6);
  }
  /* bounds that vary with the forward sliding (period 3 mm): first order in
   * the piece length, the energy balance exact at each */
  bw_thrust_def d = bw_thrust_default();
  d.drag_fwd_n = 0.8, d.drag_back_n = 1.2;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 10;
  moving m = {&d, 0.003, 0, 0.0, 0.0};
  o.bounds = moving_bounds;
  o.bounds_user = &m;
  double net[4];
  for (int j = 0; j < 4; ++j) {
    o.bounds_dt_s = 8e-4 / (double)(1 << j);
    bw_thrust_summary s;
    assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
    net[j] = s.net_displacement_m;
    assert_true(energy_gap(&s) <= 1e-9);
  }
  const double r1 = (net[0] - net[1]) / (net[1] - net[2]), r2 = (net[1] - net[2]) / (net[2] - net[3]);
  print_message("moving bounds: net %.9g %.9g %.9g %.9g mm, ratios %.3g %.3g\n", 1e3 * net[0], 1e3 * net[1],
                1e3 * net[2], 1e3 * net[3], r1, r2);
  assert_true(r1 > 1.5 && r1 < 2.7 && r2 > 1.5 && r2 < 2.7);
  /* refused: no piece length, a negative bound, the CVODE cross-check */
  bw_thrust_summary s;
  o.bounds_dt_s = 0.0;
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_EINPUT);
  o.bounds_dt_s = 1e-3;
  m.wave_m = -1.0;
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "moving bounds"));
  m.wave_m = 0.0;
  assert_int_equal(bw_thrust_run_cvode(&d, &o, &s, err, sizeof err), BW_EINPUT);
}

/* exact vs CVODE (rtol 1e-10): net displacement after 20 cycles */
static void test_exact_vs_cvode(void **state) {
  (void)state;
  uint64_t seed = 12345;
  int n = 0, fwd = 0, rev = 0, stuck = 0, sides[2] = {0, 0};
  double worst = 0.0;
  for (int k = 0; k < 56; ++k) {
    bw_thrust_def d = bw_thrust_default();
    d.stop_side = (bw_thrust_stop_side)(k & 1);
    d.freq_hz = uniform(&seed, 1.0, 20.0);
    d.fmax_n = uniform(&seed, 0.2, 5.0);
    d.shell_mass_kg = uniform(&seed, 0.1, 0.4);
    d.inner_mass_kg = uniform(&seed, 0.1, 0.4);
    d.inner_friction = uniform(&seed, 0.02, 0.2);
    d.drag_fwd_n = uniform(&seed, 0.5, 2.0);
    d.drag_back_n = uniform(&seed, 0.5, 2.0);
    d.duty = uniform(&seed, 0.3, 0.7);
    d.impact_gap_m = (k % 3 == 0) ? uniform(&seed, 0.0, 0.002) : 0.0;
    /* every fourth set on a pitched axis (a field within the bounds) */
    if (k % 4 == 3)
      d.axial_accel_m_s2 = uniform(&seed, -0.6, 0.6) * fmin(d.drag_fwd_n, d.drag_back_n) /
                           (d.shell_mass_kg + d.inner_mass_kg);
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 20;
    o.rtol = 1e-10;
    bw_thrust_summary a, b;
    char err[256];
    assert_int_equal(bw_thrust_run(&d, &o, &a, err, sizeof err), BW_OK);
    assert_int_equal(bw_thrust_run_cvode(&d, &o, &b, err, sizeof err), BW_OK);
    const double na = a.net_displacement_m, nb = b.net_displacement_m;
    const double rel = fabs(na - nb) / fmax(fmax(fabs(na), fabs(nb)), 1e-300);
    if (na == 0.0 && nb == 0.0) {
      ++stuck;
    } else {
      assert_true(rel <= 1e-6);
      worst = fmax(worst, rel);
      if (na > 0.0) ++fwd; else ++rev;
    }
    ++sides[k & 1];
    ++n;
  }
  print_message("exact vs CVODE: %d sets (%d forward, %d reversed, %d stuck), worst rel %.3g\n",
                n, fwd, rev, stuck, worst);
  assert_true(n >= 50 && fwd >= 3 && rev >= 3 && stuck >= 3 && sides[0] > 0 && sides[1] > 0);
}

/* dimensional vs dimensionless runs: two evaluations in different units */
static void test_nondim(void **state) {
  (void)state;
  static bw_thrust_sample sa[2100], sb[2100];
  uint64_t seed = 99;
  for (int k = 0; k < 12; ++k) {
    bw_thrust_def d = bw_thrust_default();
    if (k > 0) {
      d.stop_side = (bw_thrust_stop_side)(k & 1);
      d.freq_hz = uniform(&seed, 2.0, 18.0);
      d.fmax_n = uniform(&seed, 0.5, 5.0);
      d.inner_friction = uniform(&seed, 0.02, 0.2);
      d.drag_back_n = uniform(&seed, 0.5, 2.0);
      d.impact_gap_m = (k % 3 == 0) ? 0.001 : 0.0;
      d.saturate = k % 4 != 1;
    }
    bw_thrust_nondim nd;
    bw_thrust_scales sc;
    char err[256];
    assert_int_equal(bw_thrust_to_nondim(&d, &nd, &sc, err, sizeof err), BW_OK);
    /* the groups of the corrected form */
    assert_true(fabs(nd.kappa - d.impact_spring_n_m / d.spring_n_m) <= 1e-15 * nd.kappa);
    assert_true(fabs(nd.mu - d.inner_mass_kg / d.shell_mass_kg) <= 1e-15 * nd.mu);
    bw_thrust_def back;
    assert_int_equal(bw_thrust_from_nondim(&nd, &sc, &back, err, sizeof err), BW_OK);
    assert_true(fabs(back.freq_hz - d.freq_hz) <= 1e-14 * d.freq_hz);
    assert_true(fabs(back.inner_friction - d.inner_friction) <= 1e-14 * d.inner_friction);
    assert_true(fabs(back.drag_back_n - d.drag_back_n) <= 1e-14 * d.drag_back_n);
    assert_true(fabs(back.impact_gap_m - d.impact_gap_m) <= 1e-14 * 0.001);

    const double wn = sqrt(d.spring_n_m / d.shell_mass_kg), X = d.fmax_n / d.spring_n_m;
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 10;
    o.sample_hz = 200.0;
    o.samples = sa;
    o.sample_cap = 2100;
    bw_thrust_summary a, b;
    bw_status st = bw_thrust_run(&d, &o, &a, err, sizeof err);
    assert_true(st == BW_OK || st == BW_EDIVERGED);
    o.sample_hz = 200.0 / wn; /* the same grid in tau */
    o.samples = sb;
    bw_status st2 = bw_thrust_run_nondim(&nd, &o, &b, err, sizeof err);
    assert_int_equal(st, st2);
    if (st != BW_OK) continue;
    assert_int_equal(a.events, b.events);
    assert_int_equal(a.samples, b.samples);
    const double net = b.net_displacement_m * X;
    assert_true(fabs(net - a.net_displacement_m) <= 1e-12 * fmax(fabs(net), 1e-300) ||
                (net == 0.0 && a.net_displacement_m == 0.0));
    double smax = 0.0, vmax = 0.0;
    for (size_t i = 0; i < a.samples; ++i) {
      smax = fmax(smax, fmax(fabs(sa[i].s1), fabs(sa[i].s2)));
      vmax = fmax(vmax, fmax(fabs(sa[i].v1), fabs(sa[i].v2)));
    }
    for (size_t i = 0; i < a.samples; ++i) {
      /* on a square-wave edge F and the state jump: either side is right */
      const double ph = sa[i].t * d.freq_hz, frac = ph - floor(ph);
      const int on_edge = fabs(frac) < 1e-9 || fabs(frac - 1.0) < 1e-9 ||
                          fabs(frac - d.duty) < 1e-9;
      if (!on_edge) {
        assert_int_equal(sa[i].state, sb[i].state);
        assert_true(fabs(sb[i].force * d.fmax_n - sa[i].force) <= 1e-12 * d.fmax_n);
      }
      assert_true(fabs(sb[i].t / wn - sa[i].t) <= 1e-12 * fmax(sa[i].t, 1e-3));
      assert_true(fabs(sb[i].s1 * X - sa[i].s1) <= 1e-12 * smax);
      assert_true(fabs(sb[i].s2 * X - sa[i].s2) <= 1e-12 * smax);
      assert_true(fabs(sb[i].v1 * X * wn - sa[i].v1) <= 1e-12 * vmax);
    }
    const double E = d.fmax_n * X;
    assert_true(fabs(b.energy.solenoid_work_j * E - a.energy.solenoid_work_j) <=
                1e-12 * a.energy.solenoid_work_j);
    assert_true(fabs(b.mean_velocity_m_s * X * wn - a.mean_velocity_m_s) <=
                1e-12 * fmax(fabs(a.mean_velocity_m_s), 1e-300) ||
                a.mean_velocity_m_s == 0.0);
  }
}

/* samples lie on the grid and are the closed form: a sample at 5 T of a
 * 10-cycle run is bit-identical to the end state of a 5-cycle run */
static void test_sample_grid(void **state) {
  (void)state;
  static bw_thrust_sample smp[2001];
  bw_thrust_def d = bw_thrust_default();
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 10;
  o.sample_hz = 2000.0;
  o.samples = smp;
  o.sample_cap = 2001;
  bw_thrust_summary a, b;
  char err[256];
  assert_int_equal(bw_thrust_run(&d, &o, &a, err, sizeof err), BW_OK);
  assert_int_equal(a.samples, 2001);
  for (size_t i = 0; i < a.samples; ++i) assert_true(smp[i].t == (double)i / 2000.0);
  assert_true(smp[2000].s1 == a.s1 && smp[2000].v2 == a.v2);
  o.cycles = 5;
  o.samples = NULL;
  assert_int_equal(bw_thrust_run(&d, &o, &b, err, sizeof err), BW_OK);
  assert_true(smp[1000].s1 == b.s1 && smp[1000].s2 == b.s2 && smp[1000].v1 == b.v1 &&
              smp[1000].v2 == b.v2);
  /* a summary-only run and a run storing everything give identical numbers */
  o.cycles = 10;
  assert_int_equal(bw_thrust_run(&d, &o, &b, err, sizeof err), BW_OK);
  assert_true(a.s1 == b.s1 && a.events == b.events && a.mean_velocity_m_s == b.mean_velocity_m_s);
  /* mean velocity is the displacement over the measured cycles */
  o.skip_cycles = 5;
  assert_int_equal(bw_thrust_run(&d, &o, &b, err, sizeof err), BW_OK);
  assert_true(fabs(b.mean_velocity_m_s - (smp[2000].s1 - smp[1000].s1) / 0.5) <= 1e-15);
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += b.state_fraction[i];
  assert_true(fabs(sum - 1.0) <= 1e-12);
}

/* the linear law (7) grows without bound near 13 Hz (with Table II's labels
 * taken literally: shell 0.3 kg, inner 0.164 kg, rear stop): marked diverged by
 * both integrators, never a velocity; saturated, the same point is bounded */
static void test_divergence(void **state) {
  (void)state;
  bw_thrust_def d = bw_thrust_default();
  d.shell_mass_kg = 0.3;
  d.inner_mass_kg = 0.164;
  d.saturate = 0;
  d.freq_hz = 13.5;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 500;
  bw_thrust_summary s;
  char err[256];
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_EDIVERGED);
  assert_int_equal(s.diverged, 1);
  assert_true(isnan(s.mean_velocity_m_s));
  assert_true(s.diverge_time_s > 0.0 && s.diverge_time_s < 500.0 / 13.5);
  assert_int_equal(bw_thrust_run_cvode(&d, &o, &s, err, sizeof err), BW_EDIVERGED);
  assert_int_equal(s.diverged, 1);
  d.saturate = 1;
  assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
  assert_int_equal(s.diverged, 0);
  assert_true(isfinite(s.mean_velocity_m_s));
}

/* asymmetric stick bounds: a medium that holds any forward push lets the
 * shell move only backward, and the other way round */
static void test_asymmetric_bounds(void **state) {
  (void)state;
  static bw_thrust_sample smp[4001];
  for (int dir = -1; dir <= 1; dir += 2) {
    bw_thrust_def d = bw_thrust_default();
    d.stop_side = BW_THRUST_STOP_FRONT;
    d.fmax_n = 3.0;
    if (dir < 0) {
      d.drag_fwd_n = 100.0;
      d.drag_back_n = 0.3;
    } else {
      d.drag_fwd_n = 0.3;
      d.drag_back_n = 100.0;
    }
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 20;
    o.sample_hz = 2000.0;
    o.samples = smp;
    o.sample_cap = 4001;
    bw_thrust_summary s;
    char err[256];
    assert_int_equal(bw_thrust_run(&d, &o, &s, err, sizeof err), BW_OK);
    double prev = 0.0;
    for (size_t i = 0; i < s.samples; ++i) {
      assert_true(dir * smp[i].v1 >= 0.0);
      assert_true(dir * (smp[i].s1 - prev) >= 0.0); /* ratchet: never back */
      prev = smp[i].s1;
    }
    assert_true(dir * s.net_displacement_m > 1e-3);
  }
}

/* CVODE's samples on the same grid agree with the closed form */
static void test_cvode_samples(void **state) {
  (void)state;
  static bw_thrust_sample a[1001], c[1001];
  for (int k = 0; k < 3; ++k) {
    bw_thrust_def d = bw_thrust_default();
    if (k == 1) {
      d.stop_side = BW_THRUST_STOP_FRONT;
      d.shell_mass_kg = 0.3;
      d.inner_mass_kg = 0.164;
    }
    if (k == 2) {
      d.saturate = 0;
      d.freq_hz = 6.0;
    }
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 5;
    o.sample_hz = 1000.0 * d.freq_hz / 10.0;
    o.samples = a;
    o.sample_cap = 1001;
    bw_thrust_summary sa, sc;
    char err[256];
    assert_int_equal(bw_thrust_run(&d, &o, &sa, err, sizeof err), BW_OK);
    o.samples = c;
    assert_int_equal(bw_thrust_run_cvode(&d, &o, &sc, err, sizeof err), BW_OK);
    assert_int_equal(sa.samples, sc.samples);
    assert_int_equal(sa.events, sc.events);
    const double X = d.fmax_n / d.spring_n_m;
    for (size_t i = 0; i < sa.samples; ++i) {
      assert_true(a[i].t == c[i].t);
      assert_true(fabs(a[i].s1 - c[i].s1) <= 1e-7 * X);
      assert_true(fabs(a[i].s2 - c[i].s2) <= 1e-7 * X);
    }
  }
}

/* ---- the readings of the paper (docs/reduced-models.md) ---- */

static bw_thrust_summary run_def(const bw_thrust_def *d, int cycles, int skip) {
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = cycles;
  o.skip_cycles = skip;
  bw_thrust_summary s;
  char err[256];
  assert_int_equal(bw_thrust_run(d, &o, &s, err, sizeof err), BW_OK);
  return s;
}

static int same_run(const bw_thrust_summary *a, const bw_thrust_summary *b) {
  return a->net_displacement_m == b->net_displacement_m && a->events == b->events &&
         a->s2 == b->s2 && a->v1 == b->v1 && a->v2 == b->v2;
}

/* stop side: the two names are the two readings of one sentence; the
 * inequality reading is the old rear stop, bit for bit */
static void test_reading_stop_side(void **state) {
  (void)state;
  assert_int_equal(BW_THRUST_STOP_INEQUALITY, BW_THRUST_STOP_REAR);
  assert_int_equal(BW_THRUST_STOP_HEAVISIDE, BW_THRUST_STOP_FRONT);
  assert_string_equal(bw_thrust_stop_side_name(BW_THRUST_STOP_REAR), "inequality");
  assert_string_equal(bw_thrust_stop_side_name(BW_THRUST_STOP_FRONT), "heaviside");
  /* fig. 5 at 20 mm (f1 = 0.643 N): backward with the inequality, forward with
     the Heaviside reading */
  bw_thrust_def d = bw_thrust_default();
  d.drag_fwd_n = d.drag_back_n = bw_thrust_cylinder_drag(0.2, 0.5, 1510, 9.81, 0.02, 0.016, 0.2);
  bw_thrust_summary a = run_def(&d, 200, 50);
  d.stop_side = BW_THRUST_STOP_HEAVISIDE;
  bw_thrust_summary b = run_def(&d, 200, 50);
  assert_true(a.mean_velocity_m_s < -1e-3 && b.mean_velocity_m_s > 1e-2);
  /* with no impact spring the stop side is irrelevant: identical runs */
  d.impact_spring_n_m = 0.0;
  a = run_def(&d, 40, 0);
  d.stop_side = BW_THRUST_STOP_INEQUALITY;
  b = run_def(&d, 40, 0);
  assert_true(same_run(&a, &b));
}

/* inner friction: the paper's simulations neglect f2 (§III-D). It flips the
 * fig. 5 case at 20 mm (inequality stop): -2.43 mm/s with mu1 = 0.05, forward
 * with mu1 = 0, where no energy goes into the inner contact */
static void test_reading_inner_friction(void **state) {
  (void)state;
  bw_thrust_def d = bw_thrust_default();
  d.drag_fwd_n = d.drag_back_n = bw_thrust_cylinder_drag(0.2, 0.5, 1510, 9.81, 0.02, 0.016, 0.2);
  bw_thrust_summary a = run_def(&d, 200, 50);
  d.inner_friction = 0.0;
  bw_thrust_summary b = run_def(&d, 200, 50);
  print_message("fig. 5 at 20 mm: mu1 = 0.05: %.4g mm/s, mu1 = 0: %.4g mm/s\n",
                1e3 * a.mean_velocity_m_s, 1e3 * b.mean_velocity_m_s);
  assert_true(a.mean_velocity_m_s < -2e-3 && b.mean_velocity_m_s > 1e-3);
  assert_true(a.energy.inner_dissipation_j > 0.0 && b.energy.inner_dissipation_j == 0.0);
  /* a zero friction and a zero gravity remove the same force: identical runs */
  bw_thrust_def e = bw_thrust_default();
  e.drag_fwd_n = d.drag_fwd_n;
  e.drag_back_n = d.drag_back_n;
  e.gravity_m_s2 = 0.0;
  bw_thrust_summary c = run_def(&e, 200, 50);
  assert_true(same_run(&b, &c));
}

/* masses: the text's assignment and Table II's descriptions swap the bodies */
static void test_reading_masses(void **state) {
  (void)state;
  double sh, in;
  bw_thrust_paper_masses(BW_THRUST_MASSES_TEXT, &sh, &in);
  assert_true(sh == 0.164 && in == 0.3);
  bw_thrust_paper_masses(BW_THRUST_MASSES_TABLE, &sh, &in);
  assert_true(sh == 0.3 && in == 0.164);
  bw_thrust_def d = bw_thrust_default();
  assert_true(d.shell_mass_kg == 0.164 && d.inner_mass_kg == 0.3);
  assert_string_equal(bw_thrust_masses_name(BW_THRUST_MASSES_TABLE), "table");
  /* Heaviside stop at 45 mm: stuck with the text's masses, forward with the table's */
  d.stop_side = BW_THRUST_STOP_HEAVISIDE;
  bw_thrust_summary a = run_def(&d, 200, 50);
  bw_thrust_paper_masses(BW_THRUST_MASSES_TABLE, &d.shell_mass_kg, &d.inner_mass_kg);
  bw_thrust_summary b = run_def(&d, 200, 50);
  assert_true(a.mean_velocity_m_s == 0.0 && b.mean_velocity_m_s > 1e-2);
}

/* eq. (7)'s sign: the first segment in closed form (first_segment_analytic):
 * softening, the force grows with x. With alpha_s = 0 the sign is irrelevant. */
static void test_reading_eq7_sign(void **state) {
  (void)state;
  first_segment_analytic(BW_THRUST_EQ7_SOFTENING);
  /* the 3D robot's solenoid (actuator.h) follows the same law */
  bw_solenoid_def sd = bw_solenoid_default();
  sd.saturate = 0;
  for (int soft = 0; soft < 2; ++soft) {
    sd.softening = soft;
    for (double x = -0.004; x <= 0.004; x += 0.001)
      assert_true(fabs(bw_solenoid_force(&sd, 0.01, x) - (2.0 + (soft ? 200.0 : -200.0) * x)) <=
                  1e-12);
  }
  /* the fig. 5 case changes; without alpha_s it does not, saturated or not */
  bw_thrust_def d = bw_thrust_default();
  bw_thrust_summary a = run_def(&d, 60, 20);
  d.eq7_sign = BW_THRUST_EQ7_SOFTENING;
  bw_thrust_summary b = run_def(&d, 60, 20);
  assert_true(fabs(a.net_displacement_m - b.net_displacement_m) > 1e-4);
  for (int sat = 0; sat < 2; ++sat) {
    d = bw_thrust_default();
    d.solenoid_coeff_n_m = 0.0;
    d.saturate = sat;
    a = run_def(&d, 60, 20);
    d.eq7_sign = BW_THRUST_EQ7_SOFTENING;
    b = run_def(&d, 60, 20);
    assert_true(same_run(&a, &b));
  }
  /* softening needs a positive net stiffness */
  char err[256];
  d = bw_thrust_default();
  d.eq7_sign = BW_THRUST_EQ7_SOFTENING;
  d.solenoid_coeff_n_m = 300.0;
  assert_int_equal(bw_thrust_validate(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "softening"));
}

/* Table I: as printed, the Slip-Slip row sends a shell velocity zero to
 * Slip-Stick and a relative velocity zero to Stick-Slip; the named contact is
 * arrested, and the energy it loses is dissipated. A run without Slip-Slip
 * segments is the same under both tables. */
static void test_reading_table(void **state) {
  (void)state;
  assert_int_equal(bw_thrust_table_target(BW_THRUST_TABLE_CONSISTENT, BW_THRUST_SLIP_SLIP, 1),
                   BW_THRUST_STICK_SLIP);
  assert_int_equal(bw_thrust_table_target(BW_THRUST_TABLE_CONSISTENT, BW_THRUST_SLIP_SLIP, 0),
                   BW_THRUST_SLIP_STICK);
  assert_int_equal(bw_thrust_table_target(BW_THRUST_TABLE_AS_PRINTED, BW_THRUST_SLIP_SLIP, 1),
                   BW_THRUST_SLIP_STICK);
  assert_int_equal(bw_thrust_table_target(BW_THRUST_TABLE_AS_PRINTED, BW_THRUST_SLIP_SLIP, 0),
                   BW_THRUST_STICK_SLIP);
  for (int from = 0; from < 3; ++from)
    for (int z = 0; z < 2; ++z)
      assert_int_equal(bw_thrust_table_target(BW_THRUST_TABLE_AS_PRINTED, (bw_thrust_state)from, z),
                       bw_thrust_table_target(BW_THRUST_TABLE_CONSISTENT, (bw_thrust_state)from, z));
  /* the fig. 5 case reaches the contradiction: the shell stops in Slip-Slip,
     the printed cell locks the inner mass to it, the lock cannot hold and the
     shell stops again at once; both integrators say so */
  bw_thrust_def d = bw_thrust_default();
  d.table = BW_THRUST_TABLE_AS_PRINTED;
  bw_thrust_run_opts o = bw_thrust_run_default();
  bw_thrust_summary p, c;
  char err[256];
  assert_int_equal(bw_thrust_run(&d, &o, &p, err, sizeof err), BW_ESOLVER);
  assert_non_null(strstr(err, "Table I as printed"));
  assert_int_equal(bw_thrust_run_cvode(&d, &o, &p, err, sizeof err), BW_ESOLVER);
  assert_non_null(strstr(err, "Table I as printed"));
  /* Heaviside stop, Table II's masses, 17 Hz, 2 N: it runs through (40
     cycles); every Slip-Slip segment ending on a velocity zero leaves to the
     state the printed cell names (or beyond it at once), and it goes backward
     where the consistent table goes forward */
  static bw_thrust_event ev[20000];
  d.stop_side = BW_THRUST_STOP_HEAVISIDE;
  bw_thrust_paper_masses(BW_THRUST_MASSES_TABLE, &d.shell_mass_kg, &d.inner_mass_kg);
  d.freq_hz = 17.0;
  d.fmax_n = 2.0;
  o.cycles = 40;
  o.events = ev;
  o.event_cap = 4000;
  assert_int_equal(bw_thrust_run(&d, &o, &p, err, sizeof err), BW_OK);
  assert_true(p.events <= 4000);
  int arrests = 0;
  for (size_t i = 0; i < p.events; ++i) {
    if (ev[i].before != BW_THRUST_SLIP_SLIP) continue;
    if (ev[i].kind == BW_THRUST_EV_REL_ZERO) {
      assert_true(ev[i].after == BW_THRUST_STICK_SLIP || ev[i].after == BW_THRUST_SLIP_SLIP);
      ++arrests;
    }
    if (ev[i].kind == BW_THRUST_EV_SHELL_ZERO) {
      assert_true(ev[i].after == BW_THRUST_SLIP_STICK || ev[i].after == BW_THRUST_SLIP_SLIP);
      ++arrests;
    }
  }
  assert_true(arrests > 0);
  o.events = NULL;
  /* CVODE follows the printed cells too */
  assert_int_equal(bw_thrust_run_cvode(&d, &o, &c, err, sizeof err), BW_OK);
  assert_true(fabs(p.net_displacement_m - c.net_displacement_m) <=
              1e-6 * fmax(fabs(p.net_displacement_m), d.fmax_n / d.spring_n_m));
  d.table = BW_THRUST_TABLE_CONSISTENT;
  assert_int_equal(bw_thrust_run(&d, &o, &c, err, sizeof err), BW_OK);
  assert_true(p.net_displacement_m < -1e-4 && c.net_displacement_m > 1e-2);
  /* the impacts are dissipated: the energy balance holds */
  const bw_thrust_energy e = p.energy;
  const double rhs = e.shell_dissipation_j + e.inner_dissipation_j + e.kinetic_change_j +
                     e.spring_change_j;
  assert_true(fabs(e.solenoid_work_j - rhs) <= 1e-9 * (e.solenoid_work_j + e.shell_dissipation_j));
  /* stuck at 0.3 N: never Slip-Slip, the same run under both tables */
  d.fmax_n = 0.3;
  c = run_def(&d, 30, 0);
  d.table = BW_THRUST_TABLE_AS_PRINTED;
  p = run_def(&d, 30, 0);
  assert_true(same_run(&p, &c) && p.energy.solenoid_work_j == c.energy.solenoid_work_j);
}

/* exact vs CVODE on the softening sign (Table I as printed: test_reading_table;
 * most runs reach an accumulation of printed arrests there, which CVODE's root
 * finder, restarted at each event, does not resolve) */
static void test_readings_exact_vs_cvode(void **state) {
  (void)state;
  uint64_t seed = 777;
  int moved = 0;
  double worst = 0.0;
  for (int k = 0; k < 24; ++k) {
    bw_thrust_def d = bw_thrust_default();
    d.stop_side = (bw_thrust_stop_side)(k & 1);
    d.eq7_sign = (bw_thrust_eq7_sign)((k >> 1) & 1);
    d.saturate = k % 3 != 2;
    d.freq_hz = uniform(&seed, 2.0, 15.0);
    d.fmax_n = uniform(&seed, 1.0, 4.0);
    d.inner_friction = uniform(&seed, 0.0, 0.1);
    d.drag_fwd_n = uniform(&seed, 0.4, 1.6);
    d.drag_back_n = uniform(&seed, 0.4, 1.6);
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = 20;
    bw_thrust_summary a, b;
    char err[256];
    bw_status sa = bw_thrust_run(&d, &o, &a, err, sizeof err);
    bw_status sb = bw_thrust_run_cvode(&d, &o, &b, err, sizeof err);
    assert_int_equal(sa, sb);
    if (sa != BW_OK) continue;
    const double na = a.net_displacement_m, nb = b.net_displacement_m;
    if (na == 0.0 && nb == 0.0) continue;
    /* relative to the larger of the net displacement and the stroke scale
       F_max / k1: a net displacement that is a small remainder of the stroke
       (k = 0: 0.3 mm of a 15 mm scale) carries the stroke's absolute error */
    const double rel = fabs(na - nb) / fmax(fmax(fabs(na), fabs(nb)), d.fmax_n / d.spring_n_m);
    assert_true(rel <= 1e-6);
    worst = fmax(worst, rel);
    ++moved;
  }
  print_message("readings, exact vs CVODE: %d moving sets, worst rel %.3g\n", moved, worst);
  assert_true(moved >= 18);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults_and_validation),
      cmocka_unit_test(test_first_segment_analytic),
      cmocka_unit_test(test_stick_exact),
      cmocka_unit_test(test_energy_balance),
      cmocka_unit_test(test_exact_vs_cvode),
      cmocka_unit_test(test_axial_field),
      cmocka_unit_test(test_moving_bounds),
      cmocka_unit_test(test_nondim),
      cmocka_unit_test(test_sample_grid),
      cmocka_unit_test(test_divergence),
      cmocka_unit_test(test_asymmetric_bounds),
      cmocka_unit_test(test_cvode_samples),
      cmocka_unit_test(test_reading_stop_side),
      cmocka_unit_test(test_reading_inner_friction),
      cmocka_unit_test(test_reading_masses),
      cmocka_unit_test(test_reading_eq7_sign),
      cmocka_unit_test(test_reading_table),
      cmocka_unit_test(test_readings_exact_vs_cvode),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
