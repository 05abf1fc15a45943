/* tests/test_engine_fixture.h — a 3-body robot-like system shared by the
 * engine tests: a shell, an inner mass on a slider along the shell's axis
 * (spring + square-wave force), a tip on a hinge about the axis driven by a
 * rate-limited position controller, and stick rows holding the shell. */
#ifndef BW_TEST_ENGINE_FIXTURE_H
#define BW_TEST_ENGINE_FIXTURE_H

#include <math.h>
#include <string.h>

#include "engine.h"

/* cmocka group setup and teardown: ODE initialised once per test program */
static inline int engine_group_setup(void **state) {
  (void)state;
  char err[256];
  return bw_engine_init(err, sizeof err) == BW_OK ? 0 : -1;
}
static inline int engine_group_teardown(void **state) {
  (void)state;
  bw_engine_shutdown();
  return 0;
}

/* |a - b| <= tol in double precision (cmocka's float assert rounds to float);
 * include after <cmocka.h> */
#define assert_near(a, b, tol) assert_near_at((a), (b), (tol), #a, __FILE__, __LINE__)
static inline void assert_near_at(double a, double b, double tol, const char *what,
                                  const char *file, int line) {
  if (!(fabs(a - b) <= tol)) {
    print_error("%s = %.17g, expected %.17g +- %.3g\n", what, a, b, tol);
    _fail(file, line);
  }
}

typedef struct {
  bw_engine_body shell, inner, tip;
  bw_engine_joint slider, hinge;
  bw_engine_stick stick;
  double k1_n_m;     /* spring between shell and inner mass */
  double f_max_n;    /* square-wave force amplitude */
  double freq_hz;    /* square-wave frequency */
  double roll_rate;  /* tip roll target rate, rad/s */
  double f_stick_n;  /* axial stick bound */
} fixture;

static inline bw_status fixture_build(bw_engine *e, fixture *fx, double k1, double fmax,
                                      double freq, double roll_rate, int with_stick) {
  char err[256];
  memset(fx, 0, sizeof *fx);
  fx->k1_n_m = k1;
  fx->f_max_n = fmax;
  fx->freq_hz = freq;
  fx->roll_rate = roll_rate;
  fx->f_stick_n = 1.0;
  /* the robot's axis is world x: cylinders (local z) rotated by +90 deg about y */
  const double qy[4] = {sqrt(0.5), 0, sqrt(0.5), 0};
  bw_engine_body_def d = bw_engine_body_default();
  d.name = "shell";
  bw_engine_mass_cylinder(0.164, 0.016, 0.2, 2, &d.mass);
  memcpy(d.quat, qy, sizeof qy);
  bw_status st = bw_engine_body_create(e, &d, &fx->shell, err, sizeof err);
  if (st) return st;
  d.name = "inner";
  bw_engine_mass_cylinder(0.3, 0.01, 0.05, 2, &d.mass);
  d.pos_m[0] = 0.01;
  st = bw_engine_body_create(e, &d, &fx->inner, err, sizeof err);
  if (st) return st;
  d.name = "tip";
  bw_engine_mass_cylinder(0.02, 0.016, 0.03, 2, &d.mass);
  d.pos_m[0] = 0.115;
  st = bw_engine_body_create(e, &d, &fx->tip, err, sizeof err);
  if (st) return st;
  const double ax[3] = {1, 0, 0}, anchor[3] = {0.1, 0, 0};
  st = bw_engine_slider_create(e, fx->shell, fx->inner, ax, &fx->slider, err, sizeof err);
  if (st) return st;
  st = bw_engine_hinge_create(e, fx->tip, fx->shell, anchor, ax, &fx->hinge, err, sizeof err);
  if (st) return st;
  if (with_stick) {
    st = bw_engine_stick_create(e, fx->shell, &fx->stick, err, sizeof err);
    if (st) return st;
    bw_engine_stick_bounds b;
    memset(&b, 0, sizeof b);
    b.nlin = 3;
    for (int i = 0; i < 3; ++i) {
      b.lin_axis[i][i] = 1;
      b.lin_fwd_n[i] = b.lin_back_n[i] = i == 0 ? fx->f_stick_n : 10.0;
    }
    b.lin_back_n[0] = 0.6 * fx->f_stick_n; /* asymmetric, as a bevel makes it */
    b.nang = 3;
    for (int i = 0; i < 3; ++i) {
      b.ang_axis[i][i] = 1;
      b.ang_fwd_nm[i] = b.ang_back_nm[i] = 1.0;
    }
    st = bw_engine_stick_set(e, fx->stick, &b, err, sizeof err);
    if (st) return st;
  }
  return BW_OK;
}

/* forces and motor targets for the step starting at the world's time */
static inline void fixture_drive(bw_engine *e, const fixture *fx) {
  double t = bw_engine_time(e);
  double x, xd, ang, rate;
  bw_engine_slider_position(e, fx->slider, &x, &xd);
  double phase = fmod(t * fx->freq_hz, 1.0);
  double f = (phase < 0.5 ? fx->f_max_n : 0.0) - fx->k1_n_m * x;
  bw_engine_slider_add_force(e, fx->slider, f);
  bw_engine_hinge_angle(e, fx->hinge, &ang, &rate);
  /* position control of the roll angle toward a ramp, rate-limited */
  double target = remainder(fx->roll_rate * t, 2 * BW_PI);
  double errang = remainder(target - ang, 2 * BW_PI);
  double v = 50.0 * errang;
  if (v > 2 * fx->roll_rate + 1) v = 2 * fx->roll_rate + 1;
  if (v < -(2 * fx->roll_rate + 1)) v = -(2 * fx->roll_rate + 1);
  bw_engine_hinge_motor(e, fx->hinge, v, 0.05);
}

#endif
