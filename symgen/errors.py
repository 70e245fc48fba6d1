"""symgen's input errors, and the one way every command reports them.

An invalid input file raises InputFileError (all problems found, each as FILE: FIELD: WHY);
an output path that cannot be written as asked raises OutputPathError (nothing written).
`read_input_text` reads an input file's text, turning an unreadable, binary or non-UTF-8
file into the loader's InputFileError; `check_output_folder` checks an --out folder before
anything is written.
A command reports either as one line per problem on stderr, prefixed by its name, and
returns its exit code: never a traceback.

    @reports_errors("symgen check")
    def run(args) -> int:
        robot = load_robot(args.robot)   # a RobotError becomes "symgen check: FILE: FIELD: WHY"
        ...
"""
from __future__ import annotations

import functools
import os
import sys
from pathlib import Path


class InputFileError(ValueError):
    """An input file is invalid. `problems` lists (field, reason) pairs."""

    kind = "input file"

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        super().__init__(f"invalid {self.kind}\n  " + "\n  ".join(self.lines()))

    def lines(self) -> list[str]:
        """One self-contained line per problem: FILE: FIELD: WHY."""
        return [f"{self.source}: {fld}: {why}" for fld, why in self.problems]


class OutputPathError(ValueError):
    """An output path (`option` PATH) cannot be written as asked; nothing was written or moved."""

    def __init__(self, option: str, path, why: str):
        self.option, self.path, self.why = option, str(path), why
        super().__init__(f"{option} {path}: {why}")

    def lines(self) -> list[str]:
        return [str(self)]


def read_input_text(path, error=InputFileError) -> str:
    """The UTF-8 text of input file `path`; `error(path, [(field, why)])` when it cannot be
    read, is binary (holds NUL bytes) or is not UTF-8."""
    try:
        data = Path(path).read_bytes()
    except OSError as e:
        raise error(str(path), [("<file>", f"cannot read it: {e.strerror or e}")]) from None
    nul = data.find(b"\0")
    if nul >= 0:
        raise error(str(path), [("<file>", f"is a binary file (NUL byte at offset {nul}), not a text file")])
    try:  # newlines as Path.read_text reads them (a robot's sha256 is of this text)
        return data.decode("utf-8").replace("\r\n", "\n").replace("\r", "\n")
    except UnicodeDecodeError as e:
        raise error(str(path), [("<file>", f"is not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start}); "
                                           "save it as UTF-8")]) from None


def check_output_folder(path, option: str = "--out") -> Path:
    """The folder `path` is, or the closest existing folder above it when it does not exist
    yet; OutputPathError (for command-line option `option`) when `path` is a file, lies under
    a file or a broken symbolic link, or that folder cannot be written."""
    path = Path(path)
    if path.is_symlink() and not path.exists():
        raise OutputPathError(option, path, "is a broken symbolic link")
    if path.exists() and not path.is_dir():
        raise OutputPathError(option, path, "is a file, not a folder")
    folder = path if path.exists() else None
    for parent in () if folder else path.parents:  # a relative path's parents end at "."
        if parent.is_symlink() and not parent.exists():
            raise OutputPathError(option, path, f"{parent} is a broken symbolic link")
        if parent.exists():
            if not parent.is_dir():
                raise OutputPathError(option, path, f"{parent} is a file, not a folder")
            folder = parent
            break
    if folder is None:
        raise OutputPathError(option, path, "no folder above it exists")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputPathError(option, path, "folder is not writable" if folder == path else
                              f"folder {folder} is not writable")
    return folder


# What a command reports as bad input rather than crashing on. FileNotFoundError covers a
# robot or scenario named that does not exist (its message names it).
REPORTED = (InputFileError, OutputPathError, FileNotFoundError)


def error_lines(err: BaseException) -> list[str]:
    """The lines that report `err`: one per problem, none empty."""
    lines = err.lines() if hasattr(err, "lines") else str(err).splitlines()
    return [line for line in lines if line.strip()] or [type(err).__name__]


def report(err: BaseException, prog: str, code: int = 1, file=None) -> int:
    """Print `err` on stderr (or `file`) as `PROG: line`, one line per problem; return `code`."""
    out = sys.stderr if file is None else file
    for line in error_lines(err):
        print(f"{prog}: {line}", file=out)
    return code


def reports_errors(prog: str, code: int = 1, errors: tuple = REPORTED):
    """Decorator for a command's `run(args) -> int`: the `errors` it raises are reported
    (`report`) and give exit code `code` instead of a traceback."""
    def wrap(run):
        @functools.wraps(run)
        def wrapped(*args, **kwargs):
            try:
                return run(*args, **kwargs)
            except errors as e:
                return report(e, prog, code)
        return wrapped
    return wrap
