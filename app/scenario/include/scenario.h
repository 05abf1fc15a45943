/* app/scenario/include/scenario.h — scenario files: one key table, the resolved spec.
 *
 * Every key a scenario may set is listed once in keys.c (section, name, type,
 * unit, default, range, doc). The loader, the validation, `burrow help keys`
 * and docs/scenario.md all come from that table. Values are SI inside; angles
 * in degrees exist only as keys ending in _deg. */
#ifndef BW_SCENARIO_H
#define BW_SCENARIO_H

#include <stddef.h>
#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BW_STR_MAX 1024 /* longest string value (schedules, paths), bytes */

/* robot.stop_side: inequality (alias rear), heaviside (alias front); the values of
 * bw_thrust_stop_side */
typedef enum { BW_STOP_REAR = 0, BW_STOP_FRONT = 1 } bw_stop_side_key;
/* sim.model: dem = the co-simulation with the medium from a LIGGGHTS bed */
typedef enum { BW_MODEL_REDUCED = 0, BW_MODEL_COSIM = 1, BW_MODEL_DEM = 2 } bw_model_key;
typedef enum { BW_KIN_NEEDLE = 0, BW_KIN_BICYCLE = 1, BW_KIN_TABLE = 2, BW_KIN_POSE = 3 } bw_kinematics_key;
/* reduced.pose_strokes: how the pose model moves along the robot's axis */
typedef enum { BW_STROKES_RESOLVED = 0, BW_STROKES_MEAN = 1 } bw_pose_strokes_key;

#define BW_MAX_OBSTACLES 16

typedef enum { BW_OBST_BOX = 0, BW_OBST_SPHERE = 1, BW_OBST_HULL = 2 } bw_obstacle_type;

/* one [obstacle.NAME] section: a static convex obstacle */
typedef struct {
  char name[48];           /* NAME of the section */
  int type;                /* bw_obstacle_type */
  double center_m[3];      /* position of its centre (hull: of its frame), world, m */
  double rpy_deg[3];       /* orientation R = Rz(yaw) Ry(pitch) Rx(roll), deg */
  double size_m[3];        /* box: full side lengths, m */
  double radius_m;         /* sphere: radius, m */
  char points_m[BW_STR_MAX]; /* hull: "x,y,z; x,y,z; ..." in its frame, m */
  double friction;         /* contact friction coefficient */
  int key_line[8];         /* line where each obstacle key was set (0 = default) */
  int line;                /* line of the section's first key */
  int file;                /* index + 1 into bw_spec.files (0 = --set) */
} bw_obstacle_spec;

