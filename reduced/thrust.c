/* reduced/thrust.c — exact event-driven integration of the hybrid stick-slip
 * thrust model (thrust.h). Between events every state is a linear ODE with
 * constant forcing; each segment is solved in closed form and events are the
 * first roots of the analytic event functions. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "thrust_internal.h"

/* ---- definitions, validation, conversions ---- */

double bw_thrust_cylinder_drag(double mu, double gamma, double rho_kg_m3, double g,
                               double depth_m, double radius_m, double length_m) {
  /* sigma = gamma rho g d on the mantle 2 pi R L and both flat ends 2 pi R^2 */
  return mu * gamma * rho_kg_m3 * g * depth_m *
         (2.0 * BW_PI * radius_m * length_m + 2.0 * BW_PI * radius_m * radius_m);
}

void bw_thrust_paper_masses(bw_thrust_masses reading, double *shell_kg, double *inner_kg) {
  /* Table II: m1 = 0.164 kg ("inner body mass"), m2 = 0.3 kg ("outer body mass");
     the text makes m1 the shell */
  const double m1 = 0.164, m2 = 0.3;
  *shell_kg = reading == BW_THRUST_MASSES_TABLE ? m2 : m1;
  *inner_kg = reading == BW_THRUST_MASSES_TABLE ? m1 : m2;
}

const char *bw_thrust_stop_side_name(bw_thrust_stop_side s) {
  return s == BW_THRUST_STOP_HEAVISIDE ? "heaviside" : s == BW_THRUST_STOP_INEQUALITY ? "inequality"
                                                                                     : "unknown";
}

const char *bw_thrust_eq7_sign_name(bw_thrust_eq7_sign s) {
  return s == BW_THRUST_EQ7_SOFTENING ? "softening" : s == BW_THRUST_EQ7_AS_PRINTED ? "as_printed"
                                                                                   : "unknown";
}

const char *bw_thrust_table_name(bw_thrust_table t) {
  return t == BW_THRUST_TABLE_AS_PRINTED ? "as_printed" : t == BW_THRUST_TABLE_CONSISTENT ? "consistent"
                                                                                         : "unknown";
}

const char *bw_thrust_masses_name(bw_thrust_masses m) {
  return m == BW_THRUST_MASSES_TABLE ? "table" : m == BW_THRUST_MASSES_TEXT ? "text" : "unknown";
}

/* Table I, velocity-zero cells: table_zero[reading][from][shell_zero] is the
 * state entered when, in state `from`, the relative velocity (index 0) or the
 * shell velocity (index 1) reaches zero. The other cells of Table I (a contact
 * breaking loose when its force passes its bound) are the same in both readings
 * and are realised by the consistency check at every event. As printed, the
 * Slip-Slip row's Slip-Stick and Stick-Slip cells are swapped. */
static const bw_thrust_state table_zero[2][4][2] = {
    {/* consistent */
     {BW_THRUST_STICK_STICK, BW_THRUST_STICK_STICK},
     {BW_THRUST_SLIP_STICK, BW_THRUST_STICK_STICK},
     {BW_THRUST_STICK_STICK, BW_THRUST_STICK_SLIP},
     {BW_THRUST_SLIP_STICK, BW_THRUST_STICK_SLIP}},
    {/* as printed */
     {BW_THRUST_STICK_STICK, BW_THRUST_STICK_STICK},
     {BW_THRUST_SLIP_STICK, BW_THRUST_STICK_STICK},
     {BW_THRUST_STICK_STICK, BW_THRUST_STICK_SLIP},
     {BW_THRUST_STICK_SLIP, BW_THRUST_SLIP_STICK}},
};

bw_thrust_state bw_thrust_table_target(bw_thrust_table t, bw_thrust_state from, int shell_zero) {
  const int r = t == BW_THRUST_TABLE_AS_PRINTED ? 1 : 0;
  if ((int)from < 0 || (int)from > 3) return from;
  return table_zero[r][from][shell_zero ? 1 : 0];
}

bw_thrust_def bw_thrust_default(void) {
  bw_thrust_def d;
  memset(&d, 0, sizeof d);
  bw_thrust_paper_masses(BW_THRUST_MASSES_TEXT, &d.shell_mass_kg, &d.inner_mass_kg);
  d.inner_friction = 0.05;
  d.spring_n_m = 244.0;
  d.impact_spring_n_m = 2500.0;
  d.impact_gap_m = 0.0;
  d.stop_side = BW_THRUST_STOP_REAR;
  d.freq_hz = 10.0;
  d.fmax_n = 2.0;
  d.duty = 0.5;
  d.solenoid_coeff_n_m = 200.0;
  d.eq7_sign = BW_THRUST_EQ7_AS_PRINTED;
  d.saturate = 1;
  d.table = BW_THRUST_TABLE_CONSISTENT;
  /* the paper's robot: R = 16 mm, L = 0.2 m, axis 45 mm deep, mu2 = 0.2, gamma = 0.5,
     rho = 1510 kg/m^3 */
  d.drag_fwd_n = bw_thrust_cylinder_drag(0.2, 0.5, 1510.0, 9.81, 0.045, 0.016, 0.2);
  d.drag_back_n = d.drag_fwd_n;
  d.gravity_m_s2 = 9.81;
  d.diverge_x_m = 0.1;
  return d;
}

/* an axial field a held just inside the bounds f_fwd, f_back it would pass
 * alone (on the total mass M) */
static double axial_pull_held(double a, double fwd, double back, double M) {
  const double in = 1.0 - 1e-9; /* inside the bounds after rounding */
  return fmin(fmax(a, -in * back / M), in * fwd / M);
}

void bw_thrust_set_axial_pull(bw_thrust_def *d, double a) {
  d->axial_accel_m_s2 =
      axial_pull_held(a, d->drag_fwd_n, d->drag_back_n, d->shell_mass_kg + d->inner_mass_kg);
}

/* A uniform axial field a: (m1 + m2) a on the shell is a shift of its
 * bounds (exact for a constant force on it, stuck or sliding), and the inner
 * mass's m2 a = that on the shell plus the pair (-m2 a on the shell, +m2 a
 * on the inner mass), a constant internal force on x */
static void model_set_bounds(bw_thrust_model *m, double fwd, double back, double a) {
  const double fa = (m->m1 + m->m2) * a;
  m->ffwd = fwd - fa;
  m->fback = back + fa;
  m->fpre = -m->m2 * a;
}

static int bad_pos(double v) { return !(isfinite(v) && v > 0.0); }
static int bad_nonneg(double v) { return !(isfinite(v) && v >= 0.0); }

