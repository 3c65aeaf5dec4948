"""The 2D warm-up: Fitzgibbon–Pilu–Fisher's direct ellipse fit and the general conic fit.

A conic ``a x^2 + b xy + c y^2 + d x + e y + f = 0`` is an ellipse when ``4ac - b^2 > 0``.
Fitzgibbon, Pilu and Fisher (ref. [7] of the paper) make that a normalisation,
``4ac - b^2 = 1``, which is the quadratic form ``a^T C a`` with the 6x6 matrix of
:func:`ellipse_constraint_matrix`; then the least-squares problem has one admissible
eigenvector and the fit is always an ellipse. This module solves it in Halir and Flusser's
numerically stable form (the eigenproblem reduced to the 3x3 quadratic block), on centred and
scaled points. Li and Griffiths' ellipsoid fit (:func:`wristlib.fit.fit_ellipsoid`) is the
same construction one dimension up.
"""

from __future__ import annotations

import numpy as np

from ._direct import constrained_fit
from ._points import checked_scatter, prepare, rows
from ._shapes import (
    Ellipse,
    _ellipse_geometry,
    coefficient_vector,
    conic_matrices,
    pending_residuals,
)


def conic_design_matrix(xy) -> np.ndarray:
    """Design vectors ``(x^2, xy, y^2, x, y, 1)`` of points in the plane (Fitzgibbon's order).

    Parameters
    ----------
    xy : array_like, shape (n, 2)

    Returns
    -------
    ndarray, shape (n, 6)
        Row ``i`` dotted with the coefficients is the conic at point ``i`` (its algebraic
        distance).
    """
    return _conic_design(rows(xy, 2, "points in the plane"))


def _conic_design(xy: np.ndarray) -> np.ndarray:
    """The kernel of :func:`conic_design_matrix`, in Fortran order (``D^T D`` in one call)."""
    u = xy.T
    d = np.empty((6, len(xy)))
    np.multiply(u[[0, 0, 1]], u[[0, 1, 1]], out=d[:3])
    d[3:5] = u
    d[5] = 1.0
    return d.T


def ellipse_constraint_matrix() -> np.ndarray:
    """The 6x6 matrix ``C`` with ``a^T C a = 4ac - b^2`` (Fitzgibbon–Pilu–Fisher).

    Returns
    -------
    ndarray, shape (6, 6)
        Zero except the block ``[[0, 0, 2], [0, -1, 0], [2, 0, 0]]`` on ``(a, b, c)``.
    """
    constraint = np.zeros((6, 6))
    constraint[:3, :3] = [[0.0, 0.0, 2.0], [0.0, -1.0, 0.0], [2.0, 0.0, 0.0]]
    return constraint


def _conic_to_original(coefficients: np.ndarray, mean: np.ndarray, scale: float) -> np.ndarray:
    """Coefficients in ``x`` of a conic fitted in ``u = (x - mean) / scale`` (times scale^2)."""
    A, lin, f = conic_matrices(coefficients)
    new_lin = scale * lin - 2 * A @ mean
    new_f = float(mean @ A @ mean) - scale * float(lin @ mean) + scale**2 * f
    return np.array([A[0, 0], 2 * A[0, 1], A[1, 1], *new_lin, new_f])


def conic_type(coefficients, rtol: float = 1e-12) -> str:
    """``"ellipse"``, ``"parabola"`` or ``"hyperbola"`` from the sign of ``b^2 - 4ac``.

    Parameters
    ----------
    coefficients : array_like, shape (6,)
    rtol : float
        ``|b^2 - 4ac|`` below ``rtol`` times ``a^2 + b^2 + c^2`` counts as a parabola.
    """
    a, b, c = coefficient_vector(coefficients, 6, "conic")[:3]
    discriminant = b * b - 4 * a * c
    if abs(discriminant) <= rtol * (a * a + b * b + c * c):
        return "parabola"
    return "ellipse" if discriminant < 0 else "hyperbola"


def fit_conic(xy, *, nan_policy: str = "raise") -> np.ndarray:
    """The general algebraic conic fit: ``min ||D a||`` subject to ``||a|| = 1``.

    Nothing keeps the answer an ellipse: on a short arc with noise it is often a hyperbola,
    which is why Fitzgibbon's constraint exists. Solved in centred and scaled coordinates
    (the smallest right singular vector of the design matrix there), so it does not depend
    on where the origin is.

    Parameters
    ----------
    xy : array_like, shape (n, 2), n >= 5
    nan_policy : {"raise", "omit"}

    Returns
    -------
    ndarray, shape (6,)
        Coefficients in the order of :func:`conic_design_matrix`, unit norm, ``a + c >= 0``.
    """
    prepared = prepare(xy, 2, 5, "conic", nan_policy)
    _, _, vt = np.linalg.svd(_conic_design(prepared.unit), full_matrices=False)
    coefficients = _conic_to_original(vt[-1], prepared.mean, prepared.scale)
    coefficients /= np.linalg.norm(coefficients)
    if coefficients[0] + coefficients[2] < 0:
        coefficients = -coefficients
    return coefficients


def fit_ellipse(xy, *, nan_policy: str = "raise") -> Ellipse:
    """Direct least-squares ellipse fit of Fitzgibbon, Pilu and Fisher (ref. [7]).

    Minimises the algebraic distance ``||D a||^2`` subject to ``4ac - b^2 = 1`` in Halir and
    Flusser's reduced form, on points centred and scaled to unit RMS radius (the result is
    mapped back exactly, so it does not depend on units or origin).

    Parameters
    ----------
    xy : array_like, shape (n, 2), n >= 5
        Points in the plane.
    nan_policy : {"raise", "omit"}
        Refuse rows with NaN (default) or drop them (counted in ``n_dropped``).

    Returns
    -------
    Ellipse
        With the orthogonal-distance residuals ``rms`` and ``max_abs`` of the points
        (computed when first read).

    Raises
    ------
    FitError
        Wrong shape, NaN, fewer than 5 points, collinear points.
    """
    prepared = prepare(xy, 2, 5, "ellipse", nan_policy, spread=False)
    design, scatter = checked_scatter(prepared, _conic_design, 3, "ellipse")
    unit_coefficients = constrained_fit(design, scatter, 3, ellipse_constraint_matrix()[:3, :3],
                                        "ellipse")
    center, semi, angle = _ellipse_geometry(unit_coefficients)
    ellipse = Ellipse(center=prepared.mean + prepared.scale * center,
                      semi_axes=prepared.scale * semi, angle=angle,
                      n_points=len(prepared.unit), n_dropped=prepared.n_dropped,
                      method="fitzgibbon direct")
    return pending_residuals(ellipse, prepared)
