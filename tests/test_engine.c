/* tests/test_engine.c — the rigid-body engine: exact stick and slip,
 * asymmetric bounds, slider oscillation period, hinge motor holding and its
 * reaction, save/restore bytes, divergence reports, input checks */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "test_engine_fixture.h"

static bw_engine *world_nog(double dt) {
  bw_engine_def d = bw_engine_default();
  d.gravity_m_s2[2] = 0;
  d.dt_s = dt;
  char err[256];
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  return e;
}

static bw_engine_body add_body(bw_engine *e, const char *name, double m, const double pos[3]) {
  bw_engine_body_def d = bw_engine_body_default();
  d.name = name;
  bw_engine_mass_cylinder(m, 0.016, 0.2, 2, &d.mass);
  if (pos) memcpy(d.pos_m, pos, sizeof d.pos_m);
  bw_engine_body b;
  char err[256];
  assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
  return b;
}

/* a shell cylinder with its axis along world x (local z rotated by qy) and a
 * short tip cylinder ahead of it on the same axis */
static void shell_and_tip(bw_engine *e, bw_engine_body *shell, bw_engine_body *tip) {
  const double qy[4] = {sqrt(0.5), 0, sqrt(0.5), 0};
  bw_engine_body_def bd = bw_engine_body_default();
  bd.name = "shell";
  bw_engine_mass_cylinder(0.164, 0.016, 0.2, 2, &bd.mass);
  memcpy(bd.quat, qy, sizeof qy);
  char err[256];
  assert_int_equal(bw_engine_body_create(e, &bd, shell, err, sizeof err), BW_OK);
  bd.name = "tip";
  bw_engine_mass_cylinder(0.02, 0.016, 0.03, 2, &bd.mass);
  bd.pos_m[0] = 0.115;
  assert_int_equal(bw_engine_body_create(e, &bd, tip, err, sizeof err), BW_OK);
}

/* run 1 s under a constant force along axis a with a stick bound [-fwd, +back];
 * returns the final state and the stick force of the last step */