bw_status bw_thrust_validate(const bw_thrust_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no definition given");
  struct {
    const char *name;
    double v;
    int pos; /* 1: > 0, 0: >= 0 */
  } f[] = {
      {"shell_mass_kg", d->shell_mass_kg, 1},   {"inner_mass_kg", d->inner_mass_kg, 1},
      {"inner_friction", d->inner_friction, 0}, {"spring_n_m", d->spring_n_m, 1},
      {"impact_spring_n_m", d->impact_spring_n_m, 0},
      {"impact_gap_m", d->impact_gap_m, 0},     {"freq_hz", d->freq_hz, 1},
      {"fmax_n", d->fmax_n, 0},                 {"solenoid_coeff_n_m", d->solenoid_coeff_n_m, 0},
      {"drag_fwd_n", d->drag_fwd_n, 0},         {"drag_back_n", d->drag_back_n, 0},
      {"gravity_m_s2", d->gravity_m_s2, 0},     {"diverge_x_m", d->diverge_x_m, 1},
  };
  for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i) {
    if (f[i].pos ? bad_pos(f[i].v) : bad_nonneg(f[i].v))
      return bw_errorf(BW_EINPUT, err, errlen, "thrust: %s = %g: must be a finite number %s",
                       f[i].name, f[i].v, f[i].pos ? "> 0" : ">= 0");
  }
  if (!(isfinite(d->duty) && d->duty > 0.0 && d->duty < 1.0))
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: duty = %g: must be in (0, 1)", d->duty);
  const double fa = (d->shell_mass_kg + d->inner_mass_kg) * d->axial_accel_m_s2;
  if (!isfinite(d->axial_accel_m_s2) || fa > d->drag_fwd_n || -fa > d->drag_back_n)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: axial_accel_m_s2 = %g: the field on both masses (%g N) must be "
                     "finite and within the medium's bounds (%g forward, %g backward), else "
                     "the shell slides without the drive",
                     d->axial_accel_m_s2, fa, d->drag_fwd_n, d->drag_back_n);
  if (d->stop_side != BW_THRUST_STOP_INEQUALITY && d->stop_side != BW_THRUST_STOP_HEAVISIDE)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: stop_side = %d: must be inequality (rear) or heaviside (front)",
                     (int)d->stop_side);
  if (d->eq7_sign != BW_THRUST_EQ7_AS_PRINTED && d->eq7_sign != BW_THRUST_EQ7_SOFTENING)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: eq7_sign = %d: must be as_printed or softening", (int)d->eq7_sign);
  if (d->eq7_sign == BW_THRUST_EQ7_SOFTENING && !(d->solenoid_coeff_n_m < d->spring_n_m))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: solenoid_coeff_n_m = %g: the softening reading of eq. (7) needs it "
                     "below spring_n_m = %g (a positive net stiffness k1 - alpha_s)",
                     d->solenoid_coeff_n_m, d->spring_n_m);
  if (d->table != BW_THRUST_TABLE_CONSISTENT && d->table != BW_THRUST_TABLE_AS_PRINTED)
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: table = %d: must be consistent or as_printed",
                     (int)d->table);
  if (d->saturate != 0 && d->saturate != 1)
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: saturate = %d: must be 0 or 1",
                     d->saturate);
  return BW_OK;
}

bw_status bw_thrust_model_from_def(const bw_thrust_def *d, bw_thrust_model *m, char *err,
                                   size_t errlen) {
  bw_status st = bw_thrust_validate(d, err, errlen);
  if (st != BW_OK) return st;
  m->m1 = d->shell_mass_kg;
  m->m2 = d->inner_mass_kg;
  m->k1 = d->spring_n_m;
  m->k2 = d->impact_spring_n_m;
  m->as = d->solenoid_coeff_n_m;
  m->sg = d->eq7_sign == BW_THRUST_EQ7_SOFTENING ? 1.0 : -1.0;
  m->fmax = d->fmax_n;
  m->fi = d->inner_friction * d->inner_mass_kg * d->gravity_m_s2;
  model_set_bounds(m, d->drag_fwd_n, d->drag_back_n, d->axial_accel_m_s2);
  m->xc = d->impact_gap_m;
  m->front = d->stop_side == BW_THRUST_STOP_FRONT;
  m->saturate = d->saturate;
  m->table = d->table;
  m->period = 1.0 / d->freq_hz;
  m->ton = d->duty * m->period;
  m->xdiv = d->diverge_x_m;
  return BW_OK;
}

bw_status bw_thrust_to_nondim(const bw_thrust_def *d, bw_thrust_nondim *nd,
                              bw_thrust_scales *sc, char *err, size_t errlen) {
  bw_status st = bw_thrust_validate(d, err, errlen);
  if (st != BW_OK) return st;
  if (!(d->fmax_n > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: fmax_n = %g: must be > 0 for the dimensionless form", d->fmax_n);
  if (d->axial_accel_m_s2 != 0.0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: axial_accel_m_s2 = %g: the dimensionless form has no axial field",
                     d->axial_accel_m_s2);
  const double wn = sqrt(d->spring_n_m / d->shell_mass_kg);
  nd->mu = d->inner_mass_kg / d->shell_mass_kg;
  nd->kappa = d->impact_spring_n_m / d->spring_n_m;
  nd->alpha_fwd = d->drag_fwd_n / d->fmax_n;
  nd->alpha_back = d->drag_back_n / d->fmax_n;
  nd->beta = d->inner_friction * d->inner_mass_kg * d->gravity_m_s2 / d->fmax_n;
  nd->a_s = d->solenoid_coeff_n_m / d->spring_n_m;
  nd->omega = 2.0 * BW_PI * d->freq_hz / wn;
  nd->duty = d->duty;
  nd->gap = d->impact_gap_m * d->spring_n_m / d->fmax_n;
  nd->diverge_chi = d->diverge_x_m * d->spring_n_m / d->fmax_n;
  nd->stop_side = d->stop_side;
  nd->eq7_sign = d->eq7_sign;
  nd->saturate = d->saturate;
  nd->table = d->table;
  if (sc) {
    sc->shell_mass_kg = d->shell_mass_kg;
    sc->spring_n_m = d->spring_n_m;
    sc->fmax_n = d->fmax_n;
    sc->gravity_m_s2 = d->gravity_m_s2;
  }
  return BW_OK;
}

bw_status bw_thrust_from_nondim(const bw_thrust_nondim *nd, const bw_thrust_scales *sc,
                                bw_thrust_def *d, char *err, size_t errlen) {
  if (!nd || !sc || !d) return bw_errorf(BW_EINPUT, err, errlen, "thrust: NULL argument");
  if (bad_pos(sc->shell_mass_kg) || bad_pos(sc->spring_n_m) || bad_pos(sc->fmax_n) ||
      bad_pos(sc->gravity_m_s2))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: scales (shell_mass_kg, spring_n_m, fmax_n, gravity_m_s2) "
                     "must all be > 0");
  if (bad_pos(nd->mu) || bad_pos(nd->omega))
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: mu = %g, omega = %g: must be > 0",
                     nd->mu, nd->omega);
  const double m1 = sc->shell_mass_kg, k1 = sc->spring_n_m, F = sc->fmax_n;
  *d = bw_thrust_default();
  d->shell_mass_kg = m1;
  d->inner_mass_kg = nd->mu * m1;
  d->spring_n_m = k1;
  d->impact_spring_n_m = nd->kappa * k1;
  d->solenoid_coeff_n_m = nd->a_s * k1;
  d->fmax_n = F;
  d->drag_fwd_n = nd->alpha_fwd * F;
  d->drag_back_n = nd->alpha_back * F;
  d->gravity_m_s2 = sc->gravity_m_s2;
  d->inner_friction = nd->beta * F / (d->inner_mass_kg * sc->gravity_m_s2);
  d->freq_hz = nd->omega * sqrt(k1 / m1) / (2.0 * BW_PI);
  d->duty = nd->duty;
  d->impact_gap_m = nd->gap * F / k1;
  d->diverge_x_m = nd->diverge_chi * F / k1;
  d->stop_side = nd->stop_side;
  d->eq7_sign = nd->eq7_sign;
  d->saturate = nd->saturate;
  d->table = nd->table;
  return bw_thrust_validate(d, err, errlen);
}

