/* Long run: 1,000,000 planner steps (host, double) with the base quaternion carried
 * across path segments. Segment i uses the configuration of paper scenario i mod 5
 * (build/scenarios.h), starts from that scenario's joint angles and from the CURRENT base
 * quaternion, and runs until the path is complete or a step fails (the G_v scenarios stop
 * at their rate limit); every fourth cycle of five segments uses RK4 instead of Euler.
 * After every step: every state and output finite, | |q| - 1 | <= 1e-12.
 * Prints a summary line and "1 passed, 0 failed" (or "0 passed, 1 failed"); exit 0 on success.
 * Usage: longrun [STEPS] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "symgen.h"
#include "xu2008_model.h"

#define H_INTEGRATOR_EULER SYMGEN_INTEGRATOR_EULER
#define H_INTEGRATOR_RK4 SYMGEN_INTEGRATOR_RK4
#include "scenarios.h"

#define QUAT_TOL 1e-12

static int all_finite(int n, const double *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] - x[i] == 0.0)) {
            return 0;
        }
    }
    return 1;
}

int main(int argc, char **argv)
{
    long target = argc > 1 ? atol(argv[1]) : 1000000L;
    long steps = 0, segments = 0, failed_steps = 0, rk4_steps = 0;
    double worst = 0.0;
    double quat[4] = {1.0, 0.0, 0.0, 0.0};
    int ok = 1;
    while (steps < target && ok) {
        const h_scenario_t *sc = &h_scenarios[segments % H_NUM_SCENARIOS];
        const int rk4 = (segments / H_NUM_SCENARIOS) % 4 == 3;
        symgen_planner_t pl;
        symgen_config_t cfg;
        symgen_status_t st;
        h_make_config(sc, &cfg);
        cfg.integrator = rk4 ? SYMGEN_INTEGRATOR_RK4 : SYMGEN_INTEGRATOR_EULER;
        st = symgen_planner_init(&pl, &xu2008_model, &cfg, sc->theta0, quat);
        if (st != SYMGEN_OK) {
            printf("segment %ld (%s): init failed with status %d\n", segments, sc->name, (int)st);
            ok = 0;
            break;
        }
        for (;;) {
            symgen_step_info_t info;
            double norm;
            st = symgen_planner_step(&pl, &info);
            if (st == SYMGEN_ERR_DONE) {
                break;
            }
            if (st != SYMGEN_OK) {
                if (st != SYMGEN_ERR_RATE_LIMIT) {
                    printf("segment %ld (%s) step %ld: status %d\n", segments, sc->name,
                           (long)pl.k, (int)st);
                    ok = 0;
                }
                ++failed_steps;
                break;
            }
            ++steps;
            rk4_steps += rk4;
            norm = sqrt(pl.quat[0] * pl.quat[0] + pl.quat[1] * pl.quat[1] +
                        pl.quat[2] * pl.quat[2] + pl.quat[3] * pl.quat[3]);
            if (fabs(norm - 1.0) > worst) {
                worst = fabs(norm - 1.0);
            }
            if (!all_finite(H_N, pl.theta) || !all_finite(4, pl.quat) ||
                !all_finite(H_N, info.qdot) || !all_finite(6, info.b) ||
                !all_finite(6, info.Aqdot) || !(fabs(norm - 1.0) <= QUAT_TOL)) {
                printf("segment %ld (%s) step %ld: non-finite output or | |q| - 1 | = %.3e\n",
                       segments, sc->name, (long)pl.k, fabs(norm - 1.0));
                ok = 0;
                break;
            }
            if (steps >= target) {
                break;
            }
        }
        memcpy(quat, pl.quat, sizeof quat);
        ++segments;
    }
    printf("longrun: %ld steps (%ld RK4) in %ld segments, %ld stopped at a rate limit; "
           "max | |q| - 1 | = %.3e (limit %.0e); final q = [%.6f %.6f %.6f %.6f]\n",
           steps, rk4_steps, segments, failed_steps, worst, QUAT_TOL, quat[0], quat[1], quat[2], quat[3]);
    printf(ok ? "1 passed, 0 failed\n" : "0 passed, 1 failed\n");
    return ok ? 0 : 1;
}
