"""Before / after for a change of the C runtime or the generated model (issue 13): the
planner step of one scenario with runtime_c/ and the committed generated/ model of an earlier
commit (`--base`, default: the merge base with main) and with the working tree's, side by
side in one process (a robot without a committed model: the working tree's model on both
sides).

- wall time: both bench libraries (bench/clib.py: the package's library build, -O2
  -ffp-contract=off, the same generated model), each as `--copies` fresh copies of its file
  (bench/common.py: placement alone moves a library's step time by up to 25% here), loaded
  into this process pinned to one CPU, every copy timed interleaved over `--rounds` rounds of
  `--batches` x 250 steps along the scenario (loop in C, bench/src/bench_timing.c); per side
  the median over copies of each copy's median, the minimum, and the paired ratio (median over
  rounds of before / after within the round, over all copies);
- instructions: callgrind over every step of the scenario for each side (exact), with the
  inclusive per-function breakdown of one step (bench/callgrind.py);
- agreement: the largest difference of (theta, quat) between the two sides after every
  batch of the first round (a reordered sum changes the last bits, nothing more);
- with --kernels: the DLS kernels' latency alone (bench/src/dls_latency.c, m = n = 6, each
  call depending on the previous one's result), built against each side's runtime with the
  package's flags, the sides run alternately 5 times; the best ns per call of each.

    .venv/bin/python bench/runtime_ab.py [--base REV] [--scenario paper-4.1] [--rounds 15] [--copies 4] [--kernels]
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


def export_runtime(rev: str) -> tuple[str, Path]:
    """runtime_c/, symgen/ and pyproject.toml (so that it is a checkout) of commit `rev`,
    exported into bench/build/ab/<sha>/ (once): (sha, the runtime_c path)."""
    sha = subprocess.run(["git", "rev-parse", rev], cwd=common.ROOT, capture_output=True, text=True,
                         check=True).stdout.strip()
    out = common.BUILD / "ab" / sha[:12]
    if not (out / "runtime_c" / "sources.mk").is_file():
        out.mkdir(parents=True, exist_ok=True)
        arc = subprocess.run(["git", "archive", sha, "runtime_c", "symgen", "pyproject.toml"], cwd=common.ROOT,
                             capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(out)], input=arc, check=True)
    return sha, out / "runtime_c"


KERNEL_PARTS = ("qr", "qr_sigma", "dls_constant", "dls_adaptive", "dls_none")


def kernels(runtimes: dict, repeats: int = 5) -> dict:
    """{part: {side: best ns per call}} of bench/src/dls_latency.c against each runtime."""
    from symgen.cbind.build import runtime_sources

    exes = {}
    for side, rt in runtimes.items():
        exe = common.BUILD / "ab" / f"dls_latency-{side}"
        exe.parent.mkdir(parents=True, exist_ok=True)
        # a runtime with model DLS kernels: the paper robot's (this checkout's generated/xu2008)
        kern = ([str(common.ROOT / "generated" / "xu2008" / "xu2008_dls.c"), f"-I{common.ROOT / 'generated' / 'xu2008'}"]
                if "SYMGEN_HAS_DLS_KERNELS" in (rt / "include" / "symgen.h").read_text() else [])
        subprocess.run([common.CC, "-O2", "-std=c99", "-ffp-contract=off", f"-I{rt / 'include'}", f"-I{rt / 'src'}",
                        str(common.SRC / "dls_latency.c"), *kern, *map(str, runtime_sources(rt)), "-o", str(exe), "-lm"],
                       check=True, capture_output=True, text=True)
        exes[side] = exe
    best = {p: {side: float("inf") for side in exes} for p in KERNEL_PARTS}
    for _ in range(repeats):
        for p in KERNEL_PARTS:
            for side, exe in exes.items():
                out = subprocess.run([str(exe), p], check=True, capture_output=True, text=True).stdout
                best[p][side] = min(best[p][side], float(out))
    return best


def merge_base() -> str:
    return subprocess.run(["git", "merge-base", "HEAD", "main"], cwd=common.ROOT, capture_output=True,
                          text=True, check=True).stdout.strip()


def run(base: str, scenario: str, rounds: int, batches: int, count: bool, with_kernels: bool = False,
        n_copies: int = common.COPIES) -> dict:
    from symgen.planning.scenario import load_scenario

    sc = load_scenario(scenario)
    gen = common.model_dir(sc.robot.name)
    sha, old_rt = export_runtime(base)
    old_gen = old_rt.parent / f"gen-{sc.robot.name}"
    common.generate(sc.robot.name, old_gen, functions="Jg", root=old_rt.parent)
    built = {"before": clib.build(old_gen, f"ab-before-{sha[:12]}", runtime_dir=old_rt),
             "after": clib.build(gen, "ab-after")}
    with common.pinned_cpu() as cpu:
        libs = {k: clib.copies(lib, n_copies) for k, lib in built.items()}
        planners = {k: [lib.planner(sc) for lib in ls] for k, ls in libs.items()}
        per_copy = {k: [[] for _ in ls] for k, ls in libs.items()}
        paired = []
        worst = 0.0
        for r in range(rounds):
            order = list(libs) if r % 2 == 0 else list(libs)[::-1]
            per = {k: [] for k in libs}
            for _b in range(batches):
                for k in order:
                    for i, lib in enumerate(libs[k]):
                        ns, _ = lib.time_steps(planners[k][i], 250)
                        per[k].append(ns)
                        per_copy[k][i].append(ns)
                if r == 0:
                    a = [np.concatenate(libs[k][0].state(planners[k][0])[:2]) for k in libs]
                    worst = max(worst, float(np.max(np.abs(a[0] - a[1]))))
            paired.append(common.median(per["before"]) / common.median(per["after"]))
        out = {"scenario": sc.name, "base": sha, "rounds": rounds, "batches": batches, "copies": n_copies,
               "pinned_cpu": cpu, "loadavg": common.load_average(),
               "state_max_abs_difference_first_round": worst,
               "paired_ratio_before_over_after": common.median(paired)}
        for k in libs:
            med, lo = common.over_copies(per_copy[k])
            out[k] = {"median_ns": med, "min_ns": lo,
                      "per_copy_median_ns": [round(common.median(xs), 1) for xs in per_copy[k]]}
    if count and callgrind.available() is None:
        for k, lib in built.items():
            c = callgrind.count_step(lib, sc, sc.steps)
            out[k]["instructions_per_step"] = c["per_step"]
            out[k]["inclusive_per_step"] = {f: round(v) for f, v in sorted(c["inclusive_per_step"].items(),
                                                                           key=lambda kv: -kv[1])}
    if with_kernels:
        out["kernels_best_ns"] = kernels({"before": old_rt, "after": common.ROOT / "runtime_c"})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=None, help="the 'before' commit (default: merge base with main)")
    ap.add_argument("--scenario", default="paper-4.1")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--batches", type=int, default=4)
    ap.add_argument("--copies", type=int, default=common.COPIES,
                    help="fresh copies of each side's library, timed interleaved (placement)")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--kernels", action="store_true", help="also the DLS kernels' latency alone")
    a = ap.parse_args(argv)
    res = run(a.base or merge_base(), a.scenario, a.rounds, a.batches, not a.no_callgrind, a.kernels, a.copies)
    print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
