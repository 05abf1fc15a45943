/* tests/test_media_rft.c — granular RFT: Li, Zhang & Goldman 2013 coefficients
 * against values computed by hand, flat plates in 3D, the leading-facet rule,
 * asymmetry of a bevel tip, the default ζ calibration, smoothing convergence */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "test_media_shapes.h"

static bw_medium medium_from(const bw_medium_def *d) {
  bw_medium m;
  char err[256];
  assert_int_equal(bw_medium_init(&m, d, err, sizeof err), BW_OK);
  return m;
}

/* |a - b| / |b| */
static double rel_diff(const double a[3], const double b[3]) {
  const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm3(d) / norm3(b);
}

static bw_medium rft_medium(double smooth, bw_rft_weights wts) {
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.rft_smooth_rad = smooth;
  d.rft_weights = wts;
  return medium_from(&d);
}

static bw_medium_result eval(const bw_medium *m, const bw_mesh *mesh, const bw_pose *p,
                             const bw_twist *tw, const double ref[3], unsigned flags,
                             double *ff) {
  bw_medium_work w;
  bw_medium_result r;
  char err[256];
  assert_int_equal(bw_medium_work_init(&w, mesh, err, sizeof err), BW_OK);
  bw_status st = bw_medium_eval(m, mesh, &w, p, tw, ref, NULL, flags, ff, &r, err, sizeof err);
  bw_medium_work_free(&w);
  if (st) fprintf(stderr, "%s\n", err);
  assert_int_equal(st, BW_OK);
  return r;
}

/* the published check values, and two off-axis values worked by hand:
 * α_z(π/4, π/4) = 0.206 + (0.212 + 0.358 - 0.055)/√2 = 0.570160,
 * α_x(π/4, π/4) = (0.124 + 0.253 + 0.007)/√2 + 0.088 = 0.359529 */
static void test_coefficients_by_hand(void **state) {
  (void)state;
  assert_true(fabs(bw_rft_alpha_z(0, BW_PI / 2) - 1.00) < 1e-12);
  assert_true(fabs(bw_rft_alpha_z(0, -BW_PI / 2) + 0.25) < 1e-12);
  assert_true(fabs(bw_rft_alpha_x(BW_PI / 2, 0) - 0.370) < 1e-12);
  assert_true(fabs(bw_rft_alpha_x(0, 0) - 0.136) < 1e-12);
  assert_true(fabs(bw_rft_alpha_z(BW_PI / 4, BW_PI / 4) - 0.570160) < 1e-6);
  assert_true(fabs(bw_rft_alpha_x(BW_PI / 4, BW_PI / 4) - 0.359529) < 1e-6);
  /* the C-11 term is a cosine: with a sine, α_x(π/2, 0) would be 0.377 */
  assert_true(fabs(bw_rft_alpha_x(BW_PI / 2, 0) - 0.377) > 1e-3);
}

/* the published formula written out again, independently of the library */
static double hand_az(double b, double g) {
  return 0.206 + 0.169 * cos(2 * b) + 0.212 * sin(2 * b + g) + 0.358 * sin(g) +
         0.055 * sin(-2 * b + g);
}
static double hand_ax(double b, double g) {
  return -0.124 * cos(2 * b + g) + 0.253 * cos(g) + 0.007 * cos(-2 * b + g) + 0.088 * sin(2 * b);
}

/* a square plate of side h with unit normal n, centred at c (world = body) */
static bw_mesh plate(const double n[3], const double c[3], double h) {
  double u[3] = {0, 1, 0}; /* n lies in the x-z plane: y is in the plate */
  if (fabs(n[1]) > 0.5) {
    u[0] = 1;
    u[1] = 0;
  }
  double w[3] = {n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]};
  shape s = {0};
  for (int k = 0; k < 4; ++k) {
    double a = (k == 1 || k == 2) ? 0.5 : -0.5, b = (k >= 2) ? 0.5 : -0.5;
    shape_vert(&s, c[0] + h * (a * u[0] + b * w[0]), c[1] + h * (a * u[1] + b * w[1]),
               c[2] + h * (a * u[2] + b * w[2]));
  }
  /* u x w = n, so (-,-), (+,-), (+,+), (-,+) runs counter-clockwise about n */
  shape_tri(&s, 0, 1, 2);
  shape_tri(&s, 0, 2, 3);
  bw_mesh m = shape_mesh(&s);
  shape_free(&s);
  return m;
}

