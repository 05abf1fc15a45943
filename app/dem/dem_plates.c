/* app/dem/dem_plates.c — plates for Li et al.'s method (dem.h): the plate
 * case at an attack and an intrusion angle, and the stresses per unit depth
 * of its force */
#include <math.h>
#include <string.h>

#include "dem.h"

bw_dem_plate_def bw_dem_plate_default(void) {
  bw_dem_plate_def p;
  p.length_m = 0.05;
  p.width_m = 0.05;
  p.thickness_m = 0.005;
  p.speed_m_s = 0.02;
  return p;
}

bw_status bw_dem_plate_case(const bw_dem_plate_def *p, double beta, double gamma, double depth_m,
                            double at_travel_m, double surface_z_m, bw_mesh *mesh, bw_dem_case *c,
                            char *err, size_t errlen) {
  if (!p || !mesh || !c) return bw_errorf(BW_EINPUT, err, errlen, "plate: NULL");
  const double lim = 0.5 * BW_PI * (1.0 + 1e-12);
  if (!(fabs(beta) <= lim) || !(fabs(gamma) <= lim))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "plate: beta = %g deg, gamma = %g deg: both must be within [-90, 90]",
                     beta / BW_DEG, gamma / BW_DEG);
  if (!(p->length_m > 0) || !(p->width_m > 0) || !(p->thickness_m > 0) || !(p->speed_m_s > 0) ||
      !isfinite(p->length_m + p->width_m + p->thickness_m + p->speed_m_s))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "plate: %g x %g x %g m at %g m/s: sizes and speed must be > 0", p->length_m,
                     p->width_m, p->thickness_m, p->speed_m_s);
  if (!(depth_m > 0) || !isfinite(depth_m))
    return bw_errorf(BW_EINPUT, err, errlen, "plate: depth %g m: must be > 0", depth_m);
  if (!(at_travel_m >= 0) || !isfinite(at_travel_m))
    return bw_errorf(BW_EINPUT, err, errlen, "plate: measured at %g m of travel: must be >= 0",
                     at_travel_m);
  /* a box, half sizes along body x, y, z */
  const double hx = 0.5 * p->length_m, hy = 0.5 * p->width_m, hz = 0.5 * p->thickness_m;
  double vert[24];
  for (int i = 0; i < 8; ++i) {
    vert[3 * i] = (i & 1) ? hx : -hx;
    vert[3 * i + 1] = (i & 2) ? hy : -hy;
    vert[3 * i + 2] = (i & 4) ? hz : -hz;
  }
  static const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  int tri[36];
  for (int f = 0; f < 6; ++f) {
    const int t[6] = {q[f][0], q[f][1], q[f][2], q[f][0], q[f][2], q[f][3]};
    memcpy(&tri[6 * f], t, sizeof t);
  }
  bw_status st = bw_mesh_from_triangles(vert, 8, tri, 12, mesh, err, errlen);
  if (st != BW_OK) return st;
  memset(c, 0, sizeof *c);
  c->mesh = mesh;
  /* the centre at depth_m after at_travel_m along (cos gamma, 0, -sin gamma) */
  const double pos[3] = {-at_travel_m * cos(gamma) + 0.0, 0.0,
                         surface_z_m - depth_m + at_travel_m * sin(gamma)};
  /* pitch -beta: body z -> (-sin beta, 0, cos beta), so the faces' normals are
   * +-(sin beta, 0, -cos beta): the plate's line at beta against +x */
  bw_pose_from_rpy(&c->pose, pos, 0.0, -beta, 0.0);
  c->v_m_s[0] = p->speed_m_s * cos(gamma);
  c->v_m_s[2] = -p->speed_m_s * sin(gamma) + 0.0; /* no -0 in the deck */
  return BW_OK;
}

double bw_dem_plate_min_depth(const bw_dem_plate_def *p, double beta, double gamma,
                              double travel_m, double at_travel_m, double cover_m) {
  /* the box's half height at pitch -beta, and the centre's highest point over
   * the travel: z(s) = -depth - sin(gamma) (s - at_travel) for s in [0, travel] */
  const double hz = 0.5 * p->length_m * fabs(sin(beta)) + 0.5 * p->thickness_m * fabs(cos(beta));
  const double sg = sin(gamma);
  const double rise = fmax(sg * at_travel_m, -sg * (travel_m - at_travel_m));
  return hz + fmax(rise, 0.0) + cover_m;
}

void bw_dem_plate_alpha(const bw_dem_plate_def *p, double depth_m, const double f_n[3],
                        double *alpha_x, double *alpha_z) {
  const double k = 1e6 * depth_m * p->length_m * p->width_m;
  if (alpha_x) *alpha_x = -f_n[0] / k;
  if (alpha_z) *alpha_z = f_n[2] / k;
}
