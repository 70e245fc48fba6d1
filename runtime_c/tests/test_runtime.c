/* Unit tests of the symgen runtime: linear algebra, quaternions, profile, DLS, planner.
 * Plain C99, one executable; prints "N passed, N failed" last and exits 0 on success.
 * Builds in double and with -DSYMGEN_USE_FLOAT (tolerances follow the precision). */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "toy_model.h"

static int g_passed = 0;
static int g_failed = 0;

#define CHECK(cond)                                                                  \
    do {                                                                             \
        if (cond) {                                                                  \
            ++g_passed;                                                              \
        } else {                                                                     \
            ++g_failed;                                                              \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                   \
        }                                                                            \
    } while (0)

#define CHECK_ST(call, expected) CHECK((call) == (expected))

/* tolerance: tight in double, loose in float */
#if SYMGEN_REAL_IS_FLOAT
#define TOL(d, f) SYMGEN_R(f)
#else
#define TOL(d, f) SYMGEN_R(d)
#endif

#define SENTINEL SYMGEN_R(12345.0)

static symgen_real nan_value(void)
{
    volatile symgen_real z = SYMGEN_R(0.0);
    return z / z;
}

static symgen_real inf_value(void)
{
    volatile symgen_real z = SYMGEN_R(0.0);
    return SYMGEN_R(1.0) / z;
}

static int near(symgen_real a, symgen_real b, symgen_real tol)
{
    return SYMGEN_FABS(a - b) <= tol;
}

static int near_n(int n, const symgen_real *a, const symgen_real *b, symgen_real tol)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!near(a[i], b[i], tol)) {
            return 0;
        }
    }
    return 1;
}

static void fill(int n, symgen_real *x, symgen_real v)
{
    int i;
    for (i = 0; i < n; ++i) {
        x[i] = v;
    }
}

static int all_eq(int n, const symgen_real *x, symgen_real v)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] == v)) {
            return 0;
        }
    }
    return 1;
}

/* C = A B for column-major A (r x m), B (m x c). */
static void matmul(int r, int m, int c, const symgen_real *A, const symgen_real *B, symgen_real *C)
{
    int i;
    int j;
    int k;
    for (j = 0; j < c; ++j) {
        for (i = 0; i < r; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < m; ++k) {
                s += A[i + r * k] * B[k + m * j];
            }
            C[i + r * j] = s;
        }
    }
}

/* A deterministic orthogonal n x n matrix (Gram-Schmidt of a fixed full-rank matrix). */
static void orthogonal(int n, int seed, symgen_real *Q)
{
    int i;
    int j;
    int k;
    for (j = 0; j < n; ++j) {
        for (i = 0; i < n; ++i) {
            symgen_real v = SYMGEN_SIN(SYMGEN_R(1.0) + (symgen_real)(i * 7 + j * 3 + seed * 11));
            Q[i + n * j] = v + ((i == j) ? SYMGEN_R(2.0) : SYMGEN_R(0.0));
        }
    }
    for (j = 0; j < n; ++j) {
        symgen_real nrm = SYMGEN_R(0.0);
        for (k = 0; k < j; ++k) {
            symgen_real d = SYMGEN_R(0.0);
            for (i = 0; i < n; ++i) {
                d += Q[i + n * k] * Q[i + n * j];
            }
            for (i = 0; i < n; ++i) {
                Q[i + n * j] -= d * Q[i + n * k];
            }
        }
        for (i = 0; i < n; ++i) {
            nrm += Q[i + n * j] * Q[i + n * j];
        }
        nrm = SYMGEN_SQRT(nrm);
        for (i = 0; i < n; ++i) {
            Q[i + n * j] /= nrm;
        }
    }
}

/* A (6 x n) = U diag(s) V^T[0:6, :] with known singular values s (6). n >= 6. */
static void make_svd_matrix(int n, const symgen_real s[6], symgen_real *A)
{
    symgen_real U[36];
    symgen_real V[SYMGEN_MAX_N * SYMGEN_MAX_N];
    int i;
    int j;
    int k;
    orthogonal(6, 1, U);
    orthogonal(n, 2, V);
    for (j = 0; j < n; ++j) {
        for (i = 0; i < 6; ++i) {
            symgen_real acc = SYMGEN_R(0.0);
            for (k = 0; k < 6; ++k) {
                acc += U[i + 6 * k] * s[k] * V[j + n * k];
            }
            A[i + 6 * j] = acc;
        }
    }
}

static void rot_zyx(symgen_real a, symgen_real b, symgen_real g, symgen_real R[9])
{
    const symgen_real ca = SYMGEN_COS(a);
    const symgen_real sa = SYMGEN_SIN(a);
    const symgen_real cb = SYMGEN_COS(b);
    const symgen_real sb = SYMGEN_SIN(b);
    const symgen_real cg = SYMGEN_COS(g);
    const symgen_real sg = SYMGEN_SIN(g);
    R[0] = ca * cb;
    R[1] = sa * cb;
    R[2] = -sb;
    R[3] = ca * sb * sg - sa * cg;
    R[4] = sa * sb * sg + ca * cg;
    R[5] = cb * sg;
    R[6] = ca * sb * cg + sa * sg;
    R[7] = sa * sb * cg - ca * sg;
    R[8] = cb * cg;
}

/* ======================================================================== linalg */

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

/* ======================================================================== quaternions */

