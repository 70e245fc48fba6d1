/* Quaternions and rotations (docs/planner.md "Conventions").
 *
 * Quaternions are [w, x, y, z]; R(q) maps base-frame vectors to the inertial frame.
 * Matrices are 3x3 column-major (element (i, j) at [i + 3 * j]). Z-Y-X Euler angles
 * [alpha, beta, gamma] (rad): R = Rz(alpha) Ry(beta) Rx(gamma).
 *
 * Every function validates its inputs (NULL, NaN/Inf, and the documented ranges) and writes
 * its outputs only on SYMGEN_OK; outputs may alias inputs. */
#ifndef SYMGEN_QUAT_H
#define SYMGEN_QUAT_H

#include "symgen_config.h"
#include "symgen_status.h"

/* Below this |e| = |vee((D - D^T) / 2)| the axis-angle of D is a null or a half turn
 * (docs/planner.md: 1e-8). In float, e of a rounded half turn is ~1e-7 of noise and
 * e / |e| is meaningless well above 1e-8, so the float build uses 1e-4. */
#ifndef SYMGEN_AXIS_EPS
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_AXIS_EPS 1e-4
#else
#define SYMGEN_AXIS_EPS 1e-8
#endif
#endif
/* Below this |v| the exponential increment uses the first-order form [1, v / 2]. */
#define SYMGEN_EXP_SMALL 1e-8

/* out = p * q (Hamilton product). */
symgen_status_t symgen_quat_mul(const symgen_real p[4], const symgen_real q[4], symgen_real out[4]);

/* out = q / |q| (component-wise division by the norm). SYMGEN_ERR_RANGE if |q| is 0. */
symgen_status_t symgen_quat_normalize(const symgen_real q[4], symgen_real out[4]);

/* The increment exp(v / 2) of a rotation vector v = w dt (docs/planner.md step 9):
 * [cos(|v|/2), sin(|v|/2) v/|v|] for |v| >= SYMGEN_EXP_SMALL, [1, v/2] (not normalised)
 * below. */
symgen_status_t symgen_quat_exp_increment(const symgen_real v[3], symgen_real dq[4]);

/* dq = 1/2 [0; w] * q: the time derivative of q under the inertial-frame angular
 * velocity w (q need not be unit). */
symgen_status_t symgen_quat_derivative(const symgen_real w[3], const symgen_real q[4], symgen_real dq[4]);

/* R = R(q / |q|). SYMGEN_ERR_RANGE unless | |q| - 1 | <= 1e-6. */
symgen_status_t symgen_quat_to_matrix(const symgen_real q[4], symgen_real R[9]);

/* R = Rot(u, angle) = I + sin(angle) K + (1 - cos(angle)) K K, K = skew(u) (Rodrigues).
 * SYMGEN_ERR_RANGE unless | |u| - 1 | <= 1e-6. */
symgen_status_t symgen_rot_axis_angle(const symgen_real u[3], symgen_real angle, symgen_real R[9]);

/* Exact axis-angle (u, phi), phi in [0, pi], of D = Rf R0^T, so Rf = Rot(u, phi) R0
 * (docs/planner.md "Path profile"): e = vee((D - D^T)/2), c = (tr D - 1)/2,
 * phi = atan2(|e|, c), u = e/|e| if |e| > 1e-8; else if c > 0: phi = 0, u = [1, 0, 0];
 * else phi = pi exactly and u = column j of (D + I)/2 divided by the square root of its
 * diagonal entry j (j the largest diagonal entry, first on ties), normalised. */
symgen_status_t symgen_axis_angle(const symgen_real R0[9], const symgen_real Rf[9],
                                  symgen_real u[3], symgen_real *phi);

/* Z-Y-X Euler angles (rad) of R: beta = atan2(-R20, hypot(R00, R10)),
 * alpha = atan2(R10, R00), gamma = atan2(R21, R22). */
symgen_status_t symgen_euler_zyx_from_matrix(const symgen_real R[9], symgen_real euler[3]);

/* SYMGEN_OK when R is a rotation: |R^T R - I| <= 1e-6 entry-wise and det R > 0;
 * SYMGEN_ERR_RANGE otherwise (SYMGEN_ERR_NONFINITE / SYMGEN_ERR_NULL as usual). */
symgen_status_t symgen_rotation_check(const symgen_real R[9]);

#endif /* SYMGEN_QUAT_H */
