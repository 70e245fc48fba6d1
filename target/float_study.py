"""Float vs double study of the planner's damped-least-squares solve (issue 12).

    PYTHONPATH=. python target/float_study.py [--robots 50] [--paths 2] [--runtime DIR] [--out F.json]

Two parts, over the five paper scenarios and `robots` random robots (symgen.random_robot,
n = 6 or 7, seed = index) with `paths` random paths each (random mode 1..5, start, 2-5 cm
and 4-8 deg targets, base steered by a few degrees, 2 s (--duration) at dt = 0.01, adaptive or constant
damping):

1. solve: the candidate solves side by side on the task matrices A and right-hand sides b
   of the double run (every 5th row; lambda as the double run used it), each computed in
   float32 (numpy/LAPACK single precision) against the same candidate in float64:
     cholesky        A A^T + lambda^2 I, Cholesky, qdot = A^T y (the solve before issue 12)
     equil_cholesky  rows of A and b scaled to unit norm first (damping then acts on the
                     scaled problem), then as cholesky
     qr              Householder QR of [A^T; lambda I], qdot = Q_1 R^-T b (the runtime now)
     equil_qr        rows scaled first, then qr
   Error: max over rows of |qdot_f - qdot_d|_inf / (full scale = max |qdot_d| of the run).
2. run: the C planner through the binding (symgen.cbind), host builds of the runtime with
   the robot's generated double and float code, float vs double: statuses, the joint-rate
   error relative to full scale, the final end-effector position (mm) and orientation (deg)
   differences. A case is *fit* in float when both runs complete, the statuses agree at every
   step, qdot stays within 1e-3 of full scale and the final pose within 1 mm and 0.01 deg.
   --runtime DIR runs part 2 with another runtime_c folder (e.g. an export of the commit
   before, for the side-by-side "before" figures).

Prints a markdown summary; --out writes every per-case figure as JSON. The same four
candidates in C on the Cortex-M targets (instructions, stack, code size, the singular path):
target/solve_study/, `make -C target solve-study`.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.linalg import solve_triangular

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from symgen.cbind import planner as cplanner  # noqa: E402
from symgen.cbind.build import build_library  # noqa: E402
from symgen.codegen import generator  # noqa: E402
from symgen.planning import backends  # noqa: E402
from symgen.planning.scenario import load_scenario, parse_scenario_text  # noqa: E402
from symgen.random_robot import random_robot  # noqa: E402
from symgen.robot_toml import robot_to_toml  # noqa: E402
from symgen.reference.planner_numpy import Planner  # noqa: E402

PAPER = ("paper-4.1", "paper-4.2", "paper-4.3", "paper-4.4", "paper-4.5")
CANDIDATES = ("cholesky", "equil_cholesky", "qr", "equil_qr")
QDOT_TOL, POS_TOL_MM, ORI_TOL_DEG = 1e-3, 1.0, 0.01


# ------------------------------------------------------------------ part 1: the solves

def candidate_solve(cand: str, A: np.ndarray, b: np.ndarray, lam: float, dt) -> np.ndarray | None:
    """qdot of one candidate, every operation in precision dt (None: the factor failed)."""
    A, b, lam = A.astype(dt), b.astype(dt), dt(lam)
    m, n = A.shape
    if cand.startswith("equil"):
        d = (dt(1.0) / np.sqrt((A * A).sum(axis=1))).astype(dt)
        A, b = (d[:, None] * A).astype(dt), (d * b).astype(dt)
    try:
        if cand.endswith("cholesky"):
            M = (A @ A.T).astype(dt) + (lam * lam) * np.eye(m, dtype=dt)
            L = np.linalg.cholesky(M)
            y = solve_triangular(L.T, solve_triangular(L, b, lower=True), lower=False)
            q = A.T @ y
        else:
            B = np.vstack([A.T, lam * np.eye(m, dtype=dt)])
            Q, R = np.linalg.qr(B)
            q = Q[:n] @ solve_triangular(R.T, b, lower=True)
    except np.linalg.LinAlgError:
        return None
    assert q.dtype == dt
    return q.astype(float) if np.all(np.isfinite(q)) else None


def exact_solve(A: np.ndarray, b: np.ndarray, lam: float) -> np.ndarray:
    """qdot = A^T (A A^T + lam^2 I)^-1 b in exact rational arithmetic (fractions) on the
    double entries: the reference for the double solves' own error."""
    from fractions import Fraction as F
    m, n = A.shape
    Af = [[F(float(A[i, j])) for j in range(n)] for i in range(m)]
    l2 = F(float(lam)) ** 2
    M = [[sum((Af[i][k] * Af[j][k] for k in range(n)), F(0)) + (l2 if i == j else 0) for j in range(m)]
         + [F(float(b[i]))] for i in range(m)]
    for c in range(m):     # Gauss-Jordan (M is positive definite: no pivoting needed)
        p = M[c][c]
        M[c] = [x / p for x in M[c]]
        for r in range(m):
            if r != c and M[r][c] != 0:
                f = M[r][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    y = [M[i][m] for i in range(m)]
    return np.array([float(sum((Af[i][j] * y[i] for i in range(m)), F(0))) for j in range(n)])


def double_part(sc, log, every: int = 20) -> dict:
    """The double solves' own error against the exact solve on the double run's (A, b,
    lambda), every `every`-th row: max |qdot - qdot_exact| / full scale."""
    P = Planner(sc)
    err = {"cholesky": 0.0, "qr": 0.0}
    scale = max(np.abs(log["qdot"]).max(), 1e-300)
    for k in range(0, len(log["t"]) - 1, every):
        if log["status"][k] != 0:
            break
        P.eval_terms(log["quat"][k], log["theta"][k])
        A, b = P.task(k * sc.dt)
        ex = exact_solve(A, b, log["lam"][k])
        for c in err:
            q = candidate_solve(c, A, b, log["lam"][k], np.float64)
            err[c] = max(err[c], math.inf if q is None else float(np.abs(q - ex).max() / scale))
    return err


def solve_part(sc, log) -> dict:
    """The candidates' float errors on the double run's (A, b, lambda), and the conditioning."""
    P = Planner(sc)
    rows = range(0, max(len(log["t"]) - 1, 1), 5)
    q = {c: {"f": [], "d": []} for c in CANDIDATES}
    cond, cond_eq = 0.0, 0.0
    failed = {c: 0 for c in CANDIDATES}
    for k in rows:
        if log["status"][k] != 0:
            break
        P.eval_terms(log["quat"][k], log["theta"][k])
        A, b = P.task(k * sc.dt)
        s = np.linalg.svd(A, compute_uv=False)
        cond = max(cond, s[0] / s[-1] if s[-1] > 0 else math.inf)
        se = np.linalg.svd(A / np.linalg.norm(A, axis=1)[:, None], compute_uv=False)
        cond_eq = max(cond_eq, se[0] / se[-1] if se[-1] > 0 else math.inf)
        for c in CANDIDATES:
            qf = candidate_solve(c, A, b, log["lam"][k], np.float32)
            qd = candidate_solve(c, A, b, log["lam"][k], np.float64)
            if qf is None or qd is None:
                failed[c] += 1
                continue
            q[c]["f"].append(qf)
            q[c]["d"].append(qd)
    out = {"cond_A": cond, "cond_A_row_equilibrated": cond_eq}
    for c in CANDIDATES:
        if not q[c]["d"]:
            out[c] = None
            continue
        f, d = np.array(q[c]["f"]), np.array(q[c]["d"])
        scale = max(np.abs(d).max(), 1e-300)
        out[c] = {"qdot_err": float(np.abs(f - d).max() / scale), "factor_failed": failed[c]}
    return out


# ------------------------------------------------------------------ part 2: the C runs

def rot_angle_deg(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """The angle of Ra^T Rb from its skew part (asin |vee((D - D^T) / 2)|, well conditioned
    near 0, where acos((tr D - 1) / 2) turns a 1e-7 orthonormality error of a float
    rotation into 0.03 deg); acos for angles beyond 45 deg."""
    D = Ra.T @ Rb
    e = 0.5 * np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]])
    s = min(1.0, float(np.linalg.norm(e)))
    c = (np.trace(D) - 1.0) / 2.0
    return math.degrees(math.asin(s) if c > math.sqrt(0.5) else math.acos(min(1.0, max(-1.0, c))))


