"""The dual-arm robot (symgen/robots/dualarm.toml: n = 14 joints, k = 2 end effectors) on
the Cortex-M targets under QEMU, as the xu2008 target builds (issue 11 point 6):
target/dualarm.mk generates the model (double for the M7 and the host, float for the M4),
exports every dualarm-* scenario (symgen export-config) and runs
tests/runtime/dualarm_harness.c on the host, the Cortex-M7 (double) and the Cortex-M4
(float), all built with SYMGEN_MAX_N = 16, SYMGEN_MAX_EE = 2, SYMGEN_MAX_M = 15.

Checked:
- the host harness equals the C library the Python tools run (symgen.planning.backends,
  same sources and flags: bit for bit), every case ends with SYMGEN_ERR_DONE after all its
  steps on every target;
- M7 (picolibc's libm) against the host (glibc): final theta within 1e-10 rad, quat within
  1e-12 (libm's last-bit differences carried through the run; measured 3.2e-14 rad and
  3.4e-16 in the least-squares mode 9, whose cond(M_c) reaches 2.2e7);
- M4 (float) against the host double run: final theta within 1e-3 rad, quat within 1e-5
  (float rounding carried through 2000 steps; measured 1.05e-4 rad in mode 9, 5.3e-6 in
  mode 7, 7.5e-7 in mode 8);
- the worst-case stack of symgen_planner_step and symgen_planner_init is bounded (no
  unknown callee, no recursion: target/stack_usage.py) and, with the struct sizes, printed.
- instructions per symgen_planner_step on each ARM target (QEMU -icount, SysTick
  calibrated on a spin loop, as target/harness.c counts): one INSN line per case, over
  every OK step of it; printed (speed is reported, not asserted).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from symgen.planning import backends
from symgen.planning.scenario import available_scenarios, load_scenario

ROOT = Path(__file__).resolve().parents[2]
TOOLS = ("arm-none-eabi-gcc", "arm-none-eabi-objdump", "arm-none-eabi-size", "qemu-system-arm", "make", "gcc")
CASES = [s for s in available_scenarios() if s.startswith("dualarm-")]
TOL = {"m7": (1e-10, 1e-12), "m4": (1e-3, 1e-5)}   # (theta rad, quat) against the host double run

pytestmark = pytest.mark.skipif(any(shutil.which(t) is None for t in TOOLS),
                                reason="needs the ARM toolchain and QEMU (" + ", ".join(TOOLS) + ")")


def parse(path: Path) -> tuple[dict, dict]:
    """({case: (status, steps, theta, quat)}, the SIZES line as a dict)."""
    cases, sizes = {}, {}
    for line in path.read_text().splitlines():
        w = line.split()
        if w and w[0] == "SIZES":
            sizes = {w[i]: int(w[i + 1]) for i in range(1, len(w) - 1, 2)}
        if w and w[0] == "CASE":
            i, j = w.index("theta"), w.index("quat")
            cases[w[1]] = (int(w[3]), int(w[5]), np.array([float.fromhex(x) for x in w[i + 1:j]]),
                           np.array([float.fromhex(x) for x in w[j + 1:j + 5]]))
    return cases, sizes


@pytest.fixture(scope="module")
def builds(tmp_path_factory):
    b = tmp_path_factory.mktemp("dualarm_target")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    symgen_cmd = f"{sys.executable} -m symgen.cli"
    proc = subprocess.run(["make", "-f", str(ROOT / "target" / "dualarm.mk"), f"B={b}", f"PY={sys.executable}",
                           f"SYMGEN={symgen_cmd}", "all"], cwd=ROOT, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return b


def test_host_harness_is_the_library_the_tools_run(builds):
    host, sizes = parse(builds / "host" / "result.txt")
    assert sorted(host) == sorted(CASES)
    assert (sizes["max_n"], sizes["max_ee"], sizes["max_m"]) == (16, 2, 15)
    for name in CASES:
        sc = load_scenario(name)
        log = backends.run(sc, "c")
        st, k, theta, quat = host[name]
        assert st == -10 and k == sc.steps, (name, st, k)
        np.testing.assert_array_equal(theta, log["theta"][-1], err_msg=name)
        np.testing.assert_array_equal(quat, log["quat"][-1], err_msg=name)


@pytest.mark.parametrize("target", ["m7", "m4"])
def test_target_agrees_with_host(builds, target):
    host, _ = parse(builds / "host" / "result.txt")
    res, sizes = parse(builds / target / "result.txt")
    assert sizes["real"] == (4 if target == "m4" else 8)
    assert (sizes["max_n"], sizes["max_ee"], sizes["max_m"]) == (16, 2, 15)
    assert sorted(res) == sorted(CASES)
    t_tol, q_tol = TOL[target]
    worst = {}
    for name in CASES:
        st, k, theta, quat = res[name]
        assert st == -10 and k == host[name][1], (target, name, st, k)
        worst[name] = (float(np.abs(theta - host[name][2]).max()), float(np.abs(quat - host[name][3]).max()))
        assert worst[name][0] <= t_tol and worst[name][1] <= q_tol, (target, name, worst[name])
    insn = {}
    for line in (builds / target / "result.txt").read_text().splitlines():
        w = line.split()
        if w and w[0] == "INSN":
            insn[w[1]] = dict(zip(w[2::2], map(float, w[3::2])))
    assert sorted(insn) == sorted(CASES)
    for name in CASES:
        d = insn[name]
        assert d["steps"] == res[name][1] and 0 < d["min"] <= d["mean"] <= d["max"], (target, name, d)
    print(f"\n{target}: instructions per step (mean, min, max): "
          + "; ".join(f"{nm} {d['mean']:,.0f} ({d['min']:,.0f}..{d['max']:,.0f})" for nm, d in sorted(insn.items())))
    stack = json.loads((builds / target / "stack.json").read_text())
    step, init = stack["step"]["symgen_planner_step"], stack["init"]["symgen_planner_init"]
    for what in (step, init):
        assert not what["unknown"] and not what["problems"], what
    print(f"\n{target}: sizeof planner {sizes['planner']} B, config {sizes['config']} B, step_info "
          f"{sizes['step_info']} B, terms {sizes['terms']} B; worst-case stack step {step['bytes']} B, "
          f"init {init['bytes']} B; final-state differences from the host double run {worst}")