/* plates at attack angle β moving at angle γ in the vertical plane, the whole
 * set-up turned about the vertical: F = ζ d A (-α_x, 0, α_z) in the frame of the
 * horizontal motion, α from the published formula; either face may lead */
static void test_flat_plate_reproduces_alpha(void **state) {
  (void)state;
  bw_medium m = rft_medium(0, BW_RFT_SUPERPOSE);
  const double d = 0.1, h = 0.01, z = m.def.rft_zeta * 1e6;
  int nchecked = 0;
  double worst = 0;
  for (int ib = 0; ib <= 12; ++ib)
    for (int ig = 0; ig <= 12; ++ig) {
      double beta = -BW_PI / 2 + BW_PI * ib / 12, gam = -BW_PI / 2 + BW_PI * ig / 12;
      double th = beta - BW_PI / 2, v[3] = {cos(gam), 0, -sin(gam)};
      double n[3] = {cos(th), 0, sin(th)};
      double nv = n[0] * v[0] + n[2] * v[2];
      if (fabs(nv) < 1e-6) continue; /* moving in its own plane: not leading */
      if (nv < 0)
        for (int k = 0; k < 3; ++k) n[k] = -n[k];
      for (int iy = 0; iy < 2; ++iy) {
        double yaw = iy ? 2.1 : 0.0, cy = cos(yaw), sy = sin(yaw);
        double c0[3] = {0, 0, 0};
        bw_mesh pm = plate(n, c0, h);
        double pos[3] = {0.2, -0.1, -d};
        bw_pose p;
        bw_pose_from_rpy(&p, pos, 0, 0, yaw);
        bw_twist tw = {{cy * v[0], sy * v[0], v[2]}, {0, 0, 0}};
        bw_medium_result r = eval(&m, &pm, &p, &tw, pos, 0, NULL);
        double A = h * h, fx = -hand_ax(beta, gam) * z * d * A, fz = hand_az(beta, gam) * z * d * A;
        double ex[3] = {cy * fx, sy * fx, fz}, sc = z * d * A;
        for (int k = 0; k < 3; ++k) {
          worst = fmax(worst, fabs(r.force_n[k] - ex[k]) / sc);
          assert_true(fabs(r.force_n[k] - ex[k]) < 1e-12 * sc);
        }
        ++nchecked;
        bw_mesh_free(&pm);
      }
    }
  printf("  %d plate cases, worst |F - F_hand| / (ζ d A) = %.2e\n", nchecked, worst);
  assert_true(nchecked > 250);
}

/* the check values through the 3D kernel */
static void test_plate_check_values(void **state) {
  (void)state;
  bw_medium m = rft_medium(0, BW_RFT_SUPERPOSE);
  const double d = 0.05, h = 0.02, sc = m.def.rft_zeta * 1e6 * d * h * h;
  double c[3] = {0, 0, -d}, zero[3] = {0, 0, 0};
  bw_pose id;
  bw_pose_from_rpy(&id, zero, 0, 0, 0);
  struct { double n[3], v[3], fx, fz; } cs[] = {
      {{0, 0, -1}, {0, 0, -1}, 0, 1.00},  /* α_z(0, π/2): plate pushed down */
      {{0, 0, 1}, {0, 0, 1}, 0, -0.25},   /* α_z(0, -π/2): plate pulled up */
      /* α_x(π/2, 0) = 0.370 against the motion, and a small lift α_z(π/2, 0) =
       * 0.206 - 0.169 = 0.037 */
      {{1, 0, 0}, {1, 0, 0}, -0.370, 0.037},
  };
  for (size_t i = 0; i < sizeof cs / sizeof cs[0]; ++i) {
    bw_mesh pm = plate(cs[i].n, c, h);
    bw_twist tw = {{cs[i].v[0], cs[i].v[1], cs[i].v[2]}, {0, 0, 0}};
    bw_medium_result r = eval(&m, &pm, &id, &tw, c, 0, NULL);
    assert_true(fabs(r.force_n[0] / sc - cs[i].fx) < 1e-12);
    assert_true(fabs(r.force_n[1] / sc) < 1e-12);
    assert_true(fabs(r.force_n[2] / sc - cs[i].fz) < 1e-12);
    bw_mesh_free(&pm);
  }
}

/* out-of-plane motion: a vertical plate (normal +x) moving at angle χ in the
 * horizontal plane; v1 = -sin χ along e1 = e2 × z = -y. Superposition:
 * F/(ζ d A) = (-0.370 cos χ, -0.136 sin χ, 0.037 cos χ); fitted: f23(cos χ),
 * f1(sin χ) in place of cos χ, sin χ */
