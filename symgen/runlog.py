"""Run logs between tools: the planner's (or the NLP's) run in SI units, as one .npz file.

`symgen plan` and `symgen optimize` write DIR/runlog.npz; `symgen simulate --runlog` and the
NLP read it back. The CSV next to it is for people only.

The file (np.savez_compressed, written atomically: temp file in the same folder + os.replace)
holds the run-log arrays of docs/planner.md "Run log" and one JSON string `meta`:

    t (K+1,) s                 status (K+1,) int     theta, qdot (K+1, n) rad|m, rad/s|m/s
    quat (K+1, 4) w x y z      p_e (K+1, 3) m        R_e (K+1, 3, 3)
    b, Aqdot (K+1, m)          lam, sigma (K+1,)     singular (K+1,) int
    p_d (K+1, 3)               R_d (K+1, 3, 3)
    optional: p_target (3,), R_target (3, 3), quat_target (4,)
    optional, k > 1 end effectors (p_e ... above are end effector 0's):
    p_e_ee, p_d_ee (K+1, k, 3), R_e_ee, R_d_ee (K+1, k, 3, 3), p_target_ee (k, 3), R_target_ee (k, 3, 3)

    meta = {"format": "symgen-runlog", "version": 1, "robot": name, "robot_sha256": ...,
            "robot_path": absolute path of the robot file, "joint_names": [...] (Robot.joint_names:
            a URDF's joint names, a TOML link's joint name or link name),
            "joint_kinds": ["revolute", ...], "scenario": name or null, "backend": "c"|"python"|"nlp",
            "status": final status name, "status_code": int, "dt": s, "mode": int or null,
            "end_effectors": the robot's end effectors in row-block order (a scenario's own
            selection is loaded again with it; optional: logs without it have the file's)}

`load` checks everything (shapes, dtypes, finiteness, unit quaternions, the metadata) and, by
default, loads the robot from robot_path and checks its sha256; any problem raises one
RunLogError line `FILE: FIELD: WHY`.
"""
from __future__ import annotations

import importlib
import json
import math
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import InputFileError, is_bare_name, not_a_file
from .fileio import NotRegularFile, atomic_open, open_regular, read_json
from .joints import KINDS as JOINT_KINDS
from .robot import ROBOTS_DIR, Robot, load_robot

FORMAT = "symgen-runlog"
VERSION = 1
FILENAME = "runlog.npz"
QUAT_NORM_TOL = 1e-6

# key -> (shape with symbols K = rows, n = joints, m = task rows; dtype kind "f" or "i";
#         finite: "all" rows, "ok" rows (status 0: the failing last row of a stopped run may
#         hold the failed attempt's non-finite values) or "none")
ROW_FIELDS: dict[str, tuple[tuple, str, str]] = {
    "t": (("K",), "f", "all"),
    "status": (("K",), "i", "all"),
    "theta": (("K", "n"), "f", "all"),
    "qdot": (("K", "n"), "f", "ok"),
    "quat": (("K", 4), "f", "all"),
    "p_e": (("K", 3), "f", "ok"),
    "R_e": (("K", 3, 3), "f", "ok"),
    "b": (("K", "m"), "f", "ok"),
    "Aqdot": (("K", "m"), "f", "ok"),
    "lam": (("K",), "f", "ok"),
    "sigma": (("K",), "f", "ok"),
    "singular": (("K",), "i", "all"),
    "p_d": (("K", 3), "f", "all"),
    "R_d": (("K", 3, 3), "f", "all"),
    # several end effectors (optional)
    "p_e_ee": (("K", "k", 3), "f", "ok"),
    "R_e_ee": (("K", "k", 3, 3), "f", "ok"),
    "p_d_ee": (("K", "k", 3), "f", "all"),
    "R_d_ee": (("K", "k", 3, 3), "f", "all"),
}
OPTIONAL_ROW_FIELDS = ("p_e_ee", "R_e_ee", "p_d_ee", "R_d_ee")
TARGET_FIELDS: dict[str, tuple[tuple, str, str]] = {
    "p_target": ((3,), "f", "all"),
    "R_target": ((3, 3), "f", "all"),
    "quat_target": ((4,), "f", "all"),
    "p_target_ee": (("k", 3), "f", "all"),
    "R_target_ee": (("k", 3, 3), "f", "all"),
}
ARRAY_FIELDS = {**ROW_FIELDS, **TARGET_FIELDS}
META_KEY = "meta"
META_FIELDS = ("format", "version", "robot", "robot_sha256", "robot_path", "joint_names", "joint_kinds",
               "scenario", "backend", "status", "status_code", "dt", "mode")


