"""`generate(robot, precision)`: the generated C folder for one robot, as in-memory files.

Stages (nothing is written until all succeed):
1. the robot is already validated (symgen.robot); the model is built (symgen.model);
2. CasADi's CodeGenerator writes the expression code (into a private temporary folder);
3. post-processing for the build rules and precision, then a check of the emitted code;
4. Jinja2 renders the glue from a plain dict (symgen.codegen.render);
5. `write_folder` replaces the output folder atomically.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from .. import __version__
from ..model import FK_OUTPUTS, MATRIX_FUNCTIONS, STEP_OUTPUTS, Model, build
from ..robot import Robot
from . import postprocess, render

PRECISIONS = ("double", "float")
# The Functions exported to C, beside `step` (the planner's single call).
EXPORTED = ["step", "fk"] + [f for f in MATRIX_FUNCTIONS if f not in ("Jb", "Jm", "JTw", "Hw", "Hwphi")]


@dataclass(frozen=True)
class GeneratedFile:
    name: str
    text: str


class CodegenError(RuntimeError):
    pass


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


def _casadi_code(prefix: str, model: Model, precision: str, workdir: Path) -> tuple[str, str, list[dict]]:
    v, ex = model.expr.values, model.expr
    outputs = {"step": STEP_OUTPUTS, "fk": FK_OUTPUTS}
    infos, cg = [], ca.CodeGenerator(f"{prefix}_expr.c", {
        "with_header": True, "casadi_real": precision, "casadi_int": "int", "verbose": False})
    for name in EXPORTED:
        outs = outputs.get(name, [name])
        f = ca.Function(f"{prefix}_{name}", [ex.quat, ex.theta], [ca.densify(v[o]) for o in outs],
                        ["quat", "theta"], outs)
        cg.add(f)
        infos.append(_function_info(prefix, name, f))
    cg.generate(str(workdir) + os.sep)
    c_text = (workdir / f"{prefix}_expr.c").read_text()
    h_text = (workdir / f"{prefix}_expr.h").read_text()
    return c_text, h_text, infos


def generate(robot: Robot, precision: str = "double") -> list[GeneratedFile]:
    if precision not in PRECISIONS:
        raise CodegenError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    prefix = robot.name
    model = build(robot)
    with tempfile.TemporaryDirectory(prefix="symgen-cg-") as tmp:
        c_text, h_text, infos = _casadi_code(prefix, model, precision, Path(tmp))
    c_text = postprocess.mark_unused_parameters(c_text)
    if precision == "float":
        c_text = postprocess.to_single_precision(c_text)
        h_text = postprocess.to_single_precision(h_text)
        left = postprocess.double_precision_leftovers(c_text) + postprocess.double_precision_leftovers(h_text)
        if left:
            raise CodegenError(f"float build still computes in double: {sorted(set(left))[:10]}")
    files = [GeneratedFile(f"{prefix}_expr.c", c_text), GeneratedFile(f"{prefix}_expr.h", h_text)]
    context = render.context(robot, precision, infos, __version__, ca.__version__)
    files += render.render_all(context)
    files.append(GeneratedFile("manifest.json", _manifest(context, files)))
    return files


def _manifest(context: dict, files: list[GeneratedFile]) -> str:
    m = {
        "generator": "symgen", "symgen_version": context["symgen_version"],
        "casadi_version": context["casadi_version"], "robot": context["robot"]["name"],
        "robot_sha256": context["robot"]["sha256"], "precision": context["precision"],
        "n": context["robot"]["n"],
        "functions": {f["name"]: {"symbol": f["symbol"], "n_instructions": f["n_instructions"],
                                  "outputs": [o["name"] for o in f["outputs"]]} for f in context["functions"]},
        "files": {f.name: hashlib.sha256(f.text.encode()).hexdigest() for f in sorted(files, key=lambda f: f.name)},
    }
    return json.dumps(m, indent=2, sort_keys=True) + "\n"


def write_folder(files: list[GeneratedFile], out: Path) -> None:
    """Replace folder `out` with exactly `files` (written beside it, then renamed)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}-", dir=out.parent))
    tmp.chmod(0o755)
    try:
        for f in files:
            (tmp / f.name).write_text(f.text)
        if out.exists():
            old = out.with_name(f".{out.name}-old")
            if old.exists():
                shutil.rmtree(old)
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old)
        else:
            tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
