/* tests/test_media.c — the `paper` law and the kernel: exact buoyancy of closed
 * bodies, friction-bound convergence, continuity through the free surface,
 * invariance, layers, set-valued friction at rest */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "test_media_shapes.h"

static const double RHO = 1510, GAM = 0.5, G = 9.81, MU = 0.2;

typedef struct {
  bw_mesh mesh;
  bw_medium_work work;
} body;

static body body_make(shape s) {
  body b;
  char err[256];
  b.mesh = shape_mesh(&s);
  shape_free(&s);
  assert_int_equal(bw_medium_work_init(&b.work, &b.mesh, err, sizeof err), BW_OK);
  return b;
}

static void body_free(body *b) {
  bw_medium_work_free(&b->work);
  bw_mesh_free(&b->mesh);
}

static bw_medium medium_of(bw_medium_def d) {
  bw_medium m;
  char err[256];
  assert_int_equal(bw_medium_init(&m, &d, err, sizeof err), BW_OK);
  return m;
}

static bw_medium_result eval(const bw_medium *m, body *b, const bw_pose *p, const bw_twist *tw,
                             const double ref[3], double *ff) {
  bw_medium_result r;
  char err[256];
  bw_status st = bw_medium_eval(m, &b->mesh, &b->work, p, tw, ref, NULL, BW_EVAL_AXIAL, ff, &r,
                                err, sizeof err);
  if (st) fprintf(stderr, "%s\n", err);
  assert_int_equal(st, BW_OK);
  return r;
}

/* a closed body entirely buried: pressure sums to γρgV straight up, and its
 * moment about the centre of volume vanishes (exact for any closed polyhedron) */
static void check_buoyancy(shape s, double roll, double pitch, double yaw, const char *name) {
  body b = body_make(s);
  bw_medium m = medium_of(bw_medium_default());
  double size = 0;
  for (int i = 0; i < b.mesh.nvert; ++i) size = fmax(size, norm3(b.mesh.vert + 3 * i));
  double pos[3] = {0.3, -0.2, -0.2 - 2 * size};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, roll, pitch, yaw);
  double cov[3];
  pose_apply(&p, b.mesh.centre_m, cov);
  bw_medium_result r = eval(&m, &b, &p, NULL, cov, NULL);
  double fz = GAM * RHO * G * b.mesh.volume_m3;
  double ex = fabs(r.force_n[0]) / fz, ey = fabs(r.force_n[1]) / fz,
         ez = fabs(r.force_n[2] - fz) / fz;
  double em = norm3(r.moment_nm) / (fz * size);
  printf("  %-14s V=%.6e m^3 facets=%d  |dF|/F = %.1e %.1e %.1e  |M|/(F L) = %.1e\n", name,
         b.mesh.volume_m3, b.mesh.nfacet, ex, ey, ez, em);
  assert_true(ex < 1e-12 && ey < 1e-12 && ez < 1e-12);
  assert_true(em < 1e-12);
  /* buried volume from the same integral, and no friction at rest */
  assert_true(fabs(r.buried_volume_m3 - b.mesh.volume_m3) < 1e-12 * b.mesh.volume_m3);
  assert_true(fabs(r.buried_area_m2 - b.mesh.area_m2) < 1e-12 * b.mesh.area_m2);
  for (int k = 0; k < 3; ++k) assert_true(r.force_n[k] == r.pressure_force_n[k]);
  body_free(&b);
}

static void test_buoyancy_closed_bodies(void **state) {
  (void)state;
  check_buoyancy(shape_box(0.025, 0.025, 0.025), 0, 0, 0, "cube");
  check_buoyancy(shape_box(0.05, 0.02, 0.01), 0.4, -0.7, 1.1, "tilted box");
  check_buoyancy(shape_cylinder(0.016, 0.2, 48, 1.2), 0.2, 0.5, -0.3, "bevel cylinder");
  check_buoyancy(shape_blob(0.03, 3, 0.25, 7), 0.9, 0.1, 2.0, "random blob");
}

