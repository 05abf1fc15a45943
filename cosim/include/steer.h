/* cosim/steer.h — the quasi-static steering balance (docs/cosim.md §Steering).
 *
 * While the shell slides with axial speed u, its lateral motion per unit |u| is
 * the twist at which the medium's wrench on the whole robot (shell + tip, about
 * a reference point on the axis) plus a constant external wrench (the part of
 * gravity the weight mode puts into the balance) has no lateral part. With the
 * shell axes e1 = e (the axis), e2, e3 and sg = sgn(u), the unknowns are
 *   r = (s2, s3, k2, k3):  v(ref) = sg e + s2 e2 + s3 e3,  w = k2 e2 + k3 e3,
 * per unit axial speed (sideslip, 1; turn rates, rad/m), and the residual
 *   G = (F·e2, F·e3, M·e2 / L, M·e3 / L)      (N; moments per robot length L)
 * In the planar mode (n = 2) only (s2, k3) are free and G = (F·e2, M·e3 / L).
 * Rate independence makes r a function of the pose and the direction of
 * motion only.
 *
 * The law is only piecewise smooth in r (the leading-facet rule), so the
 * solve is a damped Newton iteration on a finite-difference Jacobian over
 * finite steps, warm-started from the last solution, a step kept only if it
 * lowers |G| (more and more damped up to a few times); a warm solve keeps the
 * Jacobian between solves and updates it by Broyden's rank-one rule after
 * every step kept. The 4x4 (2x2) linear solves are GSL's LU with partial
 * pivoting. */
#ifndef BW_COSIM_STEER_H
#define BW_COSIM_STEER_H

#include <stddef.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BW_STEER_MAXN 4

/* the medium's resistance of the whole robot to the unit twist (v of the
 * reference point, omega; world): force and moment about the reference point */
typedef bw_status (*bw_steer_probe_fn)(void *user, const double v[3], const double w[3],
                                       double force_n[3], double moment_nm[3], char *err,
                                       size_t errlen);

typedef struct {
  int n;               /* 2 (planar: s2, k3) or 4 (s2, s3, k2, k3) */
  double sg;           /* direction of axial motion, +1 or -1 */
  double e[3][3];      /* shell axes e1 = e, e2, e3, world, unit */
  double length_m;     /* the robot's length L, m: the moment scale of the merit */
  double ext_f_n[3];   /* constant force added to the medium's, world, N */
  double ext_m_nm[3];  /* its moment about the reference point, world, N m */
  double tol_n2;       /* stop once |G|^2 is below this, N^2 (0: 1e-20) */
  double restart_n2;   /* a warm solve trapped above this |G|^2 (N^2) is redone from the
                          cold starts, keeping the better; below it, a step that fails or
                          halves |G|^2 no more ends the solve (0: never) */
} bw_steer_problem;

/* the solver's memory for one direction of motion (zero it to start) */
typedef struct {
  double r[BW_STEER_MAXN];   /* (s2, s3, k2, k3): last solution */
  double J[BW_STEER_MAXN * BW_STEER_MAXN]; /* last Jacobian, row-major n x n */
  int age;                   /* Newton steps since the last Jacobian */
  int solved;                /* a first (cold) solve was done */
  double merit;              /* |G|^2 (N^2) at r after the last solve */
  int trapped;               /* the last iteration stopped: no descent on a fresh Jacobian */
  double axial_n;            /* the medium's force along e1 at r (without ext), N */
  long evals;                /* probe calls so far */
  long restarts;             /* warm solves redone from the cold starts so far */
} bw_steer_state;

/* the residual G (n entries, above) at r (4 entries; the planar mode reads
 * r[0] and r[3] only) */
BW_API bw_status bw_steer_residual(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                                   const double r[BW_STEER_MAXN], double G[BW_STEER_MAXN], char *err,
                                   size_t errlen);

/* up to iters damped Newton steps from s->r (a fresh difference Jacobian
 * every BW_STEER_JAC_EVERY steps or when a step fails to descend; in a warm
 * solve also when a step lowers |G| by less than 10 %, and a Broyden update
 * after every step kept); on return s->r
 * holds the best point found and s->merit its |G|^2. A cold start (s->solved
 * 0) first tests the corner r = 0 (steer.c), then runs iters steps from each
 * of eight starts beside it (one per quadrant pair, at two distances, until
 * one converges below tol_n2) and keeps the best; so does a warm solve that stops above restart_n2 with no
 * descent on a fresh Jacobian (a kink of the law can trap the iteration). */
#define BW_STEER_JAC_EVERY 16
BW_API bw_status bw_steer_solve(const bw_steer_problem *p, bw_steer_probe_fn probe, void *user,
                                bw_steer_state *s, int iters, char *err, size_t errlen);

/* the turn-rate vector per unit axial speed of r, world (k2 e2 + k3 e3), rad/m */
BW_API void bw_steer_turn_vector(const bw_steer_problem *p, const double r[BW_STEER_MAXN],
                                 double k[3]);

#ifdef __cplusplus
}
#endif
#endif
