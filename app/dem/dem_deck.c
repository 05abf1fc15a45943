/* app/dem/dem_deck.c — the body as one closed surface, the plan of a DEM case
 * (box, pours, steps) and the LIGGGHTS deck that runs it. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libqhull_r/qhull_ra.h>

#include "dem.h"
#include "output.h"

/* ---- one closed surface ---- */

typedef struct {
  int v[3]; /* sorted vertex ids */
  int i;    /* facet */
} tkey;

static int tkey_cmp(const void *a, const void *b) {
  const tkey *p = a, *q = b;
  for (int k = 0; k < 3; ++k)
    if (p->v[k] != q->v[k]) return p->v[k] - q->v[k];
  return p->i - q->i;
}

static void sort3(int v[3]) {
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2 - a; ++b)
      if (v[b] > v[b + 1]) {
        int t = v[b];
        v[b] = v[b + 1];
        v[b + 1] = t;
      }
}

/* faces glued face to face (the parametric robot's shell front against its
 * tip's rear face): facets with a coincident facet of opposite orientation, or
 * lying in a plane that facets of the opposite orientation also lie in */
static void mark_glued(const bw_mesh *in, char *glued) {
  const int nt = in->nfacet;
  tkey *keys = malloc(sizeof *keys * (size_t)nt);
  if (keys) {
    for (int i = 0; i < nt; ++i) {
      for (int k = 0; k < 3; ++k) keys[i].v[k] = in->tri[3 * i + k];
      sort3(keys[i].v);
      keys[i].i = i;
    }
    qsort(keys, (size_t)nt, sizeof *keys, tkey_cmp);
    for (int i = 0; i + 1 < nt; ++i)
      if (memcmp(keys[i].v, keys[i + 1].v, sizeof keys[i].v) == 0) glued[keys[i].i] = glued[keys[i + 1].i] = 1;
    free(keys);
  }
  for (int i = 0; i < nt; ++i) {
    double ni[3] = {in->nx[i], in->ny[i], in->nz[i]};
    double ci = ni[0] * in->cx[i] + ni[1] * in->cy[i] + ni[2] * in->cz[i];
    for (int j = i + 1; j < nt; ++j) {
      double nj[3] = {in->nx[j], in->ny[j], in->nz[j]};
      if (fabs(ni[0] + nj[0]) > 1e-9 || fabs(ni[1] + nj[1]) > 1e-9 || fabs(ni[2] + nj[2]) > 1e-9) continue;
      double cj = nj[0] * in->cx[j] + nj[1] * in->cy[j] + nj[2] * in->cz[j];
      if (fabs(ci + cj) < 1e-9) glued[i] = glued[j] = 1;
    }
  }
}

/* the Delaunay triangulation of a convex polygon of c points (2D, counter-
 * clockwise; points on a straight run of its boundary allowed): from each
 * base edge (a, b) the apex k of the chain between them that sees it under
 * the largest angle (no other point inside the triangle's circumcircle), then
 * the two smaller polygons. Writes ring's ids of c - 2 triangles (fewer for
 * straight runs) counter-clockwise, returns their count. */
static int fan_delaunay(const double *q, const int *ring, int c, int *tri) {
  int stack[2 * BW_DEM_MAX_PLANES + 64][2], sp = 0, k = 0;
  if (c < 3) return 0;
  stack[sp][0] = 0, stack[sp][1] = 1, ++sp; /* base edge 0 -> 1, chain 1 .. c-1, 0 */
  while (sp > 0) {
    --sp;
    const int a = stack[sp][0], b = stack[sp][1];
    /* the chain from b forward to a (indices mod c) */
    int best = -1;
    double best_cos = 2.0;
    for (int j = (b + 1) % c; j != a; j = (j + 1) % c) {
      const double ax = q[2 * a] - q[2 * j], ay = q[2 * a + 1] - q[2 * j + 1];
      const double bx = q[2 * b] - q[2 * j], by = q[2 * b + 1] - q[2 * j + 1];
      const double cr = ax * by - ay * bx; /* > 0: a, b, j counter-clockwise */
      const double la = sqrt(ax * ax + ay * ay), lb = sqrt(bx * bx + by * by);
      if (!(cr > 1e-12 * la * lb)) continue; /* on the base's line */
      const double cs = (ax * bx + ay * by) / (la * lb);
      if (cs < best_cos) best_cos = cs, best = j;
    }
    if (best < 0) continue;
    tri[3 * k] = ring[a], tri[3 * k + 1] = ring[b], tri[3 * k + 2] = ring[best];
    ++k;
    /* the two smaller polygons b .. best and best .. a, each with its chord
     * as the base edge, directed so that its chain lies to its left */
    const int room = (int)(sizeof stack / sizeof stack[0]);
    if ((b + 1) % c != best && sp < room) stack[sp][0] = best, stack[sp][1] = b, ++sp;
    if ((best + 1) % c != a && sp < room) stack[sp][0] = a, stack[sp][1] = best, ++sp;
  }
  return k;
}

