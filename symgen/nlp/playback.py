"""ctypes bridge to the C playback (runtime_c/src/symgen_playback.c): play an optimized
joint table in C and get the base attitude back, to compare with the Python reference
(symgen.nlp.verify.integrate, the same algorithm).

    lib = build_library("generated/xu2008", "build/playback")     # runtime + model + playback
    out = play(lib, "xu2008_model", t, theta, qdot, quat0, dt, "rk4")

The library is the runtime's (symgen.cplanner.build_shared_library compiles every
runtime_c/src/*.c, so it contains the playback). The playback state is opaque here: a
buffer of symgen_sizeof_playback() bytes, read through symgen_playback_get_state.
"""
from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from ..cplanner import STATUS_NAMES, build_shared_library

INTEGRATORS = {"euler": 1, "rk4": 2}
SYMGEN_OK, SYMGEN_ERR_DONE = 0, -10


class PlaybackError(RuntimeError):
    def __init__(self, message: str, status: int | None = None):
        self.status = status
        if status is not None:
            message = f"{message}: {STATUS_NAMES.get(status, status)} ({status})"
        super().__init__(message)


def build_library(generated_dir, out_dir, precision: str = "double") -> Path:
    """Compile the runtime (with the playback) and a generated robot model into one shared
    library (see symgen.cplanner.build_shared_library)."""
    return build_shared_library(generated_dir, out_dir, precision=precision)


_LIBS: dict[str, ctypes.CDLL] = {}


def _load(lib_path):
    key = str(Path(lib_path).resolve())
    if key not in _LIBS:
        lib = ctypes.CDLL(key)
        for fn in ("symgen_sizeof_playback", "symgen_sizeof_joint_table", "symgen_sizeof_real", "symgen_max_n"):
            getattr(lib, fn).restype = ctypes.c_size_t
            getattr(lib, fn).argtypes = []
        _LIBS[key] = lib
    return _LIBS[key]


def _types(lib):
    real = ctypes.c_float if lib.symgen_sizeof_real() == 4 else ctypes.c_double
    preal = ctypes.POINTER(real)

    class Table(ctypes.Structure):
        _fields_ = [("n", ctypes.c_int32), ("num_knots", ctypes.c_int32),
                    ("t", preal), ("theta", preal), ("qdot", preal)]

    if ctypes.sizeof(Table) != lib.symgen_sizeof_joint_table():
        raise PlaybackError(f"symgen_joint_table_t mirror has {ctypes.sizeof(Table)} bytes, "
                            f"the library {lib.symgen_sizeof_joint_table()}")
    lib.symgen_playback_init.restype = ctypes.c_int
    lib.symgen_playback_init.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(Table), preal, real,
                                         ctypes.c_int]
    lib.symgen_playback_step.restype = ctypes.c_int
    lib.symgen_playback_step.argtypes = [ctypes.c_void_p]
    lib.symgen_playback_get_state.restype = ctypes.c_int
    lib.symgen_playback_get_state.argtypes = [ctypes.c_void_p, preal, preal, preal, preal,
                                              ctypes.POINTER(ctypes.c_int32)]
    lib.symgen_joint_table_eval.restype = ctypes.c_int
    lib.symgen_joint_table_eval.argtypes = [ctypes.POINTER(Table), real, preal, preal]
    return real, preal, Table


def _array(real, values):
    a = np.ascontiguousarray(values, dtype=np.float32 if real is ctypes.c_float else np.float64)
    return a, a.ctypes.data_as(ctypes.POINTER(real))


def play(lib_path, model_symbol: str, t, theta, qdot, quat0, dt: float, integrator: str = "rk4",
         max_steps: int | None = None) -> dict:
    """Initialise the C playback on the joint table (t: K knots, theta/qdot: K x n), step it
    to the end (or the first failing step) and return t (rows), theta, qdot, quat (one row
    per state, the start included), the number of steps, and the final status (0 when the
    table was played to its end). A failing init raises PlaybackError with the C status."""
    lib = _load(lib_path)
    real, preal, Table = _types(lib)
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {integrator!r}")
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    K, n = theta.shape
    t_a, t_p = _array(real, t)
    th_a, th_p = _array(real, theta.ravel())
    qd_a, qd_p = _array(real, np.asarray(qdot, dtype=float).ravel())
    q_a, q_p = _array(real, quat0)
    table = Table(n, K, t_p, th_p, qd_p)
    model = ctypes.c_char.in_dll(lib, model_symbol)
    state = ctypes.create_string_buffer(lib.symgen_sizeof_playback())
    st = lib.symgen_playback_init(state, ctypes.addressof(model), ctypes.byref(table), q_p, real(dt),
                                  INTEGRATORS[integrator])
    if st != SYMGEN_OK:
        raise PlaybackError("symgen_playback_init failed", st)
    keep = (t_a, th_a, qd_a, q_a, table)        # the C side points into these  # noqa: F841
    rows_t, rows_th, rows_qd, rows_q = [], [], [], []
    tt, _ = _array(real, np.zeros(1))
    th, _ = _array(real, np.zeros(n))
    qd, _ = _array(real, np.zeros(n))
    qq, _ = _array(real, np.zeros(4))
    k = ctypes.c_int32(0)

    def record():
        st_ = lib.symgen_playback_get_state(state, tt.ctypes.data_as(preal), th.ctypes.data_as(preal),
                                            qd.ctypes.data_as(preal), qq.ctypes.data_as(preal), ctypes.byref(k))
        if st_ != SYMGEN_OK:
            raise PlaybackError("symgen_playback_get_state failed", st_)
        rows_t.append(float(tt[0]))
        rows_th.append(th.astype(float))
        rows_qd.append(qd.astype(float))
        rows_q.append(qq.astype(float))

    record()
    status = SYMGEN_OK
    steps = 0
    while max_steps is None or steps < max_steps:
        st = lib.symgen_playback_step(state)
        if st == SYMGEN_ERR_DONE:
            break
        if st != SYMGEN_OK:
            status = st
            break
        steps += 1
        record()
    return {"t": np.array(rows_t), "theta": np.array(rows_th), "qdot": np.array(rows_qd),
            "quat": np.array(rows_q), "steps": steps, "status": status}


def table_eval(lib_path, t_knots, theta, qdot, t: float):
    """(status, theta(t), qdot(t)) of the C Hermite interpolation (for tests)."""
    lib = _load(lib_path)
    real, preal, Table = _types(lib)
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    K, n = theta.shape
    t_a, t_p = _array(real, t_knots)
    th_a, th_p = _array(real, theta.ravel())
    qd_a, qd_p = _array(real, np.asarray(qdot, dtype=float).ravel())
    table = Table(n, K, t_p, th_p, qd_p)
    out_th, p_th = _array(real, np.zeros(n))
    out_qd, p_qd = _array(real, np.zeros(n))
    st = lib.symgen_joint_table_eval(ctypes.byref(table), real(t), p_th, p_qd)
    return st, out_th.astype(float), out_qd.astype(float)
