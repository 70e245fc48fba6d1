"""docs/api.md is true: every call it shows exists with the parameters shown, every model
function it lists has the inputs, outputs and shapes listed (and every model function is
listed), and every field of its Robot, Link and JointKind tables exists (and every field
of those classes is listed). Names are read from the doc, not repeated here."""
from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import re
from pathlib import Path

import pytest

import symgen
from symgen.joints import JointKind
from symgen.model import FUNCTION_OUTPUTS
from symgen.robot import Link, Robot

from _helpers import TWO_LINK_ROBOT

DOC = (Path(__file__).resolve().parents[2] / "docs" / "api.md").read_text()


def _resolve(dotted: str):
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(dotted)


def _documented_calls():
    """(dotted name, [(param, default text or None)], return type) of each `symgen.x(...) -> T` line."""
    calls = []
    for m in re.finditer(r"^(symgen(?:\.\w+)+)\((.*)\) -> (.+)$", DOC, re.MULTILINE):
        params = []
        for p in filter(None, (x.strip() for x in m.group(2).split(","))):
            name, _, default = p.partition("=")
            params.append((name.strip(), default.strip() or None))
        calls.append((m.group(1), params, m.group(3).strip()))
    return calls


def _section(title: str) -> str:
    start = DOC.index(f"\n{title}")
    nxt = DOC.find("\n## ", start + 1)
    return DOC[start: nxt if nxt > 0 else None]


def _table_after(marker: str) -> list[list[str]]:
    """The rows (cells stripped) of the first markdown table after `marker`."""
    text = DOC[DOC.index(marker):]
    rows, started = [], False
    for line in text.splitlines():
        if line.startswith("|"):
            started = True
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not set("".join(cells)) <= set("- "):
                rows.append(cells)
        elif started:
            break
    return rows[1:]  # without the header


def test_every_documented_call_exists_with_its_parameters():
    calls = _documented_calls()
    assert {c for c, _, _ in calls} >= {"symgen.load_robot", "symgen.build", "symgen.codegen.generate"}
    for dotted, params, returns in calls:
        sig = inspect.signature(_resolve(dotted))
        got = [(name, p.default) for name, p in sig.parameters.items()]
        assert [n for n, _ in params] == [n for n, _ in got], dotted
        for (name, doc_default), (_, default) in zip(params, got):
            if doc_default is None:
                assert default is inspect.Parameter.empty, (dotted, name, "has a default")
            else:
                assert ast.literal_eval(doc_default) == default, (dotted, name, doc_default, default)
        assert str(sig.return_annotation) == returns, (dotted, sig.return_annotation, returns)


def _shape(text: str, n: int) -> tuple[int, int]:
    r, c = text.split("x")
    return tuple(n if d == "n" else int(d) for d in (r, c))


@pytest.mark.parametrize("robot", [symgen.load_robot("xu2008"),
                                   symgen.robot.parse_robot_text(TWO_LINK_ROBOT)], ids=["xu2008", "two-link"])
def test_model_functions_table_matches_the_model(robot):
    rows = _table_after("| function | inputs |")
    model = symgen.build(robot)
    assert sorted(r[0].strip("`") for r in rows) == sorted(FUNCTION_OUTPUTS) == sorted(model.functions)
    for name, inputs, outputs, _meaning in rows:
        f = getattr(model, name.strip("`"))
        assert [x.strip() for x in inputs.split(",")] == f.name_in() == ["quat", "theta"], name
        documented = re.findall(r"`(\w+)` (\w+x\w+)", outputs)
        assert [o for o, _ in documented] == f.name_out(), name
        for i, (_, shape) in enumerate(documented):
            assert f.sparsity_out(i).shape == _shape(shape, robot.n), (name, i, shape)
    assert model.functions["fk"].sparsity_in(0).shape == (4, 1)  # quat [w x y z]
    assert model.functions["fk"].sparsity_in(1).shape == (robot.n, 1)


@pytest.mark.parametrize("cls, marker", [(Robot, "| `name` | str | the robot's name"),
                                         (Link, "`symgen.robot.Link`:"),
                                         (JointKind, "`symgen.joints.JointKind`")])
def test_field_tables_match_the_classes(cls, marker):
    documented = [r[0].strip("`") for r in _table_after(marker if marker.startswith("`") else "## Robot")]
    public = [f.name for f in dataclasses.fields(cls)]
    public += [k for k, v in vars(cls).items() if not k.startswith("_") and (isinstance(v, property) or callable(v))]
    assert sorted(documented) == sorted(set(public)), cls.__name__
    robot = symgen.robot.parse_robot_text(TWO_LINK_ROBOT)
    obj = {Robot: robot, Link: robot.links[0], JointKind: robot.joint_kinds[0]}[cls]
    for name in documented:
        getattr(obj, name)


def test_robot_joint_kinds_as_documented():
    robot = symgen.robot.parse_robot_text(TWO_LINK_ROBOT)
    assert [k.name for k in robot.joint_kinds] == [l.joint for l in robot.links] == ["revolute", "prismatic"]
    assert [k.unit for k in robot.joint_kinds] == ["rad", "m"]
    assert "`joint_kinds` | tuple of JointKind" in _section("## Robot")


def test_the_package_and_its_models_as_a_library_sees_them():
    """With the package's names imported on first use (symgen/__init__.py) and a Model's
    Functions built on first use (symgen.model.Model): `import symgen` still reaches every
    submodule (symgen.robot.parse_robot_text as docs/api.md writes it: it was an
    AttributeError), dir(model) lists the Functions, and threads asking for one at once get
    the one Function (each built its own)."""
    import concurrent.futures
    import subprocess
    import sys
    import threading

    code = ("import symgen; r = symgen.robot.parse_robot_text(open(symgen.robot.ROBOTS_DIR / 'xu2008.toml').read(), "
            "source='<string>'); print(r.name, symgen.errors.InputFileError.__name__, symgen.joints.JointKind.__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.split() == ["xu2008", "InputFileError", "JointKind"], out.stderr
    model = symgen.build(symgen.load_robot("xu2008"))
    assert {"Jg", "Gv", "step", "fk"} <= set(dir(model))
    barrier = threading.Barrier(8)

    def first_use(_):
        barrier.wait()
        return model.Gw

    with concurrent.futures.ThreadPoolExecutor(8) as ex:
        got = list(ex.map(first_use, range(8)))
    assert all(f is model.Gw for f in got)
