/* cosim/fit.c — circle fits through 3D points, on GSL: the best-fit plane by
 * the principal axes (gsl_eigen_symmv), an algebraic (Kasa) circle in that
 * plane by linear least squares (gsl_multifit_linear), refined on the
 * geometric distance by a trust-region Levenberg-Marquardt
 * (gsl_multifit_nlinear) */
#include "fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>

/* the points in scaled plane coordinates (x, y: n each) */
typedef struct {
  const double *x, *y;
  size_t n;
} plane_pts;

/* f_i = |(x_i, y_i) - (a, b)| - r */
static int geo_f(const gsl_vector *q, void *params, gsl_vector *f) {
  const plane_pts *P = params;
  double a = gsl_vector_get(q, 0), b = gsl_vector_get(q, 1), r = gsl_vector_get(q, 2);
  for (size_t i = 0; i < P->n; ++i)
    gsl_vector_set(f, i, hypot(P->x[i] - a, P->y[i] - b) - r);
  return GSL_SUCCESS;
}

static int geo_df(const gsl_vector *q, void *params, gsl_matrix *J) {
  const plane_pts *P = params;
  double a = gsl_vector_get(q, 0), b = gsl_vector_get(q, 1);
  for (size_t i = 0; i < P->n; ++i) {
    double dx = P->x[i] - a, dy = P->y[i] - b, rho = hypot(dx, dy);
    /* at the centre itself the distance has no gradient: 0 */
    gsl_matrix_set(J, i, 0, rho > 0 ? -dx / rho : 0.0);
    gsl_matrix_set(J, i, 1, rho > 0 ? -dy / rho : 0.0);
    gsl_matrix_set(J, i, 2, -1.0);
  }
  return GSL_SUCCESS;
}

