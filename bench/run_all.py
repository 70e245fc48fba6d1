"""Run every benchmark and rewrite BENCHMARKS.md (`make bench`).

    .venv/bin/python bench/run_all.py              # full run (several minutes), rewrites BENCHMARKS.md
    .venv/bin/python bench/run_all.py --quick --out /tmp/B.md   # tiny configuration (smoke test)

Sections: the paper robot side by side (J_g and one planner step: generated C, numpy
reference, CasADi from Python, Pinocchio C++, Python reference planner), callgrind
instruction counts, scaling over random robots (n = 3, 6, 9, 12; bench/scaling.png),
expression-code options, then verbatim the embedded-target section
(target/BENCHMARKS-target.md) and the NLP solve times (bench/nlp_times.json) when present.
Raw results go to bench/build/results.json. The page carries no date: it changes only when
the numbers (or the machine) do.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_compare  # noqa: E402
import bench_lean  # noqa: E402
import bench_options  # noqa: E402
import bench_scaling  # noqa: E402
import callgrind  # noqa: E402
import common  # noqa: E402

ROOT = common.ROOT
TARGET_MD = ROOT / "target" / "BENCHMARKS-target.md"
NLP_JSON = common.BENCH / "nlp_times.json"
OUT_MD = ROOT / "BENCHMARKS.md"

GOAL_STEP_NS = 1000.0
GOAL_PIN_RATIO = 3.0
GOAL_GEN_S = {6: 10.0, 12: 60.0}

ENGINE_LABELS = {
    "c": "generated C (double, -O2), loop in C",
    "numpy": "numpy reference (numpy_model: all terms)",
    "casadi_call": "CasADi Function from Python, f(q, theta)",
    "casadi_buffer": "CasADi Function from Python, buffer interface",
    "pinocchio": "Pinocchio C++ (centroidal map + frame Jacobian)",
    "pinocchio_1pass": "Pinocchio C++, one kinematics pass (centroidal map, getFrameJacobian)",
    "python_planner": "Python reference planner (symgen.planning, CasADi terms)",
    "c_lean": "lean C prototype of the same step (bench/src/lean_step.c)",
}


def _g(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:,.0f}"
    return f"{x:,}" if isinstance(x, int) else str(x)


def _ok(flag) -> str:
    return "n/a" if flag is None else ("**met**" if flag else "**not met**")


def _table(header: list[str], rows: list[list]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out


def section_compare(c: dict) -> list[str]:
    m, rng = c["median_ns"], c["range_ns"]
    L = [f"## 1. The paper's robot ({c['robot']}, n = {c['n']}), side by side", "",
         f"One process run (`bench/bench_compare.py`): {c['K']} random states (unit quaternion, "
         f"joints uniform in [-1, 1] rad), the engines interleaved over {c['rounds']} rounds; "
         "median of all samples (each sample averages a whole batch), min-max beside it. "
         "Every engine's J_g is checked against the C one first (max abs difference: "
         + ", ".join(f"{k} {v:.1e}" for k, v in sorted(c["jg_max_abs_diff_vs_c"].items())) + ").", ""]
    for what, title, base in [("jg", "J_g evaluation", "jg/c"), ("terms", "All step terms (Hs, H, Jg, Jlm_w, p_e, R_e, r_0)", "terms/c"),
                              ("step", "One planner step", "step/c")]:
        keys = [k for k in m if k.startswith(what + "/")]
        if not keys:
            continue
        rows = []
        for k in sorted(keys, key=lambda k: m[k]):
            eng = k.split("/", 1)[1]
            ratio = m[k] / m[base] if base in m else None
            rows.append([ENGINE_LABELS.get(eng, eng), common.fmt_ns(m[k]),
                         f"{common.fmt_ns(rng[k][0])} - {common.fmt_ns(rng[k][1])}",
                         "1" if k == base else (_g(ratio) + "x" if ratio else "n/a")])
        L += [f"### {title}", ""] + _table(["engine", "median", "min - max", "vs C"], rows) + [""]
    if "scenario" in c:
        s = c["scenario"]
        L += [f"The C step runs the planner (`symgen_planner_step`) along scenario `{s['scenario']}` "
              f"(mode {s['mode']}, {s['damping']} damping, {s['integrator']}, {s['steps']} steps, "
              "restarted at the end of the path). The Python steps (numpy, CasADi buffer) are the "
              "same mode-1 step in numpy at the random states (bench/steps.py); the Pinocchio step "
              "adds the same arithmetic in Eigen to its J_g (bench/src/pinocchio_bench.cpp).", ""]
    for note in c.get("notes", []):
        L.append(f"- {note}")
    if c.get("notes"):
        L.append("")
    return L


def section_callgrind(cg: dict) -> list[str]:
    L = ["## 2. Instruction counts (callgrind)", "",
         "`valgrind --tool=callgrind --toggle-collect=FUNC`: counts only inside FUNC (and what it "
         "calls), exact and repeatable on a noisy machine (`bench/callgrind.py`).", ""]
    if "skipped" in cg:
        return L + [f"Skipped: {cg['skipped']}", ""]
    rows = []
    st = cg.get("step_c", {})
    if "per_step" in st:
        rows.append(["C planner step (`symgen_planner_step`)", f"{st['per_step']:,.0f}",
                     f"{st['calls']} steps of {cg['scenario']['scenario']}"])
    if "per_step" in cg.get("step_lean", {}):
        rows.append(["lean C step prototype (`lean_step`)", f"{cg['step_lean']['per_step']:,.0f}",
                     f"{cg['step_lean']['calls']} steps"])
    rows.append([f"C J_g (`{cg['robot']}_eval_Jg`)", f"{cg['jg_c']['per_call']:,.0f}", f"{cg['jg_c']['calls']} calls"])
    if "per_call" in cg.get("jg_pinocchio", {}):
        rows.append(["Pinocchio C++ J_g (`bench_pin_jg`)", f"{cg['jg_pinocchio']['per_call']:,.0f}",
                     f"{cg['jg_pinocchio']['calls']} calls"])
    if "per_call" in cg.get("jg_pinocchio_1pass", {}):
        rows.append(["Pinocchio C++ J_g, one pass (`bench_pin_jg_1pass`)",
                     f"{cg['jg_pinocchio_1pass']['per_call']:,.0f}", f"{cg['jg_pinocchio_1pass']['calls']} calls"])
    L += _table(["function", "instructions per call", "sample"], rows) + [""]
    if "inclusive_per_step" in st:
        tot = st["per_step"]
        items = sorted(st["inclusive_per_step"].items(), key=lambda kv: -kv[1])
        items = [(k, v) for k, v in items if k != "symgen_planner_step"]
        L += ["Where one C step's instructions go (inclusive: a function's count includes its "
              "callees, so rows overlap; functions below 2% left out):", ""]
        L += _table(["function", "instructions per step", "share"],
                    [[f"`{k}`", f"{v:,.0f}", f"{100 * v / tot:.1f}%"] for k, v in items]) + [""]
    return L


def _mm(r: dict, key: str) -> str:
    med, mn = r.get(f"{key}_ns"), r.get(f"{key}_min_ns")
    if med is None:
        return "n/a"
    return common.fmt_ns(med) + (f" ({common.fmt_ns(mn)})" if mn is not None else "")


def section_scaling(sc: dict) -> list[str]:
    rows = sc["rows"]
    L = ["## 3. Scaling with n (random robots)", "",
         f"`symgen.random_robot.random_robot_file(n, {sc['seed']})`, all revolute; generation is "
         "`python -m symgen.cli generate` (as `make generate`, interpreter start-up included), "
         "double then float; compile is `cc -O2 -std=c99 -c` of the expression file; the planner "
         "step runs a mode-1 scenario (2 cm move, DLS 0.01, Euler, 1000 steps) "
         "(`bench/bench_scaling.py`).", ""]
    hdr = ["n", "generate double + float (s)", "expr.c (KB / lines)", "compile expr.c (s)",
           "CasADi ops (step)", "C J_g", "C terms", "C step", "Pinocchio J_g",
           "instr / step", "of which expr", "instr / J_g (C)", "instr / J_g (Pinocchio)"]
    body = []
    for r in rows:
        body.append([r["n"], f"{r['generate_double_s']:.2f} + {r['generate_float_s']:.2f}",
                     f"{r['expr_c_bytes'] / 1024:,.0f} / {r['expr_c_lines']:,}", f"{r['compile_expr_s']:.1f}",
                     f"{r['step_n_instructions']:,}", _mm(r, "jg_c"), _mm(r, "terms_c"),
                     _mm(r, "step_c"), _mm(r, "jg_pin"),
                     _g(r.get("step_instructions") and round(r["step_instructions"])),
                     _g(r.get("step_expr_instructions") and round(r["step_expr_instructions"])),
                     _g(r.get("jg_c_instructions") and round(r["jg_c_instructions"])),
                     _g(r.get("jg_pin_instructions") and round(r["jg_pin_instructions"]))])
    L += _table(hdr, body) + ["", "Times: median (minimum) of the samples; the minimum is the better "
                              "estimate of the intrinsic cost when the machine is busy.", ""]
    if sc.get("plot"):
        L += [f"![cost against n]({sc['plot']})", ""]
    return L


def section_options(opts: list[dict]) -> list[str]:
    L = ["## 4. Expression-code options (step terms)", "",
         "Each variant generated here from symgen.model's expressions (symgen/model.py and "
         "symgen/codegen/ unchanged), checked against the baseline at every state to 1e-12 "
         "(`bench/bench_options.py`). C size, compile time and x86 instructions are of the step "
         "terms alone (the shipped expr.c also holds the other exported functions).", ""]
    for o in opts:
        base = o["variants"]["baseline"]
        rows = []
        for name, v in o["variants"].items():
            xi = v.get("x86_instructions")
            rel = f"{100 * (xi / base['x86_instructions'] - 1):+.1f}%" if xi and base.get("x86_instructions") else "n/a"
            rows.append([name, f"{v['casadi_instructions']:,}", f"{v['c_bytes'] / 1024:.0f}",
                         f"{v['compile_s']:.2f}", common.fmt_ns(v["ns"]), _g(xi and round(xi)), rel])
        L += [f"### {o['robot']} (n = {o['n']})", ""]
        L += _table(["variant", "CasADi ops", "C KB", "compile (s)", "ns / eval", "x86 instr / eval", "vs baseline"], rows) + [""]
    L += ["- baseline: the `step` Function as symgen builds it; cse: `casadi.cse` on the outputs; "
          "cse_opt: Function option `{\"cse\": True}`; split: f1 (Hs, H, JTw, Jm, poses) + f2 (the "
          "H_s^-1 H tail) as two generated functions; runtime_tail: f1 generated, the tail in "
          "plain C (bench/src/runtime_tail.c). The baseline already builds H_s, H and J_Tw from "
          "composite bodies accumulated from the tip inwards (O(n)); against the earlier "
          "per-link O(n^2) sums that measured -19% (n = 6) and -32% (n = 12) x86 instructions.", ""]
    return L


def section_lean(le: dict | None, cg: dict) -> list[str]:
    if not le or "variants" not in le:
        return []
    L = ["## 5. Lean step prototype with other expression code", "",
         "bench/src/lean_step.c (the same step, mode 1 / constant damping / Euler, without the "
         "runtime's overheads: path once per step, no re-validation in the 6x6 helpers, one "
         "triangle of M, reciprocal pivots, unrolled 6x6 solves), fed by the step terms of an "
         f"expression variant of section 4, along scenario `{le['scenario']}` (`bench/bench_lean.py`). "
         "'vs runtime' is the largest difference from `symgen_planner_step` over the whole path "
         "(theta, quat, qdot, sigma, R_d, Aqdot).", ""]
    rows = []
    ref = cg.get("step_c", {}).get("per_step")
    for name, v in le["variants"].items():
        ips = v.get("instructions_per_step")
        rows.append([name, "yes" if v["contract_exact"] else "**no**", f"{v['max_abs_diff_vs_runtime']:.1e}",
                     _g(ips and round(ips)), f"{100 * (ips / ref - 1):+.0f}%" if (ips and ref) else "n/a",
                     common.fmt_ns(v["ns"]), common.fmt_ns(v["min_ns"])])
    L += _table(["configuration", "contract", "vs runtime", "instr / step", "vs runtime step", "median", "min"], rows)
    return L + ["", "The 2-sweep row is outside docs/planner.md (8 sweeps): it shows what the serial "
                "chain of the sigma estimate costs, not a drop-in result.", ""]


def section_goals(c: dict, cg: dict, sc: dict) -> list[str]:
    m = c["median_ns"]
    step = m.get("step/c")
    pin = m.get("jg/pinocchio")
    L = ["## Goals", ""]
    rows = []
    rows.append(["one full planner step <= 1 us (paper robot, C, median)", common.fmt_ns(step),
                 _ok(None if step is None else step <= GOAL_STEP_NS)])
    ratio = pin / step if (pin and step) else None
    rows.append(["C step >= 3x faster than Pinocchio's J_g alone (wall time, Pinocchio J_g / C step)",
                 "n/a" if ratio is None else f"{ratio:.2f}x", _ok(None if ratio is None else ratio >= GOAL_PIN_RATIO)])
    st, pj = cg.get("step_c", {}), cg.get("jg_pinocchio", {})
    if "per_step" in st and "per_call" in pj:
        r2 = pj["per_call"] / st["per_step"]
        rows.append(["the same in instructions (Pinocchio J_g / C step)", f"{r2:.2f}x", _ok(r2 >= GOAL_PIN_RATIO)])
    lean = m.get("step/c_lean")
    if lean is not None:
        rows.append(["(prototype) lean C step <= 1 us", common.fmt_ns(lean), _ok(lean <= GOAL_STEP_NS)])
        if pin:
            rows.append(["(prototype) lean C step vs Pinocchio J_g", f"{pin / lean:.2f}x",
                         _ok(pin / lean >= GOAL_PIN_RATIO)])
    if "per_step" in cg.get("step_lean", {}) and "per_call" in pj:
        r3 = pj["per_call"] / cg["step_lean"]["per_step"]
        rows.append(["(prototype) the same in instructions", f"{r3:.2f}x", _ok(r3 >= GOAL_PIN_RATIO)])
    jr = pin / m["jg/c"] if pin else None
    rows.append(["(for reference) C J_g vs Pinocchio J_g", "n/a" if jr is None else f"{jr:.2f}x faster", ""])
    for n, lim in GOAL_GEN_S.items():
        r = next((r for r in sc["rows"] if r["n"] == n), None)
        if r:
            rows.append([f"`make generate` (double + float) <= {lim:.0f} s for n = {n}",
                         f"{r['generate_total_s']:.1f} s", _ok(r["generate_total_s"] <= lim)])
    return L + _table(["goal", "measured", ""], rows) + [""]


def section_findings(c: dict, cg: dict, opts: list[dict], lean: dict | None = None) -> list[str]:
    """Statements computed from this run's numbers (no hand-written claims)."""
    L = ["## Findings (computed from the numbers above)", ""]
    st = cg.get("step_c", {})
    inc = st.get("inclusive_per_step", {})
    expr = inc.get(f"{cg.get('robot')}_step")
    if "per_step" in st and expr:
        tot = st["per_step"]
        L.append(f"- The expression code is {expr:,.0f} of the {tot:,.0f} instructions of one C step "
                 f"({100 * expr / tot:.0f}%); the runtime around it is the other {tot - expr:,.0f}.")
        for fn, what in (("symgen_dls_solve", "the DLS solve"), ("symgen_sigma_min6", "the sigma estimate (8 sweeps)"),
                         ("path_eval", "one path evaluation")):
            if fn in inc:
                L.append(f"  - {what} (`{fn}`): {inc[fn]:,.0f}")
        if "path_eval" in inc and "stage_rates" in inc:
            L.append("  - `path_eval` runs twice per step (in `symgen_planner_step` and in `stage_rates`); "
                     "the inclusive count above is both calls.")
    ls = cg.get("step_lean", {})
    if "per_step" in ls and "per_step" in st:
        L.append(f"- The lean prototype of the same step (bench/src/lean_step.c, same outputs, agreement "
                 f"{c.get('lean_max_abs_diff_vs_runtime', float('nan')):.1e} along the whole path) takes "
                 f"{ls['per_step']:,.0f} instructions ({100 * (ls['per_step'] / st['per_step'] - 1):+.0f}%)"
                 + (f" and {common.fmt_ns(c['median_ns']['step/c_lean'])} median"
                    if "step/c_lean" in c.get("median_ns", {}) else "") + ".")
    for o in opts:
        v = o["variants"]
        base = v["baseline"].get("x86_instructions")
        best = min((k for k in v if v[k].get("x86_instructions")), key=lambda k: v[k]["x86_instructions"], default=None)
        if base and best:
            L.append(f"- {o['robot']} (n = {o['n']}): best expression variant `{best}`, "
                     f"{v[best]['x86_instructions']:,.0f} x86 instructions per evaluation against "
                     f"{base:,.0f} ({100 * (v[best]['x86_instructions'] / base - 1):+.0f}%); "
                     + ", ".join(f"{k} {100 * (v[k]['x86_instructions'] / base - 1):+.0f}%"
                                 for k in v if k not in ("baseline", best) and v[k].get("x86_instructions")) + ".")
    pj = cg.get("jg_pinocchio", {})
    for name, v in (lean or {}).get("variants", {}).items():
        if v.get("instructions_per_step") and "per_call" in pj:
            L.append(f"- Lean step + `{v['expressions']}` expressions"
                     + ("" if v["contract_exact"] else " (outside the contract: 2 sigma sweeps)")
                     + f": {v['instructions_per_step']:,.0f} instructions per step "
                     f"({pj['per_call'] / v['instructions_per_step']:.2f}x fewer than Pinocchio's J_g), "
                     f"{common.fmt_ns(v['ns'])} median.")
    return L + [""]


