/* tests/test_dem.c — the DEM reference: the body as one closed convex surface,
 * the plan and the LIGGGHTS deck for a known body, and the readers of
 * LIGGGHTS' output on a checked-in run (tests/data/dem: a bed of 397 beads). */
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

#include "dem.h"
#include "dem_internal.h" /* bw_cli_dem_def: the scenario -> DEM def of the command line */
#include "scenario.h"
#include "spec_defs.h"

/* the DEM def of a scenario, as burrow dem makes it (one at a time) */
static const bw_dem_def *dem_def(const bw_spec *s) {
  static bw_dem_def d;
  bw_cli_dem_def(s, &d);
  return &d;
}

static void set(bw_spec *s, const char *kv) {
  char err[1024];
  assert_int_equal(bw_scenario_set(s, kv, err, sizeof err), BW_OK);
}

/* the reference cylinder: R = 16 mm, L = 60 mm, flat ends */
static void cylinder_spec(bw_spec *s) {
  bw_spec_default(s);
  set(s, "robot.bevel_deg=90");
  set(s, "robot.length_m=0.06");
}

static void body_of(const bw_spec *s, bw_mesh *raw, bw_mesh *out) {
  char err[1024];
  assert_int_equal(bw_spec_robot_mesh(s, raw, err, sizeof err), BW_OK);
  bw_status st = bw_dem_body_mesh(raw, 0.05 * 0.00225, out, err, sizeof err);
  if (st != BW_OK) fail_msg("%s", err);
}

/* the reference cylinder at 45 mm (origin at its rear face, x = -30 mm),
 * yawed by yaw, moving with v and w */
static void cylinder_case(bw_spec *s, bw_mesh *raw, bw_mesh *m, bw_dem_case *c, const double v[3],
                          const double w[3], double yaw) {
  cylinder_spec(s);
  body_of(s, raw, m);
  c->mesh = m;
  memcpy(c->v_m_s, v, sizeof c->v_m_s);
  memcpy(c->w_rad_s, w, sizeof c->w_rad_s);
  const double pos[3] = {-0.03, 0, -0.045};
  bw_pose_from_rpy(&c->pose, pos, 0, 0, yaw);
}

/* the hull of the two-part cylinder (shell + tip glued at a face) is the
 * polygonal prism: its volume, and its area without the glued faces */
