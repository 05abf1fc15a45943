/* tests/test_media_mesh.c — meshes from triangles, the watertightness and
 * orientation check, STL / OBJ import through Assimp */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "test_media_shapes.h"

static bw_status from_shape(const shape *s, bw_mesh *m, char *err, size_t n) {
  return bw_mesh_from_triangles(s->v, s->nv, s->t, s->nt, m, err, n);
}

static void test_box_properties(void **state) {
  (void)state;
  char err[256];
  shape s = shape_box(0.1, 0.2, 0.3);
  bw_mesh m;
  assert_int_equal(from_shape(&s, &m, err, sizeof err), BW_OK);
  assert_int_equal(bw_mesh_check_closed(&m, err, sizeof err), BW_OK);
  assert_true(fabs(m.volume_m3 - 0.2 * 0.4 * 0.6) < 1e-15);
  assert_true(fabs(m.area_m2 - 2 * (0.2 * 0.4 + 0.2 * 0.6 + 0.4 * 0.6)) < 1e-15);
  assert_int_equal(m.nfacet_pad % BW_MESH_BLOCK, 0);
  for (int i = m.nfacet; i < m.nfacet_pad; ++i) assert_true(m.area[i] == 0);
  /* normals are outward: n·centroid > 0 for a box about the origin */
  for (int i = 0; i < m.nfacet; ++i)
    assert_true(m.nx[i] * m.cx[i] + m.ny[i] * m.cy[i] + m.nz[i] * m.cz[i] > 0);
  bw_mesh_free(&m);
  /* a closed icosphere approaches the sphere's volume */
  shape b = shape_blob(1.0, 4, 0, 1);
  assert_int_equal(from_shape(&b, &m, err, sizeof err), BW_OK);
  assert_int_equal(bw_mesh_check_closed(&m, err, sizeof err), BW_OK);
  assert_true(fabs(m.volume_m3 - 4.0 / 3.0 * BW_PI) < 0.01 * 4.0 / 3.0 * BW_PI);
  for (int k = 0; k < 3; ++k) assert_true(fabs(m.centre_m[k]) < 1e-14);
  bw_mesh_free(&m);
  shape_free(&s);
  shape_free(&b);
}

static void expect_bad(shape *s, int check_closed, const char *what) {
  char err[256] = "";
  bw_mesh m;
  bw_status st = from_shape(s, &m, err, sizeof err);
  if (st == BW_OK && check_closed) {
    st = bw_mesh_check_closed(&m, err, sizeof err);
    bw_mesh_free(&m);
  }
  printf("  %s\n", err);
  assert_int_equal(st, BW_EMESH);
  assert_non_null(strstr(err, what));
}

static void test_bad_meshes(void **state) {
  (void)state;
  shape s = shape_box(0.1, 0.1, 0.1);
  s.nt -= 1; /* a missing triangle leaves open edges */
  expect_bad(&s, 1, "open edge");
  shape_free(&s);
  s = shape_box(0.1, 0.1, 0.1);
  int t = s.t[3 * 4 + 1]; /* one triangle wound the wrong way */
  s.t[3 * 4 + 1] = s.t[3 * 4 + 2];
  s.t[3 * 4 + 2] = t;
  expect_bad(&s, 1, "flipped normals");
  shape_free(&s);
  s = shape_box(0.1, 0.1, 0.1);
  for (int i = 0; i < s.nt; ++i) { /* inside out: consistent, but volume < 0 */
    t = s.t[3 * i + 1];
    s.t[3 * i + 1] = s.t[3 * i + 2];
    s.t[3 * i + 2] = t;
  }
  expect_bad(&s, 1, "flipped normals");
  shape_free(&s);
  s = shape_box(0.1, 0.1, 0.1);
  int v = shape_vert(&s, 0.1, 0.1, 0.1); /* a duplicate of vertex 7 */
  shape_tri(&s, 7, v, 7);
  expect_bad(&s, 0, "zero area");
  shape_free(&s);
  s = shape_box(0.1, 0.1, 0.1);
  s.v[5] = NAN;
  expect_bad(&s, 0, "non-finite");
  shape_free(&s);
  s = shape_box(0.1, 0.1, 0.1);
  s.t[0] = 99;
  expect_bad(&s, 0, "refers to vertex 99");
  shape_free(&s);
  /* two cubes sharing an edge: more than two facets on it */
  s = shape_box(0.1, 0.1, 0.1);
  shape o = shape_box(0.1, 0.1, 0.1);
  int base = s.nv;
  for (int i = 0; i < o.nv; ++i)
    shape_vert(&s, o.v[3 * i] + 0.2, o.v[3 * i + 1] + 0.2, o.v[3 * i + 2]);
  for (int i = 0; i < o.nt; ++i) {
    int a = o.t[3 * i] + base, b = o.t[3 * i + 1] + base, c = o.t[3 * i + 2] + base;
    /* weld the second cube's vertices 0 and 4 onto the first's 3 and 7 */
    a = a == base ? 3 : a == base + 4 ? 7 : a;
    b = b == base ? 3 : b == base + 4 ? 7 : b;
    c = c == base ? 3 : c == base + 4 ? 7 : c;
    shape_tri(&s, a, b, c);
  }
  expect_bad(&s, 1, "not manifold");
  shape_free(&s);
  shape_free(&o);
}

