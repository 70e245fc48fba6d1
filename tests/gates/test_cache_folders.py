"""The C backend's user caches (symgen.cbind.build, symgen.planning.generated) as a user
meets them: where $SYMGEN_CACHE_DIR puts the libraries and the generated models (inside it,
also when the value is relative), what a cache folder that cannot be written gives (one
line, exit status 2, nothing written), the permissions of what goes in (readable by the
other users of a shared cache, as the umask allows), a compiler given as several words
($CC="ccache gcc"), a cache key that does not depend on how a folder's path is spelled, and
a reader that closes the pipe early (`symgen check xu2008 | head -1`)."""
from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from symgen import cli
from symgen.cbind import build
from symgen.cbind.library import Library
from symgen.planning import generated
from symgen.planning.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def _own_scenario(tmp_path: Path) -> Path:
    """paper-4.2 on an edited copy of the paper's robot file outside the checkout (another
    robot: a rate limit changed, so the repository's generated folder does not apply: the C
    backend generates into the cache)."""
    (tmp_path / "robots").mkdir()
    robot = (ROOT / "symgen" / "robots" / "xu2008.toml").read_text()
    edited = robot.replace("rate_limit = 30.0", "rate_limit = 29.0", 1)
    assert edited != robot
    (tmp_path / "robots" / "xu2008.toml").write_text("# the user's copy\n" + edited)
    text = (ROOT / "symgen" / "scenarios" / "paper-4.2.toml").read_text()
    lines = [line for line in text.splitlines() if not line.strip().startswith("robot")]
    path = tmp_path / "own.toml"
    path.write_text(f'robot = "{tmp_path / "robots" / "xu2008.toml"}"\n' + "\n".join(lines) + "\n")
    return path


def test_both_caches_are_inside_a_relative_symgen_cache_dir(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SYMGEN_CACHE_DIR", "rel/cache")
    assert build.default_cache_dir() == tmp_path / "rel" / "cache"
    assert build.model_cache_dir() == tmp_path / "rel" / "cache" / "generated"
    assert generated.cache_root() == build.model_cache_dir()
    monkeypatch.delenv("SYMGEN_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert build.model_cache_dir() == tmp_path / "xdg" / "symgen" / "generated"
    monkeypatch.setenv("XDG_CACHE_HOME", "xdg")   # relative: invalid by the XDG spec, ignored
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert build.default_cache_dir() == tmp_path / "home" / ".cache" / "symgen" / "cbind"
    assert build.model_cache_dir() == tmp_path / "home" / ".cache" / "symgen" / "generated"


def test_model_cache_entry_is_inside_the_cache_and_readable_by_all(monkeypatch, tmp_path, umask_022):
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    sc = load_scenario(_own_scenario(tmp_path))
    folder, how = generated.find_generated(sc, "double")
    assert how == "generated into the cache"
    assert folder.parent == tmp_path / "cache" / "generated"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache", "own.toml", "robots"]   # nothing beside it
    assert stat.S_IMODE(folder.stat().st_mode) == 0o755   # not mkdtemp's 0700
    assert {stat.S_IMODE(f.stat().st_mode) for f in folder.iterdir()} == {0o644}
    lib = build.build_library(folder)
    assert lib.parent == tmp_path / "cache"
    assert stat.S_IMODE(lib.stat().st_mode) == 0o755     # not mkstemp's 0600


@pytest.mark.parametrize("where", ["a-file", "a-file/below"])
def test_a_cache_that_cannot_be_written_is_one_line(monkeypatch, tmp_path, capsys, where):
    (tmp_path / "a-file").write_text("the user's\n")
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / where))
    scen = _own_scenario(tmp_path)
    for precision in ("double", "float"):
        rc = cli.main(["plan", "--scenario", str(scen), "--backend", "c", "--precision", precision,
                       "--out", str(tmp_path / "out"), "--no-figures"])
        err = capsys.readouterr().err
        assert rc == 2
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert "cannot write the model cache" in err and str(tmp_path / where) in err, err
    assert (tmp_path / "a-file").read_text() == "the user's\n"
    assert not (tmp_path / "out").exists()
    with pytest.raises(build.BuildError, match="cannot write the library cache"):
        build.build_library(ROOT / "generated" / "xu2008", cache_dir=tmp_path / where)


