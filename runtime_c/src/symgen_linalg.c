/* Small dense linear algebra (internal.h): the checked functions, which validate their
 * arguments and call the kernels; the kernels (at the end of this file), which the planner
 * step calls directly on data it has validated; the DLS kernels for any task dimension m
 * (loops) with the generated unrolled code for m = 6 (kernels_unrolled.h). */
#include "internal.h"


/* Lower triangle (with diagonal) of a 6x6 matrix finite. */
static int lower6_finite(const symgen_real M[36])
{
    int i;
    int j;
    int ok = 1;
    for (j = 0; j < 6; ++j) {
        for (i = j; i < 6; ++i) {
            if (!SYMGEN_IS_FINITE(M[i + 6 * j])) {
                ok = 0;
            }
        }
    }
    return ok;
}

/* A valid factor: finite lower triangle and a positive diagonal. */
static symgen_status_t check_factor(const symgen_real L[36])
{
    int j;
    if (!lower6_finite(L)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 6; ++j) {
        if (!(L[j + 6 * j] > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_RANGE;
        }
    }
    return SYMGEN_OK;
}

/* The pivot rule of docs/planner.md step 6. */
static int symgen_k_pivot_ok(symgen_real d, symgen_real thr)
{
    return SYMGEN_IS_FINITE(d) && (d > thr);
}

/* the kernels below unrolled for m = 6 (generated: runtime_c/gen_kernels.py) */
#include "kernels_unrolled.h"

symgen_status_t symgen_vec_finite(int n, const symgen_real *x)
{
    if (x == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_VEC_MAX)) {
        return SYMGEN_ERR_RANGE;
    }
    return symgen_k_finite(n, x) ? SYMGEN_OK : SYMGEN_ERR_NONFINITE;
}