bw_status bw_dem_body_mesh(const bw_mesh *in, double tol_m, bw_mesh *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  const int nv = in->nvert, nt = in->nfacet;
  char *glued = calloc((size_t)nt + 1, 1);
  double *pts = malloc(sizeof(double) * 3 * (size_t)(nv > 0 ? nv : 1));
  if (!glued || !pts) {
    free(glued), free(pts);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for the DEM body mesh");
  }
  memcpy(pts, in->vert, sizeof(double) * 3 * (size_t)nv);
  mark_glued(in, glued);
  /* the convex hull of the vertices (qhull, coplanar facets merged). Each
   * hull facet is triangulated on its own: qhull's triangulation (Qt) fans a
   * flat cap from one of its rim points, into slivers of a few hundredths of
   * a degree that LIGGGHTS' mesh check refuses */
  qhT qh_qh, *qh = &qh_qh;
  QHULL_LIB_CHECK
  qh_zero(qh, NULL);
  char opts[] = "qhull";
  int qrc = qh_new_qhull(qh, 3, nv, pts, False, opts, NULL, NULL);
  bw_status st = BW_OK;
  int nf = 0, nfv = 0, *tri = NULL, *map = NULL;
  double *vert = NULL;
  if (qrc != 0) {
    st = bw_errorf(BW_EMESH, err, errlen, "burrow dem: the body's convex hull failed (qhull error %d)", qrc);
  } else {
    facetT *facet;
    vertexT *vertex, **vertexp;
    FORALLfacets {
      ++nf;
      FOREACHvertex_(facet->vertices)++ nfv;
    }
    tri = malloc(sizeof(int) * 3 * (size_t)nfv);
    map = malloc(sizeof(int) * (size_t)nv);
    vert = malloc(sizeof(double) * 3 * (size_t)nv);
    int *ring = malloc(sizeof(int) * (size_t)(nfv > 0 ? nfv : 1));
    double *ang = malloc(sizeof(double) * (size_t)(nfv > 0 ? nfv : 1));
    if (!tri || !map || !vert || !ring || !ang)
      st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory for the DEM body mesh");
    for (int i = 0; st == BW_OK && i < nv; ++i) map[i] = -1;
    int nu = 0, k = 0;
    FORALLfacets {
      if (st != BW_OK) break;
      const double *n = facet->normal;
      int c = 0;
      double cen[3] = {0, 0, 0};
      FOREACHvertex_(facet->vertices) {
        int id = qh_pointid(qh, vertex->point);
        if (map[id] < 0) {
          memcpy(vert + 3 * nu, in->vert + 3 * id, sizeof(double) * 3);
          map[id] = nu++;
        }
        ring[c++] = map[id];
        for (int j = 0; j < 3; ++j) cen[j] += in->vert[3 * id + j];
      }
      if (c < 3) {
        st = bw_errorf(BW_EMESH, err, errlen, "burrow dem: the convex hull has a degenerate facet");
        break;
      }
      for (int j = 0; j < 3; ++j) cen[j] /= c;
      /* the facet's points in order around its centroid, counter-clockwise
       * seen from outside (along the outward normal) */
      double u[3] = {1, 0, 0};
      if (fabs(n[0]) > 0.9) u[0] = 0, u[1] = 1;
      double un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
      for (int j = 0; j < 3; ++j) u[j] -= un * n[j];
      double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      for (int j = 0; j < 3; ++j) u[j] /= ul;
      double w[3] = {n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]};
      for (int i = 0; i < c; ++i) {
        const double *x = vert + 3 * ring[i];
        double d[3] = {x[0] - cen[0], x[1] - cen[1], x[2] - cen[2]};
        ang[i] = atan2(d[0] * w[0] + d[1] * w[1] + d[2] * w[2], d[0] * u[0] + d[1] * u[1] + d[2] * u[2]);
      }
      for (int i = 1; i < c; ++i) /* insertion sort: facets are small */
        for (int j = i; j > 0 && ang[j - 1] > ang[j]; --j) {
          double ta = ang[j];
          ang[j] = ang[j - 1], ang[j - 1] = ta;
          int tr = ring[j];
          ring[j] = ring[j - 1], ring[j - 1] = tr;
        }
      /* the facet's Delaunay triangulation (its points in its plane), so the
       * long strips of a cylinder's side keep their points as vertices */
      double *q2 = malloc(sizeof(double) * 2 * (size_t)c);
      if (!q2) {
        st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory for the DEM body mesh");
        break;
      }
      for (int i = 0; i < c; ++i) {
        const double *x = vert + 3 * ring[i];
        double d[3] = {x[0] - cen[0], x[1] - cen[1], x[2] - cen[2]};
        q2[2 * i] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
        q2[2 * i + 1] = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
      }
      k += fan_delaunay(q2, ring, c, tri + 3 * k);
      free(q2);
    }
    free(ring), free(ang);
    if (st == BW_OK) {
      char msg[512];
      st = bw_mesh_from_triangles(vert, nu, tri, k, out, msg, sizeof msg);
      if (st == BW_OK) st = bw_mesh_check_closed(out, msg, sizeof msg);
      if (st != BW_OK) st = bw_errorf(BW_EMESH, err, errlen, "burrow dem: the body's convex hull: %s", msg);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  /* convex: every facet of the body that is not glued to another lies on the
   * hull (within tol_m: the twisted quads of a mesh fold by a little) */
  for (int i = 0; st == BW_OK && i < nt; ++i) {
    if (glued[i]) continue;
    double x[3] = {in->cx[i], in->cy[i], in->cz[i]}, best = -INFINITY;
    for (int j = 0; j < out->nfacet; ++j)
      best = fmax(best, out->nx[j] * (x[0] - out->cx[j]) + out->ny[j] * (x[1] - out->cy[j]) +
                            out->nz[j] * (x[2] - out->cz[j]));
    if (best < -tol_m) {
      bw_mesh_free(out);
      st = bw_errorf(BW_EINPUT, err, errlen,
                     "burrow dem: the body is not convex (facet %d lies %.3g m inside its convex hull, "
                     "more than %.3g m): "
                     "the pour deletes the beads inserted inside it through its facet planes, which "
                     "needs a convex body",
                     i, -best, tol_m);
    }
  }
  if (st != BW_OK) bw_mesh_free(out);
  free(glued), free(pts), free(tri), free(map), free(vert);
  return st;
}

/* ---- the plan ---- */

void bw_dem_pose_at(const bw_dem_case *c, double t, bw_pose *out) {
  /* R(t) = exp([ω t]) R0 (Rodrigues), origin x0 + v t */
  double w = sqrt(c->w_rad_s[0] * c->w_rad_s[0] + c->w_rad_s[1] * c->w_rad_s[1] +
                  c->w_rad_s[2] * c->w_rad_s[2]);
  double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (w > 0) {
    double a[3] = {c->w_rad_s[0] / w, c->w_rad_s[1] / w, c->w_rad_s[2] / w};
    double th = w * t, s = sin(th), k = 1 - cos(th);
    double K[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double kk = 0;
        for (int l = 0; l < 3; ++l) kk += K[3 * i + l] * K[3 * l + j];
        E[3 * i + j] += s * K[3 * i + j] + k * kk;
      }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double r = 0;
      for (int l = 0; l < 3; ++l) r += E[3 * i + l] * c->pose.rot[3 * l + j];
      out->rot[3 * i + j] = r;
    }
  for (int k = 0; k < 3; ++k) out->pos_m[k] = c->pose.pos_m[k] + c->v_m_s[k] * t;
}

static void to_world(const bw_pose *p, const double *x, double y[3]) {
  for (int i = 0; i < 3; ++i)
    y[i] = p->pos_m[i] + p->rot[3 * i] * x[0] + p->rot[3 * i + 1] * x[1] + p->rot[3 * i + 2] * x[2];
}

static void rotate(const bw_pose *p, const double *x, double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = p->rot[3 * i] * x[0] + p->rot[3 * i + 1] * x[1] + p->rot[3 * i + 2] * x[2];
}

/* the facet planes of the body at its initial pose (world), deduplicated;
 * BW_EINPUT if a vertex lies outside one of them (not convex) */
static bw_status body_planes(const bw_dem_case *c, bw_dem_plan *p, char *err, size_t errlen) {
  const bw_mesh *m = c->mesh;
  p->nplane = 0;
  for (int i = 0; i < m->nfacet; ++i) {
    double nb[3] = {m->nx[i], m->ny[i], m->nz[i]}, cb[3] = {m->cx[i], m->cy[i], m->cz[i]}, n[3], x[3];
    rotate(&c->pose, nb, n);
    to_world(&c->pose, cb, x);
    double off = n[0] * x[0] + n[1] * x[1] + n[2] * x[2];
    int dup = 0;
    for (int j = 0; j < p->nplane && !dup; ++j)
      dup = fabs(p->plane[j][0] - n[0]) < 1e-7 && fabs(p->plane[j][1] - n[1]) < 1e-7 &&
            fabs(p->plane[j][2] - n[2]) < 1e-7 && fabs(p->plane[j][3] - off) < 1e-8;
    if (dup) continue;
    if (p->nplane == BW_DEM_MAX_PLANES)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "burrow dem: the body has more than %d distinct facet planes: use a coarser mesh",
                       BW_DEM_MAX_PLANES);
    memcpy(p->plane[p->nplane], n, sizeof n);
    p->plane[p->nplane++][3] = off;
  }
  for (int v = 0; v < m->nvert; ++v) {
    double x[3];
    to_world(&c->pose, m->vert + 3 * v, x);
    for (int j = 0; j < p->nplane; ++j) {
      double d = p->plane[j][0] * x[0] + p->plane[j][1] * x[1] + p->plane[j][2] * x[2] - p->plane[j][3];
      if (d > 1e-7)
        return bw_errorf(BW_EINPUT, err, errlen,
                         "burrow dem: the body is not convex (vertex %d lies %.3g m outside a facet "
                         "plane): the pour deletes the beads inside it through its facet planes, "
                         "which needs a convex body",
                         v, d);
    }
  }
  return BW_OK;
}

