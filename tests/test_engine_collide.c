/* tests/test_engine_collide.c — obstacles and container walls through ODE's
 * collision (libccd for convex pairs): a body dropped onto or driven into an
 * obstacle stops at its face, free motion is analytic without it, Coulomb
 * friction holds and slides at mu N, hulls are built right */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine.h"
#include "test_engine_fixture.h"

static const double QY[4] = {0.70710678118654752, 0, 0.70710678118654752, 0}; /* z -> x */

static bw_engine *world(double g, double dt, int container) {
  bw_engine_def d = bw_engine_default();
  d.gravity_m_s2[2] = -g;
  d.dt_s = dt;
  d.container.enabled = container;
  char err[256];
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  return e;
}

/* a horizontal capsule (axis world x), radius 1 cm, 10 cm cylinder part */
static bw_engine_body capsule_body(bw_engine *e, const double pos[3], bw_engine_shape_type type) {
  bw_engine_body_def d = bw_engine_body_default();
  d.name = "shell";
  bw_engine_mass_cylinder(0.164, 0.01, 0.1, 2, &d.mass);
  memcpy(d.pos_m, pos, sizeof d.pos_m);
  memcpy(d.quat, QY, sizeof QY);
  bw_engine_body b;
  char err[256];
  assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
  bw_engine_shape_def s = bw_engine_shape_default(type);
  s.radius_m = 0.01;
  s.length_m = 0.1;
  assert_int_equal(bw_engine_body_add_shape(e, b, &s, err, sizeof err), BW_OK);
  return b;
}

static bw_engine_obstacle add_box(bw_engine *e, const char *name, const double c[3],
                                  const double sides[3], double mu) {
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_BOX);
  o.name = name;
  memcpy(o.shape.pos_m, c, 3 * sizeof(double));
  memcpy(o.shape.sides_m, sides, 3 * sizeof(double));
  o.mu = mu;
  bw_engine_obstacle h;
  char err[256];
  assert_int_equal(bw_engine_obstacle_create(e, &o, &h, err, sizeof err), BW_OK);
  return h;
}

static double max_depth(const bw_engine *e) {
  double m = 0;
  for (int i = 0; i < bw_engine_contact_count(e); ++i) {
    bw_engine_contact c;
    bw_engine_contact_get(e, i, &c);
    m = fmax(m, c.depth_m);
  }
  return m;
}

/* dropped from 4 cm onto a box, lying and standing (capsule and cylinder
 * shapes): it comes to rest on the face, never more than 1 mm inside; the
 * contact forces carry its weight. Without the box: exact free fall. */
static void drop_onto_box(bw_engine_shape_type type) {
  const double g = 9.81, dt = 1e-4, r = 0.01, m = 0.164;
  char err[256];
  for (int with = 0; with < 2; ++with) {
    bw_engine *e = world(g, dt, 0);
    const double p0[3] = {-0.05, 0.0, 0.05};
    bw_engine_body b = capsule_body(e, p0, type);
    if (with) add_box(e, "table", (double[3]){0, 0, -0.05}, (double[3]){0.4, 0.4, 0.1}, 0.5);
    double worst = 0;
    int n = 10000;
    for (int i = 0; i < n; ++i) {
      assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
      worst = fmax(worst, max_depth(e));
    }
    bw_engine_body_state s;
    bw_engine_body_get(e, b, &s);
    if (with) {
      assert_true(worst < 1e-3);
      assert_true(worst > 0);
      assert_near(s.com_m[2], r, 1e-4);
      assert_true(fabs(s.vel_m_s[2]) < 1e-3);
      double fz = 0;
      for (int i = 0; i < bw_engine_contact_count(e); ++i) {
        bw_engine_contact c;
        bw_engine_contact_get(e, i, &c);
        assert_int_equal(c.obstacle, 0);
        assert_near(c.normal[2], 1.0, 1e-9);
        fz += c.force_n[2];
      }
      assert_near(fz / (m * g), 1.0, 1e-3);
    } else {
      /* semi-implicit Euler of free fall: z_n = z0 - g h^2 n(n+1)/2 */
      assert_near(s.com_m[2], 0.05 - g * dt * dt * n * (n + 1.0) / 2, 1e-12);
      assert_near(s.vel_m_s[2], -g * dt * n, 1e-12);
      assert_int_equal(bw_engine_contact_count(e), 0);
    }
    bw_engine_destroy(e);
  }
}
static void test_drop_capsule(void **state) {
  (void)state;
  drop_onto_box(BW_ENGINE_SHAPE_CAPSULE);
}
static void test_drop_cylinder(void **state) {
  (void)state;
  drop_onto_box(BW_ENGINE_SHAPE_CYLINDER);
}

