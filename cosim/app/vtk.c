/* cosim/app/vtk.c — VTK XML PolyData (ASCII) and PVD collections */
#include "vtk.h"

#include <stdio.h>

static void world_point(const bw_pose *p, const double *b, double *w) {
  for (int r = 0; r < 3; ++r)
    w[r] = p->pos_m[r] + p->rot[3 * r] * b[0] + p->rot[3 * r + 1] * b[1] + p->rot[3 * r + 2] * b[2];
}

bw_status bw_vtp_write(const char *path, const bw_vtp_piece *pieces, int npieces,
                       const double *path_m, int npath, char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  FILE *fp = f.fp;
  int nv = 0, nt = 0;
  for (int i = 0; i < npieces; ++i) {
    nv += pieces[i].mesh->nvert;
    nt += pieces[i].mesh->nfacet;
  }
  int nlines = npath > 1 ? 1 : 0;
  fprintf(fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
              "byte_order=\"LittleEndian\">\n<PolyData>\n");
  fprintf(fp, "<Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"%d\" "
              "NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n",
          nv + (nlines ? npath : 0), nlines, nt);
  fprintf(fp, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int i = 0; i < npieces; ++i) {
    const bw_mesh *m = pieces[i].mesh;
    for (int v = 0; v < m->nvert; ++v) {
      double w[3];
      world_point(&pieces[i].pose, &m->vert[3 * v], w);
      fprintf(fp, "%.9g %.9g %.9g\n", w[0], w[1], w[2]);
    }
  }
  for (int k = 0; nlines && k < npath; ++k)
    fprintf(fp, "%.9g %.9g %.9g\n", path_m[3 * k], path_m[3 * k + 1], path_m[3 * k + 2]);
  fprintf(fp, "</DataArray></Points>\n");
  /* cell data: lines come before polys in VTK's cell order */
  fprintf(fp, "<CellData Vectors=\"traction_pa\">\n"
              "<DataArray type=\"Float64\" Name=\"traction_pa\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  if (nlines) fprintf(fp, "0 0 0\n");
  for (int i = 0; i < npieces; ++i) {
    const bw_mesh *m = pieces[i].mesh;
    for (int t = 0; t < m->nfacet; ++t) {
      const double *F = pieces[i].facet_force_n ? &pieces[i].facet_force_n[3 * t] : NULL;
      double a = m->area[t];
      fprintf(fp, "%.9g %.9g %.9g\n", F ? F[0] / a : 0.0, F ? F[1] / a : 0.0, F ? F[2] / a : 0.0);
    }
  }
  fprintf(fp, "</DataArray>\n<DataArray type=\"Float64\" Name=\"normal_stress_pa\" format=\"ascii\">\n");
  if (nlines) fprintf(fp, "0\n");
  for (int i = 0; i < npieces; ++i) {
    const bw_mesh *m = pieces[i].mesh;
    const double *R = pieces[i].pose.rot;
    for (int t = 0; t < m->nfacet; ++t) {
      const double *F = pieces[i].facet_force_n ? &pieces[i].facet_force_n[3 * t] : NULL;
      double n[3] = {R[0] * m->nx[t] + R[1] * m->ny[t] + R[2] * m->nz[t],
                     R[3] * m->nx[t] + R[4] * m->ny[t] + R[5] * m->nz[t],
                     R[6] * m->nx[t] + R[7] * m->ny[t] + R[8] * m->nz[t]};
      /* compressive stress is positive: the force pushes against the outward normal */
      double s = F ? -(F[0] * n[0] + F[1] * n[1] + F[2] * n[2]) / m->area[t] : 0.0;
      fprintf(fp, "%.9g\n", s);
    }
  }
  fprintf(fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"part\" format=\"ascii\">\n");
  if (nlines) fprintf(fp, "-1\n");
  for (int i = 0; i < npieces; ++i)
    for (int t = 0; t < pieces[i].mesh->nfacet; ++t) fprintf(fp, "%d\n", i);
  fprintf(fp, "</DataArray>\n</CellData>\n");
  if (nlines) {
    fprintf(fp, "<Lines><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    for (int k = 0; k < npath; ++k) fprintf(fp, "%d\n", nv + k);
    fprintf(fp, "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n%d\n"
                "</DataArray></Lines>\n", npath);
  }
  fprintf(fp, "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  int base = 0;
  for (int i = 0; i < npieces; ++i) {
    const bw_mesh *m = pieces[i].mesh;
    for (int t = 0; t < m->nfacet; ++t)
      fprintf(fp, "%d %d %d\n", base + m->tri[3 * t], base + m->tri[3 * t + 1], base + m->tri[3 * t + 2]);
    base += m->nvert;
  }
  fprintf(fp, "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int t = 1; t <= nt; ++t) fprintf(fp, "%d\n", 3 * t);
  fprintf(fp, "</DataArray></Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  return bw_outfile_commit(&f, err, errlen);
}

bw_status bw_pvd_write(const char *path, const double *times, const char *const *files, int n,
                       char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  fprintf(f.fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
  for (int i = 0; i < n; ++i)
    fprintf(f.fp, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", times[i], files[i]);
  fprintf(f.fp, "</Collection>\n</VTKFile>\n");
  return bw_outfile_commit(&f, err, errlen);
}
