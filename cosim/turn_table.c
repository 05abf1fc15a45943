/* cosim/turn_table.c — the tabulated needle model's turn table from the
 * co-simulation's steering balance and the thrust model (cosim.h) */
#include "cosim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

bw_turn_table_def bw_turn_table_default(void) {
  bw_turn_table_def t;
  t.step_deg = 10.0;
  t.psi0_rad = 0.0;
  t.speed_ref_m_s = 0.0;
  t.thrust = bw_thrust_default();
  t.run = bw_thrust_run_default();
  t.fixed_drag_fwd = 0;
  t.fixed_drag_back = 0;
  return t;
}

/* one row: the co-simulation with the tip held at psi, its balance and its
 * axial resistance, then the thrust model's speed there (m/s) */
static bw_status table_row(const bw_cosim_def *d, const bw_turn_table_def *t, double psi,
                           bw_needle_twist *row, bw_cosim_def_part *part, int *index, char *err,
                           size_t errlen) {
  bw_cosim_def *di = malloc(sizeof *di);
  if (!di) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  *di = *d;
  /* the tip held at psi from the start: one schedule point, no spin */
  di->robot.roll.nsched = 1;
  di->robot.roll.sched[0].t_s = 0.0;
  di->robot.roll.sched[0].value = psi;
  di->robot.roll.mode = BW_NEEDLE_ROLL_HOLD;
  di->robot.roll.spin_rate_rad_s = 0.0;
  bw_cosim *c = NULL;
  bw_status st = bw_cosim_create(di, &c, part, index, err, errlen);
  free(di);
  if (st == BW_OK) st = bw_cosim_steer_row(c, row, NULL, err, errlen);
  double fwd = t->thrust.drag_fwd_n, back = t->thrust.drag_back_n;
  if (st == BW_OK) st = bw_cosim_axial_bounds(c, &fwd, &back, err, errlen);
  bw_cosim_free(c);
  bw_thrust_def ti = t->thrust;
  if (!t->fixed_drag_fwd) ti.drag_fwd_n = fwd;
  if (!t->fixed_drag_back) ti.drag_back_n = back;
  /* the weight's part along the start pose's axis (g . e, forward when the
   * nose points down; 0 level) on both masses (bw_thrust_def.axial_accel_m_s2),
   * as the pose model's cells: a start steep enough to slide the robot
   * without the drive is held at the bound it would pass */
  double R[9];
  bw_quat_to_mat(d->robot.quat, R);
  const double *g = d->gravity_m_s2;
  bw_thrust_set_axial_pull(&ti, g[0] * R[0] + g[1] * R[3] + g[2] * R[6]);
  bw_thrust_summary th;
  if (st == BW_OK) st = bw_thrust_run(&ti, &t->run, &th, err, errlen);
  row->psi_rad = psi;
  row->speed = st == BW_OK ? th.mean_velocity_m_s : 0.0;
  return st;
}

bw_status bw_cosim_turn_table(const bw_cosim_def *d, const bw_turn_table_def *t,
                              bw_needle_twist *rows, int cap, int *n, bw_turn_table_fail *fail,
                              char *err, size_t errlen) {
  bw_turn_table_fail f = {-1, BW_COSIM_DEF_NONE, -1, 0};
  if (fail) *fail = f;
  if (n) *n = 0;
  if (!d || !t || !rows || !n) return bw_errorf(BW_EINPUT, err, errlen, "turn table: no def or rows");
  if (d->provider || d->medium.law != BW_LAW_RFT)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "turn table: needs the rft kernel (the paper law does not steer)");
  double step_deg = t->step_deg;
  if (!(step_deg > 0) || !(step_deg <= 360.0))
    return bw_errorf(BW_EINPUT, err, errlen, "turn table: step %g deg: must be in (0, 360]",
                     step_deg);
  int m = (int)floor(360.0 / step_deg - 1e-9) + 1;
  if (m > cap) return bw_errorf(BW_EINPUT, err, errlen, "turn table: more than %d rows", cap);
  bw_status st = BW_OK;
  for (int i = 0; i < m && st == BW_OK; ++i) {
    /* psi = i step in degrees, converted once (the table's angles as given) */
    st = table_row(d, t, i * step_deg * BW_DEG, &rows[i], &f.part, &f.index, err, errlen);
    if (st != BW_OK) {
      f.row = i;
      if (err && errlen > 0) {
        /* which row failed, before what the row's build said */
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", err);
        bw_errorf(st, err, errlen, "turn table row at psi = %g deg: %s", i * step_deg, msg);
      }
    }
  }
  if (st != BW_OK) {
    if (fail) *fail = f;
    return st;
  }
  /* the speeds relative to the reference speed, else to psi0's (where the
   * reduced pipeline's own speed applies) */
  double ref = t->speed_ref_m_s;
  if (ref == 0.0) {
    bw_needle_def nd = bw_needle_default();
    nd.table = rows;
    nd.ntable = m;
    bw_needle_twist r0;
    if ((st = bw_needle_twist_at(&nd, t->psi0_rad, &r0, err, errlen)) != BW_OK) return st;
    ref = r0.speed;
    if (!(ref > 0)) {
      f.not_forward = 1;
      if (fail) *fail = f;
      return bw_errorf(BW_EINPUT, err, errlen,
                       "the thrust model does not move forward at the start's roll (%g m/s)", ref);
    }
  } else if (!(ref > 0)) {
    f.not_forward = 1;
    if (fail) *fail = f;
    return bw_errorf(BW_EINPUT, err, errlen,
                     "turn table: speed_ref_m_s %g: must be above 0 (or 0: the row at psi0)", ref);
  }
  for (int i = 0; i < m; ++i) rows[i].speed = fmax(rows[i].speed, 0.0) / ref;
  *n = m;
  return BW_OK;
}