/* driven end-on into a box face with 1 N, no gravity: it stops at the face
 * (< 1 mm inside) and the face pushes back with 1 N; without the box the
 * motion is the analytic constant acceleration */
static void test_driven_into_box(void **state) {
  (void)state;
  const double dt = 1e-4, m = 0.164, F = 1.0, face = 0.2;
  char err[256];
  for (int with = 0; with < 2; ++with) {
    bw_engine *e = world(0, dt, 0);
    bw_engine_body b = capsule_body(e, (double[3]){0, 0, 0}, BW_ENGINE_SHAPE_CAPSULE);
    if (with) add_box(e, "wall", (double[3]){face + 0.1, 0, 0}, (double[3]){0.2, 0.2, 0.2}, 0.5);
    double worst = 0;
    int n = 10000;
    for (int i = 0; i < n; ++i) {
      bw_engine_body_add_force(e, b, (double[3]){F, 0, 0}, NULL);
      assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
      worst = fmax(worst, max_depth(e));
    }
    bw_engine_body_state s;
    bw_engine_body_get(e, b, &s);
    if (with) {
      double tip = s.com_m[0] + 0.05 + 0.01;
      assert_true(worst < 1e-3);
      assert_true(tip > face && tip < face + 1e-3);
      assert_true(fabs(s.vel_m_s[0]) < 1e-3);
      double fx = 0;
      for (int i = 0; i < bw_engine_contact_count(e); ++i) {
        bw_engine_contact c;
        bw_engine_contact_get(e, i, &c);
        assert_near(c.normal[0], -1.0, 1e-9);
        fx += c.force_n[0];
      }
      assert_near(fx, -F, 1e-3);
      /* it did not drift sideways or turn */
      assert_true(fabs(s.com_m[1]) < 1e-9 && fabs(s.com_m[2]) < 1e-9);
    } else {
      double a = F / m;
      assert_near(s.com_m[0], a * dt * dt * n * (n + 1.0) / 2, 1e-12);
    }
    bw_engine_destroy(e);
  }
}

/* driven at 45 deg into a frictionless face (no gravity): the normal motion
 * stops at the face, the tangential one goes on with a = F sin45 / m */
static void test_deflect_frictionless(void **state) {
  (void)state;
  const double dt = 1e-4, m = 0.164, F = 1.0, face = 0.2, c = sqrt(0.5);
  char err[256];
  bw_engine *e = world(0, dt, 0);
  bw_engine_body b = capsule_body(e, (double[3]){0.1, 0, 0}, BW_ENGINE_SHAPE_CAPSULE);
  /* long enough in y that it does not slide off the end within 1 s (2.2 m) */
  add_box(e, "wall", (double[3]){face + 0.5, 0, 0}, (double[3]){1, 10, 2}, 0.0);
  int n = 10000, touched = -1;
  for (int i = 0; i < n; ++i) {
    bw_engine_body_add_force(e, b, (double[3]){F * c, F * c, 0}, NULL);
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    if (touched < 0 && bw_engine_contact_count(e) > 0) touched = i;
  }
  assert_true(touched > 0);
  bw_engine_body_state s;
  bw_engine_body_get(e, b, &s);
  /* tangential: free constant acceleration, unaffected by the contact */
  assert_near(s.vel_m_s[1], F * c / m * n * dt, 1e-9);
  assert_near(s.com_m[1], F * c / m * dt * dt * n * (n + 1.0) / 2, 1e-9);
  /* normal: resting against the face */
  assert_true(fabs(s.vel_m_s[0]) < 1e-3);
  double tip = s.com_m[0] + 0.06;
  assert_true(tip > face && tip < face + 1e-3);
  bw_engine_destroy(e);
}

/* Coulomb friction on a box resting on a box: below mu m g it holds (no more
 * than 1 um of creep in 0.5 s), above it slides with a = (F - mu m g)/m */