static void test_quat(void)
{
    const symgen_real qi[4] = { SYMGEN_R(0.0), SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real qj[4] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0), SYMGEN_R(0.0) };
    const symgen_real id[4] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real h = SYMGEN_SQRT(SYMGEN_R(0.5));
    const symgen_real qz90[4] = { h, SYMGEN_R(0.0), SYMGEN_R(0.0), h };
    symgen_real q[4];
    symgen_real r[4];
    symgen_real R[9];
    symgen_real Rr[9];
    symgen_real bad[4];
    symgen_real v[3];
    int i;

    /* products */
    CHECK_ST(symgen_quat_mul(qi, qj, q), SYMGEN_OK); /* i j = k */
    CHECK(near(q[0], SYMGEN_R(0.0), TOL(0.0, 0.0)) && near(q[3], SYMGEN_R(1.0), TOL(0.0, 0.0)));
    CHECK_ST(symgen_quat_mul(qj, qi, q), SYMGEN_OK); /* j i = -k */
    CHECK(near(q[3], SYMGEN_R(-1.0), TOL(0.0, 0.0)));
    CHECK_ST(symgen_quat_mul(id, qz90, q), SYMGEN_OK);
    CHECK(near_n(4, q, qz90, TOL(0.0, 0.0)));
    memcpy(q, qz90, sizeof q);
    CHECK_ST(symgen_quat_mul(q, q, q), SYMGEN_OK); /* aliasing: 180 about z */
    CHECK(near(q[0], SYMGEN_R(0.0), TOL(1e-15, 1e-7)) && near(q[3], SYMGEN_R(1.0), TOL(1e-15, 1e-7)));

    /* normalisation */
    bad[0] = SYMGEN_R(2.0);
    bad[1] = SYMGEN_R(0.0);
    bad[2] = SYMGEN_R(0.0);
    bad[3] = SYMGEN_R(0.0);
    CHECK_ST(symgen_quat_normalize(bad, q), SYMGEN_OK);
    CHECK(near_n(4, q, id, TOL(0.0, 0.0)));
    fill(4, r, SENTINEL);
    fill(4, bad, SYMGEN_R(0.0));
    CHECK_ST(symgen_quat_normalize(bad, r), SYMGEN_ERR_RANGE);
    bad[2] = nan_value();
    CHECK_ST(symgen_quat_normalize(bad, r), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_quat_mul(bad, qi, r), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_quat_mul(qi, bad, r), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(4, r, SENTINEL));
    CHECK_ST(symgen_quat_mul(NULL, qi, r), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_mul(qi, qj, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_normalize(NULL, r), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_normalize(qi, NULL), SYMGEN_ERR_NULL);

    /* exponential increment */
    v[0] = SYMGEN_R(0.0);
    v[1] = SYMGEN_R(0.0);
    v[2] = SYMGEN_PI / SYMGEN_R(2.0);
    CHECK_ST(symgen_quat_exp_increment(v, q), SYMGEN_OK);
    CHECK(near_n(4, q, qz90, TOL(1e-15, 1e-7)));
    v[0] = SYMGEN_R(2e-9);
    v[1] = SYMGEN_R(-4e-9);
    v[2] = SYMGEN_R(0.0);
    CHECK_ST(symgen_quat_exp_increment(v, q), SYMGEN_OK); /* first-order branch, exact */
    CHECK(q[0] == SYMGEN_R(1.0) && q[1] == v[0] / SYMGEN_R(2.0) && q[2] == v[1] / SYMGEN_R(2.0)
          && q[3] == SYMGEN_R(0.0));
    fill(3, v, SYMGEN_R(0.0));
    CHECK_ST(symgen_quat_exp_increment(v, q), SYMGEN_OK);
    CHECK(near_n(4, q, id, TOL(0.0, 0.0)));
    fill(4, r, SENTINEL);
    v[1] = inf_value();
    CHECK_ST(symgen_quat_exp_increment(v, r), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(4, r, SENTINEL));
    CHECK_ST(symgen_quat_exp_increment(NULL, r), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_exp_increment(qi, NULL), SYMGEN_ERR_NULL);

    /* derivative: 1/2 [0; w] * q */
    v[0] = SYMGEN_R(0.0);
    v[1] = SYMGEN_R(0.0);
    v[2] = SYMGEN_R(2.0);
    CHECK_ST(symgen_quat_derivative(v, id, q), SYMGEN_OK);
    CHECK(q[0] == SYMGEN_R(0.0) && q[3] == SYMGEN_R(1.0));
    fill(4, r, SENTINEL);
    v[0] = nan_value();
    CHECK_ST(symgen_quat_derivative(v, id, r), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_quat_derivative(NULL, id, r), SYMGEN_ERR_NULL);
    CHECK(all_eq(4, r, SENTINEL));

    /* rotation matrix */
    CHECK_ST(symgen_quat_to_matrix(qz90, R), SYMGEN_OK);
    rot_zyx(SYMGEN_PI / SYMGEN_R(2.0), SYMGEN_R(0.0), SYMGEN_R(0.0), Rr);
    CHECK(near_n(9, R, Rr, TOL(1e-15, 1e-6)));
    memcpy(q, qz90, sizeof q);
    for (i = 0; i < 4; ++i) {
        q[i] *= SYMGEN_R(1.0) + SYMGEN_R(4e-7); /* within 1e-6: accepted, normalised first */
    }
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_OK);
    CHECK(near_n(9, R, Rr, TOL(1e-15, 1e-6)));
    fill(9, R, SENTINEL);
    q[0] = qz90[0] * (SYMGEN_R(1.0) + SYMGEN_R(1e-5)) * SYMGEN_R(1.0);
    q[3] = qz90[3] * (SYMGEN_R(1.0) + SYMGEN_R(1e-5));
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_ERR_RANGE);
    q[3] = nan_value();
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(9, R, SENTINEL));
    CHECK_ST(symgen_quat_to_matrix(NULL, R), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_to_matrix(qz90, NULL), SYMGEN_ERR_NULL);
}

static void test_rotations(void)
{
    symgen_real u[3];
    symgen_real R[9];
    symgen_real R0[9];
    symgen_real Rf[9];
    symgen_real Q[9];
    symgen_real e[3];
    symgen_real phi = SENTINEL;
    symgen_real q[4];
    symgen_real nu;
    int i;

    /* Rot(u, angle) equals R(q) of the same rotation */
    u[0] = SYMGEN_R(1.0);
    u[1] = SYMGEN_R(-2.0);
    u[2] = SYMGEN_R(0.5);
    nu = SYMGEN_SQRT(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (i = 0; i < 3; ++i) {
        u[i] /= nu;
    }
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_R(0.7), R), SYMGEN_OK);
    q[0] = SYMGEN_COS(SYMGEN_R(0.35));
    for (i = 0; i < 3; ++i) {
        q[1 + i] = SYMGEN_SIN(SYMGEN_R(0.35)) * u[i];
    }
    CHECK_ST(symgen_quat_to_matrix(q, Q), SYMGEN_OK);
    CHECK(near_n(9, R, Q, TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_rotation_check(R), SYMGEN_OK);

    /* axis-angle of Rf R0^T recovers (u, phi) */
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.4), SYMGEN_R(2.9), R0);
    CHECK_ST(symgen_mat3_mul(R, R0, Rf), SYMGEN_OK);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(near_n(3, e, u, TOL(1e-14, 1e-5)) && near(phi, SYMGEN_R(0.7), TOL(1e-14, 1e-5)));
    /* beyond 90 degrees, exact up to 180 */
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_R(2.8), R), SYMGEN_OK);
    CHECK_ST(symgen_mat3_mul(R, R0, Rf), SYMGEN_OK);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(near_n(3, e, u, TOL(1e-13, 1e-4)) && near(phi, SYMGEN_R(2.8), TOL(1e-14, 1e-5)));
    /* null rotation: phi = 0, u = x */
    CHECK_ST(symgen_axis_angle(R0, R0, e, &phi), SYMGEN_OK);
    CHECK(phi == SYMGEN_R(0.0) && e[0] == SYMGEN_R(1.0) && e[1] == SYMGEN_R(0.0) && e[2] == SYMGEN_R(0.0));
    /* half turn: phi = pi exactly, u up to sign (largest diagonal entry positive) */
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_PI, R), SYMGEN_OK);
    CHECK_ST(symgen_mat3_mul(R, R0, Rf), SYMGEN_OK);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(phi == SYMGEN_PI);
    CHECK(near(e[0], -u[0], TOL(1e-7, 1e-3)) && near(e[1], -u[1], TOL(1e-7, 1e-3))
          && near(e[2], -u[2], TOL(1e-7, 1e-3))); /* u_1 is the largest |.|, negative */    {
        /* exact half turn about z */
        symgen_real I3[9] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0),
                              SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
        symgen_real Rz[9] = { SYMGEN_R(-1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(-1.0),
                              SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
        CHECK_ST(symgen_axis_angle(I3, Rz, e, &phi), SYMGEN_OK);
        CHECK(phi == SYMGEN_PI && e[0] == SYMGEN_R(0.0) && e[1] == SYMGEN_R(0.0) && e[2] == SYMGEN_R(1.0));
    }

    /* Z-Y-X Euler angles */
    rot_zyx(SYMGEN_R(0.5), SYMGEN_R(-0.3), SYMGEN_R(2.0), R);
    CHECK_ST(symgen_euler_zyx_from_matrix(R, e), SYMGEN_OK);
    CHECK(near(e[0], SYMGEN_R(0.5), TOL(1e-15, 1e-6)) && near(e[1], SYMGEN_R(-0.3), TOL(1e-15, 1e-6))
          && near(e[2], SYMGEN_R(2.0), TOL(1e-15, 1e-6)));

    /* bad inputs */
    fill(9, Q, SENTINEL);
    fill(3, e, SENTINEL);
    phi = SENTINEL;
    u[0] = SYMGEN_R(2.0);
    u[1] = SYMGEN_R(0.0);
    u[2] = SYMGEN_R(0.0);
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_R(0.1), Q), SYMGEN_ERR_RANGE);
    u[0] = SYMGEN_R(1.0) + SYMGEN_R(2e-6);
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_R(0.1), Q), SYMGEN_ERR_RANGE);
    u[0] = SYMGEN_R(1.0);
    CHECK_ST(symgen_rot_axis_angle(u, nan_value(), Q), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rot_axis_angle(u, inf_value(), Q), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rot_axis_angle(NULL, SYMGEN_R(0.1), Q), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_axis_angle(u, SYMGEN_R(0.1), NULL), SYMGEN_ERR_NULL);
    CHECK(all_eq(9, Q, SENTINEL));
    R0[4] = nan_value();
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_axis_angle(Rf, R0, e, &phi), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_axis_angle(NULL, Rf, e, &phi), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_axis_angle(Rf, Rf, e, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_euler_zyx_from_matrix(R0, e), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_euler_zyx_from_matrix(NULL, e), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_euler_zyx_from_matrix(Rf, NULL), SYMGEN_ERR_NULL);
    CHECK(all_eq(3, e, SENTINEL) && phi == SENTINEL);
    /* rotation check */
    CHECK_ST(symgen_rotation_check(R0), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rotation_check(NULL), SYMGEN_ERR_NULL);
    rot_zyx(SYMGEN_R(0.5), SYMGEN_R(-0.3), SYMGEN_R(2.0), R);
    R[0] += SYMGEN_R(1e-5);
    CHECK_ST(symgen_rotation_check(R), SYMGEN_ERR_RANGE);
    rot_zyx(SYMGEN_R(0.5), SYMGEN_R(-0.3), SYMGEN_R(2.0), R);
    for (i = 0; i < 3; ++i) {
        R[6 + i] = -R[6 + i]; /* a reflection */
    }
    CHECK_ST(symgen_rotation_check(R), SYMGEN_ERR_RANGE);
}

