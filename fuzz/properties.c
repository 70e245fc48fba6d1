/* Property tests over extreme magnitudes (issue 12): every public function of symgen.h, in
 * the precision this file is built for, is called with finite inputs across the whole
 * range (double: denormals 4.9e-324 .. 1.8e308; float: 1.4e-45 .. 3.4e38, both signs, one
 * argument at a time from a valid baseline, and whole vectors scaled), under ASan + UBSan
 * (`make -C fuzz properties`). The invariant checked after every call:
 *   - the status is SYMGEN_OK or one of the documented errors (-1..-10);
 *   - SYMGEN_OK: every real output is finite and in its domain: quaternions unit within
 *     UNIT_TOL, rotations orthonormal within ORTHO_TOL (|R^T R - I| entry-wise, det > 0),
 *     joints within their limits, rates within their rate limits, counts and names sane;
 *   - an error: the documented state is unchanged (init: the caller's struct byte for
 *     byte; step: theta, quat, k; the path, model and table evaluations: their outputs).
 * Prints "N passed, M failed" and exits nonzero if any check failed. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "symgen.h"
#include "xu2008_model.h"

#if SYMGEN_REAL_IS_FLOAT
#define UNIT_TOL 1e-5
#define ORTHO_TOL 1e-5
static const double MAGS[] = {1.4e-45, 1e-40, FLT_MIN, 1e-30, 1e-23, 1e-12, 1e-6, 1e-3, 0.5, 1.0, 2.0,
                              1e3, 1e6, 1e12, 1e19, 1e23, 1e30, 1e37, 3e38, FLT_MAX};
#else
#define UNIT_TOL 1e-9
#define ORTHO_TOL 1e-9
static const double MAGS[] = {4.9e-324, 1e-310, DBL_MIN, 1e-300, 1e-200, 1e-162, 1e-100, 1e-30, 1e-8, 1e-3,
                              0.5, 1.0, 2.0, 1e3, 1e8, 1e30, 1e100, 1e154, 1e200, 1e300, 1e308, DBL_MAX};
#endif
#define N_MAGS ((int)(sizeof MAGS / sizeof MAGS[0]))
#define N_VALUES (2 * N_MAGS + 2)

static long passed, failed;

static void check(int cond, const char *what, int a, int b)
{
    if (cond) {
        ++passed;
    } else {
        ++failed;
        if (failed <= 30) {
            printf("FAIL %s (%d, %d)\n", what, a, b);
        }
    }
}

/* value i of the grid: 0, -0, +MAGS, -MAGS */
static symgen_real value(int i)
{
    if (i == 0) {
        return (symgen_real)0.0;
    }
    if (i == 1) {
        return -(symgen_real)0.0;
    }
    i -= 2;
    return (symgen_real)((i % 2 == 0) ? MAGS[i / 2] : -MAGS[i / 2]);
}

static int finite_n(int n, const symgen_real *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] - x[i] == (symgen_real)0)) {
            return 0;
        }
    }
    return 1;
}

static int status_ok(symgen_status_t st)
{
    return (st == SYMGEN_OK) || ((st <= SYMGEN_ERR_NULL) && (st >= SYMGEN_ERR_DONE));
}

static int unit_quat(const symgen_real q[4])
{
    const double n = sqrt((double)q[0] * (double)q[0] + (double)q[1] * (double)q[1] + (double)q[2] * (double)q[2]
                          + (double)q[3] * (double)q[3]);
    return finite_n(4, q) && fabs(n - 1.0) <= UNIT_TOL;
}

static int rotation(const symgen_real R[9])
{
    int i, j, k;
    double det;
    if (!finite_n(9, R)) {
        return 0;
    }
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            double s = 0.0;
            for (k = 0; k < 3; ++k) {
                s += (double)R[k + 3 * i] * (double)R[k + 3 * j];
            }
            if (fabs(s - (i == j ? 1.0 : 0.0)) > ORTHO_TOL) {
                return 0;
            }
        }
    }
    det = (double)R[0] * ((double)R[4] * R[8] - (double)R[7] * R[5]) - (double)R[3] * ((double)R[1] * R[8] - (double)R[7] * R[2])
          + (double)R[6] * ((double)R[1] * R[5] - (double)R[4] * R[2]);
    return det > 0.0;
}

