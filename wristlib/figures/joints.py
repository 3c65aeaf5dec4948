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

from .. import _checks
from ..errors import WristlibError
from ..joints import (
    ELLIPSOID_ORIENTATIONS,
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    SimbodyEllipsoidJoint,
    SphereJoint,
    ellipse_normal_angle,
    scaled_point_angle,
    scaled_point_angle_as_printed,
    wrist_q,
)
from ._style import COLUMN_WIDTH_IN, LEGEND_PT

__all__ = [
    "PAPER_RADII",
    "WRIST_FLEXION_RANGE",
    "WRIST_DEVIATION_RANGE",
    "circumduction_q",
    "figure5",
    "figure6",
    "figure7",
    "figure8",
    "figure8_data",
    "conventions_figure",
    "circumduction_animation",
]

#: The paper's fitted semi-axes (Section 3.3), metres.
PAPER_RADII = (0.110, 0.0773, 0.0614)
#: Flexion–extension range of the paper's capture (Section 5: about -70° to +60°), radians.
WRIST_FLEXION_RANGE = (np.radians(-70.0), np.radians(60.0))
#: A typical abduction–adduction (ulnar/radial deviation) range, radians.
WRIST_DEVIATION_RANGE = (np.radians(-25.0), np.radians(15.0))

_CM = 100.0
_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
_CONVENTION_COLOURS = {"as_printed": "tab:red", "sphere": "tab:orange", "radial": "tab:purple",
                       "normal": "tab:green", "simbody": "k"}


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


def _angle_range(value, name: str) -> tuple[float, float]:
    """``(low, high)`` in radians; an angle beyond ±π is a wrist range given in degrees."""
    try:
        low, high = value
    except (TypeError, ValueError):
        raise WristlibError(f"{name} must be a pair (low, high) of angles in radians; got "
                            f"{value!r}.") from None
    low = _checks.number(low, f"{name}[0]", "an angle in radians")
    high = _checks.number(high, f"{name}[1]", "an angle in radians")
    if max(abs(low), abs(high)) > np.pi:
        raise WristlibError(f"{name} = ({low:g}, {high:g}) goes beyond ±π; were degrees passed? "
                            f"Convert with np.radians.")
    return low, high


def _semi_axis(value, name: str) -> float:
    return _checks.positive(value, name, "a semi-axis")


# ---------------------------------------------------------------------------------------------
# Figure 5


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
    q = np.linspace(0, 2 * np.pi, n, endpoint=False)[:, None]
    r = min(a, b) if r is None else _semi_axis(r, "r")
    circle, ellipse = CircleJoint(r), EllipseJoint(a, b, "normal")
    radial = EllipseJoint(a, b, "radial")
    t = np.linspace(0, 2 * np.pi, 200)[:, None]
    fig = Figure(figsize=(COLUMN_WIDTH_IN, 3.9), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, sharex=True, sharey=True)
    arrow = 0.35 * r * _CM
    ax1.plot(*(circle.position(t) * _CM)[:, :2].T, "k-", lw=1)
    ax2.plot(*(ellipse.position(t) * _CM)[:, :2].T, "k-", lw=1)
    for ax, joint, direction, colour, label in (
            (ax1, circle, circle.child_axis(q), "tab:green", "normal = child x"),
            (ax2, ellipse, radial.child_axis(q), "tab:purple", "$M\\mathbf{n}$: radial, eq. (17)"),
            (ax2, ellipse, ellipse.surface_normal(q), "tab:green",
             "$(M^{-1})^T\\mathbf{n}$: normal, eq. (16)")):
        ax.quiver(*(joint.position(q) * _CM)[:, :2].T, *(arrow * direction)[:, :2].T,
                  color=colour, angles="xy", scale_units="xy", scale=1, width=0.006, label=label)
    ax1.set_title(f"circle joint, eq. (14),\nr = {r * _CM:.3g} cm")
    ax2.set_title(f"ellipse joint, eq. (15),\na = {a * _CM:.3g} cm, b = {b * _CM:.3g} cm")
    for ax in (ax1, ax2):
        ax.set_aspect("equal")
        ax.set_xlabel("x (cm)")
        ax.legend(loc="lower center", fontsize=LEGEND_PT)
        ax.plot(0, 0, "k+")
    ax1.set_ylabel("y (cm)")
    ax1.set_xlim(-1.45 * a * _CM, 1.45 * a * _CM)
    ax1.set_ylim(-2.7 * b * _CM, 1.9 * b * _CM)  # room for the legends below
    fig.suptitle("Figure 5: scaling a circle joint into an ellipse joint")
    return fig


