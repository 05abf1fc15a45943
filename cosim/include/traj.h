/* cosim/include/traj.h — what a run (reduced or 3D) produces: a sampled
 * trajectory and a summary, the same whichever model made them so the two
 * can be compared line by line (part of the doorway cosim.h) */
#ifndef BW_TRAJ_H
#define BW_TRAJ_H

#include "core.h"
#include "kinematics.h"

#ifdef __cplusplus
extern "C" {
#endif

/* sampled trajectory (structure of arrays, n samples) */
typedef struct {
  int n, cap;
  double *t;          /* s                                  (n)     */
  double *pos;        /* shell origin, world, m             (n x 3) */
  double *quat;       /* shell orientation (w, x, y, z)     (n x 4) */
  double *rpy;        /* roll, pitch, yaw, rad              (n x 3) */
  double *s_rel;      /* inner mass relative to shell, m    (n)     */
  double *v_axial;    /* shell velocity along its axis, m/s (n)     */
  double *f_solenoid; /* solenoid force on the shell, N     (n)     */
  double *psi;        /* tip roll angle, rad                (n)     */
  int *state;         /* stick/slip state (bw_thrust_state) (n)     */
} bw_traj;

bw_status bw_traj_alloc(bw_traj *t, int cap, char *err, size_t errlen);
void bw_traj_free(bw_traj *t);

#define BW_MAX_SEGMENTS 64

/* one constant-steering segment and its circle fit */
typedef struct {
  double t0_s, t1_s;      /* start and end time */
  double psi_deg;         /* commanded tip roll during the segment */
  double radius_m;        /* fitted radius of curvature (inf if straight) */
  double phi0_deg;        /* effective steering angle from R = L / tan(phi0) */
  double rms_m;           /* RMS residual of the fit */
  int npoints;            /* samples used */
} bw_segment;

typedef struct {
  const char *model;            /* "reduced" or "cosim" */
  double duration_s;
  double net_displacement_m;    /* signed progress along the axis, integral of v_axial */
  double mean_axial_speed_m_s;  /* net_displacement / duration */
  double path_length_m;         /* length of the sampled path */
  double chord_m;               /* straight distance start -> end */
  double final_position_m[3];
  double final_rpy_deg[3];
  double depth_change_m;        /* depth at the end - depth at the start (> 0 deeper) */
  double disturbed_volume_m3;
  double wall_time_s;
  double realtime_factor;       /* simulated / wall time */
  long steps;                   /* time steps (cosim) or exact segments (reduced) */
  int diverged;
  char diverged_msg[512];
  int nseg;
  bw_segment seg[BW_MAX_SEGMENTS];
  /* reduced model specifics (NaN when not applicable) */
  double thrust_mean_velocity_m_s;
  const char *drag_source;
  double drag_fwd_n, drag_back_n;
} bw_run_summary;

/* the most roll schedule points the segment fits take */
#define BW_RUN_ROLL_MAX 256

/* split [0, duration] at the roll schedule's times (roll: nroll points, 0 ..
 * BW_RUN_ROLL_MAX, none = psi 0; spinning: one segment, psi NaN) and fit a circle to each
 * segment's samples (segments with fewer than 5 samples are skipped); the
 * effective steering angle is atan(constraint_length_m / R) */
bw_status bw_run_fit_segments(const bw_kin_point *roll, int nroll, int spinning,
                              double constraint_length_m, const bw_traj *t, bw_run_summary *sum,
                              char *err, size_t errlen);

/* path length, chord, final pose, depth change from the trajectory */
void bw_run_finish_summary(const bw_traj *t, bw_run_summary *sum);

#ifdef __cplusplus
}
#endif
#endif
