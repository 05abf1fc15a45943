/* app/cli/plan_internal.h — what burrow plan and burrow run --target share
 * (private to app/cli/) */
#ifndef BW_PLAN_INTERNAL_H
#define BW_PLAN_INTERNAL_H

#include <cjson/cJSON.h>

#include "cli.h"
#include "plan.h"
#include "spec_defs.h"
#include "target.h"

/* --target X,Y,Z into s (or target.position_m as set); 0 or exit code 2 (printed) */
int bw_cli_target(const bw_cli_opts *o, bw_spec *s, const char *cmd);
/* plan.json's plan object */
cJSON *bw_plan_json(const bw_plan_def *d, const bw_plan_result *r);
/* DIR/<stem>_{top,side,front,3d}.png: the planned nose path (p*, np), the
 * executed one (e*, ne; may be 0), the target and the obstacles */
bw_status bw_plan_plots(const char *dir, const char *stem, const char *title,
                        const bw_plan_def *d, const double *px, const double *py,
                        const double *pz, int np, const double *ex, const double *ey,
                        const double *ez, int ne, char *err, size_t errlen);

#endif
