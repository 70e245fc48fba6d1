"""Scenarios with several end effectors (issue 11 point 4): the [[target]] format, its
one-line errors, and the C planner against the numpy reference on the dual-arm robot in
the modes the shipped scenarios do not cover (the tolerance contract of
tests/planner/test_planner_reference.py: |q_c - q_ref| <= 64 eps C_k scale_q)."""
from __future__ import annotations

import numpy as np
import pytest

import symgen.reference.planner_numpy as ref
from agreement import conditioning, ratios
from symgen.planning import backends
from symgen.planning.scenario import SCENARIOS_DIR, ScenarioError, load_scenario, parse_scenario_text

K_TOL = 64.0
THETA = str([0.0, 47.72, -43.82, 0.0, -93.91, 0.0, 30.0] * 2)
HEAD = f'''name = "t"
robot = "dualarm"
mode = {{mode}}
[initial]
theta_deg = {THETA}
[timing]
t_f = 2.0
t_s = 0.5
dt = 0.01
[solver]
damping = "constant"
lambda = 0.01
epsilon = 1e-3
'''
LEFT = '[[target]]\nend_effector = "left_tool"\nposition_displacement = [-0.02, 0.01, -0.03]\norientation_euler_zyx_deg = [5.0, -28.0, 88.0]\n'
RIGHT = '[[target]]\nend_effector = "right_tool"\nposition_displacement = [-0.02, -0.01, -0.03]\norientation_euler_zyx_deg = [-5.0, -28.0, 92.0]\n'


def parse(mode: int, targets: str, head: str = HEAD):
    return parse_scenario_text(head.format(mode=mode) + targets, "t.toml", SCENARIOS_DIR)


def problems(mode: int, targets: str, head: str = HEAD) -> dict:
    with pytest.raises(ScenarioError) as e:
        parse(mode, targets, head)
    for line in e.value.lines():
        assert line.startswith("t.toml: ") and "\n" not in line, line
    return dict(e.value.problems)


def test_shipped_dualarm_scenarios_resolve_every_end_effector():
    sc = load_scenario("dualarm-pose-balance")
    assert sc.k == 2 and sc.p_targets.shape == (2, 3) and sc.R_targets.shape == (2, 3, 3)
    np.testing.assert_allclose(sc.p_targets[0], sc.p_e0_ee[0] + [-0.10, 0.10, -0.25], atol=1e-15)
    # the balance arm is not tracked: its target is its start pose
    np.testing.assert_array_equal(sc.p_targets[1], sc.p_e0_ee[1])
    np.testing.assert_array_equal(sc.R_targets[1], sc.R_e0_ee[1])
    both = load_scenario("dualarm-dual-pose")
    assert both.position_target_kinds == ("displacement", "displacement")
    assert not np.allclose(both.p_targets[1], both.p_e0_ee[1])


def test_target_errors_name_the_field():
    assert "no end effector named 'elbow'" in problems(8, LEFT.replace("left_tool", "elbow") + RIGHT)["target[0].end_effector"]
    # a typo (an audit's "left_tol"): the closest name, and no second line that left_tool's
    # target is missing
    typo = problems(8, LEFT.replace("left_tool", "left_tol") + RIGHT)
    assert typo == {"target[0].end_effector": "no end effector named 'left_tol' (did you mean 'left_tool'? the robot "
                                              "has left_tool, right_tool)"}, typo
    assert "target" in problems(8, LEFT.replace("left_tool", "elbow") + RIGHT)   # nothing close: both said
    assert "already has a target" in problems(8, LEFT + LEFT + RIGHT)["target[1].end_effector"]
    assert "right_tool" in problems(8, LEFT)["target"]
    assert "does not track 'right_tool'" in problems(7, LEFT + RIGHT)["target[1].end_effector"]
    assert "orientation" in problems(8, LEFT + RIGHT.replace("orientation_euler_zyx_deg = [-5.0, -28.0, 92.0]\n", ""))[
        "target[1].orientation_euler_zyx_deg"]
    assert "unknown field" in problems(8, LEFT + RIGHT.replace("[[target]]\n", "[[target]]\nbogus = 1\n"))["target[1].bogus"]
    # the single-table form cannot give the second arm its target
    table = "[target]\nposition_displacement = [0.0, 0.0, -0.01]\norientation_euler_zyx_deg = [0.0, -30.0, 90.0]\n"
    assert "one [[target]] table per end effector" in problems(8, table)["target"]
    # a steered base: its own table without end_effector, nothing else in it
    assert "base attitude" in problems(4, '[[target]]\nend_effector = "left_tool"\nposition = [1.5, 0.37, 1.0]\n')["target"]
    assert "only base_euler_zyx_deg" in problems(
        4, '[[target]]\nend_effector = "left_tool"\nposition = [1.5, 0.37, 1.0]\n'
           '[[target]]\nbase_euler_zyx_deg = [1.0, 0.0, 0.0]\nposition = [0.0, 0.0, 0.0]\n')["target[1].position"]


def test_two_arm_mode_on_a_one_arm_robot_is_refused():
    head = HEAD.replace('robot = "dualarm"', 'robot = "xu2008"').replace(THETA, "[0.0, 47.72, -43.82, 0.0, -93.91, 0.0]")
    line = problems(8, "[target]\nposition_displacement = [0.0, 0.0, -0.01]\n", head)["mode"]
    assert "needs 2 end effectors" in line and "has 1" in line


