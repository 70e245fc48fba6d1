/* Issue 12, the adversarial review: calls that returned SYMGEN_OK with a wrong output.
 * One test per class (each failed before its fix):
 *   inputs that alias the planner's own state, extreme finite path parameters (overflow in
 *   the path and the profile, refused at init), underflow and overflow in a norm, overflow
 *   in the axis-angle, and the bytes of a playback struct after init. */
#include "test_util.h"

/* Precision-dependent extremes: a target near the largest finite value, times so small
 * that the profile's acceleration 1 / ((t_f - t_s) t_s) overflows, entries whose squares
 * underflow (denormal) or overflow. */
#if SYMGEN_REAL_IS_FLOAT
#define HUGE_TARGET SYMGEN_R(3e38)
#define TINY_TF SYMGEN_R(1e-30)
#define DENORMAL_TS SYMGEN_R(1e-40)
#define TINY_ENTRY SYMGEN_R(3e-23)
#define BIG_ENTRY SYMGEN_R(1e30)
#else
#define HUGE_TARGET SYMGEN_R(1e308)
#define TINY_TF SYMGEN_R(1e-300)
#define DENORMAL_TS SYMGEN_R(1e-310)
#define TINY_ENTRY SYMGEN_R(3e-162)
#define BIG_ENTRY SYMGEN_R(1e200)
#endif

static symgen_real norm3(const symgen_real u[3])
{
    return SYMGEN_SQRT(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
}

/* ---- inputs that alias the planner's own state: init copies them first ---- */

static void test_alias_init(void)
{
    static symgen_planner_t pl;
    static symgen_planner_t ref;
    symgen_config_t c = base_config(1);
    symgen_config_t c2;
    symgen_real th[SYMGEN_MAX_N];
    symgen_real q[4];
    symgen_step_info_t info;
    int k;

    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    for (k = 0; k < 120; ++k) {
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    }
    /* re-init from the planner's own theta, quat and config */
    memcpy(th, pl.theta, sizeof th);
    memcpy(q, pl.quat, sizeof q);
    c2 = pl.config;
    CHECK_ST(symgen_planner_init(&ref, &toy_model, &c2, th, q), SYMGEN_OK);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &pl.config, pl.theta, pl.quat), SYMGEN_OK);
    CHECK(memcmp(&pl, &ref, sizeof pl) == 0);
    CHECK(pl.theta[0] == th[0] && pl.theta[0] != SYMGEN_R(0.0));

    /* with a mode switch, and theta0 in the scratch area (which init zeroes) */
    for (k = 0; k < 30; ++k) {
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    }
    memcpy(th, pl.scratch.theta, sizeof th);
    memcpy(q, pl.quat, sizeof q);
    c2 = pl.config;
    c2.mode = SYMGEN_MODE_POSITION;
    CHECK_ST(symgen_planner_init(&ref, &toy_model, &c2, th, q), SYMGEN_OK);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c2, pl.scratch.theta, pl.quat), SYMGEN_OK);
    CHECK(memcmp(&pl, &ref, sizeof pl) == 0);
    /* the next step starts where the state is, not 0.56 m off */
    CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
    CHECK(near_n(3, info.p_e, info.p_d, TOL(1e-12, 1e-5)));
}

/* ---- extreme finite path parameters ---- */

