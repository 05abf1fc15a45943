/* tests/test_core.c — status texts and atomic output files */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <signal.h>

#include "core.h"

static void test_status_texts(void **state) {
  (void)state;
  assert_string_equal(bw_status_text(BW_OK), "ok");
  assert_string_equal(bw_status_name(BW_EINPUT), "BW_EINPUT");
  for (int s = 0; s < BW_STATUS_COUNT; ++s)
    assert_string_not_equal(bw_status_text((bw_status)s), "unknown status");
  assert_string_equal(bw_status_text(BW_STATUS_COUNT), "unknown status");
}

static void test_outfile_atomic(void **state) {
  (void)state;
  char err[256], path[256];
  snprintf(path, sizeof path, "test_core_out_%ld.txt", (long)getpid());
  unlink(path);
  bw_outfile f;
  assert_int_equal(bw_outfile_open(&f, path, err, sizeof err), BW_OK);
  fputs("half", f.fp);
  fflush(f.fp);
  /* nothing under the final name before commit */
  assert_int_not_equal(access(path, F_OK), 0);
  bw_outfile_abort(&f);
  assert_int_not_equal(access(path, F_OK), 0);
  assert_int_not_equal(access(f.tmp, F_OK), 0);

  assert_int_equal(bw_write_file(path, "abc", 3, err, sizeof err), BW_OK);
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  char buf[8] = {0};
  assert_int_equal(fread(buf, 1, sizeof buf, fp), 3);
  fclose(fp);
  assert_string_equal(buf, "abc");
  unlink(path);
}

static void test_outfile_bad_dir(void **state) {
  (void)state;
  char err[256];
  assert_int_equal(bw_write_file("/nonexistent-dir/x.txt", "a", 1, err, sizeof err), BW_EIO);
  assert_non_null(strstr(err, "/nonexistent-dir/x.txt"));
}

/* the version is the project's, in all three forms */
static void test_version(void **state) {
  (void)state;
  char want[32];
  snprintf(want, sizeof want, "%d.%d.%d", BW_VERSION_MAJOR, BW_VERSION_MINOR, BW_VERSION_PATCH);
  assert_string_equal(bw_version(), want);
  assert_string_equal(BW_VERSION, want);
}

static volatile sig_atomic_t own_handler_ran;
static void own_handler(int sig) {
  (void)sig;
  own_handler_ran = 1;
}

/* while caught, SIGINT sets the flag (and nothing else runs); release puts
 * the previous handler back; one catch at a time */
static void test_sigint_catch(void **state) {
  (void)state;
  char err[256];
  struct sigaction sa, old;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = own_handler;
  sigemptyset(&sa.sa_mask);
  assert_int_equal(sigaction(SIGINT, &sa, &old), 0);
  static volatile sig_atomic_t flag, other;
  flag = 0;
  own_handler_ran = 0;
  assert_int_equal(bw_sigint_catch(&flag, err, sizeof err), BW_OK);
  assert_int_equal(bw_sigint_catch(&other, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "already caught"));
  raise(SIGINT);
  assert_int_equal(flag, 1);
  assert_int_equal(other, 0);
  assert_int_equal(own_handler_ran, 0);
  bw_sigint_release();
  bw_sigint_release(); /* a second release does nothing */
  raise(SIGINT);
  assert_int_equal(own_handler_ran, 1);
  assert_int_equal(bw_sigint_catch(NULL, err, sizeof err), BW_EINPUT);
  sigaction(SIGINT, &old, NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_status_texts),
      cmocka_unit_test(test_outfile_atomic),
      cmocka_unit_test(test_outfile_bad_dir),
      cmocka_unit_test(test_version),
      cmocka_unit_test(test_sigint_catch),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
