/* app/sweep/sweep_record.c — the resume record of a sweep (and of each shard):
 * verified lines, atomic appends, a lock, and the merge of shard records */
#define _DEFAULT_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sweep_internal.h"

/* ---- identity ---- */

typedef struct {
  unsigned long long h;
} fnv64;

static void fnv64_mix(fnv64 *f, const char *s) {
  for (; *s; ++s) {
    f->h ^= (unsigned char)*s;
    f->h *= 1099511628211ULL;
  }
}

/* FNV-1a over the sweep's full description: a record only resumes the same sweep */
unsigned long long bw_sweep_hash(const bw_sweep *sw) {
  fnv64 f = {1469598103934665603ULL};
  char buf[BW_STR_MAX];
  int n;
  bw_keys(&n);
  fnv64_mix(&f, sw->model->name);
  for (int i = 0; i < n; ++i) {
    bw_spec_format_key(&sw->spec, i, buf, sizeof buf);
    fnv64_mix(&f, buf);
    fnv64_mix(&f, "\n");
  }
  int no;
  const bw_key *ok = bw_obstacle_keys(&no);
  for (int j = 0; j < sw->spec.nobstacle; ++j) {
    fnv64_mix(&f, sw->spec.obstacle[j].name);
    for (int i = 0; i < no; ++i) {
      bw_format_value(&ok[i], (const char *)&sw->spec.obstacle[j] + ok[i].offset, buf, sizeof buf);
      fnv64_mix(&f, buf);
      fnv64_mix(&f, "\n");
    }
  }
  for (int a = 0; a < sw->naxis; ++a) {
    snprintf(buf, sizeof buf, "%d %.17g %.17g %d %d\n", sw->axis[a].key, sw->axis[a].start,
             sw->axis[a].stop, sw->axis[a].count, sw->axis[a].log);
    fnv64_mix(&f, buf);
  }
  return f.h;
}

/* FNV-1a 32 of n bytes: the check of one record line */
static unsigned line_check(const char *s, size_t n) {
  unsigned h = 2166136261u;
  for (size_t i = 0; i < n; ++i) {
    h ^= (unsigned char)s[i];
    h *= 16777619u;
  }
  return h;
}

void bw_sweep_record_name(char *buf, size_t len, const char *dir, int shard, int nshard) {
  char name[96];
  if (nshard <= 1)
    snprintf(name, sizeof name, "sweep.record");
  else
    snprintf(name, sizeof name, "sweep-shard-%d-of-%d.record", shard, nshard);
  bw_path_join(buf, len, dir, name);
}

static int format_header(char *buf, size_t len, const bw_sweep *sw, int shard, int nshard) {
  return snprintf(buf, len, "# burrow sweep record 2 hash=%016llx model=%s points=%d metrics=%d shard=%d/%d\n",
                  bw_sweep_hash(sw), sw->model->name, sw->npoints, sw->model->nmetric, shard,
                  nshard < 1 ? 1 : nshard);
}

/* the line of point p, with its check; its length */
static int format_line(char *buf, size_t len, const bw_sweep *sw, int p, const bw_sweep_result *r) {
  int n = snprintf(buf, len, "%d %d", p, r->status);
  for (int m = 0; m < sw->model->nmetric && n < (int)len; ++m)
    n += snprintf(buf + n, len - (size_t)n, " %.17g", r->metric[m]);
  if (n < (int)len) n += snprintf(buf + n, len - (size_t)n, " *%08x\n", line_check(buf, (size_t)n));
  return n;
}

/* parse one verified line; 0 when it fails its check or its fields */
static int parse_line(char *line, const bw_sweep *sw, int *p, bw_sweep_result *r) {
  size_t l = strlen(line);
  if (l == 0 || line[l - 1] != '\n') return 0; /* torn: the write did not finish */
  char *star = strstr(line, " *");
  if (!star) return 0;
  char *end;
  unsigned long chk = strtoul(star + 2, &end, 16);
  if (end != star + 10 || *end != '\n' || chk != line_check(line, (size_t)(star - line))) return 0;
  *star = '\0';
  memset(r, 0, sizeof *r);
  const char *s = line;
  long idx = strtol(s, &end, 10);
  if (end == s || idx < 0 || idx >= sw->npoints) return 0;
  s = end;
  long status = strtol(s, &end, 10);
  if (end == s || status < BW_POINT_OK || status > BW_POINT_BACKWARD) return 0;
  r->status = (int)status;
  for (int m = 0; m < sw->model->nmetric; ++m) {
    s = end;
    r->metric[m] = strtod(s, &end);
    if (end == s) return 0;
  }
  if (*end) return 0;
  *p = (int)idx;
  return 1;
}

