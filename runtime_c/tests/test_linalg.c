/* Linear algebra kernels: the 3x3 product, the Cholesky factor and solves, the task-matrix
 * products, the sigma estimate (m = 6 and a loop-only m), and the generated m = 6 kernels
 * against the loop kernels. */
#include "test_util.h"

static void test_mat3(void)
{
    symgen_real A[9];
    symgen_real B[9];
    symgen_real C[9];
    symgen_real ref[9];
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.2), SYMGEN_R(1.1), A);
    rot_zyx(SYMGEN_R(-0.7), SYMGEN_R(0.4), SYMGEN_R(0.1), B);
    symgen_k_mat3_mul(A, B, C);
    matmul(3, 3, 3, A, B, ref);
    CHECK(near_n(9, C, ref, TOL(1e-15, 1e-6)));
}

/* L0 (m x m): a known lower-triangular factor with positive diagonal, zero upper triangle. */
static void known_factor(int m, symgen_real *L0)
{
    int i;
    int j;
    fill(m * m, L0, SYMGEN_R(0.0));
    for (j = 0; j < m; ++j) {
        L0[j + m * j] = SYMGEN_R(1.0) + SYMGEN_R(0.5) * (symgen_real)j;
        for (i = j + 1; i < m; ++i) {
            L0[i + m * j] = SYMGEN_R(0.1) * (symgen_real)(i - 2 * j) + SYMGEN_R(0.05);
        }
    }
}

/* Lower triangles (with the diagonal) of two m x m matrices within tol. */
static int lower_near(int m, const symgen_real *A, const symgen_real *B, symgen_real tol)
{
    int i;
    int j;
    for (j = 0; j < m; ++j) {
        for (i = j; i < m; ++i) {
            if (!near(A[i + m * j], B[i + m * j], tol)) {
                return 0;
            }
        }
    }
    return 1;
}

/* The factor and solves of M = L0 L0^T for m = 6 (the generated code) and m = 3 (loops). */
static void test_cholesky_m(int m)
{
    symgen_real L0[36];
    symgen_real L0t[36];
    symgen_real M[36];
    symgen_real F[36];
    symgen_real rd[6];
    symgen_real b[6];
    symgen_real x[6];
    symgen_real y[6];
    symgen_real r[6];
    int i;
    int j;

    known_factor(m, L0);
    for (j = 0; j < m; ++j) {
        for (i = 0; i < m; ++i) {
            L0t[i + m * j] = L0[j + m * i];
        }
    }
    matmul(m, m, m, L0, L0t, M);
    fill(36, F, SENTINEL);
    CHECK_ST(symgen_k_chol(m, M, F, rd), SYMGEN_OK);
    CHECK(lower_near(m, F, L0, TOL(1e-14, 1e-5)));
    CHECK(F[0 + m * (m - 1)] == SENTINEL); /* the strict upper triangle is not written */
    for (j = 0; j < m; ++j) {
        CHECK(rd[j] == SYMGEN_R(1.0) / F[j + m * j]);
    }
    /* in place (L = Mc) gives the same factor */
    {
        symgen_real G[36];
        symgen_real rg[6];
        memcpy(G, M, sizeof G);
        CHECK_ST(symgen_k_chol(m, G, G, rg), SYMGEN_OK);
        CHECK(lower_near(m, G, F, TOL(0.0, 0.0)) && memcmp(rg, rd, (size_t)m * sizeof rd[0]) == 0);
    }

    /* solves: M x = b, L y = b, L^T x = y */
    for (i = 0; i < m; ++i) {
        b[i] = SYMGEN_R(1.0) - SYMGEN_R(0.3) * (symgen_real)i;
    }
    symgen_k_solve(m, F, rd, b, x);
    matmul(m, m, 1, M, x, r);
    CHECK(near_n(m, r, b, TOL(1e-13, 1e-4)));
    symgen_k_forward_loops(m, F, rd, b, y);
    matmul(m, m, 1, L0, y, r);
    CHECK(near_n(m, r, b, TOL(1e-13, 1e-5)));
    symgen_k_backward_loops(m, F, rd, y, r);
    CHECK(near_n(m, r, x, TOL(1e-13, 1e-4)));
    /* in-place solve (x aliases b) */
    memcpy(y, b, sizeof y);
    symgen_k_solve(m, F, rd, y, y);
    CHECK(memcmp(y, x, (size_t)m * sizeof x[0]) == 0);

    /* the strict upper triangle of Mc is not read */
    memcpy(F, M, sizeof F);
    F[0 + m * (m - 1)] = nan_value();
    {
        symgen_real G[36];
        symgen_real rg[6];
        CHECK_ST(symgen_k_chol(m, F, G, rg), SYMGEN_OK);
        CHECK(lower_near(m, G, L0, TOL(1e-14, 1e-5)));
    }
}

