/* reduced/fit.h — fits used to summarise paths: circles through 3D points */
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
} bw_circle_fit;

/* Fit a circle to n >= 3 points p (n x 3, m): best-fit plane by principal
 * axes, then an algebraic (Kasa) circle in that plane refined by Gauss-Newton
 * on the geometric distance. Collinear points give radius = inf. */
bw_status bw_fit_circle(const double *p, int n, bw_circle_fit *out, char *err, size_t errlen);

/* eigen-decomposition of a symmetric 3x3 matrix (row-major) by Jacobi
 * rotations: eigenvalues ascending in w, eigenvectors as columns of V */
void bw_sym3_eigen(const double A[9], double w[3], double V[9]);

#ifdef __cplusplus
}
#endif
#endif