static void test_hull_cylinder(void **state) {
  (void)state;
  bw_spec s;
  cylinder_spec(&s);
  bw_mesh raw, m;
  body_of(&s, &raw, &m);
  assert_int_equal(bw_mesh_check_closed(&m, NULL, 0), BW_OK);
  assert_true(fabs(m.volume_m3 - raw.volume_m3) < 1e-12 * raw.volume_m3 + 1e-15);
  /* n sides: count the distinct side normals */
  int n = 0;
  double seen[256][2];
  for (int i = 0; i < m.nfacet; ++i) {
    if (fabs(m.nx[i]) > 0.5) continue;
    int dup = 0;
    for (int j = 0; j < n && !dup; ++j) dup = fabs(seen[j][0] - m.ny[i]) < 1e-9 && fabs(seen[j][1] - m.nz[i]) < 1e-9;
    if (!dup && n < 256) seen[n][0] = m.ny[i], seen[n][1] = m.nz[i], ++n;
  }
  assert_int_equal(n % 4, 0);
  const double R = 0.016, L = 0.06;
  double side = 2 * R * sin(BW_PI / n), disk = 0.5 * n * R * R * sin(2 * BW_PI / n);
  assert_true(fabs(m.area_m2 - (n * side * L + 2 * disk)) < 1e-12);
  assert_true(fabs(m.volume_m3 - disk * L) < 1e-12 * disk * L);
  /* the robot's surface mesh leaves out the faces where shell and tip are
   * glued (bw_robot_facing_meshes), so it is the prism's surface already */
  assert_true(fabs(raw.area_m2 - m.area_m2) < 1e-12);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* the robot with its 30 deg bevel: closed, and its volume is the analytic
 * shell + tip within the mesh's resolution */
static void test_hull_robot(void **state) {
  (void)state;
  bw_spec s;
  bw_spec_default(&s);
  set(&s, "robot.length_m=0.12");
  set(&s, "robot.mesh_edge_m=0.004"); /* coarser than the default: the test stays fast */
  bw_mesh raw, m;
  body_of(&s, &raw, &m);
  assert_int_equal(bw_mesh_check_closed(&m, NULL, 0), BW_OK);
  double R = 0.016, a = 30 * BW_DEG, Lb = 2 * R / tan(a), c = 0.01, Ls = 0.12 - c - Lb;
  double V = BW_PI * R * R * (Ls + c + 0.5 * Lb);
  assert_true(fabs(m.volume_m3 - V) < 0.005 * V);
  /* the hull holds the body and lies within the convexity tolerance of every
   * facet of it: it adds at most area x tolerance */
  assert_true(m.volume_m3 >= raw.volume_m3 - 1e-15);
  assert_true(m.volume_m3 - raw.volume_m3 <= raw.area_m2 * 0.05 * 0.00225);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* an octahedron with its top vertex pushed below the equator: closed, not convex */
static void test_nonconvex_rejected(void **state) {
  (void)state;
  const double v[] = {1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0, 0, -0.3, 0, 0, -1};
  const int t[] = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4, 1, 0, 5, 2, 1, 5, 3, 2, 5, 0, 3, 5};
  bw_mesh in, out;
  char err[1024];
  assert_int_equal(bw_mesh_from_triangles(v, 6, t, 8, &in, err, sizeof err), BW_OK);
  assert_true(in.volume_m3 > 0);
  assert_int_equal(bw_dem_body_mesh(&in, 1e-4, &out, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "not convex"));
  bw_mesh_free(&in);
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  assert_int_equal(fread(b, 1, (size_t)n, fp), (size_t)n);
  b[n] = '\0';
  fclose(fp);
  return b;
}

static const char *known[] = {"atom_style", "atom_modify", "boundary", "newton", "communicate", "units",
                              "processors", "region", "create_box", "neighbor", "neigh_modify", "fix",
                              "pair_style", "pair_coeff", "timestep", "compute", "thermo_style", "thermo",
                              "thermo_modify", "print", "run", "unfix", "delete_atoms", "write_dump",
                              "reset_timestep", "shell", "dump", NULL};

/* the deck as LIGGGHTS reads it: lines joined at '&', comments dropped;
 * every command known; returns the joined text (one command per line) */
static char *parse_deck(const char *text) {
  char *out = calloc(strlen(text) + 2, 1), *o = out;
  const char *p = text;
  while (*p) {
    const char *e = strchr(p, '\n');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    char line[8192];
    assert_true(len < sizeof line);
    memcpy(line, p, len);
    line[len] = '\0';
    p += len + (e ? 1 : 0);
    char *hash = strchr(line, '#');
    if (hash && !strchr(line, '"')) *hash = '\0';
    size_t l = strlen(line);
    while (l && (line[l - 1] == ' ' || line[l - 1] == '\r')) line[--l] = '\0';
    int cont = l && line[l - 1] == '&';
    if (cont) line[--l] = '\0';
    strcpy(o, line);
    o += strlen(line);
    if (!cont) *o++ = '\n';
  }
  /* every command known */
  for (char *q = out; *q;) {
    char *e = strchr(q, '\n');
    *e = '\0';
    while (*q == ' ') ++q;
    if (*q) {
      char word[64];
      sscanf(q, "%63s", word);
      int ok = 0;
      for (int k = 0; known[k]; ++k) ok |= strcmp(word, known[k]) == 0;
      if (!ok) fail_msg("unknown deck command: %s", q);
    }
    *e = '\n';
    q = e + 1;
  }
  return out;
}

static int count(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = hay; (p = strstr(p, needle)); ++p) ++n;
  return n;
}

