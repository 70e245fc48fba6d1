"""Run one NLP scenario: reachability check, warm start, IPOPT, independent verification,
and the planner-compatible run log (symgen.runlog) and summary (symgen.planning.output)."""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from .. import interrupts, progress, runlog
from ..planning.backends import run as run_backend
from ..planning.preflight import REACH_MARGIN, reach_bound_of
from ..planning.output import rotation_angles_deg, signed_extreme, summarize, wrap_deg
from ..reference.planner_numpy import Planner
from ..rotations import matrix_to_euler_zyx, quat_to_matrix
from . import warmstart
from .config import NLPScenario, constrained_end_effectors
from .problem import Solution, Targets, Transcription
from .verify import JointTable, integrate, quat_angle_deg

TUBE_SLACK = 0.02     # track: the verified path may leave the tube by 2 % between the checked times
LIMIT_STATUSES = ("Maximum_Iterations_Exceeded", "Maximum_CpuTime_Exceeded", "Maximum_WallTime_Exceeded")
INFEASIBLE_STATUSES = ("Infeasible_Problem_Detected",)


class NLPStatus(IntEnum):
    """Outcome of `symgen optimize` (summary.json "status" / "status_code"). Positive, so
    they never collide with the runtime's negative symgen_status_t codes."""

    OK = 0
    UNREACHABLE = 101          # target beyond the arm's reach (checked before solving)
    NLP_INFEASIBLE = 102       # IPOPT: Infeasible_Problem_Detected
    NLP_LIMIT = 103            # IPOPT: iteration or time limit
    NLP_FAILED = 104           # IPOPT: any other unsuccessful return
    VERIFICATION_FAILED = 105  # IPOPT converged but the independent integration misses a tolerance


@dataclass
class Result:
    status: NLPStatus
    message: str
    summary: dict
    log: dict | None = None                 # run log (docs/planner.md) of the verification
    solution: Solution | None = None        # knots
    extra: dict = field(default_factory=dict)


# ------------------------------------------------------------------ setup


def targets_of(nsc: NLPScenario) -> Targets:
    """The NLP's targets: the full pose of every end effector the planner mode tracks
    (config.constrained_end_effectors), from the scenario's resolved targets."""
    sc, o = nsc.scenario, nsc.nlp
    robot = sc.robot
    ees = constrained_end_effectors(sc.mode_info)
    p_all, R_all = sc.targets()
    path = None
    if o.problem == "track":
        planner = Planner(sc)

        def path(t, _p=planner, _e=list(ees)):
            p_d, R_d = _p.desired_all(t)
            return np.asarray(p_d, dtype=float)[_e], np.asarray(R_d, dtype=float)[_e]

    return Targets(
        theta0=np.array(sc.theta0, dtype=float), quat0=np.array(sc.quat0, dtype=float),
        p_target=p_all[list(ees)], R_target=R_all[list(ees)], ees=ees,
        quat_base_target=None if o.quat_base_target is None else np.array(o.quat_base_target, dtype=float),
        t_f=sc.t_f, t_s=sc.t_s, lower=robot.lower_limits, upper=robot.upper_limits,
        rate_limit=robot.rate_limits, path=path,
    )


def _same_start(logged, start, backend: str) -> bool:
    """A run log's first row is the scenario's start: to 1e-12, or, for a float build's log
    (backend "...-float"), its start rounded to float to 1e-12."""
    start = np.asarray(start, dtype=float)
    if np.allclose(logged, start, rtol=0, atol=1e-12):
        return True
    return str(backend).endswith("-float") and np.allclose(logged, start.astype(np.float32), rtol=0, atol=1e-12)


