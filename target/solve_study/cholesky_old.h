/* The damped-least-squares solve BEFORE issue 12 (Cholesky of M_c = A A^T + lambda^2 I),
 * kept for the solve study only (target/solve_study/): the runtime no longer has it (commit
 * 4219933 replaced it with the Householder QR of [A^T; lambda I]). See cholesky_old_dls.c
 * and cholesky_old_linalg.c. */
#ifndef SOLVE_STUDY_CHOLESKY_OLD_H
#define SOLVE_STUDY_CHOLESKY_OLD_H

#include "symgen.h"

/* The workspace of the old symgen_dls_work_t (runtime_c/include/symgen.h at 4219933^). */
typedef struct {
    symgen_real M[SYMGEN_MAX_M * SYMGEN_MAX_M]; /* M_c = A A^T + lambda_c^2 I, both triangles */
    symgen_real md[SYMGEN_MAX_M];               /* diagonal of A A^T */
    symgen_real L[SYMGEN_MAX_M * SYMGEN_MAX_M]; /* Cholesky factor of M_c, lower triangle */
    symgen_real rd[SYMGEN_MAX_M];               /* 1 / L_jj */
    symgen_real y[SYMGEN_MAX_M];                /* M_c^-1 b */
} study_chol_work_t;

/* The old symgen_k_dls (same contract as the runtime's symgen_k_dls of that commit):
 * M = A A^T (SYMGEN_ERR_NONFINITE if it overflows), damping per opt, Cholesky factor of
 * M + lambda^2 I (pivot rule: finite and > STUDY_CHOL_PIVOT_REL * max(trace / m, tiny)),
 * sigma by inverse iteration on that factor, y = M_c^-1 b, qdot = A^T y. */
symgen_status_t study_cholesky_dls(int m, int n, const symgen_real *A, const symgen_real *b,
                                   const symgen_dls_options_t *opt, study_chol_work_t *work,
                                   symgen_real *qdot, symgen_dls_report_t *report);

#endif
