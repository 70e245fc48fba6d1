"""MJCF (MuJoCo XML) export of a Robot, for reference checks and physics replay.

`robot_to_mjcf(robot, timestep=0.001)` returns a self-contained MJCF string:

- zero gravity, RK4 integrator, contacts disabled, angles in radians, no geoms (bodies carry
  explicit `<inertial>` elements only), no damping, armature or friction: the free-floating,
  momentum-conserving system of the symbolic model.
- Names (module constants below):

  ============  =========================================================================
  ``base``      the base body B0; its frame is the base CoM with orientation A_0
                (the inertial `pos` is 0, so the free joint position *is* r_0)
  ``base_free`` the base's free joint: qpos[0:3] = r_0 (world), qpos[3:7] = quaternion of
                A_0 (w x y z); qvel[0:3] = base CoM velocity in world axes,
                qvel[3:6] = base angular velocity in the *base* frame (A_0^T w_0)
  ``link<i>``   body B_i (i = 1..L, the robot's links in order, nested as its tree);
                frame at joint i (p_i; for a prismatic joint the frame slides with the
                joint: p_i + k_i q_i) with orientation A_i, CoM at a_i
  ``joint<i>``  joint i: `hinge` (revolute) or `slide` (prismatic), axis = the link file's
                `axis` in the link frame; q_i, link i's own coordinate, is at
                qpos[jnt_qposadr] (MuJoCo numbers the bodies depth-first as they nest: link
                order when the robot file lists its links depth-first; q = G theta + offset,
                Robot.mimic_map, q = theta for a serial robot without mimic joints)
  ``ee``        site of the end effector (one end effector): position p_e, orientation
                R_e = A_L C_e; with k > 1 end effectors ``ee1`` .. ``ee<k>`` (`ee_site`)
  ============  =========================================================================

- Joint ranges are the robot limits (rad or m), `limited="true"`.
- A mimic link's joint is tied to its master's by a joint equality
  (q = multiplier q_master + offset), so a physics replay keeps it; MujocoReference maps
  theta to the full coordinates with the same constant map instead.

Numbers are written with `repr` (17 significant digits), so the model is exact to double
precision (MuJoCo diagonalises each `fullinertia` itself, which costs round-off only).
"""
from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from .robot import Robot
from .rotations import matrix_to_quat

BASE_BODY = "base"
FREE_JOINT = "base_free"
EE_SITE = "ee"


def link_body(i: int) -> str:
    """Name of body B_i (1-based, as in the paper)."""
    return f"link{i}"


def joint_name(i: int) -> str:
    """Name of joint i (1-based)."""
    return f"joint{i}"


def ee_site(j: int, k: int) -> str:
    """Name of the site of end effector j (0-based) of k."""
    return EE_SITE if k == 1 else f"{EE_SITE}{j + 1}"


def _nums(v) -> str:
    return " ".join(repr(float(x)) for x in np.asarray(v, dtype=float).ravel())


def _quat(rot: np.ndarray) -> str:
    return _nums(matrix_to_quat(np.asarray(rot, dtype=float)))


def _fullinertia(m: np.ndarray) -> str:
    # MuJoCo order: ixx iyy izz ixy ixz iyz (about the CoM, axes of the body frame)
    return _nums([m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[0, 2], m[1, 2]])


def _inertial(pos, body) -> str:
    return (f'<inertial pos="{_nums(pos)}" mass="{float(body.mass)!r}" '
            f'fullinertia="{_fullinertia(body.inertia)}"/>')


def _mjcf_joint_type(link) -> str:
    """MuJoCo's one-coordinate joints: `hinge` rotates about the axis, `slide` translates."""
    kind = link.kind
    if kind.rotates != kind.translates:
        return "hinge" if kind.rotates else "slide"
    raise ValueError(f"link {link.name!r}: MuJoCo has no single joint for joint kind {kind.name!r}")


def robot_to_mjcf(robot: Robot, timestep: float = 0.001) -> str:
    """The MJCF text of `robot` (see the module docstring for the names and conventions)."""
    if not timestep > 0:
        raise ValueError(f"timestep must be > 0, got {timestep!r}")
    out = [
        f"<mujoco model={quoteattr(robot.name or 'robot')}>",
        '  <compiler angle="radian" autolimits="true" alignfree="false"/>',
        f'  <option timestep="{float(timestep)!r}" gravity="0 0 0" integrator="RK4">',
        '    <flag contact="disable"/>',
        "  </option>",
        "  <worldbody>",
        f'    <body name="{BASE_BODY}" pos="0 0 0">',
        f'      <freejoint name="{FREE_JOINT}"/>',
        "      " + _inertial(np.zeros(3), robot.base),
    ]
    tree = robot.tree
    ees = robot.end_effector_frames
    sites = {i: [] for i in range(-1, len(robot.links))}
    for j, e in enumerate(ees):
        sites[e.link].append((j, e))

    def site_lines(body: int, com, indent: str) -> list[str]:
        return [f'{indent}<site name="{ee_site(j, len(ees))}" pos="{_nums(np.asarray(com) + e.offset)}" '
                f'quat="{_quat(e.rotation)}"/>' for j, e in sites[body]]

    def body_lines(i: int, indent: str) -> list[str]:
        link = robot.links[i]
        par = tree.parents[i]
        offset = tree.attach[i] + (np.asarray(robot.links[par].a) if par >= 0 else 0.0)  # in the parent body frame
        lo, hi = link.limits
        lines = [
            f'{indent}<body name="{link_body(i + 1)}" pos="{_nums(offset)}" quat="{_quat(link.rotation)}">',
            f'{indent}  <joint name="{joint_name(i + 1)}" type="{_mjcf_joint_type(link)}" pos="0 0 0" '
            f'axis="{_nums(link.axis)}" limited="true" range="{float(lo)!r} {float(hi)!r}"/>',
            f"{indent}  " + _inertial(link.a, link.body),
        ]
        for c in tree.children[i]:
            lines += body_lines(c, indent + "  ")
        lines += site_lines(i, link.a, indent + "  ")
        return lines + [f"{indent}</body>"]

    for c in tree.children[-1]:
        out += body_lines(c, "      ")
    out += site_lines(-1, np.zeros(3), "      ")
    out.append("    </body>")
    out += ["  </worldbody>"]
    mimics = [(i, l.mimic) for i, l in enumerate(robot.links) if l.mimic is not None]
    if mimics:
        out.append("  <equality>")
        out += [f'    <joint joint1="{joint_name(i + 1)}" joint2="{joint_name(m.master + 1)}" '
                f'polycoef="{float(m.offset)!r} {float(m.multiplier)!r} 0 0 0"/>' for i, m in mimics]
        out.append("  </equality>")
    out += ["</mujoco>", ""]
    return "\n".join(out)
