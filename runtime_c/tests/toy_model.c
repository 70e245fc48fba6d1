/* Toy models for the runtime tests: see toy_model.h. */
#include "toy_model.h"

#include <float.h>
#include <math.h>

/* the toy model needs only the public header (it is also built outside the runtime's
 * tests, e.g. by tests/nlp/test_nlp.py) */
#define TOY_R(x) ((symgen_real)(x))
#if SYMGEN_REAL_IS_FLOAT
#define TOY_SIN(x) sinf(x)
#define TOY_COS(x) cosf(x)
#define TOY_REAL_MAX FLT_MAX
#else
#define TOY_SIN(x) sin(x)
#define TOY_COS(x) cos(x)
#define TOY_REAL_MAX DBL_MAX
#endif

static const symgen_real HS_DIAG[3] = { TOY_R(3.0), TOY_R(2.8), TOY_R(3.2) };

/* H, 3x6 row-major for readability */
static const symgen_real H_ROWS[3][6] = {
    { TOY_R(0.2), TOY_R(0.0), TOY_R(0.0), TOY_R(1.0), TOY_R(0.1), TOY_R(0.0) },
    { TOY_R(0.0), TOY_R(0.2), TOY_R(0.0), TOY_R(0.0), TOY_R(1.0), TOY_R(0.1) },
    { TOY_R(0.0), TOY_R(0.0), TOY_R(0.2), TOY_R(0.1), TOY_R(0.0), TOY_R(1.0) },
};

static void zero_terms(symgen_terms_t *out)
{
    int i;
    for (i = 0; i < 9; ++i) {
        out->Hs[i] = TOY_R(0.0);
        out->R_e[i] = TOY_R(0.0);
    }
    for (i = 0; i < 3 * SYMGEN_MAX_N; ++i) {
        out->H[i] = TOY_R(0.0);
        out->Jlm_w[i] = TOY_R(0.0);
    }
    for (i = 0; i < 6 * SYMGEN_MAX_N; ++i) {
        out->Jg[i] = TOY_R(0.0);
    }
    for (i = 0; i < 3; ++i) {
        out->p_e[i] = TOY_R(0.0);
        out->r_0[i] = TOY_R(0.0);
    }
}

/* The 6-joint kinematics (writes columns 0..5). */
static void eval6(const symgen_real *theta, symgen_terms_t *out)
{
    const symgen_real ca = TOY_COS(theta[3]);
    const symgen_real sa = TOY_SIN(theta[3]);
    const symgen_real cb = TOY_COS(theta[4]);
    const symgen_real sb = TOY_SIN(theta[4]);
    const symgen_real cg = TOY_COS(theta[5]);
    const symgen_real sg = TOY_SIN(theta[5]);
    int i;
    int j;
    zero_terms(out);
    for (i = 0; i < 3; ++i) {
        out->Hs[i + 3 * i] = HS_DIAG[i];
        for (j = 0; j < 6; ++j) {
            out->H[i + 3 * j] = H_ROWS[i][j];
            out->Jlm_w[i + 3 * j] = -H_ROWS[i][j] / HS_DIAG[i];
        }
    }
    out->p_e[0] = TOY_R(0.8) + theta[0] + TOY_R(0.1) * theta[3];
    out->p_e[1] = TOY_R(0.1) + theta[1] + TOY_R(0.1) * theta[4];
    out->p_e[2] = TOY_R(0.5) + theta[2] + TOY_R(0.1) * theta[5];
    /* R = Rz(a) Ry(b) Rx(g), column-major */
    out->R_e[0] = ca * cb;
    out->R_e[1] = sa * cb;
    out->R_e[2] = -sb;
    out->R_e[3] = ca * sb * sg - sa * cg;
    out->R_e[4] = sa * sb * sg + ca * cg;
    out->R_e[5] = cb * sg;
    out->R_e[6] = ca * sb * cg + sa * sg;
    out->R_e[7] = sa * sb * cg - ca * sg;
    out->R_e[8] = cb * cg;
    /* Jg: linear rows */
    for (i = 0; i < 3; ++i) {
        out->Jg[i + 6 * i] = TOY_R(1.0);
        out->Jg[i + 6 * (3 + i)] = TOY_R(0.1);
    }
    /* angular rows: w = ez a' + Rz(a) ey b' + Rz(a) Ry(b) ex g' */
    out->Jg[5 + 6 * 3] = TOY_R(1.0);
    out->Jg[3 + 6 * 4] = -sa;
    out->Jg[4 + 6 * 4] = ca;
    out->Jg[3 + 6 * 5] = ca * cb;
    out->Jg[4 + 6 * 5] = sa * cb;
    out->Jg[5 + 6 * 5] = -sb;
    out->r_0[0] = TOY_R(-0.05);
}

