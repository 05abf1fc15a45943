/* cosim/cosim.c — the co-simulation: model (built once, read-only) and data
 * (one run), the step, the medium providers (cosim.h, docs/cosim.md,
 * docs/library.md) */
#include "cosim.h"

#include "steer.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PART_SHELL = BW_COSIM_PART_SHELL, PART_TIP = BW_COSIM_PART_TIP, NPART = BW_COSIM_NPART };

/* the kernel provider's model part: the def's law and, for the roll's static
 * friction under a steering law, the paper law on the same bed */
typedef struct {
  bw_medium medium;
  bw_medium paper;
  int has_paper;
} kernel_model;

struct bw_cosim_model {
  bw_cosim_def def;                 /* as given; obstacle, its hull points and the robot's
                                       mesh paths point at the copies below */
  bw_engine_obstacle_def *obstacle; /* def.nobstacle copies */
  double *obstacle_points;          /* their hull points */
  char *mesh_path, *tip_mesh_path;
  kernel_model kernel;              /* the default provider's model part */
  const bw_medium_provider *prov;
  const void *prov_user;
  bw_mesh mesh[NPART];              /* medium-facing meshes, body frames (interface removed) */
  bw_disturbed_body sweep;          /* the robot as a cylinder for the map */
  double ref_x_m;                   /* reference point on the axis (body frame x), m */
  double axis_x_m[2];               /* rear face (shell mesh), tip's front: body frame x, m */
  double length_m;                  /* the robot's length (rear face to the tip's front), m */
  double mass_kg[BW_ROBOT_NBODY];
  double gravity[3];
  int rate_indep;                   /* the provider answers probes (stick bounds, drive) */
  int rft;                          /* ... and steers (the quasi-static balance) */
  int check_1d;
  int steer;                        /* rft && !check_1d */
  int qs_n;                         /* 2 (held: s2, k3) or 4 */
  long nsteps;                      /* engine steps of the duration */
  int nsamp;                        /* samples of the duration */
  int engine_inited;
};

/* the bounds of the stick rows the steps use until their next refresh */
typedef struct {
  /* lateral (e2, e3) and angular (e, e2, e3) stick bounds, refreshed every
   * cosim.bounds_every steps */
  double lat_fwd_n[2], lat_back_n[2];
  double ang_fwd_nm[3], ang_back_nm[3];
  /* the tip's roll against the medium: its own stick row about the axis with
   * the tip's roll resistance (+e / -e, N m); the shell's roll bound is its
   * own plus its static friction (refresh_bounds) */
  double tip_roll_nm[2];
  double ax_twist_n[2]; /* the law's axial resistance at the solved twist, N */
} stick_bounds;

/* what a data keeps across a reset (data_init puts it back after clearing
 * the rest) */
typedef struct {
  int engine_inited;
  bw_cosim_hooks hooks;
  /* bw_cosim_data_create_at: the robot's start pose and roll instead of the
   * model's */
  int own_start;
  double pos_m[3], quat[4];
  bw_roll_def roll;
} data_keep;

struct bw_cosim_data {
  const bw_cosim_model *m;
  bw_engine *e;
  bw_robot *r;
  bw_disturbed *map;
  void *prov;                    /* the provider's run instance */
  double *facet_force[NPART];    /* snapshot scratch, N (nfacet x 3) */
  data_keep keep;                /* what a reset keeps */
  /* the stick bounds (refresh_bounds, qs_solve): what a query between steps
   * also evaluates and puts back (query_keep) */
  stick_bounds sb;
  /* axial bounds and drive wrenches, refreshed every cosim.medium_every steps:
   * drive_*[part][d], d = 0 moving forward, 1 backward, 2 at rest; full_* the
   * law's whole wrench (the drive plus its axial part) */
  double ax_fwd_n, ax_back_n;
  double drive_f[NPART][3][3], drive_m[NPART][3][3];
  double full_f[NPART][3][3], full_m[NPART][3][3];
  int last_dir;                  /* direction d of the last step's motion */
  /* a state-dependent provider's wrench of the last step */
  double dyn_f[NPART][3], dyn_m[NPART][3];
  double last_ref[3];
  /* quasi-static steering (rft, docs/cosim.md): the shell's lateral motion
   * per unit axial speed, r = (s2, s3, k2, k3), at which the medium's lateral
   * wrench and the weight mode's part of gravity balance, for forward [0] and
   * backward [1] motion (steer.h) */
  bw_steer_state qs[2];
  double psi_refresh_rad;     /* the tip's roll at the last medium refresh, rad */
  /* time means of the axial resistance while the shell slides (summary) */
  double ax_pure_sum, ax_twist_sum;
  long ax_count;
  long step;
  long contacts_dropped;    /* the engine's count at the last check */
  long contacts_degenerate; /* the engine's degenerate-contact count at the last check */
  long engine_messages;     /* the engine's ODE-message count at the last check */
  /* the run */
  int begun;                /* sample 0 recorded */
  int next;                 /* next sample index */
  long every;               /* steps between progress calls */
  double net;               /* integral of the shell's axial velocity, m */
  double wall_s;            /* wall time inside the steps, s */
  bw_cosim_run_state run;
  bw_status status;         /* how a failed run ended */
  char msg[512];            /* and its message */
  bw_traj traj;
  bw_run_summary sum;       /* warnings, stop and divergence messages as they come */
  bw_cosim_profile prof;
};

/* the one-shot wrapper */
struct bw_cosim {
  const bw_cosim_model *m;
  bw_cosim_model *owned; /* m when c built it (NULL: bw_cosim_create_at's, the caller's) */
  bw_cosim_data *d;
  int ran;
};

/* core.h's dot product (the steering solve spells it dot3) */
#define dot3 bw_dot3

/* world point body_x along the body's +x axis from its origin */
static void axis_point(const bw_pose *p, double x, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = p->pos_m[i] + x * p->rot[3 * i];
}

/* the twist of a body about the world point ref (v of ref, omega) */
static void twist_at(const bw_pose *p, const bw_twist *tw, const double ref[3], bw_twist *out) {
  double d[3] = {ref[0] - p->pos_m[0], ref[1] - p->pos_m[1], ref[2] - p->pos_m[2]};
  const double *w = tw->w_rad_s;
  out->v_m_s[0] = tw->v_m_s[0] + w[1] * d[2] - w[2] * d[1];
  out->v_m_s[1] = tw->v_m_s[1] + w[2] * d[0] - w[0] * d[2];
  out->v_m_s[2] = tw->v_m_s[2] + w[0] * d[1] - w[1] * d[0];
  for (int i = 0; i < 3; ++i) out->w_rad_s[i] = w[i];
}

static double mesh_x_extreme(const bw_mesh *m, int max) {
  double v = max ? -INFINITY : INFINITY;
  for (int i = 0; i < m->nvert; ++i) v = max ? fmax(v, m->vert[3 * i]) : fmin(v, m->vert[3 * i]);
  return v;
}

/* ---- the kernel provider ---- */

typedef struct {
  const kernel_model *km;
  const bw_mesh *mesh[NPART];
  bw_medium_work work[NPART];
  bw_disturbed *map;
} kernel_run;

static unsigned kernel_caps(const void *user) {
  const kernel_model *km = user;
  return BW_MEDIUM_RATE_INDEPENDENT | (km->medium.def.law == BW_LAW_RFT ? BW_MEDIUM_STEERS : 0u);
}

static void kernel_close(void *inst) {
  kernel_run *k = inst;
  if (!k) return;
  for (int p = 0; p < NPART; ++p) bw_medium_work_free(&k->work[p]);
  free(k);
}

static bw_status kernel_open(const void *user, const bw_medium_setup *s, void **inst, char *err,
                             size_t errlen) {
  *inst = NULL;
  kernel_run *k = calloc(1, sizeof *k);
  if (!k) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  k->km = user; /* the model's kernel_model */
  k->map = s->map;
  for (int p = 0; p < NPART; ++p) {
    k->mesh[p] = s->mesh[p];
    bw_status st = bw_medium_work_init(&k->work[p], s->mesh[p], err, errlen);
    if (st != BW_OK) {
      kernel_close(k);
      return st;
    }
  }
  *inst = k;
  return BW_OK;
}

static bw_status kernel_eval(void *inst, int part, const bw_pose *pose, int n,
                             const bw_twist *tw, const double ref_m[3], unsigned flags,
                             double *facet_force_n, bw_medium_result *out, char *err,
                             size_t errlen) {
  kernel_run *k = inst;
  if (part < 0 || part >= NPART || n < 0 || n > BW_MEDIUM_MAX_TWISTS)
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: medium query part %d, %d twists", part, n);
  /* one twist (or none) through bw_medium_eval, several in one pass */
  if (n <= 1)
    return bw_medium_eval(&k->km->medium, k->mesh[part], &k->work[part], pose, n == 1 ? tw : NULL,
                          ref_m, k->map, flags, facet_force_n, out, err, errlen);
  return bw_medium_eval_twists(&k->km->medium, k->mesh[part], &k->work[part], pose, n, tw, ref_m,
                               k->map, out, err, errlen);
}

static bw_status kernel_holding(void *inst, int part, const bw_pose *pose, const double ref_m[3],
                                double *bound_n, char *err, size_t errlen) {
  kernel_run *k = inst;
  *bound_n = 0.0;
  if (!k->km->has_paper) return BW_OK;
  bw_medium_result rp;
  bw_status st = bw_medium_eval(&k->km->paper, k->mesh[part], &k->work[part], pose, NULL, ref_m,
                                k->map, 0, NULL, &rp, err, errlen);
  if (st == BW_OK) *bound_n = rp.friction_bound_n;
  return st;
}

static const bw_medium_provider kernel_provider = {
    "kernel", kernel_caps, kernel_open, kernel_close, kernel_eval, kernel_holding, NULL};

const bw_medium_provider *bw_medium_provider_kernel(void) { return &kernel_provider; }

/* ---- names and defaults ---- */
const char *bw_cosim_weight_name(bw_cosim_weight w) {
  return w == BW_COSIM_WEIGHT_HELD      ? "held"
         : w == BW_COSIM_WEIGHT_BEARING ? "bearing"
         : w == BW_COSIM_WEIGHT_BALANCE ? "balance"
                                        : "?";
}

bw_status bw_cosim_weight_parse(const char *name, bw_cosim_weight *out) {
  for (int w = 0; w < 3; ++w)
    if (name && strcmp(name, bw_cosim_weight_name((bw_cosim_weight)w)) == 0) {
      *out = (bw_cosim_weight)w;
      return BW_OK;
    }
  return BW_EINPUT;
}

const char *bw_cosim_axial_name(bw_cosim_axial a) {
  return a == BW_COSIM_AXIAL_PURE ? "axial" : a == BW_COSIM_AXIAL_TWIST ? "twist" : "?";
}

bw_status bw_cosim_axial_parse(const char *name, bw_cosim_axial *out) {
  for (int a = 0; a < 2; ++a)
    if (name && strcmp(name, bw_cosim_axial_name((bw_cosim_axial)a)) == 0) {
      *out = (bw_cosim_axial)a;
      return BW_OK;
    }
  return BW_EINPUT;
}

bw_cosim_def bw_cosim_default(void) {
  bw_cosim_def d;
  memset(&d, 0, sizeof d);
  d.gravity_m_s2[2] = -9.81;
  d.engine = bw_engine_default();
  d.engine.dt_s = 5e-4;
  d.robot = bw_robot_default();
  d.medium = bw_medium_default();
  d.nobstacle = 0;
  d.obstacle = NULL;
  d.duration_s = 60.0;
  d.sample_hz = 1000.0;
  d.medium_every = 40;
  d.medium_every_deg = 2.0;
  d.bounds_every = 400;
  d.hold_n = 100.0;
  d.hold_nm = 10.0;
  d.disturbed_res_m = 0.002;
  d.disturbed_max_bytes = 0.0;
  d.constraint_length_m = 0.2;
  d.weight = BW_COSIM_WEIGHT_BALANCE;
  d.axial_resistance = BW_COSIM_AXIAL_PURE;
  return d;
}

