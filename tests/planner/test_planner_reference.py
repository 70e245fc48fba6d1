"""The C runtime against the numpy reference planner (symgen/reference/planner_numpy.py) over
whole runs: every shipped scenario, solver variants, random robots in every mode.

Tolerance. Per logged quantity q (theta, qdot, quat, p_e, R_e, b, Aqdot, lam, sigma, p_d,
R_d) and row k:

    |q_c[k] - q_ref[k]| <= K_TOL * eps * C_k * scale_q,

eps the double epsilon, scale_q = max over the run of |q_c|, C_k = max over rows j <= k of
cond(M_c[j]) = (s_max^2 + lam^2) / (s_min^2 + lam^2), from the SVD of the task matrix A at
C's logged state j (M_c = A A^T + lam^2 I is what a step factorises; an error made at row j
is carried by the state to the rows after it, hence the running maximum). Statuses must be
equal row for row, the singular-region flags too except where sigma is within the
tolerance of epsilon.

Why K_TOL = 64: the two implementations round differently (numpy/LAPACK order vs the C
loops), and solving the normal equations amplifies a relative perturbation of the data by
cond(M_c): the forward error of a Cholesky solve is bounded by about c(m) eps cond(M_c)
with c(m) of order m^2 = 36 for the worst-case rounding (Higham, Accuracy and Stability
of Numerical Algorithms, 2nd ed., Thm 10.4 with the usual gamma_{m+1} bounds). Typical
rounding stays far below that bound: the worst ratio seen on this machine over every case
here is 1.6 (the test prints it). 64 ~ 2 m^2 is the worst-case constant with a margin of
40x over what is seen, while an algorithmic difference is far outside it (one inverse-
iteration sweep fewer gives a ratio of 1.8e9 on paper-4.1: test_tolerance_rejects_...).
"""
from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest

import symgen.reference.planner_numpy as ref
from agreement import EPS, conditioning, ratios, task_matrices
from symgen.cbind import planner as cplanner
from symgen.cbind.build import build_library
from symgen.planning import backends
from symgen.planning.modes import DESCRIBED_MODES, PAPER_MODES
from symgen.planning.scenario import SCENARIOS_DIR, available_scenarios, load_scenario, parse_scenario_text
from symgen.random_robot import random_robot
from symgen.robot_toml import robot_to_toml
from symgen.rotations import axis_angle_matrix, matrix_to_euler_zyx

K_TOL = 64.0
WORST: dict[str, tuple[float, str]] = {}     # case -> (worst ratio, quantity), printed at the end


def with_solver(text: str, **solver) -> str:
    for k, v in solver.items():
        text, n = re.subn(rf"(?m)^{k} = .*$", f"{k} = {json.dumps(v)}", text)
        assert n == 1, k
    return text


def compare(case: str, sc, c_log, ref_log) -> dict:
    """Assert the agreement stated above; return the ratios."""
    mode = sc.mode_info
    assert len(c_log["t"]) == len(ref_log["t"]), \
        f"{case}: C ran {len(c_log['t'])} rows, the reference {len(ref_log['t'])}"
    np.testing.assert_array_equal(c_log["status"], ref_log["status"], err_msg=f"{case}: statuses")
    cond = conditioning(sc, c_log, mode)
    C = np.maximum.accumulate(np.where(np.isfinite(cond), cond, np.inf))
    sigma_tol = K_TOL * EPS * C * max(np.abs(c_log["sigma"]).max(), 1.0)
    flips = (c_log["singular"] != ref_log["singular"]) & (np.abs(c_log["sigma"] - sc.epsilon) > sigma_tol)
    assert not flips.any(), f"{case}: singular-region flags differ at rows {np.flatnonzero(flips)[:10]}"
    r = ratios(c_log, ref_log, cond)
    if mode.m > sc.robot.n:
        # least squares (more task rows than joints): the true sigma is 0 at every state and
        # both estimates are rounding noise of sqrt(max(mu - lam^2, 0)), mu = lam^2 up to
        # eps |M_c|; each must stay below sqrt(K_TOL eps (s_max^2 + lam^2)) instead
        A = task_matrices(sc, c_log, mode)
        s_max = np.linalg.svd(A, compute_uv=False)[:, 0]
        bound = np.sqrt(K_TOL * EPS * (s_max ** 2 + np.asarray(c_log["lam"]) ** 2))
        for name, log in (("C", c_log), ("reference", ref_log)):
            assert np.all(np.abs(log["sigma"]) <= bound), f"{case}: {name} sigma above the rounding bound"
            if sc.damping == "constant":   # no estimate from the damped factor: 0 (docs/planner.md step 4)
                assert not np.any(np.asarray(log["sigma"])), f"{case}: {name} sigma not 0 with m > n"
        r["sigma"] = 0.0
    worst = max(r, key=r.get)
    WORST[case] = (r[worst], worst)
    bad = {k: v for k, v in r.items() if not v <= K_TOL}
    assert not bad, (f"{case}: C and the reference differ by more than {K_TOL:g} eps cond(M_c) scale "
                     f"(ratios {bad}; max cond(M_c) {np.nanmax(cond):.3g})")
    return r


