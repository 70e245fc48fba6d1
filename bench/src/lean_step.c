/* A lean implementation of the same planner step, for bench/ only: what one step costs
 * when the runtime's overheads are taken out. Contract subset: mode 1 (pose), constant
 * damping, Euler, feedback gain 0 (the paper-4.1 configuration); it reads the path set up
 * by symgen_planner_init from the planner struct and fills the same diagnostics
 * (p_e, R_e, p_d, R_d, b, Aqdot, qdot, lambda, sigma, singular_region).
 *
 * Differences from runtime_c (each is a recommendation in BENCHMARKS.md):
 * - the path (profile, Rot(u, s phi) R_0e with its sincos) is evaluated once per step, not
 *   twice (symgen_planner_step and stage_rates each call path_eval);
 * - the model terms are written straight into the caller's struct: no zeroing, no copy,
 *   and the finiteness check covers only what the step reads (Jg, Jlm_w, p_e, R_e);
 * - validated once at the top; the 6x6 helpers do not re-check their inputs
 *   (finite checks of A, b, Mc, the factor's diagonal...);
 * - M = A A^T + lambda^2 I computes the 21 entries of one triangle;
 * - Cholesky keeps 1 / L_jj, so the 8 inverse-iteration sweeps and the solve multiply
 *   instead of dividing (the results differ from the runtime's in the last bits only), and
 *   the fixed-size 6x6 triangular solves are written out (no loops, no index arithmetic).
 * bench_lean_check() runs it beside symgen_planner_step along the whole path. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <string.h>
#include <time.h>

#include "symgen_planner.h"
#include "symgen_linalg.h"
#include "symgen_profile.h"

#ifndef LEAN_SIGMA_SWEEPS
#define LEAN_SIGMA_SWEEPS SYMGEN_SIGMA_ITERATIONS /* the contract; fewer only for experiments */
#endif

#define BENCH_CAT2(a, b) a##b
#define BENCH_CAT(a, b) BENCH_CAT2(a, b)
#define BENCH_FN(suffix) BENCH_CAT(BENCH_PREFIX, suffix)
int BENCH_FN(_eval_terms)(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out);

typedef struct {
    double theta[SYMGEN_MAX_N];
    double quat[4];
    int k;
} lean_state_t;

static int finite(int n, const double *x)
{
    double a0 = 0.0, a1 = 0.0;   /* x - x is 0 for finite x, NaN for NaN/Inf */
    int i;
    for (i = 0; i + 1 < n; i += 2) {
        a0 += x[i] - x[i];
        a1 += x[i + 1] - x[i + 1];
    }
    if (i < n) a0 += x[i] - x[i];
    return (a0 + a1) == 0.0;
}

/* (L L^T) out = in with the reciprocal pivots, fully unrolled (fixed 6x6). */
static void solve6(const double L[6][6], const double rd[6], const double in[6], double out[6])
{
    double z0, z1, z2, z3, z4, z5;
    z0 = in[0] * rd[0];
    z1 = (in[1] - L[1][0] * z0) * rd[1];
    z2 = (in[2] - L[2][0] * z0 - L[2][1] * z1) * rd[2];
    z3 = (in[3] - L[3][0] * z0 - L[3][1] * z1 - L[3][2] * z2) * rd[3];
    z4 = (in[4] - L[4][0] * z0 - L[4][1] * z1 - L[4][2] * z2 - L[4][3] * z3) * rd[4];
    z5 = (in[5] - L[5][0] * z0 - L[5][1] * z1 - L[5][2] * z2 - L[5][3] * z3 - L[5][4] * z4) * rd[5];
    out[5] = z5 * rd[5];
    out[4] = (z4 - L[5][4] * out[5]) * rd[4];
    out[3] = (z3 - L[4][3] * out[4] - L[5][3] * out[5]) * rd[3];
    out[2] = (z2 - L[3][2] * out[3] - L[4][2] * out[4] - L[5][2] * out[5]) * rd[2];
    out[1] = (z1 - L[2][1] * out[2] - L[3][1] * out[3] - L[4][1] * out[4] - L[5][1] * out[5]) * rd[1];
    out[0] = (z0 - L[1][0] * out[1] - L[2][0] * out[2] - L[3][0] * out[3] - L[4][0] * out[4] - L[5][0] * out[5]) * rd[0];
}