static bw_status refuse(bw_cosim_def_part *part, bw_cosim_def_part which, bw_status st) {
  if (part) *part = which;
  return st;
}

/* the loop settings (the parts check their own) */
static bw_status check_loop(const bw_cosim_def *d, char *err, size_t errlen) {
  if (!(d->duration_s > 0) || !isfinite(d->duration_s))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: duration_s = %g: must be > 0", d->duration_s);
  if (!(d->sample_hz > 0) || !isfinite(d->sample_hz))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: sample_hz = %g: must be > 0", d->sample_hz);
  if (!(d->medium_every_deg > 0) || !isfinite(d->medium_every_deg))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: medium_every_deg = %g: must be > 0",
                     d->medium_every_deg);
  if (d->medium_every < 1 || d->bounds_every < 1)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "cosim: medium_every = %d, bounds_every = %d: must be >= 1", d->medium_every,
                     d->bounds_every);
  if (!(d->hold_n >= 0) || !(d->hold_nm >= 0))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: hold_n = %g, hold_nm = %g: must be >= 0",
                     d->hold_n, d->hold_nm);
  if (!(d->constraint_length_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: constraint_length_m = %g: must be > 0",
                     d->constraint_length_m);
  for (int i = 0; i < 3; ++i)
    if (!isfinite(d->gravity_m_s2[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "cosim: gravity_m_s2 (%g, %g, %g): must be finite",
                       d->gravity_m_s2[0], d->gravity_m_s2[1], d->gravity_m_s2[2]);
  if (d->nobstacle < 0 || (d->nobstacle > 0 && !d->obstacle))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: %d obstacles without their defs",
                     d->nobstacle);
  return BW_OK;
}

void bw_cosim_model_free(bw_cosim_model *m) {
  if (!m) return;
  for (int p = 0; p < NPART; ++p) bw_mesh_free(&m->mesh[p]);
  free(m->obstacle);
  free(m->obstacle_points);
  free(m->mesh_path);
  free(m->tip_mesh_path);
  if (m->engine_inited) bw_engine_shutdown();
  free(m);
}

const bw_cosim_def *bw_cosim_model_def(const bw_cosim_model *m) { return m ? &m->def : NULL; }

static char *dup_str(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *o = malloc(n);
  if (o) memcpy(o, s, n);
  return o;
}

/* the def's pointed-to parts copied into m, and m->def pointing at them */
static bw_status copy_def(bw_cosim_model *m, const bw_cosim_def *d, char *err, size_t errlen) {
  m->def = *d;
  /* the one gravity, propagated: the engine's vector, the robot's and the
   * medium's g (the medium keeps its own in a weightless run) */
  const double *g = d->gravity_m_s2;
  double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  for (int i = 0; i < 3; ++i) m->def.engine.gravity_m_s2[i] = g[i];
  m->def.robot.gravity_m_s2 = gn;
  if (gn > 0) m->def.medium.gravity_m_s2 = gn;
  m->def.obstacle = NULL;
  m->def.robot.mesh_path = m->def.robot.tip_mesh_path = NULL;
  if (d->robot.mesh_path && !(m->mesh_path = dup_str(d->robot.mesh_path))) goto nomem;
  if (d->robot.tip_mesh_path && !(m->tip_mesh_path = dup_str(d->robot.tip_mesh_path)))
    goto nomem;
  m->def.robot.mesh_path = m->mesh_path;
  m->def.robot.tip_mesh_path = m->tip_mesh_path;
  if (d->nobstacle > 0) {
    size_t npt = 0;
    for (int i = 0; i < d->nobstacle; ++i)
      if (d->obstacle[i].shape.points_m && d->obstacle[i].shape.npoints > 0)
        npt += (size_t)d->obstacle[i].shape.npoints;
    m->obstacle = calloc((size_t)d->nobstacle, sizeof *m->obstacle);
    if (!m->obstacle) goto nomem;
    if (npt > 0 && !(m->obstacle_points = malloc(3 * npt * sizeof(double)))) goto nomem;
    size_t at = 0;
    for (int i = 0; i < d->nobstacle; ++i) {
      m->obstacle[i] = d->obstacle[i];
      const bw_engine_shape_def *sh = &d->obstacle[i].shape;
      if (sh->points_m && sh->npoints > 0) {
        memcpy(m->obstacle_points + 3 * at, sh->points_m, 3 * (size_t)sh->npoints * sizeof(double));
        m->obstacle[i].shape.points_m = m->obstacle_points + 3 * at;
        at += (size_t)sh->npoints;
      }
    }
    m->def.obstacle = m->obstacle;
  }
  return BW_OK;
nomem:
  return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
}

/* a world with the def's obstacles and the robot (d: the model's def) */
static bw_status build_world(const bw_cosim_def *d, bw_engine **e, bw_robot **r,
                             bw_cosim_def_part *part, int *index, char *err, size_t errlen) {
  *e = bw_engine_create(&d->engine, err, errlen);
  if (!*e) return refuse(part, BW_COSIM_DEF_ENGINE, BW_EINPUT);
  for (int i = 0; i < d->nobstacle; ++i) {
    bw_engine_obstacle h;
    bw_status st = bw_engine_obstacle_create(*e, &d->obstacle[i], &h, err, errlen);
    if (st != BW_OK) {
      if (index) *index = i;
      return refuse(part, BW_COSIM_DEF_OBSTACLE, st);
    }
  }
  bw_status st = bw_robot_build(*e, &d->robot, r, err, errlen);
  if (st != BW_OK) return refuse(part, BW_COSIM_DEF_ROBOT, st);
  return BW_OK;
}

/* the model; with keep_e/keep_r the scratch world is handed to the caller
 * (the one-shot wrapper's data adopts it instead of building another) */
static bw_status model_create(const bw_cosim_def *d, bw_cosim_model **out, bw_engine **keep_e,
                              bw_robot **keep_r, bw_cosim_def_part *part, int *index, char *err,
                              size_t errlen) {
  if (part) *part = BW_COSIM_DEF_NONE;
  if (index) *index = -1;
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no def");
  bw_status st = check_loop(d, err, errlen);
  if (st != BW_OK) return refuse(part, BW_COSIM_DEF_LOOP, st);
  bw_cosim_model *m = calloc(1, sizeof *m);
  if (!m) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  bw_engine *e = NULL;
  bw_robot *r = NULL;
  if ((st = copy_def(m, d, err, errlen)) != BW_OK) goto fail;
  d = &m->def;
  m->check_1d = d->robot.check_1d;
  if ((st = bw_medium_init(&m->kernel.medium, &d->medium, err, errlen)) != BW_OK) {
    refuse(part, BW_COSIM_DEF_MEDIUM, st);
    goto fail;
  }
  m->prov = d->provider ? d->provider : &kernel_provider;
  m->prov_user = d->provider ? d->provider_user : (const void *)&m->kernel;
  if (!m->prov->caps || !m->prov->open) {
    st = refuse(part, BW_COSIM_DEF_MEDIUM,
                bw_errorf(BW_EINPUT, err, errlen, "cosim: medium provider '%s' without caps/open",
                          m->prov->name ? m->prov->name : "?"));
    goto fail;
  }
  unsigned caps = m->prov->caps(m->prov_user);
  m->rate_indep = (caps & BW_MEDIUM_RATE_INDEPENDENT) != 0;
  m->rft = m->rate_indep && (caps & BW_MEDIUM_STEERS) != 0;
  if ((m->rate_indep && !m->prov->eval) || (!m->rate_indep && !m->prov->advance) ||
      (m->rft && !m->prov->holding)) {
    st = refuse(part, BW_COSIM_DEF_MEDIUM,
                bw_errorf(BW_EINPUT, err, errlen,
                          "cosim: medium provider '%s' lacks the functions its caps need",
                          m->prov->name ? m->prov->name : "?"));
    goto fail;
  }
  /* a state-dependent medium on the 1-D rail: the rail holds every motion
   * but the axial one, the bed's wrench acts, the rail's stick row holds
   * nothing (its bounds are the reduced model's drag, which the bed replaces) */
  if (!m->rate_indep && m->check_1d) m->def.robot.check_fwd_n = m->def.robot.check_back_n = 0.0;
  if ((st = bw_engine_init(err, errlen)) != BW_OK) goto fail;
  m->engine_inited = 1;
  if ((st = build_world(d, &e, &r, part, index, err, errlen)) != BW_OK) goto fail;

  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_mass bm;
    bw_engine_body_mass(e, bw_robot_engine_body(r, (bw_robot_body)b), &bm);
    m->mass_kg[b] = bm.mass_kg;
  }
  for (int i = 0; i < 3; ++i) m->gravity[i] = d->engine.gravity_m_s2[i];
  m->steer = m->rft && !m->check_1d;
  m->qs_n = d->weight == BW_COSIM_WEIGHT_HELD ? 2 : 4;
  if (d->weight != BW_COSIM_WEIGHT_HELD && d->weight != BW_COSIM_WEIGHT_BEARING &&
      d->weight != BW_COSIM_WEIGHT_BALANCE) {
    st = refuse(part, BW_COSIM_DEF_LOOP,
                bw_errorf(BW_EINPUT, err, errlen, "cosim: weight mode %d", (int)d->weight));
    goto fail;
  }
  if (d->axial_resistance != BW_COSIM_AXIAL_PURE && d->axial_resistance != BW_COSIM_AXIAL_TWIST) {
    st = refuse(part, BW_COSIM_DEF_LOOP,
                bw_errorf(BW_EINPUT, err, errlen, "cosim: axial resistance mode %d",
                          (int)d->axial_resistance));
    goto fail;
  }
  if (m->steer && !d->provider) {
    bw_medium_def pd = d->medium;
    pd.law = BW_LAW_PAPER;
    if ((st = bw_medium_init(&m->kernel.paper, &pd, err, errlen)) != BW_OK) goto fail;
    m->kernel.has_paper = 1;
  }
  /* the meshes the medium sees: shell and tip without their common face */
  {
    const bw_mesh *ms = bw_robot_body_mesh(r, BW_ROBOT_SHELL);
    const bw_mesh *mt = bw_robot_body_mesh(r, BW_ROBOT_TIP);
    st = bw_robot_facing_meshes(ms, mt, &m->mesh[PART_SHELL], &m->mesh[PART_TIP], err, errlen);
    if (st != BW_OK) goto fail;
    m->ref_x_m = 0.5 * mesh_x_extreme(mt, 1);
    m->length_m = mesh_x_extreme(mt, 1) - mesh_x_extreme(ms, 0);
    m->sweep.radius_m = d->robot.geometry.radius_m;
    m->sweep.length_m = mesh_x_extreme(mt, 1);
    m->sweep.mesh = NULL;
    /* the ends breached() checks every step: found once, not per step */
    m->axis_x_m[0] = mesh_x_extreme(&m->mesh[PART_SHELL], 0);
    m->axis_x_m[1] = mesh_x_extreme(&m->mesh[PART_TIP], 1);
  }
  {
    /* the map's resolution checked by the map itself (each run makes its own) */
    bw_disturbed *probe_map = NULL;
    st = bw_disturbed_create(d->disturbed_res_m, &probe_map, err, errlen);
    bw_disturbed_free(probe_map);
    if (st == BW_OK && !(d->disturbed_max_bytes >= 0 && isfinite(d->disturbed_max_bytes)))
      st = bw_errorf(BW_EINPUT, err, errlen, "disturbed_max_bytes = %g: must be >= 0",
                     d->disturbed_max_bytes);
    if (st != BW_OK) {
      refuse(part, BW_COSIM_DEF_DISTURBED, st);
      goto fail;
    }
  }
  m->nsteps = lround(d->duration_s / d->engine.dt_s);
  m->nsamp = (int)floor(d->duration_s * d->sample_hz + 1e-9) + 1;
  if (keep_e && keep_r) {
    *keep_e = e;
    *keep_r = r;
  } else {
    bw_robot_free(r);
    bw_engine_destroy(e);
  }
  *out = m;
  return BW_OK;
fail:
  bw_robot_free(r);
  bw_engine_destroy(e);
  bw_cosim_model_free(m);
  return st;
}