/* volume of the body dilated by d (its facet planes moved out by d) inside the
 * box lo..hi: midpoint rule on a 64^3 grid over the dilated body's bounds */
static double zone_volume(const bw_dem_plan *p, const double zlo[3], const double zhi[3], double d,
                          const double lo[3], const double hi[3]) {
  double a[3], b[3], h[3];
  const int n = 64;
  for (int k = 0; k < 3; ++k) {
    a[k] = fmax(zlo[k] - d, lo[k]);
    b[k] = fmin(zhi[k] + d, hi[k]);
    if (!(b[k] > a[k])) return 0;
    h[k] = (b[k] - a[k]) / n;
  }
  long in = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        double x[3] = {a[0] + (i + 0.5) * h[0], a[1] + (j + 0.5) * h[1], a[2] + (k + 0.5) * h[2]};
        int inside = 1;
        for (int q = 0; q < p->nplane && inside; ++q)
          inside = p->plane[q][0] * x[0] + p->plane[q][1] * x[1] + p->plane[q][2] * x[2] <= p->plane[q][3] + d;
        in += inside;
      }
  return (double)in * h[0] * h[1] * h[2];
}

/* beads per kg of the size mix (mass fractions w_i, radii r_i) */
static double beads_per_kg(const bw_dem_def *def) {
  double wsum = 0, n = 0;
  for (int i = 0; i < 3; ++i) wsum += def->mass_fraction[i];
  for (int i = 0; i < 3; ++i) {
    double r = def->radius_m[i];
    n += def->mass_fraction[i] / wsum / (def->bead_density_kg_m3 * 4.0 / 3.0 * BW_PI * r * r * r);
  }
  return n;
}

