/* app/cli/validate.c — burrow validate: every paper experiment, paper vs
 * burrow, and the readings factorial (readings.h); burrow readings alone.
 * A sweep over the paper's cases: the runs are independent and run in
 * parallel; files and the report are written afterwards in case order. The
 * report's "paper" cells come only from the table of the paper's statements
 * (paper.h); every input burrow chose is listed in an "assumed" cell, and each
 * table names the one convention (readings) its runs use. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands_internal.h"
#include "cosim_cmd.h"
#include "run_files.h"
#include "spec_defs.h"
#include "sweep.h"
#include "output.h"
#include "paper.h"
#include "readings.h"

/* one run of a case: a scenario file, overrides, a model */
typedef struct {
  const char *file;      /* under the scenarios folder */
  const char *set[4];    /* overrides (NULL-terminated) */
  int model;             /* bw_model_key */
  const char *dir;       /* output sub-folder */
  const char *phi0_from; /* paper fact id of a radius: phi0 = atan(L / R) instead of phi0_deg */
  int sweep_base;        /* 1: file is a sweep file; the case runs its base scenario */
} vcase;

/* the medium calibrated against the DEM reference set (burrow dem-fit,
 * docs/dem.md), loaded over the scenario file of every case whose folder
 * ends in _dem */
#define DEM_MEDIUM "media/dem_5mm.ini"
static const char *overlay_of(const vcase *c) {
  size_t n = strlen(c->dir);
  return n > 4 && strcmp(c->dir + n - 4, "_dem") == 0 ? DEM_MEDIUM : NULL;
}

typedef struct {
  const vcase *c;
  bw_spec spec;
  bw_traj traj;
  bw_run_summary sum;
  bw_status st;
  int started; /* 0: not started before the stop flag (st BW_EINTERRUPTED) */
  char err[1024];
} vrun;

static const vcase cases[] = {
    {"depth_30.ini", {NULL}, BW_MODEL_COSIM, "depth_30", NULL, 0},
    {"depth_45.ini", {NULL}, BW_MODEL_COSIM, "depth_45", NULL, 0},
    {"depth_65.ini", {NULL}, BW_MODEL_COSIM, "depth_65", NULL, 0},
    {"depth_45.ini", {NULL}, BW_MODEL_REDUCED, "depth_45_reduced", NULL, 0},
    {"depth_30.ini", {NULL}, BW_MODEL_REDUCED, "depth_30_reduced_phi0_r", "r30", 0},
    {"depth_45.ini", {NULL}, BW_MODEL_REDUCED, "depth_45_reduced_phi0_r", "r45", 0},
    {"depth_65.ini", {NULL}, BW_MODEL_REDUCED, "depth_65_reduced_phi0_r", "r65", 0},
    {"voltage_556.ini", {"actuator.volts=8.5", NULL}, BW_MODEL_COSIM, "volts_8.5", NULL, 1},
    {"voltage_556.ini", {"actuator.volts=10", NULL}, BW_MODEL_COSIM, "volts_10", NULL, 1},
    {"voltage_556.ini", {"actuator.volts=11.5", NULL}, BW_MODEL_COSIM, "volts_11.5", NULL, 1},
    {"voltage_556.ini", {"actuator.volts=8.5", NULL}, BW_MODEL_REDUCED, "volts_8.5_reduced", NULL, 1},
    {"voltage_556.ini", {"actuator.volts=10", NULL}, BW_MODEL_REDUCED, "volts_10_reduced", NULL, 1},
    {"voltage_556.ini", {"actuator.volts=11.5", NULL}, BW_MODEL_REDUCED, "volts_11.5_reduced", NULL, 1},
    {"s_curve.ini", {NULL}, BW_MODEL_COSIM, "s_curve", NULL, 0},
    {"s_curve.ini", {NULL}, BW_MODEL_REDUCED, "s_curve_reduced", NULL, 0},
    {"fig5_thrust.ini", {"sim.duration_s=10", NULL}, BW_MODEL_REDUCED, "fig5_reduced", NULL, 0},
    {"depth_30.ini", {NULL}, BW_MODEL_COSIM, "depth_30_dem", NULL, 0},
    {"depth_45.ini", {NULL}, BW_MODEL_COSIM, "depth_45_dem", NULL, 0},
    {"depth_65.ini", {NULL}, BW_MODEL_COSIM, "depth_65_dem", NULL, 0},
};
enum { NRUN = (int)(sizeof cases / sizeof cases[0]) };

static vrun *runs; /* NRUN results, allocated by bw_cmd_validate */

