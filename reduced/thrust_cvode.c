/* reduced/thrust_cvode.c — the thrust model integrated by SUNDIALS CVODE (Adams,
 * fixed-point iteration) with CVodeRootInit for the same events as the exact
 * integrator: an independent cross-check and the speed baseline. Its
 * right-hand side and mode logic are written separately from thrust.c; only
 * the compiled parameters (thrust_internal.h) are shared. */
#include <math.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "thrust_internal.h"

enum { R_REL, R_STOP, R_SAT0, R_SAT1, R_FWD, R_BACK, R_SHELL, NROOT };

/* what stays fixed between two events */
typedef struct {
  const bw_thrust_model *m;
  int eta;
  int J;       /* impact spring engaged */
  int clamp;   /* 0 linear, 1 F = F_max, 2 F = 0 */
  int sh, in;  /* shell 0/+-1 (stuck / sliding), inner 0/+-1 (stuck / sign of v1 - v2) */
} cv_piece;

static int cv_sign(double v) { return (v > 0.0) - (v < 0.0); }

/* spring + solenoid force on the shell at x in the piece's region */
static double cv_internal(const cv_piece *p, double x) {
  const bw_thrust_model *m = p->m;
  double f = -m->k1 * x + m->fpre;
  if (p->J) f -= m->k2 * (m->front ? x + m->xc : x - m->xc);
  if (p->eta) f += p->clamp == 0 ? m->fmax + m->sg * m->as * x : (p->clamp == 1 ? m->fmax : 0.0);
  return f;
}

/* region flags at x; on a breakpoint the side is where x is heading (dir) */
static void cv_region(cv_piece *p, double x, int dir) {
  const bw_thrust_model *m = p->m;
  if (m->front)
    p->J = x < -m->xc || (x == -m->xc && dir < 0);
  else
    p->J = x > m->xc || (x == m->xc && dir > 0);
  p->clamp = 0;
  if (p->eta && m->saturate && m->as > 0.0) {
    /* F_max + sg alpha_s x above F_max on the side sg x > 0, below 0 past xl */
    const double xl = bw_thrust_zero_force_x(m);
    const int s = m->sg > 0.0 ? 1 : -1;
    if (s * x > 0.0 || (x == 0.0 && s * dir > 0))
      p->clamp = 1;
    else if (s * x < s * xl || (x == xl && s * dir < 0))
      p->clamp = 2;
  }
}

static int cv_rhs(sunrealtype t, N_Vector yv, N_Vector ydot, void *user) {
  (void)t;
  const cv_piece *p = (const cv_piece *)user;
  const bw_thrust_model *m = p->m;
  const double *y = N_VGetArrayPointer(yv);
  double *f = N_VGetArrayPointer(ydot);
  const double x = y[0] - y[1];
  const double Fint = cv_internal(p, x);
  const double drag = p->sh > 0 ? m->ffwd : m->fback;
  f[0] = p->sh != 0 ? y[2] : 0.0;
  f[1] = (p->sh != 0 || p->in != 0) ? y[3] : 0.0;
  if (p->sh == 0 && p->in == 0) {
    f[2] = f[3] = 0.0;
  } else if (p->sh == 0) {
    f[2] = 0.0;
    f[3] = (-Fint + p->in * m->fi) / m->m2;
  } else if (p->in == 0) {
    f[2] = f[3] = -p->sh * drag / (m->m1 + m->m2);
  } else {
    f[2] = (Fint - p->in * m->fi - p->sh * drag) / m->m1;
    f[3] = (-Fint + p->in * m->fi) / m->m2;
  }
  return 0;
}

