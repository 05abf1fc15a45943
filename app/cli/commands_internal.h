/* app/cli/commands_internal.h — the commands' entry points (private to app/cli/) */
#ifndef BW_COMMANDS_INTERNAL_H
#define BW_COMMANDS_INTERNAL_H

#include "cli.h"
#include "scenario.h"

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
int bw_cmd_steer(const bw_cli_command *cmd, const bw_cli_opts *o);
int bw_cmd_plan(const bw_cli_command *cmd, const bw_cli_opts *o);
/* burrow run --target (the spec loaded) */
int bw_cmd_run_target(const bw_cli_opts *o, bw_spec *s);

#endif
