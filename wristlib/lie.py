"""Rigid motions: SO(3), SE(3), their Lie algebras and the maps between them.

The paper writes a link pose as ``T_i = T_{i-1} G_i`` (eq. 8) with ``T`` the 4x4 matrix of
eq. (9), builds rotations from the exponential map (eq. 10) of the skew matrix of eq. (11), and
evaluates it in closed form with Rodrigues' formula (eq. 12). Twists are ordered **(ω, v)** as
in eq. (24).

Every function is vectorised over leading axes: rotation vectors ``(..., 3)``, rotations
``(..., 3, 3)``, twists ``(..., 6)``, poses ``(..., 4, 4)``. Small angles and angles near π are
handled by formulas that do not cancel catastrophically (see the comments at each branch).
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .errors import WristlibError

__all__ = [
    "ROTATION_ATOL",
    "hat",
    "vee",
    "exp_so3",
    "exp_so3_series",
    "log_so3",
    "se3",
    "exp_se3",
    "log_se3",
    "twist_hat",
    "twist_vee",
    "inv_se3",
    "adjoint",
]

#: How far ``R^T R`` may be from the identity (largest entry) for ``R`` to count as a rotation.
#: Loose enough for rotations that went through a few float32 round trips or a CSV file, tight
#: enough to reject a scaled rotation such as the ``M R`` of the paper's §4.1.
ROTATION_ATOL = 1e-6

# Below this angle the closed forms with 1/θ³ (exp_se3) and 1/θ² (log_se3) lose digits to
# cancellation (relative error ~ 1e-16 / θ²); a Taylor series to θ⁶ is exact to < 3e-16 here.
_SMALL_ANGLE = 0.1

# The largest rotation-vector length the exponentials accept. ω̂² has entries ~‖ω‖², which
# overflow float64 above ~1.3e154; below this bound every product stays finite. (An angle this
# large has long lost every digit of its remainder mod 2π, but the result is still a rotation.)
_MAX_ANGLE = 1e150

# More terms than exp_so3_series will sum: the series has converged to double precision after
# about e·θ + 40 terms, so 10 000 covers every angle for which it does not overflow (θ < ~700)
# and refuses the counts that would only run for minutes.
_MAX_TERMS = 10_000


# --------------------------------------------------------------------------------------------
# input checks


def _tolerance(atol) -> float:
    """``atol`` as a finite float ≥ 0; NaN would switch every check it takes part in off."""
    return _checks.positive(atol, "atol", f"a tolerance; the default is {ROTATION_ATOL:g}",
                            zero=True)


def _norm(w: np.ndarray, name: str) -> np.ndarray:
    """``‖ω‖`` as shape (..., 1, 1), refused above :data:`_MAX_ANGLE`."""
    with np.errstate(over="ignore"):  # ‖ω‖ overflowing to inf is refused just below
        length = np.linalg.norm(w, axis=-1)[..., None, None]
    biggest = float(np.max(length, initial=0.0))  # an overflowed inf is refused too
    size = f"{biggest:.3g} rad" if np.isfinite(biggest) else "beyond the float64 range"
    _checks.require(biggest <= _MAX_ANGLE, f"{name} has a rotation angle ‖ω‖ of {size}; above "
                    f"{_MAX_ANGLE:.0e} rad the exponential's products overflow floating point. "
                    f"Reduce the angle mod 2π first (is it in the unit you meant?).")
    return length


def _rotation(R, name: str, atol) -> np.ndarray:
    """``R`` (..., 3, 3) checked as rotations to ``atol`` on every entry of ``RᵀR − I``."""
    return _checks.rotation(R, name, "a rotation matrix", atol=_tolerance(atol), rtol=0.0)


def _checked_pose(G, atol=ROTATION_ATOL, name: str = "G") -> np.ndarray:
    """``G`` (..., 4, 4) checked as homogeneous rigid transforms (eq. 9)."""
    G = _checks.shaped(G, (4, 4), name, "a 4x4 SE(3) matrix")
    atol = _tolerance(atol)
    bottom = np.max(np.abs(G[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0])), initial=0.0)
    _checks.require(bottom <= atol, f"{name} must have the last row [0, 0, 0, 1] of a rigid "
                    f"transform in SE(3) (eq. 9); got a row up to {bottom:.3g} away.")
    _rotation(G[..., :3, :3], f"the rotation block of {name} (a rigid transform, SE(3))", atol)
    return G


def _skew_part(W: np.ndarray, name: str, atol) -> np.ndarray:
    """Check that ``W`` (..., 3, 3) is skew-symmetric to ``atol`` relative to its size."""
    atol = _tolerance(atol)
    err = _relative(W + np.swapaxes(W, -1, -2), W)
    _checks.require(err <= atol, f"{name} is not skew-symmetric: max |W + W^T| relative to |W| "
                    f"is {err:.3g} (allowed {atol:g}). Only elements of so(3) have a vee.")
    return W


def _relative(part: np.ndarray, whole: np.ndarray) -> float:
    """``max |part| / (1 + max |whole|)`` per matrix of ``whole`` (..., m, m): the worst, or 0."""
    size = np.max(np.abs(part), axis=tuple(range(whole.ndim - 2, part.ndim)), initial=0.0)
    scale = 1.0 + np.max(np.abs(whole), axis=(-2, -1), initial=0.0)
    return float(np.max(size / scale, initial=0.0))


# --------------------------------------------------------------------------------------------
# so(3) <-> R^3


def hat(omega) -> np.ndarray:
    """The skew-symmetric matrix of a vector, eq. (11): ``hat(ω) @ v == ω × v``.

    Parameters
    ----------
    omega : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> hat([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    >>> hat([1.0, 2.0, 3.0]) @ [4.0, 5.0, 6.0]  # the cross product (1, 2, 3) × (4, 5, 6)
    array([-3.,  6., -3.])
    """
    return _hat(_checks.shaped(omega, (3,), "omega", "a 3-vector"))


def _hat(w: np.ndarray) -> np.ndarray:
    """The kernel of :func:`hat`: ``w`` (..., 3) is a checked float array."""
    out = np.zeros(w.shape[:-1] + (3, 3))
    out[..., 0, 1] = -w[..., 2]
    out[..., 0, 2] = w[..., 1]
    out[..., 1, 0] = w[..., 2]
    out[..., 1, 2] = -w[..., 0]
    out[..., 2, 0] = -w[..., 1]
    out[..., 2, 1] = w[..., 0]
    return out


def vee(Omega, *, atol: float = 1e-8) -> np.ndarray:
    """The inverse of the hat of eq. (11): the vector of a skew-symmetric matrix.

    Parameters
    ----------
    Omega : array_like, shape (..., 3, 3)
        Skew-symmetric to ``atol`` (relative to its largest entry).
    atol : float
        Tolerance of the skew-symmetry check.

    Returns
    -------
    ndarray, shape (..., 3)
        Taken from the skew part ``(Ω - Ωᵀ)/2``, so rounding in ``Ω`` averages out.
    """
    return _vee(_skew_part(_checks.shaped(Omega, (3, 3), "Omega", "a 3x3 skew matrix"), "Omega",
                           atol))


def _vee(W: np.ndarray) -> np.ndarray:
    """The kernel of :func:`vee`: the vector of the skew part of ``W`` (..., 3, 3), unchecked."""
    return 0.5 * np.stack([W[..., 2, 1] - W[..., 1, 2],
                           W[..., 0, 2] - W[..., 2, 0],
                           W[..., 1, 0] - W[..., 0, 1]], axis=-1)


# --------------------------------------------------------------------------------------------
# SO(3)


def _rotation_vector(x, theta, name: str, trailing: int = 3):
    """``x`` (..., trailing) checked, times the checked angles ``θ`` (...) when given, and
    the length ``‖ω‖`` (..., 1, 1) of its first three entries (see :func:`_norm`)."""
    x = _checks.shaped(x, (trailing,), name, "a rotation axis, rotation vector or twist")
    if theta is not None:
        t = _checks.shaped(theta, (), "theta", "angles in radians")
        _checks.broadcast(theta=t.shape, **{name: x.shape[:-1]})
        with np.errstate(over="ignore"):  # an overflow becomes inf, refused by _norm
            x = x * t[..., None]
    omega = name if trailing == 3 else f"the ω part of {name}"
    return x, _norm(x[..., :3], omega if theta is None else f"{omega} * theta")


def _sin_over(theta: np.ndarray) -> np.ndarray:
    """``sin θ / θ`` without a 0/0 at θ = 0 (``np.sinc`` is exact there and never cancels)."""
    return np.sinc(theta / np.pi)


def _one_minus_cos_over_sq(theta: np.ndarray) -> np.ndarray:
    """``(1 - cos θ) / θ²`` as ``½ (sin(θ/2) / (θ/2))²``: no cancellation for small θ."""
    return 0.5 * np.sinc(theta / (2.0 * np.pi)) ** 2


def exp_so3(omega, theta=None) -> np.ndarray:
    """Rodrigues' formula, eq. (12): the rotation ``e^{ω̂θ}`` in closed form.

    ``R = I + (sin‖ω‖/‖ω‖) ω̂ + ((1 - cos‖ω‖)/‖ω‖²) ω̂²`` for a rotation vector ``ω``
    (axis times angle). With ``theta`` the rotation vector is ``ω θ``, so a unit axis and an
    angle give ``e^{ω̂θ}`` of eq. (10).

    Parameters
    ----------
    omega : array_like, shape (..., 3)
        Rotation vector, or axis if ``theta`` is given. Any length from 0 to 1e150.
    theta : array_like, shape (...), optional
        Angle(s) in radians, broadcast against the leading axes of ``omega``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    WristlibError
        For NaN, infinite, complex or non-numeric input, or a rotation vector longer than
        1e150 (its square overflows).

    Examples
    --------
    A quarter turn about z takes x to y:

    >>> import numpy as np
    >>> R = exp_so3([0.0, 0.0, 1.0], np.pi / 2)
    >>> (R @ [1.0, 0.0, 0.0]).round(12) + 0.0
    array([0., 1., 0.])
    """
    return _exp_so3(*_rotation_vector(omega, theta, "omega"))


def _exp_so3(w: np.ndarray, t: np.ndarray | None = None) -> np.ndarray:
    """The kernel of :func:`exp_so3`: ``w`` (..., 3) checked; ``t`` its norm (..., 1, 1).

    ``ω̂² = ω ωᵀ − ‖ω‖² I`` is formed as an outer product, cheaper than the matrix product.
    """
    if t is None:
        t = np.linalg.norm(w, axis=-1)[..., None, None]
    b = _one_minus_cos_over_sq(t)
    return ((1.0 - b * t * t) * np.eye(3) + _sin_over(t) * _hat(w)
            + b * (w[..., :, None] * w[..., None, :]))


def _exp_so3_axis(axis: int, angle: np.ndarray) -> np.ndarray:
    """:func:`_exp_so3` for ``ω = e_axis`` and angles ``angle`` (...), shape (..., 3, 3).

    For a coordinate axis ``ê²`` is ``−1`` on the two other diagonal entries and zero
    elsewhere, so ``I + sin θ ê + (1 − cos θ) ê²`` has four entries besides the 1: ``cos θ``
    twice and ``±sin θ``. The joints turn about coordinate axes inside solver loops; there the
    general kernel, even unchecked, makes ``G`` and ``S`` 1.2–1.4 times slower (measured on the
    sphere, ellipse and as-printed ellipsoid joints at 1e5 joint values).
    """
    c, s = np.cos(angle), np.sin(angle)
    j, k = (axis + 1) % 3, (axis + 2) % 3  # the plane the rotation turns, in cyclic order
    R = np.zeros(angle.shape + (3, 3))
    R[..., axis, axis] = 1.0
    R[..., j, j] = R[..., k, k] = c
    R[..., k, j] = s
    R[..., j, k] = -s
    return R


def exp_so3_series(omega, terms: int, theta=None) -> np.ndarray:
    """The truncated exponential series of eq. (10): ``Σ_{k<terms} (ω̂θ)^k / k!``.

    For teaching and for checking Rodrigues' formula: the partial sum with ``terms`` terms
    (``terms=1`` is ``I``, ``terms=2`` is ``I + ω̂θ``, ...). It converges to :func:`exp_so3`
    for every ω in exact arithmetic, but slowly for large angles, in floating point only up to
    about 22 rad (see Raises), and it is never exactly orthonormal.

    Parameters
    ----------
    omega : array_like, shape (..., 3)
    terms : int
        Number of terms kept, 1 to 10 000 (double precision is reached after about
        ``e·‖ωθ‖ + 40`` terms).
    theta : array_like, shape (...), optional

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    WristlibError
        For a bad ``terms``, bad input as in :func:`exp_so3`, an angle so large (above
        about 700 rad) that the terms overflow before they shrink, or an angle and a number
        of terms for which rounding in the sum (about ε times the sum of the terms' largest
        entries, up to ``ε e^θ``) exceeds :data:`ROTATION_ATOL` of the result's largest
        entry: past about 22 rad for the converged series. The estimate is a bound, often 10 to
        40 times the actual rounding.

    Examples
    --------
    Two terms are ``I + ω̂θ``; twenty reach Rodrigues' formula to rounding for θ = 1:

    >>> import numpy as np
    >>> exp_so3_series([0.0, 0.0, 1.0], 2, 1.0)
    array([[ 1., -1.,  0.],
           [ 1.,  1.,  0.],
           [ 0.,  0.,  1.]])
    >>> bool(np.allclose(exp_so3_series([0.0, 0.0, 1.0], 20, 1.0),
    ...                  exp_so3([0.0, 0.0, 1.0], 1.0), atol=1e-15))
    True
    """
    terms = _checks.count(terms, "terms", "the number of series terms kept, 1 meaning just I; "
                          "double precision is reached after about e·θ + 40 terms, use exp_so3 "
                          "for the limit", minimum=1, maximum=_MAX_TERMS)
    w, length = _rotation_vector(omega, theta, "omega")
    W = _hat(w)
    term = np.broadcast_to(np.eye(3), W.shape).copy()
    total = term.copy()
    summed = np.ones_like(length)  # the sum of the terms' largest entries
    # θ^k / k! grows up to k ≈ θ, to about e^θ, before it shrinks: beyond θ ≈ 700 it overflows.
    # The overflow is reported once, below, instead of as a stream of RuntimeWarnings.
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(1, terms):
            term = term @ W / k  # (ω̂θ)^k / k! from the previous term, no factorial overflow
            total = total + term
            summed = summed + np.max(np.abs(term), axis=(-2, -1), keepdims=True)
    _checks.require(np.all(np.isfinite(total)), f"the series overflows for a rotation angle of "
                    f"{float(np.max(length, initial=0.0)):.3g} rad: its terms grow to about e^θ "
                    f"before they shrink. Use exp_so3, or reduce the angle mod 2π.")
    # Summing the terms rounds the result by about ε times the sum of their largest entries,
    # which reach θ^k / k!: up to ε e^θ, from θ ≈ 22 rad more than ROTATION_ATOL of the
    # rotation's entries (size ≤ 1), at 40 rad more than the entries themselves. Against exact
    # sums (in fractions about z, 2 500 angles and counts; to 80 digits about 160 random axes),
    # the results let through were within a tenth of ROTATION_ATOL of their largest entry.
    rounding = np.finfo(float).eps * summed / np.max(np.abs(total), axis=(-2, -1), keepdims=True)
    if np.any(rounding > ROTATION_ATOL):
        worst = np.unravel_index(np.argmax(rounding), rounding.shape)
        raise WristlibError(
            f"the series cannot be summed accurately in floating point for a rotation angle of "
            f"{float(length[worst]):.3g} rad with {terms} terms: its terms grow to about e^θ "
            f"before they shrink, and their rounding could leave an error of up to "
            f"about {float(rounding[worst]):.2g} relative to the result's largest entry (allowed "
            f"{ROTATION_ATOL:g}). Use exp_so3 (exact at every angle), reduce the angle mod 2π, "
            f"or keep fewer terms.")
    return total


def log_so3(R, *, atol: float = ROTATION_ATOL) -> np.ndarray:
    """The inverse of eq. (12): the rotation vector ``ω`` with ``exp_so3(ω) == R``.

    The angle ``‖ω‖`` lies in [0, π]. It is computed as ``atan2(sin θ, cos θ)`` from the skew
    and trace parts, which is accurate at every angle (``arccos`` of the trace is not, near 0
    and π). At exactly π both ``ω`` and ``-ω`` are answers; either is returned.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (orthonormal to ``atol``, det +1).
    atol : float
        Tolerance of the rotation check.

    Returns
    -------
    ndarray, shape (..., 3)
    """
    return _log_so3(_rotation(R, "R", atol))


def _log_so3(R: np.ndarray) -> np.ndarray:
    """The kernel of :func:`log_so3`: ``R`` (..., 3, 3) checked rotations."""
    s = _vee(R)  # sin θ · axis; and c = cos θ
    c = np.clip(0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    theta = np.arctan2(np.linalg.norm(s, axis=-1), c)  # ‖s‖ = sin θ

    # θ ≤ π/2: the axis comes from the skew part, ω = s θ / sin θ, with θ/sin θ → 1 at 0.
    small = s / _sin_over(np.where(c < 0, 0.0, theta))[..., None]  # guard the unused branch

    # θ > π/2: sin θ → 0 near π, so s no longer holds the axis accurately. The symmetric
    # part does: (R + Rᵀ)/2 - c I = (1 - c) a aᵀ with 1 - c ≥ 1. Its column with the largest
    # diagonal entry is (1 - c) a_j a, the best-conditioned multiple of the axis.
    B = 0.5 * (R + np.swapaxes(R, -1, -2)) - c[..., None, None] * np.eye(3)
    j = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
    col = np.take_along_axis(B, j[..., None, None], axis=-1)[..., 0]
    axis = col / np.linalg.norm(col, axis=-1, keepdims=True).clip(min=np.finfo(float).tiny)
    # The sign of the axis is that of s (sin θ > 0 for θ < π); at θ = π it is arbitrary.
    sign = np.where(np.sum(axis * s, axis=-1) < 0, -1.0, 1.0)
    large = axis * (sign * theta)[..., None]

    return np.where((c < 0)[..., None], large, small)


# --------------------------------------------------------------------------------------------
# se(3) <-> R^6, SE(3)


def se3(R, p, *, atol: float = ROTATION_ATOL) -> np.ndarray:
    """The homogeneous matrix of eq. (9): ``[[R, p], [0, 1]]``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotations (checked to ``atol``).
    p : array_like, shape (..., 3)
        Translations in metres. Leading axes of ``R`` and ``p`` broadcast.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> se3(np.eye(3), [0.1, 0.0, 0.0])
    array([[1. , 0. , 0. , 0.1],
           [0. , 1. , 0. , 0. ],
           [0. , 0. , 1. , 0. ],
           [0. , 0. , 0. , 1. ]])
    """
    R = _rotation(R, "R", atol)
    p = _checks.shaped(p, (3,), "p", "a translation vector")
    return _se3(R, p, _checks.broadcast(R=R.shape[:-2], p=p.shape[:-1]))


def _se3(R: np.ndarray, p: np.ndarray, lead: tuple[int, ...] | None = None) -> np.ndarray:
    """The kernel of :func:`se3`; ``lead`` the leading shape (default that of ``R``)."""
    G = np.zeros((R.shape[:-2] if lead is None else lead) + (4, 4))
    G[..., :3, :3] = R
    G[..., :3, 3] = p
    G[..., 3, 3] = 1.0
    return G


def twist_hat(xi) -> np.ndarray:
    """The 4x4 matrix of a twist, the right-hand side of eq. (24): ``[[ω̂, v], [0, 0]]``.

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        Twists ordered (ω, v).

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    x = _checks.shaped(xi, (6,), "xi", "a twist (ω, v)")
    out = _se3(_hat(x[..., :3]), x[..., 3:])
    out[..., 3, 3] = 0.0
    return out


def twist_vee(Xi, *, atol: float = 1e-8) -> np.ndarray:
    """The vee of eqs. (24) and (26): the twist (ω, v) of a 4x4 matrix ``[[ω̂, v], [0, 0]]``.

    Parameters
    ----------
    Xi : array_like, shape (..., 4, 4)
        Elements of se(3): skew top-left block, zero last row (both to ``atol``, relative).
    atol : float

    Returns
    -------
    ndarray, shape (..., 6)
    """
    X = _checks.shaped(Xi, (4, 4), "Xi", "a 4x4 se(3) matrix")
    atol = _tolerance(atol)
    row = _relative(X[..., 3, :], X)
    _checks.require(row <= atol, f"Xi must have a zero last row to be in se(3); it is up to "
                    f"{row:.3g} (relative) away. Did you pass a pose G instead of G⁻¹ dG?")
    w = _vee(_skew_part(X[..., :3, :3], "the rotation block of Xi", atol))
    return np.concatenate([w, X[..., :3, 3]], axis=-1)


def _closed_or_series(t: np.ndarray, closed, series: tuple[float, ...]) -> np.ndarray:
    """``closed(θ)``, or below :data:`_SMALL_ANGLE` the Taylor series ``Σ series[k] θ^{2k}``.

    Each branch is evaluated on the angles it is used for only (the other sees 1 or 0), which
    keeps the discarded one free of 0/0 at θ = 0 and of overflow at large θ.
    """
    small = t < _SMALL_ANGLE
    series = np.polynomial.polynomial.polyval(np.where(small, t * t, 0.0), series)
    with np.errstate(over="ignore"):
        return np.where(small, series, closed(np.where(small, 1.0, t)))


def exp_se3(xi, theta=None) -> np.ndarray:
    """The exponential of a twist, ``e^{ξ̂θ}``: Rodrigues (eq. 12) for SE(3).

    ``[[e^{ω̂}, V v], [0, 1]]`` with ``V = I + ((1-cos θ)/θ²) ω̂ + ((θ - sin θ)/θ³) ω̂²``,
    θ = ‖ω‖ (Murray, Li and Sastry, 1994, Prop. 2.9). A pure translation (ω = 0) gives
    ``V = I``.

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        Twists ordered (ω, v) as in eq. (24).
    theta : array_like, shape (...), optional
        Scales the twist: ``exp_se3(ξ, θ) == exp_se3(ξ θ)``.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    WristlibError
        For NaN, infinite, complex or non-numeric input, ``‖ω θ‖ > 1e150``, or a translation
        that overflows.
    """
    x, t = _rotation_vector(xi, theta, "xi", 6)
    w, v = x[..., :3], x[..., 3:]
    W = _hat(w)
    W2 = w[..., :, None] * w[..., None, :] - t * t * np.eye(3)  # ω̂², as in _exp_so3
    b = _one_minus_cos_over_sq(t)
    # (θ - sin θ) / θ³; above θ ≈ 5e102 θ³ overflows to inf and the quotient to its limit, 0
    c = _closed_or_series(t, lambda s: (s - np.sin(s)) / s**3,
                          (1 / 6, -1 / 120, 1 / 5040, -1 / 362880))
    with np.errstate(over="ignore", invalid="ignore"):  # reported below, once
        p = ((np.eye(3) + b * W + c * W2) @ v[..., None])[..., 0]
    # The rotation block is bounded by the angle check; the translation V v can still
    # overflow for |v| near the float64 limit, or v θ can have overflowed already.
    _checks.require(np.all(np.isfinite(p)), "the translation of exp_se3 overflows floating "
                    "point: the v part of xi (times theta) is near 1e308. Is it in metres?")
    return _se3(np.eye(3) + _sin_over(t) * W + b * W2, p)


def log_se3(G, *, atol: float = ROTATION_ATOL) -> np.ndarray:
    """The inverse of :func:`exp_se3`: the twist (ω, v) with ``exp_se3(ξ) == G``, ‖ω‖ ≤ π.

    ``v = V⁻¹ p`` with ``V⁻¹ = I - ω̂/2 + ((1 - (θ/2) cot(θ/2)) / θ²) ω̂²``. The half-angle
    cotangent stays finite up to and including θ = π, where ``sin θ / (1 - cos θ)`` would
    be 0/2 evaluated from an inaccurate ``sin θ``.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)
        Rigid transforms (eq. 9).
    atol : float
        Tolerance of the SE(3) check.

    Returns
    -------
    ndarray, shape (..., 6)
    """
    return _log_se3(_checked_pose(G, atol))


def _log_se3(G: np.ndarray) -> np.ndarray:
    """The kernel of :func:`log_se3`: ``G`` (..., 4, 4) checked rigid transforms."""
    w = _log_so3(G[..., :3, :3])
    t = np.linalg.norm(w, axis=-1)[..., None, None]
    W = _hat(w)
    # (1 - (θ/2) cot(θ/2)) / θ²
    d = _closed_or_series(t, lambda s: (1 - (s / 2) / np.tan(s / 2)) / s**2,
                          (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600))
    v = ((np.eye(3) - 0.5 * W + d * (W @ W)) @ G[..., :3, 3, None])[..., 0]  # V⁻¹ p
    return np.concatenate([w, v], axis=-1)


def inv_se3(G, *, atol: float = ROTATION_ATOL) -> np.ndarray:
    """The inverse of a rigid transform (eq. 9): ``[[Rᵀ, -Rᵀ p], [0, 1]]``.

    Exact and cheaper than a general matrix inverse; used for ``G⁻¹`` in eqs. (25)–(29).

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 4, 4)
    """
    return _inv_se3(_checked_pose(G, atol))


def _inv_se3(G: np.ndarray) -> np.ndarray:
    """The kernel of :func:`inv_se3`: ``G`` (..., 4, 4) checked rigid transforms."""
    Rt = np.swapaxes(G[..., :3, :3], -1, -2)
    return _se3(Rt, -(Rt @ G[..., :3, 3, None])[..., 0])


def adjoint(G, *, atol: float = ROTATION_ATOL) -> np.ndarray:
    """The adjoint of a pose, ``Ad_G = [[R, 0], [p̂ R, R]]`` for (ω, v) twists.

    It maps twist coordinates: ``Ad_G ξ == (G ξ̂ G⁻¹)^∨``, so ``Ad_{G⁻¹}`` gives the change of
    frame ``G⁻¹ v̂ G`` of eq. (25) without forming 4x4 products.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)

    Returns
    -------
    ndarray, shape (..., 6, 6)
    """
    return _adjoint(_checked_pose(G, atol))


def _adjoint(G: np.ndarray) -> np.ndarray:
    """The kernel of :func:`adjoint`: ``G`` (..., 4, 4) checked rigid transforms."""
    R = G[..., :3, :3]
    out = np.zeros(G.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., 3:, :3] = _hat(G[..., :3, 3]) @ R
    return out
