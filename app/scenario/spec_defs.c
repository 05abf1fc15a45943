/* app/scenario/spec_defs.c — the one scenario -> defs translation (spec_defs.h) */
#define _POSIX_C_SOURCE 200809L
#include "spec_defs.h"
#include "version.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>



void bw_spec_masses(const bw_spec *s, double *shell_kg, double *inner_kg) {
  /* robot.masses picks Table II's values; a key set explicitly wins */
  bw_thrust_paper_masses((bw_thrust_masses)s->robot.masses, shell_kg, inner_kg);
  if (s->set[bw_key_find("robot", "shell_mass_kg")]) *shell_kg = s->robot.shell_mass_kg;
  if (s->set[bw_key_find("robot", "inner_mass_kg")]) *inner_kg = s->robot.inner_mass_kg;
}

bw_status bw_spec_solenoid_def(const bw_spec *s, bw_solenoid_def *d, char *err, size_t errlen) {
  *d = bw_solenoid_default();
  d->fmax_n = s->actuator.fmax_n;
  d->coeff_n_m = s->actuator.solenoid_coeff_n_m;
  d->freq_hz = s->actuator.freq_hz;
  d->duty = s->actuator.duty;
  d->saturate = s->actuator.saturate;
  d->softening = s->actuator.eq7_sign ? 1 : 0;
  d->volts = s->actuator.volts;
  d->newtons_per_volt = s->actuator.newtons_per_volt;
  /* volts_table: "V:N, V:N, ..." */
  const char *p = s->actuator.volts_table;
  while (*p) {
    while (isspace((unsigned char)*p) || *p == ',') ++p;
    if (!*p) break;
    if (d->table_n == BW_SOLENOID_TABLE_MAX)
      return bw_spec_key_error(s, "actuator", "volts_table", err, errlen, "at most %d points",
                               BW_SOLENOID_TABLE_MAX);
    char *end;
    double v = strtod(p, &end);
    if (end == p || *end != ':')
      return bw_spec_key_error(s, "actuator", "volts_table", err, errlen,
                               "point %d: expected \"volts:newtons\"", d->table_n + 1);
    p = end + 1;
    double f = strtod(p, &end);
    if (end == p)
      return bw_spec_key_error(s, "actuator", "volts_table", err, errlen,
                               "point %d: expected \"volts:newtons\"", d->table_n + 1);
    p = end;
    while (isspace((unsigned char)*p)) ++p;
    if (*p && *p != ',')
      return bw_spec_key_error(s, "actuator", "volts_table", err, errlen,
                               "expected ',' between points (after point %d)", d->table_n + 1);
    d->table_volts[d->table_n] = v;
    d->table_fmax_n[d->table_n] = f;
    ++d->table_n;
  }
  char msg[512];
  if (bw_solenoid_check(d, msg, sizeof msg) != BW_OK)
    return bw_spec_key_error(s, "actuator", d->table_n ? "volts_table" : "volts", err, errlen, "%s",
                             msg);
  return BW_OK;
}

/* the rft axial resistance of the robot (shell + tip as the medium sees them,
 * cosim.mesh_edge_m) at its start pose: forward and backward, N */
/* R = Rz(yaw) Ry(pitch) Rx(roll) (rpy in deg) as a (w, x, y, z) quaternion */
static void rpy_quat(const double rpy_deg[3], double q[4]) {
  bw_rpy_to_quat(rpy_deg[0] * BW_DEG, rpy_deg[1] * BW_DEG, rpy_deg[2] * BW_DEG, q);
}

static bw_status spec_robot_mesh_at(const bw_spec *s, const char *sec, bw_mesh *out, char *err,
                                    size_t errlen);

static bw_status spec_rft_axial(const bw_spec *s, double *fwd, double *back, char *err,
                                size_t errlen) {
  bw_medium med;
  bw_status st = bw_spec_medium(s, &med, err, errlen);
  if (st != BW_OK) return st;
  bw_mesh mesh;
  if ((st = spec_robot_mesh_at(s, "cosim", &mesh, err, errlen)) != BW_OK) return st;
  bw_medium_work w;
  if ((st = bw_medium_work_init(&w, &mesh, err, errlen)) != BW_OK) {
    bw_mesh_free(&mesh);
    return st;
  }
  double pos[3], q[4];
  bw_spec_start_pose(s, pos, q);
  bw_pose pose;
  st = bw_pose_from_quat(&pose, pos, q, err, errlen);
  for (int sg = 0; sg < 2 && st == BW_OK; ++sg) {
    bw_twist tw = {{0, 0, 0}, {0, 0, 0}};
    for (int i = 0; i < 3; ++i) tw.v_m_s[i] = (sg ? -1.0 : 1.0) * pose.rot[3 * i];
    bw_medium_result r;
    st = bw_medium_eval(&med, &mesh, &w, &pose, &tw, pos, NULL, 0, NULL, &r, err, errlen);
    double fa = r.force_n[0] * pose.rot[0] + r.force_n[1] * pose.rot[3] + r.force_n[2] * pose.rot[6];
    if (st == BW_OK) *(sg ? back : fwd) = fmax(sg ? fa : -fa, 0.0);
  }
  bw_medium_work_free(&w);
  bw_mesh_free(&mesh);
  return st;
}

bw_status bw_spec_thrust_def(const bw_spec *s, bw_thrust_def *d, const char **drag_source,
                             char *err, size_t errlen) {
  *d = bw_thrust_default();
  bw_spec_masses(s, &d->shell_mass_kg, &d->inner_mass_kg);
  d->inner_friction = s->robot.inner_friction;
  d->spring_n_m = s->robot.spring_n_m;
  d->impact_spring_n_m = s->robot.impact_spring_n_m;
  d->impact_gap_m = s->robot.impact_gap_m;
  d->stop_side = s->robot.stop_side == BW_STOP_FRONT ? BW_THRUST_STOP_FRONT : BW_THRUST_STOP_REAR;
  d->eq7_sign = s->actuator.eq7_sign ? BW_THRUST_EQ7_SOFTENING : BW_THRUST_EQ7_AS_PRINTED;
  d->table = s->reduced.table_i ? BW_THRUST_TABLE_AS_PRINTED : BW_THRUST_TABLE_CONSISTENT;
  bw_solenoid_def sol;
  bw_status st = bw_spec_solenoid_def(s, &sol, err, errlen);
  if (st != BW_OK) return st;
  d->freq_hz = s->actuator.freq_hz;
  d->fmax_n = bw_solenoid_fmax(&sol); /* the robot's solenoid: volts through its map or table */
  d->duty = s->actuator.duty;
  d->solenoid_coeff_n_m = s->actuator.solenoid_coeff_n_m;
  d->saturate = s->actuator.saturate;
  d->gravity_m_s2 = s->medium.gravity_m_s2;
  /* the paper's f1: the medium law's axial resistance at the robot's depth */
  double f1 = bw_thrust_cylinder_drag(s->medium.friction, s->medium.gamma,
                                      s->medium.density_kg_m3, s->medium.gravity_m_s2,
                                      s->robot.depth_m, s->robot.radius_m, s->robot.length_m);
  const char *src = "paper law, buried flat-ended cylinder (closed form)";
  double fb = f1;
  if (s->medium.law == BW_LAW_RFT &&
      (isnan(s->reduced.drag_fwd_n) || isnan(s->reduced.drag_back_n))) {
    /* under rft: the co-simulation's axial resistance, the law on the robot's
     * surface (as the medium sees it, at cosim.mesh_edge_m) at its start
     * pose, moving along its axis each way */
    bw_status st = spec_rft_axial(s, &f1, &fb, err, errlen);
    if (st != BW_OK) return st;
    src = "rft law on the robot's surface at its start pose (as the co-simulation)";
  }
  d->drag_fwd_n = isnan(s->reduced.drag_fwd_n) ? f1 : s->reduced.drag_fwd_n;
  d->drag_back_n = isnan(s->reduced.drag_back_n) ? fb : s->reduced.drag_back_n;
  if (!isnan(s->reduced.drag_fwd_n) || !isnan(s->reduced.drag_back_n)) src = "scenario (reduced.drag_*)";
  if (drag_source) *drag_source = src;
  if (d->duty >= 1.0)
    return bw_spec_key_error(s, "actuator", "duty", err, errlen,
                             "the thrust model needs a duty below 1 (a square wave with an off phase)");
  return bw_thrust_validate(d, err, errlen);
}

bw_status bw_spec_medium(const bw_spec *s, bw_medium *m, char *err, size_t errlen) {
  bw_medium_def d = bw_medium_default();
  /* medium.law's choices are listed in bw_medium_law order */
  char law[32];
  bw_spec_format_key(s, bw_key_find("medium", "law"), law, sizeof law);
  bw_status st = bw_medium_law_parse(law, &d.law, err, errlen);
  if (st != BW_OK) return st;
  d.gravity_m_s2 = s->medium.gravity_m_s2;
  d.surface_z_m = s->medium.surface_z_m;
  d.density_kg_m3 = s->medium.density_kg_m3;
  d.gamma = s->medium.gamma;
  d.friction = s->medium.friction;
  if (!isnan(s->medium.rft_zeta)) d.rft_zeta = s->medium.rft_zeta;
  d.rft_weights = s->medium.rft_weights ? BW_RFT_FITTED : BW_RFT_SUPERPOSE;
  d.rft_smooth_rad = s->medium.rft_smooth_deg * BW_DEG;
  d.rft_alpha_y = s->medium.rft_alpha_y;
  d.rft_overburden = s->medium.rft_overburden;
  d.rft_overburden_nz = s->medium.rft_overburden_nz;
  /* alpha_x, alpha_z: Li's, or fitted to a plate table */
  if (strcmp(s->medium.rft_coefficients, "li2013") != 0) {
    if (!s->medium.rft_coefficients[0])
      return bw_spec_key_error(s, "medium", "rft_coefficients", err, errlen,
                               "expected li2013 or a coefficient table file");
    bw_rft_table t;
    char msg[512];
    st = bw_rft_table_read(s->medium.rft_coefficients, &t, msg, sizeof msg);
    if (st == BW_OK) st = bw_rft_coeffs_fit(&t, &d.rft_coeffs, NULL, NULL, msg, sizeof msg);
    bw_rft_table_free(&t);
    if (st != BW_OK)
      return bw_spec_key_error(s, "medium", "rft_coefficients", err, errlen, "%s", msg);
  }
  d.disturbed_factor = s->medium.disturbed_factor;
  /* layers: "top_depth:density:gamma:friction:zeta, ..." */
  const char *p = s->medium.layers;
  while (*p) {
    while (isspace((unsigned char)*p) || *p == ',') ++p;
    if (!*p) break;
    if (d.nlayer == BW_MEDIUM_MAX_LAYERS)
      return bw_spec_key_error(s, "medium", "layers", err, errlen, "at most %d layers",
                               BW_MEDIUM_MAX_LAYERS);
    double v[5];
    for (int k = 0; k < 5; ++k) {
      char *end;
      v[k] = strtod(p, &end);
      if (end == p || !isfinite(v[k]))
        return bw_spec_key_error(s, "medium", "layers", err, errlen,
                                 "layer %d: expected top_depth:density:gamma:friction:zeta",
                                 d.nlayer + 1);
      p = end;
      while (isspace((unsigned char)*p)) ++p;
      if (k < 4) {
        if (*p != ':')
          return bw_spec_key_error(s, "medium", "layers", err, errlen,
                                   "layer %d: expected 5 numbers separated by ':'", d.nlayer + 1);
        ++p;
      }
    }
    bw_medium_layer *L = &d.layer[d.nlayer++];
    L->top_depth_m = v[0];
    L->density_kg_m3 = v[1];
    L->gamma = v[2];
    L->friction = v[3];
    L->rft_zeta = v[4];
  }
  char msg[1024];
  st = bw_medium_init(m, &d, msg, sizeof msg);
  if (st != BW_OK) {
    /* the medium names its field ("medium.gravity_m_s2 = 0: ..."): blame that
     * key when it is one; else the layers or the law */
    const char *blame = d.nlayer ? "layers" : "law";
    char field[64];
    if (sscanf(msg, "medium.%63[a-z0-9_]", field) == 1 && bw_key_find("medium", field) >= 0)
      blame = field;
    return bw_spec_key_error(s, "medium", blame, err, errlen, "%s", msg);
  }
  return BW_OK;
}

