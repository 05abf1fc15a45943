/* tests/test_kinematics.c — bicycle (eq. 3) and 3D needle model: exact arcs,
 * closed circles, helices against Frenet geometry, duty-cycled curvature, and
 * the two models agreeing in the plane. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "reduced.h"


static void quat_mat(const double q[4], double R[9]) {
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

/* every sample of every constant-sign segment lies on the circle of radius
 * L/tan(phi0) about the centre found from the segment's start pose */
static void test_bicycle_arc_radius(void **state) {
  (void)state;
  bw_bicycle_def d = bw_bicycle_default();
  double R = bw_bicycle_radius(&d);
  assert_true(fabs(R - 0.495) < 1e-3); /* fig. 3: 0.495 m for Table II */
  bw_kin_point sched[3] = {{0.0, 1.0}, {100.0, -1.0}, {250.0, 1.0}};
  enum { N = 401 };
  double t[N];
  bw_bicycle_pose P[N];
  for (int i = 0; i < N; ++i) t[i] = i;
  char err[256];
  assert_int_equal(bw_bicycle_sample(&d, sched, 3, t, N, P, err, sizeof err), BW_OK);
  int seg_start[3] = {0, 100, 250}, seg_end[3] = {100, 250, 400};
  double worst = 0.0;
  for (int s = 0; s < 3; ++s) {
    const bw_bicycle_pose *a = &P[seg_start[s]];
    double sg = sched[s].value > 0 ? 1.0 : -1.0;
    double cx = a->x_m - sg * R * sin(a->theta_rad), cy = a->y_m + sg * R * cos(a->theta_rad);
    for (int i = seg_start[s]; i <= seg_end[s]; ++i) {
      double r = hypot(P[i].x_m - cx, P[i].y_m - cy);
      worst = fmax(worst, fabs(r - R));
      /* heading turns at v/R */
      double dth = P[i].theta_rad - a->theta_rad;
      assert_true(fabs(dth - sg * d.speed_m_s * (t[i] - t[seg_start[s]]) / R) < 1e-12);
    }
  }
  assert_true(worst < 1e-12);
  assert_int_equal(P[150].sign, -1);
  assert_int_equal(P[300].sign, 1);
}

/* an independent method: RK4 on eq. (3) converges to the closed form at order 4 */
static void rk4_bicycle(double v, double k, double T, int n, double *x, double *y, double *th) {
  double h = T / n;
  for (int i = 0; i < n; ++i) {
    double t0 = *th;
    double k1x = v * cos(t0), k1y = v * sin(t0);
    double t2 = t0 + 0.5 * h * v * k;
    double k2x = v * cos(t2), k2y = v * sin(t2);
    double t4 = t0 + h * v * k;
    double k4x = v * cos(t4), k4y = v * sin(t4);
    /* th is linear in time, so k3 = k2 */
    *x += h / 6.0 * (k1x + 4.0 * k2x + k4x);
    *y += h / 6.0 * (k1y + 4.0 * k2y + k4y);
    *th = t4;
  }
}

static void test_bicycle_vs_rk4(void **state) {
  (void)state;
  bw_bicycle_def d = bw_bicycle_default();
  d.speed_m_s = 0.01;
  d.theta0_rad = 0.4;
  bw_kin_point sched[2] = {{0.0, -1.0}, {40.0, 1.0}};
  double t = 100.0;
  bw_bicycle_pose P;
  assert_int_equal(bw_bicycle_sample(&d, sched, 2, &t, 1, &P, NULL, 0), BW_OK);
  double k = tan(d.steer_rad) / d.wheelbase_m, e[3];
  for (int lvl = 0; lvl < 3; ++lvl) {
    int n = 10 << lvl;
    double x = 0, y = 0, th = d.theta0_rad;
    rk4_bicycle(d.speed_m_s, -k, 40.0, n, &x, &y, &th);
    rk4_bicycle(d.speed_m_s, k, 60.0, n, &x, &y, &th);
    e[lvl] = hypot(x - P.x_m, y - P.y_m);
  }
  double order1 = log2(e[0] / e[1]), order2 = log2(e[1] / e[2]);
  assert_true(e[2] < 1e-6);
  assert_true(order1 > 3.7 && order1 < 4.3);
  assert_true(order2 > 3.7 && order2 < 4.3);
}

static void test_bicycle_distance_schedule(void **state) {
  (void)state;
  double dist[2] = {0.1, 0.3}, val[2] = {1.0, -1.0};
  bw_kin_point s[2];
  assert_int_equal(bw_bicycle_schedule_from_distances(dist, val, 2, 2e-3, s, NULL, 0), BW_OK);
  assert_true(s[0].t_s == 0.0 && fabs(s[1].t_s - 50.0) < 1e-12);
  assert_int_equal(bw_bicycle_sign_from_roll(0.0), 1);
  assert_int_equal(bw_bicycle_sign_from_roll(BW_PI), -1);
  assert_int_equal(bw_bicycle_sign_from_roll(0.5 * BW_PI), 0);
  dist[1] = 0.0;
  assert_int_equal(bw_bicycle_schedule_from_distances(dist, val, 2, 2e-3, s, NULL, 0),
                   BW_EINPUT);
}

static void test_bad_input(void **state) {
  (void)state;
  char err[256];
  bw_bicycle_def d = bw_bicycle_default();
  double t[2] = {0.0, 1.0};
  bw_bicycle_pose P[2];
  bw_kin_point bad[2] = {{5.0, 1.0}, {5.0, -1.0}};
  assert_int_equal(bw_bicycle_sample(&d, bad, 2, t, 2, P, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "increase"));
  bw_kin_point zero[1] = {{0.0, 0.0}};
  assert_int_equal(bw_bicycle_sample(&d, zero, 1, t, 2, P, err, sizeof err), BW_EINPUT);
  double tr[2] = {1.0, 0.5};
  assert_int_equal(bw_bicycle_sample(&d, bad, 1, tr, 2, P, err, sizeof err), BW_EINPUT);
  d.wheelbase_m = -1;
  assert_int_equal(bw_bicycle_sample(&d, bad, 1, t, 2, P, err, sizeof err), BW_EINPUT);

  bw_needle_def n = bw_needle_default();
  bw_needle_pose Q[2];
  n.mode = BW_NEEDLE_ROLL_DUTY;
  n.duty = 1.5;
  assert_int_equal(bw_needle_sample(&n, NULL, 0, t, 2, Q, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "duty"));
  n = bw_needle_default();
  n.quat0[0] = 2.0;
  assert_int_equal(bw_needle_sample(&n, NULL, 0, t, 2, Q, err, sizeof err), BW_EINPUT);
}