def test_a_cache_that_cannot_be_read_is_one_line(monkeypatch, tmp_path, capsys):
    """A cache folder the user may not enter (another user's, umask 077): Python 3.11's
    Path.is_file raises PermissionError there (as root the folder would be entered, so the
    refusal is simulated below the cache)."""
    cache = tmp_path / "theirs"
    real = Path.is_file

    def is_file(self):
        if str(self).startswith(str(cache)):
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(Path, "is_file", is_file)
    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(cache))
    for args in ([], ["--generated-dir", str(ROOT / "generated" / "xu2008")]):
        scen = _own_scenario(tmp_path) if not args else "paper-4.1"
        rc = cli.main(["plan", "--scenario", str(scen), "--backend", "c", "--out", str(tmp_path / "out"),
                       "--no-figures", *args])
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and "Traceback" not in err, err
        assert "cannot read the" in err and str(cache) in err, err
    assert not (tmp_path / "out").exists()


def test_compiler_given_as_several_words(monkeypatch, tmp_path, capsys):
    cc = build.find_compiler()
    monkeypatch.setenv("CC", f"env {' '.join(cc)}")
    words = build.find_compiler()
    assert words == ("env", *cc)
    assert build._accepts(words, "-O2")
    lib = build.build_library(ROOT / "generated" / "xu2008", cache_dir=tmp_path)
    assert Library(lib).dll is not None
    for flag in ("-ffast-math", "-Ofast", "-mdaz-ftz"):   # they change the planner's results
        monkeypatch.setenv("CC", f"{' '.join(cc)} -O1 {flag}")
        with pytest.raises(build.BuildError, match=f"CC.*{flag} changes the planner's floating-point results"):
            build.find_compiler()
    monkeypatch.setenv("CC", "no-such-compiler -g")
    with pytest.raises(build.BuildError, match=r"no C compiler found \(no-such-compiler -g; set CC\)"):
        build.find_compiler()
    rc = cli.main(["plan", "--scenario", "paper-4.2", "--backend", "c", "--out", str(tmp_path / "o"),
                   "--no-figures", "--build-dir", str(tmp_path / "b")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("no C compiler found") == 1 and err.count("\n") == 1, err


def test_failed_compile_is_one_line_without_the_command(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("CC", shutil.which("false"))
    rc = cli.main(["plan", "--scenario", "paper-4.2", "--backend", "c", "--out", str(tmp_path / "o"),
                   "--no-figures", "--build-dir", str(tmp_path / "b")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "-std=c99" not in err, err


def test_library_key_does_not_depend_on_the_folder_spelling(monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    a = build.build_library(ROOT / "generated" / "xu2008", cache_dir=tmp_path)
    b = build.build_library(Path("generated") / "xu2008", cache_dir=tmp_path)
    c = build.build_library(Path("generated") / ".." / "generated" / "xu2008", cache_dir=tmp_path)
    assert a == b == c
    assert len(list(tmp_path.glob("*.so"))) == 1


def test_a_cached_library_cut_short_is_built_again(tmp_path):
    """A cached library truncated outside symgen (a full disk while copying a cache, a
    partial rsync) was loaded and the process died of SIGBUS (exit 135) on the first call
    into the missing pages. build_library checks that the file is as long as its ELF headers
    say, and builds it again otherwise; the planner then runs."""
    import subprocess
    import sys

    lib = build.build_library(ROOT / "generated" / "xu2008", cache_dir=tmp_path)
    whole = lib.stat().st_size
    assert build.complete_library(lib)
    for size in (whole - 1, whole // 3, 10):
        with open(lib, "r+b") as f:
            f.truncate(size)
        assert not build.complete_library(lib)
        assert build.build_library(ROOT / "generated" / "xu2008", cache_dir=tmp_path) == lib
        assert lib.stat().st_size == whole and build.complete_library(lib)
    with open(lib, "r+b") as f:
        f.truncate(whole // 3)
    env = {**os.environ, "SYMGEN_CACHE_DIR": str(tmp_path)}
    r = subprocess.run([sys.executable, "-m", "symgen", "plan", "--scenario", "paper-4.2", "--backend", "c",
                        "--out", str(tmp_path / "run"), "--no-figures", "--build-dir", str(tmp_path)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, (r.returncode, r.stderr)


def test_a_library_that_cannot_be_loaded_is_a_build_error(tmp_path):
    bad = tmp_path / "libnot.so"
    bad.write_bytes(b"not an ELF file")
    with pytest.raises(build.BuildError, match="cannot load the runtime library"):
        Library(bad)


def test_reader_closing_the_pipe_early_gives_no_traceback(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run(f"'{sys.executable}' -m symgen check xu2008 | true", shell=True, cwd=tmp_path,
                          capture_output=True, text=True, env=env, timeout=120)
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr, proc.stderr


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_or_closed_stdout_is_said_of_stdout(tmp_path):
    """stdout closed (`>&-`) was a traceback (sys.stdout None); a full stdout (`> /dev/full`)
    was blamed on --out ("run: cannot write", the run folder whole) with "Exception ignored"
    lines and exit 120."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    cmd = f"'{sys.executable}' -m symgen plan --scenario paper-4.1 --backend python --no-figures --out"
    full = subprocess.run(f"{cmd} run > /dev/full", shell=True, cwd=tmp_path, capture_output=True, text=True,
                          env=env, timeout=300)
    assert full.returncode == 2 and full.stderr == "symgen plan: stdout: cannot write: No space left on device\n", \
        full.stderr
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["runlog.npz", "summary.json", "trajectory.csv"]
    closed = subprocess.run(f"{cmd} run2 >&-", shell=True, cwd=tmp_path, capture_output=True, text=True,
                            env=env, timeout=300)
    assert closed.returncode == 0 and closed.stderr == "", closed.stderr
    # nothing meant for the terminal went into the run's files (descriptor 1 was free)
    assert (tmp_path / "run2" / "summary.json").read_text().startswith("{")
    assert "wrote" not in (tmp_path / "run2" / "trajectory.csv").read_text()
    # bad input with a full stderr: the bad input's status, 2 (was 1, a traceback's, on a stderr
    # that could not show it)
    bad = subprocess.run(f"'{sys.executable}' -m symgen plan --scenario no-such-scenario --out x 2> /dev/full",
                         shell=True, cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300)
    assert bad.returncode == 2 and not (tmp_path / "x").exists(), bad.stdout


def test_a_users_c_file_in_the_generated_folder_is_not_compiled(tmp_path):
    gen = tmp_path / "gen"
    shutil.copytree(ROOT / "generated" / "xu2008", gen)
    (gen / "my_notes.c").write_text("this is not C\n")
    assert [p.name for p in build.generated_sources(gen)] == ["xu2008_dls.c", "xu2008_expr.c", "xu2008_model.c"]
    lib = build.build_library(gen, cache_dir=tmp_path / "cache")
    assert Library(lib).dll is not None
    assert (gen / "my_notes.c").read_text() == "this is not C\n"


def test_no_home_directory_is_one_line_and_the_python_backend_runs(monkeypatch, tmp_path, capsys):
    """HOME unset for a uid without a passwd entry (a container's): Path.home() raised
    RuntimeError, a traceback in plan (both backends), export-config and optimize, and a
    campaign whose every run was EXCEPTION. Now one line naming the variables to set; the
    Python backend and export-config go on with the runtime's names unknown (as without a
    compiler)."""
    for var in ("SYMGEN_CACHE_DIR", "XDG_CACHE_HOME", "HOME"):
        monkeypatch.delenv(var, raising=False)

    def no_home():
        raise RuntimeError("Could not determine home directory.")

    monkeypatch.setattr(Path, "home", staticmethod(no_home))
    with pytest.raises(build.BuildError, match="SYMGEN_CACHE_DIR"):
        build.default_cache_dir()
    # HOME="" (set, empty): Path.home() is "/" then, and a cache went to /.cache; the passwd
    # entry's home is taken, and without one it is the same one line
    import pwd

    monkeypatch.setenv("HOME", "")
    monkeypatch.setattr(pwd, "getpwuid", lambda uid: (_ for _ in ()).throw(KeyError(uid)))
    with pytest.raises(build.BuildError, match="SYMGEN_CACHE_DIR"):
        build.default_cache_dir()
    monkeypatch.delenv("HOME")
    monkeypatch.chdir(tmp_path)
    rc = cli.main(["plan", "--scenario", "paper-4.1", "--backend", "c", "--out", "c", "--no-figures"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "no cache folder" in err and "SYMGEN_CACHE_DIR" in err, err
    assert not (tmp_path / "c").exists()
    assert cli.main(["plan", "--scenario", "paper-4.1", "--backend", "python", "--out", "py", "--no-figures"]) == 0
    assert cli.main(["export-config", "--scenario", "paper-4.1", "--out", "cfg.h"]) == 0
    assert "Traceback" not in capsys.readouterr().err


def test_a_200_character_robot_name_plans_in_both_precisions(monkeypatch, tmp_path, capsys):
    """ROBOT_NAME_MAX (200) keeps the generated files' names within 255 bytes, but the cache's
    names added about 80 characters: `plan --backend c` of a 165- to 200-character name
    failed with "cannot write the model cache (File name too long)", blaming the cache.
    The cache names carry a cut name (the hashes identify them), the precisions apart."""
    from symgen.robot import ROBOT_NAME_MAX

    monkeypatch.setenv("SYMGEN_CACHE_DIR", str(tmp_path / "cache"))
    name = "a" * ROBOT_NAME_MAX
    robot = tmp_path / "long.toml"
    robot.write_text((ROOT / "symgen" / "robots" / "xu2008.toml").read_text()
                     .replace('name = "xu2008"', f'name = "{name}"', 1))
    text = (ROOT / "symgen" / "scenarios" / "paper-4.1.toml").read_text().replace('robot = "xu2008"', 'robot = "long.toml"')
    (tmp_path / "long-4.1.toml").write_text(text.replace("t_f = 20.0", "t_f = 2.0").replace("t_s = 5.0", "t_s = 0.5"))
    for precision, label in (("double", "c"), ("float", "c-float")):
        out = tmp_path / f"out-{precision}"
        rc = cli.main(["plan", "--scenario", str(tmp_path / "long-4.1.toml"), "--backend", "c", "--precision", precision,
                       "--out", str(out), "--no-figures"])
        err = capsys.readouterr().err
        assert rc in (0, 1) and "Traceback" not in err and "too long" not in err, err
        assert json.loads((out / "summary.json").read_text())["backend"] == label
    models = sorted(p.name for p in (tmp_path / "cache" / "generated").iterdir())
    assert len(models) == 2 and all(len(m) < 128 for m in models) and models[1].startswith("a" * 48 + "_float-"), models


def test_an_out_path_too_long_for_the_file_system_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    long = "e" * 256
    for argv in (["generate", "xu2008", "--out", long], ["export-config", "--scenario", "paper-4.1", "--out", long + ".h"],
                 ["plan", "--scenario", "paper-4.1", "--backend", "python", "--out", long]):
        rc = cli.main(argv)
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and "File name too long" in err and "Traceback" not in err, err
    assert list(tmp_path.iterdir()) == []
