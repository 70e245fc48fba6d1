"""Outputs: the worst runs' scenario files rerun alone with `symgen plan` to the campaign's
numbers, the MuJoCo replay on the true robot shows mass-property errors, the command line."""
from __future__ import annotations

import argparse
import json
import math
import shlex

import pytest

from symgen.campaign import cli, load_config, run_campaign
from symgen.planning.backends import run as run_backend
from symgen.planning.output import summarize
from symgen.planning.scenario import load_scenario

from conftest import DISPERSED, rows, write_config


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = write_config(tmp_path_factory.mktemp("cfg"), runs=30, seed=11)
    out = tmp_path_factory.mktemp("run") / "out"
    return path, out, run_campaign(load_config(path), out, workers=0, progress=False)


def test_summary_and_files(small):
    _path, out, s = small
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["runs_requested"] == on_disk["runs_completed"] == 30
    assert sum(on_disk["status_counts"].values()) == 30
    r = rows(out / "runs.parquet")
    for metric in on_disk["quantiles"]:
        assert metric in r                    # the same names in runs.parquet and summary.json
    for name in ("hist_base_disturbance.png", "hist_ee_error.png", "success_vs_parameters.png"):
        assert (out / "figures" / name).stat().st_size > 1000


def test_worst_runs_rerun_alone(small):
    _path, out, s = small
    r = rows(out / "runs.parquet")
    assert s["worst_runs"]
    kinds = {}
    for w in s["worst_runs"]:
        kinds.setdefault(w["why"], w)          # one of each kind: failed, largest EE error, ...
    for w in kinds.values():
        sc = load_scenario(w["scenario"])
        gen = None
        words = shlex.split(w["rerun"])   # the command as a shell reads it
        if "--generated-dir" in words:
            gen = words[words.index("--generated-dir") + 1]
        plan = summarize(sc, run_backend(sc, "c", generated_dir=gen), "c")
        i = w["index"]
        assert plan["status"] == r["status"][i]
        for key in ("steps", "ee_final_position_error_m", "base_final_attitude_error_deg", "max_joint_rate_deg_s"):
            assert math.isclose(plan[key], r[key][i], rel_tol=1e-6, abs_tol=1e-9), (key, plan[key], r[key][i])


def test_run_files_of_any_run_rerun_alone(small, capsys):
    """--run-files N,M writes the scenario files of any runs of the folder (not only the
    worst) and prints their rerun commands, which plan the runs' rows again; the same again
    is a no-op. Refused before anything is written, one line: a run the folder does not hold,
    another seed, a file the user changed there. Nothing runs."""
    path, out, s = small
    worst = {w["index"] for w in s["worst_runs"]}
    r = rows(out / "runs.parquet")
    # runs that are not among the worst, one with a payload model (--generated-dir), one without
    pick = [next(i for i in range(30) if i not in worst and r["payload.planner_mass_kg"][i] > 0),
            next(i for i in range(30) if i not in worst and r["payload.planner_mass_kg"][i] == 0)]
    parts = sorted(p.name for p in (out / "parts").iterdir())
    args = ["--config", str(path), "--out", str(out), "--run-files", ",".join(map(str, pick))]
    assert _cli(args) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split(":")[0] for ln in lines] == [f"run {i}" for i in pick], lines
    assert ("--generated-dir" in lines[0]) and ("--generated-dir" not in lines[1]), lines
    for i, line in zip(pick, lines):
        words = shlex.split(line.split(": ", 1)[1])
        assert words[:2] == ["symgen", "plan"]
        assert words[words.index("--scenario") + 1] == str(out / "run-files" / f"run-{i:07d}" / "scenario.toml")
        sc = load_scenario(words[words.index("--scenario") + 1])
        gen = words[words.index("--generated-dir") + 1] if "--generated-dir" in words else None
        plan = summarize(sc, run_backend(sc, "c", generated_dir=gen), "c")
        assert plan["status"] == r["status"][i]
        for key in ("steps", "ee_final_position_error_m", "base_final_attitude_error_deg", "max_joint_rate_deg_s"):
            assert math.isclose(plan[key], r[key][i], rel_tol=1e-6, abs_tol=1e-9), (key, plan[key], r[key][i])
    assert sorted(p.name for p in (out / "parts").iterdir()) == parts     # nothing ran
    assert _cli(args) == 0 and capsys.readouterr().out.splitlines() == lines
    before = {p: p.read_bytes() for p in (out / "run-files").rglob("*") if p.is_file()}

    def refused(argv, why):
        assert _cli(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and why in err and "Traceback" not in err, err
        assert {p: p.read_bytes() for p in (out / "run-files").rglob("*") if p.is_file()} == before

    refused(args[:-1] + [f"{pick[1]},30"], "--run-files: run 30 is not in")
    refused(args + ["--seed", "12"], "another seed")
    edited = out / "run-files" / f"run-{pick[0]:07d}" / "scenario.toml"
    edited.write_text(edited.read_text() + "# mine\n")
    before[edited] = edited.read_bytes()
    new = next(i for i in range(30) if i not in pick)
    refused(args[:-1] + [f"{new},{pick[0]}"], "changed since the campaign wrote it")
    assert not (out / "run-files" / f"run-{new:07d}").exists()   # checked before any run's files were written
    with pytest.raises(SystemExit):
        _cli(args[:-1] + ["3,x"])


def test_replay_shows_mass_property_errors(tmp_path):
    body = """
[replay]
enabled = true
physics_dt = 0.002

[dispersion.mass_error]
mass_rel = { dist = "uniform", low = -0.2, high = 0.2 }
inertia_rel = { dist = "uniform", low = -0.2, high = 0.2 }
"""
    exact = run_campaign(load_config(write_config(tmp_path / "a", "[replay]\nenabled = true\nphysics_dt = 0.002\n", runs=2)),
                         tmp_path / "exact", workers=0, progress=False, figures=False)
    wrong = run_campaign(load_config(write_config(tmp_path / "b", body, runs=2)), tmp_path / "wrong",
                         workers=0, progress=False, figures=True)
    key = "replay.max_base_attitude_diff_deg"
    a, b = rows(tmp_path / "exact" / "runs.parquet")[key], rows(tmp_path / "wrong" / "runs.parquet")[key]
    assert all(x is not None for x in a + b)
    # same planned paths (mass errors change only the true robot); physics differs more
    assert rows(tmp_path / "exact" / "runs.parquet")["ee_final_position_error_m"] == \
        rows(tmp_path / "wrong" / "runs.parquet")["ee_final_position_error_m"]
    assert max(b) > 3 * max(a), (a, b)
    assert key in wrong["quantiles"]


def _cli(argv) -> int:
    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    return cli.run(p.parse_args(argv))


def test_cli(tmp_path, capsys):
    path = write_config(tmp_path / "cfg", DISPERSED, runs=100)
    assert _cli(["--config", str(path), "--out", str(tmp_path / "o"), "--runs", "6", "--workers", "0",
                 "--no-figures"]) == 0
    out = capsys.readouterr().out
    assert "6 of 6 runs" in out
    assert _cli(["--config", str(tmp_path / "missing.toml"), "--out", str(tmp_path / "p")]) == 2
    assert "does not exist" in capsys.readouterr().err
    (tmp_path / "f").write_text("x")
    assert _cli(["--config", str(path), "--out", str(tmp_path / "f"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file" in err
    assert _cli(["--config", str(path), "--out", str(tmp_path / "q"), "--runs", "0"]) == 2
