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
    s2 = replay_runlog(runlog.make(moved, robot=sc.robot, scenario=sc, backend="c"), figures=False).summary
    assert s2["max_ee_position_diff_m"] > 9e-3, s2
