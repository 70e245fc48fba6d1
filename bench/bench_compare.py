"""Side by side, in one process run: J_g evaluation and one planner step for one robot
(default: the paper's xu2008, from the committed generated/xu2008) with

- generated C (double, -O2; timing loops inside C, loaded by ctypes),
- the numpy reference (symgen/reference/numpy_model.py, computes every model quantity),
- the CasADi Function called from Python (plain call f(q, theta) and the buffer interface),
- Pinocchio C++ (bench/src/pinocchio_bench.cpp against the pin wheel's libpinocchio_default),
- for the planner step also a lean C prototype of the same step (bench/src/lean_step.c,
  checked against symgen_planner_step along the whole path),
- the Python reference planner (symgen.planning, CasADi step terms) when it is importable.

Every engine's J_g is checked against the C one at every state before anything is timed.
The engines run interleaved, `rounds` times; each reports its median over all samples.

    .venv/bin/python bench/bench_compare.py [--robot xu2008] [--quick] [--json OUT]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402
import steps  # noqa: E402


def _py_time(fn, states, n, loops: int = 1) -> float:
    t0 = time.perf_counter()
    for _ in range(loops):
        for s in states:
            fn(s[:4], s[4:4 + n])
    return (time.perf_counter() - t0) * 1e9 / (loops * len(states))


def run(robot_name: str = "xu2008", gen_dir: Path | None = None, quick: bool = False,
        K: int = 64, rounds: int = 7, scenario: str = "paper-4.1") -> dict:
    import casadi as ca

    from symgen.model import build
    from symgen.reference.numpy_model import numpy_model
    from symgen.robot import load_robot

    if quick:
        K, rounds = 4, 2
    robot = load_robot(robot_name)
    n = robot.n
    model = build(robot)
    states = common.random_states(robot, K)
    if gen_dir is None:
        gen_dir = common.ROOT / "generated" / robot.name
        if not (gen_dir / "manifest.json").exists():
            gen_dir = common.BUILD / f"gen-{robot.name}"
            common.generate(robot_name, gen_dir)
    lib = common.ModelLib(gen_dir, robot.name, f"compare-{robot.name}")
    res: dict = {"robot": robot.name, "n": n, "K": K, "rounds": rounds, "quick": quick,
                 "planner": lib.with_planner, "notes": []}

    # ---------------------------------------------------------------- agreement
    jg_c = [lib.jg(s[:4], s[4:]) for s in states]
    err = {"numpy": 0.0, "casadi": 0.0}
    for s, ref in zip(states, jg_c):
        err["numpy"] = max(err["numpy"], float(np.abs(numpy_model(robot, s[:4], s[4:])["Jg"] - ref).max()))
        err["casadi"] = max(err["casadi"], float(np.abs(np.asarray(model.Jg(s[:4], s[4:])) - ref).max()))
    pin_exe = None
    why = common.pinocchio_missing()
    if why is None:
        try:
            pin_exe = common.pinocchio_bench_binary()
        except Exception as e:  # noqa: BLE001 - reported, not fatal
            why = f"Pinocchio C++ build failed: {e}"
    pin_in = common.write_pinocchio_input(robot, states, common.BUILD / f"pin-{robot.name}.txt")
    if pin_exe is not None:
        out = common.run_pinocchio(pin_exe, pin_in, 1, 1)
        pj = [np.asarray(v).reshape(6, n, order="F") for v in out["jg"]]
        err["pinocchio"] = max(float(np.abs(a - b).max()) for a, b in zip(pj, jg_c))
        p1 = [np.asarray(v).reshape(6, n, order="F") for v in out["jg_1pass"]]
        err["pinocchio_1pass"] = max(float(np.abs(a - b).max()) for a, b in zip(p1, jg_c))
    else:
        res["notes"].append(f"Pinocchio C++ skipped: {why}")
    res["jg_max_abs_diff_vs_c"] = err
    bad = {k: v for k, v in err.items() if not v < 1e-9}
    if bad:
        raise RuntimeError(f"J_g disagrees with the generated C: {bad}")

    # ---------------------------------------------------------------- engines
    fJg = model.Jg
    buf, ev = fJg.buffer()
    qb, tb, ob = np.zeros(4), np.zeros(n), np.zeros(6 * n)
    buf.set_arg(0, memoryview(qb))
    buf.set_arg(1, memoryview(tb))
    buf.set_res(0, memoryview(ob))

    def casadi_buffer_jg(q, th):
        qb[:] = q
        tb[:] = th
        ev()

    cstep = steps.CasadiStep(model)
    nstep = steps.numpy_step_fn(robot)
    # numpy and CasADi steps agree (same linear algebra, different terms)
    for s in states[: min(K, 8)]:
        a, b = nstep(s[:4], s[4:]), cstep(s[:4], s[4:])
        if not (np.abs(a[0] - b[0]).max() < 1e-9 and np.abs(a[1] - b[1]).max() < 1e-9):
            raise RuntimeError("numpy and CasADi steps disagree")

    py_planner = None
    try:
        from symgen.reference.planner_numpy import Planner
        from symgen.planning.scenario import load_scenario

        sc = load_scenario(scenario)
        if sc.robot.name == robot.name:
            P = Planner(sc)
            py_planner = P
    except Exception as e:  # noqa: BLE001 - the Python planner is optional here
        res["notes"].append(f"Python reference planner skipped: {type(e).__name__}: {e}")

    cfg = None
    if lib.with_planner:
        cfg, meta = common.scenario_config(robot, model, scenario)
        lib.planner_setup(cfg)
        res["scenario"] = meta
        c_steps = meta["steps"] if not quick else 50
        lean = bool(lib.lib.bench_lean_supported())
        if lean:
            res["lean_max_abs_diff_vs_runtime"] = d = lib.lib.bench_lean_check()
            if not 0.0 <= d < 1e-10:
                raise RuntimeError(f"lean step disagrees with symgen_planner_step: {d}")
            lib.lib.bench_planner_reset()
    else:
        res["notes"].append("C planner not built (runtime_c/include/symgen_planner.h or "
                            "runtime_c/src/symgen_planner.c missing): C step column empty")

    c_reps = 2000 if not quick else 10
    samples: dict[str, list[float]] = {}

    def add(key, v):
        samples.setdefault(key, []).append(v)

    for _ in range(rounds):
        for _ in range(3):
            add("jg/c", lib.time("jg", states, max(1, c_reps // K)))
            add("terms/c", lib.time("terms", states, max(1, c_reps // K)))
        add("jg/numpy", _py_time(lambda q, t: numpy_model(robot, q, t)["Jg"], states, n))
        add("jg/casadi_call", _py_time(lambda q, t: fJg(q, t), states, n))
        add("jg/casadi_buffer", _py_time(casadi_buffer_jg, states, n, loops=5))
        add("terms/casadi_buffer", _py_time(cstep.terms, states, n, loops=5))
        add("step/numpy", _py_time(nstep, states, n))
        add("step/casadi_buffer", _py_time(cstep, states, n, loops=2))
        if py_planner is not None:
            add("step/python_planner",
                _py_time(lambda q, t: py_planner.step(q, t, 100), states, n, loops=2))
        if pin_exe is not None:
            out = common.run_pinocchio(pin_exe, pin_in, max(1, c_reps // (4 * K)), 3)
            for v in out["jg_ns"]:
                add("jg/pinocchio", v)
            for v in out["jg_1pass_ns"]:
                add("jg/pinocchio_1pass", v)
            for v in out["step_ns"]:
                add("step/pinocchio", v)
        if cfg is not None:
            for _ in range(3):
                lib.lib.bench_planner_reset()
                add("step/c", lib.time_steps(c_steps))
                if lean:
                    add("step/c_lean", lib.lib.bench_lean_time(c_steps))

    res["median_ns"] = {k: common.median(v) for k, v in sorted(samples.items())}
    res["range_ns"] = {k: common.spread(v) for k, v in sorted(samples.items())}
    res["samples"] = {k: len(v) for k, v in sorted(samples.items())}
    m = res["median_ns"]
    ratios = {}
    if "jg/pinocchio" in m:
        ratios["pinocchio_jg / c_jg"] = m["jg/pinocchio"] / m["jg/c"]
        if "step/c" in m:
            ratios["pinocchio_jg / c_step"] = m["jg/pinocchio"] / m["step/c"]
            ratios["pinocchio_step / c_step"] = m["step/pinocchio"] / m["step/c"]
    ratios["numpy_jg / c_jg"] = m["jg/numpy"] / m["jg/c"]
    ratios["casadi_call_jg / c_jg"] = m["jg/casadi_call"] / m["jg/c"]
    ratios["casadi_buffer_jg / c_jg"] = m["jg/casadi_buffer"] / m["jg/c"]
    if "step/c" in m:
        ratios["numpy_step / c_step"] = m["step/numpy"] / m["step/c"]
        if "step/c_lean" in m:
            ratios["c_step / c_lean_step"] = m["step/c"] / m["step/c_lean"]
            if "jg/pinocchio" in m:
                ratios["pinocchio_jg / c_lean_step"] = m["jg/pinocchio"] / m["step/c_lean"]
        ratios["casadi_buffer_step / c_step"] = m["step/casadi_buffer"] / m["step/c"]
        if "step/python_planner" in m:
            ratios["python_planner_step / c_step"] = m["step/python_planner"] / m["step/c"]
    res["ratios"] = ratios
    res["manifest_n_instructions"] = {k: v["n_instructions"] for k, v in common.manifest(gen_dir)["functions"].items()}
    _ = ca  # casadi imported for its side effect of failing early when missing
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="xu2008")
    ap.add_argument("--scenario", default="paper-4.1")
    ap.add_argument("--quick", action="store_true", help="tiny configuration (smoke test)")
    ap.add_argument("--json", type=Path, help="write the results here")
    a = ap.parse_args(argv)
    res = run(a.robot, quick=a.quick, scenario=a.scenario)
    text = json.dumps(res, indent=2, sort_keys=True)
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