static int cv_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user) {
  (void)t;
  const cv_piece *p = (const cv_piece *)user;
  const bw_thrust_model *m = p->m;
  const double *y = N_VGetArrayPointer(yv);
  const double x = y[0] - y[1];
  for (int i = 0; i < NROOT; ++i) g[i] = 1.0;
  if (p->in != 0) {
    g[R_REL] = y[2] - y[3];
    g[R_STOP] = m->front ? x + m->xc : x - m->xc;
    if (p->eta && m->saturate && m->as > 0.0) {
      g[R_SAT0] = x;
      g[R_SAT1] = x - bw_thrust_zero_force_x(m);
    }
  }
  if (p->sh == 0 && p->in != 0) {
    const double push = cv_internal(p, x) - p->in * m->fi;
    g[R_FWD] = push - m->ffwd;
    g[R_BACK] = push + m->fback;
  }
  if (p->sh != 0) g[R_SHELL] = y[2];
  return 0;
}

/* consistent stick/slip combination at (x, v1, v1 - v2): unique, or an error.
 * force_dir != 0: the stuck shell's load has just passed a bound that way. */
static bw_status cv_choose(cv_piece *p, double t, double x, double v1, double rel,
                           int force_dir, char *err, size_t errlen) {
  const bw_thrust_model *m = p->m;
  const double M = m->m1 + m->m2;
  const double Fint = cv_internal(p, x);
  int nok = 0, best_sh = 0, best_in = 0;
  for (int sh = -1; sh <= 1; ++sh) {
    if (v1 != 0.0 && sh != cv_sign(v1)) continue;
    for (int in = -1; in <= 1; ++in) {
      if (rel != 0.0 && in != cv_sign(rel)) continue;
      double a1, a2, hold_shell = 0.0, hold_inner = 0.0;
      const double drag = sh > 0 ? m->ffwd : m->fback;
      /* accelerations with the constraint forces the candidate implies */
      if (sh == 0 && in == 0) {
        a1 = a2 = 0.0;
        hold_inner = Fint; /* friction force the inner contact must supply */
        hold_shell = 0.0;
      } else if (sh == 0) {
        a1 = 0.0;
        a2 = (-Fint + in * m->fi) / m->m2;
        hold_shell = -(Fint - in * m->fi);
      } else if (in == 0) {
        a1 = a2 = -sh * drag / M;
        hold_inner = m->m2 * a2 + Fint;
      } else {
        a1 = (Fint - in * m->fi - sh * drag) / m->m1;
        a2 = (-Fint + in * m->fi) / m->m2;
      }
      int ok = 1;
      if (sh == 0)
        ok = force_dir == 0 && hold_shell >= -m->ffwd && hold_shell <= m->fback;
      else if (v1 == 0.0)
        ok = force_dir != 0 ? sh == force_dir : sh * a1 > 0.0;
      if (in == 0)
        ok = ok && fabs(hold_inner) <= m->fi;
      else if (rel == 0.0)
        ok = ok && in * (a1 - a2) > 0.0;
      if (ok) {
        ++nok;
        best_sh = sh;
        best_in = in;
      }
    }
  }
  if (nok != 1)
    return bw_errorf(BW_ESOLVER, err, errlen,
                     "thrust (cvode): %d consistent modes at t = %.17g s (x = %.17g m)", nok, t,
                     x);
  p->sh = best_sh;
  p->in = best_in;
  return BW_OK;
}

/* Table I at a velocity zero: make the contacts of the state it names hold
 * (as printed, Slip-Slip names the other contact: the shell is stopped by the
 * medium, or the inner mass locks to the shell with the pair's momentum) */
static void cv_table(const bw_thrust_model *m, bw_thrust_state from, int kind, double *y) {
  const bw_thrust_state to =
      bw_thrust_table_target(m->table, from, kind == BW_THRUST_EV_SHELL_ZERO);
  if (to == BW_THRUST_STICK_SLIP || to == BW_THRUST_STICK_STICK) y[2] = 0.0;
  if (to == BW_THRUST_SLIP_STICK) y[2] = y[3] = (m->m1 * y[2] + m->m2 * y[3]) / (m->m1 + m->m2);
  if (to == BW_THRUST_STICK_STICK) y[3] = 0.0;
}

