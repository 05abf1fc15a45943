/* tests/test_cosim_step.c — the co-simulation's model/data split and step
 * API: stepping in chunks equals the one-shot run byte for byte, two data on
 * one model on two threads equal two serial runs, controls set between steps
 * equal the def's schedule, reset gives the start again, and the medium as
 * an interface: a provider plugged in from outside (a copy of the paper law,
 * and a state-dependent viscous bed) drives the same loop; reading the
 * balance or the bounds between steps leaves the run as it is; a run placed
 * on a model built at another pose is that pose's run. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cosim.h"

/* a short S-curve: the paper's fig. 11 robot (front stop, 20 mm fin, 5 Hz,
 * 11.5 V) under rft with heave and pitch held, the bevel turned 0 -> 180 deg
 * at flip_s; a coarse mesh keeps it cheap */
static bw_cosim_def s_curve_def(double duration_s, double flip_s) {
  bw_cosim_def d = bw_cosim_default();
  d.robot.stop_side = BW_ROBOT_STOP_FRONT;
  d.robot.geometry.fin_length_m = 0.02;
  d.robot.geometry.mesh_edge_m = 0.008;
  d.robot.solenoid.freq_hz = 5.0;
  d.robot.solenoid.volts = 11.5;
  d.medium.law = BW_LAW_RFT;
  d.weight = BW_COSIM_WEIGHT_HELD;
  d.duration_s = duration_s;
  d.sample_hz = 200.0;
  d.robot.roll.nsched = flip_s > 0 ? 2 : 1;
  d.robot.roll.sched[0].t_s = 0.0;
  d.robot.roll.sched[0].value = 0.0;
  d.robot.roll.sched[1].t_s = flip_s;
  d.robot.roll.sched[1].value = BW_PI;
  return d;
}

/* the bytes of two trajectories are the same */
static void assert_traj_equal(const bw_traj *a, const bw_traj *b) {
  assert_int_equal(a->n, b->n);
  assert_true(a->n > 1);
  assert_memory_equal(a->t, b->t, sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->pos, b->pos, 3 * sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->quat, b->quat, 4 * sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->rpy, b->rpy, 3 * sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->s_rel, b->s_rel, sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->v_axial, b->v_axial, sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->f_solenoid, b->f_solenoid, sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->psi, b->psi, sizeof(double) * (size_t)a->n);
  assert_memory_equal(a->state, b->state, sizeof(int) * (size_t)a->n);
}

/* the summaries' physics (not their wall times) are the same */
static void assert_summary_equal(const bw_run_summary *a, const bw_run_summary *b) {
  assert_memory_equal(&a->net_displacement_m, &b->net_displacement_m, sizeof(double));
  assert_memory_equal(&a->path_length_m, &b->path_length_m, sizeof(double));
  assert_memory_equal(a->final_position_m, b->final_position_m, sizeof a->final_position_m);
  assert_memory_equal(&a->disturbed_volume_m3, &b->disturbed_volume_m3, sizeof(double));
  assert_memory_equal(&a->axial_twist_mean_n, &b->axial_twist_mean_n, sizeof(double));
  assert_int_equal(a->steps, b->steps);
  assert_int_equal(a->nseg, b->nseg);
  for (int i = 0; i < a->nseg; ++i)
    assert_memory_equal(&a->seg[i].radius_m, &b->seg[i].radius_m, sizeof(double));
  assert_int_equal(a->stopped, b->stopped);
}

/* the one-shot run of d */
static void run_once(const bw_cosim_def *d, bw_traj *traj, bw_run_summary *sum) {
  char err[512] = "";
  bw_cosim *c = NULL;
  assert_int_equal(bw_cosim_create(d, &c, NULL, NULL, err, sizeof err), BW_OK);
  bw_status st = bw_cosim_run(c, traj, sum, NULL, err, sizeof err);
  if (st != BW_OK) fail_msg("%s", err);
  bw_cosim_free(c);
}

