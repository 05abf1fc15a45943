/* media/media_internal.h — what the kernel and the stress laws share.
 *
 * The kernel works in the body frame: the mesh arrays are already there, so
 * only the pose, twist and reference point are transformed, once per call. The
 * world's vertical in the body frame is g = Rᵀ e_z (R's third row), so a body
 * point x lies at depth d(x) = d_ref - g·(x - ρ) with ρ the reference point;
 * the velocity field is v(x) = V + Ω × (x - ρ). A law sees body-frame normals
 * and velocities and g; the sums are rotated to the world at the end. */
#ifndef BW_MEDIA_INTERNAL_H
#define BW_MEDIA_INTERNAL_H

#include "media.h"

/* facets per chunk handed through the fast loop: long enough for the loop
 * vectoriser, short enough that the per-facet terms (16 rows, 16 KB) and the
 * re-checked facets' blocks stay in L1 beside the mesh data streaming in
 * (256 took 32 KB for the terms alone; 128 made the partly buried path
 * about 13 % faster). The sums do not depend on it (lanes, index order). */
#define BW_B 128

/* max / min as a compare-and-select: libm's fmax/fmin are calls (their NaN
 * rules keep gcc from inlining them) and would stop the loops vectorising */
static inline double bw_maxd(double a, double b) { return a > b ? a : b; }
static inline double bw_mind(double a, double b) { return a < b ? a : b; }

/* The fast loops are also compiled for AVX2 and AVX-512 and the best one for
 * the running CPU is picked when the library is loaded (GCC's function
 * multiversioning): the default build stays runnable on any x86-64, with
 * the SSE2 loop as the fallback. Every clone does the same IEEE operations in
 * the same order per facet (no contraction into FMA under -std=c11, no
 * reassociation), so results are bit-identical whichever one runs. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__) && \
    !defined(BW_NO_CLONES)
#define BW_KERNEL_CLONES __attribute__((target_clones("default", "avx2", "avx512f")))
#else
#define BW_KERNEL_CLONES
#endif

/* "these loop iterations do not depend on each other", for GCC's vectoriser
 * (the release build). clang gets nothing: its assume_safety pragma is a
 * demand that warns wherever it cannot be met (the fuzz harnesses build
 * with clang and sanitizers, where it cannot) */
#if defined(__GNUC__) && !defined(__clang__)
#define BW_IVDEP _Pragma("GCC ivdep")
#else
#define BW_IVDEP
#endif

/* one evaluation's constants, body frame (see the header comment) */
typedef struct {
  const bw_medium *m;
  double g[3];   /* world +z, body frame, 1                                   */
  double ag[3];  /* |g| componentwise                                         */
  double ex[3];  /* world +x, body frame (horizontal), 1: RFT's fallback e2   */
  double rho[3]; /* reference point, body frame, m                            */
  double v[3];   /* velocity of the reference point, body frame, m/s          */
  double w[3];   /* angular velocity, body frame, rad/s                       */
  double dref;   /* depth of the reference point, m (negative above)          */
  double hpos;   /* world height of the body origin, m                        */
  double k0, mu0; /* the top layer's stress gradient (Pa/m) and friction, 1  */
  double ieps;   /* paper: 1 / slip_eps_m_s, s/m                             */
  double sinv;   /* rft: 1 / sin(rft_smooth_rad) (bw_medium.smooth_inv)       */
  double ay;     /* rft: tangential coefficient α_y, N/cm^3 (def.rft_alpha_y)  */
  double ob0, ob1; /* rft: overburden A0, A1, N/cm^3 (def.rft_overburden, _nz) */
  bw_rft_coeffs cf; /* rft: α_z, α_x coefficients, N/cm^3 (def.rft_coeffs)   */
  int nb;        /* layer tops (m->nbound)                                    */
} bw_kframe;

/* the mesh arrays the fast path reads, copied out of the bw_mesh so that the
 * loop sees plain non-aliasing pointers (no reload after each store) */
