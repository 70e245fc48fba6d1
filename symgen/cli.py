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

from .interrupts import Terminated, stop_words, terminate  # noqa: F401 (symgen.cli.Terminated)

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
# size or quota limit, a read-only file system, no permission, an I/O error
ENVIRONMENT_ERRNOS = frozenset((errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM,
                                errno.EIO))


def main(argv: list[str] | None = None) -> int:
    sigterm = None
    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:
        sigterm = signal.signal(signal.SIGTERM, terminate)
    try:
        return _main(argv)
    except KeyboardInterrupt as e:
        # Ctrl-C or SIGTERM (also while the modules load): what was written is whole
        # (symgen.fileio), no traceback; the status a shell gives a command stopped so
        words = list(sys.argv[1:] if argv is None else argv)
        cmd = next((w for w in words if not w.startswith("-")), None)
        how, code = stop_words(e)
        print(f"symgen{' ' + cmd if cmd else ''}: {how}", file=sys.stderr)
        return code
    finally:
        if sigterm is not None:
            signal.signal(signal.SIGTERM, sigterm)


def _main(argv: list[str] | None) -> int:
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
    try:
        rc = int(modules[args.command].run(args) or 0)
        sys.stdout.flush()
    except BrokenPipeError:
        # the reader went away (`symgen check X | head -1`): what was written stays, no
        # traceback; stdout points at /dev/null so the interpreter's own flush at exit
        # cannot fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141   # 128 + SIGPIPE, as a shell reports a command stopped by the pipe
    except OSError as e:
        if e.errno not in ENVIRONMENT_ERRNOS:
            raise
        # the machine, not the input or symgen: a full disk, a file-size limit, a read-only or
        # forbidden place (named; what was written is whole, symgen.fileio)
        where = e.filename or getattr(args, "out", None)
        where = f"{where}: " if where else ""
        what = "cannot write" if e.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS) else "cannot access"
        print(f"{prog}: {where}{what}: {e.strerror or e}", file=sys.stderr)
        return 2
    return rc


if __name__ == "__main__":
    sys.exit(main())
