/* Timing harness for one generated model (bench/, not part of the runtime).
 * Built as a shared library together with <robot>_expr.c and <robot>_model.c:
 *   cc -O2 -std=c99 -fPIC -shared -DBENCH_PREFIX=<robot> ...
 * The timing loops run here in C, so ctypes call overhead is not in the numbers:
 * each bench_time_* call evaluates every one of K states `reps` times and returns the
 * elapsed wall time in ns divided by the number of evaluations. */
#define _POSIX_C_SOURCE 199309L
#include <time.h>

#include "symgen_model.h"

#define BENCH_CAT2(a, b) a##b
#define BENCH_CAT(a, b) BENCH_CAT2(a, b)
#define BENCH_FN(suffix) BENCH_CAT(BENCH_PREFIX, suffix)

/* prototypes of the generated glue (the model header's names depend on the prefix) */
int BENCH_FN(_eval_Jg)(const symgen_real quat[4], const symgen_real *theta, symgen_real *Jg);
int BENCH_FN(_eval_terms)(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out);
extern const symgen_model_t BENCH_FN(_model);

volatile double bench_sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

int bench_n(void) { return BENCH_FN(_model).n; }

int bench_eval_jg(const double *quat, const double *theta, double *jg)
{
    return BENCH_FN(_eval_Jg)(quat, theta, jg);
}

/* terms packed as Hs(9) H(3n) Jg(6n) Jlm_w(3n) p_e(3) R_e(9) r_0(3) */
int bench_eval_terms(const double *quat, const double *theta, double *out)
{
    symgen_terms_t t;
    int n = BENCH_FN(_model).n, i, k = 0, rc = BENCH_FN(_eval_terms)(quat, theta, &t);
    for (i = 0; i < 9; ++i) out[k++] = t.Hs[i];
    for (i = 0; i < 3 * n; ++i) out[k++] = t.H[i];
    for (i = 0; i < 6 * n; ++i) out[k++] = t.Jg[i];
    for (i = 0; i < 3 * n; ++i) out[k++] = t.Jlm_w[i];
    for (i = 0; i < 3; ++i) out[k++] = t.p_e[i];
    for (i = 0; i < 9; ++i) out[k++] = t.R_e[i];
    for (i = 0; i < 3; ++i) out[k++] = t.r_0[i];
    return rc;
}

/* states: K rows of [quat(4), theta(n)] */
double bench_time_jg(const double *states, int K, int reps)
{
    double jg[6 * SYMGEN_MAX_N], acc = 0.0, t0, t1;
    int n = BENCH_FN(_model).n, r, k;
    t0 = now_ns();
    for (r = 0; r < reps; ++r) {
        for (k = 0; k < K; ++k) {
            const double *s = states + (long)k * (4 + n);
            (void)BENCH_FN(_eval_Jg)(s, s + 4, jg);
            acc += jg[0];
        }
    }
    t1 = now_ns();
    bench_sink = acc;
    return (t1 - t0) / ((double)reps * (double)K);
}

double bench_time_terms(const double *states, int K, int reps)
{
    symgen_terms_t t;
    double acc = 0.0, t0, t1;
    int n = BENCH_FN(_model).n, r, k;
    t0 = now_ns();
    for (r = 0; r < reps; ++r) {
        for (k = 0; k < K; ++k) {
            const double *s = states + (long)k * (4 + n);
            (void)BENCH_FN(_eval_terms)(s, s + 4, &t);
            acc += t.Jg[0];
        }
    }
    t1 = now_ns();
    bench_sink = acc;
    return (t1 - t0) / ((double)reps * (double)K);
}
