"""The whole-path NLP optimizer (symgen/nlp): acceptance on the paper's robot, infeasible
requests, the assembled derivatives, scenario validation, and the C playback against the
Python integration.

The acceptance numbers are the *verified* ones: the optimized joint table integrated again
by symgen.nlp.verify (RK4 on the scenario's 0.01 s grid, the model's J_lm_w Function),
which shares no code with the NLP's integrator."""
from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from symgen.nlp import optimize as nlp_optimize
from symgen.nlp.cli import run as cli_run
from symgen.nlp.config import NLPOptions, load_nlp_scenario, parse_nlp_scenario_text
from symgen.nlp.optimize import NLPStatus, optimize
from symgen.nlp.problem import Transcription
from symgen.nlp.verify import JointTable, integrate
from symgen import runlog
from symgen.planning.backends import run as run_backend
from symgen.planning.output import summarize
from symgen.planning.scenario import ScenarioError, load_scenario
from symgen.rotations import euler_zyx_to_matrix, quat_to_euler_zyx_deg

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "symgen" / "scenarios"


@pytest.fixture(scope="module")
def pose_base():
    nsc = load_nlp_scenario("paper-nlp-pose-base")
    return nsc, optimize(nsc)


@pytest.fixture(scope="module")
def min_disturbance():
    nsc = load_nlp_scenario("paper-nlp-min-disturbance")
    return nsc, optimize(nsc)


def _report(res, label):
    ip = res.summary["nlp"]["ipopt"]
    print(f"\n{label}: {ip['ipopt_status']}, {ip['total_iterations']} iterations, "
          f"{ip['total_solve_time_s']:.2f} s IPOPT")


# ---------------------------------------------------------------- acceptance


def test_pose_base_acceptance(pose_base):
    nsc, res = pose_base
    _report(res, "pose+base")
    sc = nsc.scenario
    assert res.status == NLPStatus.OK, res.message
    # the scenario is the one the issue states
    assert np.allclose(np.degrees(sc.theta0), [0, 47.72, -43.82, 0, -93.91, 0])
    assert np.allclose(quat_to_euler_zyx_deg(sc.quat0), [5, 5, -5])
    assert np.allclose(sc.p_target, [1.51068, 0.05634, 0.71712])
    assert np.allclose(sc.R_target, euler_zyx_to_matrix(np.radians([31.44, -20.31, 153.12])))
    assert np.allclose(nsc.nlp.quat_base_target, [1, 0, 0, 0])
    v = res.summary["verification"]
    assert v["passed"]
    assert v["substeps_per_interval"] == v["steps"] // nsc.nlp.intervals   # a count (held a dict)
    assert v["ee_final_position_error_m"] <= 1e-4
    assert v["ee_final_orientation_error_deg"] <= 0.01
    assert v["base_final_attitude_error_deg"] <= 0.01
    assert v["max_rate_ratio"] <= 1.0 and v["joint_limit_margin"] >= 0.0
    # the summary (same keys as symgen plan's) holds the verified numbers
    s = res.summary
    assert s["ee_final_position_error_m"] == pytest.approx(v["ee_final_position_error_m"], rel=1e-6, abs=1e-12)
    assert abs(s["base_final_attitude_error_deg"]) <= 0.01
    assert max(abs(x) for x in s["base_euler_zyx_final_deg"]) <= 0.01
    ip = s["nlp"]["ipopt"]
    assert ip["constraint_violation"] < 1e-8
    assert ip["iterations"] > 0 and ip["solve_time_s"] > 0


