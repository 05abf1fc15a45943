/* tests/test_cosim_def.c — the co-simulation loop built from a bw_cosim_def in
 * C, without any scenario file: the 1-D check against the exact thrust model,
 * a medium run's sampling and bit-reproducibility, and the def parts a
 * refused create names. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cosim.h"

static char err[1024];

/* the loop's 1-D check mode against the exact hybrid thrust model with the
 * same Table II parameters and drag: two independent methods (event-driven
 * exact solution vs the engine's LCP at dt) agree on the shell's progress */
static void test_check_1d_matches_thrust_model(void **state) {
  (void)state;
  bw_thrust_def td = bw_thrust_default();
  /* the experiments' robot: 11.5 V at 0.2 N/V, the impact stop in front, 5 Hz
   * (it moves forward only with the front stop, docs/reduced-models.md) */
  td.fmax_n = 2.3;
  td.stop_side = BW_THRUST_STOP_FRONT;
  td.freq_hz = 5.0;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 10;
  o.skip_cycles = 0;
  bw_thrust_summary ts;
  assert_int_equal(bw_thrust_run(&td, &o, &ts, err, sizeof err), BW_OK);

  bw_cosim_def d = bw_cosim_default();
  d.duration_s = o.cycles / td.freq_hz;
  d.sample_hz = 100.0;
  d.robot.solenoid.fmax_n = td.fmax_n;
  d.robot.solenoid.freq_hz = td.freq_hz;
  d.robot.stop_side = BW_ROBOT_STOP_FRONT;
  d.robot.check_1d = 1;
  d.robot.check_fwd_n = td.drag_fwd_n;
  d.robot.check_back_n = td.drag_back_n;
  bw_cosim *c = NULL;
  bw_cosim_def_part part;
  assert_int_equal(bw_cosim_create(&d, &c, &part, NULL, err, sizeof err), BW_OK);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(bw_cosim_run(c, &t, &sum, NULL, err, sizeof err), BW_OK);
  assert_int_equal(t.n, (int)lround(d.duration_s * d.sample_hz) + 1);
  assert_int_equal(sum.steps, lround(d.duration_s / d.engine.dt_s));
  /* the rail: no lateral motion */
  for (int i = 0; i < t.n; ++i) assert_true(fabs(t.pos[3 * i + 1]) < 1e-9);
  double rel = fabs(sum.net_displacement_m - ts.net_displacement_m) / ts.net_displacement_m;
  print_message("1-D check: cosim %.6g m, exact %.6g m, relative error %.3g\n",
                sum.net_displacement_m, ts.net_displacement_m, rel);
  assert_true(ts.net_displacement_m > 0.01); /* it burrows: > 1 cm in 2 s */
  assert_true(rel < 0.01);
  bw_traj_free(&t);
  bw_cosim_free(c);
}

/* a short medium run from the defaults (paper law, the parametric robot 45 mm
 * deep): samples on the def's grid, progress along the axis, and the same
 * bytes from two co-simulations built from one def */
static void test_medium_run_reproducible(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.duration_s = 0.3;
  d.sample_hz = 100.0;
  d.medium.law = BW_LAW_RFT;
  d.robot.solenoid.fmax_n = 2.3;
  d.robot.solenoid.freq_hz = 5.0;
  d.robot.stop_side = BW_ROBOT_STOP_FRONT;
  bw_traj t[2];
  bw_run_summary sum[2];
  for (int k = 0; k < 2; ++k) {
    bw_cosim *c = NULL;
    assert_int_equal(bw_cosim_create(&d, &c, NULL, NULL, err, sizeof err), BW_OK);
    assert_true(bw_cosim_facet_count(c) > 0);
    assert_int_equal(bw_cosim_run(c, &t[k], &sum[k], NULL, err, sizeof err), BW_OK);
    /* a second run of the same co-simulation is refused */
    bw_traj t2;
    bw_run_summary s2;
    assert_int_equal(bw_cosim_run(c, &t2, &s2, NULL, err, sizeof err), BW_EINPUT);
    bw_traj_free(&t2);
    bw_cosim_free(c);
  }
  assert_int_equal(t[0].n, 31);
  assert_true(fabs(t[0].t[30] - 0.3) < 1e-12);
  assert_string_equal(sum[0].model, "cosim");
  print_message("medium run: net %.6g m\n", sum[0].net_displacement_m);
  assert_true(sum[0].net_displacement_m > 1e-3); /* about 15 mm/s */
  assert_int_equal(t[1].n, t[0].n);
  assert_memory_equal(t[0].pos, t[1].pos, sizeof(double) * 3 * (size_t)t[0].n);
  assert_memory_equal(t[0].quat, t[1].quat, sizeof(double) * 4 * (size_t)t[0].n);
  assert_true(sum[0].net_displacement_m == sum[1].net_displacement_m);
  for (int k = 0; k < 2; ++k) bw_traj_free(&t[k]);
}

