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
/* burrow run --model dem: the 3D run with the medium from a LIGGGHTS bed
 * (app/demcouple); *extra receives summary.json's "dem_bed" (or NULL) */
bw_status bw_cli_dem_cosim_run(const bw_spec *s, const char *dir, const bw_cli_opts *o, bw_traj *t,
                               bw_run_summary *sum, cJSON **extra, char *err, size_t errlen);

#endif
