/* plan/plan.c — A* over duty-cycled arcs of the tabulated needle model (plan.h) */
#include "plan.h"

#include "spatial.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bw_plan_def bw_plan_default(void) {
  bw_plan_def d;
  memset(&d, 0, sizeof d);
  d.table_scale = 1.0;
  d.speed_m_s = 0.01;
  d.quat0[0] = 1.0;
  d.point_x_m = 0.2;
  d.tol_m = 0.005;
  d.step_m = 0.02;
  d.npsi = 12;
  d.nduty = 3;
  d.cell_m = 0.005;
  d.cell_rad = 10.0 * BW_PI / 180.0;
  d.max_length_m = 1.0;
  d.max_nodes = 200000;
  d.switch_cost_m = 0.002;
  d.shot_m = 0.1;
  d.robot_radius_m = 0.016;
  d.robot_length_m = 0.2;
  d.margin_m = 0.005;
  d.surface = 1;
  d.min_speed = 0.25;
  return d;
}

static void row_at(const bw_plan_def *d, double psi, bw_needle_twist *r) {
  bw_needle_def nd = bw_needle_default();
  nd.table = d->table;
  nd.ntable = d->ntable;
  bw_needle_twist_at(&nd, psi, r, NULL, 0);
}

/* the table's mean row over a turn: the rows are linear between points, so
 * the mean of the piecewise-linear row is the trapezoid over its rows */
static void mean_row(const bw_plan_def *d, bw_needle_twist *m) {
  const bw_needle_twist z = {0, 0, {0, 0}, {0, 0}};
  *m = z;
  const int n = 360;
  for (int i = 0; i < n; ++i) {
    bw_needle_twist q;
    row_at(d, 2.0 * BW_PI * i / n, &q);
    m->speed += q.speed / n;
    for (int k = 0; k < 2; ++k) m->slip[k] += q.slip[k] / n, m->turn[k] += q.turn[k] / n;
  }
}

/* the twist per metre slid of the row r held for 1 - duty and the mean row
 * m for duty, lambda applied, and its speed (may be NULL) */
static void twist_mix(const bw_plan_def *d, const bw_needle_twist *r, const bw_needle_twist *m,
                      double duty, double v[3], double w[3], double *speed) {
  const double a = 1.0 - duty, lam = d->table_scale;
  v[0] = 1.0;
  w[0] = 0.0;
  for (int k = 0; k < 2; ++k) {
    v[1 + k] = lam * (a * r->slip[k] + duty * m->slip[k]);
    w[1 + k] = lam * (a * r->turn[k] + duty * m->turn[k]);
  }
  if (speed) *speed = a * r->speed + duty * m->speed;
}

/* bw_plan_twist with the mean row m given (needed when duty > 0) */
static void twist_with_mean(const bw_plan_def *d, const bw_needle_twist *m, double psi_rad,
                            double duty, double v[3], double w[3], double *speed) {
  bw_needle_twist r;
  row_at(d, psi_rad, &r);
  twist_mix(d, &r, m, duty, v, w, speed);
}

void bw_plan_twist(const bw_plan_def *d, double psi_rad, double duty, double v[3], double w[3],
                   double *speed) {
  bw_needle_twist m = {0, 0, {0, 0}, {0, 0}};
  if (duty > 0) mean_row(d, &m);
  twist_with_mean(d, &m, psi_rad, duty, v, w, speed);
}

/* the pose-dependent model's twist of (psi, duty) at the pose (R, p), as
 * twist_with_mean's: the row there, and the mean of the rows there over
 * mean_rolls (or ntable) equally spaced rolls (exact for rows linear
 * between rolls so spaced, whatever their offset); *slowest the slowest
 * roll read (NaN if any is) */
static void pose_twist(const bw_plan_def *d, const double R[9], const double p[3], double psi,
                       double duty, double v[3], double w[3], double *speed, double *slowest) {
  bw_needle_twist r = {0, 0, {0, 0}, {0, 0}}, m = r;
  *slowest = INFINITY;
  if (duty < 1.0) {
    d->row(d->row_user, p, R, psi, &r);
    *slowest = r.speed;
  }
  const int nm = d->mean_rolls > 0 ? d->mean_rolls : d->ntable;
  if (duty > 0.0)
    for (int i = 0; i < nm; ++i) {
      bw_needle_twist q;
      d->row(d->row_user, p, R, 2.0 * BW_PI * i / nm, &q);
      if (!(q.speed >= *slowest)) *slowest = q.speed; /* a NaN speed wins */
      m.speed += q.speed / nm;
      for (int k = 0; k < 2; ++k) m.slip[k] += q.slip[k] / nm, m.turn[k] += q.turn[k] / nm;
    }
  twist_mix(d, &r, &m, duty, v, w, speed);
}