bw_thrust_run_opts bw_thrust_run_default(void) {
  bw_thrust_run_opts o;
  memset(&o, 0, sizeof o);
  o.cycles = 20;
  o.rtol = 1e-10;
  return o;
}

bw_status bw_thrust_check_opts(const bw_thrust_run_opts *o, char *err, size_t errlen) {
  if (!o) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no run options given");
  if (o->cycles <= 0)
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: cycles = %d: must be > 0", o->cycles);
  if (o->skip_cycles < 0 || o->skip_cycles >= o->cycles)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: skip_cycles = %d: must be in [0, cycles = %d)", o->skip_cycles,
                     o->cycles);
  if (!(isfinite(o->sample_hz) && o->sample_hz >= 0.0))
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: sample_hz = %g: must be >= 0",
                     o->sample_hz);
  if (!(isfinite(o->rtol) && o->rtol > 0.0 && o->rtol < 1e-2))
    return bw_errorf(BW_EINPUT, err, errlen, "thrust: rtol = %g: must be in (0, 1e-2)",
                     o->rtol);
  if (o->bounds && !(isfinite(o->bounds_dt_s) && o->bounds_dt_s > 0.0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: bounds_dt_s = %g: must be > 0 with moving bounds", o->bounds_dt_s);
  return BW_OK;
}

const char *bw_thrust_state_name(bw_thrust_state s) {
  switch (s) {
    case BW_THRUST_STICK_STICK: return "stick_stick";
    case BW_THRUST_SLIP_STICK: return "slip_stick";
    case BW_THRUST_STICK_SLIP: return "stick_slip";
    case BW_THRUST_SLIP_SLIP: return "slip_slip";
  }
  return "unknown";
}

const char *bw_thrust_event_name(bw_thrust_event_kind k) {
  switch (k) {
    case BW_THRUST_EV_ETA: return "eta";
    case BW_THRUST_EV_STOP: return "stop";
    case BW_THRUST_EV_SATURATION: return "saturation";
    case BW_THRUST_EV_SHELL_ZERO: return "shell_zero";
    case BW_THRUST_EV_REL_ZERO: return "rel_zero";
    case BW_THRUST_EV_BOUND: return "bound";
    case BW_THRUST_EV_PIECE: return "piece";
  }
  return "unknown";
}

/* ---- the exact integrator ---- */

enum { SAT_LIN = 0, SAT_UPPER = 1, SAT_LOWER = 2 }; /* F = F_max - a x, F_max, 0 */

/* region of the piecewise-linear internal force: J and the clamp of F */
typedef struct {
  int J, sat;
  double c, ke; /* internal force on the shell G(x) = c - ke x */
} region;

static int sgn(double v) { return (v > 0.0) - (v < 0.0); }

/* side of breakpoint b; at x == b the direction of motion d decides (0: the
 * strict inequality of the definition) */
static int above(double x, double b, int d) { return x > b || (x == b && d > 0); }
static int below(double x, double b, int d) { return x < b || (x == b && d < 0); }

static region region_at(const bw_thrust_model *m, int eta, double x, int d) {
  region r;
  r.J = m->front ? below(x, -m->xc, d) : above(x, m->xc, d);
  r.sat = SAT_LIN;
  if (eta && m->saturate && m->as > 0.0) {
    /* F = F_max + sg alpha_s x passes F_max at x = 0 and 0 at x0 = -sg F_max / alpha_s */
    const double x0 = bw_thrust_zero_force_x(m);
    if (m->sg < 0.0 ? below(x, 0.0, d) : above(x, 0.0, d))
      r.sat = SAT_UPPER;
    else if (m->sg < 0.0 ? above(x, x0, d) : below(x, x0, d))
      r.sat = SAT_LOWER;
  }
  /* springs: -k1 x - J k2 (x - b), b = +-x_c the contact point of the stop */
  const double K = m->k1 + (r.J ? m->k2 : 0.0);
  const double cs = (r.J ? m->k2 * (m->front ? -m->xc : m->xc) : 0.0) + m->fpre;
  if (!eta) {
    r.c = cs;
    r.ke = K;
  } else if (r.sat == SAT_LIN) {
    r.c = cs + m->fmax;
    r.ke = K - m->sg * m->as;
  } else {
    r.c = cs + (r.sat == SAT_UPPER ? m->fmax : 0.0);
    r.ke = K;
  }
  return r;
}

static double solenoid_force(const bw_thrust_model *m, int eta, const region *r, double x) {
  if (!eta) return 0.0;
  return r->sat == SAT_LIN ? m->fmax + m->sg * m->as * x : (r->sat == SAT_UPPER ? m->fmax : 0.0);
}

/* U(x) = k1 x^2 / 2 + J k2 (x - b)^2 / 2 - f_pre x */
static double spring_energy(const bw_thrust_model *m, double x) {
  const double b = m->front ? -m->xc : m->xc;
  double u = 0.5 * m->k1 * x * x - m->fpre * x;
  if (m->front ? (x < b) : (x > b)) u += 0.5 * m->k2 * (x - b) * (x - b);
  return u;
}

typedef struct {
  int shell; /* 0: stuck in the medium, +-1: sliding forward/backward */
  int inner; /* 0: stuck to the shell, +-1: sign of v1 - v2 while sliding */
} mode;

static bw_thrust_state mode_state(mode md) {
  return (bw_thrust_state)((md.shell != 0 ? 1 : 0) | (md.inner != 0 ? 2 : 0));
}

/* Table I: enumerate the stick/slip combinations allowed by the velocities and
 * keep the consistent ones (stick: holding force within its bound, inclusive;
 * slip from rest: acceleration strictly in the slip direction). pin = +-1 says
 * the shell's holding force has just reached +f_fwd / -f_back and is growing
 * past it (a stick-bound event): the shell must start sliding that way. */
static bw_status select_mode(const bw_thrust_model *m, const region *r, double t, double x,
                             double v1, double y, int pin, mode *out, char *err,
                             size_t errlen) {
  const double M = m->m1 + m->m2;
  const double G = r->c - r->ke * x;
  int shells[3], inners[3], ns = 0, ni = 0;
  if (v1 != 0.0) {
    shells[ns++] = sgn(v1);
  } else {
    shells[ns++] = 0;
    shells[ns++] = 1;
    shells[ns++] = -1;
  }
  if (y != 0.0) {
    inners[ni++] = sgn(y);
  } else {
    inners[ni++] = 0;
    inners[ni++] = 1;
    inners[ni++] = -1;
  }
  int found = 0;
  mode pick = {0, 0};
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < ni; ++j) {
      const int sh = shells[i], in = inners[j];
      const double fsl = sh > 0 ? m->ffwd : m->fback;
      int ok = 1;
      if (sh == 0 && in == 0) {
        /* nothing moves: the inner friction carries G, the medium nothing */
        ok = fabs(G) <= m->fi && pin == 0;
      } else if (sh == 0) {
        const double Fi = in * m->fi;
        const double a2 = (-G + Fi) / m->m2;
        const double P = G - Fi; /* pushes the stuck shell; medium holds -P */
        if (y == 0.0) ok = ok && in * (0.0 - a2) > 0.0;
        ok = ok && pin == 0 && P <= m->ffwd && P >= -m->fback;
      } else if (in == 0) {
        const double a = -sh * fsl / M;
        const double Fi = m->m2 * a + G;
        ok = fabs(Fi) <= m->fi;
        if (v1 == 0.0) ok = ok && (pin != 0 ? sh == pin : sh * a > 0.0);
      } else {
        const double a1 = (G - in * m->fi - sh * fsl) / m->m1;
        const double a2 = (-G + in * m->fi) / m->m2;
        if (v1 == 0.0) ok = ok && (pin != 0 ? sh == pin : sh * a1 > 0.0);
        if (y == 0.0) ok = ok && in * (a1 - a2) > 0.0;
      }
      if (ok) {
        ++found;
        pick.shell = sh;
        pick.inner = in;
      }
    }
  }
  if (found != 1)
    return bw_errorf(BW_ESOLVER, err, errlen,
                     "thrust: %d consistent stick/slip modes at t = %.17g s (x = %.17g m, "
                     "v1 = %.17g m/s, v1 - v2 = %.17g m/s)",
                     found, t, x, v1, y);
  *out = pick;
  return BW_OK;
}