bw_status bw_spec_geometry(const bw_spec *s, bw_robot_geometry_def *g, char *err, size_t errlen) {
  *g = bw_robot_geometry_default();
  g->radius_m = s->robot.radius_m;
  g->length_m = s->robot.length_m;
  g->bevel_angle_rad = s->robot.bevel_deg * BW_DEG;
  g->tip_collar_m = s->robot.tip_collar_m;
  g->mesh_edge_m = s->robot.mesh_edge_m;
  g->fin_length_m = s->robot.fin_length_m;
  g->fin_width_m = s->robot.fin_width_m;
  g->fin_thickness_m = s->robot.fin_thickness_m;
  char msg[1024];
  if (bw_robot_geometry_check(g, msg, sizeof msg) != BW_OK) {
    /* blame the key behind the field the check names ("robot geometry:
     * FIELD = ..."); a tip longer than the robot is the bevel's doing when
     * the bevel alone is that long, else the collar's */
    static const char *fields[][2] = {{"radius_m", "radius_m"},         {"length_m", "length_m"},
                                      {"bevel_angle_rad", "bevel_deg"}, {"tip_collar_m", "tip_collar_m"},
                                      {"mesh_edge_m", "mesh_edge_m"},   {"fin_length_m", "fin_length_m"},
                                      {"fin_width_m", "fin_width_m"},   {"fin_thickness_m", "fin_thickness_m"}};
    const char *blame = "length_m";
    const char *f = strstr(msg, "robot geometry: ");
    f = f ? f + strlen("robot geometry: ") : msg;
    if (strncmp(f, "tip ", 4) == 0) {
      bw_robot_dims dm = bw_robot_geometry_dims(g);
      blame = dm.bevel_len_m >= g->length_m ? "bevel_deg" : "tip_collar_m";
    } else {
      for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        size_t l = strlen(fields[i][0]);
        if (strncmp(f, fields[i][0], l) == 0 && f[l] == ' ') blame = fields[i][1];
      }
    }
    return bw_spec_key_error(s, "robot", blame, err, errlen, "%s", msg);
  }
  return BW_OK;
}

/* the robot's surface as the medium sees it, at sec.mesh_edge_m ("robot"
 * or "cosim"), after its memory is estimated */
static bw_status spec_robot_mesh_at(const bw_spec *s, const char *sec, bw_mesh *out, char *err,
                                    size_t errlen) {
  char msg[1200];
  if (s->robot.tip_mesh[0] && !s->robot.mesh[0])
    return bw_spec_key_error(s, "robot", "tip_mesh", err, errlen, "needs robot.mesh for the shell");
  bw_robot_def d = bw_robot_default();
  bw_status st = bw_spec_geometry(s, &d.geometry, err, errlen);
  if (st != BW_OK) return st;
  if ((st = bw_spec_check_mesh_budget(s, sec, err, errlen)) != BW_OK) return st;
  if (strcmp(sec, "cosim") == 0) d.geometry.mesh_edge_m = s->cosim.mesh_edge_m;
  d.mesh_path = s->robot.mesh[0] ? s->robot.mesh : NULL;
  d.tip_mesh_path = s->robot.tip_mesh[0] ? s->robot.tip_mesh : NULL;
  d.mesh_scale_m_per_unit = s->robot.mesh_scale;
  int bad = 0;
  st = bw_robot_medium_mesh(&d, out, &bad, msg, sizeof msg);
  if (st != BW_OK && bad)
    return bw_spec_key_error(s, "robot", bad == 1 ? "mesh" : "tip_mesh", err, errlen, "%s", msg), st;
  /* the parametric surface: its edge length is the key behind a failure */
  if (st != BW_OK && !d.mesh_path)
    return bw_spec_key_error(s, sec, "mesh_edge_m", err, errlen, "%s", msg);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "%s", msg);
  return BW_OK;
}

bw_status bw_spec_robot_mesh(const bw_spec *s, bw_mesh *out, char *err, size_t errlen) {
  return spec_robot_mesh_at(s, "robot", out, err, errlen);
}

void bw_spec_container(const bw_spec *s, bw_engine_container_def *c) {
  *c = bw_engine_default().container;
  c->enabled = s->container.enabled;
  memcpy(c->size_m, s->container.size_m, sizeof c->size_m);
  c->top_m[0] = 0;
  c->top_m[1] = 0;
  c->top_m[2] = s->medium.surface_z_m;
  c->mu = s->container.friction;
}

/* "x,y,z; x,y,z; ..." -> points; returns the count or -1 */
static int parse_points(const char *text, double *pts, int cap) {
  int n = 0;
  const char *p = text;
  while (*p) {
    while (isspace((unsigned char)*p) || *p == ';') ++p;
    if (!*p) break;
    if (n == cap) return -1;
    for (int k = 0; k < 3; ++k) {
      char *end;
      pts[3 * n + k] = strtod(p, &end);
      if (end == p || !isfinite(pts[3 * n + k])) return -1;
      p = end;
      while (isspace((unsigned char)*p)) ++p;
      if (k < 2) {
        if (*p != ',') return -1;
        ++p;
      }
    }
    while (isspace((unsigned char)*p)) ++p;
    if (*p && *p != ';') return -1;
    ++n;
  }
  return n;
}

/* obstacle i of s as an engine def (hull points into pts, 3 x 256) */
static bw_status obstacle_def(const bw_spec *s, int i, bw_engine_obstacle_def *d, double *pts,
                              char *err, size_t errlen) {
  static const bw_engine_shape_type types[] = {BW_ENGINE_SHAPE_BOX, BW_ENGINE_SHAPE_SPHERE,
                                               BW_ENGINE_SHAPE_HULL};
  const bw_obstacle_spec *o = &s->obstacle[i];
  const char *file = o->file > 0 ? s->files[o->file - 1] : "--set";
  int pline = o->key_line[5] > 0 ? o->key_line[5] : o->line; /* points_m's own line */
  *d = bw_engine_obstacle_default(types[o->type]);
  d->name = o->name;
  d->mu = o->friction;
  memcpy(d->shape.pos_m, o->center_m, sizeof d->shape.pos_m);
  rpy_quat(o->rpy_deg, d->shape.quat);
  memcpy(d->shape.sides_m, o->size_m, sizeof d->shape.sides_m);
  d->shape.radius_m = o->radius_m;
  if (o->type == BW_OBST_HULL) {
    int n = parse_points(o->points_m, pts, 256);
    if (n < 4)
      return bw_errorf(BW_EINPUT, err, errlen,
                       "%s:%d: obstacle.%s.points_m = %s: expected at least 4 points \"x,y,z; x,y,z; ...\" "
                       "(at most 256)", file, pline, o->name, o->points_m);
    d->shape.points_m = pts;
    d->shape.npoints = n;
  }
  return BW_OK;
}

bw_status bw_spec_plan_obstacles(const bw_spec *s, bw_plan_obstacle *out, char *err,
                                 size_t errlen) {
  for (int i = 0; i < s->nobstacle; ++i) {
    bw_engine_obstacle_def d;
    double pts[3 * 256];
    bw_status st = obstacle_def(s, i, &d, pts, err, errlen);
    if (st != BW_OK) return st;
    bw_plan_obstacle *o = &out[i];
    memset(o, 0, sizeof *o);
    o->name = s->obstacle[i].name;
    bw_needle_quat_to_mat(d.shape.quat, o->rot);
    memcpy(o->pos_m, d.shape.pos_m, sizeof o->pos_m);
    if (d.shape.type == BW_ENGINE_SHAPE_SPHERE) {
      o->shape = BW_PLAN_SPHERE;
      o->radius_m = d.shape.radius_m;
    } else if (d.shape.type == BW_ENGINE_SHAPE_BOX) {
      o->shape = BW_PLAN_BOX;
      for (int k = 0; k < 3; ++k) o->half_m[k] = 0.5 * d.shape.sides_m[k];
    } else {
      /* a hull: its bounding box in its own frame (the planner keeps clear
       * of at least the hull) */
      double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      for (int j = 0; j < d.shape.npoints; ++j)
        for (int k = 0; k < 3; ++k) lo[k] = fmin(lo[k], pts[3 * j + k]), hi[k] = fmax(hi[k], pts[3 * j + k]);
      o->shape = BW_PLAN_BOX;
      for (int k = 0; k < 3; ++k) {
        double c = 0.5 * (lo[k] + hi[k]);
        o->half_m[k] = 0.5 * (hi[k] - lo[k]);
        for (int r = 0; r < 3; ++r) o->pos_m[r] += o->rot[3 * r + k] * c;
      }
    }
  }
  return BW_OK;
}

/* the engine refused obstacle i of s with msg */
static bw_status obstacle_error(const bw_spec *s, int i, const char *msg, char *err,
                                size_t errlen) {
  const bw_obstacle_spec *o = &s->obstacle[i];
  const char *file = o->file > 0 ? s->files[o->file - 1] : "--set";
  return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: [obstacle.%s]: %s", file, o->line, o->name, msg);
}

bw_status bw_spec_add_obstacles(const bw_spec *s, bw_engine *e, char *err, size_t errlen) {
  for (int i = 0; i < s->nobstacle; ++i) {
    bw_engine_obstacle_def d;
    double pts[3 * 256];
    bw_status st = obstacle_def(s, i, &d, pts, err, errlen);
    if (st != BW_OK) return st;
    bw_engine_obstacle h;
    char msg[1024];
    if (bw_engine_obstacle_create(e, &d, &h, msg, sizeof msg) != BW_OK)
      return obstacle_error(s, i, msg, err, errlen);
  }
  return BW_OK;
}

bw_status bw_spec_roll_schedule(const bw_spec *s, bw_kin_point *pts, int cap, int *n, char *err,
                                size_t errlen) {
  *n = 0;
  const char *p = s->steering.schedule;
  while (isspace((unsigned char)*p)) ++p;
  if (!*p) {
    pts[0].t_s = 0;
    pts[0].value = s->steering.roll_deg * BW_DEG;
    *n = 1;
    return BW_OK;
  }
  while (*p) {
    char *end;
    double t = strtod(p, &end);
    if (end == p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no time)", *n + 1);
    p = end;
    while (isspace((unsigned char)*p)) ++p;
    if (*p != ':')
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no ':')", *n + 1);
    ++p;
    double a = strtod(p, &end);
    if (end == p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected \"time_s:angle_deg, ...\" (entry %d has no angle)", *n + 1);
    p = end;
    while (isspace((unsigned char)*p)) ++p;
    if (*p == ',') ++p;
    else if (*p)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "expected ',' between entries (after entry %d)", *n + 1);
    while (isspace((unsigned char)*p)) ++p;
    if (!isfinite(t) || !isfinite(a) || t < 0)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "entry %d: times must be finite and >= 0, angles finite", *n + 1);
    if (*n > 0 && !(t > pts[*n - 1].t_s))
      return bw_spec_key_error(s, "steering", "schedule", err, errlen,
                               "entry %d: times must increase", *n + 1);
    if (*n == cap)
      return bw_spec_key_error(s, "steering", "schedule", err, errlen, "more than %d entries", cap);
    pts[*n].t_s = t;
    pts[*n].value = a * BW_DEG;
    ++*n;
  }
  return BW_OK;
}

/* steering.spin_deg_s / spin_period_s / spin_period_m / spin_duty as the
 * roll's mode */
static bw_status spec_roll_mode(const bw_spec *s, bw_roll_def *roll, char *err, size_t errlen) {
  if (s->steering.spin_period_m > 0 && s->steering.spin_period_s > 0)
    return bw_spec_key_error(s, "steering", "spin_period_m", err, errlen,
                             "a duty cycle counts time (steering.spin_period_s) or distance "
                             "(steering.spin_period_m), not both");
  const char *period = s->steering.spin_period_m > 0 ? "spin_period_m" : "spin_period_s";
  if ((s->steering.spin_period_s > 0 || s->steering.spin_period_m > 0) &&
      s->steering.spin_deg_s != 0)
    return bw_spec_key_error(s, "steering", period, err, errlen,
                             "duty-cycled spinning and steering.spin_deg_s exclude each other");
  if (s->steering.spin_period_s > 0 || s->steering.spin_period_m > 0) {
    roll->mode = BW_NEEDLE_ROLL_DUTY;
    if (s->steering.spin_period_m > 0) {
      roll->duty_basis = BW_NEEDLE_DUTY_DISTANCE;
      roll->duty_period_m = s->steering.spin_period_m;
    } else {
      roll->duty_period_s = s->steering.spin_period_s;
    }
    roll->duty = s->steering.spin_duty;
  } else if (s->steering.spin_deg_s != 0) {
    roll->mode = BW_NEEDLE_ROLL_SPIN;
    roll->spin_rate_rad_s = s->steering.spin_deg_s * BW_DEG;
  }
  return BW_OK;
}

bw_status bw_spec_needle_def(const bw_spec *s, double speed_m_s, bw_needle_def *d, char *err,
                             size_t errlen) {
  *d = bw_needle_default();
  d->curvature_per_m = tan(s->steering.phi0_deg * BW_DEG) / s->robot.constraint_length_m;
  d->speed_m_s = speed_m_s;
  bw_spec_start_pose(s, d->pos0_m, d->quat0);
  bw_roll_def roll = bw_roll_default();
  bw_status st = spec_roll_mode(s, &roll, err, errlen);
  if (st != BW_OK) return st;
  bw_roll_to_needle(&roll, d);
  return BW_OK;
}

