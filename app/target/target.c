/* app/target/target.c — the plan def of a scenario and the closed loop in the
 * co-simulation (target.h, docs/target.md) */
#include "target.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bw_status bw_target_setup_make(const bw_spec *s, bw_target_setup *x, char *err, size_t errlen) {
  memset(x, 0, sizeof *x);
  if (s->medium.law != BW_LAW_RFT)
    return bw_spec_key_error(s, "medium", "law", err, errlen,
                             "steering to a target needs rft (the paper law does not steer)");
  bw_spec st_spec = *s;
  st_spec.reduced.kinematics = BW_KIN_TABLE;
  bw_spec_reduced *r = malloc(sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  double t0 = bw_wall_time();
  bw_status st = bw_spec_reduced_def(&st_spec, r, err, errlen);
  if (st == BW_OK) {
    x->ntable = r->def.needle.ntable;
    memcpy(x->table, r->def.needle.table, sizeof x->table[0] * (size_t)x->ntable);
    x->speed_m_s = s->reduced.speed_m_s;
    if (isnan(x->speed_m_s)) {
      /* the thrust model's mean speed at the start (as the reduced run's) */
      bw_thrust_run_opts o = bw_thrust_run_default();
      bw_reduced_cycles(s->sim.duration_s, r->def.thrust.freq_hz, s->sim.skip_cycles, &o.cycles,
                        &o.skip_cycles);
      bw_thrust_summary th;
      st = bw_thrust_run(&r->def.thrust, &o, &th, err, errlen);
      x->speed_m_s = th.mean_velocity_m_s;
    }
  }
  free(r);
  x->table_s = bw_wall_time() - t0;
  if (st != BW_OK) return st;
  if (!(x->speed_m_s > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "the robot does not move forward at the start (%g m/s): nothing to steer",
                     x->speed_m_s);
  if ((st = bw_spec_plan_obstacles(s, x->obstacle, err, errlen)) != BW_OK) return st;
  bw_plan_def *d = &x->def;
  *d = bw_plan_default();
  d->table = x->table;
  d->ntable = x->ntable;
  d->table_scale = s->reduced.table_scale;
  d->speed_m_s = x->speed_m_s;
  bw_spec_start_pose(s, d->pos0_m, d->quat0);
  d->point_x_m = bw_spec_path_point_x(s);
  memcpy(d->target_m, s->target.position_m, sizeof d->target_m);
  d->tol_m = s->target.tol_m;
  d->margin_m = s->target.margin_m;
  d->max_length_m = s->target.max_length_m;
  d->keep_cost_m = s->target.keep_m;
  d->max_pitch_rad = s->target.max_pitch_deg * BW_DEG;
  d->robot_radius_m = s->robot.radius_m;
  d->robot_length_m = s->robot.length_m;
  /* the free surface and the container: the limits of the needle's paths */
  bw_needle_bounds lim;
  bw_spec_needle_bounds(s, &lim);
  d->surface = 1;
  d->surface_z_m = lim.surface_z_m;
  d->container = lim.container;
  memcpy(d->box_min_m, lim.box_min_m, sizeof d->box_min_m);
  memcpy(d->box_max_m, lim.box_max_m, sizeof d->box_max_m);
  d->nobstacle = s->nobstacle;
  d->obstacle = x->obstacle;
  if (s->reduced.kinematics == BW_KIN_POSE) {
    /* the pose table, aligned with the start pose: its cells there are the
     * start's balance, those elsewhere solved as a search reaches them */
    if ((st = bw_spec_pose_grid(s, &x->grid, &x->cells, err, errlen)) != BW_OK) return st;
    d->row = bw_pose_grid_row;
    d->row_user = x->grid;
    int dims[3];
    bw_pose_grid_size(x->grid, dims);
    d->mean_rolls = dims[0]; /* the grid's rolls: a duty cycle's mean exact on them */
  }
  return BW_OK;
}

void bw_target_setup_release(bw_target_setup *x) {
  if (!x) return;
  bw_pose_grid_free(x->grid);
  bw_spec_pose_cells_free(x->cells);
  x->grid = NULL;
  x->cells = NULL;
  x->def.row = NULL;
  x->def.row_user = NULL;
}

void bw_target_setup_cells(const bw_target_setup *x, long *cells, double *solve_s) {
  *cells = 0;
  *solve_s = 0.0;
  if (x->grid) bw_pose_grid_stats(x->grid, cells, NULL, NULL, solve_s);
}

bw_status bw_target_plan(const bw_target_setup *x, const bw_plan_def *d, bw_plan_result *r,
                         char *err, size_t errlen) {
  bw_status st = bw_plan_solve(d, r, err, errlen);
  if (st == BW_OK && x->grid) st = bw_pose_grid_status(x->grid, err, errlen);
  return st;
}

void bw_target_loop_free(bw_target_loop *l) {
  if (!l) return;
  free(l->rec);
  l->rec = NULL;
  l->nrec = 0;
}

/* the nose (the plan's point) of state st */
static void nose_now(const bw_plan_def *d, const bw_cosim_state *st, double q[3]) {
  const bw_pose *p = &st->pose[BW_ROBOT_SHELL];
  for (int i = 0; i < 3; ++i) q[i] = p->pos_m[i] + d->point_x_m * p->rot[3 * i];
}

static double dist3(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* apply the plan's first arc: a held roll (the nearest turn of psi to the
 * tip's present target, so the motor takes the short way), a constant spin
 * (duty 1) or a duty cycle by distance whose spin the motor can follow */
static bw_status apply_arc(const bw_spec *s, const bw_cosim_model *m, bw_cosim_data *dd,
                           const bw_cosim_state *st, const bw_plan_arc *a, double speed_m_s,
                           double *turned_rad, char *err, size_t errlen) {
  const double cur = st->tip_roll_target_rad;
  double psi = a->psi_rad + 2.0 * BW_PI * floor((cur - a->psi_rad) / (2.0 * BW_PI) + 0.5);
  const double rate = 0.8 * s->actuator.tip_rate_deg_s * BW_DEG;
  if (a->duty <= 0.0) {
    *turned_rad += fabs(psi - cur);
    return bw_cosim_set_roll(m, dd, psi, NAN, err, errlen);
  }
  if (a->duty >= 1.0) return bw_cosim_set_spin(m, dd, rate, err, errlen);
  bw_roll_def r = bw_roll_default();
  r.nsched = 1;
  r.sched[0].t_s = 0.0;
  r.sched[0].value = psi;
  r.mode = BW_NEEDLE_ROLL_DUTY;
  r.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  r.duty = a->duty;
  r.duty_turns = 1;
  /* a turn in d P slid at the speed u takes d P / u s: at most the rate */
  r.duty_period_m = fmax(0.01, 1.25 * 2.0 * BW_PI * speed_m_s / (a->duty * rate));
  return bw_cosim_set_roll_def(m, dd, &r, err, errlen);
}

bw_status bw_target_run(const bw_spec *s, const bw_target_setup *x, const bw_plan_result *first,
                        const bw_cosim_model *m, bw_cosim_data *dd, bw_target_loop *out,
                        char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  out->best_m = INFINITY;
  int cap = 1024;
  out->rec = malloc(sizeof *out->rec * (size_t)cap);
  if (!out->rec) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  /* the loop: measure every stroke (1 / actuator.freq_hz) and replan from
   * the measured pose once target.replan_m more has been slid */
  long chunk = (long)floor(1.0 / (s->actuator.freq_hz * s->sim.dt_s) + 0.5);
  if (chunk < 1) chunk = 1;
  bw_plan_def pd = x->def;
  const double tol = s->target.tol_m; /* reached within */
  double last_plan_slid = -INFINITY;
  /* the distance the shell origin moved, summed over the strokes */
  double moved = 0.0, last_pos[3] = {NAN, NAN, NAN};
  int gave_up = 0, coasting = 0, have_plan = 0;
  bw_plan_result last_plan;
  memset(&last_plan, 0, sizeof last_plan);
  double plan_moved = 0.0;
  double prev_e = INFINITY;
  char coast_why[512] = "";
  bw_cosim_state cs;
  memset(&cs, 0, sizeof cs);
  long cells0;
  double cell_s0;
  bw_target_setup_cells(x, &cells0, &cell_s0);
  bw_plan_arc cur_arc = first->arc[0];
  int have_arc = 0;
  const double wall0 = bw_wall_time(), cpu0 = bw_cpu_time();
  bw_status st = bw_cosim_step(m, dd, 0, err, errlen);
  while (st == BW_OK && bw_cosim_done(dd) == BW_COSIM_RUNNING) {
    if ((st = bw_cosim_get_state(m, dd, &cs, err, errlen)) != BW_OK) break;
    double q[3];
    nose_now(&pd, &cs, q);
    double e = dist3(q, pd.target_m);
    if (isfinite(last_pos[0])) moved += dist3(last_pos, cs.pose[BW_ROBOT_SHELL].pos_m);
    memcpy(last_pos, cs.pose[BW_ROBOT_SHELL].pos_m, sizeof last_pos);
    if (e < out->best_m) out->best_m = e, out->best_t_s = cs.t_s;
    if (e <= tol) {
      out->reached = 1;
      snprintf(out->why, sizeof out->why, "reached target within %.2f mm at t = %.2f s", 1e3 * e,
               cs.t_s);
      break;
    }
    /* past the closest approach on the last arc with no plan left: stop there */
    if (coasting && e > prev_e) {
      gave_up = 1;
      snprintf(out->why, sizeof out->why,
               "not reached: closest %.2f mm at t = %.2f s (no plan from there: %s)",
               1e3 * out->best_m, out->best_t_s, coast_why);
      break;
    }
    prev_e = e;
    /* replan every target.replan_m moved, and every stroke near the target */
    if (!coasting && (moved - last_plan_slid >= s->target.replan_m || !have_arc ||
                      e < 10.0 * tol)) {
      /* replan from the measured pose, the arc being executed known */
      const double pc0 = bw_cpu_time();
      const bw_pose *p = &cs.pose[BW_ROBOT_SHELL];
      memcpy(pd.pos0_m, p->pos_m, sizeof pd.pos0_m);
      memcpy(pd.quat0, cs.quat[BW_ROBOT_SHELL], sizeof pd.quat0);
      /* target.keep_m = 0: the best plan whatever the arc being executed;
       * > 0: a held roll is kept while a plan starting with it reaches (a
       * duty-cycled arc turns the tip anyway: not kept), and the replans aim
       * within BW_TARGET_AIM of the tolerance, so that a kept arc's model
       * error has the rest to spend (docs/target.md) */
      pd.has_current = have_arc && s->target.keep_m > 0 && cur_arc.duty <= 0.0;
      pd.tol_m = s->target.keep_m > 0 ? BW_TARGET_AIM * tol : tol;
      pd.current_psi_rad = cur_arc.psi_rad;
      pd.current_duty = cur_arc.duty;
      bw_plan_result r;
      bw_status pst = bw_target_plan(x, &pd, &r, err, errlen);
      if (pst == BW_EINPUT && pd.margin_m > 0) {
        /* the robot came inside the margin (the model erred): plan on
         * without it rather than stop */
        bw_plan_def p0 = pd;
        p0.margin_m = 0.0;
        pst = bw_target_plan(x, &p0, &r, err, errlen);
        if (pst == BW_OK) ++out->inside_margin;
      }
      out->plan_cpu_s += bw_cpu_time() - pc0;
      if (pst == BW_EINPUT) {
        /* the measured pose left the limits the plan keeps (margin) */
        gave_up = 1;
        snprintf(out->why, sizeof out->why, "not reached: replanning at t = %.2f s refused: %s",
                 cs.t_s, err);
        break;
      }
      if (pst != BW_OK) {
        st = pst;
        break;
      }
      if (out->nrec == cap) {
        bw_target_rec *nr = realloc(out->rec, sizeof *nr * (size_t)(2 * cap));
        if (!nr) {
          st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
          break;
        }
        out->rec = nr;
        cap *= 2;
      }
      bw_target_rec *cr = &out->rec[out->nrec++];
      cr->t_s = cs.t_s, cr->moved_m = moved, cr->error_m = e, cr->outcome = (int)r.outcome;
      cr->plan_m = r.outcome == BW_PLAN_REACHED ? r.length_m : NAN;
      if (r.outcome != BW_PLAN_REACHED && have_plan && r.outcome != BW_PLAN_OUTSIDE_SET &&
          moved - plan_moved < last_plan.length_m) {
        /* no new plan from this pose (the lattice is coarse beside a limit):
         * follow the last plan's arc at the distance moved since */
        double along = moved - plan_moved, acc = 0.0;
        int k = 0;
        while (k + 1 < last_plan.narc && acc + last_plan.arc[k].length_m <= along)
          acc += last_plan.arc[k++].length_m;
        r = last_plan;
        r.arc[0] = last_plan.arc[k];
        r.narc = 1;
        cr->outcome = (int)BW_PLAN_REACHED;
        cr->plan_m = last_plan.length_m - along;
        ++out->followed;
      } else if (r.outcome == BW_PLAN_REACHED) {
        last_plan = r;
        plan_moved = moved;
        have_plan = 1;
      }
      if (r.outcome != BW_PLAN_REACHED) {
        cr->psi_rad = cur_arc.psi_rad, cr->duty = cur_arc.duty;
        if (e < 10.0 * tol && r.outcome == BW_PLAN_NOT_FOUND) {
          /* close but no plan (the target passed beside the nose): keep the
           * last arc to its closest approach */
          coasting = 1;
          snprintf(coast_why, sizeof coast_why, "%s", r.why);
        } else {
          gave_up = 1;
          snprintf(out->why, sizeof out->why,
                   "not reached: at t = %.2f s, %.1f mm from the target: %s", cs.t_s, 1e3 * e,
                   r.why);
          break;
        }
      } else {
        last_plan_slid = moved;
        cr->psi_rad = r.arc[0].psi_rad, cr->duty = r.arc[0].duty;
        const int same = have_arc && r.arc[0].psi_rad == cur_arc.psi_rad &&
                         r.arc[0].duty == cur_arc.duty;
        if (same) {
          ++out->kept;
        } else {
          if ((st = apply_arc(s, m, dd, &cs, &r.arc[0], x->speed_m_s, &out->turned_rad, err,
                              errlen)) != BW_OK)
            break;
          cur_arc = r.arc[0];
          have_arc = 1;
          ++out->changes;
        }
      }
    }
    st = bw_cosim_step(m, dd, chunk, err, errlen);
  }
  out->wall_s = bw_wall_time() - wall0;
  out->cpu_s = bw_cpu_time() - cpu0;
  bw_target_setup_cells(x, &out->pose_cells, &out->pose_cell_s);
  out->pose_cells -= cells0;
  out->pose_cell_s -= cell_s0;
  const bw_traj *t = bw_cosim_traj(dd);
  out->t_end_s = t && t->n > 0 ? t->t[t->n - 1] : cs.t_s;
  out->status = st;
  if (st == BW_ENOMEM) return st;
  if (st == BW_OK && !out->reached && !gave_up) {
    bw_cosim_run_state rs = bw_cosim_done(dd);
    bw_run_summary tmp;
    char e2[512];
    bw_cosim_summary(m, dd, &tmp, e2, sizeof e2);
    snprintf(out->why, sizeof out->why, "not reached: %s; closest %.1f mm at t = %.2f s",
             rs == BW_COSIM_STOPPED ? tmp.stop_msg : "the run's duration ended",
             1e3 * out->best_m, out->best_t_s);
  }
  if (st == BW_EINTERRUPTED)
    snprintf(out->why, sizeof out->why, "interrupted at t = %.2f s; closest %.1f mm at t = %.2f s",
             cs.t_s, 1e3 * out->best_m, out->best_t_s);
  return BW_OK;
}
