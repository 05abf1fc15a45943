/* tests/test_cosim.c — circle fits, sweep grids, resumable sweeps,
 * schedule parsing, the reduced pipeline against the kinematic closed form */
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
#include <unistd.h>

#include "fit.h"
#include "spec_defs.h"
#include "sweep.h"
#include "sweep_internal.h"

static void test_fit_exact_arc(void **state) {
  (void)state;
  /* an arc of radius 0.37 m in a tilted plane */
  double p[3 * 50], c[3] = {0.1, -0.2, 0.3}, u[3] = {1, 0, 0}, v[3] = {0, cos(0.4), sin(0.4)};
  for (int i = 0; i < 50; ++i) {
    double a = 0.9 * i / 49.0;
    for (int k = 0; k < 3; ++k) p[3 * i + k] = c[k] + 0.37 * (cos(a) * u[k] + sin(a) * v[k]);
  }
  bw_circle_fit f;
  assert_int_equal(bw_fit_circle(p, 50, &f, NULL, 0), BW_OK);
  assert_true(fabs(f.radius_m - 0.37) < 1e-10);
  for (int k = 0; k < 3; ++k) assert_true(fabs(f.center_m[k] - c[k]) < 1e-9);
  assert_true(f.rms_m < 1e-10);
  assert_true(f.converged && f.plane_rms_m < 1e-8); /* the covariance's rounding */
  /* normal is perpendicular to the plane */
  double n = u[0] * f.normal[0] + u[1] * f.normal[1] + u[2] * f.normal[2];
  assert_true(fabs(n) < 1e-9);
}

static void test_fit_noise_and_line(void **state) {
  (void)state;
  double p[3 * 200];
  unsigned s = 12345;
  for (int i = 0; i < 200; ++i) {
    double a = 2.0 * i / 199.0;
    s = s * 1103515245u + 12345u;
    double e = 1e-4 * (((s >> 8) & 0xffff) / 65535.0 - 0.5);
    p[3 * i] = (0.25 + e) * cos(a);
    p[3 * i + 1] = (0.25 + e) * sin(a);
    p[3 * i + 2] = 0;
  }
  bw_circle_fit f;
  assert_int_equal(bw_fit_circle(p, 200, &f, NULL, 0), BW_OK);
  assert_true(fabs(f.radius_m - 0.25) < 2e-5);
  assert_true(f.rms_m < 5e-5 && f.rms_m > 1e-6);
  assert_true(f.converged);
  for (int i = 0; i < 200; ++i) {
    p[3 * i] = 0.01 * i;
    p[3 * i + 1] = 0.02 * i;
    p[3 * i + 2] = -0.005 * i;
  }
  assert_int_equal(bw_fit_circle(p, 200, &f, NULL, 0), BW_OK);
  assert_true(isinf(f.radius_m));
  assert_int_equal(bw_fit_circle(p, 2, &f, NULL, 0), BW_EINPUT);
}

/* a segment's circle is fitted where its path is planar and refused where
 * it is not: an arc in a tilted plane against a helix of 3 mm radius and
 * 0.1 m pitch around a line (the path of a spinning bevel) */
static void test_segment_planarity(void **state) {
  (void)state;
  bw_traj t;
  assert_int_equal(bw_traj_alloc(&t, 400, NULL, 0), BW_OK);
  for (int helix = 0; helix < 2; ++helix) {
    for (int i = 0; i < 400; ++i) {
      double s = 0.13 * i / 399.0, a = 2 * BW_PI * s / 0.1;
      double *p = &t.pos[3 * i];
      t.t[i] = 0.03 * i;
      if (helix) {
        p[0] = s, p[1] = 0.003 * cos(a), p[2] = -0.045 + 0.003 * sin(a);
      } else { /* R = 0.5 m in the plane tilted 20 deg about x */
        double y = 0.5 - 0.5 * cos(s / 0.5);
        p[0] = 0.5 * sin(s / 0.5), p[1] = y * cos(0.35), p[2] = -0.045 + y * sin(0.35);
      }
      t.quat[4 * i] = 1, t.quat[4 * i + 1] = t.quat[4 * i + 2] = t.quat[4 * i + 3] = 0;
    }
    t.n = 400;
    bw_run_summary sum;
    memset(&sum, 0, sizeof sum);
    assert_int_equal(bw_run_fit_segments(NULL, 0, helix, 0.2, &t, &sum, NULL, 0), BW_OK);
    assert_int_equal(sum.nseg, 1);
    if (helix) {
      assert_false(sum.seg[0].planar);
      assert_true(isnan(sum.seg[0].radius_m) && sum.seg[0].plane_rms_m > 1e-3);
    } else {
      assert_true(sum.seg[0].planar);
      assert_true(fabs(sum.seg[0].radius_m - 0.5) < 1e-9);
    }
  }
  bw_traj_free(&t);
}

