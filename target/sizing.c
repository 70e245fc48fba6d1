/* Footprint of the planner in a firmware image: this program calls symgen_planner_init and
 * symgen_planner_step; built with -DSIZING_EMPTY it does the same I/O without them. The
 * difference of the two linked images (arm-none-eabi-size, --gc-sections) is what the
 * planner, the generated model and the libm/libgcc routines they pull in cost. */
#include <string.h>

#include "symgen.h"
#include "xu2008_model.h"

static volatile symgen_real sink;
static symgen_planner_t planner;

int main(void)
{
    symgen_real theta0[XU2008_N];
    symgen_real quat0[4];
    symgen_config_t cfg;
    int i;
    memset(&cfg, 0, sizeof cfg);
    for (i = 0; i < XU2008_N; ++i) {
        theta0[i] = sink;
    }
    for (i = 0; i < 4; ++i) {
        quat0[i] = sink;
    }
    cfg.dt = sink;
#ifndef SIZING_EMPTY
    {
        symgen_step_info_t info;
        if (symgen_planner_init(&planner, &xu2008_model, &cfg, theta0, quat0) == SYMGEN_OK) {
            (void)symgen_planner_step(&planner, &info);
            sink = info.qdot[0];
        }
    }
#else
    sink = theta0[0] + quat0[0] + cfg.dt + planner.theta[0];
#endif
    return 0;
}