/* a refused def names its part (and the obstacle) */
static void test_refused_parts(void **state) {
  (void)state;
  bw_cosim *c = NULL;
  bw_cosim_def_part part;
  int index;
  bw_cosim_def d = bw_cosim_default();
  d.duration_s = 0.0;
  assert_int_equal(bw_cosim_create(&d, &c, &part, &index, err, sizeof err), BW_EINPUT);
  assert_int_equal(part, BW_COSIM_DEF_LOOP);
  assert_null(c);

  d = bw_cosim_default();
  d.medium.friction = -1.0;
  assert_int_equal(bw_cosim_create(&d, &c, &part, &index, err, sizeof err), BW_EINPUT);
  assert_int_equal(part, BW_COSIM_DEF_MEDIUM);

  d = bw_cosim_default();
  d.engine.dt_s = -1.0;
  assert_int_equal(bw_cosim_create(&d, &c, &part, &index, err, sizeof err), BW_EINPUT);
  assert_int_equal(part, BW_COSIM_DEF_ENGINE);

  d = bw_cosim_default();
  bw_engine_obstacle_def ob[2] = {bw_engine_obstacle_default(BW_ENGINE_SHAPE_SPHERE),
                                  bw_engine_obstacle_default(BW_ENGINE_SHAPE_SPHERE)};
  ob[0].shape.pos_m[0] = 0.5;
  ob[0].shape.radius_m = 0.02;
  ob[1].shape.radius_m = -1.0;
  d.nobstacle = 2;
  d.obstacle = ob;
  assert_int_equal(bw_cosim_create(&d, &c, &part, &index, err, sizeof err), BW_EINPUT);
  assert_int_equal(part, BW_COSIM_DEF_OBSTACLE);
  assert_int_equal(index, 1);

  d = bw_cosim_default();
  d.disturbed_res_m = 0.0;
  assert_int_not_equal(bw_cosim_create(&d, &c, &part, &index, err, sizeof err), BW_OK);
  assert_int_equal(part, BW_COSIM_DEF_DISTURBED);
  assert_null(c);
}

/* warnings are counted by kind, the first message kept: contacts past the
 * engine's max_contacts (the tip pressed 0.5 mm into a box, at most 1
 * contact per step), and segments past BW_MAX_SEGMENTS in the fits */
static void test_warnings_counted(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.duration_s = 0.05;
  d.sample_hz = 100.0;
  d.engine.max_contacts = 1;
  bw_engine_obstacle_def box = bw_engine_obstacle_default(BW_ENGINE_SHAPE_BOX);
  box.name = "wall";
  box.shape.pos_m[0] = d.robot.geometry.length_m + 0.02 - 5e-4;
  box.shape.pos_m[2] = d.robot.pos_m[2];
  box.shape.sides_m[0] = box.shape.sides_m[1] = box.shape.sides_m[2] = 0.04;
  d.nobstacle = 1;
  d.obstacle = &box;
  bw_cosim *c = NULL;
  assert_int_equal(bw_cosim_create(&d, &c, NULL, NULL, err, sizeof err), BW_OK);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(bw_cosim_run(c, &t, &sum, NULL, err, sizeof err), BW_OK);
  const bw_warning_stat *w = &sum.warning[BW_WARN_CONTACTS];
  print_message("contacts past max: %ld, first: %s\n", w->count, w->first);
  assert_true(w->count > 0);
  assert_non_null(strstr(w->first, "max_contacts = 1"));
  assert_true(w->first_t_s > 0 && w->first_t_s <= d.duration_s);
  assert_int_equal(sum.warning[BW_WARN_SAMPLES].count, 0);
  assert_string_equal(bw_warning_name(BW_WARN_CONTACTS), "contacts_past_max");
  bw_traj_free(&t);
  bw_cosim_free(c);

  /* a straight path cut into 70 segments by a roll schedule: 64 fitted
   * (straight: radius inf), 6 counted */
  enum { N = 701, NSEG = 70 };
  assert_int_equal(bw_traj_alloc(&t, N, err, sizeof err), BW_OK);
  for (int i = 0; i < N; ++i) {
    t.t[i] = 0.1 * i;
    t.pos[3 * i] = 0.001 * i;
  }
  t.n = N;
  bw_kin_point roll[NSEG];
  for (int k = 0; k < NSEG; ++k) roll[k] = (bw_kin_point){(double)k, 0.0};
  memset(&sum, 0, sizeof sum);
  assert_int_equal(bw_run_fit_segments(roll, NSEG, 0, 0.2, &t, &sum, err, sizeof err), BW_OK);
  assert_int_equal(sum.nseg, BW_MAX_SEGMENTS);
  assert_true(isinf(sum.seg[0].radius_m));
  assert_int_equal(sum.warning[BW_WARN_SEGMENT_FIT].count, NSEG - BW_MAX_SEGMENTS);
  bw_traj_free(&t);
}

