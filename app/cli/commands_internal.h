/* app/cli/commands_internal.h — the commands' entry points (private to app/cli/) */
#ifndef BW_COMMANDS_INTERNAL_H
#define BW_COMMANDS_INTERNAL_H

#include "cli.h"
#include "scenario.h"
#include "run_files.h"

int bw_cmd_thrust(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_path(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_run(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_sweep(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_compare(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_validate(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_readings(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_force(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_dem(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_dem_fit(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_dem_plates(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_steer(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_plan(const bw_cli_command *cmd, const bw_cli_opts *o);
/* burrow run --target (the spec loaded) */
int bw_cmd_run_target(const bw_cli_opts *o, bw_spec *s);
/* burrow run --model dem (app/demcouple): the bed's def, made with the
 * co-simulation before the output folder (prepare: the plan, the estimate,
 * the provider in the def; c receives the co-simulation), then run in dir
 * (the bed's files in dir/dem/; c is used up) with summary.json's "dem_bed"
 * in *extra (or NULL) */
typedef struct bw_cli_dem bw_cli_dem;
bw_status bw_cli_dem_prepare(const bw_spec *s, const bw_cli_opts *o, bw_cli_dem **out, bw_cosim **c,
                             char *err, size_t errlen);
bw_status bw_cli_dem_run(bw_cli_dem *x, const bw_spec *s, bw_cosim *c, const char *dir,
                         const bw_cli_opts *o, bw_traj *t, bw_run_summary *sum, cJSON **extra,
                         char *err, size_t errlen);
void bw_cli_dem_free(bw_cli_dem *x); /* NULL-safe */

/* the pose table's cells written to reduced.pose_table_file for the next
 * command (bw_spec_pose_grid_save; a cache: not written is a warning on
 * stderr); g NULL: nothing */
void bw_cli_save_cells(const bw_spec *s, const bw_pose_grid *g);

#endif
