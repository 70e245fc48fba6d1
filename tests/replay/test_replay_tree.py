"""MuJoCo replay of a tree robot's plan (issue 11 point 5): the dual-arm robot's both-poses
plan (mode 8, base free) replayed with computed torque, the base left free. The physics
must follow the plan: base attitude within 1e-2 deg, both tools within 1e-4 m (the
shipped 20 s run measures 1.4e-4 deg and 4.2e-6 m in `make demo`), zero momentum kept
(|P|, |L| < 1e-9), and the comparison covers both end effectors (a plan whose second
tool is moved is caught)."""
from __future__ import annotations

import numpy as np

from symgen import runlog
from symgen.planning import backends
from symgen.planning.scenario import SCENARIOS_DIR, parse_scenario_text
from symgen.replay import replay_runlog

TEXT = (SCENARIOS_DIR / "dualarm-dual-pose.toml").read_text().replace("t_f = 20.0", "t_f = 2.0").replace(
    "t_s = 5.0", "t_s = 0.5")


def test_dual_arm_plan_replays_in_mujoco(tmp_path):
    sc = parse_scenario_text(TEXT, str(SCENARIOS_DIR / "dualarm-dual-pose.toml"), SCENARIOS_DIR)
    log = backends.run(sc, "c")
    rl = runlog.make(log, robot=sc.robot, scenario=sc, backend="c")
    s = replay_runlog(rl, tmp_path / "replay", figures=False).summary
    assert s["trajectory_complete"] is True
    assert s["max_base_attitude_diff_deg"] < 1e-2, s
    assert s["max_ee_position_diff_m"] < 1e-4, s
    assert s["max_linear_momentum"] < 1e-9 and s["max_angular_momentum"] < 1e-9, s
    # the comparison reads the second tool too: move it in the plan and the difference shows
    moved = dict(log)
    moved["p_e_ee"] = np.array(log["p_e_ee"])
    moved["p_e_ee"][:, 1, 0] += 0.01
    s2 = replay_runlog(runlog.make(moved, robot=sc.robot, scenario=sc, backend="c"), tmp_path / "moved",
                       figures=False).summary
    assert s2["max_ee_position_diff_m"] > 9e-3, s2
    # and says which one: each end effector's own maxima
    assert list(s2["end_effectors"]) == list(sc.robot.end_effectors)
    first, second = (s2["end_effectors"][name] for name in sc.robot.end_effectors)
    assert first["max_position_diff_m"] < 1e-4 < 9e-3 < second["max_position_diff_m"], s2["end_effectors"]
    assert s["end_effectors"][sc.robot.end_effectors[1]]["max_position_diff_m"] < 1e-4
    # replay.csv has each end effector's pose and differences (it had the first one's pose only)
    a, b = sc.robot.end_effectors
    for folder, worst_second in (("replay", 1e-4), ("moved", 9e-3)):
        path = tmp_path / folder / "replay.csv"
        header = path.read_text().splitlines()[0].split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1)
        col = {c: data[:, i] for i, c in enumerate(header)}
        assert len(header) == len(set(header)) and data.shape[1] == len(header)
        for e, name in enumerate((a, b)):   # the sim's poses: the plan's within the replay's accuracy
            for i, c in enumerate("xyz"):
                np.testing.assert_allclose(col[f"pe_{name}_{c}"], rl["p_e_ee"][:, e, i], atol=1e-4)
        assert col[f"ee_{a}_pos_diff_m"].max() < 1e-4
        assert (col[f"ee_{b}_pos_diff_m"].max() > 9e-3) == (worst_second > 1e-4)
        np.testing.assert_array_equal(col["ee_pos_diff_m"], np.maximum(col[f"ee_{a}_pos_diff_m"],
                                                                        col[f"ee_{b}_pos_diff_m"]))
        for c in ("x", "y", "z"):   # the unnamed pose columns are the first end effector's
            np.testing.assert_array_equal(col[f"pe_{c}"], col[f"pe_{a}_{c}"])
            np.testing.assert_allclose(col[f"ee_{c}_deg"], col[f"ee_{a}_{c}_deg"], atol=1e-12)
        assert np.abs(col[f"ee_{a}_z_deg"] - col[f"ee_{b}_z_deg"]).max() > 1.0   # two tools, two poses


DATA = SCENARIOS_DIR.parents[1] / "tests" / "data"


def _replay_of(tmp_path, text, name):
    sc = parse_scenario_text(text, str(tmp_path / f"{name}.toml"), DATA)
    log = backends.run(sc, "c")
    assert int(log["status"][-1]) == 0, name
    rl = runlog.make(log, robot=sc.robot, scenario=sc, backend="c")
    return replay_runlog(rl, tmp_path / name, figures=False).summary


def test_a_mimic_joint_and_a_robot_file_not_in_depth_first_order_replay(tmp_path):
    """The replay read MuJoCo's qpos[7:] as theta: a robot with a mimic joint (one MuJoCo
    coordinate per link, more than theta's) crashed ("could not broadcast (12,) into (14,)"),
    and a TOML tree listing its links in another order than depth-first (MuJoCo numbers the
    bodies depth-first) was driven along the wrong joints (EE 0.4 m, 85 deg off, no error)."""
    mimic = _replay_of(tmp_path, (
        f'name = "mimic"\nrobot = "{DATA / "urdf" / "small_tree.urdf"}"\nend_effectors = ["finger"]\nmode = 1\n'
        "[initial]\ntheta_deg = [10.0, 20.0, 0.05]\n[target]\nposition_displacement = [0.0, 0.0, -0.01]\n"
        "orientation_euler_zyx_deg = [0.0, 0.0, 0.0]\n"
        "[timing]\nt_f = 0.5\nt_s = 0.1\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.05\nepsilon = 1e-3\n'), "mimic")
    order = _replay_of(tmp_path, (
        'name = "order"\nrobot = "tree_not_depth_first.toml"\nmode = 1\n'
        "[initial]\ntheta_deg = [10.0, 20.0, 30.0, 0.05, 20.0, 30.0, 20.0, 30.0]\n"
        "[target]\nposition_displacement = [-0.05, 0.04, -0.06]\norientation_euler_zyx_deg = [-5.0, -25.0, -40.0]\n"
        "[timing]\nt_f = 1.0\nt_s = 0.25\ndt = 0.01\n"
        '[solver]\ndamping = "constant"\nlambda = 0.001\nepsilon = 1e-3\nintegrator = "rk4"\n'), "order")
    for s in (mimic, order):
        assert s["max_joint_tracking_error"] < 1e-6, s
        assert s["max_base_attitude_diff_deg"] < 1e-2 and s["max_ee_position_diff_m"] < 1e-4, s
        assert s["max_linear_momentum"] < 1e-9 and s["max_angular_momentum"] < 1e-9, s
        assert s["constraint_evals"] == 0, s   # the mimic's joint equality is not a limit
