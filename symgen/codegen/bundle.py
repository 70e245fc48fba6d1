"""`symgen generate --with-runtime`: the C runtime copied into the generated folder.

The copy goes in the subfolder RUNTIME_SUBDIR ("symgen_runtime/") of the generated folder,
so the folder alone builds (OSQP's codegen does the same). It holds what a build reads:
the public headers, the private header(s) of src/, the sources that runtime_c/sources.mk
lists (the one list), sources.mk itself and the runtime's Make and CMake files; from the
runtime folder symgen uses (runtime_c/ of a checkout, the copy inside an installed wheel:
symgen.cbind.build.RUNTIME_DIR). The generated <robot>.mk and CMakeLists.txt look for it
first (docs/output.md, "Building the generated folder").

The copied files are listed, with their hashes, in the folder's manifest.json like every
other generated file, so a rerun replaces them and nothing else.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from ..cbind.build import RUNTIME_DIR, runtime_sources
from .generator import GeneratedFile

RUNTIME_SUBDIR = "symgen_runtime"
BUILD_FILES = ("sources.mk", "symgen_runtime.mk", "CMakeLists.txt", "README.md")
MANIFEST = "manifest.json"


def runtime_files(runtime_dir: str | Path | None = None) -> list[GeneratedFile]:
    """The runtime's build inputs as generated files named RUNTIME_SUBDIR/<path in runtime_c>."""
    runtime = Path(runtime_dir) if runtime_dir is not None else RUNTIME_DIR
    paths = set(runtime_sources(runtime))  # BuildError naming sources.mk when the runtime is missing
    paths |= set(runtime.glob("include/*.h")) | set(runtime.glob("src/*.h"))
    paths |= {runtime / f for f in BUILD_FILES if (runtime / f).is_file()}
    return [GeneratedFile(f"{RUNTIME_SUBDIR}/{p.relative_to(runtime).as_posix()}", p.read_text(encoding="utf-8"))
            for p in sorted(paths)]


def with_runtime(files: list[GeneratedFile], extra: list[GeneratedFile]) -> list[GeneratedFile]:
    """`files` (what symgen.codegen.generator.generate returned) plus the runtime copy `extra`
    (runtime_files()), the manifest's file table extended by the copied files and its
    `runtime` set to the subfolder."""
    (manifest,) = [f for f in files if f.name == MANIFEST]
    m = json.loads(manifest.text)
    m["files"].update({f.name: hashlib.sha256(f.text.encode()).hexdigest() for f in extra})
    m["runtime"] = RUNTIME_SUBDIR
    text = json.dumps(m, indent=2, sort_keys=True) + "\n"
    return [f for f in files if f.name != MANIFEST] + extra + [GeneratedFile(MANIFEST, text)]
