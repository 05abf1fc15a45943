/* tests/test_robot.c — the robot built in the engine: actuators, the tip
 * motor following a roll schedule, the tip's reaction torque on a free shell
 * (angular momentum about the axis conserved), a box obstacle, divergence,
 * two worlds on two threads, and robot.mesh / robot.tip_mesh from files. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "robot.h"
#include "test_engine_fixture.h"

static const double deg = BW_PI / 180.0;

static bw_engine *world(double dt, int gravity) {
  char err[256];
  bw_engine_def ed = bw_engine_default();
  ed.dt_s = dt;
  if (!gravity) ed.gravity_m_s2[2] = 0.0;
  bw_engine *e = bw_engine_create(&ed, err, sizeof err);
  assert_non_null(e);
  return e;
}

static bw_robot *build(bw_engine *e, const bw_robot_def *d) {
  char err[256];
  bw_robot *r = NULL;
  bw_status st = bw_robot_build(e, d, &r, err, sizeof err);
  if (st != BW_OK) print_error("%s\n", err);
  assert_int_equal(st, BW_OK);
  return r;
}

/* hold the shell in place as a stuck medium would: 3 linear and 3 angular
 * world axes with large bounds */
static void hold_shell(bw_robot *r) {
  char err[256];
  bw_engine_stick_bounds b;
  memset(&b, 0, sizeof b);
  b.nlin = b.nang = 3;
  for (int i = 0; i < 3; ++i) {
    b.lin_axis[i][i] = b.ang_axis[i][i] = 1.0;
    b.lin_fwd_n[i] = b.lin_back_n[i] = 100.0;
    b.ang_fwd_nm[i] = b.ang_back_nm[i] = 10.0;
  }
  assert_int_equal(bw_robot_set_stick(r, &b, err, sizeof err), BW_OK);
}

/* ---- actuators ---- */

static void test_solenoid(void **state) {
  (void)state;
  bw_solenoid_def s = bw_solenoid_default();
  /* square wave: on for the first half of each 0.1 s period, on at t = 0 */
  assert_int_equal(bw_solenoid_eta(&s, 0.0), 1);
  assert_int_equal(bw_solenoid_eta(&s, 0.0499), 1);
  assert_int_equal(bw_solenoid_eta(&s, 0.05), 0);
  assert_int_equal(bw_solenoid_eta(&s, 0.0999), 0);
  assert_int_equal(bw_solenoid_eta(&s, 0.1 * 3), 1); /* 0.30000000000000004 */
  /* eq. (7) with saturation to [0, F_max] */
  assert_true(fabs(bw_solenoid_force(&s, 0.01, 0.002) - (2.0 - 200.0 * 0.002)) < 1e-15);
  assert_true(bw_solenoid_force(&s, 0.01, 0.02) == 0.0);   /* 2 - 4 < 0 -> 0 */
  assert_true(bw_solenoid_force(&s, 0.01, -0.01) == 2.0);  /* 4 > F_max -> F_max */
  assert_true(bw_solenoid_force(&s, 0.07, -0.01) == 0.0);  /* off */
  s.saturate = 0;
  assert_true(fabs(bw_solenoid_force(&s, 0.01, -0.01) - 4.0) < 1e-15);
  assert_true(fabs(bw_solenoid_force(&s, 0.01, 0.02) + 2.0) < 1e-15);
  /* voltage interface: linear map, then a table */
  s.volts = 11.5;
  assert_true(fabs(bw_solenoid_fmax(&s) - 2.3) < 1e-15);
  s.table_n = 3;
  double v[3] = {8.5, 10.0, 11.5}, f[3] = {1.2, 2.0, 2.6};
  memcpy(s.table_volts, v, sizeof v);
  memcpy(s.table_fmax_n, f, sizeof f);
  s.volts = 10.75;
  assert_true(fabs(bw_solenoid_fmax(&s) - 2.3) < 1e-12);
  s.volts = 20.0;
  assert_true(bw_solenoid_fmax(&s) == 2.6);
  char err[128];
  assert_int_equal(bw_solenoid_check(&s, err, sizeof err), BW_OK);
  s.table_volts[2] = 9.0;
  assert_int_equal(bw_solenoid_check(&s, err, sizeof err), BW_EINPUT);
  s = bw_solenoid_default();
  s.duty = 1.0;
  assert_int_equal(bw_solenoid_check(&s, err, sizeof err), BW_EINPUT);
}

