"""Campaign config files (TOML, docs/campaigns.md "Config"): loading and validation.

`load_config(name_or_path)` reads a shipped campaign (symgen/campaigns/NAME.toml) or a file
and checks every field before anything runs: all problems are reported together, each as
`FILE: FIELD: REASON` (CampaignConfigError, an InputFileError). The base scenario is loaded
(and validated) with symgen.planning.scenario.
"""
from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import Checker, InputFileError, read_input_text, resolve_input_path, shipped_names
from ..planning.modes import DESCRIBED_MODES
from ..planning.scenario import MAX_STEPS, Scenario, ScenarioError, load_scenario
from ..robot import INERTIA_KEYS
from .distributions import Distribution, parse as parse_dist

CAMPAIGNS_DIR = Path(__file__).resolve().parent.parent / "campaigns"
TOP_KEYS = {"name", "description", "scenario", "runs", "seed", "batch_size", "payload", "replay", "dispersion"}
PAYLOAD_KEYS = {"mass", "inertia", "com", "planner", "mass_quantum", "inertia_quantum_rel"}
REPLAY_KEYS = {"enabled", "physics_dt", "kp", "kd", "integrator"}
MAX_RUNS = 10_000_000
MAX_BATCH = 100_000

# Every dispersion key, in a FIXED order: the key's position k picks its random stream
# (SeedSequence(seed, spawn_key=(i, k)), symgen.campaign.draws), so adding keys at the end
# never changes the draws of the others. Meaning of one draw (docs/campaigns.md):
DISPERSION_KEYS = (
    "initial.theta_deg",          # n offsets added to the start joint values (deg; m for prismatic)
    "initial.base_euler_zyx_deg",  # 3 offsets added to the start base attitude (Z-Y-X Euler, deg)
    "target.position_m",           # region (box / ball): offset of the end-effector target position (m)
    "target.orientation_deg",      # region: box = Z-Y-X Euler offsets, ball = rotation vector (deg)
    "payload.mass_rel",            # payload mass = nominal * (1 + draw) (+ payload.mass_kg)
    "payload.mass_kg",             # payload mass offset (kg) added; a negative total lightens the end body
    "payload.inertia_rel",         # payload inertia = nominal * (1 + draw)
    "mass_error.mass_rel",         # L + 1 draws: true mass of the base, then each link = model * (1 + draw)
    "mass_error.inertia_rel",      # L + 1 draws: true inertia = model * (1 + draw)
    "timing.dt",                   # dt (s), snapped to t_f / round(t_f / dt)
    "solver.lambda",               # constant damping factor
    "solver.lambda_max",           # adaptive damping ceiling
    "solver.epsilon",              # singular-region threshold
    "solver.feedback_gain",        # closed-loop gain (1/s)
    "mode",                        # a mode id (choice)
)
REGION_KEYS = {"target.position_m", "target.orientation_deg"}
# (lowest allowed, highest allowed, inclusive low?) for keys whose draws must stay in a range
BOUNDS = {
    "payload.mass_rel": (-1.0, math.inf, False), "payload.inertia_rel": (-1.0, math.inf, False),
    "mass_error.mass_rel": (-1.0, math.inf, False), "mass_error.inertia_rel": (-1.0, math.inf, False),
    "timing.dt": (0.0, math.inf, False), "solver.lambda": (0.0, 1.0, True),
    "solver.lambda_max": (0.0, 1.0, False), "solver.epsilon": (0.0, math.inf, False),
    "solver.feedback_gain": (0.0, math.inf, True),
}


class CampaignConfigError(InputFileError):
    kind = "campaign config"


@dataclass(frozen=True)
class Payload:
    mass: float                   # kg, nominal
    inertia: np.ndarray           # 3x3 about its CoM, the end effector's link frame (kg m^2), nominal
    com: np.ndarray               # payload CoM from the end-effector point, that frame (m; models.add_payload)
    planner: str                  # "drawn": the planner's model carries the run's payload; "nominal"
    mass_quantum: float           # kg: planner-model payload mass = draw rounded to a multiple (0: exact)
    inertia_quantum_rel: float    # planner-model inertia_rel = draw rounded to a multiple (0: exact)


