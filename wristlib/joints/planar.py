"""One-degree-of-freedom joints about the z axis: hinge, circle and ellipse, eqs. (13)–(18).

The child link's direction is the x axis of its frame: the hinge of eq. (13) turns it about z,
the circle joint of eq. (14) also carries the child round a circle, and the ellipse joint of
eqs. (15)–(18) scales that circle by ``M = diag(a, b, ·)``. The ellipse joint's rotation is the
subject of the paper's eq. (17); three readings of it are offered (``orientation``):

``"as_printed"``
    the rotation of eq. (18) as printed, ``Rz(atan(b sin q / (a cos q)))``, with the corrected
    translation ``(a cos q, b sin q, 0)`` of eq. (15*) (the printed one swaps sin and cos).
    ``atan`` forgets the quadrant, so for ``cos q < 0`` the child's x axis points *into* the
    ellipse, and it flips by π where ``cos q`` changes sign.
``"radial"``
    the same angle with ``atan2``: the child's x axis points from the centre to the child
    origin. This is what eq. (17) computes — the polar angle of the scaled point.
``"normal"`` (default)
    the child's x axis along the ellipse's outward normal, which is what the paper's text asks
    for ("the child's direction coincides with the curve's normal"); angle
    ``atan2(a sin q, b cos q)``.

The three agree only at the vertices (``sin q cos q = 0``) or on a circle (``a = b``).
"""

from __future__ import annotations

import numpy as np

from .. import _checks, lie
from .base import Joint, axis_hat, check_q, length, real_array

__all__ = [
    "HingeJoint",
    "CircleJoint",
    "EllipseJoint",
    "ELLIPSE_ORIENTATIONS",
    "hinge",
    "circle",
    "ellipse",
    "scaled_point_angle",
    "scaled_point_angle_as_printed",
    "ellipse_normal_angle",
]

#: The accepted values of ``EllipseJoint(orientation=...)``.
ELLIPSE_ORIENTATIONS = ("as_printed", "radial", "normal")

_Z = 2


def scaled_point_angle(theta, a, b) -> np.ndarray:
    """Eq. (17) with ``atan2``: the polar angle θ′ of the scaled point ``(a cos θ, b sin θ)``.

    Parameters
    ----------
    theta : array_like, shape (...)
        Angle on the unit circle, radians.
    a, b : float
        Scale factors (semi-axes) along x and y, positive.

    Returns
    -------
    ndarray, shape (...)
        θ′ in (-π, π], in the same quadrant as the scaled point.

    Raises
    ------
    WristlibError
        If ``theta`` is not numbers, or ``a`` or ``b`` is not a single positive finite number.

    Examples
    --------
    >>> import numpy as np
    >>> round(float(np.degrees(scaled_point_angle(np.radians(45), 2.0, 1.0))), 4)
    26.5651
    >>> round(float(np.degrees(scaled_point_angle(np.radians(135), 2.0, 1.0))), 4)
    153.4349
    """
    return _scaled_point_angle(*_angle_arguments(theta, a, b))


def _angle_arguments(theta, a, b) -> tuple[np.ndarray, float, float]:
    """The checked arguments of the angle functions of eq. (17).

    A zero or negative semi-axis gives an angle all the same (atan2(b sin θ, 0) = ±π/2, a
    negative ``a`` mirrors the quadrant), which no ellipse has: refused rather than returned.
    """
    return real_array(theta, "theta", "angles in radians"), length(a, "a"), length(b, "b")


# The unchecked forms, for the joints, whose semi-axes were checked when they were built and
# which evaluate these inside solver loops.


def _scaled_point_angle(t: np.ndarray, a: float, b: float) -> np.ndarray:
    return np.arctan2(b * np.sin(t), a * np.cos(t))


def _scaled_point_angle_as_printed(t: np.ndarray, a: float, b: float) -> np.ndarray:
    with np.errstate(divide="ignore"):  # cos θ = 0 exactly gives ±inf, and atan(±inf) = ±π/2
        return np.arctan(np.divide(b * np.sin(t), a * np.cos(t)))


def scaled_point_angle_as_printed(theta, a, b) -> np.ndarray:
    """Eq. (17) as printed: ``θ′ = atan(b sin θ / (a cos θ))``, in [-π/2, π/2].

    Differs from :func:`scaled_point_angle` by π wherever ``cos θ < 0`` (the left half of the
    ellipse) and jumps by π where ``cos θ`` changes sign.

    Parameters
    ----------
    theta : array_like, shape (...)
    a, b : float
        Positive semi-axes.

    Returns
    -------
    ndarray, shape (...)

    Raises
    ------
    WristlibError
        As :func:`scaled_point_angle`.
    """
    return _scaled_point_angle_as_printed(*_angle_arguments(theta, a, b))