/* closed-form segment: start state, mode, region */
typedef struct {
  mode md;
  int eta;
  region r;
  double s1, s2, v1, v2; /* at the segment start */
  double x0;
  double w, xe, A, B;    /* x = xe + A cos wt + B sin wt (inner sliding) */
  double S0, V0, aV;     /* centre of mass (slip-slip) or common motion (slip-stick) */
} segment;

static void segment_init(const bw_thrust_model *m, segment *g, mode md, int eta,
                         const region *r, double s1, double s2, double x, double v1,
                         double v2) {
  const double M = m->m1 + m->m2;
  g->md = md;
  g->eta = eta;
  g->r = *r;
  g->s1 = s1;
  g->s2 = s2;
  g->v1 = v1;
  g->v2 = v2;
  g->x0 = x; /* kept apart from s1 - s2 so that a snapped x is exact */
  g->w = g->xe = g->A = g->B = g->S0 = g->V0 = g->aV = 0.0;
  const double fsl = md.shell > 0 ? m->ffwd : m->fback;
  if (md.inner == 0) {
    if (md.shell != 0) { /* slip-stick: both bodies decelerate together */
      g->S0 = s1;
      g->V0 = v1;
      g->aV = -md.shell * fsl / M;
    }
    return;
  }
  const double y0 = v1 - v2;
  if (md.shell == 0) { /* stick-slip: m2 x'' = c - ke x - sigma fi */
    g->w = sqrt(r->ke / m->m2);
    g->xe = (r->c - md.inner * m->fi) / r->ke;
  } else { /* slip-slip: mr x'' = c - ke x - sigma fi - sh f m2/M, COM at const accel */
    const double mr = m->m1 * m->m2 / M;
    g->w = sqrt(r->ke / mr);
    g->xe = (r->c - md.inner * m->fi - md.shell * fsl * m->m2 / M) / r->ke;
    g->S0 = (m->m1 * s1 + m->m2 * s2) / M;
    g->V0 = (m->m1 * v1 + m->m2 * v2) / M;
    g->aV = -md.shell * fsl / M;
  }
  g->A = g->x0 - g->xe;
  g->B = y0 / g->w;
}

static void segment_eval(const bw_thrust_model *m, const segment *g, double tau, double *s1,
                         double *s2, double *v1, double *v2) {
  const double M = m->m1 + m->m2;
  if (tau == 0.0 || (g->md.inner == 0 && g->md.shell == 0)) {
    *s1 = g->s1;
    *s2 = g->s2;
    *v1 = g->v1;
    *v2 = g->v2;
    return;
  }
  if (g->md.inner == 0) {
    if (g->md.shell == 0) {
      *s1 = g->s1;
      *s2 = g->s2;
      *v1 = g->v1;
      *v2 = g->v2;
    } else {
      *s1 = g->S0 + tau * (g->V0 + 0.5 * g->aV * tau);
      *v1 = g->V0 + g->aV * tau;
      *s2 = *s1 - g->x0;
      *v2 = *v1;
    }
    return;
  }
  const double c = cos(g->w * tau), s = sin(g->w * tau);
  const double x = g->xe + g->A * c + g->B * s;
  const double y = g->w * (g->B * c - g->A * s);
  if (g->md.shell == 0) {
    *s1 = g->s1;
    *v1 = g->v1;
    *s2 = g->s1 - x;
    *v2 = g->v1 - y;
  } else {
    const double S = g->S0 + tau * (g->V0 + 0.5 * g->aV * tau);
    const double V = g->V0 + g->aV * tau;
    *s1 = S + (m->m2 / M) * x;
    *s2 = S - (m->m1 / M) * x;
    *v1 = V + (m->m2 / M) * y;
    *v2 = V - (m->m1 / M) * y;
  }
}

