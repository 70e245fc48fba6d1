"""Shared helpers of the benchmark scripts (bench/): paths, machine facts, compiling the
generated C and the Pinocchio C++ program, test states, timing statistics.

Build products go to bench/build/ (ignored by git). Nothing here reads /work/shared.
"""
from __future__ import annotations

import ctypes
import hashlib
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"
SRC = BENCH / "src"
BUILD = BENCH / "build"
RUNTIME = ROOT / "runtime_c"
RUNTIME_INC = RUNTIME / "include"
PY = sys.executable
CC = os.environ.get("CC", "cc")
CXX = os.environ.get("CXX", "c++")
CFLAGS = ["-O2", "-std=c99"]

if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


# ------------------------------------------------------------------ machine facts


def _first(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "?"


def machine_info() -> dict:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import casadi

    info = {
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "kernel": platform.release(),
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": np.__version__,
        "cc": _first([CC, "--version"]),
        "cxx": _first([CXX, "--version"]),
        "valgrind": _first(["valgrind", "--version"]) if shutil.which("valgrind") else "not installed",
        # numpy here runs tiny arrays (Python overhead dominates), so the BLAS kernel hardly
        # matters; recorded because these variables slow a current OpenBLAS when set
        "openblas_env": ", ".join(f"{k}={os.environ[k]}" for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
                                  if k in os.environ) or "OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE unset",
    }
    try:
        import pinocchio

        info["pinocchio"] = pinocchio.__version__
    except ImportError:
        info["pinocchio"] = "not installed"
    return info


# ------------------------------------------------------------------ statistics


def median(xs) -> float:
    return float(statistics.median(xs))


def spread(xs) -> tuple[float, float]:
    """(min, max) of the samples, for a quick look at the noise."""
    return float(min(xs)), float(max(xs))


def fmt_ns(x: float | None) -> str:
    if x is None:
        return "n/a"
    if x >= 1e6:
        return f"{x / 1e6:.2f} ms"
    if x >= 1e4:
        return f"{x / 1e3:.1f} us"
    return f"{x:.0f} ns"


# ------------------------------------------------------------------ states


def random_states(robot, K: int, seed: int = 7) -> np.ndarray:
    """K rows [quat w x y z (unit), theta (n)], joints uniform in [-1, 1] rad clipped to the
    robot's limits, for every engine alike."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(K, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    th = rng.uniform(-1.0, 1.0, size=(K, robot.n))
    th = np.clip(th, robot.lower_limits, robot.upper_limits)
    return np.ascontiguousarray(np.hstack([q, th]))


# ------------------------------------------------------------------ generation


def generate(robot_arg: str, out: Path, precision: str = "double") -> float:
    """`python -m symgen.cli generate ROBOT --out OUT`, as `make generate` runs it: wall time (s)
    including interpreter start-up and imports."""
    t0 = time.perf_counter()
    subprocess.run([PY, "-m", "symgen.cli", "generate", str(robot_arg), "--out", str(out),
                    "--precision", precision], check=True, cwd=ROOT, capture_output=True, text=True)
    return time.perf_counter() - t0


def manifest(gen_dir: Path) -> dict:
    return json.loads((Path(gen_dir) / "manifest.json").read_text())


# ------------------------------------------------------------------ compiling


def compile_objects(sources: list[Path], outdir: Path, flags: list[str], cc: str = CC,
                    include: list[Path] = ()) -> tuple[list[Path], dict[str, float]]:
    """Compile each source to an object (-fPIC) and time each compile (s)."""
    outdir.mkdir(parents=True, exist_ok=True)
    objs, times = [], {}
    for src in sources:
        obj = outdir / (Path(src).stem + ".o")
        cmd = [cc, *flags, "-fPIC", "-c", str(src), "-o", str(obj)] + [f"-I{p}" for p in include]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        times[Path(src).name] = time.perf_counter() - t0
        objs.append(obj)
    return objs, times


def link_shared(objs: list[Path], out: Path, libs: list[str] = ()) -> Path:
    subprocess.run([CC, "-shared", "-o", str(out), *map(str, objs), *libs, "-lm"], check=True,
                   capture_output=True, text=True)
    return out


def runtime_sources() -> list[Path]:
    """The runtime's C files as its Makefile fragment lists them (SYMGEN_RUNTIME_SRC)."""
    import re

    mk = RUNTIME / "symgen_runtime.mk"
    if mk.exists():
        names = re.findall(r"\$\(SYMGEN_RUNTIME_DIR\)/(src/[A-Za-z0-9_]+\.c)", mk.read_text())
        if names:
            return [RUNTIME / x for x in names]
    return sorted((RUNTIME / "src").glob("*.c"))


def planner_available() -> bool:
    """True once the C planner (runtime_c/include/symgen_planner.h and its source) exists."""
    return (RUNTIME_INC / "symgen_planner.h").exists() and (RUNTIME / "src" / "symgen_planner.c").exists()


class ModelLib:
    """The generated C of one robot plus bench/src/bench_model.c (and, once the planner has
    landed, the runtime and bench/src/bench_planner.c) as one shared library, loaded by ctypes."""

    def __init__(self, gen_dir: Path, prefix: str, tag: str, flags: list[str] | None = None,
                 with_planner: bool | None = None):
        flags = list(flags or CFLAGS)
        self.gen_dir, self.prefix = Path(gen_dir), prefix
        self.with_planner = planner_available() if with_planner is None else with_planner
        self.outdir = BUILD / tag
        gen_src = [self.gen_dir / f"{prefix}_expr.c", self.gen_dir / f"{prefix}_model.c"]
        inc = [self.gen_dir, RUNTIME_INC]
        objs, self.compile_times = compile_objects(gen_src, self.outdir, flags, include=inc)
        extra = [SRC / "bench_model.c"]
        if self.with_planner:
            extra += runtime_sources() + [SRC / "bench_planner.c", SRC / "lean_step.c"]
        bflags = flags + [f"-DBENCH_PREFIX={prefix}"]
        objs2, _ = compile_objects(extra, self.outdir, bflags, include=inc)
        self.objects = objs + objs2
        self.path = link_shared(self.objects, self.outdir / f"lib{prefix}_bench.so")
        self.lib = ctypes.CDLL(str(self.path))
        dp, ip = ctypes.POINTER(ctypes.c_double), ctypes.c_int
        for name in ("bench_time_jg", "bench_time_terms"):
            getattr(self.lib, name).restype = ctypes.c_double
            getattr(self.lib, name).argtypes = [dp, ip, ip]
        self.lib.bench_eval_jg.argtypes = [dp, dp, dp]
        self.lib.bench_eval_terms.argtypes = [dp, dp, dp]
        self.n = self.lib.bench_n()
        if self.with_planner:
            lp = ctypes.c_long
            self.lib.bench_planner_setup.argtypes = [dp, ip]
            self.lib.bench_time_step_run.restype = ctypes.c_double
            self.lib.bench_time_step_run.argtypes = [lp]
            self.lib.bench_run_steps.restype = lp
            self.lib.bench_run_steps.argtypes = [lp]
            self.lib.bench_restarts.restype = lp
            self.lib.bench_planner_state.argtypes = [dp, dp]
            self.lib.bench_lean_time.restype = ctypes.c_double
            self.lib.bench_lean_time.argtypes = [lp]
            self.lib.bench_lean_check.restype = ctypes.c_double

    def planner_setup(self, cfg: np.ndarray) -> None:
        c = np.ascontiguousarray(cfg, dtype=float)
        st = self.lib.bench_planner_setup(self._p(c), c.size)
        if st != 0:
            raise RuntimeError(f"symgen_planner_init failed: {st}")

    def time_steps(self, steps: int) -> float:
        """ns per planner step over `steps` consecutive steps along the configured path."""
        return self.lib.bench_time_step_run(steps)

    def planner_state(self) -> tuple[np.ndarray, np.ndarray, int]:
        th, q = np.zeros(self.n), np.zeros(4)
        k = self.lib.bench_planner_state(self._p(th), self._p(q))
        return th, q, k

    @staticmethod
    def _p(a: np.ndarray):
        return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def jg(self, quat, theta) -> np.ndarray:
        q = np.ascontiguousarray(quat, dtype=float)
        t = np.ascontiguousarray(theta, dtype=float)
        out = np.zeros(6 * self.n)
        if self.lib.bench_eval_jg(self._p(q), self._p(t), self._p(out)) != 0:
            raise RuntimeError("eval_Jg failed")
        return out.reshape(6, self.n, order="F")

    def time(self, what: str, states: np.ndarray, reps: int) -> float:
        """ns per evaluation of `what` (jg | terms), timing loop inside C."""
        s = np.ascontiguousarray(states, dtype=float)
        return getattr(self.lib, f"bench_time_{what}")(self._p(s), s.shape[0], reps)


# ------------------------------------------------------------------ Pinocchio C++


def cmeel_prefix() -> Path | None:
    for base in (sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]):
        p = Path(base) / "cmeel.prefix"
        if (p / "include" / "pinocchio").is_dir():
            return p
    return None


