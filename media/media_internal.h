/* media/media_internal.h — what the kernel and the stress laws share */
#ifndef BW_MEDIA_INTERNAL_H
#define BW_MEDIA_INTERNAL_H

#include "media.h"

/* facets per chunk handed through the kernel's loops and to a law: long
 * enough for the loop vectoriser, short enough to stay in L1/L2 */
#define BW_B 256

/* max / min as a compare-and-select: libm's fmax/fmin are calls (their NaN
 * rules keep gcc from inlining them) and would stop the loops vectorising */
static inline double bw_maxd(double a, double b) { return a > b ? a : b; }
static inline double bw_mind(double a, double b) { return a < b ? a : b; }

/* a chunk of facets (or clipped facet parts) handed to a law, world frame */
typedef struct {
  double nx[BW_B], ny[BW_B], nz[BW_B]; /* unit outward normal                   */
  double vx[BW_B], vy[BW_B], vz[BW_B]; /* velocity at the centroid, m/s         */
  double s[BW_B];   /* stress scale S(d) at the centroid, Pa (see bw_medium)     */
  double mu[BW_B];  /* friction coefficient at the centroid, 1                   */
  double a[BW_B];   /* loaded area, m^2 (0 for unburied or padding facets)       */
  /* written by the law */
  double fx[BW_B], fy[BW_B], fz[BW_B]; /* total force, N                         */
  double qx[BW_B], qy[BW_B], qz[BW_B]; /* its kinetic-friction part, N           */
  double bound[BW_B];                  /* friction bound μ S a, N                */
} bw_facet_block;

/* one stress law: a row of the law table (media.h's BW_MEDIUM_LAWS) */
typedef struct bw_law {
  const char *name;
  /* stress-scale gradient of a layer, N/m^3: S grows by this per metre depth */
  double (*gradient)(double density_kg_m3, double gamma, double rft_zeta,
                     double gravity_m_s2);
  /* forces on facets 0..n-1 of a block; must not branch per facet so it
   * vectorises */
  void (*block)(const bw_medium *m, bw_facet_block *b, int n);
} bw_law;

#define BW_LAW_DECL(id, name, table) extern const bw_law table;
BW_MEDIUM_LAWS(BW_LAW_DECL)
#undef BW_LAW_DECL

#endif
