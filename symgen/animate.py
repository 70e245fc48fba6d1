"""`symgen plan --animate`: an animation of a planned run (matplotlib, headless Agg).

Each frame shows, in the inertial frame: the base as a box (the uniform box with the base's
mass and principal moments, turned by the base attitude R_0, with its body axes), the arm
as segments from each joint to its parent's (the base CoM for a link on the base) and from
each end effector's link joint to the end effector (the model's fk at the frame's state;
for a serial arm the polyline r_0 -> joint 1 -> ... -> joint n -> p_e), each end
effector's path so far, the desired paths (dashed) and the targets (stars); the title carries the time and the base's Z-Y-X Euler angles. GIF through
Pillow (always there with matplotlib); MP4 through ffmpeg when it is installed.

    write_animation(path, sc, log, frames=60, fps=FPS)
"""
from __future__ import annotations

import contextlib
import subprocess

from pathlib import Path

import numpy as np

from .fileio import atomic_path
from .rotations import matrix_to_euler_zyx, quat_to_matrix

FORMATS = (".gif", ".mp4")
DEFAULT_NAME = "animation.gif"
# frames per second: 80 ms a frame, which a GIF stores exactly (its frame delays are in
# hundredths of a second: 15/s was stored as 60 ms and played at 16.7/s)
FPS = 12.5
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
        from matplotlib import animation
    except ImportError:
        raise AnimationError(f"--animate {path}: needs matplotlib: install symgen[plot]") from None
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


