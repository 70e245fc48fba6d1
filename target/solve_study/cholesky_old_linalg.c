/* The DLS kernels of the solve BEFORE issue 12 (Cholesky of A A^T + lambda^2 I), for the
 * solve study only (target/solve_study/). Commit 4219933 ("dls: Householder QR of
 * [A^T; lambda I] instead of Cholesky of A A^T") replaced them in the runtime. Recovered
 * verbatim from git: the loop kernels and their dispatch from
 * `git show 4219933^:runtime_c/src/symgen_linalg.c`, the generated m = 6 kernels from
 * `...:runtime_c/src/kernels_unrolled.h`, chol_k_sigma_finish from `...:runtime_c/src/internal.h`.
 * It lives ONLY here now: the runtime (runtime_c/) does not contain it and nothing in the
 * flight build uses it. The two files keep the old split (kernels in one translation unit,
 * the DLS step in another), so the compiler sees what it saw then. The renames, applied
 * only so that it links beside today's runtime: symgen_k_{aat,chol,forward,backward,dot,
 * sigma,solve,pivot_ok}* -> chol_k_*, symgen_k_dls -> study_cholesky_dls,
 * symgen_k_sigma_finish -> chol_k_sigma_finish, SYMGEN_CHOL_PIVOT_REL ->
 * STUDY_CHOL_PIVOT_REL, SYMGEN_SIGMA_ITERATIONS -> STUDY_CHOL_SIGMA_ITERATIONS,
 * SYMGEN_KERNELS_LOOPS_ONLY -> STUDY_CHOL_LOOPS_ONLY, symgen_dls_work_t -> study_chol_work_t. */
#include "cholesky_old_internal.h"

/* the old pivot rule's constant and sweep count (runtime_c/src/internal.h at 4219933^) */
#ifndef STUDY_CHOL_PIVOT_REL
#if SYMGEN_REAL_IS_FLOAT
#define STUDY_CHOL_PIVOT_REL 1e-6
#else
#define STUDY_CHOL_PIVOT_REL 1e-13
#endif
#endif
#define STUDY_CHOL_SIGMA_ITERATIONS 8

#define Z SYMGEN_R(0.0)

static inline symgen_status_t chol_k_sigma_finish(symgen_real mu, symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real s2 = mu - lambda_c2;
    if (!(s2 > SYMGEN_R(0.0))) {
        s2 = SYMGEN_R(0.0);
    }
    if (!SYMGEN_IS_FINITE(s2)) {
        return SYMGEN_ERR_FACTOR;
    }
    *sigma = SYMGEN_SQRT(s2);
    return SYMGEN_OK;
}

static int chol_k_pivot_ok(symgen_real d, symgen_real thr)
{
    return SYMGEN_IS_FINITE(d) && (d > thr);
}