/* the sub-steps of a primitive (every 2 mm or less) */
static int sub_steps(const bw_plan_def *d) { return (int)ceil(d->step_m / 0.002); }

/* the body moved by the body-frame displacement (dR, dp) */
static void compose(double R[9], double p[3], const double dR[9], const double dp[3]) {
  for (int i = 0; i < 3; ++i) p[i] += R[3 * i] * dp[0] + R[3 * i + 1] * dp[1] + R[3 * i + 2] * dp[2];
  bw_mat3_mul(R, dR, R);
}

static int twist_finite(const double v[3], const double w[3], double speed) {
  return isfinite(v[1]) && isfinite(v[2]) && isfinite(w[1]) && isfinite(w[2]) && isfinite(speed);
}

/* The pose-dependent model over one primitive's length step_m from the
 * pose (R, p) along (psi, duty): the twist by the explicit midpoint rule
 * over that piece (the row at its start, then at the pose halfway along
 * it), held for the piece and given as its motion over one sub-step h (dR,
 * dp, body frame); *speed (may be NULL) the midpoint's. 0 where the model
 * has no finite row (a pose it does not know) or a roll the piece passes
 * (the held one, every roll of a duty cycle) is slower than min_speed (a
 * stall: per metre slid its rates grow without bound as the speed goes to
 * zero): a piece a plan does not enter. */
static int pose_piece(const bw_plan_def *d, double psi, double duty, double h, const double R[9],
                      const double p[3], double dR[9], double dp[3], double *speed) {
  double v[3], w[3], sp, slow, Rm[9], pm[3];
  pose_twist(d, R, p, psi, duty, v, w, &sp, &slow);
  if (!twist_finite(v, w, sp) || !(slow >= d->min_speed)) return 0;
  bw_se3_exp(v, w, 0.5 * d->step_m, dR, dp);
  memcpy(Rm, R, sizeof Rm);
  memcpy(pm, p, sizeof pm);
  compose(Rm, pm, dR, dp);
  pose_twist(d, Rm, pm, psi, duty, v, w, &sp, &slow);
  if (!twist_finite(v, w, sp) || !(slow >= d->min_speed)) return 0;
  bw_se3_exp(v, w, h, dR, dp);
  if (speed) *speed = sp;
  return 1;
}

/* distance from point q to an obstacle's surface (< 0 inside) */
static double obstacle_dist(const bw_plan_obstacle *o, const double q[3]) {
  double r[3];
  for (int i = 0; i < 3; ++i) r[i] = q[i] - o->pos_m[i];
  if (o->shape == BW_PLAN_SPHERE) return sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) - o->radius_m;
  /* into the box frame: R^T r */
  double out2 = 0.0, in = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    double c = o->rot[k] * r[0] + o->rot[3 + k] * r[1] + o->rot[6 + k] * r[2];
    double e = fabs(c) - o->half_m[k];
    if (e > 0) out2 += e * e;
    if (e > in) in = e;
  }
  return out2 > 0 ? sqrt(out2) : in;
}

double bw_plan_clearance(const bw_plan_def *d, const double R[9], const double p[3],
                         const char **which) {
  const double infl = d->robot_radius_m + d->margin_m;
  double best = INFINITY;
  const char *name = "nothing";
  /* the axis at points every 10 mm or less */
  int n = (int)ceil(d->robot_length_m / 0.01);
  if (n < 1) n = 1;
  for (int j = 0; j <= n; ++j) {
    double q[3], x = d->robot_length_m * j / n;
    for (int i = 0; i < 3; ++i) q[i] = p[i] + x * R[3 * i];
    if (d->surface) {
      /* the axis stays below the surface (the breach the runs stop at) */
      double c = d->surface_z_m - q[2];
      if (c < best) best = c, name = "the free surface";
    }
    if (d->container)
      for (int i = 0; i < 3; ++i) {
        double c = fmin(q[i] - d->box_min_m[i], d->box_max_m[i] - q[i]) - infl;
        if (i == 2) c = q[2] - d->box_min_m[2] - infl; /* open top */
        if (c < best) best = c, name = "the container";
      }
    for (int k = 0; k < d->nobstacle; ++k) {
      double c = obstacle_dist(&d->obstacle[k], q) - infl;
      if (c < best) best = c, name = d->obstacle[k].name ? d->obstacle[k].name : "an obstacle";
    }
  }
  if (which) *which = name;
  return best;
}

/* bw_plan_clearance(d, R, p, NULL) > 0, cheaper and with the same answer: a
 * plane's clearance is monotone along the axis (in floating point too: q is
 * p + x e with x increasing), so of the sampled points only the ends can be
 * the nearest to the surface and to each container wall; an obstacle is
 * sampled only when the whole axis segment (a sphere: its exact distance; a
 * box: its circumscribed sphere's) comes within the inflated radius, with a
 * margin far above rounding */
