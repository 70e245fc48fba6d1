/* Driver for instruction counts under valgrind (bench/callgrind.py), linked with
 * bench_model.o (and bench_planner.o + the runtime for `step`):
 *   valgrind --tool=callgrind --toggle-collect=symgen_planner_step ./callgrind_main step CFG STEPS
 *   valgrind --tool=callgrind --toggle-collect=lean_step ./callgrind_main lean CFG STEPS
 *   valgrind --tool=callgrind --toggle-collect=<robot>_eval_Jg ./callgrind_main jg STATES K REPS
 * CFG: the numbers of bench_planner.c's configuration array; STATES: K rows of quat(4)
 * theta(n). Steps that end the path restart the planner (outside the toggled function). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef BENCH_WITH_PLANNER
int bench_planner_setup(const double *c, int len);
long bench_run_steps(long steps);
long bench_restarts(void);
long bench_lean_run(long steps);
void bench_lean_reset(void);
#endif
int bench_n(void);
int bench_eval_jg(const double *quat, const double *theta, double *jg);

#define MAXV 65536
static double vals[MAXV];

static int read_numbers(const char *path)
{
    int len = 0;
    FILE *f = fopen(path, "r");
    if (f == NULL) return -1;
    while (len < MAXV && fscanf(f, "%lf", &vals[len]) == 1) ++len;
    fclose(f);
    return len;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && strcmp(argv[1], "step") == 0) {
#ifdef BENCH_WITH_PLANNER
        long steps = atol(argv[3]), ok;
        int len = read_numbers(argv[2]), st;
        st = bench_planner_setup(vals, len);
        if (st != 0) {
            fprintf(stderr, "planner init failed: %d\n", st);
            return 1;
        }
        ok = bench_run_steps(steps);
        printf("{\"calls\": %ld, \"ok\": %ld, \"restarts\": %ld}\n", steps, ok, bench_restarts());
        return 0;
#else
        fprintf(stderr, "built without the planner\n");
        return 2;
#endif
    }
    if (argc >= 4 && strcmp(argv[1], "lean") == 0) {
#ifdef BENCH_WITH_PLANNER
        long steps = atol(argv[3]), ok;
        int len = read_numbers(argv[2]), st;
        st = bench_planner_setup(vals, len);
        if (st != 0) return 1;
        bench_lean_reset();
        ok = bench_lean_run(steps);
        printf("{\"calls\": %ld, \"ok\": %ld}\n", steps, ok);
        return 0;
#else
        return 2;
#endif
    }
    if (argc >= 5 && strcmp(argv[1], "jg") == 0) {
        int len = read_numbers(argv[2]), K = atoi(argv[3]), reps = atoi(argv[4]), n = bench_n();
        int r, k;
        double jg[6 * 64], acc = 0.0;
        if (len < K * (4 + n)) return 2;
        for (r = 0; r < reps; ++r)
            for (k = 0; k < K; ++k) {
                (void)bench_eval_jg(vals + k * (4 + n), vals + k * (4 + n) + 4, jg);
                acc += jg[0];
            }
        printf("{\"calls\": %d, \"sink\": %g}\n", K * reps, acc);
        return 0;
    }
    fprintf(stderr, "usage: %s step CFG STEPS | jg STATES K REPS\n", argv[0]);
    return 2;
}
