/* reduced/reduced.c — the reduced pipeline: the hybrid thrust model gives the
 * mean axial speed, the needle model turns it into a path (reduced.h) */
#include "reduced.h"

#include "kinematics_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bw_reduced_def bw_reduced_default(void) {
  bw_reduced_def d;
  memset(&d, 0, sizeof d);
  d.thrust = bw_thrust_default();
  d.needle = bw_needle_default();
  d.nroll = 1; /* psi = 0 from t = 0 */
  d.duration_s = 60.0;
  d.sample_hz = 1000.0;
  d.skip_cycles = 50;
  d.radius_m = 0.016;
  d.length_m = 0.2;
  d.constraint_length_m = 0.2;
  d.drag_source = "def";
  d.speed_m_s = NAN;
  d.bounded = 0;
  d.bounds = bw_needle_bounds_default();
  return d;
}

void bw_reduced_cycles(double duration_s, double freq_hz, int skip_cycles, int *cycles, int *skip) {
  int n = (int)ceil(duration_s * freq_hz - 1e-9);
  if (n < 1) n = 1;
  *cycles = n;
  *skip = skip_cycles < n ? skip_cycles : n - 1;
}


/* ---- the stroke-resolved pose model: the thrust model carries the body ---- */

typedef struct {
  const bw_reduced_def *d;
  bw_roll_def roll;           /* the tip's target */
  bw_roll_rotor_def rotor;    /* the tip on its hinge, the shell held */
  bw_roll_rotor_state rs;
  double R[9], p[3];          /* the body at the last read of the bounds */
  double t, s1, fwd;          /* the thrust model's time, position and forward sliding there */
  bw_stroke_row row;          /* the medium there */
  const double *times;        /* the samples */
  bw_needle_pose *np;
  int n, next;
  int stopped;                /* the axis left the bounds */
  int done;                   /* the run's duration reached */
  double t_end;               /* the run's duration, s */
  bw_needle_stop stop;
} stroke_run;

/* the body moved by the piece's twist (v, w) scaled by h in [0, 1] */
static void stroke_move(const double R0[9], const double p0[3], const double v[3], const double w[3],
                        double h, double R[9], double p[3]) {
  double dR[9], dp[3];
  bw_se3_exp(v, w, h, dR, dp);
  for (int k = 0; k < 3; ++k)
    p[k] = p0[k] + R0[3 * k] * dp[0] + R0[3 * k + 1] * dp[1] + R0[3 * k + 2] * dp[2];
  bw_mat3_mul(R0, dR, R);
  bw_kin_orthonormalise(R);
}

/* the medium at the present pose and roll (u->row) */
static bw_status stroke_read(stroke_run *u, char *err, size_t errlen) {
  bw_status st = u->d->stroke_row(u->d->stroke_user, u->p, u->R, u->rs.psi_rad, &u->row, err, errlen);
  if (st != BW_OK) return st;
  const bw_stroke_row *r = &u->row;
  int ok = r->fwd_n >= 0 && r->back_n >= 0 && isfinite(r->fwd_n) && isfinite(r->back_n) &&
           r->tip_resist_nm[0] >= 0 && r->tip_resist_nm[1] >= 0 && isfinite(r->tip_resist_nm[0]) &&
           isfinite(r->tip_resist_nm[1]) && isfinite(r->roll_per_m);
  for (int q = 0; q < 4 && ok; ++q) ok = isfinite(r->fwd[q]) && isfinite(r->back[q]);
  if (!ok)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "reduced run: the stroke row at t = %.9g s is not valid (bounds %g, %g N and the "
                     "tip's hold %g, %g N m must be finite and >= 0; the twists and the roll per metre "
                     "finite: fwd %g %g %g %g, back %g %g %g %g, roll %g rad/m)",
                     u->t, r->fwd_n, r->back_n, r->tip_resist_nm[0], r->tip_resist_nm[1], r->fwd[0],
                     r->fwd[1], r->fwd[2], r->fwd[3], r->back[0], r->back[1], r->back[2], r->back[3],
                     r->roll_per_m);
  u->rotor.tip_resist_nm[0] = u->row.tip_resist_nm[0];
  u->rotor.tip_resist_nm[1] = u->row.tip_resist_nm[1];
  return BW_OK;
}

