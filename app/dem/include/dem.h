/* app/dem/include/dem.h — the DEM reference (burrow dem): a LIGGGHTS deck that pours a
 * bed of beads around a body held at its pose and drags it at a constant twist;
 * the reader of what LIGGGHTS writes; the same quantities from burrow's laws;
 * the calibration of medium keys against a set of DEM cases (docs/dem.md).
 *
 * World frame as everywhere in burrow: z up, the free surface at
 * medium.surface_z_m, the body frame placed at a pose, the twist being the
 * velocity of the body origin and the angular velocity (world frame). */
#ifndef BW_DEM_H
#define BW_DEM_H

#include <signal.h>

#include <cjson/cJSON.h>

#include "media.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the bed and the drag: what a DEM case is made of ---- */
/* Box2D style: bw_dem_default() (the dem.* keys' defaults, docs/dem.md),
 * change what differs; bw_dem_check names a bad field as dem.<field>. SI. */
typedef struct {
  double radius_m[3];          /* bead radii of the three size classes, m, > 0 */
  double mass_fraction[3];     /* their mass fractions (normalised), >= 0, not all 0 */
  double bead_density_kg_m3;   /* solid density of the beads, kg/m^3, > 0 */
  double youngs_pa;            /* Young's modulus (beads and body), Pa, > 0 */
  double poisson;              /* Poisson's ratio, [0, 0.5) */
  double restitution;          /* coefficient of restitution, (0, 1] */
  double friction;             /* bead-bead (and box wall) sliding friction, >= 0 */
  double rolling_friction;     /* bead-bead rolling friction, >= 0 */
  double body_friction;        /* bead-body sliding friction, >= 0 */
  double body_rolling_friction; /* bead-body rolling friction, >= 0 */
  double dt_s;                 /* DEM time step, s, > 0 */
  double settle_s;             /* settling time after each of the two pours, s, > 0 */
  double insert_fraction;      /* solid fraction the beads are inserted at, (0, 0.45] */
  double packing;              /* expected settled solid fraction (sizes the pour), (0, 0.74] */
  double wall_clearance_m;     /* least distance of box walls and floor from the body, m, > 0 */
  double travel_m;             /* distance the body is driven, m, > 0 */
  double steady_from_m;        /* steady window starts after this travel, m, [0, travel_m) */
  double sample_m;             /* travel per output sample (forces averaged over it), m, > 0 */
  int snapshots;               /* VTK stress snapshots over the drag, [0, 1000] */
  int seed;                    /* random seed of the pour, a prime > 10000 */
  double surface_z_m;          /* the bed's free surface (the medium's), m (default 0) */
  double gravity_m_s2;         /* g, m/s^2, > 0 (default 9.81) */
} bw_dem_def;

bw_dem_def bw_dem_default(void);

/* the generators of the bead templates and their size distribution (fixed
 * primes); dem.seed must differ from them */
#define BW_DEM_TEMPLATE_SEEDS 15485867, 32452843, 49979687, 67867967

/* BW_EINPUT with "dem.<field> = <value>: <what is expected>" for the first
 * field out of its range (medium's fields: "medium.surface_z_m", ...) */
bw_status bw_dem_check(const bw_dem_def *d, char *err, size_t errlen);

/* ---- the case and the deck ---- */

/* one DEM case: a closed body mesh (body frame), its pose and twist */
typedef struct {
  const bw_mesh *mesh; /* one closed, convex surface (see bw_dem_body_mesh) */
  bw_pose pose;        /* initial pose */
  double v_m_s[3];     /* velocity of the body origin, world, m/s (not zero) */
  double w_rad_s[3];   /* angular velocity, world, rad/s */
} bw_dem_case;

#define BW_DEM_MAX_PLANES 512

/* what the deck writer derives from the case and the [dem] keys */
typedef struct {
  double lo_m[3], hi_m[3];   /* the box: x, y walls; lo_m[2] the floor, hi_m[2] its top */
  double surface_z_m;        /* the intended bed surface (medium.surface_z_m) */
  double body_lo_m[3], body_hi_m[3]; /* the body's bounds over its whole travel, world */
  double wall_gap_m[6];      /* least distance body-wall: x-, x+, y-, y+, floor, and the
                                cover (surface above the body's highest point) */
  double speed_m_s;          /* |v| of the body origin */
  double drag_s;             /* simulated drag time: travel / speed */
  long settle_steps;         /* per pour */
  long drag_steps;
  long sample_steps;         /* steps per output sample */
  long thermo_steps;         /* steps between progress lines */
  long snapshot_steps;       /* steps between VTK snapshots (0 = none) */
  double pour1_kg, pour2_kg; /* bead mass inserted below the body and around it */
  double keep_kg;            /* the bed's mass once the beads inside the body are deleted */
  double pour1_bot_m, pour1_top_m; /* the two insertion regions' bottoms and tops */
  double pour2_bot_m, pour2_top_m;
  double beads_est;          /* expected number of beads */
  double body_volume_m3;
  double rmax_m, rmin_m;     /* largest, smallest bead radius */
  int nplane;                /* facet planes of the convex body */
  double plane[BW_DEM_MAX_PLANES][4]; /* unit outward normal n and offset c: n·x <= c inside (world) */
} bw_dem_plan;

