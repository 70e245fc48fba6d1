"""The `symgen` command line (also `python -m symgen`).

Each sub-command lives in its own module, which provides `add_arguments(parser)` and
`run(args) -> int`."""
from __future__ import annotations

import argparse
import errno
import importlib
import os
import signal
import sys
import threading

from .interrupts import Stops, Terminated, stop_words, terminate  # noqa: F401 (symgen.cli.Terminated)

COMMANDS = {
    "check": ("symgen.check", "validate a robot file and print a summary"),
    "generate": ("symgen.codegen.cli", "generate C code for a robot"),
    "plan": ("symgen.planning.cli", "run a planning scenario"),
    "export-config": ("symgen.planning.export_config", "write a scenario as a C header (symgen_config_t initializer, start state)"),
    "optimize": ("symgen.nlp.cli", "optimize a whole path (CasADi + IPOPT)"),
    "simulate": ("symgen.replay.cli", "replay a run log in MuJoCo"),
    "campaign": ("symgen.campaign.cli", "run a Monte Carlo campaign on Dask (docs/campaigns.md)"),
}

DESCRIPTION = ("Symbolic free-floating space-robot models: check a robot file, generate its C code, "
               "plan, optimize and replay paths. `symgen COMMAND --help` describes each command.")


# OSError numbers that are the machine's state, reported in one line: no space, a file
# size or quota limit, a read-only file system, no permission, an I/O error, a name longer
# than the file system takes
ENVIRONMENT_ERRNOS = frozenset((errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM,
                                errno.EIO, errno.ENAMETOOLONG))


def main(argv: list[str] | None = None) -> int:
    # Ctrl-C and SIGTERM raise (KeyboardInterrupt, Terminated) and are remembered: one that
    # code swallowed (a clean-up callback's "Exception ignored", CasADi's argument
    # conversion, an audit: exit 0 after the signal, the run finished) or turned into another
    # error (CasADi's SystemError, a 40-line traceback) is still the stop. Only a default
    # handler is replaced (a shell's SIG_IGN for a background job is kept).
    stops, old = Stops(), {}
    if threading.current_thread() is threading.main_thread():
        for signum, default in ((signal.SIGINT, signal.default_int_handler), (signal.SIGTERM, signal.SIG_DFL)):
            if signal.getsignal(signum) == default:
                old[signum] = signal.signal(signum, stops)
    stop = None
    try:
        rc = _main(argv)
    except KeyboardInterrupt as e:
        stop = e
    except Exception as e:
        if not stops.hit:
            raise
        stop = stops.stop()
        stop.__cause__ = e
    finally:
        stops.raising = False   # a signal while the handlers are put back: remembered only
        for signum, h in old.items():
            signal.signal(signum, h)
    if stop is None:
        if not stops.hit or rc in (130, 143):   # no signal, or a command that said its stop itself
            return rc
        stop = stops.stop()
    # Ctrl-C or SIGTERM (also while the modules load): what was written is whole
    # (symgen.fileio), no traceback; the status a shell gives a command stopped so
    words = list(sys.argv[1:] if argv is None else argv)
    cmd = next((w for w in words if not w.startswith("-")), None)
    how, code = stop_words(stop)
    note = getattr(stop, "symgen_note", None)   # what the stop left, when a command says it
    try:
        print(f"symgen{' ' + cmd if cmd else ''}: {how}{'; ' + note if note else ''}", file=sys.stderr)
    except OSError:
        pass
    return code


def _standard_streams() -> None:
    """A closed standard stream (`symgen plan ... >&-`) is /dev/null: Python leaves
    sys.stdout None (a traceback at the first flush), and the next file opened would take
    the free descriptor 1 or 2, so that output meant for the terminal went into it."""
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            got = os.open(os.devnull, os.O_RDWR)
            if got != fd:
                os.dup2(got, fd)
                os.close(got)
    if sys.stdout is None:
        sys.stdout = open(os.devnull, "w", encoding="utf-8")
    if sys.stderr is None:
        sys.stderr = open(os.devnull, "w", encoding="utf-8")


class _WatchedStream:
    """sys.stdout as the command writes it, remembering the OSError a write or flush of it
    raised: a full stdout (`> /dev/full`, a full disk under a redirected log) is then said of
    stdout, not of --out."""

    def __init__(self, stream):
        self._stream = stream
        self.failed = None

    def write(self, text):
        try:
            return self._stream.write(text)
        except OSError as e:
            self.failed = e
            raise

    def flush(self):
        try:
            return self._stream.flush()
        except OSError as e:
            self.failed = e
            raise

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _quiet_stdout() -> None:
    """stdout pointed at /dev/null, so the interpreter's flush at exit cannot fail again."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _main(argv: list[str] | None) -> int:
    _standard_streams()
    for stream in (sys.stdout, sys.stderr):
        # a name or description the terminal's encoding cannot show (a Latin-1 locale, a
        # file name that is not UTF-8) is printed escaped, never a UnicodeEncodeError
        try:
            stream.reconfigure(errors="backslashreplace")
        except (AttributeError, ValueError, OSError):
            pass
    parser = argparse.ArgumentParser(prog="symgen", description=DESCRIPTION)
    sub = parser.add_subparsers(dest="command", required=True)
    modules = {}
    for name, (modname, help_text) in COMMANDS.items():
        try:
            mod = importlib.import_module(modname)
        except ModuleNotFoundError as e:
            if e.name is not None and modname.startswith(e.name):
                continue  # that part of symgen is not installed
            raise
        p = sub.add_parser(name, help=help_text, description=help_text)
        mod.add_arguments(p)
        modules[name] = mod
    args = parser.parse_args(argv)
    prog = f"symgen {args.command}"
    plain, sys.stdout = sys.stdout, _WatchedStream(sys.stdout)
    try:
        return _run(modules[args.command], args, prog)
    finally:
        watched, sys.stdout = sys.stdout, plain
        if isinstance(watched, _WatchedStream) and watched.failed is not None:
            _quiet_stdout()


def _run(module, args, prog: str) -> int:
    try:
        rc = int(module.run(args) or 0)
        sys.stdout.flush()
    except BrokenPipeError:
        # the reader went away (`symgen check X | head -1`): what was written stays, no
        # traceback; stdout points at /dev/null so the interpreter's own flush at exit
        # cannot fail again
        _quiet_stdout()
        return 141   # 128 + SIGPIPE, as a shell reports a command stopped by the pipe
    except OSError as e:
        if e.errno not in ENVIRONMENT_ERRNOS:
            raise
        # the machine, not the input or symgen: a full disk, a file-size limit, a read-only or
        # forbidden place (named; what was written is whole, symgen.fileio)
        # stdout itself (its files are whole), else the file named, else --out
        failed = getattr(sys.stdout, "failed", None)
        where = e.filename or ("stdout" if failed is e else getattr(args, "out", None))
        where = f"{where}: " if where else ""
        what = "cannot write" if e.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS) else "cannot access"
        try:
            print(f"{prog}: {where}{what}: {e.strerror or e}", file=sys.stderr)
        except OSError:   # stderr itself is full (`2> /dev/full`): the status says it
            pass
        return 2
    return rc


if __name__ == "__main__":
    sys.exit(main())