/* ======================================================================== profile */

static void test_profile(void)
{
    const symgen_real t_f = SYMGEN_R(20.0);
    const symgen_real t_s = SYMGEN_R(5.0);
    const symgen_real v = SYMGEN_R(1.0) / SYMGEN_R(15.0);
    const symgen_real a = v / SYMGEN_R(5.0);
    symgen_real s = SENTINEL;
    symgen_real sd = SENTINEL;
    symgen_real sum = SYMGEN_R(0.0);
    int k;

    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(-1.0), &s, &sd), SYMGEN_OK);
    CHECK(s == SYMGEN_R(0.0) && sd == SYMGEN_R(0.0));
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(0.0), &s, &sd), SYMGEN_OK);
    CHECK(s == SYMGEN_R(0.0) && sd == SYMGEN_R(0.0));
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(2.0), &s, &sd), SYMGEN_OK);
    CHECK(near(s, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)) && near(sd, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)));
    CHECK_ST(symgen_profile_eval(t_f, t_s, t_s, &s, &sd), SYMGEN_OK); /* ramp end */
    CHECK(near(s, v * t_s / SYMGEN_R(2.0), TOL(1e-16, 1e-7)) && sd == v);
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(10.0), &s, &sd), SYMGEN_OK);
    CHECK(near(s, SYMGEN_R(0.5), TOL(1e-15, 1e-7)) && sd == v);
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(15.0), &s, &sd), SYMGEN_OK);
    CHECK(near(s, SYMGEN_R(1.0) - v * t_s / SYMGEN_R(2.0), TOL(1e-15, 1e-7)) && sd == v);
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(18.0), &s, &sd), SYMGEN_OK);
    CHECK(near(s, SYMGEN_R(1.0) - a * SYMGEN_R(2.0), TOL(1e-15, 1e-7)) && near(sd, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)));
    CHECK_ST(symgen_profile_eval(t_f, t_s, t_f, &s, &sd), SYMGEN_OK);
    CHECK(s == SYMGEN_R(1.0) && sd == SYMGEN_R(0.0));
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(100.0), &s, &sd), SYMGEN_OK);
    CHECK(s == SYMGEN_R(1.0) && sd == SYMGEN_R(0.0));
    /* symmetric triangle (t_s = t_f / 2) */
    CHECK_ST(symgen_profile_eval(SYMGEN_R(2.0), SYMGEN_R(1.0), SYMGEN_R(1.0), &s, &sd), SYMGEN_OK);
    CHECK(near(s, SYMGEN_R(0.5), TOL(1e-16, 1e-7)) && near(sd, SYMGEN_R(1.0), TOL(1e-16, 1e-7)));
    /* continuity and the integral of sdot */
    {
        int all_ok = 1;
        symgen_real s_prev = SYMGEN_R(0.0);
        for (k = 0; k < 2000; ++k) {
            symgen_real t = (symgen_real)k * SYMGEN_R(0.01) + SYMGEN_R(0.005);
            if ((symgen_profile_eval(t_f, t_s, t, &s, &sd) != SYMGEN_OK) || (s < s_prev)
                || (s - s_prev > SYMGEN_R(0.01) * v + TOL(1e-15, 1e-6))) {
                all_ok = 0; /* monotone, and no jump larger than v dt */
            }
            s_prev = s;
            sum += sd * SYMGEN_R(0.01);
        }
        CHECK(all_ok);
    }
    CHECK(near(sum, SYMGEN_R(1.0), TOL(1e-12, 1e-4)));
    CHECK_ST(symgen_profile_check(t_f, t_s), SYMGEN_OK);

    /* bad inputs */
    s = SENTINEL;
    sd = SENTINEL;
    CHECK_ST(symgen_profile_eval(t_f, SYMGEN_R(0.0), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_eval(t_f, SYMGEN_R(-1.0), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_eval(t_f, SYMGEN_R(10.5), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_eval(SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_eval(SYMGEN_R(-2.0), SYMGEN_R(-1.0), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_eval(nan_value(), t_s, SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(inf_value(), t_s, SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(t_f, nan_value(), SYMGEN_R(1.0), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(t_f, t_s, nan_value(), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(t_f, t_s, inf_value(), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(t_f, t_s, -inf_value(), &s, &sd), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(1.0), NULL, &sd), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_profile_eval(t_f, t_s, SYMGEN_R(1.0), &s, NULL), SYMGEN_ERR_NULL);
    CHECK(s == SENTINEL && sd == SENTINEL);
    CHECK_ST(symgen_profile_check(t_f, SYMGEN_R(0.0)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(nan_value(), t_s), SYMGEN_ERR_NONFINITE);
}

/* ======================================================================== DLS */

static symgen_dls_options_t dls_opt(int damping, symgen_real lambda, symgen_real eps, symgen_real lmax)
{
    symgen_dls_options_t o;
    o.damping = damping;
    o.lambda = lambda;
    o.epsilon = eps;
    o.lambda_max = lmax;
    return o;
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

static void test_dls(void)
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
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_OK);
    CHECK(rep.lambda == SYMGEN_R(0.05) && near(rep.sigma, SYMGEN_R(0.2), TOL(1e-9, 1e-3))
          && rep.singular_region == 0);
    CHECK(dls_residual(n, A, b, q, SYMGEN_R(0.05)) < TOL(1e-13, 1e-5));
    /* none: exact */
    o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_OK);
    matmul(6, n, 1, A, q, Aq);
    CHECK(near_n(6, Aq, b, TOL(1e-13, 1e-5)) && rep.lambda == SYMGEN_R(0.0) && rep.singular_region == 0);
    /* adaptive far from singular: lambda = 0 */
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.05));
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_OK);
    matmul(6, n, 1, A, q, Aq);
    CHECK(near_n(6, Aq, b, TOL(1e-13, 1e-5)) && rep.lambda == SYMGEN_R(0.0));

    /* near-singular, sigma = eps / 2: adaptive lambda = lambda_max sqrt(3/4) */
    make_svd_matrix(n, s_near, A);
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(0.01), SYMGEN_R(0.05));
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_OK);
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
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_ERR_SINGULAR);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.singular_region == 1 && rep.sigma < SYMGEN_R(0.01)
          && rep.lambda == SYMGEN_R(0.0));

    /* exactly singular */
    make_svd_matrix(6, s_sing, A);
    o = dls_opt(SYMGEN_DAMPING_NONE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    rep = rep0;
    CHECK_ST(symgen_dls_solve(6, A, b, &o, q, &rep), SYMGEN_ERR_SINGULAR);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.singular_region == 1 && rep.sigma < TOL(1e-6, 1e-2));
    o = dls_opt(SYMGEN_DAMPING_ADAPTIVE, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.05));
    CHECK_ST(symgen_dls_solve(6, A, b, &o, q, &rep), SYMGEN_OK);
    CHECK(near(rep.lambda, SYMGEN_R(0.05), TOL(1e-6, 1e-3)) && rep.singular_region == 1);
    CHECK(dls_residual(6, A, b, q, rep.lambda) < TOL(1e-12, 1e-4));
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    CHECK_ST(symgen_dls_solve(6, A, b, &o, q, &rep), SYMGEN_OK);
    CHECK(rep.singular_region == 1 && rep.lambda == SYMGEN_R(0.01));
    /* undamped "constant" on a singular matrix: the factor fails */
    fill(SYMGEN_MAX_N, q, SENTINEL);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.0), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    fill(36, A, SYMGEN_R(0.0)); /* A = 0: M = 0 */
    rep = rep0;
    CHECK_ST(symgen_dls_solve(6, A, b, &o, q, &rep), SYMGEN_ERR_FACTOR);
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

    /* bad inputs to the solve: nothing written */
    make_svd_matrix(n, s_ok, A);
    o = dls_opt(SYMGEN_DAMPING_CONSTANT, SYMGEN_R(0.01), SYMGEN_R(1e-3), SYMGEN_R(0.0));
    fill(SYMGEN_MAX_N, q, SENTINEL);
    rep = rep0;
    CHECK_ST(symgen_dls_solve(0, A, b, &o, q, &rep), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_dls_solve(SYMGEN_MAX_N + 1, A, b, &o, q, &rep), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_dls_solve(n, NULL, b, &o, q, &rep), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_dls_solve(n, A, NULL, &o, q, &rep), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_dls_solve(n, A, b, NULL, q, &rep), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_dls_solve(n, A, b, &o, NULL, &rep), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, NULL), SYMGEN_ERR_NULL);
    o.damping = 9;
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_ERR_MODE);
    o.damping = SYMGEN_DAMPING_CONSTANT;
    A[3] = nan_value();
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_ERR_NONFINITE);
    A[3] = SYMGEN_R(0.0);
    b[5] = inf_value();
    CHECK_ST(symgen_dls_solve(n, A, b, &o, q, &rep), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(SYMGEN_MAX_N, q, SENTINEL) && rep.lambda == SENTINEL && rep.sigma == SENTINEL
          && rep.singular_region == 77);
}

