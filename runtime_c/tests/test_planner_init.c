/* symgen_planner_init validation, table-driven: each row is {mutation of a valid set of
 * inputs, expected status}. A row with a count runs its mutation once per index (every
 * entry of an array). Every failing init must leave the planner byte for byte unchanged;
 * rows that expect SYMGEN_OK check that the mutated inputs are accepted. */
#include "test_util.h"

/* Everything init receives: copies the mutations may change, and the pointers passed. */
typedef struct {
    symgen_model_t model;
    symgen_real lower[6];
    symgen_real upper[6];
    symgen_real rate[6];
    symgen_config_t config;
    symgen_real theta0[SYMGEN_MAX_N];
    symgen_real quat0[4];
    const symgen_model_t *model_arg;
    const symgen_config_t *config_arg;
    const symgen_real *theta_arg;
    const symgen_real *quat_arg;
} init_case_t;

typedef void (*mutation_fn)(init_case_t *x, int i);

typedef struct {
    const char *what;
    mutation_fn mutate;
    int count;                 /* indices 0..count-1 */
    symgen_status_t expected;
} init_row_t;

/* The valid inputs: toy_model (its own limits), base_config(1), THETA0, QUAT0. */
static void valid_case(init_case_t *x)
{
    memset(x, 0, sizeof *x);
    x->model = toy_model;
    x->config = base_config(1);
    memcpy(x->theta0, THETA0, 6 * sizeof x->theta0[0]);
    memcpy(x->quat0, QUAT0, sizeof x->quat0);
    x->model_arg = &x->model;
    x->config_arg = &x->config;
    x->theta_arg = x->theta0;
    x->quat_arg = x->quat0;
}

/* Limits [-1, 1] and rate limits 1 on every joint (THETA0 is inside). */
static void narrow_limits(init_case_t *x)
{
    int j;
    for (j = 0; j < 6; ++j) {
        x->lower[j] = SYMGEN_R(-1.0);
        x->upper[j] = SYMGEN_R(1.0);
        x->rate[j] = SYMGEN_R(1.0);
    }
    x->model.lower = x->lower;
    x->model.upper = x->upper;
    x->model.rate_limit = x->rate;
}

/* The i-th real scalar of the config. */
static symgen_real *config_real(symgen_config_t *c, int i)
{
    symgen_real *const fields[7] = { &c->dt, &c->t_f, &c->t_s, &c->lambda, &c->epsilon, &c->lambda_max,
                                     &c->feedback_gain };
    return fields[i];
}

#define MUTATION(name, ...)                                                          \
    static void name(init_case_t *x, int i)                                          \
    {                                                                                \
        (void)i;                                                                     \
        __VA_ARGS__;                                                                 \
    }

