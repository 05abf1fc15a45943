/* tests/test_dem_couple.c — the robot in a DEM bed on a tiny bed (about a
 * thousand 5 mm beads around a 60 mm x 16 mm robot): the bed carries a robot
 * at rest, a prescribed motion through the provider reads the force the
 * forced-motion reference (burrow dem) reads for the same motion, and the
 * coupling converges at first order in its step. Skipped when
 * burrow-dem-bed (LIGGGHTS' library) or the liggghts executable is missing. */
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
#include <sys/stat.h>
#include <unistd.h>

#include "dem_couple.h"

#ifndef BW_DEM_BED
#define BW_DEM_BED ""
#endif

static char g_tmp[512];

static int have_bed(void) {
  bw_dem_couple_def d = bw_dem_couple_default();
  snprintf(d.server, sizeof d.server, "%s", BW_DEM_BED);
  return BW_DEM_BED[0] && bw_dem_couple_available(&d, NULL, 0);
}

/* the tiny robot: flat nose, 60 mm x 16 mm, axis 25 mm deep */
static bw_cosim_def tiny_def(double duration_s, int couple_steps, bw_dem_couple_def *dd,
                             const char *sub) {
  bw_cosim_def d = bw_cosim_default();
  d.robot.geometry.radius_m = 0.008;
  d.robot.geometry.length_m = 0.06;
  d.robot.geometry.bevel_angle_rad = BW_PI / 2;
  d.robot.geometry.mesh_edge_m = 0.004;
  d.robot.inner_radius_m = 0.005;
  /* the real robot's mean density (0.464 kg in 161 cm^3) at this size */
  d.robot.shell_mass_kg = 0.015;
  d.robot.inner_mass_kg = 0.02;
  d.robot.pos_m[2] = -0.025;
  d.duration_s = duration_s;
  d.sample_hz = 500;
  *dd = bw_dem_couple_default();
  dd->dem.wall_clearance_m = 0.008;
  dd->dem.settle_s = 0.08;
  dd->travel_m = 0.005;
  dd->couple_steps = couple_steps;
  dd->snapshots = 0;
  dd->duration_s = duration_s;
  snprintf(dd->server, sizeof dd->server, "%s", BW_DEM_BED);
  snprintf(dd->dir, sizeof dd->dir, "%s/%s", g_tmp, sub);
  mkdir(dd->dir, 0755);
  char err[1024] = "";
  bw_status st = bw_dem_couple_plan(dd, &d.robot, d.medium.surface_z_m, &d.engine.container, err,
                                    sizeof err);
  if (st != BW_OK) fail_msg("%s", err);
  d.engine.dt_s = couple_steps * dd->dem.dt_s;
  d.provider = bw_dem_couple_provider();
  d.provider_user = dd;
  return d;
}

typedef struct {
  double t, z, x;
  double fz, fx; /* the bed's force on shell + tip */
} sample;

/* run d to its end, recording every step */
static int run_all(const bw_cosim_def *d, sample **out) {
  char err[1024] = "";
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  if (bw_cosim_model_create(d, &m, NULL, NULL, err, sizeof err) != BW_OK) fail_msg("%s", err);
  if (bw_cosim_data_create(m, &data, err, sizeof err) != BW_OK) fail_msg("%s", err);
  int n = (int)lround(d->duration_s / d->engine.dt_s) + 2, k = 0;
  sample *s = calloc((size_t)n, sizeof *s);
  assert_non_null(s);
  while (bw_cosim_done(data) == BW_COSIM_RUNNING && k < n) {
    if (bw_cosim_step(m, data, 1, err, sizeof err) != BW_OK) fail_msg("%s", err);
    bw_cosim_state st;
    assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
    s[k].t = st.t_s;
    s[k].x = st.pose[BW_ROBOT_SHELL].pos_m[0];
    s[k].z = st.pose[BW_ROBOT_SHELL].pos_m[2];
    s[k].fx = st.medium_force_n[0][0] + st.medium_force_n[1][0];
    s[k].fz = st.medium_force_n[0][2] + st.medium_force_n[1][2];
    ++k;
  }
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
  *out = s;
  return k;
}

static double robot_weight(const bw_cosim_def *d) {
  const bw_robot_def *r = &d->robot;
  return (r->shell_mass_kg + r->inner_mass_kg) * 9.81; /* the shell's mass holds the tip's */
}

/* the bed carries a robot left at rest: it settles by less than a bead
 * radius and the bed's vertical force balances its weight */
