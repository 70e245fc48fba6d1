/* symgen runtime configuration: scalar type and the largest arm the runtime is sized for.
 * Compile with -DSYMGEN_USE_FLOAT for single precision (the generated model must be the
 * float build too), and -DSYMGEN_MAX_N=<n> to size the planner for at most n joints. */
#ifndef SYMGEN_CONFIG_H
#define SYMGEN_CONFIG_H

#ifndef SYMGEN_MAX_N
#define SYMGEN_MAX_N 12
#endif

#if (SYMGEN_MAX_N < 1) || (SYMGEN_MAX_N > 64)
#error "SYMGEN_MAX_N must be in 1..64"
#endif

#ifdef SYMGEN_USE_FLOAT
typedef float symgen_real;
#define SYMGEN_REAL_IS_FLOAT 1
#else
typedef double symgen_real;
#define SYMGEN_REAL_IS_FLOAT 0
#endif

#endif /* SYMGEN_CONFIG_H */