/* ======================================================================== planner */

static symgen_config_t base_config(int mode)
{
    symgen_config_t c;
    symgen_real R[9];
    int i;
    memset(&c, 0, sizeof c);
    c.mode = mode;
    c.damping = SYMGEN_DAMPING_CONSTANT;
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    c.dt = SYMGEN_R(0.01);
    c.t_f = SYMGEN_R(4.0);
    c.t_s = SYMGEN_R(1.0);
    c.lambda = SYMGEN_R(0.001);
    c.epsilon = SYMGEN_R(1e-3);
    c.lambda_max = SYMGEN_R(0.0);
    c.feedback_gain = SYMGEN_R(0.0);
    /* toy start (theta0 below): p_e0 = [0.9, 0.1, 0.5], R_e0 = I */
    c.p_target[0] = SYMGEN_R(1.0);
    c.p_target[1] = SYMGEN_R(0.05);
    c.p_target[2] = SYMGEN_R(0.45);
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.2), SYMGEN_R(0.25), R);
    for (i = 0; i < 9; ++i) {
        c.R_target[i] = R[i];
    }
    c.quat_base_target[0] = SYMGEN_R(1.0);
    return c;
}

static const symgen_real THETA0[7] = { SYMGEN_R(0.1), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0),
                                       SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
static const symgen_real QUAT0[4] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };

/* Two planners with the same STATE: every byte before the scratch area (symgen_planner.h:
 * a failed step leaves theta, quat, k, the path and the config unchanged, while the
 * scratch area is undefined after any step). */
static int same_state(const symgen_planner_t *a, const symgen_planner_t *b)
{
    return memcmp(a, b, offsetof(symgen_planner_t, scratch)) == 0;
}

/* Run to the end; returns the status that stopped the run (SYMGEN_ERR_DONE when complete). */
static symgen_status_t run_all(symgen_planner_t *pl, symgen_step_info_t *last_ok, int32_t *steps)
{
    symgen_step_info_t info;
    symgen_status_t st = SYMGEN_OK;
    int32_t k = 0;
    while (k < 100000) {
        st = symgen_planner_step(pl, &info);
        if (st != SYMGEN_OK) {
            break;
        }
        if (last_ok != NULL) {
            *last_ok = info;
        }
        ++k;
    }
    *steps = k;
    return st;
}

/* Every init failure leaves the planner byte-for-byte unchanged. */
static void expect_init_fail(const symgen_model_t *model, const symgen_config_t *c, const symgen_real *theta0,
                             const symgen_real *quat0, symgen_status_t expected, int line)
{
    symgen_planner_t pl;
    symgen_planner_t snap;
    symgen_status_t st;
    memset(&pl, 0xA5, sizeof pl);
    memcpy(&snap, &pl, sizeof pl);
    st = symgen_planner_init(&pl, model, c, theta0, quat0);
    if ((st != expected) || (memcmp(&pl, &snap, sizeof pl) != 0)) {
        ++g_failed;
        printf("FAIL %s:%d: init returned %d, expected %d (or planner modified)\n", __FILE__, line, (int)st,
               (int)expected);
    } else {
        ++g_passed;
    }
}

#define INIT_FAIL(model, c, th, q, expected) expect_init_fail((model), (c), (th), (q), (expected), __LINE__)