bw_status bw_fit_circle(const double *p, int n, bw_circle_fit *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  if (n < 3) return bw_errorf(BW_EINPUT, err, errlen, "circle fit needs >= 3 points, got %d", n);
  double c[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c[k] += p[3 * i + k];
  for (int k = 0; k < 3; ++k) c[k] /= n;
  double C[9] = {0};
  for (int i = 0; i < n; ++i) {
    double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) C[3 * r + s] += d[r] * d[s];
  }
  /* principal axes, eigenvalues ascending: normal (smallest spread), v, u */
  double w[3], V[9];
  {
    gsl_matrix_view Cm = gsl_matrix_view_array(C, 3, 3);
    gsl_vector_view wv = gsl_vector_view_array(w, 3);
    gsl_matrix_view Vm = gsl_matrix_view_array(V, 3, 3);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(3);
    if (!ws) return bw_errorf(BW_ENOMEM, err, errlen, "circle fit: out of memory");
    gsl_eigen_symmv(&Cm.matrix, &wv.vector, &Vm.matrix, ws);
    gsl_eigen_symmv_free(ws);
    gsl_eigen_symmv_sort(&wv.vector, &Vm.matrix, GSL_EIGEN_SORT_VAL_ASC);
  }
  double u[3] = {V[2], V[5], V[8]}, v[3] = {V[1], V[4], V[7]}, nrm[3] = {V[0], V[3], V[6]};
  memcpy(out->normal, nrm, sizeof nrm);
  out->plane_rms_m = sqrt(fmax(w[0], 0) / n);
  out->line_rms_m = sqrt(fmax(w[1], 0) / n);
  double scale = sqrt(fmax(w[2], 0) / n);
  if (scale == 0) return bw_errorf(BW_EINPUT, err, errlen, "circle fit: all points coincide");
  if (w[1] <= 1e-24 * w[2] * n) { /* collinear */
    out->radius_m = INFINITY;
    out->converged = 1;
    double s2 = 0, mx = 0;
    for (int i = 0; i < n; ++i) {
      double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
      double dv = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
      s2 += dv * dv;
      if (fabs(dv) > mx) mx = fabs(dv);
    }
    out->rms_m = sqrt(s2 / n);
    out->max_m = mx;
    memcpy(out->center_m, c, sizeof c);
    return BW_OK;
  }
  double *xy = malloc(sizeof(double) * 2 * (size_t)n);
  gsl_matrix *X = gsl_matrix_alloc((size_t)n, 3);
  gsl_vector *rhs = gsl_vector_alloc((size_t)n), *sol = gsl_vector_alloc(3);
  gsl_matrix *cov = gsl_matrix_alloc(3, 3);
  gsl_multifit_linear_workspace *lw = gsl_multifit_linear_alloc((size_t)n, 3);
  bw_status st = xy && X && rhs && sol && cov && lw ? BW_OK : BW_ENOMEM;
  double a0 = 0, b0 = 0, r = 0;
  if (st == BW_OK) {
    /* Kasa: x^2 + y^2 + D x + E y + F = 0 in least squares, scaled plane coordinates */
    for (int i = 0; i < n; ++i) {
      double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
      double x = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / scale;
      double y = (d[0] * v[0] + d[1] * v[1] + d[2] * v[2]) / scale;
      xy[i] = x, xy[n + i] = y;
      gsl_matrix_set(X, (size_t)i, 0, x);
      gsl_matrix_set(X, (size_t)i, 1, y);
      gsl_matrix_set(X, (size_t)i, 2, 1.0);
      gsl_vector_set(rhs, (size_t)i, -(x * x + y * y));
    }
    double chisq;
    if (gsl_multifit_linear(X, rhs, sol, cov, &chisq, lw) != GSL_SUCCESS)
      st = bw_errorf(BW_ESOLVER, err, errlen, "circle fit: the algebraic fit failed");
    a0 = -gsl_vector_get(sol, 0) / 2, b0 = -gsl_vector_get(sol, 1) / 2;
    r = sqrt(fmax(a0 * a0 + b0 * b0 - gsl_vector_get(sol, 2), 0));
  }
  if (st == BW_OK && !(isfinite(a0) && isfinite(b0) && isfinite(r)))
    st = bw_errorf(BW_EINPUT, err, errlen, "circle fit: singular");
  if (st == BW_OK) {
    /* the geometric distance from that start */
    plane_pts P = {xy, xy + n, (size_t)n};
    gsl_multifit_nlinear_fdf fdf;
    memset(&fdf, 0, sizeof fdf);
    fdf.f = geo_f;
    fdf.df = geo_df;
    fdf.n = (size_t)n;
    fdf.p = 3;
    fdf.params = &P;
    gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *nw =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, (size_t)n, 3);
    if (!nw) st = BW_ENOMEM;
    if (st == BW_OK) {
      double q0[3] = {a0, b0, r};
      gsl_vector_view qv = gsl_vector_view_array(q0, 3);
      gsl_error_handler_t *old = gsl_set_error_handler_off();
      int info = 0;
      gsl_multifit_nlinear_init(&qv.vector, &fdf, nw);
      int rc = gsl_multifit_nlinear_driver(100, 1e-14, 1e-14, 0.0, NULL, NULL, &info, nw);
      gsl_set_error_handler(old);
      const gsl_vector *q = gsl_multifit_nlinear_position(nw);
      double qa = gsl_vector_get(q, 0), qb = gsl_vector_get(q, 1), qr = gsl_vector_get(q, 2);
      out->iterations = (int)gsl_multifit_nlinear_niter(nw);
      out->converged = rc == GSL_SUCCESS;
      /* keep the refinement only where it is a circle (a failed one keeps the
       * algebraic fit, flagged unconverged) */
      if (isfinite(qa) && isfinite(qb) && isfinite(qr)) a0 = qa, b0 = qb, r = qr;
      gsl_multifit_nlinear_free(nw);
    }
  }
  if (st == BW_OK) {
    double s2 = 0, mx = 0;
    for (int i = 0; i < n; ++i) {
      double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
      double e = (hypot(xy[i] - a0, xy[n + i] - b0) - fabs(r)) * scale;
      double dn = d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2];
      e = sqrt(e * e + dn * dn);
      s2 += e * e;
      if (e > mx) mx = e;
    }
    out->radius_m = fabs(r) * scale;
    for (int k = 0; k < 3; ++k) out->center_m[k] = c[k] + scale * (a0 * u[k] + b0 * v[k]);
    out->rms_m = sqrt(s2 / n);
    out->max_m = mx;
  } else if (st == BW_ENOMEM) {
    bw_errorf(st, err, errlen, "circle fit: out of memory");
  }
  gsl_multifit_linear_free(lw);
  gsl_matrix_free(cov);
  gsl_vector_free(sol);
  gsl_vector_free(rhs);
  gsl_matrix_free(X);
  free(xy);
  return st;
}
