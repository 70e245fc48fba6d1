/* libFuzzer target over the planner's public API (symgen.h): init with an arbitrary
 * configuration, model limits, start state and model faults, then up to 200 steps with
 * observe / get_state / path / steps_total between them.
 *
 * Properties checked (a violation calls abort(), which libFuzzer reports as a crash; ASan
 * and UBSan report memory errors and undefined behaviour):
 *   - every call returns a status of symgen_status_t (0 or -1..-10);
 *   - after SYMGEN_OK from init: steps_total > 0, get_state returns the start state;
 *   - after SYMGEN_OK from step: the state and every output of the step are finite,
 *     | |q| - 1 | <= 1e-9 (1e-5 in float), lower <= theta <= upper, |qdot_i| <= rate_limit_i,
 *     and k advanced by one; after an error from step the state is unchanged;
 *   - observe / path outputs are finite when they return SYMGEN_OK;
 *   - NULL arguments give SYMGEN_ERR_NULL, a never-initialised planner SYMGEN_ERR_RANGE.
 *
 * Input: 8 header bytes, then values (1 tag byte + 8 bytes little-endian double; tag 0:
 * the double as is, tags 1..15: a table of special values, see special[]). Missing values
 * read as 0. Header:
 *   [0] mode (int8)  [1] damping (int8)  [2] integrator (int8)
 *   [3] n: 0 -> the model's 6, else (int8) value (out-of-range n must be refused)
 *   [4] model fault: low nibble kind (0 none, 1 eval returns nonzero, 2 NaN term, 3 Inf
 *       term, 4 huge terms 1e30, 5 zero Jg and H, 6 negative-zero / tiny terms), high nibble
 *       the number of evaluations before the fault starts
 *   [5] steps to attempt (at most 200)
 *   [6] flags: bit0 normalise quat0, bit1 normalise quat_base_target, bit2 build R_target
 *       from a normalised quaternion (4 values) instead of 9 raw values, bit3 NULL-argument
 *       checks, bit4 call observe and path between steps, bit5 re-initialise half-way from
 *       the planner's own theta, quat and config (aliasing inputs; mode 1 + [7] % 5)
 *   [7] term index (mod the number of reals in symgen_terms_t) that a NaN/Inf fault hits
 * Values, in order: dt, t_f, t_s, lambda, epsilon, lambda_max, feedback_gain, p_target[3],
 * R_target (9, or 4 with flag bit2), quat_base_target[4], theta0[6], quat0[4], lower[6],
 * upper[6], rate_limit[6], then one time per step for symgen_planner_path.
 * fuzz/make_seeds.py writes the committed seed corpus in this format. */
#include <stddef.h>
#include <stdint.h>
#ifdef FZ_VERBOSE /* -DFZ_VERBOSE: print what each input did (for checking the seeds) */
#include <stdio.h>
#define FZ_LOG(...) fprintf(stderr, __VA_ARGS__)
#else
#define FZ_LOG(...) ((void)0)
#endif
#include <stdlib.h>
#include <string.h>

#include "symgen.h"
#include "internal.h" /* the runtime's own helpers: symgen_k_finite, symgen_quat_to_matrix, SYMGEN_R */
#include "xu2008_model.h"

#define FZ_MAX_STEPS 200
#if SYMGEN_REAL_IS_FLOAT
#define FZ_QUAT_TOL 1e-5
#else
#define FZ_QUAT_TOL 1e-9
#endif

typedef struct {
    const uint8_t *p;
    size_t left;
} fz_stream_t;

static double special(int tag)
{
    volatile double zero = 0.0;
    switch (tag) {
    case 1: return 0.0;
    case 2: return -0.0;
    case 3: return 1.0;
    case 4: return -1.0;
    case 5: return zero / zero; /* NaN */
    case 6: return 1.0 / zero;  /* +Inf */
    case 7: return -1.0 / zero; /* -Inf */
    case 8: return 1e300;
    case 9: return -1e300;
    case 10: return 1e-300;
    case 11: return 4.9406564584124654e-324; /* smallest subnormal */
    case 12: return 3.4028234663852886e38;   /* FLT_MAX */
    case 13: return 0.01;
    case 14: return 20.0;
    default: return 5.0;
    }
}

