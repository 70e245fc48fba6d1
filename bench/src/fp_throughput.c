/* The machine's scalar floating-point throughput (bench/arith_bound.py), for the arithmetic
 * lower bound of BENCHMARKS.md. Compiled -O2 -std=c99 -ffp-contract=off -fno-tree-vectorize
 * (scalar SSE2 code, no FMA contraction, as the package's build):
 *   fp_addmul: 12 independent chains x_i = x_i * m + a (12 + m + a fit the 16 SSE registers: no spills; one multiply and one add each per
 *              iteration, no dependence between chains): ns per scalar add or multiply when
 *              the adders and multipliers are kept busy, i.e. the throughput, not the latency;
 *   fp_div:    8 independent chains x_i = a / x_i: ns per scalar division;
 *   fp_sqrt:   8 independent chains x_i = sqrt(x_i + a): ns per square root (+ one add).
 * Each returns ns per operation over `iters` iterations. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <time.h>

volatile double fp_sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

#define CH12(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11)
#define CH8(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)

double fp_addmul(long iters, double m, double a)
{
#define DECL(i) double x##i = 1.0 + 0.01 * (i);
#define STEP(i) x##i = x##i * m + a;
#define SUM(i) + x##i
    CH12(DECL)
    long k;
    double t0 = now_ns(), t1;
    for (k = 0; k < iters; ++k) {
        CH12(STEP)
    }
    t1 = now_ns();
    fp_sink = 0.0 CH12(SUM);
    return (t1 - t0) / ((double)iters * 24.0);
}

double fp_div(long iters, double a)
{
#define DSTEP(i) x##i = a / x##i;
    CH8(DECL)
    long k;
    double t0 = now_ns(), t1;
    for (k = 0; k < iters; ++k) {
        CH8(DSTEP)
    }
    t1 = now_ns();
    fp_sink = 0.0 CH8(SUM);
    return (t1 - t0) / ((double)iters * 8.0);
}

double fp_sqrt(long iters, double a)
{
#define SSTEP(i) x##i = sqrt(x##i + a);
    CH8(DECL)
    long k;
    double t0 = now_ns(), t1;
    for (k = 0; k < iters; ++k) {
        CH8(SSTEP)
    }
    t1 = now_ns();
    fp_sink = 0.0 CH8(SUM);
    return (t1 - t0) / ((double)iters * 8.0);
}
