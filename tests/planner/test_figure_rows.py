"""Figures of a long run are drawn on a bounded number of its rows (symgen.planning.figures
PLOT_BUCKETS groups: each group's first and last row and the rows of every plotted series'
extremes, and every change of the singular-region flag or the status), so that a 10^6-step
run's figures cost what a short run's do, without losing a peak: checked on a synthetic log
with a one-row spike, and on a real run stretched beyond PLOT_ROWS rows."""
from __future__ import annotations

import numpy as np

from symgen.planning import backends, figures
from symgen.planning.scenario import load_scenario


def _log(n: int, seed: int = 3) -> dict:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 10.0, n)
    qdot = np.sin(t)[:, None] * np.ones((1, 6))
    spike = int(rng.integers(1, n - 1))
    qdot[spike, 4] = 50.0                                   # one row, one joint
    sing = np.zeros(n, dtype=int)
    sing[n // 3: n // 3 + 7] = 1                            # a short singular stretch
    R = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    return {"t": t, "status": np.zeros(n, dtype=int), "theta": np.cumsum(qdot, axis=0) * 1e-3, "qdot": qdot,
            "quat": np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)), "p_e": np.zeros((n, 3)), "p_d": np.zeros((n, 3)),
            "R_e": R, "R_d": R, "sigma": np.ones(n), "lam": np.full(n, 0.01), "singular": sing,
            "quat_target": np.array([1.0, 0.0, 0.0, 0.0])}, spike, sing


def test_a_long_log_keeps_its_peaks_and_transitions():
    n = 200_001
    log, spike, sing = _log(n)
    rows = figures.plotted_rows(log)
    assert rows is not None and len(rows) < n / 10, len(rows)
    assert np.all(np.diff(rows) > 0) and rows[0] == 0 and rows[-1] == n - 1
    assert spike in rows                                     # the peak is drawn as it is
    edges = np.flatnonzero(np.diff(sing)) + 1
    assert set(edges) | set(edges - 1) <= set(rows)          # the singular stretch's both ends
    small = figures.plotted_log(log)
    assert small["qdot"].max() == 50.0 and small["singular_steps"] == int(sing[:-1].sum())


def test_a_short_log_is_drawn_whole():
    log, _, _ = _log(figures.PLOT_ROWS)
    assert figures.plotted_rows(log) is None
    assert len(figures.plotted_log(log)["t"]) == figures.PLOT_ROWS


def test_figures_of_a_run_longer_than_the_plotted_rows(tmp_path):
    sc = load_scenario("paper-4.1")
    log = backends.run(sc, "c")
    n = len(log["t"])
    reps = -(-(figures.PLOT_ROWS + 1) // n)
    long = {k: (np.repeat(v, reps, axis=0) if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == n else v)
            for k, v in log.items()}
    long["t"] = np.linspace(0.0, float(log["t"][-1]), len(long["t"]))
    assert figures.plotted_rows(long) is not None
    written = figures.write_figures(tmp_path, sc, long)
    assert sorted(p.name for p in written) == sorted(figures.FIGURES) and all(p.stat().st_size > 1000 for p in written)
