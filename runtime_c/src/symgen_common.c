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

symgen_status_t symgen_finite(int32_t n, const symgen_real *x)
{
    if (n < 0) {
        return SYMGEN_ERR_RANGE;
    }
    if (n == 0) {
        return SYMGEN_OK;
    }
    if (x == NULL) {
        return SYMGEN_ERR_NULL;
    }
    return symgen_k_finite((int)n, x) ? SYMGEN_OK : SYMGEN_ERR_NONFINITE;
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

/* one component of symgen_k_quat_advance's compensated sum */
static void advance_component(symgen_real q, symgen_real qc, symgen_real d, symgen_real p,
                              symgen_real he, symgen_real *out, symgen_real *out_c)
{
    const symgen_real y = (d - he * p) - qc;
    const symgen_real s = q + y;
    *out_c = (s - q) - y;
    *out = s;
}

int symgen_k_quat_advance(const symgen_real q[4], const symgen_real qc[4], const symgen_real d[4],
                          symgen_real out[4], symgen_real out_c[4])
{
    /* e = |q + d|^2 - 1 (q + d rounded: e only scales along q, which the attitude ignores);
     * the four components written out (a loop costs a fifth more on the M4F at -O2) */
    const symgen_real p0 = q[0] + d[0];
    const symgen_real p1 = q[1] + d[1];
    const symgen_real p2 = q[2] + d[2];
    const symgen_real p3 = q[3] + d[3];
    const symgen_real e = ((p0 * p0 + p1 * p1) + p2 * p2) + p3 * p3 - SYMGEN_R(1.0);
    symgen_real he;
    if (!(SYMGEN_FABS(e) <= SYMGEN_NEAR_UNIT)) {
        /* far from unit, or not finite (a NaN/Inf increment): q + d normalised (0 when not
         * finite), the compensation restarted */
        symgen_real p[4];
        p[0] = p0;
        p[1] = p1;
        p[2] = p2;
        p[3] = p3;
        if (!symgen_k_quat_normalize(p, out)) {
            return 0;
        }
        symgen_k_zero(4, out_c);
        return 1;
    }
    /* q + d - (e/2) (q + d) is (q + d) / |q + d| to within 3 e^2 / 8; added to q in one
     * compensated sum (docs/planner.md step 9). Finite: e is, so q + d is, and q and qc are
     * (a committed state), so every term is. */
    he = SYMGEN_R(0.5) * e;
    advance_component(q[0], qc[0], d[0], p0, he, &out[0], &out_c[0]);
    advance_component(q[1], qc[1], d[1], p1, he, &out[1], &out_c[1]);
    advance_component(q[2], qc[2], d[2], p2, he, &out[2], &out_c[2]);
    advance_component(q[3], qc[3], d[3], p3, he, &out[3], &out_c[3]);
    return 1;
}

int symgen_k_attitude_euler(const symgen_real w0[3], symgen_real dt, const symgen_real q[4],
                            const symgen_real qc[4], symgen_real out[4], symgen_real out_c[4])
{
    symgen_real v[3];
    symgen_real em1[4];
    symgen_real d[4];
    int i;
    for (i = 0; i < 3; ++i) {
        v[i] = w0[i] * dt;
    }
    /* exp(v/2) * q - q = (exp(v/2) - 1) * q; a NaN/Inf v (or |v|) gives a NaN increment,
     * which the advance refuses */
    symgen_k_quat_expm1(v, em1);
    symgen_k_quat_mul(em1, q, d);
    return symgen_k_quat_advance(q, qc, d, out, out_c);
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
