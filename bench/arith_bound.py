"""The arithmetic lower bound of each part (issue 13): how far from the limit the code runs.

    bound = the part's floating-point operations / the machine's scalar FP throughput

- Operations: counted, not estimated. The runtime, the generated model and the bench's
  drivers (bench/src/callgrind_main.c, bench_timing.c) are linked into one static, non-PIE
  program with the package's own flags (symgen.cbind.build.BASE_FLAGS without -fPIC -shared;
  without its host ISA flags, which valgrind 3.19 cannot decode in full: the same operations),
  so callgrind's instruction addresses are objdump's. `valgrind --tool=callgrind
  --dump-instr=yes --toggle-collect=FUNC` gives how often every instruction inside FUNC (and
  what it calls, libm included) ran; objdump's disassembly says which of them are FP
  arithmetic: add/sub/mul/min/max (scalar or packed), FMA, division, square root. Moves,
  sign flips (xorpd), compares and conversions are not counted: the bound is the arithmetic
  alone.
- Throughput: measured here (bench/src/fp_throughput.c, independent dependency chains so
  that the units stay busy: throughput, not latency), best of several runs (on a shared
  machine noise only slows a run down): t_am ns per scalar add or multiply, t_div per
  division, t_sqrt per square root.
- bound = max(N_am t_am, N_div t_div + N_sqrt t_sqrt): adders/multipliers and the divider
  work in parallel, so the larger of the two is what no schedule can beat on one core (a
  packed or fused instruction counts as one operation: the hardware issues it at the same
  rate as a scalar one).

    .venv/bin/python bench/arith_bound.py [--scenario paper-4.1] [--quick]
"""
from __future__ import annotations

import argparse
import ctypes
import json
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import callgrind  # noqa: E402
import clib  # noqa: E402
import common  # noqa: E402

THROUGHPUT_SRC = common.SRC / "fp_throughput.c"
THROUGHPUT_FLAGS = ["-O2", "-std=c99", "-ffp-contract=off", "-fno-tree-vectorize", "-fno-math-errno",
                    "-fPIC", "-shared"]

# mnemonic (AVX 'v' prefix stripped) -> class
_AM = {"add", "sub", "mul", "min", "max"}
_FP_SUFFIX = re.compile(r"^(add|sub|mul|min|max|div|sqrt)(sd|ss|pd|ps)$")
_FMA = re.compile(r"^vf(n?)m(add|sub)(132|213|231)?(sd|ss|pd|ps)$")


def classify(mnemonic: str) -> str | None:
    """'am' (add/sub/mul/min/max), 'fma', 'div', 'sqrt' or None (not FP arithmetic)."""
    if _FMA.match(mnemonic):
        return "fma"
    m = _FP_SUFFIX.match(mnemonic[1:] if mnemonic.startswith("v") else mnemonic)
    if not m:
        return None
    return "am" if m.group(1) in _AM else m.group(1)


def throughput(reps: int = 40) -> dict:
    """ns per scalar add/multiply, division and square root: the best of `reps` short runs
    (a few ms each, so that some run is not preempted on a shared machine)."""
    so = common.BUILD / "fp_throughput.so"
    so.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([common.CC, *THROUGHPUT_FLAGS, str(THROUGHPUT_SRC), "-o", str(so), "-lm"], check=True,
                   capture_output=True, text=True)
    lib = ctypes.CDLL(str(so))
    d, L = ctypes.c_double, ctypes.c_long
    lib.fp_addmul.restype, lib.fp_addmul.argtypes = d, [L, d, d]
    lib.fp_div.restype, lib.fp_div.argtypes = d, [L, d]
    lib.fp_sqrt.restype, lib.fp_sqrt.argtypes = d, [L, d]
    am = min(lib.fp_addmul(1_000_000, 0.999999, 1e-7) for _ in range(reps))
    div = min(lib.fp_div(300_000, 1.0000001) for _ in range(reps))
    sq = min(lib.fp_sqrt(200_000, 0.5) for _ in range(reps))
    return {"t_am_ns": am, "t_div_ns": div, "t_sqrt_ns": sq, "am_per_ns": 1.0 / am,
            "how": "bench/src/fp_throughput.c, -O2 -fno-tree-vectorize, best of %d short runs" % reps}


