/* app/sweep/sweep.c — sweep files, the point executor, resumable records, CSV, plots */
#define _POSIX_C_SOURCE 200809L
#include "sweep.h"

#include <ctype.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"
#include "sweep_internal.h"

/* ---- the sweep file ---- */

typedef struct {
  bw_sweep *sw;
  char model[64];
  int model_line;
  char metrics[BW_STR_MAX];
  int metrics_line;
  char axis_text[BW_SWEEP_MAX_AXES][256];
  int axis_line[BW_SWEEP_MAX_AXES];
  int base_line;
} sweep_keys;

static bw_status on_sweep_key(void *user, const char *name, const char *value, const char *file,
                              int line, char *err, size_t errlen) {
  sweep_keys *K = user;
  /* each key once: a second one would silently win (its continuation lines
   * come with the first line's number) */
  int first = strcmp(name, "model") == 0     ? K->model_line
              : strcmp(name, "base") == 0    ? K->base_line
              : strcmp(name, "metrics") == 0 ? K->metrics_line
                                             : 0;
  if (first && first != line)
    return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.%s: duplicated key (first at line %d)",
                     file, line, name, first);
  if (strcmp(name, "model") == 0) {
    snprintf(K->model, sizeof K->model, "%s", value);
    K->model_line = line;
  } else if (strcmp(name, "base") == 0) {
    snprintf(K->sw->base, sizeof K->sw->base, "%s", value);
    K->base_line = line;
  } else if (strcmp(name, "metrics") == 0) {
    snprintf(K->metrics, sizeof K->metrics, "%s", value);
    K->metrics_line = line;
  } else if (strncmp(name, "axis.", 5) == 0) {
    char *end;
    long a = strtol(name + 5, &end, 10);
    if (*end || a < 1 || a > BW_SWEEP_MAX_AXES)
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.%s: expected axis.1 to axis.%d", file,
                       line, name, BW_SWEEP_MAX_AXES);
    if (K->axis_line[a - 1] && K->axis_line[a - 1] != line) /* same line: a continuation */
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.%s: duplicated axis (first at line %d)",
                       file, line, name, K->axis_line[a - 1]);
    snprintf(K->axis_text[a - 1], sizeof K->axis_text[0], "%s", value);
    K->axis_line[a - 1] = line;
  } else {
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.%s = %s: unknown key (expected model, base, metrics or axis.N)",
                     file, line, name, value);
  }
  return BW_OK;
}

static bw_status ignore_key(void *user, const char *name, const char *value, const char *file,
                            int line, char *err, size_t errlen) {
  (void)user, (void)name, (void)value, (void)file, (void)line, (void)err, (void)errlen;
  return BW_OK;
}

