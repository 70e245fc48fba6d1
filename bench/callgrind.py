"""Instruction counts (valgrind --tool=callgrind --toggle-collect=FUNC): exact and repeatable on
a noisy machine, unlike wall time.

- C planner step: `symgen_planner_step` over a scenario's steps, with a per-function
  (inclusive) breakdown of where one step's instructions go;
- C J_g: `<robot>_eval_Jg` (the dense wrapper around the CasADi code);
- Pinocchio C++ J_g: `bench_pin_jg` and `bench_pin_jg_1pass` (bench/src/pinocchio_bench.cpp),
  in each build of bench/pinocchio_cpp.py.

The C counts run bench/src/callgrind_main.c, linked with the bench library (bench/clib.py).

    .venv/bin/python bench/callgrind.py [--scenario paper-4.1] [--quick]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import clib  # noqa: E402
import common  # noqa: E402
import pinocchio_cpp  # noqa: E402

RUNTIME_INCLUDE = common.ROOT / "runtime_c" / "include"


def available() -> str | None:
    """Why callgrind cannot run here, or None."""
    if shutil.which("valgrind") is None:
        return "valgrind not installed (Debian: apt-get install valgrind)"
    return None


def _collected(stderr: str) -> int:
    m = re.findall(r"Collected\s*:\s*([0-9]+)", stderr)
    if not m:
        raise RuntimeError("callgrind printed no 'Collected' line:\n" + stderr[-2000:])
    return int(m[-1])


def _inclusive(outfile: Path) -> dict[str, int]:
    """Inclusive instruction counts per function from callgrind_annotate."""
    if shutil.which("callgrind_annotate") is None:
        return {}
    txt = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(outfile)],
                         capture_output=True, text=True, check=False).stdout
    out = {}
    for line in txt.splitlines():
        m = re.match(r"\s*([0-9,]+)\s+\([^)]*\)\s+(\S+?):(\S+)", line)
        if m:
            out.setdefault(m.group(3), int(m.group(1).replace(",", "")))
    return out


def run_callgrind(cmd: list[str], toggle: str, outfile: Path, extra=()) -> tuple[int, str]:
    full = ["valgrind", "--tool=callgrind", f"--toggle-collect={toggle}",
            f"--callgrind-out-file={outfile}", *extra, *cmd]
    # LD_BIND_NOW: resolve the shared library's symbols at load time, not in the counted calls
    p = subprocess.run(full, capture_output=True, text=True, check=True, env={**os.environ, "LD_BIND_NOW": "1"})
    return _collected(p.stderr), p.stdout


def driver(lib: clib.BenchLib) -> Path:
    """bench/src/callgrind_main.c linked with the bench library `lib` as callgrind counts it
    (lib.build_counted(): the build without the package's host ISA flags, which valgrind 3.19
    cannot decode in full; a cache lookup after its first build)."""
    exe = lib.workdir / "callgrind_main"
    counted = Path(lib.build_counted())
    subprocess.run([common.CC, *common.CFLAGS, *[f"-D{d}" for d in lib.defines], f"-I{RUNTIME_INCLUDE}", "-o", str(exe),
                    str(common.SRC / "callgrind_main.c"), str(counted), f"-Wl,-rpath,{counted.parent}",
                    "-ldl", "-lm"], check=True, capture_output=True, text=True)
    return exe


def count_step(lib: clib.BenchLib, sc, steps: int) -> dict:
    """symgen_planner_step over `steps` steps of scenario `sc` (restarted at the path's end)."""
    exe = driver(lib)
    init = lib.workdir / "planner_init.bin"
    init.write_bytes(lib.planner(sc).init)
    out = lib.workdir / "callgrind.step.out"
    total, stdout = run_callgrind([str(exe), "step", f"{lib.prefix}_model", str(init), str(steps)],
                                  "symgen_planner_step", out)
    info = json.loads(stdout)
    calls = info["calls"]
    skip = {"main", "step", "bench_run_steps", "(below main)"}
    breakdown = {fn: v / calls for fn, v in _inclusive(out).items()
                 if fn not in skip and not fn.startswith(("0x", "(", "__libc_start")) and v / total >= 0.02}
    return {"calls": calls, "restarts": info["restarts"], "instructions": total,
            "per_step": total / calls, "inclusive_per_step": breakdown}


def summary_events(outfile: Path) -> dict[str, int]:
    """The totals of a callgrind file: {event: count} from its `events:` and `summary:` lines."""
    names, vals = [], []
    for line in outfile.read_text().splitlines():
        if line.startswith("events:"):
            names = line.split()[1:]
        elif line.startswith("summary:"):
            vals = [int(x) for x in line.split()[1:]]
    return dict(zip(names, vals))


def cache_step(lib: clib.BenchLib, sc, steps: int) -> dict:
    """symgen_planner_step under callgrind's cache simulator (--cache-sim=yes: the host's
    L1 instruction and data caches as valgrind detects them): instruction fetches and L1
    instruction-cache misses per step."""
    exe = driver(lib)
    init = lib.workdir / "planner_init.bin"
    init.write_bytes(lib.planner(sc).init)
    out = lib.workdir / "callgrind.step-cache.out"
    subprocess.run(["valgrind", "--tool=callgrind", "--cache-sim=yes", "--toggle-collect=symgen_planner_step",
                        f"--callgrind-out-file={out}", str(exe), "step", f"{lib.prefix}_model", str(init), str(steps)],
                       capture_output=True, text=True, check=True, env={**os.environ, "LD_BIND_NOW": "1"})
    ev = summary_events(out)
    m = re.search(r"^desc: I1 cache:\s*(.+)$", out.read_text(), re.M)
    cfg = m.group(1).strip() if m else "?"
    return {"steps": steps, "Ir": ev.get("Ir", 0) / steps, "I1mr": ev.get("I1mr", 0) / steps,
            "D1mr": (ev.get("D1mr", 0) + ev.get("D1mw", 0)) / steps, "I1_config": cfg}


def count_jg(lib: clib.BenchLib, states: np.ndarray, reps: int) -> dict:
    exe = driver(lib)
    path = lib.workdir / "states.txt"
    path.write_text("\n".join(" ".join(repr(float(x)) for x in s) for s in states) + "\n")
    fn = f"{lib.prefix}_eval_Jg"
    K = states.shape[0]
    total, stdout = run_callgrind([str(exe), "jg", fn, str(path), str(K), str(reps), str(lib.n)], fn,
                                  lib.workdir / "callgrind.jg.out")
    calls = json.loads(stdout)["calls"]
    return {"calls": calls, "instructions": total, "per_call": total / calls}


def count_pinocchio_jg(exe: Path, inputs: tuple[Path, Path], reps: int, one_pass: bool) -> dict:
    """bench_pin_jg (two kinematics passes, as symgen/reference/pinocchio_model.py) or
    bench_pin_jg_1pass, over the program's run with REPS reps and one batch."""
    fn = "bench_pin_jg_1pass" if one_pass else "bench_pin_jg"
    out = exe.parent / f"callgrind.{exe.name}.{fn}.out"
    total, stdout = run_callgrind([str(exe), *map(str, inputs), str(reps), "1"], fn, out)
    calls = json.loads(stdout)["calls_per_function"]
    return {"calls": calls, "instructions": total, "per_call": total / calls}


def count_pinocchio(robot, states: np.ndarray, reps: int) -> dict:
    """{build: {"jg": ..., "jg_1pass": ...}} for every Pinocchio build, or {"skipped": why}."""
    why = pinocchio_cpp.missing()
    if why:
        return {"skipped": why}
    inputs = pinocchio_cpp.write_inputs(robot, states, common.BUILD / f"pin-cg-{robot.name}")
    out = {}
    for build, spec in pinocchio_cpp.BUILDS.items():
        if not spec["valgrind"]:
            out[build] = {"skipped": pinocchio_cpp.NO_VALGRIND}
            continue
        exe = pinocchio_cpp.binary(build)
        try:
            out[build] = {"jg": count_pinocchio_jg(exe, inputs, reps, False),
                          "jg_1pass": count_pinocchio_jg(exe, inputs, reps, True)}
        except subprocess.CalledProcessError:   # SIGILL on an instruction valgrind does not know
            out[build] = {"skipped": pinocchio_cpp.NO_VALGRIND}
    return out


def run(scenario: str = "paper-4.1", quick: bool = False) -> dict:
    from symgen.planning.scenario import load_scenario

    why = available()
    if why:
        return {"skipped": why}
    sc = load_scenario(scenario)
    robot = sc.robot
    lib = clib.build(common.model_dir(robot.name), f"callgrind-{robot.name}")
    states = common.random_states(robot, 4 if quick else 16)
    return {"robot": robot.name, "scenario": {"scenario": sc.name, "steps": sc.steps},
            "jg_c": count_jg(lib, states, 1 if quick else 4),
            "step_c": count_step(lib, sc, 20 if quick else sc.steps),
            "jg_pinocchio": count_pinocchio(robot, states, 1 if quick else 4)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper-4.1")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.scenario, a.quick), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
