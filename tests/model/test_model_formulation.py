"""The cheaper formulation of the model's terms (symgen/model.py), piece by piece, at random
states against the plain formulas it replaces (numpy): the symmetric inertia rotation (with
the principal-value split for diagonal inertias), Rodrigues' rotation entry by entry, the
exact constants, and J_g with eq. (6) substituted against eq. (7) composed from the model's
own J_m, J_b, J_lm_v, J_lm_w. The end-to-end checks against the independent references are
test_model_numpy.py, test_pinocchio.py and test_trees.py."""
import casadi as ca
import numpy as np
import pytest

import symgen
from symgen import model
from symgen.random_robot import random_robot, random_tree
from symgen.rotations import axis_angle_matrix, quat_to_matrix

RNG = np.random.default_rng(20261219)
N_STATES = 200


def random_rotation(rng):
    q = rng.normal(size=4)
    return quat_to_matrix(q / np.linalg.norm(q))


INERTIAS = {
    "diagonal, distinct": np.diag([0.3, 0.2, 0.1]),
    "diagonal, two equal (symmetric body)": np.diag([0.15, 0.15, 0.075]),
    "diagonal, two equal, first and last": np.diag([2.0, 1.0, 2.0]),
    "diagonal, all equal": np.diag([0.4, 0.4, 0.4]),
    "diagonal, zero": np.zeros((3, 3)),
    "full (products of inertia)": np.array([[30.0, 0.26, 0.37], [0.26, 28.0, -0.29], [0.37, -0.29, 32.0]]),
}


@pytest.mark.parametrize("name", list(INERTIAS))
def test_rotated_inertia_matches_the_plain_product(name):
    D = INERTIAS[name]
    R = ca.SX.sym("R", 3, 3)
    f = ca.Function("f", [R], [model.rotated_inertia(R, D)])
    scale = max(1.0, float(np.abs(D).max()))
    for _ in range(N_STATES):
        Q = random_rotation(RNG)
        got = np.array(f(Q))
        want = Q @ D @ Q.T
        assert np.abs(got - want).max() <= 1e-14 * scale   # rounding of a few terms
        assert np.array_equal(got, got.T)                     # symmetric by construction


def test_rotated_inertia_uses_one_outer_product_for_a_symmetric_body():
    R = ca.SX.sym("R", 3, 3)
    sym = ca.Function("f", [R], [model.rotated_inertia(R, INERTIAS["diagonal, two equal (symmetric body)"])])
    dis = ca.Function("f", [R], [model.rotated_inertia(R, INERTIAS["diagonal, distinct"])])
    # one outer product: 3 scaled entries and 6 products; the distinct case twice that and the adds
    assert sym.n_instructions() < dis.n_instructions()


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, -1], [0, -1, 0],
                                  [0.6, 0.0, 0.8], [0.48, -0.6, 0.64]])
def test_axis_rot_matches_rodrigues(axis):
    q = ca.SX.sym("q")
    f = ca.Function("f", [q], [model.axis_rot(np.array(axis, dtype=float), ca.cos(q), ca.sin(q))])
    for angle in RNG.uniform(-7, 7, N_STATES):
        got = np.array(f(angle))
        assert np.abs(got - axis_angle_matrix(axis, angle)).max() <= 4e-16 * 4
    if sorted(np.abs(axis)) == [0, 0, 1]:
        i = int(np.argmax(np.abs(axis)))
        assert np.array(f(0.3))[i, i] == 1.0   # exactly, not cos + (1 - cos)


def test_exact_makes_only_near_integers_exact():
    tiny = np.cos(np.pi / 2)   # 6.1e-17
    out = model.exact([tiny, -tiny, 1 - 2e-16, -1 + 2e-16, 1e-12, 0.5, 1 - 1e-12])
    assert out.tolist() == [0.0, 0.0, 1.0, -1.0, 1e-12, 0.5, 1 - 1e-12]


def step_constants(robot):
    f = model.build(robot).step
    return [f.instruction_constant(k) for k in range(f.n_instructions())
            if f.instruction_id(k) == ca.OP_CONST]


