/* media/law_paper.c — the paper's law (§III-C): pressure σ(d) = γρg d normal to
 * every buried facet, Coulomb friction with bound μσA opposing the facet's slip */
#include <math.h>

#include "media_internal.h"

static double paper_gradient(double rho, double gamma, double zeta, double g) {
  (void)zeta;
  return gamma * rho * g; /* σ = γ ρ g d */
}

/* one facet: rotation invariant (dot products and norms only), so the body
 * frame serves as well as the world */
static inline void paper_facet(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                               double *bound) {
  const double ieps = fr->ieps;
  double nx = o->nx, ny = o->ny, nz = o->nz, p = o->p; /* pressure force magnitude, N */
  double b = o->mu * p;
  /* slip velocity tangential to the facet */
  double vn = o->vx * nx + o->vy * ny + o->vz * nz;
  double tx = o->vx - vn * nx, ty = o->vy - vn * ny, tz = o->vz - vn * nz;
  double t = sqrt(tx * tx + ty * ty + tz * tz);
  /* friction ramps in over eps of slip, exactly 0 at rest (set-valued); slip
   * below 1e-12 of the facet's speed (|v_n| + t stands in for it, saving a
   * sqrt) is rounding of the normal projection (a cap pushed straight along
   * its normal) and counts as none */
  double ramp = bw_mind(bw_maxd((t - 1e-12 * (fabs(vn) + t)) * ieps, 0.0), 1.0);
  double c = -b * ramp / bw_maxd(t, 1e-300);
  q[0] = c * tx;
  q[1] = c * ty;
  q[2] = c * tz;
  f[0] = -p * nx + q[0];
  f[1] = -p * ny + q[1];
  f[2] = -p * nz + q[2];
  *bound = b;
}

BW_KERNEL_CLONES static void paper_fast(const bw_kframe *fr, const bw_mesh *mesh, const double *fac, int i0, int n,
                       bw_kterms *restrict T) {
  if (fr->nb == 0) {
    BW_KERNEL_LOOP(paper_facet, 1, 0)
  } else {
    BW_KERNEL_LOOP(paper_facet, 1, fr->nb)
  }
}

BW_KERNEL_CLONES static void paper_block(const bw_kframe *fr, const bw_kgeo_block *G, int n,
                                          bw_kterms *restrict T) {
  BW_KERNEL_BLOCK(paper_facet, 1)
}

static void paper_one(const bw_kframe *fr, const bw_kgeo *o, double f[3], double q[3],
                      double *bound) {
  paper_facet(fr, o, f, q, bound);
}

const bw_law bw_law_paper = {"paper", paper_gradient, 1, paper_fast, paper_block, paper_one};
