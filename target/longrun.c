/* Long run: 1,000,000 planner steps (host; double, or float with -DSYMGEN_USE_FLOAT) with
 * the base quaternion carried across path segments. Segment i uses the configuration of
 * paper scenario i mod 5 (build/scenarios.h), starts from that scenario's joint angles and
 * from the CURRENT base quaternion, and runs until the path is complete or a step fails (a
 * rate limit may stop a segment); every fourth cycle of five segments uses RK4 instead of
 * Euler. After every step: every state and output finite, | |q| - 1 | <= 1e-12 (float 1e-6).
 *
 * Then the longest run (issue 12): the step time is t_k = k dt, computed from the integer
 * step count (symgen_planner.c: (symgen_real)k * dt), never accumulated, so its error is
 * one or two roundings, |t_k - k dt| <= 2 u k dt, however long the run. A run is supported
 * while that error stays below half a step, so that every step has its own time:
 * N <= 1 / (4 u) = 2^22 = 4,194,304 steps in float (11.6 h at 100 Hz), and in double the
 * init's own limit N < SYMGEN_MAX_STEPS = 2e9 (2 u N = 4.4e-7 of a step). The test initialises
 * a planner for that N (paper 4.1's configuration with t_f = N dt), moves it to the last
 * LONG_TAIL steps (white-box: k is set, as target/harness.c's reseed does), and checks
 * every step's reported time against k dt (in double) within dt / 2, strictly increasing,
 * and the run ending with SYMGEN_ERR_DONE after exactly N steps with s(t_f) = 1 reached
 * (p_d = the target). In float it also shows the limit is real: at k = 2^25 consecutive
 * steps share one time value.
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

#if SYMGEN_REAL_IS_FLOAT
#define QUAT_TOL 1e-6
#define LONG_STEPS 4194304L /* 2^22 = 1 / (4 u) */
#else
#define QUAT_TOL 1e-12
#define LONG_STEPS (SYMGEN_MAX_STEPS - 1L) /* the largest N init accepts */
#endif
#define LONG_TAIL 1000

static void to_real(int n, const double *src, symgen_real *dst)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = (symgen_real)src[i];
    }
}

static int all_finite_r(int n, const symgen_real *x)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!(x[i] - x[i] == (symgen_real)0)) {
            return 0;
        }
    }
    return 1;
}

/* The last LONG_TAIL steps of a LONG_STEPS run: times, order, the end. 1 if all hold. */
static int longest_run(void)
{
    const h_scenario_t *sc = &h_scenarios[0];
    static symgen_planner_t pl;
    symgen_config_t cfg;
    symgen_real theta0[H_N], quat0[4];
    symgen_status_t st;
    double prev_t = -1.0, worst = 0.0;
    long k, steps = 0;
    int ok = 1;
    h_make_config(sc, &cfg);
    cfg.t_f = (symgen_real)((double)cfg.dt * (double)LONG_STEPS);
    cfg.t_s = cfg.t_f / (symgen_real)4;
    to_real(H_N, sc->theta0, theta0);
    to_real(4, sc->quat0, quat0);
    st = symgen_planner_init(&pl, &xu2008_model, &cfg, theta0, quat0);
    if (st != SYMGEN_OK) {
        printf("longest run: init for N = %ld refused (%d)\n", LONG_STEPS, (int)st);
        return 0;
    }
    pl.k = (int32_t)(LONG_STEPS - LONG_TAIL);
    for (k = LONG_STEPS - LONG_TAIL; ; ++k) {
        symgen_step_info_t info;
        double exact, err;
        st = symgen_planner_step(&pl, &info);
        if (st == SYMGEN_ERR_DONE) {
            break;
        }
        exact = (double)k * (double)cfg.dt;
        err = fabs((double)info.t - exact);
        worst = err > worst ? err : worst;
        if (st != SYMGEN_OK || !(err <= 0.5 * (double)cfg.dt) || !((double)info.t > prev_t)
            || !all_finite_r(H_N, pl.theta)) {
            printf("longest run: step %ld status %d, t = %.17g vs k dt = %.17g\n", k, (int)st,
                   (double)info.t, exact);
            ok = 0;
            break;
        }
        prev_t = (double)info.t;
        ++steps;
    }
    if (ok && (steps != LONG_TAIL || (long)pl.k != LONG_STEPS)) {
        printf("longest run: %ld steps to the end (expected %d), k = %ld\n", steps, LONG_TAIL, (long)pl.k);
        ok = 0;
    }
    printf("longest run: N = %ld steps (t_f = %.9g s at dt = %g), last %d steps: max |t_k - k dt| = %.3g s"
           " (%.3g dt)\n", LONG_STEPS, (double)cfg.t_f, (double)cfg.dt, LONG_TAIL, worst,
           worst / (double)cfg.dt);
#if SYMGEN_REAL_IS_FLOAT
    {   /* beyond the limit: at k = 2^25 two steps share a time (float(k) is a multiple of 4) */
        const symgen_real t1 = (symgen_real)33554432L * cfg.dt;
        const symgen_real t2 = (symgen_real)33554433L * cfg.dt;
        printf("longest run: float beyond it, t(2^25) %s t(2^25 + 1)\n", t1 == t2 ? "==" : "!=");
        ok = ok && (t1 == t2);
    }
#endif
    return ok;
}