def test_no_rounding_residue_constants_in_the_step():
    """The paper robot's frames turn by +-90 deg: cos(pi/2) = 6.1e-17 must not appear."""
    robot = symgen.load_robot("xu2008")
    consts = np.array(step_constants(robot))
    for t in (0.0, 1.0, -1.0):
        near = np.abs(consts - t) <= model.EXACT_TOL
        assert np.all(consts[near] == t), consts[near]


ROBOTS = {
    "xu2008": lambda: symgen.load_robot("xu2008"),
    "dualarm": lambda: symgen.load_robot("dualarm"),
    "random n=5, prismatic": lambda: random_robot(5, seed=3, prismatic=True),
    "random n=8": lambda: random_robot(8, seed=4),
    "tree, prismatic and mimic joints": lambda: random_tree(9, seed=5, prismatic=True, mimic=True),
    "tree, default end effectors": lambda: random_tree(7, seed=6, effectors=False),
}


@pytest.mark.parametrize("label", list(ROBOTS))
def test_jg_equals_eq7_composed_from_the_models_own_terms(label):
    robot = ROBOTS[label]()
    seed = len(label)
    m = model.build(robot)
    rng = np.random.default_rng(100 + seed)
    for _ in range(40):
        q = rng.normal(size=4)
        th = rng.uniform(-np.pi, np.pi, robot.n)
        Jm, Jb = np.array(m.Jm(q, th)), np.array(m.Jb(q, th))
        Jlm = np.vstack([np.array(m.Jlm_v(q, th)), np.array(m.Jlm_w(q, th))])
        want = Jm + Jb @ Jlm   # eq. (7), every end effector's block: J_b is 6k x 6
        got = np.array(m.Jg(q, th))
        assert np.abs(got - want).max() <= 1e-13 * max(1.0, np.abs(want).max())


@pytest.mark.parametrize("label", list(ROBOTS))
def test_trig_input_gives_the_same_terms(label):
    """The generated C's functions take cos and sin of the joints as a third input (the glue
    computes them with symgen_sincos): given the same cos and sin values, every output equals
    the Python Model's, bit for bit (the same graph with an input where cos/sin nodes were)."""
    import math

    robot = ROBOTS[label]()
    plain = model.build(robot).functions
    ex = model.expressions(robot, trig_input=True)
    cols = model.trig_columns(robot)
    for c in cols:   # the columns listed are those of links that rotate by theta_c itself
        links = [i for i, l in enumerate(robot.links) if robot.tree.coord[i][0] == c and l.kind.rotates]
        assert any(robot.tree.coord[i][1] in (None, 1.0) and robot.tree.coord[i][2] in (None, 0.0) for i in links)
    rng = np.random.default_rng(len(label) + 7)
    for name, outs in model.FUNCTION_OUTPUTS.items():
        f = model.function(ex, name, outs)
        assert f.name_in() == ["quat", "theta", "trig"]
        for _ in range(10):
            q = rng.normal(size=4)
            th = rng.uniform(-4, 4, robot.n)
            trig = [0.0] * (2 * robot.n)
            for c in cols:
                trig[2 * c], trig[2 * c + 1] = math.cos(th[c]), math.sin(th[c])
            a, b = plain[name](q, th), f(q, th, trig)
            a, b = (a, b) if isinstance(a, (list, tuple)) else ([a], [b])
            for x, y in zip(a, b):
                assert np.array_equal(np.array(x), np.array(y)), (name, label)


def test_trig_columns_leave_out_prismatic_and_scaled_mimic_joints():
    seen_prismatic = seen_scaled = False
    for seed in range(12):
        robot = random_tree(9, seed=seed, prismatic=True, mimic=True)
        cols = set(model.trig_columns(robot))
        rot_plain, rot_scaled = set(), set()
        for i, link in enumerate(robot.links):
            col, mult, off = robot.tree.coord[i]
            if link.kind.rotates:
                (rot_plain if mult is None or (mult == 1.0 and off == 0.0) else rot_scaled).add(col)
        assert cols == rot_plain
        seen_prismatic |= len(cols) < robot.n and bool(set(range(robot.n)) - rot_plain - rot_scaled)
        seen_scaled |= bool(rot_scaled - rot_plain)
    assert seen_prismatic and seen_scaled   # both cases occurred among the robots checked
