"""How a command is stopped: Ctrl-C (KeyboardInterrupt) or SIGTERM (Terminated, raised by
the handler symgen.cli installs). One small module imported by the command line and by the
commands that report a stop themselves (symgen campaign), so that there is one Terminated
class even when symgen.cli runs as `python -m symgen.cli` (then __main__, a second copy of
that module)."""
from __future__ import annotations


class Terminated(KeyboardInterrupt):
    """SIGTERM (a batch system's stop, `kill`): unwinds like Ctrl-C, so that temporary files
    and staging folders are removed on the way out."""


def terminate(signum, frame):
    """The SIGTERM handler: raise Terminated where the main thread is."""
    raise Terminated


def stop_words(e: BaseException) -> tuple[str, int]:
    """("terminated", 143) for SIGTERM, ("interrupted", 130) for Ctrl-C: what the command
    prints and the status a shell gives a command stopped so."""
    return ("terminated", 143) if isinstance(e, Terminated) else ("interrupted", 130)
