/* tests/test_steer.c — the co-simulation's steering solve (cosim/steer.h)
 * against an independent solution of the same balance (tests/steer_balance.h:
 * GSL's hybrid root finder on the kernel), for a bevel rolled to psi = 0, 45,
 * 90, 180, -90 deg, with the weight out of (bearing) and in (balance) the
 * balance, and the planar balance of the held mode. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <cmocka.h>

#include "steer.h"
#include "steer_balance.h"

static char err[1024];

static bw_status probe(void *user, const double v[3], const double w[3], double F[3],
                       double M[3], char *e, size_t elen) {
  sb_problem *b = user;
  bw_twist tw;
  bw_medium_result a, c;
  memcpy(tw.v_m_s, v, sizeof tw.v_m_s);
  memcpy(tw.w_rad_s, w, sizeof tw.w_rad_s);
  bw_status st = bw_medium_eval(&b->med, &b->shell, &b->ws, &b->pose, &tw, b->ref, NULL, 0, NULL,
                                &a, e, elen);
  if (st == BW_OK)
    st = bw_medium_eval(&b->med, &b->tip, &b->wt, &b->pose, &tw, b->ref, NULL, 0, NULL, &c, e, elen);
  if (st != BW_OK) return st;
  for (int i = 0; i < 3; ++i) {
    F[i] = a.force_n[i] + c.force_n[i];
    M[i] = a.moment_nm[i] + c.moment_nm[i];
  }
  return BW_OK;
}

static void setup_problem(sb_problem *b, double psi_deg, double depth, double zeta) {
  memset(b, 0, sizeof *b);
  bw_medium_def md = bw_medium_default();
  md.law = BW_LAW_RFT;
  md.rft_weights = BW_RFT_FITTED;
  md.rft_zeta = zeta;
  assert_int_equal(bw_medium_init(&b->med, &md, err, sizeof err), BW_OK);
  bw_robot_geometry_def g = bw_robot_geometry_default();
  g.bevel_angle_rad = 30.0 * BW_DEG;
  g.mesh_edge_m = 0.008;
  assert_true(sb_part_mesh(&g, 0, 0.0, &b->shell, err, sizeof err));
  assert_true(sb_part_mesh(&g, 1, psi_deg * BW_DEG, &b->tip, err, sizeof err));
  assert_int_equal(bw_medium_work_init(&b->ws, &b->shell, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_work_init(&b->wt, &b->tip, err, sizeof err), BW_OK);
  double p0[3] = {0, 0, -depth};
  bw_pose_from_rpy(&b->pose, p0, 0, 0, 0);
  b->ref[0] = 0.1, b->ref[1] = 0, b->ref[2] = -depth;
  b->sg = 1.0;
  b->length_m = 0.2;
  b->n = 4;
}

static void free_problem(sb_problem *b) {
  bw_medium_work_free(&b->ws);
  bw_medium_work_free(&b->wt);
  bw_mesh_free(&b->shell);
  bw_mesh_free(&b->tip);
}

static void solve_both(sb_problem *b, double rn[4], double rg[4], double *mn, double *mg) {
  bw_steer_problem p;
  memset(&p, 0, sizeof p);
  p.n = b->n;
  p.sg = b->sg;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) p.e[k][i] = b->pose.rot[3 * i + k];
  p.length_m = b->length_m;
  memcpy(p.ext_f_n, b->ext_f, sizeof p.ext_f_n);
  memcpy(p.ext_m_nm, b->ext_m, sizeof p.ext_m_nm);
  bw_steer_state s;
  memset(&s, 0, sizeof s);

  assert_int_equal(bw_steer_solve(&p, probe, b, &s, 200, err, sizeof err), BW_OK);
  memcpy(rn, s.r, sizeof s.r);
  *mn = sqrt(s.merit);
  /* the root nearest several starts around the corner at r = 0 */
  *mg = 1e9;
  memset(rg, 0, 4 * sizeof *rg);
  const double starts[6][4] = {{1e-3, 1e-3, 0.1, 0.1}, {-1e-3, 1e-3, -0.1, 0.1}, {1e-3, -1e-3, 0.1, -0.1},
                               {-1e-3, -1e-3, -0.1, -0.1}, {0.01, 0.01, 1, 1}, {-0.01, -0.01, -1, -1}};
  for (int q = 0; q < 6; ++q) {
    double r[4];
    memcpy(r, starts[q], sizeof r);
    double m = sb_solve(b, r);
    if (m < *mg) *mg = m, memcpy(rg, r, sizeof r);
  }
}

