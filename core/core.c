/* core/core.c — status texts, error formatting, atomic output files */
#define _POSIX_C_SOURCE 200809L
#include "core.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdlib.h>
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

/* ---- temporaries ----
 * Every temporary this process has open is in a registry, so that a signal
 * handler can remove them all: a list of slots that only grows (a slot is
 * reused once its file is committed or aborted), claimed and released with
 * atomic operations, so that threads may open outputs at once and the
 * handler neither allocates nor takes a lock. A slot is allocated when more
 * temporaries are open at once than ever before; if that allocation fails
 * the output is refused (BW_ENOMEM), never silently untracked. */
enum { SLOT_FREE, SLOT_BUSY, SLOT_LIVE };
typedef struct tmp_slot {
  struct tmp_slot *next; /* set before the slot is published, then constant */
  atomic_int state;      /* SLOT_*: path is read only while LIVE */
  char path[BW_TMP_PATH_MAX];
} tmp_slot;
static _Atomic(tmp_slot *) slots;

static tmp_slot *track_on(const char *tmp) {
  if (strlen(tmp) >= BW_TMP_PATH_MAX) return NULL;
  tmp_slot *s;
  for (s = atomic_load(&slots); s; s = s->next) {
    int expect = SLOT_FREE;
    if (atomic_compare_exchange_strong(&s->state, &expect, SLOT_BUSY)) break;
  }
  if (!s) {
    s = calloc(1, sizeof *s);
    if (!s) return NULL;
    atomic_init(&s->state, SLOT_BUSY);
    tmp_slot *head = atomic_load(&slots);
    do s->next = head;
    while (!atomic_compare_exchange_weak(&slots, &head, s));
  }
  memcpy(s->path, tmp, strlen(tmp) + 1);
  atomic_store(&s->state, SLOT_LIVE);
  return s;
}

static void track_off(tmp_slot *s) {
  if (s) atomic_store(&s->state, SLOT_FREE);
}

int bw_outfile_track(const char *tmp, int on) {
  if (on) return track_on(tmp) ? 0 : -1;
  /* only the thread that registered a path releases it: its slot's path
   * cannot change under this comparison */
  for (tmp_slot *s = atomic_load(&slots); s; s = s->next)
    if (atomic_load(&s->state) == SLOT_LIVE && strcmp(s->path, tmp) == 0) {
      track_off(s);
      return 0;
    }
  return -1;
}

void bw_outfile_cleanup_all(void) {
  for (tmp_slot *s = atomic_load(&slots); s; s = s->next)
    if (atomic_load(&s->state) == SLOT_LIVE) unlink(s->path);
}

/* this host's name as it appears in temporary names: letters, digits and
 * '-' (anything else becomes '-'), "host" when unknown */
static char host_name[72];
static pthread_once_t host_once = PTHREAD_ONCE_INIT;
static void host_init(void) {
  char h[256];
  if (gethostname(h, sizeof h) != 0 || !h[0]) snprintf(h, sizeof h, "host");
  h[sizeof h - 1] = '\0';
  size_t n = 0;
  for (const char *p = h; *p && n + 1 < sizeof host_name; ++p)
    host_name[n++] = isalnum((unsigned char)*p) || *p == '-' ? *p : '-';
  host_name[n] = '\0';
}
const char *bw_outfile_host(void) {
  pthread_once(&host_once, host_init);
  return host_name;
}

bw_status bw_outfile_temp_name(const char *path, char *tmp, size_t len, char *err,
                               size_t errlen) {
  int n = snprintf(tmp, len, "%s.tmp.%s.%ld", path, bw_outfile_host(), (long)getpid());
  if (n < 0 || (size_t)n >= len || (size_t)n >= BW_TMP_PATH_MAX)
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  return BW_OK;
}

int bw_outfile_temp_stale(const char *name) {
  const char *t = NULL;
  for (const char *p = strstr(name, ".tmp."); p; p = strstr(p + 1, ".tmp.")) t = p;
  if (!t) return 0;
  const char *host = t + 5, *dot = strrchr(host, '.');
  if (!dot || dot == host) return 0;
  const char *me = bw_outfile_host();
  size_t hl = (size_t)(dot - host);
  if (hl != strlen(me) || strncmp(host, me, hl) != 0) return 0; /* another node's */
  long pid = 0;
  const char *d = dot + 1;
  if (!*d) return 0;
  for (; *d; ++d) {
    if (*d < '0' || *d > '9' || pid > 1000000000L) return 0;
    pid = 10 * pid + (*d - '0');
  }
  if (pid <= 0 || pid == (long)getpid()) return 0;
  return kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

bw_status bw_outfile_target(const char *path, int *stream, char *err, size_t errlen) {
  struct stat st;
  *stream = 0;
  if (lstat(path, &st) != 0) {
    if (errno == ENOENT) return BW_OK;
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(errno));
  }
  if (S_ISREG(st.st_mode)) return BW_OK;
  int link = S_ISLNK(st.st_mode);
  if (link && stat(path, &st) != 0)
    return bw_errorf(BW_EIO, err, errlen,
                     "%s: is a symbolic link to nothing: burrow replaces only regular files "
                     "(remove the link or choose another name)",
                     path);
  if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) {
    *stream = 1;
    return BW_OK;
  }
  const char *what = S_ISDIR(st.st_mode)   ? "a directory"
                     : S_ISBLK(st.st_mode) ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                     : link                 ? "a symbolic link to a file"
                                            : "not a regular file";
  return bw_errorf(BW_EIO, err, errlen,
                   "%s: is %s: burrow replaces only regular files and writes into FIFOs and "
                   "character devices (remove it or choose another name)",
                   path, what);
}

