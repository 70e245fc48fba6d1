"""One campaign run: its draws, its scenario and robots, the C planner, the metrics.

`draw(cfg, i)` depends only on (cfg.seed, i) and the config: key k of DISPERSION_KEYS draws
from numpy's PCG64 seeded with SeedSequence(seed, spawn_key=(i, k)), i.e. child k of child i
of SeedSequence(seed) (SeedSequence.spawn by index). `run_one(cfg, i)` returns the run's row
(docs/campaigns.md "runs.parquet"); every exception and every status other than OK ends up
in the row (status, reason), never out of it. `run_batch` runs a list of indices (one Dask
task) and is what workers execute.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import socket
import time
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import InputFileError
from ..joints import display_scales
from ..planning.output import summarize
from ..rotations import axis_angle_matrix, euler_zyx_deg_to_quat, euler_zyx_to_matrix, quat_to_euler_zyx_deg
from .config import DISPERSION_KEYS, CampaignConfig, parse_config_text
from .models import planner_library, planner_model, variant

# summary.json metrics (symgen plan) kept per run, under the same names; list-valued ones
# as NAME[j]
PLAN_SCALARS = ("steps", "t_end_s", "base_final_attitude_error_deg", "ee_final_position_error_m",
                "ee_final_orientation_error_deg", "ee_max_path_position_error_m",
                "ee_max_path_orientation_error_deg", "max_joint_rate_deg_s", "max_joint_rate_m_s", "min_conditioning",
                "max_damping", "singular_steps")
PLAN_VECTORS = (("base_euler_zyx_max_change_deg", 3),)
# replay_summary.json metrics (symgen simulate), prefixed "replay."
REPLAY_SCALARS = ("max_base_attitude_diff_deg", "final_base_attitude_diff_deg",
                  "max_base_attitude_change_sim_deg", "max_ee_position_diff_m", "max_ee_attitude_diff_deg")
INT_COLUMNS = {"index", "seed", "status_code", "steps", "singular_steps", "mode"}


def metric_columns(cfg: CampaignConfig) -> list[str]:
    cols = list(PLAN_SCALARS) + [f"{n}[{j}]" for n, k in PLAN_VECTORS for j in range(k)]
    if cfg.replay.enabled:
        cols += [f"replay.{n}" for n in REPLAY_SCALARS]
    return cols


def draw_columns(cfg: CampaignConfig) -> list[str]:
    cols = []
    for key, d in cfg.dispersions.items():
        cols += [key] if d.size == 1 else [f"{key}[{j}]" for j in range(d.size)]
    if cfg.payload is not None:
        cols += ["payload.true_mass_kg", "payload.planner_mass_kg"]
    return cols


def columns(cfg: CampaignConfig) -> list[str]:
    """Every column of runs.parquet, in order."""
    return (["index", "seed", "status", "status_code", "complete", "reason"] + draw_columns(cfg)
            + metric_columns(cfg) + ["run_time_s"])


def draw(cfg: CampaignConfig, index: int) -> dict[str, np.ndarray]:
    out = {}
    for k, key in enumerate(DISPERSION_KEYS):
        if key in cfg.dispersions:
            ss = np.random.SeedSequence(cfg.seed, spawn_key=(int(index), k))
            out[key] = cfg.dispersions[key].sample(np.random.Generator(np.random.PCG64(ss)))
    return out


def _quantise(x: float, q: float) -> float:
    return float(f"{round(x / q) * q:.12g}") if q > 0 else float(x)


@dataclasses.dataclass
class RunSetup:
    index: int
    draws: dict
    scenario: object              # symgen.planning.scenario.Scenario of this run (planner robot)
    planner_robot: object
    true_robot: object
    derived: dict                 # payload masses


def draws_used(cfg: CampaignConfig, index: int) -> dict[str, np.ndarray]:
    """draw(cfg, index) with timing.dt replaced by the value used (t_f / round(t_f / dt))."""
    d = draw(cfg, index)
    if "timing.dt" in d:
        steps = max(1, round(cfg.scenario.t_f / float(d["timing.dt"][0])))
        d["timing.dt"] = np.array([cfg.scenario.t_f / steps])
    return d


def payloads(cfg: CampaignConfig, d: dict) -> tuple:
    """(planner payload, true payload, derived columns); payloads as (mass, inertia, com) or None."""
    p = cfg.payload
    if p is None:
        return None, None, {}
    m_rel = float(d["payload.mass_rel"][0]) if "payload.mass_rel" in d else 0.0
    i_rel = float(d["payload.inertia_rel"][0]) if "payload.inertia_rel" in d else 0.0
    m_true = p.mass * (1.0 + m_rel) + (float(d["payload.mass_kg"][0]) if "payload.mass_kg" in d else 0.0)
    true_payload = (m_true, p.inertia * (1.0 + i_rel), p.com)
    if p.planner == "drawn":
        m_plan = _quantise(m_true, p.mass_quantum)
        planner_payload = (m_plan, p.inertia * (1.0 + _quantise(i_rel, p.inertia_quantum_rel)), p.com)
    else:
        m_plan = p.mass
        planner_payload = (p.mass, p.inertia, p.com)
    if planner_payload[0] == 0 and not planner_payload[1].any():
        planner_payload = None            # no payload: the robot itself
    return planner_payload, true_payload, {"payload.true_mass_kg": m_true, "payload.planner_mass_kg": m_plan}


def _same_payload(a, b) -> bool:
    empty = lambda p: p is None or (p[0] == 0 and not np.asarray(p[1]).any())  # noqa: E731
    if empty(a) or empty(b):
        return empty(a) and empty(b)
    return a[0] == b[0] and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])


def setup(cfg: CampaignConfig, index: int) -> RunSetup:
    """The run's draws, its scenario (the base scenario with the draws applied) and robots."""
    d = draws_used(cfg, index)
    base = cfg.scenario
    sc_fields = {}
    if "initial.theta_deg" in d:
        sc_fields["theta0"] = base.theta0 + d["initial.theta_deg"] / display_scales(base.robot.joint_kinds)
    quat0 = base.quat0
    if "initial.base_euler_zyx_deg" in d:
        quat0 = euler_zyx_deg_to_quat(quat_to_euler_zyx_deg(base.quat0) + d["initial.base_euler_zyx_deg"])
        sc_fields["quat0"] = quat0
    if "target.position_m" in d:
        sc_fields["p_target"] = base.p_target + d["target.position_m"]
    if "target.orientation_deg" in d:
        dr = d["target.orientation_deg"]
        if cfg.dispersions["target.orientation_deg"].kind == "box":
            R = euler_zyx_to_matrix(np.radians(dr))
        else:
            angle = float(np.linalg.norm(dr))
            R = axis_angle_matrix(dr / angle, math.radians(angle)) if angle > 0 else np.eye(3)
        sc_fields["R_target"] = R @ base.R_target
    if "mode" in d:
        sc_fields["mode"] = int(d["mode"][0])
    mode = sc_fields.get("mode", base.mode)
    if not dataclasses.replace(base, mode=mode).steers_base:
        sc_fields["quat_target"] = quat0      # held or free base: the target is the start attitude
    if "timing.dt" in d:
        sc_fields["dt"] = float(d["timing.dt"][0])
        sc_fields["steps"] = round(base.t_f / sc_fields["dt"])
    for key, name in (("solver.lambda", "lam"), ("solver.lambda_max", "lambda_max"),
                      ("solver.epsilon", "epsilon"), ("solver.feedback_gain", "feedback_gain")):
        if key in d:
            sc_fields[name] = float(d[key][0])

    planner_payload, true_payload, derived = payloads(cfg, d)
    planner_robot = variant(base.robot, payload=planner_payload,
                            label=f"payload {planner_payload[0]!r} kg" if planner_payload else "")
    true_robot = planner_robot
    if cfg.replay.enabled:
        mrel, irel = d.get("mass_error.mass_rel"), d.get("mass_error.inertia_rel")
        if not _same_payload(true_payload, planner_payload) or mrel is not None or irel is not None:
            true_robot = variant(base.robot, payload=true_payload, mass_rel=mrel, inertia_rel=irel,
                                 label=f"true robot of run {index}")
    # the planner robot's own model: a stop is re-evaluated with it (the base robot's model
    # named the wrong rate for every run whose planner carries a payload)
    model = base.model if planner_robot is base.robot else planner_model(planner_robot)
    sc = dataclasses.replace(base, robot=planner_robot, model=model, name=f"{cfg.name}-run-{index}", **sc_fields)
    return RunSetup(index, d, sc, planner_robot, true_robot, derived)


