/* cosim/models.c — scenario -> model defs, and the reduced pipeline */
#define _POSIX_C_SOURCE 200809L
#include "models.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"


bw_status bw_spec_thrust_def(const bw_spec *s, bw_thrust_def *d, const char **drag_source,
                             char *err, size_t errlen) {
  *d = bw_thrust_default();
  d->shell_mass_kg = s->robot.shell_mass_kg;
  d->inner_mass_kg = s->robot.inner_mass_kg;
  d->inner_friction = s->robot.inner_friction;
  d->spring_n_m = s->robot.spring_n_m;
  d->impact_spring_n_m = s->robot.impact_spring_n_m;
  d->impact_gap_m = s->robot.impact_gap_m;
  d->stop_side = s->robot.stop_side == BW_STOP_FRONT ? BW_THRUST_STOP_FRONT : BW_THRUST_STOP_REAR;
  d->freq_hz = s->actuator.freq_hz;
  d->fmax_n = s->actuator.fmax_n;
  d->duty = s->actuator.duty;
  d->solenoid_coeff_n_m = s->actuator.solenoid_coeff_n_m;
  d->saturate = s->actuator.saturate;
  d->gravity_m_s2 = s->medium.gravity_m_s2;
  /* the paper's f1: the medium law's axial resistance at the robot's depth */
  double f1 = bw_thrust_cylinder_drag(s->medium.friction, s->medium.gamma,
                                      s->medium.density_kg_m3, s->medium.gravity_m_s2,
                                      s->robot.depth_m, s->robot.radius_m, s->robot.length_m);
  const char *src = "paper law, buried flat-ended cylinder (closed form)";
  d->drag_fwd_n = isnan(s->reduced.drag_fwd_n) ? f1 : s->reduced.drag_fwd_n;
  d->drag_back_n = isnan(s->reduced.drag_back_n) ? f1 : s->reduced.drag_back_n;
  if (!isnan(s->reduced.drag_fwd_n) || !isnan(s->reduced.drag_back_n)) src = "scenario (reduced.drag_*)";
  if (drag_source) *drag_source = src;
  if (d->duty >= 1.0)
    return bw_spec_key_error(s, "actuator", "duty", err, errlen,
                             "the thrust model needs a duty below 1 (a square wave with an off phase)");
  return bw_thrust_validate(d, err, errlen);
}

bw_status bw_spec_roll_schedule(const bw_spec *s, bw_kin_point *pts, int cap, int *n, char *err,
                                size_t errlen) {
  *n = 0;
  const char *p = s->steering.schedule;
  while (isspace((unsigned char)*p)) ++p;
  if (!*p) {
    pts[0].t_s = 0;
    pts[0].value = s->steering.roll_deg * BW_DEG;
    *n = 1;
    return BW_OK;
  }
  while (*p) {
    char *end;
    double t = strtod(p, &end);
    if (end == p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no time)", *n + 1);
    p = end;
    while (isspace((unsigned char)*p)) ++p;
    if (*p != ':')
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no ':')", *n + 1);
    ++p;
    double a = strtod(p, &end);
    if (end == p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no angle)", *n + 1);
    p = end;
    while (isspace((unsigned char)*p)) ++p;
    if (*p == ',') ++p;
    else if (*p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected ',' between entries (after entry %d)", *n + 1);
    while (isspace((unsigned char)*p)) ++p;
    if (!isfinite(t) || !isfinite(a) || t < 0)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "entry %d: times must be finite and >= 0, angles finite", *n + 1);
    if (*n > 0 && !(t > pts[*n - 1].t_s))
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "entry %d: times must increase", *n + 1);
    if (*n == cap)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen, "more than %d entries", cap);
    pts[*n].t_s = t;
    pts[*n].value = a * BW_DEG;
    ++*n;
  }
  return BW_OK;
}

