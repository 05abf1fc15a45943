/* media/mesh.c — triangle surface meshes as structure of arrays, and the
 * watertightness / orientation check */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "media_internal.h"

void bw_mesh_free(bw_mesh *m) {
  if (!m) return;
  free(m->vert);
  free(m->tri);
  free(m->cx); /* one block holds every facet array */
  memset(m, 0, sizeof *m);
}

bw_status bw_mesh_from_triangles(const double *vert, int nvert, const int *tri, int ntri,
                                 bw_mesh *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  if (!vert || !tri || nvert < 3 || ntri < 1)
    return bw_errorf(BW_EMESH, err, errlen, "mesh: needs at least 3 vertices and 1 triangle (got %d, %d)",
                     nvert, ntri);
  for (int i = 0; i < 3 * nvert; ++i)
    if (!isfinite(vert[i]))
      return bw_errorf(BW_EMESH, err, errlen, "mesh: vertex %d has a non-finite coordinate (%g)",
                       i / 3, vert[i]);
  for (int t = 0; t < ntri; ++t)
    for (int j = 0; j < 3; ++j)
      if (tri[3 * t + j] < 0 || tri[3 * t + j] >= nvert)
        return bw_errorf(BW_EMESH, err, errlen,
                         "mesh: triangle %d refers to vertex %d (mesh has %d vertices)", t,
                         tri[3 * t + j], nvert);
  int npad = (ntri + BW_MESH_BLOCK - 1) / BW_MESH_BLOCK * BW_MESH_BLOCK;
  out->vert = malloc(sizeof(double) * 3 * (size_t)nvert);
  out->tri = malloc(sizeof(int) * 3 * (size_t)ntri);
  out->cx = calloc(31 * (size_t)npad, sizeof(double));
  if (!out->vert || !out->tri || !out->cx) {
    bw_mesh_free(out);
    return bw_errorf(BW_ENOMEM, err, errlen, "mesh: out of memory for %d triangles", ntri);
  }
  memcpy(out->vert, vert, sizeof(double) * 3 * (size_t)nvert);
  memcpy(out->tri, tri, sizeof(int) * 3 * (size_t)ntri);
  out->nvert = nvert;
  out->nfacet = ntri;
  out->nfacet_pad = npad;
  out->cy = out->cx + npad;
  out->cz = out->cy + npad;
  out->nx = out->cz + npad;
  out->ny = out->nx + npad;
  out->nz = out->ny + npad;
  out->area = out->nz + npad;
  out->voff = out->area + npad;
  out->extx = out->voff + 9 * (size_t)npad;
  out->exty = out->extx + npad;
  out->extz = out->exty + npad;
  out->sxx = out->extz + npad;
  out->syy = out->sxx + npad;
  out->szz = out->syy + npad;
  out->sxy = out->szz + npad;
  out->sxz = out->sxy + npad;
  out->syz = out->sxz + npad;
  out->t0x = out->syz + npad;
  out->t0y = out->t0x + npad;
  out->t0z = out->t0y + npad;
  out->t1x = out->t0z + npad;
  out->t1y = out->t1x + npad;
  out->t1z = out->t1y + npad;
  double vol = 0, cv[3] = {0, 0, 0}, atot = 0;
  for (int t = 0; t < ntri; ++t) {
    const double *a = vert + 3 * tri[3 * t], *b = vert + 3 * tri[3 * t + 1],
                 *c = vert + 3 * tri[3 * t + 2];
    double u[3], v[3], n[3];
    for (int j = 0; j < 3; ++j) {
      u[j] = b[j] - a[j];
      v[j] = c[j] - a[j];
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double emax2 = fmax(fmax(u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
                             v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
                        (c[0] - b[0]) * (c[0] - b[0]) + (c[1] - b[1]) * (c[1] - b[1]) +
                            (c[2] - b[2]) * (c[2] - b[2]));
    /* degenerate: twice the area tiny against the longest edge squared */
    if (!(len > 1e-12 * emax2)) {
      bw_mesh_free(out);
      return bw_errorf(BW_EMESH, err, errlen,
                       "mesh: triangle %d (vertices %d, %d, %d) has zero area", t, tri[3 * t],
                       tri[3 * t + 1], tri[3 * t + 2]);
    }
    double cen[3];
    for (int j = 0; j < 3; ++j) cen[j] = (a[j] + b[j] + c[j]) / 3.0;
    out->cx[t] = cen[0];
    out->cy[t] = cen[1];
    out->cz[t] = cen[2];
    out->nx[t] = n[0] / len;
    out->ny[t] = n[1] / len;
    out->nz[t] = n[2] / len;
    out->area[t] = 0.5 * len;
    const double *p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) out->voff[(size_t)(3 * k + j) * (size_t)npad + (size_t)t] = p[k][j] - cen[j];
    double ext[3] = {0, 0, 0}, s6[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      double dx = p[k][0] - cen[0], dy = p[k][1] - cen[1], dz = p[k][2] - cen[2];
      ext[0] = fmax(ext[0], fabs(dx));
      ext[1] = fmax(ext[1], fabs(dy));
      ext[2] = fmax(ext[2], fabs(dz));
      s6[0] += dx * dx;
      s6[1] += dy * dy;
      s6[2] += dz * dz;
      s6[3] += dx * dy;
      s6[4] += dx * dz;
      s6[5] += dy * dz;
    }
    /* the margin covers the rounding of depths computed from the centroid */
    out->extx[t] = ext[0] * (1.0 + 1e-9);
    out->exty[t] = ext[1] * (1.0 + 1e-9);
    out->extz[t] = ext[2] * (1.0 + 1e-9);
    out->sxx[t] = s6[0];
    out->syy[t] = s6[1];
    out->szz[t] = s6[2];
    out->sxy[t] = s6[3];
    out->sxz[t] = s6[4];
    out->syz[t] = s6[5];
    atot += 0.5 * len;
    /* signed tetrahedron (origin, a, b, c): volume and centroid */
    double tv = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    vol += tv;
    for (int j = 0; j < 3; ++j) cv[j] += tv * (a[j] + b[j] + c[j]) / 4.0;
  }
  out->area_m2 = atot;
  out->volume_m3 = vol;
  for (int j = 0; j < 3; ++j) out->centre_m[j] = vol != 0 ? cv[j] / vol : 0.0;
  bw_mesh_set_precision(out, 0x1p-52);
  return BW_OK;
}

void bw_mesh_set_precision(bw_mesh *m, double rel) {
  m->vert_rel_eps = rel;
  for (int t = 0; t < m->nfacet; ++t) {
    const double *p[3] = {m->vert + 3 * m->tri[3 * t], m->vert + 3 * m->tri[3 * t + 1],
                          m->vert + 3 * m->tri[3 * t + 2]};
    double big = 0.0;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) big = fmax(big, fabs(p[k][j]));
    /* ∇λ_k = n × (p_{k+2} - p_{k+1}) / (2 A): toward vertex k, length 1 / h_k */
    const double n[3] = {m->nx[t], m->ny[t], m->nz[t]};
    const double s = sqrt(3.0) * rel * big / (2.0 * m->area[t]);
    double g[2][3];
    for (int k = 0; k < 2; ++k) {
      const double *a = p[(k + 1) % 3], *b = p[(k + 2) % 3];
      double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      g[k][0] = s * (n[1] * d[2] - n[2] * d[1]);
      g[k][1] = s * (n[2] * d[0] - n[0] * d[2]);
      g[k][2] = s * (n[0] * d[1] - n[1] * d[0]);
    }
    m->t0x[t] = g[0][0], m->t0y[t] = g[0][1], m->t0z[t] = g[0][2];
    m->t1x[t] = g[1][0], m->t1y[t] = g[1][1], m->t1z[t] = g[1][2];
  }
}

