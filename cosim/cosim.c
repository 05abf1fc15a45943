/* cosim/cosim.c — the co-simulation loop (cosim.h, docs/cosim.md) */
#include "cosim.h"

#include "steer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PART_SHELL = 0, PART_TIP = 1, NPART = 2 };
struct bw_cosim {
  bw_cosim_def def; /* as given to create (obstacle = NULL: they are in the engine) */
  bw_medium medium;
  bw_engine *e;
  bw_robot *r;
  bw_disturbed *map;
  bw_disturbed_body sweep;       /* the robot as a cylinder for the map */
  bw_mesh mesh[NPART];           /* medium-facing meshes, body frames (interface removed) */
  bw_medium_work work[NPART];
  double *facet_force[NPART];    /* snapshot scratch, N (nfacet x 3) */
  double ref_x_m;                /* reference point on the axis (body frame x), m */
  double axis_x_m[2];            /* rear face (shell mesh), tip's front: body frame x, m */
  int rft;                       /* 1: rate-independent law with axial probes */
  int check_1d;
  /* lateral (e2, e3) and angular (e, e2, e3) stick bounds, refreshed every
   * cosim.bounds_every steps */
  double lat_fwd_n[2], lat_back_n[2];
  double ang_fwd_nm[3], ang_back_nm[3];
  /* axial bounds and drive wrenches, refreshed every cosim.medium_every steps:
   * drive_*[part][d], d = 0 moving forward, 1 backward, 2 at rest */
  double ax_fwd_n, ax_back_n;
  double drive_f[NPART][3][3], drive_m[NPART][3][3];
  /* quasi-static steering (rft, docs/cosim.md): the shell's lateral motion
   * per unit axial speed, r = (s2, s3, k2, k3), at which the medium's lateral
   * wrench and the weight mode's part of gravity balance, for forward [0] and
   * backward [1] motion (steer.h) */
  int steer;
  int qs_n;                   /* 2 (held: s2, k3) or 4 */
  bw_steer_state qs[2];
  double ax_twist_n[2];       /* the law's axial resistance at the solved twist, N */
  double psi_refresh_rad;     /* the tip's roll at the last medium refresh, rad */
  double length_m;            /* the robot's length (rear face to the tip's front), m */
  /* the tip's roll against the medium: its own stick row about the axis with
   * the tip's roll resistance; the shell's roll bound is its own plus its
   * static friction (refresh_bounds) */
  double tip_roll_nm[2];      /* tip's resistance to rolling +e / -e, N m */
  bw_medium paper;            /* the paper law on the same bed: the shell's static friction */
  /* time means of the axial resistance while the shell slides (summary) */
  double ax_pure_sum, ax_twist_sum;
  long ax_count;
  double mass_kg[BW_ROBOT_NBODY];
  double gravity[3];
  long step;
  long contacts_dropped; /* the engine's count at the last check */
  long contacts_degenerate; /* the engine's degenerate-contact count at the last check */
  long engine_messages;  /* the engine's ODE-message count at the last check */
  int ran;
  int engine_inited;
  bw_cosim_profile prof;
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

void bw_cosim_free(bw_cosim *c) {
  if (!c) return;
  bw_robot_free(c->r);
  bw_engine_destroy(c->e);
  bw_disturbed_free(c->map);
  for (int p = 0; p < NPART; ++p) {
    bw_medium_work_free(&c->work[p]);
    bw_mesh_free(&c->mesh[p]);
    free(c->facet_force[p]);
  }
  if (c->engine_inited) bw_engine_shutdown();
  free(c);
}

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
  d.constraint_length_m = 0.2;
  d.weight = BW_COSIM_WEIGHT_BEARING;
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
  if (d->nobstacle < 0 || (d->nobstacle > 0 && !d->obstacle))
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: %d obstacles without their defs",
                     d->nobstacle);
  return BW_OK;
}

