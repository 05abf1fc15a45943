/* app/scenario/case.c — a scenario as a library object (case.h): the command
 * line's loading and translation behind a handle */
#define _POSIX_C_SOURCE 200809L
#include "case.h"

#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "spec_defs.h"

struct bw_case {
  bw_spec spec;
  char name[256];
  bw_spec_cosim *cosim;     /* NULL until bw_case_cosim_def */
  bw_spec_reduced *reduced; /* NULL until bw_case_reduced_def */
};

bw_status bw_case_open(const char *path, int nset, const char *const *set, bw_case **out,
                       char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_open: out is NULL");
  *out = NULL;
  if (nset < 0 || (nset > 0 && !set))
    return bw_errorf(BW_EINPUT, err, errlen, "bw_case_open: %d overrides without a list", nset);
  bw_case *c = calloc(1, sizeof *c);
  if (!c) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  bw_spec_default(&c->spec);
  bw_status st = BW_OK;
  if (path) st = bw_scenario_load(path, &c->spec, err, errlen);
  for (int i = 0; st == BW_OK && i < nset; ++i) {
    if (!set[i]) {
      st = bw_errorf(BW_EINPUT, err, errlen, "override %d is NULL", i);
      break;
    }
    st = bw_scenario_set(&c->spec, set[i], err, errlen);
  }
  if (st == BW_OK) st = bw_spec_validate(&c->spec, err, errlen);
  if (st != BW_OK) {
    free(c);
    return st;
  }
  bw_spec_name(&c->spec, c->name, sizeof c->name);
  *out = c;
  return BW_OK;
}

void bw_case_free(bw_case *c) {
  if (!c) return;
  free(c->cosim);
  free(c->reduced);
  free(c);
}

const char *bw_case_name(const bw_case *c) { return c ? c->name : ""; }

const char *bw_case_path(const bw_case *c) { return c ? c->spec.path : ""; }

bw_status bw_case_get(const bw_case *c, const char *key, char *buf, size_t len, char *err,
                      size_t errlen) {
  if (!c || !key || !buf || len == 0)
    return bw_errorf(BW_EINPUT, err, errlen, "bw_case_get: NULL argument");
  buf[0] = '\0';
  const char *dot = strchr(key, '.');
  char section[64];
  size_t n = dot ? (size_t)(dot - key) : 0;
  if (!dot || n == 0 || n >= sizeof section || !dot[1])
    return bw_errorf(BW_EINPUT, err, errlen, "'%s': expected section.key", key);
  memcpy(section, key, n);
  section[n] = '\0';
  int k = bw_key_find(section, dot + 1);
  if (k < 0)
    return bw_errorf(BW_EINPUT, err, errlen, "unknown key %s (did you mean %s?)", key,
                     bw_key_suggest(section, dot + 1));
  bw_spec_format_key(&c->spec, k, buf, len);
  return BW_OK;
}

int bw_case_is_cosim(const bw_case *c) { return c && c->spec.sim.model == BW_MODEL_COSIM; }

bw_status bw_case_cosim_def(bw_case *c, const bw_cosim_def **out, char *err,
                            size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_cosim_def: NULL argument");
  *out = NULL;
  if (!c->cosim) {
    bw_spec_cosim *x = malloc(sizeof *x);
    if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    bw_status st = bw_spec_cosim_def(&c->spec, x, err, errlen);
    if (st != BW_OK) {
      free(x);
      return st;
    }
    c->cosim = x;
  }
  *out = &c->cosim->def;
  return BW_OK;
}

bw_status bw_case_cosim_create(const bw_case *c, bw_cosim **out, char *err, size_t errlen) {
  if (out) *out = NULL;
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_cosim_create: NULL argument");
  return bw_spec_cosim_create(&c->spec, out, err, errlen);
}

bw_status bw_case_cosim_model(const bw_case *c, bw_cosim_model **out, char *err, size_t errlen) {
  if (out) *out = NULL;
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_cosim_model: NULL argument");
  return bw_spec_cosim_model(&c->spec, out, err, errlen);
}

bw_status bw_case_reduced_def(bw_case *c, const bw_reduced_def **out, char *err, size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_reduced_def: NULL argument");
  *out = NULL;
  if (!c->reduced) {
    bw_spec_reduced *x = malloc(sizeof *x);
    if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    bw_status st = bw_spec_reduced_def(&c->spec, x, err, errlen);
    if (st != BW_OK) {
      free(x);
      return st;
    }
    c->reduced = x;
  }
  *out = &c->reduced->def;
  return BW_OK;
}

bw_status bw_case_thrust_def(const bw_case *c, bw_thrust_def *out, const char **drag_source,
                             char *err, size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_thrust_def: NULL argument");
  const char *src = NULL;
  bw_status st = bw_spec_thrust_def(&c->spec, out, &src, err, errlen);
  if (drag_source) *drag_source = src;
  return st;
}

bw_status bw_case_medium(const bw_case *c, bw_medium *out, char *err, size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_medium: NULL argument");
  return bw_spec_medium(&c->spec, out, err, errlen);
}

bw_status bw_case_robot_mesh(const bw_case *c, bw_mesh *out, char *err, size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_robot_mesh: NULL argument");
  return bw_spec_robot_mesh(&c->spec, out, err, errlen);
}

bw_status bw_case_load_mesh(const bw_case *c, const char *path, bw_mesh *out, char *err,
                            size_t errlen) {
  if (!c || !path || !out) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_load_mesh: NULL argument");
  bw_status st = bw_mesh_load(path, c->spec.robot.mesh_scale, out, err, errlen);
  return st == BW_EIO ? BW_EINPUT : st;
}

bw_status bw_case_fit_segments(const bw_case *c, const bw_traj *t, bw_run_summary *sum,
                               char *err, size_t errlen) {
  if (!c || !t || !sum) return bw_errorf(BW_EINPUT, err, errlen, "bw_case_fit_segments: NULL argument");
  return bw_spec_fit_segments(&c->spec, t, sum, err, errlen);
}

double bw_case_path_point_x(const bw_case *c) { return c ? bw_spec_path_point_x(&c->spec) : 0.0; }
