"""The generated expression file builds warning-free with -Wmissing-prototypes (flight
builds use it): it includes its own header, and CasADi's helpers are static (checked on the
committed generated folders, double and float, with gcc and clang when present)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow", "-Wmissing-prototypes",
         "-Wstrict-prototypes", "-Werror", "-c", "-o", "/dev/null"]


@pytest.mark.parametrize("cc", ["gcc", "clang"])
@pytest.mark.parametrize("folder", ["xu2008", "xu2008_float"])
def test_expression_file_has_prototypes(cc, folder):
    if shutil.which(cc) is None:
        pytest.skip(f"{cc} not installed")
    gen = ROOT / "generated" / folder
    defs = ["-DSYMGEN_USE_FLOAT"] if folder.endswith("_float") else []
    proc = subprocess.run([cc, *FLAGS, *defs, f"-I{ROOT / 'runtime_c' / 'include'}", f"-I{gen}",
                           str(gen / "xu2008_expr.c")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    text = (gen / "xu2008_expr.c").read_text()
    assert '#include "xu2008_expr.h"' in text and "static casadi_real casadi_sq(" in text
