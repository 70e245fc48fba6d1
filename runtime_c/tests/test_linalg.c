/* Linear algebra kernels: the 3x3 product, the QR factor of [A^T; lambda I] and its solve,
 * the task-matrix products, the sigma estimate (m = 6 and a loop-only m), and the generated
 * m = 6 kernels against the loop kernels. */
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

/* A = D U diag(s) V^T (6 x n, U, V orthogonal as make_svd_matrix builds them, D = diag(d))
 * and the exact damped solution q = A^T (A A^T + lam^2 I)^-1 b, from the SVD when D = I. */
static void svd_problem(int n, const symgen_real s[6], symgen_real lam, const symgen_real *b,
                        symgen_real *A, symgen_real *q)
{
    symgen_real U[36];
    symgen_real V[SYMGEN_MAX_N * SYMGEN_MAX_N];
    int i;
    int j;
    int k;
    make_svd_matrix(n, s, A);
    orthogonal(6, 1, U);
    orthogonal(n, 2, V);
    fill(n, q, SYMGEN_R(0.0));
    for (k = 0; k < 6; ++k) {
        symgen_real ub = SYMGEN_R(0.0);
        const symgen_real f = s[k] / (s[k] * s[k] + lam * lam);
        for (i = 0; i < 6; ++i) {
            ub += U[i + 6 * k] * b[i];
        }
        for (j = 0; j < n; ++j) {
            q[j] += V[j + n * k] * f * ub;
        }
    }
}

/* The damped solve through the QR factor: qdot = Q_1 R^-T b. */
static symgen_status_t qr_solve(int m, int n, const symgen_real *A, symgen_real lam, const symgen_real *b,
                                symgen_dls_work_t *w, symgen_real *q)
{
    symgen_real z[SYMGEN_MAX_M];
    symgen_status_t st = symgen_k_qr(NULL, m, n, A, lam, w);
    if (st == SYMGEN_OK) {
        symgen_k_forward(m, w->L, w->rd, b, z);
        symgen_k_qr_apply(NULL, m, n, lam, w, z, q);
    }
    return st;
}

/* The QR factor: L L^T = A A^T + lam^2 I, rd = 1 / L_jj, the solve against the SVD
 * solution, for m = 6 (n = 6 and n > 6) and a loop-only m = 3, with and without damping. */
