/* robot/geometry.c — parametric robot surface: structured meshes of the shell
 * and bevel tip, analytic measures, and mass properties by surface integrals. */
#include "geometry.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


bw_robot_geometry_def bw_robot_geometry_default(void) {
  bw_robot_geometry_def d;
  d.radius_m = 0.016;
  d.length_m = 0.2;
  d.bevel_angle_rad = 30.0 * BW_PI / 180.0;
  d.tip_collar_m = 0.01;
  d.mesh_edge_m = 0.002;
  d.fin_length_m = 0.0;
  d.fin_width_m = 0.0;
  d.fin_thickness_m = 0.002;
  return d;
}

/* 2 R / tan a, exactly 0 for a flat front (tan(pi/2) is finite in floating point) */
static double bevel_len(const bw_robot_geometry_def *d) {
  if (d->bevel_angle_rad >= 0.5 * BW_PI) return 0.0;
  return 2.0 * d->radius_m / tan(d->bevel_angle_rad);
}

bw_robot_dims bw_robot_geometry_dims(const bw_robot_geometry_def *d) {
  bw_robot_dims r;
  r.bevel_len_m = bevel_len(d);
  r.tip_len_m = d->tip_collar_m + r.bevel_len_m;
  r.shell_len_m = d->length_m - r.tip_len_m;
  r.heel_x_m = r.shell_len_m + d->tip_collar_m;
  return r;
}

bw_status bw_robot_geometry_check(const bw_robot_geometry_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "robot geometry: no def");
#define POSITIVE(f)                                                                    \
  if (!(d->f > 0) || !isfinite(d->f))                                                  \
    return bw_errorf(BW_EINPUT, err, errlen, "robot geometry: " #f " = %g: must be > 0", \
                     d->f);
  POSITIVE(radius_m)
  POSITIVE(length_m)
  POSITIVE(tip_collar_m)
  POSITIVE(mesh_edge_m)
#undef POSITIVE
  if (!(d->bevel_angle_rad > 0 && d->bevel_angle_rad <= 0.5 * BW_PI))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot geometry: bevel_angle_rad = %g: must be in (0, pi/2]",
                     d->bevel_angle_rad);
  bw_robot_dims dm = bw_robot_geometry_dims(d);
  if (!(dm.shell_len_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot geometry: tip (collar %g m + bevel %g m) is not shorter than "
                     "length_m = %g",
                     d->tip_collar_m, dm.bevel_len_m, d->length_m);
  if (!(d->fin_length_m >= 0) || !isfinite(d->fin_length_m))
    return bw_errorf(BW_EINPUT, err, errlen, "robot geometry: fin_length_m = %g: must be >= 0",
                     d->fin_length_m);
  if (!(d->fin_width_m >= 0) || !isfinite(d->fin_width_m))
    return bw_errorf(BW_EINPUT, err, errlen, "robot geometry: fin_width_m = %g: must be >= 0",
                     d->fin_width_m);
  if (d->fin_length_m > 0 && (!(d->fin_thickness_m > 0) || !isfinite(d->fin_thickness_m)))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot geometry: fin_thickness_m = %g: must be > 0 with a fin",
                     d->fin_thickness_m);
  /* a fin the collision hull and the mesh can resolve: thinner or narrower
   * than a thousandth of the radius it is a sliver (the engine's convex
   * hull of the tip cannot take one) */
  if (d->fin_length_m > 0) {
    const double min = 1e-3 * d->radius_m;
    if (d->fin_length_m < min)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "robot geometry: fin_length_m = %g: a fin at least %g m long "
                       "(radius_m / 1000), or 0 for none",
                       d->fin_length_m, min);
    if (d->fin_width_m > 0 && d->fin_width_m < min)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "robot geometry: fin_width_m = %g: at least %g m (radius_m / 1000), or 0 "
                       "for the shell's diameter",
                       d->fin_width_m, min);
    if (d->fin_thickness_m < min)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "robot geometry: fin_thickness_m = %g: at least %g m (radius_m / 1000)",
                       d->fin_thickness_m, min);
  }
  if (d->mesh_edge_m > d->radius_m)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot geometry: mesh_edge_m = %g: must be <= radius_m = %g",
                     d->mesh_edge_m, d->radius_m);
  return BW_OK;
}

