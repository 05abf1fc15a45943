/* robot/assembly.c — the robot's three bodies in the engine, its internal
 * forces, the inner friction as a bounded impulse, the tip motor loop and the
 * 1-D check mode (docs/robot.md) */
#include "assembly.h"
#include "thrust.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


#define HULL_DIRS 128    /* support directions sampled for a part's collision hull */
#define ROBOT_DOUBLES 12 /* the robot's own saved state (below) */

struct bw_robot {
  bw_robot_def def;
  bw_engine *e;
  bw_engine_body body[BW_ROBOT_NBODY];
  bw_engine_joint slider; /* shell (body1) - inner (body2): position = x = s1 - s2 */
  bw_engine_joint hinge;  /* tip (body1) - shell (body2): angle = psi */
  bw_engine_joint rail;   /* check_1d: shell on a slider to the world */
  bw_engine_stick stick;  /* shell against the medium */
  bw_engine_stick tip_stick; /* tip against the medium (its roll; off until set) */
  bw_mesh mesh[BW_ROBOT_NBODY]; /* shell and tip (+ fin) meshes, body frames */
  double pos0_m[3], axis0[3];   /* initial shell origin and axis e0, world */
  double fc_n;            /* inner friction bound mu1 m2 g, N */
  /* changing state (saved with the engine's) */
  double psi_rad;         /* unwrapped hinge angle */
  double hinge_last_rad;  /* last raw hinge angle, (-pi, pi] */
  double psi_target_rad;
  double solenoid_n;
  int eta, impact;
  double friction_n;      /* friction on the shell in the last step */
  int inner_stuck;
  double slid_m;          /* distance the shell slid forward (+e), m: a distance-based
                             duty cycle's clock */
  int drive_off;          /* the solenoid switched off (bw_robot_set_solenoid) */
};

bw_robot_def bw_robot_default(void) {
  bw_robot_def d;
  memset(&d, 0, sizeof d);
  d.geometry = bw_robot_geometry_default();
  d.mesh_path = NULL;
  d.tip_mesh_path = NULL;
  d.mesh_scale_m_per_unit = 1.0;
  d.mass_model = BW_ROBOT_MASS_SHELL;
  /* Table II: the reduced thrust model's defaults are the one source */
  const bw_thrust_def t = bw_thrust_default();
  d.shell_mass_kg = t.shell_mass_kg;
  d.inner_mass_kg = t.inner_mass_kg;
  d.inner_friction = t.inner_friction;
  d.spring_n_m = t.spring_n_m;
  d.impact_spring_n_m = t.impact_spring_n_m;
  d.impact_gap_m = t.impact_gap_m;
  d.stop_side = t.stop_side == BW_THRUST_STOP_FRONT ? BW_ROBOT_STOP_FRONT : BW_ROBOT_STOP_REAR;
  d.gravity_m_s2 = t.gravity_m_s2;
  d.inner_radius_m = 0.012;
  d.inner_length_m = 0.05;
  d.inner_centre_x_m = 0.0;
  d.diverge_x_m = t.diverge_x_m;
  d.solenoid = bw_solenoid_default();
  d.roll = bw_roll_default();
  d.tip_motor = bw_tipmotor_default();
  d.pos_m[0] = 0.0;
  d.pos_m[1] = 0.0;
  d.pos_m[2] = -0.045;
  d.quat[0] = 1.0;
  d.quat[1] = d.quat[2] = d.quat[3] = 0.0;
  d.collide = 1;
  d.check_1d = 0;
  /* the reduced model's cylinder drag at Table II and 45 mm depth */
  d.check_fwd_n = t.drag_fwd_n;
  d.check_back_n = t.drag_back_n;
  return d;
}

static int finite_pos(double v) { return isfinite(v) && v > 0.0; }
static int finite_nonneg(double v) { return isfinite(v) && v >= 0.0; }

