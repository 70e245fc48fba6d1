"""A Ctrl-C or SIGTERM while a URDF command imports yourdfpy was lost (an audit): trimesh's
import, which yourdfpy runs (0.8 s), catches BaseException, so the KeyboardInterrupt or
Terminated raised in it vanished and the command ran to its end with exit 0. The signal is
now remembered during that import and raised once it returns (symgen.interrupts.remembered).

The test makes the swallowing deterministic: an import hook sends the signal at trimesh's
import and catches BaseException around it, as trimesh does."""
from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest

from symgen import interrupts

URDF = Path(__file__).resolve().parents[1] / "data" / "urdf" / "small_tree.urdf"

SWALLOWING_IMPORT = r'''
import importlib.abc, os, signal, sys

class Swallow(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "trimesh":
            sys.meta_path.remove(self)
            try:                      # what trimesh's import does with an interrupt
                os.kill(os.getpid(), getattr(signal, sys.argv[2]))
                for _ in range(100000):
                    pass
            except BaseException:
                pass
        return None

sys.meta_path.insert(0, Swallow())
from symgen.cli import main
sys.exit(main(["check", sys.argv[1]]))
'''


@pytest.mark.parametrize("sig, words, code", [("SIGINT", "interrupted", 130), ("SIGTERM", "terminated", 143)])
def test_a_signal_during_the_urdf_import_stops_the_command(sig, words, code):
    p = subprocess.run([sys.executable, "-c", SWALLOWING_IMPORT, str(URDF), sig], capture_output=True,
                       text=True, timeout=120)
    assert (p.returncode, p.stderr, p.stdout) == (code, f"symgen check: {words}\n", ""), (p.returncode, p.stderr)


def test_remembered_raises_after_the_block_and_restores_the_handlers():
    import os

    with pytest.raises(KeyboardInterrupt):
        with interrupts.remembered(raise_inside=False):
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(100000):   # the handler runs here and raises nothing
                pass
            ran_on = True
    assert ran_on
    with interrupts.remembered(raise_inside=False):   # no signal: nothing raised
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_interrupt_turned_into_another_error_is_still_the_stop():
    import os

    with pytest.raises(KeyboardInterrupt) as e:
        with interrupts.remembered(raise_inside=True):
            try:
                os.kill(os.getpid(), signal.SIGINT)
                for _ in range(100000):
                    pass
            except KeyboardInterrupt:
                raise RuntimeError("KeyboardInterrupt") from None   # what a C++ wrapper may do
    assert type(e.value) is KeyboardInterrupt and isinstance(e.value.__cause__, RuntimeError)
    with pytest.raises(ValueError):   # no signal: the block's own error as it is
        with interrupts.remembered(raise_inside=True):
            raise ValueError("x")
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


SWALLOWED_ELSEWHERE = r'''
import os, signal, sys
from symgen import check
from symgen.cli import main

real = check.summary

def summary(robot, fk=None):   # a callback that swallows the interrupt (CasADi's argument conversion,
    try:              # a weakref clean-up's "Exception ignored"), or turns it into another error
        os.kill(os.getpid(), getattr(signal, sys.argv[2]))
        for _ in range(100000):
            pass
    except BaseException:
        if sys.argv[3] == "other":
            raise SystemError("<function DM.__array__> returned a result with an exception set")
    return real(robot, fk)

check.summary = summary
sys.exit(main(["check", sys.argv[1]]))
'''


@pytest.mark.parametrize("how", ["swallowed", "other"])
@pytest.mark.parametrize("sig, words, code", [("SIGINT", "interrupted", 130), ("SIGTERM", "terminated", 143)])
def test_a_signal_swallowed_anywhere_in_a_command_still_stops_it(sig, words, code, how):
    """An audit: a Ctrl-C or SIGTERM that code swallowed outside the guarded places (a
    clean-up callback, CasADi while it builds the model) was lost, exit 0; one turned into
    CasADi's SystemError was a 40-line traceback. The command line remembers every signal:
    the command ends with the stop's line and status."""
    p = subprocess.run([sys.executable, "-c", SWALLOWED_ELSEWHERE, str(URDF), sig, how], capture_output=True,
                       text=True, timeout=120)
    assert (p.returncode, p.stderr) == (code, f"symgen check: {words}\n"), (p.returncode, p.stderr)


def test_main_puts_the_handlers_back():
    from symgen.cli import main

    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    assert main(["check", str(URDF)]) == 0
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before
