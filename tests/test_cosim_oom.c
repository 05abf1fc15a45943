/* tests/test_cosim_oom.c — a 3D run whose disturbed-soil map runs out of
 * memory (operator new failing on purpose, fail_new.cpp, before the map's
 * own share of the budget is reached) stops as at that share: status
 * "stopped", every file complete, the map as it was marked up to there.
 * The failure is placed by counting allocations, not by time: the run is
 * made twice, the second time failing half-way through what the first
 * allocated after its start pose. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cosim_cmd.h"
#include "fail_new.h"
#include "run_files.h"
#include "spec_defs.h"

static void load(bw_spec *s) {
  const char *src = getenv("BW_SOURCE_DIR");
  char path[1024], err[1024];
  snprintf(path, sizeof path, "%s/scenarios/s_curve.ini", src ? src : ".");
  bw_spec_default(s);
  if (bw_scenario_load(path, s, err, sizeof err) != BW_OK) fail_msg("%s", err);
  const char *set[] = {"sim.duration_s=0.5", "sim.sample_hz=50", "cosim.snapshot_every=0",
                       "output.plots=false"};
  for (size_t i = 0; i < sizeof set / sizeof set[0]; ++i)
    assert_int_equal(bw_scenario_set(s, set[i], err, sizeof err), BW_OK);
}

static long file_lines(const char *path) {
  FILE *fp = fopen(path, "r");
  if (!fp) return -1;
  long n = 0;
  int c;
  while ((c = fgetc(fp)) != EOF) n += c == '\n';
  fclose(fp);
  return n;
}

static int file_has(const char *path, const char *text) {
  FILE *fp = fopen(path, "r");
  if (!fp) return 0;
  static char buf[1 << 20];
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  fclose(fp);
  buf[n] = '\0';
  return strstr(buf, text) != NULL;
}

static void test_map_out_of_memory_stops(void **state) {
  (void)state;
  bw_spec s;
  load(&s);
  char err[2048], dir1[64], dir2[64], path[128];
  snprintf(dir1, sizeof dir1, "test_cosim_oom_%ld_a", (long)getpid());
  snprintf(dir2, sizeof dir2, "test_cosim_oom_%ld_b", (long)getpid());
  assert_int_equal(bw_mkdirs(dir1, err, sizeof err), BW_OK);
  assert_int_equal(bw_mkdirs(dir2, err, sizeof err), BW_OK);

  /* what the map allocates at the start pose (the robot's own voxels) */
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("%s", err);
  long n0 = bw_test_new_count();
  assert_int_equal(bw_cosim_step(bw_cosim_get_model(c), bw_cosim_get_data(c), 0, err, sizeof err),
                   BW_OK);
  const long nstart = bw_test_new_count() - n0;
  bw_cosim_free(c);
  /* the run with memory, counting what it allocates once built */
  bw_traj t1, t2;
  bw_run_summary s1, s2;
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("%s", err);
  n0 = bw_test_new_count();
  assert_int_equal(bw_cosim_command_run(&s, c, dir1, 0, 0, NULL, &t1, &s1, NULL, err, sizeof err),
                   BW_OK);
  const long nrun = bw_test_new_count() - n0;
  assert_false(s1.stopped);
  assert_true(nstart > 1000);        /* the map's nodes at the start */
  assert_true(nrun > nstart + 1000); /* and those the motion adds */
  assert_true(t1.n == 26);     /* 0.5 s at 50 Hz */
  assert_true(s1.disturbed_volume_m3 > 0);

  /* the same run, operator new failing from half-way through the motion's
   * count on */
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("%s", err);
  bw_test_fail_new_after(nstart + (nrun - nstart) / 2);
  bw_status st = bw_cosim_command_run(&s, c, dir2, 0, 0, NULL, &t2, &s2, NULL, err, sizeof err);
  /* the files after the stop need no C++ allocation: still failing */
  bw_status wst = st == BW_OK ? bw_run_write(dir2, &s, &t2, &s2, NULL, err, sizeof err) : st;
  bw_test_fail_new_after(-1);
  if (st != BW_OK || wst != BW_OK) fprintf(stderr, "%s\n", err);
  assert_int_equal(st, BW_OK);
  assert_int_equal(wst, BW_OK);
  assert_true(s2.stopped);
  assert_int_equal(s2.stop_kind, BW_STOP_OUT_OF_MEMORY);
  assert_non_null(strstr(s2.stop_msg, "the disturbed-soil map ran out of memory at t = "));
  assert_string_equal(bw_run_status_name(&s2), "stopped");
  /* stopped part-way: the samples up to there, the same as the full run's */
  assert_true(t2.n >= 2 && t2.n < t1.n);
  for (int i = 0; i < t2.n - 1; ++i)
    for (int k = 0; k < 3; ++k) assert_true(t2.pos[3 * i + k] == t1.pos[3 * i + k]);
  /* the map as marked up to the stop: part of the full run's */
  assert_true(s2.disturbed_volume_m3 > 0 && s2.disturbed_volume_m3 < s1.disturbed_volume_m3);
  snprintf(path, sizeof path, "%s/disturbed.bt", dir2);
  bw_disturbed *back = NULL;
  assert_int_equal(bw_disturbed_read(path, &back, err, sizeof err), BW_OK);
  assert_true(fabs(bw_disturbed_volume(back) - s2.disturbed_volume_m3) <=
              1e-12 * s2.disturbed_volume_m3);
  bw_disturbed_free(back);
  /* the run's files, complete */
  snprintf(path, sizeof path, "%s/trajectory.csv", dir2);
  assert_int_equal(file_lines(path), t2.n + 1);
  snprintf(path, sizeof path, "%s/summary.json", dir2);
  assert_true(file_has(path, "\"status\":\t\"stopped\"") || file_has(path, "\"status\": \"stopped\""));
  assert_true(file_has(path, "out_of_memory"));
  assert_true(file_has(path, "ran out of memory"));
  bw_traj_free(&t1);
  bw_traj_free(&t2);
  char cmd[256];
  snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", dir1, dir2);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_map_out_of_memory_stops),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