/* a data of m stepped to its end in chunks of n steps */
static void step_to_end(const bw_cosim_model *m, bw_cosim_data *d, long n) {
  char err[512] = "";
  while (bw_cosim_done(d) == BW_COSIM_RUNNING) {
    bw_status st = bw_cosim_step(m, d, n, err, sizeof err);
    if (st != BW_OK) fail_msg("%s", err);
  }
}

/* a copy of a trajectory (bw_cosim_traj's is the data's) */
static void traj_copy(const bw_traj *a, bw_traj *b) {
  char err[128];
  assert_int_equal(bw_traj_alloc(b, a->n > 0 ? a->n : 1, err, sizeof err), BW_OK);
  b->n = a->n;
  memcpy(b->t, a->t, sizeof(double) * (size_t)a->n);
  memcpy(b->pos, a->pos, 3 * sizeof(double) * (size_t)a->n);
  memcpy(b->quat, a->quat, 4 * sizeof(double) * (size_t)a->n);
  memcpy(b->rpy, a->rpy, 3 * sizeof(double) * (size_t)a->n);
  memcpy(b->s_rel, a->s_rel, sizeof(double) * (size_t)a->n);
  memcpy(b->v_axial, a->v_axial, sizeof(double) * (size_t)a->n);
  memcpy(b->f_solenoid, a->f_solenoid, sizeof(double) * (size_t)a->n);
  memcpy(b->psi, a->psi, sizeof(double) * (size_t)a->n);
  memcpy(b->state, a->state, sizeof(int) * (size_t)a->n);
}

