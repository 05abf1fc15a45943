/* tests/test_compare3d.c — burrow compare in 3D (docs/outputs.md): the path
 * error of two paths against known offsets and rotations; the tabulated
 * needle model's screw motions (circle, helix) and its equivalence with the
 * plain needle; the needle model's curvature (the tabulated model's scale)
 * and speed fitted by least squares recover a synthetic path's own; and the
 * fit to a short co-simulation under the schedule 0:0, T:90, 2T:180 at the
 * nose: within 5 % of the path length everywhere with the tabulated model
 * under held; the pose-dependent model unfitted against the co-simulation
 * under held and balance, its tip's lag against the co-simulation's, its
 * first stroke on a duty cycle by distance in the bulk; the
 * rotors of shell and tip against the co-simulation's shell roll; the
 * thrust model with moving bounds fed the co-simulation's own against its
 * axial motion; the balance continued from a neighbouring pose onto the
 * branch a moving robot keeps, and the pose table's cells the same in any
 * order they are asked for. Runs are short and meshes coarse (ASan); the long
 * comparisons are bench_pose's. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cosim.h"
#include "spec_defs.h"

static char err[2048];

#include "test_spec.h"

/* a needle path: the scenario's reduced def, unbounded, with the given
 * curvature and speed */
static void needle_path(const bw_spec_reduced *x, double kappa, double v, bw_traj *t) {
  bw_reduced_def d = x->def;
  d.needle.curvature_per_m = kappa;
  d.speed_m_s = v;
  d.bounded = 0;
  bw_run_summary sum;
  if (bw_reduced_run(&d, t, &sum, err, sizeof err) != BW_OK) fail_msg("reduced: %s", err);
}

static void schedule_spec(bw_spec *s, double T) {
  char sched[128], dur[64];
  snprintf(sched, sizeof sched, "steering.schedule=0:0, %.17g:90, %.17g:180", T, 2 * T);
  snprintf(dur, sizeof dur, "sim.duration_s=%.17g", 3 * T);
  spec_with(s, "robot.stop_side=front", "robot.fin_length_m=0.02", "medium.law=rft",
            "actuator.freq_hz=5", "actuator.volts=11.5", "sim.sample_hz=50",
            "cosim.weight=held", "cosim.mesh_edge_m=0.008", sched, dur, "reduced.pose_strokes=mean", NULL);
}

