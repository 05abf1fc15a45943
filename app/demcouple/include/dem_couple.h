/* app/demcouple/include/dem_couple.h — the robot in a DEM bed (`--model dem`):
 * the co-simulation's bodies, actuators and tip motor exactly as in the RFT
 * run, with the medium's wrench on shell and tip from a LIGGGHTS bed driven
 * through its C library (docs/dem-cosim.md).
 *
 * The coupling is explicit and staggered, one coupling step per engine step:
 * the bed advances couple_steps DEM steps with each part's mesh moved from
 * where it is towards the pose its body will reach (the body's present twist
 * plus the difference between the mesh and the body: re-anchored each step,
 * so no drift builds up), and the mean force and moment the beads put on each
 * mesh over those steps act on the body during the engine step that follows.
 *
 * LIGGGHTS runs in its own process, burrow-dem-bed (app/demcouple/
 * dem_bed_server.c, built when LIGGGHTS' library, Debian libliggghts-dev, is
 * found), under mpirun for several ranks; it answers one request per step
 * over two FIFOs in the run's DEM folder. A LIGGGHTS error ends that process,
 * and the co-simulation gets a status with LIGGGHTS' message and keeps what
 * it has. */
#ifndef BW_DEM_COUPLE_H
#define BW_DEM_COUPLE_H

#include <signal.h>

#include "cosim.h"
#include "dem.h"
#include "robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* LIGGGHTS' memory per bead (measured: 80 MB for a bed of 19,700 beads) */
#define BW_DEM_BYTES_PER_BEAD 4096.0

/* what a coupled run measured about its bed (filled by the run as it goes) */
typedef struct {
  bw_dem_plan plan;         /* the box, the pours, the hull's planes */
  long beads;               /* beads in the bed when the coupling began */
  double pour_wall_s;       /* wall time of pouring and settling, s */
  double couple_wall_s;     /* wall time inside LIGGGHTS during the coupling, s */
  long couplings;           /* coupling steps done */
  double anchor_err_m;      /* largest distance, over the run, between a mesh's reference
                               point in LIGGGHTS and the same point of its body before the
                               step re-anchored it, m */
  double lag_m;             /* largest distance between a body's origin and its mesh's
                               before a step re-anchored the mesh (the last step's
                               prediction error), m */
  double est_wall_s;        /* the estimate the run was admitted with, s */
  int ranks;                /* MPI ranks LIGGGHTS ran on */
} bw_dem_couple_report;

/* Box2D style: bw_dem_couple_default(), change what differs */
typedef struct {
  bw_dem_def dem;           /* the bed: beads, contact law, pour (the dem.* keys) */
  double travel_m;          /* the bed reaches this far ahead of the robot's start
                               along its axis (dem.travel_m), m */
  int couple_steps;         /* DEM steps per coupling step; the engine step is
                               couple_steps x dem.dt_s (default 1) */
  int snapshots;            /* bed and mesh VTK snapshots over the run (dem.snapshots) */
  double duration_s;        /* the run's simulated time, s (sizes the estimate) */
  double max_beads;         /* refuse a bed of more beads (default 2e5) */
  double max_wall_s;        /* refuse a run estimated to take longer, s (0 = no limit) */
  double max_bytes;         /* refuse a bed whose LIGGGHTS process would need more memory,
                               bytes (0 = no limit; about BW_DEM_BYTES_PER_BEAD a bead) */
  int ranks;                /* MPI ranks of LIGGGHTS (1: no mpirun) */
  char server[1024];        /* the burrow-dem-bed executable ("" = beside this program,
                               else on PATH) */
  int progress;             /* print the pour's phases on stderr */
  char dir[1024];           /* LIGGGHTS' files: bed.in, the meshes, its log, post/ */
  bw_dem_couple_report *report; /* may be NULL; one run at a time writes it */
  volatile sig_atomic_t *stop;  /* may be NULL: when it becomes nonzero a request
                                   waiting on the bed (the pour takes minutes) ends
                                   the bed and returns BW_EINTERRUPTED */
  /* set by bw_dem_couple_plan */
  bw_dem_plan plan;         /* the box, the pours, the hull's planes */
  double est_wall_s;        /* the estimated wall time, s */
} bw_dem_couple_def;

bw_dem_couple_def bw_dem_couple_default(void);

/* 1 when the bed server can be found (written into path, which may be NULL) */
int bw_dem_couple_available(const bw_dem_couple_def *d, char *path, size_t len);

/* The bed for robot def r at its start pose: the plan (box, pours, the hull
 * of shell and tip at the start roll) and the cost estimate, checked against
 * max_beads and max_wall_s (BW_EINPUT naming dem.* keys with the estimate),
 * into d->plan and d->est_wall_s.
 * Also the engine container the co-simulation must use: the bed's box, so
 * the robot meets the walls the beads meet. */
bw_status bw_dem_couple_plan(bw_dem_couple_def *d, const bw_robot_def *r, double surface_z_m,
                             bw_engine_container_def *container, char *err, size_t errlen);

/* the provider; its model part (provider_user) is a bw_dem_couple_def that
 * outlives the model, its plan computed by bw_dem_couple_plan */
const bw_medium_provider *bw_dem_couple_provider(void);

#ifdef __cplusplus
}
#endif
#endif
