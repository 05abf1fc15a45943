/* tests/test_plan.c — the planner (plan/plan.h) on analytic cases: a target
 * on a known circle is reached by that one constant arc; a target below the
 * start is outside the reachable set of a model that only climbs; a wall is
 * blocking; an obstacle on the straight line is passed with its margin; a
 * replan keeps the arc being executed while a plan starting with it reaches
 * (the hysteresis), and changes it when none does; on a pose-dependent model
 * (bw_plan_def.row) a constant row plans as its table does, a curvature that
 * grows with depth is planned on as the needle model walks it (one arc to a
 * target on its own path, where the start's table misses), a stall is not
 * entered, and the pitch limit holds */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "plan.h"

#define NROW 12
static bw_needle_twist rows[NROW];

/* the plain needle as a turn table: kappa toward psi, no sideslip; climb
 * adds a turn that lifts the nose at every roll */
static void plain_table(double kappa, double climb) {
  for (int i = 0; i < NROW; ++i) {
    double psi = 2.0 * BW_PI * i / NROW;
    rows[i].psi_rad = psi;
    rows[i].speed = 1.0;
    rows[i].slip[0] = rows[i].slip[1] = 0.0;
    rows[i].turn[0] = -kappa * sin(psi) - climb;
    rows[i].turn[1] = kappa * cos(psi);
  }
}

static bw_plan_def deep_def(void) {
  bw_plan_def d = bw_plan_default();
  d.table = rows;
  d.ntable = NROW;
  d.pos0_m[2] = -0.5; /* far from the surface */
  return d;
}

/* the nose after s slid on the circle of curvature kappa toward psi */
static void nose_on_circle(const bw_plan_def *d, double kappa, double psi, double s, double q[3]) {
  bw_needle_def n = bw_needle_default();
  n.curvature_per_m = kappa;
  n.speed_m_s = 1.0;
  memcpy(n.pos0_m, d->pos0_m, sizeof n.pos0_m);
  const bw_kin_point roll = {0.0, psi};
  double t = s;
  bw_needle_pose p;
  assert_int_equal(bw_needle_sample(&n, &roll, 1, &t, 1, &p, NULL, 0), BW_OK);
  double R[9];
  bw_needle_quat_to_mat(p.quat, R);
  for (int i = 0; i < 3; ++i) q[i] = p.pos_m[i] + d->point_x_m * R[3 * i];
}

static void test_one_arc(void **state) {
  (void)state;
  const double kappa = 2.0;
  plain_table(kappa, 0.0);
  /* psi = 0 (left, in the plane) and 90 deg (up): 150 mm, 190 mm slid */
  const double psi[2] = {0.0, 0.5 * BW_PI}, s[2] = {0.15, 0.19};
  for (int c = 0; c < 2; ++c) {
    bw_plan_def d = deep_def();
    nose_on_circle(&d, kappa, psi[c], s[c], d.target_m);
    d.tol_m = 0.002;
    bw_plan_result r;
    char err[256];
    assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
    if (r.outcome != BW_PLAN_REACHED) print_message("%s (target %g %g %g)\n", r.why, d.target_m[0], d.target_m[1], d.target_m[2]);
    assert_int_equal(r.outcome, BW_PLAN_REACHED);
    assert_int_equal(r.narc, 1);
    assert_true(fabs(r.arc[0].psi_rad - psi[c]) < 1e-12);
    assert_true(r.arc[0].duty == 0.0);
    /* the nose passes the target at s: found within the 2 mm sub-step */
    assert_true(fabs(r.length_m - s[c]) <= d.tol_m + 0.002);
    assert_true(r.miss_m <= d.tol_m);
  }
}

static void test_outside_set(void **state) {
  (void)state;
  plain_table(2.0, 2.5); /* every roll turns the nose up: k2 < 0 everywhere */
  bw_plan_def d = deep_def();
  d.target_m[0] = 0.4;
  d.target_m[2] = d.pos0_m[2] - 0.03;
  bw_plan_result r;
  char err[256];
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_OUTSIDE_SET);
  assert_non_null(strstr(r.why, "reachable set"));
  /* the same target level with the start is not refused on that ground */
  d.target_m[2] = d.pos0_m[2];
  d.max_nodes = 2000;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_true(r.outcome != BW_PLAN_OUTSIDE_SET);
}

