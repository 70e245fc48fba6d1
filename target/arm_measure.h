/* Instruction counting and stack painting on the QEMU Cortex-M boards, for target/harness.c
 * and the solve study (target/solve_study/). ARM only.
 * - Counting: under `qemu -icount shift=S` every instruction takes 2^S ns of virtual time
 *   and SysTick counts the board clock, so ticks = instructions * 2^S ns * f_clk.
 *   am_calibrate measures the ratio with two spin lengths (their difference is exactly
 *   200,000 instructions) and the empty measurement; am_end is exact for up to 2^24 ticks
 *   (the counter is 24 bits and counts down), about 5 million instructions at 3.2 ticks each.
 * - Stack: am_paint fills the words between (SP - AM_PAINT_BYTES) and SP - 64 with a pattern;
 *   am_used then finds the lowest overwritten word, which bounds the stack used since. */
#ifndef SYMGEN_TARGET_ARM_MEASURE_H
#define SYMGEN_TARGET_ARM_MEASURE_H

#include <stdint.h>

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static uint32_t am_tick_start;
static double am_ticks_per_insn;
static uint32_t am_empty_ticks;

static void am_systick_init(void)
{
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
}

static void am_begin(void)
{
    am_tick_start = SYST_CVR;
}

/* ticks since am_begin modulo 2^24 (24-bit down counter) */
static uint32_t am_end(void)
{
    uint32_t now = SYST_CVR;
    return (am_tick_start - now) & 0x00FFFFFFu;
}

/* exactly 2 n instructions */
__attribute__((noinline)) static void am_spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

static void am_calibrate(void)
{
    uint32_t t1, t2;
    am_begin();
    am_spin(100000u);
    t1 = am_end();
    am_begin();
    am_spin(200000u);
    t2 = am_end();
    am_ticks_per_insn = (double)(t2 - t1) / 200000.0;
    am_begin();
    am_empty_ticks = am_end();
}

static double am_insns(uint32_t ticks)
{
    return am_ticks_per_insn > 0.0 ? (double)(ticks - am_empty_ticks) / am_ticks_per_insn : 0.0;
}

#define AM_PAINT_BYTES 8192u
#define AM_PAINT 0xC5A5C5A5u

static uintptr_t am_sp(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

static uintptr_t am_paint_top;

__attribute__((noinline)) static void am_paint(void)
{
    volatile uint32_t *p;
    am_paint_top = (am_sp() - 64u) & ~(uintptr_t)3u;
    for (p = (volatile uint32_t *)(am_paint_top - AM_PAINT_BYTES); p < (volatile uint32_t *)am_paint_top; ++p) {
        *p = AM_PAINT;
    }
}

/* bytes of stack below caller_sp used since am_paint */
static uint32_t am_used(uintptr_t caller_sp)
{
    const volatile uint32_t *p = (const volatile uint32_t *)(am_paint_top - AM_PAINT_BYTES);
    while (p < (const volatile uint32_t *)am_paint_top && *p == AM_PAINT) {
        ++p;
    }
    return (uint32_t)(caller_sp - (uintptr_t)p);
}

#endif
