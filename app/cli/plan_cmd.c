/* app/cli/plan_cmd.c — burrow plan: a path of rolls and duty cycles to a
 * target on the tabulated needle model (plan/plan.h), its files and plots */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "commands_internal.h"
#include "output.h"
#include "plan_internal.h"
#include "spec_defs.h"

static int fail(bw_status st, const char *err) {
  fprintf(stderr, "burrow: %s\n", err);
  return bw_cli_exit_code(st);
}

int bw_cli_target(const bw_cli_opts *o, bw_spec *s, const char *cmd) {
  const char *v = bw_cli_named(o, "target");
  if (v) {
    double x[3];
    char *end = NULL;
    const char *q = v;
    int ok = 1;
    for (int i = 0; i < 3 && ok; ++i) {
      x[i] = strtod(q, &end);
      ok = end != q && isfinite(x[i]);
      q = end;
      while (*q == ' ') ++q;
      if (i < 2) ok = ok && *q == ',', ++q;
    }
    if (!ok || *q) {
      fprintf(stderr, "burrow %s: --target %s: expected X,Y,Z in metres (world)\n", cmd, v);
      return 2;
    }
    memcpy(s->target.position_m, x, sizeof x);
    s->set[bw_key_find("target", "position_m")] = 1;
  }
  if (!s->set[bw_key_find("target", "position_m")]) {
    fprintf(stderr, "burrow %s: no target: give --target X,Y,Z or target.position_m\n", cmd);
    return 2;
  }
  return 0;
}

/* the plan's nose path every 2 mm (n points into x, y, z; cap) */
static int plan_points(const bw_plan_def *d, const bw_plan_result *r, int cap, double *x,
                       double *y, double *z, double *s) {
  double *pos = malloc(sizeof(double) * 12 * (size_t)cap);
  if (!pos) return 0;
  double *rot = pos + 3 * cap;
  int n = 0;
  bw_plan_sample(d, r, 0.002, cap, pos, rot, s, &n);
  for (int i = 0; i < n; ++i) {
    x[i] = pos[3 * i] + d->point_x_m * rot[9 * i];
    y[i] = pos[3 * i + 1] + d->point_x_m * rot[9 * i + 3];
    z[i] = pos[3 * i + 2] + d->point_x_m * rot[9 * i + 6];
  }
  free(pos);
  return n;
}

/* an obstacle's outline in the view plane (axes a, b of x, y, z): a circle
 * for a sphere, the box's projected corners' hull drawn as its 12 edges */
static int outline(const bw_plan_obstacle *o, int a, int b, double *u, double *v, int cap) {
  int n = 0;
  if (o->shape == BW_PLAN_SPHERE) {
    for (int j = 0; j <= 72 && n < cap; ++j, ++n) {
      double t = 2.0 * BW_PI * j / 72;
      u[n] = o->pos_m[a] + o->radius_m * cos(t);
      v[n] = o->pos_m[b] + o->radius_m * sin(t);
    }
    return n;
  }
  /* the 12 edges as one polyline with repeats: corners c(i) = pos + R (s .* half) */
  static const int path[] = {0, 1, 3, 2, 0, 4, 5, 7, 6, 4, 5, 1, 3, 7, 6, 2};
  for (int j = 0; j < (int)(sizeof path / sizeof path[0]) && n < cap; ++j, ++n) {
    int c = path[j];
    double q[3];
    for (int r = 0; r < 3; ++r) {
      q[r] = o->pos_m[r];
      for (int k = 0; k < 3; ++k) q[r] += o->rot[3 * r + k] * ((c >> k & 1) ? 1 : -1) * o->half_m[k];
    }
    u[n] = q[a], v[n] = q[b];
  }
  return n;
}