MUTATION(none, (void)x)
/* NULL pointers */
MUTATION(null_quat0, x->quat_arg = NULL)
MUTATION(null_theta0, x->theta_arg = NULL)
MUTATION(null_config, x->config_arg = NULL)
MUTATION(null_model, x->model_arg = NULL)
MUTATION(null_eval, x->model.eval_terms = NULL)
MUTATION(null_lower, x->model.lower = NULL)
MUTATION(null_upper, x->model.upper = NULL)
MUTATION(null_rate, x->model.rate_limit = NULL)
/* model n */
MUTATION(n_zero, x->model.n = 0)
MUTATION(n_above_max, x->model.n = SYMGEN_MAX_N + 1)
MUTATION(n_negative, x->model.n = -3)
/* mode, damping, integrator */
MUTATION(mode_zero, x->config.mode = 0)
MUTATION(k_zero, x->model.k = 0)
MUTATION(k_above_max, x->model.k = SYMGEN_MAX_EE + 1)
MUTATION(mode_past_table, x->config.mode = 10) /* 6 is the test-only row in -DSYMGEN_TEST_MODES builds */
MUTATION(mode_two_ee, x->config.mode = SYMGEN_MODE_DUAL_POSE) /* the toy model has one end effector */
MUTATION(mode_six, x->config.mode = 6)
MUTATION(mode_negative, x->config.mode = -1)
MUTATION(damping_zero, x->config.damping = 0)
MUTATION(damping_four, x->config.damping = 4)
MUTATION(integrator_zero, x->config.integrator = 0)
MUTATION(integrator_three, x->config.integrator = 3)
/* NaN / Inf */
MUTATION(config_real_nan, *config_real(&x->config, i) = nan_value())
MUTATION(config_real_inf, *config_real(&x->config, i) = inf_value())
MUTATION(p_target_nan, x->config.p_target[i] = nan_value())
MUTATION(R_target_inf, x->config.R_target[i] = inf_value())
MUTATION(quat_target_nan, x->config.quat_base_target[i] = nan_value())
MUTATION(theta0_nan, x->theta0[i] = nan_value())
MUTATION(quat0_inf, x->quat0[i] = inf_value())
/* model limits */
MUTATION(limits_narrow, narrow_limits(x))
MUTATION(lower_nan, narrow_limits(x); x->lower[2] = nan_value())
MUTATION(lower_equals_upper, narrow_limits(x); x->lower[2] = SYMGEN_R(1.0))
MUTATION(upper_inf, narrow_limits(x); x->upper[4] = inf_value())
MUTATION(rate_zero, narrow_limits(x); x->rate[5] = SYMGEN_R(0.0))
MUTATION(rate_negative, narrow_limits(x); x->rate[5] = SYMGEN_R(-1.0))
MUTATION(rate_nan, narrow_limits(x); x->rate[5] = nan_value())
/* theta0 against the limits */
MUTATION(theta0_above, narrow_limits(x); x->theta0[3] = SYMGEN_R(1.5))
MUTATION(theta0_below, narrow_limits(x); x->theta0[3] = SYMGEN_R(-1.5))
MUTATION(theta0_on_limit, narrow_limits(x); x->theta0[3] = SYMGEN_R(1.0))
/* timing */
MUTATION(dt_zero, x->config.dt = SYMGEN_R(0.0))
MUTATION(dt_negative, x->config.dt = SYMGEN_R(-0.01))
MUTATION(dt_not_whole, x->config.dt = SYMGEN_R(0.03))     /* 4 / 0.03 is not whole */
MUTATION(dt_one_step_off, x->config.dt = SYMGEN_R(5.0))   /* N = round(0.8) = 1 but 5 != 4 */
MUTATION(dt_no_step, x->config.dt = SYMGEN_R(100.0))      /* N = 0 */
MUTATION(dt_too_many_steps, x->config.dt = SYMGEN_R(1e-12))
MUTATION(t_f_zero, x->config.t_f = SYMGEN_R(0.0))
MUTATION(t_f_negative, x->config.t_f = SYMGEN_R(-4.0))
MUTATION(t_s_zero, x->config.t_s = SYMGEN_R(0.0))
MUTATION(t_s_above_half, x->config.t_s = SYMGEN_R(2.01))
MUTATION(t_s_half, x->config.t_s = SYMGEN_R(2.0))         /* t_f / 2: accepted */
/* damping and gain */
MUTATION(lambda_negative, x->config.lambda = SYMGEN_R(-0.1))
MUTATION(lambda_one, x->config.lambda = SYMGEN_R(1.0))
MUTATION(epsilon_zero, x->config.epsilon = SYMGEN_R(0.0))
MUTATION(adaptive_lambda_max_zero, x->config.damping = SYMGEN_DAMPING_ADAPTIVE; x->config.lambda_max = SYMGEN_R(0.0))
MUTATION(adaptive_lambda_max_big, x->config.damping = SYMGEN_DAMPING_ADAPTIVE; x->config.lambda_max = SYMGEN_R(1.5))
MUTATION(gain_negative, x->config.feedback_gain = SYMGEN_R(-1.0))
/* unit quaternions (1e-6) and the target rotation */
MUTATION(quat0_long, x->quat0[0] = SYMGEN_R(1.0) + SYMGEN_R(2e-6))
MUTATION(quat0_zero_w, x->quat0[0] = SYMGEN_R(0.0))
MUTATION(quat0_within_tol, x->quat0[0] = SYMGEN_R(1.0) + SYMGEN_R(5e-7))
MUTATION(quat_target_short, x->config.quat_base_target[0] = SYMGEN_R(0.5))
MUTATION(R_target_not_orthonormal, x->config.R_target[0] += SYMGEN_R(1e-4))
MUTATION(R_target_reflection, x->config.R_target[0] = -x->config.R_target[0];
         x->config.R_target[1] = -x->config.R_target[1]; x->config.R_target[2] = -x->config.R_target[2])
/* the model fails at the start */
MUTATION(model_fails, x->model = toy_fail_model)
MUTATION(model_nan, x->model = toy_nan_model)

/* DLS kernel tables (symgen_model_t n_dls, dls): for m = n = 6, the loops themselves,
 * counting their calls (what a generated <robot>_dls.c provides, tests/runtime/
 * test_dls_kernels.py) */
