"""NLP solve times: run `symgen optimize`'s three shipped problems and write
bench/nlp_times.json (rendered into BENCHMARKS.md by bench/run_all.py).

    .venv/bin/python bench/bench_nlp.py
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from symgen.nlp.config import load_nlp_scenario
from symgen.nlp.optimize import optimize

SCENARIOS = ["paper-nlp-pose-base", "paper-nlp-min-disturbance", "paper-nlp-track"]
OUT = Path(__file__).resolve().parent / "nlp_times.json"


def run() -> list[dict]:
    rows = []
    for name in SCENARIOS:
        t0 = time.perf_counter()
        res = optimize(load_nlp_scenario(name))
        wall = time.perf_counter() - t0
        nlp = res.summary.get("nlp", {})
        ip = nlp.get("ipopt", {})
        ver = res.summary.get("verification", {})
        rows.append({
            "scenario": name, "problem": nlp.get("problem"), "status": res.status.name,
            "ipopt_status": ip.get("ipopt_status"), "iterations": ip.get("total_iterations"),
            "ipopt_time_s": round(ip.get("total_solve_time_s", float("nan")), 2),
            "optimize_wall_s": round(wall, 2),
            "objective": ip.get("objective"), "constraint_violation": ip.get("constraint_violation"),
            "verified_ee_position_error_m": ver.get("ee_final_position_error_m"),
            "verified_base_max_change_deg": ver.get("base_max_change_deg"),
        })
        print(f"{name}: {rows[-1]['status']} in {wall:.1f} s ({rows[-1]['iterations']} iterations)", flush=True)
    return rows


def main() -> int:
    rows = run()
    OUT.write_text(json.dumps({"runs": rows}, indent=2) + "\n")
    print(f"wrote {OUT}")
    return 0 if all(r["status"] == "OK" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
