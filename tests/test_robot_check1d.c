/* tests/test_robot_check1d.c — the 3D robot in 1-D check mode (engine, three
 * bodies, stick rows, inner friction as a bounded impulse) against the exact
 * event-driven reduced thrust model (robot/include/thrust.h): same parameters, both stop
 * sides (one per program, BW_CHECK1D_SIDE), forward, reversed and stuck cases
 * (14 sets in all); and first-order convergence in dt. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "robot.h"
#include "test_engine_fixture.h"

/* the program runs one stop side's cases (built twice: 0 rear, 1 front) so
 * that each stays well under 20 s with the sanitizers */
#ifndef BW_CHECK1D_SIDE
#define BW_CHECK1D_SIDE 0
#endif

typedef struct {
  int side;       /* stop side */
  double fwd_n;   /* f_fwd */
  double back_n;  /* f_back */
  double freq_hz; /* square wave */
  double fmax_n;  /* F_max */
  int saturate;
  double gap_m;   /* x_c */
} case_def;

static void defs_of(const case_def *c, bw_robot_def *rd, bw_thrust_def *td) {
  *rd = bw_robot_default();
  rd->check_1d = 1;
  rd->stop_side = (bw_robot_stop_side)c->side;
  rd->check_fwd_n = c->fwd_n;
  rd->check_back_n = c->back_n;
  rd->solenoid.freq_hz = c->freq_hz;
  rd->solenoid.fmax_n = c->fmax_n;
  rd->solenoid.saturate = c->saturate;
  rd->impact_gap_m = c->gap_m;
  *td = bw_thrust_default();
  td->stop_side = (bw_thrust_stop_side)c->side;
  td->drag_fwd_n = c->fwd_n;
  td->drag_back_n = c->back_n;
  td->freq_hz = c->freq_hz;
  td->fmax_n = c->fmax_n;
  td->saturate = c->saturate;
  td->impact_gap_m = c->gap_m;
  /* the same Table II values on both sides, read from the robot def */
  td->shell_mass_kg = rd->shell_mass_kg;
  td->inner_mass_kg = rd->inner_mass_kg;
  td->inner_friction = rd->inner_friction;
  td->spring_n_m = rd->spring_n_m;
  td->impact_spring_n_m = rd->impact_spring_n_m;
  td->solenoid_coeff_n_m = rd->solenoid.coeff_n_m;
  td->duty = rd->solenoid.duty;
  td->gravity_m_s2 = rd->gravity_m_s2;
}

/* net shell displacement after `cycles` cycles of the 3D robot at step dt;
 * frac (may be NULL) receives the time fractions of the four states */
static double run_3d_states(const bw_robot_def *rd, double dt, int cycles, double frac[4]) {
  char err[256];
  bw_engine_def ed = bw_engine_default();
  ed.dt_s = dt;
  bw_engine *e = bw_engine_create(&ed, err, sizeof err);
  assert_non_null(e);
  bw_robot *r = NULL;
  assert_int_equal(bw_robot_build(e, rd, &r, err, sizeof err), BW_OK);
  long n = lround(cycles / rd->solenoid.freq_hz / dt);
  long count[4] = {0, 0, 0, 0};
  bw_status st = BW_OK;
  for (long i = 0; i < n && st == BW_OK; ++i) {
    st = bw_robot_advance(r, 1, err, sizeof err);
    bw_robot_snapshot s;
    bw_robot_get_snapshot(r, &s);
    count[s.code]++;
  }
  if (st != BW_OK) print_error("%s\n", err);
  assert_int_equal(st, BW_OK);
  if (frac)
    for (int k = 0; k < 4; ++k) frac[k] = (double)count[k] / (double)n;
  bw_robot_snapshot s;
  assert_int_equal(bw_robot_get_snapshot(r, &s), BW_OK);
  /* confined to the axis: the rail holds the shell on its initial line */
  bw_pose p;
  assert_int_equal(bw_robot_body_pose(r, BW_ROBOT_SHELL, &p, NULL), BW_OK);
  assert_true(fabs(p.pos_m[1]) < 1e-9 && fabs(p.pos_m[2] - rd->pos_m[2]) < 1e-9);
  bw_robot_free(r);
  bw_engine_destroy(e);
  return s.s1_m;
}

static double run_3d(const bw_robot_def *rd, double dt, int cycles) {
  return run_3d_states(rd, dt, cycles, NULL);
}

static double run_reduced_states(const bw_thrust_def *td, int cycles, double frac[4]) {
  char err[256];
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = cycles;
  o.skip_cycles = 0;
  bw_thrust_summary sm;
  assert_int_equal(bw_thrust_run(td, &o, &sm, err, sizeof err), BW_OK);
  if (frac)
    for (int k = 0; k < 4; ++k) frac[k] = sm.state_fraction[k];
  return sm.net_displacement_m;
}

static double run_reduced(const bw_thrust_def *td, int cycles) {
  return run_reduced_states(td, cycles, NULL);
}