class RunLogError(InputFileError):
    """A run-log file is invalid: one line `FILE: FIELD: WHY`."""

    kind = "run log"

    def __init__(self, source, fld: str, why: str):
        super().__init__(str(source), [(fld, why)])
        self.field, self.why = fld, why
        self.args = (f"{source}: {fld}: {why}",)


@dataclass
class RunLog:
    arrays: dict = field(repr=False)     # key -> np.ndarray (ARRAY_FIELDS), SI units
    meta: dict
    source: str = "<memory>"
    robot: Robot | None = field(default=None, repr=False)   # loaded and sha-checked by load()

    def __getitem__(self, key):
        return self.arrays[key]

    def __contains__(self, key):
        return key in self.arrays

    # the arrays the tools read, and the metadata entries, as attributes (log.t, log.backend)
    ARRAY_ATTRIBUTES = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e")
    META_ATTRIBUTES = ("robot_sha256", "robot_path", "backend", "scenario", "mode")

    def __getattr__(self, name):
        if name in RunLog.ARRAY_ATTRIBUTES:
            return self.arrays[name]
        if name in RunLog.META_ATTRIBUTES:
            return self.meta[name]
        raise AttributeError(f"RunLog has no attribute {name!r}")

    @property
    def n(self) -> int:
        return int(self.theta.shape[1])

    @property
    def complete(self) -> bool:
        """False if the producer stopped early (non-zero status on the last row)."""
        return int(self.status[-1]) == 0

    def head(self, rows: int) -> "RunLog":
        """The first `rows` rows (a shorter run with the same metadata and robot)."""
        if not 1 <= rows <= len(self.t):
            raise ValueError(f"rows must be 1..{len(self.t)}, got {rows}")
        arrays = {k: (v[:rows].copy() if k in ROW_FIELDS else v) for k, v in self.arrays.items()}
        return RunLog(arrays, dict(self.meta), f"{self.source}[:{rows}]", self.robot)


# ------------------------------------------------------------------ status names


def status_name(code: int) -> str:
    """Name of a planner status code ("OK", "RATE_LIMIT", ... as summary.json's "status"), from
    the planner's Status enum (wherever the reference planner lives)."""
    for module in ("symgen.reference.planner_numpy", "symgen.planning.planner"):
        try:
            enum = importlib.import_module(module).Status
        except (ImportError, AttributeError):
            continue
        try:
            return enum(int(code)).name
        except ValueError:
            return f"UNKNOWN_{int(code)}"
    return f"STATUS_{int(code)}"


# ------------------------------------------------------------------ checks


def _resolve(path, writing: bool = False) -> Path:
    """A folder means FOLDER/runlog.npz (when writing: any path not ending in .npz)."""
    p = Path(path)
    return p / FILENAME if p.is_dir() or (writing and p.suffix != ".npz") else p


