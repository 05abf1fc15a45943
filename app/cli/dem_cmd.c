/* app/cli/dem_cmd.c — burrow dem: write the deck, run LIGGGHTS, read what it
 * wrote, and set burrow's laws beside it in dem.json. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands_internal.h"
#include "dem.h"
#include "dem_internal.h"
#include "spec_defs.h"
#include "output.h"

static int fail(bw_status st, const char *err) {
  fprintf(stderr, "%s\n", err);
  return bw_cli_exit_code(st);
}

static cJSON *vec(cJSON *obj, const char *name, const double *a, int n) {
  cJSON *arr = cJSON_AddArrayToObject(obj, name);
  for (int k = 0; k < n; ++k)
    cJSON_AddItemToArray(arr, isfinite(a[k]) ? cJSON_CreateNumber(a[k]) : cJSON_CreateNull());
  return arr;
}

/* body-frame components of a world vector: R^T a */
static void to_body(const bw_pose *p, const double a[3], double b[3]) {
  for (int i = 0; i < 3; ++i) b[i] = p->rot[i] * a[0] + p->rot[3 + i] * a[1] + p->rot[6 + i] * a[2];
}

void bw_cli_dem_contact_json(cJSON *parent, const bw_dem_def *d) {
  cJSON *ct = cJSON_AddObjectToObject(parent, "contact");
  bw_json_num(ct, "youngs_pa", d->youngs_pa);
  bw_json_num(ct, "poisson", d->poisson);
  bw_json_num(ct, "restitution", d->restitution);
  bw_json_num(ct, "friction", d->friction);
  bw_json_num(ct, "rolling_friction", d->rolling_friction);
  bw_json_num(ct, "body_friction", d->body_friction);
  bw_json_num(ct, "body_rolling_friction", d->body_rolling_friction);
  bw_json_num(ct, "bead_density_kg_m3", d->bead_density_kg_m3);
  bw_json_num(ct, "dt_s", d->dt_s);
  cJSON_AddStringToObject(ct, "model", "hertz, tangential history, rolling friction cdt");
}

void bw_cli_dem_def(const bw_spec *s, bw_dem_def *d) {
  *d = bw_dem_default();
  for (int i = 0; i < 3; ++i) {
    d->radius_m[i] = s->dem.radius_m[i];
    d->mass_fraction[i] = s->dem.mass_fraction[i];
  }
  d->bead_density_kg_m3 = s->dem.bead_density_kg_m3;
  d->youngs_pa = s->dem.youngs_pa;
  d->poisson = s->dem.poisson;
  d->restitution = s->dem.restitution;
  d->friction = s->dem.friction;
  d->rolling_friction = s->dem.rolling_friction;
  d->body_friction = s->dem.body_friction;
  d->body_rolling_friction = s->dem.body_rolling_friction;
  d->dt_s = s->dem.dt_s;
  d->settle_s = s->dem.settle_s;
  d->insert_fraction = s->dem.insert_fraction;
  d->packing = s->dem.packing;
  d->wall_clearance_m = s->dem.wall_clearance_m;
  d->travel_m = s->dem.travel_m;
  d->steady_from_m = s->dem.steady_from_m;
  d->sample_m = s->dem.sample_m;
  d->snapshots = s->dem.snapshots;
  d->seed = s->dem.seed;
  d->surface_z_m = s->medium.surface_z_m;
  d->gravity_m_s2 = s->medium.gravity_m_s2;
}

bw_status bw_cli_dem_key_error(const bw_spec *s, bw_status st, const char *msg, char *err,
                               size_t errlen) {
  char sec[16], field[64];
  const char *rest = strstr(msg, ": ");
  if (rest && sscanf(msg, "%15[a-z].%63[a-z0-9_]", sec, field) == 2 && bw_key_find(sec, field) >= 0) {
    bw_spec_key_error(s, sec, field, err, errlen, "%s", rest + 2);
    return st;
  }
  if (err != msg) bw_errorf(st, err, errlen, "%s", msg);
  return st;
}

