/* The trapezoidal path profile: the kernel and the check of its parameters. */
#include "test_util.h"

void test_profile(void)
{
    const symgen_real t_f = SYMGEN_R(20.0);
    const symgen_real t_s = SYMGEN_R(5.0);
    const symgen_real v = SYMGEN_R(1.0) / SYMGEN_R(15.0);
    const symgen_real a = v / SYMGEN_R(5.0);
    symgen_real s = SENTINEL;
    symgen_real sd = SENTINEL;
    symgen_real sum = SYMGEN_R(0.0);
    int k;

#define PROFILE(tf, ts, t) symgen_k_profile((tf), (ts), (t), &s, &sd)
    PROFILE(t_f, t_s, SYMGEN_R(-1.0));
    CHECK(s == SYMGEN_R(0.0) && sd == SYMGEN_R(0.0));
    PROFILE(t_f, t_s, SYMGEN_R(0.0));
    CHECK(s == SYMGEN_R(0.0) && sd == SYMGEN_R(0.0));
    PROFILE(t_f, t_s, SYMGEN_R(2.0));
    CHECK(near(s, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)) && near(sd, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)));
    PROFILE(t_f, t_s, t_s); /* ramp end */
    CHECK(near(s, v * t_s / SYMGEN_R(2.0), TOL(1e-16, 1e-7)) && sd == v);
    PROFILE(t_f, t_s, SYMGEN_R(10.0));
    CHECK(near(s, SYMGEN_R(0.5), TOL(1e-15, 1e-7)) && sd == v);
    PROFILE(t_f, t_s, SYMGEN_R(15.0));
    CHECK(near(s, SYMGEN_R(1.0) - v * t_s / SYMGEN_R(2.0), TOL(1e-15, 1e-7)) && sd == v);
    PROFILE(t_f, t_s, SYMGEN_R(18.0));
    CHECK(near(s, SYMGEN_R(1.0) - a * SYMGEN_R(2.0), TOL(1e-15, 1e-7)) && near(sd, a * SYMGEN_R(2.0), TOL(1e-16, 1e-7)));
    PROFILE(t_f, t_s, t_f);
    CHECK(s == SYMGEN_R(1.0) && sd == SYMGEN_R(0.0));
    PROFILE(t_f, t_s, SYMGEN_R(100.0));
    CHECK(s == SYMGEN_R(1.0) && sd == SYMGEN_R(0.0));
    /* symmetric triangle (t_s = t_f / 2) */
    PROFILE(SYMGEN_R(2.0), SYMGEN_R(1.0), SYMGEN_R(1.0));
    CHECK(near(s, SYMGEN_R(0.5), TOL(1e-16, 1e-7)) && near(sd, SYMGEN_R(1.0), TOL(1e-16, 1e-7)));
    /* continuity and the integral of sdot */
    {
        int all_ok = 1;
        symgen_real s_prev = SYMGEN_R(0.0);
        for (k = 0; k < 2000; ++k) {
            symgen_real t = (symgen_real)k * SYMGEN_R(0.01) + SYMGEN_R(0.005);
            symgen_k_profile(t_f, t_s, t, &s, &sd);
            if ((s < s_prev) || !SYMGEN_IS_FINITE(s) || !SYMGEN_IS_FINITE(sd)
                || (s - s_prev > SYMGEN_R(0.01) * v + TOL(1e-15, 1e-6))) {
                all_ok = 0; /* monotone, and no jump larger than v dt */
            }
            s_prev = s;
            sum += sd * SYMGEN_R(0.01);
        }
        CHECK(all_ok);
    }
    CHECK(near(sum, SYMGEN_R(1.0), TOL(1e-12, 1e-4)));
    CHECK_ST(symgen_profile_check(t_f, t_s), SYMGEN_OK);

    /* bad parameters */
    CHECK_ST(symgen_profile_check(t_f, SYMGEN_R(0.0)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(t_f, SYMGEN_R(-1.0)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(t_f, SYMGEN_R(10.5)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(t_f, t_f / SYMGEN_R(2.0)), SYMGEN_OK);
    CHECK_ST(symgen_profile_check(SYMGEN_R(0.0), SYMGEN_R(0.0)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(SYMGEN_R(-2.0), SYMGEN_R(-1.0)), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_profile_check(nan_value(), t_s), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_check(inf_value(), t_s), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_check(t_f, nan_value()), SYMGEN_ERR_NONFINITE);
    CHECK_ST(symgen_profile_check(t_f, -inf_value()), SYMGEN_ERR_NONFINITE);
#undef PROFILE
}