static void test_plate_out_of_plane(void **state) {
  (void)state;
  const double d = 0.05, h = 0.02, chi = 0.3;
  double c[3] = {0, 0, -d}, n[3] = {1, 0, 0}, zero[3] = {0, 0, 0};
  bw_pose id;
  bw_pose_from_rpy(&id, zero, 0, 0, 0);
  bw_mesh pm = plate(n, c, h);
  bw_twist tw = {{cos(chi), sin(chi), 0}, {0, 0, 0}};
  for (int fit = 0; fit < 2; ++fit) {
    bw_medium m = rft_medium(0, fit ? BW_RFT_FITTED : BW_RFT_SUPERPOSE);
    double sc = m.def.rft_zeta * 1e6 * d * h * h;
    double x23 = cos(chi), x1 = sin(chi);
    if (fit) {
      x1 = 0.440850 * (tanh(3.622640 * x1 - 1.609108) + tanh(1.609108)) / 0.832325;
      x23 = 1.993927 * (atanh(1.611468 * x23 - 0.973746) + atanh(0.973746)) / 5.810836;
    }
    bw_medium_result r = eval(&m, &pm, &id, &tw, c, 0, NULL);
    assert_true(fabs(r.force_n[0] / sc + 0.370 * x23) < 1e-12);
    assert_true(fabs(r.force_n[1] / sc + 0.136 * x1) < 1e-12);
    assert_true(fabs(r.force_n[2] / sc - 0.037 * x23) < 1e-12);
  }
  bw_mesh_free(&pm);
}

/* only facets moving into the medium carry force; the law is rate-independent
 * and gives nothing at rest */
static void test_leading_facets_only(void **state) {
  (void)state;
  bw_medium m = rft_medium(0, BW_RFT_SUPERPOSE);
  shape s = shape_blob(0.03, 2, 0.2, 5);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  double pos[3] = {0, 0, -0.2};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0.4, 0.2, -0.6);
  bw_twist tw = {{0.03, -0.02, -0.05}, {0, 0, 0}};
  double *ff = malloc(sizeof(double) * 3 * (size_t)mesh.nfacet);
  bw_medium_result r = eval(&m, &mesh, &p, &tw, pos, 0, ff);
  int nlead = 0, ntrail = 0;
  for (int i = 0; i < mesh.nfacet; ++i) {
    double nb[3] = {mesh.nx[i], mesh.ny[i], mesh.nz[i]}, n[3];
    for (int k = 0; k < 3; ++k)
      n[k] = p.rot[3 * k] * nb[0] + p.rot[3 * k + 1] * nb[1] + p.rot[3 * k + 2] * nb[2];
    double nv = n[0] * tw.v_m_s[0] + n[1] * tw.v_m_s[1] + n[2] * tw.v_m_s[2];
    if (nv <= 0) {
      assert_true(ff[3 * i] == 0 && ff[3 * i + 1] == 0 && ff[3 * i + 2] == 0);
      ++ntrail;
    } else if (nv > 1e-6) {
      assert_true(norm3(ff + 3 * i) > 0);
      ++nlead;
    }
  }
  assert_true(nlead > 100 && ntrail > 100);
  /* rate-independent: doubling the speed changes nothing */
  bw_twist t2 = {{0.06, -0.04, -0.1}, {0, 0, 0}};
  bw_medium_result r2 = eval(&m, &mesh, &p, &t2, pos, 0, NULL);
  for (int k = 0; k < 3; ++k) assert_true(fabs(r2.force_n[k] - r.force_n[k]) < 1e-12 * norm3(r.force_n));
  bw_medium_result r0 = eval(&m, &mesh, &p, NULL, pos, 0, NULL);
  assert_true(norm3(r0.force_n) == 0);
  free(ff);
  bw_mesh_free(&mesh);
}

/* reversing the motion of a bevel tip changes the force; a symmetric
 * (flat-ended) cylinder's force is only mirrored: the axial part flips, the
 * transverse part (the caps' lift α_z(π/2, 0)) stays */
