"""Scenario files (TOML, docs/planner.md "Scenario files"): loading, validation, targets.

`load_scenario(name_or_path)` reads a shipped scenario by name (symgen/scenarios/NAME.toml)
or a file, checks every field before anything runs (all problems are reported together,
each naming the file, the field and why) and resolves the targets against the actual start
pose of the robot: a `position_displacement` is added to p_e(theta_0, base_0), an absolute
`position` is taken as given. Angles in the file are degrees; the Scenario holds radians
(joint values: rad for revolute joints, m for prismatic ones).

Targets: a `[target]` table (a robot with one end effector, or the first end effector of
several), or per end effector an array of `[[target]]` tables, each naming its
`end_effector` (a name of robot.end_effectors) with the keys of `[target]` for it; a steered
base's `base_euler_zyx_deg` then goes in a `[[target]]` table of its own without
`end_effector`. An end effector the mode does not track keeps its start pose.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..model import Model, build
from ..errors import Checker, InputFileError, closest, did_you_mean, not_a_file, parse_toml, read_input_text, resolve_input_path, shipped_names
from ..joints import display_scales
from ..robot import ROBOTS_DIR, Robot, RobotError, available_robots, load_robot
from ..rotations import euler_zyx_deg_to_quat, euler_zyx_to_matrix
from .modes import DESCRIBED_MODES, Mode, mode_of

SCENARIOS_DIR = Path(__file__).resolve().parent.parent / "scenarios"

# the paper's modes (symgen.planning.modes: the C runtime's mode table, written out)
MODES = {m.id: m.description for m in DESCRIBED_MODES}
DAMPING = ("constant", "adaptive", "none")
INTEGRATORS = ("euler", "rk4")
DT_MULTIPLE_RTOL = 1e-9
# the most steps a run may have (refused before anything is allocated): at about 0.5 KiB a
# row for a 6-joint arm the run log then needs ~0.5 GiB
MAX_STEPS = 1_000_000

TOP_KEYS = {"name", "description", "robot", "end_effectors", "mode", "initial", "target", "timing", "solver"}
# Tables other symgen commands read from the same file; the planner leaves them alone
# (`nlp`: symgen optimize, validated by symgen.nlp.config).
FOREIGN_TABLES = {"nlp"}
INITIAL_KEYS = {"theta_deg", "base_euler_zyx_deg"}
TARGET_KEYS = {"position_displacement", "position", "orientation_euler_zyx_deg", "base_euler_zyx_deg"}
EE_TARGET_KEYS = {"end_effector", "position_displacement", "position", "orientation_euler_zyx_deg"}
TIMING_KEYS = {"t_f", "t_s", "dt"}
SOLVER_KEYS = {"damping", "lambda", "epsilon", "lambda_max", "integrator", "feedback_gain"}


def tracks_position(mode: int) -> bool:
    return mode_of(mode).tracks_position


def tracks_orientation(mode: int) -> bool:
    return mode_of(mode).tracks_orientation


def steers_base(mode: int) -> bool:
    return mode_of(mode).steers_base


QUAT0_UNIT_TOL = 1e-6   # | |quat0| - 1 | the C runtime's init accepts (SYMGEN_UNIT_TOL)


class ScenarioError(InputFileError):
    """A scenario file is invalid. `problems` lists (field, reason) pairs."""

    kind = "scenario file"


@dataclass(frozen=True, eq=False)
class Scenario:
    name: str
    description: str
    source: str
    robot: Robot
    model: Model = field(repr=False)
    mode: int
    # start
    theta0: np.ndarray            # n, rad (revolute) / m (prismatic)
    quat0: np.ndarray             # base attitude, w x y z
    p_e0: np.ndarray              # actual end-effector start p_e(theta0, quat0)
    R_e0: np.ndarray
    # resolved targets (entries the mode does not track are the start values)
    p_target: np.ndarray
    R_target: np.ndarray
    quat_target: np.ndarray
    position_target_kind: str     # "displacement", "absolute" or "" (not tracked)
    # timing
    t_f: float
    t_s: float
    dt: float
    steps: int                    # N = round(t_f / dt)
    # solver
    damping: str
    lam: float                    # constant damping factor (0 unless damping = "constant")
    epsilon: float
    lambda_max: float             # adaptive damping ceiling (0 unless damping = "adaptive")
    integrator: str
    feedback_gain: float
    # the mode table `mode` refers to (default: the paper's modes; tests put a C build's
    # table here, test-only rows included, with dataclasses.replace)
    modes: tuple[Mode, ...] = DESCRIBED_MODES
    # every end effector's start pose and resolved target, in robot.end_effectors order
    # (k, 3) and (k, 3, 3); None: the robot's one end effector (p_e0, p_target ... above)
    p_e0_ee: np.ndarray | None = None
    R_e0_ee: np.ndarray | None = None
    p_targets: np.ndarray | None = None
    R_targets: np.ndarray | None = None
    # per end effector: "displacement", "absolute" or "" (None: position_target_kind)
    position_target_kinds: tuple[str, ...] | None = None

    def __post_init__(self):
        # a Scenario given another robot (dataclasses.replace(sc, robot=...)) and not its model:
        # the Python backend planned the old robot with the old model while the C backend
        # generated the new one (an audit). The model follows the robot; the targets resolved
        # at load stay as they are.
        if self.model.robot is not self.robot and self.model.robot.content_sha256() != self.robot.content_sha256():
            object.__setattr__(self, "model", build(self.robot))
        # a start set with dataclasses.replace: both backends refuse the same starts (Python
        # normalised a non-unit quaternion the C refused; a NaN or a short theta0 was numpy's
        # error), with the C runtime's tolerance on |q| (SYMGEN_UNIT_TOL)
        problems = []
        th, q = np.asarray(self.theta0, dtype=float), np.asarray(self.quat0, dtype=float)
        if th.shape != (self.robot.n,) or not np.all(np.isfinite(th)):
            problems.append(("initial.theta_deg", f"theta0 must be {self.robot.n} finite joint values, got "
                                                  f"shape {th.shape}{'' if np.all(np.isfinite(th)) else ' with NaN/Inf'}"))
        if q.shape != (4,) or not np.all(np.isfinite(q)) or abs(float(np.linalg.norm(q)) - 1.0) > QUAT0_UNIT_TOL:
            problems.append(("initial.base_euler_zyx_deg", f"quat0 must be a finite unit quaternion [w x y z] "
                                                           f"(|q| within {QUAT0_UNIT_TOL:g} of 1), got {q.tolist()}"))
        if problems:
            raise ScenarioError(self.source, problems)

    @property
    def mode_info(self) -> Mode:
        return mode_of(self.mode, self.modes)

    @property
    def tracks_position(self) -> bool:
        return self.mode_info.tracks_position

    @property
    def tracks_orientation(self) -> bool:
        return self.mode_info.tracks_orientation

    @property
    def steers_base(self) -> bool:
        return self.mode_info.steers_base

    @property
    def k(self) -> int:
        return int(getattr(self.robot, "k", 1))

    def targets(self) -> tuple[np.ndarray, np.ndarray]:
        """Every end effector's target: p (k, 3), R (k, 3, 3)."""
        if self.p_targets is not None:
            return np.asarray(self.p_targets, dtype=float), np.asarray(self.R_targets, dtype=float)
        return np.asarray(self.p_target, dtype=float)[None], np.asarray(self.R_target, dtype=float)[None]


