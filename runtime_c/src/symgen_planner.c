/* The velocity-level planner: see symgen.h and docs/planner.md.
 *
 * Validation happens once, at the public functions; the step then runs the kernels of
 * internal.h on validated data, in the workspace planner->scratch. Inside a step the
 * checks sit where a value can first become non-finite and is an output: the state an RK4
 * stage starts from, the poses p_e, R_e (info), the rates (qdot, A qdot, w0) and the new
 * state. A non-finite term the step reads (J_g, H, H_s, J_lm,w) or a non-finite b reaches
 * the rates (the factor refuses a non-finite row of A; a non-finite b makes qdot
 * non-finite), so those are not tested on the way: on a failure, stage_failure gives it
 * the status of docs/planner.md (model output first, then b), as before. */
#include "internal.h"

#include <stddef.h>


#define SYMGEN_PLANNER_MAGIC 0x53475031UL /* "SGP1" */

/* How far one evaluation of steps 1-8 got (what of the scratch is valid for the info). */
#define PROGRESS_NONE 0   /* nothing */
#define PROGRESS_POSE 1   /* model evaluated: terms.p_e, terms.R_e */
#define PROGRESS_REPORT 2 /* solve attempted: rep */
#define PROGRESS_RATES 3  /* solved: qdot, b, Aqdot, w0 */

/* ---- small local helpers (inputs already validated) ---- */

/* dst = the used part of src (the first n columns, the first k end-effector blocks), the
 * rest of dst 0: entry by entry, so that only what the model wrote is read (a struct copy
 * would read the unused tails, and compiles to a memcpy of the whole SYMGEN_MAX-sized
 * struct, which a small libc runs byte by byte). */
static void copy_terms(const symgen_terms_t *src, int n, int k, symgen_terms_t *dst)
{
    symgen_k_copy(9, src->Hs, dst->Hs);
    symgen_k_copy(3 * n, src->H, dst->H);
    symgen_k_zero(3 * (SYMGEN_MAX_N - n), &dst->H[3 * n]);
    symgen_k_copy(6 * k * n, src->Jg, dst->Jg);
    symgen_k_zero(6 * (SYMGEN_MAX_EE * SYMGEN_MAX_N - k * n), &dst->Jg[6 * k * n]);
    symgen_k_copy(3 * n, src->Jlm_w, dst->Jlm_w);
    symgen_k_zero(3 * (SYMGEN_MAX_N - n), &dst->Jlm_w[3 * n]);
    symgen_k_copy(3 * k, src->p_e, dst->p_e);
    symgen_k_zero(3 * (SYMGEN_MAX_EE - k), &dst->p_e[3 * k]);
    symgen_k_copy(9 * k, src->R_e, dst->R_e);
    symgen_k_zero(9 * (SYMGEN_MAX_EE - k), &dst->R_e[9 * k]);
    symgen_k_copy(3, src->r_0, dst->r_0);
}

static void zero_info(symgen_step_info_t *info)
{
    info->k = 0;
    info->singular_region = 0;
    info->least_squares = 0;
    info->t = SYMGEN_R(0.0);
    symgen_k_zero(SYMGEN_MAX_N, info->qdot);
    symgen_k_zero(SYMGEN_MAX_M, info->b);
    symgen_k_zero(SYMGEN_MAX_M, info->Aqdot);
    info->lambda = SYMGEN_R(0.0);
    info->sigma = SYMGEN_R(0.0);
    symgen_k_zero(3 * SYMGEN_MAX_EE, info->p_e);
    symgen_k_zero(9 * SYMGEN_MAX_EE, info->R_e);
    symgen_k_zero(3 * SYMGEN_MAX_EE, info->p_d);
    symgen_k_zero(9 * SYMGEN_MAX_EE, info->R_d);
}

/* The row of a mode of the table this build can run on a model with k end effectors (m
 * within SYMGEN_MAX_M, no task bit of an end effector e >= k; k in 1..SYMGEN_MAX_EE <= 8),
 * NULL for any other mode. */
static const symgen_mode_info_t *mode_row(int mode, int k)
{
    const symgen_mode_info_t *row = symgen_i_mode(mode);
    if ((row != NULL) && (row->m >= 1) && (row->m <= SYMGEN_MAX_M) && (row->ee_tasks >= 0)
        && ((row->ee_tasks >> (2 * k)) == 0)) {
        return row;
    }
    return NULL;
}

static int valid_mode(int mode, int k)
{
    return mode_row(mode, k) != NULL;
}

/* The number of end effectors of a validated planner or model: a constant 1 in the default
 * build (SYMGEN_MAX_EE = 1, where a valid k is 1), so that its loops compile as the
 * single-end-effector code they are. */
#define EE_K(k) ((SYMGEN_MAX_EE == 1) ? 1 : (int)(k))

/* A model's k in 1..SYMGEN_MAX_EE. */
static int valid_k(int k)
{
    return (k >= 1) && (k <= SYMGEN_MAX_EE);
}

static int valid_damping(int damping)
{
    return (damping == SYMGEN_DAMPING_CONSTANT) || (damping == SYMGEN_DAMPING_ADAPTIVE)
        || (damping == SYMGEN_DAMPING_NONE);
}

/* A planner that went through a successful init (and was not scribbled over); *row (when
 * row != NULL) receives its mode's row of the table on SYMGEN_OK. */