static void test_obstacles(void **state) {
  (void)state;
  plain_table(2.0, 0.0);
  /* a 16 mm sphere on the straight line: the plan passes it with its margin */
  bw_plan_def d = deep_def();
  d.target_m[0] = 0.8;
  d.target_m[2] = d.pos0_m[2];
  bw_plan_obstacle rock = {"rock", BW_PLAN_SPHERE, {0.5, 0.0, d.pos0_m[2]}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}, 0.008};
  d.nobstacle = 1;
  d.obstacle = &rock;
  bw_plan_result r;
  char err[256];
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  enum { CAP = 1000 };
  static double pos[3 * CAP], rot[9 * CAP];
  int n = 0;
  bw_plan_sample(&d, &r, 0.002, CAP, pos, rot, NULL, &n);
  assert_true(n > 10);
  for (int i = 0; i < n; ++i) assert_true(bw_plan_clearance(&d, &rot[9 * i], &pos[3 * i], NULL) > 0);
  /* without it the straight line is shorter */
  bw_plan_def f = d;
  f.nobstacle = 0;
  bw_plan_result rf;
  assert_int_equal(bw_plan_solve(&f, &rf, err, sizeof err), BW_OK);
  assert_true(rf.length_m < r.length_m);
  /* a wall across everything ahead: blocked, not unreachable */
  d.target_m[0] = 0.6;
  bw_plan_obstacle wall = {"wall", BW_PLAN_BOX, {0.45, 0.0, d.pos0_m[2]}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.01, 2.0, 2.0}, 0};
  d.obstacle = &wall;
  d.max_length_m = 0.5;
  d.max_nodes = 20000; /* both searches (with and without the wall) stop there */
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_BLOCKED);
  /* a target inside an obstacle is bad input */
  d.target_m[0] = 0.45;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "inside obstacle wall"));
}

/* the hysteresis (keep_cost_m, the arc being executed): a target on the
 * psi = 0 circle, the robot executing psi = 30 deg. Without the current arc
 * (or with it and no keep cost) the plan is the one psi = 0 arc; with a keep
 * cost of 50 mm it keeps 30 deg (a plan starting with it reaches, a little
 * longer); the robot executing psi = 180 deg (turning away) with a target
 * 60 mm ahead, keeping it would not reach within 1 mm at less than the keep
 * cost more: the plan changes the arc */
static void test_keep_current(void **state) {
  (void)state;
  const double kappa = 2.0;
  plain_table(kappa, 0.0);
  char err[256];
  bw_plan_result r;
  bw_plan_def d = deep_def();
  nose_on_circle(&d, kappa, 0.0, 0.15, d.target_m);
  d.tol_m = 0.005;
  d.has_current = 1;
  d.current_psi_rad = BW_PI / 6.0;
  d.current_duty = 0.0;
  d.keep_cost_m = 0.0;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  assert_true(fabs(r.arc[0].psi_rad) < 1e-12); /* the best: psi = 0 */
  const double best = r.length_m;
  d.keep_cost_m = 0.05;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  assert_true(fabs(r.arc[0].psi_rad - BW_PI / 6.0) < 1e-12); /* kept */
  assert_true(r.arc[0].duty == 0.0);
  assert_true(r.miss_m <= d.tol_m);
  assert_true(r.length_m <= best + d.keep_cost_m);
  /* the same arc given by another turn of psi is the same arc */
  d.current_psi_rad = BW_PI / 6.0 - 4.0 * BW_PI;
  bw_plan_result r2;
  assert_int_equal(bw_plan_solve(&d, &r2, err, sizeof err), BW_OK);
  assert_true(fabs(r2.arc[0].psi_rad - BW_PI / 6.0) < 1e-12);
  assert_true(r2.length_m == r.length_m);
  /* turning away from a near target: no plan keeps it, the arc changes */
  nose_on_circle(&d, kappa, 0.0, 0.06, d.target_m);
  d.tol_m = 0.001;
  d.current_psi_rad = BW_PI;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  assert_true(fabs(remainder(r.arc[0].psi_rad - BW_PI, 2.0 * BW_PI)) > 1e-6);
  assert_true(r.miss_m <= d.tol_m);
  /* a negative keep cost is refused */
  d.keep_cost_m = -0.01;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_EINPUT);
}

/* ---- the pose-dependent model ---- */

/* a row at a pose: the plain needle whose curvature is kappa (1 + grow
 * depth below z = -0.5) and whose speed is zero right of y = stall_y */
typedef struct {
  double kappa, grow, stall_y;
} pose_law;

