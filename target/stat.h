/* Running min / max / mean of a measured figure and its JSON print, for target/harness.c
 * and the solve study (target/solve_study/harness.c). Portable C99. */
#ifndef SYMGEN_TARGET_STAT_H
#define SYMGEN_TARGET_STAT_H

#include <stdio.h>

typedef struct {
    double min, max, sum;
    long count;
} stat_t;

static void stat_add(stat_t *s, double x)
{
    if (s->count == 0 || x < s->min) {
        s->min = x;
    }
    if (s->count == 0 || x > s->max) {
        s->max = x;
    }
    s->sum += x;
    s->count++;
}

/* "name": {"min": ..., "max": ..., "mean": ..., "count": ...} */
static void stat_print(const char *name, const stat_t *s)
{
    printf("\"%s\": {\"min\": %.0f, \"max\": %.0f, \"mean\": %.1f, \"count\": %ld}", name, s->min, s->max,
           s->count > 0 ? s->sum / (double)s->count : 0.0, s->count);
}

#endif