@dataclass(frozen=True)
class ReplayOptions:
    enabled: bool = False
    options: dict = field(default_factory=dict)   # physics_dt, kp, kd, integrator (symgen.replay)


@dataclass(frozen=True, eq=False)
class CampaignConfig:
    name: str
    description: str
    source: str
    text_sha256: str
    scenario: Scenario
    runs: int
    seed: int
    batch_size: int               # 0: automatic
    payload: Payload | None
    replay: ReplayOptions
    dispersions: dict = field(default_factory=dict)   # key -> Distribution (DISPERSION_KEYS order)

    @property
    def n(self) -> int:
        return self.scenario.robot.n


class _Checker(Checker):
    def unknown(self, table: dict, allowed, prefix: str):
        for k in sorted(set(table) - set(allowed)):
            self.fail(f"{prefix}{k}", f"unknown field (allowed: {', '.join(sorted(allowed))})")


def warnings(cfg: CampaignConfig) -> list[tuple[str, str]]:
    """(field, why) of a valid config that will run, but not as its author likely meant."""
    out = []
    p = cfg.payload
    if p is None or p.planner != "drawn":
        return out
    why = ("0 with a dispersed payload {what}: every run's planner model is its own (a compile of some seconds "
           "and a library in the cache per run); a quantum (e.g. {example}) shares the models between runs")
    if p.mass_quantum == 0 and ({"payload.mass_kg", "payload.mass_rel"} & set(cfg.dispersions)):
        out.append(("payload.mass_quantum", why.format(what="mass", example="mass_quantum = 0.01 kg")))
    if p.inertia_quantum_rel == 0 and "payload.inertia_rel" in cfg.dispersions:
        out.append(("payload.inertia_quantum_rel", why.format(what="inertia", example="inertia_quantum_rel = 0.02")))
    return out


def available_campaigns() -> list[str]:
    return shipped_names(CAMPAIGNS_DIR)


def resolve_config_path(name_or_path: str | Path) -> Path:
    return resolve_input_path(name_or_path, CAMPAIGNS_DIR, "campaign config", CampaignConfigError)


def _scenario(c: _Checker, value, base_dir: Path) -> Scenario | None:
    if not isinstance(value, str) or not value:
        return c.fail("scenario", f"must be a shipped scenario name or a path to a scenario TOML file, got {value!r}")
    is_path = value.endswith(".toml") or "/" in value or "\\" in value
    target = (Path(value) if Path(value).is_absolute() else base_dir / value) if is_path else value
    try:
        return load_scenario(target)
    except FileNotFoundError as e:
        return c.fail("scenario", f"{e} (paths are relative to the campaign file)")
    except ScenarioError as e:
        return c.fail("scenario", "the base scenario is invalid: " + "; ".join(f"{e.source}: {f}: {w}" for f, w in e.problems))


