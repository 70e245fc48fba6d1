"""Figures without pyplot: the few pyplot calls symgen's figure writers use (subplots,
figure, close, get_cmap), made on matplotlib.figure.Figure objects, which draw and save
with Agg without selecting a backend. A user's session keeps its own backend (a notebook's
inline one; `matplotlib.use("Agg")` switched the whole process), and no figure is
registered with pyplot (nothing to close, nothing shown by a later plt.show()).

    plt = headless()
    fig, ax = plt.subplots(2, 1, figsize=(9, 7))
"""
from __future__ import annotations


class _Headless:
    def __init__(self):
        import matplotlib
        from matplotlib.figure import Figure

        self._Figure = Figure
        self._colormaps = matplotlib.colormaps

    def figure(self, **kw):
        return self._Figure(**kw)

    def subplots(self, nrows: int = 1, ncols: int = 1, *, figsize=None, **kw):
        fig = self._Figure(figsize=figsize)
        return fig, fig.subplots(nrows, ncols, **kw)

    def close(self, fig) -> None:   # a Figure outside pyplot is freed like any object
        pass

    def get_cmap(self, name: str):
        return self._colormaps[name]


def headless() -> _Headless:
    """The pyplot stand-in (imports matplotlib: symgen[plot])."""
    return _Headless()