/* put x = y0 - y1 on the breakpoint b, or the nearest double past it in the
 * direction of motion, so that the region is the one being entered */
static void cv_snap(double *y, double b) {
  const int dir = cv_sign(y[2] - y[3]);
  y[1] = y[0] - b;
  for (int i = 0; i < 8 && dir != 0 && (dir > 0 ? y[0] - y[1] < b : y[0] - y[1] > b); ++i)
    y[1] = nextafter(y[1], dir > 0 ? -INFINITY : INFINITY);
}

static bw_thrust_state cv_state(const cv_piece *p) {
  return (bw_thrust_state)((p->sh != 0) | ((p->in != 0) << 1));
}

static void cv_sample(const bw_thrust_run_opts *o, size_t i, double t, const double *y,
                      const cv_piece *p) {
  if (!o->samples || i >= o->sample_cap) return;
  bw_thrust_sample *sp = &o->samples[i];
  const double x = y[0] - y[1];
  sp->t = t;
  sp->s1 = y[0];
  sp->s2 = y[1];
  sp->v1 = y[2];
  sp->v2 = y[3];
  const bw_thrust_model *m = p->m;
  sp->force = !p->eta ? 0.0
              : p->clamp == 0 ? m->fmax + m->sg * m->as * x
              : p->clamp == 1 ? m->fmax
                              : 0.0;
  sp->state = cv_state(p);
}

