"""Embedded targets (issue 4): cross-compiled planner on Cortex-M4F (float) and Cortex-M7
(double) under QEMU, compared with host double reference vectors; budgets on instructions,
stack and code size; the measurement tools themselves.

Everything is built by target/Makefile into build/target*/ (one `make -C target` run for the
whole module, about a minute on 2 cores); the toolchain is installed on first use by
tools/ensure-apt.sh. Results: target/measured.json (git-ignored) and the test output.
"""
from __future__ import annotations

import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TARGET = ROOT / "target"
ENSURE_APT = ROOT / "tools" / "ensure-apt.sh"
ARM_PACKAGES = ["gcc-arm-none-eabi", "libnewlib-arm-none-eabi", "picolibc-arm-none-eabi",
                "qemu-system-arm", "valgrind"]
QUANTITIES = ("theta", "quat", "qdot", "b", "Aqdot", "lambda", "sigma", "p_e")
JOBS = str(max(1, min(4, os.cpu_count() or 1)))


def ensure_apt(*packages: str) -> None:
    r = subprocess.run(["sh", str(ENSURE_APT), *packages], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail(f"tools/ensure-apt.sh {' '.join(packages)} failed:\n{r.stdout}\n{r.stderr}")


def run(cmd: list[str], timeout: float = 900, **kw) -> subprocess.CompletedProcess:
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)
    if r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} exited {r.returncode}\n--- stdout\n{r.stdout[-6000:]}\n"
                    f"--- stderr\n{r.stderr[-6000:]}")
    return r


def make_target(*goals: str, timeout: float = 900) -> subprocess.CompletedProcess:
    return run(["make", "-C", str(TARGET), f"-j{JOBS}", f"PY={sys.executable}", *goals],
               timeout=timeout)


@pytest.fixture(scope="module")
def measured() -> dict:
    ensure_apt(*ARM_PACKAGES)
    t0 = time.monotonic()
    make_target("measure")
    print(f"\nmake -C target measure: {time.monotonic() - t0:.1f} s")
    return json.loads((TARGET / "measured.json").read_text())


# ---------------------------------------------------------------- tools

