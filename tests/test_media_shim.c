/* tests/test_media_shim.c — no C++ exception crosses the OctoMap shim: with
 * operator new failing on purpose (fail_new.cpp) every extern "C" function
 * of media/disturbed.cpp returns BW_ENOMEM (or NaN / 0 for the value
 * functions) instead of terminating the process and leaks nothing; a map
 * whose marking was cut short refuses further marking and writing */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "fail_new.h"
#include "media.h"

static void sweep_poses(bw_pose *a, bw_pose *b) {
  double pa[3] = {0.001, -0.002, -0.05}, pb[3] = {0.061, -0.002, -0.05};
  bw_pose_from_rpy(a, pa, 0, 0, 0);
  bw_pose_from_rpy(b, pb, 0, 0, 0);
}

static void test_create_out_of_memory(void **state) {
  (void)state;
  char err[256];
  bw_disturbed *m = (bw_disturbed *)1;
  bw_test_fail_new_after(0);
  bw_status st = bw_disturbed_create(0.002, &m, err, sizeof err);
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_ENOMEM);
  assert_null(m);
  assert_non_null(strstr(err, "out of memory"));
}

static void test_sweep_out_of_memory(void **state) {
  (void)state;
  char err[256];
  bw_disturbed_body body = {0.016, 0.1, NULL};
  bw_pose a, b;
  sweep_poses(&a, &b);
  /* the answer with memory */
  bw_disturbed *ref;
  assert_int_equal(bw_disturbed_create(0.002, &ref, err, sizeof err), BW_OK);
  long nref;
  assert_int_equal(bw_disturbed_sweep(ref, &body, &a, &b, &nref, err, sizeof err), BW_OK);
  assert_true(nref > 1000);
  double vref = bw_disturbed_volume(ref);

  bw_disturbed *m;
  assert_int_equal(bw_disturbed_create(0.002, &m, err, sizeof err), BW_OK);
  long n = -1;
  bw_test_fail_new_after(100); /* OctoMap runs out part-way through the marking */
  bw_status st = bw_disturbed_sweep(m, &body, &a, &b, &n, err, sizeof err);
  double vfail = bw_disturbed_volume(m); /* the leaf iterator allocates too */
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_ENOMEM);
  assert_non_null(strstr(err, "disturbed map: out of memory in sweep"));
  assert_int_equal(n, 0);
  assert_true(isnan(vfail));
  /* a marking cut short leaves nodes created but not set: the map refuses
   * further marking and writing instead of giving a wrong volume */
  st = bw_disturbed_sweep(m, &body, &a, &b, &n, err, sizeof err);
  assert_int_equal(st, BW_ENOMEM);
  assert_non_null(strstr(err, "incomplete since an earlier out-of-memory"));
  char path0[128];
  snprintf(path0, sizeof path0, "test_media_shim_%ld_broken.bt", (long)getpid());
  assert_int_equal(bw_disturbed_write(m, path0, err, sizeof err), BW_ENOMEM);
  assert_int_equal(access(path0, F_OK), -1);

  /* tracking: the same */
  bw_disturbed *t;
  assert_int_equal(bw_disturbed_create(0.002, &t, err, sizeof err), BW_OK);
  bw_test_fail_new_after(10);
  st = bw_disturbed_track(t, &body, &a, &n, err, sizeof err);
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_ENOMEM);
  assert_non_null(strstr(err, "out of memory in track"));

  /* writing: no file appears, the map stays */
  char path[128];
  snprintf(path, sizeof path, "test_media_shim_%ld.bt", (long)getpid());
  bw_test_fail_new_after(3);
  st = bw_disturbed_write(ref, path, err, sizeof err);
  bw_test_fail_new_after(-1);
  /* (the string stream swallows bad_alloc and reports a failed write) */
  assert_true(st == BW_ENOMEM || st == BW_EIO);
  assert_int_equal(access(path, F_OK), -1);
  /* reading: nothing half-made is returned (and nothing leaks) */
  assert_int_equal(bw_disturbed_write(ref, path, err, sizeof err), BW_OK);
  bw_disturbed *back = (bw_disturbed *)1;
  bw_test_fail_new_after(50);
  st = bw_disturbed_read(path, &back, err, sizeof err);
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_ENOMEM);
  assert_null(back);
  assert_int_equal(bw_disturbed_read(path, &back, err, sizeof err), BW_OK);
  assert_true(fabs(bw_disturbed_volume(back) - vref) < 1e-12 * vref);
  unlink(path);
  bw_disturbed_free(back);
  bw_disturbed_free(t);
  bw_disturbed_free(m);
  bw_disturbed_free(ref);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_create_out_of_memory),
      cmocka_unit_test(test_sweep_out_of_memory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