/* ---------------------------------------------------------------- the planner */

static symgen_real g_theta0[XU2008_N];
static symgen_real g_quat0[4];
static symgen_config_t g_cfg;

static void baseline(void)
{
    static const double deg[XU2008_N] = {0.0, 47.72, -43.82, 0.0, -93.91, 0.0};
    symgen_terms_t T;
    int i;
    for (i = 0; i < XU2008_N; ++i) {
        g_theta0[i] = (symgen_real)(deg[i] * 3.14159265358979323846 / 180.0);
    }
    g_quat0[0] = (symgen_real)1.0;
    g_quat0[1] = g_quat0[2] = g_quat0[3] = (symgen_real)0.0;
    memset(&g_cfg, 0, sizeof g_cfg);
    (void)symgen_model_eval(&xu2008_model, g_quat0, g_theta0, &T);
    g_cfg.mode = SYMGEN_MODE_POSE;
    g_cfg.damping = SYMGEN_DAMPING_ADAPTIVE;
    g_cfg.integrator = SYMGEN_INTEGRATOR_EULER;
    g_cfg.dt = (symgen_real)0.01;
    g_cfg.t_f = (symgen_real)2.0;
    g_cfg.t_s = (symgen_real)0.5;
    g_cfg.lambda = (symgen_real)0.01;
    g_cfg.epsilon = (symgen_real)0.02;
    g_cfg.lambda_max = (symgen_real)0.05;
    g_cfg.feedback_gain = (symgen_real)0.5;
    for (i = 0; i < 3; ++i) {
        g_cfg.p_target[i] = T.p_e[i] + (symgen_real)0.01;
    }
    for (i = 0; i < 9; ++i) {
        g_cfg.R_target[i] = T.R_e[i];
    }
    for (i = 0; i < 4; ++i) {
        g_cfg.quat_base_target[i] = g_quat0[i];
    }
}

/* The real fields of the config, by index (the slot an extreme value goes into). */
#define N_SLOTS (7 + 3 + 9 + 4 + XU2008_N + 4)
static symgen_real *slot(int s, symgen_config_t *c, symgen_real *theta, symgen_real *quat)
{
    symgen_real *scalars[7];
    scalars[0] = &c->dt;
    scalars[1] = &c->t_f;
    scalars[2] = &c->t_s;
    scalars[3] = &c->lambda;
    scalars[4] = &c->epsilon;
    scalars[5] = &c->lambda_max;
    scalars[6] = &c->feedback_gain;
    if (s < 7) {
        return scalars[s];
    }
    s -= 7;
    if (s < 3) {
        return &c->p_target[s];
    }
    s -= 3;
    if (s < 9) {
        return &c->R_target[s];
    }
    s -= 9;
    if (s < 4) {
        return &c->quat_base_target[s];
    }
    s -= 4;
    if (s < XU2008_N) {
        return &theta[s];
    }
    return &quat[s - XU2008_N];
}

static void check_path(const symgen_planner_t *pl, symgen_real t, int a, int b)
{
    symgen_real p[3], R[9], v[3], w[3], w0[3], R0[9];
    symgen_status_t st;
    int i;
    for (i = 0; i < 9; ++i) {
        R[i] = R0[i] = (symgen_real)77.0;
    }
    st = symgen_planner_path(pl, t, p, R, v, w, w0);
    check(status_ok(st), "path: status", a, b);
    if (st == SYMGEN_OK) {
        check(finite_n(3, p) && rotation(R) && finite_n(3, v) && finite_n(3, w) && finite_n(3, w0),
              "path OK: finite outputs, R_d a rotation", a, b);
    } else {
        check(memcmp(R, R0, sizeof R) == 0, "path error: R_d not written", a, b);
    }
}

