"""Collect the embedded-target measurements into one JSON file, and render it as markdown.

    python target/measure.py callgrind CALLGRIND.OUT REFERENCE.H      -> JSON on stdout
    python target/measure.py collect --build build/target [--native build/target-native] --out F
    python target/measure.py report target/measured.json             -> markdown on stdout

`collect` reads, per target (m4, m7): the harness result (build/target/<t>/result.txt),
code size (arm-none-eabi-size of the planner library and of a minimal firmware with and
without the planner), the worst-case stack of symgen_planner_step from -fstack-usage /
-fcallgraph-info (target/stack_usage.py), and the x86 callgrind count.
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import stack_usage  # noqa: E402

TARGETS = {
    "m4": {"cpu": "Cortex-M4F (-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard)",
           "precision": "float", "machine": "mps2-an386", "generated": "generated/xu2008_float"},
    "m7": {"cpu": "Cortex-M7 (-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard)",
           "precision": "double", "machine": "mps2-an500", "generated": "generated/xu2008"},
}
QUANTITIES = ("theta", "quat", "qdot", "b", "Aqdot", "lambda", "sigma", "p_e")


def harness_result(path: Path) -> dict:
    text = path.read_text()
    m = re.search(r"^RESULT (\{.*\})$", text, re.M)
    if not m:
        raise SystemExit(f"{path}: no RESULT line (the harness crashed?)\n{text[-2000:]}")
    return json.loads(m.group(1))


def size_of(path: Path) -> dict:
    """text/data/bss of an ELF, or the sum over the members of an archive."""
    out = subprocess.run(["arm-none-eabi-size", "-t", str(path)], check=True,
                         capture_output=True, text=True).stdout.strip().splitlines()
    last = out[-1].split()
    return {"text": int(last[0]), "data": int(last[1]), "bss": int(last[2])}


def size_members(path: Path) -> dict:
    out = subprocess.run(["arm-none-eabi-size", str(path)], check=True,
                         capture_output=True, text=True).stdout.strip().splitlines()[1:]
    res = {}
    for line in out:
        f = line.split()
        res[Path(f[5].split("(")[-1].rstrip(")")).name if "(" in f[5] else f[5]] = {
            "text": int(f[0]), "data": int(f[1]), "bss": int(f[2])}
    return res


def static_stack(build: Path, target: str) -> dict:
    ci = sorted((build / target / "obj").rglob("*.ci"))
    g = stack_usage.Graph()
    for p in ci:
        g.load_ci(p)
    elf = stack_usage.elf_frames(str(build / target / "sizing.elf"), "arm-none-eabi-objdump")
    out = {}
    for root in ("symgen_planner_step", "symgen_planner_init"):
        # the model's function pointers: eval_terms and the DLS kernels (xu2008_dls.c)
        depth, path, unknown, problems = stack_usage.worst(g, root, ["xu2008_eval_terms", "xu2008_qr_*"], elf)
        out[root] = {"bytes": depth, "path": path, "unknown": unknown, "problems": problems}
    return out


def callgrind(out_file: Path, reference_h: Path) -> dict:
    total = None
    for line in out_file.read_text().splitlines():
        if line.startswith(("summary:", "totals:")):
            total = int(line.split()[1])
    rows = re.search(r"h_ref_rows\[H_NUM_SCENARIOS\] = \{([^}]*)\}", reference_h.read_text())
    steps = sum(int(x) for x in rows.group(1).split(","))
    return {"tool": "valgrind --tool=callgrind --toggle-collect=symgen_planner_step",
            "ir_total": total, "steps": steps, "ir_per_step": round(total / steps, 1)}


def tool_version(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "?"


def accuracy(result: dict) -> list[dict]:
    rows = []
    for s in result["scenarios"]:
        rows.append({k: s[k] for k in ("name", "pass", "fit", "fit_issue12", "cond_Mc", "cond_s", "tolerance",
                                       "traj", "reseed")})
    return rows


def collect(build: Path, native: Path | None, out: Path) -> dict:
    res = {"toolchain": {
        "arm-none-eabi-gcc": tool_version(["arm-none-eabi-gcc", "--version"]),
        "qemu": tool_version(["qemu-system-arm", "--version"]),
        "gcc": tool_version(["gcc", "--version"]),
        "valgrind": tool_version(["valgrind", "--version"]),
        "flags": "-std=c99 -O2 -ffunction-sections -fdata-sections, picolibc, -Wl,--gc-sections",
        "counting": "qemu -icount shift=7, SysTick read around each call, calibrated (ticks/insn)",
    }}
    for t, info in TARGETS.items():
        r = harness_result(build / t / "result.txt")
        flight = r
        entry = dict(info)
        if t == "m7" and native is not None and (native / t / "result.txt").is_file():
            flight = harness_result(native / t / "result.txt")
            entry["accuracy_native_libm"] = accuracy(flight)
            entry["pass_native_libm"] = flight["pass"]
        entry["pass"] = r["pass"]
        entry["libm"] = r["libm"]
        entry["accuracy"] = accuracy(r)
        ins = flight["instructions"]
        entry["instructions_per_step"] = ins["step"]
        entry["instructions_breakdown_mean"] = {k: v["mean"] for k, v in ins.items()}
        entry["instructions_libm"] = flight["libm"]
        entry["stack_measured_bytes"] = flight["stack_step_bytes"]
        st = static_stack(build, t)
        entry["stack_static"] = st
        entry["stack_static_bytes"] = st["symgen_planner_step"]["bytes"]
        lib = build / t / "libsymgen_planner.a"
        entry["size_library"] = size_of(lib)
        entry["size_library_members"] = size_members(lib)
        full, empty = size_of(build / t / "sizing.elf"), size_of(build / t / "sizing_empty.elf")
        entry["size_footprint"] = {k: full[k] - empty[k] for k in full}
        res[t] = entry
    cg = build / "host" / "callgrind.json"
    if cg.is_file():
        res["x86"] = json.loads(cg.read_text())
    out.write_text(json.dumps(res, indent=2) + "\n")
    return res


def report(m: dict) -> str:
    L = []
    L.append("| target | build | instructions / step (mean, min-max) | timed alone at the step's state: `symgen_model_eval`, validating (of it the expression code) | DLS solve | path | stack / step: static worst case, measured | planner footprint text + data + bss (B) |")
    L.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for t in ("m4", "m7"):
        e = m[t]
        i = e["instructions_per_step"]
        b = e["instructions_breakdown_mean"]
        f = e["size_footprint"]
        L.append(f"| {e['cpu'].split(' (')[0]} (QEMU {e['machine']}) | {e['precision']} | "
                 f"{i['mean']:,.0f} ({i['min']:,.0f}-{i['max']:,.0f}) | {b['model_eval']:,.0f} "
                 f"(expression code {b['eval_terms']:,.0f}) | {b['dls_solve']:,.0f} | {b['path']:,.0f} | "
                 f"{e['stack_static_bytes']:,} B, {e['stack_measured_bytes']:,} B | "
                 f"{f['text']:,} + {f['data']:,} + {f['bss']:,} |")
    if "x86" in m:
        L.append(f"| x86-64 host (callgrind) | double | {m['x86']['ir_per_step']:,.0f} (Ir) | | | | | |")
    L.append("")
    L.append("Accuracy against the host double reference (largest full-scale relative error over "
             "the whole scenario; `traj` free-running, `reseed` one step from the reference state):")
    L.append("")
    for t, key, label in (("m7", "accuracy", "M7 double, portable libm on both sides"),
                          ("m7", "accuracy_native_libm", "M7 double, picolibc vs glibc"),
                          ("m4", "accuracy", "M4 float")):
        if key not in m[t]:
            continue
        L.append(f"{label}:")
        L.append("")
        L.append("| scenario | cond(M_c) | cond_s | fit | tolerance | " + " | ".join(QUANTITIES)
                 + " | status | final p_e (mm) | final R_e (deg) | issue-12 fit |")
        L.append("| --- | --- | --- | --- | --- | " + " | ".join("---" for _ in QUANTITIES) + " | --- | --- | --- | --- |")
        for s in m[t][key]:
            tr = s["traj"]
            status = ("same" if tr["status_mismatch"] == 0 else
                      f"differs from step {tr['first_mismatch']}")
            L.append(f"| {s['name']} | {s['cond_Mc']:.3g} | {s['cond_s']:.3g} | {'yes' if s['fit'] else 'no'} | "
                     f"{s['tolerance']:.1e} | " + " | ".join(f"{tr[q]:.1e}" for q in QUANTITIES)
                     + f" | {status} | {tr['final_pos_mm']:.1e} | {tr['final_ori_deg']:.1e} | "
                     f"{'yes' if s['fit_issue12'] else 'no'} |")
        L.append("")
    return "\n".join(L) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("callgrind")
    a.add_argument("out", type=Path)
    a.add_argument("reference", type=Path)
    c = sub.add_parser("collect")
    c.add_argument("--build", type=Path, required=True)
    c.add_argument("--native", type=Path)
    c.add_argument("--out", type=Path, required=True)
    r = sub.add_parser("report")
    r.add_argument("measured", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "callgrind":
        print(json.dumps(callgrind(args.out, args.reference)))
    elif args.cmd == "collect":
        collect(args.build, args.native, args.out)
    else:
        sys.stdout.write(report(json.loads(args.measured.read_text())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
