/* app/dem/dem_parse.c — reading what LIGGGHTS wrote: the force series
 * (fix ave/time), the settled bed (write_dump custom) and the log; the bed's
 * measured surface and density; window statistics; burrow's laws on the same
 * path. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

void bw_dem_series_free(bw_dem_series *s) {
  free(s->t_s), free(s->travel_m), free(s->f), free(s->m);
  memset(s, 0, sizeof *s);
}

bw_status bw_dem_read_forces(const char *path, double dt_s, double speed_m_s, bw_dem_series *out,
                             char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  FILE *fp = fopen(path, "r");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "%s: %s", path, strerror(errno));
  char line[2048];
  int cap = 0, lineno = 0;
  bw_status st = BW_OK;
  while (fgets(line, sizeof line, fp)) {
    ++lineno;
    char *p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p == '#' || *p == '\n' || *p == '\0') continue;
    double v[10];
    int k = 0;
    for (; k < 10; ++k) {
      char *end;
      v[k] = strtod(p, &end);
      if (end == p || !isfinite(v[k])) break;
      p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
    if (k != 10 || *p) {
      st = bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: expected a time step and 9 finite numbers (fix ave/time of "
                     "mesh/surface/stress: force, torque, reference point)",
                     path, lineno);
      break;
    }
    if (out->n == cap) {
      cap = cap ? 2 * cap : 256;
      double *t = realloc(out->t_s, sizeof(double) * (size_t)cap), *d;
      if (t) out->t_s = t;
      d = realloc(out->travel_m, sizeof(double) * (size_t)cap);
      if (d) out->travel_m = d;
      double *f = realloc(out->f, sizeof(double) * 3 * (size_t)cap);
      if (f) out->f = f;
      double *m = realloc(out->m, sizeof(double) * 3 * (size_t)cap);
      if (m) out->m = m;
      if (!t || !d || !f || !m) {
        st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory reading %s", path);
        break;
      }
    }
    int i = out->n++;
    out->t_s[i] = v[0] * dt_s;
    out->travel_m[i] = v[0] * dt_s * speed_m_s;
    memcpy(out->f + 3 * i, v + 1, sizeof(double) * 3);
    memcpy(out->m + 3 * i, v + 4, sizeof(double) * 3);
  }
  fclose(fp);
  if (st == BW_OK && out->n == 0)
    st = bw_errorf(BW_EINPUT, err, errlen, "%s: no samples (did the drag run?)", path);
  if (st != BW_OK) bw_dem_series_free(out);
  return st;
}

bw_status bw_dem_series_reaches(const bw_dem_series *s, double travel_m, const char *path,
                                char *err, size_t errlen) {
  const double end = s->n > 0 ? s->travel_m[s->n - 1] : 0.0;
  if (end >= travel_m - 1e-9) return BW_OK;
  return bw_errorf(BW_EINPUT, err, errlen, "%s: the drag ends at %.4g m of the %.4g m of dem.travel_m",
                   path, end, travel_m);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

bw_status bw_dem_read_bed(const char *path, const bw_dem_def *def, const bw_dem_plan *p, bw_dem_bed *bed,
                          char *err, size_t errlen) {
  FILE *fp = fopen(path, "r");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "%s: %s", path, strerror(errno));
  char line[1024];
  int lineno = 0;
  long natoms = -1;
  /* the header: ITEM lines up to "ITEM: ATOMS id radius x y z" */
  while (fgets(line, sizeof line, fp)) {
    ++lineno;
    if (strncmp(line, "ITEM: NUMBER OF ATOMS", 21) == 0) {
      if (!fgets(line, sizeof line, fp) || sscanf(line, "%ld", &natoms) != 1 || natoms < 0) {
        fclose(fp);
        return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: expected the number of atoms", path, lineno + 1);
      }
      ++lineno;
    } else if (strncmp(line, "ITEM: ATOMS", 11) == 0) {
      if (!strstr(line, "id radius x y z")) {
        fclose(fp);
        return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: expected columns id radius x y z", path, lineno);
      }
      break;
    }
  }
  if (natoms < 0) {
    fclose(fp);
    return bw_errorf(BW_EINPUT, err, errlen, "%s: not a LIGGGHTS dump (no ITEM: NUMBER OF ATOMS)", path);
  }
  double *b = malloc(sizeof(double) * 4 * (size_t)(natoms > 0 ? natoms : 1));
  if (!b) {
    fclose(fp);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory reading %s", path);
  }
  for (long i = 0; i < natoms; ++i) {
    long id;
    ++lineno;
    if (!fgets(line, sizeof line, fp) ||
        sscanf(line, "%ld %lf %lf %lf %lf", &id, b + 4 * i + 3, b + 4 * i, b + 4 * i + 1, b + 4 * i + 2) != 5 ||
        !(b[4 * i + 3] > 0) || !isfinite(b[4 * i]) || !isfinite(b[4 * i + 1]) || !isfinite(b[4 * i + 2])) {
      free(b), fclose(fp);
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: expected id radius x y z (atom %ld of %ld)", path,
                       lineno, i + 1, natoms);
    }
  }
  fclose(fp);
  memset(bed->nclass, 0, sizeof bed->nclass);
  bed->nbeads = natoms;
  bed->bead_volume_m3 = 0;
  for (long i = 0; i < natoms; ++i) {
    double r = b[4 * i + 3];
    bed->bead_volume_m3 += 4.0 / 3.0 * BW_PI * r * r * r;
    for (int k = 0; k < 3; ++k)
      if (fabs(r - def->radius_m[k]) < 1e-6) {
        ++bed->nclass[k];
        break;
      }
  }
  /* the top: the highest bead top per cell of 2 rmax, cells 2 rmax clear of
   * the walls; the median over cells */
  const double rm = p->rmax_m, cell = 2 * rm;
  double x0 = p->lo_m[0] + 2 * rm, y0 = p->lo_m[1] + 2 * rm;
  int nx = (int)floor((p->hi_m[0] - 2 * rm - x0) / cell), ny = (int)floor((p->hi_m[1] - 2 * rm - y0) / cell);
  if (nx < 1) nx = 1;
  if (ny < 1) ny = 1;
  double *top = malloc(sizeof(double) * (size_t)nx * (size_t)ny);
  if (!top) {
    free(b);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  }
  for (int i = 0; i < nx * ny; ++i) top[i] = -INFINITY;
  for (long i = 0; i < natoms; ++i) {
    int cx = (int)floor((b[4 * i] - x0) / cell), cy = (int)floor((b[4 * i + 1] - y0) / cell);
    if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) continue;
    double t = b[4 * i + 2] + b[4 * i + 3];
    if (t > top[cy * nx + cx]) top[cy * nx + cx] = t;
  }
  int nc = 0;
  for (int i = 0; i < nx * ny; ++i)
    if (isfinite(top[i])) top[nc++] = top[i];
  qsort(top, (size_t)nc, sizeof(double), cmp_double);
  bed->top_z_m = nc ? (nc % 2 ? top[nc / 2] : 0.5 * (top[nc / 2 - 1] + top[nc / 2])) : NAN;
  free(top);
  /* the packing: bead volume by centre in a probe M clear of walls, floor and
   * top, less a zone M around the body's travel; M = 4 rmax, or less (down to
   * one rmax) in a bed too small to hold 50 beads in that probe */
  double lo[3], hi[3], vol = 1, ex = 1, vb = 0;
  long nb = 0;
  for (int mult = 4; mult >= 1; --mult) {
    const double m4 = mult * rm;
    double zlo[3], zhi[3];
    lo[0] = p->lo_m[0] + m4, lo[1] = p->lo_m[1] + m4, lo[2] = p->lo_m[2] + m4;
    hi[0] = p->hi_m[0] - m4, hi[1] = p->hi_m[1] - m4, hi[2] = bed->top_z_m - m4;
    vol = 1, ex = 1, vb = 0, nb = 0;
    for (int k = 0; k < 3; ++k) {
      zlo[k] = fmax(p->body_lo_m[k] - m4, lo[k]);
      zhi[k] = fmin(p->body_hi_m[k] + m4, hi[k]);
      vol *= fmax(hi[k] - lo[k], 0);
      ex *= fmax(zhi[k] - zlo[k], 0);
    }
    for (long i = 0; i < natoms; ++i) {
      const double *q = b + 4 * i;
      int in = 1, inz = 1;
      for (int k = 0; k < 3; ++k) {
        in &= q[k] >= lo[k] && q[k] < hi[k];
        inz &= q[k] >= zlo[k] && q[k] < zhi[k];
      }
      if (in && !inz) {
        vb += 4.0 / 3.0 * BW_PI * q[3] * q[3] * q[3];
        ++nb;
      }
    }
    bed->probe_margin_m = m4;
    if (nb >= 50) break;
  }
  free(b);
  memcpy(bed->probe_lo_m, lo, sizeof lo);
  memcpy(bed->probe_hi_m, hi, sizeof hi);
  bed->probe_beads = nb;
  if (!(vol - ex > 0) || nb < 20)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: the bed is too small to measure its packing (%ld beads in the probe away from "
                     "walls, floor, surface and body)",
                     path, nb);
  bed->packing = vb / (vol - ex);
  bed->bulk_density_kg_m3 = bed->packing * def->bead_density_kg_m3;
  double A = (p->hi_m[0] - p->lo_m[0]) * (p->hi_m[1] - p->lo_m[1]);
  bed->surface_z_m = p->lo_m[2] + (bed->bead_volume_m3 / bed->packing + p->body_volume_m3) / A;
  return BW_OK;
}

