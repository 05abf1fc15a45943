/* app/cli/cli.c — argument parsing and command dispatch for `burrow` */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>

#include "commands_internal.h"
#include "outdir.h"
#include "paper.h"
#include "sweep.h"

/* the command line, recorded in the lock of each output folder */
static char cmdline[512];

int bw_cli_exit_code(bw_status st) {
  switch (st) {
  case BW_OK: return 0;
  case BW_EINPUT:
  case BW_EMESH: return 2;
  case BW_EIO: return 3;
  case BW_EINTERRUPTED: return 130;
  default: return 1;
  }
}

int bw_cli_load_spec(const bw_cli_opts *o, bw_spec *s) {
  char err[2048];
  bw_status st = BW_OK;
  bw_spec_default(s);
  if (o->scenario) st = bw_scenario_load(o->scenario, s, err, sizeof err);
  for (int i = 0; st == BW_OK && i < o->nset; ++i) st = bw_scenario_set(s, o->set[i], err, sizeof err);
  if (st == BW_OK && o->model) {
    int key = bw_key_find("sim", "model");
    st = bw_spec_set_key(s, key, o->model, NULL, 0, err, sizeof err);
    if (st != BW_OK) {
      const bw_key *k = &bw_keys(&(int){0})[key];
      snprintf(err, sizeof err, "--model %s: expected one of %s", o->model, k->choices);
    }
  }
  if (st == BW_OK) st = bw_spec_validate(s, err, sizeof err);
  if (st != BW_OK) {
    fprintf(stderr, "burrow: %s\n", err);
    return bw_cli_exit_code(st);
  }
  return 0;
}

int bw_cli_out_dir(const bw_cli_opts *o, const bw_spec *s, char *dir, size_t len) {
  return bw_cli_out_dir_lock(o, s, NULL, dir, len);
}

int bw_cli_out_dir_lock(const bw_cli_opts *o, const bw_spec *s, const char *lock, char *dir,
                        size_t len) {
  return bw_cli_out_dir_sub(o, s, NULL, lock, dir, len);
}

int bw_cli_out_dir_sub(const bw_cli_opts *o, const bw_spec *s, const char *sub, const char *lock,
                       char *dir, size_t len) {
  char name[256], err[1200];
  if (o->out) {
    if (strlen(o->out) + 32 >= len) {
      fprintf(stderr, "burrow: --out %.40s...: path too long (at most %zu bytes)\n", o->out, len - 32);
      return 2;
    }
    snprintf(dir, len, "%s", o->out);
  } else {
    bw_spec_name(s, name, sizeof name);
    snprintf(dir, len, "out/%s%s%s", name, sub ? "/" : "", sub ? sub : "");
  }
  size_t l = strlen(dir);
  while (l > 1 && dir[l - 1] == '/') dir[--l] = '\0';
  bw_status st = bw_outdir_claim(dir, lock, cmdline, err, sizeof err);
  if (st != BW_OK) {
    fprintf(stderr, "burrow: %s\n", err);
    return bw_cli_exit_code(st);
  }
  return 0;
}

bw_status bw_cli_claim_dir(const char *dir, char *err, size_t errlen) {
  return bw_outdir_claim(dir, NULL, cmdline, err, errlen);
}

const char *bw_cli_named(const bw_cli_opts *o, const char *name) {
  for (int i = 0; i < o->nnamed; ++i)
    if (strcmp(o->named_key[i], name) == 0) return o->named_val[i];
  return NULL;
}

/* index of word w in a space-separated list, or -1 */
static int word_index(const char *list, const char *w) {
  int idx = 0;
  size_t wl = strlen(w);
  for (const char *p = list; p && *p;) {
    while (*p == ' ') ++p;
    const char *e = strchr(p, ' ');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l == 0) break;
    if (l == wl && strncmp(p, w, l) == 0) return idx;
    ++idx;
    p += l;
  }
  return -1;
}

int bw_cli_named_list(const bw_cli_opts *o, const char *name, const char *const **vals) {
  for (int i = 0; i < o->nnamed; ++i)
    if (strcmp(o->named_key[i], name) == 0) {
      *vals = o->named_list[i];
      return o->named_count[i];
    }
  *vals = NULL;
  return 0;
}

int bw_cli_switch(const bw_cli_command *cmd, const bw_cli_opts *o, const char *name) {
  int i = word_index(cmd->switches, name);
  return i >= 0 && o->flags[i];
}

