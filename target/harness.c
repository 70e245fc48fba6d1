/* Target harness: runs the paper scenarios' planner steps and either records them as host
 * reference vectors (H_RECORD, host double build: prints a C header on stdout) or compares
 * them with those vectors (target builds; the exit status is the result).
 *
 * Built by target/Makefile. Inputs: build/scenarios.h (target/gen_scenarios.py) and, when
 * comparing, build/reference.h (the H_RECORD run's output).
 *
 * Two passes per scenario:
 *   traj    the planner runs free from the scenario's start, as in flight; each row is
 *           compared with the reference row of the same step (errors accumulate).
 *   reseed  before each step the planner state (theta, quat, k) is set to the REFERENCE
 *           state of that step, so each row measures the error of one step alone.
 *           (White-box: writes the planner struct, which flight code must not do.)
 * Error of a quantity Q (theta, quat, qdot, b, Aqdot, lambda, sigma, p_e) over a scenario:
 *   max over rows and components of |x - x_ref| / scale_Q, scale_Q = the largest |x_ref|
 *   of Q over the whole reference run ("relative to full scale"; lambda's scale is at
 *   least the scenario's lambda or lambda_max).
 * sigma is compared on the rows in the singular region (reference flag set), where both
 * builds log the iterated estimate. Outside it the logged sigma is the certified lower
 * bound of docs/planner.md step 4 (or the estimate, where the bound's rounding margin,
 * which depends on the precision, is too wide to decide): its value is not a
 * precision-independent quantity, and what matters, the decision sigma >= eps, is compared
 * through the singular-region flag.
 * Rows compared: every recorded row while the statuses agree; a status or singular-region
 * mismatch is counted (and fails the double build).
 *
 * On ARM it also measures, per planner step, the instructions executed (SysTick under
 * `qemu -icount shift=7`, calibrated against a loop of known length: see am_begin) and
 * the stack used (the stack below the caller is painted before each step and the lowest
 * overwritten word found after it). Results go to stdout as one line "RESULT {json}". */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "symgen.h"
#include "internal.h" /* symgen_k_dls: the DLS part timed alone (H_MEASURE) */
#include "xu2008_model.h"

#define H_INTEGRATOR_EULER SYMGEN_INTEGRATOR_EULER
#define H_INTEGRATOR_RK4 SYMGEN_INTEGRATOR_RK4
#include "scenarios.h"

#if H_N != XU2008_N
#error "scenarios.h was generated for another robot"
#endif

/* At most this many steps per scenario (0: the whole scenario). */
#ifndef H_STEPS
#define H_STEPS 0
#endif

typedef struct {
    int status, singular;
    double theta[H_N], quat[4], qdot[H_N], b[SYMGEN_MAX_M], Aqdot[SYMGEN_MAX_M], lambda, sigma, p_e[3], R_e[9];
} h_row_t;

enum { Q_THETA, Q_QUAT, Q_QDOT, Q_B, Q_AQDOT, Q_LAMBDA, Q_SIGMA, Q_PE, Q_COUNT };


static void to_real(int n, const double *src, symgen_real *dst)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = (symgen_real)src[i];
    }
}

static void to_double(int n, const symgen_real *src, double *dst)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = (double)src[i];
    }
}

static void fill_row(int status, const symgen_planner_t *pl, const symgen_step_info_t *info,
                     h_row_t *row)
{
    row->status = status;
    row->singular = (int)info->singular_region;
    to_double(H_N, pl->theta, row->theta);
    to_double(4, pl->quat, row->quat);
    to_double(H_N, info->qdot, row->qdot);
    to_double(SYMGEN_MAX_M, info->b, row->b);
    to_double(SYMGEN_MAX_M, info->Aqdot, row->Aqdot);
    row->lambda = (double)info->lambda;
    row->sigma = (double)info->sigma;
    to_double(3, info->p_e, row->p_e);
    to_double(9, info->R_e, row->R_e);
}

/* ------------------------------------------------------------------ measurement (ARM) */
#if defined(__arm__)
#include "arm_measure.h"
#define H_MEASURE 1

typedef struct {
    double min, max, sum;
    long count;
} h_stat_t;

