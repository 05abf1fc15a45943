/* cosim/models.c — scenario -> model defs, and the reduced pipeline */
#define _POSIX_C_SOURCE 200809L
#include "models.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"


double bw_spec_fmax(const bw_spec *s) {
  return s->actuator.volts > 0 ? s->actuator.volts * s->actuator.newtons_per_volt : s->actuator.fmax_n;
}

bw_status bw_spec_thrust_def(const bw_spec *s, bw_thrust_def *d, const char **drag_source,
                             char *err, size_t errlen) {
  *d = bw_thrust_default();
  d->shell_mass_kg = s->robot.shell_mass_kg;
  d->inner_mass_kg = s->robot.inner_mass_kg;
  d->inner_friction = s->robot.inner_friction;
  d->spring_n_m = s->robot.spring_n_m;
  d->impact_spring_n_m = s->robot.impact_spring_n_m;
  d->impact_gap_m = s->robot.impact_gap_m;
  d->stop_side = s->robot.stop_side == BW_STOP_FRONT ? BW_THRUST_STOP_FRONT : BW_THRUST_STOP_REAR;
  d->freq_hz = s->actuator.freq_hz;
  d->fmax_n = bw_spec_fmax(s);
  d->duty = s->actuator.duty;
  d->solenoid_coeff_n_m = s->actuator.solenoid_coeff_n_m;
  d->saturate = s->actuator.saturate;
  d->gravity_m_s2 = s->medium.gravity_m_s2;
  /* the paper's f1: the medium law's axial resistance at the robot's depth */
  double f1 = bw_thrust_cylinder_drag(s->medium.friction, s->medium.gamma,
                                      s->medium.density_kg_m3, s->medium.gravity_m_s2,
                                      s->robot.depth_m, s->robot.radius_m, s->robot.length_m);
  const char *src = "paper law, buried flat-ended cylinder (closed form)";
  d->drag_fwd_n = isnan(s->reduced.drag_fwd_n) ? f1 : s->reduced.drag_fwd_n;
  d->drag_back_n = isnan(s->reduced.drag_back_n) ? f1 : s->reduced.drag_back_n;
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
  if (st != BW_OK)
    return bw_spec_key_error(s, "medium", d.nlayer ? "layers" : "law", err, errlen, "%s", msg);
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
    /* blame the geometry key the scenario set last (the check names the field) */
    static const char *keys[] = {"radius_m", "length_m", "bevel_deg", "tip_collar_m", "mesh_edge_m",
                                 "fin_length_m", "fin_width_m", "fin_thickness_m"};
    const char *blame = "length_m";
    int best = -1;
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i) {
      int k = bw_key_find("robot", keys[i]);
      if (s->set[k] && s->origin[k].line > best) best = s->origin[k].line, blame = keys[i];
    }
    return bw_spec_key_error(s, "robot", blame, err, errlen, "%s", msg);
  }
  return BW_OK;
}

bw_status bw_surface_to_mesh(const bw_robot_surface *parts, int nparts, bw_mesh *out, char *err,
                             size_t errlen) {
  int nv = 0, nt = 0;
  for (int i = 0; i < nparts; ++i) {
    nv += parts[i].nvert;
    nt += parts[i].ntri;
  }
  double *v = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
  int *t = malloc(sizeof(int) * 3 * (size_t)(nt ? nt : 1));
  if (!v || !t) {
    free(v), free(t);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for the mesh");
  }
  int ov = 0, ot = 0;
  for (int i = 0; i < nparts; ++i) {
    if (parts[i].nvert == 0) continue; /* an absent part (no fin) */
    memcpy(v + 3 * ov, parts[i].vert, sizeof(double) * 3 * (size_t)parts[i].nvert);
    for (int k = 0; k < 3 * parts[i].ntri; ++k) t[3 * ot + k] = parts[i].tri[k] + ov;
    ov += parts[i].nvert;
    ot += parts[i].ntri;
  }
  bw_status st = bw_mesh_from_triangles(v, nv, t, nt, out, err, errlen);
  free(v), free(t);
  return st;
}

/* append mesh b to mesh a (both body frame) */
static bw_status mesh_join(bw_mesh *a, const bw_mesh *b, char *err, size_t errlen) {
  bw_robot_surface parts[2] = {{a->nvert, a->vert, a->nfacet, a->tri},
                               {b->nvert, b->vert, b->nfacet, b->tri}};
  bw_mesh out;
  bw_status st = bw_surface_to_mesh(parts, 2, &out, err, errlen);
  if (st != BW_OK) return st;
  bw_mesh_free(a);
  *a = out;
  return BW_OK;
}

