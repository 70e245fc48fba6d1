"""Every `--out` folder of every command (generate, plan, optimize, simulate, campaign) is
refused in one line, before any work and with nothing written, when it is a file, lies under
a file, or is a folder that cannot be written. (export-config's --out is a file: its cases
are in tests/planner/test_export_config.py.)"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from symgen import errors
from symgen.cli import main


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan")
    assert main(["plan", "--scenario", "paper-4.2", "--backend", "python", "--out", str(out), "--no-figures"]) == 0
    return out


COMMANDS = {
    "generate": lambda out, planned: ["generate", "xu2008", "--out", out],
    "plan": lambda out, planned: ["plan", "--scenario", "paper-4.2", "--out", out, "--no-figures"],
    "optimize": lambda out, planned: ["optimize", "--scenario", "paper-nlp-min-disturbance", "--out", out,
                                      "--no-figures"],
    "simulate": lambda out, planned: ["simulate", "--runlog", str(planned), "--out", out, "--no-figures"],
    "campaign": lambda out, planned: ["campaign", "--config", "paper-4.3-dispersion", "--out", out, "--runs", "2",
                                      "--no-progress"],
}


def _tree(root: Path) -> dict:
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() else None) for p in sorted(root.rglob("*"))}


@pytest.mark.parametrize("case", ["file", "under a file", "not writable"])
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_bad_out_is_one_line_and_writes_nothing(tmp_path, capsys, monkeypatch, planned, command, case):
    work = tmp_path / "work"
    work.mkdir()
    (work / "notes.txt").write_text("mine\n")
    if case == "file":
        out, why = work / "notes.txt", "is a file"
    elif case == "under a file":
        out, why = work / "notes.txt" / "sub", f"{work / 'notes.txt'} is a file"
    else:
        out, why = work / "locked", "not writable"
        out.mkdir()
        if os.geteuid() != 0:
            out.chmod(0o500)
        else:   # root writes anywhere: make the check see what a user would
            monkeypatch.setattr(errors.os, "access", lambda p, mode: Path(p) != out)
    before = _tree(work)
    capsys.readouterr()
    rc = main([str(a) for a in COMMANDS[command](out, planned)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc in (1, 2), rc
    assert len(err) == 1 and err[0].startswith(f"symgen {command}: --out {out}: ") and why in err[0], err
    assert _tree(work) == before
