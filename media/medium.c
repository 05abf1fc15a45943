/* media/medium.c — the medium definition: defaults, validation, layers, poses */
#include <math.h>
#include <string.h>

#include "media_internal.h"

/* the law table: one row per law, in BW_MEDIUM_LAWS order */
static const bw_law *const law_table[BW_LAW_COUNT] = {
#define BW_LAW_ROW(id, name, table) &table,
    BW_MEDIUM_LAWS(BW_LAW_ROW)
#undef BW_LAW_ROW
};

bw_medium_def bw_medium_default(void) {
  bw_medium_def d;
  memset(&d, 0, sizeof d);
  d.gravity_m_s2 = 9.81;
  d.surface_z_m = 0.0;
  d.law = BW_LAW_PAPER;
  d.density_kg_m3 = 1510.0;
  d.gamma = 0.5;
  d.friction = 0.2;
  d.rft_zeta = BW_RFT_ZETA_PAPER;
  d.rft_weights = BW_RFT_SUPERPOSE;
  d.rft_coeffs = bw_rft_coeffs_li2013();
  d.rft_alpha_y = BW_RFT_ALPHA_Y_LI;
  d.rft_overburden = 0.0;
  d.rft_overburden_nz = 0.0;
  d.rft_smooth_rad = 0.0;
  d.slip_eps_m_s = 1e-9;
  d.disturbed_factor = 1.0;
  d.nlayer = 0;
  return d;
}

const char *bw_medium_law_name(bw_medium_law law) {
  if ((int)law < 0 || law >= BW_LAW_COUNT) return NULL;
  return law_table[law]->name;
}

bw_status bw_medium_law_parse(const char *name, bw_medium_law *out, char *err,
                              size_t errlen) {
  for (int i = 0; i < BW_LAW_COUNT; ++i)
    if (name && strcmp(name, law_table[i]->name) == 0) {
      *out = (bw_medium_law)i;
      return BW_OK;
    }
  return bw_errorf(BW_EINPUT, err, errlen,
                   "medium.law = %s: must be one of paper, rft", name ? name : "(null)");
}

static bw_status check_positive(const char *field, double v, char *err, size_t errlen) {
  if (!(isfinite(v) && v > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "%s = %g: must be a finite number > 0", field, v);
  return BW_OK;
}

static bw_status check_nonneg(const char *field, double v, char *err, size_t errlen) {
  if (!(isfinite(v) && v >= 0))
    return bw_errorf(BW_EINPUT, err, errlen, "%s = %g: must be a finite number >= 0", field,
                     v);
  return BW_OK;
}

bw_status bw_medium_def_check(const bw_medium_def *d, char *err, size_t errlen) {
  bw_status st;
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "medium: no definition given");
  if ((st = check_positive("medium.gravity_m_s2", d->gravity_m_s2, err, errlen))) return st;
  if (!isfinite(d->surface_z_m))
    return bw_errorf(BW_EINPUT, err, errlen, "medium.surface_z_m = %g: must be finite",
                     d->surface_z_m);
  if ((int)d->law < 0 || d->law >= BW_LAW_COUNT)
    return bw_errorf(BW_EINPUT, err, errlen, "medium.law = %d: must be paper or rft",
                     (int)d->law);
  if ((st = check_positive("medium.density_kg_m3", d->density_kg_m3, err, errlen))) return st;
  if ((st = check_positive("medium.gamma", d->gamma, err, errlen))) return st;
  if ((st = check_nonneg("medium.friction", d->friction, err, errlen))) return st;
  if ((st = check_positive("medium.rft_zeta", d->rft_zeta, err, errlen))) return st;
  if ((st = check_nonneg("medium.rft_alpha_y", d->rft_alpha_y, err, errlen))) return st;
  if ((st = check_nonneg("medium.rft_overburden", d->rft_overburden, err, errlen))) return st;
  if (!(isfinite(d->rft_overburden_nz) && fabs(d->rft_overburden_nz) <= d->rft_overburden))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium.rft_overburden_nz = %g: must be within +-medium.rft_overburden "
                     "(%g; the stress may not pull)",
                     d->rft_overburden_nz, d->rft_overburden);
  {
    const bw_rft_coeffs *c = &d->rft_coeffs;
    const double cf[9] = {c->a00, c->a10, c->b11, c->b01, c->bm11, c->c11, c->c01, c->cm11, c->d10};
    static const char *const name[9] = {"a00", "a10", "b11", "b01", "bm11",
                                        "c11", "c01", "cm11", "d10"};
    for (int k = 0; k < 9; ++k)
      if (!isfinite(cf[k]))
        return bw_errorf(BW_EINPUT, err, errlen,
                         "medium.rft_coefficients: %s = %g: must be finite", name[k], cf[k]);
  }
  if (d->rft_weights != BW_RFT_SUPERPOSE && d->rft_weights != BW_RFT_FITTED)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium.rft_weights = %d: must be superpose or fitted",
                     (int)d->rft_weights);
  if (!(isfinite(d->rft_smooth_rad) && d->rft_smooth_rad >= 0 && d->rft_smooth_rad <= 0.5))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "medium.rft_smooth_rad = %g: must be in [0, 0.5] rad", d->rft_smooth_rad);
  if ((st = check_positive("medium.slip_eps_m_s", d->slip_eps_m_s, err, errlen))) return st;
  if ((st = check_nonneg("medium.disturbed_factor", d->disturbed_factor, err, errlen)))
    return st;
  if (d->nlayer < 0 || d->nlayer > BW_MEDIUM_MAX_LAYERS)
    return bw_errorf(BW_EINPUT, err, errlen, "medium.nlayer = %d: must be in [0, %d]",
                     d->nlayer, BW_MEDIUM_MAX_LAYERS);
  double prev = 0.0;
  for (int i = 0; i < d->nlayer; ++i) {
    const bw_medium_layer *L = &d->layer[i];
    char f[64];
    if (!(isfinite(L->top_depth_m) && L->top_depth_m > prev))
      return bw_errorf(BW_EINPUT, err, errlen,
                       "medium.layer[%d].top_depth_m = %g: must be > %g (the layer above's top)",
                       i, L->top_depth_m, prev);
    prev = L->top_depth_m;
    snprintf(f, sizeof f, "medium.layer[%d].density_kg_m3", i);
    if ((st = check_positive(f, L->density_kg_m3, err, errlen))) return st;
    snprintf(f, sizeof f, "medium.layer[%d].gamma", i);
    if ((st = check_positive(f, L->gamma, err, errlen))) return st;
    snprintf(f, sizeof f, "medium.layer[%d].friction", i);
    if ((st = check_nonneg(f, L->friction, err, errlen))) return st;
    snprintf(f, sizeof f, "medium.layer[%d].rft_zeta", i);
    if ((st = check_positive(f, L->rft_zeta, err, errlen))) return st;
  }
  return BW_OK;
}