/* the robot's psi(t) is the needle model's: one definition */
static void test_roll_shared_with_needle(void **state) {
  (void)state;
  bw_roll_def r = bw_roll_default();
  r.nsched = 2;
  r.sched[0] = (bw_kin_point){0.0, 0.0};
  r.sched[1] = (bw_kin_point){1.0, BW_PI};
  r.mode = BW_NEEDLE_ROLL_DUTY;
  r.duty_period_s = 0.4;
  r.duty = 0.25;
  bw_needle_def n = bw_needle_default();
  bw_roll_to_needle(&r, &n);
  for (double t = 0.0; t < 2.0; t += 0.013)
    assert_true(bw_roll_at(&r, t, 0.0) == bw_needle_roll_at(&n, r.sched, r.nsched, t));
  /* by distance: the same function of the distance slid */
  r.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  r.duty_period_m = 0.004;
  bw_roll_to_needle(&r, &n);
  for (double x = 0.0; x < 0.02; x += 1.3e-4)
    assert_true(bw_roll_at(&r, 1.5, x) == bw_needle_roll_at_slid(&n, r.sched, r.nsched, 1.5, x));
  /* the motor loop: feed-forward plus gain, clamped at the rate limit */
  bw_tipmotor_def m = bw_tipmotor_default();
  assert_true(fabs(bw_tipmotor_rate(&m, 0.0, 0.01, 1.0) - (1.0 + 50.0 * 0.01)) < 1e-15);
  assert_true(fabs(bw_tipmotor_rate(&m, 0.0, 3.0, 0.0) - 2.0 * BW_PI) < 1e-15);
  assert_true(fabs(bw_tipmotor_rate(&m, 0.0, -3.0, 0.0) + 2.0 * BW_PI) < 1e-15);
}

/* the inner mass's Coulomb friction: a load 0.1 % below mu1 m2 g leaves it
 * stuck to the shell (to rounding, not "small"); 0.1 % above, it slides with
 * exactly the kinetic force (x_n = a dt^2 n (n + 1) / 2 of semi-implicit Euler) */
static double inner_push(double load_frac, double *xdot) {
  bw_engine *e = world(1e-4, 0);
  bw_robot_def d = bw_robot_default();
  d.solenoid.fmax_n = 0.0;
  d.spring_n_m = d.impact_spring_n_m = 0.0;
  bw_robot *r = build(e, &d);
  hold_shell(r);
  char err[256];
  const double fc = d.inner_friction * d.inner_mass_kg * d.gravity_m_s2;
  for (int i = 0; i < 10000; ++i) {
    assert_int_equal(bw_robot_pre_step(r, err, sizeof err), BW_OK);
    bw_engine_body_state bs;
    bw_engine_body_get(e, bw_robot_engine_body(r, BW_ROBOT_INNER), &bs);
    /* backward on the inner mass: x = s1 - s2 grows */
    double F[3] = {-load_frac * fc, 0.0, 0.0};
    assert_int_equal(bw_robot_add_wrench(r, BW_ROBOT_INNER, F, NULL, bs.com_m), BW_OK);
    assert_int_equal(bw_robot_step(r, err, sizeof err), BW_OK);
  }
  bw_robot_snapshot s;
  bw_robot_get_snapshot(r, &s);
  assert_true(s.s1_m == 0.0);
  *xdot = s.xdot_m_s;
  bw_robot_free(r);
  bw_engine_destroy(e);
  return s.x_m;
}

static void test_inner_friction_exact(void **state) {
  (void)state;
  double v, x = inner_push(0.999, &v);
  print_message("inner stick at 0.999 bound: x = %.3g m, xdot = %.3g m/s after 1 s\n", x, v);
  assert_true(fabs(x) < 1e-15 && fabs(v) < 1e-15);
  x = inner_push(1.001, &v);
  bw_robot_def d = bw_robot_default();
  double fc = d.inner_friction * d.inner_mass_kg * d.gravity_m_s2;
  double a = 0.001 * fc / d.inner_mass_kg, n = 10000, dt = 1e-4;
  double expect = 0.5 * a * dt * dt * n * (n + 1);
  print_message("inner slip at 1.001 bound: x = %.9e m, expected %.9e m\n", x, expect);
  assert_true(fabs(x - expect) < 1e-9 * expect);
  assert_true(fabs(v - a * n * dt) < 1e-9 * a * n * dt);
}

/* the shell's stick handle: in 1-D check mode with bounds that hold the
 * shell, the rows' axial force is the only axial force on the robot from
 * outside, so each step it equals the change of the robot's axial momentum,
 * (m_shell + m_tip) dv1 + m2 dv2 with v2 = v1 - xdot */