def planner_run(nsc: NLPScenario, planned: runlog.RunLog | None = None) -> tuple[runlog.RunLog, dict]:
    """The DLS planner's run of the scenario as a RunLog: `planned` (a run log of `symgen plan`,
    checked to be of this scenario's robot, start and horizon) or the Python reference planner
    run in-process (symgen.planning.backends.run). Returns (run log, info)."""
    sc = nsc.scenario
    if planned is None:
        t0 = time.perf_counter()
        planned = runlog.make(run_backend(sc, "python"), robot=sc.robot, scenario=sc, backend="python")
        return planned, {"dls_time_s": time.perf_counter() - t0, "dls_source": "python reference planner"}
    why = None
    if planned.robot_sha256 != sc.robot.sha256:
        why = f"robot sha256 {planned.robot_sha256[:12]}... is not the scenario robot's {sc.robot.sha256[:12]}..."
    elif not (_same_start(planned.theta[0], sc.theta0, planned.backend)
              and _same_start(planned.quat[0], sc.quat0, planned.backend)):
        why = "its first row is not the scenario's start (theta0, quat0)"
    elif planned.complete and abs(planned.t[-1] - sc.t_f) > 1e-9 * max(1.0, sc.t_f):
        why = f"it ends at t = {planned.t[-1]:g} s, the scenario at t_f = {sc.t_f:g} s"
    if why:
        raise runlog.RunLogError(planned.source, "warm start", f"not a run of {sc.name}: {why}")
    return planned, {"dls_source": planned.source, "dls_backend": planned.backend}


def warm_start(nsc: NLPScenario, tr: Transcription, planned: runlog.RunLog | None = None):
    """Knot arrays for IPOPT and a description of where they came from. `planned`: the
    planner's run log to start from (default: run the reference planner)."""
    sc, o, tg = nsc.scenario, nsc.nlp, tr.tg
    info = {"requested": o.warm_start if planned is None else "runlog"}
    if o.warm_start == "dls" or planned is not None:
        log, more = planner_run(nsc, planned)
        info.update(more)
        code = int(log.status[-1])
        info["dls_status"] = runlog.status_name(code)
        if log.complete and abs(log.t[-1] - sc.t_f) <= 1e-9 * max(1.0, sc.t_f):
            eul = np.degrees(np.array([matrix_to_euler_zyx(quat_to_matrix(q)) for q in log.quat]))
            info["dls_base_euler_zyx_max_change_deg"] = signed_extreme(wrap_deg(eul - eul[0])).tolist()
            info["used"] = "dls"
            return warmstart.from_samples(tr, log.t, log.qdot), info
        info["fallback_reason"] = f"the DLS run stopped at t = {log.t[-1]:.2f} s with {info['dls_status']}"
    quat_ik = tg.quat_base_target if o.problem == "pose+base" else tg.quat0
    theta_f = warmstart.static_ik(tr, quat_ik, tg.theta0, tg.p_target, tg.R_target)
    info["used"] = "interpolate"
    return warmstart.interpolate(tr, theta_f), info


# ------------------------------------------------------------------ verification


def verification_grid(nsc: NLPScenario) -> tuple[int, float]:
    """(steps, dt) of the independent integration: the scenario's dt when it divides every
    interval into at least verify_substeps steps, else verify_substeps steps per interval."""
    sc, o = nsc.scenario, nsc.nlp
    N = o.intervals
    if sc.steps % N == 0 and sc.steps // N >= o.verify_substeps:
        return sc.steps, sc.dt
    steps = N * o.verify_substeps
    return steps, sc.t_f / steps


