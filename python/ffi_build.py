"""The burrow package's C binding (cffi, API mode): the declarations the
package calls, checked against the library's real headers when the generated
module is compiled (so a field or signature that changed fails the build).

  python3 ffi_build.py OUT.c     writes the extension module's C source;
                                 CMake compiles it against libburrow.so

Structs are declared with `...;`: only the fields named here, their real
layout and size come from the headers. sig_atomic_t is an integer of the
size <signal.h> gives it."""
import sys

import cffi

CDEF = r"""
typedef int... sig_atomic_t;

typedef enum { BW_OK, BW_EINPUT, BW_EIO, BW_ENOMEM, BW_EDIVERGED, BW_EMESH, BW_ESOLVER,
               BW_EINTERRUPTED, BW_EINTERNAL, ... } bw_status;

const char *bw_version(void);
const char *bw_status_name(bw_status st);
const char *bw_status_text(bw_status st);
bw_status bw_sigint_catch(volatile sig_atomic_t *flag, char *err, size_t errlen);
void bw_sigint_release(void);

/* poses, meshes, the medium */
typedef struct { double pos_m[3]; double rot[9]; } bw_pose;
typedef struct { double v_m_s[3]; double w_rad_s[3]; } bw_twist;
void bw_pose_from_rpy(bw_pose *p, const double pos_m[3], double roll_rad, double pitch_rad,
                      double yaw_rad);
bw_status bw_pose_from_quat(bw_pose *p, const double pos_m[3], const double q_wxyz[4],
                            char *err, size_t errlen);
typedef struct { int nvert; int nfacet; double *cx, *cy, *cz; double *nx, *ny, *nz;
                 double *area; double area_m2; double volume_m3; ...; } bw_mesh;
void bw_mesh_free(bw_mesh *m);
typedef struct { ...; } bw_medium;
typedef struct { ...; } bw_medium_work;
bw_status bw_medium_work_init(bw_medium_work *w, const bw_mesh *mesh, char *err, size_t errlen);
void bw_medium_work_free(bw_medium_work *w);
#define BW_EVAL_AXIAL ...
typedef struct {
  double force_n[3]; double moment_nm[3];
  double pressure_force_n[3]; double pressure_moment_nm[3];
  double buried_area_m2; double buried_volume_m3; double friction_bound_n;
  double axial_fwd_n; double axial_back_n;
  ...;
} bw_medium_result;
typedef struct bw_disturbed bw_disturbed;
bw_status bw_medium_eval(const bw_medium *m, const bw_mesh *mesh, bw_medium_work *work,
                         const bw_pose *pose, const bw_twist *twist, const double ref_m[3],
                         bw_disturbed *disturbed, unsigned flags, double *facet_force_n,
                         bw_medium_result *out, char *err, size_t errlen);

/* trajectories and summaries */
typedef struct {
  int n;
  double *t; double *pos; double *quat; double *rpy; double *s_rel; double *v_axial;
  double *f_solenoid; double *psi; int *state;
  ...;
} bw_traj;
void bw_traj_free(bw_traj *t);
typedef struct { double t0_s, t1_s; double psi_deg; double radius_m; double phi0_deg;
                 double rms_m; int npoints; ...; } bw_segment;
typedef struct { long count; double first_t_s; char first[...]; ...; } bw_warning_stat;
typedef enum { BW_WARN_COUNT, ... } bw_warning;
const char *bw_warning_name(bw_warning w);
typedef struct {
  const char *model;
  double duration_s; double net_displacement_m; double mean_axial_speed_m_s;
  double path_length_m; double chord_m; double final_position_m[3]; double final_rpy_deg[3];
  double depth_change_m; double disturbed_volume_m3; double wall_time_s; double realtime_factor;
  long steps; int diverged; char diverged_msg[...]; int stopped; char stop_msg[...]; int interrupted;
  int nseg; bw_segment seg[...];
  double thrust_mean_velocity_m_s; const char *drag_source; double drag_fwd_n, drag_back_n;
  const char *weight_mode; const char *axial_mode;
  bw_warning_stat warning[...];
  ...;
} bw_run_summary;

/* the reduced models */
typedef struct { double t_s; double value; } bw_kin_point;
typedef struct { double psi_rad; double speed; double slip[2]; double turn[2]; } bw_needle_twist;
typedef struct {
  double curvature_per_m; double speed_m_s; double pos0_m[3]; double quat0[4];
  const bw_needle_twist *table; int ntable; double table_scale;
  ...;
} bw_needle_def;
typedef struct {
  double t_s; double pos_m[3]; double quat[4]; double roll_rad; double pitch_rad;
  double yaw_rad; double psi_rad;
} bw_needle_pose;
bw_status bw_needle_sample(const bw_needle_def *def, const bw_kin_point *roll, int nroll,
                           const double *t_s, int nt, bw_needle_pose *out, char *err,
                           size_t errlen);
typedef struct {
  bw_needle_def needle; int nroll; const bw_kin_point *roll; double speed_m_s;
  volatile sig_atomic_t *stop;
  ...;
} bw_reduced_def;
bw_status bw_reduced_run(const bw_reduced_def *d, bw_traj *traj, bw_run_summary *sum, char *err,
                         size_t errlen);
typedef enum { BW_THRUST_STICK_STICK, BW_THRUST_SLIP_STICK, BW_THRUST_STICK_SLIP,
               BW_THRUST_SLIP_SLIP, ... } bw_thrust_state;
typedef struct { double freq_hz; double fmax_n; double drag_fwd_n; double drag_back_n; ...; }
  bw_thrust_def;
typedef struct { double t; double s1, s2; double v1, v2; double force; bw_thrust_state state; }
  bw_thrust_sample;
typedef struct {
  int cycles; int skip_cycles; double sample_hz; bw_thrust_sample *samples; size_t sample_cap;
  volatile sig_atomic_t *stop;
  ...;
} bw_thrust_run_opts;
typedef struct {
  double mean_velocity_m_s; double net_displacement_m; double state_fraction[4];
  size_t events; size_t samples; int diverged; double diverge_time_s; double t_end_s;
  ...;
} bw_thrust_summary;
bw_thrust_run_opts bw_thrust_run_default(void);
bw_status bw_thrust_run(const bw_thrust_def *d, const bw_thrust_run_opts *o,
                        bw_thrust_summary *out, char *err, size_t errlen);
const char *bw_thrust_state_name(bw_thrust_state s);

/* the co-simulation */
typedef struct { double duration_s; double sample_hz; ...; } bw_cosim_def;
typedef struct bw_cosim_model bw_cosim_model;
typedef struct bw_cosim_data bw_cosim_data;
typedef struct {
  void *user;
  volatile sig_atomic_t *stop;
  ...;
} bw_cosim_hooks;
void bw_cosim_model_free(bw_cosim_model *m);
bw_status bw_cosim_data_create(const bw_cosim_model *m, bw_cosim_data **out, char *err,
                               size_t errlen);
void bw_cosim_data_free(bw_cosim_data *d);
bw_status bw_cosim_reset(const bw_cosim_model *m, bw_cosim_data *d, char *err, size_t errlen);
void bw_cosim_set_hooks(bw_cosim_data *d, const bw_cosim_hooks *hooks);
bw_status bw_cosim_step(const bw_cosim_model *m, bw_cosim_data *d, long nsteps, char *err,
                        size_t errlen);
typedef enum { BW_COSIM_RUNNING, BW_COSIM_FINISHED, BW_COSIM_STOPPED, BW_COSIM_FAILED, ... }
  bw_cosim_run_state;
bw_cosim_run_state bw_cosim_done(const bw_cosim_data *d);
const bw_traj *bw_cosim_traj(const bw_cosim_data *d);
bw_status bw_cosim_summary(const bw_cosim_model *m, bw_cosim_data *d, bw_run_summary *sum,
                           char *err, size_t errlen);
typedef enum { BW_ROBOT_STICK_STICK, BW_ROBOT_SLIP_STICK, BW_ROBOT_STICK_SLIP,
               BW_ROBOT_SLIP_SLIP, ... } bw_robot_state_code;
typedef struct {
  double t_s; long step; bw_cosim_run_state run;
  bw_pose pose[3]; double quat[3][4]; bw_twist twist[3]; double rpy_rad[3];
  double tip_roll_rad, tip_roll_target_rad;
  bw_robot_state_code stick;
  double rel_m, v_axial_m_s, solenoid_n; int solenoid_on; double slid_m, net_m;
  double medium_force_n[2][3], medium_moment_nm[2][3]; double ref_m[3];
  double stick_force_n[3], stick_moment_nm[3];
  ...;
} bw_cosim_state;
bw_status bw_cosim_get_state(const bw_cosim_model *m, const bw_cosim_data *d,
                             bw_cosim_state *out, char *err, size_t errlen);
bw_status bw_cosim_set_roll(const bw_cosim_model *m, bw_cosim_data *d, double psi_rad,
                            double at_s, char *err, size_t errlen);
bw_status bw_cosim_set_spin(const bw_cosim_model *m, bw_cosim_data *d, double rate_rad_s,
                            char *err, size_t errlen);
bw_status bw_cosim_set_actuator(const bw_cosim_model *m, bw_cosim_data *d, int on, double volts,
                                char *err, size_t errlen);

/* a scenario as a library object (case.h) */
typedef struct bw_case bw_case;
bw_status bw_case_open(const char *path, int nset, const char *const *set, bw_case **out,
                       char *err, size_t errlen);
void bw_case_free(bw_case *c);
const char *bw_case_name(const bw_case *c);
const char *bw_case_path(const bw_case *c);
bw_status bw_case_get(const bw_case *c, const char *key, char *buf, size_t len, char *err,
                      size_t errlen);
int bw_case_is_cosim(const bw_case *c);
bw_status bw_case_cosim_def(bw_case *c, const bw_cosim_def **out, char *err, size_t errlen);
bw_status bw_case_cosim_model(const bw_case *c, bw_cosim_model **out, char *err, size_t errlen);
bw_status bw_case_reduced_def(bw_case *c, const bw_reduced_def **out, char *err, size_t errlen);
bw_status bw_case_thrust_def(const bw_case *c, bw_thrust_def *out, const char **drag_source,
                             char *err, size_t errlen);
bw_status bw_case_medium(const bw_case *c, bw_medium *out, char *err, size_t errlen);
bw_status bw_case_robot_mesh(const bw_case *c, bw_mesh *out, char *err, size_t errlen);
bw_status bw_case_load_mesh(const bw_case *c, const char *path, bw_mesh *out, char *err,
                            size_t errlen);
bw_status bw_case_fit_segments(const bw_case *c, const bw_traj *t, bw_run_summary *sum,
                               char *err, size_t errlen);
double bw_case_path_point_x(const bw_case *c);
"""


def ffibuilder():
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    ffi.set_source("burrow._burrow", '#include "burrow.h"\n')
    return ffi


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: ffi_build.py OUT.c")
    ffibuilder().emit_c_code(sys.argv[1])