/* the deck for the reference cylinder's axial drag at 45 mm */
static void test_deck_cylinder(void **state) {
  (void)state;
  bw_spec s;
  bw_mesh raw, m;
  bw_dem_case c;
  cylinder_case(&s, &raw, &m, &c, (const double[3]){0.02, 0, 0}, (const double[3]){0, 0, 0}, 0);
  static bw_dem_plan p;
  char err[1024], dir[64];
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_OK);
  /* the default box: walls 70 mm from the body (30 mm behind it, 30 mm of
   * travel ahead), the floor 70 mm below it (axis 45 mm deep, R 16 mm) */
  assert_true(fabs(p.lo_m[0] - (-0.10)) < 1e-12 && fabs(p.hi_m[0] - 0.13) < 1e-12);
  assert_true(fabs(p.lo_m[1] - (-0.086)) < 1e-12 && fabs(p.hi_m[1] - 0.086) < 1e-12);
  assert_true(fabs(p.lo_m[2] - (-0.131)) < 1e-12);
  /* the reference set's deck, at 30 mm */
  set(&s, "dem.wall_clearance_m=0.03");
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_OK);
  /* the box: walls 30 mm from the body over its 30 mm travel, the floor 30 mm below */
  assert_true(fabs(p.lo_m[0] - (-0.06)) < 1e-12 && fabs(p.hi_m[0] - 0.09) < 1e-12);
  assert_true(fabs(p.lo_m[1] - (-0.046)) < 1e-12 && fabs(p.hi_m[1] - 0.046) < 1e-12);
  assert_true(fabs(p.lo_m[2] - (-0.091)) < 1e-12);
  assert_true(fabs(p.wall_gap_m[5] - 0.029) < 1e-12);
  assert_int_equal(p.drag_steps, 30000);
  assert_int_equal(p.sample_steps, 500);
  assert_int_equal(p.settle_steps, 3000);
  /* the planes: n sides and two caps; the body's centre inside every one, a
   * point 1.01 rmax beyond the top of the body outside the dilated zone */
  assert_true(p.nplane >= 10);
  double ctr[3] = {0, 0, -0.045}, top[3] = {0, 0, -0.045 + 0.016 + 1.01 * 0.00275};
  int top_out = 0;
  for (int j = 0; j < p.nplane; ++j) {
    const double *q = p.plane[j];
    assert_true(q[0] * ctr[0] + q[1] * ctr[1] + q[2] * ctr[2] < q[3]);
    top_out |= q[0] * top[0] + q[1] * top[1] + q[2] * top[2] > q[3] + p.rmax_m;
  }
  assert_true(top_out);
  /* the pours leave the bed's mass: packing x (box volume up to the surface - body) */
  double A = (p.hi_m[0] - p.lo_m[0]) * (p.hi_m[1] - p.lo_m[1]);
  double keep = 2500 * 0.59 * (A * (0 - p.lo_m[2]) - m.volume_m3);
  assert_true(fabs(p.keep_kg - keep) < 1e-9 * keep);
  assert_true(p.pour1_kg > 0 && p.pour2_kg > 0 && p.pour1_kg + p.pour2_kg > keep);
  snprintf(dir, sizeof dir, "test_dem_%ld", (long)getpid());
  mkdir(dir, 0755);
  assert_int_equal(bw_dem_write_deck(dir, dem_def(&s), &c, &p, err, sizeof err), BW_OK);
  char path[128];
  snprintf(path, sizeof path, "%s/deck.in", dir);
  char *raw_deck = slurp(path);
  char *d = parse_deck(raw_deck);
  /* the mesh, its wall, the motion and the outputs */
  assert_int_equal(count(d, "fix body all mesh/surface/stress file body.stl type 2 "), 1);
  assert_non_null(strstr(d, "reference_point -0.03 0 -0.045\n"));
  assert_int_equal(count(d, "fix bodywall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes body\n"), 1);
  assert_int_equal(count(d, "fix mv all move/mesh mesh body linear 0.02 0 0\n"), 1);
  assert_int_equal(count(d, "move/mesh mesh body rotate"), 0);
  assert_int_equal(count(d, "fix forces all ave/time 1 500 500 f_body[1] f_body[2] f_body[3] f_body[4] f_body[5] "
                            "f_body[6] f_body[7] f_body[8] f_body[9] file forces.txt\n"), 1);
  assert_int_equal(count(d, "dump stress all mesh/vtk 3750 post/stress_*.vtk stress stresscomponents body\n"), 1);
  assert_int_equal(count(d, "write_dump all custom bed.dump id radius x y z\n"), 1);
  assert_int_equal(count(d, "\nrun 3000\n"), 2);
  assert_int_equal(count(d, "\nrun 30000\n"), 1);
  assert_int_equal(count(d, "delete_atoms region bodyzone\n"), 2);
  assert_non_null(strstr(d, "region domain block -0.06 0.09 -0.046 0.046 -0.091 "));
  assert_non_null(strstr(d, "fix wfloor all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane -0.091\n"));
  assert_non_null(strstr(d, "fix pdd all particledistribution/discrete 67867967 3 pts1 0.24 pts2 0.33 pts3 0.43\n"));
  /* every plane of the body zone is defined and intersected */
  char want[64];
  snprintf(want, sizeof want, "region bodyzone intersect %d ", p.nplane);
  assert_non_null(strstr(d, want));
  assert_int_equal(count(d, "\nregion bp"), p.nplane);
  for (int j = 0; j < p.nplane; ++j) {
    snprintf(want, sizeof want, " bp%d%c", j, j + 1 < p.nplane ? ' ' : ' ');
    const char *zone = strstr(d, "region bodyzone");
    assert_non_null(strstr(zone, want));
  }
  /* the STL is the body at its pose, one closed surface */
  snprintf(path, sizeof path, "%s/body.stl", dir);
  bw_mesh back;
  assert_int_equal(bw_mesh_load(path, 1.0, &back, err, sizeof err), BW_OK);
  assert_true(fabs(back.volume_m3 - m.volume_m3) < 1e-6 * m.volume_m3);
  double zmin = 1, xmax = -1;
  for (int v = 0; v < back.nvert; ++v) zmin = fmin(zmin, back.vert[3 * v + 2]), xmax = fmax(xmax, back.vert[3 * v]);
  assert_true(fabs(zmin - (-0.061)) < 1e-9 && fabs(xmax - 0.03) < 1e-9);
  bw_mesh_free(&back);
  /* a turning body: the rotation rides on the translation, about the origin */
  c.w_rad_s[2] = 0.5;
  static bw_dem_plan p2;
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p2, err, sizeof err), BW_OK);
  assert_int_equal(bw_dem_write_deck(dir, dem_def(&s), &c, &p2, err, sizeof err), BW_OK);
  snprintf(path, sizeof path, "%s/deck.in", dir);
  free(raw_deck), free(d);
  raw_deck = slurp(path);
  d = parse_deck(raw_deck);
  assert_non_null(strstr(d, "fix rot all move/mesh mesh body rotate origin -0.03 0 -0.045 axis 0 0 1 period 12.5663706144\n"));
  assert_true(strstr(d, "fix rot") > strstr(d, "fix mv"));
  free(raw_deck), free(d);
  remove(path);
  snprintf(path, sizeof path, "%s/body.stl", dir);
  remove(path);
  rmdir(dir);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* bad input: zero velocity, a body too close to the surface, a seed that is not prime */
