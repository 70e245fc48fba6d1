"""symgen installed from a wheel (issue 14, "Installable").

The module fixture builds the wheel from a copy of the checkout (a build in place would
write build/ and symgen.egg-info into the repository) and installs it, with its
dependencies from the package index, into a fresh virtualenv under a temporary folder. The
tests check that the wheel carries the C runtime and the data files, then run the installed
`symgen check` (and `python -m symgen check`), `generate` and `plan --backend c` (double by
path; double and float through the generated-folder search, which generates into the
cache) from an empty folder, with HOME and XDG_CACHE_HOME in tmp_path and no PYTHONPATH.
They assert the statuses and outputs, that the models and libraries went to the XDG cache,
and that nothing was written into the repository, the working folder or HOME. About 30 s
on an idle 2-core machine (60 s under load), most of it pip. The two fast tests check the
cache folder's environment variables and the runtime lookup of an installed layout.
"""
from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import zipfile
from dataclasses import dataclass
from pathlib import Path

import pytest

from symgen.cbind import build

ROOT = Path(__file__).resolve().parents[2]
# What a wheel build reads; build outputs and environments are left out of the copy.
COPY_IGNORE = shutil.ignore_patterns(".git", ".venv", "build", "dist", "out", "__pycache__", "*.egg-info",
                                     ".pytest_cache", "*.so", "*.o")
# Folders other tests write while this one runs (pytest-xdist workers: the target and
# solve-study builds, bench caches, bytecode); git ignores them all (.gitignore).
REPO_SKIP = {".git", ".venv", "build", "__pycache__", ".pytest_cache"}
# and files (tests/gates/test_target.py's results, git-ignored)
REPO_SKIP_FILES = {"target/measured.json"}
CLEAN_ENV = ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP", "PYTHONUSERBASE", "VIRTUAL_ENV",
             "SYMGEN_CACHE_DIR", "XDG_CACHE_HOME", "XDG_CONFIG_HOME", "XDG_DATA_HOME")


def _run(cmd, *, cwd, env=None, timeout=600):
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, \
        f"{' '.join(map(str, cmd))} exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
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


