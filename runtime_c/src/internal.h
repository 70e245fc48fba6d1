/* Private header of the symgen runtime (not installed; runtime_c/src is the private
 * include directory): scalar helpers, the internal kernels and helpers shared by the
 * planner and the playback. Nothing here is part of the public API (include/symgen.h). */
#ifndef SYMGEN_INTERNAL_H
#define SYMGEN_INTERNAL_H

#include <float.h>
#include <math.h>
#include <stddef.h>

#include "symgen.h"

/* ======================================================================== scalar macros (were symgen_math.h) */

/* Precision-independent scalar helpers for the symgen runtime.
 *
 * Every literal goes through SYMGEN_R() and every libm call through the SYMGEN_<FN>()
 * macros below, so the same source builds warning-free in double and, with
 * -DSYMGEN_USE_FLOAT, in float without any implicit promotion to double. */

/* A literal in the runtime's precision. */
#define SYMGEN_R(x) ((symgen_real)(x))

#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_SQRT(x) sqrtf(x)
#define SYMGEN_SIN(x) sinf(x)
#define SYMGEN_COS(x) cosf(x)
#define SYMGEN_ATAN2(y, x) atan2f((y), (x))
#define SYMGEN_FABS(x) fabsf(x)
#define SYMGEN_HYPOT(x, y) hypotf((x), (y))
#define SYMGEN_FLOOR(x) floorf(x)
#define SYMGEN_REAL_TINY FLT_MIN    /* smallest positive normal number */
#define SYMGEN_REAL_MAX FLT_MAX
#define SYMGEN_REAL_EPS FLT_EPSILON
#define SYMGEN_PI SYMGEN_R(3.14159265358979323846)
#else
#define SYMGEN_SQRT(x) sqrt(x)
#define SYMGEN_SIN(x) sin(x)
#define SYMGEN_COS(x) cos(x)
#define SYMGEN_ATAN2(y, x) atan2((y), (x))
#define SYMGEN_FABS(x) fabs(x)
#define SYMGEN_HYPOT(x, y) hypot((x), (y))
#define SYMGEN_FLOOR(x) floor(x)
#define SYMGEN_REAL_TINY DBL_MIN
#define SYMGEN_REAL_MAX DBL_MAX
#define SYMGEN_REAL_EPS DBL_EPSILON
#define SYMGEN_PI SYMGEN_R(3.14159265358979323846)
#endif

/* True when x, as a symgen_real, is neither NaN nor +-Inf. Written as x - x == 0 (NaN - NaN
 * and Inf - Inf are NaN) so that it needs no isfinite() and no promotion in the float
 * build. The cast rounds an expression a compiler evaluates in a wider type
 * (FLT_EVAL_METHOD 1 or 2: x87, s390x float) to symgen_real first, so that a value that
 * overflows symgen_real is not finite (C99 5.2.4.2.2: casts remove the excess range; GCC
 * in -std=c99 does, docs/firmware-flags.md). Requires IEEE semantics: do not build the
 * runtime with -ffast-math / -ffinite-math-only. */
#define SYMGEN_IS_FINITE(x) ((((symgen_real)(x)) - ((symgen_real)(x))) == SYMGEN_R(0.0))

/* ... so a build with value-unsafe floating point is refused, however it was asked for
 * (-ffast-math, --fast-math, -Ofast, a response file: GCC and Clang define these). */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "symgen runtime: built with -ffast-math or -ffinite-math-only; its NaN checks, compensated sums and argument reduction need IEEE arithmetic (docs/firmware-flags.md)"
#endif

/* Squares that underflow into denormals change a sum of n squares by at most n 2^-1075
 * (float: n 2^-150); relative to a sum at or above this bound (2^-970, float 2^-103) that
 * is n 2^-105 (n 2^-47), far below rounding: symgen_k_norm uses the plain formula there. */
#define SYMGEN_NORM_SAFE_MIN (SYMGEN_REAL_TINY / SYMGEN_REAL_EPS)

/* Tolerance on |q| - 1 for an input quaternion, on |u| - 1 for an input axis and on the
 * orthonormality of an input rotation matrix (docs/planner.md: 1e-6). */
#define SYMGEN_UNIT_TOL SYMGEN_R(1e-6)

/* Tolerance on the orthonormality of the model's own R_e at init: it catches a model that is
 * wrong (a scaled or sheared matrix), not rounding, which a float model of a long chain
 * accumulates beyond SYMGEN_UNIT_TOL (64 products of rotations: ~1e-5). */
#define SYMGEN_MODEL_ROT_TOL SYMGEN_R(1e-3)

