"""A child frame from a direction and a tangent, with its derivatives (for eq. (23*)).

The ``"radial"`` and ``"normal"`` ellipsoid joints need a rotation whose z axis is a given
direction ``n(q)`` (the radius or the surface normal). Its x axis is the part of a tangent
``t(q)`` orthogonal to ``n`` and its y axis completes the right-handed frame:

    e3 = n / |n|,   e1 = (t - (t·e3) e3) / |...|,   e2 = e3 × e1,   R = [e1 e2 e3].

On a sphere with ``n = u`` and ``t = ∂u/∂θ`` this is exactly ``Rz(φ) Ry(θ)``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["frame_from_axis"]


_NEXT, _AFTER = [1, 2, 0], [2, 0, 1]


def _dot(x, y):
    return np.sum(x * y, axis=-1, keepdims=True)


def _cross(x, y):
    """``x × y`` along the last axis, broadcasting (cheaper than ``np.cross`` on small arrays)."""
    return x[..., _NEXT] * y[..., _AFTER] - x[..., _AFTER] * y[..., _NEXT]


def _unit_and_rate(v, dv):
    """``v/|v|`` and its derivatives; ``v`` (..., 3), ``dv`` (..., k, 3) → (..., 3), (..., k, 3)."""
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    e = v / length
    e_k = e[..., None, :]
    de = (dv - e_k * _dot(e_k, dv)) / length[..., None, :]
    return e, de


def frame_from_axis(n, dn, t, dt):
    """The frame ``[e1 e2 e3]`` with ``e3 ∥ n`` and ``e1`` in the plane of ``n`` and ``t``.

    Parameters
    ----------
    n : ndarray, shape (..., 3)
        The direction of the frame's z axis (any non-zero length).
    dn : ndarray, shape (..., k, 3)
        Its partial derivatives with respect to the ``k`` joint variables.
    t : ndarray, shape (..., 3)
        A vector never parallel to ``n``; the x axis is its component orthogonal to ``n``.
    dt : ndarray, shape (..., k, 3)

    Returns
    -------
    R : ndarray, shape (..., 3, 3)
    dR : ndarray, shape (..., k, 3, 3)
    """
    e3, de3 = _unit_and_rate(n, dn)
    e3_k = e3[..., None, :]
    t_k = t[..., None, :]
    w = t - e3 * _dot(t, e3)
    dw = dt - e3_k * (_dot(dt, e3_k) + _dot(t_k, de3)) - de3 * _dot(t, e3)[..., None, :]
    e1, de1 = _unit_and_rate(w, dw)
    e2 = _cross(e3, e1)
    de2 = _cross(de3, e1[..., None, :]) + _cross(e3_k, de1)
    return np.stack([e1, e2, e3], axis=-1), np.stack([de1, de2, de3], axis=-1)