/* the co-simulation of s, run to its end (fails the test otherwise) */
static void cosim_traj(const bw_spec *s, bw_traj *tc, bw_run_summary *sc) {
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create(s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
  assert_int_equal(bw_cosim_run(c, tc, sc, NULL, err, sizeof err), BW_OK);
  bw_cosim_free(c);
}

/* s's reduced run (tr, sr) against the co-simulation's path tc at the nose:
 * d, and the nose's path length of tc (*plen); neither run stopped, the
 * samples matched one to one */
static void reduced_vs(const bw_spec *s, const bw_traj *tc, bw_traj *tr, bw_run_summary *sr,
                       bw_path_diff *d, double *plen) {
  assert_int_equal(bw_spec_reduced_run(s, NULL, tr, sr, err, sizeof err), BW_OK);
  const double px = bw_spec_path_point_x(s);
  *plen = bw_traj_point_length(tc, px);
  assert_int_equal(bw_path_compare(tc, tr, px, NULL, NULL, d, err, sizeof err), BW_OK);
  assert_true(!sr->stopped && d->n == tc->n);
}

/* the reduced def of the schedule at T (allocated) */
static bw_spec_reduced *schedule_reduced(double T) {
  bw_spec s;
  schedule_spec(&s, T);
  bw_spec_reduced *x = malloc(sizeof *x);
  if (!x || bw_spec_reduced_def(&s, x, err, sizeof err) != BW_OK) fail_msg("reduced def: %s", x ? err : "no memory");
  return x;
}

/* the error of a path against itself, shifted, and turned */
static void test_path_compare(void **state) {
  (void)state;
  bw_spec_reduced *x = schedule_reduced(10);
  bw_traj a, b;
  needle_path(x, 1.5, 0.01, &a);
  needle_path(x, 1.5, 0.01, &b);
  bw_path_diff d;
  assert_int_equal(bw_path_compare(&a, &b, 0.0, NULL, NULL, &d, err, sizeof err), BW_OK);
  assert_int_equal(d.n, a.n);
  assert_true(d.max_m == 0 && d.final_m == 0 && d.heading_max_deg < 1e-6);
  assert_true(d.dist_n == a.n && d.dist_max_m == 0);
  /* b shifted by (3, -4, 12) mm: 13 mm everywhere, no heading error */
  for (int i = 0; i < b.n; ++i) b.pos[3 * i] += 0.003, b.pos[3 * i + 1] -= 0.004, b.pos[3 * i + 2] += 0.012;
  double *e = malloc(sizeof(double) * 2 * (size_t)a.n);
  assert_int_equal(bw_path_compare(&a, &b, 0.0, e, e + a.n, &d, err, sizeof err), BW_OK);
  for (int i = 0; i < d.n; ++i) assert_true(fabs(e[i] - 0.013) < 1e-12 && e[a.n + i] < 1e-6);
  assert_true(fabs(d.max_m - 0.013) < 1e-12 && fabs(d.final_m - 0.013) < 1e-12 && fabs(d.rms_m - 0.013) < 1e-12);
  assert_true(fabs(d.dist_max_m - 0.013) < 1e-12 && fabs(d.dist_rms_m - 0.013) < 1e-12);
  bw_traj_free(&b);
  /* a faster needle: the error grows with time, max = final at the end, and the
   * heading error at the end is the difference of the turned angles; at equal
   * distance along the paths (the same circles, then helices) there is none
   * but the polylines' chords */
  needle_path(x, 1.5, 0.012, &b);
  assert_int_equal(bw_path_compare(&a, &b, 0.0, e, e + a.n, &d, err, sizeof err), BW_OK);
  /* the schedule is in time: the faster needle rolls earlier along its path */
  assert_true(d.dist_n == a.n && d.dist_max_m > 0.005);
  assert_true(d.max_m >= d.final_m && d.final_m > 0 && d.rms_m <= d.max_m);
  assert_true(fabs(d.max_t_s - a.t[a.n - 1]) < 1e-9);
  assert_true(d.heading_max_deg >= d.heading_final_deg && d.heading_final_deg > 0);
  /* on the first segment (psi = 0, a planar circle) the heading error is
   * kappa (v_b - v_a) t exactly */
  int i = 5 * 50; /* t = 5 s */
  assert_true(fabs(a.t[i] - 5.0) < 1e-9);
  assert_true(fabs(e[a.n + i] - 1.5 * 0.002 * 5.0 / BW_DEG) < 1e-6);
  bw_traj_free(&a), bw_traj_free(&b);
  /* with psi held, at equal distance along the paths (the same circle) there
   * is no error but the polylines' chords */
  x->def.nroll = 1;
  needle_path(x, 1.5, 0.01, &a);
  needle_path(x, 1.5, 0.012, &b);
  assert_int_equal(bw_path_compare(&a, &b, 0.2, e, e + a.n, &d, err, sizeof err), BW_OK);
  print_message("faster needle, psi held: %.3g mm at equal time, %.3g mm at equal distance\n", 1e3 * d.max_m,
                1e3 * d.dist_max_m);
  assert_true(d.dist_n == a.n && d.dist_max_m < 1e-6 && d.max_m > 0.01);
  free(e);
  bw_traj_free(&a), bw_traj_free(&b);
  free(x);
}

/* least squares recover a needle path's own curvature and speed, from a
 * guess 35 % and 60 % off, with the residual at rounding level */
static void test_fit_recovers(void **state) {
  (void)state;
  bw_spec_reduced *x = schedule_reduced(10);
  bw_traj ref;
  needle_path(x, 1.3, 0.0125, &ref);
  for (int k = 0; k < 2; ++k) { /* the shell origin, the nose */
    bw_needle_fit f;
    assert_int_equal(bw_needle_fit_path(&x->def, &ref, 0.2 * k, 2.0, 0.02, &f, err, sizeof err), BW_OK);
    print_message("fit at %g m: kappa %.12g speed %.12g, rms %.3g m (before %.3g), %d iterations\n", 0.2 * k,
                  f.curvature_per_m, f.speed_m_s, f.rms_m, f.rms0_m, f.iterations);
    assert_true(f.converged && !f.tabulated && isnan(f.table_scale));
    assert_true(fabs(f.curvature_per_m - 1.3) < 1e-7 * 1.3);
    assert_true(fabs(f.speed_m_s - 0.0125) < 1e-7 * 0.0125);
    assert_true(f.rms_m < 1e-9 && f.max_m < 1e-9 && f.rms0_m > 0.01);
  }
  bw_traj_free(&ref);
  free(x);
}

/* a turn table of n rows at psi = 0, 360/n, ...: the plain needle's circle
 * kappa (speed 1, no sideslip), or with asym an asymmetric one (a speed,
 * sideslip and turn rates that are no circle, as the balance gives) */
static void make_table(double kappa, int asym, int n, bw_needle_twist *rows) {
  for (int i = 0; i < n; ++i) {
    double p = 2.0 * BW_PI * i / n;
    rows[i].psi_rad = p;
    rows[i].speed = asym ? 1.0 + 0.2 * sin(p) : 1.0;
    rows[i].slip[0] = asym ? 0.05 * cos(p) : 0.0;
    rows[i].slip[1] = asym ? -0.02 + 0.01 * sin(p) : 0.0;
    rows[i].turn[0] = -kappa * sin(p) - (asym ? 0.4 : 0.0);
    rows[i].turn[1] = kappa * cos(p) * (asym ? 1.2 : 1.0);
  }
}

static void sample(const bw_needle_def *d, const bw_kin_point *roll, int nroll, const double *t, int n,
                   bw_needle_pose *out) {
  if (bw_needle_sample(d, roll, nroll, t, n, out, err, sizeof err) != BW_OK) fail_msg("needle: %s", err);
}

/* the tabulated model with psi held is one screw motion of the body twist
 * v = u (1, slip), w = u (0, turn) (scaled): with v . w = 0 a circle about the
 * centre (w x v) / |w|^2 in the plane normal to w, every material point at
 * its own constant distance (the body origin |v| / |w|, the nose |c - x e1|);
 * otherwise a helix, back to the start orientation after one turn, T = 2 pi /
 * (u |w|), and advanced by 2 pi (v . w) / |w|^2 along w. The plain needle's
 * circle as a table gives the plain needle's path: exactly for a held
 * schedule on the table's rows, within the sub-step's interpolation while
 * spinning. */
static void test_table_kinematics(void **state) {
  (void)state;
  enum { N = 721 };
  double *t = malloc(sizeof(double) * N);
  bw_needle_pose *a = malloc(sizeof *a * N), *b = malloc(sizeof *b * N);
  for (int h = 0; h < 2; ++h) {
    bw_needle_twist row = {0.3, 1.3, {0.05, h ? -0.1 : 0.0}, {h ? -0.3 : 0.0, 1.6}};
    bw_needle_def d = bw_needle_default();
    d.table = &row;
    d.ntable = 1;
    d.table_scale = 0.9;
    d.speed_m_s = 0.01;
    const double u = d.speed_m_s * row.speed, lam = d.table_scale;
    double v[3] = {1.0, lam * row.slip[0], lam * row.slip[1]}, w[3] = {0.0, lam * row.turn[0], lam * row.turn[1]};
    double w2 = w[1] * w[1] + w[2] * w[2], vw = v[1] * w[1] + v[2] * w[2];
    double T = 2.0 * BW_PI / (u * sqrt(w2));
    for (int i = 0; i < N; ++i) t[i] = T * i / (N - 1);
    const bw_kin_point roll = {0.0, 0.7}; /* any held psi: one row */
    sample(&d, &roll, 1, t, N, a);
    double worst = 0;
    if (!h) {
      double c[3] = {w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0]};
      for (int k = 0; k < 3; ++k) c[k] /= w2;
      double r0 = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / sqrt(w2);
      double rx = sqrt((c[0] - 0.2) * (c[0] - 0.2) + c[1] * c[1] + c[2] * c[2]);
      for (int i = 0; i < N; ++i) {
        bw_traj tr = {1, 1, &a[i].t_s, a[i].pos_m, a[i].quat, NULL, NULL, NULL, NULL, NULL, NULL};
        double p[3];
        bw_traj_point(&tr, 0, 0.2, p);
        double d0 = 0, dx = 0, dn = 0;
        for (int k = 0; k < 3; ++k) {
          d0 += (a[i].pos_m[k] - c[k]) * (a[i].pos_m[k] - c[k]);
          dx += (p[k] - c[k]) * (p[k] - c[k]);
          dn += (a[i].pos_m[k] - c[k]) * w[k];
        }
        worst = fmax(worst, fmax(fabs(sqrt(d0) - r0), fmax(fabs(sqrt(dx) - rx), fabs(dn) / sqrt(w2))));
      }
      print_message("table circle: radius %.6g m (origin), %.6g m (nose); worst deviation %.3g m\n", r0, rx, worst);
      assert_true(worst < 1e-12);
    } else {
      const bw_needle_pose *e = &a[N - 1];
      for (int k = 0; k < 3; ++k) worst = fmax(worst, fabs(e->pos_m[k] - 2.0 * BW_PI * vw / (w2 * sqrt(w2)) * w[k]));
      print_message("table helix: advance %.6g m per turn; end position off by %.3g m, quat w %.15g\n",
                    2.0 * BW_PI * vw / (w2 * sqrt(w2)) * sqrt(w2), worst, e->quat[0]);
      assert_true(worst < 1e-12 && fabs(e->quat[0] - 1.0) < 1e-12);
    }
  }
  /* the plain needle's circle as a table: held schedule, then constant spin */
  bw_needle_twist rows[72];
  make_table(1.5, 0, 72, rows);
  const bw_kin_point sched[3] = {{0, 0}, {10, 0.5 * BW_PI}, {20, BW_PI}};
  for (int spin = 0; spin < 2; ++spin) {
    bw_needle_def d = bw_needle_default();
    d.curvature_per_m = 1.5;
    d.speed_m_s = 0.01;
    if (spin) d.mode = BW_NEEDLE_ROLL_SPIN, d.spin_rate_rad_s = 30.0 * BW_DEG;
    for (int i = 0; i < N; ++i) t[i] = 30.0 * i / (N - 1);
    sample(&d, sched, 3, t, N, a);
    d.table = rows;
    d.ntable = 72;
    sample(&d, sched, 3, t, N, b);
    double worst = 0;
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < 3; ++k) worst = fmax(worst, fabs(a[i].pos_m[k] - b[i].pos_m[k]));
    print_message("plain needle as a table (%s): worst %.3g m over 0.3 m\n", spin ? "spinning" : "held", worst);
    /* spinning: the table's chords of cos, sin at 5 deg carry kappa (1 - cos 2.5 deg) at worst */
    assert_true(worst < (spin ? 1e-4 : 1e-12));
  }
  free(t), free(a), free(b);
}

/* least squares recover the tabulated model's own scale and speed from a
 * synthetic path (an asymmetric table, its speed varying with psi), at the
 * nose, from a guess 25 % and 25 % off */
