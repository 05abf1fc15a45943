/* tests/test_scenario.c — scenario loading: defaults, values, every kind of
 * bad input with its file:line: section.key = value: reason message */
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

#include "scenario.h"
#include "spec_defs.h"

static char path[256];

static void write_text(const char *text, size_t len) {
  snprintf(path, sizeof path, "test_scenario_%ld.ini", (long)getpid());
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  fwrite(text, 1, len, fp);
  fclose(fp);
}

/* load text as a scenario; returns the status, err receives the message */
static bw_status load(const char *text, bw_spec *s, char *err, size_t errlen) {
  write_text(text, strlen(text));
  bw_spec_default(s);
  bw_status st = bw_scenario_load(path, s, err, errlen);
  unlink(path);
  return st;
}

/* the message names file:line, the key, the value and contains why */
static void expect_error(const char *text, int line, const char *key, const char *why) {
  bw_spec s;
  char err[2048], at[300];
  assert_int_equal(load(text, &s, err, sizeof err), BW_EINPUT);
  snprintf(at, sizeof at, "%s:%d: ", path, line);
  if (line > 0 && strncmp(err, at, strlen(at)) != 0) fail_msg("expected '%s' in '%s'", at, err);
  if (key && !strstr(err, key)) fail_msg("expected '%s' in '%s'", key, err);
  if (why && !strstr(err, why)) fail_msg("expected '%s' in '%s'", why, err);
  assert_null(strchr(err, '\n'));
}

static void test_defaults_are_table_ii(void **state) {
  (void)state;
  bw_spec s;
  bw_spec_default(&s);
  assert_true(s.robot.shell_mass_kg == 0.164);
  assert_true(s.robot.inner_mass_kg == 0.3);
  assert_true(s.robot.spring_n_m == 244.0);
  assert_true(s.robot.impact_spring_n_m == 2500.0);
  assert_true(s.robot.inner_friction == 0.05);
  assert_true(s.medium.friction == 0.2);
  assert_true(s.medium.density_kg_m3 == 1510.0);
  assert_true(s.medium.gamma == 0.5);
  assert_true(s.actuator.solenoid_coeff_n_m == 200.0);
  assert_true(s.steering.phi0_deg == 22.0);
  assert_true(s.robot.constraint_length_m == 0.2);
  assert_int_equal(s.robot.stop_side, BW_STOP_REAR);
  assert_int_equal(s.actuator.saturate, 1);
  assert_true(isnan(s.reduced.drag_fwd_n));
  char err[256];
  assert_int_equal(bw_spec_validate(&s, err, sizeof err), BW_OK);
}

static void test_every_default_parses(void **state) {
  (void)state;
  int n;
  const bw_key *k = bw_keys(&n);
  assert_true(n > 30);
  for (int i = 0; i < n; ++i) {
    bw_spec s;
    char err[512];
    bw_spec_default(&s);
    if (k[i].def[0]) assert_int_equal(bw_spec_set_key(&s, i, k[i].def, "t.ini", 1, err, sizeof err), BW_OK);
    assert_int_equal(bw_key_find(k[i].section, k[i].name), i);
    assert_non_null(k[i].doc);
    assert_true(strlen(k[i].doc) > 5);
  }
}

static void test_values_and_units(void **state) {
  (void)state;
  bw_spec s;
  char err[512];
  assert_int_equal(load("; comment\n[actuator]\nfreq_hz = 5.56\nsaturate = false\n"
                        "[robot]\nstop_side = front\n[steering]\nschedule = 0:0,\n   30:180\n",
                        &s, err, sizeof err),
                   BW_OK);
  assert_true(s.actuator.freq_hz == 5.56);
  assert_int_equal(s.actuator.saturate, 0);
  assert_int_equal(s.robot.stop_side, BW_STOP_FRONT);
  assert_string_equal(s.steering.schedule, "0:0, 30:180");
  int key = bw_key_find("actuator", "freq_hz");
  assert_int_equal(s.origin[key].line, 3);
  assert_int_equal(s.set[key], 1);
  assert_int_equal(s.set[bw_key_find("actuator", "fmax_n")], 0);
  /* --set overrides a file value */
  assert_int_equal(bw_scenario_set(&s, "actuator.freq_hz=7", err, sizeof err), BW_OK);
  assert_true(s.actuator.freq_hz == 7.0);
  assert_int_equal(s.origin[key].file, -1);
}

