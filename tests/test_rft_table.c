/* tests/test_rft_table.c — RFT coefficients from a plate table: Li's
 * coefficient set equals the published functions, the table's CSV round
 * trip, the least-squares fit recovering coefficients the table holds, the
 * law on fitted coefficients equal to the law on Li's, the law linear in the
 * coefficients, and the reader's errors */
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

/* Li's alpha sampled on a 15 deg grid over [-90, 90]^2 at two depths */
static void li_table(bw_rft_table *t, double scale) {
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  char err[256];
  for (int depth = 0; depth < 2; ++depth)
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) {
        double b = 15.0 * i * BW_DEG, g = 15.0 * j * BW_DEG;
        assert_int_equal(bw_rft_table_add(t, b, g, depth ? 0.05 : 0.025,
                                          scale * bw_rft_coeffs_alpha_x(&li, b, g),
                                          scale * bw_rft_coeffs_alpha_z(&li, b, g), 0.0, 0.0,
                                          err, sizeof err),
                         BW_OK);
      }
}

static void assert_coeffs_near(const bw_rft_coeffs *a, const bw_rft_coeffs *b, double tol) {
  const double x[9] = {a->a00, a->a10, a->b11, a->b01, a->bm11, a->c11, a->c01, a->cm11, a->d10};
  const double y[9] = {b->a00, b->a10, b->b11, b->b01, b->bm11, b->c11, b->c01, b->cm11, b->d10};
  for (int k = 0; k < 9; ++k)
    if (!(fabs(x[k] - y[k]) <= tol)) fail_msg("coefficient %d: %.17g vs %.17g", k, x[k], y[k]);
}

static void test_li_set_is_published(void **state) {
  (void)state;
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  /* the published check values */
  assert_true(fabs(bw_rft_coeffs_alpha_z(&li, 0, BW_PI / 2) - 1.00) < 1e-12);
  assert_true(fabs(bw_rft_coeffs_alpha_z(&li, 0, -BW_PI / 2) + 0.25) < 1e-12);
  assert_true(fabs(bw_rft_coeffs_alpha_x(&li, BW_PI / 2, 0) - 0.370) < 1e-12);
  assert_true(fabs(bw_rft_coeffs_alpha_x(&li, 0, 0) - BW_RFT_ALPHA_Y_LI) < 1e-15);
  for (int i = 0; i < 50; ++i) {
    double b = -1.5 + 0.06 * i, g = 1.4 - 0.057 * i;
    assert_true(bw_rft_coeffs_alpha_z(&li, b, g) == bw_rft_alpha_z(b, g));
    assert_true(bw_rft_coeffs_alpha_x(&li, b, g) == bw_rft_alpha_x(b, g));
  }
}

static void test_fit_recovers_li(void **state) {
  (void)state;
  bw_rft_table t = {0};
  li_table(&t, 1.0);
  bw_rft_coeffs c, li = bw_rft_coeffs_li2013();
  double rx, rz;
  char err[256];
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, &rx, &rz, err, sizeof err), BW_OK);
  assert_coeffs_near(&c, &li, 1e-13);
  assert_true(rx < 1e-14 && rz < 1e-14);
  /* weighted by a spread, the same */
  for (int i = 0; i < t.n; ++i) t.alpha_x_sd[i] = t.alpha_z_sd[i] = 0.01 + 0.001 * (i % 7);
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, &rx, &rz, err, sizeof err), BW_OK);
  assert_coeffs_near(&c, &li, 1e-13);
  bw_rft_table_free(&t);
}

/* noise on the table: the fit's residual is the noise's, the coefficients
 * within a few standard errors */
