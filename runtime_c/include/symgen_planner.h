/* The velocity-level Cartesian path planner (docs/planner.md "One planner step").
 *
 * Usage:
 *   symgen_planner_t planner;              caller-owned, no allocation anywhere
 *   symgen_config_t config = {...};
 *   st = symgen_planner_init(&planner, &<robot>_model, &config, theta0, quat0);
 *   while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) { ... }
 *   st == SYMGEN_ERR_DONE after the last of symgen_planner_steps_total() steps.
 *
 * The state (theta, quat, k) may be read directly from the struct or copied out with
 * symgen_planner_get_state(); it must not be written except through these functions.
 * Functions never allocate, print or keep global state. The model must outlive the planner.
 *
 * Memory (OSQP-style workspace): everything a step computes (the model terms, which the
 * model writes in place, the task matrix, A A^T and its factor, the path at the stage
 * time, the RK4 stage rates) lives in planner->scratch, inside the caller-owned struct, so
 * the stack holds only a few scalars and small vectors per call. Stack of one
 * symgen_planner_step, measured by `make -C target` (target/BENCHMARKS-target.md: the
 * five paper scenarios, bytes below the caller, the generated xu2008 model and libm
 * included; static = worst case from -fstack-usage along the call graph, measured = stack
 * painting over all 10,000 steps):
 *   Cortex-M4F, float, SYMGEN_MAX_N 6:   1,656 B static, 1,220 B measured
 *     (symgen_planner_step 184 + stage_rates 136 + model glue 64 + CasADi code 800 +
 *      cosf argument reduction 472, the last never reached by the paper angles);
 *   Cortex-M7, double, SYMGEN_MAX_N 6:   2,932 B static, 2,244 B measured.
 * sizeof(symgen_planner_t) there: 1,536 B (M4 float) and 3,048 B (M7 double), of which
 * the scratch area is 1,244 B and 2,488 B (symgen_sizeof_planner(),
 * symgen_sizeof_planner_scratch()). Other builds: the frames scale with sizeof(symgen_real),
 * the scratch area with SYMGEN_MAX_N. symgen_planner_init, called once, keeps one
 * symgen_terms_t on its stack (it must not touch *planner before everything is validated):
 * 1,912 B static on the M4, 3,540 B on the M7. A step writes the scratch area, so one
 * planner must not be stepped from two contexts at once; different planners are
 * independent. */
#ifndef SYMGEN_PLANNER_H
#define SYMGEN_PLANNER_H

#include <stdint.h>

#include "symgen_config.h"
#include "symgen_dls.h"
#include "symgen_model.h"
#include "symgen_status.h"

/* Integrators (the zero value is deliberately invalid). */
#define SYMGEN_INTEGRATOR_EULER 1 /* eq. (16) */
#define SYMGEN_INTEGRATOR_RK4 2

/* Modes (docs/planner.md table): 1 pose, 2 position (base still), 3 orientation (base
 * still), 4 position (base steered), 5 orientation (base steered). */
#define SYMGEN_MODE_POSE 1
#define SYMGEN_MODE_POSITION 2
#define SYMGEN_MODE_ORIENTATION 3
#define SYMGEN_MODE_POSITION_BASE 4
#define SYMGEN_MODE_ORIENTATION_BASE 5

/* Largest number of steps of one run (t_f / dt). */
#define SYMGEN_MAX_STEPS 2000000000L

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

typedef struct {
    int mode;                        /* 1..5 */
    int damping;                     /* SYMGEN_DAMPING_* */
    int integrator;                  /* SYMGEN_INTEGRATOR_* */
    symgen_real dt;                  /* control period, s, > 0 */
    symgen_real t_f;                 /* total time, s, a whole multiple of dt */
    symgen_real t_s;                 /* blend time, 0 < t_s <= t_f / 2 */
    symgen_real lambda;              /* constant damping, 0 <= lambda < 1 */
    symgen_real epsilon;             /* singular-region threshold on sigma, > 0 */
    symgen_real lambda_max;          /* adaptive ceiling, 0 <= . < 1 (> 0 if adaptive) */
    symgen_real feedback_gain;       /* closed-loop gain K, 1/s, >= 0 (0: open loop) */
    symgen_real p_target[3];         /* absolute end-effector target position */
    symgen_real R_target[9];         /* end-effector target rotation, column-major */
    symgen_real quat_base_target[4]; /* base target attitude [w x y z] (modes 4, 5; always
                                        validated: pass quat0 when unused) */
} symgen_config_t;

/* The per-step workspace inside symgen_planner_t (see "Memory" above). Its contents are
 * undefined between calls: nothing may read or write it but the planner, and a failed
 * step may leave anything in it. */