static void test_planner_init_validation(void)
{
    symgen_config_t c0 = base_config(1);
    symgen_config_t c;
    symgen_model_t m;
    symgen_real th[SYMGEN_MAX_N];
    symgen_real q[4];
    symgen_real lo[6];
    symgen_real hi[6];
    symgen_real rl[6];
    symgen_planner_t pl;
    int i;

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, QUAT0), SYMGEN_OK);

    /* NULL */
    INIT_FAIL(&toy_model, &c0, THETA0, NULL, SYMGEN_ERR_NULL);
    INIT_FAIL(&toy_model, &c0, NULL, QUAT0, SYMGEN_ERR_NULL);
    INIT_FAIL(&toy_model, NULL, THETA0, QUAT0, SYMGEN_ERR_NULL);
    INIT_FAIL(NULL, &c0, THETA0, QUAT0, SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_init(NULL, &toy_model, &c0, THETA0, QUAT0), SYMGEN_ERR_NULL);
    m = toy_model;
    m.eval_terms = NULL;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NULL);
    m = toy_model;
    m.lower = NULL;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NULL);
    m = toy_model;
    m.upper = NULL;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NULL);
    m = toy_model;
    m.rate_limit = NULL;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NULL);
    /* model n */
    m = toy_model;
    m.n = 0;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    m.n = SYMGEN_MAX_N + 1;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    m.n = -3;
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    /* modes */
    c = c0;
    c.mode = 0;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    c.mode = 6;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    c = c0;
    c.damping = 0;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    c.damping = 4;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    c = c0;
    c.integrator = 0;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    c.integrator = 3;
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_MODE);
    /* NaN / Inf in every real of the config */
    {
        symgen_real *fields[7];
        int f;
        for (f = 0; f < 7; ++f) {
            c = c0;
            fields[0] = &c.dt;
            fields[1] = &c.t_f;
            fields[2] = &c.t_s;
            fields[3] = &c.lambda;
            fields[4] = &c.epsilon;
            fields[5] = &c.lambda_max;
            fields[6] = &c.feedback_gain;
            *fields[f] = nan_value();
            INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
            *fields[f] = inf_value();
            INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
        }
        for (i = 0; i < 3; ++i) {
            c = c0;
            c.p_target[i] = nan_value();
            INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
        }
        for (i = 0; i < 9; ++i) {
            c = c0;
            c.R_target[i] = inf_value();
            INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
        }
        for (i = 0; i < 4; ++i) {
            c = c0;
            c.quat_base_target[i] = nan_value();
            INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
        }
    }
    for (i = 0; i < 6; ++i) {
        memcpy(th, THETA0, 6 * sizeof th[0]);
        th[i] = nan_value();
        INIT_FAIL(&toy_model, &c0, th, QUAT0, SYMGEN_ERR_NONFINITE);
    }
    for (i = 0; i < 4; ++i) {
        memcpy(q, QUAT0, sizeof q);
        q[i] = inf_value();
        INIT_FAIL(&toy_model, &c0, THETA0, q, SYMGEN_ERR_NONFINITE);
    }
    /* model limits */
    for (i = 0; i < 6; ++i) {
        lo[i] = SYMGEN_R(-1.0);
        hi[i] = SYMGEN_R(1.0);
        rl[i] = SYMGEN_R(1.0);
    }
    m = toy_model;
    m.lower = lo;
    m.upper = hi;
    m.rate_limit = rl;
    CHECK_ST(symgen_planner_init(&pl, &m, &c0, THETA0, QUAT0), SYMGEN_OK);
    lo[2] = nan_value();
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
    lo[2] = SYMGEN_R(1.0); /* lower == upper */
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    lo[2] = SYMGEN_R(-1.0);
    hi[4] = inf_value();
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
    hi[4] = SYMGEN_R(1.0);
    rl[5] = SYMGEN_R(0.0);
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    rl[5] = SYMGEN_R(-1.0);
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    rl[5] = nan_value();
    INIT_FAIL(&m, &c0, THETA0, QUAT0, SYMGEN_ERR_NONFINITE);
    rl[5] = SYMGEN_R(1.0);
    /* theta0 outside the limits */
    memcpy(th, THETA0, 6 * sizeof th[0]);
    th[3] = SYMGEN_R(1.5);
    INIT_FAIL(&m, &c0, th, QUAT0, SYMGEN_ERR_RANGE);
    th[3] = SYMGEN_R(-1.5);
    INIT_FAIL(&m, &c0, th, QUAT0, SYMGEN_ERR_RANGE);
    th[3] = SYMGEN_R(1.0); /* on the limit: accepted */
    CHECK_ST(symgen_planner_init(&pl, &m, &c0, th, QUAT0), SYMGEN_OK);

    /* ranges */
    c = c0;
    c.dt = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.dt = SYMGEN_R(-0.01);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.dt = SYMGEN_R(0.03); /* 4 / 0.03 is not whole */
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.dt = SYMGEN_R(5.0); /* N = round(0.8) = 1 but 5 != 4 */
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.dt = SYMGEN_R(100.0); /* N = 0 */
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.dt = SYMGEN_R(1e-12); /* too many steps */
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    c.t_f = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.t_f = SYMGEN_R(-4.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    c.t_s = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.t_s = SYMGEN_R(2.01);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.t_s = SYMGEN_R(2.0); /* t_f / 2: accepted */
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    c = c0;
    c.lambda = SYMGEN_R(-0.1);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.lambda = SYMGEN_R(1.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    c.epsilon = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    c.damping = SYMGEN_DAMPING_ADAPTIVE;
    c.lambda_max = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c.lambda_max = SYMGEN_R(1.5);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    c.feedback_gain = SYMGEN_R(-1.0);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    /* quaternions off by more than 1e-6 */
    memcpy(q, QUAT0, sizeof q);
    q[0] = SYMGEN_R(1.0) + SYMGEN_R(2e-6);
    INIT_FAIL(&toy_model, &c0, THETA0, q, SYMGEN_ERR_RANGE);
    q[0] = SYMGEN_R(0.0);
    INIT_FAIL(&toy_model, &c0, THETA0, q, SYMGEN_ERR_RANGE);
    q[0] = SYMGEN_R(1.0) + SYMGEN_R(5e-7); /* within the tolerance */
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, q), SYMGEN_OK);
    CHECK(pl.quat[0] == q[0]); /* kept as given */
    c = c0;
    c.quat_base_target[0] = SYMGEN_R(0.5);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    /* R_target not a rotation */
    c = c0;
    c.R_target[0] += SYMGEN_R(1e-4);
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    c = c0;
    for (i = 0; i < 3; ++i) {
        c.R_target[i] = -c.R_target[i];
    }
    INIT_FAIL(&toy_model, &c, THETA0, QUAT0, SYMGEN_ERR_RANGE);
    /* the model fails at the start */
    INIT_FAIL(&toy_fail_model, &c0, THETA0, QUAT0, SYMGEN_ERR_MODEL);
    INIT_FAIL(&toy_nan_model, &c0, THETA0, QUAT0, SYMGEN_ERR_MODEL);

    /* re-init failure keeps a valid planner intact */
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, QUAT0), SYMGEN_OK);
    {
        symgen_planner_t snap = pl;
        c = c0;
        c.mode = 9;
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_MODE);
        CHECK(memcmp(&pl, &snap, sizeof pl) == 0);
    }
}