/* a mesh that is not closed gets no such identity: the test can fail */
static void test_buoyancy_needs_closed(void **state) {
  (void)state;
  shape s = shape_box(0.025, 0.025, 0.025);
  s.nt -= 1; /* drop one triangle */
  body b = body_make(s);
  bw_medium m = medium_of(bw_medium_default());
  double pos[3] = {0, 0, -0.2}, ref[3] = {0, 0, -0.2};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  bw_medium_result r = eval(&m, &b, &p, NULL, ref, NULL);
  double fz = GAM * RHO * G * 0.05 * 0.05 * 0.05;
  double dev[3] = {r.force_n[0], r.force_n[1], r.force_n[2] - fz};
  assert_true(norm3(dev) > 1e-3 * fz);
  body_free(&b);
}

/* friction bound of a horizontal flat-ended cylinder, axis depth d:
 * μ γρg d (2πRL + 2πR²); the polygonal mesh converges at second order */
static void test_cylinder_friction_bound_order(void **state) {
  (void)state;
  const double R = 0.016, L = 0.2, d = 0.1;
  const double exact = MU * GAM * RHO * G * d * (2 * BW_PI * R * L + 2 * BW_PI * R * R);
  bw_medium m = medium_of(bw_medium_default());
  double errs[6];
  int ns[6] = {8, 16, 32, 64, 128, 256};
  for (int k = 0; k < 6; ++k) {
    body b = body_make(shape_cylinder(R, L, ns[k], 0));
    double pos[3] = {0, 0, -d};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0.3, 0, 0.7); /* roll about the axis, yaw: still horizontal */
    bw_medium_result r = eval(&m, &b, &p, NULL, pos, NULL);
    errs[k] = fabs(r.friction_bound_n - exact) / exact;
    /* the polygon prism's bound is known in closed form too */
    int n = ns[k];
    double poly = MU * GAM * RHO * G * d *
                  (n * 2 * R * sin(BW_PI / n) * L + n * R * R * sin(2 * BW_PI / n));
    assert_true(fabs(r.friction_bound_n - poly) < 1e-12 * poly);
    assert_true(r.axial_fwd_n == r.friction_bound_n && r.axial_back_n == r.friction_bound_n);
    if (k > 0) {
      double order = log2(errs[k - 1] / errs[k]);
      printf("  n = %3d  rel. error %.3e  order %.3f\n", n, errs[k], order);
      assert_true(fabs(order - 2) < 0.2);
    }
    body_free(&b);
  }
}

/* raising a tilted cube through the surface in 1 µm steps: the force follows
 * γρg V_buried with no jump beyond the expected increment */
static void test_continuity_through_surface(void **state) {
  (void)state;
  const double a = 0.04, dz = 1e-6;
  body b = body_make(shape_box(a / 2, a / 2, a / 2));
  bw_medium m = medium_of(bw_medium_default());
  const double k = GAM * RHO * G;
  /* the largest cross-section of a cube is sqrt(2) a², its area is 6 a² */
  const double df_max = k * sqrt(2.0) * a * a * dz + 1e-9;
  const double db_max = MU * k * 6 * a * a * dz + 1e-9;
  bw_twist tw = {{0.01, -0.02, 0.005}, {0.3, 0.1, -0.2}};
  double prev[3] = {0}, prevb = 0, maxjump = 0;
  /* from fully buried to fully out: the half-diagonal is 0.866 a */
  int nsteps = (int)(1.8 * a / dz), clipped = 0;
  for (int i = 0; i <= nsteps; ++i) {
    double pos[3] = {0.01, 0.02, -0.9 * a + i * dz};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0.5, 0.35, 0.2);
    bw_medium_result r = eval(&m, &b, &p, &tw, pos, NULL);
    clipped += r.nclipped > 0;
    /* Archimedes holds for partial burial too: the cut face carries no stress */
    assert_true(fabs(r.pressure_force_n[2] - k * r.buried_volume_m3) < 1e-12 * k * a * a * a);
    assert_true(fabs(r.pressure_force_n[0]) < 1e-12 * k * a * a * a);
    if (i == 0) assert_true(fabs(r.buried_volume_m3 - a * a * a) < 1e-15);
    if (i == nsteps) assert_true(r.buried_volume_m3 == 0 && r.friction_bound_n == 0);
    if (i > 0) {
      double j[3] = {r.pressure_force_n[0] - prev[0], r.pressure_force_n[1] - prev[1],
                     r.pressure_force_n[2] - prev[2]};
      maxjump = fmax(maxjump, norm3(j));
      assert_true(norm3(j) <= df_max);
      assert_true(fabs(r.friction_bound_n - prevb) <= db_max);
    }
    for (int c = 0; c < 3; ++c) prev[c] = r.pressure_force_n[c];
    prevb = r.friction_bound_n;
  }
  printf("  %d steps, %d with clipping, largest step %.3e N (bound %.3e N)\n", nsteps, clipped,
         maxjump, df_max);
  assert_true(clipped > nsteps / 2);
  body_free(&b);
}

