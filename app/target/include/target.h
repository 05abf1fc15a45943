/* app/target/include/target.h — steering to a target from a scenario
 * (docs/target.md): the planner's def from the scenario (the start-pose turn
 * table, the obstacles, the [target] keys) and the closed loop that executes
 * the plan in the co-simulation, replanning from the measured pose. What
 * burrow plan and burrow run --target share, and what a program that scripts
 * the closed loop (benchmarks/bench_target) calls. */
#ifndef BW_APP_TARGET_H
#define BW_APP_TARGET_H

#include <stddef.h>

#include "cosim.h"
#include "plan.h"
#include "spec_defs.h"

/* a scenario's plan def and its storage (not to be copied: def points into
 * it; release with bw_target_setup_release) */
typedef struct {
  bw_plan_def def;
  bw_needle_twist table[BW_SPEC_TABLE_MAX];
  int ntable;
  double speed_m_s;
  bw_plan_obstacle obstacle[BW_MAX_OBSTACLES];
  double table_s; /* wall time building the turn table, s */
  /* reduced.kinematics = pose: the pose table the plans read (def.row),
   * its cells solved as the searches reach them and kept for every replan
   * made with this setup; NULL otherwise */
  bw_pose_grid *grid;
  bw_spec_pose_cells *cells;
} bw_target_setup;

/* the start-pose turn table, the speed, the obstacles and the target keys of
 * s (target.position_m as set) into x, and with reduced.kinematics = pose
 * the pose table (docs/target.md); BW_EINPUT (the key named) when the law
 * does not steer or the robot does not move forward */
bw_status bw_target_setup_make(const bw_spec *s, bw_target_setup *x, char *err, size_t errlen);
/* the pose table's storage (x itself is the caller's); NULL ok */
void bw_target_setup_release(bw_target_setup *x);
/* the pose table's cells solved so far and their wall time (0 without one) */
void bw_target_setup_cells(const bw_target_setup *x, long *cells, double *solve_s);
/* bw_plan_solve on d (x's def, or a copy of it for a replan), then the pose
 * table's status: a cell the search needed that failed to solve fails the
 * plan (its message in err) */
bw_status bw_target_plan(const bw_target_setup *x, const bw_plan_def *d, bw_plan_result *r,
                         char *err, size_t errlen);

/* with the hysteresis on (target.keep_m > 0) the closed loop's replans aim
 * within this fraction of target.tol_m (docs/target.md) */
#define BW_TARGET_AIM 0.6

/* one control record: what the loop commanded from t_s on */
typedef struct {
  double t_s;
  double moved_m;          /* the shell origin's path length so far, m */
  double psi_rad, duty;    /* the arc commanded (the plan's first) */
  double error_m;          /* nose to target at t_s, m */
  double plan_m;           /* the plan's remaining length, m (NAN: none) */
  int outcome;             /* bw_plan_outcome */
} bw_target_rec;

/* what the closed loop did */
typedef struct {
  int reached;             /* the nose came within target.tol_m */
  bw_status status;        /* BW_OK, or how the co-simulation's steps failed
                              (BW_EINTERRUPTED: the stop flag) */
  char why[600];           /* the summary line: "reached target within ..." or why not */
  double best_m, best_t_s; /* the closest approach and when */
  int nrec;                /* replans made (records in rec) */
  bw_target_rec *rec;      /* owned: bw_target_loop_free */
  int followed;            /* replans without a plan that followed the last plan's arc */
  int inside_margin;       /* replans made without the margin */
  int kept;                /* replans whose plan kept the arc being executed */
  int changes;             /* arcs commanded (the first included) */
  long pose_cells;         /* reduced.kinematics = pose: cells the replans solved */
  double pose_cell_s;      /* and their wall time, s */
  double turned_rad;       /* the tip's roll commanded in all (held arcs: the turns
                              between them), rad */
  double wall_s, cpu_s;    /* the loop's wall time and CPU time (this thread), s */
  double plan_cpu_s;       /* of which the replans, CPU s */
  double t_end_s;          /* simulated time at the end, s */
} bw_target_loop;

/* Run the closed loop on the co-simulation (m, d; fresh, not yet stepped)
 * from the plan first (reached) of x: step one stroke at a time, replan from
 * the measured pose every target.replan_m moved (every stroke within ten
 * tolerances of the target), and command the plan's first arc; with
 * target.keep_m > 0 keep the held roll being executed while a plan starting
 * with it reaches within BW_TARGET_AIM tolerances and is at most
 * target.keep_m longer than the best (the planner's keep_cost_m); stop when the nose is within target.tol_m, when the co-simulation
 * ends, or when no plan is left (d's hooks apply: their stop flag
 * interrupts it). Returns BW_OK when the loop ran (out->reached and
 * out->why say how it ended, out->status how the steps did, err their
 * message when they failed), BW_ENOMEM. */
bw_status bw_target_run(const bw_spec *s, const bw_target_setup *x, const bw_plan_result *first,
                        const bw_cosim_model *m, bw_cosim_data *d, bw_target_loop *out,
                        char *err, size_t errlen);

void bw_target_loop_free(bw_target_loop *l);

#endif
