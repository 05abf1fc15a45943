/* tests/test_spin3d.c — spinning tips in the 3D co-simulation (docs/cosim.md
 * §The spinning tip). Under cosim.weight = bearing the turn vector of a
 * duty-cycled spin is (1 - d) k(psi0) + d <k>, <k> the mean over a turn of
 * the polar plot's k(psi) (the steady balance of `burrow steer`,
 * bw_cosim_steer_now), and constant spin turns at <k>: a helix about a
 * drift, not a straight line, because the bed's asymmetry does not average
 * away. Under held, a duty cycle counted in distance gives (1 - d) kappa
 * where a time-based one spanning few strokes does not. Deep (0.3 m, zeta
 * scaled to the stresses at 45 mm) so the free surface does not enter, the
 * duty cycle counted in distance slid forward (steering.spin_period_m),
 * 12 mm mesh, short runs (ASan). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cosim.h"
#include "spec_defs.h"

static char err[2048];

#include "test_rot.h"
#include "test_spec.h"

#define PERIOD_M 0.015 /* duty period, m slid forward */
#define NPSI 24        /* the polar plot's default step, 15 deg */

/* the deep bearing robot, bevel 30 deg rolled to psi, tip at psi(0) =
 * psi; duty d of a PERIOD_M period (d = 0: no spin). The tip motor is
 * fast (the distance-based schedule turns the tip at 360 deg / (d P) per
 * metre slid, 0.18 m/s at the peak of a stroke: 8600 deg/s for d = 0.5) */
static const char *g_weight = "bearing";
static void spin_spec(bw_spec *s, double psi_deg, double duty, double duration_s) {
  spec_with(s, "actuator.freq_hz=5", "actuator.fmax_n=2", "robot.stop_side=front",
            "medium.law=rft", "sim.dt_s=1e-3", "sim.sample_hz=1000", "cosim.mesh_edge_m=0.012",
            "cosim.medium_every=20", "robot.bevel_deg=30", "robot.depth_m=0.3",
            "actuator.tip_rate_deg_s=20000", "actuator.tip_torque_nm=0.2", NULL);
  set(s, "cosim.weight=%s", g_weight);
  set(s, "medium.rft_zeta=%.17g", BW_RFT_ZETA_PAPER * 0.045 / 0.3);
  set(s, "steering.roll_deg=%.17g", psi_deg);
  set(s, "sim.duration_s=%.17g", duration_s);
  if (duty > 0) {
    set(s, "steering.spin_period_m=%.17g", PERIOD_M);
    set(s, "steering.spin_duty=%.17g", duty);
  }
}

/* the steady forward turn vector (k2, k3) of the tip at psi at the pose of
 * sample i of t (the polar plot's balance) */
static void steady_at(const bw_traj *t, int i, double psi_deg, double k[2]) {
  bw_spec s;
  spin_spec(&s, psi_deg, 0, 1.0);
  set(&s, "robot.start_position_m=%.17g, %.17g, %.17g", t->pos[3 * i], t->pos[3 * i + 1],
      t->pos[3 * i + 2]);
  set(&s, "robot.start_rpy_deg=%.17g, %.17g, %.17g", t->rpy[3 * i] / BW_DEG,
      t->rpy[3 * i + 1] / BW_DEG, t->rpy[3 * i + 2] / BW_DEG);
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
  double r[4], res;
  assert_int_equal(bw_cosim_steer_now(c, 0, r, &res, err, sizeof err), BW_OK);
  bw_cosim_free(c);
  assert_true(res < 0.01); /* N: a root */
  k[0] = r[2];
  k[1] = r[3];
}

/* the polar plot at the pose of sample i of t: the steady forward turn
 * vector for each psi = 360 j / NPSI, and its mean over a turn */
static void polar_at(const bw_traj *t, int i, double k[NPSI][2], double mean[2]) {
  mean[0] = mean[1] = 0.0;
  for (int j = 0; j < NPSI; ++j) {
    steady_at(t, i, 360.0 * j / NPSI, k[j]);
    mean[0] += k[j][0] / NPSI;
    mean[1] += k[j][1] / NPSI;
  }
}

/* a duty-cycled run (the trajectory kept) and where its two whole periods
 * are */
typedef struct {
  bw_traj t;
  int i0, i1;      /* the samples at the first and third crossing of a period */
  double fwd;      /* m slid forward between them */
  double lag;      /* the tip's largest lag behind its schedule, rad */
} duty_run;

/* the run at duty d, psi0 = 0, and its turn vector per metre slid forward
 * over two whole periods (from the first to the third crossing of a
 * period's forward distance): the body-frame rotation of the
 * forward-sliding steps summed (the bevel trails when the robot slips back,
 * and that turn is not k's) */
