/* The four DLS solve candidates (study.h). */
#include "internal.h"
#include "study.h"
#include "cholesky_old_internal.h"
#include "xu2008_model.h"

#include <stddef.h>

const char *const ss_candidate_names[SS_NUM_CANDIDATES] = {"cholesky", "equil_cholesky", "qr", "equil_qr"};
const ss_solve_fn ss_candidates[SS_NUM_CANDIDATES] = {ss_cholesky, ss_equil_cholesky, ss_qr, ss_equil_qr};

/* Rows of A and b scaled to unit norm as target/float_study.py does:
 * d_i = 1 / sqrt(0 + A_i0^2 + ... (column order)), As = diag(d) A, bs = d b.
 * SYMGEN_ERR_NONFINITE when some d_i is not finite (a zero row, or its square sum overflows). */
static symgen_status_t equilibrate(int m, int n, const symgen_real *A, const symgen_real *b,
                                   symgen_real *As, symgen_real *bs)
{
    int i;
    int j;
    for (i = 0; i < m; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real d;
        for (j = 0; j < n; ++j) {
            s += A[i + m * j] * A[i + m * j];
        }
        d = SYMGEN_R(1.0) / SYMGEN_SQRT(s);
        if (!SYMGEN_IS_FINITE(d)) {
            return SYMGEN_ERR_NONFINITE;
        }
        for (j = 0; j < n; ++j) {
            As[i + m * j] = d * A[i + m * j];
        }
        bs[i] = d * b[i];
    }
    return SYMGEN_OK;
}

static void constant_damping(symgen_real lam, symgen_real eps, symgen_dls_options_t *opt)
{
    opt->damping = SYMGEN_DAMPING_CONSTANT;
    opt->lambda = lam;
    opt->epsilon = eps;
    opt->lambda_max = SYMGEN_R(0.0);
}

symgen_status_t ss_cholesky(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                            symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma)
{
    symgen_dls_options_t opt;
    symgen_dls_report_t rep;
    symgen_status_t st;
    constant_damping(lam, eps, &opt);
    rep.sigma = SYMGEN_R(0.0);
    st = study_cholesky_dls(m, n, A, b, &opt, &w->chol, qdot, &rep);
    *sigma = rep.sigma;
    return st;
}

symgen_status_t ss_equil_cholesky(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                                  symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma)
{
    const symgen_status_t st = equilibrate(m, n, A, b, w->As, w->bs);
    if (st != SYMGEN_OK) {
        return st;
    }
    return ss_cholesky(m, n, w->As, w->bs, lam, eps, w, qdot, sigma);
}

/* The DLS kernels the planner runs for an (m, n): the paper robot's generated ones
 * (xu2008_dls.c of generated/xu2008 and generated/xu2008_float) for its n, the runtime's
 * loops otherwise. */
static const symgen_dls_kernel_t *model_kernel(int m, int n)
{
    const int i = (n == xu2008_model.n) ? symgen_i_dls_index(&xu2008_model, m) : -1;
    return (i >= 0) ? &xu2008_model.dls[i] : NULL;
}

/* the runtime's own DLS (runtime_c/src/symgen_dls.c), not a copy */
symgen_status_t ss_qr(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                      symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma)
{
    symgen_dls_options_t opt;
    symgen_dls_report_t rep;
    symgen_status_t st;
    constant_damping(lam, eps, &opt);
    rep.sigma = SYMGEN_R(0.0);
    st = symgen_k_dls(model_kernel(m, n), m, n, A, b, &opt, &w->dls, qdot, &rep);
    *sigma = rep.sigma;
    return st;
}

symgen_status_t ss_equil_qr(int m, int n, const symgen_real *A, const symgen_real *b, symgen_real lam,
                            symgen_real eps, ss_work_t *w, symgen_real *qdot, symgen_real *sigma)
{
    const symgen_status_t st = equilibrate(m, n, A, b, w->As, w->bs);
    if (st != SYMGEN_OK) {
        return st;
    }
    return ss_qr(m, n, w->As, w->bs, lam, eps, w, qdot, sigma);
}

symgen_status_t ss_sigma_part(int cand, int m, symgen_real lam, symgen_real eps, const ss_work_t *w,
                              symgen_real *sigma)
{
    if ((cand == SS_CHOLESKY) || (cand == SS_EQUIL_CHOLESKY)) {
        /* the old estimate on the factor study_cholesky_dls left (M holds M_c) */
        return chol_k_sigma(m, w->chol.M, w->chol.L, w->chol.rd, lam * lam, sigma);
    }
    return symgen_k_sigma(m, w->dls.L, w->dls.rd, lam * lam, eps, sigma);
}

int ss_factor_failed(int cand, int m, int n, const symgen_real *A, symgen_real lam, ss_work_t *w)
{
    const symgen_real *Af = ((cand == SS_EQUIL_CHOLESKY) || (cand == SS_EQUIL_QR)) ? w->As : A;
    if ((cand == SS_CHOLESKY) || (cand == SS_EQUIL_CHOLESKY)) {
        /* M_c = A A^T + lam^2 I as study_cholesky_dls forms it (its diagonal + lam^2), factored */
        const symgen_real lam2 = lam * lam;
        int i;
        chol_k_aat(m, n, Af, w->chol.M);
        for (i = 0; i < m; ++i) {
            w->chol.M[i + m * i] = w->chol.M[i + m * i] + lam2;
        }
        return chol_k_chol(m, w->chol.M, w->chol.L, w->chol.rd) == SYMGEN_ERR_FACTOR;
    }
    return symgen_k_qr(model_kernel(m, n), m, n, Af, lam, &w->dls) == SYMGEN_ERR_FACTOR;
}

unsigned long ss_work_bytes(int cand)
{
    unsigned long s = (cand == SS_CHOLESKY || cand == SS_EQUIL_CHOLESKY) ? sizeof(study_chol_work_t)
                                                                         : sizeof(symgen_dls_work_t);
    if (cand == SS_EQUIL_CHOLESKY || cand == SS_EQUIL_QR) {
        s += sizeof(((ss_work_t *)NULL)->As) + sizeof(((ss_work_t *)NULL)->bs);
    }
    return s;
}