static symgen_status_t check_planner_row(const symgen_planner_t *pl, const symgen_mode_info_t **row)
{
    const symgen_mode_info_t *r;
    if ((pl->magic != (uint32_t)SYMGEN_PLANNER_MAGIC) || (pl->model == NULL)
        || (pl->model->eval_terms == NULL) || (pl->n < 1) || (pl->n > SYMGEN_MAX_N)
        || (pl->n != pl->model->n) || !valid_k(pl->n_ee) || (pl->n_ee != pl->model->k)
        || (pl->n_steps < 1) || (pl->k < 0) || (pl->k > pl->n_steps)) {
        return SYMGEN_ERR_RANGE;
    }
    r = mode_row(pl->config.mode, pl->n_ee);
    if ((r == NULL) || (pl->dls < -1) || (pl->dls >= pl->model->n_dls)
        || ((pl->dls >= 0) && (pl->model->dls[pl->dls].m != (int)r->m))) {
        return SYMGEN_ERR_RANGE;
    }
    if (row != NULL) {
        *row = r;
    }
    return SYMGEN_OK;
}

static symgen_status_t check_planner(const symgen_planner_t *pl)
{
    return check_planner_row(pl, NULL);
}

/* The entry check of the functions that take a planner and one output: SYMGEN_ERR_NULL when
 * either pointer is NULL, else check_planner_row (row may be NULL). */
