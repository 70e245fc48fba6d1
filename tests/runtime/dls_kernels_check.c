/* A generated model's straight-line DLS kernels (<robot>_dls.c, symgen/codegen/dls_kernels.py)
 * against the runtime's loop kernels they write out (symgen_k_qr_loops, symgen_k_qr_apply_loops
 * in runtime_c/src/symgen_linalg.c), bit for bit: tests/runtime/test_dls_kernels.py builds this
 * with the runtime, one generated folder and -DMODEL=<robot>_model, and runs it.
 *
 * For every entry of MODEL.dls and many task matrices A (m x n: random, rows scaled over 12
 * orders of magnitude, nearly dependent rows, a repeated row, a zero row, an entry whose
 * square overflows) at lam = 0 and lam > 0: the same status; on SYMGEN_OK the same tau, rd,
 * lower triangle of L and reflectors (rows k..hi_k of column k of V, hi_k = n + k for lam > 0,
 * n - 1 for lam = 0), and the same qdot and y from the apply, compared with memcmp.
 * Prints one line "KERNEL m <m> cases <c> ok <o> factor <f> nonfinite <x>" per entry, then
 * "PASS" (exit 0), or the first difference (exit 1). */
#include <float.h>
#include <stdio.h>
#include <string.h>

#include "symgen.h"
#include "internal.h"

extern const symgen_model_t MODEL;

static unsigned long lcg_state = 12345ul;

/* uniform in [-1, 1) */
static symgen_real uniform(void)
{
    lcg_state = (lcg_state * 1103515245ul + 12345ul) & 0x7ffffffful;
    return (symgen_real)((double)lcg_state / 1073741824.0 - 1.0);
}

static int same_factor(int m, int n, symgen_real lam, const symgen_dls_work_t *a, const symgen_dls_work_t *b)
{
    int i;
    int k;
    int ok = (memcmp(a->tau, b->tau, (size_t)m * sizeof a->tau[0]) == 0)
             && (memcmp(a->rd, b->rd, (size_t)m * sizeof a->rd[0]) == 0);
    for (k = 0; k < m; ++k) {
        const int hi = (lam > (symgen_real)0.0) ? (n + k) : (n - 1);
        for (i = k; i < m; ++i) {
            ok = ok && (memcmp(&a->L[i + m * k], &b->L[i + m * k], sizeof a->L[0]) == 0);
        }
        for (i = k; i <= hi; ++i) {
            ok = ok && (memcmp(&a->V[i + (n + m) * k], &b->V[i + (n + m) * k], sizeof a->V[0]) == 0);
        }
    }
    return ok;
}

/* The task matrix of case c (m x n, leading dimension m). */
static void make_case(int c, int m, int n, symgen_real *A)
{
    const symgen_real big = (symgen_real)(SYMGEN_REAL_IS_FLOAT ? 1e30 : 1e200);
    int i;
    int j;
    for (j = 0; j < n; ++j) {
        for (i = 0; i < m; ++i) {
            A[i + m * j] = uniform();
        }
    }
    switch (c % 8) {
    case 1: /* rows scaled over 12 orders of magnitude */
        for (i = 0; i < m; ++i) {
            symgen_real s = (symgen_real)1.0;
            int p;
            for (p = 0; p < (i * 12) / m; ++p) {
                s *= (symgen_real)0.1;
            }
            for (j = 0; j < n; ++j) {
                A[i + m * j] *= s;
            }
        }
        break;
    case 2: /* the last row nearly the first */
        for (j = 0; j < n; ++j) {
            A[(m - 1) + m * j] = A[m * j] + (symgen_real)1e-7 * uniform();
        }
        break;
    case 3: /* a repeated row */
        for (j = 0; j < n; ++j) {
            A[(m - 1) + m * j] = A[m * j];
        }
        break;
    case 4: /* a zero row */
        for (j = 0; j < n; ++j) {
            A[(m / 2) + m * j] = (symgen_real)0.0;
        }
        break;
    case 5: /* a row norm that overflows */
        A[m / 2] = big;
        break;
    default:
        break;
    }
}

int main(void)
{
    static const symgen_real lams[4] = { (symgen_real)0.0, (symgen_real)1e-3, (symgen_real)0.05, (symgen_real)0.5 };
    static symgen_dls_work_t w1;
    static symgen_dls_work_t w2;
    const int n = MODEL.n;
    int e;
    if (MODEL.n_dls < 1) {
        printf("MODEL has no DLS kernels\n");
        return 1;
    }
    for (e = 0; e < MODEL.n_dls; ++e) {
        const symgen_dls_kernel_t *kern = &MODEL.dls[e];
        const int m = kern->m;
        int counts[3] = { 0, 0, 0 };
        int c;
        for (c = 0; c < 200; ++c) {
            symgen_real A[SYMGEN_MAX_M * SYMGEN_MAX_N];
            symgen_real z[SYMGEN_MAX_M];
            symgen_real q1[SYMGEN_MAX_N];
            symgen_real q2[SYMGEN_MAX_N];
            const symgen_real lam = lams[(c / 8) % 4];
            symgen_status_t s1;
            symgen_status_t s2;
            int i;
            make_case(c, m, n, A);
            for (i = 0; i < m; ++i) {
                z[i] = uniform();
            }
            memset(&w1, 0x5a, sizeof w1); /* whatever is not written must not be read */
            memset(&w2, 0xa5, sizeof w2);
            s1 = ((lam > (symgen_real)0.0) ? kern->qr_damped : kern->qr_undamped)(
                A, lam, (symgen_real)SYMGEN_PIVOT_REL, SYMGEN_REAL_TINY, &w1);
            s2 = symgen_k_qr_loops(m, n, A, lam, &w2);
            if (s1 != s2) {
                printf("MISMATCH m %d case %d lam %g: status %s (kernel) vs %s (loops)\n", m, c, (double)lam,
                       symgen_status_name(s1), symgen_status_name(s2));
                return 1;
            }
            if (s1 != SYMGEN_OK) {
                counts[(s1 == SYMGEN_ERR_FACTOR) ? 1 : 2] += 1;
                continue;
            }
            counts[0] += 1;
            if (!same_factor(m, n, lam, &w1, &w2)) {
                printf("MISMATCH m %d case %d lam %g: the factors differ\n", m, c, (double)lam);
                return 1;
            }
            ((lam > (symgen_real)0.0) ? kern->apply_damped : kern->apply_undamped)(&w1, z, q1);
            symgen_k_qr_apply_loops(m, n, lam, &w2, z, q2);
            if ((memcmp(q1, q2, (size_t)n * sizeof q1[0]) != 0)
                || (memcmp(w1.y, w2.y, (size_t)(n + m) * sizeof w1.y[0]) != 0)) {
                printf("MISMATCH m %d case %d lam %g: the applies differ\n", m, c, (double)lam);
                return 1;
            }
        }
        printf("KERNEL m %d cases %d ok %d factor %d nonfinite %d\n", m, 200, counts[0], counts[1], counts[2]);
    }
    printf("PASS\n");
    return 0;
}
