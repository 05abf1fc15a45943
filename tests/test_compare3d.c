/* tests/test_compare3d.c — burrow compare in 3D (docs/outputs.md): the path
 * error of two paths against known offsets and rotations; the needle model's
 * curvature and speed fitted by least squares recover a needle path's own;
 * and the fit to a short co-simulation under the schedule 0:0, T:90, 2T:180.
 * Runs are short and meshes coarse (ASan). */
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

#include "test_spec.h"

/* a needle path: the scenario's reduced def, unbounded, with the given
 * curvature and speed */
static void needle_path(const bw_spec_reduced *x, double kappa, double v, bw_traj *t) {
  bw_reduced_def d = x->def;
  d.needle.curvature_per_m = kappa;
  d.speed_m_s = v;
  d.bounded = 0;
  bw_run_summary sum;
  if (bw_reduced_run(&d, t, &sum, err, sizeof err) != BW_OK) fail_msg("reduced: %s", err);
}

static void schedule_spec(bw_spec *s, double T) {
  char sched[128], dur[64];
  snprintf(sched, sizeof sched, "steering.schedule=0:0, %.17g:90, %.17g:180", T, 2 * T);
  snprintf(dur, sizeof dur, "sim.duration_s=%.17g", 3 * T);
  spec_with(s, "robot.stop_side=front", "robot.fin_length_m=0.02", "medium.law=rft",
            "actuator.freq_hz=5", "actuator.volts=11.5", "sim.sample_hz=50",
            "cosim.weight=held", "cosim.mesh_edge_m=0.008", sched, dur, NULL);
}

/* the error of a path against itself, shifted, and turned */
static void test_path_compare(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 10);
  bw_spec_reduced *x = malloc(sizeof *x);
  assert_int_equal(bw_spec_reduced_def(&s, x, err, sizeof err), BW_OK);
  bw_traj a, b;
  needle_path(x, 1.5, 0.01, &a);
  needle_path(x, 1.5, 0.01, &b);
  bw_path_diff d;
  assert_int_equal(bw_path_compare(&a, &b, NULL, NULL, &d, err, sizeof err), BW_OK);
  assert_int_equal(d.n, a.n);
  assert_true(d.max_m == 0 && d.final_m == 0 && d.heading_max_deg < 1e-6);
  /* b shifted by (3, -4, 12) mm: 13 mm everywhere, no heading error */
  for (int i = 0; i < b.n; ++i) b.pos[3 * i] += 0.003, b.pos[3 * i + 1] -= 0.004, b.pos[3 * i + 2] += 0.012;
  double *e = malloc(sizeof(double) * 2 * (size_t)a.n);
  assert_int_equal(bw_path_compare(&a, &b, e, e + a.n, &d, err, sizeof err), BW_OK);
  for (int i = 0; i < d.n; ++i) assert_true(fabs(e[i] - 0.013) < 1e-12 && e[a.n + i] < 1e-6);
  assert_true(fabs(d.max_m - 0.013) < 1e-12 && fabs(d.final_m - 0.013) < 1e-12 && fabs(d.rms_m - 0.013) < 1e-12);
  bw_traj_free(&b);
  /* a faster needle: the error grows with time, max = final at the end, and the
   * heading error at the end is the difference of the turned angles */
  needle_path(x, 1.5, 0.012, &b);
  assert_int_equal(bw_path_compare(&a, &b, e, e + a.n, &d, err, sizeof err), BW_OK);
  assert_true(d.max_m >= d.final_m && d.final_m > 0 && d.rms_m <= d.max_m);
  assert_true(fabs(d.max_t_s - a.t[a.n - 1]) < 1e-9);
  assert_true(d.heading_max_deg >= d.heading_final_deg && d.heading_final_deg > 0);
  /* on the first segment (psi = 0, a planar circle) the heading error is
   * kappa (v_b - v_a) t exactly */
  int i = 5 * 50; /* t = 5 s */
  assert_true(fabs(a.t[i] - 5.0) < 1e-9);
  assert_true(fabs(e[a.n + i] - 1.5 * 0.002 * 5.0 / BW_DEG) < 1e-6);
  free(e);
  bw_traj_free(&a), bw_traj_free(&b);
  free(x);
}