static void test_friction(void **state) {
  (void)state;
  const double g = 9.81, dt = 1e-4, m = 1.0, mu = 0.5;
  char err[256];
  const double loads[2] = {0.6 * mu * m * g, 1.4 * mu * m * g};
  for (int k = 0; k < 2; ++k) {
    bw_engine *e = world(g, dt, 0);
    bw_engine_body_def d = bw_engine_body_default();
    d.name = "block";
    bw_engine_mass_box(m, (double[3]){0.1, 0.1, 0.1}, &d.mass);
    d.pos_m[2] = 0.05 - m * g / 1e6 / 4; /* already settled on 4 corner springs */
    bw_engine_body b;
    assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
    bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_BOX);
    assert_int_equal(bw_engine_body_add_shape(e, b, &s, err, sizeof err), BW_OK);
    add_box(e, "table", (double[3]){0, 0, -0.05}, (double[3]){1, 1, 0.1}, mu);
    /* settle first, then push */
    for (int i = 0; i < 2000; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    bw_engine_body_state s0, s1;
    bw_engine_body_get(e, b, &s0);
    int n = 5000;
    for (int i = 0; i < n; ++i) {
      bw_engine_body_add_force(e, b, (double[3]){loads[k], 0, 0}, s0.com_m);
      assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    }
    bw_engine_body_get(e, b, &s1);
    if (k == 0) {
      assert_true(fabs(s1.com_m[0] - s0.com_m[0]) < 1e-6);
    } else {
      double a = (loads[k] - mu * m * g) / m;
      assert_near(s1.vel_m_s[0] / (a * n * dt), 1.0, 1e-2);
    }
    bw_engine_destroy(e);
  }
}

/* a convex hull from the corners of a cube plus an interior point and a
 * face-centre point: 6 faces (12 triangles, outward), and a sphere dropped on
 * it rests on its top face (sphere-convex through libccd) */
static void test_hull_obstacle(void **state) {
  (void)state;
  double pts[10 * 3];
  int n = 0;
  for (int i = 0; i < 8; ++i) {
    pts[3 * n] = (i & 1) ? 0.05 : -0.05;
    pts[3 * n + 1] = (i & 2) ? 0.05 : -0.05;
    pts[3 * n + 2] = (i & 4) ? 0.05 : -0.05;
    ++n;
  }
  pts[3 * n] = 0.01, pts[3 * n + 1] = 0.02, pts[3 * n + 2] = -0.01, ++n; /* inside */
  pts[3 * n] = 0.05, pts[3 * n + 1] = 0.0, pts[3 * n + 2] = 0.0, ++n;   /* on a face */
  const double g = 9.81, r = 0.02;
  bw_engine *e = world(g, 1e-4, 0);
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_HULL);
  o.name = "rock";
  o.shape.points_m = pts;
  o.shape.npoints = n;
  o.shape.pos_m[2] = -0.05;
  bw_engine_obstacle h;
  char err[256];
  assert_int_equal(bw_engine_obstacle_create(e, &o, &h, err, sizeof err), BW_OK);
  bw_engine_obstacle_info info;
  double verts[10 * 3];
  int tris[64 * 3];
  assert_int_equal(bw_engine_obstacle_describe(e, h, &info, verts, 10, tris, 64), BW_OK);
  assert_string_equal(info.name, "rock");
  assert_int_equal(info.type, BW_ENGINE_SHAPE_HULL);
  assert_int_equal(info.nvert, n);
  assert_int_equal(info.ntri, 12);
  /* every triangle faces outward: its normal points away from the centre */
  double area = 0;
  for (int t = 0; t < info.ntri; ++t) {
    const double *a = verts + 3 * tris[3 * t], *b = verts + 3 * tris[3 * t + 1],
                 *c = verts + 3 * tris[3 * t + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double nn[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    assert_true(nn[0] * a[0] + nn[1] * a[1] + nn[2] * a[2] > 0);
    area += 0.5 * sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
  }
  assert_near(area, 6 * 0.1 * 0.1, 1e-12);

  bw_engine_body_def d = bw_engine_body_default();
  d.name = "ball";
  bw_engine_mass_sphere(0.1, r, &d.mass);
  d.pos_m[0] = 0.01;
  d.pos_m[2] = 0.05;
  bw_engine_body b;
  assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
  bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_SPHERE);
  s.radius_m = r;
  assert_int_equal(bw_engine_body_add_shape(e, b, &s, err, sizeof err), BW_OK);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    worst = fmax(worst, max_depth(e));
  }
  bw_engine_body_state st;
  bw_engine_body_get(e, b, &st);
  assert_true(worst < 1e-3);
  assert_near(st.com_m[2], r, 1e-4);
  assert_near(st.com_m[0], 0.01, 1e-6);
  /* flat point sets are refused */
  double flat[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  o.shape.points_m = flat;
  o.shape.npoints = 4;
  assert_int_equal(bw_engine_obstacle_create(e, &o, &h, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "flat"));
  bw_engine_destroy(e);
}