bw_status bw_thrust_run_model_cvode(const bw_thrust_model *m, const bw_thrust_run_opts *o,
                                    bw_thrust_summary *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  out->diverge_time_s = NAN;
  bw_status st = bw_thrust_check_opts(o, err, errlen);
  if (st == BW_OK && o->bounds)
    st = bw_errorf(BW_EINPUT, err, errlen, "thrust: moving bounds are the exact integrator's only");
  if (st != BW_OK) return st;

  SUNContext ctx = NULL;
  if (SUNContext_Create(NULL, &ctx) != 0)
    return bw_errorf(BW_ESOLVER, err, errlen, "thrust (cvode): SUNContext_Create failed");
  N_Vector yv = N_VNew_Serial(4, ctx);
  N_Vector atol = N_VNew_Serial(4, ctx);
  void *mem = CVodeCreate(CV_ADAMS, ctx);
  SUNNonlinearSolver nls = yv ? SUNNonlinSol_FixedPoint(yv, 0, ctx) : NULL;
  if (!yv || !atol || !mem || !nls) {
    st = bw_errorf(BW_ENOMEM, err, errlen, "thrust (cvode): allocation failed");
    goto done;
  }
  double *y = N_VGetArrayPointer(yv);
  /* absolute tolerances from the model's length scale (static deflection) */
  const double xs = (m->fmax + m->fi + m->ffwd + m->fback) / m->k1;
  const double wn = sqrt(m->k1 / m->m1);
  double *at = N_VGetArrayPointer(atol);
  at[0] = at[1] = 1e-3 * o->rtol * xs;
  at[2] = at[3] = 1e-3 * o->rtol * xs * wn;
  y[0] = y[1] = y[2] = y[3] = 0.0;

  cv_piece p;
  memset(&p, 0, sizeof p);
  p.m = m;
  p.eta = 1;
  if (CVodeInit(mem, cv_rhs, 0.0, yv) != CV_SUCCESS || CVodeSVtolerances(mem, o->rtol, atol) ||
      CVodeSetUserData(mem, &p) || CVodeSetNonlinearSolver(mem, nls) ||
      CVodeSetMaxNumSteps(mem, 1000000) || CVodeRootInit(mem, NROOT, cv_roots) ||
      CVodeSetMaxErrTestFails(mem, 50)) {
    st = bw_errorf(BW_ESOLVER, err, errlen, "thrust (cvode): setup failed");
    goto done;
  }
  const double T = m->period, t_end = (double)o->cycles * T;
  const double t_skip = (double)o->skip_cycles * T;
  const double hz = o->sample_hz;
  const size_t nsamp = hz > 0.0 ? (size_t)floor(t_end * hz * (1.0 + 1e-12)) + 1 : 0;
  size_t isamp = 0;
  long edge = 1;
  double t = 0.0, s1_skip = 0.0, frac[4] = {0, 0, 0, 0}, t_piece = 0.0;
  int measuring = o->skip_cycles == 0;
  long since_edge = 0;
  int locks = 0;

  cv_region(&p, 0.0, 0);
  st = cv_choose(&p, 0.0, 0.0, 0.0, 0.0, 0, err, errlen);
  if (st != BW_OK) goto done;
  cv_region(&p, 0.0, p.in);

  for (;;) {
    const double t_edge = (double)(edge / 2) * T + ((edge & 1) ? m->ton : 0.0);
    const double t_stop = t_edge < t_end ? t_edge : t_end;
    CVodeSetStopTime(mem, t_stop);
    const double tsamp = isamp < nsamp ? (double)isamp / hz : INFINITY;
    /* a grid point at the current time (after any event there), or closer to
       it than CVODE can step: the state moves by ~|v| 1e-12 T in between */
    if (tsamp <= t + 1e-12 * T) {
      cv_sample(o, isamp++, tsamp, y, &p);
      continue;
    }
    const double tout = tsamp < t_stop ? tsamp : t_stop;
    double tret = t;
    const int flag = CVode(mem, tout, yv, &tret, CV_NORMAL);
    if (flag < 0) {
      st = bw_errorf(BW_ESOLVER, err, errlen, "thrust (cvode): CVode failed (%d) at t = %g",
                     flag, tret);
      break;
    }
    if (flag == CV_SUCCESS && tout < t_stop) { /* reached a grid point before the edge */
      cv_sample(o, isamp++, tsamp, y, &p);
      t = tret;
      continue;
    }
    /* an event: a root or the square-wave edge */
    if (measuring) frac[cv_state(&p)] += tret - t_piece;
    t_piece = tret;
    t = tret;
    const bw_thrust_state before = cv_state(&p);
    int kind = BW_THRUST_EV_ETA, dir = 0;
    if (flag == CV_ROOT_RETURN) {
      int rf[NROOT];
      CVodeGetRootInfo(mem, rf);
      int which = -1;
      for (int i = 0; i < NROOT; ++i)
        if (rf[i] != 0) {
          which = i;
          break;
        }
      switch (which) {
        case R_REL:
          kind = BW_THRUST_EV_REL_ZERO;
          y[2] = y[3] = p.sh == 0 ? 0.0 : (m->m1 * y[2] + m->m2 * y[3]) / (m->m1 + m->m2);
          if (p.in == 0) y[3] = y[2];
          break;
        case R_STOP:
          kind = BW_THRUST_EV_STOP;
          cv_snap(y, m->front ? -m->xc : m->xc);
          break;
        case R_SAT0:
        case R_SAT1:
          kind = BW_THRUST_EV_SATURATION;
          cv_snap(y, which == R_SAT0 ? 0.0 : bw_thrust_zero_force_x(m));
          break;
        case R_FWD:
        case R_BACK:
          kind = BW_THRUST_EV_BOUND;
          dir = which == R_FWD ? 1 : -1;
          break;
        case R_SHELL:
          kind = BW_THRUST_EV_SHELL_ZERO;
          y[2] = 0.0;
          if (p.in == 0) y[3] = 0.0;
          break;
        default:
          break;
      }
      if (kind == BW_THRUST_EV_REL_ZERO || kind == BW_THRUST_EV_SHELL_ZERO)
        cv_table(m, cv_state(&p), kind, y);
    } else {
      if (t_stop >= t_end) break;
      p.eta = !p.eta;
      ++edge;
      if (p.eta && !measuring && fabs(t - t_skip) <= 1e-9 * T) {
        measuring = 1;
        s1_skip = y[0];
      }
    }
    if (!(isfinite(y[0]) && isfinite(y[1]) && isfinite(y[2]) && isfinite(y[3])) ||
        fabs(y[0] - y[1]) > m->xdiv) {
      out->diverged = 1;
      out->diverge_time_s = t;
      st = bw_errorf(BW_EDIVERGED, err, errlen, "thrust (cvode): diverged at t = %.9g s", t);
      break;
    }
    since_edge = kind == BW_THRUST_EV_ETA ? 0 : since_edge + 1;
    if (since_edge > 100000) {
      st = bw_errorf(BW_ESOLVER, err, errlen,
                     "thrust (cvode): more than 100000 events in one half-period at t = %g%s", t,
                     m->table == BW_THRUST_TABLE_AS_PRINTED ? " (Table I as printed)" : "");
      break;
    }
    const double x = y[0] - y[1], rel = y[2] - y[3];
    cv_region(&p, x, cv_sign(rel));
    st = cv_choose(&p, t, x, y[2], rel, dir, err, errlen);
    if (st != BW_OK) break;
    /* a printed cell (Slip-Slip, a velocity zero) whose stuck contact did not hold */
    locks = (kind == BW_THRUST_EV_SHELL_ZERO || kind == BW_THRUST_EV_REL_ZERO) &&
                    before == BW_THRUST_SLIP_SLIP && m->table == BW_THRUST_TABLE_AS_PRINTED &&
                    p.sh != 0 && p.in != 0
                ? locks + 1
                : 0;
    if (locks > BW_THRUST_PRINTED_LOCKS) {
      st = bw_errorf(BW_ESOLVER, err, errlen,
                     "thrust (cvode): Table I as printed has no next state at t = %.17g s: "
                     "the contact the printed cell stops cannot hold, and the cell applies "
                     "again and again (the arrests accumulate)",
                     t);
      break;
    }
    int hd = cv_sign(rel);
    if (hd == 0) hd = p.in;
    cv_region(&p, x, hd);
    if (out->events < o->event_cap && o->events) {
      bw_thrust_event *e = &o->events[out->events];
      e->t = t;
      e->kind = (bw_thrust_event_kind)kind;
      e->before = before;
      e->after = cv_state(&p);
    }
    ++out->events;
    if (CVodeReInit(mem, t, yv) != CV_SUCCESS) {
      st = bw_errorf(BW_ESOLVER, err, errlen, "thrust (cvode): CVodeReInit failed");
      break;
    }
  }
  if (st == BW_OK) {
    if (measuring) frac[cv_state(&p)] += t - t_piece;
    for (; isamp < nsamp; ++isamp) cv_sample(o, isamp, (double)isamp / hz, y, &p);
  }
  out->samples = isamp;
  out->t_end_s = t;
  out->s1 = y[0];
  out->s2 = y[1];
  out->v1 = y[2];
  out->v2 = y[3];
  out->state = cv_state(&p);
  out->net_displacement_m = y[0];
  out->mean_velocity_m_s = st == BW_OK ? (y[0] - s1_skip) / (t_end - t_skip) : NAN;
  for (int i = 0; i < 4; ++i) out->state_fraction[i] = frac[i] / (t_end - t_skip);

done:
  if (nls) SUNNonlinSolFree(nls);
  if (mem) CVodeFree(&mem);
  if (atol) N_VDestroy(atol);
  if (yv) N_VDestroy(yv);
  if (ctx) SUNContext_Free(&ctx);
  return st;
}

bw_status bw_thrust_run_cvode(const bw_thrust_def *d, const bw_thrust_run_opts *o,
                              bw_thrust_summary *out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "thrust: no summary given");
  memset(out, 0, sizeof *out);
  out->diverge_time_s = NAN;
  bw_thrust_model m;
  bw_status st = bw_thrust_model_from_def(d, &m, err, errlen);
  if (st != BW_OK) return st;
  return bw_thrust_run_model_cvode(&m, o, out, err, errlen);
}
