/* tests/test_media_shim.c — no C++ exception crosses the OctoMap shim: with
 * operator new failing on purpose (fail_new.cpp) every extern "C" function
 * of media/disturbed.cpp returns BW_ENOMEM (or NaN / 0 for the value
 * functions) instead of terminating the process and leaks nothing; a map
 * whose marking was cut short keeps the voxels marked before, is measured
 * and written without memory, and can be marked again */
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

/* the map as it stands: every occupied voxel of m is one of ref's (a node a
 * marking left unset would stand for up to 8^16 voxels) */
static void assert_subset(const bw_disturbed *m, const bw_disturbed *ref) {
  char err[256];
  long only_m = -1, only_ref = -1;
  assert_int_equal(bw_disturbed_compare(m, ref, &only_m, &only_ref, err, sizeof err), BW_OK);
  assert_int_equal(only_m, 0);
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
  long c0 = bw_test_new_count();
  assert_int_equal(bw_disturbed_sweep(ref, &body, &a, &b, &nref, err, sizeof err), BW_OK);
  const long nalloc = bw_test_new_count() - c0; /* what the whole sweep allocates */
  assert_true(nref > 1000);
  assert_true(nalloc > 100);
  double vref = bw_disturbed_volume(ref);

  /* OctoMap runs out part-way through the marking, at several points of it
   * (the first allocation, early, half-way, the last): the sweep returns
   * BW_ENOMEM and the map keeps exactly voxels the full sweep marks, never a
   * half-made node read as occupied; it is measured and written without
   * memory, and the same sweep with memory completes it */
  const long at[] = {0, 1, 7, 100, nalloc / 2, nalloc - 1};
  for (size_t i = 0; i < sizeof at / sizeof at[0]; ++i) {
    bw_disturbed *m;
    assert_int_equal(bw_disturbed_create(0.002, &m, err, sizeof err), BW_OK);
    long n = -1;
    bw_test_fail_new_after(at[i]);
    bw_status st = bw_disturbed_sweep(m, &body, &a, &b, &n, err, sizeof err);
    double vfail = bw_disturbed_volume(m); /* still without memory */
    char path[128];
    snprintf(path, sizeof path, "test_media_shim_%ld_%zu.bt", (long)getpid(), i);
    bw_status wst = bw_disturbed_write(m, path, err, sizeof err);
    bw_test_fail_new_after(-1);
    assert_int_equal(st, BW_ENOMEM);
    assert_int_equal(n, 0);
    assert_true(vfail >= 0 && vfail < vref);
    assert_int_equal(wst, BW_OK);
    assert_subset(m, ref);
    /* the file holds that map */
    bw_disturbed *back = NULL;
    assert_int_equal(bw_disturbed_read(path, &back, err, sizeof err), BW_OK);
    assert_true(fabs(bw_disturbed_volume(back) - vfail) <= 1e-12 * vref);
    assert_subset(back, ref);
    assert_subset(m, back);
    bw_disturbed_free(back);
    unlink(path);
    /* the rest of the sweep with memory: the whole set, nothing more */
    assert_int_equal(bw_disturbed_sweep(m, &body, &a, &b, &n, err, sizeof err), BW_OK);
    long only_m, only_ref;
    assert_int_equal(bw_disturbed_compare(m, ref, &only_m, &only_ref, err, sizeof err), BW_OK);
    assert_int_equal(only_m, 0);
    assert_int_equal(only_ref, 0);
    assert_true(fabs(bw_disturbed_volume(m) - vref) <= 1e-12 * vref);
    bw_disturbed_free(m);
  }

  /* tracking: the same status */
  bw_disturbed *t;
  long n;
  assert_int_equal(bw_disturbed_create(0.002, &t, err, sizeof err), BW_OK);
  bw_test_fail_new_after(10);
  bw_status st = bw_disturbed_track(t, &body, &a, &n, err, sizeof err);
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_ENOMEM);
  assert_non_null(strstr(err, "out of memory in track"));
  assert_subset(t, ref);

  /* writing needs no memory of its own; a file that cannot be opened is an
   * I/O error and leaves nothing */
  char path[128];
  snprintf(path, sizeof path, "test_media_shim_%ld.bt", (long)getpid());
  bw_test_fail_new_after(0);
  st = bw_disturbed_write(ref, path, err, sizeof err);
  bw_test_fail_new_after(-1);
  assert_int_equal(st, BW_OK);
  assert_int_equal(bw_disturbed_write(ref, "no-such-folder/x.bt", err, sizeof err), BW_EIO);
  assert_int_equal(access("no-such-folder/x.bt", F_OK), -1);
  /* reading: nothing half-made is returned (and nothing leaks) */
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
  bw_disturbed_free(ref);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_create_out_of_memory),
      cmocka_unit_test(test_sweep_out_of_memory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
