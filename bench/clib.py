"""The package's C code as the bench times it: the runtime, one generated model and the bench's
timing loops (bench/src/bench_timing.c) in one shared library, built by the package's own
library builder; planners initialised through the package's own binding.

This module is the one place that knows which builder and which binding those are; the
timing scripts only see `build()` and `BenchLib`.
"""
from __future__ import annotations

import ctypes
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import common

HARNESS = common.SRC / "bench_timing.c"
_dp = ctypes.POINTER(ctypes.c_double)


def build(gen_dir: Path, tag: str) -> "BenchLib":
    """Build gen_dir's model + the runtime + the timing loops into bench/build/<tag>/."""
    from symgen.cplanner import build_shared_library

    out = common.BUILD / tag
    path = build_shared_library(gen_dir, out, "double", extra_sources=[HARNESS])
    man = common.manifest(gen_dir)
    return BenchLib(path, man["robot"], int(man["n"]))


@dataclass
class Planner:
    """One initialised planner: `initial` (the state after symgen_planner_init) and a `work`
    copy the timing loop steps (restarted from `initial` at the end of the path); `init` is
    what a separate process needs to initialise the same planner (callgrind_main.c)."""

    initial: ctypes.Structure | ctypes.Array   # opaque: only its address and size are used
    work: ctypes.Structure | ctypes.Array
    init: bytes
    steps: int


class BenchLib:
    def __init__(self, path: Path, prefix: str, n: int):
        self.path, self.prefix, self.n = Path(path), prefix, n
        self.lib = lib = ctypes.CDLL(str(self.path))
        ip, lp, vp = ctypes.c_int, ctypes.c_long, ctypes.c_void_p
        for name in ("bench_time_jg", "bench_time_terms"):
            getattr(lib, name).restype = ctypes.c_double
            getattr(lib, name).argtypes = [vp, ip, _dp, ip, ip]
        lib.bench_time_steps.restype = ctypes.c_double
        lib.bench_time_steps.argtypes = [vp, vp, lp, ctypes.POINTER(lp)]
        self.eval_Jg = getattr(lib, f"{prefix}_eval_Jg")
        self.eval_Jg.argtypes = [_dp, _dp, _dp]
        self.eval_terms = getattr(lib, f"{prefix}_eval_terms")

    @staticmethod
    def _p(a: np.ndarray):
        return a.ctypes.data_as(_dp)

    # ------------------------------------------------------------ generated functions

    def jg(self, quat, theta) -> np.ndarray:
        q = np.ascontiguousarray(quat, dtype=float)
        t = np.ascontiguousarray(theta, dtype=float)
        out = np.zeros(6 * self.n)
        if self.eval_Jg(self._p(q), self._p(t), self._p(out)) != 0:
            raise RuntimeError(f"{self.prefix}_eval_Jg failed")
        return out.reshape(6, self.n, order="F")

    def time(self, what: str, states: np.ndarray, reps: int) -> float:
        """ns per evaluation of `what` (jg | terms) over every state, `reps` times, loop in C."""
        s = np.ascontiguousarray(states, dtype=float)
        fn = {"jg": self.eval_Jg, "terms": self.eval_terms}[what]
        addr = ctypes.cast(fn, ctypes.c_void_p)
        return getattr(self.lib, f"bench_time_{what}")(addr, self.n, self._p(s), s.shape[0], reps)

    # ------------------------------------------------------------ the planner

    def planner(self, sc) -> Planner:
        """symgen_planner_init for scenario `sc` (a symgen.planning Scenario)."""
        return _init_planner(self, sc)

    def time_steps(self, p: Planner, steps: int) -> tuple[float, int]:
        """(ns per step, restarts) over `steps` steps from p.initial, loop in C."""
        initial, work = ctypes.addressof(p.initial), ctypes.addressof(p.work)
        ctypes.memmove(work, initial, ctypes.sizeof(p.initial))
        restarts = ctypes.c_long(0)
        ns = self.lib.bench_time_steps(initial, work, steps, ctypes.byref(restarts))
        return ns, int(restarts.value)


def _init_planner(blib: BenchLib, sc) -> Planner:
    """Today through symgen.cplanner's struct mirrors and symgen.planning.backends.c_config."""
    from symgen import cplanner
    from symgen.planning.backends import c_config

    lib, real, _terms, Model, Config, PlannerT, _info = cplanner._load(blib.path)
    cfg = c_config(sc)
    c = Config()
    c.mode = sc.mode
    c.damping = cplanner.DAMPING[cfg["damping"]]
    c.integrator = cplanner.INTEGRATORS[cfg["integrator"]]
    c.dt, c.t_f, c.t_s = cfg["dt"], cfg["t_f"], cfg["t_s"]
    c.lambda_, c.epsilon, c.lambda_max = cfg["lambda"], cfg["epsilon"], cfg["lambda_max"]
    c.feedback_gain = cfg["feedback_gain"]
    c.p_target = (real * 3)(*cfg["p_target"])
    c.R_target = (real * 9)(*np.asarray(cfg["R_target"]).ravel(order="F"))
    c.quat_base_target = (real * 4)(*cfg["quat_base_target"])
    theta0 = (real * sc.robot.n)(*sc.theta0)
    quat0 = (real * 4)(*sc.quat0)
    initial = PlannerT()
    model = Model.in_dll(lib, f"{blib.prefix}_model")
    st = lib.symgen_planner_init(ctypes.byref(initial), ctypes.byref(model), ctypes.byref(c), theta0, quat0)
    if st != 0:
        raise cplanner.CPlannerError("symgen_planner_init failed", st)
    init = struct.pack("<ii", sc.robot.n, ctypes.sizeof(c)) + bytes(c) + bytes(theta0) + bytes(quat0)
    return Planner(initial, PlannerT(), init, sc.steps)
