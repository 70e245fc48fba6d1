/* symgen runtime: the one public header.
 *
 * The velocity-level Cartesian path planner (docs/planner.md), the playback of an
 * optimized joint trajectory, one validated model evaluation, the status names and the
 * build/mode/field introspection a language binding reads instead of mirroring C.
 *
 * Build options (the same for every file that includes this header):
 *   -DSYMGEN_USE_FLOAT       single precision (the generated model must be the float build)
 *   -DSYMGEN_MAX_N=<n>       size the planner for at most n joints (default 12, 1..64)
 *   -DSYMGEN_MAX_M=<m>       largest task dimension (rows of A; default 6, 6..16)
 *   -DSYMGEN_MAX_EE=<k>      size the terms, config, path and step info for at most k end
 *                            effectors (default 1, 1..8; a generated model with k > 1 end
 *                            effectors sets it in its build files, with SYMGEN_MAX_M)
 * Runtime sources only (results do not change, only instructions and code size):
 *   -DSYMGEN_UNROLL_MAX_M=<m> the largest task dimension whose solve and sigma kernels run
 *                            as unrolled code (m = 6, 9, 12, 15; default SYMGEN_MAX_M: a
 *                            build sized for several end effectors carries them all, about
 *                            42 KB of Cortex-M4 text at 15; set 6 to keep only the paper
 *                            modes' m = 6)
 *   -DSYMGEN_KERNELS_LOOPS_ONLY every DLS kernel as its loops (to measure the unrolling)
 *
 * Rules: C99, caller-owned memory, no allocation, no global state, no recursion, bounded
 * loops. Every function returns a status; SYMGEN_OK means every output is finite and in
 * its domain; on failure the caller's state is unchanged (exceptions stated per function).
 * Storage is dense column-major: element (i, j) of an r x c matrix is at [i + r * j].
 * Quaternions are [w x y z]. */
#ifndef SYMGEN_H
#define SYMGEN_H

#include <stddef.h>
#include <stdint.h>

/* C linkage for C++ firmware (the runtime is compiled as C) */
#ifdef __cplusplus
extern "C" {
#endif

/* ======================================================================== build options */

#ifndef SYMGEN_MAX_N
#define SYMGEN_MAX_N 12
#endif
#if (SYMGEN_MAX_N < 1) || (SYMGEN_MAX_N > 64)
#error "SYMGEN_MAX_N must be in 1..64"
#endif

#ifndef SYMGEN_MAX_M
#define SYMGEN_MAX_M 6
#endif
#if (SYMGEN_MAX_M < 6) || (SYMGEN_MAX_M > 16)
#error "SYMGEN_MAX_M must be in 6..16 (the paper modes have m = 6)"
#endif

#ifndef SYMGEN_MAX_EE
#define SYMGEN_MAX_EE 1
#endif
#if (SYMGEN_MAX_EE < 1) || (SYMGEN_MAX_EE > 8)
#error "SYMGEN_MAX_EE must be in 1..8"
#endif

#ifdef SYMGEN_USE_FLOAT
typedef float symgen_real;
#define SYMGEN_REAL_IS_FLOAT 1
#else
typedef double symgen_real;
#define SYMGEN_REAL_IS_FLOAT 0
#endif

/* The sizes a file is compiled with (SYMGEN_MAX_N, SYMGEN_MAX_M, SYMGEN_MAX_EE and the
 * precision) as one number. A generated model records its own (symgen_model_t.abi), and
 * every runtime function that takes a model refuses one of other sizes (SYMGEN_ERR_MODEL)
 * before it calls it: their structs differ, and the model would write out of bounds. */
#define SYMGEN_ABI ((int32_t)SYMGEN_MAX_N + (int32_t)100 * (int32_t)SYMGEN_MAX_M \
                    + (int32_t)10000 * (int32_t)SYMGEN_MAX_EE + (int32_t)100000 * (int32_t)sizeof(symgen_real))

/* ======================================================================== status */

/* Returned by every runtime function: 0 is success, errors are negative. */
typedef enum {
    SYMGEN_OK = 0,
    SYMGEN_ERR_NULL = -1,        /* null pointer argument */
    SYMGEN_ERR_NONFINITE = -2,   /* NaN or Inf in an input */
    SYMGEN_ERR_RANGE = -3,       /* out-of-range parameter or value */
    SYMGEN_ERR_MODE = -4,        /* unknown mode, damping or integrator */
    SYMGEN_ERR_SINGULAR = -5,    /* exact solve refused near a singularity */
    SYMGEN_ERR_FACTOR = -6,      /* the QR factor failed although damping was applied */
    SYMGEN_ERR_RATE_LIMIT = -7,  /* a joint rate exceeds its limit */
    SYMGEN_ERR_JOINT_LIMIT = -8, /* a joint would leave its range */
    SYMGEN_ERR_MODEL = -9,       /* the generated model returned an error */
    SYMGEN_ERR_DONE = -10        /* the path is complete; no step left */
} symgen_status_t;

/* "SYMGEN_OK", ..., "SYMGEN_ERR_DONE"; "SYMGEN_STATUS_UNKNOWN" for any other value. */
const char *symgen_status_name(symgen_status_t status);

/* ======================================================================== the model */

/* Everything one planner step needs at one state, for a model with n joints and k end
 * effectors: only the first n columns and the first k end-effector blocks are used. */
typedef struct {
    symgen_real Hs[9];                                  /* H_s, 3x3 */
    symgen_real H[3 * SYMGEN_MAX_N];                    /* H, 3xn */
    symgen_real Jg[6 * SYMGEN_MAX_EE * SYMGEN_MAX_N];   /* generalized Jacobian, 6k x n (leading
                                                           dimension 6k), row blocks
                                                           [v_1; w_1; v_2; w_2; ...] */
    symgen_real Jlm_w[3 * SYMGEN_MAX_N];                /* base angular velocity map, 3xn */
    symgen_real p_e[3 * SYMGEN_MAX_EE];                 /* end-effector positions, 3 x k */
    symgen_real R_e[9 * SYMGEN_MAX_EE];                 /* end-effector rotations, 3 x 3k
                                                           (R_e of end effector e at [9 e]) */
    symgen_real r_0[3];                                 /* base CoM position */
} symgen_terms_t;