def test_min_disturbance_acceptance(min_disturbance):
    nsc, res = min_disturbance
    _report(res, "min-disturbance")
    assert res.status == NLPStatus.OK, res.message
    # scenario 4.1's start and target
    sc41 = load_scenario("paper-4.1")
    sc = nsc.scenario
    assert np.allclose(sc.theta0, sc41.theta0) and np.allclose(sc.quat0, sc41.quat0)
    assert np.allclose(sc.p_target, sc41.p_target) and np.allclose(sc.R_target, sc41.R_target)
    # mode 1's straight-line DLS result, t_f 20 s, as symgen plan summarizes it
    dls = np.abs(summarize(sc41, run_backend(sc41, "python"), "python")["base_euler_zyx_max_change_deg"])
    assert dls.max() > 1.0                                  # the paper's drift of a few degrees
    v = res.summary["verification"]
    assert v["passed"]
    assert v["substeps_per_interval"] == v["steps"] // nsc.nlp.intervals   # a count (held a dict)
    assert v["ee_final_position_error_m"] <= 1e-4
    assert v["ee_final_orientation_error_deg"] <= 0.01
    # the verification's value is signed like the summary's (it was |.|, the same name with
    # two meanings in one summary.json: a re-audit), and the same
    assert np.allclose(res.summary["base_euler_zyx_max_change_deg"], v["base_euler_zyx_max_change_deg"],
                       rtol=1e-9, atol=1e-12)
    nlp = np.abs(res.summary["base_euler_zyx_max_change_deg"])
    print(f"max base change per Euler angle: DLS {dls.round(4)} deg, NLP {nlp.round(5)} deg, "
          f"ratio {(dls / nlp).round(1)}")
    assert np.all(nlp * 10.0 <= dls)


def test_outputs_match_symgen_plan(tmp_path, min_disturbance):
    """symgen optimize writes what symgen plan writes (same CSV columns, same summary keys)."""
    from symgen.planning.output import columns

    nsc, res = min_disturbance
    sc41 = load_scenario("paper-4.1")
    plan_keys = set(summarize(sc41, run_backend(sc41, "python"), "python"))
    assert plan_keys <= set(res.summary)
    from symgen.nlp.cli import write_knots_csv
    from symgen.planning.output import write_trajectory_csv

    write_trajectory_csv(tmp_path / "trajectory.csv", nsc.scenario, res.log)
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == columns(nsc.scenario.robot.joint_kinds)
    write_knots_csv(tmp_path / "knots.csv", nsc, res.solution)
    knots = np.loadtxt(tmp_path / "knots.csv", delimiter=",", skiprows=1)
    assert knots.shape == (nsc.nlp.intervals + 1, 1 + 3 * nsc.scenario.robot.n)


def test_run_log_matches_planner():
    """The NLP's run log (pose, J_g qdot, the planner's path and task velocity) computed on a
    DLS run reproduces the planner's own log of that run."""
    from symgen.nlp.optimize import run_log

    nsc = load_nlp_scenario("paper-nlp-min-disturbance")
    sc = nsc.scenario
    log = run_backend(sc, "python")
    mine = run_log(nsc, log["t"], log["theta"], log["qdot"], log["quat"], sc.quat0)
    for k in ("p_e", "R_e", "p_d", "R_d", "b", "Aqdot"):
        assert np.abs(mine[k][:-1] - log[k][:-1]).max() <= 1e-12, k


# ---------------------------------------------------------------- run logs


