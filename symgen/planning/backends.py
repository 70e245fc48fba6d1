"""Run a scenario with either planner: the numpy reference ("python",
symgen/reference/planner_numpy.py) or the C runtime ("c", the one implementation, through
the binding symgen.cbind). Both return the run log of docs/planner.md "Run log"."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from ..reference.planner_numpy import run as run_reference
from .modes import DESCRIBED_MODES
from .scenario import Scenario, ScenarioError

BACKENDS = ("python", "c")
REPO_ROOT = Path(__file__).resolve().parents[2]
RUN_LOG_KEYS = ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot",
                "lam", "sigma", "singular", "p_d", "R_d")


def c_config(sc: Scenario) -> dict:
    """The planner configuration the C runtime takes (symgen.cbind.planner.run); with k > 1
    end effectors p_target (k, 3) and R_target (k, 3, 3)."""
    p_t, R_t = sc.targets()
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
        "p_target": p_t if sc.k > 1 else np.array(sc.p_target, dtype=float),
        "R_target": R_t if sc.k > 1 else np.array(sc.R_target, dtype=float),
        "quat_base_target": np.array(sc.quat_target, dtype=float),
    }


# symgen_config_t fields (and init's other inputs) -> the scenario field they come from
SCENARIO_FIELDS = {
    "mode": "mode", "damping": "solver.damping", "integrator": "solver.integrator",
    "dt": "timing.dt", "t_f": "timing.t_f", "t_s": "timing.t_s", "lambda": "solver.lambda",
    "epsilon": "solver.epsilon", "lambda_max": "solver.lambda_max", "feedback_gain": "solver.feedback_gain",
    "p_target": "target.position", "R_target": "target.orientation_euler_zyx_deg",
    "quat_base_target": "target.base_euler_zyx_deg", "theta0": "initial.theta_deg",
    "quat0": "initial.base_euler_zyx_deg",
}


def scenario_field(c_field: str) -> str:
    """The scenario field a symgen_config_t field (e.g. "dt", "theta0[2]") comes from."""
    base, _, index = c_field.partition("[")
    return SCENARIO_FIELDS.get(base, "robot" if base == "n" else base) + (f"[{index}" if index else "")


def c_library(sc: Scenario, build_dir: str | Path | None = None,
              generated_dir: str | Path | None = None, defines=(), precision: str = "double") -> Path:
    """The C planner built (symgen.cbind.build: cached by content) with the robot's
    generated model in `precision`: generated_dir, or the folder symgen.planning.generated
    finds (its documented search order); the cache folder build_dir defaults to
    symgen.cbind.build.default_cache_dir(). GeneratedError for a missing, stale or
    wrong-precision folder."""
    from ..cbind.build import build_library
    from .generated import find_generated

    gen, _how = find_generated(sc, precision, generated_dir)
    return build_library(gen, precision=precision, cache_dir=build_dir, defines=defines)


def run_c(sc: Scenario, build_dir: str | Path | None = None,
          generated_dir: str | Path | None = None, defines=(), precision: str = "double") -> dict:
    """The scenario through the C planner (symgen.cbind.planner.run). A config the C
    planner's init would refuse raises ScenarioError naming the scenario field."""
    from ..cbind import planner as cplanner

    lib = c_library(sc, build_dir, generated_dir, defines, precision)
    try:
        log = cplanner.run(lib, f"{sc.robot.name}_model", c_config(sc), np.array(sc.theta0, dtype=float),
                           np.array(sc.quat0, dtype=float), limits=(sc.robot.lower_limits, sc.robot.upper_limits),
                           k=sc.k)
    except cplanner.ConfigError as e:
        raise ScenarioError(sc.source, [(scenario_field(e.field), f"the C planner ({lib.name}) refuses it: "
                                                                  f"{e.why} ({e.status_name})")]) from None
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
        generated_dir: str | Path | None = None, precision: str = "double") -> dict:
    """The run log of `sc` with `backend`; precision "float" only with the C backend."""
    if backend == "python":
        if precision != "double":
            raise ValueError("the python backend computes in double only; precision float needs backend 'c'")
        return run_reference(sc, reference_modes() if sc.modes is DESCRIBED_MODES else None)
    if backend == "c":
        return run_c(sc, build_dir, generated_dir, precision=precision)
    raise ValueError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
