"""Run a scenario with either planner: the numpy reference ("python",
symgen/reference/planner_numpy.py) or the C runtime ("c", the one implementation, through
the binding symgen.cbind). Both return the run log of docs/planner.md "Run log"."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..reference.planner_numpy import run as run_reference
from .scenario import Scenario

BACKENDS = ("python", "c")
REPO_ROOT = Path(__file__).resolve().parents[2]
RUN_LOG_KEYS = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot",
                "lam", "sigma", "singular", "p_d", "R_d")
_LIBS: dict = {}   # (generated dir, build dir) -> library built in this process


def c_config(sc: Scenario) -> dict:
    """The planner configuration the C runtime takes (symgen.cplanner.run)."""
    return {
        "mode": sc.mode,
        "damping": sc.damping,
        "integrator": sc.integrator,
        "dt": sc.dt,
        "t_f": sc.t_f,
        "t_s": sc.t_s,
        "lambda": sc.lam,
        "epsilon": sc.epsilon,
        "lambda_max": sc.lambda_max,
        "feedback_gain": sc.feedback_gain,
        "p_target": np.array(sc.p_target, dtype=float),
        "R_target": np.array(sc.R_target, dtype=float),
        "quat_base_target": np.array(sc.quat_target, dtype=float),
    }


def run_c(sc: Scenario, build_dir: str | Path | None = None,
          generated_dir: str | Path | None = None) -> dict:
    """Build (once per process and build_dir) the C planner with the robot's generated model and run.

    generated_dir defaults to generated/<robot> in the repository, build_dir to
    build/cplanner/<robot>."""
    from .. import cplanner  # the ctypes bridge; imported here so the Python backend needs no C

    name = sc.robot.name
    gen = Path(generated_dir) if generated_dir is not None else REPO_ROOT / "generated" / name
    if not gen.is_dir():
        raise FileNotFoundError(f"no generated model for robot {name!r} in {gen} (run `symgen generate` first)")
    manifest = gen / "manifest.json"
    if manifest.is_file():
        sha = json.loads(manifest.read_text()).get("robot_sha256")
        if sha and sc.robot.sha256 and sha != sc.robot.sha256:
            raise RuntimeError(f"{gen} was generated from another version of robot {name!r} "
                               f"({sc.robot.source}): regenerate it")
    out = Path(build_dir) if build_dir is not None else REPO_ROOT / "build" / "cplanner" / name
    out.mkdir(parents=True, exist_ok=True)
    key = (gen.resolve(), out.resolve())
    lib = _LIBS.get(key)
    if lib is None or not lib.is_file():
        lib = _LIBS[key] = cplanner.build_shared_library(gen, out, precision="double")
    log = dict(cplanner.run(lib, f"{name}_model", c_config(sc), np.array(sc.theta0, dtype=float),
                            np.array(sc.quat0, dtype=float)))
    missing = [k for k in RUN_LOG_KEYS if k not in log]
    if missing:
        raise RuntimeError(f"the C backend's run log lacks {', '.join(missing)}")
    log.setdefault("p_target", np.array(sc.p_target, dtype=float))
    log.setdefault("R_target", np.array(sc.R_target, dtype=float))
    log.setdefault("quat_target", np.array(sc.quat_target, dtype=float))
    return log


def run(sc: Scenario, backend: str = "python", build_dir: str | Path | None = None,
        generated_dir: str | Path | None = None) -> dict:
    if backend == "python":
        return run_reference(sc)
    if backend == "c":
        return run_c(sc, build_dir, generated_dir)
    raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