static void test_bed_carries_robot(void **state) {
  (void)state;
  if (!have_bed()) skip();
  bw_dem_couple_def dd;
  bw_cosim_def d = tiny_def(0.3, 1, &dd, "rest");
  d.robot.solenoid.fmax_n = 0.0;
  d.robot.solenoid.volts = 0.0;
  sample *s;
  int n = run_all(&d, &s);
  assert_true(n > 100);
  double zmin = 0, zmax = 0, fz = 0, x0 = -0.0, dx = 0;
  int cnt = 0;
  for (int i = 0; i < n; ++i) {
    zmin = fmin(zmin, s[i].z - (-0.025));
    zmax = fmax(zmax, s[i].z - (-0.025));
    dx = fmax(dx, fabs(s[i].x - x0));
    if (s[i].t > 0.2) fz += s[i].fz, ++cnt;
  }
  fz /= cnt;
  double w = robot_weight(&d);
  print_message("rest: z moved %.3g..%.3g mm, x %.3g mm; mean F_z %.4g N over the last 0.1 s, "
                "weight %.4g N\n",
                1e3 * zmin, 1e3 * zmax, 1e3 * dx, fz, w);
  assert_true(-zmin < dd.plan.rmin_m && zmax < dd.plan.rmin_m && dx < dd.plan.rmin_m);
  assert_true(fabs(fz - w) < 0.1 * w);
  free(s);
}

/* the provider driven by a prescribed motion (no engine) reads the force the
 * forced-motion reference (burrow dem's deck, the liggghts executable) reads
 * for the same translation of the same body, within the spread over travel */
