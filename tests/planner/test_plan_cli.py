"""`symgen plan` as a user meets it (issue 14): the run log it writes and replays, the float
build from the command line, the generated-folder search, and every refusal: one line per
problem on stderr naming the file, the field and why, exit code 2, no traceback, nothing
written. Short scenarios (1 s, 100 steps) keep it fast."""
from __future__ import annotations

import dataclasses
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from symgen import runlog
from symgen.cli import main as symgen_main
from symgen import errors
from symgen.planning import backends, generated
from symgen.planning.output import columns
from symgen.planning.scenario import MAX_STEPS, ScenarioError, load_scenario
from symgen.robot import ROBOTS_DIR

REPO = Path(__file__).resolve().parents[2]
XU = ROBOTS_DIR / "xu2008.toml"

SHORT = """
name = "{name}"
robot = "{robot}"
mode = {mode}
[initial]
theta_deg = {theta}
[target]
{target}
[timing]
t_f = {t_f}
t_s = 0.25
dt = {dt}
[solver]
damping = "constant"
lambda = 0.01
epsilon = 1e-3
"""
POSE = 'position_displacement = [-0.01, 0.01, -0.03]\norientation_euler_zyx_deg = [2.0, -1.0, 178.0]'
THETA6 = "[0.0, 47.72, -43.82, 0.0, -93.91, 0.0]"


def scenario(tmp_path, name="short", robot=None, mode=1, theta=THETA6, target=POSE, t_f=1.0, dt=0.01) -> Path:
    p = tmp_path / f"{name}.toml"
    p.write_text(SHORT.format(name=name, robot=robot or XU, mode=mode, theta=theta, target=target, t_f=t_f, dt=dt))
    return p


def plan(*argv) -> int:
    return symgen_main(["plan", *map(str, argv)])


def refused(capsys, rc, out: Path, *needles):
    """rc 2, one stderr line (no traceback) holding every needle, nothing written."""
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    assert not out.exists()
    return lines[0]


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    return tmp_path_factory.mktemp("plan_cli_build")


# ------------------------------------------------------------------ outputs


def test_plan_writes_a_run_log_that_replays(tmp_path, capsys):
    out = tmp_path / "plan"
    assert plan("--scenario", scenario(tmp_path), "--out", out, "--no-figures") == 0
    assert sorted(p.name for p in out.iterdir()) == ["runlog.npz", "summary.json", "trajectory.csv"]
    rl = runlog.load(out)
    assert rl.meta["backend"] == "python" and rl.meta["status"] == "OK" and len(rl.t) == 101
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header[:3] == ["t_s", "status", "theta_1_deg"] and "qdot_6_deg_s" in header and "pe_x_m" in header
    assert json.loads((out / "summary.json").read_text())["stop"] is None
    capsys.readouterr()
    rc = symgen_main(["simulate", "--runlog", str(out), "--out", str(tmp_path / "replay"), "--no-figures"])
    assert rc == 0, capsys.readouterr().err
    assert (tmp_path / "replay" / "replay_summary.json").is_file()


def test_csv_units_follow_the_joint_kinds():
    from symgen.joints import PRISMATIC, REVOLUTE

    cols = columns((REVOLUTE, PRISMATIC), 3)
    assert cols[2:6] == ["theta_1_deg", "theta_2_m", "qdot_1_deg_s", "qdot_2_m_s"]
    assert cols[-6:-3] == ["pd_x_m", "pd_y_m", "pd_z_m"] and len(cols) == 2 + 4 + 13 + 6 + 9
    doc = (REPO / "docs" / "output.md").read_text()
    generic = {"theta_1_deg": "theta_<i>_deg", "qdot_1_deg_s": "qdot_<i>_deg_s", "b_1": "b_<r>", "Aqdot_1": "Aqdot_<r>"}
    for c in columns((REVOLUTE,), 1) + ["theta_<i>_m", "qdot_<i>_m_s"]:
        assert f"`{generic.get(c, c)}`" in doc, f"docs/output.md does not list {generic.get(c, c)}"


# ------------------------------------------------------------------ float and generated folders


