/* symgen_sincos / symgen_k_sincos (src/symgen_trig.c) against the long double sinl / cosl
 * of the host libm (x86-64: 64-bit significand, 11 bits more than double, so the
 * reference's own error is below 1/1000 of a double ulp): the largest error in ulps of
 * the result over a dense grid, random inputs at every scale, the quadrant boundaries
 * k pi/4 +- 8 ulp (the near-multiples of pi/2, where sin or cos is tiny and the reduction
 * must be exact), +-0, subnormals, and the libm path beyond SYMGEN_TRIG_REDUCE_MAX; exact
 * symmetry, |s|, |c| <= 1, s^2 + c^2 - 1; the statuses.
 *
 * Bound: TRIG_MAX_ULP = 1 ulp for sin and for cos in both precisions (not correctly
 * rounded: a faithful result). Measured in scratch runs when this test was written, with
 * and without FMA contraction: float, every float in [0, 1600] (1.15e9 inputs, and their
 * negatives): sin 0.794 ulp, cos 0.810 ulp, |s^2 + c^2 - 1| <= 1.07 eps; double, 3.2e7
 * inputs (2e7 random at four scales, every k pi/2 +- 8 ulp for k <= 667544, k pi/4 +- 8
 * ulp for k <= 1334, 5e5 beyond the threshold): sin 0.798 ulp, cos 0.797 ulp. The test
 * prints the maxima it finds on its own inputs. */
#include <float.h>
#include <math.h>

#include "test_util.h"

#define TRIG_MAX_ULP 1.0L

#if SYMGEN_REAL_IS_FLOAT
#define TRIG_MANT FLT_MANT_DIG
#define TRIG_MIN_EXP FLT_MIN_EXP
#define TRIG_NEXT(x, y) nextafterf((x), (y))
#else
#define TRIG_MANT DBL_MANT_DIG
#define TRIG_MIN_EXP DBL_MIN_EXP
#define TRIG_NEXT(x, y) nextafter((x), (y))
#endif

typedef struct {
    long double sin_ulp;
    long double cos_ulp;
    long double pyth;     /* max |s^2 + c^2 - 1| / SYMGEN_REAL_EPS */
    long n;
    long bad_symmetry;
    long bad_range;
} trig_stats_t;

/* one ulp of the exact value r in symgen_real (the subnormal spacing below the normals) */
static long double ulp_of(long double r)
{
    int e;
    (void)frexpl(r, &e);
    if (e < TRIG_MIN_EXP) {
        e = TRIG_MIN_EXP;
    }
    return ldexpl(1.0L, e - TRIG_MANT);
}

static void trig_point(symgen_real x, trig_stats_t *st)
{
    symgen_real s = SENTINEL;
    symgen_real c = SENTINEL;
    symgen_real s2 = SENTINEL;
    symgen_real c2 = SENTINEL;
    const long double xl = (long double)x;
    const long double rs = sinl(xl);
    const long double rc = cosl(xl);
    long double es;
    long double ec;
    long double py;
    symgen_k_sincos(x, &s, &c);
    es = fabsl((long double)s - rs) / ulp_of(rs);
    ec = fabsl((long double)c - rc) / ulp_of(rc);
    if (!(es <= st->sin_ulp)) {
        st->sin_ulp = es; /* NaN too */
    }
    if (!(ec <= st->cos_ulp)) {
        st->cos_ulp = ec;
    }
    py = fabsl((long double)s * (long double)s + (long double)c * (long double)c - 1.0L)
         / (long double)SYMGEN_REAL_EPS;
    if (!(py <= st->pyth)) {
        st->pyth = py;
    }
    if (!(SYMGEN_FABS(s) <= SYMGEN_R(1.0)) || !(SYMGEN_FABS(c) <= SYMGEN_R(1.0))) {
        ++st->bad_range;
    }
    symgen_k_sincos(-x, &s2, &c2);
    if (!(s2 == -s) || !(c2 == c) || (signbit(s2) == signbit(s))) {
        ++st->bad_symmetry;
    }
    ++st->n;
}

