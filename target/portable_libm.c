/* A portable double-precision sin, cos, sincos, atan2 and hypot for the target harness.
 *
 * Why: the host reference (x86-64, glibc) and the Cortex-M7 build (picolibc) have libms
 * that differ by 1 ulp on a few percent of arguments. The planner's paper scenarios 4.2-4.5
 * solve with a poorly conditioned task matrix (sigma_min(G_v) down to 0.0115 at the start
 * of 4.3), which amplifies those 1-ulp differences in the model terms to ~1e-10 relative
 * in qdot. To check that the cross-compiled planner is the same computation as the host
 * one to 1e-12, both harness builds link these functions instead of their libm's: they
 * use only IEEE +, -, *, / and sqrt (correctly rounded everywhere) and must be compiled
 * with -ffp-contract=off, so they return bit-identical results on both machines.
 * (The native-libm difference is measured too: `make -C target m7 H_LIBM=native`.)
 *
 * Accuracy (checked against glibc by tests/gates/test_target.py::test_portable_libm_accuracy):
 * a few ulp for |x| < 1e5 (Cody-Waite reduction with a 3-part pi/2); the planner's
 * angles stay far inside that. NaN and Inf give NaN (sin, cos) as in C99.
 * Not for flight use: the flight build uses the platform libm. */
#include <float.h>
#include <math.h>

/* sin/cos kernels on [-pi/4, pi/4]: the minimax polynomials of fdlibm's k_sin.c / k_cos.c
 * (Copyright (C) 1993 by Sun Microsystems, Inc. Permission to use, copy, modify, and
 * distribute this software is freely granted, provided that this notice is preserved.) */
static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                    S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                    S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                    C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                    C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;

/* pi/2 in three parts of 33 bits (fdlibm's pio2_1, pio2_1t ... as in e_rem_pio2.c). */
static const double PIO2_1 = 1.57079632673412561417e+00;  /* first 33 bits of pi/2 */
static const double PIO2_2 = 6.07710050630396597660e-11;  /* next 33 bits */
static const double PIO2_3 = 2.02226624871116645580e-21;  /* the rest */
static const double INV_PIO2 = 6.36619772367581382433e-01; /* 2/pi */

static double k_sin(double r)
{
    double z = r * r;
    return r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
}

static double k_cos(double r)
{
    double z = r * r;
    double hz = 0.5 * z;
    double w = 1.0 - hz;
    /* 1 - z/2 + z^2 p(z), with the rounding of 1 - z/2 recovered (fdlibm's trick) */
    return w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
}

/* r = x - k pi/2 with k = nearest integer to x 2/pi; returns k mod 4. */
static int reduce(double x, double *r)
{
    double k, fl;
    long q;
    if (fabs(x) <= 7.85398163397448278999e-01) { /* pi/4 */
        *r = x;
        return 0;
    }
    k = x * INV_PIO2;
    fl = floor(k + 0.5); /* floor is exact */
    *r = ((x - fl * PIO2_1) - fl * PIO2_2) - fl * PIO2_3;
    q = (long)fmod(fl, 4.0); /* fmod is exact */
    return (int)((q + 4) % 4);
}

double sin(double x)
{
    double r;
    if (!(x - x == 0.0)) {
        return x - x; /* NaN for NaN and +-Inf */
    }
    switch (reduce(x, &r)) {
    case 0: return k_sin(r);
    case 1: return k_cos(r);
    case 2: return -k_sin(r);
    default: return -k_cos(r);
    }
}

double cos(double x)
{
    double r;
    if (!(x - x == 0.0)) {
        return x - x;
    }
    switch (reduce(x, &r)) {
    case 0: return k_cos(r);
    case 1: return -k_sin(r);
    case 2: return -k_cos(r);
    default: return k_sin(r);
    }
}

/* gcc may merge sin(x) and cos(x) into one sincos call: provide it too (GNU extension). */
void sincos(double x, double *s, double *c);
void sincos(double x, double *s, double *c)
{
    *s = sin(x);
    *c = cos(x);
}

/* atan(t) for 0 <= t <= 1: one half-angle step, atan(t) = 2 atan(t / (1 + sqrt(1 + t^2))),
 * brings the argument below tan(pi/8) = 0.4142; a shift by pi/8 (atan(u) = pi/8 +
 * atan((u - c) / (1 + u c)), c = tan(pi/8)) below 0.2 when needed; then the odd Taylor
 * series to u^27 (|u| <= 0.2: the first omitted term is below 2e-21). */
static double atan_01(double t)
{
    static const double TAN_PI8 = 4.14213562373095034e-01;   /* sqrt(2) - 1 */
    static const double PI8 = 3.92699081698724139500e-01;
    double u = t / (1.0 + sqrt(1.0 + t * t));
    double base = 0.0;
    double z, s;
    int i;
    if (u > 0.2) {
        u = (u - TAN_PI8) / (1.0 + u * TAN_PI8);
        base = PI8;
    }
    z = u * u;
    s = 1.0 / 29.0;
    for (i = 27; i >= 1; i -= 2) {
        s = 1.0 / (double)i - z * s;
    }
    return 2.0 * (base + u * s);
}

double atan2(double y, double x)
{
    static const double PI = 3.14159265358979311600e+00;
    static const double PIO2 = 1.57079632679489655800e+00;
    double ax = fabs(x), ay = fabs(y), a;
    if (x != x || y != y) {
        return x + y;
    }
    if (ax == 0.0 && ay == 0.0) {
        a = 0.0;
    } else if (ay <= ax) {
        a = (ax - ax == 0.0) ? atan_01(ay / ax) : ((ay - ay == 0.0) ? 0.0 : PIO2 / 2.0);
    } else {
        a = (ay - ay == 0.0) ? PIO2 - atan_01(ax / ay) : ((ax - ax == 0.0) ? PIO2 : PIO2 / 2.0);
    }
    if (x < 0.0 || (x == 0.0 && 1.0 / x < 0.0)) {
        a = PI - a;
    }
    return (y < 0.0 || (y == 0.0 && 1.0 / y < 0.0)) ? -a : a;
}

double hypot(double x, double y)
{
    double ax = fabs(x), ay = fabs(y), m, r;
    if (ax - ax != 0.0 || ay - ay != 0.0) {
        return (ax > DBL_MAX || ay > DBL_MAX) ? HUGE_VAL : x + y; /* Inf wins over NaN */
    }
    m = ax > ay ? ax : ay;
    if (m == 0.0) {
        return 0.0;
    }
    r = (ax > ay ? ay : ax) / m;
    return m * sqrt(1.0 + r * r);
}
