"""The two-axis wrist: two revolute axes, offset and not perpendicular, as a :class:`Joint`.

Biomechanics mostly models the wrist as a flexion–extension axis fixed in the forearm and a
radial–ulnar deviation axis carried by it (the second truth of :mod:`wristlib.synth`). With
``q = (α, β)`` the turns about the two axes,

    R(q) = R(a1, α) R(a2, β),
    p(q) = c1 + R(a1, α) [(c2 - c1) + R(a2, β) (m0 - c2)],

where the line ``(c1, a1)`` is the flexion axis, ``(c2, a2)`` the deviation axis at rest and
``m0`` the child's origin (the hand marker) at rest; the child is not turned at rest (``R(0) =
I``). Neither axis is assumed to meet or be perpendicular to the other. The partial
derivatives are analytic: ``∂R/∂α = â1 R``, ``∂R/∂β = R(a1, α) â2 R(a2, β)``,
``∂p/∂α = â1 (p - c1)``, ``∂p/∂β = R(a1, α) â2 R(a2, β) (m0 - c2)``, and the base class turns
them into ``dG`` and the ``S`` of eq. (29), so the IK of Section 5 runs on it unchanged.

The child's origin moves on the surface swept by the deviation circle as it turns about the
flexion axis; with intersecting axes that surface is a sphere, otherwise it is not a quadric.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie

from .. import _checks
from .base import Joint

__all__ = ["TwoAxisJoint"]


def _vector(value, name: str, unit: bool = False) -> np.ndarray:
    v = _checks.shaped(value, (3,), name, "three coordinates: a direction" if unit else
                       "three coordinates in metres", leading=0)
    _checks.require(not unit or np.linalg.norm(v) >= 1e-12,
                    f"{name} is the zero vector; an axis needs a direction.")
    return v / np.linalg.norm(v) if unit else v


def _turn(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(..., 3, 3) turns by ``angle`` about the unit ``axis``, Rodrigues' formula (eq. 12).

    ``I + sin θ â + (1 - cos θ) â²`` with one ``â`` for all the angles: the two-axis fit turns
    thousands of frames about each axis in every step of its closest-point solves, where
    :func:`wristlib.lie._exp_so3` of ``θ a``, which forms a hat and an outer product per
    angle, takes twice as long (measured on 4000 angles: 1.27 against 0.62 ms).
    """
    K = lie._hat(axis)
    angle = np.asarray(angle, float)[..., None, None]
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


class TwoAxisJoint(Joint):
    """Two revolute axes, the second carried by the first: ``q = (α, β)``.

    Parameters
    ----------
    flexion_axis_point, flexion_axis : (3,) array_like
        A point ``c1`` of the first (flexion–extension) axis and its direction ``a1``.
    deviation_axis_point, deviation_axis : (3,) array_like
        A point ``c2`` and direction ``a2`` of the second (deviation) axis at ``α = 0``.
    marker_rest : (3,) array_like
        The child's origin ``m0`` at ``q = 0`` (the hand marker), metres.
    G0 : (4, 4) array_like, optional
        Initial pose of eq. (19), applied on the left of the whole mechanism.

    Directions are normalised. Lengths in metres, angles in radians.
    """

    dof = 2
    child_axis_index = 0  # the child's x axis points along the hand at rest

    def __init__(self, flexion_axis_point, flexion_axis, deviation_axis_point, deviation_axis,
                 marker_rest, G0=None):
        super().__init__(G0)
        self.flexion_axis_point = _vector(flexion_axis_point, "flexion_axis_point")
        self.flexion_axis = _vector(flexion_axis, "flexion_axis", unit=True)
        self.deviation_axis_point = _vector(deviation_axis_point, "deviation_axis_point")
        self.deviation_axis = _vector(deviation_axis, "deviation_axis", unit=True)
        self.marker_rest = _vector(marker_rest, "marker_rest")
        lever = self.marker_rest - self.deviation_axis_point
        _checks.require(np.linalg.norm(np.cross(self.deviation_axis, lever)) >= 1e-9,
                        "marker_rest lies on the deviation axis: the child would not move when "
                        "the axis turns")
        for array in (self.flexion_axis_point, self.flexion_axis, self.deviation_axis_point,
                      self.deviation_axis, self.marker_rest):
            array.flags.writeable = False

    @property
    def offset(self) -> float:
        """Length of the common perpendicular of the two axes at rest, m (0 if they meet)."""
        n = np.cross(self.flexion_axis, self.deviation_axis)
        gap = self.deviation_axis_point - self.flexion_axis_point
        norm = np.linalg.norm(n)
        if norm < 1e-12:  # parallel axes: the distance between the lines
            return float(np.linalg.norm(np.cross(gap, self.flexion_axis)))
        return float(abs(gap @ n) / norm)

    @property
    def axes_angle(self) -> float:
        """The angle between the two axes at rest, radians (π/2 when perpendicular)."""
        return float(np.arccos(np.clip(self.flexion_axis @ self.deviation_axis, -1.0, 1.0)))

    def _local(self, q):
        c1, a1, c2, a2, m0 = (self.flexion_axis_point, self.flexion_axis,
                              self.deviation_axis_point, self.deviation_axis, self.marker_rest)
        R1, R2 = _turn(a1, q[..., 0]), _turn(a2, q[..., 1])
        K1, K2 = lie._hat(a1), lie._hat(a2)
        R = R1 @ R2
        arm = (R2 @ (m0 - c2)[:, None])[..., 0]  # the marker about the deviation axis
        p = c1 + (R1 @ ((c2 - c1) + arm)[..., None])[..., 0]
        dR = np.stack([K1 @ R, R1 @ K2 @ R2], axis=-3)
        dp = np.stack([(p - c1) @ K1.T, (R1 @ (K2 @ arm[..., None]))[..., 0]], axis=-2)
        return R, p, dR, dp

    def _normal_local(self, q):
        _, p, _, dp = self._local(q)
        n = np.cross(dp[..., 0, :], dp[..., 1, :])
        # Outward: away from the centre of the deviation circle, turned with the flexion.
        c1, a1, c2, a2 = (self.flexion_axis_point, self.flexion_axis,
                          self.deviation_axis_point, self.deviation_axis)
        foot = c2 + ((self.marker_rest - c2) @ a2) * a2
        centre = c1 + (_turn(a1, q[..., 0]) @ (foot - c1)[:, None])[..., 0]
        sign = np.sign(np.sum(n * (p - centre), axis=-1, keepdims=True))
        n = n * np.where(sign == 0, 1.0, sign)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def _params(self) -> str:
        return (f"offset={self.offset:.4g} m, axes_angle={np.degrees(self.axes_angle):.4g} deg, "
                f"marker_rest={np.round(self.marker_rest, 4).tolist()}")