static unsigned long long g_trig_rng = 0x9E3779B97F4A7C15ull;

/* uniform in [0, 1) with 53 random bits */
static long double trig_uniform(void)
{
    g_trig_rng ^= g_trig_rng << 13;
    g_trig_rng ^= g_trig_rng >> 7;
    g_trig_rng ^= g_trig_rng << 17;
    return (long double)(g_trig_rng >> 11) * 0x1p-53L;
}

/* the inputs within 8 representable numbers of y (y itself included) */
static void trig_neighbours(long double y, trig_stats_t *st)
{
    symgen_real x = (symgen_real)y;
    int j;
    for (j = 0; j < 8; ++j) {
        x = TRIG_NEXT(x, SYMGEN_R(0.0));
    }
    for (j = 0; j < 17; ++j) {
        trig_point(x, st);
        x = TRIG_NEXT(x, SYMGEN_REAL_MAX);
    }
}

static void trig_judge(const char *name, const trig_stats_t *st)
{
    printf("trig %-30s %7ld inputs: max error sin %.3Lf ulp, cos %.3Lf ulp; |s^2 + c^2 - 1| <= %.2Lf eps\n",
           name, st->n, st->sin_ulp, st->cos_ulp, st->pyth);
    CHECK(st->n > 0);
    CHECK(st->sin_ulp <= TRIG_MAX_ULP);
    CHECK(st->cos_ulp <= TRIG_MAX_ULP);
    /* measured at most 1.07 eps (float, exhaustively) and 1.03 eps (double): the roundings of s, c */
    CHECK(st->pyth <= 2.0L);
    CHECK(st->bad_symmetry == 0);
    CHECK(st->bad_range == 0);
}

static void test_accuracy(void)
{
    const long double pio4 = 0.78539816339744830961566084581987572L;
    const long double max = (long double)SYMGEN_TRIG_REDUCE_MAX;
    const long k_max = (long)(max / (2.0L * pio4)); /* the largest quadrant below the threshold */
    trig_stats_t st;
    long i;
    long k;
    /* the reference must be finer than a double ulp */
    CHECK(LDBL_MANT_DIG >= DBL_MANT_DIG + 8);

    memset(&st, 0, sizeof st);
    for (i = -20000; i <= 20000; ++i) {
        trig_point((symgen_real)(pio4 * (long double)i / 20000.0L), &st);
    }
    trig_judge("grid [-pi/4, pi/4]", &st);

    memset(&st, 0, sizeof st);
    for (i = 0; i < 30000; ++i) {
        /* |x| log-uniform in [1e-30, pi/4] */
        const long double e = -30.0L + (30.0L + log10l(pio4)) * trig_uniform();
        const long double x = powl(10.0L, e);
        trig_point((symgen_real)(((i & 1) != 0) ? -x : x), &st);
    }
    trig_judge("log-uniform [1e-30, pi/4]", &st);

    memset(&st, 0, sizeof st);
    for (i = 0; i < 30000; ++i) {
        trig_point((symgen_real)(200.0L * trig_uniform() - 100.0L), &st);
    }
    trig_judge("uniform [-100, 100]", &st);

    memset(&st, 0, sizeof st);
    for (i = 0; i < 30000; ++i) {
        trig_point((symgen_real)((2.0L * trig_uniform() - 1.0L) * max), &st);
    }
    trig_judge("uniform |x| <= REDUCE_MAX", &st);

    memset(&st, 0, sizeof st);
    /* k pi/4 +- 8 ulp: the octant boundaries for k <= 2000, then the multiples of pi/2
     * (sin or cos tiny) spread up to the threshold (all of them in float), and the
     * threshold itself */
    for (k = 1; k <= 2000; ++k) {
        trig_neighbours((long double)k * pio4, &st);
    }
    for (k = 1; k <= k_max; k += 1 + k_max / 4000) {
        trig_neighbours((long double)k * 2.0L * pio4, &st);
    }
    trig_neighbours(max, &st);
    trig_judge("k pi/4 +- 8 ulp", &st);

    memset(&st, 0, sizeof st);
    for (i = 0; i < 5000; ++i) {
        /* the libm path: |x| in (REDUCE_MAX, 1e6 REDUCE_MAX], log-uniform */
        trig_point((symgen_real)(max * powl(10.0L, 6.0L * trig_uniform())), &st);
    }
    trig_point(SYMGEN_REAL_MAX, &st);
    trig_judge("beyond REDUCE_MAX (libm)", &st);

    memset(&st, 0, sizeof st);
    {
        /* the smallest subnormal, a subnormal, the smallest normal, tiny normals */
        const symgen_real tiny[5] = { SYMGEN_REAL_TINY * SYMGEN_REAL_EPS, SYMGEN_REAL_TINY / SYMGEN_R(3.0),
                                      SYMGEN_REAL_TINY, SYMGEN_R(1e-20), SYMGEN_R(1e-9) };
        for (i = 0; i < 5; ++i) {
            symgen_real s = SENTINEL;
            symgen_real c = SENTINEL;
            trig_point(tiny[i], &st);
            symgen_k_sincos(tiny[i], &s, &c);
            CHECK(s == tiny[i] && c == SYMGEN_R(1.0));
        }
    }
    trig_judge("tiny and subnormal", &st);
}