bw_status bw_cosim_create(const bw_cosim_def *d, bw_cosim **out, bw_cosim_def_part *part,
                          int *index, char *err, size_t errlen) {
  if (part) *part = BW_COSIM_DEF_NONE;
  if (index) *index = -1;
  if (!out) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no output");
  *out = NULL;
  if (!d) return bw_errorf(BW_EINPUT, err, errlen, "cosim: no def");
  bw_status st = check_loop(d, err, errlen);
  if (st != BW_OK) return refuse(part, BW_COSIM_DEF_LOOP, st);
  bw_cosim *c = calloc(1, sizeof *c);
  if (!c) return bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
  c->def = *d;
  c->def.nobstacle = 0;
  c->def.obstacle = NULL;
  c->check_1d = d->robot.check_1d;
  if ((st = bw_medium_init(&c->medium, &d->medium, err, errlen)) != BW_OK) {
    refuse(part, BW_COSIM_DEF_MEDIUM, st);
    goto fail;
  }
  c->rft = c->medium.def.law == BW_LAW_RFT;
  if ((st = bw_engine_init(err, errlen)) != BW_OK) goto fail;
  c->engine_inited = 1;

  c->e = bw_engine_create(&d->engine, err, errlen);
  if (!c->e) {
    st = refuse(part, BW_COSIM_DEF_ENGINE, BW_EINPUT);
    goto fail;
  }
  for (int i = 0; i < d->nobstacle; ++i) {
    bw_engine_obstacle h;
    if ((st = bw_engine_obstacle_create(c->e, &d->obstacle[i], &h, err, errlen)) != BW_OK) {
      refuse(part, BW_COSIM_DEF_OBSTACLE, st);
      if (index) *index = i;
      goto fail;
    }
  }
  if ((st = bw_robot_build(c->e, &d->robot, &c->r, err, errlen)) != BW_OK) {
    refuse(part, BW_COSIM_DEF_ROBOT, st);
    goto fail;
  }

  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_mass bm;
    bw_engine_body_mass(c->e, bw_robot_engine_body(c->r, (bw_robot_body)b), &bm);
    c->mass_kg[b] = bm.mass_kg;
  }
  for (int i = 0; i < 3; ++i) c->gravity[i] = d->engine.gravity_m_s2[i];
  c->steer = c->rft && !c->check_1d;
  c->qs_n = d->weight == BW_COSIM_WEIGHT_HELD ? 2 : 4;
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
  if (c->steer) {
    bw_medium_def pd = d->medium;
    pd.law = BW_LAW_PAPER;
    if ((st = bw_medium_init(&c->paper, &pd, err, errlen)) != BW_OK) goto fail;
  }
  /* the meshes the medium sees: shell and tip without their common face */
  {
    const bw_mesh *ms = bw_robot_body_mesh(c->r, BW_ROBOT_SHELL);
    const bw_mesh *mt = bw_robot_body_mesh(c->r, BW_ROBOT_TIP);
    st = bw_robot_facing_meshes(ms, mt, &c->mesh[PART_SHELL], &c->mesh[PART_TIP], err, errlen);
    if (st != BW_OK) goto fail;
    c->ref_x_m = 0.5 * mesh_x_extreme(mt, 1);
    c->length_m = mesh_x_extreme(mt, 1) - mesh_x_extreme(ms, 0);
    c->sweep.radius_m = d->robot.geometry.radius_m;
    c->sweep.length_m = mesh_x_extreme(mt, 1);
    c->sweep.mesh = NULL;
    /* the ends breached() checks every step: found once, not per step */
    c->axis_x_m[0] = mesh_x_extreme(&c->mesh[PART_SHELL], 0);
    c->axis_x_m[1] = mesh_x_extreme(&c->mesh[PART_TIP], 1);
  }
  for (int p = 0; p < NPART; ++p) {
    if ((st = bw_medium_work_init(&c->work[p], &c->mesh[p], err, errlen)) != BW_OK) goto fail;
    c->facet_force[p] = malloc(sizeof(double) * 3 * (size_t)c->mesh[p].nfacet_pad);
    if (!c->facet_force[p]) {
      st = bw_errorf(BW_ENOMEM, err, errlen, "cosim: out of memory");
      goto fail;
    }
  }
  st = bw_disturbed_create(d->disturbed_res_m, &c->map, err, errlen);
  if (st != BW_OK) {
    refuse(part, BW_COSIM_DEF_DISTURBED, st);
    goto fail;
  }
  *out = c;
  return BW_OK;
fail:
  bw_cosim_free(c);
  return st;
}

bw_disturbed *bw_cosim_disturbed(bw_cosim *c) { return c ? c->map : NULL; }
bw_robot *bw_cosim_robot(bw_cosim *c) { return c ? c->r : NULL; }
int bw_cosim_facet_count(const bw_cosim *c) {
  return c ? c->mesh[PART_SHELL].nfacet + c->mesh[PART_TIP].nfacet : 0;
}