# ---------------------------------------------------------------------------------------------
# Figure 6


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
    ax1.plot([0, c], [0, s], color="0.4", ls="--")
    ax1.plot([0, pe[0]], [0, pe[1]], color="tab:purple")
    ax1.plot([c, pe[0]], [s, pe[1]], "k:", lw=0.8)
    ax1.annotate("", pe + 0.8 * np.array([np.cos(psi), np.sin(psi)]), pe,
                 arrowprops=dict(arrowstyle="->", color="tab:green", lw=1.8))
    ax1.annotate("", np.array([c, s]) * 1.6, np.array([c, s]),
                 arrowprops=dict(arrowstyle="->", color="0.4", lw=1.2))
    for angle, radius, colour, name in ((theta, 0.35, "0.4", "θ"), (prime, 0.6, "tab:purple",
                                                                     "θ′"),):
        arc = np.linspace(0, angle, 40)
        ax1.plot(radius * np.cos(arc), radius * np.sin(arc), color=colour)
        ax1.text(1.12 * radius * np.cos(angle / 2), 1.12 * radius * np.sin(angle / 2), name,
                 color=colour)
    ax1.text(*(pe + 0.85 * np.array([np.cos(psi), np.sin(psi)])),
             f" normal, ψ = {np.degrees(psi):.0f}°", color="tab:green")
    ax1.set_title(f"θ = {np.degrees(theta):.0f}°, θ′ = {np.degrees(prime):.1f}°, "
                  f"ψ = {np.degrees(psi):.1f}°")
    ax1.set_aspect("equal")
    ax1.set_xlim(-a - 0.3, a + 1.2)
    ax1.set_ylim(-b - 0.3, b + 1.3)
    ax1.legend(loc="upper left", fontsize=LEGEND_PT)
    th = np.linspace(-np.pi, np.pi, 721)
    ax2.plot(np.degrees(th), np.degrees(th), color="0.6", label="θ (circle's normal)")
    ax2.plot(np.degrees(th), np.degrees(scaled_point_angle(th, a, b)), color="tab:purple",
             label="θ′, atan2 (radial)")
    printed = np.degrees(scaled_point_angle_as_printed(th, a, b))
    printed[np.abs(np.diff(printed, prepend=printed[0])) > 90] = np.nan  # break the jumps
    ax2.plot(np.degrees(th), printed, color="tab:red", ls="--", label="θ′, atan as printed")
    ax2.plot(np.degrees(th), np.degrees(ellipse_normal_angle(th, a, b)), color="tab:green",
             label="ψ, the ellipse's normal")
    ax2.set_xlabel("θ (degrees)")
    ax2.set_ylabel("angle (degrees)")
    ax2.set_xticks(np.arange(-180, 181, 90))
    ax2.set_yticks(np.arange(-180, 181, 90))
    ax2.grid(alpha=0.3)
    fig.legend(*ax2.get_legend_handles_labels(), loc="outside lower center", ncols=2,
               fontsize=LEGEND_PT)
    ax2.set_title(f"a/b = {a / b:g}")
    fig.suptitle("Figure 6: the angle under scaling, eq. (17)")
    return fig


# ---------------------------------------------------------------------------------------------
# 3-D helpers


def _draw_frame(ax, G, length, lw=2.0, alpha=1.0, scale=_CM):
    o = G[:3, 3] * scale
    for k in range(3):
        tip = o + length * G[:3, k]
        ax.plot(*np.stack([o, tip]).T, color=_AXIS_COLOURS[k], lw=lw, alpha=alpha)


def _wireframe(ax, radii, centre=(0, 0, 0), colour="0.75", n=13):
    x, y, z = _wireframe_grid(radii, n)
    ax.plot_wireframe(x + centre[0], y + centre[1], z + centre[2], color=colour, lw=0.5,
                      rstride=1, cstride=1)


def _box(ax, radii, pad=1.25):
    r = np.asarray(radii) * _CM * pad
    ax.set_xlim(-r[0], r[0])
    ax.set_ylim(-r[1], r[1])
    ax.set_zlim(-r[2], r[2])
    ax.set_box_aspect(r)
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    ax.set_zlabel("z (cm)")


