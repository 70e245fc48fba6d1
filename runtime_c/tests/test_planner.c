/* The planner: the fixture shared with test_planner_init.c and test_modes.c, the API
 * validation, the paper modes on the toy model, the step failures. */
#include "test_util.h"

symgen_config_t base_config(int mode)
{
    symgen_config_t c;
    symgen_real R[9];
    int i;
    memset(&c, 0, sizeof c);
    c.mode = mode;
    c.damping = SYMGEN_DAMPING_CONSTANT;
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    c.dt = SYMGEN_R(0.01);
    c.t_f = SYMGEN_R(4.0);
    c.t_s = SYMGEN_R(1.0);
    c.lambda = SYMGEN_R(0.001);
    c.epsilon = SYMGEN_R(1e-3);
    c.lambda_max = SYMGEN_R(0.0);
    c.feedback_gain = SYMGEN_R(0.0);
    /* toy start (theta0 below): p_e0 = [0.9, 0.1, 0.5], R_e0 = I */
    c.p_target[0] = SYMGEN_R(1.0);
    c.p_target[1] = SYMGEN_R(0.05);
    c.p_target[2] = SYMGEN_R(0.45);
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.2), SYMGEN_R(0.25), R);
    for (i = 0; i < 9; ++i) {
        c.R_target[i] = R[i];
    }
    c.quat_base_target[0] = SYMGEN_R(1.0);
    return c;
}

const symgen_real THETA0[7] = { SYMGEN_R(0.1), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0),
                                       SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
const symgen_real QUAT0[4] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };

/* Two planners with the same STATE: every byte before the scratch area (symgen.h:
 * a failed step leaves theta, quat, k, the path and the config unchanged, while the
 * scratch area is undefined after any step). */
int same_state(const symgen_planner_t *a, const symgen_planner_t *b)
{
    return memcmp(a, b, offsetof(symgen_planner_t, scratch)) == 0;
}

/* Run to the end; returns the status that stopped the run (SYMGEN_ERR_DONE when complete). */
symgen_status_t run_all(symgen_planner_t *pl, symgen_step_info_t *last_ok, int32_t *steps)
{
    symgen_step_info_t info;
    symgen_status_t st = SYMGEN_OK;
    int32_t k = 0;
    while (k < 100000) {
        st = symgen_planner_step(pl, &info);
        if (st != SYMGEN_OK) {
            break;
        }
        if (last_ok != NULL) {
            *last_ok = info;
        }
        ++k;
    }
    *steps = k;
    return st;
}

/* Step until a status other than OK (at most 400 steps): snap holds the state before the last
 * step, *k the number of steps taken. */
static symgen_status_t step_until_failure(symgen_planner_t *pl, symgen_planner_t *snap,
                                          symgen_step_info_t *info, int *k)
{
    symgen_status_t st = SYMGEN_OK;
    int i;
    for (i = 0; i < 400 && st == SYMGEN_OK; ++i) {
        memcpy(snap, pl, sizeof *pl);
        st = symgen_planner_step(pl, info);
    }
    *k = i;
    return st;
}

/* The longest supported run (symgen.h SYMGEN_RUN_MAX_STEPS): N = 2^22 accepted in both
 * precisions, N = 2^22 + 4 refused in float (RANGE, *pl untouched) and accepted in double
 * (dt = 2^-7: t_f = N dt exact in both precisions). */
static void test_planner_longest_run(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_planner_t snap;
    int32_t n = -1;
    c.dt = SYMGEN_R(0.0078125);
    c.t_f = c.dt * (symgen_real)4194304L;
    c.t_s = c.t_f / SYMGEN_R(4.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_OK);
    CHECK(n == 4194304L);
    c.t_f = c.dt * (symgen_real)(4194304L + 4L);
    c.t_s = c.t_f / SYMGEN_R(4.0);
    memcpy(&snap, &pl, sizeof pl);
#if SYMGEN_REAL_IS_FLOAT
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&snap, &pl, sizeof pl) == 0);
#else
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
#endif
}

