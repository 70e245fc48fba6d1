"""Trees and several end effectors (issue 11 point 8): the C planner step and J_g against the
number of joints n and the number of end effectors k, side by side with Pinocchio C++ on the
same robots, in one process (loops in C / C++, interleaved rounds).

Robots (each one model, generated here from the Python API as `symgen generate` does):
- `ur5`: the UR5 URDF of example-robot-data mounted on a spacecraft base
  (tests/model/urdf_fixtures.py), end effector wrist_3_link: n = 6, k = 1;
- `dualarm/left`: the shipped dual-arm servicer (symgen/robots/dualarm.toml) with only
  left_tool as end effector: n = 14, k = 1 (the same tree as the next row);
- `dualarm`: both tools, n = 14, k = 2.

Per robot: ns per planner step along a mode scenario (mode 1 on the k = 1 robots: the end
effector 2 cm per axis, orientation kept, t_f 10 s; on `dualarm` the shipped
dualarm-dual-pose, mode 8, 12 task rows, and dualarm-dual-pose-held, mode 9, 15 rows), ns
per J_g (6k x n) and, beside them, Pinocchio C++ ns per J_g (bench/pinocchio_cpp.py, both
builds: computeCentroidalMap + the frame Jacobian of end effector "ee", one pass;
symgen.reference.pinocchio_model builds the Pinocchio model from the same Robot). Pinocchio's
program computes one end effector's J_g: for k = 2 the Pinocchio column is the J_g of the
first end effector only (each further end effector costs it one more frame Jacobian from the
same joint Jacobians), so the k = 2 ratio is against a lower bound of Pinocchio's cost.
On the k = 1 robots the two J_g agree to 1e-9 at every state (checked here).

    .venv/bin/python bench/bench_trees.py [--quick] [--json OUT.json]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import clib  # noqa: E402
import common  # noqa: E402
import pinocchio_cpp  # noqa: E402

ROUNDS = 30
UR5 = "ur_description/urdf/ur5_robot.urdf"


def _robots() -> list[dict]:
    """(label, robot source, end effectors, scenarios) of every row that can run here."""
    rows = []
    sys.path.insert(0, str(common.ROOT / "tests" / "model"))
    try:
        from urdf_fixtures import spacecraft_urdf, urdf_path
    except ImportError:     # lxml missing
        urdf_path = None
    (common.BUILD / "trees").mkdir(parents=True, exist_ok=True)
    src = urdf_path(UR5) if urdf_path else None
    if src is not None:
        path = spacecraft_urdf(src, common.BUILD / "trees" / "ur5_on_spacecraft.urdf")
        rows.append({"label": "ur5", "robot": str(path), "ees": ["wrist_3_link"], "scenarios": ["mode1"]})
    rows.append({"label": "dualarm/left", "robot": "dualarm", "ees": ["left_tool"], "scenarios": ["mode1"]})
    rows.append({"label": "dualarm", "robot": "dualarm", "ees": None,
                 "scenarios": ["dualarm-dual-pose", "dualarm-dual-pose-held"]})
    return rows


def mode1_scenario(robot_src: str, ees: list[str], robot, tag: str):
    """Mode 1 from the zero pose... of joints at +-20 deg (seeded): the end effector moves 2 cm
    per axis, keeps its orientation; t_f 10 s, dt 0.01 s, DLS 0.01, Euler."""
    from symgen.planning.scenario import load_scenario
    from symgen.reference.numpy_model import numpy_model
    from symgen.rotations import matrix_to_euler_zyx

    theta = np.clip(np.random.default_rng(5).uniform(-20.0, 20.0, robot.n),
                    np.degrees(robot.lower_limits) + 1.0, np.degrees(robot.upper_limits) - 1.0)
    R_e0 = np.asarray(numpy_model(robot, np.array([1.0, 0, 0, 0]), np.radians(theta))["R_e"]).reshape(3, -1)[:, :3]
    keep = ", ".join(repr(float(x)) for x in np.degrees(matrix_to_euler_zyx(R_e0)))
    path = common.BUILD / "trees" / f"scenario-{tag}.toml"
    path.write_text(
        f'name = "trees-{tag}"\nrobot = "{robot_src}"\nend_effectors = {json.dumps(ees)}\nmode = 1\n'
        f"[initial]\ntheta_deg = [{', '.join(repr(float(x)) for x in theta)}]\nbase_euler_zyx_deg = [0.0, 0.0, 0.0]\n"
        f"[target]\nposition_displacement = [0.02, -0.02, 0.02]\norientation_euler_zyx_deg = [{keep}]\n"
        "[timing]\nt_f = 10.0\nt_s = 2.0\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.01\nepsilon = 1e-3\nintegrator = "euler"\n')
    return load_scenario(path)


def planner(lib, sc) -> "clib.Planner":
    """symgen_planner_init through the binding, as clib.BenchLib.planner, without the bytes
    for a separate process (callgrind here is not needed, and clib's packing of R_target is
    for one end effector)."""
    import ctypes

    from symgen.cbind.planner import CPlanner
    from symgen.planning.backends import c_config

    P = CPlanner(lib.c, f"{lib.prefix}_model", c_config(sc), sc.theta0, sc.quat0)
    work = lib.c.opaque("sizeof_planner")
    ctypes.memmove(work.address, P.planner.address, lib.c.info["sizeof_planner"])
    return clib.Planner(P.planner, work, b"", sc.steps, P)


def prepare(spec: dict, quick: bool) -> dict:
    from symgen.codegen import output
    from symgen.codegen.generator import generate
    from symgen.planning.scenario import load_scenario
    from symgen.robot import load_robot

    robot = load_robot(spec["robot"], spec["ees"])
    tag = spec["label"].replace("/", "-")
    gen = common.BUILD / "trees" / f"gen-{tag}"
    output.write_folder(generate(robot, "double", ("Jg",)), gen)
    lib = clib.build(gen, f"trees-{tag}")
    states = common.random_states(robot, 8 if quick else 64)
    # the library as fresh copies of its file (placement, bench/common.py): medians over copies
    copies = clib.copies(lib, 2 if quick else common.COPIES)
    planners = {}
    for name in spec["scenarios"]:
        sc = mode1_scenario(spec["robot"], robot.end_effectors, robot, tag) if name == "mode1" else load_scenario(name)
        planners[name] = (sc, [planner(c, sc) for c in copies])
    return {"spec": spec, "robot": robot, "tag": tag, "lib": lib, "copies": copies, "states": states,
            "planners": planners, "reps": 2 if quick else max(1, 256 // states.shape[0]),
            "steps": 30 if quick else 100,
            "samples": {key: [[] for _ in copies] for key in ["jg_c", *(f"step_{k}" for k in planners)]}}


def time_round(ctx: dict) -> None:
    smp = ctx["samples"]
    for i, lib in enumerate(ctx["copies"]):
        smp["jg_c"][i].append(lib.time("jg", ctx["states"], ctx["reps"]))
        for name, (_, ps) in ctx["planners"].items():
            smp[f"step_{name}"][i].append(lib.time_steps(ps[i], ctx["steps"])[0])


def pinocchio(ctx: dict, quick: bool) -> dict:
    """Pinocchio C++ ns per J_g of the first end effector, both builds, on the robot with that
    end effector only (the same tree); checked against the C J_g's first row block."""
    from symgen.robot import load_robot

    if pinocchio_cpp.missing():
        return {"pinocchio": pinocchio_cpp.missing()}
    robot = ctx["robot"]
    one = robot if robot.k == 1 else load_robot(ctx["spec"]["robot"], robot.end_effectors[:1])
    states, lib, out = ctx["states"], ctx["lib"], {}
    c_jg = []
    for s in states:
        q, t = np.ascontiguousarray(s[:4]), np.ascontiguousarray(s[4:])
        J = np.zeros(6 * robot.k * robot.n)
        if lib.eval_Jg(lib._p(q), lib._p(t), lib._p(J)) != 0:
            raise RuntimeError("eval_Jg failed")
        c_jg.append(J.reshape(6 * robot.k, robot.n, order="F")[:6])
    for build in pinocchio_cpp.BUILDS:
        pin = pinocchio_cpp.InProcess(build, one, states, common.BUILD / "trees" / f"pin-{ctx['tag']}")
        diff = max(float(np.abs(pin.jg(k) - b).max()) for k, b in enumerate(c_jg))
        if not diff < 1e-9:
            raise RuntimeError(f"{ctx['spec']['label']}: Pinocchio ({build}) and C J_g disagree ({diff})")
        ts = [pin.time(ctx["reps"]) for _ in range(3 if quick else ROUNDS)]
        pin.close()
        out[f"jg_pin_{build}_ns"], out[f"jg_pin_{build}_min_ns"] = common.median(ts), min(ts)
        out["jg_pin_max_diff"] = max(out.get("jg_pin_max_diff", 0.0), diff)
    return out