static void stat_add(h_stat_t *s, double x)
{
    if (s->count == 0 || x < s->min) {
        s->min = x;
    }
    if (s->count == 0 || x > s->max) {
        s->max = x;
    }
    s->sum += x;
    s->count++;
}

static void stat_print(const char *name, const h_stat_t *s)
{
    printf("\"%s\": {\"min\": %.0f, \"max\": %.0f, \"mean\": %.1f, \"count\": %ld}", name,
           s->min, s->max, s->count > 0 ? s->sum / (double)s->count : 0.0, s->count);
}

#else
#define H_MEASURE 0
#endif

/* ------------------------------------------------------------------ record (host) */
#ifdef H_RECORD

static int steps_of(const h_scenario_t *sc)
{
    return (H_STEPS > 0 && H_STEPS < sc->steps) ? H_STEPS : sc->steps;
}

static void print_arr(int n, const double *x)
{
    int i;
    printf("{");
    for (i = 0; i < n; ++i) {
        printf(i ? ", %a" : "%a", x[i]);
    }
    printf("}");
}

int main(void)
{
    int s;
    int rows[H_NUM_SCENARIOS];
    printf("/* Generated by a host run of target/harness.c (H_RECORD, double); do not edit. */\n");
    printf("#ifndef HARNESS_REFERENCE_H\n#define HARNESS_REFERENCE_H\n\n");
    for (s = 0; s < H_NUM_SCENARIOS; ++s) {
        const h_scenario_t *sc = &h_scenarios[s];
        symgen_planner_t pl;
        symgen_config_t cfg;
        symgen_real theta0[H_N], quat0[4];
        symgen_status_t st;
        int k, n = steps_of(sc);
        h_make_config(sc, &cfg);
        to_real(H_N, sc->theta0, theta0);
        to_real(4, sc->quat0, quat0);
        st = symgen_planner_init(&pl, &xu2008_model, &cfg, theta0, quat0);
        if (st != SYMGEN_OK) {
            fprintf(stderr, "%s: init failed (%d)\n", sc->name, (int)st);
            return 1;
        }
        printf("static const h_row_t h_ref_%d[] = {\n", s);
        for (k = 0; k < n; ++k) {
            symgen_step_info_t info;
            h_row_t row;
            memset(&info, 0, sizeof info);
            st = symgen_planner_step(&pl, &info);
            fill_row((int)st, &pl, &info, &row);
            printf("    {%d, %d, ", row.status, row.singular);
            print_arr(H_N, row.theta); printf(", ");
            print_arr(4, row.quat); printf(", ");
            print_arr(H_N, row.qdot); printf(", ");
            print_arr(SYMGEN_MAX_M, row.b); printf(", ");
            print_arr(SYMGEN_MAX_M, row.Aqdot); printf(", ");
            printf("%a, %a, ", row.lambda, row.sigma);
            print_arr(3, row.p_e); printf(", ");
            print_arr(9, row.R_e);
            printf("},\n");
            if (st != SYMGEN_OK) {
                ++k;
                break;
            }
        }
        rows[s] = k;
        printf("};\n\n");
    }
    printf("static const int h_ref_rows[H_NUM_SCENARIOS] = {");
    for (s = 0; s < H_NUM_SCENARIOS; ++s) {
        printf(s ? ", %d" : "%d", rows[s]);
    }
    printf("};\nstatic const h_row_t *const h_ref[H_NUM_SCENARIOS] = {");
    for (s = 0; s < H_NUM_SCENARIOS; ++s) {
        printf(s ? ", h_ref_%d" : "h_ref_%d", s);
    }
    printf("};\n\n#endif\n");
    return 0;
}

/* ------------------------------------------------------------------ compare (target) */
#else
#include "reference.h"

static const char *const q_names[Q_COUNT] = {"theta", "quat", "qdot", "b", "Aqdot",
                                             "lambda", "sigma", "p_e"};

