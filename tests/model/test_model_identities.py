"""The model computes H_s, H and J_Tw from composite bodies (O(n)); the paper states them
through H_w and H_wphi (eqs. (2)-(5)). Both forms must agree at random states."""
import numpy as np

import symgen
from _helpers import ROBOTS, make_robot, random_states, rel_err
from symgen.rotations import skew

TOL = 1e-12  # same expressions up to round-off: rel_err against max(1, |reference|)


def test_composite_form_equals_the_papers_equations():
    worst = 0.0
    for _, n, prismatic, seed in ROBOTS:
        robot = make_robot(n, prismatic, seed)
        model = symgen.build(robot)
        M = robot.total_mass
        for q, th in random_states(robot, 20, 7 + n):
            r0 = np.array(model.fk(q, th)[0]).ravel()
            S = skew(-r0)  # ~r_0g
            Hw, Hwphi, JTw = (np.array(f(q, th)) for f in (model.Hw, model.Hwphi, model.JTw))
            worst = max(worst, rel_err(model.Hs(q, th), M * S @ S + Hw),        # eq. (4)-(5)
                        rel_err(model.H(q, th), Hwphi - S @ JTw))
    assert worst <= TOL, worst
