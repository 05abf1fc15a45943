/* media/kernel.c — pose and twist into the body frame, depth to stress, stress
 * law to per-facet force, forces to the resultant wrench and the stick/slip
 * bounds.
 *
 * The fast path takes chunks of BW_B facets through one branch-free loop per
 * law (media_internal.h's BW_KERNEL_LOOP, in the body frame: nothing per
 * facet is rotated) and sums the per-facet terms into BW_MESH_BLOCK lanes
 * merged in a fixed order: the result is deterministic and independent of the
 * chunk size. A facet whose bounding box might reach the surface or a layer
 * top is left out of the fast sums and handled afterwards, in index order,
 * from its exact vertex depths. Without layers or disturbed soil a second
 * branch-free loop integrates the buried part of each such triangle in closed
 * form (surface_geometry). Otherwise a facet inside one layer gets the same
 * rule, one crossing the surface or a layer top is clipped to each layer's
 * slab. Either way the integration is exact: the stress is linear in depth
 * within a slab and a facet is planar, so the force is the stress at the
 * buried part's centroid times its area and its moment is taken about the
 * centre of pressure (exact second moments). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "media_internal.h"

/* the re-checked facets of one chunk, gathered into contiguous arrays (so
 * that surface_geometry's loop reads no index and vectorises): centroid - ρ,
 * normal, area, the vertex offsets δ_k (k = 0..2) and the leading test's
 * rounding vectors t_0, t_1 */
typedef struct {
  double rx[BW_B], ry[BW_B], rz[BW_B], nx[BW_B], ny[BW_B], nz[BW_B], area[BW_B];
  double dx[3][BW_B], dy[3][BW_B], dz[3][BW_B];
  double t0x[BW_B], t0y[BW_B], t0z[BW_B], t1x[BW_B], t1y[BW_B], t1z[BW_B]; /* leading tolerance */
} bw_kcand_block;

/* per-thread buffers: kept in the workspace, not on the stack */
struct bw_kernel_scratch {
  bw_kterms T;  /* the fast path's per-facet terms, one chunk */
  bw_kgeo_block G; /* geometries of re-checked facets, one chunk */
  bw_kcand_block C; /* their mesh data, gathered */
  double clip[BW_B]; /* 1 where such a facet is cut by the surface */
  double *fac;  /* stress factor per facet in disturbed soil (cap)   */
  double *ones; /* 1 per facet: the factor outside disturbed soil (cap) */
  int *cand;    /* facets to re-check exactly (cap)                   */
};

bw_status bw_medium_work_init(bw_medium_work *w, const bw_mesh *mesh, char *err,
                              size_t errlen) {
  memset(w, 0, sizeof *w);
  size_t cap = (size_t)mesh->nfacet_pad + 1;
  struct bw_kernel_scratch *sc = calloc(1, sizeof *sc);
  if (sc) {
    sc->fac = malloc(cap * sizeof *sc->fac);
    sc->ones = malloc(cap * sizeof *sc->ones);
    sc->cand = malloc(cap * sizeof *sc->cand);
  }
  if (!sc || !sc->fac || !sc->ones || !sc->cand) {
    if (sc) {
      free(sc->fac);
      free(sc->ones);
      free(sc->cand);
    }
    free(sc);
    return bw_errorf(BW_ENOMEM, err, errlen, "medium: out of memory for %d facets",
                     mesh->nfacet_pad);
  }
  for (size_t i = 0; i < cap; ++i) sc->ones[i] = 1.0;
  w->scratch = sc;
  w->cap = mesh->nfacet_pad;
  return BW_OK;
}

void bw_medium_work_free(bw_medium_work *w) {
  if (!w) return;
  if (w->scratch) {
    free(w->scratch->fac);
    free(w->scratch->ones);
    free(w->scratch->cand);
  }
  free(w->scratch);
  memset(w, 0, sizeof *w);
}

/* friction coefficient of slab j (0 = the top layer) */
static double slab_mu(const bw_medium *m, int j) {
  double mu = m->mu0;
  for (int i = 0; i < j; ++i) mu += m->dmu[i];
  return mu;
}

/* points of a polygon: body-frame coordinates and, last, the world height */
typedef double kpt[4];

/* keep the part of polygon (n points) with sgn*(h - hc) <= 0; returns the new count */
static int clip_h(const kpt *in, int n, kpt *out, double hc, double sgn) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double *P = in[i], *Q = in[i + 1 < n ? i + 1 : 0];
    int pin = sgn * (P[3] - hc) <= 0, qin = sgn * (Q[3] - hc) <= 0;
    if (pin) {
      memcpy(out[m], P, sizeof(kpt));
      ++m;
    }
    if (pin != qin) {
      double t = (hc - P[3]) / (Q[3] - P[3]);
      for (int q = 0; q < 3; ++q) out[m][q] = P[q] + t * (Q[q] - P[q]);
      out[m][3] = hc;
      ++m;
    }
  }
  return m;
}

typedef struct {
  const bw_medium *m;
  const double *v, *w, *ref; /* twist and reference point, world */
  bw_disturbed *dist;        /* NULL unless disturbed_factor != 1 */
} eval_ctx;

/* the summands of one facet or polygon, added in order */
static void add_terms(double sums[S_COUNT], const bw_kgeo *o, const double f[3],
                      const double q[3], double bound, double area, double vol) {
  sums[S_FX] += f[0];
  sums[S_FY] += f[1];
  sums[S_FZ] += f[2];
  sums[S_MX] += o->ly * f[2] - o->lz * f[1];
  sums[S_MY] += o->lz * f[0] - o->lx * f[2];
  sums[S_MZ] += o->lx * f[1] - o->ly * f[0];
  sums[S_QX] += q[0];
  sums[S_QY] += q[1];
  sums[S_QZ] += q[2];
  sums[S_QMX] += o->ly * q[2] - o->lz * q[1];
  sums[S_QMY] += o->lz * q[0] - o->lx * q[2];
  sums[S_QMZ] += o->lx * q[1] - o->ly * q[0];
  sums[S_AREA] += area;
  sums[S_VOL] += vol;
  sums[S_BOUND] += bound;
}

