"""Physics replay (symgen.replay): planned joint trajectories driven by computed torque on the
free-floating robot in MuJoCo, the base left free, against the planner's own prediction.

Runs: the shipped paper scenarios 4.1 (mode 1), 4.2 (mode 3) and 4.3 (mode 2), planned with
the Python reference planner (symgen.planning.backends.run) at the shipped dt = 0.01 s and
at dt = 0.001 s (the same scenario files with only timing.dt changed, in tmp_path), saved as
run logs (symgen.runlog) and each replayed at a 1e-3 s physics step. A short run of the C
backend is replayed beside the Python one.

Replay reads only the run log: the robot is the file its robot_path names, checked against
its robot_sha256 (a changed or moved robot file is refused; `--robot` points at a moved
copy). A separate short run checks that a robot file named by a scenario outside the
shipped folder is the one replayed.

The planner integrates with explicit Euler (eq. (16)); that O(dt) error is what the replay
measures. Bounds (deg): base attitude, MuJoCo vs planned, <= 2e-3 at dt = 0.01 and <= 2e-4
at dt = 0.001 for modes 1, 2 and 3 (for 2 and 3 also the base's own change, the planner
predicting none); the ratio of the two is close to 10 (first order). Measured
(mode 1 / 2 / 3, dt = 0.01): 7.6e-4 / 8.6e-4 / 4.1e-5 deg, ten times less at dt = 0.001.
"""
import json
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

import symgen  # noqa: E402
from symgen import runlog  # noqa: E402
from symgen.cli import main as symgen_main  # noqa: E402
from symgen.planning.backends import run as run_backend  # noqa: E402
from symgen.planning.scenario import SCENARIOS_DIR, load_scenario  # noqa: E402
from symgen.reference.mujoco_model import MujocoReference  # noqa: E402
from symgen.replay import (REPLAY_CSV, REPLAY_SUMMARY, load_trajectory, replay_runlog,  # noqa: E402
                           replay_trajectory)
from symgen.replay.compare import quat_mul  # noqa: E402
from symgen.replay.demo import replay_all  # noqa: E402
from symgen.robot import ROBOTS_DIR  # noqa: E402
from symgen.runlog import RunLogError  # noqa: E402

DTS = (0.01, 0.001)
BASE_TOL_DEG = {0.01: 2e-3, 0.001: 2e-4}   # base attitude, MuJoCo vs planner
RUNS = {1: "paper-4.1", 2: "paper-4.3", 3: "paper-4.2"}  # mode -> shipped scenario
MOMENTUM_REL_TOL = 1e-8     # max |P|, |L| over the arm's own momentum (base held still); worst seen 4e-10
MOMENTUM_ABS_TOL = 1e-9     # kg m/s, kg m^2/s
COM_TOL = 1e-9              # m
TRACK_TOL_DEG = 1e-6        # joint tracking error at the samples
LEVER_M = 2.5               # EE position difference <= LEVER_M * base attitude difference (rad)


def scenario_copy(name: str, dt: float, folder: Path, robot: str | None = None, t_f: float | None = None) -> Path:
    """The shipped scenario with timing.dt (and optionally robot, t_f with t_s = t_f / 4) replaced."""
    text = (SCENARIOS_DIR / f"{name}.toml").read_text()
    text, n = re.subn(r"(?m)^dt\s*=.*$", f"dt = {dt!r}", text)
    assert n == 1
    if robot is not None:
        text, n = re.subn(r'(?m)^robot\s*=.*$', f'robot = "{robot}"', text)
        assert n == 1
    if t_f is not None:
        text, n = re.subn(r"(?m)^t_f\s*=.*$", f"t_f = {t_f!r}", text)
        text, m = re.subn(r"(?m)^t_s\s*=.*$", f"t_s = {t_f / 4!r}", text)
        assert n == 1 and m == 1
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