/* the def's one gravity reaches the engine, the robot and the medium: a run
 * whose sub-defs say other gravities gives the same bytes, the model's def
 * reads the propagated values, and a different gravity gives another path */
static void test_gravity_owned_once(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.duration_s = 0.2;
  d.sample_hz = 100.0;
  d.medium.law = BW_LAW_PAPER; /* its stress is gamma rho g d: g matters */
  d.robot.solenoid.fmax_n = 2.3;
  d.robot.solenoid.freq_hz = 5.0;
  d.robot.inner_friction = 0.05; /* mu1 m2 g: g matters */
  d.robot.geometry.mesh_edge_m = 0.008;
  bw_cosim_def odd = d;
  odd.engine.gravity_m_s2[0] = 3.0, odd.engine.gravity_m_s2[2] = 1.0;
  odd.robot.gravity_m_s2 = 1.0;
  odd.medium.gravity_m_s2 = 2.0;
  bw_cosim_def moon = d;
  moon.gravity_m_s2[2] = -1.62;
  const bw_cosim_def *defs[3] = {&d, &odd, &moon};
  bw_traj t[3];
  bw_run_summary sum[3];
  for (int k = 0; k < 3; ++k) {
    bw_cosim_model *m = NULL;
    assert_int_equal(bw_cosim_model_create(defs[k], &m, NULL, NULL, err, sizeof err), BW_OK);
    const bw_cosim_def *md = bw_cosim_model_def(m);
    double g = -defs[k]->gravity_m_s2[2];
    assert_true(md->engine.gravity_m_s2[0] == 0 && md->engine.gravity_m_s2[2] == -g);
    assert_true(md->robot.gravity_m_s2 == g && md->medium.gravity_m_s2 == g);
    bw_cosim_model_free(m);
    bw_cosim *c = NULL;
    assert_int_equal(bw_cosim_create(defs[k], &c, NULL, NULL, err, sizeof err), BW_OK);
    assert_int_equal(bw_cosim_run(c, &t[k], &sum[k], NULL, err, sizeof err), BW_OK);
    bw_cosim_free(c);
  }
  assert_int_equal(t[1].n, t[0].n);
  assert_memory_equal(t[0].pos, t[1].pos, sizeof(double) * 3 * (size_t)t[0].n);
  assert_memory_equal(t[0].quat, t[1].quat, sizeof(double) * 4 * (size_t)t[0].n);
  assert_true(sum[2].net_displacement_m != sum[0].net_displacement_m);
  /* weightless: the engine and the robot get 0, the medium keeps its own g */
  bw_cosim_def w = d;
  w.gravity_m_s2[2] = 0.0;
  bw_cosim_model *m = NULL;
  assert_int_equal(bw_cosim_model_create(&w, &m, NULL, NULL, err, sizeof err), BW_OK);
  const bw_cosim_def *md = bw_cosim_model_def(m);
  assert_true(md->engine.gravity_m_s2[2] == 0 && md->robot.gravity_m_s2 == 0);
  assert_true(md->medium.gravity_m_s2 == 9.81);
  bw_cosim_model_free(m);
  /* not finite: refused as the loop's */
  w.gravity_m_s2[1] = NAN;
  bw_cosim_def_part part = BW_COSIM_DEF_NONE;
  assert_int_equal(bw_cosim_model_create(&w, &m, &part, NULL, err, sizeof err), BW_EINPUT);
  assert_int_equal(part, BW_COSIM_DEF_LOOP);
  for (int k = 0; k < 3; ++k) bw_traj_free(&t[k]);
}

/* the turn table from a def: rows on the step's angles, the start's roll at
 * speed 1, and the mirror y -> -y (gravity and the surface unchanged) mapping
 * the bevel at 0 deg onto the bevel at 180 deg: sideslip along y and the turn
 * about z change sign, the turn about y and the speed do not; at 90 and
 * 270 deg the bevel is its own mirror image, so those two vanish. The balance
 * is solved to a residual, not exactly: the mirror pairs measured agree to
 * 0.03-0.4 % of |k| at 8, 4 and 2 mm facets alike (no trend with the mesh), so
 * the bound is 1 % of |k| for the turn and the sideslip */