/* exp(xi a) exp(xi b) = exp(xi (a + b)), on both the series and the closed branch */
static void test_se3_subgroup(void **state) {
  (void)state;
  double v[3] = {1e-3, 2e-4, -3e-4}, w[3] = {0.3, -0.2, 0.5};
  const double dts[2] = {1e-4, 0.7};
  for (int c = 0; c < 2; ++c) {
    double R1[9], p1[3], R2[9], p2[3];
    bw_se3_exp(v, w, dts[c], R1, p1);
    bw_se3_exp(v, w, 2.0 * dts[c], R2, p2);
    /* (R1, p1)(R1, p1) = (R1 R1, R1 p1 + p1) */
    for (int r = 0; r < 3; ++r) {
      double pr = p1[r];
      for (int k = 0; k < 3; ++k) pr += R1[3 * r + k] * p1[k];
      assert_true(fabs(pr - p2[r]) < 1e-17 + 1e-13 * fabs(p2[r]));
      for (int cc = 0; cc < 3; ++cc) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += R1[3 * r + k] * R1[3 * k + cc];
        assert_true(fabs(s - R2[3 * r + cc]) < 1e-14);
      }
    }
  }
  /* the branches meet: a just below and just above the series threshold */
  double R3[9], p3[3], R4[9], p4[3];
  double nw = sqrt(0.38);
  bw_se3_exp(v, w, 0.999e-3 / nw, R3, p3);
  bw_se3_exp(v, w, 1.001e-3 / nw, R4, p4);
  double dt = 0.002e-3 / nw;
  for (int r = 0; r < 3; ++r)
    assert_true(fabs((p4[r] - p3[r]) / dt - v[r]) < 1e-6);
}

/* constant roll: after 2 pi R of travel the pose returns to the start */
static void test_needle_circle_closes(void **state) {
  (void)state;
  bw_needle_def d = bw_needle_default();
  double h = 0.5 * 0.7; /* an arbitrary start orientation: 0.7 rad about (1,2,2)/3 */
  d.quat0[0] = cos(h);
  d.quat0[1] = sin(h) / 3.0;
  d.quat0[2] = 2.0 * sin(h) / 3.0;
  d.quat0[3] = 2.0 * sin(h) / 3.0;
  d.pos0_m[0] = 0.1;
  d.pos0_m[2] = -0.045;
  bw_kin_point roll[1] = {{0.0, 0.3}};
  double R = 1.0 / d.curvature_per_m, Tc = 2.0 * BW_PI * R / d.speed_m_s;
  enum { N = 1001 };
  double *t = malloc(N * sizeof *t);
  bw_needle_pose *P = malloc(N * sizeof *P);
  for (int i = 0; i < N; ++i) t[i] = Tc * i / (N - 1);
  assert_int_equal(bw_needle_sample(&d, roll, 1, t, N, P, NULL, 0), BW_OK);
  for (int k = 0; k < 3; ++k) assert_true(fabs(P[N - 1].pos_m[k] - d.pos0_m[k]) < 1e-12);
  double A[9], B[9];
  quat_mat(d.quat0, A);
  quat_mat(P[N - 1].quat, B);
  for (int k = 0; k < 9; ++k) assert_true(fabs(A[k] - B[k]) < 1e-12);
  /* the centre is at R along the bending direction R0 (0, cos psi, sin psi) */
  double c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = d.pos0_m[k] + R * (A[3 * k + 1] * cos(0.3) + A[3 * k + 2] * sin(0.3));
  for (int i = 0; i < N; ++i) {
    double r = sqrt(pow(P[i].pos_m[0] - c[0], 2) + pow(P[i].pos_m[1] - c[1], 2) +
                    pow(P[i].pos_m[2] - c[2], 2));
    assert_true(fabs(r - R) < 1e-12);
  }
  free(t);
  free(P);
}

/* constant spin: a helix with the radius and pitch of a curve of curvature
 * kappa and torsion tau = spin/u (Frenet): a = kappa/(kappa^2+tau^2),
 * b = tau/(kappa^2+tau^2), axis along tau T + kappa B through p0 + a N */
static void test_needle_spin_helix(void **state) {
  (void)state;
  bw_needle_def d = bw_needle_default();
  d.mode = BW_NEEDLE_ROLL_SPIN;
  d.speed_m_s = 2e-3;
  d.spin_rate_rad_s = 0.01;
  double kap = d.curvature_per_m, tau = d.spin_rate_rad_s / d.speed_m_s;
  double den = kap * kap + tau * tau, a = kap / den, b = tau / den;
  double ax[3] = {tau / sqrt(den), 0.0, kap / sqrt(den)}; /* T = x, N = y, B = z */
  double c0[3] = {0.0, a, 0.0};
  enum { N = 500 };
  double t[N];
  bw_needle_pose P[N];
  for (int i = 0; i < N; ++i) t[i] = 7.3 * i;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, N, P, NULL, 0), BW_OK);
  double worst_r = 0, worst_z = 0;
  for (int i = 0; i < N; ++i) {
    double q[3], s = 0;
    for (int k = 0; k < 3; ++k) q[k] = P[i].pos_m[k] - c0[k];
    for (int k = 0; k < 3; ++k) s += q[k] * ax[k];
    double r2 = 0;
    for (int k = 0; k < 3; ++k) r2 += pow(q[k] - s * ax[k], 2);
    worst_r = fmax(worst_r, fabs(sqrt(r2) - a));
    /* axial advance per arc length: b / sqrt(a^2 + b^2) */
    worst_z = fmax(worst_z, fabs(s - b / sqrt(a * a + b * b) * d.speed_m_s * t[i]));
    assert_true(fabs(P[i].psi_rad - d.spin_rate_rad_s * t[i]) < 1e-12);
  }
  assert_true(worst_r < 1e-12);
  assert_true(worst_z < 1e-12);
  /* the path really winds: several turns in this run */
  assert_true(sqrt(den) * d.speed_m_s * t[N - 1] > 4.0 * BW_PI);
}

