/* media/kernel.c — facets to world, depth to stress, stress law to per-facet
 * force, forces to the resultant wrench and the stick/slip bounds.
 *
 * The fast path takes chunks of BW_B facets whose three vertices are buried
 * inside one layer, through short branch-free loops that vectorise, and sums
 * into BW_MESH_BLOCK lanes merged in a fixed order: the result is deterministic
 * and independent of the chunk size. The rest (facets near
 * the surface or a layer top) are clipped to each layer's slab and integrated
 * exactly: the stress is linear in depth within a slab and a facet is planar, so
 * the force is the stress at the polygon's centroid times its area and its
 * moment is taken about the centre of pressure (exact second moments). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "media_internal.h"

enum { S_FX, S_FY, S_FZ, S_MX, S_MY, S_MZ, S_QX, S_QY, S_QZ, S_QMX, S_QMY, S_QMZ,
       S_AREA, S_VOL, S_BOUND, S_COUNT };

/* per-thread chunk buffers: kept in the workspace, not on the stack */
struct bw_kernel_scratch {
  bw_facet_block blk;  /* the fast path's chunk */
  bw_facet_block one;  /* one clipped polygon at a time */
  double px[BW_B], py[BW_B], pz[BW_B]; /* centroid, world */
  double rx[BW_B], ry[BW_B], rz[BW_B]; /* centre of pressure - ref, world */
  double ux[BW_B], uy[BW_B], uz[BW_B]; /* Σ_k z_k δ_k rotated to the world */
  double dep[BW_B], dtop[BW_B], dbot[BW_B], kk[BW_B];
  double strad[BW_B];         /* 1 if a layer top cuts the facet */
  double term[S_COUNT][BW_B]; /* per-facet summands not already in blk */
};

bw_status bw_medium_work_init(bw_medium_work *w, const bw_mesh *mesh, char *err,
                              size_t errlen) {
  memset(w, 0, sizeof *w);
  w->slow = calloc((size_t)mesh->nfacet_pad + 1, 1);
  w->scratch = calloc(1, sizeof *w->scratch);
  if (!w->slow || !w->scratch) {
    free(w->slow);
    free(w->scratch);
    w->slow = NULL;
    w->scratch = NULL;
    return bw_errorf(BW_ENOMEM, err, errlen, "medium: out of memory for %d facets",
                     mesh->nfacet_pad);
  }
  w->cap = mesh->nfacet_pad;
  return BW_OK;
}

void bw_medium_work_free(bw_medium_work *w) {
  if (!w) return;
  free(w->slow);
  free(w->scratch);
  memset(w, 0, sizeof *w);
}

/* friction coefficient of slab j (0 = the top layer) */
static double slab_mu(const bw_medium *m, int j) {
  double mu = m->mu0;
  for (int i = 0; i < j; ++i) mu += m->dmu[i];
  return mu;
}

/* keep the part of polygon (n points) with sgn*(z - zc) <= 0; returns the new count */
static int clip_z(const double (*in)[3], int n, double (*out)[3], double zc, double sgn) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double *P = in[i], *Q = in[(i + 1) % n];
    int pin = sgn * (P[2] - zc) <= 0, qin = sgn * (Q[2] - zc) <= 0;
    if (pin) {
      out[m][0] = P[0];
      out[m][1] = P[1];
      out[m][2] = P[2];
      ++m;
    }
    if (pin != qin) {
      double t = (zc - P[2]) / (Q[2] - P[2]);
      out[m][0] = P[0] + t * (Q[0] - P[0]);
      out[m][1] = P[1] + t * (Q[1] - P[1]);
      out[m][2] = zc;
      ++m;
    }
  }
  return m;
}

typedef struct {
  const bw_medium *m;
  const double *v, *w, *ref; /* twist and reference point */
  bw_disturbed *dist;        /* NULL unless disturbed_factor != 1 */
} eval_ctx;