static vrun *find(const char *dir) {
  for (int i = 0; i < NRUN; ++i)
    if (strcmp(runs[i].c->dir, dir) == 0) return &runs[i];
  return NULL;
}

/* the radius (m) of a paper fact "radius of curvature N mm at ..." */
static double paper_radius_m(const char *id) {
  const char *says = bw_paper_fact_get(id)->says;
  const char *p = strstr(says, "curvature ");
  return p ? 1e-3 * strtod(p + 10, NULL) : NAN;
}

/* phi0 (deg) that a radius R gives with the kinematic model R = L / tan phi0 */
static double phi0_deg_of(double L, double R) { return atan(L / R) * 180.0 / 3.14159265358979323846; }

/* a sweep file's [sweep] section is not a scenario: load it as a sweep's base */
static bw_status load_case(const char *folder, vrun *r, const char *const *extra, int nextra,
                           char *err, size_t errlen) {
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", folder, r->c->file);
  bw_spec_default(&r->spec);
  bw_status st;
  if (r->c->sweep_base) {
    bw_sweep *sw = malloc(sizeof *sw);
    if (!sw) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    st = bw_sweep_load(path, sw, err, errlen);
    if (st == BW_OK) r->spec = sw->spec;
    free(sw);
  } else {
    st = bw_scenario_load(path, &r->spec, err, errlen);
  }
  if (st == BW_OK && overlay_of(r->c)) {
    snprintf(path, sizeof path, "%s/%s", folder, overlay_of(r->c));
    st = bw_scenario_load(path, &r->spec, err, errlen);
  }
  for (int k = 0; st == BW_OK && r->c->set[k]; ++k) st = bw_scenario_set(&r->spec, r->c->set[k], err, errlen);
  for (int k = 0; st == BW_OK && k < nextra; ++k) st = bw_scenario_set(&r->spec, extra[k], err, errlen);
  if (st == BW_OK && r->c->phi0_from) {
    char a[96];
    snprintf(a, sizeof a, "steering.phi0_deg=%.17g",
             phi0_deg_of(r->spec.robot.constraint_length_m, paper_radius_m(r->c->phi0_from)));
    st = bw_scenario_set(&r->spec, a, err, errlen);
  }
  r->spec.sim.model = r->c->model;
  if (st == BW_OK) st = bw_spec_validate(&r->spec, err, errlen);
  bw_thrust_def td;
  if (st == BW_OK) st = bw_spec_thrust_def(&r->spec, &td, NULL, err, errlen);
  return st;
}

static double seg_radius(const vrun *r, int i) {
  return r && r->st == BW_OK && r->sum.nseg > i ? r->sum.seg[i].radius_m : NAN;
}

/* a run's mean axial speed, NaN when it failed */
static double speed_of(const vrun *r) { return r->st == BW_OK ? r->sum.mean_axial_speed_m_s : NAN; }

static const char *sign_word(double v, double tol) {
  return !isfinite(v) ? "failed" : v > tol ? "forward" : v < -tol ? "reversed" : "no net motion";
}

static void agreement(FILE *fp, double paper, double got) {
  if (!isfinite(got)) {
    fprintf(fp, "not available");
    return;
  }
  double rel = (got - paper) / paper;
  fprintf(fp, "%+.0f %% (%s)", 100 * rel, fabs(rel) <= 0.15 ? "agrees within 15 %" : "does not agree");
}

static const char *fact(const char *id) {
  static char buf[8][600];
  static int k = 0;
  k = (k + 1) % 8;
  return bw_paper_cell(id, buf[k], sizeof buf[k]);
}

/* the readings a run uses, for a table header: one convention per table */
static void convention(char *buf, size_t len, const bw_spec *s) {
  bw_thrust_def d;
  if (bw_spec_thrust_def(s, &d, NULL, NULL, 0) != BW_OK) {
    snprintf(buf, len, "(invalid)");
    return;
  }
  char masses[32];
  bw_spec_format_key(s, bw_key_find("robot", "masses"), masses, sizeof masses);
  snprintf(buf, len,
           "stop %s, masses %s (shell %g kg, inner %g kg), inner friction %g, eq. (7) %s%s, "
           "Table I %s",
           bw_thrust_stop_side_name(d.stop_side), masses, d.shell_mass_kg, d.inner_mass_kg,
           d.inner_friction, bw_thrust_eq7_sign_name(d.eq7_sign),
           d.saturate ? " saturated to [0, F_max]" : " linear", bw_thrust_table_name(d.table));
}