class _Checker(Checker):
    def table(self, data: dict, key: str, allowed: set, required: set):
        if key not in data:
            return self.fail(key, "missing table")
        t = data[key]
        if not isinstance(t, dict):
            return self.fail(key, f"must be a table [{key}], got {type(t).__name__}")
        for k in sorted(set(t) - allowed):
            self.fail(f"{key}.{k}", f"unknown field (allowed: {', '.join(sorted(allowed))})")
        for k in sorted(required - set(t)):
            self.fail(f"{key}.{k}", "missing field")
        return t


def run_log_bytes(steps: float, robot: Robot | None) -> float:
    """About how many bytes the run log of `steps` steps needs (8-byte rows: t, status,
    theta, qdot, quat, p_e, R_e, b, Aqdot (m = 6k + 3 at most), lam, sigma, singular, p_d,
    R_d, and with k > 1 end effectors each one's p_e, R_e, p_d, R_d)."""
    n = robot.n if robot is not None else 6
    k = robot.k if robot is not None else 1
    per_row = 1 + 1 + 2 * n + 4 + 3 + 9 + 2 * (6 * k + 3) + 3 + 3 + 9 + (24 * k if k > 1 else 0)
    return (float(steps) + 1.0) * 8.0 * per_row


def available_scenarios() -> list[str]:
    return shipped_names(SCENARIOS_DIR)