static void test_reversal_asymmetry(void **state) {
  (void)state;
  bw_medium m = rft_medium(0, BW_RFT_SUPERPOSE);
  for (int bev = 0; bev < 2; ++bev) {
    shape s = shape_cylinder(0.016, 0.2, 64, bev ? 1.0 : 0.0);
    bw_mesh mesh = shape_mesh(&s);
    shape_free(&s);
    double pos[3] = {0, 0, -0.05};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0, 0, 0.3);
    bw_medium_result r = eval(&m, &mesh, &p, NULL, pos, BW_EVAL_AXIAL, NULL);
    double e[3] = {p.rot[0], p.rot[3], p.rot[6]};
    /* mirror F_back through the plane normal to e and compare with F_fwd */
    double fb = r.axial_back_force_n[0] * e[0] + r.axial_back_force_n[1] * e[1] +
                r.axial_back_force_n[2] * e[2];
    double dif[3], f = norm3(r.axial_fwd_force_n);
    for (int k = 0; k < 3; ++k)
      dif[k] = r.axial_fwd_force_n[k] - (r.axial_back_force_n[k] - 2 * fb * e[k]);
    printf("  %s: fwd %.4f N, back %.4f N, |F+ - mirror(F-)| = %.3e N\n",
           bev ? "bevel" : "flat ", r.axial_fwd_n, r.axial_back_n, norm3(dif));
    assert_true(r.axial_fwd_n > 0 && r.axial_back_n > 0);
    if (bev) {
      assert_true(norm3(dif) > 0.05 * f);
      assert_true(fabs(r.axial_fwd_n - r.axial_back_n) > 0.05 * r.axial_back_n);
      /* the sloped face pushes the tip sideways (in the bevel plane, up here) */
      assert_true(fabs(r.axial_fwd_force_n[2]) > 0.05 * f);
    } else {
      assert_true(norm3(dif) < 1e-12 * f);
      assert_true(fabs(r.axial_fwd_n - r.axial_back_n) < 1e-12 * f);
    }
    /* the axial bounds are the wrench of a unit axial twist */
    bw_twist tw = {{e[0], e[1], e[2]}, {0, 0, 0}};
    bw_medium_result rf = eval(&m, &mesh, &p, &tw, pos, 0, NULL);
    for (int k = 0; k < 3; ++k) assert_true(rf.force_n[k] == r.axial_fwd_force_n[k]);
    bw_mesh_free(&mesh);
  }
}

/* the default ζ: a 32 mm x 0.2 m flat-ended cylinder's axial RFT resistance
 * equals the paper's friction drag μ2 γρg d (2πRL + 2πR²) at the paper's depths */
static void test_zeta_calibration(void **state) {
  (void)state;
  const double R = 0.016, L = 0.2;
  assert_true(fabs(BW_RFT_ZETA_PAPER - 0.108096) < 1e-6);
  bw_medium m = rft_medium(0, BW_RFT_SUPERPOSE);
  shape s = shape_cylinder(R, L, 256, 0);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  const double depths[3] = {0.030, 0.045, 0.065};
  for (int i = 0; i < 3; ++i) {
    double pos[3] = {0, 0, -depths[i]};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, 0, 0, 0);
    bw_medium_result r = eval(&m, &mesh, &p, NULL, pos, BW_EVAL_AXIAL, NULL);
    double drag = 0.2 * 0.5 * 1510 * 9.81 * depths[i] * (2 * BW_PI * R * L + 2 * BW_PI * R * R);
    printf("  d = %.3f m: rft axial %.5f N, paper drag %.5f N\n", depths[i], r.axial_fwd_n, drag);
    /* the 256-gon's cap is 1e-4 smaller than the circle */
    assert_true(fabs(r.axial_fwd_n - drag) < 2e-4 * drag);
  }
  bw_mesh_free(&mesh);
}

/* smoothing the leading-facet switch: the force converges to the sharp rule
 * as the angle shrinks */
static void test_smoothing_converges(void **state) {
  (void)state;
  shape s = shape_blob(0.03, 3, 0.1, 9);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  double pos[3] = {0, 0, -0.2};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0.1, 0.2, 0.3);
  bw_twist tw = {{0.01, 0.0, -0.02}, {0, 0, 0}};
  bw_medium m0 = rft_medium(0, BW_RFT_SUPERPOSE);
  bw_medium_result r0 = eval(&m0, &mesh, &p, &tw, pos, 0, NULL);
  double prev = HUGE_VAL;
  for (double th = 0.2; th > 0.01; th /= 2) {
    bw_medium ms = rft_medium(th, BW_RFT_SUPERPOSE);
    bw_medium_result r = eval(&ms, &mesh, &p, &tw, pos, 0, NULL);
    double e = rel_diff(r.force_n, r0.force_n);
    printf("  smoothing %.4f rad: |F - F_sharp| / |F_sharp| = %.3e\n", th, e);
    assert_true(e < prev / 1.5);
    prev = e;
  }
  assert_true(prev < 0.02);
  bw_mesh_free(&mesh);
}

