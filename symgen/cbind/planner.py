"""The C planner (symgen_planner_*) through the binding: whole runs and single steps.

    lib = load(build_library("generated/xu2008"))
    log = run(lib, "xu2008_model", config, theta0, quat0)       # docs/planner.md "Run log"

The planner, config and step-info structs are opaque buffers of the sizes C reports
(symgen_build_info), aligned as C says; the config is filled and the step info read
through C's field tables, the state read with symgen_planner_get_state. The mode table,
the status names and the damping / integrator names all come from the library.

`config` keys are the symgen_config_t field names C lists (mode, damping, integrator, dt,
t_f, t_s, lambda, epsilon, lambda_max, feedback_gain, p_target, R_target,
quat_base_target), with the aliases lam -> lambda and quat_target -> quat_base_target:

| key | default | meaning |
| --- | --- | --- |
| `mode` | required | a mode id of the library's mode table (or its name) |
| `damping` | required | a name C gives ("constant", "adaptive", "none") or the C integer |
| `integrator` | "euler" | a name C gives ("euler", "rk4") or the C integer |
| `dt`, `t_f`, `t_s`, `epsilon` | required | timing (s), singular-region threshold |
| `lambda`, `lambda_max`, `feedback_gain` | 0 | damping factor, adaptive ceiling, gain K (1/s) |
| `p_target`, `R_target` | the start pose | end-effector target (3; 3x3, row index first); with k end effectors (k, 3) and (k, 3, 3), end effector e in row e |
| `quat_base_target` | quat0 | base target attitude [w x y z] |

Values go to C unchanged (C validates: a bad value raises CError with the C status).
The config's target arrays hold SYMGEN_MAX_EE blocks (symgen_build_info max_ee); the
binding fills the model's k (argument `k`, default 1) and leaves the rest 0.
"""
from __future__ import annotations

import ctypes
import numpy as np

from ..planning.modes import Mode
from .library import CError, Library, load
from .validate import check_config

ALIASES = {"lam": "lambda", "quat_target": "quat_base_target"}
REQUIRED = ("mode", "damping", "dt", "t_f", "t_s", "epsilon")
DEFAULTS = {"integrator": "euler", "lambda": 0.0, "lambda_max": 0.0, "feedback_gain": 0.0}
RUN_LOG_KEYS = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot",
                "lam", "sigma", "singular", "p_d", "R_d")

# with k > 1 end effectors: every end effector's pose and path (p_e ... are end effector 0's)
MULTI_EE_KEYS = ("p_e_ee", "R_e_ee", "p_d_ee", "R_d_ee")

_P = ctypes.c_void_p


class ConfigError(CError):
    """A config symgen_planner_init would refuse (symgen.cbind.validate): `field` is the
    symgen_config_t field (or theta0, theta0[i], quat0), `why` the rule it breaks."""

    def __init__(self, lib: Library, field: str, status_name: str, why: str):
        self.field, self.why = field, why
        super().__init__(f"config {field}: {why}", lib.statuses.get(status_name), status_name)


def _library(lib) -> Library:
    return lib if isinstance(lib, Library) else load(lib)


def _declare(lib: Library) -> None:
    d, preal = lib.dll, ctypes.POINTER(lib.real)
    for fn, args in (("symgen_planner_init", [_P, _P, _P, preal, preal]),
                     ("symgen_planner_step", [_P, _P]),
                     ("symgen_planner_observe", [_P, _P]),
                     ("symgen_planner_get_state", [_P, preal, preal, ctypes.POINTER(ctypes.c_int32)]),
                     ("symgen_planner_steps_total", [_P, ctypes.POINTER(ctypes.c_int32)])):
        getattr(d, fn).restype = ctypes.c_int
        getattr(d, fn).argtypes = args


def mode_table(lib) -> tuple[Mode, ...]:
    """The library's mode table (symgen_mode_info rows, test-only rows included in a
    -DSYMGEN_TEST_MODES build)."""
    return _library(lib).modes


def _option(lib: Library, value, names: dict[str, int], what: str) -> int:
    if isinstance(value, str):
        if value not in names:
            raise CError(f"unknown {what} {value!r} (the library knows {', '.join(names)})",
                         lib.statuses["SYMGEN_ERR_MODE"], "SYMGEN_ERR_MODE")
        return names[value]
    if isinstance(value, (bool, float)) or not isinstance(value, (int, np.integer)):
        raise CError(f"{what} must be a name or the C integer, got {value!r}",
                     lib.statuses["SYMGEN_ERR_MODE"], "SYMGEN_ERR_MODE")
    return int(value)


