"""ctypes bridge to the C planner runtime (`runtime_c/`): one whole planner run in C.

`build_shared_library(generated_dir, out_dir)` compiles the runtime sources plus a generated
robot folder (`generated/<robot>/`: every `*.c` in it) into one shared library with
`cc -O2 -std=c99 -fPIC -shared -ffp-contract=off` (no FMA contraction, so host results are
reproducible). `run(lib_path, model_symbol, config, theta0, quat0)` loads it, initialises the
planner with the `const symgen_model_t <model_symbol>` it defines, steps to the end (or to
the first failing step) and returns the run log of docs/planner.md ("Run log").

The C structs are mirrored with ctypes.Structure for the library's precision and
SYMGEN_MAX_N (read from the library) and checked against the library's `symgen_sizeof_*()`.

`config` keys (the C `symgen_config_t` fields):

| key | default | meaning |
| --- | --- | --- |
| `mode` | required | 1..5 |
| `damping` | required | "constant" / "adaptive" / "none" (or the C integer) |
| `integrator` | "euler" | "euler" / "rk4" (or the C integer) |
| `dt`, `t_f`, `t_s` | required | timing, s |
| `lambda` (alias `lam`) | 0 | constant damping factor |
| `epsilon` | required | singular-region threshold on sigma |
| `lambda_max` | 0 | adaptive damping ceiling |
| `feedback_gain` | 0 | closed-loop gain K, 1/s |
| `p_target` | start p_e | absolute end-effector target position (3) |
| `R_target` | start R_e | end-effector target rotation (3x3) |
| `quat_target` (alias `quat_base_target`) | quat0 | base target attitude [w x y z] |

Every value goes to C unchanged (C validates: a bad value raises CPlannerError with the C
status). Loading the same library path twice in one process reuses the first load, so
build each variant to its own path.
"""
from __future__ import annotations

import ctypes
import shutil
import subprocess
from functools import lru_cache
from pathlib import Path

import numpy as np

RUNTIME_DIR = Path(__file__).resolve().parent.parent / "runtime_c"

STATUS_NAMES = {
    0: "SYMGEN_OK",
    -1: "SYMGEN_ERR_NULL",
    -2: "SYMGEN_ERR_NONFINITE",
    -3: "SYMGEN_ERR_RANGE",
    -4: "SYMGEN_ERR_MODE",
    -5: "SYMGEN_ERR_SINGULAR",
    -6: "SYMGEN_ERR_FACTOR",
    -7: "SYMGEN_ERR_RATE_LIMIT",
    -8: "SYMGEN_ERR_JOINT_LIMIT",
    -9: "SYMGEN_ERR_MODEL",
    -10: "SYMGEN_ERR_DONE",
}
SYMGEN_OK, SYMGEN_ERR_NONFINITE, SYMGEN_ERR_RANGE, SYMGEN_ERR_MODE, SYMGEN_ERR_MODEL = 0, -2, -3, -4, -9
DAMPING = {"constant": 1, "adaptive": 2, "none": 3}
INTEGRATORS = {"euler": 1, "rk4": 2}
CONFIG_KEYS = {"mode", "damping", "integrator", "dt", "t_f", "t_s", "lambda", "epsilon",
               "lambda_max", "feedback_gain", "p_target", "R_target", "quat_target"}
ALIASES = {"lam": "lambda", "quat_base_target": "quat_target"}
REQUIRED_KEYS = {"mode", "damping", "dt", "t_f", "t_s", "epsilon"}


class CPlannerError(RuntimeError):
    """A build failure, or a C call that returned a non-OK status (`status`, the C integer)."""

    def __init__(self, message: str, status: int | None = None):
        self.status = status
        if status is not None:
            message = f"{message}: {STATUS_NAMES.get(status, status)} ({status})"
        super().__init__(message)


# ---------------------------------------------------------------------------- build