void bw_cosim_get_profile(const bw_cosim *c, bw_cosim_profile *out) {
  if (!out) return;
  if (!c) {
    memset(out, 0, sizeof *out);
    return;
  }
  *out = c->prof;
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
static bw_status get_frame_parts(const bw_cosim *c, frame *f, int npart) {
  const bw_robot_body body[NPART] = {BW_ROBOT_SHELL, BW_ROBOT_TIP};
  bw_twist tw;
  for (int p = 0; p < npart; ++p) {
    bw_status st = bw_robot_body_pose(c->r, body[p], &f->pose[p], &tw);
    if (st != BW_OK) return st;
    if (p == PART_SHELL) axis_point(&f->pose[p], c->ref_x_m, f->ref);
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

static bw_status get_frame(const bw_cosim *c, frame *f) { return get_frame_parts(c, f, NPART); }

/* the medium's resistance of the whole robot to a unit twist (v of ref,
 * omega): force and moment about ref, N and N m */
static bw_status probe(bw_cosim *c, const frame *f, const double v[3], const double w[3],
                       double force[3], double moment[3], char *err, size_t errlen) {
  bw_twist tw;
  for (int i = 0; i < 3; ++i) {
    tw.v_m_s[i] = v[i];
    tw.w_rad_s[i] = w[i];
    force[i] = moment[i] = 0.0;
  }
  for (int p = 0; p < NPART; ++p) {
    bw_medium_result r;
    bw_status st = bw_medium_eval(&c->medium, &c->mesh[p], &c->work[p], &f->pose[p], &tw, f->ref,
                                  c->map, 0, NULL, &r, err, errlen);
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
static bw_status eval_parts(bw_cosim *c, const frame *f, int n, const bw_twist *tw,
                            bw_medium_result r[NPART][BW_MEDIUM_MAX_TWISTS], char *err,
                            size_t errlen) {
  for (int p = 0; p < NPART; ++p) {
    bw_status st = bw_medium_eval_twists(&c->medium, &c->mesh[p], &c->work[p], &f->pose[p], n, tw,
                                         f->ref, c->map, r[p], err, errlen);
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
static bw_status roll_bounds(bw_cosim *c, const frame *f, const bw_medium_result rs[2],
                             const bw_medium_result rt[2], char *err, size_t errlen) {
  const double *e = f->e[0];
  for (int sg = 0; sg < 2; ++sg) {
    double s = sg == 0 ? 1.0 : -1.0;
    double shell = fmax(-s * dot3(rs[sg].moment_nm, e), 0.0);
    if (sg == 0) c->ang_fwd_nm[0] = shell;
    else c->ang_back_nm[0] = shell;
    c->tip_roll_nm[sg] = fmax(-s * dot3(rt[sg].moment_nm, e), 0.0);
  }
  bw_medium_result rp;
  bw_status st = bw_medium_eval(&c->paper, &c->mesh[PART_SHELL], &c->work[PART_SHELL],
                                &f->pose[PART_SHELL], NULL, f->ref, c->map, 0, NULL, &rp, err,
                                errlen);
  if (st != BW_OK) return st;
  double fric = rp.friction_bound_n * c->def.robot.geometry.radius_m;
  c->ang_fwd_nm[0] += fric;
  c->ang_back_nm[0] += fric;
  return BW_OK;
}

/* lateral and angular holding bounds: rft, the resistance to unit motion along
 * and about the shell axes (rate-independent, so unit speed gives the bound);
 * paper, whose law bears no lateral load, cosim.hold_n / hold_nm. The ten
 * unit twists (along e2, e3 and about e, e2, e3, each way) are evaluated in
 * one pass per body. */
static bw_status refresh_bounds(bw_cosim *c, const frame *f, char *err, size_t errlen) {
  if (!c->rft) {
    for (int k = 0; k < 2; ++k) c->lat_fwd_n[k] = c->lat_back_n[k] = c->def.hold_n;
    for (int k = 0; k < 3; ++k) c->ang_fwd_nm[k] = c->ang_back_nm[k] = c->def.hold_nm;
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
        if (sg == 0) c->lat_fwd_n[k - 1] = b;
        else c->lat_back_n[k - 1] = b;
      }
      if (k == 0 && c->steer) continue; /* the roll: below */
      parts_sum(r, ang[k][sg], 1, M);
      double b = fmax(-s * dot3(M, a), 0.0);
      if (sg == 0) c->ang_fwd_nm[k] = b;
      else c->ang_back_nm[k] = b;
    }
  }
  if (c->steer) {
    const bw_medium_result rs[2] = {r[PART_SHELL][ang[0][0]], r[PART_SHELL][ang[0][1]]};
    const bw_medium_result rt[2] = {r[PART_TIP][ang[0][0]], r[PART_TIP][ang[0][1]]};
    return roll_bounds(c, f, rs, rt, err, errlen);
  }
  return BW_OK;
}

/* the steering solve's probe: the medium on shell + tip at the current poses */
typedef struct {
  bw_cosim *c;
  const frame *f;
} qs_user;

static bw_status qs_probe(void *user, const double v[3], const double w[3], double F[3],
                          double M[3], char *err, size_t errlen) {
  qs_user *u = user;
  return probe(u->c, u->f, v, w, F, M, err, errlen);
}

/* gravity on the three bodies: force and moment about ref */
static bw_status gravity_wrench(bw_cosim *c, const frame *f, double F[3], double M[3]) {
  for (int i = 0; i < 3; ++i) F[i] = M[i] = 0.0;
  for (int b = 0; b < BW_ROBOT_NBODY; ++b) {
    bw_engine_body_state bs;
    bw_status st = bw_engine_body_get(c->e, bw_robot_engine_body(c->r, (bw_robot_body)b), &bs);
    if (st != BW_OK) return st;
    double fg[3], d[3];
    for (int i = 0; i < 3; ++i) {
      fg[i] = c->mass_kg[b] * c->gravity[i];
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
static bw_status qs_problem(bw_cosim *c, const frame *f, int d, bw_steer_problem *p) {
  memset(p, 0, sizeof *p);
  p->n = c->qs_n;
  p->sg = d == 0 ? 1.0 : -1.0;
  memcpy(p->e, f->e, sizeof p->e);
  p->length_m = c->length_m;
  double F[3], M[3];
  bw_status st = gravity_wrench(c, f, F, M);
  if (st != BW_OK) return st;
  if (c->def.weight == BW_COSIM_WEIGHT_BEARING) {
    /* components along e2, e3 (force) and about e2, e3 (moment) */
    double W[4] = {dot3(F, f->e[1]), dot3(F, f->e[2]), dot3(M, f->e[1]), dot3(M, f->e[2])};
    double X[4] = {uncarried(W[0], c->lat_fwd_n[0], c->lat_back_n[0]),
                   uncarried(W[1], c->lat_fwd_n[1], c->lat_back_n[1]),
                   uncarried(W[2], c->ang_fwd_nm[1], c->ang_back_nm[1]),
                   uncarried(W[3], c->ang_fwd_nm[2], c->ang_back_nm[2])};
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

/* the steering solve for direction d (warm-started; a cold first solve takes
 * up to 40 Newton steps), and the law's axial resistance at the solution
 * (from the solve's own last evaluation) */
static bw_status qs_solve(bw_cosim *c, const frame *f, int d, char *err, size_t errlen) {
  bw_steer_problem p;
  bw_status st = qs_problem(c, f, d, &p);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's bodies");
  qs_user u = {c, f};
  /* warm: Newton steps until |G| < 1e-4 N (usually one), at most 8 */
  p.tol_n2 = 1e-6;
  p.restart_n2 = 1e-4; /* |G| = 10 mN: a trapped iteration */
  st = bw_steer_solve(&p, qs_probe, &u, &c->qs[d], c->qs[d].solved ? 8 : 40, err, errlen);
  if (st != BW_OK) return st;
  c->ax_twist_n[d] = fmax(-p.sg * c->qs[d].axial_n, 0.0);
  return BW_OK;
}

/* after a step in which the shell slides: the lateral motion of the whole
 * robot set to its quasi-static value r |u| (sideslip along e2 and turn rate
 * about e3; with four unknowns also sideslip along e3 and turn rate about e2)
 * by a rigid velocity increment of all three bodies, so joints stay
 * satisfied */
static bw_status qs_project(bw_cosim *c, char *err, size_t errlen) {
  frame f;
  bw_status st = get_frame_parts(c, &f, 1); /* the shell's twist and axes are all it reads */
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  const bw_twist *t = &f.tw[PART_SHELL];
  double u = dot3(t->v_m_s, f.e[0]);
  if (u == 0.0) return BW_OK;
  const double *r = c->qs[u > 0 ? 0 : 1].r;
  const int four = c->qs_n == 4;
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
static bw_status refresh_medium(bw_cosim *c, const frame *f, char *err, size_t errlen) {
  const double *e = f->e[0];
  c->ax_fwd_n = c->ax_back_n = 0.0;
  if (c->rft) {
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
    bw_status st = bw_medium_eval(&c->medium, &c->mesh[p], &c->work[p], &f->pose[p], NULL, f->ref,
                                  c->map, 0, NULL, &r, err, errlen);
    if (st != BW_OK) return st;
    c->ax_fwd_n += r.axial_fwd_n;
    c->ax_back_n += r.axial_back_n;
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < 3; ++i) {
        c->drive_f[p][d][i] = r.pressure_force_n[i];
        c->drive_m[p][d][i] = r.pressure_moment_nm[i];
      }
  }
  return BW_OK;
}

/* steps 2 and 3 of the loop: medium wrenches and bounds onto the robot */
static bw_status apply_medium(bw_cosim *c, double *t_medium, char *err, size_t errlen) {
  double t0 = bw_wall_time();
  frame f;
  bw_status st = get_frame(c, &f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  if (c->step % c->def.bounds_every == 0)
    if ((st = refresh_bounds(c, &f, err, errlen)) != BW_OK) return st;
  /* the medium is refreshed every medium_every steps and, for a turning
   * tip, whenever its roll moved by medium_every_deg since the last refresh
   * (the roll is part of the pose: a spinning tip turns degrees per step) */
  const double psi = bw_robot_tip_roll(c->r);
  const int refresh = c->step % c->def.medium_every == 0 ||
                      fabs(psi - c->psi_refresh_rad) >= c->def.medium_every_deg * BW_DEG;
  if (refresh) {
    if ((st = refresh_medium(c, &f, err, errlen)) != BW_OK) return st;
    c->psi_refresh_rad = psi;
  }
  /* the shell's axial velocity at the start of the step picks the drive */
  double u = dot3(f.tw[PART_SHELL].v_m_s, f.e[0]);
  int d = u > 0.0 ? 0 : u < 0.0 ? 1 : 2;
  /* rft while sliding: lateral motion and turning follow the steering balance
   * (qs_project after the step); the rows hold the axis, the roll and, in the
   * held mode, heave and pitch */
  int steer = c->steer && d < 2;
  if (steer && (refresh || !c->qs[d].solved))
    if ((st = qs_solve(c, &f, d, err, errlen)) != BW_OK) return st;
  double t1 = bw_wall_time();
  *t_medium += t1 - t0;
  bw_engine_stick_bounds bd;
  memset(&bd, 0, sizeof bd);
  /* rows: the axis (the medium's axial resistance), then the held directions;
   * while steering the directions of the balance are left to it */
  const int lin_k[3] = {0, 2, 1}, ang_k[3] = {0, 1, 2};
  const int four = steer && c->qs_n == 4;
  bd.nlin = four ? 1 : steer ? 2 : 3;
  bd.nang = four ? 1 : steer ? 2 : 3;
  for (int j = 0; j < 3; ++j) {
    int kl = lin_k[j], ka = ang_k[j];
    for (int i = 0; i < 3; ++i) {
      bd.lin_axis[j][i] = f.e[kl][i];
      bd.ang_axis[j][i] = f.e[ka][i];
    }
    bd.lin_fwd_n[j] = kl == 0 ? c->ax_fwd_n : c->lat_fwd_n[kl - 1];
    bd.lin_back_n[j] = kl == 0 ? c->ax_back_n : c->lat_back_n[kl - 1];
    bd.ang_fwd_nm[j] = c->ang_fwd_nm[ka];
    bd.ang_back_nm[j] = c->ang_back_nm[ka];
  }
  if (steer) {
    /* the axial resistance while sliding: pure axial, or the law's at the
     * solved twist (cosim.axial_resistance); both go into the summary */
    double pure = d == 0 ? c->ax_fwd_n : c->ax_back_n;
    c->ax_pure_sum += pure;
    c->ax_twist_sum += c->ax_twist_n[d];
    c->ax_count++;
    if (c->def.axial_resistance == BW_COSIM_AXIAL_TWIST) {
      if (d == 0) bd.lin_fwd_n[0] = c->ax_twist_n[0];
      else bd.lin_back_n[0] = c->ax_twist_n[1];
    }
  }
  if ((st = bw_robot_set_stick(c->r, &bd, err, errlen)) != BW_OK) return st;
  if (c->steer) {
    /* the tip's roll against the medium */
    bw_engine_stick_bounds tb;
    memset(&tb, 0, sizeof tb);
    tb.nang = 1;
    for (int i = 0; i < 3; ++i) tb.ang_axis[0][i] = f.e[0][i];
    tb.ang_fwd_nm[0] = c->tip_roll_nm[0];
    tb.ang_back_nm[0] = c->tip_roll_nm[1];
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
      double g2 = dot3(c->gravity, e2), g3 = four ? dot3(c->gravity, e3) : 0.0;
      double fg[3], fc[3], mr[3], dcom[3];
      for (int i = 0; i < 3; ++i) {
        fg[i] = -c->mass_kg[b] * (g2 * e2[i] + g3 * e3[i]);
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

/* rpy with R = Rz(yaw) Ry(pitch) Rx(roll), burrow's one convention: pitch > 0
 * tilts the nose down (+ 0.0 turns a -0 into 0) */
static void rpy_of(const double R[9], double rpy[3]) {
  rpy[0] = atan2(R[7], R[8]);
  rpy[1] = atan2(-R[6], hypot(R[0], R[3])) + 0.0;
  rpy[2] = atan2(R[3], R[0]);
}

static bw_status record(bw_cosim *c, bw_traj *traj, bw_run_summary *sum, char *err,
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
  rpy_of(bs.rot, &traj->rpy[3 * i]);
  traj->s_rel[i] = -rs.x_m;
  traj->v_axial[i] = rs.v1_m_s;
  traj->f_solenoid[i] = rs.solenoid_n;
  traj->psi[i] = rs.psi_rad;
  traj->state[i] = (int)rs.code;
  traj->n = i + 1;
  return BW_OK;
}

static bw_status snapshot(bw_cosim *c, const bw_cosim_hooks *h, int sample, char *err,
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
    st = bw_medium_eval(&c->medium, &c->mesh[p], &c->work[p], &f.pose[p], &f.tw[p], f.ref, c->map,
                        0, c->facet_force[p], &r, err, errlen);
    if (st != BW_OK) return st;
    s.part[p].name = names[p];
    s.part[p].mesh = &c->mesh[p];
    s.part[p].pose = f.pose[p];
    s.part[p].facet_force_n = c->facet_force[p];
  }
  return h->snapshot(h->user, &s);
}

static bw_status shell_pose(const bw_cosim *c, bw_pose *p, char *err, size_t errlen) {
  bw_status st = bw_robot_body_pose(c->r, BW_ROBOT_SHELL, p, NULL);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the shell's pose");
  return BW_OK;
}

/* the map follows the shell at pose p */
static bw_status track(bw_cosim *c, const bw_pose *p, char *err, size_t errlen) {
  return bw_disturbed_track(c->map, &c->sweep, p, NULL, err, errlen);
}

/* a point of the robot's axis (rear face centre, tip) above the free surface,
 * the shell at pose p */
static int breached(const bw_cosim *c, const bw_pose *p, double where[3]) {
  for (int k = 0; k < 2; ++k) {
    axis_point(p, c->axis_x_m[k], where);
    if (where[2] > c->medium.def.surface_z_m) return 1;
  }
  return 0;
}

static void finish(bw_cosim *c, bw_traj *traj, bw_run_summary *sum, double net, double wall0) {
  if (c->ax_count > 0) {
    sum->axial_pure_mean_n = c->ax_pure_sum / (double)c->ax_count;
    sum->axial_twist_mean_n = c->ax_twist_sum / (double)c->ax_count;
  }
  sum->steps = c->step;
  sum->duration_s = c->def.duration_s;
  sum->net_displacement_m = net;
  double t = bw_engine_time(c->e);
  sum->mean_axial_speed_m_s = t > 0 ? net / t : 0.0;
  bw_run_finish_summary(traj, sum);
  sum->disturbed_volume_m3 = bw_disturbed_volume(c->map);
  char msg[256];
  const bw_roll_def *roll = &c->def.robot.roll;
  bw_run_fit_segments(roll->sched, roll->nsched, roll->mode != BW_NEEDLE_ROLL_HOLD,
                      c->def.constraint_length_m, traj, sum, msg, sizeof msg);
  sum->wall_time_s = bw_wall_time() - wall0;
  sum->realtime_factor = sum->wall_time_s > 0 ? t / sum->wall_time_s : INFINITY;
}

bw_status bw_cosim_run(bw_cosim *c, bw_traj *traj, bw_run_summary *sum,
                       const bw_cosim_hooks *hooks, char *err, size_t errlen) {
  if (!c || !traj || !sum) return bw_errorf(BW_EINPUT, err, errlen, "cosim run: NULL argument");
  memset(traj, 0, sizeof *traj);
  memset(sum, 0, sizeof *sum);
  sum->model = "cosim";
  sum->drag_source = c->check_1d ? "1-D check mode: reduced model's drag" : "medium kernel";
  sum->thrust_mean_velocity_m_s = NAN;
  sum->drag_fwd_n = sum->drag_back_n = NAN;
  sum->weight_mode = c->steer ? bw_cosim_weight_name(c->def.weight) : NULL;
  sum->axial_mode = c->steer ? bw_cosim_axial_name(c->def.axial_resistance) : NULL;
  sum->axial_pure_mean_n = sum->axial_twist_mean_n = NAN;
  if (c->ran) return bw_errorf(BW_EINPUT, err, errlen, "cosim run: this co-simulation already ran");
  c->ran = 1;
  const bw_cosim_hooks none = {0};
  const bw_cosim_hooks *h = hooks ? hooks : &none;
  const bw_cosim_def *s = &c->def;
  double dt = s->engine.dt_s, hz = s->sample_hz;
  long nsteps = lround(s->duration_s / dt);
  int nsamp = (int)floor(s->duration_s * hz + 1e-9) + 1;
  bw_status st = bw_traj_alloc(traj, nsamp, err, errlen);
  if (st != BW_OK) return st;
  /* the axial resistance at the initial pose, for comparisons with the
   * reduced model's drag */
  if (!c->check_1d) {
    st = bw_cosim_axial_bounds(c, &sum->drag_fwd_n, &sum->drag_back_n, err, errlen);
    if (st != BW_OK) return st;
  }
  double wall0 = bw_wall_time(), net = 0.0;
  long every = nsteps / 100 > 0 ? nsteps / 100 : 1;

  double t0 = bw_wall_time();
  if (!c->check_1d) {
    bw_pose p0;
    if ((st = shell_pose(c, &p0, err, errlen)) != BW_OK) return st;
    if ((st = track(c, &p0, err, errlen)) != BW_OK) return st;
  }
  double t1 = bw_wall_time();
  c->prof.disturbed_s += t1 - t0;
  int next = 0; /* next sample index */
  for (long k = 0;; ++k) {
    /* 5. samples at sim.sample_hz (sample i at step round(i / (hz dt))) */
    t0 = bw_wall_time();
    while (next < nsamp && (double)k * dt >= next / hz - 0.5 * dt) {
      if ((st = record(c, traj, sum, err, errlen)) != BW_OK) goto out;
      if (h->sample && (st = h->sample(h->user, traj, traj->n - 1)) != BW_OK) goto out;
      if (h->snapshot && h->snapshot_every > 0 && next % h->snapshot_every == 0)
        if ((st = snapshot(c, h, next, err, errlen)) != BW_OK) goto out;
      ++next;
    }
    if (h->progress && (k % every == 0 || k == nsteps)) h->progress(h->user, k * dt, nsteps * dt);
    t1 = bw_wall_time();
    c->prof.output_s += t1 - t0;
    if (k == nsteps) break;
    if (h->stop && *h->stop) {
      st = bw_errorf(BW_EINTERRUPTED, err, errlen, "interrupted at t = %.6g s", k * dt);
      goto out;
    }
    /* 1. actuators */
    t0 = bw_wall_time();
    if ((st = bw_robot_pre_step(c->r, err, errlen)) != BW_OK) goto out;
    double tm = 0.0;
    /* 2.-3. medium wrench and bounds (the 1-D check's rows were set at build) */
    if (!c->check_1d && (st = apply_medium(c, &tm, err, errlen)) != BW_OK) goto out;
    /* 3. the engine step with stick/slip */
    st = bw_robot_step(c->r, err, errlen);
    c->step = k + 1;
    t1 = bw_wall_time();
    c->prof.medium_s += tm;
    c->prof.engine_s += t1 - t0 - tm;
    if (st != BW_OK) goto out;
    long dropped = bw_engine_contacts_dropped(c->e);
    if (dropped > c->contacts_dropped) {
      bw_run_warn(sum, BW_WARN_CONTACTS, dropped - c->contacts_dropped, (k + 1) * dt,
                  "t = %.6g s: %ld contacts past the engine's max_contacts = %d not stored",
                  (k + 1) * dt, dropped - c->contacts_dropped, c->def.engine.max_contacts);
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
    if (c->steer && (st = qs_project(c, err, errlen)) != BW_OK) goto out;
    bw_robot_snapshot rs;
    bw_robot_get_snapshot(c->r, &rs);
    net += rs.v1_m_s * dt;
    /* a robot that leaves the sand stops there (the medium no longer holds it);
     * the breach check and the map read the shell's pose once */
    bw_pose shell;
    memset(&shell, 0, sizeof shell);
    if (!c->check_1d) {
      double where[3];
      if ((st = shell_pose(c, &shell, err, errlen)) != BW_OK) goto out;
      if (breached(c, &shell, where)) {
        double tb = bw_engine_time(c->e);
        snprintf(sum->stop_msg, sizeof sum->stop_msg,
                 "breached the surface at t = %.6g s (axis point at (%.4g, %.4g, %.4g) m)", tb,
                 where[0], where[1], where[2]);
        sum->stopped = 1;
        sum->stop_kind = BW_STOP_BREACHED;
        st = record(c, traj, sum, err, errlen);
        c->prof.post_s += bw_wall_time() - t1;
        if (st != BW_OK) goto out;
        break;
      }
    }
    /* 4. the disturbed-soil map (bw_disturbed_track waits for a voxel of motion) */
    t0 = bw_wall_time();
    c->prof.post_s += t0 - t1;
    if (!c->check_1d) {
      if ((st = track(c, &shell, err, errlen)) != BW_OK) goto out;
      c->prof.disturbed_s += bw_wall_time() - t0;
    }
  }
out:
  c->prof.steps = c->step;
  c->prof.total_s += bw_wall_time() - wall0;
  if (st == BW_EDIVERGED) {
    sum->diverged = 1;
    snprintf(sum->diverged_msg, sizeof sum->diverged_msg, "%s", err ? err : "diverged");
  }
  sum->interrupted = st == BW_EINTERRUPTED;
  finish(c, traj, sum, net, wall0);
  return st;
}

bw_status bw_cosim_steer_now(bw_cosim *c, int backward, double r[4], double *residual_n,
                             char *err, size_t errlen) {
  if (!c || !r) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  if (!c->steer)
    return bw_errorf(BW_EINPUT, err, errlen, "cosim: the steering balance needs medium.law = rft");
  frame f;
  bw_status st = get_frame(c, &f);
  if (st != BW_OK) return bw_errorf(st, err, errlen, "cosim: cannot read the robot's pose");
  if ((st = refresh_bounds(c, &f, err, errlen)) != BW_OK) return st;
  int d = backward ? 1 : 0;
  bw_steer_state keep = c->qs[d];
  memset(&c->qs[d], 0, sizeof c->qs[d]);
  st = qs_solve(c, &f, d, err, errlen);
  if (st == BW_OK) {
    memcpy(r, c->qs[d].r, 4 * sizeof *r);
    if (residual_n) *residual_n = sqrt(c->qs[d].merit);
  }
  c->qs[d] = keep;
  return st;
}

bw_status bw_cosim_steer_row(bw_cosim *c, bw_needle_twist *row, double *residual_n, char *err,
                             size_t errlen) {
  if (!row) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  double r[4];
  bw_status st = bw_cosim_steer_now(c, 0, r, residual_n, err, errlen);
  if (st != BW_OK) return st;
  bw_robot_snapshot rs;
  if ((st = bw_robot_get_snapshot(c->r, &rs)) != BW_OK)
    return bw_errorf(st, err, errlen, "cosim: cannot read the robot's state");
  /* v(origin) = v(ref) + w x (origin - ref), origin - ref = -x_ref e1, and
   * (k2 e2 + k3 e3) x e1 = k3 e2 - k2 e3 */
  row->psi_rad = rs.psi_rad;
  row->speed = 1.0;
  row->slip[0] = r[0] - c->ref_x_m * r[3];
  row->slip[1] = r[1] + c->ref_x_m * r[2];
  row->turn[0] = r[2];
  row->turn[1] = r[3];
  return BW_OK;
}

bw_status bw_cosim_axial_bounds(bw_cosim *c, double *fwd_n, double *back_n, char *err,
                                size_t errlen) {
  if (!c) return bw_errorf(BW_EINPUT, err, errlen, "cosim: NULL");
  if (c->step == 0 && !c->check_1d) {
    frame f;
    bw_status st = get_frame(c, &f);
    if (st == BW_OK) st = refresh_medium(c, &f, err, errlen);
    if (st != BW_OK) return st;
  }
  if (fwd_n) *fwd_n = c->ax_fwd_n;
  if (back_n) *back_n = c->ax_back_n;
  return BW_OK;
}
