"""The campaign's figures (matplotlib, Agg): histograms of the base-attitude disturbance and
the end-effector error, and the success rate against each dispersed parameter."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import store
from .report import SUCCESS_BINS, _values, base_disturbance, ee_error
from .runner import draw_columns


def _save(fig, path: Path) -> Path:
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return store.atomic_write_bytes(path, buf.getvalue())


def _hist(ax, v, label, ok):
    v, ok = v[np.isfinite(v)], ok[np.isfinite(v)]
    if v.size == 0:
        ax.text(0.5, 0.5, "no values", ha="center", transform=ax.transAxes)
        return
    bins = np.histogram_bin_edges(v, bins=40)
    ax.hist([v[ok], v[~ok]], bins=bins, stacked=True, label=["OK", "failed"], color=["tab:blue", "tab:red"])
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    ax.legend()


def write_figures(cfg, t, folder: Path) -> list[Path]:
    from ..plotting import headless

    plt = headless()   # no backend selected: the user's session keeps its own
    folder.mkdir(parents=True, exist_ok=True)
    ok = np.array([s == "OK" for s in t.column("status").to_pylist()])
    title = f"{cfg.name}: {t.num_rows} runs, {ok.mean():.1%} OK"
    written = []

    panels = [(base_disturbance(t), "planner base-attitude disturbance max |d euler| (deg)")]
    if cfg.replay.enabled:
        panels.append((_values(t, "replay.max_base_attitude_diff_deg"), "replay: base attitude, physics vs plan (deg)"))
    fig, axes = plt.subplots(1, len(panels), figsize=(6.4 * len(panels), 4.2), squeeze=False)
    for ax, (v, label) in zip(axes[0], panels):
        _hist(ax, v, label, ok)
    fig.suptitle(title)
    fig.tight_layout()
    written.append(_save(fig, folder / "hist_base_disturbance.png"))
    plt.close(fig)

    name, err = ee_error(cfg, t)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    pos = err[np.isfinite(err)]
    if pos.size and (pos > 0).all() and pos.max() / pos.min() > 100:
        with np.errstate(divide="ignore"):
            _hist(ax, np.log10(err), f"log10 {name}", ok)
    else:
        _hist(ax, err, name, ok)
    ax.set_title(title)
    fig.tight_layout()
    written.append(_save(fig, folder / "hist_ee_error.png"))
    plt.close(fig)

    cols = [c for c in draw_columns(cfg) if np.ptp(np.nan_to_num(_values(t, c))) > 0]
    if cols:
        ncol = min(3, len(cols))
        nrow = math.ceil(len(cols) / ncol)
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.3 * ncol, 3.2 * nrow), squeeze=False)
        for ax, c in zip(axes.ravel(), cols):
            v = _values(t, c)
            m = np.isfinite(v)
            edges = np.linspace(v[m].min(), v[m].max(), SUCCESS_BINS + 1)
            which = np.clip(np.digitize(v[m], edges) - 1, 0, SUCCESS_BINS - 1)
            n = np.bincount(which, minlength=SUCCESS_BINS)
            s = np.bincount(which, weights=ok[m].astype(float), minlength=SUCCESS_BINS)
            centre = 0.5 * (edges[1:] + edges[:-1])
            rate = np.divide(s, n, out=np.full(SUCCESS_BINS, np.nan), where=n > 0)
            ax.plot(centre, rate, "o-")
            ax.set_ylim(-0.05, 1.05)
            ax.set_xlabel(c)
            ax.set_ylabel("success rate")
            ax.grid(alpha=0.3)
        for ax in axes.ravel()[len(cols):]:
            ax.set_visible(False)
        fig.suptitle(title)
        fig.tight_layout()
        written.append(_save(fig, folder / "success_vs_parameters.png"))
        plt.close(fig)
    return written
