/* Precision-independent scalar helpers for the symgen runtime.
 *
 * Every literal goes through SYMGEN_R() and every libm call through the SYMGEN_<FN>()
 * macros below, so the same source builds warning-free in double and, with
 * -DSYMGEN_USE_FLOAT, in float without any implicit promotion to double. */
#ifndef SYMGEN_MATH_H
#define SYMGEN_MATH_H

#include <float.h>
#include <math.h>

#include "symgen_config.h"

/* A literal in the runtime's precision. */
#define SYMGEN_R(x) ((symgen_real)(x))

#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_SQRT(x) sqrtf(x)
#define SYMGEN_SIN(x) sinf(x)
#define SYMGEN_COS(x) cosf(x)
#define SYMGEN_ATAN2(y, x) atan2f((y), (x))
#define SYMGEN_FABS(x) fabsf(x)
#define SYMGEN_HYPOT(x, y) hypotf((x), (y))
#define SYMGEN_FLOOR(x) floorf(x)
#define SYMGEN_REAL_TINY FLT_MIN    /* smallest positive normal number */
#define SYMGEN_REAL_MAX FLT_MAX
#define SYMGEN_PI SYMGEN_R(3.14159265358979323846)
#else
#define SYMGEN_SQRT(x) sqrt(x)
#define SYMGEN_SIN(x) sin(x)
#define SYMGEN_COS(x) cos(x)
#define SYMGEN_ATAN2(y, x) atan2((y), (x))
#define SYMGEN_FABS(x) fabs(x)
#define SYMGEN_HYPOT(x, y) hypot((x), (y))
#define SYMGEN_FLOOR(x) floor(x)
#define SYMGEN_REAL_TINY DBL_MIN
#define SYMGEN_REAL_MAX DBL_MAX
#define SYMGEN_PI SYMGEN_R(3.14159265358979323846)
#endif

/* True when x is neither NaN nor +-Inf. Written as x - x == 0 (NaN - NaN and Inf - Inf
 * are NaN) so that it needs no isfinite() and no promotion in the float build. Requires
 * IEEE semantics: do not build the runtime with -ffast-math / -ffinite-math-only. */
#define SYMGEN_IS_FINITE(x) (((x) - (x)) == SYMGEN_R(0.0))

/* Tolerance on |q| - 1 for an input quaternion, on |u| - 1 for an input axis and on the
 * orthonormality of an input rotation matrix (docs/planner.md: 1e-6). */
#define SYMGEN_UNIT_TOL SYMGEN_R(1e-6)

#endif /* SYMGEN_MATH_H */
