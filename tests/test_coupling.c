/* tests/test_coupling.c — the co-simulation loop (cosim/include/cosim.h): the 1-D
 * reduction to the exact thrust model, a symmetric tip going straight, the
 * quasi-static steering balance, the disturbed volume, determinism across
 * threads, divergence and interruption. Runs are short and meshes coarse
 * where the claim allows (ASan). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <omp.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cosim.h"
#include "engine.h"
#include "spec_defs.h"

static char err[2048];

#include "test_spec.h"

static bw_status run_spec(const bw_spec *s, bw_traj *t, bw_run_summary *sum,
                          const bw_cosim_hooks *h) {
  bw_cosim *c = NULL;
  bw_status st = bw_spec_cosim_create(s, &c, err, sizeof err);
  if (st != BW_OK) fail_msg("create: %s", err);
  st = bw_cosim_run(c, t, sum, h, err, sizeof err);
  bw_cosim_free(c);
  return st;
}

/* the s_curve actuator (5 Hz, 2 N), stop in front: the shell moves forward */
#define FORWARD "actuator.freq_hz=5", "actuator.fmax_n=2", "robot.stop_side=front"

/* 1-D check mode through the coupling vs the exact event-driven thrust model
 * (bw_thrust_run) with the same drag: the robot is the reduced model
 * discretised in time, error O(dt) (docs/cosim.md: 0.64 % at 5e-4 s) */
static void test_check_1d_matches_thrust(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "sim.duration_s=4", "sim.dt_s=5e-4", "sim.sample_hz=50",
            "cosim.check_1d=true", NULL);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL), BW_OK);
  bw_thrust_def td;
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 20;
  bw_thrust_summary ts;
  assert_int_equal(bw_thrust_run(&td, &o, &ts, err, sizeof err), BW_OK);
  double rel = sum.net_displacement_m / ts.net_displacement_m - 1.0;
  assert_true(fabs(ts.net_displacement_m) > 0.05); /* a real displacement */
  assert_true(fabs(rel) < 0.01);
  /* the trajectory stays on the axis */
  for (int i = 0; i < t.n; ++i) {
    assert_true(fabs(t.pos[3 * i + 1]) < 1e-6);
    assert_true(fabs(t.pos[3 * i + 2] + 0.045) < 1e-6);
  }
  bw_traj_free(&t);
}

/* the full 3D robot with a flat front under the paper law: its axial stick
 * bound and kinetic resistance are both the mesh's Σ μσA, so given that drag
 * the reduced model must be reproduced as in 1-D */
static void test_paper_3d_matches_thrust(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "sim.duration_s=4", "sim.dt_s=5e-4", "sim.sample_hz=50",
            "robot.bevel_deg=90", "cosim.mesh_edge_m=0.012", NULL);
  bw_cosim *c;
  assert_int_equal(bw_spec_cosim_create(&s, &c, err, sizeof err), BW_OK);
  double fwd, back;
  assert_int_equal(bw_cosim_axial_bounds(c, &fwd, &back, err, sizeof err), BW_OK);
  /* Σ μσA over the buried robot: within the mesh's area error of the closed form */
  double f1 = bw_thrust_cylinder_drag(0.2, 0.5, 1510, 9.81, 0.045, 0.016, 0.2);
  assert_true(fabs(fwd / f1 - 1) < 0.03);
  assert_true(fwd == back);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(bw_cosim_run(c, &t, &sum, NULL, err, sizeof err), BW_OK);
  bw_cosim_free(c);
  bw_thrust_def td;
  assert_int_equal(bw_spec_thrust_def(&s, &td, NULL, err, sizeof err), BW_OK);
  td.drag_fwd_n = fwd;
  td.drag_back_n = back;
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 20;
  bw_thrust_summary ts;
  assert_int_equal(bw_thrust_run(&td, &o, &ts, err, sizeof err), BW_OK);
  assert_true(fabs(sum.net_displacement_m / ts.net_displacement_m - 1.0) < 0.01);
  bw_traj_free(&t);
}

