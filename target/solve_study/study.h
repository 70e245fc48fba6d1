/* The four DLS solve candidates of issue 12, side by side (target/solve_study/).
 *
 * Each computes qdot = A^T (A A^T + lam^2 I)^-1 b for an m x n task matrix A (column-major,
 * leading dimension m), right-hand side b and the damping lam (as target/float_study.py
 * defines the candidates: lam is the damping the double run used, given to every candidate
 * as a constant), with the sigma estimate of that DLS step (epsilon eps) as a by-product:
 *   cholesky        the solve before issue 12 (cholesky_old_dls.c, cholesky_old_linalg.c,
 *                   recovered from git)
 *   equil_cholesky  the rows of A and b scaled to unit norm, then cholesky (the damping then
 *                   acts on the scaled problem)
 *   qr              the runtime's own DLS kernel symgen_k_dls (Householder QR of [A^T; lam I]),
 *                   constant damping lam
 *   equil_qr        rows scaled, then the runtime's kernel
 * Returns SYMGEN_OK (qdot finite), SYMGEN_ERR_FACTOR (a pivot broke down, the sigma
 * estimate failed or qdot came out non-finite) or SYMGEN_ERR_NONFINITE (a row norm or
 * A A^T overflowed; equil_*: a row of A is zero). */
#ifndef SOLVE_STUDY_H
#define SOLVE_STUDY_H

#include "symgen.h"
#include "cholesky_old.h"

enum { SS_CHOLESKY, SS_EQUIL_CHOLESKY, SS_QR, SS_EQUIL_QR, SS_NUM_CANDIDATES };

/* caller-owned workspace of every candidate (each uses its part) */
typedef struct {
    symgen_dls_work_t dls;                      /* qr, equil_qr: the runtime's workspace */
    study_chol_work_t chol;                     /* cholesky, equil_cholesky */
    symgen_real As[SYMGEN_MAX_M * SYMGEN_MAX_N]; /* equil_*: the scaled A and b */
    symgen_real bs[SYMGEN_MAX_M];
} ss_work_t;

typedef symgen_status_t (*ss_solve_fn)(int m, int n, const symgen_real *A, const symgen_real *b,
                                       symgen_real lam, symgen_real eps, ss_work_t *w,
                                       symgen_real *qdot, symgen_real *sigma);

symgen_status_t ss_cholesky(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                            symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma);
symgen_status_t ss_equil_cholesky(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                                  symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma);
symgen_status_t ss_qr(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                      symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma);
symgen_status_t ss_equil_qr(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                            symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma);

/* The candidate's sigma estimate alone, on the factor its last successful call left in *w
 * (same m, lam, eps): the part of a call's cost that is not the solve. */
symgen_status_t ss_sigma_part(int cand, int m, symgen_real lam, symgen_real eps, const ss_work_t *w,
                              symgen_real *sigma);

/* After a call that failed: 1 when the candidate's factor alone (Cholesky of A A^T + lam^2 I,
 * or the runtime's QR of [A^T; lam I], symgen_k_qr) breaks down on the same input (for the
 * equil_* candidates the scaled A the call left in w->As), 0 when the failure came later
 * (sigma estimate, non-finite qdot) or earlier (equilibration, overflow). */
int ss_factor_failed(int cand, int m, int n, const symgen_real *A, symgen_real lam, ss_work_t *w);

/* Workspace bytes each candidate uses (its part of ss_work_t). */
unsigned long ss_work_bytes(int cand);

extern const char *const ss_candidate_names[SS_NUM_CANDIDATES];
extern const ss_solve_fn ss_candidates[SS_NUM_CANDIDATES];

#endif
