/* app/sweep/sweep_internal.h — the pieces a sweep executor is built from:
 * the resume record, the point loop of one worker thread and the local feed
 * (what a process hands its threads). Private to the application. */
#ifndef BW_SWEEP_INTERNAL_H
#define BW_SWEEP_INTERNAL_H

#include <omp.h>

#include "output.h"
#include "sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the resume record ----
 * A text file: a header line naming the sweep (hash, model, point count,
 * metric count, shard), then one line per finished point
 *   INDEX STATUS METRIC... *CHECK
 * (metrics %.17g, which round-trip exactly; CHECK: FNV-1a 32 of the text
 * before " *", in hex). Each line is appended with one write(2), so a killed
 * process leaves whole lines; a torn or corrupt line (a crash while writing, a
 * full disk) fails its check and is dropped, and the record is rewritten
 * (temporary file, rename) without it before anything is appended. */
typedef struct {
  char path[1100];
  int fd;           /* appends, -1 when closed */
  int lockfd;       /* flock on PATH.lock held while open */
  double last_sync; /* wall time of the last fdatasync */
} bw_sweep_record;

/* read a record of this sweep (shard K of N; N = 1: the whole sweep): marks
 * done[p] and fills results[p] for each verified line whose point is not
 * done yet; *nread new points, *ndropped lines that failed their check.
 * *exists = 0 (and BW_OK) when there is no file. BW_EINPUT, naming the file,
 * when it belongs to another sweep or shard or is not a record. */
bw_status bw_sweep_record_read(const char *path, const bw_sweep *sw, int shard, int nshard,
                               bw_sweep_result *results, unsigned char *done, int *nread,
                               int *ndropped, int *exists, char *err, size_t errlen);

/* lock PATH (BW_EIO naming the holder when another process has it), resume
 * what it holds (as bw_sweep_record_read), rewrite it when a line was
 * dropped, and open it for appends; a new record gets its header */
bw_status bw_sweep_record_open(bw_sweep_record *rec, const char *path, const bw_sweep *sw,
                               int shard, int nshard, bw_sweep_result *results,
                               unsigned char *done, int *nresumed, char *err, size_t errlen);

/* append the line of point p (one write(2); fdatasync at most once a second) */
bw_status bw_sweep_record_add(bw_sweep_record *rec, const bw_sweep *sw, int p,
                              const bw_sweep_result *r, char *err, size_t errlen);

/* sync, close and unlock */
void bw_sweep_record_close(bw_sweep_record *rec);

/* ---- execution ---- */

/* where a worker thread gets points: deliver the result of point `done`
 * (-1: none yet; r NULL: the point was stopped by the stop flag and has no
 * result) and take the next point, or -1 when there is none. Called
 * concurrently from every worker thread of the process. */
typedef struct bw_sweep_feed {
  int (*next)(struct bw_sweep_feed *f, int done, const bw_sweep_result *r);
  volatile sig_atomic_t *stop; /* passed to the model's eval (NULL: none) */
} bw_sweep_feed;

/* the loop of one worker thread: evaluates points until the feed has none.
 * A point that fails is reported on stderr and delivered as failed; a point
 * the stop flag stopped is handed back without a result. */
void bw_sweep_work(const bw_sweep *sw, bw_sweep_feed *feed);

/* evaluate point p: BW_OK; BW_EINTERRUPTED when stop stopped it (no
 * result: it must not be recorded); any other status is a failure, r is
 * BW_POINT_FAILED with NaN metrics and msg the reason */
bw_status bw_sweep_eval(const bw_sweep *sw, int p, volatile sig_atomic_t *stop,
                        bw_sweep_result *r, char *msg, size_t len);

/* the feed of one process: the points still to do (this shard's, not in the
 * record) in grid order, the results by index and the record, under a lock */
typedef struct {
  bw_sweep_feed base;
  const bw_sweep *sw;
  bw_sweep_result *results;
  int *pending;
  int npending, cursor;
  int ndone, ntotal; /* this shard's points finished (resumed included), in all */
  int nresumed;      /* of ndone, read from the record */
  int stopped;       /* a point came back stopped (on any rank): hand out no more */
  int have_record;
  bw_sweep_record rec;
  bw_progress prog;
  bw_status st;      /* first record write error: stops handing out points */
  char err[1200];
  omp_lock_t lock;
} bw_sweep_local;

/* resume from the record (o->record may be NULL) and list the points to do */
bw_status bw_sweep_local_begin(bw_sweep_local *L, const bw_sweep *sw, const bw_sweep_opts *o,
                               bw_sweep_result *results, int *nresumed, char *err, size_t errlen);

/* the local feed's next, for a caller that may not want a point (take = 0:
 * deliver only; returns -1) */
int bw_sweep_local_next(bw_sweep_local *L, int done, const bw_sweep_result *r, int take);

/* close the record (kept: bw_sweep_record_remove deletes it once the
 * outputs are written) and return the first write error, if any, else
 * BW_EINTERRUPTED when points are missing (the stop flag) */
bw_status bw_sweep_local_end(bw_sweep_local *L, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