/* ---- commands ---- */

static int cmd_help(const bw_cli_command *cmd, const bw_cli_opts *o);

static const bw_cli_command commands[] = {
    {"help", "help [keys|paper [--markdown]]: this text, every scenario key, the paper's statements",
     "usage: burrow help [keys|paper [--markdown]]\n"
     "  burrow help          list the commands\n"
     "  burrow help keys     every scenario key: section, type, unit, default, range, doc\n"
     "  burrow help paper    what the paper states that burrow's reports cite\n"
     "  --markdown           print the table as markdown (docs/scenario.md,\n"
     "                       docs/reduced-models.md)\n",
     "", "markdown", 1, 0, cmd_help},
    {"run", "run SCENARIO.ini: the 3D co-simulation (or --model reduced)",
     "usage: burrow run SCENARIO.ini [--model cosim|reduced|dem] [--set section.key=value]...\n"
     "                  [--out DIR] [--ranks N] [--progress] [--profile] [--quiet]\n"
     "  Runs the scenario for sim.duration_s and writes to DIR (default\n"
     "  out/<scenario name>/): trajectory.csv, summary.json, path_top.png,\n"
     "  path_side.png, axial.png, inner.png; the 3D run also disturbed.bt (octovis),\n"
     "  robot.pvd with robot_NNNNNN.vtp snapshots and obstacles.vtp (ParaView), and\n"
     "  draws the reduced model's path beside its own.\n"
     "  --model cosim     the robot on ODE in the granular medium (default: sim.model)\n"
     "  --model reduced   the thrust model's mean velocity drives the kinematic model\n"
     "                    (the paper's quasi-static decoupling)\n"
     "  --model dem       the same robot in a LIGGGHTS bed poured around it (the [dem]\n"
     "                    keys): the beads' force and moment on shell and tip replace\n"
     "                    the law's; also DIR/dem/ (the bed's deck, log, post/bed_*.vtk)\n"
     "                    (docs/dem-cosim.md; scripts/install-deps --dem)\n"
     "  --ranks N         --model dem: LIGGGHTS on N MPI ranks (mpirun; default 1)\n"
     "  --progress        progress bar even when stderr is not a terminal (it shows\n"
     "                    on a terminal for runs longer than 2 s)\n"
     "  --profile         time per step in medium, engine, after the step, disturbed\n"
     "                    map and output\n"
     "  --quiet           no summary on stdout\n"
     "  --target X,Y,Z    steer the nose to X,Y,Z (world, m) closed-loop: plan on the\n"
     "                    tabulated model (burrow plan), measure the pose every stroke,\n"
     "                    replan every target.replan_m slid and command the plan's first\n"
     "                    arc (a held roll is kept while a plan starting with it reaches:\n"
     "                    target.keep_m); writes target.json, target.csv and target_*.png\n"
     "                    besides the run's files; exit 1 when the target is not reached,\n"
     "                    2 when it is refused (docs/target.md)\n"
     "  Ctrl-C stops the run and writes what it has (exit code 130); a second\n"
     "  Ctrl-C ends it at once, leaving no half-written file.\n",
     "target ranks", "", 2, BW_OPT_SCENARIO | BW_OPT_MODEL | BW_OPT_PROFILE, bw_cmd_run},
    {"compare", "compare SCENARIO.ini: 3D co-simulation and reduced model side by side",
     "usage: burrow compare SCENARIO.ini [--fit | --fit-phi0 | --against dem|DIR [--ranks N]]\n"
     "                      [--set section.key=value]... [--out DIR]\n"
     "  Runs the co-simulation and the reduced pipeline on the same scenario and\n"
     "  writes compare.json (per metric: cosim, reduced, relative difference; the 3D\n"
     "  position error and heading error over time: max, final, a time table),\n"
     "  compare_error.csv (both errors at every sample), compare_top.png,\n"
     "  compare_side.png, compare_front.png (y-z), compare_3d.png (both paths in a\n"
     "  3D perspective), compare_error.png, and each run's own files in DIR/cosim\n"
     "  and DIR/reduced. Positions are those of the nose (the point of the axis\n"
     "  robot.length_m ahead of the rear face) in both models.\n"
     "  --fit        fit by nonlinear least squares over the whole 3D path the plain\n"
     "               needle's curvature and speed, and under rft the tabulated\n"
     "               model's scale and speed (reduced.kinematics = table); the\n"
     "               reduced run uses reduced.kinematics with its fit (bicycle: the\n"
     "               needle's, phi0 = atan(kappa L); compare.json \"fit\": both fits,\n"
     "               the residual before and after)\n"
     "  --fit-phi0   give the reduced model the steering angle fitted to the 3D path\n"
     "               (mean effective phi0 of its segments) instead of steering.phi0_deg;\n"
     "               compare.json says which was used\n"
     "  --against dem   instead of the reduced model, the same robot in a LIGGGHTS bed\n"
     "               (run --model dem) as the reference: compare.json with both runs'\n"
     "               mean axial speed, depth change, turn per metre (yaw, pitch), the\n"
     "               co-simulation's position and heading error against the DEM run over\n"
     "               time; DIR (default out/<name>/compare_dem/) holds cosim/ and dem/\n"
     "               (docs/dem-cosim.md)\n"
     "  --against DIR   the same against a DEM run already made in DIR (its\n"
     "               trajectory.csv and summary.json): only the co-simulation runs\n",
     "against ranks", "fit-phi0 fit", 2, BW_OPT_SCENARIO, bw_cmd_compare},
    {"validate", "validate [--out DIR]: every paper experiment, paper vs burrow (validation.md)",
     "usage: burrow validate [--scenarios DIR] [--set section.key=value]... [--out DIR]\n"
     "  Runs the paper's experiments (scenarios/depth_*.ini: fig. 8 radius vs depth;\n"
     "  voltage_556.ini: fig. 10 direction vs voltage; s_curve.ini: fig. 11; the\n"
     "  thrust model's fig. 5 and fig. 7 claims) with the co-simulation and the\n"
     "  reduced model, in parallel, and writes DIR/validation.md (default\n"
     "  out/validate/) with a table per experiment: paper value, cosim, reduced,\n"
     "  agreement; each run's files in its own sub-folder. --set applies to every run.\n"
     "  Also runs the readings factorial of `burrow readings` (readings.csv, and its\n"
     "  table in validation.md; --depths, --map, --scan, --threads as there).\n"
     "  --scenarios DIR   where the scenario files are (default scenarios)\n"
     "  Ctrl-C starts no further run and stops the runs in flight; the finished runs\n"
     "  are written to their folders, validation.md and readings.csv (which need\n"
     "  every run) are not; one line names what ran (exit code 130). During the\n"
     "  readings factorial and the writing, Ctrl-C ends it at once.\n",
     "scenarios depths map scan threads", "", 0, BW_OPT_SCENARIO, bw_cmd_validate},
    {"readings", "readings [SCENARIO.ini]: which readings of the paper reproduce its claims",
     "usage: burrow readings [SCENARIO.ini] [--set section.key=value]... [--out DIR]\n"
     "                       [--depths LO:HI:N] [--map NF:NA] [--scan N] [--threads N]\n"
     "  The exact thrust model over every combination of the paper's open readings\n"
     "  (robot.stop_side inequality|heaviside, robot.inner_friction 0.05|0,\n"
     "  robot.masses text|table, actuator.eq7_sign as_printed|softening) and the\n"
     "  drag f1 it never fixes (its closed form at axis depths LO..HI m, N of them;\n"
     "  default 0.01:0.065:12), for each simulation claim: fig. 5 (10 Hz, 2 N:\n"
     "  forward), figs. 6/7 (a reversal by amplitude at one map frequency; map of NF\n"
     "  frequencies 2-20 Hz x NA amplitudes 0.5-5 N, default 10:10), fig. 10\n"
     "  (5.56 Hz: reversed, none, forward for increasing amplitudes; N amplitudes\n"
     "  0.2-5 N, default 25). Other keys come from the scenario (sim.cycles,\n"
     "  sim.skip_cycles, actuator.saturate, ...). Writes DIR/readings.csv and\n"
     "  DIR/readings.md (default out/readings/); the same bytes for any --threads.\n",
     "depths map scan threads", "", 1, BW_OPT_SCENARIO, bw_cmd_readings},
    {"thrust", "thrust [SCENARIO.ini]: the hybrid stick-slip thrust model alone (figs. 5-7)",
     "usage: burrow thrust [SCENARIO.ini] [--set section.key=value]... [--out DIR]\n"
     "  Integrates the reduced thrust model exactly (event by event) for sim.cycles\n"
     "  cycles from rest and writes thrust.csv (samples at sim.sample_hz), events.csv,\n"
     "  summary.json (mean velocity over cycles [sim.skip_cycles, sim.cycles), state\n"
     "  fractions, energy balance, divergence) and thrust.png (chi1, chi2 over time).\n"
     "  Exit code 1 when the model diverges (files are still written).\n",
     "", "", 1, BW_OPT_SCENARIO, bw_cmd_thrust},
    {"path", "path [SCENARIO.ini]: the kinematic model alone (bicycle or 3D needle, fig. 3)",
     "usage: burrow path [SCENARIO.ini] [--set section.key=value]... [--out DIR]\n"
     "  Propagates the kinematic model (reduced.kinematics = needle | bicycle | table)\n"
     "  under the steering inputs (steering.*) at reduced.speed_m_s (unset: the thrust\n"
     "  model's mean velocity; for table the speed with the tip at psi = 0, scaled by\n"
     "  the table's speed(psi)): in closed form per segment, except the table model while\n"
     "  the tip turns, stepped in pieces of at most 0.25 deg of psi. Writes path.csv\n"
     "  (the rear face centre) and path_top.png, path_side.png (the nose).\n",
     "", "", 1, BW_OPT_SCENARIO, bw_cmd_path},
    {"sweep", "sweep SWEEP.ini: a grid over any scenario keys, in parallel, resumable",
     "usage: burrow sweep SWEEP.ini [--threads N] [--set section.key=value]... [--out DIR]\n"
     "       burrow sweep SWEEP.ini --shard K/N [--out DIR]\n"
     "       burrow sweep SWEEP.ini --merge DIR... [--out DIR]\n"
     "       mpirun -np RANKS burrow sweep SWEEP.ini [--out DIR]\n"
     "  SWEEP.ini has a [sweep] section:\n"
     "    model   = thrust | reduced | cosim\n"
     "    base    = FILE              (optional base scenario, relative to SWEEP.ini)\n"
     "    axis.1  = section.key: start:stop:count[:log]\n"
     "    axis.2  = ...               (optional)\n"
     "    metrics = name, name        (optional; default all of the model's)\n"
     "  and any scenario sections, which override the base. Writes sweep.csv (grid\n"
     "  order, the same bytes for any thread count, rank count or sharding),\n"
     "  sweep.json and sweep.png (line plot, or a contour map with the zero contour,\n"
     "  stuck and diverged points).\n"
     "  DIR/sweep.record holds every finished point: a killed sweep, rerun, computes\n"
     "  only the missing ones (a changed sweep file refuses to resume). A failed point\n"
     "  is recorded as failed and not run again; the record is kept while any point\n"
     "  failed (delete it to retry them) and removed when all succeeded.\n"
     "  --threads N     worker threads per process (default sim.threads; 0 = all cores)\n"
     "  --shard K/N     run only the points p with p % N == K (0 <= K < N) and write\n"
     "                  DIR/sweep-shard-K-of-N.record (resumable); for job arrays\n"
     "  --merge DIR...  merge the shard records found in the DIRs into DIR's\n"
     "                  outputs (the same bytes as one run); a missing or incomplete\n"
     "                  shard is named\n"
     "  Under mpirun or srun (when MPI is built in: burrow --version) rank 0 hands\n"
     "  out points to every rank's threads and writes every output. See docs/cluster.md.\n"
     "  Ctrl-C (SIGINT, SIGTERM or SIGHUP; under mpirun, on every rank) hands out no further\n"
     "  point: thrust points in flight finish, cosim and reduced points stop and are\n"
     "  not recorded; every finished point is in the record, sweep.csv, sweep.json\n"
     "  and sweep.png are not written for the incomplete grid, one line says how far\n"
     "  it got (exit code 130): rerun the same command to resume.\n",
     "threads shard merge...", "", 2, BW_OPT_SCENARIO, bw_cmd_sweep},
    {"force", "force [SCENARIO.ini] [--mesh FILE]: resistive force and moment on any shape (JSON)",
     "usage: burrow force [SCENARIO.ini] [--mesh FILE] [--position X,Y,Z] [--rpy-deg R,P,Y]\n"
     "                    [--velocity VX,VY,VZ] [--omega WX,WY,WZ] [--set medium.key=value]...\n"
     "                    [--facets FILE.csv] [--vtp FILE.vtp]\n"
     "  The medium's resistance (medium.law) on a closed surface mesh: an STL/OBJ file\n"
     "  (--mesh, units scaled by robot.mesh_scale) or the scenario's robot. The body\n"
     "  frame is placed at --position (m, default (0, 0, -robot.depth_m)) with\n"
     "  R = Rz(yaw) Ry(pitch) Rx(roll) (--rpy-deg), moving with --velocity (m/s, of the\n"
     "  body origin) and --omega (rad/s), world frame, z up. Prints a JSON object:\n"
     "  force_n, moment_nm (about the body origin), pressure_force_n, buried_area_m2,\n"
     "  buried_volume_m3, friction_bound_n, axial_fwd_n, axial_back_n. At rest friction\n"
     "  is set-valued: the pressure resultant is reported and the bounds beside it.\n"
     "  --facets FILE.csv   per-facet forces (world frame, N)\n"
     "  --vtp FILE.vtp      the surface with per-facet traction for ParaView\n",
     "mesh position rpy-deg velocity omega facets vtp", "", 1, BW_OPT_SET, bw_cmd_force},
    {"dem", "dem [SCENARIO.ini] [--mesh FILE]: the same body through a DEM bed (LIGGGHTS)",
     "usage: burrow dem [SCENARIO.ini] [--mesh FILE] [--position X,Y,Z] [--rpy-deg R,P,Y]\n"
     "                  --velocity VX,VY,VZ [--omega WX,WY,WZ] [--set section.key=value]...\n"
     "                  [--out DIR] [--ranks N] [--deck-only | --parse-only] [--progress] [--quiet]\n"
     "  The DEM reference (docs/dem.md): writes a LIGGGHTS deck that pours a bed of\n"
     "  beads (the [dem] keys) around the body held at its pose (the pose and twist\n"
     "  arguments of burrow force; the body: --mesh, else the scenario's robot, one\n"
     "  closed convex surface), then drives it dem.travel_m at the twist and records\n"
     "  the force and moment on it; runs it (LIGGGHTS: scripts/install-deps --dem);\n"
     "  writes DIR/dem.json: the series, steady means and deviations over the window\n"
     "  [dem.steady_from_m, dem.travel_m], the bed's surface, density and beads, the\n"
     "  cost, the wall distances, and the same from the paper and rft laws.\n"
     "  --ranks N       run LIGGGHTS on N MPI ranks (mpirun)\n"
     "  --deck-only     write DIR/deck.in, body.stl, case.ini and stop (for a cluster)\n"
     "  --parse-only    read the outputs of a deck already run in DIR (the same arguments)\n",
     "mesh position rpy-deg velocity omega ranks", "deck-only parse-only", 1, BW_OPT_SCENARIO, bw_cmd_dem},
    {"dem-fit", "dem-fit --cases DIR: calibrate the medium laws against burrow dem runs",
     "usage: burrow dem-fit --cases DIR [--out DIR] [--report FILE.md] [--fragment FILE.ini]\n"
     "                      [--set section.key=value]... [--quiet]\n"
     "  Reads every DIR/<case>/{dem.json, case.ini} written by burrow dem and fits, by\n"
     "  GSL's nonlinear least squares, paper's (gamma, mu) and rft's (zeta, alpha_y)\n"
     "  with either weighting to the DEM's steady forces and yaw moments (docs/dem.md).\n"
     "  Writes into --out (default out/dem-fit/): calibration.json, the plots, each\n"
     "  case's dem.json as <case>.json, the report (dem.md, or --report) and the best\n"
     "  law as a scenario fragment (dem_5mm.ini, or --fragment).\n"
     "  --set            keys over every case's scenario (e.g. the laws on coefficients\n"
     "                   measured by dem-plates: --set medium.rft_coefficients=FILE)\n",
     "cases report fragment", "", 0, BW_OPT_OUT | BW_OPT_PROGRESS | BW_OPT_SET, bw_cmd_dem_fit},
    {"dem-plates", "dem-plates [SCENARIO.ini]: RFT coefficients measured by plates in the DEM bed",
     "usage: burrow dem-plates [SCENARIO.ini] [--step-deg D] [--depths D1,D2] [--out DIR]\n"
     "                         [--ranks N] [--deck-only] [--set section.key=value]... [--quiet]\n"
     "       burrow dem-plates --fit FILE.csv\n"
     "  Li et al.'s method in the bed of burrow dem (the [dem] keys): a 50 x 50 x 5 mm\n"
     "  plate at attack angle beta and intrusion angle gamma (both over (-90, 90] every\n"
     "  D deg, default 15) at each depth (m, default 0.06,0.09: the plate centre's at\n"
     "  the steady window's centre), one LIGGGHTS case each\n"
     "  in DIR/<case>/ (default out/dem-plates); the steady force over the window gives\n"
     "  alpha_x, alpha_z per unit depth (docs/medium.md). Writes DIR/plates.csv, the\n"
     "  table medium.rft_coefficients reads, and prints Li's form fitted to it. Cases\n"
     "  with a forces.txt are read, not rerun.\n"
     "  --deck-only     write the decks and stop (run them elsewhere, then again)\n"
     "  --fit FILE.csv  refit a table written before and print the coefficients\n",
     "step-deg depths ranks fit", "deck-only", 1, BW_OPT_SCENARIO,
     bw_cmd_dem_plates},
    {"steer", "steer [SCENARIO.ini]: the 3D turn vector over the bevel's roll (polar plot)",
     "usage: burrow steer [SCENARIO.ini] [--step-deg D] [--set section.key=value]... [--out DIR]\n"
     "  The quasi-static steering balance of the co-simulation (medium.law = rft, the\n"
     "  scenario's cosim.weight) at the start pose for the bevel rolled to psi = 0, D,\n"
     "  2D, ... < 360 deg (D default 15), forward and backward: sideslips s2, s3 and turn\n"
     "  rates k2, k3 per metre slid along the axis. The nose turns toward\n"
     "  k3 e2 - k2 e3; the needle model's is kappa (cos psi e2 + sin psi e3). Writes\n"
     "  steer.csv and steer_polar.png (the forward turn vector over psi in the plane\n"
     "  normal to the axis, e2 right, e3 up, beside the needle model's circle).\n",
     "step-deg", "", 1, BW_OPT_SET | BW_OPT_OUT | BW_OPT_PROGRESS, bw_cmd_steer},
    {"plan", "plan SCENARIO.ini --target X,Y,Z: rolls and duty cycles that steer the nose to a point",
     "usage: burrow plan SCENARIO.ini [--target X,Y,Z] [--set section.key=value]... [--out DIR]\n"
     "  Plans, on the tabulated needle model (the co-simulation's steering balance at\n"
     "  the start pose over the bevel's roll, medium.law = rft), a path of arcs of held\n"
     "  roll or duty-cycled spin (by distance) that brings the nose within target.tol_m\n"
     "  of X,Y,Z (world, m; else target.position_m), keeping target.margin_m from the\n"
     "  [obstacle.NAME] sections and the container and staying below the free surface,\n"
     "  with the least distance slid: A* over a lattice of arcs (docs/target.md).\n"
     "  Writes plan.json (the arcs: roll, duty, length; the search's cost), plan.csv\n"
     "  (the nose's planned path) and plan_{top,side,front,3d}.png. A target outside\n"
     "  the model's reachable set, blocked by obstacles or not found within\n"
     "  target.max_length_m is refused with exit code 2 and the reason.\n",
     "target", "", 2, BW_OPT_SCENARIO, bw_cmd_plan},
};