bw_status bw_sweep_record_read(const char *path, const bw_sweep *sw, int shard, int nshard,
                               bw_sweep_result *results, unsigned char *done, int *nread,
                               int *ndropped, int *exists, char *err, size_t errlen) {
  *nread = *ndropped = *exists = 0;
  FILE *fp = fopen(path, "r");
  if (!fp) {
    if (errno == ENOENT) return BW_OK;
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot read the sweep record: %s", path,
                     strerror(errno));
  }
  *exists = 1;
  char want[512], line[8192];
  format_header(want, sizeof want, sw, shard, nshard);
  if (!fgets(line, sizeof line, fp)) { /* an empty file: nothing recorded */
    fclose(fp);
    *exists = 0;
    return BW_OK;
  }
  if (strcmp(line, want) != 0) {
    unsigned long long h = 0;
    int k = 0, n = 0;
    int is_record = sscanf(line, "# burrow sweep record 2 hash=%llx", &h) == 1;
    const char *sh = strstr(line, " shard=");
    if (sh) sscanf(sh, " shard=%d/%d", &k, &n);
    fclose(fp);
    if (!is_record)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "%s: not a sweep record of this burrow version: delete it to start over",
                       path);
    if (h != bw_sweep_hash(sw))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "%s: recorded by a different sweep (record %016llx, %s now %016llx): the "
                       "sweep file, its base scenario or a --set changed since; delete the record "
                       "to start over, or use another --out",
                       path, h, sw->path, bw_sweep_hash(sw));
    return bw_errorf(BW_EINPUT, err, errlen, "%s: recorded as shard %d/%d, expected shard %d/%d",
                     path, k, n, shard, nshard < 1 ? 1 : nshard);
  }
  int lineno = 1;
  while (fgets(line, sizeof line, fp)) {
    ++lineno;
    int p;
    bw_sweep_result r;
    if (!parse_line(line, sw, &p, &r) || (nshard > 1 && p % nshard != shard)) {
      ++*ndropped;
      fprintf(stderr, "burrow sweep: %s:%d: %s line dropped (its point is recomputed)\n", path,
              lineno, strchr(line, '\n') ? "corrupt" : "truncated");
      continue;
    }
    if (done[p]) continue; /* the first line of a point wins */
    results[p] = r;
    done[p] = 1;
    ++*nread;
  }
  int bad = ferror(fp);
  fclose(fp);
  if (bad) return bw_errorf(BW_EIO, err, errlen, "%s: read error", path);
  return BW_OK;
}

/* ---- the lock ---- */

/* flock PATH.lock, checking that the file locked is still the one at that
 * path (a finishing sweep unlinks it) */
static bw_status take_lock(const char *path, int *fd_out, char *err, size_t errlen) {
  char lock[1200];
  snprintf(lock, sizeof lock, "%s.lock", path);
  for (int attempt = 0; attempt < 8; ++attempt) {
    /* never through a link: a planted one would make the sweep truncate its
     * target */
    int fd = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0666);
    if (fd < 0 && errno == ELOOP)
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: is a symbolic link: the sweep's lock must be a file of its own "
                       "(remove it)",
                       lock);
    if (fd < 0)
      return bw_errorf(BW_EIO, err, errlen, "%s: cannot create: %s", lock, strerror(errno));
    struct stat ls;
    if (fstat(fd, &ls) != 0 || !S_ISREG(ls.st_mode) || ls.st_nlink != 1) {
      close(fd);
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: is not a regular file with one link: the sweep's lock must be a "
                       "file of its own (remove it)",
                       lock);
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char holder[128] = "";
      ssize_t n = read(fd, holder, sizeof holder - 1);
      holder[n > 0 ? n : 0] = '\0';
      holder[strcspn(holder, "\n")] = '\0';
      close(fd);
      return bw_errorf(BW_EIO, err, errlen,
                       "%s: in use by another burrow sweep (%s): wait for it to finish or stop it",
                       path, holder[0] ? holder : "unknown process");
    }
    struct stat a, b; /* still the file at that path (not one a finishing sweep unlinked) */
    if (fstat(fd, &a) == 0 && stat(lock, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      char host[64] = "?", text[128];
      gethostname(host, sizeof host - 1);
      int n = snprintf(text, sizeof text, "pid %ld on %s\n", (long)getpid(), host);
      if (ftruncate(fd, 0) == 0 && pwrite(fd, text, (size_t)n, 0) < 0) { /* informative only */
      }
      *fd_out = fd;
      return BW_OK;
    }
    close(fd); /* unlinked under us: take the new one */
  }
  return bw_errorf(BW_EIO, err, errlen, "%s.lock: cannot take the lock", path);
}

