/* cosim/steer.c — the quasi-static steering balance (steer.h) */
#include "steer.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

/* per unknown (s2, s3, k2, k3): bounds, largest Newton steps and difference
 * steps; sideslip is dimensionless, turn rates in rad/m */
static const double R_MAX[4] = {0.5, 0.5, 50.0, 50.0}; /* 50 1/m: a 2 cm radius */
static const double STEP_MAX[4] = {0.02, 0.02, 0.5, 0.5};
/* the cold search's difference steps (its starts sit 1e-3 and 0.1 1/m beside
 * the corner at r = 0, which longer steps would reach across), and the warm
 * solves', over which the law's jumps (a facet switching to leading, an
 * estimated few mN each) spoil the difference quotients less (docs/cosim.md,
 * The solve) */
static const double H_COLD[4] = {1e-3, 1e-3, 1e-2, 1e-2};
static const double H_WARM[4] = {3e-3, 3e-3, 3e-2, 3e-2};
#define BACKTRACK 3
static const double COLD_START[4] = {1e-3, 1e-3, 0.1, 0.1};
/* the one-sided limits at the corner: far above the leading test's rounding
 * bound (about 1e-7 for float meshes), far below any steering sideslip */
#define CORNER_EPS 1e-6
static const double COLD_SIGN[4][4] = {{1, 1, 1, 1}, {-1, -1, -1, -1}, {1, -1, 1, -1}, {-1, 1, -1, 1}};

static bw_status newton(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                        bw_steer_state *s, int iters, int warm, char *err, size_t errlen);

/* unknown j of the solve -> index into r (planar: s2, k3) */
static int slot(const bw_steer_problem *p, int j) { return p->n == 2 ? (j == 0 ? 0 : 3) : j; }

/* the residual, and the medium's force along e1 there (N) */
static bw_status residual(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                          const double r[BW_STEER_MAXN], double G[BW_STEER_MAXN], double *axial,
                          char *err, size_t errlen) {
  double v[3], w[3], F[3], M[3];
  const double *e1 = p->e[0], *e2 = p->e[1], *e3 = p->e[2];
  int planar = p->n == 2;
  double s3 = planar ? 0.0 : r[1], k2 = planar ? 0.0 : r[2];
  for (int i = 0; i < 3; ++i) {
    v[i] = p->sg * e1[i] + r[0] * e2[i] + s3 * e3[i];
    w[i] = k2 * e2[i] + r[3] * e3[i];
  }
  bw_status st = probe(user, v, w, F, M, err, errlen);
  if (st != BW_OK) return st;
  if (axial) *axial = F[0] * e1[0] + F[1] * e1[1] + F[2] * e1[2];
  for (int i = 0; i < 3; ++i) {
    F[i] += p->ext_f_n[i];
    M[i] += p->ext_m_nm[i];
  }
  double L = p->length_m;
  double f2 = F[0] * e2[0] + F[1] * e2[1] + F[2] * e2[2];
  double f3 = F[0] * e3[0] + F[1] * e3[1] + F[2] * e3[2];
  double m2 = (M[0] * e2[0] + M[1] * e2[1] + M[2] * e2[2]) / L;
  double m3 = (M[0] * e3[0] + M[1] * e3[1] + M[2] * e3[2]) / L;
  if (planar) {
    G[0] = f2;
    G[1] = m3;
  } else {
    G[0] = f2;
    G[1] = f3;
    G[2] = m2;
    G[3] = m3;
  }
  return BW_OK;
}

bw_status bw_steer_residual(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                            const double r[BW_STEER_MAXN], double G[BW_STEER_MAXN], char *err,
                            size_t errlen) {
  return residual(p, probe, user, r, G, NULL, err, errlen);
}

static double merit(int n, const double *G) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m += G[i] * G[i];
  return m;
}