static bw_status def_part_error(const bw_spec *s, bw_status st, bw_cosim_def_part part, int index,
                                const char *msg, char *err, size_t errlen);

bw_status bw_spec_turn_table(const bw_spec *s, bw_needle_twist *rows, int cap, int *n, char *err,
                             size_t errlen) {
  *n = 0;
  if (s->medium.law != BW_LAW_RFT)
    return bw_spec_key_error(s, "medium", "law", err, errlen,
                             "reduced.kinematics = table needs rft (the paper law does not steer)");
  double step = s->reduced.table_step_deg;
  int m = (int)floor(360.0 / step - 1e-9) + 1;
  if (m > cap) return bw_spec_key_error(s, "reduced", "table_step_deg", err, errlen, "more than %d rows", cap);
  /* the rows' co-simulations are evaluated at their start pose only: their
   * budget (the same for every row) refuses the first */
  char msg[1024] = "";
  bw_status st = bw_spec_check_budget(s, 0, msg, sizeof msg);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "turn table row at psi = 0 deg: %s", msg);
  bw_turn_table_def t = bw_turn_table_default();
  t.step_deg = step;
  /* the thrust model over the run's cycles, as the reduced pipeline runs it */
  if ((st = bw_spec_thrust_def(s, &t.thrust, NULL, err, errlen)) != BW_OK) return st;
  bw_reduced_cycles(s->sim.duration_s, t.thrust.freq_hz, s->sim.skip_cycles, &t.run.cycles,
                    &t.run.skip_cycles);
  t.fixed_drag_fwd = !isnan(s->reduced.drag_fwd_n);
  t.fixed_drag_back = !isnan(s->reduced.drag_back_n);
  /* the speeds relative to the thrust model's at the scenario's drag, the
   * reduced pipeline's speed_m_s (the same run): a row's speed times it is
   * the row's own, whatever the schedule's first roll */
  bw_thrust_summary th0;
  if ((st = bw_thrust_run(&t.thrust, &t.run, &th0, err, errlen)) != BW_OK) return st;
  if (!(th0.mean_velocity_m_s > 0))
    return bw_spec_key_error(s, "reduced", "kinematics", err, errlen,
                             "the thrust model does not move forward at the start pose (%g m/s)",
                             th0.mean_velocity_m_s);
  t.speed_ref_m_s = th0.mean_velocity_m_s;
  bw_spec_cosim *x = malloc(sizeof *x);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  if ((st = bw_spec_cosim_def(s, x, err, errlen)) == BW_OK) {
    bw_turn_table_fail f;
    st = bw_cosim_turn_table(&x->def, &t, rows, cap, n, &f, msg, sizeof msg);
    if (st != BW_OK && f.not_forward) {
      bw_spec_key_error(s, "reduced", "kinematics", err, errlen, "%s", msg);
    } else if (st != BW_OK && f.row >= 0 && f.part != BW_COSIM_DEF_NONE) {
      /* the row named before the key that set the refused part */
      char row[64], keyed[1200];
      int nrow = snprintf(row, sizeof row, "turn table row at psi = %g deg: ", f.row * step);
      const char *raw = strncmp(msg, row, (size_t)nrow) == 0 ? msg + nrow : msg;
      def_part_error(s, st, f.part, f.index, raw, keyed, sizeof keyed);
      bw_errorf(st, err, errlen, "%s%s", row, keyed);
    } else if (st != BW_OK) {
      bw_errorf(st, err, errlen, "%s", msg);
    }
  }
  free(x);
  return st;
}

struct bw_spec_pose_cells {
  bw_spec spec;            /* the scenario, without obstacles, schedule or spin */
  bw_thrust_def td;
  bw_thrust_run_opts o;
  int spin;                /* the scenario's tip spins: the cells give the shell's roll */
  double dt_s;             /* the engine's step */
  double spin_deg_s, spin_period_s, spin_period_m; /* the scenario's spin keys */
  /* the shell's roll per metre slid forward at each (pitch, depth) solved */
  int nnode, capnode;
  double (*node)[3];       /* pitch, depth, roll (rad/m) */
  bw_roll_def roll;        /* the scenario's spin, its schedule left out */
  double psi_step_rad;     /* the table's rows */
  double speed_ref_m_s;    /* the grid's speed_ref: the thrust model at the scenario's drag */
  /* the stroke cells (the first stroke's sweep, reduced.pose_strokes =
   * resolved): the grid's nodes, the same alignment and limits */
  double pitch0_rad, pitch_step_rad, depth0_m, depth_step_m;
  int jlo, jhi, klo, khi;  /* nodes at pitch0 + j step, j = -jlo .. jhi; depth likewise */
  long stroke_clamped;     /* stroke rows read at a pose clamped to the nodes */
  int nplane, capplane;
  struct stroke_plane *plane;
  bw_spec *si;             /* scratch for the stroke cells' specs */
  bw_cosim_model *model;   /* the cells' co-simulation model, built once: each cell's run
                              placed on it */
  bw_roll_def roll0;       /* its def's roll, each cell's schedule put in */
  long stroke_cells;       /* stroke cells solved */
  long stroke_above_floor; /* of them, a balance ended above STROKE_FLOOR_N */
  double stroke_solve_s;   /* their wall time, s */
};


/* the robot at pitch (roll 0, yaw 0) with its axis centre at depth and the
 * tip at psi, as a spec */
static void pose_cell_spec(const bw_spec_pose_cells *pc, double psi_rad, double pitch_rad,
                           double depth_m, bw_spec *si) {
  *si = pc->spec;
  si->steering.roll_deg = psi_rad / BW_DEG;
  si->robot.start_rpy_deg[0] = 0.0;
  si->robot.start_rpy_deg[1] = pitch_rad / BW_DEG;
  si->robot.start_rpy_deg[2] = 0.0;
  /* the axis centre (L/2 along (cos p, 0, -sin p)) at depth */
  si->robot.start_position_m[2] =
      si->medium.surface_z_m - depth_m + 0.5 * si->robot.length_m * sin(pitch_rad);
}

/* The shell's roll per metre slid forward at (pitch, depth), rad/m,
 * measured in the co-simulation itself: the robot placed there (the tip at
 * the spin's first angle, no obstacles) with heave and pitch held (cosim.weight
 * = held, so the pose stays where it is measured), spinning as the scenario
 * says, the shell's roll about its own axis integrated step by step over two
 * whole duty periods after the first (the first starts from rest). A robot
 * that does not get through three periods in 30 s (stalled, or out of the
 * sand) gives no roll there. */
static bw_status pose_node_roll(bw_spec_pose_cells *pc, double pitch_rad, double depth_m,
                                double *rho, char *err, size_t errlen) {
  *rho = 0.0;
  for (int i = 0; i < pc->nnode; ++i)
    if (pc->node[i][0] == pitch_rad && pc->node[i][1] == depth_m) {
      *rho = pc->node[i][2];
      return BW_OK;
    }
  bw_spec *si = malloc(sizeof *si);
  if (!si) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  pose_cell_spec(pc, 0.0, pitch_rad, depth_m, si);
  si->steering.spin_deg_s = pc->spin_deg_s;
  si->steering.spin_period_s = pc->spin_period_s;
  si->steering.spin_period_m = pc->spin_period_m;
  si->cosim.weight = (int)BW_COSIM_WEIGHT_HELD;
  const int dist = pc->spin_period_m > 0;
  const double per = dist ? pc->spin_period_m
                     : pc->spin_period_s > 0 ? pc->spin_period_s
                                             : 360.0 / fabs(pc->spin_deg_s);
  si->sim.duration_s = 30.0;
  bw_cosim *c = NULL;
  bw_status st = bw_spec_cosim_create_pose(si, &c, err, errlen);
  /* a shell held well above the motor's torque in both senses does not
   * roll (the motor's reaction is bounded by its torque and the shell's row
   * holds up to its bound: bw_roll_rotor_run gives exactly 0). The bound
   * read here is the node's at rest, and in the run it varies with the
   * strokes: on the bulk spin run's nodes a hold 3-5 % above the torque
   * still rolled at 1.6-1.8 rad/m, from 10 % above under 5e-4 rad/m, from
   * 18 % above under 1e-14. So the run is skipped (the roll 0) only from 25 %
   * above */
  bw_cosim_roll_props rp;
  int still = 0;
  if (st == BW_OK) st = bw_cosim_roll_hold(c, &rp, err, errlen);
  if (st == BW_OK)
    still = 1.25 * si->actuator.tip_torque_nm < fmin(rp.shell_hold_nm[0], rp.shell_hold_nm[1]);
  free(si);
  if (st != BW_OK) {
    bw_cosim_free(c);
    return st;
  }
  const bw_cosim_model *m = bw_cosim_get_model(c);
  bw_cosim_data *d = bw_cosim_get_data(c);
  const double dt = pc->dt_s;
  double phi = 0.0, phi0 = 0.0, s0 = 0.0, s1 = 0.0;
  int begun = 0;
  while (!still && st == BW_OK && bw_cosim_done(d) == BW_COSIM_RUNNING) {
    if ((st = bw_cosim_step(m, d, 1, err, errlen)) != BW_OK) break;
    bw_cosim_state cs;
    if ((st = bw_cosim_get_state(m, d, &cs, err, errlen)) != BW_OK) break;
    const double *R = cs.pose[BW_ROBOT_SHELL].rot;
    double w = 0.0;
    for (int k = 0; k < 3; ++k) w += cs.twist[BW_ROBOT_SHELL].w_rad_s[k] * R[3 * k];
    phi += w * dt;
    const double x = dist ? cs.slid_m : cs.t_s;
    if (!begun && x >= per) begun = 1, phi0 = phi, s0 = cs.slid_m;
    if (x >= 3.0 * per) {
      s1 = cs.slid_m;
      break;
    }
  }
  bw_cosim_free(c);
  if (st != BW_OK) return st;
  *rho = s1 > s0 ? (phi - phi0) / (s1 - s0) : 0.0;
  if (pc->nnode == pc->capnode) {
    int cap = pc->capnode ? 2 * pc->capnode : 64;
    double(*nn)[3] = realloc(pc->node, (size_t)cap * sizeof *nn);
    if (!nn) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    pc->node = nn;
    pc->capnode = cap;
  }
  pc->node[pc->nnode][0] = pitch_rad;
  pc->node[pc->nnode][1] = depth_m;
  pc->node[pc->nnode][2] = *rho;
  ++pc->nnode;
  return BW_OK;
}

/* the thrust model of a cell: the co-simulation's axial resistance there
 * (c, built at the cell's pose from si) and the weight's part along the
 * pitched axis, g sin(pitch) forward (pitch > 0 nose down), on both masses
 * (bw_thrust_def.axial_accel_m_s2: the shell's bounds shift by the whole
 * weight's part, the inner mass's share acts on it); a pitch steep enough to
 * slide the robot without the drive is held at the bound it would pass (far
 * from the paths it steers) */
static bw_status cell_thrust_def(const bw_spec_pose_cells *pc, bw_cosim *c, const bw_spec *si,
                                 double pitch_rad, bw_thrust_def *ti, char *err, size_t errlen) {
  double fwd = pc->td.drag_fwd_n, back = pc->td.drag_back_n;
  bw_status st = bw_cosim_axial_bounds(c, &fwd, &back, err, errlen);
  if (st != BW_OK) return st;
  *ti = pc->td;
  if (isnan(si->reduced.drag_fwd_n)) ti->drag_fwd_n = fwd;
  if (isnan(si->reduced.drag_back_n)) ti->drag_back_n = back;
  bw_thrust_set_axial_pull(ti, ti->gravity_m_s2 * sin(pitch_rad));
  return BW_OK;
}

/* the distance a cell's thrust run (ti, th) slid forward, the strokes'
 * slides back not subtracted: from its net displacement D_f - D_b and the
 * medium's dissipation f_fwd D_f + f_back D_b, booked at the bounds the
 * axial pull shifted */
static double cell_forward_slid(const bw_thrust_def *ti, const bw_thrust_summary *th) {
  const double M = ti->shell_mass_kg + ti->inner_mass_kg;
  const double net = th->net_displacement_m, e = th->energy.shell_dissipation_j;
  const double fwd_a = ti->drag_fwd_n - M * ti->axial_accel_m_s2;
  const double back_a = ti->drag_back_n + M * ti->axial_accel_m_s2;
  const double fsum = fwd_a + back_a;
  return fsum > 0 ? (e + back_a * net) / fsum : fmax(net, 0.0);
}

/* A stroke cell: what a robot at (psi, pitch, depth) meets in one stroke,
 * the co-simulation built there (no obstacles, the tip held at psi): the
 * axial stick bounds (unless reduced.drag_* set them), the balances for
 * forward and for backward sliding (slip y, z, turn y, z per metre slid, at
 * the rear face centre, the cell's frame), the medium's hold on the tip's
 * roll. Cells are solved on first use, per (pitch, depth) node a plane of
 * the table's rows. */