static double next_value(fz_stream_t *s)
{
    uint8_t tag;
    uint64_t bits = 0;
    double d;
    int i;
    if (s->left == 0) {
        return 0.0;
    }
    tag = s->p[0];
    s->p++;
    s->left--;
    if (tag != 0 && tag < 16) {
        return special(tag);
    }
    for (i = 0; i < 8; ++i) {
        uint8_t b = 0;
        if (s->left > 0) {
            b = s->p[0];
            s->p++;
            s->left--;
        }
        bits |= (uint64_t)b << (8 * i);
    }
    memcpy(&d, &bits, sizeof d);
    return d;
}

static symgen_real next_real(fz_stream_t *s)
{
    return (symgen_real)next_value(s);
}

/* ---- a model around the generated xu2008 one, with fuzzed limits, n and faults */
static symgen_real fz_lower[SYMGEN_MAX_N], fz_upper[SYMGEN_MAX_N], fz_rate[SYMGEN_MAX_N];
static int fz_fault_kind, fz_fault_after, fz_fault_index, fz_evals;

static int fz_eval(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    int rc = xu2008_eval_terms(quat, theta, out);
    symgen_real *terms = (symgen_real *)(void *)out;
    const int count = (int)(sizeof *out / sizeof(symgen_real));
    int i;
    volatile symgen_real zero = SYMGEN_R(0.0);
    if (fz_evals++ < fz_fault_after || rc != 0) {
        return rc;
    }
    switch (fz_fault_kind) {
    case 1: return 7;
    case 2: terms[fz_fault_index % count] = zero / zero; break;
    case 3: terms[fz_fault_index % count] = SYMGEN_R(1.0) / zero; break;
    case 4:
        for (i = 0; i < count; ++i) {
            terms[i] = SYMGEN_R(1e30);
        }
        break;
    case 5:
        memset(out->Jg, 0, sizeof out->Jg);
        memset(out->H, 0, sizeof out->H);
        break;
    case 6:
        for (i = 0; i < count; ++i) {
            terms[i] *= SYMGEN_R(1e-30);
        }
        break;
    default: break;
    }
    return 0;
}

static int finite_n(int n, const symgen_real *x)
{
    return symgen_k_finite(n, x);
}

static void require(int cond)
{
    if (!cond) {
        abort();
    }
}

static void check_status(symgen_status_t st)
{
    require((int)st <= 0 && (int)st >= (int)SYMGEN_ERR_DONE);
}

static void normalise(int n, symgen_real *q)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        s += (double)q[i] * (double)q[i];
    }
    if (s > 0.0 && s - s == 0.0) {
        double r = SYMGEN_SQRT((symgen_real)s);
        for (i = 0; i < n; ++i) {
            q[i] = (symgen_real)((double)q[i] / (double)r);
        }
    }
}

/* Re-init from the planner's own theta, quat and config (aliasing inputs) with the mode
 * switched to `mode`: the same status as a re-init from copies of those inputs, and on
 * SYMGEN_OK the same bytes. Returns the planner's mode afterwards. */
