/* cosim/app/validate.c — burrow validate: every paper experiment, paper vs burrow.
 * A sweep over the paper's cases: the runs are independent and run in
 * parallel; files and the report are written afterwards in case order. */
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

/* one run of a case: a scenario file, overrides, a model */
typedef struct {
  const char *file;      /* under the scenarios folder */
  const char *set[4];    /* overrides (NULL-terminated) */
  int model;             /* bw_model_key */
  const char *dir;       /* output sub-folder */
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
  char err[1024];
} vrun;

static const vcase cases[] = {
    {"depth_30.ini", {NULL}, BW_MODEL_COSIM, "depth_30", 0},
    {"depth_45.ini", {NULL}, BW_MODEL_COSIM, "depth_45", 0},
    {"depth_65.ini", {NULL}, BW_MODEL_COSIM, "depth_65", 0},
    {"depth_45.ini", {NULL}, BW_MODEL_REDUCED, "depth_45_reduced", 0},
    {"voltage_556.ini", {"actuator.volts=8.5", NULL}, BW_MODEL_COSIM, "volts_8.5", 1},
    {"voltage_556.ini", {"actuator.volts=10", NULL}, BW_MODEL_COSIM, "volts_10", 1},
    {"voltage_556.ini", {"actuator.volts=11.5", NULL}, BW_MODEL_COSIM, "volts_11.5", 1},
    {"voltage_556.ini", {"actuator.volts=8.5", NULL}, BW_MODEL_REDUCED, "volts_8.5_reduced", 1},
    {"voltage_556.ini", {"actuator.volts=10", NULL}, BW_MODEL_REDUCED, "volts_10_reduced", 1},
    {"voltage_556.ini", {"actuator.volts=11.5", NULL}, BW_MODEL_REDUCED, "volts_11.5_reduced", 1},
    {"s_curve.ini", {NULL}, BW_MODEL_COSIM, "s_curve", 0},
    {"s_curve.ini", {NULL}, BW_MODEL_REDUCED, "s_curve_reduced", 0},
    {"fig5_thrust.ini", {"sim.duration_s=10", NULL}, BW_MODEL_REDUCED, "fig5_reduced", 0},
    {"fig7_forward.ini", {"sim.duration_s=10", NULL}, BW_MODEL_REDUCED, "fig7_forward_reduced", 0},
    {"fig7_reversed.ini", {"sim.duration_s=10", NULL}, BW_MODEL_REDUCED, "fig7_reversed_reduced", 0},
    {"depth_30.ini", {NULL}, BW_MODEL_COSIM, "depth_30_dem", 0},
    {"depth_45.ini", {NULL}, BW_MODEL_COSIM, "depth_45_dem", 0},
    {"depth_65.ini", {NULL}, BW_MODEL_COSIM, "depth_65_dem", 0},
};
enum { NRUN = (int)(sizeof cases / sizeof cases[0]) };

static vrun *runs; /* NRUN results, allocated by bw_cmd_validate */

static vrun *find(const char *dir) {
  for (int i = 0; i < NRUN; ++i)
    if (strcmp(runs[i].c->dir, dir) == 0) return &runs[i];
  return NULL;
}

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
    fprintf(fp, "not available |\n");
    return;
  }
  double rel = (got - paper) / paper;
  fprintf(fp, "%+.0f %% (%s) |\n", 100 * rel, fabs(rel) <= 0.15 ? "agrees within 15 %" : "does not agree");
}

/* fig. 8 with the medium calibrated against the DEM (the same scenarios, the
 * fragment loaded over them), and the calibration's own summary: the
 * fragment's leading comment lines */