/* Returns 0 on success, nonzero if the expression code failed. On success it has written
 * every used entry of *out (the first n columns, the first k end-effector blocks); the
 * runtime reads nothing else. */
typedef int (*symgen_eval_terms_fn)(const symgen_real quat[4], const symgen_real *theta,
                                    symgen_terms_t *out);

/* The damped-least-squares factor of one planner stage: the Householder QR of [A^T;
 * lambda I] (A the m x n task matrix) and what its solve needs (contents meaningful to the
 * runtime and to a model's DLS kernels only; V has leading dimension n + m). */
typedef struct {
    symgen_real V[(SYMGEN_MAX_N + SYMGEN_MAX_M) * SYMGEN_MAX_M]; /* Householder vectors of [A^T; lambda I] */
    symgen_real tau[SYMGEN_MAX_M];              /* their factors 2 / (v^T v) */
    symgen_real L[SYMGEN_MAX_M * SYMGEN_MAX_M]; /* R^T (lower triangle): L L^T = A A^T + lambda^2 I */
    symgen_real rd[SYMGEN_MAX_M];               /* 1 / L_jj */
    symgen_real y[SYMGEN_MAX_N + SYMGEN_MAX_M]; /* Q [R^-T b; 0] */
} symgen_dls_work_t;

/* Straight-line DLS kernels for one task dimension m and the model's n: symgen generate
 * writes them into <robot>_dls.c for the m of the modes the robot can run. They compute the
 * runtime's loop kernels (symgen_k_qr_loops, symgen_k_qr_apply_loops in runtime_c/src/
 * symgen_linalg.c: the definition) operation for operation, so a planner gives the same
 * results bit for bit with or without them; the runtime runs its loops for any m a model
 * does not list.
 * qr_undamped (lam = 0), qr_damped (lam > 0): factorise [A^T; lam I] (A m x n, leading
 *     dimension m, finite) into *w with the pivot rule's constants pivot_rel and tiny that
 *     the runtime passes: SYMGEN_OK, SYMGEN_ERR_NONFINITE (a row norm of A overflowed) or
 *     SYMGEN_ERR_FACTOR.
 * apply_undamped, apply_damped: qdot (n) = the first n rows of Q [z; 0] with the factor
 *     the qr function of the same lam wrote. */
#define SYMGEN_HAS_DLS_KERNELS 1 /* this header has symgen_dls_kernel_t (0.2: the model's `dls`) */
typedef symgen_status_t (*symgen_dls_qr_fn)(const symgen_real *A, symgen_real lam, symgen_real pivot_rel,
                                            symgen_real tiny, symgen_dls_work_t *w);
typedef void (*symgen_dls_apply_fn)(symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot);
typedef struct {
    int m;                           /* task dimension */
    int n;                           /* joints: the model's n (init refuses any other) */
    symgen_dls_qr_fn qr_undamped;
    symgen_dls_qr_fn qr_damped;
    symgen_dls_apply_fn apply_undamped;
    symgen_dls_apply_fn apply_damped;
} symgen_dls_kernel_t;

/* A generated folder (generated/<robot>/) defines one const symgen_model_t <robot>_model. */
typedef struct {
    const char *name;                /* robot name */
    int n;                           /* number of joints, 1..SYMGEN_MAX_N */
    int k;                           /* number of end effectors, 1..SYMGEN_MAX_EE */
    symgen_eval_terms_fn eval_terms;
    const symgen_real *lower;        /* n joint lower limits (rad or m) */
    const symgen_real *upper;        /* n joint upper limits */
    const symgen_real *rate_limit;   /* n joint rate limits (rad/s or m/s) */
    int n_dls;                       /* entries of dls, 0..SYMGEN_MAX_M (0: the loops for every m) */
    const symgen_dls_kernel_t *dls;  /* DLS kernels for n_dls task dimensions (distinct m in
                                        1..SYMGEN_MAX_M, n the model's, all functions
                                        non-NULL); may be NULL when n_dls is 0 */
    int32_t abi;                     /* SYMGEN_ABI as the model was compiled (the runtime
                                        refuses another: SYMGEN_ERR_MODEL) */
} symgen_model_t;

/* One validated model evaluation: SYMGEN_ERR_NULL, SYMGEN_ERR_RANGE (model n or k),
 * SYMGEN_ERR_NONFINITE (quat, theta), SYMGEN_ERR_MODEL (eval_terms returned nonzero or
 * a NaN/Inf term). *terms is written only on SYMGEN_OK: its used entries, and 0 in the rest. */
symgen_status_t symgen_model_eval(const symgen_model_t *model, const symgen_real quat[4],
                                  const symgen_real *theta, symgen_terms_t *terms);

/* ======================================================================== options */

/* Damping (the zero value is deliberately invalid). */
#define SYMGEN_DAMPING_CONSTANT 1 /* lambda = lambda_0 always */
#define SYMGEN_DAMPING_ADAPTIVE 2 /* lambda^2 = lambda_max^2 (1 - (sigma/eps)^2) when sigma < eps */
#define SYMGEN_DAMPING_NONE 3     /* exact solve; SYMGEN_ERR_SINGULAR when sigma < eps */

/* Integrators (the zero value is deliberately invalid). */
#define SYMGEN_INTEGRATOR_EULER 1 /* eq. (16) */
#define SYMGEN_INTEGRATOR_RK4 2

/* Paper modes (docs/planner.md; symgen_mode_info lists them with their task rows). */
#define SYMGEN_MODE_POSE 1
#define SYMGEN_MODE_POSITION 2
#define SYMGEN_MODE_ORIENTATION 3
#define SYMGEN_MODE_POSITION_BASE 4
#define SYMGEN_MODE_ORIENTATION_BASE 5
/* Modes of the wider table (need SYMGEN_MAX_M >= m; modes 8 and 9 a model with k >= 2
 * end effectors; mode 7 runs on any model, a least-squares problem when m = 9 > n). */
