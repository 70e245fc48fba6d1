"""The Python API at its edges (an audit of docs/api.md in a user's script): a Scenario given
another robot with dataclasses.replace plans that robot in both backends; a Robot changed in
Python gets the robot file's checks before a model is built; one end-effector name given as
a string is that name."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import symgen
from symgen.planning.backends import run as run_backend
from symgen.planning.scenario import load_scenario
from symgen.robot import Body, RobotError

SMALL_TREE = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
# the C and Python planners on one robot (docs/planner.md: their runs agree to rounding)
BACKENDS_ABS_TOL = 1e-10


def _heavier(robot, factor: float):
    return dataclasses.replace(robot, links=tuple(dataclasses.replace(l, body=Body(l.body.mass * factor, l.body.inertia))
                                                  for l in robot.links))


def test_a_scenario_given_another_robot_plans_that_robot_in_both_backends():
    """The Python backend kept the old robot's model (sc.model) and planned the old robot, bit
    for bit, while the C backend generated the new one: 5.5e-3 rad apart, or one run
    stopped and the other not."""
    sc = load_scenario("paper-4.1")
    heavy = _heavier(sc.robot, 3.0)
    sc2 = dataclasses.replace(sc, robot=heavy)
    assert sc2.model.robot.content_sha256() == heavy.content_sha256()
    assert dataclasses.replace(sc, name="x").model is sc.model   # the same robot: the same model
    before, py, c = run_backend(sc, "python"), run_backend(sc2, "python"), run_backend(sc2, "c")
    assert np.abs(py["theta"] - before["theta"]).max() > 1e-3
    assert py["theta"].shape == c["theta"].shape and np.abs(py["theta"] - c["theta"]).max() < BACKENDS_ABS_TOL


@pytest.mark.parametrize("change,field,why", [
    (lambda r: dataclasses.replace(r, links=(dataclasses.replace(r.links[0], axis=2 * r.links[0].axis),) + r.links[1:]),
     "link[0].axis", "must be a unit vector"),
    (lambda r: dataclasses.replace(r, base=Body(-150.0, r.base.inertia)), "base.mass", "must be > 0"),
    (lambda r: dataclasses.replace(r, links=r.links[:1] + (dataclasses.replace(
        r.links[1], rotation=np.diag([1.0, 1.0, -1.0])),) + r.links[2:]), "link[1].rotation", "determinant -1"),
    (lambda r: dataclasses.replace(r, links=r.links[:2] + (dataclasses.replace(
        r.links[2], body=Body(1.0, np.diag([1.0, 1.0, 3.0]))),) + r.links[3:]), "link[2].inertia", "triangle"),
    (lambda r: dataclasses.replace(r, links=r.links[:3] + (dataclasses.replace(r.links[3], limits=(1.0, -1.0)),)
                                   + r.links[4:]), "link[3].limits", "lower limit must be below"),
])
def test_a_robot_changed_in_python_gets_the_files_checks(change, field, why):
    """A doubled axis built a model whose R_e had determinant 2.3; a negative base mass gave a
    negative total mass and built."""
    bad = change(symgen.load_robot("xu2008"))
    with pytest.raises(RobotError) as e:
        symgen.build(bad)
    assert any(f == field and why in w for f, w in e.value.problems), e.value.problems


def test_build_of_a_name_says_a_robot_is_needed():
    with pytest.raises(TypeError, match="a symgen Robot is needed .*got str 'xu2008'"):
        symgen.build("xu2008")


@pytest.mark.parametrize("path", ["xu2008", SMALL_TREE])
def test_one_end_effector_name_as_a_string(path):
    """end_effectors="tool" was taken letter by letter (five 'no link named' lines)."""
    name = "B6" if path == "xu2008" else "tool"
    assert symgen.load_robot(path, name).end_effectors == [name]


@pytest.mark.parametrize("change,field", [
    (dict(quat0=np.array([2.0, 0.0, 0.0, 0.0])), "initial.base_euler_zyx_deg"),
    (dict(quat0=np.array([np.nan, 0.0, 0.0, 1.0])), "initial.base_euler_zyx_deg"),
    (dict(theta0=np.full(6, np.nan)), "initial.theta_deg"),
    (dict(theta0=np.zeros(5)), "initial.theta_deg"),
])
def test_a_start_set_in_python_is_refused_alike_for_both_backends(change, field):
    """Python normalised a non-unit quat0 the C refused; a NaN theta0 was a ValueError about a
    rotation, a short one numpy's broadcast error. A ScenarioError naming the field now, as
    the C backend's."""
    from symgen.planning.scenario import ScenarioError

    sc = load_scenario("paper-4.1")
    with pytest.raises(ScenarioError) as e:
        dataclasses.replace(sc, **change)
    assert [f for f, _ in e.value.problems] == [field], e.value.problems