static bw_medium ob_medium(double a0, double a1, double smooth) {
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.rft_zeta = 1.0;
  d.rft_smooth_rad = smooth;
  d.rft_overburden = a0;
  d.rft_overburden_nz = a1;
  return medium_from(&d);
}

/* The overburden on a box dragged along +x, worked by hand: the front face
 * leads (plain RFT, no overburden), the back trails fully (1 + n·v̂ = 0), the
 * top, bottom and sides are tangent and carry ζ (A0 + A1 n_z) d, pressing
 * inward, with friction μ times it against the motion. The difference of the
 * force with and without the term is exactly that (the stress is linear in
 * depth, which the centroid rule integrates exactly). At rest: no force. */
static void test_overburden_box(void **state) {
  (void)state;
  const double hx = 0.05, hy = 0.02, hz = 0.01, D = 0.1, A0 = 0.01, A1 = 0.004, mu = 0.2;
  shape s = shape_box(hx, hy, hz);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  double pos[3] = {0, 0, -D};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  bw_twist tw = {{0.02, 0, 0}, {0, 0, 0}};
  bw_medium m0 = ob_medium(0, 0, 0), m1 = ob_medium(A0, A1, 0);
  bw_medium_result r0 = eval(&m0, &mesh, &p, &tw, pos, 0, NULL);
  bw_medium_result r1 = eval(&m1, &mesh, &p, &tw, pos, 0, NULL);
  const double k = 1e6, top = 4 * hx * hy, side = 4 * hx * hz;
  const double ntop = k * (A0 + A1) * (D - hz) * top, nbot = k * (A0 - A1) * (D + hz) * top,
               nside = k * A0 * D * side;
  const double want[3] = {-mu * (ntop + nbot + 2 * nside), 0, nbot - ntop};
  printf("  box: term %.6f %.6f %.6f N, by hand %.6f %.6f %.6f N\n",
         r1.force_n[0] - r0.force_n[0], r1.force_n[1] - r0.force_n[1],
         r1.force_n[2] - r0.force_n[2], want[0], want[1], want[2]);
  for (int i = 0; i < 3; ++i)
    assert_true(fabs(r1.force_n[i] - r0.force_n[i] - want[i]) < 1e-12 * (ntop + nbot));
  bw_medium_result rr = eval(&m1, &mesh, &p, NULL, pos, 0, NULL);
  assert_true(norm3(rr.force_n) == 0);
  bw_mesh_free(&mesh);
}

/* The term on a box at general poses, face by face: a face with n·v̂ <= 0
 * carries σ = ζ (A0 + A1 n_z)(1 + n·v̂) d (world n_z, depth at its centroid:
 * exact, the stress being linear over a planar face) along -n, and μ σ A
 * against its slip v - (v·n) n; a leading face none. Yawed (faces that trail
 * partly, slip not along v), rolled 90° (the sides on top), and tilted every
 * way with a velocity off the axes. */
