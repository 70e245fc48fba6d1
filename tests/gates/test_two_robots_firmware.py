"""Several robots in one firmware (docs/firmware-flags.md, "Several robots in one firmware"):
the paper's 6-joint arm, the 14-joint two-arm robot and a random 20-joint arm, each
generated with --with-runtime into the user's lib/, one runtime, one program planning with
the first two (and linking the third), built with the generated Makefile fragments and with
the generated CMake files, in both orders.

Before, the build depended on the order: with CMake the first robot's add_subdirectory
made the runtime with its own sizes (12 joints, 1 end effector), so the second robot's
header stopped the first configure ("dualarm has 14 joints: build the runtime with
-DSYMGEN_MAX_N=14"); with Make each fragment's `SYMGEN_MAX_N ?=` let the first include win
(the two-arm robot's 14 before the 20-joint arm's 20). Now each size is the largest of the
robots', whatever the order."""
from __future__ import annotations

import dataclasses
import shutil
import subprocess
from pathlib import Path

import pytest

from symgen.cli import main as symgen_main
from symgen.random_robot import random_robot, robot_to_toml

MAIN_C = r"""
#include <stdio.h>
#include "xu2008_model.h"
#include "dualarm_model.h"
#include "big_model.h"
#include "symgen_planner.h"
#include "xu.h"
#include "da.h"

static int run(const symgen_model_t *model, const symgen_config_t *cfg, const symgen_real *theta0,
               const symgen_real *quat0, long steps)
{
    static symgen_planner_t planner;
    symgen_step_info_t info;
    long k = 0;
    symgen_status_t st = symgen_planner_init(&planner, model, cfg, theta0, quat0);
    if (st != SYMGEN_OK) { printf("init %d\n", (int)st); return 0; }
    while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) { ++k; }
    if (st != SYMGEN_ERR_DONE || k != steps) { printf("step %d after %ld\n", (int)st, k); return 0; }
    return 1;
}

int main(void)
{
    static const symgen_config_t xu_cfg = XU_CONFIG_INIT;
    static const symgen_config_t da_cfg = DA_CONFIG_INIT;
    const symgen_real xu_theta0[XU_N] = XU_THETA0_INIT, xu_quat0[4] = XU_QUAT0_INIT;
    const symgen_real da_theta0[DA_N] = DA_THETA0_INIT, da_quat0[4] = DA_QUAT0_INIT;
    const int ok = run(&xu2008_model, &xu_cfg, xu_theta0, xu_quat0, XU_STEPS)
                   && run(&dualarm_model, &da_cfg, da_theta0, da_quat0, DA_STEPS);
    printf("%s, big n = %d; SYMGEN_MAX_N=%d SYMGEN_MAX_EE=%d SYMGEN_MAX_M=%d\n", ok ? "both done" : "failed",
           (int)big_model.n, (int)SYMGEN_MAX_N, (int)SYMGEN_MAX_EE, (int)SYMGEN_MAX_M);
    return ok ? 0 : 1;
}
"""

ROOT = Path(__file__).resolve().parents[2]
WARN = "-std=c99 -O2 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror"


def _firmware(tmp: Path) -> Path:
    fw = tmp / "fw"
    big = tmp / "big.toml"
    big.write_text(robot_to_toml(dataclasses.replace(random_robot(20, seed=3), name="big")))
    for robot in ("xu2008", "dualarm", str(big)):
        folder = fw / "lib" / Path(robot).stem
        assert symgen_main(["generate", robot, "--out", str(folder), "--with-runtime"]) == 0
    assert symgen_main(["export-config", "--scenario", "paper-4.1", "--out", str(fw / "xu.h"), "--prefix", "XU"]) == 0
    assert symgen_main(["export-config", "--scenario", "dualarm-dual-pose", "--out", str(fw / "da.h"),
                        "--prefix", "DA"]) == 0
    (fw / "main.c").write_text(MAIN_C)
    return fw


def _ran(exe: Path) -> str:
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout
    return run.stdout.strip()


