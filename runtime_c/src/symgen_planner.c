/* The velocity-level planner: see symgen_planner.h and docs/planner.md. */
#include "symgen_planner.h"

#include <stddef.h>

#include "symgen_linalg.h"
#include "symgen_math.h"
#include "symgen_profile.h"
#include "symgen_quat.h"

#define SYMGEN_PLANNER_MAGIC 0x53475031UL /* "SGP1" */

/* Everything one evaluation of steps 1-8 produces at one (state, t). */
typedef struct {
    symgen_real qdot[SYMGEN_MAX_N];
    symgen_real w0[3];     /* base angular velocity Jlm_w qdot */
    symgen_real b[6];
    symgen_real Aqdot[6];
    symgen_real p_e[3];
    symgen_real R_e[9];
    symgen_dls_report_t rep;
    int have_pose;         /* model evaluated: p_e, R_e valid */
    int have_report;       /* solve attempted: rep valid */
    int have_rates;        /* solved: qdot, b, Aqdot, w0 valid */
} stage_t;

/* ---- small local helpers (inputs already validated) ---- */

static int finite_n(int n, const symgen_real *x)
{
    int i;
    int ok = 1;
    for (i = 0; i < n; ++i) {
        if (!SYMGEN_IS_FINITE(x[i])) {
            ok = 0;
        }
    }
    return ok;
}

static void copy_n(int n, const symgen_real *src, symgen_real *dst)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = src[i];
    }
}

static void zero_n(int n, symgen_real *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        x[i] = SYMGEN_R(0.0);
    }
}

static void zero_terms(symgen_terms_t *t)
{
    zero_n(9, t->Hs);
    zero_n(3 * SYMGEN_MAX_N, t->H);
    zero_n(6 * SYMGEN_MAX_N, t->Jg);
    zero_n(3 * SYMGEN_MAX_N, t->Jlm_w);
    zero_n(3, t->p_e);
    zero_n(9, t->R_e);
    zero_n(3, t->r_0);
}

static void zero_info(symgen_step_info_t *info)
{
    info->k = 0;
    info->singular_region = 0;
    info->t = SYMGEN_R(0.0);
    zero_n(SYMGEN_MAX_N, info->qdot);
    zero_n(6, info->b);
    zero_n(6, info->Aqdot);
    info->lambda = SYMGEN_R(0.0);
    info->sigma = SYMGEN_R(0.0);
    zero_n(3, info->p_e);
    zero_n(9, info->R_e);
    zero_n(3, info->p_d);
    zero_n(9, info->R_d);
}

static int valid_mode(int mode)
{
    return (mode >= SYMGEN_MODE_POSE) && (mode <= SYMGEN_MODE_ORIENTATION_BASE);
}

static int valid_damping(int damping)
{
    return (damping == SYMGEN_DAMPING_CONSTANT) || (damping == SYMGEN_DAMPING_ADAPTIVE)
        || (damping == SYMGEN_DAMPING_NONE);
}

static int valid_integrator(int integrator)
{
    return (integrator == SYMGEN_INTEGRATOR_EULER) || (integrator == SYMGEN_INTEGRATOR_RK4);
}