def _check_arrays(arrays: dict, source) -> dict:
    """Validated copies (float64 / int64) of the run-log arrays; RunLogError on the first problem."""
    def fail(fld, why):
        raise RunLogError(source, fld, why)

    for key in ROW_FIELDS:
        if key not in arrays and key not in OPTIONAL_ROW_FIELDS:
            fail(key, "missing array")
    dims: dict[str, int] = {}
    out = {}
    for key, (shape, kind, _) in ARRAY_FIELDS.items():
        if key not in arrays:
            continue
        a = np.asarray(arrays[key])
        if a.dtype.kind not in ("fiu" if kind == "f" else "iub"):
            fail(key, f"dtype {a.dtype} is not {'a float' if kind == 'f' else 'an integer'} type")
        if a.ndim != len(shape):
            fail(key, f"shape {a.shape} has {a.ndim} dimensions, expected {len(shape)} ({_shape_text(shape)})")
        for d, s in zip(a.shape, shape):
            if isinstance(s, str):
                if dims.setdefault(s, d) != d:
                    fail(key, f"shape {a.shape} does not match the other arrays ({s} = {dims[s]})")
            elif d != s:
                fail(key, f"shape {a.shape}, expected {_shape_text(shape)}")
        out[key] = a.astype(np.float64 if kind == "f" else np.int64)
    if dims["K"] < 1:
        fail("t", "no rows")
    if dims["n"] < 1:
        fail("theta", "no joints (shape (K+1, 0))")
    if dims["m"] < 1:
        fail("b", "no task rows (shape (K+1, 0))")
    status = out["status"]
    if np.any(status[:-1] != 0):
        k = int(np.flatnonzero(status[:-1] != 0)[0])
        fail("status", f"row {k} is {int(status[k])}: only the last row of a stopped run may be non-zero")
    ok_rows = status == 0
    for key, (_, _, finite) in ARRAY_FIELDS.items():
        if key not in out or finite == "none":
            continue
        a = out[key].reshape(out[key].shape[0], -1) if key in ROW_FIELDS else out[key].reshape(1, -1)
        bad = ~np.isfinite(a).all(axis=1)
        if finite == "ok" and key in ROW_FIELDS:
            bad &= ok_rows
        if bad.any():
            where = f"row {int(np.flatnonzero(bad)[0])}" if key in ROW_FIELDS else "value"
            fail(key, f"non-finite {where}")
    t = out["t"]
    if t.size > 1 and not np.all(np.diff(t) > 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0])
        fail("t", f"not strictly increasing (row {k + 1}: {float(t[k + 1])!r} after {float(t[k])!r})")
    for key in ("quat", "quat_target"):
        if key in out:
            q = out[key].reshape(-1, 4)
            err = np.abs(np.linalg.norm(q, axis=1) - 1.0)
            if np.any(err > QUAT_NORM_TOL):
                k = int(np.argmax(err))
                fail(key, f"{'row ' + str(k) + ' ' if key == 'quat' else ''}has norm "
                          f"{np.linalg.norm(q[k]):.9g}, not a unit quaternion [w x y z]")
    return out


