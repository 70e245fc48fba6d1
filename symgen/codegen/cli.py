"""`symgen generate ROBOT --out DIR [--precision double|float]`."""
from __future__ import annotations

import sys
from pathlib import Path

from ..robot import RobotError, load_robot
from .generator import PRECISIONS, CodegenError, generate, write_folder


def add_arguments(p):
    p.add_argument("robot", help="shipped robot name or robot TOML path")
    p.add_argument("--out", required=True, help="output folder (replaced), e.g. generated/xu2008")
    p.add_argument("--precision", choices=PRECISIONS, default="double")


def run(args) -> int:
    try:
        robot = load_robot(args.robot)
        files = generate(robot, args.precision)
    except (RobotError, FileNotFoundError, CodegenError) as e:
        print(f"symgen generate: {e}", file=sys.stderr)
        return 1
    write_folder(files, Path(args.out))
    print(f"symgen generate: {robot.name} ({args.precision}) -> {args.out} ({len(files)} files)")
    return 0
