/* tests/test_steer3d.c — the co-simulation steering in 3D (docs/cosim.md):
 * its turn vector against the quasi-static balance solved independently
 * (tests/steer_balance.h: GSL's hybrid root finder on the kernel, the robot's
 * surface built here), per weight mode and bevel roll; duty-cycled spin;
 * a flat nose under each weight mode; a sub-threshold load. Runs are short
 * and meshes coarse (ASan). */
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
#include "steer_balance.h"

static char err[2048];

#include "test_rot.h"
#include "test_spec.h"


/* the distance slid forward and backward from sample i0 on */
typedef struct {
  int i0;
  double dist_fwd, dist_back, dt;
} path_acc;

static bw_status on_sample(void *user, const bw_traj *t, int i) {
  path_acc *a = user;
  double v = t->v_axial[i];
  if (i > a->i0 && v > 0) a->dist_fwd += v * a->dt;
  if (i > a->i0 && v < 0) a->dist_back -= v * a->dt;
  return BW_OK;
}

/* the robot's body centres of mass (shell frame, as built) and masses */
typedef struct {
  double com[BW_ROBOT_NBODY][3], mass[BW_ROBOT_NBODY];
} robot_mass;

/* build, read the masses, run */
static bw_status run_spec(const bw_spec *s, bw_traj *t, bw_run_summary *sum,
                          const bw_cosim_hooks *h, robot_mass *rm) {
  bw_cosim *c = NULL;
  bw_status st = bw_spec_cosim_create(s, &c, err, sizeof err);
  if (st != BW_OK) fail_msg("create: %s", err);
  if (rm) {
    bw_robot *r = bw_cosim_robot(c);
    bw_engine *e = bw_robot_engine(r);
    bw_pose p0;
    assert_int_equal(bw_robot_body_pose(r, BW_ROBOT_SHELL, &p0, NULL), BW_OK);
    for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
      bw_engine_body_state bs;
      bw_engine_mass bm;
      bw_engine_body eb = bw_robot_engine_body(r, (bw_robot_body)b);
      assert_int_equal(bw_engine_body_get(e, eb, &bs), BW_OK);
      bw_engine_body_mass(e, eb, &bm);
      rm->mass[b] = bm.mass_kg;
      for (int i = 0; i < 3; ++i) rm->com[b][i] = bs.com_m[i] - p0.pos_m[i];
    }
  }
  st = bw_cosim_run(c, t, sum, h, err, sizeof err);
  bw_cosim_free(c);
  return st;
}

/* the independent balance at the pose of sample i of t (tip rolled to psi),
 * for direction sg: the turn vector (k2, k3) in that pose's shell frame */
typedef struct {
  bw_medium_def med;
  bw_robot_geometry_def geo;
  bw_cosim_weight weight;
  robot_mass rm;
  double gravity;
} indep;

/* k: the root of least residual; k3lo, k3hi: the range of k3 over every
 * root found from the starts (a symmetric balance can have more than one) */
