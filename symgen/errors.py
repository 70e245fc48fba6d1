"""symgen's input errors, and the one way every command reports them.

An invalid input file raises InputFileError (all problems found, each as FILE: FIELD: WHY);
an output path that cannot be written as asked raises OutputPathError (nothing written).
`read_input_text` reads an input file's text, turning an unreadable, binary or non-UTF-8
file into the loader's InputFileError; `parse_toml` turns invalid TOML into it; a `Checker`
collects the (field, why) problems while a loader reads the values; `check_output_folder`
checks an --out folder before anything is written.
A command reports either as one line per problem on stderr, prefixed by its name, and
returns its exit code: never a traceback.

    @reports_errors("symgen check")
    def run(args) -> int:
        robot = load_robot(args.robot)   # a RobotError becomes "symgen check: FILE: FIELD: WHY"
        ...
"""
from __future__ import annotations

import functools
import math
import os
import sys
import tomllib
from pathlib import Path

import numpy as np


def _rebuilt(cls, args, state):
    e = cls.__new__(cls, *args)
    e.args = args
    e.__dict__.update(state)
    return e


def shown(name) -> str:
    """A path or file name as a one-line message shows it: as it is, or quoted (repr) when it
    holds a newline, an escape or another character that is not printable, which would
    break the message's one line or the terminal."""
    text = str(name)
    return text if text.isprintable() else repr(text)


class PicklableError:
    """A mixin for exceptions whose __init__ takes other arguments than their `args`: they
    pickle by state (a worker process's error reaches the parent; multiprocessing.Pool hung
    for good on an exception it could pickle but not unpickle)."""

    def __reduce__(self):
        return (_rebuilt, (type(self), self.args, dict(self.__dict__)))


class InputFileError(PicklableError, ValueError):
    """An input file is invalid. `problems` lists (field, reason) pairs."""

    kind = "input file"

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        super().__init__(f"invalid {self.kind}\n  " + "\n  ".join(self.lines()))

    def lines(self) -> list[str]:
        """One self-contained line per problem: FILE: FIELD: WHY."""
        return [f"{shown(self.source)}: {fld}: {why}" for fld, why in self.problems]


class OutputPathError(PicklableError, ValueError):
    """An output path (`option` PATH) cannot be written as asked; nothing was written or moved."""

    def __init__(self, option: str, path, why: str):
        self.option, self.path, self.why = option, str(path), why
        super().__init__(f"{option} {shown(path)}: {why}")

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
        # a byte-order mark (some Windows editors write one) is not part of the text
        return data.decode("utf-8-sig").replace("\r\n", "\n").replace("\r", "\n")
    except UnicodeDecodeError as e:
        raise error(str(path), [("<file>", f"is not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start}); "
                                           "save it as UTF-8")]) from None


def not_a_file(path) -> str | None:
    """None when `path` is a file, else why not: "does not exist", "is a folder", "is not a
    regular file (a named pipe (FIFO))" (a pipe, `<(cat FILE)`, was reported missing), or the
    system's reason when it cannot look the name up (a name too long, a folder it may not
    enter: Path.is_file raises OSError for those on Python 3.11)."""
    from .fileio import file_kind

    try:
        p = Path(path)
        if p.is_file():
            return None
        if p.is_dir():
            return "is a folder"
        return f"is not a regular file ({file_kind(p.stat().st_mode)})" if p.exists() else "does not exist"
    except OSError as e:
        return f"cannot be looked up ({e.strerror or e})"


def shipped_names(folder: Path) -> list[str]:
    """The names of the TOML files shipped in `folder` (robots/, scenarios/), sorted."""
    return sorted(p.stem for p in Path(folder).glob("*.toml"))


def is_bare_name(s: str) -> bool:
    """True for an argument that can name a shipped file: no folder part, not ending in
    .toml (./NAME is a path)."""
    return "/" not in s and os.sep not in s and not s.endswith(".toml")


def closest(name: str, options):
    """The option closest to a mistyped `name` (difflib, similarity at least 0.8, case
    ignored: 'r_tol' and 'R_TOOL' find 'r_tool', 'gripper' does not find 'upper'), as
    written; None when none is that close."""
    import difflib

    by_fold = {}
    for o in options:
        by_fold.setdefault(str(o).casefold(), o)
    close = difflib.get_close_matches(str(name).casefold(), list(by_fold), n=1, cutoff=0.8)
    return by_fold[close[0]] if close else None


def did_you_mean(name: str, options) -> str:
    """ "did you mean 'x'? " for closest(name, options), "" when there is none: the start of
    the bracket of an unknown-name message."""
    close = closest(name, options)
    return f"did you mean {close!r}? " if close is not None else ""


def resolve_input_path(name_or_path, folder: Path, what: str, error=InputFileError) -> Path:
    """The input file a command-line argument names: a bare NAME (no folder part, not
    ending in .toml) that a shipped file NAME.toml in `folder` has is that shipped file,
    whatever the current folder holds of that name (a run folder `--out paper-4.1` must
    not hide the scenario paper-4.1; write ./NAME for a file of one's own of that name);
    anything else is a path. FileNotFoundError (naming the file, or listing the shipped
    `what`s) when there is none; `error` for a folder."""
    p = Path(name_or_path)
    if is_bare_name(str(name_or_path)) and not_a_file(Path(folder) / f"{name_or_path}.toml") is None:
        return Path(folder) / f"{name_or_path}.toml"   # (a name too long to look up is no shipped one)
    why = not_a_file(p)
    if p.suffix == ".toml" or why != "does not exist" or len(p.parts) > 1:
        if why == "is a folder":
            raise error(str(p), [("<file>", f"is a folder, not a {what} file")])
        if why == "does not exist":
            raise FileNotFoundError(f"{what} file {p} does not exist")
        if why is not None:
            raise error(str(p), [("<file>", why)])
        return p
    raise FileNotFoundError(f"no {what} named {name_or_path!r}; shipped {what}s: {', '.join(shipped_names(folder))}")