def ellipse_normal_angle(theta, a, b) -> np.ndarray:
    """Eq. (16): the angle of the ellipse's outward normal at ``(a cos θ, b sin θ)``.

    ``atan2(a sin θ, b cos θ)``. The normal is the gradient of ``x²/a² + y²/b²``, proportional
    to ``(cos θ / a, sin θ / b)``, i.e. eq. (16)'s ``(M⁻¹)ᵀ`` applied to the circle's normal with
    the invertible 2x2 block of ``M`` (normalised after the map, not before).

    Parameters
    ----------
    theta : array_like, shape (...)
    a, b : float
        Positive semi-axes.

    Returns
    -------
    ndarray, shape (...)

    Raises
    ------
    WristlibError
        As :func:`scaled_point_angle`.

    Examples
    --------
    >>> import numpy as np
    >>> round(float(np.degrees(ellipse_normal_angle(np.radians(45), 2.0, 1.0))), 4)
    63.4349
    """
    theta, a, b = _angle_arguments(theta, a, b)
    return _scaled_point_angle(theta, b, a)  # the scaled point's angle, a and b exchanged


def _angle_rate(t: np.ndarray, a: float, b: float) -> np.ndarray:
    """``d/dθ atan2(b sin θ, a cos θ) = ab / (a² cos² θ + b² sin² θ)`` (also for atan's form)."""
    return a * b / ((a * np.cos(t)) ** 2 + (b * np.sin(t)) ** 2)


def _planar(angle, rate, p, dp):
    """``R = Rz(angle)`` and the derivatives for a one-variable joint; shapes (..., 1)."""
    R = lie._exp_so3_axis(_Z, angle)
    dR = (axis_hat(_Z) @ R * rate[..., None, None])[..., None, :, :]
    return R, p, dR, dp[..., None, :]


# The kernels of eqs. (13)-(18): ``t`` (...) the checked joint variable; they return ``R``,
# ``p``, ``∂R/∂q`` (..., 1, 3, 3) and ``∂p/∂q`` (..., 1, 3), which the joint classes use.


def _hinge(t):
    p = np.zeros(t.shape + (3,))
    return _planar(t, np.ones_like(t), p, p)


def _on_ellipse(t, a: float, b: float):
    """``p = (a cos t, b sin t, 0)`` (eq. 15 with eq. 14's circle) and ``∂p/∂t``."""
    c, s, z = np.cos(t), np.sin(t), np.zeros_like(t)
    return np.stack([a * c, b * s, z], axis=-1), np.stack([-a * s, b * c, z], axis=-1)


def _circle(t, radius: float):
    return _planar(t, np.ones_like(t), *_on_ellipse(t, radius, radius))


def _ellipse_angle(t, a: float, b: float, orientation: str):
    """The child's angle ψ(q) about z and its rate dψ/dq, for each ``orientation``."""
    if orientation == "normal":  # the radial angle with a and b exchanged, and so its rate
        a, b = b, a
    angle = _scaled_point_angle_as_printed if orientation == "as_printed" else _scaled_point_angle
    return angle(t, a, b), _angle_rate(t, a, b)


def _ellipse(t, a: float, b: float, orientation: str):
    return _planar(*_ellipse_angle(t, a, b, orientation), *_on_ellipse(t, a, b))


def hinge(q) -> np.ndarray:
    """The hinge of eq. (13) with its joint variable: ``[[e^{ω̂ q}, 0], [0, 1]]``, ω = e_z.

    The paper prints ``e^{ω̂}``, without ``q`` (erratum 4); this is the joint it means, before
    the initial pose ``G0`` of eq. (19) (:class:`HingeJoint` applies it).

    Parameters
    ----------
    q : array_like, shape (..., 1) or a single number
        Joint angle(s), radians.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> hinge(np.pi / 2).round(12) + 0.0
    array([[ 0., -1.,  0.,  0.],
           [ 1.,  0.,  0.,  0.],
           [ 0.,  0.,  1.,  0.],
           [ 0.,  0.,  0.,  1.]])
    """
    return lie._se3(*_hinge(check_q(q, 1, "the hinge")[..., 0])[:2])


