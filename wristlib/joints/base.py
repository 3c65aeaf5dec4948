"""The joint as a map from joint variables to SE(3): the common part of eqs. (13)–(23), (29).

Every joint of Section 4.1 is ``G(q) = G0 G_local(q)`` (eq. 19), where ``G_local`` is the
homogeneous matrix of eq. (9) built from a rotation ``R(q)`` (the child link's direction) and a
translation ``p(q)`` (the child link's position on the joint's curve or surface). A subclass
says how ``R``, ``p`` and their partial derivatives depend on ``q``; this base class turns them
into ``G``, its analytic derivative ``dG`` and the joint Jacobian ``S`` of eq. (29).
"""

from __future__ import annotations

import numpy as np

from wristlib import lie

from .. import _checks
from .._checks import real_array
from ..errors import WristlibError

__all__ = ["Joint"]


def length(value, name: str, *, zero: bool = False) -> float:
    """``value`` as one finite length in metres, ``> 0`` (``>= 0`` with ``zero``)."""
    return _checks.positive(value, name, "a length in metres; a NaN one comes from a failed fit",
                            zero=zero)


#: ``ê_x, ê_y, ê_z``, the skew matrices of eq. (11) of the coordinate axes.
_AXIS_HATS = lie._hat(np.eye(3))
_AXIS_HATS.flags.writeable = False


def axis_hat(axis: int) -> np.ndarray:
    """The skew matrix ``ê_axis`` of eq. (11); ``d/dq e^{ê q} = ê e^{ê q} = e^{ê q} ê``."""
    return _AXIS_HATS[axis]


def check_q(q, dof: int, owner: str) -> np.ndarray:
    """``q`` as a finite float array of shape (..., dof); a scalar becomes shape (1,) for dof 1.

    ``owner`` names the joint in the messages.
    """
    a = real_array(q, "q", f"joint variables in radians, shape (..., {dof})")
    if a.ndim == 0 and dof == 1:
        a = a[None]
    if a.ndim == 0 or a.shape[-1] != dof:
        hint = (f" For {a.shape[-1]} values of a one-variable joint, pass q[..., None] (shape "
                f"{a.shape + (1,)})." if dof == 1 else "")
        raise WristlibError(f"q must have shape (..., {dof}), one column per joint variable: "
                            f"{owner} has {dof} joint variables; got shape {a.shape}.{hint}")
    return _checks.shaped(a, (dof,), "q", "joint variables in radians")