/* write a shape as ASCII STL (each facet with its own three corners) */
static void write_stl_ascii(const char *path, const shape *s) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp, "solid test\n");
  for (int i = 0; i < s->nt; ++i) {
    fprintf(fp, " facet normal 0 0 0\n  outer loop\n");
    for (int k = 0; k < 3; ++k) {
      const double *p = s->v + 3 * s->t[3 * i + k];
      fprintf(fp, "   vertex %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    }
    fprintf(fp, "  endloop\n endfacet\n");
  }
  fprintf(fp, "endsolid test\n");
  fclose(fp);
}

static void write_stl_binary(const char *path, const shape *s) {
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  char header[80] = "binary stl written by test_media_mesh";
  fwrite(header, 1, 80, fp);
  uint32_t n = (uint32_t)s->nt;
  fwrite(&n, 4, 1, fp);
  for (int i = 0; i < s->nt; ++i) {
    float rec[12] = {0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) rec[3 + 3 * k + j] = (float)s->v[3 * s->t[3 * i + k] + j];
    uint16_t attr = 0;
    fwrite(rec, 4, 12, fp);
    fwrite(&attr, 2, 1, fp);
  }
  fclose(fp);
}

static void test_import_stl(void **state) {
  (void)state;
  char err[512], path[128];
  shape s = shape_box(0.01, 0.02, 0.03);
  for (int bin = 0; bin < 2; ++bin) {
    snprintf(path, sizeof path, "test_media_mesh_%ld_%d.stl", (long)getpid(), bin);
    if (bin) write_stl_binary(path, &s);
    else
      write_stl_ascii(path, &s);
    bw_mesh m;
    bw_status st = bw_mesh_load(path, 1.0, &m, err, sizeof err);
    if (st) printf("  %s\n", err);
    assert_int_equal(st, BW_OK);
    assert_int_equal(m.nvert, 8); /* welded by position */
    assert_int_equal(m.nfacet, 12);
    /* Assimp keeps coordinates in single precision */
    assert_true(fabs(m.volume_m3 - 0.02 * 0.04 * 0.06) < 1e-6 * 0.02 * 0.04 * 0.06);
    bw_mesh_free(&m);
    /* millimetre files through the scale */
    assert_int_equal(bw_mesh_load(path, 1e-3, &m, err, sizeof err), BW_OK);
    assert_true(fabs(m.volume_m3 - 1e-9 * 0.02 * 0.04 * 0.06) < 1e-6 * 1e-9 * 0.02 * 0.04 * 0.06);
    bw_mesh_free(&m);
    unlink(path);
  }
  /* an STL missing a facet is rejected with the reason */
  s.nt -= 1;
  snprintf(path, sizeof path, "test_media_mesh_%ld_open.stl", (long)getpid());
  write_stl_ascii(path, &s);
  bw_mesh m;
  assert_int_equal(bw_mesh_load(path, 1.0, &m, err, sizeof err), BW_EMESH);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "open edge"));
  assert_non_null(strstr(err, path));
  unlink(path);
  /* a NaN coordinate in a binary STL */
  s.nt += 1;
  s.v[3 * 6 + 1] = NAN;
  snprintf(path, sizeof path, "test_media_mesh_%ld_nan.stl", (long)getpid());
  write_stl_binary(path, &s);
  assert_int_equal(bw_mesh_load(path, 1.0, &m, err, sizeof err), BW_EMESH);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "non-finite"));
  unlink(path);
  shape_free(&s);
}

