"""Options of CasADi's code generation for the planner's step terms, measured side by side
(nothing in symgen/model.py or symgen/codegen/ is changed; each variant is the `step` Function
of symgen.model, generated with CasADi's CodeGenerator, double, as codegen does):

- baseline: the `step` Function as symgen builds it (Hs, H, Jg, Jlm_w, p_e, R_e, r_0; with
  the Function option {"cse": True});
- no_cse: the same outputs without that option;
- cse_outputs: `casadi.cse` applied to the outputs before building the Function;
- with --more (issue 13; run_all uses it): no_live_variables (Function option live_variables
  False), avoid_stack and max_declarations_per_line_1 (CodeGenerator options), compiled_Os
  (the baseline's C compiled with -Os: the code-size lever of the compiler, for comparison).

For each: CasADi instruction count, C size, compile time (-O2), ns per evaluation (timing
loop in C) and, when valgrind is there, x86 instructions per evaluation; outputs are checked
against the baseline at every state.

    .venv/bin/python bench/bench_options.py [--robot xu2008 | --random N] [--quick]
"""
from __future__ import annotations

import argparse
import ctypes
import json
import subprocess
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import callgrind  # noqa: E402
import common  # noqa: E402

STEP = ["Hs", "H", "Jg", "Jlm_w", "p_e", "R_e", "r_0"]


def variants(model, more: bool = False) -> dict[str, ca.Function]:
    """baseline, no_cse, cse_outputs; with `more` also the options of issue 13 (CODEGEN)."""
    from symgen.model import STEP_OUTPUTS, function

    if STEP_OUTPUTS != STEP:
        raise RuntimeError(f"symgen.model's step outputs changed: {STEP_OUTPUTS}")
    ex = model.expr
    args = [ex.quat, ex.theta]
    outs = [ca.densify(ex.values[o]) for o in STEP]
    out = {
        "baseline": function(ex, "step", STEP, symbol="bopt_step"),   # symgen.model's own builder
        "no_cse": ca.Function("bopt_step", args, outs, ["quat", "theta"], STEP),
        "cse_outputs": ca.Function("bopt_step", args, ca.cse(outs), ["quat", "theta"], STEP),
        # the baseline Function with other CasADi (or compiler) options: CODEGEN below
        "no_live_variables": ca.Function("bopt_step", args, outs, ["quat", "theta"], STEP,
                                         {"cse": True, "live_variables": False}),
        "avoid_stack": function(ex, "step", STEP, symbol="bopt_step"),
        "max_declarations_per_line_1": function(ex, "step", STEP, symbol="bopt_step"),
        "compiled_Os": function(ex, "step", STEP, symbol="bopt_step"),
    }
    return out if more else {k: out[k] for k in ("baseline", "no_cse", "cse_outputs")}


# variant -> (extra CodeGenerator options, compiler flags instead of common.CFLAGS)
CODEGEN = {"avoid_stack": ({"avoid_stack": True}, None),
           "max_declarations_per_line_1": ({"max_declarations_per_line": 1}, None),
           "compiled_Os": ({}, ["-Os", "-std=c99"])}


def _harness(n: int, sz_w: int = 0, sz_iw: int = 0) -> str:
    """C around bopt_step: bench_eval (outputs packed Hs H Jg Jlm_w p_e R_e r_0), bench_time
    (ns per evaluation over K states, reps times) and bench_callgrind (each state once through
    bench_eval1, the function callgrind counts)."""
    sizes = {"Hs": 9, "H": 3 * n, "Jg": 6 * n, "Jlm_w": 3 * n, "p_e": 3, "R_e": 9, "r_0": 3}
    row = 4 + n
    L = ["#define _POSIX_C_SOURCE 199309L", "#include <time.h>", '#include "variant.h"',
         "typedef double real;", "int bench_eval1(const real *quat, const real *theta);"]
    L += [f"static real b_{o}[{sizes[o]}];" for o in STEP]
    L += [f"static real b_w[{max(1, sz_w)}];", f"static int b_iw[{max(1, sz_iw)}];"]
    L += ["int bench_eval1(const real *quat, const real *theta) {",
          "    const real *arg[2]; real *res[7];", "    arg[0] = quat; arg[1] = theta;"]
    L += [f"    res[{i}] = b_{o};" for i, o in enumerate(STEP)]
    # the work arrays the Function asks for (avoid_stack puts its variables in w)
    L += ["    return bopt_step(arg, res, b_iw, b_w, 0); }",
          "int bench_eval(const real *quat, const real *theta, real *out) {",
          "    int k = 0, i, rc = bench_eval1(quat, theta);"]
    L += [f"    for (i = 0; i < {sizes[o]}; ++i) out[k++] = b_{o}[i];" for o in STEP]
    L += ["    return rc; }", "volatile double sink;",
          "double bench_time(const real *s, int K, int reps) {",
          "    struct timespec t0, t1; double acc = 0; int r, k;",
          "    clock_gettime(CLOCK_MONOTONIC, &t0);",
          f"    for (r = 0; r < reps; ++r) for (k = 0; k < K; ++k) {{ bench_eval1(s + k * {row}, s + k * {row} + 4); acc += b_Jg[0]; }}",
          "    clock_gettime(CLOCK_MONOTONIC, &t1); sink = acc;",
          "    return ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / ((double)reps * K); }",
          "int bench_callgrind(const real *s, int K) { int k, rc = 0;",
          f"    for (k = 0; k < K; ++k) rc |= bench_eval1(s + k * {row}, s + k * {row} + 4); return rc; }}"]
    return "\n".join(L) + "\n"