static void test_bad_values(void **state) {
  (void)state;
  expect_error("[robot]\nradius_m = -0.01\n", 2, "robot.radius_m = -0.01", "must be > 0");
  expect_error("[robot]\nshell_mass_kg = -1\n", 2, "robot.shell_mass_kg = -1", "must be > 0");
  expect_error("[robot]\ninner_mass_kg = 0\n", 2, "robot.inner_mass_kg = 0", "must be > 0");
  expect_error("[actuator]\nfreq_hz = fast\n", 2, "actuator.freq_hz = fast", "expected a real number");
  expect_error("[actuator]\nfreq_hz = 10 Hz\n", 2, "actuator.freq_hz = 10 Hz", "expected a real number");
  expect_error("[actuator]\nfreq_hz = nan\n", 2, "actuator.freq_hz = nan", "finite");
  expect_error("[actuator]\nfmax_n = inf\n", 2, "actuator.fmax_n = inf", "finite");
  expect_error("[actuator]\nfmax_n = 1e999\n", 2, "actuator.fmax_n = 1e999", "expected a real number");
  expect_error("[actuator]\nduty = 1.5\n", 2, "actuator.duty = 1.5", "must be in (0, 1)");
  expect_error("[actuator]\nsaturate = maybe\n", 2, "actuator.saturate = maybe", "expected true or false");
  expect_error("[sim]\ncycles = 2.5\n", 2, "sim.cycles = 2.5", "expected an integer");
  expect_error("[robot]\nstop_side = middle\n", 2, "robot.stop_side = middle", "expected one of inequality|heaviside|rear=inequality|front=heaviside");
  expect_error("[actuator]\nfreq_hz =\n", 2, "actuator.freq_hz", "expected a real number");
}

static void test_unknown_keys_suggest(void **state) {
  (void)state;
  expect_error("[robot]\nradius = 0.02\n", 2, "robot.radius = 0.02", "did you mean robot.radius_m?");
  expect_error("[robto]\nradius_m = 0.02\n", 2, "unknown section [robto]", "did you mean robot.radius_m?");
  expect_error("[actuator]\nradius_m = 0.02\n", 2, "actuator.radius_m", "did you mean robot.radius_m?");
  expect_error("freq_hz = 3\n", 1, "freq_hz = 3", "outside any [section]");
}

static void test_file_level_errors(void **state) {
  (void)state;
  bw_spec s;
  char err[2048];
  /* missing file */
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_load("no-such-file.ini", &s, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "no-such-file.ini: cannot open"));
  /* empty file */
  expect_error("", 0, NULL, "empty scenario");
  expect_error("; only a comment\n\n", 0, NULL, "empty scenario");
  /* duplicated key */
  expect_error("[actuator]\nfreq_hz = 5\nfmax_n = 2\nfreq_hz = 6\n", 4, "actuator.freq_hz = 6",
               "duplicated key (first set at line 2)");
  /* syntax error */
  expect_error("[actuator]\nthis line has no equals sign\n", 2, NULL, "syntax error");
  /* binary data */
  static const char bin[] = "[sim]\ncycles = 3\n\x7f\x45\x4c\x46\x02\x01\x00\x00junk";
  write_text(bin, sizeof bin - 1);
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_load(path, &s, err, sizeof err), BW_EINPUT);
  unlink(path);
  assert_non_null(strstr(err, ":3: binary data"));
  /* a 1 MB line is reported once, not split into fragments */
  size_t n = 1 << 20;
  char *big = malloc(n + 32);
  assert_non_null(big);
  strcpy(big, "[steering]\nschedule = ");
  size_t l = strlen(big);
  memset(big + l, '1', n);
  big[l + n] = '\n';
  big[l + n + 1] = '\0';
  char want[64];
  snprintf(want, sizeof want, "line is %zu bytes long", strlen(big) - strlen("[steering]\n"));
  write_text(big, strlen(big));
  free(big);
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_load(path, &s, err, sizeof err), BW_EINPUT);
  unlink(path);
  if (!strstr(err, want) || !strstr(err, ":2: ")) fail_msg("expected '%s' at line 2 in '%s'", want, err);
  /* continuation of a numeric key is an error */
  expect_error("[actuator]\nfreq_hz = 5\n  6\n", 3, "actuator.freq_hz", "not a string");
}

