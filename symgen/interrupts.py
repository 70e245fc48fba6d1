"""How a command is stopped: Ctrl-C (KeyboardInterrupt) or SIGTERM (Terminated, raised by
the handler symgen.cli installs). One small module imported by the command line and by the
commands that report a stop themselves (symgen campaign), so that there is one Terminated
class even when symgen.cli runs as `python -m symgen.cli` (then __main__, a second copy of
that module)."""
from __future__ import annotations

import contextlib
import signal
import threading


class Terminated(KeyboardInterrupt):
    """SIGTERM (a batch system's stop, `kill`): unwinds like Ctrl-C, so that temporary files
    and staging folders are removed on the way out."""


def terminate(signum, frame):
    """The SIGTERM handler: raise Terminated where the main thread is."""
    raise Terminated


class Stops:
    """The SIGINT and SIGTERM handler of a whole command (symgen.cli.main installs it): it
    raises KeyboardInterrupt or Terminated where the main thread is, as Python's own and
    `terminate` do, and remembers the signal. Code that swallows the exception (a clean-up
    callback's "Exception ignored in ...", CasADi's conversion of arguments, which discards
    an error raised in a callback) cannot lose the stop then: the command line asks `hit`
    when the command returns or fails. `raising` False: only remember (while the handlers
    are put back)."""

    def __init__(self):
        self.hit: list[int] = []
        self.raising = True

    def __call__(self, signum, frame):
        self.hit.append(signum)
        if self.raising:
            raise Terminated if signum == signal.SIGTERM else KeyboardInterrupt

    def stop(self) -> KeyboardInterrupt:
        """The exception of the first signal remembered."""
        return Terminated() if self.hit[0] == signal.SIGTERM else KeyboardInterrupt()


def _raises(handler) -> bool:
    """A handler that raises at the signal: Python's SIGINT default, `terminate`, a Stops."""
    return handler is signal.default_int_handler or handler is terminate or isinstance(handler, Stops)


def stop_words(e: BaseException) -> tuple[str, int]:
    """("terminated", 143) for SIGTERM, ("interrupted", 130) for Ctrl-C: what the command
    prints and the status a shell gives a command stopped so."""
    return ("terminated", 143) if isinstance(e, Terminated) else ("interrupted", 130)


@contextlib.contextmanager
def remembered(raise_inside: bool):
    """A Ctrl-C or SIGTERM during the block that code in it swallows is still a stop: the
    signal is remembered, and raised again (KeyboardInterrupt or Terminated) once the block
    ends. For code that catches BaseException: trimesh's import, which `import yourdfpy`
    runs (0.8 s in which a Ctrl-C or SIGTERM was lost and the command ran to its end), and
    CasADi's IPOPT callbacks (a Ctrl-C there returned a failed solve).
    raise_inside: also raise at the signal, as without the block (a solve stops there);
    otherwise the block runs to its end first. An error the block raises after the signal
    (the interrupt turned into a RuntimeError) is the stop too. Only the handlers that raise
    are replaced (SIGINT's default, SIGTERM's `terminate`, the command's Stops, which is told
    of the signal too), in the main thread only
    (elsewhere no handler can be set): another program's own handling is left alone."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    hit: list[int] = []

    def handler(signum, frame):
        hit.append(signum)
        if isinstance(old.get(signum), Stops):   # the command's record too
            old[signum].hit.append(signum)
        if raise_inside:
            raise Terminated if signum == signal.SIGTERM else KeyboardInterrupt

    def stop() -> KeyboardInterrupt:
        return Terminated() if hit[0] == signal.SIGTERM else KeyboardInterrupt()

    old = {}
    for signum in (signal.SIGINT, signal.SIGTERM):
        if _raises(signal.getsignal(signum)):
            old[signum] = signal.signal(signum, handler)
    try:
        yield
    except BaseException as e:
        if hit and not isinstance(e, KeyboardInterrupt):   # the stop turned into another error
            raise stop() from e
        raise
    finally:
        for signum, h in old.items():
            signal.signal(signum, h)
    if hit:
        raise stop()
