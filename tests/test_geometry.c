/* tests/test_geometry.c — the robot mesh: closed and consistently oriented,
 * outward normals, volume and area against the analytic shape and their
 * convergence, and mass properties against analytic cylinders. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "robot.h"


static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

static void tri_normal(const bw_robot_surface *s, int t, double n[3], double c[3]) {
  const double *p = s->vert + 3 * s->tri[3 * t], *q = s->vert + 3 * s->tri[3 * t + 1],
               *r = s->vert + 3 * s->tri[3 * t + 2];
  double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  n[0] = e1[1] * e2[2] - e1[2] * e2[1];
  n[1] = e1[2] * e2[0] - e1[0] * e2[2];
  n[2] = e1[0] * e2[1] - e1[1] * e2[0];
  for (int k = 0; k < 3; ++k) c[k] = (p[k] + q[k] + r[k]) / 3.0;
}

/* every undirected edge used by exactly two triangles, once in each direction;
 * Euler characteristic 2 (a closed surface of genus 0); no tiny facets;
 * returns the longest edge */
static double check_closed(const bw_robot_surface *s, double h) {
  size_t ne = (size_t)3 * s->ntri;
  uint64_t *key = malloc(ne * sizeof *key);
  assert_non_null(key);
  for (int t = 0; t < s->ntri; ++t)
    for (int e = 0; e < 3; ++e) {
      uint64_t a = (uint64_t)s->tri[3 * t + e], b = (uint64_t)s->tri[3 * t + (e + 1) % 3];
      assert_true(a != b);
      uint64_t lo = a < b ? a : b, hi = a < b ? b : a;
      key[3 * t + e] = ((lo * (uint64_t)s->nvert + hi) << 1) | (a < b ? 1u : 0u);
    }
  qsort(key, ne, sizeof *key, cmp_u64);
  size_t nedge = 0;
  for (size_t i = 0; i < ne;) {
    size_t j = i;
    while (j < ne && (key[j] >> 1) == (key[i] >> 1)) ++j;
    assert_int_equal(j - i, 2);                 /* exactly two facets */
    assert_int_equal(key[i] & 1u, 0u);          /* one each way: opposite orientation */
    assert_int_equal(key[i + 1] & 1u, 1u);
    ++nedge;
    i = j;
  }
  free(key);
  assert_int_equal((long)s->nvert - (long)nedge + (long)s->ntri, 2);
  double emax = 0.0;
  for (int t = 0; t < s->ntri; ++t) {
    double n[3], c[3];
    tri_normal(s, t, n, c);
    assert_true(0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) > 1e-3 * h * h);
    for (int e = 0; e < 3; ++e) {
      const double *p = s->vert + 3 * s->tri[3 * t + e],
                   *q = s->vert + 3 * s->tri[3 * t + (e + 1) % 3];
      emax = fmax(emax, sqrt(pow(p[0] - q[0], 2) + pow(p[1] - q[1], 2) + pow(p[2] - q[2], 2)));
    }
  }
  return emax;
}

/* both parts are convex: each facet's normal points away from the part's centroid */
static void check_outward(const bw_robot_surface *s) {
  double V;
  bw_robot_surface_measure(s, &V, NULL);
  assert_true(V > 0);
  double c0[3] = {0, 0, 0};
  for (int v = 0; v < s->nvert; ++v)
    for (int k = 0; k < 3; ++k) c0[k] += s->vert[3 * v + k] / s->nvert;
  for (int t = 0; t < s->ntri; ++t) {
    double n[3], c[3];
    tri_normal(s, t, n, c);
    double d = n[0] * (c[0] - c0[0]) + n[1] * (c[1] - c0[1]) + n[2] * (c[2] - c0[2]);
    assert_true(d > 0);
  }
}