/* duty-cycled spinning: effective curvature (1 - d) kappa toward the held angle */
static void test_needle_duty_curvature(void **state) {
  (void)state;
  const double duties[4] = {0.0, 0.25, 0.5, 0.8};
  enum { NP = 301 };
  double t[NP];
  bw_needle_pose P[NP];
  for (int c = 0; c < 4; ++c) {
    bw_needle_def d = bw_needle_default();
    d.mode = BW_NEEDLE_ROLL_DUTY;
    d.duty = duties[c];
    d.duty_period_s = 1.0;
    for (int i = 0; i < NP; ++i) t[i] = i * d.duty_period_s; /* whole periods */
    assert_int_equal(bw_needle_sample(&d, NULL, 0, t, NP, P, NULL, 0), BW_OK);
    double s = d.speed_m_s * t[NP - 1];
    double keff = (P[NP - 1].yaw_rad - P[0].yaw_rad) / s;
    double kexp = (1.0 - d.duty) * d.curvature_per_m;
    assert_true(fabs(keff / kexp - 1.0) < 0.02);
    /* and the circle through three whole-period positions has radius 1/keff */
    const double *A = P[0].pos_m, *B = P[NP / 2].pos_m, *C = P[NP - 1].pos_m;
    double ab = hypot(B[0] - A[0], B[1] - A[1]), bc = hypot(C[0] - B[0], C[1] - B[1]);
    double ca = hypot(A[0] - C[0], A[1] - C[1]);
    double area2 = fabs((B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]));
    double Rc = ab * bc * ca / (2.0 * area2);
    assert_true(fabs(1.0 / (Rc * kexp) - 1.0) < 0.02);
    /* held at psi = 0 the path stays near the plane */
    assert_true(fabs(P[NP - 1].pos_m[2]) < 0.02 * s);
    /* the roll angle after whole periods is a whole number of turns */
    assert_true(fabs(remainder(P[NP - 1].psi_rad, 2.0 * BW_PI)) < 1e-9);
  }
}

/* splitting a segment at extra sample times changes nothing (the one-parameter
 * subgroup property, through the whole duty/schedule machinery) */
static void test_needle_sampling_invariance(void **state) {
  (void)state;
  bw_needle_def d = bw_needle_default();
  d.mode = BW_NEEDLE_ROLL_DUTY;
  d.duty = 0.3;
  d.duty_period_s = 2.5;
  d.speed_m_s = 3e-3;
  bw_kin_point roll[3] = {{0.0, 0.2}, {17.3, -1.1}, {40.0, 2.5}};
  enum { NF = 2001 };
  double *t = malloc(NF * sizeof *t);
  bw_needle_pose *P = malloc(NF * sizeof *P);
  for (int i = 0; i < NF; ++i) t[i] = 0.031 * i;
  assert_int_equal(bw_needle_sample(&d, roll, 3, t, NF, P, NULL, 0), BW_OK);
  double tend = t[NF - 1];
  bw_needle_pose Q;
  assert_int_equal(bw_needle_sample(&d, roll, 3, &tend, 1, &Q, NULL, 0), BW_OK);
  for (int k = 0; k < 3; ++k) assert_true(fabs(P[NF - 1].pos_m[k] - Q.pos_m[k]) < 1e-13);
  for (int k = 0; k < 4; ++k) assert_true(fabs(P[NF - 1].quat[k] - Q.quat[k]) < 1e-12);
  /* psi: linear during the spin phase, held after it */
  double T = d.duty_period_s, sp = 2.0 * BW_PI / (d.duty * T);
  double mid = 0.5 * d.duty * T;
  assert_true(fabs(bw_needle_roll_at(&d, roll, 3, mid) - (0.2 + sp * mid)) < 1e-12);
  assert_true(fabs(bw_needle_roll_at(&d, roll, 3, 0.9 * T) - (0.2 + 2.0 * BW_PI)) < 1e-12);
  assert_true(fabs(bw_needle_roll_at(&d, roll, 3, 20.0) - (-1.1 + 8.0 * 2.0 * BW_PI)) < 1e-12);
  free(t);
  free(P);
}

/* a duty cycle counted in distance slid forward: at the constant speed
 * u > 0 the period P m is P / u s, so the path is the time-based one with
 * that period; at u <= 0 nothing is slid forward and the tip does not spin */