static void test_stick_force_momentum(void **state) {
  (void)state;
  const double dt = 1e-4;
  bw_engine *e = world(dt, 1);
  bw_robot_def d = bw_robot_default();
  d.check_1d = 1;
  d.check_fwd_n = d.check_back_n = 50.0;
  bw_robot *r = build(e, &d);
  bw_engine_stick s = bw_robot_stick(r);
  char err[256];
  double m[BW_ROBOT_NBODY];
  for (int k = 0; k < BW_ROBOT_NBODY; ++k) {
    bw_engine_mass bm;
    bw_engine_body_mass(e, bw_robot_engine_body(r, (bw_robot_body)k), &bm);
    m[k] = bm.mass_kg;
  }
  double worst = 0.0, peak = 0.0;
  for (int i = 0; i < 2000; ++i) {
    bw_robot_snapshot a, b;
    bw_robot_get_snapshot(r, &a);
    assert_int_equal(bw_robot_pre_step(r, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_step(r, err, sizeof err), BW_OK);
    bw_robot_get_snapshot(r, &b);
    assert_true(fabs(b.v1_m_s) < 1e-12); /* held */
    double f[3];
    assert_int_equal(bw_engine_stick_force(e, s, f, NULL), BW_OK);
    double fa = f[0] * b.axis[0] + f[1] * b.axis[1] + f[2] * b.axis[2];
    double dv1 = b.v1_m_s - a.v1_m_s, dv2 = dv1 - (b.xdot_m_s - a.xdot_m_s);
    double dp = (m[BW_ROBOT_SHELL] + m[BW_ROBOT_TIP]) * dv1 + m[BW_ROBOT_INNER] * dv2;
    worst = fmax(worst, fabs(fa * dt - dp));
    peak = fmax(peak, fabs(dp));
  }
  print_message("stick impulse vs momentum change: worst %.3g N s of peak %.3g N s\n", worst, peak);
  assert_true(peak > 1e-5);
  assert_true(worst < 1e-9 * peak);
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* relative roll of the tip about the shell axis from the two bodies' poses */
static double roll_from_poses(const bw_robot *r) {
  bw_pose s, t;
  bw_robot_body_pose(r, BW_ROBOT_SHELL, &s, NULL);
  bw_robot_body_pose(r, BW_ROBOT_TIP, &t, NULL);
  /* Rrel = Rs^T Rt = Rx(psi): psi = atan2(Rrel[2][1], Rrel[1][1]) */
  double r11 = 0, r21 = 0;
  for (int k = 0; k < 3; ++k) {
    r11 += s.rot[3 * k + 1] * t.rot[3 * k + 1];
    r21 += s.rot[3 * k + 2] * t.rot[3 * k + 1];
  }
  return atan2(r21, r11);
}

/* the tip follows a roll schedule within 1 deg once each move has had time
 * (rate limit 360 deg/s), never faster than the limit */
static void test_tip_follows_schedule(void **state) {
  (void)state;
  bw_engine *e = world(1e-4, 1);
  bw_robot_def d = bw_robot_default();
  d.solenoid.fmax_n = 0.0;
  d.roll.nsched = 4;
  d.roll.sched[0] = (bw_kin_point){0.0, 0.0};
  d.roll.sched[1] = (bw_kin_point){0.2, 90.0 * deg};
  d.roll.sched[2] = (bw_kin_point){1.0, -45.0 * deg};
  d.roll.sched[3] = (bw_kin_point){1.8, 180.0 * deg};
  bw_robot *r = build(e, &d);
  hold_shell(r);
  char err[256];
  const double lim = d.tip_motor.rate_limit_deg_s * deg;
  double worst = 0.0, prev = 0.0;
  int checked = 0;
  for (int i = 1; i <= 26000; ++i) {
    assert_int_equal(bw_robot_advance(r, 1, err, sizeof err), BW_OK);
    bw_robot_snapshot s;
    bw_robot_get_snapshot(r, &s);
    assert_true(fabs(s.psi_rad - prev) <= lim * 1e-4 * (1.0 + 1e-9));
    prev = s.psi_rad;
    /* settled windows: 0.7 s after each move starts (the longest move, 225 deg,
     * takes 0.625 s at the limit) */
    double t = s.t_s;
    int settled = (t > 0.1 && t < 0.2) || (t > 0.9 && t < 1.0) || (t > 1.7 && t < 1.8) ||
                  (t > 2.5);
    if (settled) {
      double tgt = bw_roll_at(&d.roll, t, s.slid_m);
      double err_rad = fabs(s.psi_rad - tgt);
      worst = fmax(worst, err_rad);
      ++checked;
      /* the bodies' poses say the same (wrapped) */
      double dp = roll_from_poses(r) - tgt;
      dp -= 2 * BW_PI * floor(dp / (2 * BW_PI) + 0.5);
      assert_true(fabs(dp) < 1.0 * deg);
    }
  }
  print_message("roll schedule: worst settled error %.3g deg over %d samples\n", worst / deg,
                checked);
  assert_true(checked > 1000);
  assert_true(worst < 1.0 * deg);
  /* the shell stayed held: exact linear stick */
  bw_robot_snapshot s;
  bw_robot_get_snapshot(r, &s);
  assert_true(s.s1_m == 0.0);
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* constant spin: the feed-forward keeps the lag within 1 deg */
static void test_tip_spin(void **state) {
  (void)state;
  bw_engine *e = world(1e-4, 1);
  bw_robot_def d = bw_robot_default();
  d.solenoid.fmax_n = 0.0;
  d.roll.mode = BW_NEEDLE_ROLL_SPIN;
  d.roll.spin_rate_rad_s = 2.0 * BW_PI; /* 1 turn/s, at the rate limit */
  d.tip_motor.rate_limit_deg_s = 720.0;
  bw_robot *r = build(e, &d);
  hold_shell(r);
  char err[256];
  assert_int_equal(bw_robot_advance(r, 5000, err, sizeof err), BW_OK);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    assert_int_equal(bw_robot_advance(r, 1, err, sizeof err), BW_OK);
    bw_robot_snapshot s;
    bw_robot_get_snapshot(r, &s);
    worst = fmax(worst, fabs(s.psi_rad - bw_roll_at(&d.roll, s.t_s, s.slid_m)));
  }
  bw_robot_snapshot s;
  bw_robot_get_snapshot(r, &s);
  print_message("spin: worst lag %.3g deg, psi %.4f rad at t = %.3f s\n", worst / deg, s.psi_rad,
                s.t_s);
  assert_true(worst < 1.0 * deg);
  assert_true(s.psi_rad > 2.0 * BW_PI * 1.4); /* unwrapped: 1.5 turns */
  bw_robot_free(r);
  bw_engine_destroy(e);
  /* a duty cycle counted in distance slid: a held shell slides nothing, so
   * the tip does not spin */
  e = world(1e-4, 1);
  d.roll.mode = BW_NEEDLE_ROLL_DUTY;
  d.roll.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  d.roll.duty_period_m = 0.01;
  d.roll.duty = 0.5;
  r = build(e, &d);
  hold_shell(r);
  assert_int_equal(bw_robot_advance(r, 5000, err, sizeof err), BW_OK);
  bw_robot_get_snapshot(r, &s);
  print_message("distance duty, shell held: slid %.3g m, psi %.3g rad, target %.3g rad\n", s.slid_m, s.psi_rad, s.psi_target_rad);
  assert_true(s.slid_m < 1e-20 && fabs(s.psi_rad) < 1e-9 && fabs(s.psi_target_rad) < 1e-20);
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* world angular momentum of all bodies about the origin */
static void angular_momentum(bw_engine *e, double L[3]) {
  L[0] = L[1] = L[2] = 0.0;
  for (int b = 0; b < bw_engine_body_count(e); ++b) {
    bw_engine_body h = {b};
    bw_engine_body_state s;
    bw_engine_mass m;
    bw_engine_body_get(e, h, &s);
    bw_engine_body_mass(e, h, &m);
    const double *I6 = m.inertia;
    double I[9] = {I6[0], I6[3], I6[4], I6[3], I6[1], I6[5], I6[4], I6[5], I6[2]};
    /* Iw = R I R^T w */
    double wb[3], Iwb[3];
    for (int i = 0; i < 3; ++i)
      wb[i] = s.rot[i] * s.omega_rad_s[0] + s.rot[3 + i] * s.omega_rad_s[1] +
              s.rot[6 + i] * s.omega_rad_s[2];
    for (int i = 0; i < 3; ++i)
      Iwb[i] = I[3 * i] * wb[0] + I[3 * i + 1] * wb[1] + I[3 * i + 2] * wb[2];
    const double *c = s.com_m, *v = s.vel_m_s;
    for (int i = 0; i < 3; ++i)
      L[i] += s.rot[3 * i] * Iwb[0] + s.rot[3 * i + 1] * Iwb[1] + s.rot[3 * i + 2] * Iwb[2];
    L[0] += m.mass_kg * (c[1] * v[2] - c[2] * v[1]);
    L[1] += m.mass_kg * (c[2] * v[0] - c[0] * v[2]);
    L[2] += m.mass_kg * (c[0] * v[1] - c[1] * v[0]);
  }
}

/* spinning the tip of a free robot (no gravity, no medium) turns the shell the
 * other way: total angular momentum stays zero and omega_shell / psidot =
 * -I_tip / (I_tip + I_shell + I_inner) about the axis */
static void test_tip_reaction_torque(void **state) {
  (void)state;
  bw_engine *e = world(1e-4, 0);
  bw_robot_def d = bw_robot_default();
  d.geometry.bevel_angle_rad = 0.5 * BW_PI; /* flat front: the tip is a collar, COM on axis */
  d.solenoid.fmax_n = 0.0;
  d.inner_friction = 0.0;
  d.collide = 0;
  d.pos_m[2] = 0.0;
  d.roll.mode = BW_NEEDLE_ROLL_SPIN;
  d.roll.spin_rate_rad_s = 3.0;
  bw_robot *r = build(e, &d);
  char err[256];
  double Lmax = 0.0;
  for (int i = 0; i < 3000; ++i) {
    assert_int_equal(bw_robot_advance(r, 1, err, sizeof err), BW_OK);
    double L[3];
    angular_momentum(e, L);
    Lmax = fmax(Lmax, sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]));
  }
  bw_engine_mass ms, mi, mt;
  bw_engine_body_mass(e, bw_robot_engine_body(r, BW_ROBOT_SHELL), &ms);
  bw_engine_body_mass(e, bw_robot_engine_body(r, BW_ROBOT_INNER), &mi);
  bw_engine_body_mass(e, bw_robot_engine_body(r, BW_ROBOT_TIP), &mt);
  double It = mt.inertia[0], Ir = ms.inertia[0] + mi.inertia[0];
  bw_engine_body_state ss, ts;
  bw_engine_body_get(e, bw_robot_engine_body(r, BW_ROBOT_SHELL), &ss);
  bw_engine_body_get(e, bw_robot_engine_body(r, BW_ROBOT_TIP), &ts);
  double psidot = ts.omega_rad_s[0] - ss.omega_rad_s[0];
  double ratio = ss.omega_rad_s[0] / psidot, expect = -It / (It + Ir);
  print_message("reaction: omega_shell/psidot = %.9f, -I_tip/(I_tip+I_rest) = %.9f, |L| <= %.2e "
                "(I_tip omega_tip %.2e)\n",
                ratio, expect, Lmax, It * fabs(ts.omega_rad_s[0]));
  assert_true(fabs(psidot - 3.0) < 1e-6);         /* the motor reached the spin rate */
  assert_true(ss.omega_rad_s[0] < 0.0);            /* the shell counter-rotates */
  assert_true(fabs(ratio - expect) < 1e-6 * fabs(expect));
  assert_true(Lmax < 1e-9 * It * 3.0);
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* ---- obstacles ---- */

/* push the robot (no gravity, solenoid off) with a constant force along +x for
 * 0.6 s; return the final tip-point x and the deepest contact */
static double push_run(int obstacle, double face_x, double *depth, int *ncontact,
                       double *state_out, size_t cap) {
  bw_engine *e = world(1e-4, 0);
  bw_robot_def d = bw_robot_default();
  d.solenoid.fmax_n = 0.0;
  d.pos_m[2] = 0.0;
  bw_robot *r = build(e, &d);
  char err[256];
  if (obstacle) {
    bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_BOX);
    o.name = "brick";
    o.shape.sides_m[0] = o.shape.sides_m[1] = o.shape.sides_m[2] = 0.1;
    o.shape.pos_m[0] = face_x + 0.05;
    bw_engine_obstacle ob;
    assert_int_equal(bw_engine_obstacle_create(e, &o, &ob, err, sizeof err), BW_OK);
  }
  *depth = 0.0;
  *ncontact = 0;
  const double F[3] = {0.5, 0.0, 0.0}, M = d.shell_mass_kg + d.inner_mass_kg;
  double xmax = -INFINITY;
  for (int i = 0; i < 6000; ++i) {
    assert_int_equal(bw_robot_pre_step(r, err, sizeof err), BW_OK);
    /* a body force (like gravity) so the parts move as one while free */
    for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
      bw_engine_body_state bs;
      bw_engine_mass bm;
      bw_engine_body_get(e, bw_robot_engine_body(r, (bw_robot_body)b), &bs);
      bw_engine_body_mass(e, bw_robot_engine_body(r, (bw_robot_body)b), &bm);
      double Fb[3] = {F[0] * bm.mass_kg / M, 0.0, 0.0};
      assert_int_equal(bw_robot_add_wrench(r, (bw_robot_body)b, Fb, NULL, bs.com_m), BW_OK);
    }
    bw_status st = bw_robot_step(r, err, sizeof err);
    if (st != BW_OK) print_error("%s\n", err);
    assert_int_equal(st, BW_OK);
    for (int c = 0; c < bw_engine_contact_count(e); ++c) {
      bw_engine_contact k;
      bw_engine_contact_get(e, c, &k);
      *depth = fmax(*depth, k.depth_m);
      ++*ncontact;
    }
    /* the front-most vertex of the tip mesh in the world (every 10th step:
     * at 0.5 N the robot moves < 0.1 mm in 10 steps near the face) */
    if (i % 10 != 9) continue;
    bw_pose t;
    bw_robot_body_pose(r, BW_ROBOT_TIP, &t, NULL);
    const bw_mesh *m = bw_robot_body_mesh(r, BW_ROBOT_TIP);
    double fx = -INFINITY;
    for (int v = 0; v < m->nvert; ++v) {
      const double *q = &m->vert[3 * v];
      double x = t.pos_m[0] + t.rot[0] * q[0] + t.rot[1] * q[1] + t.rot[2] * q[2];
      assert_true(isfinite(x));
      fx = fmax(fx, x);
    }
    xmax = fmax(xmax, fx);
  }
  if (state_out) assert_int_equal(bw_robot_save(r, state_out, cap, err, sizeof err), BW_OK);
  bw_robot_free(r);
  bw_engine_destroy(e);
  return xmax;
}

