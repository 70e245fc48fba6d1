/* The damped-least-squares step: see symgen_dls.h. */
#include "symgen_dls.h"

#include <stddef.h>

#include "symgen_linalg.h"
#include "symgen_math.h"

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

/* Mc = M + lam2 I, L = chol(Mc); sigma from L. Returns SYMGEN_OK or SYMGEN_ERR_FACTOR. */
static symgen_status_t factor_shifted(const symgen_real M[36], symgen_real lam2,
                                      symgen_real Mc[36], symgen_real L[36], symgen_real *sigma)
{
    symgen_status_t st;
    int i;
    for (i = 0; i < 36; ++i) {
        Mc[i] = M[i];
    }
    for (i = 0; i < 6; ++i) {
        Mc[i + 6 * i] = M[i + 6 * i] + lam2;
    }
    for (i = 0; i < 36; ++i) {
        L[i] = Mc[i];
    }
    st = symgen_chol6(L);
    if (st != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }
    st = symgen_sigma_min6(Mc, L, lam2, sigma);
    if (st != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_dls_solve(int n, const symgen_real *A, const symgen_real b[6],
                                 const symgen_dls_options_t *opt, symgen_real *qdot,
                                 symgen_dls_report_t *report)
{
    symgen_real M[36];
    symgen_real Mc[36];
    symgen_real L[36];
    symgen_real y[6];
    symgen_real q[SYMGEN_MAX_N];
    symgen_real sigma = SYMGEN_R(0.0);
    symgen_real lam = SYMGEN_R(0.0);
    symgen_real eps;
    symgen_dls_report_t rep;
    symgen_status_t st;
    symgen_status_t fst;
    int i;

    if ((A == NULL) || (b == NULL) || (opt == NULL) || (qdot == NULL) || (report == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = symgen_dls_options_check(opt);
    if (st != SYMGEN_OK) {
        return st;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    st = symgen_vec_finite(6 * n, A);
    if (st != SYMGEN_OK) {
        return st;
    }
    st = symgen_vec_finite(6, b);
    if (st != SYMGEN_OK) {
        return st;
    }
    eps = opt->epsilon;

    /* 3. M = A A^T */
    st = symgen_aat6(n, A, M);
    if (st != SYMGEN_OK) {
        return st;
    }

    /* 4.-6. damping, factor, conditioning */
    if (opt->damping == SYMGEN_DAMPING_CONSTANT) {
        symgen_real lam2 = opt->lambda * opt->lambda;
        lam = opt->lambda;
        fst = factor_shifted(M, lam2, Mc, L, &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
    } else if (opt->damping == SYMGEN_DAMPING_ADAPTIVE) {
        symgen_real lam2 = SYMGEN_R(0.0);
        fst = factor_shifted(M, SYMGEN_R(0.0), Mc, L, &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
        if (!(sigma >= eps)) {
            symgen_real r = sigma / eps;
            lam2 = opt->lambda_max * opt->lambda_max * (SYMGEN_R(1.0) - r * r);
        }
        lam = SYMGEN_SQRT(lam2);
        if (lam > SYMGEN_R(0.0)) {
            symgen_real sig_damped;
            fst = factor_shifted(M, lam2, Mc, L, &sig_damped);
        }
    } else { /* SYMGEN_DAMPING_NONE */
        lam = SYMGEN_R(0.0);
        fst = factor_shifted(M, SYMGEN_R(0.0), Mc, L, &sigma);
        if (fst != SYMGEN_OK) {
            sigma = SYMGEN_R(0.0);
        }
    }
    rep.lambda = lam;
    rep.sigma = sigma;
    rep.singular_region = (sigma < eps) ? 1 : 0;

    if (opt->damping == SYMGEN_DAMPING_NONE) {
        if ((fst != SYMGEN_OK) || (rep.singular_region != 0)) {
            *report = rep;
            return SYMGEN_ERR_SINGULAR;
        }
    } else if (fst != SYMGEN_OK) {
        *report = rep;
        return SYMGEN_ERR_FACTOR;
    }

    /* 7. y = (M + lambda^2 I)^-1 b, qdot = A^T y */
    st = symgen_chol6_solve(L, b, y);
    if (st == SYMGEN_OK) {
        st = symgen_atv6(n, A, y, q);
    }
    if (st != SYMGEN_OK) {
        *report = rep;
        return SYMGEN_ERR_FACTOR;
    }
    for (i = 0; i < n; ++i) {
        qdot[i] = q[i];
    }
    *report = rep;
    return SYMGEN_OK;
}
