"""Options for the expression code of the planner's step terms, measured side by side
(nothing in symgen/model.py or symgen/codegen/ is changed; each variant is built here from
symgen.model's expressions and generated with CasADi's CodeGenerator, double, as codegen does):

- baseline: the `step` Function as symgen builds it (Hs, H, Jg, Jlm_w, p_e, R_e, r_0);
- cse: `casadi.cse` applied to the step outputs before building the Function;
- cse_opt: the Function option {"cse": True};
- split: two generated functions, f1 (quat, theta) -> Hs, H, JTw, Jm, p_e, R_e, r_0 and
  f2 (those) -> Jg, Jlm_w (the H_s^-1 H tail, eqs. (6)-(7), symbolically on f1's outputs);
- runtime_tail: f1 generated, the tail (Hs^-1 H by the symmetric adjugate, J_lm, J_g) in
  plain C (bench/src/runtime_tail.c), as the runtime would do it;

(symgen.model builds H_s, H and J_Tw from composite bodies accumulated from the tip
inwards, O(n); that reformulation measured -19% (n = 6) and -32% (n = 12) x86 instructions
against the earlier per-link O(n^2) sums and became the baseline.)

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
F1 = ["Hs", "H", "JTw", "Jm", "p_e", "R_e", "r_0"]


def _tail(n: int, M: float):
    """f2: the tail of symgen.model.expressions after H_s, H (same formulas)."""
    from symgen.model import inv3_sym, skew

    Hs = ca.SX.sym("Hs", 3, 3)
    H = ca.SX.sym("H", 3, n)
    JTw = ca.SX.sym("JTw", 3, n)
    Jm = ca.SX.sym("Jm", 6, n)
    p_e = ca.SX.sym("p_e", 3)
    r_0 = ca.SX.sym("r_0", 3)
    S = skew(-r_0)
    Hs_inv_H = ca.mtimes(inv3_sym(Hs), H)
    J_lm_w = -Hs_inv_H
    J_lm_v = -(JTw / M + ca.mtimes(S, Hs_inv_H))
    p_0e = p_e - r_0
    J_b = ca.vertcat(ca.horzcat(ca.DM.eye(3), -skew(p_0e)), ca.horzcat(ca.DM.zeros(3, 3), ca.DM.eye(3)))
    J_g = Jm + ca.mtimes(J_b, ca.vertcat(J_lm_v, J_lm_w))
    return ca.Function("bopt_f2", [Hs, H, JTw, Jm, p_e, r_0], [ca.densify(J_g), ca.densify(J_lm_w)],
                       ["Hs", "H", "JTw", "Jm", "p_e", "r_0"], ["Jg", "Jlm_w"])


def variants(model) -> dict[str, list[ca.Function]]:
    ex = model.expr
    v = ex.values
    args = [ex.quat, ex.theta]
    outs = [ca.densify(v[o]) for o in STEP]
    n, M = model.robot.n, model.robot.total_mass
    f1 = ca.Function("bopt_f1", args, [ca.densify(v[o]) for o in F1], ["quat", "theta"], F1)
    return {
        "baseline": [ca.Function("bopt_step", args, outs, ["quat", "theta"], STEP)],
        "cse": [ca.Function("bopt_step", args, ca.cse(outs), ["quat", "theta"], STEP)],
        "cse_opt": [ca.Function("bopt_step", args, outs, ["quat", "theta"], STEP, {"cse": True})],
        "split": [f1, _tail(n, M)],
        "runtime_tail": [f1],
    }


def _harness(name: str, fns: list[ca.Function], n: int, M: float) -> str:
    """C: bench_eval(quat, theta, out[Hs H Jg Jlm_w p_e R_e r_0]) and bench_time(states, K, reps)."""
    sizes = {"Hs": 9, "H": 3 * n, "Jg": 6 * n, "Jlm_w": 3 * n, "p_e": 3, "R_e": 9, "r_0": 3,
             "JTw": 3 * n, "Jm": 6 * n}
    L = ["#define _POSIX_C_SOURCE 199309L", "#include <time.h>", '#include "variant.h"',
         "typedef double real;"]
    bufs = sorted(set(o for f in fns for o in f.name_out()) | set(STEP))
    for b in bufs:
        L.append(f"static real b_{b}[{sizes[b]}];")
    if name == "runtime_tail":
        L.append(f"void runtime_tail(int n, double M, const real *Hs, const real *H, const real *JTw, "
                 f"const real *Jm, const real *p_e, const real *r_0, real *Jg, real *Jlm_w);")
    L.append("static int eval1(const real *quat, const real *theta) {")
    L.append("    const real *arg[8]; real *res[8]; int rc = 0;")
    for f in fns:
        ins = ["quat", "theta"] if f.name_in(0) == "quat" else list(f.name_in())
        for i, a in enumerate(ins):
            L.append(f"    arg[{i}] = {a if a in ('quat', 'theta') else 'b_' + a};")
        for i, o in enumerate(f.name_out()):
            L.append(f"    res[{i}] = b_{o};")
        L.append(f"    rc |= {f.name()}(arg, res, 0, 0, 0);")
    if name == "runtime_tail":
        L.append(f"    runtime_tail({n}, {M!r}, b_Hs, b_H, b_JTw, b_Jm, b_p_e, b_r_0, b_Jg, b_Jlm_w);")
    L.append("    return rc; }")
    L.append("int bench_eval(const real *quat, const real *theta, real *out) {")
    L.append("    int k = 0, i, rc = eval1(quat, theta);")
    for o in STEP:
        L.append(f"    for (i = 0; i < {sizes[o]}; ++i) out[k++] = b_{o}[i];")
    L.append("    return rc; }")
    L.append("volatile double sink;")
    L.append("double bench_time(const real *s, int K, int reps) {")
    L.append("    struct timespec t0, t1; double acc = 0; int r, k;")
    L.append("    clock_gettime(CLOCK_MONOTONIC, &t0);")
    L.append(f"    for (r = 0; r < reps; ++r) for (k = 0; k < K; ++k) {{ eval1(s + k * {4 + n}, s + k * {4 + n} + 4); acc += b_Jg[0]; }}")
    L.append("    clock_gettime(CLOCK_MONOTONIC, &t1); sink = acc;")
    L.append("    return ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / ((double)reps * K); }")
    L.append("int bench_callgrind(const real *s, int K) { int k, rc = 0; "
             f"for (k = 0; k < K; ++k) rc |= bench_eval1_marker(s + k * {4 + n}, s + k * {4 + n} + 4); return rc; }}")
    L.insert(4, "int bench_eval1_marker(const double *quat, const double *theta);")
    L.append("int bench_eval1_marker(const real *quat, const real *theta) { return eval1(quat, theta); }")
    return "\n".join(L) + "\n"


def build_variant(name: str, fns: list[ca.Function], n: int, M: float, tag: str) -> dict:
    out = common.BUILD / f"options-{tag}" / name
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    cg = ca.CodeGenerator("variant.c", {"with_header": True, "casadi_real": "double", "casadi_int": "int"})
    for f in fns:
        cg.add(f)
    cg.generate(str(out) + "/")
    gen_s = time.perf_counter() - t0
    (out / "harness.c").write_text(_harness(name, fns, n, M))
    srcs = [out / "variant.c", out / "harness.c"]
    if name == "runtime_tail":
        srcs.append(common.SRC / "runtime_tail.c")
    objs, times = common.compile_objects(srcs, out, common.CFLAGS, include=[out])
    so = common.link_shared(objs, out / "libvariant.so")
    lib = ctypes.CDLL(str(so))
    dp = ctypes.POINTER(ctypes.c_double)
    lib.bench_time.restype = ctypes.c_double
    lib.bench_time.argtypes = [dp, ctypes.c_int, ctypes.c_int]
    lib.bench_eval.argtypes = [dp, dp, dp]
    return {"lib": lib, "dir": out, "objs": objs, "gen_s": gen_s, "compile_s": times["variant.c"],
            "c_bytes": (out / "variant.c").stat().st_size,
            "casadi_instructions": sum(int(f.n_instructions()) for f in fns)}


def _instructions(v: dict, states: np.ndarray) -> float | None:
    if callgrind.available():
        return None
    exe = v["dir"] / "cg"
    main = v["dir"] / "cg_main.c"
    n4 = states.shape[1]
    vals = ", ".join(repr(float(x)) for x in states.ravel())
    main.write_text(f"int bench_callgrind(const double *s, int K);\nstatic const double S[] = {{{vals}}};\n"
                    f"int main(void) {{ return bench_callgrind(S, {states.shape[0]}) & 0; }}\n")
    subprocess.run([common.CC, *common.CFLAGS, "-o", str(exe), str(main), *map(str, v["objs"]), "-lm"],
                   check=True, capture_output=True, text=True)
    total, _ = callgrind.run_callgrind([str(exe)], "bench_eval1_marker", v["dir"] / "callgrind.out")
    _ = n4
    return total / states.shape[0]


def run(robot_name: str | None = "xu2008", random_n: int | None = None, quick: bool = False) -> dict:
    from symgen.model import build
    from symgen.random_robot import random_robot_file
    from symgen.robot import load_robot

    robot = random_robot_file(random_n, 1) if random_n else load_robot(robot_name)
    model = build(robot)
    n, M = robot.n, robot.total_mass
    states = common.random_states(robot, 8 if quick else 64)
    K = states.shape[0]
    reps = 2 if quick else max(1, 4000 // K)
    sp = states.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    size = 9 + 3 * n + 6 * n + 3 * n + 3 + 9 + 3
    res = {"robot": robot.name, "n": n, "variants": {}}
    built = {name: build_variant(name, fns, n, M, robot.name) for name, fns in variants(model).items()}
    ref = None
    for name, v in built.items():
        outs = []
        for s in states:
            o = np.zeros(size)
            rc = v["lib"].bench_eval(s[:4].ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                                     np.ascontiguousarray(s[4:]).ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                                     o.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
            assert rc == 0
            outs.append(o)
        outs = np.array(outs)
        if ref is None:
            ref = outs
        diff = float(np.abs(outs - ref).max() / max(1.0, np.abs(ref).max()))
        if not diff < 1e-12:
            raise RuntimeError(f"variant {name} disagrees with the baseline: {diff}")
        res["variants"][name] = {k: v[k] for k in ("gen_s", "compile_s", "c_bytes", "casadi_instructions")}
        res["variants"][name]["max_rel_diff"] = diff
    samples: dict[str, list] = {k: [] for k in built}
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
    a = ap.parse_args(argv)
    print(json.dumps(run(a.robot, a.random, a.quick), indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