#define SYMGEN_MODE_POSE_BALANCE 7   /* end effector 1 pose, base attitude held: m = 9 */
#define SYMGEN_MODE_DUAL_POSE 8      /* both poses, base free: m = 12 */
#define SYMGEN_MODE_DUAL_POSE_HELD 9 /* both poses, base attitude held: m = 15 */

/* Largest number of steps of one run: N = round(t_f / dt) <= SYMGEN_MAX_STEPS. */
#define SYMGEN_MAX_STEPS 2000000000L

/* The longest planner run supported in this precision (docs/planner.md, issue 12): the step
 * time t_k = k dt is one or two roundings off, |t_k - k dt| <= 2 u k dt, and a run is
 * supported while every step keeps its own time (error below dt / 2): N <= 1 / (4u) = 2^22
 * = 4,194,304 steps in float (11.6 h at 100 Hz); in double every N below SYMGEN_MAX_STEPS.
 * symgen_planner_init refuses a longer run (SYMGEN_ERR_RANGE). */
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_RUN_MAX_STEPS 4194304L
#else
#define SYMGEN_RUN_MAX_STEPS SYMGEN_MAX_STEPS
#endif

/* The largest time of a playback's table in steps of its dt: max(|t_0|, |t_last|) <=
 * SYMGEN_RUN_MAX_TIME_STEPS dt. A step time t_0 + k dt is off by u |t_k| + u k dt, and with
 * N <= SYMGEN_RUN_MAX_STEPS that stays below dt / 2 while |t| <= dt / (4u): 2^22 in float,
 * 2^51 in double. A float table whose times start far from 0 (a mission clock at 1e6 s)
 * would give repeated step times; symgen_playback_init refuses it (start the table at 0). */
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_RUN_MAX_TIME_STEPS 4194304.0
#else
#define SYMGEN_RUN_MAX_TIME_STEPS 2251799813685248.0
#endif

/* Relative tolerance on t_f being a whole multiple of dt: |N dt - t_f| <= rtol t_f
 * (docs/planner.md: 1e-9; the float build uses 1e-6, since 2000 * 0.01f is already
 * 1e-8 off). */
#ifndef SYMGEN_DT_MULTIPLE_RTOL
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_DT_MULTIPLE_RTOL 1e-6
#else
#define SYMGEN_DT_MULTIPLE_RTOL 1e-9
#endif
#endif

/* ======================================================================== the planner
 *
 * Usage:
 *   symgen_planner_t planner;              caller-owned, no allocation anywhere
 *   symgen_config_t config = {...};
 *   st = symgen_planner_init(&planner, &<robot>_model, &config, theta0, quat0);
 *   while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) { ... }
 *   st == SYMGEN_ERR_DONE after the last of symgen_planner_steps_total() steps.
 *
 * The state (theta, quat, k) may be read from the struct or copied out with
 * symgen_planner_get_state(); it must not be written except through these functions. The
 * model must outlive the planner. Everything a step computes lives in planner->scratch
 * (OSQP-style workspace inside the caller-owned struct), so a step's stack holds only a
 * few scalars and small vectors (measured stack and sizes: target/BENCHMARKS-target.md).
 * One planner must not be stepped from two contexts at once; different planners are
 * independent. */

/* Targets per end effector: p_target holds 3 values and R_target 9 (column-major) per end
 * effector, end effector e at [3 e] and [9 e]; only the model's first k are read (and
 * validated). With SYMGEN_MAX_EE = 1 the struct is the single-end-effector layout. */
typedef struct {
    int mode;                        /* a mode id of symgen_mode_info */
    int damping;                     /* SYMGEN_DAMPING_* */
    int integrator;                  /* SYMGEN_INTEGRATOR_* */
    symgen_real dt;                  /* control period, s, > 0 */
    symgen_real t_f;                 /* total time, s, a whole multiple of dt */
    symgen_real t_s;                 /* blend time, 0 < t_s <= t_f / 2 */
    symgen_real lambda;              /* constant damping, 0 <= lambda < 1 */
    symgen_real epsilon;             /* singular-region threshold on sigma, > 0 */
    symgen_real lambda_max;          /* adaptive ceiling, 0 <= . < 1 (> 0 if adaptive) */
    symgen_real feedback_gain;       /* closed-loop gain K, 1/s, >= 0 (0: open loop) */
    symgen_real p_target[3 * SYMGEN_MAX_EE]; /* absolute end-effector target positions */
    symgen_real R_target[9 * SYMGEN_MAX_EE]; /* end-effector target rotations, column-major */
    symgen_real quat_base_target[4]; /* base target attitude [w x y z] (steered modes;
                                        always validated: pass quat0 when unused) */
} symgen_config_t;

/* Internal workspace types (members of symgen_planner_t so that the caller owns all the
 * memory; their contents have no meaning to callers): symgen_dls_work_t is in the model
 * section above (a model's DLS kernels write it). */

typedef struct {
    symgen_real lambda;      /* damping used (or attempted) */
    symgen_real sigma;       /* smallest-singular-value estimate of A (0 if M failed to factor) */
    int singular_region;     /* 1 when sigma < epsilon */
} symgen_dls_report_t;

