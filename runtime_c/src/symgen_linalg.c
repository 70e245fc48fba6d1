/* Small dense linear algebra (internal.h): the kernels, which the planner step calls
 * directly on data it has validated; the DLS kernels for any task dimension m (loops) with
 * the generated unrolled code for m = 6 (kernels_unrolled.h). */
#include "internal.h"


/* The pivot rule of docs/planner.md step 6. */
static int symgen_k_pivot_ok(symgen_real d, symgen_real thr)
{
    return SYMGEN_IS_FINITE(d) && (d > thr);
}

/* The long sums run over SYMGEN_SUM_ACC = 2 independent accumulators (internal.h): the
 * term at position p of a sum goes to accumulator p mod 2, both start from 0, the result is
 * a0 + a1. The loops below are written for exactly 2 (two named accumulators, which every
 * compiler keeps in registers; an accumulator array indexed p mod 2 was kept in memory),
 * as runtime_c/gen_kernels.py writes the unrolled kernels for the same 2. */
#if SYMGEN_SUM_ACC != 2
#error "symgen_linalg.c's loop kernels are written for SYMGEN_SUM_ACC 2"
#endif

/* x_lo y_lo + ... + x_hi y_hi (0 for hi < lo): terms lo, lo + 2, ... into a0, the others
 * into a1, in ascending order. */
static inline symgen_real acc_dot(int lo, int hi, const symgen_real *x, const symgen_real *y)
{
    symgen_real a0 = SYMGEN_R(0.0);
    symgen_real a1 = SYMGEN_R(0.0);
    int i;
    for (i = lo; i < hi; i += 2) {
        a0 += x[i] * y[i];
        a1 += x[i + 1] * y[i + 1];
    }
    if (i == hi) {
        a0 += x[i] * y[i];
    }
    return a0 + a1;
}

/* The squares of x_0 .. x_(len-1) as the next terms of a longer sum over *a0, *a1 (the
 * sigma bound's Frobenius norms over a triangle, column by column): *odd says that the
 * next term goes to *a1; on return it says the same for the term after these. */
static inline void acc_sq_run(symgen_real *a0, symgen_real *a1, int *odd, const symgen_real *x, int len)
{
    symgen_real s0 = *a0;
    symgen_real s1 = *a1;
    int i = 0;
    if ((*odd != 0) && (len > 0)) {
        s1 += x[0] * x[0];
        i = 1;
    }
    /* now the term at i goes to s0 */
    for (; (i + 1) < len; i += 2) {
        s0 += x[i] * x[i];
        s1 += x[i + 1] * x[i + 1];
    }
    if (i < len) {
        s0 += x[i] * x[i];
        *odd = 1;
    } else if (len > 0) {
        *odd = 0;
    }
    *a0 = s0;
    *a1 = s1;
}

/* c_i -= t x_i for i = 0..cnt-1 (independent updates: any order gives the same values). */
static inline void axpy_run(int cnt, symgen_real t, const symgen_real *restrict x, symgen_real *restrict c)
{
    int i;
    for (i = 0; i < cnt; ++i) {
        c[i] -= t * x[i];
    }
}

/* x_0 y_0 + ... + x_(cnt-1) y_(cnt-1) and the same with z, together (x loaded once for
 * both): each sum over two accumulators, the even terms into the first, the odd ones into
 * the second, as acc_dot from lo = 0. */
static inline void acc_dot_pair(int cnt, const symgen_real *x, const symgen_real *y, const symgen_real *z,
                                symgen_real *dy, symgen_real *dz)
{
    symgen_real a0 = SYMGEN_R(0.0);
    symgen_real a1 = SYMGEN_R(0.0);
    symgen_real b0 = SYMGEN_R(0.0);
    symgen_real b1 = SYMGEN_R(0.0);
    int i;
    for (i = 0; (i + 1) < cnt; i += 2) {
        const symgen_real x0 = x[i];
        const symgen_real x1 = x[i + 1];
        a0 += x0 * y[i];
        a1 += x1 * y[i + 1];
        b0 += x0 * z[i];
        b1 += x1 * z[i + 1];
    }
    if (i < cnt) {
        a0 += x[i] * y[i];
        b0 += x[i] * z[i];
    }
    *dy = a0 + a1;
    *dz = b0 + b1;
}

