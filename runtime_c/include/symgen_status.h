/* Status codes returned by every runtime function: 0 is success, errors are negative. */
#ifndef SYMGEN_STATUS_H
#define SYMGEN_STATUS_H

typedef enum {
    SYMGEN_OK = 0,
    SYMGEN_ERR_NULL = -1,        /* null pointer argument */
    SYMGEN_ERR_NONFINITE = -2,   /* NaN or Inf in an input */
    SYMGEN_ERR_RANGE = -3,       /* out-of-range parameter or value */
    SYMGEN_ERR_MODE = -4,        /* unknown mode, damping or integrator */
    SYMGEN_ERR_SINGULAR = -5,    /* exact solve refused near a singularity */
    SYMGEN_ERR_FACTOR = -6,      /* Cholesky failed although damping was applied */
    SYMGEN_ERR_RATE_LIMIT = -7,  /* a joint rate exceeds its limit */
    SYMGEN_ERR_JOINT_LIMIT = -8, /* a joint would leave its range */
    SYMGEN_ERR_MODEL = -9,       /* the generated model returned an error */
    SYMGEN_ERR_DONE = -10        /* the path is complete; no step left */
} symgen_status_t;

#endif /* SYMGEN_STATUS_H */
