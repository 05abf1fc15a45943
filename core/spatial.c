/* core/spatial.c — rotations, quaternions, roll-pitch-yaw, SE(3) (spatial.h) */
#include "spatial.h"

#include <math.h>

void bw_quat_to_mat(const double q[4], double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z);
  R[1] = 2 * (x * y - w * z);
  R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);
  R[4] = 1 - 2 * (x * x + z * z);
  R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);
  R[7] = 2 * (y * z + w * x);
  R[8] = 1 - 2 * (x * x + y * y);
}

void bw_mat_to_quat(const double R[9], double q[4]) {
  double tr = R[0] + R[4] + R[8];
  if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
    double s = 2.0 * sqrt(1.0 + tr);
    q[0] = 0.25 * s;
    q[1] = (R[7] - R[5]) / s;
    q[2] = (R[2] - R[6]) / s;
    q[3] = (R[3] - R[1]) / s;
  } else if (R[0] >= R[4] && R[0] >= R[8]) {
    double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
    q[0] = (R[7] - R[5]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[1] + R[3]) / s;
    q[3] = (R[2] + R[6]) / s;
  } else if (R[4] >= R[8]) {
    double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
    q[0] = (R[2] - R[6]) / s;
    q[1] = (R[1] + R[3]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[5] + R[7]) / s;
  } else {
    double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
    q[0] = (R[3] - R[1]) / s;
    q[1] = (R[2] + R[6]) / s;
    q[2] = (R[5] + R[7]) / s;
    q[3] = 0.25 * s;
  }
  if (q[0] < 0)
    for (int i = 0; i < 4; ++i) q[i] = -q[i];
}

double bw_quat_normalize(const double q[4], double out[4]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(isfinite(n) && n > 0)) return n;
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  out[0] = w, out[1] = x, out[2] = y, out[3] = z;
  return n;
}

void bw_rpy_to_mat(double roll, double pitch, double yaw, double R[9]) {
  double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
  double cy = cos(yaw), sy = sin(yaw);
  R[0] = cy * cp;
  R[1] = cy * sp * sr - sy * cr;
  R[2] = cy * sp * cr + sy * sr;
  R[3] = sy * cp;
  R[4] = sy * sp * sr + cy * cr;
  R[5] = sy * sp * cr - cy * sr;
  R[6] = -sp;
  R[7] = cp * sr;
  R[8] = cp * cr;
}

void bw_rpy_to_quat(double roll, double pitch, double yaw, double q[4]) {
  double r = 0.5 * roll, p = 0.5 * pitch, y = 0.5 * yaw;
  q[0] = cos(r) * cos(p) * cos(y) + sin(r) * sin(p) * sin(y);
  q[1] = sin(r) * cos(p) * cos(y) - cos(r) * sin(p) * sin(y);
  q[2] = cos(r) * sin(p) * cos(y) + sin(r) * cos(p) * sin(y);
  q[3] = cos(r) * cos(p) * sin(y) - sin(r) * sin(p) * cos(y);
}

void bw_mat_to_rpy(const double R[9], double rpy[3]) {
  /* the axis R e_x = (cp cy, cp sy, -sp): atan2 with the axis' horizontal
   * length is accurate near +-pi/2 where asin(-R[6]) is not; + 0.0 turns a
   * -0 into 0 */
  rpy[0] = atan2(R[7], R[8]);
  rpy[1] = atan2(-R[6], hypot(R[0], R[3])) + 0.0;
  rpy[2] = atan2(R[3], R[0]);
}

void bw_mat3_mul(const double A[9], const double B[9], double C[9]) {
  double T[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      T[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
  for (int i = 0; i < 9; ++i) C[i] = T[i];
}

void bw_se3_exp(const double v[3], const double w[3], double dt, double R[9], double p[3]) {
  double W[9] = {0, -w[2] * dt, w[1] * dt, w[2] * dt, 0, -w[0] * dt, -w[1] * dt, w[0] * dt, 0};
  double W2[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += W[3 * r + k] * W[3 * k + c];
      W2[3 * r + c] = s;
    }
  double a2 = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * dt * dt, a = sqrt(a2);
  double A, B, C; /* sin a / a, (1 - cos a)/a^2, (a - sin a)/a^3 */
  if (a < 1e-3) {
    A = 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0);
    B = 0.5 - a2 / 24.0 * (1.0 - a2 / 30.0);
    C = 1.0 / 6.0 - a2 / 120.0 * (1.0 - a2 / 42.0);
  } else {
    A = sin(a) / a;
    /* 2 sin^2(a/2) avoids the cancellation in 1 - cos a */
    double sh = sin(0.5 * a);
    B = 2.0 * sh * sh / a2;
    C = (a - sin(a)) / (a2 * a);
  }
  double vd[3] = {v[0] * dt, v[1] * dt, v[2] * dt};
  for (int r = 0; r < 3; ++r) {
    double s = vd[r];
    for (int c = 0; c < 3; ++c) {
      R[3 * r + c] = (r == c ? 1.0 : 0.0) + A * W[3 * r + c] + B * W2[3 * r + c];
      s += (B * W[3 * r + c] + C * W2[3 * r + c]) * vd[c];
    }
    p[r] = s;
  }
}
