"""Two-degree-of-freedom joints: the sphere joints of eqs. (20)–(22), the ellipsoid joint (23).

Joint variables ``q = (θ, φ)`` are polar angles as in eq. (22): the child origin is
``p = M u(θ, φ)`` with ``u = (sin θ cos φ, sin θ sin φ, cos θ)`` and ``M = diag(radii)``
(``M = r I`` for the sphere). At ``q = 0`` every joint here has ``R = I`` and its child on the
positive z semi-axis, the child's z axis being its direction.

The wrist (Section 3.3): with the fitted radii ordered (along the forearm, flexion–extension,
abduction–adduction) — the paper's (11.0, 7.73, 6.14) cm with y flexion–extension and z
abduction–adduction — the hand at rest sits on the x semi-axis, ``q = (π/2, 0)``
(:data:`NEUTRAL_Q`). Flexion–extension φ sweeps the child along the y semi-axis (about -70° to
+60°) and the deviation ``δ = π/2 − θ`` (abduction–adduction, a few tens of degrees) along the
z semi-axis: ``u = (cos δ cos φ, cos δ sin φ, sin δ)``, the parametrisation of
``data/wrist_capture_truth.json`` (:func:`wrist_q`, :func:`wrist_angles`). The
parametrisation's poles θ = 0, π, where ∂p/∂φ = 0, lie at 90° of deviation, outside the
wrist's range — start iterative solvers from :data:`NEUTRAL_Q`, not from ``q = 0``.

Orientation conventions of :class:`EllipsoidJoint` (the child's z axis is "its axis"):

``"as_printed"``
    eq. (23) as printed, ``Rx(atan(b sin θ / a cos θ)) Rz(atan(b sin φ / a cos φ))`` with the
    same (a, b) = (radii[0], radii[1]) in both factors. Its z axis stays in the yz plane, so it
    is nowhere near the normal at the wrist's rest pose, and ``atan`` makes it jump by π at
    θ = π/2 — exactly the rest pose.
``"sphere"``
    the sphere joint's rotation kept and its translation scaled: ``R = Rz(φ) Ry(θ)`` (the
    consistent sphere of eq. (22*), whose z axis is ``u``), ``p = M u``. This is the convention
    of Simbody's, OpenSim's and Pinocchio's ellipsoid joints (see :mod:`.simbody`): the child's
    z axis points where the *unscaled* sphere point lies.
``"radial"``
    z axis from the centre to the child origin, ``p / |p|``. This is what eq. (17) computes,
    carried to 3-D.
``"normal"`` (default)
    z axis along the outward surface normal ``M⁻¹u / |M⁻¹u|`` — what the paper's text asks of a
    joint ("the child's direction coincides with the normal"), eq. (23*).

For ``"radial"`` and ``"normal"`` the x axis is the meridian tangent ``∂p/∂θ`` made orthogonal
to the z axis (:func:`.frames.frame_from_axis`); on a sphere all of the last three are
``Rz(φ) Ry(θ)``.
"""

from __future__ import annotations

import numpy as np

from .. import _checks, lie
from .base import Joint, axis_hat, check_q, length, real_array
from .frames import frame_from_axis
from .planar import _angle_rate, _scaled_point_angle_as_printed

__all__ = [
    "SphereJoint",
    "EllipsoidJoint",
    "sphere_rotation_as_printed",
    "sphere",
    "ellipsoid",
    "SPHERE_ORIENTATIONS",
    "ELLIPSOID_ORIENTATIONS",
    "NEUTRAL_Q",
    "polar_direction",
    "wrist_q",
    "wrist_angles",
]

#: Accepted values of ``SphereJoint(orientation=...)``.
SPHERE_ORIENTATIONS = ("radial", "as_printed")
#: Accepted values of ``EllipsoidJoint(orientation=...)``.
ELLIPSOID_ORIENTATIONS = ("normal", "radial", "sphere", "as_printed")
#: The wrist at rest, ``(θ, φ) = (π/2, 0)``: the child on the x semi-axis (see module docs).
NEUTRAL_Q = np.array([np.pi / 2, 0.0])
NEUTRAL_Q.flags.writeable = False

_X, _Y, _Z = 0, 1, 2


def polar_direction(q) -> np.ndarray:
    """The unit vector ``u(θ, φ) = (sin θ cos φ, sin θ sin φ, cos θ)`` of eq. (22).

    Parameters
    ----------
    q : array_like, shape (..., 2)
        ``(θ, φ)`` in radians; a NaN row gives a NaN direction.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    WristlibError
        If ``q`` is not numbers or its last axis is not of length 2.
    """
    return _polar(_polar_q(q, "q"))[0]


