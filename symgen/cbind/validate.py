"""symgen_planner_init's checks, in Python, before C is called: the same rules in the same
order (symgen.h, symgen_planner_init), each failure named by its symgen_config_t field (or
theta0 / quat0 / n), so a refused config says which value and why instead of a bare
SYMGEN_ERR_RANGE. C still checks everything; this only names what C would refuse.

    problems = check_config(lib, cfg, theta0, quat0, lower, upper)   # [(field, status name, why)]
"""
from __future__ import annotations

import math

import numpy as np

MAX_STEPS = 2_000_000_000          # SYMGEN_MAX_STEPS (symgen.h)
RUN_MAX_STEPS = {8: MAX_STEPS, 4: 2 ** 22}   # SYMGEN_RUN_MAX_STEPS by sizeof(symgen_real): float
                                             # times t_k = k dt exact to 0.19 dt up to 2^22 steps
DT_MULTIPLE_RTOL = {8: 1e-9, 4: 1e-6}   # SYMGEN_DT_MULTIPLE_RTOL by sizeof(symgen_real)
UNIT_TOL = 1e-6                    # SYMGEN_UNIT_TOL: unit quaternions, rotation matrices


def _finite(v) -> bool:
    return bool(np.all(np.isfinite(np.asarray(v, dtype=float))))


FLT_MAX = float(np.finfo(np.float32).max)
FLT_MIN = float(np.finfo(np.float32).tiny)   # the smallest normal float
# the config's positive scalars: a value below FLT_MIN is 0 or a subnormal in a float build
POSITIVE = ("dt", "t_f", "t_s", "lambda", "epsilon", "lambda_max", "feedback_gain")


def float_problems(cfg: dict, theta0, quat0) -> list[tuple[str, str, str]]:
    """A float build's cast of the (finite double) config: values beyond FLT_MAX become inf
    (C: SYMGEN_ERR_NONFINITE), non-zero positive parameters below FLT_MIN become 0 or lose
    their precision (C would refuse some and silently change others, e.g. lambda = 1e-50
    planning with lambda = 0)."""
    out = []
    for key in ("dt", "t_f", "t_s", "lambda", "epsilon", "lambda_max", "feedback_gain", "p_target",
                "R_target", "quat_base_target"):
        v = np.abs(np.asarray(cfg[key], dtype=float))
        if np.any(v > FLT_MAX):
            out.append((key, "SYMGEN_ERR_NONFINITE", f"{np.max(v):g} is beyond the float build's range "
                                                     f"(FLT_MAX = {FLT_MAX:.4g}): it would be infinite"))
        elif key in POSITIVE and 0 < float(v) < FLT_MIN:
            out.append((key, "SYMGEN_ERR_RANGE", f"{float(v):g} is below the smallest normal float "
                                                 f"(FLT_MIN = {FLT_MIN:.4g}): a float build would plan with 0 "
                                                 "or a value without its precision"))
    for key, v in (("theta0", theta0), ("quat0", quat0)):
        if np.any(np.abs(v) > FLT_MAX):
            out.append((key, "SYMGEN_ERR_NONFINITE", f"beyond the float build's range (FLT_MAX = {FLT_MAX:.4g})"))
    return out


