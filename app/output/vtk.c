/* app/output/vtk.c — VTK XML PolyData (binary appended) and PVD collections,
 * and the snapshot writer's thread */
#define _POSIX_C_SOURCE 200809L
#include "vtk.h"

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- file images ---------------------------------------------------------- */

/* the arrays of a surface file, in the order they are appended */
enum { A_POINTS, A_TRACTION, A_STRESS, A_PART, A_CONN, A_OFFSETS, A_COUNT };

/* one surface file's bytes: header text, then per array a UInt64 byte count
 * and the values; the variable arrays (points, traction, stress) are filled
 * per snapshot, the rest once */
typedef struct {
  char *buf;
  size_t len;
  size_t at[A_COUNT]; /* byte offset of each array's values in buf */
} vtp_image;

static const char *host_order(void) {
  const uint16_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b ? "LittleEndian" : "BigEndian";
}

/* the array's element bytes and count for nv points and nt triangles */
static size_t array_bytes(int a, size_t nv, size_t nt) {
  switch (a) {
  case A_POINTS: return 3 * nv * sizeof(double);
  case A_TRACTION: return 3 * nt * sizeof(double);
  case A_STRESS: return nt * sizeof(double);
  case A_PART: return nt * sizeof(int32_t);
  case A_CONN: return 3 * nt * sizeof(int32_t);
  default: return nt * sizeof(int32_t);
  }
}

/* lay out the file of these meshes and fill what does not change: header,
 * part ids, connectivity, offsets */
static bw_status image_init(vtp_image *im, const bw_mesh *const *meshes, int n, char *err,
                            size_t errlen) {
  memset(im, 0, sizeof *im);
  size_t nv = 0, nt = 0;
  for (int i = 0; i < n; ++i) {
    nv += (size_t)meshes[i]->nvert;
    nt += (size_t)meshes[i]->nfacet;
  }
  if (nv > INT32_MAX || 3 * nt > INT32_MAX)
    return bw_errorf(BW_EINPUT, err, errlen, "vtp: %zu points, %zu triangles: too many", nv, nt);
  size_t off[A_COUNT], o = 0;
  for (int a = 0; a < A_COUNT; ++a) {
    off[a] = o;
    o += sizeof(uint64_t) + array_bytes(a, nv, nt);
  }
  const size_t data = o;
  char head[2048];
  int hl = snprintf(
      head, sizeof head,
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n"
      "<PolyData>\n"
      "<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"%zu\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
      "offset=\"%zu\"/></Points>\n"
      "<CellData Vectors=\"traction_pa\" Scalars=\"normal_stress_pa\">\n"
      "<DataArray type=\"Float64\" Name=\"traction_pa\" NumberOfComponents=\"3\" "
      "format=\"appended\" offset=\"%zu\"/>\n"
      "<DataArray type=\"Float64\" Name=\"normal_stress_pa\" format=\"appended\" "
      "offset=\"%zu\"/>\n"
      "<DataArray type=\"Int32\" Name=\"part\" format=\"appended\" offset=\"%zu\"/>\n"
      "</CellData>\n"
      "<Polys>\n"
      "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"%zu\"/>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"%zu\"/>\n"
      "</Polys>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n",
      host_order(), nv, nt, off[A_POINTS], off[A_TRACTION], off[A_STRESS], off[A_PART],
      off[A_CONN], off[A_OFFSETS]);
  /* spaces before the `_` so that the data start 8-byte aligned (the doubles
   * are filled in place) */
  while ((hl + 1) % 8) head[hl++] = ' ';
  head[hl++] = '_';
  static const char tail[] = "\n</AppendedData>\n</VTKFile>\n";
  im->len = (size_t)hl + data + sizeof tail - 1;
  im->buf = malloc(im->len);
  if (!im->buf) return bw_errorf(BW_ENOMEM, err, errlen, "vtp: out of memory (%zu bytes)", im->len);
  memcpy(im->buf, head, (size_t)hl);
  for (int a = 0; a < A_COUNT; ++a) {
    uint64_t nb = array_bytes(a, nv, nt);
    memcpy(im->buf + hl + off[a], &nb, sizeof nb);
    im->at[a] = (size_t)hl + off[a] + sizeof nb;
    memset(im->buf + im->at[a], 0, (size_t)nb);
  }
  memcpy(im->buf + hl + data, tail, sizeof tail - 1);
  /* topology and part ids */
  int32_t *part = (int32_t *)(void *)(im->buf + im->at[A_PART]);
  int32_t *conn = (int32_t *)(void *)(im->buf + im->at[A_CONN]);
  int32_t *offs = (int32_t *)(void *)(im->buf + im->at[A_OFFSETS]);
  int32_t base = 0, t = 0;
  for (int i = 0; i < n; ++i) {
    const bw_mesh *m = meshes[i];
    for (int f = 0; f < m->nfacet; ++f, ++t) {
      part[t] = i;
      for (int k = 0; k < 3; ++k) conn[3 * t + k] = base + m->tri[3 * f + k];
      offs[t] = 3 * (t + 1);
    }
    base += m->nvert;
  }
  return BW_OK;
}

