"""A scenario's own end-effector selection (`end_effectors = [...]`, another order or subset
than the robot file's) reaches the C backend's model: the generated folder records its end
effectors (manifest.json), a folder of other end effectors is refused in one line with the
`symgen generate ... --end-effector` command that fixes it, the user cache keeps one model
per selection, and the C run tracks the same end effectors as the reference. And a TOML
robot carrying URDF arms is another robot (sha256) when an arm's URDF changes."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from symgen import cli
from symgen.planning import backends, generated
from symgen.planning.generated import GeneratedError
from symgen.planning.scenario import load_scenario
from symgen.robot import load_robot

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "symgen" / "scenarios" / "dualarm-dual-pose.toml"


def _scenario(tmp_path: Path, order=None, name="sel.toml") -> Path:
    """dualarm-dual-pose in 10 s at dt = 0.025 s (400 steps), with `end_effectors = order`."""
    text = SCEN.read_text().replace("t_f = 20.0", "t_f = 10.0").replace("dt = 0.01", "dt = 0.025")
    if order is not None:
        text = text.replace('mode = 8\n', f'mode = 8\nend_effectors = {json.dumps(order)}\n', 1)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_manifest_records_the_end_effectors():
    meta = json.loads((ROOT / "generated" / "xu2008" / "manifest.json").read_text())
    assert meta["end_effectors"] == load_robot("xu2008").end_effectors == ["B6"]


def test_reversed_selection_plans_with_its_own_model(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    default = load_scenario(_scenario(tmp_path, None, "default.toml"))
    rev = load_scenario(_scenario(tmp_path, ["right_tool", "left_tool"]))
    assert rev.robot.end_effectors == ["right_tool", "left_tool"] != default.robot.end_effectors
    f_default, _ = generated.find_generated(default, "double")
    f_rev, how = generated.find_generated(rev, "double")
    assert how == "generated into the cache" and f_rev != f_default
    assert json.loads((f_rev / "manifest.json").read_text())["end_effectors"] == ["right_tool", "left_tool"]
    # the other selection's folder, given: refused, naming both and the fix
    with pytest.raises(GeneratedError, match=r"end effectors left_tool, right_tool, the scenario's are "
                                             r"right_tool, left_tool .*--end-effector right_tool --end-effector left_tool"):
        generated.find_generated(rev, "double", f_default)
    # the C run tracks the scenario's end effectors, in its order, as the reference does
    c, py = backends.run(rev, "c"), backends.run(rev, "python")
    assert c["p_e_ee"].shape == py["p_e_ee"].shape == (401, 2, 3)
    assert np.max(np.abs(c["p_e_ee"] - py["p_e_ee"])) < 1e-12   # metres, every row and end effector
    assert np.max(np.abs(c["theta"] - py["theta"])) < 1e-12     # rad
    # the same two tools as the default selection's, swapped (the first row: the start pose)
    c_default = backends.run(default, "c")
    assert np.allclose(c["p_e_ee"][0][::-1], c_default["p_e_ee"][0], rtol=0, atol=1e-14)
    assert np.max(np.abs(c["p_e_ee"][0][0] - c["p_e_ee"][0][1])) > 0.1   # two distinct tools


def test_generate_takes_the_end_effectors(tmp_path, capsys):
    out = tmp_path / "gen"
    rc = cli.main(["generate", "dualarm", "--out", str(out), "--end-effector", "right_tool",
                   "--end-effector", "left_tool"])
    err = capsys.readouterr().err
    assert rc == 0, err
    assert json.loads((out / "manifest.json").read_text())["end_effectors"] == ["right_tool", "left_tool"]
    rev = load_scenario(_scenario(tmp_path, ["right_tool", "left_tool"]))
    assert generated.find_generated(rev, "double", out) == (out, "--generated-dir")
    rc = cli.main(["generate", "dualarm", "--out", str(tmp_path / "bad"), "--end-effector", "no_such_link"])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "no_such_link" in err and "Traceback" not in err, err
    assert not (tmp_path / "bad").exists()


ARM = """<?xml version="1.0"?>
<robot name="arm">
  <link name="root"><inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0.2 0 0"/><mass value="2.0"/><inertia ixx="0.1" iyy="0.2" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="root"/><child link="tip"/><origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
