/* core/core.h — what every burrow module shares: status codes, error
 * messages in a caller's buffer, atomic file output, small vector helpers,
 * spatial math (spatial.h).
 * Nothing here knows about physics. */
#ifndef BW_CORE_H
#define BW_CORE_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "version.h" /* BW_VERSION, generated from the project's VERSION */

/* BW_API marks the functions libburrow.so exports: the libraries are
 * compiled with hidden visibility, so everything else stays internal */
#if defined(__GNUC__) || defined(__clang__)
#define BW_API __attribute__((visibility("default")))
#else
#define BW_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* the library's version, "MAJOR.MINOR.PATCH" (the BW_VERSION it was built
 * with; a program compiled against other headers may differ) */
BW_API const char *bw_version(void);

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
BW_API const char *bw_status_text(bw_status st);

/* name of a status code ("BW_EINPUT"); never NULL */
BW_API const char *bw_status_name(bw_status st);

/* printf into err (size errlen, may be NULL/0) and return st */
BW_API bw_status bw_errorf(bw_status st, char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ---- atomic output ----
 * A file is written under a temporary name "<path>.tmp.<host>.<pid>" in its
 * own folder, created exclusively (O_EXCL | O_NOFOLLOW: a link planted under
 * that name is refused, never followed), synced, and renamed over path when
 * complete. Only a regular file (or nothing) at path is replaced: a FIFO or a
 * character device there (also behind a symbolic link, e.g. /dev/stdout) is
 * written into as a stream; a symbolic link to a file, a directory, a block
 * device or a socket is refused (BW_EIO naming it). */
#define BW_TMP_PATH_MAX 1100 /* longest temporary name, bytes with the NUL */
typedef struct {
  FILE *fp;          /* stream to write to */
  char path[1024];   /* final name */
  char tmp[BW_TMP_PATH_MAX]; /* temporary name ("" when writing into a stream) */
  int stream;        /* 1: path is a FIFO or device, written in place */
} bw_outfile;

/* open a temporary file next to path; BW_EIO with a message on failure
 * (BW_ENOMEM when the temporary cannot be registered for removal) */
BW_API bw_status bw_outfile_open(bw_outfile *f, const char *path, char *err, size_t errlen);
/* flush, sync, close and rename to the final name; on error remove the
 * temporary and return BW_EIO naming path and the reason */
BW_API bw_status bw_outfile_commit(bw_outfile *f, char *err, size_t errlen);
/* close and remove the temporary (nothing appears under the final name) */
BW_API void bw_outfile_abort(bw_outfile *f);
/* write a whole buffer atomically */
BW_API bw_status bw_write_file(const char *path, const void *data, size_t len, char *err,
                        size_t errlen);

/* the pieces of bw_outfile, for writers that hold a descriptor or let a
 * library write the file (a plot):
 * what is at path: BW_OK and *stream = 0 for nothing or a regular file
 * (replaced by rename), *stream = 1 for a FIFO or a character device (written
 * into), BW_EIO naming anything else */
BW_API bw_status bw_outfile_target(const char *path, int *stream, char *err, size_t errlen);
/* this process's temporary name for path into tmp (len bytes) */
BW_API bw_status bw_outfile_temp_name(const char *path, char *tmp, size_t len, char *err,
                               size_t errlen);
/* create tmp exclusively (never through a link) and register it for removal
 * on a signal; *fd open for reading and writing */
BW_API bw_status bw_outfile_temp_create(const char *tmp, int *fd, char *err, size_t errlen);
/* sync and close fd (may be -1: already closed), rename tmp over path (a
 * regular file or nothing), forget tmp; on error tmp is removed */
BW_API bw_status bw_outfile_temp_finish(int fd, const char *tmp, const char *path, char *err,
                                 size_t errlen);
/* is name ("<anything>.tmp.<host>.<pid>") a temporary of this host whose
 * process no longer exists (a killed run's leftover); temporaries of other
 * hosts are never judged stale */
BW_API int bw_outfile_temp_stale(const char *name);
/* this host's name as temporary names carry it */
BW_API const char *bw_outfile_host(void);

/* create a directory and its parents (like mkdir -p) */
BW_API bw_status bw_mkdirs(const char *path, char *err, size_t errlen);
/* register (on = 1) or forget (on = 0) a temporary file, so an interrupted
 * run removes it too; safe from several threads at once (a path is forgotten
 * by the thread that registered it). 0, or -1: out of memory registering
 * (on), not registered (off). No limit on how many are open at once. */
BW_API int bw_outfile_track(const char *tmp, int on);
/* remove every temporary output file still open (async-signal-safe: no
 * allocation, no lock) */
BW_API void bw_outfile_cleanup_all(void);

/* wall clock, s (monotonic): for timings, never for results */
BW_API double bw_wall_time(void);
/* CPU time of the calling thread, s: for timings on a shared machine */
BW_API double bw_cpu_time(void);

/* ---- Ctrl-C for library callers ----
 * Long calls check a stop flag (bw_cosim_hooks.stop, bw_reduced_def.stop,
 * bw_thrust_run_opts.stop) and return BW_EINTERRUPTED once it is set. A
 * program that owns its signals sets the flag from its own handler. A caller
 * that does not (a script, a notebook) can let burrow do it around a call:
 * between bw_sigint_catch(flag) and bw_sigint_release(), SIGINT sets *flag to
 * 1 instead of what it did before, and release puts the previous disposition
 * back. One catch at a time per process: BW_EINPUT if SIGINT is already
 * caught. */
BW_API bw_status bw_sigint_catch(volatile sig_atomic_t *flag, char *err, size_t errlen);
BW_API void bw_sigint_release(void);

#ifdef __cplusplus
}
#endif

/* rotations, quaternions, rpy, SE(3) (it includes this file for BW_API) */
#include "spatial.h"
#endif
