/* The data-dependent core of one planner step and its two parts, as dependency chains
 * (bench/latency_floor.py, issue 13): how fast a step could be if everything but its core
 * were free. Linked statically with the runtime's sources (internal.h), one robot's
 * generated model and bench_timing.c, the model named at compile time:
 *   -DLF_MODEL_HEADER='"<robot>_model.h"' -DLF_MODEL=<robot>_model
 *   latency_floor INIT        INIT: bench/clib.py's planner file (as callgrind_main.c)
 * Every part starts from the planner's initial state and makes each call's input depend on
 * the previous call's output (x + 0 y, the 0 read from a volatile: the same values every
 * call, but the next call cannot start before the previous one has finished), as in the
 * planner, where step k + 1 starts from step k's result:
 *   terms: the model's step terms (eval_terms: the expression code), the next theta, quat
 *          after its outputs;
 *   dls:   the DLS kernel of the planner's mode on the terms' J_g at the initial state
 *          (symgen_k_dls with the planner's options and kernels), the next b after qdot;
 *   core:  terms, then the DLS on their J_g with b after p_e, the next theta after qdot:
 *          the part of a step that no reordering can overlap;
 *   step:  symgen_planner_step (restarted at the path's end, outside the timed calls).
 * The parts are interleaved over ROUNDS rounds of CALLS calls; prints one JSON line: the
 * best ns per call of each. Only for a mode whose task matrix is J_g itself (free base,
 * every end-effector task, e.g. mode 1; m = 6 k rows); exits with 2 otherwise. */
#define _POSIX_C_SOURCE 199309L
#include <stdint.h>
#include <stdio.h>
#include <time.h>

#include "internal.h"
#ifndef LF_MODEL_HEADER
#define LF_MODEL_HEADER "xu2008_model.h"
#define LF_MODEL xu2008_model
#endif
#include LF_MODEL_HEADER

#define ROUNDS 60
#define CALLS 400

long bench_run_steps(const symgen_planner_t *initial, symgen_planner_t *work, long steps, long *restarts);

static volatile double zero_src = 0.0;
static symgen_planner_t initial;
static symgen_planner_t work;

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

enum { P_TERMS, P_DLS, P_CORE, P_STEP, N_PARTS };
static const char *const part_names[N_PARTS] = {"terms", "dls", "core", "step"};

/* CALLS calls of one part; 0 on a failed call */
static int run_part(int part, symgen_real zero, double *sink)
{
    const symgen_planner_t *pl = &initial;
    const symgen_model_t *model = pl->model;
    const symgen_dls_kernel_t *kern = symgen_i_planner_dls(pl);
    const int n = model->n;
    const int m = 6 * (int)pl->n_ee;
    static symgen_terms_t t;
    static symgen_dls_work_t w;
    symgen_dls_report_t rep;
    symgen_dls_options_t opt;
    symgen_real theta[SYMGEN_MAX_N];
    symgen_real quat[4];
    symgen_real b[SYMGEN_MAX_M];
    symgen_real qdot[SYMGEN_MAX_N];
    symgen_real acc = SYMGEN_R(0.0);
    int i;
    int j;
    opt.damping = pl->config.damping;
    opt.lambda = pl->config.lambda;
    opt.epsilon = pl->config.epsilon;
    opt.lambda_max = pl->config.lambda_max;
    for (j = 0; j < n; ++j) {
        theta[j] = pl->theta[j];
        qdot[j] = SYMGEN_R(0.0);
    }
    for (j = 0; j < 4; ++j) {
        quat[j] = pl->quat[j];
    }
    for (j = 0; j < m; ++j) {
        b[j] = SYMGEN_R(0.01) * (symgen_real)(j % 6 + 1);
    }
    if (part == P_STEP) {
        long restarts = 0;
        long ok = bench_run_steps(&initial, &work, CALLS, &restarts);
        *sink += (double)ok;
        return 1;
    }
    if (model->eval_terms(quat, theta, &t) != 0) {
        return 0;
    }
    for (i = 0; i < CALLS; ++i) {
        if (part != P_DLS) {
            if (model->eval_terms(quat, theta, &t) != 0) {
                return 0;
            }
        }
        if (part == P_TERMS) {
            /* outputs written early and late in the expression code */
            const symgen_real d = t.Jg[0] + t.Jg[m * n - 1] + t.Jlm_w[3 * n - 1] + t.Hs[8] + t.p_e[2] + t.R_e[8];
            for (j = 0; j < n; ++j) {
                theta[j] = pl->theta[j] + zero * d;
            }
            quat[0] = pl->quat[0] + zero * d;
            continue;
        }
        if (part == P_CORE) {
            for (j = 0; j < 3; ++j) {
                b[j] = SYMGEN_R(0.01) + zero * t.p_e[j];
            }
        }
        if (symgen_k_dls(kern, m, n, t.Jg, b, &opt, &w, qdot, &rep) != SYMGEN_OK) {
            return 0;
        }
        if (part == P_DLS) {
            for (j = 0; j < m; ++j) {
                b[j] = SYMGEN_R(0.01) * (symgen_real)(j % 6 + 1) + zero * qdot[j % n];
            }
        } else {
            for (j = 0; j < n; ++j) {
                theta[j] = pl->theta[j] + zero * qdot[j];
            }
        }
        acc += qdot[0];
    }
    *sink += (double)acc;
    return 1;
}