typedef struct {
    symgen_terms_t terms;                          /* step terms at the stage state */
    symgen_real A[SYMGEN_MAX_M * SYMGEN_MAX_N];    /* task matrix, m x n, leading dim m */
    symgen_dls_work_t dls;                         /* the QR factor of [A^T; lambda I] */
    symgen_dls_report_t rep;                       /* lambda, sigma, flag of the last stage */
    symgen_real p_d[3 * SYMGEN_MAX_EE];            /* the paths at the stage time */
    symgen_real R_d[9 * SYMGEN_MAX_EE];
    symgen_real v_d[3 * SYMGEN_MAX_EE];
    symgen_real w_d[3 * SYMGEN_MAX_EE];
    symgen_real w0_d[3];
    symgen_real b[SYMGEN_MAX_M];                   /* task velocity of RK4's last stage (stage 1
                                                      writes b, A qdot, qdot into the info) */
    symgen_real Aqdot[SYMGEN_MAX_M];               /* A qdot of RK4's last stage */
    symgen_real w0[3];                             /* base angular velocity of the last stage */
    symgen_real qdot[3][SYMGEN_MAX_N];             /* joint rates of RK4's stages 2-4 */
    symgen_real kq[4][4];                          /* quaternion rates of the RK4 stages */
    symgen_real theta[SYMGEN_MAX_N];               /* stage state, then the next state */
    symgen_real theta_c[SYMGEN_MAX_N];             /* the next state's theta_c */
    symgen_real quat_c[4];                         /* the next state's quat_c */
    symgen_real dtheta[SYMGEN_MAX_N];              /* the step's theta increment */
    symgen_real quat[4];
} symgen_planner_scratch_t;

typedef struct {
    uint32_t magic;                  /* set by a successful init */
    int32_t n;                       /* joints (= model->n) */
    int32_t k;                       /* steps taken; t_k = k dt */
    int32_t n_steps;                 /* N = round(t_f / dt) */
    int32_t n_ee;                    /* end effectors (= model->k) */
    int32_t dls;                     /* the mode's DLS kernels: index into model->dls, -1 for
                                        the runtime's loops (found at init) */
    const symgen_model_t *model;
    symgen_config_t config;
    /* state */
    symgen_real theta[SYMGEN_MAX_N];
    symgen_real quat[4];
    /* the excess the rounding of theta's updates added: theta - theta_c is the integrated
     * joint state to a few ulp (compensated summation, docs/planner.md step 9); 0 after init */
    symgen_real theta_c[SYMGEN_MAX_N];
    /* the same for the attitude: quat - quat_c is the integrated attitude to a few ulp */
    symgen_real quat_c[4];
    /* the paths, set up at init (one block per end effector) */
    symgen_real p0[3 * SYMGEN_MAX_EE];  /* p_e at the start */
    symgen_real d[3 * SYMGEN_MAX_EE];   /* p_target - p0 */
    symgen_real R0e[9 * SYMGEN_MAX_EE]; /* R_e at the start */
    symgen_real u_e[3 * SYMGEN_MAX_EE]; /* axis-angle of R_target R0e^T */
    symgen_real phi_e[SYMGEN_MAX_EE];
    /* R_d(t) = R0e + sin(s(t) phi_e) P_e + (1 - cos(s(t) phi_e)) Q_e: the Rodrigues terms
     * P_e = skew(u_e) R0e, Q_e = skew(u_e) P_e, formed at init */
    symgen_real P_e[9 * SYMGEN_MAX_EE];
    symgen_real Q_e[9 * SYMGEN_MAX_EE];
    symgen_real R0b[9];              /* R(quat0) */
    symgen_real u_b[3];              /* axis-angle of R(quat_base_target) R0b^T */
    symgen_real phi_b;
    /* workspace (last, so that everything above is the planner's state and path) */
    symgen_planner_scratch_t scratch;
} symgen_planner_t;

/* Diagnostics of one step (or of the current state, symgen_planner_observe). b and Aqdot
 * hold the mode's m task rows (order: base rows, then per end effector its position and
 * orientation rows, see symgen_mode_info); entries m..SYMGEN_MAX_M-1 are 0. The poses hold
 * the model's k end effectors (3 and 9 values each, as the config's targets); the entries
 * past k are 0. */
typedef struct {
    int32_t k;                       /* step index of the state this row describes */
    int32_t singular_region;         /* sigma < epsilon */
    int32_t least_squares;           /* 1 when the mode has more task rows than the model has
                                        joints (m > n): qdot is then the damped
                                        least-squares solution, which cannot track every row */
    symgen_real t;                   /* t_k = k dt */
    symgen_real qdot[SYMGEN_MAX_N];  /* joint rates (RK4: stage 1) */
    symgen_real b[SYMGEN_MAX_M];     /* desired task velocity */
    symgen_real Aqdot[SYMGEN_MAX_M]; /* achieved task velocity A qdot */
    symgen_real lambda;              /* damping used */
    symgen_real sigma;               /* smallest-singular-value estimate of A */
    symgen_real p_e[3 * SYMGEN_MAX_EE]; /* end-effector poses at the state before the step */
    symgen_real R_e[9 * SYMGEN_MAX_EE];
    symgen_real p_d[3 * SYMGEN_MAX_EE]; /* desired poses on the paths at t */
    symgen_real R_d[9 * SYMGEN_MAX_EE];
} symgen_step_info_t;

