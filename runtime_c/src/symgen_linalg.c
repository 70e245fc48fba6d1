/* Small dense linear algebra (internal.h): the kernels, which the planner step calls
 * directly on data it has validated; the DLS kernels for any task dimension m (loops) with
 * the generated unrolled code for m = 6 (kernels_unrolled.h). */
#include "internal.h"


/* The pivot rule of docs/planner.md step 6. */
static int symgen_k_pivot_ok(symgen_real d, symgen_real thr)
{
    return SYMGEN_IS_FINITE(d) && (d > thr);
}

/* the kernels below unrolled for m = 6 (generated: runtime_c/gen_kernels.py) */
#include "kernels_unrolled.h"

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
