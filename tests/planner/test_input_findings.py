"""Input files as a fuzzer of the shipped ones wrote them (each was a traceback, a wrong
message or a silent change): a file name too long for the system, a byte-order mark, a
campaign region whose shape is a list, a campaign config error in the one-line format, the
joint range of a refused initial angle in the file's units, and a float header for a value a
float build refuses."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from symgen.cli import main

ROOT = Path(__file__).resolve().parents[2]
LONG = "x" * 300


def _one_line(capsys, rc, want_rc, *needles):
    err = capsys.readouterr().err
    assert rc == want_rc and "Traceback" not in err and err.count("\n") == 1, err
    for s in needles:
        assert s in err, err
    return err


@pytest.mark.parametrize("argv", [["check", LONG], ["check", LONG + ".urdf"], ["plan", "--scenario", LONG],
                                  ["optimize", "--scenario", LONG], ["campaign", "--config", LONG]])
def test_a_file_name_too_long(tmp_path, capsys, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    rc = main([*argv, *(["--out", str(tmp_path / "o")] if argv[0] != "check" else [])])
    _one_line(capsys, rc, 1 if argv[0] == "check" else 2, "File name too long")
    assert not (tmp_path / "o").exists()


def test_a_robot_path_too_long_in_a_scenario(tmp_path, capsys):
    text = (ROOT / "symgen" / "scenarios" / "paper-4.1.toml").read_text()
    scen = tmp_path / "s.toml"
    scen.write_text(f'robot = "{LONG}.toml"\n' + "\n".join(l for l in text.splitlines() if not l.startswith("robot")))
    rc = main(["plan", "--scenario", str(scen), "--out", str(tmp_path / "o"), "--no-figures"])
    _one_line(capsys, rc, 2, "robot: robot file", "File name too long")


def test_a_byte_order_mark_is_not_part_of_the_text(tmp_path, capsys):
    robot = tmp_path / "r.toml"
    robot.write_bytes(b"\xef\xbb\xbf" + (ROOT / "symgen" / "robots" / "xu2008.toml").read_bytes())
    assert main(["check", str(robot)]) == 0, capsys.readouterr().err


def test_campaign_region_shape_of_the_wrong_type_and_one_line_errors(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    for line, field in (('position_m = { shape = ["ball"], radius = 0.01 }', "position_m.shape"),
                        ('position_m = { dist = ["uniform"], low = 0.0, high = 0.1 }', "position_m")):
        cfg.write_text(f'name = "c"\nscenario = "paper-4.3"\nruns = 2\nseed = 1\n[dispersion.target]\n{line}\n')
        rc = main(["campaign", "--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"])
        err = _one_line(capsys, rc, 2, f"dispersion.target.{field}")
        assert err.startswith(f"symgen campaign: {cfg}: "), err
    cfg.write_text('name = "c"\nscenario = "paper-4.3"\nruns = -5\nseed = 1\n')
    rc = main(["campaign", "--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0"])
    err = _one_line(capsys, rc, 2, "runs: must be in")
    assert err.startswith(f"symgen campaign: {cfg}: runs: "), err
    assert not (tmp_path / "o").exists()


def test_joint_range_of_a_refused_initial_angle_is_in_degrees(tmp_path, capsys):
    text = (ROOT / "symgen" / "scenarios" / "paper-4.1.toml").read_text()
    lines = [("theta_deg = [300.0, 47.72, -43.82, 0.0, -93.91, 0.0]" if l.strip().startswith("theta_deg") else l)
             for l in text.splitlines()]
    scen = tmp_path / "s.toml"
    scen.write_text("\n".join(lines) + "\n")
    rc = main(["plan", "--scenario", str(scen), "--out", str(tmp_path / "o"), "--no-figures"])
    _one_line(capsys, rc, 2, "initial.theta_deg[0]: 300 is outside the joint range [-270, 270] of B1")


@pytest.mark.parametrize("line, field", [("lambda = 1e-50", "solver.lambda"), ("t_s = 1e-300", "timing.t_s")])
def test_float_header_refuses_what_a_float_build_refuses(tmp_path, capsys, line, field):
    key = line.split()[0]
    text = (ROOT / "symgen" / "scenarios" / "paper-4.1.toml").read_text()
    lines = [(line if l.strip().startswith(key + " ") else l) for l in text.splitlines()]
    assert line in lines
    scen = tmp_path / "s.toml"
    scen.write_text("\n".join(lines) + "\n")
    out = tmp_path / "cfg.h"
    rc = main(["export-config", "--scenario", str(scen), "--out", str(out), "--precision", "float"])
    _one_line(capsys, rc, 2, f"{field}: a float build refuses it", "FLT_MIN")
    assert not out.exists()
    assert main(["export-config", "--scenario", str(scen), "--out", str(out)]) == 0   # double takes it


def test_numbers_beyond_1e100_are_refused_where_they_are_read(tmp_path, capsys):
    """1e300 passed the checks, then overflowed (numpy warnings, a MODEL stop, a wrong reason
    from the URDF's inertia merge)."""
    robot = tmp_path / "r.toml"
    text = (ROOT / "symgen" / "robots" / "xu2008.toml").read_text()
    first_b = next(l for l in text.splitlines() if l.startswith("b = ["))
    robot.write_text(text.replace(first_b, "b = [1e300, 0.0, 0.0]", 1))
    rc = main(["check", str(robot)])
    _one_line(capsys, rc, 1, "base.b[0]: must be within +-1e+100")
    urdf = tmp_path / "big.urdf"
    urdf.write_text((ROOT / "tests" / "data" / "urdf" / "small_tree.urdf").read_text()
                    .replace('<mass value="200.0"/>', '<mass value="1e300"/>', 1))
    rc = main(["check", str(urdf)])
    _one_line(capsys, rc, 1, '<link name="base"><inertial><mass>: value=\'1e300\': beyond +-1e+100')
    scen = tmp_path / "s.toml"
    lines = (ROOT / "symgen" / "scenarios" / "paper-4.1.toml").read_text().splitlines()
    scen.write_text("\n".join("position_displacement = [1e300, 0.07, -0.30]" if l.startswith("position_displacement")
                              else l for l in lines) + "\n")
    rc = main(["plan", "--scenario", str(scen), "--out", str(tmp_path / "o"), "--no-figures"])
    _one_line(capsys, rc, 2, "target.position_displacement[0]: must be within +-1e+100")


def test_a_campaign_config_with_a_byte_order_mark_runs(tmp_path, capsys):
    """The config was read with its mark dropped, but the runs parsed the raw text again:
    every run failed ("not valid TOML at line 1")."""
    pytest.importorskip("dask.distributed")
    cfg = tmp_path / "c.toml"
    cfg.write_bytes(b"\xef\xbb\xbf" + b'name = "c"\nscenario = "paper-4.3"\nruns = 2\nseed = 1\n'
                    b'[dispersion.initial]\ntheta_deg = { dist = "uniform", low = -1.0, high = 1.0 }\n')
    rc = main(["campaign", "--config", str(cfg), "--out", str(tmp_path / "o"), "--workers", "0", "--no-progress",
               "--no-figures"])
    assert rc == 0, capsys.readouterr().err


def test_a_pipe_given_as_the_scenario_is_not_reported_missing(tmp_path, capsys, monkeypatch):
    """`--scenario <(cat FILE)` (/dev/fd/63, a pipe) printed "scenario file /dev/fd/63 does
    not exist", a FIFO ./f5 "no scenario named './f5'": they exist, and are not regular files."""
    import os

    from symgen.cli import main

    monkeypatch.chdir(tmp_path)
    os.mkfifo(tmp_path / "f5")
    assert main(["plan", "--scenario", "./f5", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["symgen plan: f5: <file>: is not a regular file (a named pipe (FIFO))"], err
    assert not (tmp_path / "o").exists()