def _points(a, rows: int, k: int) -> np.ndarray:
    """End-effector points as (rows, 3, k) from (rows, 3), (rows, 3, k) or (rows, 3k) stacked [p_1; p_2; ...]."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 3:
        return a
    return a.reshape(rows, k, 3).transpose(0, 2, 1)


def skeleton(robot, links: int, k: int) -> list[tuple[int, int]]:
    """The drawn segments as index pairs into the frame points [r_0, p_1 .. p_links, p_e1 .. p_ek]:
    each link's joint from its parent's (the base CoM for a link on the base), each end
    effector from its link's joint. Serial chains (and robots without a tree): r_0 -> p_1 ->
    ... -> p_n -> p_e."""
    tree = getattr(robot, "tree", None)
    parents = list(getattr(tree, "parents", []))
    if len(parents) != links:
        parents = [i - 1 for i in range(links)]
    segs = [(0 if par < 0 else 1 + par, 1 + i) for i, par in enumerate(parents)]
    ees = [e.link for e in getattr(robot, "end_effector_frames", ())]
    if len(ees) != k:
        ees = [links - 1] * k
    return segs + [(0 if l < 0 else 1 + l, 1 + links + j) for j, l in enumerate(ees)]


def _geometry(sc, log: dict, rows: np.ndarray) -> dict:
    """fk at every logged state (at most 2001, spread over the run) and at the frame rows:
    base CoM r_0, R_0, the frame points [r_0, p, p_e] (3 x (1 + links + k)), the end-effector path."""
    fk = sc.model.fk

    def at(k):
        f = fk(quat=log["quat"][k], theta=log["theta"][k])
        return np.asarray(f["r_0"]).ravel(), np.asarray(f["R_0"]), np.asarray(f["p"]), np.asarray(f["p_e"])

    path_rows = frame_indices(len(log["t"]) - 1, 2001)
    path = np.array([at(k)[3] for k in path_rows])          # (rows, 3, k)
    out = {"r_0": [], "R_0": [], "points": []}
    for k in rows:
        r0, R0, p, pe = at(k)
        out["r_0"].append(r0)
        out["R_0"].append(R0)
        out["points"].append(np.column_stack([r0, p, pe]))
    geo = {key: np.array(v) for key, v in out.items()}
    geo.update(path=path, path_rows=path_rows, links=p.shape[1], k=pe.shape[1])
    return geo


def write_animation(path: str | Path, sc, log: dict, frames: int = 60, fps: float = FPS, dpi: int = 80) -> Path:
    """Render the run `log` of scenario `sc` to `path` (.gif or .mp4); returns the path.
    Written to a temporary name beside it, then renamed (no half-written file)."""
    with rendered(path, sc, log, frames, fps, dpi) as p:
        return p


@contextlib.contextmanager
def rendered(path: str | Path, sc, log: dict, frames: int = 60, fps: float = FPS, dpi: int = 80):
    """Render the animation first, into a temporary file beside `path` (AnimationError when its
    writer fails: nothing else was touched yet), then run the block (a run's other files);
    `path` is replaced by the rendering when the block ends without an error."""
    path = check(path)
    with atomic_path(path) as tmp:   # whole or not at all, never through a link
        _render(tmp, path, sc, log, frames, fps, dpi)
        yield path


def _render(tmp: str, path: Path, sc, log: dict, frames: int, fps: float, dpi: int) -> None:
    """The animation of the run into the file `tmp` (its writer chosen by `path`'s suffix)."""
    from matplotlib import animation

    from .plotting import headless

    plt = headless()   # no backend selected: the user's session keeps its own

    steps = len(log["t"]) - 1
    rows = frame_indices(steps, frames)
    geo = _geometry(sc, log, rows)
    half, axes = base_box_half_sizes(sc.robot.base.inertia, sc.robot.base.mass)
    corners = np.array([[(1 if c & 1 else -1) * half[0], (1 if c & 2 else -1) * half[1],
                         (1 if c & 4 else -1) * half[2]] for c in range(8)]) @ axes.T   # base frame
    k_ee, ee_path = geo["k"], geo["path"]
    # every end effector's desired path and target (the log's p_d, the scenario's p_target
    # are the first end effector's only)
    if k_ee > 1 and "p_d_ee" in log:
        p_d = np.asarray(log["p_d_ee"], dtype=float).transpose(0, 2, 1)       # (rows, 3, k)
    else:
        p_d = _points(log["p_d"], len(log["t"]), k_ee)
    target = np.asarray(sc.targets()[0], dtype=float).reshape(k_ee, 3).T    # 3 x k
    segs = skeleton(sc.robot, geo["links"], k_ee)

    pts = [geo["points"].transpose(0, 2, 1).reshape(-1, 3), ee_path.transpose(0, 2, 1).reshape(-1, 3),
           p_d.transpose(0, 2, 1).reshape(-1, 3), target.T]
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
        for e in range(k_ee):
            ax.plot(*p_d[:, :, e].T, ls="--", lw=0.8, color="0.5", label="desired path" if e == 0 else None)
        ax.scatter(*target, marker="*", s=120, color="tab:red", label="target", depthshade=False)
        path_lines = [ax.plot([], [], [], color="tab:orange", lw=1.5, label="end-effector path" if e == 0 else None)[0]
                      for e in range(k_ee)]
        arm_lines = [ax.plot([], [], [], "-o", color="tab:blue", lw=2.5, ms=4, label="arm" if j == 0 else None)[0]
                     for j in range(len(segs))]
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
            for line, (a, b) in zip(arm_lines, segs):
                line.set_data_3d(*geo["points"][i][:, [a, b]])
            upto = int(np.searchsorted(geo["path_rows"], k, side="right"))
            for e, line in enumerate(path_lines):
                line.set_data_3d(*ee_path[:upto, :, e].T)
            euler = np.degrees(matrix_to_euler_zyx(quat_to_matrix(log["quat"][k])))
            title.set_text(f"{sc.name}: t = {log['t'][k]:.2f} s, base Z-Y-X "
                           f"[{euler[0]:+.2f}, {euler[1]:+.2f}, {euler[2]:+.2f}] deg")
            return [*box_lines, *triad, *arm_lines, *path_lines, title]

        anim = animation.FuncAnimation(fig, draw, frames=len(rows), blit=False)
        writer = animation.PillowWriter(fps=fps) if path.suffix.lower() == ".gif" else \
            animation.FFMpegWriter(fps=fps)
        try:
            anim.save(tmp, writer=writer, dpi=dpi)
        except (subprocess.CalledProcessError, BrokenPipeError) as e:
            # the writer's program failed (an ffmpeg without the codec): one line, no file
            what = f"exit status {e.returncode}" if isinstance(e, subprocess.CalledProcessError) else "its pipe broke"
            raise AnimationError(f"--animate {path.name}: {path}: the {type(writer).__name__} writer failed "
                                 f"({what}); no animation written") from None
    finally:
        plt.close(fig)