bw_status bw_robot_check(const bw_robot_def *d, char *err, size_t errlen) {
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "robot: no def");
  bw_status st = bw_robot_geometry_check(&d->geometry, err, errlen);
  if (st != BW_OK) return st;
  if (d->mesh_path && !d->tip_mesh_path)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot: mesh = %s needs tip_mesh (the rotating part)", d->mesh_path);
  if (!d->mesh_path && d->tip_mesh_path)
    return bw_errorf(BW_EINPUT, err, errlen, "robot: tip_mesh = %s needs mesh (the shell)",
                     d->tip_mesh_path);
  if (!finite_pos(d->mesh_scale_m_per_unit))
    return bw_errorf(BW_EINPUT, err, errlen, "robot: mesh_scale_m_per_unit = %g: must be > 0",
                     d->mesh_scale_m_per_unit);
  if (d->mass_model != BW_ROBOT_MASS_SOLID && d->mass_model != BW_ROBOT_MASS_SHELL)
    return bw_errorf(BW_EINPUT, err, errlen, "robot: unknown mass_model %d", (int)d->mass_model);
  const struct {
    const char *name;
    double v;
    int pos;
  } f[] = {{"shell_mass_kg", d->shell_mass_kg, 1},   {"inner_mass_kg", d->inner_mass_kg, 1},
           {"inner_friction", d->inner_friction, 0}, {"spring_n_m", d->spring_n_m, 0},
           {"impact_spring_n_m", d->impact_spring_n_m, 0},
           {"impact_gap_m", d->impact_gap_m, 0},     {"gravity_m_s2", d->gravity_m_s2, 0},
           {"inner_radius_m", d->inner_radius_m, 1}, {"inner_length_m", d->inner_length_m, 1},
           {"diverge_x_m", d->diverge_x_m, 1},
           {"check_fwd_n", d->check_fwd_n, 0},       {"check_back_n", d->check_back_n, 0}};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; ++i)
    if (f[i].pos ? !finite_pos(f[i].v) : !finite_nonneg(f[i].v))
      return bw_errorf(BW_EINPUT, err, errlen, "robot: %s = %g: must be %s", f[i].name, f[i].v,
                       f[i].pos ? "> 0" : ">= 0");
  if (!isfinite(d->inner_centre_x_m))
    return bw_errorf(BW_EINPUT, err, errlen, "robot: inner_centre_x_m is not finite");
  if (d->stop_side != BW_ROBOT_STOP_REAR && d->stop_side != BW_ROBOT_STOP_FRONT)
    return bw_errorf(BW_EINPUT, err, errlen, "robot: unknown stop_side %d", (int)d->stop_side);
  if (!d->mesh_path && !(d->inner_radius_m < d->geometry.radius_m))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "robot: inner_radius_m = %g: must be below the shell radius %g",
                     d->inner_radius_m, d->geometry.radius_m);
  double qn = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!isfinite(d->quat[i])) return bw_errorf(BW_EINPUT, err, errlen, "robot: quat not finite");
    qn += d->quat[i] * d->quat[i];
  }
  if (!(qn > 1e-12)) return bw_errorf(BW_EINPUT, err, errlen, "robot: quat is zero");
  for (int i = 0; i < 3; ++i)
    if (!isfinite(d->pos_m[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "robot: pos_m is not finite");
  if ((st = bw_solenoid_check(&d->solenoid, err, errlen)) != BW_OK) return st;
  if ((st = bw_roll_check(&d->roll, err, errlen)) != BW_OK) return st;
  return bw_tipmotor_check(&d->tip_motor, err, errlen);
}

/* ---- small vector helpers ---- */

static void to_engine_mass(const bw_robot_mass *m, bw_engine_mass *o) {
  o->mass_kg = m->mass_kg;
  for (int i = 0; i < 3; ++i) o->com_m[i] = m->com_m[i];
  o->inertia[0] = m->inertia[0];
  o->inertia[1] = m->inertia[4];
  o->inertia[2] = m->inertia[8];
  o->inertia[3] = m->inertia[1];
  o->inertia[4] = m->inertia[2];
  o->inertia[5] = m->inertia[5];
}

/* a convex collision hull for a part: the mesh vertices that are extreme in
 * HULL_DIRS directions spread over the sphere (a Fibonacci lattice); the
 * engine's hull takes at most 256 points, a mesh at 2 mm has thousands */
static bw_status add_hull(bw_engine *e, bw_engine_body b, const bw_mesh *m, char *err,
                          size_t errlen) {
  int idx[HULL_DIRS], n = 0;
  const double ga = BW_PI * (3.0 - sqrt(5.0));
  for (int k = 0; k < HULL_DIRS; ++k) {
    double z = 1.0 - (2.0 * k + 1.0) / HULL_DIRS, r = sqrt(1.0 - z * z);
    double d[3] = {r * cos(ga * k), r * sin(ga * k), z};
    int best = 0;
    double bv = -INFINITY;
    for (int i = 0; i < m->nvert; ++i) {
      double v = bw_dot3(d, &m->vert[3 * i]);
      if (v > bv) bv = v, best = i;
    }
    int seen = 0;
    for (int j = 0; j < n; ++j) seen |= idx[j] == best;
    if (!seen) idx[n++] = best;
  }
  /* ODE's convex shapes want their frame origin inside the hull: put it at
   * the points' mean (the body origin is on the rear face, outside the tip) */
  double pts[HULL_DIRS * 3], c0[3] = {0, 0, 0};
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c) c0[c] += m->vert[3 * idx[j] + c] / n;
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c) pts[3 * j + c] = m->vert[3 * idx[j] + c] - c0[c];
  bw_engine_shape_def s = bw_engine_shape_default(BW_ENGINE_SHAPE_HULL);
  for (int c = 0; c < 3; ++c) s.pos_m[c] = c0[c];
  s.points_m = pts;
  s.npoints = n;
  return bw_engine_body_add_shape(e, b, &s, err, errlen);
}

