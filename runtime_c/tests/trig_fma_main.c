/* The trig tests alone (test_trig.c), for the `fma` configuration of the Makefile: the
 * runtime's sincos built with FMA contraction (-ffp-contract=fast -march=native), as a
 * firmware may build it (docs/firmware-flags.md). The other modules are not run there:
 * several of them check bit-identity between two evaluations that contraction may round
 * differently. Prints "N passed, N failed" last, like test_main.c. */
#include "test_util.h"

int g_passed = 0;
int g_failed = 0;

int main(void)
{
    test_trig();
    printf("%d passed, %d failed\n", g_passed, g_failed);
    return (g_failed == 0) ? 0 : 1;
}
