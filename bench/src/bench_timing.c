/* Timing loops of bench/ (not part of the runtime). Compiled by the package's library
 * builder into one shared library with the runtime and one generated model; it calls only
 * their public API, so what it times is what firmware runs:
 *   - a generated function (`<robot>_eval_Jg` or `<robot>_eval_terms`, passed by address),
 *     at every one of K states `reps` times;
 *   - `symgen_planner_step` along a planner initialised by the caller (bench/clib.py), which
 *     restarts from the caller's initial copy whenever a step does not return SYMGEN_OK
 *     (end of the path, or a failure).
 * The loops run here in C, so ctypes call overhead is not in the numbers. */
#define _POSIX_C_SOURCE 199309L
#include <time.h>

#include "symgen.h"

typedef int (*bench_jg_fn)(const symgen_real quat[4], const symgen_real *theta, symgen_real *Jg);
typedef int (*bench_terms_fn)(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out);

volatile double bench_sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* ns per evaluation of `jg` (when not NULL) or else `terms`, each of K states
 * (rows [quat(4), theta(n)]) `reps` times */
double bench_time_eval(bench_jg_fn jg, bench_terms_fn terms, int n, const symgen_real *states, int K, int reps)
{
    symgen_terms_t t;
    double acc = 0.0, t0;
    int r, k;
    t0 = now_ns();
    for (r = 0; r < reps; ++r) {
        for (k = 0; k < K; ++k) {
            const symgen_real *s = states + (long)k * (4 + n);
            (void)(jg != NULL ? jg(s, s + 4, t.Jg) : terms(s, s + 4, &t));
            acc += (double)t.Jg[0];
        }
    }
    bench_sink = acc;
    return (now_ns() - t0) / ((double)reps * (double)K);
}

/* `steps` planner steps on `work`; returns the number of OK steps and adds the restarts
 * (work = *initial again) to *restarts */
long bench_run_steps(const symgen_planner_t *initial, symgen_planner_t *work, long steps, long *restarts)
{
    symgen_step_info_t info;
    long i, ok = 0;
    for (i = 0; i < steps; ++i) {
        if (symgen_planner_step(work, &info) == SYMGEN_OK) {
            ++ok;
        } else {
            *work = *initial;
            ++*restarts;
        }
    }
    return ok;
}

/* ns per step of bench_run_steps */
double bench_time_steps(const symgen_planner_t *initial, symgen_planner_t *work, long steps, long *restarts)
{
    double t0 = now_ns();
    long ok = bench_run_steps(initial, work, steps, restarts);
    double t1 = now_ns();
    bench_sink = (double)ok;
    return (t1 - t0) / (double)steps;
}