static double mesh_x_extreme(const bw_mesh *m, int max) {
  double v = max ? -INFINITY : INFINITY;
  for (int i = 0; i < m->nvert; ++i) v = max ? fmax(v, m->vert[3 * i]) : fmin(v, m->vert[3 * i]);
  return v;
}

/* m without its facets in the plane x = plane_x facing nsign x */
static bw_status drop_plane(const bw_mesh *m, double plane_x, double tol, double nsign,
                            bw_mesh *out, char *err, size_t errlen) {
  int *tri = malloc(sizeof(int) * 3 * (size_t)m->nfacet);
  if (!tri) return bw_errorf(BW_ENOMEM, err, errlen, "robot: out of memory for the mesh");
  int nt = 0;
  for (int i = 0; i < m->nfacet; ++i) {
    int inner = fabs(m->cx[i] - plane_x) <= tol && nsign * m->nx[i] > 0.999999;
    if (inner) continue;
    for (int k = 0; k < 3; ++k) tri[3 * nt + k] = m->tri[3 * i + k];
    ++nt;
  }
  bw_status st = bw_mesh_from_triangles(m->vert, m->nvert, tri, nt, out, err, errlen);
  if (st == BW_OK) bw_mesh_set_precision(out, m->vert_rel_eps);
  free(tri);
  return st;
}

bw_status bw_robot_facing_meshes(const bw_mesh *shell, const bw_mesh *tip, bw_mesh *shell_out,
                                 bw_mesh *tip_out, char *err, size_t errlen) {
  double xs = mesh_x_extreme(shell, 1), xt = mesh_x_extreme(tip, 0);
  double rel = fmax(shell->vert_rel_eps, tip->vert_rel_eps);
  double tol = 1e-9 + 8.0 * rel * fmax(fabs(xs), fabs(xt));
  double plane = fabs(xs - xt) <= tol ? 0.5 * (xs + xt) : NAN;
  bw_status st = drop_plane(shell, plane, tol, +1.0, shell_out, err, errlen);
  if (st != BW_OK) return st;
  st = drop_plane(tip, plane, tol, -1.0, tip_out, err, errlen);
  if (st != BW_OK) bw_mesh_free(shell_out);
  return st;
}

/* robot-surface view of a medium mesh (shares its arrays) */
static bw_robot_surface surface_of(const bw_mesh *m) {
  bw_robot_surface s = {m->nvert, m->vert, m->nfacet, m->tri};
  return s;
}