static void test_path_overflow(void)
{
    static symgen_planner_t pl;
    symgen_config_t c = base_config(1);
    symgen_real vd[3];
    symgen_real pd[3];
    symgen_real wd[3];
    symgen_status_t st;

    /* a target near the largest finite value with v = 1 / (t_f - t_s) = 4: v_d = v d
     * overflows on the cruise; init refuses it */
    c.t_f = SYMGEN_R(0.5);
    c.t_s = SYMGEN_R(0.25);
    c.p_target[0] = HUGE_TARGET;
    memset(&pl, 0, sizeof pl);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
    CHECK(pl.magic == 0u);
    c.p_target[0] = -HUGE_TARGET;
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
    /* the same times with an ordinary target are fine */
    c.p_target[0] = SYMGEN_R(1.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    fill(3, vd, SENTINEL);
    CHECK_ST(symgen_planner_path(&pl, SYMGEN_R(0.25), pd, NULL, vd, wd, NULL), SYMGEN_OK);
    CHECK(symgen_k_finite(3, vd) && symgen_k_finite(3, wd) && symgen_k_finite(3, pd));
    /* every output of the path is checked, whatever the set-up: a path direction (not a
     * field init would accept) whose velocity overflows gives NONFINITE, nothing written */
    pl.d[0] = SYMGEN_R(0.5) * SYMGEN_REAL_MAX;
    fill(3, vd, SENTINEL);
    st = symgen_planner_path(&pl, SYMGEN_R(0.25), NULL, NULL, vd, NULL, NULL);
    CHECK(st == SYMGEN_ERR_NONFINITE && all_eq(3, vd, SENTINEL));
}

static void test_profile_overflow(void)
{
    static symgen_planner_t pl;
    symgen_config_t c = base_config(1);
    /* t_f so small that a = 1 / ((t_f - t_s) t_s) overflows */
    c.t_f = TINY_TF;
    c.t_s = TINY_TF / SYMGEN_R(4.0);
    c.dt = TINY_TF / SYMGEN_R(100.0);
    CHECK_ST(symgen_profile_check(c.t_f, c.t_s), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
    /* a denormal t_s with an ordinary t_f */
    c = base_config(1);
    c.t_s = DENORMAL_TS;
    CHECK_ST(symgen_profile_check(c.t_f, c.t_s), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
    /* the smallest accepted times give a finite profile at every t */
    c = base_config(1);
    CHECK_ST(symgen_profile_check(c.t_f, c.t_s), SYMGEN_OK);
}

/* ---- norms: no underflow or overflow in the squares ---- */

static void test_norm_scaling(void)
{
    symgen_real q[4];
    symgen_real r[4];
    symgen_real v[3];
    int i;
    /* entries whose squares underflow: the normalised quaternion is unit */
    fill(4, q, TINY_ENTRY);
    q[2] = -TINY_ENTRY;
    CHECK(near(symgen_k_norm4(q), SYMGEN_R(2.0) * TINY_ENTRY, TOL(1e-15, 1e-6) * TINY_ENTRY));
    CHECK(symgen_k_quat_normalize(q, r) == 1);
    CHECK(near(symgen_k_norm4(r), SYMGEN_R(1.0), TOL(1e-15, 1e-6)));
    CHECK(near(r[0], SYMGEN_R(0.5), TOL(1e-15, 1e-6)) && near(r[2], SYMGEN_R(-0.5), TOL(1e-15, 1e-6)));
    /* entries whose squares overflow */
    fill(4, q, BIG_ENTRY);
    CHECK(symgen_k_quat_normalize(q, r) == 1);
    CHECK(near(symgen_k_norm4(r), SYMGEN_R(1.0), TOL(1e-15, 1e-6)));
    /* the general helper: one tiny entry among zeros, and the unit check */
    fill(3, v, SYMGEN_R(0.0));
    v[1] = TINY_ENTRY;
    CHECK(symgen_k_norm(3, v) == TINY_ENTRY);
    for (i = 0; i < 4; ++i) {
        q[i] = SYMGEN_R(0.5) * TINY_ENTRY;
    }
    CHECK(!symgen_k_unit_quat(q));
    /* ordinary entries: exactly sqrt of the sum of squares (the step's bits) */
    q[0] = SYMGEN_R(0.9);
    q[1] = SYMGEN_R(0.1);
    q[2] = SYMGEN_R(-0.3);
    q[3] = SYMGEN_R(0.2);
    CHECK(symgen_k_norm4(q) == SYMGEN_SQRT(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]));
}

/* ---- the axis-angle of a finite D whose |e| overflows ---- */

static void test_axis_angle_overflow(void)
{
    const symgen_real I3[9] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0),
                                SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
    symgen_real u0[3] = { SYMGEN_R(0.48), SYMGEN_R(-0.6), SYMGEN_R(0.64) };
    symgen_real R[9];
    symgen_real u[3];
    symgen_real phi = SENTINEL;
    int i;
    symgen_k_rot_axis_angle(u0, SYMGEN_R(1.2), R);
    for (i = 0; i < 9; ++i) {
        R[i] *= BIG_ENTRY;
    }
    CHECK_ST(symgen_axis_angle(I3, R, u, &phi), SYMGEN_OK);
    CHECK(near(norm3(u), SYMGEN_R(1.0), TOL(1e-12, 1e-6)));
    /* the axis of the skew part of D is that of the rotation; phi = atan2(|e|, c) is in
     * [0, pi] (D is not a rotation, so it is not 1.2) */
    CHECK(near_n(3, u, u0, TOL(1e-12, 1e-5)) && (phi >= SYMGEN_R(0.0)) && (phi <= SYMGEN_PI));
}

/* ---- every byte of a playback struct is defined after init ---- */

/* Leave `pattern` in the stack below the caller's frame (what a later call's locals see). */
static void dirty_stack(unsigned char pattern)
{
    volatile unsigned char junk[4096];
    size_t i;
    for (i = 0; i < sizeof junk; ++i) {
        junk[i] = pattern;
    }
}

/* A two-knot joint table of toy_model at rest at THETA0 over [0, t_last] (static arrays:
 * one table at a time). */
static symgen_joint_table_t two_knot_table(symgen_real t_first, symgen_real t_last)
{
    static symgen_real t[2];
    static symgen_real theta[12];
    static const symgen_real qdot[12] = { SYMGEN_R(0.0) };
    symgen_joint_table_t table;
    t[0] = t_first;
    t[1] = t_last;
    memcpy(theta, THETA0, 6 * sizeof theta[0]);
    memcpy(&theta[6], THETA0, 6 * sizeof theta[0]);
    table.n = 6;
    table.num_knots = 2;
    table.t = t;
    table.theta = theta;
    table.qdot = qdot;
    return table;
}

static symgen_status_t playback_init_after(unsigned char pattern, symgen_playback_t *pb)
{
    const symgen_joint_table_t table = two_knot_table(SYMGEN_R(0.0), SYMGEN_R(1.0));
    memset(pb, pattern, sizeof *pb);
    dirty_stack(pattern);
    return symgen_playback_init(pb, &toy_model, &table, QUAT0, SYMGEN_R(0.1), SYMGEN_INTEGRATOR_RK4);
}

static void test_playback_bytes(void)
{
    static symgen_playback_t a;
    static symgen_playback_t b;
    CHECK_ST(playback_init_after(0x00, &a), SYMGEN_OK);
    CHECK_ST(playback_init_after(0xFF, &b), SYMGEN_OK);
    CHECK(memcmp(&a, &b, sizeof a) == 0);
    CHECK(all_eq(SYMGEN_MAX_N - 6, &a.theta[6], SYMGEN_R(0.0)));
    CHECK(a.n_steps == 10 && a.theta[0] == THETA0[0]);
}

/* ---- a model whose start R_e is not a rotation: init refuses (the path starts there) ---- */

static int scaled_re_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    int i;
    const int rc = toy_model.eval_terms(quat, theta, out);
    for (i = 0; i < 9; ++i) {
        out->R_e[i] *= SYMGEN_R(2.0);
    }
    return rc;
}