static void run_duty(double duty, double duration_s, double obs[2], duty_run *o) {
  bw_spec s;
  spin_spec(&s, 0, duty, duration_s);
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(bw_cosim_run(c, &t, &sum, NULL, err, sizeof err), BW_OK);
  bw_cosim_free(c);
  assert_false(sum.stopped);
  /* forward distance slid up to each sample, and the tip's lag behind the
   * schedule */
  double x = 0, lag = 0, fwd = 0, rot[2] = {0, 0};
  int i0 = -1, i1 = -1;
  for (int i = 1; i < t.n; ++i) {
    double v = t.v_axial[i], dx = fmax(v, 0.0) * 1e-3;
    x += dx;
    if (duty > 0) {
      double k = floor(x / PERIOD_M), ph = fmin((x - k * PERIOD_M) / (duty * PERIOD_M), 1.0);
      lag = fmax(lag, fabs(t.psi[i] - 2.0 * BW_PI * (k + ph)));
    }
    if (i0 < 0 && x >= PERIOD_M) i0 = i;
    if (i0 >= 0 && i1 < 0 && v > 0) {
      double th[3];
      rotation_between(&t.quat[4 * (i - 1)], &t.quat[4 * i], th);
      rot[0] += th[1];
      rot[1] += th[2];
      fwd += dx;
    }
    if (i1 < 0 && x >= 3 * PERIOD_M) i1 = i;
  }
  assert_true(i0 > 0 && i1 > i0); /* two whole periods slid */
  obs[0] = rot[0] / fwd;
  obs[1] = rot[1] / fwd;
  o->t = t;
  o->i0 = i0, o->i1 = i1, o->fwd = fwd, o->lag = lag;
}

/* the turn vector of run_duty against (1 - d) k(psi0) + d <k> of the polar
 * plot at the middle pose: within 5 % of the prediction's magnitude, as a
 * vector. Returns the observed turn vector and <k>. */
static void check_duty(double duty, double duration_s, double obs[2], double kmean[2]) {
  duty_run o;
  run_duty(duty, duration_s, obs, &o);
  const bw_traj t = o.t;
  const int i0 = o.i0, i1 = o.i1;
  const double fwd = o.fwd, lag = o.lag;
  double k[NPSI][2], pred[2];
  polar_at(&t, (i0 + i1) / 2, k, kmean);
  for (int q = 0; q < 2; ++q) pred[q] = (1 - duty) * k[0][q] + duty * kmean[q];
  double dev = hypot(obs[0] - pred[0], obs[1] - pred[1]), mp = hypot(pred[0], pred[1]);
  print_message("bearing, duty %.2f by distance (P = %.3f m): %.4f m forward in [%.3f, %.3f] s; "
                "turn vector (%.4f, %.4f) 1/m vs (1 - d) k(0) + d <k> = (%.4f, %.4f): %.2f %%; "
                "k(0) (%.4f, %.4f), <k> (%.4f, %.4f); tip lag <= %.1f deg, pitch %.2f deg\n",
                duty, PERIOD_M, fwd, t.t[i0], t.t[i1], obs[0], obs[1], pred[0], pred[1],
                100 * dev / mp, k[0][0], k[0][1], kmean[0], kmean[1], lag / BW_DEG,
                t.rpy[3 * (t.n - 1) + 1] / BW_DEG);
  assert_true(dev < 0.05 * mp);
  bw_traj_free(&o.t);
}

/* Duty-cycled spin, d = 0.5: half of every 15 mm forward one turn, half at
 * psi0 = 0. The turn vector is the mean of the held bevel's and a turn's,
 * not zero and not k(0). */
static void test_duty_bearing(void **state) {
  (void)state;
  double obs[2], km[2];
  check_duty(0.5, 4.0, obs, km);
  /* between k(0) (turns toward +e2) and <k> (no e2 part) */
  assert_true(obs[1] > 0.2 && obs[1] < 1.0);
}

/* Constant spin (d = 1: one turn per 15 mm forward): the robot turns at
 * <k>, a helix about a drift that climbs (k2 < 0 lifts the nose) at
 * 2 1/m: under bearing every bevel roll climbs, so the asymmetry does not
 * average away; sideways (k3) it averages out. */
static void test_spin_helix_bearing(void **state) {
  (void)state;
  double obs[2], km[2];
  check_duty(1.0, 4.0, obs, km);
  assert_true(km[0] < -1.5 && fabs(km[1]) < 0.05 * fabs(km[0]));
  assert_true(obs[0] < -1.5);
}

/* held, the duty cycle by distance, d = 0.5: (1 - d) kappa within 0.05
 * kappa, kappa the steady turn at psi0 = 0 at the run's middle pose (held:
 * <k> = 0). The time basis fails here when a turn spans few strokes (T = 1
 * s: 0.38 kappa, docs/cosim.md); counted in distance, a turn samples psi
 * evenly however the robot slides. */
static void test_duty_held_distance(void **state) {
  (void)state;
  g_weight = "held";
  double obs[2], k0[2];
  duty_run o;
  run_duty(0.5, 4.0, obs, &o);
  steady_at(&o.t, (o.i0 + o.i1) / 2, 0, k0);
  print_message("held, duty 0.50 by distance (P = %.3f m): %.4f m forward; curvature %.4f 1/m "
                "= %.3f kappa (kappa %.4f 1/m); pitch turn %.2g 1/m; tip lag <= %.1f deg\n",
                PERIOD_M, o.fwd, obs[1], obs[1] / k0[1], k0[1], obs[0], o.lag / BW_DEG);
  assert_true(k0[1] > 1.0 && fabs(k0[0]) < 1e-9);
  assert_true(fabs(obs[1] - 0.5 * k0[1]) < 0.05 * k0[1]);
  bw_traj_free(&o.t);
  g_weight = "bearing";
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_duty_bearing),
      cmocka_unit_test(test_spin_helix_bearing),
      cmocka_unit_test(test_duty_held_distance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