bw_status bw_robot_surface_mesh(const bw_robot_surface *parts, int nparts, bw_mesh *out, char *err,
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
    return bw_errorf(BW_ENOMEM, err, errlen, "robot: out of memory for the mesh");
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

bw_status bw_robot_meshes(const bw_robot_def *d, bw_mesh *shell, bw_mesh *tip, int *bad_file,
                          char *err, size_t errlen) {
  if (bad_file) *bad_file = 0;
  memset(shell, 0, sizeof *shell);
  memset(tip, 0, sizeof *tip);
  if (d->mesh_path || d->tip_mesh_path) {
    if (!d->mesh_path || !d->tip_mesh_path) {
      if (bad_file) *bad_file = d->mesh_path ? 2 : 1;
      return bw_errorf(BW_EINPUT, err, errlen, d->mesh_path ? "needs tip_mesh (the rotating part)"
                                                            : "needs mesh (the shell)");
    }
    bw_status st = bw_mesh_load(d->mesh_path, d->mesh_scale_m_per_unit, shell, err, errlen);
    if (st != BW_OK) {
      if (bad_file) *bad_file = 1;
      return st;
    }
    st = bw_mesh_load(d->tip_mesh_path, d->mesh_scale_m_per_unit, tip, err, errlen);
    if (st != BW_OK) {
      if (bad_file) *bad_file = 2;
      bw_mesh_free(shell);
    }
    return st;
  }
  /* the parametric robot: the shell, and the tip + fin merged into one mesh */
  bw_robot_mesh rm;
  bw_status st = bw_robot_mesh_build(&d->geometry, &rm, err, errlen);
  if (st != BW_OK) return st;
  st = bw_robot_surface_mesh(&rm.part[BW_ROBOT_PART_SHELL], 1, shell, err, errlen);
  if (st == BW_OK) {
    st = bw_robot_surface_mesh(&rm.part[BW_ROBOT_PART_TIP], 2, tip, err, errlen);
    if (st != BW_OK) bw_mesh_free(shell);
  }
  bw_robot_mesh_free(&rm);
  return st;
}

bw_status bw_robot_medium_mesh(const bw_robot_def *d, bw_mesh *out, int *bad_file, char *err,
                               size_t errlen) {
  memset(out, 0, sizeof *out);
  if (bad_file) *bad_file = 0;
  if (d->mesh_path && !d->tip_mesh_path) {
    /* one mesh: the whole body, nothing to take apart */
    bw_status st = bw_mesh_load(d->mesh_path, d->mesh_scale_m_per_unit, out, err, errlen);
    if (st != BW_OK && bad_file) *bad_file = 1;
    return st;
  }
  bw_mesh shell, tip, fs, ft;
  bw_status st = bw_robot_meshes(d, &shell, &tip, bad_file, err, errlen);
  if (st != BW_OK) return st;
  st = bw_robot_facing_meshes(&shell, &tip, &fs, &ft, err, errlen);
  bw_mesh_free(&shell);
  bw_mesh_free(&tip);
  if (st != BW_OK) return st;
  bw_robot_surface parts[2] = {{fs.nvert, fs.vert, fs.nfacet, fs.tri},
                               {ft.nvert, ft.vert, ft.nfacet, ft.tri}};
  st = bw_robot_surface_mesh(parts, 2, out, err, errlen);
  if (st == BW_OK) bw_mesh_set_precision(out, fmax(fs.vert_rel_eps, ft.vert_rel_eps));
  bw_mesh_free(&fs);
  bw_mesh_free(&ft);
  return st;
}

void bw_robot_free(bw_robot *r) {
  if (!r) return;
  for (int i = 0; i < BW_ROBOT_NBODY; ++i) bw_mesh_free(&r->mesh[i]);
  free(r);
}

bw_status bw_robot_build(bw_engine *e, const bw_robot_def *def, bw_robot **out, char *err,
                         size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "robot: no output");
  *out = NULL;
  if (!e) return bw_errorf(BW_EINPUT, err, errlen, "robot: no engine");
  bw_status st = bw_robot_check(def, err, errlen);
  if (st != BW_OK) return st;
  bw_robot *r = calloc(1, sizeof *r);
  if (!r) return bw_errorf(BW_ENOMEM, err, errlen, "robot: out of memory");
  r->def = *def;
  r->def.mesh_path = r->def.tip_mesh_path = NULL; /* not kept: the caller's strings */
  r->e = e;

  /* meshes */
  st = bw_robot_meshes(def, &r->mesh[BW_ROBOT_SHELL], &r->mesh[BW_ROBOT_TIP], NULL, err, errlen);
  if (st != BW_OK) goto fail;

  /* mass properties: shell_mass_kg over the shell and tip parts (fin included) */
  bw_robot_mass shell_m, tip_m;
  {
    bw_robot_mesh rm;
    memset(&rm, 0, sizeof rm);
    rm.part[BW_ROBOT_PART_SHELL] = surface_of(&r->mesh[BW_ROBOT_SHELL]);
    rm.part[BW_ROBOT_PART_TIP] = surface_of(&r->mesh[BW_ROBOT_TIP]);
    st = bw_robot_mass_properties(&rm, def->shell_mass_kg, def->mass_model, NULL, &shell_m,
                                  &tip_m, err, errlen);
    if (st != BW_OK) goto fail;
  }

  /* the inner mass sits in the middle of the fixed shell part unless placed */
  double cx = def->inner_centre_x_m;
  if (cx == 0.0) {
    double lo = INFINITY, hi = -INFINITY;
    const bw_mesh *m = &r->mesh[BW_ROBOT_SHELL];
    for (int i = 0; i < m->nvert; ++i) {
      lo = fmin(lo, m->vert[3 * i]);
      hi = fmax(hi, m->vert[3 * i]);
    }
    cx = 0.5 * (lo + hi);
  }

  /* the initial axis: the first column of the initial rotation (the quaternion
   * is checked by bw_robot_check) */
  bw_pose p0;
  bw_pose_from_quat(&p0, def->pos_m, def->quat, NULL, 0);
  for (int i = 0; i < 3; ++i) {
    r->pos0_m[i] = def->pos_m[i];
    r->axis0[i] = p0.rot[3 * i];
  }

  const char *names[BW_ROBOT_NBODY] = {"shell", "inner mass", "tip"};
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body_def bd = bw_engine_body_default();
    bd.name = names[b];
    if (b == BW_ROBOT_INNER) {
      bw_engine_mass_cylinder(def->inner_mass_kg, def->inner_radius_m, def->inner_length_m, 0,
                              &bd.mass);
      for (int i = 0; i < 3; ++i) bd.pos_m[i] = def->pos_m[i] + cx * r->axis0[i];
    } else {
      to_engine_mass(b == BW_ROBOT_SHELL ? &shell_m : &tip_m, &bd.mass);
      for (int i = 0; i < 3; ++i) bd.pos_m[i] = def->pos_m[i];
    }
    for (int i = 0; i < 4; ++i) bd.quat[i] = def->quat[i];
    if (b == BW_ROBOT_TIP) {
      /* the tip starts at the roll's first angle, psi(0): its frame is the
       * shell's rolled by psi about the axis (q = q_shell (cos psi/2, sin psi/2, 0, 0)) */
      double h = 0.5 * bw_roll_at(&def->roll, 0.0, 0.0), c = cos(h), s = sin(h);
      const double *q = def->quat;
      bd.quat[0] = q[0] * c - q[1] * s;
      bd.quat[1] = q[1] * c + q[0] * s;
      bd.quat[2] = q[2] * c + q[3] * s;
      bd.quat[3] = q[3] * c - q[2] * s;
    }
    st = bw_engine_body_create(e, &bd, &r->body[b], err, errlen);
    if (st != BW_OK) goto fail;
  }

  st = bw_engine_slider_create(e, r->body[BW_ROBOT_SHELL], r->body[BW_ROBOT_INNER], r->axis0,
                               &r->slider, err, errlen);
  if (st != BW_OK) goto fail;
  st = bw_engine_hinge_create(e, r->body[BW_ROBOT_TIP], r->body[BW_ROBOT_SHELL], def->pos_m,
                              r->axis0, &r->hinge, err, errlen);
  if (st != BW_OK) goto fail;
  st = bw_engine_stick_create(e, r->body[BW_ROBOT_SHELL], &r->stick, err, errlen);
  if (st == BW_OK)
    st = bw_engine_stick_create(e, r->body[BW_ROBOT_TIP], &r->tip_stick, err, errlen);
  if (st != BW_OK) goto fail;

  if (def->collide && !def->check_1d) {
    /* which part's hull failed is said: the caller names the key behind it */
    char msg[512];
    const char *part = "shell";
    st = add_hull(e, r->body[BW_ROBOT_SHELL], &r->mesh[BW_ROBOT_SHELL], msg, sizeof msg);
    if (st == BW_OK) {
      part = "tip";
      st = add_hull(e, r->body[BW_ROBOT_TIP], &r->mesh[BW_ROBOT_TIP], msg, sizeof msg);
    }
    if (st != BW_OK) {
      bw_errorf(st, err, errlen, "robot %s: collision hull: %s", part, msg);
      goto fail;
    }
  }

  if (def->check_1d) {
    /* confined to the axis: the shell rides a rail to the world; the medium is
     * the stick row along e0 with the reduced model's bounds */
    st = bw_engine_slider_create(e, r->body[BW_ROBOT_SHELL], BW_ENGINE_WORLD, r->axis0, &r->rail,
                                 err, errlen);
    if (st != BW_OK) goto fail;
    bw_engine_stick_bounds sb;
    memset(&sb, 0, sizeof sb);
    sb.nlin = 1;
    for (int i = 0; i < 3; ++i) sb.lin_axis[0][i] = r->axis0[i];
    sb.lin_fwd_n[0] = def->check_fwd_n;
    sb.lin_back_n[0] = def->check_back_n;
    st = bw_engine_stick_set(e, r->stick, &sb, err, errlen);
    if (st != BW_OK) goto fail;
  } else {
    r->rail.id = -1;
  }

  r->fc_n = def->inner_friction * def->inner_mass_kg * def->gravity_m_s2;
  if (r->fc_n > 0.0 && (st = bw_engine_slider_motor(e, r->slider, 0.0, r->fc_n)) != BW_OK) {
    st = bw_errorf(st, err, errlen, "robot: inner friction bound %g N refused", r->fc_n);
    goto fail;
  }
  r->inner_stuck = 1;
  r->psi_target_rad = bw_roll_at(&def->roll, bw_engine_time(e), 0.0);
  r->psi_rad = bw_roll_at(&def->roll, 0.0, 0.0); /* the hinge reads 0 there */
  r->slid_m = 0.0;
  *out = r;
  return BW_OK;