static void test_fit_noise(void **state) {
  (void)state;
  bw_rft_table t = {0};
  li_table(&t, 1.0);
  unsigned s = 7;
  double ss = 0.0;
  int nfit = 0;
  for (int i = 0; i < t.n; ++i) {
    s = s * 1103515245u + 12345u;
    double e = 0.02 * (((s >> 8) & 0xffff) / 65535.0 - 0.5);
    t.alpha_z[i] += e;
    if (fabs(sin(t.beta_rad[i] + t.gamma_rad[i])) < 1e-9) continue; /* edge-on: not fitted */
    ss += e * e;
    ++nfit;
  }
  bw_rft_coeffs c, li = bw_rft_coeffs_li2013();
  double rx, rz;
  char err[256];
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, &rx, &rz, err, sizeof err), BW_OK);
  const double noise = sqrt(ss / nfit); /* ~0.0058 */
  assert_true(rz < noise && rz > 0.95 * noise);
  assert_true(fabs(c.a00 - li.a00) < 3e-3 && fabs(c.b01 - li.b01) < 3e-3);
  assert_true(fabs(c.c01 - li.c01) < 1e-13); /* alpha_x untouched */
  /* a row's sd (its spread over travel) does not weight it: spreads from 0.001
   * to 0.05 leave the fit bit for bit as it was */
  for (int i = 0; i < t.n; ++i) t.alpha_x_sd[i] = t.alpha_z_sd[i] = 0.001 + 0.049 * (i % 5) / 4.0;
  bw_rft_coeffs w;
  assert_int_equal(bw_rft_coeffs_fit(&t, &w, NULL, NULL, err, sizeof err), BW_OK);
  assert_memory_equal(&w, &c, sizeof c);
  /* edge-on rows (the plate in its own plane: its edges' force) are not fitted:
   * wild values there change nothing */
  for (int i = 0; i < t.n; ++i)
    if (fabs(sin(t.beta_rad[i] + t.gamma_rad[i])) < 1e-9) t.alpha_z[i] = t.alpha_x[i] = 5.0;
  assert_int_equal(bw_rft_coeffs_fit(&t, &w, NULL, NULL, err, sizeof err), BW_OK);
  assert_memory_equal(&w, &c, sizeof c);
  bw_rft_table_free(&t);
}

static void test_fit_refuses(void **state) {
  (void)state;
  bw_rft_table t = {0};
  char err[256];
  bw_rft_coeffs c;
  for (int j = -6; j <= 6; ++j) /* one attack angle: cos 2b and 1 cannot be told apart */
    assert_int_equal(bw_rft_table_add(&t, 0.3, 15.0 * j * BW_DEG, 0.03, 0.1, 0.2, 0, 0, err,
                                      sizeof err),
                     BW_OK);
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, NULL, NULL, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "determine"));
  bw_rft_table_free(&t);
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, NULL, NULL, err, sizeof err), BW_EINPUT);
}

static void test_round_trip(void **state) {
  (void)state;
  char dir[] = "/tmp/test_rft_table_XXXXXX", path[256];
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/li.csv", dir);
  bw_rft_table t = {0}, u = {0};
  li_table(&t, 1.0);
  for (int i = 0; i < t.n; ++i) t.alpha_z_sd[i] = 1e-3 * i;
  char err[256];
  assert_int_equal(bw_rft_table_write(path, &t, "Li et al. 2013 sampled", err, sizeof err), BW_OK);
  assert_int_equal(bw_rft_table_read(path, &u, err, sizeof err), BW_OK);
  assert_int_equal(u.n, t.n);
  for (int i = 0; i < t.n; ++i) {
    /* degrees in the file: the angle comes back within rounding */
    assert_true(fabs(u.beta_rad[i] - t.beta_rad[i]) < 1e-15);
    assert_true(fabs(u.gamma_rad[i] - t.gamma_rad[i]) < 1e-15);
    assert_true(u.depth_m[i] == t.depth_m[i] && u.alpha_x[i] == t.alpha_x[i] &&
                u.alpha_z[i] == t.alpha_z[i] && u.alpha_z_sd[i] == t.alpha_z_sd[i]);
  }
  bw_rft_table_free(&u);
  /* the reader's errors name the file, the line and the column */
  FILE *fp = fopen(path, "w");
  fprintf(fp, "# x\nbeta_deg,gamma_deg,depth_m,alpha_x_n_cm3,alpha_z_n_cm3,alpha_x_sd_n_cm3,"
              "alpha_z_sd_n_cm3\n0,0,0.03,0.1,0.2,0,0\n10,x,0.03,0.1,0.2,0,0\n");
  fclose(fp);
  assert_int_equal(bw_rft_table_read(path, &u, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "li.csv:4: gamma_deg"));
  fp = fopen(path, "w");
  fprintf(fp, "beta_deg,gamma_deg,depth_m,alpha_x_n_cm3,alpha_z_n_cm3,alpha_x_sd_n_cm3,"
              "alpha_z_sd_n_cm3\n100,0,0.03,0.1,0.2,0,0\n");
  fclose(fp);
  assert_int_equal(bw_rft_table_read(path, &u, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "li.csv:2: beta_deg: must be within [-90, 90]"));
  fp = fopen(path, "w");
  fprintf(fp, "b,g\n");
  fclose(fp);
  assert_int_equal(bw_rft_table_read(path, &u, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "li.csv:1: expected the header row"));
  unlink(path);
  assert_int_equal(bw_rft_table_read(path, &u, err, sizeof err), BW_EIO);
  rmdir(dir);
  bw_rft_table_free(&t);
}