static void dem_row(FILE *fp, const char *folder, const double depth_mm[3], const double paper_mm[3]) {
  static const char *ddir[3] = {"depth_30_dem", "depth_45_dem", "depth_65_dem"};
  fprintf(fp, "### Fig. 8 with the DEM-calibrated medium (`%s/%s`, docs/dem.md)\n\n| | ", folder, DEM_MEDIUM);
  for (int i = 0; i < 3; ++i) fprintf(fp, "%.0f mm | ", depth_mm[i]);
  fprintf(fp, "\n|---|---|---|---|\n| paper | ");
  for (int i = 0; i < 3; ++i) fprintf(fp, "%.0f mm | ", paper_mm[i]);
  fprintf(fp, "\n| co-simulation, DEM-calibrated | ");
  for (int i = 0; i < 3; ++i) {
    const vrun *v = find(ddir[i]);
    double r = seg_radius(v, 0);
    /* a radius needs an arc: below 20 mm of path the robot stalled */
    if (v->st == BW_OK && v->sum.path_length_m < 0.02)
      fprintf(fp, "stalls (%.1f mm of path in %.0f s) | ", 1e3 * v->sum.path_length_m, v->spec.sim.duration_s);
    else if (isfinite(r))
      fprintf(fp, "%.0f mm (%+.0f %%) | ", 1e3 * r, 100 * (r - 1e-3 * paper_mm[i]) / (1e-3 * paper_mm[i]));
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

int bw_cmd_validate(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  const char *folder = bw_cli_named(o, "scenarios");
  if (!folder) folder = "scenarios";
  char dir[1024], err[2048];
  snprintf(dir, sizeof dir, "%s", o->out ? o->out : "out/validate");
  bw_status st = bw_mkdirs(dir, err, sizeof err);
  if (st != BW_OK) return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  runs = calloc(NRUN, sizeof *runs);
  if (!runs) return fprintf(stderr, "burrow: out of memory\n"), 1;
  /* load every case first: bad input stops before any run */
  for (int i = 0; i < NRUN; ++i) {
    runs[i].c = &cases[i];
    st = load_case(folder, &runs[i], o->set, o->nset, err, sizeof err);
    if (st != BW_OK) {
      free(runs);
      return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
    }
  }
  double w0 = bw_wall_time();
  int done = 0;
  bw_progress prog;
  bw_progress_begin(&prog, NRUN, "runs", o->progress);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < NRUN; ++i) {
    vrun *r = &runs[i];
    memset(&r->traj, 0, sizeof r->traj);
    if (r->c->model == BW_MODEL_COSIM) {
      bw_cosim *c = NULL;
      r->st = bw_spec_cosim_create(&r->spec, &c, r->err, sizeof r->err);
      if (r->st == BW_OK) r->st = bw_cosim_run(c, &r->traj, &r->sum, NULL, r->err, sizeof r->err);
      bw_cosim_free(c);
    } else {
      r->st = bw_spec_reduced_run(&r->spec, &r->traj, &r->sum, r->err, sizeof r->err);
    }
#pragma omp critical(bw_validate_progress)
    {
      ++done;
      if (omp_get_thread_num() == 0) bw_progress_update(&prog, done);
    }
  }
  bw_progress_end(&prog);
  double wall = bw_wall_time() - w0;
  /* files, in case order */
  int failed = 0;
  for (int i = 0; i < NRUN; ++i) {
    vrun *r = &runs[i];
    char sub[1100];
    bw_path_join(sub, sizeof sub, dir, r->c->dir);
    bw_status wst = bw_mkdirs(sub, err, sizeof err);
    if (wst == BW_OK && r->traj.n > 0) wst = bw_run_write(sub, &r->spec, &r->traj, &r->sum, NULL, err, sizeof err);
    if (r->traj.n > 0) bw_run_print_warnings(r->c->dir, &r->sum);
    if (wst != BW_OK) {
      ++failed;
      fprintf(stderr, "burrow validate: %s: %s\n", r->c->dir, err);
    }
    if (r->st != BW_OK) {
      ++failed;
      fprintf(stderr, "burrow validate: %s (%s): %s\n", r->c->dir, r->c->file, r->err);
    }
  }
  /* the report */
  char path[1200];
  bw_path_join(path, sizeof path, dir, "validation.md");
  bw_outfile f;
  if ((st = bw_outfile_open(&f, path, err, sizeof err)) != BW_OK) {
    for (int i = 0; i < NRUN; ++i) bw_traj_free(&runs[i].traj);
    free(runs);
    return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  }
  FILE *fp = f.fp;
  fprintf(fp, "# Validation: the paper's experiments, paper vs burrow\n\n"
              "Made by `burrow validate` (burrow %s) from the scenario files in `%s/`, %d runs "
              "in %.0f s wall. Each run's files are in its own folder next to this report. "
              "Nothing here is tuned to a figure: the scenarios state every assumption "
              "(front impact stop, assumed fin, voltage map 0.2 N/V, rft medium at the "
              "calibrated zeta).\n\n",
              BW_VERSION, folder, NRUN, wall);
  fprintf(fp, "## Fig. 8: radius of curvature vs depth (constant bevel)\n\n"
              "| depth | paper | cosim | reduced (L / tan phi0) | cosim vs paper |\n|---|---|---|---|---|\n");
  static const double depth_mm[3] = {30, 45, 65}, paper_mm[3] = {327, 252, 254};
  static const char *ddir[3] = {"depth_30", "depth_45", "depth_65"};
  double rred = seg_radius(find("depth_45_reduced"), 0);
  for (int i = 0; i < 3; ++i) {
    double rc = seg_radius(find(ddir[i]), 0);
    fprintf(fp, "| %.0f mm | %.0f mm | %.0f mm | %.0f mm | ", depth_mm[i], paper_mm[i], 1e3 * rc, 1e3 * rred);
    agreement(fp, paper_mm[i] * 1e-3, rc);
  }
  fprintf(fp, "\nThe paper: shallow runs turn wider, below 45 mm the radius is constant. The reduced "
              "model's radius is depth-independent by construction (phi0 = %.0f deg).\n\n",
              find("depth_45_reduced")->spec.steering.phi0_deg);
  dem_row(fp, folder, depth_mm, paper_mm);
  fprintf(fp, "## Fig. 10: direction of motion at 5.56 Hz vs voltage\n\n"
              "| voltage | paper | cosim | reduced | agreement |\n|---|---|---|---|---|\n");
  static const char *vdir[3] = {"volts_8.5", "volts_10", "volts_11.5"};
  static const char *vpaper[3] = {"reversed", "no net motion", "forward"};
  static const double volts[3] = {8.5, 10, 11.5};
  for (int i = 0; i < 3; ++i) {
    char rd[64];
    snprintf(rd, sizeof rd, "%s_reduced", vdir[i]);
    const vrun *c = find(vdir[i]), *r = find(rd);
    double vc = speed_of(c), vr = speed_of(r);
    const char *wc = sign_word(vc, 2e-4), *wr = sign_word(vr, 2e-4);
    fprintf(fp, "| %.1f V | %s | %s (%.3g mm/s) | %s (%.3g mm/s) | %s |\n", volts[i], vpaper[i], wc,
            1e3 * vc, wr, 1e3 * vr,
            strcmp(wc, vpaper[i]) == 0 ? (strcmp(wr, vpaper[i]) == 0 ? "both" : "cosim only")
                                       : (strcmp(wr, vpaper[i]) == 0 ? "reduced only" : "neither"));
  }
  fprintf(fp, "\n(\"no net motion\": |mean speed| below 0.2 mm/s.)\n\n");
  fprintf(fp, "## Fig. 11: S-curve (bevel 0 -> 180 deg at half time)\n\n"
              "| | cosim | reduced |\n|---|---|---|\n");
  const vrun *sc = find("s_curve"), *sr = find("s_curve_reduced");
  fprintf(fp, "| first arc radius | %.0f mm | %.0f mm |\n", 1e3 * seg_radius(sc, 0), 1e3 * seg_radius(sr, 0));
  fprintf(fp, "| second arc radius | %.0f mm | %.0f mm |\n", 1e3 * seg_radius(sc, 1), 1e3 * seg_radius(sr, 1));
  fprintf(fp, "| path length | %.0f mm | %.0f mm |\n", sc->st == BW_OK ? 1e3 * sc->sum.path_length_m : NAN,
          sr->st == BW_OK ? 1e3 * sr->sum.path_length_m : NAN);
  fprintf(fp, "| final yaw | %.1f deg | %.1f deg |\n\n", sc->st == BW_OK ? sc->sum.final_rpy_deg[2] : NAN,
          sr->st == BW_OK ? sr->sum.final_rpy_deg[2] : NAN);
  fprintf(fp, "The paper shows the S shape only (no radii); an S needs the heading rate to flip "
              "sign once, which both models do when the two arcs turn opposite ways.\n\n");
  fprintf(fp, "## Simulation claims (reduced thrust model)\n\n| case | paper | reduced |\n|---|---|---|\n");
  const vrun *f5 = find("fig5_reduced"), *f7f = find("fig7_forward_reduced"), *f7r = find("fig7_reversed_reduced");
  fprintf(fp, "| fig. 5: 10 Hz, 2 N | net forward motion | %s (%.3g mm/s) |\n",
          sign_word(speed_of(f5), 0), 1e3 * speed_of(f5));
  fprintf(fp, "| fig. 7: 10.5 Hz, 3 N | forward region | %s (%.3g mm/s) |\n",
          sign_word(speed_of(f7f), 0), 1e3 * speed_of(f7f));
  fprintf(fp, "| fig. 7: 10.5 Hz, 2 N | reversed region | %s (%.3g mm/s) |\n\n",
          sign_word(speed_of(f7r), 0), 1e3 * speed_of(f7r));
  fprintf(fp, "See docs/reduced-models.md for both mass assignments and both stop sides.\n");
  if (failed) fprintf(fp, "\n%d run(s) failed; their messages went to stderr.\n", failed);
  st = bw_outfile_commit(&f, err, sizeof err);
  for (int i = 0; i < NRUN; ++i) bw_traj_free(&runs[i].traj);
  free(runs);
  if (st != BW_OK) return fprintf(stderr, "burrow: %s\n", err), bw_cli_exit_code(st);
  if (!o->quiet) printf("validation: %d runs in %.3g s; report: %s\n", NRUN, wall, path);
  return failed ? 1 : 0;
}