static void test_fit_recovers_table(void **state) {
  (void)state;
  bw_spec_reduced *x = schedule_reduced(10);
  make_table(1.4, 1, 24, x->table);
  x->def.needle.table = x->table;
  x->def.needle.ntable = 24;
  x->def.needle.table_scale = 0.8;
  x->def.speed_m_s = 0.012;
  x->def.bounded = 0;
  bw_traj ref;
  bw_run_summary sum;
  if (bw_reduced_run(&x->def, &ref, &sum, err, sizeof err) != BW_OK) fail_msg("reduced: %s", err);
  bw_needle_fit f;
  assert_int_equal(bw_needle_fit_path(&x->def, &ref, 0.2, 1.0, 0.015, &f, err, sizeof err), BW_OK);
  print_message("table fit: scale %.12g speed %.12g, rms %.3g m (before %.3g), %d iterations\n", f.table_scale,
                f.speed_m_s, f.rms_m, f.rms0_m, f.iterations);
  assert_true(f.converged && f.tabulated && isnan(f.curvature_per_m));
  assert_true(fabs(f.table_scale - 0.8) < 1e-7 * 0.8);
  assert_true(fabs(f.speed_m_s - 0.012) < 1e-7 * 0.012);
  assert_true(f.rms_m < 1e-9 && f.max_m < 1e-9 && f.rms0_m > 0.01);
  bw_traj_free(&ref);
  free(x);
}

/* the fit to a short co-simulation (the schedule scaled to T = 3 s, held as
 * in the paper's scenarios), compared at the nose (bw_spec_path_point_x).
 * The turn table itself: under held psi = 90 deg does not turn, 180 deg
 * mirrors 0. Both fits lower their residual; the reduced run with the fitted
 * values (the tabulated model: reduced.table_scale, reduced.speed_m_s)
 * reproduces the fit's residual path (two routes to the same path), and its
 * error against the 3D path is what compare.json reports. The test:
 * after the fit the tabulated model's path is within 5 % of the nose's path
 * length everywhere (measured at T = 10 s: 0.65 %), and so it is unfitted,
 * from the balance and the thrust model alone (T = 10 s: 1.4 %); the plain needle, one
 * kappa for every psi, is not (8.6 % here), nor is either model under balance
 * at T = 10 s (docs/outputs.md) */
static void test_fit_cosim(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 3);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  cosim_traj(&s, &tc, &sc);
  const double px = bw_spec_path_point_x(&s), plen = bw_traj_point_length(&tc, px);
  /* the compared point is the nose, robot.length_m ahead of the rear face
   * centre along the axis: every sample's against the axis from the recorded
   * roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll), not the quaternion
   * bw_traj_point reads */
  double enose = 0.0;
  for (int i = 0; i < tc.n; ++i) {
    const double pi_ = tc.rpy[3 * i + 1], yi = tc.rpy[3 * i + 2];
    const double e[3] = {cos(pi_) * cos(yi), cos(pi_) * sin(yi), -sin(pi_)};
    double p[3];
    bw_traj_point(&tc, i, px, p);
    for (int k = 0; k < 3; ++k) enose = fmax(enose, fabs(p[k] - (tc.pos[3 * i + k] + s.robot.length_m * e[k])));
  }
  assert_true(enose < 1e-9 && plen > 0.1);
  bw_spec_reduced *x = malloc(sizeof *x);
  assert_int_equal(bw_spec_reduced_def(&s, x, err, sizeof err), BW_OK);
  double tend = tc.t[tc.n - 1], v0 = sc.path_length_m / tend;
  bw_needle_fit f, g;
  assert_int_equal(bw_needle_fit_path(&x->def, &tc, px, x->def.needle.curvature_per_m, v0, &f, err, sizeof err),
                   BW_OK);
  assert_true(f.converged && f.rms_m < f.rms0_m);
  /* the tabulated model */
  bw_spec st = s;
  st.reduced.kinematics = BW_KIN_TABLE;
  assert_int_equal(bw_spec_reduced_def(&st, x, err, sizeof err), BW_OK);
  const bw_needle_twist *row = x->table;
  assert_int_equal(x->def.needle.ntable, 24);
  print_message("table (held): psi 0: speed %.4g, slip %.4g, turn %.4g 1/m; psi 90: speed %.4g, turn %.3g %.3g; "
                "psi 180: speed %.4g, slip %.4g, turn %.4g 1/m\n", row[0].speed, row[0].slip[0], row[0].turn[1],
                row[6].speed, row[6].turn[0], row[6].turn[1], row[12].speed, row[12].slip[0], row[12].turn[1]);
  assert_true(fabs(row[6].turn[0]) < 1e-9 && fabs(row[6].turn[1]) < 1e-9 && row[0].turn[1] > 1.0);
  assert_true(fabs(row[12].turn[1] + row[0].turn[1]) < 0.02 * row[0].turn[1]);
  assert_true(fabs(row[12].slip[0] + row[0].slip[0]) < 0.02 * fabs(row[0].slip[0]) + 1e-4);
  assert_true(row[0].turn[0] == 0 && row[0].slip[1] == 0 && row[0].speed == 1.0);
  assert_int_equal(bw_needle_fit_path(&x->def, &tc, px, 1.0, v0, &g, err, sizeof err), BW_OK);
  assert_true(g.converged && g.rms_m < g.rms0_m);
  print_message("cosim: nose path %.4g m; needle fit kappa %.4g 1/m, %.4g mm/s: max %.3g mm = %.3g of it; "
                "table fit scale %.4g, %.4g mm/s: rms %.3g -> %.3g mm, max %.3g mm = %.3g of it\n", plen,
                f.curvature_per_m, 1e3 * f.speed_m_s, 1e3 * f.max_m, f.max_m / plen, g.table_scale,
                1e3 * g.speed_m_s, 1e3 * g.rms0_m, 1e3 * g.rms_m, 1e3 * g.max_m, g.max_m / plen);
  assert_true(g.max_m < 0.05 * plen);
  assert_true(g.max_m < f.max_m);
  assert_true(fabs(g.table_scale - 1.0) < 0.2);
  /* unfitted, the tabulated model predicts the path: lambda = 1, the thrust
   * model's speed */
  assert_int_equal(bw_spec_reduced_run(&st, NULL, &tr, &sr, err, sizeof err), BW_OK);
  bw_path_diff d;
  assert_int_equal(bw_path_compare(&tc, &tr, px, NULL, NULL, &d, err, sizeof err), BW_OK);
  print_message("tabulated model unfitted (%.4g mm/s): max error %.3g mm = %.3g of the nose's path\n",
                1e3 * sr.mean_axial_speed_m_s, 1e3 * d.max_m, d.max_m / plen);
  assert_true(!sr.stopped && d.n == tc.n && d.max_m < 0.05 * plen);
  bw_traj_free(&tr);
  /* the reduced run with the fitted scale and speed: the fit's residual path */
  st.reduced.table_scale = g.table_scale;
  st.reduced.speed_m_s = g.speed_m_s;
  assert_int_equal(bw_spec_reduced_run(&st, NULL, &tr, &sr, err, sizeof err), BW_OK);
  assert_false(sr.stopped);
  assert_int_equal(bw_path_compare(&tc, &tr, px, NULL, NULL, &d, err, sizeof err), BW_OK);
  assert_int_equal(d.n, tc.n);
  assert_true(fabs(d.max_m - g.max_m) < 1e-9 && fabs(d.rms_m - g.rms_m) < 1e-9);
  assert_true(d.max_m >= d.final_m && d.max_m >= d.rms_m && d.heading_max_deg >= d.heading_final_deg);
  print_message("reduced run with the fit: max error %.3g mm (at %.3g s), %.3g mm at equal distance; heading max "
                "%.3g deg\n", 1e3 * d.max_m, d.max_t_s, 1e3 * d.dist_max_m, d.heading_max_deg);
  bw_traj_free(&tc), bw_traj_free(&tr);
  free(x);
}

/* the pose-dependent model (reduced.kinematics = pose) against the
 * co-simulation, unfitted, on the schedule 0:0, T:90, 2T:180 scaled to T =
 * 2 s (8 mm mesh, 50 Hz samples), at the nose: the largest position error
 * over the nose's path length (bw_path_compare, equal times). Under held the
 * pose stays level (3 cells, the start table's rows); under balance the
 * robot sinks and pitches nose-up with the bevel facing up and the rows
 * follow it. The bounds are the measured errors plus a quarter of each
 * (docs/reduced-models.md) */
