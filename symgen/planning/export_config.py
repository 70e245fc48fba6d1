"""`symgen export-config --scenario S --out cfg.h [--precision double|float] [--prefix P]`:
write a C header with the scenario as a ready symgen_config_t initializer and its start
state, for firmware that embeds the C runtime (docs/output.md "export-config").

The header defines (P = --prefix, default: the scenario name made a C identifier, upper
case: every character outside [A-Za-z0-9_] becomes '_', and a leading digit gets 'S_'):

    P_CONFIG_INIT   { .mode = SYMGEN_MODE_..., .damping = ..., ..., .R_target = {...}, ... }
    P_THETA0_INIT   { theta0 (rad / m), n values }      P_N       n
    P_QUAT0_INIT    { quat0 [w x y z] }                 P_STEPS   t_f / dt (rounded)

The values are the ones `symgen plan --backend c` hands the C planner (the absolute
end-effector target from the scenario, R_target column-major), printed round-trip exact
(%.17g in double; in float the nearest float, %.9g with an f suffix). The header includes
symgen.h and <robot>_model.h and stops the compile (#error) when the model is another
robot's (<ROBOT>_N differs) or the build's precision is not the header's. Mode, damping and
integrator are the symgen.h macro names the runtime library reports (symgen.cbind).
The file is written atomically (a temporary file in the same folder, then os.replace).
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..codegen.render import c_comment, model_id
from ..errors import REPORTED, OutputPathError, check_output_folder, report
from ..fileio import atomic_write_text
from . import preflight
from ..cbind.validate import float_problems
from .backends import c_config, scenario_field
from .generated import PRECISIONS
from .scenario import Scenario, ScenarioError, available_scenarios, load_scenario

PROG = "symgen export-config"
IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
DEFINE = re.compile(r"^#define\s+(SYMGEN_(?:MODE|DAMPING|INTEGRATOR)_[A-Z0-9_]+)\s+(\d+)\b", re.M)
# symgen_config_t's fields in declaration order (used only when no C library can be built;
# normally the order comes from the library's field table)
CONFIG_FIELDS = ("mode", "damping", "integrator", "dt", "t_f", "t_s", "lambda", "epsilon", "lambda_max",
                 "feedback_gain", "p_target", "R_target", "quat_base_target")
OPTIONS = ("mode", "damping", "integrator")


class _Usage(ValueError):
    pass


def add_arguments(p):
    p.add_argument("--scenario", required=True,
                   help="shipped scenario name (" + ", ".join(available_scenarios()) + ") or path to a scenario TOML file")
    p.add_argument("--out", required=True, type=Path, help="the header file to write (e.g. cfg.h)")
    p.add_argument("--precision", choices=PRECISIONS, default="double",
                   help="symgen_real of the firmware build: double (%%.17g literals) or float (f literals) "
                        "(default: double)")
    p.add_argument("--prefix", default=None,
                   help="C identifier prefix of the macros (default: the scenario name, upper case, "
                        "non-identifier characters as '_')")


def c_prefix(name: str) -> str:
    """The scenario name as an upper-case C identifier prefix ('paper-4.1' -> 'PAPER_4_1')."""
    p = re.sub(r"[^A-Za-z0-9_]", "_", name).upper()
    # not starting with a digit or an underscore (_X... is reserved to the implementation)
    return ("S_" + p) if not p or p[0].isdigit() or p[0] == "_" else p


def literal(value: float, precision: str) -> str:
    """`value` as a C literal that reads back exactly (in `precision`)."""
    v = float(value) if precision == "double" else float(np.float32(value))
    if not np.isfinite(v):
        raise ValueError(f"{value!r} is not finite")
    text = f"{v:.17g}" if precision == "double" else f"{v:.9g}"
    if not any(c in text for c in ".en"):
        text += ".0"
    return text + ("f" if precision == "float" else "")


def _header_macros(header: Path) -> dict[str, int]:
    return {m.group(1): int(m.group(2)) for m in DEFINE.finditer(header.read_text())}


def option_names(sc: Scenario) -> tuple[dict[str, str], tuple[str, ...], str]:
    """({mode, damping, integrator: C expression}, config field order, where the names came
    from): the names the runtime library reports (its mode table and damping / integrator
    names), as the symgen.h macros of the same value; the integer when symgen.h has no macro."""
    from ..cbind.build import RUNTIME_DIR, BuildError, build_library

    macros = _header_macros(RUNTIME_DIR / "include" / "symgen.h")
    try:
        from ..cbind.library import load

        lib = load(build_library(None))
        modes = {m.id: m.name for m in lib.modes}
        dampings = {v: k for k, v in lib.dampings.items()}
        integrators = {v: k for k, v in lib.integrators.items()}
        fields, source = tuple(lib.config_fields), "the runtime library (symgen.cbind)"
    except (BuildError, OSError):   # no compiler: the scenario's own names
        modes = {sc.mode: sc.mode_info.name}
        dampings = {macros.get(f"SYMGEN_DAMPING_{sc.damping.upper()}"): sc.damping}
        integrators = {macros.get(f"SYMGEN_INTEGRATOR_{sc.integrator.upper()}"): sc.integrator}
        fields, source = CONFIG_FIELDS, "symgen.h (no C compiler to ask the runtime library)"
    cfg = c_config(sc)
    if isinstance(cfg["damping"], str):
        cfg["damping"] = {k: v for v, k in dampings.items()}.get(cfg["damping"], cfg["damping"])
    if isinstance(cfg["integrator"], str):
        cfg["integrator"] = {k: v for v, k in integrators.items()}.get(cfg["integrator"], cfg["integrator"])
    out = {}
    for key, table in (("mode", modes), ("damping", dampings), ("integrator", integrators)):
        value = cfg[key]
        if not isinstance(value, (int, np.integer)):
            raise _Usage(f"{sc.source}: {key}: the runtime library has no {key} named {value!r}")
        macro = f"SYMGEN_{key.upper()}_{str(table.get(int(value), '')).upper()}"
        out[key] = macro if macros.get(macro) == int(value) else str(int(value))
    return out, fields, source


def _array(values, precision: str) -> str:
    return "{" + ", ".join(literal(v, precision) for v in np.asarray(values, dtype=float).ravel()) + "}"


def render(sc: Scenario, precision: str = "double", prefix: str | None = None) -> str:
    """The header text of scenario `sc`."""
    p = prefix if prefix is not None else c_prefix(sc.name)
    if not IDENT.match(p):
        raise _Usage(f"--prefix {p!r}: is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)")
    names, fields, source = option_names(sc)
    cfg = c_config(sc)
    if precision == "float":   # what the float build's init would refuse or silently change
        problems = float_problems(cfg, sc.theta0, sc.quat0)
        if problems:
            raise ScenarioError(sc.source, [(scenario_field(f), f"a float build refuses it: {why} ({status})")
                                            for f, status, why in problems])
    # column-major, one block per end effector (k > 1: p_target 3k, R_target 9k values)
    cfg["R_target"] = np.asarray(cfg["R_target"], dtype=float).reshape(-1, 3, 3).transpose(0, 2, 1).ravel()
    robot, n = sc.robot, len(sc.theta0)
    R = robot.name.upper()
    steps = int(round(sc.t_f / sc.dt))
    lines = []
    for f in fields:
        if f in OPTIONS:
            lines.append(f".{f} = {names[f]}")
        elif np.ndim(cfg[f]) == 0:
            lines.append(f".{f} = {literal(cfg[f], precision)}")
        else:
            lines.append(f".{f} = {_array(cfg[f], precision)}")
    init = ", \\\n    ".join(lines)
    guard = f"{p}_CONFIG_H"
    float_check = "!SYMGEN_REAL_IS_FLOAT" if precision == "float" else "SYMGEN_REAL_IS_FLOAT"
    other = "double" if precision == "float" else "float"
    return f"""/* Generated by `symgen export-config` - do not edit; re-run it after changing the scenario.
 * scenario: {c_comment(sc.name)} ({c_comment(sc.source)})
 * robot:    {robot.name} ({c_comment(robot.source)}), sha256 {robot.sha256}
 * precision: {precision}; mode, damping and integrator names from {source}.
 *
 *   static const symgen_config_t config = {p}_CONFIG_INIT;
 *   symgen_real theta0[{p}_N] = {p}_THETA0_INIT, quat0[4] = {p}_QUAT0_INIT;
 *   st = symgen_planner_init(&planner, &{robot.name}_model, &config, theta0, quat0);
 *   ... {p}_STEPS steps (symgen_planner_step), then SYMGEN_ERR_DONE.
 *
 * Values are round-trip exact ({'%.17g' if precision == 'double' else 'the nearest float, %.9g'}); p_target is the absolute end-effector
 * target (m), R_target column-major, theta0 in rad (revolute) / m (prismatic), quaternions [w x y z].
 */
