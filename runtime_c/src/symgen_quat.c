/* Quaternions and rotations (internal.h, docs/planner.md "Conventions"). */
#include "internal.h"

#include <stddef.h>


void symgen_k_quat_mul(const symgen_real p[4], const symgen_real q[4], symgen_real r[4])
{
    r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
    r[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
    r[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
    r[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

int symgen_k_quat_normalize(const symgen_real q[4], symgen_real out[4])
{
    /* Near-unit q (an integrator's unit attitude times a unit increment: |q|^2 - 1 is a few
     * ulps): 1 / |q| = (1 + e)^-1/2 = 1 - e/2 + 3 e^2 / 8 - ..., e = |q|^2 - 1 (exact: the
     * sum is within a factor 2 of 1), so r = 1 - e/2 is 1 / |q| to within 3 e^2 / 8 and
     * out = q r has one rounding, where q / |q| has two (the square root, the division):
     * no square root and no division on the attitude's dependency chain. Otherwise the
     * overflow-safe norm and q / |q|. */
    const symgen_real s = ((q[0] * q[0] + q[1] * q[1]) + q[2] * q[2]) + q[3] * q[3];
    const symgen_real e = s - SYMGEN_R(1.0);
    symgen_real nq;
    int i;
    if (SYMGEN_FABS(e) <= SYMGEN_NEAR_UNIT) {
        const symgen_real r = SYMGEN_R(1.0) - SYMGEN_R(0.5) * e;
        for (i = 0; i < 4; ++i) {
            out[i] = q[i] * r;
        }
        return 1;
    }
    nq = symgen_k_norm4(q);
    if (!SYMGEN_IS_FINITE(nq) || !(nq > SYMGEN_R(0.0))) {
        return 0;
    }
    for (i = 0; i < 4; ++i) {
        out[i] = q[i] / nq;
    }
    return 1;
}

void symgen_k_quat_expm1(const symgen_real v[3], symgen_real dq[4])
{
    const symgen_real z = SYMGEN_R(0.25) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (z <= SYMGEN_R(SYMGEN_EXP_SERIES_MAX)) {
        /* cos h - 1 = sum_(k>=1) (-z)^k / (2k)!, sin(h) / h = sum (-z)^k / (2k+1)!, k up to
         * 4 (Horner; cos h - 1 without the cancellation of forming cos h first) */
        const symgen_real cm1 = z * (SYMGEN_R(-0.5) + z * (SYMGEN_R(1.0) / SYMGEN_R(24.0)
            + z * (SYMGEN_R(-1.0) / SYMGEN_R(720.0) + z * (SYMGEN_R(1.0) / SYMGEN_R(40320.0)))));
        const symgen_real s = SYMGEN_R(0.5) * (SYMGEN_R(1.0) + z * (SYMGEN_R(-1.0) / SYMGEN_R(6.0)
            + z * (SYMGEN_R(1.0) / SYMGEN_R(120.0) + z * (SYMGEN_R(-1.0) / SYMGEN_R(5040.0)
            + z * (SYMGEN_R(1.0) / SYMGEN_R(362880.0))))));
        dq[0] = cm1;
        dq[1] = s * v[0];
        dq[2] = s * v[1];
        dq[3] = s * v[2];
    } else {
        const symgen_real nv = SYMGEN_SQRT(SYMGEN_R(4.0) * z);
        const symgen_real h = nv / SYMGEN_R(2.0);
        symgen_real s;
        symgen_real c;
        symgen_k_sincos(h, &s, &c);
        dq[0] = c - SYMGEN_R(1.0); /* exact for c >= 1/2 (Sterbenz): every h below 1.04 */
        dq[1] = s * (v[0] / nv);
        dq[2] = s * (v[1] / nv);
        dq[3] = s * (v[2] / nv);
    }
}

void symgen_k_quat_derivative(const symgen_real w[3], const symgen_real q[4], symgen_real dq[4])
{
    symgen_real p[4];
    int i;
    p[0] = SYMGEN_R(0.0);
    p[1] = w[0];
    p[2] = w[1];
    p[3] = w[2];
    symgen_k_quat_mul(p, q, dq);
    for (i = 0; i < 4; ++i) {
        dq[i] = SYMGEN_R(0.5) * dq[i];
    }
}

symgen_status_t symgen_quat_to_matrix(const symgen_real q[4], symgen_real R[9])
{
    symgen_real nq;
    symgen_real w;
    symgen_real x;
    symgen_real y;
    symgen_real z;
    symgen_real T[9];
    if ((q == NULL) || (R == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(4, q)) {
        return SYMGEN_ERR_NONFINITE;
    }
    nq = symgen_k_norm4(q);
    if (!(SYMGEN_FABS(nq - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL)) {
        return SYMGEN_ERR_RANGE;
    }
    w = q[0] / nq;
    x = q[1] / nq;
    y = q[2] / nq;
    z = q[3] / nq;
    /* column-major: T[i + 3 j] = R_ij */
    T[0] = SYMGEN_R(1.0) - SYMGEN_R(2.0) * (y * y + z * z);
    T[1] = SYMGEN_R(2.0) * (x * y + w * z);
    T[2] = SYMGEN_R(2.0) * (x * z - w * y);
    T[3] = SYMGEN_R(2.0) * (x * y - w * z);
    T[4] = SYMGEN_R(1.0) - SYMGEN_R(2.0) * (x * x + z * z);
    T[5] = SYMGEN_R(2.0) * (y * z + w * x);
    T[6] = SYMGEN_R(2.0) * (x * z + w * y);
    T[7] = SYMGEN_R(2.0) * (y * z - w * x);
    T[8] = SYMGEN_R(1.0) - SYMGEN_R(2.0) * (x * x + y * y);
    symgen_k_copy(9, T, R);
    return SYMGEN_OK;
}

/* K = skew(u), column-major: K x = u x x */
static void skew(const symgen_real u[3], symgen_real K[9])
{
    const symgen_real z = SYMGEN_R(0.0);
    K[0] = z;
    /* (ctuArrayIndex: the cppcheck 2.10 false positive explained in runtime_c/gen_kernels.py) */
    /* cppcheck-suppress [ctuArrayIndex, unmatchedSuppression] */
    K[1] = u[2];
    K[2] = -u[1];
    K[3] = -u[2];
    K[4] = z;
    K[5] = u[0];
    K[6] = u[1];
    K[7] = -u[0];
    K[8] = z;
}

void symgen_k_rot_axis_angle(const symgen_real u[3], symgen_real angle, symgen_real R[9])
{
    /* the rotation path from R0 = I: R_ij = [i == j] + s K_ij + (1 - c) (K K)_ij */
    static const symgen_real I3[9] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0),
                                       SYMGEN_R(0.0), SYMGEN_R(1.0), SYMGEN_R(0.0),
                                       SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
    symgen_real K[9];
    symgen_real KK[9];
    symgen_k_rot_path_terms(u, I3, K, KK);
    symgen_k_rot_path(I3, K, KK, angle, R);
}

void symgen_k_rot_path_terms(const symgen_real u[3], const symgen_real R0[9], symgen_real P[9],
                             symgen_real Q[9])
{
    symgen_real K[9];
    skew(u, K);
    symgen_k_mat3_mul(K, R0, P);
    symgen_k_mat3_mul(K, P, Q);
}

void symgen_k_rot_path(const symgen_real R0[9], const symgen_real P[9], const symgen_real Q[9],
                       symgen_real angle, symgen_real R[9])
{
    symgen_real s;
    symgen_real c;
    symgen_real c1;
    int i;
    symgen_k_sincos(angle, &s, &c);
    c1 = SYMGEN_R(1.0) - c;
    for (i = 0; i < 9; ++i) {
        R[i] = R0[i] + s * P[i] + c1 * Q[i];
    }
}

/* C = A B^T with every product finite (the one 3x3 product of checked inputs: D of
 * symgen_axis_angle). SYMGEN_ERR_NONFINITE for NaN/Inf inputs or an overflowing product;
 * C is written only on SYMGEN_OK. */
static symgen_status_t mat3_mul_bt(const symgen_real A[9], const symgen_real B[9], symgen_real C[9])
{
    symgen_real T[9];
    int i;
    int j;
    int k;
    if (!symgen_k_finite(9, A) || !symgen_k_finite(9, B)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            for (k = 0; k < 3; ++k) {
                s += A[i + 3 * k] * B[j + 3 * k];
            }
            T[i + 3 * j] = s;
        }
    }
    if (!symgen_k_finite(9, T)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_copy(9, T, C);
    return SYMGEN_OK;
}

symgen_status_t symgen_axis_angle(const symgen_real R0[9], const symgen_real Rf[9],
                                  symgen_real u[3], symgen_real *phi)
{
    symgen_real D[9];
    symgen_real e[3];
    symgen_real ue[3];
    symgen_real ne;
    symgen_real c;
    symgen_real ang;
    symgen_status_t st;
    if ((R0 == NULL) || (Rf == NULL) || (u == NULL) || (phi == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    /* D = Rf R0^T (SYMGEN_ERR_NONFINITE for non-finite inputs or product) */
    st = mat3_mul_bt(Rf, R0, D);
    if (st != SYMGEN_OK) {
        return st;
    }
    /* e = vee((D - D^T) / 2): [D21 - D12, D02 - D20, D10 - D01] / 2 */
    e[0] = SYMGEN_R(0.5) * (D[2 + 3 * 1] - D[1 + 3 * 2]);
    e[1] = SYMGEN_R(0.5) * (D[0 + 3 * 2] - D[2 + 3 * 0]);
    e[2] = SYMGEN_R(0.5) * (D[1 + 3 * 0] - D[0 + 3 * 1]);
    c = SYMGEN_R(0.5) * ((D[0] + D[4] + D[8]) - SYMGEN_R(1.0));
    if (!symgen_k_finite(3, e) || !SYMGEN_IS_FINITE(c)) {
        return SYMGEN_ERR_NONFINITE; /* differences of finite entries of D overflowed */
    }
    ne = symgen_k_norm(3, e); /* scaled: no zero axis when the squares overflow */
    if (!(c < SYMGEN_R(0.0))) {
        ang = SYMGEN_ATAN2(ne, c);
        /* up to 90 degrees: u = e / |e|; its error (the rounding of D over sin phi) moves the
         * rotation by 2 sin(phi/2) / sin(phi) = 1 / cos(phi/2) <= sqrt(2) times that
         * rounding; no rotation: u = x */
        if (ne > SYMGEN_R(0.0)) {
            ue[0] = e[0] / ne;
            ue[1] = e[1] / ne;
            ue[2] = e[2] / ne;
        } else {
            ue[0] = SYMGEN_R(1.0);
            ue[1] = SYMGEN_R(0.0);
            ue[2] = SYMGEN_R(0.0);
        }
    } else {
        /* beyond 90 degrees e / |e| loses the axis as sin phi -> 0; the symmetric part does
         * not: (D + D^T) / 2 - c I = (1 - c) u u^T with 1 - c >= 1. u is its column of the
         * largest diagonal entry, normalised, with the sign that makes u . e = sin phi
         * positive: the short way. Within SYMGEN_HALF_TURN_EPS of a half turn the sign of
         * e is rounding noise, which differs between the builds; there u takes a sign no
         * rounding changes, so float and double keep the same u, with phi = pi - atan2(u . e,
         * -c) in [pi - eps, pi + eps] (at most eps past a half turn: the same rotation) */
        symgen_real m[3];
        symgen_real dm;
        symgen_real nu;
        symgen_real se;
        int flip;
        int jm = 0;
        int i;
        int j;
        for (j = 1; j < 3; ++j) {
            if (D[j + 3 * j] > D[jm + 3 * jm]) {
                jm = j;
            }
        }
        for (i = 0; i < 3; ++i) {
            m[i] = SYMGEN_R(0.5) * (D[i + 3 * jm] + D[jm + 3 * i]);
        }
        dm = m[jm] - c;
        m[jm] = dm;
        if (!(dm > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_RANGE; /* not a rotation */
        }
        nu = symgen_k_norm(3, m);
        for (i = 0; i < 3; ++i) {
            ue[i] = m[i] / nu;
        }
        se = (ue[0] * e[0] + ue[1] * e[1]) + ue[2] * e[2];
        if (!(SYMGEN_FABS(se) <= SYMGEN_R(SYMGEN_HALF_TURN_EPS))) {
            flip = se < SYMGEN_R(0.0);
        } else {
            /* the band: a sign no rounding changes, the first component above 1/4 positive
             * (one is: |u| = 1), not the column's (ties of the diagonal pick another one) */
            int k = 0;
            while ((k < 2) && !(SYMGEN_FABS(ue[k]) > SYMGEN_R(0.25))) {
                ++k;
            }
            flip = ue[k] < SYMGEN_R(0.0);
        }
        if (flip) {
            for (i = 0; i < 3; ++i) {
                ue[i] = -ue[i];
            }
            se = -se;
        }
        ang = SYMGEN_PI - SYMGEN_ATAN2(se, -c);
    }
    if (!symgen_k_finite(3, ue) || !SYMGEN_IS_FINITE(ang)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!(SYMGEN_FABS(symgen_k_norm(3, ue) - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL)) {
        return SYMGEN_ERR_RANGE; /* OK means a unit axis */
    }
    symgen_k_copy(3, ue, u);
    *phi = ang;
    return SYMGEN_OK;
}

symgen_status_t symgen_rotation_check(const symgen_real R[9])
{
    return symgen_k_rotation_within(R, SYMGEN_UNIT_TOL);
}

symgen_status_t symgen_k_rotation_within(const symgen_real R[9], symgen_real tol)
{
    symgen_real det;
    int i;
    int j;
    int k;
    if (R == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_finite(9, R)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < 3; ++j) {
        for (i = 0; i < 3; ++i) {
            symgen_real acc = SYMGEN_R(0.0);
            symgen_real eye = (i == j) ? SYMGEN_R(1.0) : SYMGEN_R(0.0);
            for (k = 0; k < 3; ++k) {
                acc += R[k + 3 * i] * R[k + 3 * j];
            }
            if (!(SYMGEN_FABS(acc - eye) <= tol)) {
                return SYMGEN_ERR_RANGE;
            }
        }
    }
    det = R[0] * (R[4] * R[8] - R[7] * R[5]) - R[3] * (R[1] * R[8] - R[7] * R[2])
        + R[6] * (R[1] * R[5] - R[4] * R[2]);
    if (!(det > SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}