def _status_reason(summary: dict, sc) -> str:
    if summary["status"] == "OK":
        return "" if summary["complete"] else f"stopped after {summary['steps']} of {sc.steps} steps"
    text = f"planner stopped with {summary['status']} at t = {summary['t_end_s']:g} s (step {summary['steps']} of {sc.steps})"
    stop = summary.get("stop") or {}
    if "joint" in stop:   # which joint, as symgen plan says it
        text += ": " + stop["message"].split(": ", 1)[1]
    return text


def run_one(cfg: CampaignConfig, index: int) -> dict:
    """The row of run `index` (every column of `columns(cfg)`)."""
    t0 = time.perf_counter()
    row = dict.fromkeys(columns(cfg))
    row.update(index=int(index), seed=int(cfg.seed))
    try:
        for key, v in draws_used(cfg, index).items():
            if v.size == 1:
                row[key] = float(v[0])
            else:
                row.update({f"{key}[{j}]": float(x) for j, x in enumerate(v)})
        row.update(payloads(cfg, draw(cfg, index))[2])
        _plan(cfg, setup(cfg, index), row)
    except Exception as e:   # recorded, the campaign goes on
        from ..cbind.build import BuildError
        from ..cbind.library import CError
        from ..planning.generated import GeneratedError

        if isinstance(e, (BuildError, GeneratedError, OSError)):
            # the machine's (a cache it cannot write, no compiler), not the run's: the task
            # fails and its runs stay missing for a resume, instead of rows that say EXCEPTION
            raise

        if isinstance(e, CError) and e.status_name:
            row["status"] = e.status_name.removeprefix("SYMGEN_ERR_")
            row["status_code"] = int(e.status)
        else:
            row["status"], row["status_code"] = "EXCEPTION", None
        row["complete"] = False
        row["reason"] = " ".join(f"{type(e).__name__}: {e}".split())
    row["run_time_s"] = time.perf_counter() - t0
    return row