bw_status bw_medium_init(bw_medium *m, const bw_medium_def *def, char *err, size_t errlen) {
  bw_status st = bw_medium_def_check(def, err, errlen);
  if (st) return st;
  memset(m, 0, sizeof *m);
  m->def = *def;
  m->law = law_table[def->law];
  const double g = def->gravity_m_s2;
  m->k0 = m->law->gradient(def->density_kg_m3, def->gamma, def->rft_zeta, g);
  m->mu0 = def->friction;
  double kprev = m->k0, muprev = m->mu0;
  m->nbound = def->nlayer;
  for (int i = 0; i < def->nlayer; ++i) {
    const bw_medium_layer *L = &def->layer[i];
    double k = m->law->gradient(L->density_kg_m3, L->gamma, L->rft_zeta, g);
    m->top[i] = L->top_depth_m;
    m->dk[i] = k - kprev;
    m->dmu[i] = L->friction - muprev;
    kprev = k;
    muprev = L->friction;
  }
  double s = sin(def->rft_smooth_rad);
  m->smooth_inv = 1.0 / bw_maxd(s, 1e-280);
  return BW_OK;
}

double bw_medium_stress_scale(const bw_medium *m, double depth_m) {
  double d = bw_maxd(depth_m, 0.0);
  double s = m->k0 * d;
  for (int j = 0; j < m->nbound; ++j) s += m->dk[j] * bw_maxd(d - m->top[j], 0.0);
  return s;
}

bw_status bw_pose_from_quat(bw_pose *p, const double pos_m[3], const double q[4], char *err,
                            size_t errlen) {
  double u[4];
  double n = bw_quat_normalize(q, u);
  if (!(isfinite(n) && n > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "pose: quaternion (%g, %g, %g, %g) is not a rotation",
                     q[0], q[1], q[2], q[3]);
  bw_quat_to_mat(u, p->rot);
  for (int i = 0; i < 3; ++i) p->pos_m[i] = pos_m[i];
  return BW_OK;
}

void bw_pose_from_rpy(bw_pose *p, const double pos_m[3], double roll, double pitch,
                      double yaw) {
  bw_rpy_to_mat(roll, pitch, yaw, p->rot);
  for (int i = 0; i < 3; ++i) p->pos_m[i] = pos_m[i];
}