/* solve J dr = G (n x n); 0 if J is singular */
static int lu_solve(int n, const double *J, const double *G, double *dr) {
  double a[16], b[4], x[4];
  size_t perm_data[4];
  memcpy(a, J, sizeof(double) * (size_t)(n * n));
  memcpy(b, G, sizeof(double) * (size_t)n);
  gsl_matrix_view A = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
  gsl_vector_view B = gsl_vector_view_array(b, (size_t)n);
  gsl_vector_view X = gsl_vector_view_array(x, (size_t)n);
  gsl_permutation P = {(size_t)n, perm_data};
  int sgn;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int bad = gsl_linalg_LU_decomp(&A.matrix, &P, &sgn) != 0;
  if (!bad) {
    double det = gsl_linalg_LU_det(&A.matrix, sgn);
    bad = !(fabs(det) > 1e-300) || gsl_linalg_LU_solve(&A.matrix, &P, &B.vector, &X.vector) != 0;
  }
  gsl_set_error_handler(old);
  if (bad) return 0;
  for (int i = 0; i < n; ++i)
    if (!isfinite(x[i])) return 0;
  memcpy(dr, x, sizeof(double) * (size_t)n);
  return 1;
}

/* one damped Gauss-Newton (Levenberg-Marquardt) step direction:
 * (JᵀJ + lam diag(JᵀJ)) dr = JᵀG; 0 if singular */
static int lm_direction(int n, const double *J, const double *G, double lam, double *dr) {
  double A[16], b[4];
  for (int i = 0; i < n; ++i) {
    b[i] = 0.0;
    for (int k = 0; k < n; ++k) b[i] += J[n * k + i] * G[k];
    for (int j = 0; j < n; ++j) {
      double a = 0.0;
      for (int k = 0; k < n; ++k) a += J[n * k + i] * J[n * k + j];
      A[n * i + j] = a;
    }
  }
  for (int i = 0; i < n; ++i) A[n * i + i] *= 1.0 + lam;
  return lu_solve(n, A, b, dr);
}

static bw_status jacobian(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                          bw_steer_state *s, const double *G, const double *H, char *err,
                          size_t errlen) {
  const int n = p->n;
  for (int j = 0; j < n; ++j) {
    double rp[4] = {s->r[0], s->r[1], s->r[2], s->r[3]}, Gp[4];
    int q = slot(p, j);
    rp[q] += H[q];
    bw_status st = bw_steer_residual(p, probe, user, rp, Gp, err, errlen);
    if (st != BW_OK) return st;
    s->evals++;
    for (int i = 0; i < n; ++i) s->J[n * i + j] = (Gp[i] - G[i]) / H[q];
  }
  s->age = 0;
  return BW_OK;
}

/* Broyden's rank-one update of s->J after the step from r0 (residual G0) to
 * s->r (G): the least change, in the unknowns scaled by their difference
 * steps, that makes J map the step onto the residual's change, so that the
 * Jacobian kept between difference Jacobians follows the problem */
static void broyden(const bw_steer_problem *p, bw_steer_state *s, const double r0[4],
                    const double G0[4], const double G[4]) {
  const int n = p->n;
  double dx[4], w[4], den = 0.0;
  for (int j = 0; j < n; ++j) {
    int q = slot(p, j);
    dx[j] = s->r[q] - r0[q];
    w[j] = dx[j] / (H_WARM[q] * H_WARM[q]);
    den += dx[j] * w[j];
  }
  if (!(den > 0)) return;
  for (int i = 0; i < n; ++i) {
    double y = G[i] - G0[i];
    for (int j = 0; j < n; ++j) y -= s->J[n * i + j] * dx[j];
    for (int j = 0; j < n; ++j) s->J[n * i + j] += y * w[j] / den;
  }
}

/* the cold search: iters Newton steps from each start beside the corner,
 * the best kept; a start that converges (below tol_n2, when set) ends it */
