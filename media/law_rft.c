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
 * with α_y = α_x(0, 0), mirrored (e2 -> -e2, β -> -β, γ -> π - γ) when v23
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
#define ALPHA_Y (C11 + C01 + CM11) /* α_x(0, 0) = 0.136 */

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

/* the per-facet geometry written once, inlined into both weight variants; the
 * angles enter only through cos/sin of 2β and γ, so no atan2 is needed:
 * β = atan2(n_z, n·e2) + π/2 gives cos 2β = n_z² - (n·e2)², sin 2β = -2 n_z (n·e2) */
#define RFT_LOOP(F1, F23)                                                           \
  for (int k = 0; k < n; ++k) {                                                     \
    double nx = b->nx[k], ny = b->ny[k], nz = b->nz[k];                             \
    double vx = b->vx[k], vy = b->vy[k], vz = b->vz[k];                             \
    double sp = sqrt(vx * vx + vy * vy + vz * vz);                                  \
    double iv = 1.0 / bw_maxd(sp, 1e-300);                                             \
    vx *= iv;                                                                       \
    vy *= iv;                                                                       \
    vz *= iv;                                                                       \
    /* leading weight: 0 for n·v̂ <= 1e-9 (tangent facets are not leading),       \
     * ramps to 1 over the smoothing angle */                                       \
    double lead = bw_mind(bw_maxd((nx * vx + ny * vy + nz * vz - 1e-9) * sinv, 0.0), 1.0); \
    double hx = nx, hy = ny;                                                        \
    int nvert = hx * hx + hy * hy < 1e-24;                                          \
    hx = nvert ? vx : hx;                                                           \
    hy = nvert ? vy : hy;                                                           \
    int vvert = hx * hx + hy * hy < 1e-24;                                          \
    hx = vvert ? 1.0 : hx;                                                          \
    hy = vvert ? 0.0 : hy;                                                          \
    double ih = 1.0 / sqrt(hx * hx + hy * hy);                                      \
    double e2x = hx * ih, e2y = hy * ih;                                            \
    double e1x = e2y, e1y = -e2x; /* e1 = e2 × z */                               \
    double v1 = vx * e1x + vy * e1y;                                                \
    double vh = vx * e2x + vy * e2y;                                                \
    double sg = copysign(1.0, vh); /* mirror so v23 runs along +e2 */               \
    e2x *= sg;                                                                      \
    e2y *= sg;                                                                      \
    vh *= sg;                                                                       \
    double v23 = sqrt(vh * vh + vz * vz);                                           \
    double i23 = 1.0 / bw_maxd(v23, 1e-300);                                           \
    double cg = vh * i23, sgm = -vz * i23; /* cos γ, sin γ (γ > 0 down) */         \
    double nh = nx * e2x + ny * e2y;                                                \
    double c2b = nz * nz - nh * nh, s2b = -2.0 * nz * nh;                           \
    double az = A00 + A10 * c2b + B11 * (s2b * cg + c2b * sgm) + B01 * sgm +        \
                BM11 * (c2b * sgm - s2b * cg);                                      \
    double ax = C11 * (c2b * cg - s2b * sgm) + C01 * cg +                           \
                CM11 * (c2b * cg + s2b * sgm) + D10 * s2b;                          \
    double w1 = F1(fabs(v1)), w23 = F23(v23);                                       \
    double c = b->s[k] * b->a[k] * lead;                                            \
    double ty = -w1 * ALPHA_Y * copysign(1.0, v1);                                  \
    b->fx[k] = c * (ty * e1x - w23 * ax * e2x);                                     \
    b->fy[k] = c * (ty * e1y - w23 * ax * e2y);                                     \
    b->fz[k] = c * (w23 * az);                                                      \
    b->qx[k] = 0.0;                                                                 \
    b->qy[k] = 0.0;                                                                 \
    b->qz[k] = 0.0;                                                                 \
    b->bound[k] = 0.0;                                                              \
  }

static inline double lin(double x) { return x; }

static void rft_block(const bw_medium *m, bw_facet_block *b, int n) {
  const double sinv = m->smooth_inv;
  if (m->def.rft_weights == BW_RFT_FITTED) {
    RFT_LOOP(f1_fit, f23_fit)
  } else {
    RFT_LOOP(lin, lin)
  }
}

const bw_law bw_law_rft = {"rft", rft_gradient, rft_block};