bw_status bw_dem_steady(const bw_dem_case *c, const bw_dem_series *s, const double *f, const double *m,
                        double from_m, double to_m, bw_dem_stats *out) {
  /* body-frame force series */
  double *fb = malloc(sizeof(double) * 3 * (size_t)(s->n ? s->n : 1));
  if (!fb) return BW_ENOMEM;
  for (int i = 0; i < s->n; ++i) {
    bw_pose q;
    bw_dem_pose_at(c, s->t_s[i], &q);
    to_body(&q, f + 3 * i, fb + 3 * i);
  }
  for (int k = 0; k < 3; ++k) {
    bw_dem_window_stats(s, f, k, from_m, to_m, &out->f[k], &out->f_sd[k], &out->n);
    bw_dem_window_stats(s, m, k, from_m, to_m, &out->m[k], &out->m_sd[k], &out->n);
    bw_dem_window_stats(s, fb, k, from_m, to_m, &out->fb[k], &out->fb_sd[k], &out->n);
  }
  free(fb);
  return BW_OK;
}

static void stats_json(cJSON *o, const bw_dem_stats *st, int sd) {
  vec(o, "force_n", st->f, 3);
  if (sd) vec(o, "force_sd_n", st->f_sd, 3);
  vec(o, "force_body_n", st->fb, 3);
  if (sd) vec(o, "force_body_sd_n", st->fb_sd, 3);
  vec(o, "moment_nm", st->m, 3);
  if (sd) vec(o, "moment_sd_nm", st->m_sd, 3);
}

/* law / DEM per component; null where the DEM mean is within one standard
 * deviation of zero (a ratio of noise) */
static void ratio_json(cJSON *o, const char *name, const double *law, const double *dem, const double *sd) {
  cJSON *arr = cJSON_AddArrayToObject(o, name);
  for (int k = 0; k < 3; ++k)
    cJSON_AddItemToArray(arr, fabs(dem[k]) > sd[k] && dem[k] != 0 ? cJSON_CreateNumber(law[k] / dem[k])
                                                                  : cJSON_CreateNull());
}

const char *const bw_dem_law_names[BW_DEM_NLAW] = {"paper", "rft_superpose", "rft_fitted"};

bw_status bw_dem_law_medium(const bw_spec *s, int law, const bw_dem_bed *bed, bw_medium *med, char *err,
                            size_t errlen) {
  bw_spec t = *s;
  t.medium.law = law == 0 ? BW_LAW_PAPER : BW_LAW_RFT;
  t.medium.rft_weights = law == 2 ? 1 : 0;
  t.medium.surface_z_m = bed->surface_z_m;
  t.medium.density_kg_m3 = bed->bulk_density_kg_m3;
  return bw_spec_medium(&t, med, err, errlen);
}

