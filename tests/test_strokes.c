/* tests/test_strokes.c — the stroke-resolved pose model (bw_reduced_def's
 * stroke_row), engine-free: the tip's rotor stepped against its run, the
 * body carried by the thrust model's own sliding under constant and turning
 * rows (against bw_thrust_run and the closed-form turn), the stop at the free
 * surface, the tip following a duty cycle by distance or held by the medium,
 * and bad input. The rows come from callbacks here, not from a medium. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "reduced.h"

static char err[512];

/* the bounds of the rows below, N: forward resistance below the backward one,
 * so the robot progresses and still slides back in every stroke (measured
 * over 2 s: 22.0 mm slid forward, 7.4 mm net) */
#define FWD_N 1.2
#define BACK_N 1.8

/* ---- a row callback: the same medium everywhere ---- */
typedef struct {
  bw_stroke_row row;
  int calls;
  int fail_at;       /* the call (from 1) that returns fail_st, 0: none */
  bw_status fail_st;
  double *psi;       /* the tip's roll at each read (cap of them), or NULL */
  int cap;
} row_user;

static bw_status row_const(void *user, const double pos_m[3], const double R[9], double psi_rad,
                           bw_stroke_row *row, char *e, size_t elen) {
  (void)R;
  row_user *u = user;
  ++u->calls;
  if (u->psi && u->calls <= u->cap) u->psi[u->calls - 1] = psi_rad;
  if (u->fail_at && u->calls == u->fail_at)
    return bw_errorf(u->fail_st, e, elen, "test row: no cell at depth %.3g m", -pos_m[2]);
  *row = u->row;
  return BW_OK;
}

/* ---- the thrust model alone at the rows' bounds ---- */
typedef struct {
  double fwd_n, back_n;
  double pitch_per_m; /* the axis rises by this per metre of net sliding (the
                         weight's part along it, -g sin(k s1)), rad/m; 0: level */
  double g;           /* m/s^2 */
  int n, cap;
  double *t, *s1, *fwd; /* at each read of the bounds (cap of them), or NULL */
} twin;

static bw_status twin_bounds(void *user, double t_s, double s1_m, double forward_m, double *fwd_n,
                             double *back_n, double *accel_m_s2, char *e, size_t elen) {
  (void)e, (void)elen;
  twin *w = user;
  if (w->t && w->n < w->cap) w->t[w->n] = t_s, w->s1[w->n] = s1_m, w->fwd[w->n] = forward_m;
  ++w->n;
  *fwd_n = w->fwd_n, *back_n = w->back_n;
  *accel_m_s2 = w->pitch_per_m != 0.0 ? -w->g * sin(w->pitch_per_m * s1_m) : 0.0;
  return BW_OK;
}

/* d's thrust model over d's cycles: moving = 1 cut into the pieces the
 * reduced run cuts (bounds read from twin_bounds at every event and every
 * stroke_dt_s), 0 the closed-form segments uncut at the def's drags */
static void twin_run(const bw_reduced_def *d, twin *w, int moving, bw_thrust_summary *th) {
  bw_thrust_def td = d->thrust;
  td.drag_fwd_n = w->fwd_n, td.drag_back_n = w->back_n, td.axial_accel_m_s2 = 0.0;
  w->g = td.gravity_m_s2;
  bw_thrust_run_opts o = bw_thrust_run_default();
  bw_reduced_cycles(d->duration_s, td.freq_hz, d->skip_cycles, &o.cycles, &o.skip_cycles);
  if (moving) {
    o.bounds = twin_bounds;
    o.bounds_user = w;
    o.bounds_dt_s = d->stroke_dt_s;
  }
  if (bw_thrust_run(&td, &o, th, err, sizeof err) != BW_OK) fail_msg("thrust: %s", err);
}

/* the robot's rotor about its axis: a shell of 0.464 kg at r = 16 mm
 * (I = m r^2 / 2), a tip of about 12 g (I = 0.5 m r^2); the reduced run holds the
 * shell itself */
#define TIP_INERTIA 1.5e-6