def plan(scenario: Path, out: Path, backend: str = "python", **kw) -> Path:
    """What `symgen plan --out OUT` writes for the tools: OUT/runlog.npz."""
    sc = load_scenario(scenario)
    log = run_backend(sc, backend, **kw)
    assert int(log["status"][-1]) == 0 and len(log["t"]) == sc.steps + 1, f"{scenario}: the plan did not complete"
    return runlog.save(out / "runlog.npz", log, robot=sc.robot, scenario=sc, backend=backend)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """{dt: {"plans": folder, "replays": {mode: summary}, "scenarios": {mode: path}}}."""
    root = tmp_path_factory.mktemp("replay")
    out = {}
    for dt in DTS:
        tag = f"dt{dt:g}"
        scen_dir = root / "scenarios" / tag
        scen_dir.mkdir(parents=True)
        plans = root / "plans" / tag
        scen = {}
        for mode, name in RUNS.items():
            scen[mode] = scenario_copy(name, dt, scen_dir)
            plan(scen[mode], plans / name)
        rows = replay_all(plans, root / "replays" / tag, figures=False, verbose=False)
        by_name = {r["run"]: r for r in rows}
        assert all("error" not in r for r in rows), rows
        out[dt] = {"plans": plans, "replays": {m: by_name[n] for m, n in RUNS.items()}, "scenarios": scen,
                   "out": root / "replays" / tag}
    return out


# ------------------------------------------------------------------ planner vs physics


@pytest.mark.parametrize("dt", DTS)
@pytest.mark.parametrize("mode", [2, 3])
def test_base_still_modes_2_3(runs, mode, dt):
    s = runs[dt]["replays"][mode]
    assert s["mode"] == mode and s["trajectory_complete"] and s["t_f"] == pytest.approx(20.0)
    tol = BASE_TOL_DEG[dt]
    assert s["max_base_attitude_diff_deg"] <= tol, s["max_base_attitude_diff_deg"]
    # the base itself stays still (the planner predicts a still base, up to its own damping)
    assert s["max_base_attitude_change_sim_deg"] <= tol + s["max_base_attitude_change_plan_deg"]


@pytest.mark.parametrize("dt", DTS)
def test_base_follows_planner_mode_1(runs, dt):
    s = runs[dt]["replays"][1]
    assert s["trajectory_complete"]
    assert s["max_base_attitude_change_sim_deg"] > 1.0  # the base really turns (3.58 deg)
    assert s["max_base_attitude_diff_deg"] <= BASE_TOL_DEG[dt], s["max_base_attitude_diff_deg"]


@pytest.mark.parametrize("mode", [1, 2, 3])
def test_first_order_convergence(runs, mode):
    """The planner's Euler step is the error source: dt / 10 gives a tenth of the difference."""
    coarse = runs[0.01]["replays"][mode]["max_base_attitude_diff_deg"]
    fine = runs[0.001]["replays"][mode]["max_base_attitude_diff_deg"]
    assert 7.0 < coarse / fine < 13.0, (coarse, fine)


@pytest.mark.parametrize("dt", DTS)
@pytest.mark.parametrize("mode", [1, 2, 3])
def test_momentum_tracking_and_end_effector(runs, mode, dt):
    s = runs[dt]["replays"][mode]
    assert s["max_linear_momentum"] <= MOMENTUM_ABS_TOL and s["max_angular_momentum"] <= MOMENTUM_ABS_TOL
    assert s["max_linear_momentum_rel"] <= MOMENTUM_REL_TOL and s["max_angular_momentum_rel"] <= MOMENTUM_REL_TOL
    assert min(s["arm_momentum_scale"]) > 1e-4  # the scale is the arm's real momentum
    assert s["max_com_offset_m"] <= COM_TOL
    assert s["constraint_evals"] == 0  # no joint reached its MuJoCo range limit
    assert s["max_joint_tracking_error"] <= TRACK_TOL_DEG
    assert s["max_joint_tracking_error_substep"] <= TRACK_TOL_DEG
    # the joints match, so the EE difference is the base attitude difference times a lever
    assert s["max_ee_position_diff_m"] <= LEVER_M * math.radians(s["max_base_attitude_diff_deg"]) + 1e-9
    assert s["max_ee_attitude_diff_deg"] <= s["max_base_attitude_diff_deg"] * 1.01 + 1e-9


