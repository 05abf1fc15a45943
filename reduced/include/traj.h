/* reduced/include/traj.h — what a run (reduced or 3D) produces: a sampled
 * trajectory and a summary, the same whichever model made them so the two
 * can be compared line by line (part of the doorway cosim.h) */
#ifndef BW_TRAJ_H
#define BW_TRAJ_H

#include "core.h"
#include "actuator.h" /* BW_ROLL_SCHEDULE_MAX, bw_kin_point */

#ifdef __cplusplus
extern "C" {
#endif

/* sampled trajectory (structure of arrays, n samples) */
typedef struct {
  int n, cap;
  double *t;          /* s                                  (n)     */
  double *pos;        /* shell origin, world, m             (n x 3) */
  double *quat;       /* shell orientation (w, x, y, z)     (n x 4) */
  double *rpy;        /* roll, pitch, yaw, rad: R = Rz(yaw) Ry(pitch) Rx(roll),
                         pitch > 0 nose down                (n x 3) */
  double *s_rel;      /* inner mass relative to shell, m    (n)     */
  double *v_axial;    /* shell velocity along its axis, m/s (n)     */
  double *f_solenoid; /* solenoid force on the shell, N     (n)     */
  double *psi;        /* tip roll angle, rad                (n)     */
  int *state;         /* stick/slip state (bw_thrust_state) (n)     */
} bw_traj;

BW_API bw_status bw_traj_alloc(bw_traj *t, int cap, char *err, size_t errlen);

/* the world position of the material point x_m ahead of the shell origin on
 * the shell's axis (body +x) at sample i: pos + x_m R(quat) e_x */
BW_API void bw_traj_point(const bw_traj *t, int i, double x_m, double p[3]);

/* |a - b|, m */
BW_API double bw_dist3(const double a[3], const double b[3]);
/* that point at every sample (p: 3 t->n, may be NULL) and the length of its
 * path (the polyline through the samples) up to each (s: t->n, may be NULL);
 * returns the whole length, m */
BW_API double bw_traj_point_path(const bw_traj *t, double x_m, double *p, double *s);
/* the length of that point's path over the samples (the polyline), m */
BW_API double bw_traj_point_length(const bw_traj *t, double x_m);
BW_API void bw_traj_free(bw_traj *t);

#define BW_MAX_SEGMENTS 64

/* one constant-steering segment and its circle fit; a segment whose path
 * is not planar (its RMS distance from the best-fit plane above
 * max(BW_PLANAR_ABS_M, BW_PLANAR_REL x its RMS distance, within that plane,
 * from its best-fit line): a helix) gets no circle (radius, phi0 and rms NaN,
 * planar 0) */
typedef struct {
  double t0_s, t1_s;      /* start and end time */
  double psi_deg;         /* commanded tip roll during the segment (NaN: spinning) */
  double radius_m;        /* fitted radius of curvature (inf if straight) */
  double phi0_deg;        /* effective steering angle from R = L / tan(phi0) */
  double rms_m;           /* RMS residual of the fit */
  double plane_rms_m;     /* RMS distance of the path from its best-fit plane, m */
  int planar;             /* the path lies in a plane: the circle fit is meaningful */
  int npoints;            /* samples used */
} bw_segment;

#define BW_PLANAR_ABS_M 1e-4 /* m */
#define BW_PLANAR_REL 0.25   /* of the in-plane spread */

/* warnings of a run, counted by kind as MuJoCo counts mjData.warning: the
 * run goes on; the count and the first message of each kind are kept in the
 * summary (summary.json "warnings"), and the command line prints the first */
typedef enum {
  BW_WARN_CONTACTS = 0, /* contacts the engine found past its max_contacts, not stored */
  BW_WARN_SAMPLES,      /* samples of the grid the trajectory could not hold or the
                           model did not give */
  BW_WARN_SEGMENT_FIT,  /* path segments whose circle fit failed, or past BW_MAX_SEGMENTS */
  BW_WARN_DEGENERATE,   /* collider contacts without a usable normal, dropped by the engine */
  BW_WARN_ENGINE_MSG,   /* ODE's own warnings (messages such as "LCP internal error") */
  BW_WARN_KEY_IGNORED,  /* scenario keys the user set that have no effect in this run
                           (counted by the application, which knows the keys) */
  BW_WARN_COUNT
} bw_warning;

typedef struct {
  long count;           /* occurrences in the run */
  double first_t_s;     /* simulated time of the first, s (NaN: after the run) */
  char first[200];      /* its message */
} bw_warning_stat;

/* the key of a warning kind in summary.json: "contacts_past_max",
 * "samples_past_cap", "segment_fits_failed", "contacts_degenerate",
 * "engine_messages", "keys_without_effect" */
BW_API const char *bw_warning_name(bw_warning w);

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
  long pose_cells;              /* the pose-dependent reduced model: pose table cells solved */
  long pose_clamped;            /* rows asked for outside its pitch or depth range */
  double pose_solve_s;          /* wall time in the cells' solves, s */
  long pose_above_floor;        /* cells whose balance ended above |G| = 10 mN */
  long steps;                   /* time steps (cosim) or exact segments (reduced) */
  int diverged;                 /* the run stopped on a divergence (message below) */
  char diverged_msg[512];
  int stopped;                  /* the run ended early, validly: the robot left the sand
                                   or the container (stop_msg says when) */
  int stop_kind;                /* why it stopped (bw_stop_kind; BW_STOP_NONE if it did not) */
  char stop_msg[256];
  int interrupted;              /* the run stopped on request (a stop flag, e.g. SIGINT) */
  int nseg;
  bw_segment seg[BW_MAX_SEGMENTS];
  /* reduced model specifics (NaN when not applicable) */
  double thrust_mean_velocity_m_s;
  const char *drag_source;
  double drag_fwd_n, drag_back_n;
  /* co-simulation under rft: how the weight was carried, which axial
   * resistance the axial row used, and the time means over the sliding
   * steps of the pure-axial resistance and of the law's axial resistance at
   * the solved steering twist, N (NaN when not applicable) */
  const char *weight_mode;
  const char *axial_mode;
  double axial_pure_mean_n, axial_twist_mean_n;
  bw_warning_stat warning[BW_WARN_COUNT];
} bw_run_summary;

