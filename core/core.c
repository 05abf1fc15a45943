/* core/core.c — status texts, error formatting, atomic output files */
#define _POSIX_C_SOURCE 200809L
#include "core.h"

#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char *bw_status_text(bw_status st) {
  switch (st) {
#define BW_STATUS_TEXT(code, text) \
  case code:                       \
    return text;
    BW_STATUS_LIST(BW_STATUS_TEXT)
#undef BW_STATUS_TEXT
  default:
    return "unknown status";
  }
}

const char *bw_status_name(bw_status st) {
  switch (st) {
#define BW_STATUS_NAME(code, text) \
  case code:                       \
    return #code;
    BW_STATUS_LIST(BW_STATUS_NAME)
#undef BW_STATUS_NAME
  default:
    return "BW_UNKNOWN";
  }
}

bw_status bw_errorf(bw_status st, char *err, size_t errlen, const char *fmt, ...) {
  if (err && errlen > 0) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
  }
  return st;
}

/* temporaries still open, so an interrupted run can remove them; a small
 * fixed table keeps the signal path free of allocation */
#define BW_MAX_OPEN_OUT 64
static char open_tmp[BW_MAX_OPEN_OUT][1100];
static volatile int open_used[BW_MAX_OPEN_OUT];

static void track(const char *tmp, int on) {
  for (int i = 0; i < BW_MAX_OPEN_OUT; ++i) {
    if (on && !open_used[i]) {
      snprintf(open_tmp[i], sizeof open_tmp[i], "%s", tmp);
      open_used[i] = 1;
      return;
    }
    if (!on && open_used[i] && strcmp(open_tmp[i], tmp) == 0) {
      open_used[i] = 0;
      return;
    }
  }
}

void bw_outfile_track(const char *tmp, int on) { track(tmp, on); }

void bw_outfile_cleanup_all(void) {
  for (int i = 0; i < BW_MAX_OPEN_OUT; ++i)
    if (open_used[i]) unlink(open_tmp[i]);
}

bw_status bw_outfile_open(bw_outfile *f, const char *path, char *err, size_t errlen) {
  memset(f, 0, sizeof *f);
  if (strlen(path) >= sizeof f->path)
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  snprintf(f->path, sizeof f->path, "%s", path);
  snprintf(f->tmp, sizeof f->tmp, "%s.tmp.%ld", path, (long)getpid());
  f->fp = fopen(f->tmp, "wb");
  if (!f->fp)
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(errno));
  track(f->tmp, 1);
  return BW_OK;
}

bw_status bw_outfile_commit(bw_outfile *f, char *err, size_t errlen) {
  if (!f->fp) return bw_errorf(BW_EIO, err, errlen, "%s: not open", f->path);
  int bad = ferror(f->fp);
  if (fclose(f->fp) != 0) bad = 1;
  f->fp = NULL;
  if (bad || rename(f->tmp, f->path) != 0) {
    int e = errno;
    unlink(f->tmp);
    track(f->tmp, 0);
    return bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", f->path, strerror(e));
  }
  track(f->tmp, 0);
  return BW_OK;
}

void bw_outfile_abort(bw_outfile *f) {
  if (f->fp) fclose(f->fp);
  f->fp = NULL;
  if (f->tmp[0]) {
    unlink(f->tmp);
    track(f->tmp, 0);
  }
}

bw_status bw_write_file(const char *path, const void *data, size_t len, char *err,
                        size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  if (len && fwrite(data, 1, len, f.fp) != len) {
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: write failed", path);
  }
  return bw_outfile_commit(&f, err, errlen);
}

bw_status bw_mkdirs(const char *path, char *err, size_t errlen) {
  char buf[1024];
  if (!path || !*path) return BW_OK;
  if (strlen(path) >= sizeof buf)
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; ++p) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
      return bw_errorf(BW_EIO, err, errlen, "%s: cannot create directory: %s", buf,
                       strerror(errno));
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST)
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot create directory: %s", buf,
                     strerror(errno));
  return BW_OK;
}

double bw_wall_time(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *bw_version(void) { return BW_VERSION; }

/* ---- Ctrl-C for library callers: one catch at a time ---- */
static pthread_mutex_t sigint_lock = PTHREAD_MUTEX_INITIALIZER;
static volatile sig_atomic_t *volatile sigint_flag;
static struct sigaction sigint_previous;
static int sigint_held;

static void sigint_set_flag(int sig) {
  (void)sig;
  volatile sig_atomic_t *f = sigint_flag;
  if (f) *f = 1;
}

bw_status bw_sigint_catch(volatile sig_atomic_t *flag, char *err, size_t errlen) {
  if (!flag) return bw_errorf(BW_EINPUT, err, errlen, "bw_sigint_catch: the flag is NULL");
  pthread_mutex_lock(&sigint_lock);
  if (sigint_held) {
    pthread_mutex_unlock(&sigint_lock);
    return bw_errorf(BW_EINPUT, err, errlen,
                     "bw_sigint_catch: SIGINT is already caught (one catch at a time)");
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = sigint_set_flag;
  sigemptyset(&sa.sa_mask);
  sigint_flag = flag;
  if (sigaction(SIGINT, &sa, &sigint_previous) != 0) {
    sigint_flag = NULL;
    pthread_mutex_unlock(&sigint_lock);
    return bw_errorf(BW_EINTERNAL, err, errlen, "bw_sigint_catch: sigaction: %s", strerror(errno));
  }
  sigint_held = 1;
  pthread_mutex_unlock(&sigint_lock);
  return BW_OK;
}

void bw_sigint_release(void) {
  pthread_mutex_lock(&sigint_lock);
  if (sigint_held) {
    sigaction(SIGINT, &sigint_previous, NULL);
    sigint_flag = NULL;
    sigint_held = 0;
  }
  pthread_mutex_unlock(&sigint_lock);
}
