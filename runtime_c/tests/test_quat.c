/* Quaternions and rotations. */
#include "test_util.h"

/* |v| in long double (the references' precision) */
static long double norm3l(const symgen_real v[3])
{
    return sqrtl((long double)v[0] * (long double)v[0] + (long double)v[1] * (long double)v[1]
                 + (long double)v[2] * (long double)v[2]);
}

static void test_quat(void)
{
    const symgen_real qi[4] = { SYMGEN_R(0.0), SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real qj[4] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0), SYMGEN_R(0.0) };
    const symgen_real id[4] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
    const symgen_real h = SYMGEN_SQRT(SYMGEN_R(0.5));
    const symgen_real qz90[4] = { h, SYMGEN_R(0.0), SYMGEN_R(0.0), h };
    symgen_real q[4];
    symgen_real r[4];
    symgen_real R[9];
    symgen_real Rr[9];
    symgen_real bad[4];
    symgen_real v[3];
    int i;

    /* products */
    symgen_k_quat_mul(qi, qj, q); /* i j = k */
    CHECK(q[0] == SYMGEN_R(0.0) && q[3] == SYMGEN_R(1.0));
    symgen_k_quat_mul(qj, qi, q); /* j i = -k */
    CHECK(q[3] == SYMGEN_R(-1.0));
    symgen_k_quat_mul(id, qz90, q);
    CHECK(near_n(4, q, qz90, TOL(0.0, 0.0)));
    symgen_k_quat_mul(qz90, qz90, q); /* 180 about z */
    CHECK(near(q[0], SYMGEN_R(0.0), TOL(1e-15, 1e-7)) && near(q[3], SYMGEN_R(1.0), TOL(1e-15, 1e-7)));

    /* normalisation */
    bad[0] = SYMGEN_R(2.0);
    bad[1] = SYMGEN_R(0.0);
    bad[2] = SYMGEN_R(0.0);
    bad[3] = SYMGEN_R(0.0);
    CHECK(symgen_k_quat_normalize(bad, q) == 1);
    CHECK(near_n(4, q, id, TOL(0.0, 0.0)));
    memcpy(r, bad, sizeof r);
    CHECK(symgen_k_quat_normalize(r, r) == 1 && near_n(4, r, id, TOL(0.0, 0.0))); /* in place */
    fill(4, r, SENTINEL);
    fill(4, bad, SYMGEN_R(0.0));
    CHECK(symgen_k_quat_normalize(bad, r) == 0);
    bad[2] = nan_value();
    CHECK(symgen_k_quat_normalize(bad, r) == 0);
    bad[2] = inf_value();
    CHECK(symgen_k_quat_normalize(bad, r) == 0);
    CHECK(all_eq(4, r, SENTINEL));
    /* near-unit q (the near-unit form, |q|^2 - 1 within 2^-27, float 2^-13) and just beyond
     * (q / |q|): every component within 1 ulp of 1 of q / |q| in long double, and |out|
     * within 2 ulp of 1; 600 quaternions, |q|^2 - 1 from +-1e-18 to +-1e-2 */
    for (i = 0; i < 600; ++i) {
        const long double mag = 1e-18L * powl(1e16L, (long double)(i / 2) / 299.0L);
        const long double dir[4] = {0.5L, -0.5L, 0.7L, -0.1L};
        const long double scale = sqrtl(1.0L + ((i % 2 == 0) ? mag : -mag));
        long double dn = 0.0L;
        long double nq = 0.0L;
        long double no = 0.0L;
        int j;
        for (j = 0; j < 4; ++j) {
            dn += dir[j] * dir[j];
        }
        for (j = 0; j < 4; ++j) {
            q[j] = (symgen_real)(dir[j] / sqrtl(dn) * scale);
            nq += (long double)q[j] * (long double)q[j];
        }
        nq = sqrtl(nq);
        CHECK(symgen_k_quat_normalize(q, r) == 1);
        for (j = 0; j < 4; ++j) {
            CHECK(fabsl((long double)r[j] - (long double)q[j] / nq) <= (long double)SYMGEN_REAL_EPS);
            no += (long double)r[j] * (long double)r[j];
        }
        CHECK(fabsl(sqrtl(no) - 1.0L) <= 2.0L * (long double)SYMGEN_REAL_EPS);
    }

    /* exponential increment, less [1, 0, 0, 0] */
    v[0] = SYMGEN_R(0.0);
    v[1] = SYMGEN_R(0.0);
    v[2] = SYMGEN_PI / SYMGEN_R(2.0);
    symgen_k_quat_expm1(v, q);
    q[0] += SYMGEN_R(1.0);
    CHECK(near_n(4, q, qz90, TOL(1e-15, 1e-7)));
    v[0] = SYMGEN_R(2e-9);
    v[1] = SYMGEN_R(-4e-9);
    v[2] = SYMGEN_R(0.0);
    symgen_k_quat_expm1(v, q); /* the series' first terms, exact as rounded */
    CHECK(q[0] == (symgen_real)(SYMGEN_R(-0.5)
                                * (symgen_real)(SYMGEN_R(0.25) * (symgen_real)(v[0] * v[0] + v[1] * v[1])))
          && q[1] == v[0] / SYMGEN_R(2.0) && q[2] == v[1] / SYMGEN_R(2.0) && q[3] == SYMGEN_R(0.0));
    fill(3, v, SYMGEN_R(0.0));
    symgen_k_quat_expm1(v, q);
    CHECK(all_eq(4, q, SYMGEN_R(0.0)));
    /* the series branch (h^2 <= SYMGEN_EXP_SERIES_MAX) and the sin/cos branch just above it,
     * against cosl / sinl, 400 rotation vectors from 1e-12 to 0.4 rad (h = |v| / 2 up to 0.2):
     * within 2 ulp of 1 in every component, and cos h - 1 within 8 ulp of itself plus the
     * series' truncation in the series branch (no cancellation) */
    for (i = 0; i < 400; ++i) {
        const long double mag = 1e-12L * powl(4e11L, (long double)i / 399.0L);
        const long double ax[3] = {0.48L, -0.6L, 0.64L};
        long double hh;
        long double ref[4];
        int j;
        for (j = 0; j < 3; ++j) {
            v[j] = (symgen_real)(mag * ax[j]);
        }
        hh = 0.5L * norm3l(v);
        ref[0] = -2.0L * sinl(0.5L * hh) * sinl(0.5L * hh); /* cos h - 1 */
        for (j = 0; j < 3; ++j) {
            ref[j + 1] = (hh > 0.0L) ? sinl(hh) * ((long double)v[j] / (2.0L * hh)) : 0.0L;
        }
        symgen_k_quat_expm1(v, q);
        for (j = 0; j < 4; ++j) {
            CHECK(fabsl((long double)q[j] - ref[j]) <= 2.0L * (long double)SYMGEN_REAL_EPS);
        }
        if (hh * hh <= (long double)SYMGEN_EXP_SERIES_MAX) {
            /* plus the series' truncation, the first term left out: h^10 / 10! */
            CHECK(fabsl((long double)q[0] - ref[0])
                  <= 8.0L * (long double)SYMGEN_REAL_EPS * fabsl(ref[0]) + powl(hh, 10.0L) / 3628800.0L);
        }
    }

    /* derivative: 1/2 [0; w] * q */
    v[0] = SYMGEN_R(0.0);
    v[1] = SYMGEN_R(0.0);
    v[2] = SYMGEN_R(2.0);
    symgen_k_quat_derivative(v, id, q);
    CHECK(q[0] == SYMGEN_R(0.0) && q[1] == SYMGEN_R(0.0) && q[2] == SYMGEN_R(0.0) && q[3] == SYMGEN_R(1.0));

    /* rotation matrix */
    CHECK_ST(symgen_quat_to_matrix(qz90, R), SYMGEN_OK);
    rot_zyx(SYMGEN_PI / SYMGEN_R(2.0), SYMGEN_R(0.0), SYMGEN_R(0.0), Rr);
    CHECK(near_n(9, R, Rr, TOL(1e-15, 1e-6)));
    memcpy(q, qz90, sizeof q);
    for (i = 0; i < 4; ++i) {
        q[i] *= SYMGEN_R(1.0) + SYMGEN_R(4e-7); /* within 1e-6: accepted, normalised first */
    }
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_OK);
    CHECK(near_n(9, R, Rr, TOL(1e-15, 1e-6)));
    fill(9, R, SENTINEL);
    q[0] = qz90[0] * (SYMGEN_R(1.0) + SYMGEN_R(1e-5)) * SYMGEN_R(1.0);
    q[3] = qz90[3] * (SYMGEN_R(1.0) + SYMGEN_R(1e-5));
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_ERR_RANGE);
    q[3] = nan_value();
    CHECK_ST(symgen_quat_to_matrix(q, R), SYMGEN_ERR_NONFINITE);
    CHECK(all_eq(9, R, SENTINEL));
    CHECK_ST(symgen_quat_to_matrix(NULL, R), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_quat_to_matrix(qz90, NULL), SYMGEN_ERR_NULL);
}