typedef struct {
  const double *restrict cx, *restrict cy, *restrict cz;
  const double *restrict nx, *restrict ny, *restrict nz;
  const double *restrict area, *restrict fac;
  const double *restrict extx, *restrict exty, *restrict extz;
  const double *restrict sxx, *restrict syy, *restrict szz;
  const double *restrict sxy, *restrict sxz, *restrict syz;
  const double *restrict t0x, *restrict t0y, *restrict t0z;
  const double *restrict t1x, *restrict t1y, *restrict t1z;
} bw_kmesh;

static inline bw_kmesh bw_kmesh_of(const bw_mesh *mesh, const double *fac) {
  bw_kmesh k = {mesh->cx, mesh->cy, mesh->cz, mesh->nx, mesh->ny, mesh->nz, mesh->area,
                fac, mesh->extx, mesh->exty, mesh->extz, mesh->sxx, mesh->syy, mesh->szz, mesh->sxy, mesh->sxz,
                mesh->syz, mesh->t0x, mesh->t0y, mesh->t0z, mesh->t1x, mesh->t1y, mesh->t1z};
  return k;
}

/* per-facet summands, one chunk; lane-summed by the kernel */
enum { S_FX, S_FY, S_FZ, S_MX, S_MY, S_MZ, S_AREA, S_VOL,
       S_QX, S_QY, S_QZ, S_QMX, S_QMY, S_QMZ, S_BOUND, /* friction summands */
       S_CAND, /* not a sum: the flag of facets to re-check */
       S_COUNT };

typedef struct {
  double t[S_COUNT][BW_B];
} bw_kterms;

/* the geometry of one facet on the fast path (buried inside one layer, the
 * stress linear over it): what a law needs, and the lever arm of its force */
typedef struct {
  double nx, ny, nz; /* unit outward normal, body frame                      */
  double vx, vy, vz; /* velocity at the centroid, body frame, m/s            */
  double p;          /* S(d) A: normal stress scale times loaded area, N     */
  double mu;         /* friction coefficient at the centroid, 1              */
  double lx, ly, lz; /* centre of pressure - ρ, body frame, m                */
  double area;       /* loaded area, m^2 (0 off the fast path)               */
  double vol;        /* -d n_z A: this facet's share of the buried volume    */
  double cand;       /* 1 if the facet may need clipping (checked exactly later) */
  double tol;        /* the leading test's rounding bound on n·v, m/s:
                        Σ_k |t_k·v| (bw_mesh.t0x ...)                        */
} bw_kgeo;

/* Fast-path geometry of facet i; nb: layer tops to account for (0 or
 * fr->nb: a constant 0 lets the compiler drop the layer loop); mesh->fac
 * holds the stress factor per facet (disturbed soil), 1 elsewhere. trust: the caller has
 * checked exactly that the facet lies inside one layer.
 * A facet whose bounding box (half-extents ext) lies inside one layer is on the
 * fast path; one that might touch the surface or a layer top gets area 0 and
 * cand = 1 (the kernel re-checks it exactly; most are then still fast).
 * Centre of pressure of a stress linear in depth over a triangle: centroid +
 * Σ_k (S_k - S̄) δ_k / (12 S̄) with δ_k the vertex offsets, S_k - S̄ = -K g·δ_k,
 * i.e. centroid - K/(12 S̄) M g with M = Σ_k δ_k δ_kᵀ (precomputed per facet). */
