"""Figure 9 (the inverse-kinematics error against the flexion angle) and the IK plots of §5.

The functions draw what :mod:`wristlib.ik` computed and return :class:`matplotlib.figure.Figure`
objects made without ``pyplot``. Lengths are drawn in millimetres (errors) or centimetres
(positions), angles in degrees.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
from matplotlib.colors import TABLEAU_COLORS
from matplotlib.figure import Figure

from .. import _checks
from ._style import COLUMN_WIDTH_IN, LEGEND_PT

__all__ = ["figure9", "straight_path_figure", "convergence_figure"]

_MM = 1000.0
_CM = 100.0
_COLOURS = tuple(TABLEAU_COLORS)  # "tab:blue", "tab:orange", ... (ten)
# More bins than a median line can show; also what keeps a tiny bin_deg from running for hours.
_MAX_BINS = 10_000


def series_style(index: int) -> tuple[str, str]:
    """Colour and line style of the ``index``-th series: colours cycle, then the style changes.

    So that a sixth series is drawn (the colours used to be zipped with the series, which
    dropped every series past the fifth) and still tells itself apart from the first.
    """
    cycle, position = divmod(index, len(_COLOURS))
    return _COLOURS[position], ("-", "--", ":", "-.")[cycle % 4]


def _binned_median(x: np.ndarray, y: np.ndarray, width: float):
    """Medians of ``y`` in bins of ``width`` along ``x`` (not empty), in bins of 3 or more."""
    edges = np.arange(np.floor(x.min() / width) * width, x.max() + width, width)
    # Bin k holds edges[k] <= x < edges[k+1]. One sort instead of a pass over every point per
    # bin: the median is then taken of each occupied bin's slice.
    index = np.searchsorted(edges, x, side="right") - 1
    keep = (index >= 0) & (index < len(edges) - 1)
    order = np.argsort(index[keep], kind="stable")
    index, values = index[keep][order], y[keep][order]
    bins, starts, counts = np.unique(index, return_index=True, return_counts=True)
    medians = np.array([np.median(v) for v in np.split(values, starts[1:])])
    full = counts >= 3
    return 0.5 * (edges[bins] + edges[bins + 1])[full], medians[full]


def figure9(flexion_rad, errors: Mapping[str, np.ndarray], *, signed: bool = True,
            bin_deg: float = 5.0, title: str | None = None) -> Figure:
    """Figure 9 regenerated: the remaining distance of the IK against the flexion angle.

    Parameters
    ----------
    flexion_rad : array_like, shape (n,)
        Flexion–extension angle of each frame (radians; extension negative).
    errors : mapping of label to array_like, shape (n,)
        Per joint, the distance (m) that remains at convergence, signed (negative inside the
        joint surface, :func:`wristlib.ik.signed_error`) or not. NaN frames are skipped.
    signed : bool
        Draw the signed distance with a zero line (inside below), or its absolute value.
    bin_deg : float
        Width of the bins of the median line (degrees), > 0 and wide enough for at most
        10 000 bins.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        One series per entry of ``errors``; past ten the colours repeat with another line
        style.

    Raises
    ------
    WristlibError
        For arguments of the wrong shape or type, a ``bin_deg`` that is not positive or too
        fine, or flexion angles beyond a turn (degrees passed as radians).
    """
    flexion = _checks.shaped(flexion_rad, (), "flexion_rad",
                             "flexion angles in radians, one per frame", leading=1, nan=True)
    errors = _checks.mapping(errors, "errors", "per-frame distances (m)")
    bin_deg = _checks.positive(bin_deg, "bin_deg", "the width of the median's bins in degrees")
    x = np.degrees(flexion)
    finite = flexion[np.isfinite(flexion)]
    largest = np.abs(finite).max(initial=0.0)
    _checks.require(largest <= 2 * np.pi, f"flexion_rad reaches {largest:.3g}, more than a turn "
                    f"in radians; were degrees passed? Convert with np.radians.")
    span = float(np.ptp(x[np.isfinite(x)])) if finite.size else 0.0
    _checks.require(span / bin_deg <= _MAX_BINS, f"bin_deg={bin_deg:g} cuts the {span:.3g}° of "
                    f"flexion into {span / bin_deg:.3g} bins, more than {_MAX_BINS}; use a width "
                    f"of at least {span / _MAX_BINS:.3g}° (the default is 5°).")
    ax = Figure(figsize=(COLUMN_WIDTH_IN, 4.0), layout="constrained").add_subplot()
    for i, (label, err) in enumerate(errors.items()):
        colour, style = series_style(i)
        y = _checks.shaped(err, x.shape, f"errors[{label!r}]", "distances in metres, one per "
                           "flexion angle", leading=0, nan=True) * _MM
        y = y if signed else np.abs(y)
        ok = np.isfinite(x) & np.isfinite(y)
        if not ok.any():  # say so in the legend rather than draw an empty series silently
            ax.plot([], [], color=colour, ls=style, lw=2, label=f"{label} (no finite frames)")
            continue
        ax.scatter(x[ok], y[ok], s=4, alpha=0.25, color=colour, linewidths=0)
        cx, cy = _binned_median(x[ok], y[ok], bin_deg)
        rms = np.sqrt(np.mean(y[ok] ** 2))
        ax.plot(cx, cy, color=colour, ls=style, lw=2, label=f"{label} (RMS {rms:.2f} mm)")
    if signed:
        ax.axhline(0.0, color="k", lw=0.8)
    ax.set(xlabel="flexion–extension angle (°)",
           ylabel="signed distance at convergence (mm)\n← inside   outside →" if signed
           else "distance at convergence (mm)",
           title=title or "Figure 9: error of the inverse kinematics over flexion–extension")
    ax.legend(loc="best", fontsize=LEGEND_PT)
    ax.grid(alpha=0.3)
    return ax.figure


def straight_path_figure(targets, reached, *, start=None, surface=None,
                         plane=(0, 1), title: str | None = None) -> Figure:
    """A straight target path and the joint positions reached along it, in one plane.

    Parameters
    ----------
    targets : array_like, shape (k, 3)
        The sub-targets on the straight line from the current position to the goal (m).
    reached : array_like, shape (k, 3)
        The child origin reached for each (m).
    start : array_like, shape (3,), optional
        The starting position, marked.
    surface : array_like, shape (m, 3), optional
        Points of the joint surface to draw faintly (m), e.g. a curve through the path.
    plane : pair of int
        The two coordinates drawn, distinct, each 0 (x), 1 (y) or 2 (z).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    WristlibError
        For arrays of the wrong shape or a ``plane`` that is not two coordinates.
    """
    pair = tuple(plane) if isinstance(plane, Iterable) else ()
    _checks.require(len(pair) == 2 and all(_checks.is_count(k) and 0 <= k <= 2 for k in pair),
                    f"plane must be a pair of distinct coordinates 0, 1, 2 (x, y, z), e.g. "
                    f"(0, 1); got {plane!r}.")
    i, j = pair
    _checks.require(i != j, f"plane must name two different coordinates; got {plane!r}.")
    t = _checks.shaped(targets, (3,), "targets", "sub-targets in metres", leading=1, nan=True) * _CM
    r = _checks.shaped(reached, (len(t), 3), "reached", "positions reached in metres, one row "
                       "per target", leading=0, nan=True) * _CM
    if start is not None:
        start = _checks.shaped(start, (3,), "start", "a position in metres", leading=0) * _CM
    ax = Figure(figsize=(5.5, 5.0), layout="constrained").add_subplot()
    if surface is not None:
        s = _checks.shaped(surface, (3,), "surface", "surface points in metres", leading=1,
                           nan=True) * _CM
        ax.plot(s[:, i], s[:, j], color="0.7", lw=1, label="joint surface")
    ax.plot(t[:, i], t[:, j], "o-", ms=3, color="tab:red", lw=1, label="targets (straight line)")
    ax.plot(r[:, i], r[:, j], "o-", ms=3, color="tab:blue", lw=1.5, label="reached")
    ax.plot(np.stack([t[:, i], r[:, i]]), np.stack([t[:, j], r[:, j]]), color="0.5", lw=0.5)
    if start is not None:
        ax.plot(start[i], start[j], "ks", ms=6, label="start")
    ax.set(xlabel=f"{'xyz'[i]} (cm)", ylabel=f"{'xyz'[j]} (cm)",
           title=title or "Moving to a target along a straight line")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=LEGEND_PT)
    ax.grid(alpha=0.3)
    return ax.figure


def convergence_figure(histories: Mapping[str, np.ndarray], *, ylabel: str = "error (m)",
                       title: str | None = None) -> Figure:
    """How a quantity falls with the iterations, one line per method, log scale.

    Parameters
    ----------
    histories : mapping of label to array_like, shape (k,)
        The quantity after 0, 1, ... iterations. Every entry is drawn; past ten the colours
        repeat with another line style.
    ylabel, title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    histories = _checks.mapping(histories, "histories", "a quantity per iteration")
    ax = Figure(figsize=(6.0, 3.8), layout="constrained").add_subplot()
    for i, (label, h) in enumerate(histories.items()):
        colour, style = series_style(i)
        h = _checks.shaped(h, (), f"histories[{label!r}]", "one value per iteration",
                           leading=1, nan=True)
        ax.semilogy(np.arange(len(h)), np.maximum(h, 1e-18), marker="o", ls=style, ms=3,
                    color=colour, label=label)
    ax.set(xlabel="iterations", ylabel=ylabel, title=title or "Convergence")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=LEGEND_PT)
    return ax.figure
