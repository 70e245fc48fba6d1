"""The numpy reference planner (symgen/reference/planner_numpy.py) and symgen.planning:
profiles, the paper's five scenarios, the singular path, integrator and feedback options, scenario validation and the
`symgen plan` command.

The paper's paths for modes 2 and 4 (sections 4.3, 4.5) are exact solves of a poorly
conditioned G_v: joint 6 (the tool roll, inertia 0.022 kg m^2 about its axis) acts as the
reaction wheel that holds or steers the base, at up to 210 deg/s and through ~1500 deg.
The planner tests therefore run the shipped scenarios on a copy of the shipped robot whose
limits are widened to at least PAPER_LIMITS (nothing else changes: limits only enter the
planner's checks); `test_shipped_robot_limits_admit_scenario` checks the shipped robot itself.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from symgen.cli import main as symgen_main
from symgen.planning.output import columns, rotation_angles_deg, summarize
from symgen.reference.planner_numpy import RotationPath, Status, Trapezoid, run as run_python
from symgen.planning.scenario import SCENARIOS_DIR, ScenarioError, load_scenario, parse_scenario_text
from symgen.robot import ROBOTS_DIR, load_robot
from symgen.rotations import axis_angle_matrix, euler_zyx_to_matrix, quat_to_euler_zyx_deg

PAPER = {"paper-4.1": 1, "paper-4.2": 3, "paper-4.3": 2, "paper-4.4": 5, "paper-4.5": 4}
SINGULAR = "singular-4.5-absolute"
SINGULAR_EXACT = "singular-4.5-absolute-exact"
# What the shipped scenarios need (deg, deg/s): the paper paths reach J4 9.97 deg/s and J6
# 210 deg/s with ~1485 deg of J6 travel; the damped singular path J4 18.4, J6 281 deg/s.
PAPER_LIMITS = {"rate": [30.0] * 5 + [360.0], "travel": [270.0] * 5 + [3600.0]}
SINGULAR_RATE_BOUND_DEG_S = 300.0   # the damped singular path stays below (281 deg/s seen)
REPO = Path(__file__).resolve().parents[2]


# ----------------------------------------------------------------------------- fixtures


def widened_robot_text(text: str) -> str:
    """xu2008.toml with every joint's limits and rate limit widened to at least PAPER_LIMITS."""
    blocks = text.split("[[link]]")
    out = [blocks[0]]
    for i, block in enumerate(blocks[1:]):
        def lim(m, i=i):
            lo, hi = float(m.group(1)), float(m.group(2))
            t = PAPER_LIMITS["travel"][i]
            return f"limits = [{min(lo, -t)}, {max(hi, t)}]"

        block = re.sub(r"limits = \[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\]", lim, block)
        block = re.sub(r"rate_limit = ([-+0-9.eE]+)",
                       lambda m, i=i: f"rate_limit = {max(float(m.group(1)), PAPER_LIMITS['rate'][i])}", block)
        out.append(block)
    return "[[link]]".join(out)


@pytest.fixture(scope="session")
def wide_dir(tmp_path_factory) -> Path:
    """Copies of the shipped scenarios that use the widened robot."""
    d = tmp_path_factory.mktemp("wide")
    (d / "xu2008_wide.toml").write_text(widened_robot_text((ROBOTS_DIR / "xu2008.toml").read_text()))
    for p in SCENARIOS_DIR.glob("*.toml"):
        (d / p.name).write_text(p.read_text().replace('robot = "xu2008"', 'robot = "xu2008_wide.toml"'))
    return d


def with_solver(text: str, **solver) -> str:
    """Scenario text with some [solver] values replaced."""
    for k, v in solver.items():
        text, n = re.subn(rf"(?m)^{k} = .*$", f"{k} = {json.dumps(v)}", text)
        assert n == 1, k
    return text


def variant(wide_dir: Path, name: str, **solver) -> str:
    """A copy of a (widened) scenario with some [solver] values replaced; returns its path."""
    p = wide_dir / (name + "".join(f"--{k}-{v}" for k, v in solver.items()) + ".toml")
    p.write_text(with_solver((wide_dir / f"{name}.toml").read_text(), **solver))
    return str(p)


_RUNS: dict = {}