static void test_needle_duty_distance(void **state) {
  (void)state;
  bw_needle_def a = bw_needle_default(), b;
  a.mode = BW_NEEDLE_ROLL_DUTY;
  a.duty = 0.4;
  a.speed_m_s = 2.5e-3;
  b = a;
  a.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  a.duty_period_m = 0.01;
  b.duty_period_s = 0.01 / 2.5e-3;
  bw_kin_point roll[2] = {{0.0, 0.3}, {9.0, -0.7}};
  enum { N = 301 };
  double t[N];
  bw_needle_pose P[N], Q[N];
  for (int i = 0; i < N; ++i) t[i] = 0.071 * i;
  assert_int_equal(bw_needle_sample(&a, roll, 2, t, N, P, NULL, 0), BW_OK);
  assert_int_equal(bw_needle_sample(&b, roll, 2, t, N, Q, NULL, 0), BW_OK);
  double worst = 0.0;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) worst = fmax(worst, fabs(P[i].pos_m[k] - Q[i].pos_m[k]));
    assert_true(fabs(P[i].psi_rad - Q[i].psi_rad) < 1e-9);
  }
  assert_true(worst < 1e-12);
  /* psi after x metres: the spin phase is the first d P of each period */
  assert_true(fabs(bw_needle_roll_at_slid(&a, roll, 2, 1.0, 0.002) -
                   (0.3 + 2.0 * BW_PI * 0.002 / (0.4 * 0.01))) < 1e-12);
  assert_true(fabs(bw_needle_roll_at_slid(&a, roll, 2, 1.0, 0.009) - (0.3 + 2.0 * BW_PI)) < 1e-12);
  assert_true(fabs(bw_needle_roll_at_slid(&a, roll, 2, 10.0, 0.0313) -
                   (-0.7 + 3.0 * 2.0 * BW_PI + 2.0 * BW_PI * 0.0013 / 0.004)) < 1e-9);
  /* standing still or backing: no spin */
  for (int q = 0; q < 2; ++q) {
    a.speed_m_s = q ? -2.5e-3 : 0.0;
    assert_int_equal(bw_needle_sample(&a, roll, 2, t, N, P, NULL, 0), BW_OK);
    assert_true(P[N - 1].psi_rad == -0.7 && P[10].psi_rad == 0.3);
  }
  /* a distance-based period must be > 0 */
  a.duty_period_m = 0.0;
  char err[256];
  assert_int_equal(bw_needle_sample(&a, roll, 2, t, N, P, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "duty_period_m"));
}

/* under a turn table whose speed depends on psi, a duty cycle counted in
 * distance is the same curve in space whatever the speeds (psi is a function
 * of the distance slid, and so is the twist per metre), only traversed at
 * other times; counted in time it is another curve */
static void test_needle_table_duty_distance(void **state) {
  (void)state;
  enum { NR = 72, N = 4001 };
  bw_needle_twist flat[NR], fast[NR];
  for (int i = 0; i < NR; ++i) {
    double psi = 2.0 * BW_PI * i / NR;
    flat[i] = (bw_needle_twist){psi, 1.0, {0.0, 0.0}, {-2.0 * sin(psi), 2.0 * cos(psi) + 0.5}};
    fast[i] = flat[i];
    fast[i].speed = 1.0 + 0.6 * cos(psi);
  }
  bw_needle_def a = bw_needle_default();
  a.mode = BW_NEEDLE_ROLL_DUTY;
  a.duty = 0.5;
  a.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  a.duty_period_m = 0.01;
  a.speed_m_s = 0.01;
  a.table = flat;
  a.ntable = NR;
  bw_needle_def b = a;
  b.table = fast;
  double *t = malloc(2 * N * sizeof *t), *ta = t + N;
  bw_needle_pose *P = malloc(N * sizeof *P), *Q = malloc(N * sizeof *Q);
  /* the fast table over 8 s, the flat one over 12.8 s (at most 1.6 times
   * slower): the flat path covers the fast one's */
  for (int i = 0; i < N; ++i) t[i] = 0.002 * i, ta[i] = 0.0032 * i;
  assert_int_equal(bw_needle_sample(&a, NULL, 0, ta, N, P, NULL, 0), BW_OK);
  assert_int_equal(bw_needle_sample(&b, NULL, 0, t, N, Q, NULL, 0), BW_OK);
  /* every point of the fast table's path on the flat one's (to the nearest
   * sample, 20 um apart, or between two) */
  double worst = 0.0, moved = 0.0;
  for (int i = 0; i < N; i += 10) {
    double best = INFINITY;
    for (int m = 0; m + 1 < N; ++m) {
      const double *p0 = P[m].pos_m, *p1 = P[m + 1].pos_m, *q = Q[i].pos_m;
      double d[3], e[3], dd = 0, de = 0;
      for (int k = 0; k < 3; ++k) d[k] = p1[k] - p0[k], e[k] = q[k] - p0[k], dd += d[k] * d[k],
                                  de += d[k] * e[k];
      double f = dd > 0 ? fmax(0.0, fmin(1.0, de / dd)) : 0.0, r2 = 0;
      for (int k = 0; k < 3; ++k) r2 += (e[k] - f * d[k]) * (e[k] - f * d[k]);
      best = fmin(best, sqrt(r2));
    }
    worst = fmax(worst, best);
    moved = fmax(moved, fabs(Q[i].pos_m[0] - P[i].pos_m[0]));
  }
  print_message("table duty by distance: fast table's path within %.3g m of the flat one's "
                "(the two %.3g m apart at the same sample)\n", worst, moved);
  assert_true(moved > 1e-3); /* other times */
  assert_true(worst < 1e-6);
  /* counted in time, the fast table's path is another curve */
  b.duty_basis = BW_NEEDLE_DUTY_TIME;
  b.duty_period_s = 1.0;
  assert_int_equal(bw_needle_sample(&b, NULL, 0, t, N, Q, NULL, 0), BW_OK);
  double off = 0.0;
  for (int i = 0; i < N; i += 100) {
    double best = INFINITY;
    for (int m = 0; m < N; ++m) {
      double r2 = 0;
      for (int k = 0; k < 3; ++k) r2 += (Q[i].pos_m[k] - P[m].pos_m[k]) * (Q[i].pos_m[k] - P[m].pos_m[k]);
      best = fmin(best, sqrt(r2));
    }
    off = fmax(off, best);
  }
  print_message("  counted in time: %.3g m off\n", off);
  assert_true(off > 1e-4);
  free(t);
  free(P);
  free(Q);
}

