/* reduced/thrust_internal.h — the compiled thrust model shared by the exact
 * integrator and the CVODE cross-check (parameters only, no logic). */
#ifndef BW_THRUST_INTERNAL_H
#define BW_THRUST_INTERNAL_H

#include "thrust.h"

/* immutable parameters of one run, in whatever consistent units the caller
 * chose (SI, or the dimensionless groups with m1 = k1 = F_max = 1) */
typedef struct {
  double m1, m2;       /* shell, inner mass */
  double k1, k2;       /* spring, impact spring */
  double as;           /* solenoid coefficient alpha_s */
  double sg;           /* eq. (7): F = F_max + sg alpha_s x; -1 as printed, +1 softening */
  double fmax;         /* F_max */
  double fi;           /* inner friction force mu1 m2 g */
  double ffwd, fback;  /* medium bounds (shifted by an axial field: f_fwd - M a, f_back + M a) */
  double fpre;         /* constant internal force on x (shell +, inner -): an axial
                          field's share on the inner mass, -m2 a */
  double xc;           /* stop gap */
  int front;           /* stop on the front side */
  int saturate;
  bw_thrust_table table; /* Table I reading */
  double period;       /* square-wave period */
  double ton;          /* on-time per period (duty * period) */
  double xdiv;         /* divergence bound on |x| */
} bw_thrust_model;

/* where the saturated law of eq. (7) leaves its linear part: F = F_max at
 * x = 0, F = 0 at x = -sg F_max / alpha_s */
static inline double bw_thrust_zero_force_x(const bw_thrust_model *m) {
  return -m->sg * m->fmax / m->as;
}

/* Table I as printed: more consecutive printed arrests that do not hold than
 * this (each keeps a fraction of the velocity, with no other event in between)
 * are taken as their accumulation, where the table gives no next state */
#define BW_THRUST_PRINTED_LOCKS 8

/* validated def -> model (SI) */
bw_status bw_thrust_model_from_def(const bw_thrust_def *d, bw_thrust_model *m, char *err,
                                   size_t errlen);
/* run options check shared by both integrators */
bw_status bw_thrust_check_opts(const bw_thrust_run_opts *o, char *err, size_t errlen);

/* the two integrators on a compiled model */
bw_status bw_thrust_run_model(const bw_thrust_model *m, const bw_thrust_run_opts *o,
                              bw_thrust_summary *out, char *err, size_t errlen);
bw_status bw_thrust_run_model_cvode(const bw_thrust_model *m, const bw_thrust_run_opts *o,
                                    bw_thrust_summary *out, char *err, size_t errlen);

#endif