def run(path_or_name) -> tuple:
    """(scenario, run log, summary), cached per file."""
    key = str(path_or_name)
    if key not in _RUNS:
        sc = load_scenario(path_or_name)
        log = run_python(sc)
        _RUNS[key] = (sc, log, summarize(sc, log, "python"))
    return _RUNS[key]


@pytest.fixture(scope="session")
def paper(wide_dir):
    return {name: run(wide_dir / f"{name}.toml") for name in PAPER}


def base_rotation_from_start_deg(log) -> np.ndarray:
    """Per row, the rotation angle of the base attitude from its initial attitude (deg)."""
    from symgen.rotations import quat_to_matrix

    R = np.array([quat_to_matrix(q) for q in log["quat"]])
    return rotation_angles_deg(R, R[0])


# ----------------------------------------------------------------------------- profiles


@pytest.mark.parametrize("t_f, t_s", [(20.0, 5.0), (10.0, 5.0), (3.0, 0.1), (1.0, 0.5)])
def test_trapezoid(t_f, t_s):
    prof = Trapezoid(t_f, t_s)
    v = 1.0 / (t_f - t_s)
    assert prof.v_max == pytest.approx(v, rel=1e-15)
    assert prof(0.0) == (0.0, 0.0) and prof(-1.0) == (0.0, 0.0)
    assert prof(t_f) == (1.0, 0.0) and prof(t_f + 1.0) == (1.0, 0.0)
    # continuity of s and sdot at every knot
    for knot in (0.0, t_s, t_f - t_s, t_f):
        for a, b in zip(prof(knot - 1e-9), prof(knot + 1e-9)):
            assert abs(a - b) < 1e-8, (knot, a, b)
    t = np.linspace(0.0, t_f, 20001)
    s, sdot = np.array([prof(x) for x in t]).T
    assert sdot.max() == pytest.approx(v, rel=1e-12)       # cruise speed 1 / (t_f - t_s)
    assert np.all(np.diff(s) >= 0) and np.all((s >= 0) & (s <= 1))
    # sdot is the derivative of s: its integral (trapezoid rule) reproduces s
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (sdot[1:] + sdot[:-1]) * np.diff(t))])
    assert np.abs(integral - s).max() < 1e-6
    with pytest.raises(ValueError):
        Trapezoid(t_f, 0.6 * t_f)


@pytest.mark.parametrize("axis, angle", [([0.0, 0.0, 1.0], 0.7), ([1.0, -2.0, 0.5], 2.5),
                                         ([0.3, 0.4, -0.2], math.pi), ([1.0, 0.0, 0.0], 0.0)])
def test_rotation_path(axis, angle):
    r0 = euler_zyx_to_matrix(np.radians([10.0, -20.0, 30.0]))
    u = np.array(axis) / np.linalg.norm(axis)
    rf = axis_angle_matrix(u, angle) @ r0
    path = RotationPath(r0, rf)
    assert path.angle == pytest.approx(angle, abs=1e-12)
    np.testing.assert_allclose(path.rotation(1.0), rf, atol=1e-12)
    np.testing.assert_allclose(path.rotation(0.0), r0, atol=1e-15)
    if angle > 0:
        assert abs(abs(path.axis @ u) - 1.0) < 1e-12
    # w_d = u phi sdot is the angular velocity of R_d: dR_d/ds R_d^T = [u phi]x
    h, s = 1e-6, 0.4
    dR = (path.rotation(s + h) - path.rotation(s - h)) / (2 * h) @ path.rotation(s).T
    w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
    np.testing.assert_allclose(w, path.angular_velocity(1.0), atol=1e-8)


# ----------------------------------------------------------------------------- run log


