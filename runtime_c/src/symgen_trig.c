/* sin and cos of one angle with one shared range reduction (internal.h "trig",
 * symgen.h symgen_sincos). C99 has no sincos, and the libm's sin and cos each reduce the
 * argument and evaluate their own polynomial: here the reduction runs once and both
 * polynomials share r^2.
 *
 * Algorithm (|x| = k pi/2 + r, |r| <= pi/4 up to the rounding of k):
 * - |x| above SYMGEN_TRIG_REDUCE_MAX: the libm's SYMGEN_SIN / SYMGEN_COS (correct for every
 *   finite x; the split below is exact only up to the threshold).
 * - otherwise k = (int)(|x| 2/pi + 1/2) (|x| 2/pi rounded, so |r| may exceed pi/4 by
 *   |x| 2^-p: the polynomials hold there) and the Cody-Waite reduction with pi/2 =
 *   P1 + P2 + P3 + P3T: P1, P2, P3 have at most SYMGEN_TRIG_PART_BITS significant bits and
 *   k < 2^SYMGEN_TRIG_K_BITS, their sum at most the precision, so every k Pi (i <= 3) is
 *   exact (also when a firmware contracts a k Pi into an FMA: an exact product is the
 *   same fused or not). Then
 *     r1 = |x| - k P1                    exact: |x| and k P1 are multiples of 2^-p
 *                                        (p = 53, float 24) and |r1| < 1;
 *     r2 = r1 - k P2, t2 = (r1 - r2) - k P2   (Fast2Sum: r2 + t2 = r1 - k P2 exactly,
 *                                        because r1 is a multiple of ulp(k P2), the parts
 *                                        having descending exponents);
 *     h  = r2 - k P3, t3 = (r2 - h) - k P3    (the same: r2 is a multiple of ulp(k P3));
 *     t  = t2 + (t3 - k P3T)             (the only rounded product, k P3T).
 *   h + t = |x| - k (P1 + P2 + P3 + P3T) to within ulp(k P3T)/2 plus the rounding of the tail sums:
 *   below 2^-130 (float 2^-56) absolutely, while |r| >= 2^-61 (float: 2^-27.8, the
 *   smallest over all floats below 16384, found by an exhaustive scan) so h + t is the
 *   reduced argument to far better than an ulp; pi/2 - (P1 + P2 + P3 + P3T) is 7.4e-49
 *   (float 2.0e-21), k times that is far below as well.
 * - sin(h + t) and cos(h + t) on [-pi/4, pi/4] by fdlibm's __kernel_sin / __kernel_cos
 *   (their coefficients in double; float: minimax polynomials of degree 7 in h for sin,
 *   8 for cos, fitted for this file with float coefficients, below), with the tail t
 *   entering to first order: sin = h + (t w + v (S1 + z r)) (fdlibm's no-tail form plus
 *   t cos h, 2 operations fewer than its tail form), cos = w + (((1 - w) - z/2) +
 *   (z q - h t)), w = 1 - z/2, z = h^2, so that cos keeps the bits that 1 - z/2 rounds
 *   away (fdlibm's cos trick).
 * - the quadrant k mod 4 swaps and negates (sin(x + pi/2) = cos x, cos(x + pi/2) = -sin x),
 *   then the sign of x negates sin: sin(-x) = -sin(x), cos(-x) = cos(x) exactly.
 * - tiny |x| (below 2^-27, float 2^-12) need no branch: v = |x|^3 and z/2 are below half an
 *   ulp of |x| and of 1, so sin x = x and cos x = 1 exactly as rounded (subnormals: z = 0),
 *   and sin(+-0) = +-0.
 * A constant number of operations, no state, no table; measured accuracy (runtime_c/tests/
 * test_trig.c): at most 1 ulp in both precisions.
 * Requires IEEE arithmetic in round-to-nearest without value-unsafe optimisation (no
 * -ffast-math / -fassociative-math: the tails are differences that are 0 in real
 * arithmetic); FMA contraction (-ffp-contract=fast) is fine (exact products, and the
 * kernels are as accurate fused). */
#include "internal.h"

#include <stddef.h>

/* pi/4 rounded: |x| up to it is already reduced (k = 0) */
#define SYMGEN_TRIG_PIO4 SYMGEN_R(0.78539816339744830962)

#if SYMGEN_REAL_IS_FLOAT
/* SYMGEN_TRIG_REDUCE_MAX (internal.h) 1600: k < 2^10 below it (1600 * 2/pi = 1018.6) */
#define SYMGEN_TRIG_K_BITS 10
#define SYMGEN_TRIG_PART_BITS 14
/* 2/pi rounded to float */
#define SYMGEN_TRIG_INV_PIO2 SYMGEN_R(0.636619746685028076171875)
/* pi/2 chopped to 14 significant bits, the remainder chopped to 14, again to 14 (13 and 13
 * bits are non-zero: 0x1.9218p0, 0x1.ed5p-14, 0x1.10bp-30), and the rest rounded to float
 * (0x1.184698p-44); exact decimal values of the floats */
