/* media/law_rft.c — granular resistive force theory.
 * Coefficients: Li, Zhang & Goldman, "A terradynamics of legged locomotion on
 * granular media", Science 339 (2013), generic Fourier fit (N/cm^3, ζ = 1):
 *   α_z = A00 + A10 cos 2β + B11 sin(2β+γ) + B01 sin γ + B-11 sin(-2β+γ)
 *   α_x = C11 cos(2β+γ) + C01 cos γ + C-11 cos(-2β+γ) + D10 sin 2β
 * (the C-11 term is a cosine), γ > 0 meaning downward motion; only leading
 * facets (n·v > 0) are loaded.
 * 3D: Treers, Cao & Stuart, RA-L 2021 — per facet e2 = normalised horizontal
 * part of n (of v̂ if n is vertical), e1 = e2 × z; v̂ = v1 e1 + v23 with v23 in
 * the vertical plane containing the normal;
 *   F / (ζ d A) = -f1(|v1|) α_y sgn(v1) e1 - f23(|v23|) α_x e2 + f23(|v23|) α_z z
 * with α_y = medium.rft_alpha_y (default α_x(0, 0) = 0.136 of Li's fit;
 * Treers et al.'s public code uses 0.2035), mirrored (e2 -> -e2, β -> -β, γ -> π - γ) when v23
 * points against e2. Weights: plain superposition f1 = f23 = x by default, or
 * the paper's fitted f1, f23 (medium.rft_weights). */
#include <math.h>

#include "media_internal.h"

#define A00 0.206
#define A10 0.169
#define B11 0.212
#define B01 0.358
#define BM11 0.055
#define C11 (-0.124)
#define C01 0.253
#define CM11 0.007
#define D10 0.088

double bw_rft_alpha_z(double beta, double gamma) {
  return A00 + A10 * cos(2 * beta) + B11 * sin(2 * beta + gamma) + B01 * sin(gamma) +
         BM11 * sin(-2 * beta + gamma);
}

double bw_rft_alpha_x(double beta, double gamma) {
  return C11 * cos(2 * beta + gamma) + C01 * cos(gamma) + CM11 * cos(-2 * beta + gamma) +
         D10 * sin(2 * beta);
}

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

/* One facet, body frame: the world's vertical is g; F1, F23 are the weights.
 * The published rule normalises v, e2 and v23; here the unit vectors are
 * never formed. With h the horizontal direction of e2 (unnormalised, |h| = H),
 * X = h × g (so e1 = X / H), S = |v|, b = v·h, z = v·g, y = v·X:
 *   v̂·e1 = y / (S H), v̂·e2 = b / (S H), v23 = W / (S H), W = sqrt(b² + z² H²),
 *   cos γ = |b| / W, sin γ = -z H / W, n·e2 = sgn(b) (n·h) / H,
 * so three square roots and one division (1/(SH) and 1/W from 1/(SH·W)) do.
 * The angles enter only through cos/sin of 2β and γ, so no atan2 is needed:
 * β = atan2(n_z, n·e2) + π/2 gives cos 2β = n_z² - (n·e2)², sin 2β = -2 n_z (n·e2). */