def circle(q, radius) -> np.ndarray:
    """The circle joint of eq. (14): ``[[e^{ω̂ q}, r (cos q, sin q, 0)], [0, 1]]``, ω = e_z.

    With the joint variable in the exponent (erratum 4), before ``G0``.

    Parameters
    ----------
    q : array_like, shape (..., 1) or a single number
        Joint angle(s), radians.
    radius : float
        Radius in metres, > 0.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> circle(np.pi / 2, 0.05)[:3, 3].round(12) + 0.0
    array([0.  , 0.05, 0.  ])
    """
    t = check_q(q, 1, "the circle joint")[..., 0]
    return lie._se3(*_circle(t, length(radius, "radius"))[:2])


def ellipse(q, a, b, orientation: str = "normal") -> np.ndarray:
    """The ellipse joint of eqs. (15)–(18): ``[[Rz(ψ(q)), (a cos q, b sin q, 0)], [0, 1]]``.

    The translation is eq. (15) with eq. (14)'s ``p^circle`` and ``r = 1`` (eq. (18) prints
    its sine and cosine swapped, erratum 8); the angle ψ is chosen by ``orientation``: the
    normal's angle (eq. 16, default), the scaled point's angle with atan2 (eq. 17) or eq. (18)
    as printed, with atan. Before ``G0``.

    Parameters
    ----------
    q : array_like, shape (..., 1) or a single number
        Eccentric parameter(s), radians.
    a, b : float
        Semi-axes along x and y, metres, > 0.
    orientation : {"normal", "radial", "as_printed"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> G = ellipse(np.pi / 4, 0.11, 0.0773)
    >>> G[:3, 3].round(4)
    array([0.0778, 0.0547, 0.    ])
    >>> round(float(np.degrees(np.arctan2(G[1, 0], G[0, 0]))), 2)  # the normal's angle
    54.9
    """
    t = check_q(q, 1, "the ellipse joint")[..., 0]
    orientation = _checks.choice(orientation, "orientation", ELLIPSE_ORIENTATIONS)
    return lie._se3(*_ellipse(t, length(a, "a"), length(b, "b"), orientation)[:2])


class _PlanarJoint(Joint):
    """The joints of eqs. (13)–(18): one variable, the child's direction its x axis."""

    dof = 1
    child_axis_index = 0


class HingeJoint(_PlanarJoint):
    """The hinge of eq. (13): ``G = [[e^{ω̂ q}, 0], [0, 1]]`` with ``ω = (0, 0, 1)``.

    Parameters
    ----------
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19).
    """

    def _local(self, q):
        return _hinge(q[..., 0])


class CircleJoint(_PlanarJoint):
    """The circle joint of eq. (14): ``[[e^{ω̂ q}, r (cos q, sin q, 0)], [0, 1]]``.

    The child moves on the circle of radius ``r`` about the origin in the xy plane; its x axis
    is the circle's outward normal.

    Parameters
    ----------
    radius : float
        Radius in metres, > 0.
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19).
    """

    def __init__(self, radius, G0=None):
        super().__init__(G0)
        self.radius = length(radius, "radius")

    def _params(self):
        return f"radius={self.radius!r}"

    def _local(self, q):
        return _circle(q[..., 0], self.radius)

    def _normal_local(self, q):
        return _on_ellipse(q[..., 0], 1.0, 1.0)[0]


class EllipseJoint(_PlanarJoint):
    """The ellipse joint of eqs. (15)–(18), with translation ``M p^circle = (a cos q, b sin q, 0)``.

    The translation is eq. (15) with eq. (14)'s ``p^circle`` (eq. (18) prints its sine and
    cosine swapped) and ``r = 1``, so ``a`` and ``b`` are the semi-axes themselves. The rotation
    is ``Rz(ψ(q))`` with ψ chosen by ``orientation`` (see the module docstring).

    Parameters
    ----------
    a, b : float
        Semi-axes along x and y, metres, > 0.
    orientation : {"normal", "radial", "as_printed"}
        Which direction the child's x axis takes.
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19).
    """

    def __init__(self, a, b, orientation: str = "normal", G0=None):
        super().__init__(G0)
        self.a, self.b = length(a, "a"), length(b, "b")
        self.orientation = _checks.choice(orientation, "orientation", ELLIPSE_ORIENTATIONS)

    def _params(self):
        return f"a={self.a!r}, b={self.b!r}, orientation={self.orientation!r}"

    def angle(self, q) -> np.ndarray:
        """The rotation angle ψ(q) of the child about z, shape (...)."""
        return _ellipse_angle(self._q(q)[..., 0], self.a, self.b, self.orientation)[0]

    def _local(self, q):
        return _ellipse(q[..., 0], self.a, self.b, self.orientation)

    def _normal_local(self, q):
        n = _on_ellipse(q[..., 0], 1.0 / self.a, 1.0 / self.b)[0]  # the gradient's direction
        return n / np.linalg.norm(n, axis=-1, keepdims=True)
