/* Hand-written toy models for the runtime tests (no generated code needed).
 *
 * toy_model (n = 6) has consistent kinematics so that tracking can be checked:
 *   p_e = c + [t0 + 0.1 t3, t1 + 0.1 t4, t2 + 0.1 t5],  R_e = Rz(t3) Ry(t4) Rx(t5),
 *   Jg = [I3, 0.1 I3; 0, W(t3, t4)] (W the Z-Y-X angular-velocity map), Hs = diag(3, 2.8, 3.2),
 *   H a constant 3x6 matrix and Jlm_w = -Hs^-1 H, so that w_0 = -Hs^-1 H qdot.
 * The quaternion does not enter the kinematics. The variants differ in limits or fail. */
#ifndef TOY_MODEL_H
#define TOY_MODEL_H

#include "symgen.h"

extern const symgen_model_t toy_model;          /* n = 6, wide limits */
extern const symgen_model_t toy_model7;         /* n = 7, redundant (if SYMGEN_MAX_N >= 7) */
extern const symgen_model_t toy_singular_model; /* Jg rank 5 (two equal columns) */
extern const symgen_model_t toy_fail_model;     /* eval_terms always returns 1 */
extern const symgen_model_t toy_nan_model;      /* eval_terms puts a NaN in Jg */
extern const symgen_model_t toy_late_nan_model; /* a NaN in term toy_nan_term after
                                                   toy_nan_after evaluations */
extern int toy_nan_term;
extern int toy_nan_after;
extern const symgen_model_t toy_overflow_model; /* the DLS solve overflows once theta[0] > 0.105
                                                   (terms and b finite) */
extern const symgen_model_t toy_late_fail_model;/* fails once theta[0] > 0.105 */
extern const symgen_model_t toy_slow_model;     /* rate limits 0.02 rad/s */
extern const symgen_model_t toy_tiny_rate_model;/* rate limits 1e-9 rad/s */
extern const symgen_model_t toy_tight_model;    /* joint 0 limited to [-1, 0.102] */

#if (SYMGEN_MAX_EE >= 2) && (SYMGEN_MAX_N >= 12)
extern const symgen_model_t toy_dual_model;     /* n = 12, k = 2 end effectors */
#if SYMGEN_MAX_N >= 16
extern const symgen_model_t toy_dual16_model;   /* n = 16, k = 2 */
#endif
#endif

int toy_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out);

#endif /* TOY_MODEL_H */