def build_shared_library(generated_dir, out_dir, precision: str = "double", *,
                         extra_sources=(), runtime_dir=None, cc: str | None = None,
                         max_n: int | None = None) -> Path:
    """Compile runtime_c/src/*.c + generated_dir/*.c (+ extra_sources) into one shared library.

    generated_dir may be None (runtime plus extra_sources only, e.g. a test model). The
    library goes to out_dir/lib<name>_<precision>.so, name = the generated folder's name
    (or "symgen_runtime"). precision "float" defines SYMGEN_USE_FLOAT (the generated code
    must be the float build: its header refuses otherwise). Returns the library path.
    """
    if precision not in ("double", "float"):
        raise ValueError(f"precision must be 'double' or 'float', got {precision!r}")
    runtime = Path(runtime_dir) if runtime_dir is not None else RUNTIME_DIR
    if not (runtime / "include" / "symgen_planner.h").is_file():
        raise CPlannerError(f"no symgen runtime at {runtime} (expected include/symgen_planner.h)")
    compiler = cc or shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise CPlannerError("no C compiler found (cc or gcc)")
    sources = sorted((runtime / "src").glob("*.c"))
    includes = [runtime / "include"]
    name = "symgen_runtime"
    if generated_dir is not None:
        gen = Path(generated_dir)
        gen_sources = sorted(gen.glob("*.c"))
        if not gen_sources:
            raise CPlannerError(f"no C sources in the generated folder {gen}")
        sources += gen_sources
        includes.append(gen)
        name = gen.name
    for s in extra_sources:
        s = Path(s)
        if not s.is_file():
            raise CPlannerError(f"extra source {s} does not exist")
        sources.append(s)
        if s.parent not in includes:
            includes.append(s.parent)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lib = out / f"lib{name}_{precision}.so"
    cmd = [compiler, "-O2", "-std=c99", "-fPIC", "-shared", "-ffp-contract=off"]
    if precision == "float":
        cmd.append("-DSYMGEN_USE_FLOAT")
    if max_n is not None:
        cmd.append(f"-DSYMGEN_MAX_N={int(max_n)}")
    cmd += [f"-I{p}" for p in includes]
    cmd += [str(s) for s in sources]
    cmd += ["-o", str(lib), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise CPlannerError(f"compiling {lib.name} failed:\n{' '.join(cmd)}\n{proc.stderr}")
    return lib


# ---------------------------------------------------------------------------- struct mirrors

@lru_cache(maxsize=None)
def _structs(real_size: int, max_n: int, scratch_reals: int):
    """ctypes mirrors of the runtime's structs for one precision and SYMGEN_MAX_N; the
    planner's scratch area (its last member, internal) is an opaque array of reals."""
    real = ctypes.c_float if real_size == 4 else ctypes.c_double

    class Terms(ctypes.Structure):
        _fields_ = [("Hs", real * 9), ("H", real * (3 * max_n)), ("Jg", real * (6 * max_n)),
                    ("Jlm_w", real * (3 * max_n)), ("p_e", real * 3), ("R_e", real * 9),
                    ("r_0", real * 3)]

    eval_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(real), ctypes.POINTER(real),
                               ctypes.POINTER(Terms))

    class Model(ctypes.Structure):
        _fields_ = [("name", ctypes.c_char_p), ("n", ctypes.c_int), ("eval_terms", eval_fn),
                    ("lower", ctypes.POINTER(real)), ("upper", ctypes.POINTER(real)),
                    ("rate_limit", ctypes.POINTER(real))]

    class Config(ctypes.Structure):
        _fields_ = [("mode", ctypes.c_int), ("damping", ctypes.c_int), ("integrator", ctypes.c_int),
                    ("dt", real), ("t_f", real), ("t_s", real), ("lambda_", real),
                    ("epsilon", real), ("lambda_max", real), ("feedback_gain", real),
                    ("p_target", real * 3), ("R_target", real * 9), ("quat_base_target", real * 4)]

    class Planner(ctypes.Structure):
        _fields_ = [("magic", ctypes.c_uint32), ("n", ctypes.c_int32), ("k", ctypes.c_int32),
                    ("n_steps", ctypes.c_int32), ("model", ctypes.POINTER(Model)),
                    ("config", Config), ("theta", real * max_n), ("quat", real * 4),
                    ("p0", real * 3), ("d", real * 3), ("R0e", real * 9), ("u_e", real * 3),
                    ("phi_e", real), ("R0b", real * 9), ("u_b", real * 3), ("phi_b", real),
                    ("scratch", real * scratch_reals)]

    class StepInfo(ctypes.Structure):
        _fields_ = [("k", ctypes.c_int32), ("singular_region", ctypes.c_int32), ("t", real),
                    ("qdot", real * max_n), ("b", real * 6), ("Aqdot", real * 6),
                    ("lambda_", real), ("sigma", real), ("p_e", real * 3), ("R_e", real * 9),
                    ("p_d", real * 3), ("R_d", real * 9)]

    return real, Terms, Model, Config, Planner, StepInfo