/* a body-frame point's world position */
static void to_world(const bw_pose *pose, const double x[3], double out[3]) {
  const double *R = pose->rot;
  for (int r = 0; r < 3; ++r)
    out[r] = R[3 * r] * x[0] + R[3 * r + 1] * x[1] + R[3 * r + 2] * x[2] + pose->pos_m[r];
}

/* exact integral over the buried parts of facet i, body frame */
static void slow_facet(const eval_ctx *c, const bw_kframe *fr, const bw_mesh *mesh,
                       const bw_pose *pose, int i, double sums[S_COUNT], double f_out[3]) {
  const bw_medium *m = c->m;
  const double surf = m->def.surface_z_m;
  const double *g = fr->g;
  const double n[3] = {mesh->nx[i], mesh->ny[i], mesh->nz[i]};
  kpt p[3];
  for (int k = 0; k < 3; ++k) {
    const double *b = mesh->vert + 3 * mesh->tri[3 * i + k];
    memcpy(p[k], b, 3 * sizeof(double));
    p[k][3] = fr->hpos + g[0] * b[0] + g[1] * b[1] + g[2] * b[2];
  }
  double zmin = bw_mind(bw_mind(p[0][3], p[1][3]), p[2][3]);
  double zmax = bw_maxd(bw_maxd(p[0][3], p[1][3]), p[2][3]);
  f_out[0] = f_out[1] = f_out[2] = 0.0;
  for (int j = 0; j <= m->nbound; ++j) {
    double dlo = j == 0 ? 0.0 : m->top[j - 1];
    double ztop = surf - dlo;
    if (zmin >= ztop) break; /* facet above this slab, so above every deeper one */
    int last = j == m->nbound;
    double zbot = last ? -INFINITY : surf - m->top[j];
    if (zmax <= zbot) continue;
    kpt a[8], bb[8];
    const kpt *b = (const kpt *)a;
    int np = clip_h((const kpt *)p, 3, a, ztop, 1.0);
    if (!last && np >= 3) {
      np = clip_h((const kpt *)a, np, bb, zbot, -1.0);
      b = (const kpt *)bb;
    }
    if (np < 3) continue;
    /* area, centroid and centre of pressure of the convex polygon by a fan from
     * its first point; per triangle ∫ S x dA = A/12 (9 S̄ x̄ + Σ_k S_k x_k) as S is
     * linear inside one slab */
    double area = 0, cen[4] = {0, 0, 0, 0}, sint = 0, sx[3] = {0, 0, 0}, sv[8];
    /* S(d) at the polygon's points: no layers, the clamp is enough */
    if (m->nbound == 0)
      for (int k = 0; k < np; ++k) sv[k] = m->k0 * bw_maxd(surf - b[k][3], 0.0);
    else
      for (int k = 0; k < np; ++k) sv[k] = bw_medium_stress_scale(m, surf - b[k][3]);
    for (int k = 1; k + 1 < np; ++k) {
      double u[3], v[3];
      for (int q = 0; q < 3; ++q) {
        u[q] = b[k][q] - b[0][q];
        v[q] = b[k + 1][q] - b[0][q];
      }
      double ak = 0.5 * ((u[1] * v[2] - u[2] * v[1]) * n[0] + (u[2] * v[0] - u[0] * v[2]) * n[1] +
                         (u[0] * v[1] - u[1] * v[0]) * n[2]);
      /* multiplications by 1/3 and 1/12: divisions would dominate this loop */
      const double third = 1.0 / 3.0, a12 = ak * (1.0 / 12.0);
      double sm = (sv[0] + sv[k] + sv[k + 1]) * third;
      area += ak;
      sint += ak * sm;
      for (int q = 0; q < 4; ++q) {
        double xm = (b[0][q] + b[k][q] + b[k + 1][q]) * third;
        cen[q] += ak * xm;
        if (q < 3)
          sx[q] += a12 * (9.0 * sm * xm + sv[0] * b[0][q] + sv[k] * b[k][q] +
                          sv[k + 1] * b[k + 1][q]);
      }
    }
    if (!(area > 0)) continue;
    const double iarea = 1.0 / area;
    for (int q = 0; q < 4; ++q) cen[q] *= iarea;
    bw_kgeo o;
    /* lever arm of the facet's force: its centre of pressure (the centroid when
     * the stress vanishes, then so does the force) */
    const double isint = sint > 0 ? 1.0 / sint : 0.0;
    o.lx = (sint > 0 ? sx[0] * isint : cen[0]) - fr->rho[0];
    o.ly = (sint > 0 ? sx[1] * isint : cen[1]) - fr->rho[1];
    o.lz = (sint > 0 ? sx[2] * isint : cen[2]) - fr->rho[2];
    double d = surf - cen[3];
    double r[3] = {cen[0] - fr->rho[0], cen[1] - fr->rho[1], cen[2] - fr->rho[2]};
    o.nx = n[0];
    o.ny = n[1];
    o.nz = n[2];
    o.vx = fr->v[0] + fr->w[1] * r[2] - fr->w[2] * r[1];
    o.vy = fr->v[1] + fr->w[2] * r[0] - fr->w[0] * r[2];
    o.vz = fr->v[2] + fr->w[0] * r[1] - fr->w[1] * r[0];
    {
      const double a0 = mesh->t0x[i] * o.vx + mesh->t0y[i] * o.vy + mesh->t0z[i] * o.vz;
      const double a1 = mesh->t1x[i] * o.vx + mesh->t1y[i] * o.vy + mesh->t1z[i] * o.vz;
      o.tol = fabs(a0) + fabs(a1) + fabs(a0 + a1);
    }
    double la = area;
    if (c->dist) {
      double cw[3];
      to_world(pose, cen, cw);
      if (bw_disturbed_query(c->dist, cw)) la *= m->def.disturbed_factor;
    }
    o.p = bw_medium_stress_scale(m, d) * la;
    o.mu = slab_mu(m, j);
    double f[3], q[3], bound;
    m->law->one(fr, &o, f, q, &bound);
    add_terms(sums, &o, f, q, bound, area, -d * (g[0] * n[0] + g[1] * n[1] + g[2] * n[2]) * area);
    for (int k = 0; k < 3; ++k) f_out[k] += f[k];
  }
}