static void test_plan_errors(void **state) {
  (void)state;
  bw_spec s;
  bw_mesh raw, m;
  bw_dem_case c;
  cylinder_case(&s, &raw, &m, &c, (const double[3]){0, 0, 0}, (const double[3]){0, 0, 0}, 0);
  double pos[3] = {-0.03, 0, -0.045};
  static bw_dem_plan p;
  char err[1024];
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "--velocity"));
  c.v_m_s[0] = 0.02;
  pos[2] = -0.018;
  bw_pose_from_rpy(&c.pose, pos, 0, 0, 0);
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "--position"));
  pos[2] = -0.045;
  bw_pose_from_rpy(&c.pose, pos, 0, 0, 0);
  set(&s, "dem.seed=15485861");
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.seed"));
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* the checked-in run: a cylinder R = 8 mm, L = 30 mm at 20 mm depth dragged
 * 4 mm along +x at 20 mm/s in a bed of 3.5 / 4 / 4.5 mm beads */
static void tiny_spec(bw_spec *s) {
  bw_spec_default(s);
  set(s, "robot.bevel_deg=90");
  set(s, "robot.length_m=0.03");
  set(s, "robot.radius_m=0.008");
  set(s, "robot.tip_collar_m=0.005");
  set(s, "robot.mesh_edge_m=0.004");
  set(s, "dem.radius_m=0.0035,0.004,0.0045");
  set(s, "dem.wall_clearance_m=0.02");
  set(s, "dem.travel_m=0.004");
  set(s, "dem.steady_from_m=0.002");
  set(s, "dem.sample_m=0.0005");
  set(s, "dem.snapshots=1");
}

static void data_path(char *buf, size_t len, const char *name) {
  const char *src = getenv("BW_SOURCE_DIR");
  snprintf(buf, len, "%s/tests/data/dem/%s", src ? src : "..", name);
}

