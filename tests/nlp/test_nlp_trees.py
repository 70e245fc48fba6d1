"""The whole-path NLP (symgen/nlp) on kinematic trees: a URDF arm with a mimic joint (k = 1)
and the dual-arm servicer (k = 2, per-end-effector [[target]] tables). The NLP reaches the
full pose of every end effector the planner mode tracks (config.constrained_end_effectors).

The final poses are checked against symgen.reference.numpy_model (numpy, from the
equations, no CasADi) at the verified final state; tolerances: 1e-6 m and 1e-5 deg (the
scenarios' verify tolerances are 1e-4 m and 0.01 deg)."""
from __future__ import annotations

import dataclasses
import math
import re
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from symgen.nlp import optimize as nlp_optimize
from symgen.nlp.config import NLPOptions, load_nlp_scenario, parse_nlp_scenario_text
from symgen.nlp.optimize import NLPStatus, optimize, run_log
from symgen.nlp.problem import Transcription
from symgen.planning.backends import run as run_backend
from symgen.planning.output import rotation_angles_deg
from symgen.planning.scenario import ScenarioError
from symgen.reference.numpy_model import numpy_model

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "symgen" / "scenarios"
POS_TOL, ORI_TOL_DEG = 1e-6, 1e-5


def _final_pose_errors(nsc, res):
    """Per constrained end effector: (position error m, orientation error deg) of the numpy
    reference model at the verified final state against the scenario's targets."""
    sc = nsc.scenario
    tg = nlp_optimize.targets_of(nsc)
    ref = numpy_model(sc.robot, res.log["quat"][-1], res.log["theta"][-1])
    out = []
    for j, e in enumerate(tg.ees):
        p = np.asarray(ref["p_e"]).reshape(3, -1)[:, e]
        R = np.asarray(ref["R_e"]).reshape(3, -1)[:, 3 * e:3 * e + 3]
        out.append((float(np.linalg.norm(p - tg.p_target[j])), float(rotation_angles_deg(R, tg.R_target[j]))))
    return out


@pytest.fixture(scope="module")
def dual():
    nsc = load_nlp_scenario("dualarm-nlp-dual-pose")
    return nsc, optimize(nsc)


def test_dual_arm_reaches_both_poses_with_less_base_disturbance(dual):
    nsc, res = dual
    assert nsc.scenario.k == 2 and nlp_optimize.targets_of(nsc).ees == (0, 1)
    assert res.status == NLPStatus.OK, res.message
    ver = res.summary["verification"]
    assert ver["passed"] and set(ver["end_effectors"]) == {"left_tool", "right_tool"}
    errs = _final_pose_errors(nsc, res)
    assert len(errs) == 2
    for pos, ori in errs:
        assert pos <= POS_TOL and ori <= ORI_TOL_DEG, errs
    # the DLS warm start (mode 8, base free) moves the base; the optimum must move it less
    dls = max(np.abs(res.summary["nlp"]["warm_start"]["dls_base_euler_zyx_max_change_deg"]))
    assert ver["base_max_change_deg"] < dls / 10, (ver["base_max_change_deg"], dls)
    # the run log has every end effector, as the planner's does
    assert res.log["p_e_ee"].shape[1:] == (2, 3) and res.log["b"].shape[1] == 12
    assert [d["name"] for d in res.summary["end_effectors"]] == ["left_tool", "right_tool"]


def test_run_log_matches_planner_on_the_dual_arm():
    """run_log on a DLS run of the dual-arm robot (mode 8) reproduces the planner's own log,
    the per-end-effector arrays included."""
    nsc = load_nlp_scenario("dualarm-nlp-dual-pose")
    sc = nsc.scenario
    log = run_backend(sc, "python")
    mine = run_log(nsc, log["t"], log["theta"], log["qdot"], log["quat"], sc.quat0)
    for k in ("p_e", "R_e", "p_d", "R_d", "b", "Aqdot", "p_e_ee", "R_e_ee", "p_d_ee", "R_d_ee"):
        assert np.abs(mine[k][:-1] - log[k][:-1]).max() <= 1e-12, k
    for k in ("p_target_ee", "R_target_ee"):
        assert np.abs(mine[k] - log[k]).max() <= 1e-15, k