typedef struct {
  double fwd_n, back_n;
  double lat[8];      /* forward: slip y, z, turn y, z; backward: the same */
  double resist[2];   /* the tip's roll resisted rolling +e, -e, N m */
  double root[8];     /* the balances' roots (s2, s3, k2, k3), forward then backward */
} stroke_cell;

/* a balance's residual above this is not converged (the co-simulation's
 * own floor for a warm solve, docs/cosim.md The solve: 10 mN) */
#define STROKE_FLOOR_N 0.01

/* a root at the law's corner, pure axial motion */
static int at_corner(const double r[4]) { return r[0] == 0 && r[1] == 0 && r[2] == 0 && r[3] == 0; }

struct stroke_plane {
  int j, k;           /* the node: pitch0 + j pitch_step, depth0 + k depth_step */
  stroke_cell *cell;  /* one per row */
  unsigned char *have;
};

/* The co-simulation a stroke cell is built in: the robot at (psi, pitch,
 * depth) as pose_cell_spec places it (in pc->si). The scenario is translated
 * into a def and its model built once (the robot's meshes, the medium's
 * facets), and each cell's run is placed on that model at the cell's start
 * pose with the tip held at the cell's roll (bw_cosim_create_at), what
 * pose_cell_spec changes: the same co-simulation as
 * bw_spec_cosim_create_pose of pc->si, bit for bit */
static bw_status cell_cosim(bw_spec_pose_cells *pc, double psi_rad, double pitch_rad, double depth_m,
                            bw_cosim **c, char *err, size_t errlen) {
  *c = NULL;
  if (!pc->si && !(pc->si = malloc(sizeof *pc->si))) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  pose_cell_spec(pc, psi_rad, pitch_rad, depth_m, pc->si);
  bw_status st = bw_spec_check_budget(pc->si, 0, err, errlen);
  if (st != BW_OK) return st;
  if (!pc->model) {
    bw_spec_cosim *x = malloc(sizeof *x);
    if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    st = bw_spec_cosim_def(pc->si, x, err, errlen);
    if (st == BW_OK) {
      bw_cosim_def_part part = BW_COSIM_DEF_NONE;
      int index = 0;
      char msg[1024] = "";
      st = bw_cosim_model_create(&x->def, &pc->model, &part, &index, msg, sizeof msg);
      if (st != BW_OK) st = def_part_error(pc->si, st, part, index, msg, err, errlen);
      pc->roll0 = x->def.robot.roll;
    }
    free(x); /* the model copied what it needs */
    if (st != BW_OK) return st;
  }
  double pos[3], q[4];
  bw_spec_start_pose(pc->si, pos, q);
  bw_roll_def roll = pc->roll0;
  int n = 0;
  if ((st = bw_spec_roll_schedule(pc->si, roll.sched, BW_ROLL_SCHEDULE_MAX, &n, err, errlen)) != BW_OK)
    return st;
  roll.nsched = n;
  return bw_cosim_create_at(pc->model, pos, q, &roll, c, err, errlen);
}

/* the stroke cell of row i at (pitch, depth), its balances solved cold
 * (guess NULL) or warm from guess (a neighbouring cell's roots) */
static bw_status stroke_cell_solve(bw_spec_pose_cells *pc, int i, double pitch_rad, double depth_m,
                                   const double *guess, stroke_cell *out, char *err,
                                   size_t errlen) {
  const double w0 = bw_wall_time();
  bw_cosim *c = NULL;
  bw_thrust_def ti = pc->td;
  bw_cosim_roll_props rp;
  double rf[4] = {0, 0, 0, 0}, rb[4] = {0, 0, 0, 0}, x_ref = 0.0, res[2] = {0, 0};
  char e2[1024] = "";
  bw_status st = cell_cosim(pc, i * pc->psi_step_rad, pitch_rad, depth_m, &c, e2, sizeof e2);
  if (st == BW_OK)
    st = guess ? bw_cosim_steer_from(c, 0, guess, rf, &res[0], e2, sizeof e2)
               : bw_cosim_steer_now(c, 0, rf, &res[0], e2, sizeof e2);
  if (st == BW_OK)
    st = guess ? bw_cosim_steer_from(c, 1, guess + 4, rb, &res[1], e2, sizeof e2)
               : bw_cosim_steer_now(c, 1, rb, &res[1], e2, sizeof e2);
  if (st == BW_OK) {
    bw_cosim_state cs;
    st = bw_cosim_get_state(bw_cosim_get_model(c), bw_cosim_get_data(c), &cs, e2, sizeof e2);
    if (st == BW_OK) {
      const bw_pose *ps = &cs.pose[BW_ROBOT_SHELL];
      for (int k = 0; k < 3; ++k) x_ref += (cs.ref_m[k] - ps->pos_m[k]) * ps->rot[3 * k];
    }
  }
  if (st == BW_OK) st = cell_thrust_def(pc, c, pc->si, pitch_rad, &ti, e2, sizeof e2);
  if (st == BW_OK) st = bw_cosim_roll_hold(c, &rp, e2, sizeof e2);
  bw_cosim_free(c);
  if (st != BW_OK)
    return bw_errorf(st, err, errlen, "the stroke cell at psi = %g deg, pitch = %g deg, depth = %g m: %s",
                     i * pc->psi_step_rad / BW_DEG, pitch_rad / BW_DEG, depth_m, e2);
  out->fwd_n = ti.drag_fwd_n, out->back_n = ti.drag_back_n;
  /* both balances moved to the rear face centre, as bw_cosim_steer_row
   * moves the forward one (x_ref from the state: the same point, to the
   * last bits) */
  const double l[8] = {rf[0] - x_ref * rf[3], rf[1] + x_ref * rf[2], rf[2], rf[3],
                       rb[0] - x_ref * rb[3], rb[1] + x_ref * rb[2], rb[2], rb[3]};
  memcpy(out->lat, l, sizeof l);
  memcpy(out->root, rf, sizeof rf);
  memcpy(out->root + 4, rb, sizeof rb);
  /* the corner is a solution with |G| of newtons (a generalized one): not
   * counted */
  pc->stroke_above_floor += (!at_corner(rf) && res[0] > STROKE_FLOOR_N) || (!at_corner(rb) && res[1] > STROKE_FLOOR_N);
  out->resist[0] = rp.tip_resist_nm[0], out->resist[1] = rp.tip_resist_nm[1];
  ++pc->stroke_cells;
  pc->stroke_solve_s += bw_wall_time() - w0;
  return BW_OK;
}

/* the plane of node (j, k), NULL when none is made yet */
static struct stroke_plane *stroke_plane_of(bw_spec_pose_cells *pc, int j, int k) {
  for (int q = 0; q < pc->nplane; ++q)
    if (pc->plane[q].j == j && pc->plane[q].k == k) return &pc->plane[q];
  return NULL;
}

/* The cell of row i (any integer, periodic) at node (j, k), solved on first
 * use. Its balances are continued from the start's node (0, 0) as a robot
 * that pitches and changes depth carries its own: the cell at (j, k) is
 * solved warm from the roots of its neighbour one node nearer the start in
 * pitch (j != 0), else in depth, the start's node cold. So a cell stays on
 * the branch the continuation reaches where the balance has several (the
 * law's corner, pure axial motion, solves it as a generalized equation
 * beside a sliding root: docs/reduced-models.md), and it is the same cell
 * whichever order the cells are asked for in. */
static bw_status stroke_cell_at(bw_spec_pose_cells *pc, int i, int j, int k, const stroke_cell **out,
                                char *err, size_t errlen) {
  const int n = (int)floor(2.0 * BW_PI / pc->psi_step_rad + 0.5);
  i %= n;
  if (i < 0) i += n;
  struct stroke_plane *pl = stroke_plane_of(pc, j, k);
  if (pl && pl->have[i]) {
    *out = &pl->cell[i];
    return BW_OK;
  }
  /* the neighbour first (it may add planes: pl is looked up again after) */
  double guess[8];
  const int chain = j != 0 || k != 0;
  if (chain) {
    const stroke_cell *prev = NULL;
    const int jp = j > 0 ? j - 1 : j < 0 ? j + 1 : j, kp = j != 0 ? k : k > 0 ? k - 1 : k + 1;
    bw_status st = stroke_cell_at(pc, i, jp, kp, &prev, err, errlen);
    if (st != BW_OK) return st;
    memcpy(guess, prev->root, sizeof guess);
  }
  pl = stroke_plane_of(pc, j, k);
  if (!pl) {
    if (pc->nplane == pc->capplane) {
      const int cap = pc->capplane ? 2 * pc->capplane : 8;
      struct stroke_plane *np = realloc(pc->plane, sizeof *np * (size_t)cap);
      if (!np) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
      pc->plane = np, pc->capplane = cap;
    }
    pl = &pc->plane[pc->nplane];
    pl->j = j, pl->k = k;
    pl->cell = calloc((size_t)n, sizeof *pl->cell);
    pl->have = calloc((size_t)n, 1);
    if (!pl->cell || !pl->have) {
      free(pl->cell), free(pl->have);
      return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
    }
    ++pc->nplane;
  }
  if (!pl->have[i]) {
    bw_status st = stroke_cell_solve(pc, i, pc->pitch0_rad + j * pc->pitch_step_rad,
                                     pc->depth0_m + k * pc->depth_step_m, chain ? guess : NULL,
                                     &pl->cell[i], err, errlen);
    if (st != BW_OK) return st;
    pl->have[i] = 1;
  }
  *out = &pl->cell[i];
  return BW_OK;
}

/* a grid axis with nodes x0 + j step, j = -nlo .. nhi (the pose table's,
 * bw_pose_grid_create): the node below x and the weight of the next, x
 * clamped to the nodes' range in index space (counted in *clamped) */
static int stroke_axis(double x, double x0, double step, int nlo, int nhi, double *f, long *clamped) {
  double a = (x - x0) / step;
  if (a < -nlo) a = -nlo, ++*clamped;
  if (a > nhi) a = nhi, ++*clamped;
  int j = (int)floor(a);
  if (j >= nhi) j = nhi > -nlo ? nhi - 1 : nhi;
  *f = nhi > -nlo ? a - j : 0.0;
  return j;
}

/* the stroke cells interpolated at the world roll psi (rad), pitch and
 * depth: linear in each, psi periodic, pitch and depth clamped to the
 * grid's nodes; the lateral twists in the cell frame */
static bw_status stroke_cells_at(bw_spec_pose_cells *pc, double psi, double pitch, double depth,
                                 stroke_cell *out, char *err, size_t errlen) {
  const int n = (int)floor(2.0 * BW_PI / pc->psi_step_rad + 0.5);
  double a = psi / pc->psi_step_rad, fj, fk;
  if (!isfinite(a) || !isfinite(pitch) || !isfinite(depth))
    return bw_errorf(BW_EDIVERGED, err, errlen, "stroke cells: a pose that is not finite (psi %g, pitch %g, depth %g)",
                     psi, pitch, depth);
  a -= n * floor(a / n); /* [0, n): the rows' own period */
  int i0 = (int)floor(a);
  const double fi = a - i0;
  i0 %= n;
  const int j0 = stroke_axis(pitch, pc->pitch0_rad, pc->pitch_step_rad, pc->jlo, pc->jhi, &fj, &pc->stroke_clamped);
  const int k0 = stroke_axis(depth, pc->depth0_m, pc->depth_step_m, pc->klo, pc->khi, &fk, &pc->stroke_clamped);
  memset(out, 0, sizeof *out);
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double w = (di ? fi : 1 - fi) * (dj ? fj : 1 - fj) * (dk ? fk : 1 - fk);
    if (w == 0.0) continue;
    const stroke_cell *sc = NULL;
    bw_status st = stroke_cell_at(pc, (i0 + di) % n, j0 + dj, k0 + dk, &sc, err, errlen);
    if (st != BW_OK) return st;
    out->fwd_n += w * sc->fwd_n, out->back_n += w * sc->back_n;
    for (int q = 0; q < 8; ++q) out->lat[q] += w * sc->lat[q];
    for (int q = 0; q < 2; ++q) out->resist[q] += w * sc->resist[q];
  }
  return BW_OK;
}

/* from the cell's frame (level in roll) into the body's of a shell rolled by roll */
static void stroke_to_body(const double l[4], double roll, double b[4]) {
  const double c = cos(roll), sn = sin(roll);
  b[0] = c * l[0] + sn * l[1];
  b[1] = -sn * l[0] + c * l[1];
  b[2] = c * l[2] + sn * l[3];
  b[3] = -sn * l[2] + c * l[3];
}

/* The first stroke of a duty cycle by distance sweeps the bevel: the tip
 * turns with the forward sliding from the first millimetre on, so the
 * stroke's forward slide meets the axial resistance of the rolls it passes.
 * Its bounds: the start's stroke cells, linear in the roll between the rows,
 * at the roll the scenario's duty cycle gives for the run's own forward
 * sliding so far (its target: the model's tip does not lag on a duty cycle) */