static void test_mesh_closed_outward(void **state) {
  (void)state;
  const double edges[3] = {0.004, 0.002, 0.0013};
  for (int c = 0; c < 3; ++c) {
    bw_robot_geometry_def d = bw_robot_geometry_default();
    d.mesh_edge_m = edges[c];
    bw_robot_mesh m;
    char err[256];
    assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_OK);
    assert_int_equal(m.part[BW_ROBOT_PART_FIN].nvert, 0); /* off by default */
    for (int p = 0; p < BW_ROBOT_PART_FIN; ++p) {
      double emax = check_closed(&m.part[p], d.mesh_edge_m);
      /* the longest edges are the diagonals of the side's h x h quads */
      assert_true(emax < 1.42 * d.mesh_edge_m);
      check_outward(&m.part[p]);
    }
    bw_robot_mesh_free(&m);
  }
}

/* body-frame convention: sharp point at (length, +R, 0); the bevel face looks
 * toward -y and forward */
static void test_mesh_convention(void **state) {
  (void)state;
  bw_robot_geometry_def d = bw_robot_geometry_default();
  bw_robot_mesh m;
  assert_int_equal(bw_robot_mesh_build(&d, &m, NULL, 0), BW_OK);
  const bw_robot_surface *tip = &m.part[BW_ROBOT_PART_TIP];
  int imax = 0;
  for (int v = 0; v < tip->nvert; ++v)
    if (tip->vert[3 * v] > tip->vert[3 * imax]) imax = v;
  assert_true(fabs(tip->vert[3 * imax] - d.length_m) < 1e-15);
  assert_true(fabs(tip->vert[3 * imax + 1] - d.radius_m) < 1e-15);
  assert_true(fabs(tip->vert[3 * imax + 2]) < 1e-15);
  /* facets on the bevel plane have the normal (sin a, -cos a, 0) */
  bw_robot_dims dm = bw_robot_geometry_dims(&d);
  double a = d.bevel_angle_rad, nface = 0, area_face = 0;
  for (int t = 0; t < tip->ntri; ++t) {
    double n[3], c[3];
    tri_normal(tip, t, n, c);
    double on_plane = c[0] - dm.heel_x_m - 0.5 * dm.bevel_len_m * (c[1] / d.radius_m + 1.0);
    if (fabs(on_plane) > 1e-12) continue;
    double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    assert_true(fabs(n[0] / nn - sin(a)) < 1e-9 && fabs(n[1] / nn + cos(a)) < 1e-9);
    ++nface;
    area_face += 0.5 * nn;
  }
  assert_true(nface > 100);
  /* seen along x the face tiles the rim's n-gon exactly: no overlaps, no gaps */
  int nrim = 0;
  for (int v = 0; v < tip->nvert; ++v)
    if (tip->vert[3 * v] == dm.shell_len_m &&
        fabs(hypot(tip->vert[3 * v + 1], tip->vert[3 * v + 2]) - d.radius_m) < 1e-15)
      ++nrim;
  double proj = 0.0;
  for (int t = 0; t < tip->ntri; ++t) {
    double n[3], c[3];
    tri_normal(tip, t, n, c);
    if (fabs(c[0] - dm.heel_x_m - 0.5 * dm.bevel_len_m * (c[1] / d.radius_m + 1.0)) < 1e-12)
      proj += 0.5 * n[0];
  }
  double ngon = 0.5 * nrim * d.radius_m * d.radius_m * sin(2.0 * BW_PI / nrim);
  assert_true(fabs(proj / ngon - 1.0) < 1e-12);
  double ellipse = BW_PI * d.radius_m * d.radius_m / sin(a);
  assert_true(fabs(area_face / ellipse - 1.0) < 0.005);
  /* all shell vertices lie in [0, shell_len] */
  const bw_robot_surface *sh = &m.part[BW_ROBOT_PART_SHELL];
  for (int v = 0; v < sh->nvert; ++v)
    assert_true(sh->vert[3 * v] >= 0.0 && sh->vert[3 * v] <= dm.shell_len_m + 1e-15);
  bw_robot_mesh_free(&m);
}

