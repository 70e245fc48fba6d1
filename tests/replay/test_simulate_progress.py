"""Progress bars (symgen/progress.py): drawn on stderr when it is a terminal, nothing at all
otherwise (pipes, logs, SYMGEN_NO_PROGRESS). `symgen simulate` is run under a pseudo-terminal
and with stderr a pipe; the IPOPT bar of `symgen optimize`: tests/nlp/test_optimize_progress.py."""
from __future__ import annotations

import io
import os
import pty
import subprocess
import sys
from pathlib import Path

import pytest

from symgen import progress
from symgen.cli import main

ROOT = Path(__file__).resolve().parents[2]


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_enabled_only_on_a_terminal(monkeypatch):
    monkeypatch.delenv(progress.NO_PROGRESS, raising=False)
    assert progress.enabled(FakeTerminal()) and not progress.enabled(io.StringIO())
    monkeypatch.setenv(progress.NO_PROGRESS, "1")
    assert not progress.enabled(FakeTerminal())


@pytest.mark.parametrize("terminal", [True, False])
def test_iterate_draws_only_on_a_terminal(monkeypatch, terminal):
    monkeypatch.delenv(progress.NO_PROGRESS, raising=False)
    err = FakeTerminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    assert list(progress.iterate(range(50), desc="work", unit="step")) == list(range(50))
    text = err.getvalue()
    if terminal:
        assert "work" in text and "50/50" in text, text
    else:
        assert text == ""


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan")
    assert main(["plan", "--scenario", "paper-4.2", "--backend", "python", "--out", str(out), "--no-figures"]) == 0
    return out


def _simulate(planned: Path, out: Path, terminal: bool) -> tuple[int, str, str]:
    cmd = [sys.executable, "-m", "symgen", "simulate", "--runlog", str(planned), "--out", str(out),
           "--no-figures", "--physics-dt", "0.01"]
    env = {k: v for k, v in os.environ.items() if k != progress.NO_PROGRESS}
    env["PYTHONPATH"] = str(ROOT)
    if not terminal:
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
        return r.returncode, r.stdout, r.stderr
    master, slave = pty.openpty()
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=slave, env=env, text=True)
        os.close(slave)
        chunks = []
        while True:
            try:
                data = os.read(master, 65536)
            except OSError:   # the child closed the terminal (Linux: EIO)
                break
            if not data:
                break
            chunks.append(data)
        stdout = proc.stdout.read()
        proc.wait(timeout=300)
    finally:
        os.close(master)
    return proc.returncode, stdout, b"".join(chunks).decode(errors="replace")


def test_simulate_shows_a_bar_on_a_terminal_only(planned, tmp_path):
    rc, out, err = _simulate(planned, tmp_path / "tty", terminal=True)
    assert rc == 0, err
    assert "MuJoCo replay" in err and "2001/2001" in err and "sample" in err, err[-2000:]
    assert "MuJoCo replay" not in out   # the bar is on stderr only; stdout keeps the results
    rc, out, err = _simulate(planned, tmp_path / "pipe", terminal=False)
    assert rc == 0 and err == "", err
    assert "wrote" in out