/* ======================================================================== checked functions
 * (what is left of the public symgen_dls.h, symgen_linalg.h, symgen_quat.h,
 * symgen_profile.h; CHANGELOG.md): the validations and set-up computations of
 * symgen_planner_init, which validate their arguments. Everything the step runs is a kernel
 * (below); the unit tests call the kernels. */

/* ---- DLS options ---- */

typedef struct {
    int damping;             /* SYMGEN_DAMPING_* */
    symgen_real lambda;      /* constant damping factor, 0 <= lambda < 1 */
    symgen_real epsilon;     /* singular-region threshold on sigma, > 0 */
    symgen_real lambda_max;  /* adaptive ceiling, 0 <= lambda_max < 1 (> 0 for adaptive) */
} symgen_dls_options_t;

/* SYMGEN_OK for valid options: SYMGEN_ERR_NULL, SYMGEN_ERR_MODE (damping),
 * SYMGEN_ERR_NONFINITE, SYMGEN_ERR_RANGE (the ranges above) otherwise. */
symgen_status_t symgen_dls_options_check(const symgen_dls_options_t *opt);

/* ---- the Cholesky pivot rule and the sigma estimate (constants of the DLS kernels) ---- */

/* Pivot rule (docs/planner.md step 6): a pivot d_j = R_jj^2 of the QR factor of
 * [A^T; lambda I] (the Cholesky pivot of M_c = A A^T + lambda^2 I) must be finite and
 * > SYMGEN_PIVOT_REL * max((M_c)_jj, SYMGEN_REAL_TINY), (M_c)_jj = |a_j|^2 + lambda^2: the
 * squared sine of the angle between row j of [A, lambda I] and the rows before it, so the
 * rule is invariant to row scaling, as the factorisation is. R_jj carries an absolute error
 * of O(u |a_j|) (column-wise backward stability), so the float build refuses a sine below
 * 1e-6 (about 8 FLT_EPSILON: 1e-12 on the square); the double build keeps the contract's
 * 1e-13 (a sine of 3e-7). */
#ifndef SYMGEN_PIVOT_REL
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_PIVOT_REL 1e-12
#else
#define SYMGEN_PIVOT_REL 1e-13
#endif
#endif

/* Inverse-iteration sweeps of the smallest-singular-value estimate (docs/planner.md step 4). */
#define SYMGEN_SIGMA_ITERATIONS 8
/* The long sums of the DLS kernels (the QR factor's column norms and dot products, its
 * apply, the sigma bound's Frobenius norms) run as this many independent accumulators
 * (term p into accumulator p mod SYMGEN_SUM_ACC, combined pairwise: ((a0 + a1) + (a2 + a3)))
 * instead of one serial chain (issue 13); runtime_c/gen_kernels.py SUM_ACC writes the
 * unrolled kernels for the same number. */
#define SYMGEN_SUM_ACC 2

/* The largest task dimension whose m-only DLS kernels (solves, sigma) run as the unrolled
 * code of kernels_unrolled.h (m = 6, 9, 12, 15; the loops for the others): by default every
 * size the build holds. The larger ones are big (Cortex-M4 text: m = 9 +6.7 KB, 12 +19.6 KB,
 * 15 +41.7 KB over the m = 6 build) and pay in the several-end-effector modes (the dual-arm
 * robot's 15-row mode: -28% instructions per step); a firmware short of flash sets
 * -DSYMGEN_UNROLL_MAX_M=6 (or 9, 12) for the runtime. */
#ifndef SYMGEN_UNROLL_MAX_M
#define SYMGEN_UNROLL_MAX_M SYMGEN_MAX_M
#endif

/* ---- quaternions and rotations ---- */

/* Quaternions and rotations (docs/planner.md "Conventions").
 *
 * Quaternions are [w, x, y, z]; R(q) maps base-frame vectors to the inertial frame.
 * Matrices are 3x3 column-major (element (i, j) at [i + 3 * j]). Z-Y-X Euler angles
 * [alpha, beta, gamma] (rad): R = Rz(alpha) Ry(beta) Rx(gamma).
 *
 * The checked functions validate their inputs (NULL, NaN/Inf, and the documented ranges)
 * and write their outputs only on SYMGEN_OK; outputs may alias inputs. */

/* Within this of a half turn (|sin phi|) symgen_axis_angle gives the axis a fixed sign (the
 * first component above 1/4 positive) instead of e's, which is rounding noise there
 * (float: ~3e-7); the same in both precisions and in the reference
 * (symgen.rotations.HALF_TURN_EPS), so that float and double plan the same way
 * (docs/planner.md "Path profile"). Only within float's noise of the band's edge can they
 * still decide differently: the edge is put where no round value lies (1e-5 rad, 4e-6 and
 * 5e-6 rad, 0.0002 and 0.0003 deg are each at least 5e-7 away). */
