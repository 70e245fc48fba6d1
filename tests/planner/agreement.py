"""C vs the numpy reference over whole runs: the task matrix's conditioning at the logged
states and the per-quantity deviation in units of the tolerance (tests/planner)."""
from __future__ import annotations

import numpy as np

EPS = np.finfo(float).eps
# the logged quantities compared (status and singular are compared exactly, t and the
# resolved targets are inputs)
QUANTITIES = ("theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot", "lam", "sigma", "p_d", "R_d")
# with several end effectors, every end effector's poses too (when both logs have them)
EE_QUANTITIES = ("p_e_ee", "R_e_ee", "p_d_ee", "R_d_ee")


def task_matrices(sc, log, mode) -> np.ndarray:
    """A (K, m, n) at each logged state (quat, theta), the mode's rows in the table's order."""
    K, n = len(log["t"]), sc.robot.n
    out = sc.model.step.map(K)(np.asarray(log["quat"]).T, np.asarray(log["theta"]).T)
    val = {name: np.array(v) for name, v in zip(sc.model.step.name_out(), out)}
    H = val["H"].reshape(3, K, n).transpose(1, 0, 2)
    rows = val["Jg"].shape[0]                      # 6 k
    Jg = val["Jg"].reshape(rows, K, n).transpose(1, 0, 2)
    parts = {"base": lambda e: H, "position": lambda e: Jg[:, 6 * e:6 * e + 3],
             "orientation": lambda e: Jg[:, 6 * e + 3:6 * e + 6]}
    return np.concatenate([parts[b](e) for b, e in mode.blocks], axis=1)


def conditioning(sc, log, mode) -> np.ndarray:
    """cond(M_c) = (s_max^2 + lam^2) / (s_min^2 + lam^2) per logged row (M_c = A A^T + lam^2 I,
    the matrix the step factorises, lam the damping logged for the row), from the SVD of A
    (s_min = 0 when m > n)."""
    A = task_matrices(sc, log, mode)
    s = np.linalg.svd(A, compute_uv=False)
    m, n = A.shape[1:]
    smin = s[:, -1] if m <= n else np.zeros(len(s))
    lam2 = np.asarray(log["lam"], dtype=float) ** 2
    with np.errstate(divide="ignore"):
        return (s[:, 0] ** 2 + lam2) / (smin ** 2 + lam2)


def ratios(c_log, ref_log, cond) -> dict:
    """Per quantity q, max over rows k of |c_k - ref_k| / (EPS * C_k * scale_q), with
    C_k = max_{j <= k} cond_j (an error made at row j is carried by the state to the rows
    after it) and scale_q = max over the run of |c|."""
    C = np.maximum.accumulate(np.where(np.isfinite(cond), cond, np.inf))
    out = {}
    for key in QUANTITIES + tuple(k for k in EE_QUANTITIES if k in c_log and k in ref_log):
        c, r = np.asarray(c_log[key], dtype=float), np.asarray(ref_log[key], dtype=float)
        both_nan = np.isnan(c) & np.isnan(r)
        dev = np.where(both_nan, 0.0, np.abs(c - r)).reshape(len(c), -1).max(axis=1)
        scale = float(np.nanmax(np.abs(c))) if np.isfinite(c).any() else 0.0
        scale = scale if scale > 0 else 1.0
        out[key] = float(np.max(dev / (EPS * C * scale)))
    return out