static void rel_errors(double h, double ev[2], double ea[2]) {
  bw_robot_geometry_def d = bw_robot_geometry_default();
  d.mesh_edge_m = h;
  bw_robot_mesh m;
  assert_int_equal(bw_robot_mesh_build(&d, &m, NULL, 0), BW_OK);
  for (int p = 0; p < 2; ++p) {
    double V, A, Va, Aa;
    bw_robot_surface_measure(&m.part[p], &V, &A);
    bw_robot_geometry_analytic(&d, (bw_robot_part)p, &Va, &Aa);
    ev[p] = fabs(V / Va - 1.0);
    ea[p] = fabs(A / Aa - 1.0);
  }
  bw_robot_mesh_free(&m);
}

/* within 0.5 % at the default edge; second order on refinement */
static void test_mesh_volume_area_convergence(void **state) {
  (void)state;
  const double hs[3] = {0.004, 0.002, 0.001};
  double ev[3][2], ea[3][2];
  for (int c = 0; c < 3; ++c) rel_errors(hs[c], ev[c], ea[c]);
  for (int p = 0; p < 2; ++p) {
    printf("# part %d: h = 4, 2, 1 mm: volume err %.3e %.3e %.3e, area err %.3e %.3e %.3e\n",
           p, ev[0][p], ev[1][p], ev[2][p], ea[0][p], ea[1][p], ea[2][p]);
    assert_true(ev[1][p] < 0.005 && ea[1][p] < 0.005);
    for (int c = 0; c < 2; ++c) {
      double ov = log2(ev[c][p] / ev[c + 1][p]), oa = log2(ea[c][p] / ea[c + 1][p]);
      assert_true(ov > 1.7 && ov < 2.3);
      assert_true(oa > 1.7 && oa < 2.3);
    }
  }
}

static double rel_diff(double a, double b) { return fabs(a - b) / fabs(b); }

/* the shell part is a regular n-gon prism: the polyhedral integrals must give
 * its mass properties exactly; and they converge to the analytic cylinder */
static void test_mass_cylinder(void **state) {
  (void)state;
  bw_robot_geometry_def d = bw_robot_geometry_default();
  const double hs[2] = {0.002, 0.001};
  double err_cyl[2];
  for (int c = 0; c < 2; ++c) {
    d.mesh_edge_m = hs[c];
    bw_robot_mesh m;
    assert_int_equal(bw_robot_mesh_build(&d, &m, NULL, 0), BW_OK);
    bw_robot_dims dm = bw_robot_geometry_dims(&d);
    const bw_robot_surface *s = &m.part[BW_ROBOT_PART_SHELL];
    double R = d.radius_m, L = dm.shell_len_m, mass = 0.164;
    /* the ring count from the rim: the vertices at x = 0 with |r| = R */
    int n = 0;
    for (int v = 0; v < s->nvert; ++v)
      if (s->vert[3 * v] == 0.0 && fabs(hypot(s->vert[3 * v + 1], s->vert[3 * v + 2]) - R) < 1e-15)
        ++n;
    double be = 2.0 * BW_PI / n, Ap = 0.5 * n * R * R * sin(be);
    double J = n * pow(R, 4) * sin(be) * (2.0 + cos(be)) / 12.0;
    /* the caps tile their n-gon exactly: no overlapping or missing facets */
    for (int cap = 0; cap < 2; ++cap) {
      double xc = cap ? L : 0.0, acap = 0.0;
      for (int t = 0; t < s->ntri; ++t) {
        double nn[3], cc[3];
        tri_normal(s, t, nn, cc);
        if (fabs(cc[0] - xc) > 1e-15) continue;
        assert_true((cap ? nn[0] : -nn[0]) > 0);
        acap += 0.5 * fabs(nn[0]);
      }
      assert_true(rel_diff(acap, Ap) < 1e-12);
    }
    bw_robot_mass mp;
    char err[128];
    assert_int_equal(bw_robot_surface_mass(s, mass, BW_ROBOT_MASS_SOLID, &mp, err, sizeof err),
                     BW_OK);
    assert_true(rel_diff(mp.com_m[0], 0.5 * L) < 1e-12);
    assert_true(fabs(mp.com_m[1]) < 1e-15 && fabs(mp.com_m[2]) < 1e-15);
    assert_true(rel_diff(mp.inertia[0], mass * J / Ap) < 1e-10);
    assert_true(rel_diff(mp.inertia[4], mass * (0.5 * J / Ap + L * L / 12.0)) < 1e-10);
    assert_true(rel_diff(mp.inertia[8], mass * (0.5 * J / Ap + L * L / 12.0)) < 1e-10);
    const int offdiag[6] = {1, 2, 3, 5, 6, 7};
    for (int k = 0; k < 6; ++k) assert_true(fabs(mp.inertia[offdiag[k]]) < 1e-12 * mp.inertia[4]);
    bw_robot_mass cyl;
    bw_robot_mass_cylinder(mass, R, L, 0.5 * L, &cyl);
    err_cyl[c] = rel_diff(mp.inertia[0], cyl.inertia[0]);
    assert_true(err_cyl[c] < 0.005);
    assert_true(rel_diff(mp.inertia[4], cyl.inertia[4]) < 0.005);

    /* thin shell: a closed tube of surface density sigma with two end disks */
    assert_int_equal(bw_robot_surface_mass(s, mass, BW_ROBOT_MASS_SHELL, &mp, NULL, 0), BW_OK);
    double sig = mass / (2.0 * BW_PI * R * L + 2.0 * BW_PI * R * R);
    double mt = sig * 2.0 * BW_PI * R * L, md = sig * BW_PI * R * R;
    double Ixx = mt * R * R + 2.0 * md * R * R / 2.0;
    double Iyy = mt * (R * R / 2.0 + L * L / 12.0) + 2.0 * (md * R * R / 4.0 + md * L * L / 4.0);
    assert_true(rel_diff(mp.inertia[0], Ixx) < 0.005);
    assert_true(rel_diff(mp.inertia[4], Iyy) < 0.005);
    assert_true(rel_diff(mp.com_m[0], 0.5 * L) < 1e-12);
    bw_robot_mesh_free(&m);
  }
  assert_true(err_cyl[1] < 0.3 * err_cyl[0]); /* second order: about a quarter */
}

