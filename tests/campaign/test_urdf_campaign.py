"""A campaign on the user's URDF robot: any one-end-effector robot runs, here a URDF arm with
a prismatic and a continuous joint (tests/data/urdf/arm7_slide.urdf), also with a payload
and mass errors, and mounted on a TOML base by [[arm]]; its worst runs rerun alone with
`symgen plan` to the campaign's numbers."""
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


ARMS_BASE = """name = "servicer"
[base]
mass = 300.0
inertia = {{ ixx = 40.0, iyy = 45.0, izz = 50.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }}

[[arm]]
urdf = "{urdf}"
mount = {{ xyz = [0.0, 0.0, 0.0], rpy = [0.0, 0.0, 0.0] }}
end_effector = "tool"
prefix = "a_"
"""


@pytest.mark.parametrize("robot", ["urdf", "arms"])
def test_payload_and_mass_errors_on_a_urdf_robot(tmp_path, capsys, robot):
    """A payload and mass errors on a URDF robot, and on a TOML base carrying it by [[arm]]
    (refused until an audit found the [[arm]] robot's runs all EXCEPTION, KeyError 'link'):
    every run plans and replays its variant, and a worst run's folder (its robot.toml:
    symgen.robot_toml) plans that run's row again. The variants' numbers against an
    independent reference: tests/campaign/test_models.py."""
    pytest.importorskip("mujoco")
    if robot == "arms":
        (tmp_path / "servicer.toml").write_text(ARMS_BASE.format(urdf=URDF))
        path = tmp_path / "servicer.toml"
    else:
        path = URDF
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=path))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra="[payload]\nmass = 2.0\ncom = [0.0, 0.0, 0.05]\nmass_quantum = 0.1\n"
                                       "[replay]\nenabled = true\n[dispersion.payload]\n"
                                       "mass_rel = { dist = \"uniform\", low = -0.2, high = 0.2 }\n"
                                       "[dispersion.mass_error]\n"
                                       "mass_rel = { dist = \"uniform\", low = -0.05, high = 0.05 }\n"))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0", "--no-figures"]) == 0, \
        capsys.readouterr().err
    r = rows(out / "runs.parquet")
    assert r["status"].count("OK") >= 4, (r["status"], r["reason"])
    assert len({round(m, 9) for m in r["payload.planner_mass_kg"]}) > 1            # the draws reach the planner
    assert len(r["mass_error.mass_rel[7]"]) == 6                                    # the base and 7 links
    assert all(np.isfinite(x) for x, s in zip(r["replay.max_base_attitude_diff_deg"], r["status"]) if s == "OK")
    s = json.loads((out / "summary.json").read_text())
    for w in s["worst_runs"][:2]:
        sc = load_scenario(w["scenario"])
        i = w["index"]
        assert Path(sc.robot.source).name == "robot.toml" and sc.robot.joint_names[0] == ("a_" if robot == "arms" else "") + "j1"
        assert sc.robot.total_mass == pytest.approx(load_scenario(str(tmp_path / "arm7.toml")).robot.total_mass
                                                    + r["payload.planner_mass_kg"][i], rel=1e-12)
        plan = summarize(sc, run_backend(sc, "c"), "c")
        assert plan["status"] == r["status"][i]
        assert math.isclose(plan["ee_final_position_error_m"], r["ee_final_position_error_m"][i],
                            rel_tol=1e-6, abs_tol=1e-12)


def test_a_truncnormal_is_checked_where_its_draws_can_be(tmp_path, capsys):
    """A re-audit: a truncnormal payload draw with bounds 150 std out ("effectively
    unbounded") was refused at its bound (-3 kg, a massless end body), though no run would
    draw it; within 8 std of its mean the check makes no such robot, so the campaign runs.
    The same distribution with its mean there is refused."""
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    far = "[payload]\nmass = 0.0\n[dispersion.payload]\nmass_kg = {{ dist = \"truncnormal\", mean = {mean}, " \
          "std = 0.02, low = -3.0, high = 3.0 }}\n"
    cfg.write_text(CONFIG.format(extra=far.format(mean=0.1)).replace("runs = 6", "runs = 2"))
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0", "--no-figures"]) == 0, \
        capsys.readouterr().err
    cfg.write_text(CONFIG.format(extra=far.format(mean=-2.0)).replace("runs = 6", "runs = 2"))
    assert _cli(["--config", str(cfg), "--out", str(tmp_path / "o2"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert "dispersion.payload.mass_kg: draws reach a payload of -2.16 kg" in err and not (tmp_path / "o2").exists(), err


@pytest.mark.parametrize("extra,field,why", [
    ("[payload]\nmass = 0.0\n[dispersion.payload]\nmass_kg = { dist = \"uniform\", low = -7.5, high = 0.0 }\n",
     "dispersion.payload.mass_kg", "draws reach a payload of -7.5 kg, which makes no robot: payload of -7.5 kg leaves "
                                   "the end effector's link l7 with mass -6.7 kg"),
    ("[replay]\nenabled = true\n[dispersion.mass_error]\nmass_rel = { dist = \"uniform\", low = 1e98, high = 1e99 }\n",
     "dispersion.mass_error", "at the bounds of its draws the mass errors make no robot: "),
    ("[replay]\nenabled = true\n[dispersion.mass_error]\nmass_rel = { dist = \"uniform\", low = -0.1, "
     "high = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1] }\n",
     "dispersion.mass_error.mass_rel.high", "a list of 8 numbers (one per body: the base, then the robot's 7 links"),
])
def test_variants_that_are_no_robot_are_refused_before_any_run(tmp_path, capsys, extra, field, why):
    """An audit: a payload.mass_kg draw that leaves the end body massless, or mass errors of
    1e99, passed the check and every run was EXCEPTION, exit 0, with a results folder. The
    variants at the bounds of bounded draws are made at the check: one line, nothing written."""
    (tmp_path / "arm7.toml").write_text(SCENARIO.format(robot=URDF))
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(extra=extra))
    out = tmp_path / "o"
    assert _cli(["--config", str(cfg), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f": {field}: " in err and why in err and "Traceback" not in err, err
    assert not out.exists()