static inline void chol_k_aat_6(int n, const symgen_real *A, symgen_real *M)
{
    symgen_real m0_0 = Z;
    symgen_real m1_0 = Z;
    symgen_real m2_0 = Z;
    symgen_real m3_0 = Z;
    symgen_real m4_0 = Z;
    symgen_real m5_0 = Z;
    symgen_real m1_1 = Z;
    symgen_real m2_1 = Z;
    symgen_real m3_1 = Z;
    symgen_real m4_1 = Z;
    symgen_real m5_1 = Z;
    symgen_real m2_2 = Z;
    symgen_real m3_2 = Z;
    symgen_real m4_2 = Z;
    symgen_real m5_2 = Z;
    symgen_real m3_3 = Z;
    symgen_real m4_3 = Z;
    symgen_real m5_3 = Z;
    symgen_real m4_4 = Z;
    symgen_real m5_4 = Z;
    symgen_real m5_5 = Z;
    int k;
    for (k = 0; k < n; ++k) {
        const symgen_real *a = &A[6 * k];
        const symgen_real a0 = a[0];
        const symgen_real a1 = a[1];
        const symgen_real a2 = a[2];
        const symgen_real a3 = a[3];
        const symgen_real a4 = a[4];
        const symgen_real a5 = a[5];
        m0_0 += a0 * a0;
        m1_0 += a1 * a0;
        m2_0 += a2 * a0;
        m3_0 += a3 * a0;
        m4_0 += a4 * a0;
        m5_0 += a5 * a0;
        m1_1 += a1 * a1;
        m2_1 += a2 * a1;
        m3_1 += a3 * a1;
        m4_1 += a4 * a1;
        m5_1 += a5 * a1;
        m2_2 += a2 * a2;
        m3_2 += a3 * a2;
        m4_2 += a4 * a2;
        m5_2 += a5 * a2;
        m3_3 += a3 * a3;
        m4_3 += a4 * a3;
        m5_3 += a5 * a3;
        m4_4 += a4 * a4;
        m5_4 += a5 * a4;
        m5_5 += a5 * a5;
    }
    M[0] = m0_0;
    M[1] = m1_0;
    M[2] = m2_0;
    M[3] = m3_0;
    M[4] = m4_0;
    M[5] = m5_0;
    M[6] = m1_0;
    M[7] = m1_1;
    M[8] = m2_1;
    M[9] = m3_1;
    M[10] = m4_1;
    M[11] = m5_1;
    M[12] = m2_0;
    M[13] = m2_1;
    M[14] = m2_2;
    M[15] = m3_2;
    M[16] = m4_2;
    M[17] = m5_2;
    M[18] = m3_0;
    M[19] = m3_1;
    M[20] = m3_2;
    M[21] = m3_3;
    M[22] = m4_3;
    M[23] = m5_3;
    M[24] = m4_0;
    M[25] = m4_1;
    M[26] = m4_2;
    M[27] = m4_3;
    M[28] = m4_4;
    M[29] = m5_4;
    M[30] = m5_0;
    M[31] = m5_1;
    M[32] = m5_2;
    M[33] = m5_3;
    M[34] = m5_4;
    M[35] = m5_5;
}