@dataclass
class Installed:
    wheel: Path
    venv: Path
    repo_before: dict

    @property
    def symgen(self) -> Path:
        return self.venv / "bin" / "symgen"

    def sandbox(self, tmp_path: Path):
        """An empty working folder, HOME and XDG cache under tmp_path, and the environment
        that points there (no PYTHONPATH: the checkout must not leak in)."""
        cwd, home, xdg = (tmp_path / d for d in ("cwd", "home", "xdg"))
        for d in (cwd, home):
            d.mkdir()
        env = {k: v for k, v in os.environ.items() if k not in CLEAN_ENV}
        env.update(HOME=str(home), XDG_CACHE_HOME=str(xdg))
        return cwd, home, xdg, env

    def assert_untouched(self, cwd: Path, home: Path):
        assert _tree(cwd) == {}, f"written into the working folder: {sorted(_tree(cwd))}"
        assert _tree(home) == {}, f"written into HOME: {sorted(_tree(home))}"
        changed = [c for c in _changes(self.repo_before, _tree(ROOT, skip=REPO_SKIP)) if c not in REPO_SKIP_FILES]
        assert not changed, f"written into the repository: {changed[:20]}"


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel built from a copy of the checkout and installed, with its dependencies from
    the package index, into a fresh virtualenv outside the repository."""
    tmp = tmp_path_factory.mktemp("install")
    repo_before = _tree(ROOT, skip=REPO_SKIP)
    wheel = _wheel(tmp)
    venv = tmp / "venv"
    _run([sys.executable, "-m", "venv", venv], cwd=tmp)
    _run([venv / "bin" / "python", "-m", "pip", "install", "--quiet", wheel], cwd=tmp)
    yield Installed(wheel, venv, repo_before)
    shutil.rmtree(tmp, ignore_errors=True)   # ~400 MB (casadi, numpy): not left for pytest's retention


def test_wheel_carries_the_runtime_and_the_data_files(installed):
    names = set(zipfile.ZipFile(installed.wheel).namelist())
    runtime = ROOT / "runtime_c"
    expected = ["symgen/_runtime_c/" + str(p.relative_to(runtime)) for p in
                build.runtime_sources() + sorted(runtime.glob("include/*.h")) + sorted(runtime.glob("src/*.h"))]
    expected += [f"symgen/_runtime_c/{f}" for f in ("sources.mk", "symgen_runtime.mk", "CMakeLists.txt")]
    expected += ["symgen/robots/xu2008.toml", "symgen/scenarios/paper-4.2.toml", "symgen/templates/model.c.jinja"]
    assert not [f for f in expected if f not in names], f"the wheel lacks {[f for f in expected if f not in names]}"
    assert not [f for f in names if "/tests/" in f], "the wheel carries test files"


def test_installed_symgen_runs_the_c_backend_from_any_folder(installed, tmp_path):
    cwd, home, xdg, env = installed.sandbox(tmp_path)
    out = tmp_path / "out"
    where = _run([installed.venv / "bin" / "python", "-c",
                  "import symgen, symgen.cbind.build as b; print(symgen.__file__); print(b.RUNTIME_DIR)"],
                 cwd=cwd, env=env).split()
    assert all(Path(p).is_relative_to(installed.venv) for p in where), f"the fresh venv imports symgen from {where}"

    assert "sha256" in _run([installed.symgen, "check", "xu2008"], cwd=cwd, env=env)
    assert "sha256" in _run([installed.venv / "bin" / "python", "-m", "symgen", "check", "xu2008"], cwd=cwd, env=env)
    _run([installed.symgen, "generate", "xu2008", "--out", out / "gen" / "xu2008"], cwd=cwd, env=env)
    _run([installed.symgen, "plan", "--scenario", "paper-4.2", "--backend", "c",
          "--generated-dir", out / "gen" / "xu2008", "--out", out / "plan", "--no-figures"], cwd=cwd, env=env)
    summary = json.loads((out / "plan" / "summary.json").read_text())
    assert (summary["backend"], summary["status"], summary["complete"]) == ("c", "OK", True)
    rows = (out / "plan" / "trajectory.csv").read_text().splitlines()
    assert len(rows) == summary["steps"] + 2   # the header, then k = 0..steps
    assert len(list((xdg / "symgen" / "cbind").glob("libxu2008_double-*.so"))) == 1
    installed.assert_untouched(cwd, home)


def test_installed_symgen_finds_the_model_double_and_float(installed, tmp_path):
    cwd, home, xdg, env = installed.sandbox(tmp_path)
    if "--precision" not in _run([installed.symgen, "plan", "--help"], cwd=cwd, env=env):
        pytest.skip("symgen plan has no --precision yet (binding's search order and float build)")
    for precision, backend in (("double", "c"), ("float", "c-float")):
        out = tmp_path / "out" / precision
        _run([installed.symgen, "plan", "--scenario", "paper-4.2", "--backend", "c", "--precision", precision,
              "--out", out, "--no-figures"], cwd=cwd, env=env)
        summary = json.loads((out / "summary.json").read_text())
        assert (summary["backend"], summary["status"], summary["complete"]) == (backend, "OK", True)
        assert {p.name for p in out.iterdir()} == {"trajectory.csv", "summary.json", "runlog.npz"}
    # no generated folder is installed: both models were generated into the cache, then built there
    models = sorted(p.name.split("-")[0] for p in (xdg / "symgen" / "generated").iterdir())
    assert models == ["xu2008", "xu2008_float"]
    assert len(list((xdg / "symgen" / "cbind").glob("*.so"))) == 2
    installed.assert_untouched(cwd, home)
