/* app/output/cosim_cmd.c — the 3D run as a command: progress, snapshots for
 * ParaView, the disturbed-soil map, the profile, and graceful interruption */
#define _POSIX_C_SOURCE 200809L
#include "cosim_cmd.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spec_defs.h"
#include "output.h"
#include "vtk.h"

/* parts per snapshot (bw_cosim_snapshot: shell, tip) */
#define VTP_PARTS 2

/* what the hooks need while a run goes on */
typedef struct {
  const char *dir;
  bw_progress prog;
  int nsnap, capsnap;
  double *snap_t;
  char (*snap_file)[32];
  bw_vtp_writer *vtp; /* writes the snapshots on its own thread */
  char err[1024];      /* why a hook failed (the hooks return a status only) */
} run_ctx;

/* a file of an earlier run's snapshot series: robot_NNNNNN.vtp (6 digits or more) */
static int is_snapshot_name(const char *n) {
  size_t len = strlen(n);
  if (len < 16 || strncmp(n, "robot_", 6) != 0 || strcmp(n + len - 4, ".vtp") != 0) return 0;
  for (size_t i = 6; i < len - 4; ++i)
    if (n[i] < '0' || n[i] > '9') return 0;
  return 1;
}

/* remove an earlier run's snapshots, robot.pvd and obstacles.vtp from dir, so that a rerun
 * into the same folder leaves only its own series */
static bw_status clean_snapshots(const char *dir, char *err, size_t errlen) {
  DIR *d = opendir(dir);
  if (!d) return BW_OK; /* nothing there yet */
  char path[1200];
  bw_status st = BW_OK;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!is_snapshot_name(e->d_name) && strcmp(e->d_name, "robot.pvd") != 0 &&
        strcmp(e->d_name, "obstacles.vtp") != 0)
      continue;
    bw_path_join(path, sizeof path, dir, e->d_name);
    if (remove(path) != 0) {
      st = bw_errorf(BW_EIO, err, errlen, "%s: cannot remove an earlier run's snapshot", path);
      break;
    }
  }
  closedir(d);
  return st;
}

static void on_progress(void *user, double t, double t_end) {
  run_ctx *x = user;
  x->prog.total = t_end;
  bw_progress_update(&x->prog, t);
}

static bw_status on_snapshot(void *user, const bw_cosim_snapshot *snap) {
  run_ctx *x = user;
  char name[32], path[1200];
  char *err = x->err;
  const size_t errlen = sizeof x->err;
  if (x->nsnap == x->capsnap) {
    int cap = x->capsnap ? 2 * x->capsnap : 256;
    double *t = realloc(x->snap_t, sizeof *t * (size_t)cap);
    if (!t) return bw_errorf(BW_ENOMEM, err, errlen, "snapshots: out of memory");
    x->snap_t = t;
    char(*f)[32] = realloc(x->snap_file, sizeof *f * (size_t)cap);
    if (!f) return bw_errorf(BW_ENOMEM, err, errlen, "snapshots: out of memory");
    x->snap_file = f;
    x->capsnap = cap;
  }
  snprintf(name, sizeof name, "robot_%06d.vtp", snap->sample);
  bw_path_join(path, sizeof path, x->dir, name);
  bw_vtp_piece pieces[VTP_PARTS];
  const bw_mesh *meshes[VTP_PARTS];
  int np = snap->npart < VTP_PARTS ? snap->npart : VTP_PARTS;
  for (int i = 0; i < np; ++i) {
    pieces[i].mesh = meshes[i] = snap->part[i].mesh;
    pieces[i].pose = snap->part[i].pose;
    pieces[i].facet_force_n = snap->part[i].facet_force_n;
  }
  bw_status st = BW_OK;
  /* the first snapshot lays out the files (the meshes do not change) */
  if (!x->vtp) st = bw_vtp_writer_open(&x->vtp, meshes, np, err, errlen);
  if (st == BW_OK) st = bw_vtp_writer_put(x->vtp, path, pieces, err, errlen);
  if (st != BW_OK) return st;
  x->snap_t[x->nsnap] = snap->t_s;
  snprintf(x->snap_file[x->nsnap], sizeof x->snap_file[0], "%s", name);
  ++x->nsnap;
  return BW_OK;
}

