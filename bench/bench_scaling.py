"""Scaling with the number of joints: random valid robots (symgen.random_robot.random_robot_file)
with n = 3, 6, 9, 12, 14, 16. Per robot: generation time (`python -m symgen.cli generate`, double and
float, as `make generate` runs it), generated C size, compile time (-O2), ns per J_g, per
step terms and per planner step (C, the package's build; the planner along a mode-1 scenario
loaded by symgen.planning.scenario), Pinocchio C++ ns per J_g (one pass, both builds of
bench/pinocchio_cpp.py), callgrind instructions per planner step and per J_g, the L1
instruction-cache misses per step (callgrind --cache-sim=yes) and the x86 code size of the
expression function (nm; the L1 instruction cache is 32 KiB here): where a cliff in time
per instruction comes from. Writes bench/scaling.png.

    .venv/bin/python bench/bench_scaling.py [--n 3 6 9 12 14 16] [--quick] [--no-plot]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import callgrind  # noqa: E402
import clib  # noqa: E402
import common  # noqa: E402
import pinocchio_cpp  # noqa: E402

SEED = 1
ROUNDS = 40   # timing rounds, every robot once per round
PNG = common.BENCH / "scaling.png"


def planner_scenario(robot_toml: Path, n: int, seed: int = SEED):
    """A mode-1 scenario for a random robot, loaded by symgen.planning.scenario: start at
    random joints within +-30 deg, move the end effector by 2 cm per axis and keep its
    orientation, t_f 10 s, dt 0.01 s, DLS 0.01, Euler."""
    from symgen.planning.scenario import load_scenario
    from symgen.reference.numpy_model import numpy_model
    from symgen.robot import load_robot
    from symgen.rotations import matrix_to_euler_zyx

    theta = np.random.default_rng(seed + 100).uniform(-30.0, 30.0, n)
    R_e0 = numpy_model(load_robot(robot_toml), np.array([1.0, 0, 0, 0]), np.radians(theta))["R_e"]
    keep = ", ".join(repr(float(x)) for x in np.degrees(matrix_to_euler_zyx(R_e0)))
    path = robot_toml.with_name(f"scaling-{robot_toml.stem}.toml")
    path.write_text(
        f'name = "scaling-{robot_toml.stem}"\nrobot = "{robot_toml.name}"\nmode = 1\n'
        f"[initial]\ntheta_deg = [{', '.join(repr(float(x)) for x in theta)}]\nbase_euler_zyx_deg = [0.0, 0.0, 0.0]\n"
        f"[target]\nposition_displacement = [0.02, -0.02, 0.02]\norientation_euler_zyx_deg = [{keep}]\n"
        "[timing]\nt_f = 10.0\nt_s = 2.0\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.01\nepsilon = 1e-3\nintegrator = "euler"\n')
    return load_scenario(path)


def prepare(n: int, quick: bool) -> tuple[dict, dict]:
    """Generate (timed), build and initialise one random robot of n joints: (row, context)."""
    from symgen.random_robot import random_robot_file, robot_to_toml

    robot = random_robot_file(n, SEED)
    toml = common.BUILD / "robots" / f"{robot.name}.toml"
    toml.parent.mkdir(parents=True, exist_ok=True)
    toml.write_text(robot_to_toml(robot))
    gen = common.BUILD / f"gen-{robot.name}"
    gen_f = common.BUILD / f"gen-{robot.name}_float"
    row: dict = {"n": n, "robot": robot.name}
    row["generate_double_s"] = common.generate(toml, gen, "double")
    row["generate_float_s"] = common.generate(toml, gen_f, "float")
    row["generate_total_s"] = row["generate_double_s"] + row["generate_float_s"]
    expr = gen / f"{robot.name}_expr.c"
    row["expr_c_bytes"] = expr.stat().st_size
    row["expr_c_lines"] = expr.read_text().count("\n")
    row["step_n_instructions"] = common.manifest(gen)["functions"]["step"]["n_instructions"]
    row["compile_expr_s"] = common.compile_seconds(expr, [gen, common.ROOT / "runtime_c" / "include"])
    if "Jg" not in common.manifest(gen)["functions"]:   # the default export is the step terms and fk
        gen = common.BUILD / f"gen-{robot.name}-Jg"
        common.generate(toml, gen, "double", functions="Jg")
    lib = clib.build(gen, f"scaling-{robot.name}")
    states = common.random_states(robot, 8 if quick else 64)
    sc = planner_scenario(toml, n)
    # short samples (well under a millisecond: 256 evaluations, 100 steps), many rounds: on a
    # loaded machine a sample of several ms is mostly preempted at least once (time slices of
    # other processes showed up as 2x and 3.5x steps in the samples), a short one often not,
    # so the minimum over many short samples is the unpreempted cost
    # the library as fresh copies of its file (placement, bench/common.py): medians over copies
    copies = clib.copies(lib, 2 if quick else common.COPIES)
    ctx = {"lib": lib, "copies": copies, "states": states, "reps": 2 if quick else max(1, 256 // states.shape[0]),
           "sc": sc, "planners": [c.planner(sc) for c in copies], "steps": 50 if quick else 100, "robot": robot,
           "toml": toml, "samples": {key: [[] for _ in copies] for key in ("jg_c", "terms_c", "step_c")},
           "restarts": 0}
    return row, ctx


def time_round(ctx: dict) -> None:
    """One sample of each C timing of each copy of one robot's library (run() interleaves the
    robots)."""
    st, reps, smp = ctx["states"], ctx["reps"], ctx["samples"]
    for i, lib in enumerate(ctx["copies"]):
        smp["jg_c"][i].append(lib.time("jg", st, reps))
        smp["terms_c"][i].append(lib.time("terms", st, reps))
        ns, r = lib.time_steps(ctx["planners"][i], ctx["steps"])
        smp["step_c"][i].append(ns)
        ctx["restarts"] += r


def finish(row: dict, ctx: dict, quick: bool, pins: dict) -> dict:
    """The timings' statistics, then the counts (callgrind, cache simulation) and Pinocchio."""
    lib, states, reps, sc, robot, n = ctx["lib"], ctx["states"], ctx["reps"], ctx["sc"], ctx["robot"], row["n"]
    for key, per_copy in ctx["samples"].items():
        row[f"{key}_ns"], row[f"{key}_min_ns"] = common.over_copies(per_copy)
    row["step_restarts"] = ctx["restarts"]
    row["expr_text_bytes"] = symbol_size(lib.path, f"{robot.name}_step")
    if callgrind.available() is None:
        cg = callgrind.count_step(lib, sc, 20 if quick else 200)
        row["step_instructions"] = cg["per_step"]
        row["step_expr_instructions"] = cg["inclusive_per_step"].get(f"{robot.name}_step")
        row["jg_c_instructions"] = callgrind.count_jg(lib, states[:4], 1)["per_call"]
        cache = callgrind.cache_step(lib, sc, 20 if quick else 200)
        row["step_I1_misses"] = cache["I1mr"]
        row["step_D1_misses"] = cache["D1mr"]
        row["I1_config"] = cache["I1_config"]
    if pins:
        inputs = pinocchio_cpp.write_inputs(robot, states, common.BUILD / f"pin-{robot.name}")
        c_jg = [lib.jg(s[:4], s[4:]) for s in states]
        for build, exe in pins.items():
            # in this process, beside the C library (pinocchio_cpp.InProcess)
            pin = pinocchio_cpp.InProcess(build, robot, states, common.BUILD / f"pin-{robot.name}")
            diff = max(float(np.abs(pin.jg(k) - b).max()) for k, b in enumerate(c_jg))
            if not diff < 1e-9:
                raise RuntimeError(f"n={n}: Pinocchio ({build}) and C J_g disagree ({diff})")
            ts = [pin.time(reps) for _ in range(3 if quick else ROUNDS)]
            pin.close()
            row[f"jg_pin_{build}_ns"], row[f"jg_pin_{build}_min_ns"] = common.median(ts), min(ts)
            if callgrind.available() is None and pinocchio_cpp.BUILDS[build]["valgrind"]:
                try:
                    row[f"jg_pin_{build}_instructions"] = callgrind.count_pinocchio_jg(exe, inputs, 1, True)["per_call"]
                except subprocess.CalledProcessError:
                    pass   # valgrind cannot run this build's code (pinocchio_cpp.NO_VALGRIND)
    return row