/* exact integral over the buried parts of one facet (world vertices p) */
static void slow_facet(const eval_ctx *c, bw_facet_block *one, const double p[3][3], const double n[3],
                       double sums[S_COUNT], double f_out[3]) {
  const bw_medium *m = c->m;
  const double surf = m->def.surface_z_m;
  double zmin = bw_mind(bw_mind(p[0][2], p[1][2]), p[2][2]);
  double zmax = bw_maxd(bw_maxd(p[0][2], p[1][2]), p[2][2]);
  f_out[0] = f_out[1] = f_out[2] = 0.0;
  for (int j = 0; j <= m->nbound; ++j) {
    double dlo = j == 0 ? 0.0 : m->top[j - 1];
    double ztop = surf - dlo;
    if (zmin >= ztop) break; /* facet above this slab, so above every deeper one */
    int last = j == m->nbound;
    double zbot = last ? -INFINITY : surf - m->top[j];
    if (zmax <= zbot) continue;
    double a[8][3], b[8][3];
    int np = clip_z(p, 3, a, ztop, 1.0);
    if (!last && np >= 3) np = clip_z((const double(*)[3])a, np, b, zbot, -1.0);
    else
      memcpy(b, a, sizeof a);
    if (np < 3) continue;
    /* area, centroid and centre of pressure of the convex polygon by a fan from
     * its first point; per triangle ∫ S x dA = A/12 (9 S̄ x̄ + Σ_k S_k x_k) as S is
     * linear inside one slab */
    double area = 0, cen[3] = {0, 0, 0}, sint = 0, sx[3] = {0, 0, 0}, sv[8];
    for (int k = 0; k < np; ++k) sv[k] = bw_medium_stress_scale(m, surf - b[k][2]);
    for (int k = 1; k + 1 < np; ++k) {
      double u[3], v[3];
      for (int q = 0; q < 3; ++q) {
        u[q] = b[k][q] - b[0][q];
        v[q] = b[k + 1][q] - b[0][q];
      }
      double ak = 0.5 * ((u[1] * v[2] - u[2] * v[1]) * n[0] + (u[2] * v[0] - u[0] * v[2]) * n[1] +
                         (u[0] * v[1] - u[1] * v[0]) * n[2]);
      double sm = (sv[0] + sv[k] + sv[k + 1]) / 3.0;
      area += ak;
      sint += ak * sm;
      for (int q = 0; q < 3; ++q) {
        double xm = (b[0][q] + b[k][q] + b[k + 1][q]) / 3.0;
        cen[q] += ak * xm;
        sx[q] += ak / 12.0 * (9.0 * sm * xm + sv[0] * b[0][q] + sv[k] * b[k][q] +
                              sv[k + 1] * b[k + 1][q]);
      }
    }
    if (!(area > 0)) continue;
    for (int q = 0; q < 3; ++q) cen[q] /= area;
    /* lever arm of the facet's force: its centre of pressure (the centroid when
     * the stress vanishes, then so does the force) */
    double l[3];
    for (int q = 0; q < 3; ++q) l[q] = (sint > 0 ? sx[q] / sint : cen[q]) - c->ref[q];
    double d = surf - cen[2];
    double r[3] = {cen[0] - c->ref[0], cen[1] - c->ref[1], cen[2] - c->ref[2]};
    one->nx[0] = n[0];
    one->ny[0] = n[1];
    one->nz[0] = n[2];
    one->vx[0] = c->v[0] + c->w[1] * r[2] - c->w[2] * r[1];
    one->vy[0] = c->v[1] + c->w[2] * r[0] - c->w[0] * r[2];
    one->vz[0] = c->v[2] + c->w[0] * r[1] - c->w[1] * r[0];
    one->s[0] = bw_medium_stress_scale(m, d);
    one->mu[0] = slab_mu(m, j);
    one->a[0] = area;
    if (c->dist && bw_disturbed_query(c->dist, cen)) one->a[0] *= m->def.disturbed_factor;
    m->law->block(m, one, 1);
    double f[3] = {one->fx[0], one->fy[0], one->fz[0]}, q[3] = {one->qx[0], one->qy[0], one->qz[0]};
    sums[S_FX] += f[0];
    sums[S_FY] += f[1];
    sums[S_FZ] += f[2];
    sums[S_MX] += l[1] * f[2] - l[2] * f[1];
    sums[S_MY] += l[2] * f[0] - l[0] * f[2];
    sums[S_MZ] += l[0] * f[1] - l[1] * f[0];
    sums[S_QX] += q[0];
    sums[S_QY] += q[1];
    sums[S_QZ] += q[2];
    sums[S_QMX] += l[1] * q[2] - l[2] * q[1];
    sums[S_QMY] += l[2] * q[0] - l[0] * q[2];
    sums[S_QMZ] += l[0] * q[1] - l[1] * q[0];
    sums[S_AREA] += area;
    sums[S_VOL] += -d * n[2] * area;
    sums[S_BOUND] += one->bound[0];
    for (int k = 0; k < 3; ++k) f_out[k] += f[k];
  }
}