def _payload(c: _Checker, p) -> Payload | None:
    if not isinstance(p, dict):
        return c.fail("payload", f"must be a table [payload], got {p!r}")
    c.unknown(p, PAYLOAD_KEYS, "payload.")
    mass = c.number(p["mass"], "payload.mass") if "mass" in p else c.fail("payload.mass", "missing field (kg)")
    if mass is not None and mass < 0:
        mass = c.fail("payload.mass", f"must be >= 0 kg, got {mass!r}")
    inertia = np.zeros((3, 3))
    if "inertia" in p:
        t = p["inertia"]
        if not isinstance(t, dict):
            c.fail("payload.inertia", "must be an inline table { ixx = ..., iyy = ..., izz = ..., ixy = ..., ixz = ..., iyz = ... }")
        else:
            c.unknown(t, INERTIA_KEYS, "payload.inertia.")
            v = {k: (c.number(t[k], f"payload.inertia.{k}") if k in t else 0.0) for k in INERTIA_KEYS}
            if all(x is not None for x in v.values()):
                inertia = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                                    [v["ixz"], v["iyz"], v["izz"]]])
                if np.linalg.eigvalsh(inertia).min() < -1e-12:
                    c.fail("payload.inertia", "must be positive semi-definite")
    com = np.zeros(3)
    if "com" in p:
        v = p["com"]
        if not isinstance(v, list) or len(v) != 3:
            c.fail("payload.com", f"must be a list of 3 numbers (m), got {v!r}")
        else:
            vals = [c.number(x, f"payload.com[{i}]") for i, x in enumerate(v)]
            com = np.array(vals, dtype=float) if all(x is not None for x in vals) else com
    planner = p.get("planner", "drawn")
    if planner not in ("drawn", "nominal"):
        c.fail("payload.planner", f"must be 'drawn' (the planner's model carries each run's payload) "
                                  f"or 'nominal' (only the true robot does), got {planner!r}")
    quantum = c.number(p.get("mass_quantum", 0.0), "payload.mass_quantum")
    if quantum is not None and quantum < 0:
        quantum = c.fail("payload.mass_quantum", f"must be >= 0 kg, got {quantum!r}")
    iq = c.number(p.get("inertia_quantum_rel", 0.0), "payload.inertia_quantum_rel")
    if iq is not None and iq < 0:
        iq = c.fail("payload.inertia_quantum_rel", f"must be >= 0, got {iq!r}")
    if mass is None or quantum is None or iq is None:
        return None
    return Payload(mass, inertia, com, planner, quantum, iq)


def _replay(c: _Checker, r) -> ReplayOptions:
    if not isinstance(r, dict):
        c.fail("replay", f"must be a table [replay], got {r!r}")
        return ReplayOptions()
    c.unknown(r, REPLAY_KEYS, "replay.")
    enabled = r.get("enabled", False)
    if not isinstance(enabled, bool):
        c.fail("replay.enabled", f"must be true or false, got {enabled!r}")
        enabled = False
    opts = {}
    for k in ("physics_dt", "kp", "kd"):
        if k in r:
            v = c.number(r[k], f"replay.{k}")
            if v is not None and v <= 0:
                v = c.fail(f"replay.{k}", f"must be > 0, got {v!r}")
            if v is not None:
                opts[k] = v
    if "integrator" in r:
        from ..replay import INTEGRATORS

        if r["integrator"] not in INTEGRATORS:
            c.fail("replay.integrator", f"must be one of {', '.join(map(repr, INTEGRATORS))}, got {r['integrator']!r}")
        else:
            opts["integrator"] = r["integrator"]
    return ReplayOptions(enabled, opts)


def _size(key: str, robot) -> int:
    """Entries of a dispersion: theta one per joint (n), a mass error one per body (the base
    and every link: L + 1, which is n + 1 without mimic joints)."""
    bodies = len(robot.links) + 1
    return {"initial.theta_deg": robot.n, "initial.base_euler_zyx_deg": 3, "target.position_m": 3,
            "target.orientation_deg": 3, "mass_error.mass_rel": bodies, "mass_error.inertia_rel": bodies}.get(key, 1)


def _one_number_for_two_units(table, robot) -> bool:
    """A theta_deg distribution with a nonzero parameter given as one number for every
    joint, on a robot with revolute and prismatic joints: the same number as deg and as m."""
    units = {k.display_unit for k in robot.joint_kinds}
    if len(units) < 2 or not isinstance(table, dict):
        return False
    return any(isinstance(table.get(p), (int, float)) and not isinstance(table.get(p), bool) and table.get(p) != 0
               for p in ("low", "high", "mean", "std"))


def _number_text(v) -> int | float:
    """A TOML number as written: 42 for 42 or 42.0 (a mode id), 1.5 as it is."""
    return int(v) if float(v).is_integer() else float(v)