static void test_set_errors(void **state) {
  (void)state;
  bw_spec s;
  char err[512];
  bw_spec_default(&s);
  assert_int_equal(bw_scenario_set(&s, "actuator.freq_hz", err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "--set actuator.freq_hz: expected section.key=value"));
  assert_int_equal(bw_scenario_set(&s, "freq_hz=3", err, sizeof err), BW_EINPUT);
  assert_int_equal(bw_scenario_set(&s, "actuator.freq=3", err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "did you mean actuator.freq_hz?"));
  assert_int_equal(bw_scenario_set(&s, "actuator.freq_hz=-3", err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "--set: actuator.freq_hz = -3: must be > 0"));
}

static void test_cross_key_validation(void **state) {
  (void)state;
  bw_spec s;
  char err[512];
  assert_int_equal(load("[sim]\ncycles = 10\nskip_cycles = 10\n", &s, err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_validate(&s, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, ":3: sim.skip_cycles = 10: must be less than sim.cycles"));
}

static void test_name_and_roundtrip(void **state) {
  (void)state;
  bw_spec s, t;
  char err[512], name[64];
  assert_int_equal(load("[actuator]\nfreq_hz = 5.56\n[steering]\nschedule = 0:0, 30:180\n", &s, err,
                        sizeof err),
                   BW_OK);
  bw_spec_name(&s, name, sizeof name);
  char want[64];
  snprintf(want, sizeof want, "test_scenario_%ld", (long)getpid());
  assert_string_equal(name, want);
  /* the resolved INI loads back to the same values */
  snprintf(path, sizeof path, "test_scenario_rt_%ld.ini", (long)getpid());
  FILE *fp = fopen(path, "w");
  bw_spec_write_ini(&s, fp);
  fclose(fp);
  bw_spec_default(&t);
  assert_int_equal(bw_scenario_load(path, &t, err, sizeof err), BW_OK);
  unlink(path);
  int n;
  bw_keys(&n);
  for (int i = 0; i < n; ++i) {
    char a[BW_STR_MAX], b[BW_STR_MAX];
    bw_spec_format_key(&s, i, a, sizeof a);
    bw_spec_format_key(&t, i, b, sizeof b);
    assert_string_equal(a, b);
  }
}

static void test_obstacles(void **state) {
  (void)state;
  bw_spec s;
  char err[1024];
  assert_int_equal(load("[obstacle.rock]\ntype = sphere\ncenter_m = 0.2, 0, -0.05\nradius_m = 0.02\n"
                        "[obstacle.wall]\nsize_m = 0.01, 0.2, 0.2\n[container]\nenabled = true\n",
                        &s, err, sizeof err),
                   BW_OK);
  assert_int_equal(s.nobstacle, 2);
  assert_string_equal(s.obstacle[0].name, "rock");
  assert_int_equal(s.obstacle[0].type, BW_OBST_SPHERE);
  assert_true(s.obstacle[0].center_m[0] == 0.2 && s.obstacle[0].center_m[2] == -0.05);
  assert_true(s.obstacle[0].radius_m == 0.02);
  assert_int_equal(s.obstacle[1].type, BW_OBST_BOX); /* the default type */
  assert_true(s.obstacle[1].size_m[1] == 0.2);
  assert_int_equal(s.container.enabled, 1);
  assert_true(s.container.size_m[2] == 0.8);
  assert_int_equal(bw_scenario_set(&s, "obstacle.rock.radius_m=0.03", err, sizeof err), BW_OK);
  assert_true(s.obstacle[0].radius_m == 0.03);
  assert_int_equal(bw_scenario_set(&s, "obstacle.new.type=hull", err, sizeof err), BW_OK);
  assert_int_equal(s.nobstacle, 3);
  expect_error("[obstacle.rock]\nradius = 3\n", 2, "obstacle.rock.radius = 3",
               "did you mean obstacle.rock.radius_m?");
  expect_error("[obstacle.rock]\ncenter_m = 1, 2\n", 2, "obstacle.rock.center_m = 1, 2",
               "expected three numbers");
  expect_error("[obstacle.rock]\nsize_m = 1, -2, 3\n", 2, "obstacle.rock.size_m", "each must be > 0");
  expect_error("[obstacle.]\ntype = box\n", 2, "[obstacle.]", "expected [obstacle.NAME]");
  expect_error("[obstacle.a]\ntype = cone\n", 2, "obstacle.a.type = cone", "expected one of box|sphere|hull");
  expect_error("[obstacle.a]\ntype = box\ntype = box\n", 3, "obstacle.a.type", "duplicated key");
  expect_error("[container]\nsize_m = 0.5, 0.3\n", 2, "container.size_m", "expected three");
}

static void set_ok(bw_spec *s, const char *a) {
  char err[1024];
  if (bw_scenario_set(s, a, err, sizeof err) != BW_OK) fail_msg("%s: %s", a, err);
}

/* the readings of the paper as keys: each changes what it names and nothing
 * else; the old stop names are aliases that print as the new ones */
static void test_reading_keys(void **state) {
  (void)state;
  static bw_spec s;
  char buf[64], err[1024];
  const int stop = bw_key_find("robot", "stop_side");
  const char *names[4] = {"rear", "inequality", "front", "heaviside"};
  for (int i = 0; i < 4; ++i) {
    bw_spec_default(&s);
    char a[64];
    snprintf(a, sizeof a, "robot.stop_side=%s", names[i]);
    set_ok(&s, a);
    assert_int_equal(s.robot.stop_side, i / 2);
    bw_spec_format_key(&s, stop, buf, sizeof buf);
    assert_string_equal(buf, i < 2 ? "inequality" : "heaviside");
  }
  /* defaults: today's readings */
  bw_spec_default(&s);
  bw_thrust_def d0, d;
  assert_int_equal(bw_spec_thrust_def(&s, &d0, NULL, err, sizeof err), BW_OK);
  assert_int_equal(d0.stop_side, BW_THRUST_STOP_INEQUALITY);
  assert_int_equal(d0.eq7_sign, BW_THRUST_EQ7_AS_PRINTED);
  assert_int_equal(d0.table, BW_THRUST_TABLE_CONSISTENT);
  assert_true(d0.shell_mass_kg == 0.164 && d0.inner_mass_kg == 0.3 && d0.inner_friction == 0.05);
  /* masses = table swaps the two bodies, and only them */
  set_ok(&s, "robot.masses=table");
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_OK);
  assert_true(d.shell_mass_kg == 0.3 && d.inner_mass_kg == 0.164);
  d.shell_mass_kg = d0.shell_mass_kg;
  d.inner_mass_kg = d0.inner_mass_kg;
  assert_memory_equal(&d, &d0, sizeof d);
  /* an explicit mass wins over the reading */
  set_ok(&s, "robot.shell_mass_kg=0.2");
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_OK);
  assert_true(d.shell_mass_kg == 0.2 && d.inner_mass_kg == 0.164);
  /* the 3D robot gets the same masses and the same eq. (7) sign */
  static bw_robot_def rd;
  assert_int_equal(bw_spec_robot_def(&s, &rd, err, sizeof err), BW_OK);
  assert_true(rd.shell_mass_kg == 0.2 && rd.inner_mass_kg == 0.164 && rd.solenoid.softening == 0);
  /* eq. (7) sign and Table I: one field each */
  bw_spec_default(&s);
  set_ok(&s, "actuator.eq7_sign=softening");
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_OK);
  assert_int_equal(d.eq7_sign, BW_THRUST_EQ7_SOFTENING);
  d.eq7_sign = d0.eq7_sign;
  assert_memory_equal(&d, &d0, sizeof d);
  assert_int_equal(bw_spec_robot_def(&s, &rd, err, sizeof err), BW_OK);
  assert_int_equal(rd.solenoid.softening, 1);
  bw_spec_default(&s);
  set_ok(&s, "reduced.table_i=as_printed");
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_OK);
  assert_int_equal(d.table, BW_THRUST_TABLE_AS_PRINTED);
  d.table = d0.table;
  assert_memory_equal(&d, &d0, sizeof d);
  /* softening needs alpha_s < k1: bad input naming the reason */
  bw_spec_default(&s);
  set_ok(&s, "actuator.eq7_sign=softening");
  set_ok(&s, "actuator.solenoid_coeff_n_m=300");
  assert_int_equal(bw_spec_thrust_def(&s, &d, NULL, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "softening"));
  expect_error("[robot]\nmasses = outer\n", 2, "robot.masses = outer", "expected one of text|table");
  expect_error("[actuator]\neq7_sign = minus\n", 2, "actuator.eq7_sign = minus",
               "expected one of as_printed|softening");
}