/* An ASCII STL that Assimp refuses after it began the solid (a facet with two
 * vertices: tests/fuzz/corpus/mesh/leak_stl_two_vertices.stl, whose first
 * byte is the fuzz harness's format choice) is a status naming Assimp's
 * reason. Assimp leaks the solid's mesh and node on that path: the test runs
 * with tests/fuzz/lsan.supp, and fails at exit (LeakSanitizer) if that
 * suppression stops matching. */
static void test_assimp_refused_stl(void **state) {
  (void)state;
  const char *src = getenv("BW_SOURCE_DIR");
  char in[1024], path[128], err[1024];
  snprintf(in, sizeof in, "%s/tests/fuzz/corpus/mesh/leak_stl_two_vertices.stl", src ? src : ".");
  FILE *fp = fopen(in, "rb");
  assert_non_null(fp);
  char buf[4096];
  size_t n = fread(buf, 1, sizeof buf, fp);
  fclose(fp);
  assert_true(n > 1 && buf[0] == 'S');
  snprintf(path, sizeof path, "test_media_mesh_%ld_two.stl", (long)getpid());
  fp = fopen(path, "wb");
  assert_non_null(fp);
  assert_int_equal(fwrite(buf + 1, 1, n - 1, fp), n - 1);
  fclose(fp);
  bw_mesh m;
  memset(&m, 0, sizeof m);
  bw_status st = bw_mesh_load(path, 1.0, &m, err, sizeof err);
  unlink(path);
  assert_int_not_equal(st, BW_OK);
  assert_non_null(strstr(err, "STL: Invalid number of vertices"));
}

/* The leading test must not flip on the rounding of an STL's float32
 * vertices: a bevelled cylinder placed off-axis in its file (rotated and
 * moved, so its axial coordinates do not round alike), pushed along its axis
 * under rft, feels the same force from the STL as from the same shape in
 * double, to 1e-6 relative; also with a 1e-3 sideslip (half the shaft leads) */
static void test_float32_leading(void **state) {
  (void)state;
  char err[512], path[128];
  shape s = shape_cylinder(0.016, 0.2, 48, 0.5);
  const double yaw = 30 * BW_PI / 180, pitch = 11.5 * BW_PI / 180, off[3] = {0.3, -0.1, -0.2};
  const double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch);
  for (int i = 0; i < s.nv; ++i) {
    double *v = s.v + 3 * i, x = v[0], y = v[1], z = v[2];
    double x1 = cp * x - sp * z, z1 = sp * x + cp * z;
    v[0] = cy * x1 - sy * y + off[0];
    v[1] = sy * x1 + cy * y + off[1];
    v[2] = z1 + off[2];
  }
  const double e[3] = {cy * cp, sy * cp, sp}, side[3] = {-sy, cy, 0};
  snprintf(path, sizeof path, "test_media_mesh_%ld_f32.stl", (long)getpid());
  write_stl_binary(path, &s);
  bw_mesh m32, m64 = shape_mesh(&s);
  assert_int_equal(bw_mesh_load(path, 1.0, &m32, err, sizeof err), BW_OK);
  unlink(path);
  assert_int_equal(m32.nfacet, m64.nfacet);
  /* the rounding is there: shaft facets tangent to the axis in double have
   * |n.e| far above the exact-arithmetic threshold in float32 */
  double worst = 0;
  for (int i = 0; i < m32.nfacet; ++i) {
    double n64 = m64.nx[i] * e[0] + m64.ny[i] * e[1] + m64.nz[i] * e[2];
    double n32 = m32.nx[i] * e[0] + m32.ny[i] * e[1] + m32.nz[i] * e[2];
    if (fabs(n64) < 1e-12) worst = fmax(worst, fabs(n32));
  }
  print_message("float32 shaft facets: max |n.e| = %.3g\n", worst);
  assert_true(worst > 10 * BW_LEAD_TOL_MIN);
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.surface_z_m = 0.0;
  bw_medium med;
  assert_int_equal(bw_medium_init(&med, &d, err, sizeof err), BW_OK);
  bw_medium_work w32, w64;
  assert_int_equal(bw_medium_work_init(&w32, &m32, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_work_init(&w64, &m64, err, sizeof err), BW_OK);
  bw_pose pose;
  const double zero[3] = {0, 0, 0};
  bw_pose_from_rpy(&pose, zero, 0, 0, 0);
  for (int c = 0; c < 2; ++c) {
    bw_twist tw = {{0, 0, 0}, {0, 0, 0}};
    for (int k = 0; k < 3; ++k) tw.v_m_s[k] = e[k] + (c ? 1e-3 * side[k] : 0.0);
    bw_medium_result r32, r64;
    assert_int_equal(bw_medium_eval(&med, &m32, &w32, &pose, &tw, off, NULL, 0, NULL, &r32, err,
                                    sizeof err), BW_OK);
    assert_int_equal(bw_medium_eval(&med, &m64, &w64, &pose, &tw, off, NULL, 0, NULL, &r64, err,
                                    sizeof err), BW_OK);
    double df = 0, f = norm3(r64.force_n);
    for (int k = 0; k < 3; ++k) df += pow(r32.force_n[k] - r64.force_n[k], 2);
    double fa = r64.force_n[0] * e[0] + r64.force_n[1] * e[1] + r64.force_n[2] * e[2];
    print_message("%s: axial force %.6f N (double), |F32 - F64| / |F64| = %.2e\n",
                  c ? "sideslip 1e-3" : "pure axial", fa, sqrt(df) / f);
    assert_true(sqrt(df) < 1e-6 * f);
  }
  bw_medium_work_free(&w32);
  bw_medium_work_free(&w64);
  bw_mesh_free(&m32);
  bw_mesh_free(&m64);
  shape_free(&s);
}