static bw_status cold(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                      bw_steer_state *s, int iters, char *err, size_t errlen) {
  bw_steer_state best;
  best.merit = INFINITY;
  for (int q = 0; q < 8; ++q) {
    bw_steer_state t = *s;
    double scale = q < 4 ? 1.0 : 10.0;
    for (int j = 0; j < 4; ++j) t.r[j] = scale * COLD_SIGN[q % 4][j] * COLD_START[j];
    if (p->n == 2) t.r[1] = t.r[2] = 0.0;
    t.age = 0;
    bw_status st = newton(p, probe, user, &t, iters, 0, err, errlen);
    if (st != BW_OK) return st;
    s->evals = t.evals;
    if (t.merit < best.merit) best = t;
    if (p->tol_n2 > 0 && best.merit <= p->tol_n2) break; /* converged: the rest need not run */
  }
  best.evals = s->evals;
  *s = best;
  return BW_OK;
}

/* is r = 0 a solution of the generalized equation (above)? G gets G(0) */
static bw_status corner_solves(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                               bw_steer_state *s, double G[4], int *yes, char *err,
                               size_t errlen) {
  const int n = p->n;
  const double zero[4] = {0, 0, 0, 0};
  bw_status st = residual(p, probe, user, zero, G, &s->axial_n, err, errlen);
  if (st != BW_OK) return st;
  s->evals++;
  double lo[4], hi[4];
  for (int i = 0; i < n; ++i) lo[i] = hi[i] = G[i];
  for (int j = 0; j < n; ++j)
    for (int sg = -1; sg <= 1; sg += 2) {
      double r[4] = {0, 0, 0, 0}, Gj[4];
      r[slot(p, j)] = sg * CORNER_EPS;
      if ((st = bw_steer_residual(p, probe, user, r, Gj, err, errlen)) != BW_OK) return st;
      s->evals++;
      for (int i = 0; i < n; ++i) lo[i] = fmin(lo[i], Gj[i]), hi[i] = fmax(hi[i], Gj[i]);
    }
  *yes = 1;
  for (int i = 0; i < n; ++i) *yes &= lo[i] <= 0.0 && hi[i] >= 0.0;
  return BW_OK;
}

bw_status bw_steer_solve(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                         bw_steer_state *s, int iters, char *err, size_t errlen) {
  if (p->n != 2 && p->n != 4)
    return bw_errorf(BW_EINPUT, err, errlen, "steering balance: %d unknowns (2 or 4)", p->n);
  if (!(p->length_m > 0))
    return bw_errorf(BW_EINPUT, err, errlen, "steering balance: robot length %g m", p->length_m);
  const int n = p->n;
  if (n == 2) s->r[1] = s->r[2] = 0.0;
  double G[4];
  bw_status st;
  /* Pure axial motion (r = 0) is the law's corner: an infinitesimal sideslip
   * switches half the shaft to leading, and the axial force and the moments
   * jump. It is a solution of the balance as a generalized equation when 0
   * lies, in every component, between the residual's one-sided limits there
   * (the values at r = 0 and at +-CORNER_EPS along each unknown): a
   * symmetric nose goes straight. Tested on a cold start and while the
   * solution sits there; otherwise the iteration starts beside the corner
   * (a difference Jacobian across it would span the jump; every start in the
   * quadrants around it reaches the same root in tests/test_steer.c). */
  int at0 = s->r[0] == 0.0 && s->r[1] == 0.0 && s->r[2] == 0.0 && s->r[3] == 0.0;
  if (!s->solved || at0) {
    int corner = 0;
    if ((st = corner_solves(p, probe, user, s, G, &corner, err, errlen)) != BW_OK) return st;
    if (corner) {
      memset(s->r, 0, sizeof s->r);
      s->merit = merit(n, G);
      s->solved = 1;
      return BW_OK;
    }
    if (at0 || !s->solved) return cold(p, probe, user, s, iters, err, errlen);
  }
  bw_steer_state warm = *s;
  if ((st = newton(p, probe, user, &warm, iters, 1, err, errlen)) != BW_OK) return st;
  if (p->restart_n2 > 0 && warm.merit > p->restart_n2 && warm.trapped) {
    s->evals = warm.evals;
    s->restarts = ++warm.restarts;
    if ((st = cold(p, probe, user, s, 40, err, errlen)) != BW_OK) return st;
    if (s->merit <= warm.merit) return BW_OK;
    warm.evals = s->evals;
  }
  *s = warm;
  return BW_OK;
}