# ---------------------------------------------------------------------------------------------
# Figure 7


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
    fig = Figure(figsize=(9, 4.4), layout="constrained")
    q = np.array([theta, phi])
    radii = (radius,) * 3
    for index, title in ((1, "polar angles of eq. (22)"), (2, "")):
        ax = fig.add_subplot(1, 2, index, projection="3d")
        _wireframe(ax, radii, colour="0.85", n=9)
        _box(ax, radii, pad=1.35)
        ax.view_init(elev=20, azim=-50 if index == 1 else 5)
        if title:
            ax.set_title(title, fontsize=10)
        p = SphereJoint(radius).position(q) * _CM
        ax.plot(*np.stack([np.zeros(3), p]).T, "k-", lw=1.2)
        ax.scatter(*p, color="k", s=12)
        if index == 1:
            r = radius * _CM
            arc = np.linspace(0, theta, 30)
            ax.plot(0.5 * r * np.sin(arc) * np.cos(phi), 0.5 * r * np.sin(arc) * np.sin(phi),
                    0.5 * r * np.cos(arc), color="tab:blue")
            ax.text(0.55 * r * np.sin(theta / 2) * np.cos(phi),
                    0.55 * r * np.sin(theta / 2) * np.sin(phi), 0.6 * r * np.cos(theta / 2),
                    "θ", color="tab:blue")
            arc = np.linspace(0, phi, 30)
            ax.plot(0.6 * r * np.cos(arc), 0.6 * r * np.sin(arc), 0 * arc, color="tab:orange")
            ax.text(0.7 * r * np.cos(phi / 2), 0.7 * r * np.sin(phi / 2), 0, "φ",
                    color="tab:orange")
            ax.plot([0, p[0]], [0, p[1]], [0, 0], "k:", lw=0.8)
            ax.plot([p[0], p[0]], [p[1], p[1]], [0, p[2]], "k:", lw=0.8)
            for k, name in enumerate("xyz"):
                tip = np.eye(3)[k] * r * 1.3
                ax.plot(*np.stack([np.zeros(3), tip]).T, color=_AXIS_COLOURS[k], lw=1)
                ax.text(*tip, name)
        else:
            length = 0.8 * radius * _CM
            ax.plot(*np.stack([p, 1.9 * p]).T, "k:", lw=1.0)  # the radius, extended
            _draw_frame(ax, SphereJoint(radius, "as_printed").G(q), length, lw=1.5, alpha=0.35)
            _draw_frame(ax, SphereJoint(radius).G(q), length, lw=2.4)
            ax.set_title("child frames at that point\nfaint: Rx(θ)Rz(φ), eq. (20); "
                         "bold: Rz(φ)Ry(θ), eq. (22*)", fontsize=9)
    fig.suptitle(f"Figure 7: the polar parametrisation, θ = {np.degrees(theta):.0f}°, "
                 f"φ = {np.degrees(phi):.0f}°")
    return fig


# ---------------------------------------------------------------------------------------------
# Figure 8


def _wireframe_grid(radii, n=13):
    """The ellipsoid's meridian/parallel grid, (x, y, z) arrays of shape (2n + 1, n), cm."""
    u = np.linspace(0, 2 * np.pi, 2 * n + 1)
    v = np.linspace(0, np.pi, n)
    return (radii[0] * np.outer(np.cos(u), np.sin(v)) * _CM,
            radii[1] * np.outer(np.sin(u), np.sin(v)) * _CM,
            radii[2] * np.outer(np.ones_like(u), np.cos(v)) * _CM)


