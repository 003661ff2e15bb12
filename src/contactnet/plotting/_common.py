"""Shared figure helpers: headless (Agg) figures without pyplot's global state."""

from __future__ import annotations

from pathlib import Path

from ..errors import require

__all__ = ["new_figure", "figure_and_axes", "save_figure", "figure_style"]

#: rcParams every contactnet figure is drawn with, so that images are reproducible
#: across sessions (reference-image tests depend on it).
_STYLE = {
    "font.family": "DejaVu Sans",
    "font.size": 8.0,
    "axes.titlesize": 8.0,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 7.0,
    "lines.linewidth": 1.0,
    "axes.linewidth": 0.8,
    "savefig.facecolor": "white",
    "figure.facecolor": "white",
    "path.simplify": False,
}


def figure_style():
    """A context manager applying contactnet's figure style (``matplotlib.rc_context``)."""
    mpl = require("matplotlib", "plotting", "plot")
    return mpl.rc_context(_STYLE)


def new_figure(size=(4.0, 3.0), dpi=100, polar=False, nrows=1, ncols=1, sharex=False):
    """A new Agg-backed figure and its axes, independent of ``matplotlib.pyplot``.

    Parameters
    ----------
    size : (float, float)
        Width and height in inches.
    dpi : int
        Resolution; the image is ``size * dpi`` pixels.
    polar : bool
        Polar axes (rose diagrams).
    nrows, ncols : int
        Grid of axes.
    sharex : bool
        Share the x axis between rows.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : Axes or numpy.ndarray of Axes
        A single Axes when ``nrows == ncols == 1``.
    """
    require("matplotlib", "plotting", "plot")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    with figure_style():
        fig = Figure(figsize=size, dpi=dpi)
        FigureCanvasAgg(fig)
        kw = {"projection": "polar"} if polar else {}
        axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=True, subplot_kw=kw)
    return fig, axes


def figure_and_axes(ax, size, dpi, polar=False):
    """``(ax.figure, ax)`` to draw into the caller's axes, or a :func:`new_figure` of ``size`` and ``dpi``.

    Parameters
    ----------
    ax : Axes or None
        The caller's axes (polar ones when ``polar``); ``None`` for a new figure.
    size : (float, float)
        Width and height in inches of a new figure.
    dpi : int
        Resolution of a new figure.
    polar : bool
        Polar axes for a new figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : Axes
    """
    if ax is None:
        return new_figure(size, dpi, polar=polar)
    return ax.figure, ax


def save_figure(fig, path, dpi=None) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix: png, pdf, svg) and return the path.

    The image size is exactly ``figsize * dpi`` pixels (no tight bounding box),
    so that figures of one kind are always the same size.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with figure_style():
        fig.savefig(path, dpi=dpi if dpi is not None else fig.dpi)
    return path
