"""The benchmark scripts (bench/) in tiny configurations, so that they do not rot.

No timing assertions: speed is measured by `make bench` (bench/run_all.py), not tested.
The Pinocchio C++ program is not compiled here (about a minute): SYMGEN_BENCH_PINOCCHIO=0.
"""
from __future__ import annotations

import importlib
import io
import json
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "bench"


@pytest.fixture
def bench(tmp_path, monkeypatch):
    """The bench modules with their build folder in tmp_path and Pinocchio C++ disabled."""
    monkeypatch.setenv("SYMGEN_BENCH_PINOCCHIO", "0")
    monkeypatch.syspath_prepend(str(BENCH))
    mods = {}
    for name in ("common", "clib", "pinocchio_cpp", "callgrind", "bench_compare", "bench_options", "bench_scaling",
                 "run_all"):
        mods[name] = importlib.import_module(name)
    monkeypatch.setattr(mods["common"], "BUILD", tmp_path / "build")
    return mods


def test_compare_quick(bench):
    res = bench["bench_compare"].run("paper-4.1", quick=True)
    m = res["median_ns"]
    for key in ("jg/c", "jg/numpy", "jg/casadi_call", "jg/casadi_buffer", "terms/c", "terms/casadi_buffer",
                "step/c", "step/c_binding", "step/python"):
        assert m[key] > 0
    assert res["jg_max_abs_diff_vs_c"]["numpy"] < 1e-9
    assert res["step_restarts"] == 0  # 50 steps of a 2000-step path
    assert res["step_c_vs_backend_max_abs_diff"] <= 1e-12  # the timed loop runs the backend's planner
    assert any("Pinocchio C++ skipped" in s for s in res["notes"])


def test_options_quick(bench):
    res = bench["bench_options"].run(None, random_n=2, quick=True)
    v = res["variants"]
    assert set(v) == {"baseline", "no_cse", "cse_outputs"}
    assert all(x["max_rel_diff"] < 1e-12 and x["ns"] > 0 for x in v.values())


def test_latency_floor_quick(bench):
    """bench/latency_floor.py builds its driver for each build and times every part (no timing
    assertion: only that each part ran and was timed); the section renders from it."""
    bench["latency_floor"] = importlib.import_module("latency_floor")
    res = bench["latency_floor"].run(quick=True)
    assert res["scenario"] == "paper-4.1" and "package" in res["best_ns"] and "strongest" in res["best_ns"]
    for label, parts in res["best_ns"].items():
        assert set(parts) == {"terms", "dls", "core", "step"} and all(0 < v < 1e7 for v in parts.values()), label
        assert label in res["flags"]
    text = "\n".join(bench["run_all"].section_latency(res, {"median_ns": {}}))
    assert "data-dependent core" in text and "| package |" in text


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_scaling_and_callgrind_quick(bench):
    res = bench["bench_scaling"].run((2,), quick=True, make_plot=False)
    row = res["rows"][0]
    assert row["n"] == 2 and row["expr_c_bytes"] > 0 and row["jg_c_instructions"] > 0
    assert row["step_instructions"] > row["step_expr_instructions"] > 0
    assert row["step_restarts"] == 0


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_callgrind_counts_a_robot_with_two_end_effectors(bench):
    """The callgrind driver is compiled with every build size of the library (the manifest's
    SYMGEN_MAX_EE, SYMGEN_MAX_M too), so it reads a dual-arm planner's config (it refused it as
    a bad init file when only SYMGEN_MAX_N was passed)."""
    from symgen.planning.scenario import load_scenario

    sc = load_scenario("dualarm-dual-pose")
    lib = bench["clib"].build(bench["common"].model_dir(sc.robot.name), "callgrind-dualarm")
    assert {d.partition("=")[0] for d in lib.defines} >= {"SYMGEN_MAX_N", "SYMGEN_MAX_EE", "SYMGEN_MAX_M"}
    res = bench["callgrind"].count_step(lib, sc, 3)
    assert res["calls"] == 3 and res["per_step"] > 1000