static double last_r[4]; /* the best root of the last indep_turn */
static void indep_turn(const indep *in, const bw_traj *t, int i, double psi, double sg,
                       double k[2], double *res, double *k3lo, double *k3hi) {
  sb_problem b;
  memset(&b, 0, sizeof b);
  assert_int_equal(bw_medium_init(&b.med, &in->med, err, sizeof err), BW_OK);
  assert_true(sb_part_mesh(&in->geo, 0, 0.0, &b.shell, err, sizeof err));
  assert_true(sb_part_mesh(&in->geo, 1, psi, &b.tip, err, sizeof err));
  assert_int_equal(bw_medium_work_init(&b.ws, &b.shell, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_work_init(&b.wt, &b.tip, err, sizeof err), BW_OK);
  assert_int_equal(bw_pose_from_quat(&b.pose, &t->pos[3 * i], &t->quat[4 * i], err, sizeof err),
                   BW_OK);
  const double *R = b.pose.rot;
  double L = in->geo.length_m;
  for (int j = 0; j < 3; ++j) b.ref[j] = b.pose.pos_m[j] + 0.5 * L * R[3 * j];
  b.sg = sg;
  b.length_m = L;
  b.n = 4;
  if (in->weight == BW_COSIM_WEIGHT_BALANCE) {
    /* the whole weight, each body at its centre of mass */
    for (int q = 0; q < BW_ROBOT_NBODY; ++q) {
      double c[3], fg[3] = {0, 0, -in->rm.mass[q] * in->gravity}, o[3];
      memcpy(o, in->rm.com[q], sizeof o);
      if (q == BW_ROBOT_TIP) { /* the tip's centre of mass rolls with it */
        double y = o[1], z = o[2];
        o[1] = cos(psi) * y - sin(psi) * z;
        o[2] = sin(psi) * y + cos(psi) * z;
      }
      for (int j = 0; j < 3; ++j)
        c[j] = b.pose.pos_m[j] + R[3 * j] * o[0] + R[3 * j + 1] * o[1] + R[3 * j + 2] * o[2] -
               b.ref[j];
      b.ext_f[2] += fg[2];
      b.ext_m[0] += c[1] * fg[2];
      b.ext_m[1] += -c[0] * fg[2];
    }
  } else {
    /* bearing: the bed must carry the weight statically (its resistance to
     * sinking, unit motion down along e3, above the weight): nothing of it
     * enters the balance */
    double r0[4] = {0, 0, 0, 0}, G[4];
    double W = 0;
    for (int q = 0; q < BW_ROBOT_NBODY; ++q) W += in->rm.mass[q] * in->gravity;
    sb_problem down = b;
    down.sg = 0.0;
    down.n = 4;
    /* v = -e3 (sg 0: no axial part) */
    r0[1] = -1.0;
    sb_residual(&down, r0, G);
    assert_true(G[1] > W);
  }
  double r[4] = {0, 0, 0, 0};
  *res = 1e9;
  const double starts[6][4] = {{1e-3, 1e-3, 0.1, 0.1}, {-1e-3, -1e-3, -0.1, -0.1},
                               {1e-3, -1e-3, 0.1, -0.1}, {-1e-3, 1e-3, -0.1, 0.1},
                               {1e-3, -1e-3, -0.5, 0.5}, {-1e-3, -1e-3, -0.5, -0.5}};
  *k3lo = INFINITY, *k3hi = -INFINITY;
  for (int q = 0; q < 6; ++q) {
    double x[4];
    memcpy(x, starts[q], sizeof x);
    double m = sb_solve(&b, x);
    if (m < *res) *res = m, memcpy(r, x, sizeof r);
    if (m < 0.01) *k3lo = fmin(*k3lo, x[3]), *k3hi = fmax(*k3hi, x[3]);
  }
  k[0] = r[2];
  k[1] = r[3];
  memcpy(last_r, r, sizeof r);
  bw_medium_work_free(&b.ws);
  bw_medium_work_free(&b.wt);
  bw_mesh_free(&b.shell);
  bw_mesh_free(&b.tip);
}

static double angle_deg(const double a[2], const double b[2]) {
  return fabs(atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])) / BW_DEG;
}

/* the spec of the turn runs: plain 30 deg bevel, no fin, the s_curve
 * actuator moving forward, the tip rolled to psi before the measurement */
#define TURN_T0 0.3 /* s: the tip has reached psi (rate limit 3600 deg/s) */
static double g_bevel_deg = 30;
static double g_heave[2]; /* the last check_turn: rise of the reference point, observed and
                             predicted, m */
static void turn_spec(bw_spec *s, bw_cosim_weight w, double psi_deg, double depth, double zeta) {
  spec_with(s, "actuator.freq_hz=5", "actuator.fmax_n=2", "robot.stop_side=front",
            "medium.law=rft", "sim.duration_s=2.6", "sim.dt_s=1e-3",
            "sim.sample_hz=1000", "cosim.mesh_edge_m=0.008", "cosim.medium_every=20",
            "actuator.tip_rate_deg_s=3600", "actuator.tip_torque_nm=10", NULL);
  set(s, "cosim.weight=%s", bw_cosim_weight_name(w));
  set(s, "robot.bevel_deg=%.17g", g_bevel_deg);
  set(s, "steering.roll_deg=%.17g", psi_deg);
  set(s, "robot.depth_m=%.17g", depth);
  set(s, "medium.rft_zeta=%.17g", zeta);
}

/* the co-simulation's turn from TURN_T0 to the end against
 * k_fwd d_fwd + k_back d_back of the independent balance at the pose of
 * TURN_T0: magnitude within 5 %, direction (in the plane normal to the axis)
 * within 3 deg */
