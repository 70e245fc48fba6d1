/* The dual-arm robot's scenarios through the C planner on a target (QEMU Cortex-M, built
 * by target/dualarm.mk) or the host: every case of dualarm_cases.h (symgen export-config
 * headers) is run to its end, and the harness prints one line per case
 *   CASE <name> status <st> steps <k> theta <n values> quat <4 values>
 * (%a: exact), plus the build's struct sizes. tests/runtime/test_dualarm_target.py compares
 * the lines with the same scenarios through the host C library. Exit status 0. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "symgen.h"
#include "dualarm_model.h"
#include "dualarm_cases.h"

static symgen_planner_t planner;

/* Instructions per symgen_planner_step on ARM (QEMU -icount: SysTick counts virtual time,
 * a fixed number of ticks per instruction, calibrated on a spin loop of known length; the
 * method of target/harness.c): one line per case
 *   INSN <name> steps <count> mean <x> min <x> max <x>
 * The host build has no counter and prints no INSN lines. */
#if defined(__arm__)
#define DA_SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define DA_SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define DA_SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define DA_MEASURE 1

static double ticks_per_insn;
static uint32_t empty_ticks;

/* SysTick ticks between two reads, modulo 2^24 (the counter counts down, 24 bits). */
static uint32_t ticks_since(uint32_t start)
{
    return (start - DA_SYST_CVR) & 0x00FFFFFFu;
}

/* Exactly 2 n instructions (subs + bne per iteration). */
__attribute__((noinline)) static void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

static void calibrate(void)
{
    uint32_t s, t1, t2;
    DA_SYST_RVR = 0x00FFFFFFu;
    DA_SYST_CVR = 0u;
    DA_SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    s = DA_SYST_CVR;
    spin(100000u);
    t1 = ticks_since(s);
    s = DA_SYST_CVR;
    spin(200000u);
    t2 = ticks_since(s);
    ticks_per_insn = (double)(t2 - t1) / 200000.0;
    s = DA_SYST_CVR;
    empty_ticks = ticks_since(s);
}
#else
#define DA_MEASURE 0
#endif

static void run_case(const char *name, const symgen_config_t *config, const symgen_real *theta0,
                     const symgen_real *quat0)
{
    symgen_step_info_t info;
    symgen_real theta[DUALARM_N];
    symgen_real quat[4];
    symgen_status_t st;
    int32_t k = 0;
    int i;
#if DA_MEASURE
    double insn, sum = 0.0, lo = 0.0, hi = 0.0;
    long count = 0;
    uint32_t start;
#endif
    st = symgen_planner_init(&planner, &dualarm_model, config, theta0, quat0);
    if (st == SYMGEN_OK) {
#if DA_MEASURE
        for (;;) {
            start = DA_SYST_CVR;
            st = symgen_planner_step(&planner, &info);
            insn = ticks_per_insn > 0.0 ? (double)(ticks_since(start) - empty_ticks) / ticks_per_insn : 0.0;
            if (st != SYMGEN_OK) {
                break;
            }
            if (count == 0 || insn < lo) {
                lo = insn;
            }
            if (count == 0 || insn > hi) {
                hi = insn;
            }
            sum += insn;
            ++count;
        }
#else
        while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) {
        }
#endif
    }
#if DA_MEASURE
    printf("INSN %s steps %ld mean %.1f min %.1f max %.1f\n", name, count, count > 0 ? sum / (double)count : 0.0,
           lo, hi);
#endif
    printf("CASE %s status %d", name, (int)st);
    if (symgen_planner_get_state(&planner, theta, quat, &k) == SYMGEN_OK) {
        printf(" steps %ld theta", (long)k);
        for (i = 0; i < DUALARM_N; ++i) {
            printf(" %a", (double)theta[i]);
        }
        printf(" quat");
        for (i = 0; i < 4; ++i) {
            printf(" %a", (double)quat[i]);
        }
    }
    printf("\n");
}

int main(void)
{
    printf("SIZES real %d planner %d config %d step_info %d terms %d max_n %d max_m %d max_ee %d\n",
           (int)sizeof(symgen_real), (int)sizeof(symgen_planner_t), (int)sizeof(symgen_config_t),
           (int)sizeof(symgen_step_info_t), (int)sizeof(symgen_terms_t), SYMGEN_MAX_N, SYMGEN_MAX_M,
           SYMGEN_MAX_EE);
#if DA_MEASURE
    calibrate();
#endif
    DUALARM_RUN_CASES(run_case);
    printf("END\n");
    return 0;
}