static const int ncommands = (int)(sizeof commands / sizeof commands[0]);

static void print_help(FILE *fp) {
  fprintf(fp,
          "burrow %s — a steerable burrowing robot in granular media: 3D co-simulation on ODE\n"
          "and the paper's reduced models.\n\n"
          "usage: burrow COMMAND [SCENARIO.ini] [--set section.key=value]... [--out DIR]\n"
          "       burrow COMMAND --help\n\ncommands:\n",
          BW_VERSION);
  for (int i = 0; i < ncommands; ++i) fprintf(fp, "  %-9s %s\n", commands[i].name, commands[i].summary);
  fprintf(fp,
          "\noptions:\n  --help     this text\n  --version  print the version\n\n"
          "Exit codes: 0 ok, 1 run failed (e.g. diverged), 2 bad input, 3 I/O error,\n"
          "130 interrupted (Ctrl-C).\n");
}

static int cmd_help(const bw_cli_command *cmd, const bw_cli_opts *o) {
  if (o->scenario && strcmp(o->scenario, "keys") == 0) {
    bw_keys_print(stdout, bw_cli_switch(cmd, o, "markdown"));
    return 0;
  }
  if (o->scenario && strcmp(o->scenario, "paper") == 0) {
    bw_paper_print(stdout, bw_cli_switch(cmd, o, "markdown"));
    return 0;
  }
  if (o->scenario) {
    for (int i = 0; i < ncommands; ++i)
      if (strcmp(commands[i].name, o->scenario) == 0) {
        fputs(commands[i].usage, stdout);
        return 0;
      }
    fprintf(stderr, "burrow: help %s: unknown topic: expected keys, paper or a command name\n", o->scenario);
    return 2;
  }
  print_help(stdout);
  return 0;
}