/* the body-frame constants of one evaluation */
static void make_frame(const eval_ctx *c, const bw_pose *pose, bw_kframe *fr) {
  const double *R = pose->rot, *P = pose->pos_m;
  double dr[3] = {c->ref[0] - P[0], c->ref[1] - P[1], c->ref[2] - P[2]};
  fr->m = c->m;
  for (int k = 0; k < 3; ++k) {
    fr->g[k] = R[6 + k];
    fr->ag[k] = fabs(R[6 + k]);
    fr->ex[k] = R[k];
    /* Rᵀ x: column k of R dotted with x */
    fr->rho[k] = R[k] * dr[0] + R[3 + k] * dr[1] + R[6 + k] * dr[2];
    fr->v[k] = R[k] * c->v[0] + R[3 + k] * c->v[1] + R[6 + k] * c->v[2];
    fr->w[k] = R[k] * c->w[0] + R[3 + k] * c->w[1] + R[6 + k] * c->w[2];
  }
  fr->dref = c->m->def.surface_z_m - c->ref[2];
  fr->hpos = P[2];
  fr->k0 = c->m->k0;
  fr->mu0 = c->m->mu0;
  fr->ieps = 1.0 / c->m->def.slip_eps_m_s;
  fr->sinv = c->m->smooth_inv;
  fr->ay = c->m->def.rft_alpha_y;
  fr->ob0 = c->m->def.rft_overburden;
  fr->ob1 = c->m->def.rft_overburden_nz;
  fr->cf = c->m->def.rft_coeffs;
  fr->nb = c->m->nbound;
}

/* rotate the body-frame vector sums (force, moment and their friction parts) to the world */
static void sums_to_world(const bw_pose *pose, double s[S_COUNT]) {
  static const int first[4] = {S_FX, S_MX, S_QX, S_QMX};
  const double *R = pose->rot;
  for (int q = 0; q < 4; ++q) {
    double *x = s + first[q], b[3] = {x[0], x[1], x[2]};
    for (int r = 0; r < 3; ++r) x[r] = R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2];
  }
}

/* No layers: the exact geometry of re-checked facets cand[0 .. n-1] into G,
 * branch-free. A triangle cut by the surface has one vertex L alone on its
 * side; the corner at L, (P_L, Q_j, Q_l) with Q on the surface, is the buried
 * part when L is the only buried vertex, and the triangle minus it when L is
 * the only one above. On either triangle the stress k0 d is linear (negative
 * on the corner when L is above: subtracting it removes exactly that part),
 * so area, centroid, ∫ S dA and ∫ S x dA follow from the vertex values
 * (∫ S x dA = A/12 (9 S̄ x̄ + Σ S_k x_k)); the corner's S vanishes at Q_j, Q_l.
 * A facet found fully buried gets the whole triangle (the fast rule's
 * integrals), one above the surface nothing. Returns the clipped count. */
/* a triangle's values v at L (the vertex alone on its side: vertex 0 when
 * a0 == 2, 1 when a1 == 2, else 2) and at the two others in cyclic order */
static inline void pick_lone(double a0, double a1, const double v[3], double *L, double *j,
                             double *l) {
  *L = a0 == 2.0 ? v[0] : a1 == 2.0 ? v[1] : v[2];
  *j = a0 == 2.0 ? v[1] : a1 == 2.0 ? v[2] : v[0];
  *l = a0 == 2.0 ? v[2] : a1 == 2.0 ? v[0] : v[1];
}

/* gather the mesh data of facets cand[0 .. n-1] into C */
static void gather_cands(const bw_kframe *fr, const bw_mesh *mesh, const int *restrict cand,
                         int n, bw_kcand_block *restrict C) {
  const size_t np = (size_t)mesh->nfacet_pad;
  const double *vo = mesh->voff;
  for (int k = 0; k < n; ++k) {
    const size_t i = (size_t)cand[k];
    C->rx[k] = mesh->cx[i] - fr->rho[0];
    C->ry[k] = mesh->cy[i] - fr->rho[1];
    C->rz[k] = mesh->cz[i] - fr->rho[2];
    C->nx[k] = mesh->nx[i];
    C->ny[k] = mesh->ny[i];
    C->nz[k] = mesh->nz[i];
    C->area[k] = mesh->area[i];
    C->t0x[k] = mesh->t0x[i], C->t0y[k] = mesh->t0y[i], C->t0z[k] = mesh->t0z[i];
    C->t1x[k] = mesh->t1x[i], C->t1y[k] = mesh->t1y[i], C->t1z[k] = mesh->t1z[i];
    for (int v = 0; v < 3; ++v) {
      const double *dv = vo + 3 * (size_t)v * np + i;
      C->dx[v][k] = dv[0];
      C->dy[v][k] = dv[np];
      C->dz[v][k] = dv[2 * np];
    }
  }
}