/* a symmetric tip (flat front) under rft goes straight */
static void test_symmetric_tip_goes_straight(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "medium.law=rft", "cosim.weight=held", "robot.bevel_deg=90", "sim.duration_s=3",
            "sim.dt_s=1e-3", "sim.sample_hz=20", "cosim.mesh_edge_m=0.012", NULL);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL), BW_OK);
  assert_true(sum.path_length_m > 0.03);
  double drift = 0;
  for (int i = 0; i < t.n; ++i) {
    drift = fmax(drift, fabs(t.pos[3 * i + 1]));
    drift = fmax(drift, fabs(t.pos[3 * i + 2] + 0.045));
  }
  assert_true(drift < 0.01 * sum.path_length_m);
  assert_true(fabs(sum.final_rpy_deg[2]) < 0.1);
  bw_traj_free(&t);
}

/* ---- the independent steering balance ---- */

/* the robot's surface in the body frame without the plane where shell and tip
 * touch (no sand there), from bw_spec_robot_mesh */
static void facing_robot_mesh(const bw_spec *s, bw_mesh *out) {
  bw_mesh m;
  assert_int_equal(bw_spec_robot_mesh(s, &m, err, sizeof err), BW_OK);
  bw_robot_geometry_def g;
  assert_int_equal(bw_spec_geometry(s, &g, err, sizeof err), BW_OK);
  double plane = bw_robot_geometry_dims(&g).shell_len_m;
  int *tri = malloc(sizeof(int) * 3 * (size_t)m.nfacet), nt = 0;
  for (int i = 0; i < m.nfacet; ++i) {
    if (fabs(m.cx[i] - plane) < 1e-9 && fabs(m.nx[i]) > 0.999999) continue;
    memcpy(&tri[3 * nt++], &m.tri[3 * i], 3 * sizeof(int));
  }
  assert_int_equal(bw_mesh_from_triangles(m.vert, m.nvert, tri, nt, out, err, sizeof err), BW_OK);
  free(tri);
  bw_mesh_free(&m);
}

typedef struct {
  bw_medium med;
  bw_mesh mesh;
  bw_medium_work work;
  bw_pose pose;
  double ref[3];
  double sg;
} balance;

/* lateral force (y) and yaw moment (z) for the unit twist (sg x + s y, k z) */
static void lateral(balance *b, double sl, double k, double *fy, double *mz) {
  bw_twist tw = {{b->sg, sl, 0}, {0, 0, k}};
  bw_medium_result r;
  assert_int_equal(bw_medium_eval(&b->med, &b->mesh, &b->work, &b->pose, &tw, b->ref, NULL, 0,
                                  NULL, &r, err, sizeof err),
                   BW_OK);
  *fy = r.force_n[1];
  *mz = r.moment_nm[2];
}