static int is_clear(const bw_plan_def *d, const double R[9], const double p[3]) {
  if (d->max_pitch_rad > 0 && fabs(R[6]) > sin(d->max_pitch_rad)) return 0;
  const double infl = d->robot_radius_m + d->margin_m, L = d->robot_length_m;
  const double e[3] = {R[0], R[3], R[6]};
  int n = (int)ceil(L / 0.01); /* bw_plan_clearance's points, of which the ends */
  if (n < 1) n = 1;
  const double x1 = L * n / n;
  double q[2][3];
  for (int i = 0; i < 3; ++i) q[0][i] = p[i] + 0.0 * e[i], q[1][i] = p[i] + x1 * e[i];
  for (int j = 0; j < 2; ++j) {
    if (d->surface && d->surface_z_m - q[j][2] <= 0) return 0;
    if (d->container)
      for (int i = 0; i < 3; ++i) {
        double c = fmin(q[j][i] - d->box_min_m[i], d->box_max_m[i] - q[j][i]) - infl;
        if (i == 2) c = q[j][2] - d->box_min_m[2] - infl; /* open top */
        if (c <= 0) return 0;
      }
  }
  if (d->nobstacle == 0) return 1;
  for (int k = 0; k < d->nobstacle; ++k) {
    const bw_plan_obstacle *o = &d->obstacle[k];
    double r[3], a = 0.0;
    for (int i = 0; i < 3; ++i) r[i] = o->pos_m[i] - p[i], a += r[i] * e[i];
    a = fmax(0.0, fmin(L, a)); /* the axis point nearest the centre */
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) d2 += (r[i] - a * e[i]) * (r[i] - a * e[i]);
    double reach = o->shape == BW_PLAN_SPHERE
                       ? o->radius_m
                       : sqrt(o->half_m[0] * o->half_m[0] + o->half_m[1] * o->half_m[1] +
                              o->half_m[2] * o->half_m[2]);
    if (sqrt(d2) - reach - infl <= 1e-9) return bw_plan_clearance(d, R, p, NULL) > 0;
  }
  return 1;
}

static void nose_of(const bw_plan_def *d, const double R[9], const double p[3], double q[3]) {
  for (int i = 0; i < 3; ++i) q[i] = p[i] + d->point_x_m * R[3 * i];
}

