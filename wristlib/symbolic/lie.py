"""SymPy twins of :mod:`wristlib.lie`, for derivations and identity tests.

Everything returns ``sympy.Matrix`` objects built from the given symbols or numbers, with the
same conventions as the numeric module: column 3-vectors, twists ordered (ω, v) as in
eq. (24).
"""

from __future__ import annotations

import sympy as sp

from .. import _checks
from ._args import matrix, pose, rigid

__all__ = [
    "hat", "vee", "exp_so3", "exp_so3_series", "series_coefficients",
    "se3", "twist_hat", "twist_vee", "exp_se3", "inv_se3", "adjoint",
]


def hat(omega) -> sp.Matrix:
    """The skew matrix of eq. (11), symbolically."""
    w1, w2, w3 = matrix(omega, (3, 1), "omega")
    return sp.Matrix([[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]])


def vee(Omega) -> sp.Matrix:
    """The vector of a skew matrix (inverse of eq. 11), from its skew part."""
    W = matrix(Omega, (3, 3), "Omega")
    return sp.Matrix([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2


def exp_so3(omega, theta=None) -> sp.Matrix:
    """Rodrigues' formula, eq. (12): ``e^{ω̂}`` (or ``e^{ω̂θ}`` when ``theta`` is given).

    Without ``theta`` it is written exactly as the paper does,
    ``I + ω̂ sin‖ω‖/‖ω‖ + ω̂² (1 - cos‖ω‖)/‖ω‖²``. With ``theta`` it is
    ``I + ω̂ sin(‖ω‖θ)/‖ω‖ + ω̂² (1 - cos(‖ω‖θ))/‖ω‖²``, the same matrix for the rotation
    vector ``ω θ`` but free of ``|θ|``, so a unit axis gives ``I + ω̂ sin θ + ω̂² (1 - cos θ)``.
    """
    w = matrix(omega, (3, 1), "omega")
    W = hat(w)
    n = sp.sqrt(w.dot(w))
    t = 1 if theta is None else theta
    return sp.eye(3) + W * sp.sin(n * t) / n + W * W * (1 - sp.cos(n * t)) / n**2


def exp_so3_series(omega, terms: int, theta=1) -> sp.Matrix:
    """The partial sum of eq. (10) with ``terms`` terms: ``Σ_{k<terms} (ω̂θ)^k / k!``."""
    terms = _checks.count(terms, "terms", "the number of terms of the series", minimum=1)
    W = hat(omega) * theta
    term = sp.eye(3)
    total = sp.eye(3)
    for k in range(1, terms):
        term = term * W / k
        total += term
    return total


def series_coefficients(terms: int, theta):
    """Eq. (10) regrouped for a unit axis: ``Σ_{k<terms} (ω̂θ)^k/k! = I + b ω̂ + c ω̂²``.

    For ‖ω‖ = 1 the matrix satisfies ``ω̂³ = -ω̂``, so every odd power is ``±ω̂`` and every even
    power from 2 on is ``±ω̂²``. Returns ``(b, c)``: the partial sums of the series of
    ``sin θ`` and ``1 - cos θ`` up to degree ``terms - 1``; their limits give eq. (12).
    """
    terms = _checks.count(terms, "terms", "the number of terms of the series", minimum=1)
    # ω̂^k = (-1)^((k-1)/2) ω̂ for odd k, (-1)^((k-2)/2) ω̂² for even k ≥ 2
    b = sp.Add(*[(-1) ** ((k - 1) // 2) * theta**k / sp.factorial(k) for k in range(1, terms, 2)])
    c = sp.Add(*[(-1) ** ((k - 2) // 2) * theta**k / sp.factorial(k) for k in range(2, terms, 2)])
    return b, c


def se3(R, p) -> sp.Matrix:
    """The homogeneous matrix of eq. (9), ``[[R, p], [0, 1]]``.

    A numeric ``R`` must be a rotation (to 1e-9); a symbolic one is taken as given.
    """
    R = rigid(matrix(R, (3, 3), "R"), "R")
    p = matrix(p, (3, 1), "p")
    return sp.Matrix.vstack(sp.Matrix.hstack(R, p), sp.Matrix([[0, 0, 0, 1]]))


def twist_hat(xi) -> sp.Matrix:
    """The 4x4 matrix ``[[ω̂, v], [0, 0]]`` of a twist (ω, v), eq. (24)."""
    x = matrix(xi, (6, 1), "xi")
    return sp.Matrix.vstack(sp.Matrix.hstack(hat(x[:3, 0]), x[3:, 0]), sp.zeros(1, 4))


def twist_vee(Xi) -> sp.Matrix:
    """The twist (ω, v) of ``[[ω̂, v], [0, 0]]`` (the vee of eqs. 24 and 26)."""
    X = matrix(Xi, (4, 4), "Xi")
    return sp.Matrix.vstack(vee(X[:3, :3]), X[:3, 3])


def exp_se3(xi, theta=1) -> sp.Matrix:
    """``e^{ξ̂θ}`` in closed form (Rodrigues, eq. 12, for SE(3); Murray et al., Prop. 2.9).

    ``[[e^{ω̂θ}, θ v + ((1 - cos t)/n²) ω̂ v + ((t - sin t)/n³) ω̂² v], [0, 1]]`` with
    ``n = ‖ω‖`` and ``t = n θ``; written with ``t`` rather than ``|θ|`` so that it simplifies
    for a symbolic angle. Requires ω ≠ 0 (the closed form divides by ‖ω‖).
    """
    x = matrix(xi, (6, 1), "xi")
    w, v = x[:3, 0], x[3:, 0]
    W = hat(w)
    n = sp.sqrt(w.dot(w))
    t = n * theta
    p = v * theta + W * v * (1 - sp.cos(t)) / n**2 + W * W * v * (t - sp.sin(t)) / n**3
    return se3(exp_so3(w, theta), p)


def inv_se3(G) -> sp.Matrix:
    """``[[Rᵀ, -Rᵀ p], [0, 1]]``, the inverse of an SE(3) matrix.

    A ``G`` whose last row is not [0, 0, 0, 1], or whose rotation block is numeric and not a
    rotation, raises :class:`~wristlib.errors.WristlibError`: the formula is the inverse
    of rigid transforms only.
    """
    G = pose(G, "G")
    R, p = G[:3, :3], G[:3, 3]
    return se3(R.T, -R.T * p)


def adjoint(G) -> sp.Matrix:
    """``Ad_G = [[R, 0], [p̂ R, R]]`` acting on (ω, v) twists (``G`` checked as in inv_se3)."""
    G = pose(G, "G")
    R, p = G[:3, :3], G[:3, 3]
    return sp.Matrix.vstack(sp.Matrix.hstack(R, sp.zeros(3, 3)),
                            sp.Matrix.hstack(hat(p) * R, R))
