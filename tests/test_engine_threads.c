/* tests/test_engine_threads.c — independent worlds on OpenMP threads give
 * the same bytes as the same worlds run one after the other */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "test_engine_fixture.h"

#define NWORLD 4
#define NSTEP 4000

/* build world w (parameters differ per world), run it, save its state;
 * returns 0 on success */
static int run_world(int w, bw_engine_stepper stepper, double *out, size_t cap, size_t *n) {
  char err[256];
  if (bw_engine_thread_init(err, sizeof err) != BW_OK) return 1;
  bw_engine_def d = bw_engine_default();
  d.dt_s = 2e-4;
  d.stepper = stepper;
  d.quickstep_iters = 30;
  d.quickstep_seed = 7u + (unsigned)w;
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  if (!e) return 1;
  fixture fx;
  int bad = fixture_build(e, &fx, 80 + 10 * w, 1.5 + 0.2 * w, 4.0 + w, 2.0 + w, 1) != BW_OK;
  /* a box obstacle just inside the shell's bottom: contacts enter the steps */
  bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_CAPSULE);
  s.radius_m = 0.016;
  s.length_m = 0.17;
  bad |= bw_engine_body_add_shape(e, fx.shell, &s, err, sizeof err) != BW_OK;
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_BOX);
  o.shape.pos_m[2] = -0.016 - 0.05 + 1e-4;
  bw_engine_obstacle ob;
  bad |= bw_engine_obstacle_create(e, &o, &ob, err, sizeof err) != BW_OK;
  long contacts = 0;
  for (int i = 0; i < NSTEP && !bad; ++i) {
    fixture_drive(e, &fx);
    bad |= bw_engine_step(e, err, sizeof err) != BW_OK;
    contacts += bw_engine_contact_count(e);
  }
  if (bad) print_error("world %d: %s\n", w, err);
  *n = bw_engine_state_size(e);
  if (contacts == 0) print_error("world %d: no contacts\n", w), bad = 1;
  bad |= *n > cap;
  if (!bad) bad |= bw_engine_save(e, out, cap, err, sizeof err) != BW_OK;
  bw_engine_destroy(e);
  return bad;
}

static void threads_vs_serial(bw_engine_stepper stepper) {
  enum { CAP = 512 };
  static double serial[NWORLD][CAP], par[NWORLD][CAP];
  size_t n[NWORLD], np[NWORLD];
  for (int w = 0; w < NWORLD; ++w) assert_int_equal(run_world(w, stepper, serial[w], CAP, &n[w]), 0);
  int bad = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(| : bad)
  for (int w = 0; w < NWORLD; ++w) bad |= run_world(w, stepper, par[w], CAP, &np[w]);
  assert_int_equal(bad, 0);
  for (int w = 0; w < NWORLD; ++w) {
    assert_int_equal(n[w], np[w]);
    assert_memory_equal(serial[w], par[w], n[w] * sizeof(double));
  }
  /* the worlds really differ */
  assert_memory_not_equal(serial[0], serial[1], n[0] * sizeof(double));
}

static void test_threads_worldstep(void **state) {
  (void)state;
  threads_vs_serial(BW_ENGINE_WORLDSTEP);
}
static void test_threads_quickstep(void **state) {
  (void)state;
  threads_vs_serial(BW_ENGINE_QUICKSTEP);
}

/* bw_engine_init / shutdown pairs from OpenMP workers are safe, and each
 * worker's worlds still match the serial bytes */
static void test_init_from_workers(void **state) {
  (void)state;
  enum { CAP = 512 };
  static double serial[CAP], par[NWORLD][CAP];
  size_t n, np[NWORLD];
  assert_int_equal(run_world(1, BW_ENGINE_WORLDSTEP, serial, CAP, &n), 0);
  int bad = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(| : bad)
  for (int w = 0; w < NWORLD; ++w) {
    char err[256];
    bad |= bw_engine_init(err, sizeof err) != BW_OK;
    bad |= run_world(1, BW_ENGINE_WORLDSTEP, par[w], CAP, &np[w]);
    bw_engine_shutdown();
  }
  assert_int_equal(bad, 0);
  for (int w = 0; w < NWORLD; ++w) assert_memory_equal(serial, par[w], n * sizeof(double));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_threads_worldstep),
      cmocka_unit_test(test_threads_quickstep),
      cmocka_unit_test(test_init_from_workers),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
