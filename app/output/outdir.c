/* app/output/outdir.c — output folders: created, checked, locked, cleaned */
#define _POSIX_C_SOURCE 200809L
#include "outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define MAX_CLAIMS 16

/* folders claimed by this process (dev, inode): the lock fds stay open */
static struct {
  dev_t dev;
  ino_t ino;
  int fd;
} claims[MAX_CLAIMS];
static int nclaims;

/* the pid of a temporary "<anything>.tmp.<pid>", or 0 if name is not one */
static long temporary_pid(const char *name) {
  const char *t = strstr(name, ".tmp.");
  if (!t) return 0;
  const char *last;
  for (last = t; (t = strstr(t + 1, ".tmp.")); last = t) {
  }
  const char *d = last + 5;
  if (!*d) return 0;
  long pid = 0;
  for (; *d; ++d) {
    if (*d < '0' || *d > '9' || pid > 1000000000L) return 0;
    pid = 10 * pid + (*d - '0');
  }
  return pid;
}

/* a temporary is stale when no process of its pid lives here (shards of a
 * sweep may share a folder: their live temporaries stay) */
static int stale(long pid) { return pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH; }

static void remove_temporaries(const char *dir, int depth) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char path[2048];
  while ((e = readdir(d))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(path, &st) != 0) continue;
    if (S_ISREG(st.st_mode) && stale(temporary_pid(e->d_name)))
      unlink(path);
    else if (S_ISDIR(st.st_mode) && depth > 0)
      remove_temporaries(path, depth - 1);
  }
  closedir(d);
}

bw_status bw_outdir_claim(const char *dir, const char *lock, const char *what, char *err,
                          size_t errlen) {
  if (!lock) lock = BW_OUTDIR_LOCK;
  bw_status s = bw_mkdirs(dir, err, errlen);
  if (s != BW_OK) return s;
  struct stat st;
  if (stat(dir, &st) != 0)
    return bw_errorf(BW_EIO, err, errlen, "%s: output folder: %s", dir, strerror(errno));
  if (!S_ISDIR(st.st_mode))
    return bw_errorf(BW_EIO, err, errlen, "%s: output folder: exists and is not a directory",
                     dir);
  for (int i = 0; i < nclaims; ++i)
    if (claims[i].dev == st.st_dev && claims[i].ino == st.st_ino) return BW_OK;
  if (nclaims == MAX_CLAIMS)
    return bw_errorf(BW_EINTERNAL, err, errlen, "%s: more than %d output folders", dir,
                     MAX_CLAIMS);
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, lock);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    return bw_errorf(BW_EIO, err, errlen, "%s: output folder cannot be written: %s", dir,
                     strerror(errno));
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(fd, F_SETLK, &fl) != 0) {
    int e = errno;
    char holder[512] = "";
    struct flock q;
    memset(&q, 0, sizeof q);
    q.l_type = F_WRLCK;
    q.l_whence = SEEK_SET;
    ssize_t n = pread(fd, holder, sizeof holder - 1, 0);
    holder[n > 0 ? n : 0] = '\0';
    char *nl = strchr(holder, '\n');
    if (nl) *nl = '\0';
    long pid = fcntl(fd, F_GETLK, &q) == 0 && q.l_type != F_UNLCK ? (long)q.l_pid : -1;
    close(fd);
    if (!holder[0]) snprintf(holder, sizeof holder, "pid %ld", pid);
    if (e == EACCES || e == EAGAIN)
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: output folder in use by another burrow (%s): wait for it to finish "
                       "or choose another --out",
                       dir, holder);
    return bw_errorf(BW_EIO, err, errlen, "%s: output folder cannot be locked: %s", dir,
                     strerror(e));
  }
  char info[1400];
  time_t now = time(NULL);
  struct tm tm;
  char when[64] = "";
  if (gmtime_r(&now, &tm)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  int n = snprintf(info, sizeof info, "pid %ld, started %s: %s\n", (long)getpid(), when,
                   what ? what : "burrow");
  if (n < 0) n = 0;
  if ((size_t)n >= sizeof info) n = (int)sizeof info - 1;
  if (ftruncate(fd, 0) != 0 || pwrite(fd, info, (size_t)n, 0) != n) {
    int e = errno;
    close(fd);
    return bw_errorf(BW_EIO, err, errlen, "%s/%s: cannot write: %s", dir, lock,
                     strerror(e));
  }
  claims[nclaims].dev = st.st_dev;
  claims[nclaims].ino = st.st_ino;
  claims[nclaims].fd = fd;
  ++nclaims;
  remove_temporaries(dir, 2);
  return BW_OK;
}