static int eval_once(const eval_ctx *c, const bw_mesh *mesh, bw_medium_work *work,
                     const bw_pose *pose, double *ff, double sums[S_COUNT]) {
  const bw_medium *m = c->m;
  const double *R = pose->rot, *P = pose->pos_m;
  /* pose, twist and mesh arrays copied into locals: no store in the loops
   * (the byte flags may alias anything) can then change them, so they stay in
   * registers and the loops vectorise */
  const double R0 = R[0], R1 = R[1], R2 = R[2], R3 = R[3], R4 = R[4], R5 = R[5];
  const double r6 = R[6], r7 = R[7], r8 = R[8], P0 = P[0], P1 = P[1], P2 = P[2];
  const double v0 = c->v[0], v1 = c->v[1], v2 = c->v[2];
  const double w0 = c->w[0], w1 = c->w[1], w2 = c->w[2];
  const double f0 = c->ref[0], f1 = c->ref[1], f2 = c->ref[2];
  const double surf = m->def.surface_z_m, k0 = m->k0, mu0 = m->mu0;
  const int nb = m->nbound;
  const double *restrict mcx = mesh->cx, *restrict mcy = mesh->cy, *restrict mcz = mesh->cz;
  const double *restrict mnx = mesh->nx, *restrict mny = mesh->ny, *restrict mnz = mesh->nz;
  const double *restrict mar = mesh->area;
  const double *restrict vo[9];
  for (int q = 0; q < 9; ++q) vo[q] = mesh->voff + (size_t)q * (size_t)mesh->nfacet_pad;
  /* BW_MESH_BLOCK lanes per sum: lane l adds facets l, l + 8, ... in order */
  double acc[S_COUNT][BW_MESH_BLOCK];
  memset(acc, 0, sizeof acc);
  struct bw_kernel_scratch *restrict sc = work->scratch;
  bw_facet_block *restrict bp = &sc->blk;
  double *restrict px = sc->px, *restrict py = sc->py, *restrict pz = sc->pz;
  double *restrict rx = sc->rx, *restrict ry = sc->ry, *restrict rz = sc->rz;
  double *restrict ux = sc->ux, *restrict uy = sc->uy, *restrict uz = sc->uz;
  double *restrict dep = sc->dep, *restrict dtop = sc->dtop, *restrict dbot = sc->dbot;
  double *restrict kk = sc->kk, *restrict strad = sc->strad;
  double (*restrict term)[BW_B] = sc->term;
  unsigned char *restrict slow = work->slow;
  for (int i0 = 0; i0 < mesh->nfacet_pad; i0 += BW_B) {
    /* n is a multiple of BW_MESH_BLOCK: the mesh arrays are padded */
    const int n = mesh->nfacet_pad - i0 < BW_B ? mesh->nfacet_pad - i0 : BW_B;
    /* short loops with few live constants each, so every one vectorises */
    const double *restrict bx = mcx + i0, *restrict by = mcy + i0, *restrict bz = mcz + i0;
    for (int k = 0; k < n; ++k) {
      px[k] = R0 * bx[k] + R1 * by[k] + R2 * bz[k] + P0;
      py[k] = R3 * bx[k] + R4 * by[k] + R5 * bz[k] + P1;
      pz[k] = r6 * bx[k] + r7 * by[k] + r8 * bz[k] + P2;
    }
    const double *restrict nx = mnx + i0, *restrict ny = mny + i0, *restrict nz = mnz + i0;
    for (int k = 0; k < n; ++k) {
      bp->nx[k] = R0 * nx[k] + R1 * ny[k] + R2 * nz[k];
      bp->ny[k] = R3 * nx[k] + R4 * ny[k] + R5 * nz[k];
      bp->nz[k] = r6 * nx[k] + r7 * ny[k] + r8 * nz[k];
    }
    for (int k = 0; k < n; ++k) {
      rx[k] = px[k] - f0;
      ry[k] = py[k] - f1;
      rz[k] = pz[k] - f2;
      bp->vx[k] = v0 + w1 * rz[k] - w2 * ry[k];
      bp->vy[k] = v1 + w2 * rx[k] - w0 * rz[k];
      bp->vz[k] = v2 + w0 * ry[k] - w1 * rx[k];
      /* branch-free depth clamp */
      dep[k] = surf - pz[k];
      bp->s[k] = k0 * bw_maxd(dep[k], 0.0);
      bp->mu[k] = mu0;
      kk[k] = k0;
      strad[k] = 0.0;
    }
    /* vertex heights above the centroid, world: the facet's exact depth range;
     * and the centre of pressure of a stress linear in depth: centroid +
     * Σ_k (S_k - S̄)(x_k - x̄) / (12 S̄), with S_k - S̄ = -kk (z_k - z̄), i.e.
     * u = Σ_k z_k δ_k in the body frame, rotated */
    const double *restrict a0 = vo[0] + i0, *restrict a1 = vo[1] + i0, *restrict a2 = vo[2] + i0;
    const double *restrict b0 = vo[3] + i0, *restrict b1 = vo[4] + i0, *restrict b2 = vo[5] + i0;
    const double *restrict c0 = vo[6] + i0, *restrict c1 = vo[7] + i0, *restrict c2 = vo[8] + i0;
    for (int k = 0; k < n; ++k) {
      double z0 = r6 * a0[k] + r7 * a1[k] + r8 * a2[k];
      double z1 = r6 * b0[k] + r7 * b1[k] + r8 * b2[k];
      double z2 = r6 * c0[k] + r7 * c1[k] + r8 * c2[k];
      dtop[k] = dep[k] - bw_maxd(bw_maxd(z0, z1), z2);
      dbot[k] = dep[k] - bw_mind(bw_mind(z0, z1), z2);
      ux[k] = z0 * a0[k] + z1 * b0[k] + z2 * c0[k];
      uy[k] = z0 * a1[k] + z1 * b1[k] + z2 * c1[k];
      uz[k] = z0 * a2[k] + z1 * b2[k] + z2 * c2[k];
    }
    for (int k = 0; k < n; ++k) {
      double bux = ux[k], buy = uy[k], buz = uz[k];
      ux[k] = R0 * bux + R1 * buy + R2 * buz;
      uy[k] = R3 * bux + R4 * buy + R5 * buz;
      uz[k] = r6 * bux + r7 * buy + r8 * buz;
    }
    /* layers: S(d) = k0 d + Σ_j dk_j max(d - top_j, 0), μ and dS/dd step */
    for (int j = 0; j < nb; ++j) {
      const double tj = m->top[j], dkj = m->dk[j], dmj = m->dmu[j];
      for (int k = 0; k < n; ++k) {
        double dc = bw_maxd(dep[k], 0.0);
        bp->s[k] += dkj * bw_maxd(dc - tj, 0.0);
        bp->mu[k] += dc > tj ? dmj : 0.0;
        kk[k] += dc > tj ? dkj : 0.0;
        strad[k] = (dtop[k] < tj) & (dbot[k] > tj) ? 1.0 : strad[k];
      }
    }
    for (int k = 0; k < n; ++k) {
      int simple = (dtop[k] >= 0.0) & (strad[k] == 0.0);
      slow[i0 + k] = (unsigned char)((simple ^ 1) & (dbot[k] > 0.0));
    }
    for (int k = 0; k < n; ++k) {
      double simple = dtop[k] >= 0.0 ? 1.0 : 0.0;
      simple *= 1.0 - strad[k];
      bp->a[k] = mar[i0 + k] * simple;
      double sh = -kk[k] / (12.0 * bw_maxd(bp->s[k], 1e-200));
      rx[k] += sh * ux[k];
      ry[k] += sh * uy[k];
      rz[k] += sh * uz[k];
    }
    if (c->dist)
      for (int k = 0; k < n; ++k)
        if (bp->a[k] > 0) {
          double pt[3] = {px[k], py[k], pz[k]};
          if (bw_disturbed_query(c->dist, pt)) bp->a[k] *= m->def.disturbed_factor;
        }
    m->law->block(m, bp, n);
    for (int k = 0; k < n; ++k) {
      double fx = bp->fx[k], fy = bp->fy[k], fz = bp->fz[k];
      double qx = bp->qx[k], qy = bp->qy[k], qz = bp->qz[k];
      term[S_MX][k] = ry[k] * fz - rz[k] * fy;
      term[S_MY][k] = rz[k] * fx - rx[k] * fz;
      term[S_MZ][k] = rx[k] * fy - ry[k] * fx;
      term[S_QMX][k] = ry[k] * qz - rz[k] * qy;
      term[S_QMY][k] = rz[k] * qx - rx[k] * qz;
      term[S_QMZ][k] = rx[k] * qy - ry[k] * qx;
      term[S_VOL][k] = -dep[k] * bp->nz[k] * bp->a[k];
    }
    /* lane sums: lane l adds facets l, l + 8, ... in index order */
    const double *src[S_COUNT] = {bp->fx, bp->fy, bp->fz, term[S_MX], term[S_MY], term[S_MZ],
                                  bp->qx, bp->qy, bp->qz, term[S_QMX], term[S_QMY], term[S_QMZ],
                                  bp->a, term[S_VOL], bp->bound};
    for (int q = 0; q < S_COUNT; ++q) {
      const double *restrict t = src[q];
      double *restrict ac = acc[q];
      for (int k0 = 0; k0 < n; k0 += BW_MESH_BLOCK)
        for (int l = 0; l < BW_MESH_BLOCK; ++l) ac[l] += t[k0 + l];
    }
    if (ff) {
      int kend = mesh->nfacet - i0 < BW_B ? mesh->nfacet - i0 : BW_B;
      for (int k = 0; k < kend; ++k) {
        ff[3 * (i0 + k)] = bp->fx[k];
        ff[3 * (i0 + k) + 1] = bp->fy[k];
        ff[3 * (i0 + k) + 2] = bp->fz[k];
      }
    }
  }
  /* lanes merged in a fixed order */
  for (int s = 0; s < S_COUNT; ++s) {
    double t = 0;
    for (int k = 0; k < BW_MESH_BLOCK; ++k) t += acc[s][k];
    sums[s] = t;
  }
  int nclip = 0;
  for (int i = 0; i < mesh->nfacet; ++i) {
    if (!slow[i]) continue;
    ++nclip;
    double p[3][3], n[3];
    for (int q = 0; q < 3; ++q) {
      const double *b = mesh->vert + 3 * mesh->tri[3 * i + q];
      for (int r = 0; r < 3; ++r)
        p[q][r] = R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2] + P[r];
    }
    for (int r = 0; r < 3; ++r)
      n[r] = R[3 * r] * mesh->nx[i] + R[3 * r + 1] * mesh->ny[i] + R[3 * r + 2] * mesh->nz[i];
    double f[3];
    slow_facet(c, &sc->one, (const double(*)[3])p, n, sums, f);
    if (ff)
      for (int r = 0; r < 3; ++r) ff[3 * i + r] = f[r];
  }
  return nclip;
}