def run_log(nsc: NLPScenario, ts, theta, qdot, quat, quat_target) -> dict:
    """The planner's run log (docs/planner.md "Run log") of a verified trajectory: pose,
    the planner mode's task matrix A and right-hand side b along the planner's straight-line
    paths (p_d, R_d; b without feedback: the paths' task velocity), the achieved task
    velocity Aqdot = A qdot and sigma = the smallest singular value of A. With k > 1 end
    effectors the *_ee arrays of every end effector are kept, as the planner's run log does."""
    sc = nsc.scenario
    K, k = len(ts), sc.k
    planner = Planner(dataclasses.replace(sc, feedback_gain=0.0))
    m = planner.mode.m
    p_e, R_e = np.empty((K, k, 3)), np.empty((K, k, 3, 3))
    p_d, R_d = np.empty((K, k, 3)), np.empty((K, k, 3, 3))
    b, Aqdot, sigma = np.empty((K, m)), np.empty((K, m)), np.empty(K)
    for i, t in enumerate(ts):
        planner.eval_terms(quat[i], theta[i])
        p_e[i], R_e[i] = planner.poses()
        p_d[i], R_d[i] = planner.desired_all(t)
        A, b[i] = planner.task(t)
        Aqdot[i] = A @ qdot[i]
        sigma[i] = np.linalg.svd(A, compute_uv=False).min()
    b[-1] = 0.0
    p_t, R_t = sc.targets()
    log = {
        "t": np.asarray(ts, dtype=float), "status": np.zeros(K, dtype=int),
        "theta": theta, "qdot": qdot, "quat": quat, "p_e": p_e[:, 0].copy(), "R_e": R_e[:, 0].copy(),
        "b": b, "Aqdot": Aqdot, "lam": np.zeros(K), "sigma": sigma,
        "singular": (sigma < sc.epsilon).astype(int), "p_d": p_d[:, 0].copy(), "R_d": R_d[:, 0].copy(),
    }
    if k > 1:
        log.update({"p_e_ee": p_e, "R_e_ee": R_e, "p_d_ee": p_d, "R_d_ee": R_d})
    log["p_target"], log["R_target"] = np.array(sc.p_target, dtype=float), np.array(sc.R_target, dtype=float)
    if k > 1:
        log["p_target_ee"], log["R_target_ee"] = p_t, R_t
    log["quat_target"] = np.array(quat_target, dtype=float)
    return log


def _ee_path(log: dict, e: int):
    """End effector e's (p_e, R_e, p_d, R_d) rows of a run log."""
    if "p_e_ee" in log:
        return log["p_e_ee"][:, e], log["R_e_ee"][:, e], log["p_d_ee"][:, e], log["R_d_ee"][:, e]
    return log["p_e"], log["R_e"], log["p_d"], log["R_d"]


