/* Rotation helpers (symgen.h "rotation helpers"): rotation matrix, unit quaternion, Z-Y-X
 * Euler angles and axis-angle, the conventions of symgen/rotations.py. Each function
 * checks its inputs, computes into locals, checks the result's domain and only then
 * writes the output. */
#include "internal.h"

#include <stddef.h>

/* OK when R (computed here) is finite and a rotation: the promise of every matrix output. */
static symgen_status_t finish_matrix(const symgen_real T[9], symgen_real R[9])
{
    if (!symgen_k_finite(9, T) || (symgen_rotation_check(T) != SYMGEN_OK)) {
        return SYMGEN_ERR_RANGE;
    }
    symgen_k_copy(9, T, R);
    return SYMGEN_OK;
}

/* Z-Y-X angles of a checked rotation T (column-major). */
static void euler_of(const symgen_real T[9], symgen_real e[3])
{
    e[1] = SYMGEN_ATAN2(-T[2], SYMGEN_HYPOT(T[0], T[1]));
    e[0] = SYMGEN_ATAN2(T[1], T[0]);
    e[2] = SYMGEN_ATAN2(T[5], T[8]);
}

/* Shepperd's method on a checked rotation T; q unit with w >= 0 (0 when the norm fails). */
static int quat_of(const symgen_real T[9], symgen_real q[4])
{
    /* R_ij = T[i + 3 j] */
    const symgen_real r00 = T[0];
    const symgen_real r11 = T[4];
    const symgen_real r22 = T[8];
    const symgen_real tr = r00 + r11 + r22;
    symgen_real c[4];
    symgen_real best;
    symgen_real s;
    symgen_real v[4];
    int i;
    int k = 0;
    c[0] = tr;
    c[1] = r00;
    c[2] = r11;
    c[3] = r22;
    best = c[0];
    for (i = 1; i < 4; ++i) {
        if (c[i] > best) { /* the first largest, as numpy's argmax */
            best = c[i];
            k = i;
        }
    }
    if (k == 0) {
        s = SYMGEN_R(2.0) * SYMGEN_SQRT(SYMGEN_R(1.0) + tr);
        v[0] = SYMGEN_R(0.25) * s;
        v[1] = (T[5] - T[7]) / s;
        v[2] = (T[6] - T[2]) / s;
        v[3] = (T[1] - T[3]) / s;
    } else if (k == 1) {
        s = SYMGEN_R(2.0) * SYMGEN_SQRT(SYMGEN_R(1.0) + r00 - r11 - r22);
        v[0] = (T[5] - T[7]) / s;
        v[1] = SYMGEN_R(0.25) * s;
        v[2] = (T[3] + T[1]) / s;
        v[3] = (T[6] + T[2]) / s;
    } else if (k == 2) {
        s = SYMGEN_R(2.0) * SYMGEN_SQRT(SYMGEN_R(1.0) + r11 - r00 - r22);
        v[0] = (T[6] - T[2]) / s;
        v[1] = (T[3] + T[1]) / s;
        v[2] = SYMGEN_R(0.25) * s;
        v[3] = (T[7] + T[5]) / s;
    } else {
        s = SYMGEN_R(2.0) * SYMGEN_SQRT(SYMGEN_R(1.0) + r22 - r00 - r11);
        v[0] = (T[1] - T[3]) / s;
        v[1] = (T[6] + T[2]) / s;
        v[2] = (T[7] + T[5]) / s;
        v[3] = SYMGEN_R(0.25) * s;
    }
    if (!symgen_k_quat_normalize(v, q)) {
        return 0;
    }
    if (q[0] < SYMGEN_R(0.0)) {
        for (i = 0; i < 4; ++i) {
            q[i] = -q[i];
        }
    }
    return SYMGEN_FABS(symgen_k_norm(4, q) - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL;
}

static symgen_status_t euler_to_matrix(const symgen_real euler[3], symgen_real T[9])
{
    symgen_real ca;
    symgen_real sa;
    symgen_real cb;
    symgen_real sb;
    symgen_real cg;
    symgen_real sg;
    if (!symgen_k_finite(3, euler)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_sincos(euler[0], &sa, &ca);
    symgen_k_sincos(euler[1], &sb, &cb);
    symgen_k_sincos(euler[2], &sg, &cg);
    /* Rz(alpha) Ry(beta) Rx(gamma), column-major */
    T[0] = ca * cb;
    T[1] = sa * cb;
    T[2] = -sb;
    T[3] = ca * sb * sg - sa * cg;
    T[4] = sa * sb * sg + ca * cg;
    T[5] = cb * sg;
    T[6] = ca * sb * cg + sa * sg;
    T[7] = sa * sb * cg - ca * sg;
    T[8] = cb * cg;
    return SYMGEN_OK;
}

symgen_status_t symgen_rot_euler_zyx_to_matrix(const symgen_real euler[3], symgen_real R[9])
{
    symgen_real T[9];
    symgen_status_t st;
    if ((euler == NULL) || (R == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = euler_to_matrix(euler, T);
    return (st != SYMGEN_OK) ? st : finish_matrix(T, R);
}

symgen_status_t symgen_rot_matrix_to_euler_zyx(const symgen_real R[9], symgen_real euler[3])
{
    symgen_real e[3];
    symgen_status_t st;
    if ((R == NULL) || (euler == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = symgen_rotation_check(R);
    if (st != SYMGEN_OK) {
        return st;
    }
    euler_of(R, e);
    if (!symgen_k_finite(3, e)) {
        return SYMGEN_ERR_RANGE;
    }
    symgen_k_copy(3, e, euler);
    return SYMGEN_OK;
}

symgen_status_t symgen_rot_quat_to_matrix(const symgen_real q[4], symgen_real R[9])
{
    symgen_real T[9];
    symgen_status_t st;
    if ((q == NULL) || (R == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = symgen_quat_to_matrix(q, T); /* the runtime's one quaternion -> matrix (symgen_quat.c) */
    return (st != SYMGEN_OK) ? st : finish_matrix(T, R);
}

symgen_status_t symgen_rot_matrix_to_quat(const symgen_real R[9], symgen_real q[4])
{
    symgen_real v[4];
    symgen_status_t st;
    if ((R == NULL) || (q == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = symgen_rotation_check(R);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!quat_of(R, v)) {
        return SYMGEN_ERR_RANGE;
    }
    symgen_k_copy(4, v, q);
    return SYMGEN_OK;
}

symgen_status_t symgen_rot_euler_zyx_to_quat(const symgen_real euler[3], symgen_real q[4])
{
    symgen_real T[9];
    symgen_real v[4];
    symgen_status_t st;
    if ((euler == NULL) || (q == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = euler_to_matrix(euler, T);
    if (st != SYMGEN_OK) {
        return st;
    }
    if ((symgen_rotation_check(T) != SYMGEN_OK) || !quat_of(T, v)) {
        return SYMGEN_ERR_RANGE;
    }
    symgen_k_copy(4, v, q);
    return SYMGEN_OK;
}

symgen_status_t symgen_rot_quat_to_euler_zyx(const symgen_real q[4], symgen_real euler[3])
{
    symgen_real T[9];
    symgen_real e[3];
    symgen_status_t st;
    if ((q == NULL) || (euler == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = symgen_quat_to_matrix(q, T);
    if (st != SYMGEN_OK) {
        return st;
    }
    euler_of(T, e);
    if (!symgen_k_finite(3, e)) {
        return SYMGEN_ERR_RANGE;
    }
    symgen_k_copy(3, e, euler);
    return SYMGEN_OK;
}

symgen_status_t symgen_rot_axis_angle_to_matrix(const symgen_real axis[3], symgen_real angle, symgen_real R[9])
{
    symgen_real u[3];
    symgen_real T[9];
    symgen_real nu;
    int i;
    if ((axis == NULL) || (R == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(3, axis) || !SYMGEN_IS_FINITE(angle)) {
        return SYMGEN_ERR_NONFINITE;
    }
    nu = symgen_k_norm(3, axis);
    if (!(SYMGEN_FABS(nu - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL)) {
        return SYMGEN_ERR_RANGE;
    }
    for (i = 0; i < 3; ++i) {
        u[i] = axis[i] / nu;
    }
    symgen_k_rot_axis_angle(u, angle, T);
    return finish_matrix(T, R);
}