static void test_planner_api_validation(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_planner_t snap;
    symgen_step_info_t info;
    symgen_step_info_t info_snap;
    symgen_real th[SYMGEN_MAX_N];
    symgen_real q[4];
    symgen_real pd[3];
    int32_t k = -1;
    int32_t n = -1;

    /* not initialised */
    memset(&pl, 0, sizeof pl);
    memset(&info, 0x5A, sizeof info);
    memcpy(&info_snap, &info, sizeof info);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_observe(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_get_state(&pl, th, q, &k), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_path(&pl, SYMGEN_R(0.0), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&info, &info_snap, sizeof info) == 0 && k == -1 && n == -1);

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(NULL, &info), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_step(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_observe(NULL, &info), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_observe(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_get_state(NULL, th, q, &k), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_get_state(&pl, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_steps_total(NULL, &n), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_steps_total(&pl, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(NULL, SYMGEN_R(0.0), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(&pl, SYMGEN_R(0.0), NULL, NULL, NULL, NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_planner_path(&pl, nan_value(), pd, NULL, NULL, NULL, NULL), SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(&pl, &snap, sizeof pl) == 0 && memcmp(&info, &info_snap, sizeof info) == 0);
    CHECK(k == -1 && n == -1);

    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_OK);
    CHECK(n == 400);
    CHECK_ST(symgen_planner_get_state(&pl, th, q, &k), SYMGEN_OK);
    CHECK(k == 0 && th[0] == THETA0[0] && q[0] == SYMGEN_R(1.0));
    k = -1;
    CHECK_ST(symgen_planner_get_state(&pl, NULL, NULL, &k), SYMGEN_OK);
    CHECK(k == 0);

    /* a scribbled planner is refused */
    pl.k = pl.n_steps + 1;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    pl = snap;
    pl.magic = 0;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    pl = snap;
    pl.n = 5;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&info, &info_snap, sizeof info) == 0);

    /* symgen_model_eval */
    {
        symgen_terms_t t;
        symgen_terms_t tsnap;
        symgen_model_t m = toy_model;
        memset(&t, 0x33, sizeof t);
        memcpy(&tsnap, &t, sizeof t);
        CHECK_ST(symgen_model_eval(NULL, QUAT0, THETA0, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, NULL, THETA0, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, NULL, &t), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, THETA0, NULL), SYMGEN_ERR_NULL);
        m.eval_terms = NULL;
        CHECK_ST(symgen_model_eval(&m, QUAT0, THETA0, &t), SYMGEN_ERR_NULL);
        m = toy_model;
        m.n = 0;
        CHECK_ST(symgen_model_eval(&m, QUAT0, THETA0, &t), SYMGEN_ERR_RANGE);
        q[0] = nan_value();
        CHECK_ST(symgen_model_eval(&toy_model, q, THETA0, &t), SYMGEN_ERR_NONFINITE);
        CHECK_ST(symgen_model_eval(&toy_fail_model, QUAT0, THETA0, &t), SYMGEN_ERR_MODEL);
        CHECK_ST(symgen_model_eval(&toy_nan_model, QUAT0, THETA0, &t), SYMGEN_ERR_MODEL);
        CHECK(memcmp(&t, &tsnap, sizeof t) == 0);
        CHECK_ST(symgen_model_eval(&toy_model, QUAT0, THETA0, &t), SYMGEN_OK);
        CHECK(near(t.p_e[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && t.R_e[0] == SYMGEN_R(1.0));
        {
            /* the used entries are the model's, bit for bit; every other entry is 0 (the
             * output had 0x33 bytes in it before) */
            symgen_terms_t d;
            symgen_terms_t z;
            const int n6 = toy_model.n;
            memset(&d, 0x44, sizeof d);
            CHECK(toy_eval_terms(QUAT0, THETA0, &d) == 0);
            memset(&z, 0, sizeof z);
            CHECK(memcmp(t.Hs, d.Hs, sizeof t.Hs) == 0 && memcmp(t.r_0, d.r_0, sizeof t.r_0) == 0);
            CHECK(memcmp(t.H, d.H, sizeof(symgen_real) * (size_t)(3 * n6)) == 0);
            CHECK(memcmp(t.Jg, d.Jg, sizeof(symgen_real) * (size_t)(6 * n6)) == 0);
            CHECK(memcmp(t.Jlm_w, d.Jlm_w, sizeof(symgen_real) * (size_t)(3 * n6)) == 0);
            CHECK(memcmp(t.p_e, d.p_e, 3 * sizeof(symgen_real)) == 0 && memcmp(t.R_e, d.R_e, 9 * sizeof(symgen_real)) == 0);
            CHECK(memcmp(&t.H[3 * n6], z.H, sizeof(symgen_real) * (size_t)(3 * (SYMGEN_MAX_N - n6))) == 0);
            CHECK(memcmp(&t.Jg[6 * n6], z.Jg, sizeof(symgen_real) * (size_t)(6 * (SYMGEN_MAX_EE * SYMGEN_MAX_N - n6))) == 0);
            CHECK(memcmp(&t.Jlm_w[3 * n6], z.Jlm_w, sizeof(symgen_real) * (size_t)(3 * (SYMGEN_MAX_N - n6))) == 0);
            CHECK(memcmp(&t.p_e[3], z.p_e, sizeof(symgen_real) * (size_t)(3 * (SYMGEN_MAX_EE - 1))) == 0);
            CHECK(memcmp(&t.R_e[9], z.R_e, sizeof(symgen_real) * (size_t)(9 * (SYMGEN_MAX_EE - 1))) == 0);
        }
    }
}

static void test_planner_mode1(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_step_info_t info;
    symgen_step_info_t first;
    symgen_step_info_t obs;
    symgen_real vd[3];
    symgen_real wd[3];
    symgen_real snap_theta[SYMGEN_MAX_N];
    int32_t steps = 0;
    int32_t n = 0;
    symgen_status_t st;
    int i;

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    /* the path at t = 0 is the start, at t_f the target */
    CHECK(near(pl.p0[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && pl.R0e[0] == SYMGEN_R(1.0));
    CHECK(pl.phi_e[0] > SYMGEN_R(0.0) && pl.phi_b == SYMGEN_R(0.0));
    {
        symgen_real pd[3];
        symgen_real Rd[9];
        CHECK_ST(symgen_planner_path(&pl, c.t_f, pd, Rd, vd, wd, NULL), SYMGEN_OK);
        CHECK(near_n(3, pd, c.p_target, TOL(1e-15, 1e-6)) && near_n(9, Rd, c.R_target, TOL(1e-15, 1e-6)));
        CHECK(vd[0] == SYMGEN_R(0.0) && wd[2] == SYMGEN_R(0.0));
    }

    /* step 0: sdot = 0, so qdot = 0 and the state does not move */
    CHECK_ST(symgen_planner_step(&pl, &first), SYMGEN_OK);
    CHECK(first.k == 0 && first.t == SYMGEN_R(0.0) && all_eq(6, first.qdot, SYMGEN_R(0.0)));
    CHECK(near_n(3, first.p_d, first.p_e, TOL(1e-15, 1e-6)) && near_n(9, first.R_d, first.R_e, TOL(1e-15, 1e-6)));
    /* the toy's sigma is in [0.9512, 1.06); above eps the logged value is the bound of
     * docs/planner.md step 4, in [sigma / sqrt(6), sigma] */
    CHECK(first.sigma >= SYMGEN_R(0.9512) / SYMGEN_R(2.45) && first.sigma < SYMGEN_R(1.06) && first.lambda == c.lambda && first.singular_region == 0);
    CHECK(pl.k == 1);

    /* a middle step: b = [v_d; w_d], A qdot ~ b */
    for (i = 0; i < 150; ++i) {
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    }
    CHECK(info.k == 150 && near(info.t, SYMGEN_R(1.5), TOL(1e-14, 1e-6)));
    CHECK_ST(symgen_planner_path(&pl, info.t, NULL, NULL, vd, wd, NULL), SYMGEN_OK);
    CHECK(near_n(3, info.b, vd, TOL(0.0, 0.0)) && near_n(3, &info.b[3], wd, TOL(0.0, 0.0)));
    CHECK(near_n(6, info.Aqdot, info.b, TOL(1e-5, 1e-4)));
    CHECK(pl.quat[1] != SYMGEN_R(0.0) || pl.quat[2] != SYMGEN_R(0.0)); /* base floats in mode 1 */

    st = run_all(&pl, &info, &steps);
    CHECK(st == SYMGEN_ERR_DONE);
    CHECK(steps == 400 - 151 && pl.k == 400);
    CHECK_ST(symgen_planner_steps_total(&pl, &n), SYMGEN_OK);
    CHECK(n == 400);
    /* after the last step: DONE, info untouched */
    memcpy(snap_theta, pl.theta, sizeof snap_theta);
    memset(&info, 0x11, sizeof info);
    first = info;
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_DONE);
    CHECK(memcmp(&info, &first, sizeof info) == 0 && memcmp(snap_theta, pl.theta, sizeof snap_theta) == 0);
    /* the final state reaches the target (open loop, Euler) */
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(obs.k == 400 && near(obs.t, SYMGEN_R(4.0), TOL(1e-14, 1e-5)));
    CHECK(near_n(3, obs.p_d, c.p_target, TOL(1e-15, 1e-6)));
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(2e-3, 3e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
    CHECK(all_eq(6, obs.qdot, SYMGEN_R(0.0)) && obs.sigma == SYMGEN_R(0.0));

    /* closed loop tracks much closer */
    c.feedback_gain = SYMGEN_R(5.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE);
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-4, 1e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(3e-4, 1e-3)));

    /* RK4, open loop: the same target */
    c.feedback_gain = SYMGEN_R(0.0);
    c.integrator = SYMGEN_INTEGRATOR_RK4;
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE && steps == 400);
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-5, 1e-3)));
    CHECK(near_n(9, obs.R_e, c.R_target, TOL(1e-5, 1e-3)));
    {
        symgen_real nq = SYMGEN_SQRT(pl.quat[0] * pl.quat[0] + pl.quat[1] * pl.quat[1]
                                     + pl.quat[2] * pl.quat[2] + pl.quat[3] * pl.quat[3]);
        CHECK(near(nq, SYMGEN_R(1.0), TOL(1e-15, 1e-6)));
    }

    /* a redundant 7-joint arm (when SYMGEN_MAX_N allows) */
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    c.damping = SYMGEN_DAMPING_ADAPTIVE;
    c.lambda = SYMGEN_R(0.0);
    c.lambda_max = SYMGEN_R(0.05);
    CHECK_ST(symgen_planner_init(&pl, &toy_model7, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
    CHECK(info.lambda == SYMGEN_R(0.0));
    CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
    CHECK(near_n(3, obs.p_e, c.p_target, TOL(2e-3, 3e-3)));
}

static void test_planner_modes_2_to_5(void)
{
    symgen_planner_t pl;
    symgen_step_info_t obs;
    symgen_step_info_t info;
    symgen_config_t c;
    int32_t steps;
    symgen_real qt[4];
    symgen_real h;
    int mode;

    /* modes 2, 3 (base still): exact solve keeps H qdot = 0, so the base does not turn */
    for (mode = 2; mode <= 3; ++mode) {
        c = base_config(mode);
        c.damping = SYMGEN_DAMPING_NONE;
        c.lambda = SYMGEN_R(0.0);
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
        CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
        CHECK(near_n(4, pl.quat, QUAT0, TOL(1e-14, 1e-6)));
        CHECK(near(info.b[0], SYMGEN_R(0.0), TOL(0.0, 0.0)) && near_n(3, info.Aqdot, info.b, TOL(1e-14, 1e-5)));
        CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
        if (mode == 2) {
            CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-3, 2e-3)));
        } else {
            CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
        }
    }
    /* modes 4, 5 (base steered about a fixed axis to the target attitude) */
    h = SYMGEN_R(0.05);
    qt[0] = SYMGEN_COS(h);
    qt[1] = SYMGEN_SIN(h) * SYMGEN_R(0.6);
    qt[2] = SYMGEN_R(0.0);
    qt[3] = SYMGEN_SIN(h) * SYMGEN_R(-0.8);
    for (mode = 4; mode <= 5; ++mode) {
        int integ;
        for (integ = SYMGEN_INTEGRATOR_EULER; integ <= SYMGEN_INTEGRATOR_RK4; ++integ) {
            c = base_config(mode);
            c.damping = SYMGEN_DAMPING_NONE;
            c.lambda = SYMGEN_R(0.0);
            c.integrator = integ;
            memcpy(c.quat_base_target, qt, sizeof qt);
            CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
            CHECK(near(pl.phi_b, SYMGEN_R(0.1), TOL(1e-14, 1e-6)));
            CHECK(run_all(&pl, &info, &steps) == SYMGEN_ERR_DONE && steps == 400);
            CHECK(near_n(4, pl.quat, qt, TOL(1e-6, 1e-4)));
            CHECK(near_n(6, info.Aqdot, info.b, TOL(1e-13, 1e-5)));
            CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_OK);
            if (mode == 4) {
                CHECK(near_n(3, obs.p_e, c.p_target, TOL(1e-3, 2e-3)));
            } else {
                CHECK(near_n(9, obs.R_e, c.R_target, TOL(5e-3, 6e-3)));
            }
        }
    }
}