/* Tolerance on the full-scale relative error of every quantity, per scenario:
 * - H_PORTABLE_LIBM (double, the host reference and this build link the same
 *   target/portable_libm.c): 1e-12. The two builds run the same IEEE operations, so
 *   anything above rounding noise is a real difference (measured: exactly 0).
 * - otherwise: max(1e-12, H_TOL_FACTOR * cond_s * u), u the unit roundoff of this build
 *   (2^-24 float, 2^-53 double). The QR solve of [A^T; lambda I] is column-wise backward
 *   stable (Higham, Accuracy and Stability, thm. 19.4): its forward error, and that of the
 *   model terms' own rounding (O(u) of each row of A: measured <= 4e-7 = 7 u of the row
 *   norm in float at the paper states, target/float_study.py), is of order cond_s u, with
 *   cond_s the condition number of [A, lambda I] with its rows scaled to unit norm, at most
 *   along the Python reference run (scenarios.h). H_TOL_FACTOR = 16 covers those ~7 u of
 *   the terms times a small constant. The integrated states follow (measured).
 * A scenario is "fit" for this precision when cond_s u <= H_FIT_LIMIT: there the statuses
 * must match row for row and every error must be within tolerance. In float every paper
 * scenario is fit now (the largest cond_s, paper 4.3, is 2.3e4: cond_s u = 1.4e-3); under
 * the Cholesky solve before issue 12 the bound was cond(M_c) u = 321 for 4.3.
 * Separately, fit_issue12 is the issue's own criterion (H_FIT_*), reported per scenario. */
#define H_TOL_FACTOR 16.0
#define H_FIT_LIMIT 1e-2
#if SYMGEN_REAL_IS_FLOAT
#define H_UNIT_ROUNDOFF 5.9604644775390625e-08 /* 2^-24 */
#else
#define H_UNIT_ROUNDOFF 1.1102230246251565e-16 /* 2^-53 */
#endif

static double tolerance(const h_scenario_t *sc)
{
#ifdef H_PORTABLE_LIBM
    (void)sc;
    return 1e-12;
#else
    double t = H_TOL_FACTOR * sc->cond_s * H_UNIT_ROUNDOFF;
    return t > 1e-12 ? t : 1e-12;
#endif
}

static int fit(const h_scenario_t *sc)
{
    return sc->cond_s * H_UNIT_ROUNDOFF <= H_FIT_LIMIT;
}

typedef struct {
    double err[Q_COUNT];
    int rows, status_mismatch, singular_mismatch, first_mismatch;
    double final_pos_mm, final_ori_deg; /* the last row's end-effector pose difference (-1: none) */
} h_cmp_t;

/* Float fit (issue 12): the whole scenario runs with the reference's statuses, qdot within
 * 1e-3 of full scale, the final end-effector pose within 1 mm and 0.01 deg. */
#define H_FIT_QDOT 1e-3
#define H_FIT_POS_MM 1.0
#define H_FIT_ORI_DEG 0.01

/* |p - p_ref| in mm and the angle of R_ref^T R in degrees, from its skew part
 * (asin |vee((D - D^T) / 2)|: well conditioned near 0, where the trace formula turns the
 * 1e-7 orthonormality error of a float rotation into 0.03 deg). */
static void pose_error(const h_row_t *x, const h_row_t *r, double *mm, double *deg)
{
    double D[9], e[3], s;
    int i, j, k;
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            double acc = 0.0;
            for (k = 0; k < 3; ++k) {
                acc += r->R_e[k + 3 * i] * x->R_e[k + 3 * j];
            }
            D[i + 3 * j] = acc;
        }
    }
    e[0] = 0.5 * (D[5] - D[7]);
    e[1] = 0.5 * (D[6] - D[2]);
    e[2] = 0.5 * (D[1] - D[3]);
    s = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    *deg = asin(s < 1.0 ? s : 1.0) * 57.29577951308232;
    *mm = 1e3 * sqrt((x->p_e[0] - r->p_e[0]) * (x->p_e[0] - r->p_e[0]) + (x->p_e[1] - r->p_e[1]) * (x->p_e[1] - r->p_e[1])
                     + (x->p_e[2] - r->p_e[2]) * (x->p_e[2] - r->p_e[2]));
}

static int fit12(const h_cmp_t *c, int rows)
{
    return (c->rows == rows) && (c->status_mismatch == 0) && (c->err[Q_QDOT] <= H_FIT_QDOT)
           && (c->final_pos_mm >= 0.0) && (c->final_pos_mm <= H_FIT_POS_MM) && (c->final_ori_deg <= H_FIT_ORI_DEG);
}