bw_status bw_dem_read_log(const char *path, bw_dem_bed *bed, bw_dem_cost *cost, char *err,
                          size_t errlen) {
  FILE *fp = fopen(path, "r");
  if (!fp) return bw_errorf(BW_EIO, err, errlen, "%s: %s", path, strerror(errno));
  char line[4096];
  long inserted = 0, deleted = 0;
  double loop = 0, psteps = 0;
  int procs = 1, loops = 0;
  while (fgets(line, sizeof line, fp)) {
    long n, m;
    double t;
    int np;
    char *q;
    if (sscanf(line, "Deleted %ld atoms, new total = %ld", &n, &m) == 2) deleted += n;
    if ((q = strstr(line, "inserted ")) && strstr(line, "particle templates") && !strstr(line, "so far") &&
        sscanf(q, "inserted %ld particle templates", &n) == 1)
      inserted += n;
    if (sscanf(line, "Loop time of %lf on %d procs for %ld steps with %ld atoms", &t, &np, &n, &m) == 4) {
      loop += t;
      psteps += (double)n * (double)m;
      procs = np;
      ++loops;
    }
  }
  fclose(fp);
  if (loops == 0) return bw_errorf(BW_EINPUT, err, errlen, "%s: no \"Loop time\" line: the run did not finish", path);
  bed->deleted = deleted;
  bed->lost = inserted > 0 ? inserted - deleted - bed->nbeads : 0;
  cost->wall_s = loop;
  cost->particle_steps = psteps;
  cost->s_per_particle_step = psteps > 0 ? loop / psteps : 0;
  cost->ranks = procs;
  return BW_OK;
}