@pytest.mark.parametrize("problem", ["pose+base", "min-disturbance", "track"])
def test_assembled_derivatives_match_casadi_on_the_dual_arm(problem):
    """The hand-assembled Hessian and Jacobian equal CasADi's AD with two constrained end
    effectors (14 terminal rows, two tubes)."""
    nsc = load_nlp_scenario("dualarm-nlp-dual-pose")
    kw = dict(problem=problem, intervals=3, rk4_substeps=1)
    if problem == "pose+base":
        kw["quat_base_target"] = np.array([1.0, 0.0, 0.0, 0.0])
    if problem == "track":
        kw["position_tolerance"], kw["orientation_tolerance"], kw["tube_points"] = 0.01, math.radians(1.0), 2
    nsc = dataclasses.replace(nsc, nlp=NLPOptions(**kw))
    tr = Transcription(nsc.scenario.model, nlp_optimize.targets_of(nsc), nsc.nlp)
    assert int(np.sum(tr.g_kinds == "ee_position")) == 6
    if problem == "track":
        assert int(np.sum(tr.g_kinds == "tube_position")) == 2 * (tr.N - 1)
    rng = np.random.default_rng(3)
    qdd = 0.01 * rng.standard_normal((tr.N, tr.n))
    v = tr.initial_guess(*tr.propagate(qdd), qdd) + 1e-3 * rng.standard_normal(tr.nv)
    lam = rng.standard_normal(tr.G.shape[0])
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", tr.G.shape[0])
    L = lf * tr.J + ca.dot(lg, tr.G)
    H_ad = ca.Function("h", [tr.V, lf, lg], [ca.triu(ca.hessian(L, tr.V)[0])])(v, 0.7, lam)
    H_as = tr.hess_lag(v, [], 0.7, lam)
    assert np.abs(np.array(ca.densify(H_ad - H_as))).max() <= 1e-12 * max(1.0, np.abs(np.array(H_ad)).max())
    J_ad = ca.Function("j", [tr.V], [ca.jacobian(tr.G, tr.V)])(v)
    _, J_as = tr.jac_g(v, [])
    assert np.abs(np.array(ca.densify(J_ad - J_as))).max() <= 1e-12 * max(1.0, np.abs(np.array(J_ad)).max())


def test_pose_balance_constrains_the_tracked_arm_only():
    """Mode 7 as the warm start: the NLP reaches the left tool's pose, the right arm is free."""
    text = (SCENARIOS / "dualarm-pose-balance.toml").read_text() + '\n[nlp]\nproblem = "min-disturbance"\n' \
        'deviation = "integral"\nintervals = 4\n'
    nsc = parse_nlp_scenario_text(text, base_dir=SCENARIOS)
    tg = nlp_optimize.targets_of(nsc)
    assert tg.ees == (0,) and tg.p_target.shape == (1, 3)
    assert np.allclose(tg.p_target[0], nsc.scenario.targets()[0][0])
    tr = Transcription(nsc.scenario.model, tg, nsc.nlp)
    assert int(np.sum(tr.g_kinds == "ee_position")) == 3


def test_modes_without_full_poses_are_refused_with_one_line():
    """A planner mode that does not track full poses (mode 2, position with the base held)
    cannot warm-start the NLP: one line on the mode field, naming the modes that can."""
    text = (SCENARIOS / "dualarm-pose-balance.toml").read_text() + '\n[nlp]\nproblem = "min-disturbance"\n'
    text = re.sub(r"(?m)^mode = .*$", "mode = 2", text)
    text = text.replace('orientation_euler_zyx_deg = [25.0, -20.0, 90.0]\n', "")
    with pytest.raises(ScenarioError) as e:
        parse_nlp_scenario_text(text, base_dir=SCENARIOS)
    problems = dict(e.value.problems)
    assert "mode" in problems, e.value.problems
    assert "full end-effector poses" in problems["mode"] and "1, 7, 8, 9" in problems["mode"]
    assert "\n" not in problems["mode"]