def test_render(bench, tmp_path, monkeypatch):
    """BENCHMARKS.md from a small fake result set: sections, goals, verbatim includes."""
    ra = bench["run_all"]
    target = tmp_path / "BENCHMARKS-target.md"
    target.write_text("## Embedded target\n\nverbatim line 42\n")
    nlp = tmp_path / "nlp_times.json"
    nlp.write_text(json.dumps({"runs": [{"name": "paper-4.1", "solve_s": 1.5, "iterations": 30}]}))
    monkeypatch.setattr(ra, "TARGET_MD", target)
    monkeypatch.setattr(ra, "NLP_JSON", nlp)
    med = {"jg/c": 600.0, "jg/pinocchio_library": 1800.0, "jg/pinocchio_header_only_1pass": 1200.0,
           "step/c": 3000.0, "step/python": 1e5, "step/c_binding": 2e4, "jg/numpy": 2e6,
           "jg/casadi_call": 9e4, "jg/casadi_buffer": 1.5e4}
    res = {
        "machine": bench["common"].machine_info(),
        "compare": {"robot": "xu2008", "n": 6, "K": 4, "rounds": 1, "median_ns": med,
                    "range_ns": {k: (v, v) for k, v in med.items()},
                    "jg_max_abs_diff_vs_c": {"numpy": 1e-15}, "notes": [],
                    "scenario": {"scenario": "paper-4.1", "mode": 1, "damping": "constant",
                                 "integrator": "euler", "steps": 2000}},
        "callgrind": {"robot": "xu2008", "scenario": {"scenario": "paper-4.1"},
                      "step_c": {"per_step": 21000.0, "calls": 20, "inclusive_per_step": {"xu2008_step": 5800.0}},
                      "jg_c": {"per_call": 5900.0, "calls": 4},
                      "jg_pinocchio": {"header_only": {"jg": {"per_call": 19000.0, "calls": 12},
                                                       "jg_1pass": {"per_call": 15000.0, "calls": 12}}}},
        "scaling": {"seed": 1, "rows": [{"n": 6, "generate_double_s": 1.0, "generate_float_s": 1.0,
                                         "generate_total_s": 2.0, "expr_c_bytes": 600000, "expr_c_lines": 30000,
                                         "compile_expr_s": 5.0, "step_n_instructions": 4000}]},
        "options": [{"robot": "xu2008", "n": 6, "variants": {
            "baseline": {"casadi_instructions": 2783, "c_bytes": 60000, "compile_s": 1.0, "ns": 600.0,
                         "x86_instructions": 6000.0}}}],
    }
    text = ra.render(res)
    assert "Earlier measurements" in text and "lean_step.c" in text
    assert "0.40x" in text  # the strongest Pinocchio J_g (1200 ns) / the C step (3000 ns)
    assert "0.71x" in text  # the same in instructions (15000 / 21000)
    assert "verbatim line 42" in text and "<!-- END embedded target section -->" in text
    assert "paper-4.1" in text and "solve_s" in text
    assert "**not met**" in text and "**met**" in text
    target.unlink()
    nlp.unlink()
    text = ra.render(res)
    assert "target/BENCHMARKS-target.md not present yet" in text
    assert "bench/nlp_times.json not present yet" in text


def test_modules_importable_as_scripts():
    """Each script keeps a main() for `python bench/<script>.py`."""
    sys.path.insert(0, str(BENCH))
    try:
        for name in ("bench_compare", "bench_options", "bench_scaling", "callgrind", "latency_floor", "run_all"):
            assert callable(importlib.import_module(name).main)
    finally:
        sys.path.remove(str(BENCH))


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("terminal", [True, False])
def test_run_all_shows_progress_per_benchmark_on_a_terminal_only(bench, monkeypatch, terminal):
    """make bench: one bar step per benchmark, naming the one running; nothing off a terminal.
    The stages are stubbed (the real ones are the other tests here); run() is the real loop."""
    from symgen import progress

    ra = bench["run_all"]
    ran = []
    stub = [(f"stage{i}", (lambda i=i: ran.append(i) or {"i": i})) for i in range(3)]
    monkeypatch.setattr(ra, "stages", lambda quick: stub)
    monkeypatch.delenv(progress.NO_PROGRESS, raising=False)
    err = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    saved = []
    res = ra.run(quick=True, save=lambda r: saved.append(dict(r)))
    assert ran == [0, 1, 2] and [res[f"stage{i}"] for i in range(3)] == [{"i": i} for i in range(3)]
    assert len(saved) == 3 and "stage0" in saved[0] and "stage2" not in saved[1]
    text = err.getvalue()
    if terminal:
        assert "bench" in text and "3/3" in text and "running=stage2" in text, text
    else:
        assert text == ""


def test_run_all_stages_cover_every_section(bench):
    """The stage table holds every result the Markdown renders (quick: without the NLP)."""
    keys = [k for k, _ in bench["run_all"].stages(False)]
    assert keys == ["compare", "callgrind", "bound", "latency", "scaling", "flags", "trees", "options", "nlp"]
    assert [k for k, _ in bench["run_all"].stages(True)] == keys[:-1]