def test_precision_float_runs_the_float_build(tmp_path, build, capsys):
    sc_path = scenario(tmp_path)
    out = tmp_path / "float"
    assert plan("--scenario", sc_path, "--precision", "float", "--build-dir", build, "--out", out, "--no-figures") == 0
    f = runlog.load(out)
    assert f.meta["backend"] == "c-float"
    ref = backends.run(load_scenario(sc_path), "python")
    # float rounding (2^-24 ~ 6e-8 relative) over 100 steps, not a different algorithm
    assert np.abs(f.theta - ref["theta"]).max() < 1e-4
    assert np.abs(f.theta - ref["theta"]).max() > 0.0
    # a float folder given alone: its manifest's precision (the failing command)
    out2 = tmp_path / "float2"
    assert plan("--scenario", sc_path, "--generated-dir", REPO / "generated" / "xu2008_float", "--build-dir", build,
                "--out", out2, "--no-figures") == 0
    assert runlog.load(out2).meta["backend"] == "c-float"
    assert np.array_equal(runlog.load(out2).theta, f.theta)


def test_wrong_precision_folder_is_one_line(tmp_path, capsys):
    out = tmp_path / "out"
    rc = plan("--scenario", scenario(tmp_path), "--precision", "float", "--generated-dir",
              REPO / "generated" / "xu2008", "--out", out)
    line = refused(capsys, rc, out, "generated in double precision", "--precision float")
    # the fix it suggests writes the float model beside the double folder, never over it (an
    # audit: `--out firmware/lib/servicer_double` would have turned a firmware's double model
    # into a float one)
    assert f"--out {REPO / 'generated' / 'xu2008_float'} --precision float" in line, line
    assert f"--out {REPO / 'generated' / 'xu2008'} " not in line, line


def test_stale_folder_is_one_line(tmp_path, capsys):
    gen = tmp_path / "generated" / "xu2008"     # the scenario folder's generated/ comes first
    shutil.copytree(REPO / "generated" / "xu2008", gen)
    meta = json.loads((gen / "manifest.json").read_text())
    meta["robot_sha256"] = "0" * 64            # another version of the file: other bytes, other content
    meta["robot_content_sha256"] = "1" * 64
    (gen / "manifest.json").write_text(json.dumps(meta))
    out = tmp_path / "out"
    rc = plan("--scenario", scenario(tmp_path), "--backend", "c", "--out", out)
    refused(capsys, rc, out, str(gen), "stale", "symgen generate")
    del meta["robot_content_sha256"]            # an older manifest: compared by the file's bytes
    (gen / "manifest.json").write_text(json.dumps(meta))
    rc = plan("--scenario", scenario(tmp_path), "--backend", "c", "--out", out)
    refused(capsys, rc, out, str(gen), "stale", "symgen generate")


def test_a_comment_in_the_robot_file_keeps_its_model(tmp_path, monkeypatch, capsys):
    """The cache entry is named by the robot's content but was checked against the file's
    bytes: a comment (or CRLF, a BOM, a copy elsewhere) made every later C plan fail as
    "stale", and the `symgen generate` command it printed was refused in turn. The same
    content is the same model, in the cache and in a folder of one's own."""
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    robot = tmp_path / "arm.toml"
    robot.write_text(XU.read_text().replace('name = "xu2008"', 'name = "arm"', 1))
    first = load_scenario(scenario(tmp_path, robot=robot))
    folder, how = generated.find_generated(first, "double")
    assert how == "generated into the cache"
    robot.write_text("# my note\r\n" + robot.read_text().replace("\n", "\r\n"))
    again = load_scenario(scenario(tmp_path, robot=robot))
    assert again.robot.sha256 != first.robot.sha256
    assert generated.find_generated(again, "double") == (folder, "generated into the cache")
    out = tmp_path / "out"
    assert plan("--scenario", scenario(tmp_path, robot=robot), "--backend", "c", "--out", out, "--no-figures") == 0
    # a folder of one's own generated before the edit, given or found beside the scenario
    assert symgen_main(["generate", str(robot), "--out", str(tmp_path / "mine")]) == 0
    robot.write_text(robot.read_text() + "# another note\n")
    assert plan("--scenario", scenario(tmp_path, robot=robot), "--generated-dir", tmp_path / "mine",
                "--out", tmp_path / "out2", "--no-figures") == 0, capsys.readouterr().err
    # a real edit is still stale
    robot.write_text(robot.read_text().replace("rate_limit = 30.0", "rate_limit = 29.0", 1))
    out3 = tmp_path / "out3"
    rc = plan("--scenario", scenario(tmp_path, robot=robot), "--generated-dir", tmp_path / "mine", "--out", out3)
    refused(capsys, rc, out3, "stale", "symgen generate")