def build_variant(name: str, f: ca.Function, n: int, tag: str) -> dict:
    out = common.BUILD / f"options-{tag}" / name
    out.mkdir(parents=True, exist_ok=True)
    cg_opts, cflags = CODEGEN.get(name, ({}, None))
    cflags = cflags or common.CFLAGS
    from symgen.codegen.casadi_options import codegen_options

    cg = ca.CodeGenerator("variant.c", {**codegen_options("double"), **cg_opts})   # symgen's options + the variant's
    cg.add(f)
    cg.generate(str(out) + "/")
    (out / "harness.c").write_text(_harness(n, int(f.sz_w()), int(f.sz_iw())))
    # CasADi's output and its harness alone (no runtime, no generated model: nothing of the package)
    path = out / "libvariant.so"
    subprocess.run([common.CC, *cflags, "-fPIC", "-shared", str(out / "variant.c"), str(out / "harness.c"),
                    f"-I{out}", "-o", str(path), "-lm"], check=True, capture_output=True, text=True)
    nm = subprocess.run(["nm", "-S", str(path)], capture_output=True, text=True).stdout
    code = max((int(f[1], 16) for f in (l.split() for l in nm.splitlines())
                if len(f) == 4 and f[2] in "tT" and (f[3] == "bopt_step" or f[3].startswith("variant_f"))), default=None)
    lib = ctypes.CDLL(str(path))
    dp = ctypes.POINTER(ctypes.c_double)
    lib.bench_time.restype = ctypes.c_double
    lib.bench_time.argtypes = [dp, ctypes.c_int, ctypes.c_int]
    lib.bench_eval.argtypes = [dp, dp, dp]
    return {"lib": lib, "path": path, "dir": out,
            "compile_s": common.compile_seconds(out / "variant.c", [out], cflags), "x86_code_bytes": code,
            "c_bytes": (out / "variant.c").stat().st_size,
            "casadi_instructions": int(f.n_instructions())}


def _instructions(v: dict, states: np.ndarray) -> float | None:
    """x86 instructions per bench_eval1 under callgrind (None without valgrind)."""
    if callgrind.available():
        return None
    exe, main = v["dir"] / "cg", v["dir"] / "cg_main.c"
    vals = ", ".join(repr(float(x)) for x in states.ravel())
    main.write_text(f"int bench_callgrind(const double *s, int K);\nstatic const double S[] = {{{vals}}};\n"
                    f"int main(void) {{ return bench_callgrind(S, {states.shape[0]}) & 0; }}\n")
    subprocess.run([common.CC, *common.CFLAGS, "-o", str(exe), str(main), str(v["path"]),
                    f"-Wl,-rpath,{v['dir']}", "-lm"], check=True, capture_output=True, text=True)
    total, _ = callgrind.run_callgrind([str(exe)], "bench_eval1", v["dir"] / "callgrind.out")
    return total / states.shape[0]


def run(robot_name: str | None = "xu2008", random_n: int | None = None, quick: bool = False,
        more: bool = False) -> dict:
    from symgen.model import build
    from symgen.random_robot import random_robot_file
    from symgen.robot import load_robot

    robot = random_robot_file(random_n, 1) if random_n else load_robot(robot_name)
    model = build(robot)
    n = robot.n
    states = common.random_states(robot, 8 if quick else 64)
    K = states.shape[0]
    reps = 2 if quick else max(1, 4000 // K)
    dp = ctypes.POINTER(ctypes.c_double)
    size = 9 + 3 * n + 6 * n + 3 * n + 3 + 9 + 3
    res = {"robot": robot.name, "n": n, "variants": {}}
    built = {name: build_variant(name, f, n, robot.name) for name, f in variants(model, more).items()}
    ref = None
    for name, v in built.items():
        outs = np.zeros((K, size))
        for s, o in zip(states, outs):
            q, t = np.ascontiguousarray(s[:4]), np.ascontiguousarray(s[4:])
            if v["lib"].bench_eval(q.ctypes.data_as(dp), t.ctypes.data_as(dp), o.ctypes.data_as(dp)) != 0:
                raise RuntimeError(f"variant {name}: bopt_step failed")
        ref = outs if ref is None else ref
        diff = float(np.abs(outs - ref).max() / max(1.0, np.abs(ref).max()))
        if not diff < 1e-12:
            raise RuntimeError(f"variant {name} disagrees with the baseline: {diff}")
        res["variants"][name] = {k: v[k] for k in ("compile_s", "c_bytes", "casadi_instructions", "x86_code_bytes")}
        res["variants"][name]["max_rel_diff"] = diff
    samples: dict[str, list] = {k: [] for k in built}
    sp = states.ctypes.data_as(dp)
    for _ in range(3 if quick else 9):
        for name, v in built.items():
            samples[name].append(v["lib"].bench_time(sp, K, reps))
    for name, v in built.items():
        res["variants"][name]["ns"] = common.median(samples[name])
        res["variants"][name]["x86_instructions"] = _instructions(v, states[:4])
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="xu2008")
    ap.add_argument("--random", type=int, help="use random_robot_file(N, 1) instead")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--more", action="store_true", help="also the issue-13 options (CODEGEN)")
    a = ap.parse_args(argv)
    print(json.dumps(run(a.robot, a.random, a.quick, a.more), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
