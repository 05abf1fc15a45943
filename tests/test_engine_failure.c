/* tests/test_engine_failure.c — engine failures become statuses: ODE's
 * internal assertions (a NaN quaternion) end the step with BW_EDIVERGED
 * naming the time and the body instead of aborting the process, the failed
 * world refuses further steps, other worlds and threads are unaffected; and
 * the state that produced the NaN quaternion (a hull grazing a sphere at
 * zero depth: libccd's zero contact normal) is handled before ODE sees it */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "engine.h"
#include "test_engine_fixture.h"

/* the robot's tip hull (its frame), its pose and a 10 mm sphere obstacle as
 * recorded in the step of `burrow run scenarios/s_curve.ini` with a sphere
 * rock at (0.36, 0.048, -0.045) m where ODE aborted (t = 11.997 s): the tip
 * slides along the rock's side at a depth of 2e-16 m and libccd returns the
 * contact with a zero normal */
static const double TIP_PTS[][3] = {
    {0.06973867563179223, 0.025629543863229954, 0.014982859352366698},
    {-0.013007458286100615, 0.003189878806530985, 0.014581705947275876},
    {0.018538673621241175, -0.0039307910800710751, 0.014581705947275876},
    {0.068738675631792229, 0.027361594670798833, 0.014982859352366698},
    {-0.013007458286100615, -0.00037045613677004502, 0.014982859352366698},
    {-0.013007458286100615, -0.0073125959626509753, 0.013398361238805404},
    {0.024705354635001425, -0.00037045613677004502, 0.014982859352366698},
    {-0.013007458286100615, 0.0096053806929696905, 0.011492163071855174},
    {-0.013007458286100615, -0.010346292966509782, 0.011492163071855176},
    {0.0074266983978753531, -0.010346292966509782, 0.011492163071855176},
    {-0.013007458286100615, 0.01213884758271843, 0.0089586961821064327},
    {-0.013007458286100615, -0.012879759856258518, 0.0089586961821064397},
    {-0.013007458286100615, 0.0065716836891108856, 0.013398361238805404},
    {-0.00026302704891539852, -0.014785958023208751, 0.0059249991782476296},
    {-0.013007458286100615, -0.0039307910800710751, 0.014581705947275876},
    {-0.013007458286100615, -0.014785958023208751, 0.0059249991782476296},
    {0.0030386050255370445, -0.012879759856258518, 0.0089586961821064397},
    {-0.013007458286100615, 0.015228390458139132, 0.0025431942956677276},
    {-0.013007458286100615, -0.015969302731679225, 0.0025431942956677224},
    {-0.0023126402068540663, -0.015969302731679225, 0.0025431942956677224},
    {-0.013007458286100615, 0.015629543863229955, -0.0010171406476333028},
    {-0.013007458286100615, -0.016370456136770045, -0.0010171406476333009},
    {-0.0023126402068540663, -0.015969302731679225, -0.0045774755909343242},
    {0.068738675631792229, 0.027361594670798833, -0.017017140647633305},
    {0.06973867563179223, 0.025629543863229954, -0.017017140647633305},
    {-0.013007458286100615, -0.00037045613677004892, -0.017017140647633305},
    {-0.013007458286100615, -0.015969302731679225, -0.0045774755909343242},
    {-0.013007458286100615, 0.014045045749668663, -0.0079592804735142235},
    {-0.00026302704891539852, -0.014785958023208753, -0.0079592804735142322},
    {-0.013007458286100615, -0.01287975985625852, -0.010992977477373043},
    {-0.013007458286100615, 0.01522839045813913, -0.0045774755909343372},
    {-0.013007458286100615, 0.0065716836891108821, -0.01543264253407201},
    {-0.013007458286100615, 0.012138847582718429, -0.010992977477373041},
    {-0.013007458286100615, -0.0039307910800710794, -0.016615987242542481},
    {-0.013007458286100615, 0.009605380692969687, -0.013526444367121781},
    {0.012681215743328283, -0.0073125959626509788, -0.015432642534072007},
    {-0.013007458286100615, -0.010346292966509785, -0.013526444367121778},
    {-0.013007458286100615, -0.0073125959626509788, -0.015432642534072007},
    {-0.013007458286100615, 0.0031898788065309672, -0.016615987242542485},
    {0.06973867563179223, 0.025629543863229954, 0.014982859352366698},
    {-0.013007458286100615, 0.003189878806530985, 0.014581705947275876},
    {0.018538673621241175, -0.0039307910800710751, 0.014581705947275876},
    {0.068738675631792229, 0.027361594670798833, 0.014982859352366698},
    {-0.013007458286100615, -0.00037045613677004502, 0.014982859352366698},
    {-0.013007458286100615, -0.0073125959626509753, 0.013398361238805404},
    {0.024705354635001425, -0.00037045613677004502, 0.014982859352366698},
    {-0.013007458286100615, 0.0096053806929696905, 0.011492163071855174},
    {-0.013007458286100615, -0.010346292966509782, 0.011492163071855176},
    {0.0074266983978753531, -0.010346292966509782, 0.011492163071855176},
    {-0.013007458286100615, 0.01213884758271843, 0.0089586961821064327},
    {-0.013007458286100615, -0.012879759856258518, 0.0089586961821064397},
    {-0.013007458286100615, 0.0065716836891108856, 0.013398361238805404},
    {-0.00026302704891539852, -0.014785958023208751, 0.0059249991782476296},
    {-0.013007458286100615, -0.0039307910800710751, 0.014581705947275876},
    {-0.013007458286100615, -0.014785958023208751, 0.0059249991782476296},
    {0.0030386050255370445, -0.012879759856258518, 0.0089586961821064397},
    {-0.013007458286100615, 0.015228390458139132, 0.0025431942956677276},
    {-0.013007458286100615, -0.015969302731679225, 0.0025431942956677224},
    {-0.0023126402068540663, -0.015969302731679225, 0.0025431942956677224},
    {-0.013007458286100615, 0.015629543863229955, -0.0010171406476333028},
    {-0.013007458286100615, -0.016370456136770045, -0.0010171406476333009},
    {-0.0023126402068540663, -0.015969302731679225, -0.0045774755909343242},
    {0.068738675631792229, 0.027361594670798833, -0.017017140647633305},
    {0.06973867563179223, 0.025629543863229954, -0.017017140647633305},
    {-0.013007458286100615, -0.00037045613677004892, -0.017017140647633305},
    {-0.013007458286100615, -0.015969302731679225, -0.0045774755909343242},
    {-0.013007458286100615, 0.014045045749668663, -0.0079592804735142235},
    {-0.00026302704891539852, -0.014785958023208753, -0.0079592804735142322},
    {-0.013007458286100615, -0.01287975985625852, -0.010992977477373043},
    {-0.013007458286100615, 0.01522839045813913, -0.0045774755909343372},
    {-0.013007458286100615, 0.0065716836891108821, -0.01543264253407201},
    {-0.013007458286100615, 0.012138847582718429, -0.010992977477373041},
    {-0.013007458286100615, -0.0039307910800710794, -0.016615987242542481},
    {-0.013007458286100615, 0.009605380692969687, -0.013526444367121781},
    {0.012681215743328283, -0.0073125959626509788, -0.015432642534072007},
    {-0.013007458286100615, -0.010346292966509785, -0.013526444367121778},
};
static const double TIP_POS[3] = {0.31702468746426987, 0.038104670504513709, -0.046017140647735176};
static const double TIP_Q[4] = {-7.8432065361392561e-16, 0.99449706268249405, 0.10476446113015424,
                                -8.2467703930142726e-15};