static void test_obstacle_stops_robot(void **state) {
  (void)state;
  const double L = bw_robot_geometry_default().length_m, face = L + 0.02;
  double depth, xfree, xhit, xfar;
  int nc;
  size_t cap = 4096;
  double *s_free = calloc(cap, sizeof(double)), *s_far = calloc(cap, sizeof(double));
  xfree = push_run(0, 0.0, &depth, &nc, s_free, cap);
  assert_int_equal(nc, 0);
  /* free: a = F / M for the whole robot (0.464 kg); the engine's semi-implicit
   * Euler gives x_n = a dt^2 n (n + 1) / 2 exactly after n steps */
  double M = 0.164 + 0.3, a = 0.5 / M, dt = 1e-4, n = 6000;
  double expect = L + 0.5 * a * dt * dt * n * (n + 1);
  print_message("free: tip reaches %.6f m (analytic %.6f)\n", xfree, expect);
  assert_true(fabs(xfree - expect) < 1e-9);
  xhit = push_run(1, face, &depth, &nc, NULL, 0);
  print_message("obstacle at %.3f m: tip reaches %.6f m, deepest contact %.3g mm, %d contacts\n",
                face, xhit, depth * 1e3, nc);
  assert_true(nc > 0);
  assert_true(xhit < face + 1e-3);
  assert_true(xhit > face - 1e-3); /* it got there and stopped at the face */
  assert_true(depth < 1e-3);
  /* the obstacle moved out of the way: the free result, to the bit */
  xfar = push_run(1, 5.0, &depth, &nc, s_far, cap);
  assert_int_equal(nc, 0);
  assert_true(xfar == xfree);
  assert_memory_equal(s_free, s_far, cap * sizeof(double));
  free(s_free);
  free(s_far);
}