static inline symgen_status_t chol_k_chol_6(const symgen_real *Mc, symgen_real *L, symgen_real *rd)
{
    symgen_real scale;
    symgen_real thr;
    symgen_real d;
    symgen_real l0_0;
    symgen_real l1_0;
    symgen_real l2_0;
    symgen_real l3_0;
    symgen_real l4_0;
    symgen_real l5_0;
    symgen_real l1_1;
    symgen_real l2_1;
    symgen_real l3_1;
    symgen_real l4_1;
    symgen_real l5_1;
    symgen_real l2_2;
    symgen_real l3_2;
    symgen_real l4_2;
    symgen_real l5_2;
    symgen_real l3_3;
    symgen_real l4_3;
    symgen_real l5_3;
    symgen_real l4_4;
    symgen_real l5_4;
    symgen_real l5_5;
    const symgen_real trace = (Z + Mc[0] + Mc[7] + Mc[14] + Mc[21] + Mc[28] + Mc[35]);
    scale = trace / SYMGEN_R(6.0);
    if (!(scale > SYMGEN_REAL_TINY)) {
        scale = SYMGEN_REAL_TINY;
    }
    thr = SYMGEN_R(STUDY_CHOL_PIVOT_REL) * scale;
    d = Mc[0] - (Z);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l0_0 = SYMGEN_SQRT(d);
    l1_0 = (Mc[1] - (Z)) / l0_0;
    l2_0 = (Mc[2] - (Z)) / l0_0;
    l3_0 = (Mc[3] - (Z)) / l0_0;
    l4_0 = (Mc[4] - (Z)) / l0_0;
    l5_0 = (Mc[5] - (Z)) / l0_0;
    d = Mc[7] - (Z + l1_0 * l1_0);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l1_1 = SYMGEN_SQRT(d);
    l2_1 = (Mc[8] - (Z + l2_0 * l1_0)) / l1_1;
    l3_1 = (Mc[9] - (Z + l3_0 * l1_0)) / l1_1;
    l4_1 = (Mc[10] - (Z + l4_0 * l1_0)) / l1_1;
    l5_1 = (Mc[11] - (Z + l5_0 * l1_0)) / l1_1;
    d = Mc[14] - (Z + l2_0 * l2_0 + l2_1 * l2_1);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l2_2 = SYMGEN_SQRT(d);
    l3_2 = (Mc[15] - (Z + l3_0 * l2_0 + l3_1 * l2_1)) / l2_2;
    l4_2 = (Mc[16] - (Z + l4_0 * l2_0 + l4_1 * l2_1)) / l2_2;
    l5_2 = (Mc[17] - (Z + l5_0 * l2_0 + l5_1 * l2_1)) / l2_2;
    d = Mc[21] - (Z + l3_0 * l3_0 + l3_1 * l3_1 + l3_2 * l3_2);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l3_3 = SYMGEN_SQRT(d);
    l4_3 = (Mc[22] - (Z + l4_0 * l3_0 + l4_1 * l3_1 + l4_2 * l3_2)) / l3_3;
    l5_3 = (Mc[23] - (Z + l5_0 * l3_0 + l5_1 * l3_1 + l5_2 * l3_2)) / l3_3;
    d = Mc[28] - (Z + l4_0 * l4_0 + l4_1 * l4_1 + l4_2 * l4_2 + l4_3 * l4_3);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l4_4 = SYMGEN_SQRT(d);
    l5_4 = (Mc[29] - (Z + l5_0 * l4_0 + l5_1 * l4_1 + l5_2 * l4_2 + l5_3 * l4_3)) / l4_4;
    d = Mc[35] - (Z + l5_0 * l5_0 + l5_1 * l5_1 + l5_2 * l5_2 + l5_3 * l5_3 + l5_4 * l5_4);
    if (!chol_k_pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l5_5 = SYMGEN_SQRT(d);
    L[0] = l0_0;
    L[1] = l1_0;
    L[2] = l2_0;
    L[3] = l3_0;
    L[4] = l4_0;
    L[5] = l5_0;
    L[7] = l1_1;
    L[8] = l2_1;
    L[9] = l3_1;
    L[10] = l4_1;
    L[11] = l5_1;
    L[14] = l2_2;
    L[15] = l3_2;
    L[16] = l4_2;
    L[17] = l5_2;
    L[21] = l3_3;
    L[22] = l4_3;
    L[23] = l5_3;
    L[28] = l4_4;
    L[29] = l5_4;
    L[35] = l5_5;
    rd[0] = SYMGEN_R(1.0) / l0_0;
    rd[1] = SYMGEN_R(1.0) / l1_1;
    rd[2] = SYMGEN_R(1.0) / l2_2;
    rd[3] = SYMGEN_R(1.0) / l3_3;
    rd[4] = SYMGEN_R(1.0) / l4_4;
    rd[5] = SYMGEN_R(1.0) / l5_5;
    return SYMGEN_OK;
}

static inline void chol_k_forward_6(const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                                      symgen_real *y)
{
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y0 = (b[0] - (Z)) * rd[0];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y1 = (b[1] - (Z + L[1] * y0)) * rd[1];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y2 = (b[2] - (Z + L[2] * y0 + L[8] * y1)) * rd[2];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y3 = (b[3] - (Z + L[3] * y0 + L[9] * y1 + L[15] * y2)) * rd[3];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y4 = (b[4] - (Z + L[4] * y0 + L[10] * y1 + L[16] * y2 + L[22] * y3)) * rd[4];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real y5 = (b[5] - (Z + L[5] * y0 + L[11] * y1 + L[17] * y2 + L[23] * y3 + L[29] * y4)) * rd[5];
    y[0] = y0;
    y[1] = y1;
    y[2] = y2;
    y[3] = y3;
    y[4] = y4;
    y[5] = y5;
}

static inline void chol_k_backward_6(const symgen_real *L, const symgen_real *rd, const symgen_real *y,
                                       symgen_real *x)
{
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x5 = (y[5] - (Z)) * rd[5];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x4 = (y[4] - (Z + L[29] * x5)) * rd[4];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x3 = (y[3] - (Z + L[22] * x4 + L[23] * x5)) * rd[3];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x2 = (y[2] - (Z + L[15] * x3 + L[16] * x4 + L[17] * x5)) * rd[2];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x1 = (y[1] - (Z + L[8] * x2 + L[9] * x3 + L[10] * x4 + L[11] * x5)) * rd[1];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x0 = (y[0] - (Z + L[1] * x1 + L[2] * x2 + L[3] * x3 + L[4] * x4 + L[5] * x5)) * rd[0];
    x[0] = x0;
    x[1] = x1;
    x[2] = x2;
    x[3] = x3;
    x[4] = x4;
    x[5] = x5;
}

static inline symgen_real chol_k_dot_6(const symgen_real *a, const symgen_real *x)
{
    return (Z + a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + a[3] * x[3] + a[4] * x[4] + a[5] * x[5]);
}

static inline symgen_status_t chol_k_sigma_6(const symgen_real *Mc, const symgen_real *L, const symgen_real *rd,
                                              symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real x[6];
    symgen_real y[6];
    symgen_real z[6];
    symgen_real x0;
    symgen_real mu;
    int i;
    int it;
    x0 = SYMGEN_R(1.0) / SYMGEN_SQRT(SYMGEN_R(6.0));
    for (i = 0; i < 6; ++i) {
        x[i] = x0;
    }
    for (it = 0; it < STUDY_CHOL_SIGMA_ITERATIONS; ++it) {
        symgen_real ny;
        chol_k_forward_6(L, rd, x, z);
        chol_k_backward_6(L, rd, z, y);
        ny = SYMGEN_SQRT(chol_k_dot_6(y, y));
        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_FACTOR;
        }
        for (i = 0; i < 6; ++i) {
            x[i] = y[i] / ny;
        }
    }
    mu = SYMGEN_R(0.0);
    for (i = 0; i < 6; ++i) {
        mu += x[i] * chol_k_dot_6(&Mc[6 * i], x);
    }
    return chol_k_sigma_finish(mu, lambda_c2, sigma);
}