static void test_read_outputs(void **state) {
  (void)state;
  bw_spec s;
  tiny_spec(&s);
  bw_mesh raw, m;
  char err[1024], path[1200];
  assert_int_equal(bw_spec_robot_mesh(&s, &raw, err, sizeof err), BW_OK);
  assert_int_equal(bw_dem_body_mesh(&raw, 0.05 * 0.0035, &m, err, sizeof err), BW_OK);
  bw_dem_case c = {&m, {{0}, {0}}, {0.02, 0, 0}, {0, 0, 0}};
  const double pos[3] = {-0.015, 0, -0.02};
  bw_pose_from_rpy(&c.pose, pos, 0, 0, 0);
  static bw_dem_plan p;
  assert_int_equal(bw_dem_plan_make(dem_def(&s), &c, &p, err, sizeof err), BW_OK);
  /* forces.txt: 8 samples of 500 steps; step -> time -> travel */
  bw_dem_series se;
  data_path(path, sizeof path, "forces.txt");
  assert_int_equal(bw_dem_read_forces(path, s.dem.dt_s, p.speed_m_s, &se, err, sizeof err), BW_OK);
  assert_int_equal(se.n, 8);
  assert_true(fabs(se.t_s[0] - 0.025) < 1e-15 && fabs(se.travel_m[7] - 0.004) < 1e-15);
  assert_true(se.f[0] == -0.360658 && se.f[1] == 0.110908 && se.f[2] == -0.136446);
  assert_true(se.m[0] == -8.90395e-05 && se.m[2] == 0.00290079);
  /* the window [2, 4] mm: samples 4..8, mean and sample deviation by hand */
  double mean, sd, sum = 0, s2 = 0;
  int n;
  bw_dem_window_stats(&se, se.f, 0, 0.002, 0.004, &mean, &sd, &n);
  assert_int_equal(n, 5);
  for (int i = 3; i < 8; ++i) sum += se.f[3 * i];
  for (int i = 3; i < 8; ++i) s2 += (se.f[3 * i] - sum / 5) * (se.f[3 * i] - sum / 5);
  assert_true(fabs(mean - sum / 5) < 1e-15 && fabs(sd - sqrt(s2 / 4)) < 1e-15);
  /* the bed: counts and volume against the dump read here independently */
  bw_dem_bed bed;
  memset(&bed, 0, sizeof bed);
  data_path(path, sizeof path, "bed.dump");
  assert_int_equal(bw_dem_read_bed(path, dem_def(&s), &p, &bed, err, sizeof err), BW_OK);
  FILE *fp = fopen(path, "r");
  char line[512];
  long nb = 0, cls[3] = {0, 0, 0};
  double vol = 0;
  for (int k = 0; k < 9; ++k) assert_non_null(fgets(line, sizeof line, fp));
  while (fgets(line, sizeof line, fp)) {
    long id;
    double r, x, y, z;
    assert_int_equal(sscanf(line, "%ld %lf %lf %lf %lf", &id, &r, &x, &y, &z), 5);
    ++nb;
    vol += 4.0 / 3.0 * BW_PI * r * r * r;
    cls[r < 0.00375 ? 0 : r < 0.00425 ? 1 : 2]++;
  }
  fclose(fp);
  assert_int_equal(bed.nbeads, nb);
  assert_int_equal(nb, 397);
  for (int k = 0; k < 3; ++k) assert_int_equal(bed.nclass[k], cls[k]);
  assert_true(fabs(bed.bead_volume_m3 - vol) < 1e-12 * vol);
  assert_true(bed.packing > 0.3 && bed.packing < 0.74);
  assert_true(fabs(bed.bulk_density_kg_m3 - 2500 * bed.packing) < 1e-9);
  double A = (p.hi_m[0] - p.lo_m[0]) * (p.hi_m[1] - p.lo_m[1]);
  assert_true(fabs(bed.surface_z_m - (p.lo_m[2] + (vol / bed.packing + m.volume_m3) / A)) < 1e-12);
  /* the log: inserted 197 + 241, deleted 24 + 17, five loops */
  bw_dem_cost cost;
  data_path(path, sizeof path, "log.liggghts");
  assert_int_equal(bw_dem_read_log(path, &bed, &cost, err, sizeof err), BW_OK);
  assert_int_equal(bed.deleted, 41);
  assert_int_equal(bed.lost, 197 + 241 - 41 - 397);
  assert_true(fabs(cost.wall_s - (0.0391197 + 0.359375 + 0.0114471 + 0.930651 + 2.2276)) < 1e-12);
  assert_true(cost.particle_steps == 197.0 + 3000.0 * 173 + 414.0 + 3000.0 * 397 + 4000.0 * 397);
  assert_int_equal(cost.ranks, 1);
  bw_dem_series_free(&se);
  /* a malformed line is named by file and line */
  snprintf(path, sizeof path, "test_dem_forces_%ld.txt", (long)getpid());
  fp = fopen(path, "w");
  fprintf(fp, "# header\n500 1 2 3 4 5 6 7 8 9\n1000 1 2 3 x 5 6 7 8 9\n");
  fclose(fp);
  assert_int_equal(bw_dem_read_forces(path, 5e-5, 0.02, &se, err, sizeof err), BW_EINPUT);
  char want[200];
  snprintf(want, sizeof want, "%s:3:", path);
  assert_non_null(strstr(err, want));
  remove(path);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* the laws on the path: pose(t) translates by v t and turns by ω t about the
 * origin; a body dragged level under rft feels a constant force */
static void test_law_path(void **state) {
  (void)state;
  bw_spec s;
  bw_mesh raw, m;
  bw_dem_case c;
  cylinder_case(&s, &raw, &m, &c, (const double[3]){0.02, 0.01, 0}, (const double[3]){0, 0, 0.3}, 0.2);
  const double pos[3] = {-0.03, 0, -0.045};
  bw_pose q, r;
  bw_dem_pose_at(&c, 2.0, &q);
  const double end[3] = {-0.03 + 0.04, 0.02, -0.045};
  bw_pose_from_rpy(&r, end, 0, 0, 0.2 + 0.6);
  for (int k = 0; k < 9; ++k) assert_true(fabs(q.rot[k] - r.rot[k]) < 1e-14);
  for (int k = 0; k < 3; ++k) assert_true(fabs(q.pos_m[k] - r.pos_m[k]) < 1e-15);
  /* level drag under rft: every sample equals one direct evaluation */
  c.v_m_s[1] = 0, c.w_rad_s[2] = 0;
  bw_pose_from_rpy(&c.pose, pos, 0, 0, 0);
  set(&s, "medium.law=rft");
  bw_medium med;
  char err[1024];
  assert_int_equal(bw_spec_medium(&s, &med, err, sizeof err), BW_OK);
  double t[4] = {0.25, 0.5, 0.75, 1.0}, tr[4] = {0.005, 0.01, 0.015, 0.02}, f[12], mo[12];
  bw_dem_series se = {4, t, tr, NULL, NULL};
  assert_int_equal(bw_dem_law_series(&med, &m, &c, &se, f, mo, err, sizeof err), BW_OK);
  bw_medium_work w;
  assert_int_equal(bw_medium_work_init(&w, &m, err, sizeof err), BW_OK);
  bw_twist tw = {{0.02, 0, 0}, {0, 0, 0}};
  bw_medium_result res;
  assert_int_equal(bw_medium_eval(&med, &m, &w, &c.pose, &tw, c.pose.pos_m, NULL, 0, NULL, &res, err, sizeof err), BW_OK);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) assert_true(fabs(f[3 * i + k] - res.force_n[k]) < 1e-9 * (fabs(res.force_n[0]) + 1e-12));
  assert_true(res.force_n[0] < 0); /* it resists the motion */
  bw_medium_work_free(&w);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* medium.rft_alpha_y: the out-of-plane part of the rft force is linear in it,
 * and only that part: a cylinder dragged obliquely (its leading facets see an
 * out-of-plane velocity) under alpha_y = 0, a and 2a */
static void test_rft_alpha_y(void **state) {
  (void)state;
  bw_spec s;
  bw_mesh raw, m;
  bw_dem_case c;
  cylinder_case(&s, &raw, &m, &c, (const double[3]){0.02, 0.015, 0}, (const double[3]){0, 0, 0}, 0);
  set(&s, "medium.law=rft");
  double f[3][3];
  const double ay[3] = {0, 0.2035, 0.407};
  bw_medium_work w;
  char err[1024];
  assert_int_equal(bw_medium_work_init(&w, &m, err, sizeof err), BW_OK);
  for (int j = 0; j < 3; ++j) {
    s.medium.rft_alpha_y = ay[j];
    bw_medium med;
    assert_int_equal(bw_spec_medium(&s, &med, err, sizeof err), BW_OK);
    bw_twist tw = {{0.02, 0.015, 0}, {0, 0, 0}};
    bw_medium_result r;
    assert_int_equal(bw_medium_eval(&med, &m, &w, &c.pose, &tw, c.pose.pos_m, NULL, 0, NULL, &r, err, sizeof err), BW_OK);
    memcpy(f[j], r.force_n, sizeof f[j]);
  }
  double d1 = 0, d2 = 0;
  for (int k = 0; k < 3; ++k) {
    assert_true(fabs((f[2][k] - f[1][k]) - (f[1][k] - f[0][k])) < 1e-12 * (fabs(f[1][k]) + 1));
    d1 += (f[1][k] - f[0][k]) * (f[1][k] - f[0][k]);
  }
  d2 = sqrt(f[0][0] * f[0][0] + f[0][1] * f[0][1] + f[0][2] * f[0][2]);
  assert_true(sqrt(d1) > 1e-3 * d2); /* it acts */
  /* the default is Li et al.'s alpha_x(0, 0) */
  bw_spec_default(&s);
  assert_true(fabs(s.medium.rft_alpha_y - bw_rft_alpha_x(0, 0)) < 1e-15);
  bw_medium_work_free(&w);
  bw_mesh_free(&raw);
  bw_mesh_free(&m);
}

/* the DEM def's defaults are the dem.* keys' (the key table and
 * bw_dem_default say them twice: they must agree), and its check names the
 * field it refuses as dem.<field> (medium.<field> for the bed's surface and g) */
static void test_dem_def(void **state) {
  (void)state;
  bw_spec s;
  bw_spec_default(&s);
  bw_dem_def keys, d = bw_dem_default();
  bw_cli_dem_def(&s, &keys);
  assert_memory_equal(&keys, &d, sizeof d);
  char err[512];
  assert_int_equal(bw_dem_check(&d, err, sizeof err), BW_OK);
  bw_dem_def b = d;
  b.radius_m[1] = 0;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.radius_m = "));
  b = d, b.mass_fraction[0] = b.mass_fraction[1] = b.mass_fraction[2] = 0;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.mass_fraction = (0, 0, 0): must not all be zero"));
  b = d, b.poisson = 0.5;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.poisson = 0.5: must be in [0, 0.5)"));
  b = d, b.restitution = 0;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.restitution = 0:"));
  b = d, b.steady_from_m = b.travel_m;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.steady_from_m = 0.03: must be less than dem.travel_m"));
  b = d, b.seed = 15485861; /* not a prime (checked here) */
  int prime = 1;
  for (long k = 2; k * k <= b.seed; ++k) prime = prime && b.seed % k != 0;
  assert_false(prime);
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.seed = 15485861: must be a prime"));
  /* a prime the bead templates use: LIGGGHTS aborts on it without a word */
  b = d, b.seed = 32452843;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.seed = 32452843: the bead templates use this prime"));
  b = d, b.seed = 86028121; /* another prime */
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_OK);
  b = d, b.snapshots = 1001;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.snapshots = 1001"));
  b = d, b.gravity_m_s2 = 0;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.gravity_m_s2 = 0"));
  b = d, b.dt_s = NAN;
  assert_int_equal(bw_dem_check(&b, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "dem.dt_s = nan"));
  /* the command line names the key of a refused field with its file and line */
  b = d, b.seed = 15485861;
  char msg[512], keyed[1024];
  bw_dem_check(&b, msg, sizeof msg);
  set(&s, "dem.seed=15485861");
  assert_int_equal(bw_cli_dem_key_error(&s, BW_EINPUT, msg, keyed, sizeof keyed), BW_EINPUT);
  assert_non_null(strstr(keyed, "--set: dem.seed = 15485861: must be a prime"));
}

