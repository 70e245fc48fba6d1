/* The mode table at work: the test-only mode (one table row, -DSYMGEN_TEST_MODES),
 * checked against an independent solution of its 3 x n problem. */
#include "test_util.h"

#ifdef SYMGEN_TEST_MODES
/* ======================================================================== the test-only mode */

/* qdot = A^T (A A^T + lam^2 I)^-1 b for a 3 x n A, computed here independently of the
 * runtime: A A^T in double, the 3x3 solve by Cramer's rule. */
static void dls3_reference(int n, const double *A, const double *b, double lam, double *qdot)
{
    double M[3][3];
    double y[3];
    double det;
    int i;
    int j;
    int k;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            double s = 0.0;
            for (k = 0; k < n; ++k) {
                s += A[i + 3 * k] * A[j + 3 * k];
            }
            M[i][j] = s + ((i == j) ? lam * lam : 0.0);
        }
    }
    det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    for (i = 0; i < 3; ++i) {
        double C[3][3];
        int r;
        for (r = 0; r < 3; ++r) {
            for (j = 0; j < 3; ++j) {
                C[r][j] = (j == i) ? b[r] : M[r][j];
            }
        }
        y[i] = (C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) - C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0])
                + C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0])) / det;
    }
    for (k = 0; k < n; ++k) {
        qdot[k] = A[3 * k] * y[0] + A[1 + 3 * k] * y[1] + A[2 + 3 * k] * y[2];
    }
}

/* Mode 6 "position_free" (one table row, -DSYMGEN_TEST_MODES): the end-effector position
 * alone with a free base, m = 3. Checked step by step against the 3 x n DLS problem built
 * here from the model terms and the path, and A qdot against the achieved velocity. */
static void test_planner_test_mode(void)
{
    symgen_planner_t pl;
    symgen_step_info_t info;
    symgen_mode_info_t mi;
    symgen_terms_t T;
    symgen_config_t c;
    symgen_real v_d[3];
    symgen_real p_d[3];
    int32_t count = 0;
    int32_t i;
    int found = 0;
    int k;
    int gain;
    CHECK_ST(symgen_mode_count(&count), SYMGEN_OK);
    for (i = 0; i < count; ++i) {
        CHECK_ST(symgen_mode_info(i, &mi), SYMGEN_OK);
        if (mi.id == 6) {
            found = 1;
            CHECK(strcmp(mi.name, "position_free") == 0);
            CHECK(mi.ee_tasks == SYMGEN_TASK_EE_POSITION && mi.base == SYMGEN_BASE_FREE && mi.m == 3);
        }
    }
    CHECK(found);
    for (gain = 0; gain <= 1; ++gain) {
        c = base_config(6);
        c.lambda = SYMGEN_R(0.05);
        c.feedback_gain = (gain != 0) ? SYMGEN_R(2.0) : SYMGEN_R(0.0);
        CHECK_ST(symgen_planner_init(&pl, &toy_model, &c, THETA0, QUAT0), SYMGEN_OK);
        for (k = 0; k < 150; ++k) {
            double A[3 * 6];
            double b[3];
            double q[6];
            double aq[3];
            symgen_real theta[6];
            symgen_real theta_c[6];
            symgen_real quat[4];
            symgen_real t = (symgen_real)k * c.dt;
            int j;
            int r;
            CHECK_ST(symgen_planner_get_state(&pl, theta, quat, NULL), SYMGEN_OK);
            memcpy(theta_c, pl.theta_c, sizeof theta_c);
            if (k == 0) {
                for (j = 0; j < 6; ++j) {
                    CHECK(theta_c[j] == SYMGEN_R(0.0));
                }
            }
            CHECK_ST(symgen_model_eval(&toy_model, quat, theta, &T), SYMGEN_OK);
            CHECK_ST(symgen_planner_path(&pl, t, p_d, NULL, v_d, NULL, NULL), SYMGEN_OK);
            for (j = 0; j < 6; ++j) {
                for (r = 0; r < 3; ++r) {
                    A[r + 3 * j] = (double)T.Jg[r + 6 * j];
                }
            }
            for (r = 0; r < 3; ++r) {
                b[r] = (double)v_d[r] + (double)c.feedback_gain * ((double)p_d[r] - (double)T.p_e[r]);
            }
            dls3_reference(6, A, b, (double)c.lambda, q);
            CHECK_ST(symgen_planner_step(&pl, &info), SYMGEN_OK);
            for (r = 0; r < 3; ++r) {
                aq[r] = 0.0;
                for (j = 0; j < 6; ++j) {
                    aq[r] += A[r + 3 * j] * (double)info.qdot[j];
                }
                CHECK(SYMGEN_FABS(info.b[r] - (symgen_real)b[r]) <= TOL(1e-15, 1e-6));
                CHECK(SYMGEN_FABS(info.Aqdot[r] - (symgen_real)aq[r]) <= TOL(1e-14, 1e-6));
            }
            for (r = 3; r < SYMGEN_MAX_M; ++r) {
                CHECK(info.b[r] == SYMGEN_R(0.0) && info.Aqdot[r] == SYMGEN_R(0.0));
            }
            for (j = 0; j < 6; ++j) {
                CHECK(SYMGEN_FABS(info.qdot[j] - (symgen_real)q[j]) <= TOL(1e-13, 2e-5));
            }
            /* Euler, compensated: y = dt qdot - c_k, theta_(k+1) = theta_k + y and
             * c_(k+1) = (theta_(k+1) - theta_k) - y, the excess of that rounding */
            {
                symgen_real th1[6];
                CHECK_ST(symgen_planner_get_state(&pl, th1, NULL, NULL), SYMGEN_OK);
                for (j = 0; j < 6; ++j) {
                    /* (each operation rounded by a cast, as the runtime's assignments round
                     * it: a compiler may evaluate this expression wider, FLT_EVAL_METHOD) */
                    const symgen_real y = (symgen_real)((symgen_real)(c.dt * info.qdot[j]) - theta_c[j]);
                    CHECK(th1[j] == (symgen_real)(theta[j] + y));
                    CHECK(pl.theta_c[j] == (symgen_real)((symgen_real)(th1[j] - theta[j]) - y));
                    CHECK(SYMGEN_FABS(pl.theta_c[j]) <= SYMGEN_REAL_EPS * SYMGEN_FABS(th1[j]));
                }
            }
            CHECK(info.lambda == c.lambda && info.sigma > SYMGEN_R(0.0));
        }
        /* the position tracks (damping 0.05 lags behind a little), orientation is free */
        CHECK(run_all(&pl, &info, &count) == SYMGEN_ERR_DONE);
        CHECK_ST(symgen_planner_observe(&pl, &info), SYMGEN_OK);
        CHECK(near_n(3, info.p_e, c.p_target, (gain != 0) ? TOL(1e-4, 1e-3) : TOL(2e-3, 3e-3)));
    }
}
#endif

void test_modes(void)
{
#ifdef SYMGEN_TEST_MODES
    test_planner_test_mode();
#endif
}
