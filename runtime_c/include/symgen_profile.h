/* The trapezoidal path profile s(t) (docs/planner.md "Path profile").
 *
 * With total time t_f and blend time t_s (0 < t_s <= t_f / 2), v = 1 / (t_f - t_s),
 * a = v / t_s:
 *   t <= 0:                 s = 0,                           sdot = 0
 *   0 < t < t_s:            s = a t t / 2,                   sdot = a t
 *   t_s <= t <= t_f - t_s:  s = a t_s t_s / 2 + v (t - t_s), sdot = v
 *   t_f - t_s < t < t_f:    s = 1 - a r r / 2, r = t_f - t,  sdot = a r
 *   t >= t_f:               s = 1,                           sdot = 0 */
#ifndef SYMGEN_PROFILE_H
#define SYMGEN_PROFILE_H

#include "symgen_config.h"
#include "symgen_status.h"

/* SYMGEN_OK when t_f, t_s are finite with t_f > 0 and 0 < t_s <= t_f / 2. */
symgen_status_t symgen_profile_check(symgen_real t_f, symgen_real t_s);

/* s(t) and sdot(t). Validates t_f, t_s as above and t finite (any finite t is accepted:
 * s is 0 before the start and 1 after the end). Writes *s and *sdot only on SYMGEN_OK. */
symgen_status_t symgen_profile_eval(symgen_real t_f, symgen_real t_s, symgen_real t,
                                    symgen_real *s, symgen_real *sdot);

#endif /* SYMGEN_PROFILE_H */
