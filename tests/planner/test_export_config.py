"""`symgen export-config`: the header compiled with the runtime and the generated xu2008
model into a small C main that runs the planner to the end gives the final state of
`symgen plan --backend c`'s run log, bit for bit in double and in float (same library code,
same flags, the same values: the header's literals read back exactly); and its errors."""
import shutil
import subprocess

import numpy as np
import pytest

from symgen import runlog
from symgen.cbind.build import BASE_FLAGS, RUNTIME_DIR, runtime_sources
from symgen.cli import main
from symgen.planning.backends import REPO_ROOT
from symgen.planning.export_config import HEADER_MARK, c_prefix, literal

pytestmark = pytest.mark.skipif(shutil.which("cc") is None, reason="needs a C compiler")

MAIN_C = r"""
#include <stdio.h>
#include "cfg.h"
int main(void) {
    static symgen_planner_t planner;
    static const symgen_config_t config = PAPER_4_1_CONFIG_INIT;
    symgen_real theta0[PAPER_4_1_N] = PAPER_4_1_THETA0_INIT, quat0[4] = PAPER_4_1_QUAT0_INIT;
    symgen_real theta[SYMGEN_MAX_N], quat[4];
    symgen_step_info_t info;
    int32_t k = 0;
    long steps = 0;
    int i;
    symgen_status_t st = symgen_planner_init(&planner, &xu2008_model, &config, theta0, quat0);
    if (st != SYMGEN_OK) { printf("init %s\n", symgen_status_name(st)); return 1; }
    while ((st = symgen_planner_step(&planner, &info)) == SYMGEN_OK) steps++;
    if (st != SYMGEN_ERR_DONE || steps != PAPER_4_1_STEPS) { printf("stop %s\n", symgen_status_name(st)); return 1; }
    if (symgen_planner_get_state(&planner, theta, quat, &k) != SYMGEN_OK) return 1;
    for (i = 0; i < PAPER_4_1_N; i++) printf("%a\n", (double)theta[i]);
    for (i = 0; i < 4; i++) printf("%a\n", (double)quat[i]);
    return 0;
}
"""
WARNINGS = ["-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wshadow", "-Werror"]


def _compile(tmp_path, header_dir, gen, precision):
    (header_dir / "main.c").write_text(MAIN_C)
    exe = tmp_path / f"main_{precision}"
    flags = [f for f in BASE_FLAGS if f not in ("-fPIC", "-shared")] + WARNINGS
    flags += ["-DSYMGEN_USE_FLOAT"] if precision == "float" else []
    cmd = ["cc", *flags, f"-I{header_dir}", f"-I{RUNTIME_DIR / 'include'}", f"-I{RUNTIME_DIR / 'src'}", f"-I{gen}",
           str(header_dir / "main.c"), *map(str, runtime_sources()), *map(str, sorted(gen.glob("*.c"))),
           "-o", str(exe), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    return proc, exe


@pytest.mark.parametrize("precision", ["double", "float"])
def test_header_runs_like_plan(tmp_path, precision, capsys):
    gen = REPO_ROOT / "generated" / ("xu2008" if precision == "double" else "xu2008_float")
    hdir = tmp_path / "fw"
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(hdir / "cfg.h"),
                 "--precision", precision]) == 0
    text = (hdir / "cfg.h").read_text()
    assert "SYMGEN_MODE_POSE" in text and "SYMGEN_DAMPING_CONSTANT" in text and "SYMGEN_INTEGRATOR_EULER" in text
    assert "#if !defined(XU2008_N) || XU2008_N != 6" in text
    proc, exe = _compile(tmp_path, hdir, gen, precision)
    assert proc.returncode == 0, proc.stderr
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()
    values = np.array([float.fromhex(v) for v in out])
    assert main(["plan", "--scenario", "paper-4.1", "--backend", "c", "--precision", precision,
                 "--out", str(tmp_path / "plan"), "--no-figures"]) == 0
    log = runlog.load(tmp_path / "plan" / runlog.FILENAME)
    expected = np.concatenate([log.theta[-1], log.quat[-1]])
    np.testing.assert_array_equal(values, expected)   # bit-identical, double and float alike


