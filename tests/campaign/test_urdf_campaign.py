"""A campaign on the user's URDF robot: without a payload or mass errors (which edit a
serial TOML chain's links) any one-end-effector robot runs, here a URDF arm with a
prismatic and a continuous joint (tests/data/urdf/arm7_slide.urdf); its worst runs rerun
alone with `symgen plan` to the campaign's numbers; with a [payload] it is one line on the
payload field, before any run."""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import pytest

from symgen.campaign import cli
from symgen.planning.backends import run as run_backend
from symgen.planning.output import summarize
from symgen.planning.scenario import load_scenario

from conftest import rows

URDF = Path(__file__).resolve().parents[1] / "data" / "urdf" / "arm7_slide.urdf"
SCENARIO = """
name = "arm7-pose"
robot = "{robot}"
mode = 2
[initial]
theta_deg = [10.0, 20.0, 0.05, -30.0, 15.0, 20.0, 5.0]
base_euler_zyx_deg = [0.0, 0.0, 0.0]
[target]
position_displacement = [0.01, -0.01, 0.01]
[timing]
t_f = 4.0
t_s = 1.0
dt = 0.01
[solver]
damping = "adaptive"
lambda_max = 0.05
epsilon = 1e-3
"""
CONFIG = """
name = "arm7"
scenario = "arm7.toml"
runs = 6
seed = 4
[dispersion.initial]
theta_deg = {{ dist = "uniform", low = [-2.0, -2.0, -0.005, -2.0, -2.0, -2.0, -2.0], high = [2.0, 2.0, 0.005, 2.0, 2.0, 2.0, 2.0] }}   # j3_slide in m
[dispersion.target]
position_m = {{ shape = "ball", radius = 0.01 }}
{extra}
"""


def _cli(argv) -> int:
    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    return cli.run(p.parse_args(argv))


def test_a_campaign_on_a_urdf_robot(tmp_path, capsys):
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra=""))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]) == 0, \
        capsys.readouterr().err
    r = rows(out / "runs.parquet")
    assert r["index"] == list(range(6)) and set(r["status"]) <= {"OK", "RATE_LIMIT", "JOINT_LIMIT"}
    assert r["status"].count("OK") >= 3, (r["status"], r["reason"])
    assert all(np.isfinite(r["ee_final_position_error_m"][i]) for i in range(6) if r["status"][i] == "OK")
    s = json.loads((out / "summary.json").read_text())
    for w in s["worst_runs"][:2]:
        sc = load_scenario(w["scenario"])
        assert sc.robot.source == str(URDF) or Path(sc.robot.source).resolve() == URDF.resolve()
        plan = summarize(sc, run_backend(sc, "c"), "c")
        i = w["index"]
        assert plan["status"] == r["status"][i]
        assert math.isclose(plan["ee_final_position_error_m"], r["ee_final_position_error_m"][i],
                            rel_tol=1e-6, abs_tol=1e-12)


def test_a_payload_on_a_urdf_robot_is_one_line(tmp_path, capsys):
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra="[payload]\nmass = 1.0\n"))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "payload" in err and "URDF" in err, err
    assert not out.exists()


def test_a_stopped_runs_reason_names_the_joint(tmp_path, capsys):
    """runs.parquet's reason for a RATE_LIMIT / JOINT_LIMIT stop names the joint and the
    amount, as symgen plan does (it said only the status and the time)."""
    fast = SCENARIO.replace("[0.01, -0.01, 0.01]", "[0.1, -0.1, 0.1]").replace("t_f = 4.0", "t_f = 1.0") \
        .replace("t_s = 1.0", "t_s = 0.25")
    (tmp_path / "arm7.toml").write_text(fast.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra=""))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]) == 0
    capsys.readouterr()
    r = rows(out / "runs.parquet")
    stopped = [i for i, s in enumerate(r["status"]) if s in ("RATE_LIMIT", "JOINT_LIMIT")]
    assert stopped, r["status"]
    for i in stopped:
        assert "beyond its" in r["reason"][i] and "(j" in r["reason"][i], r["reason"][i]