/* an axis-aligned cube: buried volume a² h at every height, exact */
static void test_cube_partial_volume(void **state) {
  (void)state;
  const double a = 0.05;
  body b = body_make(shape_box(a / 2, a / 2, a / 2));
  bw_medium m = medium_of(bw_medium_default());
  for (int i = 0; i <= 20; ++i) {
    double h = a * i / 20.0; /* buried height */
    double pos[3] = {0, 0, a / 2 - h};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0, 0, 0);
    bw_medium_result r = eval(&m, &b, &p, NULL, pos, NULL);
    double v = a * a * h;
    assert_true(fabs(r.buried_volume_m3 - v) <= 1e-13 * a * a * a);
    assert_true(fabs(r.force_n[2] - GAM * RHO * G * v) <= 1e-12 * GAM * RHO * G * a * a * a);
    /* bottom a²·γρgh + four sides a·h·γρg h/2, times μ */
    double bound = MU * GAM * RHO * G * (a * a * h + 4 * a * h * h / 2);
    assert_true(fabs(r.friction_bound_n - bound) <= 1e-12 * MU * GAM * RHO * G * a * a * a);
  }
  body_free(&b);
}

static void rotz(double c, double s, const double in[3], double out[3]) {
  out[0] = c * in[0] - s * in[1];
  out[1] = s * in[0] + c * in[1];
  out[2] = in[2];
}

/* translating horizontally and rotating about the vertical rotates the wrench */
static void check_invariance(bw_medium_law law) {
  bw_medium_def d = bw_medium_default();
  d.law = law;
  bw_medium m = medium_of(d);
  body b = body_make(shape_blob(0.03, 2, 0.2, 11));
  double pos[3] = {0.1, 0.2, -0.01}; /* partly buried: the clipping path is in play */
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0.3, -0.4, 0.5);
  bw_twist tw = {{0.02, -0.01, -0.03}, {0.5, -0.2, 0.3}};
  double ref[3] = {0.12, 0.19, -0.02};
  bw_medium_result r0 = eval(&m, &b, &p, &tw, ref, NULL);
  assert_true(r0.nclipped > 0);
  const double yaw = 0.77, c = cos(yaw), s = sin(yaw), t[2] = {-0.35, 1.7};
  bw_pose q;
  double qp[3];
  rotz(c, s, p.pos_m, qp);
  qp[0] += t[0];
  qp[1] += t[1];
  for (int col = 0; col < 3; ++col) {
    double in[3] = {p.rot[col], p.rot[3 + col], p.rot[6 + col]}, o[3];
    rotz(c, s, in, o);
    q.rot[col] = o[0];
    q.rot[3 + col] = o[1];
    q.rot[6 + col] = o[2];
  }
  memcpy(q.pos_m, qp, sizeof qp);
  bw_twist tq;
  rotz(c, s, tw.v_m_s, tq.v_m_s);
  rotz(c, s, tw.w_rad_s, tq.w_rad_s);
  double rq[3];
  rotz(c, s, ref, rq);
  rq[0] += t[0];
  rq[1] += t[1];
  bw_medium_result r1 = eval(&m, &b, &q, &tq, rq, NULL);
  double fe[3], me[3];
  rotz(c, s, r0.force_n, fe);
  rotz(c, s, r0.moment_nm, me);
  double fs = norm3(r0.force_n), ms = norm3(r0.moment_nm);
  for (int k = 0; k < 3; ++k) {
    assert_true(fabs(r1.force_n[k] - fe[k]) <= 1e-12 * fs);
    assert_true(fabs(r1.moment_nm[k] - me[k]) <= 1e-12 * ms);
  }
  assert_true(fabs(r1.buried_area_m2 - r0.buried_area_m2) <= 1e-12 * r0.buried_area_m2);
  assert_true(fs > 0 && ms > 0);
  body_free(&b);
}

