/* Small dense linear algebra: see symgen_linalg.h. The public functions check their
 * arguments and call the kernels of symgen_kernels.h (defined at the end of this file),
 * which the planner step also calls directly on data it has validated. */
#include "symgen_linalg.h"

#include "symgen_kernels.h"
#include "symgen_math.h"

static int all_finite(int n, const symgen_real *x)
{
    int i;
    int ok = 1;
    for (i = 0; i < n; ++i) {
        if (!SYMGEN_IS_FINITE(x[i])) {
            ok = 0;
        }
    }
    return ok;
}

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

symgen_status_t symgen_vec_finite(int n, const symgen_real *x)
{
    if (x == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_VEC_MAX)) {
        return SYMGEN_ERR_RANGE;
    }
    return all_finite(n, x) ? SYMGEN_OK : SYMGEN_ERR_NONFINITE;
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
    if (!all_finite(n, a) || !all_finite(n, b)) {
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
    if (!all_finite(3, a) || !all_finite(3, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    if (!all_finite(3, c)) {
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
    if (!all_finite(9, A) || !all_finite(9, B)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_mat3_mul(A, B, T);
    if (!all_finite(9, T)) {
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
    if (!all_finite(9, A) || !all_finite(9, B)) {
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
    if (!all_finite(9, T)) {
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
    if (!all_finite(9, A) || !all_finite(3, x)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 3; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < 3; ++k) {
            s += A[i + 3 * k] * x[k];
        }
        t[i] = s;
    }
    if (!all_finite(3, t)) {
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
    symgen_real dg[6];
    symgen_real rd[6];
    int i;
    int j;
    if (M == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (!lower6_finite(M)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 6; ++j) {
        dg[j] = M[j + 6 * j];
    }
    if (symgen_k_chol6(M, dg, L, rd) != SYMGEN_OK) {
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
    if (!all_finite(6, b)) {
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
        symgen_k_forward6(L, rd, b, t);
    } else if (which == 1) {
        symgen_k_backward6(L, rd, b, t);
    } else {
        symgen_k_solve6(L, rd, b, t);
    }
    if (!all_finite(6, t)) {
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
    int j;
    if ((A == NULL) || (M == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!all_finite(6 * n, A)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_aat6(n, A, T);
    if (!lower6_finite(T)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 6; ++j) {
        for (i = j; i < 6; ++i) {
            M[i + 6 * j] = T[i + 6 * j];
            M[j + 6 * i] = T[i + 6 * j];
        }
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
    if (!all_finite(6 * n, A) || !all_finite(6, y)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (k = 0; k < n; ++k) {
        symgen_real s = SYMGEN_R(0.0);
        for (i = 0; i < 6; ++i) {
            s += A[i + 6 * k] * y[i];
        }
        t[k] = s;
    }
    if (!all_finite(n, t)) {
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
    if (!all_finite(6 * n, A) || !all_finite(n, x)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < n; ++k) {
            s += A[i + 6 * k] * x[k];
        }
        t[i] = s;
    }
    if (!all_finite(6, t)) {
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
    symgen_real dg[6];
    symgen_real rd[6];
    symgen_real s;
    symgen_status_t st;
    int j;
    if ((Mc == NULL) || (L == NULL) || (sigma == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!all_finite(36, Mc) || !SYMGEN_IS_FINITE(lambda_c2)) {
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
    for (j = 0; j < 6; ++j) {
        dg[j] = Mc[j + 6 * j];
    }
    st = symgen_k_sigma6(Mc, dg, L, rd, lambda_c2, &s);
    if (st != SYMGEN_OK) {
        return st;
    }
    *sigma = s;
    return SYMGEN_OK;
}

/* ======================================================================== kernels
 * (symgen_kernels.h: no argument checks; the operation order is part of the contract
 * shared with the Python reference planner, symgen/planning/planner.py) */

symgen_real symgen_k_sum(int n, const symgen_real *x, symgen_real acc)
{
    int i;
    for (i = 0; i < n; ++i) {
        acc += x[i];
    }
    return acc;
}

int symgen_k_finite(int n, const symgen_real *x)
{
    if (SYMGEN_IS_FINITE(symgen_k_sum(n, x, SYMGEN_R(0.0)))) {
        return 1;
    }
    return all_finite(n, x);
}

void symgen_k_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9])
{
    int i;
    int j;
    int k;
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < 3; ++k) {
                s += A[i + 3 * k] * B[k + 3 * j];
            }
            C[i + 3 * j] = s;
        }
    }
}

void symgen_k_aat6(int n, const symgen_real *A, symgen_real M[36])
{
    int i;
    int j;
    int k;
    for (j = 0; j < 6; ++j) {
        for (i = j; i < 6; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < n; ++k) {
                s += A[i + 6 * k] * A[j + 6 * k];
            }
            M[i + 6 * j] = s;
        }
    }
}

symgen_status_t symgen_k_chol6(const symgen_real M[36], const symgen_real dg[6], symgen_real L[36],
                               symgen_real rd[6])
{
    symgen_real trace = SYMGEN_R(0.0);
    symgen_real scale;
    symgen_real thr;
    int i;
    int j;
    int k;
    for (j = 0; j < 6; ++j) {
        trace += dg[j];
    }
    scale = trace / SYMGEN_R(6.0);
    if (!(scale > SYMGEN_REAL_TINY)) {
        scale = SYMGEN_REAL_TINY;
    }
    thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * scale;
    for (j = 0; j < 6; ++j) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real d;
        symgen_real ljj;
        for (k = 0; k < j; ++k) {
            s += L[j + 6 * k] * L[j + 6 * k];
        }
        d = dg[j] - s;
        if (!SYMGEN_IS_FINITE(d) || !(d > thr)) {
            return SYMGEN_ERR_FACTOR;
        }
        ljj = SYMGEN_SQRT(d);
        L[j + 6 * j] = ljj;
        rd[j] = SYMGEN_R(1.0) / ljj;
        for (i = j + 1; i < 6; ++i) {
            symgen_real t = SYMGEN_R(0.0);
            for (k = 0; k < j; ++k) {
                t += L[i + 6 * k] * L[j + 6 * k];
            }
            L[i + 6 * j] = (M[i + 6 * j] - t) / ljj;
        }
    }
    return SYMGEN_OK;
}

void symgen_k_forward6(const symgen_real L[36], const symgen_real rd[6], const symgen_real b[6],
                       symgen_real y[6])
{
    int i;
    int k;
    (void)rd;
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < i; ++k) {
            s += L[i + 6 * k] * y[k];
        }
        y[i] = (b[i] - s) / L[i + 6 * i];
    }
}

void symgen_k_backward6(const symgen_real L[36], const symgen_real rd[6], const symgen_real y[6],
                        symgen_real x[6])
{
    int i;
    int k;
    (void)rd;
    for (i = 5; i >= 0; --i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = i + 1; k < 6; ++k) {
            s += L[k + 6 * i] * x[k];
        }
        x[i] = (y[i] - s) / L[i + 6 * i];
    }
}

void symgen_k_solve6(const symgen_real L[36], const symgen_real rd[6], const symgen_real b[6],
                     symgen_real x[6])
{
    symgen_real z[6];
    symgen_k_forward6(L, rd, b, z);
    symgen_k_backward6(L, rd, z, x);
}

symgen_status_t symgen_k_sigma6(const symgen_real M[36], const symgen_real dg[6],
                                const symgen_real L[36], const symgen_real rd[6],
                                symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real x[6];
    symgen_real y[6];
    symgen_real x0;
    symgen_real mu;
    symgen_real s2;
    int i;
    int j;
    int it;
    x0 = SYMGEN_R(1.0) / SYMGEN_SQRT(SYMGEN_R(6.0));
    for (i = 0; i < 6; ++i) {
        x[i] = x0;
    }
    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {
        symgen_real ny = SYMGEN_R(0.0);
        symgen_k_solve6(L, rd, x, y);
        for (i = 0; i < 6; ++i) {
            ny += y[i] * y[i];
        }
        ny = SYMGEN_SQRT(ny);
        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_FACTOR;
        }
        for (i = 0; i < 6; ++i) {
            x[i] = y[i] / ny;
        }
    }
    /* Rayleigh quotient mu = x^T (M_c x), rows of the symmetric M_c from its lower triangle */
    mu = SYMGEN_R(0.0);
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (j = 0; j < i; ++j) {
            s += M[i + 6 * j] * x[j];
        }
        s += dg[i] * x[i];
        for (j = i + 1; j < 6; ++j) {
            s += M[j + 6 * i] * x[j];
        }
        mu += x[i] * s;
    }
    s2 = mu - lambda_c2;
    if (!(s2 > SYMGEN_R(0.0))) {
        s2 = SYMGEN_R(0.0);
    }
    if (!SYMGEN_IS_FINITE(s2)) {
        return SYMGEN_ERR_FACTOR;
    }
    *sigma = SYMGEN_SQRT(s2);
    return SYMGEN_OK;
}
