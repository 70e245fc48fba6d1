"""Shared helpers of the benchmark scripts (bench/): paths, machine facts, timing statistics,
test states, generating a model (the package's CLI).

"""
from __future__ import annotations

import contextlib
import functools
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"
SRC = BENCH / "src"
BUILD = BENCH / "build"
PY = sys.executable
CC = os.environ.get("CC", "cc")
CFLAGS = ["-O2", "-std=c99"]

if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


# ------------------------------------------------------------------ machine facts


def _first(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "?"


def load_average() -> str:
    """The 1, 5 and 15 minute load averages: how busy the (shared) machine was."""
    return " / ".join(f"{x:.1f}" for x in os.getloadavg())


def machine_cpu() -> str:
    """The CPU model name (/proc/cpuinfo), or "?"."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "?"


def machine_info() -> dict:
    cpu = machine_cpu()
    import casadi

    info = {
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "kernel": platform.release(),
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": np.__version__,
        "cc": _first([CC, "--version"]),
        "cxx": _first([os.environ.get("CXX", "c++"), "--version"]),
        "valgrind": _first(["valgrind", "--version"]) if shutil.which("valgrind") else "not installed",
        "loadavg_start": load_average(),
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


# ------------------------------------------------------------------ placement

# Copies of each timed shared library (fresh_copy): on the bench machine (a 2-vCPU VM) two
# byte-identical library files, loaded side by side and timed interleaved, differ in step time
# by up to 25%, by where their pages land; and one vCPU can run ~15% slower than the other
# for minutes. A comparison of two builds is therefore one over several copies of each, on one
# pinned CPU, and reports the median over copies (bench/runtime_ab.py, bench/bench_compare.py).
COPIES = 4


@contextlib.contextmanager
def pinned_cpu():
    """Within the block, this process runs on one CPU it may run on (the highest-numbered), so
    that every engine timed in the block shares the CPU; yields the CPU, or None where
    affinity is not available. The affinity is restored afterwards."""
    if not hasattr(os, "sched_setaffinity"):
        yield None
        return
    before = os.sched_getaffinity(0)
    cpu = max(before)
    os.sched_setaffinity(0, {cpu})
    try:
        yield cpu
    finally:
        os.sched_setaffinity(0, before)


def fresh_copy(path: Path, i: int) -> Path:
    """Copy number i of the shared library `path` (i = 0: `path` itself), written as a new file
    beside it so that the copy's pages are new page-cache pages (a placement of its own)."""
    path = Path(path)
    if i == 0:
        return path
    dst = path.parent / "copies" / f"{path.stem}.{i}{path.suffix}"
    dst.parent.mkdir(parents=True, exist_ok=True)
    # a temporary of its own (another bench process may be copying the same library), moved
    # into place atomically: a library mapped by another process keeps its old file
    fd, tmp = tempfile.mkstemp(prefix=f".{dst.name}-", suffix=".tmp", dir=dst.parent)
    os.close(fd)
    try:
        shutil.copyfile(path, tmp)
        os.replace(tmp, dst)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return dst


def median_over_copies(per_copy: list[list[float]]) -> float:
    """The median over copies of each copy's median sample."""
    return median([median(xs) for xs in per_copy if xs])


def over_copies(per_copy: list[list[float]]) -> tuple[float, float]:
    """(median over copies of each copy's median, smallest sample of any copy)."""
    return median_over_copies(per_copy), min(min(xs) for xs in per_copy if xs)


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


def generate(robot_arg: str | Path, out: Path, precision: str = "double", functions: str | None = None,
             root: Path = ROOT) -> float:
    """`python -m symgen.cli generate ROBOT --out OUT [--functions F]`, as `make generate`
    runs it, with the symgen package of `root` (default this checkout; bench/runtime_ab.py:
    an earlier commit's): wall time (s) including interpreter start-up and imports."""
    cmd = [PY, "-m", "symgen.cli", "generate", str(robot_arg), "--out", str(out), "--precision", precision]
    if functions:
        cmd += ["--functions", functions]
    env = dict(os.environ, PYTHONPATH=str(root))
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=root, capture_output=True, text=True, env=env)
    return time.perf_counter() - t0


def manifest(gen_dir: Path) -> dict:
    return json.loads((Path(gen_dir) / "manifest.json").read_text())


# ------------------------------------------------------------------ compiling


def compile_seconds(src: Path, include: list[Path] = (), flags: list[str] | None = None) -> float:
    """Wall time (s) of `cc -O2 -std=c99 -c src` (or `flags` instead of -O2 -std=c99) alone (a
    measurement; libraries are built by clib.build with the package's builder)."""
    out = BUILD / "compile-timing" / (Path(src).stem + ".o")
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [CC, *(flags or CFLAGS), "-c", str(src), "-o", str(out)] + [f"-I{p}" for p in include]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return time.perf_counter() - t0


@functools.lru_cache(maxsize=None)
def model_dir(robot_name: str) -> Path:
    """A generated folder of `robot_name` that exports J_g (the bench times it alone): the
    committed generated/<robot> when its manifest lists Jg, else one generated into
    bench/build/ with `--functions Jg`, once per process (so never a stale model from an
    earlier run of other code)."""
    gen = ROOT / "generated" / robot_name
    if (gen / "manifest.json").exists() and "Jg" in manifest(gen)["functions"]:
        return gen
    gen = BUILD / f"gen-{robot_name}"
    generate(robot_name, gen, functions="Jg")
    return gen