static void test_invariance_paper(void **state) {
  (void)state;
  check_invariance(BW_LAW_PAPER);
}

static void test_invariance_rft(void **state) {
  (void)state;
  check_invariance(BW_LAW_RFT);
}

/* friction is set-valued at rest; when sliding along the axis it opposes the
 * motion with the bound of the shaft (the caps slide normal to themselves) */
static void test_friction_at_rest_and_sliding(void **state) {
  (void)state;
  const double R = 0.016, L = 0.2, d = 0.05;
  const int n = 32;
  body b = body_make(shape_cylinder(R, L, n, 0));
  bw_medium m = medium_of(bw_medium_default());
  double pos[3] = {0, 0, -d};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0.4);
  double e[3] = {p.rot[0], p.rot[3], p.rot[6]};
  bw_medium_result r0 = eval(&m, &b, &p, NULL, pos, NULL);
  bw_twist tw = {{0.01 * e[0], 0.01 * e[1], 0.01 * e[2]}, {0, 0, 0}};
  bw_medium_result r1 = eval(&m, &b, &p, &tw, pos, NULL);
  double shaft = MU * GAM * RHO * G * d * n * 2 * R * sin(BW_PI / n) * L;
  double fe = (r1.force_n[0] - r1.pressure_force_n[0]) * e[0] +
              (r1.force_n[1] - r1.pressure_force_n[1]) * e[1] +
              (r1.force_n[2] - r1.pressure_force_n[2]) * e[2];
  printf("  sliding friction %.15g N, shaft bound %.15g N\n", fe, shaft);
  assert_true(fabs(fe + shaft) < 1e-12 * shaft);
  for (int k = 0; k < 3; ++k) {
    assert_true(r0.force_n[k] == r0.pressure_force_n[k]);
    assert_true(fabs(r1.pressure_force_n[k] - r0.pressure_force_n[k]) < 1e-12 * r0.friction_bound_n);
  }
  assert_true(r0.friction_bound_n > shaft);
  body_free(&b);
}

/* layers: an axis-aligned box spanning a layer top, against the piecewise
 * integral of S(d) = ∫ γρg dz and μ(d) done by hand */
static void test_layers_exact(void **state) {
  (void)state;
  bw_medium_def d = bw_medium_default();
  d.nlayer = 2;
  d.layer[0] = (bw_medium_layer){0.05, 1800, 0.8, 0.35, 0.2};
  d.layer[1] = (bw_medium_layer){0.08, 1600, 0.3, 0.1, 0.2};
  bw_medium m = medium_of(d);
  const double k0 = 0.5 * 1510 * G, k1 = 0.8 * 1800 * G, k2 = 0.3 * 1600 * G;
  /* S(d) and ∫ μ S dd by hand */
  double S[3] = {0}, Sd;
  (void)S;
  const double hx = 0.03, hy = 0.02, hz = 0.03, zc = -0.06; /* depths 0.03 .. 0.09 */
  body b = body_make(shape_box(hx, hy, hz));
  double pos[3] = {0, 0, zc};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  bw_medium_result r = eval(&m, &b, &p, NULL, pos, NULL);
#define SFUN(dd) ((dd) <= 0.05 ? k0 * (dd) : (dd) <= 0.08 ? k0 * 0.05 + k1 * ((dd)-0.05) \
                                 : k0 * 0.05 + k1 * 0.03 + k2 * ((dd)-0.08))
  double dtop = -(zc + hz), dbot = -(zc - hz);
  double fz = 4 * hx * hy * (SFUN(dbot) - SFUN(dtop));
  assert_true(fabs(r.force_n[2] - fz) < 1e-12 * fz);
  /* ∫ μ(d) S(d) dd over [dtop, dbot], piecewise: S linear, so the midpoint rule
   * on each piece is exact */
  double cuts[4] = {dtop, 0.05, 0.08, dbot}, mus[3] = {0.2, 0.35, 0.1}, side = 0;
  for (int i = 0; i < 3; ++i) {
    double lo = cuts[i], hi = cuts[i + 1], mid = 0.5 * (lo + hi);
    Sd = SFUN(mid);
    side += mus[i] * Sd * (hi - lo);
  }