fail:
  bw_robot_free(r);
  return st;
}

/* a duty cycle counted in distance slid forward */
static int roll_by_distance(const bw_roll_def *d) {
  return d->mode == BW_NEEDLE_ROLL_DUTY && d->duty_basis == BW_NEEDLE_DUTY_DISTANCE;
}

/* the shell's velocity along its own axis, m/s */
static double shell_axial_speed(const bw_robot *r) {
  bw_engine_body_state s;
  if (bw_engine_body_get(r->e, r->body[BW_ROBOT_SHELL], &s) != BW_OK) return 0.0;
  double v[3], e[3] = {s.rot[0], s.rot[3], s.rot[6]};
  bw_engine_body_point_velocity(r->e, r->body[BW_ROBOT_SHELL], s.pos_m, v);
  return bw_dot3(v, e);
}

bw_status bw_robot_pre_step(bw_robot *r, char *err, size_t errlen) {
  if (!r) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  const bw_robot_def *d = &r->def;
  double t = bw_engine_time(r->e), dt = bw_engine_dt(r->e);
  double x, xdot;
  bw_engine_slider_position(r->e, r->slider, &x, &xdot);
  /* springs -k1 x - J k2 (x - b) on the shell, J and the stop's contact point
   * b = +-x_c as the reduced model (thrust.h) */
  const int rear = d->stop_side == BW_ROBOT_STOP_REAR;
  const double b = rear ? d->impact_gap_m : -d->impact_gap_m;
  r->impact = rear ? x > d->impact_gap_m : -x > d->impact_gap_m;
  double fs = -d->spring_n_m * x - (r->impact ? d->impact_spring_n_m * (x - b) : 0.0);
  r->eta = r->drive_off ? 0 : bw_solenoid_eta(&d->solenoid, t);
  r->solenoid_n = r->drive_off ? 0.0 : bw_solenoid_force(&d->solenoid, t, x);
  bw_status st = bw_engine_slider_add_force(r->e, r->slider, fs + r->solenoid_n);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "robot: slider force refused");
  /* tip motor: position loop with the target's rate fed forward (a
   * distance-based duty cycle advances with the distance slid forward: its
   * rate is the one at the shell's current axial speed) */
  double ds = roll_by_distance(&d->roll) ? fmax(shell_axial_speed(r), 0.0) * dt : 0.0;
  double tgt = bw_roll_at(&d->roll, t, r->slid_m);
  double tgt1 = bw_roll_at(&d->roll, t + dt, r->slid_m + ds);
  r->psi_target_rad = tgt;
  double w = bw_tipmotor_rate(&d->tip_motor, r->psi_rad, tgt, (tgt1 - tgt) / dt);
  st = bw_engine_hinge_motor(r->e, r->hinge, w, d->tip_motor.max_torque_nm);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "robot: hinge motor refused");
  return BW_OK;
}

