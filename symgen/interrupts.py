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
    are replaced (SIGINT's default, SIGTERM's `terminate`), in the main thread only
    (elsewhere no handler can be set): another program's own handling is left alone."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    hit: list[int] = []

    def handler(signum, frame):
        hit.append(signum)
        if raise_inside:
            raise Terminated if signum == signal.SIGTERM else KeyboardInterrupt

    def stop() -> KeyboardInterrupt:
        return Terminated() if hit[0] == signal.SIGTERM else KeyboardInterrupt()

    old = {}
    for signum, raising in ((signal.SIGINT, signal.default_int_handler), (signal.SIGTERM, terminate)):
        if signal.getsignal(signum) is raising:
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