/* "section.key: start:stop:count[:log]" */
static bw_status parse_axis(const char *file, int line, int a, const char *text, bw_sweep_axis *ax,
                            char *err, size_t errlen) {
  char buf[256], *parts[6];
  int np = 0;
  snprintf(buf, sizeof buf, "%s", text);
  for (char *p = buf; np < 6;) {
    parts[np++] = p;
    char *c = strchr(p, ':');
    if (!c) break;
    *c = '\0';
    p = c + 1;
  }
  for (int i = 0; i < np; ++i) {
    while (isspace((unsigned char)*parts[i])) ++parts[i];
    size_t l = strlen(parts[i]);
    while (l && isspace((unsigned char)parts[i][l - 1])) parts[i][--l] = '\0';
  }
  if (np < 4 || np > 5 || (np == 5 && strcmp(parts[4], "log") != 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.axis.%d = %s: expected section.key: start:stop:count[:log]", file,
                     line, a, text);
  char *dot = strchr(parts[0], '.');
  int key = -1;
  if (dot) {
    *dot = '\0';
    key = bw_key_find(parts[0], dot + 1);
  }
  if (key < 0)
    return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d = %s: unknown key%s%s%s", file,
                     line, a, text, dot ? " (did you mean " : "",
                     dot ? bw_key_suggest(parts[0], dot + 1) : "", dot ? "?)" : "");
  const bw_key *k = &bw_keys(&(int){0})[key];
  if (k->type != BW_KEY_REAL && k->type != BW_KEY_INT)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.axis.%d = %s: %s.%s is not numeric: only real and integer keys "
                     "can be swept",
                     file, line, a, text, k->section, k->name);
  char *e1, *e2, *e3;
  double start = strtod(parts[1], &e1), stop = strtod(parts[2], &e2);
  long count = strtol(parts[3], &e3, 10);
  if (*e1 || *e2 || *e3 || !*parts[1] || !*parts[2] || !*parts[3] || !isfinite(start) ||
      !isfinite(stop))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.axis.%d = %s: start and stop must be numbers, count an integer",
                     file, line, a, text);
  if (count < 1)
    return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d = %s: count must be >= 1",
                     file, line, a, text);
  if (count > 1000000)
    return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d = %s: count must be <= 1000000",
                     file, line, a, text);
  if (stop < start || (count > 1 && stop == start))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.axis.%d = %s: reversed or empty range: expected start < stop",
                     file, line, a, text);
  if (np == 5 && !(start > 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s:%d: sweep.axis.%d = %s: log spacing needs start > 0", file, line, a, text);
  ax->key = key;
  ax->start = start;
  ax->stop = stop;
  ax->count = (int)count;
  ax->log = np == 5;
  ax->line = line;
  return BW_OK;
}

static int metric_index(const bw_sweep_model *m, const char *name) {
  for (int i = 0; i < m->nmetric; ++i)
    if (strcmp(m->metric[i], name) == 0) return i;
  return -1;
}

bw_status bw_sweep_load(const char *path, bw_sweep *sw, char *err, size_t errlen) {
  sweep_keys K;
  memset(sw, 0, sizeof *sw);
  memset(&K, 0, sizeof K);
  K.sw = sw;
  snprintf(sw->path, sizeof sw->path, "%s", path);
  /* pass 1: the [sweep] section (other sections are checked against the table) */
  bw_status st = bw_scenario_load_ex(path, &sw->spec, "sweep", on_sweep_key, &K, err, errlen);
  if (st != BW_OK) return st;
  if (!K.model_line)
    return bw_errorf(BW_EINPUT, err, errlen, "%s: [sweep] needs model = <name>", path);
  int nm;
  const bw_sweep_model *models = bw_sweep_models(&nm);
  for (int i = 0; i < nm; ++i)
    if (strcmp(models[i].name, K.model) == 0) sw->model = &models[i];
  if (!sw->model) {
    char names[256] = "";
    for (int i = 0; i < nm; ++i)
      snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? "|" : "", models[i].name);
    return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.model = %s: expected one of %s", path,
                     K.model_line, K.model, names);
  }
  /* pass 2: defaults, the base scenario, then this file's sections */
  bw_spec_default(&sw->spec);
  if (sw->base[0]) {
    char base[1100];
    const char *slash = strrchr(path, '/');
    if (sw->base[0] == '/' || !slash)
      snprintf(base, sizeof base, "%s", sw->base);
    else
      snprintf(base, sizeof base, "%.*s/%s", (int)(slash - path), path, sw->base);
    char msg[1200];
    st = bw_scenario_load(base, &sw->spec, msg, sizeof msg);
    if (st != BW_OK)
      return bw_errorf(st, err, errlen, "%s:%d: sweep.base = %s: %s", path, K.base_line, sw->base, msg);
  }
  st = bw_scenario_load_ex(path, &sw->spec, "sweep", ignore_key, NULL, err, errlen);
  if (st != BW_OK) return st;
  /* axes: contiguous from axis.1 */
  for (int a = 0; a < BW_SWEEP_MAX_AXES; ++a) {
    if (!K.axis_line[a]) {
      for (int b = a + 1; b < BW_SWEEP_MAX_AXES; ++b)
        if (K.axis_line[b])
          return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d: axis.%d is missing",
                           path, K.axis_line[b], b + 1, a + 1);
      break;
    }
    st = parse_axis(path, K.axis_line[a], a + 1, K.axis_text[a], &sw->axis[a], err, errlen);
    if (st != BW_OK) return st;
    for (int b = 0; b < a; ++b)
      if (sw->axis[b].key == sw->axis[a].key)
        return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d: same key as axis.%d", path,
                         K.axis_line[a], a + 1, b + 1);
    sw->naxis = a + 1;
  }
  if (sw->naxis == 0)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: [sweep] needs axis.1 = section.key: start:stop:count", path);
  long np = 1;
  for (int a = 0; a < sw->naxis; ++a) {
    np *= sw->axis[a].count; /* each count <= 1e6: the product stays below 1e13 */
    if (np > 10000000)
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.axis.%d: more than 10000000 points",
                       path, sw->axis[a].line, a + 1);
  }
  sw->npoints = (int)np;
  /* metrics */
  if (!K.metrics_line) {
    sw->nsel = sw->model->nmetric;
    for (int i = 0; i < sw->nsel; ++i) sw->sel[i] = i;
  } else {
    char buf[BW_STR_MAX];
    snprintf(buf, sizeof buf, "%s", K.metrics);
    for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) {
      int mi = metric_index(sw->model, tok);
      if (mi < 0) {
        char names[512] = "";
        for (int i = 0; i < sw->model->nmetric; ++i)
          snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                   sw->model->metric[i]);
        return bw_errorf(BW_EINPUT, err, errlen,
                         "%s:%d: sweep.metrics: %s: unknown metric of model %s (expected %s)", path,
                         K.metrics_line, tok, sw->model->name, names);
      }
      if (sw->nsel < BW_SWEEP_MAX_METRICS) sw->sel[sw->nsel++] = mi;
    }
    if (sw->nsel == 0)
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: sweep.metrics: no metric named", path,
                       K.metrics_line);
  }
  /* every axis value must be a valid value of its key, and every point valid */
  for (int a = 0; a < sw->naxis; ++a) {
    const bw_sweep_axis *ax = &sw->axis[a];
    for (int i = 0; i < ax->count; ++i) {
      bw_spec t = sw->spec;
      char val[64], msg[1024];
      snprintf(val, sizeof val, "%.17g", bw_sweep_axis_value(ax, i));
      if (bw_spec_set_key(&t, ax->key, val, path, ax->line, msg, sizeof msg) != BW_OK)
        return bw_errorf(BW_EINPUT, err, errlen, "%s (sweep.axis.%d, point %d)", msg, a + 1, i);
    }
  }
  for (int p = 0; p < sw->npoints && p < 100000; ++p) {
    bw_spec t;
    st = bw_sweep_point(sw, p, &t, err, errlen);
    if (st != BW_OK) return st;
  }
  return BW_OK;
}