def _polar_q(q, name: str) -> np.ndarray:
    """``q`` as a float array of shape (..., 2): its last axis holds (θ, φ)."""
    return _checks.shaped(q, (2,), name, "polar angles (θ, φ) in radians, one pair per row",
                          nan=True)


def wrist_q(flexion, deviation) -> np.ndarray:
    """The joint variables ``(θ, φ) = (π/2 − deviation, flexion)`` of a wrist posture.

    Parameters
    ----------
    flexion, deviation : array_like, shape (...)
        Flexion–extension and abduction–adduction (radial–ulnar deviation) angles, radians,
        both zero at the neutral wrist.

    Returns
    -------
    ndarray, shape (..., 2)
    """
    f = real_array(flexion, "flexion", "angles in radians")
    d = real_array(deviation, "deviation", "angles in radians")
    _checks.broadcast(flexion=f.shape, deviation=d.shape)
    return np.stack(np.broadcast_arrays(np.pi / 2 - d, f), axis=-1)


def wrist_angles(q) -> tuple[np.ndarray, np.ndarray]:
    """``(flexion, deviation) = (φ, π/2 − θ)``, the inverse of :func:`wrist_q`.

    Parameters
    ----------
    q : array_like, shape (..., 2)

    Returns
    -------
    flexion, deviation : ndarray, shape (...)
    """
    q = _polar_q(q, "q")
    return q[..., 1], np.pi / 2 - q[..., 0]


def _polar(q):
    """``u``, ``∂u/∂(θ, φ)`` (..., 2, 3) and ``∂u_θ/∂(θ, φ)`` (..., 2, 3)."""
    th, ph = q[..., 0], q[..., 1]
    st, ct, sp, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
    z = np.zeros_like(th)
    u = np.stack([st * cp, st * sp, ct], axis=-1)
    u_t = np.stack([ct * cp, ct * sp, -st], axis=-1)
    u_p = np.stack([-st * sp, st * cp, z], axis=-1)
    u_tp = np.stack([-ct * sp, ct * cp, z], axis=-1)
    du = np.stack([u_t, u_p], axis=-2)
    du_t = np.stack([-u, u_tp], axis=-2)
    return u, du, du_t


# The kernels of eqs. (20)-(23): ``q`` (..., 2) is checked; a rotation kernel returns ``R`` and
# ``∂R/∂(θ, φ)`` (..., 2, 3, 3), a joint kernel ``R``, ``p``, ``dR`` and ``dp`` (..., 2, 3).


def _sphere_rotation(q):
    """``R = Rz(φ) Ry(θ)`` (z axis = u) and its derivatives, the rotation of eq. (22*)."""
    Rz, Ry = lie._exp_so3_axis(_Z, q[..., 1]), lie._exp_so3_axis(_Y, q[..., 0])
    R = Rz @ Ry
    return R, np.stack([Rz @ axis_hat(_Y) @ Ry, axis_hat(_Z) @ R], axis=-3)


def _x_then_z(alpha, alpha_rate, beta, beta_rate):
    """``R = Rx(α) Rz(β)`` and ``∂R/∂(θ, φ)`` for ``α(θ)``, ``β(φ)``: eqs. (20), (23) as printed.

    The rates ``dα/dθ`` and ``dβ/dφ`` are arrays of the angles' shape, or 1.
    """
    A, B = lie._exp_so3_axis(_X, alpha), lie._exp_so3_axis(_Z, beta)
    dA = axis_hat(_X) @ A * np.asarray(alpha_rate)[..., None, None]
    dB = B @ axis_hat(_Z) * np.asarray(beta_rate)[..., None, None]
    return A @ B, np.stack([dA @ B, A @ dB], axis=-3)


def _sphere_rotation_as_printed(q):
    """``R = e^{ω̂1 θ} e^{ω̂2 φ} = Rx(θ) Rz(φ)`` of eq. (20) and its derivatives."""
    return _x_then_z(q[..., 0], 1.0, q[..., 1], 1.0)


def _sphere(q, radius: float, orientation: str):
    u, du, _ = _polar(q)
    rotation = _sphere_rotation_as_printed if orientation == "as_printed" else _sphere_rotation
    R, dR = rotation(q)
    return R, radius * u, dR, radius * du


def _ellipsoid_rotation_as_printed(q, a: float, b: float):
    """Eq. (23)'s rotation, literally: the same (a, b) and ``atan`` in both factors."""
    th, ph = q[..., 0], q[..., 1]
    return _x_then_z(_scaled_point_angle_as_printed(th, a, b), _angle_rate(th, a, b),
                     _scaled_point_angle_as_printed(ph, a, b), _angle_rate(ph, a, b))