int toy_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    if ((quat == 0) || (theta == 0) || (out == 0)) {
        return 1;
    }
    eval6(theta, out);
    return 0;
}

#if SYMGEN_MAX_N >= 7
/* A seventh joint that moves the end effector along x and the base a little. */
static int toy7_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    int i;
    if ((quat == 0) || (theta == 0) || (out == 0)) {
        return 1;
    }
    eval6(theta, out);
    out->p_e[0] += TOY_R(0.5) * theta[6];
    out->Jg[0 + 6 * 6] = TOY_R(0.5);
    out->Jg[5 + 6 * 6] = TOY_R(0.3);
    for (i = 0; i < 3; ++i) {
        out->H[i + 3 * 6] = TOY_R(0.05);
        out->Jlm_w[i + 3 * 6] = TOY_R(-0.05) / HS_DIAG[i];
    }
    return 0;
}
#endif

static int singular_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    int i;
    if (toy_eval_terms(quat, theta, out) != 0) {
        return 1;
    }
    for (i = 0; i < 6; ++i) {
        out->Jg[i + 6 * 1] = out->Jg[i + 6 * 0];
    }
    return 0;
}

static int fail_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    (void)quat;
    (void)theta;
    (void)out;
    return 1;
}

static int nan_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    symgen_real zero = TOY_R(0.0);
    if (toy_eval_terms(quat, theta, out) != 0) {
        return 1;
    }
    out->Jg[7] = zero / zero;
    return 0;
}

/* toy_late_nan_model: the toy until toy_nan_after evaluations have run, then a NaN in the
 * term toy_nan_term (0 J_g, 1 J_lm,w, 2 p_e, 3 R_e, 4 H, 5 H_s) at every evaluation */
int toy_nan_term = 0;
int toy_nan_after = 0;
static int late_nan_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    symgen_real zero = TOY_R(0.0);
    symgen_real *where[6];
    if (toy_eval_terms(quat, theta, out) != 0) {
        return 1;
    }
    where[0] = &out->Jg[13];
    where[1] = &out->Jlm_w[4];
    where[2] = &out->p_e[1];
    where[3] = &out->R_e[5];
    where[4] = &out->H[7];
    where[5] = &out->Hs[2];
    if (toy_nan_after > 0) {
        --toy_nan_after;
    } else {
        *where[toy_nan_term] = zero / zero;
    }
    return 0;
}

static int late_fail_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    if ((theta != 0) && (theta[0] > TOY_R(0.105))) {
        return 1;
    }
    return toy_eval_terms(quat, theta, out);
}

/* toy_overflow_model: once theta[0] > 0.105, p_e[0] is a tenth of the largest real (finite,
 * and so is b = v_d + K (p_d - p_e)) and the position rows of J_g are scaled by 1e-3: the
 * DLS solve (about 500 b) overflows while every term and b are finite */
