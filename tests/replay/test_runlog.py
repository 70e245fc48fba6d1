"""symgen.runlog: the run-log file between the planner, the NLP and replay (save/load round
trip, atomic writes, and one RunLogError line for each kind of malformed file)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from symgen import runlog
from symgen.errors import InputFileError
from symgen.planning.backends import run as run_backend
from symgen.planning.scenario import load_scenario
from symgen.robot import ROBOTS_DIR, load_robot
from symgen.runlog import RunLogError


@pytest.fixture(scope="module")
def planned():
    """(scenario, run log) of paper-4.1 by the Python reference planner (0.3 s)."""
    sc = load_scenario("paper-4.1")
    return sc, run_backend(sc, "python")


@pytest.fixture
def robot_copy(tmp_path):
    p = tmp_path / "robots" / "arm.toml"
    p.parent.mkdir()
    shutil.copy(ROBOTS_DIR / "xu2008.toml", p)
    return p


@pytest.fixture
def saved(tmp_path, planned, robot_copy):
    sc, log = planned
    return runlog.save(tmp_path / "run" / "runlog.npz", log, robot=load_robot(robot_copy), scenario=sc,
                       backend="python")


def raw(path: Path) -> dict:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def rewrite(path: Path, arrays: dict, meta: dict | None = None) -> Path:
    d = dict(arrays)
    if meta is not None:
        d["meta"] = np.array(json.dumps(meta))
    np.savez_compressed(path, **d)
    return path


def meta_of(path: Path) -> dict:
    return json.loads(str(raw(path)["meta"]))


def expect(path, fld: str, why: str, **kw):
    with pytest.raises(RunLogError) as ei:
        runlog.load(path, **kw)
    e = ei.value
    msg = str(e)
    shown = Path(path) / "runlog.npz" if Path(path).is_dir() else path
    assert "\n" not in msg, msg
    assert msg.startswith(f"{shown}: {fld}: "), msg
    assert why in msg, msg
    assert isinstance(e, InputFileError) and e.field == fld
    return msg


def test_round_trip(saved, planned, robot_copy):
    sc, log = planned
    r = runlog.load(saved.parent)                       # a folder holding runlog.npz
    for k in runlog.ARRAY_FIELDS:
        if k in runlog.OPTIONAL_ROW_FIELDS + ("p_target_ee", "R_target_ee"):   # several end effectors only
            assert k not in log and k not in r.arrays, k
            continue
        np.testing.assert_array_equal(r.arrays[k], np.asarray(log[k]), err_msg=k)
    assert r.arrays["status"].dtype == np.int64 and r.arrays["theta"].dtype == np.float64
    m = r.meta
    assert m["format"] == "symgen-runlog" and m["version"] == 1
    assert m["robot"] == "xu2008" and m["robot_path"] == str(robot_copy.resolve())
    assert m["robot_sha256"] == sc.robot.sha256 == r.robot.sha256 == r.robot_sha256
    assert m["joint_names"] == [l.name for l in sc.robot.links]
    assert m["joint_kinds"] == ["revolute"] * 6
    assert (m["scenario"], m["backend"], m["status"], m["status_code"]) == ("paper-4.1", "python", "OK", 0)
    assert m["dt"] == sc.dt and m["mode"] == sc.mode == 1
    assert r.complete and r.n == 6 and r.t.shape == (sc.steps + 1,)
    assert [p.name for p in saved.parent.iterdir()] == ["runlog.npz"]      # no temp file left
    plain = saved.parent.parent / "plain.txt"
    plain.write_text("")
    assert saved.stat().st_mode & 0o777 == plain.stat().st_mode & 0o777     # not mkstemp's 0600


def test_save_is_atomic_on_failure(saved, planned):
    sc, log = planned
    before = saved.read_bytes()
    theta = np.array(log["theta"])
    theta[3, 2] = np.nan
    bad = dict(log, theta=theta)
    with pytest.raises(RunLogError, match="theta: non-finite row 3"):
        runlog.save(saved, bad, robot=sc.robot, scenario=sc, backend="python")
    assert saved.read_bytes() == before
    assert [p.name for p in saved.parent.iterdir()] == ["runlog.npz"]


def test_stopped_run_may_hold_non_finite_values_on_its_last_row(tmp_path, planned, robot_copy):
    sc, log = planned
    k = 50
    stopped = {key: (np.array(v[:k + 1]) if key in runlog.ROW_FIELDS else v) for key, v in log.items()}
    stopped["status"][-1] = -7
    stopped["lam"][-1] = np.nan
    p = runlog.save(tmp_path / "r.npz", stopped, robot=load_robot(robot_copy), scenario="x", backend="c")
    r = runlog.load(p)
    assert not r.complete and r.meta["status"] == "RATE_LIMIT" and r.meta["status_code"] == -7
    stopped["lam"][k - 1] = np.nan                      # a row whose step succeeded: refused
    a = raw(p)
    a["lam"] = stopped["lam"]
    expect(rewrite(p, a), "lam", f"non-finite row {k - 1}")


def test_missing_and_not_an_archive(tmp_path):
    expect(tmp_path / "none.npz", "<file>", "no such file")
    expect(tmp_path, "<file>", "no such file")              # a folder without runlog.npz
    p = tmp_path / "text.npz"
    p.write_text("t,theta_1\n0,1\n")
    expect(p, "<file>", "not a zip file")
    q = tmp_path / "array.npz"
    with q.open("wb") as fh:
        np.save(fh, np.zeros(3))
    expect(q, "<file>", "not a zip file")


@pytest.mark.parametrize("key", ["theta", "quat", "status", "R_d"])
def test_missing_array(saved, key):
    a = raw(saved)
    del a[key]
    expect(rewrite(saved, a), key, "missing array")


def test_missing_or_bad_meta(saved):
    a = raw(saved)
    meta = a.pop("meta")
    expect(rewrite(saved, a), "meta", "missing")
    a["meta"] = np.array("{not json")
    expect(rewrite(saved, a), "meta", "not valid JSON")
    a["meta"] = np.arange(3.0)
    expect(rewrite(saved, a), "meta", "one JSON string")
    a["meta"] = meta
    a["extra"] = np.zeros(2)
    expect(rewrite(saved, a), "extra", "unknown array")


@pytest.mark.parametrize("key,value,why", [
    ("theta", lambda a: a["theta"][:, :5], "qdot: shape (2001, 6) does not match the other arrays (n = 5)"),
    ("quat", lambda a: a["quat"][:, :3], "expected (K+1, 4)"),
    ("qdot", lambda a: a["qdot"][:-1], "does not match the other arrays"),
    ("t", lambda a: a["t"][:, None], "has 2 dimensions, expected 1"),
    ("R_target", lambda a: a["R_target"][:2], "expected (3, 3)"),
    ("status", lambda a: a["status"].astype(float), "is not an integer type"),
    ("theta", lambda a: a["theta"].astype(str), "is not a float type"),
])
def test_wrong_shape_or_dtype(saved, key, value, why):
    a = raw(saved)
    a[key] = value(a)
    fld = "qdot" if key == "theta" and "qdot" in why else key
    expect(rewrite(saved, a), fld, why.replace("qdot: ", ""))


def test_joint_count_differs_from_the_robot(saved):
    a = raw(saved)
    for k in ("theta", "qdot"):
        a[k] = a[k][:, :5]
    expect(rewrite(saved, a), "meta.joint_names", "has 6 entries, theta has 5 columns")


@pytest.mark.parametrize("key", ["t", "theta", "quat", "p_d", "qdot", "p_target"])
def test_non_finite(saved, key):
    a = raw(saved)
    v = a[key].astype(float)
    v.reshape(-1)[7 if v.size > 7 else 0] = np.inf
    a[key] = v
    expect(rewrite(saved, a), key, "non-finite")


def test_row_checks(saved):
    a = raw(saved)
    s = a["status"].copy()
    s[10] = -5
    expect(rewrite(saved, dict(a, status=s)), "status", "row 10 is -5")
    t = a["t"].copy()
    t[3] = t[2] - 0.005
    expect(rewrite(saved, dict(a, t=t)), "t", f"not strictly increasing (row 3: {float(t[3])!r} after {float(t[2])!r})")
    q = a["quat"].copy()
    q[4] *= 1.01
    expect(rewrite(saved, dict(a, quat=q)), "quat", "row 4 has norm 1.01")


@pytest.mark.parametrize("change,fld,why", [
    ({"format": "csv"}, "meta.format", "expected 'symgen-runlog'"),
    ({"version": 2}, "meta.version", "unknown version 2"),
    ({"backend": None}, "meta.backend", "non-empty string"),
    ({"robot_sha256": "abc"}, "meta.robot_sha256", "64 lowercase hex"),
    ({"joint_kinds": ["revolute"] * 5 + ["helical"]}, "meta.joint_kinds", "unknown joint kind 'helical'"),
    ({"dt": -0.01}, "meta.dt", "> 0"),
    ({"mode": 1.5}, "meta.mode", "integer or null"),
    ({"status_code": "0"}, "meta.status_code", "must be an integer"),
    ({"joint_names": None}, "meta.joint_names", "list of strings"),
])
def test_bad_meta_fields(saved, change, fld, why):
    m = dict(meta_of(saved), **change)
    expect(rewrite(saved, raw(saved), m), fld, why)


def test_meta_field_missing(saved):
    m = meta_of(saved)
    del m["robot_path"]
    expect(rewrite(saved, raw(saved), m), "meta.robot_path", "missing")


def test_version_reported_before_array_problems(saved):
    a = raw(saved)
    del a["theta"]
    expect(rewrite(saved, a, dict(meta_of(saved), version=99)), "meta.version", "unknown version 99")


def test_robot_file_changed(saved, robot_copy):
    robot_copy.write_text(robot_copy.read_text() + "\n# edited\n")
    msg = expect(saved, "meta.robot_sha256", "the file changed since the run")
    assert str(robot_copy.resolve()) in msg
    assert runlog.load(saved, check_robot_file=False).robot is None


def test_robot_file_moved(saved, robot_copy, tmp_path):
    moved = tmp_path / "elsewhere.toml"
    robot_copy.rename(moved)
    # the copy was the shipped xu2008, byte for byte: found there (a run log of another install)
    assert runlog.load(saved).robot.source == str(ROBOTS_DIR / "xu2008.toml")
    assert runlog.load(saved, robot="xu2008").robot.source == str(ROBOTS_DIR / "xu2008.toml")   # by name
    expect(rewrite(saved, raw(saved), dict(meta_of(saved), robot="arm")), "meta.robot_path", "does not exist")
    r = runlog.load(saved, robot=moved)                 # the same content elsewhere: accepted
    assert r.robot.source == str(moved)
    moved.write_text(moved.read_text().replace("mass = ", "mass = 1", 1))
    expect(saved, "meta.robot_sha256", "the given robot", robot=moved)
    expect(saved, "robot (override)", "does not exist", robot=tmp_path / "nope.toml")


def test_a_robot_given_that_is_no_file_says_what_it_is(saved, tmp_path):
    """A re-audit: `simulate --robot r.toml` with r.toml a FIFO (or `<(cat ...)`) said the
    file does not exist and suggested passing --robot, the option given."""
    import os

    fifo = tmp_path / "r.toml"
    os.mkfifo(fifo)
    msg = expect(saved, "robot (override)", "is not a regular file (a named pipe (FIFO))", robot=fifo)
    assert "--robot" not in msg
    msg = expect(saved, "robot (override)", "does not exist", robot=tmp_path / "nope.toml")
    assert "--robot" not in msg


def test_robot_object_override_is_checked(saved, robot_copy):
    other = load_robot("xu2008")
    assert other.sha256 == runlog.load(saved, robot=other).robot_sha256
    changed = robot_copy.read_text() + "\n"
    robot_copy.write_text(changed)
    expect(saved, "meta.robot_sha256", "the given robot", robot=load_robot(robot_copy))


def test_in_memory_run_log_and_head(tmp_path, planned):
    sc, log = planned
    rl = runlog.make(log, robot=sc.robot, scenario=sc, backend="nlp", status="VERIFICATION_FAILED",
                     status_code=105, dt=0.005)
    assert rl.robot is sc.robot and rl.meta["status"] == "VERIFICATION_FAILED" and rl.meta["status_code"] == 105
    assert rl.meta["dt"] == 0.005 and rl.complete                  # every row integrated
    short = rl.head(11)
    assert short.t.shape == (11,) and short.arrays["R_target"].shape == (3, 3)
    p = runlog.save(tmp_path, short)                                # a RunLog is written as it is
    back = runlog.load(p)
    assert back.meta == short.meta and np.array_equal(back.theta, log["theta"][:11])
    with pytest.raises(RunLogError, match=r"<memory>: quat: row 0 has norm"):
        runlog.make(dict(log, quat=2 * np.asarray(log["quat"])), robot=sc.robot, backend="c")


def test_round_trip_several_end_effectors(tmp_path):
    """A dual-arm run log keeps every end effector's poses and targets (optional fields)."""
    from symgen.planning import backends
    from symgen.planning.scenario import SCENARIOS_DIR, parse_scenario_text

    text = (SCENARIOS_DIR / "dualarm-dual-pose.toml").read_text().replace("t_f = 20.0", "t_f = 2.0").replace(
        "t_s = 5.0", "t_s = 0.5")
    sc = parse_scenario_text(text, str(SCENARIOS_DIR / "dualarm-dual-pose.toml"), SCENARIOS_DIR)
    log = backends.run(sc, "c")
    path = runlog.save(tmp_path / "runlog.npz", log, robot=sc.robot, scenario=sc, backend="c")
    r = runlog.load(path)
    for k in runlog.OPTIONAL_ROW_FIELDS + ("p_target_ee", "R_target_ee"):
        np.testing.assert_array_equal(r.arrays[k], np.asarray(log[k]), err_msg=k)
    assert r.arrays["p_e_ee"].shape == (sc.steps + 1, 2, 3)
    # the end effectors' count must agree between the arrays
    bad = dict(log)
    bad["p_target_ee"] = np.asarray(log["p_target_ee"])[:1]
    with pytest.raises(runlog.RunLogError, match="p_target_ee"):
        runlog.make(bad, robot=sc.robot, scenario=sc, backend="c")