def verify(nsc: NLPScenario, tr: Transcription, sol: Solution):
    """Integrate the optimized joint table independently (verify.integrate, RK4 on a finer
    grid) and measure what the acceptance needs. Returns (log, report)."""
    sc, o = nsc.scenario, nsc.nlp
    steps, dt = verification_grid(nsc)
    table = JointTable(sol.t, sol.theta, sol.qdot)
    t0 = time.perf_counter()
    ts, theta, qdot, quat = integrate(sc.model, table, sc.quat0, dt, steps, "rk4")
    t_int = time.perf_counter() - t0
    quat_target = o.quat_base_target if o.problem == "pose+base" else sc.quat0
    log = run_log(nsc, ts, theta, qdot, quat, quat_target)

    per = steps // o.intervals if steps % o.intervals == 0 else None
    knot_diff = None
    if per is not None:
        knot_diff = max(quat_angle_deg(sol.quat[k], quat[k * per]) for k in range(o.intervals + 1))
    pe_nlp, Re_nlp = (np.array(v) for v in tr.pose(np.concatenate([sol.theta[-1], sol.qdot[-1], sol.quat[-1]])))
    # per constrained end effector (tr.tg.ees): final pose errors, NLP vs verified, tube
    names = sc.robot.end_effectors if sc.k > 1 else None
    per_ee = {}
    for j, e in enumerate(tr.tg.ees):
        pe, Re, pd, Rd = _ee_path(log, e)
        d = {
            "position_error_m": float(np.linalg.norm(pe[-1] - tr.tg.p_target[j])),
            "orientation_error_deg": float(rotation_angles_deg(Re[-1], tr.tg.R_target[j])),
            "nlp_position_diff_m": float(np.linalg.norm(pe_nlp[:, j] - pe[-1])),
            "nlp_orientation_diff_deg": float(rotation_angles_deg(Re_nlp[:, 3 * j:3 * j + 3], Re[-1])),
        }
        if o.problem == "track":
            d["tube_position_m"] = float(np.linalg.norm(pe - pd, axis=1).max())
            d["tube_orientation_deg"] = float(rotation_angles_deg(Re, Rd).max())
        per_ee[e] = d
    pos_err = max(d["position_error_m"] for d in per_ee.values())
    ori_err = max(d["orientation_error_deg"] for d in per_ee.values())
    base_R = np.array([quat_to_matrix(q) for q in quat])
    eul = np.degrees(np.array([matrix_to_euler_zyx(R) for R in base_R]))
    change = wrap_deg(eul - eul[0])
    base_err = float(rotation_angles_deg(base_R[-1], quat_to_matrix(quat_target)))
    rate_lim = sc.robot.rate_limits * o.rate_limit_scale
    lo, hi = sc.robot.lower_limits, sc.robot.upper_limits
    margins = np.min(np.minimum(theta - lo, hi - theta), axis=0)   # per joint, the smallest over the run
    rep = {
        "integrator": "rk4",
        "dt_s": dt,
        "steps": steps,
        "substeps_per_interval": per,
        "time_s": t_int,
        "ee_final_position_error_m": pos_err,
        "ee_final_orientation_error_deg": ori_err,
        "base_final_attitude_error_deg": base_err,
        "base_euler_zyx_max_change_deg": signed_extreme(change).tolist(),   # signed, as the summary's
        "base_max_change_deg": float(np.abs(change).max()),
        "nlp_vs_verified_max_quat_diff_deg": knot_diff,
        "nlp_vs_verified_final_position_diff_m": max(d["nlp_position_diff_m"] for d in per_ee.values()),
        "nlp_vs_verified_final_orientation_diff_deg": max(d["nlp_orientation_diff_deg"] for d in per_ee.values()),
        "max_rate_ratio": float(np.max(np.abs(qdot) / rate_lim)),
        "joint_limit_margin": float(np.min(margins)),
        "joint_limit_worst": sc.robot.joint_names[int(np.argmin(margins))],
    }
    if names is not None:      # several end effectors: the numbers above are the worst; each one's here
        rep["end_effectors"] = {names[e]: d for e, d in per_ee.items()}
    checks = {
        "ee_position": pos_err <= o.verify_position_tol,
        "ee_orientation": ori_err <= o.verify_orientation_tol_deg,
        "rate_limits": rep["max_rate_ratio"] <= 1.0,
        # strict: the C playback refuses a knot beyond a limit by any amount
        "joint_limits": rep["joint_limit_margin"] >= 0.0,
    }
    if o.problem == "pose+base":
        checks["base_attitude"] = base_err <= o.verify_orientation_tol_deg
    if o.problem == "track":
        path_pos = max(d["tube_position_m"] for d in per_ee.values())
        path_ori = max(d["tube_orientation_deg"] for d in per_ee.values())
        rep["tube_max_position_error_m"] = path_pos
        rep["tube_max_orientation_error_deg"] = path_ori
        rep["tube_position_ratio"] = float(path_pos / o.position_tolerance)
        rep["tube_orientation_ratio"] = float(path_ori / math.degrees(o.orientation_tolerance))
        # the tube is imposed at tube_points times per interval: allow TUBE_SLACK between them
        checks["tube"] = max(rep["tube_position_ratio"], rep["tube_orientation_ratio"]) <= 1.0 + TUBE_SLACK
    rep["checks"] = checks
    rep["passed"] = bool(all(checks.values()))
    return log, rep


# ------------------------------------------------------------------ driver


