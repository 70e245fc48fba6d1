"""The package's C code as the bench times it: the runtime, one generated model and the bench's
timing loops (bench/src/bench_timing.c) in one shared library, built by the package's own
library builder; planners initialised through the package's own binding.

Builder: symgen.cbind.build (runtime_c/sources.mk + the generated folder + extra sources);
binding: symgen.cbind (opaque buffers, config through C's field tables). The timing scripts
only see `build()` and `BenchLib`.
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
DEFAULT_MAX_N = 12   # symgen.h's default SYMGEN_MAX_N


def build(gen_dir: Path, tag: str, cc: str | None = None, runtime_dir: Path | None = None) -> "BenchLib":
    """gen_dir's model + the runtime + the timing loops, by symgen.cbind.build (cached by
    content in bench/build/cbind/); `tag` names the folder of the bench's own files; `cc`
    another compiler (bench/flags_study.py: a wrapper adding flags); `runtime_dir` another
    runtime_c/ (bench/runtime_ab.py: an earlier commit's)."""
    from symgen.cbind.build import build_library, manifest_defines

    man = common.manifest(gen_dir)
    # above the runtime's default bound the generated build files set SYMGEN_MAX_N = n
    # (symgen.codegen.generator.runtime_max_n): the same here
    defines = [f"SYMGEN_MAX_N={man['n']}"] if int(man["n"]) > DEFAULT_MAX_N else []
    kw = dict(extra_sources=[HARNESS], cache_dir=common.BUILD / "cbind", cc=cc, defines=defines,
              runtime_dir=runtime_dir)
    path = build_library(gen_dir, **kw)
    lib = BenchLib(path, man["robot"], int(man["n"]), common.BUILD / tag)
    # every -D the library was built with: these and the manifest's build sizes (SYMGEN_MAX_EE,
    # SYMGEN_MAX_M of a robot with several end effectors), which build_library adds where
    # these do not set them; a driver compiled against the library needs the same struct sizes
    given = {d.partition("=")[0] for d in defines}
    lib.defines = defines + [d for d in manifest_defines(gen_dir) if d.partition("=")[0] not in given]
    # what callgrind counts: the same build without the package's host ISA flags (valgrind
    # 3.19 cannot decode all of -mavx's VEX forms; the same library where there are none),
    # built when a count first asks for it
    lib.build_counted = lambda: build_library(gen_dir, **kw, host_isa=False)
    return lib


def copies(lib: "BenchLib", k: int = common.COPIES) -> list["BenchLib"]:
    """`lib` and k - 1 fresh copies of its library file (common.fresh_copy), each loaded as a
    library of its own: the placements a comparison takes the median over."""
    out = [lib]
    for i in range(1, k):
        c = BenchLib(common.fresh_copy(lib.path, i), lib.prefix, lib.n, lib.workdir)
        c.defines, c.build_counted = lib.defines, lib.build_counted
        out.append(c)
    return out


@dataclass
class Planner:
    """One initialised planner: `initial` (the state after symgen_planner_init) and a `work`
    copy the timing loops step on from where the last one stopped (restarted from `initial`
    at the end of the path); `init` is
    what a separate process needs to initialise the same planner (callgrind_main.c)."""

    initial: object     # symgen.cbind.library.Struct buffers: only their addresses are used
    work: object
    init: bytes
    steps: int
    owner: object       # the binding's CPlanner that owns `initial`


class BenchLib:
    """One bench library: `path` (the shared library), `prefix` (the robot's symbol prefix),
    `n`, `workdir` (bench/build/<tag>/, for the bench's own files)."""

    def __init__(self, path: Path, prefix: str, n: int, workdir: Path):
        from symgen.cbind.library import load

        self.path, self.prefix, self.n, self.workdir = Path(path), prefix, n, Path(workdir)
        self.defines: list[str] = []   # the -D the library was built with (build())
        self.build_counted = lambda: self.path   # the library callgrind runs (build(): without -mavx)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.c = load(self.path)          # the binding's view of the library
        self.lib = lib = self.c.dll
        ip, lp, vp = ctypes.c_int, ctypes.c_long, ctypes.c_void_p
        lib.bench_time_eval.restype = ctypes.c_double
        lib.bench_time_eval.argtypes = [vp, vp, ip, _dp, ip, ip]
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
        jg = ctypes.cast(self.eval_Jg, ctypes.c_void_p) if what == "jg" else None
        terms = ctypes.cast(self.eval_terms, ctypes.c_void_p) if what == "terms" else None
        if jg is None and terms is None:
            raise ValueError(f"what must be 'jg' or 'terms', got {what!r}")
        return self.lib.bench_time_eval(jg, terms, self.n, self._p(s), s.shape[0], reps)

    # ------------------------------------------------------------ the planner

    def planner(self, sc) -> Planner:
        """symgen_planner_init for scenario `sc` (a symgen.planning Scenario)."""
        return _init_planner(self, sc)

    def time_steps(self, p: Planner, steps: int) -> tuple[float, int]:
        """(ns per step, restarts) over the next `steps` steps of p.work (restarted from
        p.initial at the end of the path), loop in C."""
        restarts = ctypes.c_long(0)
        ns = self.lib.bench_time_steps(p.initial.ptr, p.work.ptr, steps, ctypes.byref(restarts))
        return ns, int(restarts.value)

    def state(self, p: Planner) -> tuple[np.ndarray, np.ndarray, int]:
        """(theta, quat, k) of p.work (symgen_planner_get_state)."""
        theta, quat, k = self.c.reals(count=self.c.max_n), self.c.reals(count=4), ctypes.c_int32()
        preal = ctypes.POINTER(self.c.real)
        self.c.check(self.lib.symgen_planner_get_state(p.work.ptr, theta.ctypes.data_as(preal),
                                                       quat.ctypes.data_as(preal), ctypes.byref(k)),
                     "symgen_planner_get_state")
        return theta[: self.n].astype(float), quat.astype(float), int(k.value)


def _init_planner(blib: BenchLib, sc) -> Planner:
    """symgen_planner_init through the binding (symgen.cbind.planner.CPlanner) with the
    configuration the C backend uses (symgen.planning.backends.c_config)."""
    from symgen.cbind.planner import CPlanner, config_struct
    from symgen.planning.backends import c_config

    P = CPlanner(blib.c, f"{blib.prefix}_model", c_config(sc), sc.theta0, sc.quat0)
    # the same config as bytes, for a separate process (callgrind_main.c): the binding's
    # resolved config written through C's field table, as the binding's own init writes it
    cfg = config_struct(blib.c, P.config)
    size = blib.c.info["sizeof_config"]
    init = (struct.pack("<ii", P.n, size) + ctypes.string_at(cfg.address, size)
            + blib.c.reals(sc.theta0).tobytes() + blib.c.reals(sc.quat0).tobytes())
    work = blib.c.opaque("sizeof_planner")
    ctypes.memmove(work.address, P.planner.address, blib.c.info["sizeof_planner"])
    return Planner(P.planner, work, init, sc.steps, P)
