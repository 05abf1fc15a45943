/* media/law_rft.c — granular resistive force theory.
 * Coefficients: Li, Zhang & Goldman, "A terradynamics of legged locomotion on
 * granular media", Science 339 (2013), generic Fourier fit (N/cm^3, ζ = 1):
 *   α_z = A00 + A10 cos 2β + B11 sin(2β+γ) + B01 sin γ + B-11 sin(-2β+γ)
 *   α_x = C11 cos(2β+γ) + C01 cos γ + C-11 cos(-2β+γ) + D10 sin 2β
 * (the C-11 term is a cosine), γ > 0 meaning downward motion; only leading
 * facets (n·v > 0) are loaded, unless the overburden on the others is set
 * (medium.rft_overburden: media.h, docs/medium.md).
 * 3D: Treers, Cao & Stuart, RA-L 2021 — per facet e2 = normalised horizontal
 * part of n (of v̂ if n is vertical), e1 = e2 × z; v̂ = v1 e1 + v23 with v23 in
 * the vertical plane containing the normal;
 *   F / (ζ d A) = -f1(|v1|) α_y sgn(v1) e1 - f23(|v23|) α_x e2 + f23(|v23|) α_z z
 * with α_y = medium.rft_alpha_y (default α_x(0, 0) = 0.136 of Li's fit;
 * Treers et al.'s public code uses 0.2035), mirrored (e2 -> -e2, β -> -β, γ -> π - γ) when v23
 * points against e2. Weights: plain superposition f1 = f23 = x by default, or
 * the paper's fitted f1, f23 (medium.rft_weights). For facets within
 * BW_RFT_FLAT_RAD of the horizontal the vertical plane blends into the
 * velocity's (rft_rule), so that the law is continuous in the facet's
 * orientation. */
#include <math.h>

#include "media_internal.h"

bw_rft_coeffs bw_rft_coeffs_li2013(void) {
  bw_rft_coeffs c = {0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088};
  return c;
}

double bw_rft_coeffs_alpha_z(const bw_rft_coeffs *c, double beta, double gamma) {
  return c->a00 + c->a10 * cos(2 * beta) + c->b11 * sin(2 * beta + gamma) +
         c->b01 * sin(gamma) + c->bm11 * sin(-2 * beta + gamma);
}

double bw_rft_coeffs_alpha_x(const bw_rft_coeffs *c, double beta, double gamma) {
  return c->c11 * cos(2 * beta + gamma) + c->c01 * cos(gamma) + c->cm11 * cos(-2 * beta + gamma) +
         c->d10 * sin(2 * beta);
}

double bw_rft_alpha_z(double beta, double gamma) {
  const bw_rft_coeffs c = bw_rft_coeffs_li2013();
  return bw_rft_coeffs_alpha_z(&c, beta, gamma);
}

double bw_rft_alpha_x(double beta, double gamma) {
  const bw_rft_coeffs c = bw_rft_coeffs_li2013();
  return bw_rft_coeffs_alpha_x(&c, beta, gamma);
}

/* the per-facet rule is inlined into every loop that calls it: out of line
 * (GCC's size limits, with the three fused loops of rft_fast) a call per
 * facet stops the loop vectorising */
#if defined(__GNUC__)
#define BW_KINLINE __attribute__((always_inline))
#else
#define BW_KINLINE
#endif

static double rft_gradient(double rho, double gamma, double zeta, double g) {
  (void)rho;
  (void)gamma;
  (void)g;
  return zeta * 1e6; /* α in N/cm^3 = 1e6 N/m^3 per unit coefficient */
}

/* Treers et al.'s fitted weights */
static inline double f1_fit(double x) {
  return 0.440850 * (tanh(3.622640 * x - 1.609108) + tanh(1.609108)) / 0.832325;
}
static inline double f23_fit(double x) {
  return 1.993927 * (atanh(1.611468 * x - 0.973746) + atanh(0.973746)) / 5.810836;
}