#define SYMGEN_TRIG_PIO2_1 SYMGEN_R(1.5706787109375)
#define SYMGEN_TRIG_PIO2_2 SYMGEN_R(1.1761486530303955078125e-4)
#define SYMGEN_TRIG_PIO2_3 SYMGEN_R(9.920313459588214755058288574219e-10)
#define SYMGEN_TRIG_PIO2_3T SYMGEN_R(6.223371969669988512663394e-14)
/* sin h = h + h^3 (S1 + z (S2 + z S3)), z = h^2, |h| <= pi/4 + 2e-4: weighted Remez fit of
 * the relative error with each coefficient rounded to float before the next is refitted;
 * relative error of the polynomial 2^-27.9 (the float 1/2 ulp is 2^-24 .. 2^-25). Exact
 * decimal values of the floats. */
#define SYMGEN_TRIG_S1 SYMGEN_R(-0.16666655242443084716796875)
#define SYMGEN_TRIG_S2 SYMGEN_R(0.0083321891725063323974609375)
#define SYMGEN_TRIG_S3 SYMGEN_R(-0.000195182758034206926822662353516)
/* cos h = 1 - z/2 + z^2 (C1 + z (C2 + z C3)): the same fit, relative error 2^-32.3 */
#define SYMGEN_TRIG_C1 SYMGEN_R(0.0416666530072689056396484375)
#define SYMGEN_TRIG_C2 SYMGEN_R(-0.001388761214911937713623046875)
#define SYMGEN_TRIG_C3 SYMGEN_R(0.0000244621951424051076173782348633)
/* sin: r of h + (t w + v (S1 + z r)), v = z h; cos: q of w + (((1 - w) - z/2) +
 * (z q - h t)), w = 1 - z/2 */
#define SYMGEN_TRIG_SIN_R(z) (SYMGEN_TRIG_S2 + (z) * SYMGEN_TRIG_S3)
#define SYMGEN_TRIG_COS_Q(z) ((z) * (SYMGEN_TRIG_C1 + (z) * (SYMGEN_TRIG_C2 + (z) * SYMGEN_TRIG_C3)))
#else
/* SYMGEN_TRIG_REDUCE_MAX (internal.h) 2^20: k < 2^20 below it (2^20 * 2/pi = 667544.2) */
#define SYMGEN_TRIG_K_BITS 20
#define SYMGEN_TRIG_PART_BITS 33
/* fdlibm (e_rem_pio2.c): invpio2, pio2_1 (first 33 bits of pi/2), pio2_2 (second 33 bits),
 * pio2_3 (third 33 bits), pio2_3t (pi/2 - (pio2_1 + pio2_2 + pio2_3) rounded); 31, 32 and
 * 28 significant bits: 0x1.921fb544p0, 0x1.0b4611a6p-34, 0x1.3198a2ep-69 */
#define SYMGEN_TRIG_INV_PIO2 SYMGEN_R(6.36619772367581382433e-01)
#define SYMGEN_TRIG_PIO2_1 SYMGEN_R(1.57079632673412561417e+00)
#define SYMGEN_TRIG_PIO2_2 SYMGEN_R(6.07710050630396597660e-11)
#define SYMGEN_TRIG_PIO2_3 SYMGEN_R(2.02226624871116645580e-21)
#define SYMGEN_TRIG_PIO2_3T SYMGEN_R(8.47842766036889956997e-32)
/* fdlibm k_sin.c / k_cos.c (FreeBSD's evaluation order) */
#define SYMGEN_TRIG_S1 SYMGEN_R(-1.66666666666666324348e-01)
#define SYMGEN_TRIG_S2 SYMGEN_R(8.33333333332248946124e-03)
#define SYMGEN_TRIG_S3 SYMGEN_R(-1.98412698298579493134e-04)
#define SYMGEN_TRIG_S4 SYMGEN_R(2.75573137070700676789e-06)
#define SYMGEN_TRIG_S5 SYMGEN_R(-2.50507602534068634195e-08)
#define SYMGEN_TRIG_S6 SYMGEN_R(1.58969099521155010221e-10)
#define SYMGEN_TRIG_C1 SYMGEN_R(4.16666666666666019037e-02)
#define SYMGEN_TRIG_C2 SYMGEN_R(-1.38888888888741095749e-03)
#define SYMGEN_TRIG_C3 SYMGEN_R(2.48015872894767294178e-05)
#define SYMGEN_TRIG_C4 SYMGEN_R(-2.75573143513906633035e-07)
#define SYMGEN_TRIG_C5 SYMGEN_R(2.08757232129817482790e-09)
#define SYMGEN_TRIG_C6 SYMGEN_R(-1.13596475577881948265e-11)
/* (z * z: one product, the same value in both) */
#define SYMGEN_TRIG_SIN_R(z) \
    (SYMGEN_TRIG_S2 + (z) * (SYMGEN_TRIG_S3 + (z) * SYMGEN_TRIG_S4) + (z) * ((z) * (z)) * (SYMGEN_TRIG_S5 + (z) * SYMGEN_TRIG_S6))