def test_run_log_written_and_replayed(tmp_path, capsys):
    """symgen optimize warm-started from a planner run log (paper-4.1, the same start, target
    and horizon) writes DIR/runlog.npz (backend "nlp"), which `symgen simulate --runlog DIR`
    replays on its exact piecewise-quadratic joint path."""
    sc41 = load_scenario("paper-4.1")
    planned = runlog.save(tmp_path / "plan", run_backend(sc41, "python"), robot=sc41.robot, scenario=sc41,
                          backend="python")
    rc, s = _cli(SCENARIOS / "paper-nlp-min-disturbance.toml", tmp_path / "out", warm_start=planned.parent)
    assert rc == 0, s["message"]
    ws = s["nlp"]["warm_start"]
    assert ws["used"] == "dls" and ws["requested"] == "runlog" and ws["dls_source"] == str(planned)
    rl = runlog.load(tmp_path / "out")
    m = rl.meta
    assert (m["backend"], m["status"], m["status_code"], m["scenario"]) == ("nlp", "OK", 0, "paper-nlp-min-disturbance")
    assert m["dt"] == s["verification"]["dt_s"] and rl.robot.sha256 == sc41.robot.sha256
    assert rl.t[-1] == pytest.approx(20.0) and rl.complete
    np.testing.assert_allclose(rl.p_e[-1], s["ee_final_position_m"], rtol=1e-11, atol=0)

    pytest.importorskip("mujoco")
    from symgen.cli import main as symgen_main

    assert symgen_main(["simulate", "--runlog", str(tmp_path / "out"), "--out", str(tmp_path / "sim"),
                        "--no-figures"]) == 0
    r = json.loads((tmp_path / "sim" / "replay_summary.json").read_text())
    assert r["producer"] == "nlp" and r["interpolation"] == "hermite" and r["rows"] == len(rl.t)
    # the NLP's base is still to 1e-3 deg; MuJoCo agrees with its RK4 prediction far closer
    assert r["max_base_attitude_diff_deg"] <= 1e-5, r["max_base_attitude_diff_deg"]

    # a run of another horizon is refused as a warm start, before any solving
    other = runlog.save(tmp_path / "other", runlog.load(planned).head(501))
    capsys.readouterr()
    assert cli_run(__import__("argparse").Namespace(
        scenario="paper-nlp-min-disturbance", out=tmp_path / "x", no_figures=True, verbose=False,
        warm_start=other)) == 2
    assert (f"{other}: warm start: not a run of paper-nlp-min-disturbance: it ends at t = 5 s, "
            "the scenario at t_f = 20 s") in capsys.readouterr().err


# ---------------------------------------------------------------- infeasible requests


def _variant(tmp_path, base: str, replace: dict[str, str], name="variant.toml") -> Path:
    text = (SCENARIOS / f"{base}.toml").read_text()
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    p = tmp_path / name
    p.write_text(text)
    return p


def _cli(scenario: Path, out: Path, warm_start: Path | None = None) -> tuple[int, dict]:
    import argparse

    rc = cli_run(argparse.Namespace(scenario=str(scenario), out=out, no_figures=True, verbose=False,
                                    warm_start=warm_start))
    return rc, json.loads((out / "summary.json").read_text())


def test_unreachable_target_is_refused(tmp_path):
    p = _variant(tmp_path, "paper-nlp-pose-base", {"position = [1.51068, 0.05634, 0.71712]": "position = [5.0, 0.0, 0.0]"})
    rc, s = _cli(p, tmp_path / "out")
    assert rc == 1
    assert s["status"] == "UNREACHABLE" and s["status_code"] == int(NLPStatus.UNREACHABLE)
    assert s["complete"] is False and "reach" in s["message"]
    # the keys docs/nlp.md and docs/output.md give every summary (an audit: they were missing)
    assert s["stop"] is None and s["verification"] is None and s["mode"] == 1, s
    assert s["robot_sha256"] == load_scenario(str(p)).robot.sha256 and s["robot_source"], s


def test_rate_limits_too_tight(tmp_path):
    p = _variant(tmp_path, "paper-nlp-pose-base", {
        "intervals = 40": "intervals = 20\nrate_limit_scale = 0.02\nmax_iter = 200",
    })
    rc, s = _cli(p, tmp_path / "out")
    assert rc == 1
    assert s["status"] in ("NLP_INFEASIBLE", "NLP_FAILED", "NLP_LIMIT")
    assert s["complete"] is False
    assert s["nlp"]["ipopt"]["ipopt_status"] not in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    assert s["verification"]["passed"] is False       # what it got is also checked, and misses


# ---------------------------------------------------------------- derivatives, validation


@pytest.mark.parametrize("problem,deviation", [("pose+base", "max"), ("min-disturbance", "max"),
                                               ("min-disturbance", "integral"), ("track", "rate")])