def _plan(cfg: CampaignConfig, rs: RunSetup, row: dict) -> None:
    from ..cbind import planner as cplanner
    from ..planning.backends import c_config

    sc = rs.scenario
    lib = planner_library(rs.planner_robot)
    log = cplanner.run(lib, f"{sc.robot.name}_model", c_config(sc), sc.theta0, sc.quat0,
                       limits=(sc.robot.lower_limits, sc.robot.upper_limits), k=sc.k)   # a refusal names its field
    sc = dataclasses.replace(sc, p_e0=log["p_e"][0].copy(), R_e0=log["R_e"][0].copy())
    s = summarize(sc, log, "c")
    row.update(status=s["status"], status_code=s["status_code"], complete=s["complete"],
               reason=_status_reason(s, sc))
    for name in PLAN_SCALARS:
        row[name] = s[name]
    for name, k in PLAN_VECTORS:
        for j in range(k):
            row[f"{name}[{j}]"] = s[name][j]
    if cfg.replay.enabled:
        from .. import runlog
        from ..replay import replay_trajectory

        traj = runlog.make(log, robot=rs.true_robot, scenario=sc, backend="c")
        rep = replay_trajectory(traj, rs.true_robot, None, figures=False, **cfg.replay.options).summary
        for name in REPLAY_SCALARS:
            row[f"replay.{name}"] = rep[name]


def inputs_sha256(cfg: CampaignConfig) -> str:
    """sha256 over everything a run's result depends on besides the seed: the config text,
    the base scenario file's text and the robot's sha256 (its file, and a TOML robot's arm
    URDFs). A folder is resumed only when these are the same (store.prepare)."""
    h = hashlib.sha256()
    scen = cfg.scenario.source
    scen_text = Path(scen).read_bytes() if scen and Path(scen).is_file() else b""
    for part in (cfg.text_sha256.encode(), scen_text, (cfg.scenario.robot.sha256 or "").encode()):
        h.update(hashlib.sha256(part).digest())
    return h.hexdigest()


