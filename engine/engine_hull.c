/* engine/engine_hull.c — convex hull of a small point set, as the planes,
 * polygons and triangles ODE's convex geom and the drawing code need.
 * Brute force over point triples (O(n^4) worst case): obstacles and shapes
 * have tens of points and the hull is built once, at creation. */
#include "engine_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bw_hull_free(bw_hull *h) {
  free(h->pts);
  free(h->planes);
  free(h->polys);
  free(h->tris);
  memset(h, 0, sizeof *h);
}

/* 2D convex hull (monotone chain) of the points idx[0..m) projected on (u, v);
 * writes the hull in counter-clockwise order into out, returns its size */
typedef struct {
  double x, y;
  int i;
} pt2;
static int cmp_pt2(const void *a, const void *b) {
  const pt2 *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  if (p->y != q->y) return p->y < q->y ? -1 : 1;
  return p->i - q->i;
}
static double turn(const pt2 *o, const pt2 *a, const pt2 *b) {
  return (a->x - o->x) * (b->y - o->y) - (a->y - o->y) * (b->x - o->x);
}
static int hull2d(pt2 *p, int m, double eps, int *out) {
  qsort(p, (size_t)m, sizeof *p, cmp_pt2);
  pt2 *h = malloc(sizeof *h * (size_t)(2 * m + 1));
  if (!h) return -1;
  int k = 0;
  for (int i = 0; i < m; ++i) {
    while (k >= 2 && turn(&h[k - 2], &h[k - 1], &p[i]) <= eps) --k;
    h[k++] = p[i];
  }
  for (int i = m - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && turn(&h[k - 2], &h[k - 1], &p[i]) <= eps) --k;
    h[k++] = p[i];
  }
  int n = k - 1;
  for (int i = 0; i < n; ++i) out[i] = h[i].i;
  free(h);
  return n;
}

/* is every edge of the polygons used once in each direction (a closed
 * surface, what ODE's convex geom walks when it lists its edges) */
static int hull_closed(const unsigned *polys, int npoly_words) {
  for (int w = 0; w < npoly_words;) {
    int k = (int)polys[w];
    for (int i = 0; i < k; ++i) {
      unsigned a = polys[w + 1 + i], b = polys[w + 1 + (i + 1) % k];
      int fwd = 0, back = 0;
      for (int w2 = 0; w2 < npoly_words;) {
        int k2 = (int)polys[w2];
        for (int j = 0; j < k2; ++j) {
          unsigned c = polys[w2 + 1 + j], d = polys[w2 + 1 + (j + 1) % k2];
          fwd += c == a && d == b;
          back += c == b && d == a;
        }
        w2 += 1 + k2;
      }
      if (fwd != 1 || back != 1) return 0;
    }
    w += 1 + k;
  }
  return 1;
}

/* the box of n finite points: lo, hi, and its largest side (returned) */
static double bounds(const double *pts, int n, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; ++k) lo[k] = INFINITY, hi[k] = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = fmin(lo[k], pts[3 * i + k]);
      hi[k] = fmax(hi[k], pts[3 * i + k]);
    }
  return fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
}

static bw_status hull_build(const double *pts, int n, bw_hull *h, char *err, size_t errlen);