static double max_abs(int n, const double *x, double m)
{
    int i;
    for (i = 0; i < n; ++i) {
        double a = fabs(x[i]);
        if (a > m || a != a) {
            m = a;
        }
    }
    return m;
}

static void scales(const h_scenario_t *scn, const h_row_t *ref, int rows, double sc[Q_COUNT])
{
    int k;
    for (k = 0; k < Q_COUNT; ++k) {
        sc[k] = 1e-300;
    }
    /* lambda: at least the scenario's own damping scale (a run that never damps would
     * otherwise compare lambda against 0) */
    sc[Q_LAMBDA] = scn->lambda > scn->lambda_max ? scn->lambda : scn->lambda_max;
    if (sc[Q_LAMBDA] < 1e-300) {
        sc[Q_LAMBDA] = 1e-300;
    }
    for (k = 0; k < rows; ++k) {
        const h_row_t *r = &ref[k];
        sc[Q_THETA] = max_abs(H_N, r->theta, sc[Q_THETA]);
        sc[Q_QUAT] = max_abs(4, r->quat, sc[Q_QUAT]);
        sc[Q_QDOT] = max_abs(H_N, r->qdot, sc[Q_QDOT]);
        sc[Q_B] = max_abs(SYMGEN_MAX_M, r->b, sc[Q_B]);
        sc[Q_AQDOT] = max_abs(SYMGEN_MAX_M, r->Aqdot, sc[Q_AQDOT]);
        sc[Q_LAMBDA] = max_abs(1, &r->lambda, sc[Q_LAMBDA]);
        sc[Q_SIGMA] = max_abs(1, &r->sigma, sc[Q_SIGMA]);
        sc[Q_PE] = max_abs(3, r->p_e, sc[Q_PE]);
    }
}

static void err_update(double *e, int n, const double *x, const double *r, double scale)
{
    int i;
    for (i = 0; i < n; ++i) {
        double d = fabs(x[i] - r[i]) / scale;
        if (d > *e || d != d) {
            *e = d;
        }
    }
}

static void compare_row(const h_row_t *x, const h_row_t *r, const double sc[Q_COUNT], h_cmp_t *c)
{
    err_update(&c->err[Q_THETA], H_N, x->theta, r->theta, sc[Q_THETA]);
    err_update(&c->err[Q_QUAT], 4, x->quat, r->quat, sc[Q_QUAT]);
    err_update(&c->err[Q_QDOT], H_N, x->qdot, r->qdot, sc[Q_QDOT]);
    err_update(&c->err[Q_B], SYMGEN_MAX_M, x->b, r->b, sc[Q_B]);
    err_update(&c->err[Q_AQDOT], SYMGEN_MAX_M, x->Aqdot, r->Aqdot, sc[Q_AQDOT]);
    err_update(&c->err[Q_LAMBDA], 1, &x->lambda, &r->lambda, sc[Q_LAMBDA]);
    if (r->singular) { /* sigma: see the header comment */
        err_update(&c->err[Q_SIGMA], 1, &x->sigma, &r->sigma, sc[Q_SIGMA]);
    }
    err_update(&c->err[Q_PE], 3, x->p_e, r->p_e, sc[Q_PE]);
}

static int record_mismatch(const h_row_t *x, const h_row_t *r, int k, h_cmp_t *c)
{
    int bad = 0;
    if (x->status != r->status) {
        c->status_mismatch++;
        bad = 1;
    }
    if (x->singular != r->singular) {
        c->singular_mismatch++;
    }
    if (bad && c->first_mismatch < 0) {
        c->first_mismatch = k;
    }
    return bad;
}

static h_stat_t st_step, st_eval;
static uint32_t stack_step;

/* One planner step, measured (instructions, stack) on ARM. */
static symgen_status_t timed_step(symgen_planner_t *pl, symgen_step_info_t *info)
{
    symgen_status_t st;
#if H_MEASURE
    uint32_t t, used;
    uintptr_t sp = am_sp();
    am_paint();
    am_begin();
    st = symgen_planner_step(pl, info);
    t = am_end();
    stat_add(&st_step, am_insns(t));
    used = am_used(sp);
    if (used > stack_step) {
        stack_step = used;
    }
#else
    st = symgen_planner_step(pl, info);
#endif
    return st;
}