def _normalise(lib: Library, config: dict) -> dict:
    cfg = {}
    for key, value in config.items():
        name = ALIASES.get(key, key)
        if name not in lib.config_fields:
            raise ValueError(f"unknown config key {key!r} (symgen_config_t has "
                             f"{', '.join(lib.config_fields)}; aliases {', '.join(ALIASES)})")
        if name in cfg:
            raise ValueError(f"config key {name!r} given twice (as {key!r} and its alias)")
        cfg[name] = value
    missing = [k for k in REQUIRED if k not in cfg]
    if missing:
        raise ValueError(f"config is missing {', '.join(missing)}")
    modes = {m.name: m.id for m in lib.modes}
    cfg["mode"] = modes[cfg["mode"]] if isinstance(cfg["mode"], str) and cfg["mode"] in modes else cfg["mode"]
    cfg["mode"] = _option(lib, cfg["mode"], {}, "mode")
    cfg["damping"] = _option(lib, cfg["damping"], lib.dampings, "damping")
    cfg["integrator"] = _option(lib, cfg.get("integrator", DEFAULTS["integrator"]), lib.integrators, "integrator")
    for k, v in DEFAULTS.items():
        cfg.setdefault(k, v)
    return cfg


def config_struct(lib, cfg: dict):
    """A symgen_config_t of `lib` (symgen.cbind.library.Library) filled from the binding's
    config dict: R_target per end effector and column-major as C keeps it, p_target and
    R_target padded to SYMGEN_MAX_EE blocks (the model's k first)."""
    c = lib.config()
    for name, value in cfg.items():
        if name == "R_target":   # per end effector, column-major in C
            value = np.asarray(value, dtype=float).reshape(-1, 3, 3).transpose(0, 2, 1).ravel()
        if name in ("p_target", "R_target"):   # SYMGEN_MAX_EE blocks, the model's k first
            value = np.asarray(value, dtype=float).ravel()
            if value.size < c[name].size:
                value = np.concatenate([value, np.zeros(c[name].size - value.size)])
        c[name] = value
    return c


