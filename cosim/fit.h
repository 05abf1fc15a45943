/* cosim/fit.h — fits used to summarise paths: circles through 3D points (GSL) */
#ifndef BW_FIT_H
#define BW_FIT_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double radius_m;     /* fitted radius, m (inf for a straight line) */
  double center_m[3];  /* centre, m */
  double normal[3];    /* unit normal of the best-fit plane */
  double rms_m;        /* RMS distance of the points from the fitted circle, m */
  double max_m;        /* largest distance, m */
  double plane_rms_m;  /* RMS distance from the best-fit plane, m */
  double line_rms_m;   /* RMS distance, within that plane, from the best-fit line, m */
  int converged;       /* the geometric refinement met its tolerance (GSL) */
  int iterations;      /* its iterations */
} bw_circle_fit;

/* Fit a circle to n >= 3 points p (n x 3, m): best-fit plane by principal
 * axes (GSL's symmetric eigensolver), an algebraic (Kasa) circle in that
 * plane by linear least squares, refined on the geometric distance by
 * GSL's trust-region Levenberg-Marquardt (converged says whether it met its
 * tolerance; if not, the best point it reached is kept). Collinear points
 * give radius = inf. */
bw_status bw_fit_circle(const double *p, int n, bw_circle_fit *out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