/* Validate everything and set up the path. Checks, in this order: NULL pointers
 * (SYMGEN_ERR_NULL, including the model's eval_terms and limit arrays); model n outside
 * 1..SYMGEN_MAX_N or k outside 1..SYMGEN_MAX_EE (SYMGEN_ERR_RANGE); mode (not in the
 * table, more task rows than SYMGEN_MAX_M, or an end effector the model does not have),
 * damping, integrator, damping "none" for a mode of more task rows than the model's n
 * (a least-squares task: every exact step would be SYMGEN_ERR_SINGULAR) (SYMGEN_ERR_MODE); NaN/Inf
 * in the config, theta0, quat0 or the model's limits (SYMGEN_ERR_NONFINITE); ranges
 * (SYMGEN_ERR_RANGE: lower >= upper, rate_limit <= 0, dt <= 0, t_f <= 0,
 * t_s outside (0, t_f/2], t_f not a whole multiple of dt, more than SYMGEN_MAX_STEPS
 * steps or N > SYMGEN_RUN_MAX_STEPS (float: 2^22), lambda or lambda_max outside [0, 1), lambda_max = 0 with adaptive damping,
 * epsilon <= 0, feedback_gain < 0, | |quat0| - 1 | or | |quat_base_target| - 1 | > 1e-6,
 * an R_target (of the model's k) not a rotation within 1e-6, theta0 outside [lower, upper], and t_f, t_s so
 * small that the profile's rate v = 1 / (t_f - t_s) or acceleration v / t_s overflows);
 * then one model evaluation at the start (SYMGEN_ERR_MODEL if it fails or returns
 * NaN/Inf, or an R_e is not a rotation within 1e-3 or has no unit axis-angle to its R_target); then SYMGEN_ERR_RANGE if a peak
 * path velocity overflows (v |p_target - p_e0| per axis, v phi_e, v phi_b: a target near
 * the largest finite value, or times too short for the path).
 * theta0 holds model->n values; quat0 is kept as given (not renormalised).
 * Aliasing: theta0, quat0 and config may point into *planner (e.g. re-initialising from
 * planner->theta, planner->quat, &planner->config, with or without a mode change): init
 * copies them before it writes anything, so this works. A re-init restarts theta_c and
 * quat_c at 0: the few ulp of correction they held are dropped (planner->theta and
 * planner->quat are the state to a few ulp).
 * On failure *planner is not modified (not even its scratch area); on success every byte
 * of *planner is defined (padding, theta past n and the scratch area are 0). */
symgen_status_t symgen_planner_init(symgen_planner_t *planner, const symgen_model_t *model,
                                    const symgen_config_t *config, const symgen_real *theta0,
                                    const symgen_real quat0[4]);

/* One control period from t_k = k dt. SYMGEN_OK: the state advanced to k + 1 and info
 * describes the step. SYMGEN_ERR_DONE (k = N): nothing written. Step failures
 * (SYMGEN_ERR_MODEL, _SINGULAR, _FACTOR, _RATE_LIMIT, _JOINT_LIMIT, _NONFINITE): the
 * planner STATE is unchanged (theta, quat, k and so t, the path set up at init, the
 * config: every field before scratch), the scratch area is undefined (as after any call),
 * and info holds what was computed (t, p_d, R_d always; p_e, R_e once
 * the model was evaluated; lambda, sigma, singular_region once the solve was attempted;
 * qdot, b, Aqdot once solved; everything else 0). With RK4 the diagnostics are those of
 * stage 1, whichever stage failed. SYMGEN_ERR_NULL, or SYMGEN_ERR_RANGE for a planner that
 * was not initialised: nothing written. */
symgen_status_t symgen_planner_step(symgen_planner_t *planner, symgen_step_info_t *info);

/* Diagnostics of the current state without stepping: k, t, p_e, R_e (one model
 * evaluation), p_d, R_d at t; qdot, b, Aqdot, lambda, sigma, singular_region are 0.
 * Valid also after the last step (k = N). SYMGEN_ERR_MODEL: info has t, p_d, R_d only. */
symgen_status_t symgen_planner_observe(const symgen_planner_t *planner, symgen_step_info_t *info);

/* Copy the state out: theta (planner n values), quat (4), k. Any of theta, quat, k may be
 * NULL to skip it (but not all three). */
symgen_status_t symgen_planner_get_state(const symgen_planner_t *planner, symgen_real *theta,
                                         symgen_real quat[4], int32_t *k);

/* *n_steps = N, the number of steps of the run. */
symgen_status_t symgen_planner_steps_total(const symgen_planner_t *planner, int32_t *n_steps);

/* The desired path at time t (any finite t): p_d, R_d and the feed-forward velocities
 * v_d, w_d (end effectors: 3, 9, 3, 3 values per end effector of the model, as the
 * config's targets) and w_0d (base). Any output may be NULL to skip it.
 * SYMGEN_OK means every output is finite; SYMGEN_ERR_NONFINITE (nothing written) if one
 * is not (init refuses the set-ups where that can happen short of the last rounding).
 * R_d = Rot(u, s phi) R_e(start) is a rotation as far as the model's start R_e is one:
 * to rounding for a generated model; init accepts an R_e within 1e-3 of a rotation (a
 * float model of a long chain rounds beyond 1e-6), and R_d keeps that error. */
symgen_status_t symgen_planner_path(const symgen_planner_t *planner, symgen_real t,
                                    symgen_real *p_d, symgen_real *R_d, symgen_real *v_d,
                                    symgen_real *w_d, symgen_real w0_d[3]);

/* ======================================================================== playback
 *
 * Playback of an optimized joint trajectory (symgen optimize, symgen/nlp/). The joint
 * table holds knots t_j (strictly increasing), theta_j and qdot_j; between knots the joints
 * follow the cubic Hermite interpolant of (theta, qdot). Every period dt the base
 * quaternion is integrated from w_0 = J_lm_w(q, theta(t)) qdot(t) with the planner's
 * update (docs/planner.md step 9): Euler q_{k+1} = normalise(exp(w_0 dt / 2) * q_k), or
 * classic RK4 with stages at t, t + dt/2, t + dt/2, t + dt, normalised at the end.
 *
 * Usage:
 *   symgen_joint_table_t table = {n, num_knots, t, theta, qdot};   caller-owned arrays
 *   symgen_playback_t pb;                                          caller-owned state
 *   st = symgen_playback_init(&pb, &<robot>_model, &table, quat0, dt, SYMGEN_INTEGRATOR_RK4);
 *   while ((st = symgen_playback_step(&pb)) == SYMGEN_OK) { read pb.theta, pb.qdot, pb.quat }
 *   st == SYMGEN_ERR_DONE after the last of pb.n_steps steps.
 * The model and the table's arrays must outlive the playback. */