static inline int chol_k_aat_fixed(int m, int n, const symgen_real *A, symgen_real *M)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        chol_k_aat_6(n, A, M);
        return 1;
    }
#else
    (void)m;
    (void)n;
    (void)A;
    (void)M;
#endif
    return 0;
}

static inline int chol_k_chol_fixed(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd, symgen_status_t *st)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        *st = chol_k_chol_6(Mc, L, rd);
        return 1;
    }
#else
    (void)m;
    (void)Mc;
    (void)L;
    (void)rd;
    (void)st;
#endif
    return 0;
}

static inline int chol_k_forward_fixed(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b, symgen_real *y)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        chol_k_forward_6(L, rd, b, y);
        return 1;
    }
#else
    (void)m;
    (void)L;
    (void)rd;
    (void)b;
    (void)y;
#endif
    return 0;
}

static inline int chol_k_backward_fixed(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *y, symgen_real *x)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        chol_k_backward_6(L, rd, y, x);
        return 1;
    }
#else
    (void)m;
    (void)L;
    (void)rd;
    (void)y;
    (void)x;
#endif
    return 0;
}

static inline int chol_k_dot_fixed(int m, const symgen_real *a, const symgen_real *x, symgen_real *out)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        *out = chol_k_dot_6(a, x);
        return 1;
    }
#else
    (void)m;
    (void)a;
    (void)x;
    (void)out;
#endif
    return 0;
}

static inline int chol_k_sigma_fixed(int m, const symgen_real *Mc, const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2, symgen_real *sigma, symgen_status_t *st)
{
#ifndef STUDY_CHOL_LOOPS_ONLY
    if (m == 6) {
        *st = chol_k_sigma_6(Mc, L, rd, lambda_c2, sigma);
        return 1;
    }
#else
    (void)m;
    (void)Mc;
    (void)L;
    (void)rd;
    (void)lambda_c2;
    (void)sigma;
    (void)st;
#endif
    return 0;
}

void chol_k_aat_loops(int m, int n, const symgen_real *A, symgen_real *M)
{
    int i;
    int j;
    int k;
    for (j = 0; j < m; ++j) {
        for (i = j; i < m; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < n; ++k) {
                s += A[i + m * k] * A[j + m * k];
            }
            M[i + m * j] = s;
            M[j + m * i] = s;
        }
    }
}

symgen_status_t chol_k_chol_loops(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd)
{
    symgen_real trace = SYMGEN_R(0.0);
    symgen_real scale;
    symgen_real thr;
    int i;
    int j;
    int k;
    for (j = 0; j < m; ++j) {
        trace += Mc[j + m * j];
    }
    scale = trace / (symgen_real)m;
    if (!(scale > SYMGEN_REAL_TINY)) {
        scale = SYMGEN_REAL_TINY;
    }
    thr = SYMGEN_R(STUDY_CHOL_PIVOT_REL) * scale;
    for (j = 0; j < m; ++j) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real d;
        symgen_real ljj;
        for (k = 0; k < j; ++k) {
            s += L[j + m * k] * L[j + m * k];
        }
        d = Mc[j + m * j] - s;
        if (!chol_k_pivot_ok(d, thr)) {
            return SYMGEN_ERR_FACTOR;
        }
        ljj = SYMGEN_SQRT(d);
        for (i = j + 1; i < m; ++i) {
            symgen_real r = SYMGEN_R(0.0);
            for (k = 0; k < j; ++k) {
                r += L[i + m * k] * L[j + m * k];
            }
            L[i + m * j] = (Mc[i + m * j] - r) / ljj;
        }
        L[j + m * j] = ljj;
    }
    for (j = 0; j < m; ++j) {
        rd[j] = SYMGEN_R(1.0) / L[j + m * j];
    }
    return SYMGEN_OK;
}

