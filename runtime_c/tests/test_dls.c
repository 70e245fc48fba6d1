/* The damped-least-squares step (the kernel symgen_k_dls) and its options. */
#include "test_util.h"

static symgen_dls_options_t dls_opt(int damping, symgen_real lambda, symgen_real eps, symgen_real lmax)
{
    symgen_dls_options_t o;
    o.damping = damping;
    o.lambda = lambda;
    o.epsilon = eps;
    o.lambda_max = lmax;
    return o;
}

/* The DLS kernel for a 6 x n A (its own workspace). */
static symgen_status_t dls6(int n, const symgen_real *A, const symgen_real *b, const symgen_dls_options_t *o,
                            symgen_real *q, symgen_dls_report_t *rep)
{
    symgen_dls_work_t work;
    memset(&work, 0, sizeof work);
    return symgen_k_dls(NULL, 6, n, A, b, o, &work, q, rep);
}

/* |(A^T A + lam^2 I) q - A^T b|_inf: the normal equations of the damped problem */
static symgen_real dls_residual(int n, const symgen_real *A, const symgen_real *b, const symgen_real *q,
                                symgen_real lam)
{
    symgen_real Aq[6];
    symgen_real worst = SYMGEN_R(0.0);
    int i;
    int j;
    matmul(6, n, 1, A, q, Aq);
    for (j = 0; j < n; ++j) {
        symgen_real r = lam * lam * q[j];
        for (i = 0; i < 6; ++i) {
            r += A[i + 6 * j] * (Aq[i] - b[i]);
        }
        if (SYMGEN_FABS(r) > worst) {
            worst = SYMGEN_FABS(r);
        }
    }
    return worst;
}

/* The sigma estimate's guarantee (docs/planner.md step 4): with lambda_c = 0 (adaptive and
 * none damping), sigma_min <= sigma <= sqrt(m) sigma_min whatever A's singular vectors. A
 * fixed start [1..1]/sqrt(m) had no such bound: a smallest left singular vector orthogonal
 * to it was never found (an audit's A: sigma 0.02 reported for a true 0.005, so no damping
 * and no SINGULAR). Here: that A, its mirror images (the smallest singular vector
 * orthogonal to the ones vector in other index pairs), and A = U S V^T with random U, V and
 * a spread of singular values. Tolerance: 1e-9 relative (double), 1e-3 (float) on each
 * side: the rounding of a factor of cond <= 1e3. */
static void test_sigma_guarantee(void)
{
    const symgen_real rt2 = SYMGEN_SQRT(SYMGEN_R(0.5));
    const symgen_real s_adv[6] = { SYMGEN_R(1.0), SYMGEN_R(1.0), SYMGEN_R(1.0), SYMGEN_R(1.0),
                                   SYMGEN_R(2e-2), SYMGEN_R(5e-3) };
    const symgen_real tol = TOL(1e-9, 1e-3);
    const symgen_real decades[6] = { SYMGEN_R(1.0), SYMGEN_R(0.316227766016838), SYMGEN_R(0.1),
                                     SYMGEN_R(0.0316227766016838), SYMGEN_R(0.01), SYMGEN_R(0.00316227766016838) };
    symgen_real U[36];
    symgen_real V[SYMGEN_MAX_N * SYMGEN_MAX_N];
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real b[6];
    symgen_real q[SYMGEN_MAX_N];
    symgen_dls_options_t o;
    symgen_dls_report_t rep;
    int pair;
    int seed;
    int i;
    for (i = 0; i < 6; ++i) {
        b[i] = SYMGEN_R(0.05) * (symgen_real)(i + 1);
    }
    orthogonal(6, 5, V);
    /* U: the pair (a, a + 1) mixed to (e_a + e_(a+1)) / sqrt 2 (a large singular value) and
     * (e_a - e_(a+1)) / sqrt 2 (the smallest, orthogonal to [1..1]), the other e_i beside */
    for (pair = 0; pair < 5; ++pair) {
        int col = 0;
        fill(36, U, SYMGEN_R(0.0));
        for (i = 0; i < 6; ++i) {
            if (i == pair) {
                U[pair + 6 * 0] = rt2;
                U[pair + 1 + 6 * 0] = rt2;
                U[pair + 6 * 5] = rt2;
                U[pair + 1 + 6 * 5] = -rt2;
            } else if (i != pair + 1) {
                ++col;
                U[i + 6 * col] = SYMGEN_R(1.0);
            }
        }
        svd_matrix(6, U, s_adv, V, A);
        o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-2), SYMGEN_R(0.1));
        CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_OK);
        CHECK(rep.sigma >= SYMGEN_R(5e-3) * (SYMGEN_R(1.0) - tol)
              && rep.sigma <= SYMGEN_R(5e-3) * SYMGEN_SQRT(SYMGEN_R(6.0)) * (SYMGEN_R(1.0) + tol));
        CHECK(rep.singular_region == 1 && rep.lambda > SYMGEN_R(0.05));
        o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-2), SYMGEN_R(0.0));
        CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_ERR_SINGULAR);
    }
    /* random U, V; singular values 1 .. 10^-2.5, the smallest in each position in turn */
    for (seed = 0; seed < 60; ++seed) {
        symgen_real sv[6];
        symgen_real smin = SYMGEN_R(1.0);
        const int n = 6 + (seed % 2) * ((SYMGEN_MAX_N >= 7) ? 1 : 0);
        orthogonal(6, 20 + seed, U);
        orthogonal(n, 90 + seed, V);
        for (i = 0; i < 6; ++i) {
            sv[i] = decades[(i * 5 + seed) % 6];
            smin = (sv[i] < smin) ? sv[i] : smin;
        }
        svd_matrix(n, U, sv, V, A);
        o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(10.0), SYMGEN_R(0.1)); /* eps: always sweep */
        CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_OK);
        CHECK(rep.sigma >= smin * (SYMGEN_R(1.0) - tol)
              && rep.sigma <= smin * SYMGEN_SQRT(SYMGEN_R(6.0)) * (SYMGEN_R(1.0) + tol));
    }
}