def _load(lib_path):
    lib = ctypes.CDLL(str(Path(lib_path).resolve()))
    for fn in ("symgen_sizeof_real", "symgen_max_n", "symgen_sizeof_terms", "symgen_sizeof_model",
               "symgen_sizeof_config", "symgen_sizeof_planner", "symgen_sizeof_planner_scratch",
               "symgen_sizeof_step_info"):
        getattr(lib, fn).restype = ctypes.c_size_t
        getattr(lib, fn).argtypes = []
    real_size, max_n = int(lib.symgen_sizeof_real()), int(lib.symgen_max_n())
    if real_size not in (4, 8):
        raise CPlannerError(f"{lib_path}: unexpected sizeof(symgen_real) = {real_size}")
    scratch_reals = int(lib.symgen_sizeof_planner_scratch()) // real_size
    real, Terms, Model, Config, Planner, StepInfo = _structs(real_size, max_n, scratch_reals)
    for cls, fn in ((Terms, "symgen_sizeof_terms"), (Model, "symgen_sizeof_model"),
                    (Config, "symgen_sizeof_config"), (Planner, "symgen_sizeof_planner"),
                    (StepInfo, "symgen_sizeof_step_info")):
        c_size = int(getattr(lib, fn)())
        if ctypes.sizeof(cls) != c_size:
            raise CPlannerError(f"{lib_path}: layout mismatch for {cls.__name__}: "
                                f"ctypes {ctypes.sizeof(cls)} bytes, C {c_size} bytes")
    P, I, M = ctypes.POINTER(Planner), ctypes.POINTER(StepInfo), ctypes.POINTER(Model)
    lib.symgen_planner_init.argtypes = [P, M, ctypes.POINTER(Config), ctypes.POINTER(real),
                                        ctypes.POINTER(real)]
    lib.symgen_planner_step.argtypes = [P, I]
    lib.symgen_planner_observe.argtypes = [P, I]
    lib.symgen_planner_steps_total.argtypes = [P, ctypes.POINTER(ctypes.c_int32)]
    lib.symgen_model_eval.argtypes = [M, ctypes.POINTER(real), ctypes.POINTER(real),
                                      ctypes.POINTER(Terms)]
    for fn in ("symgen_planner_init", "symgen_planner_step", "symgen_planner_observe",
               "symgen_planner_steps_total", "symgen_model_eval"):
        getattr(lib, fn).restype = ctypes.c_int
    return lib, real, Terms, Model, Config, Planner, StepInfo


# ---------------------------------------------------------------------------- run

def _vec(values, real, length: int, what: str):
    a = np.asarray(values, dtype=float).ravel()
    if a.shape != (length,):
        raise CPlannerError(f"{what} must have {length} entries, got {a.size}", SYMGEN_ERR_RANGE)
    return (real * length)(*a.tolist())