/* Returns SYMGEN_OK or an error (state unchanged). */
__attribute__((noinline)) int lean_step(const symgen_planner_t *pl, lean_state_t *st, symgen_step_info_t *info)
{
    const int n = pl->n;
    const double dt = pl->config.dt, lam2 = pl->config.lambda * pl->config.lambda;
    const double t = (double)st->k * dt;
    symgen_terms_t T;
    double s, sdot, Mr[6][6], Lr[6][6], rd[6], x[6], y[6], b[6], qdot[SYMGEN_MAX_N], w0[3];
    double th[SYMGEN_MAX_N], mu, nrm;
    int i, j, it;
    const double *A;
    if (st->k >= pl->n_steps) return SYMGEN_ERR_DONE;
    info->k = st->k;
    info->t = t;
    if (symgen_profile_eval(pl->config.t_f, pl->config.t_s, t, &s, &sdot) != SYMGEN_OK) return SYMGEN_ERR_RANGE;
    {   /* path: p_d, R_d = Rot(u, s phi) R0e (once) */
        const double *u = pl->u_e, a = s * pl->phi_e, sn = sin(a), c1 = 1.0 - cos(a);
        double R[9];
        R[0] = 1.0 - c1 * (u[1] * u[1] + u[2] * u[2]);
        R[4] = 1.0 - c1 * (u[0] * u[0] + u[2] * u[2]);
        R[8] = 1.0 - c1 * (u[0] * u[0] + u[1] * u[1]);
        R[1] = sn * u[2] + c1 * u[0] * u[1];
        R[3] = -sn * u[2] + c1 * u[0] * u[1];
        R[2] = -sn * u[1] + c1 * u[0] * u[2];
        R[6] = sn * u[1] + c1 * u[0] * u[2];
        R[5] = sn * u[0] + c1 * u[1] * u[2];
        R[7] = -sn * u[0] + c1 * u[1] * u[2];
        for (j = 0; j < 3; ++j)
            for (i = 0; i < 3; ++i)
                info->R_d[i + 3 * j] = R[i] * pl->R0e[3 * j] + R[i + 3] * pl->R0e[1 + 3 * j] + R[i + 6] * pl->R0e[2 + 3 * j];
        for (i = 0; i < 3; ++i) {
            info->p_d[i] = pl->p0[i] + s * pl->d[i];
            b[i] = sdot * pl->d[i];
            b[3 + i] = (pl->u_e[i] * pl->phi_e) * sdot;
        }
    }
    if (BENCH_FN(_eval_terms)(st->quat, st->theta, &T) != 0) return SYMGEN_ERR_MODEL;
    if (!finite(6 * n, T.Jg) || !finite(3 * n, T.Jlm_w) || !finite(3, T.p_e) || !finite(9, T.R_e)) return SYMGEN_ERR_MODEL;
    memcpy(info->p_e, T.p_e, sizeof T.p_e);
    memcpy(info->R_e, T.R_e, sizeof T.R_e);
    A = T.Jg;
    /* M = A A^T + lambda^2 I: one triangle (21 dot products), row-major Mr[i][j], i >= j */
    for (j = 0; j < 6; ++j)
        for (i = j; i < 6; ++i) {
            double acc = 0.0;
            int k;
            for (k = 0; k < n; ++k) acc += A[i + 6 * k] * A[j + 6 * k];
            Mr[i][j] = acc;
        }
    for (i = 0; i < 6; ++i) Mr[i][i] += lam2;
    {   /* Cholesky with reciprocal pivots rd[j] = 1 / L_jj (Lr row-major, lower) */
        const double tr = Mr[0][0] + Mr[1][1] + Mr[2][2] + Mr[3][3] + Mr[4][4] + Mr[5][5];
        const double thr = 1e-13 * (tr / 6.0 > 2.2250738585072014e-308 ? tr / 6.0 : 2.2250738585072014e-308);
        int k;
        for (j = 0; j < 6; ++j) {
            double d = Mr[j][j];
            for (k = 0; k < j; ++k) d -= Lr[j][k] * Lr[j][k];
            if (!(d > thr) || !(d - d == 0.0)) return SYMGEN_ERR_FACTOR;
            Lr[j][j] = sqrt(d);
            rd[j] = 1.0 / Lr[j][j];
            for (i = j + 1; i < 6; ++i) {
                double acc = Mr[i][j];
                for (k = 0; k < j; ++k) acc -= Lr[i][k] * Lr[j][k];
                Lr[i][j] = acc * rd[j];
            }
        }
        for (i = 0; i < 6; ++i) x[i] = 0.40824829046386302; /* 1/sqrt(6) */
        for (it = 0; it < LEAN_SIGMA_SWEEPS; ++it) {
            solve6(Lr, rd, x, y);
            nrm = 0.0;
            for (i = 0; i < 6; ++i) nrm += y[i] * y[i];
            nrm = 1.0 / sqrt(nrm);
            for (i = 0; i < 6; ++i) x[i] = y[i] * nrm;
        }
        mu = 0.0;   /* x^T M_c x from the lower triangle */
        for (i = 0; i < 6; ++i) {
            double acc = 0.5 * Mr[i][i] * x[i];
            for (j = 0; j < i; ++j) acc += Mr[i][j] * x[j];
            mu += 2.0 * x[i] * acc;
        }
        mu -= lam2;
        info->sigma = mu > 0.0 ? sqrt(mu) : 0.0;
        info->lambda = pl->config.lambda;
        info->singular_region = info->sigma < pl->config.epsilon;
        solve6(Lr, rd, b, y);
    }
    for (j = 0; j < n; ++j) {
        const double *a = A + 6 * j;
        qdot[j] = a[0] * y[0] + a[1] * y[1] + a[2] * y[2] + a[3] * y[3] + a[4] * y[4] + a[5] * y[5];
    }
    for (i = 0; i < 6; ++i) {
        double acc = 0.0;
        for (j = 0; j < n; ++j) acc += A[i + 6 * j] * qdot[j];
        info->Aqdot[i] = acc;
        info->b[i] = b[i];
    }
    for (j = 0; j < n; ++j) info->qdot[j] = qdot[j];
    for (j = 0; j < n; ++j)
        if (fabs(qdot[j]) > pl->model->rate_limit[j]) return SYMGEN_ERR_RATE_LIMIT;
    for (i = 0; i < 3; ++i) {
        double acc = 0.0;
        for (j = 0; j < n; ++j) acc += T.Jlm_w[i + 3 * j] * qdot[j];
        w0[i] = acc;
    }
    for (j = 0; j < n; ++j) {
        th[j] = st->theta[j] + dt * qdot[j];
        if (th[j] < pl->model->lower[j] || th[j] > pl->model->upper[j]) return SYMGEN_ERR_JOINT_LIMIT;
    }
    {   /* q <- normalise(exp(w0 dt / 2) * q) */
        const double v0 = w0[0] * dt, v1 = w0[1] * dt, v2 = w0[2] * dt;
        const double nv = sqrt(v0 * v0 + v1 * v1 + v2 * v2);
        double aw, ax, ay, az, q0, q1, q2, q3, inv;
        const double *q = st->quat;
        if (nv < 1e-8) {
            aw = 1.0; ax = v0 / 2.0; ay = v1 / 2.0; az = v2 / 2.0;
        } else {
            const double sh = sin(nv / 2.0) / nv;
            aw = cos(nv / 2.0); ax = sh * v0; ay = sh * v1; az = sh * v2;
        }
        q0 = aw * q[0] - ax * q[1] - ay * q[2] - az * q[3];
        q1 = aw * q[1] + ax * q[0] + ay * q[3] - az * q[2];
        q2 = aw * q[2] - ax * q[3] + ay * q[0] + az * q[1];
        q3 = aw * q[3] + ax * q[2] - ay * q[1] + az * q[0];
        inv = 1.0 / sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
        st->quat[0] = q0 * inv; st->quat[1] = q1 * inv; st->quat[2] = q2 * inv; st->quat[3] = q3 * inv;
    }
    memcpy(st->theta, th, sizeof(double) * (size_t)n);
    st->k += 1;
    return SYMGEN_OK;
}