class CPlanner:
    """One initialised C planner (symgen_planner_t in a caller-owned buffer)."""

    def __init__(self, lib, model_symbol: str, config: dict, theta0, quat0, limits=None, k: int = 1):
        self.lib = lib = _library(lib)
        if not 1 <= k <= lib.max_ee:
            raise CError(f"the model has k = {k} end effectors; this build takes 1..{lib.max_ee} "
                         f"(SYMGEN_MAX_EE = {lib.max_ee})", lib.statuses["SYMGEN_ERR_RANGE"], "SYMGEN_ERR_RANGE")
        self.k = k
        _declare(lib)
        self.model = lib.symbol(model_symbol)
        self.model_symbol = model_symbol
        theta0 = np.asarray(theta0, dtype=float).ravel()
        quat0 = np.asarray(quat0, dtype=float).ravel()
        if quat0.size != 4:
            raise ConfigError(lib, "quat0", "SYMGEN_ERR_RANGE", f"must have 4 entries, got {quat0.size}")
        cfg = _normalise(lib, config)
        # symgen_planner_init's rules first, in Python, so a refusal names its field
        probe = {"quat_base_target": quat0, "p_target": np.zeros((k, 3)), "R_target": np.tile(np.eye(3), (k, 1, 1)), **cfg}
        problems = check_config(lib, probe, theta0, quat0, *(limits or (None, None)))
        if problems:
            raise ConfigError(lib, *problems[0])
        self.mode = next((m for m in lib.modes if m.id == cfg["mode"]), None)   # None: init refuses
        self.n = theta0.size                    # checked against the model's n after init
        self._theta0 = lib.reals(np.concatenate([theta0, np.zeros(lib.max_n - theta0.size)]))
        self._quat0 = lib.reals(quat0)
        self.info = lib.step_info()
        self.planner = lib.opaque("sizeof_planner")
        cfg.setdefault("quat_base_target", quat0)
        if "p_target" not in cfg or "R_target" not in cfg:   # the start pose, as C sees it
            self._init({**cfg, "p_target": np.zeros((k, 3)), "R_target": np.tile(np.eye(3), (k, 1, 1))})
            start = self.observe()
            cfg.setdefault("p_target", start["p_e_ee"] if k > 1 else start["p_e"])
            cfg.setdefault("R_target", start["R_e_ee"] if k > 1 else start["R_e"])
        self._init(cfg)
        self.config = cfg
        # n: the entries symgen_planner_get_state writes (the model's n)
        probe = lib.reals(np.full(lib.max_n, np.nan))
        self._get_state(probe, lib.reals(count=4))
        n = int(np.count_nonzero(~np.isnan(probe)))
        if n != theta0.size:
            raise CError(f"theta0 has {theta0.size} values, model {model_symbol} has n = {n}",
                         lib.statuses["SYMGEN_ERR_RANGE"], "SYMGEN_ERR_RANGE")
        steps = ctypes.c_int32()
        lib.check(lib.dll.symgen_planner_steps_total(self.planner.ptr, ctypes.byref(steps)),
                  "symgen_planner_steps_total")
        self.steps_total = int(steps.value)
        self._theta, self._quat = lib.reals(count=lib.max_n), lib.reals(count=4)

    def _init(self, cfg: dict) -> None:
        lib = self.lib
        c = config_struct(lib, cfg)
        preal = ctypes.POINTER(lib.real)
        lib.check(lib.dll.symgen_planner_init(self.planner.ptr, ctypes.c_void_p(self.model), c.ptr,
                                              self._theta0.ctypes.data_as(preal),
                                              self._quat0.ctypes.data_as(preal)), "symgen_planner_init")

    def _get_state(self, theta, quat) -> int:
        k = ctypes.c_int32()
        preal = ctypes.POINTER(self.lib.real)
        self.lib.check(self.lib.dll.symgen_planner_get_state(
            self.planner.ptr, theta.ctypes.data_as(preal), quat.ctypes.data_as(preal), ctypes.byref(k)),
            "symgen_planner_get_state")
        return int(k.value)

    def state(self) -> tuple[np.ndarray, np.ndarray, int]:
        """(theta, quat, k) of the planner now."""
        k = self._get_state(self._theta, self._quat)
        return self._theta[: self.n].astype(float), self._quat.astype(float), k

    def _read_info(self) -> dict:
        """The step info; p_e, R_e, p_d, R_d of end effector 0, and with k > 1 end effectors
        also p_e_ee, p_d_ee (k, 3) and R_e_ee, R_d_ee (k, 3, 3) of all of them."""
        v = self.info.views
        m = self.mode.m if self.mode is not None else self.lib.max_m
        k = self.k
        pe = v["p_e"][: 3 * k].reshape(k, 3).astype(float)
        pd = v["p_d"][: 3 * k].reshape(k, 3).astype(float)
        Re = v["R_e"][: 9 * k].reshape(k, 3, 3).transpose(0, 2, 1).astype(float)   # column-major blocks
        Rd = v["R_d"][: 9 * k].reshape(k, 3, 3).transpose(0, 2, 1).astype(float)
        out = {"k": int(v["k"][0]), "singular": int(v["singular_region"][0]), "t": float(v["t"][0]),
               "least_squares": int(v["least_squares"][0]),
               "qdot": v["qdot"][: self.n].astype(float), "b": v["b"][:m].astype(float),
               "Aqdot": v["Aqdot"][:m].astype(float), "lam": float(v["lambda"][0]),
               "sigma": float(v["sigma"][0]), "p_e": pe[0].copy(), "R_e": Re[0].copy(),
               "p_d": pd[0].copy(), "R_d": Rd[0].copy()}
        if k > 1:
            out.update(p_e_ee=pe, R_e_ee=Re, p_d_ee=pd, R_d_ee=Rd)
        return out

    def step(self) -> tuple[int, dict]:
        """One symgen_planner_step: (the C status, the step info)."""
        st = self.lib.dll.symgen_planner_step(self.planner.ptr, self.info.ptr)
        return int(st), self._read_info()

    def observe(self) -> dict:
        """symgen_planner_observe: the current state's info (CError if it fails)."""
        st = self.lib.dll.symgen_planner_observe(self.planner.ptr, self.info.ptr)
        info = self._read_info()
        info["status"] = int(st)
        if st != 0 and self.lib.status_name(st) != "SYMGEN_ERR_MODEL":
            self.lib.check(st, "symgen_planner_observe")
        return info