/* The Euler attitude update is a compensated sum (docs/planner.md step 9): a constant slow
 * rotation integrated over many steps of an increment near the precision's resolution
 * (|w dt| / 2 a few ulp of 1) ends within a few ulp of the exact attitude. The plain
 * update normalise(exp(v/2) * q) loses up to half an ulp of each step's increment with one
 * sign: over these 200,000 steps it ended 9.8e-3 rad off in float (of a 0.08 rad turn) and
 * 2.0e-11 rad in double (of 1.6e-10); compensated: 0.5 eps and 0.4 eps (measured). */
static void test_attitude_drift(void)
{
    static const symgen_real ax[3] = {SYMGEN_R(0.48), SYMGEN_R(-0.6), SYMGEN_R(0.64)};
    const symgen_real dt = SYMGEN_R(1e-3);
    const symgen_real rate = (symgen_real)(SYMGEN_REAL_IS_FLOAT ? 4e-4 : 8e-13); /* rad/s */
    const long n_steps = 200000L;
    symgen_real w[3];
    symgen_real q[4] = {SYMGEN_R(0.5), SYMGEN_R(0.5), SYMGEN_R(-0.5), SYMGEN_R(0.5)};
    symgen_real qc[4] = {SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0)};
    const symgen_real q0[4] = {SYMGEN_R(0.5), SYMGEN_R(0.5), SYMGEN_R(-0.5), SYMGEN_R(0.5)};
    symgen_real qn[4];
    symgen_real qnc[4];
    long double h;
    long double ex[4];
    long double dot;
    long double err;
    long k;
    int i;
    int ok = 1;
    for (i = 0; i < 3; ++i) {
        w[i] = rate * ax[i];
    }
    for (k = 0; k < n_steps; ++k) {
        ok = ok && symgen_k_attitude_euler(w, dt, q, qc, qn, qnc);
        symgen_k_copy(4, qn, q);
        symgen_k_copy(4, qnc, qc);
    }
    CHECK(ok);
    /* exact: exp(w t / 2) * q0 at t = n dt (in long double from the rounded w and dt) */
    h = 0.5L * (long double)n_steps * (long double)dt * norm3l(w);
    {
        long double p[4];
        long double lq0[4];
        long double nw = norm3l(w);
        p[0] = cosl(h);
        for (i = 0; i < 3; ++i) {
            p[1 + i] = sinl(h) * ((long double)w[i] / nw);
        }
        for (i = 0; i < 4; ++i) {
            lq0[i] = (long double)q0[i];
        }
        ex[0] = p[0] * lq0[0] - p[1] * lq0[1] - p[2] * lq0[2] - p[3] * lq0[3];
        ex[1] = p[0] * lq0[1] + p[1] * lq0[0] + p[2] * lq0[3] - p[3] * lq0[2];
        ex[2] = p[0] * lq0[2] - p[1] * lq0[3] + p[2] * lq0[0] + p[3] * lq0[1];
        ex[3] = p[0] * lq0[3] + p[1] * lq0[2] - p[2] * lq0[1] + p[3] * lq0[0];
    }
    /* the angle between the attitudes: 2 |vec(ex^* q)| (q unit to the rounding) */
    dot = 0.0L;
    for (i = 0; i < 4; ++i) {
        dot += ex[i] * (long double)q[i];
    }
    err = 0.0L;
    for (i = 0; i < 4; ++i) {
        const long double r = (long double)q[i] - dot * ex[i];
        err += r * r;
    }
    err = 2.0L * sqrtl(err);
    printf("attitude drift over %ld steps: %.3Le rad (%.1Lf eps)\n", n_steps, err,
           err / (long double)SYMGEN_REAL_EPS);
    CHECK(err <= 64.0L * (long double)SYMGEN_REAL_EPS);
    CHECK(fabsl(sqrtl(dot * dot) - 1.0L) <= 4.0L * (long double)SYMGEN_REAL_EPS); /* still unit */
}