def test_run_log_shapes_and_last_row(paper):
    sc, log, _ = paper["paper-4.1"]
    N, n = sc.steps, sc.robot.n
    shapes = {"t": (N + 1,), "status": (N + 1,), "theta": (N + 1, n), "qdot": (N + 1, n),
              "quat": (N + 1, 4), "p_e": (N + 1, 3), "R_e": (N + 1, 3, 3), "b": (N + 1, 6),
              "Aqdot": (N + 1, 6), "lam": (N + 1,), "sigma": (N + 1,), "singular": (N + 1,),
              "p_d": (N + 1, 3), "R_d": (N + 1, 3, 3), "p_target": (3,), "R_target": (3, 3),
              "quat_target": (4,)}
    assert {k: np.shape(v) for k, v in log.items()} == shapes
    assert np.all(log["status"] == 0)
    np.testing.assert_array_equal(log["t"], np.arange(N + 1) * sc.dt)   # t_k = k dt, a product
    for k in ("qdot", "b", "Aqdot"):
        assert not np.any(log[k][-1]), k
    assert log["lam"][-1] == log["lam"][-2] and log["sigma"][-1] == log["sigma"][-2]
    # the path ends on the target; the start is the actual start pose
    np.testing.assert_allclose(log["p_d"][-1], log["p_target"], atol=1e-15)
    np.testing.assert_allclose(log["R_d"][-1], log["R_target"], atol=1e-14)
    np.testing.assert_allclose(log["p_d"][0], log["p_e"][0], atol=0)
    # constant lambda = 0.01 lets A qdot fall a little short of b (0.14 % seen) ...
    assert np.abs(log["Aqdot"] - log["b"]).max() < 5e-3 * np.abs(log["b"]).max()
    # ... the exact solves of modes 2-5 meet it to round-off
    _, log5, _ = paper["paper-4.4"]
    assert np.abs(log5["Aqdot"] - log5["b"]).max() < 1e-12 * np.abs(log5["b"]).max()


def test_displacement_is_from_the_actual_start():
    sc = load_scenario("paper-4.5")       # the tilted base moves the start
    np.testing.assert_allclose(sc.p_e0, [1.63036, 0.21796, 0.87456], atol=5e-6)
    np.testing.assert_allclose(sc.p_target - sc.p_e0, [-0.05, 0.07, -0.30], atol=1e-15)
    np.testing.assert_allclose(load_scenario(SINGULAR).p_target, [1.5071, 0.0563, 0.7214], atol=0)


# ----------------------------------------------------------------------------- paper scenarios


@pytest.mark.parametrize("name", list(PAPER))
def test_paper_scenario_tracks_its_target(paper, name):
    sc, log, s = paper[name]
    assert sc.mode == PAPER[name]
    assert s["status"] == "OK" and s["complete"], s["status"]
    if sc.tracks_position:
        assert s["ee_final_position_error_m"] < 1e-3, f"{name}: final position error {s['ee_final_position_error_m']:.3g} m"
    if sc.tracks_orientation:
        assert s["ee_final_orientation_error_deg"] < 0.05, \
            f"{name}: final orientation error {s['ee_final_orientation_error_deg']:.3g} deg"
    if sc.mode != 1:  # modes 2-5 are exact solves on the whole path (epsilon below sigma_min)
        assert s["singular_steps"] == 0 and s["max_damping"] == 0.0, \
            f"{name}: {s['singular_steps']} damped steps, min sigma {s['min_conditioning']:.3g} < epsilon {sc.epsilon:g}"
        assert s["min_conditioning"] > 2 * sc.epsilon, f"{name}: margin min sigma {s['min_conditioning']:.3g}"


@pytest.mark.parametrize("name", ["paper-4.2", "paper-4.3"])
def test_base_attitude_undisturbed(paper, name):
    sc, log, s = paper[name]
    worst = base_rotation_from_start_deg(log).max()
    assert worst <= 1e-6, f"{name}: base attitude changed by up to {worst:.3g} deg"
    assert max(abs(x) for x in s["base_euler_zyx_max_change_deg"]) <= 1e-6, s["base_euler_zyx_max_change_deg"]


@pytest.mark.parametrize("name", ["paper-4.4", "paper-4.5"])
def test_base_attitude_steered_to_zero(paper, name):
    sc, log, s = paper[name]
    np.testing.assert_allclose(s["base_euler_zyx_initial_deg"], [5.0, 5.0, -5.0], atol=1e-12)
    final = quat_to_euler_zyx_deg(log["quat"][-1])
    assert np.abs(final).max() <= 0.01, f"{name}: final base attitude {final} deg"
    assert s["base_final_attitude_error_deg"] <= 0.01, s["base_final_attitude_error_deg"]