/* The force of one facet for the vertical plane spanned by the world's
 * vertical g and the horizontal direction h (unnormalised, |h|² = h2):
 * the published rule normalises v, e2 and v23; here the unit vectors are
 * never formed. With X = h × g (so e1 = X / H, H = |h|), S = |v|, b = v·h,
 * z = v·g, y = v·X:
 *   v̂·e1 = y / (S H), v̂·e2 = b / (S H), v23 = W / (S H), W = sqrt(b² + z² H²),
 *   cos γ = |b| / W, sin γ = -z H / W, n·e2 = sgn(b) (n·h) / H,
 * so two square roots and one division (1/(SH) and 1/W from 1/(SH·W)) do.
 * The angles enter only through cos/sin of 2β and γ, so no atan2 is needed:
 * β = atan2(n_z, n·e2) + π/2 gives cos 2β = n_z² - (n·e2)², sin 2β = -2 n_z (n·e2).
 * The result depends on the line of h only (h -> -h mirrors e1 and e2 back).
 * c: the facet's stress scale times its leading weight, N. */
BW_KINLINE static inline void rft_plane(const bw_kframe *fr, const bw_kgeo *o, double hx,
                                        double hy, double hz, double h2, double s, double z,
                                        double nzw, double c, double f[3], double F1(double),
                                        double F23(double)) {
  const double g0 = fr->g[0], g1 = fr->g[1], g2 = fr->g[2];
  const double vx = o->vx, vy = o->vy, vz = o->vz;
  double Xx = hy * g2 - hz * g1, Xy = hz * g0 - hx * g2, Xz = hx * g1 - hy * g0;
  double y = vx * Xx + vy * Xy + vz * Xz, b = vx * hx + vy * hy + vz * hz;
  double nh = o->nx * hx + o->ny * hy + o->nz * hz;
  double H = sqrt(h2), SH = bw_maxd(s * H, 1e-150);
  double W = bw_maxd(sqrt(b * b + z * z * h2), 1e-150);
  double inv = 1.0 / (SH * W), iSH = W * inv, iW = SH * inv;
  double v1 = y * iSH, v23 = W * iSH;
  double sg = copysign(1.0, b); /* mirror so v23 runs along +e2 */
  double cg = fabs(b) * iW, sgm = -z * H * iW; /* cos γ, sin γ (γ > 0 down) */
  double iH = iSH * s;                         /* 1/H = S / (S H) */
  double ne2 = sg * nh * iH;                   /* n·e2 */
  double c2b = nzw * nzw - ne2 * ne2, s2b = -2.0 * nzw * ne2;
  const bw_rft_coeffs *cf = &fr->cf;
  double az = cf->a00 + cf->a10 * c2b + cf->b11 * (s2b * cg + c2b * sgm) + cf->b01 * sgm +
              cf->bm11 * (c2b * sgm - s2b * cg);
  double ax = cf->c11 * (c2b * cg - s2b * sgm) + cf->c01 * cg + cf->cm11 * (c2b * cg + s2b * sgm) +
              cf->d10 * s2b;
  double w1 = F1(fabs(v1)), w23 = F23(v23);
  /* F = c (-w1 α_y sgn(v1) e1 - w23 α_x e2 + w23 α_z z), e1 = X/H, e2 = sg h/H */
  double k1 = -c * w1 * fr->ay * copysign(1.0, v1) * iH, k2 = -c * w23 * ax * sg * iH,
         k3 = c * w23 * az;
  f[0] = k1 * Xx + k2 * hx + k3 * g0;
  f[1] = k1 * Xy + k2 * hy + k3 * g1;
  f[2] = k1 * Xz + k2 * hz + k3 * g2;
}