static char path[256];

static void write_file(const char *name, const char *text) {
  snprintf(path, sizeof path, "%s_%ld.ini", name, (long)getpid());
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

static void test_sweep_grid(void **state) {
  (void)state;
  write_file("sweep_grid",
             "[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 1:100:3:log\n"
             "axis.2 = sim.cycles: 10:20:3\n[sim]\nskip_cycles = 2\n");
  bw_sweep *sw = malloc(sizeof *sw);
  char err[1024];
  assert_int_equal(bw_sweep_load(path, sw, err, sizeof err), BW_OK);
  unlink(path);
  assert_int_equal(sw->npoints, 9);
  assert_true(fabs(bw_sweep_axis_value(&sw->axis[0], 1) - 10.0) < 1e-12);
  assert_true(bw_sweep_axis_value(&sw->axis[0], 2) == 100.0);
  assert_true(bw_sweep_axis_value(&sw->axis[1], 1) == 15.0);
  int idx[BW_SWEEP_MAX_AXES];
  bw_sweep_unravel(sw, 5, idx); /* last axis fastest */
  assert_int_equal(idx[0], 1);
  assert_int_equal(idx[1], 2);
  bw_spec p;
  assert_int_equal(bw_sweep_point(sw, 5, &p, err, sizeof err), BW_OK);
  assert_true(fabs(p.actuator.freq_hz - 10.0) < 1e-12);
  assert_int_equal(p.sim.cycles, 20);
  assert_int_equal(p.sim.skip_cycles, 2);
  free(sw);
}

/* a sweep's runs share the memory: threads x the largest point's estimate
 * must fit, and each run's map plans with its share */
static void test_sweep_memory(void **state) {
  (void)state;
  write_file("sweep_memory", "[sweep]\nmodel = cosim\naxis.1 = cosim.disturbed_res_m: 0.001:0.004:4\n");
  bw_sweep *sw = malloc(sizeof *sw);
  char err[1024];
  if (bw_sweep_load(path, sw, err, sizeof err) != BW_OK) fail_msg("%s", err);
  unlink(path);
  /* the finest voxels need the most: the first point, 64 times the map of the last */
  bw_spec p0, p3;
  assert_int_equal(bw_sweep_point(sw, 3, &p0, err, sizeof err), BW_OK);
  assert_int_equal(bw_sweep_point(sw, 0, &p3, err, sizeof err), BW_OK);
  const double w3 = bw_spec_run_bytes(&p3, 1, 0), w0 = bw_spec_run_bytes(&p0, 1, 0);
  const double mesh = bw_spec_run_bytes(&p3, 0, 1);
  assert_true(w3 > w0 && mesh > 0 && mesh < w0);
  /* the map's part (run 0: no samples) goes with 1 / res^3 */
  const double v3 = bw_spec_run_bytes(&p3, 0, 0) - mesh, v0 = bw_spec_run_bytes(&p0, 0, 0) - mesh;
  assert_true(fabs(v3 / v0 - 64.0) < 1e-9);
  assert_true(w3 - v3 - mesh > 0); /* and the samples */
  int fit, wp;
  double worst;
  assert_int_equal(bw_sweep_threads_in_memory(sw, 8, 2.5 * w3, &fit, &worst, &wp), 1);
  assert_int_equal(fit, 2);
  assert_int_equal(wp, 0);
  assert_true(worst == w3);
  assert_int_equal(bw_sweep_threads_in_memory(sw, 2, 2.5 * w3, &fit, &worst, &wp), 1);
  assert_int_equal(fit, 2);
  assert_int_equal(bw_sweep_threads_in_memory(sw, 8, 0.5 * w3, &fit, &worst, &wp), 0);
  /* each run's map may grow to its share of the budget less its mesh and samples */
  setenv("BURROW_MEMORY_GB", "10", 1);
  p3.runs_at_once = 1;
  const double m1 = bw_spec_map_budget_bytes(&p3);
  p3.runs_at_once = 4;
  const double m4 = bw_spec_map_budget_bytes(&p3);
  unsetenv("BURROW_MEMORY_GB");
  assert_true(fabs((m1 - m4) - 0.75e10) < 1.0);
  free(sw);
}

static void test_sweep_resume(void **state) {
  (void)state;
  write_file("sweep_resume", "[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 3:15:9\n"
                             "[sim]\ncycles = 30\nskip_cycles = 10\n");
  bw_sweep *sw = malloc(sizeof *sw);
  char err[1024], rec[300];
  assert_int_equal(bw_sweep_load(path, sw, err, sizeof err), BW_OK);
  unlink(path);
  snprintf(rec, sizeof rec, "sweep_resume_%ld.record", (long)getpid());
  unlink(rec);
  bw_sweep_result full[9], again[9];
  int resumed = -1;
  bw_sweep_opts o = bw_sweep_opts_default();
  o.threads = 1;
  o.record = rec;
  assert_int_equal(bw_sweep_run(sw, &o, full, &resumed, err, sizeof err), BW_OK);
  assert_int_equal(resumed, 0);
  /* keep the header and the first four records, as if interrupted */
  FILE *fp = fopen(rec, "r");
  char lines[6][4096];
  int n = 0;
  while (n < 5 && fgets(lines[n], sizeof lines[n], fp)) ++n;
  fclose(fp);
  assert_int_equal(n, 5);
  /* a line whose text changed fails its check; a torn last line (no newline) too */
  char *sp = strchr(lines[4], ' ');
  assert_non_null(sp);
  sp[1] = sp[1] == '0' ? '1' : '0'; /* the fourth point's status */
  fp = fopen(rec, "w");
  for (int i = 0; i < n; ++i) fputs(lines[i], fp);
  lines[1][strlen(lines[1]) / 2] = '\0';
  fputs(lines[1], fp); /* half of a line, as a kill during the write would leave */
  fclose(fp);
  memset(again, 0, sizeof again);
  o.threads = 2;
  assert_int_equal(bw_sweep_run(sw, &o, again, &resumed, err, sizeof err), BW_OK);
  assert_int_equal(resumed, 3);
  for (int p = 0; p < 9; ++p) {
    assert_int_equal(full[p].status, again[p].status);
    for (int m = 0; m < sw->model->nmetric; ++m)
      assert_memory_equal(&full[p].metric[m], &again[p].metric[m], sizeof(double));
  }
  /* the record was rewritten without the bad lines: every line now verifies */
  unsigned char done[9] = {0};
  int nread, ndropped, exists;
  assert_int_equal(bw_sweep_record_read(rec, sw, 0, 1, again, done, &nread, &ndropped, &exists,
                                        err, sizeof err),
                   BW_OK);
  assert_int_equal(exists, 1);
  assert_int_equal(nread, 9);
  assert_int_equal(ndropped, 0);
  /* a complete record resumes everything and computes nothing */
  assert_int_equal(bw_sweep_run(sw, &o, again, &resumed, err, sizeof err), BW_OK);
  assert_int_equal(resumed, 9);
  /* a record of another sweep is refused, naming the record */
  sw->axis[0].stop = 16;
  assert_int_equal(bw_sweep_run(sw, &o, again, &resumed, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, rec));
  assert_non_null(strstr(err, "different sweep"));
  bw_sweep_record_remove(rec);
  assert_int_equal(access(rec, F_OK), -1);
  free(sw);
}

static void test_schedule(void **state) {
  (void)state;
  bw_spec s;
  char err[512];
  bw_kin_point pts[8];
  int n;
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_set(&s, "steering.schedule=0:0, 12.5:180,20:-90", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_roll_schedule(&s, pts, 8, &n, err, sizeof err), BW_OK);
  assert_int_equal(n, 3);
  assert_true(pts[1].t_s == 12.5 && fabs(pts[1].value - BW_PI) < 1e-15);
  assert_true(fabs(pts[2].value + BW_PI / 2) < 1e-15);
  assert_int_equal(bw_scenario_set(&s, "steering.schedule=0:0, 10:5, 5:1", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_roll_schedule(&s, pts, 8, &n, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "times must increase"));
  assert_int_equal(bw_scenario_set(&s, "steering.schedule=", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "steering.roll_deg=90", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_roll_schedule(&s, pts, 8, &n, err, sizeof err), BW_OK);
  assert_int_equal(n, 1);
  assert_true(fabs(pts[0].value - BW_PI / 2) < 1e-15);
}

/* the reduced pipeline: path length = |mean velocity| x time, arcs of L/tan phi0 */
static void test_reduced_pipeline(void **state) {
  (void)state;
  bw_spec s;
  char err[1024];
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_set(&s, "robot.stop_side=front", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "actuator.freq_hz=5", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "sim.duration_s=20", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "sim.sample_hz=20", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "sim.skip_cycles=20", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "steering.schedule=0:0, 10:180", err, sizeof err), BW_OK);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(bw_spec_reduced_run(&s, NULL, &t, &sum, err, sizeof err), BW_OK);
  assert_int_equal(t.n, 401);
  /* the same mean velocity from the thrust model alone over the same cycles */
  bw_thrust_def d;
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_OK);
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 100;
  o.skip_cycles = 20;
  bw_thrust_summary r;
  assert_int_equal(bw_thrust_run(&d, &o, &r, err, sizeof err), BW_OK);
  assert_true(r.mean_velocity_m_s > 0); /* front stop: forward */
  assert_true(fabs(sum.mean_axial_speed_m_s - r.mean_velocity_m_s) <= 1e-15 * fabs(r.mean_velocity_m_s) + 1e-300);
  /* the sampled polyline's length falls short of the arc by (ds/R)^2/24 ~ 1e-7 */
  assert_true(fabs(sum.path_length_m - 20 * r.mean_velocity_m_s) < 1e-6 * sum.path_length_m);
  assert_true(fabs(sum.net_displacement_m - 20 * r.mean_velocity_m_s) < 1e-12 * sum.path_length_m);
  assert_int_equal(sum.nseg, 2);
  double R = s.robot.constraint_length_m / tan(s.steering.phi0_deg * BW_DEG);
  for (int i = 0; i < 2; ++i) {
    assert_true(fabs(sum.seg[i].radius_m - R) < 1e-8 * R);
    assert_true(fabs(sum.seg[i].phi0_deg - 22.0) < 1e-6);
  }
  /* the bevel turns toward +y first, then back: the heading rises then falls */
  assert_true(t.rpy[3 * 200 + 2] > 0);
  assert_true(fabs(t.rpy[3 * 400 + 2]) < 1e-9);
  bw_traj_free(&t);
}

/* scenario obstacles become engine obstacles; a bad hull names its section */
static void test_obstacles_in_engine(void **state) {
  (void)state;
  bw_spec s;
  char err[1024];
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_set(&s, "obstacle.rock.type=sphere", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "obstacle.slab.rpy_deg=0, 0, 45", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "obstacle.gem.type=hull", err, sizeof err), BW_OK);
  assert_int_equal(bw_scenario_set(&s, "obstacle.gem.points_m=0,0,0; 0.1,0,0; 0,0.1,0; 0,0,0.1", err, sizeof err), BW_OK);
  assert_int_equal(bw_engine_init(err, sizeof err), BW_OK);
  bw_engine_def d = bw_engine_default();
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  assert_int_equal(bw_spec_add_obstacles(&s, e, err, sizeof err), BW_OK);
  assert_int_equal(bw_engine_obstacle_count(e), 3);
  bw_engine_obstacle_info info;
  assert_int_equal(bw_engine_obstacle_describe(e, (bw_engine_obstacle){1}, &info, NULL, 0, NULL, 0), BW_OK);
  /* yaw 45 deg about z: q = (cos 22.5, 0, 0, sin 22.5) */
  assert_true(fabs(info.quat[0] - cos(BW_PI / 8)) < 1e-12 && fabs(info.quat[3] - sin(BW_PI / 8)) < 1e-12);
  bw_engine_destroy(e);
  assert_int_equal(bw_scenario_set(&s, "obstacle.gem.points_m=0,0,0; 1,0,0", err, sizeof err), BW_OK);
  e = bw_engine_create(&d, err, sizeof err);
  assert_int_equal(bw_spec_add_obstacles(&s, e, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "obstacle.gem.points_m"));
  bw_engine_destroy(e);
  bw_engine_shutdown();
}