bw_status bw_dem_plan_make(const bw_dem_def *def, const bw_dem_case *c, bw_dem_plan *p, char *err,
                           size_t errlen) {
  memset(p, 0, sizeof *p);
  bw_status cst = bw_dem_check(def, err, errlen);
  if (cst != BW_OK) return cst;
  const double *r = def->radius_m;
  p->rmax_m = fmax(r[0], fmax(r[1], r[2]));
  p->rmin_m = fmin(r[0], fmin(r[1], r[2]));
  p->speed_m_s = sqrt(c->v_m_s[0] * c->v_m_s[0] + c->v_m_s[1] * c->v_m_s[1] + c->v_m_s[2] * c->v_m_s[2]);
  if (!(p->speed_m_s > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "burrow dem: --velocity 0,0,0: the body must move (the drag runs dem.travel_m "
                     "at this velocity)");
  const double dt = def->dt_s;
  p->drag_s = def->travel_m / p->speed_m_s;
  p->sample_steps = lround(def->sample_m / p->speed_m_s / dt);
  if (p->sample_steps < 1) p->sample_steps = 1;
  double steps = ceil(p->drag_s / dt / (double)p->sample_steps - 1e-9) * (double)p->sample_steps;
  double settle = ceil(def->settle_s / dt - 1e-9);
  if (steps > 2e9 || settle > 2e9)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.dt_s = %g: the drag or settling would take more than 2e9 steps", dt);
  if (steps / (double)p->sample_steps > 1e6)
    return bw_errorf(BW_EINPUT, err, errlen, "dem.sample_m = %g: more than 1e6 samples over dem.travel_m",
                     def->sample_m);
  p->drag_steps = (long)steps;
  p->settle_steps = (long)settle;
  p->thermo_steps = 500;
  p->snapshot_steps = def->snapshots > 0 ? (p->drag_steps + def->snapshots - 1) / def->snapshots : 0;

  /* the body's bounds over its travel (33 poses; rotation is slow over a drag) */
  for (int k = 0; k < 3; ++k) p->body_lo_m[k] = INFINITY, p->body_hi_m[k] = -INFINITY;
  double zb0 = INFINITY;
  for (int j = 0; j <= 32; ++j) {
    bw_pose q;
    bw_dem_pose_at(c, p->drag_s * j / 32.0, &q);
    for (int v = 0; v < c->mesh->nvert; ++v) {
      double x[3];
      to_world(&q, c->mesh->vert + 3 * v, x);
      for (int k = 0; k < 3; ++k) p->body_lo_m[k] = fmin(p->body_lo_m[k], x[k]), p->body_hi_m[k] = fmax(p->body_hi_m[k], x[k]);
      if (j == 0) zb0 = fmin(zb0, x[2]);
    }
  }
  const double cl = def->wall_clearance_m;
  p->surface_z_m = def->surface_z_m;
  if (p->body_hi_m[2] > p->surface_z_m - 2 * p->rmax_m)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "burrow dem: --position: the body reaches %.4g m, less than one bead diameter "
                     "(%.4g m) below the surface at medium.surface_z_m = %g over its travel: the DEM "
                     "reference is for buried bodies",
                     p->body_hi_m[2], 2 * p->rmax_m, p->surface_z_m);
  for (int k = 0; k < 2; ++k) p->lo_m[k] = p->body_lo_m[k] - cl, p->hi_m[k] = p->body_hi_m[k] + cl;
  p->lo_m[2] = p->body_lo_m[2] - cl;
  p->wall_gap_m[0] = p->wall_gap_m[1] = p->wall_gap_m[2] = p->wall_gap_m[3] = p->wall_gap_m[4] = cl;
  p->wall_gap_m[5] = p->surface_z_m - p->body_hi_m[2];
  p->body_volume_m3 = c->mesh->volume_m3;
  if (p->nplane == 0) {
    bw_status st = body_planes(c, p, err, errlen);
    if (st != BW_OK) return st;
  }

  /* two pours: up to the body's lowest point, then around and over it, each
   * inserted at dem.insert_fraction in a block shrunk by rmax from the walls */
  const double rho = def->bead_density_kg_m3, phi = def->packing, phin = def->insert_fraction;
  double Lx = p->hi_m[0] - p->lo_m[0], Ly = p->hi_m[1] - p->lo_m[1];
  double A = Lx * Ly, Ain = (Lx - 2 * p->rmax_m) * (Ly - 2 * p->rmax_m);
  /* the bed below the body's lowest point, and the rest up to the surface */
  double keep1 = rho * phi * A * (zb0 - p->lo_m[2]);
  double keep2 = rho * phi * (A * (p->surface_z_m - zb0) - p->body_volume_m3);
  /* each region is filled at phin, then the beads within rmax of the body are
   * deleted: insert that much more, in a region tall enough for it */
  double blo[3], bhi[3];
  for (int k = 0; k < 3; ++k) blo[k] = INFINITY, bhi[k] = -INFINITY;
  for (int v = 0; v < c->mesh->nvert; ++v) {
    double x[3];
    to_world(&c->pose, c->mesh->vert + 3 * v, x);
    for (int k = 0; k < 3; ++k) blo[k] = fmin(blo[k], x[k]), bhi[k] = fmax(bhi[k], x[k]);
  }
  double ilo[3] = {p->lo_m[0] + p->rmax_m, p->lo_m[1] + p->rmax_m, 0};
  double ihi[3] = {p->hi_m[0] - p->rmax_m, p->hi_m[1] - p->rmax_m, 0};
  p->pour1_bot_m = p->lo_m[2] + p->rmax_m;
  p->pour2_bot_m = zb0 + p->rmax_m;
  p->pour1_kg = keep1, p->pour2_kg = keep2;
  for (int it = 0; it < 8; ++it) {
    double m1 = p->pour1_kg, m2 = p->pour2_kg;
    p->pour1_top_m = p->pour1_bot_m + p->pour1_kg / (rho * phin * Ain);
    p->pour2_top_m = p->pour2_bot_m + p->pour2_kg / (rho * phin * Ain);
    ilo[2] = p->pour1_bot_m, ihi[2] = p->pour1_top_m;
    p->pour1_kg = keep1 + rho * phin * zone_volume(p, blo, bhi, p->rmax_m, ilo, ihi);
    ilo[2] = p->pour2_bot_m, ihi[2] = p->pour2_top_m;
    p->pour2_kg = keep2 + rho * phin * zone_volume(p, blo, bhi, p->rmax_m, ilo, ihi);
    if (p->pour1_kg == m1 && p->pour2_kg == m2) break; /* the regions stopped growing */
  }
  p->pour1_top_m = p->pour1_bot_m + p->pour1_kg / (rho * phin * Ain);
  p->pour2_top_m = p->pour2_bot_m + p->pour2_kg / (rho * phin * Ain);
  p->keep_kg = keep1 + keep2;
  /* the box holds both insertion regions: over a deep floor (70 mm below a
   * plate driven down) the first pour's loose column can rise above the
   * second's */
  p->hi_m[2] = fmax(p->pour1_top_m, p->pour2_top_m) + 2 * p->rmax_m;
  p->beads_est = p->keep_kg * beads_per_kg(def);
  /* a bed no DEM run can hold (or whose size overflowed: dem.wall_clearance_m
   * = 1e300 made a deck of NaN) is refused before any file is written */
  int finite = isfinite(p->beads_est) && isfinite(p->hi_m[2]);
  for (int k = 0; k < 3; ++k) finite = finite && isfinite(p->lo_m[k]) && isfinite(p->hi_m[k]);
  if (!finite || p->beads_est > 1e9)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.wall_clearance_m = %g: the bed would hold %.3g beads: at most 1e9 (a "
                     "clearance of a few body sizes is what the reference needs)",
                     def->wall_clearance_m, finite ? p->beads_est : INFINITY);
  return BW_OK;
}

