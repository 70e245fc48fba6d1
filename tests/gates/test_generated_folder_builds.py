"""The generated folder in a firmware tree outside the repository (issue 14, "Embeddable").

`symgen generate --with-runtime` writes a folder that builds on its own: a temporary
firmware tree holding only what symgen wrote (the generated folder with its runtime copy,
the `symgen export-config` header) plus a main.c, built with the generated xu2008.mk and
with the generated CMakeLists.txt, without SYMGEN_RUNTIME_DIR. The firmware's final state
equals `symgen plan --backend c`'s run log (same flags as the binding: -O2, no FMA
contraction; compared within 1e-12 in double, 1e-5 in float, a few ulps either way since
the code is the same). Also: the README's layout (the generated folder and runtime_c/ side
by side) builds with plain `make`, and a folder without any runtime fails with one line
saying what to do.
"""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from symgen import runlog
from symgen.cbind.build import RUNTIME_DIR
from symgen.cli import main

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(shutil.which("cc") is None or shutil.which("make") is None,
                                reason="needs a C compiler and make")
TOL = {"double": 1e-12, "float": 1e-5}
SCENARIO = "paper-4.1"

MAIN_C = r"""
#include <stdio.h>
#include "cfg.h"
int main(void) {
    static symgen_planner_t planner;
    static const symgen_config_t config = PAPER_4_1_CONFIG_INIT;
    symgen_real theta0[PAPER_4_1_N] = PAPER_4_1_THETA0_INIT, quat0[4] = PAPER_4_1_QUAT0_INIT;
    symgen_real theta[SYMGEN_MAX_N], quat[4];
    symgen_step_info_t info;
    int32_t k = 0;
    int i;
    symgen_status_t st = symgen_planner_init(&planner, &xu2008_model, &config, theta0, quat0);
    if (st != SYMGEN_OK) { printf("init %s\n", symgen_status_name(st)); return 1; }
    while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) { }
    if (st != SYMGEN_ERR_DONE) { printf("stop %s\n", symgen_status_name(st)); return 1; }
    if (symgen_planner_get_state(&planner, theta, quat, &k) != SYMGEN_OK) return 1;
    printf("%ld", (long)k);
    for (i = 0; i < PAPER_4_1_N; i++) printf(" %a", (double)theta[i]);
    for (i = 0; i < 4; i++) printf(" %a", (double)quat[i]);
    printf("\n");
    return 0;
}
"""

FIRMWARE_MK = """\
include {lib}/xu2008.mk
CFLAGS = -std=c99 -O2 -ffp-contract=off -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror $(XU2008_CFLAGS) -I.
firmware: main.c $(XU2008_SRC) $(SYMGEN_RUNTIME_SRC)
\t$(CC) $(CFLAGS) $^ -o $@ -lm
runtime-dir:
\t@echo $(SYMGEN_RUNTIME_DIR)
"""

CMAKE = """\
cmake_minimum_required(VERSION 3.13)
project(firmware C)
set(CMAKE_C_FLAGS "${CMAKE_C_FLAGS} -O2 -ffp-contract=off")
add_subdirectory(lib/xu2008)
add_executable(firmware main.c)
target_include_directories(firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firmware PRIVATE xu2008_model)
"""


def _run(cmd, cwd, **kw):
    return subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True, timeout=600, **kw)


def _firmware_tree(tmp_path: Path, precision: str, with_runtime=True, lib="lib/xu2008") -> Path:
    """tmp_path/fw: only what symgen writes (the generated folder, the export-config header) and main.c."""
    fw = tmp_path / "fw"
    args = ["generate", "xu2008", "--out", str(fw / lib), "--precision", precision]
    assert main(args + (["--with-runtime"] if with_runtime else [])) == 0
    assert main(["export-config", "--scenario", SCENARIO, "--out", str(fw / "cfg.h"), "--precision", precision]) == 0
    (fw / "main.c").write_text(MAIN_C)
    return fw


def _plan_state(tmp_path: Path, precision: str) -> np.ndarray:
    out = tmp_path / "plan"
    assert main(["plan", "--scenario", SCENARIO, "--backend", "c", "--precision", precision, "--out", str(out),
                 "--no-figures"]) == 0
    log = runlog.load(out / runlog.FILENAME)
    return np.concatenate([[len(log.theta) - 1], log.theta[-1], log.quat[-1]])


def _firmware_state(exe: Path, cwd: Path) -> np.ndarray:
    r = _run([exe], cwd)
    assert r.returncode == 0, r.stdout + r.stderr
    return np.array([float.fromhex(v) if "0x" in v else float(v) for v in r.stdout.split()])


def _check(got: np.ndarray, want: np.ndarray, precision: str):
    assert got.shape == want.shape and got[0] == want[0] > 100      # the same number of steps
    assert np.abs(got[1:] - want[1:]).max() <= TOL[precision], np.abs(got[1:] - want[1:]).max()


