"""The ellipsoid joint of Simbody, OpenSim (`EllipsoidJoint`), Pinocchio (`JointModelEllipsoid`).

Three rotation variables, a body-fixed x-y-z sequence ``R = Rx(q1) Ry(q2) Rz(q3)``, and the
child origin ``p = M R e_z`` with ``M = diag(radii)``: the child's z axis points where the
*unscaled* unit-sphere point lies, and the translation is that point scaled — the ``"sphere"``
convention of :class:`~wristlib.joints.EllipsoidJoint`, plus a spin ``q3`` about the child's
own z axis. The child's z axis is therefore not the ellipsoid's normal (except on the three
axes). ``tests/test_peers_joints.py`` checks the pose against OpenSim 4.6 and ``S(q)`` against
Pinocchio's local joint Jacobian, whose twists are ordered (v, ω) where wristlib's are (ω, v).
"""

from __future__ import annotations

import numpy as np

from .. import _checks, lie
from .base import Joint, axis_hat

__all__ = ["SimbodyEllipsoidJoint"]

_X, _Y, _Z = 0, 1, 2


class SimbodyEllipsoidJoint(Joint):
    """Simbody's ellipsoid mobilizer: ``R = Rx(q1) Ry(q2) Rz(q3)``, ``p = diag(radii) R e_z``.

    Parameters
    ----------
    radii : array_like, shape (3,)
        Semi-axes along x, y, z, metres, > 0.
    G0 : array_like, shape (4, 4), optional
        Initial pose, eq. (19) (OpenSim's parent offset frame).
    """

    dof = 3
    child_axis_index = _Z

    def __init__(self, radii, G0=None):
        super().__init__(G0)
        self.radii = _checks.lengths(radii, (3,), "radii").copy()
        self.radii.flags.writeable = False

    def _params(self):
        return f"radii={self.radii.tolist()!r}"

    def _local(self, q):
        Rx, Ry, Rz = (lie._exp_so3_axis(axis, q[..., axis]) for axis in (_X, _Y, _Z))
        R = Rx @ Ry @ Rz
        dR = np.stack([axis_hat(_X) @ R, Rx @ axis_hat(_Y) @ Ry @ Rz, R @ axis_hat(_Z)],
                      axis=-3)
        return R, self.radii * R[..., :, _Z], dR, self.radii * dR[..., :, _Z]  # p = M R e_z

    def _normal_local(self, q):
        n = self._local(q)[0][..., :, _Z] / self.radii
        return n / np.linalg.norm(n, axis=-1, keepdims=True)
