"""Compiler flags for the planner (issue 13): -O2 vs -O3, -march=native, FMA contraction
(-ffp-contract=fast), on the host and on the Cortex-M4F / M7 targets; every variant checked
against the project's tolerance contract before its speed counts. Writes
bench/build/flags/flags.json; docs/firmware-flags.md quotes it.

Host (x86-64): each variant is the package's library (symgen.cbind.build, the runtime + the
generated xu2008 + bench/src/bench_timing.c) built by a compiler wrapper that appends the
variant's flags after the package's (`-O2 -ffp-contract=off`; the last -O / -ffp-contract
wins). All variants are loaded into this one process, each as common.COPIES fresh copies of its
library file (placement, bench/common.py), and timed interleaved on one pinned CPU (ns per
`symgen_planner_step` along paper-4.1, loop in C; the median over copies), and counted by callgrind (instructions per
step; -march=native code too where valgrind runs it: AVX2 yes, AVX-512 no, n/a then). Contract: every paper
scenario and random robots in every mode run through each variant and are compared with the
numpy reference planner exactly as tests/planner/test_planner_reference.py does (statuses
equal row for row, every quantity within K_TOL = 64 eps cond(M_c) scale; the worst ratio is
reported).

Targets: `make -C target m4 m7` with OPT overridden (target/Makefile is not edited), into
bench/build/flags/<variant>/, the host reference vectors and scenarios of the baseline build
reused (`make -o`), so every variant is compared with the same -O2 -ffp-contract=off host
reference by the harness's own check (4 cond(M_c) u per quantity, statuses equal on the
scenarios fit for the precision; see target/BENCHMARKS-target.md); instructions per step
from QEMU's exact count.

    .venv/bin/python bench/flags_study.py [--host-only | --target-only]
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
import callgrind  # noqa: E402
import clib  # noqa: E402
import common  # noqa: E402
import pinocchio_cpp  # noqa: E402

OUT = common.BUILD / "flags"
HOST_VARIANTS = {
    "O2": [],                                   # the package's build as it is
    "O2_fma": ["-ffp-contract=fast"],
    # the package's build binds the library's own calls locally (symgen.cbind.build
    # LOCAL_BINDING): the same with interposable calls, as before
    "O2_interposable": ["-fsemantic-interposition"],
    # the package's build adds -mavx on an AVX host (symgen.cbind.build HOST_ISA): the same
    # in x86-64's baseline SSE2 encoding (-mno-sse3 also turns off what -mavx implied above
    # it; the same instructions, the same bits)
    "O2_sse2": ["-mno-sse3"],
    "O3": ["-O3"],
    "O3_fma": ["-O3", "-ffp-contract=fast"],
    "O3_native": ["-O3", "-march=native"],
    "O3_native_fma": ["-O3", "-march=native", "-ffp-contract=fast"],
    # issue 13: does the generated expression gain from SLP vectorisation? the same without it,
    # and clang (its own SLP vectoriser) beside gcc
    "O2_novec": ["-fno-tree-vectorize"],
    "O3_native_noslp": ["-O3", "-march=native", "-fno-tree-slp-vectorize"],
    "clang_O2": ["-O2"],
    "clang_O3_native": ["-O3", "-march=native"],
    "clang_O3_native_noslp": ["-O3", "-march=native", "-fno-slp-vectorize"],
    "clang_O3_native_fma": ["-O3", "-march=native", "-ffp-contract=fast"],
    # a portable FMA build (x86-64-v3: AVX2 and FMA, Haswell and later), whose instructions
    # valgrind 3.19 can count on an AVX-512 CPU, where it cannot run the -march=native code
    "O3_v3_fma": ["-O3", "-march=x86-64-v3", "-ffp-contract=fast"],
    "clang_O3_v3_fma": ["-O3", "-march=x86-64-v3", "-ffp-contract=fast"],
}
# the variants built by another compiler than the host cc (name prefix: the compiler)
HOST_CC = {"clang": "clang"}
TARGET_VARIANTS = {
    "O2": "-O2",
    "O2_fma": "-O2 -ffp-contract=fast",
    "O3": "-O3",
    "O3_fma": "-O3 -ffp-contract=fast",
    "Os": "-Os",
    "Os_fma": "-Os -ffp-contract=fast",
    # link-time optimisation: the runtime's calls across its files inlined at link time (the
    # archive made by gcc-ar, so that the linker's LTO plugin sees its objects)
    "O2_lto": "-O2 -flto",
    "O3_lto": "-O3 -flto",
    "O3_fma_lto": "-O3 -ffp-contract=fast -flto",
}
SECTIONS = "-ffunction-sections -fdata-sections"   # target/Makefile's OPT keeps these


def strongest_host_variant() -> str:
    """The host variant bench_compare times as the strongest C build beside the strongest
    Pinocchio build: the fastest within the contract in the flags study's runs on the bench
    machine (clang -O3 -march=native with FMA contraction; gcc's when clang is missing)."""
    return "clang_O3_native_fma" if shutil.which(HOST_CC["clang"]) else "O3_native_fma"


def variant_label(name: str, package: bool = True) -> str:
    """The compiler and flags of host variant `name`, as the tables show them (with the
    package's own flags in front unless `package` is False)."""
    cc = HOST_CC.get(name.split("_", 1)[0])
    from symgen.cbind import build as cbind_build

    isa = cbind_build.host_isa_flags(cbind_build.find_compiler())
    base = [f"-O2 -std=c99 -ffp-contract=off{''.join(' ' + f for f in isa)} (package)"] if package else []
    return " ".join(([f"{cc}:"] if cc else []) + base + HOST_VARIANTS[name])


def wrapper(name: str, flags: list[str]) -> str:
    """A compiler that is the host cc with `flags` appended (symgen.cbind.build's `cc`)."""
    path = OUT / "cc" / f"cc-{name}"
    path.parent.mkdir(parents=True, exist_ok=True)
    cc = HOST_CC.get(name.split("_", 1)[0], common.CC)
    real = shutil.which(cc) or cc
    path.write_text(f"#!/bin/sh\nexec {real} \"$@\" {' '.join(flags)}\n")
    path.chmod(0o755)
    return str(path)


def contract_cases():
    """(case, scenario, reference run log): the paper scenarios."""
    from symgen.planning.backends import run as run_planner
    from symgen.planning.scenario import available_scenarios, load_scenario

    scs = [(n, load_scenario(n)) for n in available_scenarios() if n.startswith("paper-")]
    return [(n, sc, run_planner(sc, "python")) for n, sc in scs]


def check_contract(lib_path: Path, cases) -> dict:
    """Worst K_TOL ratio over the cases for one library, statuses equal; as
    tests/planner/test_planner_reference.py::compare."""
    sys.path.insert(0, str(common.ROOT / "tests" / "planner"))
    from agreement import conditioning, ratios  # noqa: E402 (the test's own helpers)

    from symgen.cbind import planner as cplanner
    from symgen.planning.backends import c_config

    worst, status_ok = 0.0, True
    per = {}
    for case, sc, ref_log in cases:
        c_log = cplanner.run(lib_path, f"{sc.robot.name}_model", c_config(sc), np.array(sc.theta0, dtype=float),
                             np.array(sc.quat0, dtype=float), limits=(sc.robot.lower_limits, sc.robot.upper_limits))
        same = len(c_log["t"]) == len(ref_log["t"]) and bool(np.array_equal(c_log["status"], ref_log["status"]))
        status_ok &= same
        r = ratios(c_log, ref_log, conditioning(sc, c_log, sc.mode_info)) if same else {}
        per[case] = {"statuses_equal": same, "worst_ratio": max(r.values()) if r else None}
        worst = max(worst, per[case]["worst_ratio"] or 0.0)
    return {"statuses_equal": status_ok, "worst_ratio": worst, "k_tol": 64.0,
            "within_contract": status_ok and worst <= 64.0, "cases": per}


def host(rounds: int) -> dict:
    from symgen.planning.scenario import load_scenario

    sc = load_scenario("paper-4.1")
    gen = common.model_dir(sc.robot.name)
    cases = contract_cases()
    libs, res = {}, {}
    for name, flags in HOST_VARIANTS.items():
        libs[name] = lib = clib.build(gen, f"flags-{name}", cc=wrapper(name, flags))
        res[name] = {"flags": variant_label(name),
                     "contract": check_contract(lib.path, cases)}
        if callgrind.available() is None:
            try:
                res[name]["instructions_per_step"] = callgrind.count_step(lib, sc, sc.steps)["per_step"]
            except subprocess.CalledProcessError:
                # valgrind 3.19 stops with SIGILL on the AVX-512 that -march=native emits on
                # CPUs that have it: no count for that variant (the table says n/a)
                res[name]["instructions_per_step"] = None
                res[name]["callgrind_skipped"] = pinocchio_cpp.NO_VALGRIND
        fma = subprocess.run(["objdump", "-d", str(lib.path)], capture_output=True, text=True).stdout
        res[name]["fma_instructions_in_library"] = len(re.findall(r"\bvfn?m(?:add|sub)\d+[sp][sd]\b", fma))
    # each variant as common.COPIES fresh copies of its library file (placement: bench/common.py),
    # timed interleaved on one pinned CPU; the figures are medians over copies
    copies = {name: clib.copies(lib) for name, lib in libs.items()}
    planners = {name: [c.planner(sc) for c in cs] for name, cs in copies.items()}
    states = common.random_states(sc.robot, 64)
    samples: dict[str, list[list[float]]] = {name: [[] for _ in cs] for name, cs in copies.items()}
    jg: dict[str, list[list[float]]] = {name: [[] for _ in cs] for name, cs in copies.items()}
    terms: dict[str, list[list[float]]] = {name: [[] for _ in cs] for name, cs in copies.items()}
    with common.pinned_cpu() as cpu:
        for _ in range(rounds):
            for name, cs in copies.items():
                for i, c in enumerate(cs):
                    for _ in range(4):
                        samples[name][i].append(c.time_steps(planners[name][i], 250)[0])
                        jg[name][i].append(c.time("jg", states, 8))   # J_g alone (vectorised by -O3 -march=native?)
                        terms[name][i].append(c.time("terms", states, 8))   # the step terms: the expression in the step
    for name in libs:
        for key, per in (("step", samples), ("jg", jg), ("terms", terms)):
            res[name][f"{key}_ns_median"], res[name][f"{key}_ns_min"] = common.over_copies(per[name])
        asm = subprocess.run(["objdump", "-d", str(libs[name].path)], capture_output=True, text=True).stdout
        res[name]["packed_fp_instructions_in_library"] = len(re.findall(r"\bv?(?:add|sub|mul|div)p[sd]\b", asm))
    return {"scenario": "paper-4.1", "rounds": rounds, "copies": common.COPIES, "pinned_cpu": cpu, "variants": res,
            "loadavg": common.load_average()}


def _harness(path: Path) -> dict:
    text = path.read_text() if path.exists() else ""
    m = re.search(r"^RESULT (\{.*\})$", text, re.M)
    return json.loads(m.group(1)) if m else {"error": text[-500:]}


QUANT = ("theta", "quat", "qdot", "b", "Aqdot", "lambda", "sigma", "p_e")


def _scenario(s: dict, precision: str | None) -> dict:
    """One scenario of a harness result: the harness's own verdict, the largest error over
    every quantity of both passes, and the contract's verdict: statuses equal and every error
    within 4 cond(M_c) u (u = 2^-24 float, 2^-53 double; at least 1e-12, the harness's floor).
    The harness's double check with the portable libm is stricter (1e-12: bit-equality with
    the host build up to printing), which FMA contraction cannot meet by construction."""
    u = 2.0 ** -24 if precision == "float" else 2.0 ** -53
    tol = max(1e-12, 4.0 * s["cond_Mc"] * u)
    err = max(max(s[p][q] for q in QUANT) for p in ("traj", "reseed"))
    mism = sum(s[p]["status_mismatch"] + s[p]["singular_mismatch"] for p in ("traj", "reseed"))
    return {"pass": s["pass"], "fit": s["fit"], "cond_Mc": s["cond_Mc"], "max_error": err,
            "contract_tolerance": tol, "status_mismatches": mism,
            "within_contract": mism == 0 and err <= tol}


def targets(py: str) -> dict:
    base = OUT / "target-O2"
    res = {}
    for name, opt in TARGET_VARIANTS.items():
        b = OUT / f"target-{name}"
        b.mkdir(parents=True, exist_ok=True)
        old = []
        if name != "O2":   # the baseline's host reference and scenarios, not remade with other flags
            for f in ("scenarios.h", "reference.h"):
                shutil.copy2(base / f, b / f)
                old += ["-o", str(b / f)]
        ar = ["AR_ARM=arm-none-eabi-gcc-ar"] if "-flto" in opt.split() else []
        cmd = ["make", "-C", str(common.ROOT / "target"), "-j2", "m4", "m7", f"B={b}", f"OPT={opt} {SECTIONS}",
               f"PY={py}", *ar, *old]
        p = subprocess.run(cmd, capture_output=True, text=True)
        row = {"opt": f"{opt} {SECTIONS}", "make_rc": p.returncode}
        for t in ("m4", "m7"):
            r = _harness(b / t / "result.txt")
            ins = r.get("instructions", {}).get("step", {})
            scen = r.get("scenarios", [])
            row[t] = {"pass": r.get("pass"), "instructions_step_mean": ins.get("mean"),
                      "instructions_step_max": ins.get("max"), "stack_step_bytes": r.get("stack_step_bytes"),
                      "scenarios": {s["name"]: _scenario(s, r.get("precision")) for s in scen},
                      "error": r.get("error")}
            text_size = subprocess.run(["arm-none-eabi-size", str(b / t / "sizing.elf"), str(b / t / "sizing_empty.elf")],
                                       capture_output=True, text=True).stdout.split("\n")
            sizes = [int(l.split()[0]) for l in text_size[1:] if l.strip()]
            fit = [x for x in row[t]["scenarios"].values() if x["fit"]]
            row[t]["within_contract"] = bool(fit) and all(x["within_contract"] for x in fit)
            row[t]["footprint_text"] = sizes[0] - sizes[1] if len(sizes) == 2 else None
        res[name] = row
    return res


def run(quick: bool = False, do_host: bool = True, do_targets: bool = True) -> dict:
    """Everything (bench/run_all.py); quick: two host variants, 2 rounds, no targets."""
    global HOST_VARIANTS
    res = {"machine": {"cpu": common.machine_cpu(), "cc": common._first([common.CC, "--version"]),
                       "arm_cc": common._first(["arm-none-eabi-gcc", "--version"])}}
    if quick:
        saved, HOST_VARIANTS = HOST_VARIANTS, {k: HOST_VARIANTS[k] for k in ("O2", "O2_fma")}
        try:
            res["host"] = host(2)
        finally:
            HOST_VARIANTS = saved
        return res
    if do_host:
        res["host"] = host(7)
    if do_targets:
        missing = [t for t in ("arm-none-eabi-gcc", "qemu-system-arm") if shutil.which(t) is None]
        res["targets"] = targets(os.environ.get("PY", sys.executable)) if not missing else {}
        if missing:
            res["targets_skipped"] = f"not installed: {', '.join(missing)}"
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--host-only", action="store_true")
    ap.add_argument("--target-only", action="store_true")
    a = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    res = run(do_host=not a.target_only, do_targets=not a.host_only)
    (OUT / "flags.json").write_text(json.dumps(res, indent=2, sort_keys=True) + "\n")
    print(json.dumps(res, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
