"""Pinocchio C++ J_g (bench/src/pinocchio_bench.cpp) in two builds, side by side with symgen:

- `library`: against the `pin` wheel's libpinocchio_default (explicit template
  instantiations), -O2, as a user linking the installed library gets it;
- `header_only`: every Pinocchio template compiled here, -O3 -march=native: the strongest
  build (issue 13).

The model is symgen.reference.pinocchio_model.build_pinocchio_model(robot), saved with
Model.saveToText and loaded by the C++ program. Each binary is cached in bench/build/ on the
hash of its source and flags (a build takes a minute or two).
"""
from __future__ import annotations

import ctypes
import hashlib
import json
import os
import shutil
import subprocess
import sysconfig
from pathlib import Path

import numpy as np

import common

SRC = common.SRC / "pinocchio_bench.cpp"
CXX = os.environ.get("CXX", "c++")
# Pinocchio's CMake config (lib/cmake/pinocchio) puts these on every consumer.
PIN_DEFINES = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
               "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]
BUILDS = {
    "library": {"flags": ["-O2", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"], "link_pinocchio": True,
                "label": "library (libpinocchio_default), -O2", "valgrind": True},
    # valgrind (3.19) stops with SIGILL on AVX-512 code, which -march=native emits on CPUs that
    # have it (bench/callgrind.py then reports n/a); AVX2 code it runs
    "header_only": {"flags": ["-O3", "-march=native"], "link_pinocchio": False,
                    "label": "header-only, -O3 -march=native", "valgrind": True},
}
NO_VALGRIND = "valgrind cannot run its -march=native code on this CPU (AVX-512)"
STRONGEST = "header_only"


def prefix() -> Path | None:
    """The cmeel prefix of the `pin` wheel (Pinocchio, Boost and, with cmeel-eigen, Eigen)."""
    for base in (sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]):
        p = Path(base) / "cmeel.prefix"
        if (p / "include" / "pinocchio").is_dir():
            return p
    return None


def missing() -> str | None:
    """Why the Pinocchio C++ benchmark cannot be built here, or None."""
    if os.environ.get("SYMGEN_BENCH_PINOCCHIO", "1") == "0":
        return "disabled by SYMGEN_BENCH_PINOCCHIO=0"
    p = prefix()
    if p is None:
        return "the `pin` wheel (Pinocchio headers, libpinocchio_default.so) is not installed"
    if not (p / "include" / "eigen3" / "Eigen").is_dir():
        return "Eigen headers missing: `.venv/bin/pip install cmeel-eigen`"
    if not (p / "lib" / "libpinocchio_default.so").exists():
        return "libpinocchio_default.so not found in the pin wheel"
    if shutil.which(CXX) is None:
        return f"no C++ compiler ({CXX})"
    return None


def binary(build: str, shared: bool = False) -> Path:
    """The compiled program for `build` (a key of BUILDS), compiled when not cached; with
    `shared` the same code as a shared library with the C interface pinb_* (InProcess)."""
    why = missing()
    if why:
        raise RuntimeError(why)
    spec, p = BUILDS[build], prefix()
    flags = [*spec["flags"], "-DNDEBUG", "-std=c++17", *PIN_DEFINES]
    if shared:
        flags += ["-DPIN_BENCH_SHARED", "-fPIC", "-shared", "-fvisibility=hidden", "-fvisibility-inlines-hidden",
                  "-Wl,-Bsymbolic"]
    # -march=native code belongs to this CPU: its model is part of the cache key
    cpu = [common.machine_cpu()] if "-march=native" in flags else []
    key = hashlib.sha256(SRC.read_bytes() + " ".join(flags + [str(p)] + cpu).encode()).hexdigest()[:12]
    exe = common.BUILD / (f"libpinocchio_bench-{build}-{key}.so" if shared else f"pinocchio_bench-{build}-{key}")
    if not exe.exists():
        common.BUILD.mkdir(parents=True, exist_ok=True)
        lib = p / "lib"
        libs = ["-lpinocchio_default"] if spec["link_pinocchio"] else []
        cmd = [CXX, *flags, f"-I{p / 'include'}", f"-I{p / 'include' / 'eigen3'}", str(SRC),
               "-o", f"{exe}.tmp", f"-L{lib}", *libs, "-lboost_serialization", f"-Wl,-rpath,{lib.resolve()}"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"compiling {SRC.name} ({build}) failed:\n{proc.stderr[-3000:]}")
        os.replace(f"{exe}.tmp", exe)
    return exe