void bw_robot_geometry_analytic(const bw_robot_geometry_def *d, bw_robot_part part,
                                double *volume_m3, double *area_m2) {
  bw_robot_dims dm = bw_robot_geometry_dims(d);
  double R = d->radius_m, V, A;
  if (part == BW_ROBOT_PART_SHELL) {
    V = BW_PI * R * R * dm.shell_len_m;
    A = 2.0 * BW_PI * R * dm.shell_len_m + 2.0 * BW_PI * R * R;
  } else if (part == BW_ROBOT_PART_FIN) {
    double l = d->fin_length_m, w = d->fin_width_m > 0 ? d->fin_width_m : 2.0 * R,
           t = d->fin_thickness_m;
    V = l > 0 ? l * w * t : 0.0;
    A = l > 0 ? 2.0 * (l * w + l * t + w * t) : 0.0;
  } else {
    double c = d->tip_collar_m, Lb = dm.bevel_len_m;
    V = BW_PI * R * R * (c + 0.5 * Lb);
    /* rear disk + collar + the cut side (half of 2 pi R Lb) + the elliptic face */
    A = BW_PI * R * R + 2.0 * BW_PI * R * c + BW_PI * R * Lb +
        BW_PI * R * R / sin(d->bevel_angle_rad);
  }
  if (volume_m3) *volume_m3 = V;
  if (area_m2) *area_m2 = A;
}

/* ---- mesh building ---- */

typedef struct {
  bw_robot_surface *s;
  int cap_v, cap_t; /* allocated vertices, triangles */
  int fail;
} builder;

static int add_vert(builder *b, double x, double y, double z) {
  if (b->fail) return 0;
  if (b->s->nvert == b->cap_v) {
    int n = b->cap_v ? 2 * b->cap_v : 256;
    double *p = realloc(b->s->vert, (size_t)n * 3 * sizeof *p);
    if (!p) {
      b->fail = 1;
      return 0;
    }
    b->s->vert = p;
    b->cap_v = n;
  }
  double *v = b->s->vert + 3 * b->s->nvert;
  v[0] = x;
  v[1] = y;
  v[2] = z;
  return b->s->nvert++;
}

/* add a triangle, ordered so its normal points along the outward hint: the
 * hint is exact per surface (axis for caps, radial for the side, the bevel
 * normal), so orientation never depends on the index order of the stitching */
static void add_tri(builder *b, int i, int j, int k, const double hint[3]) {
  if (b->fail) return;
  const double *p = b->s->vert + 3 * i, *q = b->s->vert + 3 * j, *r = b->s->vert + 3 * k;
  double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]};
  if (n[0] * hint[0] + n[1] * hint[1] + n[2] * hint[2] < 0) {
    int t = j;
    j = k;
    k = t;
  }
  if (b->s->ntri == b->cap_t) {
    int m = b->cap_t ? 2 * b->cap_t : 512;
    int *t = realloc(b->s->tri, (size_t)m * 3 * sizeof *t);
    if (!t) {
      b->fail = 1;
      return;
    }
    b->s->tri = t;
    b->cap_t = m;
  }
  int *t = b->s->tri + 3 * b->s->ntri++;
  t[0] = i;
  t[1] = j;
  t[2] = k;
}

/* a planar disk face: (u, v) in the unit disk maps to body point
 * (x0 + slope (u + 1), R u, R v); slope = 0 is a cap, slope = Lb/2 the bevel */
typedef struct {
  double x0, slope, R;
  double normal[3]; /* outward */
} disk_map;

static int disk_vert(builder *b, const disk_map *m, double u, double v) {
  return add_vert(b, m->x0 + m->slope * (u + 1.0), m->R * u, m->R * v);
}

static double dist2(const builder *b, int i, int j) {
  const double *p = b->s->vert + 3 * i, *q = b->s->vert + 3 * j;
  return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
         (p[2] - q[2]) * (p[2] - q[2]);
}