/* Init with the config / start state, then up to 3 steps, observe, the path at extreme t. */
static void planner_case(const symgen_config_t *cfg, const symgen_real *theta0, const symgen_real *quat0, int a, int b)
{
    static symgen_planner_t pl;
    static symgen_planner_t before;
    symgen_status_t st;
    int i;
    memset(&pl, 0xA5, sizeof pl);
    memcpy(&before, &pl, sizeof pl);
    st = symgen_planner_init(&pl, &xu2008_model, cfg, theta0, quat0);
    check(status_ok(st) && st != SYMGEN_ERR_DONE, "init: status", a, b);
    if (st != SYMGEN_OK) {
        check(memcmp(&pl, &before, sizeof pl) == 0, "init error: planner not modified", a, b);
        return;
    }
    {
        int32_t n = 0;
        check(symgen_planner_steps_total(&pl, &n) == SYMGEN_OK && n > 0, "init OK: steps_total > 0", a, b);
    }
    for (i = 0; i < 3; ++i) {
        symgen_step_info_t info;
        symgen_real th[SYMGEN_MAX_N], q[4], th1[SYMGEN_MAX_N], q1[4];
        int32_t k0 = -1, k1 = -2;
        int j, in_limits = 1, in_rates = 1;
        memset(th, 0, sizeof th);
        memset(th1, 0, sizeof th1);
        (void)symgen_planner_get_state(&pl, th, q, &k0);
        st = symgen_planner_step(&pl, &info);
        check(status_ok(st), "step: status", a, b);
        (void)symgen_planner_get_state(&pl, th1, q1, &k1);
        if (st != SYMGEN_OK) {
            check(memcmp(th, th1, sizeof th) == 0 && memcmp(q, q1, sizeof q) == 0 && k0 == k1,
                  "step error: state unchanged", a, b);
            break;
        }
        for (j = 0; j < XU2008_N; ++j) {
            in_limits = in_limits && th1[j] >= xu2008_model.lower[j] && th1[j] <= xu2008_model.upper[j];
            in_rates = in_rates && fabs((double)info.qdot[j]) <= (double)xu2008_model.rate_limit[j];
        }
        check(k1 == k0 + 1 && finite_n(XU2008_N, th1) && unit_quat(q1) && in_limits && in_rates,
              "step OK: k + 1, finite state, unit quaternion, joint and rate limits", a, b);
        check(finite_n(SYMGEN_MAX_N, info.qdot) && finite_n(SYMGEN_MAX_M, info.b) && finite_n(SYMGEN_MAX_M, info.Aqdot)
                  && finite_n(3, info.p_e) && rotation(info.R_e) && finite_n(3, info.p_d) && rotation(info.R_d)
                  && finite_n(1, &info.lambda) && finite_n(1, &info.sigma) && info.sigma >= (symgen_real)0.0
                  && info.lambda >= (symgen_real)0.0,
              "step OK: finite outputs, R_e and R_d rotations, lambda, sigma >= 0", a, b);
    }
    {
        symgen_step_info_t info;
        st = symgen_planner_observe(&pl, &info);
        check(status_ok(st), "observe: status", a, b);
        if (st == SYMGEN_OK) {
            check(finite_n(3, info.p_e) && rotation(info.R_e) && finite_n(3, info.p_d) && rotation(info.R_d),
                  "observe OK: finite, rotations", a, b);
        }
    }
    check_path(&pl, (symgen_real)0.0, a, b);
    check_path(&pl, cfg->t_f, a, b);
    if (a < 0) { /* the baseline planner: the path at every extreme time */
        for (i = 0; i < N_VALUES; ++i) {
            check_path(&pl, value(i), -1, i);
        }
    }
}

static void test_planner(void)
{
    int s, v;
    planner_case(&g_cfg, g_theta0, g_quat0, -1, -1);
    for (s = 0; s < N_SLOTS; ++s) {
        for (v = 0; v < N_VALUES; ++v) {
            symgen_config_t c = g_cfg;
            symgen_real th[XU2008_N], q[4];
            memcpy(th, g_theta0, sizeof th);
            memcpy(q, g_quat0, sizeof q);
            *slot(s, &c, th, q) = value(v);
            planner_case(&c, th, q, s, v);
            /* the same with a mode switch (each paper mode), adaptive -> constant damping */
            c.mode = 1 + (s + v) % 5;
            c.damping = ((s + v) % 2 == 0) ? SYMGEN_DAMPING_CONSTANT : SYMGEN_DAMPING_NONE;
            planner_case(&c, th, q, 100 + s, v);
        }
    }
    /* the whole target displacement / start vector scaled */
    for (v = 0; v < N_VALUES; ++v) {
        symgen_config_t c = g_cfg;
        symgen_real th[XU2008_N], q[4];
        int i;
        for (i = 0; i < 3; ++i) {
            c.p_target[i] = value(v);
        }
        for (i = 0; i < XU2008_N; ++i) {
            th[i] = value(v);
        }
        for (i = 0; i < 4; ++i) {
            q[i] = value(v);
        }
        planner_case(&c, g_theta0, g_quat0, 200, v);
        planner_case(&g_cfg, th, g_quat0, 201, v);
        planner_case(&g_cfg, g_theta0, q, 202, v);
    }
}