static double dist3(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* ---- the search ---- */
typedef struct {
  double R[9], p[3];
  double g;       /* slid so far, m */
  int parent;     /* node index, -1 for the start */
  int prim;       /* primitive from the parent */
  double part_m;  /* a goal node: slid along prim (else step_m) */
  int goal;
  int closed;
} node;

typedef struct {
  double f;
  int node;
} heap_item;

typedef struct {
  heap_item *a;
  int n, cap;
} heap;

static int heap_push(heap *h, double f, int nd) {
  if (h->n == h->cap) {
    int cap = h->cap ? 2 * h->cap : 1024;
    heap_item *a = realloc(h->a, sizeof *a * (size_t)cap);
    if (!a) return 0;
    h->a = a, h->cap = cap;
  }
  int i = h->n++;
  /* ties broken by node index: the same order on every machine */
  while (i > 0) {
    int par = (i - 1) / 2;
    if (h->a[par].f < f || (h->a[par].f == f && h->a[par].node < nd)) break;
    h->a[i] = h->a[par];
    i = par;
  }
  h->a[i].f = f, h->a[i].node = nd;
  return 1;
}

static heap_item heap_pop(heap *h) {
  heap_item top = h->a[0], last = h->a[--h->n];
  int i = 0;
  for (;;) {
    int c = 2 * i + 1;
    if (c >= h->n) break;
    if (c + 1 < h->n && (h->a[c + 1].f < h->a[c].f ||
                         (h->a[c + 1].f == h->a[c].f && h->a[c + 1].node < h->a[c].node)))
      ++c;
    if (last.f < h->a[c].f || (last.f == h->a[c].f && last.node < h->a[c].node)) break;
    h->a[i] = h->a[c];
    i = c;
  }
  if (h->n > 0) h->a[i] = last;
  return top;
}

/* the state's cell: nose position, heading, elevation */
typedef struct {
  long long key;
  int node;
} slot;

static long long cell_key(const bw_plan_def *d, const double R[9], const double p[3]) {
  double q[3];
  nose_of(d, R, p, q);
  /* unsigned arithmetic: the key wraps (a hash), never overflows */
  unsigned long long k = 0;
  for (int i = 0; i < 3; ++i) k = k * 1000003ULL + (unsigned long long)(long long)floor(q[i] / d->cell_m);
  double yaw = atan2(R[3], R[0]), el = asin(fmax(-1.0, fmin(1.0, R[6])));
  k = k * 1009ULL + (unsigned long long)(long long)floor(yaw / d->cell_rad);
  k = k * 1009ULL + (unsigned long long)(long long)floor(el / d->cell_rad);
  return (long long)(k >> 1);
}

typedef struct {
  double v[3], w[3], speed;
  double psi, duty;
} prim;

/* room for need nodes (doubling); 0 when out of memory (*nodes kept) */
static int grow_nodes(node **nodes, size_t *ncap, size_t need) {
  if (need <= *ncap) return 1;
  node *nw = realloc(*nodes, sizeof *nw * 2 * *ncap);
  if (!nw) return 0;
  *nodes = nw;
  *ncap *= 2;
  return 1;
}

/* a goal node after node parent along primitive k for part_m, at cost g,
 * queued; 0 when out of memory */
static int push_goal(node *nodes, size_t *nn, heap *hp, const double R0[9], const double p0[3],
                     double g, int parent, int k, double part_m) {
  node *gn = &nodes[*nn];
  memcpy(gn->R, R0, sizeof gn->R);
  memcpy(gn->p, p0, sizeof gn->p);
  gn->g = g, gn->parent = parent, gn->prim = k, gn->part_m = part_m;
  gn->goal = 1, gn->closed = 0;
  if (!heap_push(hp, g, (int)*nn)) return 0;
  ++*nn;
  return 1;
}

/* the cost of primitive k after primitive from (-1: none), m */
static double switch_cost(const bw_plan_def *d, int from, int k, int at_start) {
  if (from < 0 || from == k) return 0.0;
  return at_start ? d->switch_cost_m + d->keep_cost_m : d->switch_cost_m;
}

static bw_status search(const bw_plan_def *d, const prim *pr, int npr, double vmax, int obstacles,
                        bw_plan_result *out, node **nodes_out, int *goal_out, char *err,
                        size_t errlen) {
  bw_plan_def dd = *d;
  if (!obstacles) dd.nobstacle = 0;
  const int sub = sub_steps(d);
  const double h = d->step_m / sub;
  size_t ncap = 4096, nn = 0;
  node *nodes = malloc(sizeof *nodes * ncap);
  size_t tcap = 1 << 16;
  slot *tab = calloc(tcap, sizeof *tab);
  heap hp = {NULL, 0, 0};
  bw_status st = BW_OK;
  *goal_out = -1;
  /* each primitive's motion over one sub-step h, once */
  struct {
    double R[9], p[3];
  } *step = malloc(sizeof *step * (size_t)npr);
  if (step && !d->row)
    for (int k = 0; k < npr; ++k) bw_se3_exp(pr[k].v, pr[k].w, h, step[k].R, step[k].p);
  if (!nodes || !tab || !step) {
    st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
    goto done;
  }
  /* the start */
  bw_needle_quat_to_mat(d->quat0, nodes[0].R);
  memcpy(nodes[0].p, d->pos0_m, sizeof nodes[0].p);
  nodes[0].g = 0, nodes[0].parent = -1, nodes[0].prim = -1, nodes[0].part_m = 0;
  nodes[0].goal = 0, nodes[0].closed = 0;
  nn = 1;
  {
    double q[3];
    nose_of(d, nodes[0].R, nodes[0].p, q);
    if (dist3(q, d->target_m) <= d->tol_m) {
      nodes[0].goal = 1;
      *goal_out = 0;
      goto done;
    }
    if (!heap_push(&hp, dist3(q, d->target_m) / vmax, 0)) {
      st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
      goto done;
    }
  }
  /* the primitive the robot executes at the start (a replan), if on the lattice */
  int start_prim = -1;
  if (d->has_current)
    for (int k = 0; k < npr && start_prim < 0; ++k) {
      double dpsi = remainder(pr[k].psi - d->current_psi_rad, 2.0 * BW_PI);
      if (pr[k].duty == d->current_duty && (pr[k].duty >= 1.0 || fabs(dpsi) < 1e-9)) start_prim = k;
    }
  long expanded = 0;
  while (hp.n > 0) {
    heap_item it = heap_pop(&hp);
    node *cur = &nodes[it.node];
    if (cur->goal) {
      *goal_out = it.node;
      break;
    }
    if (cur->closed) continue;
    cur->closed = 1;
    if (++expanded > d->max_nodes) break;
    const double R0[9] = {cur->R[0], cur->R[1], cur->R[2], cur->R[3], cur->R[4],
                          cur->R[5], cur->R[6], cur->R[7], cur->R[8]};
    const double p0[3] = {cur->p[0], cur->p[1], cur->p[2]}, g0 = cur->g;
    const int self = it.node;
    /* near the target (and from the start), shoot: each primitive held on
     * to its closest approach within shot_m, a goal when within tol_m */
    double q0[3];
    nose_of(d, R0, p0, q0);
    const double e0 = dist3(q0, d->target_m);
    const double horizon = fmin(self == 0 ? d->max_length_m : d->shot_m, d->max_length_m - g0);
    if ((self == 0 || e0 <= d->shot_m) && horizon > 0) {
      const int ns = (int)ceil(horizon / h - 1e-9);
      for (int k = 0; k < npr; ++k) {
        const double sw = switch_cost(d, self == 0 ? start_prim : cur->prim, k, self == 0);
        const double *dR = step[k].R, *dp = step[k].p;
        double R[9], p[3], best = INFINITY, best_s = 0, pR[9], pp[3];
        memcpy(R, R0, sizeof R);
        memcpy(p, p0, sizeof p);
        for (int j = 1; j <= ns; ++j) {
          if (d->row && (j - 1) % sub == 0) {
            /* a pose-dependent model: a new piece every step_m */
            if (!pose_piece(d, pr[k].psi, pr[k].duty, h, R, p, pR, pp, NULL)) break;
            dR = pR, dp = pp;
          }
          compose(R, p, dR, dp);
          if (!is_clear(&dd, R, p)) break;
          double q[3];
          nose_of(d, R, p, q);
          double e = dist3(q, d->target_m);
          if (e < best) best = e, best_s = j * h;
          else if (e > best + 2.0 * d->step_m) break; /* going away */
        }
        ++out->primitives;
        if (!(best <= d->tol_m)) continue;
        if (!grow_nodes(&nodes, &ncap, nn + 2) ||
            !push_goal(nodes, &nn, &hp, R0, p0, g0 + best_s + sw, self, k, best_s)) {
          st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
          goto done;
        }
        cur = &nodes[self];
      }
    }
    if (g0 + d->step_m > d->max_length_m + 1e-12) continue;
    for (int k = 0; k < npr; ++k) {
      ++out->primitives;
      /* a change of roll or duty costs switch_cost_m: of equal lengths, the
       * plan with fewer changes */
      const double sw = switch_cost(d, self == 0 ? start_prim : cur->prim, k, self == 0);
      const double *dR = step[k].R, *dp = step[k].p;
      double R[9], p[3], best = INFINITY, best_s = 0, pR[9], pp[3];
      memcpy(R, R0, sizeof R);
      memcpy(p, p0, sizeof p);
      if (d->row) {
        if (!pose_piece(d, pr[k].psi, pr[k].duty, h, R, p, pR, pp, NULL)) continue;
        dR = pR, dp = pp;
      }
      int ok = 1;
      for (int j = 1; j <= sub; ++j) {
        compose(R, p, dR, dp);
        if (!is_clear(&dd, R, p)) {
          ok = 0;
          break;
        }
        double q[3];
        nose_of(d, R, p, q);
        double e = dist3(q, d->target_m);
        if (e < best) best = e, best_s = j * h;
      }
      if (!ok) continue;
      if (!grow_nodes(&nodes, &ncap, nn + 2)) {
        st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
        goto done;
      }
      cur = &nodes[self];
      /* a goal: the nose's closest approach along this primitive */
      if (best <= d->tol_m &&
          !push_goal(nodes, &nn, &hp, R0, p0, g0 + best_s + sw, self, k, best_s)) {
        st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
        goto done;
      }
      /* the successor, merged by cell: kept when new or shorter */
      long long key = cell_key(d, R, p);
      size_t at = (size_t)((unsigned long long)key * 11400714819323198485ULL >> 40) & (tcap - 1);
      while (tab[at].node && tab[at].key != key) at = (at + 1) & (tcap - 1);
      double g = g0 + d->step_m + sw;
      if (tab[at].node && nodes[tab[at].node].g <= g + 1e-12) continue;
      node *sn = &nodes[nn];
      memcpy(sn->R, R, sizeof sn->R);
      memcpy(sn->p, p, sizeof sn->p);
      sn->g = g, sn->parent = self, sn->prim = k, sn->part_m = d->step_m;
      sn->goal = 0, sn->closed = 0;
      tab[at].key = key;
      tab[at].node = (int)nn;
      double q[3];
      nose_of(d, R, p, q);
      if (!heap_push(&hp, g + dist3(q, d->target_m) / vmax, (int)nn)) {
        st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
        goto done;
      }
      ++nn;
      if (nn > tcap / 2) {
        /* rehash into a table twice the size */
        size_t ncap2 = tcap * 2;
        slot *t2 = calloc(ncap2, sizeof *t2);
        if (!t2) {
          st = bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
          goto done;
        }
        for (size_t i = 0; i < tcap; ++i)
          if (tab[i].node) {
            size_t b = (size_t)((unsigned long long)tab[i].key * 11400714819323198485ULL >> 40) & (ncap2 - 1);
            while (t2[b].node) b = (b + 1) & (ncap2 - 1);
            t2[b] = tab[i];
          }
        free(tab);
        tab = t2;
        tcap = ncap2;
      }
    }
  }
  out->nodes += expanded;
done:
  free(step);
  free(tab);
  free(hp.a);
  if (st != BW_OK) {
    free(nodes);
    nodes = NULL;
  }
  *nodes_out = nodes;
  return st;
}


/* the pose-dependent model walked along the plan r from the start in the
 * search's sub-steps, as the search walked it; at most cap poses every
 * `every` sub-steps and at each arc's end into pos, rot, s_m (cap 0: none);
 * the end pose into R, p and the time it takes into *time_s (may be NULL) */
static int pose_walk(const bw_plan_def *d, const bw_plan_result *r, int every, int cap,
                     double *pos, double *rot, double *s_m, double R[9], double p[3],
                     double *time_s) {
  const int sub = sub_steps(d);
  const double h = d->step_m / sub;
  bw_needle_quat_to_mat(d->quat0, R);
  memcpy(p, d->pos0_m, sizeof(double) * 3);
  double s = 0.0;
  int n = 0, cnt = 0;
  if (time_s) *time_s = 0.0;
  double dR[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, dp[3] = {h, 0, 0}, sp = 1.0;
  for (int a = 0; a < r->narc; ++a) {
    const int m = (int)floor(r->arc[a].length_m / h + 0.5);
    for (int j = 0; j < m; ++j) {
      /* the pieces of step_m from the arc's start, as the search's (a plan
       * passes no piece the model refuses) */
      if (j % sub == 0) pose_piece(d, r->arc[a].psi_rad, r->arc[a].duty, h, R, p, dR, dp, &sp);
      compose(R, p, dR, dp);
      if (time_s) *time_s += h / (d->speed_m_s * fmax(sp, 1e-9));
      s += h;
      if ((++cnt % every == 0 || j == m - 1) && n < cap) {
        memcpy(&pos[3 * n], p, sizeof(double) * 3);
        memcpy(&rot[9 * n], R, sizeof(double) * 9);
        if (s_m) s_m[n] = s;
        ++n;
      }
    }
  }
  return n;
}

bw_status bw_plan_solve(const bw_plan_def *d, bw_plan_result *out, char *err, size_t errlen) {
  double t0 = bw_wall_time();
  memset(out, 0, sizeof *out);
  if (!d->table || d->ntable < 1 || !(d->step_m > 0) || d->npsi < 1 || d->nduty < 1 ||
      !(d->cell_m > 0) || !(d->cell_rad > 0) || !(d->tol_m > 0) || !(d->max_length_m > 0) ||
      d->max_nodes < 1 || !(d->table_scale >= 0) || !(d->speed_m_s > 0) ||
      !(d->switch_cost_m >= 0) || !(d->keep_cost_m >= 0) || !isfinite(d->keep_cost_m) ||
      !(d->max_pitch_rad >= 0 && d->max_pitch_rad < 0.5 * BW_PI) || !(d->min_speed >= 0))
    return bw_errorf(BW_EINPUT, err, errlen,
                     "plan: needs a turn table, step_m, npsi, nduty, cell sizes, tol_m, "
                     "max_length_m, max_nodes and speed_m_s > 0, switch and keep costs, "
                     "min_speed and max_pitch_rad (below pi / 2) >= 0");
  for (int i = 0; i < 3; ++i)
    if (!isfinite(d->target_m[i]))
      return bw_errorf(BW_EINPUT, err, errlen, "plan: the target must be finite");
  double R0[9];
  bw_needle_quat_to_mat(d->quat0, R0);
  bw_plan_def dp = *d;
  if (d->max_pitch_rad > 0) {
    /* a start pitched beyond the limit may keep its pitch, not exceed it */
    const double el0 = asin(fmin(1.0, fabs(R0[6])));
    if (el0 >= d->max_pitch_rad) dp.max_pitch_rad = fmin(el0 + 1e-9, 0.5 * BW_PI);
    d = &dp;
  }
  const char *which;
  if (bw_plan_clearance(d, R0, d->pos0_m, &which) <= 0)
    return bw_errorf(BW_EINPUT, err, errlen, "plan: the start is not clear of %s (margin %g m)",
                     which, d->margin_m);
  if (d->surface && d->target_m[2] > d->surface_z_m)
    return bw_errorf(BW_EINPUT, err, errlen, "plan: the target (%g, %g, %g) m is above the free surface (z = %g m)",
                     d->target_m[0], d->target_m[1], d->target_m[2], d->surface_z_m);
  for (int k = 0; k < d->nobstacle; ++k)
    if (obstacle_dist(&d->obstacle[k], d->target_m) < 0)
      return bw_errorf(BW_EINPUT, err, errlen, "plan: the target is inside obstacle %s",
                       d->obstacle[k].name ? d->obstacle[k].name : "?");
  /* the primitives, and the fastest the nose moves per metre slid */
  int npr = 0;
  prim *pr = malloc(sizeof *pr * (size_t)(d->npsi * d->nduty));
  if (!pr) return bw_errorf(BW_ENOMEM, err, errlen, "plan: out of memory");
  double vmax = 1.0, kmin_up = INFINITY;
  /* the mean row once: every duty-cycled primitive mixes it in */
  const bw_needle_twist zero = {0, 0, {0, 0}, {0, 0}};
  bw_needle_twist mean = zero;
  if (d->nduty > 1) mean_row(d, &mean);
  for (int j = 0; j < d->nduty; ++j) {
    double duty = d->nduty > 1 ? (double)j / (d->nduty - 1) : 0.0;
    for (int i = 0; i < d->npsi; ++i) {
      if (duty >= 1.0 && i > 0) break; /* spinning all the time: one primitive */
      prim *q = &pr[npr++];
      q->psi = 2.0 * BW_PI * i / d->npsi;
      q->duty = duty;
      twist_with_mean(d, duty > 0 ? &mean : &zero, q->psi, duty, q->v, q->w, &q->speed);
      /* nose velocity per metre slid: v + w x (x e1) = (1, v1 + x w2, v2 - x w1) */
      double a = q->v[1] + d->point_x_m * q->w[2], b = q->v[2] - d->point_x_m * q->w[1];
      double vn = sqrt(1.0 + a * a + b * b);
      if (vn > vmax) vmax = vn;
      /* the nose's climb per metre slid in the body frame (level start: world up) */
      if (-q->w[1] < kmin_up) kmin_up = -q->w[1];
    }
  }
  /* the reachable set: if every turn vector turns the axis up (w_y < 0: the
   * axis turns toward -w_y z) and nothing sideslips down, from a start that
   * does not point down, the nose never goes below its start height */
  double nose0[3];
  nose_of(d, R0, d->pos0_m, nose0);
  double slip_down = 0.0;
  for (int k = 0; k < npr; ++k) slip_down = fmin(slip_down, pr[k].v[2]);
  const double elev0 = asin(fmax(-1.0, fmin(1.0, R0[6])));
  if (kmin_up >= 0.0 && slip_down >= -1e-9 && elev0 >= -1e-9 && fabs(R0[7]) < 1e-9 &&
      d->target_m[2] < nose0[2] - d->tol_m) {
    out->outcome = BW_PLAN_OUTSIDE_SET;
    snprintf(out->why, sizeof out->why,
             "outside the reachable set: with this medium and weight mode no roll of the bevel "
             "turns the nose down (the largest dive rate over the rolls is %.3g 1/m; the turn "
             "table at the start pose%s), so the nose cannot get below its start height z = %.4g m; "
             "the target is %.4g m below it",
             -kmin_up + 0.0, d->row ? ", which the pose model is not searched beyond" : "",
             nose0[2], nose0[2] - d->target_m[2]);
    out->wall_s = bw_wall_time() - t0;
    free(pr);
    return BW_OK;
  }
  node *nodes = NULL;
  int goal = -1;
  bw_status st = search(d, pr, npr, vmax, 1, out, &nodes, &goal, err, errlen);
  if (st == BW_OK && goal < 0 && d->nobstacle > 0) {
    /* blocked, or not reachable at all? the same search without obstacles */
    node *n2 = NULL;
    int g2 = -1;
    bw_plan_result tmp;
    memset(&tmp, 0, sizeof tmp);
    st = search(d, pr, npr, vmax, 0, &tmp, &n2, &g2, err, errlen);
    free(n2);
    out->nodes += tmp.nodes;
    out->primitives += tmp.primitives;
    if (st == BW_OK && g2 >= 0) {
      out->outcome = BW_PLAN_BLOCKED;
      snprintf(out->why, sizeof out->why,
               "blocked: the target is reachable without the obstacles but no path within %g m "
               "keeps %g m from them (and the surface and container)",
               d->max_length_m, d->margin_m);
    }
  }
  if (st == BW_OK && goal < 0 && out->outcome != BW_PLAN_BLOCKED) {
    out->outcome = BW_PLAN_NOT_FOUND;
    snprintf(out->why, sizeof out->why,
             "not reached: no path of the model's arcs within %g m slid (%ld expansions) brings the "
             "nose within %g m of the target inside the limits",
             d->max_length_m, out->nodes, d->tol_m);
  }
  if (st == BW_OK && goal >= 0) {
    /* the chain back to the start, merged into arcs */
    int chain[4096], nc = 0, fits = 1;
    for (int i = goal; i > 0; i = nodes[i].parent) {
      if (nc == 4096) {
        fits = 0;
        break;
      }
      chain[nc++] = i;
    }
    out->outcome = BW_PLAN_REACHED;
    for (int c = nc - 1; c >= 0 && fits; --c) {
      const node *n = &nodes[chain[c]];
      const prim *q = &pr[n->prim];
      bw_plan_arc *a = out->narc > 0 ? &out->arc[out->narc - 1] : NULL;
      if (a && a->psi_rad == q->psi && a->duty == q->duty) {
        a->length_m += n->part_m;
      } else if (out->narc < BW_PLAN_MAX_ARCS) {
        a = &out->arc[out->narc++];
        a->psi_rad = q->psi, a->duty = q->duty, a->length_m = n->part_m;
      } else {
        fits = 0;
      }
      out->length_m += n->part_m;
      out->duration_s += n->part_m / (d->speed_m_s * fmax(q->speed, 1e-9));
    }
    if (!fits) {
      /* a plan the result cannot hold is not given in part */
      out->outcome = BW_PLAN_NOT_FOUND;
      out->narc = 0;
      out->length_m = out->duration_s = 0.0;
      snprintf(out->why, sizeof out->why,
               "not reached: the plan found needs more than %d arcs (or 4096 primitives)",
               BW_PLAN_MAX_ARCS);
      free(nodes);
      free(pr);
      out->wall_s = bw_wall_time() - t0;
      return st;
    }
    /* where the nose ends */
    const node *gn = &nodes[goal];
    double R[9], p[3];
    memcpy(R, gn->R, sizeof R);
    memcpy(p, gn->p, sizeof p);
    if (d->row) {
      /* the model's own times along the path, and its end (the search's) */
      pose_walk(d, out, 1, 0, NULL, NULL, NULL, R, p, &out->duration_s);
    } else if (gn->prim >= 0) {
      double dR[9], dp[3];
      bw_se3_exp(pr[gn->prim].v, pr[gn->prim].w, gn->part_m, dR, dp);
      for (int i = 0; i < 3; ++i) p[i] += R[3 * i] * dp[0] + R[3 * i + 1] * dp[1] + R[3 * i + 2] * dp[2];
      bw_mat3_mul(R, dR, R);
    }
    nose_of(d, R, p, out->end_nose_m);
    out->miss_m = dist3(out->end_nose_m, d->target_m);
    snprintf(out->why, sizeof out->why, "reached: %d arc%s, %.4g m slid, the nose within %.3g mm",
             out->narc, out->narc == 1 ? "" : "s", out->length_m, 1e3 * out->miss_m);
  }
  free(nodes);
  free(pr);
  out->wall_s = bw_wall_time() - t0;
  return st;
}

void bw_plan_sample(const bw_plan_def *d, const bw_plan_result *r, double ds_m, int cap,
                    double *pos_m, double *rot, double *s_m, int *n) {
  double R[9], p[3], s = 0.0;
  bw_needle_quat_to_mat(d->quat0, R);
  memcpy(p, d->pos0_m, sizeof p);
  int k = 0;
  if (cap < 1) {
    *n = 0;
    return;
  }
  memcpy(&pos_m[0], p, sizeof p);
  memcpy(&rot[0], R, sizeof R);
  if (s_m) s_m[0] = 0;
  k = 1;
  if (d->row) {
    const int every = (int)fmax(1.0, floor(ds_m * sub_steps(d) / d->step_m + 1e-9));
    *n = 1 + pose_walk(d, r, every, cap - 1, pos_m + 3, rot + 9, s_m ? s_m + 1 : NULL, R, p, NULL);
    return;
  }
  for (int a = 0; a < r->narc && k < cap; ++a) {
    double v[3], w[3];
    bw_plan_twist(d, r->arc[a].psi_rad, r->arc[a].duty, v, w, NULL);
    int m = (int)ceil(r->arc[a].length_m / ds_m - 1e-9);
    if (m < 1) m = 1;
    double h = r->arc[a].length_m / m, dR[9], dp[3];
    bw_se3_exp(v, w, h, dR, dp);
    for (int j = 0; j < m && k < cap; ++j) {
      for (int i = 0; i < 3; ++i) p[i] += R[3 * i] * dp[0] + R[3 * i + 1] * dp[1] + R[3 * i + 2] * dp[2];
      bw_mat3_mul(R, dR, R);
      s += h;
      memcpy(&pos_m[3 * k], p, sizeof p);
      memcpy(&rot[9 * k], R, sizeof R);
      if (s_m) s_m[k] = s;
      ++k;
    }
  }
  *n = k;
}
