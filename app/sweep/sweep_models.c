/* app/sweep/sweep_models.c — the models a sweep can run, one row each */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cosim.h"
#include "spec_defs.h"
#include "sweep.h"

/* thrust model alone: metrics over cycles [sim.skip_cycles, sim.cycles) */
static bw_status eval_thrust(const bw_spec *s, volatile sig_atomic_t *stop, bw_sweep_result *res,
                             char *err, size_t errlen) {
  (void)stop; /* a point costs milliseconds: it finishes */
  bw_thrust_def d;
  bw_status st = bw_spec_thrust_def(s, &d, NULL, err, errlen);
  if (st != BW_OK) return st;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = s->sim.cycles;
  o.skip_cycles = s->sim.skip_cycles;
  bw_thrust_summary r;
  st = bw_thrust_run(&d, &o, &r, err, errlen);
  if (st == BW_EDIVERGED) {
    res->status = BW_POINT_DIVERGED;
    return BW_OK;
  }
  if (st != BW_OK) return st;
  res->metric[0] = r.mean_velocity_m_s;
  res->metric[1] = r.net_displacement_m;
  for (int k = 0; k < 4; ++k) res->metric[2 + k] = r.state_fraction[k];
  res->metric[6] = (double)r.events;
  /* stuck: the shell never slid, so it never moved */
  res->status = r.net_displacement_m == 0.0 ? BW_POINT_STALLED
                : r.net_displacement_m < 0   ? BW_POINT_BACKWARD
                                             : BW_POINT_OK;
  return BW_OK;
}

/* the metrics of a whole run (reduced or cosim), in the models' metric order;
 * t_run_s: the time it ran (the last sample's) */
static void run_metrics(const bw_run_summary *sum, double t_run_s, bw_sweep_result *res) {
  res->metric[0] = sum->mean_axial_speed_m_s;
  res->metric[1] = sum->net_displacement_m;
  res->metric[2] = sum->path_length_m;
  for (int k = 0; k < 3; ++k) res->metric[3 + k] = sum->final_position_m[k];
  res->metric[6] = sum->final_rpy_deg[2];
  res->metric[7] = sum->depth_change_m;
  res->metric[8] = sum->nseg > 0 ? sum->seg[0].radius_m : NAN;
  res->metric[9] = sum->disturbed_volume_m3;
  res->metric[10] = sum->final_rpy_deg[0];
  res->metric[11] = sum->final_rpy_deg[1];
  res->metric[12] = t_run_s;
  bw_run_headway p = bw_run_progress(sum, t_run_s);
  res->status = sum->stopped ? (sum->stop_kind == BW_STOP_LEFT_CONTAINER ? BW_POINT_LEFT
                                                                        : BW_POINT_BREACHED)
                : p == BW_PROGRESS_STALLED  ? BW_POINT_STALLED
                : p == BW_PROGRESS_BACKWARD ? BW_POINT_BACKWARD
                                            : BW_POINT_OK;
}

/* a run's status as a point: diverged runs are points too (marked), other
 * failures are the point's error */
static bw_status point_of_run(bw_status st, const bw_traj *t, const bw_run_summary *sum,
                              bw_sweep_result *res, char *err, size_t errlen) {
  if (st == BW_EDIVERGED) {
    res->status = BW_POINT_DIVERGED;
    return BW_OK;
  }
  if (st != BW_OK) return st;
  /* a run its map's memory stopped has no result for the grid: a failed
   * point, with the reason */
  if (sum->stopped &&
      (sum->stop_kind == BW_STOP_MAP_MEMORY || sum->stop_kind == BW_STOP_OUT_OF_MEMORY))
    return bw_errorf(BW_ENOMEM, err, errlen, "%s", sum->stop_msg);
  run_metrics(sum, t->n > 0 ? t->t[t->n - 1] : 0.0, res);
  return BW_OK;
}

