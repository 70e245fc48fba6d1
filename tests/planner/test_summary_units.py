"""The summary's joint rates by unit: a robot with revolute and prismatic joints (URDF,
tests/data/urdf/arm7_slide.urdf) has no common maximum of deg/s and m/s, so
max_joint_rate_deg_s is over its revolute joints, max_joint_rate_m_s over its prismatic ones
(null for a robot without), and joint_rate_units names each joint's unit. Checked against the
run log's qdot (SI), converted here, and the trajectory table's header."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from symgen import runlog
from symgen.cli import main

DATA = Path(__file__).resolve().parents[1] / "data"
SCENARIO = """
name = "slide-units"
robot = "{robot}"
mode = 1

[initial]
theta_deg = [10.0, 20.0, 0.05, -30.0, 15.0, 20.0, 5.0]   # j3_slide in m
base_euler_zyx_deg = [0.0, 0.0, 0.0]

[target]
position_displacement = [0.02, -0.03, 0.04]
orientation_euler_zyx_deg = {ori}

[timing]
t_f = 1.0
t_s = 0.25
dt = 0.01

[solver]
damping = "constant"
lambda = 0.01
epsilon = 1e-3
integrator = "euler"
feedback_gain = 0.0
"""


def test_rates_by_unit_on_a_robot_with_a_prismatic_joint(tmp_path, capsys):
    scen = tmp_path / "s.toml"
    robot = DATA / "urdf" / "arm7_slide.urdf"
    scen.write_text(SCENARIO.format(robot=robot, ori=[0.0, 0.0, 0.0]))
    # the start orientation (theta_deg above), turned by a few degrees
    from symgen.planning.scenario import load_scenario
    from symgen.rotations import matrix_to_euler_zyx

    start = np.degrees(matrix_to_euler_zyx(load_scenario(scen).R_e0))
    scen.write_text(SCENARIO.format(robot=robot, ori=[float(x) for x in start + [3.0, -2.0, 4.0]]))
    out = tmp_path / "o"
    rc = main(["plan", "--scenario", str(scen), "--backend", "python", "--out", str(out), "--no-figures"])
    stdout = capsys.readouterr().out
    assert rc == 0, stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["joint_rate_units"] == ["deg/s", "deg/s", "m/s", "deg/s", "deg/s", "deg/s", "deg/s"]
    log = runlog.load(out)
    qdot = np.abs(np.asarray(log.qdot))[:-1]          # rows that are steps (a complete run)
    per_joint = qdot.max(axis=0)
    revolute = [0, 1, 3, 4, 5, 6]
    want_deg = math.degrees(per_joint[revolute].max())
    want_m = per_joint[2]
    assert math.isclose(s["max_joint_rate_deg_s"], want_deg, rel_tol=1e-9), (s["max_joint_rate_deg_s"], want_deg)
    assert math.isclose(s["max_joint_rate_m_s"], want_m, rel_tol=1e-9), (s["max_joint_rate_m_s"], want_m)
    assert want_m > 0 and want_deg > 0
    assert "max_joint_rate_m_s" in stdout and "max_joint_rate_deg_s" in stdout


def test_a_revolute_robot_has_no_prismatic_rate(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["plan", "--scenario", "paper-4.1", "--backend", "python", "--out", str(out), "--no-figures"]) == 0
    stdout = capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())
    assert s["max_joint_rate_m_s"] is None and s["joint_rate_units"] == ["deg/s"] * 6
    assert s["max_joint_rate_deg_s"] == max(s["max_joint_rate_per_joint_deg_s"])
    assert "max_joint_rate_m_s" not in stdout


def test_run_log_names_the_joints_as_the_summary_does(tmp_path, capsys):
    """A URDF robot's joints have names of their own (not their links'): the run log's
    meta.joint_names are Robot.joint_names, as the summary's stop.joint.name; a log an
    older symgen wrote with the link names still loads."""
    from symgen.planning.scenario import load_scenario
    from symgen.rotations import matrix_to_euler_zyx

    scen = tmp_path / "s.toml"
    robot = DATA / "urdf" / "arm7_slide.urdf"
    scen.write_text(SCENARIO.format(robot=robot, ori=[0.0, 0.0, 0.0]))
    sc = load_scenario(scen)
    start = np.degrees(matrix_to_euler_zyx(sc.R_e0))
    scen.write_text(SCENARIO.format(robot=robot, ori=[float(x) for x in start + [3.0, -2.0, 4.0]]))
    out = tmp_path / "o"
    assert main(["plan", "--scenario", str(scen), "--backend", "python", "--out", str(out), "--no-figures"]) == 0
    capsys.readouterr()
    meta = json.loads(str(np.load(out / "runlog.npz")["meta"]))
    assert meta["joint_names"] == sc.robot.joint_names
    assert meta["joint_names"] != [l.name for l in sc.robot.joint_links]    # the URDF's joint names differ
    # an older symgen's log: its links' names
    data = dict(np.load(out / "runlog.npz"))
    meta["joint_names"] = [l.name for l in sc.robot.joint_links]
    data["meta"] = np.array(json.dumps(meta))
    old = tmp_path / "old"
    old.mkdir()
    np.savez(old / "runlog.npz", **data)
    assert runlog.load(old / "runlog.npz").theta.shape[1] == 7


def test_a_robot_path_through_dot_dot_is_named_plainly(tmp_path):
    """robot = "../robots/arm.urdf" in a scenario: the robot's source (summary.json's
    robot_source, the run log's robot_path, messages) is the file's plain path, not
    ".../sc/../robots/arm.urdf"."""
    from symgen.planning.scenario import load_scenario

    (tmp_path / "robots").mkdir()
    (tmp_path / "sc").mkdir()
    (tmp_path / "robots" / "arm7.urdf").write_bytes((DATA / "urdf" / "arm7_slide.urdf").read_bytes())
    (tmp_path / "sc" / "s.toml").write_text(SCENARIO.format(robot="../robots/arm7.urdf", ori=[0.0, 0.0, 0.0]))
    src = load_scenario(tmp_path / "sc" / "s.toml").robot.source
    assert str(src) == str((tmp_path / "robots" / "arm7.urdf").resolve()) and ".." not in str(src), src


def test_end_effector_names_with_commas_quotes_or_newlines_keep_one_column_each(tmp_path):
    """Any text names an end effector; trajectory.csv's header joined the names with commas
    unquoted, so 'left tool, "x"' split into columns and a newline into rows (101 header
    fields for a first row of 2). The header is quoted as the csv module quotes."""
    import csv

    from symgen.planning.output import write_trajectory_csv
    from symgen.planning.scenario import SCENARIOS_DIR, load_scenario

    robot = (SCENARIOS_DIR.parent / "robots" / "dualarm.toml").read_text()
    odd = {"left_tool": 'left tool, "x"', "right_tool": "right\ntool"}
    for old, new in odd.items():
        robot = robot.replace(f'name = "{old}"', "name = " + '"' + new.replace('"', '\\"').replace("\n", "\\n") + '"')
    (tmp_path / "dualarm.toml").write_text(robot)
    text = (SCENARIOS_DIR / "dualarm-dual-pose.toml").read_text()
    for old, new in odd.items():
        text = text.replace(f'"{old}"', '"' + new.replace('"', '\\"').replace("\n", "\\n") + '"')
    text = text.replace('robot = "dualarm"', 'robot = "dualarm.toml"').replace("t_f = 20.0", "t_f = 0.2")
    (tmp_path / "odd.toml").write_text(text.replace("t_s = 5.0", "t_s = 0.05"))
    sc = load_scenario(tmp_path / "odd.toml")
    assert list(sc.robot.end_effectors) == list(odd.values())
    from symgen.planning.backends import run

    log = run(sc, "python")
    path = write_trajectory_csv(tmp_path / "trajectory.csv", sc, log)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert len(rows) == len(log["t"]) + 1 and {len(r) for r in rows} == {len(rows[0])}
    assert 'pe_left tool, "x"_x_m' in rows[0] and "pe_right\ntool_x_m" in rows[0]


def test_the_joints_figure_draws_metres_on_a_metre_axis(tmp_path):
    """joints.png drew the prismatic joint's m and m/s on the "deg" and "deg/s" axes, with its
    0.1 m/s limit dashed at +-0.1 among deg/s rates (an audit's two-arm robot): a robot with
    both kinds has a column of panels per unit, each with its own joints and limits."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from symgen.planning import backends, figures
    from symgen.planning.scenario import load_scenario

    scen = tmp_path / "s.toml"
    scen.write_text(SCENARIO.format(robot=DATA / "urdf" / "arm7_slide.urdf", ori="[0.0, 0.0, 0.0]"))
    sc = load_scenario(scen)
    log = backends.run(sc, "python")
    drawn = []
    real_finish = figures._finish

    def finish(fig, axes, *a):
        drawn.append([(ax.get_ylabel(), [ln.get_label() for ln in ax.get_lines() if not ln.get_label().startswith("_")],
                       [ln.get_ydata()[0] for ln in ax.get_lines() if ln.get_label().startswith("_")])
                      for ax in axes])
        return real_finish(fig, axes, *a)

    figures._finish, keep = finish, figures._finish
    try:
        figures.joints(sc, log, tmp_path / "joints.png", plt)
    finally:
        figures._finish = keep
    (deg_pos, deg_names, _), (m_pos, m_names, _), (deg_rate, _, deg_lims), (m_rate, _, m_lims) = drawn[0]
    names = list(sc.robot.joint_names)
    assert deg_pos == "joint angle / deg" and deg_rate == "joint rate / deg/s"
    assert m_pos == "joint position / m" and m_rate == "joint rate / m/s"
    assert m_names == ["j3_slide"] and deg_names == [n for n in names if n != "j3_slide"]
    slide = names.index("j3_slide")
    # the dashed limits of each column are its own joints' (the slide's in m/s, not among deg/s)
    assert not any(math.isclose(abs(y), sc.robot.rate_limits[slide]) for y in deg_lims)
    assert m_lims and all(math.isclose(abs(y), sc.robot.rate_limits[slide]) for y in m_lims), m_lims
    assert (tmp_path / "joints.png").stat().st_size > 10000