</robot>
"""


def test_an_edited_arm_urdf_is_another_robot(tmp_path):
    (tmp_path / "arm.urdf").write_text(ARM.format(x="0.3"))
    (tmp_path / "sat.toml").write_text(
        'name = "sat"\n[base]\nmass = 100.0\ninertia = { ixx = 10.0, iyy = 10.0, izz = 10.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }\n'
        '[[arm]]\nurdf = "arm.urdf"\nmount = { xyz = [0.5, 0.0, 0.0] }\nend_effector = "tip"\n')
    before = load_robot(tmp_path / "sat.toml").sha256
    assert load_robot(tmp_path / "sat.toml").sha256 == before
    (tmp_path / "arm.urdf").write_text(ARM.format(x="0.4"))
    assert load_robot(tmp_path / "sat.toml").sha256 != before


def test_run_log_keeps_the_selection(tmp_path):
    """symgen simulate / optimize load the run's robot from its run log: with the scenario's
    end effectors in its order (meta.end_effectors), not the file's default."""
    from symgen import runlog

    rev = load_scenario(_scenario(tmp_path, ["right_tool", "left_tool"]))
    log = backends.run(rev, "python")
    path = runlog.save(tmp_path / "run", log, robot=rev.robot, scenario=rev, backend="python")
    back = runlog.load(path)
    assert back.meta["end_effectors"] == ["right_tool", "left_tool"]
    assert back.robot.end_effectors == ["right_tool", "left_tool"]
    with pytest.raises(runlog.RunLogError, match="meta.end_effectors"):
        runlog.check_robot(back.meta, load_robot("dualarm"), path)


def test_a_found_folder_of_another_selection_is_skipped_not_refused(tmp_path, monkeypatch, capsys):
    """A user's generated/F beside the scenario holds the two-arm model (the robot file's
    default); a scenario that selects other end effectors (here the reversed order; one arm
    in an audit) was refused with a `symgen generate` command that would overwrite that
    folder, and a campaign's printed rerun command failed the same way. It plans with the
    cache's model of its own selection; the default-selection scenario keeps the folder."""
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    folder = tmp_path / "generated" / "dualarm"
    assert cli.main(["generate", "dualarm", "--out", str(folder)]) == 0, capsys.readouterr().err
    default = load_scenario(_scenario(tmp_path, None, "default.toml"))
    rev = load_scenario(_scenario(tmp_path, ["right_tool", "left_tool"]))
    assert generated.find_generated(default, "double") == (folder, "found")
    f_rev, how = generated.find_generated(rev, "double")
    assert how == "generated into the cache" and f_rev.parent == tmp_path / "cache" / "generated"
    assert json.loads((f_rev / "manifest.json").read_text())["end_effectors"] == ["right_tool", "left_tool"]
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    out = tmp_path / "run"
    assert cli.main(["plan", "--scenario", str(tmp_path / "sel.toml"), "--backend", "c", "--out", str(out),
                     "--no-figures"]) == 0, capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    # given explicitly, the folder of the other selection is still refused (the user named it)
    with pytest.raises(GeneratedError, match="was generated for the end effectors left_tool, right_tool"):
        generated.find_generated(rev, "double", folder)


def test_a_mistyped_end_effector_is_the_scenarios_field_not_an_invalid_robot(tmp_path, capsys):
    """An audit's scenario with end_effectors = [..., "r_tol"] was told "end_effectors: the
    robot file is invalid: ... (leaf links: ...)", the robot file being fine and the list
    leaving out the tool frames it could have named. The line now blames the field, and
    names the closest link and the childless links (tool frames included)."""
    path = _scenario(tmp_path, ["left_tool", "right_tol"])
    rc = cli.main(["plan", "--scenario", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1, err
    assert "sel.toml: end_effectors: " in err and "invalid" not in err, err
    assert "did you mean 'right_tool'?" in err, err
    assert not (tmp_path / "out").exists()
    # the case is ignored in the guess ('RIGHT_TOOL' found nothing, an audit)
    path = _scenario(tmp_path, ["left_tool", "RIGHT_TOOL"])
    assert cli.main(["plan", "--scenario", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "did you mean 'right_tool'?" in capsys.readouterr().err