volatile sig_atomic_t bw_cli_stop = 0;
volatile sig_atomic_t bw_cli_graceful = 0;

/* SIGINT, SIGTERM and SIGHUP (a closed terminal): while a run is graceful
 * the first one sets the stop flag; any other ends the process at once with
 * its temporaries removed, by the signal's default action (the handler stays
 * installed, so a second identical signal reaches it too) */
static void on_signal(int sig) {
  if (bw_cli_graceful && !bw_cli_stop) {
    bw_cli_stop = 1;
    return;
  }
  bw_outfile_cleanup_all();
  struct sigaction dfl;
  memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, NULL);
  raise(sig); /* pending until the handler returns (sig is blocked in it) */
}

static void install_signals(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  /* one handler at a time: a different signal waits until the cleanup ends */
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; ++i) sigaddset(&sa.sa_mask, sigs[i]);
  sa.sa_flags = SA_RESTART;
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; ++i) sigaction(sigs[i], &sa, NULL);
  /* a reader that went away (the DEM bed's process, a closed pipe on stdout)
   * is a failed write, reported as one, not a silent death */
  struct sigaction ign;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, NULL);
}

/* what went to standard output is a result too (burrow force writes its
 * JSON there, --help and --version their text): a failed write is an I/O
 * error, exit 3 */