/* a 20 x 4 x 4 cm hull plank of mass 0.2 kg at height z on a 40 x 40 cm table
 * whose top is z = 0 */
static bw_engine_body plank_on_table(bw_engine *e, double a, double z) {
  double pts[24];
  for (int i = 0; i < 8; ++i) {
    pts[3 * i] = (i & 1) ? 0.1 : -0.1;
    pts[3 * i + 1] = (i & 2) ? a : -a;
    pts[3 * i + 2] = (i & 4) ? a : -a;
  }
  bw_engine_body_def d = bw_engine_body_default();
  d.name = "plank";
  bw_engine_mass_box(0.2, (double[3]){0.2, 2 * a, 2 * a}, &d.mass);
  d.pos_m[2] = z;
  bw_engine_body b;
  char err[256];
  assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
  bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_HULL);
  s.points_m = pts;
  s.npoints = 8;
  assert_int_equal(bw_engine_body_add_shape(e, b, &s, err, sizeof err), BW_OK);
  add_box(e, "table", (double[3]){0, 0, -0.05}, (double[3]){0.4, 0.4, 0.1}, 0.5);
  return b;
}

/* a hull-shaped plank (0.2 x 0.04 x 0.04 m) dropped flat onto a box: it comes
 * to rest on several contacts carrying its weight, and then stays put (no
 * hopping between corners, no creep or yaw) */
static void test_hull_body_on_box(void **state) {
  (void)state;
  const double g = 9.81, m = 0.2, a = 0.02;
  char err[256];
  bw_engine *e = world(g, 1e-4, 0);
  bw_engine_body b = plank_on_table(e, a, 0.03);
  bw_engine_body_state s0, s1;
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    worst = fmax(worst, max_depth(e));
    if (i == 4999) bw_engine_body_get(e, b, &s0);
  }
  bw_engine_body_get(e, b, &s1);
  assert_true(worst < 1e-3);
  assert_near(s1.com_m[2], a, 1e-4);
  for (int k = 0; k < 3; ++k) assert_near(s1.com_m[k], s0.com_m[k], 1e-9);
  for (int k = 0; k < 4; ++k) assert_near(s1.quat[k], s0.quat[k], 1e-9);
  assert_true(bw_engine_contact_count(e) >= 4);
  double fz = 0;
  for (int i = 0; i < bw_engine_contact_count(e); ++i) {
    bw_engine_contact c;
    bw_engine_contact_get(e, i, &c);
    fz += c.force_n[2];
  }
  assert_near(fz / (m * g), 1.0, 1e-3);
  bw_engine_destroy(e);
}

/* a hull with a sliver: the plank continued by a plate t thick (the robot's
 * tip with a thin fin). ODE's convex geom asserts, crashes or loops on the
 * faces of nearly coincident points; the hull welds points closer than 1e-6
 * of its size and refuses faces that do not close, so every thickness either
 * builds a hull that collides like a solid or is refused as input */
