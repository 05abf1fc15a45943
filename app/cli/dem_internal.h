/* app/cli/dem_internal.h — what burrow dem and the calibration share */
#ifndef BW_DEM_INTERNAL_H
#define BW_DEM_INTERNAL_H

#include "dem.h"
#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* the scenario's DEM def: the dem.* keys, medium.surface_z_m and
 * medium.gravity_m_s2 */
void bw_cli_dem_def(const bw_spec *s, bw_dem_def *d);
/* parent's "contact": the beads' contact law and its parameters (dem.json's
 * and a DEM run's summary.json) */
void bw_cli_dem_contact_json(cJSON *parent, const bw_dem_def *d);

/* a DEM library message that names its field ("dem.seed = 4: ...",
 * "medium.gravity_m_s2 = 0: ...") as the scenario's key error
 * ("file:line: dem.seed = 4: ..."); any other message as it is. Returns st. */
bw_status bw_cli_dem_key_error(const bw_spec *s, bw_status st, const char *msg, char *err,
                               size_t errlen);

/* the laws set beside the DEM: paper, rft (superpose), rft (fitted) */
#define BW_DEM_NLAW 3
extern const char *const bw_dem_law_names[BW_DEM_NLAW];

/* steady means and standard deviations over the window */
typedef struct {
  double f[3], f_sd[3];   /* force, world, N */
  double fb[3], fb_sd[3]; /* force, body axes at the pose of each sample, N */
  double m[3], m_sd[3];   /* moment about the body origin, world, N m */
  int n;                  /* samples in the window */
} bw_dem_stats;

typedef struct {
  bw_dem_series series;
  bw_dem_bed bed;
  bw_dem_cost cost;
  bw_dem_stats dem;
  double *law_f[BW_DEM_NLAW], *law_m[BW_DEM_NLAW]; /* n x 3 each */
  bw_dem_stats law[BW_DEM_NLAW];
} bw_dem_result;

/* the medium of law l (0 paper, 1 rft superpose, 2 rft fitted) for a bed:
 * the scenario's keys, the surface and density measured in the bed */
bw_status bw_dem_law_medium(const bw_spec *s, int law, const bw_dem_bed *bed, bw_medium *med, char *err,
                            size_t errlen);

/* steady statistics of a force and moment series (n x 3 each) over [from, to] */
bw_status bw_dem_steady(const bw_dem_case *c, const bw_dem_series *s, const double *f, const double *m,
                        double from_m, double to_m, bw_dem_stats *out);

/* read forces.txt, bed.dump and log.liggghts in dir and evaluate the laws */
bw_status bw_dem_collect(const char *dir, const bw_spec *s, const bw_dem_case *c, const bw_dem_plan *p,
                         bw_dem_result *r, char *err, size_t errlen);
void bw_dem_result_free(bw_dem_result *r);

/* dem.json of a collected run */
cJSON *bw_dem_result_json(const bw_spec *s, const bw_dem_case *c, const bw_dem_plan *p, const bw_dem_result *r,
                          const char *mesh_path, const double pos[3], const double rpy[3]);

/* byte-identical files (both readable) */
int bw_dem_files_equal(const char *a, const char *b);

#ifdef __cplusplus
}
#endif
#endif
