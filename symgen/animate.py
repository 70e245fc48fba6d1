"""`symgen plan --animate`: an animation of a planned run (matplotlib, headless Agg).

Each frame shows, in the inertial frame: the base as a box (the uniform box with the base's
mass and principal moments, turned by the base attitude R_0, with its body axes), the arm
as the polyline base CoM -> joint 1 -> ... -> joint n -> end effector (from the model's fk
at the frame's state), the end-effector path so far, the desired path (dashed) and the
target (a star); the title carries the time and the base's Z-Y-X Euler angles. GIF through
Pillow (always there with matplotlib); MP4 through ffmpeg when it is installed.

    write_animation(path, sc, log, frames=60, fps=15)
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .rotations import matrix_to_euler_zyx, quat_to_matrix

FORMATS = (".gif", ".mp4")
DEFAULT_NAME = "animation.gif"
# the 12 edges of a box, as pairs of corner indices (corners: the sign bits of x, y, z)
_EDGES = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]


class AnimationError(ValueError):
    """An animation that cannot be written here (format, missing writer); one line."""


def check(path: str | Path) -> Path:
    """The animation file's checks that need no run: its format and its writer. Raises
    AnimationError naming the option, the path and the reason."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise AnimationError(f"--animate {path}: unknown format {path.suffix or '(none)'!r} "
                             f"(known: {', '.join(FORMATS)})")
    try:
        import matplotlib
        from matplotlib import animation
    except ImportError:
        raise AnimationError(f"--animate {path}: needs matplotlib: install symgen[plot]") from None
    matplotlib.use("Agg")
    writer = "pillow" if path.suffix.lower() == ".gif" else "ffmpeg"
    if not animation.writers.is_available(writer):
        raise AnimationError(f"--animate {path}: the {writer} writer is not installed"
                             + (" (ffmpeg); write a .gif instead" if writer == "ffmpeg" else ""))
    return path


def base_box_half_sizes(inertia: np.ndarray, mass: float) -> tuple[np.ndarray, np.ndarray]:
    """Half side lengths and axes (columns) of the uniform box with this mass and the
    principal moments of `inertia`: I_x = m (b^2 + c^2) / 12 etc. (sides a, b, c)."""
    moments, axes = np.linalg.eigh(np.asarray(inertia, dtype=float))
    total = moments.sum()
    sides2 = 6.0 * (total - 2.0 * moments) / mass   # a^2 = 6 (I_y + I_z - I_x) / m
    return 0.5 * np.sqrt(np.maximum(sides2, 1e-6 * total / mass)), axes


def frame_indices(steps: int, frames: int) -> np.ndarray:
    """`frames` log rows spread over 0..steps, first and last included."""
    return np.unique(np.linspace(0, steps, max(2, min(frames, steps + 1))).round().astype(int))


def _geometry(sc, log: dict, rows: np.ndarray) -> dict:
    """Per frame: base CoM r_0, R_0, the arm polyline points (3 x (n + 2))."""
    fk = sc.model.fk
    out = {"r_0": [], "R_0": [], "arm": []}
    for k in rows:
        f = fk(quat=log["quat"][k], theta=log["theta"][k])
        r0 = np.asarray(f["r_0"]).ravel()
        pe = np.asarray(f["p_e"]).reshape(3, -1)[:, 0]
        out["r_0"].append(r0)
        out["R_0"].append(np.asarray(f["R_0"]))
        out["arm"].append(np.column_stack([r0, np.asarray(f["p"]), pe]))
    return {k: np.array(v) for k, v in out.items()}


def write_animation(path: str | Path, sc, log: dict, frames: int = 60, fps: int = 15, dpi: int = 80) -> Path:
    """Render the run `log` of scenario `sc` to `path` (.gif or .mp4); returns the path.
    Written to a temporary name beside it, then renamed (no half-written file)."""
    path = check(path)
    import matplotlib.pyplot as plt
    from matplotlib import animation

    steps = len(log["t"]) - 1
    rows = frame_indices(steps, frames)
    geo = _geometry(sc, log, rows)
    half, axes = base_box_half_sizes(sc.robot.base.inertia, sc.robot.base.mass)
    corners = np.array([[(1 if c & 1 else -1) * half[0], (1 if c & 2 else -1) * half[1],
                         (1 if c & 4 else -1) * half[2]] for c in range(8)]) @ axes.T   # base frame
    p_e, p_d = np.asarray(log["p_e"]).reshape(len(log["t"]), 3, -1)[:, :, 0], np.asarray(log["p_d"])
    target = np.asarray(sc.p_target, dtype=float).reshape(3, -1)[:, 0]

    pts = [geo["arm"].transpose(0, 2, 1).reshape(-1, 3), p_e, p_d, target[None, :]]
    pts += [r0 + corners @ R.T for r0, R in zip(geo["r_0"], geo["R_0"])]
    allp = np.vstack(pts)
    center, radius = 0.5 * (allp.min(0) + allp.max(0)), 0.55 * (allp.max(0) - allp.min(0)).max()

    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    try:
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlim(center[0] - radius, center[0] + radius)
        ax.set_ylim(center[1] - radius, center[1] + radius)
        ax.set_zlim(center[2] - radius, center[2] + radius)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.plot(*p_d.T, ls="--", lw=0.8, color="0.5", label="desired path")
        ax.scatter(*target, marker="*", s=120, color="tab:red", label="target", depthshade=False)
        (path_line,) = ax.plot([], [], [], color="tab:orange", lw=1.5, label="end-effector path")
        (arm_line,) = ax.plot([], [], [], "-o", color="tab:blue", lw=2.5, ms=4, label="arm")
        box_lines = [ax.plot([], [], [], color="k", lw=1.0)[0] for _ in _EDGES]
        triad = [ax.plot([], [], [], color=c, lw=1.5)[0] for c in ("tab:red", "tab:green", "tab:blue")]
        ax.legend(loc="upper left", fontsize=8)
        title = ax.set_title("")

        def draw(i):
            k, r0, R = rows[i], geo["r_0"][i], geo["R_0"][i]
            box = r0 + corners @ R.T
            for line, (a, b) in zip(box_lines, _EDGES):
                line.set_data_3d(*np.column_stack([box[a], box[b]]))
            for j, line in enumerate(triad):
                line.set_data_3d(*np.column_stack([r0, r0 + 1.2 * half.max() * R[:, j]]))
            arm_line.set_data_3d(*geo["arm"][i])
            path_line.set_data_3d(*p_e[: k + 1].T)
            euler = np.degrees(matrix_to_euler_zyx(quat_to_matrix(log["quat"][k])))
            title.set_text(f"{sc.name}: t = {log['t'][k]:.2f} s, base Z-Y-X "
                           f"[{euler[0]:+.2f}, {euler[1]:+.2f}, {euler[2]:+.2f}] deg")
            return [*box_lines, *triad, arm_line, path_line, title]

        anim = animation.FuncAnimation(fig, draw, frames=len(rows), blit=False)
        writer = animation.PillowWriter(fps=fps) if path.suffix.lower() == ".gif" else \
            animation.FFMpegWriter(fps=fps)
        tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
        try:
            anim.save(str(tmp), writer=writer, dpi=dpi)
            tmp.replace(path)
        finally:
            if tmp.exists():
                tmp.unlink()
    finally:
        plt.close(fig)
    return path