PANDA_SCENARIO = """
name = "panda-nlp"
robot = "{robot}"
end_effectors = ["panda_hand"]
mode = 1
[initial]
theta_deg = [0.0, -30.0, 0.0, -120.0, 0.0, 90.0, 45.0, 0.02]
base_euler_zyx_deg = [0.0, 0.0, 0.0]
[target]
position_displacement = [0.05, 0.05, -0.05]
orientation_euler_zyx_deg = [-20.0, 5.0, -165.0]
[timing]
t_f = 10.0
t_s = 2.0
dt = 0.01
[solver]
damping = "constant"
lambda = 0.01
epsilon = 1e-3
integrator = "euler"
feedback_gain = 0.0
[nlp]
problem = "min-disturbance"
deviation = "integral"
smooth_weight = 1e-4
intervals = 20
"""


def test_urdf_arm_with_a_mimic_finger(tmp_path):
    """Panda (example-robot-data; 7 joints, a prismatic finger and its mimic) on a spacecraft
    base, k = 1: the NLP solves, its run log is written and reloaded (joint columns = the
    independent joints), and the numpy reference confirms the final pose."""
    sys.path.insert(0, str(REPO / "tests" / "model"))
    from urdf_fixtures import spacecraft_urdf, urdf_path

    src = urdf_path("panda_description/urdf/panda.urdf")
    if src is None:
        pytest.skip("example-robot-data is not installed")
    path = spacecraft_urdf(src, tmp_path / "panda_on_spacecraft.urdf")
    nsc = parse_nlp_scenario_text(PANDA_SCENARIO.format(robot=path.as_posix()), base_dir=tmp_path)
    robot = nsc.scenario.robot
    assert robot.n == 8 and len(robot.links) == 9 and robot.k == 1
    res = optimize(nsc)
    assert res.status == NLPStatus.OK, res.message
    (pos, ori), = _final_pose_errors(nsc, res)
    assert pos <= POS_TOL and ori <= ORI_TOL_DEG
    from symgen import runlog
    from symgen.nlp.cli import write_runlog

    write_runlog(tmp_path / "runlog.npz", nsc, res)
    back = runlog.load(tmp_path / "runlog.npz")
    assert back.theta.shape[1] == 8


def test_trajectory_csv_has_per_end_effector_columns(dual, tmp_path):
    """k = 2: trajectory.csv gains 12 columns per end effector named after it (units in the
    names, docs/output.md lists them); their values are the run log's, in display units."""
    from symgen.planning.output import columns, ee_columns, write_trajectory_csv

    nsc, res = dual
    sc = nsc.scenario
    path = write_trajectory_csv(tmp_path / "trajectory.csv", sc, res.log)
    header = path.read_text().splitlines()[0].split(",")
    assert header == columns(sc.robot.joint_kinds, 12, ["left_tool", "right_tool"])
    assert header[-24:] == ee_columns("left_tool") + ee_columns("right_tool")
    assert "pe_left_tool_x_m" in header and "ed_right_tool_x_deg" in header
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    for e, name in enumerate(sc.robot.end_effectors):
        i = header.index(f"pe_{name}_x_m")
        np.testing.assert_allclose(table[:, i:i + 3], res.log["p_e_ee"][:, e], rtol=0, atol=1e-15)
        i = header.index(f"pd_{name}_x_m")
        np.testing.assert_allclose(table[:, i:i + 3], res.log["p_d_ee"][:, e], rtol=0, atol=1e-15)
    doc = (REPO / "docs" / "output.md").read_text()
    for c in ee_columns("<name>"):
        assert f"`{c}`" in doc, c


