"""Figures 5–8 (circle to ellipse, the angle under scaling, polar angles, the ellipsoid joint),
the orientation-conventions plot and the circumduction animation of the joint chapters.

They draw what :mod:`wristlib.joints` computes and return :class:`matplotlib.figure.Figure`
objects made without ``pyplot`` (a notebook shows each once, as the cell's value). Lengths are
drawn in centimetres, angles in degrees.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine

from .. import _checks
from ..joints import (
    ELLIPSOID_ORIENTATIONS,
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    SphereJoint,
    ellipse_normal_angle,
    scaled_point_angle,
    scaled_point_angle_as_printed,
    wrist_q,
)
from ..synth import PAPER_RADII_M
from ._style import COLUMN_WIDTH_IN, LEGEND_PT

__all__ = ["WRIST_FLEXION_RANGE", "WRIST_DEVIATION_RANGE", "circumduction_q",
           "figure5", "figure6", "figure7", "figure8", "figure8_data", "conventions_figure",
           "circumduction_animation"]

#: Flexion–extension range of the paper's capture (Section 5: about -70° to +60°), radians.
WRIST_FLEXION_RANGE = (np.radians(-70.0), np.radians(60.0))
#: A typical abduction–adduction (ulnar/radial deviation) range, radians.
WRIST_DEVIATION_RANGE = (np.radians(-25.0), np.radians(15.0))

_CM = 100.0
_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
_CONVENTION_COLOURS = {"as_printed": "tab:red", "sphere": "tab:orange", "radial": "tab:purple",
                       "normal": "tab:green"}


def circumduction_q(n: int = 36, flexion_range=WRIST_FLEXION_RANGE,
                    deviation_range=WRIST_DEVIATION_RANGE) -> np.ndarray:
    """``n`` joint variables (θ, φ) going once round the edge of the wrist's range, (n, 2).

    Flexion and deviation follow an ellipse through the four extremes of the two ranges.

    Parameters
    ----------
    n : int
        Number of postures, at least 1.
    flexion_range, deviation_range : pair of float
        ``(low, high)`` in radians, each within ±π.

    Returns
    -------
    ndarray, shape (n, 2)

    Raises
    ------
    WristlibError
        If ``n`` is not a positive integer or a range is not two angles in radians.
    """
    n = _checks.count(n, "n", "the number of postures", minimum=1)
    f0, f1 = _angle_range(flexion_range, "flexion_range")
    d0, d1 = _angle_range(deviation_range, "deviation_range")
    s = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    flexion = (f0 + f1) / 2 + (f1 - f0) / 2 * np.cos(s)
    deviation = (d0 + d1) / 2 + (d1 - d0) / 2 * np.sin(s)
    return wrist_q(flexion, deviation)


def _angle_range(value, name: str) -> np.ndarray:
    """``(low, high)`` in radians; an angle beyond ±π is a wrist range given in degrees."""
    pair = _checks.shaped(value, (2,), name, "a pair (low, high) of finite numbers, angles in "
                          "radians", leading=0)
    _checks.require(np.abs(pair).max() <= np.pi, f"{name} = ({pair[0]:g}, {pair[1]:g}) goes "
                    f"beyond ±π; were degrees passed? Convert with np.radians.")
    return pair


def _semi_axis(value, name: str) -> float:
    return _checks.positive(value, name, "a semi-axis")


# ---------------------------------------------------------------------------------------------
# Figures 5 and 6


def figure5(a: float = 0.11, b: float = 0.06, n: int = 12, r: float | None = None) -> Figure:
    """Figure 5: the circle joint scaled by ``M`` into an ellipse joint, eqs. (14)–(16).

    Left, the circle of radius 1 (in units of the semi-axes) with its normals. Right, the
    ellipse ``M p^circle`` with, at the same joint variables, the scaled radius ``M n``
    (where eq. (17)'s angle points) and the true normal ``(M⁻¹)ᵀ n`` of eq. (16).

    ``a`` and ``b`` are positive semi-axes (metres), ``n`` the number of normals drawn, at
    least 1, and ``r`` the circle's radius (metres; by default the smaller semi-axis), which
    the left panel's title gives; anything else raises :class:`~wristlib.figures.WristlibError`.
    """
    a, b = _semi_axis(a, "a"), _semi_axis(b, "b")
    n = _checks.count(n, "n", "the number of normals drawn", minimum=1)
    r = min(a, b) if r is None else _semi_axis(r, "r")
    q = np.linspace(0, 2 * np.pi, n, endpoint=False)[:, None]
    t = np.linspace(0, 2 * np.pi, 200)[:, None]
    circle, ellipse = CircleJoint(r), EllipseJoint(a, b, "normal")
    # Per panel: the joint, its title and the arrows at its points (direction, colour, label).
    panels = ((circle, f"circle joint, eq. (14),\nr = {r * _CM:.3g} cm",
               [(circle.child_axis(q), "tab:green", "normal = child x")]),
              (ellipse, f"ellipse joint, eq. (15),\na = {a * _CM:.3g} cm, b = {b * _CM:.3g} cm",
               [(EllipseJoint(a, b, "radial").child_axis(q), "tab:purple",
                 "$M\\mathbf{n}$: radial, eq. (17)"),
                (ellipse.surface_normal(q), "tab:green",
                 "$(M^{-1})^T\\mathbf{n}$: normal, eq. (16)")]))
    fig = Figure(figsize=(COLUMN_WIDTH_IN, 3.9), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True, sharey=True)
    arrow = 0.35 * r * _CM
    for ax, (joint, title, arrows) in zip(axes, panels, strict=True):
        ax.plot(*(joint.position(t) * _CM)[:, :2].T, "k-", lw=1)
        for direction, colour, label in arrows:
            ax.quiver(*(joint.position(q) * _CM)[:, :2].T, *(arrow * direction)[:, :2].T,
                      color=colour, angles="xy", scale_units="xy", scale=1, width=0.006,
                      label=label)
        ax.set(title=title, aspect="equal", xlabel="x (cm)")
        ax.legend(loc="lower center", fontsize=LEGEND_PT)
        ax.plot(0, 0, "k+")
    # the axes are shared; the lower limit leaves room for the legends below the curves
    axes[0].set(ylabel="y (cm)", xlim=(-1.45 * a * _CM, 1.45 * a * _CM),
                ylim=(-2.7 * b * _CM, 1.9 * b * _CM))
    fig.suptitle("Figure 5: scaling a circle joint into an ellipse joint")
    return fig


def figure6(a: float = 2.0, b: float = 1.0, theta: float = np.radians(50.0)) -> Figure:
    """Figure 6: how the angle changes when the circle is scaled, eq. (17).

    Left: a point at angle θ on the unit circle, the scaled point at polar angle θ′ and the
    ellipse's normal there at angle ψ. Right: θ′ (atan2 and atan as printed) and ψ against θ.

    ``a`` and ``b`` are positive scale factors and ``theta`` a finite angle in radians;
    anything else raises :class:`~wristlib.figures.WristlibError` (``b = 0`` used to end in a
    ZeroDivisionError when the title divided by it).
    """
    a, b = _semi_axis(a, "a"), _semi_axis(b, "b")
    theta = _checks.number(theta, "theta", "an angle in radians")
    fig = Figure(figsize=(COLUMN_WIDTH_IN, 4.6), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, width_ratios=(1.2, 1))
    t = np.linspace(0, 2 * np.pi, 300)
    ax1.plot(np.cos(t), np.sin(t), color="0.6", lw=1, label="circle")
    ax1.plot(a * np.cos(t), b * np.sin(t), "k", lw=1.2, label="scaled by M")
    c, s = np.cos(theta), np.sin(theta)
    pe = np.array([a * c, b * s])
    prime = float(scaled_point_angle(theta, a, b))
    psi = float(ellipse_normal_angle(theta, a, b))
    normal = np.array([np.cos(psi), np.sin(psi)])
    ax1.plot([0, c], [0, s], color="0.4", ls="--")
    ax1.plot([0, pe[0]], [0, pe[1]], color="tab:purple")
    ax1.plot([c, pe[0]], [s, pe[1]], "k:", lw=0.8)
    # the ellipse's normal at the scaled point, and the circle's at the point
    for start, end, colour, lw in ((pe, pe + 0.8 * normal, "tab:green", 1.8),
                                   (np.array([c, s]), np.array([c, s]) * 1.6, "0.4", 1.2)):
        ax1.annotate("", end, start, arrowprops=dict(arrowstyle="->", color=colour, lw=lw))
    for angle, radius, colour, name in ((theta, 0.35, "0.4", "θ"),
                                        (prime, 0.6, "tab:purple", "θ′")):
        arc = np.linspace(0, angle, 40)
        ax1.plot(radius * np.cos(arc), radius * np.sin(arc), color=colour)
        ax1.text(1.12 * radius * np.cos(angle / 2), 1.12 * radius * np.sin(angle / 2), name,
                 color=colour)
    ax1.text(*(pe + 0.85 * normal), f" normal, ψ = {np.degrees(psi):.0f}°", color="tab:green")
    ax1.set(title=f"θ = {np.degrees(theta):.0f}°, θ′ = {np.degrees(prime):.1f}°, "
                  f"ψ = {np.degrees(psi):.1f}°",
            aspect="equal", xlim=(-a - 0.3, a + 1.2), ylim=(-b - 0.3, b + 1.3))
    ax1.legend(loc="upper left", fontsize=LEGEND_PT)
    th = np.linspace(-np.pi, np.pi, 721)
    printed = np.degrees(scaled_point_angle_as_printed(th, a, b))
    printed[np.abs(np.diff(printed, prepend=printed[0])) > 90] = np.nan  # break the jumps
    for angles, colour, style, label in (
            (np.degrees(th), "0.6", "-", "θ (circle's normal)"),
            (np.degrees(scaled_point_angle(th, a, b)), "tab:purple", "-", "θ′, atan2 (radial)"),
            (printed, "tab:red", "--", "θ′, atan as printed"),
            (np.degrees(ellipse_normal_angle(th, a, b)), "tab:green", "-",
             "ψ, the ellipse's normal")):
        ax2.plot(np.degrees(th), angles, color=colour, ls=style, label=label)
    ax2.set(xlabel="θ (degrees)", ylabel="angle (degrees)", xticks=np.arange(-180, 181, 90),
            yticks=np.arange(-180, 181, 90), title=f"a/b = {a / b:g}")
    ax2.grid(alpha=0.3)
    fig.legend(*ax2.get_legend_handles_labels(), loc="outside lower center", ncols=2,
               fontsize=LEGEND_PT)
    fig.suptitle("Figure 6: the angle under scaling, eq. (17)")
    return fig


# ---------------------------------------------------------------------------------------------
# 3-D helpers


def _draw_frame(ax, G, length, lw=2.0, alpha=1.0, scale=_CM):
    """Draw the x, y, z axes of frame ``G`` (translation scaled by ``scale``), red, green, blue."""
    o = G[:3, 3] * scale
    for k in range(3):
        ax.plot(*np.stack([o, o + length * G[:3, k]]).T, color=_AXIS_COLOURS[k], lw=lw, alpha=alpha)


def _wireframe_grid(radii, n=13):
    """The ellipsoid's meridian/parallel grid, (x, y, z) arrays of shape (2n + 1, n), cm."""
    u = np.linspace(0, 2 * np.pi, 2 * n + 1)
    v = np.linspace(0, np.pi, n)
    return (radii[0] * np.outer(np.cos(u), np.sin(v)) * _CM,
            radii[1] * np.outer(np.sin(u), np.sin(v)) * _CM,
            radii[2] * np.outer(np.ones_like(u), np.cos(v)) * _CM)


def _ellipsoid_axes(ax, radii, grid, view, colour="0.75", pad=1.25):
    """Draw the wireframe ``grid`` (cm) and frame ``ax`` round the ellipsoid of ``radii`` (m).

    Equal scales on the three axes, labelled in cm, seen from ``view = (elev, azim)``.
    """
    ax.plot_wireframe(*grid, color=colour, lw=0.5, rstride=1, cstride=1)
    r = np.asarray(radii) * _CM * pad
    ax.set(xlim=(-r[0], r[0]), ylim=(-r[1], r[1]), zlim=(-r[2], r[2]), xlabel="x (cm)",
           ylabel="y (cm)", zlabel="z (cm)")
    ax.set_box_aspect(r)
    ax.view_init(*view)


# ---------------------------------------------------------------------------------------------
# Figures 7 and 8


def figure7(theta: float = np.radians(55.0), phi: float = np.radians(35.0),
            radius: float = 0.05) -> Figure:
    """Figure 7: the polar angles of eq. (22) and the two sphere-joint frames at one point.

    Left: θ from the z axis and φ about it locate ``u(θ, φ)``. Right: the child frame of
    eq. (20)'s rotation as printed, ``Rx(θ) Rz(φ)`` (faint), and of the consistent rotation
    ``Rz(φ) Ry(θ)`` of eq. (22*), whose z axis (blue) lies along the radius.

    ``theta`` and ``phi`` are finite angles in radians, ``radius`` a positive length.
    """
    theta = _checks.number(theta, "theta", "an angle in radians")
    phi = _checks.number(phi, "phi", "an angle in radians")
    radius = _semi_axis(radius, "radius")
    q, radii, r = np.array([theta, phi]), (radius,) * 3, radius * _CM
    p = SphereJoint(radius).position(q) * _CM
    fig = Figure(figsize=(9, 4.4), layout="constrained")
    ax1, ax2 = (fig.add_subplot(1, 2, index, projection="3d") for index in (1, 2))
    for ax, azim in ((ax1, -50), (ax2, 5)):
        _ellipsoid_axes(ax, radii, _wireframe_grid(radii, 9), (20, azim), "0.85", pad=1.35)
        ax.plot(*np.stack([np.zeros(3), p]).T, "k-", lw=1.2)
        ax.scatter(*p, color="k", s=12)
    # Left: the angles, their arcs and the point's projections.
    ax1.set_title("polar angles of eq. (22)", fontsize=10)
    arc = np.linspace(0, theta, 30)
    ax1.plot(0.5 * r * np.sin(arc) * np.cos(phi), 0.5 * r * np.sin(arc) * np.sin(phi),
             0.5 * r * np.cos(arc), color="tab:blue")
    ax1.text(0.55 * r * np.sin(theta / 2) * np.cos(phi), 0.55 * r * np.sin(theta / 2) * np.sin(phi),
             0.6 * r * np.cos(theta / 2), "θ", color="tab:blue")
    arc = np.linspace(0, phi, 30)
    ax1.plot(0.6 * r * np.cos(arc), 0.6 * r * np.sin(arc), 0 * arc, color="tab:orange")
    ax1.text(0.7 * r * np.cos(phi / 2), 0.7 * r * np.sin(phi / 2), 0, "φ", color="tab:orange")
    ax1.plot([0, p[0]], [0, p[1]], [0, 0], "k:", lw=0.8)
    ax1.plot([p[0], p[0]], [p[1], p[1]], [0, p[2]], "k:", lw=0.8)
    _draw_frame(ax1, np.eye(4), 1.3 * r, lw=1.0)
    for name, tip in zip("xyz", 1.3 * r * np.eye(3), strict=True):
        ax1.text(*tip, name)
    # Right: the two child frames at that point.
    length = 0.8 * radius * _CM
    ax2.plot(*np.stack([p, 1.9 * p]).T, "k:", lw=1.0)  # the radius, extended
    _draw_frame(ax2, SphereJoint(radius, "as_printed").G(q), length, lw=1.5, alpha=0.35)
    _draw_frame(ax2, SphereJoint(radius).G(q), length, lw=2.4)
    ax2.set_title("child frames at that point\nfaint: Rx(θ)Rz(φ), eq. (20); "
                  "bold: Rz(φ)Ry(θ), eq. (22*)", fontsize=9)
    fig.suptitle(f"Figure 7: the polar parametrisation, θ = {np.degrees(theta):.0f}°, "
                 f"φ = {np.degrees(phi):.0f}°")
    return fig


def figure8_data(radii: Sequence[float] = PAPER_RADII_M, orientation: str = "normal",
                 n_frames: int = 8) -> dict:
    """What Figure 8 shows, in centimetres: the data that :func:`figure8` draws.

    Arguments as in :func:`figure8`. An interactive rendering (the book's) draws the same
    numbers.

    Returns
    -------
    dict
        ``radii`` (3,) cm; ``orientation``; ``wireframe``: (x, y, z) grids (27, 13), cm;
        ``path`` (120, 3) the child origin round the circumduction, cm; ``q`` (n_frames, 2)
        and ``frames`` (n_frames, 4, 4) the child frames drawn (translation in cm, columns
        of the rotation the child's x, y, z axes); ``length`` of the drawn axes, cm.
    """
    n_frames = _checks.count(n_frames, "n_frames", "the child frames drawn", minimum=1)
    joint = EllipsoidJoint(radii, orientation)
    q = circumduction_q(n_frames)
    frames = joint.G(q)
    frames[..., :3, 3] *= _CM
    return {"radii": joint.radii * _CM, "orientation": orientation,
            "wireframe": _wireframe_grid(joint.radii),
            "path": joint.position(circumduction_q(120)) * _CM, "q": q, "frames": frames,
            "length": 0.35 * joint.radii.min() * _CM}


def figure8(radii: Sequence[float] = PAPER_RADII_M, orientation: str = "normal",
            n_frames: int = 8) -> Figure:
    """Figure 8: the ellipsoid joint, its centre frame and child frames round a circumduction.

    Parameters
    ----------
    radii : sequence of 3 floats
        Semi-axes, metres.
    orientation : str
        The convention of the child frames drawn (see :class:`~wristlib.joints.EllipsoidJoint`).
    n_frames : int
        How many child frames to draw along the path, at least 1.

    See Also
    --------
    figure8_data : the numbers drawn, for an interactive rendering of the same figure.
    """
    data = figure8_data(radii, orientation, n_frames)
    ax = Figure(figsize=(6.5, 5), layout="constrained").add_subplot(projection="3d")
    r = data["radii"]
    _ellipsoid_axes(ax, r / _CM, data["wireframe"], (22, -35))
    ax.plot(*data["path"].T, color="k", lw=1.2, label="circumduction")
    _draw_frame(ax, np.eye(4), 1.5 * data["length"], scale=1.0)
    for G in data["frames"]:
        _draw_frame(ax, G, data["length"], scale=1.0)
    ax.set_title(f"radii ({r[0]:.2f}, {r[1]:.2f}, {r[2]:.2f}) cm, child frames "
                 f"\"{orientation}\" (x red, y green, z blue)", fontsize=9)
    ax.figure.suptitle("Figure 8: the ellipsoid joint")
    return ax.figure


# ---------------------------------------------------------------------------------------------
# the conventions plot and the animation


def conventions_figure(radii: Sequence[float] = PAPER_RADII_M,
                       flexion_range=WRIST_FLEXION_RANGE,
                       deviation_range=WRIST_DEVIATION_RANGE, n: int = 181) -> Figure:
    """How far each convention's child axis strays from the surface normal over the wrist's range.

    Left: along flexion–extension at zero deviation. Right: once round a circumduction through
    the extremes of both ranges. The ``"sphere"`` curve is also that of OpenSim's and
    Pinocchio's ellipsoid joint (their child z axis is the unscaled sphere point). ``n`` is
    the number of samples along each curve, at least 2.
    """
    n = _checks.count(n, "n", "the samples along each curve", minimum=2)
    flexion = np.linspace(*flexion_range, n)
    fig = Figure(figsize=(COLUMN_WIDTH_IN, 4.6), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    # Per panel: the abscissa, the postures and what the abscissa is.
    panels = ((ax1, np.degrees(flexion), wrist_q(flexion, 0.0),
               "flexion–extension φ (degrees), deviation 0"),
              (ax2, np.linspace(0, 360, n, endpoint=False),
               circumduction_q(n, flexion_range, deviation_range),
               "position round the circumduction (degrees)"))
    for ax, x, q, xlabel in panels:
        for name in ELLIPSOID_ORIENTATIONS:
            label = f"{name} (OpenSim, Pinocchio)" if name == "sphere" else name
            ax.plot(x, np.degrees(EllipsoidJoint(radii, name).normal_deviation(q)), label=label,
                    color=_CONVENTION_COLOURS[name], lw=2 if name == "normal" else 1.5)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    ax1.set_ylabel("child z axis to surface normal (degrees)")
    ax1.set_yscale("symlog", linthresh=1.0)
    ticks = [0, 1, 2, 5, 10, 20, 50, 90, 180]
    ax1.set_yticks(ticks, labels=[str(t) for t in ticks])
    fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncols=2,
               fontsize=LEGEND_PT)
    r = np.asarray(radii) * _CM
    fig.suptitle(f"Orientation conventions of the ellipsoid joint, radii ({r[0]:.2f}, "
                 f"{r[1]:.2f}, {r[2]:.2f}) cm")
    return fig


def circumduction_animation(joint: EllipsoidJoint | None = None, n_frames: int = 36,
                            interval_ms: int = 80) -> FuncAnimation:
    """The ellipsoid joint going once round a circumduction, its child frame drawn.

    ``a.to_jshtml()`` embeds every frame in the page (at most 40 keep it light); the book shows
    it with ``_support.offline_html.animation_html``, whose player also links nothing outside
    the page, so it plays offline. Each frame is drawn once: the figure is laid out once and
    has no layout engine that would draw it again before saving.

    Parameters
    ----------
    joint : EllipsoidJoint, optional
        Default: the paper's radii with the ``"normal"`` convention.
    n_frames : int
        Number of frames, an integer from 2 to 40.
    interval_ms : int
        Delay between frames, > 0.

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    joint = EllipsoidJoint(PAPER_RADII_M) if joint is None else joint
    # int(2.9) used to draw 2 frames silently: a count that is not an integer is refused.
    n_frames = _checks.count(n_frames, "n_frames",
                             "frames of an animation embedded in the page, so between 2 and 40",
                             minimum=2, maximum=40)
    interval_ms = _checks.positive(interval_ms, "interval_ms", "the delay between frames in ms")
    # Simbody's ellipsoid joint has 3 variables, the other joints no radii.
    _checks.require(isinstance(joint, EllipsoidJoint), f"circumduction_animation draws "
                    f"two-variable ellipsoid joints; pass an EllipsoidJoint, got "
                    f"{type(joint).__name__}.")
    G = joint.G(circumduction_q(n_frames))
    ax = Figure(figsize=(3.6, 3.3), dpi=72, layout="none").add_subplot(projection="3d")
    _ellipsoid_axes(ax, joint.radii, _wireframe_grid(joint.radii, 9), (22, -35))
    ax.plot(*(joint.position(circumduction_q(120)) * _CM).T, color="0.3", lw=1)
    length = 0.5 * joint.radii.min() * _CM
    lines = [ax.plot([], [], [], color=c, lw=2.5)[0] for c in _AXIS_COLOURS]
    spoke, = ax.plot([], [], [], "k--", lw=0.8)
    ax.set_title(f"{type(joint).__name__}, \"{joint.orientation}\" frame", fontsize=8)
    # Laid out once, by hand: constrained layout re-run for every 3-D frame was some 40 % of
    # drawing it, and a figure that has a layout engine (even "none" after one, a placeholder)
    # is drawn twice per saved frame, once to lay it out; this one has none.
    ConstrainedLayoutEngine().execute(ax.figure)

    def draw(i):
        o = G[i, :3, 3] * _CM
        for k, line in enumerate(lines):
            line.set_data_3d(*np.stack([o, o + length * G[i, :3, k]]).T)
        spoke.set_data_3d(*np.stack([np.zeros(3), o]).T)
        return [*lines, spoke]

    return FuncAnimation(ax.figure, draw, frames=len(G), interval=interval_ms, blit=False)