static double rel_rate(const bw_robot *r) {
  double xdot;
  bw_engine_slider_position(r->e, r->slider, NULL, &xdot);
  return xdot;
}

static void after_step(bw_robot *r, double f, int stuck) {
  r->friction_n = f;
  r->inner_stuck = stuck;
  double a;
  bw_engine_hinge_angle(r->e, r->hinge, &a, NULL);
  double da = a - r->hinge_last_rad;
  /* unwrap: the tip turns far less than pi in one step */
  da -= 2.0 * BW_PI * floor(da / (2.0 * BW_PI) + 0.5);
  r->psi_rad += da;
  r->hinge_last_rad = a;
  /* the distance slid forward (what a distance-based duty cycle counts; kept
   * only for one: it costs a body read per step) */
  if (roll_by_distance(&r->def.roll))
    r->slid_m += fmax(shell_axial_speed(r), 0.0) * bw_engine_dt(r->e);
}

static bw_status step_friction(bw_robot *r, char *err, size_t errlen);

bw_status bw_robot_step(bw_robot *r, char *err, size_t errlen) {
  if (!r) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  bw_status st = step_friction(r, err, errlen);
  if (st != BW_OK) return st;
  double x;
  bw_engine_slider_position(r->e, r->slider, &x, NULL);
  if (!(fabs(x) <= r->def.diverge_x_m))
    return bw_errorf(BW_EDIVERGED, err, errlen,
                     "diverged at t = %.9g s: body 'inner mass': |x| = %g m exceeds "
                     "diverge_x_m = %g m",
                     bw_engine_time(r->e), fabs(x), r->def.diverge_x_m);
  return BW_OK;
}

