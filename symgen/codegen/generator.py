"""`generate(robot, precision, functions)`: the generated C folder for one robot, as in-memory
files. It exports what the runtime calls (step, fk) and the opt-in `functions`.

Stages (nothing is written until all succeed):
1. the robot is already validated (symgen.robot); the model is built (symgen.model);
2. CasADi's CodeGenerator writes the expression code (into a private temporary folder);
3. post-processing for the build rules and precision, then a check of the emitted code;
4. Jinja2 renders the glue from a plain dict (symgen.codegen.render);
5. `write_folder` (symgen.codegen.output) writes the folder, never touching a file symgen
   did not write.
"""
from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from .. import __version__
from ..model import FUNCTION_OUTPUTS, Expressions, expressions, function
from ..robot import Robot, RobotError
from . import dls_kernels, postprocess, render, runtime_bounds
from .casadi_options import codegen_options
from .output import write_folder  # noqa: F401  (the folder writer, here for callers of generate)

PRECISIONS = ("double", "float")
# Always exported: what the runtime calls (`step` through <robot>_eval_terms, one call per
# planner step) and the forward kinematics.
DEFAULT_FUNCTIONS = ("step", "fk")
# Every function `functions=` / `--functions` may add (symgen.model's Functions), in the
# order they are emitted.
KNOWN_FUNCTIONS = tuple(DEFAULT_FUNCTIONS) + tuple(f for f in FUNCTION_OUTPUTS if f not in DEFAULT_FUNCTIONS)


@dataclass(frozen=True)
class GeneratedFile:
    name: str
    text: str


class CodegenError(RuntimeError):
    pass


def runtime_max_n(robot: Robot) -> int | None:
    """The SYMGEN_MAX_N the generated build files must set for `robot` (None: the runtime's
    default serves); RobotError when n is above the largest bound the runtime accepts.
    Both bounds are read from the runtime header (symgen.codegen.runtime_bounds)."""
    try:
        bounds = runtime_bounds.max_n()
    except runtime_bounds.RuntimeHeaderError as e:
        raise CodegenError(str(e)) from None
    if robot.n > bounds.largest:
        raise RobotError(robot.source, [("link", f"the arm has n = {robot.n} joints; the C runtime supports "
                                                 f"at most SYMGEN_MAX_N = {bounds.largest} ({bounds.header})")])
    return runtime_bounds.needed_max_n(robot.n, bounds)


def robot_k(robot: Robot) -> int:
    """The robot's number of end effectors (1 for a serial arm)."""
    return int(getattr(robot, "k", 1))


def runtime_sizes(robot: Robot) -> dict[str, int]:
    """The build-size macros the generated build files must set for `robot`, {} when the
    runtime's defaults serve: SYMGEN_MAX_N (n above the default), SYMGEN_MAX_EE (k > 1) and
    SYMGEN_MAX_M (k > 1: the most task rows of a mode of the task table the robot's k end
    effectors can run). Bounds read from the runtime header;
    RobotError when the robot needs more than a build may set."""
    from ..planning.modes import DESCRIBED_MODES

    out = {}
    max_n = runtime_max_n(robot)
    if max_n:
        out["SYMGEN_MAX_N"] = max_n
    k = robot_k(robot)
    try:
        ee, mm = runtime_bounds.bounds_of("SYMGEN_MAX_EE"), runtime_bounds.bounds_of("SYMGEN_MAX_M")
    except runtime_bounds.RuntimeHeaderError as e:
        raise CodegenError(str(e)) from None
    if k > ee.largest:
        raise RobotError(robot.source, [("end_effectors", f"the robot has k = {k} end effectors; the C runtime "
                                                          f"supports at most SYMGEN_MAX_EE = {ee.largest} ({ee.header})")])
    if k > ee.default:
        out["SYMGEN_MAX_EE"] = k
    # several end effectors: room for every mode of the table they can run (a serial arm
    # keeps the default, the paper modes' m = 6; set SYMGEN_MAX_M to run the 9-row mode on it)
    m = max(md.m for md in DESCRIBED_MODES if md.ee_count <= k) if k > 1 else 0
    if m > mm.default:
        out["SYMGEN_MAX_M"] = min(m, mm.largest)
    return out


def _default_max_m() -> int:
    """The runtime header's default SYMGEN_MAX_M (what a build that does not set it holds)."""
    try:
        return runtime_bounds.bounds_of("SYMGEN_MAX_M").default
    except runtime_bounds.RuntimeHeaderError as e:
        raise CodegenError(str(e)) from None