/* angle between two vectors, deg */
static double angle_deg(const double a[2], const double b[2]) {
  return fabs(atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])) / BW_DEG;
}

/* the co-simulation's solve (cold, from r = 0, as the loop's first solve)
 * and the independent root agree: turn vector (k2, k3) within 1 % and 0.5 deg,
 * sideslips within 1e-3; psi = 0 and 180 mirror each other (s2, k3 change
 * sign), +-90 do not (the law is not symmetric up and down) */
static void check_mode(int balance) {
  const double psis[] = {0, 45, 90, 180, -90};
  double k[5][2];
  for (size_t q = 0; q < sizeof psis / sizeof psis[0]; ++q) {
    sb_problem b;
    setup_problem(&b, psis[q], 0.045, BW_RFT_ZETA_PAPER);
    if (balance) b.ext_f[2] = -0.464 * 9.81; /* the default robot's weight at ref */
    double rn[4], rg[4], mn, mg;
    solve_both(&b, rn, rg, &mn, &mg);
    print_message("%s psi %4.0f: solve r = %8.5f %8.5f %8.5f %8.5f |G| %.1e   independent r = "
                  "%8.5f %8.5f %8.5f %8.5f |G| %.1e\n",
                  balance ? "balance" : "bearing", psis[q], rn[0], rn[1], rn[2], rn[3], mn, rg[0],
                  rg[1], rg[2], rg[3], mg);
    double kn[2] = {rn[2], rn[3]}, kg[2] = {rg[2], rg[3]};
    double mag = hypot(kg[0], kg[1]);
    assert_true(mg < 0.01); /* a root (N): the law is only piecewise smooth */
    assert_true(fabs(hypot(kn[0], kn[1]) / mag - 1.0) < 0.01);
    assert_true(angle_deg(kn, kg) < 0.5);
    assert_true(fabs(rn[0] - rg[0]) < 1e-3 && fabs(rn[1] - rg[1]) < 1e-3);
    k[q][0] = kg[0], k[q][1] = kg[1];
    free_problem(&b);
  }
  /* psi = 180 mirrors psi = 0 in the e1-e3 plane: k2 equal, k3 opposite */
  assert_true(fabs(k[3][0] - k[0][0]) < 0.01 * hypot(k[0][0], k[0][1]));
  assert_true(fabs(k[3][1] + k[0][1]) < 0.01 * hypot(k[0][0], k[0][1]));
  /* a bevel facing up and one facing down turn at different rates */
  assert_true(fabs(fabs(k[2][0]) - fabs(k[4][0])) > 0.2 * fabs(k[2][0]));
}

/* the weight carried statically: every bevel climbs (nose up: k2 < 0, the
 * turn about e2 lifts +x), even rolled to -90 deg */
static void test_bearing(void **state) {
  (void)state;
  check_mode(0);
}

static void test_balance(void **state) {
  (void)state;
  check_mode(1);
}

/* the planar balance (held): (s2, k3) only, as the in-plane co-simulation */
static void test_planar(void **state) {
  (void)state;
  sb_problem b;
  setup_problem(&b, 0.0, 0.045, BW_RFT_ZETA_PAPER);
  b.n = 2;
  double rn[4], rg[4], mn, mg;
  solve_both(&b, rn, rg, &mn, &mg);
  print_message("planar: solve s2 %.5f k3 %.5f, independent s2 %.5f k3 %.5f\n", rn[0], rn[3],
                rg[0], rg[3]);
  assert_true(mg < 0.01);
  assert_true(fabs(rn[3] / rg[3] - 1.0) < 0.01);
  assert_true(rn[1] == 0.0 && rn[2] == 0.0);
  free_problem(&b);
}

/* The law is continuous in the roll: at psi = 45 deg (and 135 deg) facets
 * of the 8 mm tip mesh pass through the horizontal, where the 3D rule's
 * vertical plane changes from the normal's to the velocity's
 * (media/law_rft.c blends the two forces over BW_RFT_FLAT_RAD). The turn
 * vector of both solves at psi - 0.001, psi and psi + 0.001 deg agrees within
 * 0.5 % of its magnitude, in the bearing and the balance mode. */