def figure8_data(radii: Sequence[float] = PAPER_RADII, orientation: str = "normal",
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


def figure8(radii: Sequence[float] = PAPER_RADII, orientation: str = "normal",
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
    fig = Figure(figsize=(6.5, 5), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    ax.plot_wireframe(*data["wireframe"], color="0.75", lw=0.5, rstride=1, cstride=1)
    ax.plot(*data["path"].T, color="k", lw=1.2, label="circumduction")
    length = data["length"]
    _draw_frame(ax, np.eye(4), 1.5 * length, scale=1.0)
    for G in data["frames"]:
        _draw_frame(ax, G, length, scale=1.0)
    _box(ax, data["radii"] / _CM)
    ax.view_init(elev=22, azim=-35)
    r = data["radii"]
    ax.set_title(f"radii ({r[0]:.2f}, {r[1]:.2f}, {r[2]:.2f}) cm, child frames "
                 f"\"{orientation}\" (x red, y green, z blue)", fontsize=9)
    fig.suptitle("Figure 8: the ellipsoid joint")
    return fig


# ---------------------------------------------------------------------------------------------
# the conventions plot


def conventions_figure(radii: Sequence[float] = PAPER_RADII,
                       flexion_range=WRIST_FLEXION_RANGE,
                       deviation_range=WRIST_DEVIATION_RANGE, n: int = 181) -> Figure:
    """How far each convention's child axis strays from the surface normal over the wrist's range.

    Left: along flexion–extension at zero deviation. Right: once round a circumduction through
    the extremes of both ranges. The ``"sphere"`` curve is also that of OpenSim's and
    Pinocchio's ellipsoid joint (their child z axis is the unscaled sphere point). ``n`` is
    the number of samples along each curve, at least 2.
    """
    n = _checks.count(n, "n", "the samples along each curve", minimum=2)
    joints = {o: EllipsoidJoint(radii, o) for o in ELLIPSOID_ORIENTATIONS}
    flexion = np.linspace(*flexion_range, n)
    q_fe = wrist_q(flexion, 0.0)
    q_c = circumduction_q(n, flexion_range, deviation_range)
    s = np.linspace(0, 360, n, endpoint=False)
    fig = Figure(figsize=(COLUMN_WIDTH_IN, 4.6), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, sharey=True)
    for name, joint in joints.items():
        style = dict(color=_CONVENTION_COLOURS[name], lw=2 if name == "normal" else 1.5)
        label = f"{name} (OpenSim, Pinocchio)" if name == "sphere" else name
        ax1.plot(np.degrees(flexion), np.degrees(joint.normal_deviation(q_fe)), label=label,
                 **style)
        ax2.plot(s, np.degrees(joint.normal_deviation(q_c)), **style)
    ax1.set_xlabel("flexion–extension φ (degrees), deviation 0")
    ax2.set_xlabel("position round the circumduction (degrees)")
    ax1.set_ylabel("child z axis to surface normal (degrees)")
    ax1.set_yscale("symlog", linthresh=1.0)
    ax1.set_yticks([0, 1, 2, 5, 10, 20, 50, 90, 180])
    ax1.set_yticklabels(["0", "1", "2", "5", "10", "20", "50", "90", "180"])
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.legend(loc="outside lower center", ncols=2, fontsize=LEGEND_PT)
    r = np.asarray(radii) * _CM
    fig.suptitle(f"Orientation conventions of the ellipsoid joint, radii ({r[0]:.2f}, "
                 f"{r[1]:.2f}, {r[2]:.2f}) cm")
    return fig


# ---------------------------------------------------------------------------------------------
# the animation


def circumduction_animation(joint: EllipsoidJoint | SimbodyEllipsoidJoint | None = None,
                            n_frames: int = 36, interval_ms: int = 80) -> FuncAnimation:
    """The ellipsoid joint going once round a circumduction, its child frame drawn.

    Show it in a notebook with ``HTML(animation_html(a))`` (from
    :mod:`wristlib.figures.offline_html`): the frames are embedded in the page and the player
    links nothing outside it, so it plays offline. At most 40 frames keep the page light.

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
    if joint is None:
        joint = EllipsoidJoint(PAPER_RADII)
    # int(2.9) used to draw 2 frames silently: a count that is not an integer is refused.
    n_frames = _checks.count(n_frames, "n_frames",
                             "frames of an animation embedded in the page, so between 2 and 40",
                             minimum=2, maximum=40)
    interval_ms = _checks.positive(interval_ms, "interval_ms", "the delay between frames in ms")
    if not isinstance(joint, EllipsoidJoint):  # Simbody's has 3 variables; others no radii
        raise WristlibError(f"circumduction_animation draws two-variable ellipsoid joints; pass "
                            f"an EllipsoidJoint, got {type(joint).__name__}.")
    q = circumduction_q(n_frames)
    G = joint.G(q)
    path = joint.position(circumduction_q(120)) * _CM
    fig = Figure(figsize=(3.6, 3.3), dpi=72, layout="constrained")
    ax = fig.add_subplot(projection="3d")
    _wireframe(ax, joint.radii, n=9)
    ax.plot(*path.T, color="0.3", lw=1)
    _box(ax, joint.radii)
    ax.view_init(elev=22, azim=-35)
    length = 0.5 * joint.radii.min() * _CM
    lines = [ax.plot([], [], [], color=c, lw=2.5)[0] for c in _AXIS_COLOURS]
    spoke, = ax.plot([], [], [], "k--", lw=0.8)
    ax.set_title(f"{type(joint).__name__}, \"{getattr(joint, 'orientation', '')}\" frame",
                 fontsize=8)
    # Lay the figure out once and keep it: constrained layout re-run for every 3-D frame was
    # some 40 % of drawing it, and only the frame's lines change between frames.
    fig.draw_without_rendering()
    fig.set_layout_engine("none")

    def draw(i):
        o = G[i, :3, 3] * _CM
        for k, line in enumerate(lines):
            tip = o + length * G[i, :3, k]
            line.set_data_3d(*np.stack([o, tip]).T)
        spoke.set_data_3d(*np.stack([np.zeros(3), o]).T)
        return [*lines, spoke]

    return FuncAnimation(fig, draw, frames=len(q), interval=interval_ms, blit=False)
