"""`symgen generate ROBOT --out DIR [--precision double|float] [--functions Jg,Gv]`."""
from __future__ import annotations

import sys
from pathlib import Path

from ..robot import RobotError, load_robot
from .generator import (DEFAULT_FUNCTIONS, KNOWN_FUNCTIONS, PRECISIONS, CodegenError, exported_functions,
                        generate, write_folder)


def add_arguments(p):
    p.add_argument("robot", help="shipped robot name or robot TOML path")
    p.add_argument("--out", required=True, help="output folder (replaced), e.g. generated/xu2008")
    p.add_argument("--precision", choices=PRECISIONS, default="double")
    extra = [f for f in KNOWN_FUNCTIONS if f not in DEFAULT_FUNCTIONS]
    p.add_argument("--functions", default="", metavar="F1,F2",
                   help=f"also export these functions, comma-separated (always: {', '.join(DEFAULT_FUNCTIONS)}; "
                        f"known: {', '.join(extra)})")


def run(args) -> int:
    try:
        exported_functions(args.functions)  # the option first: nothing is loaded or written on a typo
        robot = load_robot(args.robot)
        files = generate(robot, args.precision, args.functions)
    except (RobotError, FileNotFoundError, CodegenError) as e:
        print(f"symgen generate: {e}", file=sys.stderr)
        return 1
    try:
        write_folder(files, Path(args.out))
    except OSError as e:
        print(f"symgen generate: cannot write {args.out}: {e.strerror or e}", file=sys.stderr)
        return 1
    print(f"symgen generate: {robot.name} ({args.precision}) -> {args.out} ({len(files)} files)")
    return 0