static void check_turn(bw_cosim_weight w, double psi_deg, double depth, double zeta,
                       double out_k[2]) {
  bw_spec s;
  turn_spec(&s, w, psi_deg, depth, zeta);
  path_acc acc = {(int)lround(TURN_T0 * 1000), 0, 0, 1e-3};
  bw_cosim_hooks h = {0};
  h.user = &acc;
  h.sample = on_sample;
  bw_traj t;
  bw_run_summary sum;
  indep in;
  assert_int_equal(run_spec(&s, &t, &sum, &h, &in.rm), BW_OK);
  assert_false(sum.stopped);
  int i0 = acc.i0, i1 = t.n - 1;
  /* the tip is at psi */
  assert_true(fabs(t.psi[i0] - psi_deg * BW_DEG) < 0.01);
  double th[3];
  rotation_between(&t.quat[4 * i0], &t.quat[4 * i1], th);
  double obs[2] = {th[1], th[2]};
  bw_spec_cosim d;
  assert_int_equal(bw_spec_cosim_def(&s, &d, err, sizeof err), BW_OK);
  in.med = d.def.medium;
  in.geo = d.def.robot.geometry;
  in.weight = w;
  in.gravity = s.medium.gravity_m_s2;
  /* the prediction along the path: NSUB pieces, the balance at each piece's
   * middle pose times the distance slid each way in the piece, rotated into
   * the frame of the first sample */
  enum { NSUB = 3 };
  double pred[2] = {0, 0}, kf[2] = {0, 0}, kb[2], rf = 0, rb = 0, ylo = 0, yhi = 0, heave_p = 0;
  double R0[9];
  quat_mat(&t.quat[4 * i0], R0);
  for (int j = 0; j < NSUB; ++j) {
    int a = i0 + (i1 - i0) * j / NSUB, b = i0 + (i1 - i0) * (j + 1) / NSUB, m = (a + b) / 2;
    double df = 0, db = 0;
    for (int i = a + 1; i <= b; ++i) {
      if (t.v_axial[i] > 0) df += t.v_axial[i] * 1e-3;
      if (t.v_axial[i] < 0) db -= t.v_axial[i] * 1e-3;
    }
    double f2[2], b2[2], r1, r2, flo, fhi, blo, bhi;
    indep_turn(&in, &t, m, psi_deg * BW_DEG, 1.0, f2, &r1, &flo, &fhi);
    double sf[2] = {last_r[0], last_r[1]};
    indep_turn(&in, &t, m, psi_deg * BW_DEG, -1.0, b2, &r2, &blo, &bhi);
    double sb[2] = {last_r[0], last_r[1]};
    ylo += flo * df + blo * db;
    yhi += fhi * df + bhi * db;
    rf = fmax(rf, r1), rb = fmax(rb, r2);
    if (j == 0) kf[0] = f2[0], kf[1] = f2[1], kb[0] = b2[0], kb[1] = b2[1];
    /* (0, k2, k3) in the middle pose's frame -> world -> the first frame */
    double Rm[9], kw[3];
    quat_mat(&t.quat[4 * m], Rm);
    /* the reference point moves along sg e1 + s2 e2 + s3 e3 per unit slid */
    heave_p += df * (Rm[6] + sf[0] * Rm[7] + sf[1] * Rm[8]) +
               db * (-Rm[6] + sb[0] * Rm[7] + sb[1] * Rm[8]);
    double kl[3] = {0, f2[0] * df + b2[0] * db, f2[1] * df + b2[1] * db};
    for (int r = 0; r < 3; ++r) kw[r] = Rm[3 * r] * kl[0] + Rm[3 * r + 1] * kl[1] + Rm[3 * r + 2] * kl[2];
    pred[0] += R0[1] * kw[0] + R0[4] * kw[1] + R0[7] * kw[2];
    pred[1] += R0[2] * kw[0] + R0[5] * kw[1] + R0[8] * kw[2];
  }
  double mo = hypot(obs[0], obs[1]), mp = hypot(pred[0], pred[1]);
  double R1[9];
  quat_mat(&t.quat[4 * i1], R1);
  g_heave[0] = t.pos[3 * i1 + 2] + 0.1 * R1[6] - (t.pos[3 * i0 + 2] + 0.1 * R0[6]);
  g_heave[1] = heave_p;
  print_message("%-7s psi %4.0f depth %.3f: k_fwd (%.4f, %.4f) k_back (%.4f, %.4f) 1/m, slid "
                "%.4f / %.4f m; turn (%.5f, %.5f) rad vs (%.5f, %.5f): %+.2f %%, %.2f deg\n",
                bw_cosim_weight_name(w), psi_deg, depth, kf[0], kf[1], kb[0], kb[1], acc.dist_fwd,
                acc.dist_back, obs[0], obs[1], pred[0], pred[1], 100 * (mo / mp - 1),
                angle_deg(obs, pred));
  print_message("   rise of the reference point %.4f mm, predicted %.4f mm\n", 1e3 * g_heave[0],
                1e3 * g_heave[1]);
  print_message("   roll of the shell %.3f -> %.3f deg, turn about e1 %.5f rad, psi %.3f deg\n",
                t.rpy[3 * i0] / BW_DEG, t.rpy[3 * i1] / BW_DEG, th[0], t.psi[i1] / BW_DEG);
  assert_true(rf < 0.01 && rb < 0.01);
  assert_true(acc.dist_fwd > 0.015); /* a real displacement */
  assert_true(fabs(mo / mp - 1.0) < 0.05);
  if (yhi - ylo > 0.05 * mp) {
    /* more than one root (a bevel facing down with the weight in the
     * balance: the symmetric root and a pair that turn left or right): the
     * co-simulation follows one of them, so its turn about e3 lies in their
     * range, and about e2 it is the balance's */
    print_message("   several roots: turn about e3 in [%.5f, %.5f] rad\n", ylo, yhi);
    assert_true(obs[1] >= ylo - 0.05 * mp && obs[1] <= yhi + 0.05 * mp);
    assert_true(fabs(obs[0] / pred[0] - 1.0) < 0.05);
  } else {
    assert_true(angle_deg(obs, pred) < 3.0);
  }
  if (out_k) out_k[0] = kf[0], out_k[1] = kf[1];
  bw_traj_free(&t);
}