def symbol_size(lib_path: Path, name: str) -> int | None:
    """Bytes of machine code of function `name` in the library (nm --size), or None. The
    CasADi body is a static function (<robot>_expr_f0) the exported one calls or inlines:
    the larger of the two is reported."""
    out = subprocess.run(["nm", "--size-sort", "-S", str(lib_path)], capture_output=True, text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tT":
            sizes[parts[3]] = int(parts[1], 16)
    if name not in sizes:
        return None
    body = max((v for k, v in sizes.items() if k.startswith(name.rsplit("_", 1)[0] + "_expr_f")), default=0)
    return max(sizes[name], body)


def plot(rows: list[dict], path: Path = PNG) -> Path | None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    ns = [r["n"] for r in rows]
    fig, ax = plt.subplots(1, 3, figsize=(13, 5.2))
    for key, label, style in [("step_c", "C planner step", "o-"), ("terms_c", "C step terms (expr code)", "s--"),
                              ("jg_c", "C J_g", "^-"),
                              ("jg_pin_library", "Pinocchio J_g, 1 pass, library -O2", "v-"),
                              ("jg_pin_header_only", "Pinocchio J_g, 1 pass, header-only -O3 native", "D-")]:
        med = [r.get(f"{key}_ns") for r in rows]
        mins = [r.get(f"{key}_min_ns") for r in rows]
        if all(y is not None for y in med):
            line, = ax[0].plot(ns, [y / 1e3 for y in med], style, label=label + " (median)")
            if all(y is not None for y in mins):
                ax[0].plot(ns, [y / 1e3 for y in mins], ".", color=line.get_color(), alpha=0.6)
    ax[0].axhline(0.35, color="gray", lw=0.8, ls=":", label="0.35 us goal (issue 13, one step)")
    ax[0].set(xlabel="joints n", ylabel="us per call", title="Wall time (dots: minimum of the samples)")
    # below the axes: inside, the legend covered the lines it names
    ax[0].legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    for key, label, style in [("step_instructions", "C planner step", "o-"),
                              ("step_expr_instructions", "  of which expression code", "s--"),
                              ("jg_c_instructions", "C J_g", "^-"),
                              ("jg_pin_library_instructions", "Pinocchio J_g, library", "v-"),
                              ("jg_pin_header_only_instructions", "Pinocchio J_g, header-only", "D-")]:
        ys = [r.get(key) for r in rows]
        if all(y is not None for y in ys):
            ax[1].plot(ns, [y / 1e3 for y in ys], style, label=label)
    ax[1].set(xlabel="joints n", ylabel="thousand instructions per call", title="Instructions (callgrind)")
    ax[1].legend(fontsize=8, loc="upper left")
    miss = [r.get("step_I1_misses") for r in rows]
    if all(y is not None for y in miss):
        ax1b = ax[1].twinx()
        ax1b.plot(ns, miss, "r:", marker="x", label="L1i misses / step (right)")
        ax1b.set_ylabel("L1i misses per step")
        ax1b.legend(fontsize=8, loc="lower right")
    ax[2].plot(ns, [r["generate_total_s"] for r in rows], "o-", label="generate (double + float)")
    ax[2].plot(ns, [r["compile_expr_s"] for r in rows], "s-", label="compile expr.c -O2")
    ax2 = ax[2].twinx()
    ax2.plot(ns, [r["expr_c_bytes"] / 1e6 for r in rows], "k:", label="expr.c size (MB)")
    ax2.set_ylabel("expr.c MB")
    ax[2].set(xlabel="joints n", ylabel="s", title="Generation, compile, size")
    h1, l1 = ax[2].get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax[2].legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    for a in ax:
        a.set_xticks(ns)
        a.grid(alpha=0.3)
    fig.suptitle("symgen scaling, random robots (seed 1)")
    fig.tight_layout()
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)
    return path


def run(ns=(3, 6, 9, 12, 14, 16), quick: bool = False, make_plot: bool = True) -> dict:
    note = pinocchio_cpp.missing()
    pins = {} if note else {b: pinocchio_cpp.binary(b) for b in pinocchio_cpp.BUILDS}
    prepared = [prepare(n, quick) for n in ns]
    # the C timings of all robots interleaved, round by round, in this one process: a slow
    # moment of the shared machine then hits every n alike, not one n's whole sample; on one
    # pinned CPU
    with common.pinned_cpu() as cpu:
        for _ in range(3 if quick else ROUNDS):
            for _row, ctx in prepared:
                time_round(ctx)
    rows = [finish(row, ctx, quick, pins) for row, ctx in prepared]
    res = {"rows": rows, "seed": SEED, "pinned_cpu": cpu, "copies": len(prepared[0][1]["copies"]) if prepared else 0,
           "notes": [note] if note else []}
    if make_plot and not quick:
        p = plot(rows)
        res["plot"] = str(p.relative_to(common.ROOT)) if p else None
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[3, 6, 9, 12, 14, 16])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.n, a.quick, not a.no_plot), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