bw_status bw_plan_plots(const char *dir, const char *stem, const char *title,
                        const bw_plan_def *d, const double *px, const double *py,
                        const double *pz, int np, const double *ex, const double *ey,
                        const double *ez, int ne, char *err, size_t errlen) {
  static const struct {
    const char *name, *xl, *yl;
    int a, b;
  } views[3] = {{"top", "x (mm)", "y (mm)", 0, 1},
                {"side", "x (mm)", "z (mm)", 0, 2},
                {"front", "y (mm)", "z (mm)", 1, 2}};
  int cap = np + ne + 8 + d->nobstacle * 80;
  double *buf = malloc(sizeof(double) * 2 * (size_t)cap);
  if (!buf) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  bw_status st = BW_OK;
  for (int v = 0; v < 3 && st == BW_OK; ++v) {
    const double *src[3][3] = {{px, py, pz}, {ex, ey, ez}, {NULL, NULL, NULL}};
    bw_series sr[4 + BW_MAX_OBSTACLES];
    int ns = 0, at = 0;
    double *u = buf, *w = buf + cap;
    for (int k = 0; k < 2; ++k) {
      int n = k ? ne : np;
      if (n <= 0) continue;
      for (int i = 0; i < n; ++i) u[at + i] = 1e3 * src[k][views[v].a][i], w[at + i] = 1e3 * src[k][views[v].b][i];
      sr[ns++] = (bw_series){u + at, w + at, n, k ? "executed (co-simulation)" : "planned (reduced model)",
                             k ? 1 : 9, k ? 0 : 2};
      at += n;
    }
    /* the target and the start */
    u[at] = 1e3 * d->target_m[views[v].a], w[at] = 1e3 * d->target_m[views[v].b];
    sr[ns++] = (bw_series){u + at, w + at, 1, "target", 3, 1};
    at += 1;
    for (int k = 0; k < d->nobstacle; ++k) {
      int n = outline(&d->obstacle[k], views[v].a, views[v].b, u + at, w + at, 80);
      for (int i = 0; i < n; ++i) u[at + i] *= 1e3, w[at + i] *= 1e3;
      sr[ns++] = (bw_series){u + at, w + at, n, k == 0 ? "obstacles" : NULL, 15, 0};
      at += n;
    }
    char path[1200], file[128], t[320];
    snprintf(file, sizeof file, "%s_%s.png", stem, views[v].name);
    snprintf(t, sizeof t, "%s (%s)", title, views[v].name);
    bw_path_join(path, sizeof path, dir, file);
    bw_plot_def pd = {t, views[v].xl, views[v].yl, 1, 0, 0, 0};
    st = bw_plot_lines(path, &pd, sr, ns, err, errlen);
  }
  if (st == BW_OK) {
    double *m = buf;
    bw_series3 s3[3 + BW_MAX_OBSTACLES];
    int ns = 0, at = 0;
    double *x3 = malloc(sizeof(double) * 3 * (size_t)cap);
    if (!x3) {
      free(buf);
      return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    }
    (void)m;
    double *y3 = x3 + cap, *z3 = y3 + cap;
    for (int k = 0; k < 2; ++k) {
      int n = k ? ne : np;
      const double *sx = k ? ex : px, *sy = k ? ey : py, *sz = k ? ez : pz;
      if (n <= 0) continue;
      for (int i = 0; i < n; ++i) x3[at + i] = 1e3 * sx[i], y3[at + i] = 1e3 * sy[i], z3[at + i] = 1e3 * sz[i];
      s3[ns++] = (bw_series3){x3 + at, y3 + at, z3 + at, n, k ? "executed" : "planned", k ? 1 : 9, 0};
      at += n;
    }
    x3[at] = 1e3 * d->target_m[0], y3[at] = 1e3 * d->target_m[1], z3[at] = 1e3 * d->target_m[2];
    s3[ns++] = (bw_series3){x3 + at, y3 + at, z3 + at, 1, "target", 3, 1};
    at += 1;
    for (int k = 0; k < d->nobstacle; ++k) {
      /* the box's edges or the sphere's equator and meridian */
      int n = 0;
      const bw_plan_obstacle *o = &d->obstacle[k];
      if (o->shape == BW_PLAN_SPHERE) {
        for (int j = 0; j <= 72; ++j, ++n) {
          double t = 2.0 * BW_PI * j / 72;
          x3[at + n] = 1e3 * (o->pos_m[0] + o->radius_m * cos(t));
          y3[at + n] = 1e3 * (o->pos_m[1] + o->radius_m * sin(t));
          z3[at + n] = 1e3 * o->pos_m[2];
        }
      } else {
        static const int path[] = {0, 1, 3, 2, 0, 4, 5, 7, 6, 4, 5, 1, 3, 7, 6, 2};
        for (int j = 0; j < 16; ++j, ++n) {
          int c = path[j];
          double q[3];
          for (int r = 0; r < 3; ++r) {
            q[r] = o->pos_m[r];
            for (int kk = 0; kk < 3; ++kk) q[r] += o->rot[3 * r + kk] * ((c >> kk & 1) ? 1 : -1) * o->half_m[kk];
          }
          x3[at + n] = 1e3 * q[0], y3[at + n] = 1e3 * q[1], z3[at + n] = 1e3 * q[2];
        }
      }
      s3[ns++] = (bw_series3){x3 + at, y3 + at, z3 + at, n, k == 0 ? "obstacles" : NULL, 15, 0};
      at += n;
    }
    char path[1200], file[128], t[320];
    snprintf(file, sizeof file, "%s_3d.png", stem);
    snprintf(t, sizeof t, "%s (3D)", title);
    bw_path_join(path, sizeof path, dir, file);
    bw_plot_def pd = {t, "x (mm)", "y (mm)", 1, 0, 0, 0};
    st = bw_plot_lines3d(path, &pd, "z (mm)", s3, ns, 30.0, -60.0, err, errlen);
    free(x3);
  }
  free(buf);
  return st;
}