#define SYMGEN_TRIG_COS_Q(z)                                                                  \
    ((z) * (SYMGEN_TRIG_C1 + (z) * (SYMGEN_TRIG_C2 + (z) * SYMGEN_TRIG_C3))                   \
     + ((z) * (z)) * ((z) * (z)) * (SYMGEN_TRIG_C4 + (z) * (SYMGEN_TRIG_C5 + (z) * SYMGEN_TRIG_C6)))
#endif

/* the exactness of k Pi (i <= 3) for every k below the threshold */
typedef char symgen_trig_split_exact[(SYMGEN_TRIG_K_BITS + SYMGEN_TRIG_PART_BITS
                                      <= (SYMGEN_REAL_IS_FLOAT ? FLT_MANT_DIG : DBL_MANT_DIG)) ? 1 : -1];

void symgen_k_sincos(symgen_real x, symgen_real *s, symgen_real *c)
{
    const symgen_real ax = SYMGEN_FABS(x);
    symgen_real kd;
    symgen_real r1;
    symgen_real r2;
    symgen_real p;
    symgen_real h;
    symgen_real t;
    symgen_real z;
    symgen_real v;
    symgen_real hz;
    symgen_real wc;
    symgen_real sr;
    symgen_real cr;
    int n;
    /* |x| = k pi/2 + (h + t); k = 0: h = |x|, t = 0 (what the reduction would give) */
    if (ax <= SYMGEN_TRIG_PIO4) {
        n = 0;
        h = ax;
        t = SYMGEN_R(0.0);
    } else if (ax <= SYMGEN_TRIG_REDUCE_MAX) {
        n = (int)(ax * SYMGEN_TRIG_INV_PIO2 + SYMGEN_R(0.5));
        kd = (symgen_real)n;
        r1 = ax - kd * SYMGEN_TRIG_PIO2_1;
        p = kd * SYMGEN_TRIG_PIO2_2;
        r2 = r1 - p;
        t = (r1 - r2) - p;
        p = kd * SYMGEN_TRIG_PIO2_3;
        h = r2 - p;
        t = t + (((r2 - h) - p) - kd * SYMGEN_TRIG_PIO2_3T);
    } else {
        *s = SYMGEN_SIN(x);
        *c = SYMGEN_COS(x);
        return;
    }
    /* sin(h + t) = sin h + t cos h, cos(h + t) = cos h - t sin h to first order in t
     * (|t| <= ulp(h)); cos h = 1 - z/2 there (its next term z^2/24 times t is below
     * 2^-9 ulp). z^2 of h + t differs from h^2 by 2 h t: that only changes the
     * polynomial terms by less than 2^-50 (float 2^-21) of themselves. */
    z = h * h;
    v = z * h;
    hz = SYMGEN_R(0.5) * z;
    wc = SYMGEN_R(1.0) - hz;
    sr = h + (t * wc + v * (SYMGEN_TRIG_S1 + z * SYMGEN_TRIG_SIN_R(z)));
    cr = wc + (((SYMGEN_R(1.0) - wc) - hz) + (z * SYMGEN_TRIG_COS_Q(z) - h * t));
    /* the quadrant k mod 4: (sin, cos) = (S, C), (C, -S), (-S, -C), (-C, S) for
     * S = sin(h + t), C = cos(h + t); then sin(-x) = -sin x (signbit: sin(-0) = -0) */
    if ((n & 1) != 0) {
        const symgen_real q = sr;
        sr = cr;
        cr = q;
    }
    *s = (((n ^ (signbit(x) ? 2 : 0)) & 2) != 0) ? -sr : sr;
    *c = (((n + 1) & 2) != 0) ? -cr : cr;
}

symgen_status_t symgen_sincos(symgen_real x, symgen_real *s, symgen_real *c)
{
    if ((s == NULL) || (c == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (!SYMGEN_IS_FINITE(x)) {
        return SYMGEN_ERR_NONFINITE;
    }
    symgen_k_sincos(x, s, c);
    return SYMGEN_OK;
}