/* the obstacles as one surface file (boxes, spheres, hulls) */
static bw_status write_obstacles(const char *dir, bw_engine *e, char *err, size_t errlen) {
  int n = bw_engine_obstacle_count(e);
  if (n == 0) return BW_OK;
  bw_mesh *meshes = calloc((size_t)n, sizeof *meshes);
  bw_vtp_piece *pieces = calloc((size_t)n, sizeof *pieces);
  bw_status st = meshes && pieces ? BW_OK : BW_ENOMEM;
  int made = 0;
  for (int i = 0; st == BW_OK && i < n; ++i) {
    bw_engine_obstacle_info info;
    double verts[3 * 256];
    int tris[3 * 512];
    st = bw_engine_obstacle_describe(e, (bw_engine_obstacle){i}, &info, verts, 256, tris, 512);
    if (st != BW_OK) break;
    double v[3 * 256];
    int t[3 * 512], nv = 0, nt = 0;
    if (info.type == BW_ENGINE_SHAPE_BOX) {
      for (int k = 0; k < 8; ++k) {
        v[3 * k] = 0.5 * info.sides_m[0] * ((k & 1) ? 1 : -1);
        v[3 * k + 1] = 0.5 * info.sides_m[1] * ((k & 2) ? 1 : -1);
        v[3 * k + 2] = 0.5 * info.sides_m[2] * ((k & 4) ? 1 : -1);
      }
      static const int box[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                  2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
      memcpy(t, box, sizeof box);
      nv = 8;
      nt = 12;
    } else if (info.type == BW_ENGINE_SHAPE_SPHERE) {
      /* a UV sphere: 10 x 20 (182 vertices, 360 triangles) */
      int nlat = 10, nlon = 20;
      v[0] = 0, v[1] = 0, v[2] = info.radius_m;
      nv = 1;
      for (int a = 1; a < nlat; ++a)
        for (int b = 0; b < nlon; ++b) {
          double th = BW_PI * a / nlat, ph = 2 * BW_PI * b / nlon;
          v[3 * nv] = info.radius_m * sin(th) * cos(ph);
          v[3 * nv + 1] = info.radius_m * sin(th) * sin(ph);
          v[3 * nv + 2] = info.radius_m * cos(th);
          ++nv;
        }
      v[3 * nv] = 0, v[3 * nv + 1] = 0, v[3 * nv + 2] = -info.radius_m;
      int south = nv++;
      for (int b = 0; b < nlon; ++b) {
        int b1 = (b + 1) % nlon;
        t[3 * nt] = 0, t[3 * nt + 1] = 1 + b, t[3 * nt + 2] = 1 + b1, ++nt;
        for (int a = 1; a < nlat - 1; ++a) {
          int p = 1 + (a - 1) * nlon, q = 1 + a * nlon;
          t[3 * nt] = p + b, t[3 * nt + 1] = q + b, t[3 * nt + 2] = q + b1, ++nt;
          t[3 * nt] = p + b, t[3 * nt + 1] = q + b1, t[3 * nt + 2] = p + b1, ++nt;
        }
        int p = 1 + (nlat - 2) * nlon;
        t[3 * nt] = p + b, t[3 * nt + 1] = south, t[3 * nt + 2] = p + b1, ++nt;
      }
    } else {
      nv = info.nvert;
      nt = info.ntri;
      memcpy(v, verts, sizeof(double) * 3 * (size_t)nv);
      memcpy(t, tris, sizeof(int) * 3 * (size_t)nt);
    }
    st = bw_mesh_from_triangles(v, nv, t, nt, &meshes[i], err, errlen);
    if (st != BW_OK) break;
    made = i + 1;
    pieces[i].mesh = &meshes[i];
    st = bw_pose_from_quat(&pieces[i].pose, info.pos_m, info.quat, err, errlen);
  }
  char path[1200];
  bw_path_join(path, sizeof path, dir, "obstacles.vtp");
  if (st == BW_OK) st = bw_vtp_write(path, pieces, n, err, errlen);
  for (int i = 0; i < made; ++i) bw_mesh_free(&meshes[i]);
  free(meshes);
  free(pieces);
  return st;
}

bw_status bw_cosim_command_run(const bw_spec *s, bw_cosim *c, const char *dir, int progress,
                               int profile, volatile sig_atomic_t *stop, bw_traj *traj,
                               bw_run_summary *sum, bw_cosim_profile *prof, char *err,
                               size_t errlen) {
  memset(traj, 0, sizeof *traj);
  memset(sum, 0, sizeof *sum);
  if (!c) return bw_errorf(BW_EINPUT, err, errlen, "cosim run: no co-simulation");
  bw_status st;
  if ((st = clean_snapshots(dir, err, errlen)) != BW_OK) {
    bw_cosim_free(c);
    return st;
  }
  if ((st = write_obstacles(dir, bw_robot_engine(bw_cosim_robot(c)), err, errlen)) != BW_OK) {
    bw_cosim_free(c);
    return st;
  }
  run_ctx x;
  memset(&x, 0, sizeof x);
  x.dir = dir;
  bw_progress_begin(&x.prog, s->sim.duration_s, "s", progress);
  bw_cosim_hooks h;
  memset(&h, 0, sizeof h);
  h.user = &x;
  h.progress = on_progress;
  h.snapshot_every = bw_spec_snapshot_stride(s);
  h.snapshot = on_snapshot;
  h.stop = stop;
  bw_status run = bw_cosim_run(c, traj, sum, &h, err, errlen);
  bw_progress_end(&x.prog);
  if (run != BW_OK && x.err[0]) bw_errorf(run, err, errlen, "%s", x.err); /* a hook's reason */
  /* what the run produced so far stays valid: the snapshots queued, the map,
   * the path and the collection */
  char path[1200], msg[1024];
  st = bw_vtp_writer_close(x.vtp, msg, sizeof msg);
  if (st == BW_OK && (run == BW_OK || run == BW_EDIVERGED || run == BW_EINTERRUPTED)) {
    bw_path_join(path, sizeof path, dir, "disturbed.bt");
    st = bw_disturbed_write(bw_cosim_disturbed(c), path, msg, sizeof msg);
    if (st == BW_OK && traj->n > 0) {
      bw_path_join(path, sizeof path, dir, "path.vtp");
      st = bw_vtp_write_path(path, traj->pos, traj->t, traj->n, msg, sizeof msg);
    }
    if (st == BW_OK && x.nsnap > 0) {
      const char **files = malloc(sizeof *files * (size_t)x.nsnap);
      for (int i = 0; files && i < x.nsnap; ++i) files[i] = x.snap_file[i];
      bw_path_join(path, sizeof path, dir, "robot.pvd");
      st = files ? bw_pvd_write(path, x.snap_t, files, x.nsnap, msg, sizeof msg) : BW_ENOMEM;
      free(files);
    }
  }
  if (prof) bw_cosim_get_profile(c, prof);
  if (profile) {
    bw_cosim_profile p;
    bw_cosim_get_profile(c, &p);
    double n = p.steps > 0 ? (double)p.steps : 1.0;
    fprintf(stderr,
            "profile: %ld steps, %.3g s: per step medium %.3g us, engine %.3g us, after the step "
            "%.3g us, disturbed map %.3g us, output %.3g us (%d facets); %ld medium refreshes "
            "(%ld for the tip's roll), %ld steering-balance solves with %ld evaluations (%ld "
            "converged below 1 mN, %ld above 10 mN, %ld redone from the cold starts)\n",
            p.steps, p.total_s, 1e6 * p.medium_s / n, 1e6 * p.engine_s / n, 1e6 * p.post_s / n,
            1e6 * p.disturbed_s / n, 1e6 * p.output_s / n, bw_cosim_facet_count(c), p.refreshes,
            p.roll_refreshes, p.balance_solves, p.balance_evals, p.balance_converged,
            p.balance_above_floor, p.balance_restarts);
  }
  free(x.snap_t);
  free(x.snap_file);
  bw_cosim_free(c);
  if (run != BW_OK) return run;
  if (st != BW_OK) return bw_errorf(st, err, errlen, "%s", msg);
  return BW_OK;
}
