"""Jinja2 glue: a plain dict of the robot and the generated functions -> header, glue C,
build files. Templates only do glue; CasADi writes every expression."""
from __future__ import annotations

import hashlib

from pathlib import Path

import jinja2

from ..model import trig_columns
from ..robot import Robot

TEMPLATES = {  # template -> output name ({p} is the robot prefix)
    "model.h.jinja": "{p}_model.h",
    "model.c.jinja": "{p}_model.c",
    "robot.mk.jinja": "{p}.mk",
    "CMakeLists.txt.jinja": "CMakeLists.txt",
    "README.md.jinja": "README.md",
}


def model_id(robot) -> str:
    """<ROBOT>_MODEL_ID of the generated model header, as a C hex literal without suffix:
    the first 32 bits of sha256 over the robot file's sha256 and its end effectors in order
    (symgen.planning.export_config checks it in a config header)."""
    text = "\0".join([robot.sha256 or "", *getattr(robot, "end_effectors", ())])
    return "0x" + hashlib.sha256(text.encode()).hexdigest()[:8].upper()


def c_literal(x: float, precision: str) -> str:
    """An exact C literal: 17 significant digits in double, 9 plus `f` in float."""
    text = f"{float(x):.17g}" if precision == "double" else f"{float(x):.9g}"
    if not any(ch in text for ch in ".einfINF"):
        text += ".0"
    return text + ("f" if precision == "float" else "")


def context(robot: Robot, precision: str, functions: list[dict], symgen_version: str, casadi_version: str,
            opt_in_functions: list[str] = (), max_n: int | None = None, *, k: int = 1,
            max_ee: int | None = None, max_m: int | None = None, dls_m: list[int] = (),
            regenerate: str = "") -> dict:
    """`max_n`, `max_ee`, `max_m`: the SYMGEN_MAX_N, SYMGEN_MAX_EE, SYMGEN_MAX_M the build
    files set (None: the runtime's default serves); `k` the number of end effectors;
    `dls_m` the task dimensions of <robot>_dls.c's kernels (ascending); `regenerate` the
    `symgen generate` command that writes the folder again (README.md)."""
    lit = lambda x: c_literal(x, precision)  # noqa: E731
    return {
        "robot": {
            "name": robot.name, "NAME": robot.name.upper(), "n": robot.n, "k": k,
            "end_effectors": list(getattr(robot, "end_effectors", ())),
            "model_id": model_id(robot),
            "description": robot.description, "sha256": robot.sha256, "content_sha256": robot.content_sha256(),
            "total_mass": lit(robot.total_mass),
            "joint_types": [kind.name for kind in robot.joint_kinds],
            "link_names": [l.name for l in robot.links],
            "lower": [lit(x) for x in robot.lower_limits],
            "upper": [lit(x) for x in robot.upper_limits],
            "rate_limit": [lit(x) for x in robot.rate_limits],
            "masses": [lit(x) for x in robot.masses],
        },
        "precision": precision,
        "is_float": precision == "float",
        # the joints whose cos and sin the glue computes for the expression code's `trig` input
        "trig_columns": trig_columns(robot),
        "functions": functions,
        "opt_in_functions": list(opt_in_functions),
        "max_n": max_n,
        "max_ee": max_ee,
        "max_m": max_m,
        "dls_m": list(dls_m),
        # per SYMGEN_MAX_M threshold (largest first): how many kernels a build holds
        "dls_levels": [{"m": m, "count": i + 1} for i, m in reversed(list(enumerate(dls_m)))],
        "runtime_defines": {name: v for name, v in (("SYMGEN_MAX_N", max_n), ("SYMGEN_MAX_EE", max_ee),
                                                     ("SYMGEN_MAX_M", max_m)) if v},
        "symgen_version": symgen_version,
        "casadi_version": casadi_version,
        "regenerate": regenerate,
    }


def c_comment(text) -> str:
    """`text` (a user's description or name) safe inside a C block comment: one line, no
    comment delimiters (a "*/" would end the comment, a "/*" is a -Wcomment error), no
    trigraphs ("??/"); the bytes
    of a file name that are not UTF-8 (Python's surrogate escapes) as \\xNN."""
    text = str(text)
    try:
        text = text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    except UnicodeEncodeError:   # a surrogate that stands for no byte
        text = text.encode("utf-8", "backslashreplace").decode("utf-8")
    out = " ".join(text.split())
    while "/*" in out or "*/" in out:
        out = out.replace("/*", "/ *").replace("*/", "* /")
    # nor a trigraph (C99 5.2.1.1: ??/ is a backslash even in a comment; gcc -Wtrigraphs
    # is an error under -Werror, and C++17 no longer has them)
    while "??" in out:
        out = out.replace("??", "? ?")
    return out


def _env() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).resolve().parent.parent / "templates")),
        undefined=jinja2.StrictUndefined, keep_trailing_newline=True, trim_blocks=True,
        lstrip_blocks=True, autoescape=False,
    )
    env.filters["c_comment"] = c_comment
    return env


def render_all(ctx: dict):
    from .generator import GeneratedFile

    env = _env()
    return [GeneratedFile(out.format(p=ctx["robot"]["name"]), env.get_template(t).render(**ctx))
            for t, out in TEMPLATES.items()]
