"""A user copies generated/<robot>/ and runtime_c/ into a firmware tree and builds with the
shipped Makefile fragment or CMake file: both builds run the planner and agree with the
Python reference planner."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from symgen.planning.backends import run as run_backend
from symgen.planning.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
# The firmware build uses the same compiler flags as the ctypes bridge (-O2, no FMA
# contraction), so it reproduces the Python reference to the last bit; allow a few ulps.
TOL = 1e-12

MAIN_C = r"""
#include <stdio.h>
#include "xu2008_model.h"
#include "symgen_planner.h"
#include "scenario.h"

int main(void)
{
    static symgen_planner_t planner;
    symgen_step_info_t info;
    symgen_config_t cfg = SCENARIO_CONFIG;
    const symgen_real theta0[XU2008_N] = SCENARIO_THETA0;
    const symgen_real quat0[4] = SCENARIO_QUAT0;
    symgen_real theta[XU2008_N], quat[4];
    int32_t k = 0;
    int i;
    symgen_status_t st = symgen_planner_init(&planner, &xu2008_model, &cfg, theta0, quat0);
    if (st != SYMGEN_OK) { printf("init %d\n", (int)st); return 2; }
    while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) { }
    if (st != SYMGEN_ERR_DONE) { printf("step %d\n", (int)st); return 3; }
    (void)symgen_planner_get_state(&planner, theta, quat, &k);
    printf("%d", (int)k);
    for (i = 0; i < XU2008_N; ++i) printf(" %.17g", theta[i]);
    for (i = 0; i < 4; ++i) printf(" %.17g", quat[i]);
    printf("\n");
    return 0;
}
"""

FIRMWARE_MK = """
include lib/xu2008/xu2008.mk
CFLAGS = -std=c99 -O2 -ffp-contract=off -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror $(XU2008_CFLAGS) -I.
firmware: main.c $(XU2008_SRC) $(SYMGEN_RUNTIME_SRC)
\t$(CC) $(CFLAGS) $^ -o $@ -lm
"""

CMAKE = """
cmake_minimum_required(VERSION 3.13)
project(firmware C)
set(CMAKE_C_FLAGS "${CMAKE_C_FLAGS} -O2 -ffp-contract=off")
add_subdirectory(lib/xu2008)
add_executable(firmware main.c)
target_include_directories(firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(firmware PRIVATE xu2008_model)
"""


def _c_array(values) -> str:
    return "{" + ", ".join(f"{float(v):.17g}" for v in np.ravel(values, order="F")) + "}"


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("paper-4.1")


def _firmware_tree(tmp: Path, sc, runtime_dir: str | None) -> Path:
    """lib/xu2008 (the generated folder) and the runtime, as a user would lay them out."""
    fw = tmp / "fw"
    shutil.copytree(ROOT / "generated" / "xu2008", fw / "lib" / "xu2008")
    shutil.copytree(ROOT / "runtime_c", fw / (runtime_dir or "runtime_c"),
                    ignore=shutil.ignore_patterns("tests", "build"))
    damping = {"constant": "SYMGEN_DAMPING_CONSTANT", "adaptive": "SYMGEN_DAMPING_ADAPTIVE",
               "none": "SYMGEN_DAMPING_NONE"}[sc.damping]
    integ = {"euler": "SYMGEN_INTEGRATOR_EULER", "rk4": "SYMGEN_INTEGRATOR_RK4"}[sc.integrator]
    cfg = (f"{{ {sc.mode}, {damping}, {integ}, {sc.dt!r}, {sc.t_f!r}, {sc.t_s!r}, {sc.lam or 0.0!r}, "
           f"{sc.epsilon!r}, {sc.lambda_max or 0.0!r}, {sc.feedback_gain!r}, {_c_array(sc.p_target)}, "
           f"{_c_array(np.asarray(sc.R_target))}, {_c_array(sc.quat_target)} }}")
    (fw / "scenario.h").write_text(
        f"#define SCENARIO_CONFIG {cfg}\n#define SCENARIO_THETA0 {_c_array(sc.theta0)}\n"
        f"#define SCENARIO_QUAT0 {_c_array(sc.quat0)}\n")
    (fw / "main.c").write_text(MAIN_C)
    return fw


def _check_output(out: str, sc):
    ref = run_backend(sc, "python")
    vals = out.split()
    assert int(vals[0]) == sc.steps
    theta = np.array([float(v) for v in vals[1:7]])
    quat = np.array([float(v) for v in vals[7:11]])
    assert np.abs(theta - ref["theta"][-1]).max() <= TOL
    assert np.abs(quat - ref["quat"][-1]).max() <= TOL


def test_makefile_fragment_builds_and_runs(tmp_path, scenario):
    fw = _firmware_tree(tmp_path, scenario, "symgen_runtime")
    (fw / "Makefile").write_text(FIRMWARE_MK)
    r = subprocess.run(["make", "-s", "SYMGEN_RUNTIME_DIR=symgen_runtime", "firmware"], cwd=fw,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    run = subprocess.run([str(fw / "firmware")], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    _check_output(run.stdout, scenario)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_file_builds_and_runs(tmp_path, scenario):
    # the default layout of the CMake file: runtime_c two levels above the generated folder
    fw = _firmware_tree(tmp_path, scenario, None)
    (fw / "CMakeLists.txt").write_text(CMAKE)
    build = fw / "build"
    cfg = subprocess.run(["cmake", "-S", str(fw), "-B", str(build),
                          "-DCMAKE_BUILD_TYPE=Release"], capture_output=True, text=True)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    b = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert b.returncode == 0, b.stdout + b.stderr
    run = subprocess.run([str(build / "firmware")], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    _check_output(run.stdout, scenario)