static void test_overburden_box_poses(void **state) {
  (void)state;
  const double h[3] = {0.05, 0.02, 0.01}, D = 0.1, A0 = 0.01, A1 = 0.004, mu = 0.2;
  shape s = shape_box(h[0], h[1], h[2]);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  bw_medium m0 = ob_medium(0, 0, 0), m1 = ob_medium(A0, A1, 0);
  const double rpy[3][3] = {{0, 0, 0.5236}, {1.5708, 0, 0}, {0.35, -0.2, 0.6}};
  const double vel[3][3] = {{0.02, 0, 0}, {0.02, 0, 0}, {0.02, 0.005, -0.003}};
  for (int c = 0; c < 3; ++c) {
    double pos[3] = {0, 0, -D};
    bw_pose p;
    bw_pose_from_rpy(&p, pos, rpy[c][0], rpy[c][1], rpy[c][2]);
    bw_twist tw = {{vel[c][0], vel[c][1], vel[c][2]}, {0, 0, 0}};
    bw_medium_result r0 = eval(&m0, &mesh, &p, &tw, pos, 0, NULL);
    bw_medium_result r1 = eval(&m1, &mesh, &p, &tw, pos, 0, NULL);
    const double sp = norm3(tw.v_m_s);
    double want[3] = {0, 0, 0}, scale = 0;
    for (int f = 0; f < 6; ++f) {
      int k = f / 2;
      double sg = f % 2 ? -1.0 : 1.0, n[3], cz;
      for (int i = 0; i < 3; ++i) n[i] = sg * p.rot[3 * i + k];
      cz = pos[2] + sg * h[k] * p.rot[6 + k];
      double cv = (n[0] * tw.v_m_s[0] + n[1] * tw.v_m_s[1] + n[2] * tw.v_m_s[2]) / sp;
      if (cv > 1e-9) continue; /* leading */
      double area = 4 * h[(k + 1) % 3] * h[(k + 2) % 3];
      double sig = 1e6 * (A0 + A1 * n[2]) * (1 + cv) * (-cz) * area, t[3], tn;
      for (int i = 0; i < 3; ++i) t[i] = tw.v_m_s[i] - cv * sp * n[i];
      tn = norm3(t);
      for (int i = 0; i < 3; ++i) want[i] += -sig * n[i] - (tn > 0 ? mu * sig * t[i] / tn : 0);
      scale += sig;
    }
    printf("  pose %d: term %+.6f %+.6f %+.6f N, by faces %+.6f %+.6f %+.6f N\n", c,
           r1.force_n[0] - r0.force_n[0], r1.force_n[1] - r0.force_n[1],
           r1.force_n[2] - r0.force_n[2], want[0], want[1], want[2]);
    for (int i = 0; i < 3; ++i)
      assert_true(fabs(r1.force_n[i] - r0.force_n[i] - want[i]) < 1e-12 * scale);
  }
  bw_mesh_free(&mesh);
}

/* where a face turns from trailing to leading the share 1 - lead hands the
 * overburden to RFT: with the smoothed switch the force is continuous in the
 * direction of motion across n·v̂ = 0 (here the box's top as the motion tilts
 * through the horizontal), the jump shrinking with the tilt */
static void test_overburden_continuous(void **state) {
  (void)state;
  shape s = shape_box(0.05, 0.02, 0.01);
  bw_mesh mesh = shape_mesh(&s);
  shape_free(&s);
  double pos[3] = {0, 0, -0.1};
  bw_pose p;
  bw_pose_from_rpy(&p, pos, 0, 0, 0);
  bw_medium m = ob_medium(0.0115, 0.0101, 0.05);
  double prev = HUGE_VAL;
  for (double e = 1e-2; e > 1e-6; e /= 10) {
    bw_twist up = {{cos(e), 0, sin(e)}, {0, 0, 0}}, dn = {{cos(e), 0, -sin(e)}, {0, 0, 0}};
    bw_medium_result a = eval(&m, &mesh, &p, &up, pos, 0, NULL);
    bw_medium_result b = eval(&m, &mesh, &p, &dn, pos, 0, NULL);
    double jump = rel_diff(b.force_n, a.force_n);
    printf("  tilt %.0e rad: |F(up) - F(down)| / |F| = %.3e\n", e, jump);
    assert_true(jump < prev / 5);
    prev = jump;
  }
  assert_true(prev < 1e-3);
  bw_mesh_free(&mesh);
}

/* a stress that would pull is refused, naming the key */
static void test_overburden_input(void **state) {
  (void)state;
  bw_medium_def d = bw_medium_default();
  d.law = BW_LAW_RFT;
  d.rft_overburden = 0.01;
  d.rft_overburden_nz = -0.02;
  char err[256];
  assert_int_equal(bw_medium_def_check(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.rft_overburden_nz = -0.02"));
  d.rft_overburden_nz = 0.0;
  d.rft_overburden = -1;
  assert_int_equal(bw_medium_def_check(&d, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "medium.rft_overburden"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_coefficients_by_hand),
      cmocka_unit_test(test_flat_plate_reproduces_alpha),
      cmocka_unit_test(test_plate_check_values),
      cmocka_unit_test(test_plate_out_of_plane),
      cmocka_unit_test(test_leading_facets_only),
      cmocka_unit_test(test_reversal_asymmetry),
      cmocka_unit_test(test_zeta_calibration),
      cmocka_unit_test(test_smoothing_converges),
      cmocka_unit_test(test_overburden_box),
      cmocka_unit_test(test_overburden_box_poses),
      cmocka_unit_test(test_overburden_continuous),
      cmocka_unit_test(test_overburden_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