def _ellipsoid(q, radii: np.ndarray, orientation: str):
    u, du, du_t = _polar(q)
    p, dp = radii * u, radii * du
    if orientation == "as_printed":
        R, dR = _ellipsoid_rotation_as_printed(q, radii[0], radii[1])
    elif orientation == "sphere":
        R, dR = _sphere_rotation(q)
    else:
        M = radii if orientation == "radial" else 1.0 / radii
        # z axis along M u; tangent t = ∂p/∂θ = M u_θ, whose derivatives are M ∂u_θ/∂(θ, φ)
        R, dR = frame_from_axis(M * u, M * du, radii * du[..., 0, :], radii * du_t)
    return R, p, dR, dp


def sphere_rotation_as_printed(q) -> np.ndarray:
    """Eq. (20): ``R(q) = e^{ω̂1 θ} e^{ω̂2 φ} = Rx(θ) Rz(φ)``, with ω1 = e_x, ω2 = e_z.

    The rotation of the sphere joints as printed; its axes do not follow eq. (22)'s
    ``p^sphere``, which uses another polar convention (erratum 9). The book's rotation is
    ``Rz(φ) Ry(θ)`` (``SphereJoint(orientation="radial")``).

    Parameters
    ----------
    q : array_like, shape (..., 2)
        ``(θ, φ)`` in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> R = sphere_rotation_as_printed([np.pi / 2, 0.0])
    >>> R[:, 2].round(12) + 0.0  # e_z turned a quarter turn about x
    array([ 0., -1.,  0.])
    """
    return _sphere_rotation_as_printed(check_q(q, 2, "the sphere joint"))[0]


def sphere(q, radius=0.0, orientation: str = "radial") -> np.ndarray:
    """The sphere joints of eqs. (21)–(22): ``[[R(q), r u(q)], [0, 1]]``, before ``G0``.

    ``radius = 0`` is eq. (21), a pure rotation; ``r > 0`` is eq. (22), the child origin at
    ``r u(θ, φ)``. The rotation is the book's ``Rz(φ) Ry(θ)`` (``"radial"``, eq. (22*), whose z
    axis is ``u``) or eq. (20) as printed (``"as_printed"``).

    Parameters
    ----------
    q : array_like, shape (..., 2)
        ``(θ, φ)`` in radians.
    radius : float
        Metres, >= 0.
    orientation : {"radial", "as_printed"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> G = sphere([np.pi / 2, 0.0], 0.05)
    >>> G[:3, 3].round(12) + 0.0, G[:3, 2].round(12) + 0.0
    (array([0.05, 0.  , 0.  ]), array([1., 0., 0.]))
    """
    q = check_q(q, 2, "the sphere joint")
    orientation = _checks.choice(orientation, "orientation", SPHERE_ORIENTATIONS)
    return lie._se3(*_sphere(q, length(radius, "radius", zero=True), orientation)[:2])


def ellipsoid(q, radii, orientation: str = "normal") -> np.ndarray:
    """The ellipsoid joint of eq. (23): ``[[R(q), M u(q)], [0, 1]]``, before ``G0``.

    The child origin is ``p = M u(θ, φ)``, ``M = diag(radii)``; the rotation is chosen by
    ``orientation``: z axis along the outward normal ``M⁻¹u`` (``"normal"``, eq. (23*), the
    default), along the radius ``M u`` (``"radial"``), the sphere's ``Rz(φ) Ry(θ)``
    (``"sphere"``) or eq. (23) as printed, ``Rx(atan(b sin θ / a cos θ)) Rz(atan(b sin φ /
    a cos φ))`` (``"as_printed"``, erratum 10). For the first two the x axis is the meridian
    tangent ``∂p/∂θ`` made orthogonal to the z axis.

    Parameters
    ----------
    q : array_like, shape (..., 2)
        ``(θ, φ)`` in radians.
    radii : array_like, shape (3,)
        Semi-axes along x, y, z, metres, > 0.
    orientation : {"normal", "radial", "sphere", "as_printed"}

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    The wrist at rest, ``q = (π/2, 0)``, with the paper's radii: the child on the x semi-axis,
    its z axis along the normal there.

    >>> import numpy as np
    >>> G = ellipsoid([np.pi / 2, 0.0], [0.110, 0.0773, 0.0614])
    >>> G[:3, 3].round(12) + 0.0, G[:3, 2].round(12) + 0.0
    (array([0.11, 0.  , 0.  ]), array([1., 0., 0.]))
    """
    q = check_q(q, 2, "the ellipsoid joint")
    orientation = _checks.choice(orientation, "orientation", ELLIPSOID_ORIENTATIONS)
    return lie._se3(*_ellipsoid(q, _checks.lengths(radii, (3,), "radii"), orientation)[:2])