#undef SFUN
  double bound = 0.1 * 4 * hx * hy * (k0 * 0.05 + k1 * 0.03 + k2 * (dbot - 0.08)) +
                 0.2 * 4 * hx * hy * k0 * dtop + 2 * (2 * hx + 2 * hy) * side;
  assert_true(fabs(r.friction_bound_n - bound) < 1e-12 * bound);
  assert_true(r.nclipped > 0);
  body_free(&b);
}

/* two independent integrations agree: a layer top with the same properties
 * as the layer above changes nothing physically, but sends every facet it
 * cuts through exact slab clipping instead of the vectorised centroid path */
static void check_split_agrees(bw_medium_law law, int overburden) {
  bw_medium_def d = bw_medium_default();
  d.law = law;
  if (overburden) d.rft_overburden = 0.0115, d.rft_overburden_nz = 0.0101;
  bw_medium m0 = medium_of(d);
  d.nlayer = 1;
  d.layer[0] = (bw_medium_layer){0.1, d.density_kg_m3, d.gamma, d.friction, d.rft_zeta};
  bw_medium m1 = medium_of(d);
  body b = body_make(shape_blob(0.03, 3, 0.2, 3));
  double pos[3] = {0.01, 0.02, -0.1};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0.2, 0.4, 0.6);
  bw_twist tw = {{0.02, 0.01, -0.03}, {0, 0, 0}};
  double ref[3] = {0, 0, -0.09};
  bw_medium_result r0 = eval(&m0, &b, &p, &tw, ref, NULL);
  bw_medium_result r1 = eval(&m1, &b, &p, &tw, ref, NULL);
  assert_int_equal(r0.nclipped, 0);
  assert_true(r1.nclipped > 50);
  double fs = norm3(r0.force_n), ms = norm3(r0.moment_nm);
  for (int k = 0; k < 3; ++k) {
    assert_true(fabs(r1.force_n[k] - r0.force_n[k]) < 1e-12 * fs);
    assert_true(fabs(r1.moment_nm[k] - r0.moment_nm[k]) < 1e-12 * ms);
  }
  assert_true(fabs(r1.friction_bound_n - r0.friction_bound_n) <= 1e-12 * r0.friction_bound_n);
  assert_true(fabs(r1.buried_volume_m3 - r0.buried_volume_m3) < 1e-12 * r0.buried_volume_m3);
  body_free(&b);
}

static void test_clipped_and_fast_paths_agree(void **state) {
  (void)state;
  check_split_agrees(BW_LAW_PAPER, 0);
  check_split_agrees(BW_LAW_RFT, 0);
  check_split_agrees(BW_LAW_RFT, 1); /* the overburden on the faces not led */
}

/* same inputs, same bytes: two threads with their own workspaces reproduce a
 * serial evaluation bit for bit (no hidden shared state in the kernel) */
typedef struct {
  const bw_medium *m;
  const bw_mesh *mesh;
  bw_pose pose;
  bw_twist tw;
  bw_medium_result r[20];
  int ok;
} det_job;

