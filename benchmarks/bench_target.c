/* benchmarks/bench_target.c — steering to a target (docs/target.md): the
 * planning time of each example scenario, the cost of the start-pose turn
 * table and of the pose table's cells (reduced.kinematics = pose), and the
 * closed loop's realtime factor (the co-simulation stepped a stroke at a time
 * with a replan from the measured pose every stroke, its first arc's roll
 * commanded). One core; the minimum of the repeats. */
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <time.h>

#include "cosim.h"
#include "plan.h"
#include "scenario.h"
#include "spec_defs.h"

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
  /* the closed loop on the side scenario: 10 s, a replan every stroke */
  {
    static bw_spec s;
    if (load("target_side", &s)) return 1;
    s.sim.duration_s = quick ? 4.0 : 10.0;
    int n = 0;
    if (bw_spec_turn_table(&s, rows, BW_SPEC_TABLE_MAX, &n, err, sizeof err) != BW_OK) return 1;
    bw_plan_def d;
    plan_def(&s, rows, n, obs, &d);
    bw_cosim *c;
    if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    const bw_cosim_model *m = bw_cosim_get_model(c);
    bw_cosim_data *dd = bw_cosim_get_data(c);
    long chunk = (long)floor(1.0 / (s.actuator.freq_hz * s.sim.dt_s) + 0.5);
    double t0 = bw_bench_now(), tplan = 0.0;
    const clock_t c0 = clock(); /* CPU time too: the machine may be shared */
    int nplan = 0;
    bw_cosim_step(m, dd, 0, err, sizeof err);
    while (bw_cosim_done(dd) == BW_COSIM_RUNNING) {
      bw_cosim_state st;
      bw_cosim_get_state(m, dd, &st, err, sizeof err);
      for (int i = 0; i < 3; ++i) d.pos0_m[i] = st.pose[BW_ROBOT_SHELL].pos_m[i];
      for (int i = 0; i < 4; ++i) d.quat0[i] = st.quat[BW_ROBOT_SHELL][i];
      bw_plan_result r;
      double tp = bw_bench_now();
      bw_status ps = bw_plan_solve(&d, &r, err, sizeof err);
      tplan += bw_bench_now() - tp;
      ++nplan;
      if (ps == BW_OK && r.outcome == BW_PLAN_REACHED && r.narc > 0) {
        double cur = st.tip_roll_target_rad, psi = r.arc[0].psi_rad;
        psi += 2.0 * BW_PI * floor((cur - psi) / (2.0 * BW_PI) + 0.5);
        bw_cosim_set_roll(m, dd, psi, NAN, err, sizeof err);
      }
      if (bw_cosim_step(m, dd, chunk, err, sizeof err) != BW_OK) break;
    }
    double wall = bw_bench_now() - t0, cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    bw_cosim_state st;
    bw_cosim_get_state(m, dd, &st, err, sizeof err);
    char note[128];
    snprintf(note, sizeof note, "%d replans, %.3g s of them", nplan, tplan);
    bw_bench_record(&b, "closed_loop_side", "realtime factor", st.t_s / wall, "x", 1, note);
    bw_bench_record(&b, "closed_loop_side", "realtime factor (CPU time)", st.t_s / cpu, "x", 1,
                    "simulated s per CPU s of this process");
    bw_cosim_free(c);
  }
  bw_bench_close(&b);
  return 0;
}