def _shape_text(shape) -> str:
    names = {"K": "K+1"}
    return "(" + ", ".join(str(names.get(s, s)) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def _check_header(meta, source) -> None:
    """The format and version, checked before anything else in the file."""
    if not isinstance(meta, dict):
        raise RunLogError(source, META_KEY, f"must be a JSON object, got {type(meta).__name__}")
    if meta.get("format") != FORMAT:
        raise RunLogError(source, "meta.format", f"is {meta.get('format')!r}, expected {FORMAT!r}")
    if meta.get("version") != VERSION:
        raise RunLogError(source, "meta.version",
                          f"unknown version {meta.get('version')!r} (this symgen reads version {VERSION})")


def _check_meta(meta, n: int, source) -> dict:
    def fail(fld, why):
        raise RunLogError(source, f"meta.{fld}", why)

    _check_header(meta, source)
    for k in META_FIELDS:
        if k not in meta:
            fail(k, "missing")

    def string(k, allow_none=False):
        v = meta[k]
        if not (isinstance(v, str) and v) and not (allow_none and v is None):
            fail(k, f"must be a non-empty string{' or null' if allow_none else ''}, got {v!r}")

    for k in ("robot", "robot_path", "backend", "status"):
        string(k)
    string("scenario", allow_none=True)
    sha = meta["robot_sha256"]
    if not (isinstance(sha, str) and len(sha) == 64 and all(c in "0123456789abcdef" for c in sha)):
        fail("robot_sha256", f"must be 64 lowercase hex digits, got {sha!r}")
    for k in ("joint_names", "joint_kinds"):
        v = meta[k]
        if not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
            fail(k, "must be a list of strings")
        if len(v) != n:
            fail(k, f"has {len(v)} entries, theta has {n} columns")
    unknown = [k for k in meta["joint_kinds"] if k not in JOINT_KINDS]
    if unknown:
        fail("joint_kinds", f"unknown joint kind {unknown[0]!r} (known: {', '.join(JOINT_KINDS)})")
    if not _is_int(meta["status_code"]):
        fail("status_code", f"must be an integer, got {meta['status_code']!r}")
    dt = meta["dt"]
    if not (isinstance(dt, (int, float)) and not isinstance(dt, bool) and math.isfinite(dt) and dt > 0):
        fail("dt", f"must be a finite number > 0, got {dt!r}")
    if meta["mode"] is not None and not _is_int(meta["mode"]):
        fail("mode", f"must be an integer or null, got {meta['mode']!r}")
    ees = meta.get("end_effectors")   # optional (logs before it was recorded: the robot file's)
    if ees is not None and not (isinstance(ees, list) and ees and all(isinstance(x, str) for x in ees)):
        fail("end_effectors", f"must be a non-empty list of strings, got {ees!r}")
    return meta


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _same_file(a, b) -> bool:
    """Robot file paths `a` and `b` name one file (False when either is unknown)."""
    if not a or not b:
        return False
    try:
        return Path(str(a)).resolve() == Path(str(b)).resolve()
    except (OSError, RuntimeError, ValueError):
        return False


def check_robot(meta: dict, robot: Robot, source, overridden: bool = False) -> Robot:
    """RunLogError unless `robot` is the one the log was made with (sha256, joints)."""
    if robot.sha256 != meta["robot_sha256"]:
        how = "the given robot" if overridden else "the robot file"
        made = f"{meta['robot_sha256'][:12]}..."
        if _same_file(robot.source, meta.get("robot_path")):
            why = "the file changed since the run: re-run the planner, or point at the original robot file"
        else:   # another robot file altogether
            why = (f"the run was made with robot {meta.get('robot')!r} of {meta.get('robot_path')}, not this "
                   "one: give the run log of this robot, or that robot")
        raise RunLogError(source, "meta.robot_sha256",
                          f"{how} {robot.source} has sha256 {robot.sha256[:12]}..., the run log was made with "
                          f"{made} ({why})")
    # the joints' names (an older symgen wrote their links' names: a URDF's differ)
    if meta["joint_names"] not in (robot.joint_names, [l.name for l in robot.joint_links]) or \
            [k.name for k in robot.joint_kinds] != meta["joint_kinds"]:
        raise RunLogError(source, "meta.joint_names",
                          f"{meta['joint_names']} / {meta['joint_kinds']} are not robot {robot.name}'s joints")
    ees = meta.get("end_effectors")
    if ees is not None and list(robot.end_effectors) != ees:
        raise RunLogError(source, "meta.end_effectors",
                          f"the run was made with the end effectors {', '.join(ees)}, the robot has "
                          f"{', '.join(robot.end_effectors)}")
    return robot


def _load_robot(meta: dict, source, robot) -> Robot:
    if isinstance(robot, Robot):
        return check_robot(meta, robot, source, overridden=True)
    path = Path(robot) if robot is not None else Path(meta["robot_path"])
    fld = "robot (override)" if robot is not None else "meta.robot_path"
    if robot is not None and is_bare_name(str(robot)) and not_a_file(ROBOTS_DIR / f"{robot}.toml") is None:
        path = ROBOTS_DIR / f"{robot}.toml"   # a bare shipped name is the shipped robot, as everywhere
    elif not path.exists():
        # a shipped robot by name (`--robot xu2008`), or, when the recorded path is gone (a run
        # made in another install), the shipped robot the log names if it is the same file
        name = str(robot) if robot is not None else str(meta.get("robot", ""))
        shipped = ROBOTS_DIR / f"{name}.toml"
        if name and Path(name).name == name and shipped.is_file() and \
                (robot is not None or load_robot(shipped).sha256 == meta["robot_sha256"]):
            path = shipped
    if path.is_dir():
        raise RunLogError(source, fld, f"{path} is a folder, not a robot file")
    why = not_a_file(path)
    if why == "does not exist" and robot is None:
        raise RunLogError(source, fld, f"robot file {path} does not exist (moved? pass the robot file explicitly, "
                                       f"e.g. `symgen simulate --robot FILE`)")
    if why is not None:   # the --robot given (the hint above would name the option itself)
        raise RunLogError(source, fld, f"robot file {path} {why}")
    try:
        rob = load_robot(path, meta.get("end_effectors"))   # the run's selection and order
    except (OSError, ValueError) as e:
        # another robot's file lacks the run's end effectors: say whose run it is first
        try:
            other = load_robot(path)
        except (OSError, ValueError):
            other = None
        if other is not None:
            check_robot(meta, other, source, overridden=robot is not None)   # RunLogError: another robot
        raise RunLogError(source, fld, f"cannot load robot file {path}: {str(e).splitlines()[-1].strip()}") from None
    return check_robot(meta, rob, source, overridden=robot is not None)


# ------------------------------------------------------------------ save / load


def make(log: dict, *, robot: Robot, scenario=None, backend: str, dt: float | None = None,
         mode: int | None = None, status: str | None = None, status_code: int | None = None,
         source: str = "<memory>") -> RunLog:
    """A checked in-memory RunLog of the run-log dict `log` (docs/planner.md "Run log"; keys
    other than the run-log keys are dropped), with the metadata `save` writes. `scenario`: a
    name, None, or a Scenario (its name, dt and mode are used unless given). `dt` defaults to
    t[1] - t[0]; `status` / `status_code` (the producer's final status) to the planner Status
    of log["status"][-1]. RunLog.robot is `robot`."""
    if scenario is not None and not isinstance(scenario, str):
        dt = scenario.dt if dt is None else dt
        mode = scenario.mode if mode is None else mode
        scenario = scenario.name
    arrays = _check_arrays({k: log[k] for k in ARRAY_FIELDS if k in log}, source)
    if dt is None:
        t = arrays["t"]
        dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    code = int(arrays["status"][-1]) if status_code is None else int(status_code)
    src = Path(robot.source)
    meta = {
        "format": FORMAT, "version": VERSION, "robot": robot.name, "robot_sha256": robot.sha256,
        "robot_path": str(src.resolve()) if src.is_file() else robot.source,
        "joint_names": robot.joint_names, "joint_kinds": [k.name for k in robot.joint_kinds],
        "scenario": scenario, "backend": backend, "status": status or status_name(code),
        "status_code": code, "dt": float(dt), "mode": None if mode is None else int(mode),
        "end_effectors": list(robot.end_effectors),
    }
    _check_meta(meta, arrays["theta"].shape[1], source)
    return RunLog(arrays, meta, source, robot)


def save(path, log, *, robot: Robot | None = None, scenario=None, backend: str | None = None, **meta) -> Path:
    """Write a run log to `path` (a .npz, or a folder, created if needed: FOLDER/runlog.npz)
    atomically and return
    the path. `log`: a RunLog (written as it is), or a run-log dict with the keyword arguments
    of `make` (robot, scenario, backend, dt, mode, status, status_code)."""
    path = _resolve(path, writing=True)
    if isinstance(log, RunLog):
        rl = log
    else:
        if robot is None or backend is None:
            raise TypeError("save(path, dict, ...) needs robot= and backend=")
        rl = make(log, robot=robot, scenario=scenario, backend=backend, source=str(path), **meta)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_open(path, "wb") as fh:
        np.savez_compressed(fh, **rl.arrays, **{META_KEY: np.array(json.dumps(rl.meta))})
        fh.flush()
        os.fsync(fh.fileno())
    return path


def wrote_run_folder(folder) -> bool:
    """Whether `folder` holds a run symgen wrote: a run log (FOLDER/runlog.npz, its meta a
    symgen-runlog header), or the summary.json of a run that made none (an NLP that failed
    before a trajectory: a JSON object naming the scenario, its file, the robot, the backend
    and the status).
    The folder is a previous run's, whose files a new run replaces."""
    path = Path(folder) / FILENAME
    try:
        if path.is_file():
            with open_regular(path) as f:
                if zipfile.is_zipfile(f):
                    with np.load(f, allow_pickle=False) as npz:
                        meta = json.loads(str(npz[META_KEY]))
                    return isinstance(meta, dict) and meta.get("format") == FORMAT
    except NotRegularFile:
        raise
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError):
        return False
    summary = read_json(Path(folder) / "summary.json")
    return isinstance(summary, dict) and {"scenario", "source", "robot", "backend", "status"} <= summary.keys()