/* the resolved scenario: every key's value, SI units */
typedef struct {
  struct {
    char name[128];        /* scenario name ("" = the file's base name) */
    char description[256]; /* free text */
  } scenario;
  struct {
    int model;          /* bw_model_key */
    double duration_s;  /* simulated time, s */
    double dt_s;        /* time step of the 3D simulation, s */
    int cycles;         /* actuator cycles of the thrust model */
    int skip_cycles;    /* first cycles left out of mean velocities */
    double sample_hz;   /* output sample rate, Hz */
    int threads;        /* worker threads for sweeps (0 = all cores) */
  } sim;
  struct {
    double radius_m;            /* shell radius, m */
    double length_m;            /* shell length incl. tip, m */
    double constraint_length_m; /* L between the two no-slip constraints, m */
    double shell_mass_kg;       /* m1: shell incl. steering tip, kg */
    double inner_mass_kg;       /* m2: inner thrusting mass, kg */
    double inner_friction;      /* mu1: inner vs shell, - */
    double spring_n_m;          /* k1, N/m */
    double impact_spring_n_m;   /* k2, N/m */
    double impact_gap_m;        /* x_c, m */
    int stop_side;              /* bw_stop_side_key */
    int masses;                 /* bw_thrust_masses: which body gets which Table II mass */
    double depth_m;             /* depth of the axis below the surface, m */
    double start_position_m[3]; /* start of the shell's rear-face centre, world, m (unset:
                                   (0, 0, surface - depth), or room in the container) */
    double start_rpy_deg[3];    /* start roll, pitch (> 0 nose down), yaw, deg */
    double bevel_deg;           /* bevel angle to the axis, deg */
    double tip_collar_m;        /* tip cylinder behind the bevel, m */
    double fin_length_m;        /* extended contact area, m (0 = none) */
    double fin_width_m;         /* m (0 = 2 R) */
    double fin_thickness_m;     /* m */
    double mesh_edge_m;         /* target mesh edge, m */
    char mesh[512];             /* shell mesh file ("" = parametric) */
    char tip_mesh[512];         /* tip mesh file */
    double mesh_scale;          /* m per file unit */
  } robot;
  struct {
    double freq_hz;            /* square-wave frequency, Hz */
    double fmax_n;             /* F_max of eq. (7), N */
    double duty;               /* on fraction of the square wave, - */
    double solenoid_coeff_n_m; /* alpha_s of eq. (7), N/m */
    double volts;              /* supply voltage, V (0 = use fmax_n) */
    double newtons_per_volt;   /* F_max per volt, N/V */
    char volts_table[BW_STR_MAX]; /* "V:N, ..." measured F_max per voltage ("" = none) */
    double tip_rate_deg_s;     /* tip motor rate limit, deg/s */
    double tip_torque_nm;      /* tip motor torque limit (stall torque), N m */
    int saturate;              /* limit F to [0, F_max] */
    int eq7_sign;              /* bw_thrust_eq7_sign */
  } actuator;
  struct {
    int law;              /* index into medium.law's choices (= bw_medium_law) */
    double density_kg_m3; /* rho */
    double gamma;         /* drag coefficient of sigma = gamma rho g d, - */
    double friction;      /* mu2: shell vs medium, - */
    double surface_z_m;   /* free surface height, m */
    double rft_zeta;      /* RFT scale; NaN = calibrated default */
    int rft_weights;      /* 0 superpose, 1 fitted */
    char rft_coefficients[BW_STR_MAX]; /* "li2013" or a plate table file */
    double rft_alpha_y;   /* RFT tangential coefficient alpha_y, N/cm^3 */
    double rft_overburden;    /* RFT overburden on faces not led, A0, N/cm^3 */
    double rft_overburden_nz; /* its slope in the normal's vertical part, A1, N/cm^3 */
    double rft_smooth_deg; /* leading-rule smoothing, deg */
    double disturbed_factor; /* stress scale in disturbed soil */
    char layers[BW_STR_MAX]; /* "top:rho:gamma:mu:zeta, ..." */
    double gravity_m_s2;  /* g */
  } medium;
  struct {
    double phi0_deg;             /* steering angle of the kinematic models, deg */
    double roll_deg;             /* constant tip roll angle psi, deg */
    char schedule[BW_STR_MAX];   /* "t:psi_deg, ..." roll schedule (overrides roll_deg) */
    double spin_deg_s;           /* constant spin rate of the tip, deg/s */
    double spin_period_s;        /* duty-cycled spinning period (0 = off), s */
    double spin_period_m;        /* the same counted in distance slid (0 = off), m */
    double spin_duty;            /* fraction of each period spent spinning, - */
  } steering;
  struct {
    double speed_m_s;   /* kinematic models' forward speed; NaN = thrust model */
    int kinematics;     /* bw_kinematics_key */
    double drag_fwd_n;  /* f_fwd; NaN = from the medium */
    double drag_back_n; /* f_back; NaN = from the medium */
    int table_i;        /* bw_thrust_table: Table I consistent or as printed */
    double table_step_deg; /* kinematics = table: psi step of the turn table, deg */
    double table_scale;    /* kinematics = table: lambda on the table's lateral twist */
    double pose_pitch_step_deg; /* kinematics = pose: the pose table's pitch step, deg */
    double pose_depth_step_m;   /* kinematics = pose: its depth step, m */
    char pose_table_file[BW_STR_MAX]; /* kinematics = pose: the cells' cache ("" = none) */
    int pose_strokes;           /* kinematics = pose: bw_pose_strokes_key */
  } reduced;
  struct {
    int plots; /* write PNG plots */
  } output;
  struct {
    int enabled;       /* container walls on */
    double size_m[3];  /* inner size, m */
    double friction;   /* wall friction */
  } container;
  struct {
    double position_m[3]; /* the point the nose is steered to, world, m */
    double tol_m;         /* reached within, m */
    double margin_m;      /* clearance kept from obstacles and the container, m */
    double max_length_m;  /* longest plan, m slid */
    double max_pitch_deg; /* the plans' pitch within +-this, deg */
    double replan_m;      /* closed loop: replan every this much slid, m */
    double keep_m;        /* closed loop: keep the executed arc while a plan starting
                             with it is at most this much longer than the best, m */
  } target;
  int nobstacle;
  bw_obstacle_spec obstacle[BW_MAX_OBSTACLES];

  /* where each key got its value: file and line, or "--set" (line 0),
   * or "" for the default */
  struct {
    int file; /* 0 = default, -1 = --set, k > 0 = files[k - 1] */
    int line;
  } origin[128];
  unsigned char set[128];   /* key was given explicitly */
  char files[4][512];       /* scenario files loaded, in order (base first) */
  int nfiles;
  char path[BW_STR_MAX];    /* the scenario file loaded last ("" = none) */
  /* not a key: the runs that share this process's memory budget at once (a
   * sweep's threads; 0 or 1 = the run alone): each plans with its share
   * (bw_spec_memory_budget_bytes) */
  int runs_at_once;

  /* the DEM reference bed (burrow dem; app/dem/include/dem.h, docs/dem.md) */
  struct {
    double radius_m[3];          /* bead radii of the three size classes, m */
    double mass_fraction[3];     /* their mass fractions (normalised), - */
    double bead_density_kg_m3;   /* solid density of the beads, kg/m^3 */
    double youngs_pa;            /* Young's modulus (beads and body), Pa */
    double poisson;              /* Poisson's ratio, - */
    double restitution;          /* coefficient of restitution, - */
    double friction;             /* bead-bead (and box wall) sliding friction, - */
    double rolling_friction;     /* bead-bead rolling friction, - */
    double body_friction;        /* bead-body sliding friction, - */
    double body_rolling_friction; /* bead-body rolling friction, - */
    double dt_s;                 /* DEM time step, s */
    double settle_s;             /* settling time after each of the two pours, s */
    double insert_fraction;      /* solid fraction the beads are inserted at, - */
    double packing;              /* expected settled solid fraction (sizes the pour), - */
    double wall_clearance_m;     /* least distance of box walls and floor from the body, m */
    double travel_m;             /* distance the body is driven, m */
    double steady_from_m;        /* steady window starts after this travel, m */
    double sample_m;             /* travel per output sample (forces averaged over it), m */
    int snapshots;               /* VTK stress snapshots over the drag */
    int seed;                    /* random seed of the pour (prime > 10000) */
    int couple_steps;            /* --model dem: DEM steps per coupling (engine) step */
    double max_beads;            /* --model dem: the largest bed a run may pour */
    double max_wall_s;           /* --model dem: the longest estimated run admitted, s (0: any) */
  } dem;
  /* the co-simulation's own settings (cosim/include/cosim.h, docs/cosim.md) */
  struct {
    double mesh_edge_m;      /* target edge of the robot mesh the medium sees, m */
    double disturbed_res_m;  /* voxel edge of the disturbed-soil map, m */
    int medium_every;        /* steps between refreshes of the axial bounds and drive wrench */
    double medium_every_deg; /* and whenever the tip's roll moved this much, deg */
    int bounds_every;        /* steps between refreshes of the lateral/angular stick bounds */
    double hold_n;           /* paper law: lateral holding force bound, N */
    double hold_nm;          /* paper law: angular holding moment bound, N m */
    int check_1d;            /* run the 1-D check mode (robot confined to its axis) */
    int snapshot_every;      /* samples between surface snapshots (0 = none) */
    int snapshot_max;        /* most snapshots per run (0 = no limit) */
    int weight;              /* index into held|bearing|balance (= bw_cosim_weight) */
    int axial_resistance;    /* index into axial|twist (= bw_cosim_axial) */
  } cosim;
} bw_spec;