bw_status bw_cosim_model_create(const bw_cosim_def *d, bw_cosim_model **out,
                                bw_cosim_def_part *part, int *index, char *err, size_t errlen) {
  return model_create(d, out, NULL, NULL, part, index, err, errlen);
}

/* ---- data ---- */

/* what a data holds of its run, released (the struct and its hooks kept) */
static void data_release(bw_cosim_data *c) {
  if (c->prov && c->m->prov->close) c->m->prov->close(c->prov);
  c->prov = NULL;
  bw_robot_free(c->r);
  bw_engine_destroy(c->e);
  bw_disturbed_free(c->map);
  c->r = NULL;
  c->e = NULL;
  c->map = NULL;
  for (int p = 0; p < NPART; ++p) {
    free(c->facet_force[p]);
    c->facet_force[p] = NULL;
  }
  bw_traj_free(&c->traj);
}

void bw_cosim_data_free(bw_cosim_data *c) {
  if (!c) return;
  data_release(c);
  if (c->keep.engine_inited) bw_engine_shutdown();
  free(c);
}

static void sum_init(bw_cosim_data *c);

/* a data at the start on world e with robot r (made here when NULL; a world
 * handed in is the model's own scratch world, never a placed data's) */
static bw_status data_init(const bw_cosim_model *m, bw_cosim_data *c, bw_engine *e, bw_robot *r,
                           char *err, size_t errlen) {
  const data_keep keep = c->keep;
  memset(c, 0, sizeof *c);
  c->keep = keep;
  c->m = m;
  c->e = e;
  c->r = r;
  bw_status st = BW_OK;
  if (!c->e) {
    bw_cosim_def d = m->def; /* placed: the robot started and rolled as asked */
    if (keep.own_start) {
      memcpy(d.robot.pos_m, keep.pos_m, sizeof keep.pos_m);
      memcpy(d.robot.quat, keep.quat, sizeof keep.quat);
      d.robot.roll = keep.roll;
    }
    if ((st = build_world(&d, &c->e, &c->r, NULL, NULL, err, errlen)) != BW_OK) return st;
  }
  for (int p = 0; p < NPART; ++p) {
    c->facet_force[p] = calloc(3 * (size_t)m->mesh[p].nfacet_pad, sizeof(double));
    if (!c->facet_force[p]) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  }
  if ((st = bw_disturbed_create(m->def.disturbed_res_m, &c->map, err, errlen)) != BW_OK)
    return st;
  bw_medium_setup su;
  memset(&su, 0, sizeof su);
  for (int p = 0; p < NPART; ++p) su.mesh[p] = &m->mesh[p];
  su.medium = &m->def.medium;
  su.map = c->map;
  su.dt_s = m->def.engine.dt_s;
  su.gravity_m_s2 = m->gravity;
  if ((st = m->prov->open(m->prov_user, &su, &c->prov, err, errlen)) != BW_OK) return st;
  c->last_dir = 2;
  c->status = BW_OK;
  sum_init(c);
  return BW_OK;
}

/* a new data of m started as keep says (its own_start, pose and roll) */
static bw_status data_new(const bw_cosim_model *m, const data_keep *keep, bw_cosim_data **out,
                          char *err, size_t errlen) {
  bw_cosim_data *c = calloc(1, sizeof *c);
  if (!c) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  bw_status st = bw_engine_init(err, errlen);
  if (st != BW_OK) {
    free(c);
    return st;
  }
  c->keep = *keep;
  c->keep.engine_inited = 1;
  if ((st = data_init(m, c, NULL, NULL, err, errlen)) != BW_OK) {
    bw_cosim_data_free(c);
    return st;
  }
  *out = c;
  return BW_OK;
}

bw_status bw_cosim_data_create(const bw_cosim_model *m, bw_cosim_data **out, char *err,
                               size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  if (!m) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no model");
  const data_keep keep = {0};
  return data_new(m, &keep, out, err, errlen);
}

bw_status bw_cosim_data_create_at(const bw_cosim_model *m, const double pos_m[3], const double quat[4],
                                  const bw_roll_def *roll, bw_cosim_data **out, char *err,
                                  size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  if (!m || !pos_m || !quat) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no model or pose");
  double n2 = 0.0;
  for (int i = 0; i < 4; ++i) n2 += quat[i] * quat[i];
  for (int i = 0; i < 3; ++i)
    if (!isfinite(pos_m[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "cosim: start position %g, %g, %g m is not finite", pos_m[0],
                       pos_m[1], pos_m[2]);
  if (!(fabs(n2 - 1.0) < 1e-9))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: start orientation (%g, %g, %g, %g) is not a unit quaternion",
                     quat[0], quat[1], quat[2], quat[3]);
  /* a def can carry what its caller derived from the start pose: the 1-D
   * check's rail drag, a state-dependent bed laid out around the start
   * (the DEM coupling's); those models are not placed elsewhere */
  if (m->check_1d || !m->rate_indep)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "cosim: a run placed off its model's start needs a rate-independent medium and no "
                     "1-D check (the def's drag or bed belong to its own start)");
  data_keep keep = {0};
  keep.own_start = 1;
  memcpy(keep.pos_m, pos_m, sizeof keep.pos_m);
  memcpy(keep.quat, quat, sizeof keep.quat);
  keep.roll = roll ? *roll : m->def.robot.roll;
  return data_new(m, &keep, out, err, errlen);
}