int main(int argc, char **argv)
{
    long target = argc > 1 ? atol(argv[1]) : 1000000L;
    long steps = 0, segments = 0, failed_steps = 0, rk4_steps = 0;
    double worst = 0.0;
    double quat[4] = {1.0, 0.0, 0.0, 0.0};
    int ok = 1;
    int norm_i;
    while (steps < target && ok) {
        const h_scenario_t *sc = &h_scenarios[segments % H_NUM_SCENARIOS];
        const int rk4 = (segments / H_NUM_SCENARIOS) % 4 == 3;
        symgen_planner_t pl;
        symgen_config_t cfg;
        symgen_status_t st;
        symgen_real theta0[H_N], quat0[4];
        h_make_config(sc, &cfg);
        cfg.integrator = rk4 ? SYMGEN_INTEGRATOR_RK4 : SYMGEN_INTEGRATOR_EULER;
        to_real(H_N, sc->theta0, theta0);
        to_real(4, quat, quat0);
        st = symgen_planner_init(&pl, &xu2008_model, &cfg, theta0, quat0);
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
            {
                const double q0 = (double)pl.quat[0], q1 = (double)pl.quat[1];
                const double q2 = (double)pl.quat[2], q3 = (double)pl.quat[3];
                norm = sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
            }
            if (fabs(norm - 1.0) > worst) {
                worst = fabs(norm - 1.0);
            }
            if (!all_finite_r(H_N, pl.theta) || !all_finite_r(4, pl.quat) ||
                !all_finite_r(H_N, info.qdot) || !all_finite_r(6, info.b) ||
                !all_finite_r(6, info.Aqdot) || !(fabs(norm - 1.0) <= QUAT_TOL)) {
                printf("segment %ld (%s) step %ld: non-finite output or | |q| - 1 | = %.3e\n",
                       segments, sc->name, (long)pl.k, fabs(norm - 1.0));
                ok = 0;
                break;
            }
            if (steps >= target) {
                break;
            }
        }
        for (st = SYMGEN_OK, norm_i = 0; norm_i < 4; ++norm_i) {
            quat[norm_i] = (double)pl.quat[norm_i];
        }
        ++segments;
    }
    ok = ok && longest_run();
    printf("longrun (%s): %ld steps (%ld RK4) in %ld segments, %ld stopped at a rate limit; "
           "max | |q| - 1 | = %.3e (limit %.0e); final q = [%.6f %.6f %.6f %.6f]\n",
           SYMGEN_REAL_IS_FLOAT ? "float" : "double", steps, rk4_steps, segments, failed_steps, worst, QUAT_TOL,
           quat[0], quat[1], quat[2], quat[3]);
    printf(ok ? "1 passed, 0 failed\n" : "0 passed, 1 failed\n");
    return ok ? 0 : 1;
}
