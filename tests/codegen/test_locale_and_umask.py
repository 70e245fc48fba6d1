"""The user's machine: a terminal whose encoding cannot show a robot's description (a Latin-1
locale), a scenario in a folder whose name is not UTF-8, and the umask. Were: a
UnicodeEncodeError traceback from `symgen check`, a UnicodeEncodeError from `export-config`
(the path goes into the header's comment), and a header (0644) and a generated folder (0755)
that ignored the umask while every other output follows it."""
from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from symgen.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def umask_077():
    old = os.umask(0o077)
    try:
        yield
    finally:
        os.umask(old)


def test_check_on_a_terminal_that_cannot_show_the_description(tmp_path):
    text = (ROOT / "symgen" / "robots" / "xu2008.toml").read_text()
    lines = [('description = "Greifer f\u00fcr Tests \u2014 v2"' if line.startswith("description") else line)
             for line in text.splitlines()]
    robot = tmp_path / "mine.toml"
    robot.write_text("\n".join(lines) + "\n", encoding="utf-8")
    env = dict(os.environ, PYTHONIOENCODING="latin-1")
    p = subprocess.run([sys.executable, "-m", "symgen", "check", str(robot)], capture_output=True, env=env,
                       cwd=tmp_path)
    assert p.returncode == 0 and b"Traceback" not in p.stderr, p.stderr.decode("latin-1")
    assert "Greifer f\u00fcr Tests \\u2014 v2".encode("latin-1") in p.stdout


def test_export_config_from_a_folder_whose_name_is_not_utf8(tmp_path, capsys):
    folder = tmp_path / os.fsdecode(b"caf\xe9")
    folder.mkdir()
    shutil.copy(ROOT / "symgen" / "scenarios" / "paper-4.1.toml", folder / "s.toml")
    out = tmp_path / "cfg.h"
    assert main(["export-config", "--scenario", str(folder / "s.toml"), "--out", str(out)]) == 0, \
        capsys.readouterr().err
    header = out.read_bytes()
    assert b"caf\\xe9" in header
    header.decode("utf-8")   # the header itself is UTF-8


def test_outputs_follow_the_umask(tmp_path, capsys, umask_077):
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "cfg.h")]) == 0
    assert stat.S_IMODE((tmp_path / "cfg.h").stat().st_mode) == 0o600
    assert main(["generate", "xu2008", "--out", str(tmp_path / "gen")]) == 0
    assert stat.S_IMODE((tmp_path / "gen").stat().st_mode) == 0o700
    assert {stat.S_IMODE(f.stat().st_mode) for f in (tmp_path / "gen").iterdir()} == {0o600}
    os.umask(0o022)
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(tmp_path / "cfg2.h")]) == 0
    assert stat.S_IMODE((tmp_path / "cfg2.h").stat().st_mode) == 0o644
    assert main(["generate", "xu2008", "--out", str(tmp_path / "gen2")]) == 0
    assert stat.S_IMODE((tmp_path / "gen2").stat().st_mode) == 0o755


def test_a_replaced_file_keeps_its_permissions(tmp_path, capsys):
    """An audit's cfg.h at 0640 in a firmware tree became 0644 (the umask's) when export-config
    replaced it; a replaced file keeps its own permission bits, a new one gets the umask's."""
    out = tmp_path / "cfg.h"
    assert main(["export-config", "--scenario", "paper-4.1", "--out", str(out)]) == 0
    out.chmod(0o640)
    assert main(["export-config", "--scenario", "paper-4.2", "--out", str(out)]) == 0, capsys.readouterr().err
    assert stat.S_IMODE(out.stat().st_mode) == 0o640
    assert b"paper-4.2" in out.read_bytes()