/* ---- divergence ---- */

/* an absurd step (50 ms against k2 = 2500 N/m on 0.1 kg: omega dt ~ 8) blows
 * the explicit springs up: BW_EDIVERGED with a message naming time and body */
static void test_divergence(void **state) {
  (void)state;
  bw_engine *e = world(0.05, 1);
  bw_robot_def d = bw_robot_default();
  d.check_1d = 1;
  d.check_fwd_n = d.check_back_n = 0.1;
  bw_robot *r = build(e, &d);
  char err[256] = "";
  bw_status st = BW_OK;
  int i;
  for (i = 0; i < 2000 && st == BW_OK; ++i) st = bw_robot_advance(r, 1, err, sizeof err);
  print_message("diverged after %d steps: %s\n", i, err);
  assert_int_equal(st, BW_EDIVERGED);
  assert_non_null(strstr(err, "t = "));
  assert_true(strstr(err, "'shell'") || strstr(err, "'inner mass'") || strstr(err, "'tip'"));
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* the inner mass pushed out of its travel (no springs, constant force, no
 * friction): BW_EDIVERGED naming it once |x| > diverge_x_m */
static void test_inner_runaway(void **state) {
  (void)state;
  bw_engine *e = world(1e-4, 1);
  bw_robot_def d = bw_robot_default();
  d.check_1d = 1;
  d.check_fwd_n = d.check_back_n = 100.0;
  d.spring_n_m = d.impact_spring_n_m = 0.0;
  d.solenoid.coeff_n_m = 0.0;
  d.solenoid.duty = 0.99;
  d.solenoid.freq_hz = 1.0;
  d.inner_friction = 0.0;
  bw_robot *r = build(e, &d);
  char err[256] = "";
  bw_status st = bw_robot_advance(r, 5000, err, sizeof err);
  print_message("%s\n", err);
  assert_int_equal(st, BW_EDIVERGED);
  assert_non_null(strstr(err, "'inner mass'"));
  /* x = F t^2 / (2 m2) reaches 0.1 m at t = sqrt(0.2 m2 / F) = 0.173 s */
  double t = bw_engine_time(e), tx = sqrt(0.2 * d.inner_mass_kg / 2.0);
  assert_true(fabs(t - tx) < 2e-4); /* within two steps */
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* ---- threads ---- */

/* a full 3D robot (not the check mode) with solenoid, a duty-cycled spinning
 * tip, a floor obstacle and gravity: its final state */
static int run_world(int w, double *out, size_t cap) {
  char err[256];
  if (bw_engine_thread_init(err, sizeof err) != BW_OK) return 1;
  bw_engine_def ed = bw_engine_default();
  ed.dt_s = 1e-4;
  bw_engine *e = bw_engine_create(&ed, err, sizeof err);
  if (!e) return 1;
  bw_robot_def d = bw_robot_default();
  d.solenoid.freq_hz = 8.0 + w;
  d.roll.mode = BW_NEEDLE_ROLL_DUTY;
  d.roll.duty_period_s = 0.2;
  d.roll.duty = 0.5;
  bw_robot *r = NULL;
  int bad = bw_robot_build(e, &d, &r, err, sizeof err) != BW_OK;
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_BOX);
  o.shape.sides_m[0] = o.shape.sides_m[1] = 1.0;
  o.shape.sides_m[2] = 0.1;
  o.shape.pos_m[2] = -0.045 - 0.016 - 0.05 + 1e-4;
  bw_engine_obstacle ob;
  bad |= bw_engine_obstacle_create(e, &o, &ob, err, sizeof err) != BW_OK;
  if (!bad) bad |= bw_robot_advance(r, 3000, err, sizeof err) != BW_OK;
  if (!bad) bad |= bw_robot_save(r, out, cap, err, sizeof err) != BW_OK;
  if (bad) print_error("world %d: %s\n", w, err);
  bw_robot_free(r);
  bw_engine_destroy(e);
  return bad;
}

static void test_two_threads_same_bytes(void **state) {
  (void)state;
  enum { CAP = 1024 };
  double *ser = calloc(2 * CAP, sizeof(double)), *par = calloc(2 * CAP, sizeof(double));
  int bad = 0;
  for (int w = 0; w < 2; ++w) bad |= run_world(w, ser + w * CAP, CAP);
  assert_int_equal(bad, 0);
#pragma omp parallel for num_threads(2) reduction(| : bad) schedule(static, 1)
  for (int w = 0; w < 2; ++w) bad |= run_world(w, par + w * CAP, CAP);
  assert_int_equal(bad, 0);
  assert_memory_equal(ser, par, 2 * CAP * sizeof(double));
  /* and the two worlds differ (the test can see a mix-up) */
  assert_true(memcmp(ser, ser + CAP, CAP * sizeof(double)) != 0);
  free(ser);
  free(par);
}

/* save, run, restore, run again: the same bytes (robot and engine state) */
static void test_save_restore(void **state) {
  (void)state;
  bw_engine *e = world(1e-4, 1);
  bw_robot_def d = bw_robot_default();
  d.roll.mode = BW_NEEDLE_ROLL_SPIN;
  d.roll.spin_rate_rad_s = 4.0;
  bw_robot *r = build(e, &d);
  char err[256];
  bw_engine_stick_bounds b;
  memset(&b, 0, sizeof b);
  b.nlin = 1;
  b.lin_axis[0][0] = 1.0;
  b.lin_fwd_n[0] = 1.2;
  b.lin_back_n[0] = 0.7;
  assert_int_equal(bw_robot_set_stick(r, &b, err, sizeof err), BW_OK);
  size_t n = bw_robot_state_size(r);
  double *s0 = malloc(n * sizeof(double)), *s1 = malloc(n * sizeof(double)),
         *s2 = malloc(n * sizeof(double));
  /* saved at 12 points of the spinning tip's turn (the default stall torque:
   * the motor holds the spin), each run on twice: a restore is exact even
   * where the spinning tip's quaternion has no pre-image under ODE's
   * normalisation (several of these points) */
  for (int k = 0; k < 12; ++k) {
    assert_int_equal(bw_robot_advance(r, 137, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_save(r, s0, n, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_advance(r, 300, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_save(r, s1, n, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_restore(r, s0, n, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_save(r, s2, n, err, sizeof err), BW_OK);
    assert_memory_equal(s0, s2, n * sizeof(double));
    assert_int_equal(bw_robot_advance(r, 300, err, sizeof err), BW_OK);
    assert_int_equal(bw_robot_save(r, s2, n, err, sizeof err), BW_OK);
    assert_memory_equal(s1, s2, n * sizeof(double));
    assert_true(memcmp(s0, s1, n * sizeof(double)) != 0);
  }
  /* a foreign buffer is refused */
  s0[0] = 1.0;
  assert_int_equal(bw_robot_restore(r, s0, n, err, sizeof err), BW_EINPUT);
  free(s0);
  free(s1);
  free(s2);
  bw_robot_free(r);
  bw_engine_destroy(e);
}

/* ---- meshes from files ---- */

static void write_stl_box(FILE *f, const double lo[3], const double hi[3], int drop_last) {
  /* 12 outward triangles of an axis-aligned box */
  static const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  double v[8][3];
  for (int i = 0; i < 8; ++i) {
    v[i][0] = (i & 1) ? hi[0] : lo[0];
    v[i][1] = (i & 2) ? hi[1] : lo[1];
    v[i][2] = (i & 4) ? hi[2] : lo[2];
  }
  fprintf(f, "solid box\n");
  int n = 0;
  for (int q = 0; q < 6; ++q) {
    int t[2][3] = {{quads[q][0], quads[q][1], quads[q][2]},
                   {quads[q][0], quads[q][2], quads[q][3]}};
    for (int k = 0; k < 2; ++k) {
      if (drop_last && ++n == 12) continue;
      fprintf(f, " facet normal 0 0 0\n  outer loop\n");
      for (int j = 0; j < 3; ++j)
        fprintf(f, "   vertex %.9g %.9g %.9g\n", v[t[k][j]][0], v[t[k][j]][1], v[t[k][j]][2]);
      fprintf(f, "  endloop\n endfacet\n");
    }
  }
  fprintf(f, "endsolid box\n");
}

static void test_mesh_files(void **state) {
  (void)state;
  /* a fresh directory in the build tree (the test's working directory otherwise) */
  const char *base = getenv("BW_BINARY_DIR");
  char dir[200];
  snprintf(dir, sizeof dir, "%s/bw_robot_meshXXXXXX", base ? base : ".");
  assert_non_null(mkdtemp(dir));
  char shell[256], tip[256], bad[256];
  snprintf(shell, sizeof shell, "%s/shell.stl", dir);
  snprintf(tip, sizeof tip, "%s/tip.stl", dir);
  snprintf(bad, sizeof bad, "%s/open.stl", dir);
  /* a square-section robot in millimetres: shell 0..150, tip 150..200 */
  const double s_lo[3] = {0, -15, -15}, s_hi[3] = {150, 15, 15};
  const double t_lo[3] = {150, -15, -15}, t_hi[3] = {200, 15, 15};
  FILE *f = fopen(shell, "w");
  assert_non_null(f);
  write_stl_box(f, s_lo, s_hi, 0);
  fclose(f);
  f = fopen(tip, "w");
  write_stl_box(f, t_lo, t_hi, 0);
  fclose(f);
  f = fopen(bad, "w");
  write_stl_box(f, t_lo, t_hi, 1);
  fclose(f);

  char err[256];
  bw_engine *e = world(1e-4, 1);
  bw_robot_def d = bw_robot_default();
  d.mesh_path = shell;
  d.tip_mesh_path = tip;
  d.mesh_scale_m_per_unit = 1e-3;
  d.mass_model = BW_ROBOT_MASS_SOLID;
  bw_robot *r = build(e, &d);
  const bw_mesh *ms = bw_robot_body_mesh(r, BW_ROBOT_SHELL);
  assert_int_equal(ms->nfacet, 12);
  assert_true(fabs(ms->volume_m3 - 0.15 * 0.03 * 0.03) < 1e-12);
  /* solid: mass by volume, 3:1; COMs at the box centres */
  bw_engine_mass m1, m2;
  bw_engine_body_mass(e, bw_robot_engine_body(r, BW_ROBOT_SHELL), &m1);
  bw_engine_body_mass(e, bw_robot_engine_body(r, BW_ROBOT_TIP), &m2);
  assert_true(fabs(m1.mass_kg - 0.164 * 0.75) < 1e-12 && fabs(m2.mass_kg - 0.164 * 0.25) < 1e-12);
  assert_true(fabs(m1.com_m[0] - 0.075) < 1e-12 && fabs(m2.com_m[0] - 0.175) < 1e-12);
  /* a box of side a: I = m a^2 / 6 about its axis */
  assert_true(fabs(m1.inertia[0] - m1.mass_kg * 0.03 * 0.03 / 6.0) < 1e-9 * m1.inertia[0]);
  /* it runs */
  hold_shell(r);
  assert_int_equal(bw_robot_advance(r, 100, err, sizeof err), BW_OK);
  bw_robot_free(r);

  /* the surface the medium sees: both boxes without the x = 150 mm faces
   * where they touch, one closed 200 x 30 x 30 mm box (its 4 + 4 side
   * triangles, both ends) */
  bw_mesh mm;
  int bad_file = -1;
  assert_int_equal(bw_robot_medium_mesh(&d, &mm, &bad_file, err, sizeof err), BW_OK);
  assert_int_equal(bad_file, 0);
  assert_int_equal(mm.nfacet, 20);
  assert_true(fabs(mm.area_m2 - (4 * 0.2 * 0.03 + 2 * 0.03 * 0.03)) < 1e-9);
  assert_true(fabs(mm.volume_m3 - 0.2 * 0.03 * 0.03) < 1e-12);
  bw_mesh_free(&mm);
  /* the parametric robot's medium mesh is its body meshes less the touching faces */
  bw_robot_def pd = bw_robot_default();
  bw_mesh ps, pt;
  assert_int_equal(bw_robot_medium_mesh(&pd, &mm, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_robot_meshes(&pd, &ps, &pt, NULL, err, sizeof err), BW_OK);
  assert_true(mm.nfacet < ps.nfacet + pt.nfacet);
  assert_true(mm.area_m2 < ps.area_m2 + pt.area_m2);
  /* the faces dropped are the two discs of radius R: 2 pi R^2 within the polygon's error */
  double R = pd.geometry.radius_m, dropped = ps.area_m2 + pt.area_m2 - mm.area_m2;
  assert_true(dropped < 2 * BW_PI * R * R && dropped > 0.98 * 2 * BW_PI * R * R);
  bw_mesh_free(&mm), bw_mesh_free(&ps), bw_mesh_free(&pt);
  /* a file that cannot be read is named: 1 the shell's, 2 the tip's */
  char nofile[300];
  snprintf(nofile, sizeof nofile, "%s/absent.stl", dir);
  d.mesh_path = nofile;
  assert_int_not_equal(bw_robot_medium_mesh(&d, &mm, &bad_file, err, sizeof err), BW_OK);
  assert_int_equal(bad_file, 1);
  d.mesh_path = shell;
  d.tip_mesh_path = nofile;
  assert_int_not_equal(bw_robot_medium_mesh(&d, &mm, &bad_file, err, sizeof err), BW_OK);
  assert_int_equal(bad_file, 2);

  d.tip_mesh_path = bad; /* an open surface */
  r = (bw_robot *)1;
  assert_int_equal(bw_robot_build(e, &d, &r, err, sizeof err), BW_EMESH);
  assert_null(r);
  print_message("open tip mesh: %s\n", err);
  char missing[300];
  snprintf(missing, sizeof missing, "%s/none.stl", dir);
  d.tip_mesh_path = missing;
  assert_int_equal(bw_robot_build(e, &d, &r, err, sizeof err), BW_EIO);
  d.tip_mesh_path = NULL; /* mesh without tip_mesh */
  assert_int_equal(bw_robot_build(e, &d, &r, err, sizeof err), BW_EINPUT);
  bw_engine_destroy(e);
  unlink(shell);
  unlink(tip);
  unlink(bad);
  rmdir(dir);
}

/* bad input is refused with a message, never an abort */
static void test_bad_defs(void **state) {
  (void)state;
  char err[256];
  bw_robot_def d = bw_robot_default();
  assert_int_equal(bw_robot_check(&d, err, sizeof err), BW_OK);
  d.inner_radius_m = 0.02;
  assert_int_equal(bw_robot_check(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "inner_radius_m"));
  d = bw_robot_default();
  d.spring_n_m = NAN;
  assert_int_equal(bw_robot_check(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "spring_n_m"));
  d = bw_robot_default();
  d.tip_motor.gain_per_s = 0.0;
  assert_int_equal(bw_robot_check(&d, err, sizeof err), BW_EINPUT);
  d = bw_robot_default();
  d.roll.nsched = 2;
  d.roll.sched[0].t_s = d.roll.sched[1].t_s = 1.0;
  assert_int_equal(bw_robot_check(&d, err, sizeof err), BW_EINPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_solenoid),
      cmocka_unit_test(test_roll_shared_with_needle),
      cmocka_unit_test(test_bad_defs),
      cmocka_unit_test(test_inner_friction_exact),
      cmocka_unit_test(test_stick_force_momentum),
      cmocka_unit_test(test_tip_follows_schedule),
      cmocka_unit_test(test_tip_spin),
      cmocka_unit_test(test_tip_reaction_torque),
      cmocka_unit_test(test_obstacle_stops_robot),
      cmocka_unit_test(test_divergence),
      cmocka_unit_test(test_inner_runaway),
      cmocka_unit_test(test_two_threads_same_bytes),
      cmocka_unit_test(test_save_restore),
      cmocka_unit_test(test_mesh_files),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