def check_config(lib, cfg: dict, theta0, quat0, lower=None, upper=None) -> list[tuple[str, str, str]]:
    """(field, the C status it would give, why) for every rule of symgen_planner_init the
    config breaks, in C's order; empty when C would accept it (up to its own model checks).
    cfg: the normalised config (symgen.cbind.planner._normalise: C integers for the options)."""
    out: list[tuple[str, str, str]] = []
    theta0, quat0 = np.asarray(theta0, dtype=float).ravel(), np.asarray(quat0, dtype=float).ravel()
    if not 1 <= theta0.size <= lib.max_n:
        out.append(("theta0", "SYMGEN_ERR_RANGE", f"{theta0.size} joints; this build takes 1..{lib.max_n} "
                                                  f"(SYMGEN_MAX_N = {lib.max_n}; rebuild with -DSYMGEN_MAX_N={theta0.size})"))
        return out
    modes = {m.id: m for m in lib.modes}
    if cfg["mode"] not in modes:
        out.append(("mode", "SYMGEN_ERR_MODE", f"{cfg['mode']!r} is not a mode of this build "
                                               f"({', '.join(f'{m.id} {m.name}' for m in lib.modes)})"))
    elif modes[cfg["mode"]].m > lib.max_m:
        out.append(("mode", "SYMGEN_ERR_MODE", f"mode {cfg['mode']} has {modes[cfg['mode']].m} task rows; "
                                               f"this build takes {lib.max_m} (SYMGEN_MAX_M)"))
    for key, names in (("damping", lib.dampings), ("integrator", lib.integrators)):
        if cfg[key] not in names.values():
            out.append((key, "SYMGEN_ERR_MODE", f"{cfg[key]!r} is not one of {', '.join(f'{v} {k}' for k, v in names.items())}"))
    if out:
        return out
    for key in ("dt", "t_f", "t_s", "lambda", "epsilon", "lambda_max", "feedback_gain", "p_target",
                "R_target", "quat_base_target"):
        if not _finite(cfg[key]):
            out.append((key, "SYMGEN_ERR_NONFINITE", f"not finite: {cfg[key]!r}"))
    for key, v in (("theta0", theta0), ("quat0", quat0)):
        if not _finite(v):
            out.append((key, "SYMGEN_ERR_NONFINITE", f"not finite: {v.tolist()}"))
    if out:
        return out
    if lib.info["sizeof_real"] == 4:   # the values C gets are these cast to float
        out += float_problems(cfg, theta0, quat0)
        if out:
            return out
    dt, t_f, t_s = float(cfg["dt"]), float(cfg["t_f"]), float(cfg["t_s"])
    rng = "SYMGEN_ERR_RANGE"
    if not dt > 0:
        out.append(("dt", rng, f"must be > 0, got {dt:g}"))
    if not t_f > 0:
        out.append(("t_f", rng, f"must be > 0, got {t_f:g}"))
    elif not 0 < t_s <= t_f / 2:
        out.append(("t_s", rng, f"must satisfy 0 < t_s <= t_f / 2 = {t_f / 2:g}, got {t_s:g}"))
    if dt > 0 and t_f > 0:
        ratio = t_f / dt
        rtol = DT_MULTIPLE_RTOL[lib.info["sizeof_real"]]
        if not ratio < MAX_STEPS + 0.5:
            out.append(("dt", rng, f"t_f / dt = {ratio:.4g} steps, more than SYMGEN_MAX_STEPS = {MAX_STEPS}"))
        elif math.floor(ratio + 0.5) < 1:
            out.append(("dt", rng, f"must not exceed t_f = {t_f:g}, got {dt:g}"))
        elif math.floor(ratio + 0.5) > RUN_MAX_STEPS[lib.info["sizeof_real"]]:
            limit = RUN_MAX_STEPS[lib.info["sizeof_real"]]
            out.append(("dt", rng, f"t_f / dt = {math.floor(ratio + 0.5)} steps, more than this precision's "
                                   f"SYMGEN_RUN_MAX_STEPS = {limit} (symgen.h: the longest run a float build times exactly)"))
        elif abs(math.floor(ratio + 0.5) * dt - t_f) > rtol * t_f:
            out.append(("dt", rng, f"t_f = {t_f:g} is not a whole multiple of dt = {dt:g} (relative tolerance {rtol:g})"))
    lam, lam_max, eps = float(cfg["lambda"]), float(cfg["lambda_max"]), float(cfg["epsilon"])
    if not 0 <= lam < 1:
        out.append(("lambda", rng, f"must satisfy 0 <= lambda < 1, got {lam:g}"))
    if not 0 <= lam_max < 1:
        out.append(("lambda_max", rng, f"must satisfy 0 <= lambda_max < 1, got {lam_max:g}"))
    elif cfg["damping"] == lib.dampings.get("adaptive") and not lam_max > 0:
        out.append(("lambda_max", rng, "adaptive damping needs lambda_max > 0"))
    if not eps > 0:
        out.append(("epsilon", rng, f"must be > 0, got {eps:g}"))
    if not float(cfg["feedback_gain"]) >= 0:
        out.append(("feedback_gain", rng, f"must be >= 0, got {float(cfg['feedback_gain']):g}"))
    for key, q in (("quat0", quat0), ("quat_base_target", np.asarray(cfg["quat_base_target"], dtype=float))):
        if q.size != 4 or abs(np.linalg.norm(q) - 1.0) > UNIT_TOL:
            out.append((key, rng, f"must be a unit quaternion [w x y z] (| |q| - 1 | <= {UNIT_TOL:g}), got {q.tolist()}"))
    for e, R in enumerate(np.asarray(cfg["R_target"], dtype=float).reshape(-1, 3, 3)):
        if np.abs(R.T @ R - np.eye(3)).max() > UNIT_TOL or not np.linalg.det(R) > 0:
            where = "R_target" if np.size(cfg["R_target"]) == 9 else f"R_target[{e}]"
            out.append((where, rng, f"must be a rotation matrix (orthonormal within {UNIT_TOL:g}, det > 0)"))
    if lower is not None and upper is not None:
        lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        for i in np.flatnonzero((theta0 < lo) | (theta0 > hi)):
            out.append((f"theta0[{i}]", rng, f"{theta0[i]:.6g} is outside the joint range [{lo[i]:.6g}, {hi[i]:.6g}]"))
    return out