/* The piece from the last read to t, in which the thrust model went from
 * (u->s1, u->fwd) to (s1, fwd): one screw motion of the body at the last
 * read's rows (a piece is at most stroke_dt_s long), the tip's rotor
 * stepped, the samples inside the piece placed along the screw, the
 * crossing of the bounds found by bisection on it. A piece past the run's
 * duration is cut there and the run is done (u->done) */
static bw_status stroke_advance(stroke_run *u, double t, double s1, double fwd, char *err,
                                size_t errlen) {
  if (!(t > u->t) || u->done || u->stopped) return BW_OK;
  if (u->t >= u->t_end) {
    u->done = 1; /* the last piece ended on the duration */
    return BW_OK;
  }
  const bw_reduced_def *d = u->d;
  const double lam = d->needle.table_scale;
  const double ds = s1 - u->s1, df = fmax(fwd - u->fwd, 0.0), db = fmax(df - ds, 0.0);
  const bw_stroke_row *r = &u->row;
  const double rho = r->roll_per_m;
  const double v[3] = {ds, lam * (r->fwd[0] * df + r->back[0] * db), lam * (r->fwd[1] * df + r->back[1] * db)};
  const double w[3] = {rho * df, lam * (r->fwd[2] * df + r->back[2] * db),
                       lam * (r->fwd[3] * df + r->back[3] * db)};
  /* the share of the piece inside the duration */
  const double h_end = t > u->t_end ? fmax(0.0, (u->t_end - u->t) / (t - u->t)) : 1.0;
  const double psi0 = u->rs.psi_rad;
  bw_status st = bw_roll_rotor_step(&u->rotor, &u->roll, &u->rs, h_end * (t - u->t), h_end * df, err, errlen);
  if (st != BW_OK) return st;
  const double psi1 = u->rs.psi_rad;
  double R[9], p[3], q[3], h = h_end;
  stroke_move(u->R, u->p, v, w, h_end, R, p);
  bw_needle_exit x = d->bounded ? bw_kin_outside(&d->bounds, R, p, q) : BW_NEEDLE_INSIDE;
  if (x != BW_NEEDLE_INSIDE) {
    double lo = 0.0, hi = h_end;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      stroke_move(u->R, u->p, v, w, mid, R, p);
      if (bw_kin_outside(&d->bounds, R, p, q) != BW_NEEDLE_INSIDE) hi = mid;
      else lo = mid;
    }
    h = hi;
    stroke_move(u->R, u->p, v, w, h, R, p);
    u->stop.exit = bw_kin_outside(&d->bounds, R, p, q);
    if (u->stop.exit == BW_NEEDLE_INSIDE) u->stop.exit = x;
    u->stop.t_s = u->t + h * (t - u->t);
    memcpy(u->stop.pos_m, q, sizeof q);
  }
  const double t_hi = u->t + h * (t - u->t);
  const double psi_hi = h_end > 0 ? psi0 + h / h_end * (psi1 - psi0) : psi0;
  for (; u->next < u->n && u->times[u->next] <= t_hi; ++u->next) {
    const double a = (u->times[u->next] - u->t) / (t - u->t);
    double Rs[9], ps[3];
    stroke_move(u->R, u->p, v, w, a, Rs, ps);
    bw_kin_fill_pose(Rs, ps, u->times[u->next], h > 0 ? psi0 + a / h * (psi_hi - psi0) : psi0, &u->np[u->next]);
  }
  memcpy(u->R, R, sizeof R);
  memcpy(u->p, p, sizeof p);
  u->s1 += h * ds, u->fwd += h * df, u->t = t_hi;
  if (h == 1.0) u->s1 = s1, u->fwd = fwd, u->t = t; /* no rounding on a whole piece */
  if (x != BW_NEEDLE_INSIDE) {
    u->stopped = 1;
    u->stop.nvalid = u->next;
    for (int i = u->next; i < u->n; ++i) bw_kin_fill_pose(R, p, u->times[i], psi_hi, &u->np[i]);
    u->next = u->n;
  } else if (h_end < 1.0) {
    u->done = 1;
  }
  return BW_OK;
}