static const double PSIS[] = {0, 45, 90, 180, -90};

static double k_bearing[5][2];
static int have_bearing;

/* the bearing mode's turn vectors over PSIS (each checked against the
 * independent balance), computed once by whichever test needs them first */
static void bearing_turns(void) {
  if (have_bearing) return;
  for (int q = 0; q < 5; ++q)
    check_turn(BW_COSIM_WEIGHT_BEARING, PSIS[q], 0.045, BW_RFT_ZETA_PAPER, k_bearing[q]);
  have_bearing = 1;
}

static void test_turn_bearing(void **state) {
  (void)state;
  bearing_turns();
  double(*k)[2] = k_bearing;
  /* the weight carried statically: every bevel climbs (k2 < 0 lifts the
   * nose), even one facing down; up and down are not mirror images */
  for (int q = 0; q < 5; ++q) assert_true(k[q][0] < 0);
  assert_true(fabs(k[2][0]) > 1.5 * fabs(k[4][0]));
}

static void test_turn_balance(void **state) {
  (void)state;
  double k[5][2];
  for (int q = 0; q < 5; ++q) check_turn(BW_COSIM_WEIGHT_BALANCE, PSIS[q], 0.045, BW_RFT_ZETA_PAPER, k[q]);
  /* with the weight in the balance a level bevel (psi 0, 180) climbs far
   * less than with the weight carried (k2 larger; a bevel facing up climbs
   * as much: the weight sinks it onto its bevel) */
  bearing_turns(); /* whether or not test_turn_bearing ran first */
  for (int q = 0; q < 5; q += 3) assert_true(k[q][0] > 0.5 * k_bearing[q][0]);
}

/* deep: 0.3 m with zeta scaled by 0.045 / 0.3 (the same stresses at the
 * axis): the depth gradient across the robot is 7 times smaller, and a bevel
 * facing up still turns faster than one facing down (the law's own
 * asymmetry) */
static void test_turn_deep(void **state) {
  (void)state;
  double up[2], down[2];
  double z = BW_RFT_ZETA_PAPER * 0.045 / 0.3;
  check_turn(BW_COSIM_WEIGHT_BEARING, 90, 0.3, z, up);
  check_turn(BW_COSIM_WEIGHT_BEARING, -90, 0.3, z, down);
  assert_true(fabs(up[0]) > 1.2 * fabs(down[0]));
}

/* A flat nose (no bevel): symmetric left-right, so it can only pitch and
 * heave. Held: neither (the rows hold heave and pitch, the balance is
 * planar and sits at its corner). Bearing: the nose's lift acts alone and
 * lifts it; balance: the weight too. Depth (the rise of the reference point)
 * and pitch follow the independent balance within 5 %. */