double bw_sweep_axis_value(const bw_sweep_axis *a, int i) {
  if (a->count == 1) return a->start;
  double f = (double)i / (double)(a->count - 1), v;
  if (a->log)
    v = a->start * pow(a->stop / a->start, f);
  else
    v = a->start + (a->stop - a->start) * f;
  if (i == a->count - 1) v = a->stop;
  if (bw_keys(&(int){0})[a->key].type == BW_KEY_INT) v = floor(v + 0.5);
  return v;
}

void bw_sweep_unravel(const bw_sweep *sw, int p, int *idx) {
  for (int a = sw->naxis - 1; a >= 0; --a) {
    idx[a] = p % sw->axis[a].count;
    p /= sw->axis[a].count;
  }
}

bw_status bw_sweep_point(const bw_sweep *sw, int p, bw_spec *out, char *err, size_t errlen) {
  int idx[BW_SWEEP_MAX_AXES];
  *out = sw->spec;
  bw_sweep_unravel(sw, p, idx);
  for (int a = 0; a < sw->naxis; ++a) {
    char val[64];
    snprintf(val, sizeof val, "%.17g", bw_sweep_axis_value(&sw->axis[a], idx[a]));
    bw_status st = bw_spec_set_key(out, sw->axis[a].key, val, sw->path, sw->axis[a].line, err, errlen);
    if (st != BW_OK) return st;
  }
  bw_status st = bw_spec_validate(out, err, errlen);
  if (st != BW_OK) {
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", err);
    return bw_errorf(st, err, errlen, "%s (sweep point %d)", msg, p);
  }
  return BW_OK;
}

int bw_sweep_threads_in_memory(const bw_sweep *sw, int threads, double budget_bytes, int *fit,
                               double *worst_bytes, int *worst_point) {
  double worst = 0.0;
  int wp = 0, none_fits = sw->model->need != NULL && sw->npoints > 0;
  if (sw->model->need) {
    char err[1024];
    for (int p = 0; p < sw->npoints && p < 100000; ++p) {
      bw_spec t;
      if (bw_sweep_point(sw, p, &t, err, sizeof err) != BW_OK) continue; /* load refused it */
      double b = sw->model->need(&t);
      if (!(b <= budget_bytes)) continue; /* refused by its own budget: a failed point */
      none_fits = 0;
      if (b > worst) worst = b, wp = p;
    }
  }
  *worst_bytes = worst;
  *worst_point = wp;
  if (threads < 1) threads = 1;
  *fit = threads;
  if (none_fits) return 0;
  if (!(worst > 0)) return 1;
  double n = floor(budget_bytes / worst);
  if (n < threads) *fit = n < 1 ? 1 : (int)n;
  return 1;
}