static void test_model_re_not_a_rotation(void)
{
    static symgen_planner_t pl;
    static symgen_planner_t before;
    symgen_model_t bad = toy_model;
    symgen_config_t c = base_config(1);
    bad.eval_terms = scaled_re_terms;
    memset(&pl, 0x5A, sizeof pl);
    before = pl;
    CHECK_ST(symgen_planner_init(&pl, &bad, &c, THETA0, QUAT0), SYMGEN_ERR_MODEL);
    CHECK(memcmp(&pl, &before, sizeof pl) == 0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
}

/* ---- a model compiled with other sizes (SYMGEN_MAX_N, _M, _EE, precision) than the
 * runtime: its terms and kernels have another layout (an audit: a stack overflow inside the
 * model at init, or OK then SYMGEN_ERR_FACTOR). Refused by every function that takes a
 * model, before it calls the model, the state unchanged. ---- */

static int abi_calls;

static int counting_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    ++abi_calls;
    return toy_model.eval_terms(quat, theta, out);
}

static void test_model_of_other_sizes(void)
{
    static symgen_planner_t pl;
    static symgen_planner_t before;
    static symgen_playback_t pb;
    static symgen_playback_t pb_before;
    static symgen_terms_t terms;
    static symgen_terms_t terms_before;
    symgen_model_t other = toy_model;
    symgen_config_t c = base_config(1);
    const symgen_joint_table_t table = two_knot_table(SYMGEN_R(0.0), SYMGEN_R(1.0));
    const int32_t abis[4] = {0, SYMGEN_ABI + 1, SYMGEN_ABI - 100, SYMGEN_ABI + 10000};
    int i;
    other.eval_terms = counting_terms;
    abi_calls = 0;
    for (i = 0; i < 4; ++i) {
        other.abi = abis[i];
        memset(&pl, 0x5A, sizeof pl);
        before = pl;
        CHECK_ST(symgen_planner_init(&pl, &other, &c, THETA0, QUAT0), SYMGEN_ERR_MODEL);
        CHECK(memcmp(&pl, &before, sizeof pl) == 0);
        memset(&terms, 0x33, sizeof terms);
        terms_before = terms;
        CHECK_ST(symgen_model_eval(&other, QUAT0, THETA0, &terms), SYMGEN_ERR_MODEL);
        CHECK(memcmp(&terms, &terms_before, sizeof terms) == 0);
        CHECK_ST(symgen_joint_table_check(&table, &other), SYMGEN_ERR_MODEL);
        memset(&pb, 0x3C, sizeof pb);
        pb_before = pb;
        CHECK_ST(symgen_playback_init(&pb, &other, &table, QUAT0, SYMGEN_R(0.1), SYMGEN_INTEGRATOR_RK4),
                 SYMGEN_ERR_MODEL);
        CHECK(memcmp(&pb, &pb_before, sizeof pb) == 0);
    }
    CHECK(abi_calls == 0);
    other.abi = SYMGEN_ABI;
    CHECK_ST(symgen_planner_init(&pl, &other, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(abi_calls > 0);
    /* this file's sizes are the runtime's */
    CHECK_ST(symgen_build_matches(), SYMGEN_OK);
}

/* ---- the step-count bound applies to N = round(t_f / dt), and a float playback keeps to
 * SYMGEN_RUN_MAX_STEPS as the planner does ---- */

static symgen_status_t playback_span(symgen_real t_last, symgen_real dt, symgen_playback_t *pb)
{
    const symgen_joint_table_t table = two_knot_table(SYMGEN_R(0.0), t_last);
    return symgen_playback_init(pb, &toy_model, &table, QUAT0, dt, SYMGEN_INTEGRATOR_EULER);
}

/* ---- a table whose times start far from 0 (a mission clock): refused where t_0 + k dt
 * would repeat (float at 1e6 s with dt = 0.01: 840 of 1000 step times did), run with
 * distinct step times where the precision holds them ---- */

static void test_playback_far_from_zero(void)
{
    static symgen_playback_t pb;
    static symgen_playback_t before;
    const symgen_real dt = SYMGEN_R(0.25);
    const symgen_real edge = SYMGEN_R(SYMGEN_RUN_MAX_TIME_STEPS) * dt; /* a power of 2: exact */
    symgen_joint_table_t table;
    symgen_real t_prev;
    symgen_real t;
    int32_t k;
    int sign;
    for (sign = -1; sign <= 1; sign += 2) {
        /* beyond the bound by one dt (t_last for +, t_0 for -): refused, *pb untouched */
        table = (sign > 0) ? two_knot_table(edge - SYMGEN_R(8.0) * dt, edge + dt)
                           : two_knot_table(-edge - dt, -edge + SYMGEN_R(8.0) * dt);
        memset(&pb, 0x3C, sizeof pb);
        before = pb;
        CHECK_ST(symgen_playback_init(&pb, &toy_model, &table, QUAT0, dt, SYMGEN_INTEGRATOR_RK4), SYMGEN_ERR_RANGE);
        CHECK(memcmp(&pb, &before, sizeof pb) == 0);
        /* on the bound: accepted, and every step keeps a time of its own, k dt from t_0 */
        table = (sign > 0) ? two_knot_table(edge - SYMGEN_R(8.0) * dt, edge)
                           : two_knot_table(-edge, -edge + SYMGEN_R(8.0) * dt);
        CHECK_ST(symgen_playback_init(&pb, &toy_model, &table, QUAT0, dt, SYMGEN_INTEGRATOR_RK4), SYMGEN_OK);
        CHECK(pb.n_steps == 8);
        t_prev = pb.t;
        for (k = 1; k <= 8; ++k) {
            CHECK_ST(symgen_playback_step(&pb), SYMGEN_OK);
            CHECK_ST(symgen_playback_get_state(&pb, &t, NULL, NULL, NULL, NULL), SYMGEN_OK);
            CHECK(t > t_prev);
            CHECK(SYMGEN_FABS((t - table.t[0]) - (symgen_real)k * dt) <= dt / SYMGEN_R(2.0));
            t_prev = t;
        }
        CHECK_ST(symgen_playback_step(&pb), SYMGEN_ERR_DONE);
    }
    /* the audit's case: a mission clock at 1e6 s, dt = 0.01 s (1e8 dt: beyond 2^22, within 2^51) */
    table = two_knot_table(SYMGEN_R(1.0e6), SYMGEN_R(1.0e6) + SYMGEN_R(10.0));
#if SYMGEN_REAL_IS_FLOAT
    CHECK_ST(symgen_playback_init(&pb, &toy_model, &table, QUAT0, SYMGEN_R(0.01), SYMGEN_INTEGRATOR_EULER),
             SYMGEN_ERR_RANGE);
#else
    CHECK_ST(symgen_playback_init(&pb, &toy_model, &table, QUAT0, SYMGEN_R(0.01), SYMGEN_INTEGRATOR_EULER),
             SYMGEN_OK);
    CHECK(pb.n_steps == 1000);
#endif
}

/* ---- a model whose J_lm_w is finite but so large that w0 = J_lm_w qdot overflows once
 * theta_0 > 0.5 (a fuzzing audit: the playback stepped to it with SYMGEN_OK and an infinite
 * w0, and every later step failed); init there, or a step onto it: NONFINITE, *pb kept ---- */

static int big_wrate_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    const int rc = toy_model.eval_terms(quat, theta, out);
    if ((rc == 0) && (theta[0] > SYMGEN_R(0.5))) {
        out->Jlm_w[0] = SYMGEN_REAL_MAX;
    }
    return rc;
}

static void test_playback_base_rate_overflow(void)
{
    static symgen_playback_t pb;
    static symgen_playback_t before;
    static symgen_real t[2] = { SYMGEN_R(0.0), SYMGEN_R(1.0) };
    static symgen_real theta[12];
    static symgen_real qdot[12];
    symgen_model_t big = toy_model;
    symgen_joint_table_t table;
    int32_t k;
    int i;
    big.eval_terms = big_wrate_terms;
    /* joint 0 from 0.1 to 2.1 at 2 rad/s (|w0_0| = 2 J_lm_w[0] overflows past 0.5) */
    memcpy(theta, THETA0, 6 * sizeof theta[0]);
    memcpy(&theta[6], THETA0, 6 * sizeof theta[0]);
    theta[6] = theta[0] + SYMGEN_R(2.0);
    for (i = 0; i < 12; ++i) {
        qdot[i] = SYMGEN_R(0.0);
    }
    qdot[0] = SYMGEN_R(2.0);
    qdot[6] = SYMGEN_R(2.0);
    table.n = 6;
    table.num_knots = 2;
    table.t = t;
    table.theta = theta;
    table.qdot = qdot;
    CHECK_ST(symgen_playback_init(&pb, &big, &table, QUAT0, SYMGEN_R(0.05), SYMGEN_INTEGRATOR_EULER), SYMGEN_OK);
    for (k = 0; k < 20; ++k) {
        before = pb;
        if (symgen_playback_step(&pb) != SYMGEN_OK) {
            break;
        }
        CHECK(SYMGEN_IS_FINITE(pb.w0[0]));
    }
    CHECK(k > 0 && k < 20 && pb.theta[0] <= SYMGEN_R(0.5));
    CHECK_ST(symgen_playback_step(&pb), SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(&pb, &before, sizeof pb) == 0);
    /* a start state there: init refuses it, *pb untouched */
    theta[0] = SYMGEN_R(1.0);
    memset(&pb, 0x5A, sizeof pb);
    before = pb;
    CHECK_ST(symgen_playback_init(&pb, &big, &table, QUAT0, SYMGEN_R(0.05), SYMGEN_INTEGRATOR_EULER),
             SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(&pb, &before, sizeof pb) == 0);
}

static void test_step_count_bounds(void)
{
    static symgen_playback_t pb;
    static symgen_planner_t pl;
    symgen_config_t c = base_config(1);
    /* the longest run this precision supports is accepted, one step more is refused */
    CHECK_ST(playback_span(SYMGEN_R((double)SYMGEN_RUN_MAX_STEPS * 0.25), SYMGEN_R(0.25), &pb), SYMGEN_OK);
    CHECK(pb.n_steps == (int32_t)SYMGEN_RUN_MAX_STEPS);
    CHECK_ST(playback_span(SYMGEN_R((double)SYMGEN_RUN_MAX_STEPS * 0.25 + 0.25), SYMGEN_R(0.25), &pb),
             SYMGEN_ERR_RANGE);
#if !SYMGEN_REAL_IS_FLOAT
    /* N = 2e9 = SYMGEN_MAX_STEPS exactly: accepted as t_f / dt = 2e9 - 0.3 is (both round to it) */
    c.dt = SYMGEN_R(1.0);
    c.t_s = SYMGEN_R(1.0);
    c.t_f = SYMGEN_R(2000000000.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
    CHECK(pl.n_steps == 2000000000);
    c.t_f = SYMGEN_R(2000000001.0);
    CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_ERR_RANGE);
#else
    (void)pl;
    (void)c;
#endif
}

void test_adversarial(void)
{
    test_playback_base_rate_overflow();
    test_model_re_not_a_rotation();
    test_model_of_other_sizes();
    test_step_count_bounds();
    test_playback_far_from_zero();
    test_alias_init();
    test_path_overflow();
    test_profile_overflow();
    test_norm_scaling();
    test_axis_angle_overflow();
    test_playback_bytes();
}
