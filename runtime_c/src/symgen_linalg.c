/* Small dense linear algebra: see symgen_linalg.h. The public functions check their
 * arguments and call the kernels of symgen_kernels.h (at the end of this file; their inline
 * 6x6 building blocks are at the top), which the planner step also calls directly on data
 * it has validated. */
#include "internal.h"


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

/* The fixed-size substitutions written out: every sum starts from 0 and adds its terms
 * in ascending k (the contract's loops, docs/planner.md), so Z + ... is deliberate. */
#define Z SYMGEN_R(0.0)

/* The pivot rule of docs/planner.md step 6. */
static int pivot_ok(symgen_real d, symgen_real thr)
{
    return SYMGEN_IS_FINITE(d) && (d > thr);
}

static inline void forward6(const symgen_real L[36], const symgen_real rd[6],
                            const symgen_real b[6], symgen_real y[6])
{
    /* y_i = (b_i - sum_(k<i) L_ik y_k) rd_i, L_ik at L[i + 6 k]; b_0 - 0 is b_0 exactly */
    const symgen_real y0 = b[0] * rd[0];
    const symgen_real y1 = (b[1] - (Z + L[1] * y0)) * rd[1];
    const symgen_real y2 = (b[2] - (Z + L[2] * y0 + L[8] * y1)) * rd[2];
    const symgen_real y3 = (b[3] - (Z + L[3] * y0 + L[9] * y1 + L[15] * y2)) * rd[3];
    const symgen_real y4 = (b[4] - (Z + L[4] * y0 + L[10] * y1 + L[16] * y2 + L[22] * y3)) * rd[4];
    const symgen_real y5 =
        (b[5] - (Z + L[5] * y0 + L[11] * y1 + L[17] * y2 + L[23] * y3 + L[29] * y4)) * rd[5];
    y[0] = y0;
    y[1] = y1;
    y[2] = y2;
    y[3] = y3;
    y[4] = y4;
    y[5] = y5;
}

static inline void backward6(const symgen_real L[36], const symgen_real rd[6],
                             const symgen_real y[6], symgen_real x[6])
{
    /* x_i = (y_i - sum_(k>i) L_ki x_k) rd_i, k ascending; L_ki at L[k + 6 i].
     * (ctuArrayIndex: a cppcheck 2.10 false positive when it checks all configurations:
     * its whole-program pass takes the caller's buffer size from the float build and the
     * offset from the double build. The indices are constants below 6 and 36.) */
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x5 = y[5] * rd[5];
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    const symgen_real x4 = (y[4] - (Z + L[29] * x5)) * rd[4];
    const symgen_real x3 = (y[3] - (Z + L[22] * x4 + L[23] * x5)) * rd[3];
    const symgen_real x2 = (y[2] - (Z + L[15] * x3 + L[16] * x4 + L[17] * x5)) * rd[2];
    const symgen_real x1 = (y[1] - (Z + L[8] * x2 + L[9] * x3 + L[10] * x4 + L[11] * x5)) * rd[1];
    const symgen_real x0 =
        (y[0] - (Z + L[1] * x1 + L[2] * x2 + L[3] * x3 + L[4] * x4 + L[5] * x5)) * rd[0];
    x[0] = x0;
    x[1] = x1;
    x[2] = x2;
    x[3] = x3;
    x[4] = x4;
    x[5] = x5;
}

static inline void solve6(const symgen_real L[36], const symgen_real rd[6],
                          const symgen_real b[6], symgen_real x[6])
{
    symgen_real z[6];
    forward6(L, rd, b, z);
    backward6(L, rd, z, x);
}

