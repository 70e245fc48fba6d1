"""The solve study's tables (issue 12): target/solve_study/harness.c's results on the ARM
targets plus the static figures of each candidate's call graph.

    python target/solve_study/report.py --build build/target [--study DIR] [--targets m4 m7] [--json F]

Per target t (DIR/<t>/result.txt from QEMU, DIR = build/target/solve_study by default) and candidate root
(ss_cholesky, ss_equil_cholesky, ss_qr, ss_equil_qr):
  static stack  worst case of the root's call tree from gcc -fstack-usage -fcallgraph-info
                (target/stack_usage.py over the runtime's and the study's .ci files, library
                callees from the linked ELF's disassembly);
  code (text)   the sum of the sizes (arm-none-eabi-nm -S) of every function reachable from
                the root (the .ci call graph, then the ELF's calls for library code): the
                code a firmware with only that candidate would link for the solve;
and prints the markdown tables: cost (instructions, stack, code, workspace), float error
against the host double run of the same candidate per scenario, and the singular path.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
import stack_usage  # noqa: E402

ROOTS = {"cholesky": "ss_cholesky", "equil_cholesky": "ss_equil_cholesky", "qr": "ss_qr", "equil_qr": "ss_equil_qr"}
LABEL = {"m4": "Cortex-M4F, float (QEMU mps2-an386)", "m7": "Cortex-M7, double (QEMU mps2-an500)",
         "m4loops": "Cortex-M4F, float, every DLS kernel as its loops (SYMGEN_KERNELS_LOOPS_ONLY, "
                    "STUDY_CHOL_LOOPS_ONLY: no generated m = 6 code)"}
SINGULAR = "singular-4.5-absolute"


def harness_result(path: Path) -> dict:
    m = re.search(r"^RESULT (\{.*\})$", path.read_text(), re.M)
    if not m:
        raise SystemExit(f"{path}: no RESULT line")
    return json.loads(m.group(1))


def nm_sizes(elf: Path) -> dict[str, int]:
    out = subprocess.run(["arm-none-eabi-nm", "-S", str(elf)], check=True, capture_output=True, text=True).stdout
    sizes: dict[str, int] = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) == 4 and f[2] in "tTwW":
            sizes[f[3]] = max(sizes.get(f[3], 0), int(f[1], 16))
    return sizes


def reachable(g: stack_usage.Graph, elf_calls: dict[str, set[str]], root: str) -> set[str]:
    def resolve(name: str) -> str | None:
        if name in g.frame:
            return name
        return next((t for t in g.frame if t.endswith(":" + name)), None)

    seen: set[str] = set()
    todo = [root]
    while todo:
        name = todo.pop()
        short = name.rsplit(":", 1)[-1]
        if short in seen:
            continue
        seen.add(short)
        r = resolve(short)
        if r is not None:
            todo += sorted(g.calls.get(r, ()))
        else:
            todo += sorted(elf_calls.get(short, ()))
    return seen


def static_figures(build: Path, study: Path, target: str, sources: list[str]) -> dict:
    ss = study / target
    g = stack_usage.Graph()
    rt = ss / "obj" if (ss / "obj").is_dir() else build / target / "obj"   # m4loops: its own runtime build
    for p in sorted(rt.rglob("*.ci")) + [ss / f"{name}.ci" for name in sources]:
        g.load_ci(p)
    elf = ss / "harness.elf"
    frames = stack_usage.elf_frames(str(elf), "arm-none-eabi-objdump")
    sizes = nm_sizes(elf)
    out = {}
    for cand, root in ROOTS.items():
        depth, path, unknown, problems = stack_usage.worst(g, root, [], frames)
        funcs = reachable(g, frames[1], root)
        out[cand] = {"stack_static_bytes": depth, "stack_path": path, "stack_unknown": unknown,
                     "stack_problems": problems, "text_bytes": sum(sizes.get(f, 0) for f in funcs),
                     "functions": sorted(f for f in funcs if sizes.get(f, 0))}
    return out


def fmt_err(x: float) -> str:
    return "nan" if x != x else f"{x:.1e}"


def cell(s: dict, singular: bool = False) -> str:
    pre = "sing_" if singular else ""
    n, f, fr = s[pre + "samples"], s[pre + "fail"], s[pre + "fail_ref"]
    if n == 0:
        return "-"
    txt = fmt_err(s[pre + "err"]) if s[pre + "compared"] else "no sample"
    if f or fr:
        why = ("" if singular or not f else
               ", in the factor" if s["fail_factor"] == f else f", {s['fail_factor']} in the factor")
        txt += f" ({f} of {n} fail{why}" + (f"; double {fr}" if fr else "") + ")"
    return txt


def tables(res: dict) -> str:
    L = []
    for t, r in res.items():
        h, st = r["harness"], r["static"]
        L += [f"**{LABEL.get(t, t)}**: {h['samples']} samples (m = {h['m']}, n = {h['n']}); "
              f"the planner's own solve vs the study's `qr` on every successful step of the six runs: "
              f"{h['bitexact']['checked']} steps, {h['bitexact']['mismatch']} not bit-identical.", "",
              "| candidate | instructions / solve, mean (min-max) | of which the sigma estimate, mean (min-max) "
              "| solve without it, mean (max) | in the singular region, mean (max) "
              "| stack: static worst case, painted (B) | code text (B) | workspace (B) |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for c in h["candidates"]:
            i, s, w = c["instructions"], c["instructions_sigma"], c["instructions_without_sigma"]
            g = c["instructions_singular"]
            f = st[c["name"]]
            L.append(f"| {c['name']} | {i['mean']:,.0f} ({i['min']:,.0f}-{i['max']:,.0f}) | "
                     f"{s['mean']:,.0f} ({s['min']:,.0f}-{s['max']:,.0f}) | {w['mean']:,.0f} ({w['max']:,.0f}) | "
                     f"{g['mean']:,.0f} ({g['max']:,.0f}) | "
                     f"{f['stack_static_bytes']:,}, {c['stack_painted_bytes']:,} | {f['text_bytes']:,} | "
                     f"{c['work_bytes']:,} |")
        if h["precision"] == "double" and all(s["err"] == 0.0 and s["fail"] == s["fail_ref"] == 0
                                              for c in h["candidates"] for s in c["scenarios"]):
            L += ["", "Every candidate's qdot on this target equals the host double run's bit for bit on every "
                  "sample (error 0, no failure).", ""]
            continue
        names = [s["name"] for s in h["candidates"][0]["scenarios"]]
        L += ["", "Error against the host double run of the same candidate: max |qdot - qdot_double|_inf / full "
              "scale (largest |qdot_double| of the scenario's samples), over the samples where both succeeded; "
              "failures (status not OK: factor breakdown, sigma estimate or non-finite qdot; \"in the factor\": the "
              "factor alone breaks down on that input) in parentheses:", "",
              "| candidate | " + " | ".join(names) + " |", "| --- |" + " --- |" * len(names)]
        for c in h["candidates"]:
            L.append(f"| {c['name']} | " + " | ".join(cell(s) for s in c["scenarios"]) + " |")
        sing = [next(s for s in c["scenarios"] if s["name"] == SINGULAR) for c in h["candidates"]
                if any(s["name"] == SINGULAR for s in c["scenarios"])]
        if sing:
            n = sing[0]["sing_samples"]
            L += ["", f"Singular path ({SINGULAR}: its {n} samples in the singular region, sigma < epsilon, "
                  "where the adaptive damping is on):", "",
                  "| candidate | fails (float) | fails (double) | worst error there | worst error over the whole run |",
                  "| --- | --- | --- | --- | --- |"]
            for c, s in zip(h["candidates"], sing):
                L.append(f"| {c['name']} | {s['sing_fail']} of {n} | {s['sing_fail_ref']} of {n} | "
                         f"{fmt_err(s['sing_err']) if s['sing_compared'] else '-'} | {cell(s)} |")
        L.append("")
    return "\n".join(L)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", type=Path, required=True)
    ap.add_argument("--study", type=Path, help="the study's build folder (default BUILD/solve_study)")
    ap.add_argument("--targets", nargs="+", default=["m4"])
    ap.add_argument("--sources", nargs="+", default=["study", "cholesky_old_dls", "cholesky_old_linalg"],
                    help="the study's translation units (their .ci files in DIR/<target>/)")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    study = a.study or a.build / "solve_study"
    res = {}
    for t in a.targets:
        res[t] = {"harness": harness_result(study / t / "result.txt"),
                  "static": static_figures(a.build, study, t, a.sources)}
    if a.json:
        a.json.write_text(json.dumps(res, indent=1) + "\n")
    sys.stdout.write(tables(res))
    bad = [t for t, r in res.items() if not r["harness"]["pass"]
           or any(not math.isfinite(s["err"]) for c in r["harness"]["candidates"] for s in c["scenarios"])]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