void test_dls(void)
{
    const symgen_real s_ok[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                  SYMGEN_R(0.5), SYMGEN_R(0.2) };
    const symgen_real s_near[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                    SYMGEN_R(0.5), SYMGEN_R(0.005) };
    const symgen_real s_sing[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                    SYMGEN_R(0.5), SYMGEN_R(0.0) };
    const int n = (SYMGEN_MAX_N >= 7) ? 7 : 6;
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real b[6];
    symgen_real q[SYMGEN_MAX_N];
    symgen_real Aq[6];
    symgen_dls_options_t o;
    symgen_dls_report_t rep;
    symgen_dls_report_t rep0;
    int i;

    for (i = 0; i < 6; ++i) {
        b[i] = SYMGEN_R(0.1) * (symgen_real)(i + 1) - SYMGEN_R(0.25);
    }
    rep0.lambda = SENTINEL;
    rep0.sigma = SENTINEL;
    rep0.singular_region = 77;

    /* constant damping */
    make_svd_matrix(n, s_ok, A);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.05), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_OK);
    /* sigma = 0.2 >= eps: the logged value is the bound of docs/planner.md step 4, between
     * sigma / sqrt(m) and sigma */
    CHECK(rep.lambda == SYMGEN_R(0.05) && rep.sigma >= SYMGEN_R(0.2) / SYMGEN_R(2.45)
          && rep.sigma <= SYMGEN_R(0.2) * (SYMGEN_R(1.0) + TOL(1e-9, 1e-4)) && rep.singular_region == 0);
    CHECK(dls_residual(n, A, b, q, SYMGEN_R(0.05)) < TOL(1e-13, 1e-5));
    /* none: exact */
    o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_OK);
    matmul(6, n, 1, A, q, Aq);
    CHECK(near_n(6, Aq, b, TOL(1e-13, 1e-5)) && rep.lambda == SYMGEN_R(0.0) && rep.singular_region == 0);
    /* adaptive far from singular: lambda = 0 */
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.05));
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_OK);
    matmul(6, n, 1, A, q, Aq);
    CHECK(near_n(6, Aq, b, TOL(1e-13, 1e-5)) && rep.lambda == SYMGEN_R(0.0));

    /* near-singular, sigma = eps / 2: adaptive lambda = lambda_max sqrt(3/4) */
    make_svd_matrix(n, s_near, A);
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(0.01), SYMGEN_R(0.05));
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_OK);
#if !SYMGEN_REAL_IS_FLOAT
    CHECK(near(rep.sigma, SYMGEN_R(0.005), TOL(1e-9, 1e-3)));
    CHECK(near(rep.lambda, SYMGEN_R(0.05) * SYMGEN_SQRT(SYMGEN_R(0.75)), TOL(1e-8, 1e-3)));