static void test_cholesky(void)
{
    symgen_real F[36];
    symgen_real L[36];
    symgen_real rd[6];
    int i;
    int j;

    test_cholesky_m(6);
    test_cholesky_m(3);

    /* not positive definite: rank one */
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            F[i + 6 * j] = (symgen_real)(i + 1) * (symgen_real)(j + 1);
        }
    }
    CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_ERR_FACTOR);
    /* indefinite */
    fill(36, F, SYMGEN_R(0.0));
    for (i = 0; i < 6; ++i) {
        F[i + 6 * i] = (i == 3) ? SYMGEN_R(-1.0) : SYMGEN_R(1.0);
    }
    CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_ERR_FACTOR);
    /* the zero matrix: threshold falls back to tiny, pivot 0 is not > it */
    fill(36, F, SYMGEN_R(0.0));
    CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_ERR_FACTOR);
    /* a non-finite off-diagonal entry makes a later pivot fail */
    fill(36, F, SYMGEN_R(0.0));
    for (i = 0; i < 6; ++i) {
        F[i + 6 * i] = SYMGEN_R(1.0);
    }
    F[3 + 6 * 1] = inf_value();
    CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_ERR_FACTOR);

    /* the pivot rule: d > REL * trace / 6 */
    {
        symgen_real thr;
        fill(36, F, SYMGEN_R(0.0));
        for (i = 0; i < 5; ++i) {
            F[i + 6 * i] = SYMGEN_R(1.2);
        }
        thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * (SYMGEN_R(6.0) / SYMGEN_R(6.0));
        F[35] = SYMGEN_R(0.1) * thr; /* trace ~ 6, threshold ~ REL */
        CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_ERR_FACTOR);
        F[35] = SYMGEN_R(10.0) * thr;
        CHECK_ST(symgen_k_chol(6, F, L, rd), SYMGEN_OK);
        CHECK(near(L[35], SYMGEN_SQRT(SYMGEN_R(10.0) * thr), TOL(1e-20, 1e-9)));
    }
}

/* M = A A^T, qdot_k = A_k . y (the DLS step's A^T y), y = A x for an m x n A. */
static void test_task_products_m(int m)
{
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real M[36];
    symgen_real ref[6 * SYMGEN_MAX_N];
    symgen_real At[6 * SYMGEN_MAX_N];
    symgen_real x[SYMGEN_MAX_N];
    symgen_real y[6];
    symgen_real yr[6];
    const int n = (SYMGEN_MAX_N >= 7) ? 7 : SYMGEN_MAX_N;
    int i;
    int j;

    for (j = 0; j < n; ++j) {
        for (i = 0; i < m; ++i) {
            A[i + m * j] = SYMGEN_SIN(SYMGEN_R(0.3) * (symgen_real)(i + 6 * j) + SYMGEN_R(0.1));
            At[j + n * i] = A[i + m * j];
        }
        x[j] = SYMGEN_R(0.5) - SYMGEN_R(0.1) * (symgen_real)j;
    }
    for (i = 0; i < m; ++i) {
        y[i] = SYMGEN_R(1.0) + SYMGEN_R(0.2) * (symgen_real)i;
    }
    symgen_k_aat(m, n, A, M);
    matmul(m, n, m, A, At, ref);
    CHECK(near_n(m * m, M, ref, TOL(1e-14, 1e-5)));
    for (j = 0; j < m; ++j) {
        for (i = 0; i < m; ++i) {
            CHECK(M[i + m * j] == M[j + m * i]);
        }
    }
    matmul(n, m, 1, At, y, ref);
    for (j = 0; j < n; ++j) {
        CHECK(near(symgen_k_dot(m, &A[m * j], y), ref[j], TOL(1e-14, 1e-5)));
    }
    symgen_k_av(m, n, A, x, yr);
    matmul(m, n, 1, A, x, ref);
    CHECK(near_n(m, yr, ref, TOL(1e-14, 1e-5)));
}