/* Where a step's cost goes: the parts the step is made of, timed alone at the same state
 * (the model evaluation through the validating symgen_model_eval, the path at t_k, and the
 * DLS solve of the step's task matrix and right-hand side). */
static h_stat_t st_model, st_path, st_dls;
static symgen_terms_t last_terms;
static int have_terms;

static void timed_parts_before(const symgen_planner_t *pl)
{
#if H_MEASURE
    symgen_real p_d[3], R_d[9], v_d[3], w_d[3], w0_d[3];
    uint32_t t;
    int rc;
    am_begin();
    rc = xu2008_eval_terms(pl->quat, pl->theta, &last_terms);
    t = am_end();
    if (rc == 0) {
        stat_add(&st_eval, am_insns(t));
    }
    am_begin();
    have_terms = symgen_model_eval(pl->model, pl->quat, pl->theta, &last_terms) == SYMGEN_OK;
    t = am_end();
    if (have_terms) {
        stat_add(&st_model, am_insns(t));
    }
    am_begin();
    rc = (int)symgen_planner_path(pl, (symgen_real)pl->k * pl->config.dt, p_d, R_d, v_d, w_d, w0_d);
    t = am_end();
    if (rc == 0) {
        stat_add(&st_path, am_insns(t));
    }
#else
    (void)pl;
    have_terms = 0;
#endif
}

static void timed_parts_after(symgen_planner_t *pl)
{
#if H_MEASURE
    /* the runtime's own DLS kernel (private header) on the task matrix and right-hand side
     * the step assembled last (scratch.A, scratch.b: the mode's m rows), into a copy of the
     * workspace so that nothing of the planner's state is touched */
    static symgen_dls_work_t work;
    symgen_real qdot[H_N];
    symgen_dls_options_t opt;
    symgen_dls_report_t rep;
    const symgen_mode_info_t *mode = symgen_i_mode(pl->config.mode);
    uint32_t t;
    int rc;
    if (!have_terms || (mode == NULL)) {
        return;
    }
    opt.damping = pl->config.damping;
    opt.lambda = pl->config.lambda;
    opt.epsilon = pl->config.epsilon;
    opt.lambda_max = pl->config.lambda_max;
    am_begin();
    rc = (int)symgen_k_dls((int)mode->m, H_N, pl->scratch.A, pl->scratch.b, &opt, &work, qdot, &rep);
    t = am_end();
    if (rc == 0) {
        stat_add(&st_dls, am_insns(t));
    }
#else
    (void)pl;
#endif
}

static int run_scenario(int s, int reseed, h_cmp_t *c)
{
    const h_scenario_t *sc = &h_scenarios[s];
    const h_row_t *ref = h_ref[s];
    int rows = h_ref_rows[s];
    double scale[Q_COUNT];
    symgen_planner_t pl;
    symgen_config_t cfg;
    symgen_real theta0[H_N], quat0[4];
    symgen_status_t st;
    int k, q;
    memset(c, 0, sizeof *c);
    c->first_mismatch = -1;
    c->final_pos_mm = -1.0;
    c->final_ori_deg = -1.0;
    scales(sc, ref, rows, scale);
    h_make_config(sc, &cfg);
    to_real(H_N, sc->theta0, theta0);
    to_real(4, sc->quat0, quat0);
    st = symgen_planner_init(&pl, &xu2008_model, &cfg, theta0, quat0);
    if (st != SYMGEN_OK) {
        printf("%s: init failed (%d)\n", sc->name, (int)st);
        return 1;
    }
    for (k = 0; k < rows; ++k) {
        symgen_step_info_t info;
        h_row_t row;
        memset(&info, 0, sizeof info);
        if (reseed && k > 0) {
            to_real(H_N, ref[k - 1].theta, pl.theta);
            to_real(4, ref[k - 1].quat, pl.quat);
            pl.k = (int32_t)k;
        }
        if (!reseed) {
            timed_parts_before(&pl);
            st = timed_step(&pl, &info);
            if (st == SYMGEN_OK) {
                timed_parts_after(&pl);
            }
        } else {
            st = symgen_planner_step(&pl, &info);
        }
        fill_row((int)st, &pl, &info, &row);
#ifdef H_PERTURB /* self-test of the comparison (make -C target selftest): must fail */
        row.qdot[0] += H_PERTURB * scale[Q_QDOT];
#endif
        c->rows++;
        if (record_mismatch(&row, &ref[k], k, c)) {
            break; /* the runs have parted: later rows are not comparable */
        }
        if (st == SYMGEN_OK) {
            compare_row(&row, &ref[k], scale, c);
            pose_error(&row, &ref[k], &c->final_pos_mm, &c->final_ori_deg);
        } else {
            /* a failed step reports lambda, sigma and the pose it was evaluated at */
            err_update(&c->err[Q_LAMBDA], 1, &row.lambda, &ref[k].lambda, scale[Q_LAMBDA]);
            if (ref[k].singular) {
                err_update(&c->err[Q_SIGMA], 1, &row.sigma, &ref[k].sigma, scale[Q_SIGMA]);
            }
            err_update(&c->err[Q_PE], 3, row.p_e, ref[k].p_e, scale[Q_PE]);
            break;
        }
    }
    if (!fit(sc)) {
        return 0; /* reported only */
    }
    for (q = 0; q < Q_COUNT; ++q) {
        if (!(c->err[q] <= tolerance(sc))) {
            return 1;
        }
    }
    return (c->status_mismatch || c->singular_mismatch) ? 1 : 0;
}