def test_assembled_derivatives_match_casadi(problem, deviation):
    """The hand-assembled exact Hessian and Jacobian equal CasADi's AD of the same NLP."""
    base = "paper-nlp-pose-base" if problem == "pose+base" else "paper-nlp-min-disturbance"
    nsc = load_nlp_scenario(base)
    kw = dict(problem=problem, intervals=4, rk4_substeps=2)
    if problem == "pose+base":
        kw["quat_base_target"] = nsc.nlp.quat_base_target
    else:
        kw["deviation"] = deviation
    if problem == "track":
        kw["position_tolerance"], kw["orientation_tolerance"], kw["tube_points"] = 0.01, math.radians(1.0), 3
    nsc = dataclasses.replace(nsc, nlp=NLPOptions(**kw))
    tr = Transcription(nsc.scenario.model, nlp_optimize.targets_of(nsc), nsc.nlp)
    rng = np.random.default_rng(1)
    N, n = tr.N, tr.n
    qdd = 0.01 * rng.standard_normal((N, n))
    v = tr.initial_guess(*tr.propagate(qdd), qdd) + 1e-3 * rng.standard_normal(tr.nv)
    lam = rng.standard_normal(tr.G.shape[0])
    lf = ca.MX.sym("lf")
    lg = ca.MX.sym("lg", tr.G.shape[0])
    L = lf * tr.J + ca.dot(lg, tr.G)
    H_ad = ca.Function("h", [tr.V, lf, lg], [ca.triu(ca.hessian(L, tr.V)[0])])(v, 0.7, lam)
    H_as = tr.hess_lag(v, [], 0.7, lam)
    assert np.abs(np.array(ca.densify(H_ad - H_as))).max() <= 1e-12 * max(1.0, np.abs(np.array(H_ad)).max())
    J_ad = ca.Function("j", [tr.V], [ca.jacobian(tr.G, tr.V)])(v)
    g_as, J_as = tr.jac_g(v, [])
    assert np.abs(np.array(ca.densify(J_ad - J_as))).max() <= 1e-12 * max(1.0, np.abs(np.array(J_ad)).max())


def test_nlp_table_validation():
    text = (SCENARIOS / "paper-nlp-pose-base.toml").read_text()
    with pytest.raises(ScenarioError) as e:
        parse_nlp_scenario_text(text.replace('problem = "pose+base"', 'problem = "pose+base"\nbogus = 1'),
                                base_dir=SCENARIOS)
    assert "nlp.bogus" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        parse_nlp_scenario_text(text.replace("base_target_euler_zyx_deg = [0.0, 0.0, 0.0]\n", ""), base_dir=SCENARIOS)
    assert "nlp.base_target_euler_zyx_deg" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        parse_nlp_scenario_text(text.replace('problem = "pose+base"', 'problem = "pose+base"\ndeviation = "max"'),
                                base_dir=SCENARIOS)
    assert "nlp.deviation" in str(e.value)
    with pytest.raises(ScenarioError) as e:
        parse_nlp_scenario_text(text.split("[nlp]")[0], base_dir=SCENARIOS)
    assert "[nlp]" in str(e.value)
    for name in ("paper-nlp-pose-base", "paper-nlp-min-disturbance", "paper-nlp-track"):
        assert load_nlp_scenario(name).scenario.mode == 1
    # joint values in the table are in the joints' display units (deg/s^2 for revolute joints)
    acc = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
    nsc = parse_nlp_scenario_text(text.replace('problem = "pose+base"', f'problem = "pose+base"\naccel_limit_deg_s2 = {acc}'),
                                  base_dir=SCENARIOS)
    np.testing.assert_allclose(nsc.nlp.accel_limit, np.radians(acc), rtol=1e-15, atol=0)
    with pytest.raises(ScenarioError, match=r"nlp.accel_limit_deg_s2: must be a number or a list of 6"):
        parse_nlp_scenario_text(text.replace('problem = "pose+base"', 'problem = "pose+base"\naccel_limit_deg_s2 = [1.0]'),
                                base_dir=SCENARIOS)
    # a fraction of the robot's (hardware) rate limits: above 1 would plan beyond them
    with pytest.raises(ScenarioError, match=r"nlp.rate_limit_scale: must be <= 1"):
        parse_nlp_scenario_text(text.replace('problem = "pose+base"', 'problem = "pose+base"\nrate_limit_scale = 1.5'),
                                base_dir=SCENARIOS)


# ---------------------------------------------------------------- C playback


