/* plan/plan.h — steering to a target: a path of bevel rolls and duty
 * cycles (by distance) that brings the robot's nose to a point, planned on
 * the tabulated needle model (reduced/kinematics.h) or on a pose-dependent
 * one (row, below), around obstacles, below the free surface and inside the
 * container (docs/target.md).
 *
 * The model: holding the tip at roll psi the body moves, per metre slid
 * forward, with the twist of the turn table's row at psi, v = (1, lambda
 * slip), w = (0, lambda turn); spinning it for the fraction d of every
 * period of distance and holding psi for the rest gives, per metre, the
 * mix (1 - d) row(psi) + d <row> (<row>: the mean over a turn), so every
 * (psi, d) is one constant screw motion per metre slid.
 *
 * The method: A* search over a lattice of such motion primitives (each
 * step_m slid at one of npsi rolls and nduty duty cycles), states merged by
 * the nose's cell (cell_m) and the axis's heading and elevation (cell_rad),
 * cost the distance slid plus switch_cost_m per change of roll or duty (and
 * keep_cost_m more for changing the arc being executed, when a replan says
 * which: the hysteresis), heuristic the straight distance to the target over
 * the fastest the nose moves per metre slid (admissible). The nose's closest
 * approach along every primitive is a goal when within tol_m, and so is
 * one primitive held on to the target from the start or from a state near
 * it (shot_m): a target a single arc reaches is reached by it. Guarantees:
 * resolution-complete and optimal on the lattice (the shortest slid
 * distance among primitive sequences the merging keeps), not in the
 * continuum; cost bounded by max_nodes expansions of npsi * nduty
 * primitives each. With a pose-dependent model (row) the heuristic's speed
 * is the start pose's: a pose where the nose moves faster per metre slid
 * makes it inadmissible by at most that ratio (weighted A*: the plan within
 * it of the shortest). Engine-free. */
#ifndef BW_PLAN_H
#define BW_PLAN_H

#include <stddef.h>

#include "core.h"
#include "kinematics.h"

