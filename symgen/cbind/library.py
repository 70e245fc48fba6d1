"""A loaded runtime library and what it says about itself (symgen.h "introspection").

Everything a binding needs to know about the build is read from C: sizes and alignment
(symgen_build_info), the field tables of symgen_config_t, symgen_step_info_t and
symgen_joint_table_t (symgen_struct_fields), the mode table (symgen_mode_count / symgen_mode_info), and the
names of the statuses, damping options and integrators. Structs are opaque byte buffers
read and written through the field tables; nothing here mirrors a C struct.
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..errors import PicklableError
from ..planning.modes import Mode

SYMGEN_OK = 0
STRUCT_CONFIG, STRUCT_STEP_INFO, STRUCT_JOINT_TABLE = 1, 2, 3   # SYMGEN_STRUCT_*
FIELD_REAL, FIELD_INT32, FIELD_INT, FIELD_PTR_REAL = 1, 2, 3, 4  # SYMGEN_FIELD_*
MAX_ENUM = 64                                    # option values probed for a name: 0..MAX_ENUM


class CError(PicklableError, RuntimeError):
    """A C call returned a non-OK status (`status`: the C integer, `status_name` its name),
    or the library is unusable."""

    def __init__(self, message: str, status: int | None = None, status_name: str | None = None):
        self.status, self.status_name = status, status_name
        if status is not None:
            message = f"{message}: {status_name or 'status'} ({status})"
        super().__init__(message)


# The two introspection row types are the bootstrap of the binding: the SPEC fixes them
# (symgen_field_t: const char *name, int32 offset, type, count; symgen_mode_info_t: int32 id,
# const char *name, int32 ee_tasks, base, m), and everything else is read through them.
class _c_field(ctypes.Structure):
    _fields_ = [("name", ctypes.c_char_p), ("offset", ctypes.c_int32), ("type", ctypes.c_int32),
                ("count", ctypes.c_int32)]


@dataclass(frozen=True)
class Field:
    name: str
    offset: int
    dtype: np.dtype
    count: int


class Struct:
    """An opaque, zeroed, aligned buffer of one C struct with numpy views of its fields."""

    def __init__(self, size: int, align: int, fields: dict[str, Field]):
        self._raw = ctypes.create_string_buffer(size + align)
        base = ctypes.addressof(self._raw)
        self.address = base + (-base) % align
        self.fields = fields
        self._mem = (ctypes.c_char * size).from_address(self.address)
        self.views = {f.name: np.frombuffer(self._mem, dtype=f.dtype, count=f.count, offset=f.offset)
                      for f in fields.values()}

    @property
    def ptr(self) -> ctypes.c_void_p:
        return ctypes.c_void_p(self.address)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.views[name]

    def __setitem__(self, name: str, value) -> None:
        v = self.views[name]
        a = np.asarray(value, dtype=float).ravel()
        if a.size != v.size:
            raise ValueError(f"field {name} takes {v.size} values, got {a.size}")
        v[:] = a


class Library:
    """One loaded runtime library (loads of the same path share the handle)."""

    def __init__(self, path: str | Path):
        self.path = Path(path).resolve()
        try:
            self.dll = ctypes.CDLL(str(self.path))
        except OSError as e:   # e.g. another user's unreadable library in a shared cache
            from .build import BuildError

            raise BuildError(f"{self.path}: cannot load the runtime library ({e})") from None
        d = self.dll
        d.symgen_status_name.restype = ctypes.c_char_p
        d.symgen_status_name.argtypes = [ctypes.c_int]
        for fn, args in (("symgen_build_info", [ctypes.c_void_p]),
                         ("symgen_mode_count", [ctypes.POINTER(ctypes.c_int32)]),
                         ("symgen_mode_info", [ctypes.c_int32, ctypes.c_void_p]),
                         ("symgen_damping_name", [ctypes.c_int32, ctypes.POINTER(ctypes.c_char_p)]),
                         ("symgen_integrator_name", [ctypes.c_int32, ctypes.POINTER(ctypes.c_char_p)]),
                         ("symgen_struct_fields", [ctypes.c_int32, ctypes.POINTER(ctypes.POINTER(_c_field)),
                                                   ctypes.POINTER(ctypes.c_int32)])):
            getattr(d, fn).restype = ctypes.c_int
            getattr(d, fn).argtypes = args
        self.info = self._build_info()
        if self.info["sizeof_real"] not in (4, 8):
            raise CError(f"{self.path}: sizeof(symgen_real) = {self.info['sizeof_real']}")
        self.real = ctypes.c_float if self.info["sizeof_real"] == 4 else ctypes.c_double
        self.np_real = np.dtype(np.float32 if self.info["sizeof_real"] == 4 else np.float64)
        self.max_n, self.max_m, self.max_ee = self.info["max_n"], self.info["max_m"], self.info["max_ee"]
        self.config_fields = self._fields(STRUCT_CONFIG)
        self.step_info_fields = self._fields(STRUCT_STEP_INFO)
        self.joint_table_fields = self._fields(STRUCT_JOINT_TABLE)
        self.modes = self._modes()
        self.dampings = self._names(d.symgen_damping_name)
        self.integrators = self._names(d.symgen_integrator_name)
        # {name: code} of every status C names (codes probed in -MAX_ENUM..MAX_ENUM)
        self.statuses = {n: c for c in range(-MAX_ENUM, MAX_ENUM + 1)
                         if (n := self.status_name(c)) != "SYMGEN_STATUS_UNKNOWN"}

    # ---------------------------------------------------------------- introspection

    def check(self, status: int, what: str) -> None:
        if status != SYMGEN_OK:
            raise CError(what, status, self.status_name(status))

    def status_name(self, status: int) -> str:
        return self.dll.symgen_status_name(int(status)).decode()

    def _build_info(self) -> dict[str, int]:
        names = ("sizeof_real", "max_n", "max_m", "sizeof_planner", "alignof_planner", "sizeof_config",
                 "sizeof_step_info", "sizeof_playback", "sizeof_terms", "sizeof_model",
                 "sizeof_joint_table", "alignof_joint_table", "max_ee")
        buf = (ctypes.c_int32 * len(names))()
        self.check(self.dll.symgen_build_info(ctypes.cast(buf, ctypes.c_void_p)), "symgen_build_info")
        return dict(zip(names, (int(x) for x in buf)))

    def _fields(self, which: int) -> dict[str, Field]:
        table, count = ctypes.POINTER(_c_field)(), ctypes.c_int32()
        self.check(self.dll.symgen_struct_fields(which, ctypes.byref(table), ctypes.byref(count)),
                   f"symgen_struct_fields({which})")
        dtypes = {FIELD_REAL: self.np_real, FIELD_INT32: np.dtype(np.int32),
                  FIELD_INT: np.dtype(f"i{ctypes.sizeof(ctypes.c_int)}"),
                  FIELD_PTR_REAL: np.dtype(np.uintp)}   # an address (const symgen_real *)
        out = {}
        for i in range(count.value):
            f = table[i]
            if f.type not in dtypes:
                raise CError(f"{self.path}: field {f.name.decode()} has unknown type {f.type}")
            out[f.name.decode()] = Field(f.name.decode(), int(f.offset), dtypes[f.type], int(f.count))
        return out

    def _modes(self) -> tuple[Mode, ...]:
        count = ctypes.c_int32()
        self.check(self.dll.symgen_mode_count(ctypes.byref(count)), "symgen_mode_count")
        rows = []
        for i in range(count.value):
            row = _ModeRow()
            self.check(self.dll.symgen_mode_info(i, ctypes.byref(row)), f"symgen_mode_info({i})")
            rows.append(Mode(int(row.id), row.name.decode(), int(row.ee_tasks), int(row.base), int(row.m)))
        return tuple(rows)

    def _names(self, fn) -> dict[str, int]:
        """{name: value} of an option enumeration: every value 0..MAX_ENUM C names."""
        out, name = {}, ctypes.c_char_p()
        for value in range(MAX_ENUM + 1):
            if fn(value, ctypes.byref(name)) == SYMGEN_OK:
                out[name.value.decode()] = value
        return out

    # ---------------------------------------------------------------- memory

    def config(self) -> Struct:
        return Struct(self.info["sizeof_config"], self.info["alignof_planner"], self.config_fields)

    def step_info(self) -> Struct:
        return Struct(self.info["sizeof_step_info"], self.info["alignof_planner"], self.step_info_fields)

    def opaque(self, size_key: str) -> Struct:
        """A zeroed buffer of sizeof_<what> bytes, aligned as a planner (no fields)."""
        return Struct(self.info[size_key], self.info["alignof_planner"], {})

    def reals(self, values=None, count: int | None = None) -> np.ndarray:
        """A contiguous array of symgen_real (to pass with .ctypes.data)."""
        if values is None:
            return np.zeros(count, dtype=self.np_real)
        return np.ascontiguousarray(np.asarray(values, dtype=float).ravel(), dtype=self.np_real)

    def symbol(self, name: str) -> int:
        """Address of a global the library defines (e.g. the const symgen_model_t of a robot)."""
        try:
            return ctypes.addressof(ctypes.c_char.in_dll(self.dll, name))
        except ValueError:
            raise CError(f"{self.path} defines no symbol {name!r}") from None


class _ModeRow(ctypes.Structure):
    _fields_ = [("id", ctypes.c_int32), ("name", ctypes.c_char_p), ("ee_tasks", ctypes.c_int32),
                ("base", ctypes.c_int32), ("m", ctypes.c_int32)]


@lru_cache(maxsize=None)
def load(path: str | Path) -> Library:
    """The Library of a built shared library path (one per path and process)."""
    return Library(Path(path).resolve())