def _dispersions(c: _Checker, d, sc: Scenario | None, has_payload: bool, replay: ReplayOptions) -> dict:
    if not isinstance(d, dict):
        c.fail("dispersion", f"must be a table [dispersion], got {d!r}")
        return {}
    raw = {}
    groups = sorted({k.split(".")[0] for k in DISPERSION_KEYS if "." in k})
    for g, v in d.items():
        if g == "mode":
            raw["mode"] = v
        elif g in groups:
            if not isinstance(v, dict):
                c.fail(f"dispersion.{g}", f"must be a table [dispersion.{g}], got {v!r}")
                continue
            names = [k.split(".", 1)[1] for k in DISPERSION_KEYS if k.startswith(g + ".")]
            c.unknown(v, names, f"dispersion.{g}.")
            raw.update({f"{g}.{k}": x for k, x in v.items() if k in names})
        else:
            c.fail(f"dispersion.{g}", f"unknown group (allowed: {', '.join(groups + ['mode'])})")
    if sc is None:
        return {}
    out = {}
    for key in DISPERSION_KEYS:
        if key not in raw:
            continue
        fld = f"dispersion.{key}"
        bodies = (f" (one per body: the base, then the robot's {len(sc.robot.links)} links in order, mimic links "
                  "included)") if key.startswith("mass_error.") else ""
        dist = parse_dist(c, raw[key], fld, _size(key, sc.robot), shapes=key in REGION_KEYS, entries=bodies)
        if dist is None:
            continue
        if key == "initial.theta_deg" and _one_number_for_two_units(raw[key], sc.robot):
            prismatic = [nm for nm, k in zip(sc.robot.joint_names, sc.robot.joint_kinds) if k.display_unit == "m"]
            c.fail(fld, f"one number for every joint, but the joints have two units (deg, and m for the prismatic "
                        f"{', '.join(prismatic)}): give each parameter as a list, one value per joint")
            continue
        lo, hi = dist.support
        if key in BOUNDS:
            blo, bhi, incl = BOUNDS[key]
            low_ok = lo >= blo if incl else lo > blo
            if not low_ok or hi >= bhi:
                c.fail(fld, f"every draw must lie in {'[' if incl else '('}{blo:g}, {bhi:g}); this distribution "
                            f"reaches [{lo:g}, {hi:g}] (use uniform, truncnormal or choice with bounds inside)")
                continue
        out[key] = dist
    # the modes a run can have: those the robot's end effectors can run (modes 8, 9 need two)
    # whose task rows fit the robot's C build (the campaign plans with C; a serial arm's
    # build holds the paper modes' m = 6, not mode 7's 9)
    from ..codegen.generator import build_max_m

    max_m = build_max_m(sc.robot)
    modes = {m.id for m in DESCRIBED_MODES if m.ee_count <= sc.k and m.m <= max_m}
    if sc.mode not in modes:
        c.fail("scenario", f"mode {sc.mode} of {sc.source} has {next(m.m for m in DESCRIBED_MODES if m.id == sc.mode)} "
                           f"task rows; the robot's C build holds {max_m} (SYMGEN_MAX_M): campaign modes are "
                           f"{sorted(modes)}")
    run_modes = {sc.mode}
    if "mode" in out:
        vals = out["mode"].params.get("values")
        if out["mode"].kind != "choice":
            c.fail("dispersion.mode.dist", "mode must be drawn with dist = 'choice'")
            del out["mode"]
        elif any(v not in modes for v in vals):
            c.fail("dispersion.mode.values", f"must be mode ids {sorted(modes)}, got {[_number_text(v) for v in vals]}")
            del out["mode"]
        else:
            run_modes = {int(v) for v in vals}
    by_id = {m.id: m for m in DESCRIBED_MODES}
    if "target.position_m" in out and not any(by_id[m].tracks_position for m in run_modes):
        c.fail("dispersion.target.position_m", f"mode(s) {sorted(run_modes)} do not track the end-effector position")
    if "target.orientation_deg" in out and not any(by_id[m].tracks_orientation for m in run_modes):
        c.fail("dispersion.target.orientation_deg", f"mode(s) {sorted(run_modes)} do not track the end-effector orientation")
    for key in ("payload.mass_rel", "payload.mass_kg", "payload.inertia_rel"):
        if key in out and not has_payload:
            c.fail(f"dispersion.{key}", "needs a [payload] table (the nominal payload)")
    for key in ("mass_error.mass_rel", "mass_error.inertia_rel"):
        if key in out and not replay.enabled:
            c.fail(f"dispersion.{key}", "mass-property errors change only the true robot, which only the MuJoCo "
                                        "replay uses: set [replay] enabled = true")
    need = {"solver.lambda": "constant", "solver.lambda_max": "adaptive"}
    for key, damping in need.items():
        if key in out and sc.damping != damping:
            c.fail(f"dispersion.{key}", f"only used with damping = {damping!r}; the base scenario has {sc.damping!r}")
    if "timing.dt" in out and out["timing.dt"].support[1] > sc.t_f:
        c.fail("dispersion.timing.dt", f"draws reach {out['timing.dt'].support[1]:g} s, above t_f = {sc.t_f:g} s")
    if "timing.dt" in out:   # the smallest draw: within the steps a run may have, as `symgen plan` demands
        lo = out["timing.dt"].support[0]
        if not lo > 0 or sc.t_f / lo > MAX_STEPS + 0.5:
            c.fail("dispersion.timing.dt", f"draws reach down to {lo:g} s: t_f / dt = {sc.t_f:g} / {lo:g} "
                                           f"= {sc.t_f / lo if lo > 0 else math.inf:.4g} steps, more than the "
                                           f"{MAX_STEPS:,} a run may have; keep dt >= {sc.t_f / MAX_STEPS:g} s")
    return out