/* The key table's defaults are the library's: a scenario without keys
 * translates into the defs bw_cosim_default() (and the parts it is made of)
 * hold, field by field. Fields a key leaves unset on purpose (computed from
 * others) are named where they are skipped. */
static void test_key_defaults_are_library_defaults(void **state) {
  (void)state;
  bw_spec s;
  bw_spec_default(&s);
  char err[1024];
  static bw_spec_cosim x;
  assert_int_equal(bw_spec_cosim_def(&s, &x, err, sizeof err), BW_OK);
  const bw_cosim_def d0 = bw_cosim_default(), *d = &x.def;
#define SAME(f) \
  do { \
    if (!(d->f == d0.f)) fail_msg("%s: key table %.17g, library %.17g", #f, (double)d->f, (double)d0.f); \
  } while (0)
  SAME(duration_s); SAME(sample_hz); SAME(medium_every); SAME(medium_every_deg);
  SAME(bounds_every); SAME(hold_n); SAME(hold_nm); SAME(disturbed_res_m);
  SAME(constraint_length_m); SAME(weight); SAME(axial_resistance);
  SAME(engine.dt_s); SAME(engine.gravity_m_s2[2]);
  SAME(medium.gravity_m_s2); SAME(medium.surface_z_m); SAME(medium.law);
  SAME(medium.density_kg_m3); SAME(medium.gamma); SAME(medium.friction);
  SAME(medium.rft_zeta); SAME(medium.rft_weights); SAME(medium.rft_alpha_y);
  SAME(medium.rft_smooth_rad); SAME(medium.disturbed_factor); SAME(medium.nlayer);
  SAME(robot.shell_mass_kg); SAME(robot.inner_mass_kg); SAME(robot.inner_friction);
  SAME(robot.spring_n_m); SAME(robot.impact_spring_n_m); SAME(robot.impact_gap_m);
  SAME(robot.stop_side); SAME(robot.gravity_m_s2); SAME(robot.check_1d);
  for (int k = 0; k < 3; ++k) SAME(robot.pos_m[k]);
  for (int k = 0; k < 4; ++k) SAME(robot.quat[k]);
  SAME(robot.solenoid.coeff_n_m); SAME(robot.solenoid.freq_hz); SAME(robot.solenoid.duty);
  SAME(robot.solenoid.saturate); SAME(robot.solenoid.softening); SAME(robot.solenoid.volts);
  SAME(robot.solenoid.newtons_per_volt); SAME(robot.solenoid.table_n);
  SAME(robot.solenoid.fmax_n);
  SAME(robot.tip_motor.rate_limit_deg_s); SAME(robot.tip_motor.max_torque_nm);
  SAME(robot.geometry.radius_m); SAME(robot.geometry.length_m);
  SAME(robot.geometry.bevel_angle_rad); SAME(robot.geometry.tip_collar_m);
  SAME(robot.geometry.fin_length_m); SAME(robot.geometry.fin_width_m);
  SAME(robot.geometry.fin_thickness_m);
  /* robot.mesh_edge_m is the parametric robot's (bw_spec_geometry); the 3D run's
   * mesh edge is cosim.mesh_edge_m (0.008 m, coarser on purpose: docs/cosim.md) */
  bw_robot_geometry_def g, g0 = bw_robot_geometry_default();
  assert_int_equal(bw_spec_geometry(&s, &g, err, sizeof err), BW_OK);
  if (g.mesh_edge_m != g0.mesh_edge_m)
    fail_msg("robot.mesh_edge_m: key table %g, library %g", g.mesh_edge_m, g0.mesh_edge_m);
#undef SAME
}

/* medium.rft_coefficients: a plate table's fitted coefficients reach the
 * medium; a bad table is the key's error */
static void test_rft_coefficients_key(void **state) {
  (void)state;
  char table[256], err[512], set[400];
  snprintf(table, sizeof table, "test_scenario_%ld_rft.csv", (long)getpid());
  bw_rft_table t = {0};
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) {
      double b = 15.0 * i * BW_DEG, g = 15.0 * j * BW_DEG;
      assert_int_equal(bw_rft_table_add(&t, b, g, 0.03, 0.5 * bw_rft_coeffs_alpha_x(&li, b, g),
                                        3.0 * bw_rft_coeffs_alpha_z(&li, b, g), 0, 0, err,
                                        sizeof err),
                       BW_OK);
    }
  assert_int_equal(bw_rft_table_write(table, &t, "test", err, sizeof err), BW_OK);
  bw_rft_table_free(&t);
  bw_spec s;
  bw_spec_default(&s);
  bw_medium m;
  assert_int_equal(bw_spec_medium(&s, &m, err, sizeof err), BW_OK);
  assert_true(m.def.rft_coeffs.b01 == li.b01); /* the default: Li's */
  snprintf(set, sizeof set, "medium.rft_coefficients=%s", table);
  assert_int_equal(bw_scenario_set(&s, set, err, sizeof err), BW_OK);
  assert_int_equal(bw_spec_medium(&s, &m, err, sizeof err), BW_OK);
  assert_true(fabs(m.def.rft_coeffs.b01 - 3.0 * li.b01) < 1e-12);
  assert_true(fabs(m.def.rft_coeffs.c01 - 0.5 * li.c01) < 1e-12);
  FILE *fp = fopen(table, "w");
  fprintf(fp, "nonsense\n");
  fclose(fp);
  assert_int_equal(bw_spec_medium(&s, &m, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.rft_coefficients"));
  assert_non_null(strstr(err, "expected the header row"));
  unlink(table);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rft_coefficients_key),
      cmocka_unit_test(test_defaults_are_table_ii), cmocka_unit_test(test_every_default_parses),
      cmocka_unit_test(test_values_and_units),      cmocka_unit_test(test_bad_values),
      cmocka_unit_test(test_unknown_keys_suggest),  cmocka_unit_test(test_file_level_errors),
      cmocka_unit_test(test_set_errors),            cmocka_unit_test(test_cross_key_validation),
      cmocka_unit_test(test_name_and_roundtrip),    cmocka_unit_test(test_obstacles),
      cmocka_unit_test(test_reading_keys),
      cmocka_unit_test(test_key_defaults_are_library_defaults),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
