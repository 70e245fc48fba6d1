/* The trapezoidal path profile (internal.h, docs/planner.md "Path profile"). */
#include "internal.h"

#include <stddef.h>


symgen_status_t symgen_profile_check(symgen_real t_f, symgen_real t_s)
{
    symgen_real v;
    if (!SYMGEN_IS_FINITE(t_f) || !SYMGEN_IS_FINITE(t_s)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!(t_f > SYMGEN_R(0.0)) || !(t_s > SYMGEN_R(0.0)) || !(t_s <= t_f / SYMGEN_R(2.0))) {
        return SYMGEN_ERR_RANGE;
    }
    /* the peak rate and the acceleration of symgen_k_profile finite: then so are s and
     * sdot at every finite t (a t <= a t_s ~ v, a t t <= v t_s <= 1) */
    v = SYMGEN_R(1.0) / (t_f - t_s);
    if (!SYMGEN_IS_FINITE(v) || !SYMGEN_IS_FINITE(v / t_s)) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}

void symgen_k_profile(symgen_real t_f, symgen_real t_s, symgen_real t, symgen_real *s,
                      symgen_real *sdot)
{
    const symgen_real v = SYMGEN_R(1.0) / (t_f - t_s);
    const symgen_real a = v / t_s;
    if (t <= SYMGEN_R(0.0)) {
        *s = SYMGEN_R(0.0);
        *sdot = SYMGEN_R(0.0);
    } else if (t < t_s) {
        *s = a * t * t / SYMGEN_R(2.0);
        *sdot = a * t;
    } else if (t <= t_f - t_s) {
        *s = a * t_s * t_s / SYMGEN_R(2.0) + v * (t - t_s);
        *sdot = v;
    } else if (t < t_f) {
        const symgen_real r = t_f - t;
        *s = SYMGEN_R(1.0) - a * r * r / SYMGEN_R(2.0);
        *sdot = a * r;
    } else {
        *s = SYMGEN_R(1.0);
        *sdot = SYMGEN_R(0.0);
    }
}
