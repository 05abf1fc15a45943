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

static double dist3(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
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
  bw_target_setup *x = malloc(sizeof *x);
  if (!x) return fail(BW_ENOMEM, "out of memory");
  bw_status st = bw_target_setup_make(s, x, err, sizeof err);
  bw_plan_result first;
  if (st == BW_OK) st = bw_target_plan(x, &x->def, &first, err, sizeof err);
  if (st != BW_OK) {
    bw_target_setup_release(x);
    free(x);
    return fail(st, err);
  }
  long first_cells;
  double first_cell_s;
  bw_target_setup_cells(x, &first_cells, &first_cell_s);
  if (first.outcome != BW_PLAN_REACHED) {
    bw_cli_save_cells(s, x->grid); /* the cells solved, for the next command */
    fprintf(stderr, "burrow run: target (%g, %g, %g) m refused: %s\n", s->target.position_m[0],
            s->target.position_m[1], s->target.position_m[2], first.why);
    bw_target_setup_release(x);
    free(x);
    return 2;
  }
  /* the co-simulation before the folder: input it refuses leaves none */
  bw_cosim *c = NULL;
  if ((st = bw_spec_cosim_create(s, &c, err, sizeof err)) != BW_OK) {
    bw_target_setup_release(x);
    free(x);
    return fail(st, err);
  }
  if ((rc = bw_cli_out_dir(o, s, dir, sizeof dir))) {
    bw_cosim_free(c);
    bw_target_setup_release(x);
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
  bw_target_loop lp;
  bw_status lst = bw_target_run(s, x, &first, m, dd, &lp, err, sizeof err);
  if (lst != BW_OK) {
    bw_target_loop_free(&lp);
    bw_cosim_free(c);
    bw_target_setup_release(x);
    free(x);
    return fail(lst, err);
  }
  const bw_status run_st = lp.status;
  const int nrec = lp.nrec;
  const bw_target_rec *rec = lp.rec;
  const char *why = lp.why;
  char lerr[2048]; /* the steps' message (err is reused below) */
  snprintf(lerr, sizeof lerr, "%s", err);
  const double rtf = lp.cpu_s > 0 ? lp.t_end_s / lp.cpu_s : NAN;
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
    cJSON_AddBoolToObject(root, "reached", lp.reached);
    cJSON_AddStringToObject(root, "result", why);
    bw_json_num(root, "final_error_m", final_e);
    bw_json_num(root, "closest_m", lp.best_m);
    bw_json_num(root, "closest_at_s", lp.best_t_s);
    bw_json_num(root, "replan_every_m", s->target.replan_m);
    bw_json_num(root, "keep_m", s->target.keep_m);
    bw_json_num(root, "model_table_scale", s->reduced.table_scale);
    bw_json_num(root, "wall_time_s", lp.wall_s);
    bw_json_num(root, "cpu_time_s", lp.cpu_s);
    bw_json_num(root, "replans_cpu_time_s", lp.plan_cpu_s);
    /* simulated seconds per CPU second of the loop (steps and replans) */
    bw_json_num(root, "realtime_factor", rtf);
    cJSON_AddNumberToObject(root, "replans", nrec);
    cJSON_AddNumberToObject(root, "replans_keeping_the_arc", lp.kept);
    cJSON_AddNumberToObject(root, "arcs_commanded", lp.changes);
    bw_json_num(root, "roll_turned_deg", lp.turned_rad / BW_DEG);
    cJSON_AddNumberToObject(root, "replans_without_a_plan_following_the_last", lp.followed);
    cJSON_AddNumberToObject(root, "replans_inside_the_margin", lp.inside_margin);
    if (x->grid) {
      /* the pose table's cells: those the first plan solved, those the
       * replans added (inside the loop's times) */
      cJSON *pt = cJSON_AddObjectToObject(root, "pose_table");
      cJSON_AddNumberToObject(pt, "cells_first_plan", (double)first_cells);
      bw_json_num(pt, "first_plan_cells_wall_time_s", first_cell_s);
      cJSON_AddNumberToObject(pt, "cells_replans", (double)lp.pose_cells);
      bw_json_num(pt, "replans_cells_wall_time_s", lp.pose_cell_s);
    }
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
          fprintf(f.fp, "%.6g,%.9g,%.9g,%.3g,%.9g,%.9g,%d\n", rec[i].t_s, rec[i].moved_m,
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
  free(pp), free(ep);
  bw_cli_save_cells(s, x->grid); /* the cells solved, for the next command */
  bw_run_print_warnings(NULL, &sum);
  bw_cosim_free(c);
  bw_target_setup_release(x);
  free(x);
  int code = 0;
  if (wst != BW_OK) {
    code = fail(wst, werr);
  } else if (run_st != BW_OK) {
    fprintf(stderr, "burrow run: %s\n", why);
    code = fail(run_st, lerr);
  } else {
    if (!o->quiet) {
      printf("%s\n", why);
      printf("  %d replans (%d kept the arc), %d arcs commanded, final error %.2f mm, realtime "
             "factor %.3g (simulated s per CPU s)\n",
             nrec, lp.kept, lp.changes, 1e3 * final_e, rtf);
      printf("results: %s/{target.json, target.csv, target_{top,side,front,3d,controls}.png, "
             "trajectory.csv, summary.json, ...}\n", dir);
    }
    if (!lp.reached) {
      fprintf(stderr, "burrow run: %s\n", why);
      code = 1;
    }
  }
  bw_target_loop_free(&lp);
  return code;
}
