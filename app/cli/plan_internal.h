/* app/cli/plan_internal.h — what burrow plan and burrow run --target share
 * (private to app/cli/) */
#ifndef BW_PLAN_INTERNAL_H
#define BW_PLAN_INTERNAL_H

#include <cjson/cJSON.h>

#include "cli.h"
#include "plan.h"
#include "spec_defs.h"

/* a scenario's plan def and its storage (not to be copied: def points into it) */
typedef struct {
  bw_plan_def def;
  bw_needle_twist table[BW_SPEC_TABLE_MAX];
  int ntable;
  double speed_m_s;
  bw_plan_obstacle obstacle[BW_MAX_OBSTACLES];
  double table_s; /* wall time building the turn table, s */
} bw_plan_setup;

/* --target X,Y,Z into s (or target.position_m as set); 0 or exit code 2 (printed) */
int bw_cli_target(const bw_cli_opts *o, bw_spec *s, const char *cmd);
/* the start-pose turn table, the speed, the obstacles and target keys of s */
bw_status bw_plan_setup_make(const bw_spec *s, bw_plan_setup *x, char *err, size_t errlen);
/* plan.json's plan object */
cJSON *bw_plan_json(const bw_plan_def *d, const bw_plan_result *r);
/* DIR/<stem>_{top,side,front,3d}.png: the planned nose path (p*, np), the
 * executed one (e*, ne; may be 0), the target and the obstacles */
bw_status bw_plan_plots(const char *dir, const char *stem, const char *title,
                        const bw_plan_def *d, const double *px, const double *py,
                        const double *pz, int np, const double *ex, const double *ey,
                        const double *ez, int ne, char *err, size_t errlen);

#endif