#define SYMGEN_HALF_TURN_EPS 4.5e-6
/* |s - 1| up to which symgen_k_quat_normalize and symgen_k_quat_advance take their near-unit
 * form (s = |q|^2): 2^-27
 * (float 2^-13), where the form's truncation error 3 e^2 / 8 is below 0.19 (float 0.09)
 * of the unit roundoff. */
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_NEAR_UNIT SYMGEN_R(1.220703125e-4)
#else
#define SYMGEN_NEAR_UNIT SYMGEN_R(7.450580596923828125e-9)
#endif
/* Up to this (|v| / 2)^2 the exponential increment uses its Taylor series in (|v| / 2)^2
 * through the 8th power: the first term left out, (|v|/2)^10 / 10!, is below 2.8e-17 of the
 * result (1/4 double ulp), so the series is as exact as cos and sin, without sqrt, division
 * or libm (|v| = |w0| dt <= 0.2 rad per step). */
#define SYMGEN_EXP_SERIES_MAX 1e-2

/* R = R(q / |q|). SYMGEN_ERR_RANGE unless | |q| - 1 | <= 1e-6. */
symgen_status_t symgen_quat_to_matrix(const symgen_real q[4], symgen_real R[9]);

/* Exact axis-angle (u, phi) of D = Rf R0^T, so Rf = Rot(u, phi) R0 (docs/planner.md "Path
 * profile"): e = vee((D - D^T)/2), c = (tr D - 1)/2. Up to 90 degrees (c >= 0): u = e/|e|,
 * phi = atan2(|e|, c) (e = 0: phi = 0, u = [1, 0, 0]). Beyond: u = the column of
 * (D + D^T)/2 - c I of the largest diagonal entry (first on ties), normalised, with the sign
 * that makes u . e positive, or within SYMGEN_HALF_TURN_EPS of a half turn the sign that
 * makes u's first component above 1/4 positive; phi = pi - atan2(u . e, -c). The norms are
 * scaled (symgen_k_norm: no zero axis when |e|^2 overflows). SYMGEN_ERR_NONFINITE for
 * NaN/Inf inputs or when D, e or c overflow; SYMGEN_ERR_RANGE when no unit axis results
 * (D far from a rotation). On SYMGEN_OK u is unit within 1e-6 and phi is in
 * [0, pi + SYMGEN_HALF_TURN_EPS] when R0 and Rf are rotations to rounding; a D off a
 * rotation (e and c inconsistent) can put phi beyond that in the half-turn band (a fuzzing
 * audit: pi + 3.6e-3 for an Rf that symgen_rotation_check refuses; through the planner,
 * whose R0 is within SYMGEN_MODEL_ROT_TOL of a rotation, 2.7e-11 beyond). A turn of
 * pi + d about u is the turn of pi - d about -u: the path is the same. */
symgen_status_t symgen_axis_angle(const symgen_real R0[9], const symgen_real Rf[9],
                                  symgen_real u[3], symgen_real *phi);

/* SYMGEN_OK when R is a rotation: |R^T R - I| <= 1e-6 entry-wise and det R > 0;
 * SYMGEN_ERR_RANGE otherwise (SYMGEN_ERR_NONFINITE / SYMGEN_ERR_NULL as usual). */
symgen_status_t symgen_rotation_check(const symgen_real R[9]);
/* The same within `tol` (symgen_rotation_check: SYMGEN_UNIT_TOL). */
symgen_status_t symgen_k_rotation_within(const symgen_real R[9], symgen_real tol);

/* ---- the path profile ---- */

/* The trapezoidal path profile s(t) (docs/planner.md "Path profile").
 *
 * With total time t_f and blend time t_s (0 < t_s <= t_f / 2), v = 1 / (t_f - t_s),
 * a = v / t_s:
 *   t <= 0:                 s = 0,                           sdot = 0
 *   0 < t < t_s:            s = a t t / 2,                   sdot = a t
 *   t_s <= t <= t_f - t_s:  s = a t_s t_s / 2 + v (t - t_s), sdot = v
 *   t_f - t_s < t < t_f:    s = 1 - a r r / 2, r = t_f - t,  sdot = a r
 *   t >= t_f:               s = 1,                           sdot = 0 */

/* SYMGEN_OK when t_f, t_s are finite with t_f > 0 and 0 < t_s <= t_f / 2 and the peak
 * rate v = 1 / (t_f - t_s) and the acceleration a = v / t_s are finite (SYMGEN_ERR_RANGE
 * otherwise: tiny or denormal times); s(t), sdot(t) are then finite at every finite t. */
symgen_status_t symgen_profile_check(symgen_real t_f, symgen_real t_s);