def test_same_robot_file(runs):
    """The replay loads the robot file the planner used (the run log's robot_path), and its
    MuJoCo model carries that file's mass properties."""
    shipped = symgen.load_robot("xu2008")
    for dt in DTS:
        for mode, path in runs[dt]["scenarios"].items():
            s = runs[dt]["replays"][mode]
            robot = load_scenario(path).robot
            assert robot.sha256 == shipped.sha256
            assert s["robot_sha256"] == robot.sha256
            assert Path(s["robot_source"]).resolve() == Path(robot.source).resolve()
            assert s["producer"] == "python" and s["scenario"] == RUNS[mode]
    ref = MujocoReference(shipped)
    assert np.allclose(ref.model.body_mass[1:], shipped.masses, rtol=0, atol=1e-12)


def heavy_robot(folder: Path) -> Path:
    """The shipped robot file with a 500 kg base of twice the inertia, same robot name."""
    text = (ROBOTS_DIR / "xu2008.toml").read_text()
    text, n = re.subn(r"(?ms)^(\[base\]\s*\nmass\s*=\s*)400\.0", r"\g<1>500.0", text)
    text, m = re.subn(r"ixx = 30\.0, iyy = 28\.0, izz = 32\.0", "ixx = 60.0, iyy = 56.0, izz = 64.0", text)
    assert n == 1 and m == 1
    (folder / "heavy.toml").write_text(text)
    return folder / "heavy.toml"


def heavy_plan_in(folder: Path) -> tuple[Path, Path]:
    """A 5 s paper-4.1 run of a scenario naming a robot file of its own (heavy.toml beside it)."""
    heavy_robot(folder)
    scen = scenario_copy("paper-4.1", 0.01, folder, robot="heavy.toml", t_f=5.0)
    return folder, plan(scen, folder / "plan")


@pytest.fixture(scope="module")
def heavy_plan(tmp_path_factory):
    return heavy_plan_in(tmp_path_factory.mktemp("heavy"))


def test_robot_file_beside_the_scenario(heavy_plan):
    """The run log names the robot file the planner used (not just the robot's name, which is
    "xu2008" as for the shipped file): the replay loads that file."""
    folder, log = heavy_plan
    assert runlog.load(log).meta["robot"] == "xu2008"
    res = replay_runlog(log.parent, figures=False)
    heavy = symgen.load_robot(folder / "heavy.toml")
    assert res.summary["robot_sha256"] == heavy.sha256 and res.robot.base.mass == 500.0
    assert res.summary["max_base_attitude_change_sim_deg"] > 0.01
    assert res.summary["max_base_attitude_diff_deg"] <= 1e-2  # 3.0e-3: 4x faster than paper-4.1
    # the shipped robot (another sha256) is refused, not silently replayed
    with pytest.raises(RunLogError, match=r"meta.robot_sha256: the given robot .*xu2008.toml has sha256"):
        replay_runlog(log, robot=ROBOTS_DIR / "xu2008.toml")