typedef enum {
  BW_KEY_REAL,   /* double */
  BW_KEY_INT,    /* int */
  BW_KEY_BOOL,   /* int 0/1 */
  BW_KEY_ENUM,   /* int index into choices */
  BW_KEY_STRING, /* char[size] */
  BW_KEY_VEC3    /* double[3], written "x, y, z" */
} bw_key_type;

/* one scenario key */
typedef struct {
  const char *section;
  const char *name;
  bw_key_type type;
  const char *unit;    /* "" for dimensionless or not numeric */
  const char *def;     /* default as written in a file ("" = unset / derived) */
  double lo, hi;       /* allowed range (REAL, INT) */
  int lo_open, hi_open; /* 1 = bound excluded; ranges with lo > hi are unbounded */
  const char *choices; /* ENUM: "a|b|c"; aliases after the names: "a|b|old=a" */
  const char *doc;     /* one line */
  size_t offset;       /* into bw_spec */
  size_t size;         /* STRING: buffer size */
} bw_key;

/* the value of an ENUM key's choice or alias, -1 when it is none of them */
int bw_key_choice(const bw_key *k, const char *value);

/* the key table; *n receives the number of keys */
const bw_key *bw_keys(int *n);

/* the keys of an [obstacle.NAME] section (offsets into bw_obstacle_spec) */
const bw_key *bw_obstacle_keys(int *n);

