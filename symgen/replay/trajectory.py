"""Reading a planned (or NLP-optimised) joint trajectory: trajectory.csv and the summary.json
beside it (docs/planner.md, "Logged per row").

Columns used (by name; others are ignored):

- required: `t`, `theta_1..theta_n` (deg for revolute joints, m for prismatic ones),
  `q_w q_x q_y q_z` (the producer's base attitude: the initial state and its prediction);
- optional: `qdot_1..qdot_n` (deg/s or m/s; the spline end conditions and the `hermite`
  interpolation), `status` (0 = step OK), `pe_x pe_y pe_z` and `ee_z_deg ee_y_deg ee_x_deg`
  (the producer's end-effector pose, Z-Y-X Euler), which the replay compares with.

The robot comes from an explicit `robot` argument (name or path), else from summary.json,
tried in this order: a path in `robot` (a table's `path` / `source`), `robot_source`,
the `robot` entry of the scenario file named by `source` (what `symgen plan` writes:
resolved relative to that file, as the planner did), then `robot` as a shipped robot's
name. A `robot_sha256` (or `robot.sha256`) in the summary must match the file.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..robot import Robot, load_robot


class TrajectoryError(ValueError):
    """A trajectory file (or its summary) cannot be replayed."""


@dataclass
class Trajectory:
    t: np.ndarray                  # (K+1,) s
    theta: np.ndarray              # (K+1, n) rad / m
    quat: np.ndarray               # (K+1, 4) producer's base attitude, w x y z
    qdot: np.ndarray | None        # (K+1, n) rad/s / m/s
    status: np.ndarray | None      # (K+1,) int
    p_e: np.ndarray | None         # (K+1, 3) producer's EE position
    R_e: np.ndarray | None         # (K+1, 3, 3) producer's EE rotation
    source: str = "<memory>"
    meta: dict = field(default_factory=dict)  # summary.json contents ({} if none)

    @property
    def n(self) -> int:
        return self.theta.shape[1]

    @property
    def complete(self) -> bool:
        """True unless the producer stopped early (non-zero status on the last row)."""
        return self.status is None or int(self.status[-1]) == 0


def euler_zyx_matrices(a, b, g) -> np.ndarray:
    """Rz(a) Ry(b) Rx(g) per element (vectorised symgen.rotations.euler_zyx_to_matrix)."""
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    return np.stack([
        np.stack([ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg], axis=-1),
        np.stack([sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg], axis=-1),
        np.stack([-sb, cb * sg, cb * cg], axis=-1),
    ], axis=-2)


def joint_scale(robot: Robot) -> np.ndarray:
    """Factor from the CSV's joint units to rad / m (deg -> rad for revolute joints)."""
    return np.array([np.pi / 180.0 if l.joint == "revolute" else 1.0 for l in robot.links])


def read_csv_columns(path: str | Path) -> dict[str, np.ndarray]:
    """All columns of a CSV with a header row, as float arrays (lines starting with # skipped)."""
    path = Path(path)
    with path.open() as fh:
        header = None
        for line in fh:
            if line.strip() and not line.lstrip().startswith("#"):
                header = [h.strip() for h in line.split(",")]
                break
        if header is None:
            raise TrajectoryError(f"{path}: needs a header row and at least one data row")
        try:
            data = np.loadtxt(fh, delimiter=",", comments="#", ndmin=2)
        except ValueError as e:
            raise TrajectoryError(f"{path}: {e}") from None
    if data.shape[0] < 1:
        raise TrajectoryError(f"{path}: needs a header row and at least one data row")
    if data.shape[1] != len(header):
        raise TrajectoryError(f"{path}: {data.shape[1]} values per row, {len(header)} column names")
    return {h: data[:, j] for j, h in enumerate(header)}


def read_summary(csv_path: str | Path) -> dict:
    """summary.json beside the trajectory ({} if there is none)."""
    p = Path(csv_path).parent / "summary.json"
    if not p.is_file():
        return {}
    try:
        return json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise TrajectoryError(f"{p}: not valid JSON: {e}") from None


def _get(meta: dict, *keys, default=None):
    """First present entry among dotted keys (e.g. 'scenario.name')."""
    for key in keys:
        cur = meta
        for part in key.split("."):
            if isinstance(cur, dict) and part in cur:
                cur = cur[part]
            else:
                break
        else:
            return cur
    return default


def scenario_name(meta: dict) -> str:
    v = _get(meta, "scenario.name", "scenario", "name", default="")
    return v if isinstance(v, str) else ""


