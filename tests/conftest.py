"""Tests by layer: model/, codegen/, runtime/, planner/, nlp/, replay/, campaign/, and gates/
(the toolchain and quality gates: warnings, analyzers, sanitizers, valgrind, fuzzing, the
embedded targets, the firmware-tree build, the installed wheel, the benchmark smoke runs).
The shared helpers (_helpers.py, data/) stay here; this puts them on the import path."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