static bw_status check_pair(const bw_cosim_model *m, const bw_cosim_data *c, char *err,
                            size_t errlen) {
  if (!m || !c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL model or data");
  if (c->m != m) return bw_errorf(BW_EINPUT, err, errlen, "cosim: data of another model");
  if (!c->e || !c->r) return bw_errorf(BW_EINPUT, err, errlen, "cosim: data without a world (a failed reset)");
  return BW_OK;
}

bw_status bw_cosim_reset(const bw_cosim_model *m, bw_cosim_data *c, char *err, size_t errlen) {
  if (!m || !c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL model or data");
  if (c->m != m) return bw_errorf(BW_EINPUT, err, errlen, "cosim: data of another model");
  data_release(c);
  return data_init(m, c, NULL, NULL, err, errlen);
}

void bw_cosim_set_hooks(bw_cosim_data *c, const bw_cosim_hooks *h) {
  if (!c) return;
  if (h) c->keep.hooks = *h;
  else memset(&c->keep.hooks, 0, sizeof c->keep.hooks);
}

bw_robot *bw_cosim_data_robot(bw_cosim_data *c) { return c ? c->r : NULL; }
bw_disturbed *bw_cosim_data_map(bw_cosim_data *c) { return c ? c->map : NULL; }
const bw_traj *bw_cosim_traj(const bw_cosim_data *c) { return c ? &c->traj : NULL; }
bw_cosim_run_state bw_cosim_done(const bw_cosim_data *c) { return c ? c->run : BW_COSIM_FAILED; }

void bw_cosim_data_profile(const bw_cosim_data *c, bw_cosim_profile *out) {
  if (!out) return;
  if (!c) {
    memset(out, 0, sizeof *out);
    return;
  }
  *out = c->prof;
}

/* ---- the one-shot wrapper ---- */

void bw_cosim_free(bw_cosim *c) {
  if (!c) return;
  bw_cosim_data_free(c->d);
  bw_cosim_model_free(c->owned);
  free(c);
}

bw_status bw_cosim_create_at(const bw_cosim_model *m, const double pos_m[3], const double quat[4],
                             const bw_roll_def *roll, bw_cosim **out, char *err, size_t errlen) {
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  bw_cosim *c = calloc(1, sizeof *c);
  if (!c) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  c->m = m;
  bw_status st = bw_cosim_data_create_at(m, pos_m, quat, roll, &c->d, err, errlen);
  if (st != BW_OK) {
    free(c);
    return st;
  }
  *out = c;
  return BW_OK;
}

bw_status bw_cosim_create(const bw_cosim_def *d, bw_cosim **out, bw_cosim_def_part *part,
                          int *index, char *err, size_t errlen) {
  if (part) *part = BW_COSIM_DEF_NONE;
  if (index) *index = -1;
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  bw_cosim *c = calloc(1, sizeof *c);
  if (!c) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  bw_engine *e = NULL;
  bw_robot *r = NULL;
  bw_status st = model_create(d, &c->owned, &e, &r, part, index, err, errlen);
  c->m = c->owned;
  if (st != BW_OK) {
    free(c);
    return st;
  }
  /* the data adopts the model's scratch world: the robot is built once */
  if (!(c->d = calloc(1, sizeof *c->d))) {
    bw_robot_free(r);
    bw_engine_destroy(e);
    bw_cosim_free(c);
    return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  }
  if ((st = bw_engine_init(err, errlen)) != BW_OK) {
    bw_robot_free(r);
    bw_engine_destroy(e);
    bw_cosim_free(c);
    return st;
  }
  c->d->keep.engine_inited = 1;
  if ((st = data_init(c->m, c->d, e, r, err, errlen)) != BW_OK) {
    bw_cosim_free(c);
    return st;
  }
  *out = c;
  return BW_OK;
}

const bw_cosim_model *bw_cosim_get_model(const bw_cosim *c) { return c ? c->m : NULL; }
bw_cosim_data *bw_cosim_get_data(bw_cosim *c) { return c ? c->d : NULL; }
bw_disturbed *bw_cosim_disturbed(bw_cosim *c) { return c ? c->d->map : NULL; }
bw_robot *bw_cosim_robot(bw_cosim *c) { return c ? c->d->r : NULL; }
int bw_cosim_facet_count(const bw_cosim *c) {
  return c ? c->m->mesh[PART_SHELL].nfacet + c->m->mesh[PART_TIP].nfacet : 0;
}

void bw_cosim_get_profile(const bw_cosim *c, bw_cosim_profile *out) {
  bw_cosim_data_profile(c ? c->d : NULL, out);
}

/* the world state of shell and tip: poses, twists about ref */
typedef struct {
  bw_pose pose[NPART];
  bw_twist tw[NPART]; /* about ref */
  double ref[3];
  double e[3][3];     /* shell axes e1 = e, e2, e3, world */
} frame;

/* the frame of the first npart parts (NPART, or 1: the shell only, its
 * pose, twist, ref and axes) */
static bw_status get_frame_parts(const bw_cosim_data *c, frame *f, int npart) {
  const bw_robot_body body[NPART] = {BW_ROBOT_SHELL, BW_ROBOT_TIP};
  bw_twist tw;
  for (int p = 0; p < npart; ++p) {
    bw_status st = bw_robot_body_pose(c->r, body[p], &f->pose[p], &tw);
    if (st != BW_OK) return st;
    if (p == PART_SHELL) axis_point(&f->pose[p], c->m->ref_x_m, f->ref);
    twist_at(&f->pose[p], &tw, f->ref, &f->tw[p]);
  }
  /* the medium sees the tip exactly on the shell's axis, rolled by the hinge
   * angle (R_tip = R_shell Rx(psi), the common origin): while the tip turns
   * the engine's joint error moves its frame off this one (entries of the
   * pose measured up to ~1e-5 with a fast tip, the axis tilted by more than
   * the leading test's tolerance, media.h), and under rft the
   * tip's round facets would then lead under pure axial motion and double the
   * axial resistance (docs/cosim.md, the duty-cycled spin) */
  if (npart > PART_TIP) {
    const double psi = bw_robot_tip_roll(c->r);
    const double cp = cos(psi), sp = sin(psi), *Rs = f->pose[PART_SHELL].rot;
    double *Rt = f->pose[PART_TIP].rot;
    for (int i = 0; i < 3; ++i) {
      f->pose[PART_TIP].pos_m[i] = f->pose[PART_SHELL].pos_m[i];
      Rt[3 * i] = Rs[3 * i];
      Rt[3 * i + 1] = cp * Rs[3 * i + 1] + sp * Rs[3 * i + 2];
      Rt[3 * i + 2] = -sp * Rs[3 * i + 1] + cp * Rs[3 * i + 2];
    }
  }
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) f->e[k][i] = f->pose[PART_SHELL].rot[3 * i + k];
  return BW_OK;
}

static bw_status get_frame(const bw_cosim_data *c, frame *f) { return get_frame_parts(c, f, NPART); }

/* the medium's resistance of the whole robot to a unit twist (v of ref,
 * omega): force and moment about ref, N and N m */
static bw_status probe(bw_cosim_data *c, const frame *f, const double v[3], const double w[3],
                       double force[3], double moment[3], char *err, size_t errlen) {
  bw_twist tw;
  for (int i = 0; i < 3; ++i) {
    tw.v_m_s[i] = v[i];
    tw.w_rad_s[i] = w[i];
    force[i] = moment[i] = 0.0;
  }
  for (int p = 0; p < NPART; ++p) {
    bw_medium_result r;
    bw_status st =
        c->m->prov->eval(c->prov, p, &f->pose[p], 1, &tw, f->ref, 0, NULL, &r, err, errlen);
    if (st != BW_OK) return st;
    for (int i = 0; i < 3; ++i) {
      force[i] += r.force_n[i];
      moment[i] += r.moment_nm[i];
    }
  }
  return BW_OK;
}

/* the medium's response of shell and tip at their current poses to n
 * twists (about ref) in one pass per body: r[part][t] */
static bw_status eval_parts(bw_cosim_data *c, const frame *f, int n, const bw_twist *tw,
                            bw_medium_result r[NPART][BW_MEDIUM_MAX_TWISTS], char *err,
                            size_t errlen) {
  for (int p = 0; p < NPART; ++p) {
    bw_status st =
        c->m->prov->eval(c->prov, p, &f->pose[p], n, tw, f->ref, 0, NULL, r[p], err, errlen);
    if (st != BW_OK) return st;
  }
  return BW_OK;
}

/* the whole robot's force (moment: 1) of twist t of eval_parts' results,
 * summed over the parts in order as probe() does */
static void parts_sum(bw_medium_result r[NPART][BW_MEDIUM_MAX_TWISTS], int t, int moment,
                      double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = 0.0;
  for (int p = 0; p < NPART; ++p)
    for (int i = 0; i < 3; ++i) out[i] += moment ? r[p][t].moment_nm[i] : r[p][t].force_n[i];
}

/* The roll about the axis (rft). The tip rolls on its hinge against the
 * medium: its own row about e with the tip's resistance to rolling (unit
 * rate, each way). The shell's roll is resisted by the medium only through
 * its own facets, and under rft a round shaft rolling meets no leading facet
 * (its motion is tangent): what holds it is its static friction, the Coulomb
 * bound mu sigma A of the bed's lithostatic stress on the shell (the paper
 * law's friction bound) at lever arm R, plus whatever rft gives (a non-round
 * shell). So the motor's reaction turns the shell only past that bound, and
 * nothing can spin the robot up. rs, rt: shell and tip at unit roll rate +e
 * ([0]) and -e ([1]). */
static bw_status roll_bounds(bw_cosim_data *c, const frame *f, const bw_medium_result rs[2],
                             const bw_medium_result rt[2], char *err, size_t errlen) {
  const double *e = f->e[0];
  for (int sg = 0; sg < 2; ++sg) {
    double s = sg == 0 ? 1.0 : -1.0;
    double shell = fmax(-s * dot3(rs[sg].moment_nm, e), 0.0);
    if (sg == 0) c->sb.ang_fwd_nm[0] = shell;
    else c->sb.ang_back_nm[0] = shell;
    c->sb.tip_roll_nm[sg] = fmax(-s * dot3(rt[sg].moment_nm, e), 0.0);
  }
  double bound;
  bw_status st =
      c->m->prov->holding(c->prov, PART_SHELL, &f->pose[PART_SHELL], f->ref, &bound, err, errlen);
  if (st != BW_OK) return st;
  double fric = bound * c->m->def.robot.geometry.radius_m;
  c->sb.ang_fwd_nm[0] += fric;
  c->sb.ang_back_nm[0] += fric;
  return BW_OK;
}

/* lateral and angular holding bounds: rft, the resistance to unit motion along
 * and about the shell axes (rate-independent, so unit speed gives the bound);
 * paper, whose law bears no lateral load, cosim.hold_n / hold_nm. The ten
 * unit twists (along e2, e3 and about e, e2, e3, each way) are evaluated in
 * one pass per body. */
static bw_status refresh_bounds(bw_cosim_data *c, const frame *f, char *err, size_t errlen) {
  if (!c->m->rft) {
    for (int k = 0; k < 2; ++k) c->sb.lat_fwd_n[k] = c->sb.lat_back_n[k] = c->m->def.hold_n;
    for (int k = 0; k < 3; ++k) c->sb.ang_fwd_nm[k] = c->sb.ang_back_nm[k] = c->m->def.hold_nm;
    return BW_OK;
  }
  bw_twist tw[10];
  int lat[3][2], ang[3][2], n = 0;
  for (int k = 0; k < 3; ++k)
    for (int sg = 0; sg < 2; ++sg) {
      double s = sg == 0 ? 1.0 : -1.0;
      lat[k][sg] = k > 0 ? n : -1;
      for (int q = 0; q < (k > 0 ? 2 : 1); ++q) {
        const int rot = k == 0 || q == 1; /* k > 0: along a_k, then about it */
        for (int i = 0; i < 3; ++i) {
          tw[n].v_m_s[i] = rot ? 0.0 : s * f->e[k][i];
          tw[n].w_rad_s[i] = rot ? s * f->e[k][i] : 0.0;
        }
        if (rot) ang[k][sg] = n;
        ++n;
      }
    }
  bw_medium_result r[NPART][BW_MEDIUM_MAX_TWISTS];
  bw_status st = eval_parts(c, f, n, tw, r, err, errlen);
  if (st != BW_OK) return st;
  double F[3], M[3];
  for (int k = 0; k < 3; ++k) {
    const double *a = f->e[k];
    for (int sg = 0; sg < 2; ++sg) {
      double s = sg == 0 ? 1.0 : -1.0;
      if (k > 0) {
        parts_sum(r, lat[k][sg], 0, F);
        double b = fmax(-s * dot3(F, a), 0.0);
        if (sg == 0) c->sb.lat_fwd_n[k - 1] = b;
        else c->sb.lat_back_n[k - 1] = b;
      }
      if (k == 0 && c->m->steer) continue; /* the roll: below */
      parts_sum(r, ang[k][sg], 1, M);
      double b = fmax(-s * dot3(M, a), 0.0);
      if (sg == 0) c->sb.ang_fwd_nm[k] = b;
      else c->sb.ang_back_nm[k] = b;
    }
  }
  if (c->m->steer) {
    const bw_medium_result rs[2] = {r[PART_SHELL][ang[0][0]], r[PART_SHELL][ang[0][1]]};
    const bw_medium_result rt[2] = {r[PART_TIP][ang[0][0]], r[PART_TIP][ang[0][1]]};
    return roll_bounds(c, f, rs, rt, err, errlen);
  }
  return BW_OK;
}

/* the steering solve's probe: the medium on shell + tip at the current poses */
typedef struct {
  bw_cosim_data *c;
  const frame *f;
} qs_user;

static bw_status qs_probe(void *user, const double v[3], const double w[3], double F[3],
                          double M[3], char *err, size_t errlen) {
  qs_user *u = user;
  return probe(u->c, u->f, v, w, F, M, err, errlen);
}

/* gravity on the three bodies: force and moment about ref */
static bw_status gravity_wrench(bw_cosim_data *c, const frame *f, double F[3], double M[3]) {
  for (int i = 0; i < 3; ++i) F[i] = M[i] = 0.0;
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body_state bs;
    bw_status st = bw_engine_body_get(c->e, bw_robot_engine_body(c->r, (bw_robot_body)b), &bs);
    if (st != BW_OK) return st;
    double fg[3], d[3];
    for (int i = 0; i < 3; ++i) {
      fg[i] = c->m->mass_kg[b] * c->m->gravity[i];
      d[i] = bs.com_m[i] - f->ref[i];
      F[i] += fg[i];
    }
    M[0] += d[1] * fg[2] - d[2] * fg[1];
    M[1] += d[2] * fg[0] - d[0] * fg[2];
    M[2] += d[0] * fg[1] - d[1] * fg[0];
  }
  return BW_OK;
}

/* the part of a gravity component W (along or about a shell axis) the bed
 * does not carry: it bears up to bound_neg against W < 0 (motion along -axis)
 * and up to bound_pos against W > 0 */
static double uncarried(double W, double bound_pos, double bound_neg) {
  return W < 0 ? fmin(0.0, W + bound_neg) : fmax(0.0, W - bound_pos);
}

/* The steering problem at the current pose for direction d: the balance's
 * unknowns and the part of gravity it holds, per weight mode (docs/cosim.md):
 *   held     planar (s2, k3); gravity's e2 force and e3 moment in the balance
 *            (zero for a level robot), heave and pitch held by the rows;
 *   bearing  all four; the bed carries gravity's lateral force and moments up
 *            to its holding bounds, only the excess enters the balance;
 *   balance  all four; the whole weight enters the balance. */
static bw_status qs_problem(bw_cosim_data *c, const frame *f, int d, bw_steer_problem *p) {
  memset(p, 0, sizeof *p);
  p->n = c->m->qs_n;
  p->sg = d == 0 ? 1.0 : -1.0;
  memcpy(p->e, f->e, sizeof p->e);
  p->length_m = c->m->length_m;
  double F[3], M[3];
  bw_status st = gravity_wrench(c, f, F, M);
  if (st != BW_OK) return st;
  if (c->m->def.weight == BW_COSIM_WEIGHT_BEARING) {
    /* components along e2, e3 (force) and about e2, e3 (moment) */
    double W[4] = {dot3(F, f->e[1]), dot3(F, f->e[2]), dot3(M, f->e[1]), dot3(M, f->e[2])};
    double X[4] = {uncarried(W[0], c->sb.lat_fwd_n[0], c->sb.lat_back_n[0]),
                   uncarried(W[1], c->sb.lat_fwd_n[1], c->sb.lat_back_n[1]),
                   uncarried(W[2], c->sb.ang_fwd_nm[1], c->sb.ang_back_nm[1]),
                   uncarried(W[3], c->sb.ang_fwd_nm[2], c->sb.ang_back_nm[2])};
    for (int i = 0; i < 3; ++i) {
      p->ext_f_n[i] = X[0] * f->e[1][i] + X[1] * f->e[2][i];
      p->ext_m_nm[i] = X[2] * f->e[1][i] + X[3] * f->e[2][i];
    }
  } else {
    memcpy(p->ext_f_n, F, sizeof F);
    memcpy(p->ext_m_nm, M, sizeof M);
  }
  return BW_OK;
}

/* Newton steps: a cold solve's and a warm one from a guess
 * (bw_cosim_steer_from, which may start further from its root than a
 * step's), and a step's warm solve */
#define STEER_COLD_ITERS 40
#define STEER_WARM_ITERS 8

/* the steering solve for direction d (warm-started in up to warm_iters
 * Newton steps; a cold first solve takes up to STEER_COLD_ITERS), and the
 * law's axial resistance at the solution (from the solve's own last
 * evaluation) */