static const double ROCK[3] = {0.36, 0.048, -0.045};

static int finite_state(const bw_engine_body_state *s) {
  for (int k = 0; k < 3; ++k)
    if (!isfinite(s->pos_m[k]) || !isfinite(s->vel_m_s[k]) || !isfinite(s->omega_rad_s[k]))
      return 0;
  for (int k = 0; k < 4; ++k)
    if (!isfinite(s->quat[k])) return 0;
  return 1;
}

static void test_grazing_contact(void **state) {
  (void)state;
  char err[512];
  bw_engine_def d = bw_engine_default();
  d.dt_s = 5e-4;
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  bw_engine_body_def bd = bw_engine_body_default();
  bd.name = "tip";
  bw_engine_mass_sphere(0.02, 0.01, &bd.mass);
  memcpy(bd.pos_m, TIP_POS, sizeof bd.pos_m);
  memcpy(bd.quat, TIP_Q, sizeof bd.quat);
  bd.vel_m_s[0] = -1e-11; /* as recorded: the tip all but still */
  bw_engine_body b;
  assert_int_equal(bw_engine_body_create(e, &bd, &b, err, sizeof err), BW_OK);
  bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_HULL);
  s.points_m = &TIP_PTS[0][0];
  s.npoints = (int)(sizeof TIP_PTS / sizeof TIP_PTS[0]);
  assert_int_equal(bw_engine_body_add_shape(e, b, &s, err, sizeof err), BW_OK);
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_SPHERE);
  o.name = "rock";
  o.shape.radius_m = 0.01;
  memcpy(o.shape.pos_m, ROCK, sizeof o.shape.pos_m);
  bw_engine_obstacle ob;
  assert_int_equal(bw_engine_obstacle_create(e, &o, &ob, err, sizeof err), BW_OK);

  /* the degenerate contact is dropped (no direction, no force at zero
   * depth) and the steps stay finite */
  for (int i = 0; i < 20; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  assert_true(bw_engine_degenerate_contacts(e) >= 1);
  assert_int_equal(bw_engine_failed(e, NULL), 0);
  bw_engine_body_state st;
  assert_int_equal(bw_engine_body_get(e, b, &st), BW_OK);
  assert_true(finite_state(&st));
  bw_engine_destroy(e);
}