static void pose_vs_cosim(const char *weight, double T, double bound, double *rel) {
  bw_spec s;
  schedule_spec(&s, T);
  char w[64];
  snprintf(w, sizeof w, "cosim.weight=%s", weight);
  if (bw_scenario_set(&s, w, err, sizeof err) != BW_OK ||
      bw_scenario_set(&s, "reduced.kinematics=pose", err, sizeof err) != BW_OK)
    fail_msg("set: %s", err);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  cosim_traj(&s, &tc, &sc);
  assert_true(!sc.stopped);
  bw_path_diff d;
  double plen;
  reduced_vs(&s, &tc, &tr, &sr, &d, &plen);
  *rel = d.max_m / plen;
  print_message("pose model vs cosim (%s): nose path %.4g mm, max error %.3g mm = %.3g %% (at %.3g s), "
                "%.3g %% at equal distance; %ld cells, final pitch %.3g vs %.3g deg\n",
                weight, 1e3 * plen, 1e3 * d.max_m, 100 * *rel, d.max_t_s, 100 * d.dist_max_m / plen,
                sr.pose_cells, tc.rpy[3 * (tc.n - 1) + 1] / BW_DEG, tr.rpy[3 * (tr.n - 1) + 1] / BW_DEG);
  assert_true(*rel < bound);
  bw_traj_free(&tc), bw_traj_free(&tr);
}

/* the pose and table models' speeds are the cells' (rows') own, whatever the
 * first roll: the bevel facing up from the start (schedule 0:90, held, 3 s),
 * where the fin slows the robot by a quarter against the drag at psi = 0
 * that the scenario's thrust model has; the final error against the
 * co-simulation (measured 0.412 mm for the table model, 0.0484 mm for the
 * pose model, whose first stroke from rest slides as the start cell's
 * thrust model's first cycle: 0.412 mm without) bounded by 1.25 times it.
 * Normalised to the start cell or the first roll's row, as they were, the
 * models slid at the speed of psi = 0, 32 % fast (pose: 4.9 mm off after 2
 * s; table: 10.8 mm after 3 s) */
#define BOUND_FIRST_ROLL_M 0.515e-3
#define BOUND_FIRST_ROLL_POSE_M 0.0605e-3
static double first_roll_error(const bw_spec *s0, const bw_traj *tc, const char *kin) {
  bw_spec s = *s0;
  char kv[64];
  snprintf(kv, sizeof kv, "reduced.kinematics=%s", kin);
  if (bw_scenario_set(&s, kv, err, sizeof err) != BW_OK) fail_msg("set: %s", err);
  bw_traj tr;
  bw_run_summary sr;
  assert_int_equal(bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err), BW_OK);
  const double px = bw_spec_path_point_x(&s);
  bw_path_diff d;
  assert_int_equal(bw_path_compare(tc, &tr, px, NULL, NULL, &d, err, sizeof err), BW_OK);
  print_message("%s model: final error %.3g mm over %.4g mm\n", kin,
                1e3 * d.final_m, 1e3 * bw_traj_point_length(tc, px));
  const int n = d.n;
  bw_traj_free(&tr);
  assert_int_equal(n, tc->n);
  return d.final_m;
}

static void test_first_roll(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 1);
  if (bw_scenario_set(&s, "steering.schedule=0:90", err, sizeof err) != BW_OK)
    fail_msg("set: %s", err);
  bw_traj tc;
  bw_run_summary sc;
  cosim_traj(&s, &tc, &sc);
  const double pose = first_roll_error(&s, &tc, "pose"), table = first_roll_error(&s, &tc, "table");
  bw_traj_free(&tc);
  assert_true(pose < BOUND_FIRST_ROLL_POSE_M);
  assert_true(table < BOUND_FIRST_ROLL_M);
}

/* the table model on a start pitched nose-up by 5 deg with the bevel down
 * (schedule 0:180, balance, 3 s): its rows' speeds have the weight's part
 * along the start's axis, as the pose model's cells; final error against the
 * co-simulation measured 0.562 mm (the pose model's 1.08), bounded by 1.25
 * times it. Without the weight's part the rows slid at the level speed:
 * 25.4 mm off after 3 s (the level start's speed) */
#define BOUND_TABLE_PITCHED_M 0.703e-3
static void test_table_pitched(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 1);
  if (bw_scenario_set(&s, "steering.schedule=0:180", err, sizeof err) != BW_OK ||
      bw_scenario_set(&s, "robot.start_rpy_deg=0, -5, 0", err, sizeof err) != BW_OK ||
      bw_scenario_set(&s, "cosim.weight=balance", err, sizeof err) != BW_OK)
    fail_msg("set: %s", err);
  bw_traj tc;
  bw_run_summary sc;
  cosim_traj(&s, &tc, &sc);
  const double table = first_roll_error(&s, &tc, "table");
  bw_traj_free(&tc);
  assert_true(table < BOUND_TABLE_PITCHED_M);
}

static void test_pose_cosim(void **state) {
  (void)state;
  double held, bal;
  /* measured: held 2.62 % (at 0.54 s, inside a stroke: the model slides
   * at its mean speed through the stroke; 2.50 % in the first stroke before
   * the model's first stroke from rest, the bound kept from then), balance
   * 2.66 % (74 cells; 2.69 % before the first stroke, 2.79 % before the
   * tip's lag); bounds 1.25 times the measured (held: 1.19) */
  pose_vs_cosim("held", 2, 0.0313, &held);
  pose_vs_cosim("balance", 2, 0.0333, &bal);
}

/* the spin of the duty-cycled runs (docs/reduced-models.md): P = 20 mm, d =
 * 0.5, a 20000 deg/s motor of 0.07 N m */
static void spin_spec(bw_spec *s, const char *weight, double depth_m, double T) {
  schedule_spec(s, T);
  char w[64], dep[64], dur[64];
  snprintf(w, sizeof w, "cosim.weight=%s", weight);
  snprintf(dep, sizeof dep, "robot.depth_m=%.17g", depth_m);
  snprintf(dur, sizeof dur, "sim.duration_s=%.17g", T);
  const char *kv[] = {"steering.schedule=0:0", "steering.spin_period_m=0.02", "steering.spin_duty=0.5",
                      "actuator.tip_rate_deg_s=20000", "actuator.tip_torque_nm=0.07", w, dep, dur};
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; ++i)
    if (bw_scenario_set(s, kv[i], err, sizeof err) != BW_OK) fail_msg("%s: %s", kv[i], err);
}

/* The pose model's first stroke from rest on a duty cycle by distance
 * counts the forward sliding of the start cell's first cycle, as the
 * co-simulation's tip does, not its net displacement times the steady
 * strokes' forward-to-net ratio. Held, pitched nose-up by 5 deg with the
 * axis centre 27 mm deep, where the steady strokes slide 3.1 mm forward and
 * 2.2 back, 1 s: the tip's roll on the shell at the first stroke's end,
 * measured 95.28 deg against the co-simulation's 98.35, and the nose at 1 s,
 * 1.063 mm apart, bounded by 1.25 times the differences (counting the net
 * displacement the model's tip spun a whole turn in the first stroke, 360
 * deg, and the nose ended 5.70 mm off). The first stroke is the thrust
 * model's with the bounds of the rolls it sweeps (test_pose_bulk_start); its
 * 2.65 mm of forward sliding is 3 % short of the co-simulation's 2.73, as
 * the thrust model's first stroke is at a held roll (3.88 mm against 4.01
 * at 45 mm). As gains on the present roll's steady speed, the start cell's
 * first cycle gave 97.19 deg and 0.560 mm here, and 10.26 mm of error in
 * the bulk */