def _only_symgen_and_main(fw: Path, lib: str = "lib/xu2008"):
    files = {p.relative_to(fw).as_posix() for p in fw.rglob("*") if p.is_file()}
    assert {f for f in files if not f.startswith(lib + "/")} == {"cfg.h", "main.c"}
    assert any(f.startswith(f"{lib}/symgen_runtime/src/") for f in files)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_self_contained_folder_builds_with_make(tmp_path, precision):
    fw = _firmware_tree(tmp_path, precision)
    _only_symgen_and_main(fw)
    (fw / "Makefile").write_text(FIRMWARE_MK.format(lib="lib/xu2008"))
    where = _run(["make", "-s", "runtime-dir"], fw)
    assert where.stdout.strip() == "lib/xu2008/symgen_runtime", where.stdout + where.stderr
    b = _run(["make", "-s", "firmware"], fw)
    assert b.returncode == 0, b.stdout + b.stderr
    _check(_firmware_state(fw / "firmware", fw), _plan_state(tmp_path, precision), precision)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_self_contained_folder_builds_with_cmake(tmp_path):
    fw = _firmware_tree(tmp_path, "double")
    _only_symgen_and_main(fw)
    (fw / "CMakeLists.txt").write_text(CMAKE)
    build = tmp_path / "build"
    cfg = _run(["cmake", "-S", fw, "-B", build], tmp_path)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    cache = (build / "CMakeCache.txt").read_text()
    assert f"SYMGEN_RUNTIME_DIR:PATH={fw / 'lib' / 'xu2008' / 'symgen_runtime'}" in cache
    b = _run(["cmake", "--build", build], tmp_path)
    assert b.returncode == 0, b.stdout + b.stderr
    _check(_firmware_state(build / "firmware", tmp_path), _plan_state(tmp_path, "double"), "double")


def test_readme_layout_side_by_side_builds_with_plain_make(tmp_path):
    """The README's layout: fw/xu2008 (generated without the copy) beside fw/runtime_c."""
    fw = _firmware_tree(tmp_path, "double", with_runtime=False, lib="xu2008")
    shutil.copytree(RUNTIME_DIR, fw / "runtime_c", ignore=shutil.ignore_patterns("tests", "build", "*.py"))
    (fw / "Makefile").write_text(FIRMWARE_MK.format(lib="xu2008"))
    assert _run(["make", "-s", "runtime-dir"], fw).stdout.strip() == "xu2008/../runtime_c"
    b = _run(["make", "-s", "firmware"], fw)
    assert b.returncode == 0, b.stdout + b.stderr
    _check(_firmware_state(fw / "firmware", fw), _plan_state(tmp_path, "double"), "double")


def test_no_runtime_anywhere_is_one_line_saying_what_to_do(tmp_path):
    fw = _firmware_tree(tmp_path, "double", with_runtime=False)
    (fw / "Makefile").write_text(FIRMWARE_MK.format(lib="lib/xu2008"))
    b = _run(["make", "-s", "firmware"], fw)
    assert b.returncode != 0
    (line,) = [ln for ln in b.stderr.splitlines() if ln.strip()]
    assert "xu2008.mk" in line and "no symgen runtime" in line and "--with-runtime" in line, line
    assert not (fw / "firmware").exists()
    if shutil.which("cmake") is not None:
        (fw / "CMakeLists.txt").write_text(CMAKE)
        cfg = _run(["cmake", "-S", fw, "-B", tmp_path / "build"], tmp_path)
        assert cfg.returncode != 0 and "no symgen runtime" in cfg.stderr and "--with-runtime" in cfg.stderr


FIRMWARE_CXX_MK = """\
include {lib}/xu2008.mk
CFLAGS = -std=c99 -O2 -ffp-contract=off -Wall -Wextra -Werror $(XU2008_CFLAGS) -I.
CXXFLAGS = -std=c++20 -O2 -ffp-contract=off -Wall -Wextra -Werror $(XU2008_CFLAGS) -I.
OBJ = $(patsubst %.c,%.o,$(XU2008_SRC) $(SYMGEN_RUNTIME_SRC))
firmware: main.o $(OBJ)
\t$(CXX) $^ -o $@ -lm
main.o: main.cpp
\t$(CXX) $(CXXFLAGS) -c $< -o $@
%.o: %.c
\t$(CC) $(CFLAGS) -c $< -o $@
"""


@pytest.mark.skipif(shutil.which("c++") is None, reason="needs a C++ compiler")
def test_cxx_firmware_links_the_c_runtime(tmp_path):
    """C++ firmware: symgen.h and <robot>_model.h declare C linkage (extern "C"), so a C++
    main links against the runtime and model compiled as C (an audit's g++ build failed with
    undefined references to the mangled names). The export-config header's designated
    initializers need C++20 (docs/output.md)."""
    fw = _firmware_tree(tmp_path, "double")
    (fw / "main.c").rename(fw / "main.cpp")
    (fw / "Makefile").write_text(FIRMWARE_CXX_MK.format(lib="lib/xu2008"))
    b = _run(["make", "-s", "firmware", "CXX=c++", "CC=cc"], fw)
    assert b.returncode == 0, b.stdout + b.stderr
    _check(_firmware_state(fw / "firmware", fw), _plan_state(tmp_path, "double"), "double")