/* ---------------------------------------------------------------- the model */

static void test_model_eval(void)
{
    int s, v;
    for (s = 0; s < XU2008_N + 4 + 2; ++s) {
        for (v = 0; v < N_VALUES; ++v) {
            symgen_real th[XU2008_N], q[4];
            symgen_terms_t T, T0;
            symgen_status_t st;
            int i;
            memcpy(th, g_theta0, sizeof th);
            memcpy(q, g_quat0, sizeof q);
            if (s < XU2008_N) {
                th[s] = value(v);
            } else if (s < XU2008_N + 4) {
                q[s - XU2008_N] = value(v);
            } else if (s == XU2008_N + 4) {
                for (i = 0; i < XU2008_N; ++i) {
                    th[i] = value(v);
                }
            } else {
                for (i = 0; i < 4; ++i) {
                    q[i] = value(v) * q[i] + value(v);
                }
            }
            memset(&T, 0x5A, sizeof T);
            memcpy(&T0, &T, sizeof T);
            st = symgen_model_eval(&xu2008_model, q, th, &T);
            check(status_ok(st), "model_eval: status", s, v);
            if (st == SYMGEN_OK) {
                check(finite_n(9, T.Hs) && finite_n(3 * XU2008_N, T.H) && finite_n(6 * XU2008_N, T.Jg)
                          && finite_n(3 * XU2008_N, T.Jlm_w) && finite_n(3, T.p_e) && rotation(T.R_e)
                          && finite_n(3, T.r_0),
                      "model_eval OK: finite terms, R_e a rotation", s, v);
            } else {
                check(memcmp(&T, &T0, sizeof T) == 0, "model_eval error: terms not written", s, v);
            }
        }
    }
}

/* ---------------------------------------------------------------- the playback */

static void test_playback(void)
{
    int s, v;
    for (s = 0; s < 5; ++s) {
        for (v = 0; v < N_VALUES; ++v) {
            symgen_real t[3] = {(symgen_real)0.0, (symgen_real)0.5, (symgen_real)1.0};
            symgen_real th[3 * XU2008_N], qd[3 * XU2008_N];
            symgen_real quat[4], dt = (symgen_real)0.01;
            symgen_joint_table_t tab;
            static symgen_playback_t pb, before;
            symgen_status_t st;
            int i;
            memcpy(quat, g_quat0, sizeof quat);
            for (i = 0; i < 3 * XU2008_N; ++i) {
                th[i] = g_theta0[i % XU2008_N];
                qd[i] = (symgen_real)0.0;
            }
            if (s == 0) {
                t[2] = value(v);
            } else if (s == 1) {
                th[XU2008_N + 1] = value(v);
            } else if (s == 2) {
                qd[XU2008_N + 2] = value(v);
            } else if (s == 3) {
                dt = value(v);
            } else {
                quat[0] = value(v);
            }
            memset(&tab, 0, sizeof tab);
            tab.n = XU2008_N;
            tab.num_knots = 3;
            tab.t = t;
            tab.theta = th;
            tab.qdot = qd;
            st = symgen_joint_table_check(&tab, &xu2008_model);
            check(status_ok(st), "joint_table_check: status", s, v);
            if (st == SYMGEN_OK) {
                int e;
                for (e = 0; e < N_VALUES; e += 3) {
                    symgen_real a[SYMGEN_MAX_N], b[SYMGEN_MAX_N];
                    symgen_status_t se = symgen_joint_table_eval(&tab, value(e), a, b);
                    check(status_ok(se), "joint_table_eval: status", s, v);
                    if (se == SYMGEN_OK) {
                        check(finite_n(XU2008_N, a) && finite_n(XU2008_N, b), "joint_table_eval OK: finite", s, v);
                    }
                }
            }
            memset(&pb, 0xA5, sizeof pb);
            memcpy(&before, &pb, sizeof pb);
            st = symgen_playback_init(&pb, &xu2008_model, &tab, quat, dt, SYMGEN_INTEGRATOR_RK4);
            check(status_ok(st), "playback_init: status", s, v);
            if (st != SYMGEN_OK) {
                check(memcmp(&pb, &before, sizeof pb) == 0, "playback_init error: struct not modified", s, v);
                continue;
            }
            for (i = 0; i < 3; ++i) {
                symgen_real tt, tt1, a[SYMGEN_MAX_N], a1[SYMGEN_MAX_N], b[SYMGEN_MAX_N], q[4], q1[4];
                int32_t k0, k1;
                memset(a, 0, sizeof a);
                memset(a1, 0, sizeof a1);
                (void)symgen_playback_get_state(&pb, &tt, a, b, q, &k0);
                st = symgen_playback_step(&pb);
                check(status_ok(st), "playback_step: status", s, v);
                (void)symgen_playback_get_state(&pb, &tt1, a1, b, q1, &k1);
                if (st != SYMGEN_OK) {
                    check(memcmp(a, a1, sizeof a) == 0 && memcmp(q, q1, sizeof q) == 0 && k0 == k1,
                          "playback_step error: state unchanged", s, v);
                    break;
                }
                check(finite_n(1, &tt1) && finite_n(XU2008_N, a1) && finite_n(XU2008_N, b) && unit_quat(q1) && k1 == k0 + 1,
                      "playback_step OK: finite state, unit quaternion", s, v);
            }
        }
    }
}

