/* Several end effectors (SYMGEN_MAX_EE >= 2 builds: `make dualee`): the two-end-effector
 * modes of the task table on the toy models with k = 2 (toy_model.h), each step checked
 * against an independent solution of its m x n problem built here from the model terms
 * and the paths, the least-squares flag, tracking of both end effectors, the balance arm
 * keeping the base attitude, and init's checks of the per-end-effector targets. */
#include "test_util.h"

#if (SYMGEN_MAX_EE >= 2) && (SYMGEN_MAX_N >= 12) && (SYMGEN_MAX_M >= 15)

/* qdot = A^T (A A^T + lam^2 I)^-1 b for an m x n A (leading dimension m), in double:
 * Gaussian elimination with partial pivoting, independent of the runtime's Cholesky. */
static void dls_reference(int m, int n, const double *A, const double *b, double lam, double *qdot)
{
    double M[16][17];
    double y[16];
    int i;
    int j;
    int k;
    for (i = 0; i < m; ++i) {
        for (j = 0; j < m; ++j) {
            double s = 0.0;
            for (k = 0; k < n; ++k) {
                s += A[i + m * k] * A[j + m * k];
            }
            M[i][j] = s + ((i == j) ? lam * lam : 0.0);
        }
        M[i][m] = b[i];
    }
    for (k = 0; k < m; ++k) {
        int p = k;
        for (i = k + 1; i < m; ++i) {
            if (fabs(M[i][k]) > fabs(M[p][k])) {
                p = i;
            }
        }
        for (j = 0; j <= m; ++j) {
            double t = M[k][j];
            M[k][j] = M[p][j];
            M[p][j] = t;
        }
        for (i = k + 1; i < m; ++i) {
            double f = M[i][k] / M[k][k];
            for (j = k; j <= m; ++j) {
                M[i][j] -= f * M[k][j];
            }
        }
    }
    for (i = m - 1; i >= 0; --i) {
        double s = M[i][m];
        for (j = i + 1; j < m; ++j) {
            s -= M[i][j] * y[j];
        }
        y[i] = s / M[i][i];
    }
    for (k = 0; k < n; ++k) {
        double s = 0.0;
        for (i = 0; i < m; ++i) {
            s += A[i + m * k] * y[i];
        }
        qdot[k] = s;
    }
}

/* Both end effectors' targets: end effector 0 as base_config, end effector 1 moved by
 * [-0.08, 0.06, 0.05] from its start [0.9, -0.5, 0.5] and turned by Z-Y-X (-0.2, 0.15, 0.3). */
static symgen_config_t dual_config(int mode)
{
    symgen_config_t c = base_config(mode);
    symgen_real R[9];
    int i;
    c.p_target[3] = SYMGEN_R(0.82);
    c.p_target[4] = SYMGEN_R(-0.44);
    c.p_target[5] = SYMGEN_R(0.55);
    rot_zyx(SYMGEN_R(-0.2), SYMGEN_R(0.15), SYMGEN_R(0.3), R);
    for (i = 0; i < 9; ++i) {
        c.R_target[9 + i] = R[i];
    }
    return c;
}

static void dual_theta0(int n, symgen_real *theta)
{
    int i;
    for (i = 0; i < n; ++i) {
        theta[i] = (i < 12) ? THETA0[i % 6] : SYMGEN_R(0.0);
    }
}

/* The reference A (m x n) and b of a mode row from the model terms T and the paths at t
 * (K = 0): base rows H, 0 (held) first, then per end effector its position and orientation
 * rows of J_g (6k x n) with v_d, w_d. */
static int reference_task(const symgen_mode_info_t *mi, int n, const symgen_terms_t *T,
                          const symgen_real *v_d, const symgen_real *w_d, double *A, double *b)
{
    const int m = (int)mi->m;
    int row = 0;
    int e;
    int i;
    int j;
    if (mi->base != SYMGEN_BASE_FREE) {
        for (i = 0; i < 3; ++i) {
            for (j = 0; j < n; ++j) {
                A[i + m * j] = (double)T->H[i + 3 * j];
            }
            b[i] = 0.0;
        }
        row = 3;
    }
    for (e = 0; e < 2; ++e) {
        int part;
        for (part = 0; part < 2; ++part) {
            if ((mi->ee_tasks & SYMGEN_TASK_EE(e, part == 0 ? SYMGEN_TASK_EE_POSITION : SYMGEN_TASK_EE_ORIENTATION)) == 0) {
                continue;
            }
            for (i = 0; i < 3; ++i) {
                for (j = 0; j < n; ++j) {
                    A[row + i + m * j] = (double)T->Jg[6 * e + 3 * part + i + 12 * j];
                }
                b[row + i] = (double)((part == 0) ? v_d[3 * e + i] : w_d[3 * e + i]);
            }
            row += 3;
        }
    }
    return row;
}