def compare_runs(sc, d: dict, f: dict) -> dict:
    N = int(round(sc.t_f / sc.dt))
    rows = min(len(d["t"]), len(f["t"]))
    same = d["status"][:rows] == f["status"][:rows]
    first = int(np.argmin(same)) if not same.all() else -1
    upto = rows if first < 0 else first
    scale = max(np.abs(d["qdot"]).max(), 1e-300)
    qerr = float(np.abs(f["qdot"][:upto] - d["qdot"][:upto]).max() / scale) if upto else math.inf
    complete_d = len(d["t"]) == N + 1 and d["status"][-1] == 0
    complete_f = len(f["t"]) == N + 1 and f["status"][-1] == 0
    res = {"steps": N, "complete_double": bool(complete_d), "complete_float": bool(complete_f),
           "first_status_mismatch": first, "qdot_err": qerr,
           "singular_steps_double": int(d["singular"].sum()), "singular_mismatch": int(
               (d["singular"][:upto] != f["singular"][:upto]).sum())}
    if complete_d and complete_f:
        res["pos_err_mm"] = float(np.linalg.norm(f["p_e"][-1] - d["p_e"][-1]) * 1e3)
        res["ori_err_deg"] = rot_angle_deg(d["R_e"][-1], f["R_e"][-1])
    reasons = []
    if not complete_d:
        reasons.append(f"the double run stops at row {len(d['t']) - 1} "
                       f"({d['status'][-1]}): the case is not a valid reference")
    elif not complete_f:
        reasons.append(f"the float run stops at row {len(f['t']) - 1} (status {f['status'][-1]})")
    if first >= 0 and complete_d:
        reasons.append(f"statuses differ from row {first}")
    if qerr > QDOT_TOL:
        reasons.append(f"qdot error {qerr:.2g} of full scale")
    if res.get("pos_err_mm", 0.0) > POS_TOL_MM:
        reasons.append(f"final position {res['pos_err_mm']:.3g} mm off")
    if res.get("ori_err_deg", 0.0) > ORI_TOL_DEG:
        reasons.append(f"final orientation {res['ori_err_deg']:.3g} deg off")
    res["valid"] = bool(complete_d)
    res["fit"] = not reasons
    res["why_not"] = "; ".join(reasons)
    return res


