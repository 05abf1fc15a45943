/* app/cli/target_run.c — burrow run --target: the plan executed closed-loop
 * in the co-simulation through the step API (docs/target.md) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "commands_internal.h"
#include "output.h"
#include "plan_internal.h"
#include "run_files.h"
#include "spec_defs.h"

static int fail(bw_status st, const char *err) {
  fprintf(stderr, "burrow: %s\n", err);
  return bw_cli_exit_code(st);
}

/* one control record: what the loop commanded from t_s on */
typedef struct {
  double t_s, slid_m;
  double psi_rad, duty;   /* the first arc of the plan from the measured pose */
  double error_m;         /* nose to target at t_s */
  double plan_m;          /* the plan's remaining length */
  int outcome;            /* bw_plan_outcome */
} ctl_rec;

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
                           char *err, size_t errlen) {
  const double cur = st->tip_roll_target_rad;
  double psi = a->psi_rad + 2.0 * BW_PI * floor((cur - a->psi_rad) / (2.0 * BW_PI) + 0.5);
  const double rate = 0.8 * s->actuator.tip_rate_deg_s * BW_DEG;
  if (a->duty <= 0.0) return bw_cosim_set_roll(m, dd, psi, NAN, err, errlen);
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

int bw_cmd_run_target(const bw_cli_opts *o, bw_spec *s) {
  int rc = bw_cli_target(o, s, "run");
  if (rc) return rc;
  if (s->sim.model != BW_MODEL_COSIM) {
    fprintf(stderr, "burrow run --target: executes in the co-simulation (sim.model = cosim, "
                    "--model cosim)\n");
    return 2;
  }
  char err[2048], dir[1024], path[1200];
  bw_plan_setup *x = malloc(sizeof *x);
  if (!x) return fail(BW_ENOMEM, "out of memory");
  bw_status st = bw_plan_setup_make(s, x, err, sizeof err);
  bw_plan_result first;
  if (st == BW_OK) st = bw_plan_solve(&x->def, &first, err, sizeof err);
  if (st != BW_OK) {
    free(x);
    return fail(st, err);
  }
  if (first.outcome != BW_PLAN_REACHED) {
    fprintf(stderr, "burrow run: target (%g, %g, %g) m refused: %s\n", s->target.position_m[0],
            s->target.position_m[1], s->target.position_m[2], first.why);
    free(x);
    return 2;
  }
  /* the co-simulation before the folder: input it refuses leaves none */
  bw_cosim *c = NULL;
  if ((st = bw_spec_cosim_create(s, &c, err, sizeof err)) != BW_OK) {
    free(x);
    return fail(st, err);
  }
  if ((rc = bw_cli_out_dir(o, s, dir, sizeof dir))) {
    bw_cosim_free(c);
    free(x);
    return rc;
  }
  bw_cli_graceful = 1;
  const bw_cosim_model *m = bw_cosim_get_model(c);
  bw_cosim_data *dd = bw_cosim_get_data(c);
  bw_cosim_hooks hk;
  memset(&hk, 0, sizeof hk);
  hk.stop = &bw_cli_stop;
  bw_cosim_set_hooks(dd, &hk);
  /* the loop: measure every stroke (1 / actuator.freq_hz) and replan from
   * the measured pose once target.replan_m more has been slid */
  const double dt = s->sim.dt_s;
  long chunk = (long)floor(1.0 / (s->actuator.freq_hz * dt) + 0.5);
  if (chunk < 1) chunk = 1;
  int cap = 1024, nrec = 0;
  ctl_rec *rec = malloc(sizeof *rec * (size_t)cap);
  bw_plan_def pd = x->def;
  double last_plan_slid = -INFINITY, best = INFINITY, best_t = 0;
  /* the distance the shell origin moved, summed over the strokes */
  double moved = 0.0, last_pos[3] = {NAN, NAN, NAN};
  int reached = 0, gave_up = 0, coasting = 0, have_plan = 0, followed = 0;
  bw_plan_result last_plan;
  int inside_margin = 0; /* replans made without the margin */
  double plan_moved = 0.0;
  double prev_e = INFINITY;
  char coast_why[512] = "";
  char why[600] = "";
  bw_cosim_state cs;
  bw_plan_arc cur_arc = first.arc[0];
  int have_arc = 0;
  double wall0 = bw_wall_time();
  st = bw_cosim_step(m, dd, 0, err, sizeof err);
  while (st == BW_OK && rec && bw_cosim_done(dd) == BW_COSIM_RUNNING) {
    if ((st = bw_cosim_get_state(m, dd, &cs, err, sizeof err)) != BW_OK) break;
    double q[3];
    nose_now(&pd, &cs, q);
    double e = dist3(q, pd.target_m);
    if (isfinite(last_pos[0])) moved += dist3(last_pos, cs.pose[BW_ROBOT_SHELL].pos_m);
    memcpy(last_pos, cs.pose[BW_ROBOT_SHELL].pos_m, sizeof last_pos);
    if (e < best) best = e, best_t = cs.t_s;
    if (e <= pd.tol_m) {
      reached = 1;
      snprintf(why, sizeof why, "reached target within %.2f mm at t = %.2f s", 1e3 * e, cs.t_s);
      break;
    }
    /* past the closest approach on the last arc with no plan left: stop there */
    if (coasting && e > prev_e) {
      gave_up = 1;
      snprintf(why, sizeof why, "not reached: closest %.2f mm at t = %.2f s (no plan from there: %s)",
               1e3 * best, best_t, coast_why);
      break;
    }
    prev_e = e;
    /* replan every target.replan_m moved, and every stroke near the target */
    if (!coasting && (moved - last_plan_slid >= s->target.replan_m || !have_arc ||
                      e < 10.0 * pd.tol_m)) {
      /* replan from the measured pose */
      const bw_pose *p = &cs.pose[BW_ROBOT_SHELL];
      memcpy(pd.pos0_m, p->pos_m, sizeof pd.pos0_m);
      memcpy(pd.quat0, cs.quat[BW_ROBOT_SHELL], sizeof pd.quat0);
      bw_plan_result r;
      bw_status pst = bw_plan_solve(&pd, &r, err, sizeof err);
      if (pst == BW_EINPUT && pd.margin_m > 0) {
        /* the robot came inside the margin (the model erred): plan on
         * without it rather than stop */
        bw_plan_def p0 = pd;
        p0.margin_m = 0.0;
        pst = bw_plan_solve(&p0, &r, err, sizeof err);
        if (pst == BW_OK) ++inside_margin;
      }
      if (pst == BW_EINPUT) {
        /* the measured pose left the limits the plan keeps (margin) */
        gave_up = 1;
        snprintf(why, sizeof why, "not reached: replanning at t = %.2f s refused: %s", cs.t_s, err);
        break;
      }
      if (pst != BW_OK) {
        st = pst;
        break;
      }
      if (nrec == cap) {
        cap *= 2;
        ctl_rec *nr = realloc(rec, sizeof *rec * (size_t)cap);
        if (!nr) break;
        rec = nr;
      }
      ctl_rec *cr = &rec[nrec++];
      cr->t_s = cs.t_s, cr->slid_m = moved, cr->error_m = e, cr->outcome = (int)r.outcome;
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
        ++followed;
      } else if (r.outcome == BW_PLAN_REACHED) {
        last_plan = r;
        plan_moved = moved;
        have_plan = 1;
      }
      if (r.outcome != BW_PLAN_REACHED) {
        cr->psi_rad = cur_arc.psi_rad, cr->duty = cur_arc.duty;
        if (e < 10.0 * pd.tol_m && r.outcome == BW_PLAN_NOT_FOUND) {
          /* close but no plan (the target passed beside the nose): keep the
           * last arc to its closest approach */
          coasting = 1;
          snprintf(coast_why, sizeof coast_why, "%s", r.why);
        } else {
          gave_up = 1;
          snprintf(why, sizeof why, "not reached: at t = %.2f s, %.1f mm from the target: %s",
                   cs.t_s, 1e3 * e, r.why);
          break;
        }
      } else {
      last_plan_slid = moved;
      cr->psi_rad = r.arc[0].psi_rad, cr->duty = r.arc[0].duty;
      if (!have_arc || r.arc[0].psi_rad != cur_arc.psi_rad || r.arc[0].duty != cur_arc.duty) {
        if ((st = apply_arc(s, m, dd, &cs, &r.arc[0], x->speed_m_s, err, sizeof err)) != BW_OK) break;
        cur_arc = r.arc[0];
        have_arc = 1;
      }
      }
    }
    st = bw_cosim_step(m, dd, chunk, err, sizeof err);
  }
  double wall = bw_wall_time() - wall0;
  bw_status run_st = st;
  if (st == BW_OK && !reached && !gave_up) {
    bw_cosim_run_state rs = bw_cosim_done(dd);
    bw_run_summary tmp;
    bw_cosim_summary(m, dd, &tmp, err, sizeof err);
    snprintf(why, sizeof why, "not reached: %s; closest %.1f mm at t = %.2f s",
             rs == BW_COSIM_STOPPED ? tmp.stop_msg : "the run's duration ended", 1e3 * best, best_t);
  }
  if (run_st == BW_EINTERRUPTED)
    snprintf(why, sizeof why, "interrupted at t = %.2f s; closest %.1f mm at t = %.2f s", cs.t_s,
             1e3 * best, best_t);
  /* the run's own files, then the target's */
  bw_run_summary sum;
  bw_status sst = bw_cosim_summary(m, dd, &sum, err, sizeof err);
  bw_traj t = *bw_cosim_traj(dd);
  if (sst == BW_OK) sst = bw_traj_check_finite(&t, &sum, "the 3D run", err, sizeof err);
  char werr[2048];
  bw_status wst = sst == BW_OK ? bw_run_write(dir, s, &t, &sum, NULL, werr, sizeof werr) : sst;
  if (sst != BW_OK) snprintf(werr, sizeof werr, "%s", err);
  /* the planned (first plan) and executed nose paths */
  int pcap = (int)ceil(first.length_m / 0.002) + 4 + 2 * first.narc;
  double *pp = malloc(sizeof(double) * 12 * (size_t)pcap);
  double *ep = malloc(sizeof(double) * 3 * (size_t)(t.n > 0 ? t.n : 1));
  int np = 0;
  if (pp && ep) {
    double *rot = pp + 3 * pcap;
    double *pos = malloc(sizeof(double) * 3 * (size_t)pcap);
    if (pos) {
      bw_plan_sample(&x->def, &first, 0.002, pcap, pos, rot, NULL, &np);
      for (int i = 0; i < np; ++i)
        for (int k = 0; k < 3; ++k) pp[k * pcap + i] = pos[3 * i + k] + x->def.point_x_m * rot[9 * i + 3 * k];
      free(pos);
    }
    for (int i = 0; i < t.n; ++i) {
      double qn[3];
      bw_traj_point(&t, i, x->def.point_x_m, qn);
      for (int k = 0; k < 3; ++k) ep[k * t.n + i] = qn[k];
    }
  }
  double final_e = NAN;
  if (t.n > 0) {
    double qn[3];
    bw_traj_point(&t, t.n - 1, x->def.point_x_m, qn);
    final_e = dist3(qn, x->def.target_m);
  }
  if (wst == BW_OK && pp && ep) {
    cJSON *root = cJSON_CreateObject();
    char name[256];
    bw_spec_name(s, name, sizeof name);
    cJSON_AddStringToObject(root, "scenario", name);
    cJSON_AddBoolToObject(root, "reached", reached);
    cJSON_AddStringToObject(root, "result", why);
    bw_json_num(root, "final_error_m", final_e);
    bw_json_num(root, "closest_m", best);
    bw_json_num(root, "closest_at_s", best_t);
    bw_json_num(root, "replan_every_m", s->target.replan_m);
    bw_json_num(root, "model_table_scale", s->reduced.table_scale);
    bw_json_num(root, "wall_time_s", wall);
    bw_json_num(root, "realtime_factor", t.n > 0 && wall > 0 ? t.t[t.n - 1] / wall : NAN);
    cJSON_AddNumberToObject(root, "replans", nrec);
    cJSON_AddNumberToObject(root, "replans_without_a_plan_following_the_last", followed);
    cJSON_AddNumberToObject(root, "replans_inside_the_margin", inside_margin);
    cJSON_AddItemToObject(root, "first_plan", bw_plan_json(&x->def, &first));
    bw_path_join(path, sizeof path, dir, "target.json");
    wst = bw_json_write(root, path, werr, sizeof werr);
    cJSON_Delete(root);
    if (wst == BW_OK) {
      bw_outfile f;
      bw_path_join(path, sizeof path, dir, "target.csv");
      if ((wst = bw_outfile_open(&f, path, werr, sizeof werr)) == BW_OK) {
        fputs("t_s,moved_m,roll_deg,duty,nose_error_m,plan_length_m,outcome\n", f.fp);
        for (int i = 0; i < nrec; ++i)
          fprintf(f.fp, "%.6g,%.9g,%.9g,%.3g,%.9g,%.9g,%d\n", rec[i].t_s, rec[i].slid_m,
                  rec[i].psi_rad / BW_DEG, rec[i].duty, rec[i].error_m, rec[i].plan_m, rec[i].outcome);
        wst = bw_outfile_commit(&f, werr, sizeof werr);
      }
    }
    if (wst == BW_OK && s->output.plots) {
      char title[320];
      snprintf(title, sizeof title, "%s: to (%.0f, %.0f, %.0f) mm", name, 1e3 * x->def.target_m[0],
               1e3 * x->def.target_m[1], 1e3 * x->def.target_m[2]);
      wst = bw_plan_plots(dir, "target", title, &x->def, pp, pp + pcap, pp + 2 * pcap, np, ep,
                          ep + t.n, ep + 2 * t.n, t.n, werr, sizeof werr);
      /* the commanded roll and duty over time, and the nose's error */
      double *b = malloc(sizeof(double) * 5 * (size_t)(2 * nrec + 2));
      if (wst == BW_OK && b && nrec > 0) {
        int n = 0;
        double *tt = b, *roll = b + (2 * nrec + 2), *duty = roll + (2 * nrec + 2),
               *et = duty + (2 * nrec + 2), *ee = et + (2 * nrec + 2);
        for (int i = 0; i < nrec; ++i) {
          /* steps: each value held to the next record */
          double t1 = i + 1 < nrec ? rec[i + 1].t_s : (t.n > 0 ? t.t[t.n - 1] : rec[i].t_s);
          tt[n] = rec[i].t_s, roll[n] = rec[i].psi_rad / BW_DEG, duty[n] = 100.0 * rec[i].duty, ++n;
          tt[n] = t1, roll[n] = rec[i].psi_rad / BW_DEG, duty[n] = 100.0 * rec[i].duty, ++n;
          et[i] = rec[i].t_s, ee[i] = 1e3 * rec[i].error_m;
        }
        bw_series sr[3] = {{tt, roll, n, "roll commanded (deg)", 9, 0},
                           {tt, duty, n, "duty cycle (%)", 1, 0},
                           {et, ee, nrec, "nose to target (mm)", 3, 0}};
        bw_plot_def pdf = {title, "t (s)", "deg, %, mm", 0, 0, 0, 0};
        bw_path_join(path, sizeof path, dir, "target_controls.png");
        wst = bw_plot_lines(path, &pdf, sr, 3, werr, sizeof werr);
      }
      free(b);
    }
  }
  const double rtf = t.n > 0 && wall > 0 ? t.t[t.n - 1] / wall : NAN;
  free(pp), free(ep), free(rec);
  bw_run_print_warnings(NULL, &sum);
  bw_cosim_free(c);
  free(x);
  if (wst != BW_OK) return fail(wst, werr);
  if (run_st != BW_OK) {
    fprintf(stderr, "burrow run: %s\n", why);
    return fail(run_st, err);
  }
  if (!o->quiet) {
    printf("%s\n", why);
    printf("  %d replans, final error %.2f mm, realtime factor %.3g\n", nrec, 1e3 * final_e, rtf);
    printf("results: %s/{target.json, target.csv, target_{top,side,front,3d,controls}.png, "
           "trajectory.csv, summary.json, ...}\n", dir);
  }
  if (!reached) {
    fprintf(stderr, "burrow run: %s\n", why);
    return 1;
  }
  return 0;
}