def section_target() -> list[str]:
    L = ["<!-- BEGIN embedded target section: included verbatim from target/BENCHMARKS-target.md "
         "by bench/run_all.py; edit that file, not this block -->"]
    if TARGET_MD.exists():
        L.append(TARGET_MD.read_text().rstrip("\n"))
    else:
        L += ["## Embedded target", "", "(target/BENCHMARKS-target.md not present yet)"]
    L.append("<!-- END embedded target section -->")
    return L + [""]


def _nlp_rows(data) -> list[str] | None:
    if isinstance(data, dict):
        for key in ("runs", "results", "solves", "problems"):
            if isinstance(data.get(key), list):
                return _nlp_rows(data[key])
        if all(not isinstance(v, (dict, list)) for v in data.values()):
            return _table(["entry", "value"], [[k, _g(v) if isinstance(v, float) else v] for k, v in data.items()])
        if all(isinstance(v, dict) for v in data.values()):
            keys = sorted({k for v in data.values() for k in v if not isinstance(v[k], (dict, list))})
            return _table(["name"] + keys, [[name] + [_g(v.get(k)) if isinstance(v.get(k), float) else v.get(k, "")
                                                    for k in keys] for name, v in data.items()])
    if isinstance(data, list) and data and all(isinstance(r, dict) for r in data):
        keys = []
        for r in data:
            keys += [k for k in r if k not in keys and not isinstance(r[k], (dict, list))]
        return _table(keys, [[_g(r.get(k)) if isinstance(r.get(k), float) else r.get(k, "") for k in keys] for r in data])
    return None