static int overflow_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    int i;
    int j;
    if (toy_eval_terms(quat, theta, out) != 0) {
        return 1;
    }
    if (theta[0] > TOY_R(0.105)) {
        out->p_e[0] = TOY_REAL_MAX / TOY_R(10.0);
        for (j = 0; j < 6; ++j) {
            for (i = 0; i < 3; ++i) {
                out->Jg[i + 6 * j] *= TOY_R(1e-3);
            }
        }
    }
    return 0;
}

#define WIDE TOY_R(10.0)
static const symgen_real LOWER[7] = { -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE };
static const symgen_real UPPER[7] = { WIDE, WIDE, WIDE, WIDE, WIDE, WIDE, WIDE };
static const symgen_real RATE[7] = { TOY_R(5.0), TOY_R(5.0), TOY_R(5.0), TOY_R(5.0),
                                     TOY_R(5.0), TOY_R(5.0), TOY_R(5.0) };
static const symgen_real SLOW[6] = { TOY_R(0.02), TOY_R(0.02), TOY_R(0.02),
                                     TOY_R(0.02), TOY_R(0.02), TOY_R(0.02) };
static const symgen_real TINY_RATE[6] = { TOY_R(1e-9), TOY_R(1e-9), TOY_R(1e-9),
                                          TOY_R(1e-9), TOY_R(1e-9), TOY_R(1e-9) };
static const symgen_real TIGHT_UPPER[6] = { TOY_R(0.102), WIDE, WIDE, WIDE, WIDE, WIDE };
static const symgen_real TIGHT_LOWER[6] = { TOY_R(-1.0), -WIDE, -WIDE, -WIDE, -WIDE, -WIDE };