static inline void bw_kgeom(const bw_kframe *fr, const bw_kmesh *mesh, int i, int nb, int trust,
                            bw_kgeo *o) {
  const bw_medium *m = fr->m;
  const double g0 = fr->g[0], g1 = fr->g[1], g2 = fr->g[2];
  double rx = mesh->cx[i] - fr->rho[0], ry = mesh->cy[i] - fr->rho[1],
         rz = mesh->cz[i] - fr->rho[2];
  double d = fr->dref - (g0 * rx + g1 * ry + g2 * rz);
  /* the facet's vertices lie within ±rad of the centroid's depth */
  double rad = fr->ag[0] * mesh->extx[i] + fr->ag[1] * mesh->exty[i] + fr->ag[2] * mesh->extz[i];
  double dc = bw_maxd(d, 0.0);
  double s = fr->k0 * dc, mu = fr->mu0, kk = fr->k0;
  /* the facet is certainly buried in one layer if its box is */
  double inside = d - rad >= 0.0 ? 1.0 : 0.0;
  for (int j = 0; j < nb; ++j) {
    const double tj = m->top[j];
    s += m->dk[j] * bw_maxd(dc - tj, 0.0);
    mu += dc > tj ? m->dmu[j] : 0.0;
    kk += dc > tj ? m->dk[j] : 0.0;
    inside = ((d - rad < tj) & (d + rad > tj)) ? 0.0 : inside;
  }
  inside = trust ? 1.0 : inside;
  o->cand = ((d + rad > 0.0) & (inside == 0.0)) ? 1.0 : 0.0;
  double a = mesh->area[i] * mesh->fac[i] * inside;
  o->nx = mesh->nx[i];
  o->ny = mesh->ny[i];
  o->nz = mesh->nz[i];
  o->vx = fr->v[0] + fr->w[1] * rz - fr->w[2] * ry;
  o->vy = fr->v[1] + fr->w[2] * rx - fr->w[0] * rz;
  o->vz = fr->v[2] + fr->w[0] * ry - fr->w[1] * rx;
  {
    double a0 = mesh->t0x[i] * o->vx + mesh->t0y[i] * o->vy + mesh->t0z[i] * o->vz;
    double a1 = mesh->t1x[i] * o->vx + mesh->t1y[i] * o->vy + mesh->t1z[i] * o->vz;
    o->tol = fabs(a0) + fabs(a1) + fabs(a0 + a1);
  }
  double ux = mesh->sxx[i] * g0 + mesh->sxy[i] * g1 + mesh->sxz[i] * g2;
  double uy = mesh->sxy[i] * g0 + mesh->syy[i] * g1 + mesh->syz[i] * g2;
  double uz = mesh->sxz[i] * g0 + mesh->syz[i] * g1 + mesh->szz[i] * g2;
  double sh = -kk / (12.0 * bw_maxd(s, 1e-200));
  o->lx = rx + sh * ux;
  o->ly = ry + sh * uy;
  o->lz = rz + sh * uz;
  o->p = s * a;
  o->mu = mu;
  o->area = a;
  o->vol = -d * (g0 * o->nx + g1 * o->ny + g2 * o->nz) * a;
}

/* the summands of facet k of a chunk: force f, its kinetic-friction part q
 * (written only when fric), friction bound */
static inline void bw_kstore(bw_kterms *restrict T, int k, const bw_kgeo *o, const double f[3],
                             const double q[3], double bound, int fric) {
  double (*restrict t)[BW_B] = T->t;
  t[S_FX][k] = f[0];
  t[S_FY][k] = f[1];
  t[S_FZ][k] = f[2];
  t[S_MX][k] = o->ly * f[2] - o->lz * f[1];
  t[S_MY][k] = o->lz * f[0] - o->lx * f[2];
  t[S_MZ][k] = o->lx * f[1] - o->ly * f[0];
  t[S_AREA][k] = o->area;
  t[S_VOL][k] = o->vol;
  t[S_CAND][k] = o->cand;
  if (fric) {
    t[S_QX][k] = q[0];
    t[S_QY][k] = q[1];
    t[S_QZ][k] = q[2];
    t[S_QMX][k] = o->ly * q[2] - o->lz * q[1];
    t[S_QMY][k] = o->lz * q[0] - o->lx * q[2];
    t[S_QMZ][k] = o->lx * q[1] - o->ly * q[0];
    t[S_BOUND][k] = bound;
  }
}

