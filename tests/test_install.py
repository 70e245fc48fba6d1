"""symgen installed from a wheel (issue 14, "Installable").

The slow test builds the wheel from a copy of the checkout (a build in place would write
build/ and symgen.egg-info into the repository), checks that it carries the C runtime,
installs it with its dependencies (from the package index) into a fresh virtualenv under
tmp_path, and runs `symgen check`, `symgen generate` and `symgen plan --backend c` from an
empty folder with HOME and the cache folders pointed into tmp_path. It asserts the outputs
and statuses, that the C library went to the XDG cache, and that nothing was written into
the repository, the working folder or HOME except what --out names. About 30 s on the
development machine (2 cores), most of it pip. The fast tests check the cache folder's
environment variables and the runtime lookup of an installed layout.
"""
from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from symgen.cbind import build

ROOT = Path(__file__).resolve().parents[1]
# What a wheel build reads; build outputs and environments are left out of the copy.
COPY_IGNORE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "out", "__pycache__", "*.egg-info",
                                     ".pytest_cache", "*.so", "*.o")
CLEAN_ENV = ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "PYTHONUSERBASE", "VIRTUAL_ENV",
             "SYMGEN_CACHE_DIR", "XDG_CACHE_HOME", "XDG_CONFIG_HOME", "XDG_DATA_HOME")


def _run(cmd, *, cwd, env=None, timeout=600):
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, f"{' '.join(map(str, cmd))} exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc.stdout


def _tree(root: Path, skip=()) -> dict:
    """Every file and folder under root (but skip) with its size and mtime."""
    found = {}
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if x not in skip]
        for name in dirs + files:
            p = Path(d) / name
            st = p.lstat()
            found[str(p.relative_to(root))] = (st.st_size, st.st_mtime_ns)
    return found


def _changes(before: dict, after: dict) -> list[str]:
    return sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    for var in ("SYMGEN_CACHE_DIR", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert build.default_cache_dir() == tmp_path / "home" / ".cache" / "symgen" / "cbind"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert build.default_cache_dir() == tmp_path / "xdg" / "symgen" / "cbind"
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "own"))
    assert build.default_cache_dir() == tmp_path / "own"


def test_runtime_dir_of_the_checkout_and_of_an_installed_layout(tmp_path):
    assert build.RUNTIME_DIR == ROOT / "runtime_c"
    # An installed layout: site-packages/symgen/cbind/build.py beside symgen/_runtime_c.
    site = tmp_path / "lib" / "python3" / "site-packages"
    (site / "symgen" / "cbind").mkdir(parents=True)
    shutil.copy(build.__file__, site / "symgen" / "cbind" / "build.py")
    spec = importlib.util.spec_from_file_location("installed_build", site / "symgen" / "cbind" / "build.py")
    missing = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(missing)
    assert missing.RUNTIME_DIR == site / "symgen" / "_runtime_c"
    with pytest.raises(missing.BuildError, match="_runtime_c/sources.mk: the runtime's source list is missing"):
        missing.runtime_sources()
    shutil.copytree(ROOT / "runtime_c", site / "symgen" / "_runtime_c", ignore=shutil.ignore_patterns("tests"))
    installed = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(installed)
    assert installed.RUNTIME_DIR == site / "symgen" / "_runtime_c"
    assert [p.name for p in installed.runtime_sources()] == [p.name for p in build.runtime_sources()]


def _wheel(tmp_path: Path) -> Path:
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=COPY_IGNORE)
    _run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--wheel-dir", tmp_path / "dist", src],
         cwd=tmp_path)
    (wheel,) = (tmp_path / "dist").glob("symgen-*.whl")
    return wheel


def test_wheel_installs_into_a_fresh_venv_and_runs_anywhere(tmp_path):
    repo_before = _tree(ROOT, skip={".git", ".venv"})
    wheel = _wheel(tmp_path)
    names = set(zipfile.ZipFile(wheel).namelist())
    runtime = ["symgen/_runtime_c/" + str(p.relative_to(ROOT / "runtime_c"))
               for p in build.runtime_sources() + sorted((ROOT / "runtime_c").glob("include/*.h"))
               + sorted((ROOT / "runtime_c").glob("src/*.h"))]
    packaged = runtime + [f"symgen/_runtime_c/{f}" for f in ("sources.mk", "symgen_runtime.mk", "CMakeLists.txt")] \
        + ["symgen/robots/xu2008.toml", "symgen/scenarios/paper-4.2.toml", "symgen/templates/model.c.jinja"]
    assert not [f for f in packaged if f not in names], f"the wheel lacks {[f for f in packaged if f not in names]}"
    assert not [f for f in names if "/tests/" in f], "the wheel carries test files"

    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", venv], cwd=tmp_path)
    _run([venv / "bin" / "python", "-m", "pip", "install", "--quiet", wheel], cwd=tmp_path)

    cwd, home, xdg, out = (tmp_path / d for d in ("cwd", "home", "xdg", "out"))
    for d in (cwd, home):
        d.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in CLEAN_ENV}
    env.update(HOME=str(home), XDG_CACHE_HOME=str(xdg))
    where = _run([venv / "bin" / "python", "-c", "import symgen, symgen.cbind.build as b; print(symgen.__file__); print(b.RUNTIME_DIR)"],
                 cwd=cwd, env=env).split()
    assert all(Path(p).is_relative_to(venv) for p in where), f"the fresh venv imports symgen from {where}"

    symgen = venv / "bin" / "symgen"
    assert "sha256" in _run([symgen, "check", "xu2008"], cwd=cwd, env=env)
    _run([symgen, "generate", "xu2008", "--out", out / "gen" / "xu2008"], cwd=cwd, env=env)
    _run([symgen, "plan", "--scenario", "paper-4.2", "--backend", "c", "--generated-dir", out / "gen" / "xu2008",
          "--out", out / "plan", "--no-figures"], cwd=cwd, env=env)
    summary = json.loads((out / "plan" / "summary.json").read_text())
    assert (summary["backend"], summary["status"], summary["complete"]) == ("c", "OK", True)
    assert len((out / "plan" / "trajectory.csv").read_text().splitlines()) == summary["steps"] + 2  # header, k = 0..steps
    assert len(list((xdg / "symgen" / "cbind").glob("libxu2008_double-*.so"))) == 1

    assert _tree(cwd) == {}, f"written into the working folder: {sorted(_tree(cwd))}"
    assert _tree(home) == {}, f"written into HOME: {sorted(_tree(home))}"
    changed = _changes(repo_before, _tree(ROOT, skip={".git", ".venv"}))
    assert not changed, f"written into the repository: {changed[:20]}"