/* One facet, body frame: the world's vertical is g; F1, F23 are the weights.
 * The vertical plane of the 3D rule is the normal's (e2 along the horizontal
 * part h of n). For a horizontal facet that plane is undefined (h = 0) and
 * the limit of the normal's plane depends on the side from which n reaches
 * the vertical, so the rule as published jumps there; a horizontal plate's
 * natural plane is the velocity's (2D RFT: the plate dragged in its plane of
 * motion; e2 along the horizontal part u of v). No single choice of plane is
 * continuous in both n and v near the vertical, so the force is a blend of
 * the two planes' forces,
 *   F = w F(h) + (1 - w) F(u),  w = t / (t + (1 - t) |u|²/|v|²),
 *   t = smoothstep(|h| / sin BW_RFT_FLAT_RAD),
 * which is the normal's plane (w = 1) wherever the facet is tilted by more
 * than BW_RFT_FLAT_RAD, the velocity's plane (w = 0) for a horizontal facet
 * whatever the rounding of its normal, and the normal's again as the motion
 * turns vertical (where the velocity's plane is undefined). At a horizontal
 * facet moving vertically both planes give the same force, so F is
 * continuous everywhere. A degenerate h or u (a weight of 0 up to rounding)
 * takes the frame's world x. */
BW_KINLINE static inline void rft_rule(const bw_kframe *fr, const bw_kgeo *o, double f[3],
                                       double F1(double), double F23(double), int OB) {
  const double sinv = fr->sinv;
  const double g0 = fr->g[0], g1 = fr->g[1], g2 = fr->g[2];
  const double nx = o->nx, ny = o->ny, nz = o->nz;
  const double vx = o->vx, vy = o->vy, vz = o->vz;
  double nzw = g0 * nx + g1 * ny + g2 * nz, z = g0 * vx + g1 * vy + g2 * vz;
  double s2 = vx * vx + vy * vy + vz * vz, s = sqrt(s2);
  double hx = nx - nzw * g0, hy = ny - nzw * g1, hz = nz - nzw * g2;
  double ux = vx - z * g0, uy = vy - z * g1, uz = vz - z * g2;
  double h2 = hx * hx + hy * hy + hz * hz, u2 = ux * ux + uy * uy + uz * uz;
  int hdeg = h2 < 1e-24, udeg = u2 < 1e-24 * s2;
  hx = hdeg ? fr->ex[0] : hx, hy = hdeg ? fr->ex[1] : hy, hz = hdeg ? fr->ex[2] : hz;
  h2 = hdeg ? 1.0 : h2;
  ux = udeg ? fr->ex[0] : ux, uy = udeg ? fr->ex[1] : uy, uz = udeg ? fr->ex[2] : uz;
  double r = udeg ? 0.0 : u2 / bw_maxd(s2, 1e-300);
  double x = bw_mind(sqrt(h2) * (1.0 / BW_RFT_FLAT_SIN), 1.0);
  x = hdeg ? 0.0 : x;
  double t = x * x * (3.0 - 2.0 * x);
  double den = t + (1.0 - t) * r;
  double w = den > 0.0 ? t / den : 1.0;
  u2 = udeg ? 1.0 : u2;
  /* leading weight: 0 for n·v̂ <= BW_LEAD_TOL_MIN plus the rounding bound
   * of n·v̂ (tangent facets are not leading, whatever the rounding of their
   * normal: bw_mesh.t0x ...), ramps to 1 over the smoothing angle */
  const double nv = nx * vx + ny * vy + nz * vz;
  double vn = (nv - o->tol) / bw_maxd(s, 1e-150);
  double lead = bw_mind(bw_maxd((vn - BW_LEAD_TOL_MIN) * sinv, 0.0), 1.0);
  double c = o->p * lead, fh[3], fu[3];
  rft_plane(fr, o, hx, hy, hz, h2, s, z, nzw, c * w, fh, F1, F23);
  rft_plane(fr, o, ux, uy, uz, u2, s, z, nzw, c * (1.0 - w), fu, F1, F23);
  f[0] = fh[0] + fu[0];
  f[1] = fh[1] + fu[1];
  f[2] = fh[2] + fu[2];
  if (OB) {
    /* the overburden on a face the motion does not lead (media.h): the
     * share 1 - lead of σ = ζ (A0 + A1 n_z) (1 + n·v̂) d along -n, none at
     * rest (the law is rate-independent and has no force there), and
     * Coulomb friction μ σ against the slip v - (n·v) n, ramped in over
     * slip_eps_m_s as the paper law's */
    double cv = nv / bw_maxd(s, 1e-150);
    double open = bw_mind(bw_maxd(1.0 + cv, 0.0), 1.0) * (s > 0.0 ? 1.0 : 0.0);
    double sig = o->p * (1.0 - lead) * open * bw_maxd(fr->ob0 + fr->ob1 * nzw, 0.0);
    double tx = vx - nv * nx, ty = vy - nv * ny, tz = vz - nv * nz;
    double t = sqrt(tx * tx + ty * ty + tz * tz);
    double ramp = bw_mind(bw_maxd((t - 1e-12 * (fabs(nv) + t)) * fr->ieps, 0.0), 1.0);
    double kf = -o->mu * sig * ramp / bw_maxd(t, 1e-300);
    f[0] += -sig * nx + kf * tx;
    f[1] += -sig * ny + kf * ty;
    f[2] += -sig * nz + kf * tz;
  }
}