/* Stitch two closed rings that both start at angle 0 (inner na vertices, outer
 * nb): march around, each step closing a triangle on the ring whose new
 * diagonal is shorter (the classic shortest-diagonal rule keeps triangles
 * well shaped where the two counts differ). */
static void stitch(builder *b, const int *in, int na, const int *out, int nb,
                   const double hint[3]) {
  int i = 0, j = 0;
  while (i < na || j < nb) {
    int adv_in;
    if (i >= na)
      adv_in = 0;
    else if (j >= nb)
      adv_in = 1;
    else
      adv_in = dist2(b, in[(i + 1) % na], out[j]) <= dist2(b, in[i], out[(j + 1) % nb]);
    if (adv_in) {
      add_tri(b, in[i], in[(i + 1) % na], out[j % nb], hint);
      ++i;
    } else {
      add_tri(b, in[i % na], out[(j + 1) % nb], out[j], hint);
      ++j;
    }
  }
}

/* Mesh a disk whose boundary ring (n vertices at angles 2 pi i / n) exists,
 * with nr rings of roughly proportional vertex counts and a centre vertex. */
static void mesh_disk(builder *b, const disk_map *m, const int *boundary, int n, int nr,
                      int *scratch_a, int *scratch_b) {
  int *outer = scratch_a, *inner = scratch_b;
  memcpy(outer, boundary, (size_t)n * sizeof *outer);
  int nout = n;
  for (int k = nr - 1; k >= 1; --k) {
    int nin = (int)lround((double)n * k / nr);
    if (nin < 3) nin = 3;
    double rho = (double)k / nr;
    for (int i = 0; i < nin; ++i) {
      double th = 2.0 * BW_PI * i / nin;
      inner[i] = disk_vert(b, m, rho * cos(th), rho * sin(th));
    }
    stitch(b, inner, nin, outer, nout, m->normal);
    int *t = outer;
    outer = inner;
    inner = t;
    nout = nin;
  }
  int c = disk_vert(b, m, 0.0, 0.0);
  for (int i = 0; i < nout; ++i) add_tri(b, c, outer[i], outer[(i + 1) % nout], m->normal);
}

static int round_up4(double x) {
  int n = (int)ceil(x - 1e-9);
  if (n < 8) n = 8;
  return (n + 3) / 4 * 4;
}

/* Side of a cut cylinder: column i at angle 2 pi i / n runs from x = xa to
 * x = xa + len0 + lenb (cos th + 1)/2 in m equal steps. grid gets (m+1) x n indices. */
static void mesh_side(builder *b, double R, int n, int m, double xa, double len0, double lenb,
                      int *grid) {
  for (int k = 0; k <= m; ++k)
    for (int i = 0; i < n; ++i) {
      double th = 2.0 * BW_PI * i / n, c = cos(th), s = sin(th);
      double len = len0 + lenb * 0.5 * (c + 1.0);
      grid[k * n + i] = add_vert(b, xa + len * k / m, R * c, R * s);
    }
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < n; ++i) {
      int i1 = (i + 1) % n;
      int a = grid[k * n + i], bb = grid[k * n + i1], c = grid[(k + 1) * n + i1],
          d = grid[(k + 1) * n + i];
      double th = 2.0 * BW_PI * (i + 0.5) / n;
      double hint[3] = {0.0, cos(th), sin(th)};
      /* split along the shorter diagonal: better shaped near the sharp point */
      const double *pa = b->s->vert + 3 * a, *pc = b->s->vert + 3 * c;
      const double *pb = b->s->vert + 3 * bb, *pd = b->s->vert + 3 * d;
      double dac = pow(pa[0] - pc[0], 2) + pow(pa[1] - pc[1], 2) + pow(pa[2] - pc[2], 2);
      double dbd = pow(pb[0] - pd[0], 2) + pow(pb[1] - pd[1], 2) + pow(pb[2] - pd[2], 2);
      if (dac <= dbd) {
        add_tri(b, a, bb, c, hint);
        add_tri(b, a, c, d, hint);
      } else {
        add_tri(b, a, bb, d, hint);
        add_tri(b, bb, c, d, hint);
      }
    }
}

/* ---- counting what the builders make (doubles: no overflow) ---- */