/* the bicycle and the needle with psi in {0, 180 deg} trace the same plane path */
static void test_bicycle_needle_agree(void **state) {
  (void)state;
  bw_bicycle_def b = bw_bicycle_default();
  bw_needle_def n = bw_needle_default();
  n.curvature_per_m = tan(b.steer_rad) / b.wheelbase_m;
  bw_kin_point sb[3] = {{0.0, 1.0}, {100.0, -1.0}, {250.0, 1.0}};
  bw_kin_point sn[3] = {{0.0, 0.0}, {100.0, BW_PI}, {250.0, 0.0}};
  enum { N = 97 };
  double t[N];
  bw_bicycle_pose P[N];
  bw_needle_pose Q[N];
  for (int i = 0; i < N; ++i) t[i] = 4.17 * i;
  assert_int_equal(bw_bicycle_sample(&b, sb, 3, t, N, P, NULL, 0), BW_OK);
  assert_int_equal(bw_needle_sample(&n, sn, 3, t, N, Q, NULL, 0), BW_OK);
  for (int i = 0; i < N; ++i) {
    assert_true(fabs(P[i].x_m - Q[i].pos_m[0]) < 1e-12);
    assert_true(fabs(P[i].y_m - Q[i].pos_m[1]) < 1e-12);
    assert_true(fabs(Q[i].pos_m[2]) < 1e-12);
    double dth = remainder(P[i].theta_rad - Q[i].yaw_rad, 2.0 * BW_PI);
    assert_true(fabs(dth) < 1e-12);
    assert_true(fabs(Q[i].pitch_rad) < 1e-12);
  }
}

/* psi = +-90 deg: the path stays in the vertical x-z plane; +90 pitches up
 * (standard pitch, nose down positive: pitch < 0) */
static void test_needle_pitch_plane(void **state) {
  (void)state;
  bw_needle_def n = bw_needle_default();
  enum { N = 50 };
  double t[N];
  bw_needle_pose Q[N];
  for (int i = 0; i < N; ++i) t[i] = 10.0 * (i + 1);
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    bw_kin_point s[1] = {{0.0, sgn * 0.5 * BW_PI}};
    assert_int_equal(bw_needle_sample(&n, s, 1, t, N, Q, NULL, 0), BW_OK);
    for (int i = 0; i < N; ++i) {
      assert_true(fabs(Q[i].pos_m[1]) < 1e-14);
      assert_true(sgn * Q[i].pos_m[2] > 0);
      assert_true(sgn * Q[i].pitch_rad < 0);
      assert_true(fabs(Q[i].pitch_rad + sgn * n.curvature_per_m * n.speed_m_s * t[i]) < 1e-12);
    }
  }
}

/* The needle stops where its axis leaves the sand: rolled to +90 deg it turns
 * up on a circle of radius 1/kappa in the x-z plane; the front of the axis
 * (length L ahead) reaches the surface when
 *   -d + (1 - cos th) / kappa + L sin th = 0,  th = kappa u t,
 * solved here by bisection. A straight needle in a box leaves it when its
 * front reaches the wall. */
static void test_needle_bounds(void **state) {
  (void)state;
  char err[256];
  bw_needle_def d = bw_needle_default();
  d.speed_m_s = 0.01;
  d.pos0_m[2] = -0.045;
  bw_kin_point roll = {0.0, BW_PI / 2};
  bw_needle_bounds b = bw_needle_bounds_default();
  enum { N = 201 };
  double t[N];
  bw_needle_pose P[N];
  for (int i = 0; i < N; ++i) t[i] = 0.1 * i;
  bw_needle_stop sp;
  assert_int_equal(bw_needle_sample_bounded(&d, &b, &roll, 1, t, N, P, &sp, err, sizeof err),
                   BW_OK);
  double k = d.curvature_per_m, lo = 0.0, hi = BW_PI / 2;
  for (int it = 0; it < 200; ++it) {
    double th = 0.5 * (lo + hi);
    if (-0.045 + (1 - cos(th)) / k + 0.2 * sin(th) > 0) hi = th;
    else lo = th;
  }
  double te = lo / (k * d.speed_m_s);
  print_message("breach at t = %.12g s, expected %.12g s, front z = %.3g m\n", sp.t_s, te,
                sp.pos_m[2]);
  assert_int_equal(sp.exit, BW_NEEDLE_BREACHED);
  assert_true(fabs(sp.t_s - te) < 1e-9);
  assert_true(fabs(sp.pos_m[2]) < 1e-9);
  assert_int_equal(sp.nvalid, (int)floor(te / 0.1) + 1);
  /* the samples after the stop hold the pose at the crossing */
  assert_true(P[N - 1].pos_m[2] == P[sp.nvalid].pos_m[2]);
  assert_true(P[sp.nvalid - 1].pos_m[2] < P[sp.nvalid].pos_m[2]);
  /* without bounds the same path climbs out */
  assert_int_equal(bw_needle_sample(&d, &roll, 1, t, N, P, err, sizeof err), BW_OK);
  assert_true(P[N - 1].pos_m[2] - 0.2 * sin(P[N - 1].pitch_rad) > 0.0); /* pitch > 0 nose down */
  /* straight in a box: the front reaches x = 0.3 at s = 0.1 */
  d.curvature_per_m = 0.0;
  b.container = 1;
  for (int i = 0; i < 3; ++i) b.box_min_m[i] = -0.3, b.box_max_m[i] = 0.3;
  assert_int_equal(bw_needle_sample_bounded(&d, &b, NULL, 0, t, N, P, &sp, err, sizeof err),
                   BW_OK);
  assert_int_equal(sp.exit, BW_NEEDLE_LEFT_BOX);
  assert_true(fabs(sp.t_s - 10.0) < 1e-9);
  /* a start outside is bad input */
  d.pos0_m[2] = 0.01;
  assert_int_equal(bw_needle_sample_bounded(&d, &b, NULL, 0, t, N, P, &sp, err, sizeof err),
                   BW_EINPUT);
}

/* the table's row at psi: linear between rows and periodic (two rows, the speed
 * 1 at psi = 0 and 3 at pi, so 2 halfway either way round), and bad input a
 * status naming what is wrong, never a crash */