def test_header_refuses_another_robot_and_precision(tmp_path):
    hdir = tmp_path / "fw"
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(hdir / "cfg.h")]) == 0
    text = (hdir / "cfg.h").read_text()
    fake = tmp_path / "fake"
    fake.mkdir()
    (fake / "xu2008_model.h").write_text("#define XU2008_N 7\nextern const symgen_model_t xu2008_model;\n")
    (hdir / "cfg.h").write_text(text)
    proc, _ = _compile(tmp_path, hdir, fake, "double")
    assert proc.returncode != 0 and "exported for robot xu2008 (n = 6)" in proc.stderr
    proc, _ = _compile(tmp_path, hdir, REPO_ROOT / "generated" / "xu2008_float", "float")
    assert proc.returncode != 0 and "exported in double" in proc.stderr


def test_literals_round_trip():
    for v in [0.1, 1.0, -0.0, 1e-300, 2.0 / 3.0, 123456789.123]:
        assert float(literal(v, "double")) == v
        f = literal(v, "float")
        assert f.endswith("f") and np.float32(float(f[:-1])) == np.float32(v)
    assert literal(1.0, "float") == "1.0f"
    assert c_prefix("paper-4.1") == "PAPER_4_1" and c_prefix("4x") == "S_4X"
    assert c_prefix("ärm6 µ") == "S__RM6__"   # not _RM6__ (a leading underscore and capital: reserved)
    # the runtime's namespace and the robot's own: S_ in front
    assert c_prefix("symgen-max", "xu2008") == "S_SYMGEN_MAX" and c_prefix("xu2008", "xu2008") == "S_XU2008"


@pytest.mark.parametrize("make_out, why", [
    (lambda t: t, "is a folder"),
    (lambda t: ((t / "f.txt").write_text("x"), t / "f.txt" / "cfg.h")[1], "is a file, not a folder"),
])
def test_bad_out_is_one_line(tmp_path, capsys, make_out, why):
    out = make_out(tmp_path)
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("symgen export-config: --out") and why in err[0]


def test_unwritable_folder(tmp_path, capsys):
    import os
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running as a user who can write anywhere")
        rc = main(["export-config", "--scenario", "paper-4.1", "--out", str(ro / "cfg.h")])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and "not writable" in err[0]
        assert list(ro.iterdir()) == []
    finally:
        ro.chmod(0o700)


def test_bad_prefix_and_scenario_write_nothing(tmp_path, capsys):
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "c.h"), "--prefix", "1bad"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a C identifier" in err[0]
    # a prefix in the runtime's SYMGEN_ namespace (SYMGEN_MAX_N redefined, silently 6 for the
    # rest of the file without -Werror), a reserved one, the robot's own (XU2008_N)
    for bad, why in (("SYMGEN_MAX", "runtime's SYMGEN namespace"), ("symgen_x", "runtime's SYMGEN namespace"),
                     ("__A", "reserved identifier"), ("_Cfg", "reserved identifier"), ("XU2008", "robot's own prefix")):
        assert main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "c.h"), "--prefix", bad]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and f"--prefix {bad!r}: " in err[0] and why in err[0], err
    assert main(["export-config", "--scenario", "no-such", "--out", str(tmp_path / "c.h")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no scenario named" in err[0]
    assert list(tmp_path.iterdir()) == []    # nothing written


def test_header_refuses_a_model_of_another_selection_or_robot_file(tmp_path):
    """The header checks <ROBOT>_MODEL_ID: a model generated for the same robot name and n
    from an edited robot file, or for another end-effector selection, stops the build."""
    from symgen.codegen.render import model_id
    from symgen.robot import load_robot

    hdir = tmp_path / "fw"
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(hdir / "cfg.h")]) == 0
    assert f"XU2008_MODEL_ID != {model_id(load_robot('xu2008'))}UL" in (hdir / "cfg.h").read_text()
    # xu2008 generated for another end effector (the link B5 as the tool): same name, same n
    other = tmp_path / "other"
    assert main(["generate", "xu2008", "--out", str(other), "--end-effector", "B5"]) == 0
    proc, _ = _compile(tmp_path, hdir, other, "double")
    assert proc.returncode != 0 and "is of another robot file or end-effector selection" in proc.stderr, proc.stderr
    proc, _ = _compile(tmp_path, hdir, REPO_ROOT / "generated" / "xu2008", "double")
    assert proc.returncode == 0, proc.stderr