cJSON *bw_plan_json(const bw_plan_def *d, const bw_plan_result *r) {
  static const char *outcome[] = {"reached", "outside_reachable_set", "blocked", "not_found"};
  cJSON *p = cJSON_CreateObject();
  cJSON_AddStringToObject(p, "outcome", outcome[r->outcome]);
  cJSON_AddStringToObject(p, "why", r->why);
  cJSON *t = cJSON_AddArrayToObject(p, "target_m");
  for (int i = 0; i < 3; ++i) cJSON_AddItemToArray(t, cJSON_CreateNumber(d->target_m[i]));
  bw_json_num(p, "tol_m", d->tol_m);
  cJSON_AddStringToObject(p, "method",
                          d->row ? "A* over a lattice of duty-cycled arcs of the pose-dependent "
                                   "needle model (the pose table: the balance at the pose the path "
                                   "is at), cost = distance slid"
                                 : "A* over a lattice of duty-cycled arcs of the tabulated needle "
                                   "model (start-pose turn table), cost = distance slid");
  cJSON_AddStringToObject(p, "model", d->row ? "pose" : "table");
  cJSON_AddStringToObject(p, "minimises", "distance slid forward (the path length along the axis)");
  bw_json_num(p, "length_m", r->length_m);
  bw_json_num(p, "duration_s", r->duration_s);
  bw_json_num(p, "miss_m", r->outcome == BW_PLAN_REACHED ? r->miss_m : NAN);
  cJSON *arcs = cJSON_AddArrayToObject(p, "arcs");
  for (int i = 0; i < r->narc; ++i) {
    cJSON *a = cJSON_CreateObject();
    bw_json_num(a, "roll_deg", r->arc[i].psi_rad / BW_DEG);
    bw_json_num(a, "duty", r->arc[i].duty);
    bw_json_num(a, "length_m", r->arc[i].length_m);
    cJSON_AddItemToArray(arcs, a);
  }
  cJSON *c = cJSON_AddObjectToObject(p, "search");
  cJSON_AddNumberToObject(c, "expansions", (double)r->nodes);
  cJSON_AddNumberToObject(c, "primitives", (double)r->primitives);
  bw_json_num(c, "step_m", d->step_m);
  cJSON_AddNumberToObject(c, "rolls", d->npsi);
  cJSON_AddNumberToObject(c, "duty_cycles", d->nduty);
  bw_json_num(c, "cell_m", d->cell_m);
  bw_json_num(c, "cell_deg", d->cell_rad / BW_DEG);
  bw_json_num(c, "wall_time_s", r->wall_s);
  return p;
}