def test_the_default_end_effector_named_is_the_default(tmp_path, capsys):
    """`symgen generate xu2008 --end-effector B6` (the file's own end effector) made a folder
    every scenario of that robot refused ("the Robot was changed since it was loaded"), and
    the command it printed to fix it was that same one."""
    gen = tmp_path / "g"
    assert symgen_main(["generate", "xu2008", "--out", str(gen), "--end-effector", "B6"]) == 0
    out = tmp_path / "out"
    assert plan("--scenario", scenario(tmp_path), "--generated-dir", gen, "--out", out, "--no-figures") == 0, \
        capsys.readouterr().err
    assert json.loads((gen / "manifest.json").read_text())["robot_content_sha256"] == \
        load_scenario(scenario(tmp_path)).robot.content_sha256()


def test_search_order_and_the_cache(tmp_path, monkeypatch):
    sc = load_scenario(scenario(tmp_path))
    assert generated.find_generated(sc, "double") == (REPO / "generated" / "xu2008", "found")
    # an edited copy of the robot: the checkout's folder is another robot file's, so skipped
    robot = tmp_path / "xu2008.toml"
    robot.write_text(XU.read_text().replace("rate_limit = 30.0", "rate_limit = 29.0", 1))
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache" / "cbind"))
    edited = load_scenario(scenario(tmp_path, robot=robot))
    folder, how = generated.find_generated(edited, "float")
    assert how == "generated into the cache" and folder.parent == tmp_path / "cache" / "cbind" / "generated"
    assert json.loads((folder / "manifest.json").read_text())["robot_sha256"] == edited.robot.sha256
    assert generated.find_generated(edited, "float") == (folder, "generated into the cache")   # reused
    assert folder.name.endswith("-" + generated.generator_sha256()[:12])


