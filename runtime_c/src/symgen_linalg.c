/* Small dense linear algebra: see symgen_linalg.h. */
#include "symgen_linalg.h"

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

static void forward6(const symgen_real L[36], const symgen_real b[6], symgen_real y[6])
{
    int i;
    int k;
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = 0; k < i; ++k) {
            s += L[i + 6 * k] * y[k];
        }
        y[i] = (b[i] - s) / L[i + 6 * i];
    }
}

static void backward6(const symgen_real L[36], const symgen_real y[6], symgen_real x[6])
{
    int i;
    int k;
    for (i = 5; i >= 0; --i) {
        symgen_real s = SYMGEN_R(0.0);
        for (k = i + 1; k < 6; ++k) {
            s += L[k + 6 * i] * x[k];
        }
        x[i] = (y[i] - s) / L[i + 6 * i];
    }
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
                s += A[i + 3 * k] * B[k + 3 * j];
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

symgen_status_t symgen_chol6(symgen_real M[36])
{
    symgen_real L[36];
    symgen_real trace = SYMGEN_R(0.0);
    symgen_real scale;
    symgen_real thr;
    int i;
    int j;
    int k;
    if (M == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (!lower6_finite(M)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 6; ++j) {
        trace += M[j + 6 * j];
    }
    scale = trace / SYMGEN_R(6.0);
    if (!(scale > SYMGEN_REAL_TINY)) {
        scale = SYMGEN_REAL_TINY;
    }
    thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * scale;
    for (i = 0; i < 36; ++i) {
        L[i] = SYMGEN_R(0.0);
    }
    for (j = 0; j < 6; ++j) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real d;
        symgen_real ljj;
        for (k = 0; k < j; ++k) {
            s += L[j + 6 * k] * L[j + 6 * k];
        }
        d = M[j + 6 * j] - s;
        if (!SYMGEN_IS_FINITE(d) || !(d > thr)) {
            return SYMGEN_ERR_FACTOR;
        }
        ljj = SYMGEN_SQRT(d);
        L[j + 6 * j] = ljj;
        for (i = j + 1; i < 6; ++i) {
            symgen_real t = SYMGEN_R(0.0);
            for (k = 0; k < j; ++k) {
                t += L[i + 6 * k] * L[j + 6 * k];
            }
            L[i + 6 * j] = (M[i + 6 * j] - t) / ljj;
            if (!SYMGEN_IS_FINITE(L[i + 6 * j])) {
                return SYMGEN_ERR_FACTOR;
            }
        }
    }
    for (i = 0; i < 36; ++i) {
        M[i] = L[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_chol6_forward(const symgen_real L[36], const symgen_real b[6], symgen_real y[6])
{
    symgen_real t[6];
    symgen_status_t st;
    int i;
    if ((L == NULL) || (b == NULL) || (y == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!all_finite(6, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = check_factor(L);
    if (st != SYMGEN_OK) {
        return st;
    }
    forward6(L, b, t);
    if (!all_finite(6, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        y[i] = t[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_chol6_backward(const symgen_real L[36], const symgen_real y[6], symgen_real x[6])
{
    symgen_real t[6];
    symgen_status_t st;
    int i;
    if ((L == NULL) || (y == NULL) || (x == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!all_finite(6, y)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = check_factor(L);
    if (st != SYMGEN_OK) {
        return st;
    }
    backward6(L, y, t);
    if (!all_finite(6, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        x[i] = t[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_chol6_solve(const symgen_real L[36], const symgen_real b[6], symgen_real x[6])
{
    symgen_real z[6];
    symgen_real t[6];
    symgen_status_t st;
    int i;
    if ((L == NULL) || (b == NULL) || (x == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!all_finite(6, b)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = check_factor(L);
    if (st != SYMGEN_OK) {
        return st;
    }
    forward6(L, b, z);
    backward6(L, z, t);
    if (!all_finite(6, t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < 6; ++i) {
        x[i] = t[i];
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_aat6(int n, const symgen_real *A, symgen_real M[36])
{
    symgen_real T[36];
    int i;
    int j;
    int k;
    if ((A == NULL) || (M == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!all_finite(6 * n, A)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 6; ++j) {
        for (i = j; i < 6; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < n; ++k) {
                s += A[i + 6 * k] * A[j + 6 * k];
            }
            T[i + 6 * j] = s;
            T[j + 6 * i] = s;
        }
    }
    if (!all_finite(36, T)) {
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
    symgen_real x[6];
    symgen_real y[6];
    symgen_real z[6];
    symgen_real x0;
    symgen_real mu;
    symgen_real s2;
    symgen_status_t st;
    int i;
    int j;
    int it;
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
    x0 = SYMGEN_R(1.0) / SYMGEN_SQRT(SYMGEN_R(6.0));
    for (i = 0; i < 6; ++i) {
        x[i] = x0;
    }
    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {
        symgen_real ny = SYMGEN_R(0.0);
        forward6(L, x, z);
        backward6(L, z, y);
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
    /* Rayleigh quotient mu = x^T (M_c x). */
    mu = SYMGEN_R(0.0);
    for (i = 0; i < 6; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (j = 0; j < 6; ++j) {
            s += Mc[i + 6 * j] * x[j];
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