def write_inputs(robot, states: np.ndarray, stem: Path) -> tuple[Path, Path]:
    """stem.model.txt (the reference's Pinocchio model) and stem.states.txt."""
    from symgen.reference.pinocchio_model import build_pinocchio_model

    stem.parent.mkdir(parents=True, exist_ok=True)
    model_path, states_path = stem.with_suffix(".model.txt"), stem.with_suffix(".states.txt")
    build_pinocchio_model(robot)[0].saveToText(str(model_path))
    rows = [" ".join(repr(float(x)) for x in s) for s in states]
    states_path.write_text("\n".join([str(states.shape[0]), *rows]) + "\n")
    return model_path, states_path


def run(exe: Path, inputs: tuple[Path, Path], reps: int, batches: int) -> dict:
    """One run of the program: J_g at every state (K x 6 x n, both formulations) and the
    per-evaluation times (ns) of `batches` batches of reps x K evaluations each."""
    out = subprocess.run([str(exe), *map(str, inputs), str(reps), str(batches)], check=True,
                         capture_output=True, text=True)
    res = json.loads(out.stdout)
    n = res["n"]
    for key in ("jg", "jg_1pass"):
        res[key] = [np.asarray(v).reshape(6, n, order="F") for v in res[key]]
    return res


class InProcess:
    """The shared-library build of `build` loaded into this process (ctypes), on the states
    `states` (K rows quat, theta) of `robot`: timed beside the symgen C library, interleaved,
    in one process (bench/bench_compare.py)."""

    def __init__(self, build: str, robot, states: np.ndarray, stem: Path, copy: int = 0):
        model_path, _ = write_inputs(robot, states, stem)
        # copy > 0: a fresh copy of the library file, a placement of its own (common.fresh_copy)
        self.lib = lib = ctypes.CDLL(str(common.fresh_copy(binary(build, shared=True), copy)))
        vp, dp = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double)
        lib.pinb_open.restype, lib.pinb_open.argtypes = vp, [ctypes.c_char_p, dp, ctypes.c_int, ctypes.c_int]
        lib.pinb_jg.restype, lib.pinb_jg.argtypes = ctypes.c_int, [vp, ctypes.c_int, ctypes.c_int, dp]
        lib.pinb_time.restype, lib.pinb_time.argtypes = ctypes.c_double, [vp, ctypes.c_int, ctypes.c_int]
        lib.pinb_close.restype, lib.pinb_close.argtypes = None, [vp]
        self.states = np.ascontiguousarray(states, dtype=float)
        self.n, self.K = robot.n, self.states.shape[0]
        self.h = lib.pinb_open(str(model_path).encode(), self.states.ctypes.data_as(dp), self.K, self.n)
        if not self.h:
            raise RuntimeError(f"pinb_open failed on {model_path}")

    def jg(self, k: int, one_pass: bool = True) -> np.ndarray:
        out = np.zeros(6 * self.n)
        if self.lib.pinb_jg(self.h, int(one_pass), k, out.ctypes.data_as(ctypes.POINTER(ctypes.c_double))) != 0:
            raise RuntimeError("pinb_jg failed")
        return out.reshape(6, self.n, order="F")

    def time(self, reps: int, one_pass: bool = True) -> float:
        """ns per J_g over every state, reps times (loop in C++)."""
        return self.lib.pinb_time(self.h, int(one_pass), reps)

    def close(self):
        if self.h:
            self.lib.pinb_close(self.h)
            self.h = None
