"""Fitting the wrist joint surface: Li–Griffiths' ellipsoid, eqs. (2)–(7), and the sphere.

Section 3 of the paper fits an ellipsoid to the path of the hand marker in the forearm frame
with Li and Griffiths' *ellipsoid-specific* least squares (ref. [8]): the quadric of eq. (2)
is written as ``x . a = 0`` with the design vector ``x`` and coefficients ``a`` of eq. (3),
and ``||D a||^2`` is minimised subject to ``a^T C a = 1`` (eq. (5)), where ``C`` of eqs.
(6)–(7) makes ``a^T C a = 4J - I^2``. Any quadric with ``4J - I^2 > 0`` is an ellipsoid, so
the fit can never return a hyperboloid.

This module also fits the least-squares sphere that Section 5 compares against (the ball
joint), refines an algebraic ellipsoid by orthogonal distances, and re-exports the 2D fits
of the conics chapter. Every fit centres and scales the points first and maps the result back
exactly, so millimetres or metres, at the origin or 2 m away, give the same shape.

Radii are reported longest first; the axes are the columns of a right-handed rotation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from . import lie
from ._checks import is_count, require
from ._conic import (
    conic_design_matrix,
    conic_type,
    ellipse_constraint_matrix,
    fit_conic,
    fit_ellipse,
)
from ._direct import constrained_fit, eigensystem, reduce_linear_block
from ._noise import noise_covariance
from ._points import checked_scatter, prepare, rows
from ._shapes import (
    Ellipse,
    Ellipsoid,
    FitError,
    Sphere,
    _canonical_axes,
    _ellipsoid_geometry,
    coefficient_vector,
    ellipse_from_conic,
    ellipsoid_from_quadric,
    pending_residuals,
    quadric_matrices,
)
from .distance import _closest_in_frame, distance_to_ellipsoid

__all__ = [
    "FitError",
    "Ellipse",
    "Ellipsoid",
    "Sphere",
    "design_matrix",
    "constraint_matrix",
    "quadric_invariants",
    "quadric_matrices",
    "ellipsoid_from_quadric",
    "ellipse_from_conic",
    "fit_ellipsoid",
    "reduced_eigensystem",
    "ReducedEigensystem",
    "refine_ellipsoid",
    "EllipsoidInterval",
    "ellipsoid_intervals",
    "fit_sphere",
    "fit_ellipse",
    "fit_conic",
    "conic_design_matrix",
    "ellipse_constraint_matrix",
    "conic_type",
    "K_SEARCH_MAX",
]

# Upper end of Li–Griffiths' search over k: on points scaled to unit RMS radius, k = 2^20
# admits ellipsoids with axis ratios in the hundreds, far beyond any joint.
K_SEARCH_MAX = 2.0**20


def design_matrix(points) -> np.ndarray:
    """The design vectors of eqs. (3)–(4), one row per point: ``D^T`` in the paper's notation.

    Parameters
    ----------
    points : array_like, shape (n, 3)

    Returns
    -------
    ndarray, shape (n, 10)
        Rows ``x = (x^2, y^2, z^2, 2yz, 2xz, 2xy, 2x, 2y, 2z, 1)`` of eq. (3), so that
        ``D @ a`` are the values ``x · a`` of the quadric of eq. (2) at the points (eq. (4)).

    Examples
    --------
    The unit sphere ``x² + y² + z² − 1`` vanishes at its points:

    >>> import numpy as np
    >>> a = np.array([1, 1, 1, 0, 0, 0, 0, 0, 0, -1.0])
    >>> design_matrix([[1.0, 0, 0], [0, 0.6, 0.8], [0, 0, 0]]) @ a
    array([ 0.,  0., -1.])
    """
    return _design_matrix(rows(points, 3, "points"))


def _design_matrix(points: np.ndarray) -> np.ndarray:
    """The kernel of :func:`design_matrix`: ``points`` (n, 3) checked floats.

    Filled column by column into Fortran order, so that ``D^T D`` is one BLAS call on
    contiguous columns.
    """
    u = points.T
    d = np.empty((10, len(points)))
    np.multiply(u, u, out=d[:3])
    np.multiply(u[[1, 0, 0]], u[[2, 2, 1]], out=d[3:6])
    d[3:6] *= 2
    np.multiply(u, 2, out=d[6:9])
    d[9] = 1.0
    return d.T


def constraint_matrix(k: float = 4.0) -> np.ndarray:
    """The constraint matrix ``C`` of eq. (6) with the block ``C1`` of eq. (7) (``k = 4``).

    For general ``k``, ``a^T C a = kJ - I^2`` with ``I = a + b + c`` and
    ``J = ab + bc + ca - f^2 - g^2 - h^2``; the paper's eq. (7) is ``k = 4``.

    Parameters
    ----------
    k : float
        ``k > 3`` (then ``C1`` is invertible with exactly one positive eigenvalue).

    Returns
    -------
    ndarray, shape (10, 10)

    Examples
    --------
    The block ``C1`` of eq. (7):

    >>> constraint_matrix()[:6, :6] + 0.0  # + 0.0 prints -0.0 as 0
    array([[-1.,  1.,  1.,  0.,  0.,  0.],
           [ 1., -1.,  1.,  0.,  0.,  0.],
           [ 1.,  1., -1.,  0.,  0.,  0.],
           [ 0.,  0.,  0., -4.,  0.,  0.],
           [ 0.,  0.,  0.,  0., -4.,  0.],
           [ 0.,  0.,  0.,  0.,  0., -4.]])
    """
    constraint = np.zeros((10, 10))
    constraint[:6, :6] = _constraint(_check_k(k, search=False))
    return constraint


@lru_cache(maxsize=64)  # a fit asks for the same few k (4, or those of its search)
def _constraint(k: float) -> np.ndarray:
    """The block ``C1`` (6, 6) of :func:`constraint_matrix`, for a checked ``k``; read-only."""
    block = np.zeros((6, 6))
    block[:3, :3] = k / 2 - 1
    block[range(6), range(6)] = -1.0, -1.0, -1.0, -k, -k, -k
    block.setflags(write=False)
    return block


def quadric_invariants(coefficients) -> tuple[float, float]:
    """``I = a + b + c`` and ``J = ab + bc + ca - f^2 - g^2 - h^2`` of a quadric (eq. (2)).

    Both are invariant under rotations: ``I`` is the trace of the quadratic part and ``J`` the
    sum of its principal 2x2 minors. ``4J - I^2 > 0`` makes the quadric an ellipsoid.

    Parameters
    ----------
    coefficients : array_like, shape (10,)
        In the order of eq. (3).
    """
    a, b, c, f, g, h = coefficient_vector(coefficients, 10, "quadric")[:6]
    return float(a + b + c), float(a * b + b * c + c * a - f * f - g * g - h * h)


def _check_k(k, name: str = "k", search: bool = True) -> float:
    try:
        k = float(k)
    except (TypeError, ValueError):
        raise FitError(f"{name} must be a number > 3" + (" or 'search'" if search else "")
                       + f", got {k!r}") from None
    require(3 < k < np.inf, f"{name} must be > 3 (for k <= 3 the constraint "
            f"kJ - I^2 = 1 has no ellipsoid), got {k}", FitError)
    return k


def _fit_unit(design: np.ndarray, scatter: np.ndarray, k: float) -> np.ndarray:
    return constrained_fit(design, scatter, 6, _constraint(k), "ellipsoid")


@dataclass(frozen=True)
class ReducedEigensystem:
    """The six eigenpairs of Li–Griffiths' reduced problem, for inspection.

    Attributes
    ----------
    eigenvalues : ndarray, shape (6,)
        Eigenvalues of ``C1^-1 (S11 - S12 S22^-1 S21)`` in dgeev's order (numpy's eig).
    vectors : ndarray, shape (6, 6)
        Unit eigenvectors ``u`` (columns): the quadratic coefficients ``a, b, c, f, g, h``.
    constraint_values : ndarray, shape (6,)
        ``u^T C1 u``: positive for exactly one of them when the data are not degenerate.
    objectives : ndarray, shape (6,)
        ``u^T (S11 - S12 S22^-1 S21) u``, the algebraic error ``||D a||^2`` of each.
    chosen : int
        The column :func:`fit_ellipsoid` uses.
    mean, scale : ndarray (3,), float
        The normalisation: the problem is solved for ``(points - mean) / scale``.
    """

    eigenvalues: np.ndarray
    vectors: np.ndarray
    constraint_values: np.ndarray
    objectives: np.ndarray
    chosen: int
    mean: np.ndarray
    scale: float


def reduced_eigensystem(points, k: float = 4.0, *, nan_policy: str = "raise"):
    """Li–Griffiths' reduced eigenproblem of eq. (5) for these points, all six eigenpairs.

    ``C1^-1 (S11 - S12 S22^-1 S21) u = lambda u`` on the centred and scaled points, with
    ``C1`` of eq. (7) (or of ``k``). The fit uses the eigenvector with ``u^T C1 u > 0``; this
    function shows all of them, to see why (and why the eigenvalue's sign would not do).

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 9
    k : float
    nan_policy : {"raise", "omit"}

    Returns
    -------
    ReducedEigensystem
    """
    prepared = prepare(points, 3, 9, "ellipsoid", nan_policy, spread=False)
    design, scatter = checked_scatter(prepared, _design_matrix, 6, "ellipsoid")
    constraint = _constraint(_check_k(k, search=False))
    schur, _ = reduce_linear_block(design, scatter, 6, "ellipsoid")
    eigenvalues, vectors, constraint_values, chosen = eigensystem(schur, constraint, "ellipsoid")
    return ReducedEigensystem(eigenvalues, vectors, constraint_values,
                              np.sum(vectors * (schur @ vectors), axis=0), chosen,
                              prepared.mean, prepared.scale)


def _is_ellipsoid(coefficients: np.ndarray) -> bool:
    try:
        _ellipsoid_geometry(coefficients)
    except FitError:
        return False
    return True


def _search_k(design: np.ndarray, scatter: np.ndarray,
              k_max: float) -> tuple[np.ndarray, float]:
    """Li–Griffiths' search: the largest ``k`` in ``[4, k_max]`` whose fit is an ellipsoid.

    A larger ``k`` loosens the constraint ``kJ - I^2 = 1`` (for large ``k`` it is nearly the
    normalisation ``J = 1/k`` of an unconstrained fit), so it lets elongated ellipsoids
    through, but it no longer guarantees one. Halve ``k`` from ``k_max`` until the fit is an
    ellipsoid (``k = 4`` always is), then bisect between that ``k`` and the next failure.
    """
    coefficients, good, bad = _fit_unit(design, scatter, k_max), k_max, k_max
    while good > 4 and not _is_ellipsoid(coefficients):
        bad, good = good, max(good / 2, 4.0)
        coefficients = _fit_unit(design, scatter, good)
    if not _is_ellipsoid(coefficients):  # not even k = 4: the caller says why
        return coefficients, good
    # A relative bracket of 1e-3 is far finer than the change of the fit with k.
    while bad - good > 1e-3 * good:
        middle = 0.5 * (good + bad)
        trial = _fit_unit(design, scatter, middle)
        if _is_ellipsoid(trial):
            good, coefficients = middle, trial
        else:
            bad = middle
    return coefficients, good


def fit_ellipsoid(points, k: float | str = 4.0, *, nan_policy: str = "raise",
                  k_max: float = K_SEARCH_MAX) -> Ellipsoid:
    """Li–Griffiths ellipsoid-specific least squares, eqs. (2)–(7).

    Minimises ``||D a||^2`` subject to ``a^T C a = kJ - I^2 = 1`` (eq. (5)) through the
    reduced eigenproblem ``C1^-1 (S11 - S12 S22^-1 S21) u = lambda u`` on the 6 + 4 blocks of
    the scatter matrix ``S = D D^T``; the eigenvector is the one with ``u^T C1 u > 0`` (its
    eigenvalue, the objective, is ~0 on exact data and may come out with either sign).

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 9
        The hand trajectory in the forearm frame (any units; the result is in the same).
    k : float or "search"
        ``4`` (the paper, eq. (7)) guarantees an ellipsoid but excludes those with
        ``1/r_min >= 1/r_max + 1/r_mid`` (flatter than 2 : 2 : 1). ``"search"`` runs
        Li–Griffiths' bisection for the largest ``k <= k_max`` whose fit is an ellipsoid.
        Another number ``> 3`` uses that ``k`` and may fail with :class:`FitError`.
    nan_policy : {"raise", "omit"}
        Refuse rows with NaN (default) or drop them (counted in ``n_dropped``).
    k_max : float
        Upper end of the search.

    Returns
    -------
    Ellipsoid
        Centre, radii (longest first), axes, coefficients, and the orthogonal-distance
        residuals ``rms`` and ``max_abs`` of the points: on data that are not ellipsoidal
        the fit is still the method's answer, and these say how bad it is. They are exact
        and cost more than the fit, so they are computed when first read.

    Raises
    ------
    FitError
        Wrong shape, NaN, fewer than 9 points, points on a line, a plane or a single curve,
        or a fitted quadric that is not a real ellipsoid.

    Examples
    --------
    Exact points on a cap of the paper's ellipsoid (radii 11.0, 7.73, 6.14 cm):

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> theta, phi = rng.uniform(0.3, 1.5, 200), rng.uniform(-1.0, 1.0, 200)
    >>> u = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
    ...               np.cos(theta)], axis=-1)
    >>> fit = fit_ellipsoid(u * [0.110, 0.0773, 0.0614])
    >>> fit.radii.round(6), bool(abs(fit.center).max() < 1e-9)
    (array([0.11  , 0.0773, 0.0614]), True)
    """
    return _fit_ellipsoid(prepare(points, 3, 9, "ellipsoid", nan_policy, spread=False), k, k_max)


def _fit_ellipsoid(prepared, k, k_max) -> Ellipsoid:
    """The kernel of :func:`fit_ellipsoid` on checked (but for their spread), centred and
    scaled points."""
    design, scatter = checked_scatter(prepared, _design_matrix, 6, "ellipsoid")
    if isinstance(k, str):
        require(k == "search", f"k must be a number > 3 or 'search', got {k!r}", FitError)
        k_max = _check_k(k_max, "k_max", search=False)
        unit_coefficients, k_used = _search_k(design, scatter, k_max)
    else:
        k_used = _check_k(k)
        unit_coefficients = _fit_unit(design, scatter, k_used)
    try:
        center, radii, axes = _ellipsoid_geometry(unit_coefficients)
    except FitError as err:
        raise FitError(f"the Li–Griffiths fit with k={k_used:g} is not an ellipsoid: {err}"
                       + (". Only k=4 guarantees an ellipsoid; use k=4 or k='search'"
                          if k_used != 4 else "")) from None
    return Ellipsoid._fitted(prepared.mean + prepared.scale * center, prepared.scale * radii,
                             axes, prepared, n_points=len(prepared.points),
                             n_dropped=prepared.n_dropped, method=f"li-griffiths k={k_used:g}",
                             k=k_used)


def _left_jacobian_so3(w: np.ndarray) -> np.ndarray:
    """``d exp(hat(w + e)) / de = hat(J_l(w) e) exp(hat w)``: the left Jacobian of SO(3)."""
    theta = float(np.linalg.norm(w))
    W = lie._hat(w)
    if theta < 1e-8:
        return np.eye(3) + W / 2
    return (np.eye(3) + (1 - np.cos(theta)) / theta**2 * W
            + (theta - np.sin(theta)) / theta**3 * W @ W)


class _OrthogonalDistance:
    """Signed distances of unit-frame points to the ellipsoid with parameters
    ``(center (3), log radii (3), rotation vector (3))`` about the starting axes, and their
    exact Jacobian (the closest point moves along the surface, which does not change the
    distance to first order, so only the normal component of the surface's motion counts)."""

    def __init__(self, unit: np.ndarray, axes0: np.ndarray):
        self.unit = unit
        self.axes0 = axes0
        self._key = None

    def _evaluate(self, params: np.ndarray):
        key = params.tobytes()
        if key == self._key:
            return self._value
        center, radii = params[:3], np.exp(params[3:6])
        rotation = lie._exp_so3(params[6:]) @ self.axes0
        local = (self.unit - center) @ rotation
        signed, closest = _closest_in_frame(local, radii)
        normal = closest / radii**2
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        jac = np.empty((len(local), 9))
        jac[:, :3] = -normal @ rotation.T
        jac[:, 3:6] = -normal * closest
        moment = np.cross(closest @ rotation.T, normal @ rotation.T)
        jac[:, 6:] = -moment @ _left_jacobian_so3(params[6:])
        self._key, self._value = key, (signed, jac)
        return self._value

    def residuals(self, params):
        return self._evaluate(params)[0]

    def jacobian(self, params):
        return self._evaluate(params)[1]


def refine_ellipsoid(points=None, initial: Ellipsoid | None = None, *,
                     nan_policy: str = "raise", max_nfev: int = 200) -> Ellipsoid:
    """Orthogonal-distance least squares: ``min sum_i dist(p_i, E)^2`` from an initial fit.

    The algebraic fit of eq. (5) minimises a quantity that is not a distance, and on a
    partial cap with noise it is biased; this refinement minimises the true (Euclidean)
    distances with ``scipy.optimize.least_squares`` (Levenberg–Marquardt), parameterised by
    centre, log-radii and a rotation vector, with exact distances from
    :func:`wristlib.distance.distance_to_ellipsoid` and their analytic Jacobian.

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 9, optional
        The points to fit. Omitted, the points ``initial`` was fitted to by
        :func:`fit_ellipsoid` are used as that fit prepared them (checked, NaN rows dropped
        as its ``nan_policy`` said), without checking them again.
    initial : Ellipsoid, optional
        Starting point; by default :func:`fit_ellipsoid` of the points (k = 4).
    nan_policy : {"raise", "omit"}
    max_nfev : int
        Limit on function evaluations.

    Returns
    -------
    Ellipsoid
        Method ``"orthogonal distance"``, and residuals.

    Raises
    ------
    FitError
        Bad points (as :func:`fit_ellipsoid`), a fit that runs away (a radius growing
        without bound: the points do not enclose any ellipsoid cap), or one that has not
        converged after ``max_nfev`` evaluations (the message gives how far it had drifted).
    """
    require(is_count(max_nfev) and max_nfev >= 1, f"max_nfev must be a positive integer "
            f"(evaluations of the distances); got {max_nfev!r}", FitError)
    require(initial is None or isinstance(initial, Ellipsoid),
            f"initial must be an Ellipsoid, got {type(initial).__name__}", FitError)
    prepared = (prepare(points, 3, 9, "ellipsoid", nan_policy) if points is not None
                else getattr(initial, "__dict__", {}).get("_prepared"))
    require(prepared is not None, "refine_ellipsoid needs the points, or an initial Ellipsoid "
            "returned by fit_ellipsoid (whose points it then refines)", FitError)
    if initial is None:
        initial = _fit_ellipsoid(prepared, 4.0, K_SEARCH_MAX)
    return _refine(prepared, initial, max_nfev)


def _refine(prepared, initial: Ellipsoid, max_nfev: int) -> Ellipsoid:
    """The kernel of :func:`refine_ellipsoid`: orthogonal distances from ``initial``."""
    problem = _OrthogonalDistance(prepared.unit, np.array(initial.axes))
    x0 = np.concatenate([(initial.center - prepared.mean) / prepared.scale,
                         np.log(initial.radii / prepared.scale), np.zeros(3)])
    # Tolerances near machine precision: the scaled problem is O(1), and on exact data the
    # residuals go to rounding level, which the invariance tests check to 1e-9 m.
    result = least_squares(problem.residuals, x0, jac=problem.jacobian, method="lm",
                           xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=max_nfev)
    params = result.x
    radii = np.exp(params[3:6])
    if not np.all(np.isfinite(params)) or np.max(radii) > 1e3:
        raise FitError("the orthogonal-distance fit ran away (a radius grew beyond 1000 times "
                       "the size of the point cloud): the points do not lie on an ellipsoid cap")
    if result.status == 0:
        # Stopping on max_nfev from the algebraic start means the distances keep falling
        # as the shape changes: on real captures, a radius growing while the path covers
        # too small or too flat a patch to pin an ellipsoid down.
        extent = np.max(np.ptp(prepared.points, axis=0))
        largest = prepared.scale * np.max(radii)
        raise FitError(
            f"the orthogonal-distance fit did not converge in {result.nfev} evaluations; its "
            f"largest radius had reached {largest:.3g} m, {largest / extent:.3g} times the "
            f"extent of the points ({extent:.3g} m): the points do not pin down an ellipsoid. "
            f"Keep the algebraic fit, or pass a larger max_nfev to see where it goes")
    params = _polish(problem, params)
    radii = np.exp(params[3:6])
    rotation = lie._exp_so3(params[6:]) @ initial.axes
    order = np.argsort(-radii, kind="stable")  # (_canonical_axes makes them right-handed)
    return Ellipsoid._fitted(prepared.mean + prepared.scale * params[:3],
                             prepared.scale * radii[order], _canonical_axes(rotation[:, order]),
                             prepared,
                             n_points=len(prepared.points), n_dropped=prepared.n_dropped,
                             method="orthogonal distance")


def _polish(problem: _OrthogonalDistance, x: np.ndarray, max_steps: int = 100) -> np.ndarray:
    """Gauss–Newton steps from ``x`` until the step stops shrinking: the minimum to rounding.

    Levenberg–Marquardt stops on ``ftol`` first: the cost is flat to second order, so a
    relative change of 1e-14 in it leaves the parameters free by up to about
    ``sqrt(1e-14 cost) / s`` along the Jacobian's smallest singular value ``s``: with two
    nearly equal radii, the turn about the third axis. On the two-axis capture that left a
    held-out RMS following the rounding of the rotation kernel by 4e-7 of itself. The
    gradient ``Jᵀr`` is exact and vanishes only at the minimum, so Gauss–Newton steps
    converge to it (linearly: the residuals are not zero) until rounding makes the step stop
    shrinking; that last step is not taken. Where the steps contract so fast that the next
    one, predicted from the last two, would be below the rounding of ``x``, the steps stop
    there (on a simulated 10-minute capture, after three steps instead of seven; each step
    evaluates every point's exact distance).
    """
    previous = np.inf
    for _ in range(max_steps):
        step = np.linalg.lstsq(problem.jacobian(x), -problem.residuals(x), rcond=None)[0]
        size = float(np.linalg.norm(step))
        if not size < previous:  # at rounding (or not contracting): keep x
            break
        x = x + step
        if np.isfinite(previous) and size * size / previous < 1e-15 * (1 + np.linalg.norm(x)):
            break
        previous = size
    return x


@dataclass(frozen=True)
class EllipsoidInterval:
    """Confidence intervals of a refined ellipsoid's radii and centre, metres.

    Attributes
    ----------
    ellipsoid : Ellipsoid
        The refined fit the intervals are about.
    radii : (3, 2) array
        ``[low, high]`` per radius, in the order of ``ellipsoid.radii`` (longest first).
    center : (3, 2) array
        ``[low, high]`` per coordinate of the centre.
    level : float
    method : str
        ``"jacobian"`` or ``"bootstrap"``.
    n_resamples : int
        Refits of the block bootstrap (0 for the Jacobian interval).
    radii_bias, center_bias : (3,) arrays
        The refinement's bias estimated from the noise (zeros when ``correct_bias`` is off):
        the intervals are about ``ellipsoid.radii - radii_bias`` and
        ``ellipsoid.center - center_bias``.
    """

    ellipsoid: Ellipsoid
    radii: np.ndarray
    center: np.ndarray
    level: float
    method: str
    n_resamples: int = 0
    radii_bias: np.ndarray = field(default_factory=lambda: np.zeros(3))
    center_bias: np.ndarray = field(default_factory=lambda: np.zeros(3))


def _perturbed(ellipsoid: Ellipsoid, x: np.ndarray) -> Ellipsoid:
    """The ellipsoid moved by ``x = (centre (3), radii (3), rotation vector (3))``."""
    axes = Rotation.from_rotvec(x[6:]).as_matrix() @ ellipsoid.axes
    return Ellipsoid(center=ellipsoid.center + x[:3], radii=ellipsoid.radii + x[3:6], axes=axes)


def _distance_jacobian(points: np.ndarray, ellipsoid: Ellipsoid, step: float) -> np.ndarray:
    """(n, 9) central differences of the signed distances in (centre, radii, rotation)."""
    columns = []
    for k in range(9):
        dx = np.zeros(9)
        dx[k] = step if k < 6 else step / np.max(ellipsoid.radii)
        plus = distance_to_ellipsoid(points, _perturbed(ellipsoid, dx))[0]
        minus = distance_to_ellipsoid(points, _perturbed(ellipsoid, -dx))[0]
        columns.append((plus - minus) / (2 * dx[k]))
    return np.column_stack(columns)


def ellipsoid_intervals(points, ellipsoid: Ellipsoid | None = None, *, level: float = 0.95,
                        method: str = "jacobian", n_resamples: int = 200,
                        block_frames: int = 60, seed: int = 0, correct_bias: bool = True,
                        bias_pairs: int = 1) -> EllipsoidInterval:
    """Confidence intervals of the radii and centre of :func:`refine_ellipsoid`'s fit.

    ``"jacobian"`` (default): the linearised least-squares interval,
    ``estimate ± z sqrt(diag(C))`` with the sandwich covariance
    ``C = (JᵀJ)⁻¹ Jᵀ diag(d²) J (JᵀJ)⁻¹ n / (n − 9)``, ``J`` the distances' Jacobian in
    (centre, radii, rotation) by central differences and ``d`` the distances. It is justified
    when the residuals are independent (the measurement noise; their spread may vary from
    frame to frame) and the fit is well determined.
    ``"bootstrap"``: a block bootstrap over time, which also holds for correlated residuals
    (soft-tissue artefact): the frames are cut into contiguous blocks of ``block_frames``,
    the blocks resampled with replacement ``n_resamples`` times, and each resample refitted by
    :func:`refine_ellipsoid` warm-started from the full fit; percentile intervals.

    Bias correction (``correct_bias``, on by default). In the forearm frame the hand marker's
    noise is mostly the forearm frame's own error (the forearm markers' noise turned into a
    rotation and levered over the 0.25 m to the hand), so it is anisotropic and its components
    normal and tangential to the surface are correlated. The orthogonal-distance fit is then
    biased at second order in the noise, and with thousands of frames that bias is comparable
    with the standard error (on the book's protocol +0.29, +0.07, +0.17 mm against standard
    errors of 0.45, 0.11, 0.16 mm; ``data/README.md``, the coverage study). It is
    estimated by a parametric bootstrap: the noise covariance of every frame is estimated
    from the points' third differences in time (:mod:`wristlib._noise`), Gaussian noise of that
    covariance is added to the fit's closest points in ``bias_pairs`` antithetic pairs (``+z``
    and ``-z``, so that first-order effects cancel), each refitted, and the mean shift of the
    refits is the bias. The intervals are about the corrected estimate. This needs the points
    in time order at a constant rate, with NaN rows left in place.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        The hand marker in the forearm frame, in time order; NaN rows are skipped.
    ellipsoid : Ellipsoid, optional
        The refined fit of the points (default: refined from the Li–Griffiths fit).
    level : float
        Coverage, in (0, 1).
    method : {"jacobian", "bootstrap"}
    n_resamples, block_frames, seed : int
        Of the bootstrap (``seed`` also seeds the bias correction's noise).
    correct_bias : bool
        Estimate the refinement's bias and centre the intervals on the corrected estimate.
    bias_pairs : int
        Antithetic pairs of refits for the bias (with one pair the estimate varies by about
        0.05 of a standard error between seeds: the bias is a deterministic effect of the
        noise, and the pair cancels the first-order part of the added noise).

    Returns
    -------
    EllipsoidInterval

    Raises
    ------
    FitError
        The refinement fails (no interval for a shape the data do not determine), the
        Jacobian is singular, too few blocks to resample (fewer than 10), more than a tenth
        of the bootstrap refits fail, a refit of the bias correction fails, or the points
        have no four consecutive frames to estimate the noise from.
    """
    require(method in ("jacobian", "bootstrap"),
            f"method must be 'jacobian' or 'bootstrap', got {method!r}", FitError)
    require(0 < level < 1, f"level must be in (0, 1), e.g. 0.95; got {level!r}", FitError)
    require(is_count(bias_pairs) and bias_pairs >= 1,
            f"bias_pairs must be a positive integer, got {bias_pairs!r}", FitError)
    prepared = prepare(points, 3, 10, "ellipsoid", "omit")
    if ellipsoid is None:
        ellipsoid = _refine(prepared, _fit_ellipsoid(prepared, 4.0, K_SEARCH_MAX), 200)
    bias = np.zeros(6)
    if correct_bias:
        raw = np.asarray(points, dtype=float)
        try:
            covariance = noise_covariance(raw)[np.isfinite(raw).all(axis=1)]
        except ValueError as err:
            raise FitError(f"no bias correction: {err}; pass correct_bias=False") from None
        bias = _refinement_bias(prepared.points, ellipsoid, covariance, int(bias_pairs), seed)
    if method == "jacobian":
        bounds = _jacobian_interval(prepared, ellipsoid, level)
        n_resamples = 0
    else:
        bounds = _bootstrap_interval(prepared.points, ellipsoid, level, int(n_resamples),
                                     int(block_frames), seed)
    bounds = bounds - bias[:, None]  # rows: centre (3), radii (3)
    return EllipsoidInterval(ellipsoid, bounds[3:], bounds[:3], float(level), method,
                             int(n_resamples), bias[3:], bias[:3])


def _estimate(ellipsoid: Ellipsoid) -> np.ndarray:
    """(6,) what the intervals are about: the centre, then the radii."""
    return np.concatenate([ellipsoid.center, ellipsoid.radii])


def _refinement_bias(points, ellipsoid, covariance, pairs, seed):
    """(6,) mean shift (centre, radii) of refits of noisy copies of the fit's closest points."""
    closest = distance_to_ellipsoid(points, ellipsoid)[1]
    values, vectors = np.linalg.eigh(covariance)
    root = vectors * np.sqrt(np.clip(values, 0.0, None))[:, None, :]
    rng = np.random.default_rng(seed)
    shifts = []
    for _ in range(pairs):
        noise = np.einsum("nij,nj->ni", root, rng.normal(size=closest.shape))
        for sign in (1.0, -1.0):
            try:
                refit = refine_ellipsoid(closest + sign * noise, ellipsoid)
            except FitError as err:
                raise FitError(f"the bias correction's refit failed ({err}): the points do "
                               f"not determine the ellipsoid well enough for an interval; "
                               f"pass correct_bias=False to see the uncorrected one") from None
            shifts.append(_estimate(refit) - _estimate(ellipsoid))
    return np.mean(shifts, axis=0)


def _jacobian_interval(prepared, ellipsoid, level):
    from scipy.stats import norm

    points = prepared.points
    J = _distance_jacobian(points, ellipsoid, 1e-6 * prepared.scale)
    residuals = distance_to_ellipsoid(points, ellipsoid)[0]
    scale = np.linalg.norm(J, axis=0)
    Js = J / scale
    normal = Js.T @ Js
    if np.linalg.cond(normal) > 1e12:
        raise FitError("the distances' Jacobian is singular: the points do not determine "
                       "the ellipsoid, so it has no interval")
    # The sandwich (heteroscedasticity-consistent) covariance, not s² (JᵀJ)⁻¹: in the forearm
    # frame the hand marker's error is its own noise plus the forearm markers' noise levered
    # over 0.1-0.2 m, so the residuals' spread varies with the posture. (On the book's
    # captures both give the same coverage: data/coverage_study.json.)
    inverse = np.linalg.inv(normal)
    meat = (Js * residuals[:, None] ** 2).T @ Js * len(points) / (len(points) - 9)
    covariance = inverse @ meat @ inverse / np.outer(scale, scale)
    half = norm.ppf((1 + level) / 2) * np.sqrt(np.diag(covariance))[:6]
    return np.column_stack([_estimate(ellipsoid) - half, _estimate(ellipsoid) + half])


def _bootstrap_interval(points, ellipsoid, level, n_resamples, block, seed):
    starts = np.arange(0, len(points), block)
    if len(starts) < 10:
        raise FitError(f"{len(starts)} blocks of {block} frames are too few to resample; "
                       f"use shorter blocks or a longer capture")
    rng = np.random.default_rng(seed)
    refits = []
    for _ in range(n_resamples):
        picked = rng.choice(starts, size=len(starts))
        idx = np.concatenate([np.arange(s, min(s + block, len(points))) for s in picked])
        try:
            refits.append(_estimate(refine_ellipsoid(points[idx], ellipsoid)))
        except FitError:
            pass  # counted as failed below
    failed = n_resamples - len(refits)
    if failed > n_resamples / 10:
        raise FitError(f"{failed} of {n_resamples} bootstrap refits failed: the points do not "
                       f"determine the ellipsoid well enough for an interval")
    tail = 100 * (1 - level) / 2
    return np.percentile(refits, [tail, 100 - tail], axis=0).T


def fit_sphere(points, method: str = "geometric", *, nan_policy: str = "raise") -> Sphere:
    """The least-squares sphere of Section 5 (the ball joint compared with the ellipsoid).

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 4
    method : {"geometric", "algebraic"}
        ``"algebraic"`` solves the linear problem ``|x|^2 = 2 c . x + (r^2 - |c|^2)`` (Kasa's
        fit); ``"geometric"`` then minimises the orthogonal distances ``|x - c| - r``
        (Levenberg–Marquardt from the algebraic fit).
    nan_policy : {"raise", "omit"}

    Returns
    -------
    Sphere
        With the orthogonal-distance residuals ``rms`` and ``max_abs``.

    Raises
    ------
    FitError
        Wrong shape, NaN, fewer than 4 points, points on a line or a plane.
    """
    require(method in ("geometric", "algebraic"),
            f"method must be 'geometric' or 'algebraic', got {method!r}", FitError)
    prepared = prepare(points, 3, 4, "sphere", nan_policy)
    unit = prepared.unit
    system = np.column_stack([2 * unit, np.ones(len(unit))])
    solution, *_ = np.linalg.lstsq(system, np.sum(unit**2, axis=1), rcond=None)
    center = solution[:3]
    radius_sq = solution[3] + center @ center
    require(radius_sq > 0, "the algebraic sphere fit has no real radius: the points are not "
            "near a sphere", FitError)
    radius = np.sqrt(radius_sq)
    if method == "geometric":
        def residuals(p):
            return np.linalg.norm(unit - p[:3], axis=1) - p[3]

        def jacobian(p):
            offset = unit - p[:3]
            norm = np.linalg.norm(offset, axis=1, keepdims=True)
            return np.column_stack([-offset / np.where(norm > 0, norm, 1.0),
                                    -np.ones(len(unit))])

        result = least_squares(residuals, np.append(center, radius), jac=jacobian, method="lm",
                               xtol=1e-14, ftol=1e-14, gtol=1e-14)
        center, radius = result.x[:3], abs(result.x[3])
    sphere = Sphere(center=prepared.mean + prepared.scale * center,
                    radius=prepared.scale * radius, n_points=len(unit),
                    n_dropped=prepared.n_dropped, method=method)
    return pending_residuals(sphere, prepared)