@pytest.mark.parametrize("problem", ["pose+base", "track"])
def test_dual_arm_pose_base_and_track(problem):
    """The other two problems on the dual arm: pose+base also reaches the base attitude; track
    keeps each tool in its own tube about its straight-line path (verified per end effector)."""
    nsc = load_nlp_scenario("dualarm-nlp-dual-pose")
    o = nsc.nlp
    if problem == "pose+base":
        kw = dict(quat_base_target=np.array([1.0, 0.0, 0.0, 0.0]))
    else:
        kw = dict(deviation="integral", smooth_weight=o.smooth_weight, position_tolerance=0.01,
                  orientation_tolerance=math.radians(1.0))
    nsc = dataclasses.replace(nsc, nlp=NLPOptions(problem=problem, intervals=o.intervals, **kw))
    res = optimize(nsc)
    assert res.status == NLPStatus.OK, res.message
    ver = res.summary["verification"]
    for pos, ori in _final_pose_errors(nsc, res):
        assert pos <= POS_TOL and ori <= ORI_TOL_DEG
    if problem == "pose+base":
        assert ver["base_final_attitude_error_deg"] <= 1e-5
    else:
        for name, d in ver["end_effectors"].items():
            assert d["tube_position_m"] <= 0.01 * 1.02 and d["tube_orientation_deg"] <= 1.0 * 1.02, (name, d)


def test_static_ik_warm_start_reaches_every_constrained_end_effector():
    """The "interpolate" warm start's static inverse kinematics on the dual arm puts both tools
    at their targets with the base held (checked by the numpy reference, 1e-9 m, 1e-7 deg)."""
    from symgen.nlp import warmstart

    nsc = load_nlp_scenario("dualarm-nlp-dual-pose")
    tg = nlp_optimize.targets_of(nsc)
    tr = Transcription(nsc.scenario.model, tg, nsc.nlp)
    theta = warmstart.static_ik(tr, tg.quat0, tg.theta0, tg.p_target, tg.R_target)
    ref = numpy_model(nsc.scenario.robot, tg.quat0, theta)
    p, R = np.asarray(ref["p_e"]).reshape(3, -1), np.asarray(ref["R_e"]).reshape(3, -1)
    for j, e in enumerate(tg.ees):
        assert np.linalg.norm(p[:, e] - tg.p_target[j]) <= 1e-9
        assert rotation_angles_deg(R[:, 3 * e:3 * e + 3], tg.R_target[j]) <= 1e-7
    knots = warmstart.interpolate(tr, theta)
    assert knots[0].shape == (tr.N + 1, 14) and np.allclose(knots[0][-1], theta, atol=1e-12)


def test_an_optimum_on_a_joint_limit_passes_its_verification(tmp_path, capsys):
    """IPOPT's bound relaxation left a converged optimum whose prismatic joint rests on its
    limit 1e-10 outside it (0.30000000009988 m against 0.3 m), and the strict verification
    reported VERIFICATION_FAILED; the position bounds are moved inwards by LIMIT_MARGIN of
    each joint's range (symgen.nlp.problem.position_bounds)."""
    import json

    from symgen.cli import main

    urdf = Path(__file__).resolve().parents[1] / "data" / "urdf" / "arm7_slide.urdf"
    scen = tmp_path / "slide.toml"
    scen.write_text(
        f'name = "slide"\nrobot = "{urdf}"\nmode = 1\n'
        "[initial]\ntheta_deg = [10.0, -30.0, 0.1, 40.0, 20.0, 30.0, 10.0]\nbase_euler_zyx_deg = [3.0, -2.0, 1.0]\n"
        "[target]\nposition_displacement = [-0.08, 0.06, -0.10]\norientation_euler_zyx_deg = [130.0, 15.0, 60.0]\n"
        "[timing]\nt_f = 8.0\nt_s = 2.0\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.01\nepsilon = 1e-3\nintegrator = "euler"\n'
        '[nlp]\nproblem = "pose+base"\nbase_target_euler_zyx_deg = [0.0, 0.0, 0.0]\nintervals = 20\n'
        'warm_start = "dls"\nmax_iter = 300\n')
    rc = main(["optimize", "--scenario", str(scen), "--out", str(tmp_path / "out"), "--no-figures"])
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert rc == 0 and s["status"] == "OK", (s["status"], s["message"], capsys.readouterr().err)
    margin = s["verification"]["joint_limit_margin"]
    assert 0.0 <= margin < 1e-5, margin   # the slide rests on its limit, inside it


