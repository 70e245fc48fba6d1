/* The one shared header of the runtime's C unit tests (runtime_c/tests/test_*.c, one
 * executable; test_main.c runs every module's tests and prints "N passed, N failed" last).
 * Tolerances follow the precision (TOL(double, float)). */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H

#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "toy_model.h"

extern int g_passed;
extern int g_failed;

#define CHECK(cond)                                                                  \
    do {                                                                             \
        if (cond) {                                                                  \
            ++g_passed;                                                              \
        } else {                                                                     \
            ++g_failed;                                                              \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                   \
        }                                                                            \
    } while (0)

#define CHECK_ST(call, expected) CHECK((call) == (expected))

/* tolerance: tight in double, loose in float */
#if SYMGEN_REAL_IS_FLOAT
#define TOL(d, f) SYMGEN_R(f)
#else
#define TOL(d, f) SYMGEN_R(d)
#endif

#define SENTINEL SYMGEN_R(12345.0)

static inline symgen_real nan_value(void)
{
    volatile symgen_real z = SYMGEN_R(0.0);
    return z / z;
}

static inline symgen_real inf_value(void)
{
    volatile symgen_real z = SYMGEN_R(0.0);
    return SYMGEN_R(1.0) / z;
}

static inline int near(symgen_real a, symgen_real b, symgen_real tol)
{
    return SYMGEN_FABS(a - b) <= tol;
}

static inline int near_n(int n, const symgen_real *a, const symgen_real *b, symgen_real tol)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!near(a[i], b[i], tol)) {
            return 0;
        }
    }
    return 1;
}

static inline void fill(int n, symgen_real *x, symgen_real v)
{
    int i;
    for (i = 0; i < n; ++i) {
        x[i] = v;
    }
}

static inline int all_eq(int n, const symgen_real *x, symgen_real v)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] == v)) {
            return 0;
        }
    }
    return 1;
}

/* test_main.c: matrices with known properties */
/* C = A B for column-major A (r x m), B (m x c). */
void matmul(int r, int m, int c, const symgen_real *A, const symgen_real *B, symgen_real *C);
/* A deterministic orthogonal n x n matrix (Gram-Schmidt of a fixed full-rank matrix). */
void orthogonal(int n, int seed, symgen_real *Q);
/* A (6 x n) = U diag(s) V^T[0:6, :] with known singular values s (6). n >= 6. */
void make_svd_matrix(int n, const symgen_real s[6], symgen_real *A);
/* A (6 x n) = U diag(s) V^T[0:6, :] for given orthogonal U (6 x 6) and V (n x n), column-major. */
void svd_matrix(int n, const symgen_real *U, const symgen_real s[6], const symgen_real *V, symgen_real *A);
/* R = Rz(a) Ry(b) Rx(g). */
void rot_zyx(symgen_real a, symgen_real b, symgen_real g, symgen_real R[9]);

/* test_planner.c: the planner fixture on the toy model */
extern const symgen_real THETA0[7];
extern const symgen_real QUAT0[4];
/* A valid configuration of `mode` for toy_model from THETA0, QUAT0. */
symgen_config_t base_config(int mode);
/* Two planners with the same STATE: every byte before the scratch area. */
int same_state(const symgen_planner_t *a, const symgen_planner_t *b);
/* Run to the end; returns the status that stopped the run (SYMGEN_ERR_DONE when complete). */
symgen_status_t run_all(symgen_planner_t *pl, symgen_step_info_t *last_ok, int32_t *steps);

/* the modules */
void test_linalg(void);
void test_quaternions(void);
void test_rotation_helpers(void);
void test_trig(void);
void test_profile(void);
void test_dls(void);
void test_planner(void);
void test_planner_init(void);
void test_modes(void);
void test_multi_ee(void);
void test_abi(void);
void test_adversarial(void);

#endif /* TEST_UTIL_H */