static void test_qr(void)
{
    const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                               SYMGEN_R(0.5), SYMGEN_R(0.1) };
    const symgen_real lams[2] = { SYMGEN_R(0.0), SYMGEN_R(0.05) };
    symgen_dls_work_t w;
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real At[6 * SYMGEN_MAX_N];
    symgen_real M[36];
    symgen_real q[SYMGEN_MAX_N];
    symgen_real qr[SYMGEN_MAX_N];
    symgen_real b[6];
    int ns[2];
    int c;
    int l;
    int i;
    int j;
    ns[0] = 6;
    ns[1] = (SYMGEN_MAX_N >= 9) ? 9 : 6;
    for (i = 0; i < 6; ++i) {
        b[i] = SYMGEN_R(0.3) * (symgen_real)(i + 1) - SYMGEN_R(1.0);
    }
    for (c = 0; c < 2; ++c) {
        const int n = ns[c];
        for (l = 0; l < 2; ++l) {
            const symgen_real lam = lams[l];
            svd_problem(n, s, lam, b, A, qr);
            memset(&w, 0, sizeof w);
            CHECK_ST(qr_solve(6, n, A, lam, b, &w, q), SYMGEN_OK);
            CHECK(near_n(n, q, qr, TOL(1e-12, 1e-4)));
            for (j = 0; j < n; ++j) {
                for (i = 0; i < 6; ++i) {
                    At[j + n * i] = A[i + 6 * j];
                }
            }
            matmul(6, n, 6, A, At, M);
            for (i = 0; i < 6; ++i) {
                M[i + 6 * i] += lam * lam;
            }
            matmul(6, 6, 6, w.L, w.L, At); /* (not used: L L^T below by hand) */
            {
                symgen_real LLt[36];
                int k;
                for (j = 0; j < 6; ++j) {
                    for (i = 0; i < 6; ++i) {
                        symgen_real acc = SYMGEN_R(0.0);
                        for (k = 0; k <= ((i < j) ? i : j); ++k) {
                            acc += w.L[i + 6 * k] * w.L[j + 6 * k];
                        }
                        LLt[i + 6 * j] = acc;
                    }
                }
                CHECK(lower_near(6, LLt, M, TOL(1e-13, 1e-5)));
            }
            for (j = 0; j < 6; ++j) {
                CHECK(w.rd[j] == (symgen_real)(SYMGEN_R(1.0) / w.L[j + 6 * j]));
            }
        }
    }
    /* m = 3 (loops), n = 4: against the normal equations (A A^T + lam^2 I) y = b, q = A^T y */
    {
        symgen_real A3[12];
        symgen_real M3[9];
        symgen_real y[3];
        symgen_real r[4];
        for (j = 0; j < 4; ++j) {
            for (i = 0; i < 3; ++i) {
                A3[i + 3 * j] = SYMGEN_SIN(SYMGEN_R(0.7) * (symgen_real)(i + 3 * j) + SYMGEN_R(0.2));
            }
        }
        CHECK_ST(qr_solve(3, 4, A3, SYMGEN_R(0.1), b, &w, q), SYMGEN_OK);
        /* y = (b - A q) / lam^2 must reproduce q = A^T y */
        symgen_k_av_loops(3, 4, A3, q, y);
        for (i = 0; i < 3; ++i) {
            y[i] = (b[i] - y[i]) / SYMGEN_R(0.01);
        }
        for (j = 0; j < 4; ++j) {
            r[j] = symgen_k_dot_loops(3, &A3[3 * j], y);
        }
        CHECK(near_n(4, r, q, TOL(1e-12, 2e-4)));
        (void)M3;
    }
    /* failures: the zero matrix, a rank-one A without damping, m > n without damping */
    fill(6 * SYMGEN_MAX_N, A, SYMGEN_R(0.0));
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_FACTOR);
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            A[i + 6 * j] = (symgen_real)(i + 1) * (symgen_real)(j + 1);
        }
    }
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_FACTOR);
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.5), &w), SYMGEN_OK);
    make_svd_matrix(6, s, A);
    CHECK_ST(symgen_k_qr(NULL, 6, 3, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_FACTOR);
    CHECK_ST(qr_solve(6, 3, A, SYMGEN_R(0.1), b, &w, q), SYMGEN_OK); /* damped m > n works */
    {   /* ... and solves the damped normal equations */
        symgen_real y[6];
        symgen_real r[3];
        symgen_k_av_loops(6, 3, A, q, y);
        for (i = 0; i < 6; ++i) {
            y[i] = (b[i] - y[i]) / SYMGEN_R(0.01);
        }
        for (j = 0; j < 3; ++j) {
            r[j] = symgen_k_dot_loops(6, &A[6 * j], y);
        }
        CHECK(near_n(3, r, q, TOL(1e-11, 1e-3)));
    }
    /* the pivot rule: R_55^2 > REL |a_5|^2: row 5 = (1, 0, 0, 0, 0, t), the others unit
     * rows e_0..e_4, so R_55 = t and |a_5|^2 = 1 + t^2 */
    {
        const symgen_real thr = SYMGEN_R(SYMGEN_PIVOT_REL);
        fill(36, A, SYMGEN_R(0.0));
        for (i = 0; i < 5; ++i) {
            A[i + 6 * i] = SYMGEN_R(1.0);
        }
        A[5] = SYMGEN_R(1.0);
        A[35] = SYMGEN_SQRT(SYMGEN_R(0.1) * thr);
        CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_FACTOR);
        A[35] = SYMGEN_SQRT(SYMGEN_R(10.0) * thr);
        CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_OK);
        CHECK(near(SYMGEN_FABS(w.L[35]), A[35], TOL(1e-20, 1e-9)));
    }
    /* a non-finite entry: its row norm is not finite */
    make_svd_matrix(6, s, A);
    A[8] = inf_value();
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_NONFINITE);
}

/* A general task dimension (several arms: m up to SYMGEN_MAX_M, loops): one m and n,
 * damped and (n >= m) undamped, against the damped normal equations q = A^T y,
 * y = (b - A q) / lambda^2, and L L^T = A A^T + lambda^2 I; with n < m and lambda = 0 the
 * factor must fail. */
