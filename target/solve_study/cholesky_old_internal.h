/* The kernels of the solve before issue 12 (cholesky_old_linalg.c), declared as the runtime's
 * internal.h declared them at 4219933^ (renamed symgen_k_* -> chol_k_*). Study only. */
#ifndef SOLVE_STUDY_CHOLESKY_OLD_INTERNAL_H
#define SOLVE_STUDY_CHOLESKY_OLD_INTERNAL_H

#include "internal.h"
#include "cholesky_old.h"

/* M = A A^T, both triangles. */
void chol_k_aat(int m, int n, const symgen_real *A, symgen_real *M);
/* Cholesky factor of Mc: pivots finite and > STUDY_CHOL_PIVOT_REL * max(trace / m, tiny);
 * SYMGEN_OK or SYMGEN_ERR_FACTOR. */
symgen_status_t chol_k_chol(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd);
/* L L^T x = b. */
void chol_k_solve(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b, symgen_real *x);
/* 0 + a_0 x_0 + ..., index order. */
symgen_real chol_k_dot(int m, const symgen_real *a, const symgen_real *x);
/* sigma by STUDY_CHOL_SIGMA_ITERATIONS inverse-iteration sweeps on the factor, Rayleigh
 * quotient x^T Mc x. */
symgen_status_t chol_k_sigma(int m, const symgen_real *Mc, const symgen_real *L, const symgen_real *rd,
                             symgen_real lambda_c2, symgen_real *sigma);

/* the loop forms (the definition for any m; the dispatchers above run the m = 6 code) */
void chol_k_aat_loops(int m, int n, const symgen_real *A, symgen_real *M);
symgen_status_t chol_k_chol_loops(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd);
void chol_k_forward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                          symgen_real *y);
void chol_k_backward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *y,
                           symgen_real *x);
symgen_real chol_k_dot_loops(int m, const symgen_real *a, const symgen_real *x);
symgen_status_t chol_k_sigma_loops(int m, const symgen_real *Mc, const symgen_real *L, const symgen_real *rd,
                                   symgen_real lambda_c2, symgen_real *sigma);

#endif
