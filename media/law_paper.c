/* media/law_paper.c — the paper's law (§III-C): pressure σ(d) = γρg d normal to
 * every buried facet, Coulomb friction with bound μσA opposing the facet's slip */
#include <math.h>

#include "media_internal.h"

static double paper_gradient(double rho, double gamma, double zeta, double g) {
  (void)zeta;
  return gamma * rho * g; /* σ = γ ρ g d */
}

static void paper_block(const bw_medium *m, bw_facet_block *b, int n) {
  const double ieps = 1.0 / m->def.slip_eps_m_s;
  for (int k = 0; k < n; ++k) {
    double nx = b->nx[k], ny = b->ny[k], nz = b->nz[k];
    double p = b->s[k] * b->a[k]; /* pressure force magnitude, N */
    double bound = b->mu[k] * p;
    /* slip velocity tangential to the facet */
    double vn = b->vx[k] * nx + b->vy[k] * ny + b->vz[k] * nz;
    double tx = b->vx[k] - vn * nx, ty = b->vy[k] - vn * ny, tz = b->vz[k] - vn * nz;
    double t = sqrt(tx * tx + ty * ty + tz * tz);
    /* friction ramps in over eps of slip, exactly 0 at rest (set-valued); slip
     * below 1e-12 of the facet's speed (|v_n| + t stands in for it, saving a
     * sqrt) is rounding of the normal projection (a cap pushed straight along
     * its normal) and counts as none */
    double ramp = bw_mind(bw_maxd((t - 1e-12 * (fabs(vn) + t)) * ieps, 0.0), 1.0);
    double c = -bound * ramp / bw_maxd(t, 1e-300);
    b->qx[k] = c * tx;
    b->qy[k] = c * ty;
    b->qz[k] = c * tz;
    b->fx[k] = -p * nx + b->qx[k];
    b->fy[k] = -p * ny + b->qy[k];
    b->fz[k] = -p * nz + b->qz[k];
    b->bound[k] = bound;
  }
}

const bw_law bw_law_paper = {"paper", paper_gradient, paper_block};
