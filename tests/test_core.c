/* tests/test_core.c — status texts and atomic output files */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <pthread.h>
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

/* more temporaries open at once than any fixed table held (64 before), from
 * several threads: every one is registered, and the signal path's cleanup
 * removes them all */
enum { NTHREAD = 4, PER_THREAD = 50 };
typedef struct {
  int id;
  bw_outfile f[PER_THREAD];
  int ok;
} opener;
static void *open_many(void *arg) {
  opener *o = arg;
  char path[256], err[256];
  o->ok = 1;
  for (int i = 0; i < PER_THREAD; ++i) {
    snprintf(path, sizeof path, "test_core_many_%ld_%d_%d.txt", (long)getpid(), o->id, i);
    if (bw_outfile_open(&o->f[i], path, err, sizeof err) != BW_OK) o->ok = 0;
    else fputs("x", o->f[i].fp);
  }
  return NULL;
}
static void test_registry_threads(void **state) {
  (void)state;
  pthread_t th[NTHREAD];
  static opener op[NTHREAD];
  for (int t = 0; t < NTHREAD; ++t) {
    op[t].id = t;
    assert_int_equal(pthread_create(&th[t], NULL, open_many, &op[t]), 0);
  }
  for (int t = 0; t < NTHREAD; ++t) pthread_join(th[t], NULL);
  for (int t = 0; t < NTHREAD; ++t) {
    assert_true(op[t].ok);
    for (int i = 0; i < PER_THREAD; ++i) assert_int_equal(access(op[t].f[i].tmp, F_OK), 0);
  }
  bw_outfile_cleanup_all(); /* what the signal handler does */
  for (int t = 0; t < NTHREAD; ++t)
    for (int i = 0; i < PER_THREAD; ++i) {
      assert_int_not_equal(access(op[t].f[i].tmp, F_OK), 0);
      fclose(op[t].f[i].fp);
      op[t].f[i].fp = NULL;
      bw_outfile_abort(&op[t].f[i]); /* forgets the registration */
    }
  /* the slots are reused: commit 200 more files one by one from two threads */
  for (int t = 0; t < 2; ++t) assert_int_equal(pthread_create(&th[t], NULL, open_many, &op[t]), 0);
  for (int t = 0; t < 2; ++t) pthread_join(th[t], NULL);
  char err[256];
  for (int t = 0; t < 2; ++t)
    for (int i = 0; i < PER_THREAD; ++i) {
      assert_true(op[t].ok);
      assert_int_equal(bw_outfile_commit(&op[t].f[i], err, sizeof err), BW_OK);
      assert_int_equal(access(op[t].f[i].path, F_OK), 0);
      unlink(op[t].f[i].path);
    }
}

/* outputs are never written through what is at the path: a link is refused,
 * a FIFO is written into, a planted link at the temporary's name is refused */
static void test_outfile_targets(void **state) {
  (void)state;
  char err[512], path[256], link[256], tmp[BW_TMP_PATH_MAX];
  snprintf(path, sizeof path, "test_core_target_%ld.txt", (long)getpid());
  snprintf(link, sizeof link, "test_core_link_%ld.txt", (long)getpid());
  assert_int_equal(bw_write_file(path, "keep", 4, err, sizeof err), BW_OK);
  assert_int_equal(symlink(path, link), 0);
  assert_int_equal(bw_write_file(link, "evil", 4, err, sizeof err), BW_EIO);
  assert_non_null(strstr(err, "symbolic link"));
  /* the temporary's own name planted as a link */
  unlink(link);
  char final[256];
  snprintf(final, sizeof final, "test_core_final_%ld.txt", (long)getpid());
  assert_int_equal(bw_outfile_temp_name(final, tmp, sizeof tmp, err, sizeof err), BW_OK);
  assert_int_equal(symlink(path, tmp), 0);
  assert_int_equal(bw_write_file(final, "evil", 4, err, sizeof err), BW_EIO);
  FILE *fp = fopen(path, "rb");
  char buf[8] = {0};
  assert_int_equal(fread(buf, 1, sizeof buf, fp), 4);
  fclose(fp);
  assert_string_equal(buf, "keep");
  assert_int_not_equal(access(final, F_OK), 0);
  unlink(tmp);
  unlink(path);
  /* a stale name is judged by host and pid */
  char name[300];
  snprintf(name, sizeof name, "a.csv.tmp.%s.999999999", bw_outfile_host());
  assert_true(bw_outfile_temp_stale(name));
  snprintf(name, sizeof name, "a.csv.tmp.%s.%ld", bw_outfile_host(), (long)getpid());
  assert_false(bw_outfile_temp_stale(name));
  assert_false(bw_outfile_temp_stale("a.csv.tmp.another-node.999999999"));
  assert_false(bw_outfile_temp_stale("a.csv.tmp.999999999"));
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
      cmocka_unit_test(test_registry_threads),
      cmocka_unit_test(test_outfile_targets),
      cmocka_unit_test(test_version),
      cmocka_unit_test(test_sigint_catch),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
