"""Campaign configs are validated in full before anything runs: each problem one line
naming the file, the field and why."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from symgen.campaign.config import CampaignConfigError, load_config
from symgen.campaign.runner import draw

from conftest import DISPERSED, write_config


def test_shipped_config_loads():
    cfg = load_config("paper-4.3-dispersion")
    assert cfg.runs == 10000 and cfg.scenario.mode == 2
    assert set(cfg.dispersions) == {"initial.theta_deg", "payload.mass_kg"}


BAD = [
    ("runs = 0\n", "runs", "must be in 1.."),
    ("colour = 1\n", "colour", "unknown field"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"gauss\", mean = 0, std = 1 }\n", "dispersion.initial.theta_deg.dist", "must be one of"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"uniform\", low = 2, high = 1 }\n", "dispersion.initial.theta_deg.low", "below high"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"uniform\", low = [1, 2], high = 3 }\n", "dispersion.initial.theta_deg.low", "6 numbers"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"normal\", mean = 0 }\n", "dispersion.initial.theta_deg.std", "needs std"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"normal\", mean = 0, std = -1 }\n", "dispersion.initial.theta_deg.std", "> 0"),
    ("[dispersion.initial]\ntheta_deg = { dist = \"truncnormal\", mean = 0, std = 1, low = 8, high = 9 }\n", "dispersion.initial.theta_deg", "mass"),
    ("[dispersion.initial]\nspeed = { dist = \"normal\", mean = 0, std = 1 }\n", "dispersion.initial.speed", "unknown field"),
    ("[dispersion.weather]\nwind = 1\n", "dispersion.weather", "unknown group"),
    ("[dispersion.target]\nposition_m = { shape = \"cube\", radius = 1 }\n", "dispersion.target.position_m.shape", "must be one of"),
    ("[dispersion.target]\norientation_deg = { shape = \"ball\", radius = 1 }\n", "dispersion.target.orientation_deg", "do not track"),
    ("[dispersion.payload]\nmass_rel = { dist = \"uniform\", low = -0.1, high = 0.1 }\n", "dispersion.payload.mass_rel", "[payload]"),
    ("[dispersion.mass_error]\nmass_rel = { dist = \"uniform\", low = -0.1, high = 0.1 }\n", "dispersion.mass_error.mass_rel", "replay"),
    ("[dispersion.solver]\nlambda = { dist = \"uniform\", low = 0.0, high = 0.1 }\n", "dispersion.solver.lambda", "constant"),
    ("[dispersion.solver]\nepsilon = { dist = \"normal\", mean = 1e-4, std = 1e-5 }\n", "dispersion.solver.epsilon", "every draw"),
    ("[dispersion.timing]\ndt = { dist = \"choice\", values = [0.01, 5.0] }\n", "dispersion.timing.dt", "above t_f"),
    ("[dispersion]\nmode = { dist = \"choice\", values = [2, 9] }\n", "dispersion.mode.values", "mode ids"),
    ("[dispersion]\nmode = { dist = \"choice\", values = [2, 7] }\n", "dispersion.mode.values", "mode ids [1, 2, 3, 4, 5]"),
    ("[dispersion]\nmode = { dist = \"uniform\", low = 1, high = 5 }\n", "dispersion.mode.dist", "choice"),
    ("[payload]\nmass = -1.0\n", "payload.mass", ">= 0"),
    ("[payload]\nmass = 1.0\nplanner = \"guess\"\n", "payload.planner", "drawn"),
    ("[replay]\nenabled = \"yes\"\n", "replay.enabled", "true or false"),
]


@pytest.mark.parametrize("extra, field, why", BAD, ids=[b[1] for b in BAD])
def test_bad_config_names_file_field_and_why(config_dir, extra, field, why):
    body = extra if extra.startswith("[") else ""
    path = write_config(config_dir, body)
    if not extra.startswith("["):   # a top-level override
        text = path.read_text()
        key = extra.split("=")[0].strip()
        lines = [l for l in text.splitlines() if not l.startswith(key + " ")]
        path.write_text("\n".join([extra.strip()] + lines) + "\n")
    with pytest.raises(CampaignConfigError) as e:
        load_config(path)
    lines = [l.strip() for l in str(e.value).splitlines()[1:]]
    hit = [l for l in lines if l.startswith(f"{path}: {field}:")]
    assert hit, str(e.value)
    assert why in hit[0], hit[0]


def test_bad_base_scenario_is_reported_in_the_config(config_dir):
    path = write_config(config_dir)
    (config_dir / "short-4.3.toml").write_text((config_dir / "short-4.3.toml").read_text().replace("dt = 0.01", "dt = -1"))
    with pytest.raises(CampaignConfigError, match=r"scenario: the base scenario is invalid: .*timing.dt"):
        load_config(path)


def test_every_problem_reported_at_once(config_dir):
    path = write_config(config_dir, "[dispersion.initial]\ntheta_deg = { dist = \"uniform\", low = 2, high = 1 }\n"
                                    "[dispersion.timing]\ndt = { dist = \"normal\", mean = 0.01, std = 0.001 }\n")
    with pytest.raises(CampaignConfigError) as e:
        load_config(path)
    assert len(e.value.problems) == 2


def test_a_refused_payload_field_is_the_only_line(config_dir):
    """A negative payload.mass_quantum also gave "dispersion.payload.mass_kg: needs a
    [payload] table" (an audit), the table being there; a mode id was shown as 42.0."""
    path = write_config(config_dir)
    path.write_text(path.read_text().replace("mass_quantum = 0.02", "mass_quantum = -0.1"))
    with pytest.raises(CampaignConfigError) as e:
        load_config(path)
    assert [f for f, _ in e.value.problems] == ["payload.mass_quantum"], e.value.problems
    path = write_config(config_dir, "[dispersion]\nmode = { dist = \"choice\", values = [1, 42] }\n")
    with pytest.raises(CampaignConfigError, match=r"must be mode ids \[1, 2, 3, 4, 5\], got \[1, 42\]"):
        load_config(path)