/* ======================================================================== kernels */

/* The kernels: the planner step validates its inputs once at its boundary
 * (symgen_planner_step) and calls the kernels directly on data it knows to be valid.
 * Kernels therefore check nothing: no NULL pointers, finite inputs, sizes in range, unit
 * axes, a valid factor... as stated per function. Each algorithm exists once, here; the
 * unit tests (runtime_c/tests) call these functions.
 *
 * Storage: dense column-major, element (i, j) of an r x c matrix at [i + r * j]; the
 * task matrix and the m x m matrices of the DLS step have leading dimension m. */

/* ---- 3-vectors, 3x3 ---- */

/* C = A B (C must not alias A or B). */
void symgen_k_mat3_mul(const symgen_real A[9], const symgen_real B[9], symgen_real C[9]);

/* ---- the DLS kernels: task dimension m in 1..SYMGEN_MAX_M, n in 1..SYMGEN_MAX_N ----
 * A is m x n and m x m matrices have leading dimension m. Every sum starts from 0 and adds
 * its terms in ascending index order (docs/planner.md), except where a kernel says
 * otherwise: the QR factor's column norms and dot products, its apply and the sigma bound's
 * Frobenius norms run as SYMGEN_SUM_ACC independent accumulators, the QR dot products add
 * the diagonal row's term (the one that waits for the square root) last, and the entries
 * of W = R^-1 sum k descending (the entry computed last comes last): issue 13, shorter
 * dependency chains. */

/* The factor of the damped problem without A A^T (docs/planner.md step 6): Householder QR
 * of B = [A^T; lam I] ((n + m) x m, lam >= 0), B = Q [R; 0]. Writes w->V (the reflectors
 * v_k in rows k..hi_k of column k, hi_k = n + k if lam > 0 else n - 1), w->tau
 * (2 / v_k^T v_k), w->L = R^T (lower triangle with the diagonal; L L^T = A A^T + lam^2 I)
 * and w->rd (1 / L_jj). The pivot R_kk^2 (the Cholesky pivot d_k of A A^T + lam^2 I) must
 * be finite and > SYMGEN_PIVOT_REL * max(|a_k|^2 + lam^2, SYMGEN_REAL_TINY), a_k row k
 * of A (the squared sine of the angle between column k of B and the previous columns
 * exceeds SYMGEN_PIVOT_REL); otherwise SYMGEN_ERR_FACTOR (a partial factor is left).
 * SYMGEN_ERR_NONFINITE (nothing factorised) when some |a_k|^2 + lam^2 is not finite. Householder QR is column-wise backward
 * stable: the computed factor is exact for a B whose columns (the rows of A) are each
 * perturbed by O(u) of their own norm, so the accuracy depends on the condition number of
 * A with its rows equilibrated, not on cond(A A^T) = cond(A)^2. */
/* (the loops; below) */
symgen_status_t symgen_k_qr_loops(int m, int n, const symgen_real *A, symgen_real lam, symgen_dls_work_t *w);
void symgen_k_qr_apply_loops(int m, int n, symgen_real lam, symgen_dls_work_t *w, const symgen_real *z,
                             symgen_real *qdot);
/* kern: a model's straight-line kernels for this (m, n) (symgen_dls_kernel_t: the same
 * operations), NULL for the loops; -DSYMGEN_KERNELS_LOOPS_ONLY ignores it. Inline: the
 * caller calls the kernel itself. */
static inline symgen_status_t symgen_k_qr(const symgen_dls_kernel_t *kern, int m, int n, const symgen_real *A,
                                          symgen_real lam, symgen_dls_work_t *w)
{
#ifndef SYMGEN_KERNELS_LOOPS_ONLY
    if (kern != NULL) {
        return ((lam > SYMGEN_R(0.0)) ? kern->qr_damped : kern->qr_undamped)(A, lam, SYMGEN_R(SYMGEN_PIVOT_REL),
                                                                             SYMGEN_REAL_TINY, w);
    }
#else
    (void)kern;
#endif
    return symgen_k_qr_loops(m, n, A, lam, w);
}
/* qdot = the first n rows of Q [z; 0] with the reflectors of symgen_k_qr (same lam, same
 * kern); uses w->y as scratch. With z = R^-T b this is qdot = A^T (A A^T + lam^2 I)^-1 b. */