/* the planner set up by bench_planner_setup (bench_planner.c) */
const symgen_planner_t *bench_planner_initial(void);
static lean_state_t lean0, lean;
volatile double lean_sink;

static void lean_reset(void)
{
    const symgen_planner_t *pl = bench_planner_initial();
    int i;
    for (i = 0; i < pl->n; ++i) lean0.theta[i] = pl->theta[i];
    for (i = 0; i < 4; ++i) lean0.quat[i] = pl->quat[i];
    lean0.k = 0;
    lean = lean0;
}

void bench_lean_reset(void) { lean_reset(); }

/* usable only in mode 1, constant damping, Euler, K = 0 */
int bench_lean_supported(void)
{
    const symgen_planner_t *pl = bench_planner_initial();
    return pl->config.mode == 1 && pl->config.damping == SYMGEN_DAMPING_CONSTANT
        && pl->config.integrator == SYMGEN_INTEGRATOR_EULER && pl->config.feedback_gain == 0.0;
}

long bench_lean_run(long steps)
{
    const symgen_planner_t *pl = bench_planner_initial();
    symgen_step_info_t info;
    long i, ok = 0;
    for (i = 0; i < steps; ++i) {
        if (lean_step(pl, &lean, &info) == SYMGEN_OK) {
            ++ok;
        } else {
            lean = lean0;
        }
    }
    lean_sink = info.sigma;
    return ok;
}