static double count_up4(double x) {
  double n = ceil(x - 1e-9);
  if (n < 8) n = 8;
  return 4.0 * ceil(n / 4.0);
}

/* inner vertices and triangles of mesh_disk with a boundary of n and nr rings */
static void count_disk(double n, double nr, double *nv, double *nt) {
  double sum = 0.0;
  if (nr <= 1e6) {
    for (double k = nr - 1; k >= 1; --k) sum += fmax(3.0, round(n * k / nr));
  } else {
    sum = 0.5 * n * (nr - 1.0); /* the same sum, its rounding negligible */
  }
  *nv += sum + 1.0;
  *nt += n + 2.0 * sum;
}

static void count_part(double R, double h, double len, double stretch, double *nv, double *nt) {
  double n = count_up4(2.0 * BW_PI * R * stretch / h);
  double m = fmax(1.0, ceil(len / h - 1e-9));
  *nv += (m + 1.0) * n;
  *nt += 2.0 * m * n;
  count_disk(n, ceil(R / h - 1e-9), nv, nt);
  count_disk(n, ceil(R * stretch / h - 1e-9), nv, nt);
}

bw_status bw_robot_mesh_size(const bw_robot_geometry_def *def, bw_robot_mesh_count *out,
                             char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  bw_status st = bw_robot_geometry_check(def, err, errlen);
  if (st != BW_OK) return st;
  bw_robot_dims dm = bw_robot_geometry_dims(def);
  double R = def->radius_m, h = def->mesh_edge_m, a = def->bevel_angle_rad;
  count_part(R, h, dm.shell_len_m, 1.0, &out->nvert[BW_ROBOT_PART_SHELL],
             &out->ntri[BW_ROBOT_PART_SHELL]);
  double stretch = dm.bevel_len_m > 0 ? 1.0 / sin(a) : 1.0;
  count_part(R, h, def->tip_collar_m + dm.bevel_len_m, stretch, &out->nvert[BW_ROBOT_PART_TIP],
             &out->ntri[BW_ROBOT_PART_TIP]);
  if (def->fin_length_m > 0) {
    double w = def->fin_width_m > 0 ? def->fin_width_m : 2.0 * R;
    double n0 = fmax(1.0, ceil(def->fin_length_m / h - 1e-9)), n1 = fmax(1.0, ceil(w / h - 1e-9)),
           n2 = fmax(1.0, ceil(def->fin_thickness_m / h - 1e-9));
    double lattice = (n0 + 1.0) * (n1 + 1.0) * (n2 + 1.0);
    out->nvert[BW_ROBOT_PART_FIN] = lattice - (n0 - 1.0) * (n1 - 1.0) * (n2 - 1.0);
    out->ntri[BW_ROBOT_PART_FIN] = 4.0 * (n0 * n1 + n1 * n2 + n2 * n0);
    out->scratch_bytes = lattice * (double)sizeof(int);
  }
  return BW_OK;
}

/* one closed part: cut cylinder from xa, rear cap at xa, front disk mapped by fm */
static bw_status build_part(bw_robot_surface *s, double R, double h, double xa, double len0,
                            double lenb, double face_stretch, const disk_map *fm) {
  memset(s, 0, sizeof *s);
  builder b = {s, 0, 0, 0};
  /* angular count from the longest 3D rim edge: R dtheta stretched on the face */
  int n = round_up4(2.0 * BW_PI * R * face_stretch / h);
  int m = (int)ceil((len0 + lenb) / h - 1e-9);
  if (m < 1) m = 1;
  int *grid = malloc((size_t)(m + 1) * n * sizeof *grid);
  int *sa = malloc((size_t)n * sizeof *sa), *sb = malloc((size_t)n * sizeof *sb);
  if (!grid || !sa || !sb) {
    free(grid);
    free(sa);
    free(sb);
    return BW_ENOMEM;
  }
  mesh_side(&b, R, n, m, xa, len0, lenb, grid);
  disk_map rear = {xa, 0.0, R, {-1.0, 0.0, 0.0}};
  int nr_rear = (int)ceil(R / h - 1e-9);
  mesh_disk(&b, &rear, grid, n, nr_rear, sa, sb);
  int nr_front = (int)ceil(R * face_stretch / h - 1e-9);
  mesh_disk(&b, fm, grid + (size_t)m * n, n, nr_front, sa, sb);
  free(grid);
  free(sa);
  free(sb);
  return b.fail ? BW_ENOMEM : BW_OK;
}