static void test_roll_continuous(void **state) {
  (void)state;
  const double centre[2] = {45, 135}, dpsi[3] = {-0.001, 0, 0.001};
  for (int balance = 0; balance < 2; ++balance)
    for (int c = 0; c < 2; ++c) {
      double kn[3][2], kg[3][2];
      for (int q = 0; q < 3; ++q) {
        sb_problem b;
        setup_problem(&b, centre[c] + dpsi[q], 0.045, BW_RFT_ZETA_PAPER);
        if (balance) b.ext_f[2] = -0.464 * 9.81;
        double rn[4], rg[4], mn, mg;
        solve_both(&b, rn, rg, &mn, &mg);
        assert_true(mg < 0.01);
        kn[q][0] = rn[2], kn[q][1] = rn[3], kg[q][0] = rg[2], kg[q][1] = rg[3];
        print_message("%s psi %9.3f: turn (%.6f, %.6f) 1/m, independent (%.6f, %.6f) 1/m\n",
                      balance ? "balance" : "bearing", centre[c] + dpsi[q], kn[q][0], kn[q][1],
                      kg[q][0], kg[q][1]);
        free_problem(&b);
      }
      for (int q = 0; q < 3; ++q)
        for (int p = 0; p < q; ++p) {
          double mag = hypot(kg[1][0], kg[1][1]);
          assert_true(hypot(kn[q][0] - kn[p][0], kn[q][1] - kn[p][1]) < 0.005 * mag);
          assert_true(hypot(kg[q][0] - kg[p][0], kg[q][1] - kg[p][1]) < 0.005 * mag);
        }
    }
}

/* Warm solves as the co-simulation makes them at its medium refreshes: the
 * bevel rolled from 0 to 30 deg in 2 deg steps (the refresh of a turning
 * tip, cosim.medium_every_deg) with the weight in the balance, each solve
 * warm-started from the last root with the Jacobian kept between solves, at
 * most 8 Newton steps, stopping below |G| = 1 mN or at the law's kink floor
 * below 10 mN (cosim.c's settings). Every warm solve ends below 10 mN, most
 * below 1 mN, and its turn vector agrees with the independent root (GSL's
 * hybrid from several starts) within 1 % and 0.5 deg, its sideslips within
 * 1e-3. */
static void test_warm_follows(void **state) {
  (void)state;
  bw_steer_state s;
  memset(&s, 0, sizeof s);
  int nwarm = 0, converged = 0;
  long warm_evals = 0;
  for (int q = 0; q <= 15; ++q) {
    const double psi = 2.0 * q;
    sb_problem b;
    setup_problem(&b, psi, 0.045, BW_RFT_ZETA_PAPER);
    b.ext_f[2] = -0.464 * 9.81;
    bw_steer_problem p;
    memset(&p, 0, sizeof p);
    p.n = 4;
    p.sg = 1.0;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p.e[k][i] = b.pose.rot[3 * i + k];
    p.length_m = b.length_m;
    memcpy(p.ext_f_n, b.ext_f, sizeof p.ext_f_n);
    memcpy(p.ext_m_nm, b.ext_m, sizeof p.ext_m_nm);
    p.tol_n2 = 1e-6;
    p.restart_n2 = 1e-4;
    const long e0 = s.evals;
    const int warm = s.solved;
    assert_int_equal(bw_steer_solve(&p, probe, &b, &s, warm ? 8 : 40, err, sizeof err), BW_OK);
    double rg[4] = {0}, mg = 1e9;
    const double starts[3][4] = {{1e-3, 1e-3, 0.1, 0.1}, {-1e-3, -1e-3, -0.1, -0.1}, {0.01, 0.01, 1, 1}};
    for (int k = 0; k < 3; ++k) {
      double r[4];
      memcpy(r, starts[k], sizeof r);
      double m = sb_solve(&b, r);
      if (m < mg) mg = m, memcpy(rg, r, sizeof r);
    }
    print_message("psi %4.0f: %s solve, %2ld evaluations, |G| %.1e N, turn (%.5f, %.5f) 1/m; "
                  "independent (%.5f, %.5f), |G| %.1e N\n",
                  psi, warm ? "warm" : "cold", s.evals - e0, sqrt(s.merit), s.r[2], s.r[3], rg[2],
                  rg[3], mg);
    assert_true(mg < 0.01);
    const double kn[2] = {s.r[2], s.r[3]}, kg[2] = {rg[2], rg[3]};
    assert_true(fabs(hypot(kn[0], kn[1]) / hypot(kg[0], kg[1]) - 1.0) < 0.01);
    assert_true(angle_deg(kn, kg) < 0.5);
    assert_true(fabs(s.r[0] - rg[0]) < 1e-3 && fabs(s.r[1] - rg[1]) < 1e-3);
    if (warm) {
      assert_true(s.merit <= p.restart_n2);
      nwarm++;
      converged += s.merit <= p.tol_n2;
      warm_evals += s.evals - e0;
    }
    free_problem(&b);
  }
  print_message("%d warm solves: %d below 1 mN, %.2f evaluations each, %ld restarts\n", nwarm,
                converged, (double)warm_evals / nwarm, s.restarts);
  assert_true(2 * converged > nwarm);
}