#ifndef {guard}
#define {guard}

#include "symgen.h"
#include "{robot.name}_model.h"

#if !defined({R}_N) || {R}_N != {n}
#error "{p}_CONFIG_INIT was exported for robot {robot.name} (n = {n}): compile it with that robot's generated model"
#endif
#if !defined({R}_MODEL_ID) || {R}_MODEL_ID != {model_id(robot)}UL
#error "{p}_CONFIG_INIT was exported for {robot.name} of robot file sha256 {robot.sha256[:12]}... with the end effectors {_c_string_text(', '.join(robot.end_effectors))}: {robot.name}_model.h is of another robot file or end-effector selection (regenerate it, or re-export)"
#endif
#if {float_check}
#error "{p}_CONFIG_INIT was exported in {precision}: this build's symgen_real is {other} (re-export with --precision {other})"
#endif

{_ee_check(sc, p)}#define {p}_N {n}
#define {p}_STEPS {steps}L
#define {p}_CONFIG_INIT {{ \\
    {init} \\
}}
#define {p}_THETA0_INIT {_array(sc.theta0, precision)}
#define {p}_QUAT0_INIT {_array(sc.quat0, precision)}

#endif /* {guard} */
"""


def _c_string_text(text: str) -> str:
    """`text` (names of the user's) safe inside a C string literal of an #error line."""
    return c_comment(text).replace("\\", "/").replace('"', "'")


def _ee_check(sc: Scenario, p: str) -> str:
    """With k > 1 end effectors: stop a build of the header with the wrong model or too small
    a SYMGEN_MAX_EE / SYMGEN_MAX_M."""
    if sc.k == 1:
        return ""
    R = sc.robot.name.upper()
    return (f"#if !defined({R}_NEE) || {R}_NEE != {sc.k}\n"
            f"#error \"{p}_CONFIG_INIT holds targets for the {sc.k} end effectors of {sc.robot.name}\"\n#endif\n"
            f"#if SYMGEN_MAX_EE < {sc.k} || SYMGEN_MAX_M < {sc.mode_info.m}\n"
            f"#error \"{p}_CONFIG_INIT needs -DSYMGEN_MAX_EE={sc.k} -DSYMGEN_MAX_M={sc.mode_info.m} (or more)\"\n#endif\n"
            f"#define {p}_NEE {sc.k}\n")


def check_output_file(path: Path, option: str = "--out") -> None:
    """OutputPathError when `path` is a folder, or its folder cannot be created or written."""
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(option, path, "is a folder; give the header file to write (e.g. cfg.h)")
    if path.is_symlink() and not path.exists():
        raise OutputPathError(option, path, "is a broken symbolic link")
    try:
        check_output_folder(path.parent, option)
    except OutputPathError as e:
        raise OutputPathError(option, path, f"{path.parent}: {e.why}" if e.path == str(path.parent) else e.why) from None


def write_atomic(path: Path, text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_text(path, text)   # UTF-8, whatever the locale's encoding


def run(args) -> int:
    from ..cbind.library import CError

    try:
        check_output_file(args.out)
        if args.prefix is not None and not IDENT.match(args.prefix):
            raise _Usage(f"--prefix {args.prefix!r}: is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)")
        sc = load_scenario(args.scenario)
        preflight.check(sc)
        text = render(sc, args.precision, args.prefix)
    except REPORTED + (_Usage, CError) as e:
        return report(e, PROG, 2)
    try:
        write_atomic(args.out, text)
    except OSError as e:
        return report(OutputPathError("--out", args.out, f"cannot write: {e.strerror or e}"), PROG, 2)
    print(f"wrote {args.out}")
    return 0
