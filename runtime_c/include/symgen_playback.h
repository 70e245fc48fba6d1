/* Playback of an optimized joint trajectory (symgen optimize, symgen/nlp/).
 *
 * The trajectory is a joint table: knots t_j (strictly increasing), theta_j and qdot_j.
 * Between knots the joints follow the cubic Hermite interpolant of (theta, qdot), which
 * reproduces the optimizer's piecewise-quadratic theta(t) exactly. Every control period dt
 * the base quaternion is integrated from w_0 = J_lm_w(q, theta(t)) qdot(t) (inertial frame,
 * the increment multiplied on the left) with the planner's update (docs/planner.md step 9):
 *   SYMGEN_INTEGRATOR_EULER: q_{k+1} = normalise(exp(w_0(t_k, q_k) dt / 2) * q_k);
 *   SYMGEN_INTEGRATOR_RK4:   classic RK4 on q with stages at t, t + dt/2, t + dt/2, t + dt,
 *                            normalised at the end.
 * symgen/nlp/verify.py is the Python reference of exactly this (symgen/nlp/playback.py
 * compares the two).
 *
 * Usage:
 *   symgen_joint_table_t table = {n, num_knots, t, theta, qdot};   caller-owned arrays
 *   symgen_playback_t pb;                                          caller-owned state
 *   st = symgen_playback_init(&pb, &<robot>_model, &table, quat0, dt, SYMGEN_INTEGRATOR_RK4);
 *   while ((st = symgen_playback_step(&pb)) == SYMGEN_OK) { read pb.theta, pb.qdot, pb.quat }
 *   st == SYMGEN_ERR_DONE after the last of pb.n_steps steps.
 *
 * No allocation, printing or global state; loops are bounded by SYMGEN_MAX_N, the knot
 * count (at most SYMGEN_PLAYBACK_MAX_KNOTS) and a 32-step bisection. The model and the
 * table's arrays must outlive the playback. Outputs are written only on SYMGEN_OK. */
#ifndef SYMGEN_PLAYBACK_H
#define SYMGEN_PLAYBACK_H

#include <stddef.h>
#include <stdint.h>

#include "symgen_config.h"
#include "symgen_model.h"
#include "symgen_planner.h" /* SYMGEN_INTEGRATOR_*, SYMGEN_DT_MULTIPLE_RTOL, SYMGEN_MAX_STEPS */
#include "symgen_status.h"

/* Largest number of knots of a joint table (the bisection needs at most 32 halvings). */
#ifndef SYMGEN_PLAYBACK_MAX_KNOTS
#define SYMGEN_PLAYBACK_MAX_KNOTS 1000000L
#endif
#if (SYMGEN_PLAYBACK_MAX_KNOTS < 2) || (SYMGEN_PLAYBACK_MAX_KNOTS > 1000000000L)
#error "SYMGEN_PLAYBACK_MAX_KNOTS must be in 2..1e9"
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
 * multiple of dt (relative SYMGEN_DT_MULTIPLE_RTOL) or more than SYMGEN_MAX_STEPS steps;
 * SYMGEN_ERR_MODEL if the model fails at the start state. quat0 is kept as given.
 * On failure *pb is not modified. */
symgen_status_t symgen_playback_init(symgen_playback_t *pb, const symgen_model_t *model,
                                     const symgen_joint_table_t *table, const symgen_real quat0[4],
                                     symgen_real dt, int integrator);

/* One control period: SYMGEN_OK advances (t, theta, qdot, quat, w0, k) to step k + 1.
 * SYMGEN_ERR_DONE when k = n_steps; SYMGEN_ERR_RANGE for an uninitialised playback;
 * SYMGEN_ERR_MODEL if a model evaluation fails; SYMGEN_ERR_RATE_LIMIT if an interpolated
 * rate (at any RK4 stage or the new state) exceeds the model's rate limit;
 * SYMGEN_ERR_JOINT_LIMIT if the new theta leaves [lower, upper]; SYMGEN_ERR_NONFINITE for
 * a NaN/Inf result. On any failure the state is unchanged. */
symgen_status_t symgen_playback_step(symgen_playback_t *pb);

/* Copy the state out; any output may be NULL to skip it (but not all of them). */
symgen_status_t symgen_playback_get_state(const symgen_playback_t *pb, symgen_real *t, symgen_real *theta,
                                          symgen_real *qdot, symgen_real quat[4], int32_t *k);

/* sizeof(symgen_playback_t) and sizeof(symgen_joint_table_t) of this build, for bindings. */
size_t symgen_sizeof_playback(void);
size_t symgen_sizeof_joint_table(void);

#endif /* SYMGEN_PLAYBACK_H */