/* reduced pipeline: thrust -> kinematics, without output files; it stops
 * once *stop is set */
static bw_status eval_reduced(const bw_spec *s, volatile sig_atomic_t *stop, bw_sweep_result *res,
                              char *err, size_t errlen) {
  bw_traj t;
  bw_run_summary sum;
  memset(&t, 0, sizeof t);
  bw_status st = bw_spec_reduced_run(s, stop, &t, &sum, err, errlen);
  st = point_of_run(st, &t, &sum, res, err, errlen);
  bw_traj_free(&t);
  return st;
}

/* the 3D co-simulation, without output files */
static bw_status eval_cosim(const bw_spec *s, volatile sig_atomic_t *stop, bw_sweep_result *res,
                            char *err, size_t errlen) {
  bw_cosim *c = NULL;
  bw_traj t;
  bw_run_summary sum;
  memset(&t, 0, sizeof t);
  bw_status st = bw_spec_cosim_create(s, &c, err, errlen);
  bw_cosim_hooks h;
  memset(&h, 0, sizeof h);
  h.stop = stop;
  if (st == BW_OK) st = bw_cosim_run(c, &t, &sum, &h, err, errlen);
  bw_cosim_free(c);
  st = point_of_run(st, &t, &sum, res, err, errlen);
  bw_traj_free(&t);
  return st;
}

/* each model's def or model built, not run */
static bw_status check_thrust(const bw_spec *s, char *err, size_t errlen) {
  bw_thrust_def d;
  return bw_spec_thrust_def(s, &d, NULL, err, errlen);
}

static bw_status check_reduced(const bw_spec *s, char *err, size_t errlen) {
  bw_spec_reduced *x = malloc(sizeof *x);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  bw_status st = bw_spec_reduced_def(s, x, err, errlen);
  bw_spec_reduced_release(x);
  free(x);
  return st;
}

static bw_status check_cosim(const bw_spec *s, char *err, size_t errlen) {
  bw_cosim_model *m = NULL;
  bw_status st = bw_spec_cosim_model(s, &m, err, errlen);
  bw_cosim_model_free(m);
  return st;
}

/* one point's memory: the drag's mesh (thrust, and the reduced pipeline
 * under rft), the turn table's or pose table's co-simulations at the start
 * pose with the samples (reduced), the whole 3D run (cosim) */
static double need_thrust(const bw_spec *s) {
  return s->medium.law == BW_LAW_RFT ? bw_spec_run_bytes(s, 0, 1) : 0.0;
}

static double need_reduced(const bw_spec *s) {
  if (s->reduced.kinematics == BW_KIN_TABLE || s->reduced.kinematics == BW_KIN_POSE)
    return bw_spec_run_bytes(s, 1, 0);
  return need_thrust(s);
}

static double need_cosim(const bw_spec *s) { return bw_spec_run_bytes(s, 1, 0); }

/* the metric names of run_metrics */
#define RUN_METRICS                                                                        \
  {"mean_axial_speed_m_s", "net_displacement_m", "path_length_m", "final_x_m", "final_y_m", \
   "final_z_m", "final_yaw_deg", "depth_change_m", "radius_m", "disturbed_volume_m3",        \
   "final_roll_deg", "final_pitch_deg", "time_run_s"}

static const bw_sweep_model models[] = {
    {"thrust",
     7,
     {"mean_velocity_m_s", "net_displacement_m", "stick_stick", "slip_stick", "stick_slip",
      "slip_slip", "events"},
     eval_thrust,
     check_thrust,
     need_thrust},
    {"reduced",
     13,
     RUN_METRICS,
     eval_reduced,
     check_reduced,
     need_reduced},
    {"cosim",
     13,
     RUN_METRICS,
     eval_cosim,
     check_cosim,
     need_cosim},
};

const bw_sweep_model *bw_sweep_models(int *n) {
  *n = (int)(sizeof models / sizeof models[0]);
  return models;
}
