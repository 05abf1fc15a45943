/* app/output/include/vtk.h — VTK XML files for ParaView: surfaces with per-facet data
 * (.vtp), the robot's path as a polyline (.vtp), time series collections
 * (.pvd), and a snapshot writer that writes surfaces on its own thread.
 *
 * PolyData files hold their arrays as binary appended data (format="appended",
 * encoding="raw", header_type="UInt64", the host's byte order): an XML header
 * naming each array's offset, then `_` and per array its byte count (UInt64)
 * and its values. ParaView and VTK's vtkXMLPolyDataReader read them. */
#ifndef BW_VTK_H
#define BW_VTK_H

#include "media.h"

#ifdef __cplusplus
extern "C" {
#endif

/* one mesh placed at a pose, with optional per-facet forces (nfacet x 3,
 * world, N; may be NULL) as cell data: traction_pa (vector), normal_stress_pa
 * (compression positive) and part (the piece's index) */
typedef struct {
  const bw_mesh *mesh;
  bw_pose pose;
  const double *facet_force_n;
} bw_vtp_piece;

/* write pieces as one PolyData file, atomically (temporary + rename) */
bw_status bw_vtp_write(const char *path, const bw_vtp_piece *pieces, int npieces, char *err,
                       size_t errlen);

/* write a path of n points (world, m; pos n x 3) as one polyline with point
 * data t_s (times[i], s), atomically */
bw_status bw_vtp_write_path(const char *path, const double *pos_m, const double *times_s, int n,
                            char *err, size_t errlen);

/* a ParaView collection: times[i] -> files[i] (names relative to the .pvd) */
bw_status bw_pvd_write(const char *path, const double *times, const char *const *files, int n,
                       char *err, size_t errlen);

/* Snapshots of the same meshes at many poses. Each file's bytes are laid out
 * once (header, topology, part ids); a snapshot fills only its points,
 * tractions and normal stresses into a preallocated file image, and a thread
 * of the writer writes the filled images in order (temporary + rename) while
 * the caller goes on. Two images are made at open; while every image is still
 * queued (a slow disk, a busy machine) bw_vtp_writer_put makes another, up to
 * 32, and only then waits. The bytes are those of bw_vtp_write for the same
 * pieces, whatever the timing. */
typedef struct bw_vtp_writer bw_vtp_writer;

/* a writer for pieces of these npieces meshes (kept by pointer: they must
 * outlive the writer); BW_ENOMEM, or BW_EIO if the thread cannot start */
bw_status bw_vtp_writer_open(bw_vtp_writer **out, const bw_mesh *const *meshes, int npieces,
                             char *err, size_t errlen);
/* queue a snapshot of pieces (their meshes those given at open, in order) to
 * be written to path; returns the first error of an earlier write, if any */
bw_status bw_vtp_writer_put(bw_vtp_writer *w, const char *path, const bw_vtp_piece *pieces,
                            char *err, size_t errlen);
/* wait for every queued file, stop the thread and free the writer (NULL-safe);
 * returns the first write error */
bw_status bw_vtp_writer_close(bw_vtp_writer *w, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
