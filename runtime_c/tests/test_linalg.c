/* Linear algebra: the checked helpers, the Cholesky factor and solves, the task-matrix
 * products, the sigma estimate, and the generated m = 6 kernels against the loop kernels. */
#include "test_util.h"

static void test_vec_helpers(void)
{
    const symgen_real a[3] = { SYMGEN_R(1.0), SYMGEN_R(2.0), SYMGEN_R(3.0) };
    const symgen_real b[3] = { SYMGEN_R(-2.0), SYMGEN_R(0.5), SYMGEN_R(4.0) };
    symgen_real bad[3] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    symgen_real out = SENTINEL;
    symgen_real c[3];
    symgen_real A[9];
    symgen_real B[9];
    symgen_real C[9];
    symgen_real y[3];
    int i;

    CHECK_ST(symgen_vec_dot(3, a, b, &out), SYMGEN_OK);
    CHECK(near(out, SYMGEN_R(11.0), TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_vec_norm(3, a, &out), SYMGEN_OK);
    CHECK(near(out, SYMGEN_SQRT(SYMGEN_R(14.0)), TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_vec3_cross(a, b, c), SYMGEN_OK);
    CHECK(near(c[0], SYMGEN_R(6.5), TOL(1e-15, 1e-6)) && near(c[1], SYMGEN_R(-10.0), TOL(1e-15, 1e-6))
          && near(c[2], SYMGEN_R(4.5), TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_vec_finite(3, a), SYMGEN_OK);

    /* bad inputs leave outputs untouched */
    bad[1] = nan_value();
    out = SENTINEL;
    CHECK_ST(symgen_vec_dot(3, a, bad, &out), SYMGEN_ERR_NONFINITE);
    CHECK(out == SENTINEL);
    CHECK_ST(symgen_vec_norm(3, bad, &out), SYMGEN_ERR_NONFINITE);
    CHECK(out == SENTINEL);
    CHECK_ST(symgen_vec_finite(3, bad), SYMGEN_ERR_NONFINITE);
    bad[1] = inf_value();
    CHECK_ST(symgen_vec_finite(3, bad), SYMGEN_ERR_NONFINITE);
    fill(3, c, SENTINEL);
    CHECK_ST(symgen_vec3_cross(a, bad, c), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(3, c, SENTINEL));
    CHECK_ST(symgen_vec_dot(0, a, b, &out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_vec_dot(SYMGEN_VEC_MAX + 1, a, b, &out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_vec_finite(-1, a), SYMGEN_ERR_RANGE);
    CHECK(out == SENTINEL);
    CHECK_ST(symgen_vec_dot(3, NULL, b, &out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_vec_dot(3, a, b, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_vec_norm(3, a, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_vec_finite(3, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_vec3_cross(NULL, b, c), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_vec3_cross(a, b, NULL), SYMGEN_ERR_NULL);

    /* 3x3 products */
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.2), SYMGEN_R(1.1), A);
    rot_zyx(SYMGEN_R(-0.7), SYMGEN_R(0.4), SYMGEN_R(0.1), B);
    CHECK_ST(symgen_mat3_mul(A, B, C), SYMGEN_OK);
    {
        symgen_real ref[9];
        matmul(3, 3, 3, A, B, ref);
        CHECK(near_n(9, C, ref, TOL(1e-15, 1e-6)));
    }
    CHECK_ST(symgen_mat3_mul_bt(A, A, C), SYMGEN_OK); /* A A^T = I */
    for (i = 0; i < 9; ++i) {
        CHECK(near(C[i], (i % 4 == 0) ? SYMGEN_R(1.0) : SYMGEN_R(0.0), TOL(1e-15, 1e-6)));
    }
    CHECK_ST(symgen_mat3_vec(A, a, y), SYMGEN_OK);
    {
        symgen_real ref[3];
        matmul(3, 3, 1, A, a, ref);
        CHECK(near_n(3, y, ref, TOL(1e-15, 1e-6)));
    }
    /* aliasing: C = A C */
    {
        symgen_real ref[9];
        symgen_real D[9];
        memcpy(D, B, sizeof D);
        matmul(3, 3, 3, A, B, ref);
        CHECK_ST(symgen_mat3_mul(A, D, D), SYMGEN_OK);
        CHECK(near_n(9, D, ref, TOL(1e-15, 1e-6)));
    }
    fill(9, C, SENTINEL);
    A[4] = nan_value();
    CHECK_ST(symgen_mat3_mul(A, B, C), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_mat3_mul_bt(B, A, C), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(9, C, SENTINEL));
    fill(3, y, SENTINEL);
    CHECK_ST(symgen_mat3_vec(A, a, y), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(3, y, SENTINEL));
    CHECK_ST(symgen_mat3_mul(NULL, B, C), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mat3_mul_bt(B, B, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mat3_vec(B, NULL, y), SYMGEN_ERR_NULL);
}

/* L0: a known lower-triangular factor with positive diagonal. */
static void known_factor(symgen_real L0[36])
{
    int i;
    int j;
    fill(36, L0, SYMGEN_R(0.0));
    for (j = 0; j < 6; ++j) {
        L0[j + 6 * j] = SYMGEN_R(1.0) + SYMGEN_R(0.5) * (symgen_real)j;
        for (i = j + 1; i < 6; ++i) {
            L0[i + 6 * j] = SYMGEN_R(0.1) * (symgen_real)(i - 2 * j) + SYMGEN_R(0.05);
        }
    }
}

static void test_cholesky(void)
{
    symgen_real L0[36];
    symgen_real L0t[36];
    symgen_real M[36];
    symgen_real F[36];
    symgen_real snap[36];
    symgen_real b[6];
    symgen_real x[6];
    symgen_real y[6];
    symgen_real r[6];
    int i;
    int j;

    known_factor(L0);
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            L0t[i + 6 * j] = L0[j + 6 * i];
        }
    }
    matmul(6, 6, 6, L0, L0t, M);
    memcpy(F, M, sizeof F);
    CHECK_ST(symgen_chol6(F), SYMGEN_OK);
    CHECK(near_n(36, F, L0, TOL(1e-14, 1e-5)));

    /* solves: M x = b */
    for (i = 0; i < 6; ++i) {
        b[i] = SYMGEN_R(1.0) - SYMGEN_R(0.3) * (symgen_real)i;
    }
    CHECK_ST(symgen_chol6_solve(F, b, x), SYMGEN_OK);
    matmul(6, 6, 1, M, x, r);
    CHECK(near_n(6, r, b, TOL(1e-13, 1e-4)));
    CHECK_ST(symgen_chol6_forward(F, b, y), SYMGEN_OK);
    matmul(6, 6, 1, L0, y, r);
    CHECK(near_n(6, r, b, TOL(1e-13, 1e-5)));
    CHECK_ST(symgen_chol6_backward(F, y, r), SYMGEN_OK);
    CHECK(near_n(6, r, x, TOL(1e-13, 1e-4)));
    /* in-place solve (x aliases b) */
    memcpy(y, b, sizeof y);
    CHECK_ST(symgen_chol6_solve(F, y, y), SYMGEN_OK);
    CHECK(near_n(6, y, x, TOL(1e-15, 1e-6)));

    /* the upper triangle of the input is not read */
    memcpy(F, M, sizeof F);
    F[0 + 6 * 5] = nan_value();
    CHECK_ST(symgen_chol6(F), SYMGEN_OK);
    CHECK(near_n(36, F, L0, TOL(1e-14, 1e-5)));

    /* not positive definite: rank one */
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            F[i + 6 * j] = (symgen_real)(i + 1) * (symgen_real)(j + 1);
        }
    }
    memcpy(snap, F, sizeof snap);
    CHECK_ST(symgen_chol6(F), SYMGEN_ERR_FACTOR);
    CHECK(memcmp(F, snap, sizeof F) == 0);
    /* indefinite */
    fill(36, F, SYMGEN_R(0.0));
    for (i = 0; i < 6; ++i) {
        F[i + 6 * i] = (i == 3) ? SYMGEN_R(-1.0) : SYMGEN_R(1.0);
    }
    memcpy(snap, F, sizeof snap);
    CHECK_ST(symgen_chol6(F), SYMGEN_ERR_FACTOR);
    CHECK(memcmp(F, snap, sizeof F) == 0);
    /* the zero matrix: threshold falls back to tiny, pivot 0 is not > it */
    fill(36, F, SYMGEN_R(0.0));
    CHECK_ST(symgen_chol6(F), SYMGEN_ERR_FACTOR);

    /* the pivot rule: d > REL * trace / 6 */
    {
        symgen_real thr;
        fill(36, F, SYMGEN_R(0.0));
        for (i = 0; i < 5; ++i) {
            F[i + 6 * i] = SYMGEN_R(1.2);
        }
        thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * (SYMGEN_R(6.0) / SYMGEN_R(6.0));
        F[35] = SYMGEN_R(0.1) * thr; /* trace ~ 6, threshold ~ REL */
        CHECK_ST(symgen_chol6(F), SYMGEN_ERR_FACTOR);
        F[35] = SYMGEN_R(10.0) * thr;
        CHECK_ST(symgen_chol6(F), SYMGEN_OK);
        CHECK(near(F[35], SYMGEN_SQRT(SYMGEN_R(10.0) * thr), TOL(1e-20, 1e-9)));
    }

    /* bad inputs */
    memcpy(F, M, sizeof F);
    F[3 + 6 * 1] = nan_value();
    memcpy(snap, F, sizeof snap);
    CHECK_ST(symgen_chol6(F), SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(F, snap, sizeof F) == 0);
    F[3 + 6 * 1] = inf_value();
    CHECK_ST(symgen_chol6(F), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_chol6(NULL), SYMGEN_ERR_NULL);
    memcpy(F, L0, sizeof F);
    fill(6, x, SENTINEL);
    CHECK_ST(symgen_chol6_solve(NULL, b, x), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_chol6_solve(F, NULL, x), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_chol6_solve(F, b, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_chol6_forward(F, NULL, x), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_chol6_backward(F, b, NULL), SYMGEN_ERR_NULL);
    b[2] = nan_value();
    CHECK_ST(symgen_chol6_solve(F, b, x), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_chol6_forward(F, b, x), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_chol6_backward(F, b, x), SYMGEN_ERR_NONFINITE);
    b[2] = SYMGEN_R(0.0);
    F[2 + 6 * 2] = SYMGEN_R(0.0); /* not a factor */
    CHECK_ST(symgen_chol6_solve(F, b, x), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_chol6_forward(F, b, x), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_chol6_backward(F, b, x), SYMGEN_ERR_RANGE);
    F[2 + 6 * 2] = SYMGEN_R(-1.0);
    CHECK_ST(symgen_chol6_solve(F, b, x), SYMGEN_ERR_RANGE);
    F[2 + 6 * 2] = SYMGEN_R(1.0);
    F[4 + 6 * 0] = inf_value();
    CHECK_ST(symgen_chol6_solve(F, b, x), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(6, x, SENTINEL));
}

static void test_task_products(void)
{
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real M[36];
    symgen_real ref[36];
    symgen_real At[6 * SYMGEN_MAX_N];
    symgen_real x[SYMGEN_MAX_N];
    symgen_real xr[SYMGEN_MAX_N];
    symgen_real y[6];
    symgen_real yr[6];
    const int n = (SYMGEN_MAX_N >= 7) ? 7 : SYMGEN_MAX_N;
    int i;
    int j;

    for (j = 0; j < n; ++j) {
        for (i = 0; i < 6; ++i) {
            A[i + 6 * j] = SYMGEN_SIN(SYMGEN_R(0.3) * (symgen_real)(i + 6 * j) + SYMGEN_R(0.1));
            At[j + n * i] = A[i + 6 * j];
        }
        x[j] = SYMGEN_R(0.5) - SYMGEN_R(0.1) * (symgen_real)j;
    }
    for (i = 0; i < 6; ++i) {
        y[i] = SYMGEN_R(1.0) + SYMGEN_R(0.2) * (symgen_real)i;
    }
    CHECK_ST(symgen_aat6(n, A, M), SYMGEN_OK);
    matmul(6, n, 6, A, At, ref);
    CHECK(near_n(36, M, ref, TOL(1e-14, 1e-5)));
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            CHECK(M[i + 6 * j] == M[j + 6 * i]);
        }
    }
    CHECK_ST(symgen_atv6(n, A, y, xr), SYMGEN_OK);
    matmul(n, 6, 1, At, y, ref);
    CHECK(near_n(n, xr, ref, TOL(1e-14, 1e-5)));
    CHECK_ST(symgen_av6(n, A, x, yr), SYMGEN_OK);
    matmul(6, n, 1, A, x, ref);
    CHECK(near_n(6, yr, ref, TOL(1e-14, 1e-5)));

    /* bad inputs */
    fill(36, M, SENTINEL);
    fill(SYMGEN_MAX_N, xr, SENTINEL);
    fill(6, yr, SENTINEL);
    CHECK_ST(symgen_aat6(0, A, M), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_aat6(SYMGEN_MAX_N + 1, A, M), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_atv6(0, A, y, xr), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_av6(SYMGEN_MAX_N + 1, A, x, yr), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_aat6(n, NULL, M), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_atv6(n, A, NULL, xr), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_av6(n, A, x, NULL), SYMGEN_ERR_NULL);
    A[5] = nan_value();
    CHECK_ST(symgen_aat6(n, A, M), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_atv6(n, A, y, xr), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_av6(n, A, x, yr), SYMGEN_ERR_NONFINITE);
    A[5] = SYMGEN_R(0.0);
    x[0] = inf_value();
    CHECK_ST(symgen_av6(n, A, x, yr), SYMGEN_ERR_NONFINITE);
    y[0] = inf_value();
    CHECK_ST(symgen_atv6(n, A, y, xr), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(36, M, SENTINEL));
    CHECK(all_eq(SYMGEN_MAX_N, xr, SENTINEL));
    CHECK(all_eq(6, yr, SENTINEL));
}

static void test_sigma(void)
{
    const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                               SYMGEN_R(0.5), SYMGEN_R(0.1) };
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real M[36];
    symgen_real Mc[36];
    symgen_real L[36];
    symgen_real sigma = SENTINEL;
    int ns[2];
    int c;
    int i;
    ns[0] = 6;
    ns[1] = (SYMGEN_MAX_N >= 9) ? 9 : 6;
    for (c = 0; c < 2; ++c) {
        const int n = ns[c];
        make_svd_matrix(n, s, A);
        CHECK_ST(symgen_aat6(n, A, M), SYMGEN_OK);
        /* lambda_c = 0 */
        memcpy(L, M, sizeof L);
        CHECK_ST(symgen_chol6(L), SYMGEN_OK);
        CHECK_ST(symgen_sigma_min6(M, L, SYMGEN_R(0.0), &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-10, 2e-3)));
        /* lambda_c = 0.1: M_c = M + 0.01 I, the estimate removes the shift */
        memcpy(Mc, M, sizeof Mc);
        for (i = 0; i < 6; ++i) {
            Mc[i + 6 * i] += SYMGEN_R(0.01);
        }
        memcpy(L, Mc, sizeof L);
        CHECK_ST(symgen_chol6(L), SYMGEN_OK);
        CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(0.01), &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-8, 2e-3)));
    }
    /* a singular A with damping: sigma^2 = max(mu - lambda^2, 0) ~ 0 */
    {
        const symgen_real s0[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                    SYMGEN_R(0.5), SYMGEN_R(0.0) };
        make_svd_matrix(6, s0, A);
        CHECK_ST(symgen_aat6(6, A, M), SYMGEN_OK);
        memcpy(Mc, M, sizeof Mc);
        for (i = 0; i < 6; ++i) {
            Mc[i + 6 * i] += SYMGEN_R(1e-4);
        }
        memcpy(L, Mc, sizeof L);
        CHECK_ST(symgen_chol6(L), SYMGEN_OK);
        CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(1e-4), &sigma), SYMGEN_OK);
        CHECK(sigma < TOL(1e-6, 1e-2));
    }
    /* bad inputs */
    sigma = SENTINEL;
    CHECK_ST(symgen_sigma_min6(NULL, L, SYMGEN_R(0.0), &sigma), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_sigma_min6(Mc, NULL, SYMGEN_R(0.0), &sigma), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(0.0), NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(-1.0), &sigma), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_sigma_min6(Mc, L, nan_value(), &sigma), SYMGEN_ERR_NONFINITE);
    Mc[7] = inf_value();
    CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(0.0), &sigma), SYMGEN_ERR_NONFINITE);
    Mc[7] = SYMGEN_R(0.0);
    L[7] = SYMGEN_R(0.0); /* zero diagonal: not a factor */
    CHECK_ST(symgen_sigma_min6(Mc, L, SYMGEN_R(0.0), &sigma), SYMGEN_ERR_RANGE);
    CHECK(sigma == SENTINEL);
}