double bench_lean_time(long steps)
{
    struct timespec t0, t1;
    lean_reset();
    clock_gettime(CLOCK_MONOTONIC, &t0);
    (void)bench_lean_run(steps);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / (double)steps;
}

/* Both implementations along the whole path from the same start: the largest difference
 * of theta, quat, qdot and sigma over all steps, or -1 if a status differed. */
double bench_lean_check(void)
{
    symgen_planner_t pl = *bench_planner_initial();
    symgen_step_info_t a, b;
    double worst = 0.0;
    int i, sa, sb;
    lean_reset();
    for (;;) {
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        sa = (int)symgen_planner_step(&pl, &a);
        sb = lean_step(bench_planner_initial(), &lean, &b);
        if (sa != sb) return -1.0;
        if (sa != SYMGEN_OK) break;
        for (i = 0; i < pl.n; ++i) {
            worst = fmax(worst, fabs(pl.theta[i] - lean.theta[i]));
            worst = fmax(worst, fabs(a.qdot[i] - b.qdot[i]));
        }
        for (i = 0; i < 4; ++i) worst = fmax(worst, fabs(pl.quat[i] - lean.quat[i]));
        worst = fmax(worst, fabs(a.sigma - b.sigma));
        for (i = 0; i < 9; ++i) worst = fmax(worst, fabs(a.R_d[i] - b.R_d[i]));
        for (i = 0; i < 6; ++i) worst = fmax(worst, fabs(a.Aqdot[i] - b.Aqdot[i]));
    }
    return worst;
}
