/* Small dense linear algebra for the planner: 6x6 Cholesky and solves, the 6xn task-matrix
 * products, the smallest-singular-value estimate, and 3-vector / 3x3 helpers.
 *
 * Storage is dense column-major everywhere: element (i, j) of an r x c matrix is at
 * [i + r * j]; a "6xn" matrix has leading dimension 6.
 *
 * Every function validates its arguments (NULL -> SYMGEN_ERR_NULL, NaN/Inf ->
 * SYMGEN_ERR_NONFINITE, bad sizes -> SYMGEN_ERR_RANGE) and writes its outputs only when it
 * returns SYMGEN_OK (results are computed into locals and committed at the end), so an
 * output may alias an input of the same shape unless stated otherwise. */
#ifndef SYMGEN_LINALG_H
#define SYMGEN_LINALG_H

#include <stddef.h>

#include "symgen_config.h"
#include "symgen_status.h"

/* Longest vector accepted by the generic vector helpers. */
#define SYMGEN_VEC_MAX (16 * SYMGEN_MAX_N + 64)

/* Cholesky pivot rule (docs/planner.md step 6): a pivot d_j = M_jj - sum_k L_jk^2 must be
 * finite and > SYMGEN_CHOL_PIVOT_REL * max(trace(M) / 6, SYMGEN_REAL_TINY).
 * The contract's 1e-13 is below single-precision resolution, so the float build uses 1e-6
 * (about 8 FLT_EPSILON) unless overridden. */
#ifndef SYMGEN_CHOL_PIVOT_REL
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_CHOL_PIVOT_REL 1e-6
#else
#define SYMGEN_CHOL_PIVOT_REL 1e-13
#endif
#endif

/* Inverse-iteration sweeps of the smallest-singular-value estimate (docs/planner.md step 4). */
#define SYMGEN_SIGMA_ITERATIONS 8

/* ---- vectors (n in 1..SYMGEN_VEC_MAX) ---- */

/* SYMGEN_OK when all n entries of x are finite, SYMGEN_ERR_NONFINITE otherwise. */
symgen_status_t symgen_vec_finite(int n, const symgen_real *x);
/* *out = sum_i a_i b_i (summed in index order). */
symgen_status_t symgen_vec_dot(int n, const symgen_real *a, const symgen_real *b, symgen_real *out);
/* *out = sqrt(sum_i x_i^2). */
symgen_status_t symgen_vec_norm(int n, const symgen_real *x, symgen_real *out);
/* out = a x b. */
symgen_status_t symgen_vec3_cross(const symgen_real a[3], const symgen_real b[3], symgen_real out[3]);

/* ---- 3x3 matrices ---- */

/* C = A B. */
symgen_status_t symgen_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9]);
/* C = A B^T. */
symgen_status_t symgen_mat3_mul_bt(const symgen_real A[9], const symgen_real B[9], symgen_real C[9]);
/* y = A x. */
symgen_status_t symgen_mat3_vec(const symgen_real A[9], const symgen_real x[3], symgen_real y[3]);

/* ---- 6x6 Cholesky ---- */

/* In-place Cholesky M = L L^T of a symmetric 6x6 matrix (only the lower triangle is read).
 * On SYMGEN_OK, M holds L: lower triangle including the diagonal, upper triangle zeroed.
 * No pivoting. Fails with SYMGEN_ERR_FACTOR (M unchanged) when a pivot breaks the rule
 * above; SYMGEN_ERR_NONFINITE if M (lower triangle) has NaN/Inf. */
symgen_status_t symgen_chol6(symgen_real M[36]);
/* Solve L y = b (forward substitution) with the factor from symgen_chol6.
 * SYMGEN_ERR_RANGE if a diagonal entry of L is not > 0. */
symgen_status_t symgen_chol6_forward(const symgen_real L[36], const symgen_real b[6], symgen_real y[6]);
/* Solve L^T x = y (back substitution). */
symgen_status_t symgen_chol6_backward(const symgen_real L[36], const symgen_real y[6], symgen_real x[6]);
/* Solve L L^T x = b (both substitutions). */
symgen_status_t symgen_chol6_solve(const symgen_real L[36], const symgen_real b[6], symgen_real x[6]);

/* ---- 6xn task matrices (n in 1..SYMGEN_MAX_N) ---- */

/* M = A A^T (6x6, both triangles written; M_ij = sum_k A_ik A_jk in k order). */
symgen_status_t symgen_aat6(int n, const symgen_real *A, symgen_real M[36]);
/* x = A^T y (x has n entries). x must not alias A. */
symgen_status_t symgen_atv6(int n, const symgen_real *A, const symgen_real y[6], symgen_real *x);
/* y = A x (x has n entries). */
symgen_status_t symgen_av6(int n, const symgen_real *A, const symgen_real *x, symgen_real y[6]);

/* Smallest singular value of A from M_c = A A^T + lambda_c2 I and its Cholesky factor L
 * (docs/planner.md step 4): x = [1..1]/sqrt(6); SYMGEN_SIGMA_ITERATIONS times solve
 * M_c y = x and set x = y / |y|; mu = x^T M_c x; *sigma = sqrt(max(mu - lambda_c2, 0)).
 * Mc must hold both triangles. lambda_c2 >= 0. SYMGEN_ERR_FACTOR if an iterate is not
 * finite or vanishes (not reachable with a factor accepted by symgen_chol6). */
symgen_status_t symgen_sigma_min6(const symgen_real Mc[36], const symgen_real L[36],
                                  symgen_real lambda_c2, symgen_real *sigma);

#endif /* SYMGEN_LINALG_H */