def load(path, *, robot: Robot | str | Path | None = None, check_robot_file: bool = True) -> RunLog:
    """Read and check a run log (`path`: a .npz or a folder holding runlog.npz). The robot is
    loaded from meta.robot_path (or `robot`: a Robot or a robot file, e.g. when the file moved)
    and must have the sha256 recorded in the log; check_robot_file=False skips that (RunLog.robot
    is then None unless `robot` is a Robot)."""
    path = _resolve(path)
    if not path.is_file():
        why = "no such file" if not path.exists() else "not a file"
        if not path.exists() and wrote_run_folder(path.parent):   # a run that made no trajectory
            summary = read_json(path.parent / "summary.json")
            status = summary.get("status") if isinstance(summary, dict) else None
            why += f": the folder's run made no trajectory (summary.json: status {status})"
        raise RunLogError(path, "<file>", why)
    if not zipfile.is_zipfile(path):
        raise RunLogError(path, "<file>", "not an .npz archive (not a zip file)")
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
        raise RunLogError(path, "<file>", f"cannot be read as .npz: {e}") from None
    with npz:
        names = set(npz.files)
        unknown = sorted(names - set(ARRAY_FIELDS) - {META_KEY})
        if unknown:
            raise RunLogError(path, unknown[0], "unknown array (not a run-log key)")
        if META_KEY not in names:
            raise RunLogError(path, META_KEY, "missing (the JSON metadata)")
        raw = {}
        for key in sorted(names):
            try:
                raw[key] = npz[key]
            except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
                raise RunLogError(path, key, f"cannot be read: {e}") from None
    m = raw.pop(META_KEY)
    if m.shape != () or m.dtype.kind != "U":
        raise RunLogError(path, META_KEY, f"must be one JSON string, got a {m.dtype} array of shape {m.shape}")
    try:
        meta = json.loads(str(m))
    except json.JSONDecodeError as e:
        raise RunLogError(path, META_KEY, f"not valid JSON: {e}") from None
    _check_header(meta, path)
    arrays = _check_arrays(raw, path)
    meta = _check_meta(meta, arrays["theta"].shape[1], path)
    rob = None
    if check_robot_file:
        rob = _load_robot(meta, path, robot)
    elif isinstance(robot, Robot):
        rob = robot
    if rob is not None:
        _check_joint_limits(arrays["theta"], rob, path)
    return RunLog(arrays, meta, str(path), rob)


