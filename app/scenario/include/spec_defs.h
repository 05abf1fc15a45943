/* app/scenario/include/spec_defs.h — the one translation from a resolved scenario to the
 * libraries' def structs. It owns the mapping of a bad value back to its
 * file:line and key (bw_spec_key_error); the libraries below never see a
 * scenario. */
#ifndef BW_SPEC_DEFS_H
#define BW_SPEC_DEFS_H

#include <stdio.h>

#include "cosim.h"
#include "plan.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the solenoid of a scenario (actuator.*: F_max or volts through
 * newtons_per_volt or volts_table, alpha_s, f, duty, saturation); its
 * effective F_max is bw_solenoid_fmax */
bw_status bw_spec_solenoid_def(const bw_spec *s, bw_solenoid_def *d, char *err, size_t errlen);

/* shell and inner mass, kg: Table II's values under robot.masses, unless
 * robot.shell_mass_kg / robot.inner_mass_kg are set */
void bw_spec_masses(const bw_spec *s, double *shell_kg, double *inner_kg);

/* the thrust model's parameters; f_fwd/f_back from reduced.* or the medium.
 * *drag_source receives "scenario" or the medium law used (may be NULL) */
bw_status bw_spec_thrust_def(const bw_spec *s, bw_thrust_def *d, const char **drag_source,
                             char *err, size_t errlen);

/* the medium of a scenario (medium.*, layers parsed from medium.layers) */
bw_status bw_spec_medium(const bw_spec *s, bw_medium *m, char *err, size_t errlen);

/* the parametric robot's geometry (robot.*) */
bw_status bw_spec_geometry(const bw_spec *s, bw_robot_geometry_def *g, char *err, size_t errlen);

/* the robot's start pose: robot.start_position_m (unset: the axis robot.depth_m
 * below the surface at x = y = 0, or with the container on at 10 mm from its
 * rear wall) and robot.start_rpy_deg (R = Rz(yaw) Ry(pitch) Rx(roll), pitch > 0
 * nose down, as everywhere) as a (w, x, y, z) quaternion */
void bw_spec_start_pose(const bw_spec *s, double pos_m[3], double quat[4]);

/* the whole robot surface the medium sees (shell, tip at psi = 0, fin; without
 * the faces where shell and tip touch) as one mesh in the body frame:
 * robot.mesh (+ robot.tip_mesh) when set, else the parametric robot at
 * robot.mesh_edge_m; bw_robot_medium_mesh with errors named by key */
bw_status bw_spec_robot_mesh(const bw_spec *s, bw_mesh *out, char *err, size_t errlen);

/* the container walls of a scenario (container.*; the open top at the free
 * surface, centred on x = y = 0) */
void bw_spec_container(const bw_spec *s, bw_engine_container_def *c);

/* create the scenario's [obstacle.NAME] sections as static obstacles in e;
 * errors name the obstacle's section and line */
bw_status bw_spec_add_obstacles(const bw_spec *s, bw_engine *e, char *err, size_t errlen);

/* parse steering.schedule ("t:psi_deg, ...") into points (rad); with an empty
 * schedule one point {0, roll_deg}. *n receives the count (<= cap). */
bw_status bw_spec_roll_schedule(const bw_spec *s, bw_kin_point *pts, int cap, int *n, char *err,
                                size_t errlen);

/* the needle model of a scenario at forward speed speed_m_s; starts at
 * (0, 0, -depth) heading +x */
bw_status bw_spec_needle_def(const bw_spec *s, double speed_m_s, bw_needle_def *d, char *err,
                             size_t errlen);

/* the robot of a scenario's 3D run (robot.*, actuator.*, steering.*, the
 * initial pose robot.depth_m below the surface along +x, cosim.mesh_edge_m,
 * cosim.check_1d with the reduced model's drag); mesh paths point into s */
bw_status bw_spec_robot_def(const bw_spec *s, bw_robot_def *d, char *err, size_t errlen);