/* the bevel tip's centre of mass against the analytic wedge integrals, and
 * shell + flat-fronted tip combined = one n-gon prism of the full length */
static void test_mass_tip_and_combine(void **state) {
  (void)state;
  bw_robot_geometry_def d = bw_robot_geometry_default();
  bw_robot_mesh m;
  assert_int_equal(bw_robot_mesh_build(&d, &m, NULL, 0), BW_OK);
  bw_robot_dims dm = bw_robot_geometry_dims(&d);
  double R = d.radius_m, c = d.tip_collar_m, Lb = dm.bevel_len_m;
  bw_robot_mass tip;
  assert_int_equal(
      bw_robot_surface_mass(&m.part[BW_ROBOT_PART_TIP], 0.05, BW_ROBOT_MASS_SOLID, &tip, NULL, 0),
      BW_OK);
  double V = BW_PI * R * R * (c + 0.5 * Lb);
  double ycom = BW_PI * R * R * R * Lb / 8.0 / V;
  double xint = BW_PI * R * R * c * (dm.shell_len_m + 0.5 * c) +
                dm.heel_x_m * BW_PI * R * R * Lb / 2.0 + 5.0 * BW_PI * R * R * Lb * Lb / 32.0;
  assert_true(fabs(tip.com_m[0] - xint / V) < 1e-3 * dm.tip_len_m);
  assert_true(fabs(tip.com_m[1] - ycom) < 0.01 * ycom);
  assert_true(fabs(tip.com_m[2]) < 1e-12);
  assert_true(ycom > 0); /* the sharp side (+y) carries the mass */
  bw_robot_mesh_free(&m);

  d.bevel_angle_rad = 0.5 * BW_PI; /* flat front: two stacked prisms */
  assert_int_equal(bw_robot_mesh_build(&d, &m, NULL, 0), BW_OK);
  dm = bw_robot_geometry_dims(&d);
  assert_true(dm.bevel_len_m == 0.0);
  bw_robot_mass body, sp, tp;
  assert_int_equal(bw_robot_mass_properties(&m, 0.164, BW_ROBOT_MASS_SOLID, &body, &sp, &tp,
                                            NULL, 0),
                   BW_OK);
  assert_true(rel_diff(sp.mass_kg + tp.mass_kg, 0.164) < 1e-14);
  /* both parts share one ring count here (flat faces), so the union is an n-gon prism */
  int n = 0;
  const bw_robot_surface *s = &m.part[BW_ROBOT_PART_SHELL];
  for (int v = 0; v < s->nvert; ++v)
    if (s->vert[3 * v] == 0.0 && fabs(hypot(s->vert[3 * v + 1], s->vert[3 * v + 2]) - R) < 1e-15)
      ++n;
  double be = 2.0 * BW_PI / n, Ap = 0.5 * n * R * R * sin(be);
  double J = n * pow(R, 4) * sin(be) * (2.0 + cos(be)) / 12.0, L = d.length_m;
  assert_true(rel_diff(body.com_m[0], 0.5 * L) < 1e-12);
  assert_true(rel_diff(body.inertia[0], 0.164 * J / Ap) < 1e-10);
  assert_true(rel_diff(body.inertia[4], 0.164 * (0.5 * J / Ap + L * L / 12.0)) < 1e-10);
  bw_robot_mesh_free(&m);
}

