/* cosim/models.h — from a resolved scenario to each model's def struct, and
 * the reduced pipeline (thrust model -> kinematics) as a run */
#ifndef BW_MODELS_H
#define BW_MODELS_H

#include "engine.h"
#include "media.h"
#include "robot.h"
#include "run.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the solenoid's F_max: actuator.volts x newtons_per_volt when volts > 0,
 * else actuator.fmax_n */
double bw_spec_fmax(const bw_spec *s);

/* the thrust model's parameters; f_fwd/f_back from reduced.* or the medium.
 * *drag_source receives "scenario" or the medium law used (may be NULL) */
bw_status bw_spec_thrust_def(const bw_spec *s, bw_thrust_def *d, const char **drag_source,
                             char *err, size_t errlen);

/* the medium of a scenario (medium.*, layers parsed from medium.layers) */
bw_status bw_spec_medium(const bw_spec *s, bw_medium *m, char *err, size_t errlen);

/* the parametric robot's geometry (robot.*) */
bw_status bw_spec_geometry(const bw_spec *s, bw_robot_geometry_def *g, char *err, size_t errlen);

/* a mesh as the medium sees it: an indexed triangle surface -> bw_mesh */
bw_status bw_surface_to_mesh(const bw_robot_surface *parts, int nparts, bw_mesh *out, char *err,
                             size_t errlen);

/* the whole robot surface the medium sees (shell, tip at psi = 0, fin; without
 * the faces where shell and tip touch, bw_robot_facing_meshes) as one mesh in
 * the body frame: robot.mesh (+ robot.tip_mesh) when set, else the parametric
 * robot */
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

/* the reduced pipeline: the thrust model over the run's duration gives the
 * mean axial speed (cycles from sim.skip_cycles on), the needle model turns it
 * into a path under the steering inputs; samples at sim.sample_hz. */
bw_status bw_reduced_run(const bw_spec *s, bw_traj *traj, bw_run_summary *sum, char *err,
                         size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