BW_KERNEL_CLONES static int surface_geometry(const bw_kframe *fr, const bw_kcand_block *restrict C,
                                             int n, bw_kgeo_block *restrict G,
                                             double *restrict clip) {
  const double g0 = fr->g[0], g1 = fr->g[1], g2 = fr->g[2], k0 = fr->k0;
  for (int k = 0; k < n; ++k) {
    const double rx = C->rx[k], ry = C->ry[k], rz = C->rz[k];
    const double dc = fr->dref - (g0 * rx + g1 * ry + g2 * rz), A = C->area[k];
    double X[3], Y[3], Z[3], d[3]; /* vertices relative to ρ, and their depths */
    for (int v = 0; v < 3; ++v) {
      const double dvx = C->dx[v][k], dvy = C->dy[v][k], dvz = C->dz[v][k];
      X[v] = rx + dvx;
      Y[v] = ry + dvy;
      Z[v] = rz + dvz;
      d[v] = dc - (g0 * dvx + g1 * dvy + g2 * dvz);
    }
    /* buried flags and count as doubles: int lanes beside double lanes would
     * stop the loop vectorising */
    const double b0 = d[0] > 0.0 ? 1.0 : 0.0, b1 = d[1] > 0.0 ? 1.0 : 0.0,
                 b2 = d[2] > 0.0 ? 1.0 : 0.0, nbur = b0 + b1 + b2;
    const double mn = bw_mind(bw_mind(d[0], d[1]), d[2]), mx = bw_maxd(bw_maxd(d[0], d[1]), d[2]);
    clip[k] = ((mn < 0.0) & (mx > 0.0)) ? 1.0 : 0.0; /* counted below: an int sum
                                                        here would stop the loop vectorising */
    /* L and the two others in the facet's cyclic order; vertex v is alone on
     * its side when |2 b_v - b_others| = 2 (one double compare per select) */
    const double a0 = fabs(2.0 * b0 - b1 - b2), a1 = fabs(2.0 * b1 - b0 - b2);
    double xL, xj, xl, yL, yj, yl, zL, zj, zl, dL, dj, dl;
    pick_lone(a0, a1, X, &xL, &xj, &xl);
    pick_lone(a0, a1, Y, &yL, &yj, &yl);
    pick_lone(a0, a1, Z, &zL, &zj, &zl);
    pick_lone(a0, a1, d, &dL, &dj, &dl);
    /* weights of the whole triangle and of the corner */
    const double wt = nbur >= 2.0 ? 1.0 : 0.0;
    const double wc = nbur == 1.0 ? 1.0 : nbur == 2.0 ? -1.0 : 0.0;
    /* L is alone on its side, so d_L - d_j != 0 whenever the corner counts */
    const double tj = dL / (wc != 0.0 ? dL - dj : 1.0), tl = dL / (wc != 0.0 ? dL - dl : 1.0);
    const double qjx = xL + tj * (xj - xL), qjy = yL + tj * (yj - yL), qjz = zL + tj * (zj - zL);
    const double qlx = xL + tl * (xl - xL), qly = yL + tl * (yl - yL), qlz = zL + tl * (zl - zL);
    const double third = 1.0 / 3.0;
    const double Ac = A * tj * tl * wc, SL = k0 * dL;
    const double ccx = (xL + qjx + qlx) * third, ccy = (yL + qjy + qly) * third,
                 ccz = (zL + qjz + qlz) * third;
    const double sbar = k0 * (d[0] + d[1] + d[2]) * third, At = A * wt;
    const double area = At + Ac;
    const double i0 = At * sbar + Ac * SL * third;
    const double a12 = At * (1.0 / 12.0), c12 = Ac * SL * (1.0 / 12.0);
    const double ix = a12 * (9.0 * sbar * rx + k0 * (d[0] * X[0] + d[1] * X[1] + d[2] * X[2])) +
                      c12 * (3.0 * ccx + xL);
    const double iy = a12 * (9.0 * sbar * ry + k0 * (d[0] * Y[0] + d[1] * Y[1] + d[2] * Y[2])) +
                      c12 * (3.0 * ccy + yL);
    const double iz = a12 * (9.0 * sbar * rz + k0 * (d[0] * Z[0] + d[1] * Z[1] + d[2] * Z[2])) +
                      c12 * (3.0 * ccz + zL);
    const double ia = 1.0 / bw_maxd(area, 1e-300);
    const double ex = (At * rx + Ac * ccx) * ia, ey = (At * ry + Ac * ccy) * ia,
                 ez = (At * rz + Ac * ccz) * ia;
    const double dcen = (At * dc + Ac * dL * third) * ia;
    const double ii = i0 > 0.0 ? 1.0 / i0 : 0.0;
    const double nx = C->nx[k], ny = C->ny[k], nz = C->nz[k];
    G->nx[k] = nx;
    G->ny[k] = ny;
    G->nz[k] = nz;
    G->vx[k] = fr->v[0] + fr->w[1] * ez - fr->w[2] * ey;
    G->vy[k] = fr->v[1] + fr->w[2] * ex - fr->w[0] * ez;
    G->vz[k] = fr->v[2] + fr->w[0] * ey - fr->w[1] * ex;
    {
      const double a0 = C->t0x[k] * G->vx[k] + C->t0y[k] * G->vy[k] + C->t0z[k] * G->vz[k];
      const double a1 = C->t1x[k] * G->vx[k] + C->t1y[k] * G->vy[k] + C->t1z[k] * G->vz[k];
      G->tol[k] = fabs(a0) + fabs(a1) + fabs(a0 + a1);
    }
    G->p[k] = i0 > 0.0 ? i0 : 0.0;
    G->mu[k] = fr->mu0;
    G->lx[k] = i0 > 0.0 ? ix * ii : ex;
    G->ly[k] = i0 > 0.0 ? iy * ii : ey;
    G->lz[k] = i0 > 0.0 ? iz * ii : ez;
    G->area[k] = area;
    G->vol[k] = -dcen * (g0 * nx + g1 * ny + g2 * nz) * area;
    G->rx[k] = ex;
    G->ry[k] = ey;
    G->rz[k] = ez;
  }
  int nclip = 0;
  for (int k = 0; k < n; ++k) nclip += clip[k] != 0.0;
  return nclip;
}

