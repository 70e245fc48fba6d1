"""A user's names and texts in the generated files: robot names that would give CasADi or the
file system names they refuse ("__", a trailing "_", over 200 characters) are refused by the
robot check in one line (were a CasADi assertion or an I/O traceback at generate), URDF names
are sanitised into valid ones, and descriptions or end-effector names holding comment
delimiters do not break the generated C (were compile errors: "meshes/*.stl" in a
description). And the reference planner on a robot with one joint (n = 1: its matrices are
kept 2-D; was a shape error)."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from symgen.cli import main
from symgen.planning.backends import run as run_backend
from symgen.planning.scenario import parse_scenario_text
from symgen.robot import ROBOT_NAME_MAX, RobotError, parse_robot_text
from symgen.urdf import c_identifier

ROOT = Path(__file__).resolve().parents[2]
ONE_JOINT = '''name = "{name}"
description = "{description}"

[base]
mass = 100.0
inertia = {{ ixx = 10.0, iyy = 12.0, izz = 9.0, ixy = 0.1, ixz = -0.2, iyz = 0.3 }}
b = [0.3, 0.1, 0.4]

[[link]]
name = "{link}"
joint = "revolute"
axis = [0.0, 0.0, 1.0]
mass = 2.0
inertia = {{ ixx = 0.1, iyy = 0.12, izz = 0.08, ixy = 0.01, ixz = -0.005, iyz = 0.002 }}
a = [0.0, 0.0, 0.2]
b = [0.1, 0.0, 0.2]
limits = [-170.0, 170.0]
rate_limit = 30.0
'''


def robot_text(name="one", description="one joint", link="J"):
    return ONE_JOINT.format(name=name, description=description, link=link)


@pytest.mark.parametrize("name, why", [("a__b", "'__'"), ("arm_", "end with '_'"),
                                       ("y" * (ROBOT_NAME_MAX + 1), f"at most {ROBOT_NAME_MAX} characters")])
def test_names_casadi_or_the_file_system_refuse_are_refused(name, why):
    with pytest.raises(RobotError) as e:
        parse_robot_text(robot_text(name=name), "r.toml")
    assert why in str(e.value) and "r.toml: name:" in str(e.value)
    parse_robot_text(robot_text(name="y" * ROBOT_NAME_MAX), "r.toml")   # the longest accepted


@pytest.mark.parametrize("raw, expect", [("é", "r"), ("my-robot ø", "my_robot"), ("arm__2_", "arm_2"),
                                         ("x" * 300, "x" * ROBOT_NAME_MAX)])
def test_urdf_names_are_sanitised_into_valid_ones(raw, expect):
    assert c_identifier(raw) == expect


def test_comment_delimiters_in_texts_do_not_break_the_c(tmp_path):
    path = tmp_path / "odd.toml"
    # and a trigraph: "??/" is a backslash even in a comment (gcc -Wtrigraphs under -Werror)
    path.write_text(robot_text(name="odd", description="meshes in meshes/*.stl; ends */ here ??/", link="tool*/x??="))
    out = tmp_path / "gen"
    assert main(["generate", str(path), "--out", str(out)]) == 0
    header = (out / "odd_model.h").read_text()
    assert "meshes/ *.stl" in header and "/*.stl" not in header and "??" not in header
    main_c = tmp_path / "m.c"
    main_c.write_text('#include "odd_model.h"\nint main(void) { return odd_model.n == 1 ? 0 : 1; }\n')
    cmd = ["cc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wcomment", "-Wtrigraphs", "-Werror",
           f"-I{ROOT / 'runtime_c' / 'include'}",
           f"-I{out}", "-c", str(main_c), "-o", str(tmp_path / "m.o")]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_reference_planner_with_one_joint(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    (tmp_path / "one.toml").write_text(robot_text())
    sc = parse_scenario_text('''name = "one"
robot = "one.toml"
mode = 2
[initial]
theta_deg = [20.0]
[target]
position_displacement = [0.01, 0.01, 0.0]
[timing]
t_f = 2.0
t_s = 0.5
dt = 0.01
[solver]
damping = "constant"
lambda = 0.01
epsilon = 1e-3
''', "one-s.toml", tmp_path)
    py, c = run_backend(sc, "python"), run_backend(sc, "c", build_dir=tmp_path / "b")
    assert py["theta"].shape == c["theta"].shape == (201, 1)
    assert np.max(np.abs(py["theta"] - c["theta"])) < 1e-12   # rad
