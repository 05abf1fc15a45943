/* app/dem/dem_def.c — the DEM case's def: defaults (the dem.* keys') and its
 * check, naming dem.<field> (dem.h) */
#include "dem.h"

#include <math.h>

bw_dem_def bw_dem_default(void) {
  bw_dem_def d;
  /* a 5 mm glass-bead bed known to settle and drag well on a 2-core machine */
  d.radius_m[0] = 0.00225, d.radius_m[1] = 0.0025, d.radius_m[2] = 0.00275;
  d.mass_fraction[0] = 0.24, d.mass_fraction[1] = 0.33, d.mass_fraction[2] = 0.43;
  d.bead_density_kg_m3 = 2500;
  d.youngs_pa = 5e6;
  d.poisson = 0.3;
  d.restitution = 0.5;
  d.friction = 0.5;
  d.rolling_friction = 0.1;
  d.body_friction = 0.2;
  d.body_rolling_friction = 0.05;
  d.dt_s = 5e-5;
  d.settle_s = 0.15;
  d.insert_fraction = 0.3;
  d.packing = 0.59;
  d.wall_clearance_m = 0.07;
  d.travel_m = 0.03;
  d.steady_from_m = 0.02;
  d.sample_m = 0.0005;
  d.snapshots = 8;
  d.seed = 15485863;
  d.surface_z_m = 0.0;
  d.gravity_m_s2 = 9.81;
  return d;
}

/* v in [lo, hi] with open ends where asked; NaN fails */
static int in_range(double v, double lo, double hi, int lo_open, int hi_open) {
  if (!(v == v)) return 0;
  if (lo_open ? !(v > lo) : !(v >= lo)) return 0;
  if (hi_open ? !(v < hi) : !(v <= hi)) return 0;
  return 1;
}

bw_status bw_dem_check(const bw_dem_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "dem: no def");
  for (int i = 0; i < 3; ++i) {
    if (!in_range(d->radius_m[i], 0, INFINITY, 1, 0))
      return bw_errorf(BW_EINPUT, err, errlen, "dem.radius_m = (%g, %g, %g): each must be > 0",
                       d->radius_m[0], d->radius_m[1], d->radius_m[2]);
    if (!in_range(d->mass_fraction[i], 0, INFINITY, 0, 1))
      return bw_errorf(BW_EINPUT, err, errlen, "dem.mass_fraction = (%g, %g, %g): each must be >= 0",
                       d->mass_fraction[0], d->mass_fraction[1], d->mass_fraction[2]);
  }
  if (!(d->mass_fraction[0] + d->mass_fraction[1] + d->mass_fraction[2] > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "dem.mass_fraction = (%g, %g, %g): must not all be zero",
                     d->mass_fraction[0], d->mass_fraction[1], d->mass_fraction[2]);
  /* the scalar fields: name, value, range (the key table's) */
  const struct {
    const char *name;
    double v, lo, hi;
    int lo_open, hi_open;
    const char *expect;
  } f[] = {
      {"bead_density_kg_m3", d->bead_density_kg_m3, 0, INFINITY, 1, 1, "must be > 0"},
      {"youngs_pa", d->youngs_pa, 0, INFINITY, 1, 1, "must be > 0"},
      {"poisson", d->poisson, 0, 0.5, 0, 1, "must be in [0, 0.5)"},
      {"restitution", d->restitution, 0, 1, 1, 0, "must be in (0, 1]"},
      {"friction", d->friction, 0, INFINITY, 0, 1, "must be >= 0"},
      {"rolling_friction", d->rolling_friction, 0, INFINITY, 0, 1, "must be >= 0"},
      {"body_friction", d->body_friction, 0, INFINITY, 0, 1, "must be >= 0"},
      {"body_rolling_friction", d->body_rolling_friction, 0, INFINITY, 0, 1, "must be >= 0"},
      {"dt_s", d->dt_s, 0, INFINITY, 1, 1, "must be > 0"},
      {"settle_s", d->settle_s, 0, INFINITY, 1, 1, "must be > 0"},
      {"insert_fraction", d->insert_fraction, 0, 0.45, 1, 0, "must be in (0, 0.45]"},
      {"packing", d->packing, 0, 0.74, 1, 0, "must be in (0, 0.74]"},
      {"wall_clearance_m", d->wall_clearance_m, 0, INFINITY, 1, 1, "must be > 0"},
      {"travel_m", d->travel_m, 0, INFINITY, 1, 1, "must be > 0"},
      {"steady_from_m", d->steady_from_m, 0, INFINITY, 0, 1, "must be >= 0"},
      {"sample_m", d->sample_m, 0, INFINITY, 1, 1, "must be > 0"},
  };
  for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i)
    if (!in_range(f[i].v, f[i].lo, f[i].hi, f[i].lo_open, f[i].hi_open))
      return bw_errorf(BW_EINPUT, err, errlen, "dem.%s = %g: %s", f[i].name, f[i].v, f[i].expect);
  if (!(d->steady_from_m < d->travel_m))
    return bw_errorf(BW_EINPUT, err, errlen, "dem.steady_from_m = %g: must be less than dem.travel_m = %g",
                     d->steady_from_m, d->travel_m);
  if (d->snapshots < 0 || d->snapshots > 1000)
    return bw_errorf(BW_EINPUT, err, errlen, "dem.snapshots = %d: must be in [0, 1000]", d->snapshots);
  int prime = d->seed > 10000;
  for (long k = 2; prime && k * k <= d->seed; ++k) prime = d->seed % k != 0;
  if (!prime)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "dem.seed = %d: must be a prime number > 10000 (LIGGGHTS' generator)", d->seed);
  /* the bead templates' own generators (dem_deck.c): LIGGGHTS aborts, without
   * a message, on a pour seeded like one of them */
  static const int template_seed[4] = {BW_DEM_TEMPLATE_SEEDS};
  for (int k = 0; k < 4; ++k)
    if (d->seed == template_seed[k])
      return bw_errorf(BW_EINPUT, err, errlen,
                       "dem.seed = %d: the bead templates use this prime; choose another", d->seed);
  if (!(d->surface_z_m == d->surface_z_m) || !isfinite(d->surface_z_m))
    return bw_errorf(BW_EINPUT, err, errlen, "medium.surface_z_m = %g: must be finite", d->surface_z_m);
  if (!in_range(d->gravity_m_s2, 0, INFINITY, 1, 1))
    return bw_errorf(BW_EINPUT, err, errlen, "medium.gravity_m_s2 = %g: must be > 0", d->gravity_m_s2);
  return BW_OK;
}