typedef struct {
  bw_spec_pose_cells *pc;
  double psi0_rad;          /* the tip's roll in the world at the start */
  double accel_m_s2;
} start_sweep;

/* the start's cells at the world roll psi */
static bw_status start_sweep_at(const start_sweep *u, double psi, stroke_cell *out, char *err,
                                size_t errlen) {
  return stroke_cells_at(u->pc, psi, u->pc->pitch0_rad, u->pc->depth0_m, out, err, errlen);
}

static bw_status start_sweep_bounds(void *user, double t_s, double s1_m, double forward_m,
                                    double *fwd_n, double *back_n, double *accel_m_s2, char *err,
                                    size_t errlen) {
  (void)s1_m;
  start_sweep *u = user;
  stroke_cell sc;
  bw_status st = start_sweep_at(u, u->psi0_rad + bw_roll_at(&u->pc->roll, t_s, forward_m), &sc, err, errlen);
  if (st != BW_OK) return st;
  *fwd_n = sc.fwd_n;
  *back_n = sc.back_n;
  *accel_m_s2 = u->accel_m_s2;
  return BW_OK;
}

/* the swept first stroke's axial speed and forward sliding per unit time
 * over each of BW_SPEC_START_N equal intervals of the first cycle, and its
 * lateral twist per unit time there (each interval's forward sliding by the
 * forward strokes' balance at its roll, its sliding back by the backward
 * one's, in the body frame of a shell rolled by shell_roll_rad), as
 * multiples of the grid's speed_ref (bw_needle_def.start_own) */
static bw_status pose_start_sweep(bw_spec_pose_cells *pc, double psi_rad, double shell_roll_rad,
                                  double pitch_rad, double *gain, double *fgain, double (*lat)[4],
                                  int *n, char *err, size_t errlen) {
  *n = 0;
  start_sweep u = {pc, psi_rad, pc->td.gravity_m_s2 * sin(pitch_rad)};
  bw_thrust_sample smp[BW_SPEC_START_N + 1];
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 1;
  o.sample_hz = BW_SPEC_START_N * pc->td.freq_hz;
  o.samples = smp;
  o.sample_cap = BW_SPEC_START_N + 1;
  o.bounds = start_sweep_bounds;
  o.bounds_user = &u;
  o.bounds_dt_s = pc->dt_s;
  bw_thrust_summary t1;
  bw_status st = bw_thrust_run(&pc->td, &o, &t1, err, errlen);
  if (st == BW_OK && t1.samples >= (size_t)BW_SPEC_START_N + 1 && pc->speed_ref_m_s > 0) {
    const double vdt = pc->speed_ref_m_s / o.sample_hz;
    double slid = 0.0;
    for (int k = 0; k < BW_SPEC_START_N && st == BW_OK; ++k) {
      const double ds = smp[k + 1].s1 - smp[k].s1, df = fmax(ds, 0.0), db = fmax(-ds, 0.0);
      gain[k] = ds / vdt;
      fgain[k] = df / vdt;
      /* the balances at the interval's mid roll */
      stroke_cell sc;
      st = start_sweep_at(&u, psi_rad + bw_roll_at(&pc->roll, 0.5 * (smp[k].t + smp[k + 1].t),
                                                   slid + 0.5 * df),
                          &sc, err, errlen);
      slid += df;
      if (st != BW_OK) break;
      double l[4];
      for (int q = 0; q < 4; ++q) l[q] = (sc.lat[q] * df + sc.lat[4 + q] * db) / vdt;
      stroke_to_body(l, shell_roll_rad, lat[k]);
    }
    if (st == BW_OK) *n = BW_SPEC_START_N;
  }
  return st;
}

/* The first stroke from rest at the start pose (the tip at psi_rad, the
 * shell's roll included): the thrust model of the start's cell over its
 * first cycle, as gains on the cell's mean speed over BW_SPEC_START_N equal
 * intervals (gain[k] v dt = the shell's displacement over interval k). The
 * co-simulation starts from rest, its spring unloaded, and its first stroke
 * slides further than a steady one, as the thrust model's does (4.01 mm
 * against 3.03 steady in the co-simulation, 3.88 against 2.97 in the thrust
 * model, at 45 mm, psi = 0). *n = 0 when the cell does not move forward. A
 * duty cycle by distance sweeps the bevel from the first stroke on: its
 * profile is pose_start_sweep's (*own = 1) */
static bw_status pose_start_profile(bw_spec_pose_cells *pc, double psi_rad, double shell_roll_rad,
                                    double pitch_rad, double depth_m, double *gain, double *fgain,
                                    double (*lat)[4], int *n, int *own, char *err, size_t errlen) {
  *n = 0;
  *own = pc->roll.mode == BW_NEEDLE_ROLL_DUTY && pc->roll.duty_basis == BW_NEEDLE_DUTY_DISTANCE &&
         pc->roll.duty > 0;
  if (*own)
    return pose_start_sweep(pc, psi_rad, shell_roll_rad, pitch_rad, gain, fgain, lat, n, err, errlen);
  bw_spec *si = malloc(sizeof *si);
  if (!si) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  pose_cell_spec(pc, psi_rad, pitch_rad, depth_m, si);
  bw_cosim *c = NULL;
  bw_thrust_def ti = pc->td;
  bw_status st = bw_spec_cosim_create_pose(si, &c, err, errlen);
  if (st == BW_OK) st = cell_thrust_def(pc, c, si, pitch_rad, &ti, err, errlen);
  bw_cosim_free(c);
  free(si);
  bw_thrust_summary th, t1;
  if (st == BW_OK) st = bw_thrust_run(&ti, &pc->o, &th, err, errlen);
  if (st != BW_OK || !(th.mean_velocity_m_s > 0)) return st;
  bw_thrust_sample smp[BW_SPEC_START_N + 1];
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = 1;
  o.sample_hz = BW_SPEC_START_N * ti.freq_hz;
  o.samples = smp;
  o.sample_cap = BW_SPEC_START_N + 1;
  if ((st = bw_thrust_run(&ti, &o, &t1, err, errlen)) != BW_OK) return st;
  if (t1.samples < (size_t)BW_SPEC_START_N + 1) return BW_OK;
  const double vdt = th.mean_velocity_m_s / o.sample_hz;
  /* the duty clock's: the forward sliding over each interval on the cell's
   * forward rate (its mean speed when no stroke slides back) */
  const double df = cell_forward_slid(&ti, &th);
  const double fdt = df > 0 && th.t_end_s > 0 ? df / th.t_end_s / o.sample_hz : vdt;
  for (int k = 0; k < BW_SPEC_START_N; ++k) {
    gain[k] = (smp[k + 1].s1 - smp[k].s1) / vdt;
    fgain[k] = fmax(smp[k + 1].s1 - smp[k].s1, 0.0) / fdt;
  }
  *n = BW_SPEC_START_N;
  return BW_OK;
}

/* one cell of the pose table: the balance and the thrust model's speed with
 * the robot at pitch (roll 0, yaw 0), its axis centre at depth, the tip held
 * at psi */
static bw_status pose_cell(void *user, double psi_rad, double pitch_rad, double depth_m,
                           bw_needle_twist *row, double *forward, double *roll, char *err,
                           size_t errlen) {
  bw_spec_pose_cells *pc = user;
  /* the co-simulation's answers there: the stroke cell of that node (the
   * grid's nodes are the stroke cells', computed alike), solved once for
   * both */
  const long i = lround(psi_rad / pc->psi_step_rad), j = lround((pitch_rad - pc->pitch0_rad) / pc->pitch_step_rad),
             k = lround((depth_m - pc->depth0_m) / pc->depth_step_m);
  if (!(i * pc->psi_step_rad == psi_rad && pc->pitch0_rad + j * pc->pitch_step_rad == pitch_rad &&
        pc->depth0_m + k * pc->depth_step_m == depth_m))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "pose table cell at psi = %g deg, pitch = %g deg, depth = %g m: not a node of the "
                     "stroke cells' grid", psi_rad / BW_DEG, pitch_rad / BW_DEG, depth_m);
  const stroke_cell *sc = NULL;
  bw_status st = stroke_cell_at(pc, (int)i, (int)j, (int)k, &sc, err, errlen);
  if (st != BW_OK) return st; /* its message names the cell */
  *row = (bw_needle_twist){psi_rad, 1.0, {sc->lat[0], sc->lat[1]}, {sc->lat[2], sc->lat[3]}};
  /* the balance for backward strokes, at the rear face centre too */
  const double back_slip[2] = {sc->lat[4], sc->lat[5]};
  const double back_turn[2] = {sc->lat[6], sc->lat[7]};
  bw_thrust_def ti = pc->td;
  ti.drag_fwd_n = sc->fwd_n, ti.drag_back_n = sc->back_n;
  bw_thrust_set_axial_pull(&ti, ti.gravity_m_s2 * sin(pitch_rad));
  bw_thrust_summary th;
  if (st == BW_OK) st = bw_thrust_run(&ti, &pc->o, &th, err, errlen);
  *roll = 0.0;
  if (st == BW_OK && pc->spin) st = pose_node_roll(pc, pitch_rad, depth_m, roll, err, errlen);
  if (st == BW_OK) {
    /* the strokes: the run slid D_f forward and D_b back (net = D_f - D_b,
     * the medium's dissipation f_fwd D_f + f_back D_b), each turning by its
     * own balance; per metre of net travel the robot turns (D_f k_f + D_b
     * k_b) / net and sideslips likewise */
    const double net = th.net_displacement_m, df = cell_forward_slid(&ti, &th);
    const double db = df - net;
    row->speed = th.mean_velocity_m_s;
    /* the forward sliding per unit time over the run (a distance duty
     * cycle's clock, as the co-simulation counts it) */
    *forward = df >= 0 && th.t_end_s > 0 ? df / th.t_end_s : fmax(row->speed, 0.0);
    if (fabs(net) > 1e-9 && df >= 0 && db >= 0) {
      double af = df / net, ab = db / net;
      for (int i = 0; i < 2; ++i) {
        row->slip[i] = af * row->slip[i] + ab * back_slip[i];
        row->turn[i] = af * row->turn[i] + ab * back_turn[i];
      }
    }
  }
  row->psi_rad = psi_rad;
  if (st != BW_OK && err && errlen > 0) {
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", err);
    bw_errorf(st, err, errlen, "pose table cell at psi = %g deg, pitch = %g deg, depth = %g m: %s",
              psi_rad / BW_DEG, pitch_rad / BW_DEG, depth_m, msg);
  }
  return st;
}

/* ---- the pose table's cache (reduced.pose_table_file) ---- */

#define POSE_CACHE_MAGIC "# burrow pose table cache 2"

static unsigned long long fnv(unsigned long long h, const void *p, size_t n) {
  const unsigned char *c = p;
  for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  return h;
}

/* the cache's key: every key of s the cells can depend on, by value (the
 * run's own [scenario], [output] and [target], the roll schedule and the
 * start roll, and the cache's own name left out) */
static unsigned long long pose_cache_key(const bw_spec *s) {
  unsigned long long h = 14695981039346656037ULL;
  h = fnv(h, BW_VERSION, sizeof BW_VERSION);
  int n;
  const bw_key *k = bw_keys(&n);
  for (int i = 0; i < n; ++i) {
    if (!strcmp(k[i].section, "scenario") || !strcmp(k[i].section, "output") ||
        !strcmp(k[i].section, "target"))
      continue;
    if (!strcmp(k[i].section, "steering") &&
        (!strcmp(k[i].name, "schedule") || !strcmp(k[i].name, "roll_deg")))
      continue;
    /* the cache's name, and the strokes' model, which the cells do not depend on */
    if (!strcmp(k[i].section, "reduced") &&
        (!strcmp(k[i].name, "pose_table_file") || !strcmp(k[i].name, "pose_strokes")))
      continue;
    h = fnv(h, k[i].section, strlen(k[i].section) + 1);
    h = fnv(h, k[i].name, strlen(k[i].name) + 1);
    const void *v = (const char *)s + k[i].offset;
    switch (k[i].type) {
    case BW_KEY_REAL: h = fnv(h, v, sizeof(double)); break;
    case BW_KEY_VEC3: h = fnv(h, v, 3 * sizeof(double)); break;
    case BW_KEY_INT:
    case BW_KEY_BOOL: h = fnv(h, v, sizeof(int)); break;
    case BW_KEY_ENUM:
    case BW_KEY_STRING: {
      char buf[BW_STR_MAX];
      bw_spec_format_key(s, i, buf, sizeof buf);
      h = fnv(h, buf, strlen(buf) + 1);
      break;
    }
    }
  }
  return h;
}

/* the cells of the cache file into g when it holds s's, checked by solving
 * its first cell again (the same bits, or the cache is not used: the code or
 * a file a key names changed); *loaded the cells taken (0: none, no file, or
 * another scenario's) */