static void test_hull_sliver(void **state) {
  (void)state;
  const double ts[] = {1e-13, 1e-11, 1e-9, 1e-7, 1e-6, 1e-5, 1e-4};
  for (size_t c = 0; c < sizeof ts / sizeof ts[0]; ++c) {
    const double a = 0.02, t = ts[c];
    double pts[3 * 12];
    for (int i = 0; i < 8; ++i) {
      pts[3 * i] = (i & 1) ? 0.1 : -0.1;
      pts[3 * i + 1] = (i & 2) ? a : -a;
      pts[3 * i + 2] = (i & 4) ? a : -a;
    }
    for (int i = 0; i < 4; ++i) {
      pts[3 * (8 + i)] = 0.15;
      pts[3 * (8 + i) + 1] = (i & 1) ? a : -a;
      pts[3 * (8 + i) + 2] = (i & 2) ? a : a - t;
    }
    char err[256];
    bw_engine *e = world(9.81, 1e-4, 0);
    bw_engine_body_def d = bw_engine_body_default();
    bw_engine_mass_box(0.2, (double[3]){0.25, 2 * a, 2 * a}, &d.mass);
    d.pos_m[2] = 0.03;
    bw_engine_body b;
    assert_int_equal(bw_engine_body_create(e, &d, &b, err, sizeof err), BW_OK);
    bw_engine_shape_def sh = bw_engine_shape_default(BW_ENGINE_SHAPE_HULL);
    sh.points_m = pts;
    sh.npoints = 12;
    bw_status st = bw_engine_body_add_shape(e, b, &sh, err, sizeof err);
    assert_true(st == BW_OK || st == BW_EINPUT);
    if (st == BW_OK) {
      add_box(e, "table", (double[3]){0, 0, -0.05}, (double[3]){0.4, 0.4, 0.1}, 0.5);
      for (int i = 0; i < 3000; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
      bw_engine_body_state s1;
      bw_engine_body_get(e, b, &s1);
      /* resting on the table: the plank's half height above it, give or take
       * the contact's give */
      assert_true(fabs(s1.com_m[2] - a) < 2e-3);
    } else {
      assert_non_null(strstr(err, "hull"));
    }
    bw_engine_destroy(e);
  }
}

/* a full contact buffer drops contacts and counts them: the plank resting on
 * the table has 4 corner contacts (+ its MPR contact); with max_contacts = 2
 * the step keeps 2 and counts the rest of its candidates */
static void test_contacts_dropped(void **state) {
  (void)state;
  const double a = 0.02;
  char err[256];
  for (int full = 0; full < 2; ++full) {
    bw_engine_def ed = bw_engine_default();
    ed.dt_s = 1e-4;
    if (!full) ed.max_contacts = 2;
    bw_engine *e = bw_engine_create(&ed, err, sizeof err);
    assert_non_null(e);
    plank_on_table(e, a, a - 1e-4); /* resting, slightly inside: in contact from the first step */
    assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
    int n = bw_engine_contact_count(e);
    long dropped = bw_engine_contacts_dropped(e);
    if (full) {
      assert_true(n >= 4);
      assert_true(dropped == 0);
    } else {
      assert_int_equal(n, 2);
      assert_true(dropped >= 2); /* the 4 corners at least: 2 stored, the rest counted */
      for (int i = 0; i < 100; ++i) assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
      assert_true(bw_engine_contacts_dropped(e) > dropped); /* it goes on counting */
      assert_true(bw_engine_contact_count(e) <= 2);
    }
    bw_engine_destroy(e);
  }
}

/* the container: a hull-shaped body (a cube) dropped in it lands on the floor
 * 0.8 m below the top (convex-plane contacts); a ball pushed sideways stops
 * at the +x wall. With the walls off it falls through. */
static void test_container(void **state) {
  (void)state;
  const double g = 9.81, a = 0.02;
  char err[256];
  for (int on = 0; on < 2; ++on) {
    bw_engine *e = world(g, 2e-4, on);
    double pts[8 * 3];
    for (int i = 0; i < 8; ++i) {
      pts[3 * i] = (i & 1) ? a : -a;
      pts[3 * i + 1] = (i & 2) ? a : -a;
      pts[3 * i + 2] = (i & 4) ? a : -a;
    }
    bw_engine_body_def d = bw_engine_body_default();
    d.name = "cube";
    bw_engine_mass_box(0.2, (double[3]){2 * a, 2 * a, 2 * a}, &d.mass);
    d.pos_m[2] = -0.75;
    bw_engine_body cube;
    assert_int_equal(bw_engine_body_create(e, &d, &cube, err, sizeof err), BW_OK);
    bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_HULL);
    s.points_m = pts;
    s.npoints = 8;
    assert_int_equal(bw_engine_body_add_shape(e, cube, &s, err, sizeof err), BW_OK);
    d.name = "ball";
    bw_engine_mass_sphere(0.1, a, &d.mass);
    d.pos_m[0] = 0.1;
    d.pos_m[2] = -0.8 + a;
    bw_engine_body ball;
    assert_int_equal(bw_engine_body_create(e, &d, &ball, err, sizeof err), BW_OK);
    s = bw_engine_shape_default(BW_ENGINE_SHAPE_SPHERE);
    s.radius_m = a;
    assert_int_equal(bw_engine_body_add_shape(e, ball, &s, err, sizeof err), BW_OK);
    int n = 5000, walls_seen = 0;
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      bw_engine_body_add_force(e, ball, (double[3]){0.5, 0, 0}, NULL);
      assert_int_equal(bw_engine_step(e, err, sizeof err), BW_OK);
      worst = fmax(worst, max_depth(e));
      for (int k = 0; k < bw_engine_contact_count(e); ++k) {
        bw_engine_contact c;
        bw_engine_contact_get(e, k, &c);
        if (c.obstacle == -3) walls_seen |= 2; /* +x wall */
        if (c.obstacle == -1) walls_seen |= 1; /* floor */
      }
    }
    bw_engine_body_state sc, sb;
    bw_engine_body_get(e, cube, &sc);
    bw_engine_body_get(e, ball, &sb);
    if (on) {
      assert_true(worst < 1e-3);
      assert_int_equal(walls_seen, 3);
      assert_near(sc.com_m[2], -0.8 + a, 1e-4);
      assert_near(sb.com_m[0], 0.25 - a, 1e-4);
      bw_engine_container_def c = bw_engine_container(e);
      assert_near(c.size_m[0], 0.5, 0);
      assert_near(c.size_m[1], 0.3, 0);
      assert_near(c.size_m[2], 0.8, 0);
    } else {
      assert_true(sc.com_m[2] < -0.8);
      assert_int_equal(walls_seen, 0);
    }
    bw_engine_destroy(e);
  }
}

