"""Figure 3 (the hand trajectory and the fitted ellipsoid) and the plots of the fitting chapters.

The functions take computed results (points, :class:`~wristlib.fit.Ellipsoid`, ...) and draw
them; they compute nothing that :mod:`wristlib.fit` does not. They return
:class:`matplotlib.figure.Figure` objects made without ``pyplot``, so a notebook shows each
figure once (as the cell's value) and scripts can save it with ``fig.savefig``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from .. import _checks
from .._shapes import Ellipse, Ellipsoid, Sphere
from ..fit import conic_design_matrix
from ..mesh import ellipsoid_mesh
from ._style import COLUMN_WIDTH_IN, LEGEND_PT

__all__ = ["PAPER_RADII_CM", "PAPER_RADII_PRINTED_CM", "figure3", "figure3_data", "radii_table",
           "residuals_figure", "bias_figure", "conic_figure"]

#: The semi-axes the paper reports for its subject (Section 3.3), in centimetres.
PAPER_RADII_CM = (11.0, 7.73, 6.14)
#: The same, as Section 3.3 prints them (for tables that quote the paper).
PAPER_RADII_PRINTED_CM = ("11.0", "7.73", "6.14")

_UNITS = {"m": 1.0, "cm": 100.0, "mm": 1000.0}
# Lambert shading from a light over the viewer's shoulder, so the shape reads as 3D.
_LIGHT = np.array([0.4, -0.5, 0.75]) / np.linalg.norm([0.4, -0.5, 0.75])


def _scale(unit: str) -> float:
    return _UNITS[_checks.choice(unit, "unit", _UNITS)]


def _draw_surface(ax, surface, color, alpha, label):
    """Draw one triangulated surface of :func:`figure3_data` (already in the figure's unit)."""
    intensity = 0.55 + 0.45 * np.clip(surface["face_normals"] @ _LIGHT, 0.0, 1.0)
    colors = np.column_stack([np.outer(intensity, to_rgb(color)), np.full(len(intensity), alpha)])
    ax.add_collection3d(Poly3DCollection(surface["vertices"][surface["faces"]], facecolors=colors,
                                         edgecolors="none", zorder=1, label=label))


def _mesh(shape, scale, subdivisions) -> dict:
    mesh = ellipsoid_mesh(shape, subdivisions)
    return {"vertices": np.asarray(mesh.vertices) * scale, "faces": np.asarray(mesh.faces),
            "face_normals": np.asarray(mesh.face_normals)}


def figure3_data(points, ellipsoid: Ellipsoid, sphere: Sphere | None = None, *,
                 unit: str = "cm", subdivisions: int = 3, max_points: int | None = 1200,
                 seed: int = 0) -> dict:
    """What Figure 3 shows, in ``unit``: the data that :func:`figure3` draws.

    An interactive rendering (the book's) draws the same numbers. Arguments as in
    :func:`figure3`.

    Returns
    -------
    dict
        ``unit``; ``points`` (m, 3) the hand positions shown (a seeded subset);
        ``ellipsoid`` and ``sphere`` (None without one): triangulated surfaces with
        ``vertices`` (v, 3), ``faces`` (f, 3) int and ``face_normals`` (f, 3);
        ``center`` (3,); ``axes``: three ``(name, tip (3,), radius)``, the semi-axes from the
        centre, in the order of the ellipsoid's radii.
    """
    scale = _scale(unit)
    points = _checks.shaped(points, (3,), "points", "hand positions in metres", leading=1, nan=True)
    for name, shape in (("ellipsoid", ellipsoid), ("sphere", sphere)):
        _checks.require(isinstance(shape, Ellipsoid | Sphere) or (shape is None and name ==
                        "sphere"), f"{name} must be an Ellipsoid or a Sphere (a fitted joint "
                        f"surface); got {type(shape).__name__}")
    if max_points is not None:
        max_points = _checks.count(max_points, "max_points",
                                   "the most points drawn, or None for all", minimum=0)
    seed = _checks.count(seed, "seed", "the seed of the subset drawn", minimum=0)
    points = points[np.isfinite(points).all(axis=1)]
    if max_points is not None and len(points) > max_points:
        rng = np.random.default_rng(seed)
        points = points[np.sort(rng.choice(len(points), max_points, replace=False))]
    center = ellipsoid.center * scale
    axes = [(name, center + ellipsoid.axes[:, j] * ellipsoid.radii[j] * scale,
             float(ellipsoid.radii[j] * scale)) for j, name in enumerate("xyz")]
    return {"unit": unit, "points": points * scale,
            "ellipsoid": _mesh(ellipsoid, scale, subdivisions),
            "sphere": None if sphere is None else _mesh(sphere, scale, subdivisions),
            "center": center, "axes": axes}


def figure3(points, ellipsoid: Ellipsoid, sphere: Sphere | None = None, *, unit: str = "cm",
            subdivisions: int = 3, max_points: int | None = 1200, title: str | None = None,
            seed: int = 0, elev: float = 20.0, azim: float = 35.0) -> Figure:
    """Figure 3 of the paper: the hand trajectory and the fitted ellipsoid, in 3D.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Hand marker in the forearm frame (m); rows with NaN are skipped.
    ellipsoid : Ellipsoid
        The fitted joint surface (m), drawn from a trimesh icosphere mesh, with its axes.
    sphere : Sphere, optional
        The ball joint of Section 5, drawn fainter.
    unit : {"cm", "mm", "m"}
        Unit of the axis labels.
    subdivisions : int
        Of the icosphere mesh (3 gives 1280 faces).
    max_points : int or None
        Draw at most this many points (an evenly spread subset, seeded), for a light figure;
        an integer >= 0, or None for every point.
    title : str, optional
    seed : int
        Seed of the subset, >= 0.
    elev, azim : float
        Viewing angles (degrees), as in ``Axes3D.view_init``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    WristlibError
        For points of the wrong shape, a shape of the wrong kind or a bad option.

    See Also
    --------
    figure3_data : the numbers drawn, for an interactive rendering of the same figure.
    """
    data = figure3_data(points, ellipsoid, sphere, unit=unit, subdivisions=subdivisions,
                        max_points=max_points, seed=seed)
    elev = _checks.number(elev, "elev", "the viewing elevation in degrees")
    azim = _checks.number(azim, "azim", "the viewing azimuth in degrees")
    ax = Figure(figsize=(COLUMN_WIDTH_IN, 6.0), layout="constrained").add_subplot(projection="3d")
    # Draw in the order given (surfaces, then points and axes) rather than by depth: the
    # trajectory lies on the surface and would otherwise vanish behind the facets.
    ax.computed_zorder = False
    surfaces = [(data["ellipsoid"], "tab:orange", 0.30, "fitted ellipsoid"),
                (data["sphere"], "tab:gray", 0.12, "least-squares sphere")]
    surfaces = [entry for entry in surfaces if entry[0] is not None]
    for surface, colour, alpha, label in surfaces:
        _draw_surface(ax, surface, colour, alpha, label)
    ax.scatter(*data["points"].T, s=2, color="tab:blue", depthshade=False, zorder=3,
               label=f"hand trajectory ({len(data['points'])} frames shown)")
    center = data["center"]
    for (name, tip, radius), color in zip(data["axes"], ("tab:red", "tab:green", "tab:purple"),
                                          strict=True):
        ax.plot(*np.column_stack([center, tip]), color=color, linewidth=2, zorder=4,
                label=f"{name}: r = {radius:.3g} {unit}")
    ax.scatter(*center, color="black", s=20, zorder=4, label="ellipsoid centre")
    everything = np.vstack([data["points"]] + [surface["vertices"] for surface, *_ in surfaces])
    low, high = everything.min(axis=0), everything.max(axis=0)
    middle, half = (low + high) / 2, np.max(high - low) / 2
    # A cube about the middle, so that the ellipsoid's proportions are seen undistorted.
    ax.set(xlim=middle[0] + [-half, half], ylim=middle[1] + [-half, half],
           zlim=middle[2] + [-half, half], xlabel=f"x' ({unit})", ylabel=f"y' ({unit})",
           zlabel=f"z' ({unit})",
           title=title or "Figure 3: hand trajectory and fitted ellipsoid (forearm frame)")
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    ax.legend(loc="upper left", fontsize=LEGEND_PT)
    return ax.figure


def radii_table(columns: Mapping[str, object], *, unit: str = "cm", digits: int = 2,
                units_of: Mapping[str, str] | None = None) -> str:
    """A Markdown table of semi-axes, one column per fit (paper, truth, algebraic, refined).

    Parameters
    ----------
    columns : mapping of str to Ellipsoid, Sphere, three radii or three strings
        Radii in metres unless ``units_of`` says otherwise for that column. Three strings are
        shown as they are, in the table's unit: a source's numbers as printed (the paper's
        ``("11.0", "7.73", "6.14")`` cm), with no digits added.
    unit : {"cm", "mm", "m"}
        Unit of the table.
    digits : int
        Decimals shown, 0 to 15.
    units_of : mapping of str to unit, optional
        Unit of a column given as plain numbers, e.g. ``{"paper": "cm"}``.

    Returns
    -------
    str
        Markdown (display it with ``IPython.display.Markdown``).
    """
    columns = _checks.mapping(columns, "columns", "an Ellipsoid, a Sphere or three radii")
    digits = _checks.count(digits, "digits", "decimals shown", minimum=0, maximum=15)
    scale = _scale(unit)
    units_of = dict(_checks.mapping(units_of or {}, "units_of", "a unit"))
    cells = [_radii_cells(name, value, scale, units_of, digits) for name, value in columns.items()]
    rows = ["| semi-axis | " + " | ".join(str(name) for name in columns) + " |",
            "|---|" + "---:|" * len(columns)]
    for i, label in enumerate(("r1 (x, longest)", "r2 (y, flexion-extension)",
                               "r3 (z, abduction-adduction)")):
        rows.append(f"| {label} ({unit}) | {' | '.join(column[i] for column in cells)} |")
    return "\n".join(rows)


def _radii_cells(name, value, scale, units_of, digits) -> tuple[str, ...]:
    """One column of :func:`radii_table`: three radii in the table's unit, as text."""
    if isinstance(value, tuple | list) and len(value) == 3 and all(isinstance(v, str)
                                                                   for v in value):
        return tuple(value)  # numbers quoted as a source prints them, so 11.0 stays 11.0
    radii = value.radii if isinstance(value, Ellipsoid | Sphere) else value
    radii = _checks.shaped(radii, (3,), f"columns[{name!r}]",
                           "an Ellipsoid, a Sphere or three radii", leading=0, nan=True)
    return tuple(f"{r:.{digits}f}" for r in radii * scale / _scale(units_of.get(name, "m")))


def residuals_figure(residuals: Mapping[str, np.ndarray], *, unit: str = "mm",
                     bins: int = 60) -> Figure:
    """Histograms of signed orthogonal distances (m) of the points to each fitted surface."""
    scale = _scale(unit)
    residuals = _checks.mapping(residuals, "residuals", "signed distances (m)")
    _checks.require(residuals, "residuals is empty; give at least one surface's distances, e.g. "
                               "{'ellipsoid': distances}")
    bins = _checks.count(bins, "bins", "the number of histogram bins", minimum=1)
    finite = {}
    for name, r in residuals.items():
        r = _checks.real_array(r, f"residuals[{name!r}]", "signed distances in metres").ravel()
        finite[name] = r[np.isfinite(r)] * scale
    edges = np.histogram_bin_edges(np.concatenate(list(finite.values())), bins=bins)
    ax = Figure(figsize=(COLUMN_WIDTH_IN, 3.5), layout="constrained").add_subplot()
    for name, values in finite.items():
        rms = np.sqrt(np.mean(values**2))
        ax.hist(values, bins=edges, histtype="step", linewidth=1.5,
                label=f"{name} (RMS {rms:.3g} {unit})")
    ax.set(xlabel=f"signed distance to the surface ({unit}), negative inside", ylabel="frames")
    ax.legend(fontsize=LEGEND_PT)
    return ax.figure


def bias_figure(cap_angles_deg, noises_mm, errors_mm, *, refined_mm=None,
                what: str = "error of the longest radius") -> Figure:
    """Bias of the algebraic fit against the cap size, one line per noise level.

    Parameters
    ----------
    cap_angles_deg : array_like, shape (m,)
        Half-angles of the sampled caps.
    noises_mm : array_like, shape (k,)
    errors_mm : array_like, shape (k, m)
        Fitted minus true, per noise level and cap.
    refined_mm : array_like, shape (k, m), optional
        The same after orthogonal-distance refinement, dashed.

    Raises
    ------
    WristlibError
        If the shapes do not match: ``errors_mm`` (and ``refined_mm``) must be (k, m).
    """
    cap_angles_deg = _checks.shaped(cap_angles_deg, (), "cap_angles_deg",
                                    "half-angles in degrees", leading=1)
    noises_mm = _checks.shaped(noises_mm, (), "noises_mm", "noise levels in millimetres",
                               leading=1)
    # One row per noise level and one column per cap: extra rows used to be ignored and
    # missing ones gave an IndexError.
    shape = (len(noises_mm), len(cap_angles_deg))
    contents = "errors in millimetres, one row per noise level, one column per cap"
    errors_mm = _checks.shaped(errors_mm, shape, "errors_mm", contents, leading=0, nan=True)
    if refined_mm is not None:
        refined_mm = _checks.shaped(refined_mm, shape, "refined_mm", contents, leading=0,
                                    nan=True)
    ax = Figure(figsize=(COLUMN_WIDTH_IN, 4.0), layout="constrained").add_subplot()
    for i, noise in enumerate(noises_mm):
        line, = ax.plot(cap_angles_deg, errors_mm[i], marker="o",
                        label=f"algebraic, noise {noise:g} mm")
        if refined_mm is not None:
            ax.plot(cap_angles_deg, refined_mm[i], marker="s", linestyle="--",
                    color=line.get_color(), label=f"refined, noise {noise:g} mm")
    ax.axhline(0.0, color="black", linewidth=0.8)
    ax.set(xlabel="half-angle of the captured cap (degrees)", ylabel=f"{what} (mm)")
    ax.legend(fontsize=LEGEND_PT, ncol=2)
    return ax.figure


def conic_figure(xy, *, ellipse: Ellipse | None = None, conic=None, truth: Ellipse | None = None,
                 title: str | None = None, margin: float = 0.6) -> Figure:
    """Points in the plane with a fitted ellipse and, optionally, a general conic's zero set.

    Parameters
    ----------
    xy : array_like, shape (n, 2)
    ellipse : Ellipse, optional
        Drawn as a closed curve.
    conic : array_like, shape (6,), optional
        Coefficients ``(a, b, c, d, e, f)``; its zero level set is drawn (it may be a
        hyperbola, with two branches).
    truth : Ellipse, optional
        The ellipse the points were sampled from, dotted.
    margin : float
        Extra room around the points, as a fraction of their extent.
    """
    xy = _checks.shaped(xy, (2,), "xy", "points in the plane", leading=1, nan=True)
    _checks.require(len(xy), "xy holds no points; the figure is framed around them.")
    margin = _checks.number(margin, "margin", "a fraction of the points' extent")
    if conic is not None:
        conic = _checks.shaped(conic, (6,), "conic", "six finite coefficients (a, b, c, d, e, f)",
                               leading=0)
    ax = Figure(figsize=(6.0, 5.0), layout="constrained").add_subplot()
    ax.plot(*xy.T, ".", color="tab:blue", markersize=4, label="points")
    extent = [xy]
    t = np.linspace(0, 2 * np.pi, 400)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    for shape, style, color, label in ((truth, ":", "0.35", "true ellipse"),
                                       (ellipse, "-", "tab:orange", "Fitzgibbon fit")):
        if shape is not None:
            extent.append(shape.center + (circle * shape.semi_axes) @ shape.axes.T)
            ax.plot(*extent[-1].T, style, color=color, linewidth=2, label=label)
    everything = np.vstack(extent)
    low, high = everything.min(axis=0), everything.max(axis=0)
    low, high = low - margin * (high - low), high + margin * (high - low)
    if conic is not None:
        gx, gy = np.meshgrid(np.linspace(low[0], high[0], 400), np.linspace(low[1], high[1], 400))
        grid = np.column_stack([gx.ravel(), gy.ravel()])
        values = (conic_design_matrix(grid) @ conic).reshape(gx.shape)
        ax.contour(gx, gy, values, levels=[0.0], colors="tab:red", linewidths=2)
        ax.plot([], [], color="tab:red", linewidth=2, label="general conic fit")
    ax.set(xlim=(low[0], high[0]), ylim=(low[1], high[1]), aspect="equal", xlabel="x",
           ylabel="y", title=title or "")
    ax.legend(fontsize=LEGEND_PT)
    return ax.figure