static void test_import_obj(void **state) {
  (void)state;
  char err[512], path[128];
  snprintf(path, sizeof path, "test_media_mesh_%ld.obj", (long)getpid());
  /* a unit cube of quads in two groups (Assimp makes two meshes: welded here) */
  const char *cube =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "g bottom_and_sides\nf 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
      "g top\nf 5 6 7 8\n";
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(cube, fp);
  fclose(fp);
  bw_mesh m;
  bw_status st = bw_mesh_load(path, 0.5, &m, err, sizeof err);
  if (st) printf("  %s\n", err);
  assert_int_equal(st, BW_OK);
  assert_int_equal(m.nfacet, 12);
  assert_int_equal(m.nvert, 8);
  assert_true(fabs(m.volume_m3 - 0.125) < 1e-15);
  assert_true(fabs(m.centre_m[2] - 0.25) < 1e-15);
  bw_mesh_free(&m);
  /* the top written clockwise: flipped */
  fp = fopen(path, "w");
  fputs("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\nf 5 8 7 6\n",
        fp);
  fclose(fp);
  assert_int_equal(bw_mesh_load(path, 1.0, &m, err, sizeof err), BW_EMESH);
  printf("  %s\n", err);
  assert_non_null(strstr(err, "flipped normals"));
  /* a lone triangle is not a closed body */
  fp = fopen(path, "w");
  fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", fp);
  fclose(fp);
  st = bw_mesh_load(path, 1.0, &m, err, sizeof err);
  printf("  %s\n", err);
  assert_int_equal(st, BW_EMESH);
  assert_non_null(strstr(err, "open edge"));
  unlink(path);
  /* missing and unreadable files */
  assert_int_equal(bw_mesh_load("no_such_mesh_file.stl", 1.0, &m, err, sizeof err), BW_EIO);
  assert_non_null(strstr(err, "no_such_mesh_file.stl"));
  fp = fopen(path, "w");
  fputs("this is not a mesh\n", fp);
  fclose(fp);
  st = bw_mesh_load(path, 1.0, &m, err, sizeof err);
  printf("  %s\n", err);
  assert_int_equal(st, BW_EMESH);
  unlink(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_box_properties),
      cmocka_unit_test(test_bad_meshes),
      cmocka_unit_test(test_import_stl),
      cmocka_unit_test(test_import_obj),
      cmocka_unit_test(test_float32_leading),
      cmocka_unit_test(test_assimp_refused_stl),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
