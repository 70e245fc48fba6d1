/* The damped-least-squares step qdot = A^T (A A^T + lambda^2 I)^-1 b
 * (docs/planner.md steps 3-7) for a 6xn task matrix A (column-major, leading dimension 6). */
#ifndef SYMGEN_DLS_H
#define SYMGEN_DLS_H

#include "symgen_config.h"
#include "symgen_status.h"

/* Damping options (the zero value is deliberately invalid). */
#define SYMGEN_DAMPING_CONSTANT 1 /* lambda = lambda_0 always */
#define SYMGEN_DAMPING_ADAPTIVE 2 /* lambda^2 = lambda_max^2 (1 - (sigma/eps)^2) when sigma < eps */
#define SYMGEN_DAMPING_NONE 3     /* exact solve; SYMGEN_ERR_SINGULAR when sigma < eps */

typedef struct {
    int damping;             /* SYMGEN_DAMPING_* */
    symgen_real lambda;      /* constant damping factor, 0 <= lambda < 1 */
    symgen_real epsilon;     /* singular-region threshold on sigma, > 0 */
    symgen_real lambda_max;  /* adaptive ceiling, 0 <= lambda_max < 1 (> 0 for adaptive) */
} symgen_dls_options_t;

/* Workspace of one DLS step (the planner keeps one in its scratch area, see
 * symgen_planner.h; symgen_dls_solve uses one on its stack). Contents are undefined
 * between calls and have no meaning to callers. */
typedef struct {
    symgen_real M[36];       /* M_c = A A^T + lambda_c^2 I (both triangles), the matrix factorised */
    symgen_real md[6];       /* diagonal of A A^T */
    symgen_real L[36];       /* Cholesky factor of M_c, lower triangle */
    symgen_real rd[6];       /* 1 / L_jj */
    symgen_real y[6];        /* M_c^-1 b */
} symgen_dls_work_t;

typedef struct {
    symgen_real lambda;      /* damping used (or attempted) */
    symgen_real sigma;       /* smallest-singular-value estimate of A (0 if M failed to factor) */
    int singular_region;     /* 1 when sigma < epsilon */
} symgen_dls_report_t;

/* SYMGEN_OK for valid options: SYMGEN_ERR_NULL, SYMGEN_ERR_MODE (damping),
 * SYMGEN_ERR_NONFINITE, SYMGEN_ERR_RANGE (the ranges above) otherwise. */
symgen_status_t symgen_dls_options_check(const symgen_dls_options_t *opt);

/* One DLS step. Inputs: n in 1..SYMGEN_MAX_N, A (6xn), b (6), options.
 * Returns:
 *   SYMGEN_OK: qdot (n) and report written.
 *   SYMGEN_ERR_SINGULAR (damping none: M did not factor or sigma < epsilon) and
 *   SYMGEN_ERR_FACTOR (damped matrix did not factor): report written (lambda attempted,
 *   sigma, flag), qdot untouched.
 *   SYMGEN_ERR_NULL / _NONFINITE / _RANGE / _MODE on bad input: nothing written.
 * qdot must not alias A or b. */
symgen_status_t symgen_dls_solve(int n, const symgen_real *A, const symgen_real b[6],
                                 const symgen_dls_options_t *opt, symgen_real *qdot,
                                 symgen_dls_report_t *report);

#endif /* SYMGEN_DLS_H */