def run(quick: bool = False) -> dict:
    ctxs = [prepare(s, quick) for s in _robots()]
    with common.pinned_cpu():
        for _ in range(3 if quick else ROUNDS):
            for c in ctxs:
                time_round(c)
    rows = []
    for c in ctxs:
        r = {"robot": c["spec"]["label"], "n": c["robot"].n, "k": c["robot"].k,
             "end_effectors": c["robot"].end_effectors}
        for key, per_copy in c["samples"].items():
            r[f"{key}_ns"], r[f"{key}_min_ns"] = common.over_copies(per_copy)
        r["modes"] = {name: sc.mode for name, (sc, _) in c["planners"].items()}
        r.update(pinocchio(c, quick))
        rows.append(r)
    # `symgen generate` of the 14-joint dual arm as `make generate` runs it (the process, imports
    # included; issue 11: <= 30 s), double and float, fresh output folders
    gen = {p: common.generate("dualarm", common.BUILD / "trees" / f"gen-cli-dualarm-{p}", p) for p in ("double", "float")}
    return {"machine": common.machine_info(), "rounds": 3 if quick else ROUNDS, "rows": rows, "generate_dualarm_s": gen}


def markdown(res: dict) -> str:
    """The BENCHMARKS.md section's table."""
    lines = ["| robot | n | k | scenario (mode, task rows) | C step, ns | C J_g (6k x n), ns | "
             "Pinocchio J_g, ns (header-only / library) | C J_g / Pinocchio header-only |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    rows_of = {1: 6, 8: 12, 9: 15}
    for r in res["rows"]:
        pin_h, pin_l = r.get("jg_pin_header_only_ns"), r.get("jg_pin_library_ns")
        pin = f"{common.fmt_ns(pin_h)} / {common.fmt_ns(pin_l)}" if pin_h else r.get("pinocchio", "n/a")
        if pin_h and r["k"] > 1:
            pin += " (first end effector only)"
        ratio = f"{r['jg_c_ns'] / pin_h:.2f}" if pin_h else "n/a"
        for name, mode in r["modes"].items():
            lines.append(f"| {r['robot']} | {r['n']} | {r['k']} | {name} ({mode}, {rows_of.get(mode, '?')}) | "
                         f"{common.fmt_ns(r[f'step_{name}_ns'])} | {common.fmt_ns(r['jg_c_ns'])} | {pin} | {ratio} |")
    return "\n".join(lines)


def section(res: dict) -> list[str]:
    """BENCHMARKS.md's section (bench/run_all.py renders it after the compiler flags)."""
    if "rows" not in res:
        return ["## Trees and several end effectors (issue 11)", "", f"not run: {res.get('skipped', '?')}", ""]
    return ["## Trees and several end effectors (issue 11)", "",
            "`.venv/bin/python bench/bench_trees.py` (bench/bench_trees.py; medians of "
            f"{res['rounds']} interleaved rounds, loops in C / C++, one process pinned to one CPU; the C "
            "figures are medians over 4 fresh copies of the library file, as in section 1). The C planner step along "
            "each scenario and the generated J_g (6k x n) against n and k, beside Pinocchio C++'s J_g "
            "(computeCentroidalMap + getFrameJacobian, one pass) on the same robot. Pinocchio's program "
            "computes one end effector's J_g: for k = 2 its column is the first end effector's only "
            "(a lower bound of its cost for two). `ur5`: example-robot-data's UR5 URDF on a spacecraft "
            "base; `dualarm/left`: symgen/robots/dualarm.toml with one end effector (the same tree as "
            "`dualarm`).", "", markdown(res), "",
            "`symgen generate dualarm` (n = 14, k = 2; the whole process, as `make generate` runs it): "
            + ", ".join(f"{p} {t:.2f} s" for p, t in res.get("generate_dualarm_s", {}).items())
            + " (issue 11: <= 30 s).", ""]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tiny configuration (smoke test)")
    ap.add_argument("--json", type=Path, default=None, help="also write the raw results here")
    args = ap.parse_args(argv)
    res = run(args.quick)
    if args.json:
        args.json.write_text(json.dumps(res, indent=1))
    print(markdown(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