/* ======================================================================== kernels: generated vs loops */

/* The generated unrolled kernels (m = 6, src/kernels_unrolled.h) and the loop kernels they
 * replace compute the same operations in the same order: equal bit for bit. */
static void test_kernels_unrolled_vs_loops(void)
{
    static const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                      SYMGEN_R(0.3), SYMGEN_R(0.01) };
    symgen_real A[6 * 6];
    symgen_real M1[36];
    symgen_real M2[36];
    symgen_real L1[36];
    symgen_real L2[36];
    symgen_real r1[6];
    symgen_real r2[6];
    symgen_real b[6];
    symgen_real x1[6];
    symgen_real x2[6];
    symgen_real z[6];
    symgen_real s1;
    symgen_real s2;
    int i;
    int n;
    make_svd_matrix(6, s, A);
    for (i = 0; i < 6; ++i) {
        b[i] = SYMGEN_R(0.3) * (symgen_real)(i + 1) - SYMGEN_R(1.0);
    }
    for (n = 1; n <= 6; ++n) {
        memset(M1, 0, sizeof M1);
        memset(M2, 0, sizeof M2);
        symgen_k_aat(6, n, A, M1);
        symgen_k_aat_loops(6, n, A, M2);
        CHECK(memcmp(M1, M2, sizeof M1) == 0);
        CHECK(symgen_k_dot(6, &A[6 * (n - 1)], b) == symgen_k_dot_loops(6, &A[6 * (n - 1)], b));
        symgen_k_av(6, n, A, b, x1);
        symgen_k_av_loops(6, n, A, b, x2);
        CHECK(memcmp(x1, x2, sizeof x1) == 0);
        symgen_k_av(3, n, A, b, x1);
        symgen_k_av_loops(3, n, A, b, x2);
        CHECK(memcmp(x1, x2, 3 * sizeof x1[0]) == 0);
    }
    symgen_k_aat(6, 6, A, M1);
    for (i = 0; i < 6; ++i) {
        M1[i + 6 * i] += SYMGEN_R(1e-4);
    }
    memset(L1, 0, sizeof L1);
    memset(L2, 0, sizeof L2);
    CHECK_ST(symgen_k_chol(6, M1, L1, r1), SYMGEN_OK);
    CHECK_ST(symgen_k_chol_loops(6, M1, L2, r2), SYMGEN_OK);
    CHECK(memcmp(L1, L2, sizeof L1) == 0 && memcmp(r1, r2, sizeof r1) == 0);
    symgen_k_solve(6, L1, r1, b, x1);
    symgen_k_forward_loops(6, L1, r1, b, z);
    symgen_k_backward_loops(6, L1, r1, z, x2);
    CHECK(memcmp(x1, x2, sizeof x1) == 0);
    CHECK_ST(symgen_k_sigma(6, M1, L1, r1, SYMGEN_R(1e-4), &s1), SYMGEN_OK);
    CHECK_ST(symgen_k_sigma_loops(6, M1, L1, r1, SYMGEN_R(1e-4), &s2), SYMGEN_OK);
    CHECK(s1 == s2);
    /* a failing pivot fails both ways */
    memset(M2, 0, sizeof M2);
    CHECK_ST(symgen_k_chol(6, M2, L1, r1), SYMGEN_ERR_FACTOR);
    CHECK_ST(symgen_k_chol_loops(6, M2, L2, r2), SYMGEN_ERR_FACTOR);
}

void test_linalg(void)
{
    test_vec_helpers();
    test_cholesky();
    test_task_products();
    test_sigma();
    test_kernels_unrolled_vs_loops();
}