def _function_info(prefix: str, name: str, f: ca.Function) -> dict:
    outs = []
    for i in range(f.n_out()):
        sp = f.sparsity_out(i)
        if not sp.is_dense():
            raise CodegenError(f"output {f.name_out(i)} of {name} is not dense")
        outs.append({"name": f.name_out(i), "rows": sp.size1(), "cols": sp.size2(), "numel": sp.numel()})
    ins = [{"name": f.name_in(i), "numel": f.sparsity_in(i).numel()} for i in range(f.n_in())]
    return {"name": name, "symbol": f"{prefix}_{name}", "inputs": ins, "outputs": outs,
            "sz_arg": int(f.sz_arg()), "sz_res": int(f.sz_res()), "n_instructions": int(f.n_instructions())}


def exported_functions(functions=()) -> list[str]:
    """The defaults plus the opt-in `functions` (names, or one comma-separated string), in
    KNOWN_FUNCTIONS order; CodegenError naming the unknown ones and the known names."""
    functions = functions or ()
    if isinstance(functions, str):
        functions = [f.strip() for f in functions.split(",") if f.strip()]
    unknown = [f for f in functions if f not in KNOWN_FUNCTIONS]
    if unknown:
        raise CodegenError(f"--functions: unknown function{'s' if len(unknown) > 1 else ''} "
                           f"{', '.join(map(repr, unknown))} (known: {', '.join(KNOWN_FUNCTIONS)})")
    wanted = set(DEFAULT_FUNCTIONS) | set(functions)
    return [f for f in KNOWN_FUNCTIONS if f in wanted]


def _casadi_code(prefix: str, ex: Expressions, names: list[str], precision: str,
                 workdir: Path) -> tuple[str, str, list[dict]]:
    infos, cg = [], ca.CodeGenerator(f"{prefix}_expr.c", codegen_options(precision))
    for name in names:
        f = function(ex, name, FUNCTION_OUTPUTS[name], symbol=f"{prefix}_{name}")
        cg.add(f)
        infos.append(_function_info(prefix, name, f))
    cg.generate(str(workdir) + os.sep)
    c_text = (workdir / f"{prefix}_expr.c").read_text(encoding="utf-8")
    h_text = (workdir / f"{prefix}_expr.h").read_text(encoding="utf-8")
    return c_text, h_text, infos


def build_max_m(robot: Robot) -> int:
    """SYMGEN_MAX_M of the robot's generated build: what its build files set
    (runtime_sizes), else the runtime header's default."""
    return runtime_sizes(robot).get("SYMGEN_MAX_M") or _default_max_m()


def dls_dimensions(robot: Robot, spec=None) -> list[int]:
    """The task dimensions m of <robot>_dls.c's kernels (ascending). spec None, "" or "auto":
    those of the task table's modes the robot's end effectors can run that the build holds,
    within the size cap (symgen.codegen.dls_kernels.task_dimensions); "none": no kernels (the
    runtime's loops for every m); else m values (a list, or one comma-separated string), each
    the task dimension of such a mode: CodegenError naming the option and the valid values."""
    k = robot_k(robot)
    if spec is None or (isinstance(spec, str) and spec.strip() in ("", "auto")):
        return dls_kernels.task_dimensions(robot.n, k, build_max_m(robot))
    if isinstance(spec, str) and spec.strip() == "none":
        return []
    items = [x.strip() for x in spec.split(",") if x.strip()] if isinstance(spec, str) else list(spec)
    valid = dls_kernels.mode_dimensions(k)
    out = set()
    for x in items:
        try:
            m = int(x)
        except (TypeError, ValueError):
            m = None
        if m not in valid or str(x).strip() != str(m):
            raise CodegenError(f"--dls-kernels: {x!r} is not the task dimension of a mode {robot.name} can run "
                               f"(k = {k} end effector{'s' if k > 1 else ''}: {', '.join(map(str, valid))}; "
                               "or auto, none)")
        out.add(m)
    if not out:
        raise CodegenError("--dls-kernels: no task dimension given (auto, none, or m values such as 6,9)")
    return sorted(out)


def regenerate_command(robot: Robot, precision: str, functions=(), dls=None, dls_m=()) -> str:
    """The `symgen generate` command that writes this folder again (for its README): the robot
    by its shipped name, else as `<path>/FILE` (the folder holds no path of the user's
    machine), with its end-effector selection when that is not the file's default, the
    opt-in functions and a --dls-kernels that is not auto."""
    from ..robot import ROBOTS_DIR, load_robot

    source = Path(str(robot.source))
    shipped = ROBOTS_DIR / f"{robot.name}.toml"
    try:
        is_shipped = source.resolve() == shipped.resolve()
        default = list(load_robot(source).end_effectors) if source.is_file() else None
    except (OSError, ValueError):
        is_shipped, default = False, None
    words = ["symgen", "generate", robot.name if is_shipped else
             f"<path>/{source.name}" if source.is_file() else "<robot file>", "--out", "<this folder>",
             "--precision", precision]
    if list(robot.end_effectors) != default:
        for e in robot.end_effectors:
            words += ["--end-effector", e]
    opt_in = [f for f in exported_functions(functions) if f not in DEFAULT_FUNCTIONS]
    if opt_in:
        words += ["--functions", ",".join(opt_in)]
    if not (dls is None or (isinstance(dls, str) and dls.strip() in ("", "auto"))):
        words += ["--dls-kernels", ",".join(map(str, dls_m)) or "none"]
    return " ".join(words)