def test_changed_or_moved_robot_file(tmp_path, capsys):
    """A robot file edited after the run is refused (sha256), a moved one is not found; the CLI's
    --robot points at the moved copy, and only an unchanged copy is accepted."""
    _, log = heavy_plan_in(tmp_path)
    rl = runlog.load(log)
    robot_file = Path(rl.robot_path)
    moved = tmp_path / "moved.toml"
    out = tmp_path / "sim"
    saved = robot_file.read_text()
    robot_file.write_text(saved.replace("mass = 500.0", "mass = 501.0", 1))
    assert symgen_main(["simulate", "--runlog", str(log), "--out", str(out), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert f"{log}: meta.robot_sha256: the robot file {robot_file}" in err and "changed since the run" in err
    robot_file.rename(moved)
    assert symgen_main(["simulate", "--runlog", str(log.parent), "--out", str(out), "--no-figures"]) == 2
    assert f"{log}: meta.robot_path: robot file {robot_file} does not exist" in capsys.readouterr().err
    assert symgen_main(["simulate", "--runlog", str(log), "--robot", str(moved), "--out", str(out),
                        "--no-figures"]) == 2          # moved, but still the edited content
    assert "meta.robot_sha256: the given robot" in capsys.readouterr().err
    moved.write_text(saved)                               # the original content, elsewhere
    assert symgen_main(["simulate", "--runlog", str(log), "--robot", str(moved), "--out", str(out),
                        "--no-figures"]) == 0
    s = json.loads((out / REPLAY_SUMMARY).read_text())
    assert s["robot_source"] == str(moved) and s["robot_sha256"] == rl.robot_sha256
    assert not out.joinpath("replay_joints.png").exists()


def test_c_backend_run_log(tmp_path):
    """A C-backend run log replays like the Python reference's (in memory, as a mapping; the
    first 4 s of paper-4.3)."""
    sc = load_scenario("paper-4.3")
    logs = {b: runlog.make(run_backend(sc, b, build_dir=tmp_path / "build"), robot=sc.robot, scenario=sc,
                           backend=b).head(401) for b in ("python", "c")}
    rows = {r["run"]: r for r in replay_all(logs, tmp_path / "replay", figures=False, verbose=False)}
    assert all("error" not in r for r in rows.values()), rows
    py, c = rows["python"], rows["c"]
    assert c["producer"] == "c" and c["mode"] == 2 and c["rows"] == 401 and c["trajectory_complete"]
    assert 0 < c["max_base_attitude_diff_deg"] <= BASE_TOL_DEG[0.01]
    # the two planners agree to round-off, so do their replays
    assert c["max_base_attitude_diff_deg"] == pytest.approx(py["max_base_attitude_diff_deg"], rel=1e-6)
    assert (tmp_path / "replay" / "c" / REPLAY_SUMMARY).is_file()


# ------------------------------------------------------------------ physics settings


def truncated(plan_dir: Path, rows: int):
    """The run log of a plan with only its first `rows` rows (in memory)."""
    return runlog.load(plan_dir).head(rows)


def test_physics_converged(runs, tmp_path):
    """On the first 5 s of paper-4.1 (the base turns): physics step 1e-3 vs 2.5e-3, own RK4
    vs MuJoCo's mj_step (torque held over the step), spline vs Hermite interpolation all give
    the same base attitude far below the planner's difference."""
    rl = truncated(runs[0.01]["plans"] / RUNS[1], 501)
    ref = replay_runlog(rl)
    assert ref.summary["interpolation"] == "spline" and ref.summary["physics_steps"] == 5000
    assert ref.summary["max_base_attitude_change_sim_deg"] > 0.5
    variants = {
        "coarse step": replay_runlog(rl, physics_dt=2.5e-3),
        "mj_step": replay_runlog(rl, integrator="mujoco"),
        "hermite": replay_runlog(rl, interpolation="hermite"),
    }
    for name, res in variants.items():
        d = np.degrees(2 * np.arcsin(np.minimum(1.0, np.linalg.norm(
            [quat_mul(a, b * [1, -1, -1, -1])[1:] for a, b in zip(res.sim["quat"], ref.sim["quat"])], axis=1))))
        # measured: 2e-10 (coarse step), 3e-6 (mj_step: the zero-order hold), 6e-11 (hermite) deg
        assert d.max() <= 0.05 * ref.summary["max_base_attitude_diff_deg"], (name, d.max())
        assert d.max() <= (1e-5 if name == "mj_step" else 1e-8), (name, d.max())
        assert res.summary["max_linear_momentum"] <= MOMENTUM_ABS_TOL


def nlp_like_trajectory(folder: Path, n_int: int = 40, t_f: float = 8.0) -> Path:
    """A run log (folder/runlog.npz, backend "nlp") the way the NLP transcription defines it: piecewise-constant joint
    accelerations (theta piecewise quadratic, rates C0), start and end at rest, the base
    quaternion from w_0 = J_lm_w qdot integrated with RK4 (20 steps per interval)."""
    robot = symgen.load_robot("xu2008")
    model = symgen.build(robot)
    n = robot.n
    t = np.linspace(0.0, t_f, n_int + 1)
    h = t_f / n_int
    amp = np.radians([6.0, -8.0, 9.0, 5.0, -7.0, 9.5])
    qdot = amp * np.sin(np.pi * t / t_f)[:, None] ** 2
    theta = np.zeros((n_int + 1, n))
    theta[0] = np.radians([0.0, 47.72, -43.82, 0.0, -93.91, 0.0])
    for k in range(n_int):
        theta[k + 1] = theta[k] + 0.5 * h * (qdot[k] + qdot[k + 1])
    quat = np.zeros((n_int + 1, 4))
    quat[0] = [1.0, 0.0, 0.0, 0.0]

    def qrate(q, tt, k):
        s = tt - t[k]
        u = (qdot[k + 1] - qdot[k]) / h
        th, thd = theta[k] + qdot[k] * s + 0.5 * u * s * s, qdot[k] + u * s
        w = np.array(model.Jlm_w(q, th)) @ thd
        return 0.5 * quat_mul(np.concatenate([[0.0], w]), q)

    for k in range(n_int):
        q, m = quat[k].copy(), 20
        for j in range(m):
            tt, dd = t[k] + j * h / m, h / m
            k1 = qrate(q, tt, k)
            k2 = qrate(q + 0.5 * dd * k1, tt + 0.5 * dd, k)
            k3 = qrate(q + 0.5 * dd * k2, tt + 0.5 * dd, k)
            k4 = qrate(q + dd * k3, tt + dd, k)
            q = q + dd / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        quat[k + 1] = q / np.linalg.norm(q)
    K = n_int + 1
    p_e, R_e = np.zeros((K, 3)), np.zeros((K, 3, 3))
    for k in range(K):
        fk = model.fk(quat=quat[k], theta=theta[k])
        p_e[k], R_e[k] = np.array(fk["p_e"]).ravel(), np.array(fk["R_e"])
    # the task-space entries replay does not read: the path is the pose itself, b = Aqdot = 0
    log = {"t": t, "status": np.zeros(K, dtype=int), "theta": theta, "qdot": qdot, "quat": quat,
           "p_e": p_e, "R_e": R_e, "b": np.zeros((K, 6)), "Aqdot": np.zeros((K, 6)), "lam": np.zeros(K),
           "sigma": np.ones(K), "singular": np.zeros(K, dtype=int), "p_d": p_e, "R_d": R_e}
    return runlog.save(folder / "runlog.npz", log, robot=robot, scenario="nlp-like", backend="nlp",
                       dt=t_f / n_int / 20, mode=1)


def test_nlp_piecewise_quadratic_replay(tmp_path):
    """A piecewise-quadratic (NLP-style) trajectory is replayed on its exact joint path
    (auto -> Hermite with the logged rates), so MuJoCo and the RK4-integrated prediction
    agree to integration accuracy, not just to the Euler planner's O(dt)."""
    log = nlp_like_trajectory(tmp_path / "nlp")
    res = replay_runlog(log, tmp_path / "nlp_replay", figures=False)
    s = res.summary
    assert s["interpolation"] == "hermite" and s["producer"] == "nlp" and s["scenario"] == "nlp-like"
    assert s["max_base_attitude_change_sim_deg"] > 0.3
    assert s["max_base_attitude_diff_deg"] <= 1e-7, s["max_base_attitude_diff_deg"]
    assert s["max_ee_position_diff_m"] <= 1e-8
    assert s["max_linear_momentum_rel"] <= MOMENTUM_REL_TOL and s["max_angular_momentum_rel"] <= MOMENTUM_REL_TOL
    assert (tmp_path / "nlp_replay" / REPLAY_SUMMARY).is_file()


# ------------------------------------------------------------------ command line, outputs, demo


def test_cli_simulate_outputs(runs, tmp_path, capsys):
    log = runlog.save(tmp_path / "m3_3s", truncated(runs[0.01]["plans"] / RUNS[3], 301))
    out = tmp_path / "sim"
    assert symgen_main(["simulate", "--runlog", str(log.parent), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "max base attitude diff [deg]" in printed
    s = json.loads((out / REPLAY_SUMMARY).read_text())
    for key in ("max_base_attitude_diff_deg", "max_ee_position_diff_m", "max_linear_momentum",
                "max_angular_momentum", "max_joint_tracking_error", "scenario", "robot_sha256"):
        assert key in s
    assert s["scenario"] == RUNS[3] and s["rows"] == 301 and s["runlog"] == str(log)
    assert s["joint_units"] == ["deg"] * 6
    header = (out / REPLAY_CSV).read_text().splitlines()[0].split(",")
    for c in ("t", "q_w", "base_att_diff_deg", "ee_pos_diff_m", "P_x", "L_z", "theta_err_6", "tau_1"):
        assert c in header
    data = np.loadtxt(out / REPLAY_CSV, delimiter=",", skiprows=1)
    assert data.shape == (301, len(header)) and np.isfinite(data).all()
    theta = runlog.load(log).theta
    np.testing.assert_allclose(data[:, 1:7], np.degrees(theta), atol=1e-9)   # joints shown in deg
    for png in ("replay_base_attitude.png", "replay_end_effector.png", "replay_momentum.png", "replay_joints.png"):
        assert (out / png).stat().st_size > 10_000


def test_robot_given_by_its_shipped_name_beside_a_folder_of_that_name(runs, tmp_path, capsys, monkeypatch):
    """`simulate --robot xu2008` where the current folder holds a folder xu2008 (a `symgen
    generate xu2008 --out xu2008`) said "xu2008 is a folder, not a robot file": a bare
    shipped name is the shipped robot, as for every other command."""
    log = runlog.save(tmp_path / "m3", truncated(runs[0.01]["plans"] / RUNS[3], 21))
    monkeypatch.chdir(tmp_path)
    (tmp_path / "xu2008").mkdir()
    assert symgen_main(["simulate", "--runlog", str(log), "--robot", "xu2008", "--out", "sim", "--no-figures"]) == 0, \
        capsys.readouterr().err
    assert json.loads((tmp_path / "sim" / REPLAY_SUMMARY).read_text())["robot_source"].endswith("robots/xu2008.toml")


def test_cli_refuses_what_is_not_a_run_log(runs, tmp_path, capsys):
    """The CSV is for people: a trajectory.csv, a plan folder without runlog.npz, a missing
    file and a one-row run log all exit 2 with one line naming the file."""
    csv = tmp_path / "trajectory.csv"
    csv.write_text("t,theta_1\n0,0\n1,0\n")
    x = str(tmp_path / "x")
    assert symgen_main(["simulate", "--runlog", str(csv), "--out", x]) == 2
    assert f"symgen simulate: {csv}: <file>: not an .npz archive" in capsys.readouterr().err
    assert symgen_main(["simulate", "--runlog", str(tmp_path), "--out", x]) == 2
    assert f"{tmp_path / 'runlog.npz'}: <file>: no such file" in capsys.readouterr().err
    one = runlog.save(tmp_path / "one.npz", truncated(runs[0.01]["plans"] / RUNS[3], 1))
    assert symgen_main(["simulate", "--runlog", str(one), "--out", x]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{one}: t: 1 row: replay needs at least two" in err
    with pytest.raises(RunLogError, match="carries no robot"):
        load_trajectory(runlog.load(one, check_robot_file=False))


def test_demo_table(runs, capsys):
    out = runs[0.01]["out"]
    table = (out / "replay_table.md").read_text()
    for name in RUNS.values():
        assert name in table
    rows = json.loads((out / "replay_table.json").read_text())
    assert {r["run"] for r in rows} == set(RUNS.values())
    from symgen.replay.demo import format_table

    assert format_table(rows).count("\n") == len(rows) + 1


def test_initial_state_matches_first_row(runs):
    """Base attitude of the first row, system CoM at the origin, zero momentum at t = 0."""
    traj, robot = load_trajectory(runs[0.01]["plans"] / RUNS[1] / "runlog.npz")
    res = replay_trajectory(traj.head(3), robot)
    assert np.allclose(res.sim["quat"][0], traj.quat[0], atol=1e-15)
    assert np.allclose(res.sim["theta"][0], traj.theta[0], atol=1e-15)
    assert np.linalg.norm(res.sim["com"][0]) <= 1e-15
    assert np.linalg.norm(res.sim["P"][0]) == 0.0 and np.linalg.norm(res.sim["L"][0]) == 0.0
    assert np.linalg.norm(res.sim["p_e"][0] - traj.p_e[0]) <= 1e-12


def test_cli_bad_gains_and_a_diverging_mujoco_step(runs, tmp_path, capsys, monkeypatch):
    """NaN, infinite or negative gains and an infinite physics step are one line (a NaN gain
    was a traceback); gains too stiff for MuJoCo's own integrator, which resets the state and
    goes on, are a divergence (was a perfect-looking replay: zero momentum, the joints reset),
    and its warnings do not land in MUJOCO_LOG.TXT in the user's folder."""
    log = runlog.save(tmp_path / "m3_1s", truncated(runs[0.01]["plans"] / RUNS[3], 101))
    monkeypatch.chdir(tmp_path)
    for opts, needle in ((["--kp", "nan"], "kp (--kp) must be finite"), (["--kd", "inf"], "kd (--kd) must be finite"),
                         (["--kp", "-100"], ">= 0"), (["--physics-dt", "inf"], "physics_dt (--physics-dt)")):
        assert symgen_main(["simulate", "--runlog", str(log), "--out", str(tmp_path / "a"), "--no-figures", *opts]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and needle in err and "Traceback" not in err, err
    assert not (tmp_path / "a").exists()
    rc = symgen_main(["simulate", "--runlog", str(log), "--out", str(tmp_path / "b"), "--no-figures",
                      "--integrator", "mujoco", "--kd", "1e9"])
    err = capsys.readouterr().err
    assert rc == 2 and "diverged" in err and "reset the state" in err and err.count("\n") == 1, err
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_a_fifo_under_a_name_simulate_reads_back_is_refused_at_once(heavy_plan, tmp_path):
    """A FIFO named replay_summary.json in --out: simulate read it (is the folder a previous
    replay's?) with a plain open and blocked for good. One line naming it, exit 2, the folder
    as it was."""
    from _helpers import folder_state, symgen_subprocess

    folder, log = heavy_plan
    out = tmp_path / "s"
    out.mkdir()
    os.mkfifo(out / "replay_summary.json")
    before = folder_state(out)
    res = symgen_subprocess(["simulate", "--runlog", log.parent, "--out", out, "--no-figures"])
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    assert err[0].startswith(f"symgen simulate: {out / 'replay_summary.json'}: is not a regular file (a named "
                             "pipe"), err
    assert folder_state(out) == before
