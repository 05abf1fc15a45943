/* reduced/fit.c — circle fits */
#include "fit.h"

#include <math.h>
#include <string.h>

void bw_sym3_eigen(const double A[9], double w[3], double V[9]) {
  double a[9];
  memcpy(a, A, sizeof a);
  for (int i = 0; i < 9; ++i) V[i] = (i % 4 == 0) ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 60; ++sweep) {
    double off = fabs(a[1]) + fabs(a[2]) + fabs(a[5]);
    if (off < 1e-300) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        double apq = a[3 * p + q];
        if (fabs(apq) < 1e-300) continue;
        double theta = 0.5 * (a[3 * q + q] - a[3 * p + p]) / apq;
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        /* a <- J^T a J with J the rotation in the (p, q) plane */
        for (int k = 0; k < 3; ++k) {
          double akp = a[3 * k + p], akq = a[3 * k + q];
          a[3 * k + p] = c * akp - s * akq;
          a[3 * k + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          double apk = a[3 * p + k], aqk = a[3 * q + k];
          a[3 * p + k] = c * apk - s * aqk;
          a[3 * q + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = V[3 * k + p], vkq = V[3 * k + q];
          V[3 * k + p] = c * vkp - s * vkq;
          V[3 * k + q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 3; ++i) w[i] = a[4 * i];
  /* sort ascending */
  for (int i = 0; i < 2; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (w[j] < w[i]) {
        double t = w[i];
        w[i] = w[j];
        w[j] = t;
        for (int k = 0; k < 3; ++k) {
          t = V[3 * k + i];
          V[3 * k + i] = V[3 * k + j];
          V[3 * k + j] = t;
        }
      }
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
  double w[3], V[9];
  bw_sym3_eigen(C, w, V);
  /* plane axes: u (largest spread), v (second); normal = smallest */
  double u[3] = {V[2], V[5], V[8]}, v[3] = {V[1], V[4], V[7]}, nrm[3] = {V[0], V[3], V[6]};
  memcpy(out->normal, nrm, sizeof nrm);
  out->plane_rms_m = sqrt(fmax(w[0], 0) / n);
  double scale = sqrt(fmax(w[2], 0) / n);
  if (scale == 0) return bw_errorf(BW_EINPUT, err, errlen, "circle fit: all points coincide");
  if (w[1] <= 1e-24 * w[2] * n) { /* collinear */
    out->radius_m = INFINITY;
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
  /* Kasa: minimise sum (x^2 + y^2 + D x + E y + F)^2 in scaled plane coordinates */
  double M[9] = {0}, b[3] = {0};
  for (int i = 0; i < n; ++i) {
    double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
    double x = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / scale;
    double y = (d[0] * v[0] + d[1] * v[1] + d[2] * v[2]) / scale;
    double row[3] = {x, y, 1}, rhs = -(x * x + y * y);
    for (int r = 0; r < 3; ++r) {
      for (int s = 0; s < 3; ++s) M[3 * r + s] += row[r] * row[s];
      b[r] += row[r] * rhs;
    }
  }
  /* solve 3x3 by Cramer's rule */
  double det = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
               M[2] * (M[3] * M[7] - M[4] * M[6]);
  if (fabs(det) < 1e-300) return bw_errorf(BW_EINPUT, err, errlen, "circle fit: singular");
  double sol[3];
  for (int k = 0; k < 3; ++k) {
    double T[9];
    memcpy(T, M, sizeof T);
    for (int r = 0; r < 3; ++r) T[3 * r + k] = b[r];
    sol[k] = (T[0] * (T[4] * T[8] - T[5] * T[7]) - T[1] * (T[3] * T[8] - T[5] * T[6]) +
              T[2] * (T[3] * T[7] - T[4] * T[6])) / det;
  }
  double a0 = -sol[0] / 2, b0 = -sol[1] / 2, r = sqrt(fmax(a0 * a0 + b0 * b0 - sol[2], 0));
  /* Gauss-Newton on the geometric distance (a, b, r) */
  for (int it = 0; it < 50; ++it) {
    double JtJ[9] = {0}, Jtr[3] = {0};
    for (int i = 0; i < n; ++i) {
      double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
      double x = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / scale;
      double y = (d[0] * v[0] + d[1] * v[1] + d[2] * v[2]) / scale;
      double dx = x - a0, dy = y - b0, rho = sqrt(dx * dx + dy * dy);
      if (rho == 0) continue;
      double J[3] = {-dx / rho, -dy / rho, -1}, res = rho - r;
      for (int q = 0; q < 3; ++q) {
        for (int s = 0; s < 3; ++s) JtJ[3 * q + s] += J[q] * J[s];
        Jtr[q] += J[q] * res;
      }
    }
    double dt = JtJ[0] * (JtJ[4] * JtJ[8] - JtJ[5] * JtJ[7]) - JtJ[1] * (JtJ[3] * JtJ[8] - JtJ[5] * JtJ[6]) +
                JtJ[2] * (JtJ[3] * JtJ[7] - JtJ[4] * JtJ[6]);
    if (fabs(dt) < 1e-300) break;
    double step[3];
    for (int k = 0; k < 3; ++k) {
      double T[9];
      memcpy(T, JtJ, sizeof T);
      for (int q = 0; q < 3; ++q) T[3 * q + k] = -Jtr[q];
      step[k] = (T[0] * (T[4] * T[8] - T[5] * T[7]) - T[1] * (T[3] * T[8] - T[5] * T[6]) +
                 T[2] * (T[3] * T[7] - T[4] * T[6])) / dt;
    }
    a0 += step[0];
    b0 += step[1];
    r += step[2];
    if (fabs(step[0]) + fabs(step[1]) + fabs(step[2]) < 1e-15 * (1 + fabs(r))) break;
  }
  double s2 = 0, mx = 0;
  for (int i = 0; i < n; ++i) {
    double d[3] = {p[3 * i] - c[0], p[3 * i + 1] - c[1], p[3 * i + 2] - c[2]};
    double x = (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / scale;
    double y = (d[0] * v[0] + d[1] * v[1] + d[2] * v[2]) / scale;
    double e = (sqrt((x - a0) * (x - a0) + (y - b0) * (y - b0)) - r) * scale;
    double dn = d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2];
    e = sqrt(e * e + dn * dn);
    s2 += e * e;
    if (e > mx) mx = e;
  }
  out->radius_m = fabs(r) * scale;
  for (int k = 0; k < 3; ++k) out->center_m[k] = c[k] + scale * (a0 * u[k] + b0 * v[k]);
  out->rms_m = sqrt(s2 / n);
  out->max_m = mx;
  return BW_OK;
}