/* ---- the deck ---- */

bw_status bw_dem_write_stl(const char *path, const char *solid, const bw_mesh *m,
                           const bw_pose *pose, char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fprintf(f.fp, "solid %s\n", solid);
  for (int i = 0; i < m->nfacet; ++i) {
    double nb[3] = {m->nx[i], m->ny[i], m->nz[i]}, n[3];
    rotate(pose, nb, n);
    fprintf(f.fp, "facet normal %.9g %.9g %.9g\n outer loop\n", n[0], n[1], n[2]);
    for (int k = 0; k < 3; ++k) {
      double x[3];
      to_world(pose, m->vert + 3 * m->tri[3 * i + k], x);
      fprintf(f.fp, "  vertex %.12g %.12g %.12g\n", x[0], x[1], x[2]);
    }
    fputs(" endloop\nendfacet\n", f.fp);
  }
  fprintf(f.fp, "endsolid %s\n", solid);
  if (ferror(f.fp)) {
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: write error", path);
  }
  return bw_outfile_commit(&f, err, errlen);
}

/* the bed's part of a deck: box, materials, walls, the bodies' meshes (one
 * mesh/surface/stress fix per body, moments about ref), the beads, the two
 * pours around the held bodies and the settled bed's dump */
static void write_bed_part(FILE *o, const bw_dem_def *def, const bw_dem_plan *P, int nbody,
                           const char *const name[], const double ref[3], const char *title,
                           const char *prefix) {
  const double rm = P->rmax_m;
  const double E = def->youngs_pa, nu = def->poisson, e = def->restitution;
  const double *r = def->radius_m, *w = def->mass_fraction;
  double wsum = w[0] + w[1] + w[2];
  const char *model = "model hertz tangential history rolling_friction cdt";
  fputs(title, o);
  fprintf(o,
          "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
          "communicate single vel yes\nunits si\nprocessors * * 1\n\n"
          "region domain block %.9g %.9g %.9g %.9g %.9g %.9g units box\ncreate_box 2 domain\n"
          "neighbor %.9g bin\nneigh_modify delay 0\n\n",
          P->lo_m[0], P->hi_m[0], P->lo_m[1], P->hi_m[1], P->lo_m[2], P->hi_m[2], 0.4 * P->rmin_m);
  fprintf(o,
          "# materials: type 1 = beads and box walls, type 2 = the body\n"
          "fix m1 all property/global youngsModulus peratomtype %.9g %.9g\n"
          "fix m2 all property/global poissonsRatio peratomtype %.9g %.9g\n"
          "fix m3 all property/global coefficientRestitution peratomtypepair 2 %.9g %.9g %.9g %.9g\n"
          "fix m4 all property/global coefficientFriction peratomtypepair 2 %.9g %.9g %.9g %.9g\n"
          "fix m5 all property/global coefficientRollingFriction peratomtypepair 2 %.9g %.9g %.9g %.9g\n"
          "pair_style gran %s\npair_coeff * *\ntimestep %.9g\n"
          "fix gravi all gravity %.9g vector 0 0 -1\n\n",
          E, E, nu, nu, e, e, e, e, def->friction, def->body_friction, def->body_friction,
          def->body_friction, def->rolling_friction, def->body_rolling_friction,
          def->body_rolling_friction, def->body_rolling_friction, model, def->dt_s,
          def->gravity_m_s2);
  fprintf(o,
          "# the box: floor and four side walls (the top is open)\n"
          "fix wfloor all wall/gran %s primitive type 1 zplane %.9g\n"
          "fix wx0 all wall/gran %s primitive type 1 xplane %.9g\n"
          "fix wx1 all wall/gran %s primitive type 1 xplane %.9g\n"
          "fix wy0 all wall/gran %s primitive type 1 yplane %.9g\n"
          "fix wy1 all wall/gran %s primitive type 1 yplane %.9g\n\n",
          model, P->lo_m[2], model, P->lo_m[0], model, P->hi_m[0], model, P->lo_m[1], model, P->hi_m[1]);
  fprintf(o, "# the body: %s; stress gives force and moment about the reference point\n",
          nbody == 1 ? "one closed mesh" : "one mesh per part");
  for (int b = 0; b < nbody; ++b)
    fprintf(o,
            "fix %s all mesh/surface/stress file %s%s.stl type 2 curvature_tolerant yes "
            "reference_point %.9g %.9g %.9g\n",
            name[b], prefix, name[b], ref[0], ref[1], ref[2]);
  fprintf(o, "\n# beads: three sizes by mass fraction\n");
  /* the templates' and distribution's generators (fixed primes: the radii are
   * constant); the pours use dem.seed */
  static const int seeds[4] = {BW_DEM_TEMPLATE_SEEDS};
  for (int i = 0; i < 3; ++i)
    fprintf(o, "fix pts%d all particletemplate/sphere %d atom_type 1 density constant %.9g radius constant %.9g\n",
            i + 1, seeds[i], def->bead_density_kg_m3, r[i]);
  fprintf(o, "fix pdd all particledistribution/discrete %d 3 pts1 %.9g pts2 %.9g pts3 %.9g\n", seeds[3],
          w[0] / wsum, w[1] / wsum, w[2] / wsum);
  fprintf(o, "fix integr all nve/sphere\n\n");
  /* the body dilated by one bead radius: the intersection of its facet
   * planes moved out by rmax (region plane is the side its normal points to) */
  fprintf(o, "# inside the body or within a bead radius of it: where inserted beads are deleted\n");
  for (int j = 0; j < P->nplane; ++j) {
    const double *q = P->plane[j];
    double off = q[3] + rm;
    fprintf(o, "region bp%d plane %.12g %.12g %.12g %.12g %.12g %.12g units box\n", j, q[0] * off,
            q[1] * off, q[2] * off, -q[0], -q[1], -q[2]);
  }
  fprintf(o, "region bodyzone intersect %d", P->nplane);
  for (int j = 0; j < P->nplane; ++j) fprintf(o, "%s bp%d", j % 12 == 11 ? " &\n " : "", j);
  fprintf(o, " units box\n\n");
  fprintf(o, "compute ke all ke\nthermo_style custom step atoms c_ke");
  for (int b = 0; b < nbody; ++b) fprintf(o, " f_%s[1] f_%s[2] f_%s[3]", name[b], name[b], name[b]);
  fprintf(o, "\nthermo %ld\nthermo_modify lost ignore norm no\n\n", P->thermo_steps);
  /* pours */
  double xi0 = P->lo_m[0] + rm, xi1 = P->hi_m[0] - rm, yi0 = P->lo_m[1] + rm, yi1 = P->hi_m[1] - rm;
  fprintf(o,
          "# pour 1: the bed below the body\n"
          "print \"BURROW_PHASE pour1 %ld\"\n"
          "region ins1 block %.9g %.9g %.9g %.9g %.9g %.9g units box\n"
          "fix ins1 all insert/pack seed %d distributiontemplate pdd insert_every once overlapcheck yes "
          "all_in yes mass_in_region %.9g region ins1\n"
          "run 1\nunfix ins1\ndelete_atoms region bodyzone\n"
          "fix bodywall all wall/gran %s mesh n_meshes %d meshes",
          P->settle_steps, xi0, xi1, yi0, yi1, P->pour1_bot_m, P->pour1_top_m, def->seed, P->pour1_kg, model,
          nbody);
  for (int b = 0; b < nbody; ++b) fprintf(o, " %s", name[b]);
  fprintf(o, "\nrun %ld\n\n", P->settle_steps);
  fprintf(o,
          "# pour 2: around and over the body\n"
          "print \"BURROW_PHASE pour2 %ld\"\n"
          "region ins2 block %.9g %.9g %.9g %.9g %.9g %.9g units box\n"
          "fix ins2 all insert/pack seed %d distributiontemplate pdd insert_every once overlapcheck yes "
          "all_in yes mass_in_region %.9g region ins2\n"
          "run 1\nunfix ins2\ndelete_atoms region bodyzone\n"
          "run %ld\n\n",
          P->settle_steps, xi0, xi1, yi0, yi1, P->pour2_bot_m, P->pour2_top_m, def->seed, P->pour2_kg, P->settle_steps);
  fprintf(o, "# the settled bed\nwrite_dump all custom %sbed.dump id radius x y z\n\n", prefix);
}