/* ---- writing ---- */

static bw_status write_all(int fd, const char *buf, size_t n, const char *path, char *err,
                           size_t errlen) {
  while (n) {
    ssize_t w = write(fd, buf, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      return bw_errorf(BW_EIO, err, errlen, "%s: cannot write the sweep record: %s", path,
                       w < 0 ? strerror(errno) : "short write");
    buf += w;
    n -= (size_t)w;
  }
  return BW_OK;
}

/* a fresh record (header and the given points) under a temporary name,
 * synced, renamed over path */
static bw_status rewrite(const char *path, const bw_sweep *sw, int shard, int nshard,
                         const bw_sweep_result *results, const unsigned char *done, char *err,
                         size_t errlen) {
  char tmp[BW_TMP_PATH_MAX], buf[8192];
  int fd, stream;
  bw_status st0 = bw_outfile_target(path, &stream, err, errlen);
  if (st0 == BW_OK && stream)
    st0 = bw_errorf(BW_EIO, err, errlen, "%s: the sweep record must be a regular file", path);
  if (st0 == BW_OK) st0 = bw_outfile_temp_name(path, tmp, sizeof tmp, err, errlen);
  if (st0 == BW_OK) st0 = bw_outfile_temp_create(tmp, &fd, err, errlen);
  if (st0 != BW_OK) return st0;
  int n = format_header(buf, sizeof buf, sw, shard, nshard);
  bw_status st = write_all(fd, buf, (size_t)n, path, err, errlen);
  for (int p = 0; st == BW_OK && p < sw->npoints; ++p) {
    if (!done[p]) continue;
    n = format_line(buf, sizeof buf, sw, p, &results[p]);
    st = write_all(fd, buf, (size_t)n, path, err, errlen);
  }
  if (st != BW_OK) {
    close(fd);
    unlink(tmp);
    bw_outfile_track(tmp, 0);
    return st;
  }
  return bw_outfile_temp_finish(fd, tmp, path, err, errlen);
}

bw_status bw_sweep_record_open(bw_sweep_record *rec, const char *path, const bw_sweep *sw,
                               int shard, int nshard, bw_sweep_result *results,
                               unsigned char *done, int *nresumed, char *err, size_t errlen) {
  memset(rec, 0, sizeof *rec);
  rec->fd = rec->lockfd = -1;
  *nresumed = 0;
  if (strlen(path) + 16 >= sizeof rec->path)
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  snprintf(rec->path, sizeof rec->path, "%s", path);
  bw_status st = take_lock(path, &rec->lockfd, err, errlen);
  if (st != BW_OK) return st;
  int ndropped, exists;
  st = bw_sweep_record_read(path, sw, shard, nshard, results, done, nresumed, &ndropped, &exists,
                            err, errlen);
  /* a new record, or one with a dropped line: write it whole, then append */
  if (st == BW_OK && (!exists || ndropped))
    st = rewrite(path, sw, shard, nshard, results, done, err, errlen);
  if (st == BW_OK) {
    rec->fd = open(path, O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
    if (rec->fd < 0)
      st = bw_errorf(BW_EIO, err, errlen, "%s: cannot write the sweep record: %s", path,
                     strerror(errno));
  }
  if (st != BW_OK) {
    bw_sweep_record_close(rec);
    return st;
  }
  rec->last_sync = bw_wall_time();
  return BW_OK;
}

bw_status bw_sweep_record_add(bw_sweep_record *rec, const bw_sweep *sw, int p,
                              const bw_sweep_result *r, char *err, size_t errlen) {
  char buf[8192];
  int n = format_line(buf, sizeof buf, sw, p, r);
  /* one write(2): a killed process leaves the whole line or none of it */
  ssize_t w;
  do w = write(rec->fd, buf, (size_t)n);
  while (w < 0 && errno == EINTR);
  if (w != n)
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot write the sweep record: %s", rec->path,
                     w < 0 ? strerror(errno) : "short write");
  double now = bw_wall_time();
  if (now - rec->last_sync >= 1.0) { /* survive a node crash, at most a second lost */
    fdatasync(rec->fd);
    rec->last_sync = now;
  }
  return BW_OK;
}

void bw_sweep_record_close(bw_sweep_record *rec) {
  if (rec->fd >= 0) {
    fdatasync(rec->fd);
    close(rec->fd);
  }
  if (rec->lockfd >= 0) {
    /* unlinked while held: a process that opened it meanwhile finds the
     * path gone after taking it and starts over (take_lock) */
    char lock[1200];
    snprintf(lock, sizeof lock, "%s.lock", rec->path);
    unlink(lock);
    close(rec->lockfd);
  }
  rec->fd = rec->lockfd = -1;
}

void bw_sweep_record_remove(const char *path) {
  int fd;
  char err[64];
  if (take_lock(path, &fd, err, sizeof err) != BW_OK) return; /* another sweep has it now */
  char lock[1200];
  snprintf(lock, sizeof lock, "%s.lock", path);
  unlink(path);
  unlink(lock);
  close(fd);
}

/* ---- merging shards ---- */

bw_status bw_sweep_merge(const bw_sweep *sw, const char *const *dirs, int ndirs,
                         bw_sweep_result *results, int *nshard_out, char *err, size_t errlen) {
  int nshard = 0;
  char first[1200] = "";
  /* find the part files and their shard count */
  for (int d = 0; d < ndirs; ++d) {
    DIR *dp = opendir(dirs[d]);
    if (!dp)
      return bw_errorf(BW_EINPUT, err, errlen, "--merge %s: cannot open the folder: %s", dirs[d],
                       strerror(errno));
    struct dirent *e;
    while ((e = readdir(dp))) {
      int k, n, len = 0;
      if (sscanf(e->d_name, "sweep-shard-%d-of-%d.record%n", &k, &n, &len) != 2 ||
          e->d_name[len] != '\0' || n < 2 || k < 0 || k >= n)
        continue;
      if (nshard && n != nshard) {
        closedir(dp);
        return bw_errorf(BW_EINPUT, err, errlen,
                         "--merge: %s/%s is one of %d shards but %s is one of %d", dirs[d],
                         e->d_name, n, first, nshard);
      }
      nshard = n;
      if (!first[0]) snprintf(first, sizeof first, "%s/%s", dirs[d], e->d_name);
    }
    closedir(dp);
  }
  if (!nshard) {
    char list[600] = "";
    for (int d = 0; d < ndirs; ++d)
      snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", d ? ", " : "", dirs[d]);
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--merge: no shard record (sweep-shard-K-of-N.record) in %s", list);
  }
  *nshard_out = nshard;
  unsigned char *done = calloc((size_t)sw->npoints, 1), *mine = calloc((size_t)sw->npoints, 1);
  bw_sweep_result *again = malloc(sizeof *again * (size_t)sw->npoints);
  if (!done || !mine || !again) {
    free(done), free(mine), free(again);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d points", sw->npoints);
  }
  bw_status st = BW_OK;
  for (int k = 0; st == BW_OK && k < nshard; ++k) {
    int found = 0;
    for (int d = 0; st == BW_OK && d < ndirs; ++d) {
      char path[1200];
      int nread, ndropped, exists;
      bw_sweep_record_name(path, sizeof path, dirs[d], k, nshard);
      memset(mine, 0, (size_t)sw->npoints);
      st = bw_sweep_record_read(path, sw, k, nshard, again, mine, &nread, &ndropped, &exists,
                                err, errlen);
      if (st != BW_OK || !exists) continue;
      /* every point of the shard, and the same result as another copy of it */
      int missing = 0;
      for (int p = k; p < sw->npoints; p += nshard) {
        if (!mine[p]) {
          ++missing;
          continue;
        }
        if (done[p] && (results[p].status != again[p].status ||
                        memcmp(results[p].metric, again[p].metric, sizeof again[p].metric) != 0))
          st = bw_errorf(BW_EINPUT, err, errlen,
                         "--merge: %s: point %d differs from another copy of shard %d/%d", path,
                         p, k, nshard);
        results[p] = again[p];
        done[p] = 1;
      }
      if (st == BW_OK && missing)
        st = bw_errorf(BW_EINPUT, err, errlen,
                       "--merge: shard %d/%d is incomplete: %d of its points missing in %s (rerun "
                       "burrow sweep %s --shard %d/%d to finish it)",
                       k, nshard, missing, path, sw->path, k, nshard);
      found = 1;
    }
    if (st == BW_OK && !found) {
      char list[600] = "";
      for (int d = 0; d < ndirs; ++d)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", d ? ", " : "", dirs[d]);
      st = bw_errorf(BW_EINPUT, err, errlen,
                     "--merge: shard %d/%d is missing: no sweep-shard-%d-of-%d.record in %s (run "
                     "burrow sweep %s --shard %d/%d)",
                     k, nshard, k, nshard, list, sw->path, k, nshard);
    }
  }
  free(done);
  free(mine);
  free(again);
  return st;
}