static void test_planner_api_validation(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_planner_t snap;
    symgen_step_info_t info;
    symgen_step_info_t info_snap;
    symgen_real th[SYMGEN_MAX_N];
    symgen_real q[4];
    symgen_real pd[3];
    int32_t k = -1;
    int32_t n = -1;

    /* not initialised */
    memset(&pl, 0, sizeof pl);
    memset(&info, 0x5A, sizeof info);
    memcpy(&info_snap, &info, sizeof info);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_observe(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_get_state(&pl, th, q, &k), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_path(&pl, SYMGEN_R(0.0), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&info, &info_snap, sizeof info) == 0 && k == -1 && n == -1);

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(NULL, &info), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_step(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_observe(NULL, &info), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_observe(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_get_state(NULL, th, q, &k), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_get_state(&pl, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_steps_total(NULL, &n), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_steps_total(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(NULL, SYMGEN_R(0.0), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(&pl, SYMGEN_R(0.0), NULL, NULL, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(&pl, nan_value(), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(&pl, &snap, sizeof pl) == 0 && memcmp(&info, &info_snap, sizeof info) == 0);
    CHECK(k == -1 && n == -1);

    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_OK);
    CHECK(n == 400);
    CHECK_ST(symgen_planner_get_state(&pl, th, q, &k), SYMGEN_OK);
    CHECK(k == 0 && th[0] == THETA0[0] && q[0] == SYMGEN_R(1.0));
    k = -1;
    CHECK_ST(symgen_planner_get_state(&pl, NULL, NULL, &k), SYMGEN_OK);
    CHECK(k == 0);

    /* a scribbled planner is refused */
    pl.k = pl.n_steps + 1;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    pl = snap;
    pl.magic = 0;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    pl = snap;
    pl.n = 5;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&info, &info_snap, sizeof info) == 0);

    /* symgen_model_eval */
    {
        symgen_terms_t t;
        symgen_terms_t tsnap;
        symgen_model_t m = toy_model;
        memset(&t, 0x33, sizeof t);
        memcpy(&tsnap, &t, sizeof t);
        CHECK_ST(symgen_model_eval(NULL, QUAT0, THETA0, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, NULL, THETA0, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, NULL, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, THETA0, NULL), SYMGEN_ERR_NULL);
        m.eval_terms = NULL;
        CHECK_ST(symgen_model_eval(&m, QUAT0, THETA0, &t), SYMGEN_ERR_NULL);
        m = toy_model;
        m.n = 0;
        CHECK_ST(symgen_model_eval(&m, QUAT0, THETA0, &t), SYMGEN_ERR_RANGE);
        q[0] = nan_value();
        CHECK_ST(symgen_model_eval(&toy_model, q, THETA0, &t), SYMGEN_ERR_NONFINITE);
        CHECK_ST(symgen_model_eval(&toy_fail_model, QUAT0, THETA0, &t), SYMGEN_ERR_MODEL);
        CHECK_ST(symgen_model_eval(&toy_nan_model, QUAT0, THETA0, &t), SYMGEN_ERR_MODEL);
        CHECK(memcmp(&t, &tsnap, sizeof t) == 0);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, THETA0, &t), SYMGEN_OK);
        CHECK(near(t.p_e[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && t.R_e[0] == SYMGEN_R(1.0));
    }
}

static void test_planner_mode1(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_step_info_t info;
    symgen_step_info_t first;
    symgen_step_info_t obs;
    symgen_real vd[3];
    symgen_real wd[3];
    symgen_real snap_theta[SYMGEN_MAX_N];
    int32_t steps = 0;
    int32_t n = 0;
    symgen_status_t st;
    int i;

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    /* the path at t = 0 is the start, at t_f the target */
    CHECK(near(pl.p0[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && pl.R0e[0] == SYMGEN_R(1.0));
    CHECK(pl.phi_e > SYMGEN_R(0.0) && pl.phi_b == SYMGEN_R(0.0));
    {
        symgen_real pd[3];
        symgen_real Rd[9];
        CHECK_ST(symgen_planner_path(&pl, c.t_f, pd, Rd, vd, wd, NULL), SYMGEN_OK);
        CHECK(near_n(3, pd, c.p_target, TOL(1e-15, 1e-6)) && near_n(9, Rd, c.R_target, TOL(1e-15, 1e-6)));
        CHECK(vd[0] == SYMGEN_R(0.0) && wd[2] == SYMGEN_R(0.0));
    }

    /* step 0: sdot = 0, so qdot = 0 and the state does not move */
    CHECK_ST(symgen_planner_step(&pl, &first), SYMGEN_OK);
    CHECK(first.k == 0 && first.t == SYMGEN_R(0.0) && all_eq(6, first.qdot, SYMGEN_R(0.0)));
    CHECK(near_n(3, first.p_d, first.p_e, TOL(1e-15, 1e-6)) && near_n(9, first.R_d, first.R_e, TOL(1e-15, 1e-6)));
    CHECK(first.sigma >= SYMGEN_R(0.9512) && first.sigma < SYMGEN_R(1.06) && first.lambda == c.lambda && first.singular_region == 0);
    CHECK(pl.k == 1);

    /* a middle step: b = [v_d; w_d], A qdot ~ b */
    for (i = 0; i < 150; ++i) {
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    }
    CHECK(info.k == 150 && near(info.t, SYMGEN_R(1.5), TOL(1e-14, 1e-6)));
    CHECK_ST(symgen_planner_path(&pl, info.t, NULL, NULL, vd, wd, NULL), SYMGEN_OK);
    CHECK(near_n(3, info.b, vd, TOL(0.0, 0.0)) && near_n(3, &info.b[3], wd, TOL(0.0, 0.0)));
    CHECK(near_n(6, info.Aqdot, info.b, TOL(1e-5, 1e-4)));
    CHECK(pl.quat[1] != SYMGEN_R(0.0) || pl.quat[2] != SYMGEN_R(0.0)); /* base floats in mode 1 */

    st = run_all(&pl, &info, &steps);
    CHECK(st == SYMGEN_ERR_DONE);
    CHECK(steps == 400 - 151 && pl.k == 400);
    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_OK);
    CHECK(n == 400);
    /* after the last step: DONE, info untouched */
    memcpy(snap_theta, pl.theta, sizeof snap_theta);
    memset(&info, 0x11, sizeof info);
    first = info;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_DONE);
    CHECK(memcmp(&info, &first, sizeof info) == 0 && memcmp(snap_theta, pl.theta, sizeof snap_theta) == 0);
    /* the final state reaches the target (open loop, Euler) */
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(obs.k == 400 && near(obs.t, SYMGEN_R(4.0), TOL(1e-14, 1e-5)));
    CHECK(near_n(3, obs.p_d, c.p_target, TOL(1e-15, 1e-6)));
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(2e-3, 3e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
    CHECK(all_eq(6, obs.qdot, SYMGEN_R(0.0)) && obs.sigma == SYMGEN_R(0.0));

    /* closed loop tracks much closer */
    c.feedback_gain = SYMGEN_R(5.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE);
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-4, 1e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(3e-4, 1e-3)));

    /* RK4, open loop: the same target */
    c.feedback_gain = SYMGEN_R(0.0);
    c.integrator = SYMGEN_INTEGRATOR_RK4;
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE && steps == 400);
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-5, 1e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(1e-5, 1e-3)));
    {
        symgen_real nq = SYMGEN_SQRT(pl.quat[0] * pl.quat[0] + pl.quat[1] * pl.quat[1]
                                     + pl.quat[2] * pl.quat[2] + pl.quat[3] * pl.quat[3]);
        CHECK(near(nq, SYMGEN_R(1.0), TOL(1e-15, 1e-6)));
    }

    /* a redundant 7-joint arm (when SYMGEN_MAX_N allows) */
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    c.damping = SYMGEN_DAMPING_ADAPTIVE;
    c.lambda = SYMGEN_R(0.0);
    c.lambda_max = SYMGEN_R(0.05);
    CHECK_ST(symgen_planner_init(&pl, &toy_model7, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
    CHECK(info.lambda == SYMGEN_R(0.0));
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(2e-3, 3e-3)));
}

static void test_planner_modes_2_to_5(void)
{
    symgen_planner_t pl;
    symgen_step_info_t obs;
    symgen_step_info_t info;
    symgen_config_t c;
    int32_t steps;
    symgen_real qt[4];
    symgen_real h;
    int mode;

    /* modes 2, 3 (base still): exact solve keeps H qdot = 0, so the base does not turn */
    for (mode = 2; mode <= 3; ++mode) {
        c = base_config(mode);
        c.damping = SYMGEN_DAMPING_NONE;
        c.lambda = SYMGEN_R(0.0);
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
        CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
        CHECK(near_n(4, pl.quat, QUAT0, TOL(1e-14, 1e-6)));
        CHECK(near(info.b[0], SYMGEN_R(0.0), TOL(0.0, 0.0)) && near_n(3, info.Aqdot, info.b, TOL(1e-14, 1e-5)));
        CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
        if (mode == 2) {
            CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-3, 2e-3)));
        } else {
            CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
        }
    }
    /* modes 4, 5 (base steered about a fixed axis to the target attitude) */
    h = SYMGEN_R(0.05);
    qt[0] = SYMGEN_COS(h);
    qt[1] = SYMGEN_SIN(h) * SYMGEN_R(0.6);
    qt[2] = SYMGEN_R(0.0);
    qt[3] = SYMGEN_SIN(h) * SYMGEN_R(-0.8);
    for (mode = 4; mode <= 5; ++mode) {
        int integ;
        for (integ = SYMGEN_INTEGRATOR_EULER; integ <= SYMGEN_INTEGRATOR_RK4; ++integ) {
            c = base_config(mode);
            c.damping = SYMGEN_DAMPING_NONE;
            c.lambda = SYMGEN_R(0.0);
            c.integrator = integ;
            memcpy(c.quat_base_target, qt, sizeof qt);
            CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
            CHECK(near(pl.phi_b, SYMGEN_R(0.1), TOL(1e-14, 1e-6)));
            CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
            CHECK(near_n(4, pl.quat, qt, TOL(1e-6, 1e-4)));
            CHECK(near_n(6, info.Aqdot, info.b, TOL(1e-13, 1e-5)));
            CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
            if (mode == 4) {
                CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-3, 2e-3)));
            } else {
                CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
            }
        }
    }
}

