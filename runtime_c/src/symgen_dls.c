/* The damped-least-squares step (internal.h): docs/planner.md steps 3-7 for a task
 * dimension m. */
#include "internal.h"

#include <stddef.h>


symgen_status_t symgen_dls_options_check(const symgen_dls_options_t *opt)
{
    if (opt == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((opt->damping != SYMGEN_DAMPING_CONSTANT) && (opt->damping != SYMGEN_DAMPING_ADAPTIVE)
        && (opt->damping != SYMGEN_DAMPING_NONE)) {
        return SYMGEN_ERR_MODE;
    }
    if (!SYMGEN_IS_FINITE(opt->lambda) || !SYMGEN_IS_FINITE(opt->epsilon)
        || !SYMGEN_IS_FINITE(opt->lambda_max)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!(opt->lambda >= SYMGEN_R(0.0)) || !(opt->lambda < SYMGEN_R(1.0))) {
        return SYMGEN_ERR_RANGE;
    }
    if (!(opt->lambda_max >= SYMGEN_R(0.0)) || !(opt->lambda_max < SYMGEN_R(1.0))) {
        return SYMGEN_ERR_RANGE;
    }
    if ((opt->damping == SYMGEN_DAMPING_ADAPTIVE) && !(opt->lambda_max > SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    if (!(opt->epsilon > SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}

/* Factorise M_c = A A^T + lam2 I (work->M with its diagonal set to work->md + lam2) into
 * work->L, work->rd; with sigma != NULL also estimate sigma from that factor.
 * SYMGEN_OK or SYMGEN_ERR_FACTOR. */
static symgen_status_t factor_shifted(int m, symgen_dls_work_t *w, symgen_real lam2, symgen_real *sigma)
{
    int i;
    for (i = 0; i < m; ++i) {
        w->M[i + m * i] = w->md[i] + lam2;
    }
    if (symgen_k_chol(m, w->M, w->L, w->rd) != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }
    if ((sigma != NULL) && (symgen_k_sigma(m, w->M, w->L, w->rd, lam2, sigma) != SYMGEN_OK)) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_k_dls(int m, int n, const symgen_real *A, const symgen_real *b,
                             const symgen_dls_options_t *opt, symgen_dls_work_t *work,
                             symgen_real *qdot, symgen_dls_report_t *report)
{
    symgen_real sigma = SYMGEN_R(0.0);
    symgen_real lam;
    const symgen_real eps = opt->epsilon;
    symgen_status_t fst;
    int i;
    int k;

    /* 3. M = A A^T (finite entries of A can still overflow) */
    symgen_k_aat(m, n, A, work->M);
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
    symgen_k_solve(m, work->L, work->rd, b, work->y);
    for (k = 0; k < n; ++k) {
        qdot[k] = symgen_k_dot(m, &A[m * k], work->y);
    }
    if (!symgen_k_finite(n, qdot)) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}