def run_c(sc, gen: Path, precision: str, runtime: Path | None, cache: Path, extra_sources=()) -> dict:
    lib = build_library(gen, precision=precision, cache_dir=cache, runtime_dir=runtime,
                        extra_sources=extra_sources)
    return cplanner.run(lib, f"{sc.robot.name}_model", backends.c_config(sc), np.array(sc.theta0, dtype=float),
                        np.array(sc.quat0, dtype=float), limits=(sc.robot.lower_limits, sc.robot.upper_limits))


# ------------------------------------------------------------------ the cases

SOLVERS = ('damping = "adaptive"\nepsilon = 0.02\nlambda_max = 0.05',
           'damping = "constant"\nlambda = 0.02\nepsilon = 0.02')


def random_cases(robots: int, paths: int, tmp: Path, duration: float = 2.0):
    """(name, scenario, generated double folder, generated float folder) per random path."""
    from symgen.rotations import axis_angle_matrix, matrix_to_euler_zyx

    for r in range(robots):
        n = 6 + r % 2
        robot = random_robot(n, seed=1000 + r)
        rdir = tmp / robot.name
        rdir.mkdir(parents=True, exist_ok=True)
        (rdir / f"{robot.name}.toml").write_text(re.sub(r"rate_limit = \S+", "rate_limit = 2000.0",
                                                        robot_to_toml(robot)))
        gens = {}
        for p in range(paths):
            rng = np.random.default_rng(10_000 * r + p)
            mode = int(rng.integers(1, 6))
            theta = rng.uniform(-60.0, 60.0, n).tolist()
            base = rng.uniform(-10.0, 10.0, 3).tolist()
            head = [f'name = "rand{r}-{p}"', f'robot = "{robot.name}.toml"', f"mode = {mode}", "[initial]",
                    f"theta_deg = {theta}", f"base_euler_zyx_deg = {base}"]
            tail = ["[timing]", f"t_f = {duration!r}", f"t_s = {duration / 4!r}", "dt = 0.01", "[solver]", SOLVERS[p % 2],
                    'integrator = "euler"', "feedback_gain = 0.0", ""]
            start = parse_scenario_text("\n".join(head + ["[target]", "position_displacement = [0.0, 0.0, 0.0]"]
                                                  + tail).replace(f"mode = {mode}", "mode = 2"),
                                        str(rdir / "start.toml"), rdir)
            if not gens:   # the robot as the file gives it (rate limits widened)
                for prec in ("double", "float"):
                    gens[prec] = rdir / f"gen_{prec}" / robot.name
                    generator.write_folder(generator.generate(start.robot, prec), gens[prec])
            info = start.modes[mode - 1]
            target = []
            if info.tracks_position:
                u = rng.normal(size=3)
                target.append(f"position_displacement = {(u / np.linalg.norm(u) * rng.uniform(0.02, 0.05)).tolist()}")
            if info.tracks_orientation:
                u = rng.normal(size=3)
                Rf = axis_angle_matrix(u / np.linalg.norm(u), math.radians(rng.uniform(4.0, 8.0))) @ start.R_e0
                target.append(f"orientation_euler_zyx_deg = {np.degrees(matrix_to_euler_zyx(Rf)).tolist()}")
            if info.steers_base:
                target.append(f"base_euler_zyx_deg = {(np.array(base) + rng.uniform(-3.0, 3.0, 3)).tolist()}")
            sc = parse_scenario_text("\n".join(head + ["[target]"] + target + tail), str(rdir / f"p{p}.toml"), rdir)
            yield f"{robot.name}/path{p} (mode {mode})", sc, gens["double"], gens["float"]