/* an event function g(t) = p0 + p1 t + C cos wt + D sin wt */
typedef struct {
  double p0, p1, C, D, w;
  double g0;   /* its value at t = 0 from the state (exactly 0 after a snap) */
  int s0;      /* its sign just after t = 0 when g0 == 0 */
  int kind;    /* bw_thrust_event_kind */
  double level;
  int pin;
} evfun;

static double ev_g(const evfun *f, double t) {
  return f->p0 + f->p1 * t + f->C * cos(f->w * t) + f->D * sin(f->w * t);
}

/* root of f in (a, b]: f has sign sa at a and not at b (monotone between);
 * safeguarded Newton */
static double ev_refine(const evfun *f, double a, double b, int sa) {
  double lo = a, hi = b, t = 0.5 * (a + b);
  for (int it = 0; it < 200; ++it) {
    const double c = cos(f->w * t), s = sin(f->w * t);
    const double gt = f->p0 + f->p1 * t + f->C * c + f->D * s;
    if (gt == 0.0) return t;
    if (sgn(gt) == sa)
      lo = t;
    else
      hi = t;
    const double dg = f->p1 + f->w * (f->D * c - f->C * s);
    double tn = dg != 0.0 ? t - gt / dg : 0.5 * (lo + hi);
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    if (fabs(tn - t) <= 4.0 * DBL_EPSILON * hi) return tn;
    if (hi - lo <= 4.0 * DBL_EPSILON * hi) return hi;
    t = tn;
  }
  return hi;
}

/* first root in (0, T] of an event function without the linear term,
 * g = p0 + R cos(w t - phi): the crossings are known in closed form,
 * w t = phi +- acos(-p0 / R) + 2 pi k; one Newton step polishes the root.
 * A root at t = 0 (g0 == 0 after a snap) and its round-off twin within
 * 1e-9 / w are not events again; a tangency (|p0| = R) is not a crossing. */
static int ev_first_root_sin(const evfun *f, double T, double *root) {
  const double R = hypot(f->C, f->D);
  if (!(R > 0.0)) return 0;
  const double q = -f->p0 / R;
  if (!(q > -1.0 && q < 1.0)) return 0;
  const double twopi = 6.283185307179586;
  const double th = acos(q), phi = atan2(f->D, f->C);
  const double umin = f->g0 == 0.0 ? 1e-9 : 0.0; /* in units of w t */
  double best = INFINITY;
  for (int b = 0; b < 2; ++b) {
    const double base = phi + (b ? -th : th);
    double u = base + twopi * ceil((umin - base) / twopi);
    if (u <= umin) u += twopi;
    if (u < best) best = u;
  }
  double t = best / f->w;
  const double c = cos(f->w * t), sn = sin(f->w * t);
  const double g = f->p0 + f->C * c + f->D * sn;
  const double dg = f->w * (f->D * c - f->C * sn);
  if (dg != 0.0) {
    const double tn = t - g / dg;
    if (fabs(tn - t) <= 1e-6 / f->w && tn > 0.0) t = tn;
  }
  if (t > T) return 0;
  *root = t;
  return 1;
}

/* first root of f in (0, T]; the interval is cut at the analytic critical
 * points of f (zeros of f'), so f is monotone on each piece and the first
 * sign change is the first root. Critical points closer to 0 than 1e-9 / w
 * are merged into the first piece: a root there would be an event within
 * 1e-9 of an oscillation period of the previous one. */
static int ev_first_root(const evfun *f, double T, double *root) {
  if (f->p1 == 0.0) return ev_first_root_sin(f, T, root);
  int sa = f->g0 != 0.0 ? sgn(f->g0) : f->s0;
  {
    /* |C cos + D sin| <= R: no root while the linear part keeps its sign by more */
    const double Rb = hypot(f->C, f->D);
    if (sa != 0 && sa * f->p0 > Rb && sa * (f->p0 + f->p1 * T) > Rb) return 0;
  }
  double a = 0.0;
  const double R = hypot(f->C, f->D);
  const double Rw = R * f->w;
  double th1 = 0.0, th2 = 0.0, phi = 0.0;
  int osc = Rw > fabs(f->p1);
  double k = 0.0;
  const double twopi = 6.283185307179586;
  const double tmin = f->w > 0.0 ? 1e-9 / f->w : 0.0;
  if (osc) {
    /* f' = p1 - R w sin(w t - phi) = 0 */
    th1 = asin(f->p1 / Rw);
    th2 = BW_PI - th1;
    phi = atan2(f->D, f->C);
    k = floor((-phi - th1) / twopi) - 1.0;
  }
  int which = 0;
  for (;;) {
    double b = T;
    if (osc) {
      for (;;) {
        const double cand = (phi + (which == 0 ? th1 : th2) + twopi * k) / f->w;
        if (which == 0) {
          which = 1;
        } else {
          which = 0;
          k += 1.0;
        }
        if (cand <= a || cand <= tmin) continue;
        b = cand < T ? cand : T;
        break;
      }
    }
    const double gb = ev_g(f, b);
    if (sa == 0) {
      sa = sgn(gb);
    } else if (gb == 0.0 || sgn(gb) != sa) {
      *root = ev_refine(f, a, b, sa);
      return 1;
    }
    if (b >= T) return 0;
    a = b;
  }
}

