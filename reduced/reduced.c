/* reduced/reduced.c — the reduced pipeline: the hybrid thrust model gives the
 * mean axial speed, the needle model turns it into a path (reduced.h) */
#include "reduced.h"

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
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = ncyc;
  o.skip_cycles = nskip;
  o.sample_hz = d->sample_hz;
  o.samples = ts;
  o.sample_cap = (size_t)n;
  o.stop = d->stop;
  bw_thrust_summary th;
  st = bw_thrust_run(&td, &o, &th, err, errlen);
  sum->steps = (long)th.events;
  if (st == BW_EDIVERGED) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err);
  } else if (st != BW_OK) {
    sum->interrupted = st == BW_EINTERRUPTED;
    free(ts), free(times), free(np);
    return st;
  }
  double v = sum->diverged ? 0.0 : isnan(d->speed_m_s) ? th.mean_velocity_m_s : d->speed_m_s;
  sum->thrust_mean_velocity_m_s = sum->diverged ? NAN : th.mean_velocity_m_s;
  int nvalid = (int)(th.samples < (size_t)n ? th.samples : (size_t)n);
  if (!sum->diverged && nvalid < n)
    bw_run_warn(sum, BW_WARN_SAMPLES, n - nvalid, nvalid / d->sample_hz,
                "the thrust model gave %d of the %d samples of the duration", nvalid, n);
  n = nvalid;

  bw_needle_def nd = d->needle;
  nd.speed_m_s = v;
  for (int i = 0; i < n; ++i) times[i] = i / d->sample_hz;
  bw_needle_stop stop;
  st = bw_needle_sample_bounded(&nd, d->bounded ? &d->bounds : NULL, roll, nroll, times, n, np,
                                &stop, err, errlen);
  if (st != BW_OK) {
    free(ts), free(times), free(np);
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