static int reinit_aliased(symgen_planner_t *pl, const symgen_model_t *model, int mode)
{
    static symgen_planner_t ref;
    symgen_config_t c2 = pl->config;
    symgen_real th[SYMGEN_MAX_N], q[4];
    symgen_status_t st, st_ref;
    const int old_mode = pl->config.mode;
    c2.mode = mode;
    memcpy(th, pl->theta, sizeof th);
    memcpy(q, pl->quat, sizeof q);
    memcpy(&ref, pl, sizeof ref);
    st_ref = symgen_planner_init(&ref, model, &c2, th, q);
    pl->config.mode = mode;
    st = symgen_planner_init(pl, model, &pl->config, pl->theta, pl->quat);
    check_status(st);
    require(st == st_ref);
    FZ_LOG(" reinit %d", (int)st);
    if (st != SYMGEN_OK) {
        pl->config.mode = old_mode; /* init left the rest of the planner as it was */
        return old_mode;
    }
    require(memcmp(pl, &ref, sizeof ref) == 0);
    return mode;
}

/* The task dimension of a mode id, from the runtime's mode table (0: no such mode). */
static int mode_rows(int mode)
{
    symgen_mode_info_t mi;
    int32_t count = 0;
    int32_t i;
    require(symgen_mode_count(&count) == SYMGEN_OK && count > 0);
    for (i = 0; i < count; ++i) {
        require(symgen_mode_info(i, &mi) == SYMGEN_OK);
        if (mi.id == (int32_t)mode) {
            return (int)mi.m;
        }
    }
    return 0;
}