const symgen_model_t toy_model = { "toy", 6, 1, toy_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
#if SYMGEN_MAX_N >= 7
const symgen_model_t toy_model7 = { "toy7", 7, 1, toy7_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
#else
const symgen_model_t toy_model7 = { "toy7", 6, 1, toy_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
#endif
const symgen_model_t toy_singular_model = { "toy_singular", 6, 1, singular_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_fail_model = { "toy_fail", 6, 1, fail_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_nan_model = { "toy_nan", 6, 1, nan_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_late_nan_model = { "toy_late_nan", 6, 1, late_nan_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_overflow_model = { "toy_overflow", 6, 1, overflow_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_late_fail_model = { "toy_late_fail", 6, 1, late_fail_eval_terms, LOWER, UPPER, RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_slow_model = { "toy_slow", 6, 1, toy_eval_terms, LOWER, UPPER, SLOW, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_tiny_rate_model = { "toy_tiny_rate", 6, 1, toy_eval_terms, LOWER, UPPER, TINY_RATE, 0, NULL, SYMGEN_ABI };
const symgen_model_t toy_tight_model = { "toy_tight", 6, 1, toy_eval_terms, TIGHT_LOWER, TIGHT_UPPER, RATE, 0, NULL, SYMGEN_ABI };

#if (SYMGEN_MAX_EE >= 2) && (SYMGEN_MAX_N >= 12)
/* Two end effectors (k = 2): end effector 0 is the 6-joint toy on joints 0-5, end effector 1
 * the same kinematics on joints 6-11 from another start point, J_g (12 x n) block diagonal;
 * with n = 16, joint 12 moves end effector 0 along z, joint 13 end effector 1, and 14, 15
 * only the base (reaction wheels), so that the 15 rows of both poses with the base held
 * have full rank. H = [H_6, 0.5 H_6, H16], Jlm_w = -Hs^-1 H. */
static const symgen_real H16[3][4] = {
    { TOY_R(0.05), TOY_R(0.0), TOY_R(2.0), TOY_R(0.0) },
    { TOY_R(0.0), TOY_R(0.05), TOY_R(0.0), TOY_R(2.0) },
    { TOY_R(0.6), TOY_R(0.0), TOY_R(0.4), TOY_R(0.4) },
};
static void eval_dual(const symgen_real *theta, int n, symgen_terms_t *out)
{
    symgen_terms_t one;
    int i;
    int j;
    eval6(&theta[6], &one);   /* end effector 1's block, from joints 6-11 */
    eval6(theta, out);        /* Hs, H, Jlm_w, r_0 and end effector 0's block */
    for (j = 5; j >= 0; --j) { /* J_g 6 x 6 (leading dimension 6) -> 12 x n (leading 12) */
        for (i = 0; i < 6; ++i) {
            out->Jg[i + 12 * j] = out->Jg[i + 6 * j];
        }
    }
    for (j = 0; j < 6; ++j) {
        for (i = 0; i < 6; ++i) {
            out->Jg[6 + i + 12 * j] = TOY_R(0.0);
            out->Jg[i + 12 * (6 + j)] = TOY_R(0.0);
            out->Jg[6 + i + 12 * (6 + j)] = one.Jg[i + 6 * j];
        }
    }
    for (j = 12; j < n; ++j) {
        for (i = 0; i < 12; ++i) {
            out->Jg[i + 12 * j] = TOY_R(0.0);
        }
    }
    if (n > 12) {
        out->Jg[2 + 12 * 12] = TOY_R(0.2);   /* joint 12: end effector 0 along z */
        out->Jg[8 + 12 * 13] = TOY_R(-0.2);  /* joint 13: end effector 1 along z */
    }
    for (i = 0; i < 3; ++i) {
        out->p_e[3 + i] = one.p_e[i] + ((i == 1) ? TOY_R(-0.6) : TOY_R(0.0));
    }
    if (n > 12) {
        out->p_e[2] += TOY_R(0.2) * theta[12];
        out->p_e[5] -= TOY_R(0.2) * theta[13];
    }
    for (i = 0; i < 9; ++i) {
        out->R_e[9 + i] = one.R_e[i];
    }
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 6; ++j) {
            out->H[i + 3 * (6 + j)] = TOY_R(0.5) * H_ROWS[i][j];
            out->Jlm_w[i + 3 * (6 + j)] = -(TOY_R(0.5) * H_ROWS[i][j]) / HS_DIAG[i];
        }
        for (j = 12; j < n; ++j) {
            out->H[i + 3 * j] = H16[i][j - 12];
            out->Jlm_w[i + 3 * j] = -H16[i][j - 12] / HS_DIAG[i];
        }
    }
}

static int dual_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    if ((quat == 0) || (theta == 0) || (out == 0)) {
        return 1;
    }
    eval_dual(theta, 12, out);
    return 0;
}

static const symgen_real LOWER16[16] = { -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE,
                                         -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE, -WIDE };
static const symgen_real UPPER16[16] = { WIDE, WIDE, WIDE, WIDE, WIDE, WIDE, WIDE, WIDE,
                                         WIDE, WIDE, WIDE, WIDE, WIDE, WIDE, WIDE, WIDE };
static const symgen_real RATE16[16] = { TOY_R(5.0), TOY_R(5.0), TOY_R(5.0), TOY_R(5.0),
                                        TOY_R(5.0), TOY_R(5.0), TOY_R(5.0), TOY_R(5.0),
                                        TOY_R(5.0), TOY_R(5.0), TOY_R(5.0), TOY_R(5.0),
                                        TOY_R(5.0), TOY_R(5.0), TOY_R(5.0), TOY_R(5.0) };
const symgen_model_t toy_dual_model = { "toy_dual", 12, 2, dual_eval_terms, LOWER16, UPPER16, RATE16, 0, NULL, SYMGEN_ABI };

#if SYMGEN_MAX_N >= 16
static int dual16_eval_terms(const symgen_real quat[4], const symgen_real *theta, symgen_terms_t *out)
{
    if ((quat == 0) || (theta == 0) || (out == 0)) {
        return 1;
    }
    eval_dual(theta, 16, out);
    return 0;
}
const symgen_model_t toy_dual16_model = { "toy_dual16", 16, 2, dual16_eval_terms, LOWER16, UPPER16, RATE16, 0, NULL, SYMGEN_ABI };
#endif
#endif
