/* The helpers the planner, the playback and the kernels share (internal.h "shared
 * helpers"): finiteness, copies, unit quaternions, the attitude integrator and the
 * validation of a model's limits. Each exists once, here. */
#include "internal.h"

/* ---- finiteness ---- */

int symgen_k_finite(int n, const symgen_real *x)
{
    int i;
    int ok = 1;
    if (SYMGEN_IS_FINITE(symgen_k_sum(n, x, SYMGEN_R(0.0)))) {
        return 1;
    }
    for (i = 0; i < n; ++i) {
        if (!SYMGEN_IS_FINITE(x[i])) {
            ok = 0;
        }
    }
    return ok;
}

/* ---- quaternions ---- */

symgen_real symgen_k_norm(int n, const symgen_real *x)
{
    symgen_real s = SYMGEN_R(0.0);
    symgen_real m = SYMGEN_R(0.0);
    int i;
    for (i = 0; i < n; ++i) {
        s += x[i] * x[i];
    }
    if ((s >= SYMGEN_NORM_SAFE_MIN) && (s <= SYMGEN_REAL_MAX)) {
        return SYMGEN_SQRT(s); /* no square lost accuracy: the plain formula, its bits */
    }
    /* a square underflowed or overflowed (or an entry is NaN/Inf): scale by max |x_i| */
    for (i = 0; i < n; ++i) {
        const symgen_real a = SYMGEN_FABS(x[i]);
        if (!(a <= m)) {
            m = a; /* a NaN entry makes m NaN */
        }
    }
    if (!(m > SYMGEN_R(0.0)) || !SYMGEN_IS_FINITE(m)) {
        return m; /* 0, or NaN / Inf */
    }
    s = SYMGEN_R(0.0);
    for (i = 0; i < n; ++i) {
        const symgen_real r = x[i] / m;
        s += r * r;
    }
    return m * SYMGEN_SQRT(s);
}

symgen_real symgen_k_norm4(const symgen_real q[4])
{
    return symgen_k_norm(4, q);
}

int symgen_k_unit_quat(const symgen_real q[4])
{
    return SYMGEN_FABS(symgen_k_norm4(q) - SYMGEN_R(1.0)) <= SYMGEN_UNIT_TOL;
}

/* ---- the attitude integrator (docs/planner.md step 9) ---- */

int symgen_k_attitude_euler(const symgen_real w0[3], symgen_real dt, const symgen_real q[4],
                            symgen_real out[4])
{
    symgen_real v[3];
    symgen_real dq[4];
    symgen_real qp[4];
    int i;
    for (i = 0; i < 3; ++i) {
        v[i] = w0[i] * dt;
    }
    /* a NaN/Inf v (or |v|) gives a NaN increment: the normalisation then fails */
    symgen_k_quat_exp_increment(v, dq);
    symgen_k_quat_mul(dq, q, qp);
    return symgen_k_quat_normalize(qp, out);
}

void symgen_k_rk4_increment(int n, symgen_real h6, const symgen_real *k1, const symgen_real *k2,
                            const symgen_real *k3, const symgen_real *k4, symgen_real *dx)
{
    int i;
    for (i = 0; i < n; ++i) {
        dx[i] = h6 * (k1[i] + SYMGEN_R(2.0) * k2[i] + SYMGEN_R(2.0) * k3[i] + k4[i]);
    }
}

void symgen_k_add_compensated(int n, const symgen_real *x, const symgen_real *c,
                              const symgen_real *dx, symgen_real *x_out, symgen_real *c_out)
{
    int i;
    for (i = 0; i < n; ++i) {
        const symgen_real y = dx[i] - c[i];
        const symgen_real s = x[i] + y;
        c_out[i] = (s - x[i]) - y;
        x_out[i] = s;
    }
}

int symgen_k_valid_integrator(int integrator)
{
    return (integrator == SYMGEN_INTEGRATOR_EULER) || (integrator == SYMGEN_INTEGRATOR_RK4);
}

/* ---- the model ---- */

symgen_status_t symgen_i_model_limits(const symgen_model_t *model)
{
    const int n = model->n;
    int i;
    if (!symgen_k_finite(n, model->lower) || !symgen_k_finite(n, model->upper)
        || !symgen_k_finite(n, model->rate_limit)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (i = 0; i < n; ++i) {
        if (!(model->lower[i] < model->upper[i]) || !(model->rate_limit[i] > SYMGEN_R(0.0))) {
            return SYMGEN_ERR_RANGE;
        }
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_i_model_dls(const symgen_model_t *model)
{
    int i;
    if ((model->n_dls < 0) || (model->n_dls > SYMGEN_MAX_M)) {
        return SYMGEN_ERR_RANGE;
    }
    if ((model->n_dls > 0) && (model->dls == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    for (i = 0; i < model->n_dls; ++i) {
        const symgen_dls_kernel_t *e = &model->dls[i];
        if ((e->qr_undamped == NULL) || (e->qr_damped == NULL) || (e->apply_undamped == NULL)
            || (e->apply_damped == NULL)) {
            return SYMGEN_ERR_NULL;
        }
        /* (an m seen before: the lookup finds that earlier entry) */
        if ((e->m < 1) || (e->m > SYMGEN_MAX_M) || (e->n != model->n)
            || (symgen_i_dls_index(model, e->m) != i)) {
            return SYMGEN_ERR_RANGE;
        }
    }
    return SYMGEN_OK;
}

int symgen_i_dls_index(const symgen_model_t *model, int m)
{
    int i;
    for (i = 0; i < model->n_dls; ++i) {
        if (model->dls[i].m == m) {
            return i;
        }
    }
    return -1;
}