def scenario_mode(meta: dict) -> int | None:
    v = _get(meta, "mode", "scenario.mode")
    return int(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _robot_candidates(meta: dict, base_dir: Path) -> list:
    """Robot files / names to try, most specific first."""
    out = []

    def add(v, rel_to=base_dir):
        if isinstance(v, str) and v:
            p = Path(v)
            if p.suffix == ".toml" or len(p.parts) > 1:
                out.append(p if p.is_absolute() else rel_to / p)
            else:
                out.append(v)  # a shipped robot's name

    entry = meta.get("robot")
    if isinstance(entry, dict):
        for k in ("path", "source", "file"):
            add(entry.get(k))
    for k in ("robot_source", "robot_path", "robot_file"):
        add(meta.get(k))
    # the scenario file the producer ran: its robot entry, relative to the scenario's folder
    src = meta.get("source")
    if isinstance(src, str) and src.endswith(".toml"):
        sp = Path(src) if Path(src).is_absolute() else base_dir / src
        if sp.is_file():
            try:
                import tomllib

                add(tomllib.loads(sp.read_text()).get("robot"), sp.parent)
            except (OSError, ValueError):
                pass
    if isinstance(entry, dict):
        add(entry.get("name"))
    else:
        add(entry)
    return out


def robot_from_summary(meta: dict, base_dir: Path) -> Robot:
    """The robot named by summary.json (see the module docstring); the sha256 recorded there
    (`robot_sha256` or `robot.sha256`), if any, must match the file."""
    entry = meta.get("robot")
    sha = meta.get("robot_sha256") or (entry.get("sha256") if isinstance(entry, dict) else None)
    cands = _robot_candidates(meta, base_dir)
    if not cands:
        raise TrajectoryError("summary.json names no robot: pass --robot NAME_OR_PATH")
    errors = []
    for c in cands:
        try:
            robot = load_robot(c)
        except (FileNotFoundError, OSError, ValueError) as e:
            errors.append(str(e).splitlines()[0])
            continue
        if sha and robot.sha256 != sha:
            errors.append(f"{robot.source}: sha256 {robot.sha256[:12]}... is not the summary's {sha[:12]}...")
            continue
        name = entry.get("name") if isinstance(entry, dict) else entry
        if isinstance(name, str) and name and robot.name != name and not (name.endswith(".toml") or "/" in name):
            errors.append(f"{robot.source}: robot name {robot.name!r} is not the summary's {name!r}")
            continue
        return robot
    raise TrajectoryError("cannot load the robot named in summary.json (" + "; ".join(errors)
                          + "): pass --robot NAME_OR_PATH")


def load_trajectory(csv_path: str | Path, robot: Robot | str | Path | None = None) -> tuple[Trajectory, Robot]:
    """Read trajectory.csv (and summary.json beside it). Returns (trajectory, robot)."""
    csv_path = Path(csv_path)
    if csv_path.is_dir():
        csv_path = csv_path / "trajectory.csv"
    if not csv_path.is_file():
        raise TrajectoryError(f"{csv_path}: no such file")
    meta = read_summary(csv_path)
    if robot is None:
        robot = robot_from_summary(meta, csv_path.parent)
    elif not isinstance(robot, Robot):
        robot = load_robot(robot)
    cols = read_csv_columns(csv_path)
    n = robot.n
    need = ["t"] + [f"theta_{i}" for i in range(1, n + 1)] + ["q_w", "q_x", "q_y", "q_z"]
    missing = [c for c in need if c not in cols]
    if missing:
        raise TrajectoryError(f"{csv_path}: missing columns {', '.join(missing)} (robot {robot.name} has n = {n})")
    if f"theta_{n + 1}" in cols:
        raise TrajectoryError(f"{csv_path}: has theta_{n + 1} but robot {robot.name} has n = {n} joints")
    scale = joint_scale(robot)
    t = cols["t"]
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        raise TrajectoryError(f"{csv_path}: needs at least two rows with strictly increasing t")
    theta = np.column_stack([cols[f"theta_{i}"] for i in range(1, n + 1)]) * scale
    quat = np.column_stack([cols[c] for c in ("q_w", "q_x", "q_y", "q_z")])
    qd_names = [f"qdot_{i}" for i in range(1, n + 1)]
    qdot = np.column_stack([cols[c] for c in qd_names]) * scale if all(c in cols for c in qd_names) else None
    status = cols["status"].astype(int) if "status" in cols else None
    p_e = np.column_stack([cols[c] for c in ("pe_x", "pe_y", "pe_z")]) if all(
        c in cols for c in ("pe_x", "pe_y", "pe_z")) else None
    R_e = None
    if all(c in cols for c in ("ee_z_deg", "ee_y_deg", "ee_x_deg")):
        a, b, g = np.radians([cols["ee_z_deg"], cols["ee_y_deg"], cols["ee_x_deg"]])
        R_e = euler_zyx_matrices(a, b, g)
    for name, arr in (("theta", theta), ("quat", quat)):
        if not np.isfinite(arr).all():
            raise TrajectoryError(f"{csv_path}: non-finite {name} values")
    traj = Trajectory(t=t, theta=theta, quat=quat, qdot=qdot, status=status, p_e=p_e, R_e=R_e,
                      source=str(csv_path), meta=meta)
    return traj, robot
