/* core/core.h — what every burrow module shares: status codes, error
 * messages in a caller's buffer, atomic file output, small vector helpers,
 * spatial math (spatial.h).
 * Nothing here knows about physics. */
#ifndef BW_CORE_H
#define BW_CORE_H

#include <stddef.h>
#include <stdio.h>

#include "spatial.h" /* rotations, quaternions, rpy, SE(3) */

#ifdef __cplusplus
extern "C" {
#endif

#define BW_VERSION "0.1.0"

/* pi and degrees (M_PI is not C11) */
#define BW_PI 3.14159265358979323846
#define BW_DEG (BW_PI / 180.0) /* rad per degree */

/* small vector helpers (3-vectors of doubles) */
static inline double bw_dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void bw_sub3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
static inline void bw_cross3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/* one list defines each status code and its text (SUNDIALS-style X-macro) */
#define BW_STATUS_LIST(X)                                            \
  X(BW_OK, "ok")                                                     \
  X(BW_EINPUT, "invalid input")                                      \
  X(BW_EIO, "file could not be read or written")                     \
  X(BW_ENOMEM, "out of memory")                                      \
  X(BW_EDIVERGED, "simulation diverged")                             \
  X(BW_EMESH, "invalid mesh")                                        \
  X(BW_ESOLVER, "numerical solver failed")                           \
  X(BW_EINTERRUPTED, "interrupted")                                  \
  X(BW_EINTERNAL, "internal error")

typedef enum {
#define BW_STATUS_ENUM(code, text) code,
  BW_STATUS_LIST(BW_STATUS_ENUM)
#undef BW_STATUS_ENUM
  BW_STATUS_COUNT
} bw_status;

/* the text of a status code; never NULL */
const char *bw_status_text(bw_status st);

/* name of a status code ("BW_EINPUT"); never NULL */
const char *bw_status_name(bw_status st);

/* printf into err (size errlen, may be NULL/0) and return st */
bw_status bw_errorf(bw_status st, char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ---- atomic output: write to "<path>.tmp.<pid>", rename on close ---- */
typedef struct {
  FILE *fp;          /* stream to write to */
  char path[1024];   /* final name */
  char tmp[1100];    /* temporary name */
} bw_outfile;

/* open a temporary file next to path; BW_EIO with a message on failure */
bw_status bw_outfile_open(bw_outfile *f, const char *path, char *err, size_t errlen);
/* flush, close and rename to the final name; on error remove the temporary */
bw_status bw_outfile_commit(bw_outfile *f, char *err, size_t errlen);
/* close and remove the temporary (nothing appears under the final name) */
void bw_outfile_abort(bw_outfile *f);
/* write a whole buffer atomically */
bw_status bw_write_file(const char *path, const void *data, size_t len, char *err,
                        size_t errlen);
/* create a directory and its parents (like mkdir -p) */
bw_status bw_mkdirs(const char *path, char *err, size_t errlen);
/* register (on = 1) or forget (on = 0) a temporary file that another library
 * writes (e.g. a plot), so an interrupted run removes it too */
void bw_outfile_track(const char *tmp, int on);
/* remove every temporary output file still open (safe in a signal handler) */
void bw_outfile_cleanup_all(void);

/* wall clock, s (monotonic): for timings, never for results */
double bw_wall_time(void);

#ifdef __cplusplus
}
#endif
#endif