#define PSI_START_DEG 3.07
#define NOSE_START_M 1.063e-3
static void test_pose_start_clock(void **state) {
  (void)state;
  bw_spec s;
  spin_spec(&s, "held", 0.03, 1);
  const char *kv[] = {"robot.start_position_m=0, 0, -0.03572", "robot.start_rpy_deg=0, -5, 0",
                      "reduced.kinematics=pose"};
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; ++i)
    if (bw_scenario_set(&s, kv[i], err, sizeof err) != BW_OK) fail_msg("%s: %s", kv[i], err);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  cosim_traj(&s, &tc, &sc);
  assert_int_equal(bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err), BW_OK);
  assert_int_equal(tc.n, tr.n);
  int i1 = 0; /* the first stroke's end */
  while (i1 + 1 < tc.n && tc.t[i1] < 1.0 / s.actuator.freq_hz - 1e-9) ++i1;
  const double dpsi = fabs(tc.psi[i1] - tr.psi[i1]);
  const double px = bw_spec_path_point_x(&s);
  double pc[3], pr[3];
  bw_traj_point(&tc, tc.n - 1, px, pc);
  bw_traj_point(&tr, tr.n - 1, px, pr);
  const double dn = bw_dist3(pc, pr);
  print_message("start clock: psi at %.3g s %.5g deg (the co-simulation's %.5g), nose at %.3g s "
                "%.4g mm apart\n", tc.t[i1], tr.psi[i1] / BW_DEG, tc.psi[i1] / BW_DEG, tc.t[tc.n - 1],
                1e3 * dn);
  assert_true(dpsi < 1.25 * PSI_START_DEG * BW_DEG);
  assert_true(dn < 1.25 * NOSE_START_M);
  bw_traj_free(&tc), bw_traj_free(&tr);
}

/* The duty-cycled spin in the bulk (bench_pose's spin9deep: from 95 mm,
 * 16.5 V, a 0.13 N m motor), held, 2 s: the first spin phase and the hold
 * after it. At this depth a robot held at one roll barely moves near psi =
 * 90 deg, and the co-simulation's first stroke from rest slides 4 mm and
 * turns its tip past those rolls; the pose model's first stroke is the start
 * cell's thrust model with the bounds of the rolls the tip sweeps as it
 * follows the stroke's forward sliding. The largest nose error over the
 * nose's path length (equal times, 8 mm mesh, 50 Hz samples), measured
 * 3.27 mm of 22.92 (at 1.98 s, the hold after the first spin phase), bounded
 * by 1.25 times it; with the first stroke as gains on the present roll's
 * steady speed it was 10.26 mm (at 0.98 s): the model's first stroke slid
 * 1.9 mm, to psi = 70 deg, and crept on through the slow rolls */
/* the duty-cycled spin in the bulk: 95 mm, 16.5 V, a 0.13 N m motor, the
 * pose model with the given strokes, T s */
static void pose_spin_spec(bw_spec *s, const char *weight, const char *strokes, double T) {
  spin_spec(s, weight, 0.095, T);
  char kv[64];
  snprintf(kv, sizeof kv, "reduced.pose_strokes=%s", strokes);
  const char *kvs[] = {"actuator.volts=16.5", "actuator.tip_torque_nm=0.13", "reduced.kinematics=pose", kv};
  for (size_t i = 0; i < sizeof kvs / sizeof kvs[0]; ++i)
    if (bw_scenario_set(s, kvs[i], err, sizeof err) != BW_OK) fail_msg("%s: %s", kvs[i], err);
}
#define BULK_START_REL 0.1427
static void test_pose_bulk_start(void **state) {
  (void)state;
  bw_spec s;
  pose_spin_spec(&s, "held", "mean", 2);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  cosim_traj(&s, &tc, &sc);
  assert_true(!sc.stopped);
  bw_path_diff d;
  double plen;
  reduced_vs(&s, &tc, &tr, &sr, &d, &plen);
  const double rel = d.max_m / plen;
  print_message("bulk spin start: nose path %.4g mm, max error %.3g mm = %.4g %% (at %.3g s); psi at the end "
                "%.4g deg (the co-simulation's %.4g); %ld cells\n",
                1e3 * plen, 1e3 * d.max_m, 100 * rel, d.max_t_s, tr.psi[tr.n - 1] / BW_DEG,
                tc.psi[tc.n - 1] / BW_DEG, sr.pose_cells);
  assert_true(rel < 1.25 * BULK_START_REL);
  bw_traj_free(&tc), bw_traj_free(&tr);
}

/* What rolls the shell: the tip motor's reaction past the shell's hold while
 * it accelerates and brakes the tip in every stroke of a spin phase. The two
 * rotors of bw_roll_rotor_run (shell with the inner mass, tip; the motor's
 * row and the medium's two roll rows), driven by the co-simulation's own
 * axial velocity and its roll bounds at the start, give the co-simulation's
 * shell roll: held at 30 mm (hold 0.059 N m below the motor's 0.07), 2 s,
 * measured -18.79 deg against -23.45 (19.9 %: the shell rolls in bursts, a
 * few degrees in one stroke, and the two runs' bursts fall on different
 * strokes; over 4 s -37.20 against -37.64, 1.2 %), bounded by 1.25 times
 * the 2 s difference;
 * at 45 mm the hold (0.073 N m) is above the motor's torque and neither
 * rolls at all (the rotor exactly 0) */