/* why a run ended early (bw_run_summary.stop_kind) */
typedef enum {
  BW_STOP_NONE = 0,
  BW_STOP_BREACHED,
  BW_STOP_LEFT_CONTAINER,
  BW_STOP_MAP_MEMORY,   /* the disturbed-soil map reached its share of the memory budget */
  BW_STOP_OUT_OF_MEMORY, /* memory ran out while the map grew (before its share) */
  BW_STOP_MEDIUM         /* a state-dependent medium (a DEM bed) failed: the run up to there */
} bw_stop_kind;

/* the overall progress of a run: its net displacement along the axis over
 * the time it ran, against BW_STALL_SPEED_M_S */
typedef enum { BW_PROGRESS_FORWARD = 0, BW_PROGRESS_BACKWARD, BW_PROGRESS_STALLED } bw_run_headway;

/* below this mean axial speed (|net displacement| / time run) a run has
 * stalled: 0.1 mm/s, under 1 % of the paper's speeds (10 to 25 mm/s), m/s */
#define BW_STALL_SPEED_M_S 1e-4

/* the progress of a run that ran for t_run_s seconds (the last sample's time) */
BW_API bw_run_headway bw_run_progress(const bw_run_summary *sum, double t_run_s);
/* "forward", "backward", "stalled" */
BW_API const char *bw_progress_name(bw_run_headway p);
/* "breached", "left_container", "map_memory", "out_of_memory", "medium_failed" ("" for BW_STOP_NONE) */
BW_API const char *bw_stop_kind_name(bw_stop_kind k);

/* count n occurrences of warning w at simulated time t_s (NaN if none); the
 * message (printf format) is kept if it is the first of its kind */
BW_API void bw_run_warn(bw_run_summary *sum, bw_warning w, long n, double t_s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* split [0, duration] at the roll schedule's times (roll: nroll points, 0 ..
 * BW_ROLL_SCHEDULE_MAX, none = psi 0; spinning: one segment, psi NaN) and fit a circle to each
 * segment's samples (segments with fewer than 5 samples are skipped); the
 * effective steering angle is atan(constraint_length_m / R) */
BW_API bw_status bw_run_fit_segments(const bw_kin_point *roll, int nroll, int spinning,
                                     double constraint_length_m, const bw_traj *t, bw_run_summary *sum,
                                     char *err, size_t errlen);

/* path length, chord, final pose, depth change from the trajectory */
BW_API void bw_run_finish_summary(const bw_traj *t, bw_run_summary *sum);

#ifdef __cplusplus
}
#endif
#endif