bw_status bw_sweep_check_point(const bw_sweep *sw, int p, char *err, size_t errlen) {
  bw_spec point;
  bw_status st = bw_sweep_point(sw, p, &point, err, errlen);
  if (st != BW_OK || !sw->model->check) return st;
  char msg[1024];
  st = sw->model->check(&point, msg, sizeof msg);
  if (st != BW_OK) bw_errorf(st, err, errlen, "%s (sweep point %d)", msg, p);
  return st;
}

/* ---- execution ---- */

bw_status bw_sweep_eval(const bw_sweep *sw, int p, volatile sig_atomic_t *stop,
                        bw_sweep_result *r, char *msg, size_t len) {
  bw_spec point;
  memset(r, 0, sizeof *r);
  bw_status st = bw_sweep_point(sw, p, &point, msg, len);
  if (st == BW_OK) st = sw->model->eval(&point, stop, r, msg, len);
  if (st == BW_EINTERRUPTED) return st; /* no result: run again on resume */
  if (st != BW_OK) r->status = BW_POINT_FAILED;
  if (r->status == BW_POINT_DIVERGED || r->status == BW_POINT_FAILED)
    for (int m = 0; m < BW_SWEEP_MAX_METRICS; ++m) r->metric[m] = NAN;
  return st;
}

void bw_sweep_work(const bw_sweep *sw, bw_sweep_feed *feed) {
  for (int p = feed->next(feed, -1, NULL); p >= 0;) {
    bw_sweep_result r;
    char msg[1024];
    bw_status st = bw_sweep_eval(sw, p, feed->stop, &r, msg, sizeof msg);
    /* a point that fails is recorded as failed; the sweep goes on */
    if (st != BW_OK && st != BW_EINTERRUPTED)
      fprintf(stderr, "burrow sweep: point %d failed: %s\n", p, msg);
    p = feed->next(feed, p, st == BW_EINTERRUPTED ? NULL : &r);
  }
}

int bw_sweep_threads(int nthreads) { return nthreads > 0 ? nthreads : omp_get_num_procs(); }

bw_sweep_opts bw_sweep_opts_default(void) {
  bw_sweep_opts o;
  memset(&o, 0, sizeof o);
  o.nshard = 1;
  return o;
}

static int local_next(bw_sweep_feed *f, int done, const bw_sweep_result *r) {
  return bw_sweep_local_next((bw_sweep_local *)f, done, r, 1);
}

int bw_sweep_local_next(bw_sweep_local *L, int done, const bw_sweep_result *r, int take) {
  int p = -1;
  omp_set_lock(&L->lock);
  if (done >= 0 && !r) L->stopped = 1; /* stopped in flight: not recorded */
  if (done >= 0 && r) {
    L->results[done] = *r;
    if (L->have_record && L->st == BW_OK)
      L->st = bw_sweep_record_add(&L->rec, L->sw, done, r, L->err, sizeof L->err);
    bw_progress_update(&L->prog, ++L->ndone);
  }
  int stop = L->stopped || (L->base.stop && *L->base.stop);
  if (take && L->st == BW_OK && !stop && L->cursor < L->npending) p = L->pending[L->cursor++];
  omp_unset_lock(&L->lock);
  return p;
}