static inline void symgen_k_qr_apply(const symgen_dls_kernel_t *kern, int m, int n, symgen_real lam,
                                     symgen_dls_work_t *w, const symgen_real *z, symgen_real *qdot)
{
#ifndef SYMGEN_KERNELS_LOOPS_ONLY
    if (kern != NULL) {
        ((lam > SYMGEN_R(0.0)) ? kern->apply_damped : kern->apply_undamped)(w, z, qdot);
        return;
    }
#else
    (void)kern;
#endif
    symgen_k_qr_apply_loops(m, n, lam, w, z, qdot);
}
/* z = L^-1 b (forward substitution with the reciprocal pivots rd). z must not alias b. */
void symgen_k_forward(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b, symgen_real *z);

/* L L^T x = b: forward z_i = (b_i - sum_(k<i) L_ik z_k) * rd_i, then back
 * x_i = (z_i - sum_(k>i) L_ki x_k) * rd_i with the reciprocal pivots rd of symgen_k_qr
 * (x may alias b). */
void symgen_k_solve(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                    symgen_real *x);

/* 0 + a_0 x_0 + ... + a_(m-1) x_(m-1), summed in index order. */
symgen_real symgen_k_dot(int m, const symgen_real *a, const symgen_real *x);
/* y = A x for an m x n A (m in 1..SYMGEN_MAX_M): y_i = 0 + A_i0 x_0 + ... in column
 * order. y must not alias A or x. */
void symgen_k_av(int m, int n, const symgen_real *A, const symgen_real *x, symgen_real *y);

/* The loop kernels: the definition of the kernels above for any m (each of those runs the
 * generated unrolled code of src/kernels_unrolled.h when there is one for m, these loops
 * otherwise). Exported for the unit tests, which check the two bit for bit. */
void symgen_k_forward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *b,
                            symgen_real *y);
void symgen_k_backward_loops(int m, const symgen_real *L, const symgen_real *rd, const symgen_real *y,
                             symgen_real *x);
symgen_real symgen_k_dot_loops(int m, const symgen_real *a, const symgen_real *x);
symgen_status_t symgen_k_sigma_loops(int m, const symgen_real *L, const symgen_real *rd,
                                     symgen_real lambda_c2, symgen_real eps, symgen_real *sigma);
void symgen_k_av_loops(int m, int n, const symgen_real *A, const symgen_real *x, symgen_real *y);

/* The end of the sigma estimate from mu (1 / |M_c^-1 x|, M_c = A A^T + lambda_c2 I):
 * *sigma = sqrt(max(mu - lambda_c2, 0)); SYMGEN_ERR_FACTOR if that is not finite. */
static inline symgen_status_t symgen_k_sigma_finish(symgen_real mu, symgen_real lambda_c2, symgen_real *sigma)
{
    symgen_real s2 = mu - lambda_c2;
    if (!(s2 > SYMGEN_R(0.0))) {
        s2 = SYMGEN_R(0.0);
    }
    if (!SYMGEN_IS_FINITE(s2)) {
        return SYMGEN_ERR_FACTOR;
    }
    *sigma = SYMGEN_SQRT(s2);
    return SYMGEN_OK;
}

/* The bound of docs/planner.md step 4, from W = R^-1 (wf2 = |W|_F^2) and R (rf2 = |R|_F^2):
 * sigma_min(R)^2 = 1 / |W|_2^2 >= 1 / |W|_F^2, and the computed |W|_F^2 is within a
 * relative delta = SYMGEN_SIGMA_BOUND_SLACK m^2 u |R|_F |W|_F of the exact one (triangular
 * inversion: |W - W_computed| <= c_m u |W| |R| |W_computed|, c_m <= m; the sums of squares add
 * m^2 u). So lo2 = (1 - delta) / wf2 <= sigma_min(R)^2 = sigma^2 + lambda_c2. When
 * delta <= 1/2 and s2 = lo2 - lambda_c2 satisfies s2 - 4u lo2 >= eps^2 (1 + 4u) (the
 * subtraction's rounding off, and sqrt(s2) >= eps), sigma >= eps is certain: *sigma =
 * sqrt(s2) (a lower bound of sigma up to rounding, >= eps) and 1; otherwise 0 (the caller
 * iterates). The inverse-iteration estimate is >= sigma (mu >= mu_min),
 * so whenever this decides, the estimate would have been >= eps too: the damping decisions
 * are those of the estimate. */
