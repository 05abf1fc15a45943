/* tests/test_spatial.c — core's spatial math (spatial.h) against independent
 * constructions: elementary rotations multiplied out, Rodrigues' formula for
 * an axis and angle, the closed-form circle of a constant planar twist, and
 * round trips through every representation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "core.h"

#define TOL 1e-13

static void near_mat(const double *A, const double *B, double tol) {
  for (int i = 0; i < 9; ++i) assert_true(fabs(A[i] - B[i]) <= tol);
}

/* elementary rotations, written out as in a textbook */
static void rot_x(double a, double R[9]) {
  double M[9] = {1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a)};
  memcpy(R, M, sizeof M);
}
static void rot_y(double a, double R[9]) {
  double M[9] = {cos(a), 0, sin(a), 0, 1, 0, -sin(a), 0, cos(a)};
  memcpy(R, M, sizeof M);
}
static void rot_z(double a, double R[9]) {
  double M[9] = {cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1};
  memcpy(R, M, sizeof M);
}
static void mul(const double *A, const double *B, double *C) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += A[3 * r + k] * B[3 * k + c];
      C[3 * r + c] = s;
    }
}
/* Rodrigues: R = I + sin t K + (1 - cos t) K^2 for the unit axis n */
static void rodrigues(const double n[3], double t, double R[9]) {
  double K[9] = {0, -n[2], n[1], n[2], 0, -n[0], -n[1], n[0], 0}, K2[9];
  mul(K, K, K2);
  for (int i = 0; i < 9; ++i) R[i] = (i % 4 == 0 ? 1.0 : 0.0) + sin(t) * K[i] + (1 - cos(t)) * K2[i];
}

/* a deterministic spread of angles (no random numbers: the same cases every run) */
static double angle_at(int i, int k) { return BW_PI * sin(1.7 * i + 2.3 * k + 0.4); }

static void test_quat_matches_rodrigues(void **state) {
  (void)state;
  for (int i = 0; i < 50; ++i) {
    double n[3] = {sin(i + 0.3), cos(2.0 * i), sin(0.5 * i + 1.0)};
    double nn = sqrt(bw_dot3(n, n));
    for (int k = 0; k < 3; ++k) n[k] /= nn;
    double t = angle_at(i, 1);
    double q[4] = {cos(0.5 * t), n[0] * sin(0.5 * t), n[1] * sin(0.5 * t), n[2] * sin(0.5 * t)};
    double R[9], Rr[9];
    bw_quat_to_mat(q, R);
    rodrigues(n, t, Rr);
    near_mat(R, Rr, TOL);
    /* and back: the same rotation (w >= 0, so q or -q) */
    double q2[4];
    bw_mat_to_quat(R, q2);
    double s = q[0] < 0 ? -1.0 : 1.0;
    assert_true(q2[0] >= 0);
    for (int k = 0; k < 4; ++k) assert_true(fabs(q2[k] - s * q[k]) < 1e-12);
  }
}

static void test_known_rotations(void **state) {
  (void)state;
  double R[9], v[3];
  /* yaw 90 deg turns +x into +y */
  bw_rpy_to_mat(0, 0, 0.5 * BW_PI, R);
  v[0] = R[0], v[1] = R[3], v[2] = R[6];
  assert_true(fabs(v[0]) < TOL && fabs(v[1] - 1) < TOL && fabs(v[2]) < TOL);
  /* pitch > 0 tilts the nose (+x) down */
  bw_rpy_to_mat(0, 0.3, 0, R);
  assert_true(fabs(R[6] + sin(0.3)) < TOL && fabs(R[0] - cos(0.3)) < TOL);
  /* roll 90 deg turns +y into +z */
  bw_rpy_to_mat(0.5 * BW_PI, 0, 0, R);
  assert_true(fabs(R[1]) < TOL && fabs(R[4]) < TOL && fabs(R[7] - 1) < TOL);
  /* 180 deg about each axis: the quaternion's trace-free branches of Shepperd's method */
  for (int a = 0; a < 3; ++a) {
    double q[4] = {0, 0, 0, 0}, q2[4];
    q[1 + a] = 1;
    bw_quat_to_mat(q, R);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) assert_true(fabs(R[3 * i + j] - (i == j ? (i == a ? 1 : -1) : 0)) < TOL);
    bw_mat_to_quat(R, q2);
    for (int k = 0; k < 4; ++k) assert_true(fabs(q2[k] - q[k]) < TOL);
  }
}

static void test_rpy_convention(void **state) {
  (void)state;
  for (int i = 0; i < 60; ++i) {
    double r = angle_at(i, 0), p = 0.499 * angle_at(i, 5), y = angle_at(i, 9);
    double Rz[9], Ry[9], Rx[9], T[9], Rref[9], R[9], Rq[9], q[4], rpy[3];
    rot_z(y, Rz), rot_y(p, Ry), rot_x(r, Rx);
    mul(Rz, Ry, T);
    mul(T, Rx, Rref); /* R = Rz(yaw) Ry(pitch) Rx(roll) */
    bw_rpy_to_mat(r, p, y, R);
    near_mat(R, Rref, TOL);
    /* the half-angle quaternion is the same rotation */
    bw_rpy_to_quat(r, p, y, q);
    assert_true(fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1) < TOL);
    bw_quat_to_mat(q, Rq);
    near_mat(Rq, Rref, TOL);
    /* and the angles come back */
    bw_mat_to_rpy(R, rpy);
    assert_true(fabs(rpy[0] - r) < 1e-12 && fabs(rpy[1] - p) < 1e-12 && fabs(rpy[2] - y) < 1e-12);
  }
  /* near the gimbal lock the pitch stays accurate (asin(-R[6]) would lose half the digits) */
  double R[9], rpy[3], p = 0.5 * BW_PI - 1e-7;
  bw_rpy_to_mat(0.2, p, -0.4, R);
  bw_mat_to_rpy(R, rpy);
  assert_true(fabs(rpy[1] - p) < 1e-14);
  /* a level pose reads exactly 0 pitch, never -0 */
  bw_rpy_to_mat(0, 0, 1.0, R);
  bw_mat_to_rpy(R, rpy);
  assert_true(rpy[1] == 0.0 && !signbit(rpy[1]));
}

