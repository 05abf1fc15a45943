/* benchmarks/pose_runs.h — what bench_pose and bench_pose_spread share: the
 * four runs on the S-curve robot (docs/reduced-models.md, the pose-dependent
 * needle), the three weight modes, the scenario set up for one of them, and
 * the nose error at whole strokes.
 *
 * spin9deep is spin9 in the bulk: started at 95 mm, where the climb under
 * bearing (every roll climbs) leaves the axis at 50 mm after 9 s; 16.5 V,
 * since at 11.5 V the robot stops from about 70 mm down; and a
 * 0.13 N m motor, since 0.07 N m cannot turn the tip from about 55 mm down
 * under held, and 0.13 N m stays below the shell's hold down to 50 mm (the
 * shell rolls 4.4 degrees in the run's last half second under bearing). */
#ifndef BW_POSE_RUNS_H
#define BW_POSE_RUNS_H

#include <math.h>
#include <stdio.h>

#include "scenario.h"
#include "spec_defs.h"

enum { POSE_MAXRUNSET = 8 };

typedef struct {
  const char *name;
  const char *sets[POSE_MAXRUNSET];
} pose_run_def;

static const pose_run_def pose_runs[] = {
    {"scurve30", {"steering.schedule=0:0, 10:90, 20:180", "sim.duration_s=30", NULL}},
    {"scurve9", {"steering.schedule=0:0, 3:90, 6:180", "sim.duration_s=9", NULL}},
    {"spin9",
     {"steering.schedule=0:0", "steering.spin_period_m=0.02", "steering.spin_duty=0.5",
      "actuator.tip_rate_deg_s=20000", "actuator.tip_torque_nm=0.07", "sim.duration_s=9"}},
    {"spin9deep",
     {"steering.schedule=0:0", "steering.spin_period_m=0.02", "steering.spin_duty=0.5",
      "actuator.tip_rate_deg_s=20000", "actuator.tip_torque_nm=0.13", "sim.duration_s=9", "robot.depth_m=0.095",
      "actuator.volts=16.5"}},
};
static const char *const pose_weights[] = {"held", "balance", "bearing"};
enum { POSE_NRUN = 4, POSE_NW = 3, POSE_SPIN9 = 2, POSE_SPIN9DEEP = 3 };

static inline int pose_set(bw_spec *s, const char *kv) {
  char err[1024];
  if (bw_scenario_set(s, kv, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s: %s\n", kv, err);
    return 1;
  }
  return 0;
}

/* scenarios/s_curve.ini with run r, weight mode w, reduced.kinematics = pose
 * and then the n settings sets (section.key=value) into s: 0, 1 if the
 * scenario does not load, 2 if a setting or the result is not valid (the
 * message on stderr) */
static inline int pose_spec(bw_spec *s, int r, int w, const char *const *sets, int n) {
  char path[512], err[2048], kv[64];
  snprintf(path, sizeof path, "%s/scenarios/s_curve.ini", BW_SOURCE_DIR);
  bw_spec_default(s);
  if (bw_scenario_load(path, s, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  snprintf(kv, sizeof kv, "cosim.weight=%s", pose_weights[w]);
  int bad = pose_set(s, kv) || pose_set(s, "reduced.kinematics=pose");
  for (int k = 0; k < POSE_MAXRUNSET && pose_runs[r].sets[k]; ++k) bad |= pose_set(s, pose_runs[r].sets[k]);
  for (int k = 0; k < n; ++k) bad |= pose_set(s, sets[k]);
  if (bad) return 2;
  if (bw_spec_validate(s, err, sizeof err) != BW_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  return 0;
}

/* the largest distance of the point px at whole strokes (a's samples at
 * t = k / f, b interpolated linearly in time) and the length of a's path
 * through those samples, m */
static inline void pose_stroke_error(const bw_traj *a, const bw_traj *b, double px, double f,
                                     double *emax, double *len) {
  *emax = 0.0;
  *len = 0.0;
  double last[3];
  int have = 0, j = 0;
  const double tend = fmin(a->t[a->n - 1], b->t[b->n - 1]);
  for (int i = 0; i < a->n && a->t[i] <= tend + 1e-12; ++i) {
    double k = a->t[i] * f;
    if (fabs(k - floor(k + 0.5)) > 1e-6) continue;
    double pa[3], p0[3], p1[3], q[3];
    bw_traj_point(a, i, px, pa);
    while (j + 1 < b->n - 1 && b->t[j + 1] <= a->t[i]) ++j;
    double u = b->n > 1 && b->t[j + 1] > b->t[j] ? (a->t[i] - b->t[j]) / (b->t[j + 1] - b->t[j]) : 0.0;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    bw_traj_point(b, j, px, p0);
    bw_traj_point(b, b->n > 1 ? j + 1 : j, px, p1);
    for (int c = 0; c < 3; ++c) q[c] = (1 - u) * p0[c] + u * p1[c];
    *emax = fmax(*emax, bw_dist3(pa, q));
    if (have) *len += bw_dist3(pa, last);
    for (int c = 0; c < 3; ++c) last[c] = pa[c];
    have = 1;
  }
}

#endif