def _nlp_section(nsc: NLPScenario) -> dict:
    o = nsc.nlp
    d = {
        "problem": o.problem, "intervals": o.intervals, "rk4_substeps": o.rk4_substeps,
        "interval_s": nsc.scenario.t_f / o.intervals,
        "rate_limit_scale": o.rate_limit_scale,
        "accel_limit": None if o.accel_limit is None else o.accel_limit.tolist(),
        "tol": o.tol, "max_iter": o.max_iter,
    }
    if o.problem == "pose+base":
        d["base_target_quat"] = o.quat_base_target.tolist()
    else:
        d["deviation"] = o.deviation
        d["presolve"] = o.presolve if o.deviation == "max" else None
        d["smooth_weight"] = o.smooth_weight
    if o.problem == "track":
        d["position_tolerance_m"] = o.position_tolerance
        d["orientation_tolerance_deg"] = math.degrees(o.orientation_tolerance)
    return d


def _base_summary(nsc: NLPScenario, status: NLPStatus, message: str) -> dict:
    """The summary of an NLP that made no trajectory (unreachable, or a non-finite last
    iterate): the keys of a run's summary that do not describe a trajectory, `stop` null
    (docs/nlp.md) and `verification` null (nothing to verify)."""
    sc = nsc.scenario
    return {
        "scenario": sc.name, "description": sc.description, "source": nsc.source,
        "robot": sc.robot.name, "robot_source": str(sc.robot.source), "robot_sha256": sc.robot.sha256,
        "backend": "nlp", "mode": sc.mode, "mode_description": sc.mode_info.description,
        "status": status.name, "status_code": int(status),
        "complete": status == NLPStatus.OK, "stop": None, "message": message, "nlp": _nlp_section(nsc),
        "verification": None,
    }


def interruptible():
    """A Ctrl-C (or SIGTERM) during an IPOPT solve is an interruption: CasADi catches the
    KeyboardInterrupt raised in its callbacks and returns a failed solve
    ("NonIpopt_Exception_Thrown"), which was then written over the previous run's outputs as
    NLP_FAILED. The signal is remembered and raised again once the solve returns."""
    return interrupts.remembered(raise_inside=True)