static void test_needle_twist_at(void **state) {
  (void)state;
  bw_needle_twist tab[2] = {{0.0, 1.0, {0.0, 0.0}, {0.0, 1.0}},
                            {BW_PI, 3.0, {0.2, 0.0}, {0.0, -1.0}}};
  bw_needle_def d = bw_needle_default();
  d.table = tab;
  d.ntable = 2;
  char err[256];
  bw_needle_twist r;
  const double psi[4] = {0.5 * BW_PI, -0.5 * BW_PI, 2.0 * BW_PI, 4.5 * BW_PI};
  const double speed[4] = {2.0, 2.0, 1.0, 2.0}, slip[4] = {0.1, 0.1, 0.0, 0.1};
  for (int i = 0; i < 4; ++i) {
    assert_int_equal(bw_needle_twist_at(&d, psi[i], &r, err, sizeof err), BW_OK);
    assert_true(fabs(r.speed - speed[i]) < 1e-12);
    assert_true(fabs(r.slip[0] - slip[i]) < 1e-12);
    assert_true(fabs(r.turn[1] - (speed[i] == 1.0 ? 1.0 : 0.0)) < 1e-12);
    assert_true(r.psi_rad == psi[i]);
  }
  /* no def, no output, no table, no rows: refused */
  assert_int_equal(bw_needle_twist_at(NULL, 0.0, &r, err, sizeof err), BW_EINPUT);
  assert_int_equal(bw_needle_twist_at(&d, 0.0, NULL, err, sizeof err), BW_EINPUT);
  assert_int_equal(bw_needle_twist_at(&d, NAN, &r, err, sizeof err), BW_EINPUT);
  bw_needle_def e = d;
  e.ntable = 0;
  assert_int_equal(bw_needle_twist_at(&e, 0.0, &r, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "0 rows"));
  e = d;
  e.table = NULL;
  assert_int_equal(bw_needle_twist_at(&e, 0.0, &r, err, sizeof err), BW_EINPUT);
  /* a row's field named with its value; a negative scale refused, also by the sampler */
  tab[1].slip[1] = INFINITY;
  assert_int_equal(bw_needle_twist_at(&d, 0.0, &r, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "row 1: slip[1] = inf"));
  tab[1].slip[1] = 0.0;
  tab[1].speed = -1.0;
  assert_int_equal(bw_needle_twist_at(&d, 0.0, &r, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "row 1: speed = -1: must be >= 0"));
  tab[1].speed = 3.0;
  d.table_scale = -0.5;
  assert_int_equal(bw_needle_twist_at(&d, 0.0, &r, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "table_scale = -0.5"));
  double t[2] = {0.0, 1.0};
  bw_needle_pose P[2];
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 2, P, err, sizeof err), BW_EINPUT);
  d.table_scale = 0.0; /* lambda = 0: straight, allowed */
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 2, P, err, sizeof err), BW_OK);
}

/* a pose table's solver: the plain needle's row at psi (kappa 2 toward psi)
 * with the speed linear in pitch and depth */
static bw_status plain_cell(void *user, double psi, double pitch, double depth,
                            bw_needle_twist *row, double *forward, char *err, size_t errlen) {
  (void)err, (void)errlen;
  int *calls = user; /* calls[1]: 0 for a constant speed; calls[2]: forward sliding / speed */
  ++calls[0];
  row->psi_rad = psi;
  row->speed = calls[1] ? 1.0 + 0.5 * pitch + 3.0 * depth : 1.0;
  row->slip[0] = row->slip[1] = 0.0;
  row->turn[0] = -2.0 * sin(psi);
  row->turn[1] = 2.0 * cos(psi);
  *forward = calls[2] * row->speed;
  return BW_OK;
}

/* the pose table: trilinear in pitch and depth (a linear speed comes back
 * exactly between nodes), the shell's roll taken out (a rolled body at tip
 * roll psi turns as the level one at psi + roll, in its own axes), cells
 * solved once; a pose-independent row gives the plain needle's circle */
/* the first stroke's profile (bw_needle_def.start_gain): over interval k of
 * start_dt_s the needle slides at start_gain[k] x its speed, back for a
 * negative gain, then at its speed; on a circle of curvature kappa the arc
 * slid is exactly that, at samples inside and past the intervals */
static void test_needle_start_profile(void **state) {
  (void)state;
  const double gain[3] = {2.0, -1.0, 0.5}, u = 0.01, k = 2.0, dt = 0.1;
  bw_needle_def d = bw_needle_default();
  d.speed_m_s = u;
  d.curvature_per_m = k;
  d.start_gain = gain;
  d.nstart = 3;
  d.start_dt_s = dt;
  const double t[6] = {0.0, 0.05, 0.15, 0.2, 0.3, 1.3};
  /* arc slid: 2 u dt, then - u dt, then 0.5 u dt, then u per second */
  const double arc[6] = {0.0, 0.001, 0.0015, 0.001, 0.0015, 0.0115};
  bw_needle_pose out[6];
  char err[256];
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_OK);
  for (int i = 0; i < 6; ++i) {
    /* psi = 0 turns toward body +y: x = sin(k s) / k, y = (1 - cos(k s)) / k */
    assert_true(fabs(out[i].pos_m[0] - sin(k * arc[i]) / k) < 1e-12);
    assert_true(fabs(out[i].pos_m[1] - (1.0 - cos(k * arc[i])) / k) < 1e-12);
    assert_true(fabs(out[i].yaw_rad - k * arc[i]) < 1e-12);
  }
  d.nstart = 0;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_EINPUT);
  d.nstart = 3;
  d.start_dt_s = 0.0;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_EINPUT);
  /* the first cycle's own motion needs its forward sliding and a finite
   * lateral twist */
  d.start_dt_s = dt;
  const double fg[3] = {2.0, 0.0, 0.5};
  double lat[3][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  d.start_own = 1;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_EINPUT);
  d.start_forward_gain = fg;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_EINPUT);
  d.start_lateral = (const double(*)[4])lat;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_OK);
  lat[1][2] = NAN;
  assert_int_equal(bw_needle_sample(&d, NULL, 0, t, 6, out, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "start_own"));
}

