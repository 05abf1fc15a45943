/* benchmarks/bench_cosim.c — the co-simulation's speed: the realtime factor of
 * scenarios/s_curve.ini on one core at the default mesh and dt (paper law as
 * the file says, and under rft, the law that steers), its breakdown by phase,
 * the cost per step against the facet count (500 to 32,000 facets) and the
 * parallel efficiency of independent runs on 2 threads (a sweep's shape).
 * Options: --quick (shorter runs), --json FILE. */
#include "bench.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>

#include "cosim.h"
#include "cosim_cmd.h"
#include "scenario.h"
#include "spec_defs.h"
#include "engine.h"
#include "steer.h"

#ifndef BW_SOURCE_DIR
#define BW_SOURCE_DIR "."
#endif

static char err[2048];

/* the steering solve's probe: the medium on one mesh at one pose */
typedef struct {
  bw_medium med;
  bw_mesh mesh;
  bw_medium_work work;
  bw_pose pose;
  double ref[3];
} probe_ctx;

static bw_status probe(void *user, const double v[3], const double w[3], double F[3], double M[3],
                       char *e, size_t elen) {
  probe_ctx *p = user;
  bw_twist tw;
  for (int i = 0; i < 3; ++i) tw.v_m_s[i] = v[i], tw.w_rad_s[i] = w[i];
  bw_medium_result r;
  bw_status st = bw_medium_eval(&p->med, &p->mesh, &p->work, &p->pose, &tw, p->ref, NULL, 0, NULL,
                                &r, e, elen);
  for (int i = 0; i < 3; ++i) F[i] = r.force_n[i], M[i] = r.moment_nm[i];
  return st;
}

static int load(bw_spec *s, const char *law, double duration_s) {
  bw_spec_default(s);
  if (bw_scenario_load(BW_SOURCE_DIR "/scenarios/s_curve.ini", s, err, sizeof err) != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", err);
    return 1;
  }
  char a[128];
  snprintf(a, sizeof a, "medium.law=%s", law);
  bw_scenario_set(s, a, err, sizeof err);
  if (duration_s > 0) s->sim.duration_s = duration_s; /* else the file's */
  return 0;
}

/* one run; wall time, s (negative on failure) */
static double run(const bw_spec *s, bw_cosim_profile *prof, bw_run_summary *sum, int *facets) {
  bw_cosim *c = NULL;
  char e2[512];
  if (bw_spec_cosim_create(s, &c, e2, sizeof e2) != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", e2);
    return -1;
  }
  bw_traj t;
  bw_run_summary sm;
  double t0 = bw_bench_now();
  bw_status st = bw_cosim_run(c, &t, &sm, NULL, e2, sizeof e2);
  double w = bw_bench_now() - t0;
  if (prof) bw_cosim_get_profile(c, prof);
  if (facets) *facets = bw_cosim_facet_count(c);
  if (sum) *sum = sm;
  bw_traj_free(&t);
  bw_cosim_free(c);
  if (st != BW_OK) {
    fprintf(stderr, "bench_cosim: %s\n", e2);
    return -1;
  }
  return w;
}