/* The plate cases are in the law's convention: a very thin plate under rft
 * (zeta = 1, Li's coefficients) gives back alpha(beta, gamma) through
 * bw_dem_plate_alpha at every angle of a 15 deg grid, the edges' share below
 * 1e-4. So a DEM run of the same case measures the alpha the law would need.
 * Edge-on cases (beta = -gamma mod 180 deg: the plate moves in its own plane)
 * have no leading face: their force is the edges' alone (~0 for this plate),
 * where Li's fit is not 0 (e.g. alpha_z(-90, -90) = -0.054): left out. */
static void test_plate_convention(void **state) {
  (void)state;
  bw_dem_plate_def pd = bw_dem_plate_default();
  pd.thickness_m = 1e-7;
  bw_medium_def md = bw_medium_default();
  md.law = BW_LAW_RFT;
  md.rft_zeta = 1.0;
  md.rft_alpha_y = 0.0;
  bw_medium med;
  char err[512];
  assert_int_equal(bw_medium_init(&med, &md, err, sizeof err), BW_OK);
  const bw_rft_coeffs li = bw_rft_coeffs_li2013();
  double worst = 0.0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) {
      if ((i + j) % 12 == 0) continue; /* edge-on */
      const double b = 15.0 * i * BW_DEG, g = 15.0 * j * BW_DEG, depth = 0.06;
      bw_mesh mesh;
      bw_dem_case c;
      assert_int_equal(bw_dem_plate_case(&pd, b, g, depth, 0.0, 0.0, &mesh, &c, err, sizeof err),
                       BW_OK);
      bw_medium_work w;
      assert_int_equal(bw_medium_work_init(&w, &mesh, err, sizeof err), BW_OK);
      bw_twist tw = {{c.v_m_s[0], c.v_m_s[1], c.v_m_s[2]}, {0, 0, 0}};
      bw_medium_result r;
      assert_int_equal(bw_medium_eval(&med, &mesh, &w, &c.pose, &tw, c.pose.pos_m, NULL, 0, NULL,
                                      &r, err, sizeof err),
                       BW_OK);
      double ax, az;
      bw_dem_plate_alpha(&pd, depth, r.force_n, &ax, &az);
      const double ex = fabs(ax - bw_rft_coeffs_alpha_x(&li, b, g));
      const double ez = fabs(az - bw_rft_coeffs_alpha_z(&li, b, g));
      worst = fmax(worst, fmax(ex, ez));
      if (ex > 1e-4 || ez > 1e-4)
        fail_msg("beta %g gamma %g: alpha_x %g (Li %g), alpha_z %g (Li %g)", b / BW_DEG,
                 g / BW_DEG, ax, bw_rft_coeffs_alpha_x(&li, b, g), az,
                 bw_rft_coeffs_alpha_z(&li, b, g));
      assert_true(fabs(r.force_n[1]) < 1e-9 * (1.0 + fabs(r.force_n[0]) + fabs(r.force_n[2])));
      bw_medium_work_free(&w);
      bw_mesh_free(&mesh);
    }
  assert_true(worst < 1e-4);
  /* angles outside the square and a plate above the surface are refused */
  bw_mesh mesh;
  bw_dem_case c;
  assert_int_equal(bw_dem_plate_case(&pd, 1.6, 0.0, 0.05, 0.0, 0.0, &mesh, &c, err, sizeof err),
                   BW_EINPUT);
  assert_non_null(strstr(err, "[-90, 90]"));
  assert_int_equal(bw_dem_plate_case(&pd, 0.0, 0.0, -0.01, 0.0, 0.0, &mesh, &c, err, sizeof err),
                   BW_EINPUT);
  assert_int_equal(bw_dem_plate_case(&pd, 0.0, 0.0, 0.05, -1e-3, 0.0, &mesh, &c, err, sizeof err),
                   BW_EINPUT);
}