static inline double lin(double x) { return x; }

/* the rule's four instances: the weights, with or without the overburden */
#define RFT_FACET(NAME, F1, F23, OB)                                                        \
  BW_KINLINE static inline void NAME(const bw_kframe *fr, const bw_kgeo *o, double f[3],    \
                                     double q[3], double *bound) {                          \
    (void)q;                                                                                \
    (void)bound;                                                                            \
    rft_rule(fr, o, f, F1, F23, OB);                                                        \
  }
RFT_FACET(rft_facet_lin, lin, lin, 0)
RFT_FACET(rft_facet_fit, f1_fit, f23_fit, 0)
RFT_FACET(rft_facet_lin_ob, lin, lin, 1)
RFT_FACET(rft_facet_fit_ob, f1_fit, f23_fit, 1)
#undef RFT_FACET

static inline int has_overburden(const bw_kframe *fr) { return fr->ob0 > 0.0; }

BW_KERNEL_CLONES static void rft_fast(const bw_kframe *fr, const bw_mesh *mesh, const double *fac, int i0, int n,
                     bw_kterms *restrict T) {
  /* the fitted weights call tanh / atanh and stay scalar */
  const int fit = fr->m->def.rft_weights == BW_RFT_FITTED;
  if (has_overburden(fr)) {
    if (fit) {
      BW_KERNEL_LOOP(rft_facet_fit_ob, 0, fr->nb)
    } else if (fr->nb == 0) {
      BW_KERNEL_LOOP(rft_facet_lin_ob, 0, 0)
    } else {
      BW_KERNEL_LOOP(rft_facet_lin_ob, 0, fr->nb)
    }
  } else if (fit) {
    BW_KERNEL_LOOP(rft_facet_fit, 0, fr->nb)
  } else if (fr->nb == 0) {
    BW_KERNEL_LOOP(rft_facet_lin, 0, 0)
  } else {
    BW_KERNEL_LOOP(rft_facet_lin, 0, fr->nb)
  }
}

BW_KERNEL_CLONES static void rft_block(const bw_kframe *fr, const bw_kgeo_block *G, int n,
                                        bw_kterms *restrict T) {
  const int fit = fr->m->def.rft_weights == BW_RFT_FITTED;
  if (has_overburden(fr)) {
    if (fit) {
      BW_KERNEL_BLOCK(rft_facet_fit_ob, 0)
    } else {
      BW_KERNEL_BLOCK(rft_facet_lin_ob, 0)
    }
  } else if (fit) {
    BW_KERNEL_BLOCK(rft_facet_fit, 0)
  } else {
    BW_KERNEL_BLOCK(rft_facet_lin, 0)
  }
}

static void rft_one(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                    double *bound) {
  q[0] = q[1] = q[2] = 0.0;
  *bound = 0.0;
  const int fit = fr->m->def.rft_weights == BW_RFT_FITTED, ob = has_overburden(fr);
  if (fit) rft_rule(fr, o, f, f1_fit, f23_fit, ob);
  else
    rft_rule(fr, o, f, lin, lin, ob);
}

const bw_law bw_law_rft = {"rft", rft_gradient, 0, rft_fast, rft_block, rft_one};