def resolve_scenario_path(name_or_path: str | Path) -> Path:
    return resolve_input_path(name_or_path, SCENARIOS_DIR, "scenario", ScenarioError)


def _resolve_robot(value: str, scenario_dir: Path, c: _Checker, end_effectors=None) -> Robot | None:
    """A shipped robot name, or a path (robot TOML or URDF file) relative to the scenario
    file's folder; `end_effectors`: the scenario's end_effectors list (row-block order)."""
    if not isinstance(value, str) or not value:
        return c.fail("robot", f"must be a shipped robot name or a path to a robot TOML or URDF file, got {value!r}")
    if end_effectors is not None and (not isinstance(end_effectors, list) or not end_effectors
                                      or not all(isinstance(e, str) and e for e in end_effectors)):
        return c.fail("end_effectors", f"must be a non-empty list of link / end-effector names, got {end_effectors!r}")
    try:
        if value.endswith((".toml", ".urdf")) or "/" in value or "\\" in value:
            path = Path(value) if Path(value).is_absolute() else scenario_dir / value
            with contextlib.suppress(OSError, RuntimeError):   # "sc/../robots/r.urdf": its folder resolved
                path = path.parent.resolve() / path.name
            why = not_a_file(path)
            if why is not None:
                return c.fail("robot", f"robot file {path} {why} (paths are relative to the scenario file)")
            return load_robot(path, end_effectors)
        if value not in available_robots():
            return c.fail("robot", f"no shipped robot named {value!r} (shipped: {', '.join(available_robots())}); "
                                   "give a path ending in .toml or .urdf for a robot file")
        return load_robot(ROBOTS_DIR / f"{value}.toml", end_effectors)
    except (RobotError, InputFileError) as e:
        # only unknown end-effector names: the scenario's list is wrong, not the robot file
        if end_effectors is not None and e.problems and all(fld.startswith("end effector") for fld, _ in e.problems):
            return c.fail("end_effectors", "; ".join(e.lines()))
        return c.fail("robot", "the robot file is invalid: " + "; ".join(e.lines()))


def _mode_target(c: _Checker, tgt: dict, key: str, needed: bool, where: str, need_why: str = "",
                 unused_why: str = ""):
    """The 3-vector <where>.<key> when the mode needs it (missing: a problem), None otherwise
    (present although the mode does not use it: a problem)."""
    if needed:
        if key in tgt:
            return c.vector(tgt[key], f"{where}.{key}", 3)
        c.fail(f"{where}.{key}", need_why)
    elif key in tgt:
        c.fail(f"{where}.{key}", unused_why)
    return None


def _one_target(c: _Checker, tgt: dict, where: str, mode: int, e: int, single: bool):
    """(displacement, absolute position, orientation) of end effector e from its target
    table `where` (None for what the mode does not track; a key it does not use: a problem)."""
    md, what = mode_of(mode), MODES[mode]
    who = "" if single else f" for end effector {e + 1}"
    pos_disp = pos_abs = None
    if md.tracks_position_of(e):
        has_d, has_a = "position_displacement" in tgt, "position" in tgt
        if has_d and has_a:
            c.fail(where, "give either position_displacement (from the actual start) or position (absolute), not both")
        elif not (has_d or has_a):
            c.fail(f"{where}.position", f"mode {mode} ({what}) needs position_displacement or position{who}")
        elif has_d:
            pos_disp = c.vector(tgt["position_displacement"], f"{where}.position_displacement", 3)
        else:
            pos_abs = c.vector(tgt["position"], f"{where}.position", 3)
    else:
        for key in ("position_displacement", "position"):
            if key in tgt:
                c.fail(f"{where}.{key}", f"mode {mode} ({what}) does not track position{who}: remove it")
    orient = _mode_target(c, tgt, "orientation_euler_zyx_deg", md.tracks_orientation_of(e), where,
                          f"mode {mode} ({what}) needs the final orientation{who}",
                          f"mode {mode} ({what}) does not track orientation{who}: remove it")
    return pos_disp, pos_abs, orient


