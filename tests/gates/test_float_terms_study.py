"""target/float_terms_study.py runs and shows what target/BENCHMARKS-target.md rests on.

Issue 12: paper-4.3's final end-effector orientation (mode 2: not a task) is an
ill-conditioned function of the inputs. The DOUBLE planner given the scenario's inputs
rounded to float ends 0.014 deg from its own unrounded run (BENCHMARKS-target.md), so no
float32 build can be guaranteed the 0.01 deg bound there. paper-4.1 (mode 1, pose tracked)
has no such sensitivity. The variants must also run: the float build, sinf/cosf moved by
one ulp, the model terms computed in double and rounded once. About 20 s.
Run: python -m pytest tests/gates/test_float_terms_study.py
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "target"))

import float_terms_study  # noqa: E402


@pytest.fixture(scope="module")
def results():
    return float_terms_study.study(["paper-4.1", "paper-4.3"])


def test_every_variant_completes(results):
    for name, by_kind in results.items():
        assert set(by_kind) == set(float_terms_study.KINDS)
        for kind, c in by_kind.items():
            assert c["complete_double"] and c["complete_float"], (name, kind)
            assert c["first_status_mismatch"] == -1, (name, kind)
            assert c["qdot_err"] < 1e-3, (name, kind, c["qdot_err"])


def test_paper_4_3_orientation_is_ill_conditioned_in_its_inputs(results):
    # measured 0.014 deg (the double build, inputs rounded to float, against unrounded)
    assert results["paper-4.3"]["double, float inputs"]["ori_err_deg"] > 0.005
    # the best float model terms (double, rounded once) do not do better: measured 0.016-0.017
    assert results["paper-4.3"]["rounded"]["ori_err_deg"] > 0.005


def test_paper_4_1_is_not(results):
    # pose tracked: measured 1.1e-6 deg from rounded inputs, 3e-5 deg for the float build
    assert results["paper-4.1"]["double, float inputs"]["ori_err_deg"] < 1e-4
    assert max(c["ori_err_deg"] for c in results["paper-4.1"].values()) < 1e-3