static bw_status pose_cache_load(const bw_spec *s, bw_pose_grid *g, bw_spec_pose_cells *pc,
                                 long *loaded, char *err, size_t errlen) {
  *loaded = 0;
  const char *path = s->reduced.pose_table_file;
  FILE *f = fopen(path, "r");
  if (!f) return BW_OK; /* none yet */
  char line[1024];
  unsigned long long key = 0;
  int dims[3], fd[3] = {0, 0, 0};
  bw_pose_grid_size(g, dims);
  int ok = fgets(line, sizeof line, f) &&
           !strncmp(line, POSE_CACHE_MAGIC, strlen(POSE_CACHE_MAGIC)) && fgets(line, sizeof line, f) &&
           sscanf(line, "key %llx grid %d %d %d", &key, &fd[0], &fd[1], &fd[2]) == 4;
  if (!ok || key != pose_cache_key(s) || fd[0] != dims[0] || fd[1] != dims[1] ||
      fd[2] != dims[2]) {
    fclose(f);
    return BW_OK; /* another scenario's: solved afresh and written over */
  }
  const size_t n = bw_pose_grid_size(g, NULL);
  size_t first = n;
  long count = 0, lineno = 2;
  while (fgets(line, sizeof line, f)) {
    ++lineno;
    unsigned long long i;
    bw_needle_twist r;
    double fwd, roll;
    if (sscanf(line, "%llu %la %la %la %la %la %la %la", &i, &r.speed, &r.slip[0], &r.slip[1],
               &r.turn[0], &r.turn[1], &fwd, &roll) != 8 || i >= n) {
      fclose(f);
      return bw_errorf(BW_EINPUT, err, errlen,
                       "%s:%ld: reduced.pose_table_file: a cell of the pose table's cache is not "
                       "\"index speed slip_y slip_z turn_y turn_z forward roll\" (delete the file "
                       "to solve the cells again)",
                       path, lineno);
    }
    double psi, pitch, depth;
    bw_pose_grid_node(g, (size_t)i, &psi, &pitch, &depth);
    r.psi_rad = psi;
    bw_pose_grid_put(g, (size_t)i, &r, fwd, roll);
    if (first == n) first = (size_t)i;
    ++count;
  }
  fclose(f);
  if (count == 0) return BW_OK;
  /* the first cell solved again: the same bits, or nothing is used */
  bw_needle_twist c, r;
  double cf, cr, psi, pitch, depth, fwd = 0.0, roll = 0.0;
  bw_pose_grid_get(g, first, &c, &cf, &cr);
  bw_pose_grid_node(g, first, &psi, &pitch, &depth);
  bw_status st = pose_cell(pc, psi, pitch, depth, &r, &fwd, &roll, err, errlen);
  if (st != BW_OK) return st;
  if (memcmp(&r, &c, sizeof r) != 0 || fwd != cf || roll != cr) {
    /* not this code's or not these files' cells: every one forgotten */
    for (size_t i = 0; i < n; ++i) bw_pose_grid_forget(g, i);
    return BW_OK;
  }
  *loaded = count;
  return BW_OK;
}

bw_status bw_spec_pose_grid_save(const bw_spec *s, const bw_pose_grid *g, char *err, size_t errlen) {
  const char *path = s->reduced.pose_table_file;
  long cells;
  bw_pose_grid_stats(g, &cells, NULL, NULL, NULL);
  /* nothing new, or a table with a failed cell: nothing written */
  if (!path[0] || cells == 0 || bw_pose_grid_status(g, NULL, 0) != BW_OK) return BW_OK;
  char tmp[BW_STR_MAX + 16];
  snprintf(tmp, sizeof tmp, "%s.XXXXXX", path);
  const int fdesc = mkstemp(tmp);
  FILE *f = fdesc >= 0 ? fdopen(fdesc, "w") : NULL;
  if (!f) {
    if (fdesc >= 0) {
      close(fdesc);
      remove(tmp);
    }
    return bw_errorf(BW_EIO, err, errlen, "reduced.pose_table_file: cannot write next to %s",
                     path);
  }
  int dims[3];
  const size_t n = bw_pose_grid_size(g, dims);
  fprintf(f, "%s\nkey %016llx grid %d %d %d\n", POSE_CACHE_MAGIC, pose_cache_key(s), dims[0],
          dims[1], dims[2]);
  for (size_t i = 0; i < n; ++i) {
    bw_needle_twist r;
    double fwd, roll;
    if (bw_pose_grid_get(g, i, &r, &fwd, &roll))
      fprintf(f, "%zu %a %a %a %a %a %a %a\n", i, r.speed, r.slip[0], r.slip[1], r.turn[0],
              r.turn[1], fwd, roll);
  }
  const int bad = ferror(f);
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return bw_errorf(BW_EIO, err, errlen, "reduced.pose_table_file: cannot write %s", path);
  }
  return BW_OK;
}

void bw_spec_pose_cells_free(bw_spec_pose_cells *c) {
  if (!c) return;
  free(c->node);
  for (int q = 0; q < c->nplane; ++q) free(c->plane[q].cell), free(c->plane[q].have);
  free(c->plane);
  bw_cosim_model_free(c->model);
  free(c->si);
  free(c);
}

bw_status bw_spec_pose_grid(const bw_spec *s, bw_pose_grid **grid, bw_spec_pose_cells **cells,
                            char *err, size_t errlen) {
  *grid = NULL;
  *cells = NULL;
  if (s->medium.law != BW_LAW_RFT)
    return bw_spec_key_error(s, "medium", "law", err, errlen,
                             "reduced.kinematics = pose needs rft (the paper law does not steer)");
  if (s->cosim.check_1d)
    return bw_spec_key_error(s, "cosim", "check_1d", err, errlen,
                             "reduced.kinematics = pose needs the 3D balance (the 1-D check does not steer)");
  bw_spec_pose_cells *pc = malloc(sizeof *pc);
  if (!pc) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  pc->spec = *s;
  bw_spec *si = &pc->spec;
  /* a spinning tip: the shell's roll is measured at each (pitch, depth) */
  bw_roll_def roll = bw_roll_default();
  bw_status st = spec_roll_mode(s, &roll, err, errlen);
  if (st != BW_OK) {
    free(pc);
    return st;
  }
  pc->spin = roll.mode != BW_NEEDLE_ROLL_HOLD;
  pc->roll = roll;
  pc->roll.nsched = 0;
  pc->speed_ref_m_s = 0.0;
  pc->spin_deg_s = s->steering.spin_deg_s;
  pc->spin_period_s = s->steering.spin_period_s;
  pc->spin_period_m = s->steering.spin_period_m;
  pc->nnode = pc->capnode = 0;
  pc->node = NULL;
  pc->nplane = pc->capplane = 0;
  pc->plane = NULL;
  pc->si = NULL;
  pc->model = NULL;
  pc->stroke_cells = 0;
  pc->stroke_above_floor = 0;
  pc->stroke_solve_s = 0.0;
  pc->stroke_clamped = 0;
  pc->dt_s = s->sim.dt_s;
  si->steering.schedule[0] = '\0';
  si->steering.spin_deg_s = 0;
  si->steering.spin_period_s = 0;
  si->steering.spin_period_m = 0;
  si->nobstacle = 0;
  double pos[3], q[4];
  bw_spec_start_pose(s, pos, q);
  /* every cell names its start position (x, y of the scenario's start) */
  si->set[bw_key_find("robot", "start_position_m")] = 1;
  for (int i = 0; i < 3; ++i) si->robot.start_position_m[i] = pos[i];
  st = bw_spec_thrust_def(s, &pc->td, NULL, err, errlen);
  if (st != BW_OK) {
    free(pc);
    return st;
  }
  pc->o = bw_thrust_run_default();
  bw_reduced_cycles(s->sim.duration_s, pc->td.freq_hz, s->sim.skip_cycles, &pc->o.cycles,
                    &pc->o.skip_cycles);
  double R[9];
  bw_needle_quat_to_mat(q, R);
  const double L = s->robot.length_m;
  bw_pose_grid_def gd = bw_pose_grid_default();
  gd.psi_step_rad = 360.0 / floor(360.0 / s->reduced.table_step_deg + 0.5) * BW_DEG;
  pc->psi_step_rad = gd.psi_step_rad;
  gd.pitch_step_rad = s->reduced.pose_pitch_step_deg * BW_DEG;
  gd.depth_step_m = s->reduced.pose_depth_step_m;
  gd.surface_z_m = s->medium.surface_z_m;
  gd.centre_x_m = 0.5 * L;
  gd.pitch0_rad = asin(fmax(-1.0, fmin(1.0, -R[6])));
  gd.depth0_m = s->medium.surface_z_m - (pos[2] + 0.5 * L * R[6]);
  /* the axis centre from the free surface (a robot rising toward it is
   * partly out of the sand before its axis breaches) down to the container's
   * floor */
  gd.depth_min_m = fmin(gd.depth0_m, 0.0);
  gd.depth_max_m = fmax(gd.depth0_m, s->container.enabled ? s->container.size_m[2] : 0.5);
  gd.pitch_max_rad = fmax(60.0 * BW_DEG, fabs(gd.pitch0_rad));
  if (gd.pitch_max_rad >= 0.5 * BW_PI) gd.pitch_max_rad = 0.5 * BW_PI - 1e-6;
  gd.solve_roll = pose_cell;
  gd.user = pc;
  /* the stroke cells' nodes: the pose table's (bw_pose_grid_create) */
  pc->pitch0_rad = gd.pitch0_rad, pc->pitch_step_rad = gd.pitch_step_rad;
  pc->depth0_m = gd.depth0_m, pc->depth_step_m = gd.depth_step_m;
  pc->jlo = (int)floor((gd.pitch0_rad + gd.pitch_max_rad) / gd.pitch_step_rad + 1e-9);
  pc->jhi = (int)floor((gd.pitch_max_rad - gd.pitch0_rad) / gd.pitch_step_rad + 1e-9);
  pc->klo = (int)floor((gd.depth0_m - gd.depth_min_m) / gd.depth_step_m + 1e-9);
  pc->khi = (int)floor((gd.depth_max_m - gd.depth0_m) / gd.depth_step_m + 1e-9);
  bw_pose_grid *g = NULL;
  if ((st = bw_pose_grid_create(&gd, &g, err, errlen)) != BW_OK) {
    free(pc);
    return st;
  }
  /* the speeds relative to the thrust model's at the scenario's drag, the
   * reduced pipeline's speed_m_s (the same run): a row's speed times it is
   * the cell's own, whatever the start's pose and first roll */
  bw_thrust_summary th0;
  if ((st = bw_thrust_run(&pc->td, &pc->o, &th0, err, errlen)) == BW_OK &&
      !(th0.mean_velocity_m_s > 0))
    st = bw_spec_key_error(s, "reduced", "kinematics", err, errlen,
                           "the thrust model does not move forward at the start pose (%g m/s)",
                           th0.mean_velocity_m_s);
  if (st != BW_OK) {
    bw_pose_grid_free(g);
    free(pc);
    return st;
  }
  bw_pose_grid_set_speed_ref(g, th0.mean_velocity_m_s);
  pc->speed_ref_m_s = th0.mean_velocity_m_s;
  if (s->reduced.pose_table_file[0]) {
    long loaded;
    if ((st = pose_cache_load(s, g, pc, &loaded, err, errlen)) != BW_OK) {
      bw_pose_grid_free(g);
      bw_spec_pose_cells_free(pc);
      return st;
    }
  }
  *grid = g;
  *cells = pc;
  return BW_OK;
}

bw_status bw_spec_needle_def_tab(const bw_spec *s, double speed_m_s, bw_needle_def *d,
                                 bw_needle_twist *rows, char *err, size_t errlen) {
  bw_status st = bw_spec_needle_def(s, speed_m_s, d, err, errlen);
  if (st != BW_OK || (s->reduced.kinematics != BW_KIN_TABLE &&
                      s->reduced.kinematics != BW_KIN_POSE))
    return st;
  if ((st = bw_spec_turn_table(s, rows, BW_SPEC_TABLE_MAX, &d->ntable, err, errlen)) != BW_OK) return st;
  d->table = rows;
  d->table_scale = s->reduced.table_scale;
  /* the pose model's tip turns to each scheduled roll as the co-simulation's
   * motor does (actuator.tip_rate_deg_s and its position loop) */
  if (s->reduced.kinematics == BW_KIN_POSE) {
    d->tip_rate_rad_s = s->actuator.tip_rate_deg_s * BW_DEG;
    d->tip_gain_per_s = bw_tipmotor_default().gain_per_s;
  }
  return BW_OK;
}

double bw_spec_path_point_x(const bw_spec *s) { return s->robot.length_m; }