/* the values of one snapshot: world points, traction (force per area) and
 * normal stress (compression positive: the force pushes against the outward
 * normal) per facet */
static void image_fill(vtp_image *im, const bw_vtp_piece *pieces, int n) {
  double *pts = (double *)(void *)(im->buf + im->at[A_POINTS]);
  double *tr = (double *)(void *)(im->buf + im->at[A_TRACTION]);
  double *sn = (double *)(void *)(im->buf + im->at[A_STRESS]);
  size_t v = 0, t = 0;
  for (int i = 0; i < n; ++i) {
    const bw_mesh *m = pieces[i].mesh;
    const double *R = pieces[i].pose.rot, *P = pieces[i].pose.pos_m;
    for (int k = 0; k < m->nvert; ++k, ++v) {
      const double *b = m->vert + 3 * k;
      for (int r = 0; r < 3; ++r)
        pts[3 * v + r] = P[r] + R[3 * r] * b[0] + R[3 * r + 1] * b[1] + R[3 * r + 2] * b[2];
    }
    const double *F = pieces[i].facet_force_n;
    for (int f = 0; f < m->nfacet; ++f, ++t) {
      if (!F) {
        tr[3 * t] = tr[3 * t + 1] = tr[3 * t + 2] = sn[t] = 0.0;
        continue;
      }
      const double *ff = F + 3 * f, a = m->area[f];
      const double nw[3] = {R[0] * m->nx[f] + R[1] * m->ny[f] + R[2] * m->nz[f],
                            R[3] * m->nx[f] + R[4] * m->ny[f] + R[5] * m->nz[f],
                            R[6] * m->nx[f] + R[7] * m->ny[f] + R[8] * m->nz[f]};
      for (int r = 0; r < 3; ++r) tr[3 * t + r] = ff[r] / a;
      sn[t] = -(ff[0] * nw[0] + ff[1] * nw[1] + ff[2] * nw[2]) / a;
    }
  }
}

bw_status bw_vtp_write(const char *path, const bw_vtp_piece *pieces, int npieces, char *err,
                       size_t errlen) {
  const bw_mesh *meshes[64] = {0};
  const bw_mesh **ms = npieces <= 64 ? meshes : malloc(sizeof *ms * (size_t)npieces);
  if (!ms) return bw_errorf(BW_ENOMEM, err, errlen, "vtp: out of memory");
  for (int i = 0; i < npieces; ++i) ms[i] = pieces[i].mesh;
  vtp_image im;
  bw_status st = image_init(&im, ms, npieces, err, errlen);
  if (ms != meshes) free(ms);
  if (st != BW_OK) return st;
  image_fill(&im, pieces, npieces);
  st = bw_write_file(path, im.buf, im.len, err, errlen);
  free(im.buf);
  return st;
}

