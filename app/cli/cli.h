/* app/cli/cli.h — the `burrow` command line: command table and shared options.
 * Each command is one row; only commands that work are listed. */
#ifndef BW_CLI_H
#define BW_CLI_H

#include <signal.h>

#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BW_CLI_MAX_SET 256

/* options shared by the scenario-driven commands */
typedef struct {
  const char *scenario;              /* positional SCENARIO.ini (may be NULL) */
  const char *out;                   /* --out DIR (NULL = out/<name>/) */
  const char *set[BW_CLI_MAX_SET];   /* --set section.key=value, in order */
  int nset;
  const char *model;                 /* --model NAME (NULL = sim.model) */
  int progress;                      /* --progress: progress even on a pipe */
  int quiet;                         /* --quiet: no summary on stdout */
  int profile;                       /* --profile */
  /* command-specific named values: --name VALUE */
  const char *named_key[16];
  const char *named_val[16];
  const char *const *named_list[16]; /* list options (NAME... in the table): every value */
  int named_count[16];               /* how many */
  int nnamed;
  int flags[16];                     /* command-specific --flag switches, by index */
} bw_cli_opts;

/* shared options a command accepts (bit mask) */
enum {
  BW_OPT_SET = 1,      /* --set section.key=value */
  BW_OPT_OUT = 2,      /* --out DIR */
  BW_OPT_MODEL = 4,    /* --model NAME */
  BW_OPT_PROGRESS = 8, /* --progress, --quiet */
  BW_OPT_PROFILE = 16, /* --profile */
  BW_OPT_SCENARIO = BW_OPT_SET | BW_OPT_OUT | BW_OPT_PROGRESS
};

typedef struct bw_cli_command {
  const char *name;
  const char *summary;   /* one line for `burrow --help` */
  const char *usage;     /* full `burrow NAME --help` text */
  const char *named;     /* accepted --name VALUE options, space separated ("" = none);
                          * NAME... takes every following argument up to the next option */
  const char *switches;  /* accepted --flag options, space separated */
  int takes_scenario;    /* positional argument: 0 = none, 1 = optional, 2 = required */
  int shared;            /* BW_OPT_* mask */
  int (*run)(const struct bw_cli_command *cmd, const bw_cli_opts *o); /* exit code */
} bw_cli_command;

/* the whole command line; returns the process exit code
 * (0 ok, 1 run failed or diverged, 2 bad input, 3 I/O error) */
int bw_cli_main(int argc, char **argv);

/* load defaults, the scenario file and the --set overrides, then validate;
 * prints the one-line error and returns 2 on bad input */
int bw_cli_load_spec(const bw_cli_opts *o, bw_spec *s);

/* the output folder: --out, else out/<scenario name>/; created and claimed
 * (bw_cli_claim_dir); 0 or exit code (message printed) */
int bw_cli_out_dir(const bw_cli_opts *o, const bw_spec *s, char *dir, size_t len);
/* the same with a lock of its own name in the folder (NULL: the folder's
 * lock), for parts of one job that share a folder (sweep shards) */
int bw_cli_out_dir_lock(const bw_cli_opts *o, const bw_spec *s, const char *lock, char *dir,
                        size_t len);
/* the same, the default being out/<scenario name>/SUB/ (SUB NULL: none) */
int bw_cli_out_dir_sub(const bw_cli_opts *o, const bw_spec *s, const char *sub, const char *lock,
                       char *dir, size_t len);

/* claim an output folder for this run (bw_outdir_claim: created, checked,
 * locked against other burrow processes, stale temporaries removed) */
bw_status bw_cli_claim_dir(const char *dir, char *err, size_t errlen);

/* value of a command-specific --name option, or NULL */
const char *bw_cli_named(const bw_cli_opts *o, const char *name);

/* the values of a list option --name V1 V2 ...: their count (0 if not given) */
int bw_cli_named_list(const bw_cli_opts *o, const char *name, const char *const **vals);

/* was the command-specific switch --name given */
int bw_cli_switch(const bw_cli_command *cmd, const bw_cli_opts *o, const char *name);

/* set by the first SIGINT/SIGTERM while bw_cli_graceful is on: long runs
 * check it, stop, and write what they have; a second signal ends the process */
extern volatile sig_atomic_t bw_cli_stop;
extern volatile sig_atomic_t bw_cli_graceful;

/* the pose and twist options of `burrow force` and `burrow dem`: --position
 * (m, default (0, 0, medium.surface_z_m - robot.depth_m)), --rpy-deg (deg),
 * --velocity (m/s), --omega (rad/s), each "X,Y,Z" (default 0); 0 or exit
 * code 2 with a message naming the command and option */
int bw_cli_pose_twist(const char *cmd, const bw_cli_opts *o, const bw_spec *s, double pos[3],
                      double rpy_deg[3], double vel[3], double omega[3]);

/* exit code for a status: 2 for bad input, 3 for I/O, 1 otherwise */
int bw_cli_exit_code(bw_status st);

#ifdef __cplusplus
}
#endif
#endif