def section_nlp() -> list[str]:
    L = ["<!-- BEGIN NLP section: generated by bench/run_all.py from bench/nlp_times.json -->",
         "## NLP solve times", ""]
    if NLP_JSON.exists():
        try:
            data = json.loads(NLP_JSON.read_text())
        except json.JSONDecodeError as e:
            L.append(f"bench/nlp_times.json is not valid JSON: {e}")
        else:
            rows = _nlp_rows(data)
            L += [f"From `bench/nlp_times.json` (written by the NLP benchmarks).", ""]
            L += rows if rows else ["```json", json.dumps(data, indent=2, sort_keys=True), "```"]
    else:
        L.append("(bench/nlp_times.json not present yet)")
    L += ["", "<!-- END NLP section -->"]
    return L + [""]


def render(results: dict) -> str:
    mi = results["machine"]
    c, cg, sc, opts = results["compare"], results["callgrind"], results["scaling"], results["options"]
    L = ["# symgen benchmarks", "",
         "Written by `bench/run_all.py` (`make bench`); do not edit by hand (the embedded-target "
         "and NLP sections are included from their own files). Speed is measured here, not "
         "asserted in tests.", "",
         "Regenerate: `.venv/bin/python bench/run_all.py` (or `make bench`); single parts: "
         "`bench/bench_compare.py`, `bench/callgrind.py`, `bench/bench_scaling.py`, "
         "`bench/bench_options.py [--random 12]`, `bench/bench_lean.py`.", "",
         "## Machine", ""]
    L += _table(["", ""], [["CPU", mi["cpu"]], ["nproc", mi["nproc"]], ["kernel", mi["kernel"]],
                           ["C compiler", mi["cc"]], ["C++ compiler", mi["cxx"]], ["Python", mi["python"]],
                           ["CasADi", mi["casadi"]], ["numpy", mi["numpy"]], ["Pinocchio", mi["pinocchio"]],
                           ["valgrind", mi["valgrind"]], ["OpenBLAS env", mi.get("openblas_env", "?")]])
    L += ["", "Wall times are medians on a shared 2-core machine: expect tens of percent of noise "
          "between runs; the callgrind counts are exact and repeatable.", ""]
    L += section_goals(c, cg, sc)
    L += section_findings(c, cg, opts, results.get("lean"))
    L += section_compare(c) + section_callgrind(cg) + section_scaling(sc) + section_options(opts)
    L += section_lean(results.get("lean"), cg)
    L += section_target() + section_nlp()
    return "\n".join(L).rstrip("\n") + "\n"