/* A smooth balance with a known root: each residual component a saturating
 * law of its own unknown, G_i = ext_i - c_i phi(r_i / h_i) with phi(x) =
 * x / sqrt(1 + x^2), whose slope falls to 7 % of its start as the load
 * ext_i = u c_i grows from u = 0.1 to 0.9 in 16 solves (a Jacobian kept
 * from the first solve would be 14 times too steep by the end). Root:
 * r_i = h_i u / sqrt(1 - u^2). */
typedef struct {
  double u;
  long calls;
} smooth_problem;
static const double SM_C[4] = {2.0, 1.5, 0.8, 0.5}, SM_H[4] = {0.01, 0.02, 0.5, 1.0};
static double sm_phi(double x) { return x / sqrt(1.0 + x * x); }
static bw_status smooth_probe(void *user, const double v[3], const double w[3], double F[3],
                              double M[3], char *e, size_t elen) {
  (void)e, (void)elen;
  smooth_problem *q = user;
  q->calls++;
  const double r[4] = {v[1], v[2], w[1], w[2]};
  double G[4];
  for (int i = 0; i < 4; ++i) G[i] = SM_C[i] * (q->u - sm_phi(r[i] / SM_H[i]));
  F[0] = 0.0, F[1] = G[0], F[2] = G[1];
  M[0] = 0.0, M[1] = G[2], M[2] = G[3];
  return BW_OK;
}

/* Warm solves on it, as the co-simulation's refreshes make them (at most 8
 * steps, |G| below 1 mN, or below 10 mN once a step no longer halves |G|^2):
 * every one ends below 10 mN, most below 1 mN, and each unknown is at the
 * analytic root within what its residual allows, |r_i - root_i| <= 2 |G_i| /
 * slope_i (the law's slope at the root; twice, for its curvature). */
static void test_warm_smooth(void **state) {
  (void)state;
  bw_steer_problem p;
  memset(&p, 0, sizeof p);
  p.n = 4;
  p.sg = 1.0;
  for (int k = 0; k < 3; ++k) p.e[k][k] = 1.0;
  p.length_m = 1.0;
  p.tol_n2 = 1e-6;
  p.restart_n2 = 1e-4;
  bw_steer_state s;
  memset(&s, 0, sizeof s);
  smooth_problem q = {0.1, 0};
  long warm_evals = 0;
  int converged = 0;
  for (int k = 0; k <= 16; ++k) {
    q.u = 0.1 + 0.05 * k;
    const long e0 = s.evals;
    const int warm = s.solved;
    assert_int_equal(bw_steer_solve(&p, smooth_probe, &q, &s, warm ? 8 : 40, err, sizeof err), BW_OK);
    double worst = 0.0, G[4];
    assert_int_equal(bw_steer_residual(&p, smooth_probe, &q, s.r, G, err, sizeof err), BW_OK);
    q.calls--;
    for (int i = 0; i < 4; ++i) {
      const double root = SM_H[i] * q.u / sqrt(1.0 - q.u * q.u), x = root / SM_H[i];
      const double slope = SM_C[i] / SM_H[i] * pow(1.0 + x * x, -1.5);
      assert_true(fabs(s.r[i] - root) <= 2.0 * fabs(G[i]) / slope + 1e-12);
      worst = fmax(worst, fabs(s.r[i] - root) / SM_H[i]);
    }
    print_message("u %.2f: %s, %2ld evaluations, |G| %.1e N, worst |r - root| / h %.1e\n", q.u,
                  warm ? "warm" : "cold", s.evals - e0, sqrt(s.merit), worst);
    if (warm) {
      warm_evals += s.evals - e0;
      converged += s.merit <= p.tol_n2;
    }
    assert_true(s.merit <= p.restart_n2);
  }
  print_message("16 warm solves: %d below 1 mN, %.2f evaluations each\n", converged,
                warm_evals / 16.0);
  assert_true(converged >= 12);
  assert_int_equal(q.calls, s.evals);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_roll_continuous),
      cmocka_unit_test(test_bearing),
      cmocka_unit_test(test_balance),
      cmocka_unit_test(test_planar),
      cmocka_unit_test(test_warm_follows),
      cmocka_unit_test(test_warm_smooth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