def test_mode1_base_floats(paper):
    """Section 4.1: the base is not controlled; its attitude drifts by degrees."""
    _, log, s = paper["paper-4.1"]
    change = s["base_euler_zyx_max_change_deg"]
    assert 0.5 < max(abs(x) for x in change) < 10.0, change
    assert s["max_damping"] == 0.01 and s["singular_steps"] == 0


@pytest.mark.parametrize("name", list(PAPER) + [SINGULAR, SINGULAR_EXACT])
def test_shipped_robot_limits_admit_scenario(name):
    """The shipped scenarios run on the shipped xu2008 robot without hitting a joint limit."""
    sc, log, s = run(name)
    expected = "SINGULAR" if name == SINGULAR_EXACT else "OK"
    assert s["status"] == expected, (
        f"{name} stopped at t = {s['t_end_s']} s with {s['status']} (joint rates up to "
        f"{s['max_joint_rate_per_joint_deg_s']} deg/s): the shipped xu2008 rate limits "
        f"{np.degrees(sc.robot.rate_limits).tolist()} deg/s and ranges +-"
        f"{np.degrees(sc.robot.upper_limits).tolist()} deg are below what the path needs "
        f"(at least {PAPER_LIMITS['rate']} deg/s and +-{PAPER_LIMITS['travel']} deg)")


# ----------------------------------------------------------------------------- singular path


def test_singular_path_adaptive_damping(wide_dir):
    sc, log, s = run(wide_dir / f"{SINGULAR}.toml")
    assert s["status"] == "OK" and s["complete"]
    assert s["singular_steps"] > 0 and s["max_damping"] > 0
    assert all(np.isfinite(v).all() for v in log.values())
    # bounded rates: below the stated bound, and per step |qdot| <= |b| / epsilon (lambda_max >= epsilon)
    assert s["max_joint_rate_deg_s"] < SINGULAR_RATE_BOUND_DEG_S, s["max_joint_rate_per_joint_deg_s"]
    assert sc.lambda_max >= sc.epsilon
    qn, bn = np.linalg.norm(log["qdot"], axis=1), np.linalg.norm(log["b"], axis=1)
    assert np.all(qn <= bn / sc.epsilon + 1e-12)
    # what it cost: the end effector does not reach the absolute target (stated in the summary)
    err = s["ee_final_position_error_m"]
    print(f"\n{SINGULAR}: {s['singular_steps']} damped steps, max lambda {s['max_damping']:.3g}, "
          f"min sigma {s['min_conditioning']:.3g}, max rate {s['max_joint_rate_deg_s']:.1f} deg/s, "
          f"final position error {err * 1e3:.1f} mm, base final error {s['base_final_attitude_error_deg']:.3g} deg")
    assert 1e-3 < err < 0.2, f"final position error {err:.3g} m"


def test_singular_path_exact_solve_stops(wide_dir):
    sc, log, s = run(wide_dir / f"{SINGULAR_EXACT}.toml")
    assert s["status"] == "SINGULAR" and log["status"][-1] == Status.SINGULAR
    assert not s["complete"] and 0 < s["steps"] < sc.steps
    assert np.all(log["status"][:-1] == 0)
    assert all(np.isfinite(v).all() for v in log.values()), "a logged value is not finite"
    assert log["sigma"][-1] < sc.epsilon <= log["sigma"][-2]
    assert log["singular"][-1] == 1 and log["lam"][-1] == 0.0
    assert not np.any(log["qdot"][-1]) and not np.any(log["b"][-1])
    # the state of the refused step is the one logged (unchanged), and the run was bounded until then
    assert s["max_joint_rate_deg_s"] < SINGULAR_RATE_BOUND_DEG_S
    print(f"\n{SINGULAR_EXACT}: SINGULAR at t = {s['t_end_s']} s, sigma {log['sigma'][-1]:.4g} < {sc.epsilon:g}")


# ----------------------------------------------------------------------------- options


@pytest.mark.parametrize("name, key", [("paper-4.4", "ee_final_orientation_error_deg"),
                                        ("paper-4.5", "ee_final_position_error_m")])
