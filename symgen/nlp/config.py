"""NLP scenarios: a planner scenario (docs/planner.md "Scenario files") plus an `[nlp]` table.

The planner's loader (`symgen.planning.scenario`) rejects unknown tables, so this module
takes the `[nlp]` table out of the TOML data, hands the rest to `parse_scenario` (all its
checks, target resolution and the robot model are reused) and validates `[nlp]` here. The
planner part of the file must track full end-effector poses: mode 1 (the NLP reaches the
pose of [target]) or, on a robot with several end effectors, mode 7, 8 or 9 (the NLP reaches
the pose of every end effector the mode tracks, from the [[target]] tables; the base is the
[nlp] problem's business, whatever the mode does with it). With [solver] the planner part
describes the DLS run used as the warm start. Defaults below:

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
    rate_limit_scale = 1.0          # multiplies the robot's rate limits (0 < scale <= 1)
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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import Checker, parse_toml, read_input_text
from ..planning.modes import BASE_STEERED, TASK_EE_ORIENTATION, TASK_EE_POSITION
from ..planning.scenario import Scenario, ScenarioError, parse_scenario, resolve_scenario_path
from ..rotations import euler_zyx_deg_to_quat

PROBLEMS = ("pose+base", "min-disturbance", "track")
PRESOLVES = ("integral", "none")
DEVIATIONS = ("max", "integral", "rate")
WARM_STARTS = ("dls", "interpolate")
CHOICES = {"deviation": DEVIATIONS, "presolve": PRESOLVES, "warm_start": WARM_STARTS}  # [nlp] key -> options
INTEGER_RANGES = {  # [nlp] key -> (lowest, highest)
    "intervals": (2, 2000), "rk4_substeps": (1, 50), "tube_points": (1, 100),
    "verify_substeps": (10, 10000), "max_iter": (1, 100000),
}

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


def parse_nlp_table(t, n: int, kinds) -> tuple[dict, list]:
    """Validate the [nlp] table; returns (keyword arguments of NLPOptions, problems).
    `kinds`: the robot's joint kinds (symgen.joints), whose display units the table's joint
    values are written in (deg for revolute joints, m for prismatic)."""
    c = Checker()
    if not isinstance(t, dict):
        return {}, [("nlp", f"must be a table [nlp], got {type(t).__name__}")]
    for k in sorted(set(t) - NLP_KEYS):
        c.fail(f"nlp.{k}", f"unknown field (allowed: {', '.join(sorted(NLP_KEYS))})")
    kw: dict = {}
    if "problem" not in t:
        problem = c.fail("nlp.problem", f"missing field ({', '.join(PROBLEMS)})")
    else:
        problem = c.choice(t["problem"], "nlp.problem", PROBLEMS)
    kw["problem"] = problem
    if problem is not None:
        for k, users in ONLY_FOR.items():
            if k in t and problem not in users:
                c.fail(f"nlp.{k}", f"only used by problem {' / '.join(users)}, not {problem!r}: remove it")
        if problem == "pose+base" and "base_target_euler_zyx_deg" not in t:
            c.fail("nlp.base_target_euler_zyx_deg", "problem 'pose+base' needs the final base attitude")
    for k, (lo, hi) in INTEGER_RANGES.items():
        if k in t:
            kw[k] = c.integer(t[k], f"nlp.{k}", lo, hi)
    if "base_target_euler_zyx_deg" in t:
        v = c.vector(t["base_target_euler_zyx_deg"], "nlp.base_target_euler_zyx_deg")
        if v is not None:
            kw["quat_base_target"] = euler_zyx_deg_to_quat(v)
    for k, options in CHOICES.items():
        if k in t:
            kw[k] = c.choice(t[k], f"nlp.{k}", options)
    if "smooth_weight" in t:
        x = c.number(t["smooth_weight"], "nlp.smooth_weight")
        if x is not None and x < 0:
            x = c.fail("nlp.smooth_weight", f"must be >= 0, got {x!r}")
        kw["smooth_weight"] = x
    for k in ("position_tolerance", "rate_limit_scale", "tol", "max_wall_time", "verify_position_tol",
              "verify_orientation_tol_deg"):
        if k in t:
            kw[k] = c.positive(t[k], f"nlp.{k}")
    if kw.get("rate_limit_scale") is not None and kw["rate_limit_scale"] > 1.0:
        kw["rate_limit_scale"] = c.fail("nlp.rate_limit_scale", f"must be <= 1 (a fraction of the robot's rate "
                                                                f"limits, which are the hardware's), got {t['rate_limit_scale']!r}")
    if "orientation_tolerance_deg" in t:
        x = c.positive(t["orientation_tolerance_deg"], "nlp.orientation_tolerance_deg")
        if x is not None and x >= 90:
            x = c.fail("nlp.orientation_tolerance_deg", f"must be < 90, got {x!r}")
        kw["orientation_tolerance"] = None if x is None else math.radians(x)
    if "accel_limit_deg_s2" in t:
        v = t["accel_limit_deg_s2"]
        vals = v if isinstance(v, list) else [v] * n
        if len(vals) != n:
            c.fail("nlp.accel_limit_deg_s2", f"must be a number or a list of {n} numbers, got {v!r}")
        else:
            if isinstance(v, list):
                xs = [c.positive(x, f"nlp.accel_limit_deg_s2[{i}]") for i, x in enumerate(vals)]
            else:   # one number for every joint: checked (and reported) once
                xs = [c.positive(v, "nlp.accel_limit_deg_s2")] * n
            if all(x is not None for x in xs):
                kw["accel_limit"] = np.array([k.from_display(float(x)) for k, x in zip(kinds, xs)])
    return {k: v for k, v in kw.items() if v is not None}, c.problems


def constrained_end_effectors(mode) -> tuple[int, ...]:
    """The end effectors (row-block indices) whose full pose the NLP reaches: those the
    planner mode tracks (their position and orientation both)."""
    return tuple(e for e in range(mode.ee_count) if mode.ee_bits(e))


def nlp_mode_problem(scenario: Scenario) -> str | None:
    """Why the scenario's planner mode cannot be an NLP's warm start (None: it can). The NLP
    reaches the full pose of every end effector the mode tracks (mode 1: the first; on a
    robot with k >= 2 end effectors also modes 7, 8, 9: per-end-effector [[target]] tables)
    with the base free (the [nlp] problem says what happens to the base)."""
    md, k = scenario.mode_info, scenario.k
    poses = {m.id for m in scenario.modes if m.base != BASE_STEERED and m.ee_count <= k
             and all(m.ee_bits(e) in (0, TASK_EE_POSITION | TASK_EE_ORIENTATION) for e in range(m.ee_count))
             and any(m.ee_bits(e) for e in range(m.ee_count))}
    if md.id in poses:
        return None
    ids = ", ".join(str(i) for i in sorted(poses))
    return (f"an NLP scenario's planner part is the DLS warm start and must track full end-effector poses "
            f"(mode {ids} for robot {scenario.robot.name} with k = {k}): the NLP reaches each tracked end "
            f"effector's pose; put the base target in [nlp].base_target_euler_zyx_deg (got mode {md.id}, {md.name})")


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
        why = nlp_mode_problem(scenario)
        if why:
            problems.append(("mode", why))
        if not problems:
            n_steps = scenario.steps
            if kw.get("intervals", 40) > n_steps:
                problems.append(("nlp.intervals", f"must not exceed t_f / dt = {n_steps}"))
    if problems:
        raise ScenarioError(source, problems)
    return NLPScenario(scenario=scenario, nlp=NLPOptions(**kw), source=source)


def parse_nlp_scenario_text(text: str, source: str = "<string>", base_dir: str | Path = ".") -> NLPScenario:
    return parse_nlp_scenario(parse_toml(text, source, ScenarioError), source, Path(base_dir))


def load_nlp_scenario(name_or_path: str | Path) -> NLPScenario:
    """Load an NLP scenario by shipped name (symgen/scenarios/NAME.toml) or TOML path."""
    path = resolve_scenario_path(name_or_path)
    return parse_nlp_scenario_text(read_input_text(path, ScenarioError), str(path), path.resolve().parent)