typedef struct {
    symgen_terms_t terms;               /* step terms at the stage state (model output) */
    symgen_real A[6 * SYMGEN_MAX_N];    /* task matrix, modes 2-5 (mode 1 uses terms.Jg) */
    symgen_dls_work_t dls;              /* A A^T, its Cholesky factor, M_c^-1 b */
    symgen_dls_report_t rep;            /* lambda, sigma, flag of the last stage */
    symgen_real p_d[3];                 /* the path at the stage time */
    symgen_real R_d[9];
    symgen_real v_d[3];
    symgen_real w_d[3];
    symgen_real w0_d[3];
    symgen_real b[6];                   /* task velocity of the last stage */
    symgen_real Aqdot[6];               /* A qdot of the last stage */
    symgen_real w0[3];                  /* base angular velocity of the last stage */
    symgen_real qdot[4][SYMGEN_MAX_N];  /* joint rates of the stages (Euler: [0] only) */
    symgen_real kq[4][4];               /* quaternion rates of the RK4 stages */
    symgen_real theta[SYMGEN_MAX_N];    /* stage state, then the next state */
    symgen_real quat[4];
} symgen_planner_scratch_t;

typedef struct {
    uint32_t magic;                  /* set by a successful init */
    int32_t n;                       /* joints (= model->n) */
    int32_t k;                       /* steps taken; t_k = k dt */
    int32_t n_steps;                 /* N = round(t_f / dt) */
    const symgen_model_t *model;
    symgen_config_t config;
    /* state */
    symgen_real theta[SYMGEN_MAX_N];
    symgen_real quat[4];
    /* the path, set up at init */
    symgen_real p0[3];               /* p_e at the start */
    symgen_real d[3];                /* p_target - p0 */
    symgen_real R0e[9];              /* R_e at the start */
    symgen_real u_e[3];              /* axis-angle of R_target R0e^T */
    symgen_real phi_e;
    symgen_real R0b[9];              /* R(quat0) */
    symgen_real u_b[3];              /* axis-angle of R(quat_base_target) R0b^T */
    symgen_real phi_b;
    /* workspace (last, so that everything above is the planner's state and path) */
    symgen_planner_scratch_t scratch;
} symgen_planner_t;

/* Diagnostics of one step (or of the current state, symgen_planner_observe). */
typedef struct {
    int32_t k;                       /* step index of the state this row describes */
    int32_t singular_region;         /* sigma < epsilon */
    symgen_real t;                   /* t_k = k dt */
    symgen_real qdot[SYMGEN_MAX_N];  /* joint rates (RK4: stage 1) */
    symgen_real b[6];                /* desired task velocity */
    symgen_real Aqdot[6];            /* achieved task velocity A qdot */
    symgen_real lambda;              /* damping used */
    symgen_real sigma;               /* smallest-singular-value estimate of A */
    symgen_real p_e[3];              /* end-effector pose at the state before the step */
    symgen_real R_e[9];
    symgen_real p_d[3];              /* desired pose on the path at t */
    symgen_real R_d[9];
} symgen_step_info_t;

/* Validate everything and set up the path. Checks, in this order: NULL pointers
 * (SYMGEN_ERR_NULL, including the model's eval_terms and limit arrays); model n outside
 * 1..SYMGEN_MAX_N (SYMGEN_ERR_RANGE); mode, damping, integrator (SYMGEN_ERR_MODE); NaN/Inf
 * in the config, theta0, quat0 or the model's limits (SYMGEN_ERR_NONFINITE); ranges
 * (SYMGEN_ERR_RANGE: lower >= upper, rate_limit <= 0, dt <= 0, t_f <= 0,
 * t_s outside (0, t_f/2], t_f not a whole multiple of dt, more than SYMGEN_MAX_STEPS
 * steps, lambda or lambda_max outside [0, 1), lambda_max = 0 with adaptive damping,
 * epsilon <= 0, feedback_gain < 0, | |quat0| - 1 | or | |quat_base_target| - 1 | > 1e-6,
 * R_target not a rotation within 1e-6, theta0 outside [lower, upper]); then one model
 * evaluation at the start (SYMGEN_ERR_MODEL if it fails or returns NaN/Inf).
 * theta0 holds model->n values; quat0 is kept as given (not renormalised).
 * On failure *planner is not modified (not even its scratch area); on success the scratch
 * area is zeroed. */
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
 * v_d, w_d (end effector) and w_0d (base). Any output may be NULL to skip it. */
symgen_status_t symgen_planner_path(const symgen_planner_t *planner, symgen_real t,
                                    symgen_real p_d[3], symgen_real R_d[9], symgen_real v_d[3],
                                    symgen_real w_d[3], symgen_real w0_d[3]);

/* One validated model evaluation: SYMGEN_ERR_NULL, SYMGEN_ERR_RANGE (model n),
 * SYMGEN_ERR_NONFINITE (quat, theta), SYMGEN_ERR_MODEL (eval_terms returned nonzero or
 * a NaN/Inf term). *terms is written only on SYMGEN_OK. */
symgen_status_t symgen_model_eval(const symgen_model_t *model, const symgen_real quat[4],
                                  const symgen_real *theta, symgen_terms_t *terms);

#endif /* SYMGEN_PLANNER_H */