/* Largest number of knots of a joint table (the bisection needs at most 32 halvings). */
#ifndef SYMGEN_PLAYBACK_MAX_KNOTS
#define SYMGEN_PLAYBACK_MAX_KNOTS 1000000L
#endif
#if (SYMGEN_PLAYBACK_MAX_KNOTS < 2) || (SYMGEN_PLAYBACK_MAX_KNOTS > 2147483647L / SYMGEN_MAX_N)
#error "SYMGEN_PLAYBACK_MAX_KNOTS must be in 2..INT32_MAX / SYMGEN_MAX_N (the table's num_knots * n entries are int32 indices)"
#endif

typedef struct {
    int32_t n;                /* joints per knot (= model->n) */
    int32_t num_knots;        /* 2..SYMGEN_PLAYBACK_MAX_KNOTS */
    const symgen_real *t;     /* num_knots knot times, strictly increasing, s */
    const symgen_real *theta; /* num_knots x n joint values, knot j at [j * n] (rad or m) */
    const symgen_real *qdot;  /* num_knots x n joint rates, same layout (rad/s or m/s) */
} symgen_joint_table_t;

typedef struct {
    uint32_t magic;           /* set by a successful init */
    int32_t n;                /* joints */
    int32_t k;                /* steps taken; t = t_0 + k dt (clamped to the last knot) */
    int32_t n_steps;          /* round((t_last - t_0) / dt) */
    int32_t integrator;       /* SYMGEN_INTEGRATOR_EULER or SYMGEN_INTEGRATOR_RK4 */
    const symgen_model_t *model;
    symgen_joint_table_t table; /* copy of the descriptor (the arrays are the caller's) */
    symgen_real dt;
    /* state at step k */
    symgen_real t;
    symgen_real quat[4];
    symgen_real quat_c[4];    /* quat - quat_c is the integrated attitude to a few ulp
                                 (compensated summation, docs/planner.md step 9); 0 at init */
    symgen_real theta[SYMGEN_MAX_N];
    symgen_real qdot[SYMGEN_MAX_N];
    symgen_real w0[3];        /* base angular velocity at the state (inertial frame) */
} symgen_playback_t;

/* Validate a joint table against a model: SYMGEN_ERR_NULL (table, model, its arrays, the
 * model's eval_terms or limit arrays), SYMGEN_ERR_RANGE (n != model->n or outside
 * 1..SYMGEN_MAX_N, num_knots outside 2..SYMGEN_PLAYBACK_MAX_KNOTS, times not strictly
 * increasing, a knot theta outside [lower, upper] or |qdot| above rate_limit),
 * SYMGEN_ERR_NONFINITE (NaN/Inf in the table or the model's limits). */
symgen_status_t symgen_joint_table_check(const symgen_joint_table_t *table, const symgen_model_t *model);

/* theta(t) and qdot(t) (table n values each) of the cubic Hermite interpolant, for
 * t_0 <= t <= t_last (SYMGEN_ERR_RANGE outside, SYMGEN_ERR_NONFINITE for a NaN/Inf t or
 * result). The table is assumed valid (symgen_joint_table_check): only the pointers and
 * sizes are checked here. qdot may be NULL to skip it. */
symgen_status_t symgen_joint_table_eval(const symgen_joint_table_t *table, symgen_real t,
                                        symgen_real *theta, symgen_real *qdot);

/* Validate and set up: NULL pointers (SYMGEN_ERR_NULL); integrator (SYMGEN_ERR_MODE); the
 * table (symgen_joint_table_check); NaN/Inf in quat0 or dt (SYMGEN_ERR_NONFINITE);
 * SYMGEN_ERR_RANGE for dt <= 0, | |quat0| - 1 | > 1e-6, the table's duration not a whole
 * multiple of dt (relative SYMGEN_DT_MULTIPLE_RTOL) or more than SYMGEN_MAX_STEPS steps, or
 * than SYMGEN_RUN_MAX_STEPS (float: 2^22, as the planner: the step times t_0 + k dt stay
 * distinct), or a table time beyond SYMGEN_RUN_MAX_TIME_STEPS dt in magnitude (float: a
 * table must start near 0 for the same reason); SYMGEN_ERR_MODEL if the model fails at the
 * start state, SYMGEN_ERR_NONFINITE if the start base rate w_0 = J_lm_w qdot overflows.
 * quat0 is kept as given.
 * quat0 and table may point into *pb (they are read before *pb is written).
 * On failure *pb is not modified; on success every byte of *pb is defined (padding and
 * theta, qdot past n are 0). */
symgen_status_t symgen_playback_init(symgen_playback_t *pb, const symgen_model_t *model,
                                     const symgen_joint_table_t *table, const symgen_real quat0[4],
                                     symgen_real dt, int integrator);

/* One control period: SYMGEN_OK advances (t, theta, qdot, quat, w0, k) to step k + 1.
 * SYMGEN_ERR_DONE when k = n_steps; SYMGEN_ERR_RANGE for an uninitialised playback;
 * SYMGEN_ERR_MODEL if a model evaluation fails; SYMGEN_ERR_RATE_LIMIT if an interpolated
 * rate (at any RK4 stage or the new state) exceeds the model's rate limit;
 * SYMGEN_ERR_JOINT_LIMIT if the new theta leaves [lower, upper]; SYMGEN_ERR_NONFINITE for
 * a NaN/Inf result (the new w0 included: finite terms times finite rates can overflow). On
 * any failure the state is unchanged. */
symgen_status_t symgen_playback_step(symgen_playback_t *pb);

/* Copy the state out; any output may be NULL to skip it (but not all of them). */
symgen_status_t symgen_playback_get_state(const symgen_playback_t *pb, symgen_real *t, symgen_real *theta,
                                          symgen_real *qdot, symgen_real quat[4], int32_t *k);

/* ======================================================================== introspection
 * (for bindings: read sizes, modes, names and struct layouts from C, never mirror them) */

