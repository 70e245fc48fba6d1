"""The straight-line DLS kernels `symgen generate` writes for each robot (<robot>_dls.c,
symgen/codegen/dls_kernels.py) compute the runtime's loop kernels (runtime_c/src/
symgen_linalg.c: symgen_k_qr_loops, symgen_k_qr_apply_loops) bit for bit, so a planner's
results do not depend on whether a model brings them.

tests/runtime/dls_kernels_check.c runs every kernel of one generated folder and the loops on
200 task matrices each (random, rows scaled over 12 orders of magnitude, nearly dependent and
repeated rows, a zero row, an overflowing row norm; lambda = 0 and three lambda > 0) and
compares statuses, factors and applies with memcmp. Robots: random serial arms with n = 3
(m = 6 > n: the least-squares factor, which fails at lambda = 0 as the loops do) and n = 7,
and a random tree with several end effectors (kernels asked for m = 6, 9, 12; m = 12 is
above the default size cap), each in double and float,
compiled with the project's warning flags.

Also: which m a robot's folder holds (the task table's modes its end effectors can run,
within the size cap) and that its build files list the kernels' file.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from symgen.cbind.build import RUNTIME_DIR, runtime_sources
from symgen.codegen import dls_kernels, generator
from symgen.random_robot import random_robot_file, random_tree_file

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CHECK = HERE / "dls_kernels_check.c"
CC = shutil.which("cc") or shutil.which("gcc")
WARN = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow", "-Wdouble-promotion", "-Werror"]

pytestmark = pytest.mark.skipif(CC is None, reason="needs a C compiler")

ROBOTS = {
    "arm3": lambda: random_robot_file(3, 11),
    "arm7": lambda: random_robot_file(7, 12),
    "tree": lambda: random_tree_file(6, 3),
}


DLS = {"tree": "6,9,12"}   # --dls-kernels (default auto)


def _folder(robot, precision: str, out: Path, dls=None) -> dict:
    generator.write_folder(generator.generate(robot, precision, (), dls), out)
    return json.loads((out / "manifest.json").read_text())


def _run_check(robot, precision: str, tmp: Path, dls=None) -> tuple[dict, str]:
    gen = tmp / f"{robot.name}_{precision}"
    man = _folder(robot, precision, gen, dls)
    defines = [f"-D{k}={v}" for k, v in man.get("runtime_defines", {}).items()]
    if precision == "float":
        defines.append("-DSYMGEN_USE_FLOAT")
    exe = tmp / f"check_{robot.name}_{precision}"
    cmd = [CC, *WARN, "-O2", "-ffp-contract=off", *defines, f"-DMODEL={robot.name}_model",
           f"-I{RUNTIME_DIR / 'include'}", f"-I{RUNTIME_DIR / 'src'}", f"-I{gen}",
           str(CHECK), *map(str, sorted(gen.glob("*.c"))), *map(str, runtime_sources()), "-o", str(exe), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    return man, out.stdout


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("which", sorted(ROBOTS))
def test_kernels_equal_the_loops_bit_for_bit(which, precision, tmp_path):
    robot = ROBOTS[which]()
    man, out = _run_check(robot, precision, tmp_path, DLS.get(which))
    lines = [line.split() for line in out.splitlines() if line.startswith("KERNEL")]
    ms = [int(w[2]) for w in lines]
    assert ms == man["dls_kernels"] and ms, out
    if which in DLS:
        assert ms == [int(x) for x in DLS[which].split(",")]
    assert out.strip().endswith("PASS")
    for w in lines:
        ok, factor, nonfinite = int(w[6]), int(w[8]), int(w[10])
        # every path was taken: factors compared, pivots refused, overflow reported
        assert nonfinite > 0 and factor > 0, out
        assert ok > (0 if robot.n >= int(w[2]) else -1), out
        if robot.n < int(w[2]):
            # m > n: refused at lambda = 0 (a quarter of the 200 cases, less the overflowing
            # ones, which are reported as such first), solved at lambda > 0
            assert ok > 0 and factor >= 40, out


def test_task_dimensions_follow_the_modes_and_the_cap():
    # a serial arm: the paper modes (m = 6) only, within the default SYMGEN_MAX_M = 6
    assert dls_kernels.task_dimensions(6, 1, 6) == [6]
    assert dls_kernels.task_dimensions(16, 1, 6) == [6]
    # two end effectors with room for every mode: 6, 9, 12 and 15 rows, the larger ones only
    # while their code stays within the cap
    assert dls_kernels.task_dimensions(6, 2, 15) == [6, 9]
    assert dls_kernels.task_dimensions(14, 2, 15) == [6]
    # and only what the build holds
    assert dls_kernels.task_dimensions(6, 2, 6) == [6]
    for n in range(1, 17):
        for m in dls_kernels.task_dimensions(n, 2, 15):
            assert dls_kernels.muladds(m, n) <= dls_kernels.MAX_MULADDS
    # the size measure grows with both dimensions
    assert dls_kernels.muladds(6, 7) > dls_kernels.muladds(6, 6) > dls_kernels.muladds(3, 6)
    assert dls_kernels.muladds(9, 6) > dls_kernels.muladds(6, 6)


def test_generated_folder_lists_its_kernels(tmp_path):
    robot = random_robot_file(7, 12)
    man = _folder(robot, "double", tmp_path / "g")
    assert man["dls_kernels"] == [6]
    files = set(man["files"])
    assert f"{robot.name}_dls.c" in files
    mk = (tmp_path / "g" / f"{robot.name}.mk").read_text()
    cmake = (tmp_path / "g" / "CMakeLists.txt").read_text()
    assert f"{robot.name}_dls.c" in mk and f"{robot.name}_dls.c" in cmake
    model_c = (tmp_path / "g" / f"{robot.name}_model.c").read_text()
    assert f"{robot.name}_dls_kernels" in model_c


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "symgen.cli", "generate", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


def test_dls_kernels_option(tmp_path):
    # none: no kernel, the table's end marker only; the folder still builds (the runtime's loops)
    r = _cli("xu2008", "--out", tmp_path / "none", "--dls-kernels", "none")
    assert r.returncode == 0, r.stderr
    man = json.loads((tmp_path / "none" / "manifest.json").read_text())
    assert man["dls_kernels"] == []
    assert "XU2008_N_DLS 0" in (tmp_path / "none" / "xu2008_model.h").read_text()
    # explicit m values: any mode's task dimension for the robot's end effectors
    r = _cli("xu2008", "--out", tmp_path / "nine", "--dls-kernels", "9, 6")
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "nine" / "manifest.json").read_text())["dls_kernels"] == [6, 9]
    # a bad value: one line naming the option and the valid values, nothing written
    for bad in ("12", "x", "6,,7", ",", "6.0"):
        out = tmp_path / f"bad{abs(hash(bad))}"
        r = _cli("xu2008", "--out", out, "--dls-kernels", bad)
        assert r.returncode != 0 and not out.exists(), (bad, r.stdout, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "--dls-kernels" in lines[0] and "Traceback" not in r.stderr, (bad, r.stderr)
    assert "6, 9" in _cli("xu2008", "--out", tmp_path / "b", "--dls-kernels", "12").stderr


def test_planner_runs_alike_with_and_without_kernels(tmp_path):
    """The planner through the C library (symgen.cbind, the package's builder) along paper
    scenarios: bit for bit the same run log with the paper robot's generated kernels and
    with --dls-kernels none (the runtime's loops): constant damping, adaptive damping, and
    adaptive damping through the singular region (lambda > 0 there)."""
    import numpy as np

    import symgen
    from symgen.cbind.build import build_library
    from symgen.cbind.planner import run
    from symgen.planning.backends import c_config
    from symgen.planning.scenario import load_scenario

    robot = symgen.load_robot("xu2008")
    libs = {}
    for spec in ("none", "auto"):
        gen = tmp_path / spec
        generator.write_folder(generator.generate(robot, "double", (), spec), gen)
        libs[spec] = build_library(gen, cache_dir=tmp_path / "cache")
    for name in ("paper-4.1", "paper-4.3", "singular-4.5-absolute"):
        sc = load_scenario(name)
        a, b = (run(libs[s], "xu2008_model", c_config(sc), sc.theta0, sc.quat0) for s in ("none", "auto"))
        assert a.keys() == b.keys()
        for key in a:
            assert np.array_equal(np.asarray(a[key]), np.asarray(b[key])), (name, key)