def test_cache_key_changes_with_the_generators_source(tmp_path):
    """A changed model code (a checkout, a development install) gets another cache folder."""
    pkg = tmp_path / "symgen"
    shutil.copytree(generated.PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    assert generated.generator_sha256(pkg) == generated.generator_sha256()
    model = pkg / "model.py"
    model.write_text(model.read_text() + "\n# edited\n")
    edited = generated.generator_sha256.__wrapped__(pkg)
    assert edited != generated.generator_sha256()


def test_python_backend_has_no_float(tmp_path, capsys):
    out = tmp_path / "out"
    rc = plan("--scenario", scenario(tmp_path), "--backend", "python", "--precision", "float", "--out", out)
    refused(capsys, rc, out, "--precision float needs --backend c")


# ------------------------------------------------------------------ stops say why


def edited_robot(tmp_path, old, new) -> Path:
    p = tmp_path / "arm.toml"
    text = XU.read_text().replace('name = "xu2008"', 'name = "arm"')
    assert old in text
    p.write_text(text.replace(old, new, 1))
    return p


def test_rate_limit_stop_names_the_joint(tmp_path, capsys):
    robot = edited_robot(tmp_path, "rate_limit = 30.0", "rate_limit = 0.5")     # B1
    out = tmp_path / "out"
    assert plan("--scenario", scenario(tmp_path, robot=robot), "--out", out, "--no-figures") == 1
    err = capsys.readouterr().err.strip().splitlines()
    stop = json.loads((out / "summary.json").read_text())["stop"]
    rl = runlog.load(out)
    # the trapezoid starts at rest: the limit is passed a few steps in
    assert stop["status"] == "RATE_LIMIT" and stop["step"] == len(rl.t) - 1 > 0
    assert stop["time_s"] == pytest.approx(rl.t[-1])
    assert stop["joint"] == {"index": 1, "name": "B1", "kind": "revolute"}
    assert stop["limit"] == pytest.approx(0.5) and abs(stop["value"]) > 0.5 and stop["unit"] == "deg/s"
    assert "reevaluated_status" not in stop
    assert len(err) == 1 and err[0].endswith(
        f"stopped with RATE_LIMIT at step {stop['step']}, t = {stop['time_s']:.6g} s: joint 1 (B1) rate "
        f"{stop['value']:+.6g} deg/s beyond its limit 0.5 deg/s"), err


def test_joint_limit_stop_names_the_joint_and_bound(tmp_path, capsys):
    robot = edited_robot(tmp_path, "limits = [-270.0, 270.0]", "limits = [-0.01, 0.01]")   # B1, starts at 0
    out = tmp_path / "out"
    assert plan("--scenario", scenario(tmp_path, robot=robot), "--out", out, "--no-figures") == 1
    stop = json.loads((out / "summary.json").read_text())["stop"]
    assert stop["status"] == "JOINT_LIMIT" and stop["joint"]["name"] == "B1" and stop["unit"] == "deg"
    assert stop["step"] > 0 and stop["limit"] == pytest.approx(0.01 if stop["bound"] == "upper" else -0.01)
    assert abs(stop["value"]) > 0.01
    assert f"JOINT_LIMIT at step {stop['step']}" in capsys.readouterr().err


def test_stop_message_of_a_step_the_reevaluation_does_not_stop_says_so():
    """A stop whose re-evaluation in double did not stop there (an audit's float run: the
    re-evaluated value 171.778 deg is inside the 171.887 deg limit) is not "beyond" it."""
    from symgen.planning.stops import message

    stop = {"status": "JOINT_LIMIT", "step": 1616, "time_s": 16.16, "reevaluated_status": "OK",
            "joint": {"index": 7, "name": "j7", "kind": "revolute"}, "value": 171.778,
            "limit": 171.887, "bound": "upper", "unit": "deg"}
    text = message(stop)
    assert "beyond" not in text, text
    assert ("joint 7 (j7) closest to its upper limit 171.887 deg: next value 171.778 deg "
            "(the step re-evaluated in double: OK)") in text, text
    rate = dict(stop, status="RATE_LIMIT", bound="rate", value=-0.49, limit=0.5, unit="deg/s")
    assert "closest to its limit 0.5 deg/s: rate -0.49 deg/s (the step re-evaluated in double: OK)" in message(rate)
    # a JOINT_LIMIT run that re-evaluates as RATE_LIMIT: the rate is past its limit, and says so
    past = dict(rate, status="JOINT_LIMIT", value=-0.51, reevaluated_status="RATE_LIMIT")
    assert "rate -0.51 deg/s beyond its limit 0.5 deg/s (the step re-evaluated in double: RATE_LIMIT)" in message(past)
    assert "beyond its limit 0.5 deg/s" in message(dict(rate, value=0.6, reevaluated_status="OK"))


# ------------------------------------------------------------------ refused before planning


def test_unreachable_target_is_refused_with_the_reach(tmp_path, capsys):
    out = tmp_path / "out"
    sc = scenario(tmp_path, target='position = [50.0, 0.0, 0.0]\norientation_euler_zyx_deg = [0.0, 0.0, 180.0]')
    line = refused(capsys, plan("--scenario", sc, "--out", out), out, str(sc), "target.position:", "50 m", "reach of")


def _arm3(tmp_path) -> Path:
    text = XU.read_text().replace('name = "xu2008"', 'name = "arm3"')
    robot = tmp_path / "arm3.toml"
    robot.write_text(text[: [i for i in range(len(text)) if text.startswith("[[link]]", i)][3]])   # links B1-B3
    return robot


def test_more_task_rows_than_joints_exact_solve_is_refused(tmp_path, capsys):
    """m > n with damping 'none': A A^T is singular at every state, every step would fail."""
    out = tmp_path / "out"
    sc = scenario(tmp_path, robot=_arm3(tmp_path), theta="[0.0, 10.0, -20.0]")
    sc.write_text(sc.read_text().replace('damping = "constant"', 'damping = "none"').replace("lambda = 0.01\n", ""))
    refused(capsys, plan("--scenario", sc, "--out", out), out, "solver.damping:", "6 task rows", "3 joints",
            "damped least-squares")


def test_more_task_rows_than_joints_is_a_least_squares_warning(tmp_path, capsys):
    """m > n with damping: the damped least-squares run goes ahead, with one warning line."""
    out = tmp_path / "out"
    sc = scenario(tmp_path, robot=_arm3(tmp_path), theta="[0.0, 10.0, -20.0]")
    rc = plan("--scenario", sc, "--out", out, "--no-figures")
    err = capsys.readouterr().err
    warn = [line for line in err.splitlines() if "warning:" in line]
    assert rc == 0, err
    assert len(warn) == 1 and "mode:" in warn[0] and "least-squares" in warn[0] and "6 task rows" in warn[0], err
    assert (out / "summary.json").is_file()


def test_absurd_step_count_is_refused_before_allocating(tmp_path, capsys):
    out = tmp_path / "out"
    sc = scenario(tmp_path, t_f=1000.0, dt=1e-9)
    refused(capsys, plan("--scenario", sc, "--out", out), out, "timing.dt:", f"{MAX_STEPS:,}", "GiB")


def test_c_init_rules_name_the_scenario_field(tmp_path, build):
    sc = load_scenario(scenario(tmp_path))
    for change, fld in (({"t_s": 0.75}, "timing.t_s"), ({"feedback_gain": -1.0}, "solver.feedback_gain"),
                        ({"theta0": sc.theta0 + np.r_[10.0, 0, 0, 0, 0, 0]}, "initial.theta_deg[0]")):
        with pytest.raises(ScenarioError) as e:
            backends.run_c(dataclasses.replace(sc, **change), build_dir=build)
        (got, why), = e.value.problems
        assert got == fld and "SYMGEN_ERR_RANGE" in why, (got, why)


@pytest.mark.parametrize("content", [b"\x00\x01binary", b"name = \"caf\xe9\"\n"])
def test_binary_or_non_utf8_scenario_is_one_line(tmp_path, capsys, content):
    sc = tmp_path / "bad.toml"
    sc.write_bytes(content)
    out = tmp_path / "out"
    refused(capsys, plan("--scenario", sc, "--out", out), out, str(sc), "<file>:")


# ------------------------------------------------------------------ --out


def test_out_that_is_a_file_or_under_a_file(tmp_path, capsys):
    sc = scenario(tmp_path)
    f = tmp_path / "file.txt"
    f.write_text("mine\n")
    for out, why in ((f, "is a file"), (f / "sub", "is a file, not a folder")):
        rc = plan("--scenario", sc, "--out", out)
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and f"--out {out}" in err[0] and why in err[0], err
    assert f.read_text() == "mine\n"


def test_out_not_writable(tmp_path, capsys, monkeypatch):
    locked = tmp_path / "locked"
    locked.mkdir()
    if os.geteuid() != 0:
        locked.chmod(0o500)
    else:   # root writes anywhere: make the check see what a user would
        monkeypatch.setattr(errors.os, "access", lambda p, mode: Path(p) != locked)
    out = locked / "out"
    rc = plan("--scenario", scenario(tmp_path), "--out", out)
    refused(capsys, rc, out, f"--out {out}", "not writable")


def test_non_utf8_robot_file_is_one_line(tmp_path, capsys):
    robot = tmp_path / "arm.toml"
    robot.write_bytes(b'name = "caf\xe9"\n')
    out = tmp_path / "out"
    refused(capsys, plan("--scenario", scenario(tmp_path, robot=robot), "--out", out), out, "robot:", "not UTF-8")


def test_figures_without_matplotlib_are_one_line_before_planning(tmp_path, capsys, monkeypatch):
    """An install without the [plot] extra: plan refuses before running, naming the way out."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a, **k: None if name == "matplotlib" else real(name, *a, **k))
    out = tmp_path / "out"
    rc = plan("--scenario", scenario(tmp_path), "--backend", "python", "--out", out)
    refused(capsys, rc, out, "matplotlib", "--no-figures")


def test_a_users_files_under_the_run_names_are_not_overwritten(tmp_path, capsys):
    """--out holding a file of the user's under one of the names a run writes (no symgen run
    log beside it): refused in one line, the file kept; a folder where a file goes: refused;
    a previous run's folder: replaced (the run log shows it is symgen's)."""
    from symgen import runlog
    from symgen.planning import figures
    from symgen.planning.output import RUN_FILES

    assert runlog.FILENAME in RUN_FILES and set(figures.FIGURES) | {"end_effectors.png"} <= set(RUN_FILES)
    out = tmp_path / "mine"
    out.mkdir()
    (out / "summary.json").write_text("the user's\n")
    rc = plan("--scenario", "paper-4.2", "--out", out, "--no-figures")
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "summary.json" in err and "nothing is overwritten" in err, err
    assert (out / "summary.json").read_text() == "the user's\n" and sorted(p.name for p in out.iterdir()) == ["summary.json"]
    odd = tmp_path / "odd"
    (odd / "runlog.npz").mkdir(parents=True)
    rc = plan("--scenario", "paper-4.2", "--out", odd, "--no-figures")
    assert rc == 2 and "is a folder" in capsys.readouterr().err
    again = tmp_path / "again"
    assert plan("--scenario", "paper-4.2", "--out", again, "--no-figures") == 0
    assert plan("--scenario", "paper-4.2", "--out", again, "--no-figures") == 0
    capsys.readouterr()


def test_a_float_model_folder_with_the_python_backend_names_the_folder(tmp_path, capsys):
    """--generated-dir of a float model with --backend python: the message names the option
    the user gave (the folder, whose manifest says float), not a --precision they did not."""
    folder = Path(__file__).resolve().parents[2] / "generated" / "xu2008_float"
    rc = symgen_main(["plan", "--scenario", "paper-4.1", "--generated-dir", str(folder), "--backend", "python",
               "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--generated-dir" in err and "--precision" not in err, err


def test_a_run_folder_named_like_the_shipped_scenario_does_not_hide_it(tmp_path, monkeypatch, capsys):
    """`plan --scenario paper-4.1 --out paper-4.1` ran once; the second time the run folder in
    the current folder was taken for the scenario ("is a folder, not a scenario file"), and a
    file ./xu2008 was read instead of the shipped robot. A bare shipped name is the shipped
    file; ./NAME is the path."""
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert plan("--scenario", "paper-4.1", "--backend", "python", "--out", "paper-4.1", "--no-figures") == 0, \
            capsys.readouterr().err
    assert symgen_main(["generate", "xu2008", "--out", "xu2008"]) == 0
    assert symgen_main(["generate", "xu2008", "--out", "xu2008", "--precision", "float"]) == 0, capsys.readouterr().err
    capsys.readouterr()
    (tmp_path / "paper-4.2").write_text("not a scenario\n")
    assert errors.resolve_input_path("paper-4.2", REPO / "symgen" / "scenarios", "scenario").name == "paper-4.2.toml"
    with pytest.raises(ScenarioError, match="not valid TOML"):   # ./NAME: the file of one's own
        load_scenario("./paper-4.2")
    rc = plan("--scenario", "./paper-4.1", "--out", tmp_path / "o")
    err = capsys.readouterr().err
    assert rc == 2 and "is a folder, not a scenario file" in err, err


def test_the_command_a_refusal_suggests_pastes_into_a_shell(tmp_path, capsys):
    """The `symgen generate` command of a refusal had its paths unquoted: a folder with a space
    split into two words when pasted."""
    import shlex

    spaced = tmp_path / "my robots"
    spaced.mkdir()
    robot = spaced / "arm one.toml"
    robot.write_text(XU.read_text())
    gen = tmp_path / "my gen" / "xu2008"
    out = tmp_path / "out"
    rc = plan("--scenario", scenario(spaced, robot=robot), "--generated-dir", gen, "--out", out)
    line = refused(capsys, rc, out, "no such folder")
    words = shlex.split(line.split("`")[1])
    assert words[:3] == ["symgen", "generate", str(robot)] and words[words.index("--out") + 1] == str(gen), words
    # a relative folder that starts with '-' is ./-..., not an option
    rc = plan("--scenario", scenario(spaced, robot=robot), "--generated-dir=-gen", "--out", out)
    words = shlex.split(refused(capsys, rc, out, "no such folder").split("`")[1])
    assert words[words.index("--out") + 1] == "./-gen", words


def test_an_interrupted_rerun_leaves_no_figures_of_the_previous_run(tmp_path, monkeypatch, capsys):
    """A rerun into a run folder stopped (Ctrl-C) after its tables and before its figures left
    the new tables beside the previous run's figures, which nothing marked as older. The
    previous figures go before anything is written, as its run log does."""
    from symgen.planning import figures

    out = tmp_path / "out"
    first = scenario(tmp_path, name="first")
    assert plan("--scenario", first, "--backend", "python", "--out", out) == 0
    assert (out / "ee_tracking.png").is_file()

    def stopped(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "write_figures", stopped)
    second = scenario(tmp_path, name="second", t_f=0.5)
    assert plan("--scenario", second, "--backend", "python", "--out", out) == 130
    assert not list(out.glob("*.png")), sorted(p.name for p in out.iterdir())
    assert json.loads((out / "summary.json").read_text())["scenario"] == "second"