static inline symgen_real dot6(const symgen_real a[6], const symgen_real x[6])
{
    return Z + a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + a[3] * x[3] + a[4] * x[4] + a[5] * x[5];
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
    symgen_real rd[6];
    int i;
    int j;
    if (M == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (!lower6_finite(M)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (symgen_k_chol6(M, L, rd) != SYMGEN_OK) {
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
        forward6(L, rd, b, t);
    } else if (which == 1) {
        backward6(L, rd, b, t);
    } else {
        solve6(L, rd, b, t);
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
    symgen_real rd[6];
    symgen_real s;
    symgen_status_t st;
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
    st = symgen_k_sigma6(Mc, L, rd, lambda_c2, &s);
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
    symgen_real s = acc;
    int i;
    for (i = 0; (i + 4) <= n; i += 4) {
        s += x[i];
        s += x[i + 1];
        s += x[i + 2];
        s += x[i + 3];
    }
    for (; i < n; ++i) {
        s += x[i];
    }
    return s;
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

void symgen_k_aat6(int n, const symgen_real *A, symgen_real M[36])
{
    /* The 21 sums of the lower triangle (m_ij = M_ij, i >= j) accumulate together over the
     * columns of A, each still k = 0, 1, ... from 0 as in the contract, with one load per
     * entry of A; then both triangles are written. */
    symgen_real m00 = SYMGEN_R(0.0);
    symgen_real m10 = SYMGEN_R(0.0);
    symgen_real m20 = SYMGEN_R(0.0);
    symgen_real m30 = SYMGEN_R(0.0);
    symgen_real m40 = SYMGEN_R(0.0);
    symgen_real m50 = SYMGEN_R(0.0);
    symgen_real m11 = SYMGEN_R(0.0);
    symgen_real m21 = SYMGEN_R(0.0);
    symgen_real m31 = SYMGEN_R(0.0);
    symgen_real m41 = SYMGEN_R(0.0);
    symgen_real m51 = SYMGEN_R(0.0);
    symgen_real m22 = SYMGEN_R(0.0);
    symgen_real m32 = SYMGEN_R(0.0);
    symgen_real m42 = SYMGEN_R(0.0);
    symgen_real m52 = SYMGEN_R(0.0);
    symgen_real m33 = SYMGEN_R(0.0);
    symgen_real m43 = SYMGEN_R(0.0);
    symgen_real m53 = SYMGEN_R(0.0);
    symgen_real m44 = SYMGEN_R(0.0);
    symgen_real m54 = SYMGEN_R(0.0);
    symgen_real m55 = SYMGEN_R(0.0);
    int k;
    for (k = 0; k < n; ++k) {
        const symgen_real *a = &A[6 * k];
        const symgen_real a0 = a[0];
        const symgen_real a1 = a[1];
        const symgen_real a2 = a[2];
        const symgen_real a3 = a[3];
        const symgen_real a4 = a[4];
        const symgen_real a5 = a[5];
        m00 += a0 * a0;
        m10 += a1 * a0;
        m20 += a2 * a0;
        m30 += a3 * a0;
        m40 += a4 * a0;
        m50 += a5 * a0;
        m11 += a1 * a1;
        m21 += a2 * a1;
        m31 += a3 * a1;
        m41 += a4 * a1;
        m51 += a5 * a1;
        m22 += a2 * a2;
        m32 += a3 * a2;
        m42 += a4 * a2;
        m52 += a5 * a2;
        m33 += a3 * a3;
        m43 += a4 * a3;
        m53 += a5 * a3;
        m44 += a4 * a4;
        m54 += a5 * a4;
        m55 += a5 * a5;
    }
    M[0] = m00;
    M[1] = m10;
    M[2] = m20;
    M[3] = m30;
    M[4] = m40;
    M[5] = m50;
    M[6] = m10;
    M[7] = m11;
    M[8] = m21;
    M[9] = m31;
    M[10] = m41;
    M[11] = m51;
    M[12] = m20;
    M[13] = m21;
    M[14] = m22;
    M[15] = m32;
    M[16] = m42;
    M[17] = m52;
    M[18] = m30;
    M[19] = m31;
    M[20] = m32;
    M[21] = m33;
    M[22] = m43;
    M[23] = m53;
    M[24] = m40;
    M[25] = m41;
    M[26] = m42;
    M[27] = m43;
    M[28] = m44;
    M[29] = m54;
    M[30] = m50;
    M[31] = m51;
    M[32] = m52;
    M[33] = m53;
    M[34] = m54;
    M[35] = m55;
}

symgen_status_t symgen_k_chol6(const symgen_real Mc[36], symgen_real L[36], symgen_real rd[6])
{
    /* Column by column, l_ij = L_ij in registers (Mc_ij at Mc[i + 6 j]); a first sum
     * "Mc_i0 - 0" is Mc_i0 exactly, so column 0 has no Z. */
    symgen_real trace;
    symgen_real scale;
    symgen_real thr;
    symgen_real d;
    symgen_real l00;
    symgen_real l10;
    symgen_real l20;
    symgen_real l30;
    symgen_real l40;
    symgen_real l50;
    symgen_real l11;
    symgen_real l21;
    symgen_real l31;
    symgen_real l41;
    symgen_real l51;
    symgen_real l22;
    symgen_real l32;
    symgen_real l42;
    symgen_real l52;
    symgen_real l33;
    symgen_real l43;
    symgen_real l53;
    symgen_real l44;
    symgen_real l54;
    symgen_real l55;
    trace = Z + Mc[0] + Mc[7] + Mc[14] + Mc[21] + Mc[28] + Mc[35];
    scale = trace / SYMGEN_R(6.0);
    if (!(scale > SYMGEN_REAL_TINY)) {
        scale = SYMGEN_REAL_TINY;
    }
    thr = SYMGEN_R(SYMGEN_CHOL_PIVOT_REL) * scale;

    d = Mc[0];
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l00 = SYMGEN_SQRT(d);
    l10 = Mc[1] / l00;
    l20 = Mc[2] / l00;
    l30 = Mc[3] / l00;
    l40 = Mc[4] / l00;
    l50 = Mc[5] / l00;

    d = Mc[7] - (Z + l10 * l10);
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l11 = SYMGEN_SQRT(d);
    l21 = (Mc[8] - (Z + l20 * l10)) / l11;
    l31 = (Mc[9] - (Z + l30 * l10)) / l11;
    l41 = (Mc[10] - (Z + l40 * l10)) / l11;
    l51 = (Mc[11] - (Z + l50 * l10)) / l11;

    d = Mc[14] - (Z + l20 * l20 + l21 * l21);
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l22 = SYMGEN_SQRT(d);
    l32 = (Mc[15] - (Z + l30 * l20 + l31 * l21)) / l22;
    l42 = (Mc[16] - (Z + l40 * l20 + l41 * l21)) / l22;
    l52 = (Mc[17] - (Z + l50 * l20 + l51 * l21)) / l22;

    d = Mc[21] - (Z + l30 * l30 + l31 * l31 + l32 * l32);
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l33 = SYMGEN_SQRT(d);
    l43 = (Mc[22] - (Z + l40 * l30 + l41 * l31 + l42 * l32)) / l33;
    l53 = (Mc[23] - (Z + l50 * l30 + l51 * l31 + l52 * l32)) / l33;

    d = Mc[28] - (Z + l40 * l40 + l41 * l41 + l42 * l42 + l43 * l43);
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l44 = SYMGEN_SQRT(d);
    l54 = (Mc[29] - (Z + l50 * l40 + l51 * l41 + l52 * l42 + l53 * l43)) / l44;

    d = Mc[35] - (Z + l50 * l50 + l51 * l51 + l52 * l52 + l53 * l53 + l54 * l54);
    if (!pivot_ok(d, thr)) {
        return SYMGEN_ERR_FACTOR;
    }
    l55 = SYMGEN_SQRT(d);

    L[0] = l00;
    L[1] = l10;
    L[2] = l20;
    L[3] = l30;
    L[4] = l40;
    L[5] = l50;
    L[7] = l11;
    L[8] = l21;
    L[9] = l31;
    L[10] = l41;
    L[11] = l51;
    L[14] = l22;
    L[15] = l32;
    L[16] = l42;
    L[17] = l52;
    L[21] = l33;
    L[22] = l43;
    L[23] = l53;
    L[28] = l44;
    L[29] = l54;
    L[35] = l55;
    rd[0] = SYMGEN_R(1.0) / l00;
    rd[1] = SYMGEN_R(1.0) / l11;
    rd[2] = SYMGEN_R(1.0) / l22;
    rd[3] = SYMGEN_R(1.0) / l33;
    rd[4] = SYMGEN_R(1.0) / l44;
    rd[5] = SYMGEN_R(1.0) / l55;
    return SYMGEN_OK;
}

void symgen_k_solve6(const symgen_real L[36], const symgen_real rd[6], const symgen_real b[6],
                     symgen_real x[6])
{
    solve6(L, rd, b, x);
}

symgen_real symgen_k_dot6(const symgen_real a[6], const symgen_real x[6])
{
    return dot6(a, x);
}

symgen_status_t symgen_k_sigma6(const symgen_real Mc[36], const symgen_real L[36],
                                const symgen_real rd[6], symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real x[6];
    symgen_real y[6];
    symgen_real x0;
    symgen_real mu;
    symgen_real s2;
    int i;
    int it;
    x0 = SYMGEN_R(1.0) / SYMGEN_SQRT(SYMGEN_R(6.0));
    for (i = 0; i < 6; ++i) {
        x[i] = x0;
    }
    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {
        symgen_real ny;
        solve6(L, rd, x, y);
        ny = SYMGEN_SQRT(dot6(y, y));
        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_FACTOR;
        }
        for (i = 0; i < 6; ++i) {
            x[i] = y[i] / ny;
        }
    }
    /* Rayleigh quotient mu = x^T (M_c x); row i of the symmetric M_c is its column i */
    mu = SYMGEN_R(0.0);
    for (i = 0; i < 6; ++i) {
        mu += x[i] * dot6(&Mc[6 * i], x);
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