def test_another_robot_is_named_as_such(saved, tmp_path):
    """A run log given with another robot than its own (optimize --warm-start of another
    robot's run, simulate --robot): the message says whose run it is, not that the file
    changed."""
    other = tmp_path / "other.toml"
    other.write_text((ROBOTS_DIR / "xu2008.toml").read_text().replace('name = "xu2008"', 'name = "other"'))
    with pytest.raises(runlog.RunLogError) as e:
        runlog.load(saved, robot=other)
    msg = str(e.value)
    assert "meta.robot_sha256" in msg and "changed since the run" not in msg and "'xu2008'" in msg, msg


def test_joints_beyond_the_robots_limits_are_refused(saved):
    """A run log whose joints leave the robot's limits (edited, or made by another tool) was
    replayed as it was; no symgen run leaves them (the planner stops before, the NLP bounds
    its knots inside): refused naming the row, the joint and its limits in its unit. Within
    LIMIT_RTOL of a limit (a float build's rounding) it loads."""
    a = raw(saved)
    robot = load_robot("xu2008")
    theta = a["theta"].copy()
    k, j = 7, 2
    theta[k, j] = robot.upper_limits[j] + 0.1
    a["theta"] = theta
    msg = expect(rewrite(saved, a), "theta", f"row {k}: joint {j + 1} (")
    assert "deg" in msg and "beyond its limits" in msg
    theta[k, j] = robot.upper_limits[j] * (1 + 1e-9)
    a["theta"] = theta
    assert runlog.load(rewrite(saved, a)).theta[k, j] == theta[k, j]


