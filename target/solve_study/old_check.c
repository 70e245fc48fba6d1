/* Check of the recovered Cholesky (cholesky_old_*.c) against the runtime it came from: the
 * runtime of commit 4219933^ itself (exported from git into the build folder by
 * `make -C target solve-study-oldcheck`), its symgen_k_dls with constant damping lambda on
 * every sample of samples.h. Prints one line per sample, "CAND cholesky <sample> <status>
 * <qdot as %a>", as harness.c does with -DSS_DUMP, so the two outputs can be compared
 * line for line, and on ARM the instructions per call (calls that returned OK) and the stack
 * painted below it. */
#include <stdint.h>
#include <stdio.h>

#include "symgen.h"
#include "internal.h"
#include "samples.h"
#if defined(__arm__)
#include "../arm_measure.h"
#endif

static symgen_dls_work_t work;

int main(void)
{
    int s;
    int i;
    double sum = 0.0;
    double mx = 0.0;
    long count = 0;
    uint32_t stack = 0;
#if defined(__arm__)
    am_systick_init();
    am_calibrate();
#endif
    for (s = 0; s < SS_NUM_SAMPLES; ++s) {
        const ss_sample_t *x = &ss_samples[s];
        symgen_real A[SS_M * SS_N];
        symgen_real b[SS_M];
        symgen_real q[SS_N];
        symgen_dls_options_t opt;
        symgen_dls_report_t rep;
        symgen_status_t st;
        for (i = 0; i < SS_M * SS_N; ++i) {
            A[i] = (symgen_real)x->A[i];
        }
        for (i = 0; i < SS_M; ++i) {
            b[i] = (symgen_real)x->b[i];
            q[i] = SYMGEN_R(0.0);
        }
        opt.damping = SYMGEN_DAMPING_CONSTANT;
        opt.lambda = (symgen_real)x->lam;
        opt.epsilon = (symgen_real)x->eps;
        opt.lambda_max = SYMGEN_R(0.0);
#if defined(__arm__)
        {
            uint32_t t;
            uint32_t used;
            const uintptr_t sp = am_sp();
            am_paint();
            am_begin();
            st = symgen_k_dls(SS_M, SS_N, A, b, &opt, &work, q, &rep);
            t = am_end();
            used = am_used(sp);
            stack = used > stack ? used : stack;
            if (st == SYMGEN_OK) {
                const double n = am_insns(t);
                sum += n;
                mx = n > mx ? n : mx;
                count++;
            }
        }
#else
        st = symgen_k_dls(SS_M, SS_N, A, b, &opt, &work, q, &rep);
#endif
        printf("CAND cholesky %d %d", s, (int)st);
        for (i = 0; i < SS_N; ++i) {
            printf(" %a", st == SYMGEN_OK ? (double)q[i] : 0.0);
        }
        printf("\n");
    }
    printf("OLDCHECK {\"calls_ok\": %ld, \"instructions_mean\": %.1f, \"instructions_max\": %.0f, "
           "\"stack_painted_bytes\": %lu}\n", count, count > 0 ? sum / (double)count : 0.0, mx, (unsigned long)stack);
    return 0;
}