/* The fin: a box meshed on the lattice [0, nl] x [0, nw] x [0, nt] of its
 * (slope, width, thickness) axes, vertices shared through a lattice index so
 * the six faces close up. origin is the sharp point. */
static bw_status build_fin(bw_robot_surface *s, const double origin[3], const double es[3],
                           const double ew[3], const double en[3], double l, double w,
                           double t, double h) {
  memset(s, 0, sizeof *s);
  builder b = {s, 0, 0, 0};
  int n[3] = {(int)ceil(l / h - 1e-9), (int)ceil(w / h - 1e-9), (int)ceil(t / h - 1e-9)};
  for (int k = 0; k < 3; ++k)
    if (n[k] < 1) n[k] = 1;
  size_t nl = (size_t)(n[0] + 1) * (n[1] + 1) * (n[2] + 1);
  int *idx = malloc(nl * sizeof *idx);
  if (!idx) return BW_ENOMEM;
  for (size_t i = 0; i < nl; ++i) idx[i] = -1;
  const double ext[3] = {l, w, t}, lo[3] = {0.0, -0.5 * w, -t};
  const double *ax[3] = {es, ew, en};
#define LAT(i, j, k) idx[((size_t)(i) * (n[1] + 1) + (j)) * (n[2] + 1) + (k)]
  /* each face: fixed axis f at side sd (0 low, 1 high), the two others span it */
  for (int f = 0; f < 3; ++f)
    for (int sd = 0; sd < 2; ++sd) {
      int a1 = (f + 1) % 3, a2 = (f + 2) % 3;
      double hint[3];
      for (int k = 0; k < 3; ++k) hint[k] = (sd ? 1.0 : -1.0) * ax[f][k];
      int c[3];
      c[f] = sd ? n[f] : 0;
      for (int u = 0; u < n[a1]; ++u)
        for (int v = 0; v < n[a2]; ++v) {
          int q[4];
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int r = 0; r < 4; ++r) {
            c[a1] = u + du[r];
            c[a2] = v + dv[r];
            int *slot = &LAT(c[0], c[1], c[2]);
            if (*slot < 0) {
              double loc[3], p[3];
              for (int k = 0; k < 3; ++k) loc[k] = lo[k] + ext[k] * c[k] / n[k];
              for (int k = 0; k < 3; ++k)
                p[k] = origin[k] + loc[0] * es[k] + loc[1] * ew[k] + loc[2] * en[k];
              *slot = add_vert(&b, p[0], p[1], p[2]);
            }
            q[r] = *slot;
          }
          add_tri(&b, q[0], q[1], q[2], hint);
          add_tri(&b, q[0], q[2], q[3], hint);
        }
    }
#undef LAT
  free(idx);
  return b.fail ? BW_ENOMEM : BW_OK;
}

void bw_robot_mesh_free(bw_robot_mesh *mesh) {
  if (!mesh) return;
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) {
    free(mesh->part[p].vert);
    free(mesh->part[p].tri);
  }
  memset(mesh, 0, sizeof *mesh);
}