def test_rk4_reduces_integration_error(wide_dir, paper, name, key):
    """Modes 4 and 5 are exact solves: the open-loop error is Euler's; RK4 removes it."""
    _, _, euler = paper[name]
    sc, log, rk4 = run(variant(wide_dir, name, integrator="rk4"))
    assert rk4["status"] == "OK"
    assert rk4[key] < 1e-3 * euler[key], f"{name} {key}: euler {euler[key]:.3g}, rk4 {rk4[key]:.3g}"
    assert rk4["base_final_attitude_error_deg"] <= 0.01


def test_feedback_gain_reduces_error(wide_dir, paper):
    _, _, open_loop = paper["paper-4.1"]
    _, _, closed = run(variant(wide_dir, "paper-4.1", feedback_gain=1.0))
    assert closed["status"] == "OK"
    for key in ("ee_final_position_error_m", "ee_final_orientation_error_deg"):
        assert closed[key] < 0.2 * open_loop[key], f"{key}: open loop {open_loop[key]:.3g}, K = 1: {closed[key]:.3g}"


# ----------------------------------------------------------------------------- validation


BAD = [
    # (description, replace this, with this, field named, words in the reason)
    ("mode out of range", "mode = 1", "mode = 6", "mode", "1, 2, 3, 4, 5, 7, 8, 9"),
    ("t_s above t_f / 2", "t_s = 5.0", "t_s = 12.0", "timing.t_s", "t_f / 2"),
    ("t_f not a multiple of dt", "dt = 0.01", "dt = 0.03", "timing.dt", "whole multiple"),
    ("negative dt", "dt = 0.01", "dt = -0.01", "timing.dt", "> 0"),
    ("theta of wrong length", "theta_deg = [0.0, 47.72, -43.82, 0.0, -93.91, 0.0]",
     "theta_deg = [0.0, 47.72, -43.82, 0.0, -93.91]", "initial.theta_deg", "6 entries"),
    ("theta outside the joint range", "theta_deg = [0.0, 47.72,", "theta_deg = [0.0, 300.0,",
     "initial.theta_deg[1]", "outside the joint range"),
    ("theta not a number", "theta_deg = [0.0,", 'theta_deg = ["zero",', "initial.theta_deg[0]", "number"),
    ("both position forms", "position_displacement = [-0.05, 0.07, -0.30]",
     "position_displacement = [-0.05, 0.07, -0.30]\nposition = [1.5, 0.0, 0.7]", "target", "not both"),
    ("base target in mode 1", "orientation_euler_zyx_deg = [31.44, -20.31, 153.12]",
     "orientation_euler_zyx_deg = [31.44, -20.31, 153.12]\nbase_euler_zyx_deg = [0.0, 0.0, 0.0]",
     "target.base_euler_zyx_deg", "does not steer the base"),
    ("missing orientation target", "orientation_euler_zyx_deg = [31.44, -20.31, 153.12]", "",
     "target.orientation_euler_zyx_deg", "needs the final orientation"),
    ("unknown damping", 'damping = "constant"', 'damping = "heavy"', "solver.damping", "one of"),
    ("lambda >= 1", "\nlambda = 0.01", "\nlambda = 1.0", "solver.lambda", "0 <= lambda < 1"),
    ("epsilon zero", "epsilon = 1e-3", "epsilon = 0.0", "solver.epsilon", "> 0"),
    ("lambda_max with constant damping", "\nlambda = 0.01", "\nlambda = 0.01\nlambda_max = 0.05",
     "solver.lambda_max", "only used with damping = 'adaptive'"),
    ("unknown integrator", 'integrator = "euler"', 'integrator = "rk45"', "solver.integrator", "one of"),
    ("negative feedback gain", "feedback_gain = 0.0", "feedback_gain = -1.0", "solver.feedback_gain", ">= 0"),
    ("unknown robot", 'robot = "xu2008"', 'robot = "xu2009"', "robot", "no shipped robot"),
    ("missing robot file", 'robot = "xu2008"', 'robot = "robots/none.toml"', "robot", "does not exist"),
    ("unknown field", "[timing]", "[timing]\nT_f = 20.0", "timing.T_f", "unknown field"),
    ("missing table", "[timing]\nt_f = 20.0\nt_s = 5.0\ndt = 0.01\n", "", "timing", "missing table"),
    ("not TOML", "mode = 1", "mode = = 1", "<toml>", "not valid TOML"),
]