/* add a chunk's summands 0 .. nsum-1 to the lanes: lane l takes facets l,
 * l + 8, ... in index order; returns how many facets are to be re-checked
 * (a lane sum of 0 / 1 flags: exact) */
BW_KERNEL_CLONES static double chunk_sums(const bw_kterms *restrict T, int n, int nsum,
                                          double (*restrict acc)[BW_MESH_BLOCK]) {
  for (int q = 0; q < nsum; ++q) {
    const double *restrict t = T->t[q];
    double *restrict ac = acc[q];
    /* unrolled: each lane still adds its facets in index order */
#pragma GCC unroll 4
    for (int k0 = 0; k0 < n; k0 += BW_MESH_BLOCK)
      for (int l = 0; l < BW_MESH_BLOCK; ++l) ac[l] += t[k0 + l];
  }
  const double *restrict cf = T->t[S_CAND];
  double lane[BW_MESH_BLOCK] = {0}, nc = 0;
#pragma GCC unroll 4
  for (int k0 = 0; k0 < n; k0 += BW_MESH_BLOCK)
    for (int l = 0; l < BW_MESH_BLOCK; ++l) lane[l] += cf[k0 + l];
  for (int l = 0; l < BW_MESH_BLOCK; ++l) nc += lane[l];
  return nc;
}

/* sums[q] += T[q][k] for k = 0 .. n-1 in order (q < nsum, nsum a multiple
 * of 4 or S_CAND, whose extra row T[S_CAND] is summed but not kept). The
 * sums are taken four at a time as one vector: four facets' rows are loaded
 * and transposed, then added one facet after another, so every sum gets the
 * same additions in the same order as a scalar loop (bit-identical), with a
 * quarter of the adds. */
typedef double bw_v4 __attribute__((vector_size(32)));
typedef long long bw_v4i __attribute__((vector_size(32)));

#define BW_LOAD_V4(v, p) memcpy(&(v), (p), sizeof(bw_v4))
/* lanes i0..i3 of the 8 lanes of (a, b): GCC's and clang's spellings (the
 * fuzz harnesses build this file with clang) */
#if defined(__clang__)
#define BW_SHUF(a, b, i0, i1, i2, i3) __builtin_shufflevector(a, b, i0, i1, i2, i3)
#else
#define BW_SHUF(a, b, i0, i1, i2, i3) __builtin_shuffle(a, b, (bw_v4i){i0, i1, i2, i3})
#endif

BW_KERNEL_CLONES static void add_in_order(const bw_kterms *restrict T, int n, int nsum,
                                          double *restrict sums) {
  const int ng = (nsum + 3) / 4;
  for (int gq = 0; gq < ng; ++gq) {
    const double *t0 = T->t[4 * gq], *t1 = T->t[4 * gq + 1], *t2 = T->t[4 * gq + 2],
                 *t3 = T->t[4 * gq + 3];
    double a4[4] = {sums[4 * gq], 4 * gq + 1 < nsum ? sums[4 * gq + 1] : 0.0,
                    4 * gq + 2 < nsum ? sums[4 * gq + 2] : 0.0,
                    4 * gq + 3 < nsum ? sums[4 * gq + 3] : 0.0};
    bw_v4 acc;
    BW_LOAD_V4(acc, a4);
    int k = 0;
    for (; k + 4 <= n; k += 4) {
      bw_v4 r0, r1, r2, r3;
      BW_LOAD_V4(r0, t0 + k);
      BW_LOAD_V4(r1, t1 + k);
      BW_LOAD_V4(r2, t2 + k);
      BW_LOAD_V4(r3, t3 + k);
      const bw_v4 u0 = BW_SHUF(r0, r1, 0, 4, 2, 6), u1 = BW_SHUF(r0, r1, 1, 5, 3, 7),
                  u2 = BW_SHUF(r2, r3, 0, 4, 2, 6), u3 = BW_SHUF(r2, r3, 1, 5, 3, 7);
      acc += BW_SHUF(u0, u2, 0, 1, 4, 5); /* facet k     */
      acc += BW_SHUF(u1, u3, 0, 1, 4, 5); /* facet k + 1 */
      acc += BW_SHUF(u0, u2, 2, 3, 6, 7); /* facet k + 2 */
      acc += BW_SHUF(u1, u3, 2, 3, 6, 7); /* facet k + 3 */
    }
    for (; k < n; ++k) {
      const bw_v4 r = {t0[k], t1[k], t2[k], t3[k]};
      acc += r;
    }
    memcpy(a4, &acc, sizeof a4);
    for (int q = 4 * gq; q < nsum && q < 4 * gq + 4; ++q) sums[q] = a4[q - 4 * gq];
  }
}

/* Several twists at one pose: the fast path's geometry of facets i0 ..
 * i0+n-1 into G (everything but the velocities) and their re-check flags
 * into cand, from bw_kgeom as the fused loops use it */