static bw_status qs_solve(bw_cosim_data *c, const frame *f, int d, int warm_iters, char *err,
                          size_t errlen) {
  bw_steer_problem p;
  bw_status st = qs_problem(c, f, d, &p);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's bodies");
  qs_user u = {c, f};
  /* warm: Newton steps until |G| < 1e-4 N (usually one), at most 8 */
  p.tol_n2 = 1e-6;
  p.restart_n2 = 1e-4; /* |G| = 10 mN: a trapped iteration */
  const long evals0 = c->qs[d].evals, restarts0 = c->qs[d].restarts;
  st = bw_steer_solve(&p, qs_probe, &u, &c->qs[d], c->qs[d].solved ? warm_iters : STEER_COLD_ITERS,
                      err, errlen);
  c->prof.balance_solves++;
  c->prof.balance_evals += c->qs[d].evals - evals0;
  c->prof.balance_restarts += c->qs[d].restarts - restarts0;
  c->prof.balance_converged += c->qs[d].merit <= p.tol_n2;
  c->prof.balance_above_floor += c->qs[d].merit > p.restart_n2;
  if (st != BW_OK) return st;
  c->sb.ax_twist_n[d] = fmax(-p.sg * c->qs[d].axial_n, 0.0);
  return BW_OK;
}

/* after a step in which the shell slides: the lateral motion of the whole
 * robot set to its quasi-static value r |u| (sideslip along e2 and turn rate
 * about e3; with four unknowns also sideslip along e3 and turn rate about e2)
 * by a rigid velocity increment of all three bodies, so joints stay
 * satisfied */
static bw_status qs_project(bw_cosim_data *c, char *err, size_t errlen) {
  frame f;
  bw_status st = get_frame_parts(c, &f, 1); /* the shell's twist and axes are all it reads */
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  const bw_twist *t = &f.tw[PART_SHELL];
  double u = dot3(t->v_m_s, f.e[0]);
  if (u == 0.0) return BW_OK;
  const double *r = c->qs[u > 0 ? 0 : 1].r;
  const int four = c->m->qs_n == 4;
  double au = fabs(u), dv[3], dw[3];
  double c2 = r[0] * au - dot3(t->v_m_s, f.e[1]);
  double c3 = four ? r[1] * au - dot3(t->v_m_s, f.e[2]) : 0.0;
  double w2 = four ? r[2] * au - dot3(t->w_rad_s, f.e[1]) : 0.0;
  double w3 = r[3] * au - dot3(t->w_rad_s, f.e[2]);
  for (int i = 0; i < 3; ++i) {
    dv[i] = c2 * f.e[1][i] + c3 * f.e[2][i];
    dw[i] = w2 * f.e[1][i] + w3 * f.e[2][i];
  }
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body eb = bw_robot_engine_body(c->r, (bw_robot_body)b);
    bw_engine_body_state bs;
    if ((st = bw_engine_body_get(c->e, eb, &bs)) != BW_OK) return st;
    double d[3] = {bs.com_m[0] - f.ref[0], bs.com_m[1] - f.ref[1], bs.com_m[2] - f.ref[2]};
    double v[3] = {bs.vel_m_s[0] + dv[0] + dw[1] * d[2] - dw[2] * d[1],
                   bs.vel_m_s[1] + dv[1] + dw[2] * d[0] - dw[0] * d[2],
                   bs.vel_m_s[2] + dv[2] + dw[0] * d[1] - dw[1] * d[0]};
    double w[3] = {bs.omega_rad_s[0] + dw[0], bs.omega_rad_s[1] + dw[1],
                   bs.omega_rad_s[2] + dw[2]};
    if ((st = bw_engine_body_set_velocity(c->e, eb, v, w)) != BW_OK)
      return bw_errorf(st, err, errlen, "cosim: cannot set the robot's velocity");
  }
  return BW_OK;
}

/* the medium's response at the current pose for either direction of axial
 * motion: the axial resistances (the axial row's bounds) and the drive wrench
 * on each body (u > 0: [0], u < 0: [1]; at rest rft gives none, paper its
 * pressure). Rate-independent laws depend on the pose and the direction of
 * motion only, and the pose changes by micrometres per step, so this is
 * refreshed every cosim.medium_every steps (convergence: docs/cosim.md). */
static bw_status refresh_medium(bw_cosim_data *c, const frame *f, char *err, size_t errlen) {
  const double *e = f->e[0];
  c->ax_fwd_n = c->ax_back_n = 0.0;
  if (c->m->rft) {
    /* rft: the wrench of unit axial motion each way (rate-independent, so
     * unit speed gives it): its axial part is the row's bound (stick bound =
     * kinetic resistance), the rest (the bevel's lateral force and moments)
     * the drive; at rest (d = 2) it gives none */
    bw_twist tw[2];
    for (int d = 0; d < 2; ++d) {
      double sg = d == 0 ? 1.0 : -1.0;
      for (int i = 0; i < 3; ++i) tw[d].v_m_s[i] = sg * e[i], tw[d].w_rad_s[i] = 0.0;
    }
    /* both directions in one pass per body */
    bw_medium_result rr[NPART][BW_MEDIUM_MAX_TWISTS];
    bw_status st = eval_parts(c, f, 2, tw, rr, err, errlen);
    if (st != BW_OK) return st;
    for (int d = 0; d < 2; ++d) {
      for (int p = 0; p < NPART; ++p) {
        const bw_medium_result r = rr[p][d];
        double fa = dot3(r.force_n, e);
        if (d == 0) c->ax_fwd_n += fmax(-fa, 0.0);
        else c->ax_back_n += fmax(fa, 0.0);
        for (int i = 0; i < 3; ++i) {
          c->drive_f[p][d][i] = r.force_n[i] - fa * e[i];
          c->drive_m[p][d][i] = r.moment_nm[i];
          c->drive_f[p][2][i] = c->drive_m[p][2][i] = 0.0;
          c->full_f[p][d][i] = r.force_n[i];
          c->full_m[p][d][i] = r.moment_nm[i];
          c->full_f[p][2][i] = c->full_m[p][2][i] = 0.0;
        }
      }
    }
    return BW_OK;
  }
  /* paper: the axial bound is Σ μσA over the buried surface (the reduced
   * model's f1 with its end caps), the drive the pressure resultant; at rest
   * or sliding the rows carry all of the friction */
  for (int p = 0; p < NPART; ++p) {
    bw_medium_result r;
    bw_status st =
        c->m->prov->eval(c->prov, p, &f->pose[p], 0, NULL, f->ref, 0, NULL, &r, err, errlen);
    if (st != BW_OK) return st;
    c->ax_fwd_n += r.axial_fwd_n;
    c->ax_back_n += r.axial_back_n;
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < 3; ++i) {
        c->drive_f[p][d][i] = r.pressure_force_n[i];
        c->drive_m[p][d][i] = r.pressure_moment_nm[i];
        c->full_f[p][d][i] = r.pressure_force_n[i];
        c->full_m[p][d][i] = r.pressure_moment_nm[i];
      }
  }
  return BW_OK;
}

/* steps 2 and 3 for a state-dependent provider: the bed advanced over the
 * coming step with the parts' present motion, its wrench applied explicitly
 * (no stick rows: the bed holds what it holds) */