bw_status bw_robot_mesh_build(const bw_robot_geometry_def *def, bw_robot_mesh *mesh, char *err,
                              size_t errlen) {
  if (!mesh) return bw_errorf(BW_EINPUT, err, errlen, "robot mesh: no output");
  memset(mesh, 0, sizeof *mesh);
  /* the counts first: indices are ints, and a mesh past them (or past
   * memory) is refused before anything is allocated */
  bw_robot_mesh_count cnt;
  bw_status st = bw_robot_mesh_size(def, &cnt, err, errlen);
  if (st != BW_OK) return st;
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p)
    if (3.0 * cnt.ntri[p] > 0.5 * INT_MAX || 3.0 * cnt.nvert[p] > 0.5 * INT_MAX ||
        cnt.scratch_bytes > 0.5 * INT_MAX * (double)sizeof(int))
      return bw_errorf(BW_ENOMEM, err, errlen,
                       "robot mesh: %.3g triangles at mesh_edge_m = %g m: more than a mesh "
                       "can index",
                       cnt.ntri[p], def->mesh_edge_m);
  bw_robot_dims dm = bw_robot_geometry_dims(def);
  double R = def->radius_m, h = def->mesh_edge_m, a = def->bevel_angle_rad;

  disk_map front = {dm.shell_len_m, 0.0, R, {1.0, 0.0, 0.0}};
  st = build_part(&mesh->part[BW_ROBOT_PART_SHELL], R, h, 0.0, dm.shell_len_m, 0.0, 1.0,
                  &front);
  if (st == BW_OK) {
    /* the face is the disk lifted onto the bevel plane x = heel + Lb (y/R + 1)/2;
     * lengths across it stretch by 1/sin(a) */
    disk_map bevel = {dm.heel_x_m, 0.5 * dm.bevel_len_m, R, {sin(a), -cos(a), 0.0}};
    double stretch = dm.bevel_len_m > 0 ? 1.0 / sin(a) : 1.0;
    st = build_part(&mesh->part[BW_ROBOT_PART_TIP], R, h, dm.shell_len_m, def->tip_collar_m,
                    dm.bevel_len_m, stretch, &bevel);
  }
  if (st == BW_OK && def->fin_length_m > 0) {
    /* slope direction (heel -> sharp point), width along z, face normal */
    const double es[3] = {cos(a), sin(a), 0.0}, ew[3] = {0.0, 0.0, 1.0},
                 en[3] = {sin(a), -cos(a), 0.0}, tip[3] = {def->length_m, R, 0.0};
    double w = def->fin_width_m > 0 ? def->fin_width_m : 2.0 * R;
    st = build_fin(&mesh->part[BW_ROBOT_PART_FIN], tip, es, ew, en, def->fin_length_m, w,
                   def->fin_thickness_m, h);
  }
  if (st != BW_OK) {
    bw_robot_mesh_free(mesh);
    return bw_errorf(st, err, errlen, "robot mesh: out of memory at edge %g m", h);
  }
  return BW_OK;
}

void bw_robot_surface_measure(const bw_robot_surface *s, double *volume_m3, double *area_m2) {
  double V = 0.0, A = 0.0;
  for (int t = 0; t < s->ntri; ++t) {
    const double *p = s->vert + 3 * s->tri[3 * t], *q = s->vert + 3 * s->tri[3 * t + 1],
                 *r = s->vert + 3 * s->tri[3 * t + 2];
    double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    A += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    V += (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / 6.0;
  }
  if (volume_m3) *volume_m3 = V;
  if (area_m2) *area_m2 = A;
}

/* ---- mass properties ---- */

/* inertia about the centre of mass from mass m, first moment f = m c and second
 * moment S = integral of p p^T dm about the body origin */
static void finish_mass(double m, const double f[3], const double S[9], bw_robot_mass *o) {
  double c[3] = {f[0] / m, f[1] / m, f[2] / m};
  double Sc[9];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) Sc[3 * r + k] = S[3 * r + k] - m * c[r] * c[k];
  double tr = Sc[0] + Sc[4] + Sc[8];
  o->mass_kg = m;
  for (int r = 0; r < 3; ++r) {
    o->com_m[r] = c[r];
    for (int k = 0; k < 3; ++k) o->inertia[3 * r + k] = (r == k ? tr : 0.0) - Sc[3 * r + k];
  }
}

/* Eberly's subexpressions for the polyhedral integrals */
static void subexpr(double w0, double w1, double w2, double *f1, double *f2, double *f3,
                    double *g0, double *g1, double *g2) {
  double t0 = w0 + w1, t1 = w0 * w0, t2 = t1 + w1 * t0;
  *f1 = t0 + w2;
  *f2 = t2 + w2 * *f1;
  *f3 = w0 * t1 + w1 * t2 + w2 * *f2;
  *g0 = *f2 + w0 * (*f1 + w0);
  *g1 = *f2 + w1 * (*f1 + w1);
  *g2 = *f2 + w2 * (*f1 + w2);
}