/* index of "section.name" in the key table, or -1 */
int bw_key_find(const char *section, const char *name);

/* closest known "section.key" to a misspelt one (never NULL) */
const char *bw_key_suggest(const char *section, const char *name);

/* fill every key with its default */
void bw_spec_default(bw_spec *s);

/* load an INI scenario over the current values of s. Errors name
 * file:line: section.key = value: reason. BW_EINPUT or BW_EIO. */
bw_status bw_scenario_load(const char *path, bw_spec *s, char *err, size_t errlen);

/* handler for the keys of one extra section (e.g. [sweep]): returns BW_OK or
 * an error with a message; file and line locate the key */
typedef bw_status (*bw_section_handler)(void *user, const char *name, const char *value,
                                        const char *file, int line, char *err, size_t errlen);

/* bw_scenario_load, with the keys of section `extra` sent to handler */
bw_status bw_scenario_load_ex(const char *path, bw_spec *s, const char *extra,
                              bw_section_handler handler, void *user, char *err, size_t errlen);

/* apply one "section.key=value" override (--set) */
bw_status bw_scenario_set(bw_spec *s, const char *assignment, char *err, size_t errlen);

/* set one key from text; file/line go into the error and the origin */
bw_status bw_spec_set_key(bw_spec *s, int key, const char *value, const char *file,
                          int line, char *err, size_t errlen);

/* an error about a key, located where the key got its value:
 * "file:line: section.key = value: <reason>" */
bw_status bw_spec_key_error(const bw_spec *s, const char *section, const char *name, char *err,
                            size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* where key (an index of bw_keys) got its value and the value:
 * "file:line: section.key = value" ("--set: ...", "(default): ...") */
void bw_spec_key_where(const bw_spec *s, int key, char *buf, size_t len);

/* checks that involve several keys (skip_cycles < cycles, ...) */
bw_status bw_spec_validate(const bw_spec *s, char *err, size_t errlen);

/* a key's current value as text, as it would be written in a file */
void bw_spec_format_key(const bw_spec *s, int key, char *buf, size_t len);

/* a value of key k stored at p, as text */
void bw_format_value(const bw_key *k, const void *p, char *buf, size_t len);

/* the scenario's name: scenario.name (validated: a name, not a path), else the
 * file's base name with characters outside [A-Za-z0-9._+-] as '_', else "default" */
void bw_spec_name(const bw_spec *s, char *buf, size_t len);

/* print the key table: plain text, or markdown for docs/scenario.md */
void bw_keys_print(FILE *fp, int markdown);

/* write the resolved scenario as an INI file (every key) */
void bw_spec_write_ini(const bw_spec *s, FILE *fp);

#ifdef __cplusplus
}
#endif
#endif