static void test_planner_failures(void)
{
    symgen_config_t c = base_config(1);
    symgen_planner_t pl;
    symgen_planner_t snap;
    symgen_step_info_t info;
    symgen_status_t st;
    int32_t steps;
    int k;

    /* SINGULAR (damping none on a rank-5 Jg): state unchanged, sigma reported */
    c.damping = SYMGEN_DAMPING_NONE;
    c.lambda = SYMGEN_R(0.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_singular_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_SINGULAR);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == 0 && info.singular_region == 1 && info.sigma < TOL(1e-6, 1e-2) && info.lambda == SYMGEN_R(0.0));
    CHECK(near(info.p_e[0], SYMGEN_R(0.9), TOL(1e-15, 1e-6)) && info.R_d[0] != SYMGEN_R(0.0));
    CHECK(all_eq(6, info.qdot, SYMGEN_R(0.0)));
    /* adaptive damping passes through it */
    c.damping = SYMGEN_DAMPING_ADAPTIVE;
    c.lambda_max = SYMGEN_R(0.05);
    CHECK_ST(symgen_planner_init(&pl, &toy_singular_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    CHECK(info.singular_region == 1 && near(info.lambda, SYMGEN_R(0.05), TOL(1e-6, 1e-3)));
    CHECK(run_all(&pl, NULL, &steps) == SYMGEN_ERR_DONE);

    /* RATE_LIMIT with slow joints: the run stops on the ramp; state as before that step */
    c = base_config(1);
    CHECK_ST(symgen_planner_init(&pl, &toy_slow_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = step_until_failure(&pl, &snap, &info, &k);
    CHECK(st == SYMGEN_ERR_RATE_LIMIT && k > 1 && k < 400);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == pl.k && info.qdot[0] != SYMGEN_R(0.0) && info.b[0] != SYMGEN_R(0.0));
    CHECK(SYMGEN_FABS(info.qdot[0]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[3]) > SYMGEN_R(0.02)
          || SYMGEN_FABS(info.qdot[4]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[5]) > SYMGEN_R(0.02)
          || SYMGEN_FABS(info.qdot[1]) > SYMGEN_R(0.02) || SYMGEN_FABS(info.qdot[2]) > SYMGEN_R(0.02));
    /* the failing step is repeatable: same status, state still unchanged */
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);
    CHECK(same_state(&pl, &snap));

    /* RK4 checks the limits at every stage: stage 1 at t = 0 has qdot = 0, stage 2 does not */
    c.integrator = SYMGEN_INTEGRATOR_RK4;
    CHECK_ST(symgen_planner_init(&pl, &toy_tiny_rate_model, &c, THETA0, QUAT0), SYMGEN_OK);
    memcpy(&snap, &pl, sizeof pl);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);
    CHECK(same_state(&pl, &snap) && all_eq(6, info.qdot, SYMGEN_R(0.0)) && info.sigma > SYMGEN_R(0.0));
    /* with Euler the first step passes (qdot = 0) and the second fails */
    c.integrator = SYMGEN_INTEGRATOR_EULER;
    CHECK_ST(symgen_planner_init(&pl, &toy_tiny_rate_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_RATE_LIMIT);

    /* JOINT_LIMIT: joint 0 may not pass 0.102 (the path needs about +0.1) */
    c = base_config(2);
    CHECK_ST(symgen_planner_init(&pl, &toy_tight_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = step_until_failure(&pl, &snap, &info, &k);
    CHECK(st == SYMGEN_ERR_JOINT_LIMIT && k > 1 && k < 400);
    CHECK(same_state(&pl, &snap) && pl.theta[0] <= SYMGEN_R(0.102));
    CHECK(pl.theta[0] + c.dt * info.qdot[0] > SYMGEN_R(0.102));

    /* FACTOR when the solve overflows with every term and b finite (Euler: the pose and the
     * report are in info, the rates are 0; RK4: at a later stage), the state unchanged */
    {
        int rk4;
        for (rk4 = 0; rk4 < 2; ++rk4) {
            c = base_config(1);
            c.feedback_gain = SYMGEN_R(1.0);
            c.integrator = (rk4 != 0) ? SYMGEN_INTEGRATOR_RK4 : SYMGEN_INTEGRATOR_EULER;
            CHECK_ST(symgen_planner_init(&pl, &toy_overflow_model, &c, THETA0, QUAT0), SYMGEN_OK);
            st = step_until_failure(&pl, &snap, &info, &k);
            CHECK(st == SYMGEN_ERR_FACTOR && k > 1 && k < 400);
            CHECK(same_state(&pl, &snap));
            CHECK((rk4 != 0) || (all_eq(SYMGEN_MAX_N, info.qdot, SYMGEN_R(0.0)) && all_eq(SYMGEN_MAX_M, info.b, SYMGEN_R(0.0))
                                  && all_eq(SYMGEN_MAX_M, info.Aqdot, SYMGEN_R(0.0)) && info.sigma > SYMGEN_R(0.0)
                                  && info.lambda == c.lambda && info.p_e[0] > SYMGEN_R(1e30)));
            CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_ERR_FACTOR);
            CHECK(same_state(&pl, &snap));
        }
    }

    /* MODEL during the run: info keeps t, p_d, R_d; p_e is 0 */
    c = base_config(1);
    CHECK_ST(symgen_planner_init(&pl, &toy_late_fail_model, &c, THETA0, QUAT0), SYMGEN_OK);
    st = step_until_failure(&pl, &snap, &info, &k);
    CHECK(st == SYMGEN_ERR_MODEL && k > 1);
    CHECK(same_state(&pl, &snap));
    CHECK(info.k == pl.k && info.t > SYMGEN_R(0.0) && info.p_d[0] > SYMGEN_R(0.9) && info.p_e[0] == SYMGEN_R(0.0));
    CHECK(info.sigma == SYMGEN_R(0.0) && info.R_d[8] != SYMGEN_R(0.0));
    {
        symgen_step_info_t obs;
        CHECK_ST(symgen_planner_observe(&pl, &obs), SYMGEN_ERR_MODEL);
        CHECK(obs.p_d[0] == info.p_d[0] && obs.p_e[0] == SYMGEN_R(0.0));
    }

    /* a NaN in any term the step reads, appearing during the run (Euler: at a step's model
     * evaluation; RK4: at stage 2), with and without feedback (K = 0: p_e, R_e are not in
     * b): MODEL, the state unchanged; with Euler info has no pose and no sigma */
    {
        static const int term_mode[6] = { 1, 1, 1, 3, 2, 4 }; /* H: held, H_s: steered */
        int term;
        int integ;
        int gain;
        for (term = 0; term < 6; ++term) {
            for (integ = 0; integ < 2; ++integ) {
                for (gain = 0; gain < 2; ++gain) {
                    c = base_config(term_mode[term]);
                    c.integrator = integ ? SYMGEN_INTEGRATOR_RK4 : SYMGEN_INTEGRATOR_EULER;
                    if (gain == 0) {
                        c.feedback_gain = SYMGEN_R(0.0);
                    }
                    toy_nan_term = term;
                    toy_nan_after = 1 + 6; /* init, then 6 evaluations */
                    CHECK_ST(symgen_planner_init(&pl, &toy_late_nan_model, &c, THETA0, QUAT0), SYMGEN_OK);
                    st = step_until_failure(&pl, &snap, &info, &k);
                    CHECK(st == SYMGEN_ERR_MODEL && k == (integ ? 2 : 7));
                    CHECK(same_state(&pl, &snap));
                    CHECK(integ || (info.p_e[0] == SYMGEN_R(0.0) && info.sigma == SYMGEN_R(0.0)
                                    && info.qdot[0] == SYMGEN_R(0.0)));
                }
            }
        }
    }
}

void test_planner(void)
{
    test_planner_longest_run();
    test_planner_api_validation();
    test_planner_mode1();
    test_planner_modes_2_to_5();
    test_planner_failures();
}