/* the convention of a set of runs; "mixed" if they differ (never in the cases above) */
static const char *table_convention(const char *const *dirs, int n) {
  static char c[512], o[512];
  convention(c, sizeof c, &find(dirs[0])->spec);
  for (int i = 1; i < n; ++i) {
    convention(o, sizeof o, &find(dirs[i])->spec);
    if (strcmp(o, c) != 0) return "mixed (see each run's summary.json)";
  }
  return c;
}

/* the inputs burrow chose for a run (keys the paper does not state), "key = value; ..." */
static void assumed(FILE *fp, const bw_spec *s, const char *const *keys) {
  for (int i = 0; keys[i]; ++i) {
    char sec[32], buf[128];
    const char *dot = strchr(keys[i], '.');
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - keys[i]), keys[i]);
    bw_spec_format_key(s, bw_key_find(sec, dot + 1), buf, sizeof buf);
    char *end;
    const double v = strtod(buf, &end);
    if (buf[0] && *end == '\0') snprintf(buf, sizeof buf, "%.6g", v); /* a number, short */
    fprintf(fp, "%s%s = %s", i ? "; " : "", keys[i], buf[0] ? buf : "(unset: calibrated default)");
  }
}

/* what each experiment needs that the paper does not give */
static const char *const fig8_assumed[] = {"actuator.freq_hz", "actuator.volts", "actuator.newtons_per_volt",
                                           "actuator.duty", "robot.radius_m", "robot.bevel_deg",
                                           "robot.fin_length_m", "medium.law", "medium.rft_zeta", NULL};
static const char *const fig10_assumed[] = {"actuator.newtons_per_volt", "actuator.duty", "robot.depth_m",
                                            "robot.radius_m", "robot.bevel_deg", "medium.law",
                                            "medium.rft_zeta", "sim.duration_s", NULL};
static const char *const fig11_assumed[] = {"actuator.newtons_per_volt", "actuator.duty", "robot.depth_m",
                                            "robot.radius_m", "robot.bevel_deg", "robot.fin_length_m",
                                            "medium.law", "medium.rft_zeta", NULL};
static const char *const fig5_assumed[] = {"robot.depth_m", "robot.radius_m", "actuator.duty",
                                           "sim.cycles", "sim.skip_cycles", NULL};

/* the readings factorial of both commands: plan from --depths, --map, --scan, --threads */
static int readings_plan(const bw_cli_opts *o, const bw_spec *s, bw_readings_plan *p) {
  *p = bw_readings_plan_default();
  p->threads = s->sim.threads;
  const char *v;
  char tail;
  if ((v = bw_cli_named(o, "depths")) &&
      sscanf(v, "%lf:%lf:%d%c", &p->depth_lo_m, &p->depth_hi_m, &p->ndepth, &tail) != 3) {
    fprintf(stderr, "burrow: --depths %s: expected LO:HI:N (axis depths in m, N >= 1)\n", v);
    return 2;
  }
  if ((v = bw_cli_named(o, "map")) && sscanf(v, "%d:%d%c", &p->map_nf, &p->map_na, &tail) != 2) {
    fprintf(stderr, "burrow: --map %s: expected NF:NA (frequencies x amplitudes, >= 1)\n", v);
    return 2;
  }
  if ((v = bw_cli_named(o, "scan")) && sscanf(v, "%d%c", &p->scan_n, &tail) != 1) {
    fprintf(stderr, "burrow: --scan %s: expected N (amplitudes at 5.56 Hz, 3..256)\n", v);
    return 2;
  }
  if ((v = bw_cli_named(o, "threads")) && (sscanf(v, "%d%c", &p->threads, &tail) != 1 || p->threads < 0)) {
    fprintf(stderr, "burrow: --threads %s: expected a count >= 0 (0 = all cores)\n", v);
    return 2;
  }
  return 0;
}

static void readings_note(FILE *fp, const bw_readings_plan *p, const bw_spec *s) {
  fprintf(fp,
          "Drag f1 = f_fwd = f_back from the paper's closed form mu2 gamma rho g d (2 pi R L + 2 pi R^2) "
          "at axis depths %.0f-%.0f mm (%d values; R = %g m assumed, L = %g m); mean velocities over "
          "cycles [%d, %d); no net motion: |v| <= %g mm/s. Fig. 6/7 map: %d frequencies %g-%g Hz x %d "
          "amplitudes %g-%g N; fig. 10 scan: %d amplitudes %g-%g N at 5.56 Hz (any increasing voltage "
          "map gives increasing F_max). Depths list where a claim is reproduced. Every row of "
          "`readings.csv` is one reading x drag x claim.\n\n",
          1e3 * p->depth_lo_m, 1e3 * p->depth_hi_m, p->ndepth, s->robot.radius_m, s->robot.length_m,
          s->sim.skip_cycles, s->sim.cycles, 1e3 * p->tol_m_s, p->map_nf, p->map_f_lo_hz,
          p->map_f_hi_hz, p->map_na, p->map_a_lo_n, p->map_a_hi_n, p->scan_n, p->scan_a_lo_n,
          p->scan_a_hi_n);
}