def _build(tmp_path_factory, folder: str, precision: str):
    playback = pytest.importorskip("symgen.nlp.playback")
    gen = REPO / "generated" / folder
    if not (gen / f"{folder.split('_')[0]}_model.h").is_file():
        pytest.skip(f"no generated model in {gen}")
    return playback, playback.build_library(gen, tmp_path_factory.mktemp(f"playback_{precision}"), precision)


@pytest.fixture(scope="module")
def lib_double(tmp_path_factory):
    return _build(tmp_path_factory, "xu2008", "double")


@pytest.mark.parametrize("integrator", ["rk4", "euler"])
def test_playback_c_matches_python(lib_double, pose_base, integrator):
    playback, lib = lib_double
    nsc, res = pose_base
    sol, sc = res.solution, nsc.scenario
    out = playback.play(lib, "xu2008_model", sol.t, sol.theta, sol.qdot, sc.quat0, sc.dt, integrator)
    assert out["status"] == 0 and out["steps"] == sc.steps
    ts, theta, qdot, quat = integrate(sc.model, JointTable(sol.t, sol.theta, sol.qdot), sc.quat0, sc.dt,
                                      sc.steps, integrator)
    err_q = np.abs(out["quat"] - quat).max()
    err_th = np.abs(out["theta"] - theta).max()
    print(f"\nC playback ({integrator}) vs Python: quat {err_q:.2e}, theta {err_th:.2e}")
    assert np.abs(out["t"] - ts).max() <= 1e-12
    assert err_th <= 1e-12 and np.abs(out["qdot"] - qdot).max() <= 1e-12
    assert err_q <= 1e-12
    if integrator == "rk4":   # the verification's own integration of the same table
        assert np.abs(out["quat"] - res.log["quat"]).max() <= 1e-12


def test_playback_c_float(tmp_path_factory, pose_base):
    playback, lib = _build(tmp_path_factory, "xu2008_float", "float")
    nsc, res = pose_base
    sol, sc = res.solution, nsc.scenario
    out = playback.play(lib, "xu2008_model", sol.t, sol.theta, sol.qdot, sc.quat0, sc.dt, "rk4")
    assert out["status"] == 0 and out["steps"] == sc.steps
    err = np.abs(out["quat"] - res.log["quat"]).max()
    print(f"\nC playback (float, rk4) vs Python double: quat {err:.2e}")
    assert err <= 1e-4


def test_playback_c_rejects_bad_tables(lib_double, pose_base):
    playback, lib = lib_double
    nsc, res = pose_base
    sol, sc = res.solution, nsc.scenario
    PlaybackError = playback.PlaybackError

    def init_status(t=sol.t, theta=sol.theta, qdot=sol.qdot, quat=sc.quat0, dt=sc.dt, integrator="rk4"):
        try:
            playback.play(lib, "xu2008_model", t, theta, qdot, quat, dt, integrator, max_steps=0)
        except PlaybackError as e:
            return e.status
        return 0

    assert init_status() == 0
    bad = sol.theta.copy()
    bad[3, 2] = np.nan
    assert init_status(theta=bad) == -2                              # NONFINITE
    t = sol.t.copy()
    t[5] = t[4]
    assert init_status(t=t) == -3                                    # not increasing: RANGE
    fast = sol.qdot.copy()
    fast[7, 0] = 2.0 * sc.robot.rate_limits[0]
    assert init_status(qdot=fast) == -3                              # above the rate limit: RANGE
    assert init_status(dt=0.0123) == -3                              # duration not a multiple of dt
    assert init_status(quat=np.array([1.0, 0.1, 0.0, 0.0])) == -3    # not unit
    assert init_status(theta=sol.theta[:, :5], qdot=sol.qdot[:, :5]) == -3   # n mismatch
    # the C Hermite interpolation reproduces the NLP's piecewise-quadratic joints
    k = 7
    tau = 0.3 * (sol.t[k + 1] - sol.t[k])
    st, th, qd = playback.table_eval(lib, sol.t, sol.theta, sol.qdot, sol.t[k] + tau)
    assert st == 0
    assert np.allclose(th, sol.theta[k] + sol.qdot[k] * tau + sol.qddot[k] * tau * tau / 2, rtol=0, atol=1e-12)
    assert np.allclose(qd, sol.qdot[k] + sol.qddot[k] * tau, rtol=0, atol=1e-12)
    assert playback.table_eval(lib, sol.t, sol.theta, sol.qdot, sol.t[-1] + 1.0)[0] == -3