/* for a curvature k, the sideslip with zero lateral force (bisection) */
static double slip_for(balance *b, double k) {
  double lo = -0.5, hi = 0.5, flo, fhi, m;
  lateral(b, lo, k, &flo, &m);
  lateral(b, hi, k, &fhi, &m);
  assert_true(flo * fhi < 0);
  for (int it = 0; it < 40; ++it) {
    double mid = 0.5 * (lo + hi), f;
    lateral(b, mid, k, &f, &m);
    if ((f < 0) == (flo < 0)) lo = mid, flo = f;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* the curvature (turn rate per unit axial speed, rad/m) at which the medium's
 * lateral force and yaw moment both vanish: nested bisection */
static double balance_curvature(balance *b) {
  double lo = -2.0, hi = 2.0, f, mlo, mhi, m;
  lateral(b, slip_for(b, lo), lo, &f, &mlo);
  lateral(b, slip_for(b, hi), hi, &f, &mhi);
  assert_true(mlo * mhi < 0);
  for (int it = 0; it < 30; ++it) {
    double mid = 0.5 * (lo + hi);
    lateral(b, slip_for(b, mid), mid, &f, &m);
    if ((m < 0) == (mlo < 0)) lo = mid, mlo = m;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

typedef struct {
  double dist_fwd, dist_back, dt;
} path_acc;

static bw_status on_sample(void *user, const bw_traj *t, int i) {
  path_acc *a = user;
  double v = t->v_axial[i];
  if (i > 0 && v > 0) a->dist_fwd += v * a->dt;
  if (i > 0 && v < 0) a->dist_back -= v * a->dt;
  return BW_OK;
}

/* A long constant-bevel run under rft: its heading changes by the balance
 * curvature times the distance slid, forward and backward separately (the
 * bevel's wrench depends on the direction of motion) */
static void test_quasi_static_steering(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "medium.law=rft", "cosim.weight=held", "robot.bevel_deg=30", "sim.duration_s=5",
            "sim.dt_s=1e-3", "sim.sample_hz=1000", "cosim.mesh_edge_m=0.008",
            "cosim.medium_every=20", NULL); /* the default's 20 ms at this dt */
  path_acc acc = {0, 0, 1e-3};
  bw_cosim_hooks h = {0};
  h.user = &acc;
  h.sample = on_sample;
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, &h), BW_OK);
  double yaw = t.rpy[3 * (t.n - 1) + 2];

  balance b;
  assert_int_equal(bw_spec_medium(&s, &b.med, err, sizeof err), BW_OK);
  bw_spec s8 = s;
  s8.robot.mesh_edge_m = 0.008;
  facing_robot_mesh(&s8, &b.mesh);
  assert_int_equal(bw_medium_work_init(&b.work, &b.mesh, err, sizeof err), BW_OK);
  double p0[3] = {0, 0, -0.045};
  bw_pose_from_rpy(&b.pose, p0, 0, 0, 0);
  b.ref[0] = 0.1, b.ref[1] = 0, b.ref[2] = -0.045;
  b.sg = 1.0;
  double kf = balance_curvature(&b);
  b.sg = -1.0;
  double kb = balance_curvature(&b);
  bw_medium_work_free(&b.work);
  bw_mesh_free(&b.mesh);
  /* a bevel under rft turns toward its sharp side (+y) going forward */
  assert_true(kf > 0.1);
  double expect = kf * acc.dist_fwd + kb * acc.dist_back;
  print_message("steering: k_fwd %.5g k_back %.5g 1/m, slid %.5g / %.5g m, yaw %.6g expected "
                "%.6g rad, fitted R %.4g m\n",
                kf, kb, acc.dist_fwd, acc.dist_back, yaw, expect, sum.seg[0].radius_m);
  assert_true(fabs(yaw / expect - 1.0) < 0.05);
  bw_traj_free(&t);
}

/* the swept soil of a straight run of length l: pi R^2 l plus the robot's own
 * cylinder, within the voxelisation error (a surface layer of half a voxel:
 * relative error up to h / R) */
static void test_disturbed_volume(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "robot.bevel_deg=90", "sim.duration_s=4", "sim.dt_s=1e-3",
            "sim.sample_hz=10", "cosim.mesh_edge_m=0.012", "cosim.disturbed_res_m=0.002", NULL);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL), BW_OK);
  double l = t.pos[3 * (t.n - 1)] - t.pos[0];
  assert_true(l > 0.05);
  double R = 0.016, exact = BW_PI * R * R * (l + 0.2);
  print_message("disturbed: l %.4g m, %.6g m^3 vs %.6g (%.2f %%)\n", l, sum.disturbed_volume_m3,
                exact, 100 * (sum.disturbed_volume_m3 / exact - 1));
  assert_true(fabs(sum.disturbed_volume_m3 / exact - 1) < 0.002 / R);
  bw_traj_free(&t);
}

static int traj_equal(const bw_traj *a, const bw_traj *b) {
  if (a->n != b->n) return 0;
  size_t n = (size_t)a->n, d = sizeof(double);
  return !memcmp(a->t, b->t, n * d) && !memcmp(a->pos, b->pos, 3 * n * d) &&
         !memcmp(a->quat, b->quat, 4 * n * d) && !memcmp(a->rpy, b->rpy, 3 * n * d) &&
         !memcmp(a->s_rel, b->s_rel, n * d) && !memcmp(a->v_axial, b->v_axial, n * d) &&
         !memcmp(a->f_solenoid, b->f_solenoid, n * d) && !memcmp(a->psi, b->psi, n * d) &&
         !memcmp(a->state, b->state, n * sizeof(int));
}

/* same scenario twice: the same bytes; two runs on two threads: the same as
 * one after the other */