static void test_prescribed_motion(void **state) {
  (void)state;
  char exe[1024];
  if (!have_bed() || !bw_dem_liggghts(exe, sizeof exe)) skip();
  bw_dem_couple_def dd;
  bw_cosim_def d = tiny_def(0.25, 1, &dd, "pushed");
  const double v = 0.02, from = 0.002, to = 0.005;
  char err[1024] = "";
  /* the reference: the robot's hull dragged by burrow dem's deck */
  bw_mesh whole, hull;
  assert_int_equal(bw_robot_medium_mesh(&d.robot, &whole, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_dem_body_mesh(&whole, 1e-6, &hull, err, sizeof err), BW_OK);
  bw_dem_def dem = dd.dem;
  dem.travel_m = to;
  dem.steady_from_m = from;
  dem.snapshots = 0;
  bw_dem_case c;
  memset(&c, 0, sizeof c);
  c.mesh = &hull;
  assert_int_equal(bw_pose_from_quat(&c.pose, d.robot.pos_m, d.robot.quat, err, sizeof err), BW_OK);
  c.v_m_s[0] = v;
  bw_dem_plan plan;
  if (bw_dem_plan_make(&dem, &c, &plan, err, sizeof err) != BW_OK) fail_msg("%s", err);
  char dir[1100];
  snprintf(dir, sizeof dir, "%s/forced", g_tmp);
  mkdir(dir, 0755);
  assert_int_equal(bw_dem_write_deck(dir, &dem, &c, &plan, err, sizeof err), BW_OK);
  double wall = 0;
  if (bw_dem_run(dir, &plan, 1, 0, NULL, &wall, err, sizeof err) != BW_OK) fail_msg("%s", err);
  char path[1200];
  snprintf(path, sizeof path, "%s/forces.txt", dir);
  bw_dem_series ser;
  assert_int_equal(bw_dem_read_forces(path, dem.dt_s, v, &ser, err, sizeof err), BW_OK);
  double ref_mean, ref_sd;
  int ref_n;
  bw_dem_window_stats(&ser, ser.f, 0, from, to, &ref_mean, &ref_sd, &ref_n);
  bw_dem_series_free(&ser);
  bw_mesh_free(&whole);
  bw_mesh_free(&hull);

  /* the same motion through the provider, both parts' meshes */
  bw_mesh sh, tp, fs, ft;
  assert_int_equal(bw_robot_meshes(&d.robot, &sh, &tp, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_robot_facing_meshes(&sh, &tp, &fs, &ft, err, sizeof err), BW_OK);
  bw_medium_setup setup;
  memset(&setup, 0, sizeof setup);
  setup.mesh[0] = &fs;
  setup.mesh[1] = &ft;
  setup.medium = &d.medium;
  setup.dt_s = dd.dem.dt_s;
  setup.gravity_m_s2 = d.gravity_m_s2;
  const bw_medium_provider *p = bw_dem_couple_provider();
  void *inst = NULL;
  if (p->open(&dd, &setup, &inst, err, sizeof err) != BW_OK) fail_msg("%s", err);
  long steps = lround(to / v / dd.dem.dt_s);
  long per = lround(dem.sample_m / v / dd.dem.dt_s); /* steps per 0.5 mm sample */
  double sum = 0, sum2 = 0, acc = 0;
  int ns = 0;
  for (long k = 0; k < steps; ++k) {
    bw_pose pose[2];
    bw_twist tw[2];
    pose[0] = c.pose;
    pose[0].pos_m[0] += v * k * dd.dem.dt_s;
    pose[1] = pose[0];
    for (int q = 0; q < 2; ++q) {
      memset(&tw[q], 0, sizeof tw[q]);
      tw[q].v_m_s[0] = v;
    }
    double f[2][3], m[2][3];
    if (p->advance(inst, k * dd.dem.dt_s, dd.dem.dt_s, pose, tw, pose[0].pos_m, f, m, err,
                   sizeof err) != BW_OK)
      fail_msg("%s", err);
    acc += f[0][0] + f[1][0];
    if ((k + 1) % per == 0) {
      double travel = v * (k + 1) * dd.dem.dt_s;
      if (travel >= from - 1e-12) {
        double fx = acc / per;
        sum += fx, sum2 += fx * fx, ++ns;
      }
      acc = 0;
    }
  }
  p->close(inst);
  bw_mesh_free(&sh), bw_mesh_free(&tp), bw_mesh_free(&fs), bw_mesh_free(&ft);
  double mean = sum / ns, sd = sqrt(fmax(sum2 / ns - mean * mean, 0));
  print_message("pushed at %g m/s: F_x %.4g +- %.3g N (%d samples) through the provider, "
                "%.4g +- %.3g N (%d) from burrow dem's deck\n",
                v, mean, sd, ns, ref_mean, ref_sd, ref_n);
  assert_true(mean < 0 && ref_mean < 0); /* drag opposes the motion */
  assert_true(fabs(mean - ref_mean) < fmax(sd, ref_sd));
}

/* the coupling converges at first order in its step: a driven robot's path
 * at couple_steps 2 and 4 differs from the one at 1 by errors in the ratio
 * (4 - 1) / (2 - 1) = 3 (the explicit coupling's error grows with the step),
 * over the first 20 ms, while a change of the drive by 1e-7 of itself (the
 * floor set by the bed's chaos, which later swamps every difference) stays
 * far below them. The same bed each time: the pour does not depend on the
 * step. */
static void test_coupling_step_converged(void **state) {
  (void)state;
  if (!have_bed()) skip();
  static const int ks[4] = {1, 2, 4, 1};
  static const char *const sub[4] = {"step1", "step2", "step4", "step1p"};
  sample *s[4];
  int n[4];
  for (int h = 0; h < 4; ++h) {
    bw_dem_couple_def dd;
    bw_cosim_def d = tiny_def(0.02, ks[h], &dd, sub[h]);
    d.robot.stop_side = BW_ROBOT_STOP_FRONT;
    d.robot.solenoid.freq_hz = 5.0;
    d.robot.solenoid.fmax_n = 0.0;
    d.robot.solenoid.volts = h == 3 ? 11.5 * (1 + 1e-7) : 11.5;
    n[h] = run_all(&d, &s[h]);
  }
  /* the largest distance from the k = 1 path at the times all share (every
   * 4 DEM steps) */
  double e[4] = {0, 0, 0, 0}, moved = 0;
  for (int h = 1; h < 4; ++h)
    for (int i = 0; i < n[h]; ++i) {
      int j = (int)lround(s[h][i].t / 5e-5) - 1; /* the k = 1 sample at that time */
      if (j < 0 || j >= n[0] || (j + 1) % 4 != 0) continue;
      double dx = s[h][i].x - s[0][j].x, dz = s[h][i].z - s[0][j].z;
      e[h] = fmax(e[h], sqrt(dx * dx + dz * dz));
      if (h == 1) moved = fmax(moved, fabs(s[0][j].x - s[0][0].x));
    }
  print_message("over 20 ms: the robot moved %.3g mm; from the path at dt: %.3g um at 2 dt, "
                "%.3g um at 4 dt (ratio %.3g, first order 3), %.3g um with the drive changed "
                "by 1e-7\n",
                1e3 * moved, 1e6 * e[1], 1e6 * e[2], e[2] / e[1], 1e6 * e[3]);
  assert_true(moved > 10 * e[1]);
  assert_true(e[2] / e[1] > 2.4 && e[2] / e[1] < 3.6);
  /* the chaos floor small beside the step's effect, so the ratio is the step's */
  assert_true(e[3] < 0.1 * e[1]);
  for (int h = 0; h < 4; ++h) free(s[h]);
}

int main(void) {
  snprintf(g_tmp, sizeof g_tmp, "%s/bw_dem_couple_XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  if (!mkdtemp(g_tmp)) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bed_carries_robot),
      cmocka_unit_test(test_prescribed_motion),
      cmocka_unit_test(test_coupling_step_converged),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  return rc;
}