/* c_i -= t x_i and d_i -= u x_i for i = 0..cnt-1 (x loaded once for both). */
static inline void axpy_pair(int cnt, symgen_real t, symgen_real u, const symgen_real *restrict x,
                             symgen_real *restrict c, symgen_real *restrict d)
{
    int i;
    for (i = 0; i < cnt; ++i) {
        const symgen_real x0 = x[i];
        c[i] -= t * x0;
        d[i] -= u * x0;
    }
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

/* The damped factor of docs/planner.md step 6: Householder QR of the (n + m) x m matrix
 * B = [A^T; lam I] (never formed in full). Reflector k acts on the rows k..hi_k of B,
 * hi_k = n + k (lam > 0: the rows of A^T below k and the damping rows filled so far) or
 * n - 1 (lam = 0); every sum from 0 in ascending row order. The pivot threshold of column k
 * is relative to that column's own norm |a_k|^2 + lam^2 (a_k: row k of A), so the rule is
 * invariant to row scaling, as the factorisation is. */
symgen_status_t symgen_k_qr_loops(int m, int n, const symgen_real *A, symgen_real lam, symgen_dls_work_t *w)
{
    const int ld = n + m;
    const int lam_rows = (lam > SYMGEN_R(0.0)) ? 1 : 0;
    symgen_real thr[SYMGEN_MAX_M];
    int i;
    int j;
    int k;
    for (j = 0; j < m; ++j) {
        symgen_real *v = &w->V[ld * j];
        symgen_real nb = lam * lam;
        for (i = 0; i < n; ++i) {
            v[i] = A[j + m * i];
            nb += v[i] * v[i];
        }
        if (lam_rows != 0) { /* the damping rows (read only when lam > 0); one select per
                              * entry (a plain zero loop becomes a memset call, which a
                              * small libc runs byte by byte) */
            for (i = 0; i < m; ++i) {
                v[n + i] = (i == j) ? lam : SYMGEN_R(0.0);
            }
        }
        if (!SYMGEN_IS_FINITE(nb)) {
            return SYMGEN_ERR_NONFINITE;
        }
        if (!(nb > SYMGEN_REAL_TINY)) {
            nb = SYMGEN_REAL_TINY;
        }
        thr[j] = SYMGEN_R(SYMGEN_PIVOT_REL) * nb;
    }
    for (k = 0; k < m; ++k) {
        symgen_real *v = &w->V[ld * k];
        const int hi = lam_rows ? (n + k) : (n - 1);
        symgen_real s;
        symgen_real x0;
        symgen_real alpha;
        symgen_real tau;
        if (k > hi) { /* lam = 0 and m > n: nothing left below the diagonal, R_kk = 0 */
            return SYMGEN_ERR_FACTOR;
        }
        x0 = v[k];
        s = acc_dot(k, hi, v, v);
        /* R_kk^2 = s is the pivot d_k of the Cholesky factor of B^T B = A A^T + lam^2 I */
        if (!symgen_k_pivot_ok(s, thr[k])) {
            return SYMGEN_ERR_FACTOR;
        }
        alpha = SYMGEN_SQRT(s);
        if (x0 >= SYMGEN_R(0.0)) {
            alpha = -alpha;
        }
        v[k] = x0 - alpha;               /* |v_k| = |x0| + |alpha|: no cancellation */
        tau = SYMGEN_R(-1.0) / (alpha * v[k]); /* 2 / (v^T v) */
        w->tau[k] = tau;
        w->L[k + m * k] = alpha;
        w->rd[k] = SYMGEN_R(1.0) / alpha;
        /* the columns right of k two at a time (v loaded once for both; each column's
         * operations as for one column), then the last one; c, d from row k */
        for (j = k + 1; (j + 1) < m; j += 2) {
            symgen_real *c = &w->V[ld * j + k];
            symgen_real *d = c + ld;
            symgen_real sc;
            symgen_real sd;
            symgen_real t;
            symgen_real u;
            /* the rows below k first: they do not wait for alpha (the square root) */
            acc_dot_pair(hi - k, &v[k + 1], &c[1], &d[1], &sc, &sd);
            t = (sc + v[k] * c[0]) * tau;
            u = (sd + v[k] * d[0]) * tau;
            axpy_pair(hi - k + 1, t, u, &v[k], c, d);
            w->L[j + m * k] = c[0]; /* L = R^T: L_jk = R_kj */
            w->L[j + 1 + m * k] = d[0];
        }
        if (j < m) {
            symgen_real *c = &w->V[ld * j + k];
            const symgen_real t = (acc_dot(0, hi - k - 1, &v[k + 1], &c[1]) + v[k] * c[0]) * tau;
            axpy_run(hi - k + 1, t, &v[k], c);
            w->L[j + m * k] = c[0];
        }
    }
    return SYMGEN_OK;
}

void symgen_k_qr_apply_loops(int m, int n, symgen_real lam, symgen_dls_work_t *w, const symgen_real *z,
                             symgen_real *qdot)
{
    const int ld = n + m;
    const int lam_rows = (lam > SYMGEN_R(0.0)) ? 1 : 0;
    symgen_real *y = w->y;
    int i;
    int k;
    for (i = 0; i < ld; ++i) {
        y[i] = (i < m) ? z[i] : SYMGEN_R(0.0);
    }
    for (k = m - 1; k >= 0; --k) {
        const symgen_real *v = &w->V[ld * k + k];
        const int cnt = (lam_rows ? (n + k) : (n - 1)) - k + 1; /* rows k..hi */
        axpy_run(cnt, acc_dot(0, cnt - 1, v, &y[k]) * w->tau[k], v, &y[k]);
    }
    for (i = 0; i < n; ++i) {
        qdot[i] = y[i];
    }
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
    /* two rows at a time (each x_j loaded once for both), then the last one */
    for (i = 0; (i + 1) < m; i += 2) {
        symgen_real s = SYMGEN_R(0.0);
        symgen_real t = SYMGEN_R(0.0);
        for (j = 0; j < n; ++j) {
            s += A[i + m * j] * x[j];
            t += A[i + 1 + m * j] * x[j];
        }
        y[i] = s;
        y[i + 1] = t;
    }
    if (i < m) {
        symgen_real s = SYMGEN_R(0.0);
        for (j = 0; j < n; ++j) {
            s += A[i + m * j] * x[j];
        }
        y[i] = s;
    }
}

symgen_status_t symgen_k_sigma_loops(int m, const symgen_real *L, const symgen_real *rd,
                                     symgen_real lambda_c2, symgen_real eps, symgen_real *sigma)
{
    /* W = R^-1 = L^-T (upper triangle, column-major, leading dimension m): W_ii = rd_i,
     * W_ij = -rd_i sum_(k=i+1..j) L_ki W_kj (k ascending) for i < j, rows from the bottom */
    symgen_real W[SYMGEN_MAX_M * SYMGEN_MAX_M];
    symgen_real x[SYMGEN_MAX_M];
    symgen_real y[SYMGEN_MAX_M];
    symgen_real z[SYMGEN_MAX_M];
    symgen_real ny;
    int i;
    int j;
    int k;
    int it;
    for (j = 0; j < m; ++j) {
        symgen_real *wj = &W[m * j];
        wj[j] = rd[j];
        for (i = j - 1; i >= 0; --i) {
            const symgen_real *li = &L[m * i];
            symgen_real s = SYMGEN_R(0.0);
            /* k descending: the entry computed last (W_(i+1)j) comes last in the sum */
            for (k = j; k > i; --k) {
                s += li[k] * wj[k];
            }
            wj[i] = -(rd[i] * s);
        }
    }
    /* the bound: when it shows sigma >= eps, no sweeps. |W|_F^2 over W's columns (rows
     * 0..j), |L|_F^2 over L's columns (rows i..m-1), each one sum over 2 accumulators in
     * that order */
    {
        symgen_real w0 = SYMGEN_R(0.0);
        symgen_real w1 = SYMGEN_R(0.0);
        symgen_real r0 = SYMGEN_R(0.0);
        symgen_real r1 = SYMGEN_R(0.0);
        int wodd = 0;
        int rodd = 0;
        for (j = 0; j < m; ++j) {
            acc_sq_run(&w0, &w1, &wodd, &W[m * j], j + 1);
        }
        for (i = 0; i < m; ++i) {
            acc_sq_run(&r0, &r1, &rodd, &L[i + m * i], m - i);
        }
        if (symgen_k_sigma_bound(m, w0 + w1, r0 + r1, lambda_c2, eps, sigma)) {
            return SYMGEN_OK;
        }
    }
    /* the start x = e_k0, k0 the first row of W with the largest norm: (W W^T)_k0k0, the
     * largest diagonal entry of M_c^-1, is >= trace(M_c^-1) / m >= 1 / (m mu_min) (internal.h) */
    {
        symgen_real best = -SYMGEN_R(1.0);
        int k0 = 0;
        for (i = 0; i < m; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (j = i; j < m; ++j) {
                s += W[i + m * j] * W[i + m * j];
            }
            if (s > best) {
                best = s;
                k0 = i;
            }
        }
        for (i = 0; i < m; ++i) {
            x[i] = (i == k0) ? SYMGEN_R(1.0) : SYMGEN_R(0.0);
        }
    }
    ny = SYMGEN_R(0.0);
    for (it = 0; it < SYMGEN_SIGMA_ITERATIONS; ++it) {
        symgen_real r;
        /* y = M_c^-1 x = W (W^T x): two triangular products, every entry an independent sum */
        for (j = 0; j < m; ++j) {
            symgen_real s = SYMGEN_R(0.0);
            for (i = 0; i <= j; ++i) {
                s += W[i + m * j] * x[i];
            }
            z[j] = s;
        }
        for (i = 0; i < m; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (j = i; j < m; ++j) {
                s += W[i + m * j] * z[j];
            }
            y[i] = s;
        }
        ny = SYMGEN_SQRT(symgen_k_dot_loops(m, y, y));
        if (!SYMGEN_IS_FINITE(ny) || !(ny > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_FACTOR;
        }
        r = SYMGEN_R(1.0) / ny;
        for (i = 0; i < m; ++i) {
            x[i] = y[i] * r;
        }
    }
    /* mu = 1 / |M_c^-1 x| of the last sweep's unit x: mu_min <= mu <= m mu_min (internal.h) */
    return symgen_k_sigma_finish(SYMGEN_R(1.0) / ny, lambda_c2, sigma);
}

/* ---- the kernels the runtime calls: the unrolled (generated) code when there is one for
 * m, the loops otherwise (the same operations either way) ---- */

void symgen_k_forward(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b, symgen_real *z)
{
    if (!symgen_k_forward_fixed(m, L, rd, b, z)) {
        symgen_k_forward_loops(m, L, rd, b, z);
    }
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

symgen_status_t symgen_k_sigma(int m, const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2,
                               symgen_real eps, symgen_real *sigma)
{
    symgen_status_t st = SYMGEN_OK;
    if (!symgen_k_sigma_fixed(m, L, rd, lambda_c2, eps, sigma, &st)) {
        st = symgen_k_sigma_loops(m, L, rd, lambda_c2, eps, sigma);
    }
    return st;
}

void symgen_k_av(int m, int n, const symgen_real *A, const symgen_real *x, symgen_real *y)
{
    if (!symgen_k_av_fixed(m, n, A, x, y)) {
        symgen_k_av_loops(m, n, A, x, y);
    }
}
