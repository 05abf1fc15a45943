/* tests/test_media_disturbed.c — the disturbed-soil map (OctoMap shim): swept
 * volume against the swept cylinder, .bt round trip, tracking, cached queries,
 * and the kernel's disturbed_factor */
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
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