/* The body as LIGGGHTS needs it: one closed surface, the convex hull of in's
 * vertices (qhull, triangulated). Faces glued face to face (the parametric
 * robot's shell front against its tip's rear face) drop out; every other
 * facet of in must lie on the hull within tol_m, else BW_EINPUT (the body is
 * not convex). BW_EMESH if the hull fails. */
bw_status bw_dem_body_mesh(const bw_mesh *in, double tol_m, bw_mesh *out, char *err, size_t errlen);

/* Derive the box, pours, step counts and the body's facet planes. BW_EINPUT
 * (naming the key or option) if the body is not convex (the beads inserted
 * inside it are deleted through its facet planes), the twist is zero, the
 * body is not below the surface by at least one bead diameter, or the
 * window is empty. */
bw_status bw_dem_plan_make(const bw_dem_def *d, const bw_dem_case *c, bw_dem_plan *p, char *err,
                           size_t errlen);

/* Write DIR/deck.in and DIR/body.stl (the body at its initial pose, world
 * frame). The deck pours in two stages (below the body, then around and
 * over it; beads whose centres lie within a bead radius of the body are
 * deleted after each insertion), settles, writes the bed (bed.dump), then
 * moves the mesh (fix move/mesh: linear, then rotate about the moving origin)
 * and writes forces.txt (fix ave/time of mesh/surface/stress: force, moment
 * about the body origin, the origin; every sample_steps, averaged over them)
 * and post/stress_*.vtk. Atomic per file. */
bw_status bw_dem_write_deck(const char *dir, const bw_dem_def *d, const bw_dem_case *c,
                            const bw_dem_plan *p, char *err, size_t errlen);

/* a mesh (body frame) at pose as an ASCII STL solid named solid (world frame), atomic */
bw_status bw_dem_write_stl(const char *path, const char *solid, const bw_mesh *m,
                           const bw_pose *pose, char *err, size_t errlen);

/* The bed alone, for a co-simulation that moves the bodies itself: DIR/NAME.stl
 * for each of nbody meshes at its pose, and DIR/bed.in: the box, materials and
 * walls of bw_dem_write_deck, one fix mesh/surface/stress NAME per body
 * (moments about ref_m, a point that moves with each mesh), the two pours
 * around the held bodies (the plan's facet planes delete the beads inserted
 * inside their hull), settling, and bed.dump; files named by their paths under
 * dir (LIGGGHTS may run elsewhere). Names are LIGGGHTS ids. */
bw_status bw_dem_write_bed(const char *dir, const bw_dem_def *d, const bw_dem_plan *p, int nbody,
                           const char *const name[], const bw_mesh *const mesh[],
                           const bw_pose pose[], const double ref_m[3], char *err,
                           size_t errlen);

/* ---- plates: RFT coefficients measured by Li et al.'s method ----
 * A thin rigid plate at attack angle beta (the plate's line against the
 * horizontal, in the vertical plane of the motion) moved at intrusion angle
 * gamma (the velocity against the horizontal, gamma > 0 downward), its
 * horizontal motion along world +x: the steady force over depth and face
 * area is alpha(beta, gamma) in burrow's rft convention (media.h):
 *   alpha_x = -F_x / (1e6 d A),  alpha_z = F_z / (1e6 d A)   (N/cm^3)
 * with d the depth of the plate's centre at the steady window's centre and A
 * the area of one face. */
typedef struct {
  double length_m;    /* along the motion's vertical plane (default 0.05: ten 5 mm beads) */
  double width_m;     /* across it (default 0.05) */
  double thickness_m; /* default 0.005 (one bead diameter: beads cannot pass it) */
  double speed_m_s;   /* default 0.02, as burrow dem's reference cases */
} bw_dem_plate_def;

bw_dem_plate_def bw_dem_plate_default(void);

/* the closed box mesh of the plate (body frame: centred, faces normal to
 * body z), and the case: the body rotated by pitch = -beta (its face normal
 * (sin beta, 0, -cos beta)), moving at speed_m_s along (cos gamma, 0,
 * -sin gamma), its centre depth_m below surface_z_m when it has travelled
 * at_travel_m (the steady window's centre: the stress is measured at depth_m,
 * the force being linear in depth over the window); it starts at_travel_m
 * back along the motion. BW_EINPUT for angles outside [-pi/2, pi/2], a
 * non-positive size or depth, a negative at_travel_m. mesh: free with
 * bw_mesh_free; c->mesh points at it. */
bw_status bw_dem_plate_case(const bw_dem_plate_def *p, double beta_rad, double gamma_rad,
                                   double depth_m, double at_travel_m, double surface_z_m,
                                   bw_mesh *mesh, bw_dem_case *c, char *err, size_t errlen);

/* the least depth_m (above) at which the plate at (beta, gamma), driven
 * travel_m with its centre at depth_m at at_travel_m, stays cover_m below
 * the surface over its whole travel (burrow dem's plan refuses less) */