@pytest.fixture(scope="module")
def c_build(tmp_path_factory):
    return tmp_path_factory.mktemp("reference_c")


# ------------------------------------------------------------------ shipped scenarios

CASES = [(name, {}) for name in available_scenarios()] + [
    ("paper-4.4", {"integrator": "rk4"}), ("paper-4.1", {"feedback_gain": 1.0}),
    ("paper-4.2", {"feedback_gain": 0.5, "integrator": "rk4"})]


def case_id(name, solver):
    return name + "".join(f"-{k}-{v}" for k, v in solver.items())


@pytest.mark.parametrize("name, solver", CASES, ids=[case_id(*c) for c in CASES])
def test_c_agrees_with_reference(c_build, name, solver):
    sc = parse_scenario_text(with_solver((SCENARIOS_DIR / f"{name}.toml").read_text(), **solver),
                             str(SCENARIOS_DIR / f"{name}.toml"), SCENARIOS_DIR)
    compare(case_id(name, solver), sc, backends.run(sc, "c", build_dir=c_build), ref.run(sc))


def test_tolerance_rejects_an_algorithmic_difference(c_build, monkeypatch):
    """The tolerance is not loose: the iterated estimate instead of the bound of
    docs/planner.md step 4 (paper 4.1, where the bound decides every step) is far outside it."""
    sc = load_scenario("paper-4.1")
    c_log = backends.run(sc, "c", build_dir=c_build)
    monkeypatch.setattr(ref, "sigma_bound", lambda L, lam_c2, eps: None)
    r = ratios(c_log, ref.run(sc), conditioning(sc, c_log, sc.mode_info))
    assert r["sigma"] > 1e6 * K_TOL, r


# ------------------------------------------------------------------ random robots


RANDOM_SOLVERS = {1: ("constant", "euler", 0.0), 2: ("adaptive", "euler", 0.0), 3: ("constant", "rk4", 0.0),
                  4: ("adaptive", "euler", 1.0), 5: ("constant", "euler", 0.5)}   # damping, integrator, K


def scenario_text(robot_file: str, mode: int, theta_deg, base_deg, target: list[str], solver) -> str:
    """A 1 s path (dt 0.01) for a random robot."""
    damping, integrator, gain = solver
    damp = "lambda = 0.02" if damping == "constant" else "lambda_max = 0.05"
    return "\n".join([
        f'name = "random-mode{mode}"', f'robot = "{robot_file}"', f"mode = {mode}",
        "[initial]", f"theta_deg = {list(theta_deg)}", f"base_euler_zyx_deg = {list(base_deg)}",
        "[target]", *target, "[timing]", "t_f = 1.0", "t_s = 0.25", "dt = 0.01",
        "[solver]", f'damping = "{damping}"', damp, "epsilon = 0.02", f'integrator = "{integrator}"',
        f"feedback_gain = {gain}", ""])


