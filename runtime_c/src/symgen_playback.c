/* Playback of an optimized joint table: see symgen.h "playback". */
#include "internal.h"

#include <stddef.h>


#define SYMGEN_PLAYBACK_MAGIC 0x53475042UL /* "SGPB" */
#define SYMGEN_PLAYBACK_BISECT 32          /* 2^32 > SYMGEN_PLAYBACK_MAX_KNOTS */

/* ---- small local helpers ---- */

static void bytes_zero(unsigned char *p, size_t size)
{
    size_t b;
    for (b = 0; b < size; ++b) {
        p[b] = 0u;
    }
}

static void bytes_copy(const unsigned char *src, unsigned char *dst, size_t size)
{
    size_t b;
    for (b = 0; b < size; ++b) {
        dst[b] = src[b];
    }
}

/* The model's pointers, n and limits (finite, lower < upper, rate_limit > 0). */
static symgen_status_t check_model(const symgen_model_t *model)
{
    if ((model == NULL) || (model->eval_terms == NULL) || (model->lower == NULL)
        || (model->upper == NULL) || (model->rate_limit == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (model->abi != SYMGEN_ABI) { /* compiled with other sizes: its terms are not ours */
        return SYMGEN_ERR_MODEL;
    }
    if ((model->n < 1) || (model->n > SYMGEN_MAX_N)) {
        return SYMGEN_ERR_RANGE;
    }
    return symgen_i_model_limits(model);
}

static symgen_status_t check_table_shape(const symgen_joint_table_t *table)
{
    if ((table->t == NULL) || (table->theta == NULL) || (table->qdot == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if ((table->n < 1) || (table->n > SYMGEN_MAX_N) || (table->num_knots < 2)
        || (table->num_knots > (int32_t)SYMGEN_PLAYBACK_MAX_KNOTS)) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}

/* Index j of the segment [t_j, t_{j+1}] holding t (t_0 <= t <= t_last). */
static int32_t find_segment(const symgen_joint_table_t *table, symgen_real t)
{
    int32_t lo = 0;
    int32_t hi = table->num_knots - 1;
    int32_t it;
    for (it = 0; it < SYMGEN_PLAYBACK_BISECT; ++it) {
        int32_t mid;
        if (hi - lo <= 1) {
            break;
        }
        mid = lo + (hi - lo) / 2;
        if (table->t[mid] <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* Hermite interpolation at t (validated by the caller); qdot may be NULL. */
static void hermite(const symgen_joint_table_t *table, symgen_real t, symgen_real *theta, symgen_real *qdot)
{
    int32_t j = find_segment(table, t);
    int32_t n = table->n;
    int32_t i;
    symgen_real H = table->t[j + 1] - table->t[j];
    symgen_real s = (t - table->t[j]) / H;
    symgen_real s2 = s * s;
    symgen_real s3 = s2 * s;
    symgen_real h00 = SYMGEN_R(2.0) * s3 - SYMGEN_R(3.0) * s2 + SYMGEN_R(1.0);
    symgen_real h10 = s3 - SYMGEN_R(2.0) * s2 + s;
    symgen_real h01 = SYMGEN_R(3.0) * s2 - SYMGEN_R(2.0) * s3;
    symgen_real h11 = s3 - s2;
    symgen_real d00 = SYMGEN_R(6.0) * s2 - SYMGEN_R(6.0) * s;
    symgen_real d10 = SYMGEN_R(3.0) * s2 - SYMGEN_R(4.0) * s + SYMGEN_R(1.0);
    symgen_real d01 = SYMGEN_R(6.0) * s - SYMGEN_R(6.0) * s2;
    symgen_real d11 = SYMGEN_R(3.0) * s2 - SYMGEN_R(2.0) * s;
    const symgen_real *th0 = &table->theta[j * n];
    const symgen_real *th1 = &table->theta[(j + 1) * n];
    const symgen_real *qd0 = &table->qdot[j * n];
    const symgen_real *qd1 = &table->qdot[(j + 1) * n];
    for (i = 0; i < n; ++i) {
        symgen_real m0 = H * qd0[i];
        symgen_real m1 = H * qd1[i];
        theta[i] = h00 * th0[i] + h10 * m0 + h01 * th1[i] + h11 * m1;
        if (qdot != NULL) {
            qdot[i] = (d00 * th0[i] + d10 * m0 + d01 * th1[i] + d11 * m1) / H;
        }
    }
}

/* t_0 + k dt (a product, not a sum), clamped to the last knot. */
static symgen_real step_time(const symgen_playback_t *pb, int32_t k)
{
    symgen_real t_last = pb->table.t[pb->table.num_knots - 1];
    symgen_real t = pb->table.t[0] + (symgen_real)k * pb->dt;
    return (t > t_last) ? t_last : t;
}

static int rates_ok(const symgen_model_t *model, int32_t n, const symgen_real *qdot)
{
    int32_t i;
    int ok = 1;
    for (i = 0; i < n; ++i) {
        if (SYMGEN_FABS(qdot[i]) > model->rate_limit[i]) {
            ok = 0;
        }
    }
    return ok;
}

/* w_0 = J_lm_w(q, theta) qdot, summed k = 0..n-1; SYMGEN_ERR_NONFINITE when a sum overflows
 * (finite terms can: an audit's fuzzed model; w0 is then written but not OK). */
static symgen_status_t base_rate(const symgen_model_t *model, int32_t n, const symgen_real q[4],
                                 const symgen_real *theta, const symgen_real *qdot, symgen_real w0[3])
{
    symgen_terms_t terms;
    symgen_status_t st = symgen_model_eval(model, q, theta, &terms);
    int32_t r;
    int32_t c;
    if (st != SYMGEN_OK) {
        return (st == SYMGEN_ERR_NONFINITE) ? SYMGEN_ERR_NONFINITE : SYMGEN_ERR_MODEL;
    }
    for (r = 0; r < 3; ++r) {
        symgen_real acc = SYMGEN_R(0.0);
        for (c = 0; c < n; ++c) {
            acc += terms.Jlm_w[r + 3 * c] * qdot[c];
        }
        w0[r] = acc;
    }
    return symgen_k_finite(3, w0) ? SYMGEN_OK : SYMGEN_ERR_NONFINITE;
}

/* Interpolate at t and evaluate w_0 there (rates checked against the limits). */
static symgen_status_t stage(const symgen_playback_t *pb, symgen_real t, const symgen_real q[4],
                             symgen_real *theta, symgen_real *qdot, symgen_real w0[3])
{
    hermite(&pb->table, t, theta, qdot);
    if (!symgen_k_finite(pb->n, theta) || !symgen_k_finite(pb->n, qdot)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!rates_ok(pb->model, pb->n, qdot)) {
        return SYMGEN_ERR_RATE_LIMIT;
    }
    return base_rate(pb->model, pb->n, q, theta, qdot, w0);
}

static symgen_status_t check_playback(const symgen_playback_t *pb)
{
    if ((pb->magic != (uint32_t)SYMGEN_PLAYBACK_MAGIC) || (pb->model == NULL)
        || (pb->model->eval_terms == NULL) || (pb->n < 1) || (pb->n > SYMGEN_MAX_N)
        || (pb->n != pb->model->n) || (pb->n != pb->table.n) || (pb->n_steps < 1)
        || (pb->k < 0) || (pb->k > pb->n_steps)
        || !symgen_k_valid_integrator((int)pb->integrator)
        || (check_table_shape(&pb->table) != SYMGEN_OK)) {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}

/* ---- public functions ---- */

symgen_status_t symgen_joint_table_check(const symgen_joint_table_t *table, const symgen_model_t *model)
{
    symgen_status_t st;
    int32_t j;
    int32_t i;
    int32_t n;
    if ((table == NULL) || (model == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_model(model);
    if (st != SYMGEN_OK) {
        return st;
    }
    st = check_table_shape(table);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (table->n != (int32_t)model->n) {
        return SYMGEN_ERR_RANGE;
    }
    n = table->n;
    if (!symgen_k_finite(table->num_knots, table->t) || !symgen_k_finite(table->num_knots * n, table->theta)
        || !symgen_k_finite(table->num_knots * n, table->qdot)) {
        return SYMGEN_ERR_NONFINITE;
    }
    for (j = 0; j < table->num_knots; ++j) {
        if ((j > 0) && !(table->t[j] > table->t[j - 1])) {
            return SYMGEN_ERR_RANGE;
        }
        for (i = 0; i < n; ++i) {
            symgen_real th = table->theta[j * n + i];
            if ((th < model->lower[i]) || (th > model->upper[i])
                || (SYMGEN_FABS(table->qdot[j * n + i]) > model->rate_limit[i])) {
                return SYMGEN_ERR_RANGE;
            }
        }
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_joint_table_eval(const symgen_joint_table_t *table, symgen_real t,
                                        symgen_real *theta, symgen_real *qdot)
{
    symgen_real th[SYMGEN_MAX_N];
    symgen_real qd[SYMGEN_MAX_N];
    symgen_status_t st;
    if ((table == NULL) || (theta == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    st = check_table_shape(table);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!SYMGEN_IS_FINITE(t)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if ((t < table->t[0]) || (t > table->t[table->num_knots - 1])) {
        return SYMGEN_ERR_RANGE;
    }
    hermite(table, t, th, qd);
    if (!symgen_k_finite(table->n, th) || !symgen_k_finite(table->n, qd)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_copy(table->n, th, theta);
    if (qdot != NULL) {
        symgen_k_copy(table->n, qd, qdot);
    }
    return SYMGEN_OK;
}

symgen_status_t symgen_playback_init(symgen_playback_t *pb, const symgen_model_t *model,
                                     const symgen_joint_table_t *table, const symgen_real quat0[4],
                                     symgen_real dt, int integrator)
{
    symgen_playback_t p;
    symgen_status_t st;
    symgen_real duration;
    symgen_real ratio;
    int32_t n_steps;
    if ((pb == NULL) || (model == NULL) || (table == NULL) || (quat0 == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!symgen_k_valid_integrator(integrator)) {
        return SYMGEN_ERR_MODE;
    }
    st = symgen_joint_table_check(table, model);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (!symgen_k_finite(4, quat0) || !SYMGEN_IS_FINITE(dt)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!(dt > SYMGEN_R(0.0)) || !symgen_k_unit_quat(quat0)) {
        return SYMGEN_ERR_RANGE;
    }
    duration = table->t[table->num_knots - 1] - table->t[0];
    ratio = duration / dt;
    if (!(ratio < SYMGEN_R(SYMGEN_MAX_STEPS) + SYMGEN_R(0.5))) { /* round(ratio) > SYMGEN_MAX_STEPS */
        return SYMGEN_ERR_RANGE;
    }
    n_steps = (int32_t)SYMGEN_FLOOR(ratio + SYMGEN_R(0.5));
    if ((n_steps < 1) || ((long)n_steps > SYMGEN_MAX_STEPS) || ((long)n_steps > SYMGEN_RUN_MAX_STEPS)
        || !(SYMGEN_FABS((symgen_real)n_steps * dt - duration) <= SYMGEN_R(SYMGEN_DT_MULTIPLE_RTOL) * duration)
        || !(SYMGEN_FABS(table->t[0]) <= SYMGEN_R(SYMGEN_RUN_MAX_TIME_STEPS) * dt)
        || !(SYMGEN_FABS(table->t[table->num_knots - 1]) <= SYMGEN_R(SYMGEN_RUN_MAX_TIME_STEPS) * dt)) {
        return SYMGEN_ERR_RANGE;
    }
    /* built in a zeroed local (its padding and the entries past n included) and copied out
     * byte for byte, so that every byte of *pb is defined after init */
    bytes_zero((unsigned char *)&p, sizeof p);
    p.magic = (uint32_t)SYMGEN_PLAYBACK_MAGIC;
    p.n = table->n;
    p.k = 0;
    p.n_steps = n_steps;
    p.integrator = (int32_t)integrator;
    p.model = model;
    p.table.n = table->n;
    p.table.num_knots = table->num_knots;
    p.table.t = table->t;
    p.table.theta = table->theta;
    p.table.qdot = table->qdot;
    p.dt = dt;
    p.t = table->t[0];
    symgen_k_copy(4, quat0, p.quat);
    symgen_k_copy(p.n, table->theta, p.theta);
    symgen_k_copy(p.n, table->qdot, p.qdot);
    st = base_rate(model, p.n, p.quat, p.theta, p.qdot, p.w0);
    if (st != SYMGEN_OK) {
        return (st == SYMGEN_ERR_NONFINITE) ? SYMGEN_ERR_NONFINITE : SYMGEN_ERR_MODEL;
    }
    bytes_copy((const unsigned char *)&p, (unsigned char *)pb, sizeof p);
    return SYMGEN_OK;
}

symgen_status_t symgen_playback_step(symgen_playback_t *pb)
{
    symgen_real th[SYMGEN_MAX_N];
    symgen_real qd[SYMGEN_MAX_N];
    symgen_real w[3];
    symgen_real qn[4];
    symgen_real qnc[4];
    symgen_real t;
    symgen_real t1;
    symgen_real dt;
    symgen_status_t st;
    int32_t i;
    if (pb == NULL) {
        return SYMGEN_ERR_NULL;
    }
    st = check_playback(pb);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (pb->k >= pb->n_steps) {
        return SYMGEN_ERR_DONE;
    }
    dt = pb->dt;
    t = pb->t;
    t1 = step_time(pb, pb->k + 1);
    if (pb->integrator == SYMGEN_INTEGRATOR_EULER) {
        /* the planner's Euler update (docs/planner.md step 9) */
        if (!symgen_k_attitude_euler(pb->w0, dt, pb->quat, pb->quat_c, qn, qnc)) {
            return SYMGEN_ERR_NONFINITE;
        }
    } else {
        /* classic RK4 on q with the planner's stage rates and combination */
        symgen_real kq[4][4];
        symgen_real qs[4];
        symgen_real q[4];
        symgen_real h2 = dt / SYMGEN_R(2.0);
        static const symgen_real frac[3] = {SYMGEN_R(0.5), SYMGEN_R(0.5), SYMGEN_R(1.0)};
        int32_t s;
        symgen_k_quat_derivative(pb->w0, pb->quat, kq[0]);
        if (!symgen_k_finite(4, kq[0])) {
            return SYMGEN_ERR_NONFINITE;
        }
        for (s = 0; s < 3; ++s) {
            symgen_real c = frac[s] * dt;
            symgen_real ts = (s < 2) ? (t + h2) : t1;
            for (i = 0; i < 4; ++i) {
                qs[i] = pb->quat[i] + c * kq[s][i];
            }
            st = stage(pb, ts, qs, th, qd, w);
            if (st != SYMGEN_OK) {
                return st;
            }
            symgen_k_quat_derivative(w, qs, kq[s + 1]);
            if (!symgen_k_finite(4, kq[s + 1])) {
                return SYMGEN_ERR_NONFINITE;
            }
        }
        symgen_k_rk4_increment(4, dt / SYMGEN_R(6.0), kq[0], kq[1], kq[2], kq[3], q);
        if (!symgen_k_quat_advance(pb->quat, pb->quat_c, q, qn, qnc)) {
            return SYMGEN_ERR_NONFINITE;
        }
    }
    /* the new state: joints from the table at t_{k+1}, w_0 there */
    hermite(&pb->table, t1, th, qd);
    if (!symgen_k_finite(pb->n, th) || !symgen_k_finite(pb->n, qd)) {
        return SYMGEN_ERR_NONFINITE;
    }
    if (!rates_ok(pb->model, pb->n, qd)) {
        return SYMGEN_ERR_RATE_LIMIT;
    }
    for (i = 0; i < pb->n; ++i) {
        if ((th[i] < pb->model->lower[i]) || (th[i] > pb->model->upper[i])) {
            return SYMGEN_ERR_JOINT_LIMIT;
        }
    }
    st = base_rate(pb->model, pb->n, qn, th, qd, w);
    if (st != SYMGEN_OK) {
        return st;
    }
    pb->k += 1;
    pb->t = t1;
    symgen_k_copy(4, qn, pb->quat);
    symgen_k_copy(4, qnc, pb->quat_c);
    symgen_k_copy(pb->n, th, pb->theta);
    symgen_k_copy(pb->n, qd, pb->qdot);
    symgen_k_copy(3, w, pb->w0);
    return SYMGEN_OK;
}

symgen_status_t symgen_playback_get_state(const symgen_playback_t *pb, symgen_real *t, symgen_real *theta,
                                          symgen_real *qdot, symgen_real quat[4], int32_t *k)
{
    symgen_status_t st;
    if ((pb == NULL) || ((t == NULL) && (theta == NULL) && (qdot == NULL) && (quat == NULL) && (k == NULL))) {
        return SYMGEN_ERR_NULL;
    }
    st = check_playback(pb);
    if (st != SYMGEN_OK) {
        return st;
    }
    if (t != NULL) {
        *t = pb->t;
    }
    if (theta != NULL) {
        symgen_k_copy(pb->n, pb->theta, theta);
    }
    if (qdot != NULL) {
        symgen_k_copy(pb->n, pb->qdot, qdot);
    }
    if (quat != NULL) {
        symgen_k_copy(4, pb->quat, quat);
    }
    if (k != NULL) {
        *k = pb->k;
    }
    return SYMGEN_OK;
}
