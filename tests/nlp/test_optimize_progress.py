"""The IPOPT progress bar of `symgen optimize` (symgen/progress.py, ipopt_options): one
update per IPOPT iteration (iteration 0 included) on a terminal, nothing and no callback
otherwise. A small transcription (4 intervals) of the shipped min-disturbance scenario."""
from __future__ import annotations

import dataclasses
import io
import sys

import pytest

from symgen import progress
from symgen.nlp import optimize as nlp_optimize
from symgen.nlp.config import load_nlp_scenario
from symgen.nlp.problem import Transcription


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


@pytest.fixture(scope="module")
def small():
    nsc = load_nlp_scenario("paper-nlp-min-disturbance")
    o = dataclasses.replace(nsc.nlp, intervals=4, rk4_substeps=2, max_iter=60)
    tr = Transcription(nsc.scenario.model, nlp_optimize.targets_of(nsc), o)
    return tr, tr.initial_guess(*nlp_optimize.warm_start(nsc, tr, None)[0])


@pytest.mark.parametrize("terminal", [True, False])
def test_one_update_per_iteration_on_a_terminal(monkeypatch, small, terminal):
    tr, v0 = small
    monkeypatch.delenv(progress.NO_PROGRESS, raising=False)
    err = FakeTerminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with progress.bar(desc="IPOPT", unit="iter") as b:
        opts = progress.ipopt_options(tr.nlp, b)
        sol = tr.solve(v0, extra_options=opts)
    iterations = sol.stats["iterations"]
    assert iterations > 2
    if terminal:
        assert set(opts) == {"iteration_callback"}
        assert b.count == iterations + 1           # IPOPT reports iteration 0 too
        assert "IPOPT" in err.getvalue() and "f=" in err.getvalue()
    else:
        assert opts == {} and b.count == 0 and err.getvalue() == ""
