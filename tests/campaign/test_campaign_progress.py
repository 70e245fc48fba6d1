"""The campaign's progress bar (symgen.campaign.engine.Progress on symgen.progress): drawn on
a terminal, resuming at the runs already done; nothing with --no-progress or off a terminal."""
from __future__ import annotations

import io
import sys

import pytest

from symgen import progress
from symgen.campaign.engine import Progress


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("terminal, enabled, drawn", [(True, True, True), (True, False, False),
                                                      (False, True, False)])
def test_bar_only_on_a_terminal_and_when_enabled(monkeypatch, terminal, enabled, drawn):
    monkeypatch.delenv(progress.NO_PROGRESS, raising=False)
    err = FakeTerminal() if terminal else io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    bar = Progress(total=10, done=2, enabled=enabled)
    for _ in range(4):
        bar.update(2)
    bar.close()
    text = err.getvalue()
    assert (("10/10" in text and "run" in text and "2/10" in text) if drawn else text == ""), text
