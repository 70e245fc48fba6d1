"""Packaging hook (the metadata is in pyproject.toml): a built wheel carries the C runtime.

build_py copies the runtime's build inputs from runtime_c/ (RUNTIME_FILES: the public and
private headers, the sources, sources.mk and the Make/CMake fragments) into the package as
symgen/_runtime_c/, so an installed symgen can compile its C backend. The copy is made in
the build folder only, never in the source tree; an editable install (and the checkout)
use runtime_c/ itself (symgen.cbind.build.RUNTIME_DIR looks there first).
"""
from __future__ import annotations

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

RUNTIME_SOURCE = Path("runtime_c")
RUNTIME_PACKAGE_DIR = Path("symgen") / "_runtime_c"
RUNTIME_FILES = ("include/*.h", "src/*.c", "src/*.h", "sources.mk", "symgen_runtime.mk",
                 "CMakeLists.txt", "README.md")


def runtime_files() -> list[Path]:
    """The runtime files a wheel carries, relative to runtime_c/."""
    if not (RUNTIME_SOURCE / "sources.mk").is_file():
        raise SystemExit(f"{RUNTIME_SOURCE / 'sources.mk'}: missing "
                         "(build from a checkout or an sdist that holds runtime_c/)")
    return sorted({p.relative_to(RUNTIME_SOURCE) for pattern in RUNTIME_FILES for p in RUNTIME_SOURCE.glob(pattern)})


class BuildPyWithRuntime(build_py):
    """build_py, plus runtime_c/ copied into build_lib/symgen/_runtime_c (not in editable mode)."""

    def _runtime_targets(self) -> list[tuple[Path, Path]]:
        if getattr(self, "editable_mode", False):
            return []
        return [(RUNTIME_SOURCE / f, Path(self.build_lib) / RUNTIME_PACKAGE_DIR / f) for f in runtime_files()]

    def run(self):
        super().run()
        for src, dest in self._runtime_targets():
            self.mkpath(str(dest.parent))
            self.copy_file(str(src), str(dest))

    def get_outputs(self, include_bytecode=True):
        return super().get_outputs(include_bytecode) + [str(d) for _, d in self._runtime_targets()]


setup(cmdclass={"build_py": BuildPyWithRuntime})