/* A plate case is at its depth at the steady window's centre, so the stress is
 * measured there whatever the intrusion angle (a plate driven 30 mm straight up
 * from its nominal depth would end 30 mm shallower); and the least depth the
 * grid allows is exactly where burrow dem's plan starts to refuse the plate as
 * too close to the surface (two independent computations of the same edge). */
static void test_plate_depth(void **state) {
  (void)state;
  const bw_dem_plate_def pd = bw_dem_plate_default();
  bw_dem_def d = bw_dem_default();
  const double at = 0.5 * (d.steady_from_m + d.travel_m);
  const double rmax = fmax(d.radius_m[0], fmax(d.radius_m[1], d.radius_m[2]));
  char err[1024];
  bw_dem_plan *p = malloc(sizeof *p);
  assert_non_null(p);
  for (int i = -5; i <= 6; i += 1)
    for (int j = -5; j <= 6; j += 1) {
      const double b = 15.0 * i * BW_DEG, g = 15.0 * j * BW_DEG;
      bw_mesh mesh;
      bw_dem_case c;
      assert_int_equal(bw_dem_plate_case(&pd, b, g, 0.07, at, 0.0, &mesh, &c, err, sizeof err),
                       BW_OK);
      bw_pose q;
      bw_dem_pose_at(&c, at / pd.speed_m_s, &q);
      assert_true(fabs(q.pos_m[2] + 0.07) < 1e-12);
      assert_true(fabs(q.pos_m[0]) < 1e-12);
      bw_mesh_free(&mesh);
      const double dmin = bw_dem_plate_min_depth(&pd, b, g, d.travel_m, at, 2 * rmax);
      assert_true(dmin > 2 * rmax);
      for (int side = 0; side < 2; ++side) {
        const double depth = dmin + (side ? 1e-5 : -1e-5);
        assert_int_equal(bw_dem_plate_case(&pd, b, g, depth, at, 0.0, &mesh, &c, err, sizeof err),
                         BW_OK);
        assert_int_equal(bw_dem_plan_make(&d, &c, p, err, sizeof err), side ? BW_OK : BW_EINPUT);
        bw_mesh_free(&mesh);
      }
    }
  free(p);
}