def test_draws_depend_only_on_seed_and_index(config_dir):
    a = load_config(write_config(config_dir / "a", runs=10, seed=5))
    b = load_config(write_config(config_dir / "b", runs=1000, seed=5))
    c = load_config(write_config(config_dir / "c", runs=10, seed=6))
    for i in (0, 3, 9):
        da, db, dc = draw(a, i), draw(b, i), draw(c, i)
        assert all(np.array_equal(da[k], db[k]) for k in da)
        assert not np.array_equal(da["initial.theta_deg"], dc["initial.theta_deg"])
    assert not np.array_equal(draw(a, 0)["initial.theta_deg"], draw(a, 1)["initial.theta_deg"])


def test_draws_stay_in_their_regions(config_dir):
    cfg = load_config(write_config(config_dir))
    d = [draw(cfg, i) for i in range(300)]
    th = np.array([x["initial.theta_deg"] for x in d])
    base = np.array([x["initial.base_euler_zyx_deg"] for x in d])
    pos = np.array([x["target.position_m"] for x in d])
    assert th.min() >= -2 and th.max() <= 2 and th.std() > 0.5
    assert np.abs(base).max() <= 1.0 and 0.3 < base.std() < 0.6
    assert np.linalg.norm(pos, axis=1).max() <= 0.01


def test_several_end_effectors_are_refused_with_one_line():
    """A campaign disperses and ranks one end effector's target: the dual-arm robot (k = 2)
    gets one line on the scenario field saying why, before anything is drawn or written. A
    URDF tree of one end effector runs, with a payload and mass errors too
    (tests/campaign/test_models.py, test_urdf_campaign.py)."""
    from symgen.campaign.config import CampaignConfigError, parse_config_text, robot_problem
    from symgen.robot import load_robot

    text = 'name = "da"\nscenario = "dualarm-dual-pose"\nruns = 2\nseed = 1\n'
    with pytest.raises(CampaignConfigError) as e:
        parse_config_text(text)
    problems = dict(e.value.problems)
    assert list(problems) == ["scenario"], e.value.problems
    line = problems["scenario"]
    assert "dualarm" in line and "2 end effectors (left_tool, right_tool)" in line
    assert "\n" not in line
    urdf = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"
    assert robot_problem(load_robot(urdf, ["tool"])) is None and robot_problem(load_robot("xu2008")) is None
    assert "2 end effectors (fore, finger)" in robot_problem(load_robot(urdf))


def test_an_exact_payload_quantum_is_warned_of(tmp_path):
    """mass_quantum defaults to 0 (exact): with a dispersed payload every run compiled its own
    planner model (24 runs 47.7 s against about 0.1 s a run, one library per run in the
    cache), silently. The config is valid; the campaign says so before it starts."""
    from symgen.campaign.config import warnings

    exact = write_config(tmp_path / "a", """
[payload]
mass = 0.0

[dispersion.payload]
mass_kg = { dist = "uniform", low = 0.0, high = 0.03 }
inertia_rel = { dist = "uniform", low = -0.1, high = 0.1 }
""", runs=2)
    assert [f for f, _ in warnings(load_config(exact))] == ["payload.mass_quantum", "payload.inertia_quantum_rel"]
    assert warnings(load_config(write_config(tmp_path / "b", runs=2))) == []   # quantised: none
    nominal = write_config(tmp_path / "c", """
[payload]
mass = 0.0
planner = "nominal"

[dispersion.payload]
mass_kg = { dist = "uniform", low = 0.0, high = 0.03 }
""", runs=2)
    assert warnings(load_config(nominal)) == []   # the planner's model is the nominal one: no compile per run
