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

/* Factorise B = [A^T; lam I] (symgen_k_qr: B^T B = M_c = A A^T + lam^2 I, L = R^T); with
 * sigma != NULL also estimate sigma from that factor (a certified lower bound when that
 * shows sigma >= eps, the inverse-iteration estimate otherwise: symgen_k_sigma). SYMGEN_OK, SYMGEN_ERR_NONFINITE (a
 * row norm of A overflowed) or SYMGEN_ERR_FACTOR. */
static inline symgen_status_t factor_damped(const symgen_dls_kernel_t *kern, int m, int n, const symgen_real *A,
                                            symgen_real lam, symgen_dls_work_t *w, symgen_real eps,
                                            symgen_real *sigma)
{
    const symgen_status_t st = symgen_k_qr(kern, m, n, A, lam, w);
    if (st != SYMGEN_OK) {
        return st;
    }
    if ((sigma != NULL) && (symgen_k_sigma(m, w->L, w->rd, lam * lam, eps, sigma) != SYMGEN_OK)) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_k_dls(const symgen_dls_kernel_t *kern, int m, int n, const symgen_real *A,
                             const symgen_real *b, const symgen_dls_options_t *opt, symgen_dls_work_t *work,
                             symgen_real *qdot, symgen_dls_report_t *report)
{
    symgen_real sigma = SYMGEN_R(0.0);
    symgen_real lam;
    symgen_real z[SYMGEN_MAX_M];
    const symgen_real eps = opt->epsilon;
    symgen_status_t fst;

    /* 3.-6. damping, factor (QR of [A^T; lam I]: A A^T is never formed), conditioning. The
     * first factorisation also checks that no row norm of A overflows (finite entries can):
     * SYMGEN_ERR_NONFINITE, nothing written. */
    if (opt->damping == SYMGEN_DAMPING_CONSTANT) {
        lam = opt->lambda;
        /* more task rows than joints: A has rank <= n < m, sigma is 0 (no estimate) */
        fst = factor_damped(kern, m, n, A, lam, work, eps, (m > n) ? NULL : &sigma);
        if (fst == SYMGEN_ERR_NONFINITE) {
            return fst;
        }
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
    } else if (opt->damping == SYMGEN_DAMPING_ADAPTIVE) {
        symgen_real lam2 = SYMGEN_R(0.0);
        fst = factor_damped(kern, m, n, A, SYMGEN_R(0.0), work, eps, &sigma);
        if (fst == SYMGEN_ERR_NONFINITE) {
            return fst;
        }
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
        if (!(sigma >= eps)) {
            symgen_real r = sigma / eps;
            lam2 = opt->lambda_max * opt->lambda_max * (SYMGEN_R(1.0) - r * r);
        }
        lam = SYMGEN_SQRT(lam2);
        if (lam > SYMGEN_R(0.0)) {
            /* the damped factor for the solve; sigma stays that of the undamped A */
            fst = factor_damped(kern, m, n, A, lam, work, eps, NULL);
        }
    } else { /* SYMGEN_DAMPING_NONE */
        lam = SYMGEN_R(0.0);
        fst = factor_damped(kern, m, n, A, SYMGEN_R(0.0), work, eps, &sigma);
        if (fst == SYMGEN_ERR_NONFINITE) {
            return fst;
        }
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

    /* 7. qdot = A^T (A A^T + lam^2 I)^-1 b = Q_1 R^-T b: z = R^-T b (forward substitution
     * with L = R^T), then the first n rows of Q [z; 0]. A non-finite z_i makes qdot
     * non-finite (the reflectors mix every z_i into every row). qdot is not checked here:
     * the caller checks A qdot, which a non-finite qdot makes non-finite (internal.h). */
    symgen_k_forward(m, work->L, work->rd, b, z);
    symgen_k_qr_apply(kern, m, n, lam, work, z, qdot);
    return SYMGEN_OK;
}