class _PolarJoint(Joint):
    """Shared parts of the polar-parametrised joints: ``p = M u(q)`` and its inverse."""

    dof = 2
    child_axis_index = _Z
    radii: np.ndarray

    def q_from_position(self, points) -> np.ndarray:
        """The inverse parametrisation: ``q`` whose child origin is the point's scaled projection.

        For a point ``x`` (parent frame) the answer is the ``q`` with ``u(q) ∥ M⁻¹ G0⁻¹ x``: the
        surface point on the same ray through the centre *after* scaling to the unit sphere.
        For a point on the surface it is the exact inverse of :meth:`position`; off the surface
        it is a good starting guess for an inverse-kinematics solver (not the closest point).

        Parameters
        ----------
        points : array_like, shape (..., 3)

        Returns
        -------
        ndarray, shape (..., 2)
            ``(θ, φ)`` with θ ∈ [0, π], φ ∈ (-π, π].
        """
        # only a sphere joint can have zero radii: the one of eq. (21)
        _checks.require(np.all(self.radii > 0), "a zero-radius sphere joint (eq. 21) maps every q "
                        "to the centre; q cannot be recovered from a position.")
        x = _checks.points(points, "points")
        d = (x @ self._G0_inv[:3, :3].T + self._G0_inv[:3, 3]) / self.radii
        _checks.require(np.all(np.linalg.norm(d, axis=-1) >= 1e-12), "a point lies at the "
                        "joint's centre, where every direction is the same distance away; its q "
                        "is undefined.")
        # (θ, φ) with u(θ, φ) = d / |d|
        theta = np.arctan2(np.hypot(d[..., 0], d[..., 1]), d[..., 2])
        return np.stack([theta, np.arctan2(d[..., 1], d[..., 0])], axis=-1)

    def _normal_local(self, q):
        _checks.require(np.all(self.radii > 0), "a zero-radius sphere joint (eq. 21) keeps its "
                        "child at the centre: there is no surface, so no surface normal.")
        n = _polar(q)[0] / self.radii  # the gradient of |M⁻¹ x|², ∝ M⁻¹ u
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


class SphereJoint(_PolarJoint):
    """The sphere joints of eqs. (21) (``radius = 0``) and (22) (``radius = r``).

    Parameters
    ----------
    radius : float
        Radius in metres, ≥ 0. Zero is the zero-radius sphere joint of eq. (21): a pure
        rotation, the child origin fixed at the centre.
    orientation : {"radial", "as_printed"}
        ``"as_printed"``: the rotation of eqs. (20)–(22) as printed, ``Rx(θ) Rz(φ)``; its axes
        do not follow ``p^sphere``, which uses another polar convention. ``"radial"`` (default): the
        consistent rotation of eq. (22*), ``Rz(φ) Ry(θ)``, whose z axis is ``u`` — along the
        translation and along the sphere's normal.
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19).
    """

    def __init__(self, radius=0.0, orientation: str = "radial", G0=None):
        super().__init__(G0)
        self.radius = length(radius, "radius", zero=True)
        self.orientation = _checks.choice(orientation, "orientation", SPHERE_ORIENTATIONS)
        self.radii = np.full(3, self.radius)

    def _params(self):
        return f"radius={self.radius!r}, orientation={self.orientation!r}"

    def _local(self, q):
        return _sphere(q, self.radius, self.orientation)



class EllipsoidJoint(_PolarJoint):
    """The ellipsoid joint of eq. (23): the child origin on the ellipsoid ``p = M u(θ, φ)``.

    Parameters
    ----------
    radii : array_like, shape (3,)
        Semi-axes along the joint frame's x, y, z, metres, > 0 (any order of sizes).
    orientation : {"normal", "radial", "sphere", "as_printed"}
        The child frame's convention; see the module docstring. The position does not depend
        on it.
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19): the ellipsoid's centre and axes in the parent frame (for a fit,
        ``G0 = [[axes, center], [0, 1]]``).
    """

    def __init__(self, radii, orientation: str = "normal", G0=None):
        super().__init__(G0)
        self.radii = _checks.lengths(radii, (3,), "radii").copy()
        self.radii.flags.writeable = False
        self.orientation = _checks.choice(orientation, "orientation", ELLIPSOID_ORIENTATIONS)

    def _params(self):
        return f"radii={self.radii.tolist()!r}, orientation={self.orientation!r}"

    def _local(self, q):
        return _ellipsoid(q, self.radii, self.orientation)