/* a scenario's co-simulation def and the storage its pointers point into
 * (obstacle defs, hull points; mesh paths point into the bw_spec, which must
 * outlive it). Not to be copied: def.obstacle points into the struct. */
typedef struct {
  bw_cosim_def def;
  bw_engine_obstacle_def obstacle[BW_MAX_OBSTACLES];
  double points_m[BW_MAX_OBSTACLES][3 * 256];
} bw_spec_cosim;

/* the translation: bw_spec_validate, then every def of the 3D run */
bw_status bw_spec_cosim_def(const bw_spec *s, bw_spec_cosim *x, char *err, size_t errlen);

/* translate s and create the co-simulation; a def part the library refuses is
 * reported against the scenario key that set it */
bw_status bw_spec_cosim_create(const bw_spec *s, bw_cosim **out, char *err, size_t errlen);
/* the same with the translated def changed by edit before create (a medium
 * provider, its engine step, its container: --model dem) */
typedef bw_status (*bw_spec_cosim_edit)(bw_cosim_def *def, void *user, char *err, size_t errlen);
bw_status bw_spec_cosim_create_with(const bw_spec *s, bw_spec_cosim_edit edit, void *user,
                                    bw_cosim **out, char *err, size_t errlen);
/* the same as a model for the step API (bw_cosim_model, read-only, any
 * number of bw_cosim_data on it), after the run's memory budget check */
bw_status bw_spec_cosim_model(const bw_spec *s, bw_cosim_model **out, char *err, size_t errlen);
/* the same for a co-simulation that is not run, only evaluated at its start
 * pose (the turn table's rows): the budget of that pose alone, no samples and
 * no snapshot warning */
bw_status bw_spec_cosim_create_pose(const bw_spec *s, bw_cosim **out, char *err, size_t errlen);

/* memory this process may use for a run, bytes: BURROW_MEMORY_GB (a
 * positive number, GB) when set, else 3/4 of physical memory, of RLIMIT_AS
 * or of the cgroup's memory.max (a batch job's allocation), the lowest */
double bw_memory_budget_bytes(void);
/* the share of it one run of s may use: bw_memory_budget_bytes() over
 * s->runs_at_once (a sweep's concurrent runs) */
double bw_spec_memory_budget_bytes(const bw_spec *s);
/* what one run of s is estimated to need before it starts, bytes (the
 * numbers bw_spec_check_budget compares with the budget): run 1, a 3D run
 * (the map's voxels in the robot, the medium's mesh, the samples); run 0, a
 * co-simulation at its start pose only (a turn-table row: no samples);
 * mesh_only, the medium's mesh alone (the thrust model's drag under rft).
 * NaN for a scenario whose robot cannot be counted (its error is the
 * budget check's). */
double bw_spec_run_bytes(const bw_spec *s, int run, int mesh_only);
/* a 3D run's needs, estimated from its keys before anything is allocated
 * (voxels of the disturbed map, robot facets, samples): BW_EINPUT naming
 * the key when they cannot fit or cannot mean anything (a voxel wider than
 * the robot, a map too small to reach it); a warning on stderr when the
 * snapshots will write more than 5 GB. run 0: a co-simulation only evaluated
 * at its start pose (no samples, no snapshots counted or warned about).
 * Called by bw_spec_cosim_create (run 1) and bw_spec_cosim_create_pose (0). */
bw_status bw_spec_check_budget(const bw_spec *s, int run, char *err, size_t errlen);
/* the parametric robot's mesh at sec.mesh_edge_m (sec "robot": force, dem;
 * "cosim": the surface the medium sees), built and evaluated once: BW_EINPUT
 * naming the key that makes most of its facets, with the estimate, when it
 * cannot fit in memory. Called by bw_spec_robot_mesh before it builds. */
