"""NLP scenarios: a planner scenario (docs/planner.md "Scenario files") plus an `[nlp]` table.

The planner's loader (`symgen.planning.scenario`) rejects unknown tables, so this module
takes the `[nlp]` table out of the TOML data, hands the rest to `parse_scenario` (all its
checks, target resolution and the robot model are reused) and validates `[nlp]` here. The
planner part of the file must be mode 1 (the NLP reaches the full end-effector pose of
[target]); with [solver] it describes the DLS run used as the warm start. Defaults below:

    [nlp]
    problem = "pose+base"           # pose+base | min-disturbance | track (required)
    intervals = 40                  # shooting intervals N over [0, t_f] (at most t_f / dt)
    rk4_substeps = 1                # RK4 steps per interval inside the NLP
    base_target_euler_zyx_deg = [0.0, 0.0, 0.0]   # pose+base only, and required there
    deviation = "max"               # min-disturbance, track: "max", "integral" or "rate"
                                    # (max: largest Z-Y-X angle change over the knots;
                                    # integral: its mean square; rate: mean |w_0|^2)
    presolve = "integral"           # deviation "max": first solve the "integral" problem and
                                    # start the max problem from its solution ("none": don't)
    smooth_weight = 1e-3            # min-disturbance, track: weight of the smoothness term
    position_tolerance = 0.005      # track: tube radius about the straight line, m
    orientation_tolerance_deg = 0.5 # track: tube about the orientation path, deg (< 90)
    tube_points = 4                 # track: tube checks per interval (the knot and 3 between)
    accel_limit_deg_s2 = 1.0        # optional bound on |qddot|, a number or one per joint
                                    # (deg/s^2; m/s^2 for prismatic joints); default none
    rate_limit_scale = 1.0          # multiplies the robot's rate limits (> 0)
    warm_start = "dls"              # dls (the scenario's planner run) | interpolate
    verify_substeps = 10            # independent check: RK4 steps per interval (>= 10; the
                                    # scenario's dt is used when it is finer and divides h)
    verify_position_tol = 1e-4      # verified end-effector position error allowed, m
    verify_orientation_tol_deg = 0.01  # verified orientation / base attitude error, deg
    max_iter = 500                  # IPOPT
    tol = 1e-10                     # IPOPT tol and constr_viol_tol
    max_wall_time = 120.0           # IPOPT, s (per solve)
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..planning.scenario import Scenario, ScenarioError, parse_scenario, resolve_scenario_path
from ..rotations import euler_zyx_deg_to_quat

PROBLEMS = ("pose+base", "min-disturbance", "track")
PRESOLVES = ("integral", "none")
DEVIATIONS = ("max", "integral", "rate")
WARM_STARTS = ("dls", "interpolate")

NLP_KEYS = {
    "problem", "intervals", "rk4_substeps", "base_target_euler_zyx_deg", "deviation",
    "smooth_weight", "position_tolerance", "orientation_tolerance_deg", "accel_limit_deg_s2",
    "rate_limit_scale", "warm_start", "verify_substeps", "max_iter", "tol", "max_wall_time",
    "verify_position_tol", "verify_orientation_tol_deg", "presolve", "tube_points",
}
# Entries only some problems use; giving one to another problem is an error.
ONLY_FOR = {
    "base_target_euler_zyx_deg": ("pose+base",),
    "deviation": ("min-disturbance", "track"),
    "presolve": ("min-disturbance", "track"),
    "position_tolerance": ("track",),
    "orientation_tolerance_deg": ("track",),
    "tube_points": ("track",),
}


@dataclass(frozen=True)
class NLPOptions:
    problem: str
    intervals: int = 40
    rk4_substeps: int = 1
    quat_base_target: np.ndarray | None = None   # pose+base: target base attitude (w x y z)
    deviation: str = "max"
    presolve: str = "integral"
    smooth_weight: float = 1e-3
    position_tolerance: float = 0.005            # m
    orientation_tolerance: float = math.radians(0.5)
    tube_points: int = 4
    accel_limit: np.ndarray | None = None        # n, rad/s^2 (m/s^2)
    rate_limit_scale: float = 1.0
    warm_start: str = "dls"
    verify_substeps: int = 10
    verify_position_tol: float = 1e-4
    verify_orientation_tol_deg: float = 0.01
    max_iter: int = 500
    tol: float = 1e-10
    max_wall_time: float = 120.0


@dataclass(frozen=True, eq=False)
class NLPScenario:
    scenario: Scenario          # the planner part (start, targets, timing, DLS options)
    nlp: NLPOptions
    source: str

    @property
    def name(self) -> str:
        return self.scenario.name


def _number(c, v, fld):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return c.append((fld, f"must be a number, got {v!r}"))
    if not math.isfinite(v):
        return c.append((fld, f"must be finite, got {v!r}"))
    return float(v)


def _integer(c, v, fld, lo, hi):
    if isinstance(v, bool) or not isinstance(v, int):
        return c.append((fld, f"must be an integer, got {v!r}"))
    if not lo <= v <= hi:
        return c.append((fld, f"must be in {lo}..{hi}, got {v!r}"))
    return v


def _positive(c, v, fld):
    x = _number(c, v, fld)
    if x is not None and x <= 0:
        return c.append((fld, f"must be > 0, got {x!r}"))
    return x


def parse_nlp_table(t, n: int, kinds) -> tuple[dict, list]:
    """Validate the [nlp] table; returns (keyword arguments of NLPOptions, problems).
    `kinds`: the robot's joint kinds (symgen.joints), whose display units the table's joint
    values are written in (deg for revolute joints, m for prismatic)."""
    c: list[tuple[str, str]] = []
    if not isinstance(t, dict):
        return {}, [("nlp", f"must be a table [nlp], got {type(t).__name__}")]
    for k in sorted(set(t) - NLP_KEYS):
        c.append((f"nlp.{k}", f"unknown field (allowed: {', '.join(sorted(NLP_KEYS))})"))
    kw: dict = {}
    problem = t.get("problem")
    if "problem" not in t:
        c.append(("nlp.problem", f"missing field ({', '.join(PROBLEMS)})"))
    elif problem not in PROBLEMS:
        c.append(("nlp.problem", f"must be one of {', '.join(repr(p) for p in PROBLEMS)}, got {problem!r}"))
        problem = None
    kw["problem"] = problem
    if problem is not None:
        for k, users in ONLY_FOR.items():
            if k in t and problem not in users:
                c.append((f"nlp.{k}", f"only used by problem {' / '.join(users)}, not {problem!r}: remove it"))
        if problem == "pose+base" and "base_target_euler_zyx_deg" not in t:
            c.append(("nlp.base_target_euler_zyx_deg", "problem 'pose+base' needs the final base attitude"))
    if "intervals" in t:
        kw["intervals"] = _integer(c, t["intervals"], "nlp.intervals", 2, 2000)
    if "rk4_substeps" in t:
        kw["rk4_substeps"] = _integer(c, t["rk4_substeps"], "nlp.rk4_substeps", 1, 50)
    if "tube_points" in t:
        kw["tube_points"] = _integer(c, t["tube_points"], "nlp.tube_points", 1, 100)
    if "verify_substeps" in t:
        kw["verify_substeps"] = _integer(c, t["verify_substeps"], "nlp.verify_substeps", 10, 10000)
    if "max_iter" in t:
        kw["max_iter"] = _integer(c, t["max_iter"], "nlp.max_iter", 1, 100000)
    if "base_target_euler_zyx_deg" in t:
        v = t["base_target_euler_zyx_deg"]
        if not isinstance(v, list) or len(v) != 3:
            c.append(("nlp.base_target_euler_zyx_deg", f"must be a list of 3 numbers, got {v!r}"))
        else:
            vals = [_number(c, x, f"nlp.base_target_euler_zyx_deg[{i}]") for i, x in enumerate(v)]
            if all(x is not None for x in vals):
                kw["quat_base_target"] = euler_zyx_deg_to_quat(np.array(vals))
    if "deviation" in t:
        if t["deviation"] not in DEVIATIONS:
            c.append(("nlp.deviation", f"must be one of {', '.join(repr(d) for d in DEVIATIONS)}, got {t['deviation']!r}"))
        else:
            kw["deviation"] = t["deviation"]
    if "presolve" in t:
        if t["presolve"] not in PRESOLVES:
            c.append(("nlp.presolve", f"must be one of {', '.join(repr(d) for d in PRESOLVES)}, got {t['presolve']!r}"))
        else:
            kw["presolve"] = t["presolve"]
    if "warm_start" in t:
        if t["warm_start"] not in WARM_STARTS:
            c.append(("nlp.warm_start", f"must be one of {', '.join(repr(d) for d in WARM_STARTS)}, got {t['warm_start']!r}"))
        else:
            kw["warm_start"] = t["warm_start"]
    if "smooth_weight" in t:
        x = _number(c, t["smooth_weight"], "nlp.smooth_weight")
        if x is not None and x < 0:
            x = c.append(("nlp.smooth_weight", f"must be >= 0, got {x!r}"))
        kw["smooth_weight"] = x
    for k in ("position_tolerance", "rate_limit_scale", "tol", "max_wall_time", "verify_position_tol",
              "verify_orientation_tol_deg"):
        if k in t:
            kw[k] = _positive(c, t[k], f"nlp.{k}")
    if "orientation_tolerance_deg" in t:
        x = _positive(c, t["orientation_tolerance_deg"], "nlp.orientation_tolerance_deg")
        if x is not None and x >= 90:
            x = c.append(("nlp.orientation_tolerance_deg", f"must be < 90, got {x!r}"))
        kw["orientation_tolerance"] = None if x is None else math.radians(x)
    if "accel_limit_deg_s2" in t:
        v = t["accel_limit_deg_s2"]
        vals = v if isinstance(v, list) else [v] * n
        if len(vals) != n:
            c.append(("nlp.accel_limit_deg_s2", f"must be a number or a list of {n} numbers, got {v!r}"))
        else:
            xs = [_positive(c, x, f"nlp.accel_limit_deg_s2[{i}]") for i, x in enumerate(vals)]
            if all(x is not None for x in xs):
                kw["accel_limit"] = np.array([k.from_display(float(x)) for k, x in zip(kinds, xs)])
    return {k: v for k, v in kw.items() if v is not None}, c


def parse_nlp_scenario(data: dict, source: str, base_dir: Path) -> NLPScenario:
    data = dict(data)
    nlp_table = data.pop("nlp", None)
    problems: list[tuple[str, str]] = []
    scenario = None
    try:
        scenario = parse_scenario(data, source, base_dir)
    except ScenarioError as e:
        problems.extend(e.problems)
    if nlp_table is None:
        problems.append(("nlp", "missing table [nlp] (symgen optimize needs it; symgen plan runs plain scenarios)"))
        raise ScenarioError(source, problems)
    if scenario is not None:
        robot = scenario.robot
        kw, more = parse_nlp_table(nlp_table, robot.n, robot.joint_kinds)
        problems.extend(more)
        if scenario.mode != 1:
            problems.append(("mode", "an NLP scenario's planner part is the DLS warm start and must be mode 1 "
                                     "(pose): the NLP reaches the full end-effector pose; put the base target "
                                     f"in [nlp].base_target_euler_zyx_deg (got mode {scenario.mode})"))
        if not problems:
            n_steps = scenario.steps
            if kw.get("intervals", 40) > n_steps:
                problems.append(("nlp.intervals", f"must not exceed t_f / dt = {n_steps}"))
    if problems:
        raise ScenarioError(source, problems)
    return NLPScenario(scenario=scenario, nlp=NLPOptions(**kw), source=source)


def parse_nlp_scenario_text(text: str, source: str = "<string>", base_dir: str | Path = ".") -> NLPScenario:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(source, [("<toml>", f"not valid TOML: {e}")]) from None
    return parse_nlp_scenario(data, source, Path(base_dir))


def load_nlp_scenario(name_or_path: str | Path) -> NLPScenario:
    """Load an NLP scenario by shipped name (symgen/scenarios/NAME.toml) or TOML path."""
    path = resolve_scenario_path(name_or_path)
    return parse_nlp_scenario_text(path.read_text(), str(path), path.resolve().parent)
