/* cosim/app/vtk.h — VTK XML files for ParaView: surfaces with per-facet data
 * (.vtp), polylines (paths) and time series collections (.pvd) */
#ifndef BW_VTK_H
#define BW_VTK_H

#include "media.h"

#ifdef __cplusplus
extern "C" {
#endif

/* one mesh placed at a pose, with optional per-facet forces (nfacet x 3,
 * world, N; may be NULL) as cell data: traction_pa (vector), normal_stress_pa */
typedef struct {
  const bw_mesh *mesh;
  bw_pose pose;
  const double *facet_force_n;
} bw_vtp_piece;

/* write pieces (and an optional polyline of npath points, world, m) as one
 * PolyData file, atomically */
bw_status bw_vtp_write(const char *path, const bw_vtp_piece *pieces, int npieces,
                       const double *path_m, int npath, char *err, size_t errlen);

/* a ParaView collection: times[i] -> files[i] (names relative to the .pvd) */
bw_status bw_pvd_write(const char *path, const double *times, const char *const *files, int n,
                       char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
