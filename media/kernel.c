/* media/kernel.c — facets to world, depth to stress, stress law to per-facet
 * force, forces to the resultant wrench and the stick/slip bounds.
 *
 * The fast path takes blocks of BW_B facets whose three vertices are buried
 * inside one layer; it is branch-free so it vectorises, and sums into BW_B lanes
 * merged in a fixed order, so the result is deterministic. The rest (facets near
 * the surface or a layer top) are clipped to each layer's slab and integrated
 * exactly: the stress is linear in depth within a slab and a facet is planar, so
 * the integral is the stress at the polygon's centroid times its area. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "media_internal.h"

enum { S_FX, S_FY, S_FZ, S_MX, S_MY, S_MZ, S_QX, S_QY, S_QZ, S_QMX, S_QMY, S_QMZ,
       S_AREA, S_VOL, S_BOUND, S_COUNT };

bw_status bw_medium_work_init(bw_medium_work *w, const bw_mesh *mesh, char *err,
                              size_t errlen) {
  memset(w, 0, sizeof *w);
  w->slow = calloc((size_t)mesh->nfacet_pad + 1, 1);
  if (!w->slow)
    return bw_errorf(BW_ENOMEM, err, errlen, "medium: out of memory for %d facets",
                     mesh->nfacet_pad);
  w->cap = mesh->nfacet_pad;
  return BW_OK;
}

void bw_medium_work_free(bw_medium_work *w) {
  if (!w) return;
  free(w->slow);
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
static void slow_facet(const eval_ctx *c, const double p[3][3], const double n[3],
                       double sums[S_COUNT], double f_out[3]) {
  const bw_medium *m = c->m;
  const double surf = m->def.surface_z_m;
  double zmin = fmin(fmin(p[0][2], p[1][2]), p[2][2]);
  double zmax = fmax(fmax(p[0][2], p[1][2]), p[2][2]);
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
    bw_facet_block blk;
    blk.nx[0] = n[0];
    blk.ny[0] = n[1];
    blk.nz[0] = n[2];
    blk.vx[0] = c->v[0] + c->w[1] * r[2] - c->w[2] * r[1];
    blk.vy[0] = c->v[1] + c->w[2] * r[0] - c->w[0] * r[2];
    blk.vz[0] = c->v[2] + c->w[0] * r[1] - c->w[1] * r[0];
    blk.s[0] = bw_medium_stress_scale(m, d);
    blk.mu[0] = slab_mu(m, j);
    blk.a[0] = area;
    if (c->dist && bw_disturbed_query(c->dist, cen)) blk.a[0] *= m->def.disturbed_factor;
    m->law->block(m, &blk, 1);
    double f[3] = {blk.fx[0], blk.fy[0], blk.fz[0]}, q[3] = {blk.qx[0], blk.qy[0], blk.qz[0]};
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
    sums[S_BOUND] += blk.bound[0];
    for (int k = 0; k < 3; ++k) f_out[k] += f[k];
  }
}

static int eval_once(const eval_ctx *c, const bw_mesh *mesh, bw_medium_work *work,
                     const bw_pose *pose, double *ff, double sums[S_COUNT]) {
  const bw_medium *m = c->m;
  const double *R = pose->rot, *P = pose->pos_m;
  const double surf = m->def.surface_z_m;
  const double *v = c->v, *w = c->w, *ref = c->ref;
  const int nb = m->nbound;
  double acc[S_COUNT][BW_B];
  memset(acc, 0, sizeof acc);
  bw_facet_block blk;
  double px[BW_B], py[BW_B], pz[BW_B];  /* centroid, world */
  double rx[BW_B], ry[BW_B], rz[BW_B];  /* centre of pressure - ref, world */
  double dep[BW_B];
  /* the world's vertical in the body frame: the depth gradient along a facet */
  const double r6 = R[6], r7 = R[7], r8 = R[8];
  const double *vo[9];
  for (int q = 0; q < 9; ++q) vo[q] = mesh->voff + (size_t)q * (size_t)mesh->nfacet_pad;
  unsigned char *slow = work->slow;
  for (int i0 = 0; i0 < mesh->nfacet_pad; i0 += BW_B) {
    for (int k = 0; k < BW_B; ++k) {
      int i = i0 + k;
      double bx = mesh->cx[i], by = mesh->cy[i], bz = mesh->cz[i];
      double cx = R[0] * bx + R[1] * by + R[2] * bz + P[0];
      double cy = R[3] * bx + R[4] * by + R[5] * bz + P[1];
      double cz = R[6] * bx + R[7] * by + R[8] * bz + P[2];
      double nx = mesh->nx[i], ny = mesh->ny[i], nz = mesh->nz[i];
      blk.nx[k] = R[0] * nx + R[1] * ny + R[2] * nz;
      blk.ny[k] = R[3] * nx + R[4] * ny + R[5] * nz;
      blk.nz[k] = R[6] * nx + R[7] * ny + R[8] * nz;
      /* vertex heights above the centroid, world: the facet's exact depth range */
      double z0 = r6 * vo[0][i] + r7 * vo[1][i] + r8 * vo[2][i];
      double z1 = r6 * vo[3][i] + r7 * vo[4][i] + r8 * vo[5][i];
      double z2 = r6 * vo[6][i] + r7 * vo[7][i] + r8 * vo[8][i];
      double d = surf - cz;
      double dtop = d - fmax(fmax(z0, z1), z2), dbot = d - fmin(fmin(z0, z1), z2);
      /* branch-free depth clamp and layer sums */
      double dc = fmax(d, 0.0);
      double s = m->k0 * dc, mu = m->mu0, kk = m->k0;
      int straddle = 0;
      for (int j = 0; j < nb; ++j) {
        s += m->dk[j] * fmax(dc - m->top[j], 0.0);
        mu += dc > m->top[j] ? m->dmu[j] : 0.0;
        kk += dc > m->top[j] ? m->dk[j] : 0.0;
        straddle |= (dtop < m->top[j]) & (dbot > m->top[j]);
      }
      int simple = (dtop >= 0.0) & !straddle;
      slow[i] = (unsigned char)(!simple & (dbot > 0.0));
      blk.s[k] = s;
      blk.mu[k] = mu;
      blk.a[k] = simple ? mesh->area[i] : 0.0;
      double ox = cx - ref[0], oy = cy - ref[1], oz = cz - ref[2];
      px[k] = cx;
      py[k] = cy;
      pz[k] = cz;
      /* centre of pressure of a stress linear in depth: centroid +
       * Σ_k (S_k - S̄)(x_k - x̄) / (12 S̄), with S_k - S̄ = -kk (z_k - z̄):
       * in the body frame u = Σ_k z_k δ_k, then rotated */
      double ux = z0 * vo[0][i] + z1 * vo[3][i] + z2 * vo[6][i];
      double uy = z0 * vo[1][i] + z1 * vo[4][i] + z2 * vo[7][i];
      double uz = z0 * vo[2][i] + z1 * vo[5][i] + z2 * vo[8][i];
      double sh = -kk / (12.0 * fmax(s, 1e-200));
      rx[k] = ox + sh * (R[0] * ux + R[1] * uy + R[2] * uz);
      ry[k] = oy + sh * (R[3] * ux + R[4] * uy + R[5] * uz);
      rz[k] = oz + sh * (R[6] * ux + R[7] * uy + R[8] * uz);
      dep[k] = d;
      blk.vx[k] = v[0] + w[1] * oz - w[2] * oy;
      blk.vy[k] = v[1] + w[2] * ox - w[0] * oz;
      blk.vz[k] = v[2] + w[0] * oy - w[1] * ox;
    }
    if (c->dist)
      for (int k = 0; k < BW_B; ++k)
        if (blk.a[k] > 0) {
          double pt[3] = {px[k], py[k], pz[k]};
          if (bw_disturbed_query(c->dist, pt)) blk.a[k] *= m->def.disturbed_factor;
        }
    m->law->block(m, &blk, BW_B);
    for (int k = 0; k < BW_B; ++k) {
      double fx = blk.fx[k], fy = blk.fy[k], fz = blk.fz[k];
      double qx = blk.qx[k], qy = blk.qy[k], qz = blk.qz[k];
      acc[S_FX][k] += fx;
      acc[S_FY][k] += fy;
      acc[S_FZ][k] += fz;
      acc[S_MX][k] += ry[k] * fz - rz[k] * fy;
      acc[S_MY][k] += rz[k] * fx - rx[k] * fz;
      acc[S_MZ][k] += rx[k] * fy - ry[k] * fx;
      acc[S_QX][k] += qx;
      acc[S_QY][k] += qy;
      acc[S_QZ][k] += qz;
      acc[S_QMX][k] += ry[k] * qz - rz[k] * qy;
      acc[S_QMY][k] += rz[k] * qx - rx[k] * qz;
      acc[S_QMZ][k] += rx[k] * qy - ry[k] * qx;
      acc[S_AREA][k] += blk.a[k];
      acc[S_VOL][k] += -dep[k] * blk.nz[k] * blk.a[k];
      acc[S_BOUND][k] += blk.bound[k];
    }
    if (ff) {
      int kend = mesh->nfacet - i0 < BW_B ? mesh->nfacet - i0 : BW_B;
      for (int k = 0; k < kend; ++k) {
        ff[3 * (i0 + k)] = blk.fx[k];
        ff[3 * (i0 + k) + 1] = blk.fy[k];
        ff[3 * (i0 + k) + 2] = blk.fz[k];
      }
    }
  }
  /* lanes merged in a fixed order */
  for (int s = 0; s < S_COUNT; ++s) {
    double t = 0;
    for (int k = 0; k < BW_B; ++k) t += acc[s][k];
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
    slow_facet(c, (const double(*)[3])p, n, sums, f);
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