/* the event functions of a segment; returns their number */
static int segment_events(const bw_thrust_model *m, const segment *g, int d, evfun *ev) {
  int n = 0;
  if (g->md.inner == 0) return 0; /* x is constant: handled in closed form or none */
  const double M = m->m1 + m->m2;
  const double y0 = g->v1 - g->v2;
  /* relative velocity zero */
  ev[n] = (evfun){0.0, 0.0, g->w * g->B, -g->w * g->A, g->w, y0, g->md.inner,
                  BW_THRUST_EV_REL_ZERO, 0.0, 0};
  ++n;
  /* breakpoints of the internal force */
  double lv[3];
  int lk[3], nl = 0;
  lv[nl] = m->front ? -m->xc : m->xc;
  lk[nl++] = BW_THRUST_EV_STOP;
  if (g->eta && m->saturate && m->as > 0.0) {
    lv[nl] = 0.0;
    lk[nl++] = BW_THRUST_EV_SATURATION;
    lv[nl] = bw_thrust_zero_force_x(m);
    lk[nl++] = BW_THRUST_EV_SATURATION;
  }
  for (int i = 0; i < nl; ++i) {
    ev[n] = (evfun){g->xe - lv[i], 0.0, g->A, g->B, g->w, g->x0 - lv[i], d, lk[i], lv[i], 0};
    ++n;
  }
  if (g->md.shell == 0) {
    /* stick bounds: P = c - ke x - sigma fi leaves [-f_back, f_fwd] */
    const double base = g->r.c - g->md.inner * m->fi;
    const double xf = (base - m->ffwd) / g->r.ke;  /* P > f_fwd for x < xf */
    const double xb = (base + m->fback) / g->r.ke; /* P < -f_back for x > xb */
    ev[n] = (evfun){g->xe - xf, 0.0, g->A, g->B, g->w, g->x0 - xf, 1, BW_THRUST_EV_BOUND, xf,
                    1};
    ++n;
    ev[n] = (evfun){g->xe - xb, 0.0, g->A, g->B, g->w, g->x0 - xb, -1, BW_THRUST_EV_BOUND, xb,
                    -1};
    ++n;
  } else {
    /* shell velocity v1 = V0 + aV t + (m2/M) y(t) */
    const double q = m->m2 / M;
    ev[n] = (evfun){g->V0, g->aV, q * g->w * g->B, -q * g->w * g->A, g->w, g->v1, g->md.shell,
                    BW_THRUST_EV_SHELL_ZERO, 0.0, 0};
    ++n;
  }
  return n;
}

static void summary_clear(bw_thrust_summary *s) {
  memset(s, 0, sizeof *s);
  s->diverge_time_s = NAN;
}

static int not_finite4(double a, double b, double c, double d) {
  return !(isfinite(a) && isfinite(b) && isfinite(c) && isfinite(d));
}

/* the first sample index k in [from, nsamp] with k / hz >= t1 */
static size_t first_sample_at(double t1, double hz, size_t from, size_t nsamp) {
  double g = ceil(t1 * hz);
  size_t k = g <= (double)from ? from : g >= (double)nsamp ? nsamp : (size_t)g;
  while (k > from && (double)(k - 1) / hz >= t1) --k;
  while (k < nsamp && (double)k / hz < t1) ++k;
  return k;
}

/* the contradiction of Table I as printed, when a run reaches it */
static bw_status table_stuck(double t, char *err, size_t errlen) {
  return bw_errorf(BW_ESOLVER, err, errlen,
                   "thrust: Table I as printed has no next state at t = %.17g s: in Slip-Slip "
                   "the printed cell stops the other contact, it cannot hold, and the cell "
                   "applies again and again (the arrests accumulate)",
                   t);
}

/* moving bounds read into mv: the medium's bounds shifted by the axial
 * field's force on both masses, the inner mass's share on x */
static bw_status read_bounds(const bw_thrust_run_opts *o, double t, double s1, double forward,
                             bw_thrust_model *mv, char *err, size_t errlen) {
  double f = NAN, b = NAN, a = 0.0;
  bw_status st = o->bounds(o->bounds_user, t, s1, forward, &f, &b, &a, err, errlen);
  if (st != BW_OK) return st;
  if (!(isfinite(f) && f >= 0.0 && isfinite(b) && b >= 0.0 && isfinite(a)))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: moving bounds at t = %.9g s: f_fwd = %g, f_back = %g N (>= 0), "
                     "field %g m/s^2 (finite)",
                     t, f, b, a);
  /* a field that alone would slide the shell is held just inside the bound
   * it would pass, as bw_thrust_set_axial_pull holds it */
  model_set_bounds(mv, f, b, axial_pull_held(a, f, b, mv->m1 + mv->m2));
  return BW_OK;
}

