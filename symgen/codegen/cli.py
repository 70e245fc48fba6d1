"""`symgen generate ROBOT --out DIR [--precision double|float] [--functions Jg,Gv] [--dls-kernels auto|none|M1,M2]
[--with-runtime]`."""
from __future__ import annotations

import argparse
import sys

from ..cbind.build import BuildError
from ..errors import REPORTED, OutputPathError, reports_errors, shown, write_failure
from ..robot import load_robot
from . import bundle, dls_kernels, output
from .generator import (DEFAULT_FUNCTIONS, KNOWN_FUNCTIONS, PRECISIONS, CodegenError, dls_dimensions,
                        exported_functions, generate, runtime_max_n)

PROG = "symgen generate"
OUT_RULE = """\
--out DIR: what symgen writes and never touches
  - DIR does not exist: it is created with the generated files (written beside it, then
    renamed into place: all or nothing).
  - DIR is empty, or holds a manifest.json symgen wrote (a previous output): the files that
    manifest lists are symgen's, every other file in DIR is yours and is never changed,
    moved or removed. The new files are all written first, then each replaces its old
    version in one rename; files of the old output that the new one no longer has are
    removed; the new manifest goes in last.
  - Refused, with nothing written: a non-empty DIR without a symgen manifest (e.g. `.` in a
    project folder), a file, a path under a file, a folder that cannot be written, and a
    previous output in which a file symgen would replace or remove was changed since, or
    a file symgen would write that its manifest does not list, and a subfolder or file
    that is a mount point or on another file system, or a subfolder that cannot be written
    (the renames could not cross it). A replaced file keeps its permission bits.

--with-runtime: the folder builds on its own
  The C runtime's sources, headers and build files are copied into DIR/symgen_runtime/ (and
  listed in the manifest). The generated <robot>.mk and CMakeLists.txt use, in this order:
  SYMGEN_RUNTIME_DIR when set, DIR/symgen_runtime/, a runtime_c/ beside DIR, runtime_c/ two
  levels above DIR (the symgen repository's generated/<robot>).
"""


def add_arguments(p):
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.epilog = OUT_RULE
    p.add_argument("robot", help="shipped robot name, or path to a robot TOML or URDF file")
    p.add_argument("--end-effector", action="append", metavar="LINK", dest="end_effectors",
                   help="an end effector (URDF: a link name; TOML: an end-effector or link name); repeat for "
                        "several, in row-block order (default: the file's, or every leaf link); a scenario "
                        "plans with the folder only when its end_effectors are these, in this order")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output folder, e.g. generated/xu2008 (never touches files symgen did not write: see below)")
    p.add_argument("--precision", choices=PRECISIONS, default="double")
    extra = [f for f in KNOWN_FUNCTIONS if f not in DEFAULT_FUNCTIONS]
    p.add_argument("--functions", default="", metavar="F1,F2",
                   help=f"also export these functions, comma-separated (always: {', '.join(DEFAULT_FUNCTIONS)}; "
                        f"known: {', '.join(extra)})")
    p.add_argument("--dls-kernels", default="auto", metavar="M1,M2",
                   help="the task dimensions m to write straight-line DLS kernels for (<robot>_dls.c; the "
                        "runtime's loops serve every other m, with the same results): auto (default: the "
                        f"m of the modes the robot can run, each up to {dls_kernels.MAX_MULADDS} multiply-adds "
                        "of code), none, or m values such as 6,9")
    p.add_argument("--with-runtime", action="store_true",
                   help=f"also copy the C runtime into DIR/{bundle.RUNTIME_SUBDIR}/: the folder then builds with "
                        "its .mk or CMakeLists.txt and nothing else (see below)")


@reports_errors(PROG, errors=REPORTED + (CodegenError, BuildError))
def run(args) -> int:
    exported_functions(args.functions)  # the options first: nothing is loaded or written on a typo
    robot = load_robot(args.robot, args.end_effectors)
    max_n = runtime_max_n(robot)
    dls_dimensions(robot, args.dls_kernels)   # before anything is written
    output.check_folder(args.out)       # before the (slow) generation; checked again when writing
    runtime = bundle.runtime_files() if args.with_runtime else None
    files = generate(robot, args.precision, args.functions, args.dls_kernels)
    if runtime is not None:
        files = bundle.with_runtime(files, runtime)
    try:
        output.write_folder(files, args.out)
    except OSError as e:  # the disk failed mid-way: every file is still whole
        raise OutputPathError("--out", args.out, write_failure(e)) from None
    print(f"{PROG}: {robot.name} ({args.precision}) -> {shown(args.out)} ({len(files)} files)")
    if max_n is not None:
        print(f"{PROG}: note: {robot.name} has n = {robot.n} joints, above the runtime's default SYMGEN_MAX_N; "
              f"the generated {robot.name}.mk and CMakeLists.txt set SYMGEN_MAX_N = {max_n}: compile every file "
              f"that includes symgen.h with -DSYMGEN_MAX_N={max_n} (or more)", file=sys.stderr)
    return 0