bw_status bw_dem_write_bed(const char *dir, const bw_dem_def *def, const bw_dem_plan *p, int nbody,
                           const char *const name[], const bw_mesh *const mesh[],
                           const bw_pose pose[], const double ref_m[3], char *err,
                           size_t errlen) {
  char path[1200], file[64];
  bw_status st;
  for (int b = 0; b < nbody; ++b) {
    snprintf(file, sizeof file, "%s.stl", name[b]);
    bw_path_join(path, sizeof path, dir, file);
    if ((st = bw_dem_write_stl(path, name[b], mesh[b], &pose[b], err, errlen)) != BW_OK) return st;
  }
  bw_path_join(path, sizeof path, dir, "bed.in");
  bw_outfile f;
  if ((st = bw_outfile_open(&f, path, err, errlen)) != BW_OK) return st;
  char title[512];
  snprintf(title, sizeof title,
           "# burrow: a bed of beads poured around the robot's parts held at their start poses;\n"
           "# the co-simulation then moves the meshes with the robot's bodies.\n"
           "# Written by burrow %s; SI units; z up, free surface at z = %.9g.\n",
           BW_VERSION, p->surface_z_m);
  char prefix[1100];
  snprintf(prefix, sizeof prefix, "%s/", dir);
  write_bed_part(f.fp, def, p, nbody, name, ref_m, title, prefix);
  if (ferror(f.fp)) {
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: write error", path);
  }
  return bw_outfile_commit(&f, err, errlen);
}