bw_status bw_robot_surface_mass(const bw_robot_surface *s, double mass_kg,
                                bw_robot_mass_model model, bw_robot_mass *out, char *err,
                                size_t errlen) {
  if (!s || !out || s->ntri <= 0)
    return bw_errorf(BW_EINPUT, err, errlen, "mass properties: no mesh");
  if (!(mass_kg > 0) || !isfinite(mass_kg))
    return bw_errorf(BW_EINPUT, err, errlen, "mass properties: mass %g kg: must be > 0",
                     mass_kg);
  double m0 = 0.0, f[3] = {0, 0, 0}, S[9] = {0};
  if (model == BW_ROBOT_MASS_SOLID) {
    /* integrals of 1, x, y, z, x^2, y^2, z^2, xy, yz, zx over the volume */
    double I[10] = {0};
    for (int t = 0; t < s->ntri; ++t) {
      const double *p0 = s->vert + 3 * s->tri[3 * t], *p1 = s->vert + 3 * s->tri[3 * t + 1],
                   *p2 = s->vert + 3 * s->tri[3 * t + 2];
      double a1 = p1[0] - p0[0], b1 = p1[1] - p0[1], c1 = p1[2] - p0[2];
      double a2 = p2[0] - p0[0], b2 = p2[1] - p0[1], c2 = p2[2] - p0[2];
      double d0 = b1 * c2 - b2 * c1, d1 = a2 * c1 - a1 * c2, d2 = a1 * b2 - a2 * b1;
      double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z,
          g1z, g2z;
      subexpr(p0[0], p1[0], p2[0], &f1x, &f2x, &f3x, &g0x, &g1x, &g2x);
      subexpr(p0[1], p1[1], p2[1], &f1y, &f2y, &f3y, &g0y, &g1y, &g2y);
      subexpr(p0[2], p1[2], p2[2], &f1z, &f2z, &f3z, &g0z, &g1z, &g2z);
      I[0] += d0 * f1x;
      I[1] += d0 * f2x;
      I[2] += d1 * f2y;
      I[3] += d2 * f2z;
      I[4] += d0 * f3x;
      I[5] += d1 * f3y;
      I[6] += d2 * f3z;
      I[7] += d0 * (p0[1] * g0x + p1[1] * g1x + p2[1] * g2x);
      I[8] += d1 * (p0[2] * g0y + p1[2] * g1y + p2[2] * g2y);
      I[9] += d2 * (p0[0] * g0z + p1[0] * g1z + p2[0] * g2z);
    }
    const double mult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                             1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
    for (int i = 0; i < 10; ++i) I[i] *= mult[i];
    if (!(I[0] > 0))
      return bw_errorf(BW_EMESH, err, errlen,
                       "mass properties: mesh volume %g m^3: not closed or inward normals", I[0]);
    m0 = I[0];
    f[0] = I[1];
    f[1] = I[2];
    f[2] = I[3];
    S[0] = I[4];
    S[4] = I[5];
    S[8] = I[6];
    S[1] = S[3] = I[7];
    S[5] = S[7] = I[8];
    S[2] = S[6] = I[9];
  } else {
    /* flat triangle: integral of p p^T dA = A/12 (sum p_i p_i^T + s s^T), s = sum p_i */
    for (int t = 0; t < s->ntri; ++t) {
      const double *p[3] = {s->vert + 3 * s->tri[3 * t], s->vert + 3 * s->tri[3 * t + 1],
                            s->vert + 3 * s->tri[3 * t + 2]};
      double e1[3], e2[3], sm[3];
      for (int k = 0; k < 3; ++k) {
        e1[k] = p[1][k] - p[0][k];
        e2[k] = p[2][k] - p[0][k];
        sm[k] = p[0][k] + p[1][k] + p[2][k];
      }
      double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
      double A = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      m0 += A;
      for (int r = 0; r < 3; ++r) {
        f[r] += A * sm[r] / 3.0;
        for (int k = 0; k < 3; ++k) {
          double q = sm[r] * sm[k];
          for (int v = 0; v < 3; ++v) q += p[v][r] * p[v][k];
          S[3 * r + k] += A / 12.0 * q;
        }
      }
    }
    if (!(m0 > 0))
      return bw_errorf(BW_EMESH, err, errlen, "mass properties: mesh has no area");
  }
  double rho = mass_kg / m0; /* kg/m^3 or kg/m^2 */
  for (int k = 0; k < 3; ++k) f[k] *= rho;
  for (int k = 0; k < 9; ++k) S[k] *= rho;
  finish_mass(mass_kg, f, S, out);
  return BW_OK;
}