/* a world whose step fails inside ODE; returns the step's status */
static bw_status failing_world(char *err, size_t errlen) {
  bw_engine_def d = bw_engine_default();
  d.gravity_m_s2[2] = 0;
  d.dt_s = 1e-3;
  bw_engine *e = bw_engine_create(&d, err, errlen);
  if (!e) return BW_EINTERNAL;
  bw_engine_body_def bd = bw_engine_body_default();
  bd.name = "spinner";
  /* finite, but omega h q overflows in ODE's quaternion update: ODE's
   * assertion !bSafeNormalize4Fault, which aborts the process without the
   * engine's handlers */
  bd.omega_rad_s[0] = 1e200;
  bw_engine_body b;
  bw_status st = bw_engine_body_create(e, &bd, &b, err, errlen);
  if (st == BW_OK) st = bw_engine_step(e, err, errlen);
  bw_engine_destroy(e);
  return st;
}

/* a small world that steps normally; its final x position */
static double normal_world(void) {
  char err[256];
  bw_engine_def d = bw_engine_default();
  d.dt_s = 1e-3;
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  if (!e) return NAN;
  bw_engine_body_def bd = bw_engine_body_default();
  bd.vel_m_s[0] = 0.5;
  bw_engine_body b;
  double x = NAN;
  if (bw_engine_body_create(e, &bd, &b, err, sizeof err) == BW_OK) {
    int ok = 1;
    for (int i = 0; i < 1000 && ok; ++i) ok = bw_engine_step(e, err, sizeof err) == BW_OK;
    bw_engine_body_state s;
    if (ok && bw_engine_body_get(e, b, &s) == BW_OK) x = s.pos_m[0];
  }
  bw_engine_destroy(e);
  return x;
}

static void test_failure_is_a_status(void **state) {
  (void)state;
  char err[512];
  bw_engine_def d = bw_engine_default();
  d.gravity_m_s2[2] = 0;
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  bw_engine_body_def bd = bw_engine_body_default();
  bd.name = "spinner";
  bd.omega_rad_s[0] = 1e200;
  bw_engine_body b;
  assert_int_equal(bw_engine_body_create(e, &bd, &b, err, sizeof err), BW_OK);
  double buf[64];
  size_t n = bw_engine_state_size(e);
  assert_true(n <= 64);
  assert_int_equal(bw_engine_save(e, buf, n, err, sizeof err), BW_OK);
  assert_int_equal(bw_engine_step(e, err, sizeof err), BW_EDIVERGED);
  assert_non_null(strstr(err, "engine failure"));
  assert_non_null(strstr(err, "t = 0 s"));
  assert_non_null(strstr(err, "'spinner'"));
  assert_non_null(strstr(err, "bSafeNormalize4Fault"));
  const char *why = NULL;
  assert_int_equal(bw_engine_failed(e, &why), 1);
  assert_string_equal(why, err);
  /* the world is not trusted again: steps and restores are refused */
  char err2[512];
  assert_int_equal(bw_engine_step(e, err2, sizeof err2), BW_EDIVERGED);
  assert_string_equal(err2, err);
  assert_int_equal(bw_engine_restore(e, buf, n, err2, sizeof err2), BW_EDIVERGED);
  bw_engine_destroy(e);
  /* the process goes on: a new world steps exactly (free flight x = v t) */
  assert_true(fabs(normal_world() - 0.5) < 1e-12);
}

/* failures on one thread do not disturb worlds on another: the handlers
 * are process-wide, the guards per thread */
static void test_failure_threads(void **state) {
  (void)state;
  double serial = normal_world();
  int bad = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(| : bad)
  for (int w = 0; w < 8; ++w) {
    char err[512];
    if (bw_engine_thread_init(err, sizeof err) != BW_OK) {
      bad |= 1;
      continue;
    }
    if (w % 2) {
      bad |= failing_world(err, sizeof err) != BW_EDIVERGED || !strstr(err, "engine failure");
    } else {
      bad |= normal_world() != serial;
    }
  }
  assert_int_equal(bad, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grazing_contact),
      cmocka_unit_test(test_failure_is_a_status),
      cmocka_unit_test(test_failure_threads),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