static void run_mode_checked(const symgen_model_t *model, int mode_id, int steps)
{
    symgen_planner_t pl;
    symgen_step_info_t info;
    symgen_mode_info_t mi;
    symgen_terms_t T;
    symgen_config_t c = dual_config(mode_id);
    symgen_real theta0[SYMGEN_MAX_N];
    symgen_real v_d[6];
    symgen_real w_d[6];
    const int n = model->n;
    int32_t count = 0;
    int32_t i;
    int k;
    memset(&mi, 0, sizeof mi);
    CHECK_ST(symgen_mode_count(&count), SYMGEN_OK);
    for (i = 0; i < count; ++i) {
        symgen_mode_info_t row;
        CHECK_ST(symgen_mode_info(i, &row), SYMGEN_OK);
        if (row.id == mode_id) {
            mi = row;
        }
    }
    CHECK(mi.m > 0);
    c.lambda = SYMGEN_R(0.01);
    dual_theta0(n, theta0);
    CHECK_ST(symgen_planner_init(&pl, model, &c, theta0, QUAT0), SYMGEN_OK);
    CHECK(pl.n_ee == 2);
    for (k = 0; k < steps; ++k) {
        double A[15 * 16];
        double b[15];
        double q[16];
        symgen_real theta[SYMGEN_MAX_N];
        symgen_real quat[4];
        symgen_real t = (symgen_real)k * c.dt;
        int m;
        int j;
        int r;
        CHECK_ST(symgen_planner_get_state(&pl, theta, quat, NULL), SYMGEN_OK);
        CHECK_ST(symgen_model_eval(model, quat, theta, &T), SYMGEN_OK);
        CHECK_ST(symgen_planner_path(&pl, t, NULL, NULL, v_d, w_d, NULL), SYMGEN_OK);
        m = reference_task(&mi, n, &T, v_d, w_d, A, b);
        CHECK(m == (int)mi.m);
        dls_reference(m, n, A, b, (double)c.lambda, q);
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
        CHECK(info.least_squares == ((m > n) ? 1 : 0));
        for (r = 0; r < m; ++r) {
            double aq = 0.0;
            for (j = 0; j < n; ++j) {
                aq += A[r + m * j] * (double)info.qdot[j];
            }
            CHECK(SYMGEN_FABS(info.b[r] - (symgen_real)b[r]) <= TOL(1e-15, 1e-6));
            CHECK(SYMGEN_FABS(info.Aqdot[r] - (symgen_real)aq) <= TOL(1e-13, 1e-5));
        }
        for (r = m; r < SYMGEN_MAX_M; ++r) {
            CHECK(info.b[r] == SYMGEN_R(0.0) && info.Aqdot[r] == SYMGEN_R(0.0));
        }
        for (j = 0; j < n; ++j) {
            CHECK(SYMGEN_FABS(info.qdot[j] - (symgen_real)q[j]) <= TOL(1e-11, 1e-3));
        }
        /* the poses of both end effectors are the model's */
        CHECK(near_n(6, info.p_e, T.p_e, SYMGEN_R(0.0)) && near_n(18, info.R_e, T.R_e, SYMGEN_R(0.0)));
    }
}

/* A whole run: both end effectors reach their targets (or end effector 0 with the balance
 * arm, which keeps the base attitude). */
static void run_mode_tracking(const symgen_model_t *model, int mode_id, int track_second, int base_held)
{
    symgen_planner_t pl;
    symgen_step_info_t info;
    symgen_config_t c = dual_config(mode_id);
    symgen_real theta0[SYMGEN_MAX_N];
    symgen_real quat[4];
    symgen_status_t st;
    int e;
    c.lambda = SYMGEN_R(0.001);
    dual_theta0(model->n, theta0);
    CHECK_ST(symgen_planner_init(&pl, model, &c, theta0, QUAT0), SYMGEN_OK);
    while ((st = symgen_planner_step(&pl, &info)) == SYMGEN_OK) {
    }
    if (st != SYMGEN_ERR_DONE) {
        printf("stopped %s at k = %d: %s\n", model->name, (int)pl.k, symgen_status_name(st));
    }
    CHECK_ST(st, SYMGEN_ERR_DONE);
    CHECK_ST(symgen_planner_observe(&pl, &info), SYMGEN_OK);
    for (e = 0; e < (track_second ? 2 : 1); ++e) {
        CHECK(near_n(3, &info.p_e[3 * e], &c.p_target[3 * e], TOL(2e-3, 3e-3)));
        CHECK(near_n(9, &info.R_e[9 * e], &c.R_target[9 * e], TOL(2e-3, 3e-3)));
        CHECK(near_n(3, &info.p_d[3 * e], &c.p_target[3 * e], TOL(1e-12, 1e-5)));
        CHECK(near_n(9, &info.R_d[9 * e], &c.R_target[9 * e], TOL(1e-12, 1e-5)));
    }
    CHECK_ST(symgen_planner_get_state(&pl, NULL, quat, NULL), SYMGEN_OK);
    if (base_held) {
        CHECK(near_n(4, quat, QUAT0, TOL(1e-6, 1e-4)));
    } else {
        CHECK(!near_n(4, quat, QUAT0, SYMGEN_R(1e-4))); /* the base turned (reaction) */
    }
}