static void test_pose_grid(void **state) {
  (void)state;
  int calls[3] = {0, 1, 1};
  bw_pose_grid_def gd = bw_pose_grid_default();
  gd.depth0_m = 0.05;
  gd.solve = plain_cell;
  gd.user = calls;
  bw_pose_grid *g;
  char err[256];
  assert_int_equal(bw_pose_grid_create(&gd, &g, err, sizeof err), BW_OK);
  /* pitch 7.3 deg (between nodes), rolled by 30 deg, centre 63.7 mm deep */
  const double pitch = 7.3 * BW_PI / 180, roll = 30.0 * BW_PI / 180;
  double R[9], cp = cos(pitch), sp = sin(pitch), cr = cos(roll), sr = sin(roll);
  /* R = Ry(pitch) Rx(roll) */
  const double Rv[9] = {cp, sp * sr, sp * cr, 0, cr, -sr, -sp, cp * sr, cp * cr};
  memcpy(R, Rv, sizeof R);
  double pos[3] = {0.0, 0.0, -0.0637 - 0.1 * R[6]};
  bw_needle_twist r;
  const double psi = 60.0 * BW_PI / 180; /* psi + roll = 90 deg, a node */
  bw_pose_grid_row(g, pos, R, psi, &r);
  assert_int_equal(bw_pose_grid_status(g, err, sizeof err), BW_OK);
  assert_true(fabs(r.speed - (1.0 + 0.5 * pitch + 3.0 * 0.0637)) < 1e-12);
  assert_true(fabs(r.turn[0] + 2.0 * sin(psi)) < 1e-12);
  assert_true(fabs(r.turn[1] - 2.0 * cos(psi)) < 1e-12);
  assert_true(fabs(bw_pose_grid_forward(g, pos, R, psi) - r.speed) < 1e-12);
  long cells;
  bw_pose_grid_stats(g, &cells, NULL, NULL, NULL);
  assert_int_equal(cells, 4); /* one psi node, 2 x 2 pitch and depth nodes */
  bw_pose_grid_row(g, pos, R, psi, &r);
  assert_int_equal(calls[0], 4);
  calls[1] = 0;
  bw_pose_grid_free(g);

  /* held psi = 90 deg from level (the circle pitches the body: the grid's
   * pitch and depth move, the row does not): the pose model is the plain
   * circle */
  gd.depth0_m = 0.1;
  gd.centre_x_m = 0.0;
  assert_int_equal(bw_pose_grid_create(&gd, &g, err, sizeof err), BW_OK);
  bw_needle_twist tab[1] = {{0.0, 1.0, {0, 0}, {0, 2.0}}};
  bw_needle_def a = bw_needle_default(), b = bw_needle_default();
  a.curvature_per_m = 2.0;
  a.speed_m_s = b.speed_m_s = 0.01;
  a.pos0_m[2] = b.pos0_m[2] = -0.1;
  b.table = tab;
  b.ntable = 1;
  b.row = bw_pose_grid_row;
  b.row_user = g;
  b.row_step_m = 0.001;
  const bw_kin_point roll_sched[1] = {{0.0, -0.5 * BW_PI}};
  enum { N = 11 };
  double t[N];
  for (int i = 0; i < N; ++i) t[i] = i * 2.0;
  bw_needle_pose pa[N], pb[N];
  assert_int_equal(bw_needle_sample(&a, roll_sched, 1, t, N, pa, err, sizeof err), BW_OK);
  assert_int_equal(bw_needle_sample(&b, roll_sched, 1, t, N, pb, err, sizeof err), BW_OK);
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < 3; ++k) assert_true(fabs(pa[i].pos_m[k] - pb[i].pos_m[k]) < 1e-12);
  /* a duty cycle by distance counts the forward sliding: where the strokes
   * slide forward twice the net distance, the spin phase of P = 20 mm, d =
   * 0.5 (10 mm forward) ends after 5 mm net, 0.5 s at 10 mm/s, and psi is
   * half a turn on at 0.25 s */
  calls[2] = 2;
  bw_pose_grid *g2;
  assert_int_equal(bw_pose_grid_create(&gd, &g2, err, sizeof err), BW_OK);
  b.row_user = g2;
  b.row_forward = bw_pose_grid_forward;
  b.mode = BW_NEEDLE_ROLL_DUTY;
  b.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  b.duty_period_m = 0.02;
  b.duty = 0.5;
  const double tq[3] = {0.125, 0.25, 0.5};
  bw_needle_pose pq[3];
  const bw_kin_point level[1] = {{0.0, 0.0}};
  assert_int_equal(bw_needle_sample(&b, level, 1, tq, 3, pq, err, sizeof err), BW_OK);
  assert_true(fabs(pq[0].psi_rad - 0.5 * BW_PI) < 1e-9);
  assert_true(fabs(pq[1].psi_rad - BW_PI) < 1e-9);
  assert_true(fabs(pq[2].psi_rad - 2.0 * BW_PI) < 1e-9);
  /* the first stroke from rest counts its own forward sliding: over 50 ms
   * it slides 3 u dt = 1.5 mm forward (start_forward_gain 1.5 of the
   * forward rate 2 u), over the next 50 ms u dt back (none forward), so psi
   * is 0.3 pi at 0.05 and 0.1 s and 0.4 pi 25 ms later (0.5 mm at 2 u); by
   * the net gain times the forward rate the clock would count 3 mm, 0.6 pi */
  const double sg[2] = {3.0, -1.0}, sf[2] = {1.5, 0.0};
  b.start_gain = sg;
  b.start_forward_gain = sf;
  b.nstart = 2;
  b.start_dt_s = 0.05;
  const double ts[3] = {0.05, 0.1, 0.125};
  assert_int_equal(bw_needle_sample(&b, level, 1, ts, 3, pq, err, sizeof err), BW_OK);
  assert_true(fabs(pq[0].psi_rad - 0.3 * BW_PI) < 1e-9);
  assert_true(fabs(pq[1].psi_rad - 0.3 * BW_PI) < 1e-9);
  assert_true(fabs(pq[2].psi_rad - 0.4 * BW_PI) < 1e-9);
  b.start_forward_gain = NULL;
  assert_int_equal(bw_needle_sample(&b, level, 1, ts, 3, pq, err, sizeof err), BW_OK);
  assert_true(fabs(pq[1].psi_rad - 0.6 * BW_PI) < 1e-9);
  b.start_forward_gain = sf;
  b.start_gain = NULL;
  b.nstart = 0;
  /* without it, the table's net speed: a quarter turn at 0.25 s */
  b.row_forward = NULL;
  assert_int_equal(bw_needle_sample(&b, level, 1, tq, 3, pq, err, sizeof err), BW_OK);
  assert_true(fabs(pq[1].psi_rad - 0.5 * BW_PI) < 1e-9);
  bw_pose_grid_free(g2);
  bw_pose_grid_free(g);
  /* a bad grid refused */
  gd.psi_step_rad = 0.7;
  assert_int_equal(bw_pose_grid_create(&gd, &g, err, sizeof err), BW_EINPUT);
}