def test_a_users_file_at_out_is_never_replaced(tmp_path, capsys):
    """--out naming a file symgen did not write (a mistyped --out main.c, a hand-written
    header) is refused, one line, the file unchanged; a header export-config wrote is
    replaced (the same command again, or another scenario)."""
    user = tmp_path / "main.c"
    user.write_text("int main(void) { return 0; }\n")
    hand = tmp_path / "cfg.h"
    hand.write_text("/* my own config */\n#define X 1\n")
    for path in (user, hand):
        before = path.read_bytes()
        assert main(["export-config", "--scenario", "paper-4.1", "--out", str(path)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "did not write it" in err[0], err
        assert path.read_bytes() == before
    ours = tmp_path / "ours.h"
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(ours)]) == 0
    assert main(["export-config", "--scenario", "paper-4.2", "--out", str(ours)]) == 0
    capsys.readouterr()
    assert "paper-4.2" in ours.read_text().splitlines()[1]


def test_a_fifo_at_out_is_refused_without_opening_it(tmp_path, capsys):
    """--out naming a FIFO: one line, at once (reading it to look for the header comment
    blocked for good)."""
    import os

    fifo = tmp_path / "f.h"
    os.mkfifo(fifo)
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(fifo)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a regular file" in err[0], err


def test_out_dash_is_stdout(tmp_path, capsys, monkeypatch):
    """`--out -` wrote a file named "-"; it is the header on stdout (a build script's pipe),
    the same text a file gets, and nothing is written."""
    monkeypatch.chdir(tmp_path)
    assert main(["export-config", "--scenario", "paper-4.1", "--out", "-"]) == 0
    printed = capsys.readouterr().out
    assert main(["export-config", "--scenario", "paper-4.1", "--out", "cfg.h"]) == 0
    assert printed == (tmp_path / "cfg.h").read_text() and sorted(p.name for p in tmp_path.iterdir()) == ["cfg.h"]


def test_a_rerun_removes_an_old_temporary_file_beside_the_header(tmp_path, capsys):
    """A SIGKILL while writing cfg.h left .cfg.h-XXXXXXXX.tmp beside it for good. The next
    write of cfg.h removes one no write has touched for an hour (export-config holds no lock:
    a newer one may be another export's, still being written); other names stay."""
    import os

    old, new = tmp_path / ".cfg.h-0123abcd.tmp", tmp_path / ".cfg.h-89abcdef.tmp"
    theirs = tmp_path / ".cfg.h-0123abcd.tmp~"
    for p in (old, new, theirs):
        p.write_text("/* partial")
    os.utime(old, (1e9, 1e9))
    os.utime(theirs, (1e9, 1e9))
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "cfg.h")]) == 0
    capsys.readouterr()
    assert not old.exists() and new.exists() and theirs.exists()


def test_a_header_name_near_the_name_limit_is_written(tmp_path, capsys):
    """--out of a 252-byte name (legal: NAME_MAX is 255) failed "File name too long": its
    temporary file's name .NAME-XXXXXXXX.tmp was longer. The temporary name's NAME part is
    cut to fit, and a stale one of that cut name is still recognised."""
    from symgen import fileio

    out = tmp_path / ("a" * 250 + ".h")
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(out)]) == 0
    capsys.readouterr()
    assert out.read_text().startswith(HEADER_MARK) and sorted(p.name for p in tmp_path.iterdir()) == [out.name]
    stale = fileio.temp_prefix(out.name) + "0123abcd" + fileio.TEMP_SUFFIX
    assert len(stale.encode()) <= 255 and fileio.is_temp_of(stale, out.name)