/* ---------------------------------------------------------------- introspection */

/* The documented task dimension of a mode row: 3 * popcount(ee_tasks) + 3 unless the base
 * is free (a row with m > SYMGEN_MAX_M is listed; init refuses it). */
static int32_t mode_rows(const symgen_mode_info_t *mi)
{
    int32_t rows = (mi->base != SYMGEN_BASE_FREE) ? 3 : 0;
    int bit;
    for (bit = 0; bit < 31; ++bit) {
        if ((mi->ee_tasks >> bit) & 1) {
            rows += 3;
        }
    }
    return rows;
}

static void test_introspection(void)
{
    static const int32_t ints[] = {INT32_MIN, -1000, -11, -10, -1, 0, 1, 2, 3, 4, 5, 6, 100, INT32_MAX};
    int i;
    symgen_build_info_t bi;
    int32_t count = -1;
    check(symgen_build_info(&bi) == SYMGEN_OK && bi.sizeof_real == (int32_t)sizeof(symgen_real)
              && bi.max_n == SYMGEN_MAX_N && bi.sizeof_planner == (int32_t)sizeof(symgen_planner_t),
          "build_info", 0, 0);
    check(symgen_mode_count(&count) == SYMGEN_OK && count >= 5, "mode_count", 0, 0);
    for (i = 0; i < (int)(sizeof ints / sizeof ints[0]); ++i) {
        symgen_mode_info_t mi;
        const char *name = NULL;
        const symgen_field_t *f = NULL;
        int32_t nf = -1;
        symgen_status_t st = symgen_mode_info(ints[i], &mi);
        check(status_ok(st) && (st != SYMGEN_OK || (mi.name != NULL && mi.m >= 3 && mi.m == mode_rows(&mi))),
              "mode_info", i, 0);
        check(symgen_status_name((symgen_status_t)ints[i]) != NULL, "status_name", i, 0);
        st = symgen_damping_name(ints[i], &name);
        check(status_ok(st) && (st != SYMGEN_OK || name != NULL), "damping_name", i, 0);
        st = symgen_integrator_name(ints[i], &name);
        check(status_ok(st) && (st != SYMGEN_OK || name != NULL), "integrator_name", i, 0);
        st = symgen_struct_fields(ints[i], &f, &nf);
        check(status_ok(st) && (st != SYMGEN_OK || (f != NULL && nf > 0)), "struct_fields", i, 0);
    }
}

int main(void)
{
    baseline();
    test_introspection();
    test_model_eval();
    test_playback();
    test_planner();
    printf("properties (%s): %ld passed, %ld failed\n", SYMGEN_REAL_IS_FLOAT ? "float" : "double", passed, failed);
    return failed ? 1 : 0;
}
