"""The C playback (symgen_playback_*, symgen_joint_table_eval) through the binding.

    out = play(lib, "xu2008_model", t, theta, qdot, quat0, dt, "rk4")

The playback state is an opaque buffer of sizeof_playback bytes (symgen_build_info), read
through symgen_playback_get_state; the integrator value comes from C's names.

The joint-table descriptor symgen_joint_table_t is an opaque buffer too (sizeof_joint_table,
alignof_joint_table), filled through its field table (SYMGEN_STRUCT_JOINT_TABLE: n and
num_knots int32, t, theta and qdot the addresses of caller-owned symgen_real arrays), like
the planner's config: nothing here mirrors a C struct.
"""
from __future__ import annotations

import ctypes

import numpy as np

from .library import CError, Library, Struct, load

_P = ctypes.c_void_p


class PlaybackError(CError):
    """A playback call returned a non-OK status (`status`, the C integer)."""


def _library(lib) -> Library:
    lib = lib if isinstance(lib, Library) else load(lib)
    if not getattr(lib, "_playback_declared", False):
        d, preal = lib.dll, ctypes.POINTER(lib.real)
        for fn, args in (("symgen_playback_init", [_P, _P, _P, preal, lib.real, ctypes.c_int]),
                         ("symgen_playback_step", [_P]),
                         ("symgen_playback_get_state", [_P, preal, preal, preal, preal,
                                                        ctypes.POINTER(ctypes.c_int32)]),
                         ("symgen_joint_table_eval", [_P, lib.real, preal, preal])):
            getattr(d, fn).restype = ctypes.c_int
            getattr(d, fn).argtypes = args
        lib._playback_declared = True
    return lib


def _table(lib: Library, t, theta, qdot):
    """The descriptor (a Struct filled through the joint-table field table), its n, and the
    arrays it points into (keep all alive while C uses them)."""
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    K, n = theta.shape
    arrays = (lib.reals(t), lib.reals(theta), lib.reals(qdot))
    table = Struct(lib.info["sizeof_joint_table"], lib.info["alignof_joint_table"], lib.joint_table_fields)
    table["n"], table["num_knots"] = n, K
    for name, a in zip(("t", "theta", "qdot"), arrays):
        table[name].fill(a.ctypes.data)   # an address: stored as an integer, never through float
    return table, n, arrays


def _raise(lib: Library, what: str, st: int):
    raise PlaybackError(what, st, lib.status_name(st))


def play(lib, model_symbol: str, t, theta, qdot, quat0, dt: float, integrator: str = "rk4",
         max_steps: int | None = None) -> dict:
    """Initialise the C playback on the joint table (t: K knots, theta / qdot: K x n), step it
    to the end (or the first failing step) and return t (rows), theta, qdot, quat (one row
    per state, the start included), the number of steps, and the final status (0 when the
    table was played to its end). A failing init raises PlaybackError with the C status."""
    lib = _library(lib)
    if integrator not in lib.integrators:
        raise ValueError(f"integrator must be one of {', '.join(lib.integrators)}, got {integrator!r}")
    table, n, arrays = _table(lib, t, theta, qdot)
    quat = lib.reals(quat0)
    pb = lib.opaque("sizeof_playback")
    preal = ctypes.POINTER(lib.real)
    st = lib.dll.symgen_playback_init(pb.ptr, ctypes.c_void_p(lib.symbol(model_symbol)), table.ptr,
                                      quat.ctypes.data_as(preal), lib.real(dt), lib.integrators[integrator])
    if st != 0:
        _raise(lib, "symgen_playback_init failed", st)
    tt, th, qd, qq = lib.reals(count=1), lib.reals(count=n), lib.reals(count=n), lib.reals(count=4)
    k = ctypes.c_int32()
    rows: dict[str, list] = {"t": [], "theta": [], "qdot": [], "quat": []}

    def record():
        st_ = lib.dll.symgen_playback_get_state(pb.ptr, *(a.ctypes.data_as(preal) for a in (tt, th, qd, qq)),
                                                ctypes.byref(k))
        if st_ != 0:
            _raise(lib, "symgen_playback_get_state failed", st_)
        for key, a in (("t", tt), ("theta", th), ("qdot", qd), ("quat", qq)):
            rows[key].append(a.astype(float))

    record()
    done = lib.statuses["SYMGEN_ERR_DONE"]
    status, steps = 0, 0
    while max_steps is None or steps < max_steps:
        st = lib.dll.symgen_playback_step(pb.ptr)
        if st == done:
            break
        if st != 0:
            status = st
            break
        steps += 1
        record()
    del table, arrays   # (the C side pointed into them until here)
    return {"t": np.concatenate(rows["t"]), "theta": np.array(rows["theta"]), "qdot": np.array(rows["qdot"]),
            "quat": np.array(rows["quat"]), "steps": steps, "status": status}


def table_eval(lib, t_knots, theta, qdot, t: float):
    """(status, theta(t), qdot(t)) of the C Hermite interpolation of the joint table."""
    lib = _library(lib)
    table, n, arrays = _table(lib, t_knots, theta, qdot)
    out_th, out_qd = lib.reals(count=n), lib.reals(count=n)
    preal = ctypes.POINTER(lib.real)
    st = lib.dll.symgen_joint_table_eval(table.ptr, lib.real(t), out_th.ctypes.data_as(preal),
                                         out_qd.ctypes.data_as(preal))
    del table, arrays
    return int(st), out_th.astype(float), out_qd.astype(float)
