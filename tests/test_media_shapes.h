/* tests/test_media_shapes.h — meshes the medium tests build for themselves */
#ifndef BW_TEST_MEDIA_SHAPES_H
#define BW_TEST_MEDIA_SHAPES_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "media.h"


/* growable vertex / triangle lists */
typedef struct {
  double *v;
  int nv;
  int *t;
  int nt;
} shape;

static inline int shape_vert(shape *s, double x, double y, double z) {
  s->v = realloc(s->v, sizeof(double) * 3 * (size_t)(s->nv + 1));
  s->v[3 * s->nv] = x;
  s->v[3 * s->nv + 1] = y;
  s->v[3 * s->nv + 2] = z;
  return s->nv++;
}

static inline void shape_tri(shape *s, int a, int b, int c) {
  s->t = realloc(s->t, sizeof(int) * 3 * (size_t)(s->nt + 1));
  s->t[3 * s->nt] = a;
  s->t[3 * s->nt + 1] = b;
  s->t[3 * s->nt + 2] = c;
  s->nt++;
}

static inline void shape_free(shape *s) {
  free(s->v);
  free(s->t);
  memset(s, 0, sizeof *s);
}

/* box with half-extents hx, hy, hz centred at the origin, outward CCW */
static inline shape shape_box(double hx, double hy, double hz) {
  shape s = {0};
  for (int i = 0; i < 8; ++i)
    shape_vert(&s, (i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  static const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    shape_tri(&s, q[f][0], q[f][1], q[f][2]);
    shape_tri(&s, q[f][0], q[f][2], q[f][3]);
  }
  return s;
}

/* cylinder of radius r along x from -len/2 to +len/2 with nseg sides and flat
 * rear cap; the front cap is the plane x = len/2 + bevel * z (bevel = 0: flat) */
static inline shape shape_cylinder(double r, double len, int nseg, double bevel) {
  shape s = {0};
  int rear = shape_vert(&s, -len / 2, 0, 0), front = shape_vert(&s, len / 2, 0, 0);
  for (int i = 0; i < nseg; ++i) {
    double th = 2 * BW_PI * i / nseg, y = r * cos(th), z = r * sin(th);
    shape_vert(&s, -len / 2, y, z);
    shape_vert(&s, len / 2 + bevel * z, y, z);
  }
  for (int i = 0; i < nseg; ++i) {
    int j = (i + 1) % nseg;
    int a = 2 + 2 * i, b = 3 + 2 * i, c = 2 + 2 * j, d = 3 + 2 * j;
    /* side: rear ring a, c and front ring b, d; outward normal radial */
    shape_tri(&s, a, c, d);
    shape_tri(&s, a, d, b);
    shape_tri(&s, rear, c, a); /* rear cap faces -x */
    shape_tri(&s, front, b, d); /* front cap faces +x */
  }
  return s;
}

/* icosphere (nsub subdivisions) with each vertex radius scaled by a factor in
 * [1 - jitter, 1 + jitter] from a fixed pseudo-random sequence: a closed polyhedron */
static inline shape shape_blob(double r, int nsub, double jitter, unsigned seed) {
  shape s = {0};
  const double t = (1 + sqrt(5.0)) / 2;
  const double iv[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                            {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                            {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int it[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int i = 0; i < 12; ++i) {
    double n = sqrt(iv[i][0] * iv[i][0] + iv[i][1] * iv[i][1] + iv[i][2] * iv[i][2]);
    shape_vert(&s, iv[i][0] / n, iv[i][1] / n, iv[i][2] / n);
  }
  for (int i = 0; i < 20; ++i) shape_tri(&s, it[i][0], it[i][1], it[i][2]);
  for (int l = 0; l < nsub; ++l) {
    shape o = s;
    shape n = {0};
    for (int i = 0; i < o.nv; ++i) shape_vert(&n, o.v[3 * i], o.v[3 * i + 1], o.v[3 * i + 2]);
    /* midpoint per edge, found by a linear search: these meshes are small */
    int *ea = NULL, *eb = NULL, *em = NULL, ne = 0;
    for (int f = 0; f < o.nt; ++f) {
      int m[3];
      for (int k = 0; k < 3; ++k) {
        int a = o.t[3 * f + k], b = o.t[3 * f + (k + 1) % 3];
        int lo = a < b ? a : b, hi = a < b ? b : a, found = -1;
        for (int e = 0; e < ne; ++e)
          if (ea[e] == lo && eb[e] == hi) found = em[e];
        if (found < 0) {
          double x = o.v[3 * a] + o.v[3 * b], y = o.v[3 * a + 1] + o.v[3 * b + 1],
                 z = o.v[3 * a + 2] + o.v[3 * b + 2], len = sqrt(x * x + y * y + z * z);
          found = shape_vert(&n, x / len, y / len, z / len);
          ea = realloc(ea, sizeof(int) * (size_t)(ne + 1));
          eb = realloc(eb, sizeof(int) * (size_t)(ne + 1));
          em = realloc(em, sizeof(int) * (size_t)(ne + 1));
          ea[ne] = lo;
          eb[ne] = hi;
          em[ne] = found;
          ++ne;
        }
        m[k] = found;
      }
      int a = o.t[3 * f], b = o.t[3 * f + 1], c = o.t[3 * f + 2];
      shape_tri(&n, a, m[0], m[2]);
      shape_tri(&n, m[0], b, m[1]);
      shape_tri(&n, m[2], m[1], c);
      shape_tri(&n, m[0], m[1], m[2]);
    }
    free(ea);
    free(eb);
    free(em);
    shape_free(&o);
    s = n;
  }
  unsigned x = seed ? seed : 1;
  for (int i = 0; i < s.nv; ++i) {
    x = x * 1664525u + 1013904223u;
    double f = r * (1 + jitter * (2.0 * (x >> 8) / (double)(1u << 24) - 1));
    for (int k = 0; k < 3; ++k) s.v[3 * i + k] *= f;
  }
  return s;
}

static inline bw_mesh shape_mesh(const shape *s) {
  bw_mesh m;
  char err[256];
  bw_status st = bw_mesh_from_triangles(s->v, s->nv, s->t, s->nt, &m, err, sizeof err);
  if (st) {
    fprintf(stderr, "shape_mesh: %s\n", err);
    abort();
  }
  return m;
}

/* world position of body point b under pose p */
static inline void pose_apply(const bw_pose *p, const double b[3], double w[3]) {
  for (int i = 0; i < 3; ++i)
    w[i] = p->rot[3 * i] * b[0] + p->rot[3 * i + 1] * b[1] + p->rot[3 * i + 2] * b[2] +
           p->pos_m[i];
}

static inline double norm3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

#endif
