"""Play an optimized joint table in C and get the base attitude back, to compare with the
Python reference (symgen.nlp.verify.integrate, the same algorithm).

    lib = build_library("generated/xu2008", "build/playback")     # runtime + model (cached)
    out = play(lib, "xu2008_model", t, theta, qdot, quat0, dt, "rk4")

The C playback is the runtime's (runtime_c/src/symgen_playback.c), driven through the one
binding (symgen.cbind.playback); this module only names the library it needs.
"""
from __future__ import annotations

from pathlib import Path

from ..cbind.build import build_library as _build
from ..cbind.playback import PlaybackError, play, table_eval  # noqa: F401  (this module's API)


def build_library(generated_dir, out_dir=None, precision: str = "double") -> Path:
    """The runtime (playback included) and a generated robot model in one shared library;
    out_dir is the build cache folder (symgen.cbind.build.build_library)."""
    return _build(generated_dir, precision=precision, cache_dir=out_dir)