double bw_dem_plate_min_depth(const bw_dem_plate_def *p, double beta_rad, double gamma_rad,
                              double travel_m, double at_travel_m, double cover_m);

/* the stresses per unit depth of a force on the plate at depth_m (above) */
void bw_dem_plate_alpha(const bw_dem_plate_def *p, double depth_m, const double f_n[3],
                               double *alpha_x, double *alpha_z);

/* ---- what LIGGGHTS wrote ---- */

typedef struct {
  int n;             /* samples */
  double *t_s;       /* time since the drag began (end of each sample), s */
  double *travel_m;  /* distance of the body origin from its start, m */
  double *f;         /* force on the body, world, N (n x 3) */
  double *m;         /* moment about the body origin, world, N m (n x 3) */
} bw_dem_series;

typedef struct {
  long nbeads;               /* beads in the bed after the pour */
  long nclass[3];            /* by size class (radius within 1e-6 m of the key) */
  long deleted;              /* beads deleted because they were inserted inside the body */
  long lost;                 /* beads lost out of the box */
  double bead_volume_m3;     /* total solid volume */
  double packing;            /* solid fraction in the interior probe (away from walls,
                                floor, surface and body) */
  double bulk_density_kg_m3; /* packing x bead density */
  double surface_z_m;        /* equivalent surface: floor + (bead volume / packing + body
                                volume) / box area */
  double top_z_m;            /* median over 2 rmax cells of the highest bead top */
  double probe_lo_m[3], probe_hi_m[3];
  double probe_margin_m;     /* the probe's clearance from walls, floor, top and body */
  long probe_beads;
} bw_dem_bed;

typedef struct {
  double wall_s;        /* wall time of the LIGGGHTS run (from its log), s */
  double particle_steps; /* sum over runs of atoms x steps */
  double s_per_particle_step; /* loop time / particle steps, s (x ranks = core-seconds) */
  int ranks;
  double command_wall_s; /* wall time of the whole LIGGGHTS process as burrow saw it, s */
} bw_dem_cost;

/* parse forces.txt (fix ave/time output: step f1..f9); dt_s and the speed
 * turn steps into time and travel. BW_EIO if unreadable, BW_EINPUT naming
 * file:line for a malformed line. Free with bw_dem_series_free. */
bw_status bw_dem_read_forces(const char *path, double dt_s, double speed_m_s, bw_dem_series *out,
                             char *err, size_t errlen);
void bw_dem_series_free(bw_dem_series *s);
/* BW_OK when the series' last sample reaches travel_m (to 1e-9 m); else
 * BW_EINPUT naming path (the forces.txt it was read from): a drag cut short */
bw_status bw_dem_series_reaches(const bw_dem_series *s, double travel_m, const char *path,
                                char *err, size_t errlen);

/* parse bed.dump (LIGGGHTS custom dump: id radius x y z) and measure the bed
 * against the plan: counts, sizes, packing, surface */
bw_status bw_dem_read_bed(const char *path, const bw_dem_def *d, const bw_dem_plan *p,
                          bw_dem_bed *bed, char *err, size_t errlen);

/* parse the LIGGGHTS log: beads deleted and lost, loop times, particle steps */
bw_status bw_dem_read_log(const char *path, bw_dem_bed *bed, bw_dem_cost *cost, char *err,
                          size_t errlen);

/* mean and standard deviation of column k of a n x 3 array over samples whose
 * travel lies in [from, to]; *count receives the number used */
void bw_dem_window_stats(const bw_dem_series *s, const double *a, int k, double from_m,
                         double to_m, double *mean, double *sd, int *count);

/* ---- burrow's laws on the same path ---- */

/* the law's force and moment (about the origin) at every sample of series,
 * the body moved along the same path: pose(t) = translate(v t) o rotate(ω t).
 * f, m: n x 3 each, caller-allocated. */
bw_status bw_dem_law_series(const bw_medium *med, const bw_mesh *mesh, const bw_dem_case *c,
                            const bw_dem_series *s, double *f, double *m, char *err,
                            size_t errlen);

/* the pose of the case after time t */
void bw_dem_pose_at(const bw_dem_case *c, double t_s, bw_pose *out);

/* ---- running LIGGGHTS ---- */

/* the executable on PATH ("liggghts"), or NULL */
const char *bw_dem_liggghts(char *buf, size_t len);

/* run the deck in dir (ranks > 1: through mpirun); progress on stderr from
 * LIGGGHTS' thermo lines (shown when stderr is a terminal or force); its
 * screen output goes to dir/liggghts.out. BW_EIO if it cannot start,
 * BW_ESOLVER if it fails (exit status). stop (may be NULL): when it becomes
 * nonzero, LIGGGHTS is sent SIGTERM and the run returns BW_EINTERRUPTED. */
bw_status bw_dem_run(const char *dir, const bw_dem_plan *p, int ranks, int progress,
                     volatile sig_atomic_t *stop, double *wall_s, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