static void qr_general_case(int m, int n)
{
    static symgen_dls_work_t w;
    static symgen_real A[SYMGEN_MAX_M * SYMGEN_MAX_N];
    symgen_real b[SYMGEN_MAX_M];
    symgen_real y[SYMGEN_MAX_M];
    symgen_real q[SYMGEN_MAX_N];
    symgen_real r[SYMGEN_MAX_N];
    const symgen_real lam = SYMGEN_R(0.5);
    uint32_t seed = 12345u;
    int i;
    int j;
    int k;
    for (j = 0; j < n; ++j) {
        for (i = 0; i < m; ++i) {
            /* pseudo-random entries in [-1, 1) (a 32-bit LCG), every third row 20 times larger */
            seed = seed * 1664525u + 1013904223u;
            A[i + m * j] = ((symgen_real)(seed >> 8) / SYMGEN_R(8388608.0) - SYMGEN_R(1.0))
                           * ((i % 3 == 0) ? SYMGEN_R(20.0) : SYMGEN_R(1.0));
        }
    }
    for (i = 0; i < m; ++i) {
        b[i] = SYMGEN_R(0.2) * (symgen_real)(i % 5) - SYMGEN_R(0.3);
    }
    CHECK_ST(qr_solve(m, n, A, lam, b, &w, q), SYMGEN_OK);
    symgen_k_av_loops(m, n, A, q, y);
    for (i = 0; i < m; ++i) {
        y[i] = (b[i] - y[i]) / (lam * lam);
    }
    for (j = 0; j < n; ++j) {
        r[j] = symgen_k_dot_loops(m, &A[m * j], y);
    }
    CHECK(near_n(n, r, q, TOL(1e-10, 2e-3)));
    for (j = 0; j < m; ++j) {
        for (i = j; i < m; ++i) {
            symgen_real llt = SYMGEN_R(0.0);
            symgen_real aat = (i == j) ? lam * lam : SYMGEN_R(0.0);
            for (k = 0; k <= j; ++k) {
                llt += w.L[i + m * k] * w.L[j + m * k];
            }
            for (k = 0; k < n; ++k) {
                aat += A[i + m * k] * A[j + m * k];
            }
            CHECK(near(llt, aat, TOL(1e-11, 1e-3) * (SYMGEN_R(1.0) + SYMGEN_FABS(aat))));
        }
    }
    if (n >= m) { /* undamped: A q = b exactly */
        CHECK_ST(qr_solve(m, n, A, SYMGEN_R(0.0), b, &w, q), SYMGEN_OK);
        symgen_k_av_loops(m, n, A, q, y);
        CHECK(near_n(m, y, b, TOL(1e-10, 1e-3)));
    } else {
        CHECK_ST(symgen_k_qr(NULL, m, n, A, SYMGEN_R(0.0), &w), SYMGEN_ERR_FACTOR);
    }
}

/* Every m from 1 to the largest the build holds up to 15 (the loop kernels take the columns
 * in pairs, so both parities), each with n = m - 2 (m > n: damped only), m and m + 2, within
 * SYMGEN_MAX_N. */
static void test_qr_general_m(void)
{
    const int m_max = (SYMGEN_MAX_M < 15) ? SYMGEN_MAX_M : 15;
    int m;
    int d;
    for (m = 1; m <= m_max; ++m) {
        for (d = -2; d <= 2; d += 2) {
            const int n = m + d;
            if ((n >= 1) && (n <= SYMGEN_MAX_N)) {
                qr_general_case(m, n);
            }
        }
    }
}

/* What the QR solve is for: rows of very different scale (the base rows H against the
 * end-effector rows of G_v). A = D A0 with cond(A0) = 30 and D = diag(1e3, 1e3, 1e3, 1, 1,
 * 1e-2): cond(A) ~ 3e6, cond(A A^T) ~ 1e13 (a Cholesky of it has no correct float digit),
 * but the QR solve is as accurate as for A0 (column-wise backward stability). */