/* run the factorial and write readings.csv; rows for the report */
static int readings_write(const char *dir, const bw_spec *base, const bw_readings_plan *p,
                          bw_reading_row **rows, int *n, double *wall) {
  char err[2048], path[1200];
  double w0 = bw_wall_time();
  bw_status st = bw_readings_run(base, p, rows, n, err, sizeof err);
  *wall = bw_wall_time() - w0;
  if (st != BW_OK) return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  bw_path_join(path, sizeof path, dir, "readings.csv");
  st = bw_readings_write_csv(path, *rows, *n, err, sizeof err);
  if (st != BW_OK) {
    free(*rows);
    *rows = NULL;
    return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  }
  return 0;
}

int bw_cmd_readings(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec *s = malloc(sizeof *s);
  if (!s) return fprintf(stderr, "burrow: out of memory\n"), 1;
  int rc = bw_cli_load_spec(o, s);
  bw_readings_plan p;
  if (!rc) rc = readings_plan(o, s, &p);
  char dir[1024], err[2048], path[1200];
  snprintf(dir, sizeof dir, "%s", o->out ? o->out : "out/readings");
  bw_status st = rc ? BW_OK : bw_mkdirs(dir, err, sizeof err);
  if (st != BW_OK) rc = fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  bw_reading_row *rows = NULL;
  int n = 0;
  double wall = 0;
  if (!rc) rc = readings_write(dir, s, &p, &rows, &n, &wall);
  if (!rc) {
    bw_path_join(path, sizeof path, dir, "readings.md");
    bw_outfile f;
    st = bw_outfile_open(&f, path, err, sizeof err);
    if (st == BW_OK) {
      fprintf(f.fp, "# Readings of the paper vs its simulation claims\n\n");
      readings_note(f.fp, &p, s);
      bw_readings_table_md(f.fp, rows, n, &p);
      st = bw_outfile_commit(&f, err, sizeof err);
    }
    if (st != BW_OK) rc = fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  }
  if (!rc && !o->quiet) {
    int rep[BW_NCLAIM] = {0, 0, 0};
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < BW_NCLAIM; ++c) rep[c] += rows[i].reproduced[c];
    printf("readings: %d readings x %d drags in %.3g s; reproduced: fig. 5 %d, figs. 6/7 %d, "
           "fig. 10 %d of %d; %s/readings.csv\n",
           BW_NREADING, p.ndepth, wall, rep[0], rep[1], rep[2], n, dir);
  }
  free(rows);
  free(s);
  return rc;
}

/* fig. 8 with the medium calibrated against the DEM (the same scenarios, the
 * fragment loaded over them), and the calibration's own summary: the
 * fragment's leading comment lines */
static void dem_row(FILE *fp, const char *folder, const double depth_mm[3], const double paper_mm[3]) {
  static const char *ddir[3] = {"depth_30_dem", "depth_45_dem", "depth_65_dem"};
  fprintf(fp, "### Fig. 8 with the DEM-calibrated medium (`%s/%s`, docs/dem.md)\n\n| | ", folder, DEM_MEDIUM);
  for (int i = 0; i < 3; ++i) fprintf(fp, "%.0f mm | ", depth_mm[i]);
  fprintf(fp, "\n|---|---|---|---|\n| co-simulation, DEM-calibrated | ");
  for (int i = 0; i < 3; ++i) {
    const vrun *v = find(ddir[i]);
    double r = seg_radius(v, 0);
    /* a radius needs an arc: below 20 mm of path the robot stalled */
    if (v->st == BW_OK && v->sum.path_length_m < 0.02)
      fprintf(fp, "stalls (%.1f mm of path in %.0f s) | ", 1e3 * v->sum.path_length_m, v->spec.sim.duration_s);
    else if (isfinite(r))
      fprintf(fp, "%.0f mm (%+.0f %% from the paper's %.0f mm) | ", 1e3 * r,
              100 * (r - 1e-3 * paper_mm[i]) / (1e-3 * paper_mm[i]), paper_mm[i]);
    else
      fprintf(fp, "not available | ");
  }
  const vrun *r45 = find("depth_45_dem");
  char law[32];
  bw_spec_format_key(&r45->spec, bw_key_find("medium", "law"), law, sizeof law);
  fprintf(fp, "\n\nThe medium of that row: law %s, zeta %.4g, alpha_y %.4g, weights %s (the rest of each "
              "scenario unchanged; a run with less than 20 mm of path has no radius: the actuator does not "
              "overcome that medium's resistance). The calibration it comes from, as the fragment records "
              "it:\n\n```\n",
          law, r45->spec.medium.rft_zeta, r45->spec.medium.rft_alpha_y,
          r45->spec.medium.rft_weights ? "fitted" : "superpose");
  char path[1200], line[512];
  snprintf(path, sizeof path, "%s/%s", folder, DEM_MEDIUM);
  FILE *in = fopen(path, "r");
  while (in && fgets(line, sizeof line, in) && line[0] == ';') fputs(line[1] == ' ' ? line + 2 : line + 1, fp);
  if (in) fclose(in);
  fprintf(fp, "```\n\n");
}