/* one engine step; the inner friction is the slider's motor (vel 0, bound
 * mu1 m2 g, set at build), solved by the LCP with everything else: it holds
 * the inner mass while the force needed is below the bound (stuck), else
 * slides against the bound */
static bw_status step_friction(bw_robot *r, char *err, size_t errlen) {
  bw_status st = bw_engine_step(r->e, err, errlen);
  if (st != BW_OK) return st;
  double f = 0.0;
  if (r->fc_n > 0.0) bw_engine_slider_motor_force(r->e, r->slider, &f);
  /* at the bound the LCP clamps the row's force to exactly +-fc (the feedback's
   * axial projection rounds it): inside the bound means held */
  int stuck = r->fc_n > 0.0 ? fabs(f) < r->fc_n * (1.0 - 1e-9) : rel_rate(r) == 0.0;
  after_step(r, f, stuck);
  return BW_OK;
}

bw_status bw_robot_advance(bw_robot *r, long nsteps, char *err, size_t errlen) {
  for (long i = 0; i < nsteps; ++i) {
    bw_status st = bw_robot_pre_step(r, err, errlen);
    if (st == BW_OK) st = bw_robot_step(r, err, errlen);
    if (st != BW_OK) return st;
  }
  return BW_OK;
}

bw_engine *bw_robot_engine(bw_robot *r) { return r ? r->e : NULL; }

bw_engine_body bw_robot_engine_body(const bw_robot *r, bw_robot_body b) {
  if (!r || (int)b < 0 || b >= BW_ROBOT_NBODY) return (bw_engine_body){-2};
  return r->body[b];
}

const bw_mesh *bw_robot_body_mesh(const bw_robot *r, bw_robot_body b) {
  if (!r || (b != BW_ROBOT_SHELL && b != BW_ROBOT_TIP)) return NULL;
  return &r->mesh[b];
}

bw_status bw_robot_body_pose(const bw_robot *r, bw_robot_body b, bw_pose *pose,
                             bw_twist *twist) {
  if (!r || (int)b < 0 || b >= BW_ROBOT_NBODY) return BW_EINPUT;
  bw_engine_body_state s;
  bw_status st = bw_engine_body_get(r->e, r->body[b], &s);
  if (st != BW_OK) return st;
  if (pose) {
    for (int i = 0; i < 3; ++i) pose->pos_m[i] = s.pos_m[i];
    for (int i = 0; i < 9; ++i) pose->rot[i] = s.rot[i];
  }
  if (twist) {
    st = bw_engine_body_point_velocity(r->e, r->body[b], s.pos_m, twist->v_m_s);
    for (int i = 0; i < 3; ++i) twist->w_rad_s[i] = s.omega_rad_s[i];
  }
  return st;
}

bw_status bw_robot_add_wrench(bw_robot *r, bw_robot_body b, const double force_n[3],
                              const double moment_nm[3], const double ref_m[3]) {
  if (!r || (int)b < 0 || b >= BW_ROBOT_NBODY || !force_n || !ref_m) return BW_EINPUT;
  bw_status st = bw_engine_body_add_force(r->e, r->body[b], force_n, ref_m);
  if (st == BW_OK && moment_nm) st = bw_engine_body_add_torque(r->e, r->body[b], moment_nm);
  return st;
}

bw_status bw_robot_set_stick(bw_robot *r, const bw_engine_stick_bounds *bd, char *err,
                             size_t errlen) {
  if (!r) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  return bw_engine_stick_set(r->e, r->stick, bd, err, errlen);
}

bw_status bw_robot_set_tip_stick(bw_robot *r, const bw_engine_stick_bounds *bd, char *err,
                                 size_t errlen) {
  if (!r) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  return bw_engine_stick_set(r->e, r->tip_stick, bd, err, errlen);
}

bw_status bw_robot_stick_enable(bw_robot *r, int on) {
  if (!r) return BW_EINPUT;
  return bw_engine_stick_enable(r->e, r->stick, on);
}

bw_engine_stick bw_robot_stick(const bw_robot *r) {
  return r ? r->stick : (bw_engine_stick){-1};
}

double bw_robot_tip_roll(const bw_robot *r) { return r ? r->psi_rad : 0.0; }

