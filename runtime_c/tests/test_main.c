/* Unit tests of the symgen runtime: runs every module (test_<module>.c) and prints
 * "N passed, N failed" last; exit status 0 when nothing failed. */
#include "test_util.h"

int g_passed = 0;
int g_failed = 0;

/* C = A B for column-major A (r x m), B (m x c). */
void matmul(int r, int m, int c, const symgen_real *A, const symgen_real *B, symgen_real *C)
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
void orthogonal(int n, int seed, symgen_real *Q)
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

void svd_matrix(int n, const symgen_real *U, const symgen_real s[6], const symgen_real *V, symgen_real *A)
{
    int i;
    int j;
    int k;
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

/* A (6 x n) = U diag(s) V^T[0:6, :] with known singular values s (6). n >= 6. */
void make_svd_matrix(int n, const symgen_real s[6], symgen_real *A)
{
    symgen_real U[36];
    symgen_real V[SYMGEN_MAX_N * SYMGEN_MAX_N];
    orthogonal(6, 1, U);
    orthogonal(n, 2, V);
    svd_matrix(n, U, s, V, A);
}

void rot_zyx(symgen_real a, symgen_real b, symgen_real g, symgen_real R[9])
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

int main(void)
{
    test_linalg();
    test_quaternions();
    test_rotation_helpers();
    test_trig();
    test_profile();
    test_dls();
    test_planner_init();
    test_planner();
    test_modes();
    test_multi_ee();
    test_abi();
    test_adversarial();
    printf("%d passed, %d failed\n", g_passed, g_failed);
    return (g_failed == 0) ? 0 : 1;
}
