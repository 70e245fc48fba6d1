"""The DLS solve study of issue 12 (target/solve_study/, `make -C target solve-study`): the
four candidates (cholesky, equil_cholesky, qr, equil_qr) built for the Cortex-M4F (float)
and run under QEMU on the task matrices of the paper scenarios' double runs.

A reduced run (every 100th row of each double run, every 20th in the singular region) into
its own build folder build/solve-study-test (the M4F and host libraries too, so that it
never races test_target.py's make in build/target); about 30 s from a clean build tree. Checked:
- the study builds, its harness runs to the end on the M4F and reports pass;
- the study's "qr" is the runtime planner's solve: on every successful step of the six
  C planner runs on the M4F (float build of the runtime), ss_qr on that step's A, b,
  lambda and epsilon returns the step's qdot bit for bit;
- every candidate's float error (against the host double run of the same C candidate) is
  finite on every scenario, and the QR candidates' within 1e-3 of full scale (the float
  fitness criterion of target/float_study.py);
- the C candidates in double (the host reference run) agree with target/float_study.py's
  numpy/LAPACK implementations of the same candidates in float64 on the same inputs:
  qr and equil_qr within 1e-12 of full scale (measured on the full study: 1.8e-14),
  cholesky and equil_cholesky (normal equations, error ~ cond(A)^2 u: float_study.py
  measures 2.4e-8 against the exact solve on paper-4.3) within 1e-7 (measured 9.6e-9);
  no double candidate fails.
Skipped when the ARM toolchain or QEMU is missing.
"""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / "target"
# its own build folder (libraries included): no make racing test_target.py's in build/target
BUILD = ROOT / "build" / "solve-study-test"
STUDY = BUILD / "solve_study"
TOOLS = ("arm-none-eabi-gcc", "arm-none-eabi-objdump", "arm-none-eabi-nm", "qemu-system-arm", "make", "gcc")
CANDIDATES = ("cholesky", "equil_cholesky", "qr", "equil_qr")

pytestmark = pytest.mark.skipif(any(shutil.which(t) is None for t in TOOLS),
                                reason="needs the ARM toolchain and QEMU (" + ", ".join(TOOLS) + ")")


@pytest.fixture(scope="module")
def result() -> dict:
    cmd = ["make", "-C", str(TARGET), "-j2", f"PY={sys.executable}", "solve-study-run", "SS_TARGETS=m4",
           f"B={BUILD}", "SS_EVERY=100", "SS_EVERY_SING=20"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} exited {r.returncode}\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")
    m = re.search(r"^RESULT (\{.*\})$", (STUDY / "m4" / "result.txt").read_text(), re.M)
    assert m, "the M4 harness printed no RESULT line"
    return json.loads(m.group(1))


def test_study_runs_on_the_m4(result):
    assert result["precision"] == "float" and result["measured"] is True
    assert [c["name"] for c in result["candidates"]] == list(CANDIDATES)
    assert result["pass"] is True
    for c in result["candidates"]:
        assert c["instructions"]["count"] > 0 and c["instructions"]["mean"] > 0
        assert 0 < c["stack_painted_bytes"] < 8192


def test_qr_is_the_planner_solve_bit_for_bit(result):
    b = result["bitexact"]
    assert b["checked"] >= 6 * 1000, b      # six runs of 2000 steps (all complete in float)
    assert b["mismatch"] == 0, b


def test_float_errors_finite(result):
    for c in result["candidates"]:
        for s in c["scenarios"]:
            assert s["compared"] > 0, (c["name"], s)
            assert math.isfinite(s["err"]), (c["name"], s)
            if c["name"].endswith("qr"):
                assert s["err"] <= 1e-3 and s["fail"] == 0, (c["name"], s)


def _samples(path: Path):
    rows = re.findall(r"^\s*\{(\d+), (\d+), (\d+), (\S+), (\S+), \{([^}]*)\}, \{([^}]*)\}\},$",
                      path.read_text(), re.M)
    m = int(re.search(r"#define SS_M (\d+)", path.read_text()).group(1))
    for s, k, sing, lam, eps, A, b in rows:
        yield (int(s), float.fromhex(lam), np.array([float.fromhex(x) for x in A.split(", ")]).reshape(m, -1, order="F"),
               np.array([float.fromhex(x) for x in b.split(", ")]))


def _reference(path: Path):
    for line in path.read_text().splitlines():
        cands = re.findall(r"\{(-?\d+), \{([^}]*)\}\}", line)
        if cands:
            yield [(int(st), np.array([float.fromhex(x) for x in q.split(", ")])) for st, q in cands]


def test_c_candidates_match_numpy_in_double(result):
    sys.path.insert(0, str(TARGET))
    from float_study import candidate_solve

    samples = list(_samples(STUDY / "samples.h"))
    ref = list(_reference(STUDY / "ss_reference.h"))
    assert len(samples) == len(ref) == result["samples"] > 100
    tol = {"cholesky": 1e-7, "equil_cholesky": 1e-7, "qr": 1e-12, "equil_qr": 1e-12}
    for ci, cand in enumerate(CANDIDATES):
        per_scen: dict[int, list] = {}
        for (s, lam, A, b), r in zip(samples, ref):
            st, qc = r[ci]
            assert st == 0, (cand, s)
            qn = candidate_solve(cand, A, b, lam, np.float64)
            assert qn is not None
            per_scen.setdefault(s, []).append((qc, qn))
        for s, pairs in per_scen.items():
            scale = max(np.abs(qn).max() for _, qn in pairs)
            err = max(np.abs(qc - qn).max() for qc, qn in pairs) / scale
            assert err <= tol[cand], (cand, s, err)