#define BW_GEOM_LOOP(NB)                                                                  \
  {                                                                                       \
    const bw_kframe F_ = *fr;                                                             \
    const bw_kmesh K_ = bw_kmesh_of(mesh, fac);                                           \
    BW_IVDEP /* G and cand (scratch) never overlap the mesh arrays */                     \
    for (int k = 0; k < n; ++k) {                                                         \
      bw_kgeo o_;                                                                         \
      bw_kgeom(&F_, &K_, i0 + k, (NB), 0, &o_);                                           \
      G->nx[k] = o_.nx, G->ny[k] = o_.ny, G->nz[k] = o_.nz;                               \
      G->p[k] = o_.p, G->mu[k] = o_.mu, G->area[k] = o_.area, G->vol[k] = o_.vol;         \
      G->lx[k] = o_.lx, G->ly[k] = o_.ly, G->lz[k] = o_.lz;                               \
      G->rx[k] = K_.cx[i0 + k] - F_.rho[0];                                               \
      G->ry[k] = K_.cy[i0 + k] - F_.rho[1];                                               \
      G->rz[k] = K_.cz[i0 + k] - F_.rho[2];                                               \
      cand[k] = o_.cand;                                                                  \
    }                                                                                     \
  }

BW_KERNEL_CLONES static void fast_geometry(const bw_kframe *fr, const bw_mesh *mesh,
                                           const double *fac, int i0, int n,
                                           bw_kgeo_block *restrict G, double *restrict cand) {
  if (fr->nb == 0) {
    BW_GEOM_LOOP(0)
  } else {
    BW_GEOM_LOOP(fr->nb)
  }
}

/* the velocities of G's points 0 .. n-1 (G->rx ...) and the leading test's
 * rounding bounds (vectors t0, t1 per point) for fr's twist: the expressions
 * of bw_kgeom and surface_geometry, so the result is the same bits */
BW_KERNEL_CLONES static void twist_fill(const bw_kframe *fr, const double *restrict t0x,
                                        const double *restrict t0y, const double *restrict t0z,
                                        const double *restrict t1x, const double *restrict t1y,
                                        const double *restrict t1z, int n,
                                        bw_kgeo_block *restrict G) {
  const double v0 = fr->v[0], v1 = fr->v[1], v2 = fr->v[2];
  const double w0 = fr->w[0], w1 = fr->w[1], w2 = fr->w[2];
  for (int k = 0; k < n; ++k) {
    const double rx = G->rx[k], ry = G->ry[k], rz = G->rz[k];
    const double vx = v0 + w1 * rz - w2 * ry, vy = v1 + w2 * rx - w0 * rz,
                 vz = v2 + w0 * ry - w1 * rx;
    const double a0 = t0x[k] * vx + t0y[k] * vy + t0z[k] * vz;
    const double a1 = t1x[k] * vx + t1y[k] * vy + t1z[k] * vz;
    G->vx[k] = vx;
    G->vy[k] = vy;
    G->vz[k] = vz;
    G->tol[k] = fabs(a0) + fabs(a1) + fabs(a0 + a1);
  }
}

/* nt evaluations at one pose, c[t] the twist of the t-th (same medium,
 * reference point and map in all): sums[t] as one evaluation of c[t] alone
 * would give, bit for bit. Every evaluation adds its summands in the same
 * order as a lone one; only the pose-only parts are shared. ff: facet forces
 * of c[0]. Returns the clipped count. */
