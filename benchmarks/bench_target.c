/* benchmarks/bench_target.c — steering to a target (docs/target.md): the
 * planning time of each example scenario, the cost of the start-pose turn
 * table and of the pose table's cells (reduced.kinematics = pose), and the
 * closed loop's realtime factor (burrow run --target's loop, bw_target_run:
 * simulated seconds per CPU second of the loop) on each example scenario,
 * with and without the hysteresis (target.keep_m), with the scenario's model
 * and with its curvature scaled by 0.8; then the same planned and executed on
 * the pose model (reduced.kinematics = pose), its cells' cost apart. One
 * core; the minimum of the repeats. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cosim.h"
#include "plan.h"
#include "scenario.h"
#include "spec_defs.h"
#include "target.h"

static const char *const names[3] = {"target_side", "target_above", "target_behind"};

static int load(const char *name, bw_spec *s) {
  char path[512], err[1024];
  snprintf(path, sizeof path, "%s/scenarios/%s.ini", BW_SOURCE_DIR, name);
  bw_spec_default(s);
  if (bw_scenario_load(path, s, err, sizeof err) != BW_OK || bw_spec_validate(s, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  return 0;
}

/* the plan def of s on its turn table rows (n rows), obstacles in obs */
static void plan_def(const bw_spec *s, const bw_needle_twist *rows, int n, bw_plan_obstacle *obs,
                     bw_plan_def *d) {
  char err[512];
  *d = bw_plan_default();
  d->table = rows;
  d->ntable = n;
  bw_spec_start_pose(s, d->pos0_m, d->quat0);
  d->point_x_m = bw_spec_path_point_x(s);
  for (int i = 0; i < 3; ++i) d->target_m[i] = s->target.position_m[i];
  d->tol_m = s->target.tol_m;
  d->margin_m = s->target.margin_m;
  d->max_length_m = s->target.max_length_m;
  d->robot_radius_m = s->robot.radius_m;
  d->robot_length_m = s->robot.length_m;
  d->surface_z_m = s->medium.surface_z_m;
  bw_spec_plan_obstacles(s, obs, err, sizeof err);
  d->nobstacle = s->nobstacle;
  d->obstacle = obs;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  const int quick = bw_bench_quick(argc, argv), reps = quick ? 1 : 3;
  static bw_needle_twist rows[BW_SPEC_TABLE_MAX];
  static bw_plan_obstacle obs[BW_MAX_OBSTACLES];
  char err[2048];
  for (int k = 0; k < 3; ++k) {
    static bw_spec s;
    if (load(names[k], &s)) return 1;
    int n = 0;
    double tt = INFINITY, tp = INFINITY;
    bw_plan_result r;
    for (int rep = 0; rep < reps; ++rep) {
      double t0 = bw_bench_now();
      if (bw_spec_turn_table(&s, rows, BW_SPEC_TABLE_MAX, &n, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      tt = fmin(tt, bw_bench_now() - t0);
      bw_plan_def d;
      plan_def(&s, rows, n, obs, &d);
      t0 = bw_bench_now();
      if (bw_plan_solve(&d, &r, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      tp = fmin(tp, bw_bench_now() - t0);
    }
    char note[128];
    snprintf(note, sizeof note, "%s, %ld expansions", r.outcome == BW_PLAN_REACHED ? "reached" : "refused", r.nodes);
    bw_bench_record(&b, names[k], "planning time", tp, "s", reps, note);
    bw_bench_record(&b, names[k], "turn table build (24 rolls)", tt, "s", reps, "start pose");
  }
  /* the pose table: one ring of 24 rolls at the start pose and a pitched one */
  {
    static bw_spec s;
    if (load("target_above", &s)) return 1;
    bw_pose_grid *g;
    bw_spec_pose_cells *c;
    double t0 = bw_bench_now();
    if (bw_spec_pose_grid(&s, &g, &c, err, sizeof err) != BW_OK) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    double pos[3], q[4], R[9];
    bw_spec_start_pose(&s, pos, q);
    bw_needle_quat_to_mat(q, R);
    for (int i = 0; i < 24; ++i) {
      bw_needle_twist row;
      bw_pose_grid_row(g, pos, R, 2.0 * BW_PI * i / 24, &row);
    }
    long cells;
    double solve;
    bw_pose_grid_stats(g, &cells, NULL, NULL, &solve);
    double t = bw_bench_now() - t0;
    bw_pose_grid_free(g);
    bw_spec_pose_cells_free(c);
    char note[96];
    snprintf(note, sizeof note, "%ld cells in %.3g s", cells, t);
    bw_bench_record(&b, "pose_table", "cost per cell", solve / (double)cells, "s", 1, note);
  }
  /* the closed loop (burrow run --target) on each example scenario, with the
   * scenario's model and with its curvature scaled by 0.8, the hysteresis off
   * (target.keep_m = 0: every replan commands the best plan's first arc) and
   * on (5 mm, the default), side by side; CPU time of the loop (steps and
   * replans, not the turn table), the minimum of the repeats */
  for (int k = 0; k < 3; ++k) {
    for (int lam = 0; lam < 2; ++lam) {
      for (int hyst = 0; hyst < 2; ++hyst) {
        static bw_spec s;
        if (load(names[k], &s)) return 1;
        if (lam) s.reduced.table_scale = 0.8;
        s.target.keep_m = hyst ? 0.005 : 0.0;
        static bw_target_setup x;
        bw_plan_result first;
        if (bw_target_setup_make(&s, &x, err, sizeof err) != BW_OK ||
            bw_target_plan(&x, &x.def, &first, err, sizeof err) != BW_OK) {
          fprintf(stderr, "%s\n", err);
          return 1;
        }
        double cpu = INFINITY;
        bw_target_loop lp;
        memset(&lp, 0, sizeof lp);
        bw_cosim_profile pf;
        double final_e = NAN;
        for (int rep = 0; rep < reps; ++rep) {
          bw_cosim *c;
          if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
          }
          bw_target_loop_free(&lp);
          if (bw_target_run(&s, &x, &first, bw_cosim_get_model(c), bw_cosim_get_data(c), &lp, err,
                            sizeof err) != BW_OK || lp.status != BW_OK) {
            fprintf(stderr, "%s: %s\n", names[k], err);
            return 1;
          }
          cpu = fmin(cpu, lp.cpu_s);
          bw_cosim_data_profile(bw_cosim_get_data(c), &pf);
          const bw_traj *t = bw_cosim_traj(bw_cosim_get_data(c));
          double q[3];
          bw_traj_point(t, t->n - 1, x.def.point_x_m, q);
          final_e = sqrt((q[0] - x.def.target_m[0]) * (q[0] - x.def.target_m[0]) +
                         (q[1] - x.def.target_m[1]) * (q[1] - x.def.target_m[1]) +
                         (q[2] - x.def.target_m[2]) * (q[2] - x.def.target_m[2]));
          bw_cosim_free(c);
        }
        char name[64], note[600];
        snprintf(name, sizeof name, "loop_%s%s%s", names[k] + 7, lam ? "_0.8" : "",
                 hyst ? "" : "_keep0");
        snprintf(note, sizeof note,
                 "lambda %.1f, keep_m %g: %s; final error %.2f mm at t = %.2f s, %d replans "
                 "(%d kept the arc), %d arcs, %.0f deg of held roll turned; %ld refreshes "
                 "(%ld for the roll); %ld balance solves, %ld evaluations (%.2f a solve), %.0f %% "
                 "converged below 1 mN, %.1f %% above 10 mN, %ld redone from the cold starts; "
                 "replans %.3g CPU s",
                 s.reduced.table_scale, s.target.keep_m, lp.reached ? "reached" : "NOT reached",
                 1e3 * final_e, lp.t_end_s, lp.nrec, lp.kept, lp.changes, lp.turned_rad / BW_DEG,
                 pf.refreshes, pf.roll_refreshes, pf.balance_solves, pf.balance_evals,
                 (double)pf.balance_evals / (double)(pf.balance_solves > 0 ? pf.balance_solves : 1),
                 100.0 * (double)pf.balance_converged / (double)(pf.balance_solves > 0 ? pf.balance_solves : 1),
                 100.0 * (double)pf.balance_above_floor / (double)(pf.balance_solves > 0 ? pf.balance_solves : 1),
                 pf.balance_restarts, lp.plan_cpu_s);
        bw_bench_record(&b, name, "realtime factor (CPU time)", lp.t_end_s / cpu, "x", reps, note);
        bw_target_loop_free(&lp);
        bw_target_setup_release(&x);
      }
    }
  }
  /* the planner and the closed loop on the pose model (reduced.kinematics =
   * pose), the scenario's own model: the first plan with the cells it
   * solves, then the loop twice on the same setup, the second reusing the
   * cells the first solved (the table tabulated once per scenario) */
  for (int k = 0; k < 3; ++k) {
    static bw_spec s;
    if (load(names[k], &s)) return 1;
    s.reduced.kinematics = BW_KIN_POSE;
    static bw_target_setup x;
    bw_plan_result first;
    if (bw_target_setup_make(&s, &x, err, sizeof err) != BW_OK ||
        bw_target_plan(&x, &x.def, &first, err, sizeof err) != BW_OK) {
      fprintf(stderr, "%s: %s\n", names[k], err);
      return 1;
    }
    long cells;
    double cell_s;
    bw_target_setup_cells(&x, &cells, &cell_s);
    char name[64], note[400];
    snprintf(name, sizeof name, "pose_%s", names[k] + 7);
    snprintf(note, sizeof note, "%s; the search alone, without the %ld cells it solved (%.3g s)",
             first.why, cells, cell_s);
    bw_bench_record(&b, name, "planning time on the pose model", first.wall_s - cell_s, "s", 1, note);
    snprintf(note, sizeof note, "%s; %ld cells solved for it", first.why, cells);
    bw_bench_record(&b, name, "pose table cells for the first plan", cell_s, "s", 1, note);
    for (int rep = 0; rep < 2; ++rep) {
      bw_cosim *c;
      if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      bw_target_loop lp;
      if (bw_target_run(&s, &x, &first, bw_cosim_get_model(c), bw_cosim_get_data(c), &lp, err,
                        sizeof err) != BW_OK || lp.status != BW_OK) {
        fprintf(stderr, "%s: %s\n", names[k], err);
        return 1;
      }
      snprintf(note, sizeof note,
               "%s; %s: %ld new cells (%.3g s wall), %d replans (%.3g CPU s), %d arcs",
               lp.why, rep ? "the cells reused" : "the cells solved as the replans reach them",
               lp.pose_cells, lp.pose_cell_s, lp.nrec, lp.plan_cpu_s, lp.changes);
      bw_bench_record(&b, name, rep ? "loop realtime factor, cells reused" : "loop realtime factor",
                      lp.t_end_s / lp.cpu_s, "x", 1, note);
      bw_target_loop_free(&lp);
      bw_cosim_free(c);
    }
    bw_target_setup_release(&x);
  }
  bw_bench_close(&b);
  return 0;
}