static void test_flat_nose(void **state) {
  (void)state;
  g_bevel_deg = 90;
  {
    bw_spec s;
    turn_spec(&s, BW_COSIM_WEIGHT_HELD, 0, 0.045, BW_RFT_ZETA_PAPER);
    bw_traj t;
    bw_run_summary sum;
    assert_int_equal(run_spec(&s, &t, &sum, NULL, NULL), BW_OK);
    assert_true(sum.path_length_m > 0.02);
    double dz = 0, pitch = 0;
    for (int i = 0; i < t.n; ++i) {
      dz = fmax(dz, fabs(t.pos[3 * i + 2] + 0.045));
      pitch = fmax(pitch, fabs(t.rpy[3 * i + 1]));
    }
    print_message("held flat nose: |dz| <= %.3g m, |pitch| <= %.3g rad over %.4f m\n", dz, pitch,
                  sum.path_length_m);
    assert_true(dz < 1e-6 && pitch < 1e-6);
    bw_traj_free(&t);
  }
  for (int m = 0; m < 2; ++m) {
    bw_cosim_weight w = m ? BW_COSIM_WEIGHT_BALANCE : BW_COSIM_WEIGHT_BEARING;
    double k[2];
    check_turn(w, 0, 0.045, BW_RFT_ZETA_PAPER, k);
    assert_true(fabs(g_heave[0] / g_heave[1] - 1.0) < 0.05);
    if (!m) assert_true(g_heave[0] > 0.001); /* bearing: the nose's lift raises it */
  }
  g_bevel_deg = 30;
}

/* below the breakaway load the robot does not move in any direction, in any
 * weight mode (the rows hold all six directions while the shell sticks) */
static void test_sub_threshold(void **state) {
  (void)state;
  for (int m = 0; m < 3; ++m) {
    bw_spec s;
    turn_spec(&s, (bw_cosim_weight)m, 45, 0.045, BW_RFT_ZETA_PAPER);
    set(&s, "actuator.fmax_n=0.3");
    set(&s, "sim.duration_s=1");
    bw_traj t;
    bw_run_summary sum;
    assert_int_equal(run_spec(&s, &t, &sum, NULL, NULL), BW_OK);
    double dmax = 0, amax = 0;
    for (int i = 0; i < t.n; ++i) {
      for (int k = 0; k < 3; ++k) dmax = fmax(dmax, fabs(t.pos[3 * i + k] - t.pos[k]));
      double th[3];
      rotation_between(&t.quat[0], &t.quat[4 * i], th);
      amax = fmax(amax, hypot(hypot(th[0], th[1]), th[2]));
    }
    print_message("%s, 0.3 N: max displacement %.3g m, rotation %.3g rad\n",
                  bw_cosim_weight_name((bw_cosim_weight)m), dmax, amax);
    assert_true(dmax < 1e-9 && amax < 1e-9);
    bw_traj_free(&t);
  }
}

/* forward distance slid while the tip spins and while it holds (period T,
 * spinning the first d T of each) */
typedef struct {
  double T, d, spin, hold, dt;
} duty_acc;

static bw_status on_duty(void *user, const bw_traj *t, int i) {
  duty_acc *a = user;
  double v = t->v_axial[i];
  if (i == 0 || v <= 0) return BW_OK;
  double ph = fmod(t->t[i], a->T) / a->T;
  if (ph < a->d) a->spin += v * a->dt;
  else a->hold += v * a->dt;
  return BW_OK;
}

/* Duty-cycled spinning under held: each period T = 4 s the tip turns once
 * in d T and holds psi0 = 0 for (1 - d) T (a turn spans 5 to 15 actuator
 * cycles, so the intermittent sliding samples psi evenly). Over whole turns
 * the bevel's lateral push averages out (held: k3(180 - psi) = -k3(psi)), so
 * the path turns by kappa times the distance slid while holding: its
 * curvature is (1 - d) kappa within 0.05 kappa (kappa: d = 0), the needle
 * model's rule. The speed depends on where the bevel faces (0.011 to 0.025
 * m/s forward at fixed psi), so the share d' of the distance slid while
 * spinning is not exactly d (printed with 1 - d'). */