static void pose_row(void *user, const double pos_m[3], const double R[9], double psi,
                     bw_needle_twist *row) {
  const pose_law *l = user;
  (void)R;
  const double k = l->kappa * (1.0 + l->grow * (-0.5 - pos_m[2]));
  row->psi_rad = psi;
  row->speed = pos_m[1] < l->stall_y ? 0.0 : 1.0;
  row->slip[0] = row->slip[1] = 0.0;
  row->turn[0] = -k * sin(psi);
  row->turn[1] = k * cos(psi);
}

/* the nose after s slid with psi held, walked by the needle model on the row */
static void nose_on_pose_model(const bw_plan_def *d, pose_law *l, double psi, double s,
                               double q[3]) {
  bw_needle_def n = bw_needle_default();
  n.speed_m_s = 1.0;
  n.table = rows;
  n.ntable = NROW;
  n.row = pose_row;
  n.row_user = l;
  n.row_step_m = 0.0005;
  memcpy(n.pos0_m, d->pos0_m, sizeof n.pos0_m);
  const bw_kin_point roll = {0.0, psi};
  bw_needle_pose p;
  assert_int_equal(bw_needle_sample(&n, &roll, 1, &s, 1, &p, NULL, 0), BW_OK);
  double R[9];
  bw_needle_quat_to_mat(p.quat, R);
  for (int i = 0; i < 3; ++i) q[i] = p.pos_m[i] + d->point_x_m * R[3 * i];
}

static void test_pose_constant(void **state) {
  (void)state;
  /* a row that is the table's everywhere: the same plan, the same end */
  plain_table(2.0, 0.0);
  pose_law l = {2.0, 0.0, -INFINITY};
  bw_plan_def d = deep_def();
  d.target_m[0] = 0.3;
  d.target_m[1] = 0.05;
  d.target_m[2] = d.pos0_m[2] + 0.02;
  bw_plan_result a, b;
  char err[256];
  assert_int_equal(bw_plan_solve(&d, &a, err, sizeof err), BW_OK);
  d.row = pose_row;
  d.row_user = &l;
  assert_int_equal(bw_plan_solve(&d, &b, err, sizeof err), BW_OK);
  assert_int_equal(a.outcome, BW_PLAN_REACHED);
  assert_int_equal(b.outcome, BW_PLAN_REACHED);
  assert_int_equal(a.narc, b.narc);
  for (int i = 0; i < a.narc; ++i) {
    assert_true(fabs(a.arc[i].psi_rad - b.arc[i].psi_rad) < 1e-12);
    assert_true(a.arc[i].duty == b.arc[i].duty);
    assert_true(fabs(a.arc[i].length_m - b.arc[i].length_m) < 1e-12);
  }
  for (int i = 0; i < 3; ++i) assert_true(fabs(a.end_nose_m[i] - b.end_nose_m[i]) < 1e-9);
  assert_true(fabs(a.duration_s - b.duration_s) < 1e-9 * a.duration_s);
}

static void test_pose_depth(void **state) {
  (void)state;
  /* the curvature doubles 0.1 m deeper (grow 10 /m): the target is 190 mm
   * along the psi = 270 deg (down) path of that model */
  plain_table(2.0, 0.0);
  pose_law l = {2.0, 10.0, -INFINITY};
  bw_plan_def d = deep_def();
  const double psi = 1.5 * BW_PI, s = 0.19;
  nose_on_pose_model(&d, &l, psi, s, d.target_m);
  d.tol_m = 0.002;
  /* the start's table (kappa 2 everywhere) does not reach it with that arc */
  bw_plan_result r;
  char err[256];
  d.max_nodes = 3000;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_true(r.outcome != BW_PLAN_REACHED || r.narc > 1 || fabs(r.arc[0].psi_rad - psi) > 1e-6);
  /* the pose model does, in one arc of that length */
  d.row = pose_row;
  d.row_user = &l;
  assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  assert_int_equal(r.narc, 1);
  assert_true(fabs(r.arc[0].psi_rad - psi) < 1e-12);
  assert_true(fabs(r.length_m - s) <= d.tol_m + 0.002);
  /* the plan's walk against the needle model's on the same row (0.5 mm
   * midpoint steps): the model held over pieces of step_m is second order in
   * them, 70 um at 20 mm over this arc, 4 times less at 10 mm */
  enum { CAP = 400 };
  static double pos[3 * CAP], rot[9 * CAP], sl[CAP];
  double err_m[2];
  for (int c = 0; c < 2; ++c) {
    bw_plan_def e = d;
    e.step_m = c ? 0.01 : 0.02;
    bw_plan_result one;
    memset(&one, 0, sizeof one);
    one.narc = 1;
    one.arc[0].psi_rad = psi;
    one.arc[0].length_m = s;
    int n = 0;
    bw_plan_sample(&e, &one, 0.002, CAP, pos, rot, sl, &n);
    assert_true(n > 2 && fabs(sl[n - 1] - s) < 1e-9);
    double q[3], e2 = 0.0;
    nose_on_pose_model(&d, &l, psi, s, q);
    for (int i = 0; i < 3; ++i) e2 += pow(pos[3 * (n - 1) + i] + d.point_x_m * rot[9 * (n - 1) + 3 * i] - q[i], 2);
    err_m[c] = sqrt(e2);
  }
  assert_true(err_m[0] < 1e-4);
  assert_true(err_m[1] < err_m[0] / 3.0);
  /* the plan's walk ends where the search found the target */
  int n = 0;
  bw_plan_sample(&d, &r, 0.002, CAP, pos, rot, sl, &n);
  double m2 = 0.0;
  for (int i = 0; i < 3; ++i)
    m2 += pow(pos[3 * (n - 1) + i] + d.point_x_m * rot[9 * (n - 1) + 3 * i] - d.target_m[i], 2);
  assert_true(sqrt(m2) <= d.tol_m);
  assert_true(r.miss_m <= d.tol_m);
}