static inline void rft_rule(const bw_kframe *fr, const bw_kgeo *o, double f[3], double F1(double),
                            double F23(double)) {
  const double sinv = fr->sinv;
  const double g0 = fr->g[0], g1 = fr->g[1], g2 = fr->g[2];
  const double nx = o->nx, ny = o->ny, nz = o->nz;
  const double vx = o->vx, vy = o->vy, vz = o->vz;
  double nzw = g0 * nx + g1 * ny + g2 * nz, z = g0 * vx + g1 * vy + g2 * vz;
  double s2 = vx * vx + vy * vy + vz * vz;
  /* h: the horizontal part of n; of v if n is vertical; world x if both are
   * (the thresholds of the unit vectors: 1e-24 on |h|², for v relative to |v|²) */
  double hx = nx - nzw * g0, hy = ny - nzw * g1, hz = nz - nzw * g2;
  double ux = vx - z * g0, uy = vy - z * g1, uz = vz - z * g2;
  double h2 = hx * hx + hy * hy + hz * hz, u2 = ux * ux + uy * uy + uz * uz;
  int nvert = h2 < 1e-24;
  int vvert = nvert & (u2 < 1e-24 * s2);
  hx = vvert ? fr->ex[0] : nvert ? ux : hx;
  hy = vvert ? fr->ex[1] : nvert ? uy : hy;
  hz = vvert ? fr->ex[2] : nvert ? uz : hz;
  h2 = vvert ? 1.0 : nvert ? u2 : h2;
  double Xx = hy * g2 - hz * g1, Xy = hz * g0 - hx * g2, Xz = hx * g1 - hy * g0;
  double y = vx * Xx + vy * Xy + vz * Xz, b = vx * hx + vy * hy + vz * hz;
  double nh = nx * hx + ny * hy + nz * hz;
  double H = sqrt(h2), SH = bw_maxd(sqrt(s2) * H, 1e-150);
  double W = bw_maxd(sqrt(b * b + z * z * h2), 1e-150);
  double inv = 1.0 / (SH * W), iSH = W * inv, iW = SH * inv;
  /* leading weight: 0 for n·v̂ <= BW_LEAD_TOL_MIN plus the rounding bound
   * of n·v̂ (tangent facets are not leading, whatever the rounding of their
   * normal: bw_mesh.t0x ...), ramps to 1 over the smoothing angle;
   * 1/S = H / (S H) */
  double vn = (nx * vx + ny * vy + nz * vz - o->tol) * H * iSH;
  double lead = bw_mind(bw_maxd((vn - BW_LEAD_TOL_MIN) * sinv, 0.0), 1.0);
  double v1 = y * iSH, v23 = W * iSH;
  double sg = copysign(1.0, b); /* mirror so v23 runs along +e2 */
  double cg = fabs(b) * iW, sgm = -z * H * iW; /* cos γ, sin γ (γ > 0 down) */
  double ne2 = sg * nh * (iSH * sqrt(s2)); /* n·e2, 1/H = S / (S H) */
  double c2b = nzw * nzw - ne2 * ne2, s2b = -2.0 * nzw * ne2;
  double az = A00 + A10 * c2b + B11 * (s2b * cg + c2b * sgm) + B01 * sgm +
              BM11 * (c2b * sgm - s2b * cg);
  double ax = C11 * (c2b * cg - s2b * sgm) + C01 * cg + CM11 * (c2b * cg + s2b * sgm) + D10 * s2b;
  double w1 = F1(fabs(v1)), w23 = F23(v23);
  double c = o->p * lead;
  /* F = c (-w1 α_y sgn(v1) e1 - w23 α_x e2 + w23 α_z z), e1 = X/H, e2 = sg h/H */
  double iH = iSH * sqrt(s2);
  double k1 = -c * w1 * fr->ay * copysign(1.0, v1) * iH, k2 = -c * w23 * ax * sg * iH,
         k3 = c * w23 * az;
  f[0] = k1 * Xx + k2 * hx + k3 * g0;
  f[1] = k1 * Xy + k2 * hy + k3 * g1;
  f[2] = k1 * Xz + k2 * hz + k3 * g2;
}

static inline double lin(double x) { return x; }

static inline void rft_facet_lin(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                                 double *bound) {
  (void)q;
  (void)bound;
  rft_rule(fr, o, f, lin, lin);
}

static inline void rft_facet_fit(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                                 double *bound) {
  (void)q;
  (void)bound;
  rft_rule(fr, o, f, f1_fit, f23_fit);
}

BW_KERNEL_CLONES static void rft_fast(const bw_kframe *fr, const bw_mesh *mesh, const double *fac, int i0, int n,
                     bw_kterms *restrict T) {
  /* the fitted weights call tanh / atanh and stay scalar */
  if (fr->m->def.rft_weights == BW_RFT_FITTED) {
    BW_KERNEL_LOOP(rft_facet_fit, 0, fr->nb)
  } else if (fr->nb == 0) {
    BW_KERNEL_LOOP(rft_facet_lin, 0, 0)
  } else {
    BW_KERNEL_LOOP(rft_facet_lin, 0, fr->nb)
  }
}

BW_KERNEL_CLONES static void rft_block(const bw_kframe *fr, const bw_kgeo_block *G, int n,
                                        bw_kterms *restrict T) {
  if (fr->m->def.rft_weights == BW_RFT_FITTED) {
    BW_KERNEL_BLOCK(rft_facet_fit, 0)
  } else {
    BW_KERNEL_BLOCK(rft_facet_lin, 0)
  }
}

static void rft_one(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                    double *bound) {
  q[0] = q[1] = q[2] = 0.0;
  *bound = 0.0;
  if (fr->m->def.rft_weights == BW_RFT_FITTED) rft_rule(fr, o, f, f1_fit, f23_fit);
  else
    rft_rule(fr, o, f, lin, lin);
}

const bw_law bw_law_rft = {"rft", rft_gradient, 0, rft_fast, rft_block, rft_one};