static void test_rotations(void)
{
    symgen_real u[3];
    symgen_real R[9];
    symgen_real R0[9];
    symgen_real Rf[9];
    symgen_real Q[9];
    symgen_real e[3];
    symgen_real phi = SENTINEL;
    symgen_real q[4];
    symgen_real nu;
    int i;

    /* Rot(u, angle) equals R(q) of the same rotation */
    u[0] = SYMGEN_R(1.0);
    u[1] = SYMGEN_R(-2.0);
    u[2] = SYMGEN_R(0.5);
    nu = SYMGEN_SQRT(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (i = 0; i < 3; ++i) {
        u[i] /= nu;
    }
    symgen_k_rot_axis_angle(u, SYMGEN_R(0.7), R);
    q[0] = SYMGEN_COS(SYMGEN_R(0.35));
    for (i = 0; i < 3; ++i) {
        q[1 + i] = SYMGEN_SIN(SYMGEN_R(0.35)) * u[i];
    }
    CHECK_ST(symgen_quat_to_matrix(q, Q), SYMGEN_OK);
    CHECK(near_n(9, R, Q, TOL(1e-15, 1e-6)));
    CHECK_ST(symgen_rotation_check(R), SYMGEN_OK);

    /* axis-angle of Rf R0^T recovers (u, phi) */
    rot_zyx(SYMGEN_R(0.3), SYMGEN_R(-0.4), SYMGEN_R(2.9), R0);
    {
        /* the path form R0 + sin(a) P + (1 - cos(a)) Q (P, Q from symgen_k_rot_path_terms)
         * is Rot(u, a) R0, and a rotation, at 61 angles over [-pi, pi] and beyond */
        symgen_real P[9];
        symgen_real QQ[9];
        symgen_real Rp[9];
        symgen_real Rr[9];
        int a;
        symgen_k_rot_path_terms(u, R0, P, QQ);
        for (a = -30; a <= 30; ++a) {
            const symgen_real ang = SYMGEN_R(0.11) * (symgen_real)a;
            symgen_k_rot_path(R0, P, QQ, ang, Rp);
            symgen_k_rot_axis_angle(u, ang, R);
            symgen_k_mat3_mul(R, R0, Rr);
            CHECK(near_n(9, Rp, Rr, TOL(2e-15, 1e-6))); /* a few ulp of entries up to 1 */
            CHECK_ST(symgen_rotation_check(Rp), SYMGEN_OK);
        }
        symgen_k_rot_path(R0, P, QQ, SYMGEN_R(0.0), Rp);
        CHECK(near_n(9, Rp, R0, SYMGEN_R(0.0))); /* a = 0: R0 exactly */
        symgen_k_rot_axis_angle(u, SYMGEN_R(0.7), R);
    }
    symgen_k_mat3_mul(R, R0, Rf);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(near_n(3, e, u, TOL(1e-14, 1e-5)) && near(phi, SYMGEN_R(0.7), TOL(1e-14, 1e-5)));
    /* beyond 90 degrees, exact up to 180 */
    symgen_k_rot_axis_angle(u, SYMGEN_R(2.8), R);
    symgen_k_mat3_mul(R, R0, Rf);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(near_n(3, e, u, TOL(1e-15, 2e-7)) && near(phi, SYMGEN_R(2.8), TOL(1e-14, 1e-6)));
    /* up to a hair short of a half turn: the axis with its sign (the short way) and the angle
     * to a few ulp, at every distance d from pi the precision resolves (float: d far above
     * the 1e-7 rounding of R; at a half turn itself either sign is the same rotation) */
    {
        static const double dists[] = {1.0, 0.1, 1e-2, 1e-3, 1e-4, 1e-5, 3e-6, 1e-8, 1e-11, 1e-13};
        int di;
        for (di = 0; di < (int)(sizeof dists / sizeof dists[0]); ++di) {
            const symgen_real ang = SYMGEN_PI - (symgen_real)dists[di];
            if (dists[di] < (SYMGEN_REAL_IS_FLOAT ? 1e-6 : 1e-14)) {
                continue;
            }
            symgen_k_rot_axis_angle(u, ang, R);
            symgen_k_mat3_mul(R, R0, Rf);
            CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
            CHECK(near_n(3, e, u, TOL(1e-15, 2e-7)));
            CHECK(near(phi, ang, TOL(4e-16, 4e-7)));
        }
    }
    /* null rotation: phi = 0, u = x */
    CHECK_ST(symgen_axis_angle(R0, R0, e, &phi), SYMGEN_OK);
    CHECK(phi == SYMGEN_R(0.0) && e[0] == SYMGEN_R(1.0) && e[1] == SYMGEN_R(0.0) && e[2] == SYMGEN_R(0.0));
    /* half turn (pi rounded): phi = pi to the rounding, u up to sign */
    symgen_k_rot_axis_angle(u, SYMGEN_PI, R);
    symgen_k_mat3_mul(R, R0, Rf);
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_OK);
    CHECK(near(phi, SYMGEN_PI, TOL(1e-15, 1e-6)));
    nu = (e[0] * u[0] + e[1] * u[1] + e[2] * u[2] < SYMGEN_R(0.0)) ? SYMGEN_R(-1.0) : SYMGEN_R(1.0);
    CHECK(near(e[0], nu * u[0], TOL(1e-15, 2e-7)) && near(e[1], nu * u[1], TOL(1e-15, 2e-7))
          && near(e[2], nu * u[2], TOL(1e-15, 2e-7)));
    {
        /* exact half turn about z */
        symgen_real I3[9] = { SYMGEN_R(1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0),
                              SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
        symgen_real Rz[9] = { SYMGEN_R(-1.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(-1.0),
                              SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(1.0) };
        CHECK_ST(symgen_axis_angle(I3, Rz, e, &phi), SYMGEN_OK);
        CHECK(phi == SYMGEN_PI && e[0] == SYMGEN_R(0.0) && e[1] == SYMGEN_R(0.0) && e[2] == SYMGEN_R(1.0));
    }

    /* bad inputs */
    fill(3, e, SENTINEL);
    phi = SENTINEL;
    R0[4] = nan_value();
    CHECK_ST(symgen_axis_angle(R0, Rf, e, &phi), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_axis_angle(Rf, R0, e, &phi), SYMGEN_ERR_NONFINITE);
    {
        /* finite inputs whose product D = Rf R0^T overflows */
        symgen_real Big[9];
        for (i = 0; i < 9; ++i) {
            Big[i] = SYMGEN_R(0.5) * SYMGEN_REAL_MAX;
        }
        CHECK_ST(symgen_axis_angle(Big, Big, e, &phi), SYMGEN_ERR_NONFINITE);
    }
    CHECK_ST(symgen_axis_angle(NULL, Rf, e, &phi), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_axis_angle(Rf, Rf, e, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_axis_angle(Rf, Rf, NULL, &phi), SYMGEN_ERR_NULL);
    CHECK(all_eq(3, e, SENTINEL) && phi == SENTINEL);
    /* rotation check */
    CHECK_ST(symgen_rotation_check(R0), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_rotation_check(NULL), SYMGEN_ERR_NULL);
    rot_zyx(SYMGEN_R(0.5), SYMGEN_R(-0.3), SYMGEN_R(2.0), R);
    R[0] += SYMGEN_R(1e-5);
    CHECK_ST(symgen_rotation_check(R), SYMGEN_ERR_RANGE);
    rot_zyx(SYMGEN_R(0.5), SYMGEN_R(-0.3), SYMGEN_R(2.0), R);
    for (i = 0; i < 3; ++i) {
        R[6 + i] = -R[6 + i]; /* a reflection */
    }
    CHECK_ST(symgen_rotation_check(R), SYMGEN_ERR_RANGE);
}

void test_quaternions(void)
{
    test_quat();
    test_rotations();
    test_attitude_drift();
}