static int stdout_checked(int rc) {
  errno = 0;
  if (fflush(stdout) != 0 || ferror(stdout)) {
    int e = errno;
    fprintf(stderr, "burrow: standard output: write failed: %s\n",
            e ? strerror(e) : "write error");
    if (rc == 0) rc = 3;
  }
  return rc;
}

int bw_cli_main(int argc, char **argv) {
  if (argc < 2) {
    print_help(stderr);
    return 2;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    print_help(stdout);
    return stdout_checked(0);
  }
  if (strcmp(argv[1], "--version") == 0) {
    const char *mpi = bw_sweep_mpi_library();
    printf("burrow %s\n", bw_version());
    if (mpi)
      printf("MPI: built in (%s): mpirun -np N burrow sweep SWEEP.ini\n", mpi);
    else
      printf("MPI: not built in (burrow sweep runs in one process; --shard K/N still splits a sweep)\n");
    return stdout_checked(0);
  }
  const bw_cli_command *cmd = NULL;
  for (int i = 0; i < ncommands; ++i)
    if (strcmp(commands[i].name, argv[1]) == 0) cmd = &commands[i];
  if (!cmd) {
    fprintf(stderr, "burrow: %s: unknown command (see burrow --help)\n", argv[1]);
    return 2;
  }
  bw_cli_opts o;
  memset(&o, 0, sizeof o);
  for (int i = 2; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(cmd->usage, stdout);
      return stdout_checked(0);
    }
    if (strncmp(a, "--", 2) != 0) {
      if (o.scenario || !cmd->takes_scenario) {
        fprintf(stderr, "burrow %s: unexpected argument '%s' (see burrow %s --help)\n", cmd->name,
                a, cmd->name);
        return 2;
      }
      o.scenario = a;
      continue;
    }
    const char *name = a + 2;
    int sw = word_index(cmd->switches, name);
    if (sw >= 0) {
      o.flags[sw] = 1;
      continue;
    }
    int bit = strcmp(name, "set") == 0        ? BW_OPT_SET
              : strcmp(name, "out") == 0      ? BW_OPT_OUT
              : strcmp(name, "model") == 0    ? BW_OPT_MODEL
              : strcmp(name, "progress") == 0 ? BW_OPT_PROGRESS
              : strcmp(name, "quiet") == 0    ? BW_OPT_PROGRESS
              : strcmp(name, "profile") == 0  ? BW_OPT_PROFILE
                                              : 0;
    char listed[80];
    snprintf(listed, sizeof listed, "%s...", name);
    int is_list = word_index(cmd->named, listed) >= 0;
    int is_named = is_list || word_index(cmd->named, name) >= 0;
    if (!(bit & cmd->shared) && !is_named) {
      fprintf(stderr, "burrow %s: unknown option '%s' (see burrow %s --help)\n", cmd->name, a,
              cmd->name);
      return 2;
    }
    if (bit == BW_OPT_PROGRESS || bit == BW_OPT_PROFILE) {
      if (strcmp(name, "progress") == 0) o.progress = 1;
      if (strcmp(name, "quiet") == 0) o.quiet = 1;
      if (strcmp(name, "profile") == 0) o.profile = 1;
      continue;
    }
    if (i + 1 >= argc || (is_list && strncmp(argv[i + 1], "--", 2) == 0)) {
      fprintf(stderr, "burrow %s: option '%s' needs a value\n", cmd->name, a);
      return 2;
    }
    const char *v = argv[++i];
    int nlist = 1;
    if (is_list)
      while (i + 1 < argc && strncmp(argv[i + 1], "--", 2) != 0) ++i, ++nlist;
    if (strcmp(name, "set") == 0) {
      if (o.nset == BW_CLI_MAX_SET) {
        fprintf(stderr, "burrow %s: more than %d --set options\n", cmd->name, BW_CLI_MAX_SET);
        return 2;
      }
      o.set[o.nset++] = v;
    } else if (strcmp(name, "out") == 0) {
      o.out = v;
    } else if (strcmp(name, "model") == 0) {
      o.model = v;
    } else {
      /* a repeated option: the last one wins, as with --out */
      int k = 0;
      while (k < o.nnamed && strcmp(o.named_key[k], name) != 0) ++k;
      if (k == 16) {
        fprintf(stderr, "burrow %s: more than 16 distinct options\n", cmd->name);
        return 2;
      }
      o.named_key[k] = name;
      o.named_val[k] = v;
      o.named_list[k] = (const char *const *)&argv[i + 1 - nlist];
      o.named_count[k] = nlist;
      if (k == o.nnamed) ++o.nnamed;
    }
  }
  if (cmd->takes_scenario == 2 && !o.scenario) {
    fprintf(stderr, "burrow %s: missing SCENARIO.ini (see burrow %s --help)\n", cmd->name, cmd->name);
    return 2;
  }
  size_t used = 0;
  for (int i = 0; i < argc && used + 2 < sizeof cmdline; ++i) {
    int n = snprintf(cmdline + used, sizeof cmdline - used, "%s%s", i ? " " : "", argv[i]);
    if (n < 0) break;
    used += (size_t)n;
  }
  install_signals();
  return stdout_checked(cmd->run(cmd, &o));
}