/* the files of run r in its sub-folder of dir, and its warnings; nonzero
 * (message printed) when they could not be written */
static int write_run(const char *dir, vrun *r) {
  char sub[1100], err[2048];
  bw_path_join(sub, sizeof sub, dir, r->c->dir);
  bw_status wst = bw_mkdirs(sub, err, sizeof err);
  if (wst == BW_OK && r->traj.n > 0) wst = bw_run_write(sub, &r->spec, &r->traj, &r->sum, NULL, err, sizeof err);
  if (r->traj.n > 0) bw_run_print_warnings(r->c->dir, &r->sum);
  if (wst != BW_OK) fprintf(stderr, "burrow validate: %s: %s\n", r->c->dir, err);
  return wst != BW_OK;
}

/* after a Ctrl-C: the runs that finished are written, each complete in its
 * folder (a run that failed or diverged is named with its message, as
 * without the signal); the report compares every run with the paper and
 * needs all of them, so neither it nor the readings are written. Exit code
 * 130 (3 when a finished run could not be written). */
static int interrupted(const char *dir, int nstopped) {
  int werr = 0, nfin = 0, nfail = 0;
  char list[1024] = "";
  for (int i = 0; i < NRUN; ++i) {
    const vrun *r = &runs[i];
    if (r->st == BW_EINTERRUPTED) continue;
    werr += write_run(dir, &runs[i]);
    if (r->st != BW_OK) {
      ++nfail;
      fprintf(stderr, "burrow validate: %s (%s): %s\n", r->c->dir, r->c->file, r->err);
    }
    size_t l = strlen(list);
    snprintf(list + l, sizeof list - l, "%s%s", nfin++ ? ", " : "", r->c->dir);
  }
  int inflight = 0;
  for (int i = 0; i < NRUN; ++i) inflight += runs[i].st == BW_EINTERRUPTED && runs[i].started;
  fprintf(stderr,
          "validate: interrupted: %d of %d runs finished (%s; %d of them failed), %d stopped in "
          "flight, %d not started; the finished runs' files are in %s/<run>/; validation.md needs "
          "every run and was not written (nor readings.csv): rerun burrow validate\n",
          nfin, NRUN, nfin ? list : "none", nfail, inflight, nstopped - inflight, dir);
  return werr ? 3 : 130;
}