int main(int argc, char **argv) {
  bw_bench b;
  bw_bench_open(&b, argc, argv);
  int quick = bw_bench_quick(argc, argv);
  if (bw_engine_init(err, sizeof err) != BW_OK) return 1;
  double dur = quick ? 10.0 : 60.0;

  /* 1. realtime factor of s_curve, one core, defaults; phases */
  const char *laws[2] = {"paper", "rft"};
  for (int l = 0; l < 2; ++l) {
    bw_spec s;
    if (load(&s, laws[l], dur)) return 1;
    bw_cosim_profile p;
    bw_run_summary sum;
    int nf = 0;
    double w = run(&s, &p, &sum, &nf);
    if (w < 0) return 1;
    char name[64], note[160];
    snprintf(name, sizeof name, "s_curve_%s", laws[l]);
    snprintf(note, sizeof note, "%.0f s simulated, dt %g s, mesh edge %g m, %d facets", dur,
             s.sim.dt_s, s.cosim.mesh_edge_m, nf);
    bw_bench_record(&b, name, "realtime factor", dur / w, "x", 1, note);
    bw_bench_record(&b, name, "wall time", w, "s", 1, "");
    double us = 1e6 / (double)p.steps;
    bw_bench_record(&b, name, "per step: total", p.total_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: medium", p.medium_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: engine", p.engine_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: after the step", p.post_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: disturbed map", p.disturbed_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "per step: output", p.output_s * us, "us/step", 1, "");
    bw_bench_record(&b, name, "net displacement", sum.net_displacement_m, "m", 1, "");
  }

  /* 1b. s_curve under rft as `burrow run` writes it: the scenario's own
   * duration, the default outputs (snapshots every cosim.snapshot_every
   * samples on the writer thread, path.vtp, disturbed.bt, robot.pvd) into a
   * temporary folder; wall time of the whole call, best of repeats */
  {
    bw_spec s;
    if (load(&s, "rft", 0)) return 1;
    char dir[] = "/tmp/bench_cosim_XXXXXX";
    if (!mkdtemp(dir)) return fprintf(stderr, "bench_cosim: no temporary folder\n"), 1;
    int reps = quick ? 1 : 5;
    double best = INFINITY;
    bw_cosim_profile p, bp;
    memset(&bp, 0, sizeof bp);
    int nsnap = 0;
    double best_map = INFINITY; /* the map's own best: the other phases' noise apart */
    for (int r = 0; r < reps; ++r) {
      bw_traj t;
      bw_run_summary sum;
      char e2[512];
      double t0 = bw_bench_now();
      bw_cosim *c = NULL;
      bw_status st = bw_spec_cosim_create(&s, &c, e2, sizeof e2);
      if (st == BW_OK) st = bw_cosim_command_run(&s, c, dir, 0, 0, NULL, &t, &sum, &p, e2, sizeof e2);
      else memset(&t, 0, sizeof t);
      double w = bw_bench_now() - t0;
      nsnap = s.cosim.snapshot_every > 0 ? (t.n + s.cosim.snapshot_every - 1) / s.cosim.snapshot_every : 0;
      bw_traj_free(&t);
      if (st != BW_OK) return fprintf(stderr, "bench_cosim: %s\n", e2), 1;
      if (w < best) best = w, bp = p;
      best_map = fmin(best_map, p.disturbed_s / (double)p.steps);
    }
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "bench_cosim: could not remove %s\n", dir);
    char note[200];
    snprintf(note, sizeof note, "%.0f s simulated, default outputs incl. %d snapshots; target >= 60",
             s.sim.duration_s, nsnap);
    const char *nm = "s_curve_rft_outputs";
    bw_bench_record(&b, nm, "realtime factor", s.sim.duration_s / best, "x", reps, note);
    bw_bench_record(&b, nm, "wall time", best, "s", reps, "bw_cosim_command_run, best of repeats");
    double us = 1e6 / (double)bp.steps;
    bw_bench_record(&b, nm, "per step: total", bp.total_s * us, "us/step", reps, "");
    bw_bench_record(&b, nm, "per step: medium", bp.medium_s * us, "us/step", reps, "");
    bw_bench_record(&b, nm, "per step: engine", bp.engine_s * us, "us/step", reps, "");
    bw_bench_record(&b, nm, "per step: after the step", bp.post_s * us, "us/step", reps, "");
    bw_bench_record(&b, nm, "per step: disturbed map", bp.disturbed_s * us, "us/step", reps,
                    "target <= 1");
    bw_bench_record(&b, nm, "per step: disturbed map, best", best_map * 1e6, "us/step", reps,
                    "wall time, best of the repeats; target <= 1");
    bw_bench_record(&b, nm, "per step: output", bp.output_s * us, "us/step", reps,
                    "snapshots; target <= 0.5");
  }

  /* 1c. s_curve under rft with the full 3D balance (the file says held):
   * bearing and balance; a run that leaves the sand stops there, the
   * realtime factor is over the time simulated */
  const char *modes[2] = {"bearing", "balance"};
  for (int m = 0; m < 2; ++m) {
    bw_spec s;
    if (load(&s, "rft", dur)) return 1;
    char a[64];
    snprintf(a, sizeof a, "cosim.weight=%s", modes[m]);
    bw_scenario_set(&s, a, err, sizeof err);
    bw_cosim_profile p;
    bw_run_summary sum;
    int nf = 0;
    double w = run(&s, &p, &sum, &nf);
    if (w < 0) return 1;
    double simulated = (double)p.steps * s.sim.dt_s;
    char name[64], note[256];
    snprintf(name, sizeof name, "s_curve_rft_%s", modes[m]);
    snprintf(note, sizeof note, "%.3g s simulated%s%s", simulated, sum.stopped ? ": " : "",
             sum.stopped ? sum.stop_msg : "");
    bw_bench_record(&b, name, "realtime factor", simulated / w, "x", 1, note);
    bw_bench_record(&b, name, "per step: medium", p.medium_s * 1e6 / (double)p.steps, "us/step", 1,
                    "");
  }

  /* 1d. one steering solve (four unknowns, bearing: no gravity in it) on the
   * s_curve robot's surface at 45 mm: cold (corner test, eight starts) and
   * warm (the pose moved by 0.1 mm since the last solve, Newton steps to
   * |G| < 1e-4 N) */
  {
    bw_spec s;
    if (load(&s, "rft", 1.0)) return 1;
    s.robot.mesh_edge_m = s.cosim.mesh_edge_m;
    probe_ctx pc;
    if (bw_spec_medium(&s, &pc.med, err, sizeof err) != BW_OK ||
        bw_spec_robot_mesh(&s, &pc.mesh, err, sizeof err) != BW_OK ||
        bw_medium_work_init(&pc.work, &pc.mesh, err, sizeof err) != BW_OK) {
      fprintf(stderr, "bench_cosim: %s\n", err);
      return 1;
    }
    double pos[3] = {0, 0, -s.robot.depth_m};
    bw_pose_from_rpy(&pc.pose, pos, 0, 0, 0);
    bw_steer_problem pb = {0};
    pb.n = 4;
    pb.sg = 1.0;
    for (int k = 0; k < 3; ++k) pb.e[k][k] = 1.0;
    pb.length_m = s.robot.length_m;
    pb.tol_n2 = 1e-8;
    pb.restart_n2 = 1e-4;
    int reps = quick ? 5 : 20;
    double cold = INFINITY;
    long cold_evals = 0;
    bw_steer_state st;
    for (int r = 0; r < reps; ++r) {
      memset(&st, 0, sizeof st);
      pc.ref[0] = 0.1, pc.ref[1] = 0, pc.ref[2] = pos[2];
      double t0 = bw_bench_now();
      if (bw_steer_solve(&pb, probe, &pc, &st, 40, err, sizeof err) != BW_OK) return 1;
      cold = fmin(cold, bw_bench_now() - t0);
      cold_evals = st.evals;
    }
    int nwarm = quick ? 50 : 400;
    long e0 = st.evals;
    double t0 = bw_bench_now();
    for (int r = 0; r < nwarm; ++r) {
      pc.pose.pos_m[0] += 1e-4;
      pc.ref[0] += 1e-4;
      if (bw_steer_solve(&pb, probe, &pc, &st, 8, err, sizeof err) != BW_OK) return 1;
    }
    double warm = (bw_bench_now() - t0) / nwarm;
    char note[160];
    snprintf(note, sizeof note, "%d facets, %ld kernel evaluations", pc.mesh.nfacet, cold_evals);
    bw_bench_record(&b, "steer_solve", "cold", cold * 1e6, "us", reps, note);
    snprintf(note, sizeof note, "%.3g kernel evaluations per solve",
             (double)(st.evals - e0) / nwarm);
    bw_bench_record(&b, "steer_solve", "warm", warm * 1e6, "us", nwarm, note);
    bw_medium_work_free(&pc.work);
    bw_mesh_free(&pc.mesh);
  }

  /* 2. cost per step vs facet count: rft, the medium evaluated every step
   * (cosim.medium_every = 1) so the kernel's share is the largest */
  const double edges[] = {0.016, 0.010, 0.006, 0.004, 0.0028, 0.002, 0.0014};
  const int nedge = (int)(sizeof edges / sizeof edges[0]);
  double base = 0;
  for (int k = 0; k < nedge; ++k) {
    bw_spec s;
    if (load(&s, "rft", quick ? 0.05 : 0.2)) return 1;
    s.cosim.mesh_edge_m = edges[k];
    s.cosim.medium_every = 1;
    int nf = 0, reps = quick ? 1 : 3;
    double best = INFINITY;
    bw_cosim_profile p;
    for (int r = 0; r < reps; ++r) {
      double w = run(&s, &p, NULL, &nf);
      if (w < 0) return 1;
      best = fmin(best, w / (double)p.steps * 1e6);
    }
    char metric[64], note[96];
    snprintf(metric, sizeof metric, "%d facets", nf);
    snprintf(note, sizeof note, "mesh edge %g m; %.3g ns per facet-step", edges[k],
             best * 1e3 / nf);
    bw_bench_record(&b, "step_vs_facets", metric, best, "us/step", reps, note);
    if (k == 0) base = best / nf;
    if (k == nedge - 1) bw_bench_record(&b, "step_vs_facets", "(us/facet) largest / smallest",
                                        (best / nf) / base, "x", reps, "1 = linear");
  }

  /* 3. independent runs on 2 threads vs the same runs one after the other
   * (best of several repeats: the machine is shared) */
  {
    bw_spec s;
    if (load(&s, "rft", quick ? 2.0 : 6.0)) return 1;
    int reps = quick ? 1 : 3, bad = 0;
    double serial = INFINITY, par = INFINITY;
    for (int r = 0; r < reps; ++r) {
      double t0 = bw_bench_now();
      for (int k = 0; k < 2; ++k)
        if (run(&s, NULL, NULL, NULL) < 0) return 1;
      serial = fmin(serial, bw_bench_now() - t0);
      t0 = bw_bench_now();
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(+ : bad)
      for (int k = 0; k < 2; ++k) {
        char e2[256];
        bw_engine_thread_init(e2, sizeof e2);
        bad += run(&s, NULL, NULL, NULL) < 0;
      }
      par = fmin(par, bw_bench_now() - t0);
      if (bad) return 1;
    }
    bw_bench_record(&b, "parallel_runs", "serial, 2 runs", serial, "s", reps, "best of repeats");
    bw_bench_record(&b, "parallel_runs", "2 threads, 2 runs", par, "s", reps, "best of repeats");
    bw_bench_record(&b, "parallel_runs", "parallel efficiency", serial / (2.0 * par), "1", reps,
                    "target >= 0.85; the machine's other load counts against it");
  }
  bw_engine_shutdown();
  bw_bench_close(&b);
  return 0;
}