class InputsChanged(RuntimeError):
    """The files a worker read for the campaign (its config, base scenario, robot) are not the
    ones the campaign started with, or the symgen it imports is not the campaign's: a task
    fails rather than mix two setups in one table."""


# the package's data files besides its Python (pyproject.toml [tool.setuptools.package-data],
# what a wheel carries: a stray file in a checkout is not code)
CODE_DATA = ("robots/*.toml", "scenarios/*.toml", "campaigns/*.toml", "templates/*.jinja")


@lru_cache(maxsize=1)
def code_sha256() -> str:
    """sha256 of the symgen this process imports: every file of the package (its Python,
    templates, shipped robots and scenarios) and the C runtime files its library is built
    from (headers, sources, sources.mk: runtime_c/ of a checkout or a wheel's copy, the same
    by relative path), so a checkout and a wheel of one commit agree. A worker of another
    symgen (another version, an edited checkout) gives other rows: each task compares this
    with the client's (docs/campaigns.md: the workers import the same symgen)."""
    from ..cbind.build import RUNTIME_DIR

    package = Path(__file__).resolve().parents[1]
    runtime = Path(RUNTIME_DIR).resolve()
    files = [("p", f, package) for f in package.rglob("*.py") if runtime not in f.parents]
    for pattern in CODE_DATA:
        files += [("p", f, package) for f in package.glob(pattern)]
    for pattern in ("include/*.h", "src/*.c", "src/*.h", "sources.mk"):
        files += [("r", f, runtime) for f in runtime.glob(pattern)]
    h = hashlib.sha256()
    for tag, path, root in sorted(files, key=lambda x: (x[0], x[1].relative_to(x[2]).as_posix())):
        h.update(f"{tag}:{path.relative_to(root).as_posix()}\0".encode())
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()


@lru_cache(maxsize=4)
def _config(text: str, source: str, base_dir: str, runs: int, seed: int, sha256: str) -> CampaignConfig:
    """The config a task runs (cached per process by its inputs' sha256, so a worker that
    outlives one campaign re-reads edited files for the next)."""
    cfg = parse_config_text(text, source, base_dir)
    have = inputs_sha256(cfg)
    if have != sha256:
        raise InputsChanged(f"{source}: the base scenario or robot file this worker reads is not the one the "
                            f"campaign started with (inputs sha256 {have[:12]}..., the campaign's {sha256[:12]}...): "
                            "a file changed while the campaign ran, or differs on this machine")
    return dataclasses.replace(cfg, runs=runs, seed=seed)


def _this_worker() -> str:
    """This Dask worker as a message names it: its name and address (several workers share a
    host), with the host; only the host outside a worker (the serial campaign)."""
    try:
        from distributed import get_worker

        w = get_worker()
        name = f"{w.name} " if str(w.name) != str(w.address) else ""
        return f"{name}at {w.address} on {socket.gethostname()}"
    except (ImportError, ValueError):   # not inside a worker's task
        return socket.gethostname()


def run_batch(spec: tuple, indices: list[int]) -> dict:
    """A Dask task: the rows of `indices`. spec = engine.spec_of (config text, source,
    base_dir, runs, seed, inputs sha256, the client's code_sha256)."""
    t0 = time.perf_counter()
    if spec[6] != code_sha256():
        from .. import __file__ as package_file, __version__

        raise InputsChanged(f"worker {_this_worker()}: imports another symgen than the campaign's (version "
                            f"{__version__} from {Path(package_file).parent}, code sha256 {code_sha256()[:12]}..., "
                            f"the campaign's {spec[6][:12]}...): every worker must import the same symgen")
    try:
        cfg = _config(*spec[:6])
    except (OSError, InputFileError) as e:   # a worker that does not see the client's files
        why = " ".join(str(e).split())
        raise InputsChanged(f"worker {_this_worker()}: cannot read the campaign's inputs ({why}); every worker "
                            "must see the config, base scenario and robot files at the paths the client "
                            "gave") from None
    rows = [run_one(cfg, i) for i in indices]
    return {"rows": rows, "busy_s": time.perf_counter() - t0, "first": int(indices[0])}
