/* Planner-step timing for bench/ (linked with the runtime and one generated model; see
 * bench_model.c for the BENCH_PREFIX convention).
 *
 * The configuration is a flat array of doubles (bench/common.py planner_config_array):
 *   mode damping integrator dt t_f t_s lambda epsilon lambda_max K
 *   p_target(3) R_target(9, column-major) quat_base_target(4) n theta0(n) quat0(4)
 * bench_time_step runs `steps` planner steps; whenever a step does not return SYMGEN_OK
 * (end of the path, or a failure) the planner restarts from its initialised copy, and
 * that step is counted in bench_restarts(). */
#define _POSIX_C_SOURCE 199309L
#include <string.h>
#include <time.h>

#include "symgen_planner.h"

#define BENCH_CAT2(a, b) a##b
#define BENCH_CAT(a, b) BENCH_CAT2(a, b)
#define BENCH_FN(suffix) BENCH_CAT(BENCH_PREFIX, suffix)

extern const symgen_model_t BENCH_FN(_model);

static symgen_planner_t bench_initial, bench_planner;
static long bench_restart_count;
volatile double bench_step_sink;

int bench_planner_setup(const double *c, int len)
{
    symgen_config_t cfg;
    double theta0[SYMGEN_MAX_N], quat0[4];
    int i, n;
    if (len < 30) return -100;
    memset(&cfg, 0, sizeof cfg);
    cfg.mode = (int)c[0];
    cfg.damping = (int)c[1];
    cfg.integrator = (int)c[2];
    cfg.dt = c[3];
    cfg.t_f = c[4];
    cfg.t_s = c[5];
    cfg.lambda = c[6];
    cfg.epsilon = c[7];
    cfg.lambda_max = c[8];
    cfg.feedback_gain = c[9];
    for (i = 0; i < 3; ++i) cfg.p_target[i] = c[10 + i];
    for (i = 0; i < 9; ++i) cfg.R_target[i] = c[13 + i];
    for (i = 0; i < 4; ++i) cfg.quat_base_target[i] = c[22 + i];
    n = (int)c[26];
    if (n < 1 || n > SYMGEN_MAX_N || len != 27 + n + 4) return -101;
    for (i = 0; i < n; ++i) theta0[i] = c[27 + i];
    for (i = 0; i < 4; ++i) quat0[i] = c[27 + n + i];
    bench_restart_count = 0;
    i = (int)symgen_planner_init(&bench_initial, &BENCH_FN(_model), &cfg, theta0, quat0);
    bench_planner = bench_initial;
    return i;
}

/* Run `steps` steps without timing; returns the number of OK steps (for checks). */
long bench_run_steps(long steps)
{
    symgen_step_info_t info;
    long i, ok = 0;
    for (i = 0; i < steps; ++i) {
        if (symgen_planner_step(&bench_planner, &info) == SYMGEN_OK) {
            ++ok;
        } else {
            bench_planner = bench_initial;
            ++bench_restart_count;
        }
    }
    return ok;
}

long bench_restarts(void) { return bench_restart_count; }

const symgen_planner_t *bench_planner_initial(void) { return &bench_initial; }

/* Copy out the current state: theta (n), quat (4); returns k. */
int bench_planner_state(double *theta, double *quat)
{
    int32_t k = 0;
    (void)symgen_planner_get_state(&bench_planner, theta, quat, &k);
    return (int)k;
}

void bench_planner_reset(void) { bench_planner = bench_initial; }

double bench_time_step_run(long steps)
{
    struct timespec t0, t1;
    long ok;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    ok = bench_run_steps(steps);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    bench_step_sink = (double)ok + bench_planner.quat[0];
    return ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / (double)steps;
}
