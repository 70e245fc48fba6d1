"""Progress bars for the long commands (optimize, simulate, campaign), with tqdm.

A bar is shown only when stderr is a terminal (so logs, pipes and the tests' captured
output stay clean) and SYMGEN_NO_PROGRESS is not set; otherwise every function here is a
no-op that writes nothing. Bars go to stderr; stdout keeps the commands' results.

    for k in progress.iterate(range(K), desc="replay", unit="step"): ...
    with progress.bar(desc="IPOPT", unit="iter") as b: b.update(1, f=...)
    opts = progress.ipopt_options(nlp, b)    # {"iteration_callback": ...} or {}
"""
from __future__ import annotations

import contextlib
import io
import os
import sys

NO_PROGRESS = "SYMGEN_NO_PROGRESS"


def enabled(stream=None) -> bool:
    """True when a bar should be drawn: `stream` (default stderr) is a terminal and
    SYMGEN_NO_PROGRESS is unset or empty."""
    stream = sys.stderr if stream is None else stream
    if os.environ.get(NO_PROGRESS):
        return False
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # closed or not a file
        return False


def _columns(stream) -> int:
    """The terminal width of `stream` (0 when unknown)."""
    try:
        return os.get_terminal_size(stream.fileno()).columns
    except (AttributeError, OSError, ValueError, io.UnsupportedOperation):
        return 0


class _Bar:
    """A tqdm bar, or nothing (tqdm is None)."""

    def __init__(self, tqdm_bar):
        self.tqdm = tqdm_bar
        self.count = 0

    def update(self, n: int = 1, **postfix):
        self.count += n
        if self.tqdm is not None:
            if postfix:
                self.tqdm.set_postfix(postfix, refresh=False)
            self.tqdm.update(n)

    def close(self):
        if self.tqdm is not None:
            self.tqdm.close()


@contextlib.contextmanager
def bar(total: int | None = None, desc: str = "", unit: str = "it", initial: int = 0, show: bool = True):
    """A bar (closed on exit); draws only when `show` and enabled()."""
    tq = None
    if show and enabled():
        from tqdm import tqdm

        # a terminal that reports no size (0 x 0: some serial consoles and CI pseudo-terminals)
        # would get an empty bar from tqdm: 80 x 24 then
        width = {"dynamic_ncols": True} if _columns(sys.stderr) else {"ncols": 80, "nrows": 24}
        tq = tqdm(total=total, initial=initial, desc=desc, unit=unit, file=sys.stderr, **width)
    b = _Bar(tq)
    try:
        yield b
    finally:
        b.close()


def iterate(iterable, total: int | None = None, desc: str = "", unit: str = "it"):
    """`iterable`, advancing a bar as each item is taken (so a loop that breaks at its last
    item still ends full; nothing drawn when not enabled())."""
    if total is None and hasattr(iterable, "__len__"):
        total = len(iterable)
    with bar(total=total, desc=desc, unit=unit) as b:
        for item in iterable:
            b.update(1)
            yield item


def ipopt_options(nlp: dict, b: _Bar) -> dict:
    """The nlpsol option that advances bar `b` once per IPOPT iteration (postfix: the
    objective), for the problem `nlp` ({"x", "f", "g"[, "p"]}); {} when `b` draws nothing."""
    if b.tqdm is None:
        return {}
    return {"iteration_callback": _IterationCallback(nlp, b)}


def _IterationCallback(nlp: dict, b: _Bar):
    import casadi as ca

    sizes = {"x": nlp["x"].numel(), "f": 1, "g": nlp["g"].numel(),
             "p": nlp["p"].numel() if "p" in nlp else 0}
    dims = {"x": "x", "lam_x": "x", "f": "f", "g": "g", "lam_g": "g", "lam_p": "p"}

    class IterationCallback(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct("symgen_progress", {})

        def get_n_in(self):
            return ca.nlpsol_n_out()

        def get_n_out(self):
            return 1

        def get_name_in(self, i):
            return ca.nlpsol_out(i)

        def get_name_out(self, i):
            return "ret"

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(sizes[dims[ca.nlpsol_out(i)]], 1)

        def eval(self, arg):
            b.update(1, f=f"{float(arg[ca.nlpsol_out().index('f')]):.4g}")
            return [0]

    return IterationCallback()
