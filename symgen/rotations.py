"""Rotation helpers (numpy): elementary rotations, Z-Y-X Euler angles, quaternions.

Conventions used throughout symgen:
- A rotation matrix R maps body-frame coordinates to the parent (inertial) frame.
- Quaternions are unit, scalar first: q = [w, x, y, z], R(q) the active rotation.
- Z-Y-X Euler angles [alpha, beta, gamma]: R = Rz(alpha) Ry(beta) Rx(gamma).
"""
from __future__ import annotations

import math

import numpy as np


def rx(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def ry(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


ELEMENTARY = {"x": rx, "y": ry, "z": rz}


def skew(v) -> np.ndarray:
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def axis_angle_matrix(axis, angle: float) -> np.ndarray:
    """Rodrigues' formula for a unit axis."""
    k = skew(np.asarray(axis, dtype=float))
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def euler_zyx_to_matrix(euler) -> np.ndarray:
    a, b, g = euler
    return rz(a) @ ry(b) @ rx(g)


def matrix_to_euler_zyx(r: np.ndarray) -> np.ndarray:
    """Z-Y-X Euler angles [alpha, beta, gamma] of R = Rz(alpha) Ry(beta) Rx(gamma), in rad
    (r: one 3x3 matrix, or a stack (..., 3, 3): angles (..., 3))."""
    r = np.asarray(r, dtype=float)
    beta = np.arctan2(-r[..., 2, 0], np.hypot(r[..., 0, 0], r[..., 1, 0]))
    alpha = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    gamma = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    return np.stack([alpha, beta, gamma], axis=-1)


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix of a quaternion [w, x, y, z] (normalised first); q (..., 4) gives
    (..., 3, 3)."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q / np.sqrt(np.sum(q * q, axis=-1, keepdims=True)), -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)


def matrix_to_quat(r: np.ndarray) -> np.ndarray:
    """Unit quaternion [w, x, y, z] with w >= 0 of a rotation matrix (Shepperd's method)."""
    tr = np.trace(r)
    cand = np.array([tr, r[0, 0], r[1, 1], r[2, 2]])
    i = int(np.argmax(cand))
    if i == 0:
        s = 2.0 * np.sqrt(1.0 + tr)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif i == 1:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif i == 2:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def euler_zyx_deg_to_quat(euler_deg) -> np.ndarray:
    return matrix_to_quat(euler_zyx_to_matrix(np.radians(euler_deg)))


def quat_to_euler_zyx_deg(q) -> np.ndarray:
    return np.degrees(matrix_to_euler_zyx(quat_to_matrix(q)))


def orientation_error_eq11(r0: np.ndarray, rf: np.ndarray):
    """The paper's eqs. (11)-(12): e_o = 1/2 (n0 x nf + o0 x of + a0 x af), axis, angle.

    Valid for angles up to 90 deg (phi = arcsin |e_o|).
    """
    e = 0.5 * sum(np.cross(r0[:, j], rf[:, j]) for j in range(3))
    s = np.linalg.norm(e)
    return e / s, float(np.arcsin(min(s, 1.0)))


# within this of a half turn (sin of the angle) the axis takes a fixed sign, not e's
# (runtime_c/src/internal.h SYMGEN_HALF_TURN_EPS, the same value and why it is not round)
HALF_TURN_EPS = 4.5e-6


def rotation_axis_angle(r0: np.ndarray, rf: np.ndarray):
    """Exact axis-angle (inertial frame) of rf = Rot(axis, angle) r0, angle in
    [0, pi + HALF_TURN_EPS] (docs/planner.md "Path profile"). Up to 90 deg the axis is
    e / |e|, e = vee of the skew part of D = rf r0^T; beyond, where e / |e| loses the axis as sin(angle) -> 0, it is
    the symmetric part's column (D + D^T)/2 - c I = (1 - c) u u^T of the largest diagonal
    entry, with the sign of e (the short way), except within HALF_TURN_EPS of a half turn,
    where e's sign is rounding noise: there the sign that makes the first component above
    1/4 positive, and an angle in [pi - HALF_TURN_EPS, pi + HALF_TURN_EPS], as the C runtime
    in both precisions."""
    d = np.asarray(rf, dtype=float) @ np.asarray(r0, dtype=float).T
    e = 0.5 * np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]])
    c = 0.5 * (np.trace(d) - 1.0)
    ne = float(np.linalg.norm(e))
    if c >= 0.0:
        return (e / ne, math.atan2(ne, c)) if ne > 0.0 else (np.array([1.0, 0.0, 0.0]), 0.0)
    j = int(np.argmax(np.diag(d)))
    col = 0.5 * (d[:, j] + d[j, :])
    col[j] -= c
    if not col[j] > 0.0:
        raise ValueError("rotation_axis_angle: rf r0^T is not a rotation")
    u = col / np.linalg.norm(col)
    se = float(u @ e)
    if abs(se) > HALF_TURN_EPS:
        flip = se < 0.0
    else:   # a sign no rounding changes: the first component above 1/4 positive
        flip = u[next(k for k in range(3) if k == 2 or abs(u[k]) > 0.25)] < 0.0
    if flip:
        u, se = -u, -se
    return u, math.pi - math.atan2(se, -c)