def run(quick: bool = False) -> dict:
    t0 = time.perf_counter()
    res = {"machine": common.machine_info()}
    res["compare"] = bench_compare.run("xu2008", quick=quick)
    res["callgrind"] = callgrind.run("xu2008", quick=quick)
    res["scaling"] = bench_scaling.run((3, 6) if quick else (3, 6, 9, 12), quick=quick, make_plot=not quick)
    opts = [bench_options.run("xu2008", quick=quick)]
    if not quick:
        opts.append(bench_options.run(None, random_n=12))
    res["options"] = opts
    res["lean"] = bench_lean.run("xu2008", quick=quick)
    if not quick:
        import bench_nlp

        bench_nlp.main()  # writes bench/nlp_times.json, rendered in the NLP section
    res["elapsed_s"] = time.perf_counter() - t0
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="tiny configuration (for the smoke test)")
    ap.add_argument("--out", type=Path, default=OUT_MD, help="Markdown output (default BENCHMARKS.md)")
    ap.add_argument("--from-json", type=Path, help="re-render from saved results instead of running")
    a = ap.parse_args(argv)
    if a.from_json:
        res = json.loads(a.from_json.read_text())
    else:
        res = run(a.quick)
        common.BUILD.mkdir(parents=True, exist_ok=True)
        (common.BUILD / ("results-quick.json" if a.quick else "results.json")).write_text(
            json.dumps(res, indent=2, sort_keys=True) + "\n")
    a.out.write_text(render(res))
    print(f"bench: wrote {a.out} ({res.get('elapsed_s', 0):.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