static void test_turn_table(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.medium.law = BW_LAW_RFT;
  d.robot.geometry.mesh_edge_m = 0.008;
  d.robot.solenoid.fmax_n = 2.3;
  d.robot.solenoid.freq_hz = 5.0;
  d.robot.stop_side = BW_ROBOT_STOP_FRONT;
  bw_turn_table_def t = bw_turn_table_default();
  t.step_deg = 90.0;
  t.thrust.fmax_n = 2.3;
  t.thrust.freq_hz = 5.0;
  t.thrust.stop_side = BW_THRUST_STOP_FRONT;
  t.run.cycles = 20;
  t.run.skip_cycles = 5;
  bw_needle_twist rows[8];
  int n = 0;
  bw_turn_table_fail f;
  assert_int_equal(bw_cosim_turn_table(&d, &t, rows, 8, &n, &f, err, sizeof err), BW_OK);
  assert_int_equal(n, 4);
  for (int i = 0; i < n; ++i) {
    assert_true(rows[i].psi_rad == i * 90.0 * BW_DEG);
    print_message("psi %3.0f deg: speed %.6f slip (%.3e, %.3e) turn (%.4f, %.4f) 1/m\n",
                  rows[i].psi_rad / BW_DEG, rows[i].speed, rows[i].slip[0], rows[i].slip[1],
                  rows[i].turn[0], rows[i].turn[1]);
  }
  assert_true(rows[0].speed == 1.0);
  double k = fmax(fabs(rows[0].turn[0]), fabs(rows[0].turn[1]));
  assert_true(fabs(rows[0].turn[1]) > 0.1); /* it turns in the horizontal plane */
  const double tol = 0.01 * k, stol = 0.01 * fabs(rows[0].slip[0]);
  assert_true(fabs(rows[2].turn[1] + rows[0].turn[1]) <= tol);
  assert_true(fabs(rows[2].turn[0] - rows[0].turn[0]) <= tol);
  assert_true(fabs(rows[2].slip[0] + rows[0].slip[0]) <= stol);
  assert_true(fabs(rows[2].slip[1] - rows[0].slip[1]) <= stol);
  assert_true(fabs(rows[2].speed - 1.0) <= 1e-6); /* the axial resistance is mirror-exact */
  for (int i = 1; i < 4; i += 2) {
    assert_true(fabs(rows[i].turn[1]) <= tol);
    assert_true(fabs(rows[i].slip[0]) <= stol);
  }
  /* pitching (about y) at 90 and 270 deg, where the bevel faces up and down */
  assert_true(fabs(rows[1].turn[0]) > 0.1 && fabs(rows[3].turn[0]) > 0.1);
  /* the drag fixed: the speed no longer depends on the roll */
  t.fixed_drag_fwd = t.fixed_drag_back = 1;
  t.thrust.drag_fwd_n = t.thrust.drag_back_n = 0.8;
  assert_int_equal(bw_cosim_turn_table(&d, &t, rows, 8, &n, &f, err, sizeof err), BW_OK);
  for (int i = 0; i < n; ++i) assert_true(rows[i].speed == 1.0);
  /* refused: the paper law (it does not steer), a step out of range, too few rows */
  bw_cosim_def p = d;
  p.medium.law = BW_LAW_PAPER;
  assert_int_equal(bw_cosim_turn_table(&p, &t, rows, 8, &n, &f, err, sizeof err), BW_EINPUT);
  assert_int_equal(n, 0);
  t.step_deg = 0.0;
  assert_int_equal(bw_cosim_turn_table(&d, &t, rows, 8, &n, &f, err, sizeof err), BW_EINPUT);
  t.step_deg = 30.0;
  assert_int_equal(bw_cosim_turn_table(&d, &t, rows, 8, &n, &f, err, sizeof err), BW_EINPUT);
  /* a row whose co-simulation is refused is named, with the part */
  bw_cosim_def bad = d;
  bad.disturbed_res_m = -1.0;
  t.step_deg = 90.0;
  assert_int_equal(bw_cosim_turn_table(&bad, &t, rows, 8, &n, &f, err, sizeof err), BW_EINPUT);
  assert_int_equal(f.row, 0);
  assert_int_equal(f.part, BW_COSIM_DEF_DISTURBED);
  assert_non_null(strstr(err, "turn table row at psi = 0 deg: "));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_check_1d_matches_thrust_model),
      cmocka_unit_test(test_medium_run_reproducible),
      cmocka_unit_test(test_refused_parts),
      cmocka_unit_test(test_warnings_counted),
      cmocka_unit_test(test_gravity_owned_once),
      cmocka_unit_test(test_turn_table),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