int bw_cmd_dem(const bw_cli_command *cmd, const bw_cli_opts *o) {
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  char err[2048], dir[1024], path[1200];
  double pos[3], rpy[3], vel[3], omega[3];
  if ((rc = bw_cli_pose_twist("dem", o, &s, pos, rpy, vel, omega))) return rc;
  int deck_only = bw_cli_switch(cmd, o, "deck-only"), parse_only = bw_cli_switch(cmd, o, "parse-only");
  if (deck_only && parse_only) {
    fprintf(stderr, "burrow dem: --deck-only and --parse-only exclude each other\n");
    return 2;
  }
  int ranks = 1;
  const char *rv = bw_cli_named(o, "ranks");
  if (rv) {
    char *end;
    long n = strtol(rv, &end, 10);
    if (end == rv || *end || n < 1 || n > 4096) {
      fprintf(stderr, "burrow dem: --ranks %s: expected an integer in [1, 4096]\n", rv);
      return 2;
    }
    ranks = (int)n;
  }
  char exe[1024];
  if (!deck_only && !parse_only && !bw_dem_liggghts(exe, sizeof exe)) {
    fprintf(stderr,
            "burrow dem: LIGGGHTS is not installed (no liggghts on PATH): install it with "
            "scripts/install-deps --dem (Debian package liggghts), or write the deck only with "
            "--deck-only\n");
    return 2;
  }
  /* the body */
  const char *mesh_path = bw_cli_named(o, "mesh");
  bw_mesh raw, mesh;
  bw_status st;
  if (mesh_path) {
    st = bw_mesh_load(mesh_path, s.robot.mesh_scale, &raw, err, sizeof err);
    if (st == BW_EIO) st = BW_EINPUT;
  } else {
    st = bw_spec_robot_mesh(&s, &raw, err, sizeof err);
  }
  if (st != BW_OK) return fail(st, err);
  /* convex within 5 % of the smallest bead radius */
  double rmin = fmin(s.dem.radius_m[0], fmin(s.dem.radius_m[1], s.dem.radius_m[2]));
  st = bw_dem_body_mesh(&raw, 0.05 * rmin, &mesh, err, sizeof err);
  bw_mesh_free(&raw);
  if (st != BW_OK) return fail(st == BW_EMESH ? BW_EINPUT : st, err);
  bw_dem_case c;
  c.mesh = &mesh;
  bw_pose_from_rpy(&c.pose, pos, rpy[0] * BW_DEG, rpy[1] * BW_DEG, rpy[2] * BW_DEG);
  memcpy(c.v_m_s, vel, sizeof vel);
  memcpy(c.w_rad_s, omega, sizeof omega);
  bw_dem_plan *plan = malloc(sizeof *plan);
  if (!plan) {
    bw_mesh_free(&mesh);
    return fail(BW_ENOMEM, "out of memory");
  }
  bw_dem_def dd;
  bw_cli_dem_def(&s, &dd);
  char msg[1024] = "";
  st = bw_dem_plan_make(&dd, &c, plan, msg, sizeof msg);
  if (st != BW_OK) bw_cli_dem_key_error(&s, st, msg, err, sizeof err);
  if (st == BW_OK && (rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) {
    free(plan), bw_mesh_free(&mesh);
    return rc;
  }
  /* the deck; --parse-only checks that the one in DIR is the same */
  if (st == BW_OK && parse_only) {
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s/.deck-check", dir);
    st = bw_mkdirs(tmp, err, sizeof err);
    if (st == BW_OK) st = bw_dem_write_deck(tmp, &dd, &c, plan, err, sizeof err);
    if (st == BW_OK) {
      char a[1200], b[1200];
      bw_path_join(a, sizeof a, tmp, "deck.in");
      bw_path_join(b, sizeof b, dir, "deck.in");
      if (!bw_dem_files_equal(a, b))
        st = bw_errorf(BW_EINPUT, err, sizeof err,
                       "burrow dem --parse-only: %s is not the deck these arguments and keys write: "
                       "the outputs in %s are of another case",
                       b, dir);
      remove(a);
      bw_path_join(a, sizeof a, tmp, "body.stl");
      remove(a);
      remove(tmp);
    }
  } else if (st == BW_OK) {
    st = bw_dem_write_deck(dir, &dd, &c, plan, err, sizeof err);
  }
  if (st == BW_OK && !parse_only) {
    /* the resolved scenario beside the deck: calibration re-reads it */
    bw_outfile f;
    bw_path_join(path, sizeof path, dir, "case.ini");
    if ((st = bw_outfile_open(&f, path, err, sizeof err)) == BW_OK) {
      bw_spec_write_ini(&s, f.fp);
      st = bw_outfile_commit(&f, err, sizeof err);
    }
  }
  if (st != BW_OK) {
    free(plan), bw_mesh_free(&mesh);
    return fail(st, err);
  }
  if (!o->quiet)
    printf("dem: box %.4g x %.4g x %.4g m (walls %.3g m from the body, cover %.3g m), ~%.0f beads, "
           "%ld + %ld settling and %ld drag steps\n",
           plan->hi_m[0] - plan->lo_m[0], plan->hi_m[1] - plan->lo_m[1], s.medium.surface_z_m - plan->lo_m[2],
           s.dem.wall_clearance_m, plan->wall_gap_m[5], plan->beads_est, plan->settle_steps,
           plan->settle_steps, plan->drag_steps);
  if (deck_only) {
    if (!o->quiet)
      printf("deck: %s/{deck.in, body.stl, case.ini}: run it with liggghts -in deck.in (or mpirun -np N "
             "liggghts -in deck.in) in that folder, then burrow dem --parse-only with the same arguments\n",
             dir);
    free(plan), bw_mesh_free(&mesh);
    return 0;
  }
  double wall = 0;
  if (!parse_only) {
    bw_cli_graceful = 1;
    st = bw_dem_run(dir, plan, ranks, o->progress, &bw_cli_stop, &wall, err, sizeof err);
    if (st != BW_OK) {
      free(plan), bw_mesh_free(&mesh);
      return fail(st, err);
    }
  }
  /* what LIGGGHTS wrote */
  bw_dem_result res;
  st = bw_dem_collect(dir, &s, &c, plan, &res, err, sizeof err);
  if (st == BW_OK) {
    res.cost.command_wall_s = wall;
    cJSON *root = bw_dem_result_json(&s, &c, plan, &res, mesh_path, pos, rpy);
    bw_path_join(path, sizeof path, dir, "dem.json");
    st = root ? bw_json_write(root, path, err, sizeof err) : bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
    cJSON_Delete(root);
  }
  if (st == BW_OK && !o->quiet) {
    printf("dem: %ld beads (%ld deleted inside the body, %ld lost), bulk density %.0f kg/m^3, surface at "
           "%.4g m; steady over %.3g-%.3g m of travel (%d samples):\n",
           res.bed.nbeads, res.bed.deleted, res.bed.lost, res.bed.bulk_density_kg_m3, res.bed.surface_z_m,
           s.dem.steady_from_m, s.dem.travel_m, res.dem.n);
    printf("  %-14s force body (N) %9.4g %9.4g %9.4g   moment (N m) %9.4g %9.4g %9.4g\n", "DEM", res.dem.fb[0],
           res.dem.fb[1], res.dem.fb[2], res.dem.m[0], res.dem.m[1], res.dem.m[2]);
    printf("  %-14s         +-     %9.3g %9.3g %9.3g             +- %9.3g %9.3g %9.3g\n", "", res.dem.fb_sd[0],
           res.dem.fb_sd[1], res.dem.fb_sd[2], res.dem.m_sd[0], res.dem.m_sd[1], res.dem.m_sd[2]);
    for (int l = 0; l < BW_DEM_NLAW; ++l)
      printf("  %-14s force body (N) %9.4g %9.4g %9.4g   moment (N m) %9.4g %9.4g %9.4g\n", bw_dem_law_names[l],
             res.law[l].fb[0], res.law[l].fb[1], res.law[l].fb[2], res.law[l].m[0], res.law[l].m[1],
             res.law[l].m[2]);
    printf("results: %s/{dem.json, forces.txt, bed.dump, post/stress_*.vtk, log.liggghts}\n", dir);
  }
  bw_dem_result_free(&res);
  free(plan);
  bw_mesh_free(&mesh);
  if (st != BW_OK) return fail(st, err);
  return 0;
}

/* ---- collecting a finished run ---- */

int bw_dem_files_equal(const char *a, const char *b) {
  FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
  int eq = fa && fb;
  while (eq) {
    int x = fgetc(fa), y = fgetc(fb);
    if (x != y) eq = 0;
    if (x == EOF || y == EOF) break;
  }
  if (fa) fclose(fa);
  if (fb) fclose(fb);
  return eq;
}

void bw_dem_result_free(bw_dem_result *r) {
  bw_dem_series_free(&r->series);
  for (int l = 0; l < BW_DEM_NLAW; ++l) free(r->law_f[l]), free(r->law_m[l]);
  memset(r, 0, sizeof *r);
}

bw_status bw_dem_collect(const char *dir, const bw_spec *s, const bw_dem_case *c, const bw_dem_plan *p,
                         bw_dem_result *r, char *err, size_t errlen) {
  memset(r, 0, sizeof *r);
  char path[1200];
  bw_path_join(path, sizeof path, dir, "forces.txt");
  bw_status st = bw_dem_read_forces(path, s->dem.dt_s, p->speed_m_s, &r->series, err, errlen);
  if (st == BW_OK) {
    bw_path_join(path, sizeof path, dir, "bed.dump");
    bw_dem_def dd;
    bw_cli_dem_def(s, &dd);
    st = bw_dem_read_bed(path, &dd, p, &r->bed, err, errlen);
  }
  if (st == BW_OK) {
    bw_path_join(path, sizeof path, dir, "log.liggghts");
    st = bw_dem_read_log(path, &r->bed, &r->cost, err, errlen);
  }
  if (st == BW_OK) {
    bw_path_join(path, sizeof path, dir, "forces.txt");
    st = bw_dem_series_reaches(&r->series, s->dem.travel_m, path, err, errlen);
  }
  if (st == BW_OK)
    st = bw_dem_steady(c, &r->series, r->series.f, r->series.m, s->dem.steady_from_m, s->dem.travel_m, &r->dem);
  if (st == BW_OK && r->dem.n < 2)
    st = bw_errorf(BW_EINPUT, err, errlen, "%s/forces.txt: fewer than 2 samples in the steady window", dir);
  for (int l = 0; l < BW_DEM_NLAW && st == BW_OK; ++l) {
    bw_medium med;
    r->law_f[l] = malloc(sizeof(double) * 3 * (size_t)r->series.n);
    r->law_m[l] = malloc(sizeof(double) * 3 * (size_t)r->series.n);
    if (!r->law_f[l] || !r->law_m[l]) st = bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    if (st == BW_OK) st = bw_dem_law_medium(s, l, &r->bed, &med, err, errlen);
    if (st == BW_OK) st = bw_dem_law_series(&med, c->mesh, c, &r->series, r->law_f[l], r->law_m[l], err, errlen);
    if (st == BW_OK)
      st = bw_dem_steady(c, &r->series, r->law_f[l], r->law_m[l], s->dem.steady_from_m, s->dem.travel_m, &r->law[l]);
  }
  if (st != BW_OK) bw_dem_result_free(r);
  return st;
}

cJSON *bw_dem_result_json(const bw_spec *s, const bw_dem_case *c, const bw_dem_plan *p, const bw_dem_result *r,
                          const char *mesh_path, const double pos[3], const double rpy[3]) {
  cJSON *root = cJSON_CreateObject();
  if (!root) return NULL;
  cJSON *cs = cJSON_AddObjectToObject(root, "case");
  cJSON_AddStringToObject(cs, "mesh", mesh_path ? mesh_path : s->robot.mesh[0] ? s->robot.mesh : "parametric robot");
  cJSON_AddNumberToObject(cs, "facets", c->mesh->nfacet);
  bw_json_num(cs, "body_volume_m3", c->mesh->volume_m3);
  vec(cs, "position_m", pos, 3);
  vec(cs, "rpy_deg", rpy, 3);
  vec(cs, "velocity_m_s", c->v_m_s, 3);
  vec(cs, "omega_rad_s", c->w_rad_s, 3);
  cJSON_AddStringToObject(cs, "frames",
                          "world: z up; body: the body's axes at its initial pose (force_body_n = R^T force_n); "
                          "moments about the body origin, world axes");
  cJSON *bd = cJSON_AddObjectToObject(root, "bed");
  vec(bd, "box_lo_m", p->lo_m, 3);
  vec(bd, "box_hi_m", p->hi_m, 3);
  cJSON *wg = cJSON_AddObjectToObject(bd, "wall_distance_m");
  static const char *wn[6] = {"x_minus", "x_plus", "y_minus", "y_plus", "floor", "cover"};
  for (int k = 0; k < 6; ++k) bw_json_num(wg, wn[k], p->wall_gap_m[k]);
  cJSON_AddStringToObject(wg, "note",
                          "least distance from the body over its whole travel; cover: intended surface "
                          "above the body's highest point");
  cJSON_AddNumberToObject(bd, "beads", (double)r->bed.nbeads);
  cJSON *cl = cJSON_AddArrayToObject(bd, "beads_by_radius");
  for (int k = 0; k < 3; ++k) {
    cJSON *e = cJSON_CreateObject();
    bw_json_num(e, "radius_m", s->dem.radius_m[k]);
    cJSON_AddNumberToObject(e, "count", (double)r->bed.nclass[k]);
    bw_json_num(e, "mass_fraction_asked", s->dem.mass_fraction[k]);
    cJSON_AddItemToArray(cl, e);
  }
  cJSON_AddNumberToObject(bd, "deleted_inside_body", (double)r->bed.deleted);
  cJSON_AddNumberToObject(bd, "lost", (double)r->bed.lost);
  bw_json_num(bd, "packing", r->bed.packing);
  bw_json_num(bd, "bulk_density_kg_m3", r->bed.bulk_density_kg_m3);
  bw_json_num(bd, "surface_z_m", r->bed.surface_z_m);
  bw_json_num(bd, "intended_surface_z_m", p->surface_z_m);
  bw_json_num(bd, "top_z_m", r->bed.top_z_m);
  vec(bd, "probe_lo_m", r->bed.probe_lo_m, 3);
  vec(bd, "probe_hi_m", r->bed.probe_hi_m, 3);
  cJSON_AddNumberToObject(bd, "probe_beads", (double)r->bed.probe_beads);
  bw_json_num(bd, "probe_margin_m", r->bed.probe_margin_m);
  cJSON_AddStringToObject(bd, "definitions",
                          "packing: bead volume (by centre) over the probe's volume, the probe probe_margin_m "
                          "(4 bead radii, less in a small bed) clear of walls, floor, top and of the body's travel; surface_z_m: floor + (bead "
                          "volume / packing + body volume) / box area; top_z_m: median over cells of 2 "
                          "radii of the highest bead top");
  bw_dem_def dd;
  bw_cli_dem_def(s, &dd);
  bw_cli_dem_contact_json(root, &dd);
  cJSON *cost = cJSON_AddObjectToObject(root, "cost");
  bw_json_num(cost, "loop_wall_s", r->cost.wall_s);
  bw_json_num(cost, "command_wall_s", r->cost.command_wall_s);
  bw_json_num(cost, "particle_steps", r->cost.particle_steps);
  bw_json_num(cost, "s_per_particle_step", r->cost.s_per_particle_step);
  cJSON_AddNumberToObject(cost, "ranks", r->cost.ranks);
  cJSON_AddNumberToObject(cost, "settle_steps_per_pour", (double)p->settle_steps);
  cJSON_AddNumberToObject(cost, "drag_steps", (double)p->drag_steps);
  cJSON *win = cJSON_AddObjectToObject(root, "window");
  bw_json_num(win, "from_m", s->dem.steady_from_m);
  bw_json_num(win, "to_m", s->dem.travel_m);
  cJSON_AddNumberToObject(win, "samples", r->dem.n);
  bw_json_num(win, "sample_m", p->speed_m_s * s->dem.dt_s * (double)p->sample_steps);
  cJSON *dm = cJSON_AddObjectToObject(root, "dem");
  stats_json(dm, &r->dem, 1);
  cJSON *laws = cJSON_AddObjectToObject(root, "laws");
  cJSON_AddStringToObject(laws, "medium",
                          "each law with the scenario's medium keys, but the free surface at the bed's "
                          "surface_z_m and the density at its bulk_density_kg_m3; evaluated at every "
                          "sample's pose; ratio = law / DEM (null where the DEM mean is within one "
                          "standard deviation of zero)");
  for (int l = 0; l < BW_DEM_NLAW; ++l) {
    cJSON *lo = cJSON_AddObjectToObject(laws, bw_dem_law_names[l]);
    stats_json(lo, &r->law[l], 0);
    ratio_json(lo, "ratio_force_body", r->law[l].fb, r->dem.fb, r->dem.fb_sd);
    ratio_json(lo, "ratio_moment", r->law[l].m, r->dem.m, r->dem.m_sd);
  }
  cJSON *se = cJSON_AddObjectToObject(root, "series");
  cJSON *tt = cJSON_AddArrayToObject(se, "time_s"), *tr = cJSON_AddArrayToObject(se, "travel_m");
  cJSON *ff = cJSON_AddArrayToObject(se, "force_n"), *mm = cJSON_AddArrayToObject(se, "moment_nm");
  cJSON *lf[BW_DEM_NLAW];
  for (int l = 0; l < BW_DEM_NLAW; ++l) {
    char name[64];
    snprintf(name, sizeof name, "%s_force_n", bw_dem_law_names[l]);
    lf[l] = cJSON_AddArrayToObject(se, name);
  }
  for (int i = 0; i < r->series.n; ++i) {
    cJSON_AddItemToArray(tt, cJSON_CreateNumber(r->series.t_s[i]));
    cJSON_AddItemToArray(tr, cJSON_CreateNumber(r->series.travel_m[i]));
    cJSON_AddItemToArray(ff, cJSON_CreateDoubleArray(r->series.f + 3 * i, 3));
    cJSON_AddItemToArray(mm, cJSON_CreateDoubleArray(r->series.m + 3 * i, 3));
    for (int l = 0; l < BW_DEM_NLAW; ++l) cJSON_AddItemToArray(lf[l], cJSON_CreateDoubleArray(r->law_f[l] + 3 * i, 3));
  }
  return root;
}
