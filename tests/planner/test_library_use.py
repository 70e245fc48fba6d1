"""symgen from a user's own Python pipeline (multiprocessing, Dask, their own variants of a
robot): its errors reach the parent process (an input error raised in a multiprocessing
worker could be pickled but not unpickled, and Pool.map hung for good), a Scenario pickles
(its Model held CasADi SX expressions), and a Robot changed in Python plans with its own
model on the C backend (the model cache keyed on the robot file's sha256, which a changed
Robot keeps: the C run was the unchanged robot's, 0.36 rad from the Python backend's)."""
from __future__ import annotations

import dataclasses
import multiprocessing as mp
import pickle

import numpy as np
import pytest

import symgen
from symgen.cbind.library import CError
from symgen.cbind.planner import ConfigError
from symgen.errors import OutputPathError
from symgen.planning import backends
from symgen.planning.scenario import ScenarioError, load_scenario
from symgen.robot import RobotError
from symgen.runlog import RunLogError


class _Lib:
    statuses = {"SYMGEN_ERR_RANGE": 3}


@pytest.mark.parametrize("err", [
    RobotError("f.toml", [("base", "missing field"), ("link", "missing field")]),
    ScenarioError("s.toml", [("timing.dt", "must be > 0")]),
    RunLogError("r.npz", "meta.robot_sha256", "changed"),
    OutputPathError("--out", "/x", "is a file, not a folder"),
    CError("symgen_planner_init failed", 3, "SYMGEN_ERR_RANGE"),
    ConfigError(_Lib(), "dt", "SYMGEN_ERR_RANGE", "must be > 0"),
])
def test_errors_pickle_with_their_state(err):
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err) and str(back) == str(err) and back.__dict__ == err.__dict__


def _load(name):
    return symgen.load_robot(name).name


def test_an_input_error_in_a_worker_process_reaches_the_parent(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n')
    with mp.get_context("spawn").Pool(1) as pool:
        res = pool.map_async(_load, ["xu2008", str(bad)])
        with pytest.raises(RobotError) as e:
            res.get(timeout=120)   # hung for good before
    assert "missing field" in str(e.value)


def test_a_scenario_pickles_and_plans_the_same():
    sc = load_scenario("paper-4.2")
    back = pickle.loads(pickle.dumps(sc))
    a, b = backends.run(sc, "python"), backends.run(back, "python")
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_a_robot_changed_in_python_plans_with_its_own_model(monkeypatch, tmp_path):
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    sc = load_scenario("paper-4.1")
    r = sc.robot
    light = dataclasses.replace(r, base=dataclasses.replace(r.base, mass=r.base.mass * 0.25))
    assert light.sha256 == r.sha256 and light.content_sha256() != r.content_sha256()
    sc2 = dataclasses.replace(sc, robot=light, model=symgen.build(light))
    py, c, c0 = backends.run(sc2, "python"), backends.run(sc2, "c"), backends.run(sc, "c")
    assert np.abs(py["theta"] - c["theta"]).max() < 1e-12
    assert np.abs(c["theta"] - c0["theta"]).max() > 1e-3   # not the unchanged robot's run


def test_figures_and_animations_leave_the_users_matplotlib_backend(tmp_path):
    """The figure writers called matplotlib.use("Agg"): a notebook's inline backend was
    switched for the whole session. They draw on pyplot-free Figures now (symgen.plotting)."""
    import subprocess
    import sys

    pytest.importorskip("matplotlib")
    code = f"""
import sys, matplotlib
matplotlib.use("svg")
from symgen import animate
from symgen.planning import backends
from symgen.planning.figures import write_figures
from symgen.planning.scenario import load_scenario
sc = load_scenario("paper-4.2")
log = backends.run(sc, "python")
written = write_figures({str(tmp_path)!r}, sc, log)
animate.write_animation({str(tmp_path / 'a.gif')!r}, sc, log, frames=3, dpi=30)
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules, len(written))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["svg", "False", "4"], out.stdout
    assert (tmp_path / "a.gif").read_bytes()[:6] == b"GIF89a"


def test_robots_compare_and_hash_by_value():
    """Robot == Robot raised (the dataclass compared its arrays with ==), and a Robot could
    not be a dict key or an lru_cache argument."""
    r1, r2 = symgen.load_robot("xu2008"), symgen.load_robot("xu2008")
    assert r1 == r2 and r2 in [r1] and {r1: 1}[r2] == 1
    assert r1 != dataclasses.replace(r1, base=dataclasses.replace(r1.base, mass=2.0))


def test_a_long_runs_log_takes_about_its_estimate():
    """The C backend's run log was a Python list of small arrays per step: 5x its data (2.3 GB
    for 1e6 steps against the 0.43 GB the step limit's message estimated). Its arrays are
    allocated once now; the memory traced while it runs stays within 1.5x the estimate."""
    import re
    import tracemalloc

    from symgen.planning.scenario import SCENARIOS_DIR, parse_scenario_text, run_log_bytes

    text = re.sub(r"(?m)^dt\s*=.*$", "dt = 0.001", (SCENARIOS_DIR / "paper-4.1.toml").read_text())
    sc = parse_scenario_text(text, str(SCENARIOS_DIR / "paper-4.1.toml"), SCENARIOS_DIR)
    backends.run(sc, "c")   # the library built and loaded outside the measurement
    tracemalloc.start()
    try:
        log = backends.run(sc, "c")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert len(log["t"]) == sc.steps + 1 == 20001
    data = sum(a.nbytes for a in log.values())
    assert data <= run_log_bytes(sc.steps, sc.robot)
    assert peak < 1.5 * run_log_bytes(sc.steps, sc.robot), (peak, data)