def run(lib, model_symbol: str, config: dict, theta0, quat0, limits=None, k: int = 1) -> dict:
    """Run the C planner from (theta0, quat0) to the end or the first failing step: the run
    log of docs/planner.md (one row per state k = 0..K; b and Aqdot the mode's m rows) plus
    the resolved targets p_target, R_target, quat_target. CError when the library, the
    model symbol or the config is unusable (init's status attached; ConfigError naming the
    field when a rule of init is broken). limits: (lower, upper) of the model's joints, to
    name a theta0 outside them before C is called. k: the model's end effectors; with k > 1
    the log also holds p_e_ee, p_d_ee (K+1, k, 3), R_e_ee, R_d_ee (K+1, k, 3, 3) and the
    targets p_target_ee (k, 3), R_target_ee (k, 3, 3) (p_e, R_e, ... are end effector 0's)."""
    P = CPlanner(lib, model_symbol, config, theta0, quat0, limits, k=k)
    n, m = P.n, P.mode.m
    model_failed = P.lib.statuses["SYMGEN_ERR_MODEL"]
    ee_keys = MULTI_EE_KEYS if k > 1 else ()
    # the log's arrays, allocated for every row a run can have (K + 1) and cut to the rows
    # it has: a list of small arrays per step took 5x the memory (2.3 GB for 1e6 steps)
    cap = P.steps_total + 1
    rows: dict[str, np.ndarray] = {}
    count = [0]

    def put(key, value, dtype=float):
        a = rows.get(key)
        if a is None:
            a = rows[key] = np.empty((cap,) + np.shape(value), dtype=dtype)
        a[count[0]] = value

    def record(info, status, theta, quat, moving: bool, lam, sigma, singular, pose_valid=True):
        put("t", info["t"])
        put("status", int(status), int)
        put("theta", theta)
        put("quat", quat)
        put("qdot", info["qdot"] if moving else np.zeros(n))
        put("b", info["b"] if moving else np.zeros(m))
        put("Aqdot", info["Aqdot"] if moving else np.zeros(m))
        put("p_e", info["p_e"] if pose_valid else np.full(3, np.nan))
        put("R_e", info["R_e"] if pose_valid else np.full((3, 3), np.nan))
        put("p_d", info["p_d"])
        put("R_d", info["R_d"])
        put("lam", float(lam))
        put("sigma", float(sigma))
        put("singular", int(singular), int)
        for key in ee_keys:
            pose = key.startswith(("p_e", "R_e"))
            put(key, info[key] if pose_valid or not pose else np.full(info[key].shape, np.nan))
        count[0] += 1

    stopped = False
    for _ in range(P.steps_total):
        theta, quat, _k = P.state()
        st, info = P.step()
        if st == 0:
            record(info, 0, theta, quat, True, info["lam"], info["sigma"], info["singular"])
            continue
        # stopped: the state is unchanged; the row carries the failed attempt's diagnostics
        record(info, st, theta, quat, False, info["lam"], info["sigma"], info["singular"],
               pose_valid=st != model_failed)
        stopped = True
        break
    if not stopped:
        final = P.observe()
        st = final["status"]
        theta, quat, _k = P.state()
        i = count[0] - 1
        prev = (rows["lam"][i], rows["sigma"][i], int(rows["singular"][i])) if count[0] else (0.0, 0.0, 0)
        record(final, st, theta, quat, False, *prev, pose_valid=st == 0)
    log = {key: a[:count[0]].copy() if count[0] < cap else a for key, a in rows.items()}
    p_t = np.asarray(P.config["p_target"], dtype=float).reshape(k, 3)
    R_t = np.asarray(P.config["R_target"], dtype=float).reshape(k, 3, 3)
    log["p_target"], log["R_target"] = p_t[0].copy(), R_t[0].copy()
    if k > 1:
        log["p_target_ee"], log["R_target_ee"] = p_t.copy(), R_t.copy()
    log["quat_target"] = np.asarray(P.config["quat_base_target"], dtype=float).ravel().copy()
    return log

