"""The stop report (symgen.planning.stops, summary.json "stop") names column i's joint: the
i-th independent joint, by its own name, not link i (a URDF's mimic joints and fixed links
have no column, so link i is another joint from the first mimic on)."""
from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

from symgen.planning import stops
from symgen.robot import load_robot

URDF = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"


def test_stop_names_the_columns_joint(tmp_path):
    # small_tree: links upper, fore, slider, finger (a mimic of shoulder); columns shoulder,
    # elbow, slide
    robot = load_robot(URDF)
    sc = SimpleNamespace(robot=robot)
    names = [stops._joint(sc, i)["name"] for i in range(robot.n)]
    assert names == robot.joint_names == ["shoulder", "elbow", "slide"]
    assert [stops._joint(sc, i)["index"] for i in range(robot.n)] == [1, 2, 3]
    assert [stops._joint(sc, i)["kind"] for i in range(robot.n)] == [k.name for k in robot.joint_kinds]
    # the link names are not the joints' (URDF: a link is named for itself, not its joint)
    assert [l.name for l in robot.links[:3]] != names
