"""`symgen plan --scenario NAME_OR_PATH [--backend python|c] [--precision double|float] --out DIR`:
run a planning scenario, write trajectory.csv, summary.json, runlog.npz and the figures
(docs/output.md), print the summary; a stopped run says why on stderr.

Bad input (scenario, robot, --out, generated folder, a target out of reach, a mode the robot
cannot serve) is one line per problem on stderr, exit code 2, nothing written."""
from __future__ import annotations

import contextlib
import importlib.util
import os
import sys
from pathlib import Path

from .. import animate, runlog
from ..cbind.build import BuildError
from ..errors import REPORTED, check_run_folder, report, shown
from ..fileio import record_written, writing_into
from ..cbind.library import CError
from . import preflight
from .backends import BACKENDS, run as run_backend
from .generated import PRECISIONS, GeneratedError, folder_precision
from .output import (OTHER_RUN_FILES, RUN_FILES, previous_animation, remove_stale, start_writing, summarize,
                     write_summary, write_trajectory_csv)
from .scenario import available_scenarios, load_scenario

PROG = "symgen plan"


def add_arguments(p):
    p.add_argument("--scenario", required=True,
                   help="shipped scenario name (" + ", ".join(available_scenarios()) + ") or path to a scenario TOML file")
    p.add_argument("--backend", choices=BACKENDS, default=None,
                   help="planner: 'c' runs the C runtime (the implementation flight code uses, built "
                        "with the robot's generated model); 'python' runs the numpy reference planner "
                        "(symgen/reference/planner_numpy.py: the same algorithm written for clarity, agreeing "
                        "with C to rounding times the task matrix's conditioning) (default: python, "
                        "c with --precision float or --generated-dir)")
    p.add_argument("--precision", choices=PRECISIONS, default=None,
                   help="C backend: the precision of the model and runtime build (float: the single-precision "
                        "build flight code may use, run on this computer) (default: the --generated-dir "
                        "folder's, else double)")
    p.add_argument("--out", required=True, type=Path, help="output folder (created if needed)")
    p.add_argument("--no-figures", action="store_true", help="write only trajectory.csv, summary.json and runlog.npz")
    p.add_argument("--animate", nargs="?", const="animation.gif", default=None, metavar="FILE",
                   help="also write an animation of the robot (base box, arm, end-effector path, target): "
                        "FILE .gif (default animation.gif) or .mp4 (needs ffmpeg), in --out unless a path")
    p.add_argument("--build-dir", type=Path, default=None, help="C backend: the build cache folder (default $SYMGEN_CACHE_DIR, else $XDG_CACHE_HOME/symgen/cbind, else ~/.cache/symgen/cbind; "
                        "libraries are named by a hash of their sources and flags)")
    p.add_argument("--generated-dir", type=Path, default=None,
                   help="C backend: the robot's generated model folder (default: the first of "
                        "<scenario folder>/generated/<robot>[_float], <robot file folder>/generated/..., "
                        "<repository>/generated/... when run from a checkout, else generated into the user "
                        "cache; docs/planner.md)")


def _precision(args) -> str:
    """--precision, else the precision the --generated-dir folder was generated in, else double."""
    if args.precision is None and args.generated_dir is not None:
        return folder_precision(args.generated_dir) or "double"
    return args.precision or "double"


def _backend(args, given_precision=None) -> str:
    """The backend; `given_precision` is the --precision the user gave (None: the folder's)."""
    backend = args.backend or ("c" if args.precision == "float" or args.generated_dir is not None else "python")
    if backend == "python" and args.precision != "double":
        what = (f"--precision {args.precision}" if given_precision is not None else
                f"--generated-dir {args.generated_dir} (a {args.precision} model: its manifest)")
        raise _Usage(f"{what} needs --backend c (the python reference planner computes in double)")
    if backend == "python" and args.generated_dir is not None:
        raise _Usage("--generated-dir is for --backend c (the python backend builds its model in memory)")
    return backend


class _Usage(ValueError):
    pass


# what a failed build's line names, most telling first
BUILD_CAUSES = ("No space left on device", "Disk quota exceeded", "File too large", "final link failed",
                "fatal error", "error:", "error")


def _one_line(e: BaseException) -> BaseException:
    """A failed C build reports the compiler's first error, not its whole output."""
    if isinstance(e, BuildError):
        text = str(e).splitlines()
        if len(text) <= 1:
            return BuildError(f"the C build failed: {text[0] if text else ''}".strip())
        out = text[2:]   # the compiler's output (after the header line and the command)
        # the cause before the consequence: ld's "final link failed: No space left on device"
        # comes before collect2's "error: ld returned 1 exit status"
        first = next((line for key in BUILD_CAUSES for line in out if key in line),
                     next((line for line in out if line.strip()), ""))
        return BuildError(f"the C build failed: {text[0]} {first.strip() or '(the compiler printed nothing)'}")
    return e


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _outside(path: Path, folder: Path) -> bool:
    """`path` is not in `folder` itself (resolved: '../x.gif' and a subfolder's file are outside)."""
    return Path(os.path.abspath(path)).parent != Path(os.path.abspath(folder))