bw_status bw_sweep_local_begin(bw_sweep_local *L, const bw_sweep *sw, const bw_sweep_opts *o,
                               bw_sweep_result *results, int *nresumed, char *err, size_t errlen) {
  memset(L, 0, sizeof *L);
  L->base.next = local_next;
  L->base.stop = o->stop;
  L->sw = sw;
  L->results = results;
  int nshard = o->nshard < 1 ? 1 : o->nshard, shard = nshard > 1 ? o->shard : 0;
  unsigned char *done = calloc((size_t)sw->npoints, 1);
  if (!done) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d points", sw->npoints);
  int resumed = 0;
  if (o->record) {
    bw_status st = bw_sweep_record_open(&L->rec, o->record, sw, shard, nshard, results, done,
                                        &resumed, err, errlen);
    if (st != BW_OK) {
      free(done);
      return st;
    }
    L->have_record = 1;
  }
  L->ntotal = (sw->npoints - shard + nshard - 1) / nshard;
  L->pending = malloc(sizeof *L->pending * (size_t)(L->ntotal > 0 ? L->ntotal : 1));
  if (!L->pending) {
    free(done);
    if (L->have_record) bw_sweep_record_close(&L->rec);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d points", sw->npoints);
  }
  for (int p = shard; p < sw->npoints; p += nshard)
    if (!done[p]) L->pending[L->npending++] = p;
  free(done);
  L->ndone = L->nresumed = resumed;
  if (nresumed) *nresumed = resumed;
  L->st = BW_OK;
  omp_init_lock(&L->lock);
  bw_progress_begin(&L->prog, L->ntotal, "points", o->progress);
  return BW_OK;
}

bw_status bw_sweep_local_end(bw_sweep_local *L, char *err, size_t errlen) {
  bw_progress_end(&L->prog);
  if (L->have_record) bw_sweep_record_close(&L->rec);
  omp_destroy_lock(&L->lock);
  free(L->pending);
  L->pending = NULL;
  if (L->st != BW_OK) return bw_errorf(L->st, err, errlen, "%s", L->err);
  if (L->ndone < L->ntotal)
    return bw_errorf(BW_EINTERRUPTED, err, errlen, "interrupted after %d of %d points (%d this run)",
                     L->ndone, L->ntotal, L->ndone - L->nresumed);
  return BW_OK;
}

bw_status bw_sweep_run(const bw_sweep *sw, const bw_sweep_opts *o, bw_sweep_result *results,
                       int *nresumed, char *err, size_t errlen) {
  bw_sweep_local L;
  bw_status st = bw_sweep_local_begin(&L, sw, o, results, nresumed, err, errlen);
  if (st != BW_OK) return st;
#pragma omp parallel num_threads(bw_sweep_threads(o->threads))
  bw_sweep_work(sw, &L.base);
  return bw_sweep_local_end(&L, err, errlen);
}

const char *bw_point_status_name(int s) {
  switch (s) {
  case BW_POINT_OK: return "ok";
  case BW_POINT_STALLED: return "stalled";
  case BW_POINT_DIVERGED: return "diverged";
  case BW_POINT_BREACHED: return "breached";
  case BW_POINT_LEFT: return "left_container";
  case BW_POINT_BACKWARD: return "backward";
  default: return "failed";
  }
}

void bw_point_counts(const int count[BW_POINT_NSTATUS], char *buf, size_t len) {
  static const int order[BW_POINT_NSTATUS] = {BW_POINT_OK,       BW_POINT_STALLED, BW_POINT_BACKWARD,
                                              BW_POINT_BREACHED, BW_POINT_LEFT,    BW_POINT_DIVERGED,
                                              BW_POINT_FAILED};
  size_t n = 0;
  buf[0] = '\0';
  for (int k = 0; k < BW_POINT_NSTATUS && n < len; ++k) {
    int st = order[k];
    int always = st == BW_POINT_OK || st == BW_POINT_STALLED || st == BW_POINT_DIVERGED ||
                 st == BW_POINT_FAILED;
    if (!always && count[st] == 0) continue;
    n += (size_t)snprintf(buf + n, len - n, "%s%d %s", n ? ", " : "", count[st],
                          bw_point_status_name(st));
  }
}

bw_status bw_sweep_write_csv(const bw_sweep *sw, const bw_sweep_result *results,
                             const char *path, char *err, size_t errlen) {
  bw_outfile f;
  bw_status st = bw_outfile_open(&f, path, err, errlen);
  if (st != BW_OK) return st;
  const bw_key *k = bw_keys(&(int){0});
  fprintf(f.fp, "index");
  for (int a = 0; a < sw->naxis; ++a) fprintf(f.fp, ",%s.%s", k[sw->axis[a].key].section, k[sw->axis[a].key].name);
  fprintf(f.fp, ",status");
  for (int m = 0; m < sw->nsel; ++m) fprintf(f.fp, ",%s", sw->model->metric[sw->sel[m]]);
  fputc('\n', f.fp);
  for (int p = 0; p < sw->npoints; ++p) {
    int idx[BW_SWEEP_MAX_AXES];
    bw_sweep_unravel(sw, p, idx);
    fprintf(f.fp, "%d", p);
    for (int a = 0; a < sw->naxis; ++a) fprintf(f.fp, ",%.17g", bw_sweep_axis_value(&sw->axis[a], idx[a]));
    fprintf(f.fp, ",%s", bw_point_status_name(results[p].status));
    for (int m = 0; m < sw->nsel; ++m) {
      double v = results[p].metric[sw->sel[m]];
      if (isfinite(v))
        fprintf(f.fp, ",%.17g", v);
      else
        fprintf(f.fp, ",");
    }
    fputc('\n', f.fp);
  }
  return bw_outfile_commit(&f, err, errlen);
}