static void test_qr_row_scaling(void)
{
    const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                               SYMGEN_R(0.5), SYMGEN_R(0.1) };
    const symgen_real d[6] = { SYMGEN_R(1e3), SYMGEN_R(1e3), SYMGEN_R(1e3), SYMGEN_R(1.0),
                               SYMGEN_R(1.0), SYMGEN_R(1e-2) };
    symgen_dls_work_t w;
    symgen_real A[36];
    symgen_real q0[6];
    symgen_real q[6];
    symgen_real b0[6];
    symgen_real b[6];
    symgen_real scale = SYMGEN_R(0.0);
    int i;
    int j;
    for (i = 0; i < 6; ++i) {
        b0[i] = SYMGEN_R(0.3) * (symgen_real)(i + 1) - SYMGEN_R(1.0);
        b[i] = d[i] * b0[i];
    }
    svd_problem(6, s, SYMGEN_R(0.0), b0, A, q0); /* the exact solution of A0 q = b0 */
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            A[i + 6 * j] *= d[i];
        }
        scale = (SYMGEN_FABS(q0[j]) > scale) ? SYMGEN_FABS(q0[j]) : scale;
    }
    CHECK_ST(qr_solve(6, 6, A, SYMGEN_R(0.0), b, &w, q), SYMGEN_OK);
    for (j = 0; j < 6; ++j) {
        CHECK(SYMGEN_FABS(q[j] - q0[j]) <= TOL(1e-12, 2e-4) * scale);
    }
}

/* qdot_k = A_k . y (A^T y), y = A x for an m x n A. */
static void test_task_products_m(int m)
{
    symgen_real A[6 * SYMGEN_MAX_N];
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
    symgen_dls_work_t w;
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real L[9];
    symgen_real rd[3];
    symgen_real sigma = SENTINEL;
    int ns[2];
    int c;
    ns[0] = 6;
    ns[1] = (SYMGEN_MAX_N >= 9) ? 9 : 6;
    for (c = 0; c < 2; ++c) {
        const int n = ns[c];
        make_svd_matrix(n, s, A);
        /* lambda_c = 0 */
        CHECK_ST(symgen_k_qr(NULL, 6, n, A, SYMGEN_R(0.0), &w), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, w.L, w.rd, SYMGEN_R(0.0), SYMGEN_REAL_MAX, &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-10, 2e-3)));
        /* lambda_c = 0.1: M_c = M + 0.01 I, the estimate removes the shift */
        CHECK_ST(symgen_k_qr(NULL, 6, n, A, SYMGEN_R(0.1), &w), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, w.L, w.rd, SYMGEN_R(0.01), SYMGEN_REAL_MAX, &sigma), SYMGEN_OK);
        CHECK(near(sigma, SYMGEN_R(0.1), TOL(1e-8, 2e-3)));
    }
    /* a singular A with damping: sigma^2 = max(mu - lambda^2, 0) ~ 0 */
    {
        const symgen_real s0[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                    SYMGEN_R(0.5), SYMGEN_R(0.0) };
        make_svd_matrix(6, s0, A);
        CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.01), &w), SYMGEN_OK);
        CHECK_ST(symgen_k_sigma(6, w.L, w.rd, SYMGEN_R(1e-4), SYMGEN_REAL_MAX, &sigma), SYMGEN_OK);
        CHECK(sigma < TOL(1e-6, 1e-2));
    }
    /* m = 3 (loops): L = diag(2, 1, 0.5), M_c = diag(4, 1, 0.25), sigma = 0.5 */
    fill(9, L, SYMGEN_R(0.0));
    L[0] = SYMGEN_R(2.0);
    L[4] = SYMGEN_R(1.0);
    L[8] = SYMGEN_R(0.5);
    rd[0] = SYMGEN_R(0.5);
    rd[1] = SYMGEN_R(1.0);
    rd[2] = SYMGEN_R(2.0);
    CHECK_ST(symgen_k_sigma(3, L, rd, SYMGEN_R(0.0), SYMGEN_REAL_MAX, &sigma), SYMGEN_OK);
    CHECK(near(sigma, SYMGEN_R(0.5), TOL(1e-9, 1e-3))); /* 8 sweeps: error ~ (1/4)^16 */
    /* a non-finite iterate: SYMGEN_ERR_FACTOR, sigma untouched */
    sigma = SENTINEL;
    rd[1] = inf_value();
    CHECK_ST(symgen_k_sigma(3, L, rd, SYMGEN_R(0.0), SYMGEN_REAL_MAX, &sigma), SYMGEN_ERR_FACTOR);
    CHECK(sigma == SENTINEL);
}

/* The bound of symgen_k_sigma (docs/planner.md step 4): for A with known singular values
 * (smallest s_min) and eps across the range, with and without damping, m = 6 (unrolled) and
 * m = 3 (loops): whenever the result is not the iterated estimate (eps = REAL_MAX) it is a
 * lower bound of s_min (up to rounding) and >= eps, and the decision sigma < eps is that of
 * the estimate; the bound is used when eps is well below s_min / sqrt(m). */
