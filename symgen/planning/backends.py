"""Run a scenario with either planner: the numpy reference ("python",
symgen/reference/planner_numpy.py) or the C runtime ("c", the one implementation, through
the binding symgen.cbind). Both return the run log of docs/planner.md "Run log"."""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..reference.planner_numpy import run as run_reference
from .modes import DESCRIBED_MODES
from .scenario import Scenario

BACKENDS = ("python", "c")
REPO_ROOT = Path(__file__).resolve().parents[2]
RUN_LOG_KEYS = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot",
                "lam", "sigma", "singular", "p_d", "R_d")


def c_config(sc: Scenario) -> dict:
    """The planner configuration the C runtime takes (symgen.cbind.planner.run)."""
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


def c_library(sc: Scenario, build_dir: str | Path | None = None,
              generated_dir: str | Path | None = None, defines=()) -> Path:
    """The C planner built (symgen.cbind.build: cached by content) with the robot's
    generated model: generated_dir defaults to generated/<robot> in the repository, the
    cache folder build_dir to symgen.cbind.build.default_cache_dir()."""
    from ..cbind.build import build_library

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
    return build_library(gen, cache_dir=build_dir, defines=defines)


def run_c(sc: Scenario, build_dir: str | Path | None = None,
          generated_dir: str | Path | None = None, defines=()) -> dict:
    """The scenario through the C planner (symgen.cbind.planner.run)."""
    from ..cbind import planner as cplanner

    lib = c_library(sc, build_dir, generated_dir, defines)
    log = cplanner.run(lib, f"{sc.robot.name}_model", c_config(sc), np.array(sc.theta0, dtype=float),
                       np.array(sc.quat0, dtype=float))
    missing = [k for k in RUN_LOG_KEYS if k not in log]
    if missing:
        raise RuntimeError(f"the C backend's run log lacks {', '.join(missing)}")
    return log


@lru_cache(maxsize=None)
def reference_modes() -> tuple:
    """The mode table the reference planner reads: the C runtime's (a runtime-only build,
    cached), or the same table written out (symgen.planning.modes) when no C compiler works."""
    from ..cbind.build import BuildError, build_library
    from ..cbind.planner import mode_table

    try:
        return mode_table(build_library(None))
    except (BuildError, OSError):
        return DESCRIBED_MODES


def run(sc: Scenario, backend: str = "python", build_dir: str | Path | None = None,
        generated_dir: str | Path | None = None) -> dict:
    if backend == "python":
        return run_reference(sc, reference_modes() if sc.modes is DESCRIBED_MODES else None)
    if backend == "c":
        return run_c(sc, build_dir, generated_dir)
    raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