/* >= 10 sets: both stop sides; forward, reversed and stuck; asymmetric bounds
 * (a bevel tip), other frequencies, the linear law and an impact gap */
static const case_def cases[] = {
    /* side  fwd     back    f      Fmax sat gap   — reduced result after 20 cycles */
    {0, 1.4475, 1.4475, 10.0, 2.0, 1, 0.0},   /* reversed, -3.70 mm */
    {0, 1.0, 1.0, 10.0, 2.0, 1, 0.0},         /* forward, +1.83 mm */
    {0, 0.3, 0.3, 5.56, 2.0, 1, 0.0},         /* reversed, -16.2 mm */
    {0, 0.2, 0.6, 12.0, 2.0, 1, 0.0},         /* forward, +25.3 mm */
    {0, 1.4475, 0.8, 8.0, 2.0, 1, 0.0},       /* reversed, -32.6 mm */
    {0, 20.0, 20.0, 10.0, 2.0, 1, 0.0},       /* stuck: 0 */
    {1, 1.0, 1.0, 10.0, 2.0, 1, 0.0},         /* forward, +1.05 mm */
    {1, 0.5, 0.5, 10.0, 2.0, 1, 0.0},         /* forward, +41.9 mm */
    {1, 0.2, 0.6, 12.0, 2.0, 1, 0.0},         /* forward, +138 mm */
    {1, 1.4475, 0.8, 8.0, 2.0, 1, 0.0},       /* reversed, -29.8 mm */
    {1, 4.0, 4.0, 10.0, 2.0, 1, 0.0},         /* stuck: 0 */
    {1, 0.5, 0.5, 10.0, 1.5, 0, 0.0},         /* linear law (7) */
    {1, 0.5, 0.5, 10.0, 2.0, 1, 0.001},       /* impact gap 1 mm */
    {0, 0.5, 0.5, 10.0, 1.5, 0, 0.0},         /* linear law, stop at the rear */
};

/* dt = 2e-5 s (5000 steps per 10 Hz cycle) gives agreement within 0.4 % in
 * every case (measured); 1e-4 s is not enough (up to 1.3 %) */
static void test_check1d_matches_reduced(void **state) {
  (void)state;
  const double dt = 2e-5;
  int nmoving = 0, nstuck = 0, nfwd = 0, nback = 0, sides[2] = {0, 0};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    if (cases[k].side != BW_CHECK1D_SIDE) continue;
    bw_robot_def rd;
    bw_thrust_def td;
    defs_of(&cases[k], &rd, &td);
    double fr[4], f3[4];
    double red = run_reduced_states(&td, 20, fr), s3 = run_3d_states(&rd, dt, 20, f3);
    print_message("case %zu (side %d): reduced %+.6e m, 3D %+.6e m; states (SS SlS SSl SlSl) "
                  "%.3f %.3f %.3f %.3f vs %.3f %.3f %.3f %.3f\n",
                  k, cases[k].side, red, s3, fr[0], fr[1], fr[2], fr[3], f3[0], f3[1], f3[2],
                  f3[3]);
    /* the four-state code of the status agrees with Table I's states in time */
    for (int q = 0; q < 4; ++q) assert_true(fabs(fr[q] - f3[q]) < 0.01);
    sides[cases[k].side]++;
    if (red == 0.0) {
      /* stuck: exact stick rows keep the shell at exactly 0 */
      assert_true(s3 == 0.0);
      ++nstuck;
    } else {
      assert_true(fabs(s3 - red) <= 0.01 * fabs(red));
      ++nmoving;
      nfwd += red > 0;
      nback += red < 0;
    }
  }
  /* this side's share of the >= 10 sets: forward, reversed and stuck */
  assert_true(nmoving + nstuck >= 7 && nstuck >= 1 && nfwd >= 1 && nback >= 1);
  assert_true(sides[BW_CHECK1D_SIDE] >= 7);
}

/* the time-stepping error shrinks with dt, about first order */
static void test_check1d_converges(void **state) {
  (void)state;
  const int conv[] = {0, 7}; /* one case per stop side */
  const double dts[] = {1e-4, 5e-5, 2.5e-5};
  {
    const int c = BW_CHECK1D_SIDE;
    bw_robot_def rd;
    bw_thrust_def td;
    defs_of(&cases[conv[c]], &rd, &td);
    double red = run_reduced(&td, 20), e[3];
    for (int i = 0; i < 3; ++i) {
      e[i] = fabs(run_3d(&rd, dts[i], 20) - red) / fabs(red);
      print_message("case %d dt %g: relative error %.3e\n", conv[c], dts[i], e[i]);
    }
    assert_true(e[1] < e[0] && e[2] < e[1]);
    /* dt shrinks 4x: first order would give 4x; ask for at least 2.5x */
    assert_true(e[2] < e[0] / 2.5);
    assert_true(e[2] < 0.01);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_check1d_matches_reduced),
      cmocka_unit_test(test_check1d_converges),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