def _choice(value, table: dict, what: str) -> int:
    if isinstance(value, str):
        if value not in table:
            raise CPlannerError(f"unknown {what} {value!r} (one of {', '.join(table)})", SYMGEN_ERR_MODE)
        return table[value]
    if isinstance(value, (bool, float)) or not isinstance(value, (int, np.integer)):
        raise CPlannerError(f"{what} must be a name or the C integer, got {value!r}", SYMGEN_ERR_MODE)
    return int(value)


def _normalise_config(config: dict) -> dict:
    cfg = {}
    for key, value in config.items():
        name = ALIASES.get(key, key)
        if name not in CONFIG_KEYS:
            raise ValueError(f"unknown config key {key!r} (allowed: {', '.join(sorted(CONFIG_KEYS | set(ALIASES)))})")
        if name in cfg:
            raise ValueError(f"config key {name!r} given twice (as {key!r} and its alias)")
        cfg[name] = value
    missing = REQUIRED_KEYS - set(cfg)
    if missing:
        raise ValueError(f"config is missing {', '.join(sorted(missing))}")
    return cfg


def _arr(c_array, count: int | None = None) -> np.ndarray:
    a = np.array(c_array[:] if count is None else c_array[:count], dtype=float)
    return a


def _mat(c_array) -> np.ndarray:
    """3x3 column-major C array -> numpy (row index first)."""
    return np.array(c_array[:], dtype=float).reshape(3, 3, order="F")