int main(int argc, char **argv)
{
    symgen_config_t cfg;
    symgen_real theta0[SYMGEN_MAX_N];
    symgen_real quat0[4];
    int32_t head[2];
    double best[N_PARTS];
    double sink = 0.0;
    const symgen_real zero = (symgen_real)zero_src;
    FILE *f;
    int good;
    int r;
    int p;
    if (argc != 2) {
        fprintf(stderr, "usage: latency_floor INIT\n");
        return 2;
    }
    f = fopen(argv[1], "rb");
    good = (f != NULL) && (fread(head, sizeof head, 1, f) == 1) && (head[0] >= 1) && (head[0] <= SYMGEN_MAX_N)
        && (head[1] == (int32_t)sizeof cfg) && (fread(&cfg, sizeof cfg, 1, f) == 1)
        && (fread(theta0, sizeof theta0[0], (size_t)head[0], f) == (size_t)head[0])
        && (fread(quat0, sizeof quat0[0], 4, f) == 4);
    if (f != NULL) {
        fclose(f);
    }
    if (!good) {
        fprintf(stderr, "bad init file %s\n", argv[1]);
        return 2;
    }
    if (symgen_planner_init(&initial, &LF_MODEL, &cfg, theta0, quat0) != SYMGEN_OK) {
        fprintf(stderr, "symgen_planner_init failed\n");
        return 1;
    }
    {
        const symgen_mode_info_t *mode = symgen_i_mode((int)initial.config.mode);
        const int k = (int)initial.n_ee;
        if ((mode == NULL) || (mode->base != SYMGEN_BASE_FREE) || ((int)mode->m != 6 * k)
            || (mode->ee_tasks != (int32_t)((1u << (unsigned)(2 * k)) - 1u))) {
            fprintf(stderr, "latency_floor: the mode's task matrix is not J_g (free base, every end-effector task)\n");
            return 2;
        }
    }
    work = initial;
    for (p = 0; p < N_PARTS; ++p) {
        best[p] = 1e300;
    }
    for (r = 0; r < ROUNDS; ++r) {
        for (p = 0; p < N_PARTS; ++p) {
            const int q = (r % 2 == 0) ? p : (N_PARTS - 1 - p);
            const double t0 = now_ns();
            double t;
            if (!run_part(q, zero, &sink)) {
                fprintf(stderr, "latency_floor: part %s failed\n", part_names[q]);
                return 1;
            }
            t = (now_ns() - t0) / CALLS;
            if (t < best[q]) {
                best[q] = t;
            }
        }
    }
    printf("{\"calls\": %d, \"rounds\": %d, \"sink\": %.17g", CALLS, ROUNDS, sink);
    for (p = 0; p < N_PARTS; ++p) {
        printf(", \"%s_ns\": %.2f", part_names[p], best[p]);
    }
    printf("}\n");
    return 0;
}
