/* Driver for instruction counts under valgrind (bench/callgrind.py), linked with the bench
 * library (bench/clib.py: runtime + generated model + bench_timing.c):
 *   valgrind --tool=callgrind --toggle-collect=symgen_planner_step ./callgrind_main step MODEL INIT STEPS
 *   valgrind --tool=callgrind --toggle-collect=FUNC ./callgrind_main jg FUNC STATES K REPS
 * MODEL: the generated `const symgen_model_t` symbol (e.g. xu2008_model); INIT: a binary
 * file written by bench/clib.py: int32 n, int32 sizeof(symgen_config_t), the config bytes,
 * theta0 (n reals), quat0 (4 reals); FUNC: a generated `<robot>_eval_Jg`; STATES: K rows of
 * quat(4) theta(n). Steps that end the path restart the planner (outside the counted
 * function).
 * Static build (bench/arith_bound.py: -static -no-pie, so that callgrind's instruction
 * addresses are objdump's): -DBENCH_STATIC_HEADER='"xu2008_model.h"'
 * -DBENCH_STATIC_SYMBOLS='X(xu2008_model) X(xu2008_eval_Jg)' names the symbols looked up,
 * without dlsym. */
#define _GNU_SOURCE
#ifdef BENCH_STATIC_HEADER
#include BENCH_STATIC_HEADER
#else
#include <dlfcn.h>
#endif
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "symgen.h"

typedef int (*bench_jg_fn)(const symgen_real quat[4], const symgen_real *theta, symgen_real *Jg);
typedef int (*bench_terms_fn)(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out);
long bench_run_steps(const symgen_planner_t *initial, symgen_planner_t *work, long steps, long *restarts);
double bench_time_eval(bench_jg_fn jg, bench_terms_fn terms, int n, const symgen_real *states, int K, int reps);

#define MAXV 65536
static symgen_real vals[MAXV];
static symgen_planner_t initial, work;

static void *symbol(const char *name)
{
#ifdef BENCH_STATIC_SYMBOLS
#define X(sym) if (strcmp(name, #sym) == 0) return (void *)(uintptr_t)&sym;
    BENCH_STATIC_SYMBOLS
#undef X
    void *p = NULL;
#else
    void *p = dlsym(RTLD_DEFAULT, name);
#endif
    if (p == NULL) fprintf(stderr, "no symbol %s\n", name);
    return p;
}

static int step(const char *model_name, const char *init_path, long steps)
{
    const symgen_model_t *model = (const symgen_model_t *)symbol(model_name);
    symgen_config_t cfg;
    symgen_real theta0[SYMGEN_MAX_N], quat0[4];
    int32_t head[2];
    long restarts = 0, ok;
    symgen_status_t st;
    FILE *f = fopen(init_path, "rb");
    int good = f != NULL && fread(head, sizeof head, 1, f) == 1 && head[0] >= 1 &&
               head[0] <= SYMGEN_MAX_N && head[1] == (int32_t)sizeof cfg &&
               fread(&cfg, sizeof cfg, 1, f) == 1 &&
               fread(theta0, sizeof theta0[0], (size_t)head[0], f) == (size_t)head[0] &&
               fread(quat0, sizeof quat0[0], 4, f) == 4;
    if (f != NULL) fclose(f);
    if (model == NULL || !good) {
        fprintf(stderr, "bad model symbol or init file %s\n", init_path);
        return 2;
    }
    st = symgen_planner_init(&initial, model, &cfg, theta0, quat0);
    if (st != SYMGEN_OK) {
        fprintf(stderr, "symgen_planner_init: %d\n", (int)st);
        return 1;
    }
    work = initial;
    ok = bench_run_steps(&initial, &work, steps, &restarts);
    printf("{\"calls\": %ld, \"ok\": %ld, \"restarts\": %ld}\n", steps, ok, restarts);
    return 0;
}

static int jg(const char *fn_name, const char *states_path, int K, int reps, int n)
{
    bench_jg_fn fn = (bench_jg_fn)(uintptr_t)symbol(fn_name);
    int len = 0;
    double v;
    FILE *f = fopen(states_path, "r");
    while (f != NULL && len < MAXV && fscanf(f, "%lf", &v) == 1) vals[len++] = (symgen_real)v;
    if (f != NULL) fclose(f);
    if (fn == NULL || K < 1 || len != K * (4 + n)) return 2;
    (void)bench_time_eval(fn, NULL, n, vals, K, reps);
    printf("{\"calls\": %d}\n", K * reps);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "step") == 0) return step(argv[2], argv[3], atol(argv[4]));
    if (argc == 7 && strcmp(argv[1], "jg") == 0)
        return jg(argv[2], argv[3], atoi(argv[4]), atoi(argv[5]), atoi(argv[6]));
    fprintf(stderr, "usage: %s step MODEL INIT STEPS | jg FUNC STATES K REPS N\n", argv[0]);
    return 2;
}
