/* cosim/compare.c — two paths side by side: the position (of one material
 * point) and heading error over time, and the needle model's curvature (or the
 * tabulated model's scale) and speed fitted to a path by nonlinear least
 * squares over the whole 3D path (cosim.h) */
#include "cosim.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the body axis (+x body) in world of a (w, x, y, z) quaternion */
static void quat_axis(const double q[4], double e[3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  e[0] = 1 - 2 * (y * y + z * z);
  e[1] = 2 * (x * y + w * z);
  e[2] = 2 * (x * z - w * y);
}

static double angle_deg(const double a[3], const double b[3]) {
  double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  double s = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  return atan2(s, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / BW_DEG;
}

/* the dist_* fields and point_length_m of bw_path_compare: a's point against
 * b's at the same arc length, both polylines through the samples */
static bw_status equal_distance(const bw_traj *a, const bw_traj *b, double x_m, bw_path_diff *out,
                                char *err, size_t errlen) {
  double *pa = malloc(sizeof(double) * 4 * ((size_t)a->n + (size_t)b->n));
  if (!pa) return bw_errorf(BW_ENOMEM, err, errlen, "path compare: out of memory");
  double *sa = pa + 3 * (size_t)a->n, *pb = sa + a->n, *sb = pb + 3 * (size_t)b->n;
  out->point_length_m = bw_traj_point_path(a, x_m, pa, sa);
  bw_traj_point_path(b, x_m, pb, sb);
  double sum2 = 0;
  int j = 0, n = 0;
  for (int i = 0; i < a->n; ++i) {
    if (sa[i] > sb[b->n - 1] + 1e-15) break;
    while (j + 1 < b->n - 1 && sb[j + 1] <= sa[i]) ++j;
    double u = b->n > 1 && sb[j + 1] > sb[j] ? (sa[i] - sb[j]) / (sb[j + 1] - sb[j]) : 0.0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double q[3];
    for (int k = 0; k < 3; ++k) q[k] = b->n > 1 ? (1 - u) * pb[3 * j + k] + u * pb[3 * (j + 1) + k] : pb[k];
    double e = bw_dist3(&pa[3 * i], q);
    out->dist_max_m = fmax(out->dist_max_m, e);
    sum2 += e * e;
    ++n;
  }
  out->dist_n = n;
  out->dist_rms_m = n > 0 ? sqrt(sum2 / n) : 0;
  free(pa);
  return BW_OK;
}

bw_status bw_path_compare(const bw_traj *a, const bw_traj *b, double point_x_m, double *err_m,
                          double *heading_deg, bw_path_diff *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  if (a->n < 1 || b->n < 1)
    return bw_errorf(BW_EINPUT, err, errlen, "path compare: a path has no samples");
  if (!isfinite(point_x_m))
    return bw_errorf(BW_EINPUT, err, errlen, "path compare: the compared point %g m is not finite", point_x_m);
  double tend = fmin(a->t[a->n - 1], b->t[b->n - 1]);
  int j = 0, n = 0;
  double sum2 = 0;
  for (int i = 0; i < a->n && a->t[i] <= tend + 1e-12; ++i) {
    double t = a->t[i];
    while (j + 1 < b->n - 1 && b->t[j + 1] <= t) ++j;
    double p[3], eb[3], ea[3], pa[3];
    if (b->n == 1 || b->t[j + 1] <= b->t[j]) {
      bw_traj_point(b, j, point_x_m, p);
      quat_axis(&b->quat[4 * j], eb);
    } else {
      double u = (t - b->t[j]) / (b->t[j + 1] - b->t[j]);
      u = u < 0 ? 0 : u > 1 ? 1 : u;
      double e0[3], e1[3], p0[3], p1[3];
      quat_axis(&b->quat[4 * j], e0);
      quat_axis(&b->quat[4 * (j + 1)], e1);
      bw_traj_point(b, j, point_x_m, p0);
      bw_traj_point(b, j + 1, point_x_m, p1);
      for (int k = 0; k < 3; ++k) {
        p[k] = (1 - u) * p0[k] + u * p1[k];
        eb[k] = (1 - u) * e0[k] + u * e1[k];
      }
    }
    bw_traj_point(a, i, point_x_m, pa);
    quat_axis(&a->quat[4 * i], ea);
    double e = bw_dist3(pa, p);
    double h = angle_deg(ea, eb); /* atan2 of cross and dot: eb need not be unit */
    if (err_m) err_m[n] = e;
    if (heading_deg) heading_deg[n] = h;
    if (e > out->max_m || n == 0) out->max_m = e, out->max_t_s = t;
    if (h > out->heading_max_deg) out->heading_max_deg = h;
    out->final_m = e;
    out->heading_final_deg = h;
    out->t_end_s = t;
    sum2 += e * e;
    ++n;
  }
  out->n = n;
  out->rms_m = n > 0 ? sqrt(sum2 / n) : 0;
  return equal_distance(a, b, point_x_m, out, err, errlen);
}

/* ---- the needle model fitted to a path ---- */

typedef struct {
  const bw_reduced_def *d;
  const bw_traj *ref;
  double point_x_m;
  double kmax, vmax;     /* the parameters x map to k = kmax (1 - cos x0) / 2 in [0, kmax]
                            (k the needle's kappa or the table's lambda) and
                            v = vmax (1 - cos x1) / 2 between 0 and vmax (signed) */
  double *ref_point;     /* ref's compared point at each sample (n x 3) */
  bw_needle_pose *pose;
} fit_ctx;

static int fit_residual(const gsl_vector *x, void *params, gsl_vector *f) {
  fit_ctx *c = params;
  bw_needle_def nd = c->d->needle;
  double k = 0.5 * c->kmax * (1.0 - cos(gsl_vector_get(x, 0)));
  if (nd.table) nd.table_scale = k;
  else nd.curvature_per_m = k;
  nd.speed_m_s = 0.5 * c->vmax * (1.0 - cos(gsl_vector_get(x, 1)));
  const bw_kin_point zero = {0.0, 0.0};
  const bw_kin_point *roll = c->d->nroll > 0 && c->d->roll ? c->d->roll : &zero;
  int nroll = c->d->nroll > 0 && c->d->roll ? c->d->nroll : 1;
  if (bw_needle_sample(&nd, roll, nroll, c->ref->t, c->ref->n, c->pose, NULL, 0) != BW_OK)
    return GSL_EDOM;
  for (int i = 0; i < c->ref->n; ++i) {
    double e[3];
    quat_axis(c->pose[i].quat, e);
    for (int q = 0; q < 3; ++q)
      gsl_vector_set(f, (size_t)(3 * i + q),
                     c->pose[i].pos_m[q] + c->point_x_m * e[q] - c->ref_point[3 * i + q]);
  }
  return GSL_SUCCESS;
}

static void fit_stats(const gsl_vector *f, int n, double *rms, double *max) {
  double s2 = 0, mx = 0;
  for (int i = 0; i < n; ++i) {
    double e2 = 0;
    for (int k = 0; k < 3; ++k) e2 += gsl_vector_get(f, (size_t)(3 * i + k)) * gsl_vector_get(f, (size_t)(3 * i + k));
    s2 += e2;
    if (e2 > mx) mx = e2;
  }
  *rms = sqrt(s2 / n);
  if (max) *max = sqrt(mx);
}

bw_status bw_needle_fit_path(const bw_reduced_def *d, const bw_traj *ref, double point_x_m,
                             double k0, double v0, bw_needle_fit *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  const int tab = d->needle.table != NULL;
  out->tabulated = tab;
  out->curvature_per_m = out->table_scale = NAN;
  out->curvature0_per_m = tab ? NAN : k0;
  out->table_scale0 = tab ? k0 : NAN;
  out->speed0_m_s = v0;
  if (ref->n < 3)
    return bw_errorf(BW_EINPUT, err, errlen, "needle fit: the path has %d samples (need 3)", ref->n);
  if (!isfinite(k0) || !isfinite(v0) || v0 == 0 || !isfinite(point_x_m))
    return bw_errorf(BW_EINPUT, err, errlen, "needle fit: bad starting guess %s %g, speed %g m/s (point %g m)",
                     tab ? "scale" : "kappa (1/m)", k0, v0, point_x_m);
  double L = d->bounds.length_m > 0 ? d->bounds.length_m : 0.2;
  fit_ctx c = {d, ref, point_x_m, tab ? BW_FIT_TABLE_SCALE_MAX : 1.0 / L, 2.0 * v0, NULL, NULL};
  out->k_max = c.kmax;
  out->v_max_m_s = fabs(c.vmax);
  c.pose = malloc(sizeof *c.pose * (size_t)ref->n);
  c.ref_point = malloc(sizeof(double) * 3 * (size_t)ref->n);
  if (!c.pose || !c.ref_point) {
    free(c.pose), free(c.ref_point);
    return bw_errorf(BW_ENOMEM, err, errlen, "needle fit: out of memory");
  }
  for (int i = 0; i < ref->n; ++i) bw_traj_point(ref, i, point_x_m, &c.ref_point[3 * i]);
  const size_t nres = 3 * (size_t)ref->n;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, nres, 2);
  gsl_vector *x = gsl_vector_alloc(2);
  bw_status st = BW_OK;
  if (!w || !x) {
    st = bw_errorf(BW_ENOMEM, err, errlen, "needle fit: out of memory");
    goto done;
  }
  gsl_multifit_nlinear_fdf fdf;
  memset(&fdf, 0, sizeof fdf);
  fdf.f = fit_residual;
  fdf.df = NULL; /* finite-difference Jacobian */
  fdf.fvv = NULL;
  fdf.n = nres;
  fdf.p = 2;
  fdf.params = &c;
  /* the guess inside the bounds (off them: the map's slope is 0 there) */
  double k0c = fmin(fmax(fabs(k0), 0.02 * c.kmax), 0.98 * c.kmax);
  gsl_vector_set(x, 0, acos(1.0 - 2.0 * k0c / c.kmax));
  gsl_vector_set(x, 1, 0.5 * BW_PI); /* v0 itself, the middle of its interval */
  if (gsl_multifit_nlinear_init(x, &fdf, w) != GSL_SUCCESS) {
    st = bw_errorf(BW_EINPUT, err, errlen, "needle fit: the needle model fails at the starting guess");
    goto done;
  }
  fit_stats(gsl_multifit_nlinear_residual(w), ref->n, &out->rms0_m, NULL);
  int info = 0;
  int gs = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 0.0, NULL, NULL, &info, w);
  const gsl_vector *xb = gsl_multifit_nlinear_position(w);
  double k = 0.5 * c.kmax * (1.0 - cos(gsl_vector_get(xb, 0)));
  if (tab) out->table_scale = k;
  else out->curvature_per_m = k;
  out->speed_m_s = 0.5 * c.vmax * (1.0 - cos(gsl_vector_get(xb, 1)));
  double uk = k / c.kmax, uv = out->speed_m_s / c.vmax;
  out->at_bound = uk < 1e-3 || uk > 1 - 1e-3 || uv < 1e-3 || uv > 1 - 1e-3;
  out->iterations = (int)gsl_multifit_nlinear_niter(w);
  out->converged = gs == GSL_SUCCESS;
  /* the residual at the returned parameters, evaluated afresh */
  gsl_vector *f = gsl_vector_alloc(nres);
  if (!f || fit_residual(xb, &c, f) != GSL_SUCCESS) {
    st = bw_errorf(BW_EDIVERGED, err, errlen, "needle fit: %s", f ? "the needle model fails at the fit" : "out of memory");
  } else {
    fit_stats(f, ref->n, &out->rms_m, &out->max_m);
    if (gs != GSL_SUCCESS && gs != GSL_EMAXITER)
      st = bw_errorf(BW_EDIVERGED, err, errlen, "needle fit: GSL: %s", gsl_strerror(gs));
  }
  gsl_vector_free(f);
done:
  gsl_vector_free(x);
  if (w) gsl_multifit_nlinear_free(w);
  gsl_set_error_handler(old);
  free(c.pose);
  free(c.ref_point);
  return st;
}