void bw_dem_window_stats(const bw_dem_series *s, const double *a, int k, double from_m, double to_m,
                         double *mean, double *sd, int *count) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < s->n; ++i)
    if (s->travel_m[i] >= from_m - 1e-12 && s->travel_m[i] <= to_m + 1e-12) sum += a[3 * i + k], ++n;
  double mu = n ? sum / n : NAN;
  for (int i = 0; i < s->n; ++i)
    if (s->travel_m[i] >= from_m - 1e-12 && s->travel_m[i] <= to_m + 1e-12)
      sum2 += (a[3 * i + k] - mu) * (a[3 * i + k] - mu);
  *mean = mu;
  *sd = n > 1 ? sqrt(sum2 / (n - 1)) : 0;
  *count = n;
}

bw_status bw_dem_law_series(const bw_medium *med, const bw_mesh *mesh, const bw_dem_case *c,
                            const bw_dem_series *s, double *f, double *m, char *err, size_t errlen) {
  bw_medium_work work;
  bw_status st = bw_medium_work_init(&work, mesh, err, errlen);
  if (st != BW_OK) return st;
  bw_twist tw;
  memcpy(tw.v_m_s, c->v_m_s, sizeof tw.v_m_s);
  memcpy(tw.w_rad_s, c->w_rad_s, sizeof tw.w_rad_s);
  for (int i = 0; i < s->n && st == BW_OK; ++i) {
    /* the middle of the sample's averaging interval */
    double dt = i > 0 ? s->t_s[i] - s->t_s[i - 1] : s->t_s[0];
    bw_pose q;
    bw_dem_pose_at(c, s->t_s[i] - 0.5 * dt, &q);
    bw_medium_result r;
    st = bw_medium_eval(med, mesh, &work, &q, &tw, q.pos_m, NULL, 0, NULL, &r, err, errlen);
    memcpy(f + 3 * i, r.force_n, sizeof r.force_n);
    memcpy(m + 3 * i, r.moment_nm, sizeof r.moment_nm);
  }
  bw_medium_work_free(&work);
  return st;
}