#ifdef __cplusplus
extern "C" {
#endif

/* a static obstacle the robot keeps margin_m from: a sphere or an oriented box */
typedef enum { BW_PLAN_SPHERE = 0, BW_PLAN_BOX = 1 } bw_plan_shape;
typedef struct {
  const char *name;
  bw_plan_shape shape;
  double pos_m[3];     /* centre, world, m */
  double rot[9];       /* box axes -> world, row-major (identity for a sphere) */
  double half_m[3];    /* box half sides, m */
  double radius_m;     /* sphere radius, m */
} bw_plan_obstacle;

/* one arc of a plan: psi held (duty 0) or spun for the fraction duty of every
 * period of distance, for length_m slid */
typedef struct {
  double psi_rad;
  double duty;
  double length_m;
} bw_plan_arc;

#define BW_PLAN_MAX_ARCS 64

typedef struct {
  /* the model */
  const bw_needle_twist *table; /* the turn table (rows over psi) */
  int ntable;
  double table_scale;           /* lambda on its lateral twist (default 1) */
  double speed_m_s;             /* the axial speed at the table's speed 1, m/s (the plan's
                                   times; default 0.01) */
  /* the pose-dependent model (optional): with row set, a primitive's twist
   * is read from row at the body's present pose instead of the table's row
   * at psi (the table then gives the start pose's rows only: the reachable
   * set's test and the heuristic's speed), once per piece of step_m by the
   * explicit midpoint rule (the row at the piece's start, then halfway
   * along it) and held for the piece; a duty cycle's mean is the mean of
   * row over mean_rolls equally spaced rolls at that pose (exact for rows
   * linear between them), lambda applied as to the table. The tip is not
   * spun nor the shell rolled as bw_needle_sample does: the duty mix above. */
  bw_needle_row_fn row;         /* NULL (default): the table at every pose */
  void *row_user;
  int mean_rolls;               /* with row: rolls of a duty cycle's mean (default 0: ntable) */
  double min_speed;             /* with row: a pose whose speed (the rows' units) is below
                                   this is a stall the plans do not enter (default 0.25) */
  /* the start and the target */
  double pos0_m[3];             /* shell origin (rear face centre), world, m */
  double quat0[4];              /* body -> world (w, x, y, z) */
  double point_x_m;             /* the steered point ahead of the origin on the axis, m
                                   (the nose: the robot's length; default 0.2) */
  double target_m[3];           /* world, m */
  double tol_m;                 /* reached within this, m (default 0.005) */
  /* the lattice */
  double step_m;                /* primitive length slid, m (default 0.02) */
  int npsi;                     /* rolls 0, 2 pi / npsi, ... (default 12) */
  int nduty;                    /* duty cycles 0, 1 / (nduty - 1), ..., 1 (default 3) */
  double cell_m;                /* state merging: nose cell, m (default 0.005) */
  double cell_rad;              /* and heading / elevation bin, rad (default 10 deg) */
  double max_length_m;          /* longest plan slid, m (default 1) */
  long max_nodes;               /* expansions at most (default 200000) */
  double shot_m;                /* from the start, and from states whose nose is this near
                                   the target, each primitive is also held on to its
                                   closest approach (up to this far; from the start up
                                   to max_length_m): one arc to the target (default 0.1) */
  double switch_cost_m;         /* a change of roll or duty costs as much as this slid, m
                                   (default 0.002: of equal lengths, fewer changes) */
  /* a replan: the arc the robot executes at the start (has_current 1); a
   * plan whose first arc is another pays keep_cost_m for that change (the
   * hysteresis: the current arc is kept while a plan that starts with it
   * reaches the target and is at most keep_cost_m longer than the best) */
  int has_current;
  double current_psi_rad, current_duty;
  double keep_cost_m;           /* m (default 0) */
  /* the limits: the robot's axis from the origin to robot_length_m ahead,
   * inflated by robot_radius_m + margin_m */
  double robot_radius_m, robot_length_m, margin_m; /* defaults 0.016, 0.2, 0.005 */
  double max_pitch_rad;         /* > 0: the axis's elevation within +-this (a start pitched
                                   further: within its own); 0 (default): none */
  int surface;                  /* 1: stay below the free surface (default 1) */
  double surface_z_m;
  int container;                /* 1: stay inside the box (default 0) */
  double box_min_m[3], box_max_m[3];
  int nobstacle;
  const bw_plan_obstacle *obstacle;
} bw_plan_def;

BW_API bw_plan_def bw_plan_default(void);

typedef enum {
  BW_PLAN_REACHED = 0,      /* a plan within tol_m */
  BW_PLAN_OUTSIDE_SET = 1,  /* the target is outside the model's reachable set (why) */
  BW_PLAN_BLOCKED = 2,      /* reachable without the obstacles, not with them */
  BW_PLAN_NOT_FOUND = 3     /* no plan within max_length_m / max_nodes and the limits */
} bw_plan_outcome;

typedef struct {
  bw_plan_outcome outcome;
  char why[512];            /* the outcome in words */
  int narc;
  bw_plan_arc arc[BW_PLAN_MAX_ARCS];
  double length_m;          /* slid, m */
  double duration_s;        /* at the model's speeds along the plan, s */
  double miss_m;            /* nose to target at the plan's end, m */
  double end_nose_m[3];
  long nodes;               /* expansions */
  long primitives;          /* primitives propagated */
  double wall_s;
} bw_plan_result;

/* Plan on d. BW_OK with out->outcome saying whether a plan was found;
 * BW_EINPUT for a bad def (a start outside the limits, a target inside an
 * obstacle or above the surface); BW_ENOMEM. */
BW_API bw_status bw_plan_solve(const bw_plan_def *d, bw_plan_result *out, char *err, size_t errlen);

/* the body twist per metre slid of (psi, duty) on d's table (lambda
 * applied): v = (1, .., ..), w = (0, .., ..), and the speed multiple; the
 * start pose's (its table) when d->row is set */
BW_API void bw_plan_twist(const bw_plan_def *d, double psi_rad, double duty, double v[3], double w[3],
                   double *speed);

/* the shell poses along a plan every ds_m slid (n at most cap, from the
 * start; *n set): positions (n x 3) and rotations (n x 9, row-major); the
 * slid distance of each in s_m (may be NULL); with d->row the model walked
 * as the search walks it (so the plan's end is the search's) */
BW_API void bw_plan_sample(const bw_plan_def *d, const bw_plan_result *r, double ds_m, int cap,
                    double *pos_m, double *rot, double *s_m, int *n);

/* distance from the robot's inflated axis at (R, p) to the limits and
 * obstacles: > 0 clear; *which (may be NULL) names what is nearest
 * ("surface", "container", an obstacle's name) */
BW_API double bw_plan_clearance(const bw_plan_def *d, const double R[9], const double p[3],
                         const char **which);

#ifdef __cplusplus
}
#endif
#endif