def test_worst_runs_keep_the_scenarios_choice_of_end_effector(tmp_path, capsys):
    """A base scenario that chooses an end effector (`end_effectors = ["finger"]` of
    small_tree.urdf, whose own first one is "fore"): the worst runs' scenario files name it
    too, so their rerun plans the same end effector (they planned the robot file's first:
    1.41 deg in the campaign, 79 deg in a rerun, in an audit)."""
    tree = URDF.parent / "small_tree.urdf"
    (tmp_path / "tree.toml").write_text(
        f'name = "tree"\nrobot = "{tree}"\nend_effectors = ["finger"]\nmode = 2\n'
        "[initial]\ntheta_deg = [10.0, 20.0, 0.05]\n[target]\nposition_displacement = [0.0, 0.0, -0.01]\n"
        "[timing]\nt_f = 0.5\nt_s = 0.1\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.05\nepsilon = 1e-3\n')
    cfg = tmp_path / "c.toml"
    cfg.write_text('name = "tree"\nscenario = "tree.toml"\nruns = 4\nseed = 2\n[dispersion.target]\n'
                   'position_m = { shape = "ball", radius = 0.005 }\n')
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]) == 0, \
        capsys.readouterr().err
    capsys.readouterr()
    r = rows(out / "runs.parquet")
    s = json.loads((out / "summary.json").read_text())
    assert s["worst_runs"]
    for w in s["worst_runs"]:
        sc = load_scenario(w["scenario"])
        assert sc.robot.end_effectors == ["finger"]
        plan = summarize(sc, run_backend(sc, "c"), "c")
        assert math.isclose(plan["ee_final_position_error_m"], r["ee_final_position_error_m"][w["index"]],
                            rel_tol=1e-6, abs_tol=1e-12)


def test_one_number_for_joints_of_two_units_is_one_line(tmp_path, capsys):
    """theta_deg = { low = -2.0, high = 2.0 } on a robot with a prismatic joint drew +-2 m for
    it (every run then failed RANGE at its start): one line asking for a list per joint."""
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    text = CONFIG.format(extra="")
    start = text.index("theta_deg = ")
    text = text[:start] + 'theta_deg = { dist = "uniform", low = -2.0, high = 2.0 }\n' + text[text.index("[dispersion.target]"):]
    cfg.write_text(text)
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "dispersion.initial.theta_deg" in err and "j3_slide" in err, err
    assert not (tmp_path / "o").exists()


def test_payload_and_mass_errors_on_a_urdf_robot_are_a_line_each(tmp_path, capsys):
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra="[payload]\nmass = 1.0\n[replay]\nenabled = true\n"
                                       "[dispersion.mass_error]\nmass_rel = { dist = \"uniform\", low = -0.1, high = 0.1 }\n"))
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and ": payload: " in err and ": dispersion.mass_error: " in err, err


@pytest.mark.parametrize("extra,field", [
    ("[payload]\nmass = 1.0\n", "payload"),
    ("[replay]\nenabled = true\n[dispersion.mass_error]\nmass_rel = { dist = \"uniform\", low = -0.1, high = 0.1 }\n",
     "dispersion.mass_error"),
])
def test_payload_or_mass_errors_on_a_toml_base_with_urdf_arms_are_one_line(tmp_path, capsys, extra, field):
    """An audit: on a TOML base carrying [[arm]] URDFs (a .toml file without [[link]]
    tables), a payload or mass errors passed the check and every run was EXCEPTION
    (KeyError: 'link'), exit 0, with worst runs listed and no folder for them. It is the
    URDF robot's one line, nothing written."""
    robot = tmp_path / "servicer.toml"
    robot.write_text('name = "servicer"\n[base]\nmass = 500.0\ninertia = { ixx = 50.0, iyy = 55.0, izz = 60.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }\n'
                     f'\n[[arm]]\nurdf = "{URDF}"\nmount = {{ xyz = [0.8, 0.0, 0.5], rpy = [0.0, 0.0, 0.0] }}\n'
                     'end_effector = "tool"\nprefix = "a_"\n')
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=robot))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra=extra))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f": {field}: " in err and "[[arm]] URDF arms" in err, err
    assert "Traceback" not in err and not out.exists(), err