def random_scenarios(tmp_path, n: int, seed: int):
    """A random robot (rate limits widened so that the short paths run through) and one
    scenario per paper mode: 2 cm and 5 deg from a random start, base steered by 3 deg."""
    rng = np.random.default_rng(seed)
    robot = random_robot(n, seed)
    robot_file = f"{robot.name}.toml"
    (tmp_path / robot_file).write_text(re.sub(r"rate_limit = \S+", "rate_limit = 2000.0", robot_to_toml(robot)))
    theta_deg = rng.uniform(-60.0, 60.0, n).tolist()
    base_deg = rng.uniform(-10.0, 10.0, 3)
    start = parse_scenario_text(scenario_text(robot_file, 2, theta_deg, base_deg.tolist(),
                                              ["position_displacement = [0.0, 0.0, 0.0]"], RANDOM_SOLVERS[2]),
                                "start.toml", tmp_path)
    R_f = axis_angle_matrix(np.array([0.6, -0.48, 0.64]), np.radians(5.0)) @ start.R_e0
    targets = {"position": "position_displacement = [0.02, -0.01, 0.015]",
               "orientation": f"orientation_euler_zyx_deg = {np.degrees(matrix_to_euler_zyx(R_f)).tolist()}",
               "base": f"base_euler_zyx_deg = {(base_deg + [3.0, -2.0, 1.0]).tolist()}"}
    out = []
    for mode, solver in RANDOM_SOLVERS.items():
        info = start.modes[mode - 1]
        target = ([targets["position"]] if info.tracks_position else []) + \
            ([targets["orientation"]] if info.tracks_orientation else []) + \
            ([targets["base"]] if info.steers_base else [])
        out.append(parse_scenario_text(scenario_text(robot_file, mode, theta_deg, base_deg.tolist(), target, solver),
                                       str(tmp_path / f"mode{mode}.toml"), tmp_path))
    return out


@pytest.fixture(scope="module")
def random_robot_runs(tmp_path_factory):
    """The random robot's library, built with -DSYMGEN_TEST_MODES (the paper modes are the
    same rows there), its mode table, and per mode (paper and test-only; a test-only row
    runs the mode-2 scenario with the mode replaced: position target only) the scenario and
    a function that runs it in C."""
    from symgen.codegen import generator

    tmp = tmp_path_factory.mktemp("random_robot")
    scenarios = random_scenarios(tmp, 6, seed=11)
    gen = tmp / "generated" / scenarios[0].robot.name
    generator.write_folder(generator.generate(scenarios[0].robot, "double"), gen)
    lib = backends.c_library(scenarios[0], generated_dir=gen, defines=["SYMGEN_TEST_MODES"])
    table = cplanner.mode_table(lib)
    test_only = [m for m in table if m.id not in PAPER_MODES]
    scenarios += [dataclasses.replace(scenarios[1], mode=m.id, modes=table) for m in test_only]
    return table, {sc.mode: (sc, lambda sc=sc: backends.run_c(sc, generated_dir=gen, defines=["SYMGEN_TEST_MODES"]))
                   for sc in scenarios}


@pytest.mark.parametrize("mode", [1, 2, 3, 4, 5])
def test_random_robot_c_agrees_with_reference(random_robot_runs, mode):
    sc, c_run = random_robot_runs[1][mode]
    assert sc.mode == mode
    c_log = c_run()
    compare(f"random6_11 mode {mode}", sc, c_log, ref.run(sc))


def test_test_only_mode(random_robot_runs):
    """Adding a mode is one row of the C table: the test-only rows (-DSYMGEN_TEST_MODES) run
    in C and in the reference, which reads the row from the table and nothing else."""
    table, runs = random_robot_runs
    test_only = [m for m in table if m.id not in PAPER_MODES]
    assert test_only, "the -DSYMGEN_TEST_MODES build lists no test-only mode"
    for mode in test_only:
        sc, c_run = runs[mode.id]
        c_log = c_run()
        assert c_log["b"].shape == (len(c_log["t"]), mode.m), "b holds the mode's m rows"
        assert np.all(c_log["status"] == 0), f"mode {mode.id} stopped: {c_log['status'][-1]}"
        compare(f"random6_11 test-only mode {mode.id} ({mode.name}, m = {mode.m})", sc, c_log, ref.run(sc))
        # the end effector reaches the target (position tasks) as the paper modes do
        if mode.tracks_position:
            assert np.linalg.norm(c_log["p_e"][-1] - sc.p_target) < 1e-3


def test_described_modes_are_the_c_table(random_robot_runs):
    """symgen.planning.modes.DESCRIBED_MODES (what Python uses without a C build) is the C
    table's paper rows, and a plain build has no test-only rows."""
    table, _ = random_robot_runs
    assert tuple(m for m in table if m.id in PAPER_MODES) == DESCRIBED_MODES
    assert cplanner.mode_table(build_library(None)) == DESCRIBED_MODES


def test_report_worst_ratio():
    """Prints the worst ratio |c - ref| / (eps C_k scale) of the cases above (run with -s)."""
    assert WORST, "no comparison ran"
    case, (r, key) = max(WORST.items(), key=lambda kv: kv[1][0])
    print(f"\nC vs reference: worst ratio {r:.3g} (of the allowed {K_TOL:g}) in {case}, {key}; "
          f"{len(WORST)} cases")
    assert r <= K_TOL
