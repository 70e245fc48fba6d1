"""Side by side, in one process run, for one scenario's robot (default `paper-4.1`, the
paper's xu2008): J_g, the step terms and one planner step, each timed in the real thing:

- generated C (the package's build of the runtime + generated model; timing loops in C,
  bench/src/bench_timing.c): `<robot>_eval_Jg`, `<robot>_eval_terms`, `symgen_planner_step`;
- the C planner through the package's Python binding (a whole run of the scenario);
- the Python reference planner (`symgen.planning.backends.run(..., "python")`, a whole run);
- the numpy reference model (symgen/reference/numpy_model.py, computes every model quantity);
- the CasADi Functions of symgen.model called from Python (plain call and buffer interface);
- Pinocchio C++ J_g (bench/pinocchio_cpp.py: two formulations, library and header-only builds),
  loaded into this same process as shared libraries (ctypes), timing loops in C++.

Every engine's J_g is checked against the C one at every state before anything is timed.
The engines run interleaved, `rounds` times, in this process pinned to one CPU; each reports
its median over all samples. The compiled ones (generated C, Pinocchio C++) are loaded as
common.COPIES fresh copies of their library file each (placement alone moves a library's time
by up to 25% on the bench machine, bench/common.py) and report the median over copies of each
copy's median; paired ratios take the same median within each round.

    .venv/bin/python bench/bench_compare.py [--scenario paper-4.1] [--quick] [--json OUT]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import clib  # noqa: E402
import common  # noqa: E402
import flags_study  # noqa: E402
import pinocchio_cpp  # noqa: E402


def _py_time(fn, states, n, loops: int = 1) -> float:
    t0 = time.perf_counter()
    for _ in range(loops):
        for s in states:
            fn(s[:4], s[4:4 + n])
    return (time.perf_counter() - t0) * 1e9 / (loops * len(states))


def _run_time(fn, steps: int) -> float:
    """ns per step of one whole planner run fn()."""
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1e9 / steps


class CasadiBuffer:
    """A CasADi Function through its buffer interface into preallocated arrays (the fastest way
    to call it from Python)."""

    def __init__(self, f, n: int):
        self.buf, self.eval = f.buffer()
        self.quat, self.theta = np.zeros(4), np.zeros(n)
        self.buf.set_arg(0, memoryview(self.quat))
        self.buf.set_arg(1, memoryview(self.theta))
        self.outs = [np.zeros(f.size1_out(i) * f.size2_out(i)) for i in range(f.n_out())]
        for i, o in enumerate(self.outs):
            self.buf.set_res(i, memoryview(o))

    def __call__(self, quat, theta):
        self.quat[:] = quat
        self.theta[:] = theta
        self.eval()


def _pinocchio(robot, states, res, copies: int) -> dict:
    """{build: [pinocchio_cpp.InProcess of each copy]} of the Pinocchio builds that compiled,
    loaded into this process beside the C library; the notes go to res."""
    why = pinocchio_cpp.missing()
    if why:
        res["notes"].append(f"Pinocchio C++ skipped: {why}")
        return {}
    out = {}
    for build in pinocchio_cpp.BUILDS:
        try:
            out[build] = [pinocchio_cpp.InProcess(build, robot, states, common.BUILD / f"pin-{robot.name}", copy=i)
                          for i in range(copies)]
        except RuntimeError as e:
            res["notes"].append(f"Pinocchio C++ {build} build failed: {str(e).splitlines()[0]}")
    return out


def run(scenario: str = "paper-4.1", quick: bool = False, K: int = 64, rounds: int = 7) -> dict:
    from symgen.planning.backends import run as run_planner
    from symgen.planning.scenario import load_scenario
    from symgen.reference.numpy_model import numpy_model

    if quick:
        K, rounds = 4, 2
    sc = load_scenario(scenario)
    robot, model, n = sc.robot, sc.model, sc.robot.n
    states = common.random_states(robot, K)
    lib = clib.build(common.model_dir(robot.name), f"compare-{robot.name}")
    # the strongest C build measured (bench/flags_study.py): the same sources under its flags,
    # beside the package's build (the strongest of each, side by side)
    strong_name = flags_study.strongest_host_variant()
    strong_flags = flags_study.HOST_VARIANTS[strong_name]
    strong = clib.build(common.model_dir(robot.name), f"compare-strong-{robot.name}",
                        cc=flags_study.wrapper(strong_name, strong_flags))
    copies = 2 if quick else common.COPIES
    res: dict = {"robot": robot.name, "n": n, "K": K, "rounds": rounds, "quick": quick, "notes": [],
                 "c_strongest": {"variant": strong_name, "flags": flags_study.variant_label(strong_name, package=False)},
                 "scenario": {"scenario": sc.name, "mode": sc.mode, "damping": sc.damping,
                              "integrator": sc.integrator, "steps": sc.steps}}

    # ---------------------------------------------------------------- agreement
    jg_c = [lib.jg(s[:4], s[4:]) for s in states]
    err = {"numpy": 0.0, "casadi": 0.0,
           "c_strongest": max(float(np.abs(strong.jg(s[:4], s[4:]) - ref).max()) for s, ref in zip(states, jg_c))}
    for s, ref in zip(states, jg_c):
        err["numpy"] = max(err["numpy"], float(np.abs(numpy_model(robot, s[:4], s[4:])["Jg"] - ref).max()))
        err["casadi"] = max(err["casadi"], float(np.abs(np.asarray(model.Jg(s[:4], s[4:])) - ref).max()))
    pins = _pinocchio(robot, states, res, copies)
    for build, pin_copies in pins.items():
        for form, one_pass in (("jg", False), ("jg_1pass", True)):
            err[f"pinocchio_{build}{form[2:]}"] = max(float(np.abs(pin.jg(k, one_pass) - ref).max())
                                                      for pin in pin_copies for k, ref in enumerate(jg_c))
    res["jg_max_abs_diff_vs_c"] = err
    bad = {k: v for k, v in err.items() if not v < 1e-9}
    if bad:
        raise RuntimeError(f"J_g disagrees with the generated C: {bad}")

    # ---------------------------------------------------------------- engines
    jg_buffer = CasadiBuffer(model.Jg, n)
    terms_buffer = CasadiBuffer(model.step, n)
    planner = lib.planner(sc)
    c_copies = clib.copies(lib, copies)
    c_planners = [planner] + [c.planner(sc) for c in c_copies[1:]]
    s_copies = clib.copies(strong, copies)
    s_planners = [c.planner(sc) for c in s_copies]
    # the C engines timed as copies: the package's build and the strongest build
    c_engines = {"c": (c_copies, c_planners), "c_strongest": (s_copies, s_planners)}
    c_steps = 50 if quick else 250   # steps per sample: 8 samples per round cover the path
    backend_dir = common.BUILD / "cbind"   # the binding's library cache
    log = run_planner(sc, "c", build_dir=backend_dir)   # builds (or finds) the backend's library outside the timing
    # the timed loop steps the same planner as the backend: its state after c_steps steps
    lib.time_steps(planner, c_steps)
    theta, quat, k = lib.state(planner)
    res["step_c_vs_backend_max_abs_diff"] = d = float(max(np.abs(theta - log["theta"][k]).max(),
                                                          np.abs(quat - log["quat"][k]).max()))
    if k != c_steps or not d <= 1e-12:
        raise RuntimeError(f"the timed C loop and the C backend disagree after {k} steps: {d}")
    # the strongest build's step (FMA contraction: not the same bits) along the same path
    s_copies[0].time_steps(s_planners[0], c_steps)
    theta_s, quat_s, k_s = s_copies[0].state(s_planners[0])
    res["step_c_strongest_vs_backend_max_abs_diff"] = d = float(max(np.abs(theta_s - log["theta"][k_s]).max(),
                                                                   np.abs(quat_s - log["quat"][k_s]).max()))
    if k_s != c_steps or not d <= 1e-9:
        raise RuntimeError(f"the strongest C build and the C backend disagree after {k_s} steps: {d}")

    c_reps = 2000 if not quick else 10
    samples: dict[str, list[float]] = {}
    # the engines with copies (common.COPIES placements): their samples per copy as well
    per_copy: dict[str, list[list[float]]] = {}
    restarts = 0
    res["copies"] = copies
    from symgen.cbind import build as cbind_build
    res["package_host_isa_flags"] = cbind_build.host_isa_flags(cbind_build.find_compiler())

    # per round: Pinocchio J_g / C step, Pinocchio J_g / C J_g, Pinocchio J_g / strongest C step
    paired: list[tuple[float, float, float]] = []

    def add(key, v, copy=None):
        samples.setdefault(key, []).append(v)
        if copy is not None:
            per_copy.setdefault(key, [[] for _ in range(copies)])[copy].append(v)

    def this_round(key, count):
        """the median over copies of each copy's last `count` samples"""
        return common.median_over_copies([xs[-count:] for xs in per_copy[key]])

    with common.pinned_cpu() as cpu:
        res["pinned_cpu"] = cpu
        for _ in range(rounds):
            step_samples = max(1, sc.steps // c_steps) if not quick else 3
            for eng, (libs, planners) in c_engines.items():
                for i, c in enumerate(libs):
                    for _ in range(3):
                        add(f"jg/{eng}", c.time("jg", states, max(1, c_reps // K)), i)
                        add(f"terms/{eng}", c.time("terms", states, max(1, c_reps // K)), i)
                for i, c in enumerate(libs):
                    for _ in range(step_samples):
                        ns, r = c.time_steps(planners[i], c_steps)
                        add(f"step/{eng}", ns, i)
                        restarts += r if eng == "c" else 0
            add("jg/numpy", _py_time(lambda q, t: numpy_model(robot, q, t)["Jg"], states, n))
            add("jg/casadi_call", _py_time(lambda q, t: model.Jg(q, t), states, n))
            add("jg/casadi_buffer", _py_time(jg_buffer, states, n, loops=5))
            add("terms/casadi_buffer", _py_time(terms_buffer, states, n, loops=5))
            add("step/c_binding", _run_time(lambda: run_planner(sc, "c", build_dir=backend_dir), sc.steps))
            add("step/python", _run_time(lambda: run_planner(sc, "python"), sc.steps))
            for build, pin_copies in pins.items():
                for i, pin in enumerate(pin_copies):
                    for _ in range(3):
                        add(f"jg/pinocchio_{build}", pin.time(max(1, c_reps // (4 * K)), one_pass=False), i)
                        add(f"jg/pinocchio_{build}_1pass", pin.time(max(1, c_reps // (4 * K)), one_pass=True), i)
            # paired, within the round: one C step against the strongest Pinocchio J_g
            strongest = f"jg/pinocchio_{pinocchio_cpp.STRONGEST}_1pass"
            if strongest in samples:
                pin = this_round(strongest, 3)
                paired.append((pin / this_round("step/c", step_samples), pin / this_round("jg/c", 3),
                               pin / this_round("step/c_strongest", step_samples)))

    for pin_copies in pins.values():
        for pin in pin_copies:
            pin.close()
    res["step_restarts"] = restarts
    if paired:
        res["paired_strongest"] = {"pin_over_step": [a for a, _, _ in paired],
                                   "pin_over_jg": [b for _, b, _ in paired],
                                   "pin_over_strongest_step": [c for _, _, c in paired],
                                   "pin_over_step_median": common.median([a for a, _, _ in paired]),
                                   "pin_over_jg_median": common.median([b for _, b, _ in paired]),
                                   "pin_over_strongest_step_median": common.median([c for _, _, c in paired])}
    # engines with copies: the median over copies of each copy's median
    res["median_ns"] = {k: common.median_over_copies(per_copy[k]) if k in per_copy else common.median(v)
                        for k, v in sorted(samples.items())}
    res["per_copy_median_ns"] = {k: [common.median(xs) for xs in v] for k, v in sorted(per_copy.items())}
    res["range_ns"] = {k: common.spread(v) for k, v in sorted(samples.items())}
    res["samples"] = {k: len(v) for k, v in sorted(samples.items())}
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper-4.1")
    ap.add_argument("--quick", action="store_true", help="tiny configuration (smoke test)")
    ap.add_argument("--json", type=Path, help="write the results here")
    a = ap.parse_args(argv)
    res = run(a.scenario, quick=a.quick)
    text = json.dumps(res, indent=2, sort_keys=True)
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