bw_status bw_robot_get_snapshot(const bw_robot *r, bw_robot_snapshot *o) {
  if (!r || !o) return BW_EINPUT;
  memset(o, 0, sizeof *o);
  o->t_s = bw_engine_time(r->e);
  bw_engine_body_state s;
  bw_status st = bw_engine_body_get(r->e, r->body[BW_ROBOT_SHELL], &s);
  if (st != BW_OK) return st;
  for (int i = 0; i < 3; ++i) o->axis[i] = s.rot[3 * i];
  double d[3] = {s.pos_m[0] - r->pos0_m[0], s.pos_m[1] - r->pos0_m[1],
                 s.pos_m[2] - r->pos0_m[2]};
  o->s1_m = bw_dot3(d, r->axis0);
  double v[3];
  bw_engine_body_point_velocity(r->e, r->body[BW_ROBOT_SHELL], s.pos_m, v);
  o->v1_m_s = bw_dot3(v, o->axis);
  bw_engine_slider_position(r->e, r->slider, &o->x_m, &o->xdot_m_s);
  o->solenoid_n = r->solenoid_n;
  o->eta = r->eta;
  o->impact = r->impact;
  o->inner_friction_n = r->friction_n;
  o->psi_rad = r->psi_rad;
  o->psi_target_rad = r->psi_target_rad;
  o->slid_m = r->slid_m;
  o->shell_stuck = fabs(o->v1_m_s) <= 1e-12;
  o->inner_stuck = r->inner_stuck;
  o->code = (bw_robot_state_code)((o->shell_stuck ? 0 : 1) + (o->inner_stuck ? 0 : 2));
  return BW_OK;
}

size_t bw_robot_state_size(const bw_robot *r) {
  return r ? ROBOT_DOUBLES + bw_engine_state_size(r->e) : 0;
}

bw_status bw_robot_save(const bw_robot *r, double *buf, size_t n, char *err, size_t errlen) {
  if (!r || !buf) return bw_errorf(BW_EINPUT, err, errlen, "robot save: NULL argument");
  if (n < bw_robot_state_size(r))
    return bw_errorf(BW_EINPUT, err, errlen, "robot save: buffer of %zu doubles, %zu needed", n,
                     bw_robot_state_size(r));
  double *o = buf;
  *o++ = 5.0e6; /* tags a robot state */
  *o++ = r->psi_rad;
  *o++ = r->hinge_last_rad;
  *o++ = r->psi_target_rad;
  *o++ = r->solenoid_n;
  *o++ = r->eta;
  *o++ = r->impact;
  *o++ = r->friction_n;
  *o++ = r->inner_stuck;
  *o++ = r->slid_m;
  *o++ = r->drive_off;
  *o++ = 0.0;
  return bw_engine_save(r->e, o, n - ROBOT_DOUBLES, err, errlen);
}

bw_status bw_robot_restore(bw_robot *r, const double *buf, size_t n, char *err,
                           size_t errlen) {
  if (!r || !buf) return bw_errorf(BW_EINPUT, err, errlen, "robot restore: NULL argument");
  if (n < bw_robot_state_size(r) || buf[0] != 5.0e6)
    return bw_errorf(BW_EINPUT, err, errlen, "robot restore: not a state of this robot");
  bw_status st = bw_engine_restore(r->e, buf + ROBOT_DOUBLES, n - ROBOT_DOUBLES, err, errlen);
  if (st != BW_OK) return st;
  const double *p = buf + 1;
  r->psi_rad = *p++;
  r->hinge_last_rad = *p++;
  r->psi_target_rad = *p++;
  r->solenoid_n = *p++;
  r->eta = (int)*p++;
  r->impact = (int)*p++;
  r->friction_n = *p++;
  r->inner_stuck = (int)*p++;
  r->slid_m = *p++;
  r->drive_off = (int)*p++;
  return BW_OK;
}

const bw_robot_def *bw_robot_get_def(const bw_robot *r) { return r ? &r->def : NULL; }

bw_status bw_robot_set_roll(bw_robot *r, const bw_roll_def *roll, char *err, size_t errlen) {
  if (!r || !roll) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  bw_status st = bw_roll_check(roll, err, errlen);
  if (st != BW_OK) return st;
  r->def.roll = *roll;
  return BW_OK;
}

bw_status bw_robot_set_solenoid(bw_robot *r, const bw_solenoid_def *s, int on, char *err,
                                size_t errlen) {
  if (!r || !s) return bw_errorf(BW_EINPUT, err, errlen, "robot: NULL");
  bw_status st = bw_solenoid_check(s, err, errlen);
  if (st != BW_OK) return st;
  r->def.solenoid = *s;
  r->drive_off = !on;
  return BW_OK;
}

int bw_robot_solenoid_on(const bw_robot *r) { return r && !r->drive_off; }