/* A successful step's info: finite, b and A qdot hold the mode's m rows and zeros after. */
static void check_info(int n, int m, const symgen_step_info_t *info)
{
    int i;
    require(m >= 1 && m <= SYMGEN_MAX_M);
    require(finite_n(n, info->qdot) && finite_n(m, info->b) && finite_n(m, info->Aqdot));
    for (i = m; i < SYMGEN_MAX_M; ++i) {
        require(info->b[i] == SYMGEN_R(0.0) && info->Aqdot[i] == SYMGEN_R(0.0));
    }
    require(SYMGEN_IS_FINITE(info->lambda) && SYMGEN_IS_FINITE(info->sigma) && SYMGEN_IS_FINITE(info->t));
    require(finite_n(3, info->p_e) && finite_n(9, info->R_e));
    require(finite_n(3, info->p_d) && finite_n(9, info->R_d));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t h[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    fz_stream_t s;
    symgen_model_t model;
    symgen_config_t cfg;
    symgen_planner_t pl, fresh;
    static symgen_planner_t pl2, pl3, snap;
    int others = 0;
    symgen_real theta0[SYMGEN_MAX_N], quat0[4];
    symgen_status_t st;
    int i, k, n, steps, flags;

    memcpy(h, data, size < 8 ? size : 8);
    s.p = data + (size < 8 ? size : 8);
    s.left = size < 8 ? 0 : size - 8;

    memset(&cfg, 0, sizeof cfg);
    memset(theta0, 0, sizeof theta0);
    cfg.mode = (int8_t)h[0];
    cfg.damping = (int8_t)h[1];
    cfg.integrator = (int8_t)h[2];
    n = h[3] == 0 ? XU2008_N : (int8_t)h[3];
    fz_fault_kind = h[4] & 0x0F;
    fz_fault_after = h[4] >> 4;
    fz_fault_index = h[7];
    fz_evals = 0;
    steps = h[5] > FZ_MAX_STEPS ? FZ_MAX_STEPS : h[5];
    flags = h[6];

    cfg.dt = next_real(&s);
    cfg.t_f = next_real(&s);
    cfg.t_s = next_real(&s);
    cfg.lambda = next_real(&s);
    cfg.epsilon = next_real(&s);
    cfg.lambda_max = next_real(&s);
    cfg.feedback_gain = next_real(&s);
    for (i = 0; i < 3; ++i) {
        cfg.p_target[i] = next_real(&s);
    }
    if (flags & 4) {
        symgen_real q[4];
        for (i = 0; i < 4; ++i) {
            q[i] = next_real(&s);
        }
        normalise(4, q);
        if (symgen_quat_to_matrix(q, cfg.R_target) != SYMGEN_OK) {
            memset(cfg.R_target, 0, sizeof cfg.R_target);
        }
    } else {
        for (i = 0; i < 9; ++i) {
            cfg.R_target[i] = next_real(&s);
        }
    }
    for (i = 0; i < 4; ++i) {
        cfg.quat_base_target[i] = next_real(&s);
    }
    if (flags & 2) {
        normalise(4, cfg.quat_base_target);
    }
    for (i = 0; i < XU2008_N; ++i) {
        theta0[i] = next_real(&s);
    }
    for (i = 0; i < 4; ++i) {
        quat0[i] = next_real(&s);
    }
    if (flags & 1) {
        normalise(4, quat0);
    }
    for (i = 0; i < SYMGEN_MAX_N; ++i) {
        fz_lower[i] = i < XU2008_N ? next_real(&s) : SYMGEN_R(-1.0);
    }
    for (i = 0; i < SYMGEN_MAX_N; ++i) {
        fz_upper[i] = i < XU2008_N ? next_real(&s) : SYMGEN_R(1.0);
    }
    for (i = 0; i < SYMGEN_MAX_N; ++i) {
        fz_rate[i] = i < XU2008_N ? next_real(&s) : SYMGEN_R(1.0);
    }
    model.name = "fuzz";
    model.n = n;
    model.eval_terms = fz_eval;
    model.lower = fz_lower;
    model.upper = fz_upper;
    model.rate_limit = fz_rate;
    model.abi = SYMGEN_ABI;
    /* the generated model's DLS kernels where n is the generated one's (init refuses them
     * for another n: that refusal is a unit test's, runtime_c/tests/test_planner_init.c) */
    model.n_dls = (n == XU2008_N) ? xu2008_model.n_dls : 0;
    model.dls = (n == XU2008_N) ? xu2008_model.dls : NULL;

    if (flags & 8) {
        symgen_step_info_t info;
        int32_t kk;
        require(symgen_planner_init(NULL, &model, &cfg, theta0, quat0) == SYMGEN_ERR_NULL);
        require(symgen_planner_init(&fresh, NULL, &cfg, theta0, quat0) == SYMGEN_ERR_NULL);
        require(symgen_planner_init(&fresh, &model, NULL, theta0, quat0) == SYMGEN_ERR_NULL);
        require(symgen_planner_init(&fresh, &model, &cfg, NULL, quat0) == SYMGEN_ERR_NULL);
        require(symgen_planner_init(&fresh, &model, &cfg, theta0, NULL) == SYMGEN_ERR_NULL);
        require(symgen_planner_step(NULL, &info) == SYMGEN_ERR_NULL);
        memset(&fresh, 0, sizeof fresh);
        require(symgen_planner_step(&fresh, &info) == SYMGEN_ERR_RANGE);
        require(symgen_planner_get_state(&fresh, NULL, NULL, &kk) == SYMGEN_ERR_RANGE);
    }

    st = symgen_planner_init(&pl, &model, &cfg, theta0, quat0);
    check_status(st);
    FZ_LOG("init %d", (int)st);
    if (st != SYMGEN_OK) {
        FZ_LOG("\n");
        return 0;
    }
    {
        int32_t total = 0, k0 = -1;
        symgen_real th[SYMGEN_MAX_N], q[4];
        require(symgen_planner_steps_total(&pl, &total) == SYMGEN_OK && total > 0);
        require(symgen_planner_get_state(&pl, th, q, &k0) == SYMGEN_OK && k0 == 0);
        require(memcmp(th, theta0, (size_t)n * sizeof(symgen_real)) == 0);
    }
    if (flags & 128) {
        symgen_config_t c2 = cfg;
        symgen_status_t s2, s3;
        c2.mode = 1 + (int)((h[7] / 5) % 5);
        memcpy(&snap, &pl, sizeof snap);
        s2 = symgen_planner_init(&pl2, &model, &c2, theta0, quat0);
        s3 = symgen_planner_init(&pl3, &model, &c2, theta0, quat0);
        check_status(s2);
        require(memcmp(&snap, &pl, sizeof snap) == 0);
        require(s2 == s3 || fz_fault_kind != 0);
        others = (s2 == SYMGEN_OK) && (s3 == SYMGEN_OK);
        FZ_LOG(" others %d", (int)s2);
    }
    for (k = 0; k < steps; ++k) {
        symgen_step_info_t info;
        symgen_real before_theta[SYMGEN_MAX_N], before_quat[4];
        int32_t before_k;
        double norm;
        if ((flags & 32) && (k == steps / 2)) {
            cfg.mode = reinit_aliased(&pl, &model, 1 + (int)(h[7] % 5));
        }
        before_k = pl.k;
        memcpy(before_theta, pl.theta, sizeof before_theta);
        memcpy(before_quat, pl.quat, sizeof before_quat);
        if (flags & 16) {
            symgen_step_info_t obs;
            symgen_real p_d[3], R_d[9], v_d[3], w_d[3], w0_d[3];
            st = symgen_planner_observe(&pl, &obs);
            check_status(st);
            if (st == SYMGEN_OK) {
                require(finite_n(3, obs.p_e) && finite_n(9, obs.R_e));
                require(finite_n(3, obs.p_d) && finite_n(9, obs.R_d));
            }
            st = symgen_planner_path(&pl, next_real(&s), p_d, R_d, v_d, w_d, w0_d);
            check_status(st);
            if (st == SYMGEN_OK) {
                require(finite_n(3, p_d) && finite_n(9, R_d) && finite_n(3, v_d));
                require(finite_n(3, w_d) && finite_n(3, w0_d));
            }
        }
        st = symgen_planner_step(&pl, &info);
        check_status(st);
        FZ_LOG(" %d", (int)st);
        if (others) {
            symgen_step_info_t i2, i3;
            symgen_status_t s2, s3;
            memcpy(&snap, &pl, sizeof snap);
            s2 = symgen_planner_step(&pl2, &i2);
            check_status(s2);
            require(memcmp(&snap, &pl, sizeof snap) == 0); /* the first planner untouched */
            s3 = symgen_planner_step(&pl3, &i3);
            check_status(s3);
            if (fz_fault_kind == 0) {
                require(s2 == s3 && pl2.k == pl3.k);
                require(memcmp(pl2.theta, pl3.theta, sizeof pl2.theta) == 0);
                require(memcmp(pl2.quat, pl3.quat, sizeof pl2.quat) == 0);
            }
            if (s2 == SYMGEN_OK) {
                require(finite_n(n, pl2.theta) && finite_n(4, pl2.quat));
            }
        }
        if (st != SYMGEN_OK) {
            require(memcmp(before_theta, pl.theta, sizeof before_theta) == 0);
            require(memcmp(before_quat, pl.quat, sizeof before_quat) == 0 && pl.k == before_k);
            if (st == SYMGEN_ERR_DONE) {
                break;
            }
            continue; /* a failed step leaves the state: stepping again must be safe too */
        }
        require(pl.k == before_k + 1);
        require(finite_n(n, pl.theta) && finite_n(4, pl.quat));
        check_info(n, mode_rows(cfg.mode), &info);
        norm = 0.0;
        for (i = 0; i < 4; ++i) {
            norm += (double)pl.quat[i] * (double)pl.quat[i];
        }
        norm = (double)SYMGEN_SQRT((symgen_real)norm);
        require(norm - 1.0 <= FZ_QUAT_TOL && 1.0 - norm <= FZ_QUAT_TOL);
        for (i = 0; i < n; ++i) {
            require(pl.theta[i] >= fz_lower[i] && pl.theta[i] <= fz_upper[i]);
            require(SYMGEN_FABS(info.qdot[i]) <= fz_rate[i]);
        }
    }
    FZ_LOG("\n");
    return 0;
}