static int g_kernel_calls;
static symgen_status_t kern_qr(const symgen_real *A, symgen_real lam, symgen_real pivot_rel, symgen_real tiny,
                               symgen_dls_work_t *w)
{
    ++g_kernel_calls;
    return (pivot_rel == SYMGEN_R(SYMGEN_PIVOT_REL)) && (tiny == SYMGEN_REAL_TINY)
               ? symgen_k_qr_loops(6, 6, A, lam, w) : SYMGEN_ERR_RANGE;
}
static void kern_apply_u(symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot)
{
    symgen_k_qr_apply_loops(6, 6, SYMGEN_R(0.0), w, z, qdot);
}
static void kern_apply_d(symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot)
{
    symgen_k_qr_apply_loops(6, 6, SYMGEN_R(1.0), w, z, qdot); /* (lam > 0: the damped rows) */
}
static const symgen_dls_kernel_t DLS_OK[2] = { { 3, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d },
                                               { 6, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d } };
static const symgen_dls_kernel_t DLS_NULL_FN[4] = { { 6, 6, NULL, kern_qr, kern_apply_u, kern_apply_d },
                                                    { 6, 6, kern_qr, NULL, kern_apply_u, kern_apply_d },
                                                    { 6, 6, kern_qr, kern_qr, NULL, kern_apply_d },
                                                    { 6, 6, kern_qr, kern_qr, kern_apply_u, NULL } };
static const symgen_dls_kernel_t DLS_BAD_M[3] = { { 0, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d },
                                                  { -6, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d },
                                                  { SYMGEN_MAX_M + 1, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d } };
static const symgen_dls_kernel_t DLS_TWICE[2] = { { 6, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d },
                                                  { 6, 6, kern_qr, kern_qr, kern_apply_u, kern_apply_d } };
MUTATION(dls_valid, x->model.n_dls = 2; x->model.dls = DLS_OK)
MUTATION(dls_none_null, x->model.n_dls = 0; x->model.dls = NULL)
MUTATION(dls_count_negative, x->model.n_dls = -1; x->model.dls = DLS_OK)
MUTATION(dls_count_above, x->model.n_dls = SYMGEN_MAX_M + 1; x->model.dls = DLS_OK)
MUTATION(dls_table_null, x->model.n_dls = 1; x->model.dls = NULL)
MUTATION(dls_fn_null, x->model.n_dls = 1; x->model.dls = &DLS_NULL_FN[i])
MUTATION(dls_bad_m, x->model.n_dls = 1; x->model.dls = &DLS_BAD_M[i])
MUTATION(dls_m_twice, x->model.n_dls = 2; x->model.dls = DLS_TWICE)
static const symgen_dls_kernel_t DLS_OTHER_N[1] = { { 6, 7, kern_qr, kern_qr, kern_apply_u, kern_apply_d } };
MUTATION(dls_other_n, x->model.n_dls = 1; x->model.dls = DLS_OTHER_N)