def optimize(nsc: NLPScenario, verbose: bool = False, planned: runlog.RunLog | None = None) -> Result:
    """Solve, verify and summarise one NLP scenario. `planned`: a planner run log to warm-start
    from (default: the scenario's [nlp].warm_start; "dls" runs the reference planner)."""
    sc, o = nsc.scenario, nsc.nlp
    tg = targets_of(nsc)
    for j, e in enumerate(tg.ees):
        bound = reach_bound_of(sc.robot, e)
        p = tg.p_target[j]
        if np.linalg.norm(p) > bound * REACH_MARGIN:
            who = "" if sc.k == 1 else f" of end effector {sc.robot.end_effectors[e]}"
            msg = (f"target position{who} {np.round(p, 6).tolist()} m is {np.linalg.norm(p):.4g} m "
                   f"from the system CoM, beyond the arm's reach bound {bound:.4g} m: not solved")
            return Result(NLPStatus.UNREACHABLE, msg, _base_summary(nsc, NLPStatus.UNREACHABLE, msg))

    t_setup = time.perf_counter()
    tr = Transcription(sc.model, tg, o)
    t_setup = time.perf_counter() - t_setup
    ws, ws_info = warm_start(nsc, tr, planned)
    presolve = None
    if o.problem != "pose+base" and o.deviation == "max" and o.presolve == "integral":
        # the max problem (an epigraph over every angle and knot) converges faster and to a
        # better point from the smooth mean-square problem's solution
        t0 = time.perf_counter()
        tr1 = Transcription(sc.model, tg, dataclasses.replace(o, deviation="integral"))
        t1 = time.perf_counter() - t0
        with interruptible(), progress.bar(desc="IPOPT presolve", unit="iter", show=not verbose) as b:
            sol1 = tr1.solve(tr1.initial_guess(*ws), verbose=verbose, extra_options=progress.ipopt_options(tr1.nlp, b))
        presolve = {k: sol1.stats[k] for k in ("ipopt_status", "iterations", "solve_time_s", "setup_time_s",
                                               "objective", "constraint_violation")}
        presolve["deviation"] = "integral"
        presolve["transcription_time_s"] = t1
        if all(np.all(np.isfinite(a)) for a in (sol1.theta, sol1.qdot, sol1.quat, sol1.qddot)):
            ws = (sol1.theta, sol1.qdot, sol1.quat, sol1.qddot)
            presolve["used"] = True
        else:
            presolve["used"] = False
    v0 = tr.initial_guess(*ws)
    with interruptible(), progress.bar(desc="IPOPT", unit="iter", show=not verbose) as b:
        sol = tr.solve(v0, verbose=verbose, extra_options=progress.ipopt_options(tr.nlp, b))
    st = sol.stats
    st["transcription_time_s"] = t_setup
    ipopt = {k: st[k] for k in ("ipopt_status", "iterations", "solve_time_s", "setup_time_s", "transcription_time_s",
                                "objective", "constraint_violation", "constraint_violation_by_kind",
                                "bound_violation", "variables", "constraints", "function_time_s")}
    if "max_deviation_epigraph_deg" in st:
        ipopt["max_deviation_epigraph_deg"] = st["max_deviation_epigraph_deg"]
    ipopt["total_iterations"] = st["iterations"] + (presolve["iterations"] if presolve else 0)
    ipopt["total_solve_time_s"] = st["solve_time_s"] + (presolve["solve_time_s"] if presolve else 0.0)
    if presolve is not None:
        ipopt["presolve"] = presolve

    if st["success"]:
        status, msg = NLPStatus.OK, f"IPOPT: {st['ipopt_status']}"
    elif st["ipopt_status"] in INFEASIBLE_STATUSES:
        status, msg = NLPStatus.NLP_INFEASIBLE, f"IPOPT found the problem locally infeasible ({st['ipopt_status']})"
    elif st["ipopt_status"] in LIMIT_STATUSES:
        status, msg = NLPStatus.NLP_LIMIT, f"IPOPT stopped at a limit ({st['ipopt_status']})"
    else:
        status, msg = NLPStatus.NLP_FAILED, f"IPOPT failed ({st['ipopt_status']})"

    finite = all(np.all(np.isfinite(a)) for a in (sol.theta, sol.qdot, sol.quat))
    log = rep = None
    if finite:
        log, rep = verify(nsc, tr, sol)
        if status == NLPStatus.OK and not rep["passed"]:
            how = {"ee_position": f"{rep['ee_final_position_error_m']:.3g} m",
                   "ee_orientation": f"{rep['ee_final_orientation_error_deg']:.3g} deg",
                   "base_attitude": f"{rep['base_final_attitude_error_deg']:.3g} deg",
                   "rate_limits": f"{rep['max_rate_ratio']:.6g} x the limit",
                   "joint_limits": f"{rep['joint_limit_worst']} {-rep['joint_limit_margin']:.3g} beyond its limit"}
            failed = [k + (f" ({how[k]})" if k in how else "") for k, ok in rep["checks"].items() if not ok]
            status, msg = NLPStatus.VERIFICATION_FAILED, "the independent integration misses: " + ", ".join(failed)

    if log is not None:
        summary = summarize(sc, log, "nlp")
        summary.update({
            "source": nsc.source, "status": status.name, "status_code": int(status),
            "complete": status == NLPStatus.OK, "message": msg,
            "integrator": "rk4 (verification of the optimized joint table)",
            "damping": None, "lambda": None, "lambda_max": None, "feedback_gain": None,
            "steps_planned": int(len(log["t"]) - 1),
            # the verification's own times: its step is the scenario's dt only when that divides
            # an interval (summarize's K dt was 0.7 s of a 6 s run at 7 intervals)
            "t_end_s": float(log["t"][-1]),
        })
        # the summary's end-effector numbers are the verified ones; the NLP always reaches the pose
        summary["nlp"] = _nlp_section(nsc)
    else:
        summary = _base_summary(nsc, status, msg)
    summary["nlp"]["ipopt"] = ipopt
    summary["nlp"]["warm_start"] = ws_info
    summary["verification"] = rep
    return Result(status, msg, summary, log, sol)