def paper_cases():
    for name in PAPER:
        yield name, load_scenario(name), ROOT / "generated" / "xu2008", ROOT / "generated" / "xu2008_float"


# ------------------------------------------------------------------ report

def summary(results: list[dict]) -> str:
    L = ["| case | cond(A) | cond(A), rows equilibrated | " + " | ".join(f"solve {c}" for c in CANDIDATES)
         + " | run: qdot error | final position (mm) | final orientation (deg) | fit |",
         "| --- | --- | --- | " + " | ".join("---" for _ in CANDIDATES) + " | --- | --- | --- | --- |"]
    for r in results:
        if not r["name"].startswith("paper"):
            continue
        s, c = r["solve"], r["run"]
        L.append(f"| {r['name']} | {s['cond_A']:.3g} | {s['cond_A_row_equilibrated']:.3g} | "
                 + " | ".join("fails" if s[k] is None else f"{s[k]['qdot_err']:.2g}" for k in CANDIDATES)
                 + f" | {c['qdot_err']:.2g} | {c.get('pos_err_mm', float('nan')):.2g} | "
                 f"{c.get('ori_err_deg', float('nan')):.2g} | {'yes' if c['fit'] else 'no: ' + c['why_not']} |")
    paper = [r for r in results if "double_solve_vs_exact" in r]
    if paper:
        L += ["", "Double: the solves' own error against the exact (rational) solve of the same A, b, lambda "
              "(every 20th row of the double run), relative to full scale:", "",
              "| case | cholesky (before) | qr (now) |", "| --- | --- | --- |"]
        for r in paper:
            e = r["double_solve_vs_exact"]
            L.append(f"| {r['name']} | {e['cholesky']:.2g} | {e['qr']:.2g} |")
    rand = [r for r in results if not r["name"].startswith("paper")]
    if rand:
        L.append("")
        L.append(f"Random robots and paths: {len(rand)}.")
        L.append("")
        L.append("| solve candidate | median float error | 90th percentile | worst | factor failed (rows) |")
        L.append("| --- | --- | --- | --- | --- |")
        for k in CANDIDATES:
            e = [r["solve"][k]["qdot_err"] for r in rand if r["solve"][k] is not None]
            nf = sum(r["solve"][k]["factor_failed"] for r in rand if r["solve"][k] is not None)
            nf += sum(1 for r in rand if r["solve"][k] is None)
            L.append(f"| {k} | {np.median(e):.2g} | {np.percentile(e, 90):.2g} | {max(e):.2g} | {nf} |")
        valid = [r for r in rand if r["run"]["valid"]]
        fit = [r for r in valid if r["run"]["fit"]]
        L.append("")
        L.append(f"C planner, float vs double: {len(fit)} of {len(valid)} valid cases fit "
                 f"({100.0 * len(fit) / max(len(valid), 1):.0f}%); {len(rand) - len(valid)} more cases "
                 "are not valid references (the double run itself stops).")
        for r in rand:
            if not r["run"]["fit"]:
                L.append(f"- {r['name']}: {r['run']['why_not']} (cond(A) {r['solve']['cond_A']:.3g}, "
                         f"row-equilibrated {r['solve']['cond_A_row_equilibrated']:.3g})")
    return "\n".join(L) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=50)
    ap.add_argument("--paths", type=int, default=2)
    ap.add_argument("--runtime", type=Path, help="runtime_c folder for the C runs (default: this checkout's)")
    ap.add_argument("--no-paper", action="store_true")
    ap.add_argument("--duration", type=float, default=2.0,
                    help="t_f of the random paths in s (t_s = t_f / 4, dt = 0.01; default 2)")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    results = []
    with tempfile.TemporaryDirectory(prefix="float_study-") as tmp:
        tmp = Path(tmp)
        cache = tmp / "cache"
        cases = ([] if args.no_paper else list(paper_cases()))
        for name, sc, gen_d, gen_f in cases + list(random_cases(args.robots, args.paths, tmp / "robots", args.duration)):
            d = run_c(sc, gen_d, "double", args.runtime, cache)
            f = run_c(sc, gen_f, "float", args.runtime, cache)
            results.append({"name": name, "mode": sc.mode, "n": sc.robot.n, "damping": sc.damping,
                            "solve": solve_part(sc, d), "run": compare_runs(sc, d, f)})
            if name.startswith("paper"):
                results[-1]["double_solve_vs_exact"] = double_part(sc, d)
            print(f"{name}: run {results[-1]['run']['why_not'] or 'fit'}", file=sys.stderr)
    if args.out:
        args.out.write_text(json.dumps(results, indent=1) + "\n")
    sys.stdout.write(summary(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