bw_status bw_hull_build(const double *pts, int n, bw_hull *h, char *err, size_t errlen) {
  memset(h, 0, sizeof *h);
  if (!pts || n < 4 || n > BW_HULL_MAX_POINTS)
    return bw_errorf(BW_EINPUT, err, errlen, "convex hull needs 4..%d points, got %d",
                     BW_HULL_MAX_POINTS, n);
  /* points closer than 1e-6 of the hull's size are one point: slivers of
   * faces between them are what ODE's convex geom cannot take (it asserts,
   * crashes or loops on them) */
  for (int i = 0; i < 3 * n; ++i)
    if (!isfinite(pts[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "convex hull point %d is not finite", i / 3);
  double lo[3], hi[3], scale = bounds(pts, n, lo, hi);
  if (!(scale > 0)) return bw_errorf(BW_EINPUT, err, errlen, "convex hull points coincide");
  const double weld = 1e-6 * scale;
  double *w = malloc(sizeof(double) * 3 * (size_t)n);
  if (!w) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory building a hull");
  int m = 0;
  for (int i = 0; i < n; ++i) {
    int dup = 0;
    for (int j = 0; j < m && !dup; ++j) {
      double d[3];
      bw_sub3(pts + 3 * i, w + 3 * j, d);
      dup = bw_dot3(d, d) <= weld * weld;
    }
    if (!dup) memcpy(w + 3 * m++, pts + 3 * i, sizeof(double) * 3);
  }
  bw_status st = m < 4 ? bw_errorf(BW_EINPUT, err, errlen,
                                   "convex hull points are flat (no volume)")
                       : hull_build(w, m, h, err, errlen);
  free(w);
  return st;
}

/* the hull of n >= 4 distinct, finite points (bw_hull_build checked and welded them) */
static bw_status hull_build(const double *pts, int n, bw_hull *h, char *err, size_t errlen) {
  double lo[3], hi[3], scale = bounds(pts, n, lo, hi);
  double eps = 1e-9 * scale;

  /* centre the points so that plane offsets are well conditioned */
  double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  int cap = 2 * n + 8; /* a polyhedron with n vertices has at most 2n - 4 faces */
  double *planes = malloc(sizeof(double) * 4 * (size_t)cap);
  if (!planes) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory building a hull");
  int np = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        double a[3], b[3], nn[3];
        bw_sub3(pts + 3 * j, pts + 3 * i, a);
        bw_sub3(pts + 3 * k, pts + 3 * i, b);
        bw_cross3(a, b, nn);
        double len = sqrt(bw_dot3(nn, nn));
        if (len <= 1e-12 * scale * scale) continue;
        for (int q = 0; q < 3; ++q) nn[q] /= len;
        double pi[3];
        bw_sub3(pts + 3 * i, c, pi);
        double d = bw_dot3(nn, pi);
        int above = 0, below = 0;
        for (int m = 0; m < n && !(above && below); ++m) {
          double pm[3];
          bw_sub3(pts + 3 * m, c, pm);
          double s = bw_dot3(nn, pm) - d;
          if (s > eps) above = 1;
          if (s < -eps) below = 1;
        }
        if (above && below) continue;
        if (above) { /* all points below -n: the outward normal is -n */
          for (int q = 0; q < 3; ++q) nn[q] = -nn[q];
          d = -d;
        }
        int dup = 0;
        for (int p = 0; p < np && !dup; ++p)
          if (bw_dot3(planes + 4 * p, nn) > 1 - 1e-9 && fabs(planes[4 * p + 3] - d) <= eps) dup = 1;
        if (dup) continue;
        if (np == cap) {
          free(planes);
          return bw_errorf(BW_EINTERNAL, err, errlen, "convex hull: too many faces");
        }
        memcpy(planes + 4 * np, nn, sizeof nn);
        planes[4 * np + 3] = d;
        ++np;
      }
  if (np < 4) {
    free(planes);
    return bw_errorf(BW_EINPUT, err, errlen, "convex hull points are flat (no volume)");
  }

  /* each face: its points in counter-clockwise order seen from outside */
  int *face = malloc(sizeof(int) * (size_t)n * 2);
  pt2 *p2 = malloc(sizeof *p2 * (size_t)n);
  unsigned *polys = malloc(sizeof(unsigned) * (size_t)(np * (n + 1)));
  int *tris = malloc(sizeof(int) * 3 * (size_t)np * (size_t)n);
  if (!face || !p2 || !polys || !tris) {
    free(face), free(p2), free(polys), free(tris), free(planes);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory building a hull");
  }
  int npoly = 0, ntri = 0;
  for (int p = 0; p < np; ++p) {
    const double *nn = planes + 4 * p;
    double u[3], v[3], t[3] = {1, 0, 0};
    if (fabs(nn[0]) > 0.6) t[0] = 0, t[1] = 1;
    bw_cross3(nn, t, u);
    double lu = sqrt(bw_dot3(u, u));
    for (int q = 0; q < 3; ++q) u[q] /= lu;
    bw_cross3(nn, u, v); /* (u, v, n) right-handed: CCW in (u, v) is CCW from outside */
    int m = 0;
    for (int i = 0; i < n; ++i) {
      double pm[3];
      bw_sub3(pts + 3 * i, c, pm);
      if (fabs(bw_dot3(nn, pm) - nn[3]) <= eps) {
        p2[m].x = bw_dot3(u, pm);
        p2[m].y = bw_dot3(v, pm);
        p2[m].i = i;
        ++m;
      }
    }
    int k = hull2d(p2, m, eps * scale, face);
    if (k < 3) {
      /* a plane without a face of its own: a sliver the 2D hull dropped */
      free(face), free(p2), free(polys), free(tris), free(planes);
      return bw_errorf(BW_EINPUT, err, errlen,
                       "convex hull is degenerate (a face thinner than %g m)", eps);
    }
    polys[npoly++] = (unsigned)k;
    for (int i = 0; i < k; ++i) polys[npoly++] = (unsigned)face[i];
    for (int i = 1; i + 1 < k; ++i) {
      tris[3 * ntri] = face[0];
      tris[3 * ntri + 1] = face[i];
      tris[3 * ntri + 2] = face[i + 1];
      ++ntri;
    }
  }
  free(face);
  free(p2);
  if (!hull_closed(polys, npoly)) {
    free(polys), free(tris), free(planes);
    return bw_errorf(BW_EINPUT, err, errlen,
                     "convex hull is degenerate (its faces do not close: nearly coplanar points)");
  }

  /* ODE's planes are in the shape frame: undo the centring */
  for (int p = 0; p < np; ++p) planes[4 * p + 3] += bw_dot3(planes + 4 * p, c);
  h->pts = malloc(sizeof(double) * 3 * (size_t)n);
  if (!h->pts) {
    free(polys), free(tris), free(planes);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory building a hull");
  }
  memcpy(h->pts, pts, sizeof(double) * 3 * (size_t)n);
  h->npts = n;
  h->planes = planes;
  h->nplanes = np;
  h->polys = polys;
  h->tris = tris;
  h->ntri = ntri;
  return BW_OK;
}