int bw_cmd_validate(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  const char *folder = bw_cli_named(o, "scenarios");
  if (!folder) folder = "scenarios";
  char dir[1024], err[2048];
  snprintf(dir, sizeof dir, "%s", o->out ? o->out : "out/validate");
  /* the readings' base: defaults and --set */
  bw_spec *base = malloc(sizeof *base);
  if (!base) return fprintf(stderr, "burrow: out of memory\n"), 1;
  bw_cli_opts bo = *o;
  bo.scenario = NULL;
  int rc = bw_cli_load_spec(&bo, base);
  bw_readings_plan plan;
  if (!rc) rc = readings_plan(o, base, &plan);
  if (rc) return free(base), rc;
  bw_status st = bw_cli_claim_dir(dir, err, sizeof err);
  if (st != BW_OK) return free(base), fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  /* the first Ctrl-C from here: no run starts, the runs in flight stop (the
   * 3D loop and the thrust model honour the flag), the finished ones are
   * written; the readings and the report need every run */
  bw_cli_graceful = 1;
  runs = calloc(NRUN, sizeof *runs);
  if (!runs) return free(base), fprintf(stderr, "burrow: out of memory\n"), 1;
  /* load every case first: bad input stops before any run */
  for (int i = 0; i < NRUN; ++i) {
    runs[i].c = &cases[i];
    st = load_case(folder, &runs[i], o->set, o->nset, err, sizeof err);
    if (st != BW_OK) {
      free(runs), free(base);
      return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
    }
  }
  double w0 = bw_wall_time();
  int done = 0;
  bw_progress prog;
  bw_progress_begin(&prog, NRUN, "runs", o->progress);
  bw_cosim_hooks hooks;
  memset(&hooks, 0, sizeof hooks);
  hooks.stop = &bw_cli_stop;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < NRUN; ++i) {
    vrun *r = &runs[i];
    memset(&r->traj, 0, sizeof r->traj);
    r->started = !bw_cli_stop;
    if (!r->started) {
      r->st = bw_errorf(BW_EINTERRUPTED, r->err, sizeof r->err, "interrupted before it started");
    } else if (r->c->model == BW_MODEL_COSIM) {
      bw_cosim *c = NULL;
      r->st = bw_spec_cosim_create(&r->spec, &c, r->err, sizeof r->err);
      if (r->st == BW_OK) r->st = bw_cosim_run(c, &r->traj, &r->sum, &hooks, r->err, sizeof r->err);
      bw_cosim_free(c);
    } else {
      r->st = bw_spec_reduced_run(&r->spec, &bw_cli_stop, &r->traj, &r->sum, r->err,
                                  sizeof r->err);
    }
#pragma omp critical(bw_validate_progress)
    {
      ++done;
      if (omp_get_thread_num() == 0) bw_progress_update(&prog, done);
    }
  }
  bw_progress_end(&prog);
  bw_cli_graceful = 0; /* from here a signal ends the process (no half-written file) */
  double wall = bw_wall_time() - w0;
  int nstopped = 0;
  for (int i = 0; i < NRUN; ++i) nstopped += runs[i].st == BW_EINTERRUPTED;
  if (nstopped) {
    rc = interrupted(dir, nstopped);
    for (int i = 0; i < NRUN; ++i) bw_traj_free(&runs[i].traj);
    free(runs), free(base);
    return rc;
  }
  bw_reading_row *rows = NULL;
  int nrows = 0;
  double rwall = 0;
  /* files, in case order (before the readings: a signal during those ends
   * the process, and the runs are kept) */
  int failed = 0;
  for (int i = 0; i < NRUN; ++i) {
    vrun *r = &runs[i];
    failed += write_run(dir, r);
    if (r->st != BW_OK) {
      ++failed;
      fprintf(stderr, "burrow validate: %s (%s): %s\n", r->c->dir, r->c->file, r->err);
    }
  }
  rc = readings_write(dir, base, &plan, &rows, &nrows, &rwall);
  if (rc) ++failed;
  /* the report */
  char path[1200];
  bw_path_join(path, sizeof path, dir, "validation.md");
  bw_outfile f;
  if ((st = bw_outfile_open(&f, path, err, sizeof err)) != BW_OK) {
    for (int i = 0; i < NRUN; ++i) bw_traj_free(&runs[i].traj);
    free(runs), free(rows), free(base);
    return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  }
  FILE *fp = f.fp;
  fprintf(fp, "# Validation: the paper's experiments, paper vs burrow\n\n"
              "Made by `burrow validate` (burrow %s) from the scenario files in `%s/`, %d runs "
              "in %.0f s wall, and the readings factorial (%d thrust-model cases) in %.1f s. Each "
              "run's files are in its own folder next to this report. The \"paper\" cells hold only "
              "what the paper states, with its section or figure (the table of the paper's "
              "statements in docs/reduced-models.md, `burrow help paper`); the \"assumed\" cells "
              "list every input burrow chose that the paper does not give; each table's header "
              "names the one convention (reading of the paper) its runs use. Nothing here is "
              "tuned to a figure. Velocities are along the body axis, forward positive.\n\n",
              BW_VERSION, folder, NRUN, wall, nrows, rwall);

  /* ---- fig. 8 ---- */
  static const char *ddir[3] = {"depth_30", "depth_45", "depth_65"};
  static const char *pdir[3] = {"depth_30_reduced_phi0_r", "depth_45_reduced_phi0_r", "depth_65_reduced_phi0_r"};
  static const char *rid[3] = {"r30", "r45", "r65"};
  const char *const conv8[] = {"depth_30", "depth_45", "depth_65", "depth_45_reduced"};
  const vrun *red = find("depth_45_reduced");
  const double L = red->spec.robot.constraint_length_m, phi0 = red->spec.steering.phi0_deg;
  fprintf(fp, "## Fig. 8: radius of curvature vs depth (constant bevel)\n\n"
              "Convention: %s.\n\n"
              "| depth | paper | cosim | cosim vs paper | reduced, phi0 = %g deg | assumed |\n"
              "|---|---|---|---|---|---|\n",
          table_convention(conv8, 4), phi0);
  double rred = seg_radius(red, 0);
  for (int i = 0; i < 3; ++i) {
    const vrun *c = find(ddir[i]);
    double rc = seg_radius(c, 0);
    fprintf(fp, "| %.0f mm | %s | %.0f mm | ", 1e3 * c->spec.robot.depth_m, fact(rid[i]), 1e3 * rc);
    agreement(fp, paper_radius_m(rid[i]), rc);
    fprintf(fp, " | %.0f mm | ", 1e3 * rred);
    assumed(fp, &c->spec, fig8_assumed);
    fprintf(fp, " |\n");
  }
  fprintf(fp, "\nThe paper: %s. The reduced model's radius is depth-independent by construction.\n\n",
          fact("rtrend"));
  fprintf(fp, "### phi0 and L: the paper is inconsistent\n\n"
              "The paper: %s (the kinematic equation is (3)); %s; %s. The kinematic model gives R = L / tan phi0: Table II's "
              "phi0 = %g deg with L = %g m is R = %.0f mm, but the measured radii with the same L "
              "give the steering angles below (phi0 = %g deg would need L = %.3f m at 45 mm). The "
              "reduced model's radius is an input, not a prediction: with Table II's phi0 it is "
              "twice the measured one before any physics enters; with the phi0 a radius gives it "
              "returns that radius.\n\n"
              "| depth | paper radius | phi0 = atan(L / R), L = %g m | reduced, phi0 = %g deg (Table II) "
              "| reduced, phi0 from the radius |\n|---|---|---|---|---|\n",
          fact("phi0_from_R"), fact("phi0"), fact("L"), phi0, L, 1e3 * L / tan(phi0 * 3.14159265358979323846 / 180),
          phi0, paper_radius_m("r45") * tan(phi0 * 3.14159265358979323846 / 180), L, phi0);
  for (int i = 0; i < 3; ++i) {
    const vrun *c = find(ddir[i]), *pr = find(pdir[i]);
    fprintf(fp, "| %.0f mm | %.0f mm (%s) | %.1f deg | %.0f mm | %.0f mm |\n", 1e3 * c->spec.robot.depth_m,
            1e3 * paper_radius_m(rid[i]), bw_paper_fact_get(rid[i])->where,
            pr->spec.steering.phi0_deg, 1e3 * rred, 1e3 * seg_radius(pr, 0));
  }
  fprintf(fp, "\n");
  {
    double dmm[3], pmm[3];
    for (int i = 0; i < 3; ++i) dmm[i] = 1e3 * find(ddir[i])->spec.robot.depth_m, pmm[i] = 1e3 * paper_radius_m(rid[i]);
    dem_row(fp, folder, dmm, pmm);
  }

  /* ---- fig. 10 ---- */
  static const char *vdir[3] = {"volts_8.5", "volts_10", "volts_11.5"};
  static const char *vid[3] = {"v85", "v10", "v115"};
  static const char *vpaper[3] = {"reversed", "no net motion", "forward"};
  const char *const conv10[] = {"volts_8.5", "volts_10", "volts_11.5", "volts_8.5_reduced",
                                "volts_10_reduced", "volts_11.5_reduced"};
  fprintf(fp, "## Fig. 10: direction of motion at 5.56 Hz vs voltage\n\n"
              "Convention: %s.\n\n"
              "| voltage | paper | cosim | reduced | agreement | assumed |\n|---|---|---|---|---|---|\n",
          table_convention(conv10, 6));
  for (int i = 0; i < 3; ++i) {
    char rd[64];
    snprintf(rd, sizeof rd, "%s_reduced", vdir[i]);
    const vrun *c = find(vdir[i]), *r = find(rd);
    double vc = speed_of(c), vr = speed_of(r);
    const char *wc = sign_word(vc, 2e-4), *wr = sign_word(vr, 2e-4);
    fprintf(fp, "| %.1f V | %s | %s (%.3g mm/s) | %s (%.3g mm/s) | %s | ", c->spec.actuator.volts, fact(vid[i]),
            wc, 1e3 * vc, wr, 1e3 * vr,
            strcmp(wc, vpaper[i]) == 0 ? (strcmp(wr, vpaper[i]) == 0 ? "both" : "cosim only")
                                       : (strcmp(wr, vpaper[i]) == 0 ? "reduced only" : "neither"));
    assumed(fp, &c->spec, fig10_assumed);
    fprintf(fp, " |\n");
  }
  fprintf(fp, "\n(\"no net motion\": |mean speed| below 0.2 mm/s. Whether any reading and any "
              "monotone voltage map reproduces the sequence: \"Readings\" below.)\n\n");

  /* ---- fig. 11 ---- */
  const char *const conv11[] = {"s_curve", "s_curve_reduced"};
  const vrun *sc = find("s_curve"), *sr = find("s_curve_reduced");
  fprintf(fp, "## Fig. 11: S-curve (bevel 0 -> 180 deg at half time)\n\n"
              "Convention: %s.\n\nThe paper: %s. Assumed: ",
          table_convention(conv11, 2), fact("fig11"));
  assumed(fp, &sc->spec, fig11_assumed);
  fprintf(fp, ".\n\n| | cosim | reduced |\n|---|---|---|\n");
  fprintf(fp, "| first arc radius | %.0f mm | %.0f mm |\n", 1e3 * seg_radius(sc, 0), 1e3 * seg_radius(sr, 0));
  fprintf(fp, "| second arc radius | %.0f mm | %.0f mm |\n", 1e3 * seg_radius(sc, 1), 1e3 * seg_radius(sr, 1));
  fprintf(fp, "| path length | %.0f mm | %.0f mm |\n", sc->st == BW_OK ? 1e3 * sc->sum.path_length_m : NAN,
          sr->st == BW_OK ? 1e3 * sr->sum.path_length_m : NAN);
  fprintf(fp, "| final yaw | %.1f deg | %.1f deg |\n\n", sc->st == BW_OK ? sc->sum.final_rpy_deg[2] : NAN,
          sr->st == BW_OK ? sr->sum.final_rpy_deg[2] : NAN);
  fprintf(fp, "The paper shows the S shape only (no radii); an S needs the heading rate to flip "
              "sign once, which both models do when the two arcs turn opposite ways.\n\n");

  /* ---- simulation claims ---- */
  const vrun *f5 = find("fig5_reduced");
  const char *const conv5[] = {"fig5_reduced"};
  fprintf(fp, "## Simulation claims (reduced thrust model)\n\n"
              "Convention: %s.\n\n| case | paper | reduced | assumed |\n|---|---|---|---|\n"
              "| fig. 5 | %s | %s (%.3g mm/s; f1 = %.3g N) | ",
          table_convention(conv5, 1), fact("fig5"), sign_word(speed_of(f5), 2e-4), 1e3 * speed_of(f5),
          f5->sum.drag_fwd_n);
  assumed(fp, &f5->spec, fig5_assumed);
  fprintf(fp, " |\n| figs. 6/7 | %s | see \"Readings\" | the map's grid (below) |\n\n", fact("fig67"));

  /* ---- readings ---- */
  fprintf(fp, "## Readings: which readings of the paper reproduce which claims\n\n"
              "The paper states: %s; %s, with %s; %s, with %s; %s; %s, but gives neither the depth "
              "nor the body area of its simulations (which frequency figs. 6/7 reverse at is not "
              "stated either). burrow makes each reading a key (docs/reduced-models.md) and runs "
              "every combination with the exact thrust model (Table I consistent, other keys at "
              "their defaults or --set). ",
          fact("stop"), fact("f2"), fact("mu1"), fact("masses_text"), fact("m1"), fact("eq7"),
          fact("f1"));
  if (rows) {
    readings_note(fp, &plan, base);
    bw_readings_table_md(fp, rows, nrows, &plan);
    int all = 0;
    for (int i = 0; i < nrows; ++i) all += rows[i].reproduced[0] && rows[i].reproduced[1] && rows[i].reproduced[2];
    fprintf(fp, "\n%d of %d reading x drag cases reproduce all three claims at once.\n", all, nrows);
  } else {
    fprintf(fp, "\nThe readings factorial failed; its message went to stderr.\n");
  }
  if (failed) fprintf(fp, "\n%d run(s) failed; their messages went to stderr.\n", failed);
  st = bw_outfile_commit(&f, err, sizeof err);
  for (int i = 0; i < NRUN; ++i) bw_traj_free(&runs[i].traj);
  free(runs);
  free(rows);
  free(base);
  if (st != BW_OK) return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  if (!o->quiet) printf("validation: %d runs in %.3g s, readings in %.3g s; report: %s\n", NRUN, wall, rwall, path);
  return failed ? 1 : 0;
}