static void test_determinism(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "medium.law=rft", "sim.duration_s=1", "sim.dt_s=1e-3",
            "sim.sample_hz=100", "cosim.mesh_edge_m=0.012", "steering.schedule=0:0, 0.5:90",
            NULL);
  bw_traj a, b, p[2];
  bw_run_summary sa, sb, sp[2];
  assert_int_equal(run_spec(&s, &a, &sa, NULL), BW_OK);
  assert_int_equal(run_spec(&s, &b, &sb, NULL), BW_OK);
  assert_true(traj_equal(&a, &b));
  assert_true(sa.net_displacement_m == sb.net_displacement_m);
  assert_true(sa.disturbed_volume_m3 == sb.disturbed_volume_m3);
  bw_status st[2] = {BW_EINTERNAL, BW_EINTERNAL};
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int k = 0; k < 2; ++k) {
    char e2[256];
    bw_engine_thread_init(e2, sizeof e2);
    bw_cosim *c = NULL;
    st[k] = bw_spec_cosim_create(&s, &c, e2, sizeof e2);
    if (st[k] == BW_OK) st[k] = bw_cosim_run(c, &p[k], &sp[k], NULL, e2, sizeof e2);
    bw_cosim_free(c);
  }
  for (int k = 0; k < 2; ++k) {
    assert_int_equal(st[k], BW_OK);
    assert_true(traj_equal(&a, &p[k]));
    bw_traj_free(&p[k]);
  }
  bw_traj_free(&a);
  bw_traj_free(&b);
}

/* an absurd time step: the undamped springs blow up and the engine says so */
static void test_absurd_dt_diverges(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "sim.duration_s=20", "sim.dt_s=0.05", "sim.sample_hz=20",
            "cosim.mesh_edge_m=0.012", NULL);
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, NULL), BW_EDIVERGED);
  assert_true(sum.diverged);
  assert_non_null(strstr(err, "t ="));
  /* the samples before it are there and finite */
  assert_true(t.n >= 1);
  for (int i = 0; i < t.n; ++i) assert_true(isfinite(t.pos[3 * i]));
  bw_traj_free(&t);
}

typedef struct {
  volatile sig_atomic_t flag;
  int at;
  int nsnap;
} stopper;

/* snapshots: per-facet forces of shell and tip add up to a finite total */
static bw_status on_snapshot(void *user, const bw_cosim_snapshot *sn) {
  stopper *s = user;
  assert_int_equal(sn->npart, 2);
  assert_int_equal(sn->sample % 5, 0);
  for (int p = 0; p < sn->npart; ++p) {
    assert_non_null(sn->part[p].mesh);
    for (int i = 0; i < 3 * sn->part[p].mesh->nfacet; ++i)
      assert_true(isfinite(sn->part[p].facet_force_n[i]));
  }
  s->nsnap++;
  return BW_OK;
}

static bw_status stop_at(void *user, const bw_traj *t, int i) {
  (void)t;
  stopper *s = user;
  if (i == s->at) s->flag = 1;
  return BW_OK;
}

/* the stop flag ends the run with BW_EINTERRUPTED and a valid partial
 * trajectory and summary */
static void test_stop_flag(void **state) {
  (void)state;
  bw_spec s;
  spec_with(&s, FORWARD, "sim.duration_s=10", "sim.dt_s=5e-4", "sim.sample_hz=50",
            "cosim.mesh_edge_m=0.012", NULL);
  stopper sp = {0, 20, 0};
  bw_cosim_hooks h = {0};
  h.user = &sp;
  h.sample = stop_at;
  h.stop = &sp.flag;
  h.snapshot = on_snapshot;
  h.snapshot_every = 5;
  bw_traj t;
  bw_run_summary sum;
  assert_int_equal(run_spec(&s, &t, &sum, &h), BW_EINTERRUPTED);
  assert_int_equal(t.n, 21);
  for (int i = 0; i < t.n; ++i) assert_true(fabs(t.t[i] - i / 50.0) < 1e-9);
  assert_int_equal(sum.steps, 800);
  assert_string_equal(sum.model, "cosim");
  assert_true(isfinite(sum.net_displacement_m));
  assert_true(sum.disturbed_volume_m3 > 0);
  assert_int_equal(sp.nsnap, 5); /* samples 0, 5, 10, 15, 20 */
  bw_traj_free(&t);
}

int main(void) {
  bw_engine_init(err, sizeof err);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_check_1d_matches_thrust),
      cmocka_unit_test(test_paper_3d_matches_thrust),
      cmocka_unit_test(test_symmetric_tip_goes_straight),
      cmocka_unit_test(test_quasi_static_steering),
      cmocka_unit_test(test_disturbed_volume),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_absurd_dt_diverges),
      cmocka_unit_test(test_stop_flag),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  bw_engine_shutdown();
  return rc;
}