static void test_roll_rotor(void **state) {
  (void)state;
  for (int deep = 0; deep < 2; ++deep) {
    bw_spec s;
    spin_spec(&s, "held", deep ? 0.045 : 0.03, 2);
    bw_cosim *c = NULL;
    if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
    bw_cosim_roll_props rp;
    assert_int_equal(bw_cosim_roll_hold(c, &rp, err, sizeof err), BW_OK);
    const bw_cosim_model *m = bw_cosim_get_model(c);
    bw_cosim_data *d = bw_cosim_get_data(c);
    const int n = (int)floor(s.sim.duration_s / s.sim.dt_s + 0.5);
    double *u = calloc((size_t)n + 1, sizeof *u), phi = 0.0;
    int k = 0;
    while (bw_cosim_done(d) == BW_COSIM_RUNNING && k < n) {
      bw_cosim_state cs;
      assert_int_equal(bw_cosim_get_state(m, d, &cs, err, sizeof err), BW_OK);
      u[k++] = cs.v_axial_m_s; /* the step's from its start, as the motor reads it */
      assert_int_equal(bw_cosim_step(m, d, 1, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_get_state(m, d, &cs, err, sizeof err), BW_OK);
      const double *R = cs.pose[BW_ROBOT_SHELL].rot;
      double w = 0.0;
      for (int q = 0; q < 3; ++q) w += cs.twist[BW_ROBOT_SHELL].w_rad_s[q] * R[3 * q];
      phi += w * s.sim.dt_s;
    }
    bw_cosim_free(c);
    bw_roll_rotor_def rd;
    rd.shell_inertia_kg_m2 = rp.shell_inertia_kg_m2;
    rd.tip_inertia_kg_m2 = rp.tip_inertia_kg_m2;
    for (int q = 0; q < 2; ++q) rd.shell_hold_nm[q] = rp.shell_hold_nm[q], rd.tip_resist_nm[q] = rp.tip_resist_nm[q];
    rd.motor = bw_tipmotor_default();
    rd.motor.rate_limit_deg_s = s.actuator.tip_rate_deg_s;
    rd.motor.max_torque_nm = s.actuator.tip_torque_nm;
    rd.dt_s = s.sim.dt_s;
    bw_roll_def ro = bw_roll_default();
    ro.mode = BW_NEEDLE_ROLL_DUTY;
    ro.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
    ro.duty_period_m = s.steering.spin_period_m;
    ro.duty = s.steering.spin_duty;
    double rot, slid, psi;
    assert_int_equal(bw_roll_rotor_run(&rd, &ro, u, k, &rot, &slid, &psi, err, sizeof err), BW_OK);
    free(u);
    print_message("roll rotor at %g mm (hold %.4g N m, I %.3g / %.3g kg m^2): shell %.4g deg after %.4g mm slid "
                  "(psi %.5g deg); the co-simulation's %.4g deg\n", 1e3 * s.robot.depth_m, rp.shell_hold_nm[0],
                  rp.shell_inertia_kg_m2, rp.tip_inertia_kg_m2, rot / BW_DEG, 1e3 * slid, psi / BW_DEG, phi / BW_DEG);
    assert_true(slid > 0.03 && psi > 1.5 * BW_PI);
    if (deep) {
      assert_true(rp.shell_hold_nm[0] > s.actuator.tip_torque_nm);
      assert_true(rot == 0.0 && fabs(phi) < 1e-9);
    } else {
      assert_true(rp.shell_hold_nm[0] < s.actuator.tip_torque_nm && phi < -10 * BW_DEG);
      assert_true(fabs(rot - phi) < 1.25 * 0.199 * fabs(phi));
    }
  }
}

/* The tip's lag at a schedule step (bw_needle_def.tip_rate_rad_s): psi
 * moves at the rate limit until the error is lim / gain, then the position
 * loop's exponential, psi = target - (lim / gain) exp(-gain (t - t1)): the
 * needle's samples against the closed form to 1e-12 rad. The pose model's
 * tip then follows the co-simulation's motor on the schedule 0:0, 1:90,
 * 2:180 (held, 3 s): the largest difference of the two psi, measured
 * 0.0303 deg, bounded by 1.25 times it; at once (the lag off) it
 * is the step itself, 90 deg */
#define TIP_LAG_DEG 0.0303
static void test_tip_lag(void **state) {
  (void)state;
  enum { N = 601 };
  bw_needle_def d = bw_needle_default();
  d.speed_m_s = 0.01;
  d.tip_rate_rad_s = 360.0 * BW_DEG;
  d.tip_gain_per_s = 50.0;
  const bw_kin_point sched[2] = {{0, 0}, {1, 0.5 * BW_PI}};
  double t[N];
  static bw_needle_pose out[N];
  for (int i = 0; i < N; ++i) t[i] = 2.0 * i / (N - 1);
  sample(&d, sched, 2, t, N, out);
  const double lim = d.tip_rate_rad_s, g = d.tip_gain_per_s, t1 = 1.0 + (0.5 * BW_PI - lim / g) / lim;
  double worst = 0.0;
  for (int i = 0; i < N; ++i) {
    const double x = t[i] < 1.0 ? 0.0 : t[i] < t1 ? lim * (t[i] - 1.0) : 0.5 * BW_PI - lim / g * exp(-g * (t[i] - t1));
    worst = fmax(worst, fabs(out[i].psi_rad - x));
  }
  print_message("tip lag: psi against the closed form, worst %.3g rad (the ramp ends at %.6g s)\n", worst, t1);
  assert_true(worst < 1e-12);
  bw_spec s;
  schedule_spec(&s, 1);
  if (bw_scenario_set(&s, "reduced.kinematics=pose", err, sizeof err) != BW_OK) fail_msg("set: %s", err);
  bw_traj tc, tr;
  bw_run_summary sc, sr;
  cosim_traj(&s, &tc, &sc);
  assert_int_equal(bw_spec_reduced_run(&s, NULL, &tr, &sr, err, sizeof err), BW_OK);
  assert_int_equal(tc.n, tr.n);
  double dpsi = 0.0;
  for (int i = 0; i < tc.n; ++i) dpsi = fmax(dpsi, fabs(tc.psi[i] - tr.psi[i]));
  print_message("tip lag: pose model's psi against the co-simulation's, largest difference %.4g deg\n",
                dpsi / BW_DEG);
  assert_true(dpsi < 1.25 * TIP_LAG_DEG * BW_DEG);
  bw_traj_free(&tc), bw_traj_free(&tr);
}

/* The co-simulation's axial motion is the thrust model's with bounds that
 * move: the 1D thrust model (bw_thrust_run_opts.bounds) fed, step by step,
 * the co-simulation's own axial stick bounds (shell + tip, as the medium
 * gives them at the pose and the tip's and shell's rolls the run is at) and
 * the weight's part along its axis reproduces the co-simulation's strokes.
 * On the duty-cycled spin, (a) held at 30 mm, 2 s, the pitch held and the
 * shell rolling by -23 deg (the depth changing by 1 mm): what changes the
 * bounds is the bevel the strokes sweep; (b) bench_pose's spin run under bearing from 45 mm, 7 s, the robot
 * climbing to 12.5 mm (the axis centre) and the shell rolling by -32 deg
 * (it breaches at 7.2 s). Measured (the largest difference of one stroke's net displacement,
 * of the net and of the forward sliding at the end), bounded by 1.25 times
 * that; the same thrust model with the bounds held at the start's misses
 * the net by more than five times the replay's measured difference */
typedef struct {
  int n;
  double dt_s;
  double *f, *b, *a; /* bounds, N, and axial field, m/s^2, at the start of each step (n) */
} axial_record;
static bw_status axial_replay(void *user, double t_s, double s1_m, double forward_m, double *fwd_n,
                              double *back_n, double *accel_m_s2, char *errbuf, size_t errlen) {
  (void)s1_m, (void)forward_m, (void)errbuf, (void)errlen;
  const axial_record *r = user;
  int i = (int)floor(t_s / r->dt_s + 1e-9);
  i = i < 0 ? 0 : i >= r->n ? r->n - 1 : i;
  *fwd_n = r->f[i], *back_n = r->b[i], *accel_m_s2 = r->a[i];
  return BW_OK;
}
static void test_axial_replay(void **state) {
  (void)state;
  static const struct {
    const char *weight;
    double depth_m, T_s;
    double stroke_m, net_m, fwd_m; /* measured differences */
  } cases[] = {{"held", 0.03, 2, 0.144e-3, 0.196e-3, 0.183e-3}, {"bearing", 0.045, 7, 0.586e-3, 3.227e-3, 1.90e-3}};
  for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ++ci) {
    bw_spec s;
    spin_spec(&s, cases[ci].weight, cases[ci].depth_m, cases[ci].T_s);
    bw_cosim *c = NULL;
    if (bw_spec_cosim_create(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
    const bw_cosim_model *m = bw_cosim_get_model(c);
    bw_cosim_data *d = bw_cosim_get_data(c);
    const int n = (int)floor(s.sim.duration_s / s.sim.dt_s + 0.5);
    axial_record r = {0, s.sim.dt_s, calloc((size_t)n, sizeof(double)), calloc((size_t)n, sizeof(double)),
                      calloc((size_t)n, sizeof(double))};
    double *net = calloc((size_t)n + 1, sizeof(double)), slid = 0.0, roll = 0.0, depth = 0.0;
    assert_non_null(r.f), assert_non_null(r.b), assert_non_null(r.a), assert_non_null(net);
    while (bw_cosim_done(d) == BW_COSIM_RUNNING && r.n < n) {
      bw_cosim_state cs;
      assert_int_equal(bw_cosim_get_state(m, d, &cs, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_axial_bounds(c, &r.f[r.n], &r.b[r.n], err, sizeof err), BW_OK);
      r.a[r.n] = -s.medium.gravity_m_s2 * cs.pose[BW_ROBOT_SHELL].rot[6]; /* g . e, e the axis */
      net[r.n++] = cs.net_m;
      assert_int_equal(bw_cosim_step(m, d, 1, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_get_state(m, d, &cs, err, sizeof err), BW_OK);
      net[r.n] = cs.net_m, slid = cs.slid_m, roll = cs.rpy_rad[0];
      depth = s.medium.surface_z_m - (cs.pose[BW_ROBOT_SHELL].pos_m[2] +
                                      0.5 * s.robot.length_m * cs.pose[BW_ROBOT_SHELL].rot[6]);
    }
    bw_cosim_free(c);
    assert_int_equal(r.n, n);
    bw_thrust_def td;
    assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
    enum { NS = 64 };
    bw_thrust_sample smp[NS];
    bw_thrust_run_opts o = bw_thrust_run_default();
    o.cycles = (int)floor(s.sim.duration_s * td.freq_hz + 0.5);
    assert_true(o.cycles + 1 <= NS);
    o.sample_hz = td.freq_hz;
    o.samples = smp;
    o.sample_cap = NS;
    o.bounds = axial_replay;
    o.bounds_user = &r;
    o.bounds_dt_s = s.sim.dt_s;
    bw_thrust_summary q;
    assert_int_equal(bw_thrust_run(&td, &o, &q, err, sizeof err), BW_OK);
    const int per = (int)floor(1.0 / (td.freq_hz * s.sim.dt_s) + 0.5); /* steps a stroke */
    double worst = 0.0;
    for (int k = 0; k < o.cycles; ++k) {
      const double dc = net[(k + 1) * per] - net[k * per], dm = smp[k + 1].s1 - smp[k].s1;
      worst = fmax(worst, fabs(dm - dc));
    }
    /* the bounds held at the start's */
    td.drag_fwd_n = r.f[0], td.drag_back_n = r.b[0];
    bw_thrust_set_axial_pull(&td, r.a[0]);
    bw_thrust_run_opts o0 = bw_thrust_run_default();
    o0.cycles = o.cycles;
    bw_thrust_summary q0;
    assert_int_equal(bw_thrust_run(&td, &o0, &q0, err, sizeof err), BW_OK);
    print_message("axial replay (%s spin from %g mm, %g s, to %.3g mm deep, shell roll %.3g deg): co-simulation "
                  "net %.5g mm, forward %.5g mm; thrust model on its bounds net %.5g mm, forward %.5g mm, one "
                  "stroke at worst %.4g mm off; on the start's bounds net %.5g mm\n",
                  cases[ci].weight, 1e3 * cases[ci].depth_m, s.sim.duration_s, 1e3 * depth, roll / BW_DEG,
                  1e3 * net[n], 1e3 * slid, 1e3 * q.net_displacement_m, 1e3 * q.forward_m, 1e3 * worst,
                  1e3 * q0.net_displacement_m);
    assert_true(worst < 1.25 * cases[ci].stroke_m);
    assert_true(fabs(q.net_displacement_m - net[n]) < 1.25 * cases[ci].net_m);
    assert_true(fabs(q.forward_m - slid) < 1.25 * cases[ci].fwd_m);
    assert_true(fabs(q0.net_displacement_m - net[n]) > 5 * cases[ci].net_m);
    free(r.f), free(r.b), free(r.a), free(net);
  }
}

/* The stroke-resolved pose model (reduced.pose_strokes = resolved) on the
 * duty-cycled spin in the bulk (95 mm, 16.5 V, a 0.13 N m motor; held 3 s,
 * balance 2 s, its hundred cells): a robot held near psi = 90 deg barely moves there, and a
 * spin phase crawls where its strokes end among the slow rolls, so what
 * each stroke slides depends on the rolls it sweeps and on where the
 * lagging tip is. Measured, the largest nose error over the nose's path:
 * resolved held 0.905 %, balance 1.26 % (1.15 % over 3 s); the mean model
 * 12.2 and 11.6 % over 3 s
 * (each cell's mean speed of steady strokes with the tip held). Bounded by
 * 1.25 times the resolved model's; under held the mean model's is also
 * checked, within a quarter of its measured value and at least three times
 * the resolved one's (the two models differ in the one thing the test is
 * about) */
/* the reduced model's largest nose error against the co-simulation's tc */
static double pose_spin_error(const bw_traj *tc, const char *weight, const char *strokes, double T,
                              long *cells) {
  bw_spec s;
  pose_spin_spec(&s, weight, strokes, T);
  bw_traj tr;
  bw_run_summary sr;
  bw_path_diff d;
  double plen;
  reduced_vs(&s, tc, &tr, &sr, &d, &plen);
  print_message("pose model (%s strokes) on the bulk spin (%s, %g s): nose path %.4g mm, max error %.3g mm = "
                "%.3g %% at %.3g s; %ld cells; psi at the end %.5g deg (co-simulation %.5g)\n",
                strokes, weight, T, 1e3 * plen, 1e3 * d.max_m, 100 * d.max_m / plen, d.max_t_s, sr.pose_cells,
                tr.psi[tr.n - 1] / BW_DEG, tc->psi[tc->n - 1] / BW_DEG);
  *cells = sr.pose_cells;
  bw_traj_free(&tr);
  return d.max_m / plen;
}
static void test_pose_resolved(void **state) {
  (void)state;
  static const struct {
    const char *weight;
    double T_s;
    double resolved, mean; /* measured (mean 0: not run) */
  } cases[] = {{"held", 3, 0.00905, 0.122}, {"balance", 2, 0.0126, 0.0}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    long cr = 0, cm = 0;
    bw_spec s;
    pose_spin_spec(&s, cases[i].weight, "resolved", cases[i].T_s);
    bw_traj tc;
    bw_run_summary sc;
    cosim_traj(&s, &tc, &sc);
    assert_true(!sc.stopped);
    const double r = pose_spin_error(&tc, cases[i].weight, "resolved", cases[i].T_s, &cr);
    assert_true(r < 1.25 * cases[i].resolved);
    assert_true(cr > 0);
    if (cases[i].mean > 0) {
      /* the mean model's cells each run the thrust model over the whole
       * duration: under held they are one plane, under balance a hundred */
      const double m = pose_spin_error(&tc, cases[i].weight, "mean", cases[i].T_s, &cm);
      assert_true(m > 3 * r);
      assert_true(fabs(m - cases[i].mean) < 0.25 * cases[i].mean);
    }
    bw_traj_free(&tc);
  }
}

/* the S-curve robot (schedule_spec's) under balance placed as the pose
 * table's cells place it: level in roll, pitched by pitch_deg (nose down
 * positive), its axis centre at depth, the tip held at psi (no schedule) */
static bw_cosim *placed(double psi_deg, double pitch_deg, double depth_m) {
  bw_spec s;
  schedule_spec(&s, 1.0);
  set(&s, "cosim.weight=balance");
  s.steering.schedule[0] = '\0';
  s.steering.roll_deg = psi_deg;
  s.robot.start_rpy_deg[0] = 0.0, s.robot.start_rpy_deg[1] = pitch_deg, s.robot.start_rpy_deg[2] = 0.0;
  double pos[3], q[4];
  bw_spec_start_pose(&s, pos, q);
  set(&s, "robot.start_position_m=%.17g, %.17g, %.17g", pos[0], pos[1],
      s.medium.surface_z_m - depth_m + 0.5 * s.robot.length_m * sin(pitch_deg * BW_DEG));
  bw_cosim *c = NULL;
  if (bw_spec_cosim_create_pose(&s, &c, err, sizeof err) != BW_OK) fail_msg("create: %s", err);
  return c;
}

/* both balances (forward, backward) at psi, 45 mm, continued from level in
 * steps of step_deg down to pitch_deg: r[d], residuals res[d] */
static void continued(double psi_deg, double pitch_deg, double step_deg, double r[2][4], double res[2]) {
  const int n = (int)lround(fabs(pitch_deg) / step_deg);
  for (int j = 0; j <= n; ++j) {
    bw_cosim *c = placed(psi_deg, -step_deg * j, 0.045);
    for (int d = 0; d < 2; ++d) {
      double g[4];
      memcpy(g, r[d], sizeof g);
      bw_status st = j == 0 ? bw_cosim_steer_now(c, d, r[d], &res[d], err, sizeof err)
                            : bw_cosim_steer_from(c, d, g, r[d], &res[d], err, sizeof err);
      if (st != BW_OK) fail_msg("%s", err);
    }
    bw_cosim_free(c);
  }
}

/* The balance continued from a neighbouring pose (bw_cosim_steer_from), as
 * the pose table's cells are solved (docs/reduced-models.md). At psi = 90
 * deg, 45 mm, pitched 12.5 deg nose up, both balances solved cold are the
 * law's corner (pure axial motion, accepted as a generalized solution with
 * |G| of newtons: measured 2.8 N forward, 4.1 N backward); continued from
 * level they are sliding roots below the solve's 10 mN floor (measured
 * forward k2 = -2.36 1/m, 0.3 mN: the running co-simulation pitches up at
 * -2.58 to -2.37 1/m between 16 and 20 s of the 30 s S-curve, at pitches of
 * -12.2 to -13.4 deg; backward k2 = 0.96 1/m, 0.4 mN), the same root in
 * steps of 2.5 and 0.5 deg (k2 within 0.011 and 0.005 1/m measured; 0.05
 * asserted). A root continued from itself stays (|G| not above its own,
 * r within 1e-3); a guess of zeros is the cold solve, bit for bit; a guess
 * that is not finite is refused, the state left as it was. */
static void test_steer_continued(void **state) {
  (void)state;
  double r[2][4] = {{0}}, res[2], f[2][4] = {{0}}, fres[2];
  continued(90.0, -12.5, 2.5, r, res);
  continued(90.0, -12.5, 0.5, f, fres);
  bw_cosim *c = placed(90.0, -12.5, 0.045);
  double rc[2][4], resc[2];
  for (int d = 0; d < 2; ++d)
    assert_int_equal(bw_cosim_steer_now(c, d, rc[d], &resc[d], err, sizeof err), BW_OK);
  print_message("psi 90, pitch -12.5 deg, 45 mm: cold forward k2 %.4g |G| %.3g N, backward k2 %.4g |G| %.3g N; "
                "continued forward k2 %.4g (%.4g in 0.5 deg steps) |G| %.3g N, backward k2 %.4g (%.4g) |G| %.3g N\n",
                rc[0][2], resc[0], rc[1][2], resc[1], r[0][2], f[0][2], res[0], r[1][2], f[1][2], res[1]);
  for (int d = 0; d < 2; ++d) {
    assert_true(rc[d][0] == 0.0 && rc[d][1] == 0.0 && rc[d][2] == 0.0 && rc[d][3] == 0.0);
    assert_true(resc[d] > 1.0);
    assert_true(res[d] < 0.01 && fres[d] < 0.01);
    assert_true(fabs(r[d][2] - f[d][2]) < 0.05 && fabs(r[d][3] - f[d][3]) < 0.05);
  }
  assert_true(r[0][2] < -1.0); /* forward: pitching up */
  assert_true(r[1][2] > 0.5);  /* backward: the other way */
  for (int d = 0; d < 2; ++d) {
    double again[4], resa;
    assert_int_equal(bw_cosim_steer_from(c, d, r[d], again, &resa, err, sizeof err), BW_OK);
    assert_true(resa <= res[d]);
    for (int k = 0; k < 4; ++k) assert_true(fabs(again[k] - r[d][k]) < 1e-3);
    const double zero[4] = {0, 0, 0, 0};
    double rz[4], resz;
    assert_int_equal(bw_cosim_steer_from(c, d, zero, rz, &resz, err, sizeof err), BW_OK);
    assert_memory_equal(rz, rc[d], sizeof rz);
  }
  const double bad[4] = {0, NAN, 0, 0};
  double rz[4], resz, r2[4], res2;
  assert_int_equal(bw_cosim_steer_from(c, 0, bad, rz, &resz, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "not finite"));
  assert_int_equal(bw_cosim_steer_now(c, 0, r2, &res2, err, sizeof err), BW_OK);
  assert_memory_equal(r2, rc[0], sizeof r2);
  bw_cosim_free(c);
}

/* the pose table's row at a node (psi, pitch, depth) of the grid g */
static void grid_row(bw_pose_grid *g, const bw_spec *s, double psi_deg, double pitch_deg, double depth_m,
                     bw_needle_twist *row) {
  /* the shell's origin (its rear face centre) and axes, pitched by p (nose
   * down positive) with the axis centre at depth */
  const double p = pitch_deg * BW_DEG, L = s->robot.length_m;
  const double R[9] = {cos(p), 0, sin(p), 0, 1, 0, -sin(p), 0, cos(p)};
  const double pos[3] = {0.2, 0.0, s->medium.surface_z_m - depth_m + 0.5 * L * sin(p)};
  bw_pose_grid_row(g, pos, R, psi_deg * BW_DEG, row);
  assert_int_equal(bw_pose_grid_status(g, err, sizeof err), BW_OK);
}

/* The pose table's cells do not depend on the order they are asked for in:
 * each is continued from the start's node along a fixed chain, so a grid
 * asked for a pitched cell first and one asked for its neighbours first in
 * another order hold the same bits; and the cell is the continued one (it
 * turns, where the cold solves' corner does not) */
static void test_pose_cells_order(void **state) {
  (void)state;
  bw_spec s;
  schedule_spec(&s, 1.0);
  set(&s, "cosim.weight=balance");
  set(&s, "reduced.kinematics=pose");
  double pos[3], q[4];
  bw_spec_start_pose(&s, pos, q); /* level: the axis centre at the origin's depth */
  const double d0 = s.medium.surface_z_m - pos[2];
  bw_needle_twist a, b, t;
  bw_pose_grid *g;
  bw_spec_pose_cells *pc;
  assert_int_equal(bw_spec_pose_grid(&s, &g, &pc, err, sizeof err), BW_OK);
  grid_row(g, &s, 90.0, -12.5, d0, &a);
  long na;
  bw_pose_grid_stats(g, &na, NULL, NULL, NULL);
  bw_pose_grid_free(g);
  bw_spec_pose_cells_free(pc);
  assert_int_equal(bw_spec_pose_grid(&s, &g, &pc, err, sizeof err), BW_OK);
  /* another row first: the cells' shared model is built from its start cell */
  grid_row(g, &s, 105.0, -12.5, d0, &t);
  grid_row(g, &s, 90.0, -7.5, d0 + 0.005, &t);
  grid_row(g, &s, 90.0, -10.0, d0, &t);
  grid_row(g, &s, 90.0, -12.5, d0, &b);
  bw_pose_grid_free(g);
  bw_spec_pose_cells_free(pc);
  print_message("pose cell at psi 90, pitch -12.5 deg: turn %.6g %.6g 1/m, speed %.6g (%ld cell solved for it)\n",
                a.turn[0], a.turn[1], a.speed, na);
  assert_memory_equal(&a, &b, sizeof a);
  /* and continued: both balances solved cold there are the corner, whose
   * row would not turn at all. Continued, the strokes' forward turn (-2.36
   * 1/m) and backward one (0.96 1/m) weighted by what the strokes slide each
   * way nearly cancel in this cell, which slides back: measured -0.089 1/m */
  assert_true(fabs(a.turn[0]) > 0.01);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_steer_continued),
      cmocka_unit_test(test_pose_cells_order),
      cmocka_unit_test(test_tip_lag),
      cmocka_unit_test(test_axial_replay),
      cmocka_unit_test(test_roll_rotor),
      cmocka_unit_test(test_pose_start_clock),
      cmocka_unit_test(test_pose_bulk_start),
      cmocka_unit_test(test_pose_resolved),
      cmocka_unit_test(test_pose_cosim),
      cmocka_unit_test(test_first_roll),
      cmocka_unit_test(test_table_pitched),
      cmocka_unit_test(test_path_compare),
      cmocka_unit_test(test_fit_recovers),
      cmocka_unit_test(test_table_kinematics),
      cmocka_unit_test(test_fit_recovers_table),
      cmocka_unit_test(test_fit_cosim),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