bw_status bw_spec_robot_mesh(const bw_spec *s, bw_mesh *out, char *err, size_t errlen) {
  char msg[1200];
  if (s->robot.mesh[0]) {
    bw_status st = bw_mesh_load(s->robot.mesh, s->robot.mesh_scale, out, msg, sizeof msg);
    if (st != BW_OK) return bw_spec_key_error(s, "robot", "mesh", err, errlen, "%s", msg), st;
    if (s->robot.tip_mesh[0]) {
      bw_mesh tip;
      st = bw_mesh_load(s->robot.tip_mesh, s->robot.mesh_scale, &tip, msg, sizeof msg);
      if (st != BW_OK) {
        bw_mesh_free(out);
        return bw_spec_key_error(s, "robot", "tip_mesh", err, errlen, "%s", msg), st;
      }
      st = mesh_join(out, &tip, err, errlen);
      bw_mesh_free(&tip);
      if (st != BW_OK) bw_mesh_free(out);
      return st;
    }
    return BW_OK;
  }
  if (s->robot.tip_mesh[0])
    return bw_spec_key_error(s, "robot", "tip_mesh", err, errlen, "needs robot.mesh for the shell");
  bw_robot_geometry_def g;
  bw_status st = bw_spec_geometry(s, &g, err, errlen);
  if (st != BW_OK) return st;
  bw_robot_mesh rm;
  if ((st = bw_robot_mesh_build(&g, &rm, err, errlen)) != BW_OK) return st;
  st = bw_surface_to_mesh(rm.part, BW_ROBOT_PART_COUNT, out, err, errlen);
  bw_robot_mesh_free(&rm);
  return st;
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

bw_status bw_spec_add_obstacles(const bw_spec *s, bw_engine *e, char *err, size_t errlen) {
  static const bw_engine_shape_type types[] = {BW_ENGINE_SHAPE_BOX, BW_ENGINE_SHAPE_SPHERE,
                                               BW_ENGINE_SHAPE_HULL};
  for (int i = 0; i < s->nobstacle; ++i) {
    const bw_obstacle_spec *o = &s->obstacle[i];
    const char *file = o->file > 0 ? s->files[o->file - 1] : "--set";
    int pline = o->key_line[5] > 0 ? o->key_line[5] : o->line; /* points_m's own line */
    bw_engine_obstacle_def d = bw_engine_obstacle_default(types[o->type]);
    d.name = o->name;
    d.mu = o->friction;
    memcpy(d.shape.pos_m, o->center_m, sizeof d.shape.pos_m);
    /* R = Rz(yaw) Ry(pitch) Rx(roll) as a quaternion */
    double r = 0.5 * o->rpy_deg[0] * BW_DEG, p = 0.5 * o->rpy_deg[1] * BW_DEG,
           y = 0.5 * o->rpy_deg[2] * BW_DEG;
    d.shape.quat[0] = cos(r) * cos(p) * cos(y) + sin(r) * sin(p) * sin(y);
    d.shape.quat[1] = sin(r) * cos(p) * cos(y) - cos(r) * sin(p) * sin(y);
    d.shape.quat[2] = cos(r) * sin(p) * cos(y) + sin(r) * cos(p) * sin(y);
    d.shape.quat[3] = cos(r) * cos(p) * sin(y) - sin(r) * sin(p) * cos(y);
    memcpy(d.shape.sides_m, o->size_m, sizeof d.shape.sides_m);
    d.shape.radius_m = o->radius_m;
    double pts[3 * 256];
    if (o->type == BW_OBST_HULL) {
      int n = parse_points(o->points_m, pts, 256);
      if (n < 4)
        return bw_errorf(BW_EINPUT, err, errlen,
                         "%s:%d: obstacle.%s.points_m = %s: expected at least 4 points \"x,y,z; x,y,z; ...\" "
                         "(at most 256)", file, pline, o->name, o->points_m);
      d.shape.points_m = pts;
      d.shape.npoints = n;
    }
    bw_engine_obstacle h;
    char msg[1024];
    if (bw_engine_obstacle_create(e, &d, &h, msg, sizeof msg) != BW_OK)
      return bw_errorf(BW_EINPUT, err, errlen, "%s:%d: [obstacle.%s]: %s", file, o->line, o->name, msg);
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

bw_status bw_spec_needle_def(const bw_spec *s, double speed_m_s, bw_needle_def *d, char *err,
                             size_t errlen) {
  *d = bw_needle_default();
  d->curvature_per_m = tan(s->steering.phi0_deg * BW_DEG) / s->robot.constraint_length_m;
  d->speed_m_s = speed_m_s;
  d->pos0_m[0] = 0;
  d->pos0_m[1] = 0;
  d->pos0_m[2] = -s->robot.depth_m;
  if (s->steering.spin_period_s > 0 && s->steering.spin_deg_s != 0)
    return bw_spec_key_error(s, "steering", "spin_period_s", err, errlen,
                             "duty-cycled spinning and steering.spin_deg_s exclude each other");
  if (s->steering.spin_period_s > 0) {
    d->mode = BW_NEEDLE_ROLL_DUTY;
    d->duty_period_s = s->steering.spin_period_s;
    d->duty = s->steering.spin_duty;
  } else if (s->steering.spin_deg_s != 0) {
    d->mode = BW_NEEDLE_ROLL_SPIN;
    d->spin_rate_rad_s = s->steering.spin_deg_s * BW_DEG;
  }
  return BW_OK;
}

bw_status bw_reduced_run(const bw_spec *s, bw_traj *traj, bw_run_summary *sum, char *err,
                         size_t errlen) {
  double wall0 = bw_wall_time();
  memset(sum, 0, sizeof *sum);
  sum->model = "reduced";
  sum->duration_s = s->sim.duration_s;
  bw_thrust_def td;
  bw_status st = bw_spec_thrust_def(s, &td, &sum->drag_source, err, errlen);
  if (st != BW_OK) return st;
  sum->drag_fwd_n = td.drag_fwd_n;
  sum->drag_back_n = td.drag_back_n;
  bw_kin_point roll[256];
  int nroll;
  st = bw_spec_roll_schedule(s, roll, 256, &nroll, err, errlen);
  if (st != BW_OK) return st;

  /* thrust model over whole cycles covering the duration */
  int ncyc = (int)ceil(s->sim.duration_s * td.freq_hz - 1e-9);
  if (ncyc < 1) ncyc = 1;
  int n = (int)floor(s->sim.duration_s * s->sim.sample_hz + 1e-9) + 1;
  st = bw_traj_alloc(traj, n, err, errlen);
  if (st != BW_OK) return st;
  bw_thrust_sample *ts = malloc(sizeof *ts * (size_t)n);
  double *times = malloc(sizeof *times * (size_t)n);
  bw_needle_pose *np = malloc(sizeof *np * (size_t)n);
  if (!ts || !times || !np) {
    free(ts), free(times), free(np);
    return bw_errorf(BW_ENOMEM, err, errlen, "out of memory for %d samples", n);
  }
  bw_thrust_run_opts o = bw_thrust_run_default();
  o.cycles = ncyc;
  o.skip_cycles = s->sim.skip_cycles < ncyc ? s->sim.skip_cycles : ncyc - 1;
  o.sample_hz = s->sim.sample_hz;
  o.samples = ts;
  o.sample_cap = (size_t)n;
  bw_thrust_summary th;
  st = bw_thrust_run(&td, &o, &th, err, errlen);
  sum->steps = (long)th.events;
  if (st == BW_EDIVERGED) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err);
  } else if (st != BW_OK) {
    free(ts), free(times), free(np);
    return st;
  }
  double v = sum->diverged ? 0.0 : th.mean_velocity_m_s;
  sum->thrust_mean_velocity_m_s = sum->diverged ? NAN : v;
  int nvalid = (int)(th.samples < (size_t)n ? th.samples : (size_t)n);
  if (sum->diverged) n = nvalid;

  bw_needle_def nd;
  st = bw_spec_needle_def(s, v, &nd, err, errlen);
  for (int i = 0; i < n; ++i) times[i] = i / s->sim.sample_hz;
  if (st == BW_OK) st = bw_needle_sample(&nd, roll, nroll, times, n, np, err, errlen);
  if (st != BW_OK) {
    free(ts), free(times), free(np);
    return st;
  }
  for (int i = 0; i < n; ++i) {
    traj->t[i] = times[i];
    memcpy(&traj->pos[3 * i], np[i].pos_m, sizeof np[i].pos_m);
    memcpy(&traj->quat[4 * i], np[i].quat, sizeof np[i].quat);
    traj->rpy[3 * i] = np[i].roll_rad;
    traj->rpy[3 * i + 1] = np[i].pitch_rad;
    traj->rpy[3 * i + 2] = np[i].yaw_rad;
    traj->psi[i] = np[i].psi_rad;
    traj->s_rel[i] = ts[i].s2 - ts[i].s1;
    traj->v_axial[i] = ts[i].v1;
    traj->f_solenoid[i] = ts[i].force;
    traj->state[i] = (int)ts[i].state;
  }
  traj->n = n;
  free(ts), free(times), free(np);
  sum->net_displacement_m = v * (n > 0 ? traj->t[n - 1] : 0);
  sum->mean_axial_speed_m_s = v;
  bw_run_finish_summary(traj, sum);
  /* the reduced model's swept soil: the shell's cross-section along the path */
  sum->disturbed_volume_m3 = BW_PI * s->robot.radius_m * s->robot.radius_m *
                             (sum->path_length_m + s->robot.length_m);
  st = bw_run_fit_segments(s, traj, sum, err, errlen);
  sum->wall_time_s = bw_wall_time() - wall0;
  sum->realtime_factor = sum->wall_time_s > 0 ? s->sim.duration_s / sum->wall_time_s : INFINITY;
  if (st != BW_OK) return st;
  if (sum->diverged) return bw_errorf(BW_EDIVERGED, err, errlen, "%s", sum->diverged_msg);
  return BW_OK;
}