/* The fast loop of a law over facets i0 .. i0+n-1 into T: FACET(fr, const
 * bw_kgeo *, f, q, &bound) is the law's per-facet rule (static inline, no
 * branches), FRIC whether it has friction, NB the layer count (0 or fr->nb).
 * A macro so that each law's rule is inlined into one loop that vectorises. */
#define BW_KERNEL_LOOP(FACET, FRIC, NB)                                                   \
  {                                                                                       \
    const bw_kframe F_ = *fr;                                                             \
    const bw_kmesh K_ = bw_kmesh_of(mesh, fac);                                           \
    BW_IVDEP /* T (scratch) never overlaps the mesh arrays */                          \
    for (int k = 0; k < n; ++k) {                                                         \
      bw_kgeo o_;                                                                         \
      double f_[3], q_[3] = {0.0, 0.0, 0.0}, b_ = 0.0;                                    \
      bw_kgeom(&F_, &K_, i0 + k, (NB), 0, &o_);                                           \
      FACET(&F_, &o_, f_, q_, &b_);                                                       \
      bw_kstore(T, k, &o_, f_, q_, b_, (FRIC));                                           \
    }                                                                                     \
  }

/* the geometry of up to BW_B facets or clipped facet parts, structure of
 * arrays (the fields of bw_kgeo) */
typedef struct {
  double nx[BW_B], ny[BW_B], nz[BW_B], vx[BW_B], vy[BW_B], vz[BW_B];
  double p[BW_B], mu[BW_B], lx[BW_B], ly[BW_B], lz[BW_B], area[BW_B], vol[BW_B];
  double tol[BW_B];
  /* the point whose velocity is vx, vy, vz, relative to ρ (the centroid of
   * the facet or of its buried part): kept so that further twists can refill
   * the velocities without redoing the geometry */
  double rx[BW_B], ry[BW_B], rz[BW_B];
} bw_kgeo_block;

/* A law's rule over geometries 0 .. n-1 of G into T (as BW_KERNEL_LOOP) */
#define BW_KERNEL_BLOCK(FACET, FRIC)                                                      \
  {                                                                                       \
  const bw_kframe F_ = *fr; /* a local copy: no store can change it */                   \
  BW_IVDEP /* T and G are separate parts of the workspace */                         \
  for (int k = 0; k < n; ++k) {                                                           \
    const bw_kgeo o_ = {G->nx[k], G->ny[k], G->nz[k], G->vx[k], G->vy[k], G->vz[k],       \
                        G->p[k],  G->mu[k], G->lx[k], G->ly[k], G->lz[k], G->area[k],     \
                        G->vol[k], 0.0,     G->tol[k]};                                   \
    double f_[3], q_[3] = {0.0, 0.0, 0.0}, b_ = 0.0;                                      \
    FACET(&F_, &o_, f_, q_, &b_);                                                         \
    bw_kstore(T, k, &o_, f_, q_, b_, (FRIC));                                             \
  }                                                                                       \
  }

/* one stress law: a row of the law table (media.h's BW_MEDIUM_LAWS) */
typedef struct bw_law {
  const char *name;
  /* stress-scale gradient of a layer, N/m^3: S grows by this per metre depth */
  double (*gradient)(double density_kg_m3, double gamma, double rft_zeta,
                     double gravity_m_s2);
  int friction; /* 1 if the law writes the friction summands (S_QX .. S_BOUND) */
  /* the fast loop over facets i0 .. i0+n-1 (n <= BW_B) of a mesh into T */
  void (*fast)(const bw_kframe *fr, const bw_mesh *mesh, const double *fac, int i0, int n,
               bw_kterms *restrict T);
  /* the same rule over n <= BW_B given geometries */
  void (*block)(const bw_kframe *fr, const bw_kgeo_block *G, int n, bw_kterms *restrict T);
  /* one facet or clipped polygon given its geometry (same rule as fast) */
  void (*one)(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3], double *bound);
} bw_law;

#define BW_LAW_DECL(id, name, table) extern const bw_law table;
BW_MEDIUM_LAWS(BW_LAW_DECL)
#undef BW_LAW_DECL

#endif