bw_status bw_vtp_write_path(const char *path, const double *pos_m, const double *times_s, int n,
                            char *err, size_t errlen) {
  const size_t np = n > 0 ? (size_t)n : 0, nl = np > 1 ? 1 : 0;
  const size_t nb[4] = {3 * np * sizeof(double), np * sizeof(double),
                        (nl ? np : 0) * sizeof(int32_t), nl * sizeof(int32_t)};
  size_t off[4], o = 0;
  for (int a = 0; a < 4; ++a) {
    off[a] = o;
    o += sizeof(uint64_t) + nb[a];
  }
  char head[1536];
  int hl = snprintf(
      head, sizeof head,
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n"
      "<PolyData>\n"
      "<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"%zu\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" "
      "offset=\"%zu\"/></Points>\n"
      "<PointData Scalars=\"t_s\">\n"
      "<DataArray type=\"Float64\" Name=\"t_s\" format=\"appended\" offset=\"%zu\"/>\n"
      "</PointData>\n"
      "<Lines>\n"
      "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"%zu\"/>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"%zu\"/>\n"
      "</Lines>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_",
      host_order(), np, nl, off[0], off[1], off[2], off[3]);
  static const char tail[] = "\n</AppendedData>\n</VTKFile>\n";
  size_t len = (size_t)hl + o + sizeof tail - 1;
  char *buf = malloc(len);
  if (!buf) return bw_errorf(BW_ENOMEM, err, errlen, "%s: out of memory", path);
  memcpy(buf, head, (size_t)hl);
  char *p = buf + hl;
  for (int a = 0; a < 4; ++a) {
    uint64_t b = nb[a];
    memcpy(p, &b, sizeof b);
    p += sizeof b;
    if (a == 0 && np) memcpy(p, pos_m, nb[0]);
    if (a == 1 && np) memcpy(p, times_s, nb[1]);
    if (a == 2)
      for (size_t k = 0; k < (nl ? np : 0); ++k) {
        int32_t v = (int32_t)k;
        memcpy(p + k * sizeof v, &v, sizeof v);
      }
    if (a == 3 && nl) {
      int32_t v = (int32_t)np;
      memcpy(p, &v, sizeof v);
    }
    p += nb[a];
  }
  memcpy(p, tail, sizeof tail - 1);
  bw_status st = bw_write_file(path, buf, len, err, errlen);
  free(buf);
  return st;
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

/* ---- the snapshot writer ---------------------------------------------------- */

enum { SLOT_FREE, SLOT_QUEUED, SLOT_WRITING };

/* file images: one being written, the others filled meanwhile. Two are made
 * at the start and more (up to VTP_SLOTS) only while every one is still
 * queued: a slow disk or a busy machine can hold the thread up for several
 * snapshots, and the loop should not wait for it */
#define VTP_SLOTS 32
#define VTP_BATCH 4 /* snapshots queued per wake-up of the thread */

struct bw_vtp_writer {
  int npieces;
  const bw_mesh **meshes;
  int nslot; /* images made */
  vtp_image img[VTP_SLOTS];
  char path[VTP_SLOTS][1100];
  int state[VTP_SLOTS];
  long seq[VTP_SLOTS]; /* queue order */
  long next_seq; /* of the next put */
  int quit;
  bw_status status; /* the first write error */
  char msg[1024];
  pthread_t thread;
  pthread_mutex_t mu;
  pthread_cond_t cv; /* any change of state */
};

static void *writer_main(void *arg) {
  bw_vtp_writer *w = arg;
  pthread_mutex_lock(&w->mu);
  for (;;) {
    int s = -1;
    for (int i = 0; i < w->nslot; ++i)
      if (w->state[i] == SLOT_QUEUED && (s < 0 || w->seq[i] < w->seq[s])) s = i;
    if (s < 0) {
      if (w->quit) break;
      pthread_cond_wait(&w->cv, &w->mu);
      continue;
    }
    w->state[s] = SLOT_WRITING;
    pthread_mutex_unlock(&w->mu);
    char msg[1024];
    bw_status st = bw_write_file(w->path[s], w->img[s].buf, w->img[s].len, msg, sizeof msg);
    pthread_mutex_lock(&w->mu);
    if (st != BW_OK && w->status == BW_OK) {
      w->status = st;
      snprintf(w->msg, sizeof w->msg, "%s", msg);
    }
    w->state[s] = SLOT_FREE;
    pthread_cond_broadcast(&w->cv);
  }
  pthread_mutex_unlock(&w->mu);
  return NULL;
}

static void writer_free(bw_vtp_writer *w) {
  for (int i = 0; i < VTP_SLOTS; ++i) free(w->img[i].buf);
  free(w->meshes);
  free(w);
}

bw_status bw_vtp_writer_open(bw_vtp_writer **out, const bw_mesh *const *meshes, int npieces,
                             char *err, size_t errlen) {
  *out = NULL;
  bw_vtp_writer *w = calloc(1, sizeof *w);
  if (w) w->meshes = malloc(sizeof *w->meshes * (size_t)(npieces > 0 ? npieces : 1));
  if (!w || !w->meshes) {
    if (w) free(w);
    return bw_errorf(BW_ENOMEM, err, errlen, "vtp writer: out of memory");
  }
  w->npieces = npieces;
  for (int i = 0; i < npieces; ++i) w->meshes[i] = meshes[i];
  bw_status st = BW_OK;
  for (int i = 0; i < 2 && st == BW_OK; ++i) st = image_init(&w->img[i], meshes, npieces, err, errlen);
  w->nslot = 2;
  if (st != BW_OK) {
    writer_free(w);
    return st;
  }
  pthread_mutex_init(&w->mu, NULL);
  pthread_cond_init(&w->cv, NULL);
  if (pthread_create(&w->thread, NULL, writer_main, w) != 0) {
    pthread_mutex_destroy(&w->mu);
    pthread_cond_destroy(&w->cv);
    writer_free(w);
    return bw_errorf(BW_EIO, err, errlen, "vtp writer: cannot start its thread");
  }
  *out = w;
  return BW_OK;
}

bw_status bw_vtp_writer_put(bw_vtp_writer *w, const char *path, const bw_vtp_piece *pieces,
                            char *err, size_t errlen) {
  if (!w || !path || !pieces) return bw_errorf(BW_EINPUT, err, errlen, "vtp writer: NULL argument");
  for (int i = 0; i < w->npieces; ++i)
    if (pieces[i].mesh != w->meshes[i])
      return bw_errorf(BW_EINPUT, err, errlen, "vtp writer: piece %d is not the mesh it was opened for", i);
  if (strlen(path) >= sizeof w->path[0])
    return bw_errorf(BW_EIO, err, errlen, "%s: path too long", path);
  pthread_mutex_lock(&w->mu);
  int s = -1;
  for (;;) {
    for (int i = 0; i < w->nslot && s < 0; ++i)
      if (w->state[i] == SLOT_FREE) s = i;
    if (s >= 0 || w->status != BW_OK) break;
    if (w->nslot < VTP_SLOTS) {
      /* all queued: one more image (made outside the lock; only this
       * thread adds images, and the writer reads slots < nslot) */
      const int k = w->nslot;
      pthread_mutex_unlock(&w->mu);
      bw_status sti = image_init(&w->img[k], w->meshes, w->npieces, err, errlen);
      pthread_mutex_lock(&w->mu);
      if (sti != BW_OK) break; /* out of memory: wait for a free one */
      w->state[k] = SLOT_FREE;
      w->nslot = k + 1;
      continue;
    }
    pthread_cond_broadcast(&w->cv); /* the thread must run: wake it */
    pthread_cond_wait(&w->cv, &w->mu);
  }
  while (s < 0 && w->status == BW_OK) {
    for (int i = 0; i < w->nslot && s < 0; ++i)
      if (w->state[i] == SLOT_FREE) s = i;
    if (s < 0) {
      pthread_cond_broadcast(&w->cv);
      pthread_cond_wait(&w->cv, &w->mu);
    }
  }
  bw_status st = w->status;
  if (st != BW_OK) {
    bw_errorf(st, err, errlen, "%s", w->msg);
    pthread_mutex_unlock(&w->mu);
    return st;
  }
  pthread_mutex_unlock(&w->mu);
  /* the slot is free: only this thread touches it until it is queued */
  image_fill(&w->img[s], pieces, w->npieces);
  snprintf(w->path[s], sizeof w->path[s], "%s", path);
  pthread_mutex_lock(&w->mu);
  w->state[s] = SLOT_QUEUED;
  w->seq[s] = w->next_seq++;
  /* the thread is woken for the first snapshot and then every VTP_BATCH:
   * each wake-up can cost the loop its core on a busy machine */
  if (w->seq[s] % VTP_BATCH == 0) pthread_cond_broadcast(&w->cv);
  pthread_mutex_unlock(&w->mu);
  return BW_OK;
}

bw_status bw_vtp_writer_close(bw_vtp_writer *w, char *err, size_t errlen) {
  if (!w) return BW_OK;
  pthread_mutex_lock(&w->mu);
  w->quit = 1;
  pthread_cond_broadcast(&w->cv);
  pthread_mutex_unlock(&w->mu);
  pthread_join(w->thread, NULL);
  bw_status st = w->status;
  if (st != BW_OK) bw_errorf(st, err, errlen, "%s", w->msg);
  pthread_mutex_destroy(&w->mu);
  pthread_cond_destroy(&w->cv);
  writer_free(w);
  return st;
}