static void test_duty_spin_held(void **state) {
  (void)state;
  const double duty[4] = {0, 0.25, 0.5, 0.75};
  double kappa0 = 0;
  for (int q = 0; q < 4; ++q) {
    bw_spec s;
    turn_spec(&s, BW_COSIM_WEIGHT_HELD, 0, 0.045, BW_RFT_ZETA_PAPER);
    set(&s, "sim.duration_s=8");
    set(&s, "steering.spin_period_s=4");
    set(&s, "steering.spin_duty=%.17g", duty[q]);
    duty_acc acc = {4.0, duty[q], 0, 0, 1e-3};
    bw_cosim_hooks h = {0};
    h.user = &acc;
    h.sample = on_duty;
    bw_traj t;
    bw_run_summary sum;
    assert_int_equal(run_spec(&s, &t, &sum, &h, NULL), BW_OK);
    double yaw = t.rpy[3 * (t.n - 1) + 2], dist = acc.spin + acc.hold;
    double kappa = yaw / dist, dprime = acc.spin / dist;
    if (q == 0) kappa0 = kappa;
    print_message("held, duty %.2f: yaw %.5f rad over %.4f m forward, %.4f 1/m = %.3f kappa; "
                  "distance share spinning d' = %.3f, (1 - d') = %.3f; shell roll %.3f deg\n",
                  duty[q], yaw, dist, kappa, kappa / kappa0, dprime, 1 - dprime,
                  t.rpy[3 * (t.n - 1)] / BW_DEG);
    assert_true(kappa0 > 0.5);
    assert_true(fabs(kappa - (1 - duty[q]) * kappa0) < 0.05 * kappa0);
    bw_traj_free(&t);
  }
}

/* A robot that climbs out stops there with a status: bearing, bevel facing
 * up, 20 mm deep (the axis 4 mm below the shell's top): the run ends early
 * with BW_OK, stopped, the message naming the time, the last sample at it
 * and a point of the axis at the surface (within a step's travel) */
static void test_breach_stops(void **state) {
  (void)state;
  bw_spec s;
  turn_spec(&s, BW_COSIM_WEIGHT_BEARING, 90, 0.02, BW_RFT_ZETA_PAPER);
  set(&s, "sim.duration_s=20");
  set(&s, "sim.sample_hz=100");
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL, NULL), BW_OK);
  print_message("breach: %s; %d samples, last at t = %.4f s\n", sum.stop_msg, t.n, t.t[t.n - 1]);
  assert_true(sum.stopped);
  assert_non_null(strstr(sum.stop_msg, "breached the surface at t = "));
  assert_true(t.t[t.n - 1] < 20.0);
  double tb = atof(strstr(sum.stop_msg, "t = ") + 4);
  assert_true(fabs(tb - t.t[t.n - 1]) < 1e-6);
  /* the front of the axis (0.2 m ahead of the rear face centre) reached z = 0 */
  double R[9];
  quat_mat(&t.quat[4 * (t.n - 1)], R);
  const double *p = &t.pos[3 * (t.n - 1)];
  double zf = p[2] + 0.2 * R[6], zr = p[2];
  assert_true(fmax(zf, zr) > 0.0 && fmax(zf, zr) < 1e-4);
  bw_traj_free(&t);
}

/* robot.start_position_m and start_rpy_deg place the shell: the first sample
 * is the given pose (yaw 30 deg, pitch -10 deg: nose up) */
static void test_start_pose(void **state) {
  (void)state;
  bw_spec s;
  turn_spec(&s, BW_COSIM_WEIGHT_HELD, 0, 0.045, BW_RFT_ZETA_PAPER);
  set(&s, "sim.duration_s=0.01");
  set(&s, "robot.start_position_m=0.1, -0.05, -0.08");
  set(&s, "robot.start_rpy_deg=0, -10, 30");
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL, NULL), BW_OK);
  const double want[3] = {0.1, -0.05, -0.08};
  for (int k = 0; k < 3; ++k) assert_true(fabs(t.pos[k] - want[k]) < 1e-12);
  double R[9];
  quat_mat(&t.quat[0], R);
  /* the axis R e_x = (cos p cos y, cos p sin y, -sin p) with pitch p = -10 deg */
  double p = -10 * BW_DEG, y = 30 * BW_DEG;
  assert_true(fabs(R[0] - cos(p) * cos(y)) < 1e-12 && fabs(R[3] - cos(p) * sin(y)) < 1e-12 &&
              fabs(R[6] + sin(p)) < 1e-12);
  bw_traj_free(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_turn_bearing),
      cmocka_unit_test(test_turn_balance),
      cmocka_unit_test(test_turn_deep),
      cmocka_unit_test(test_flat_nose),
      cmocka_unit_test(test_sub_threshold),
      cmocka_unit_test(test_duty_spin_held),
      cmocka_unit_test(test_breach_stops),
      cmocka_unit_test(test_start_pose),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