int bw_sweep_plottable(const bw_sweep *sw) {
  if (sw->naxis == 1) return sw->axis[0].count >= 2;
  return sw->axis[0].count >= 2 && sw->axis[1].count >= 2;
}

bw_status bw_sweep_plot(const bw_sweep *sw, const bw_sweep_result *results, const char *path,
                        char *err, size_t errlen) {
  const bw_key *k = bw_keys(&(int){0});
  const char *metric = sw->model->metric[sw->sel[0]];
  char xl[160], yl[160], title[300];
  const bw_key *kx = &k[sw->axis[0].key];
  snprintf(xl, sizeof xl, "%s.%s%s%s%s", kx->section, kx->name, kx->unit[0] ? " (" : "", kx->unit,
           kx->unit[0] ? ")" : "");
  snprintf(title, sizeof title, "burrow sweep: %s (%s model)", metric, sw->model->name);
  bw_plot_def d = {title, xl, metric, 0, 0, 0, 0};
  int nx = sw->axis[0].count;
  double *x = malloc(sizeof(double) * (size_t)nx);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  for (int i = 0; i < nx; ++i) x[i] = bw_sweep_axis_value(&sw->axis[0], i);
  bw_status st;
  if (sw->naxis == 1) {
    double *y = malloc(sizeof(double) * (size_t)nx), *dx = malloc(sizeof(double) * (size_t)nx),
           *dy = malloc(sizeof(double) * (size_t)nx);
    if (!y || !dx || !dy) {
      free(y), free(dx), free(dy), free(x);
      return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    }
    int nd = 0;
    for (int i = 0; i < nx; ++i) {
      y[i] = results[i].metric[sw->sel[0]];
      if (results[i].status == BW_POINT_DIVERGED) {
        dx[nd] = x[i];
        dy[nd++] = 0;
      }
    }
    bw_series s[2] = {{x, y, nx, metric, 9, 0}, {dx, dy, nd, "diverged", 1, 1}};
    st = bw_plot_lines(path, &d, s, nd ? 2 : 1, err, errlen);
    free(y);
    free(dx);
    free(dy);
  } else {
    /* 2-D (or the first two axes of more, at index 0 of the others) */
    int ny = sw->axis[1].count, stride = 1;
    for (int a = 2; a < sw->naxis; ++a) stride *= sw->axis[a].count;
    double *y = malloc(sizeof(double) * (size_t)ny), *z = malloc(sizeof(double) * (size_t)(nx * ny));
    unsigned char *mark = malloc((size_t)(nx * ny));
    if (!y || !z || !mark) {
      free(y), free(z), free(mark), free(x);
      return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    }
    for (int j = 0; j < ny; ++j) y[j] = bw_sweep_axis_value(&sw->axis[1], j);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const bw_sweep_result *r = &results[(i * ny + j) * stride];
        z[i * ny + j] = r->metric[sw->sel[0]];
        mark[i * ny + j] = r->status == BW_POINT_STALLED ? 1
                           : r->status == BW_POINT_DIVERGED || r->status == BW_POINT_FAILED ? 2
                                                                                           : 0;
      }
    const bw_key *ky = &k[sw->axis[1].key];
    snprintf(yl, sizeof yl, "%s.%s%s%s%s", ky->section, ky->name, ky->unit[0] ? " (" : "",
             ky->unit, ky->unit[0] ? ")" : "");
    snprintf(title, sizeof title, "%s (%s model); red forward, blue reversed; o stalled, x diverged", metric,
             sw->model->name);
    d.ylabel = yl;
    st = bw_plot_map(path, &d, x, nx, y, ny, z, mark, metric, err, errlen);
    free(y);
    free(z);
    free(mark);
  }
  free(x);
  return st;
}