bw_status bw_outfile_temp_create(const char *tmp, int *fd, char *err, size_t errlen) {
  *fd = -1;
  for (int attempt = 0; attempt < 2; ++attempt) {
    int f = open(tmp, O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (f >= 0) {
      if (bw_outfile_track(tmp, 1) != 0) {
        close(f);
        unlink(tmp);
        return bw_errorf(BW_ENOMEM, err, errlen,
                         "%s: out of memory registering the temporary file", tmp);
      }
      *fd = f;
      return BW_OK;
    }
    if (errno != EEXIST || attempt) break;
    /* left by an earlier process of this pid (killed, the pid reused): a
     * regular file of ours, not a link, not open here */
    struct stat st;
    int open_here = 0;
    for (tmp_slot *s = atomic_load(&slots); s && !open_here; s = s->next)
      open_here = atomic_load(&s->state) == SLOT_LIVE && strcmp(s->path, tmp) == 0;
    if (open_here || lstat(tmp, &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != geteuid() ||
        st.st_nlink != 1)
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: temporary file exists and is not a leftover of burrow", tmp);
    unlink(tmp);
  }
  return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", tmp, strerror(errno));
}

bw_status bw_outfile_temp_finish(int fd, const char *tmp, const char *path, char *err,
                                 size_t errlen) {
  bw_status st = BW_OK;
  if (fd >= 0 && fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
    st = bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", path, strerror(errno));
  if (fd >= 0 && close(fd) != 0 && st == BW_OK)
    st = bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", path, strerror(errno));
  if (st == BW_OK) {
    /* the target may have changed while writing: never rename over a
     * non-regular file */
    int stream;
    st = bw_outfile_target(path, &stream, err, errlen);
    if (st == BW_OK && stream)
      st = bw_errorf(BW_EIO, err, errlen, "%s: became a FIFO or device while written", path);
  }
  if (st == BW_OK && rename(tmp, path) != 0)
    st = bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", path, strerror(errno));
  if (st != BW_OK) unlink(tmp);
  bw_outfile_track(tmp, 0);
  return st;
}

bw_status bw_outfile_open(bw_outfile *f, const char *path, char *err, size_t errlen) {
  memset(f, 0, sizeof *f);
  if (strlen(path) >= sizeof f->path)
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  snprintf(f->path, sizeof f->path, "%s", path);
  bw_status st = bw_outfile_target(path, &f->stream, err, errlen);
  if (st != BW_OK) return st;
  if (f->stream) {
    /* a FIFO or a device the user named: written into, in place */
    int fd = open(path, O_WRONLY | O_CLOEXEC);
    if (fd < 0 || !(f->fp = fdopen(fd, "wb"))) {
      int e = errno;
      if (fd >= 0) close(fd);
      return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(e));
    }
    return BW_OK;
  }
  if ((st = bw_outfile_temp_name(path, f->tmp, sizeof f->tmp, err, errlen)) != BW_OK) return st;
  int fd;
  if ((st = bw_outfile_temp_create(f->tmp, &fd, err, errlen)) != BW_OK) {
    f->tmp[0] = '\0';
    return st;
  }
  if (!(f->fp = fdopen(fd, "wb"))) {
    int e = errno;
    close(fd);
    unlink(f->tmp);
    bw_outfile_track(f->tmp, 0);
    f->tmp[0] = '\0';
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot write: %s", path, strerror(e));
  }
  return BW_OK;
}

bw_status bw_outfile_commit(bw_outfile *f, char *err, size_t errlen) {
  if (!f->fp) return bw_errorf(BW_EIO, err, errlen, "%s: not open", f->path);
  errno = 0;
  int bad = fflush(f->fp) != 0 || ferror(f->fp);
  int e = errno;
  if (f->stream) {
    if (fclose(f->fp) != 0 && !bad) bad = 1, e = errno;
    f->fp = NULL;
    if (bad)
      return bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", f->path,
                       e ? strerror(e) : "write error");
    return BW_OK;
  }
  /* the stream's descriptor is synced and closed by temp_finish */
  int fd = dup(fileno(f->fp));
  if (fclose(f->fp) != 0 && !bad) bad = 1, e = errno;
  f->fp = NULL;
  if (bad || fd < 0) {
    if (fd >= 0) close(fd);
    unlink(f->tmp);
    bw_outfile_track(f->tmp, 0);
    f->tmp[0] = '\0';
    return bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", f->path,
                     e ? strerror(e) : "write error");
  }
  bw_status st = bw_outfile_temp_finish(fd, f->tmp, f->path, err, errlen);
  f->tmp[0] = '\0';
  return st;
}

void bw_outfile_abort(bw_outfile *f) {
  if (f->fp) fclose(f->fp);
  f->fp = NULL;
  if (f->tmp[0]) {
    unlink(f->tmp);
    bw_outfile_track(f->tmp, 0);
    f->tmp[0] = '\0';
  }
}

bw_status bw_write_file(const char *path, const void *data, size_t len, char *err,
                        size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  if (len && fwrite(data, 1, len, f.fp) != len) {
    int e = errno;
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: write failed: %s", path, strerror(e));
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

double bw_cpu_time(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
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