static int eval_multi(const eval_ctx *c, int nt, const bw_mesh *mesh, bw_medium_work *work,
                      const bw_pose *pose, double *ff, double (*sums)[S_COUNT]) {
  const bw_medium *m = c[0].m;
  bw_kframe fr[BW_MEDIUM_MAX_TWISTS];
  for (int t = 0; t < nt; ++t) make_frame(&c[t], pose, &fr[t]);
  struct bw_kernel_scratch *sc = work->scratch;
  bw_kterms *T = &sc->T;
  bw_kgeo_block *G = &sc->G;
  const double surf = m->def.surface_z_m;
  const double *fac = sc->ones;
  bw_disturbed *dist = c[0].dist;
  if (dist) {
    /* disturbed soil: the factor at the centroid of every facet that may be
     * on the fast path (the others are queried when re-checked) */
    for (int i = 0; i < mesh->nfacet; ++i) {
      double cb[3] = {mesh->cx[i], mesh->cy[i], mesh->cz[i]}, cw[3];
      to_world(pose, cb, cw);
      sc->fac[i] = 1.0;
      double rad = fr[0].ag[0] * mesh->extx[i] + fr[0].ag[1] * mesh->exty[i] +
                   fr[0].ag[2] * mesh->extz[i];
      if (surf - cw[2] - rad >= 0.0 && bw_disturbed_query(dist, cw))
        sc->fac[i] = m->def.disturbed_factor;
    }
    for (int i = mesh->nfacet; i < mesh->nfacet_pad; ++i) sc->fac[i] = 1.0;
    fac = sc->fac;
  }
  /* BW_MESH_BLOCK lanes per sum and twist: lane l adds facets l, l + 8, ... in order */
  double acc[BW_MEDIUM_MAX_TWISTS][S_COUNT][BW_MESH_BLOCK];
  memset(acc, 0, sizeof acc[0] * (size_t)nt);
  const int nsum = m->law->friction ? S_CAND : S_QX; /* the sums the law writes */
  int ncand = 0;
  for (int i0 = 0; i0 < mesh->nfacet_pad; i0 += BW_B) {
    /* n is a multiple of BW_MESH_BLOCK: the mesh arrays are padded */
    const int n = mesh->nfacet_pad - i0 < BW_B ? mesh->nfacet_pad - i0 : BW_B;
    const int kend = mesh->nfacet - i0 < BW_B ? mesh->nfacet - i0 : BW_B;
    const double *cf = T->t[S_CAND];
    double nc;
    if (nt == 1) {
      /* one twist: geometry and law in one fused loop */
      m->law->fast(&fr[0], mesh, fac, i0, n, T);
      nc = chunk_sums(T, n, nsum, acc[0]);
    } else {
      /* the geometry once, then per twist the velocities and the law */
      fast_geometry(&fr[0], mesh, fac, i0, n, G, sc->clip);
      cf = sc->clip;
      nc = 0;
      for (int k = 0; k < n; ++k) nc += cf[k];
      for (int t = nt - 1; t >= 0; --t) {
        twist_fill(&fr[t], mesh->t0x + i0, mesh->t0y + i0, mesh->t0z + i0, mesh->t1x + i0,
                   mesh->t1y + i0, mesh->t1z + i0, n, G);
        m->law->block(&fr[t], G, n, T);
        chunk_sums(T, n, nsum, acc[t]);
      }
    }
    if (nc > 0)
      for (int k = 0; k < kend; ++k)
        if (cf[k] != 0.0) sc->cand[ncand++] = i0 + k;
    if (ff) /* T holds c[0]'s terms: with several twists it is done last */
      for (int k = 0; k < kend; ++k) {
        ff[3 * (i0 + k)] = T->t[S_FX][k];
        ff[3 * (i0 + k) + 1] = T->t[S_FY][k];
        ff[3 * (i0 + k) + 2] = T->t[S_FZ][k];
      }
  }
  /* lanes merged in a fixed order */
  for (int t = 0; t < nt; ++t)
    for (int s = 0; s < S_COUNT; ++s) {
      double a = 0;
      for (int k = 0; k < BW_MESH_BLOCK; ++k) a += acc[t][s][k];
      sums[t][s] = a;
    }
  /* the re-checked facets, in index order: the exact depth range from the
   * vertex offsets decides between the fast rule and clipping */
  int nclip = 0;
  const size_t np = (size_t)mesh->nfacet_pad;
  if (m->nbound == 0 && !dist) {
    /* no layers and no disturbed soil: in chunks, branch-free */
    const bw_kcand_block *C = &sc->C;
    for (int c0 = 0; c0 < ncand; c0 += BW_B) {
      const int n = ncand - c0 < BW_B ? ncand - c0 : BW_B;
      gather_cands(&fr[0], mesh, sc->cand + c0, n, &sc->C);
      nclip += surface_geometry(&fr[0], C, n, G, sc->clip);
      for (int t = nt - 1; t >= 0; --t) {
        if (nt > 1) /* one twist: surface_geometry filled c[0]'s velocities */
          twist_fill(&fr[t], C->t0x, C->t0y, C->t0z, C->t1x, C->t1y, C->t1z, n, G);
        m->law->block(&fr[t], G, n, T);
        add_in_order(T, n, nsum, sums[t]);
      }
      if (ff)
        for (int k = 0; k < n; ++k)
          for (int r = 0; r < 3; ++r) ff[3 * sc->cand[c0 + k] + r] = T->t[S_FX + r][k];
    }
    ncand = 0;
  }
  for (int ic = 0; ic < ncand; ++ic) {
    const int i = sc->cand[ic];
    const bw_kframe *f0 = &fr[0];
    double zmax = -INFINITY, zmin = INFINITY;
    for (int k = 0; k < 3; ++k) {
      const double *dk = mesh->voff + 3 * (size_t)k * np + (size_t)i;
      double z = f0->g[0] * dk[0] + f0->g[1] * dk[np] + f0->g[2] * dk[2 * np];
      zmax = bw_maxd(zmax, z);
      zmin = bw_mind(zmin, z);
    }
    double d = f0->dref - (f0->g[0] * (mesh->cx[i] - f0->rho[0]) +
                           f0->g[1] * (mesh->cy[i] - f0->rho[1]) +
                           f0->g[2] * (mesh->cz[i] - f0->rho[2]));
    double dtop = d - zmax, dbot = d - zmin;
    if (dbot <= 0.0) continue; /* above the surface */
    int simple = dtop >= 0.0;
    for (int j = 0; j < m->nbound; ++j) simple &= !((dtop < m->top[j]) & (dbot > m->top[j]));
    if (simple && dist) {
      double cb[3] = {mesh->cx[i], mesh->cy[i], mesh->cz[i]}, cw[3];
      to_world(pose, cb, cw);
      sc->fac[i] = bw_disturbed_query(dist, cw) ? m->def.disturbed_factor : 1.0;
    }
    nclip += !simple;
    for (int t = 0; t < nt; ++t) {
      double f[3];
      if (simple) {
        const bw_kmesh km = bw_kmesh_of(mesh, fac);
        bw_kgeo o;
        double q[3] = {0.0, 0.0, 0.0}, bound = 0.0;
        bw_kgeom(&fr[t], &km, i, m->nbound, 1, &o);
        m->law->one(&fr[t], &o, f, q, &bound);
        add_terms(sums[t], &o, f, q, bound, o.area, o.vol);
      } else {
        slow_facet(&c[t], &fr[t], mesh, pose, i, sums[t], f);
      }
      if (ff && t == 0)
        for (int r = 0; r < 3; ++r) ff[3 * i + r] = f[r];
    }
  }
  if (ff)
    for (int i = 0; i < mesh->nfacet; ++i) {
      double *x = ff + 3 * i, b[3] = {x[0], x[1], x[2]};
      const double *R = pose->rot;
      for (int r = 0; r < 3; ++r) x[r] = R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2];
    }
  for (int t = 0; t < nt; ++t) sums_to_world(pose, sums[t]);
  return nclip;
}

static int all_finite(const double *x, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}

