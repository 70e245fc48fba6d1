/* The dual-arm robot's scenarios through the C planner on a target (QEMU Cortex-M, built
 * by target/dualarm.mk) or the host: every case of dualarm_cases.h (symgen export-config
 * headers) is run to its end, and the harness prints one line per case
 *   CASE <name> status <st> steps <k> theta <n values> quat <4 values>
 * (%a: exact), plus the build's struct sizes. tests/runtime/test_dualarm_target.py compares
 * the lines with the same scenarios through the host C library. Exit status 0. */
#include <stdio.h>
#include <string.h>

#include "symgen.h"
#include "dualarm_model.h"
#include "dualarm_cases.h"

static symgen_planner_t planner;

static void run_case(const char *name, const symgen_config_t *config, const symgen_real *theta0,
                     const symgen_real *quat0)
{
    symgen_step_info_t info;
    symgen_real theta[DUALARM_N];
    symgen_real quat[4];
    symgen_status_t st;
    int32_t k = 0;
    int i;
    st = symgen_planner_init(&planner, &dualarm_model, config, theta0, quat0);
    if (st == SYMGEN_OK) {
        while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) {
        }
    }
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
    DUALARM_RUN_CASES(run_case);
    printf("END\n");
    return 0;
}