def test_another_robot_without_the_runs_end_effectors_is_named_as_another_robot(tmp_path):
    """simulate --robot OTHER where OTHER lacks the run's end-effector links: the line says
    the run is another robot's (sha256), not "no link named ..." of the other file."""
    from symgen.planning import backends
    from symgen.planning.scenario import parse_scenario_text, SCENARIOS_DIR

    urdf = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
    text = (f'name = "u"\nrobot = "{urdf}"\nend_effectors = ["finger"]\nmode = 2\n'
            "[initial]\ntheta_deg = [10.0, 20.0, 0.05]\n[target]\nposition_displacement = [0.0, 0.0, -0.01]\n"
            "[timing]\nt_f = 0.2\nt_s = 0.05\ndt = 0.01\n"
            '[solver]\ndamping = "constant"\nlambda = 0.05\nepsilon = 1e-3\n')
    sc = parse_scenario_text(text, str(tmp_path / "u.toml"), SCENARIOS_DIR)
    saved = runlog.save(tmp_path / "run" / "runlog.npz", backends.run(sc, "python"), robot=sc.robot, scenario=sc,
                        backend="python")
    with pytest.raises(RunLogError) as e:
        runlog.load(saved, robot=ROBOTS_DIR / "xu2008.toml")
    msg = str(e.value)
    assert "meta.robot_sha256" in msg and "no link named" not in msg, msg