static void run_stick(double load_n, double fwd, double back, const double a[3],
                      bw_engine_body_state *out, double stick_f[3]) {
  const double dt = 1e-3, m = 0.164;
  bw_engine *e = world_nog(dt);
  const double p0[3] = {0.1, -0.2, 0.3};
  bw_engine_body b = add_body(e, "shell", m, p0);
  bw_engine_stick s;
  char err[256];
  assert_int_equal(bw_engine_stick_create(e, b, &s, err, sizeof err), BW_OK);
  bw_engine_stick_bounds bd;
  memset(&bd, 0, sizeof bd);
  bd.nlin = 1;
  memcpy(bd.lin_axis[0], a, 3 * sizeof(double));
  bd.lin_fwd_n[0] = fwd;
  bd.lin_back_n[0] = back;
  assert_int_equal(bw_engine_stick_set(e, s, &bd, err, sizeof err), BW_OK);
  double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const double f[3] = {load_n * a[0] / n, load_n * a[1] / n, load_n * a[2] / n};
  for (int i = 0; i < 1000; ++i) {
    assert_int_equal(bw_engine_body_add_force(e, b, f, NULL), BW_OK);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  assert_int_equal(bw_engine_body_get(e, b, out), BW_OK);
  assert_int_equal(bw_engine_stick_force(e, s, stick_f, NULL), BW_OK);
  bw_engine_destroy(e);
}

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* 0.1 % below the bound: exactly no motion over 1 s; 0.1 % above: slides
 * with exactly the bound as resistance, a = (load - bound)/m */
static void test_stick_exact(void **state) {
  (void)state;
  const double a[3] = {1 / sqrt(3.0), -1 / sqrt(3.0), 1 / sqrt(3.0)}; /* an oblique axis */
  const double bound = 2.0, m = 0.164, T = 1.0, dt = 1e-3;
  bw_engine_body_state s;
  double sf[3];
  run_stick(0.999 * bound, bound, bound, a, &s, sf);
  assert_true(s.pos_m[0] == 0.1 && s.pos_m[1] == -0.2 && s.pos_m[2] == 0.3);
  assert_true(s.vel_m_s[0] == 0 && s.vel_m_s[1] == 0 && s.vel_m_s[2] == 0);
  assert_near(dot(sf, a), -0.999 * bound, 1e-12);

  run_stick(1.001 * bound, bound, bound, a, &s, sf);
  double acc = (1.001 * bound - bound) / m;
  /* semi-implicit Euler: v_n = n h a exactly, x_n = h^2 a n(n+1)/2 */
  double v = dot(s.vel_m_s, a), x = dot((double[3]){s.pos_m[0] - 0.1, s.pos_m[1] + 0.2,
                                                    s.pos_m[2] - 0.3}, a);
  assert_near(v / T, acc, 1e-12);
  assert_near(x, dt * dt * acc * 1000 * 1001 / 2, 1e-12);
  assert_near(dot(sf, a), -bound, 1e-12);
  /* no motion off the axis */
  double off[3] = {s.vel_m_s[0] - v * a[0], s.vel_m_s[1] - v * a[1], s.vel_m_s[2] - v * a[2]};
  assert_true(sqrt(dot(off, off)) < 1e-15);
}

/* [-fwd, +back] bounds: fwd = 3 N against forward motion, back = 1 N against backward */
static void test_stick_asymmetric(void **state) {
  (void)state;
  const double ax[3] = {1, 0, 0}, m = 0.164;
  const double fwd = 3.0, back = 1.0;
  bw_engine_body_state s;
  double sf[3];
  run_stick(0.999 * fwd, fwd, back, ax, &s, sf); /* pushed forward, held */
  assert_true(s.vel_m_s[0] == 0 && s.pos_m[0] == 0.1);
  assert_near(sf[0], -0.999 * fwd, 1e-12);
  run_stick(1.001 * fwd, fwd, back, ax, &s, sf); /* pushed forward, slides */
  assert_near(s.vel_m_s[0], (1.001 * fwd - fwd) / m, 1e-12);
  assert_near(sf[0], -fwd, 1e-12);
  run_stick(-0.999 * back, fwd, back, ax, &s, sf); /* pulled backward, held */
  assert_true(s.vel_m_s[0] == 0 && s.pos_m[0] == 0.1);
  assert_near(sf[0], 0.999 * back, 1e-12);
  run_stick(-1.001 * back, fwd, back, ax, &s, sf); /* pulled backward, slides */
  assert_near(s.vel_m_s[0], (-1.001 * back + back) / m, 1e-12);
  assert_near(sf[0], back, 1e-12);
  /* a backward pull between back and fwd must slide: the bound is not fwd */
  run_stick(-2.0, fwd, back, ax, &s, sf);
  assert_true(s.vel_m_s[0] < -1.0);
}

/* angular rows: a torque about z within [-fwd, +back] = [-0.3, +0.1] N m
 * holds the body; beyond, it spins up with (torque - bound)/Izz */
static void test_stick_angular(void **state) {
  (void)state;
  const double tq[4] = {0.299, 0.301, -0.099, -0.101}, dt = 1e-3;
  for (int k = 0; k < 4; ++k) {
    bw_engine *e = world_nog(dt);
    bw_engine_body b = add_body(e, "shell", 0.164, NULL);
    bw_engine_stick s;
    char err[256];
    assert_int_equal(bw_engine_stick_create(e, b, &s, err, sizeof err), BW_OK);
    bw_engine_stick_bounds bd;
    memset(&bd, 0, sizeof bd);
    bd.nang = 1;
    bd.ang_axis[0][2] = 1;
    bd.ang_fwd_nm[0] = 0.3;
    bd.ang_back_nm[0] = 0.1;
    assert_int_equal(bw_engine_stick_set(e, s, &bd, err, sizeof err), BW_OK);
    for (int i = 0; i < 1000; ++i) {
      bw_engine_body_add_torque(e, b, (double[3]){0, 0, tq[k]});
      assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    }
    bw_engine_body_state st;
    bw_engine_body_get(e, b, &st);
    bw_engine_mass m;
    bw_engine_body_mass(e, b, &m);
    double t_hold[3];
    bw_engine_stick_force(e, s, NULL, t_hold);
    if (k % 2 == 0) {
      /* the angular row goes through the inverse inertia, so it cancels to
       * rounding (seen: one step at ~7e-13 rad/s), not bit for bit as the
       * linear rows do: the turn over 1 s stays below 1e-15 rad */
      assert_true(fabs(st.omega_rad_s[2]) < 1e-12);
      assert_true(fabs(2 * st.quat[3]) < 1e-15);
      assert_near(t_hold[2], -tq[k], 1e-12);
    } else {
      double bound = tq[k] > 0 ? 0.3 : -0.1;
      assert_near(st.omega_rad_s[2] * m.inertia[2], (tq[k] - bound) * 1000 * dt, 1e-12);
      assert_near(t_hold[2], -bound, 1e-12);
    }
    bw_engine_destroy(e);
  }
}

/* ODE opened and closed by reference count; a closed engine refuses worlds */
static void test_init_refcount(void **state) {
  (void)state;
  char err[256];
  assert_int_equal(bw_engine_init(err, sizeof err), BW_OK); /* 2 references */
  bw_engine_shutdown();                                    /* 1: still open */
  bw_engine *e = world_nog(1e-3);
  bw_engine_destroy(e);
  bw_engine_shutdown(); /* 0: closed */
  bw_engine_def d = bw_engine_default();
  assert_null(bw_engine_create(&d, err, sizeof err));
  assert_non_null(strstr(err, "bw_engine_init"));
  assert_int_equal(bw_engine_thread_init(err, sizeof err), BW_EINPUT);
  assert_int_equal(bw_engine_init(err, sizeof err), BW_OK); /* reopened for the others */
  e = world_nog(1e-3);
  bw_engine_destroy(e);
}

/* disabling the stick rows lets the body accelerate freely; re-enabling holds it */
static void test_stick_enable(void **state) {
  (void)state;
  bw_engine *e = world_nog(1e-3);
  bw_engine_body b = add_body(e, "shell", 0.5, NULL);
  bw_engine_stick s;
  char err[256];
  assert_int_equal(bw_engine_stick_create(e, b, &s, err, sizeof err), BW_OK);
  bw_engine_stick_bounds bd;
  memset(&bd, 0, sizeof bd);
  bd.nlin = 1;
  bd.lin_axis[0][0] = 1;
  bd.lin_fwd_n[0] = bd.lin_back_n[0] = 5;
  bd.nang = 1;
  bd.ang_axis[0][2] = 1;
  bd.ang_fwd_nm[0] = bd.ang_back_nm[0] = 0.5;
  assert_int_equal(bw_engine_stick_set(e, s, &bd, err, sizeof err), BW_OK);
  const double f[3] = {1, 0, 0}, t[3] = {0, 0, 0.4};
  bw_engine_body_state st;
  for (int i = 0; i < 10; ++i) {
    bw_engine_body_add_force(e, b, f, NULL);
    bw_engine_body_add_torque(e, b, t);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  bw_engine_body_get(e, b, &st);
  assert_true(st.vel_m_s[0] == 0 && st.omega_rad_s[2] == 0);
  double tq[3];
  bw_engine_stick_force(e, s, NULL, tq);
  assert_near(tq[2], -0.4, 1e-12);
  bw_engine_stick_enable(e, s, 0);
  for (int i = 0; i < 10; ++i) {
    bw_engine_body_add_force(e, b, f, NULL);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  bw_engine_body_get(e, b, &st);
  assert_near(st.vel_m_s[0], 10 * 1e-3 * 1.0 / 0.5, 1e-14);
  /* re-enabled: the 5 N bound brakes (5 - 1) N / 0.5 kg = 8 m/s^2 until it
   * stops the body (0.02 m/s: 2.5 steps), then holds it exactly */
  bw_engine_stick_enable(e, s, 1);
  double v0 = st.vel_m_s[0];
  bw_engine_body_add_force(e, b, f, NULL);
  assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  bw_engine_body_get(e, b, &st);
  assert_near(st.vel_m_s[0], v0 - 8.0 * 1e-3, 1e-15);
  for (int i = 0; i < 3; ++i) {
    bw_engine_body_add_force(e, b, f, NULL);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  bw_engine_body_get(e, b, &st);
  assert_true(st.vel_m_s[0] == 0);
  bw_engine_destroy(e);
}

/* a 0.164 kg and a 0.3 kg cylinder on a slider along ax, both COMs on the axis
 * line (an offset pair would also counter-rotate) */
static bw_engine_joint slider_pair(bw_engine *e, const double ax[3], bw_engine_body *b1,
                                   bw_engine_body *b2) {
  const double p2[3] = {0.03, 0.04, 0.0};
  *b1 = add_body(e, "shell", 0.164, NULL);
  *b2 = add_body(e, "inner", 0.3, p2);
  bw_engine_joint j;
  char err[256];
  assert_int_equal(bw_engine_slider_create(e, *b1, *b2, ax, &j, err, sizeof err), BW_OK);
  return j;
}

/* two bodies on a slider with a spring applied through the API: relative
 * oscillation with the analytic period 2 pi sqrt(mu/k), mu the reduced mass;
 * the pair's momentum stays zero (internal force) */
static void test_slider_spring_period(void **state) {
  (void)state;
  const double dt = 1e-4, k = 100, m1 = 0.164, m2 = 0.3;
  bw_engine *e = world_nog(dt);
  /* an oblique axis, so a world-fixed-axis mistake would show */
  const double ax[3] = {0.6, 0.8, 0};
  bw_engine_body b1, b2;
  bw_engine_joint j = slider_pair(e, ax, &b1, &b2);
  char err[256];
  /* spring rest length 1 cm: the pair starts 1 cm compressed, at rest */
  const double x0 = 0.01;
  double mu = m1 * m2 / (m1 + m2), T = 2 * BW_PI * sqrt(mu / k);
  double prev = 0, t_cross[3];
  int nc = 0;
  for (int i = 0; i < 20000 && nc < 3; ++i) {
    double x;
    bw_engine_slider_position(e, j, &x, NULL);
    bw_engine_slider_add_force(e, j, -k * (x - x0));
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    double xn;
    bw_engine_slider_position(e, j, &xn, NULL);
    double y = xn - x0;
    /* downward zero crossings of x - x0 (starts at -x0, rises) */
    if (i > 0 && prev > 0 && y <= 0) t_cross[nc++] = bw_engine_time(e) - dt * y / (y - prev);
    prev = y;
  }
  assert_int_equal(nc, 3);
  double Tm = 0.5 * (t_cross[2] - t_cross[0]);
  assert_near(Tm / T, 1.0, 1e-5);
  bw_engine_body_state s1, s2;
  bw_engine_body_get(e, b1, &s1);
  bw_engine_body_get(e, b2, &s2);
  for (int k3 = 0; k3 < 3; ++k3)
    assert_near(m1 * s1.vel_m_s[k3] + m2 * s2.vel_m_s[k3], 0.0, 1e-14);
  /* the bodies moved along the axis only */
  double rel[3] = {s1.vel_m_s[0] - s2.vel_m_s[0], s1.vel_m_s[1] - s2.vel_m_s[1],
                   s1.vel_m_s[2] - s2.vel_m_s[2]};
  double along = dot(rel, ax);
  assert_true(fabs(along) > 1e-3);
  assert_near(rel[0] * ax[1] - rel[1] * ax[0], 0.0, 1e-12);
  bw_engine_destroy(e);
}

/* the slider's motor at rate 0 is Coulomb friction between the pair: an
 * internal force 1 % below the bound leaves them exactly held, 1 % above it
 * gives the relative acceleration (F - bound) / mu exactly, the motor's force
 * is the holding force resp. the bound; the axis is the given one, unit */
static void slider_friction(double load, double bound, double *rate, double *motor_f) {
  bw_engine *e = world_nog(1e-4);
  const double ax[3] = {3.0, 4.0, 0};
  bw_engine_body b1, b2;
  bw_engine_joint j = slider_pair(e, ax, &b1, &b2);
  char err[256];
  double a[3];
  assert_int_equal(bw_engine_slider_axis(e, j, a), BW_OK);
  assert_near(a[0], 0.6, 1e-15);
  assert_near(a[1], 0.8, 1e-15);
  assert_int_equal(bw_engine_slider_motor(e, j, 0.0, bound), BW_OK);
  for (int i = 0; i < 1000; ++i) {
    bw_engine_slider_add_force(e, j, load);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  bw_engine_slider_position(e, j, NULL, rate);
  assert_int_equal(bw_engine_slider_motor_force(e, j, motor_f), BW_OK);
  assert_int_equal(bw_engine_slider_motor(e, j, 0.0, -1.0), BW_EINPUT);
  bw_engine_destroy(e);
}

static void test_slider_motor_friction(void **state) {
  (void)state;
  const double bound = 0.14715, mu = 0.164 * 0.3 / (0.164 + 0.3), t = 1000 * 1e-4;
  double rate, f;
  slider_friction(0.99 * bound, bound, &rate, &f);
  assert_true(fabs(rate) < 1e-15);
  assert_near(f, -0.99 * bound, 1e-12);
  slider_friction(1.01 * bound, bound, &rate, &f);
  /* the rate of x = s1 - s2 under F - bound on body1 and its opposite on body2 */
  assert_near(rate / (0.01 * bound / mu * t), 1.0, 1e-9);
  assert_near(f, -bound, 1e-12);
}

/* a torque about the hinge accelerates the child at tau / I about the axis
 * (the parent fixed to the world); the axis is the hinge's */
static void test_hinge_torque_and_axis(void **state) {
  (void)state;
  bw_engine *e = world_nog(1e-3);
  bw_engine_body shell, tip;
  char err[256];
  shell_and_tip(e, &shell, &tip);
  assert_string_equal(bw_engine_body_name(e, tip), "tip");
  assert_string_equal(bw_engine_body_name(e, (bw_engine_body){99}), "");
  bw_engine_joint fix, h;
  assert_int_equal(bw_engine_fixed_create(e, shell, BW_ENGINE_WORLD, &fix, err, sizeof err), BW_OK);
  const double ax[3] = {2, 0, 0}, anchor[3] = {0.1, 0, 0};
  assert_int_equal(bw_engine_hinge_create(e, tip, shell, anchor, ax, &h, err, sizeof err), BW_OK);
  double a[3];
  assert_int_equal(bw_engine_hinge_axis(e, h, a), BW_OK);
  assert_near(a[0], 1.0, 1e-15);
  assert_near(a[1], 0.0, 1e-15);
  const double tau = 1e-4;
  for (int i = 0; i < 100; ++i) {
    assert_int_equal(bw_engine_hinge_add_torque(e, h, tau), BW_OK);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  bw_engine_mass mt;
  bw_engine_body_mass(e, tip, &mt);
  double rate;
  bw_engine_hinge_angle(e, h, NULL, &rate);
  /* the cylinder's own axis (local z) is the world x axis: I = m r^2 / 2 */
  assert_near(rate / (tau / mt.inertia[2] * 0.1), 1.0, 1e-9);
  bw_engine_destroy(e);
}

/* a rate-limited position controller on the hinge motor reaches and holds an
 * angle against a disturbance below its torque limit; above it, it cannot */
static void hinge_hold(double disturbance_nm, int steps, double *err_out, double *rate_out,
                       double *fb_axis) {
  bw_engine_def d = bw_engine_default();
  d.dt_s = 1e-3;
  char err[256];
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  bw_engine_body shell, tip;
  shell_and_tip(e, &shell, &tip);
  bw_engine_joint fix, h;
  assert_int_equal(bw_engine_fixed_create(e, shell, BW_ENGINE_WORLD, &fix, err, sizeof err), BW_OK);
  const double ax[3] = {1, 0, 0}, anchor[3] = {0.1, 0, 0};
  assert_int_equal(bw_engine_hinge_create(e, tip, shell, anchor, ax, &h, err, sizeof err), BW_OK);
  const double target = 1.0, max_rate = 3.0, kp = 40, tmax = 0.1;
  const double tq[3] = {disturbance_nm, 0, 0};
  for (int i = 0; i < steps; ++i) {
    double ang;
    bw_engine_hinge_angle(e, h, &ang, NULL);
    double v = fmax(-max_rate, fmin(max_rate, kp * (target - ang)));
    bw_engine_hinge_motor(e, h, v, tmax);
    bw_engine_body_add_torque(e, tip, tq);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
  double ang, rate;
  bw_engine_hinge_angle(e, h, &ang, &rate);
  *err_out = ang - target;
  *rate_out = rate;
  bw_engine_feedback fb;
  bw_engine_joint_feedback(e, h, &fb);
  *fb_axis = fb.t1_nm[0];
  bw_engine_destroy(e);
}

static void test_hinge_motor_holds(void **state) {
  (void)state;
  double e0, r0, fb0, e1, r1, fb1, e2, r2, fb2;
  hinge_hold(0.0, 2000, &e0, &r0, &fb0);
  assert_true(fabs(e0) < 1e-9 && fabs(r0) < 1e-9);
  hinge_hold(0.05, 2000, &e1, &r1, &fb1);
  assert_true(fabs(e1) < 1e-6 && fabs(r1) < 1e-6);
  /* the joint holds the tip against the disturbance: feedback torque = -0.05 N m */
  assert_near(fb1, -0.05, 1e-6);
  /* twice the motor's limit: the tip is dragged away, the motor pulls its 0.1 N m */
  hinge_hold(0.2, 100, &e2, &r2, &fb2);
  assert_true(r2 > 100);
  assert_near(fb2, -0.1, 1e-9);
}

/* a hinge motor spinning a child reacts on the parent: without gravity or
 * contacts the pair's angular momentum stays zero */
static void test_hinge_reaction(void **state) {
  (void)state;
  bw_engine *e = world_nog(1e-3);
  bw_engine_body shell, tip;
  char err[256];
  shell_and_tip(e, &shell, &tip);
  bw_engine_joint h;
  const double ax[3] = {1, 0, 0}, anchor[3] = {0.1, 0, 0};
  assert_int_equal(bw_engine_hinge_create(e, tip, shell, anchor, ax, &h, err, sizeof err), BW_OK);
  assert_int_equal(bw_engine_hinge_motor(e, h, 6.0, 1e-4), BW_OK);
  bw_engine_mass ms, mt;
  bw_engine_body_mass(e, shell, &ms);
  bw_engine_body_mass(e, tip, &mt);
  for (int i = 0; i < 1000; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  bw_engine_body_state ss, st;
  bw_engine_body_get(e, shell, &ss);
  bw_engine_body_get(e, tip, &st);
  double rate;
  bw_engine_hinge_angle(e, h, NULL, &rate);
  assert_near(rate, 6.0, 1e-9); /* the motor reached its target */
  /* both cylinders' axes are the world x axis (their local z): I_axis = m r^2/2 */
  double Ls = ms.inertia[2] * ss.omega_rad_s[0], Lt = mt.inertia[2] * st.omega_rad_s[0];
  assert_true(Lt > 1e-6);
  assert_near((Ls + Lt) / Lt, 0.0, 1e-12);
  /* rate = omega_tip - omega_shell: the shell spins the other way */
  assert_near(st.omega_rad_s[0] - ss.omega_rad_s[0], 6.0, 1e-9);
  assert_true(ss.omega_rad_s[0] < 0);
  bw_engine_destroy(e);
}

/* a body whose COM is off its frame origin: poses round-trip, and free
 * rotation about the COM swings the origin around it */
static void test_body_com_offset(void **state) {
  (void)state;
  bw_engine *e = world_nog(1e-3);
  bw_engine_body_def d = bw_engine_body_default();
  d.name = "offset";
  bw_engine_mass_box(2.0, (double[3]){0.2, 0.1, 0.1}, &d.mass);
  d.mass.com_m[0] = 0.1;
  d.omega_rad_s[2] = 1.0;
  bw_engine_body b;
  char err[256];
  assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
  bw_engine_body_state s;
  bw_engine_body_get(e, b, &s);
  assert_near(s.pos_m[0], 0.0, 1e-15);
  assert_near(s.com_m[0], 0.1, 1e-15);
  for (int i = 0; i < 1000; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  bw_engine_body_get(e, b, &s);
  /* the COM stays, the origin turned by 1 rad about it */
  assert_near(s.com_m[0], 0.1, 1e-15);
  assert_near(s.pos_m[0], 0.1 - 0.1 * cos(1.0), 1e-6);
  assert_near(s.pos_m[1], -0.1 * sin(1.0), 1e-6);
  double pv[3];
  bw_engine_body_point_velocity(e, b, s.pos_m, pv);
  assert_near(pv[0], 0.1 * sin(1.0), 1e-6);
  bw_engine_destroy(e);
}

static void save_bytes(bw_engine *e, double **buf, size_t *n) {
  char err[256];
  *n = bw_engine_state_size(e);
  *buf = malloc(sizeof(double) * *n);
  assert_non_null(*buf);
  assert_int_equal(bw_engine_save(e, *buf, *n, err, sizeof err), BW_OK);
}

static void run_fixture(bw_engine *e, const fixture *fx, int steps) {
  char err[256];
  for (int i = 0; i < steps; ++i) {
    fixture_drive(e, fx);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
  }
}

/* save, step, restore, step again: the same bytes, in the same world and in
 * a fresh world built by the same calls */
static void test_save_restore_bytes(void **state) {
  (void)state;
  char err[256];
  bw_engine_def d = bw_engine_default();
  d.dt_s = 2e-4;
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  fixture fx;
  assert_int_equal(fixture_build(e, &fx, 100, 2.0, 5.0, 3.0, 1), BW_OK);
  run_fixture(e, &fx, 777);
  double *s0, *a, *b, *c;
  size_t n;
  save_bytes(e, &s0, &n);
  run_fixture(e, &fx, 1500);
  save_bytes(e, &a, &n);
  assert_int_equal(bw_engine_restore(e, s0, n, err, sizeof err), BW_OK);
  run_fixture(e, &fx, 1500);
  save_bytes(e, &b, &n);
  assert_memory_equal(a, b, n * sizeof(double));
  /* the motion was not trivial */
  bw_engine_body_state st;
  bw_engine_body_get(e, fx.tip, &st);
  assert_true(fabs(st.omega_rad_s[0]) > 0.1);

  bw_engine *e2 = bw_engine_create(&d, err, sizeof err);
  fixture fx2;
  assert_int_equal(fixture_build(e2, &fx2, 100, 2.0, 5.0, 3.0, 1), BW_OK);
  assert_int_equal(bw_engine_restore(e2, s0, n, err, sizeof err), BW_OK);
  run_fixture(e2, &fx2, 1500);
  save_bytes(e2, &c, &n);
  assert_memory_equal(a, c, n * sizeof(double));
  /* a state of another shape is refused */
  bw_engine *e3 = world_nog(1e-3);
  assert_int_equal(bw_engine_restore(e3, s0, n, err, sizeof err), BW_EINPUT);
  free(s0), free(a), free(b), free(c);
  bw_engine_destroy(e);
  bw_engine_destroy(e2);
  bw_engine_destroy(e3);
}

/* a stiff spring with an absurd time step blows up explicitly: the step
 * reports BW_EDIVERGED naming the time and a body */
static void test_divergence(void **state) {
  (void)state;
  bw_engine_def d = bw_engine_default();
  d.dt_s = 0.05; /* omega h = 0.05 sqrt(1e5/0.106) ~ 49 >> 2 */
  char err[256];
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  fixture fx;
  assert_int_equal(fixture_build(e, &fx, 1e5, 2.0, 5.0, 0.0, 0), BW_OK);
  bw_status st = BW_OK;
  int i;
  char msg[256] = "";
  for (i = 0; i < 1000 && st == BW_OK; ++i) {
    fixture_drive(e, &fx);
    st = bw_engine_step(e, msg, sizeof msg);
  }
  assert_int_equal(st, BW_EDIVERGED);
  assert_true(i < 100);
  assert_non_null(strstr(msg, "t = "));
  assert_true(strstr(msg, "'inner'") || strstr(msg, "'shell'"));
  bw_engine_destroy(e);

  /* a 10 kN kick on 1 kg in one 1 ms step: 50 J of kinetic energy at once */
  d = bw_engine_default();
  d.dt_s = 1e-3;
  d.max_speed_m_s = 1e6;
  e = bw_engine_create(&d, err, sizeof err);
  bw_engine_body kb = add_body(e, "kicked", 1.0, NULL);
  bw_engine_body_add_force(e, kb, (double[3]){1e4, 0, 0}, NULL);
  assert_int_equal(bw_engine_step(e, msg, sizeof msg), BW_EDIVERGED);
  assert_non_null(strstr(msg, "kinetic energy"));
  assert_non_null(strstr(msg, "'kicked'"));
  bw_engine_destroy(e);

  /* NaN forces are caught at once, naming the body */
  e = world_nog(1e-3);
  bw_engine_body b = add_body(e, "probe", 1.0, NULL);
  bw_engine_body_add_force(e, b, (double[3]){NAN, 0, 0}, NULL);
  assert_int_equal(bw_engine_step(e, msg, sizeof msg), BW_EDIVERGED);
  assert_non_null(strstr(msg, "'probe'"));
  assert_non_null(strstr(msg, "non-finite"));
  bw_engine_destroy(e);
}

/* bad input is refused with a message, never an ODE abort */
static void test_bad_input(void **state) {
  (void)state;
  char err[256];
  bw_engine_def d = bw_engine_default();
  d.stepper = BW_ENGINE_QUICKSTEP;
  assert_null(bw_engine_create(&d, err, sizeof err));
  assert_non_null(strstr(err, "QuickStep"));
  d = bw_engine_default();
  d.dt_s = -1;
  assert_null(bw_engine_create(&d, err, sizeof err));
  bw_engine *e = world_nog(1e-3);
  bw_engine_body_def bd = bw_engine_body_default();
  bd.mass.mass_kg = -1;
  bw_engine_body b;
  assert_int_equal(bw_engine_body_create(e, &bd, &b, err, sizeof err), BW_EINPUT);
  bd = bw_engine_body_default();
  bd.mass.inertia[3] = 1.0; /* |Ixy| > diagonal: not positive definite */
  assert_int_equal(bw_engine_body_create(e, &bd, &b, err, sizeof err), BW_EINPUT);
  b = add_body(e, "a", 1, NULL);
  bw_engine_joint j;
  assert_int_equal(bw_engine_slider_create(e, b, b, (double[3]){1, 0, 0}, &j, err, sizeof err),
                   BW_EINPUT);
  assert_int_equal(bw_engine_slider_create(e, b, (bw_engine_body){-1}, (double[3]){0, 0, 0}, &j,
                                           err, sizeof err),
                   BW_EINPUT);
  bw_engine_stick s;
  assert_int_equal(bw_engine_stick_create(e, b, &s, err, sizeof err), BW_OK);
  bw_engine_stick_bounds sb;
  memset(&sb, 0, sizeof sb);
  sb.nlin = 2;
  sb.lin_axis[0][0] = 1;
  sb.lin_axis[1][0] = 1; /* parallel axes */
  sb.lin_axis[1][1] = 1;
  assert_int_equal(bw_engine_stick_set(e, s, &sb, err, sizeof err), BW_EINPUT);
  bw_engine_destroy(e);
}

/* QuickStep with a seed: the same seed gives the same bytes */
static void test_quickstep_seeded(void **state) {
  (void)state;
  char err[256];
  double *r[2];
  size_t n = 0;
  for (int k = 0; k < 2; ++k) {
    bw_engine_def d = bw_engine_default();
    d.stepper = BW_ENGINE_QUICKSTEP;
    d.quickstep_iters = 40;
    d.quickstep_seed = 12345;
    d.dt_s = 2e-4;
    bw_engine *e = bw_engine_create(&d, err, sizeof err);
    assert_non_null(e);
    fixture fx;
    assert_int_equal(fixture_build(e, &fx, 100, 2.0, 5.0, 3.0, 1), BW_OK);
    run_fixture(e, &fx, 500);
    save_bytes(e, &r[k], &n);
    bw_engine_destroy(e);
  }
  assert_memory_equal(r[0], r[1], n * sizeof(double));
  free(r[0]), free(r[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stick_exact),       cmocka_unit_test(test_stick_asymmetric),
      cmocka_unit_test(test_stick_enable),      cmocka_unit_test(test_slider_spring_period),
      cmocka_unit_test(test_hinge_motor_holds), cmocka_unit_test(test_hinge_reaction),
      cmocka_unit_test(test_body_com_offset),   cmocka_unit_test(test_save_restore_bytes),
      cmocka_unit_test(test_divergence),        cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_quickstep_seeded),  cmocka_unit_test(test_stick_angular),
      cmocka_unit_test(test_init_refcount),     cmocka_unit_test(test_slider_motor_friction),
      cmocka_unit_test(test_hinge_torque_and_axis),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