/* the iteration; warm: the warm solve's difference steps, Broyden updates and
 * fresh Jacobians when a kept one crawls (the cold search: none of these) */
static bw_status newton(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                        bw_steer_state *s, int iters, int warm, char *err, size_t errlen) {
  const int n = p->n;
  const double tol = p->tol_n2 > 0 ? p->tol_n2 : 1e-20;
  double G[4];
  bw_status st = residual(p, probe, user, s->r, G, &s->axial_n, err, errlen);
  if (st != BW_OK) return st;
  s->evals++;
  s->trapped = 0;
  for (int it = 0; it < iters && merit(n, G) > tol; ++it) {
    int fresh = 0;
    if (s->age % BW_STEER_JAC_EVERY == 0) {
      if ((st = jacobian(p, probe, user, s, G, warm ? H_WARM : H_COLD, err, errlen)) != BW_OK)
        return st;
      fresh = 1;
    }
    s->age++;
    double m0 = merit(n, G);
    int kept = 0;
    const double r0[4] = {s->r[0], s->r[1], s->r[2], s->r[3]}, G0[4] = {G[0], G[1], G[2], G[3]};
    /* the Newton step first, then more and more damped ones */
    for (int tr = 0; tr <= BACKTRACK && !kept; ++tr) {
      double dr[4], lam = tr == 0 ? 0.0 : pow(10.0, 2 * tr - 3);
      if (!lm_direction(n, s->J, G, lam, dr)) continue;
      double sc = 1.0;
      for (int j = 0; j < n; ++j) {
        int q = slot(p, j);
        if (fabs(dr[j]) * sc > STEP_MAX[q]) sc = STEP_MAX[q] / fabs(dr[j]);
      }
      double rn[4] = {s->r[0], s->r[1], s->r[2], s->r[3]}, Gn[4];
      for (int j = 0; j < n; ++j) {
        int q = slot(p, j);
        rn[q] = fmax(-R_MAX[q], fmin(R_MAX[q], s->r[q] - sc * dr[j]));
      }
      double an;
      if ((st = residual(p, probe, user, rn, Gn, &an, err, errlen)) != BW_OK) return st;
      s->evals++;
      if (merit(n, Gn) < m0) {
        s->axial_n = an;
        memcpy(s->r, rn, sizeof rn);
        memcpy(G, Gn, sizeof Gn);
        kept = 1;
      }
    }
    if (kept && warm) broyden(p, s, r0, G0, G);
    /* good enough (below restart_n2) and no longer improving much: the law's
     * kinks leave a floor that more steps do not lower */
    const double ok = p->restart_n2;
    if (ok > 0 && merit(n, G) < ok && (!kept || merit(n, G) > 0.5 * m0)) break;
    /* a kept Jacobian that lowers |G| by less than 10 % a step is not worth
     * keeping: a fresh one next (a stale one would crawl to the step limit) */
    if (warm && kept && !fresh && merit(n, G) > 0.81 * m0) s->age = 0;
    if (!kept) {
      /* no descent: with a stale Jacobian take a fresh one, else stop here */
      s->age = 0;
      if (fresh) {
        s->trapped = 1;
        break;
      }
    }
  }
  s->merit = merit(n, G);
  s->solved = 1;
  return BW_OK;
}

void bw_steer_turn_vector(const bw_steer_problem *p, const double r[BW_STEER_MAXN],
                          double k[3]) {
  double k2 = p->n == 2 ? 0.0 : r[2];
  for (int i = 0; i < 3; ++i) k[i] = k2 * p->e[1][i] + r[3] * p->e[2][i];
}
