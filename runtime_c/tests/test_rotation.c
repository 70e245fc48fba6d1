/* The rotation helpers (symgen.h "rotation helpers"): statuses, outputs untouched on
 * failure, round trips, output domains, aliasing. Agreement with symgen/rotations.py at many
 * random inputs: tests/runtime/test_rotation_helpers.py. */
#include "test_util.h"

static int is_unit_quat(const symgen_real q[4])
{
    const symgen_real n = SYMGEN_SQRT(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return near(n, SYMGEN_R(1.0), TOL(1e-12, 1e-6)) && (q[0] >= SYMGEN_R(0.0));
}

static void test_round_trips(void)
{
    symgen_real e[3];
    symgen_real e2[3];
    symgen_real R[9];
    symgen_real R2[9];
    symgen_real q[4];
    symgen_real q2[4];
    int k;
    for (k = 0; k < 200; ++k) {
        /* angles spread over alpha, gamma in (-pi, pi), beta in (-pi/2, pi/2) */
        e[0] = SYMGEN_R(3.1) * SYMGEN_SIN((symgen_real)(k * 7 + 1));
        e[1] = SYMGEN_R(1.55) * SYMGEN_SIN((symgen_real)(k * 13 + 2));
        e[2] = SYMGEN_R(3.1) * SYMGEN_SIN((symgen_real)(k * 17 + 3));
        CHECK_ST(symgen_rot_euler_zyx_to_matrix(e, R), SYMGEN_OK);
        CHECK_ST(symgen_rotation_check(R), SYMGEN_OK);
        CHECK_ST(symgen_rot_matrix_to_euler_zyx(R, e2), SYMGEN_OK);
        CHECK(near_n(3, e, e2, TOL(1e-9, 2e-3)));
        CHECK_ST(symgen_rot_matrix_to_quat(R, q), SYMGEN_OK);
        CHECK(is_unit_quat(q));
        CHECK_ST(symgen_rot_quat_to_matrix(q, R2), SYMGEN_OK);
        CHECK(near_n(9, R, R2, TOL(1e-14, 2e-6)));
        CHECK_ST(symgen_rot_euler_zyx_to_quat(e, q2), SYMGEN_OK);
        CHECK(near_n(4, q, q2, TOL(0.0, 0.0)));
        CHECK_ST(symgen_rot_quat_to_euler_zyx(q, e2), SYMGEN_OK);
        CHECK(near_n(3, e, e2, TOL(1e-9, 2e-3)));
        CHECK(e2[0] >= -SYMGEN_PI && e2[0] <= SYMGEN_PI && e2[2] >= -SYMGEN_PI && e2[2] <= SYMGEN_PI);
        CHECK(e2[1] >= -SYMGEN_PI / SYMGEN_R(2.0) && e2[1] <= SYMGEN_PI / SYMGEN_R(2.0));
    }
}

static void test_known_values(void)
{
    const symgen_real h = SYMGEN_SQRT(SYMGEN_R(0.5));
    const symgen_real z_axis[3] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
    const symgen_real e_z90[3] = { SYMGEN_PI / SYMGEN_R(2.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real q_z90[4] = { h, SYMGEN_R(0.0), SYMGEN_R(0.0), h };
    /* 180 deg about x: trace -1, the k = 1 branch of Shepperd's method */
    const symgen_real R_x180[9] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(-1.0),
                                    SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(-1.0) };
    symgen_real R[9];
    symgen_real R2[9];
    symgen_real q[4];
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e_z90, R), SYMGEN_OK);
    CHECK_ST(symgen_rot_axis_angle_to_matrix(z_axis, SYMGEN_PI / SYMGEN_R(2.0), R2), SYMGEN_OK);
    CHECK(near_n(9, R, R2, TOL(1e-15, 1e-6)));
    CHECK(near(R[1], SYMGEN_R(1.0), TOL(1e-15, 1e-6)) && near(R[3], SYMGEN_R(-1.0), TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_rot_matrix_to_quat(R, q), SYMGEN_OK);
    CHECK(near_n(4, q, q_z90, TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_rot_matrix_to_quat(R_x180, q), SYMGEN_OK);
    CHECK(q[0] == SYMGEN_R(0.0) && q[1] == SYMGEN_R(1.0) && q[2] == SYMGEN_R(0.0) && q[3] == SYMGEN_R(0.0));
}

static void test_bad_inputs_leave_the_output(void)
{
    const symgen_real e_ok[3] = { SYMGEN_R(0.1), SYMGEN_R(0.2), SYMGEN_R(0.3) };
    const symgen_real axis_long[3] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.001) };
    const symgen_real q_long[4] = { SYMGEN_R(1.001), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real q_zero[4] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    symgen_real e_nan[3];
    symgen_real R_bad[9];
    symgen_real R_ok[9];
    symgen_real out[9];
    int i;
    memcpy(e_nan, e_ok, sizeof e_nan);
    e_nan[1] = nan_value();
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e_ok, R_ok), SYMGEN_OK);
    fill(9, out, SENTINEL);
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e_nan, out), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rot_euler_zyx_to_quat(e_nan, out), SYMGEN_ERR_NONFINITE);
    e_nan[1] = inf_value();
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e_nan, out), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rot_quat_to_matrix(q_long, out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_rot_quat_to_matrix(q_zero, out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_rot_quat_to_euler_zyx(q_long, out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_rot_axis_angle_to_matrix(axis_long, SYMGEN_R(1.0), out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_rot_axis_angle_to_matrix(e_ok, SYMGEN_R(1.0), out), SYMGEN_ERR_RANGE);  /* |axis| = 0.37 */
    CHECK_ST(symgen_rot_axis_angle_to_matrix(axis_long, nan_value(), out), SYMGEN_ERR_NONFINITE);
    /* not a rotation: scaled, a reflection, NaN */
    memcpy(R_bad, R_ok, sizeof R_bad);
    R_bad[0] += SYMGEN_R(1e-4);
    CHECK_ST(symgen_rot_matrix_to_quat(R_bad, out), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_rot_matrix_to_euler_zyx(R_bad, out), SYMGEN_ERR_RANGE);
    memcpy(R_bad, R_ok, sizeof R_bad);
    for (i = 6; i < 9; ++i) {
        R_bad[i] = -R_bad[i];
    }
    CHECK_ST(symgen_rot_matrix_to_quat(R_bad, out), SYMGEN_ERR_RANGE);
    R_bad[4] = nan_value();
    CHECK_ST(symgen_rot_matrix_to_euler_zyx(R_bad, out), SYMGEN_ERR_NONFINITE);
    /* null pointers */
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e_ok, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_matrix_to_euler_zyx(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_matrix_to_euler_zyx(R_ok, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_quat_to_matrix(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_quat_to_matrix(q_long, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_matrix_to_quat(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_matrix_to_quat(R_ok, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_euler_zyx_to_quat(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_euler_zyx_to_quat(e_ok, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_quat_to_euler_zyx(NULL, out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_quat_to_euler_zyx(q_long, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_axis_angle_to_matrix(NULL, SYMGEN_R(1.0), out), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_rot_axis_angle_to_matrix(axis_long, SYMGEN_R(1.0), NULL), SYMGEN_ERR_NULL);
    CHECK(all_eq(9, out, SENTINEL));
}

static void test_aliasing(void)
{
    /* the output may be the input's storage: every input is read before the output is written */
    symgen_real buf[9];
    symgen_real R[9];
    symgen_real q[4];
    symgen_real e[3];
    buf[0] = SYMGEN_R(0.4);
    buf[1] = SYMGEN_R(-0.7);
    buf[2] = SYMGEN_R(2.5);
    memcpy(e, buf, sizeof e);
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(e, R), SYMGEN_OK);
    CHECK_ST(symgen_rot_euler_zyx_to_matrix(buf, buf), SYMGEN_OK);
    CHECK(near_n(9, buf, R, TOL(0.0, 0.0)));
    CHECK_ST(symgen_rot_matrix_to_quat(R, q), SYMGEN_OK);
    CHECK_ST(symgen_rot_matrix_to_quat(buf, buf), SYMGEN_OK);
    CHECK(near_n(4, buf, q, TOL(0.0, 0.0)));
    CHECK_ST(symgen_rot_quat_to_matrix(buf, buf), SYMGEN_OK);
    CHECK(near_n(9, buf, R, TOL(1e-14, 2e-6)));
    CHECK_ST(symgen_rot_matrix_to_euler_zyx(buf, buf), SYMGEN_OK);
    CHECK(near_n(3, buf, e, TOL(1e-9, 2e-3)));
}

void test_rotation_helpers(void)
{
    test_round_trips();
    test_known_values();
    test_bad_inputs_leave_the_output();
    test_aliasing();
}
