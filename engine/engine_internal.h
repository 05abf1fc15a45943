/* engine/engine_internal.h — private helpers of the engine module */
#ifndef BW_ENGINE_INTERNAL_H
#define BW_ENGINE_INTERNAL_H

#include "engine.h"

#define BW_HULL_MAX_POINTS 256

/* a convex hull: its points, outward face planes (a, b, c, d with
 * n . p = d, shape frame), ODE polygons ([count, i0, i1, ...] per face,
 * counter-clockwise from outside) and a fan triangulation of the faces */
typedef struct {
  int npts;
  double *pts;      /* npts x 3 */
  int nplanes;
  double *planes;   /* nplanes x 4 */
  unsigned *polys;
  int ntri;
  int *tris;        /* ntri x 3 */
} bw_hull;

/* build the hull of n points (n x 3); BW_EINPUT for too few, non-finite or
 * flat point sets */
bw_status bw_hull_build(const double *pts, int n, bw_hull *h, char *err, size_t errlen);
void bw_hull_free(bw_hull *h);

/* run fn(arg) with ODE's error and debug handlers returning here instead of
 * aborting: 0 if fn returned, 1 if ODE failed inside it (its message in msg,
 * which may be NULL). Thread-safe: the handlers are process-wide but each
 * thread has its own guard; ODE messages during fn count on world e (may be
 * NULL: then printed). After a failure, whatever fn was changing in ODE is
 * in an unknown state: treat the world as corrupt. */
int bw_ode_guarded(bw_engine *e, void (*fn)(void *), void *arg, char *msg, size_t msglen);

#endif