def run(lib_path, model_symbol: str, config: dict, theta0, quat0) -> dict:
    """Run the C planner from (theta0, quat0) to the end or the first failing step.

    Returns the run log of docs/planner.md: t, status, theta, qdot, quat, p_e, R_e, b, Aqdot,
    lam, sigma, singular, p_d, R_d (numpy, one row per state k = 0..K), plus the resolved
    targets p_target, R_target, quat_target. Raises CPlannerError when the library or the
    model symbol is unusable or init fails (its `status` is the C status).
    """
    lib, real, Terms, Model, Config, Planner, StepInfo = _load(lib_path)
    try:
        model = Model.in_dll(lib, model_symbol)
    except ValueError:
        raise CPlannerError(f"{lib_path} defines no symbol {model_symbol!r}") from None
    n = int(model.n)
    cfg = _normalise_config(config)
    theta_c = _vec(theta0, real, n, f"theta0 (model {model_symbol} has n = {n})")
    quat_c = _vec(quat0, real, 4, "quat0")
    max_n = len(Planner().theta)

    # Default targets: the start pose (entries the mode does not track).
    if "p_target" not in cfg or "R_target" not in cfg:
        if not 1 <= n <= max_n:
            raise CPlannerError(f"model {model_symbol} has n = {n}", SYMGEN_ERR_RANGE)
        terms = Terms()
        st = lib.symgen_model_eval(ctypes.byref(model), quat_c, theta_c, ctypes.byref(terms))
        if st != SYMGEN_OK:
            raise CPlannerError("evaluating the model at the start failed", st)
        cfg.setdefault("p_target", _arr(terms.p_e))
        cfg.setdefault("R_target", _mat(terms.R_e))
    cfg.setdefault("quat_target", np.asarray(quat0, dtype=float))

    c = Config()
    c.mode = _choice(cfg["mode"], {}, "mode")
    c.damping = _choice(cfg["damping"], DAMPING, "damping")
    c.integrator = _choice(cfg.get("integrator", "euler"), INTEGRATORS, "integrator")
    c.dt, c.t_f, c.t_s = float(cfg["dt"]), float(cfg["t_f"]), float(cfg["t_s"])
    c.lambda_ = float(cfg.get("lambda", 0.0))
    c.epsilon = float(cfg["epsilon"])
    c.lambda_max = float(cfg.get("lambda_max", 0.0))
    c.feedback_gain = float(cfg.get("feedback_gain", 0.0))
    R_target = np.asarray(cfg["R_target"], dtype=float)
    if R_target.shape != (3, 3):
        raise CPlannerError(f"R_target must be 3x3, got shape {R_target.shape}", SYMGEN_ERR_RANGE)
    c.p_target = _vec(cfg["p_target"], real, 3, "p_target")
    c.R_target = (real * 9)(*R_target.ravel(order="F").tolist())
    c.quat_base_target = _vec(cfg["quat_target"], real, 4, "quat_target")

    planner = Planner()
    st = lib.symgen_planner_init(ctypes.byref(planner), ctypes.byref(model), ctypes.byref(c),
                                 theta_c, quat_c)
    if st != SYMGEN_OK:
        raise CPlannerError("symgen_planner_init failed", st)
    n_steps = ctypes.c_int32(0)
    st = lib.symgen_planner_steps_total(ctypes.byref(planner), ctypes.byref(n_steps))
    if st != SYMGEN_OK:
        raise CPlannerError("symgen_planner_steps_total failed", st)
    N = int(n_steps.value)

    rows = {key: [] for key in ("t", "status", "theta", "qdot", "quat", "p_e", "R_e", "b", "Aqdot",
                                "lam", "sigma", "singular", "p_d", "R_d")}

    def record(info, status, theta, quat, moving: bool, lam, sigma, singular, pose_valid=True):
        rows["t"].append(float(info.t))
        rows["status"].append(int(status))
        rows["theta"].append(theta)
        rows["quat"].append(quat)
        rows["qdot"].append(_arr(info.qdot, n) if moving else np.zeros(n))
        rows["b"].append(_arr(info.b) if moving else np.zeros(6))
        rows["Aqdot"].append(_arr(info.Aqdot) if moving else np.zeros(6))
        rows["p_e"].append(_arr(info.p_e) if pose_valid else np.full(3, np.nan))
        rows["R_e"].append(_mat(info.R_e) if pose_valid else np.full((3, 3), np.nan))
        rows["p_d"].append(_arr(info.p_d))
        rows["R_d"].append(_mat(info.R_d))
        rows["lam"].append(float(lam))
        rows["sigma"].append(float(sigma))
        rows["singular"].append(int(singular))

    info = StepInfo()
    stopped = False
    for _ in range(N):
        theta, quat = _arr(planner.theta, n), _arr(planner.quat)
        st = lib.symgen_planner_step(ctypes.byref(planner), ctypes.byref(info))
        if st == SYMGEN_OK:
            record(info, 0, theta, quat, True, info.lambda_, info.sigma, info.singular_region)
            continue
        # Stopped: the state is unchanged; the row carries the failed attempt's diagnostics.
        record(info, st, theta, quat, False, info.lambda_, info.sigma, info.singular_region,
               pose_valid=st != SYMGEN_ERR_MODEL)
        stopped = True
        break
    if not stopped:
        final = StepInfo()
        st = lib.symgen_planner_observe(ctypes.byref(planner), ctypes.byref(final))
        prev_lam = rows["lam"][-1] if rows["lam"] else 0.0
        prev_sigma = rows["sigma"][-1] if rows["sigma"] else 0.0
        prev_singular = rows["singular"][-1] if rows["singular"] else 0
        record(final, 0 if st == SYMGEN_OK else st, _arr(planner.theta, n), _arr(planner.quat),
               False, prev_lam, prev_sigma, prev_singular, pose_valid=st == SYMGEN_OK)

    log = {}
    for key, values in rows.items():
        if key in ("status", "singular"):
            log[key] = np.array(values, dtype=int)
        else:
            log[key] = np.array(values, dtype=float)
    log["p_target"] = np.asarray(cfg["p_target"], dtype=float).ravel().copy()
    log["R_target"] = R_target.copy()
    log["quat_target"] = np.asarray(cfg["quat_target"], dtype=float).ravel().copy()
    return log