def pinocchio_missing() -> str | None:
    """Why the Pinocchio C++ benchmark cannot be built here, or None."""
    if os.environ.get("SYMGEN_BENCH_PINOCCHIO", "1") == "0":
        return "disabled by SYMGEN_BENCH_PINOCCHIO=0"
    p = cmeel_prefix()
    if p is None:
        return "the `pin` wheel (Pinocchio headers, libpinocchio_default.so) is not installed"
    if not (p / "include" / "eigen3" / "Eigen").is_dir():
        return "Eigen headers missing: `.venv/bin/pip install cmeel-eigen`"
    if not (p / "lib" / "libpinocchio_default.so").exists():
        return "libpinocchio_default.so not found in the pin wheel"
    if shutil.which(CXX) is None:
        return f"no C++ compiler ({CXX})"
    return None


# Pinocchio's CMake config (lib/cmake/pinocchio) puts these on every consumer.
PIN_DEFINES = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
               "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
               "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"]


def pinocchio_bench_binary() -> Path:
    """Compile bench/src/pinocchio_bench.cpp (about a minute; cached on the source hash)."""
    why = pinocchio_missing()
    if why:
        raise RuntimeError(why)
    p = cmeel_prefix()
    src = SRC / "pinocchio_bench.cpp"
    flags = ["-O2", "-DNDEBUG", "-std=c++17", *PIN_DEFINES]
    key = hashlib.sha256(src.read_bytes() + " ".join(flags + [str(p)]).encode()).hexdigest()[:12]
    exe = BUILD / f"pinocchio_bench-{key}"
    if not exe.exists():
        BUILD.mkdir(parents=True, exist_ok=True)
        lib = p / "lib"
        cmd = [CXX, *flags, f"-I{p / 'include'}", f"-I{p / 'include' / 'eigen3'}", str(src),
               "-o", str(exe) + ".tmp", f"-L{lib}", "-lpinocchio_default", f"-Wl,-rpath,{lib.resolve()}"]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        os.replace(str(exe) + ".tmp", exe)
    return exe