/* the fin: a closed box continuing the bevel face past the sharp point, its
 * front face in the bevel plane, sharing no volume with the tip */
static void test_fin(void **state) {
  (void)state;
  bw_robot_geometry_def d = bw_robot_geometry_default();
  d.fin_length_m = 0.025;
  d.fin_thickness_m = 0.0015;
  bw_robot_mesh m;
  char err[256];
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_OK);
  const bw_robot_surface *fin = &m.part[BW_ROBOT_PART_FIN], *tip = &m.part[BW_ROBOT_PART_TIP];
  assert_true(fin->ntri > 0);
  assert_true(check_closed(fin, d.mesh_edge_m) < 1.42 * d.mesh_edge_m);
  check_outward(fin);
  double V, A, Va, Aa;
  bw_robot_surface_measure(fin, &V, &A);
  bw_robot_geometry_analytic(&d, BW_ROBOT_PART_FIN, &Va, &Aa);
  assert_true(rel_diff(V, Va) < 1e-12 && rel_diff(A, Aa) < 1e-12);
  assert_true(rel_diff(Va, 0.025 * 0.032 * 0.0015) < 1e-12);
  double a = d.bevel_angle_rad, R = d.radius_m;
  const double es[3] = {cos(a), sin(a), 0.0}, en[3] = {sin(a), -cos(a), 0.0};
  const double sharp[3] = {d.length_m, R, 0.0};
  for (int v = 0; v < tip->nvert; ++v) {
    double q = 0;
    for (int k = 0; k < 3; ++k) q += (tip->vert[3 * v + k] - sharp[k]) * es[k];
    assert_true(q <= 1e-15);
  }
  double front = 0.0;
  for (int v = 0; v < fin->nvert; ++v) {
    double q = 0, off = 0;
    for (int k = 0; k < 3; ++k) {
      q += (fin->vert[3 * v + k] - sharp[k]) * es[k];
      off += (fin->vert[3 * v + k] - sharp[k]) * en[k];
    }
    assert_true(q >= -1e-15 && off <= 1e-15);
  }
  for (int t = 0; t < fin->ntri; ++t) {
    double n[3], c[3], off = 0;
    tri_normal(fin, t, n, c);
    for (int k = 0; k < 3; ++k) off += (c[k] - sharp[k]) * en[k];
    if (fabs(off) > 1e-15) continue;
    double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k) assert_true(fabs(n[k] / nn - en[k]) < 1e-9);
    front += 0.5 * nn;
  }
  assert_true(rel_diff(front, 0.025 * 2.0 * R) < 1e-12); /* the added contact area */

  /* a box's inertia is exact: along the slope axis m (w^2 + t^2) / 12 */
  bw_robot_mass mf;
  assert_int_equal(bw_robot_surface_mass(fin, 0.01, BW_ROBOT_MASS_SOLID, &mf, NULL, 0), BW_OK);
  double Ies = 0;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) Ies += es[r] * mf.inertia[3 * r + k] * es[k];
  double w = 2.0 * R, th = d.fin_thickness_m;
  assert_true(rel_diff(Ies, 0.01 * (w * w + th * th) / 12.0) < 1e-10);
  /* the rotating body carries the fin's share of the shell mass */
  bw_robot_mass body, sp, tp;
  assert_int_equal(
      bw_robot_mass_properties(&m, 0.164, BW_ROBOT_MASS_SOLID, &body, &sp, &tp, NULL, 0), BW_OK);
  double Vs, Vt;
  bw_robot_surface_measure(&m.part[BW_ROBOT_PART_SHELL], &Vs, NULL);
  bw_robot_surface_measure(tip, &Vt, NULL);
  assert_true(rel_diff(tp.mass_kg, 0.164 * (Vt + V) / (Vs + Vt + V)) < 1e-12);
  assert_true(rel_diff(body.mass_kg, 0.164) < 1e-14);
  bw_robot_mesh_free(&m);

  d.fin_thickness_m = 0.0;
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "fin_thickness_m"));
}