def _ee_targets(c: _Checker, tables: list, mode: int, ee_names: list[str]):
    """The [[target]] array: per end effector (displacement, absolute, orientation), and the
    base target of a steered mode (its own table, without end_effector)."""
    md, what = mode_of(mode), MODES[mode]
    k = max(len(ee_names), 1)
    out: list[tuple] = [(None, None, None)] * k
    seen: dict[int, int] = {}
    base_f = None
    for i, t in enumerate(tables):
        w = f"target[{i}]"
        if not isinstance(t, dict):
            c.fail(w, f"must be a table [[target]], got {type(t).__name__}")
            continue
        if "end_effector" not in t:
            for key in sorted(set(t) - {"base_euler_zyx_deg"}):
                c.fail(f"{w}.{key}", "a [[target]] table without end_effector holds only base_euler_zyx_deg "
                                     "(name the end effector with end_effector = \"<name>\")")
            if base_f is not None:
                c.fail(w, "a second base target: give base_euler_zyx_deg once")
            base_f = _mode_target(c, t, "base_euler_zyx_deg", md.steers_base, w,
                                  f"mode {mode} ({what}) needs the final base attitude",
                                  f"mode {mode} ({what}) does not steer the base (only modes 4 and 5 do): remove it")
            continue
        for key in sorted(set(t) - EE_TARGET_KEYS):
            c.fail(f"{w}.{key}", f"unknown field (allowed: {', '.join(sorted(EE_TARGET_KEYS))}; a steered base's "
                                 "base_euler_zyx_deg goes in a [[target]] table of its own)")
        name = t["end_effector"]
        if name not in ee_names:
            guess = closest(str(name), ee_names)
            c.fail(f"{w}.end_effector", f"no end effector named {name!r} ({did_you_mean(str(name), ee_names)}"
                                        f"the robot has {', '.join(ee_names) or 'one, unnamed'})")
            if guess is not None:   # the table meant for it: no second line saying its target is missing
                seen.setdefault(ee_names.index(guess), i)
            continue
        e = ee_names.index(name)
        if e in seen:
            c.fail(f"{w}.end_effector", f"{name!r} already has a target (target[{seen[e]}])")
            continue
        seen[e] = i
        if not md.ee_bits(e):
            c.fail(f"{w}.end_effector", f"mode {mode} ({what}) does not track {name!r}: remove this table")
            continue
        out[e] = _one_target(c, t, w, mode, e, False)
    for e in range(md.ee_count):
        if md.ee_bits(e) and e not in seen and e < len(ee_names):
            c.fail("target", f"mode {mode} ({what}) tracks {ee_names[e]!r}: add a [[target]] table with "
                             f"end_effector = {ee_names[e]!r}")
    if md.steers_base and base_f is None:
        c.fail("target", f"mode {mode} ({what}) needs the final base attitude: a [[target]] table with "
                         "base_euler_zyx_deg")
    return out, base_f