@pytest.mark.parametrize("what, old, new, fld, reason", BAD, ids=[b[0] for b in BAD])
def test_scenario_validation(tmp_path, what, old, new, fld, reason):
    text = (SCENARIOS_DIR / "paper-4.1.toml").read_text()
    assert old in text, old
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ScenarioError) as e:
        load_scenario(path)
    msg = str(e.value)
    assert f"{path}: {fld}: " in msg and reason in msg, msg
    assert any(f == fld and reason in why for f, why in e.value.problems)


def test_scenario_validation_reports_all_problems_and_mode_specific_targets():
    text = (SCENARIOS_DIR / "paper-4.2.toml").read_text()      # mode 3: orientation only
    text = text.replace("[target]", "[target]\nposition_displacement = [0.1, 0.0, 0.0]")
    text = text.replace("lambda_max = 0.1", "lambda = 0.1")
    with pytest.raises(ScenarioError) as e:
        parse_scenario_text(text, "three-errors.toml", SCENARIOS_DIR)
    fields = [f for f, _ in e.value.problems]
    assert fields == ["target.position_displacement", "solver.lambda", "solver.lambda_max"], e.value.problems
    assert "does not track position" in str(e.value)


def test_robot_path_relative_to_scenario(tmp_path):
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "mine.toml").write_text((ROBOTS_DIR / "xu2008.toml").read_text())
    text = (SCENARIOS_DIR / "paper-4.2.toml").read_text().replace('robot = "xu2008"', 'robot = "robots/mine.toml"')
    (tmp_path / "s.toml").write_text(text)
    sc = load_scenario(tmp_path / "s.toml")
    assert Path(sc.robot.source) == tmp_path / "robots" / "mine.toml"
    with pytest.raises(FileNotFoundError, match="shipped scenarios"):
        load_scenario("no-such-scenario")


# ----------------------------------------------------------------------------- symgen plan


def test_symgen_plan_cli(tmp_path, wide_dir, capsys):
    out = tmp_path / "out"
    rc = symgen_main(["plan", "--scenario", str(wide_dir / "paper-4.4.toml"), "--out", str(out)])
    assert rc == 0
    printed = capsys.readouterr().out
    assert "ee_final_orientation_error_deg" in printed
    lines = (out / "trajectory.csv").read_text().splitlines()
    assert lines[0].split(",") == columns(load_robot("xu2008").joint_kinds)
    assert len(lines) == 2002
    row = np.array(lines[-1].split(","), dtype=float)
    assert row[0] == pytest.approx(20.0)
    summary = json.loads((out / "summary.json").read_text())
    for key in ("mode", "steps", "status", "backend", "scenario", "base_euler_zyx_max_change_deg",
                "base_euler_zyx_final_deg", "ee_final_position_error_m", "ee_final_orientation_error_deg",
                "max_joint_rate_deg_s", "min_conditioning", "max_damping", "singular_steps"):
        assert key in summary, key
    assert summary["mode"] == 5 and summary["steps"] == 2000 and summary["status"] == "OK"
    for png in ("ee_tracking.png", "base_attitude.png", "joints.png", "conditioning.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, png


def test_symgen_plan_cli_errors(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text((SCENARIOS_DIR / "paper-4.1.toml").read_text().replace("mode = 1", "mode = 0"))
    assert symgen_main(["plan", "--scenario", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "mode" in capsys.readouterr().err
    # a run that stops (exact solve at the singularity) exits 1 and still writes its outputs
    rc = symgen_main(["plan", "--scenario", SINGULAR_EXACT, "--out", str(tmp_path / "s"), "--no-figures"])
    assert rc == 1
    assert json.loads((tmp_path / "s" / "summary.json").read_text())["status"] != "OK"


def test_a_missing_target_is_listed_with_the_other_missing_tables():
    """A scenario without robot and without [target] listed robot, initial, timing and solver
    but not the target (it was read only once the robot was valid): the user fixed four
    problems to meet a fifth."""
    with pytest.raises(ScenarioError) as e:
        parse_scenario_text('name = "x"\nmode = 1\n', "bare.toml", SCENARIOS_DIR)
    assert [f for f, _ in e.value.problems] == ["robot", "initial", "target", "timing", "solver"], e.value.problems
