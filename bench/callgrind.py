"""Instruction counts (valgrind --tool=callgrind --toggle-collect=FUNC): exact and repeatable on
a noisy machine, unlike wall time.

- C planner step: `symgen_planner_step` over a scenario's steps, with a per-function
  (inclusive) breakdown of where one step's instructions go.
- lean C step prototype: `lean_step` (bench/src/lean_step.c).
- C J_g: `<robot>_eval_Jg` (the dense wrapper around the CasADi code).
- Pinocchio C++ J_g: `bench_pin_jg` in bench/src/pinocchio_bench.cpp (and `bench_pin_jg_1pass`).

    .venv/bin/python bench/callgrind.py [--robot xu2008] [--quick]
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402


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
            fn = m.group(3)
            out.setdefault(fn, int(m.group(1).replace(",", "")))
    return out


def run_callgrind(cmd: list[str], toggle: str, outfile: Path) -> tuple[int, str]:
    full = ["valgrind", "--tool=callgrind", f"--toggle-collect={toggle}",
            f"--callgrind-out-file={outfile}", *cmd]
    p = subprocess.run(full, capture_output=True, text=True, check=True)
    return _collected(p.stderr), p.stdout


def driver(lib: common.ModelLib) -> Path:
    """bench/src/callgrind_main.c linked with the objects of `lib`."""
    exe = lib.outdir / "callgrind_main"
    flags = list(common.CFLAGS) + (["-DBENCH_WITH_PLANNER"] if lib.with_planner else [])
    subprocess.run([common.CC, *flags, "-o", str(exe), str(common.SRC / "callgrind_main.c"),
                    *map(str, lib.objects), "-lm"], check=True, capture_output=True, text=True)
    return exe


def count_step(lib: common.ModelLib, cfg: np.ndarray, steps: int) -> dict:
    exe = driver(lib)
    cfg_path = common.write_config_text(cfg, lib.outdir / "planner_cfg.txt")
    out = lib.outdir / "callgrind.step.out"
    total, stdout = run_callgrind([str(exe), "step", str(cfg_path), str(steps)], "symgen_planner_step", out)
    info = json.loads(stdout)
    calls = info["calls"]
    incl = _inclusive(out)
    skip = {"main", "bench_run_steps", "(below main)", "__libc_start_main@@GLIBC_2.34", "0x000000000001aba0"}
    breakdown = {fn: v / calls for fn, v in incl.items()
                 if fn not in skip and not fn.startswith(("0x", "(")) and v / total >= 0.02}
    return {"calls": calls, "restarts": info["restarts"], "instructions": total,
            "per_step": total / calls, "inclusive_per_step": breakdown}


def count_lean(lib: common.ModelLib, cfg: np.ndarray, steps: int) -> dict:
    exe = driver(lib)
    cfg_path = common.write_config_text(cfg, lib.outdir / "planner_cfg.txt")
    out = lib.outdir / "callgrind.lean.out"
    total, stdout = run_callgrind([str(exe), "lean", str(cfg_path), str(steps)], "lean_step", out)
    calls = json.loads(stdout)["calls"]
    return {"calls": calls, "instructions": total, "per_step": total / calls}


def count_jg(lib: common.ModelLib, states: np.ndarray, reps: int) -> dict:
    exe = driver(lib)
    path = lib.outdir / "states.txt"
    path.write_text("\n".join(" ".join(repr(float(x)) for x in s) for s in states) + "\n")
    out = lib.outdir / "callgrind.jg.out"
    K = states.shape[0]
    total, stdout = run_callgrind([str(exe), "jg", str(path), str(K), str(reps)], f"{lib.prefix}_eval_Jg", out)
    calls = json.loads(stdout)["calls"]
    return {"calls": calls, "instructions": total, "per_call": total / calls}


def count_pinocchio_jg(exe: Path, input_path: Path, reps: int, one_pass: bool = False) -> dict:
    """bench_pin_jg (two kinematics passes, as symgen/reference/pinocchio_model.py) or
    bench_pin_jg_1pass. The program calls the first K + 2 K reps times, the second K + K reps."""
    out = common.BUILD / ("callgrind.pin1.out" if one_pass else "callgrind.pin.out")
    fn = "bench_pin_jg_1pass" if one_pass else "bench_pin_jg"
    total, stdout = run_callgrind([str(exe), str(input_path), str(reps), "1"], fn, out)
    info = json.loads(stdout)
    calls = info["jg_calls"] if not one_pass else info["K"] * (1 + reps)
    return {"calls": calls, "instructions": total, "per_call": total / calls}


def run(robot_name: str = "xu2008", quick: bool = False, scenario: str = "paper-4.1") -> dict:
    from symgen.model import build
    from symgen.robot import load_robot

    why = available()
    if why:
        return {"skipped": why}
    robot = load_robot(robot_name)
    model = build(robot)
    gen = common.ROOT / "generated" / robot.name
    if not (gen / "manifest.json").exists():
        gen = common.BUILD / f"gen-{robot.name}"
        common.generate(robot_name, gen)
    lib = common.ModelLib(gen, robot.name, f"callgrind-{robot.name}")
    states = common.random_states(robot, 4 if quick else 16)
    res = {"robot": robot.name, "jg_c": count_jg(lib, states, 1 if quick else 4)}
    if lib.with_planner:
        cfg, meta = common.scenario_config(robot, model, scenario)
        res["scenario"] = meta
        res["step_c"] = count_step(lib, cfg, 20 if quick else meta["steps"])
        lib.planner_setup(cfg)  # in-process, to ask whether the lean prototype covers cfg
        if lib.lib.bench_lean_supported():
            res["step_lean"] = count_lean(lib, cfg, 20 if quick else meta["steps"])
    else:
        res["step_c"] = {"skipped": "C planner not available yet"}
    if common.pinocchio_missing() is None:
        exe = common.pinocchio_bench_binary()
        inp = common.write_pinocchio_input(robot, states, common.BUILD / f"pin-cg-{robot.name}.txt")
        res["jg_pinocchio"] = count_pinocchio_jg(exe, inp, 1 if quick else 4)
        res["jg_pinocchio_1pass"] = count_pinocchio_jg(exe, inp, 1 if quick else 4, one_pass=True)
    else:
        res["jg_pinocchio"] = {"skipped": common.pinocchio_missing()}
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="xu2008")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.robot, a.quick), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