/* Both pours' insertion regions lie inside the box (LIGGGHTS refuses a deck
 * whose region leaves it): every plate of the 15 deg grid at 60 and 90 mm,
 * at the default walls and at 30 mm. With the default walls the plate moving
 * straight down has 70 mm of floor below its travel, and the first pour's
 * loose column over that floor is taller than the bed above it. */
static void test_pours_inside_box(void **state) {
  (void)state;
  const bw_dem_plate_def pd = bw_dem_plate_default();
  bw_dem_def d = bw_dem_default();
  const double at = 0.5 * (d.steady_from_m + d.travel_m);
  char err[1024];
  bw_dem_plan *p = malloc(sizeof *p);
  assert_non_null(p);
  int n = 0;
  for (int wall = 0; wall < 2; ++wall) {
    d.wall_clearance_m = wall ? 0.03 : bw_dem_default().wall_clearance_m;
    for (int k = 0; k < 2; ++k)
      for (int i = -5; i <= 6; ++i)
        for (int j = -5; j <= 6; ++j) {
          bw_mesh mesh;
          bw_dem_case c;
          assert_int_equal(bw_dem_plate_case(&pd, 15.0 * i * BW_DEG, 15.0 * j * BW_DEG,
                                             k ? 0.09 : 0.06, at, 0.0, &mesh, &c, err, sizeof err),
                           BW_OK);
          assert_int_equal(bw_dem_plan_make(&d, &c, p, err, sizeof err), BW_OK);
          if (!(p->pour1_bot_m >= p->lo_m[2] && p->pour1_top_m <= p->hi_m[2] &&
                p->pour2_bot_m >= p->lo_m[2] && p->pour2_top_m <= p->hi_m[2]))
            fail_msg("walls %g m, beta %d, gamma %d, depth %g: pours [%g, %g] and [%g, %g] m, "
                     "box [%g, %g] m",
                     d.wall_clearance_m, 15 * i, 15 * j, k ? 0.09 : 0.06, p->pour1_bot_m,
                     p->pour1_top_m, p->pour2_bot_m, p->pour2_top_m, p->lo_m[2], p->hi_m[2]);
          bw_mesh_free(&mesh);
          ++n;
        }
  }
  assert_int_equal(n, 576);
  free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pours_inside_box),
      cmocka_unit_test(test_plate_convention), cmocka_unit_test(test_plate_depth),
      cmocka_unit_test(test_hull_cylinder),  cmocka_unit_test(test_hull_robot),
      cmocka_unit_test(test_nonconvex_rejected), cmocka_unit_test(test_deck_cylinder),
      cmocka_unit_test(test_plan_errors),    cmocka_unit_test(test_dem_def),    cmocka_unit_test(test_read_outputs),
      cmocka_unit_test(test_law_path),       cmocka_unit_test(test_rft_alpha_y),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