bw_status bw_spec_robot_def(const bw_spec *s, bw_robot_def *d, char *err, size_t errlen) {
  *d = bw_robot_default();
  bw_status st = bw_spec_geometry(s, &d->geometry, err, errlen);
  if (st != BW_OK) return st;
  d->geometry.mesh_edge_m = s->cosim.mesh_edge_m;
  char msg[512];
  if (bw_robot_geometry_check(&d->geometry, msg, sizeof msg) != BW_OK)
    return bw_spec_key_error(s, "cosim", "mesh_edge_m", err, errlen, "%s", msg);
  if (s->robot.mesh[0]) {
    d->mesh_path = s->robot.mesh;
    d->tip_mesh_path = s->robot.tip_mesh[0] ? s->robot.tip_mesh : NULL;
  } else if (s->robot.tip_mesh[0]) {
    d->tip_mesh_path = s->robot.tip_mesh;
  }
  d->mesh_scale_m_per_unit = s->robot.mesh_scale;
  bw_spec_masses(s, &d->shell_mass_kg, &d->inner_mass_kg);
  d->inner_friction = s->robot.inner_friction;
  d->spring_n_m = s->robot.spring_n_m;
  d->impact_spring_n_m = s->robot.impact_spring_n_m;
  d->impact_gap_m = s->robot.impact_gap_m;
  d->stop_side = s->robot.stop_side == BW_STOP_FRONT ? BW_ROBOT_STOP_FRONT : BW_ROBOT_STOP_REAR;
  d->gravity_m_s2 = s->medium.gravity_m_s2;
  if ((st = bw_spec_solenoid_def(s, &d->solenoid, err, errlen)) != BW_OK) return st;
  d->tip_motor.rate_limit_deg_s = s->actuator.tip_rate_deg_s;
  d->tip_motor.max_torque_nm = s->actuator.tip_torque_nm;
  /* the roll: schedule, then spin or duty-cycled spinning (as the needle model's) */
  int n = 0;
  st = bw_spec_roll_schedule(s, d->roll.sched, BW_ROLL_SCHEDULE_MAX, &n, err, errlen);
  if (st != BW_OK) return st;
  d->roll.nsched = n;
  if ((st = spec_roll_mode(s, &d->roll, err, errlen)) != BW_OK) return st;
  /* the start pose: robot.start_position_m, else the axis robot.depth_m below
   * the surface at the origin, or, with the container on, with its rear face
   * 10 mm from the container's rear wall (room ahead); robot.start_rpy_deg */
  bw_spec_start_pose(s, d->pos_m, d->quat);
  /* the reduced model's travel bound and, in check mode, its drag */
  bw_thrust_def td;
  st = bw_spec_thrust_def(s, &td, NULL, err, errlen);
  if (st != BW_OK) return st;
  d->diverge_x_m = td.diverge_x_m;
  d->check_1d = s->cosim.check_1d;
  if (d->check_1d) {
    d->check_fwd_n = td.drag_fwd_n;
    d->check_back_n = td.drag_back_n;
  }
  return BW_OK;
}

void bw_spec_start_pose(const bw_spec *s, double pos_m[3], double quat[4]) {
  int kp = bw_key_find("robot", "start_position_m");
  if (s->set[kp]) {
    for (int i = 0; i < 3; ++i) pos_m[i] = s->robot.start_position_m[i];
  } else {
    pos_m[0] = s->container.enabled ? -0.5 * s->container.size_m[0] + 0.01 : 0.0;
    pos_m[1] = 0.0;
    pos_m[2] = s->medium.surface_z_m - s->robot.depth_m;
  }
  rpy_quat(s->robot.start_rpy_deg, quat);
}

bw_status bw_spec_cosim_def(const bw_spec *s, bw_spec_cosim *x, char *err, size_t errlen) {
  bw_status st = bw_spec_validate(s, err, errlen);
  if (st != BW_OK) return st;
  bw_cosim_def *d = &x->def;
  *d = bw_cosim_default();
  bw_medium m;
  if ((st = bw_spec_medium(s, &m, err, errlen)) != BW_OK) return st;
  d->medium = m.def;
  d->engine = bw_engine_default();
  d->engine.dt_s = s->sim.dt_s;
  d->gravity_m_s2[0] = d->gravity_m_s2[1] = 0.0;
  d->gravity_m_s2[2] = -s->medium.gravity_m_s2;
  bw_spec_container(s, &d->engine.container);
  for (int i = 0; i < s->nobstacle; ++i)
    if ((st = obstacle_def(s, i, &x->obstacle[i], x->points_m[i], err, errlen)) != BW_OK) return st;
  d->nobstacle = s->nobstacle;
  d->obstacle = x->obstacle;
  if ((st = bw_spec_robot_def(s, &d->robot, err, errlen)) != BW_OK) return st;
  d->duration_s = s->sim.duration_s;
  d->sample_hz = s->sim.sample_hz;
  d->medium_every = s->cosim.medium_every;
  d->medium_every_deg = s->cosim.medium_every_deg;
  d->bounds_every = s->cosim.bounds_every;
  d->hold_n = s->cosim.hold_n;
  d->hold_nm = s->cosim.hold_nm;
  d->disturbed_res_m = s->cosim.disturbed_res_m;
  d->disturbed_max_bytes = bw_spec_map_budget_bytes(s);
  d->constraint_length_m = s->robot.constraint_length_m;
  d->weight = (bw_cosim_weight)s->cosim.weight;
  d->axial_resistance = (bw_cosim_axial)s->cosim.axial_resistance;
  return BW_OK;
}

/* a def part the library refused (st, part, index, its message msg),
 * reported against the scenario key that set it */
static bw_status def_part_error(const bw_spec *s, bw_status st, bw_cosim_def_part part, int index,
                                const char *msg, char *err, size_t errlen) {
  switch (part) {
  case BW_COSIM_DEF_ENGINE:
    return bw_spec_key_error(s, "sim", "dt_s", err, errlen, "engine: %s", msg);
  case BW_COSIM_DEF_OBSTACLE:
    return obstacle_error(s, index, msg, err, errlen);
  case BW_COSIM_DEF_DISTURBED:
    return bw_spec_key_error(s, "cosim", "disturbed_res_m", err, errlen, "%s", msg);
  default:
    /* the robot's bodies: a mass the engine refuses names its key */
    if (st == BW_EINPUT && strstr(msg, "body 'inner mass'"))
      return bw_spec_key_error(s, "robot", "inner_mass_kg", err, errlen, "%s", msg);
    if (st == BW_EINPUT && (strstr(msg, "body 'shell'") || strstr(msg, "body 'tip'")))
      return bw_spec_key_error(s, "robot", "shell_mass_kg", err, errlen, "%s", msg);
    /* a collision hull from the surface: the mesh file's, else the fin's (the
     * assembly says which part) */
    if ((st == BW_EINPUT || st == BW_EMESH) && strstr(msg, "hull"))
      return bw_spec_key_error(s, "robot",
                               strstr(msg, "robot tip:") ? (s->robot.tip_mesh[0] ? "tip_mesh"
                                                            : s->robot.fin_length_m > 0
                                                                ? "fin_thickness_m"
                                                                : "bevel_deg")
                               : s->robot.mesh[0] ? "mesh"
                                                  : "radius_m",
                               err, errlen, "%s", msg);
    if (st == BW_EMESH)
      return bw_spec_key_error(s, "robot", s->robot.mesh[0] ? "mesh" : "mesh_edge_m", err,
                               errlen, "%s", msg);
    return bw_errorf(st, err, errlen, "%s", msg);
  }
}

/* the scenario translated and built, after its budget (run: of a whole run,
 * else of its start pose): a one-shot co-simulation (*oc) or a model (*om);
 * a def part the library refuses is reported against its scenario key */
static bw_status spec_cosim_build(const bw_spec *s, int run, bw_cosim **oc, bw_cosim_model **om,
                                  bw_spec_cosim_edit edit, void *user, char *err, size_t errlen) {
  if (oc) *oc = NULL;
  if (om) *om = NULL;
  if (!s || (!oc && !om)) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no scenario");
  bw_status st = bw_spec_check_budget(s, run, err, errlen);
  if (st != BW_OK) return st;
  bw_spec_cosim *x = malloc(sizeof *x);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  st = bw_spec_cosim_def(s, x, err, errlen);
  if (st == BW_OK && edit) st = edit(&x->def, user, err, errlen);
  if (st == BW_OK) {
    bw_cosim_def_part part = BW_COSIM_DEF_NONE;
    int index = 0;
    char msg[1024] = "";
    /* both copy what the def points to: x may go */
    st = oc ? bw_cosim_create(&x->def, oc, &part, &index, msg, sizeof msg)
            : bw_cosim_model_create(&x->def, om, &part, &index, msg, sizeof msg);
    if (st != BW_OK) st = def_part_error(s, st, part, index, msg, err, errlen);
  }
  free(x);
  return st;
}

bw_status bw_spec_cosim_model(const bw_spec *s, bw_cosim_model **out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  return spec_cosim_build(s, 1, NULL, out, NULL, NULL, err, errlen);
}

bw_status bw_spec_cosim_create(const bw_spec *s, bw_cosim **out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  return spec_cosim_build(s, 1, out, NULL, NULL, NULL, err, errlen);
}

bw_status bw_spec_cosim_create_with(const bw_spec *s, bw_spec_cosim_edit edit, void *user,
                                    bw_cosim **out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  return spec_cosim_build(s, 1, out, NULL, edit, user, err, errlen);
}

bw_status bw_spec_cosim_create_pose(const bw_spec *s, bw_cosim **out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  return spec_cosim_build(s, 0, out, NULL, NULL, NULL, err, errlen);
}

/* bw_stroke_row_fn of reduced.pose_strokes = resolved: the stroke cells
 * at the body's pose (the world roll the shell's plus psi), the lateral
 * twists turned into the rolled body frame, and the shell's roll per metre
 * slid forward (the scenario spins: the co-simulation's at the pose's
 * (pitch, depth) nodes, bilinear, as the pose table's) */
static bw_status pose_stroke_row(void *user, const double pos_m[3], const double R[9], double psi_rad,
                                 bw_stroke_row *row, char *err, size_t errlen) {
  bw_spec_pose_cells *pc = user;
  const double roll = atan2(R[7], R[8]);
  const double pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
  const double depth = pc->spec.medium.surface_z_m - (pos_m[2] + 0.5 * pc->spec.robot.length_m * R[6]);
  stroke_cell sc;
  bw_status st = stroke_cells_at(pc, psi_rad + roll, pitch, depth, &sc, err, errlen);
  if (st != BW_OK) return st;
  row->fwd_n = sc.fwd_n, row->back_n = sc.back_n;
  stroke_to_body(sc.lat, roll, row->fwd);
  stroke_to_body(sc.lat + 4, roll, row->back);
  row->tip_resist_nm[0] = sc.resist[0], row->tip_resist_nm[1] = sc.resist[1];
  row->roll_per_m = 0.0;
  if (pc->spin) {
    const double w0 = bw_wall_time();
    double fj, fk;
    const int j0 = stroke_axis(pitch, pc->pitch0_rad, pc->pitch_step_rad, pc->jlo, pc->jhi, &fj, &pc->stroke_clamped);
    const int k0 = stroke_axis(depth, pc->depth0_m, pc->depth_step_m, pc->klo, pc->khi, &fk, &pc->stroke_clamped);
    for (int c = 0; c < 4 && st == BW_OK; ++c) {
      const int dj = c & 1, dk = (c >> 1) & 1;
      const double w = (dj ? fj : 1 - fj) * (dk ? fk : 1 - fk);
      if (w == 0.0) continue;
      double rho = 0.0;
      const double pj = pc->pitch0_rad + (j0 + dj) * pc->pitch_step_rad, dk_m = pc->depth0_m + (k0 + dk) * pc->depth_step_m;
      char e2[1024];
      st = pose_node_roll(pc, pj, dk_m, &rho, e2, sizeof e2);
      if (st != BW_OK)
        bw_errorf(st, err, errlen, "the shell's roll at pitch %g deg, depth %g m: %s", pj / BW_DEG, dk_m, e2);
      row->roll_per_m += w * rho;
    }
    pc->stroke_solve_s += bw_wall_time() - w0;
  }
  return st;
}