static void test_quat_normalize(void **state) {
  (void)state;
  double q[4] = {2, 0, 0, 0}, u[4] = {9, 9, 9, 9};
  assert_true(fabs(bw_quat_normalize(q, u) - 2) < TOL);
  assert_true(u[0] == 1 && u[1] == 0 && u[2] == 0 && u[3] == 0);
  double z[4] = {0, 0, 0, 0}, keep[4] = {7, 7, 7, 7};
  assert_true(bw_quat_normalize(z, keep) == 0);
  assert_true(keep[0] == 7 && keep[3] == 7); /* untouched: the caller reports it */
  double n[4] = {NAN, 0, 0, 0};
  assert_false(isfinite(bw_quat_normalize(n, keep)));
  double a[4] = {1, 1, 1, 1};
  bw_quat_normalize(a, a); /* in place */
  for (int k = 0; k < 4; ++k) assert_true(fabs(a[k] - 0.5) < TOL);
}

static void test_mat3_mul(void **state) {
  (void)state;
  double A[9], B[9], C[9], ref[9];
  rot_x(0.3, A), rot_z(-1.1, B);
  mul(A, B, ref);
  bw_mat3_mul(A, B, C);
  near_mat(C, ref, 0);
  bw_mat3_mul(A, B, A); /* C may be A */
  near_mat(A, ref, 0);
}

/* one constant twist: rotation about the body z at rate w with forward speed
 * u draws a circle of radius u / w; p = (u/w sin wt, u/w (1 - cos wt), 0) */
static void test_se3_circle(void **state) {
  (void)state;
  double u = 0.02, w = 0.7;
  for (int i = 0; i < 20; ++i) {
    double t = 0.05 + 0.9 * i; /* from the series range to past a half turn */
    double v[3] = {u, 0, 0}, om[3] = {0, 0, w}, R[9], p[3], Rz[9];
    bw_se3_exp(v, om, t, R, p);
    rot_z(w * t, Rz);
    near_mat(R, Rz, TOL);
    assert_true(fabs(p[0] - u / w * sin(w * t)) < 1e-15);
    assert_true(fabs(p[1] - u / w * (1 - cos(w * t))) < 1e-15);
    assert_true(fabs(p[2]) < 1e-18);
  }
}

static void test_se3_group(void **state) {
  (void)state;
  const double v[3] = {0.3, -0.1, 0.2}, om[3] = {0.4, -0.9, 0.25};
  /* exp(2t) = exp(t) exp(t): R2 = R1 R1, p2 = p1 + R1 p1, at angles either side
   * of the series switch (|w| t = 1e-3) and large ones */
  double ts[] = {1e-5, 0.999e-3 / 1.0149, 1.001e-3 / 1.0149, 0.01, 0.5, 2.0, 5.0};
  for (size_t c = 0; c < sizeof ts / sizeof ts[0]; ++c) {
    double R1[9], p1[3], R2[9], p2[3], RR[9];
    bw_se3_exp(v, om, ts[c], R1, p1);
    bw_se3_exp(v, om, 2 * ts[c], R2, p2);
    mul(R1, R1, RR);
    near_mat(R2, RR, 1e-14);
    for (int k = 0; k < 3; ++k) {
      double pk = p1[k] + R1[3 * k] * p1[0] + R1[3 * k + 1] * p1[1] + R1[3 * k + 2] * p1[2];
      assert_true(fabs(p2[k] - pk) < 1e-14);
    }
    /* R is a rotation: R R^T = I, and it equals Rodrigues' about w / |w| */
    double nw = sqrt(bw_dot3(om, om)), n[3] = {om[0] / nw, om[1] / nw, om[2] / nw}, Rr[9];
    rodrigues(n, nw * ts[c], Rr);
    near_mat(R1, Rr, 1e-15);
  }
  /* a screw: v parallel to w moves along the axis by |v| t */
  double sv[3] = {0, 0, 0.05}, sw[3] = {0, 0, 3.0}, R[9], p[3];
  bw_se3_exp(sv, sw, 1.3, R, p);
  assert_true(fabs(p[0]) < 1e-17 && fabs(p[1]) < 1e-17 && fabs(p[2] - 0.065) < 1e-17);
  /* no rotation: a straight line */
  double zw[3] = {0, 0, 0};
  bw_se3_exp(v, zw, 2.0, R, p);
  for (int k = 0; k < 3; ++k) assert_true(p[k] == 2.0 * v[k]);
  double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  near_mat(R, I, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quat_matches_rodrigues),
      cmocka_unit_test(test_known_rotations),
      cmocka_unit_test(test_rpy_convention),
      cmocka_unit_test(test_quat_normalize),
      cmocka_unit_test(test_mat3_mul),
      cmocka_unit_test(test_se3_circle),
      cmocka_unit_test(test_se3_group),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