def generate(robot: Robot, precision: str = "double", functions=(), dls=None) -> list[GeneratedFile]:
    """The generated folder's files. Exports DEFAULT_FUNCTIONS plus the opt-in `functions`
    (e.g. ("Jg", "Gv") or "Jg,Gv"; see KNOWN_FUNCTIONS), each with its dense wrapper
    <robot>_eval_<name>; writes the straight-line DLS kernels for the task dimensions `dls`
    selects (dls_dimensions: None = auto)."""
    if precision not in PRECISIONS:
        raise CodegenError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    names = exported_functions(functions)
    sizes = runtime_sizes(robot)
    dls_m = dls_dimensions(robot, dls)
    prefix = robot.name
    with tempfile.TemporaryDirectory(prefix="symgen-cg-") as tmp:
        c_text, h_text, infos = _casadi_code(prefix, expressions(robot, trig_input=True), names, precision,
                                             Path(tmp))
    c_text = postprocess.declared_helpers(postprocess.mark_unused_parameters(c_text), f"{prefix}_expr.h")
    if precision == "float":
        c_text = postprocess.to_single_precision(c_text)
        h_text = postprocess.to_single_precision(h_text)
        left = postprocess.double_precision_leftovers(c_text) + postprocess.double_precision_leftovers(h_text)
        if left:
            raise CodegenError(f"float build still computes in double: {sorted(set(left))[:10]}")
    files = [GeneratedFile(f"{prefix}_expr.c", c_text), GeneratedFile(f"{prefix}_expr.h", h_text)]
    context = render.context(robot, precision, infos, __version__, ca.__version__,
                             [f for f in names if f not in DEFAULT_FUNCTIONS], sizes.get("SYMGEN_MAX_N"),
                             k=robot_k(robot), max_ee=sizes.get("SYMGEN_MAX_EE"), max_m=sizes.get("SYMGEN_MAX_M"),
                             dls_m=dls_m, regenerate=regenerate_command(robot, precision, functions, dls, dls_m))
    files.append(GeneratedFile(f"{prefix}_dls.c", dls_kernels.render(
        prefix, robot.n, dls_m, precision, f"{prefix}_model.h",
        [f"{prefix}: generated by symgen {__version__}; do not edit.",
         f"Straight-line DLS kernels for n = {robot.n} and m = {', '.join(map(str, dls_m)) or 'none'}"
         " (symgen/codegen/dls_kernels.py):", "the runtime's loop kernels operation for operation."])))
    files += render.render_all(context)
    files.append(GeneratedFile("manifest.json", _manifest(context, files)))
    return files


def _manifest(context: dict, files: list[GeneratedFile]) -> str:
    m = {
        "generator": "symgen", "symgen_version": context["symgen_version"],
        "casadi_version": context["casadi_version"], "robot": context["robot"]["name"],
        "robot_sha256": context["robot"]["sha256"],
        # the Robot the model was built from, by value (a Robot changed in Python keeps its
        # file's sha256 but not this)
        "robot_content_sha256": context["robot"]["content_sha256"], "precision": context["precision"],
        "n": context["robot"]["n"],
        # the end effectors the model was generated for, in J_g's row-block order (a
        # scenario's end_effectors selection must be the same to plan with the folder)
        "end_effectors": context["robot"]["end_effectors"],
        # the task dimensions m of <robot>_dls.c's kernels
        "dls_kernels": context["dls_m"],
        # what `--functions` added to the defaults (regenerate with the same list)
        "opt_in_functions": context["opt_in_functions"],
        "functions": {f["name"]: {"symbol": f["symbol"], "n_instructions": f["n_instructions"],
                                  "outputs": [o["name"] for o in f["outputs"]]} for f in context["functions"]},
        "files": {f.name: hashlib.sha256(f.text.encode()).hexdigest() for f in sorted(files, key=lambda f: f.name)},
    }
    if context["runtime_defines"]:
        # the build-size macros every file that includes symgen.h needs for this model
        # (symgen.cbind.build adds them when it compiles this folder)
        m["runtime_defines"] = context["runtime_defines"]
    return json.dumps(m, indent=2, sort_keys=True) + "\n"
