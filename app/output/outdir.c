/* app/output/outdir.c — output folders: created, checked, locked, cleaned */
#define _POSIX_C_SOURCE 200809L
#include "outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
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
  int fd, part_fd;
} claims[MAX_CLAIMS];
static int nclaims;

/* remove the temporaries a killed burrow of this host left: regular files of
 * this user named "<name>.tmp.<host>.<pid>" whose process no longer exists;
 * never a link, a file of another user or another node's temporary (a shard
 * on another node may be writing it) */
static void remove_temporaries(const char *dir, int depth) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char path[2048];
  while ((e = readdir(d))) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    int n = snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (n < 0 || (size_t)n >= sizeof path) continue;
    struct stat st;
    if (lstat(path, &st) != 0) continue;
    if (S_ISREG(st.st_mode) && st.st_uid == geteuid() && st.st_nlink == 1 &&
        bw_outfile_temp_stale(e->d_name))
      unlink(path);
    else if (S_ISDIR(st.st_mode) && depth > 0)
      remove_temporaries(path, depth - 1);
  }
  closedir(d);
}

/* open dir/name as a lock file: a regular file with one link, never through a
 * symbolic link (a planted link would make burrow truncate its target) */
static int open_lock(const char *dir, const char *name, char *err, size_t errlen) {
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  int fd = open(path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0666);
  if (fd < 0) {
    int e = errno;
    if (e == ELOOP)
      bw_errorf(BW_EIO, err, errlen,
                "%s: is a symbolic link: burrow's lock must be a file of its own (remove it)",
                path);
    else
      bw_errorf(BW_EIO, err, errlen, "%s: output folder cannot be written: %s", dir,
                strerror(e));
    return -1;
  }
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
    close(fd);
    bw_errorf(BW_EIO, err, errlen,
              "%s: is not a regular file with one link: burrow's lock must be a file of its "
              "own (remove it)",
              path);
    return -1;
  }
  return fd;
}

/* take an fcntl lock of type on fd; BW_EIO naming the holder when another
 * process holds a conflicting one */
static bw_status lock_fd(int fd, short type, const char *dir, char *err, size_t errlen) {
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = type;
  fl.l_whence = SEEK_SET;
  if (fcntl(fd, F_SETLK, &fl) == 0) return BW_OK;
  int e = errno;
  char holder[512] = "";
  struct flock q;
  memset(&q, 0, sizeof q);
  q.l_type = F_WRLCK;
  q.l_whence = SEEK_SET;
  long pid = fcntl(fd, F_GETLK, &q) == 0 && q.l_type != F_UNLCK ? (long)q.l_pid : -1;
  if (q.l_type == F_RDLCK) {
    /* shards hold the folder's lock shared and record themselves elsewhere */
    snprintf(holder, sizeof holder, "a sweep shard, pid %ld", pid);
  } else {
    ssize_t n = pread(fd, holder, sizeof holder - 1, 0);
    holder[n > 0 ? n : 0] = '\0';
    char *nl = strchr(holder, '\n');
    if (nl) *nl = '\0';
    if (!holder[0]) snprintf(holder, sizeof holder, "pid %ld", pid);
  }
  if (e == EACCES || e == EAGAIN)
    return bw_errorf(BW_EIO, err, errlen,
                     "%s: output folder in use by another burrow (%s): wait for it to finish "
                     "or choose another --out",
                     dir, holder);
  return bw_errorf(BW_EIO, err, errlen, "%s: output folder cannot be locked: %s", dir,
                   strerror(e));
}

/* write the holder's line into a lock file */
static bw_status record_holder(int fd, const char *dir, const char *lock, const char *what,
                               char *err, size_t errlen) {
  char info[1400];
  time_t now = time(NULL);
  struct tm tm;
  char when[64] = "";
  if (gmtime_r(&now, &tm)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  int n = snprintf(info, sizeof info, "pid %ld on %s, started %s: %s\n", (long)getpid(),
                   bw_outfile_host(), when, what ? what : "burrow");
  if (n < 0) n = 0;
  if ((size_t)n >= sizeof info) n = (int)sizeof info - 1;
  if (ftruncate(fd, 0) != 0 || pwrite(fd, info, (size_t)n, 0) != n)
    return bw_errorf(BW_EIO, err, errlen, "%s/%s: cannot write: %s", dir, lock,
                     strerror(errno));
  return BW_OK;
}

bw_status bw_outdir_claim(const char *dir, const char *lock, const char *what, char *err,
                          size_t errlen) {
  struct stat st;
  /* the root of the file system is nobody's output folder: its stale
   * temporaries would be searched two levels deep */
  if (stat(dir, &st) == 0) {
    struct stat root;
    if (stat("/", &root) == 0 && st.st_dev == root.st_dev && st.st_ino == root.st_ino)
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: is the root of the file system: choose a folder of its own for "
                       "--out",
                       dir);
  }
  bw_status s = bw_mkdirs(dir, err, errlen);
  if (s != BW_OK) return s;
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
  /* the folder's lock: held exclusively by a run, shared by the parts of one
   * job (sweep shards), which each hold a lock of their own name besides */
  int fd = open_lock(dir, BW_OUTDIR_LOCK, err, errlen), part = -1;
  if (fd < 0) return BW_EIO;
  s = lock_fd(fd, lock ? F_RDLCK : F_WRLCK, dir, err, errlen);
  if (s == BW_OK && lock) {
    part = open_lock(dir, lock, err, errlen);
    if (part < 0) s = BW_EIO;
    if (s == BW_OK) s = lock_fd(part, F_WRLCK, dir, err, errlen);
    if (s == BW_OK) s = record_holder(part, dir, lock, what, err, errlen);
  } else if (s == BW_OK) {
    s = record_holder(fd, dir, BW_OUTDIR_LOCK, what, err, errlen);
  }
  if (s != BW_OK) {
    close(fd);
    if (part >= 0) close(part);
    return s;
  }
  claims[nclaims].dev = st.st_dev;
  claims[nclaims].ino = st.st_ino;
  claims[nclaims].fd = fd;
  claims[nclaims].part_fd = part;
  ++nclaims;
  remove_temporaries(dir, 2);
  return BW_OK;
}