/* Build parameters. */
typedef struct {
    int32_t sizeof_real;        /* 4 or 8 */
    int32_t max_n;              /* SYMGEN_MAX_N */
    int32_t max_m;              /* SYMGEN_MAX_M, largest task dimension */
    int32_t sizeof_planner;     /* bytes of symgen_planner_t */
    int32_t alignof_planner;    /* alignment a caller-owned buffer needs */
    int32_t sizeof_config;
    int32_t sizeof_step_info;
    int32_t sizeof_playback;    /* symgen_playback_t */
    int32_t sizeof_terms;
    int32_t sizeof_model;
    int32_t sizeof_joint_table; /* symgen_joint_table_t (SYMGEN_STRUCT_JOINT_TABLE) */
    int32_t alignof_joint_table; /* alignment of a symgen_joint_table_t buffer */
    int32_t max_ee;             /* SYMGEN_MAX_EE, most end effectors */
} symgen_build_info_t;

/* SYMGEN_ERR_NULL or SYMGEN_OK (*info written). */
symgen_status_t symgen_build_info(symgen_build_info_t *info);

/* SYMGEN_OK when the file that calls it was compiled with the runtime's sizes and precision
 * (the same -DSYMGEN_MAX_N, _M, _EE and SYMGEN_USE_FLOAT: its planner, config, step info,
 * playback, terms and model structs are the runtime's size), else SYMGEN_ERR_RANGE: the
 * runtime would read and write that file's structs out of bounds. A model of other sizes is
 * refused by the runtime itself (symgen_model_t.abi); the runtime cannot see the size of a
 * caller's struct, so call this once at start-up from each file that holds symgen structs. */
static inline symgen_status_t symgen_build_matches(void)
{
    symgen_build_info_t bi;
    if (symgen_build_info(&bi) != SYMGEN_OK) {
        return SYMGEN_ERR_RANGE;
    }
    return ((bi.sizeof_real == (int32_t)sizeof(symgen_real)) && (bi.max_n == SYMGEN_MAX_N)
            && (bi.max_m == SYMGEN_MAX_M) && (bi.max_ee == SYMGEN_MAX_EE)
            && (bi.sizeof_planner == (int32_t)sizeof(symgen_planner_t))
            && (bi.sizeof_config == (int32_t)sizeof(symgen_config_t))
            && (bi.sizeof_step_info == (int32_t)sizeof(symgen_step_info_t))
            && (bi.sizeof_playback == (int32_t)sizeof(symgen_playback_t))
            && (bi.sizeof_terms == (int32_t)sizeof(symgen_terms_t))
            && (bi.sizeof_model == (int32_t)sizeof(symgen_model_t))
            && (bi.sizeof_joint_table == (int32_t)sizeof(symgen_joint_table_t)))
               ? SYMGEN_OK : SYMGEN_ERR_RANGE;
}

/* The mode (task) table. Row order of A and b: base rows first (when present), then for
 * each end effector e = 0, 1, ... its position rows, then its orientation rows. ee_tasks
 * holds two bits per end effector: SYMGEN_TASK_EE_POSITION << (2 e) selects J_g rows
 * 6e..6e+2, SYMGEN_TASK_EE_ORIENTATION << (2 e) rows 6e+3..6e+5 (the single-end-effector
 * bits are those of e = 0). */
#define SYMGEN_TASK_EE_POSITION    1   /* bit: end-effector linear velocity rows (J_g rows 0-2) */
#define SYMGEN_TASK_EE_ORIENTATION 2   /* bit: end-effector angular velocity rows (J_g rows 3-5) */
#define SYMGEN_TASK_EE(e, bits) ((bits) << (2 * (e))) /* the bits of end effector e */
#define SYMGEN_BASE_FREE    0          /* base attitude not constrained: no momentum rows */
#define SYMGEN_BASE_HELD    1          /* rows H qdot = 0 */
#define SYMGEN_BASE_STEERED 2          /* rows H qdot = -H_s w_0d */

typedef struct {
    int32_t id;          /* the config.mode value (1..5 paper modes, 7..9 two-end-effector
                            modes; test-only rows only in builds with -DSYMGEN_TEST_MODES) */
    const char *name;    /* "pose", "position", "orientation", "position_base",
                            "orientation_base", "pose_balance", "dual_pose", "dual_pose_held" */
    int32_t ee_tasks;    /* SYMGEN_TASK_EE(e, SYMGEN_TASK_*) bits */
    int32_t base;        /* SYMGEN_BASE_* */
    int32_t m;           /* task dimension = 3*popcount(ee_tasks) + (base != FREE ? 3 : 0); a
                            row with m > SYMGEN_MAX_M is listed but init refuses it */
} symgen_mode_info_t;

/* Number of rows of the mode table (SYMGEN_ERR_NULL or SYMGEN_OK). */
symgen_status_t symgen_mode_count(int32_t *count);
/* Row index 0..count-1 (SYMGEN_ERR_RANGE otherwise, SYMGEN_ERR_NULL). */
symgen_status_t symgen_mode_info(int32_t index, symgen_mode_info_t *info);

/* Names of the config enumerations: "constant", "adaptive", "none" for
 * SYMGEN_DAMPING_CONSTANT (1), _ADAPTIVE (2), _NONE (3); "euler", "rk4" for
 * SYMGEN_INTEGRATOR_EULER (1), _RK4 (2). SYMGEN_ERR_MODE for any other value, SYMGEN_ERR_NULL. */
symgen_status_t symgen_damping_name(int32_t damping, const char **name);
symgen_status_t symgen_integrator_name(int32_t integrator, const char **name);

/* Field tables: name, byte offset, element type and count of every field of the public
 * structs a binding fills or reads. */
#define SYMGEN_FIELD_REAL  1   /* symgen_real */
#define SYMGEN_FIELD_INT32 2   /* int32_t */
#define SYMGEN_FIELD_INT   3   /* int */
#define SYMGEN_FIELD_PTR_REAL 4 /* const symgen_real * (a data pointer, sizeof(void *) bytes): the
                                   binding stores the address of caller-owned symgen_real data */