def test_playback_stops_at_rate_limit(lib_double):
    """A table whose Hermite interpolant overshoots the rate limit between knots is stopped
    (state unchanged), not played."""
    playback, lib = lib_double
    sc = load_scenario("paper-4.1")
    lim = sc.robot.rate_limits
    t = np.array([0.0, 1.0, 2.0])
    theta = np.tile(sc.theta0, (3, 1))
    theta[1, 0] += 0.9 * lim[0] * 1.0 * 1.4      # a bump the cubic reaches with |qdot| > limit
    qdot = np.zeros((3, sc.robot.n))
    out = playback.play(lib, "xu2008_model", t, theta, qdot, sc.quat0, 0.01, "euler")
    assert out["status"] == -7                     # SYMGEN_ERR_RATE_LIMIT
    assert out["steps"] < 200


PLAYBACK_HARNESS = r"""
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "symgen_playback.h"
#include "toy_model.h"
static int fails = 0;
#define CHECK(c) do { if (!(c)) { printf("FAIL line %d: %s\n", __LINE__, #c); ++fails; } } while (0)
int main(void)
{
    symgen_real t[5] = {0, 0.5, 1.0, 1.5, 2.0};
    symgen_real th[30], qd[30], q0[4] = {1, 0, 0, 0}, out[6], before[6];
    symgen_joint_table_t tab;
    symgen_playback_t pb, copy;
    int i, j, steps = 0;
    symgen_status_t st;
    for (j = 0; j < 5; ++j) {
        for (i = 0; i < 6; ++i) {
            th[j * 6 + i] = (symgen_real)(0.01 * j * (i + 1));
            qd[j * 6 + i] = (symgen_real)(0.02 * (i + 1));
        }
    }
    tab.n = 6; tab.num_knots = 5; tab.t = t; tab.theta = th; tab.qdot = qd;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, SYMGEN_INTEGRATOR_RK4) == SYMGEN_OK);
    while ((st = symgen_playback_step(&pb)) == SYMGEN_OK) { ++steps; }
    CHECK(st == SYMGEN_ERR_DONE && steps == 200 && pb.k == 200);
    CHECK(fabs((double)pb.t - 2.0) < 1e-6);
    memcpy(&copy, &pb, sizeof pb);
    /* failing calls leave the state (and outputs) untouched */
    CHECK(symgen_playback_step(&pb) == SYMGEN_ERR_DONE);
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 7) == SYMGEN_ERR_MODE);
    CHECK(symgen_playback_init(&pb, &toy_fail_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_MODEL);
    CHECK(symgen_playback_init(&pb, &toy_slow_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_RANGE);
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.0, 1) == SYMGEN_ERR_RANGE);
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.03, 1) == SYMGEN_ERR_RANGE);
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)INFINITY, 1) == SYMGEN_ERR_NONFINITE);
    CHECK(symgen_playback_init(&pb, &toy_model, NULL, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_NULL);
    tab.num_knots = 1;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_RANGE);
    tab.num_knots = 5; tab.n = 5;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_RANGE);
    tab.n = 6;
    q0[1] = (symgen_real)0.1;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_RANGE);
    q0[1] = (symgen_real)NAN;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_NONFINITE);
    q0[1] = 0;
    th[7] = (symgen_real)NAN;
    CHECK(symgen_playback_init(&pb, &toy_model, &tab, q0, (symgen_real)0.01, 1) == SYMGEN_ERR_NONFINITE);
    th[7] = (symgen_real)0.02;
    t[2] = t[1];
    CHECK(symgen_joint_table_check(&tab, &toy_model) == SYMGEN_ERR_RANGE);
    t[2] = 1.0;
    CHECK(memcmp(&copy, &pb, sizeof pb) == 0);
    for (i = 0; i < 6; ++i) { out[i] = before[i] = (symgen_real)(-7.0); }
    CHECK(symgen_joint_table_eval(&tab, (symgen_real)2.5, out, NULL) == SYMGEN_ERR_RANGE);
    CHECK(symgen_joint_table_eval(&tab, (symgen_real)NAN, out, NULL) == SYMGEN_ERR_NONFINITE);
    CHECK(memcmp(out, before, sizeof out) == 0);
    CHECK(symgen_joint_table_eval(&tab, (symgen_real)0.75, out, NULL) == SYMGEN_OK);
    CHECK(symgen_playback_get_state(&pb, NULL, NULL, NULL, NULL, NULL) == SYMGEN_ERR_NULL);
    {
        symgen_playback_t zero;
        memset(&zero, 0, sizeof zero);
        CHECK(symgen_playback_step(&zero) == SYMGEN_ERR_RANGE);
    }
    printf("%d failed\n", fails);
    return fails != 0;
}
"""