static void print_cmp(const h_cmp_t *c)
{
    int q;
    printf("{\"rows\": %d, \"status_mismatch\": %d, \"singular_mismatch\": %d, "
           "\"first_mismatch\": %d", c->rows, c->status_mismatch, c->singular_mismatch,
           c->first_mismatch);
    for (q = 0; q < Q_COUNT; ++q) {
        printf(", \"%s\": %.3e", q_names[q], c->err[q]);
    }
    printf(", \"final_pos_mm\": %.3e, \"final_ori_deg\": %.3e}", c->final_pos_mm, c->final_ori_deg);
}

int main(void)
{
    int s, fail = 0;
    h_cmp_t traj[H_NUM_SCENARIOS], reseed[H_NUM_SCENARIOS];
    int fail_s[H_NUM_SCENARIOS];
#if H_MEASURE
    am_systick_init();
    am_calibrate();
#endif
    for (s = 0; s < H_NUM_SCENARIOS; ++s) {
        fail_s[s] = run_scenario(s, 0, &traj[s]);
        fail_s[s] |= run_scenario(s, 1, &reseed[s]);
        fail |= fail_s[s];
    }
    printf("RESULT {\"precision\": \"%s\", \"max_n\": %d, \"libm\": \"%s\", \"pass\": %s, "
           "\"scenarios\": [", SYMGEN_REAL_IS_FLOAT ? "float" : "double", (int)SYMGEN_MAX_N,
#ifdef H_PORTABLE_LIBM
           "portable",
#else
           "native",
#endif
           fail ? "false" : "true");
    for (s = 0; s < H_NUM_SCENARIOS; ++s) {
        printf("%s{\"name\": \"%s\", \"pass\": %s, \"fit\": %s, \"fit_issue12\": %s, \"cond_Mc\": %.4g, \"cond_s\": %.4g, "
               "\"tolerance\": %.3e, \"traj\": ", s ? ", " : "", h_scenarios[s].name,
               fail_s[s] ? "false" : "true", fit(&h_scenarios[s]) ? "true" : "false",
               fit12(&traj[s], h_ref_rows[s]) ? "true" : "false",
               h_scenarios[s].cond_Mc, h_scenarios[s].cond_s, tolerance(&h_scenarios[s]));
        print_cmp(&traj[s]);
        printf(", \"reseed\": ");
        print_cmp(&reseed[s]);
        printf("}");
    }
    printf("]");
#if H_MEASURE
    printf(", \"ticks_per_insn\": %.4f, \"instructions\": {", am_ticks_per_insn);
    stat_print("step", &st_step);
    printf(", ");
    stat_print("eval_terms", &st_eval);
    printf(", ");
    stat_print("model_eval", &st_model);
    printf(", ");
    stat_print("path", &st_path);
    printf(", ");
    stat_print("dls_solve", &st_dls);
    printf("}, \"stack_step_bytes\": %lu", (unsigned long)stack_step);
#endif
    printf("}\n");
    return fail ? 2 : 0;
}
#endif