#define SYMGEN_SIGMA_BOUND_SLACK 8.0
static inline int symgen_k_sigma_bound(int m, symgen_real wf2, symgen_real rf2, symgen_real lambda_c2,
                                       symgen_real eps, symgen_real *sigma)
{
    const symgen_real mm = (symgen_real)m;
    const symgen_real delta = SYMGEN_R(SYMGEN_SIGMA_BOUND_SLACK) * mm * mm * SYMGEN_REAL_EPS * SYMGEN_SQRT(wf2 * rf2);
    symgen_real lo2;
    symgen_real s2;
    if (!(delta <= SYMGEN_R(0.5)) || !(wf2 > SYMGEN_R(0.0))) {
        return 0;
    }
    lo2 = (SYMGEN_R(1.0) - delta) / wf2;
    s2 = lo2 - lambda_c2;
    /* the subtraction's rounding (<= u lo2) off, and a margin so that sqrt(s2) >= eps */
    if (!((s2 - SYMGEN_R(4.0) * SYMGEN_REAL_EPS * lo2) >= eps * eps * (SYMGEN_R(1.0) + SYMGEN_R(4.0) * SYMGEN_REAL_EPS))) {
        return 0;
    }
    *sigma = SYMGEN_SQRT(s2);
    return 1;
}

/* Smallest singular value estimate of docs/planner.md step 4 from the factor L (L L^T = M_c
 * = A A^T + lambda_c2 I, reciprocal pivots rd): W = R^-1 = L^-T (W_ii = rd_i,
 * W_ij = -rd_i sum_(k=i+1..j) L_ki W_kj, k descending); x = e_k0, k0 the first i of the
 * largest sum_(j>=i) W_ij^2 (j ascending; the largest diagonal entry of M_c^-1);
 * SYMGEN_SIGMA_ITERATIONS times: y = M_c^-1 x = W (W^T x) (each entry one independent sum,
 * ascending), x = y * (1 / |y|); mu = 1 / |y| of the last sweep, so that
 * mu_min <= mu <= m mu_min whatever the singular vectors (docs/planner.md step 4);
 * *sigma = sqrt(max(mu - lambda_c2, 0)). SYMGEN_ERR_FACTOR if |y| is not finite or
 * vanishes, or mu - lambda_c2 is not finite. Before the sweeps: wf2 = sum W_ij^2 (j
 * ascending, i = 0..j ascending), rf2 = sum L_ki^2 (i ascending, k = i..m-1 ascending),
 * each in that order over SYMGEN_SUM_ACC accumulators; when
 * symgen_k_sigma_bound(m, wf2, rf2, lambda_c2, eps) decides (sigma >= eps certain) its
 * bound is *sigma and there are no sweeps (eps = SYMGEN_REAL_MAX: always the sweeps). */
symgen_status_t symgen_k_sigma(int m, const symgen_real *L, const symgen_real *rd, symgen_real lambda_c2,
                               symgen_real eps, symgen_real *sigma);

/* The damped-least-squares step qdot = A^T (A A^T + lambda^2 I)^-1 b of docs/planner.md
 * steps 3-7. Preconditions: m in 1..SYMGEN_MAX_M, n in 1..SYMGEN_MAX_N,
 * A (m x n) and b (m) finite, *opt
 * valid (symgen_dls_options_check). Uses *work as scratch (the QR factor of [A^T; lambda I];
 * contents undefined afterwards); A A^T is never formed.
 * Returns SYMGEN_ERR_NONFINITE (a row norm of A overflowed; nothing written), or writes *report and
 * returns SYMGEN_OK (qdot written), SYMGEN_ERR_SINGULAR or SYMGEN_ERR_FACTOR (the factor
 * failed). On SYMGEN_OK qdot is NOT checked: the final solve can overflow, and the caller
 * must treat a non-finite qdot as SYMGEN_ERR_FACTOR. The planner does so through A qdot
 * (m >= 1), which every non-finite qdot_j makes non-finite (a NaN or Inf times any a_ij is
 * NaN or Inf): a finite A qdot proves qdot finite, and only a non-finite one is looked at
 * (issue 13: checks on the outputs once). */
symgen_status_t symgen_k_dls(const symgen_dls_kernel_t *kern, int m, int n, const symgen_real *A,
                             const symgen_real *b, const symgen_dls_options_t *opt, symgen_dls_work_t *work,
                             symgen_real *qdot, symgen_dls_report_t *report);
/* The index of the model's first DLS kernels for task dimension m in model->dls, -1 when it
 * has none (the loops run); n_dls validated (symgen_i_model_dls). */
int symgen_i_dls_index(const symgen_model_t *model, int m);
/* The kernels of a checked planner's mode (its dls index, found at init), NULL for the loops. */
static inline const symgen_dls_kernel_t *symgen_i_planner_dls(const symgen_planner_t *pl)
{
    return (pl->dls >= 0) ? &pl->model->dls[pl->dls] : NULL;
}

/* ---- quaternions and rotations ---- */