def static_driver(gen_dir: Path, prefix: str) -> Path:
    """callgrind_main.c + bench_timing.c + the runtime + gen_dir, static and non-PIE."""
    from symgen.cbind.build import BASE_FLAGS, RUNTIME_DIR, runtime_sources

    flags = [f for f in BASE_FLAGS if f not in ("-fPIC", "-shared")]
    exe = common.BUILD / f"arith-{gen_dir.name}" / "driver"
    exe.parent.mkdir(parents=True, exist_ok=True)
    srcs = [*runtime_sources(), *sorted(gen_dir.glob("*.c")), common.SRC / "bench_timing.c",
            common.SRC / "callgrind_main.c"]
    defs = [f"-DBENCH_STATIC_HEADER=\"{prefix}_model.h\"",
            f"-DBENCH_STATIC_SYMBOLS=X({prefix}_model) X({prefix}_eval_Jg)"]
    cmd = [common.CC, *flags, "-static", "-no-pie", "-g", *defs, f"-I{RUNTIME_DIR / 'include'}",
           f"-I{RUNTIME_DIR / 'src'}", f"-I{gen_dir}", *map(str, srcs), "-o", str(exe), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return exe


def disassembly(exe: Path) -> dict[int, str]:
    """address -> mnemonic of every instruction of exe."""
    txt = subprocess.run(["objdump", "-d", "--no-show-raw-insn", str(exe)], check=True, capture_output=True,
                         text=True).stdout
    out = {}
    for line in txt.splitlines():
        m = re.match(r"\s+([0-9a-f]+):\s+(?:\{\w+\}\s+)?([a-z][a-z0-9.]*)", line)
        if m:
            out[int(m.group(1), 16)] = m.group(2)
    return out


def instruction_counts(outfile: Path) -> dict[int, int]:
    """address -> times executed, from a callgrind file written with --dump-instr=yes
    --compress-pos=no --compress-strings=no (the line after calls= is a call's inclusive
    cost, not an instruction's own)."""
    counts: dict[int, int] = {}
    skip = False
    for line in outfile.read_text().splitlines():
        if line.startswith("calls="):
            skip = True
            continue
        m = re.match(r"(0x[0-9a-f]+)\s+(\d+)$", line)
        if m:
            if not skip:
                a = int(m.group(1), 16)
                counts[a] = counts.get(a, 0) + int(m.group(2))
            skip = False
        elif line and not line[0].isdigit():
            skip = False
    return counts


_TRIG = re.compile(r"^cfn=(?:__)?(sin|cos|sincos)f?(?:_\w+)?$")
_RUNTIME_SINCOS = re.compile(r"^cfn=symgen_k_sincos$")   # every symgen_sincos runs through it


def trig_calls(outfile: Path, pattern: re.Pattern = _TRIG) -> int:
    """Calls of the functions `pattern` matches (default: libm's sin / cos / sincos, any
    variant) recorded in a callgrind file."""
    total, pending = 0, False
    for line in outfile.read_text().splitlines():
        if line.startswith("cfn="):
            pending = bool(pattern.match(line))
        elif line.startswith("calls=") and pending:
            total += int(line.split("=", 1)[1].split()[0])
            pending = False
    return total


def source_trig_calls(expr_c: Path, symbol: str) -> dict:
    """sin( and cos( calls in the C source of the CasADi body that `symbol` runs."""
    text = expr_c.read_text()
    m = re.search(r"^CASADI_SYMBOL_EXPORT int " + re.escape(symbol) + r"\(.*?\n\s*return (casadi_f\d+)\(", text, re.M | re.S)
    body = ""
    if m:
        b = re.search(r"^static int " + m.group(1) + r"\(.*?^\}", text, re.M | re.S)
        body = b.group(0) if b else ""
    return {"sin": len(re.findall(r"\bsinf?\(", body)), "cos": len(re.findall(r"\bcosf?\(", body))}


def count(exe: Path, args: list[str], toggle: str, calls: int, asm: dict[int, str]) -> dict:
    out = exe.parent / f"callgrind.{toggle}.out"
    cmd = ["valgrind", "--tool=callgrind", "--dump-instr=yes", "--dump-line=no", "--compress-pos=no", "--compress-strings=no",
           f"--toggle-collect={toggle}", f"--callgrind-out-file={out}", str(exe), *args]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    tot = {"instructions": 0, "am": 0, "fma": 0, "div": 0, "sqrt": 0, "unknown_addresses": 0}
    for a, c in instruction_counts(out).items():
        tot["instructions"] += c
        mn = asm.get(a)
        if mn is None:
            tot["unknown_addresses"] += c
            continue
        k = classify(mn)
        if k:
            tot[k] += c
    tot["trig_calls"] = trig_calls(out)
    tot["runtime_sincos_calls"] = trig_calls(out, _RUNTIME_SINCOS)
    return {k: v / calls for k, v in tot.items()}


def bound_ns(ops: dict, tp: dict) -> float:
    return max((ops["am"] + ops["fma"]) * tp["t_am_ns"], ops["div"] * tp["t_div_ns"] + ops["sqrt"] * tp["t_sqrt_ns"])


def run(scenario: str = "paper-4.1", quick: bool = False) -> dict:
    from symgen.planning.scenario import load_scenario

    why = callgrind.available()
    if why:
        return {"skipped": why}
    sc = load_scenario(scenario)
    robot = sc.robot
    gen = common.model_dir(robot.name)
    prefix = common.manifest(gen)["robot"]
    lib = clib.build(gen, f"arith-{robot.name}")
    exe = static_driver(gen, prefix)
    asm = disassembly(exe)
    init = exe.parent / "planner_init.bin"
    init.write_bytes(lib.planner(sc).init)
    steps = 50 if quick else sc.steps
    step_args = ["step", f"{prefix}_model", str(init), str(steps)]
    parts = {"step": count(exe, step_args, "symgen_planner_step", steps, asm),
             "expression code (inside the step)": count(exe, step_args, f"{prefix}_step", steps, asm),
             "DLS kernel (inside the step)": count(exe, step_args, "symgen_k_dls", steps, asm)}
    states = common.random_states(robot, 16)
    spath = exe.parent / "states.txt"
    spath.write_text("\n".join(" ".join(repr(float(x)) for x in s) for s in states) + "\n")
    reps = 1 if quick else 4
    parts["J_g"] = count(exe, ["jg", f"{prefix}_eval_Jg", str(spath), "16", str(reps), str(robot.n)],
                         f"{prefix}_eval_Jg", 16 * reps, asm)
    expr_calls = steps + 1   # symgen_planner_init evaluates the model once too
    e = parts["expression code (inside the step)"]
    e.update({k: v * steps / expr_calls for k, v in e.items()})   # per evaluation
    trig_src = source_trig_calls(gen / f"{prefix}_expr.c", f"{prefix}_step")
    tp = throughput(10 if quick else 40)
    for p in parts.values():
        p["bound_ns"] = bound_ns(p, tp)
    return {"robot": robot.name, "n": robot.n, "scenario": sc.name, "steps": steps, "throughput": tp,
            "parts": parts, "expr_source_trig": trig_src}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="paper-4.1")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.scenario, a.quick), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