/* the counts that budget memory are those the builder makes, exactly */
static void test_mesh_size(void **state) {
  (void)state;
  const double edges[] = {0.002, 0.0037, 0.008, 0.016};
  const double fins[][3] = {{0, 0, 0.002}, {0.025, 0, 0.0015}, {0.02, 0.05, 0.001}, {0.013, 0.003, 0.007}};
  char err[256];
  for (int e = 0; e < 4; ++e)
    for (int f = 0; f < 4; ++f) {
      bw_robot_geometry_def d = bw_robot_geometry_default();
      d.mesh_edge_m = edges[e];
      d.fin_length_m = fins[f][0];
      d.fin_width_m = fins[f][1];
      d.fin_thickness_m = fins[f][2];
      bw_robot_mesh_count c;
      bw_robot_mesh m;
      assert_int_equal(bw_robot_mesh_size(&d, &c, err, sizeof err), BW_OK);
      assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_OK);
      for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) {
        assert_true(c.nvert[p] == (double)m.part[p].nvert);
        assert_true(c.ntri[p] == (double)m.part[p].ntri);
      }
      bw_robot_mesh_free(&m);
    }
  /* a mesh no int can index is refused before anything is allocated */
  bw_robot_geometry_def d = bw_robot_geometry_default();
  d.mesh_edge_m = 1e-300;
  bw_robot_mesh m;
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_ENOMEM);
  assert_non_null(strstr(err, "triangles"));
  d = bw_robot_geometry_default();
  d.fin_length_m = 0.02;
  d.fin_width_m = 37000;
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_ENOMEM);
}

static void test_bad_geometry(void **state) {
  (void)state;
  char err[256];
  bw_robot_mesh m;
  bw_robot_geometry_def d = bw_robot_geometry_default();
  d.radius_m = -0.01;
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "radius_m"));
  assert_null(m.part[0].vert);
  d = bw_robot_geometry_default();
  d.bevel_angle_rad = 0.05; /* a bevel longer than the robot */
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "length_m"));
  d = bw_robot_geometry_default();
  d.mesh_edge_m = 0.05;
  assert_int_equal(bw_robot_mesh_build(&d, &m, err, sizeof err), BW_EINPUT);
  bw_robot_mesh_free(&m);
  bw_robot_mesh_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mesh_closed_outward),
      cmocka_unit_test(test_mesh_convention),
      cmocka_unit_test(test_mesh_volume_area_convergence),
      cmocka_unit_test(test_mass_cylinder),
      cmocka_unit_test(test_mass_tip_and_combine),
      cmocka_unit_test(test_fin),
      cmocka_unit_test(test_mesh_size),
      cmocka_unit_test(test_bad_geometry),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