/* the bytes the disturbed-soil map may grow to during a run of s: the
 * memory budget less the mesh and the samples (bw_cosim_def's
 * disturbed_max_bytes: past it the run stops with what it has) */
double bw_spec_map_budget_bytes(const bw_spec *s);
bw_status bw_spec_check_mesh_budget(const bw_spec *s, const char *sec, char *err,
                                    size_t errlen);

/* bytes per robot triangle: peak resident memory over triangles, measured
 * in a Release build on runs dominated by a wide fin (560 in a 3D run with
 * snapshots, 580 in burrow force), with a margin */
#define BW_BYTES_PER_FACET 640.0

/* The turn table of the tabulated needle model (reduced.kinematics = table,
 * docs/reduced-models.md): the co-simulation's quasi-static steering balance,
 * forward motion, at the start pose with the tip held at psi = 0, step, ...
 * below 360 deg (reduced.table_step_deg), one bw_cosim per row, as
 * bw_cosim_steer_row gives it, and the speed at each roll: the thrust model
 * over the run's cycles with the co-simulation's axial resistance at that roll
 * (unless reduced.drag_* set it) and the weight's part along a pitched start's
 * axis, relative to the pipeline's speed (the thrust model at the scenario's
 * drag, the tip at psi = 0), whatever the schedule's first roll. rft only (else the key error names medium.law). *n rows,
 * at most cap. */
#define BW_SPEC_TABLE_MAX 360
bw_status bw_spec_turn_table(const bw_spec *s, bw_needle_twist *rows, int cap, int *n, char *err,
                             size_t errlen);

/* the scenario's needle def (bw_spec_needle_def) with its turn table when
 * reduced.kinematics = table (rows: storage for BW_SPEC_TABLE_MAX, which
 * d->table then points into), reduced.table_scale */
bw_status bw_spec_needle_def_tab(const bw_spec *s, double speed_m_s, bw_needle_def *d,
                                 bw_needle_twist *rows, char *err, size_t errlen);

/* the material point of the robot every path is compared and plotted at: the
 * nose, robot.length_m ahead of the shell origin (the rear face centre) on the
 * axis (docs/outputs.md) */
double bw_spec_path_point_x(const bw_spec *s);
#define BW_PATH_POINT_NAME "nose"

/* a scenario's reduced pipeline def and the storage of its roll schedule and
 * turn table (not to be copied: def.roll, def.needle.table point into the
 * struct) */
typedef struct bw_spec_pose_cells bw_spec_pose_cells;
#define BW_SPEC_START_N 100 /* intervals of the first stroke's profile */
typedef struct {
  bw_reduced_def def;
  bw_kin_point roll[BW_ROLL_SCHEDULE_MAX];
  bw_needle_twist table[BW_SPEC_TABLE_MAX];
  /* reduced.kinematics = pose: the first stroke from rest (def.needle.start_gain) */
  double start_gain[BW_SPEC_START_N];
  double start_fgain[BW_SPEC_START_N]; /* its duty clock (def.needle.start_forward_gain) */
  double start_lateral[BW_SPEC_START_N][4]; /* a swept first stroke's (def.needle.start_lateral) */
  /* reduced.kinematics = pose: the pose table def.needle.row reads (NULL otherwise) */
  bw_pose_grid *grid;
  bw_spec_pose_cells *cells;
} bw_spec_reduced;

/* x filled (x->grid and x->cells set for reduced.kinematics = pose: release
 * them with bw_spec_reduced_release, also before filling x again) */
bw_status bw_spec_reduced_def(const bw_spec *s, bw_spec_reduced *x, char *err, size_t errlen);
void bw_spec_reduced_release(bw_spec_reduced *x);