/* least squares recover a needle path's own curvature and speed, from a
 * guess 35 % and 60 % off, with the residual at rounding level */
static void test_fit_recovers(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 10);
  bw_spec_reduced *x = malloc(sizeof *x);
  assert_int_equal(bw_spec_reduced_def(&s, x, err, sizeof err), BW_OK);
  bw_traj ref;
  needle_path(x, 1.3, 0.0125, &ref);
  bw_needle_fit f;
  assert_int_equal(bw_needle_fit_path(&x->def, &ref, 2.0, 0.02, &f, err, sizeof err), BW_OK);
  print_message("fit: kappa %.12g speed %.12g, rms %.3g m (before %.3g), %d iterations\n", f.curvature_per_m,
                f.speed_m_s, f.rms_m, f.rms0_m, f.iterations);
  assert_true(f.converged);
  assert_true(fabs(f.curvature_per_m - 1.3) < 1e-7 * 1.3);
  assert_true(fabs(f.speed_m_s - 0.0125) < 1e-7 * 0.0125);
  assert_true(f.rms_m < 1e-9 && f.max_m < 1e-9 && f.rms0_m > 0.01);
  bw_traj_free(&ref);
  free(x);
}

/* the fit to a short co-simulation (the schedule scaled to T = 3 s, held as
 * in the paper's scenarios): the fit lowers the residual; the reduced run with
 * the fitted values (phi0 = atan(kappa L), reduced.speed_m_s) reproduces the
 * fit's residual path to rounding (two routes to the same needle path); and
 * the error of that run against the 3D path is what compare.json reports. The
 * issue's "within 5 % of the path length everywhere" is measured and printed,
 * not asserted: it does not hold (docs/outputs.md, burrow compare) */
static void test_fit_cosim(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 3);
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  assert_int_equal(bw_cosim_run(c, &tc, &sc, NULL, err, sizeof err), BW_OK);
  bw_cosim_free(c);
  bw_spec_reduced *x = malloc(sizeof *x);
  assert_int_equal(bw_spec_reduced_def(&s, x, err, sizeof err), BW_OK);
  double tend = tc.t[tc.n - 1];
  bw_needle_fit f;
  assert_int_equal(bw_needle_fit_path(&x->def, &tc, x->def.needle.curvature_per_m,
                                      sc.path_length_m / tend, &f, err, sizeof err), BW_OK);
  assert_true(f.converged);
  assert_true(f.rms_m < f.rms0_m);
  s.steering.phi0_deg = atan(f.curvature_per_m * s.robot.constraint_length_m) / BW_DEG;
  s.reduced.speed_m_s = f.speed_m_s;
  assert_int_equal(bw_spec_reduced_run(&s, &tr, &sr, err, sizeof err), BW_OK);
  assert_false(sr.stopped);
  bw_path_diff d;
  assert_int_equal(bw_path_compare(&tc, &tr, NULL, NULL, &d, err, sizeof err), BW_OK);
  assert_int_equal(d.n, tc.n);
  assert_true(fabs(d.max_m - f.max_m) < 1e-9 && fabs(d.rms_m - f.rms_m) < 1e-9);
  assert_true(d.max_m >= d.final_m && d.max_m >= d.rms_m && d.heading_max_deg >= d.heading_final_deg);
  print_message("cosim %.4g m slid; fit kappa %.4g 1/m, speed %.4g mm/s; rms %.3g -> %.3g mm; "
                "max error %.3g mm = %.3g of the path length (at %.3g s); heading max %.3g deg\n",
                sc.path_length_m, f.curvature_per_m, 1e3 * f.speed_m_s, 1e3 * f.rms0_m, 1e3 * f.rms_m,
                1e3 * d.max_m, d.max_m / sc.path_length_m, d.max_t_s, d.heading_max_deg);
  bw_traj_free(&tc), bw_traj_free(&tr);
  free(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_path_compare),
      cmocka_unit_test(test_fit_recovers),
      cmocka_unit_test(test_fit_cosim),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