def _cmake_ran(fw: Path) -> str:
    """Configure (once: the first configure must build) and build fw/, run its firmware."""
    build = fw / "build"
    cfg = subprocess.run(["cmake", "-S", str(fw), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"],
                         capture_output=True, text=True)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    b = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert b.returncode == 0, b.stdout + b.stderr
    return _ran(build / "firmware")


@pytest.fixture(scope="module")
def firmware(tmp_path_factory):
    return _firmware(tmp_path_factory.mktemp("two_robots"))


ORDERS = pytest.mark.parametrize("order", [("xu2008", "dualarm", "big"), ("big", "dualarm", "xu2008"),
                                            ("dualarm", "big", "xu2008")], ids=["small-first", "large-first", "mixed"])
EXPECT = "both done, big n = 20; SYMGEN_MAX_N=20 SYMGEN_MAX_EE=2 SYMGEN_MAX_M=15"


@ORDERS
def test_makefile_fragments_of_two_robots(firmware, tmp_path, order):
    fw = tmp_path / "fw"
    shutil.copytree(firmware, fw)
    includes = "".join(f"include lib/{r}/{r}.mk\n" for r in order)
    flags = " ".join(f"$({r.upper()}_CFLAGS)" for r in order)
    srcs = " ".join(f"$({r.upper()}_SRC)" for r in order)
    (fw / "Makefile").write_text(f"{includes}CFLAGS = {WARN} {flags} -I.\n"
                                 f"firmware: main.c {srcs} $(SYMGEN_RUNTIME_SRC)\n\t$(CC) $(CFLAGS) $^ -o $@ -lm\n")
    r = subprocess.run(["make", "-s", "firmware"], cwd=fw, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert _ran(fw / "firmware") == EXPECT


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
@pytest.mark.parametrize("order", [("xu2008", "dualarm", "big"), ("big", "dualarm", "xu2008")],
                         ids=["small-first", "large-first"])
def test_cmake_files_of_two_robots_on_the_first_configure(firmware, tmp_path, order):
    fw = tmp_path / "fw"
    shutil.copytree(firmware, fw)
    (fw / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.13)\nproject(firmware C)\n"
        + "".join(f"add_subdirectory(lib/{r})\n" for r in order)
        + "add_executable(firmware main.c)\ntarget_include_directories(firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})\n"
        + f"target_link_libraries(firmware PRIVATE {' '.join(f'{r}_model' for r in order)})\n")
    assert _cmake_ran(fw) == EXPECT


MAIN_FLOAT_C = MAIN_C.replace('#include "big_model.h"\n', "").replace(
    '''    printf("%s, big n = %d; SYMGEN_MAX_N=%d''', '''    printf("%s, float %d; SYMGEN_MAX_N=%d''').replace(
    "(int)big_model.n, (int)SYMGEN_MAX_N", "(int)SYMGEN_REAL_IS_FLOAT, (int)SYMGEN_MAX_N")


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_runtime_added_first_then_float_robots(tmp_path):
    """The user adds the runtime first (add_subdirectory(runtime_c), double by default), then
    two float robots: the first configure stopped at the models' headers ("xu2008 was
    generated in float: define SYMGEN_USE_FLOAT"), as the runtime's precision was fixed when it
    was added. The precision is a property of the runtime target, which a float robot sets."""
    fw = tmp_path / "fw"
    for robot in ("xu2008", "dualarm"):
        assert symgen_main(["generate", robot, "--out", str(fw / "lib" / robot), "--precision", "float"]) == 0
    shutil.copytree(ROOT / "runtime_c", fw / "runtime_c", ignore=shutil.ignore_patterns("tests", "build"))
    for scen, prefix, name in (("paper-4.1", "XU", "xu.h"), ("dualarm-dual-pose", "DA", "da.h")):
        assert symgen_main(["export-config", "--scenario", scen, "--out", str(fw / name), "--prefix", prefix,
                            "--precision", "float"]) == 0
    (fw / "main.c").write_text(MAIN_FLOAT_C)
    (fw / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.13)\nproject(firmware C)\nadd_subdirectory(runtime_c)\n"
        "add_subdirectory(lib/xu2008)\nadd_subdirectory(lib/dualarm)\nadd_executable(firmware main.c)\n"
        "target_include_directories(firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})\n"
        "target_link_libraries(firmware PRIVATE xu2008_model dualarm_model)\n")
    assert _cmake_ran(fw) == "both done, float 1; SYMGEN_MAX_N=14 SYMGEN_MAX_EE=2 SYMGEN_MAX_M=15"