static bw_status apply_dynamic(bw_cosim_data *c, double *t_medium, char *err, size_t errlen) {
  double t0 = bw_wall_time();
  frame f;
  bw_status st = get_frame(c, &f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  double t = bw_engine_time(c->e), dt = c->m->def.engine.dt_s;
  st = c->m->prov->advance(c->prov, t, dt, f.pose, f.tw, f.ref, c->dyn_f, c->dyn_m, err, errlen);
  if (st != BW_OK) return st;
  double u = dot3(f.tw[PART_SHELL].v_m_s, f.e[0]);
  c->last_dir = u > 0.0 ? 0 : u < 0.0 ? 1 : 2;
  memcpy(c->last_ref, f.ref, sizeof f.ref);
  *t_medium += bw_wall_time() - t0;
  const bw_robot_body body[NPART] = {BW_ROBOT_SHELL, BW_ROBOT_TIP};
  for (int p = 0; p < NPART; ++p) {
    for (int i = 0; i < 3; ++i)
      if (!isfinite(c->dyn_f[p][i]) || !isfinite(c->dyn_m[p][i]))
        return bw_errorf(BW_EDIVERGED, err, errlen,
                         "diverged at t = %.9g s: the medium provider '%s' gave a non-finite "
                         "wrench on the %s",
                         t, c->m->prov->name ? c->m->prov->name : "?",
                         p == PART_SHELL ? "shell" : "tip");
    if ((st = bw_robot_add_wrench(c->r, body[p], c->dyn_f[p], c->dyn_m[p], f.ref)) != BW_OK)
      return bw_errorf(st, err, errlen, "cosim: medium wrench refused");
  }
  return BW_OK;
}

/* steps 2 and 3 of the loop: medium wrenches and bounds onto the robot */
static bw_status apply_medium(bw_cosim_data *c, double *t_medium, char *err, size_t errlen) {
  double t0 = bw_wall_time();
  frame f;
  bw_status st = get_frame(c, &f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  if (c->step % c->m->def.bounds_every == 0)
    if ((st = refresh_bounds(c, &f, err, errlen)) != BW_OK) return st;
  /* the medium is refreshed every medium_every steps and, for a turning
   * tip, whenever its roll moved by medium_every_deg since the last refresh
   * (the roll is part of the pose: a spinning tip turns degrees per step) */
  const double psi = bw_robot_tip_roll(c->r);
  const int by_step = c->step % c->m->def.medium_every == 0;
  const int refresh =
      by_step || fabs(psi - c->psi_refresh_rad) >= c->m->def.medium_every_deg * BW_DEG;
  if (refresh) {
    c->prof.refreshes++;
    if (!by_step) c->prof.roll_refreshes++;
    if ((st = refresh_medium(c, &f, err, errlen)) != BW_OK) return st;
    c->psi_refresh_rad = psi;
  }
  /* the shell's axial velocity at the start of the step picks the drive */
  double u = dot3(f.tw[PART_SHELL].v_m_s, f.e[0]);
  int d = u > 0.0 ? 0 : u < 0.0 ? 1 : 2;
  c->last_dir = d;
  memcpy(c->last_ref, f.ref, sizeof f.ref);
  /* rft while sliding: lateral motion and turning follow the steering balance
   * (qs_project after the step); the rows hold the axis, the roll and, in the
   * held mode, heave and pitch */
  int steer = c->m->steer && d < 2;
  if (steer && (refresh || !c->qs[d].solved))
    if ((st = qs_solve(c, &f, d, STEER_WARM_ITERS, err, errlen)) != BW_OK) return st;
  double t1 = bw_wall_time();
  *t_medium += t1 - t0;
  bw_engine_stick_bounds bd;
  memset(&bd, 0, sizeof bd);
  /* rows: the axis (the medium's axial resistance), then the held directions;
   * while steering the directions of the balance are left to it */
  const int lin_k[3] = {0, 2, 1}, ang_k[3] = {0, 1, 2};
  const int four = steer && c->m->qs_n == 4;
  bd.nlin = four ? 1 : steer ? 2 : 3;
  bd.nang = four ? 1 : steer ? 2 : 3;
  for (int j = 0; j < 3; ++j) {
    int kl = lin_k[j], ka = ang_k[j];
    for (int i = 0; i < 3; ++i) {
      bd.lin_axis[j][i] = f.e[kl][i];
      bd.ang_axis[j][i] = f.e[ka][i];
    }
    bd.lin_fwd_n[j] = kl == 0 ? c->ax_fwd_n : c->sb.lat_fwd_n[kl - 1];
    bd.lin_back_n[j] = kl == 0 ? c->ax_back_n : c->sb.lat_back_n[kl - 1];
    bd.ang_fwd_nm[j] = c->sb.ang_fwd_nm[ka];
    bd.ang_back_nm[j] = c->sb.ang_back_nm[ka];
  }
  if (steer) {
    /* the axial resistance while sliding: pure axial, or the law's at the
     * solved twist (cosim.axial_resistance); both go into the summary */
    double pure = d == 0 ? c->ax_fwd_n : c->ax_back_n;
    c->ax_pure_sum += pure;
    c->ax_twist_sum += c->sb.ax_twist_n[d];
    c->ax_count++;
    if (c->m->def.axial_resistance == BW_COSIM_AXIAL_TWIST) {
      if (d == 0) bd.lin_fwd_n[0] = c->sb.ax_twist_n[0];
      else bd.lin_back_n[0] = c->sb.ax_twist_n[1];
    }
  }
  if ((st = bw_robot_set_stick(c->r, &bd, err, errlen)) != BW_OK) return st;
  if (c->m->steer) {
    /* the tip's roll against the medium */
    bw_engine_stick_bounds tb;
    memset(&tb, 0, sizeof tb);
    tb.nang = 1;
    for (int i = 0; i < 3; ++i) tb.ang_axis[0][i] = f.e[0][i];
    tb.ang_fwd_nm[0] = c->sb.tip_roll_nm[0];
    tb.ang_back_nm[0] = c->sb.tip_roll_nm[1];
    if ((st = bw_robot_set_tip_stick(c->r, &tb, err, errlen)) != BW_OK) return st;
  }
  if (steer) {
    /* the balance holds the medium's wrench in its directions and the weight
     * mode's part of gravity; the engine gets the rest of the drive, which
     * the held rows take, and gravity without its lateral part in the
     * balance's directions (applied at each body's centre of mass) */
    const double *e2 = f.e[1], *e3 = f.e[2];
    for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
      bw_engine_body_state bs;
      if ((st = bw_engine_body_get(c->e, bw_robot_engine_body(c->r, (bw_robot_body)b), &bs)) !=
          BW_OK)
        return bw_errorf(st, err, errlen, "cosim: cannot read the robot's bodies");
      double g2 = dot3(c->m->gravity, e2), g3 = four ? dot3(c->m->gravity, e3) : 0.0;
      double fg[3], fc[3], mr[3], dcom[3];
      for (int i = 0; i < 3; ++i) {
        fg[i] = -c->m->mass_kg[b] * (g2 * e2[i] + g3 * e3[i]);
        dcom[i] = bs.com_m[i] - f.ref[i];
      }
      mr[0] = dcom[1] * fg[2] - dcom[2] * fg[1];
      mr[1] = dcom[2] * fg[0] - dcom[0] * fg[2];
      mr[2] = dcom[0] * fg[1] - dcom[1] * fg[0];
      for (int i = 0; i < 3; ++i) fc[i] = fg[i];
      if (b != BW_ROBOT_INNER) {
        int p = b == BW_ROBOT_SHELL ? PART_SHELL : PART_TIP;
        const double *fo = c->drive_f[p][d], *m = c->drive_m[p][d];
        double f2 = dot3(fo, e2), f3 = four ? dot3(fo, e3) : 0.0;
        double m2 = four ? dot3(m, e2) : 0.0, m3 = dot3(m, e3);
        for (int i = 0; i < 3; ++i) {
          fc[i] += fo[i] - f2 * e2[i] - f3 * e3[i];
          mr[i] += m[i] - m2 * e2[i] - m3 * e3[i];
        }
      }
      if ((st = bw_robot_add_wrench(c->r, (bw_robot_body)b, fc, mr, f.ref)) != BW_OK)
        return bw_errorf(st, err, errlen, "cosim: medium wrench refused");
    }
    return BW_OK;
  }
  const bw_robot_body body[NPART] = {BW_ROBOT_SHELL, BW_ROBOT_TIP};
  for (int p = 0; p < NPART; ++p)
    if ((st = bw_robot_add_wrench(c->r, body[p], c->drive_f[p][d], c->drive_m[p][d], f.ref)) !=
        BW_OK)
      return bw_errorf(st, err, errlen, "cosim: medium wrench refused");
  return BW_OK;
}

static bw_status record(bw_cosim_data *c, bw_traj *traj, bw_run_summary *sum, char *err,
                        size_t errlen) {
  if (traj->n >= traj->cap) {
    bw_run_warn(sum, BW_WARN_SAMPLES, 1, bw_engine_time(c->e),
                "t = %.6g s: sample past the trajectory's %d", bw_engine_time(c->e), traj->cap);
    return BW_OK;
  }
  bw_engine_body_state bs;
  bw_robot_snapshot rs;
  bw_status st = bw_engine_body_get(c->e, bw_robot_engine_body(c->r, BW_ROBOT_SHELL), &bs);
  if (st == BW_OK) st = bw_robot_get_snapshot(c->r, &rs);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
  int i = traj->n;
  traj->t[i] = rs.t_s;
  for (int k = 0; k < 3; ++k) traj->pos[3 * i + k] = bs.pos_m[k];
  for (int k = 0; k < 4; ++k) traj->quat[4 * i + k] = bs.quat[k];
  bw_mat_to_rpy(bs.rot, &traj->rpy[3 * i]);
  traj->s_rel[i] = -rs.x_m;
  traj->v_axial[i] = rs.v1_m_s;
  traj->f_solenoid[i] = rs.solenoid_n;
  traj->psi[i] = rs.psi_rad;
  traj->state[i] = (int)rs.code;
  traj->n = i + 1;
  return BW_OK;
}

static bw_status snapshot(bw_cosim_data *c, const bw_cosim_hooks *h, int sample, char *err,
                          size_t errlen) {
  frame f;
  bw_status st = get_frame(c, &f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  bw_cosim_snapshot s;
  s.t_s = bw_engine_time(c->e);
  s.sample = sample;
  s.npart = NPART;
  const char *names[NPART] = {"shell", "tip"};
  for (int p = 0; p < NPART; ++p) {
    bw_medium_result r;
    /* per-facet forces from a law that answers for any twist; a
     * state-dependent provider's stay zero */
    if (c->m->rate_indep &&
        (st = c->m->prov->eval(c->prov, p, &f.pose[p], 1, &f.tw[p], f.ref, 0, c->facet_force[p], &r,
                               err, errlen)) != BW_OK)
      return st;
    s.part[p].name = names[p];
    s.part[p].mesh = &c->m->mesh[p];
    s.part[p].pose = f.pose[p];
    s.part[p].facet_force_n = c->facet_force[p];
  }
  return h->snapshot(h->user, &s);
}

static bw_status shell_pose(const bw_cosim_data *c, bw_pose *p, char *err, size_t errlen) {
  bw_status st = bw_robot_body_pose(c->r, BW_ROBOT_SHELL, p, NULL);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the shell's pose");
  return BW_OK;
}

/* the map follows the shell at pose p */
static bw_status track(bw_cosim_data *c, const bw_pose *p, char *err, size_t errlen) {
  return bw_disturbed_track(c->map, &c->m->sweep, p, NULL, err, errlen);
}

/* a point of the robot's axis (rear face centre, tip) above the free surface,
 * the shell at pose p */
static int breached(const bw_cosim_data *c, const bw_pose *p, double where[3]) {
  for (int k = 0; k < 2; ++k) {
    axis_point(p, c->m->axis_x_m[k], where);
    if (where[2] > c->m->kernel.medium.def.surface_z_m) return 1;
  }
  return 0;
}


/* ---- the run: samples, steps, summary ---- */

/* the summary's fixed fields, before any step */
static void sum_init(bw_cosim_data *c) {
  const bw_cosim_model *m = c->m;
  bw_run_summary *sum = &c->sum;
  memset(sum, 0, sizeof *sum);
  sum->model = "cosim";
  sum->drag_source = m->check_1d && m->rate_indep ? "1-D check mode: reduced model's drag"
                     : m->rate_indep ? "medium kernel"
                     : m->prov->name ? m->prov->name
                                     : "medium provider";
  sum->thrust_mean_velocity_m_s = NAN;
  sum->drag_fwd_n = sum->drag_back_n = NAN;
  sum->weight_mode = m->steer ? bw_cosim_weight_name(m->def.weight) : NULL;
  sum->axial_mode = m->steer ? bw_cosim_axial_name(m->def.axial_resistance) : NULL;
  sum->axial_pure_mean_n = sum->axial_twist_mean_n = NAN;
}

/* the axial stick bounds of the last medium evaluation (before the first
 * step: at the initial pose); NaN for a state-dependent provider */
static bw_status data_axial_bounds(bw_cosim_data *c, double *fwd_n, double *back_n, char *err,
                                   size_t errlen) {
  if (!c->m->rate_indep) {
    if (fwd_n) *fwd_n = NAN;
    if (back_n) *back_n = NAN;
    return BW_OK;
  }
  if (c->step == 0 && !c->m->check_1d) {
    frame f;
    bw_status st = get_frame(c, &f);
    if (st == BW_OK) st = refresh_medium(c, &f, err, errlen);
    if (st != BW_OK) return st;
  }
  if (fwd_n) *fwd_n = c->ax_fwd_n;
  if (back_n) *back_n = c->ax_back_n;
  return BW_OK;
}

/* 5. the samples due at step k (sample i at step round(i / (hz dt))), the
 * snapshots among them, and the progress callback */
static bw_status emit(bw_cosim_data *c, long k, char *err, size_t errlen) {
  const bw_cosim_model *m = c->m;
  const bw_cosim_hooks *h = &c->keep.hooks;
  const double dt = m->def.engine.dt_s, hz = m->def.sample_hz;
  double t0 = bw_wall_time();
  bw_status st = BW_OK;
  while (c->next < m->nsamp && (double)k * dt >= c->next / hz - 0.5 * dt) {
    if ((st = record(c, &c->traj, &c->sum, err, errlen)) != BW_OK) return st;
    if (h->sample && (st = h->sample(h->user, &c->traj, c->traj.n - 1)) != BW_OK) return st;
    if (h->snapshot && h->snapshot_every > 0 && c->next % h->snapshot_every == 0)
      if ((st = snapshot(c, h, c->next, err, errlen)) != BW_OK) return st;
    ++c->next;
  }
  if (h->progress && (k % c->every == 0 || k == m->nsteps))
    h->progress(h->user, k * dt, m->nsteps * dt);
  c->prof.output_s += bw_wall_time() - t0;
  return BW_OK;
}

/* the map ran out of memory before its share of the budget (the machine's
 * memory is used by others too, or an address-space limit): the run stops
 * as at that share, with every file complete and the map as it was marked
 * up to there (the shim repairs a marking cut short); record: the sample
 * of the stop is recorded here (a stop in the step; at the start pose the
 * samples of t = 0 follow) */
static bw_status map_out_of_memory(bw_cosim_data *c, int record_now, char *err, size_t errlen) {
  snprintf(c->sum.stop_msg, sizeof c->sum.stop_msg,
           "the disturbed-soil map ran out of memory at t = %.6g s with ~%.3g GB (its share of "
           "the budget: %.3g GB): a coarser cosim.disturbed_res_m, a shorter run or more free "
           "memory fits",
           bw_engine_time(c->e), bw_disturbed_nodes(c->map) * BW_DISTURBED_NODE_BYTES / 1e9,
           c->m->def.disturbed_max_bytes / 1e9);
  c->sum.stopped = 1;
  c->sum.stop_kind = BW_STOP_OUT_OF_MEMORY;
  c->run = BW_COSIM_STOPPED;
  return record_now ? record(c, &c->traj, &c->sum, err, errlen) : BW_OK;
}

/* before the first step: the trajectory, the axial resistance at the initial
 * pose (for comparisons with the reduced model's drag), the map at the start
 * pose and the samples of t = 0 */
static bw_status begin(bw_cosim_data *c, char *err, size_t errlen) {
  const bw_cosim_model *m = c->m;
  c->begun = 1;
  bw_status st = bw_traj_alloc(&c->traj, m->nsamp, err, errlen);
  if (st != BW_OK) return st;
  if (!m->check_1d) {
    st = data_axial_bounds(c, &c->sum.drag_fwd_n, &c->sum.drag_back_n, err, errlen);
    if (st != BW_OK) return st;
  }
  c->every = m->nsteps / 100 > 0 ? m->nsteps / 100 : 1;
  double t0 = bw_wall_time();
  if (!m->check_1d) {
    bw_pose p0;
    if ((st = shell_pose(c, &p0, err, errlen)) != BW_OK) return st;
    st = track(c, &p0, err, errlen);
    if (st == BW_ENOMEM) st = map_out_of_memory(c, 0, err, errlen);
    if (st != BW_OK) return st;
  }
  c->prof.disturbed_s += bw_wall_time() - t0;
  if ((st = emit(c, 0, err, errlen)) != BW_OK) return st;
  if (m->nsteps == 0 && c->run == BW_COSIM_RUNNING) c->run = BW_COSIM_FINISHED;
  return BW_OK;
}

/* the engine's warnings since the last check, counted in the summary */
static void engine_warnings(bw_cosim_data *c, long k) {
  const double dt = c->m->def.engine.dt_s;
  bw_run_summary *sum = &c->sum;
  long dropped = bw_engine_contacts_dropped(c->e);
  if (dropped > c->contacts_dropped) {
    bw_run_warn(sum, BW_WARN_CONTACTS, dropped - c->contacts_dropped, (k + 1) * dt,
                "t = %.6g s: %ld contacts past the engine's max_contacts = %d not stored",
                (k + 1) * dt, dropped - c->contacts_dropped, c->m->def.engine.max_contacts);
    c->contacts_dropped = dropped;
  }
  long degenerate = bw_engine_degenerate_contacts(c->e);
  if (degenerate > c->contacts_degenerate) {
    bw_run_warn(sum, BW_WARN_DEGENERATE, degenerate - c->contacts_degenerate, (k + 1) * dt,
                "t = %.6g s: a contact without a normal (zero depth, libccd) dropped",
                (k + 1) * dt);
    c->contacts_degenerate = degenerate;
  }
  const char *first_msg;
  long nmsg = bw_engine_messages(c->e, &first_msg);
  if (nmsg > c->engine_messages) {
    bw_run_warn(sum, BW_WARN_ENGINE_MSG, nmsg - c->engine_messages, (k + 1) * dt,
                "t = %.6g s: %s", (k + 1) * dt, first_msg);
    c->engine_messages = nmsg;
  }
}

/* steps 1-4 from step k to k + 1; a breach ends the run (c->run STOPPED) */
static bw_status one_step(bw_cosim_data *c, long k, char *err, size_t errlen) {
  const bw_cosim_model *m = c->m;
  const double dt = m->def.engine.dt_s;
  if (c->keep.hooks.stop && *c->keep.hooks.stop)
    return bw_errorf(BW_EINTERRUPTED, err, errlen, "interrupted at t = %.6g s", k * dt);
  /* 1. actuators */
  double t0 = bw_wall_time();
  bw_status st = bw_robot_pre_step(c->r, err, errlen);
  if (st != BW_OK) return st;
  double tm = 0.0;
  /* 2.-3. medium wrench and bounds (the 1-D check's rows were set at build) */
  if (!m->check_1d || !m->rate_indep) {
    st = m->rate_indep ? apply_medium(c, &tm, err, errlen) : apply_dynamic(c, &tm, err, errlen);
    if (st == BW_ESOLVER && !m->rate_indep) {
      /* a state-dependent medium that failed (a DEM bed whose process ended)
       * ends the run there with every file: hours of a run are not lost */
      snprintf(c->sum.stop_msg, sizeof c->sum.stop_msg, "the medium '%s' failed at t = %.6g s: %s",
               m->prov->name ? m->prov->name : "?", k * dt, err);
      c->sum.stopped = 1;
      c->sum.stop_kind = BW_STOP_MEDIUM;
      c->run = BW_COSIM_STOPPED;
      return record(c, &c->traj, &c->sum, err, errlen);
    }
    if (st != BW_OK) return st;
  }
  /* 3. the engine step with stick/slip */
  st = bw_robot_step(c->r, err, errlen);
  c->step = k + 1;
  double t1 = bw_wall_time();
  c->prof.medium_s += tm;
  c->prof.engine_s += t1 - t0 - tm;
  if (st != BW_OK) return st;
  engine_warnings(c, k);
  if (m->steer && (st = qs_project(c, err, errlen)) != BW_OK) return st;
  bw_robot_snapshot rs;
  bw_robot_get_snapshot(c->r, &rs);
  c->net += rs.v1_m_s * dt;
  /* a robot that leaves the sand stops there (the medium no longer holds it);
   * the breach check and the map read the shell's pose once */
  bw_pose shell;
  memset(&shell, 0, sizeof shell);
  if (!m->check_1d) {
    double where[3];
    if ((st = shell_pose(c, &shell, err, errlen)) != BW_OK) return st;
    if (breached(c, &shell, where)) {
      double tb = bw_engine_time(c->e);
      snprintf(c->sum.stop_msg, sizeof c->sum.stop_msg,
               "breached the surface at t = %.6g s (axis point at (%.4g, %.4g, %.4g) m)", tb,
               where[0], where[1], where[2]);
      c->sum.stopped = 1;
      c->sum.stop_kind = BW_STOP_BREACHED;
      c->run = BW_COSIM_STOPPED;
      st = record(c, &c->traj, &c->sum, err, errlen);
      c->prof.post_s += bw_wall_time() - t1;
      return st;
    }
  }
  /* 4. the disturbed-soil map (bw_disturbed_track waits for a voxel of motion) */
  t0 = bw_wall_time();
  c->prof.post_s += t0 - t1;
  if (!m->check_1d) {
    st = track(c, &shell, err, errlen);
    c->prof.disturbed_s += bw_wall_time() - t0;
    if (st == BW_ENOMEM) return map_out_of_memory(c, 1, err, errlen);
    if (st != BW_OK) return st;
    /* the swept volume is not known before the run: the map's memory is
     * watched, and past its share the run stops, every file complete */
    double bytes = bw_disturbed_nodes(c->map) * BW_DISTURBED_NODE_BYTES;
    if (m->def.disturbed_max_bytes > 0 && bytes > m->def.disturbed_max_bytes) {
      snprintf(c->sum.stop_msg, sizeof c->sum.stop_msg,
               "the disturbed-soil map reached ~%.3g GB at t = %.6g s, its share of the memory "
               "budget (%.3g GB): a coarser cosim.disturbed_res_m or a shorter run fits",
               bytes / 1e9, bw_engine_time(c->e), m->def.disturbed_max_bytes / 1e9);
      c->sum.stopped = 1;
      c->sum.stop_kind = BW_STOP_MAP_MEMORY;
      c->run = BW_COSIM_STOPPED;
      return record(c, &c->traj, &c->sum, err, errlen);
    }
  }
  return BW_OK;
}

bw_status bw_cosim_step(const bw_cosim_model *m, bw_cosim_data *c, long nsteps, char *err,
                        size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (nsteps < 0) return bw_errorf(BW_EINPUT, err, errlen, "cosim step: %ld steps", nsteps);
  if (c->run != BW_COSIM_RUNNING) return BW_OK;
  /* the messages of the steps go to the caller's buffer, or to the data's */
  char *e = err && errlen > 0 ? err : c->msg;
  size_t el = err && errlen > 0 ? errlen : sizeof c->msg;
  double wall0 = bw_wall_time();
  if (!c->begun) st = begin(c, e, el);
  for (long i = 0; st == BW_OK && i < nsteps && c->run == BW_COSIM_RUNNING; ++i) {
    long k = c->step;
    if ((st = one_step(c, k, e, el)) != BW_OK || c->run != BW_COSIM_RUNNING) break;
    if ((st = emit(c, k + 1, e, el)) != BW_OK) break;
    if (k + 1 == m->nsteps) c->run = BW_COSIM_FINISHED;
  }
  c->prof.steps = c->step;
  double wall = bw_wall_time() - wall0;
  c->prof.total_s += wall;
  c->wall_s += wall;
  if (st != BW_OK) {
    c->run = BW_COSIM_FAILED;
    c->status = st;
    if (e != c->msg) snprintf(c->msg, sizeof c->msg, "%s", e);
    if (st == BW_EDIVERGED) {
      c->sum.diverged = 1;
      snprintf(c->sum.diverged_msg, sizeof c->sum.diverged_msg, "%s", c->msg);
    }
    c->sum.interrupted = st == BW_EINTERRUPTED;
  }
  return st;
}

bw_status bw_cosim_summary(const bw_cosim_model *m, bw_cosim_data *c, bw_run_summary *out,
                           char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim summary: NULL");
  double wall0 = bw_wall_time();
  *out = c->sum;
  if (c->ax_count > 0) {
    out->axial_pure_mean_n = c->ax_pure_sum / (double)c->ax_count;
    out->axial_twist_mean_n = c->ax_twist_sum / (double)c->ax_count;
  }
  out->steps = c->step;
  out->duration_s = m->def.duration_s;
  out->net_displacement_m = c->net;
  double t = bw_engine_time(c->e);
  out->mean_axial_speed_m_s = t > 0 ? c->net / t : 0.0;
  bw_run_finish_summary(&c->traj, out);
  out->disturbed_volume_m3 = bw_disturbed_volume(c->map);
  /* the segments of the roll commanded (the def's, or the controls since) */
  char msg[256];
  const bw_roll_def *roll = &bw_robot_get_def(c->r)->roll;
  bw_run_fit_segments(roll->sched, roll->nsched, roll->mode != BW_NEEDLE_ROLL_HOLD,
                      m->def.constraint_length_m, &c->traj, out, msg, sizeof msg);
  out->wall_time_s = c->wall_s + (bw_wall_time() - wall0);
  out->realtime_factor = out->wall_time_s > 0 ? t / out->wall_time_s : INFINITY;
  return BW_OK;
}

bw_status bw_cosim_run(bw_cosim *c, bw_traj *traj, bw_run_summary *sum,
                       const bw_cosim_hooks *hooks, char *err, size_t errlen) {
  if (!c || !traj || !sum) return bw_errorf(BW_EINPUT, err, errlen, "cosim run: NULL argument");
  memset(traj, 0, sizeof *traj);
  memset(sum, 0, sizeof *sum);
  if (c->ran) return bw_errorf(BW_EINPUT, err, errlen, "cosim run: this co-simulation already ran");
  c->ran = 1;
  bw_cosim_set_hooks(c->d, hooks);
  /* the loop over the step: the whole duration in one call */
  bw_status st = bw_cosim_step(c->m, c->d, c->m->nsteps, err, errlen);
  bw_status ss = bw_cosim_summary(c->m, c->d, sum, NULL, 0);
  /* the trajectory passes to the caller */
  *traj = c->d->traj;
  memset(&c->d->traj, 0, sizeof c->d->traj);
  if (st == BW_OK && ss != BW_OK)
    return bw_errorf(ss, err, errlen, "cosim run: no summary");
  return st;
}

/* ---- state and controls ---- */

bw_status bw_cosim_get_state(const bw_cosim_model *m, const bw_cosim_data *c,
                             bw_cosim_state *out, char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim state: NULL");
  memset(out, 0, sizeof *out);
  out->t_s = bw_engine_time(c->e);
  out->step = c->step;
  out->run = c->run;
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body_state bs;
    if ((st = bw_engine_body_get(c->e, bw_robot_engine_body(c->r, (bw_robot_body)b), &bs)) !=
            BW_OK ||
        (st = bw_robot_body_pose(c->r, (bw_robot_body)b, &out->pose[b], &out->twist[b])) != BW_OK)
      return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
    for (int k = 0; k < 4; ++k) out->quat[b][k] = bs.quat[k];
    if (b == BW_ROBOT_SHELL) bw_mat_to_rpy(bs.rot, out->rpy_rad);
  }
  bw_robot_snapshot rs;
  if ((st = bw_robot_get_snapshot(c->r, &rs)) != BW_OK)
    return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
  out->tip_roll_rad = rs.psi_rad;
  out->tip_roll_target_rad = rs.psi_target_rad;
  out->stick = rs.code;
  out->rel_m = -rs.x_m;
  out->v_axial_m_s = rs.v1_m_s;
  out->solenoid_n = rs.solenoid_n;
  out->solenoid_on = bw_robot_solenoid_on(c->r);
  out->slid_m = rs.slid_m;
  out->net_m = c->net;
  const int d = c->last_dir;
  for (int p = 0; p < NPART; ++p)
    for (int i = 0; i < 3; ++i) {
      out->medium_force_n[p][i] = m->rate_indep ? c->full_f[p][d][i] : c->dyn_f[p][i];
      out->medium_moment_nm[p][i] = m->rate_indep ? c->full_m[p][d][i] : c->dyn_m[p][i];
    }
  memcpy(out->ref_m, c->last_ref, sizeof out->ref_m);
  if (c->step == 0) {
    /* before the first step: the reference point at the start pose */
    bw_pose p0;
    if (bw_robot_body_pose(c->r, BW_ROBOT_SHELL, &p0, NULL) == BW_OK)
      axis_point(&p0, m->ref_x_m, out->ref_m);
  }
  bw_engine_stick_force(c->e, bw_robot_stick(c->r), out->stick_force_n, out->stick_moment_nm);
  return BW_OK;
}

bw_status bw_cosim_set_roll_def(const bw_cosim_model *m, bw_cosim_data *c,
                                const bw_roll_def *roll, char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (c->run != BW_COSIM_RUNNING)
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: the run has ended (reset it first)");
  return bw_robot_set_roll(c->r, roll, err, errlen);
}

bw_status bw_cosim_set_roll(const bw_cosim_model *m, bw_cosim_data *c, double psi_rad,
                            double at_s, char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (!isfinite(psi_rad))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: roll target %g rad: must be finite", psi_rad);
  const bw_roll_def *old = &bw_robot_get_def(c->r)->roll;
  const double now = bw_engine_time(c->e);
  bw_roll_def roll = bw_roll_default();
  if (!(at_s > now)) {
    /* from now: one held point */
    roll.nsched = 1;
    roll.sched[0].t_s = 0.0;
    roll.sched[0].value = psi_rad;
    return bw_cosim_set_roll_def(m, c, &roll, err, errlen);
  }
  if (!isfinite(at_s))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: roll change at t = %g s: must be finite",
                     at_s);
  if (old->mode != BW_NEEDLE_ROLL_HOLD)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "cosim: a roll change ahead (t = %g s) needs a held roll, not a spin or "
                     "duty cycle: set the roll now instead",
                     at_s);
  /* the point active now and the later ones before at_s, then the new one */
  int j = 0;
  while (j + 1 < old->nsched && old->sched[j + 1].t_s <= now) ++j;
  int n = 0;
  if (old->nsched == 0) {
    roll.sched[n].t_s = 0.0;
    roll.sched[n++].value = 0.0;
  }
  for (int i = j; i < old->nsched && old->sched[i].t_s < at_s; ++i) roll.sched[n++] = old->sched[i];
  if (n >= BW_ROLL_SCHEDULE_MAX)
    return bw_errorf(BW_EINPUT, err, errlen,
                     "cosim: roll change at t = %g s: the schedule ahead holds %d points already",
                     at_s, n);
  roll.sched[n].t_s = at_s;
  roll.sched[n++].value = psi_rad;
  roll.nsched = n;
  return bw_cosim_set_roll_def(m, c, &roll, err, errlen);
}