int bw_cmd_plan(const bw_cli_command *cmd, const bw_cli_opts *o) {
  (void)cmd;
  bw_spec s;
  int rc = bw_cli_load_spec(o, &s);
  if (rc) return rc;
  if ((rc = bw_cli_target(o, &s, "plan"))) return rc;
  char err[2048], dir[1024], path[1200];
  bw_target_setup *x = malloc(sizeof *x);
  if (!x) return fail(BW_ENOMEM, "out of memory");
  bw_status st = bw_target_setup_make(&s, x, err, sizeof err);
  bw_plan_result r;
  if (st == BW_OK) st = bw_target_plan(x, &x->def, &r, err, sizeof err);
  if (st != BW_OK) {
    bw_target_setup_release(x);
    free(x);
    return fail(st, err);
  }
  long cells;
  double cell_s;
  bw_target_setup_cells(x, &cells, &cell_s);
  bw_cli_save_cells(&s, x->grid); /* the cells solved, for the next command */
  if (r.outcome != BW_PLAN_REACHED) {
    fprintf(stderr, "burrow plan: target (%g, %g, %g) m refused: %s\n", s.target.position_m[0],
            s.target.position_m[1], s.target.position_m[2], r.why);
    bw_target_setup_release(x);
    free(x);
    return 2;
  }
  if ((rc = bw_cli_out_dir(o, &s, dir, sizeof dir))) {
    bw_target_setup_release(x);
    free(x);
    return rc;
  }
  int cap = (int)ceil(r.length_m / 0.002) + 4 + 2 * r.narc;
  double *pts = malloc(sizeof(double) * 4 * (size_t)cap);
  int np = pts ? plan_points(&x->def, &r, cap, pts, pts + cap, pts + 2 * cap, pts + 3 * cap) : 0;
  if (!pts || np == 0) st = bw_errorf(BW_ENOMEM, err, sizeof err, "out of memory");
  cJSON *root = cJSON_CreateObject();
  char name[256];
  bw_spec_name(&s, name, sizeof name);
  cJSON_AddStringToObject(root, "scenario", name);
  cJSON_AddItemToObject(root, "plan", bw_plan_json(&x->def, &r));
  bw_json_num(root, "turn_table_wall_time_s", x->table_s);
  if (x->grid) {
    /* the pose table's cells the search solved (inside the plan's wall time) */
    cJSON *pt = cJSON_AddObjectToObject(root, "pose_table");
    cJSON_AddNumberToObject(pt, "cells_solved", (double)cells);
    bw_json_num(pt, "wall_time_s", cell_s);
    bw_json_num(pt, "search_wall_time_s", r.wall_s - cell_s);
  }
  cJSON_AddItemToObject(root, "resolved_scenario", bw_spec_to_json(&s));
  bw_path_join(path, sizeof path, dir, "plan.json");
  if (st == BW_OK) st = bw_json_write(root, path, err, sizeof err);
  cJSON_Delete(root);
  if (st == BW_OK) {
    bw_outfile f;
    bw_path_join(path, sizeof path, dir, "plan.csv");
    if ((st = bw_outfile_open(&f, path, err, sizeof err)) == BW_OK) {
      fputs("slid_m,nose_x_m,nose_y_m,nose_z_m\n", f.fp);
      for (int i = 0; i < np; ++i)
        fprintf(f.fp, "%.9g,%.9g,%.9g,%.9g\n", pts[3 * cap + i], pts[i], pts[cap + i], pts[2 * cap + i]);
      st = bw_outfile_commit(&f, err, sizeof err);
    }
  }
  if (st == BW_OK && s.output.plots) {
    char title[320];
    snprintf(title, sizeof title, "%s: plan to (%.0f, %.0f, %.0f) mm", name, 1e3 * s.target.position_m[0],
             1e3 * s.target.position_m[1], 1e3 * s.target.position_m[2]);
    st = bw_plan_plots(dir, "plan", title, &x->def, pts, pts + cap, pts + 2 * cap, np, NULL, NULL,
                       NULL, 0, err, sizeof err);
  }
  free(pts);
  if (st != BW_OK) {
    bw_target_setup_release(x);
    free(x);
    return fail(st, err);
  }
  if (!o->quiet) {
    printf("%s: %s\n", name, r.why);
    for (int i = 0; i < r.narc; ++i)
      printf("  arc %d: roll %6.1f deg, duty %.2f, %7.1f mm slid\n", i + 1, r.arc[i].psi_rad / BW_DEG,
             r.arc[i].duty, 1e3 * r.arc[i].length_m);
    printf("  %.1f mm slid in about %.1f s; planned in %.3f s (%ld expansions), turn table %.3f s\n",
           1e3 * r.length_m, r.duration_s, r.wall_s, r.nodes, x->table_s);
    if (x->grid)
      printf("  on the pose table: %ld cells solved in %.2f s of the plan's, the search %.3f s\n",
             cells, cell_s, r.wall_s - cell_s);
    printf("results: %s/{plan.json, plan.csv, plan_{top,side,front,3d}.png}\n", dir);
  }
  bw_target_setup_release(x);
  free(x);
  return 0;
}