static void test_step_equals_run(void **state) {
  (void)state;
  bw_cosim_def d = s_curve_def(1.0, 0.5);
  bw_traj a;
  bw_run_summary sa, sb;
  run_once(&d, &a, &sa);
  char err[512] = "";
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  assert_int_equal(bw_cosim_model_create(&d, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create(m, &data, err, sizeof err), BW_OK);
  /* chunks that do not divide the sample interval (10 steps) or the duration */
  step_to_end(m, data, 7);
  assert_int_equal(bw_cosim_done(data), BW_COSIM_FINISHED);
  assert_int_equal(bw_cosim_summary(m, data, &sb, err, sizeof err), BW_OK);
  assert_traj_equal(&a, bw_cosim_traj(data));
  assert_summary_equal(&sa, &sb);
  /* past the end a step does nothing */
  long steps = sb.steps;
  assert_int_equal(bw_cosim_step(m, data, 5, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_summary(m, data, &sb, err, sizeof err), BW_OK);
  assert_int_equal(sb.steps, steps);
  /* the state at the end is the trajectory's last sample */
  bw_cosim_state st;
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  const bw_traj *t = bw_cosim_traj(data);
  int last = t->n - 1;
  assert_memory_equal(st.pose[BW_ROBOT_SHELL].pos_m, &t->pos[3 * last], 3 * sizeof(double));
  assert_memory_equal(st.quat[BW_ROBOT_SHELL], &t->quat[4 * last], 4 * sizeof(double));
  assert_memory_equal(&st.tip_roll_rad, &t->psi[last], sizeof(double));
  assert_true(fabs(st.t_s - 1.0) < 1e-12);
  /* reset: the same run again, bit for bit */
  assert_int_equal(bw_cosim_reset(m, data, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  assert_true(st.t_s == 0.0 && st.step == 0);
  assert_memory_equal(st.pose[BW_ROBOT_SHELL].pos_m, d.robot.pos_m, sizeof d.robot.pos_m);
  step_to_end(m, data, 1000);
  assert_traj_equal(&a, bw_cosim_traj(data));
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
  bw_traj_free(&a);
}

/* ---- two data on one model on two threads ---- */
typedef struct {
  const bw_cosim_model *m;
  bw_traj traj;
  bw_status st;
  char err[512];
} thread_job;

static void *thread_run(void *arg) {
  thread_job *j = arg;
  j->st = bw_engine_thread_init(j->err, sizeof j->err);
  bw_cosim_data *d = NULL;
  if (j->st == BW_OK) j->st = bw_cosim_data_create(j->m, &d, j->err, sizeof j->err);
  while (j->st == BW_OK && bw_cosim_done(d) == BW_COSIM_RUNNING)
    j->st = bw_cosim_step(j->m, d, 13, j->err, sizeof j->err);
  if (j->st == BW_OK) traj_copy(bw_cosim_traj(d), &j->traj);
  bw_cosim_data_free(d);
  return NULL;
}

static void test_two_threads(void **state) {
  (void)state;
  bw_cosim_def d = s_curve_def(0.6, 0.3);
  bw_traj serial;
  bw_run_summary s;
  run_once(&d, &serial, &s);
  char err[512] = "";
  bw_cosim_model *m = NULL;
  assert_int_equal(bw_cosim_model_create(&d, &m, NULL, NULL, err, sizeof err), BW_OK);
  thread_job job[2];
  pthread_t th[2];
  memset(job, 0, sizeof job);
  for (int i = 0; i < 2; ++i) {
    job[i].m = m;
    assert_int_equal(pthread_create(&th[i], NULL, thread_run, &job[i]), 0);
  }
  for (int i = 0; i < 2; ++i) {
    pthread_join(th[i], NULL);
    if (job[i].st != BW_OK) fail_msg("thread %d: %s", i, job[i].err);
    assert_traj_equal(&serial, &job[i].traj);
    bw_traj_free(&job[i].traj);
  }
  bw_cosim_model_free(m);
  bw_traj_free(&serial);
}

/* the flip set between steps ahead of its time equals the schedule's; set
 * "now" at the same time it acts one step later, so the paths differ */
static void test_roll_control(void **state) {
  (void)state;
  const double flip = 0.4;
  bw_cosim_def d = s_curve_def(1.0, flip);
  bw_traj sched;
  bw_run_summary s;
  run_once(&d, &sched, &s);
  bw_cosim_def d0 = s_curve_def(1.0, 0.0); /* psi = 0 throughout */
  char err[512] = "";
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  assert_int_equal(bw_cosim_model_create(&d0, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create(m, &data, err, sizeof err), BW_OK);
  const long nflip = lround(flip / d0.engine.dt_s);
  assert_int_equal(bw_cosim_step(m, data, nflip - 3, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_set_roll(m, data, BW_PI, flip, err, sizeof err), BW_OK);
  step_to_end(m, data, 50);
  assert_traj_equal(&sched, bw_cosim_traj(data));
  assert_int_equal(bw_cosim_summary(m, data, &s, err, sizeof err), BW_OK);
  /* the summary's segments follow the roll commanded */
  assert_int_equal(s.nseg, 2);
  /* "now" at the flip time: one step later than the schedule */
  assert_int_equal(bw_cosim_reset(m, data, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_step(m, data, nflip, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_set_roll(m, data, BW_PI, NAN, err, sizeof err), BW_OK);
  step_to_end(m, data, 50);
  const bw_traj *t = bw_cosim_traj(data);
  assert_int_equal(t->n, sched.n);
  int differ = 0;
  for (int i = 0; i < t->n; ++i) differ |= t->psi[i] != sched.psi[i];
  assert_true(differ);
  /* one step behind: the tip, slowed by the medium's roll resistance, ends a
   * few milliradians short of the schedule's (a step at the motor's 360 deg/s
   * is 3.1 mrad) */
  const double lag = sched.psi[sched.n - 1] - t->psi[t->n - 1];
  assert_true(lag > 0.0 && lag < 0.01);
  /* spin from now continues from the current target at the given rate */
  assert_int_equal(bw_cosim_reset(m, data, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_step(m, data, 200, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_set_spin(m, data, 2.0, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_step(m, data, 400, err, sizeof err), BW_OK);
  bw_cosim_state st;
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  /* the target at the last step's start: 2 rad/s over 399 steps from 0 */
  assert_true(fabs(st.tip_roll_target_rad - 2.0 * 399 * d0.engine.dt_s) < 1e-9);
  /* a change ahead under a spin is refused with a message */
  assert_int_equal(bw_cosim_set_roll(m, data, 0.0, 0.7, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "held roll"));
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
  bw_traj_free(&sched);
}

/* the drive off: under the paper law the shell sticks (no creep) and the
 * solenoid gives no force; on again it moves */
static void test_actuator_off(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.robot.geometry.mesh_edge_m = 0.008;
  d.duration_s = 1.0;
  d.sample_hz = 100.0;
  char err[512] = "";
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  assert_int_equal(bw_cosim_model_create(&d, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create(m, &data, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_set_actuator(m, data, 0, 0.0, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_step(m, data, 1000, err, sizeof err), BW_OK);
  bw_cosim_state st;
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  assert_int_equal(st.solenoid_on, 0);
  assert_true(st.solenoid_n == 0.0);
  assert_true(fabs(st.net_m) < 1e-12);
  assert_true(fabs(st.pose[BW_ROBOT_SHELL].pos_m[0] - d.robot.pos_m[0]) < 1e-12);
  /* the bed's holding force on the shell is what the stick rows report */
  assert_int_equal(st.stick, BW_ROBOT_STICK_STICK);
  assert_int_equal(bw_cosim_set_actuator(m, data, 1, 10.0, err, sizeof err), BW_OK);
  step_to_end(m, data, 100);
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  assert_int_equal(st.solenoid_on, 1);
  const bw_traj *t = bw_cosim_traj(data);
  double fmax = 0.0;
  for (int i = 0; i < t->n; ++i) fmax = fmax > t->f_solenoid[i] ? fmax : t->f_solenoid[i];
  assert_true(fmax > 1.0 && fmax <= 2.0 + 1e-12); /* 10 V x 0.2 N/V = 2 N at most */
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
}

/* ---- providers from outside ---- */

/* the paper law through the interface, built by the test itself */
typedef struct {
  bw_medium medium;
} paper_user;
typedef struct {
  const paper_user *u;
  const bw_mesh *mesh[BW_COSIM_NPART];
  bw_medium_work work[BW_COSIM_NPART];
  bw_disturbed *map;
} paper_run;

static unsigned paper_caps(const void *user) {
  (void)user;
  return BW_MEDIUM_RATE_INDEPENDENT;
}
static void paper_close(void *inst) {
  paper_run *r = inst;
  if (!r) return;
  for (int p = 0; p < BW_COSIM_NPART; ++p) bw_medium_work_free(&r->work[p]);
  free(r);
}
static bw_status paper_open(const void *user, const bw_medium_setup *s, void **inst, char *err,
                            size_t errlen) {
  paper_run *r = calloc(1, sizeof *r);
  if (!r) return BW_ENOMEM;
  r->u = user;
  r->map = s->map;
  for (int p = 0; p < BW_COSIM_NPART; ++p) {
    r->mesh[p] = s->mesh[p];
    bw_status st = bw_medium_work_init(&r->work[p], s->mesh[p], err, errlen);
    if (st != BW_OK) {
      paper_close(r);
      return st;
    }
  }
  *inst = r;
  return BW_OK;
}
static bw_status paper_eval(void *inst, int part, const bw_pose *pose, int n,
                            const bw_twist *tw, const double ref_m[3], unsigned flags,
                            double *facet_force_n, bw_medium_result *out, char *err,
                            size_t errlen) {
  paper_run *r = inst;
  if (n <= 1)
    return bw_medium_eval(&r->u->medium, r->mesh[part], &r->work[part], pose, n == 1 ? tw : NULL,
                          ref_m, r->map, flags, facet_force_n, out, err, errlen);
  return bw_medium_eval_twists(&r->u->medium, r->mesh[part], &r->work[part], pose, n, tw, ref_m,
                               r->map, out, err, errlen);
}

static void test_provider_plugged_in(void **state) {
  (void)state;
  bw_cosim_def d = bw_cosim_default();
  d.robot.geometry.mesh_edge_m = 0.008;
  d.robot.stop_side = BW_ROBOT_STOP_FRONT;
  d.duration_s = 1.0;
  d.sample_hz = 100.0;
  bw_traj a;
  bw_run_summary sa, sb;
  run_once(&d, &a, &sa);
  assert_true(fabs(sa.net_displacement_m) > 1e-4); /* it moves: the comparison means something */
  static const bw_medium_provider prov = {"test-paper", paper_caps, paper_open, paper_close,
                                          paper_eval, NULL, NULL};
  paper_user u;
  char err[512] = "";
  assert_int_equal(bw_medium_init(&u.medium, &d.medium, err, sizeof err), BW_OK);
  d.provider = &prov;
  d.provider_user = &u;
  bw_traj b;
  run_once(&d, &b, &sb);
  assert_traj_equal(&a, &b);
  assert_summary_equal(&sa, &sb);
  bw_traj_free(&a);
  bw_traj_free(&b);
}

/* a state-dependent bed: a constant push F0 along world x on the shell and
 * viscous drag -c v on it, applied explicitly every step. Gravity off. The
 * robot's momentum changes only by the medium's impulses:
 *   P(T) - P(0) = sum_k (F0 - c v_k) dt = F0 T - c (x(T) - x(0)) + c (v_N - v_0) dt
 * (the shell moves with the velocity at the end of each step), and the mean
 * speed approaches the terminal F0 / c. A flat nose keeps every centre of
 * mass on the axis (a bevel's is off it, and the push would turn the robot). */
typedef struct {
  double f0_n, c_n_s_m;
  long calls;
} viscous_user;
typedef struct {
  viscous_user *u;
} viscous_run;
static unsigned viscous_caps(const void *user) {
  (void)user;
  return 0;
}
static bw_status viscous_open(const void *user, const bw_medium_setup *s, void **inst, char *err,
                              size_t errlen) {
  (void)s;
  (void)err;
  (void)errlen;
  viscous_run *r = calloc(1, sizeof *r);
  if (!r) return BW_ENOMEM;
  r->u = (viscous_user *)(uintptr_t)user; /* the test counts the calls */
  *inst = r;
  return BW_OK;
}
static void viscous_close(void *inst) { free(inst); }
static bw_status viscous_advance(void *inst, double t_s, double dt_s, const bw_pose pose[],
                                 const bw_twist tw[], const double ref_m[3],
                                 double force_n[][3], double moment_nm[][3], char *err,
                                 size_t errlen) {
  (void)t_s;
  (void)dt_s;
  (void)pose;
  (void)ref_m;
  (void)err;
  (void)errlen;
  viscous_run *r = inst;
  r->u->calls++;
  for (int p = 0; p < BW_COSIM_NPART; ++p)
    for (int i = 0; i < 3; ++i) force_n[p][i] = moment_nm[p][i] = 0.0;
  /* on the shell at the reference point: no moment about it */
  for (int i = 0; i < 3; ++i) force_n[0][i] = -r->u->c_n_s_m * tw[0].v_m_s[i];
  force_n[0][0] += r->u->f0_n;
  return BW_OK;
}

static void test_state_dependent_provider(void **state) {
  (void)state;
  static const bw_medium_provider prov = {"viscous", viscous_caps, viscous_open, viscous_close,
                                          NULL, NULL, viscous_advance};
  viscous_user u = {0.5, 5.0, 0};
  bw_cosim_def d = bw_cosim_default();
  d.robot.geometry.mesh_edge_m = 0.008;
  for (int i = 0; i < 3; ++i) d.gravity_m_s2[i] = 0.0;
  d.robot.solenoid.fmax_n = 0.0; /* no drive: the medium alone moves it */
  d.robot.geometry.bevel_angle_rad = BW_PI / 2;
  d.duration_s = 1.5;
  d.sample_hz = 100.0;
  d.provider = &prov;
  d.provider_user = &u;
  char err[512] = "";
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  assert_int_equal(bw_cosim_model_create(&d, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create(m, &data, err, sizeof err), BW_OK);
  step_to_end(m, data, 500);
  assert_int_equal(u.calls, lround(d.duration_s / d.engine.dt_s));
  bw_cosim_state st;
  assert_int_equal(bw_cosim_get_state(m, data, &st, err, sizeof err), BW_OK);
  double mass[BW_ROBOT_NBODY] = {0}, P = 0.0;
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body_state bs;
    bw_robot *r = bw_cosim_data_robot(data);
    assert_int_equal(bw_engine_body_get(bw_robot_engine(r),
                                        bw_robot_engine_body(r, (bw_robot_body)b), &bs),
                     BW_OK);
    bw_engine_mass bm;
    bw_engine_body_mass(bw_robot_engine(r), bw_robot_engine_body(r, (bw_robot_body)b), &bm);
    mass[b] = bm.mass_kg;
    P += mass[b] * bs.vel_m_s[0];
  }
  /* the shell's origin moved as its reference point does (no rotation) */
  const double dx = st.pose[BW_ROBOT_SHELL].pos_m[0] - d.robot.pos_m[0];
  const double T = d.duration_s, dt = d.engine.dt_s;
  const double vN = st.twist[BW_ROBOT_SHELL].v_m_s[0];
  const double expect = u.f0_n * T - u.c_n_s_m * dx + u.c_n_s_m * vN * dt;
  assert_true(fabs(P - expect) < 1e-12);
  /* no sideways motion, and the speed near the terminal F0 / c */
  assert_true(fabs(st.pose[BW_ROBOT_SHELL].pos_m[1]) < 1e-12);
  const double vt = u.f0_n / u.c_n_s_m;
  assert_true(fabs(vN - vt) < 0.05 * vt);
  /* the state reports the provider's wrench of the last step */
  assert_true(fabs(st.medium_force_n[BW_COSIM_PART_SHELL][0] -
                   (u.f0_n - u.c_n_s_m * st.twist[BW_ROBOT_SHELL].v_m_s[0])) < 0.05);
  bw_run_summary s;
  assert_int_equal(bw_cosim_summary(m, data, &s, err, sizeof err), BW_OK);
  assert_string_equal(s.drag_source, "viscous");
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
}

/* a provider lacking what its caps need is refused at model create */
static void test_provider_refused(void **state) {
  (void)state;
  static const bw_medium_provider bad = {"bad", viscous_caps, viscous_open, viscous_close, NULL,
                                         NULL, NULL};
  bw_cosim_def d = bw_cosim_default();
  d.provider = &bad;
  bw_cosim_model *m = NULL;
  bw_cosim_def_part part = BW_COSIM_DEF_NONE;
  char err[512] = "";
  assert_int_equal(bw_cosim_model_create(&d, &m, &part, NULL, err, sizeof err), BW_EINPUT);
  assert_null(m);
  assert_int_equal(part, BW_COSIM_DEF_MEDIUM);
  assert_non_null(strstr(err, "'bad'"));
}

/* ---- queries do not change the run ---- */
/* the steering balance, its row, the roll's hold and the axial bounds read
 * every 37 steps (each re-evaluates the medium at the present pose) leave the
 * run as it is, byte for byte, under each weight mode */
static void test_queries_do_not_change_the_run(void **state) {
  (void)state;
  const bw_cosim_weight modes[3] = {BW_COSIM_WEIGHT_HELD, BW_COSIM_WEIGHT_BALANCE,
                                    BW_COSIM_WEIGHT_BEARING};
  for (int w = 0; w < 3; ++w) {
    bw_cosim_def d = s_curve_def(0.6, 0.3);
    d.weight = modes[w];
    bw_traj a;
    bw_run_summary sa, sb;
    run_once(&d, &a, &sa);
    char err[512] = "";
    bw_cosim *c = NULL;
    assert_int_equal(bw_cosim_create(&d, &c, NULL, NULL, err, sizeof err), BW_OK);
    const bw_cosim_model *m = bw_cosim_get_model(c);
    bw_cosim_data *data = bw_cosim_get_data(c);
    while (bw_cosim_done(data) == BW_COSIM_RUNNING) {
      /* 37 steps: the queries fall at every phase of the medium's refresh */
      bw_status st = bw_cosim_step(m, data, 37, err, sizeof err);
      if (st != BW_OK) fail_msg("%s", err);
      double r[4], res, fwd, back;
      bw_cosim_roll_props rp;
      bw_needle_twist row;
      assert_int_equal(bw_cosim_steer_now(c, 0, r, &res, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_steer_now(c, 1, r, &res, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_steer_row(c, &row, &res, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_roll_hold(c, &rp, err, sizeof err), BW_OK);
      assert_int_equal(bw_cosim_axial_bounds(c, &fwd, &back, err, sizeof err), BW_OK);
    }
    assert_int_equal(bw_cosim_summary(m, data, &sb, err, sizeof err), BW_OK);
    assert_traj_equal(&a, bw_cosim_traj(data));
    bw_cosim_free(c);
    bw_traj_free(&a);
  }
}

/* what a co-simulation answers before its first step: both balances, the
 * axial bounds, the roll's hold (the stroke cells' queries) */
typedef struct {
  double r[2][4], res[2], fwd, back;
  bw_cosim_roll_props rp;
} start_answers;
static void answers(bw_cosim *c, start_answers *a) {
  char err[512] = "";
  memset(a, 0, sizeof *a);
  for (int d = 0; d < 2; ++d) assert_int_equal(bw_cosim_steer_now(c, d, a->r[d], &a->res[d], err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_axial_bounds(c, &a->fwd, &a->back, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_roll_hold(c, &a->rp, err, sizeof err), BW_OK);
}

/* A run placed on a model built at another pose (bw_cosim_data_create_at,
 * bw_cosim_create_at) is the run of a def with that pose and roll, byte for
 * byte, under balance (the pose enters the weight's balance) with the tip's
 * schedule replaced: its trajectory, its summary and what it answers before
 * its first step; a reset returns to the placed start; with no roll given
 * the model's is kept; the model is left as it was and to its owner; a pose
 * that is not finite or not a unit quaternion, and a model of the 1-D
 * check, are refused */
static void test_placed_run(void **state) {
  (void)state;
  bw_cosim_def a = s_curve_def(0.6, 0.3);
  a.weight = BW_COSIM_WEIGHT_BALANCE;
  bw_cosim_def b = a;
  const double p = -8.0 * BW_DEG; /* nose up */
  b.robot.pos_m[0] = 0.01, b.robot.pos_m[2] = -0.05;
  b.robot.quat[0] = cos(0.5 * p), b.robot.quat[1] = 0.0, b.robot.quat[2] = sin(0.5 * p), b.robot.quat[3] = 0.0;
  b.robot.roll.nsched = 1;
  b.robot.roll.sched[0].t_s = 0.0;
  b.robot.roll.sched[0].value = 1.2;
  bw_traj ref, ta;
  bw_run_summary sr, sa, sp;
  run_once(&b, &ref, &sr);
  run_once(&a, &ta, &sa);
  char err[512] = "";
  start_answers want, got;
  bw_cosim *cb = NULL;
  assert_int_equal(bw_cosim_create(&b, &cb, NULL, NULL, err, sizeof err), BW_OK);
  answers(cb, &want);
  bw_cosim_free(cb);
  bw_cosim_model *m = NULL;
  bw_cosim_data *data = NULL;
  assert_int_equal(bw_cosim_model_create(&a, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create_at(m, b.robot.pos_m, b.robot.quat, &b.robot.roll, &data, err, sizeof err),
                   BW_OK);
  for (int pass = 0; pass < 2; ++pass) {
    step_to_end(m, data, 7);
    assert_int_equal(bw_cosim_summary(m, data, &sp, err, sizeof err), BW_OK);
    assert_traj_equal(&ref, bw_cosim_traj(data));
    assert_summary_equal(&sr, &sp);
    assert_int_equal(bw_cosim_reset(m, data, err, sizeof err), BW_OK);
  }
  bw_cosim_data_free(data);
  /* the one-shot wrapper on it, twice: the model stays the caller's */
  for (int k = 0; k < 2; ++k) {
    bw_cosim *c = NULL;
    assert_int_equal(bw_cosim_create_at(m, b.robot.pos_m, b.robot.quat, &b.robot.roll, &c, err, sizeof err), BW_OK);
    answers(c, &got);
    assert_memory_equal(&want, &got, sizeof want);
    bw_traj t;
    assert_int_equal(bw_cosim_run(c, &t, &sp, NULL, err, sizeof err), BW_OK);
    assert_traj_equal(&ref, &t);
    assert_summary_equal(&sr, &sp);
    bw_traj_free(&t);
    bw_cosim_free(c);
  }
  /* the model's own start is still a's */
  assert_int_equal(bw_cosim_data_create(m, &data, err, sizeof err), BW_OK);
  step_to_end(m, data, 7);
  assert_int_equal(bw_cosim_summary(m, data, &sp, err, sizeof err), BW_OK);
  assert_traj_equal(&ta, bw_cosim_traj(data));
  assert_summary_equal(&sa, &sp);
  bw_cosim_data_free(data);
  data = NULL;
  const double nan3[3] = {0.0, NAN, 0.0}, q2[4] = {1.0, 0.1, 0.0, 0.0};
  assert_int_equal(bw_cosim_data_create_at(m, nan3, b.robot.quat, NULL, &data, err, sizeof err), BW_EINPUT);
  assert_null(data);
  assert_int_equal(bw_cosim_data_create_at(m, b.robot.pos_m, q2, NULL, &data, err, sizeof err), BW_EINPUT);
  assert_non_null(strstr(err, "unit quaternion"));
  bw_cosim_model_free(m);
  /* no roll given: the model's (b's roll on a model at a's pose) */
  bw_cosim_def c = b;
  memcpy(c.robot.pos_m, a.robot.pos_m, sizeof c.robot.pos_m);
  memcpy(c.robot.quat, a.robot.quat, sizeof c.robot.quat);
  assert_int_equal(bw_cosim_model_create(&c, &m, NULL, NULL, err, sizeof err), BW_OK);
  assert_int_equal(bw_cosim_data_create_at(m, b.robot.pos_m, b.robot.quat, NULL, &data, err, sizeof err), BW_OK);
  step_to_end(m, data, 7);
  assert_traj_equal(&ref, bw_cosim_traj(data));
  bw_cosim_data_free(data);
  bw_cosim_model_free(m);
  /* the 1-D check's drag belongs to its def's start */
  bw_cosim_def k = a;
  k.robot.check_1d = 1;
  assert_int_equal(bw_cosim_model_create(&k, &m, NULL, NULL, err, sizeof err), BW_OK);
  data = NULL;
  assert_int_equal(bw_cosim_data_create_at(m, b.robot.pos_m, b.robot.quat, NULL, &data, err, sizeof err), BW_EINPUT);
  assert_null(data);
  assert_non_null(strstr(err, "1-D check"));
  bw_cosim_model_free(m);
  bw_traj_free(&ref);
  bw_traj_free(&ta);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_placed_run),
      cmocka_unit_test(test_step_equals_run),       cmocka_unit_test(test_two_threads),
      cmocka_unit_test(test_roll_control),          cmocka_unit_test(test_actuator_off),
      cmocka_unit_test(test_provider_plugged_in),   cmocka_unit_test(test_state_dependent_provider),
      cmocka_unit_test(test_provider_refused),
      cmocka_unit_test(test_queries_do_not_change_the_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