static void test_sigma_bound(void)
{
    static const symgen_real smin[4] = { SYMGEN_R(0.3), SYMGEN_R(0.05), SYMGEN_R(4e-3), SYMGEN_R(2e-4) };
    static const symgen_real lams[2] = { SYMGEN_R(0.0), SYMGEN_R(0.01) };
    symgen_dls_work_t w;
    symgen_real A[6 * SYMGEN_MAX_N];
    int used = 0;
    int c;
    int l;
    int e;
    int m;
    for (m = 3; m <= 6; m += 3) {
        for (c = 0; c < 4; ++c) {
            symgen_real sv[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                  SYMGEN_R(0.5), SYMGEN_R(0.0) };
            sv[5] = smin[c];
            if (m == 3) {
                sv[2] = smin[c];
            }
            make_svd_matrix(6, sv, A);
            for (l = 0; l < 2; ++l) {
                symgen_real est;
                /* m = 3: the first three rows of A (rows of U diag(s) V^T: singular values
                 * not exactly sv, so the reference is the estimate and the lower bound is
                 * checked against it) */
                symgen_real A3[3 * 6];
                int i;
                int j;
                for (j = 0; j < 6; ++j) {
                    for (i = 0; i < 3; ++i) {
                        A3[i + 3 * j] = A[i + 6 * j];
                    }
                }
                CHECK_ST(symgen_k_qr(NULL, m, 6, (m == 6) ? A : A3, lams[l], &w), SYMGEN_OK);
                CHECK_ST(symgen_k_sigma(m, w.L, w.rd, lams[l] * lams[l], SYMGEN_REAL_MAX, &est), SYMGEN_OK);
                for (e = 0; e < 12; ++e) {
                    const symgen_real eps = SYMGEN_R(1e-5) * (symgen_real)(1 << e);
                    symgen_real sg = SENTINEL;
                    CHECK_ST(symgen_k_sigma(m, w.L, w.rd, lams[l] * lams[l], eps, &sg), SYMGEN_OK);
                    CHECK((sg < eps) == (est < eps));
                    if (sg != est) {
                        ++used;
                        CHECK(sg >= eps * (SYMGEN_R(1.0) - TOL(1e-12, 1e-5)));
                        CHECK(sg <= est * (SYMGEN_R(1.0) + TOL(1e-12, 1e-5)));
                        if (m == 6) {
                            CHECK(sg <= smin[c] * (SYMGEN_R(1.0) + TOL(1e-9, 1e-4)));
                        }
                    }
                    if ((eps * SYMGEN_R(4.0) < est) && (est > SYMGEN_R(10.0) * lams[l]) && (est > TOL(0.0, 1e-3))) {
                        /* sqrt(m) |W|_F margin (and sigma not drowned in lambda): decided by the bound */
                        CHECK(sg != est);
                    }
                }
            }
        }
    }
    CHECK(used > 20);
}

/* ======================================================================== kernels: generated vs loops */

/* The generated unrolled kernels (m = 6, src/kernels_unrolled.h) and the loop kernels they
 * replace compute the same operations in the same order: equal bit for bit. */