/* "X,Y,Z" -> v; 0 or exit code 2 with a message */
static int parse_vec3(const char *cmd, const char *opt, const char *text, double v[3]) {
  const char *p = text;
  for (int k = 0; k < 3; ++k) {
    char *end;
    v[k] = strtod(p, &end);
    if (end == p || !isfinite(v[k])) goto bad;
    p = end;
    while (*p == ' ') ++p;
    if (k < 2) {
      if (*p != ',') goto bad;
      ++p;
    }
  }
  if (*p == '\0') return 0;
bad:
  fprintf(stderr, "burrow %s: --%s %s: expected three finite numbers X,Y,Z\n", cmd, opt, text);
  return 2;
}

int bw_cli_pose_twist(const char *cmd, const bw_cli_opts *o, const bw_spec *s, double pos[3],
                      double rpy_deg[3], double vel[3], double omega[3]) {
  pos[0] = pos[1] = 0;
  pos[2] = s->medium.surface_z_m - s->robot.depth_m;
  for (int k = 0; k < 3; ++k) rpy_deg[k] = vel[k] = omega[k] = 0;
  const char *v;
  int rc;
  if ((v = bw_cli_named(o, "position")) && (rc = parse_vec3(cmd, "position", v, pos))) return rc;
  if ((v = bw_cli_named(o, "rpy-deg")) && (rc = parse_vec3(cmd, "rpy-deg", v, rpy_deg))) return rc;
  if ((v = bw_cli_named(o, "velocity")) && (rc = parse_vec3(cmd, "velocity", v, vel))) return rc;
  if ((v = bw_cli_named(o, "omega")) && (rc = parse_vec3(cmd, "omega", v, omega))) return rc;
  return 0;
}