/* bw_thrust_bounds_fn: the piece to t moves the body, then the medium is
 * read at the new pose */
static bw_status stroke_bounds(void *user, double t_s, double s1_m, double forward_m, double *fwd_n,
                               double *back_n, double *accel_m_s2, char *err, size_t errlen) {
  stroke_run *u = user;
  /* the thrust run ends at the crossing or the duration */
  if (u->stopped || u->done) return BW_EINTERRUPTED;
  bw_status st = stroke_advance(u, t_s, s1_m, forward_m, err, errlen);
  if (st == BW_OK && (u->stopped || u->done)) return BW_EINTERRUPTED;
  if (st == BW_OK) st = stroke_read(u, err, errlen);
  if (st != BW_OK) return st;
  *fwd_n = u->row.fwd_n;
  *back_n = u->row.back_n;
  *accel_m_s2 = -u->d->thrust.gravity_m_s2 * u->R[6]; /* g . e, e the axis */
  return BW_OK;
}

static bw_status stroke_start(const bw_reduced_def *d, const bw_kin_point *roll, int nroll,
                              const double *times, bw_needle_pose *np, int n, stroke_run *u,
                              char *err, size_t errlen) {
  memset(u, 0, sizeof *u);
  u->d = d;
  if (!(d->stroke_dt_s > 0 && isfinite(d->stroke_dt_s)))
    return bw_errorf(BW_EINPUT, err, errlen, "reduced run: stroke_dt_s = %g: must be > 0", d->stroke_dt_s);
  if (nroll > BW_ROLL_SCHEDULE_MAX)
    return bw_errorf(BW_EINPUT, err, errlen, "reduced run: %d roll points (at most %d)", nroll,
                     BW_ROLL_SCHEDULE_MAX);
  bw_roll_from_needle(&d->needle, roll, nroll, &u->roll);
  bw_status st = bw_roll_check(&u->roll, err, errlen);
  if (st == BW_OK) st = bw_tipmotor_check(&d->rotor.motor, err, errlen);
  if (st != BW_OK) return st;
  u->rotor = d->rotor;
  if (!(u->rotor.tip_inertia_kg_m2 > 0 && isfinite(u->rotor.tip_inertia_kg_m2)))
    return bw_errorf(BW_EINPUT, err, errlen, "reduced run: the tip's inertia %g kg m^2: must be > 0",
                     u->rotor.tip_inertia_kg_m2);
  /* the shell held: its roll is row_roll's */
  u->rotor.shell_inertia_kg_m2 = 1.0;
  u->rotor.shell_hold_nm[0] = u->rotor.shell_hold_nm[1] = INFINITY;
  bw_roll_rotor_start(&u->roll, &u->rs);
  double q0[4];
  bw_quat_normalize(d->needle.quat0, q0);
  bw_quat_to_mat(q0, u->R);
  memcpy(u->p, d->needle.pos0_m, sizeof u->p);
  u->times = times, u->np = np, u->n = n;
  u->t_end = d->duration_s;
  u->stop.exit = BW_NEEDLE_INSIDE;
  u->stop.nvalid = n;
  u->stop.t_s = n > 0 ? times[n - 1] : 0.0;
  double q[3];
  if (d->bounded && bw_kin_outside(&d->bounds, u->R, u->p, q) != BW_NEEDLE_INSIDE)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "reduced run: the start pose is outside (point (%g, %g, %g) m above the surface "
                     "or out of the container)",
                     q[0], q[1], q[2]);
  for (; u->next < n && times[u->next] <= 0.0; ++u->next)
    bw_kin_fill_pose(u->R, u->p, times[u->next], u->rs.psi_rad, &np[u->next]);
  return BW_OK;
}