def write_pinocchio_input(robot, states: np.ndarray, path: Path) -> Path:
    """The model (built in code by the C++ program as build_pinocchio_model does) and states."""
    def row(m):
        return " ".join(repr(float(x)) for x in np.asarray(m, dtype=float).ravel())

    lines = [str(robot.n), f"{robot.base.mass!r} {row(robot.base.inertia)} {row(robot.b0)}"]
    for l in robot.links:
        t = 0 if l.joint == "revolute" else 1
        lines.append(f"{t} {row(l.axis)} {row(l.rotation)} {float(l.body.mass)!r} {row(l.a)} "
                     f"{row(l.body.inertia)} {row(l.b)}")
    lines.append(row(robot.ee_rotation))
    lines.append(str(states.shape[0]))
    lines += [row(s) for s in states]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def run_pinocchio(exe: Path, input_path: Path, reps: int, batches: int) -> dict:
    out = subprocess.run([str(exe), str(input_path), str(reps), str(batches)], check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout)


# ------------------------------------------------------------------ planner scenario


MODE_DAMPING = {"constant": 1, "adaptive": 2, "none": 3}
MODE_INTEGRATOR = {"euler": 1, "rk4": 2}


def scenario_config(robot, model, scenario: str | Path | dict = "paper-4.1") -> tuple[np.ndarray, dict]:
    """The flat configuration array of bench_planner.c for a scenario (shipped name, TOML path
    or the parsed dict), resolved here (targets against the model's own start pose) so the
    benchmark does not depend on the Python planner package."""
    import tomllib

    from symgen.rotations import euler_zyx_deg_to_quat, euler_zyx_to_matrix

    if isinstance(scenario, dict):
        d = scenario
    else:
        path = Path(scenario)
        if not path.exists():
            path = ROOT / "symgen" / "scenarios" / f"{scenario}.toml"
        d = tomllib.loads(path.read_text())
    ini, tgt, tim, sol = d["initial"], d.get("target", {}), d["timing"], d.get("solver", {})
    theta0 = np.radians(np.asarray(ini["theta_deg"], dtype=float))
    quat0 = euler_zyx_deg_to_quat(ini.get("base_euler_zyx_deg", [0.0, 0.0, 0.0]))
    fk = model.fk(quat0, theta0)
    names = [model.fk.name_out(i) for i in range(model.fk.n_out())]
    p_e0 = np.asarray(fk[names.index("p_e")]).ravel()
    R_e0 = np.asarray(fk[names.index("R_e")]).reshape(3, 3)
    if "position" in tgt:
        p_t = np.asarray(tgt["position"], dtype=float)
    else:
        p_t = p_e0 + np.asarray(tgt.get("position_displacement", [0.0, 0.0, 0.0]), dtype=float)
    if "orientation_euler_zyx_deg" in tgt:
        R_t = euler_zyx_to_matrix(np.radians(tgt["orientation_euler_zyx_deg"]))
    else:
        R_t = R_e0
    qb = euler_zyx_deg_to_quat(tgt["base_euler_zyx_deg"]) if "base_euler_zyx_deg" in tgt else quat0
    cfg = [d["mode"], MODE_DAMPING[sol.get("damping", "constant")],
           MODE_INTEGRATOR[sol.get("integrator", "euler")], tim["dt"], tim["t_f"], tim["t_s"],
           sol.get("lambda", 0.0), sol.get("epsilon", 1e-3), sol.get("lambda_max", 0.0),
           sol.get("feedback_gain", 0.0), *p_t, *np.asarray(R_t).ravel(order="F"), *qb,
           robot.n, *theta0, *quat0]
    meta = {"scenario": d.get("name", str(scenario)), "mode": d["mode"],
            "steps": int(round(tim["t_f"] / tim["dt"])), "damping": sol.get("damping", "constant"),
            "integrator": sol.get("integrator", "euler")}
    return np.array(cfg, dtype=float), meta


def write_config_text(cfg: np.ndarray, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(" ".join(repr(float(x)) for x in cfg) + "\n")
    return path