static void test_task_products(void)
{
    test_task_products_m(6);
    test_task_products_m(3);
}

static void test_sigma(void)
{
    const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                               SYMGEN_R(0.5), SYMGEN_R(0.1) };
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real M[36];
    symgen_real Mc[36];
    symgen_real L[36];
    symgen_real rd[6];
    symgen_real sigma = SENTINEL;
    int ns[2];
    int c;
    int i;
    ns[0] = 6;
    ns[1] = (SYMGEN_MAX_N >= 9) ? 9 : 6;
    for (c = 0; c < 2; ++c) {
        const int n = ns[c];
        make_svd_matrix(n, s, A);
        symgen_k_aat(6, n, A, M);
        /* lambda_c = 0 */
        CHECK_ST(symgen_k_chol(6, M, L, rd), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, M, L, rd, SYMGEN_R(0.0), &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-10, 2e-3)));
        /* lambda_c = 0.1: M_c = M + 0.01 I, the estimate removes the shift */
        memcpy(Mc, M, sizeof Mc);
        for (i = 0; i < 6; ++i) {
            Mc[i + 6 * i] += SYMGEN_R(0.01);
        }
        CHECK_ST(symgen_k_chol(6, Mc, L, rd), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, Mc, L, rd, SYMGEN_R(0.01), &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-8, 2e-3)));
    }
    /* a singular A with damping: sigma^2 = max(mu - lambda^2, 0) ~ 0 */
    {
        const symgen_real s0[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                    SYMGEN_R(0.5), SYMGEN_R(0.0) };
        make_svd_matrix(6, s0, A);
        symgen_k_aat(6, 6, A, M);
        memcpy(Mc, M, sizeof Mc);
        for (i = 0; i < 6; ++i) {
            Mc[i + 6 * i] += SYMGEN_R(1e-4);
        }
        CHECK_ST(symgen_k_chol(6, Mc, L, rd), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, Mc, L, rd, SYMGEN_R(1e-4), &sigma), SYMGEN_OK);
        CHECK(sigma < TOL(1e-6, 1e-2));
    }
    /* m = 3 (loops): diag(4, 1, 0.25) has sigma = sqrt(0.25) */
    fill(9, Mc, SYMGEN_R(0.0));
    Mc[0] = SYMGEN_R(4.0);
    Mc[4] = SYMGEN_R(1.0);
    Mc[8] = SYMGEN_R(0.25);
    CHECK_ST(symgen_k_chol(3, Mc, L, rd), SYMGEN_OK);
    CHECK_ST(symgen_k_sigma(3, Mc, L, rd, SYMGEN_R(0.0), &sigma), SYMGEN_OK);
    CHECK(near(sigma, SYMGEN_R(0.5), TOL(1e-9, 1e-3))); /* 8 sweeps: error ~ (1/4)^16 */
    /* a non-finite iterate: SYMGEN_ERR_FACTOR, sigma untouched */
    sigma = SENTINEL;
    rd[1] = inf_value();
    CHECK_ST(symgen_k_sigma(3, Mc, L, rd, SYMGEN_R(0.0), &sigma), SYMGEN_ERR_FACTOR);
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
    test_mat3();
    test_cholesky();
    test_task_products();
    test_sigma();
    test_kernels_unrolled_vs_loops();
}
