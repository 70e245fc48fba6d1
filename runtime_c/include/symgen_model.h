/* The interface between the generated robot model and the runtime.
 * A generated folder (generated/<robot>/) defines one const symgen_model_t, <robot>_model,
 * whose eval_terms evaluates the CasADi-generated expression code. */
#ifndef SYMGEN_MODEL_H
#define SYMGEN_MODEL_H

#include "symgen_config.h"

/* Everything one planner step needs at one state, dense column-major
 * (element (i, j) of an r x c matrix at [i + r * j]); only the first n columns are used. */
typedef struct {
    symgen_real Hs[9];                   /* H_s, 3x3 */
    symgen_real H[3 * SYMGEN_MAX_N];     /* H, 3xn */
    symgen_real Jg[6 * SYMGEN_MAX_N];    /* generalized Jacobian, 6xn */
    symgen_real Jlm_w[3 * SYMGEN_MAX_N]; /* base angular velocity map, 3xn */
    symgen_real p_e[3];                  /* end-effector position */
    symgen_real R_e[9];                  /* end-effector rotation, 3x3 */
    symgen_real r_0[3];                  /* base CoM position */
} symgen_terms_t;

/* Returns 0 on success, nonzero if the expression code failed. quat is [w x y z]. */
typedef int (*symgen_eval_terms_fn)(const symgen_real quat[4], const symgen_real *theta,
                                    symgen_terms_t *out);

typedef struct {
    const char *name;                /* robot name */
    int n;                           /* number of joints, 1..SYMGEN_MAX_N */
    symgen_eval_terms_fn eval_terms;
    const symgen_real *lower;        /* n joint lower limits (rad or m) */
    const symgen_real *upper;        /* n joint upper limits */
    const symgen_real *rate_limit;   /* n joint rate limits (rad/s or m/s) */
} symgen_model_t;

#endif /* SYMGEN_MODEL_H */