/* r = p * q (Hamilton product); r must not alias p or q. */
void symgen_k_quat_mul(const symgen_real p[4], const symgen_real q[4], symgen_real r[4]);
/* dq = exp(v / 2) - [1, 0, 0, 0] = [cos(h) - 1, sin(h) v / |v|], h = |v| / 2, of a rotation
 * vector v = w dt (docs/planner.md step 9), v finite; for h^2 <= SYMGEN_EXP_SERIES_MAX by the
 * Taylor series of cos(h) - 1 and sin(h) / h in h^2 (v = 0 gives [0, 0, 0, 0]). The increment
 * exp(v / 2) * q - q of an attitude q is then dq * q, without the cancellation of
 * (1 + small) - 1. */
void symgen_k_quat_expm1(const symgen_real v[3], symgen_real dq[4]);
/* dq = 1/2 [0; w] * q, the time derivative of q under the inertial-frame angular velocity
 * w (q need not be unit); dq must not alias q. */
void symgen_k_quat_derivative(const symgen_real w[3], const symgen_real q[4], symgen_real dq[4]);
/* out = q / |q| (for |q|^2 within 2^-27 of 1, float 2^-13, as q (1 - e/2), e = |q|^2 - 1:
 * the same to within a fifth of the unit roundoff, without a square root or a division);
 * returns 0 (out not written) when |q| is not finite or not > 0. out may alias q. */
int symgen_k_quat_normalize(const symgen_real q[4], symgen_real out[4]);
/* R = Rot(u, angle) = I + sin(angle) K + (1 - cos(angle)) K K, K = skew(u) (Rodrigues);
 * u unit, angle finite. */
void symgen_k_rot_axis_angle(const symgen_real u[3], symgen_real angle, symgen_real R[9]);
/* The terms of the rotation path R(a) = Rot(u, a) R0 (u unit): P = K R0, Q = K K R0 with
 * K = skew(u), so that R(a) = R0 + sin(a) P + (1 - cos(a)) Q (Rodrigues times R0). */
void symgen_k_rot_path_terms(const symgen_real u[3], const symgen_real R0[9], symgen_real P[9],
                             symgen_real Q[9]);
/* R = R0 + sin(angle) P + (1 - cos(angle)) Q, entry by entry (angle finite): Rot(u, angle) R0
 * from the terms of symgen_k_rot_path_terms. R must not alias R0, P or Q. */
void symgen_k_rot_path(const symgen_real R0[9], const symgen_real P[9], const symgen_real Q[9],
                       symgen_real angle, symgen_real R[9]);

/* ---- trig ---- */

/* Up to this |x| symgen_k_sincos reduces the argument itself (the Cody-Waite split of
 * src/symgen_trig.c is exact there); above it, the libm's sin and cos. */
#if SYMGEN_REAL_IS_FLOAT
#define SYMGEN_TRIG_REDUCE_MAX SYMGEN_R(1600.0)
#else
#define SYMGEN_TRIG_REDUCE_MAX SYMGEN_R(1048576.0)
#endif

/* *s = sin x, *c = cos x for a finite x (symgen_sincos without the checks; the NaN/Inf
 * case goes to the libm). s must not alias c. The one implementation, in
 * src/symgen_trig.c (algorithm and error analysis there). */
void symgen_k_sincos(symgen_real x, symgen_real *s, symgen_real *c);

/* ---- the profile ---- */

/* s(t), sdot(t) for validated t_f, t_s and a finite t. */
void symgen_k_profile(symgen_real t_f, symgen_real t_s, symgen_real t, symgen_real *s,
                      symgen_real *sdot);

/* ======================================================================== shared helpers
 * (src/symgen_common.c: used by the planner, the playback and the kernels; inputs are
 * validated by the caller) */

/* 1 when all n >= 0 entries of x are finite. Sums the entries (a NaN or Inf entry makes the
 * sum NaN or Inf, and it stays so); only when the sum is not finite, which also happens for
 * finite entries whose sum overflows, does it test the entries one by one. Exact: the
 * result is the same as testing every entry. */
int symgen_k_finite(int n, const symgen_real *x);
/* acc + x_0 + ... + x_(n-1), summed in index order (for combined checks over several
 * arrays: test the total with SYMGEN_IS_FINITE, then fall back to symgen_k_finite on each).
 * Inline (issue 13): the step calls it on small arrays, most of a size known at the call;
 * measured against the out-of-line function: -3% instructions per step on the M4, the M7
 * and x86 (BENCHMARKS.md, issue 13). */
static inline symgen_real symgen_k_sum(int n, const symgen_real *x, symgen_real acc)
{
    symgen_real s = acc;
    int i;
    for (i = 0; (i + 4) <= n; i += 4) {
        s += x[i];
        s += x[i + 1];
        s += x[i + 2];
        s += x[i + 3];
    }
    for (; i < n; ++i) {
        s += x[i];
    }
    return s;
}
/* dst = src (n entries; no overlap), x = 0 (inline: the step calls them on small arrays). */
static inline void symgen_k_copy(int n, const symgen_real *src, symgen_real *dst)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = src[i];
    }
}

