/* tests/test_plan.c — the planner (plan/plan.h) on analytic cases: a target
 * on a known circle is reached by that one constant arc; a target below the
 * start is outside the reachable set of a model that only climbs; a wall is
 * blocking; an obstacle on the straight line is passed with its margin; a
 * replan keeps the arc being executed while a plan starting with it reaches
 * (the hysteresis), and changes it when none does */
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_one_arc),
      cmocka_unit_test(test_outside_set),
      cmocka_unit_test(test_obstacles),
      cmocka_unit_test(test_keep_current),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
