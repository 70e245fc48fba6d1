"""A float build gets the config cast to float: a scenario value beyond FLT_MAX, or a positive
parameter below the smallest normal float, is refused in one line naming the scenario field
(was: a numpy cast warning and a bare SYMGEN_ERR_NONFINITE / RANGE, or, for lambda = 1e-50,
a silent plan with lambda = 0). The double build plans the same scenarios."""
from __future__ import annotations

from pathlib import Path

import pytest

from symgen.cli import main

SCEN = Path(__file__).resolve().parents[2] / "symgen" / "scenarios" / "paper-4.1.toml"


@pytest.mark.parametrize("old, new, field", [
    ("feedback_gain = 0.0", "feedback_gain = 1e39", "solver.feedback_gain"),
    ("lambda = 0.01\n", "lambda = 1e-50\n", "solver.lambda"),
    ("epsilon = 1e-3", "epsilon = 1e-45", "solver.epsilon"),
])
def test_float_unrepresentable_values_are_one_line(tmp_path, capsys, old, new, field):
    text = SCEN.read_text()
    assert text.count(old) == 1, old
    path = tmp_path / "s.toml"
    path.write_text(text.replace(old, new).replace("t_f = 20.0", "t_f = 1.0").replace("t_s = 5.0", "t_s = 0.5"))
    rc = main(["plan", "--scenario", str(path), "--backend", "c", "--precision", "float", "--out",
               str(tmp_path / "f"), "--no-figures"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and field in err and "float" in err, err
    assert not (tmp_path / "f").exists()
    rc = main(["plan", "--scenario", str(path), "--backend", "c", "--out", str(tmp_path / "d"), "--no-figures"])
    capsys.readouterr()
    assert rc in (0, 1) and (tmp_path / "d" / "runlog.npz").is_file()   # double: planned (1: a planner stop)