/* directed edge (a -> b) of a facet */
typedef struct {
  int lo, hi; /* vertex indices, lo < hi */
  int dir;    /* +1 if the facet runs lo -> hi, -1 if hi -> lo */
  int facet;
} mesh_edge;

static int edge_cmp(const void *pa, const void *pb) {
  const mesh_edge *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  if (a->dir != b->dir) return a->dir < b->dir ? -1 : 1;
  return (a->facet > b->facet) - (a->facet < b->facet);
}

bw_status bw_mesh_check_closed(const bw_mesh *m, char *err, size_t errlen) {
  size_t ne = 3 * (size_t)m->nfacet;
  mesh_edge *e = malloc(sizeof *e * ne);
  if (!e) return bw_errorf(BW_ENOMEM, err, errlen, "mesh: out of memory checking edges");
  for (int t = 0; t < m->nfacet; ++t)
    for (int j = 0; j < 3; ++j) {
      int a = m->tri[3 * t + j], b = m->tri[3 * t + (j + 1) % 3];
      mesh_edge *x = &e[3 * (size_t)t + (size_t)j];
      x->lo = a < b ? a : b;
      x->hi = a < b ? b : a;
      x->dir = a < b ? 1 : -1;
      x->facet = t;
    }
  qsort(e, ne, sizeof *e, edge_cmp);
  bw_status st = BW_OK;
  for (size_t i = 0; i < ne && st == BW_OK;) {
    size_t j = i;
    while (j < ne && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
    size_t cnt = j - i;
    if (cnt == 1)
      st = bw_errorf(BW_EMESH, err, errlen,
                     "mesh is not closed: edge %d-%d of triangle %d is an open edge (used by one facet)",
                     e[i].lo, e[i].hi, e[i].facet);
    else if (cnt > 2)
      st = bw_errorf(BW_EMESH, err, errlen,
                     "mesh is not manifold: edge %d-%d is shared by %zu facets (triangles %d, %d, ...)",
                     e[i].lo, e[i].hi, cnt, e[i].facet, e[i + 1].facet);
    else if (e[i].dir == e[i + 1].dir)
      st = bw_errorf(BW_EMESH, err, errlen,
                     "mesh has flipped normals: triangles %d and %d run edge %d-%d the same way "
                     "(inconsistent orientation)",
                     e[i].facet, e[i + 1].facet, e[i].lo, e[i].hi);
    i = j;
  }
  free(e);
  if (st) return st;
  if (!(m->volume_m3 > 0))
    return bw_errorf(BW_EMESH, err, errlen,
                     "mesh has flipped normals: enclosed volume %g m^3 <= 0 (facets must be "
                     "counter-clockwise seen from outside)",
                     m->volume_m3);
  return BW_OK;
}
