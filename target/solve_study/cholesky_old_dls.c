/* The DLS step of the solve BEFORE issue 12 (Cholesky of A A^T + lambda^2 I), for the solve
 * study only (target/solve_study/). Recovered verbatim from git
 * (`git show 4219933^:runtime_c/src/symgen_dls.c`: factor_shifted and symgen_k_dls; the
 * options check is the runtime's, unchanged). Its kernels: cholesky_old_linalg.c.
 * It lives ONLY here now: the runtime (runtime_c/) does not contain it and nothing in the
 * flight build uses it. The two files keep the old split (kernels in one translation unit,
 * the DLS step in another), so the compiler sees what it saw then. The renames, applied
 * only so that it links beside today's runtime: symgen_k_{aat,chol,forward,backward,dot,
 * sigma,solve,pivot_ok}* -> chol_k_*, symgen_k_dls -> study_cholesky_dls,
 * symgen_k_sigma_finish -> chol_k_sigma_finish, SYMGEN_CHOL_PIVOT_REL ->
 * STUDY_CHOL_PIVOT_REL, SYMGEN_SIGMA_ITERATIONS -> STUDY_CHOL_SIGMA_ITERATIONS,
 * SYMGEN_KERNELS_LOOPS_ONLY -> STUDY_CHOL_LOOPS_ONLY, symgen_dls_work_t -> study_chol_work_t. */
#include "cholesky_old_internal.h"

#include <stddef.h>

static symgen_status_t factor_shifted(int m, study_chol_work_t *w, symgen_real lam2, symgen_real *sigma)
{
    int i;
    for (i = 0; i < m; ++i) {
        w->M[i + m * i] = w->md[i] + lam2;
    }
    if (chol_k_chol(m, w->M, w->L, w->rd) != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }
    if ((sigma != NULL) && (chol_k_sigma(m, w->M, w->L, w->rd, lam2, sigma) != SYMGEN_OK)) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}

symgen_status_t study_cholesky_dls(int m, int n, const symgen_real *A, const symgen_real *b,
                             const symgen_dls_options_t *opt, study_chol_work_t *work,
                             symgen_real *qdot, symgen_dls_report_t *report)
{
    symgen_real sigma = SYMGEN_R(0.0);
    symgen_real lam;
    const symgen_real eps = opt->epsilon;
    symgen_status_t fst;
    int i;
    int k;

    /* 3. M = A A^T (finite entries of A can still overflow) */
    chol_k_aat(m, n, A, work->M);
    if (!symgen_k_finite(m * m, work->M)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < m; ++i) {
        work->md[i] = work->M[i + m * i];
    }

    /* 4.-6. damping, factor, conditioning */
    if (opt->damping == SYMGEN_DAMPING_CONSTANT) {
        lam = opt->lambda;
        fst = factor_shifted(m, work, opt->lambda * opt->lambda, &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
    } else if (opt->damping == SYMGEN_DAMPING_ADAPTIVE) {
        symgen_real lam2 = SYMGEN_R(0.0);
        fst = factor_shifted(m, work, SYMGEN_R(0.0), &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
        if (!(sigma >= eps)) {
            symgen_real r = sigma / eps;
            lam2 = opt->lambda_max * opt->lambda_max * (SYMGEN_R(1.0) - r * r);
        }
        lam = SYMGEN_SQRT(lam2);
        if (lam > SYMGEN_R(0.0)) {
            /* the damped factor for the solve; sigma stays that of the undamped M */
            fst = factor_shifted(m, work, lam2, NULL);
        }
    } else { /* SYMGEN_DAMPING_NONE */
        lam = SYMGEN_R(0.0);
        fst = factor_shifted(m, work, SYMGEN_R(0.0), &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
    }
    report->lambda = lam;
    report->sigma = sigma;
    report->singular_region = (sigma < eps) ? 1 : 0;

    if (opt->damping == SYMGEN_DAMPING_NONE) {
        if ((fst != SYMGEN_OK) || (report->singular_region != 0)) {
            return SYMGEN_ERR_SINGULAR;
        }
    } else if (fst != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }

    /* 7. y = (M + lambda^2 I)^-1 b, qdot = A^T y. A non-finite y_i makes every qdot_k
     * non-finite (A_ik y_i is Inf or NaN), so checking qdot covers y. */
    chol_k_solve(m, work->L, work->rd, b, work->y);
    for (k = 0; k < n; ++k) {
        qdot[k] = chol_k_dot(m, &A[m * k], work->y);
    }
    if (!symgen_k_finite(n, qdot)) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}