@pytest.mark.parametrize("defs", ["", "-DSYMGEN_USE_FLOAT"])
def test_playback_c_unit(tmp_path, defs):
    """symgen_playback.c on the runtime's toy model: flight warning set, sanitizers where
    available, every failure leaves the state and outputs untouched."""
    import shutil
    import subprocess

    rt = REPO / "runtime_c"
    if not (rt / "tests" / "toy_model.c").is_file():
        pytest.skip("runtime_c/tests/toy_model.c not present")
    cc = shutil.which("clang") or shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler")
    (tmp_path / "harness.c").write_text(PLAYBACK_HARNESS)
    warn = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow", "-Wdouble-promotion", "-Werror"]
    # the playback itself with the flight flags
    inc = [f"-I{rt / 'include'}", f"-I{rt / 'src'}"]      # public and private (src/internal.h) headers
    subprocess.run([cc, *warn, *defs.split(), *inc, "-c", str(rt / "src" / "symgen_playback.c"),
                    "-o", str(tmp_path / "pb.o")], check=True)
    san = ["-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
    mk = rt / "sources.mk"     # the one runtime source list (its glob until the runtime branch lands)
    runtime = ([rt / s for s in re.findall(r"(?m)^\s+(src/\S+\.c)", mk.read_text())] if mk.is_file()
               else sorted((rt / "src").glob("*.c")))
    srcs = [str(p) for p in runtime] + [str(rt / "tests" / "toy_model.c"), str(tmp_path / "harness.c")]
    cmd = [cc, "-std=c99", *defs.split(), *inc, f"-I{rt / 'tests'}", *srcs, "-o", str(tmp_path / "h"), "-lm"]
    if subprocess.run(cmd[:1] + san + cmd[1:], capture_output=True).returncode != 0:
        subprocess.run(cmd, check=True)      # no sanitizer runtime on this machine
    proc = subprocess.run([str(tmp_path / "h")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_c_playback_with_a_missing_generated_folder_is_refused_before_the_solve(tmp_path, capsys):
    from symgen.cli import main

    out = tmp_path / "o"
    rc = main(["optimize", "--scenario", "paper-nlp-pose-base", "--out", str(out), "--c-playback",
               "--generated-dir", str(tmp_path / "missing")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "no such folder" in err and "--end-effector B6" in err, err
    assert not out.exists()


def test_a_float_builds_run_log_is_a_warm_start_of_its_scenario():
    """A float build's run log starts at the scenario's start rounded to float: it is that
    scenario's run (it was refused: "its first row is not the scenario's start")."""
    theta0 = np.array([0.0, 0.8328, -0.7648, 0.0, -1.6391, 0.0])
    assert nlp_optimize._same_start(theta0.astype(np.float32).astype(float), theta0, "c-float")
    assert not nlp_optimize._same_start(theta0.astype(np.float32).astype(float), theta0, "c")
    assert not nlp_optimize._same_start(theta0 + 1e-3, theta0, "c-float")