bw_status bw_thrust_run_model(const bw_thrust_model *m_in, const bw_thrust_run_opts *o,
                              bw_thrust_summary *out, char *err, size_t errlen) {
  summary_clear(out);
  bw_status st = bw_thrust_check_opts(o, err, errlen);
  if (st != BW_OK) return st;
  /* the model the segments read: its bounds move with moving bounds */
  bw_thrust_model mv = *m_in;
  const bw_thrust_model *m = &mv;
  double forward = 0.0; /* slid forward so far */
  if (o->bounds && (st = read_bounds(o, 0.0, 0.0, 0.0, &mv, err, errlen)) != BW_OK) return st;
  const double T = m->period;
  const double t_end = (double)o->cycles * T;
  const double t_skip = (double)o->skip_cycles * T;
  const double hz = o->sample_hz;
  size_t isamp = 0;
  const size_t nsamp = hz > 0.0 ? (size_t)floor(t_end * hz * (1.0 + 1e-12)) + 1 : 0;

  double t = 0.0, s1 = 0.0, s2 = 0.0, v1 = 0.0, v2 = 0.0;
  double xr = 0.0; /* x = s1 - s2, exact after a snap to a breakpoint */
  int eta = 1;
  long edge = 1; /* index of the next square-wave edge: odd = off, even = on */
  double s1_skip = 0.0;
  int measuring = o->skip_cycles == 0;
  double frac[4] = {0, 0, 0, 0};
  bw_thrust_energy en = {0, 0, 0, 0, 0};
  int pin = 0;
  int printed = 0; /* the last event went through a cell that only Table I as printed has */
  int locks = 0;   /* consecutive printed arrests that did not hold */
  int same_t = 0;
  long since_edge = 0;
  double t_last_ev = -1.0;

  region r = region_at(m, eta, 0.0, 0);
  mode md = {0, 0};
  st = select_mode(m, &r, t, 0.0, 0.0, 0.0, 0, &md, err, errlen);
  if (st != BW_OK) return st;

  for (;;) {
    if (o->stop && *o->stop)
      return bw_errorf(BW_EINTERRUPTED, err, errlen, "thrust: interrupted at t = %.6g", t);
    const double x = xr, y = v1 - v2;
    /* the side of a breakpoint we sit on: where the relative motion goes */
    int d = sgn(y);
    if (d == 0 && md.inner != 0) d = md.inner;
    r = region_at(m, eta, x, d);
    segment g;
    segment_init(m, &g, md, eta, &r, s1, s2, xr, v1, v2);

    const double t_edge = (double)(edge / 2) * T + ((edge & 1) ? m->ton : 0.0);
    double t_stop = t_edge < t_end ? t_edge : t_end;
    int piece = 0; /* the segment ends at its piece's end, not at an edge */
    if (o->bounds && t + o->bounds_dt_s < t_stop) t_stop = t + o->bounds_dt_s, piece = 1;
    double Tseg = t_stop - t;
    int kind = -1;
    double level = 0.0;
    int evpin = 0;
    if (md.inner == 0 && md.shell != 0 && g.aV != 0.0) {
      const double tz = -g.V0 / g.aV; /* common velocity reaches zero */
      if (tz <= Tseg) {
        Tseg = tz;
        kind = BW_THRUST_EV_SHELL_ZERO;
      }
    } else {
      evfun ev[8];
      const int nev = segment_events(m, &g, d, ev);
      for (int i = 0; i < nev; ++i) {
        double rt;
        if (ev_first_root(&ev[i], Tseg, &rt) && (kind < 0 || rt < Tseg)) {
          Tseg = rt;
          kind = ev[i].kind;
          level = ev[i].level;
          evpin = ev[i].pin;
        }
      }
    }
    const double t1 = kind >= 0 ? t + Tseg : t_stop;

    /* samples on the grid inside [t, t1) from the closed form */
    for (; isamp < nsamp; ++isamp) {
      const double ts = (double)isamp / hz;
      if (ts >= t1) break;
      if (isamp >= o->sample_cap || !o->samples) {
        /* not stored: only counted, so jump to the first grid time >= t1
         * (a 1 s sample grid over a cycle of 1e9 s is 1e12 samples) */
        isamp = first_sample_at(t1, hz, isamp, nsamp);
        break;
      }
      {
        bw_thrust_sample *sp = &o->samples[isamp];
        segment_eval(m, &g, ts - t, &sp->s1, &sp->s2, &sp->v1, &sp->v2);
        sp->t = ts;
        sp->force = solenoid_force(m, eta, &r, sp->s1 - sp->s2);
        sp->state = mode_state(md);
      }
    }

    /* advance to the segment end and snap the quantity that hit its zero */
    double n1, n2, u1, u2;
    if (kind >= 0)
      segment_eval(m, &g, Tseg, &n1, &n2, &u1, &u2);
    else
      segment_eval(m, &g, t_stop - t, &n1, &n2, &u1, &u2);
    if (md.shell == 0) { /* a stuck shell does not move, exactly */
      n1 = s1;
      u1 = 0.0;
    }
    double nx = n1 - n2;
    if (md.inner == 0) { /* nor does the inner mass relative to it */
      n2 = n1 - x;
      nx = x;
      u2 = u1;
    }
    pin = 0;
    printed = 0;
    if (kind == BW_THRUST_EV_REL_ZERO) {
      const double V = (m->m1 * u1 + m->m2 * u2) / (m->m1 + m->m2);
      u1 = u2 = md.shell == 0 ? 0.0 : V;
    } else if (kind == BW_THRUST_EV_SHELL_ZERO) {
      u1 = 0.0;
      if (md.inner == 0) u2 = 0.0;
    } else if (kind == BW_THRUST_EV_STOP || kind == BW_THRUST_EV_SATURATION) {
      nx = level;
      n2 = n1 - level;
    } else if (kind == BW_THRUST_EV_BOUND) {
      nx = level;
      n2 = n1 - level;
      pin = evpin;
    }
    if (kind == BW_THRUST_EV_REL_ZERO || kind == BW_THRUST_EV_SHELL_ZERO) {
      /* Table I: the state this velocity zero leads to. Its stuck contacts are
         made to hold: with the consistent table they already do (the contact
         whose velocity reached zero); as printed, Slip-Slip names the other
         contact, which is arrested at once (the shell by the medium, the inner
         mass by a plastic impact on the shell, momentum kept); the kinetic
         energy lost is booked as that contact's dissipation. */
      const bw_thrust_state tg =
          bw_thrust_table_target(m->table, mode_state(md), kind == BW_THRUST_EV_SHELL_ZERO);
      printed = tg != bw_thrust_table_target(BW_THRUST_TABLE_CONSISTENT, mode_state(md),
                                             kind == BW_THRUST_EV_SHELL_ZERO);
      const double ke0 = 0.5 * m->m1 * u1 * u1 + 0.5 * m->m2 * u2 * u2;
      if (!(tg & 1) && u1 != 0.0) {
        u1 = 0.0;
        en.shell_dissipation_j += ke0 - 0.5 * m->m2 * u2 * u2;
      }
      if (!(tg & 2) && u1 != u2) {
        const double ka = 0.5 * m->m1 * u1 * u1 + 0.5 * m->m2 * u2 * u2;
        const double V = (tg & 1) ? (m->m1 * u1 + m->m2 * u2) / (m->m1 + m->m2) : 0.0;
        u1 = u2 = V;
        en.inner_dissipation_j += ka - 0.5 * (m->m1 + m->m2) * V * V;
      }
    }

    /* energy over the segment, closed form (eq. (7) work, Coulomb dissipation) */
    {
      const double xa = x, xb = nx;
      if (eta) {
        if (r.sat == SAT_LIN)
          en.solenoid_work_j += m->fmax * (xb - xa) + 0.5 * m->sg * m->as * (xb * xb - xa * xa);
        else if (r.sat == SAT_UPPER)
          en.solenoid_work_j += m->fmax * (xb - xa);
      }
      if (md.shell != 0)
        en.shell_dissipation_j += md.shell * (md.shell > 0 ? m->ffwd : m->fback) * (n1 - s1);
      if (md.inner != 0) en.inner_dissipation_j += md.inner * m->fi * (xb - xa);
    }
    if (measuring) frac[mode_state(md)] += t1 - t;

    bw_thrust_state before = mode_state(md);
    t = t1;
    if (n1 > s1) forward += n1 - s1;
    s1 = n1;
    s2 = n2;
    xr = nx;
    v1 = u1;
    v2 = u2;

    if (not_finite4(s1, s2, v1, v2) || !isfinite(xr) || fabs(xr) > m->xdiv) {
      out->diverged = 1;
      out->diverge_time_s = t;
      st = bw_errorf(BW_EDIVERGED, err, errlen,
                     "thrust: diverged at t = %.9g s: |x| = %g exceeds the bound %g", t,
                     fabs(xr), m->xdiv);
      break;
    }
    if (kind < 0 && piece) {
      kind = BW_THRUST_EV_PIECE;
    } else if (kind < 0) {
      if (t_edge >= t_end) break; /* reached the end */
      eta = !eta;
      ++edge;
      kind = BW_THRUST_EV_ETA;
      if (eta && !measuring && fabs(t - t_skip) <= 1e-9 * T) {
        measuring = 1;
        s1_skip = s1;
      }
    }
    /* events piling up within one half-period (chatter) or at one instant
       mean the mode logic cannot progress */
    since_edge = kind == BW_THRUST_EV_ETA ? 0 : since_edge + 1;
    if (since_edge > 100000 && printed) {
      st = table_stuck(t, err, errlen);
      break;
    }
    if (since_edge > 100000) {
      st = bw_errorf(BW_ESOLVER, err, errlen,
                     "thrust: more than 100000 events in one half-period at t = %.17g s", t);
      break;
    }
    if (t == t_last_ev) {
      if (++same_t > 32) {
        st = printed ? table_stuck(t, err, errlen)
                     : bw_errorf(BW_ESOLVER, err, errlen,
                                 "thrust: events do not advance at t = %.17g s", t);
        break;
      }
    } else {
      same_t = 0;
      t_last_ev = t;
    }
    if (o->bounds && (st = read_bounds(o, t, s1, forward, &mv, err, errlen)) != BW_OK) break;
    {
      const double xn = xr, yn = v1 - v2;
      region rs = region_at(m, eta, xn, sgn(yn));
      mode nm = {0, 0};
      st = select_mode(m, &rs, t, xn, v1, yn, pin, &nm, err, errlen);
      if (st != BW_OK) break;
      /* a printed cell whose stuck contact does not hold (Slip-Slip again):
         the same velocity is zero again after a time proportional to what the
         arrest left, and the cell applies again, keeping a fraction of it; a
         chain of these with no other event in between accumulates (Zeno) */
      locks = printed && nm.shell != 0 && nm.inner != 0 ? locks + 1 : 0;
      if (locks > BW_THRUST_PRINTED_LOCKS) {
        st = table_stuck(t, err, errlen);
        break;
      }
      if (out->events < o->event_cap && o->events) {
        bw_thrust_event *e = &o->events[out->events];
        e->t = t;
        e->kind = (bw_thrust_event_kind)kind;
        e->before = before;
        e->after = mode_state(nm);
      }
      ++out->events;
      md = nm;
    }
  }
  /* the last grid samples at t_end from the final state */
  if (st == BW_OK) {
    if (isamp >= o->sample_cap || !o->samples) isamp = nsamp; /* counted, not stored */
    for (; isamp < nsamp; ++isamp) {
      if (isamp < o->sample_cap && o->samples) {
        bw_thrust_sample *sp = &o->samples[isamp];
        sp->t = (double)isamp / hz;
        sp->s1 = s1;
        sp->s2 = s2;
        sp->v1 = v1;
        sp->v2 = v2;
        sp->force = solenoid_force(m, eta, &r, xr);
        sp->state = mode_state(md);
      }
    }
  }
  out->samples = isamp;
  out->t_end_s = t;
  out->s1 = s1;
  out->s2 = s2;
  out->v1 = v1;
  out->v2 = v2;
  out->state = mode_state(md);
  out->net_displacement_m = s1;
  out->forward_m = forward;
  const double span = t_end - t_skip;
  out->mean_velocity_m_s = st == BW_OK ? (s1 - s1_skip) / span : NAN;
  for (int i = 0; i < 4; ++i) out->state_fraction[i] = frac[i] / span;
  en.kinetic_change_j = 0.5 * m->m1 * v1 * v1 + 0.5 * m->m2 * v2 * v2;
  en.spring_change_j = spring_energy(m, xr);
  out->energy = en;
  return st;
}