static void *det_run(void *arg) {
  det_job *j = arg;
  bw_medium_work w;
  char err[128];
  j->ok = bw_medium_work_init(&w, j->mesh, err, sizeof err) == BW_OK;
  for (int i = 0; i < 20 && j->ok; ++i) {
    bw_pose p = j->pose;
    p.pos_m[2] += 0.001 * i; /* rises through the surface */
    j->ok = bw_medium_eval(j->m, j->mesh, &w, &p, &j->tw, j->pose.pos_m, NULL, BW_EVAL_AXIAL,
                           NULL, &j->r[i], err, sizeof err) == BW_OK;
  }
  bw_medium_work_free(&w);
  return NULL;
}

static void test_deterministic_across_threads(void **state) {
  (void)state;
  for (int law = 0; law < 2; ++law) {
    bw_medium_def d = bw_medium_default();
    d.law = law ? BW_LAW_RFT : BW_LAW_PAPER;
    bw_medium m = medium_of(d);
    body b = body_make(shape_blob(0.03, 3, 0.2, 21));
    double pos[3] = {0, 0, -0.02};
    det_job serial;
    memset(&serial, 0, sizeof serial);
    serial.m = &m;
    serial.mesh = &b.mesh;
    bw_twist tw = {{0.01, 0.02, -0.01}, {0.2, 0.1, 0.3}};
    serial.tw = tw;
    bw_pose_from_rpy(&serial.pose, pos, 0.3, 0.2, 0.1);
    det_job par[2] = {serial, serial};
    det_run(&serial);
    pthread_t th[2];
    for (int t = 0; t < 2; ++t) assert_int_equal(pthread_create(&th[t], NULL, det_run, &par[t]), 0);
    for (int t = 0; t < 2; ++t) pthread_join(th[t], NULL);
    assert_true(serial.ok && par[0].ok && par[1].ok);
    for (int t = 0; t < 2; ++t)
      assert_memory_equal(serial.r, par[t].r, sizeof serial.r);
    body_free(&b);
  }
}

/* several twists in one pass give each twist's lone evaluation bit for bit:
 * both laws, fully and partly buried, with layers (the per-facet re-check),
 * in disturbed soil (the factor queried once per facet), and the axial
 * probes of BW_EVAL_AXIAL against lone evaluations at ±e */