/* actuator.volts: through newtons_per_volt, or through volts_table (linear
 * between points, held outside), into the thrust model and the 3D robot alike */
static void test_solenoid_voltage(void **state) {
  (void)state;
  char err[1024];
  bw_spec s;
  bw_spec_default(&s);
  bw_thrust_def td;
  bw_robot_def rd;
  assert_int_equal(bw_scenario_set(&s, "actuator.volts=11.5", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
  assert_true(fabs(td.fmax_n - 11.5 * 0.2) < 1e-15);
  assert_int_equal(bw_scenario_set(&s, "actuator.volts_table=8:1.5, 12:2.5", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
  assert_true(fabs(td.fmax_n - (1.5 + 3.5 / 4.0)) < 1e-15);
  assert_int_equal(bw_spec_robot_def(&s, &rd, err, sizeof err), BW_OK);
  assert_true(bw_solenoid_fmax(&rd.solenoid) == td.fmax_n);
  assert_int_equal(bw_scenario_set(&s, "actuator.volts=20", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
  assert_true(td.fmax_n == 2.5); /* held above the table */
  assert_int_equal(bw_scenario_set(&s, "actuator.volts_table=8:1.5, 7:2.5", err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "actuator.volts_table"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fit_exact_arc), cmocka_unit_test(test_fit_noise_and_line),
      cmocka_unit_test(test_segment_planarity),         cmocka_unit_test(test_sweep_grid),
      cmocka_unit_test(test_sweep_memory), cmocka_unit_test(test_sweep_resume),  cmocka_unit_test(test_schedule),
      cmocka_unit_test(test_reduced_pipeline), cmocka_unit_test(test_obstacles_in_engine),
      cmocka_unit_test(test_solenoid_voltage),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