static int all_finite(const double *x, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}

bw_status bw_medium_eval(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                         const bw_pose *pose, const bw_twist *twist, const double ref_m[3],
                         bw_disturbed *disturbed, unsigned flags, double *facet_force_n,
                         bw_medium_result *out, char *err, size_t errlen) {
  if (!m || !m->law || !mesh || !work || !pose || !ref_m || !out)
    return bw_errorf(BW_EINPUT, err, errlen, "medium eval: a required argument is NULL");
  if (work->cap < mesh->nfacet_pad)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium eval: workspace serves %d facets, mesh has %d (make it for this mesh)",
                     work->cap, mesh->nfacet_pad);
  if (!all_finite(pose->pos_m, 3) || !all_finite(pose->rot, 9) || !all_finite(ref_m, 3) ||
      (twist && (!all_finite(twist->v_m_s, 3) || !all_finite(twist->w_rad_s, 3))))
    return bw_errorf(BW_EINPUT, err, errlen, "medium eval: pose, twist or reference point is not finite");
  static const double zero[3] = {0, 0, 0};
  eval_ctx c = {m, twist ? twist->v_m_s : zero, twist ? twist->w_rad_s : zero, ref_m,
                m->def.disturbed_factor != 1.0 ? disturbed : NULL};
  double s[S_COUNT];
  memset(out, 0, sizeof *out);
  out->nclipped = eval_once(&c, mesh, work, pose, facet_force_n, s);
  for (int k = 0; k < 3; ++k) {
    out->force_n[k] = s[S_FX + k];
    out->moment_nm[k] = s[S_MX + k];
    out->pressure_force_n[k] = s[S_FX + k] - s[S_QX + k];
    out->pressure_moment_nm[k] = s[S_MX + k] - s[S_QMX + k];
  }
  out->buried_area_m2 = s[S_AREA];
  out->buried_volume_m3 = s[S_VOL];
  out->friction_bound_n = s[S_BOUND];
  if (m->def.law == BW_LAW_PAPER) {
    out->axial_fwd_n = out->axial_back_n = s[S_BOUND];
  } else if (flags & BW_EVAL_AXIAL) {
    /* rate-independent law: the drag of unit axial motion, forward and back */
    const double *R = pose->rot;
    double e[3] = {R[0], R[3], R[6]};
    for (int dir = 0; dir < 2; ++dir) {
      double sg = dir == 0 ? 1.0 : -1.0, va[3] = {sg * e[0], sg * e[1], sg * e[2]};
      eval_ctx ca = {m, va, zero, ref_m, c.dist};
      double sa[S_COUNT];
      eval_once(&ca, mesh, work, pose, NULL, sa);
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
  }
  return BW_OK;
}