CASES = {
    "mode 1 (left pose, base free; table form)": (1, "[target]\nposition_displacement = [-0.02, 0.01, -0.03]\n"
                                                     "orientation_euler_zyx_deg = [5.0, -28.0, 88.0]\n"),
    "mode 4 (left position, base steered)": (4, '[[target]]\nend_effector = "left_tool"\n'
                                                'position_displacement = [-0.02, 0.01, -0.03]\n'
                                                '[[target]]\nbase_euler_zyx_deg = [1.0, -0.5, 0.5]\n'),
    "mode 8 with feedback and RK4": (8, LEFT + RIGHT),
}


@pytest.mark.parametrize("case", list(CASES))
def test_c_agrees_with_reference_on_the_dual_arm(case):
    mode, targets = CASES[case]
    head = HEAD + ("feedback_gain = 1.0\nintegrator = \"rk4\"\n" if "RK4" in case else "")
    sc = parse(mode, targets, head)
    c_log, r_log = backends.run(sc, "c"), ref.run(sc)
    assert len(c_log["t"]) == len(r_log["t"]) == sc.steps + 1
    np.testing.assert_array_equal(c_log["status"], r_log["status"])
    np.testing.assert_array_equal(c_log["singular"], r_log["singular"])
    r = ratios(c_log, r_log, conditioning(sc, c_log, sc.mode_info))
    assert {"p_e_ee", "R_e_ee", "p_d_ee", "R_d_ee"} <= set(r), r.keys()
    assert max(r.values()) <= K_TOL, (case, r)
    # the tracked end effector reaches its target (2 cm, 2 s)
    p_t, _ = sc.targets()
    assert np.linalg.norm(c_log["p_e_ee"][-1, 0] - p_t[0]) < 1e-3


URDF = SCENARIOS_DIR.parents[1] / "tests" / "data" / "urdf" / "small_tree.urdf"


def test_urdf_robot_in_a_scenario_with_chosen_end_effectors():
    """A scenario's robot may be a URDF file (root link = the free-floating base) and
    `end_effectors` picks and orders its end effectors; C and the reference agree on it
    (mode 2, base held: 6 rows on 3 joints, the least-squares case, a preflight warning)."""
    from symgen.planning import preflight

    text = (f'name = "urdf"\nrobot = "{URDF}"\nend_effectors = ["finger"]\nmode = 2\n'
            "[initial]\ntheta_deg = [10.0, 20.0, 0.05]\n[target]\nposition_displacement = [0.0, 0.0, -0.01]\n"
            "[timing]\nt_f = 0.5\nt_s = 0.1\ndt = 0.01\n"
            '[solver]\ndamping = "constant"\nlambda = 0.05\nepsilon = 1e-3\n')
    sc = parse_scenario_text(text, "urdf.toml", SCENARIOS_DIR)
    assert sc.robot.end_effectors == ["finger"] and sc.k == 1 and sc.robot.n == 3
    assert [f for f, _ in preflight.warnings(sc)] == ["mode"] and not preflight.problems(sc)
    c_log, r_log = backends.run(sc, "c"), ref.run(sc)
    np.testing.assert_array_equal(c_log["status"], r_log["status"])
    r = ratios(c_log, r_log, conditioning(sc, c_log, sc.mode_info))
    # m > n: A has rank <= n < m, so sigma is 0 at every step, without an estimate (docs/planner.md
    # step 4; an estimate from the damped factor was up to 1.8e-3 with the flag off on an audit's robot)
    for log in (c_log, r_log):
        assert not np.any(np.asarray(log["sigma"])) and np.all(np.asarray(log["singular"]) == 1)
    assert max(r.values()) <= K_TOL, r
    bad = text.replace('end_effectors = ["finger"]', 'end_effectors = ["no_such_link"]')
    with pytest.raises(ScenarioError) as e:
        parse_scenario_text(bad, "urdf.toml", SCENARIOS_DIR)
    assert "no_such_link" in str(e.value) and len(e.value.problems) == 1, e.value.problems


def test_unreachable_target_of_one_arm_is_refused_with_its_reach():
    """The reach bound is per end effector on a tree (its own chain, robot.chain_lengths):
    a right-tool target 5 m out is refused naming that table, within the whole-tree bound."""
    from symgen.planning import preflight

    far = RIGHT.replace("position_displacement = [-0.02, -0.01, -0.03]", "position = [0.0, -5.0, 0.0]")
    sc = parse(8, LEFT + far)
    found = dict(preflight.problems(sc))
    assert list(found) == ["target[right_tool].position"], found
    assert "5 m from the system centre" in found["target[right_tool].position"]
    own, whole = preflight.reach_bound_of(sc.robot, 1), preflight.reach_bound(sc.robot)
    assert own < 5.0 < whole       # the whole-tree bound would have let it through
    assert not preflight.problems(parse(8, LEFT + RIGHT))


def test_a_bad_robot_or_mode_is_reported_alone():
    """A robot that does not load, or an unknown mode: that one problem, not follow-on
    complaints about every [[target]] (which are read against the mode and the robot's end
    effectors)."""
    assert set(problems(8, LEFT + RIGHT, HEAD.replace('robot = "dualarm"', 'robot = "no_such_robot"'))) == {"robot"}
    assert set(problems(6, LEFT + RIGHT)) == {"mode"}