bw_status bw_thrust_run(const bw_thrust_def *d, const bw_thrust_run_opts *o,
                        bw_thrust_summary *out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no summary given");
  bw_thrust_model m;
  bw_status st = bw_thrust_model_from_def(d, &m, err, errlen);
  if (st != BW_OK) {
    summary_clear(out);
    return st;
  }
  return bw_thrust_run_model(&m, o, out, err, errlen);
}

bw_status bw_thrust_run_nondim(const bw_thrust_nondim *nd, const bw_thrust_run_opts *o,
                               bw_thrust_summary *out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no summary given");
  summary_clear(out);
  if (!nd) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no dimensionless groups given");
  if (bad_pos(nd->mu) || bad_pos(nd->omega) || bad_nonneg(nd->kappa) ||
      bad_nonneg(nd->alpha_fwd) || bad_nonneg(nd->alpha_back) || bad_nonneg(nd->beta) ||
      bad_nonneg(nd->a_s) || bad_nonneg(nd->gap) || bad_pos(nd->diverge_chi) ||
      !(nd->duty > 0.0 && nd->duty < 1.0) ||
      (nd->stop_side != BW_THRUST_STOP_REAR && nd->stop_side != BW_THRUST_STOP_FRONT) ||
      (nd->eq7_sign != BW_THRUST_EQ7_AS_PRINTED && nd->eq7_sign != BW_THRUST_EQ7_SOFTENING) ||
      (nd->eq7_sign == BW_THRUST_EQ7_SOFTENING && !(nd->a_s < 1.0)) ||
      (nd->table != BW_THRUST_TABLE_CONSISTENT && nd->table != BW_THRUST_TABLE_AS_PRINTED) ||
      (nd->saturate != 0 && nd->saturate != 1))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "thrust: dimensionless groups out of range (mu, omega, diverge_chi > 0; "
                     "kappa, alpha_fwd, alpha_back, beta, a_s, gap >= 0 (a_s < 1 softening); "
                     "duty in (0, 1); known stop side, eq. (7) sign, table)");
  const double twopi = 6.283185307179586;
  bw_thrust_model m;
  m.m1 = 1.0;
  m.m2 = nd->mu;
  m.k1 = 1.0;
  m.k2 = nd->kappa;
  m.as = nd->a_s;
  m.sg = nd->eq7_sign == BW_THRUST_EQ7_SOFTENING ? 1.0 : -1.0;
  m.fmax = 1.0;
  m.fi = nd->beta;
  m.ffwd = nd->alpha_fwd;
  m.fback = nd->alpha_back;
  m.fpre = 0.0;
  m.xc = nd->gap;
  m.front = nd->stop_side == BW_THRUST_STOP_FRONT;
  m.saturate = nd->saturate;
  m.table = nd->table;
  m.period = twopi / nd->omega;
  m.ton = nd->duty * m.period;
  m.xdiv = nd->diverge_chi;
  return bw_thrust_run_model(&m, o, out, err, errlen);
}