def run(args) -> int:
    try:
        # a file, under a file, not writable, or a user's files under the names a run writes
        # (and --animate's file, a name in --out: a user's animation.gif is not replaced)
        # (and the previous run's animation of a name of its own, which this run replaces or removes)
        previous = previous_animation(Path(args.out))
        check_run_folder(args.out, RUN_FILES + OTHER_RUN_FILES + ((args.animate,) if args.animate else ())
                         + ((previous,) if previous else ()), runlog.wrote_run_folder)
        if not args.no_figures and importlib.util.find_spec("matplotlib") is None:
            raise _Usage("the figures need matplotlib: install symgen[plot], or pass --no-figures")
        # lexically normalised: "../x.gif" names the file beside --out before --out exists too
        animation = None if args.animate is None else animate.check(Path(os.path.normpath(Path(args.out) / args.animate)))
        if animation is not None and _outside(animation, Path(args.out)) and (animation.exists() or animation.is_symlink()):
            # in --out the run folder's rules decide (check_run_folder above); elsewhere there is
            # no evidence that symgen wrote it: never replace a file of the user's
            raise _Usage(f"--animate {args.animate}: {animation} exists and is not directly in --out {args.out}; "
                         "symgen replaces a file only in its run folder itself: move it away or give a new file name")
        if animation is not None and not _outside(animation, Path(args.out)) \
                and animation.name not in OTHER_RUN_FILES and (animation.exists() or animation.is_symlink()) \
                and previous_animation(Path(args.out)) != animation.name:
            # a name of the user's choice: the run log vouches for the run's own files only;
            # this one is symgen's when the previous run's summary.json names it
            raise _Usage(f"--animate {args.animate}: {animation} exists and no symgen run wrote it there (the "
                         "folder's summary.json does not name it): move it away or give another name")
        if animation is not None and not animation.parent.is_dir() and _outside(animation, Path(args.out)):
            raise _Usage(f"--animate {args.animate}: the folder {animation.parent} does not exist")
        given_precision = args.precision
        args.precision = _precision(args)
        backend = _backend(args, given_precision)
        sc = load_scenario(args.scenario)
        preflight.check(sc)
        for field, why in preflight.warnings(sc):
            print(f"{PROG}: warning: {sc.source}: {field}: {why}", file=sys.stderr)
        log = run_backend(sc, backend, build_dir=args.build_dir, generated_dir=args.generated_dir,
                          precision=args.precision)
    except REPORTED + (_Usage, GeneratedError, BuildError, CError, animate.AnimationError) as e:
        return report(_one_line(e), PROG, 2)
    label = backend if args.precision == "double" else f"{backend}-{args.precision}"
    summary = summarize(sc, log, label)
    out = Path(args.out)
    if animation is not None and not _outside(animation, out):
        summary["animation"] = animation.name
    try:
        out.mkdir(parents=True, exist_ok=True)
        with writing_into(out):   # a second run into the folder waits for this one's files
            before = previous_animation(out)   # a previous run's animation of another name: stale below
            # the animation is rendered first, into its temporary file: its writer can fail (an
            # ffmpeg without the codec), and then the previous run is still whole; it replaces
            # its file after the run's other files are written
            with animate.rendered(animation, sc, log) if animation is not None else contextlib.nullcontext():
                start_writing(out, (before,) if before else ())
                written = [write_trajectory_csv(out / "trajectory.csv", sc, log),
                           write_summary(out / "summary.json", summary),
                           runlog.save(out / runlog.FILENAME, log, robot=sc.robot, scenario=sc, backend=label)]
                if not args.no_figures:
                    from .figures import write_figures

                    written += write_figures(out, sc, log)
            if animation is not None:
                written.append(animation)
            # a previous run's figures, knots, animation
            remove_stale(out, RUN_FILES + OTHER_RUN_FILES + ((before,) if before else ()), written)
            record_written(out / "summary.json", written)   # what the next run may replace
    except OSError as e:
        print(f"{PROG}: --out {out}: cannot write: {e.strerror or e}", file=sys.stderr)
        return 2
    except animate.AnimationError as e:
        return report(_one_line(e), PROG, 2)
    keys = ["scenario", "backend", "mode", "status", "steps", "t_end_s", "base_euler_zyx_max_change_deg",
            "base_euler_zyx_final_deg", "base_final_attitude_error_deg", "ee_final_position_error_m",
            "ee_final_orientation_error_deg", "max_joint_rate_deg_s", "max_joint_rate_m_s", "min_conditioning",
            "max_damping", "singular_steps"]
    for k in keys:
        if k.startswith("max_joint_rate_") and summary[k] is None:
            continue   # the robot has no joint of that unit
        print(f"{k:32s} {_fmt(summary[k])}")
    print("wrote " + ", ".join(shown(p) for p in written))
    if summary["stop"] is not None:
        print(f"{PROG}: {sc.source}: {summary['stop']['message']}", file=sys.stderr)
    return 0 if summary["complete"] else 1
