/* reduced/kinematics_internal.h — the needle model's pose helpers that the
 * stroke-resolved pipeline (reduced.c) moves its body with as well */
#ifndef BW_KINEMATICS_INTERNAL_H
#define BW_KINEMATICS_INTERNAL_H

#include "kinematics.h"

/* R's first two columns made orthonormal again, the third their cross product */
void bw_kin_orthonormalise(double *R);

/* the pose sample at t of body (R, p) with the tip at psi */
void bw_kin_fill_pose(const double R[9], const double p[3], double t, double psi,
                      bw_needle_pose *o);

/* the first end of the axis (rear, front) outside bounds b (NULL: none):
 * BW_NEEDLE_INSIDE, else the exit reason with the point in p */
bw_needle_exit bw_kin_outside(const bw_needle_bounds *b, const double R[9], const double pos[3],
                              double p[3]);

#endif