symgen_status_t symgen_vec_dot(int n, const symgen_real *a, const symgen_real *b, symgen_real *out)
{
    int i;
    symgen_real s = SYMGEN_R(0.0);
    if ((a == NULL) || (b == NULL) || (out == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_VEC_MAX)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_finite(n, a) || !symgen_k_finite(n, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        s += a[i] * b[i];
    }
    if (!SYMGEN_IS_FINITE(s)) {
        return SYMGEN_ERR_NONFINITE;
    }
    *out = s;
    return SYMGEN_OK;
}

symgen_status_t symgen_vec_norm(int n, const symgen_real *x, symgen_real *out)
{
    symgen_real s;
    symgen_status_t st = symgen_vec_dot(n, x, x, &s);
    if (out == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (st != SYMGEN_OK) {
        return st;
    }
    *out = SYMGEN_SQRT(s);
    return SYMGEN_OK;
}

symgen_status_t symgen_vec3_cross(const symgen_real a[3], const symgen_real b[3], symgen_real out[3])
{
    symgen_real c[3];
    if ((a == NULL) || (b == NULL) || (out == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(3, a) || !symgen_k_finite(3, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    if (!symgen_k_finite(3, c)) {
        return SYMGEN_ERR_NONFINITE;
    }
    out[0] = c[0];
    out[1] = c[1];
    out[2] = c[2];
    return SYMGEN_OK;
}

symgen_status_t symgen_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9])
{
    symgen_real T[9];
    int i;
    if ((A == NULL) || (B == NULL) || (C == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(9, A) || !symgen_k_finite(9, B)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_mat3_mul(A, B, T);
    if (!symgen_k_finite(9, T)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 9; ++i) {
        C[i] = T[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_mat3_mul_bt(const symgen_real A[9], const symgen_real B[9], symgen_real C[9])
{
    symgen_real T[9];
    int i;
    int j;
    int k;
    if ((A == NULL) || (B == NULL) || (C == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(9, A) || !symgen_k_finite(9, B)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < 3; ++k) {
                s += A[i + 3 * k] * B[j + 3 * k];
            }
            T[i + 3 * j] = s;
        }
    }
    if (!symgen_k_finite(9, T)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 9; ++i) {
        C[i] = T[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_mat3_vec(const symgen_real A[9], const symgen_real x[3], symgen_real y[3])
{
    symgen_real t[3];
    int i;
    int k;
    if ((A == NULL) || (x == NULL) || (y == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(9, A) || !symgen_k_finite(3, x)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 3; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < 3; ++k) {
            s += A[i + 3 * k] * x[k];
        }
        t[i] = s;
    }
    if (!symgen_k_finite(3, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    y[0] = t[0];
    y[1] = t[1];
    y[2] = t[2];
    return SYMGEN_OK;
}

/* The reciprocal pivots 1 / L_jj of a factor that passed check_factor. */
static void reciprocal_pivots(const symgen_real L[36], symgen_real rd[6])
{
    int j;
    for (j = 0; j < 6; ++j) {
        rd[j] = SYMGEN_R(1.0) / L[j + 6 * j];
    }
}

symgen_status_t symgen_chol6(symgen_real M[36])
{
    symgen_real L[36];
    symgen_real rd[6];
    int i;
    int j;
    if (M == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (!lower6_finite(M)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (symgen_k_chol(6, M, L, rd) != SYMGEN_OK) {
        return SYMGEN_ERR_FACTOR;
    }
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            M[i + 6 * j] = (i >= j) ? L[i + 6 * j] : SYMGEN_R(0.0);
        }
    }
    return SYMGEN_OK;
}

/* Checks shared by the three solves: SYMGEN_OK and rd filled when L is a factor and b is
 * finite. */
static symgen_status_t check_solve(const symgen_real L[36], const symgen_real b[6], symgen_real rd[6])
{
    symgen_status_t st;
    if (!symgen_k_finite(6, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = check_factor(L);
    if (st == SYMGEN_OK) {
        reciprocal_pivots(L, rd);
    }
    return st;
}

/* 0 = forward, 1 = backward, 2 = both. */
static symgen_status_t solve_checked(int which, const symgen_real L[36], const symgen_real b[6],
                                     symgen_real x[6])
{
    symgen_real rd[6];
    symgen_real t[6];
    symgen_status_t st;
    int i;
    if ((L == NULL) || (b == NULL) || (x == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_solve(L, b, rd);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (which == 0) {
        symgen_k_forward_loops(6, L, rd, b, t);
    } else if (which == 1) {
        symgen_k_backward_loops(6, L, rd, b, t);
    } else {
        symgen_k_solve(6, L, rd, b, t);
    }
    if (!symgen_k_finite(6, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        x[i] = t[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_chol6_forward(const symgen_real L[36], const symgen_real b[6], symgen_real y[6])
{
    return solve_checked(0, L, b, y);
}

symgen_status_t symgen_chol6_backward(const symgen_real L[36], const symgen_real y[6], symgen_real x[6])
{
    return solve_checked(1, L, y, x);
}

symgen_status_t symgen_chol6_solve(const symgen_real L[36], const symgen_real b[6], symgen_real x[6])
{
    return solve_checked(2, L, b, x);
}

symgen_status_t symgen_aat6(int n, const symgen_real *A, symgen_real M[36])
{
    symgen_real T[36];
    int i;
    if ((A == NULL) || (M == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_finite(6 * n, A)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_aat(6, n, A, T);
    if (!symgen_k_finite(36, T)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 36; ++i) {
        M[i] = T[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_atv6(int n, const symgen_real *A, const symgen_real y[6], symgen_real *x)
{
    symgen_real t[SYMGEN_MAX_N];
    int i;
    int k;
    if ((A == NULL) || (y == NULL) || (x == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_finite(6 * n, A) || !symgen_k_finite(6, y)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (k = 0; k < n; ++k) {
        symgen_real s = SYMGEN_R(0.0);
        for (i = 0; i < 6; ++i) {
            s += A[i + 6 * k] * y[i];
        }
        t[k] = s;
    }
    if (!symgen_k_finite(n, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (k = 0; k < n; ++k) {
        x[k] = t[k];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_av6(int n, const symgen_real *A, const symgen_real *x, symgen_real y[6])
{
    symgen_real t[6];
    int i;
    int k;
    if ((A == NULL) || (x == NULL) || (y == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_finite(6 * n, A) || !symgen_k_finite(n, x)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < n; ++k) {
            s += A[i + 6 * k] * x[k];
        }
        t[i] = s;
    }
    if (!symgen_k_finite(6, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        y[i] = t[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_sigma_min6(const symgen_real Mc[36], const symgen_real L[36],
                                  symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real rd[6];
    symgen_real s;
    symgen_status_t st;
    if ((Mc == NULL) || (L == NULL) || (sigma == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(36, Mc) || !SYMGEN_IS_FINITE(lambda_c2)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (lambda_c2 < SYMGEN_R(0.0)) {
        return SYMGEN_ERR_RANGE;
    }
    st = check_factor(L);
    if (st != SYMGEN_OK) {
        return st;
    }
    reciprocal_pivots(L, rd);
    st = symgen_k_sigma(6, Mc, L, rd, lambda_c2, &s);
    if (st != SYMGEN_OK) {
        return st;
    }
    *sigma = s;
    return SYMGEN_OK;
}

/* ======================================================================== kernels
 * (internal.h: no argument checks; every sum from 0 in ascending index order, as
 * docs/planner.md fixes it) */

void symgen_k_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9])
{
    /* C_ij = 0 + A_i0 B_0j + A_i1 B_1j + A_i2 B_2j (k order, from 0) */
    int j;
    for (j = 0; j < 3; ++j) {
        const symgen_real b0 = B[3 * j];
        const symgen_real b1 = B[3 * j + 1];
        const symgen_real b2 = B[3 * j + 2];
        C[3 * j] = SYMGEN_R(0.0) + A[0] * b0 + A[3] * b1 + A[6] * b2;
        C[3 * j + 1] = SYMGEN_R(0.0) + A[1] * b0 + A[4] * b1 + A[7] * b2;
        C[3 * j + 2] = SYMGEN_R(0.0) + A[2] * b0 + A[5] * b1 + A[8] * b2;
    }
}

/* The kernels of the DLS step for a task dimension m in 1..SYMGEN_MAX_M (m x m matrices
 * with leading dimension m). Every sum starts from 0 and adds its terms in ascending index
 * order, as docs/planner.md fixes it (for m = 6 these are the operations of the 6x6 code
 * they replace, so results are bit for bit those of before). */

void symgen_k_aat_loops(int m, int n, const symgen_real *A, symgen_real *M)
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

symgen_status_t symgen_k_chol_loops(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd)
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
    thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * scale;
    for (j = 0; j < m; ++j) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real d;
        symgen_real ljj;
        for (k = 0; k < j; ++k) {
            s += L[j + m * k] * L[j + m * k];
        }
        d = Mc[j + m * j] - s;
        if (!symgen_k_pivot_ok(d, thr)) {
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

void symgen_k_forward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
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

void symgen_k_backward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *y,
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

symgen_real symgen_k_dot_loops(int m, const symgen_real *a, const symgen_real *x)
{
    symgen_real s = SYMGEN_R(0.0);
    int i;
    for (i = 0; i < m; ++i) {
        s += a[i] * x[i];
    }
    return s;
}

void symgen_k_av_loops(int m, int n, const symgen_real *A, const symgen_real *x, symgen_real *y)
{
    int i;
    int j;
    for (i = 0; i < m; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (j = 0; j < n; ++j) {
            s += A[i + m * j] * x[j];
        }
        y[i] = s;
    }
}

symgen_status_t symgen_k_sigma_loops(int m, const symgen_real *Mc, const symgen_real *L,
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
    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {
        symgen_real ny;
        symgen_real z[SYMGEN_MAX_M];
        symgen_k_forward_loops(m, L, rd, x, z);
        symgen_k_backward_loops(m, L, rd, z, y);
        ny = SYMGEN_SQRT(symgen_k_dot_loops(m, y, y));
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
        mu += x[i] * symgen_k_dot_loops(m, &Mc[m * i], x);
    }
    return symgen_k_sigma_finish(mu, lambda_c2, sigma);
}

/* ---- the kernels the runtime calls: the unrolled (generated) code when there is one for
 * m, the loops otherwise (the same operations either way) ---- */

void symgen_k_aat(int m, int n, const symgen_real *A, symgen_real *M)
{
    if (!symgen_k_aat_fixed(m, n, A, M)) {
        symgen_k_aat_loops(m, n, A, M);
    }
}

symgen_status_t symgen_k_chol(int m, const symgen_real *Mc, symgen_real *L, symgen_real *rd)
{
    symgen_status_t st = SYMGEN_OK;
    if (!symgen_k_chol_fixed(m, Mc, L, rd, &st)) {
        st = symgen_k_chol_loops(m, Mc, L, rd);
    }
    return st;
}

void symgen_k_solve(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                    symgen_real *x)
{
    symgen_real z[SYMGEN_MAX_M];
    if (!symgen_k_forward_fixed(m, L, rd, b, z)) {
        symgen_k_forward_loops(m, L, rd, b, z);
    }
    if (!symgen_k_backward_fixed(m, L, rd, z, x)) {
        symgen_k_backward_loops(m, L, rd, z, x);
    }
}

symgen_real symgen_k_dot(int m, const symgen_real *a, const symgen_real *x)
{
    symgen_real s = SYMGEN_R(0.0);
    if (!symgen_k_dot_fixed(m, a, x, &s)) {
        s = symgen_k_dot_loops(m, a, x);
    }
    return s;
}

symgen_status_t symgen_k_sigma(int m, const symgen_real *Mc, const symgen_real *L,
                               const symgen_real *rd, symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_status_t st = SYMGEN_OK;
    if (!symgen_k_sigma_fixed(m, Mc, L, rd, lambda_c2, sigma, &st)) {
        st = symgen_k_sigma_loops(m, Mc, L, rd, lambda_c2, sigma);
    }
    return st;
}

void symgen_k_av(int m, int n, const symgen_real *A, const symgen_real *x, symgen_real *y)
{
    if (!symgen_k_av_fixed(m, n, A, x, y)) {
        symgen_k_av_loops(m, n, A, x, y);
    }
}