/* a body rammed into a box with an absurd force (1e5 N on 0.16 kg) sinks
 * into it: the step reports the penetration, the time and the body */
static void test_penetration_runaway(void **state) {
  (void)state;
  bw_engine_def d = bw_engine_default();
  d.gravity_m_s2[2] = 0;
  d.max_speed_m_s = 1e6; /* let the penetration check be the one to fire */
  d.max_energy_gain_j = 1e9;
  char err[256];
  bw_engine *e = bw_engine_create(&d, err, sizeof err);
  assert_non_null(e);
  bw_engine_body b = capsule_body(e, (double[3]){0.139, 0, 0}, BW_ENGINE_SHAPE_CAPSULE);
  add_box(e, "wall", (double[3]){0.3, 0, 0}, (double[3]){0.2, 0.2, 0.2}, 0.5);
  bw_status st = BW_OK;
  int i;
  for (i = 0; i < 2000 && st == BW_OK; ++i) {
    bw_engine_body_add_force(e, b, (double[3]){1e5, 0, 0}, NULL);
    st = bw_engine_step(e, err, sizeof err);
  }
  assert_int_equal(st, BW_EDIVERGED);
  assert_non_null(strstr(err, "penetration"));
  assert_non_null(strstr(err, "'shell'"));
  assert_non_null(strstr(err, "t = "));
  bw_engine_destroy(e);
}

/* obstacles describe themselves for drawing */
static void test_obstacle_describe(void **state) {
  (void)state;
  bw_engine *e = world(0, 1e-3, 0);
  bw_engine_obstacle h = add_box(e, "brick", (double[3]){0.1, 0.2, -0.3}, (double[3]){0.05, 0.06, 0.07}, 0.3);
  bw_engine_obstacle_info info;
  assert_int_equal(bw_engine_obstacle_describe(e, h, &info, NULL, 0, NULL, 0), BW_OK);
  assert_int_equal(info.type, BW_ENGINE_SHAPE_BOX);
  assert_string_equal(info.name, "brick");
  assert_near(info.pos_m[2], -0.3, 0);
  assert_near(info.sides_m[1], 0.06, 0);
  assert_near(info.quat[0], 1, 0);
  assert_int_equal(bw_engine_obstacle_count(e), 1);
  bw_engine_obstacle bad = {5};
  assert_int_equal(bw_engine_obstacle_describe(e, bad, &info, NULL, 0, NULL, 0), BW_EINPUT);
  bw_engine_obstacle_def o = bw_engine_obstacle_default(BW_ENGINE_SHAPE_CAPSULE);
  char err[256];
  assert_int_equal(bw_engine_obstacle_create(e, &o, &h, err, sizeof err), BW_EINPUT);
  bw_engine_destroy(e);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_drop_capsule),    cmocka_unit_test(test_drop_cylinder),
      cmocka_unit_test(test_driven_into_box), cmocka_unit_test(test_friction),
      cmocka_unit_test(test_deflect_frictionless), cmocka_unit_test(test_hull_body_on_box),
      cmocka_unit_test(test_contacts_dropped), cmocka_unit_test(test_hull_sliver),
      cmocka_unit_test(test_hull_obstacle),   cmocka_unit_test(test_container),
      cmocka_unit_test(test_obstacle_describe), cmocka_unit_test(test_penetration_runaway),
  };
  return cmocka_run_group_tests(tests, engine_group_setup, engine_group_teardown);
}