#endif
    CHECK(rep.singular_region == 1);
    CHECK(dls_residual(n, A, b, q, rep.lambda) < TOL(1e-12, 1e-4));
    /* none refuses it */
    o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(0.01), SYMGEN_R(0.0));
    fill(SYMGEN_MAX_N, q, SENTINEL);
    rep = rep0;
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_ERR_SINGULAR);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.singular_region == 1 && rep.sigma < SYMGEN_R(0.01)
          && rep.lambda == SYMGEN_R(0.0));

    /* exactly singular */
    make_svd_matrix(6, s_sing, A);
    o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    rep = rep0;
    CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_ERR_SINGULAR);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.singular_region == 1 && rep.sigma < TOL(1e-6, 1e-2));
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.05));
    CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_OK);
    CHECK(near(rep.lambda, SYMGEN_R(0.05), TOL(1e-6, 1e-3)) && rep.singular_region == 1);
    CHECK(dls_residual(6, A, b, q, rep.lambda) < TOL(1e-12, 1e-4));
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_OK);
    CHECK(rep.singular_region == 1 && rep.lambda == SYMGEN_R(0.01));
    /* undamped "constant" on a singular matrix: the factor fails */
    fill(SYMGEN_MAX_N, q, SENTINEL);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    fill(36, A, SYMGEN_R(0.0)); /* A = 0: M = 0 */
    rep = rep0;
    CHECK_ST(dls6(6, A, b, &o, q, &rep), SYMGEN_ERR_FACTOR);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.sigma == SYMGEN_R(0.0) && rep.singular_region == 1);

    /* options */
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_OK);
    CHECK_ST(symgen_dls_options_check(NULL), SYMGEN_ERR_NULL);
    o.damping = 0;
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_MODE);
    o.damping = 4;
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_MODE);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(-0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.lambda = SYMGEN_R(1.0);
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.lambda = nan_value();
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_NONFINITE);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(0.0), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.epsilon = SYMGEN_R(-1.0);
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.epsilon = inf_value();
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_NONFINITE);
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.lambda_max = SYMGEN_R(1.0);
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_RANGE);
    o.lambda_max = nan_value();
    CHECK_ST(symgen_dls_options_check(&o), SYMGEN_ERR_NONFINITE);

    /* rows of very different scale (the G_v modes: base rows H ~ 1e3 times the end-effector
     * rows): A = D A0, cond(A0) = 30, D = diag(1e3, 1e3, 1e3, 1, 1, 1), so cond(A) ~ 3e4
     * and cond(A A^T) ~ 1e9. Adaptive damping stays off (sigma(A) = 0.2 > eps), and the
     * exact solve is as accurate as for A0: the QR solve is invariant to row scaling (the
     * Cholesky solve before gave a float error of order 1 here, or FACTOR) */
    {
        const symgen_real d[6] = { SYMGEN_R(1e3), SYMGEN_R(1e3), SYMGEN_R(1e3), SYMGEN_R(1.0),
                                   SYMGEN_R(1.0), SYMGEN_R(1.0) };
        symgen_real bs[6];
        symgen_real q0[6];
        symgen_real scale = SYMGEN_R(0.0);
        int j;
        make_svd_matrix(6, s_ok, A);
        o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
        CHECK_ST(dls6(6, A, b, &o, q0, &rep), SYMGEN_OK); /* A0 q0 = b */
        for (j = 0; j < 6; ++j) {
            for (i = 0; i < 6; ++i) {
                A[i + 6 * j] *= d[i];
            }
            scale = (SYMGEN_FABS(q0[j]) > scale) ? SYMGEN_FABS(q0[j]) : scale;
        }
        for (i = 0; i < 6; ++i) {
            bs[i] = d[i] * b[i];
        }
        o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.05));
        CHECK_ST(dls6(6, A, bs, &o, q, &rep), SYMGEN_OK);
        CHECK(rep.lambda == SYMGEN_R(0.0) && rep.singular_region == 0 && rep.sigma > SYMGEN_R(0.1));
        for (j = 0; j < 6; ++j) {
            CHECK(SYMGEN_FABS(q[j] - q0[j]) <= TOL(1e-12, 1e-4) * scale);
        }
    }

    /* A A^T overflows (finite A): SYMGEN_ERR_NONFINITE, nothing written */
    make_svd_matrix(n, s_ok, A);
    A[3] = SYMGEN_R(0.5) * SYMGEN_REAL_MAX;
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    fill(SYMGEN_MAX_N, q, SENTINEL);
    rep = rep0;
    CHECK_ST(dls6(n, A, b, &o, q, &rep), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.lambda == SENTINEL && rep.sigma == SENTINEL
          && rep.singular_region == 77);

    test_sigma_guarantee();
}