void chol_k_forward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                      symgen_real *y)
{
    int i;
    int k;
    for (i = 0; i < m; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < i; ++k) {
            s += L[i + m * k] * y[k];
        }
        y[i] = (b[i] - s) * rd[i];
    }
}

void chol_k_backward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *y,
                       symgen_real *x)
{
    int i;
    int k;
    for (i = m - 1; i >= 0; --i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = i + 1; k < m; ++k) {
            s += L[k + m * i] * x[k];
        }
        x[i] = (y[i] - s) * rd[i];
    }
}

symgen_real chol_k_dot_loops(int m, const symgen_real *a, const symgen_real *x)
{
    symgen_real s = SYMGEN_R(0.0);
    int i;
    for (i = 0; i < m; ++i) {
        s += a[i] * x[i];
    }
    return s;
}

symgen_status_t chol_k_sigma_loops(int m, const symgen_real *Mc, const symgen_real *L,
                               const symgen_real *rd, symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real x[SYMGEN_MAX_M];
    symgen_real y[SYMGEN_MAX_M];
    symgen_real x0;
    symgen_real mu;
    int i;
    int it;
    x0 = SYMGEN_R(1.0) / SYMGEN_SQRT((symgen_real)m);
    for (i = 0; i < m; ++i) {
        x[i] = x0;
    }
    for (it = 0; it < STUDY_CHOL_SIGMA_ITERATIONS; ++it) {
        symgen_real ny;
        symgen_real z[SYMGEN_MAX_M];
        chol_k_forward_loops(m, L, rd, x, z);
        chol_k_backward_loops(m, L, rd, z, y);
        ny = SYMGEN_SQRT(chol_k_dot_loops(m, y, y));
        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_FACTOR;
        }
        for (i = 0; i < m; ++i) {
            x[i] = y[i] / ny;
        }
    }
    /* Rayleigh quotient mu = x^T (M_c x); row i of the symmetric M_c is its column i */
    mu = SYMGEN_R(0.0);
    for (i = 0; i < m; ++i) {
        mu += x[i] * chol_k_dot_loops(m, &Mc[m * i], x);
    }
    return chol_k_sigma_finish(mu, lambda_c2, sigma);
}

void chol_k_aat(int m, int n, const symgen_real *A, symgen_real *M)
{
    if (!chol_k_aat_fixed(m, n, A, M)) {
        chol_k_aat_loops(m, n, A, M);
    }
}

symgen_status_t chol_k_chol(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd)
{
    symgen_status_t st = SYMGEN_OK;
    if (!chol_k_chol_fixed(m, Mc, L, rd, &st)) {
        st = chol_k_chol_loops(m, Mc, L, rd);
    }
    return st;
}

void chol_k_solve(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                    symgen_real *x)
{
    symgen_real z[SYMGEN_MAX_M];
    if (!chol_k_forward_fixed(m, L, rd, b, z)) {
        chol_k_forward_loops(m, L, rd, b, z);
    }
    if (!chol_k_backward_fixed(m, L, rd, z, x)) {
        chol_k_backward_loops(m, L, rd, z, x);
    }
}

symgen_real chol_k_dot(int m, const symgen_real *a, const symgen_real *x)
{
    symgen_real s = SYMGEN_R(0.0);
    if (!chol_k_dot_fixed(m, a, x, &s)) {
        s = chol_k_dot_loops(m, a, x);
    }
    return s;
}

symgen_status_t chol_k_sigma(int m, const symgen_real *Mc, const symgen_real *L,
                               const symgen_real *rd, symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_status_t st = SYMGEN_OK;
    if (!chol_k_sigma_fixed(m, Mc, L, rd, lambda_c2, sigma, &st)) {
        st = chol_k_sigma_loops(m, Mc, L, rd, lambda_c2, sigma);
    }
    return st;
}

#undef Z