static void test_kernels_unrolled_vs_loops(void)
{
    static const symgen_real s[6] = { SYMGEN_R(3.0), SYMGEN_R(2.0), SYMGEN_R(1.5), SYMGEN_R(1.0),
                                      SYMGEN_R(0.3), SYMGEN_R(0.01) };
    symgen_dls_work_t w;
    symgen_real A[6 * 6];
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
        CHECK(symgen_k_dot(6, &A[6 * (n - 1)], b) == symgen_k_dot_loops(6, &A[6 * (n - 1)], b));
        symgen_k_av(6, n, A, b, x1);
        symgen_k_av_loops(6, n, A, b, x2);
        CHECK(memcmp(x1, x2, sizeof x1) == 0);
        symgen_k_av(3, n, A, b, x1);
        symgen_k_av_loops(3, n, A, b, x2);
        CHECK(memcmp(x1, x2, 3 * sizeof x1[0]) == 0);
    }
    memset(&w, 0, sizeof w);
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(1e-2), &w), SYMGEN_OK);
    symgen_k_solve(6, w.L, w.rd, b, x1);
    symgen_k_forward_loops(6, w.L, w.rd, b, z);
    symgen_k_backward_loops(6, w.L, w.rd, z, x2);
    CHECK(memcmp(x1, x2, sizeof x1) == 0);
    symgen_k_forward(6, w.L, w.rd, b, x1);
    CHECK(memcmp(x1, z, sizeof x1) == 0);
    CHECK_ST(symgen_k_sigma(6, w.L, w.rd, SYMGEN_R(1e-4), SYMGEN_REAL_MAX, &s1), SYMGEN_OK);
    CHECK_ST(symgen_k_sigma_loops(6, w.L, w.rd, SYMGEN_R(1e-4), SYMGEN_REAL_MAX, &s2), SYMGEN_OK);
    CHECK(s1 == s2);
    /* the bound's path (eps below it): the same bit for bit */
    CHECK_ST(symgen_k_qr(NULL, 6, 6, A, SYMGEN_R(0.0), &w), SYMGEN_OK);
    CHECK_ST(symgen_k_sigma(6, w.L, w.rd, SYMGEN_R(0.0), SYMGEN_R(1e-3), &s1), SYMGEN_OK);
    CHECK_ST(symgen_k_sigma_loops(6, w.L, w.rd, SYMGEN_R(0.0), SYMGEN_R(1e-3), &s2), SYMGEN_OK);
    CHECK(s1 == s2 && s1 < SYMGEN_R(0.01));
    /* the other sizes of the mode table, where this build holds them (m = 9, 12, 15) */
    {
        static const int ms[3] = { 9, 12, 15 };
        int t;
        for (t = 0; t < 3; ++t) {
            const int m = ms[t];
            static symgen_real Am[SYMGEN_MAX_M * SYMGEN_MAX_M];
            static symgen_dls_work_t wm;
            symgen_real bm[SYMGEN_MAX_M];
            symgen_real y1[SYMGEN_MAX_M];
            symgen_real y2[SYMGEN_MAX_M];
            symgen_real zm[SYMGEN_MAX_M];
            const symgen_real lams[2] = { SYMGEN_R(0.0), SYMGEN_R(0.02) };
            int l;
            if (m > SYMGEN_MAX_M) {
                continue;
            }
            for (i = 0; i < m * m; ++i) {
                Am[i] = SYMGEN_R(0.01) * (symgen_real)((i * 37) % 101) - SYMGEN_R(0.5);
            }
            for (i = 0; i < m; ++i) {
                Am[i + m * i] += SYMGEN_R(2.0);
                bm[i] = SYMGEN_R(0.1) * (symgen_real)(i + 1) - SYMGEN_R(0.7);
            }
            CHECK(symgen_k_dot(m, Am, bm) == symgen_k_dot_loops(m, Am, bm));
            for (l = 0; l < 2; ++l) {
                /* lam = 0.02: the bound; lam = 0 with an eps above sigma: the sweeps */
                const symgen_real eps = (l == 0) ? SYMGEN_R(100.0) : SYMGEN_R(1e-3);
                CHECK_ST(symgen_k_qr(NULL, m, m, Am, lams[l], &wm), SYMGEN_OK);
                symgen_k_solve(m, wm.L, wm.rd, bm, y1);
                symgen_k_forward_loops(m, wm.L, wm.rd, bm, zm);
                symgen_k_backward_loops(m, wm.L, wm.rd, zm, y2);
                CHECK(memcmp(y1, y2, (size_t)m * sizeof y1[0]) == 0);
                symgen_k_forward(m, wm.L, wm.rd, bm, y1);
                CHECK(memcmp(y1, zm, (size_t)m * sizeof y1[0]) == 0);
                CHECK_ST(symgen_k_sigma(m, wm.L, wm.rd, lams[l] * lams[l], eps, &s1), SYMGEN_OK);
                CHECK_ST(symgen_k_sigma_loops(m, wm.L, wm.rd, lams[l] * lams[l], eps, &s2), SYMGEN_OK);
                CHECK(memcmp(&s1, &s2, sizeof s1) == 0);
            }
        }
    }
    /* (the QR factor and its apply have no fixed-size kernels in the runtime: a generated
     * model's own, <robot>_dls.c, are checked against the loops bit for bit by
     * tests/runtime/test_dls_kernels.py) */
}

void test_linalg(void)
{
    test_mat3();
    test_qr();
    test_qr_row_scaling();
    test_qr_general_m();
    test_task_products();
    test_sigma();
    test_sigma_bound();
    test_kernels_unrolled_vs_loops();
}