def parse_scenario(data: dict, source: str, base_dir: Path) -> Scenario:
    c = _Checker()
    for k in sorted(set(data) - TOP_KEYS - FOREIGN_TABLES):
        c.fail(k, f"unknown field (allowed: {', '.join(sorted(TOP_KEYS))})")

    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not name.strip():
        c.fail("name", f"must be a non-empty string, got {name!r}")
        name = Path(source).stem
    description = data.get("description", "")
    if not isinstance(description, str):
        c.fail("description", "must be a string")
        description = ""

    robot = _resolve_robot(data["robot"], base_dir, c, data.get("end_effectors")) if "robot" in data \
        else c.fail("robot", "missing field")

    mode = data.get("mode")
    ids = ", ".join(str(k) for k in MODES)
    if "mode" not in data:
        c.fail("mode", f"missing field ({ids})")
    elif isinstance(mode, bool) or not isinstance(mode, int) or mode not in MODES:
        c.fail("mode", f"must be a mode id {ids} (" + "; ".join(f"{k}: {v}" for k, v in MODES.items()) + f"), got {mode!r}")
        mode = None
    elif robot is not None and mode_of(mode).ee_count > getattr(robot, "k", 1):
        c.fail("mode", f"mode {mode} ({MODES[mode]}) needs {mode_of(mode).ee_count} end effectors; robot "
                       f"{robot.name} has {getattr(robot, 'k', 1)} ({', '.join(getattr(robot, 'end_effectors', ()))})")
        mode = None

    # [initial]
    theta0, base0 = None, np.zeros(3)
    ini = c.table(data, "initial", INITIAL_KEYS, {"theta_deg"})
    if ini is not None:
        if "base_euler_zyx_deg" in ini:
            base0 = c.vector(ini["base_euler_zyx_deg"], "initial.base_euler_zyx_deg", 3)
        if "theta_deg" in ini and robot is not None:
            raw = c.vector(ini["theta_deg"], "initial.theta_deg", robot.n)
            if raw is not None:
                scale = display_scales(robot.joint_kinds)
                theta0 = raw * (1.0 / scale)   # 1 / degrees(1) == radians(1) exactly
                lo, hi = robot.lower_limits, robot.upper_limits
                names = getattr(robot, "joint_names", None) or [l.name for l in robot.links]
                for i in np.flatnonzero((theta0 < lo) | (theta0 > hi)):
                    c.fail(f"initial.theta_deg[{i}]",
                           f"{raw[i]:g} is outside the joint range [{lo[i] * scale[i]:g}, {hi[i] * scale[i]:g}] "
                           f"of {names[i]} (deg for revolute joints, m for prismatic)")
                    theta0 = None

    # [target] or [[target]]
    ee_names = list(getattr(robot, "end_effectors", ())) if robot is not None else []
    k = len(ee_names) if ee_names else 1
    ee_targets: list[tuple] = [(None, None, None)] * k   # (displacement, absolute, orientation)
    base_f = None
    if mode is None or robot is None:
        # the targets are read against the mode and the robot's end effectors, once those are
        # valid; a scenario with neither [target] nor [[target]] is said now (every mode has one)
        if "target" not in data:
            c.fail("target", "missing table")
    elif isinstance(data.get("target"), list):
        ee_targets, base_f = _ee_targets(c, data["target"], mode, ee_names)
    else:
        tgt = c.table(data, "target", TARGET_KEYS, set())
        if tgt is not None and mode is not None:
            md = mode_of(mode)
            for e in range(1, md.ee_count):
                if md.ee_bits(e):
                    c.fail("target", f"mode {mode} ({MODES[mode]}) tracks {ee_names[e] if e < len(ee_names) else e}: "
                                     "give one [[target]] table per end effector, with end_effector = \"<name>\"")
            ee_targets[0] = _one_target(c, tgt, "target", mode, 0, True)
            base_f = _mode_target(c, tgt, "base_euler_zyx_deg", steers_base(mode), "target",
                                  f"mode {mode} ({MODES[mode]}) needs the final base attitude",
                                  f"mode {mode} ({MODES[mode]}) does not steer the base (only modes 4 and 5 do): remove it")

    # [timing]
    t_f = t_s = dt = None
    steps = 0
    tim = c.table(data, "timing", TIMING_KEYS, TIMING_KEYS)
    if tim is not None:
        vals = {k: c.number(tim[k], f"timing.{k}") for k in TIMING_KEYS if k in tim}
        t_f, t_s, dt = vals.get("t_f"), vals.get("t_s"), vals.get("dt")
        if t_f is not None and t_f <= 0:
            t_f = c.fail("timing.t_f", f"must be > 0, got {t_f!r}")
        if dt is not None and dt <= 0:
            dt = c.fail("timing.dt", f"must be > 0, got {dt!r}")
        if t_f is not None and t_s is not None and not 0 < t_s <= t_f / 2:
            t_s = c.fail("timing.t_s", f"blend time must satisfy 0 < t_s <= t_f / 2 = {t_f / 2:g}, got {t_s!r}")
        if t_f is not None and dt is not None:
            ratio = t_f / dt
            steps = round(ratio) if ratio <= MAX_STEPS + 0.5 else 0
            if ratio > MAX_STEPS + 0.5:
                shown = f"{ratio:,.0f}" if ratio < 1e15 else f"{ratio:.4g}"   # 1,000,001, not 1e+06
                dt = c.fail("timing.dt", f"t_f / dt = {t_f:g} / {dt:g} = {shown} steps, more than the "
                                          f"{MAX_STEPS:,} a run may have (the run log is kept in memory, "
                                          f"about {run_log_bytes(ratio, robot) / 2**30:.3g} GiB); use a larger dt")
            elif steps < 1:
                dt = c.fail("timing.dt", f"must not exceed t_f = {t_f:g}, got {dt!r}")
            elif abs(steps * dt - t_f) > DT_MULTIPLE_RTOL * t_f:
                dt = c.fail("timing.dt", f"t_f = {t_f:g} is not a whole multiple of dt = {dt:g} "
                                          f"(t_f / dt = {t_f / dt:.12g}, tolerance {DT_MULTIPLE_RTOL:g} relative)")

    # [solver]
    damping, lam, eps, lam_max, integrator, gain = None, 0.0, None, 0.0, "euler", 0.0
    sol = c.table(data, "solver", SOLVER_KEYS, {"damping", "epsilon"})
    if sol is not None:
        damping = c.choice(sol.get("damping"), "solver.damping", DAMPING) if "damping" in sol else None
        if "epsilon" in sol:
            eps = c.number(sol["epsilon"], "solver.epsilon")
            if eps is not None and eps <= 0:
                eps = c.fail("solver.epsilon", f"singular-region threshold on sigma must be > 0, got {eps!r}")
        if damping is not None:
            need = {"constant": "lambda", "adaptive": "lambda_max"}.get(damping)
            for k in ("lambda", "lambda_max"):
                if k == need and k not in sol:
                    c.fail(f"solver.{k}", f"damping = {damping!r} needs {k}")
                elif k != need and k in sol:
                    used = "damping = 'constant'" if k == "lambda" else "damping = 'adaptive'"
                    c.fail(f"solver.{k}", f"only used with {used}, not with damping = {damping!r}: remove it")
        if "lambda" in sol and damping == "constant":
            lam = c.number(sol["lambda"], "solver.lambda")
            if lam is not None and not 0 <= lam < 1:
                lam = c.fail("solver.lambda", f"damping factor must satisfy 0 <= lambda < 1, got {lam!r}")
        if "lambda_max" in sol and damping == "adaptive":
            lam_max = c.number(sol["lambda_max"], "solver.lambda_max")
            if lam_max is not None and not 0 < lam_max < 1:
                lam_max = c.fail("solver.lambda_max", f"must satisfy 0 < lambda_max < 1, got {lam_max!r}")
        if "integrator" in sol:
            integrator = c.choice(sol["integrator"], "solver.integrator", INTEGRATORS)
        if "feedback_gain" in sol:
            gain = c.number(sol["feedback_gain"], "solver.feedback_gain")
            if gain is not None and gain < 0:
                gain = c.fail("solver.feedback_gain", f"closed-loop gain (1/s) must be >= 0, got {gain!r}")

    if c.problems:
        raise ScenarioError(source, c.problems)

    # Everything is valid: resolve the targets against the actual start pose.
    model = build(robot)
    quat0 = euler_zyx_deg_to_quat(base0)
    fk = model.fk(quat=quat0, theta=theta0)
    p_all = np.array(fk["p_e"]).reshape(3, -1, order="F").T            # (k, 3)
    R_all = np.array(fk["R_e"]).reshape(3, -1, 3).transpose(1, 0, 2)   # 3 x 3k -> (k, 3, 3)
    p_t, R_t, kinds = [], [], []
    for e, (pos_disp, pos_abs, orient) in enumerate(ee_targets):
        if pos_disp is not None:
            p_t.append(p_all[e] + pos_disp)
            kinds.append("displacement")
        elif pos_abs is not None:
            p_t.append(np.asarray(pos_abs, dtype=float))
            kinds.append("absolute")
        else:
            p_t.append(p_all[e].copy())
            kinds.append("")
        R_t.append(euler_zyx_to_matrix(np.radians(orient)) if orient is not None else R_all[e].copy())
    quat_target = euler_zyx_deg_to_quat(base_f) if base_f is not None else quat0.copy()
    multi = len(ee_targets) > 1
    return Scenario(
        name=name, description=description, source=source, robot=robot, model=model, mode=mode,
        theta0=theta0, quat0=quat0, p_e0=p_all[0].copy(), R_e0=R_all[0].copy(),
        p_target=p_t[0], R_target=R_t[0], quat_target=quat_target, position_target_kind=kinds[0],
        t_f=t_f, t_s=t_s, dt=dt, steps=steps,
        damping=damping, lam=lam, epsilon=eps, lambda_max=lam_max, integrator=integrator,
        feedback_gain=gain,
        p_e0_ee=p_all if multi else None, R_e0_ee=R_all if multi else None,
        p_targets=np.array(p_t) if multi else None, R_targets=np.array(R_t) if multi else None,
        position_target_kinds=tuple(kinds) if multi else None,
    )


def parse_scenario_text(text: str, source: str = "<string>", base_dir: str | Path = ".") -> Scenario:
    return parse_scenario(parse_toml(text, source, ScenarioError), source, Path(base_dir))


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load and validate a scenario by shipped name (e.g. 'paper-4.1') or TOML file path."""
    path = resolve_scenario_path(name_or_path)
    return parse_scenario_text(read_input_text(path, ScenarioError), str(path), path.resolve().parent)