static void check_twists_match(bw_medium_def d, bw_disturbed *map, double depth) {
  bw_medium m = medium_of(d);
  body b = body_make(shape_blob(0.03, 3, 0.2, 7));
  double pos[3] = {0.01, -0.02, depth};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0.3, -0.2, 0.5);
  double ref[3] = {0.0, -0.01, depth + 0.005};
  bw_twist tw[5] = {{{0.02, 0.01, -0.03}, {0, 0, 0}},
                    {{p.rot[0], p.rot[3], p.rot[6]}, {0, 0, 0}},
                    {{0, 0, 0}, {0.3, -0.2, 0.1}},
                    {{0, 0, 0}, {0, 0, 0}},
                    {{-0.01, 0.04, 0.002}, {1.5, 0.2, -0.7}}};
  bw_medium_result multi[5], one;
  char err[256];
  assert_int_equal(bw_medium_eval_twists(&m, &b.mesh, &b.work, &p, 5, tw, ref, map, multi, err,
                                         sizeof err),
                   BW_OK);
  for (int t = 0; t < 5; ++t) {
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tw[t], ref, map, 0, NULL, &one,
                                    err, sizeof err),
                     BW_OK);
    assert_memory_equal(&one, &multi[t], sizeof one);
    /* with facet forces kept the fast path runs every facet through the
     * fused loop (rft: no leading-facet selection): the same sums */
    double *ff = malloc(sizeof(double) * 3 * (size_t)b.mesh.nfacet);
    assert_non_null(ff);
    bw_medium_result withff;
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tw[t], ref, map, 0, ff, &withff,
                                    err, sizeof err),
                     BW_OK);
    assert_memory_equal(&one, &withff, sizeof one);
    free(ff);
  }
  if (d.law == BW_LAW_RFT) {
    /* BW_EVAL_AXIAL: the ±e wrenches are those of lone evaluations */
    bw_medium_result ax, fwd, back;
    double e[3] = {p.rot[0], p.rot[3], p.rot[6]};
    bw_twist tf = {{e[0], e[1], e[2]}, {0, 0, 0}}, tb = {{-e[0], -e[1], -e[2]}, {0, 0, 0}};
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tw[4], ref, map, BW_EVAL_AXIAL,
                                    NULL, &ax, err, sizeof err),
                     BW_OK);
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tf, ref, map, 0, NULL, &fwd, err,
                                    sizeof err),
                     BW_OK);
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tb, ref, map, 0, NULL, &back, err,
                                    sizeof err),
                     BW_OK);
    /* the same with the facet forces kept (the twists then go through the
     * per-facet terms, a different loop) */
    bw_medium_result axff;
    double *ff = malloc(sizeof(double) * 3 * (size_t)b.mesh.nfacet);
    assert_non_null(ff);
    assert_int_equal(bw_medium_eval(&m, &b.mesh, &b.work, &p, &tw[4], ref, map, BW_EVAL_AXIAL,
                                    ff, &axff, err, sizeof err),
                     BW_OK);
    free(ff);
    assert_memory_equal(&ax, &axff, sizeof ax);
    assert_memory_equal(ax.force_n, multi[4].force_n, sizeof ax.force_n);
    assert_memory_equal(ax.axial_fwd_force_n, fwd.force_n, sizeof fwd.force_n);
    assert_memory_equal(ax.axial_back_force_n, back.force_n, sizeof back.force_n);
    assert_memory_equal(ax.axial_fwd_moment_nm, fwd.moment_nm, sizeof fwd.moment_nm);
    assert_memory_equal(ax.axial_back_moment_nm, back.moment_nm, sizeof back.moment_nm);
  }
  /* partly buried: the clipped path is exercised */
  if (depth > -0.03) assert_true(multi[0].nclipped > 0);
  assert_int_equal(bw_medium_eval_twists(&m, &b.mesh, &b.work, &p, 0, tw, ref, map, multi, err,
                                         sizeof err),
                   BW_EINPUT);
  assert_int_equal(bw_medium_eval_twists(&m, &b.mesh, &b.work, &p, BW_MEDIUM_MAX_TWISTS + 1, tw,
                                         ref, map, multi, err, sizeof err),
                   BW_EINPUT);
  tw[2].w_rad_s[1] = NAN;
  assert_int_equal(bw_medium_eval_twists(&m, &b.mesh, &b.work, &p, 5, tw, ref, map, multi, err,
                                         sizeof err),
                   BW_EINPUT);
  body_free(&b);
}

static void test_twists_match_single(void **state) {
  (void)state;
  bw_disturbed *map;
  char err[256];
  assert_int_equal(bw_disturbed_create(0.004, &map, err, sizeof err), BW_OK);
  bw_disturbed_body cyl = {0.02, 0.05, NULL};
  bw_pose mp;
  double mpos[3] = {-0.02, -0.02, -0.02};
  bw_pose_from_rpy(&mp, mpos, 0, 0, 0.4);
  assert_int_equal(bw_disturbed_track(map, &cyl, &mp, NULL, err, sizeof err), BW_OK);
  /* and a column down to the deeper pose */
  bw_pose mq = mp;
  mq.pos_m[2] = -0.1;
  assert_int_equal(bw_disturbed_sweep(map, &cyl, &mp, &mq, NULL, err, sizeof err), BW_OK);
  for (int law = 0; law < 2; ++law)
    for (int cfg = 0; cfg < 5; ++cfg) {
      bw_medium_def d = bw_medium_default();
      d.law = law ? BW_LAW_RFT : BW_LAW_PAPER;
      /* 3, 4: the overburden on the faces not led, without and with a layer */
      if (cfg >= 3) d.rft_overburden = 0.0115, d.rft_overburden_nz = 0.0101, d.rft_smooth_rad = 0.05;
      if (cfg == 1 || cfg == 4) {
        d.nlayer = 1;
        d.layer[0] = (bw_medium_layer){0.095, 1800, 0.8, 0.35, 0.7};
      }
      if (cfg == 2) d.disturbed_factor = 0.5;
      check_twists_match(d, cfg == 2 ? map : NULL, -0.1);
      check_twists_match(d, cfg == 2 ? map : NULL, -0.01);
    }
  bw_disturbed_free(map);
}