bw_status bw_spec_needle_def(const bw_spec *s, double speed_m_s, bw_needle_def *d, char *err,
                             size_t errlen) {
  *d = bw_needle_default();
  d->curvature_per_m = tan(s->steering.phi0_deg * BW_DEG) / s->robot.constraint_length_m;
  d->speed_m_s = speed_m_s;
  d->pos0_m[0] = 0;
  d->pos0_m[1] = 0;
  d->pos0_m[2] = -s->robot.depth_m;
  if (s->steering.spin_period_s > 0 && s->steering.spin_deg_s != 0)
    return bw_spec_key_error(s, "steering", "spin_period_s", err, errlen,
                             "duty-cycled spinning and steering.spin_deg_s exclude each other");
  if (s->steering.spin_period_s > 0) {
    d->mode = BW_NEEDLE_ROLL_DUTY;
    d->duty_period_s = s->steering.spin_period_s;
    d->duty = s->steering.spin_duty;
  } else if (s->steering.spin_deg_s != 0) {
    d->mode = BW_NEEDLE_ROLL_SPIN;
    d->spin_rate_rad_s = s->steering.spin_deg_s * BW_DEG;
  }
  return BW_OK;
}

bw_status bw_reduced_run(const bw_spec *s, bw_traj *traj, bw_run_summary *sum, char *err,
                         size_t errlen) {
  double wall0 = bw_wall_time();
  memset(sum, 0, sizeof *sum);
  sum->model = "reduced";
  sum->duration_s = s->sim.duration_s;
  bw_thrust_def td;
  bw_status st = bw_spec_thrust_def(s, &td, &sum->drag_source, err, errlen);
  if (st != BW_OK) return st;
  sum->drag_fwd_n = td.drag_fwd_n;
  sum->drag_back_n = td.drag_back_n;
  bw_kin_point roll[256];
  int nroll;
  st = bw_spec_roll_schedule(s, roll, 256, &nroll, err, errlen);
  if (st != BW_OK) return st;

  /* thrust model over whole cycles covering the duration */
  int ncyc = (int)ceil(s->sim.duration_s * td.freq_hz - 1e-9);
  if (ncyc < 1) ncyc = 1;
  int n = (int)floor(s->sim.duration_s * s->sim.sample_hz + 1e-9) + 1;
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
  o.skip_cycles = s->sim.skip_cycles < ncyc ? s->sim.skip_cycles : ncyc - 1;
  o.sample_hz = s->sim.sample_hz;
  o.samples = ts;
  o.sample_cap = (size_t)n;
  bw_thrust_summary th;
  st = bw_thrust_run(&td, &o, &th, err, errlen);
  sum->steps = (long)th.events;
  if (st == BW_EDIVERGED) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err);
  } else if (st != BW_OK) {
    free(ts), free(times), free(np);
    return st;
  }
  double v = sum->diverged ? 0.0 : th.mean_velocity_m_s;
  sum->thrust_mean_velocity_m_s = sum->diverged ? NAN : v;
  int nvalid = (int)(th.samples < (size_t)n ? th.samples : (size_t)n);
  if (sum->diverged) n = nvalid;

  bw_needle_def nd;
  st = bw_spec_needle_def(s, v, &nd, err, errlen);
  for (int i = 0; i < n; ++i) times[i] = i / s->sim.sample_hz;
  if (st == BW_OK) st = bw_needle_sample(&nd, roll, nroll, times, n, np, err, errlen);
  if (st != BW_OK) {
    free(ts), free(times), free(np);
    return st;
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
  sum->net_displacement_m = v * (n > 0 ? traj->t[n - 1] : 0);
  sum->mean_axial_speed_m_s = v;
  bw_run_finish_summary(traj, sum);
  /* the reduced model's swept soil: the shell's cross-section along the path */
  sum->disturbed_volume_m3 = BW_PI * s->robot.radius_m * s->robot.radius_m *
                             (sum->path_length_m + s->robot.length_m);
  st = bw_run_fit_segments(s, traj, sum, err, errlen);
  sum->wall_time_s = bw_wall_time() - wall0;
  sum->realtime_factor = sum->wall_time_s > 0 ? s->sim.duration_s / sum->wall_time_s : INFINITY;
  if (st != BW_OK) return st;
  if (sum->diverged) return bw_errorf(BW_EDIVERGED, err, errlen, "%s", sum->diverged_msg);
  return BW_OK;
}