def test_a_start_exactly_on_a_joint_limit_passes_its_verification(tmp_path, capsys):
    """A start exactly on a joint limit kept that limit itself as the bound of every knot
    (the margin of position_bounds was dropped for the whole path), so an optimum that
    rested there ended 9.8e-11 rad beyond it: VERIFICATION_FAILED. Only the start keeps
    its own value now; the knots after it are within the moved-in bounds."""
    import json

    from symgen.cli import main

    robots = Path(__file__).resolve().parents[2] / "symgen" / "robots"
    text = (robots / "xu2008.toml").read_text()
    head, *links = text.split("[[link]]")
    # B2 (the second link) starts at 47.72 deg: its upper limit is put exactly there
    links[1] = links[1].replace("limits = [-270.0, 270.0]", "limits = [-270.0, 47.72]", 1)
    assert "47.72]" in links[1]
    (tmp_path / "robot.toml").write_text("[[link]]".join([head.replace('name = "xu2008"', 'name = "xu_limit"'),
                                                          *links]))
    scen = tmp_path / "limit.toml"
    scen.write_text(
        'name = "limit"\nrobot = "robot.toml"\nmode = 1\n'
        "[initial]\ntheta_deg = [0.0, 47.72, -43.82, 0.0, -93.91, 0.0]\nbase_euler_zyx_deg = [0.0, 0.0, 0.0]\n"
        "[target]\nposition_displacement = [-0.05, 0.07, -0.30]\norientation_euler_zyx_deg = [31.44, -20.31, 153.12]\n"
        "[timing]\nt_f = 20.0\nt_s = 5.0\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.01\nepsilon = 1e-3\nintegrator = "euler"\n'
        '[nlp]\nproblem = "min-disturbance"\ndeviation = "integral"\nsmooth_weight = 1e-6\nintervals = 20\n'
        'rk4_substeps = 4\nwarm_start = "dls"\nmax_iter = 1000\n')
    rc = main(["optimize", "--scenario", str(scen), "--out", str(tmp_path / "out"), "--no-figures"])
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert rc == 0 and s["status"] == "OK", (s["status"], s["message"], capsys.readouterr().err)
    v = s["verification"]
    assert v["joint_limit_margin"] >= 0.0 and v["joint_limit_worst"] == "B2", v
    knots = np.loadtxt(tmp_path / "out" / "knots.csv", delimiter=",", skiprows=1)
    assert knots[0, 2] == 47.72 and knots[1:, 2].max() < 47.72, knots[:, 2].max()
    assert s["t_end_s"] == 20.0 and s["steps"] == s["steps_planned"]
    # 7 intervals: the verification's step (20/7/k s) is not the scenario's dt, and t_end_s
    # was K dt of the scenario's dt (0.7 s of a 6 s run in an audit)
    scen.write_text(scen.read_text().replace("intervals = 20", "intervals = 7"))
    assert main(["optimize", "--scenario", str(scen), "--out", str(tmp_path / "out7"), "--no-figures"]) in (0, 1)
    s7 = json.loads((tmp_path / "out7" / "summary.json").read_text())
    t = np.loadtxt(tmp_path / "out7" / "trajectory.csv", delimiter=",", skiprows=1)[:, 0]
    assert s7["t_end_s"] == pytest.approx(20.0, abs=1e-9) and t[-1] == pytest.approx(20.0, abs=1e-9), s7["t_end_s"]
