/* tests/test_rot.h — rotations of the co-simulation tests: a unit
 * quaternion's matrix and the rotation vector between two orientations.
 * Header-only. */
#ifndef BW_TEST_ROT_H
#define BW_TEST_ROT_H

#include <math.h>

/* the rotation matrix (row-major) of the unit quaternion (w, x, y, z) */
static void quat_mat(const double *q, double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* rotation vector of R0ᵀ R1 in the frame of R0 (rad) */
static void rotation_between(const double *q0, const double *q1, double th[3]) {
  double A[9], B[9], D[9];
  quat_mat(q0, A);
  quat_mat(q1, B);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += A[3 * k + r] * B[3 * k + c];
      D[3 * r + c] = s;
    }
  double ang = acos(fmax(-1.0, fmin(1.0, 0.5 * (D[0] + D[4] + D[8] - 1.0))));
  double f = ang > 1e-12 ? ang / (2.0 * sin(ang)) : 0.5;
  th[0] = f * (D[7] - D[5]);
  th[1] = f * (D[2] - D[6]);
  th[2] = f * (D[3] - D[1]);
}

#endif