static void test_pose_stall_pitch(void **state) {
  (void)state;
  plain_table(2.0, 0.0);
  char err[256];
  bw_plan_result r;
  /* the robot stalls right of y = -0.01: a target on the psi = 0 (left)
   * circle is reached by that arc as without the stall, one on the psi =
   * 180 deg (right) circle is not reached, every path to it entering it */
  pose_law l = {2.0, 0.0, -INFINITY};
  bw_plan_def d = deep_def();
  d.row = pose_row;
  d.row_user = &l;
  d.max_nodes = 1500;
  d.max_length_m = 0.3;
  for (int side = 0; side < 2; ++side) {
    nose_on_circle(&d, 2.0, side ? BW_PI : 0.0, 0.15, d.target_m);
    for (int stall = 0; stall < 2; ++stall) {
      l.stall_y = stall ? -0.01 : -INFINITY;
      assert_int_equal(bw_plan_solve(&d, &r, err, sizeof err), BW_OK);
      if (!side || !stall) {
        assert_int_equal(r.outcome, BW_PLAN_REACHED);
        assert_int_equal(r.narc, 1);
      } else {
        assert_int_equal(r.outcome, BW_PLAN_NOT_FOUND);
      }
    }
  }
  /* the pitch limit: the target on the psi = 90 deg (up) circle 190 mm
   * along is at 22 deg of pitch: reached within 25 deg, every pose of the
   * plan inside it; not within 15 deg */
  bw_plan_def f = deep_def();
  nose_on_circle(&f, 2.0, 0.5 * BW_PI, 0.19, f.target_m);
  f.max_nodes = 3000;
  f.max_pitch_rad = 25.0 * BW_PI / 180.0;
  assert_int_equal(bw_plan_solve(&f, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_REACHED);
  enum { CAP = 1000 };
  static double pos[3 * CAP], rot[9 * CAP];
  int n = 0;
  bw_plan_sample(&f, &r, 0.002, CAP, pos, rot, NULL, &n);
  assert_true(n > 10);
  for (int i = 0; i < n; ++i) assert_true(fabs(rot[9 * i + 6]) <= sin(f.max_pitch_rad) + 1e-12);
  f.max_pitch_rad = 15.0 * BW_PI / 180.0;
  assert_int_equal(bw_plan_solve(&f, &r, err, sizeof err), BW_OK);
  assert_int_equal(r.outcome, BW_PLAN_NOT_FOUND);
  /* a limit of pi / 2 or more is refused */
  f.max_pitch_rad = 0.5 * BW_PI;
  assert_int_equal(bw_plan_solve(&f, &r, err, sizeof err), BW_EINPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_one_arc),
      cmocka_unit_test(test_outside_set),
      cmocka_unit_test(test_obstacles),
      cmocka_unit_test(test_keep_current),
      cmocka_unit_test(test_pose_constant),
      cmocka_unit_test(test_pose_depth),
      cmocka_unit_test(test_pose_stall_pitch),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