static void test_init_targets(void)
{
    symgen_planner_t pl;
    symgen_planner_t before;
    symgen_config_t c = dual_config(SYMGEN_MODE_DUAL_POSE);
    symgen_real theta0[SYMGEN_MAX_N];
    dual_theta0(12, theta0);
    memset(&pl, 0x5a, sizeof pl);
    before = pl;
    c.p_target[4] = nan_value();
    CHECK_ST(symgen_planner_init(&pl, &toy_dual_model, &c, theta0, QUAT0), SYMGEN_ERR_NONFINITE);
    c = dual_config(SYMGEN_MODE_DUAL_POSE);
    c.R_target[9] = SYMGEN_R(2.0); /* end effector 1's R_target not a rotation */
    CHECK_ST(symgen_planner_init(&pl, &toy_dual_model, &c, theta0, QUAT0), SYMGEN_ERR_RANGE);
    CHECK(memcmp(&pl, &before, sizeof pl) == 0);
    /* the one-end-effector modes run on the first end effector of a k = 2 model */
    c = dual_config(SYMGEN_MODE_POSE);
    CHECK_ST(symgen_planner_init(&pl, &toy_dual_model, &c, theta0, QUAT0), SYMGEN_OK);
    /* an exact solve of more rows than joints is refused at init (sigma = 0 at every state:
     * every step would be SYMGEN_ERR_SINGULAR), the planner unchanged */
    memset(&pl, 0x5a, sizeof pl);
    before = pl;
    c = dual_config(SYMGEN_MODE_DUAL_POSE_HELD);
    c.damping = SYMGEN_DAMPING_NONE;
    CHECK_ST(symgen_planner_init(&pl, &toy_dual_model, &c, theta0, QUAT0), SYMGEN_ERR_MODE);
    CHECK(memcmp(&pl, &before, sizeof pl) == 0);
    /* the same mode damped runs, sigma 0 and the flag set on every step */
    c.damping = SYMGEN_DAMPING_CONSTANT;
    CHECK_ST(symgen_planner_init(&pl, &toy_dual_model, &c, theta0, QUAT0), SYMGEN_OK);
    {
        symgen_step_info_t info;
        CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
        CHECK(info.least_squares == 1 && info.singular_region == 1 && info.sigma == SYMGEN_R(0.0));
    }
}

void test_multi_ee(void)
{
    run_mode_checked(&toy_dual_model, SYMGEN_MODE_POSE_BALANCE, 60);
    run_mode_checked(&toy_dual_model, SYMGEN_MODE_DUAL_POSE, 60);
    run_mode_checked(&toy_dual_model, SYMGEN_MODE_DUAL_POSE_HELD, 60); /* m = 15 > n = 12 */
    run_mode_checked(&toy_dual_model, SYMGEN_MODE_POSE, 30);
#if SYMGEN_MAX_N >= 16
    run_mode_checked(&toy_dual16_model, SYMGEN_MODE_DUAL_POSE_HELD, 60); /* m = 15 < n = 16 */
    run_mode_checked(&toy_dual16_model, SYMGEN_MODE_POSE_BALANCE, 30);
    run_mode_tracking(&toy_dual16_model, SYMGEN_MODE_DUAL_POSE_HELD, 1, 1);
#endif
    run_mode_tracking(&toy_dual_model, SYMGEN_MODE_DUAL_POSE, 1, 0);
    run_mode_tracking(&toy_dual_model, SYMGEN_MODE_POSE_BALANCE, 0, 1);
    test_init_targets();
}

#else

void test_multi_ee(void)
{
}

#endif