bw_status bw_dem_write_deck(const char *dir, const bw_dem_def *def, const bw_dem_case *c,
                            const bw_dem_plan *p, char *err, size_t errlen) {
  char path[1200];
  bw_path_join(path, sizeof path, dir, "body.stl");
  bw_status st = bw_dem_write_stl(path, "body", c->mesh, &c->pose, err, errlen);
  if (st != BW_OK) return st;
  bw_path_join(path, sizeof path, dir, "deck.in");
  bw_outfile f;
  if ((st = bw_outfile_open(&f, path, err, errlen)) != BW_OK) return st;
  FILE *o = f.fp;
  const bw_dem_plan *P = p;
  char title[768];
  snprintf(title, sizeof title,
           "# burrow dem: a bed of beads poured around a body held at its pose, then the body\n"
           "# driven at a constant twist; force and moment on it from mesh/surface/stress.\n"
           "# Written by burrow %s; SI units; z up, free surface at z = %.9g.\n"
           "# body origin %.9g %.9g %.9g, velocity %.9g %.9g %.9g m/s, omega %.9g %.9g %.9g rad/s\n",
           BW_VERSION, P->surface_z_m, c->pose.pos_m[0], c->pose.pos_m[1], c->pose.pos_m[2],
           c->v_m_s[0], c->v_m_s[1], c->v_m_s[2], c->w_rad_s[0], c->w_rad_s[1], c->w_rad_s[2]);
  static const char *const body_name[1] = {"body"};
  write_bed_part(o, def, P, 1, body_name, c->pose.pos_m, title, "");
  fprintf(o,
          "# the drag: translate, then rotate about the moving origin\n"
          "print \"BURROW_PHASE drag %ld\"\n"
          "reset_timestep 0\n"
          "fix mv all move/mesh mesh body linear %.9g %.9g %.9g\n",
          P->drag_steps, c->v_m_s[0], c->v_m_s[1], c->v_m_s[2]);
  double wn = sqrt(c->w_rad_s[0] * c->w_rad_s[0] + c->w_rad_s[1] * c->w_rad_s[1] + c->w_rad_s[2] * c->w_rad_s[2]);
  if (wn > 0)
    fprintf(o, "fix rot all move/mesh mesh body rotate origin %.9g %.9g %.9g axis %.9g %.9g %.9g period %.12g\n",
            c->pose.pos_m[0], c->pose.pos_m[1], c->pose.pos_m[2], c->w_rad_s[0] / wn, c->w_rad_s[1] / wn,
            c->w_rad_s[2] / wn, 2 * BW_PI / wn);
  fprintf(o,
          "fix forces all ave/time 1 %ld %ld f_body[1] f_body[2] f_body[3] f_body[4] f_body[5] "
          "f_body[6] f_body[7] f_body[8] f_body[9] file forces.txt\n",
          P->sample_steps, P->sample_steps);
  if (P->snapshot_steps > 0)
    fprintf(o, "shell mkdir post\ndump stress all mesh/vtk %ld post/stress_*.vtk stress stresscomponents body\n",
            P->snapshot_steps);
  fprintf(o, "run %ld\nprint \"BURROW_PHASE done 0\"\n", P->drag_steps);
  if (ferror(o)) {
    bw_outfile_abort(&f);
    return bw_errorf(BW_EIO, err, errlen, "%s: write error", path);
  }
  return bw_outfile_commit(&f, err, errlen);
}