/* a cell that fails beyond 0.1 m of depth */
static bw_status failing_cell(void *user, double psi, double pitch, double depth,
                              bw_needle_twist *row, double *forward, char *err, size_t errlen) {
  if (depth > 0.1) return bw_errorf(BW_EINPUT, err, errlen, "no cell at %g m", depth);
  return plain_cell(user, psi, pitch, depth, row, forward, err, errlen);
}

/* the pose table's cache accessors: the cells a row solved, given to a fresh
 * grid, answer the same row bit for bit without a solve; a cell's node is
 * the pose it was solved at; a forgotten cell is solved again; a failed cell
 * is not given out; a pose that is not finite gives a non-finite row and
 * solves nothing */
static void test_pose_grid_cache(void **state) {
  (void)state;
  int calls[3] = {0, 1, 1};
  bw_pose_grid_def gd = bw_pose_grid_default();
  gd.depth0_m = 0.05;
  gd.solve = plain_cell;
  gd.user = calls;
  bw_pose_grid *g, *h;
  char err[256];
  assert_int_equal(bw_pose_grid_create(&gd, &g, err, sizeof err), BW_OK);
  assert_int_equal(bw_pose_grid_create(&gd, &h, err, sizeof err), BW_OK);
  const double pitch = 7.3 * BW_PI / 180, cp = cos(pitch), sp = sin(pitch);
  const double R[9] = {cp, 0, sp, 0, 1, 0, -sp, 0, cp};
  const double pos[3] = {0.0, 0.0, -0.0637 - 0.1 * R[6]}, psi = 0.3;
  bw_needle_twist a, b;
  bw_pose_grid_row(g, pos, R, psi, &a);
  assert_int_equal(calls[0], 8); /* two psi, pitch and depth nodes */
  int dims[3];
  const size_t n = bw_pose_grid_size(g, dims);
  assert_true(n == (size_t)dims[0] * (size_t)dims[1] * (size_t)dims[2]);
  int got = 0;
  for (size_t i = 0; i < n; ++i) {
    bw_needle_twist c;
    double f, r, cpsi, cpitch, cdepth;
    if (!bw_pose_grid_get(g, i, &c, &f, &r)) continue;
    ++got;
    bw_pose_grid_node(g, i, &cpsi, &cpitch, &cdepth);
    assert_true(c.psi_rad == cpsi);
    assert_true(c.speed == 1.0 + 0.5 * cpitch + 3.0 * cdepth);
    bw_pose_grid_put(h, i, &c, f, r);
  }
  assert_int_equal(got, 8);
  bw_pose_grid_row(h, pos, R, psi, &b);
  assert_int_equal(calls[0], 8);
  assert_memory_equal(&a, &b, sizeof a);
  long cells;
  bw_pose_grid_stats(h, &cells, NULL, NULL, NULL);
  assert_int_equal(cells, 0); /* given, not solved */
  for (size_t i = 0; i < n; ++i) bw_pose_grid_forget(h, i);
  bw_pose_grid_row(h, pos, R, psi, &b);
  assert_int_equal(calls[0], 16);
  /* no pose, no row */
  const double bad[3] = {0.0, 0.0, NAN};
  bw_pose_grid_row(h, bad, R, psi, &b);
  assert_true(isnan(b.speed) && isnan(b.turn[0]));
  assert_true(isnan(bw_pose_grid_forward(h, bad, R, psi)));
  assert_int_equal(calls[0], 16);
  bw_pose_grid_free(h);
  bw_pose_grid_free(g);
  /* a failed cell: the status says so and the cell is not given out */
  gd.solve = failing_cell;
  assert_int_equal(bw_pose_grid_create(&gd, &g, err, sizeof err), BW_OK);
  const double deep[3] = {0.0, 0.0, -0.2};
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  bw_pose_grid_row(g, deep, I, 0.0, &a);
  assert_int_equal(bw_pose_grid_status(g, err, sizeof err), BW_EINPUT);
  for (size_t i = 0; i < bw_pose_grid_size(g, NULL); ++i) {
    bw_needle_twist c;
    double f, r;
    assert_false(bw_pose_grid_get(g, i, &c, &f, &r));
  }
  bw_pose_grid_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_needle_bounds), cmocka_unit_test(test_pose_grid),
      cmocka_unit_test(test_pose_grid_cache),
      cmocka_unit_test(test_needle_start_profile),
      cmocka_unit_test(test_bicycle_arc_radius),   cmocka_unit_test(test_bicycle_vs_rk4),
      cmocka_unit_test(test_bicycle_distance_schedule), cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_se3_subgroup),         cmocka_unit_test(test_needle_circle_closes),
      cmocka_unit_test(test_needle_spin_helix),    cmocka_unit_test(test_needle_duty_curvature),
      cmocka_unit_test(test_needle_sampling_invariance),
      cmocka_unit_test(test_needle_duty_distance),
      cmocka_unit_test(test_needle_table_duty_distance), cmocka_unit_test(test_needle_twist_at),
      cmocka_unit_test(test_bicycle_needle_agree), cmocka_unit_test(test_needle_pitch_plane),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