class Joint:
    """A joint ``G(q) = G0 G_local(q) ∈ SE(3)`` with ``dof`` joint variables, eq. (19).

    Subclasses implement :meth:`_local`. All methods are vectorised: ``q`` has shape
    ``(..., dof)``; a one-degree-of-freedom joint also accepts a scalar ``q``, which drops the
    leading axes of the result (``HingeJoint().G(0.3)`` is a single 4x4 matrix).

    Parameters
    ----------
    G0 : array_like, shape (4, 4), optional
        The initial pose of eq. (19): where the joint's centre sits and how it is turned in the
        parent link's frame. Default: the identity.

    Attributes
    ----------
    dof : int
        Number of joint variables.
    child_axis_index : int
        The column of ``R`` that is the child link's direction: 0 (x) for the planar joints of
        eqs. (13)–(18), whose rotation is about z; 2 (z) for the spatial joints, whose child sits
        on the z axis at rest.
    """

    dof: int = 0
    child_axis_index: int = 2

    def __init__(self, G0=None):
        G0 = np.eye(4) if G0 is None else np.array(_checks.shaped(
            G0, (4, 4), "G0", "one 4x4 SE(3) matrix, the initial pose of eq. 19", leading=0))
        self._G0_inv = lie._inv_se3(lie._checked_pose(G0, name="G0"))
        G0.flags.writeable = False
        self._G0 = G0

    @property
    def G0(self) -> np.ndarray:
        """The initial pose of eq. (19), shape (4, 4) (read-only)."""
        return self._G0

    # ---------------------------------------------------------------------------------------
    # what a subclass provides

    def _local(self, q: np.ndarray):
        """``R (..., 3, 3)``, ``p (..., 3)``, ``dR (..., dof, 3, 3)``, ``dp (..., dof, 3)``."""
        raise NotImplementedError(f"{type(self).__name__} does not define _local(q): Joint is "
                                  f"the base class of the joints, not a joint. Use HingeJoint, "
                                  f"EllipsoidJoint, ... or subclass it.")

    def _normal_local(self, q: np.ndarray) -> np.ndarray:
        """Unit outward normal of the joint's curve or surface at ``p(q)``, before ``G0``."""
        raise WristlibError(f"{type(self).__name__} moves its child on no curve or surface, so it "
                            f"has no surface normal.")

    # ---------------------------------------------------------------------------------------
    # input

    def _q(self, q) -> np.ndarray:
        """``q`` as a float array of shape (..., dof); a scalar becomes shape (1,)."""
        return check_q(q, self.dof, type(self).__name__)

    # ---------------------------------------------------------------------------------------
    # the joint

    def G(self, q) -> np.ndarray:
        """The joint's pose ``G(q) = G0 G_local(q)``, eq. (19).

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., 4, 4)

        Examples
        --------
        A hinge whose initial pose ``G0`` puts it 0.2 m along x:

        >>> import numpy as np
        >>> from wristlib.joints import HingeJoint
        >>> G0 = np.eye(4); G0[0, 3] = 0.2
        >>> HingeJoint(G0=G0).G(np.pi / 2).round(12) + 0.0
        array([[ 0. , -1. ,  0. ,  0.2],
               [ 1. ,  0. ,  0. ,  0. ],
               [ 0. ,  0. ,  1. ,  0. ],
               [ 0. ,  0. ,  0. ,  1. ]])
        """
        R, p, _, _ = self._local(self._q(q))
        return self._G0 @ lie._se3(R, p)

    def dG(self, q) -> np.ndarray:
        """The partial derivatives ``∂G/∂q_k`` (analytic), the terms of eq. (27).

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., dof, 4, 4)
            ``dG[..., k, :, :] = G0 [[∂R/∂q_k, ∂p/∂q_k], [0, 0]]``.
        """
        _, _, dR, dp = self._local(self._q(q))
        D = lie._se3(dR, dp)
        D[..., 3, 3] = 0.0  # the last row of G is constant
        return self._G0 @ D

    def S(self, q) -> np.ndarray:
        """The joint Jacobian of eq. (29), as columns: ``S[:, k] = (G⁻¹ ∂G/∂q_k)^∨``.

        The twist is in the child's frame and ordered (ω, v) as in eq. (24):
        ``G⁻¹ ∂G/∂q_k = [[Rᵀ ∂R/∂q_k, Rᵀ ∂p/∂q_k], [0, 0]]``, and ``G0`` cancels. The paper
        prints a transpose around the bracket of eq. (29); the joint's twist is ``u = S q̇``
        (eq. 28) only with the vees as columns, which is what is returned.

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., 6, dof)

        Examples
        --------
        The circle joint turns its child about z and moves it along the child's y axis, at
        ``r`` metres per radian:

        >>> from wristlib.joints import CircleJoint
        >>> CircleJoint(0.1).S([0.4]).round(12) + 0.0
        array([[0. ],
               [0. ],
               [1. ],
               [0. ],
               [0.1],
               [0. ]])
        """
        R, _, dR, dp = self._local(self._q(q))
        Rt = np.swapaxes(R, -1, -2)[..., None, :, :]  # broadcast over the dof axis
        # Rᵀ ∂R is in so(3) because RᵀR = I (skew to rounding): its vee is ω, (..., dof, 3)
        omega = lie._vee(Rt @ dR)
        v = (Rt @ dp[..., None])[..., 0]
        return np.swapaxes(np.concatenate([omega, v], axis=-1), -1, -2)

    def position(self, q) -> np.ndarray:
        """The child origin, the translation of ``G(q)``, in the parent's frame.

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return self.G(q)[..., :3, 3]

    def _position_and_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``p(q)`` (..., 3) and ``∂p/∂q`` (..., 3, dof) from one ``_local``, ``q`` unchecked.

        The translations of ``G`` and ``∂G/∂q_k``: ``p = R0 p_local + t0`` and
        ``∂p/∂q_k = R0 ∂p_local/∂q_k`` with ``G0 = (R0, t0)``; the kernel of the IK's steps.
        """
        _, p, _, dp = self._local(q)
        rotation = self._G0[:3, :3]
        return p @ rotation.T + self._G0[:3, 3], np.swapaxes(dp @ rotation.T, -1, -2)

    def rotation(self, q) -> np.ndarray:
        """The child's orientation, the rotation block of ``G(q)``, shape (..., 3, 3)."""
        return self.G(q)[..., :3, :3]

    def child_axis(self, q) -> np.ndarray:
        """The child link's direction: column ``child_axis_index`` of ``G(q)``'s rotation.

        Returns
        -------
        ndarray, shape (..., 3)
            A unit vector in the parent's frame.
        """
        return self.rotation(q)[..., :, self.child_axis_index]

    def surface_normal(self, q) -> np.ndarray:
        """Unit outward normal of the joint's curve or surface at the child origin.

        In the parent's frame (turned by ``G0``); for a planar joint it lies in the plane of
        the curve.

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return self._normal_local(self._q(q)) @ self._G0[:3, :3].T

    def normal_deviation(self, q) -> np.ndarray:
        """Angle (radians) between :meth:`child_axis` and :meth:`surface_normal`, shape (...)."""
        axis, normal = self.child_axis(q), self.surface_normal(q)
        # atan2 is accurate near 0, where arccos of the dot product is not
        return np.arctan2(np.linalg.norm(np.cross(axis, normal), axis=-1),
                          np.sum(axis * normal, axis=-1))

    def axis_deviations(self, q) -> np.ndarray:
        """Angles (radians) of the child's six signed body axes from :meth:`surface_normal`.

        A convention is judged by the axis it points along the normal (:meth:`normal_deviation`);
        these angles ask the fairer question of a printed formula that names no axis: could
        *any* axis of its child frame, ``±x``, ``±y`` or ``±z``, have been meant?

        Parameters
        ----------
        q : array_like, shape (..., dof)

        Returns
        -------
        ndarray, shape (..., 6)
            Columns ``+x, −x, +y, −y, +z, −z``.
        """
        # the normal along each body axis, shape (..., 3)
        cosines = np.einsum("...ij,...i->...j", self.rotation(q), self.surface_normal(q))
        signed = np.stack([cosines, -cosines], axis=-1).reshape(cosines.shape[:-1] + (6,))
        return np.arccos(np.clip(signed, -1.0, 1.0))

    def __repr__(self) -> str:
        parts = [self._params(), "" if np.array_equal(self._G0, np.eye(4)) else "G0=..."]
        return f"{type(self).__name__}({', '.join(part for part in parts if part)})"

    def _params(self) -> str:
        return ""