static void test_def_validation(void **state) {
  (void)state;
  char err[256];
  bw_medium m;
  bw_medium_def d = bw_medium_default();
  assert_int_equal(bw_medium_init(&m, &d, err, sizeof err), BW_OK);
  d.density_kg_m3 = -1;
  assert_int_equal(bw_medium_init(&m, &d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.density_kg_m3"));
  d = bw_medium_default();
  d.nlayer = 2;
  d.layer[0] = (bw_medium_layer){0.05, 1500, 0.5, 0.2, 0.1};
  d.layer[1] = (bw_medium_layer){0.04, 1500, 0.5, 0.2, 0.1};
  assert_int_equal(bw_medium_init(&m, &d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.layer[1].top_depth_m"));
  bw_medium_law law;
  assert_int_equal(bw_medium_law_parse("rft", &law, err, sizeof err), BW_OK);
  assert_int_equal(law, BW_LAW_RFT);
  assert_string_equal(bw_medium_law_name(BW_LAW_PAPER), "paper");
  assert_int_equal(bw_medium_law_parse("mud", &law, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.law = mud"));
  /* a workspace made for a smaller mesh is refused, not overrun */
  body small = body_make(shape_box(0.01, 0.01, 0.01)), big = body_make(shape_blob(0.01, 2, 0, 1));
  bw_medium_result r;
  double pos[3] = {0, 0, -0.1};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  m = medium_of(bw_medium_default());
  assert_int_equal(bw_medium_eval(&m, &big.mesh, &small.work, &p, NULL, pos, NULL, 0, NULL, &r,
                                  err, sizeof err),
                   BW_EINPUT);
  assert_non_null(strstr(err, "workspace"));
  body_free(&small);
  body_free(&big);
}

/* the quaternion and roll-pitch-yaw constructors agree */
static void test_pose_constructors(void **state) {
  (void)state;
  char err[128];
  double pos[3] = {1, 2, 3}, ang = 0.7, ax[3] = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)};
  double q[4] = {2 * cos(ang / 2), 2 * sin(ang / 2) * ax[0], 2 * sin(ang / 2) * ax[1],
                 2 * sin(ang / 2) * ax[2]}; /* not unit: normalised inside */
  bw_pose a, b;
  assert_int_equal(bw_pose_from_quat(&a, pos, q, err, sizeof err), BW_OK);
  double qz[4] = {cos(0.35), 0, 0, sin(0.35)};
  assert_int_equal(bw_pose_from_quat(&b, pos, qz, err, sizeof err), BW_OK);
  bw_pose c;
  bw_pose_from_rpy(&c, pos, 0, 0, 0.7);
  for (int i = 0; i < 9; ++i) assert_true(fabs(b.rot[i] - c.rot[i]) < 1e-15);
  /* the rotation axis is fixed by a */
  double w[3];
  bw_pose a0 = a;
  memset(a0.pos_m, 0, sizeof a0.pos_m);
  pose_apply(&a0, ax, w);
  for (int i = 0; i < 3; ++i) assert_true(fabs(w[i] - ax[i]) < 1e-15);
  double q0[4] = {0, 0, 0, 0};
  assert_int_equal(bw_pose_from_quat(&a, pos, q0, err, sizeof err), BW_EINPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_buoyancy_closed_bodies),
      cmocka_unit_test(test_buoyancy_needs_closed),
      cmocka_unit_test(test_cylinder_friction_bound_order),
      cmocka_unit_test(test_continuity_through_surface),
      cmocka_unit_test(test_cube_partial_volume),
      cmocka_unit_test(test_invariance_paper),
      cmocka_unit_test(test_invariance_rft),
      cmocka_unit_test(test_friction_at_rest_and_sliding),
      cmocka_unit_test(test_layers_exact),
      cmocka_unit_test(test_clipped_and_fast_paths_agree),
      cmocka_unit_test(test_deterministic_across_threads),
      cmocka_unit_test(test_twists_match_single),
      cmocka_unit_test(test_def_validation),
      cmocka_unit_test(test_pose_constructors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
