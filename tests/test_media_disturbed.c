/* tests/test_media_disturbed.c — the disturbed-soil map (OctoMap shim): swept
 * volume against the swept cylinder, .bt round trip, tracking, cached queries,
 * the column method against the original scan (same voxels on s_curve's path
 * and a turning run), and the kernel's disturbed_factor */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <unistd.h>

#include "test_media_shapes.h"

/* Voxels are marked when their centre lies in the swept body. Every wrongly
 * classified voxel is within half a voxel diagonal δ = (√3/2) h of the body's
 * surface, so the voxelised volume lies between the body shrunk and grown by δ:
 * π (R-δ)² (ℓ-2δ) <= V_vox <= π (R+δ)² (ℓ+2δ) for a cylinder of length ℓ. */
static void test_straight_sweep_volume(void **state) {
  (void)state;
  char err[256], path[128];
  const double R = 0.016, L = 0.1, D = 0.06;
  const double res[2] = {0.004, 0.002};
  double relerr[2];
  for (int ir = 0; ir < 2; ++ir) {
    const double h = res[ir];
    bw_disturbed *map;
    assert_int_equal(bw_disturbed_create(h, &map, err, sizeof err), BW_OK);
    bw_disturbed_body body = {R, L, NULL};
    bw_pose a, b;
    double pa[3] = {0.0013, -0.0021, -0.05}, pb[3];
    bw_pose_from_rpy(&a, pa, 0, 0.2, 0.5); /* axis tilted and turned */
    for (int k = 0; k < 3; ++k) pb[k] = pa[k] + D * a.rot[3 * k];
    bw_pose_from_rpy(&b, pb, 0, 0.2, 0.5);
    long n;
    assert_int_equal(bw_disturbed_sweep(map, &body, &a, &b, &n, err, sizeof err), BW_OK);
    double v = bw_disturbed_volume(map), len = L + D, dl = sqrt(3.0) / 2 * h;
    double vex = BW_PI * R * R * len;
    double lo = BW_PI * (R - dl) * (R - dl) * (len - 2 * dl);
    double hi = BW_PI * (R + dl) * (R + dl) * (len + 2 * dl);
    relerr[ir] = fabs(v - vex) / vex;
    printf("  h = %.0f mm: %ld voxels, V = %.4e m^3 vs swept cylinder %.4e (%.2f %%), bound [%.4e, %.4e]\n",
           h * 1e3, n, v, vex, 100 * (v - vex) / vex, lo, hi);
    assert_true(v >= lo && v <= hi);
    assert_true(fabs(v - n * h * h * h) < 1e-9 * v); /* every new voxel counted once */
    /* queries: on the axis inside, beyond the end outside */
    double in[3], out[3], mid[3] = {(L + D) / 2, 0, 0}, past[3] = {L + D + 0.01, 0, 0};
    pose_apply(&a, mid, in);
    pose_apply(&a, past, out);
    assert_int_equal(bw_disturbed_query(map, in), 1);
    assert_int_equal(bw_disturbed_query(map, in), 1); /* from the cache */
    assert_int_equal(bw_disturbed_query(map, out), 0);
    /* .bt round trip keeps the volume */
    snprintf(path, sizeof path, "test_media_disturbed_%ld.bt", (long)getpid());
    assert_int_equal(bw_disturbed_write(map, path, err, sizeof err), BW_OK);
    assert_true(bw_disturbed_volume(map) == v); /* writing does not change the map */
    bw_disturbed *back;
    assert_int_equal(bw_disturbed_read(path, &back, err, sizeof err), BW_OK);
    assert_true(fabs(bw_disturbed_resolution(back) - h) < 1e-12);
    assert_true(fabs(bw_disturbed_volume(back) - v) < 1e-9 * v);
    assert_int_equal(bw_disturbed_query(back, in), 1);
    assert_int_equal(bw_disturbed_query(back, out), 0);
    unlink(path);
    bw_disturbed_free(back);
    bw_disturbed_free(map);
  }
  /* the error shrinks with the voxel */
  assert_true(relerr[1] < relerr[0] || relerr[1] < 0.01);
}

