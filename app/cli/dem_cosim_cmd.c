/* app/cli/dem_cosim_cmd.c — `burrow run --model dem`: the co-simulation with
 * the medium's wrench from a LIGGGHTS bed (app/demcouple) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "commands_internal.h"
#include "cosim_cmd.h"
#include "dem_couple.h"
#include "dem_internal.h"
#include "output.h"

typedef struct {
  const bw_spec *s;
  bw_dem_couple_def *d;
} dem_edit_ctx;

/* the translated def in a bed: the provider, the engine step the coupling
 * needs, and the bed's box as the container */
static bw_status dem_edit(bw_cosim_def *def, void *user, char *err, size_t errlen) {
  dem_edit_ctx *x = user;
  char msg[1024];
  bw_status st = bw_dem_couple_plan(x->d, &def->robot, def->medium.surface_z_m,
                                    &def->engine.container, msg, sizeof msg);
  if (st != BW_OK) return bw_cli_dem_key_error(x->s, st, msg, err, errlen);
  def->engine.dt_s = x->d->couple_steps * x->d->dem.dt_s;
  def->provider = bw_dem_couple_provider();
  def->provider_user = x->d;
  return BW_OK;
}

static cJSON *vec3(cJSON *o, const char *name, const double *a) {
  cJSON *arr = cJSON_AddArrayToObject(o, name);
  for (int k = 0; k < 3; ++k) cJSON_AddItemToArray(arr, cJSON_CreateNumber(a[k]));
  return arr;
}

/* summary.json's "dem_bed": the bed and what it cost */
static cJSON *bed_json(const bw_dem_couple_def *d, const bw_dem_couple_report *r) {
  cJSON *o = cJSON_CreateObject();
  const bw_dem_plan *p = &r->plan;
  vec3(o, "box_lo_m", p->lo_m);
  vec3(o, "box_hi_m", p->hi_m);
  bw_json_num(o, "surface_z_m", p->surface_z_m);
  bw_json_num(o, "beads_estimated", p->beads_est);
  cJSON_AddNumberToObject(o, "beads", (double)r->beads);
  vec3(o, "bead_radius_m", d->dem.radius_m);
  vec3(o, "mass_fraction", d->dem.mass_fraction);
  bw_cli_dem_contact_json(o, &d->dem);
  cJSON_AddNumberToObject(o, "couple_steps", d->couple_steps);
  bw_json_num(o, "couple_dt_s", d->couple_steps * d->dem.dt_s);
  bw_json_num(o, "settle_s", d->dem.settle_s);
  bw_json_num(o, "wall_clearance_m", d->dem.wall_clearance_m);
  bw_json_num(o, "travel_allowance_m", d->travel_m);
  cJSON_AddNumberToObject(o, "seed", d->dem.seed);
  cJSON *c = cJSON_AddObjectToObject(o, "cost");
  cJSON_AddNumberToObject(c, "ranks", r->ranks);
  bw_json_num(c, "estimated_wall_s", r->est_wall_s);
  bw_json_num(c, "pour_wall_s", r->pour_wall_s);
  bw_json_num(c, "coupling_wall_s", r->couple_wall_s);
  cJSON_AddNumberToObject(c, "couplings", (double)r->couplings);
  bw_json_num(o, "mesh_tracking_error_m", r->anchor_err_m);
  bw_json_num(o, "mesh_lag_max_m", r->lag_m);
  return o;
}

struct bw_cli_dem {
  bw_dem_couple_def d;
  bw_dem_couple_report rep;
};

void bw_cli_dem_free(bw_cli_dem *x) { free(x); }

bw_status bw_cli_dem_prepare(const bw_spec *s, const bw_cli_opts *o, bw_cli_dem **out, bw_cosim **c,
                             char *err, size_t errlen) {
  *out = NULL;
  *c = NULL;
  bw_cli_dem *x = calloc(1, sizeof *x);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  bw_dem_couple_def *d = &x->d;
  *d = bw_dem_couple_default();
  bw_cli_dem_def(s, &d->dem);
  d->travel_m = s->dem.travel_m;
  d->couple_steps = s->dem.couple_steps;
  d->snapshots = s->dem.snapshots;
  d->duration_s = s->sim.duration_s;
  d->max_beads = s->dem.max_beads;
  d->max_wall_s = s->dem.max_wall_s;
  d->max_bytes = bw_memory_budget_bytes();
  d->progress = o->progress || isatty(STDERR_FILENO);
  d->report = &x->rep;
  d->stop = &bw_cli_stop; /* a Ctrl-C during the pour ends the bed at once */
  const char *rv = bw_cli_named(o, "ranks");
  if (rv) {
    char *end;
    long n = strtol(rv, &end, 10);
    if (*end || n < 1 || n > 4096) {
      free(x);
      return bw_errorf(BW_EINPUT, err, errlen, "--ranks %s: expected an integer from 1 to 4096", rv);
    }
    d->ranks = (int)n;
  }
  if (!bw_dem_couple_available(d, NULL, 0)) {
    free(x);
    return bw_errorf(BW_EINPUT, err, errlen,
                     "--model dem: burrow-dem-bed is not built: it needs LIGGGHTS' library "
                     "(scripts/install-deps --dem, then rebuild)");
  }
  dem_edit_ctx ctx = {s, d};
  bw_status st = bw_spec_cosim_create_with(s, dem_edit, &ctx, c, err, errlen);
  if (st != BW_OK) {
    free(x);
    return st;
  }
  *out = x;
  return BW_OK;
}

bw_status bw_cli_dem_run(bw_cli_dem *x, const bw_spec *s, bw_cosim *c, const char *dir,
                         const bw_cli_opts *o, bw_traj *t, bw_run_summary *sum, cJSON **extra,
                         char *err, size_t errlen) {
  *extra = NULL;
  bw_dem_couple_def *d = &x->d;
  bw_path_join(d->dir, sizeof d->dir, dir, "dem");
  struct stat sb;
  if (strpbrk(d->dir, " \t\n\"'&#$*%")) {
    bw_cosim_free(c);
    memset(t, 0, sizeof *t);
    memset(sum, 0, sizeof *sum);
    return bw_errorf(BW_EINPUT, err, errlen,
                     "%s: LIGGGHTS cannot name files under a folder whose path holds blanks, "
                     "quotes, '&', '#', '$', '*' or '%%': choose another --out",
                     d->dir);
  }
  if (mkdir(d->dir, 0755) != 0 && !(stat(d->dir, &sb) == 0 && S_ISDIR(sb.st_mode))) {
    bw_cosim_free(c);
    memset(t, 0, sizeof *t);
    memset(sum, 0, sizeof *sum);
    return bw_errorf(BW_EIO, err, errlen, "%s: cannot create the bed's folder", d->dir);
  }
  bw_status st = bw_cosim_command_run(s, c, dir, o->progress, o->profile, &bw_cli_stop, t, sum,
                                      NULL, err, errlen);
  sum->model = "dem";
  if (x->rep.plan.nplane > 0) *extra = bed_json(d, &x->rep);
  return st;
}