static bw_reduced_def base_def(double duration_s, row_user *u) {
  bw_reduced_def d = bw_reduced_default();
  d.duration_s = duration_s;
  d.sample_hz = 1000.0;
  d.skip_cycles = 0;
  d.thrust = bw_thrust_default();
  d.stroke_row = row_const;
  d.stroke_user = u;
  d.stroke_dt_s = 1e-3;
  d.rotor.shell_inertia_kg_m2 = 6e-5;
  d.rotor.tip_inertia_kg_m2 = TIP_INERTIA;
  d.rotor.motor = bw_tipmotor_default();
  d.rotor.dt_s = 1e-3;
  return d;
}

static void run_ok(const bw_reduced_def *d, bw_traj *tr, bw_run_summary *s) {
  if (bw_reduced_run(d, tr, s, err, sizeof err) != BW_OK) fail_msg("reduced: %s", err);
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* the roll target the reduced run builds from d (bw_roll_from_needle:
 * the needle def's roll fields, the schedule psi = 0 from t = 0) */
static bw_roll_def roll_of(const bw_reduced_def *d) {
  static const bw_kin_point zero = {0.0, 0.0};
  bw_roll_def r;
  bw_roll_from_needle(&d->needle, &zero, 1, &r);
  return r;
}

/* 1. bw_roll_rotor_run is bw_roll_rotor_start and n bw_roll_rotor_steps of
 * dt with the step's forward sliding max(u, 0) dt (and the clock set to
 * (k + 1) dt after step k, as the run sets it, so no sum of dt's rounding
 * enters a time-based target): the shell's roll, the distance slid and psi
 * bit for bit, under a duty cycle by distance (a turn per 5 mm) and one by
 * time (per 0.4 s), a velocity with forward and backward parts (10 mm/s
 * mean, 30 mm/s at 5 Hz), the motor's 0.2 N m at up to 3600 deg/s, the
 * shell's hold below the motor's torque (the shell rolls) and above it (the
 * shell exactly still, as actuator.h says). A loop that only adds dt to the
 * clock gives the same bits by distance; by time its shell roll was 2e-13
 * rad off (the phase edges move with the clock's rounding). */
static void test_rotor_step_is_run(void **state) {
  (void)state;
  enum { N = 20000 };
  const double dt = 1e-4;
  static double u[N];
  double fwd = 0.0;
  int back = 0;
  for (int k = 0; k < N; ++k) {
    u[k] = 0.01 + 0.03 * sin(2.0 * BW_PI * 5.0 * k * dt);
    fwd += fmax(u[k], 0.0) * dt;
    back += u[k] < 0.0;
  }
  assert_true(back > N / 10); /* the history slides back too */
  for (int basis = 0; basis < 2; ++basis)
    for (int held = 0; held < 2; ++held) {
      bw_roll_rotor_def rd;
      memset(&rd, 0, sizeof rd);
      rd.shell_inertia_kg_m2 = 6e-5;
      rd.tip_inertia_kg_m2 = TIP_INERTIA;
      rd.shell_hold_nm[0] = rd.shell_hold_nm[1] = held ? 0.5 : 0.05; /* the motor's 0.2 N m */
      rd.tip_resist_nm[0] = 0.02, rd.tip_resist_nm[1] = 0.03;
      rd.motor = bw_tipmotor_default();
      rd.motor.rate_limit_deg_s = 3600.0;
      rd.dt_s = dt;
      bw_roll_def ro = bw_roll_default();
      ro.mode = BW_NEEDLE_ROLL_DUTY;
      ro.duty = 0.5;
      ro.duty_basis = basis ? BW_NEEDLE_DUTY_TIME : BW_NEEDLE_DUTY_DISTANCE;
      ro.duty_period_m = 0.005;
      ro.duty_period_s = 0.4;
      double phi, slid, psi;
      assert_int_equal(bw_roll_rotor_run(&rd, &ro, u, N, &phi, &slid, &psi, err, sizeof err), BW_OK);
      bw_roll_rotor_state s;
      bw_roll_rotor_start(&ro, &s);
      assert_true(s.psi_rad == bw_roll_at(&ro, 0.0, 0.0) && s.shell_roll_rad == 0.0 && s.t_s == 0.0);
      for (int k = 0; k < N; ++k) {
        assert_int_equal(bw_roll_rotor_step(&rd, &ro, &s, dt, fmax(u[k], 0.0) * dt, err, sizeof err), BW_OK);
        s.t_s = (k + 1) * dt;
      }
      print_message("rotor, duty by %s, hold %g N m: shell %.6g deg, slid %.6g mm, psi %.6g deg "
                    "(run %.17g / %.17g / %.17g)\n",
                    basis ? "time" : "distance", rd.shell_hold_nm[0], s.shell_roll_rad / BW_DEG,
                    1e3 * s.slid_m, s.psi_rad / BW_DEG, phi, slid, psi);
      assert_true(same_bits(s.shell_roll_rad, phi));
      assert_true(same_bits(s.slid_m, slid));
      assert_true(same_bits(s.psi_rad, psi));
      /* the inputs did something: the slid distance is the forward sum, the
       * tip turned by several of its duty cycle's turns, the shell rolled
       * only when its hold is below the motor's torque */
      assert_true(fabs(slid - fwd) <= 1e-12 * fwd);
      assert_true(psi > 4.0 * BW_PI);
      if (held)
        assert_true(phi == 0.0);
      else
        assert_true(fabs(phi) > 0.05 * BW_DEG); /* measured 0.09 to 0.43 deg */
    }
}

/* the final sample's position and roll, pitch, yaw */
static const double *last_pos(const bw_traj *tr) { return &tr->pos[3 * (tr->n - 1)]; }
static const double *last_rpy(const bw_traj *tr) { return &tr->rpy[3 * (tr->n - 1)]; }

/* 2a. Constant rows without lateral twist: the body slides along its axis
 * by the thrust model's own net sliding. The reduced run's thrust model is
 * bw_thrust_run cut into pieces at the rows' bounds (bit for bit the twin's
 * with the same pieces), and against the closed-form segments uncut the
 * pieces restart the closed form from a rounded state: the tolerance is
 * that rounding summed over the pieces, 8 ulp of the largest travel
 * (forward_m) per piece: 0.6e-13 to 1.3e-13 m over 2067-2132 pieces
 * (measured 0.95e-16 to 5.8e-16 m). The shell rolls by roll_per_m (3 rad/m)
 * times the forward sliding (rotations about one axis add: to the same
 * rounding in angle; measured 1e-16 rad), and the axis does not leave +x
 * (the twist is along it: y, z and the pitch and yaw exactly 0). Three
 * bound pairs, N: 1.2 / 1.8 (7.4 mm net of 22.0 mm slid forward), 1.0 /
 * 2.5 (21.1 of 33.6 mm) and the default drag both ways, 1.4475 (the robot
 * slides back on net: -3.7 of 14.9 mm). */
static void test_constant_rows_net(void **state) {
  (void)state;
  const double fb[3][2] = {{FWD_N, BACK_N}, {1.0, 2.5}, {1.4475, 1.4475}};
  for (int c = 0; c < 3; ++c) {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = fb[c][0], u.row.back_n = fb[c][1];
    u.row.roll_per_m = 3.0;
    bw_reduced_def d = base_def(2.0, &u);
    bw_traj tr;
    bw_run_summary s;
    run_ok(&d, &tr, &s);
    twin w0 = {fb[c][0], fb[c][1], 0.0, 0.0, 0, 0, NULL, NULL, NULL}, w1 = w0;
    bw_thrust_summary t0, t1;
    twin_run(&d, &w0, 0, &t0);
    twin_run(&d, &w1, 1, &t1);
    const double net = t0.net_displacement_m, F = t0.forward_m;
    const double tol = 8.0 * DBL_EPSILON * F * w1.n;
    const double *p = last_pos(&tr), *rpy = last_rpy(&tr);
    print_message("constant rows %g / %g N: net %.6g mm (thrust %.6g), forward %.6g mm, %d pieces: "
                  "|net - thrust| %.3g m, |x - thrust| %.3g m (tol %.3g); roll %.9g deg, expected %.9g\n",
                  fb[c][0], fb[c][1], 1e3 * s.net_displacement_m, 1e3 * net, 1e3 * F, w1.n,
                  fabs(s.net_displacement_m - net), fabs(p[0] - net), tol, rpy[0] / BW_DEG,
                  3.0 * F / BW_DEG);
    assert_int_equal(u.calls, w1.n); /* one read per piece, the same pieces */
    assert_true(same_bits(s.net_displacement_m, t1.net_displacement_m));
    assert_true(fabs(s.net_displacement_m - net) <= tol);
    assert_true(fabs(p[0] - net) <= tol);
    assert_true(p[1] == 0.0 && p[2] == 0.0);
    assert_true(fabs(rpy[0] - 3.0 * t1.forward_m) <= 8.0 * DBL_EPSILON * 3.0 * F * w1.n);
    assert_true(rpy[1] == 0.0 && rpy[2] == 0.0);
    assert_true(fabs(tr.t[tr.n - 1] - d.duration_s) <= 1e-12 && !s.stopped);
    if (c < 2) assert_true(net > 1e-3 && F - net > 1e-3); /* progress and slides back */
    if (c == 2) assert_true(net < 0.0);
    bw_traj_free(&tr);
  }
}

/* 2b. A pure turn row: about body +z kf per metre slid forward, kb per
 * metre slid back, no slip. Turns about one fixed axis commute and add, so
 * whatever the order of forward and backward sliding inside a piece the
 * final yaw is kf F + kb (F - N) exactly, F and N the thrust run's forward
 * sliding and net (the sliding back is F - N); with kf = kb = k that is k
 * times the total sliding 2F - N. That is the exact check: the path's
 * position is not (each piece lumps its forward and backward sliding into
 * one screw, so where the body ends depends on the pieces), except for kb
 * = -kf, where every piece is the arc of curvature kf over its net sliding
 * and every sample lies on the circle of radius 1/kf through the start,
 * its heading kf N. Tolerances: rounding, 8 ulp of the angle per piece
 * (1.9e-12 to 2.4e-12 rad; measured 0.9e-15 to 3.3e-15 rad), for the
 * circle 8 ulp of the radius per piece (3e-13 m; measured 6.6e-17 m). */
static void test_turn_rows(void **state) {
  (void)state;
  const double kk[3][2] = {{20.0, 10.0}, {15.0, 15.0}, {12.0, -12.0}};
  for (int c = 0; c < 3; ++c) {
    const double kf = kk[c][0], kb = kk[c][1];
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    u.row.fwd[3] = kf, u.row.back[3] = kb;
    bw_reduced_def d = base_def(2.0, &u);
    bw_traj tr;
    bw_run_summary s;
    run_ok(&d, &tr, &s);
    twin w = {FWD_N, BACK_N, 0.0, 0.0, 0, 0, NULL, NULL, NULL};
    bw_thrust_summary th;
    twin_run(&d, &w, 1, &th);
    const double F = th.forward_m, N = th.net_displacement_m;
    const double yaw = kf * F + kb * (F - N);
    const double *rpy = last_rpy(&tr);
    const double tol = 8.0 * DBL_EPSILON * (fabs(kf) + fabs(kb)) * F * w.n;
    double circ = 0.0;
    if (kb == -kf)
      for (int i = 0; i < tr.n; ++i) {
        const double *p = &tr.pos[3 * i], a = tr.rpy[3 * i + 2];
        circ = fmax(circ, hypot(p[0] - sin(a) / kf, p[1] - (1.0 - cos(a)) / kf));
        assert_true(p[2] == 0.0);
      }
    print_message("turn row kf %g, kb %g 1/m: yaw %.17g, kf F + kb (F - N) = %.17g (diff %.3g, tol %.3g)%s",
                  kf, kb, rpy[2], yaw, rpy[2] - yaw, tol, kb == -kf ? "" : "\n");
    if (kb == -kf) print_message("; off the circle by at most %.3g m\n", circ);
    assert_int_equal(u.calls, w.n);
    assert_true(fabs(yaw) > 0.05 && fabs(yaw) < BW_PI); /* a real turn, not wrapped */
    assert_true(fabs(rpy[2] - yaw) <= tol);
    if (kf == kb) assert_true(fabs(rpy[2] - kf * (2.0 * F - N)) <= tol);
    if (kb == -kf) {
      assert_true(fabs(rpy[2] - kf * N) <= tol);
      assert_true(circ <= 8.0 * DBL_EPSILON / kf * w.n);
    }
    assert_true(rpy[0] == 0.0 && rpy[1] == 0.0);
    bw_traj_free(&tr);
  }
}

/* the axis's front end, height after net sliding n on the arc that turns
 * the level axis up at k (1/m) from depth z0: z0 + (1 - cos kn)/k + L sin kn */
static double front_z(double z0, double k, double L, double n) {
  const double th = k * n;
  return z0 + (1.0 - cos(th)) / k + L * sin(th);
}

/* 3. Breach: the body level 2 mm below the free surface, the row turning
 * its axis up at k = 4 1/m per metre of net sliding (up sliding forward,
 * down sliding back: the pose a function of the net sliding alone, an
 * exact arc). The run stops at the crossing: the axis's front end at the
 * last sample at the surface, within what the bisection leaves: 60
 * halvings of one piece (its rise, under 0.1 mm, times 2^-60: < 1e-22 m)
 * plus the rounding of the pose (a few ulp of the 0.2 m lever, 1e-16 m;
 * measured 4.3e-19 m). The crossing is where the arc's front end meets z =
 * 0, net sliding N* (solved here by bisection to the last bit), reached in
 * the piece whose end passes it, at the time the piece's linear
 * parametrisation gives: the pieces from a twin thrust run that reads the
 * same bounds and the weight's part along the rising axis, -g sin(k s1)
 * (not necessarily the same bits as the run's, which reads it from its
 * composed rotation: the tolerance is that rounding carried to the
 * crossing time, 1e-12 s; measured 0 s, at t = 0.5197 s in the 537th of
 * 541 pieces). The pitch there is k N* (to 1e-13 rad; measured 0), and the
 * summary's net displacement is the sliding to the crossing, N* (to 1e-12
 * m, a millionth of a piece's 84 um; measured 1.7e-18 m). */
static void test_breach(void **state) {
  (void)state;
  enum { CAP = 8000 };
  static double tt[CAP], ss[CAP], ff[CAP];
  const double k = 4.0, z0 = -0.002;
  row_user u;
  memset(&u, 0, sizeof u);
  u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
  u.row.fwd[2] = -k, u.row.back[2] = k; /* a turn about body -y pitches the nose up */
  bw_reduced_def d = base_def(2.0, &u);
  d.bounded = 1;
  d.bounds = bw_needle_bounds_default();
  d.bounds.length_m = d.length_m;
  d.needle.pos0_m[2] = z0;
  bw_traj tr;
  bw_run_summary s;
  run_ok(&d, &tr, &s);
  assert_true(s.stopped);
  assert_int_equal(s.stop_kind, BW_STOP_BREACHED);
  assert_non_null(strstr(s.stop_msg, "breached the surface"));
  const int n = tr.n - 1;
  double front[3], prev[3];
  bw_traj_point(&tr, n, d.bounds.length_m, front);
  bw_traj_point(&tr, n - 1, d.bounds.length_m, prev);
  /* N*: the crossing on the arc */
  double lo = 0.0, hi = 0.1;
  for (int i = 0; i < 200 && hi > lo; ++i) {
    const double m = 0.5 * (lo + hi);
    if (m == lo || m == hi) break;
    if (front_z(z0, k, d.bounds.length_m, m) > 0.0) hi = m;
    else lo = m;
  }
  const double nstar = 0.5 * (lo + hi);
  twin w = {FWD_N, BACK_N, k, 0.0, 0, CAP, tt, ss, ff}; /* the field of the rising axis */
  bw_thrust_summary th;
  twin_run(&d, &w, 1, &th);
  assert_true(w.n <= CAP);
  int j = 0;
  while (j + 1 < w.n && !(ss[j + 1] > nstar)) ++j;
  assert_true(j + 1 < w.n);
  const double tc = tt[j] + (nstar - ss[j]) / (ss[j + 1] - ss[j]) * (tt[j + 1] - tt[j]);
  print_message("breach: stopped at t = %.12g s (the arc's crossing %.12g s, diff %.3g s), the front "
                "end at z = %.3g m (%.3g m one sample before); N* = %.9g mm, from the pitch %.9g mm, "
                "the summary's net %.9g mm (diff %.3g m); %d pieces\n",
                tr.t[n], tc, tr.t[n] - tc, front[2], prev[2], 1e3 * nstar,
                -1e3 * tr.rpy[3 * n + 1] / k, 1e3 * s.net_displacement_m,
                s.net_displacement_m - nstar, u.calls);
  assert_true(front[2] > 0.0 && front[2] <= 1e-16);
  assert_true(prev[2] < 0.0);
  assert_true(tr.t[n] > tr.t[n - 1] && tr.t[n] <= tr.t[n - 1] + 1.0 / d.sample_hz);
  assert_true(fabs(tr.t[n] - tc) <= 1e-12);
  assert_true(fabs(-tr.rpy[3 * n + 1] - k * nstar) <= 1e-13);
  assert_true(fabs(s.net_displacement_m - nstar) <= 1e-12);
  bw_traj_free(&tr);
}

/* The run ends at its duration, not at the thrust model's last whole cycle:
 * with a duration of 1.02 s (not a whole number of the default def's
 * cycles) and constant rows along the axis, the summary's net displacement is the last sample's axial travel
 * (the sample at t = 1.02 s) to rounding, the thrust mean velocity that net
 * over the duration; and a crossing the axis would reach only after the
 * duration (the breach case above crosses at 0.52 s) is not reported in a
 * run of 0.505 s */
static void test_duration_end(void **state) {
  (void)state;
  row_user u;
  memset(&u, 0, sizeof u);
  u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
  bw_reduced_def d = base_def(1.02, &u);
  d.sample_hz = 100.0;
  bw_traj tr;
  bw_run_summary s;
  run_ok(&d, &tr, &s);
  const double *p = last_pos(&tr);
  print_message("duration end: last sample at %.9g s, x %.12g mm, net %.12g mm, thrust mean %.9g mm/s\n",
                tr.t[tr.n - 1], 1e3 * p[0], 1e3 * s.net_displacement_m, 1e3 * s.thrust_mean_velocity_m_s);
  assert_true(fabs(tr.t[tr.n - 1] - 1.02) < 1e-12);
  assert_true(fabs(p[0] - s.net_displacement_m) < 1e-15);
  assert_true(fabs(s.thrust_mean_velocity_m_s * 1.02 - s.net_displacement_m) < 1e-15);
  assert_true(!s.stopped);
  bw_traj_free(&tr);
  /* a duration on an event of the thrust run (0.55 s: the solenoid's edge
   * in the sixth cycle, a piece's end) ends there, the next piece not
   * stepped at zero length */
  bw_reduced_def h = base_def(0.55, &u);
  run_ok(&h, &tr, &s);
  assert_true(fabs(tr.t[tr.n - 1] - 0.55) < 1e-12 && !s.stopped);
  bw_traj_free(&tr);
  /* the same with a duty cycle by distance, whose rotor target moves */
  h.needle.mode = BW_NEEDLE_ROLL_DUTY;
  h.needle.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
  h.needle.duty_period_m = 0.004;
  h.needle.duty = 0.5;
  h.duration_s = 0.35;
  run_ok(&h, &tr, &s);
  assert_true(fabs(tr.t[tr.n - 1] - 0.35) < 1e-12 && !s.stopped);
  bw_traj_free(&tr);
  /* the breach case's rows, cut before the crossing */
  row_user b;
  memset(&b, 0, sizeof b);
  b.row.fwd_n = FWD_N, b.row.back_n = BACK_N;
  b.row.fwd[2] = -4.0, b.row.back[2] = 4.0;
  bw_reduced_def e = base_def(0.505, &b);
  e.bounded = 1;
  e.bounds = bw_needle_bounds_default();
  e.bounds.length_m = e.length_m;
  e.needle.pos0_m[2] = -0.002;
  run_ok(&e, &tr, &s);
  assert_true(!s.stopped);
  assert_true(isfinite(s.thrust_mean_velocity_m_s));
  bw_traj_free(&tr);
}

/* 4. The tip's lag. A duty cycle by distance (a turn per 4 mm slid, spinning
 * for the first half) with a motor of 10 N m against the row's 0.01 N m on
 * the tip and no rate limit to speak of (1e6 deg/s): the motor's commanded
 * rate is the target's own over the step plus the position loop's, and a
 * motor that can meet it every step (its torque above It |dw| / dt + the
 * resistance at every piece, checked here from the twin's pieces) carries
 * the error e to e (1 - gain dt): from e = 0, psi is the target
 * bw_roll_at(roll, t, slid) to rounding, one ulp of the angle (up to 38
 * rad) per piece, 1.7e-11 rad (measured 2.8e-17 rad; the target needs at
 * most 0.32 N m). With a motor of 0.005 N m, below
 * the tip's resistance, the tip's static friction holds it: psi stays at
 * its start to the rounding of the impulse balance, each step's
 * ulp(torque dt) / It of rate accumulating over n steps of dt to at most
 * n^2 dt ulp / (2 It) (1.6e-12 rad; measured 8.8e-18 rad). */
static void test_tip_lag(void **state) {
  (void)state;
  enum { CAP = 8000 };
  static double psi[CAP], tt[CAP], ss[CAP], ff[CAP];
  const double resist = 0.01;
  for (int strong = 0; strong < 2; ++strong) {
    row_user u;
    memset(&u, 0, sizeof u);
    u.psi = psi, u.cap = CAP;
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    u.row.tip_resist_nm[0] = u.row.tip_resist_nm[1] = resist;
    bw_reduced_def d = base_def(2.0, &u);
    d.needle.mode = BW_NEEDLE_ROLL_DUTY;
    d.needle.duty_basis = BW_NEEDLE_DUTY_DISTANCE;
    d.needle.duty_period_m = 0.004;
    d.needle.duty = 0.5;
    const double tau = strong ? 10.0 : 0.005;
    d.rotor.motor.max_torque_nm = tau;
    d.rotor.motor.rate_limit_deg_s = 1e6;
    bw_traj tr;
    bw_run_summary s;
    run_ok(&d, &tr, &s);
    twin w = {FWD_N, BACK_N, 0.0, 0.0, 0, CAP, tt, ss, ff};
    bw_thrust_summary th;
    twin_run(&d, &w, 1, &th);
    assert_int_equal(u.calls, w.n);
    assert_true(w.n <= CAP);
    const bw_roll_def r = roll_of(&d);
    double worst = 0.0, need = 0.0, w0 = 0.0, amax = 0.0;
    for (int i = 0; i < w.n; ++i) {
      const double tg = bw_roll_at(&r, tt[i], ff[i]);
      worst = fmax(worst, fabs(psi[i] - tg));
      amax = fmax(amax, fabs(tg));
      if (i + 1 < w.n && tt[i + 1] > tt[i]) {
        const double dtp = tt[i + 1] - tt[i], wr = (bw_roll_at(&r, tt[i + 1], ff[i + 1]) - tg) / dtp;
        need = fmax(need, TIP_INERTIA * fabs(wr - w0) / dtp + resist);
        w0 = wr;
      }
    }
    double held = 0.0;
    for (int i = 0; i < tr.n; ++i) held = fmax(held, fabs(tr.psi[i] - tr.psi[0]));
    print_message("tip lag, motor %g N m: largest |psi - target| %.3g rad over %d pieces (target up to "
                  "%.4g rad; the torque the target needs %.3g N m), psi moved by at most %.3g rad\n",
                  tau, worst, w.n, amax, need, held);
    assert_true(amax > 10.0 * BW_PI); /* the target turned, several turns */
    if (strong) {
      assert_true(need < tau);
      assert_true(worst <= amax * DBL_EPSILON * w.n);
      assert_true(held > 10.0 * BW_PI);
    } else {
      const double dt = d.stroke_dt_s, ulp = tau * dt * DBL_EPSILON;
      assert_true(held <= (double)w.n * w.n * dt * ulp / (2.0 * TIP_INERTIA));
      assert_true(fabs(psi[w.n - 1] - psi[0]) <= (double)w.n * w.n * dt * ulp / (2.0 * TIP_INERTIA));
    }
    bw_traj_free(&tr);
  }
}

/* 5. Bad input: stroke_dt_s not > 0 or not finite, the tip's inertia not >
 * 0, a row callback that fails (at the first read or later): its status
 * returned and its message in err, traj allocated but empty (n = 0; freed
 * by the caller as the header says, which ASan's leak check verifies), no
 * crash. Bounds the thrust model refuses (a negative resistance) are
 * named. */
static void test_bad_input(void **state) {
  (void)state;
  const double bad_dt[4] = {0.0, -1e-3, NAN, INFINITY};
  for (int i = 0; i < 4; ++i) {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    bw_reduced_def d = base_def(0.5, &u);
    d.stroke_dt_s = bad_dt[i];
    bw_traj tr;
    bw_run_summary s;
    err[0] = 0;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), BW_EINPUT);
    assert_non_null(strstr(err, "stroke_dt_s"));
    assert_int_equal(tr.n, 0);
    assert_int_equal(u.calls, 0);
    bw_traj_free(&tr);
  }
  const double bad_it[3] = {0.0, -1e-6, NAN};
  for (int i = 0; i < 3; ++i) {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    bw_reduced_def d = base_def(0.5, &u);
    d.rotor.tip_inertia_kg_m2 = bad_it[i];
    bw_traj tr;
    bw_run_summary s;
    err[0] = 0;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), BW_EINPUT);
    assert_non_null(strstr(err, "inertia"));
    assert_int_equal(tr.n, 0);
    bw_traj_free(&tr);
  }
  const int at[3] = {1, 2, 300};
  const bw_status fst[3] = {BW_EINPUT, BW_EIO, BW_ESOLVER};
  for (int i = 0; i < 3; ++i) {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    u.fail_at = at[i], u.fail_st = fst[i];
    bw_reduced_def d = base_def(0.5, &u);
    d.needle.pos0_m[2] = -0.05;
    bw_traj tr;
    bw_run_summary s;
    err[0] = 0;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), fst[i]);
    assert_non_null(strstr(err, "test row: no cell at depth 0.05 m"));
    assert_int_equal(u.calls, at[i]); /* nothing read after the failure */
    assert_int_equal(tr.n, 0);
    assert_true(!s.interrupted && !s.diverged);
    bw_traj_free(&tr);
  }
  /* a thrust run that diverges (|x| past a bound of 1 mm, reached in the
   * first stroke, at 22.8 ms with pieces of 1 ms): BW_EDIVERGED with the
   * thrust model's message, the summary flagged */
  {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    u.row.fwd[3] = 10.0;
    bw_reduced_def d = base_def(0.5, &u);
    d.thrust.diverge_x_m = 0.001;
    bw_traj tr;
    bw_run_summary s;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), BW_EDIVERGED);
    assert_true(s.diverged && strstr(err, "thrust: diverged at t = "));
    /* the trajectory up to the divergence, as the header says: samples
     * that are poses (the ones after the last good piece hold its pose) */
    assert_true(tr.n > 1);
    for (int i = 0; i < tr.n; ++i) {
      const double *q = &tr.quat[4 * i];
      assert_true(fabs(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0) < 1e-12);
      for (int k = 0; k < 3; ++k) assert_true(isfinite(tr.pos[3 * i + k]));
      if (i > 0) assert_true(tr.t[i] > tr.t[i - 1]);
    }
    bw_traj_free(&tr);
  }
  {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = -1.0, u.row.back_n = BACK_N;
    bw_reduced_def d = base_def(0.5, &u);
    bw_traj tr;
    bw_run_summary s;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), BW_EINPUT);
    assert_non_null(strstr(err, "stroke row"));
    assert_non_null(strstr(err, "bounds -1"));
    bw_traj_free(&tr);
  }
  /* a row that is not finite (a NaN sideslip) is refused by name, not
   * carried into the path */
  {
    row_user u;
    memset(&u, 0, sizeof u);
    u.row.fwd_n = FWD_N, u.row.back_n = BACK_N;
    u.row.fwd[0] = NAN;
    bw_reduced_def d = base_def(0.5, &u);
    bw_traj tr;
    bw_run_summary s;
    assert_int_equal(bw_reduced_run(&d, &tr, &s, err, sizeof err), BW_EINPUT);
    assert_non_null(strstr(err, "stroke row"));
    bw_traj_free(&tr);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rotor_step_is_run), cmocka_unit_test(test_constant_rows_net),
      cmocka_unit_test(test_turn_rows),         cmocka_unit_test(test_breach),
      cmocka_unit_test(test_duration_end),
      cmocka_unit_test(test_tip_lag),           cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