/* The pose table of reduced.kinematics = pose (reduced/kinematics.h
 * bw_pose_grid): a cell at (psi, pitch, depth) is the co-simulation's
 * steering balances for forward and backward strokes with the robot built at
 * that pose (no obstacles: the medium's answer alone), the tip held at psi,
 * continued from the start's node (bw_cosim_steer_from, the start's node
 * solved cold; docs/reduced-models.md), each weighted by what the strokes
 * slide that way, and the
 * thrust model's speed with the co-simulation's axial resistance there
 * (unless reduced.drag_* set it) and the weight's part along the pitched
 * axis on both masses (bw_thrust_def.axial_accel_m_s2); grid steps
 * reduced.table_step_deg, reduced.pose_pitch_step_deg,
 * reduced.pose_depth_step_m, aligned with the start pose, the depth of the
 * axis centre from the free surface to the container's floor; speeds relative
 * to the start's. With a spinning tip (steering.spin_*) a cell also gives
 * the shell's roll per metre slid forward, measured once per (pitch, depth)
 * in a co-simulation there with heave and pitch held, spinning as the
 * scenario says. *cells is the solver's state (free with
 * bw_spec_pose_cells_free after the grid). */
bw_status bw_spec_pose_grid(const bw_spec *s, bw_pose_grid **grid, bw_spec_pose_cells **cells,
                            char *err, size_t errlen);
void bw_spec_pose_cells_free(bw_spec_pose_cells *c);
/* reduced.pose_table_file set and cells solved since the grid was made (or
 * read): every solved cell written to it (under a temporary name, renamed);
 * bw_spec_pose_grid reads it back when it holds the same scenario's
 * (docs/reduced-models.md). BW_EIO when it cannot be written. */
bw_status bw_spec_pose_grid_save(const bw_spec *s, const bw_pose_grid *g, char *err, size_t errlen);

/* the scenario's obstacles for the planner (out: s->nobstacle entries; a
 * hull as its bounding box in its own frame); names point into s */
bw_status bw_spec_plan_obstacles(const bw_spec *s, bw_plan_obstacle *out, char *err,
                                 size_t errlen);

/* the reduced pipeline of a scenario (bw_reduced_run on bw_spec_reduced_def);
 * stop: NULL or a flag (the command line's Ctrl-C flag, a sweep's) that ends
 * the run with BW_EINTERRUPTED once set */
bw_status bw_spec_reduced_run(const bw_spec *s, volatile sig_atomic_t *stop, bw_traj *traj,
                              bw_run_summary *sum, char *err, size_t errlen);
/* the same on a def already made by bw_spec_reduced_def (the commands make
 * it before their output folder, so that input it refuses leaves no folder);
 * x stays the caller's (bw_spec_reduced_release) */
bw_status bw_spec_reduced_run_def(bw_spec_reduced *x, volatile sig_atomic_t *stop, bw_traj *traj,
                                  bw_run_summary *sum, char *err, size_t errlen);

/* bw_run_fit_segments with the scenario's roll schedule, spin and
 * robot.constraint_length_m */
bw_status bw_spec_fit_segments(const bw_spec *s, const bw_traj *t, bw_run_summary *sum, char *err,
                               size_t errlen);

/* the region a reduced path stays in: the robot's axis below the free
 * surface and, with container.enabled, inside the container */
void bw_spec_needle_bounds(const bw_spec *s, bw_needle_bounds *b);

/* the samples between the 3D run's surface snapshots: cosim.snapshot_every,
 * or the multiple of it that keeps their count within cosim.snapshot_max
 * (0: no snapshots) */
int bw_spec_snapshot_stride(const bw_spec *s);

/* count in sum (BW_WARN_KEY_IGNORED, one each; sum may be NULL) the keys
 * the user set that have no effect on this run: cosim 1 for the 3D run, 0
 * for the reduced model; each message names file:line, the key, its value
 * and why, and is printed to fp as "burrow: warning: ..." (fp may be NULL) */
void bw_spec_warn_unused(const bw_spec *s, int cosim, bw_run_summary *sum, FILE *fp);

#ifdef __cplusplus
}
#endif
#endif
