"""The CasADi model (symgen.build) against an independent Pinocchio build of the same robot.

Compared at N_STATES random states per robot: H_s (centroidal map and pin.ccrba), H, J_g,
J_lm_v, J_lm_w, EE position and rotation, base CoM and attitude, link CoMs, and the
system CoM (which the model puts at the origin). Robots: the paper's xu2008, random valid
all-revolute robots n = 2..8 and random robots with prismatic joints n = 2..8.

Error measure: rel_err(A, B) = ||A - B||_max / max(1, ||B||_max), B the reference.
"""

import dataclasses

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

import symgen  # noqa: E402
from _helpers import FK_TERMS, ROBOTS, WorstErrors, make_robot, rel_err, random_states  # noqa: E402
from symgen.random_robot import random_robot_file  # noqa: E402
from symgen.reference.pinocchio_model import PinocchioReference  # noqa: E402

REL_TOL = 1e-10        # rel_err bound for every compared quantity
COM_ABS_TOL = 1e-12    # m: |system CoM| in Pinocchio at the configuration we build
N_STATES = 200         # random states per robot


def test_prismatic_joints_are_covered():
    kinds = [l.joint for _, n, p, s in ROBOTS for l in make_robot(n, p, s).links]
    assert kinds.count("prismatic") >= 5, kinds.count("prismatic")


def test_reference_detects_a_wrong_model():
    """The comparison can fail: a robot with one link mass changed disagrees clearly."""
    robot = symgen.load_robot("xu2008")
    ref = PinocchioReference(robot)
    links = list(robot.links)
    links[2] = dataclasses.replace(links[2], body=dataclasses.replace(links[2].body, mass=5.5))
    model = symgen.build(dataclasses.replace(robot, links=tuple(links)))
    q, th = next(random_states(robot, 1, 0))
    s = ref.evaluate(q, th)
    assert rel_err(np.array(model.Jg(q, th)), s.Jg) > 1e-4
    assert rel_err(np.array(model.Hs(q, th)), s.Hs) > 1e-4
    worst = WorstErrors("xu2008 with a heavier link")  # and the record test_agrees_with_pinocchio keeps fails
    worst.check_model(model, q, th, vars(s), FK_TERMS + ("Hs", "Jg"))
    with pytest.raises(AssertionError, match="'Jg'"):
        worst.assert_within(REL_TOL)


@pytest.mark.parametrize("rid,n,prismatic,seed", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_agrees_with_pinocchio(rid, n, prismatic, seed):
    robot = make_robot(n, prismatic, seed)
    model = symgen.build(robot)
    ref = PinocchioReference(robot)
    worst = WorstErrors(rid)
    for q, th in random_states(robot, N_STATES, 1000 + (seed or 0)):
        s = ref.evaluate(q, th)
        assert np.abs(s.com).max() < COM_ABS_TOL, s.com
        worst.check_model(model, q, th, vars(s), FK_TERMS + ("Hs", "H", "Jg", "Jlm_v", "Jlm_w"))
        worst.check("Hs_ccrba", np.array(model.Hs(q, th)), s.Hs_ccrba)
        st = model.step(quat=q, theta=th)  # the planner's one-call function, same quantities
        worst.check("step", np.concatenate([np.array(st[k]).ravel() for k in ("Hs", "H", "Jg", "Jlm_w", "p_e", "R_e", "r_0")]),
                    np.concatenate([x.ravel() for x in (s.Hs, s.H, s.Jg, s.Jlm_w, s.p_e, s.R_e, s.r_0)]))
    worst.assert_within(REL_TOL)