static void test_exact_values(void)
{
    const symgen_real zero = SYMGEN_R(0.0);
    symgen_real s = SENTINEL;
    symgen_real c = SENTINEL;
    CHECK_ST(symgen_sincos(zero, &s, &c), SYMGEN_OK);
    CHECK(s == SYMGEN_R(0.0) && !signbit(s) && c == SYMGEN_R(1.0));
    CHECK_ST(symgen_sincos(-zero, &s, &c), SYMGEN_OK);
    CHECK(s == SYMGEN_R(0.0) && signbit(s) && c == SYMGEN_R(1.0));
    /* the public function is the kernel */
    {
        int i;
        int same = 1;
        for (i = 0; i < 200; ++i) {
            const symgen_real x = SYMGEN_R(0.37) * (symgen_real)(i - 100);
            symgen_real s1 = SENTINEL;
            symgen_real c1 = SENTINEL;
            symgen_real s2 = SENTINEL;
            symgen_real c2 = SENTINEL;
            symgen_k_sincos(x, &s1, &c1);
            if ((symgen_sincos(x, &s2, &c2) != SYMGEN_OK) || !(s1 == s2) || !(c1 == c2)) {
                same = 0;
            }
        }
        CHECK(same);
    }
}

static void test_statuses(void)
{
    const symgen_real bad[3] = { nan_value(), inf_value(), -inf_value() };
    symgen_real s = SENTINEL;
    symgen_real c = SENTINEL;
    int i;
    for (i = 0; i < 3; ++i) {
        CHECK_ST(symgen_sincos(bad[i], &s, &c), SYMGEN_ERR_NONFINITE);
        CHECK(s == SENTINEL && c == SENTINEL);
    }
    CHECK_ST(symgen_sincos(SYMGEN_R(1.0), NULL, &c), SYMGEN_ERR_NULL);
    CHECK(c == SENTINEL);
    CHECK_ST(symgen_sincos(SYMGEN_R(1.0), &s, NULL), SYMGEN_ERR_NULL);
    CHECK(s == SENTINEL);
    CHECK_ST(symgen_sincos(nan_value(), NULL, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_sincos(SYMGEN_R(1.0), &s, &c), SYMGEN_OK);
    CHECK(near(s, SYMGEN_SIN(SYMGEN_R(1.0)), TOL(1e-15, 1e-6)) && near(c, SYMGEN_COS(SYMGEN_R(1.0)), TOL(1e-15, 1e-6)));
}

void test_trig(void)
{
    test_accuracy();
    test_exact_values();
    test_statuses();
}
