/* Latency of the DLS kernels (bench/runtime_ab.py --kernels): m = n = 6 (the paper robot),
 * each call's input made to depend on the previous call's output (as in the planner, where
 * the next step's A depends on this step's qdot), so the time is the dependency chain's,
 * not the throughput of independent calls. Linked with one runtime's sources (internal.h)
 * and, for a runtime with model DLS kernels (SYMGEN_HAS_DLS_KERNELS), the paper robot's
 * generated generated/xu2008/xu2008_dls.c: its m = 6 kernels, as the planner runs them.
 *   dls_latency PART      PART: qr | qr_sigma | dls_constant | dls_adaptive | dls_none
 * prints the best ns per call over ROUNDS samples of CALLS calls. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "internal.h"

#ifdef SYMGEN_HAS_DLS_KERNELS
extern const symgen_dls_kernel_t xu2008_dls_kernels[];
#define QR(A, lam, w) symgen_k_qr(&xu2008_dls_kernels[0], 6, 6, A, lam, w)
#define DLS(A, b, opt, w, q, rep) symgen_k_dls(&xu2008_dls_kernels[0], 6, 6, A, b, opt, w, q, rep)
#else
#define QR(A, lam, w) symgen_k_qr(6, 6, A, lam, w)
#define DLS(A, b, opt, w, q, rep) symgen_k_dls(6, 6, A, b, opt, w, q, rep)
#endif

#define ROUNDS 400
#define CALLS 500

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static symgen_dls_work_t w;
    symgen_real A[36], b[6], q[6] = {0};
    symgen_real sg = 0.0;
    symgen_dls_options_t opt;
    symgen_dls_report_t rep;
    unsigned s = 12345u;
    double best = 1e300;
    int i, r, it, part;
    const char *names[] = {"qr", "qr_sigma", "dls_constant", "dls_adaptive", "dls_none"};
    if (argc != 2) {
        fprintf(stderr, "usage: dls_latency qr|qr_sigma|dls_constant|dls_adaptive|dls_none\n");
        return 2;
    }
    for (part = 0; part < 5 && strcmp(argv[1], names[part]) != 0; ++part) {
    }
    if (part == 5) {
        fprintf(stderr, "unknown part %s\n", argv[1]);
        return 2;
    }
    /* a well-conditioned 6 x 6 A (pseudo-random entries in [-0.5, 0.5] plus the identity) */
    for (i = 0; i < 36; ++i) {
        s = s * 1103515245u + 12345u;
        A[i] = (symgen_real)((double)(s >> 8) / 16777216.0 - 0.5);
    }
    for (i = 0; i < 6; ++i) {
        A[i + 6 * i] += 1.0;
        b[i] = 0.01 * (i + 1);
    }
    opt.damping = part == 3 ? SYMGEN_DAMPING_ADAPTIVE : (part == 4 ? SYMGEN_DAMPING_NONE : SYMGEN_DAMPING_CONSTANT);
    opt.lambda = 0.01;
    opt.epsilon = 0.01;
    opt.lambda_max = 0.05;
    for (r = 0; r < ROUNDS; ++r) {
        const double t0 = now_ns();
        double t;
        for (it = 0; it < CALLS; ++it) {
            if (part <= 1) {
                QR(A, 0.01, &w);
                q[0] = w.L[35];
                if (part == 1) {
                    symgen_k_sigma(6, w.L, w.rd, 1e-4, 0.01, &sg);
                    q[0] = sg;
                }
            } else {
                DLS(A, b, &opt, &w, q, &rep);
            }
            /* the next call depends on this one's result (a change far below A's scale) */
            A[7] = A[7] + 1e-12 * q[0];
            for (i = 0; i < 6; ++i) {
                b[i] = b[i] + 1e-9 * q[i];
            }
        }
        t = (now_ns() - t0) / CALLS;
        if (t < best) {
            best = t;
        }
    }
    printf("%.1f\n", best);
    return (q[0] == q[0]) ? 0 : 1;
}