/* the force of a bevelled cylinder moving at an angle, under coefficients c */
static bw_medium_result bevel_force(const bw_rft_coeffs *c) {
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.rft_coeffs = *c;
  bw_medium m;
  char err[256];
  assert_int_equal(bw_medium_init(&m, &d, err, sizeof err), BW_OK);
  shape s = shape_cylinder(0.016, 0.1, 24, 0.6);
  bw_mesh mesh = shape_mesh(&s);
  bw_pose p;
  const double pos[3] = {0, 0, -0.05};
  bw_pose_from_rpy(&p, pos, 0.3, 0.2, 0.1);
  bw_twist tw = {{0.02, 0.005, -0.004}, {0.01, -0.02, 0.03}};
  bw_medium_work w;
  bw_medium_result r;
  assert_int_equal(bw_medium_work_init(&w, &mesh, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_eval(&m, &mesh, &w, &p, &tw, pos, NULL, 0, NULL, &r, err, sizeof err),
                   BW_OK);
  bw_medium_work_free(&w);
  bw_mesh_free(&mesh);
  shape_free(&s);
  return r;
}

static void test_law_on_fitted_coefficients(void **state) {
  (void)state;
  bw_rft_table t = {0};
  li_table(&t, 1.0);
  bw_rft_coeffs c, li = bw_rft_coeffs_li2013();
  char err[256];
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, NULL, NULL, err, sizeof err), BW_OK);
  bw_medium_result a = bevel_force(&li), b = bevel_force(&c);
  assert_true(norm3(a.force_n) > 0.1);
  for (int i = 0; i < 3; ++i) {
    assert_true(fabs(a.force_n[i] - b.force_n[i]) < 1e-12 * norm3(a.force_n));
    assert_true(fabs(a.moment_nm[i] - b.moment_nm[i]) < 1e-12 * norm3(a.moment_nm));
  }
  /* the law is linear in alpha_x, alpha_z: a medium of twice Li's stresses
   * (alpha_y scaled with them) gives twice the force */
  bw_rft_table_free(&t);
  li_table(&t, 2.0);
  assert_int_equal(bw_rft_coeffs_fit(&t, &c, NULL, NULL, err, sizeof err), BW_OK);
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.rft_alpha_y = 0.0; /* the tangential term apart: only alpha_x, alpha_z scale */
  d.rft_coeffs = li;
  bw_medium m1, m2;
  assert_int_equal(bw_medium_init(&m1, &d, err, sizeof err), BW_OK);
  d.rft_coeffs = c;
  assert_int_equal(bw_medium_init(&m2, &d, err, sizeof err), BW_OK);
  shape s = shape_box(0.02, 0.01, 0.005);
  bw_mesh mesh = shape_mesh(&s);
  bw_pose p;
  const double pos[3] = {0, 0, -0.04};
  bw_pose_from_rpy(&p, pos, 0.2, -0.4, 0.7);
  bw_twist tw = {{0.01, -0.01, -0.02}, {0, 0, 0}};
  bw_medium_work w;
  bw_medium_result r1, r2;
  assert_int_equal(bw_medium_work_init(&w, &mesh, err, sizeof err), BW_OK);
  assert_int_equal(bw_medium_eval(&m1, &mesh, &w, &p, &tw, pos, NULL, 0, NULL, &r1, err, sizeof err),
                   BW_OK);
  assert_int_equal(bw_medium_eval(&m2, &mesh, &w, &p, &tw, pos, NULL, 0, NULL, &r2, err, sizeof err),
                   BW_OK);
  assert_true(norm3(r1.force_n) > 0.01);
  for (int i = 0; i < 3; ++i) assert_true(fabs(r2.force_n[i] - 2.0 * r1.force_n[i]) < 1e-12);
  bw_medium_work_free(&w);
  bw_mesh_free(&mesh);
  shape_free(&s);
  bw_rft_table_free(&t);
  /* a non-finite coefficient is refused naming it */
  d.rft_coeffs.b01 = NAN;
  assert_int_equal(bw_medium_init(&m2, &d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.rft_coefficients: b01"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_li_set_is_published), cmocka_unit_test(test_fit_recovers_li),
      cmocka_unit_test(test_fit_noise),           cmocka_unit_test(test_fit_refuses),
      cmocka_unit_test(test_round_trip),          cmocka_unit_test(test_law_on_fitted_coefficients),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