# joint values beyond a limit by more than this (relative to the range, at least 1 rad or m)
# are no run's: the planner stops before a limit (JOINT_LIMIT), the NLP bounds its knots
# inside them; a float build's log may hold a value rounded across its limit
LIMIT_RTOL = 1e-6


def _values(count: int) -> str:
    return "1 value is" if count == 1 else f"{count} values are"


def _check_joint_limits(theta: np.ndarray, robot: Robot, path) -> None:
    """RunLogError naming the first row and joint whose value is beyond the robot's limits."""
    lo, hi = np.asarray(robot.lower_limits, dtype=float), np.asarray(robot.upper_limits, dtype=float)
    tol = LIMIT_RTOL * np.maximum(hi - lo, 1.0)
    bad = (theta < lo - tol) | (theta > hi + tol)
    if not bad.any():
        return
    k, j = (int(x) for x in np.argwhere(bad)[0])
    kind = robot.joint_kinds[j]
    sc, u = kind.display_scale, kind.display_unit
    raise RunLogError(path, "theta", f"row {k}: joint {j + 1} ({robot.joint_names[j]}) at {theta[k, j] * sc:.6g} {u} "
                                     f"is beyond its limits [{lo[j] * sc:.6g}, {hi[j] * sc:.6g}] {u} of robot "
                                     f"{robot.name} ({_values(int(bad.sum()))} beyond): no symgen run leaves them")