bw_status bw_cosim_set_spin(const bw_cosim_model *m, bw_cosim_data *c, double rate_rad_s,
                            char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (!isfinite(rate_rad_s))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: spin rate %g rad/s: must be finite",
                     rate_rad_s);
  bw_robot_snapshot rs;
  if ((st = bw_robot_get_snapshot(c->r, &rs)) != BW_OK)
    return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
  const double now = bw_engine_time(c->e);
  const double cur = bw_roll_at(&bw_robot_get_def(c->r)->roll, now, rs.slid_m);
  /* psi(t) = cur + rate (t - now): the spin part is rate t, the held part the rest */
  bw_roll_def roll = bw_roll_default();
  roll.nsched = 1;
  roll.sched[0].t_s = 0.0;
  roll.sched[0].value = cur - rate_rad_s * now;
  roll.mode = BW_NEEDLE_ROLL_SPIN;
  roll.spin_rate_rad_s = rate_rad_s;
  return bw_cosim_set_roll_def(m, c, &roll, err, errlen);
}

bw_status bw_cosim_set_actuator(const bw_cosim_model *m, bw_cosim_data *c, int on, double volts,
                                char *err, size_t errlen) {
  bw_status st = check_pair(m, c, err, errlen);
  if (st != BW_OK) return st;
  if (c->run != BW_COSIM_RUNNING)
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: the run has ended (reset it first)");
  if (!(volts <= 0.0) && !isfinite(volts))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: volts = %g: must be finite", volts);
  bw_solenoid_def s = bw_robot_get_def(c->r)->solenoid;
  if (volts > 0.0) s.volts = volts;
  return bw_robot_set_solenoid(c->r, &s, on != 0, err, errlen);
}