static inline void symgen_k_zero(int n, symgen_real *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        x[i] = SYMGEN_R(0.0);
    }
}
/* |x| (n >= 0 entries) without underflow or overflow in the squares: sqrt(0 + x_0^2 + ...)
 * (index order) when that sum is in [SYMGEN_NORM_SAFE_MIN, SYMGEN_REAL_MAX], where no
 * square can have lost relative accuracy (every common case: its bits are the plain
 * formula's); otherwise m sqrt(sum (x_i / m)^2), m = max |x_i|. 0 for a zero vector,
 * NaN / Inf when an entry is. */
symgen_real symgen_k_norm(int n, const symgen_real *x);
/* |q| (symgen_k_norm) and | |q| - 1 | <= SYMGEN_UNIT_TOL. */
symgen_real symgen_k_norm4(const symgen_real q[4]);
int symgen_k_unit_quat(const symgen_real q[4]);
/* One attitude update (docs/planner.md step 9): the stored attitude q with its compensation
 * qc (the excess the rounding of earlier updates added: q - qc is the integrated attitude to
 * a few ulp) and the increment d (exact q_next - q): out = normalise(q + d) as q + y with
 * y = d - (e/2)(q + d) - qc, e = |q + d|^2 - 1, out_c = (out - q) - y (a compensated sum;
 * q + d far from unit: normalised by its norm, out_c = 0). Returns 0 (outputs not written)
 * when a result is not finite. The outputs must not alias the inputs. */
int symgen_k_quat_advance(const symgen_real q[4], const symgen_real qc[4], const symgen_real d[4],
                          symgen_real out[4], symgen_real out_c[4]);
/* The Euler attitude update of docs/planner.md step 9 (eq. (16)):
 * out = normalise(exp(w0 dt / 2) * q) by symgen_k_quat_advance with d = (exp(w0 dt / 2) - 1) * q.
 * Returns 0 (outputs not written) when the result is not finite (a NaN/Inf w0 dt gives a NaN
 * increment). The outputs must not alias the inputs. */
int symgen_k_attitude_euler(const symgen_real w0[3], symgen_real dt, const symgen_real q[4],
                            const symgen_real qc[4], symgen_real out[4], symgen_real out_c[4]);
/* The classic RK4 increment dx_i = h6 (k1_i + 2 k2_i + 2 k3_i + k4_i) (h6 = dt / 6; the
 * quaternion derivative of a stage is symgen_k_quat_derivative). */
void symgen_k_rk4_increment(int n, symgen_real h6, const symgen_real *k1, const symgen_real *k2,
                            const symgen_real *k3, const symgen_real *k4, symgen_real *dx);
/* Compensated (Kahan) summation of a state update: y = dx - c, x_out = x + y rounded and
 * c_out = (x_out - x) - y, the excess that rounding added, taken off the next update (c = 0
 * at the start; x_out - c_out is the exact running sum to a few ulp). Without it a state of
 * size |x| updated N times by small increments drifts by up to N ulp(|x|) / 2 (the roundings
 * of a slowly varying increment share a sign); with it the drift stays O(ulp) (docs/planner.md
 * step 9). Must not be compiled with value-unsafe optimisation (-ffast-math,
 * -fassociative-math), which may fold c_out to 0. x_out may alias x, c_out may alias c. */
void symgen_k_add_compensated(int n, const symgen_real *x, const symgen_real *c,
                              const symgen_real *dx, symgen_real *x_out, symgen_real *c_out);
/* SYMGEN_INTEGRATOR_EULER or _RK4. */
int symgen_k_valid_integrator(int integrator);
/* A model's limits (n valid, arrays non-NULL): SYMGEN_ERR_NONFINITE for a NaN/Inf lower,
 * upper or rate_limit, SYMGEN_ERR_RANGE unless lower < upper and rate_limit > 0. */
symgen_status_t symgen_i_model_limits(const symgen_model_t *model);
/* A model's DLS kernel table: SYMGEN_ERR_RANGE unless n_dls is in 0..SYMGEN_MAX_M and every
 * entry's m in 1..SYMGEN_MAX_M and distinct and its n the model's, SYMGEN_ERR_NULL for a
 * NULL table (n_dls > 0) or function. */
symgen_status_t symgen_i_model_dls(const symgen_model_t *model);

/* ======================================================================== the mode table */

/* The row of mode id `mode` of the task table (symgen_abi.c), NULL if there is none. */
const symgen_mode_info_t *symgen_i_mode(int mode);

#endif /* SYMGEN_INTERNAL_H */