def parse_toml(text: str, source: str, error=InputFileError) -> dict:
    """The table TOML text `text` (of input file `source`) holds; `error(source, [("<toml>",
    why)])` when it is not valid TOML."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise error(source, [("<toml>", f"not valid TOML: {e}")]) from None


# The largest magnitude an input number may have: no robot, scenario or campaign quantity
# comes near it, and a product of three such values (a mass times a squared length) stays
# finite in double (1e300; 1e300 itself overflowed to inf in the model's terms or numpy).
MAX_MAGNITUDE = 1e100


class Checker:
    """Collects an input file's problems, (field, why) pairs, while a loader converts its raw
    TOML values: each check returns the converted value, or None after recording why not (so
    a loader reports every problem at once)."""

    def __init__(self):
        self.problems: list[tuple[str, str]] = []

    def fail(self, fld: str, why: str):
        self.problems.append((fld, why))
        return None

    def number(self, v, fld: str):
        """A finite float from a TOML integer or float (not a bool)."""
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return self.fail(fld, f"must be a number, got {v!r}")
        if isinstance(v, int) and not -2**63 <= v < 2**63:  # TOML integers are 64-bit
            return self.fail(fld, "must be finite, got an integer out of the 64-bit range")
        if not math.isfinite(v):
            return self.fail(fld, f"must be finite, got {v!r}")
        if abs(v) > MAX_MAGNITUDE:
            return self.fail(fld, f"must be within +-{MAX_MAGNITUDE:g} (a larger value overflows the model's "
                                  f"products of lengths and masses), got {v!r}")
        return float(v)

    def positive(self, v, fld: str):
        x = self.number(v, fld)
        if x is not None and x <= 0:
            return self.fail(fld, f"must be > 0, got {x!r}")
        return x

    def integer(self, v, fld: str, lo: int, hi: int):
        if isinstance(v, bool) or not isinstance(v, int):
            return self.fail(fld, f"must be an integer, got {v!r}")
        if not lo <= v <= hi:
            return self.fail(fld, f"must be in {lo}..{hi}, got {v!r}")
        return v

    def vector(self, v, fld: str, length: int = 3):
        """A numpy array of `length` numbers from a TOML list."""
        if not isinstance(v, list):
            return self.fail(fld, f"must be a list of {length} numbers, got {v!r}")
        if len(v) != length:
            return self.fail(fld, f"must have {length} entries, got {len(v)}")
        vals = [self.number(x, f"{fld}[{i}]") for i, x in enumerate(v)]
        return None if any(x is None for x in vals) else np.array(vals)

    def choice(self, v, fld: str, options):
        if v not in options:
            return self.fail(fld, f"must be one of {', '.join(repr(o) for o in options)}, got {v!r}")
        return v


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


def write_failure(e: OSError) -> str:
    """"cannot write: FILE: why" of an OSError met while writing (the destination a rename
    failed on, else the file), "cannot write: why" when it names none."""
    name = getattr(e, "filename2", None) or e.filename
    return f"cannot write: {name}: {e.strerror or e}" if name else f"cannot write: {e.strerror or e}"


def process_umask() -> int:
    """The process's file-mode creation mask: read from /proc/self/status where Linux lists
    it (reading changes nothing, so threads creating files meanwhile are not affected), else
    by setting and restoring it."""
    try:
        for line in Path("/proc/self/status").read_text(encoding="utf-8").splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def check_run_folder(path, names, wrote_by_symgen, option: str = "--out",
                     evidence: str = "no symgen run log or run summary beside them",
                     summary: str = "summary.json") -> Path:
    """check_output_folder, and the files a run writes into the folder (`names`): none may be
    a folder, and when any of them is there already, the folder must hold a previous run's
    (`wrote_by_symgen(folder)`, e.g. a symgen run log beside them) and each must still be what
    that run wrote (the sha256 its `summary` records: symgen.fileio.record_written); otherwise
    they are the user's: OutputPathError, nothing overwritten."""
    folder = check_output_folder(path, option)
    out = Path(path)
    if not out.is_dir():
        return folder
    from .fileio import record_key

    # each once (--animate animation.gif is also a default name; ./clip.gif is clip.gif)
    seen: dict = {}
    for name in names:
        seen.setdefault(record_key(out, name) or name, name)
    names = list(seen.values())
    for name in names:
        if (out / name).is_dir():
            raise OutputPathError(option, out, f"{out / name} is a folder, where the run writes its file {name}")
    present = [name for name in names if (out / name).exists()]
    if present and not wrote_by_symgen(out):
        raise OutputPathError(option, out, f"holds {', '.join(present)}, which no symgen run wrote there "
                                           f"({evidence}): give another folder (nothing is overwritten)")
    from .fileio import changed_since_written, not_in_record

    unnamed = not_in_record(out, summary, [name for name in present if name != summary])
    if unnamed:
        they = "it" if len(unnamed) == 1 else "them"
        raise OutputPathError(option, out, f"holds {', '.join(unnamed)}, which the symgen run there did not write "
                                           f"(its {summary} does not name {they}): move {they} away or give "
                                           "another folder (nothing is overwritten)")
    changed = changed_since_written(out, summary, present)
    if changed:
        raise OutputPathError(option, out, f"{', '.join(changed)} changed since the symgen run that wrote "
                                           f"{'it' if len(changed) == 1 else 'them'} (not the sha256 its "
                                           f"{summary} records): move {'it' if len(changed) == 1 else 'them'} "
                                           "away or give another folder (nothing is overwritten)")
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
