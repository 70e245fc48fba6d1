"""Real URDF files from the example-robot-data package, mounted on a spacecraft base.

`spacecraft_urdf(src, out)` writes a copy of URDF `src` with a new root link "spacecraft"
(SPACECRAFT_MASS kg, a full inertia tensor, its CoM off the link origin and its inertial
frame rotated) holding the original root through a fixed joint "mount" (a translation and
rotation), <visual> and <collision> removed (no meshes are needed), a link called "world"
renamed "world_link" (MuJoCo's URDF import makes a link of that name its world body), and a MuJoCo extension
element keeping every link a body (fusestatic="false") and taking inertia only from
<inertial> (inertiafromgeom="false"). symgen, Pinocchio and MuJoCo all load that one file.
"""
from __future__ import annotations

from pathlib import Path

def _robots_dir() -> Path | None:
    """The robots folder the example-robot-data wheel installs (it has no Python module)."""
    from importlib import metadata

    try:
        d = Path(metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots"))
    except metadata.PackageNotFoundError:
        return None
    return d if d.is_dir() else None


ROBOTS_DIR = _robots_dir()

SPACECRAFT_MASS = 800.0
SPACECRAFT = f"""
  <link name="spacecraft">
    <inertial>
      <origin xyz="0.05 -0.02 -0.4" rpy="0.1 -0.2 0.3"/>
      <mass value="{SPACECRAFT_MASS}"/>
      <inertia ixx="310.0" iyy="280.0" izz="330.0" ixy="2.6" ixz="3.7" iyz="-2.9"/>
    </inertial>
  </link>
  <joint name="mount" type="fixed">
    <parent link="spacecraft"/>
    <child link="{{root}}"/>
    <origin xyz="0.6 0.1 0.7" rpy="0.3 0.2 -0.5"/>
  </joint>
"""
MUJOCO_EXT = '<mujoco><compiler fusestatic="false" inertiafromgeom="false" discardvisual="true" balanceinertia="false"/></mujoco>'

# (id, file under the example-robot-data robots folder, end effectors or None = default)
REAL_ROBOTS = [
    ("ur5", "ur_description/urdf/ur5_robot.urdf", ["ee_link"]),
    ("panda", "panda_description/urdf/panda.urdf", ["panda_hand", "panda_leftfinger", "panda_rightfinger"]),
    ("baxter", "baxter_description/urdf/baxter.urdf", ["left_gripper", "right_gripper", "l_gripper_r_finger", "head"]),
]
# Compared with Pinocchio only: MuJoCo refuses one of PR2's links (sensor_mount_link, fixed
# to the head, so merged into a body by symgen and Pinocchio) as violating A + B >= C.
PINOCCHIO_ONLY = [
    ("pr2", "pr2_description/urdf/pr2.urdf", ["l_gripper_tool_frame", "r_gripper_tool_frame"]),
]


def urdf_path(rel: str) -> Path | None:
    if ROBOTS_DIR is None:
        return None
    p = ROBOTS_DIR / rel
    return p if p.is_file() else None


def spacecraft_urdf(src: Path, out: Path) -> Path:
    from lxml import etree

    tree = etree.parse(str(src))
    root_el = tree.getroot()
    for el in list(root_el.iter("visual", "collision", "gazebo")):
        el.getparent().remove(el)
    for el in root_el.iter("link", "parent", "child"):
        if el.get("name" if el.tag == "link" else "link") == "world":
            el.set("name" if el.tag == "link" else "link", "world_link")
    children = {j.find("child").get("link") for j in root_el.iter("joint") if j.find("child") is not None}
    links = [l.get("name") for l in root_el.findall("link")]
    root = next(l for l in links if l not in children)
    extra = etree.fromstring(f"<x>{SPACECRAFT.format(root=root)}{MUJOCO_EXT}</x>")
    for i, el in enumerate(extra):
        root_el.insert(i, el)
    out.write_bytes(etree.tostring(tree, pretty_print=True, xml_declaration=True, encoding="utf-8"))
    return out