EXTREME_STDS = 8.0   # a truncnormal's draws beyond mean +- this many std: below 1.3e-15 a draw


def _extremes(dist, size: int):
    """The per-entry extreme draws of a bounded distribution: a list of arrays (size,), the
    lows and the highs (a truncnormal's within EXTREME_STDS of its mean: bounds set far out
    to mean "unbounded" were refused, though no run would draw them); None when a draw is
    unbounded (a normal)."""
    if dist is None:
        return [np.zeros(size)]
    p = dist.params
    if dist.kind in ("uniform", "truncnormal"):
        lo, hi = (np.broadcast_to(np.asarray(p[k], dtype=float), (size,)) for k in ("low", "high"))
        if dist.kind == "truncnormal":
            mean, std = (np.broadcast_to(np.asarray(p[k], dtype=float), (size,)) for k in ("mean", "std"))
            lo, hi = np.maximum(lo, mean - EXTREME_STDS * std), np.minimum(hi, mean + EXTREME_STDS * std)
        return [lo, hi]
    if dist.kind == "choice":
        vals = np.asarray(p["values"], dtype=float)
        return [np.full(size, vals.min()), np.full(size, vals.max())]
    return None


def _variant_problems(sc, payload, disp) -> list:
    """[(field, why)] for the robot variants the runs would make (symgen.campaign.models)
    that are no robot, at the extreme draws of bounded dispersions: a payload that leaves the
    end body massless, or takes more inertia off it than it has; mass errors beyond a file's
    range; a robot a robot file cannot hold. Such runs were EXCEPTION, exit 0 (an audit)."""
    import itertools

    from ..robot import RobotError
    from .models import variant

    bodies = len(sc.robot.links) + 1
    has_me = any(k.startswith("mass_error.") for k in disp)
    pm = [(None, 0.0)]   # (payload mass, its inertia_rel); None: no payload
    if payload is not None:
        rel, kg, irel = (_extremes(disp.get(k), 1) for k in ("payload.mass_rel", "payload.mass_kg", "payload.inertia_rel"))
        if rel is None or kg is None or irel is None:   # unbounded: the nominal payload only
            rel, kg, irel = [np.zeros(1)], [np.zeros(1)], [np.zeros(1)]
        pm = sorted({(payload.mass * (1.0 + float(r[0])) + float(k[0]), float(i[0]))
                     for r, k, i in itertools.product(rel, kg, irel)})
    me = [(None, None)]
    if has_me:
        mr, ir = _extremes(disp.get("mass_error.mass_rel"), bodies), _extremes(disp.get("mass_error.inertia_rel"), bodies)
        if mr is not None and ir is not None:
            me = [(m if "mass_error.mass_rel" in disp else None, i if "mass_error.inertia_rel" in disp else None)
                  for m, i in itertools.product(mr, ir)]
    problems = []
    payload_keys = [k for k in ("payload.mass_kg", "payload.mass_rel", "payload.inertia_rel") if k in disp]
    for with_me in (False, True) if has_me else (False,):
        for (mass, irel), (mrel, inrel) in itertools.product(pm, me if with_me else [(None, None)]):
            if mass is None and mrel is None and inrel is None:
                continue
            load = None if mass is None else (mass, payload.inertia * (1.0 + irel), payload.com)
            try:
                variant(sc.robot, payload=load, mass_rel=mrel, inertia_rel=inrel, label="config check")
            except (ValueError, RobotError) as e:
                why = e.lines()[0] if isinstance(e, RobotError) else str(e)
                if with_me:
                    with_load = f" (with a payload of {mass:g} kg)" if mass is not None else ""
                    problems.append(("dispersion.mass_error", f"at the bounds of its draws{with_load} the mass errors "
                                                              f"make no robot: {why}"))
                elif payload_keys:
                    problems.append((f"dispersion.{payload_keys[0]}", f"draws reach a payload of {mass:g} kg, which "
                                                                      f"makes no robot: {why}"))
                else:
                    problems.append(("payload", f"a payload of {mass:g} kg makes no robot: {why}"))
                return problems
    return problems