def test_ensure_apt_is_idempotent():
    """With everything installed the script does nothing: no apt-get, no output, fast."""
    ensure_apt("coreutils")
    t0 = time.monotonic()
    r = subprocess.run(["sh", str(ENSURE_APT), "coreutils", "dpkg"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""
    assert time.monotonic() - t0 < 5


def _ci(tmp: Path, name: str, nodes: dict[str, int], edges: list[tuple[str, str]],
        kind: str = "static") -> Path:
    lines = [f'graph: {{ title: "{name}"']
    for n, b in nodes.items():
        lines.append(f'node: {{ title: "{n}" label: "{n}\\n{name}:1:1\\n{b} bytes ({kind})" }}')
    for a, b in edges:
        lines.append(f'edge: {{ sourcename: "{a}" targetname: "{b}" }}')
    lines.append("}")
    p = tmp / f"{name}.ci"
    p.write_text("\n".join(lines) + "\n")
    return p


def test_stack_usage_walker(tmp_path):
    """target/stack_usage.py: frames add along the deepest path, indirect calls resolve to
    --indirect, a static function is found by its file-qualified title, cycles and dynamic
    frames are problems, calls to unknown functions are reported."""
    sys.path.insert(0, str(TARGET))
    import stack_usage
    a = _ci(tmp_path, "a.c", {"root": 100, "a.c:helper": 40, "leaf": 8},
            [("root", "a.c:helper"), ("root", "__indirect_call"), ("a.c:helper", "leaf"),
             ("leaf", "memcpy")])
    b = _ci(tmp_path, "b.c", {"model": 300, "deep": 20}, [("model", "deep")])
    g = stack_usage.Graph()
    g.load_ci(a)
    g.load_ci(b)
    depth, path, unknown, problems = stack_usage.worst(g, "root", ["model"], None)
    assert depth == 100 + 300 + 20 and path[1].startswith("model") and not problems
    assert unknown == ["memcpy"]
    depth, _, _, _ = stack_usage.worst(g, "root", [], None)
    assert depth == 100 + 40 + 8
    c = _ci(tmp_path, "c.c", {"x": 1, "y": 2}, [("x", "y"), ("y", "x")])
    g2 = stack_usage.Graph()
    g2.load_ci(c)
    assert stack_usage.worst(g2, "x", [], None)[3]  # recursion
    d = _ci(tmp_path, "d.c", {"v": 16}, [], kind="dynamic")
    g3 = stack_usage.Graph()
    g3.load_ci(d)
    assert stack_usage.worst(g3, "v", [], None)[3]  # dynamic frame


ACCURACY_C = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
static double ulps(double a, double b) {
    if (a == b || (a != a && b != b)) return 0.0;
    return fabs(a - b) / (nextafter(fabs(b), INFINITY) - fabs(b));
}
int main(void) {
    void *h = dlopen("libm.so.6", RTLD_NOW);
    double (*gs)(double) = (double (*)(double))dlsym(h, "sin");
    double (*gc)(double) = (double (*)(double))dlsym(h, "cos");
    double (*ga)(double, double) = (double (*)(double, double))dlsym(h, "atan2");
    double (*gh)(double, double) = (double (*)(double, double))dlsym(h, "hypot");
    double w[4] = {0, 0, 0, 0};
    unsigned long s = 12345;
    int i;
    for (i = 0; i < 1000000; ++i) {
        double x, y, e;
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        x = ((double)(s >> 11) / 9007199254740992.0 * 2 - 1) * (i % 3 == 0 ? 1e5 : i % 3 == 1 ? 30 : 1);
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        y = ((double)(s >> 11) / 9007199254740992.0 * 2 - 1) * (i % 2 ? 1e-3 : 10);
        e = ulps(sin(x), gs(x)); if (e > w[0]) w[0] = e;
        e = ulps(cos(x), gc(x)); if (e > w[1]) w[1] = e;
        e = ulps(atan2(y, x), ga(y, x)); if (e > w[2]) w[2] = e;
        e = ulps(hypot(y, x), gh(y, x)); if (e > w[3]) w[3] = e;
    }
    printf("%g %g %g %g\n", w[0], w[1], w[2], w[3]);
    printf("%d %d %.17g %.17g %g\n", sin(INFINITY) != sin(INFINITY), cos(NAN) != cos(NAN),
           atan2(0.0, -1.0), atan2(-1.0, 0.0), hypot(INFINITY, NAN));
    return 0;
}
"""


def test_portable_libm_accuracy(tmp_path):
    """target/portable_libm.c (linked by the host reference and the M7 check build) is within
    a few ulp of glibc on |x| < 1e5 and follows C99 for NaN / Inf / signed zeros."""
    src = tmp_path / "acc.c"
    src.write_text(ACCURACY_C)
    exe = tmp_path / "acc"
    run(["gcc", "-O2", "-std=gnu99", "-ffp-contract=off", str(src), str(TARGET / "portable_libm.c"),
         "-ldl", "-lm", "-o", str(exe)])
    out = run([str(exe)]).stdout.split("\n")
    ws, wc, wa, wh = map(float, out[0].split())
    assert ws <= 4 and wc <= 4 and wa <= 8 and wh <= 4, out[0]
    nan_s, nan_c, pi, mpio2, hyp = out[1].split()
    assert nan_s == "1" and nan_c == "1" and float(pi) == pytest.approx(math.pi)
    assert float(mpio2) == pytest.approx(-math.pi / 2) and hyp == "inf"


# ---------------------------------------------------------------- on target

def _check_accuracy(rows: list[dict], label: str, *, require_all_fit: bool) -> None:
    for s in rows:
        if require_all_fit:
            assert s["fit"], f"{label} {s['name']}: not fit for this precision"
        if not s["fit"]:
            continue
        for part in ("traj", "reseed"):
            r = s[part]
            assert r["status_mismatch"] == 0, f"{label} {s['name']} {part}: statuses differ from step {r['first_mismatch']}"
            assert r["singular_mismatch"] == 0, f"{label} {s['name']} {part}: singular-region flags differ"
            for q in QUANTITIES:
                assert r[q] <= s["tolerance"], f"{label} {s['name']} {part} {q}: {r[q]:.3e} > {s['tolerance']:.1e}"


def test_m7_double_matches_host_reference(measured):
    """M7 double (portable libm on both sides) equals the host double run to 1e-12 relative
    (full scale) in every quantity of every step of the five paper scenarios."""
    m7 = measured["m7"]
    assert m7["pass"] and m7["libm"] == "portable"
    _check_accuracy(m7["accuracy"], "m7", require_all_fit=True)
    for s in m7["accuracy"]:
        assert s["tolerance"] == 1e-12
        worst = max(s[p][q] for p in ("traj", "reseed") for q in QUANTITIES)
        print(f"m7 {s['name']}: {s['traj']['rows']} steps, worst relative error {worst:.2e}")
    assert sum(s["traj"]["rows"] for s in m7["accuracy"]) > 6000


def test_m7_double_native_libm_within_conditioning_bound(measured):
    """With picolibc's own libm (1-ulp differences from glibc), the M7 run still agrees
    within 4 cond(M_c) 2^-53 and takes the same status at every step."""
    m7 = measured["m7"]
    assert m7.get("pass_native_libm") is True
    _check_accuracy(m7["accuracy_native_libm"], "m7 native libm", require_all_fit=True)


def test_m4_float_within_justified_tolerance(measured):
    """M4 float vs the host double: every paper scenario within 16 cond_s 2^-24 (cond_s of
    the row-equilibrated [A, lambda I]; the QR solve is column-wise backward stable), the
    same status at every step, and (issue 12) joint rates within 1e-3 of full scale and the
    final end-effector position within 1 mm in all five. The final orientation is within
    0.01 deg in 4.1, 4.2, 4.4 and 4.5 (4.5 since the compensated joint update: 0.012 deg
    before). In 4.3 (mode 2: the end-effector orientation is not a task) it measured 0.0089
    deg, and 0.015 deg before a rounding-only change of the DLS kernels: the double planner
    itself, given the scenario's inputs rounded to float, ends 0.014 deg from its own
    unrounded run (target/float_terms_study.py), so no float build can be guaranteed 0.01
    deg there; gated at 0.02 deg so that it cannot grow unnoticed."""
    m4 = measured["m4"]
    assert m4["pass"] and m4["precision"] == "float"
    _check_accuracy(m4["accuracy"], "m4", require_all_fit=True)
    for s in m4["accuracy"]:
        tr = s["traj"]
        print(f"m4 {s['name']}: fit={s['fit']} issue-12 fit={s['fit_issue12']} cond_s={s['cond_s']:.3g} "
              + " ".join(f"{q}={tr[q]:.1e}" for q in QUANTITIES)
              + f" final: {tr['final_pos_mm']:.2g} mm {tr['final_ori_deg']:.2g} deg")
        assert tr["rows"] == len(range(2000)) and tr["status_mismatch"] == 0, s["name"]
        assert tr["qdot"] <= 1e-3 and 0.0 <= tr["final_pos_mm"] <= 1.0, s["name"]
        assert 0.0 <= tr["final_ori_deg"] <= (0.02 if s["name"] == "paper-4.3" else 0.01), s["name"]
    assert {s["name"] for s in m4["accuracy"] if s["fit_issue12"]} >= {"paper-4.1", "paper-4.2", "paper-4.4",
                                                                         "paper-4.5"}


def test_harness_rejects_a_difference():
    """The comparison can fail: every qdot shifted by 1e-11 of full scale fails the M7 run."""
    ensure_apt(*ARM_PACKAGES)
    r = make_target("selftest")
    assert "rejects" in r.stdout


def test_budgets(measured):
    """No measured figure exceeds its budget in target/budgets.json by more than 10%."""
    budgets = json.loads((TARGET / "budgets.json").read_text())
    tol = budgets["tolerance"]
    figures = {}
    for t in ("m4", "m7"):
        e = measured[t]
        figures[t] = {
            "instructions_per_step_mean": e["instructions_per_step"]["mean"],
            "instructions_per_step_max": e["instructions_per_step"]["max"],
            "stack_static_bytes": e["stack_static_bytes"],
            "stack_measured_bytes": e["stack_measured_bytes"],
            "footprint_text": e["size_footprint"]["text"],
            "footprint_data": e["size_footprint"]["data"],
            "footprint_bss": e["size_footprint"]["bss"],
        }
        assert not e["stack_static"]["symgen_planner_step"]["unknown"], "stack walk incomplete"
        assert not e["stack_static"]["symgen_planner_step"]["problems"]
    if platform.machine().lower() in ("x86_64", "amd64"):
        figures["x86"] = {"ir_per_step": measured["x86"]["ir_per_step"]}
    else:   # the host count is budgeted in x86-64 instructions; another ISA's is only shown
        print(f"host ({platform.machine()}) callgrind Ir per step: {measured['x86']['ir_per_step']:,.0f} "
              "(no budget: target/budgets.json's is x86-64's)")
    over = []
    for t, figs in figures.items():
        for k, v in figs.items():
            b = budgets[t][k]
            print(f"{t} {k}: {v:,.0f} (budget {b:,})")
            if v > b * (1 + tol):
                over.append(f"{t} {k} = {v:,.0f} > budget {b:,} + {tol:.0%}")
    for t, aims in budgets["aims"].items():
        for k, a in aims.items():
            v = figures[t][k]
            print(f"aim {t} {k}: {v:,.0f} vs {a:,} ({'met' if v <= a else 'NOT met'})")
    assert not over, "; ".join(over)


def test_counts_are_repeatable(measured):
    """The instruction counts come from -icount and are exact: the calibration is the board
    clock ratio (25 MHz x 2^7 ns = 3.2 ticks per instruction) and the M4 run reproduces."""
    for t in ("m4", "m7"):
        res = (ROOT / "build" / "target" / t / "result.txt").read_text()
        assert '"ticks_per_insn": 3.2000' in res
    first = measured["m4"]["instructions_per_step"]
    ensure_apt(*ARM_PACKAGES)
    elf = ROOT / "build" / "target" / "m4" / "harness.elf"
    r = subprocess.run(["timeout", "300", "qemu-system-arm", "-M", "mps2-an386", "-display", "none",
                        "-monitor", "none", "-serial", "none", "-semihosting-config",
                        "enable=on,target=native", "-icount", "shift=7", "-kernel", str(elf)],
                       capture_output=True, text=True)
    assert r.returncode == 0
    line = next(x for x in r.stderr.splitlines() if x.startswith("RESULT "))
    again = json.loads(line[len("RESULT "):])["instructions"]["step"]
    assert again == first


def test_long_run_quaternion_norm():
    """1,000,000 planner steps in double and in float (host; paths restarted, quaternion
    carried over): | |q| - 1 | <= 1e-12 (float 1e-6) after every step and no NaN/Inf. And the
    longest supported run (issue 12, target/longrun.c): N = 2^22 steps in float,
    SYMGEN_MAX_STEPS - 1 in double; over its last 1,000 steps every step time is within dt / 2
    of k dt, strictly increasing, and the run ends after exactly N steps; in float the limit
    is shown to be real (two steps share a time at k = 2^25)."""
    r = make_target("longrun", timeout=900)
    assert r.stdout.count("1 passed, 0 failed") == 2
    lines = [x for x in r.stdout.splitlines() if x.startswith(("longrun (", "longest run:"))]
    print("\n".join(lines))
    assert any(x.startswith("longrun (double): 1000000 steps") for x in lines)
    assert any(x.startswith("longrun (float): 1000000 steps") for x in lines)
    assert any(x.startswith("longest run: N = 4194304 steps") for x in lines)
    assert any(x.startswith("longest run: N = 1999999999 steps") for x in lines)


def test_no_allocation_or_stdio_in_the_target_libraries(measured):
    """The linked planner libraries (runtime + generated model) for both targets reference
    nothing beyond libm, memcpy/memset and the ARM EABI helpers."""
    for t in ("m4", "m7"):
        lib = ROOT / "build" / "target" / t / "libsymgen_planner.a"
        out = run(["arm-none-eabi-nm", "-A", str(lib)]).stdout
        undefined = {line.split()[-1] for line in out.splitlines() if " U " in line}
        defined = {line.split()[-1] for line in out.splitlines() if line.split()[-2:-1] and line.split()[-2] in "TtDdBbRrWw"}
        external = undefined - defined
        allowed_libm = {"sin", "cos", "sqrt", "atan2", "hypot", "floor", "fabs"}
        allowed = allowed_libm | {f + "f" for f in allowed_libm} | {"memcpy", "memset", "memmove"}
        bad = sorted(s for s in external if s not in allowed and not s.startswith("__aeabi_"))
        assert not bad, f"{t}: unexpected external symbols {bad}"
        assert not external & {"malloc", "calloc", "realloc", "free", "printf", "puts"}