/* the result of one evaluation from its world sums */
static void fill_result(const bw_medium *m, const double s[S_COUNT], int nclip,
                        bw_medium_result *out) {
  memset(out, 0, sizeof *out);
  out->nclipped = nclip;
  for (int k = 0; k < 3; ++k) {
    out->force_n[k] = s[S_FX + k];
    out->moment_nm[k] = s[S_MX + k];
    out->pressure_force_n[k] = s[S_FX + k] - s[S_QX + k];
    out->pressure_moment_nm[k] = s[S_MX + k] - s[S_QMX + k];
  }
  out->buried_area_m2 = s[S_AREA];
  out->buried_volume_m3 = s[S_VOL];
  out->friction_bound_n = s[S_BOUND];
  if (m->def.law == BW_LAW_PAPER) out->axial_fwd_n = out->axial_back_n = s[S_BOUND];
}

static int twist_finite(const bw_twist *tw) {
  return !tw || (all_finite(tw->v_m_s, 3) && all_finite(tw->w_rad_s, 3));
}

/* the arguments every evaluation checks (twist: one of them, may be NULL) */
static bw_status check_eval(const bw_medium *m, const bw_mesh *mesh, const bw_medium_work *work,
                            const bw_pose *pose, const bw_twist *twist, const double ref_m[3],
                            const void *out, char *err, size_t errlen) {
  if (!m || !m->law || !mesh || !work || !pose || !ref_m || !out)
    return bw_errorf(BW_EINPUT, err, errlen, "medium eval: a required argument is NULL");
  if (work->cap < mesh->nfacet_pad)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium eval: workspace serves %d facets, mesh has %d (make it for this mesh)",
                     work->cap, mesh->nfacet_pad);
  if (!all_finite(pose->pos_m, 3) || !all_finite(pose->rot, 9) || !all_finite(ref_m, 3) ||
      !twist_finite(twist))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium eval: pose, twist or reference point is not finite");
  return BW_OK;
}

static const double zero3[3] = {0, 0, 0};

bw_status bw_medium_eval(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                         const bw_pose *pose, const bw_twist *twist, const double ref_m[3],
                         bw_disturbed *disturbed, unsigned flags, double *facet_force_n,
                         bw_medium_result *out, char *err, size_t errlen) {
  bw_status st = check_eval(m, mesh, work, pose, twist, ref_m, out, err, errlen);
  if (st != BW_OK) return st;
  bw_disturbed *dist = m->def.disturbed_factor != 1.0 ? disturbed : NULL;
  /* rft with BW_EVAL_AXIAL: the drag of unit axial motion, forward and back
   * (rate-independent law), as two more twists of the same pass */
  const int axial = m->def.law != BW_LAW_PAPER && (flags & BW_EVAL_AXIAL);
  const double *R = pose->rot;
  const double e[3] = {R[0], R[3], R[6]};
  double va[2][3];
  eval_ctx c[3] = {{m, twist ? twist->v_m_s : zero3, twist ? twist->w_rad_s : zero3, ref_m, dist}};
  for (int dir = 0; dir < 2; ++dir) {
    const double sg = dir == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) va[dir][k] = sg * e[k];
    eval_ctx ca = {m, va[dir], zero3, ref_m, dist};
    c[1 + dir] = ca;
  }
  double s[3][S_COUNT];
  const int nclip = eval_multi(c, axial ? 3 : 1, mesh, work, pose, facet_force_n, s);
  fill_result(m, s[0], nclip, out);
  if (axial)
    for (int dir = 0; dir < 2; ++dir) {
      const double *sa = s[1 + dir];
      double fe = sa[S_FX] * e[0] + sa[S_FY] * e[1] + sa[S_FZ] * e[2];
      double *fo = dir == 0 ? out->axial_fwd_force_n : out->axial_back_force_n;
      double *mo = dir == 0 ? out->axial_fwd_moment_nm : out->axial_back_moment_nm;
      for (int k = 0; k < 3; ++k) {
        fo[k] = sa[S_FX + k];
        mo[k] = sa[S_MX + k];
      }
      if (dir == 0) out->axial_fwd_n = -fe;
      else
        out->axial_back_n = fe;
    }
  return BW_OK;
}

bw_status bw_medium_eval_twists(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                                const bw_pose *pose, int ntwist, const bw_twist *twists,
                                const double ref_m[3], bw_disturbed *disturbed,
                                bw_medium_result *out, char *err, size_t errlen) {
  bw_status st = check_eval(m, mesh, work, pose, NULL, ref_m, out, err, errlen);
  if (st != BW_OK) return st;
  if (ntwist < 1 || ntwist > BW_MEDIUM_MAX_TWISTS)
    return bw_errorf(BW_EINPUT, err, errlen, "medium eval: %d twists (1 .. %d)", ntwist,
                     BW_MEDIUM_MAX_TWISTS);
  bw_disturbed *dist = m->def.disturbed_factor != 1.0 ? disturbed : NULL;
  eval_ctx c[BW_MEDIUM_MAX_TWISTS];
  for (int t = 0; t < ntwist; ++t) {
    const bw_twist *tw = twists ? &twists[t] : NULL;
    if (!twist_finite(tw))
      return bw_errorf(BW_EINPUT, err, errlen, "medium eval: twist %d is not finite", t);
    eval_ctx ct = {m, tw ? tw->v_m_s : zero3, tw ? tw->w_rad_s : zero3, ref_m, dist};
    c[t] = ct;
  }
  double s[BW_MEDIUM_MAX_TWISTS][S_COUNT];
  const int nclip = eval_multi(c, ntwist, mesh, work, pose, NULL, s);
  for (int t = 0; t < ntwist; ++t) fill_result(m, s[t], nclip, &out[t]);
  return BW_OK;
}