typedef struct {
    const char *name;
    int32_t offset;
    int32_t type;
    int32_t count;
} symgen_field_t;
#define SYMGEN_STRUCT_CONFIG    1   /* symgen_config_t: mode, damping, integrator, dt, t_f, t_s, lambda, epsilon, lambda_max, feedback_gain, p_target[3 MAX_EE], R_target[9 MAX_EE], quat_base_target[4] */
#define SYMGEN_STRUCT_STEP_INFO 2   /* symgen_step_info_t: k, singular_region, least_squares, t, qdot[MAX_N], b[MAX_M], Aqdot[MAX_M], lambda, sigma, p_e[3 MAX_EE], R_e[9 MAX_EE], p_d[3 MAX_EE], R_d[9 MAX_EE] */
#define SYMGEN_STRUCT_JOINT_TABLE 3 /* symgen_joint_table_t: n, num_knots (INT32), t, theta, qdot (PTR_REAL, count 1 each) */

/* *fields = the table of struct `which`, *count its length (SYMGEN_ERR_RANGE for an
 * unknown `which`, SYMGEN_ERR_NULL). */
symgen_status_t symgen_struct_fields(int32_t which, const symgen_field_t **fields, int32_t *count);

/* ======================================================================== checks */

/* SYMGEN_OK when x[0..n-1] are all finite (n = 0: none), SYMGEN_ERR_NONFINITE when one is
 * NaN or Inf, SYMGEN_ERR_NULL for x NULL with n > 0, SYMGEN_ERR_RANGE for n < 0. The
 * generated models' dense wrappers test their inputs and outputs with it. */
symgen_status_t symgen_finite(int32_t n, const symgen_real *x);

/* ======================================================================== trig */

/* *s = sin x and *c = cos x of one angle x (rad) with one shared range reduction: about
 * the cost of one libm sin (the generated model takes cos and sin of every joint angle
 * from this function). SYMGEN_ERR_NULL for a null pointer, SYMGEN_ERR_NONFINITE for a
 * NaN/Inf x; nothing is written on either. SYMGEN_OK: *s, *c finite in [-1, 1], within
 * 1 ulp of sin x, cos x (measured by runtime_c/tests/test_trig.c), sin(-x) = -sin x and
 * cos(-x) = cos x exactly, sin 0 = 0, cos 0 = 1. |x| up to 2^20 rad (float: 1600 rad) is
 * reduced by the runtime itself, larger |x| by the libm's sin and cos. s and c must not
 * alias each other. Source: runtime_c/src/symgen_trig.c. */
symgen_status_t symgen_sincos(symgen_real x, symgen_real *s, symgen_real *c);

/* ======================================================================== rotation helpers */

/* Conversions between rotation matrices, unit quaternions, Z-Y-X Euler angles and
 * axis-angle, for firmware that receives attitudes in another form (e.g. a target as Euler
 * angles from a telecommand). The conventions of symgen/rotations.py, against which
 * tests/runtime/test_rotation_helpers.py checks every function at many random inputs:
 *   R maps body to parent coordinates, column-major: R[i + 3 j] = R_ij;
 *   q = [w x y z], unit (an input within 1e-6 of unit is normalised first);
 *   euler = [alpha beta gamma] in rad: R = Rz(alpha) Ry(beta) Rx(gamma).
 * Every function: SYMGEN_ERR_NULL for a null pointer, SYMGEN_ERR_NONFINITE for NaN/Inf
 * in an input, SYMGEN_ERR_RANGE as stated. SYMGEN_OK means the output is finite and in its
 * domain: a rotation (|R^T R - I| <= 1e-6 entry-wise, det R > 0), a unit quaternion
 * (| |q| - 1 | <= 1e-6) with w >= 0, alpha and gamma in [-pi, pi], beta in [-pi/2, pi/2]
 * (pi as rounded to symgen_real: in float up to 3.14159274f, (float)pi, just above pi).
 * The output is written only on SYMGEN_OK (and after every input was read: it may alias
 * an input). Source: runtime_c/src/symgen_rotation.c. */

/* R = Rz(alpha) Ry(beta) Rx(gamma); any finite angles. */
symgen_status_t symgen_rot_euler_zyx_to_matrix(const symgen_real euler[3], symgen_real R[9]);
/* The Z-Y-X angles of R: beta = atan2(-R_20, hypot(R_00, R_10)), alpha = atan2(R_10, R_00),
 * gamma = atan2(R_21, R_22) (at beta = +-pi/2 the split between alpha and gamma is that
 * formula's). SYMGEN_ERR_RANGE unless R is a rotation (within 1e-6). */
symgen_status_t symgen_rot_matrix_to_euler_zyx(const symgen_real R[9], symgen_real euler[3]);
/* R(q / |q|). SYMGEN_ERR_RANGE unless | |q| - 1 | <= 1e-6. */
symgen_status_t symgen_rot_quat_to_matrix(const symgen_real q[4], symgen_real R[9]);
/* The unit quaternion with w >= 0 of R (Shepperd's method). SYMGEN_ERR_RANGE unless R is
 * a rotation (within 1e-6). */
symgen_status_t symgen_rot_matrix_to_quat(const symgen_real R[9], symgen_real q[4]);
/* symgen_rot_matrix_to_quat(symgen_rot_euler_zyx_to_matrix(euler)). */
symgen_status_t symgen_rot_euler_zyx_to_quat(const symgen_real euler[3], symgen_real q[4]);
/* symgen_rot_matrix_to_euler_zyx(symgen_rot_quat_to_matrix(q)); SYMGEN_ERR_RANGE as there. */
symgen_status_t symgen_rot_quat_to_euler_zyx(const symgen_real q[4], symgen_real euler[3]);
/* Rodrigues: the rotation by `angle` (rad, finite) about `axis` (normalised first).
 * SYMGEN_ERR_RANGE unless | |axis| - 1 | <= 1e-6. */
symgen_status_t symgen_rot_axis_angle_to_matrix(const symgen_real axis[3], symgen_real angle, symgen_real R[9]);

#ifdef __cplusplus
}
#endif

#endif /* SYMGEN_H */