bw_status bw_spec_reduced_def(const bw_spec *s, bw_spec_reduced *x, char *err, size_t errlen) {
  bw_reduced_def *d = &x->def;
  *d = bw_reduced_default();
  x->grid = NULL; /* releasable whatever fails below */
  x->cells = NULL;
  bw_status st = bw_spec_thrust_def(s, &d->thrust, &d->drag_source, err, errlen);
  if (st != BW_OK) return st;
  st = bw_spec_roll_schedule(s, x->roll, BW_ROLL_SCHEDULE_MAX, &d->nroll, err, errlen);
  if (st != BW_OK) return st;
  d->roll = x->roll;
  if ((st = bw_spec_needle_def_tab(s, 0.0, &d->needle, x->table, err, errlen)) != BW_OK) return st;
  if (s->reduced.kinematics == BW_KIN_POSE) {
    /* the start table stays (the needle's checks); the rows and a distance
     * duty cycle's clock (the forward sliding) come from the pose table */
    if ((st = bw_spec_pose_grid(s, &x->grid, &x->cells, err, errlen)) != BW_OK) return st;
    d->needle.row = bw_pose_grid_row;
    d->needle.row_forward = bw_pose_grid_forward;
    d->needle.row_roll = bw_pose_grid_roll;
    d->needle.row_user = x->grid;
    /* the first stroke from rest, at the start's pose and roll */
    double pos[3], q[4], R[9];
    bw_spec_start_pose(s, pos, q);
    bw_needle_quat_to_mat(q, R);
    const double L = s->robot.length_m;
    const double pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
    const double depth = s->medium.surface_z_m - (pos[2] + 0.5 * L * R[6]);
    const double shell_roll = atan2(R[7], R[8]);
    const double psi = shell_roll + bw_needle_roll_at(&d->needle, d->roll, d->nroll, 0.0);
    int n = 0, own = 0;
    /* (the resolved strokes start from rest themselves) */
    if (s->reduced.pose_strokes == BW_STROKES_MEAN &&
        (st = pose_start_profile(x->cells, psi, shell_roll, pitch, depth, x->start_gain, x->start_fgain,
                                 x->start_lateral, &n, &own, err, errlen)) != BW_OK) {
      bw_spec_reduced_release(x);
      return st;
    }
    d->needle.start_gain = n > 0 ? x->start_gain : NULL;
    d->needle.start_forward_gain = n > 0 ? x->start_fgain : NULL;
    d->needle.start_own = n > 0 && own;
    d->needle.start_lateral = n > 0 && own ? (const double(*)[4])x->start_lateral : NULL;
    d->needle.nstart = n;
    d->needle.start_dt_s = 1.0 / (BW_SPEC_START_N * d->thrust.freq_hz);
    if (s->reduced.pose_strokes == BW_STROKES_RESOLVED) {
      /* the thrust model stroke by stroke along the path (reduced.h):
       * the tip's rotor has the co-simulation's inertia at the start and
       * the motor of the actuator keys */
      bw_cosim *c = NULL;
      bw_cosim_roll_props rp;
      st = cell_cosim(x->cells, 0.0, x->cells->pitch0_rad, x->cells->depth0_m, &c, err, errlen);
      if (st == BW_OK) st = bw_cosim_roll_hold(c, &rp, err, errlen);
      bw_cosim_free(c);
      if (st != BW_OK) {
        bw_spec_reduced_release(x);
        return st;
      }
      d->stroke_row = pose_stroke_row;
      d->stroke_user = x->cells;
      d->stroke_dt_s = s->sim.dt_s;
      d->rotor.tip_inertia_kg_m2 = rp.tip_inertia_kg_m2;
      d->rotor.shell_inertia_kg_m2 = rp.shell_inertia_kg_m2;
      d->rotor.motor = bw_tipmotor_default();
      d->rotor.motor.rate_limit_deg_s = s->actuator.tip_rate_deg_s;
      d->rotor.motor.max_torque_nm = s->actuator.tip_torque_nm;
      d->rotor.dt_s = s->sim.dt_s;
    }
  }
  d->duration_s = s->sim.duration_s;
  d->sample_hz = s->sim.sample_hz;
  d->skip_cycles = s->sim.skip_cycles;
  d->radius_m = s->robot.radius_m;
  d->length_m = s->robot.length_m;
  d->constraint_length_m = s->robot.constraint_length_m;
  /* reduced.speed_m_s when set (NaN: the thrust model's mean velocity) */
  d->speed_m_s = s->reduced.speed_m_s;
  /* the path stops where the robot's axis leaves the sand or the container */
  d->bounded = 1;
  bw_spec_needle_bounds(s, &d->bounds);
  return BW_OK;
}

void bw_spec_needle_bounds(const bw_spec *s, bw_needle_bounds *b) {
  *b = bw_needle_bounds_default();
  b->length_m = s->robot.length_m;
  b->surface_z_m = s->medium.surface_z_m;
  b->container = s->container.enabled;
  for (int i = 0; i < 2; ++i) {
    b->box_min_m[i] = -0.5 * s->container.size_m[i];
    b->box_max_m[i] = 0.5 * s->container.size_m[i];
  }
  b->box_min_m[2] = s->medium.surface_z_m - s->container.size_m[2];
  b->box_max_m[2] = s->medium.surface_z_m + s->container.size_m[2]; /* open top */
}

bw_status bw_spec_reduced_run(const bw_spec *s, volatile sig_atomic_t *stop, bw_traj *traj,
                              bw_run_summary *sum, char *err, size_t errlen) {
  memset(traj, 0, sizeof *traj);
  memset(sum, 0, sizeof *sum);
  sum->model = "reduced";
  bw_spec_reduced *x = malloc(sizeof *x);
  if (!x) return bw_errorf(BW_ENOMEM, err, errlen, "out of memory");
  bw_status st = bw_spec_reduced_def(s, x, err, errlen);
  if (st == BW_OK) st = bw_spec_reduced_run_def(x, stop, traj, sum, err, errlen);
  bw_spec_reduced_release(x);
  free(x);
  return st;
}

bw_status bw_spec_reduced_run_def(bw_spec_reduced *x, volatile sig_atomic_t *stop, bw_traj *traj,
                                  bw_run_summary *sum, char *err, size_t errlen) {
  memset(traj, 0, sizeof *traj);
  memset(sum, 0, sizeof *sum);
  sum->model = "reduced";
  x->def.stop = stop;
  bw_status st = bw_reduced_run(&x->def, traj, sum, err, errlen);
  if (st == BW_OK && x->grid) st = bw_pose_grid_status(x->grid, err, errlen);
  if (st == BW_OK && x->grid) {
    long cells, clamped;
    double solve_s;
    bw_pose_grid_stats(x->grid, &cells, NULL, &clamped, &solve_s);
    sum->pose_cells = cells;
    sum->pose_clamped = clamped;
    sum->pose_solve_s = solve_s;
    if (x->def.stroke_row) {
      /* the stroke-resolved model's cells are its stroke cells */
      sum->pose_cells += x->cells->stroke_cells;
      sum->pose_solve_s += x->cells->stroke_solve_s;
      sum->pose_clamped += x->cells->stroke_clamped;
    }
    /* both models' cells are built on the stroke cells */
    if (x->cells) sum->pose_above_floor = x->cells->stroke_above_floor;
  }
  return st;
}

void bw_spec_reduced_release(bw_spec_reduced *x) {
  if (!x) return;
  bw_pose_grid_free(x->grid);
  bw_spec_pose_cells_free(x->cells);
  x->grid = NULL;
  x->cells = NULL;
  x->def.needle.row = NULL;
  x->def.needle.row_forward = NULL;
  x->def.stroke_row = NULL;
  x->def.stroke_user = NULL;
  x->def.needle.row_roll = NULL;
  x->def.needle.start_gain = NULL;
  x->def.needle.start_forward_gain = NULL;
  x->def.needle.start_own = 0;
  x->def.needle.start_lateral = NULL;
  x->def.needle.row_user = NULL;
}

bw_status bw_spec_fit_segments(const bw_spec *s, const bw_traj *t, bw_run_summary *sum, char *err,
                               size_t errlen) {
  bw_kin_point roll[BW_ROLL_SCHEDULE_MAX];
  int nroll;
  bw_status st = bw_spec_roll_schedule(s, roll, BW_ROLL_SCHEDULE_MAX, &nroll, err, errlen);
  if (st != BW_OK) return st;
  int spinning = s->steering.spin_deg_s != 0 || s->steering.spin_period_s > 0 ||
                 s->steering.spin_period_m > 0;
  return bw_run_fit_segments(roll, nroll, spinning, s->robot.constraint_length_m, t, sum, err,
                             errlen);
}

int bw_spec_snapshot_stride(const bw_spec *s) {
  int every = s->cosim.snapshot_every, max = s->cosim.snapshot_max;
  if (every <= 0) return 0;
  double nsamp = floor(s->sim.duration_s * s->sim.sample_hz + 1e-9) + 1.0;
  if (max <= 0 || floor((nsamp - 1.0) / every) + 1.0 <= max) return every;
  if (max == 1) return INT_MAX;
  /* the smallest multiple of every with floor((nsamp - 1) / stride) + 1 <= max */
  double m = ceil((nsamp - 1.0) / ((double)every * (max - 1)));
  double stride = m * every;
  return stride >= INT_MAX ? INT_MAX : (int)stride;
}

/* one key without effect: "file:line: section.key = value: <why>" */
static void unused(const bw_spec *s, bw_run_summary *sum, FILE *fp, const char *section,
                   const char *name, const char *why) {
  char at[1600];
  bw_spec_key_where(s, bw_key_find(section, name), at, sizeof at);
  bw_run_warn(sum, BW_WARN_KEY_IGNORED, 1, NAN, "%s: has no effect: %s", at, why);
  if (fp) fprintf(fp, "burrow: warning: %s: has no effect: %s\n", at, why);
}

static int key_set(const bw_spec *s, const char *section, const char *name) {
  int k = bw_key_find(section, name);
  return k >= 0 && s->set[k];
}

/* the first steering key the user set (roll, schedule or spin), or NULL */
static const char *steering_key(const bw_spec *s) {
  static const char *const names[] = {"roll_deg", "schedule", "spin_deg_s", "spin_period_s",
                                      "spin_period_m"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i)
    if (key_set(s, "steering", names[i])) return names[i];
  return NULL;
}

void bw_spec_warn_unused(const bw_spec *s, int cosim, bw_run_summary *sum, FILE *fp) {
  int spin_period = s->steering.spin_period_s > 0 || s->steering.spin_period_m > 0;
  if (key_set(s, "steering", "roll_deg") && s->steering.schedule[0])
    unused(s, sum, fp, "steering", "roll_deg", "steering.schedule overrides it");
  if (key_set(s, "steering", "spin_duty") && !spin_period)
    unused(s, sum, fp, "steering", "spin_duty",
           "no duty cycle without steering.spin_period_s or steering.spin_period_m");
  if (spin_period && s->steering.spin_duty == 0)
    unused(s, sum, fp, "steering", s->steering.spin_period_m > 0 ? "spin_period_m" : "spin_period_s",
           "steering.spin_duty = 0: the tip never spins");
  const char *steer = steering_key(s);
  if (cosim) {
    if (s->cosim.check_1d && steer)
      unused(s, sum, fp, "steering", steer, "cosim.check_1d = true: the robot rides a rail");
    else if (s->medium.law == BW_LAW_PAPER && steer)
      unused(s, sum, fp, "steering", steer,
             "medium.law = paper does not steer the 3D run (its lateral rows hold the robot; "
             "the bevel steers under rft)");
    if (s->medium.law == BW_LAW_PAPER) {
      if (key_set(s, "cosim", "weight"))
        unused(s, sum, fp, "cosim", "weight", "it applies under medium.law = rft only");
      if (key_set(s, "cosim", "axial_resistance"))
        unused(s, sum, fp, "cosim", "axial_resistance", "it applies under medium.law = rft only");
    }
    if (s->medium.law == BW_LAW_RFT && s->cosim.weight == BW_COSIM_WEIGHT_HELD && !s->cosim.check_1d) {
      /* held: heave and pitch are held, so only the in-plane part of a turn acts */
      int out_of_plane = s->steering.spin_deg_s != 0 || spin_period;
      bw_kin_point roll[BW_ROLL_SCHEDULE_MAX];
      int nroll = 0;
      char e[256];
      if (bw_spec_roll_schedule(s, roll, BW_ROLL_SCHEDULE_MAX, &nroll, e, sizeof e) == BW_OK)
        for (int i = 0; i < nroll; ++i) out_of_plane |= fabs(sin(roll[i].value)) > 1e-9;
      if (out_of_plane && steer)
        unused(s, sum, fp, "steering", steer,
               "in part: under cosim.weight = held heave and pitch are held, so only the "
               "in-plane part cos(psi) of the bevel's turn acts (bearing or balance steer in 3D)");
    }
  } else {
    /* the tabulated and pose-dependent models solve the balance in the
     * weight mode */
    const int tabulated = s->medium.law == BW_LAW_RFT && (s->reduced.kinematics == BW_KIN_TABLE ||
                                                          s->reduced.kinematics == BW_KIN_POSE);
    if (key_set(s, "cosim", "weight") && !tabulated)
      unused(s, sum, fp, "cosim", "weight",
             "the reduced model has no weight mode (but for reduced.kinematics = table or pose)");
  }
  if (s->reduced.kinematics != BW_KIN_TABLE && s->reduced.kinematics != BW_KIN_POSE &&
      (!cosim || s->sim.model == BW_MODEL_REDUCED)) {
    if (key_set(s, "reduced", "table_step_deg"))
      unused(s, sum, fp, "reduced", "table_step_deg",
             "it applies under reduced.kinematics = table or pose only");
    if (key_set(s, "reduced", "table_scale"))
      unused(s, sum, fp, "reduced", "table_scale",
             "it applies under reduced.kinematics = table or pose only");
  }
}