bw_status bw_reduced_run(const bw_reduced_def *d, bw_traj *traj, bw_run_summary *sum, char *err,
                         size_t errlen) {
  double wall0 = bw_wall_time();
  memset(sum, 0, sizeof *sum);
  memset(traj, 0, sizeof *traj);
  sum->model = "reduced";
  sum->duration_s = d->duration_s;
  sum->drag_source = d->drag_source;
  const bw_thrust_def td = d->thrust;
  sum->drag_fwd_n = td.drag_fwd_n;
  sum->drag_back_n = td.drag_back_n;
  const bw_kin_point zero = {0.0, 0.0};
  const bw_kin_point *roll = d->nroll > 0 && d->roll ? d->roll : &zero;
  int nroll = d->nroll > 0 && d->roll ? d->nroll : 1;
  if (!(d->duration_s > 0) || !(d->sample_hz > 0) || d->skip_cycles < 0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "reduced run: duration_s and sample_hz must be > 0, skip_cycles >= 0");
  bw_status st = bw_thrust_validate(&td, err, errlen);
  if (st != BW_OK) return st;

  /* thrust model over whole cycles covering the duration */
  int ncyc, nskip;
  bw_reduced_cycles(d->duration_s, td.freq_hz, d->skip_cycles, &ncyc, &nskip);
  int n = (int)floor(d->duration_s * d->sample_hz + 1e-9) + 1;
  st = bw_traj_alloc(traj, n, err, errlen);
  if (st != BW_OK) return st;
  bw_thrust_sample *ts = malloc(sizeof *ts * (size_t)n);
  double *times = malloc(sizeof *times * (size_t)n);
  bw_needle_pose *np = malloc(sizeof *np * (size_t)n);
  if (!ts || !times || !np) {
    free(ts), free(times), free(np);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d samples", n);
  }
  for (int i = 0; i < n; ++i) times[i] = i / d->sample_hz;
  const int strokes = d->stroke_row != NULL;
  stroke_run *u = strokes ? malloc(sizeof *u) : NULL;
  if (strokes && (!u || (st = stroke_start(d, roll, nroll, times, np, n, u, err, errlen)) != BW_OK)) {
    if (!u) st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    free(u), free(ts), free(times), free(np);
    return st;
  }
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = ncyc;
  o.skip_cycles = nskip;
  o.sample_hz = d->sample_hz;
  o.samples = ts;
  o.sample_cap = (size_t)n;
  o.stop = d->stop;
  if (strokes) {
    o.bounds = stroke_bounds;
    o.bounds_user = u;
    o.bounds_dt_s = d->stroke_dt_s;
  }
  bw_thrust_summary th;
  st = bw_thrust_run(&td, &o, &th, err, errlen);
  if (strokes && st == BW_EINTERRUPTED && (u->stopped || u->done)) st = BW_OK; /* its own end */
  if (strokes && !u->stopped && (st == BW_OK || st == BW_EDIVERGED)) {
    /* the last piece, to the duration (diverged: the samples after the
     * last good piece hold its pose, and the run keeps them up to the
     * divergence) */
    if (st == BW_OK && !u->done) st = stroke_advance(u, th.t_end_s, th.s1, th.forward_m, err, errlen);
    for (; u->next < n; ++u->next)
      bw_kin_fill_pose(u->R, u->p, times[u->next], u->rs.psi_rad, &np[u->next]);
  }
  sum->steps = (long)th.events;
  if (st == BW_EDIVERGED) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err);
  } else if (st != BW_OK) {
    sum->interrupted = st == BW_EINTERRUPTED;
    free(u), free(ts), free(times), free(np);
    return st;
  }
  double v = sum->diverged ? 0.0 : isnan(d->speed_m_s) ? th.mean_velocity_m_s : d->speed_m_s;
  sum->thrust_mean_velocity_m_s = sum->diverged ? NAN : th.mean_velocity_m_s;
  int nvalid = (int)(th.samples < (size_t)n ? th.samples : (size_t)n);
  /* a stroke-resolved run ends its thrust run at the crossing (the samples
   * stop there, below) or at the duration, its own samples all placed */
  if (strokes && (u->stopped || u->done)) nvalid = n;
  if (!sum->diverged && nvalid < n)
    bw_run_warn(sum, BW_WARN_SAMPLES, n - nvalid, nvalid / d->sample_hz,
                "the thrust model gave %d of the %d samples of the duration", nvalid, n);
  n = nvalid;

  bw_needle_def nd = d->needle;
  nd.speed_m_s = v;
  bw_needle_stop stop;
  if (strokes) {
    stop = u->stop;
    if (sum->diverged) {
      stop.nvalid = n; /* the samples up to the divergence (above) */
      st = BW_OK;      /* the summary says it diverged, and the run returns BW_EDIVERGED */
    }
  } else {
    st = bw_needle_sample_bounded(&nd, d->bounded ? &d->bounds : NULL, roll, nroll, times, n, np,
                                  &stop, err, errlen);
  }
  if (st != BW_OK) {
    free(u), free(ts), free(times), free(np);
    return st;
  }
  if (d->bounded && stop.exit != BW_NEEDLE_INSIDE) {
    /* the samples up to the crossing, then one at the crossing itself */
    sum->stopped = 1;
    sum->stop_kind = stop.exit == BW_NEEDLE_BREACHED ? BW_STOP_BREACHED : BW_STOP_LEFT_CONTAINER;
    snprintf(sum->stop_msg, sizeof sum->stop_msg, "%s at t = %.6g s (axis point at (%.4g, %.4g, %.4g) m)",
             stop.exit == BW_NEEDLE_BREACHED ? "breached the surface" : "left the container",
             stop.t_s, stop.pos_m[0], stop.pos_m[1], stop.pos_m[2]);
    if (stop.nvalid < n) {
      times[stop.nvalid] = stop.t_s;
      np[stop.nvalid].t_s = stop.t_s;
      n = stop.nvalid + 1;
    }
  }
  /* the thrust model's samples: a stroke-resolved run ends at the crossing
   * or the duration, and a sample after the thrust model's last (at most a
   * piece later) holds its last */
  const int nts = (int)(th.samples < (size_t)n ? th.samples : (size_t)n);
  for (int i = nts; i < n; ++i) {
    if (nts > 0) ts[i] = ts[nts - 1];
    else memset(&ts[i], 0, sizeof ts[i]);
  }
  for (int i = 0; i < n; ++i) {
    traj->t[i] = times[i];
    memcpy(&traj->pos[3 * i], np[i].pos_m, sizeof np[i].pos_m);
    memcpy(&traj->quat[4 * i], np[i].quat, sizeof np[i].quat);
    traj->rpy[3 * i] = np[i].roll_rad;
    traj->rpy[3 * i + 1] = np[i].pitch_rad;
    traj->rpy[3 * i + 2] = np[i].yaw_rad;
    traj->psi[i] = np[i].psi_rad;
    traj->s_rel[i] = ts[i].s2 - ts[i].s1;
    traj->v_axial[i] = ts[i].v1;
    traj->f_solenoid[i] = ts[i].force;
    traj->state[i] = (int)ts[i].state;
  }
  traj->n = n;
  free(ts), free(times), free(np);
  const double t_end = n > 0 ? traj->t[n - 1] : 0;
  sum->net_displacement_m = v * t_end;
  if (strokes) {
    /* the thrust model's own sliding to the end or the crossing */
    sum->net_displacement_m = u->s1;
    v = u->t > 0 ? u->s1 / u->t : 0.0;
    if (!sum->diverged) sum->thrust_mean_velocity_m_s = v;
    nd.start_gain = NULL;
  }
  free(u);
  /* the first stroke's profile: its intervals' excess over the mean speed */
  for (int k = 0; nd.start_gain && k < nd.nstart && k * nd.start_dt_s < t_end; ++k)
    sum->net_displacement_m +=
        (nd.start_gain[k] - 1.0) * v * fmin(nd.start_dt_s, t_end - k * nd.start_dt_s);
  sum->mean_axial_speed_m_s = v;
  bw_run_finish_summary(traj, sum);
  /* the reduced model's swept soil: the shell's cross-section along the path */
  sum->disturbed_volume_m3 = BW_PI * d->radius_m * d->radius_m * (sum->path_length_m + d->length_m);
  st = bw_run_fit_segments(roll, nroll, nd.mode != BW_NEEDLE_ROLL_HOLD, d->constraint_length_m, traj,
                           sum, err, errlen);
  sum->wall_time_s = bw_wall_time() - wall0;
  sum->realtime_factor = sum->wall_time_s > 0 ? d->duration_s / sum->wall_time_s : INFINITY;
  if (st != BW_OK) return st;
  if (sum->diverged) return bw_errorf(BW_EDIVERGED, err, errlen, "%s", sum->diverged_msg);
  return BW_OK;
}