static const init_row_t ROWS[] = {
    { "valid inputs", none, 1, SYMGEN_OK },
    { "quat0 NULL", null_quat0, 1, SYMGEN_ERR_NULL },
    { "theta0 NULL", null_theta0, 1, SYMGEN_ERR_NULL },
    { "config NULL", null_config, 1, SYMGEN_ERR_NULL },
    { "model NULL", null_model, 1, SYMGEN_ERR_NULL },
    { "eval_terms NULL", null_eval, 1, SYMGEN_ERR_NULL },
    { "lower NULL", null_lower, 1, SYMGEN_ERR_NULL },
    { "upper NULL", null_upper, 1, SYMGEN_ERR_NULL },
    { "rate_limit NULL", null_rate, 1, SYMGEN_ERR_NULL },
    { "n = 0", n_zero, 1, SYMGEN_ERR_RANGE },
    { "n = SYMGEN_MAX_N + 1", n_above_max, 1, SYMGEN_ERR_RANGE },
    { "n = -3", n_negative, 1, SYMGEN_ERR_RANGE },
    { "mode 0", mode_zero, 1, SYMGEN_ERR_MODE },
    { "k = 0", k_zero, 1, SYMGEN_ERR_RANGE },
    { "k = SYMGEN_MAX_EE + 1", k_above_max, 1, SYMGEN_ERR_RANGE },
    { "mode 10", mode_past_table, 1, SYMGEN_ERR_MODE },
    { "a two-end-effector mode on a one-end-effector model", mode_two_ee, 1, SYMGEN_ERR_MODE },
#ifndef SYMGEN_TEST_MODES
    { "mode 6 (no test modes)", mode_six, 1, SYMGEN_ERR_MODE },
#else
    { "mode 6 (the test-only row)", mode_six, 1, SYMGEN_OK },
#endif
    { "mode -1", mode_negative, 1, SYMGEN_ERR_MODE },
    { "damping 0", damping_zero, 1, SYMGEN_ERR_MODE },
    { "damping 4", damping_four, 1, SYMGEN_ERR_MODE },
    { "integrator 0", integrator_zero, 1, SYMGEN_ERR_MODE },
    { "integrator 3", integrator_three, 1, SYMGEN_ERR_MODE },
    { "a config real NaN", config_real_nan, 7, SYMGEN_ERR_NONFINITE },
    { "a config real Inf", config_real_inf, 7, SYMGEN_ERR_NONFINITE },
    { "p_target NaN", p_target_nan, 3, SYMGEN_ERR_NONFINITE },
    { "R_target Inf", R_target_inf, 9, SYMGEN_ERR_NONFINITE },
    { "quat_base_target NaN", quat_target_nan, 4, SYMGEN_ERR_NONFINITE },
    { "theta0 NaN", theta0_nan, 6, SYMGEN_ERR_NONFINITE },
    { "quat0 Inf", quat0_inf, 4, SYMGEN_ERR_NONFINITE },
    { "limits [-1, 1], rates 1", limits_narrow, 1, SYMGEN_OK },
    { "lower NaN", lower_nan, 1, SYMGEN_ERR_NONFINITE },
    { "lower == upper", lower_equals_upper, 1, SYMGEN_ERR_RANGE },
    { "upper Inf", upper_inf, 1, SYMGEN_ERR_NONFINITE },
    { "rate_limit 0", rate_zero, 1, SYMGEN_ERR_RANGE },
    { "rate_limit < 0", rate_negative, 1, SYMGEN_ERR_RANGE },
    { "rate_limit NaN", rate_nan, 1, SYMGEN_ERR_NONFINITE },
    { "theta0 above upper", theta0_above, 1, SYMGEN_ERR_RANGE },
    { "theta0 below lower", theta0_below, 1, SYMGEN_ERR_RANGE },
    { "theta0 on the limit", theta0_on_limit, 1, SYMGEN_OK },
    { "dt 0", dt_zero, 1, SYMGEN_ERR_RANGE },
    { "dt < 0", dt_negative, 1, SYMGEN_ERR_RANGE },
    { "t_f not a whole multiple of dt", dt_not_whole, 1, SYMGEN_ERR_RANGE },
    { "N dt != t_f", dt_one_step_off, 1, SYMGEN_ERR_RANGE },
    { "N = 0", dt_no_step, 1, SYMGEN_ERR_RANGE },
    { "too many steps", dt_too_many_steps, 1, SYMGEN_ERR_RANGE },
    { "t_f 0", t_f_zero, 1, SYMGEN_ERR_RANGE },
    { "t_f < 0", t_f_negative, 1, SYMGEN_ERR_RANGE },
    { "t_s 0", t_s_zero, 1, SYMGEN_ERR_RANGE },
    { "t_s > t_f / 2", t_s_above_half, 1, SYMGEN_ERR_RANGE },
    { "t_s = t_f / 2", t_s_half, 1, SYMGEN_OK },
    { "lambda < 0", lambda_negative, 1, SYMGEN_ERR_RANGE },
    { "lambda 1", lambda_one, 1, SYMGEN_ERR_RANGE },
    { "epsilon 0", epsilon_zero, 1, SYMGEN_ERR_RANGE },
    { "adaptive, lambda_max 0", adaptive_lambda_max_zero, 1, SYMGEN_ERR_RANGE },
    { "adaptive, lambda_max 1.5", adaptive_lambda_max_big, 1, SYMGEN_ERR_RANGE },
    { "feedback_gain < 0", gain_negative, 1, SYMGEN_ERR_RANGE },
    { "|quat0| = 1 + 2e-6", quat0_long, 1, SYMGEN_ERR_RANGE },
    { "quat0 w = 0", quat0_zero_w, 1, SYMGEN_ERR_RANGE },
    { "|quat0| = 1 + 5e-7", quat0_within_tol, 1, SYMGEN_OK },
    { "|quat_base_target| != 1", quat_target_short, 1, SYMGEN_ERR_RANGE },
    { "R_target not orthonormal", R_target_not_orthonormal, 1, SYMGEN_ERR_RANGE },
    { "R_target a reflection", R_target_reflection, 1, SYMGEN_ERR_RANGE },
    { "model fails", model_fails, 1, SYMGEN_ERR_MODEL },
    { "model returns NaN", model_nan, 1, SYMGEN_ERR_MODEL },
    { "DLS kernels for m = 3, 6", dls_valid, 1, SYMGEN_OK },
    { "no DLS kernels, table NULL", dls_none_null, 1, SYMGEN_OK },
    { "n_dls < 0", dls_count_negative, 1, SYMGEN_ERR_RANGE },
    { "n_dls > SYMGEN_MAX_M", dls_count_above, 1, SYMGEN_ERR_RANGE },
    { "n_dls = 1, dls NULL", dls_table_null, 1, SYMGEN_ERR_NULL },
    { "a DLS kernel function NULL", dls_fn_null, 4, SYMGEN_ERR_NULL },
    { "a DLS kernel's m outside 1..SYMGEN_MAX_M", dls_bad_m, 3, SYMGEN_ERR_RANGE },
    { "two DLS kernels for one m", dls_m_twice, 1, SYMGEN_ERR_RANGE },
    { "a DLS kernel for another n", dls_other_n, 1, SYMGEN_ERR_RANGE },
};

