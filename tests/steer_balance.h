/* tests/steer_balance.h — an independent solution of the quasi-static steering
 * balance for the tests: the robot's medium-facing surface built here from
 * the parametric geometry (shell, and tip rolled by psi), the kernel called
 * directly, and the four unknowns (sideslip along e2, e3, turn rates about
 * e2, e3 per unit axial speed) found by GSL's hybrid (Powell dogleg) root
 * finder — not the co-simulation's damped Newton (cosim/steer.c).
 * Header-only: each test program includes it once. */
#ifndef BW_TEST_STEER_BALANCE_H
#define BW_TEST_STEER_BALANCE_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#include "geometry.h"
#include "media.h"

typedef struct {
  bw_medium med;
  bw_mesh shell, tip; /* body frame of the shell (the tip's vertices rolled by psi) */
  bw_medium_work ws, wt;
  bw_pose pose;       /* the shell's pose */
  double ref[3];      /* reference point, world */
  double sg;          /* +1 forward, -1 backward */
  double length_m;    /* robot length (moment scale) */
  double ext_f[3], ext_m[3]; /* external wrench about ref (gravity per weight mode) */
  int n;              /* 4, or 2 for the planar balance (s2, k3) */
  char err[1024];
  int bad;
} sb_problem;

/* the parametric surface of one part, or of tip + fin, body frame (tip
 * vertices rolled by psi about the axis), without the plane where shell and
 * tip touch */
static int sb_part_mesh(const bw_robot_geometry_def *g, int tip, double psi, bw_mesh *out,
                        char *err, size_t errlen) {
  bw_robot_mesh rm;
  if (bw_robot_mesh_build(g, &rm, err, errlen) != BW_OK) return 0;
  double plane = bw_robot_geometry_dims(g).shell_len_m;
  int nv = 0, nt = 0;
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p)
    if ((p == BW_ROBOT_PART_SHELL) != tip) nv += rm.part[p].nvert, nt += rm.part[p].ntri;
  double *v = malloc(sizeof(double) * 3 * (size_t)nv);
  int *t = malloc(sizeof(int) * 3 * (size_t)nt);
  int ov = 0, ot = 0;
  double c = cos(psi), s = sin(psi);
  for (int p = 0; p < BW_ROBOT_PART_COUNT; ++p) {
    if ((p == BW_ROBOT_PART_SHELL) == tip) continue;
    const bw_robot_surface *sf = &rm.part[p];
    for (int k = 0; k < sf->nvert; ++k) {
      double x = sf->vert[3 * k], y = sf->vert[3 * k + 1], z = sf->vert[3 * k + 2];
      v[3 * (ov + k)] = x;
      v[3 * (ov + k) + 1] = tip ? c * y - s * z : y;
      v[3 * (ov + k) + 2] = tip ? s * y + c * z : z;
    }
    for (int k = 0; k < sf->ntri; ++k) {
      const int *q = &sf->tri[3 * k];
      /* the interface disc: all three vertices in the plane x = shell length */
      if (fabs(sf->vert[3 * q[0]] - plane) < 1e-12 && fabs(sf->vert[3 * q[1]] - plane) < 1e-12 &&
          fabs(sf->vert[3 * q[2]] - plane) < 1e-12)
        continue;
      for (int j = 0; j < 3; ++j) t[3 * ot + j] = q[j] + ov;
      ++ot;
    }
    ov += sf->nvert;
  }
  bw_robot_mesh_free(&rm);
  bw_status st = bw_mesh_from_triangles(v, nv, t, ot, out, err, errlen);
  free(v);
  free(t);
  return st == BW_OK;
}

/* the residual (F.e2, F.e3, M.e2/L, M.e3/L) at r = (s2, s3, k2, k3), shell
 * axes = the pose's columns */
static void sb_residual(sb_problem *b, const double r[4], double G[4]) {
  const double *R = b->pose.rot;
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) e[k][i] = R[3 * i + k];
  bw_twist tw;
  for (int i = 0; i < 3; ++i) {
    tw.v_m_s[i] = b->sg * e[0][i] + r[0] * e[1][i] + r[1] * e[2][i];
    tw.w_rad_s[i] = r[2] * e[1][i] + r[3] * e[2][i];
  }
  double F[3], M[3];
  bw_medium_result a, c;
  if (bw_medium_eval(&b->med, &b->shell, &b->ws, &b->pose, &tw, b->ref, NULL, 0, NULL, &a, b->err,
                     sizeof b->err) != BW_OK ||
      bw_medium_eval(&b->med, &b->tip, &b->wt, &b->pose, &tw, b->ref, NULL, 0, NULL, &c, b->err,
                     sizeof b->err) != BW_OK) {
    b->bad = 1;
    G[0] = G[1] = G[2] = G[3] = NAN;
    return;
  }
  for (int i = 0; i < 3; ++i) {
    F[i] = a.force_n[i] + c.force_n[i] + b->ext_f[i];
    M[i] = a.moment_nm[i] + c.moment_nm[i] + b->ext_m[i];
  }
  double d[4] = {0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    d[0] += F[i] * e[1][i];
    d[1] += F[i] * e[2][i];
    d[2] += M[i] * e[1][i] / b->length_m;
    d[3] += M[i] * e[2][i] / b->length_m;
  }
  memcpy(G, d, sizeof d);
}

static int sb_gsl_f(const gsl_vector *x, void *params, gsl_vector *f) {
  sb_problem *b = params;
  double r[4] = {0, 0, 0, 0}, G[4];
  if (b->n == 2) r[0] = gsl_vector_get(x, 0), r[3] = gsl_vector_get(x, 1);
  else
    for (int i = 0; i < 4; ++i) r[i] = gsl_vector_get(x, (size_t)i);
  sb_residual(b, r, G);
  if (b->n == 2) {
    gsl_vector_set(f, 0, G[0]);
    gsl_vector_set(f, 1, G[3]);
  } else
    for (int i = 0; i < 4; ++i) gsl_vector_set(f, (size_t)i, G[i]);
  return b->bad ? GSL_EBADFUNC : GSL_SUCCESS;
}

/* solve from r (in: start, out: root); returns |G| at the end (N) */
static double sb_solve(sb_problem *b, double r[4]) {
  const size_t n = (size_t)b->n;
  gsl_multiroot_function fn = {sb_gsl_f, n, b};
  gsl_vector *x = gsl_vector_alloc(n);
  if (n == 2) gsl_vector_set(x, 0, r[0]), gsl_vector_set(x, 1, r[3]);
  else
    for (size_t i = 0; i < n; ++i) gsl_vector_set(x, i, r[i]);
  gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, n);
  gsl_set_error_handler_off();
  gsl_multiroot_fsolver_set(s, &fn, x);
  for (int it = 0; it < 200; ++it) {
    if (gsl_multiroot_fsolver_iterate(s)) break;
    if (gsl_multiroot_test_residual(s->f, 1e-9) == GSL_SUCCESS) break;
  }
  if (n == 2) r[0] = gsl_vector_get(s->x, 0), r[1] = r[2] = 0, r[3] = gsl_vector_get(s->x, 1);
  else
    for (size_t i = 0; i < n; ++i) r[i] = gsl_vector_get(s->x, i);
  double res = gsl_blas_dnrm2(s->f);
  gsl_multiroot_fsolver_free(s);
  gsl_vector_free(x);
  return res;
}

#endif