def robot_problem(robot) -> str | None:
    """Why a campaign cannot run on this robot (None: it can). A campaign disperses and ranks
    one end effector's target, so a robot of several end effectors is refused. Any robot of
    one runs, with a payload and mass errors too (symgen/campaign/models.py edits its bodies)."""
    if getattr(robot, "k", 1) > 1:
        return (f"robot {robot.name} has {robot.k} end effectors ({', '.join(robot.end_effectors)}): a campaign "
                "disperses and ranks one end effector's target (plan it with symgen plan, or optimize it with "
                "symgen optimize)")
    return None


def parse_config(data: dict, source: str, base_dir: Path, text_sha256: str = "") -> CampaignConfig:
    c = _Checker()
    c.unknown(data, TOP_KEYS, "")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not name.strip() or any(ch in name for ch in "/\\"):
        c.fail("name", f"must be a non-empty string without slashes, got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        c.fail("description", f"must be a string, got {description!r}")
    sc = _scenario(c, data["scenario"], base_dir) if "scenario" in data else c.fail(
        "scenario", "missing field (the base scenario: a shipped name or a path)")
    if sc is not None and robot_problem(sc.robot):   # several end effectors
        c.fail("scenario", robot_problem(sc.robot))
        raise CampaignConfigError(source, c.problems)
    runs = c.integer(data["runs"], "runs", 1, MAX_RUNS) if "runs" in data else c.fail("runs", "missing field")
    seed = c.integer(data["seed"], "seed", 0, 2**63 - 1) if "seed" in data else c.fail("seed", "missing field")
    batch = c.integer(data.get("batch_size", 0), "batch_size", 0, MAX_BATCH)
    payload = _payload(c, data["payload"]) if "payload" in data else None
    replay = _replay(c, data.get("replay", {}))
    # a [payload] table whose own fields were refused still is one (no "needs a [payload] table")
    disp = _dispersions(c, data.get("dispersion", {}), sc, "payload" in data, replay)
    if not c.problems and sc is not None:
        for fld, why in _variant_problems(sc, payload, disp):
            c.fail(fld, why)
    if c.problems:
        raise CampaignConfigError(source, c.problems)
    return CampaignConfig(name, description, source, text_sha256, sc, runs, seed, batch, payload, replay, disp)


def parse_config_text(text: str, source: str = "<string>", base_dir: str | Path = ".") -> CampaignConfig:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CampaignConfigError(source, [("<toml>", f"not valid TOML: {e}")]) from None
    return parse_config(data, source, Path(base_dir), hashlib.sha256(text.encode()).hexdigest())


def load_config(name_or_path: str | Path) -> CampaignConfig:
    """Load and validate a campaign by shipped name (e.g. 'paper-4.3-dispersion') or path."""
    path = resolve_config_path(name_or_path)
    return parse_config_text(read_input_text(path, CampaignConfigError), str(path), path.resolve().parent)