static symgen_real norm4(const symgen_real q[4])
{
    return SYMGEN_SQRT(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

static int unit_quat(const symgen_real q[4])
{
    return SYMGEN_FABS(norm4(q) - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL;
}

/* A planner that went through a successful init (and was not scribbled over). */
static symgen_status_t check_planner(const symgen_planner_t *pl)
{
    if ((pl->magic != (uint32_t)SYMGEN_PLANNER_MAGIC) || (pl->model == NULL)
        || (pl->model->eval_terms == NULL) || (pl->n < 1) || (pl->n > SYMGEN_MAX_N)
        || (pl->n != pl->model->n) || (pl->n_steps < 1) || (pl->k < 0)
        || (pl->k > pl->n_steps)) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}

/* ---- the model ---- */

symgen_status_t symgen_model_eval(const symgen_model_t *model, const symgen_real quat[4],
                                  const symgen_real *theta, symgen_terms_t *terms)
{
    symgen_terms_t t;
    int n;
    if ((model == NULL) || (quat == NULL) || (theta == NULL) || (terms == NULL)
        || (model->eval_terms == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    n = model->n;
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!finite_n(4, quat) || !finite_n(n, theta)) {
        return SYMGEN_ERR_NONFINITE;
    }
    zero_terms(&t);
    if (model->eval_terms(quat, theta, &t) != 0) {
        return SYMGEN_ERR_MODEL;
    }
    if (!finite_n(9, t.Hs) || !finite_n(3 * n, t.H) || !finite_n(6 * n, t.Jg)
        || !finite_n(3 * n, t.Jlm_w) || !finite_n(3, t.p_e) || !finite_n(9, t.R_e)
        || !finite_n(3, t.r_0)) {
        return SYMGEN_ERR_MODEL;
    }
    *terms = t;
    return SYMGEN_OK;
}

/* ---- the path ---- */

/* p_d, R_d, v_d, w_d, w0_d at t (all outputs required). */
static symgen_status_t path_eval(const symgen_planner_t *pl, symgen_real t, symgen_real p_d[3],
                                 symgen_real R_d[9], symgen_real v_d[3], symgen_real w_d[3],
                                 symgen_real w0_d[3])
{
    symgen_real s;
    symgen_real sdot;
    symgen_real Rot[9];
    symgen_status_t st;
    int i;
    st = symgen_profile_eval(pl->config.t_f, pl->config.t_s, t, &s, &sdot);
    if (st != SYMGEN_OK) {
        return st;
    }
    for (i = 0; i < 3; ++i) {
        p_d[i] = pl->p0[i] + s * pl->d[i];
        v_d[i] = sdot * pl->d[i];
        w_d[i] = (pl->u_e[i] * pl->phi_e) * sdot;
        w0_d[i] = (pl->u_b[i] * pl->phi_b) * sdot;
    }
    st = symgen_rot_axis_angle(pl->u_e, s * pl->phi_e, Rot);
    if (st != SYMGEN_OK) {
        return st;
    }
    return symgen_mat3_mul(Rot, pl->R0e, R_d);
}

symgen_status_t symgen_planner_path(const symgen_planner_t *planner, symgen_real t,
                                    symgen_real p_d[3], symgen_real R_d[9], symgen_real v_d[3],
                                    symgen_real w_d[3], symgen_real w0_d[3])
{
    symgen_real pd[3];
    symgen_real Rd[9];
    symgen_real vd[3];
    symgen_real wd[3];
    symgen_real w0d[3];
    symgen_status_t st;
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
    st = path_eval(planner, t, pd, Rd, vd, wd, w0d);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (p_d != NULL) {
        copy_n(3, pd, p_d);
    }
    if (R_d != NULL) {
        copy_n(9, Rd, R_d);
    }
    if (v_d != NULL) {
        copy_n(3, vd, v_d);
    }
    if (w_d != NULL) {
        copy_n(3, wd, w_d);
    }
    if (w0_d != NULL) {
        copy_n(3, w0d, w0_d);
    }
    return SYMGEN_OK;
}

/* ---- steps 1-8 at one (quat, theta, t) ---- */

static symgen_status_t stage_rates(const symgen_planner_t *pl, const symgen_real quat[4],
                                   const symgen_real *theta, symgen_real t, stage_t *out)
{
    symgen_terms_t terms;
    symgen_real A[6 * SYMGEN_MAX_N];
    symgen_real p_d[3];
    symgen_real R_d[9];
    symgen_real v_d[3];
    symgen_real w_d[3];
    symgen_real w0_d[3];
    symgen_real lin[3];   /* v_d + K e_p */
    symgen_real ang[3];   /* w_d + K e_o */
    symgen_real top[3];   /* momentum rows (modes 2-5) */
    symgen_dls_options_t opt;
    symgen_status_t st;
    const symgen_real K = pl->config.feedback_gain;
    const int n = pl->n;
    const int mode = pl->config.mode;
    int i;
    int j;

    out->have_pose = 0;
    out->have_report = 0;
    out->have_rates = 0;

    st = path_eval(pl, t, p_d, R_d, v_d, w_d, w0_d);
    if (st != SYMGEN_OK) {
        return st;
    }

    /* 1. step terms */
    st = symgen_model_eval(pl->model, quat, theta, &terms);
    if (st != SYMGEN_OK) {
        return (st == SYMGEN_ERR_NONFINITE) ? SYMGEN_ERR_NONFINITE : SYMGEN_ERR_MODEL;
    }
    copy_n(3, terms.p_e, out->p_e);
    copy_n(9, terms.R_e, out->R_e);
    out->have_pose = 1;

    /* 2. task velocities, with the optional closed-loop terms */
    for (i = 0; i < 3; ++i) {
        lin[i] = v_d[i];
        ang[i] = w_d[i];
    }
    if (K > SYMGEN_R(0.0)) {
        if ((mode == SYMGEN_MODE_POSE) || (mode == SYMGEN_MODE_POSITION)
            || (mode == SYMGEN_MODE_POSITION_BASE)) {
            for (i = 0; i < 3; ++i) {
                symgen_real e_p = p_d[i] - terms.p_e[i];
                lin[i] = v_d[i] + K * e_p;
            }
        }
        if ((mode == SYMGEN_MODE_POSE) || (mode == SYMGEN_MODE_ORIENTATION)
            || (mode == SYMGEN_MODE_ORIENTATION_BASE)) {
            symgen_real e_o[3] = { SYMGEN_R(0.0), SYMGEN_R(0.0), SYMGEN_R(0.0) };
            for (j = 0; j < 3; ++j) {
                symgen_real c[3];
                st = symgen_vec3_cross(&terms.R_e[3 * j], &R_d[3 * j], c);
                if (st != SYMGEN_OK) {
                    return st;
                }
                for (i = 0; i < 3; ++i) {
                    e_o[i] += c[i];
                }
            }
            for (i = 0; i < 3; ++i) {
                e_o[i] = SYMGEN_R(0.5) * e_o[i];
                ang[i] = w_d[i] + K * e_o[i];
            }
        }
    }
    if ((mode == SYMGEN_MODE_POSITION_BASE) || (mode == SYMGEN_MODE_ORIENTATION_BASE)) {
        symgen_real hw[3];
        st = symgen_mat3_vec(terms.Hs, w0_d, hw);
        if (st != SYMGEN_OK) {
            return st;
        }
        for (i = 0; i < 3; ++i) {
            top[i] = -hw[i];
        }
    } else {
        zero_n(3, top);
    }

    /* task matrix A (6xn) and right-hand side b */
    for (j = 0; j < n; ++j) {
        for (i = 0; i < 3; ++i) {
            if (mode == SYMGEN_MODE_POSE) {
                A[i + 6 * j] = terms.Jg[i + 6 * j];
                A[3 + i + 6 * j] = terms.Jg[3 + i + 6 * j];
            } else if ((mode == SYMGEN_MODE_POSITION) || (mode == SYMGEN_MODE_POSITION_BASE)) {
                A[i + 6 * j] = terms.H[i + 3 * j];
                A[3 + i + 6 * j] = terms.Jg[i + 6 * j];
            } else {
                A[i + 6 * j] = terms.H[i + 3 * j];
                A[3 + i + 6 * j] = terms.Jg[3 + i + 6 * j];
            }
        }
    }
    for (i = 0; i < 3; ++i) {
        if (mode == SYMGEN_MODE_POSE) {
            out->b[i] = lin[i];
            out->b[3 + i] = ang[i];
        } else if ((mode == SYMGEN_MODE_POSITION) || (mode == SYMGEN_MODE_POSITION_BASE)) {
            out->b[i] = top[i];
            out->b[3 + i] = lin[i];
        } else {
            out->b[i] = top[i];
            out->b[3 + i] = ang[i];
        }
    }

    /* 3.-7. damped least squares */
    opt.damping = pl->config.damping;
    opt.lambda = pl->config.lambda;
    opt.epsilon = pl->config.epsilon;
    opt.lambda_max = pl->config.lambda_max;
    st = symgen_dls_solve(n, A, out->b, &opt, out->qdot, &out->rep);
    if ((st == SYMGEN_OK) || (st == SYMGEN_ERR_SINGULAR) || (st == SYMGEN_ERR_FACTOR)) {
        out->have_report = 1;
    }
    if (st != SYMGEN_OK) {
        return st;
    }
    st = symgen_av6(n, A, out->qdot, out->Aqdot);
    if (st != SYMGEN_OK) {
        return st;
    }
    for (i = 0; i < 3; ++i) {
        symgen_real s = SYMGEN_R(0.0);
        for (j = 0; j < n; ++j) {
            s += terms.Jlm_w[i + 3 * j] * out->qdot[j];
        }
        out->w0[i] = s;
    }
    if (!finite_n(3, out->w0)) {
        return SYMGEN_ERR_NONFINITE;
    }
    out->have_rates = 1;

    /* 8. rate limits */
    for (j = 0; j < n; ++j) {
        if (SYMGEN_FABS(out->qdot[j]) > pl->model->rate_limit[j]) {
            return SYMGEN_ERR_RATE_LIMIT;
        }
    }
    return SYMGEN_OK;
}

static void stage_to_info(const stage_t *s, int n, symgen_step_info_t *info)
{
    if (s->have_pose) {
        copy_n(3, s->p_e, info->p_e);
        copy_n(9, s->R_e, info->R_e);
    }
    if (s->have_report) {
        info->lambda = s->rep.lambda;
        info->sigma = s->rep.sigma;
        info->singular_region = (int32_t)s->rep.singular_region;
    }
    if (s->have_rates) {
        copy_n(n, s->qdot, info->qdot);
        copy_n(6, s->b, info->b);
        copy_n(6, s->Aqdot, info->Aqdot);
    }
}

/* ---- public API ---- */

symgen_status_t symgen_planner_init(symgen_planner_t *planner, const symgen_model_t *model,
                                    const symgen_config_t *config, const symgen_real *theta0,
                                    const symgen_real quat0[4])
{
    symgen_planner_t pl;
    symgen_terms_t terms;
    symgen_dls_options_t opt;
    symgen_real Rfb[9];
    symgen_real ratio;
    symgen_real n_dt;
    symgen_status_t st;
    int32_t n_steps;
    int n;
    int i;

    if ((planner == NULL) || (model == NULL) || (config == NULL) || (theta0 == NULL)
        || (quat0 == NULL) || (model->eval_terms == NULL) || (model->lower == NULL)
        || (model->upper == NULL) || (model->rate_limit == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    n = model->n;
    if ((n < 1) || (n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    if (!valid_mode(config->mode) || !valid_damping(config->damping)
        || !valid_integrator(config->integrator)) {
        return SYMGEN_ERR_MODE;
    }
    if (!SYMGEN_IS_FINITE(config->dt) || !SYMGEN_IS_FINITE(config->t_f)
        || !SYMGEN_IS_FINITE(config->t_s) || !SYMGEN_IS_FINITE(config->lambda)
        || !SYMGEN_IS_FINITE(config->epsilon) || !SYMGEN_IS_FINITE(config->lambda_max)
        || !SYMGEN_IS_FINITE(config->feedback_gain) || !finite_n(3, config->p_target)
        || !finite_n(9, config->R_target) || !finite_n(4, config->quat_base_target)
        || !finite_n(n, theta0) || !finite_n(4, quat0) || !finite_n(n, model->lower)
        || !finite_n(n, model->upper) || !finite_n(n, model->rate_limit)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        if (!(model->lower[i] < model->upper[i]) || !(model->rate_limit[i] > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_RANGE;
        }
    }
    if (!(config->dt > SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    st = symgen_profile_check(config->t_f, config->t_s);
    if (st != SYMGEN_OK) {
        return st;
    }
    ratio = config->t_f / config->dt;
    if (!(ratio < SYMGEN_R(SYMGEN_MAX_STEPS))) {
        return SYMGEN_ERR_RANGE;
    }
    n_steps = (int32_t)SYMGEN_FLOOR(ratio + SYMGEN_R(0.5));
    if (n_steps < 1) {
        return SYMGEN_ERR_RANGE;
    }
    n_dt = (symgen_real)n_steps * config->dt;
    if (!(SYMGEN_FABS(n_dt - config->t_f) <= SYMGEN_R(SYMGEN_DT_MULTIPLE_RTOL) * config->t_f)) {
        return SYMGEN_ERR_RANGE;
    }
    opt.damping = config->damping;
    opt.lambda = config->lambda;
    opt.epsilon = config->epsilon;
    opt.lambda_max = config->lambda_max;
    st = symgen_dls_options_check(&opt);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!(config->feedback_gain >= SYMGEN_R(0.0))) {
        return SYMGEN_ERR_RANGE;
    }
    if (!unit_quat(quat0) || !unit_quat(config->quat_base_target)) {
        return SYMGEN_ERR_RANGE;
    }
    st = symgen_rotation_check(config->R_target);
    if (st != SYMGEN_OK) {
        return st;
    }
    for (i = 0; i < n; ++i) {
        if ((theta0[i] < model->lower[i]) || (theta0[i] > model->upper[i])) {
            return SYMGEN_ERR_RANGE;
        }
    }

    /* the start pose */
    st = symgen_model_eval(model, quat0, theta0, &terms);
    if (st != SYMGEN_OK) {
        return SYMGEN_ERR_MODEL;
    }

    /* everything valid: build the planner in a local and commit */
    pl.magic = (uint32_t)SYMGEN_PLANNER_MAGIC;
    pl.n = (int32_t)n;
    pl.k = 0;
    pl.n_steps = n_steps;
    pl.model = model;
    pl.config = *config;
    zero_n(SYMGEN_MAX_N, pl.theta);
    copy_n(n, theta0, pl.theta);
    copy_n(4, quat0, pl.quat);
    for (i = 0; i < 3; ++i) {
        pl.p0[i] = terms.p_e[i];
        pl.d[i] = config->p_target[i] - terms.p_e[i];
    }
    copy_n(9, terms.R_e, pl.R0e);
    st = symgen_axis_angle(pl.R0e, config->R_target, pl.u_e, &pl.phi_e);
    if (st != SYMGEN_OK) {
        return SYMGEN_ERR_MODEL; /* the model's R_e is not a rotation */
    }
    st = symgen_quat_to_matrix(quat0, pl.R0b);
    if (st == SYMGEN_OK) {
        st = symgen_quat_to_matrix(config->quat_base_target, Rfb);
    }
    if (st == SYMGEN_OK) {
        st = symgen_axis_angle(pl.R0b, Rfb, pl.u_b, &pl.phi_b);
    }
    if (st != SYMGEN_OK) {
        return st;
    }
    *planner = pl;
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_step(symgen_planner_t *planner, symgen_step_info_t *info)
{
    symgen_step_info_t inf;
    stage_t s1;
    symgen_real theta_new[SYMGEN_MAX_N];
    symgen_real q_new[4];
    symgen_real p_d[3];
    symgen_real R_d[9];
    symgen_real v_d[3];
    symgen_real w_d[3];
    symgen_real w0_d[3];
    symgen_real t;
    symgen_real dt;
    symgen_status_t st;
    int n;
    int i;

    if ((planner == NULL) || (info == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_planner(planner);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (planner->k >= planner->n_steps) {
        return SYMGEN_ERR_DONE;
    }
    n = planner->n;
    dt = planner->config.dt;
    t = (symgen_real)planner->k * dt;

    zero_info(&inf);
    inf.k = planner->k;
    inf.t = t;
    st = path_eval(planner, t, p_d, R_d, v_d, w_d, w0_d);
    if (st != SYMGEN_OK) {
        *info = inf;
        return st;
    }
    copy_n(3, p_d, inf.p_d);
    copy_n(9, R_d, inf.R_d);

    st = stage_rates(planner, planner->quat, planner->theta, t, &s1);
    stage_to_info(&s1, n, &inf);
    if (st != SYMGEN_OK) {
        *info = inf;
        return st;
    }

    if (planner->config.integrator == SYMGEN_INTEGRATOR_EULER) {
        /* eq. (16): theta += dt qdot; q = normalise(exp(w0 dt / 2) * q) */
        symgen_real v[3];
        symgen_real dq[4];
        symgen_real qp[4];
        for (i = 0; i < n; ++i) {
            theta_new[i] = planner->theta[i] + dt * s1.qdot[i];
        }
        for (i = 0; i < 3; ++i) {
            v[i] = s1.w0[i] * dt;
        }
        st = symgen_quat_exp_increment(v, dq);
        if (st == SYMGEN_OK) {
            st = symgen_quat_mul(dq, planner->quat, qp);
        }
        if (st == SYMGEN_OK) {
            st = symgen_quat_normalize(qp, q_new);
        }
        if (st != SYMGEN_OK) {
            *info = inf;
            return SYMGEN_ERR_NONFINITE;
        }
    } else {
        /* classic RK4 on x = (theta, q), f = (qdot, 1/2 [0; w0] * q) */
        stage_t s2;
        stage_t s3;
        stage_t s4;
        symgen_real kq1[4];
        symgen_real kq2[4];
        symgen_real kq3[4];
        symgen_real kq4[4];
        symgen_real th[SYMGEN_MAX_N];
        symgen_real qs[4];
        symgen_real qsum[4];
        const symgen_real h2 = dt / SYMGEN_R(2.0);
        const symgen_real h6 = dt / SYMGEN_R(6.0);

        st = symgen_quat_derivative(s1.w0, planner->quat, kq1);
        if (st != SYMGEN_OK) {
            *info = inf;
            return st;
        }
        /* stage 2 at t + dt/2 */
        for (i = 0; i < n; ++i) {
            th[i] = planner->theta[i] + h2 * s1.qdot[i];
        }
        for (i = 0; i < 4; ++i) {
            qs[i] = planner->quat[i] + h2 * kq1[i];
        }
        st = stage_rates(planner, qs, th, t + h2, &s2);
        if (st == SYMGEN_OK) {
            st = symgen_quat_derivative(s2.w0, qs, kq2);
        }
        if (st != SYMGEN_OK) {
            *info = inf;
            return st;
        }
        /* stage 3 at t + dt/2 */
        for (i = 0; i < n; ++i) {
            th[i] = planner->theta[i] + h2 * s2.qdot[i];
        }
        for (i = 0; i < 4; ++i) {
            qs[i] = planner->quat[i] + h2 * kq2[i];
        }
        st = stage_rates(planner, qs, th, t + h2, &s3);
        if (st == SYMGEN_OK) {
            st = symgen_quat_derivative(s3.w0, qs, kq3);
        }
        if (st != SYMGEN_OK) {
            *info = inf;
            return st;
        }
        /* stage 4 at t + dt */
        for (i = 0; i < n; ++i) {
            th[i] = planner->theta[i] + dt * s3.qdot[i];
        }
        for (i = 0; i < 4; ++i) {
            qs[i] = planner->quat[i] + dt * kq3[i];
        }
        st = stage_rates(planner, qs, th, t + dt, &s4);
        if (st == SYMGEN_OK) {
            st = symgen_quat_derivative(s4.w0, qs, kq4);
        }
        if (st != SYMGEN_OK) {
            *info = inf;
            return st;
        }
        for (i = 0; i < n; ++i) {
            theta_new[i] = planner->theta[i]
                + h6 * (s1.qdot[i] + SYMGEN_R(2.0) * s2.qdot[i] + SYMGEN_R(2.0) * s3.qdot[i]
                        + s4.qdot[i]);
        }
        for (i = 0; i < 4; ++i) {
            qsum[i] = planner->quat[i]
                + h6 * (kq1[i] + SYMGEN_R(2.0) * kq2[i] + SYMGEN_R(2.0) * kq3[i] + kq4[i]);
        }
        st = symgen_quat_normalize(qsum, q_new);
        if (st != SYMGEN_OK) {
            *info = inf;
            return SYMGEN_ERR_NONFINITE;
        }
    }

    /* 10. joint limits, then commit */
    if (!finite_n(n, theta_new)) {
        *info = inf;
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        if ((theta_new[i] < planner->model->lower[i]) || (theta_new[i] > planner->model->upper[i])) {
            *info = inf;
            return SYMGEN_ERR_JOINT_LIMIT;
        }
    }
    copy_n(n, theta_new, planner->theta);
    copy_n(4, q_new, planner->quat);
    planner->k = planner->k + 1;
    *info = inf;
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_observe(const symgen_planner_t *planner, symgen_step_info_t *info)
{
    symgen_step_info_t inf;
    symgen_terms_t terms;
    symgen_real v_d[3];
    symgen_real w_d[3];
    symgen_real w0_d[3];
    symgen_real t;
    symgen_status_t st;

    if ((planner == NULL) || (info == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_planner(planner);
    if (st != SYMGEN_OK) {
        return st;
    }
    t = (symgen_real)planner->k * planner->config.dt;
    zero_info(&inf);
    inf.k = planner->k;
    inf.t = t;
    st = path_eval(planner, t, inf.p_d, inf.R_d, v_d, w_d, w0_d);
    if (st != SYMGEN_OK) {
        return st;
    }
    st = symgen_model_eval(planner->model, planner->quat, planner->theta, &terms);
    if (st != SYMGEN_OK) {
        *info = inf;
        return SYMGEN_ERR_MODEL;
    }
    copy_n(3, terms.p_e, inf.p_e);
    copy_n(9, terms.R_e, inf.R_e);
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
        copy_n(planner->n, planner->theta, theta);
    }
    if (quat != NULL) {
        copy_n(4, planner->quat, quat);
    }
    if (k != NULL) {
        *k = planner->k;
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_planner_steps_total(const symgen_planner_t *planner, int32_t *n_steps)
{
    symgen_status_t st;
    if ((planner == NULL) || (n_steps == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_planner(planner);
    if (st != SYMGEN_OK) {
        return st;
    }
    *n_steps = planner->n_steps;
    return SYMGEN_OK;
}
