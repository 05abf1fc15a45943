/* case.h — a scenario as a library object (the handle C programs and the
 * Python package load scenarios through): a scenario file with `--set`-style
 * overrides, resolved and validated, and the library defs it translates to.
 * The key table and the resolved struct stay inside; every bad value is
 * reported as the command line reports it, "file:line: section.key = value:
 * reason" (docs/library.md). A bw_case does not change once opened except
 * for the defs it computes on first use (bw_case_cosim_def,
 * bw_case_reduced_def): use one per thread, or ask for the defs before
 * sharing it. */
#ifndef BW_CASE_H
#define BW_CASE_H

#include <stddef.h>

#include "core.h"
#include "cosim.h"
#include "media.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bw_case bw_case;

/* Load the scenario file path (NULL: every key at its default), apply the
 * nset overrides set[i] = "section.key=value" in order exactly as `burrow
 * --set` does, and validate. *out is NULL on failure and err holds the
 * message (BW_EINPUT bad input, BW_EIO unreadable file, BW_ENOMEM). */
BW_API bw_status bw_case_open(const char *path, int nset, const char *const *set, bw_case **out,
                              char *err, size_t errlen);

/* free a case and every def it made; NULL ok */
BW_API void bw_case_free(bw_case *c);

/* the scenario's name: scenario.name, else the file's base name, else
 * "default" (out/<name>/ on the command line) */
BW_API const char *bw_case_name(const bw_case *c);

/* the file loaded ("" when none) */
BW_API const char *bw_case_path(const bw_case *c);

/* key "section.key"'s value as text, as a scenario file writes it (vectors
 * "x, y, z", booleans true/false), into buf (size len). BW_EINPUT for an
 * unknown key, naming the closest known one. */
BW_API bw_status bw_case_get(const bw_case *c, const char *key, char *buf, size_t len, char *err,
                             size_t errlen);

/* 1 when sim.model = cosim (the 3D co-simulation), 0 when reduced */
BW_API int bw_case_is_cosim(const bw_case *c);

/* The 3D co-simulation's def: the scenario -> defs translation (obstacles
 * and mesh paths point into c: valid while c lives). */
BW_API bw_status bw_case_cosim_def(bw_case *c, const bw_cosim_def **out, char *err,
                                   size_t errlen);

/* A co-simulation built from that def after the memory estimate of the run
 * (the command line's checks); a part of the def the library refuses is
 * reported against the scenario key that set it. Free with bw_cosim_free. */
BW_API bw_status bw_case_cosim_create(const bw_case *c, bw_cosim **out, char *err, size_t errlen);

/* The same as a model for the step API (bw_cosim_data_create,
 * bw_cosim_step, ...; cosim.h): read-only, shareable by any number of runs on
 * any threads. Free with bw_cosim_model_free after its data. */
BW_API bw_status bw_case_cosim_model(const bw_case *c, bw_cosim_model **out, char *err,
                                     size_t errlen);

/* The reduced pipeline's def (thrust model, needle or tabulated needle
 * model with its turn table, roll schedule, bounds; pointers into c). The
 * turn table (reduced.kinematics = table) is computed on the first call:
 * a co-simulation per roll row, seconds of work. Copy the struct to change
 * it (e.g. its stop flag). */
BW_API bw_status bw_case_reduced_def(bw_case *c, const bw_reduced_def **out, char *err, size_t errlen);

/* the hybrid thrust model of the scenario (robot.*, actuator.*; its drag
 * from reduced.drag_* or the medium); *drag_source (may be NULL) receives
 * "scenario" or the medium law's name. The run's cycles are sim.cycles,
 * sim.skip_cycles (bw_case_get), as `burrow thrust` runs it. */
BW_API bw_status bw_case_thrust_def(const bw_case *c, bw_thrust_def *out, const char **drag_source,
                                    char *err, size_t errlen);

/* the granular medium of the scenario (medium.*) */
BW_API bw_status bw_case_medium(const bw_case *c, bw_medium *out, char *err, size_t errlen);

/* the robot's surface as the medium sees it (robot.mesh / tip_mesh files, or
 * the parametric robot at the tip's roll 0), body frame; free with
 * bw_mesh_free */
BW_API bw_status bw_case_robot_mesh(const bw_case *c, bw_mesh *out, char *err, size_t errlen);

/* a mesh file (STL, OBJ) in the scenario's units (robot.mesh_scale); a
 * missing or unreadable file is BW_EINPUT (bad input), as for `burrow
 * force --mesh` */
BW_API bw_status bw_case_load_mesh(const bw_case *c, const char *path, bw_mesh *out, char *err,
                                   size_t errlen);

/* the summary's segment fits of a trajectory (the roll schedule's segments,
 * robot.constraint_length_m), as `burrow run` writes them */
BW_API bw_status bw_case_fit_segments(const bw_case *c, const bw_traj *t, bw_run_summary *sum,
                                      char *err, size_t errlen);

/* the material point paths are compared at: the nose, robot.length_m ahead
 * of the shell origin on the axis, m */
BW_API double bw_case_path_point_x(const bw_case *c);

#ifdef __cplusplus
}
#endif
#endif
