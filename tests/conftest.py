"""Tests by layer: model/, codegen/, runtime/, planner/, nlp/, replay/, campaign/, and gates/
(the toolchain and quality gates: warnings, analyzers, sanitizers, valgrind, fuzzing, the
embedded targets, the firmware-tree build, the installed wheel, the benchmark smoke runs).
The shared helpers (_helpers.py, data/) stay here; this puts them on the import path."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import signal

# The tests of Ctrl-C (the campaign's, optimize's) expect a terminal's SIGINT: a suite
# started from a non-interactive shell's background job (`make test &`, a CI runner's
# script) inherits SIGINT ignored, and the processes the tests start would ignore it too.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)