/* One row at index i: init on a scribbled planner; a failure must leave it unchanged. */
static void run_row(const init_row_t *row, int i)
{
    static symgen_planner_t pl;
    static symgen_planner_t snap;
    init_case_t x;
    symgen_status_t st;
    valid_case(&x);
    row->mutate(&x, i);
    memset(&pl, 0xA5, sizeof pl);
    memcpy(&snap, &pl, sizeof pl);
    st = symgen_planner_init(&pl, x.model_arg, x.config_arg, x.theta_arg, x.quat_arg);
    if ((st != row->expected) || ((st != SYMGEN_OK) && (memcmp(&pl, &snap, sizeof pl) != 0))) {
        ++g_failed;
        printf("FAIL %s: init row \"%s\" [%d] returned %d, expected %d (or modified the planner)\n", __FILE__,
               row->what, i, (int)st, (int)row->expected);
    } else {
        ++g_passed;
    }
}

void test_planner_init(void)
{
    static symgen_planner_t pl;
    symgen_config_t c0 = base_config(1);
    size_t r;
    int i;
    for (r = 0; r < sizeof ROWS / sizeof ROWS[0]; ++r) {
        for (i = 0; i < ROWS[r].count; ++i) {
            run_row(&ROWS[r], i);
        }
    }
    /* a NULL planner */
    CHECK_ST(symgen_planner_init(NULL, &toy_model, &c0, THETA0, QUAT0), SYMGEN_ERR_NULL);
    /* a model's DLS kernels: the planner runs the one for its mode's m (and no other), with
     * the same results as the loops; a planner whose kernel index does not fit its model
     * is refused */
    {
        static symgen_planner_t pk;
        symgen_model_t mk = toy_model;
        symgen_step_info_t a;
        symgen_step_info_t b;
        int s;
        int same = 1;
        mk.n_dls = 2;
        mk.dls = DLS_OK;
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, QUAT0), SYMGEN_OK);
        CHECK_ST(symgen_planner_init(&pk, &mk, &c0, THETA0, QUAT0), SYMGEN_OK);
        CHECK(pl.dls == -1 && pk.dls == 1);
        g_kernel_calls = 0;
        for (s = 0; s < 50; ++s) {
            memset(&a, 0, sizeof a); /* (padding bytes alike) */
            memset(&b, 0, sizeof b);
            CHECK_ST(symgen_planner_step(&pl, &a), SYMGEN_OK);
            CHECK_ST(symgen_planner_step(&pk, &b), SYMGEN_OK);
            same = same && (memcmp(&a, &b, sizeof a) == 0) && (memcmp(pl.theta, pk.theta, sizeof pl.theta) == 0);
        }
        CHECK(same && (g_kernel_calls >= 50));
        pk.dls = 0; /* the m = 3 entry for a 6-row mode */
        CHECK_ST(symgen_planner_step(&pk, &b), SYMGEN_ERR_RANGE);
        pk.dls = 2;
        CHECK_ST(symgen_planner_step(&pk, &b), SYMGEN_ERR_RANGE);
        pk.dls = -2;
        CHECK_ST(symgen_planner_step(&pk, &b), SYMGEN_ERR_RANGE);
    }
    /* quat0 within the tolerance is kept as given */
    {
        symgen_real q[4];
        memcpy(q, QUAT0, sizeof q);
        q[0] = SYMGEN_R(1.0) + SYMGEN_R(5e-7);
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, q), SYMGEN_OK);
        CHECK(pl.quat[0] == q[0]);
    }
    /* a failed re-init keeps a valid planner intact */
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c0, THETA0, QUAT0), SYMGEN_OK);
    {
        static symgen_planner_t snap;
        symgen_config_t c = c0;
        snap = pl;
        c.mode = 9;
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_MODE);
        CHECK(memcmp(&pl, &snap, sizeof pl) == 0);
    }
}
