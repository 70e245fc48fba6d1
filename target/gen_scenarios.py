"""Write the paper scenarios as a C header for the target harness (target/harness.c).

Usage: python target/gen_scenarios.py OUT.h [SCENARIO ...]   (default: paper-4.1 .. paper-4.5)

Everything is resolved by the Python scenario loader (symgen.planning.scenario), so the
harness sees exactly the start state and targets the Python and C planners see. Values are
printed with 17 significant digits (round-trip exact for double). Matrices are column-major.

It also runs the Python reference planner (symgen.planning.backends.run(sc, "python")) over
each scenario and records cond_Mc, the largest 2-norm condition number of
M_c = A A^T + lambda^2 I, and cond_s, that of the row-equilibrated [A, lambda I] (from the
SVD at every logged state): the harness scales its precision tolerances by cond_s (the
runtime's QR solve of [A^T; lambda I] is column-wise backward stable, so its forward error,
and that of row-wise O(u) errors in the model terms, is of order cond_s times the unit
roundoff; a normal-equations solve would be cond(M_c) u).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from symgen.planning.backends import run  # noqa: E402
from symgen.planning.scenario import load_scenario  # noqa: E402

DEFAULT = ["paper-4.1", "paper-4.2", "paper-4.3", "paper-4.4", "paper-4.5"]
DAMPING = {"constant": "SYMGEN_DAMPING_CONSTANT", "adaptive": "SYMGEN_DAMPING_ADAPTIVE",
           "none": "SYMGEN_DAMPING_NONE"}
INTEGRATOR = {"euler": "H_INTEGRATOR_EULER", "rk4": "H_INTEGRATOR_RK4"}


# The planner configuration of a scenario (for the harness and longrun.c).
MAKE_CONFIG = """static inline void h_make_config(const h_scenario_t *sc, symgen_config_t *c)
{
    int i;
    memset(c, 0, sizeof *c);
    c->mode = sc->mode;
    c->damping = sc->damping;
    c->integrator = sc->integrator;
    c->dt = (symgen_real)sc->dt;
    c->t_f = (symgen_real)sc->t_f;
    c->t_s = (symgen_real)sc->t_s;
    c->lambda = (symgen_real)sc->lambda;
    c->epsilon = (symgen_real)sc->epsilon;
    c->lambda_max = (symgen_real)sc->lambda_max;
    c->feedback_gain = (symgen_real)sc->feedback_gain;
    for (i = 0; i < 9; ++i) {
        c->R_target[i] = (symgen_real)sc->R_target[i];
        if (i < 3) {
            c->p_target[i] = (symgen_real)sc->p_target[i];
        }
        if (i < 4) {
            c->quat_base_target[i] = (symgen_real)sc->quat_target[i];
        }
    }
}
"""


def arr(a) -> str:
    return "{" + ", ".join(f"{float(x):.17g}" for x in np.asarray(a, dtype=float).ravel(order="F")) + "}"


def _task_matrix(sc):
    """A function (quat, theta, t) -> the step's task matrix A, from the reference planner's
    task assembly (symgen.reference.planner_numpy: the rows of the mode table)."""
    from symgen.reference.planner_numpy import Planner

    ref = Planner(sc)

    def task(quat, theta, t):
        ref.eval_terms(quat, theta)
        return ref.task(t)[0]
    return task


def conditioning(sc) -> tuple[float, float]:
    """Over the reference run: max cond(A A^T + lambda^2 I) (what a normal-equations solve
    is sensitive to) and max cond(D [A, lambda I]) with D scaling the rows of [A, lambda I]
    to unit norm (what the QR solve of [A^T; lambda I] and errors of O(u) relative to each
    row of A are sensitive to), A the step's task matrix."""
    log = run(sc, "python")
    task = _task_matrix(sc)
    worst, worst_s = 1.0, 1.0
    for k in range(len(log["t"]) - 1):  # the last row of a complete run takes no step
        A = task(log["quat"][k], log["theta"][k], float(log["t"][k]))
        s = np.linalg.svd(A, compute_uv=False)
        lam = float(log["lam"][k])
        worst = max(worst, (s[0] ** 2 + lam * lam) / (s[-1] ** 2 + lam * lam))
        B = np.hstack([A, lam * np.eye(len(A))])
        ss = np.linalg.svd(B / np.linalg.norm(B, axis=1)[:, None], compute_uv=False)
        worst_s = max(worst_s, ss[0] / ss[-1])
    return worst, worst_s


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[0])
    names = argv[1:] or DEFAULT
    rows = []
    n = None
    for name in names:
        sc = load_scenario(name)
        n = len(sc.theta0) if n is None else n
        if len(sc.theta0) != n:
            raise SystemExit("all scenarios must use robots with the same n")
        conds = conditioning(sc)
        rows.append(
            "    {\n"
            f"        \"{sc.name}\", {sc.mode}, {DAMPING[sc.damping]}, {INTEGRATOR[sc.integrator]}, {sc.steps},\n"
            f"        {sc.dt:.17g}, {sc.t_f:.17g}, {sc.t_s:.17g},\n"
            f"        {sc.lam:.17g}, {sc.epsilon:.17g}, {sc.lambda_max:.17g}, {sc.feedback_gain:.17g},\n"
            f"        {arr(sc.theta0)},\n"
            f"        {arr(sc.quat0)},\n"
            f"        {arr(sc.p_target)},\n"
            f"        {arr(sc.R_target)},\n"
            f"        {arr(sc.quat_target)},\n"
            f"        {conds[0]:.6g}, {conds[1]:.6g}\n"
            "    }")
    text = (
        "/* Generated by target/gen_scenarios.py from the scenario TOML files; do not edit. */\n"
        "#ifndef HARNESS_SCENARIOS_H\n#define HARNESS_SCENARIOS_H\n\n#include <string.h>\n\n#include \"symgen.h\"\n\n"
        f"#define H_N {n}\n#define H_NUM_SCENARIOS {len(rows)}\n\n"
        "typedef struct {\n"
        "    const char *name;\n    int mode, damping, integrator, steps;\n"
        "    double dt, t_f, t_s, lambda, epsilon, lambda_max, feedback_gain;\n"
        "    double theta0[H_N], quat0[4], p_target[3], R_target[9], quat_target[4];\n"
        "    double cond_Mc; /* max cond(A A^T + lambda^2 I) along the Python reference run */\n"
        "    double cond_s;  /* max cond(D [A, lambda I]), rows scaled to unit norm, along it */\n"
        "} h_scenario_t;\n\n"
        "static const h_scenario_t h_scenarios[H_NUM_SCENARIOS] = {\n"
        + ",\n".join(rows) + "\n};\n\n" + MAKE_CONFIG + "\n#endif\n")
    out.parent.mkdir(parents=True, exist_ok=True)
    if not out.is_file() or out.read_text() != text:
        out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