void bw_robot_mass_combine(const bw_robot_mass *a, const bw_robot_mass *b, bw_robot_mass *out) {
  double m = a->mass_kg + b->mass_kg, c[3], I[9];
  for (int k = 0; k < 3; ++k) c[k] = (a->mass_kg * a->com_m[k] + b->mass_kg * b->com_m[k]) / m;
  for (int k = 0; k < 9; ++k) I[k] = a->inertia[k] + b->inertia[k];
  const bw_robot_mass *parts[2] = {a, b};
  for (int p = 0; p < 2; ++p) {
    double d[3], mi = parts[p]->mass_kg;
    for (int k = 0; k < 3; ++k) d[k] = parts[p]->com_m[k] - c[k];
    double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) I[3 * r + k] += mi * ((r == k ? dd : 0.0) - d[r] * d[k]);
  }
  out->mass_kg = m;
  memcpy(out->com_m, c, sizeof c);
  memcpy(out->inertia, I, sizeof I);
}

void bw_robot_mass_cylinder(double mass_kg, double radius_m, double length_m,
                            double centre_x_m, bw_robot_mass *out) {
  memset(out, 0, sizeof *out);
  out->mass_kg = mass_kg;
  out->com_m[0] = centre_x_m;
  out->inertia[0] = 0.5 * mass_kg * radius_m * radius_m;
  out->inertia[4] = out->inertia[8] =
      mass_kg * (3.0 * radius_m * radius_m + length_m * length_m) / 12.0;
}

bw_status bw_robot_mass_properties(const bw_robot_mesh *mesh, double shell_mass_kg,
                                   bw_robot_mass_model model, bw_robot_mass *shell_body,
                                   bw_robot_mass *shell_part, bw_robot_mass *tip_part,
                                   char *err, size_t errlen) {
  if (!mesh) return bw_errorf(BW_EINPUT, err, errlen, "mass properties: no mesh");
  if (!(shell_mass_kg > 0) || !isfinite(shell_mass_kg))
    return bw_errorf(BW_EINPUT, err, errlen, "mass properties: shell mass %g kg: must be > 0",
                     shell_mass_kg);
  double w[BW_ROBOT_PART_COUNT], wsum = 0.0;
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) {
    w[p] = 0.0;
    if (mesh->part[p].ntri == 0 && p == BW_ROBOT_PART_FIN) continue;
    double V, A;
    bw_robot_surface_measure(&mesh->part[p], &V, &A);
    w[p] = model == BW_ROBOT_MASS_SOLID ? V : A;
    if (!(w[p] > 0))
      return bw_errorf(BW_EMESH, err, errlen, "mass properties: part %d has %s %g", p,
                       model == BW_ROBOT_MASS_SOLID ? "volume" : "area", w[p]);
    wsum += w[p];
  }
  bw_robot_mass mp[BW_ROBOT_PART_COUNT];
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) {
    if (w[p] == 0.0) continue;
    bw_status st = bw_robot_surface_mass(&mesh->part[p], shell_mass_kg * w[p] / wsum, model,
                                         &mp[p], err, errlen);
    if (st != BW_OK) return st;
  }
  bw_robot_mass rot = mp[BW_ROBOT_PART_TIP];
  if (w[BW_ROBOT_PART_FIN] > 0) bw_robot_mass_combine(&rot, &mp[BW_ROBOT_PART_FIN], &rot);
  if (shell_part) *shell_part = mp[BW_ROBOT_PART_SHELL];
  if (tip_part) *tip_part = rot;
  if (shell_body) bw_robot_mass_combine(&mp[BW_ROBOT_PART_SHELL], &rot, shell_body);
  return BW_OK;
}