static void test_planner_failures(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_planner_t snap;
    symgen_step_info_t info;
    symgen_status_t st;
    int32_t steps;
    int k;

    /* SINGULAR (damping none on a rank-5 Jg): state unchanged, sigma reported */
    c.damping = SYMGEN_DAMPING_NONE;
    c.lambda = SYMGEN_R(0.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_singular_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_SINGULAR);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == 0 && info.singular_region == 1 && info.sigma < TOL(1e-6, 1e-2) && info.lambda == SYMGEN_R(0.0));
    CHECK(near(info.p_e[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && info.R_d[0] != SYMGEN_R(0.0));
    CHECK(all_eq(6, info.qdot, SYMGEN_R(0.0)));
    /* adaptive damping passes through it */
    c.damping = SYMGEN_DAMPING_ADAPTIVE;
    c.lambda_max = SYMGEN_R(0.05);
    CHECK_ST(symgen_planner_init(&pl, &toy_singular_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    CHECK(info.singular_region == 1 && near(info.lambda, SYMGEN_R(0.05), TOL(1e-6, 1e-3)));
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE);

    /* RATE_LIMIT with slow joints: the run stops on the ramp; state as before that step */
    c = base_config(1);
    CHECK_ST(symgen_planner_init(&pl, &toy_slow_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = SYMGEN_OK;
    for (k = 0; k < 400 && st == SYMGEN_OK; ++k) {
        memcpy(&snap, &pl, sizeof pl);
        st = symgen_planner_step(&pl, &info);
    }
    CHECK(st == SYMGEN_ERR_RATE_LIMIT && k > 1 && k < 400);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == pl.k && info.qdot[0] != SYMGEN_R(0.0) && info.b[0] != SYMGEN_R(0.0));
    CHECK(SYMGEN_FABS(info.qdot[0]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[3]) > SYMGEN_R(0.02)
          || SYMGEN_FABS(info.qdot[4]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[5]) > SYMGEN_R(0.02)
          || SYMGEN_FABS(info.qdot[1]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[2]) > SYMGEN_R(0.02));
    /* the failing step is repeatable: same status, state still unchanged */
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);
    CHECK(same_state(&pl, &snap));

    /* RK4 checks the limits at every stage: stage 1 at t = 0 has qdot = 0, stage 2 does not */
    c.integrator = SYMGEN_INTEGRATOR_RK4;
    CHECK_ST(symgen_planner_init(&pl, &toy_tiny_rate_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);
    CHECK(same_state(&pl, &snap) && all_eq(6, info.qdot, SYMGEN_R(0.0)) && info.sigma > SYMGEN_R(0.0));
    /* with Euler the first step passes (qdot = 0) and the second fails */
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    CHECK_ST(symgen_planner_init(&pl, &toy_tiny_rate_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);

    /* JOINT_LIMIT: joint 0 may not pass 0.102 (the path needs about +0.1) */
    c = base_config(2);
    CHECK_ST(symgen_planner_init(&pl, &toy_tight_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = SYMGEN_OK;
    for (k = 0; k < 400 && st == SYMGEN_OK; ++k) {
        memcpy(&snap, &pl, sizeof pl);
        st = symgen_planner_step(&pl, &info);
    }
    CHECK(st == SYMGEN_ERR_JOINT_LIMIT && k > 1 && k < 400);
    CHECK(same_state(&pl, &snap) && pl.theta[0] <= SYMGEN_R(0.102));
    CHECK(pl.theta[0] + c.dt * info.qdot[0] > SYMGEN_R(0.102));

    /* MODEL during the run: info keeps t, p_d, R_d; p_e is 0 */
    c = base_config(1);
    CHECK_ST(symgen_planner_init(&pl, &toy_late_fail_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = SYMGEN_OK;
    for (k = 0; k < 400 && st == SYMGEN_OK; ++k) {
        memcpy(&snap, &pl, sizeof pl);
        st = symgen_planner_step(&pl, &info);
    }
    CHECK(st == SYMGEN_ERR_MODEL && k > 1);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == pl.k && info.t > SYMGEN_R(0.0) && info.p_d[0] > SYMGEN_R(0.9) && info.p_e[0] == SYMGEN_R(0.0));
    CHECK(info.sigma == SYMGEN_R(0.0) && info.R_d[8] != SYMGEN_R(0.0));
    {
        symgen_step_info_t obs;
        CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_ERR_MODEL);
        CHECK(obs.p_d[0] == info.p_d[0] && obs.p_e[0] == SYMGEN_R(0.0));
    }
}

static void test_abi(void)
{
    symgen_build_info_t bi;
    symgen_mode_info_t mi;
    const symgen_field_t *f = NULL;
    const char *name = NULL;
    int32_t count = -1;
    int32_t i;
    int32_t k;
    /* legacy size queries (the pre-symgen.h binding) */
    CHECK(symgen_sizeof_real() == sizeof(symgen_real));
    CHECK(symgen_max_n() == (size_t)SYMGEN_MAX_N);
    CHECK(symgen_sizeof_planner() == sizeof(symgen_planner_t));
    CHECK(symgen_sizeof_planner_scratch() == sizeof(symgen_planner_scratch_t));
    /* the scratch area is the last member (only padding after it), real-aligned and a whole
     * number of reals: a binding mirrors it as an array of reals (symgen/cplanner.py) */
    CHECK(offsetof(symgen_planner_t, scratch) + sizeof(symgen_planner_scratch_t) <= sizeof(symgen_planner_t));
    CHECK(sizeof(symgen_planner_t) - (offsetof(symgen_planner_t, scratch) + sizeof(symgen_planner_scratch_t))
          < sizeof(void *));
    CHECK(offsetof(symgen_planner_t, scratch) % sizeof(symgen_real) == 0);
    CHECK(sizeof(symgen_planner_scratch_t) % sizeof(symgen_real) == 0);
    CHECK(symgen_sizeof_config() == sizeof(symgen_config_t));
    CHECK(symgen_sizeof_step_info() == sizeof(symgen_step_info_t));
    CHECK(symgen_sizeof_terms() == sizeof(symgen_terms_t));
    CHECK(symgen_sizeof_model() == sizeof(symgen_model_t));
    CHECK(symgen_sizeof_dls_options() == sizeof(symgen_dls_options_t));
    CHECK(symgen_sizeof_dls_report() == sizeof(symgen_dls_report_t));

    /* build info */
    CHECK_ST(symgen_build_info(NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_build_info(&bi), SYMGEN_OK);
    CHECK(bi.sizeof_real == (int32_t)sizeof(symgen_real));
    CHECK(bi.max_n == SYMGEN_MAX_N);
    CHECK(bi.max_m == SYMGEN_MAX_M);
    CHECK(bi.sizeof_planner == (int32_t)sizeof(symgen_planner_t));
    CHECK(bi.alignof_planner >= (int32_t)sizeof(symgen_real) || bi.alignof_planner >= (int32_t)sizeof(void *));
    CHECK((bi.sizeof_planner % bi.alignof_planner) == 0);
    CHECK(bi.sizeof_config == (int32_t)sizeof(symgen_config_t));
    CHECK(bi.sizeof_step_info == (int32_t)sizeof(symgen_step_info_t));
    CHECK(bi.sizeof_playback == (int32_t)sizeof(symgen_playback_t));
    CHECK(bi.sizeof_terms == (int32_t)sizeof(symgen_terms_t));
    CHECK(bi.sizeof_model == (int32_t)sizeof(symgen_model_t));

    /* status names */
    CHECK(strcmp(symgen_status_name(SYMGEN_OK), "SYMGEN_OK") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_NULL), "SYMGEN_ERR_NULL") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_FACTOR), "SYMGEN_ERR_FACTOR") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_DONE), "SYMGEN_ERR_DONE") == 0);
    CHECK(strcmp(symgen_status_name((symgen_status_t)1), "SYMGEN_STATUS_UNKNOWN") == 0);
    CHECK(strcmp(symgen_status_name((symgen_status_t)-11), "SYMGEN_STATUS_UNKNOWN") == 0);

    /* option names */
    CHECK_ST(symgen_damping_name(SYMGEN_DAMPING_CONSTANT, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_damping_name(0, &name), SYMGEN_ERR_MODE);
    CHECK_ST(symgen_damping_name(4, &name), SYMGEN_ERR_MODE);
    CHECK_ST(symgen_damping_name(SYMGEN_DAMPING_CONSTANT, &name), SYMGEN_OK);
    CHECK(strcmp(name, "constant") == 0);
    CHECK_ST(symgen_damping_name(SYMGEN_DAMPING_ADAPTIVE, &name), SYMGEN_OK);
    CHECK(strcmp(name, "adaptive") == 0);
    CHECK_ST(symgen_damping_name(SYMGEN_DAMPING_NONE, &name), SYMGEN_OK);
    CHECK(strcmp(name, "none") == 0);
    CHECK_ST(symgen_integrator_name(SYMGEN_INTEGRATOR_EULER, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_integrator_name(0, &name), SYMGEN_ERR_MODE);
    CHECK_ST(symgen_integrator_name(3, &name), SYMGEN_ERR_MODE);
    CHECK_ST(symgen_integrator_name(SYMGEN_INTEGRATOR_EULER, &name), SYMGEN_OK);
    CHECK(strcmp(name, "euler") == 0);
    CHECK_ST(symgen_integrator_name(SYMGEN_INTEGRATOR_RK4, &name), SYMGEN_OK);
    CHECK(strcmp(name, "rk4") == 0);

    /* the mode table: the five paper modes first, m from the rows */
    CHECK_ST(symgen_mode_count(NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mode_count(&count), SYMGEN_OK);
#ifdef SYMGEN_TEST_MODES
    CHECK(count == 6);
#else
    CHECK(count == 5);
#endif
    CHECK_ST(symgen_mode_info(0, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mode_info(-1, &mi), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_mode_info(count, &mi), SYMGEN_ERR_RANGE);
    for (i = 0; i < count; ++i) {
        int32_t m;
        CHECK_ST(symgen_mode_info(i, &mi), SYMGEN_OK);
        m = (((mi.ee_tasks & SYMGEN_TASK_EE_POSITION) != 0) ? 3 : 0)
            + (((mi.ee_tasks & SYMGEN_TASK_EE_ORIENTATION) != 0) ? 3 : 0)
            + ((mi.base != SYMGEN_BASE_FREE) ? 3 : 0);
        CHECK(mi.m == m);
        CHECK((mi.m >= 1) && (mi.m <= SYMGEN_MAX_M));
        CHECK(mi.name != NULL);
        for (k = 0; k < i; ++k) {
            symgen_mode_info_t other;
            CHECK_ST(symgen_mode_info(k, &other), SYMGEN_OK);
            CHECK(other.id != mi.id);
        }
    }
    {
        static const struct {
            int32_t id;
            const char *name;
            int32_t tasks;
            int32_t base;
        } paper[5] = {
            { SYMGEN_MODE_POSE, "pose", SYMGEN_TASK_EE_POSITION | SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_FREE },
            { SYMGEN_MODE_POSITION, "position", SYMGEN_TASK_EE_POSITION, SYMGEN_BASE_HELD },
            { SYMGEN_MODE_ORIENTATION, "orientation", SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_HELD },
            { SYMGEN_MODE_POSITION_BASE, "position_base", SYMGEN_TASK_EE_POSITION, SYMGEN_BASE_STEERED },
            { SYMGEN_MODE_ORIENTATION_BASE, "orientation_base", SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_STEERED },
        };
        for (i = 0; i < 5; ++i) {
            CHECK_ST(symgen_mode_info(i, &mi), SYMGEN_OK);
            CHECK(mi.id == paper[i].id);
            CHECK(strcmp(mi.name, paper[i].name) == 0);
            CHECK(mi.ee_tasks == paper[i].tasks);
            CHECK(mi.base == paper[i].base);
            CHECK(mi.m == 6);
        }
    }

    /* field tables */
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, NULL, &count), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, &f, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_struct_fields(0, &f, &count), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_struct_fields(3, &f, &count), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, &f, &count), SYMGEN_OK);
    CHECK(count == 13);
    if (count == 13) {
        static const char *const names[13] = { "mode", "damping", "integrator", "dt", "t_f", "t_s",
                                               "lambda", "epsilon", "lambda_max", "feedback_gain",
                                               "p_target", "R_target", "quat_base_target" };
        size_t end = 0;
        for (i = 0; i < count; ++i) {
            size_t esz = (f[i].type == SYMGEN_FIELD_REAL) ? sizeof(symgen_real) : sizeof(int);
            CHECK(strcmp(f[i].name, names[i]) == 0);
            CHECK((size_t)f[i].offset >= end);
            end = (size_t)f[i].offset + esz * (size_t)f[i].count;
        }
        CHECK(end <= sizeof(symgen_config_t));
        CHECK(f[0].offset == (int32_t)offsetof(symgen_config_t, mode) && f[0].type == SYMGEN_FIELD_INT);
        CHECK(f[3].offset == (int32_t)offsetof(symgen_config_t, dt) && f[3].type == SYMGEN_FIELD_REAL);
        CHECK(f[11].offset == (int32_t)offsetof(symgen_config_t, R_target) && f[11].count == 9);
        CHECK(f[12].offset == (int32_t)offsetof(symgen_config_t, quat_base_target) && f[12].count == 4);
    }
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_STEP_INFO, &f, &count), SYMGEN_OK);
    CHECK(count == 12);
    if (count == 12) {
        static const char *const names[12] = { "k", "singular_region", "t", "qdot", "b", "Aqdot",
                                               "lambda", "sigma", "p_e", "R_e", "p_d", "R_d" };
        size_t end = 0;
        for (i = 0; i < count; ++i) {
            size_t esz = (f[i].type == SYMGEN_FIELD_REAL) ? sizeof(symgen_real) : sizeof(int32_t);
            CHECK(strcmp(f[i].name, names[i]) == 0);
            CHECK((size_t)f[i].offset >= end);
            end = (size_t)f[i].offset + esz * (size_t)f[i].count;
        }
        CHECK(end <= sizeof(symgen_step_info_t));
        CHECK(f[0].type == SYMGEN_FIELD_INT32 && f[1].type == SYMGEN_FIELD_INT32);
        CHECK(f[3].count == SYMGEN_MAX_N && f[4].count == SYMGEN_MAX_M && f[5].count == SYMGEN_MAX_M);
        CHECK(f[4].offset == (int32_t)offsetof(symgen_step_info_t, b));
        CHECK(f[11].offset == (int32_t)offsetof(symgen_step_info_t, R_d) && f[11].count == 9);
    }
}

int main(void)
{
    test_vec_helpers();
    test_cholesky();
    test_task_products();
    test_sigma();
    test_quat();
    test_rotations();
    test_profile();
    test_dls();
    test_planner_init_validation();
    test_planner_api_validation();
    test_planner_mode1();
    test_planner_modes_2_to_5();
    test_planner_failures();
    test_abi();
    printf("%d passed, %d failed\n", g_passed, g_failed);
    return (g_failed == 0) ? 0 : 1;
}