static symgen_status_t check_call(const symgen_planner_t *pl, const void *out,
                                  const symgen_mode_info_t **row)
{
    if ((pl == NULL) || (out == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    return check_planner_row(pl, row);
}

/* ---- the model ---- */

/* Every term (its first n columns, its first k end-effector blocks) finite, as
 * docs/planner.md step 1 and the public symgen_model_eval require (r_0, and H, H_s in the
 * modes that do not use them, included): one sum over all of them, entry tests only if
 * that sum is not finite. */
static int terms_all_finite(const symgen_terms_t *t, int n, int k)
{
    symgen_real s = symgen_k_sum(9, t->Hs, SYMGEN_R(0.0));
    s = symgen_k_sum(3 * n, t->H, s);
    s = symgen_k_sum(6 * k * n, t->Jg, s);
    s = symgen_k_sum(3 * n, t->Jlm_w, s);
    s = symgen_k_sum(3 * k, t->p_e, s);
    s = symgen_k_sum(9 * k, t->R_e, s);
    s = symgen_k_sum(3, t->r_0, s);
    if (SYMGEN_IS_FINITE(s)) {
        return 1;
    }
    return symgen_k_finite(9, t->Hs) && symgen_k_finite(3 * n, t->H)
        && symgen_k_finite(6 * k * n, t->Jg) && symgen_k_finite(3 * n, t->Jlm_w)
        && symgen_k_finite(3 * k, t->p_e) && symgen_k_finite(9 * k, t->R_e)
        && symgen_k_finite(3, t->r_0);
}

symgen_status_t symgen_model_eval(const symgen_model_t *model, const symgen_real quat[4],
                                  const symgen_real *theta, symgen_terms_t *terms)
{
    symgen_terms_t t;
    int n;
    if ((model == NULL) || (quat == NULL) || (theta == NULL) || (terms == NULL)
        || (model->eval_terms == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (model->abi != SYMGEN_ABI) { /* compiled with other sizes: its terms are not ours */
        return SYMGEN_ERR_MODEL;
    }
    n = model->n;
    if ((n < 1) || (n > SYMGEN_MAX_N) || !valid_k(model->k)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_finite(4, quat) || !symgen_k_finite(n, theta)) {
        return SYMGEN_ERR_NONFINITE;
    }
    /* into a local (terms untouched on a failure); the model writes every used entry */
    if (model->eval_terms(quat, theta, &t) != 0) {
        return SYMGEN_ERR_MODEL;
    }
    if (!terms_all_finite(&t, n, EE_K(model->k))) {
        return SYMGEN_ERR_MODEL;
    }
    copy_terms(&t, n, EE_K(model->k), terms);
    return SYMGEN_OK;
}

/* ---- the path ---- */

/* p_d, R_d, v_d, w_d (the k = pl->n_ee end-effector paths: 3, 9, 3, 3 values each) and
 * w0_d at a finite t. Init refuses set-ups whose peak path velocities overflow; these
 * checks hold whatever the data: SYMGEN_ERR_NONFINITE when an angle s(t) phi_e or an
 * output is not finite. Outputs are then partly written. (R_d is Rot(u_e, s phi_e) R0e from
 * the terms P_e, Q_e that init forms with the unit axis u_e its symgen_axis_angle returns,
 * so no per-step test of |u_e| is needed.) */
static symgen_status_t path_at(const symgen_planner_t *pl, symgen_real t, symgen_real *p_d,
                               symgen_real *R_d, symgen_real *v_d, symgen_real *w_d,
                               symgen_real w0_d[3])
{
    const int k = EE_K(pl->n_ee);
    symgen_real s;
    symgen_real sdot;
    symgen_real chk;
    int i;
    int e;
    symgen_k_profile(pl->config.t_f, pl->config.t_s, t, &s, &sdot);
    for (i = 0; i < 3; ++i) {
        w0_d[i] = (pl->u_b[i] * pl->phi_b) * sdot;
    }
    for (e = 0; e < k; ++e) {
        const int o = 3 * e;
        symgen_real angle;
        for (i = 0; i < 3; ++i) {
            p_d[o + i] = pl->p0[o + i] + s * pl->d[o + i];
            v_d[o + i] = sdot * pl->d[o + i];
            w_d[o + i] = (pl->u_e[o + i] * pl->phi_e[e]) * sdot;
        }
        angle = s * pl->phi_e[e];
        if (!SYMGEN_IS_FINITE(angle)) {
            return SYMGEN_ERR_NONFINITE;
        }
        /* Rot(u_e, angle) R0e from the terms formed at init (u_e unit there) */
        symgen_k_rot_path(&pl->R0e[9 * e], &pl->P_e[9 * e], &pl->Q_e[9 * e], angle, &R_d[9 * e]);
    }
    /* every output finite: one sum, the per-array tests only when it is not */
    chk = symgen_k_sum(9 * k, R_d, symgen_k_sum(3 * k, p_d, SYMGEN_R(0.0)));
    chk = symgen_k_sum(3 * k, v_d, symgen_k_sum(3 * k, w_d, symgen_k_sum(3, w0_d, chk)));
    if (SYMGEN_IS_FINITE(chk)) {
        return SYMGEN_OK;
    }
    return (symgen_k_finite(9 * k, R_d) && symgen_k_finite(3 * k, p_d) && symgen_k_finite(3 * k, v_d)
            && symgen_k_finite(3 * k, w_d) && symgen_k_finite(3, w0_d)) ? SYMGEN_OK : SYMGEN_ERR_NONFINITE;
}

/* The path at t into the scratch area (what stage_rates reads). */
static symgen_status_t path_to_scratch(symgen_planner_t *pl, symgen_real t)
{
    symgen_planner_scratch_t *sc = &pl->scratch;
    return path_at(pl, t, sc->p_d, sc->R_d, sc->v_d, sc->w_d, sc->w0_d);
}

symgen_status_t symgen_planner_path(const symgen_planner_t *planner, symgen_real t,
                                    symgen_real *p_d, symgen_real *R_d, symgen_real *v_d,
                                    symgen_real *w_d, symgen_real w0_d[3])
{
    symgen_real pd[3 * SYMGEN_MAX_EE];
    symgen_real Rd[9 * SYMGEN_MAX_EE];
    symgen_real vd[3 * SYMGEN_MAX_EE];
    symgen_real wd[3 * SYMGEN_MAX_EE];
    symgen_real w0d[3];
    symgen_status_t st;
    int k;
    if ((planner == NULL)
        || ((p_d == NULL) && (R_d == NULL) && (v_d == NULL) && (w_d == NULL) && (w0_d == NULL))) {
        return SYMGEN_ERR_NULL;
    }
    st = check_planner(planner);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!SYMGEN_IS_FINITE(t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = path_at(planner, t, pd, Rd, vd, wd, w0d);
    if (st != SYMGEN_OK) {
        return st;
    }
    k = EE_K(planner->n_ee);
    if (p_d != NULL) {
        symgen_k_copy(3 * k, pd, p_d);
    }
    if (R_d != NULL) {
        symgen_k_copy(9 * k, Rd, R_d);
    }
    if (v_d != NULL) {
        symgen_k_copy(3 * k, vd, v_d);
    }
    if (w_d != NULL) {
        symgen_k_copy(3 * k, wd, w_d);
    }
    if (w0_d != NULL) {
        symgen_k_copy(3, w0d, w0_d);
    }
    return SYMGEN_OK;
}

/* ---- steps 1-8 at one (quat, theta) and the path in the scratch area ---- */

/* The end-effector rows of e's task bits into b (from row `row`): position v_d + K e_p,
 * e_p = p_d - p_e; orientation w_d + K e_o, e_o = 1/2 sum_j R_e[:, j] x R_d[:, j] (the
 * errors are not computed when K = 0). Returns the next row. */
static int ee_rows(const symgen_planner_scratch_t *sc, const symgen_real *p_d, const symgen_real *R_d,
                   int e, int bits, symgen_real K, symgen_real *b, int row)
{
    const symgen_terms_t *T = &sc->terms;
    const int o = 3 * e;
    int i;
    if ((bits & SYMGEN_TASK_EE_POSITION) != 0) {
        for (i = 0; i < 3; ++i) {
            b[row + i] = (K > SYMGEN_R(0.0)) ? (sc->v_d[o + i] + K * (p_d[o + i] - T->p_e[o + i]))
                                             : sc->v_d[o + i];
        }
        row += 3;
    }
    if ((bits & SYMGEN_TASK_EE_ORIENTATION) != 0) {
        symgen_real e_o[3] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
        if (K > SYMGEN_R(0.0)) {
            int j;
            for (j = 0; j < 3; ++j) {
                const symgen_real *a = &T->R_e[9 * e + 3 * j];
                const symgen_real *r = &R_d[9 * e + 3 * j];
                e_o[0] += a[1] * r[2] - a[2] * r[1];
                e_o[1] += a[2] * r[0] - a[0] * r[2];
                e_o[2] += a[0] * r[1] - a[1] * r[0];
            }
        }
        for (i = 0; i < 3; ++i) {
            b[row + i] = (K > SYMGEN_R(0.0)) ? (sc->w_d[o + i] + K * (SYMGEN_R(0.5) * e_o[i])) : sc->w_d[o + i];
        }
        row += 3;
    }
    return row;
}

/* The status of a stage that failed with st once the model had run (docs/planner.md: a
 * non-finite term is SYMGEN_ERR_MODEL, then a non-finite b SYMGEN_ERR_NONFINITE, otherwise
 * st), and how far it got for the info (what the checks on the way reported before). */
static symgen_status_t stage_failure(const symgen_planner_scratch_t *sc, const symgen_real *b, int n,
                                     int k, int m, symgen_status_t st, int *progress)
{
    if (!terms_all_finite(&sc->terms, n, k)) {
        *progress = PROGRESS_NONE;
        return SYMGEN_ERR_MODEL;
    }
    if (!symgen_k_finite(m, b)) {
        *progress = PROGRESS_POSE;
        return SYMGEN_ERR_NONFINITE;
    }
    return st;
}

/* Where a stage reads its path at the stage's time (p_d, R_d; v_d, w_d, w0_d are in the
 * scratch area) and writes its joint rates (n), task velocity b and A qdot (m each): for the
 * first stage the caller's info itself (nothing to copy), for RK4's stages 2-4 the scratch
 * area. */
typedef struct {
    const symgen_real *p_d;
    const symgen_real *R_d;
    symgen_real *qdot;
    symgen_real *b;
    symgen_real *Aqdot;
} stage_io_t;

/* One stage at (quat, theta): the results go to *io and to the scratch area (terms, rep,
 * A, w0). *progress tells how far it got. */
static symgen_status_t stage_rates(symgen_planner_t *pl, const symgen_mode_info_t *mode,
                                   const symgen_real quat[4], const symgen_real *theta,
                                   const stage_io_t *io, int *progress)
{
    symgen_planner_scratch_t *sc = &pl->scratch;
    const symgen_terms_t *T = &sc->terms;
    const symgen_real K = pl->config.feedback_gain;
    const int n = pl->n;
    const int k = EE_K(pl->n_ee);
    const int m = (int)mode->m;
    /* the rows are those of J_g in its order when the mode has every end-effector task of
     * the model and a free base: then A is J_g itself (no copy) */
    const int a_is_jg = (mode->base == SYMGEN_BASE_FREE)
        && (mode->ee_tasks == (int32_t)((1u << (unsigned)(2 * k)) - 1u));
    const symgen_real *A = a_is_jg ? T->Jg : sc->A;
    symgen_real *Aw = sc->A;
    symgen_real *b = io->b;
    symgen_real *qdot = io->qdot;
    symgen_real chk;
    symgen_dls_options_t opt;
    symgen_status_t st;
    int row = 0;
    int e;
    int j;

    *progress = PROGRESS_NONE;

    /* 1. step terms, written by the model straight into the scratch area (quat, theta
     * finite: the committed state, or an RK4 stage's state checked by the caller). The
     * poses are outputs (info) and are checked here; the terms the rates are made of are
     * checked through the rates (stage_failure). */
    if (pl->model->eval_terms(quat, theta, &sc->terms) != 0) {
        return SYMGEN_ERR_MODEL;
    }
    if (!SYMGEN_IS_FINITE(symgen_k_sum(9 * k, T->R_e, symgen_k_sum(3 * k, T->p_e, SYMGEN_R(0.0))))
        && (!symgen_k_finite(3 * k, T->p_e) || !symgen_k_finite(9 * k, T->R_e))) {
        return SYMGEN_ERR_MODEL;
    }
    *progress = PROGRESS_POSE;

    /* 2. the task matrix A (m x n) and right-hand side b from the mode's row of the task
     * table: base rows first, then per end effector its position and orientation rows */
    if (mode->base != SYMGEN_BASE_FREE) {
        /* momentum rows H qdot = 0 (held) or -H_s w_0d (steered) */
        int i;
        for (i = 0; i < 3; ++i) {
            symgen_real s = SYMGEN_R(0.0);
            if (mode->base == SYMGEN_BASE_STEERED) {
                for (j = 0; j < 3; ++j) {
                    s += T->Hs[i + 3 * j] * sc->w0_d[j];
                }
                s = -s;
            }
            b[i] = s;
        }
        row = 3;
    }
    for (e = 0; e < k; ++e) {
        row = ee_rows(sc, io->p_d, io->R_d, e, (int)((mode->ee_tasks >> (2 * e)) & 3), K, b, row);
    }
    if (!a_is_jg) {
        /* A column by column: the 3 rows of H, then per end effector the 3 rows of each task
         * of J_g (leading dimension 6k), contiguous runs of 3 in both */
        const int ldj = 6 * k;
        for (j = 0; j < n; ++j) {
            symgen_real *a = &Aw[m * j];
            int r = 0;
            if (mode->base != SYMGEN_BASE_FREE) {
                a[0] = T->H[3 * j];
                a[1] = T->H[3 * j + 1];
                a[2] = T->H[3 * j + 2];
                r = 3;
            }
            for (e = 0; e < k; ++e) {
                const int bits = (int)((mode->ee_tasks >> (2 * e)) & 3);
                const symgen_real *g = &T->Jg[6 * e + ldj * j];
                if ((bits & SYMGEN_TASK_EE_POSITION) != 0) {
                    a[r] = g[0];
                    a[r + 1] = g[1];
                    a[r + 2] = g[2];
                    r += 3;
                }
                if ((bits & SYMGEN_TASK_EE_ORIENTATION) != 0) {
                    a[r] = g[3];
                    a[r + 1] = g[4];
                    a[r + 2] = g[5];
                    r += 3;
                }
            }
        }
    }

    /* 3.-7. damped least squares (a non-finite b comes out as a non-finite qdot) */
    opt.damping = pl->config.damping;
    opt.lambda = pl->config.lambda;
    opt.epsilon = pl->config.epsilon;
    opt.lambda_max = pl->config.lambda_max;
    st = symgen_k_dls(symgen_i_planner_dls(pl), m, n, A, b, &opt, &sc->dls, qdot, &sc->rep);
    if (st == SYMGEN_ERR_NONFINITE) {
        return stage_failure(sc, b, n, k, m, st, progress);
    }
    *progress = PROGRESS_REPORT;
    if (st == SYMGEN_ERR_FACTOR) {
        return stage_failure(sc, b, n, k, m, st, progress);
    }
    if (st != SYMGEN_OK) {
        return st;
    }
    /* A qdot and w0 = Jlm_w qdot, each sum in joint order from 0 (the contract). The solve's
     * check: a non-finite qdot makes A qdot non-finite (symgen_k_dls, m >= 1), so qdot is
     * tested only when the sum is not finite; non-finite, it is the solve's FACTOR. */
    symgen_k_av(m, n, A, qdot, io->Aqdot);
    symgen_k_av(3, n, T->Jlm_w, qdot, sc->w0);
    chk = symgen_k_sum(m, io->Aqdot, symgen_k_sum(3, sc->w0, SYMGEN_R(0.0)));
    if (!SYMGEN_IS_FINITE(chk)) {
        if (!symgen_k_finite(n, qdot)) {
            return stage_failure(sc, b, n, k, m, SYMGEN_ERR_FACTOR, progress);
        }
        if (!symgen_k_finite(m, io->Aqdot) || !symgen_k_finite(3, sc->w0)) {
            return stage_failure(sc, b, n, k, m, SYMGEN_ERR_NONFINITE, progress);
        }
    }
    *progress = PROGRESS_RATES;

    /* 8. rate limits */
    for (j = 0; j < n; ++j) {
        if (SYMGEN_FABS(qdot[j]) > pl->model->rate_limit[j]) {
            return SYMGEN_ERR_RATE_LIMIT;
        }
    }
    return SYMGEN_OK;
}

/* Everything of info but k, t, p_d, R_d from stage 1 (what was computed; 0 otherwise):
 * stage 1 wrote qdot, b, Aqdot into info itself, so only their unused tails are zeroed, or
 * all of them when the stage did not get that far. */
static void stage_to_info(const symgen_planner_scratch_t *sc, int n, int k, int m, int progress,
                          symgen_step_info_t *info)
{
    info->least_squares = (m > n) ? 1 : 0;
    if (progress >= PROGRESS_POSE) {
        symgen_k_copy(3 * k, sc->terms.p_e, info->p_e);
        symgen_k_zero(3 * (SYMGEN_MAX_EE - k), &info->p_e[3 * k]);
        symgen_k_copy(9 * k, sc->terms.R_e, info->R_e);
        symgen_k_zero(9 * (SYMGEN_MAX_EE - k), &info->R_e[9 * k]);
    } else {
        symgen_k_zero(3 * SYMGEN_MAX_EE, info->p_e);
        symgen_k_zero(9 * SYMGEN_MAX_EE, info->R_e);
    }
    if (progress >= PROGRESS_REPORT) {
        info->lambda = sc->rep.lambda;
        info->sigma = sc->rep.sigma;
        info->singular_region = (int32_t)sc->rep.singular_region;
    } else {
        info->lambda = SYMGEN_R(0.0);
        info->sigma = SYMGEN_R(0.0);
        info->singular_region = 0;
    }
    if (progress >= PROGRESS_RATES) {
        symgen_k_zero(SYMGEN_MAX_N - n, &info->qdot[n]);
        symgen_k_zero(SYMGEN_MAX_M - m, &info->b[m]);
        symgen_k_zero(SYMGEN_MAX_M - m, &info->Aqdot[m]);
    } else {
        symgen_k_zero(SYMGEN_MAX_N, info->qdot);
        symgen_k_zero(SYMGEN_MAX_M, info->b);
        symgen_k_zero(SYMGEN_MAX_M, info->Aqdot);
    }
}

/* ---- public API ---- */

/* dst = src field by field (so that no padding byte of dst is written from src). */
static void copy_config(symgen_config_t *dst, const symgen_config_t *src)
{
    dst->mode = src->mode;
    dst->damping = src->damping;
    dst->integrator = src->integrator;
    dst->dt = src->dt;
    dst->t_f = src->t_f;
    dst->t_s = src->t_s;
    dst->lambda = src->lambda;
    dst->epsilon = src->epsilon;
    dst->lambda_max = src->lambda_max;
    dst->feedback_gain = src->feedback_gain;
    symgen_k_copy(3 * SYMGEN_MAX_EE, src->p_target, dst->p_target);
    symgen_k_copy(9 * SYMGEN_MAX_EE, src->R_target, dst->R_target);
    symgen_k_copy(4, src->quat_base_target, dst->quat_base_target);
}

symgen_status_t symgen_planner_init(symgen_planner_t *planner, const symgen_model_t *model,
                                    const symgen_config_t *config, const symgen_real *theta0,
                                    const symgen_real quat0[4])
{
    symgen_config_t cfg;
    symgen_real th0[SYMGEN_MAX_N];
    symgen_real q0[4];
    symgen_terms_t terms;
    symgen_dls_options_t opt;
    symgen_real u_e[3 * SYMGEN_MAX_EE];
    symgen_real phi_e[SYMGEN_MAX_EE];
    symgen_real R0b[9];
    symgen_real Rfb[9];
    symgen_real u_b[3];
    symgen_real phi_b;
    symgen_real d[3 * SYMGEN_MAX_EE];
    symgen_real v;
    symgen_real ratio;
    symgen_real n_dt;
    symgen_status_t st;
    int32_t n_steps;
    int n;
    int k;
    int e;
    int i;

    if ((planner == NULL) || (model == NULL) || (config == NULL) || (theta0 == NULL)
        || (quat0 == NULL) || (model->eval_terms == NULL) || (model->lower == NULL)
        || (model->upper == NULL) || (model->rate_limit == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (model->abi != SYMGEN_ABI) { /* compiled with other sizes: its terms and kernels are not ours */
        return SYMGEN_ERR_MODEL;
    }
    n = model->n;
    k = model->k;   /* checked below; EE_K(k) once valid */
    if ((n < 1) || (n > SYMGEN_MAX_N) || !valid_k(k)) {
        return SYMGEN_ERR_RANGE;
    }
    /* the inputs are copied before anything else: they may alias the planner's own state
     * (re-initialising from planner->theta, planner->quat, &planner->config) */
    copy_config(&cfg, config);
    symgen_k_copy(n, theta0, th0);
    symgen_k_copy(4, quat0, q0);

    if (!valid_mode(cfg.mode, k) || !valid_damping(cfg.damping)
        || !symgen_k_valid_integrator(cfg.integrator)) {
        return SYMGEN_ERR_MODE;
    }
    /* the exact solve of a least-squares task (more rows than joints) would refuse every step */
    if ((cfg.damping == SYMGEN_DAMPING_NONE) && ((int)mode_row(cfg.mode, k)->m > n)) {
        return SYMGEN_ERR_MODE;
    }
    if (!SYMGEN_IS_FINITE(cfg.dt) || !SYMGEN_IS_FINITE(cfg.t_f)
        || !SYMGEN_IS_FINITE(cfg.t_s) || !SYMGEN_IS_FINITE(cfg.lambda)
        || !SYMGEN_IS_FINITE(cfg.epsilon) || !SYMGEN_IS_FINITE(cfg.lambda_max)
        || !SYMGEN_IS_FINITE(cfg.feedback_gain) || !symgen_k_finite(3 * k, cfg.p_target)
        || !symgen_k_finite(9 * k, cfg.R_target) || !symgen_k_finite(4, cfg.quat_base_target)
        || !symgen_k_finite(n, th0) || !symgen_k_finite(4, q0)) {
        return SYMGEN_ERR_NONFINITE;
    }
    st = symgen_i_model_limits(model); /* NaN/Inf limits, then their ranges */
    if (st != SYMGEN_OK) {
        return st;
    }
    st = symgen_i_model_dls(model); /* its DLS kernel table */
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!(cfg.dt > SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    st = symgen_profile_check(cfg.t_f, cfg.t_s); /* also: the profile cannot overflow */
    if (st != SYMGEN_OK) {
        return st;
    }
    ratio = cfg.t_f / cfg.dt;
    if (!(ratio < SYMGEN_R(SYMGEN_MAX_STEPS) + SYMGEN_R(0.5))) { /* round(ratio) > SYMGEN_MAX_STEPS */
        return SYMGEN_ERR_RANGE;
    }
    n_steps = (int32_t)SYMGEN_FLOOR(ratio + SYMGEN_R(0.5));
    if ((n_steps < 1) || ((long)n_steps > SYMGEN_MAX_STEPS) || ((long)n_steps > SYMGEN_RUN_MAX_STEPS)) {
        return SYMGEN_ERR_RANGE;
    }
    n_dt = (symgen_real)n_steps * cfg.dt;
    if (!(SYMGEN_FABS(n_dt - cfg.t_f) <= SYMGEN_R(SYMGEN_DT_MULTIPLE_RTOL) * cfg.t_f)) {
        return SYMGEN_ERR_RANGE;
    }
    opt.damping = cfg.damping;
    opt.lambda = cfg.lambda;
    opt.epsilon = cfg.epsilon;
    opt.lambda_max = cfg.lambda_max;
    st = symgen_dls_options_check(&opt);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!(cfg.feedback_gain >= SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    if (!symgen_k_unit_quat(q0) || !symgen_k_unit_quat(cfg.quat_base_target)) {
        return SYMGEN_ERR_RANGE;
    }
    for (e = 0; e < k; ++e) {
        st = symgen_rotation_check(&cfg.R_target[9 * e]);
        if (st != SYMGEN_OK) {
            return st;
        }
    }
    for (i = 0; i < n; ++i) {
        if ((th0[i] < model->lower[i]) || (th0[i] > model->upper[i])) {
            return SYMGEN_ERR_RANGE;
        }
    }

    /* the start pose: the model writes into this local (inputs validated above) */
    k = EE_K(k);
    if ((model->eval_terms(q0, th0, &terms) != 0) || !terms_all_finite(&terms, n, k)) {
        return SYMGEN_ERR_MODEL;
    }
    for (e = 0; e < k; ++e) { /* the start orientations are rotations (the paths start there) */
        if (symgen_k_rotation_within(&terms.R_e[9 * e], SYMGEN_MODEL_ROT_TOL) != SYMGEN_OK) {
            return SYMGEN_ERR_MODEL;
        }
    }
    /* the paths */
    for (e = 0; e < k; ++e) {
        st = symgen_axis_angle(&terms.R_e[9 * e], &cfg.R_target[9 * e], &u_e[3 * e], &phi_e[e]);
        if (st != SYMGEN_OK) {
            return SYMGEN_ERR_MODEL; /* the model's R_e is not a rotation */
        }
    }
    st = symgen_quat_to_matrix(q0, R0b);
    if (st == SYMGEN_OK) {
        st = symgen_quat_to_matrix(cfg.quat_base_target, Rfb);
    }
    if (st == SYMGEN_OK) {
        st = symgen_axis_angle(R0b, Rfb, u_b, &phi_b);
    }
    if (st != SYMGEN_OK) {
        return st;
    }
    /* the path's peak velocities v |d_i|, v phi_e, v phi_b (v = 1 / (t_f - t_s), the
     * cruise rate of the profile) must be finite: a target so far or times so short that
     * they overflow are refused here rather than at a step */
    v = SYMGEN_R(1.0) / (cfg.t_f - cfg.t_s);
    for (i = 0; i < 3 * k; ++i) {
        d[i] = cfg.p_target[i] - terms.p_e[i];
        if (!SYMGEN_IS_FINITE(v * d[i])) {
            return SYMGEN_ERR_RANGE;
        }
    }
    for (e = 0; e < k; ++e) {
        if (!SYMGEN_IS_FINITE(v * phi_e[e])) {
            return SYMGEN_ERR_RANGE;
        }
    }
    if (!SYMGEN_IS_FINITE(v * phi_b)) {
        return SYMGEN_ERR_RANGE;
    }

    /* everything valid: commit. The struct is zeroed first (its padding, the theta entries
     * past n, the scratch area), so that every byte of a planner is defined after init:
     * callers may copy or compare whole structs. Only the local copies are read from here
     * on (the inputs may have been in *planner). */
    {
        unsigned char *p = (unsigned char *)planner;
        size_t b;
        for (b = 0; b < sizeof *planner; ++b) {
            p[b] = 0u;
        }
    }
    planner->magic = (uint32_t)SYMGEN_PLANNER_MAGIC;
    planner->n = (int32_t)n;
    planner->k = 0;
    planner->n_steps = n_steps;
    planner->n_ee = (int32_t)k;
    planner->dls = (int32_t)symgen_i_dls_index(model, (int)mode_row(cfg.mode, k)->m);
    planner->model = model;
    copy_config(&planner->config, &cfg);
    symgen_k_copy(n, th0, planner->theta);
    symgen_k_copy(4, q0, planner->quat);
    symgen_k_copy(3 * k, terms.p_e, planner->p0);
    symgen_k_copy(3 * k, d, planner->d);
    symgen_k_copy(9 * k, terms.R_e, planner->R0e);
    symgen_k_copy(3 * k, u_e, planner->u_e);
    symgen_k_copy(k, phi_e, planner->phi_e);
    for (e = 0; e < k; ++e) {
        symgen_k_rot_path_terms(&u_e[3 * e], &terms.R_e[9 * e], &planner->P_e[9 * e],
                                &planner->Q_e[9 * e]);
    }
    symgen_k_copy(9, R0b, planner->R0b);
    symgen_k_copy(3, u_b, planner->u_b);
    planner->phi_b = phi_b;
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_step(symgen_planner_t *planner, symgen_step_info_t *info)
{
    const symgen_mode_info_t *mode = NULL; /* the mode's row, looked up once per step */
    symgen_planner_scratch_t *sc;
    stage_io_t io;
    symgen_real t;
    symgen_real dt;
    symgen_status_t st;
    int progress;
    int n;
    int i;

    st = check_call(planner, info, &mode);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (planner->k >= planner->n_steps) {
        return SYMGEN_ERR_DONE;
    }
    /* Validated: from here on info is always written in full. */
    sc = &planner->scratch;
    n = planner->n;
    dt = planner->config.dt;
    t = (symgen_real)planner->k * dt;

    /* stage 1: the path at t into info (p_d, R_d) and the scratch area (v_d, w_d, w0_d);
     * its rates, b and A qdot straight into info */
    st = path_at(planner, t, info->p_d, info->R_d, sc->v_d, sc->w_d, sc->w0_d);
    if (st != SYMGEN_OK) {
        zero_info(info);
        info->k = planner->k;
        info->t = t;
        return st;
    }
    info->k = planner->k;
    info->t = t;
    symgen_k_zero(3 * (SYMGEN_MAX_EE - EE_K(planner->n_ee)), &info->p_d[3 * EE_K(planner->n_ee)]);
    symgen_k_zero(9 * (SYMGEN_MAX_EE - EE_K(planner->n_ee)), &info->R_d[9 * EE_K(planner->n_ee)]);
    io.p_d = info->p_d;
    io.R_d = info->R_d;
    io.qdot = info->qdot;
    io.b = info->b;
    io.Aqdot = info->Aqdot;
    st = stage_rates(planner, mode, planner->quat, planner->theta, &io, &progress);
    stage_to_info(sc, n, EE_K(planner->n_ee), (int)mode->m, progress, info);
    if (st != SYMGEN_OK) {
        return st;
    }

    if (planner->config.integrator == SYMGEN_INTEGRATOR_EULER) {
        /* eq. (16): theta += dt qdot; q = normalise(exp(w0 dt / 2) * q) (both compensated) */
        for (i = 0; i < n; ++i) {
            sc->dtheta[i] = dt * info->qdot[i];
        }
        symgen_k_add_compensated(n, planner->theta, planner->theta_c, sc->dtheta, sc->theta,
                                 sc->theta_c);
        if (!symgen_k_attitude_euler(sc->w0, dt, planner->quat, planner->quat_c, sc->quat,
                                     sc->quat_c)) {
            return SYMGEN_ERR_NONFINITE;
        }
    } else {
        /* classic RK4 on x = (theta, q), f = (qdot, 1/2 [0; w0] * q); a NaN/Inf quaternion
         * rate makes the next stage's state (or the sum) non-finite, which is caught there */
        const symgen_real h2 = dt / SYMGEN_R(2.0);
        const symgen_real h6 = dt / SYMGEN_R(6.0);
        symgen_real dq[4]; /* the RK4 attitude increment */
        int s;

        symgen_k_quat_derivative(sc->w0, planner->quat, sc->kq[0]);
        for (s = 1; s < 4; ++s) {
            /* stages 2, 3 at t + dt/2 from x + (dt/2) k_(s-1), stage 4 at t + dt from x + dt k_3 */
            const symgen_real c = (s < 3) ? h2 : dt;
            const symgen_real *kp = (s == 1) ? info->qdot : sc->qdot[s - 2]; /* k_(s-1) */
            if (s != 2) {
                st = path_to_scratch(planner, t + c);
                if (st != SYMGEN_OK) {
                    return st; /* info keeps stage 1's diagnostics */
                }
            }
            for (i = 0; i < n; ++i) {
                sc->theta[i] = planner->theta[i] + c * kp[i];
            }
            for (i = 0; i < 4; ++i) {
                sc->quat[i] = planner->quat[i] + c * sc->kq[s - 1][i];
            }
            /* the stage's state: finite inputs to the model (one sum; can overflow) */
            if (!SYMGEN_IS_FINITE(symgen_k_sum(4, sc->quat, symgen_k_sum(n, sc->theta, SYMGEN_R(0.0))))
                && (!symgen_k_finite(4, sc->quat) || !symgen_k_finite(n, sc->theta))) {
                return SYMGEN_ERR_NONFINITE; /* info keeps stage 1's diagnostics */
            }
            io.p_d = sc->p_d;
            io.R_d = sc->R_d;
            io.qdot = sc->qdot[s - 1];
            io.b = sc->b;
            io.Aqdot = sc->Aqdot;
            st = stage_rates(planner, mode, sc->quat, sc->theta, &io, &progress);
            if (st != SYMGEN_OK) {
                return st; /* info keeps stage 1's diagnostics */
            }
            symgen_k_quat_derivative(sc->w0, sc->quat, sc->kq[s]);
        }
        symgen_k_rk4_increment(n, h6, info->qdot, sc->qdot[0], sc->qdot[1], sc->qdot[2],
                               sc->dtheta);
        symgen_k_add_compensated(n, planner->theta, planner->theta_c, sc->dtheta, sc->theta,
                                 sc->theta_c);
        symgen_k_rk4_increment(4, h6, sc->kq[0], sc->kq[1], sc->kq[2], sc->kq[3], dq);
        if (!symgen_k_quat_advance(planner->quat, planner->quat_c, dq, sc->quat, sc->quat_c)) {
            return SYMGEN_ERR_NONFINITE;
        }
    }

    /* 10. joint limits (a NaN fails the test too), then commit; on a failure a non-finite
     * theta is SYMGEN_ERR_NONFINITE, whichever joint failed first */
    for (i = 0; i < n; ++i) {
        if (!((sc->theta[i] >= planner->model->lower[i]) && (sc->theta[i] <= planner->model->upper[i]))) {
            return symgen_k_finite(n, sc->theta) ? SYMGEN_ERR_JOINT_LIMIT : SYMGEN_ERR_NONFINITE;
        }
    }
    symgen_k_copy(n, sc->theta, planner->theta);
    symgen_k_copy(n, sc->theta_c, planner->theta_c);
    symgen_k_copy(4, sc->quat, planner->quat);
    symgen_k_copy(4, sc->quat_c, planner->quat_c);
    planner->k = planner->k + 1;
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_observe(const symgen_planner_t *planner, symgen_step_info_t *info)
{
    symgen_step_info_t inf;
    symgen_terms_t terms;
    symgen_real v_d[3 * SYMGEN_MAX_EE];
    symgen_real w_d[3 * SYMGEN_MAX_EE];
    symgen_real w0_d[3];
    symgen_real t;
    symgen_status_t st;

    st = check_call(planner, info, NULL);
    if (st != SYMGEN_OK) {
        return st;
    }
    t = (symgen_real)planner->k * planner->config.dt;
    zero_info(&inf);
    inf.k = planner->k;
    inf.t = t;
    st = path_at(planner, t, inf.p_d, inf.R_d, v_d, w_d, w0_d);
    if (st != SYMGEN_OK) {
        return st;
    }
    st = symgen_model_eval(planner->model, planner->quat, planner->theta, &terms);
    if (st != SYMGEN_OK) {
        *info = inf;
        return SYMGEN_ERR_MODEL;
    }
    symgen_k_copy(3 * EE_K(planner->n_ee), terms.p_e, inf.p_e);
    symgen_k_copy(9 * EE_K(planner->n_ee), terms.R_e, inf.R_e);
    *info = inf;
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_get_state(const symgen_planner_t *planner, symgen_real *theta,
                                         symgen_real quat[4], int32_t *k)
{
    symgen_status_t st;
    if ((planner == NULL) || ((theta == NULL) && (quat == NULL) && (k == NULL))) {
        return SYMGEN_ERR_NULL;
    }
    st = check_planner(planner);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (theta != NULL) {
        symgen_k_copy(planner->n, planner->theta, theta);
    }
    if (quat != NULL) {
        symgen_k_copy(4, planner->quat, quat);
    }
    if (k != NULL) {
        *k = planner->k;
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_steps_total(const symgen_planner_t *planner, int32_t *n_steps)
{
    symgen_status_t st;
    st = check_call(planner, n_steps, NULL);
    if (st != SYMGEN_OK) {
        return st;
    }
    *n_steps = planner->n_steps;
    return SYMGEN_OK;
}
