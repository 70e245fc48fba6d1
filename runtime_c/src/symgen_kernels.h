/* Internal kernels of the runtime (not part of the public API; not installed with include/).
 *
 * The public functions (symgen_linalg.h, symgen_quat.h, symgen_profile.h, symgen_dls.h)
 * validate their arguments and then call these kernels; the planner step validates its
 * inputs once at its boundary (symgen_planner_step) and calls the kernels directly on data
 * it knows to be valid. Kernels therefore check nothing: no NULL pointers, finite inputs,
 * sizes in range, unit axes, a valid factor... as stated per function. They compute exactly
 * the floating-point operations of the public functions, in the same order (the public
 * functions are these kernels plus checks), so both paths give bit-identical results.
 *
 * Storage as in the public headers: dense column-major, element (i, j) of an r x c matrix
 * at [i + r * j]; 6x6 matrices have leading dimension 6. */
#ifndef SYMGEN_KERNELS_H
#define SYMGEN_KERNELS_H

#include "symgen_config.h"
#include "symgen_dls.h"
#include "symgen_status.h"

/* ---- finiteness ---- */

/* 1 when all n >= 0 entries of x are finite. Sums the entries (a NaN or Inf entry makes the
 * sum NaN or Inf, and it stays so); only when the sum is not finite, which also happens for
 * finite entries whose sum overflows, does it test the entries one by one. Exact: the
 * result is the same as testing every entry. */
int symgen_k_finite(int n, const symgen_real *x);

/* acc + x_0 + ... + x_(n-1), summed in index order (for combined checks over several
 * arrays: test the total with SYMGEN_IS_FINITE, then fall back to symgen_k_finite on each). */
symgen_real symgen_k_sum(int n, const symgen_real *x, symgen_real acc);

/* ---- 3-vectors, 3x3 ---- */

/* C = A B (C must not alias A or B). */
void symgen_k_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9]);

/* ---- 6x6 and 6xn (n in 1..SYMGEN_MAX_N) ---- */

/* M = A A^T, both triangles: M_ij = M_ji = sum_k A_ik A_jk (k order, from 0) for i >= j. */
void symgen_k_aat6(int n, const symgen_real *A, symgen_real M[36]);

/* Cholesky factor of the symmetric Mc (its lower triangle with the diagonal is read):
 * docs/planner.md step 6, pivot d_j = Mc_jj - sum_k L_jk^2 (k order) must be finite and
 * > SYMGEN_CHOL_PIVOT_REL * max(trace(Mc) / 6, SYMGEN_REAL_TINY) (trace summed in j
 * order); L_ij = (Mc_ij - sum_k L_ik L_jk) / L_jj. Writes the lower triangle of L with its
 * diagonal (the strict upper triangle is not written) and rd_j = 1 / L_jj. L may be Mc
 * (factorisation in place); L and rd must not overlap.
 * Returns SYMGEN_OK or SYMGEN_ERR_FACTOR (then L and rd hold a partial factor).
 * Precondition: Mc (lower) finite. A non-finite off-diagonal L_ij (i > j) makes the pivot
 * of row i fail, so it needs no test of its own. */
symgen_status_t symgen_k_chol6(const symgen_real Mc[36], symgen_real L[36], symgen_real rd[6]);

/* L L^T x = b with the reciprocal pivots rd from symgen_k_chol6 (docs/planner.md step 6):
 * forward z_i = (b_i - sum_(k<i) L_ik z_k) * rd_i, then back
 * x_i = (z_i - sum_(k>i) L_ki x_k) * rd_i, each sum from 0 in ascending k. x may alias b. */
void symgen_k_solve6(const symgen_real L[36], const symgen_real rd[6], const symgen_real b[6],
                     symgen_real x[6]);

/* 0 + a_0 x_0 + ... + a_5 x_5, summed in index order. */
symgen_real symgen_k_dot6(const symgen_real a[6], const symgen_real x[6]);

/* Smallest singular value estimate of docs/planner.md step 4 from the symmetric Mc (both
 * triangles), its factor (L, rd) and the shift lambda_c2 (Mc = A A^T + lambda_c2 I):
 * x = [1..1]/sqrt(6); SYMGEN_SIGMA_ITERATIONS times: y = Mc^-1 x (symgen_k_solve6),
 * x = y / |y|; mu = sum_i x_i (sum_j Mc_ij x_j) (i, j ascending);
 * *sigma = sqrt(max(mu - lambda_c2, 0)). SYMGEN_ERR_FACTOR if |y| is not finite or
 * vanishes, or mu - lambda_c2 is not finite. */
symgen_status_t symgen_k_sigma6(const symgen_real Mc[36], const symgen_real L[36],
                                const symgen_real rd[6], symgen_real lambda_c2,
                                symgen_real *sigma);

/* The damped-least-squares step of docs/planner.md steps 3-7 (symgen_dls_solve without
 * its argument checks). Preconditions: n in 1..SYMGEN_MAX_N, A (6xn) and b finite, *opt
 * valid (symgen_dls_options_check). Uses *work as scratch (M, the shifted diagonal, the
 * factor; contents undefined afterwards).
 * Returns SYMGEN_ERR_NONFINITE (A A^T overflowed; nothing written), or writes *report and
 * returns SYMGEN_OK (qdot written), SYMGEN_ERR_SINGULAR, SYMGEN_ERR_FACTOR (qdot may have
 * been written with non-finite values when the final solve overflowed). */
symgen_status_t symgen_k_dls(int n, const symgen_real *A, const symgen_real b[6],
                             const symgen_dls_options_t *opt, symgen_dls_work_t *work,
                             symgen_real *qdot, symgen_dls_report_t *report);

/* ---- quaternions and rotations (symgen_quat.h without the checks) ---- */

/* r = p * q (Hamilton product); r must not alias p or q. */
void symgen_k_quat_mul(const symgen_real p[4], const symgen_real q[4], symgen_real r[4]);
/* dq = exp(v / 2) (symgen_quat_exp_increment); v finite. */
void symgen_k_quat_exp_increment(const symgen_real v[3], symgen_real dq[4]);
/* dq = 1/2 [0; w] * q (symgen_quat_derivative); dq must not alias q. */
void symgen_k_quat_derivative(const symgen_real w[3], const symgen_real q[4], symgen_real dq[4]);
/* out = q / |q|; returns 0 (out not written) when |q| is not finite or not > 0. out may
 * alias q. */
int symgen_k_quat_normalize(const symgen_real q[4], symgen_real out[4]);
/* R = Rot(u, angle) (symgen_rot_axis_angle); u unit, angle finite. */
void symgen_k_rot_axis_angle(const symgen_real u[3], symgen_real angle, symgen_real R[9]);

/* ---- the profile (symgen_profile_eval without the checks) ---- */

/* s(t), sdot(t) for validated t_f, t_s and a finite t. */
void symgen_k_profile(symgen_real t_f, symgen_real t_s, symgen_real t, symgen_real *s,
                      symgen_real *sdot);

#endif /* SYMGEN_KERNELS_H */
