"""Physics replay in MuJoCo of planned (`symgen plan`) or NLP-optimised (`symgen optimize`)
joint trajectories, read from their run logs (symgen.runlog: SI units, quaternions, the
robot's path and sha256): computed torque on the free-floating robot, the base left free.

- `replay_runlog(source, out_dir)`: replay one run log (DIR/runlog.npz, DIR, or a RunLog in
  memory, e.g. symgen.runlog.make(log, robot=..., ...)); the robot is the run log's,
  checked against its sha256 (`robot=` a moved copy). Writes replay.csv,
  replay_summary.json and the figures, returns a `ReplayResult`.
- `replay_all(runs, out_dir)` (symgen.replay.demo): every run log below a folder (or a
  mapping name -> run log), and a table of planner-vs-physics differences.

See symgen/replay/sim.py for the physics (control law, integrator, initial state) and
symgen/replay/interp.py for the joint interpolation.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..joints import display_scales
from ..robot import Robot
from ..runlog import RunLog, RunLogError  # noqa: F401
from .defaults import DEFAULT_KD, DEFAULT_KP, DEFAULT_PHYSICS_DT, INTEGRATORS  # noqa: F401
from .interp import KINDS as INTERPOLATIONS  # noqa: F401
from .trajectory import load_trajectory  # noqa: F401

# MuJoCo (symgen.replay.sim) and matplotlib (symgen.replay.report) are imported on first use.

REPLAY_CSV = "replay.csv"
REPLAY_SUMMARY = "replay_summary.json"
REPLAY_FIGURES = ("replay_base_attitude.png", "replay_end_effector.png", "replay_momentum.png", "replay_joints.png")
# every file a replay writes into its folder (symgen.replay.report): checked before it runs
REPLAY_FILES = (REPLAY_CSV, REPLAY_SUMMARY) + REPLAY_FIGURES


def wrote_replay_folder(folder) -> bool:
    """Whether `folder` holds a replay symgen wrote (its replay_summary.json a JSON object
    naming the run log and the physics step): its files a new replay replaces."""
    from ..fileio import read_json

    summary = read_json(Path(folder) / REPLAY_SUMMARY)
    return isinstance(summary, dict) and {"runlog", "physics_dt", "sample_dt"} <= summary.keys()


@dataclass
class ReplayResult:
    summary: dict
    series: dict = field(repr=False)      # per-sample comparison (symgen.replay.compare)
    sim: dict = field(repr=False)         # per-sample MuJoCo state (symgen.replay.sim.replay)
    trajectory: RunLog = field(repr=False)
    robot: Robot = field(repr=False)
    written: list = field(default_factory=list)


def replay_trajectory(traj: RunLog, robot: Robot, out_dir=None, figures: bool = True,
                      physics_dt: float = DEFAULT_PHYSICS_DT, kp: float = DEFAULT_KP, kd: float = DEFAULT_KD,
                      interpolation: str = "auto", integrator: str = "rk4") -> ReplayResult:
    """Replay a run log with a robot already checked against it (load_trajectory); write the
    outputs to out_dir if given."""
    from .compare import compare
    from .sim import replay

    sim = replay(traj, robot, physics_dt=physics_dt, kp=kp, kd=kd, interpolation=interpolation,
                 integrator=integrator)
    series, summary = compare(traj, sim, robot)
    res = ReplayResult(summary, series, sim, traj, robot)
    if out_dir is not None:
        from ..fileio import record_written, start_rewrite, writing_into
        from .report import write_csv, write_figures, write_summary

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        with writing_into(out):   # a second replay into the folder waits for this one's files
            # the record of the files this replay replaces, and its figures (as plan's: an
            # interrupted rerun left the old figures beside the new table)
            start_rewrite(out, REPLAY_SUMMARY, REPLAY_FIGURES)
            res.written.append(write_csv(out / REPLAY_CSV, sim, series, display_scales(robot.joint_kinds)))
            res.written.append(write_summary(out / REPLAY_SUMMARY, summary))
            if figures:
                res.written += write_figures(out, sim, series, summary)
            record_written(out / REPLAY_SUMMARY, res.written)   # what the next replay may replace
    return res


def replay_runlog(source, out_dir=None, robot=None, **options) -> ReplayResult:
    """Replay a run log: DIR/runlog.npz, DIR, or a RunLog. `robot`: a robot file or Robot to
    use instead of the run log's robot_path (same sha256 required). `options`: see
    replay_trajectory."""
    traj, rob = load_trajectory(source, robot)
    return replay_trajectory(traj, rob, out_dir, **options)


def replay_all(*args, **kwargs):
    from .demo import replay_all as _replay_all

    return _replay_all(*args, **kwargs)
