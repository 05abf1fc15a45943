/* core/spatial.h — spatial math shared by every module: rotation matrices,
 * unit quaternions, roll-pitch-yaw and the SE(3) exponential.
 *
 * Conventions (burrow's one set, everywhere):
 * - a rotation matrix R is 3 x 3, row-major (R[3 * row + col]), and maps
 *   body coordinates to world coordinates: x_world = R x_body;
 * - a quaternion is (w, x, y, z), w the scalar part; q and -q are the same
 *   rotation, functions returning one give w >= 0;
 * - roll-pitch-yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll). The body's axis
 *   R e_x = (cos p cos y, cos p sin y, -sin p), so pitch > 0 tilts the nose
 *   down; pitch is in [-pi/2, pi/2], roll and yaw in (-pi, pi]. */
#ifndef BW_SPATIAL_H
#define BW_SPATIAL_H

#include "core.h" /* BW_API */

#ifdef __cplusplus
extern "C" {
#endif

/* R of a unit quaternion q (w, x, y, z); q is used as given (normalise it
 * first with bw_quat_normalize when it may not be unit) */
BW_API void bw_quat_to_mat(const double q[4], double R[9]);

/* the unit quaternion (w >= 0) of a rotation matrix (Shepperd's method:
 * the branch on the largest of w, x, y, z keeps it accurate at every angle) */
BW_API void bw_mat_to_quat(const double R[9], double q[4]);

/* out = q / |q|; returns |q|. A zero or non-finite norm leaves out
 * untouched (the caller reports "not a rotation"). out may be q. */
BW_API double bw_quat_normalize(const double q[4], double out[4]);

/* R = Rz(yaw) Ry(pitch) Rx(roll), angles in rad */
BW_API void bw_rpy_to_mat(double roll_rad, double pitch_rad, double yaw_rad, double R[9]);

/* the same rotation as a unit quaternion (w, x, y, z), from the half angles */
BW_API void bw_rpy_to_quat(double roll_rad, double pitch_rad, double yaw_rad, double q[4]);

/* roll, pitch, yaw (rad) of R = Rz(yaw) Ry(pitch) Rx(roll): rpy[0] roll,
 * rpy[1] pitch, rpy[2] yaw. At pitch = +-pi/2 (gimbal lock) roll and yaw are
 * not separable; the split returned then is the atan2 of what is left. */
BW_API void bw_mat_to_rpy(const double R[9], double rpy_rad[3]);

/* the SE(3) exponential of a constant body twist held for dt: the body moves
 * with linear velocity v (m/s) and angular velocity w (rad/s), both in its own
 * frame; R, p are the displacement (the new body frame in the old one):
 * R = exp(dt [w]x), p = V(dt w) dt v (V the left Jacobian of SO(3)). Series
 * near zero rotation (|w| dt < 1e-3), so it is accurate at any angle. */
BW_API void bw_se3_exp(const double v[3], const double w[3], double dt, double R[9], double p[3]);

/* C = A B (3 x 3, row-major); C may be A or B */
BW_API void bw_mat3_mul(const double A[9], const double B[9], double C[9]);

#ifdef __cplusplus
}
#endif
#endif