/* What a query's own evaluation of the medium changes and the run must not
 * see: the stick bounds the steps use until their next refresh (with the
 * balance's axial resistance) and the profile's counts. A query keeps them
 * and puts them back, so reading the balance or the bounds between steps
 * leaves the run as it is. */
typedef struct {
  stick_bounds sb;
  bw_cosim_profile prof;
} query_keep;

/* the pose and the stick bounds at it, now, for a reader of the steering
 * balance's rows ("<what> medium.law = rft" when the law has none); the
 * caller puts back what it changes (query_keep) */
static bw_status steer_bounds_now(bw_cosim_data *c, frame *f, const char *what, char *err,
                                  size_t errlen) {
  if (!c->m->steer) return bw_errorf(BW_EINPUT, err, errlen, "cosim: %s medium.law = rft", what);
  bw_status st = get_frame(c, f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  return refresh_bounds(c, f, err, errlen);
}

/* the balance now, solved cold (guess NULL) or warm from guess, with the
 * run's own solver state and profile left as they were */
static bw_status data_steer_now(bw_cosim_data *c, int backward, const double *guess, double r[4],
                                double *residual_n, char *err, size_t errlen) {
  if (!c || !r) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  frame f;
  const query_keep kb = {c->sb, c->prof};
  int d = backward ? 1 : 0;
  bw_steer_state keep = c->qs[d];
  bw_status st = steer_bounds_now(c, &f, "the steering balance needs", err, errlen);
  if (st == BW_OK) {
    memset(&c->qs[d], 0, sizeof c->qs[d]);
    if (guess) {
      /* warm from the guess; a guess of zeros is tested at the corner first,
       * as a cold solve is (bw_steer_solve) */
      memcpy(c->qs[d].r, guess, sizeof c->qs[d].r);
      c->qs[d].solved = 1;
    }
    st = qs_solve(c, &f, d, guess ? STEER_COLD_ITERS : STEER_WARM_ITERS, err, errlen);
  }
  if (st == BW_OK) {
    memcpy(r, c->qs[d].r, 4 * sizeof *r);
    if (residual_n) *residual_n = sqrt(c->qs[d].merit);
  }
  c->qs[d] = keep;
  c->sb = kb.sb;
  c->prof = kb.prof;
  return st;
}

static bw_status data_steer_row(bw_cosim_data *c, bw_needle_twist *row, double *residual_n, char *err,
                             size_t errlen) {
  if (!row) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  double r[4];
  bw_status st = data_steer_now(c, 0, NULL, r, residual_n, err, errlen);
  if (st != BW_OK) return st;
  bw_robot_snapshot rs;
  if ((st = bw_robot_get_snapshot(c->r, &rs)) != BW_OK)
    return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
  /* v(origin) = v(ref) + w x (origin - ref), origin - ref = -x_ref e1, and
   * (k2 e2 + k3 e3) x e1 = k3 e2 - k2 e3 */
  row->psi_rad = rs.psi_rad;
  row->speed = 1.0;
  row->slip[0] = r[0] - c->m->ref_x_m * r[3];
  row->slip[1] = r[1] + c->m->ref_x_m * r[2];
  row->turn[0] = r[2];
  row->turn[1] = r[3];
  return BW_OK;
}

bw_status bw_cosim_steer_now(bw_cosim *c, int backward, double r[4], double *residual_n,
                             char *err, size_t errlen) {
  if (!c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  return data_steer_now(c->d, backward, NULL, r, residual_n, err, errlen);
}

bw_status bw_cosim_steer_from(bw_cosim *c, int backward, const double guess[4], double r[4],
                              double *residual_n, char *err, size_t errlen) {
  if (!c || !guess) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  for (int k = 0; k < 4; ++k)
    if (!isfinite(guess[k]))
      return bw_errorf(BW_EINPUT, err, errlen, "cosim: the balance's guess r[%d] = %g is not finite", k,
                       guess[k]);
  return data_steer_now(c->d, backward, guess, r, residual_n, err, errlen);
}

bw_status bw_cosim_steer_row(bw_cosim *c, bw_needle_twist *row, double *residual_n, char *err,
                             size_t errlen) {
  if (!c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  return data_steer_row(c->d, row, residual_n, err, errlen);
}

bw_status bw_cosim_roll_hold(bw_cosim *c, bw_cosim_roll_props *out, char *err, size_t errlen) {
  if (!c || !out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  bw_cosim_data *d = c->d;
  frame f;
  const query_keep kb = {d->sb, d->prof};
  bw_status st = steer_bounds_now(d, &f, "the roll's bounds need", err, errlen);
  if (st == BW_OK) {
    out->shell_hold_nm[0] = d->sb.ang_fwd_nm[0];
    out->shell_hold_nm[1] = d->sb.ang_back_nm[0];
    out->tip_resist_nm[0] = d->sb.tip_roll_nm[0];
    out->tip_resist_nm[1] = d->sb.tip_roll_nm[1];
  }
  d->sb = kb.sb;
  d->prof = kb.prof;
  if (st != BW_OK) return st;
  bw_engine *e = bw_robot_engine(d->r);
  bw_engine_mass ms, mi, mt;
  if (bw_engine_body_mass(e, bw_robot_engine_body(d->r, BW_ROBOT_SHELL), &ms) != BW_OK ||
      bw_engine_body_mass(e, bw_robot_engine_body(d->r, BW_ROBOT_INNER), &mi) != BW_OK ||
      bw_engine_body_mass(e, bw_robot_engine_body(d->r, BW_ROBOT_TIP), &mt) != BW_OK)
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: cannot read the bodies' masses");
  /* about the axis (body x): each body's own Ixx plus its centre's offset
   * from the axis */
  const bw_engine_mass *b[3] = {&ms, &mi, &mt};
  double ix[3];
  for (int k = 0; k < 3; ++k)
    ix[k] = b[k]->inertia[0] +
            b[k]->mass_kg * (b[k]->com_m[1] * b[k]->com_m[1] + b[k]->com_m[2] * b[k]->com_m[2]);
  out->shell_inertia_kg_m2 = ix[0] + ix[1];
  out->tip_inertia_kg_m2 = ix[2];
  return BW_OK;
}

bw_status bw_cosim_axial_bounds(bw_cosim *c, double *fwd_n, double *back_n, char *err,
                                size_t errlen) {
  if (!c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  return data_axial_bounds(c->d, fwd_n, back_n, err, errlen);
}