/* tracking marks only once the body has moved by a voxel, and the tracked
 * path gives the same map as one sweep */
static void test_tracking(void **state) {
  (void)state;
  char err[256];
  const double h = 0.002;
  bw_disturbed *map, *ref;
  assert_int_equal(bw_disturbed_create(h, &map, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_create(h, &ref, err, sizeof err), BW_OK);
  bw_disturbed_body body = {0.008, 0.05, NULL};
  double p0[3] = {0, 0, -0.04};
  bw_pose a;
  bw_pose_from_rpy(&a, p0, 0, 0, 0);
  long n;
  assert_int_equal(bw_disturbed_track(map, &body, &a, &n, err, sizeof err), BW_OK);
  assert_true(n > 0);
  double v0 = bw_disturbed_volume(map);
  bw_pose p = a;
  p.pos_m[0] += 0.4 * h; /* less than a voxel: nothing happens */
  assert_int_equal(bw_disturbed_track(map, &body, &p, &n, err, sizeof err), BW_OK);
  assert_int_equal(n, 0);
  long total = 0;
  for (int i = 1; i <= 40; ++i) { /* 0.5 mm steps to 20 mm */
    p.pos_m[0] = 0.0005 * i;
    assert_int_equal(bw_disturbed_track(map, &body, &p, &n, err, sizeof err), BW_OK);
    total += n;
  }
  /* the last < 1 voxel of motion is not marked yet; a last step of 10 mm is */
  p.pos_m[0] = 0.03;
  assert_int_equal(bw_disturbed_track(map, &body, &p, &n, err, sizeof err), BW_OK);
  assert_true(n > 0);
  total += n;
  assert_true(total > 0 && bw_disturbed_volume(map) > v0);
  /* axial translation: the union of sampled bodies is the swept cylinder
   * whatever the sampling, so tracking equals one sweep voxel for voxel */
  assert_int_equal(bw_disturbed_sweep(ref, &body, &a, &p, &n, err, sizeof err), BW_OK);
  printf("  tracked %.4e m^3, one sweep %.4e m^3\n", bw_disturbed_volume(map),
         bw_disturbed_volume(ref));
  assert_true(fabs(bw_disturbed_volume(map) - bw_disturbed_volume(ref)) < 1e-12);
  bw_disturbed_free(map);
  bw_disturbed_free(ref);
}

/* a convex mesh sweeps the same voxels as the cylinder it approximates, up to
 * the polygon's missing sliver */
static void test_mesh_sweep(void **state) {
  (void)state;
  char err[256];
  shape s = shape_cylinder(0.01, 0.06, 64, 0);
  for (int i = 0; i < s.nv; ++i) s.v[3 * i] += 0.03; /* x from 0 to 0.06 */
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  bw_disturbed *m1, *m2;
  assert_int_equal(bw_disturbed_create(0.002, &m1, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_create(0.002, &m2, err, sizeof err), BW_OK);
  bw_disturbed_body cyl = {0.01, 0.06, NULL}, hull = {0, 0, &mesh};
  double pa[3] = {0, 0, -0.05}, pb[3] = {0.02, 0.01, -0.05};
  bw_pose a, b;
  bw_pose_from_rpy(&a, pa, 0, 0, 0);
  bw_pose_from_rpy(&b, pb, 0, 0, 0.3);
  assert_int_equal(bw_disturbed_sweep(m1, &cyl, &a, &b, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_sweep(m2, &hull, &a, &b, NULL, err, sizeof err), BW_OK);
  double v1 = bw_disturbed_volume(m1), v2 = bw_disturbed_volume(m2);
  printf("  cylinder %.4e m^3, 64-gon mesh %.4e m^3\n", v1, v2);
  assert_true(v2 <= v1 && v2 > 0.97 * v1);
  bw_disturbed_free(m1);
  bw_disturbed_free(m2);
  bw_mesh_free(&mesh);
}

/* inside disturbed soil the kernel scales the stress by disturbed_factor; with
 * the default factor 1 the map is not consulted */
static void test_disturbed_factor(void **state) {
  (void)state;
  char err[256];
  bw_disturbed *map;
  assert_int_equal(bw_disturbed_create(0.002, &map, err, sizeof err), BW_OK);
  /* disturb a slab that holds the whole small cube */
  bw_disturbed_body big = {0.05, 0.2, NULL};
  double pa[3] = {-0.1, 0, -0.1};
  bw_pose a;
  bw_pose_from_rpy(&a, pa, 0, 0, 0);
  assert_int_equal(bw_disturbed_sweep(map, &big, &a, &a, NULL, err, sizeof err), BW_OK);
  shape s = shape_box(0.01, 0.01, 0.01);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  bw_medium_work w;
  assert_int_equal(bw_medium_work_init(&w, &mesh, err, sizeof err), BW_OK);
  bw_medium_def d = bw_medium_default();
  bw_medium m1, m2;
  assert_int_equal(bw_medium_init(&m1, &d, err, sizeof err), BW_OK);
  d.disturbed_factor = 0.4;
  assert_int_equal(bw_medium_init(&m2, &d, err, sizeof err), BW_OK);
  double pos[3] = {0, 0, -0.1}, far[3] = {0.5, 0.5, -0.1};
  bw_pose p, q;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  bw_pose_from_rpy(&q, far, 0, 0, 0);
  bw_medium_result r1, r2, r3;
  assert_int_equal(bw_medium_eval(&m1, &mesh, &w, &p, NULL, pos, map, 0, NULL, &r1, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_eval(&m2, &mesh, &w, &p, NULL, pos, map, 0, NULL, &r2, err, sizeof err), BW_OK);
  assert_true(fabs(r2.force_n[2] - 0.4 * r1.force_n[2]) < 1e-12 * r1.force_n[2]);
  assert_true(fabs(r2.friction_bound_n - 0.4 * r1.friction_bound_n) < 1e-12 * r1.friction_bound_n);
  /* outside the disturbed region: untouched */
  assert_int_equal(bw_medium_eval(&m2, &mesh, &w, &q, NULL, far, map, 0, NULL, &r3, err, sizeof err), BW_OK);
  assert_true(fabs(r3.force_n[2] - r1.force_n[2]) < 1e-12 * r1.force_n[2]);
  bw_medium_work_free(&w);
  bw_mesh_free(&mesh);
  bw_disturbed_free(map);
}

/* Both marking methods over one pose sequence: the column method (default)
 * must mark exactly the voxels of the original scan, and report the same
 * counts. path(i, n, body, &pose) gives pose i of n. */
typedef void (*path_fn)(int i, int n, bw_pose *p);

static void compare_methods(const char *what, const bw_disturbed_body *body, double h,
                            path_fn path, int n) {
  char err[256];
  bw_disturbed *col, *scan;
  assert_int_equal(bw_disturbed_create(h, &col, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_create(h, &scan, err, sizeof err), BW_OK);
  bw_disturbed_set_method(scan, BW_DISTURBED_SCAN);
  long ncol = 0, nscan = 0, events = 0;
  for (int i = 0; i <= n; ++i) {
    bw_pose p;
    path(i, n, &p);
    long a, b;
    assert_int_equal(bw_disturbed_track(col, body, &p, &a, err, sizeof err), BW_OK);
    assert_int_equal(bw_disturbed_track(scan, body, &p, &b, err, sizeof err), BW_OK);
    assert_int_equal(a, b); /* the same new voxels at every event */
    ncol += a;
    nscan += b;
    events += a > 0;
  }
  long only_col = -1, only_scan = -1;
  assert_int_equal(bw_disturbed_compare(col, scan, &only_col, &only_scan, err, sizeof err), BW_OK);
  double vc = bw_disturbed_volume(col), vs = bw_disturbed_volume(scan);
  printf("  %s: %ld events, %ld voxels (%.4e m^3); only in columns %ld, only in scan %ld\n", what,
         events, ncol, vc, only_col, only_scan);
  assert_true(events > 10);
  assert_int_equal(only_col, 0);
  assert_int_equal(only_scan, 0);
  assert_true(vc == vs);
  assert_true(fabs(vc - ncol * h * h * h) < 1e-9 * vc);
  /* a changed map is told apart: one more sweep in one of them */
  bw_pose p, q;
  path(n, n, &p);
  q = p;
  q.pos_m[2] -= 0.01;
  assert_int_equal(bw_disturbed_sweep(col, body, &p, &q, &ncol, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_compare(col, scan, &only_col, &only_scan, err, sizeof err), BW_OK);
  assert_int_equal(only_col, ncol);
  assert_int_equal(only_scan, 0);
  bw_disturbed_free(col);
  bw_disturbed_free(scan);
}

/* the s_curve scenario's path: 0.3 m in 20 s over two arcs of radius 0.62 m
 * turning opposite ways (the robot's measured path), the shell advancing in
 * 5 Hz strokes that slide back by up to 1 mm each cycle (stick-slip); here
 * the 6 s about the inflection */
static void scurve_path(int i, int n, bw_pose *p) {
  const double T = 20.0, t = 7.0 + 6.0 * i / n, R = 0.62, vbar = 0.3 / T;
  double s = vbar * t + 0.001 * sin(2 * BW_PI * 5 * t), sh = 0.15;
  double x, y, yaw;
  if (s <= sh) { /* left turn about (0, R) */
    yaw = s / R;
    x = R * sin(yaw);
    y = R * (1 - cos(yaw));
  } else { /* right turn, continuing smoothly */
    double y0 = sh / R, xc = R * sin(y0) + R * sin(y0), yc = R * (1 - cos(y0)) - R * cos(y0);
    yaw = y0 - (s - sh) / R;
    x = xc - R * sin(yaw);
    y = yc + R * cos(yaw);
  }
  double pos[3] = {x, y, -0.045};
  bw_pose_from_rpy(p, pos, 0, 0, yaw);
}

/* a tight turn while diving and rolling: radius 0.12 m, 0.3 rad of yaw,
 * pitch down to 0.2 rad, the shell rolling by 0.6 rad */
static void turn_path(int i, int n, bw_pose *p) {
  const double u = (double)i / n, R = 0.12, yaw = 0.3 * u, pitch = 0.2 * u;
  double pos[3] = {R * sin(yaw) + 0.0007, R * (1 - cos(yaw)) - 0.0013, -0.06 - 0.02 * u};
  bw_pose_from_rpy(p, pos, 0.6 * u, pitch, yaw);
}

/* diving at 45 degrees, the pitch nodding about it: the longest side of the
 * body's box, along which the columns run, flips between x and z again and
 * again between sub-poses (the previous sub-pose's runs are then found along
 * the new axis) */
static void axis_switch_path(int i, int n, bw_pose *p) {
  const double u = (double)i / n, pitch = -BW_PI / 4 + 0.04 * sin(2 * BW_PI * 6 * u);
  double pos[3] = {0.03 * u + 0.0007, 0.0004 * sin(2 * BW_PI * 9 * u) - 0.0013, -0.08 - 0.03 * u};
  bw_pose_from_rpy(p, pos, 0.3 * u, pitch, 0.02 * u);
}

/* backing into the map's key range (±65.536 m at 2 mm) along x: the first
 * sub-poses' boxes lie partly outside it and mark nothing, and the first
 * sub-pose inside takes its predecessor's runs from a box outside it */
static void range_edge_path(int i, int n, bw_pose *p) {
  double pos[3] = {65.40 - 0.15 * i / n, 0.0013, -0.05};
  bw_pose_from_rpy(p, pos, 0.1, 0.05, 0.02);
}

static void test_methods_agree(void **state) {
  (void)state;
  bw_disturbed_body shell = {0.016, 0.2, NULL};
  compare_methods("s_curve, 2 mm", &shell, 0.002, scurve_path, 2400);
  compare_methods("turning run, 2 mm", &shell, 0.002, turn_path, 1000);
  compare_methods("column axis switching, 2 mm", &shell, 0.002, axis_switch_path, 300);
  compare_methods("into the key range, 2 mm", &shell, 0.002, range_edge_path, 150);
  /* a convex mesh (a 12-sided prism) on the turning run, 4 mm */
  shape s = shape_cylinder(0.016, 0.1, 12, 0);
  for (int i = 0; i < s.nv; ++i) s.v[3 * i] += 0.05;
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  bw_disturbed_body hull = {0, 0, &mesh};
  compare_methods("turning run, 12-gon mesh, 4 mm", &hull, 0.004, turn_path, 200);
  bw_mesh_free(&mesh);
}

/* sweeping on into a map read back from a .bt file marks the same voxels as
 * the map it was written from */
static void test_sweep_after_read(void **state) {
  (void)state;
  char err[256], path[128];
  bw_disturbed_body shell = {0.016, 0.2, NULL};
  bw_disturbed *m, *back;
  assert_int_equal(bw_disturbed_create(0.002, &m, err, sizeof err), BW_OK);
  bw_pose a, b, c;
  turn_path(0, 4, &a);
  turn_path(1, 4, &b);
  turn_path(2, 4, &c);
  assert_int_equal(bw_disturbed_sweep(m, &shell, &a, &b, NULL, err, sizeof err), BW_OK);
  snprintf(path, sizeof path, "test_media_disturbed_read_%ld.bt", (long)getpid());
  assert_int_equal(bw_disturbed_write(m, path, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_read(path, &back, err, sizeof err), BW_OK);
  unlink(path);
  long n1, n2, only1, only2;
  assert_int_equal(bw_disturbed_sweep(m, &shell, &b, &c, &n1, err, sizeof err), BW_OK);
  assert_int_equal(bw_disturbed_sweep(back, &shell, &b, &c, &n2, err, sizeof err), BW_OK);
  assert_true(n1 > 0);
  assert_int_equal(n1, n2);
  assert_int_equal(bw_disturbed_compare(m, back, &only1, &only2, err, sizeof err), BW_OK);
  assert_int_equal(only1, 0);
  assert_int_equal(only2, 0);
  bw_disturbed_free(m);
  bw_disturbed_free(back);
}

static void test_errors(void **state) {
  (void)state;
  char err[256];
  bw_disturbed *map;
  assert_int_equal(bw_disturbed_create(0, &map, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "resolution"));
  assert_int_equal(bw_disturbed_read("no_such_map.bt", &map, err, sizeof err), BW_EIO);
  assert_non_null(strstr(err, "no_such_map.bt"));
  assert_int_equal(bw_disturbed_create(0.002, &map, err, sizeof err), BW_OK);
  bw_disturbed_body bad = {-1, 0.1, NULL};
  bw_pose a;
  double p[3] = {0, 0, 0};
  bw_pose_from_rpy(&a, p, 0, 0, 0);
  assert_int_equal(bw_disturbed_sweep(map, &bad, &a, &a, NULL, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "radius"));
  bw_disturbed_free(map);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_straight_sweep_volume),
      cmocka_unit_test(test_tracking),
      cmocka_unit_test(test_mesh_sweep),
      cmocka_unit_test(test_disturbed_factor),
      cmocka_unit_test(test_methods_agree),
      cmocka_unit_test(test_sweep_after_read),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
