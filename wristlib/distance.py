"""Exact signed distances and closest points to an ellipse, an ellipsoid and a sphere.

After D. Eberly, *Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid*
(Geometric Tools, 2013): in the shape's own frame, reflected into the first octant, the
closest point is ``x_i = r_i y_i / (s + r_i)`` with ``r_i = (e_i / e_min)^2`` and ``s`` the
unique root of the secular function

    g(s) = sum_i (r_i z_i / (s + r_i))^2 - 1,        z_i = y_i / e_i,

on a bracket where ``g`` is monotone, found by bisection down to adjacent floating-point
numbers (here accelerated by Newton steps that never leave the bracket, see
:func:`_solve_secular`). Points on the coordinate planes are handled separately (there the
root may leave the bracket, and the closest point of an interior point may lie off the
plane), which is what makes the method robust: the centre, the axes, the surface and points
far away all come out exact to rounding.

One change from Eberly's text: the bisection runs on ``t = s + 1`` with the offsets
``r_i - 1 = (e_i^2 - e_min^2) / e_min^2`` computed directly. For a point inside and very near
a principal plane the root is ``s = -1 + t`` with a tiny ``t``; in ``s`` that difference is
lost to rounding (``s + 1`` has no correct digits), in ``t`` it keeps full relative precision.

Distances are signed: negative inside, zero on the surface, positive outside, in the units of
the points. All functions are vectorised over leading axes; a row with NaN gives NaN.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from ._shapes import Ellipse, Ellipsoid, Sphere, as_query_points
from .errors import WristlibError

__all__ = ["distance_to_ellipse", "distance_to_ellipsoid", "distance_to_sphere"]

# Eberly's bound on bisection steps for float64, enough to reach adjacent floats from any
# bracket; with the Newton steps below, 5–15 steps suffice and finished points leave.
_MAX_STEPS = 1100
_EPS = np.finfo(float).eps


def _solve_secular(numerators: np.ndarray, offsets: np.ndarray, t0: np.ndarray,
                   t1: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Root of ``F(t) = sum_i (n_i / (t + d_i))^2 = 1`` in ``[t0, t1]``, per row.

    ``numerators`` has shape (m, k) and ``offsets`` ``d`` shape (k,), ``d >= 0`` and
    ``t0 > 0``, so no denominator vanishes; ``F`` decreases in ``t``. Eberly's bisection,
    accelerated: each step is a Newton step on ``H(t) = F(t)^(-1/2)``, which is exactly linear
    in ``t`` when one term dominates and nearly so otherwise, unless that step would leave the
    current bracket, in which case it is a bisection. A row is done when its step is below
    rounding or its bracket has shrunk to adjacent floats; finished rows leave the arrays.
    The steps start at ``t``, a point of the bracket; ``t0``, ``t1`` and ``t`` (float arrays
    (m,)) are overwritten.
    """
    root = np.empty(len(t))
    index = np.arange(len(t))
    columns = [np.ascontiguousarray(numerators[:, i]) for i in range(numerators.shape[1])]
    for _ in range(_MAX_STEPS):
        if index.size == 0:
            break
        with np.errstate(over="ignore", invalid="ignore"):
            # For a point almost on a principal plane, t starts near 0 and a term of F can
            # overflow: then F = inf > 1 places t left of the root, correctly, and the Newton
            # step is NaN, which the bracket test below turns into a bisection.
            F, G = _secular_terms(columns, offsets, t)
            # Newton on H - 1: t + (1 - H) / H' with H' = F^(-3/2) G.
            step = (np.sqrt(F) - 1.0) * F / G
        # F > 1 (H < 1): t is left of the root; F < 1: right of it.
        np.copyto(t0, t, where=F >= 1)
        np.copyto(t1, t, where=F <= 1)
        new = t + step
        middle = 0.5 * (t0 + t1)
        # A Newton step below rounding ends the row: from the left of the root Newton
        # converges monotonically, and its last step may land on t0, which must not restart
        # a bisection of the whole bracket (30 more steps on a quarter of a cap's points).
        small = np.abs(step) <= 2 * _EPS * t
        t = np.where(~((new > t0) & (new < t1)) & ~small, middle, new)  # outside: bisect
        done = small | (middle == t0) | (middle == t1)
        if done.any():
            root[index[done]] = t[done]
            keep = ~done
            index, t, t0, t1 = index[keep], t[keep], t0[keep], t1[keep]
            columns = [column[keep] for column in columns]
    root[index] = t
    return root


def _secular_terms(columns, offsets, t):
    """``F(t) = Σ (n_i / (t + d_i))²`` and ``G(t) = Σ n_i² / (t + d_i)³``, per row."""
    F = G = 0.0
    for column, offset in zip(columns, offsets, strict=True):
        shifted = t + offset
        term = column / shifted
        term *= term
        F = F + term
        G = G + term / shifted
    return F, G


def _secular_closest(e: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Closest point for points ``y > 0`` (m, k) on the ellipse/ellipsoid ``e`` (descending)."""
    e_min = e[-1]
    z = y / e
    g = _sum_columns(z**2) - 1.0
    offsets = (e**2 - e_min**2) / e_min**2
    ratios = (e / e_min) ** 2
    numerators = z * ratios
    # t = z_min makes the last term 1 (g >= 0); t = 1 (s = 0) is the surface itself, which
    # bounds the root from above for inside points and from below for outside points; |n|
    # bounds it for outside points. The points of a fit lie near the surface, so Newton
    # starts at t = 1: two or three steps instead of the five to nine from z_min.
    lower = np.where(g < 0, z[:, -1], np.maximum(z[:, -1], 1.0))
    # |n| without overflow (Eberly's RobustLength): its largest entry (> 0, since y > 0) times
    # the norm of n over that entry.
    big = np.max(numerators, axis=-1)
    upper = np.where(g < 0, 1.0, big * np.sqrt(_sum_columns((numerators / big[:, None]) ** 2)))
    t = _solve_secular(numerators, offsets, lower, upper, np.clip(1.0, lower, upper))
    t = np.where(g == 0, 1.0, t)
    return ratios * y / (t[:, None] + offsets)


def _sum_columns(v: np.ndarray) -> np.ndarray:
    """``v.sum(axis=1)`` for an (m, k) array with small k, column by column (faster)."""
    total = v[:, 0].copy()
    for i in range(1, v.shape[1]):
        total += v[:, i]
    return total


def _octant(e: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Closest point on the ellipse or ellipsoid with semi-axes ``e`` (descending, > 0) to
    points ``y >= 0`` (m, k); ``k = 1`` is the end of a segment, the case of a point on the
    major axis of an ellipse beyond its evolute."""
    if len(e) == 1:
        return np.full_like(y, e[0])
    positive = y > 0
    interior = positive.all(axis=1)
    if interior.all():  # the common case: no point on a principal plane
        return _secular_closest(e, y)
    x = np.zeros_like(y)
    x[interior] = _secular_closest(e, y[interior])
    # y_last > 0 with zeros among the others: the closest point keeps those coordinates 0 and
    # is the closest point of the shape spanned by the other axes.
    for keep in np.unique(positive[~interior & positive[:, -1]], axis=0):
        rows = np.flatnonzero(np.all(positive == keep, axis=1))
        x[np.ix_(rows, keep)] = _octant(e[keep], y[np.ix_(rows, keep)])
    # y_last == 0: an interior point near that plane may have its closest point off the plane.
    idx = np.flatnonzero(~positive[:, -1])
    d = e[:-1] ** 2 - e[-1] ** 2
    n = e[:-1] * y[idx, :-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        xde = np.where(d > 0, n / d, np.inf)
    discr = 1.0 - xde[:, 0] ** 2
    for column in xde[:, 1:].T:
        discr -= column**2
    off_plane = np.all(n < d, axis=1) & (discr > 0)
    x[idx[off_plane], :-1] = e[:-1] * xde[off_plane]
    x[idx[off_plane], -1] = e[-1] * np.sqrt(discr[off_plane])
    x[idx[~off_plane], :-1] = _octant(e[:-1], y[idx[~off_plane], :-1])
    return x


def _closest_in_frame(local: np.ndarray, semi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance and closest point for points ``local`` (m, k) in the shape's frame."""
    order = np.argsort(-semi, kind="stable")
    sorted_already = np.array_equal(order, np.arange(len(semi)))  # a fit's radii usually are
    e = semi[order]
    y = local if sorted_already else local[:, order]
    x = _octant(e, np.abs(y))
    x[y < 0] *= -1.0
    if not sorted_already:
        x = x[:, np.argsort(order)]
    dist = np.sqrt(_sum_columns((local - x) ** 2))
    inside = _sum_columns((local / semi) ** 2) < 1.0
    return np.where(inside, -dist, dist), x


# What each function needs of its shape, and the function that takes a shape of each kind.
_NEEDS = {"ellipsoid": ("center", "radii", "axes"), "ellipse": ("center", "semi_axes", "axes"),
          "sphere": ("center", "radius")}
_SHAPES = (Ellipsoid, Ellipse, Sphere)  # the one for each: distance_to_<class name, lower case>


def _an(word: str) -> str:
    return f"{'an' if word[:1].lower() in 'aeiou' else 'a'} {word}"


def _shape_fields(shape, kind: str, dim: int) -> list[np.ndarray]:
    """The fields of ``shape`` that ``distance_to_<kind>`` uses, checked.

    Objects of the package's own classes were checked when they were made. Duck-typed ones
    are checked here: a negative radius or axes that are not orthonormal would otherwise give
    a distance that is silently wrong (axes 2 I turned a distance of 1 into 3).
    """
    needs = _NEEDS[kind]
    missing = [name for name in needs if not hasattr(shape, name)]
    if missing:
        other = type(shape) in _SHAPES and f"distance_to_{type(shape).__name__.lower()}"
        wanted = _an(kind.capitalize())
        hint = (f"; for {_an(type(shape).__name__)} call {other}" if other else
                f"; pass {wanted} (or an object with {', '.join(needs)})")
        raise WristlibError(f"{kind} must be {wanted}, got {type(shape).__name__} without "
                            f"{', '.join(missing)}{hint}")
    if isinstance(shape, _SHAPES):
        return [getattr(shape, name) for name in needs]
    center = _checks.shaped(shape.center, (dim,), f"the {kind}'s center", "metres", leading=0)
    size = _checks.lengths(getattr(shape, needs[1]), (dim,) if kind != "sphere" else (),
                           f"the {kind}'s {needs[1]}", "finite and positive lengths")
    if kind == "sphere":
        return [center, float(size)]
    axes = _checks.shaped(shape.axes, (dim, dim), f"the {kind}'s axes", "unit axis directions",
                          leading=0)
    _checks.require(np.allclose(axes.T @ axes, np.eye(dim), atol=1e-9), f"the {kind}'s axes "
                    f"must be a {dim}x{dim} matrix with orthonormal columns (the unit axis "
                    f"directions); got {axes.tolist()}")
    return [center, size, axes]


def _distance_to_quadric(points, center, semi, axes, dim):
    points = as_query_points(points, dim)
    flat = points.reshape(-1, dim)
    finite = np.all(np.isfinite(flat), axis=1)
    signed = np.full(len(flat), np.nan)
    closest = np.full_like(flat, np.nan)
    # semi: float arrays, from the shape's class or _checks.lengths
    signed[finite], x_local = _closest_in_frame((flat[finite] - center) @ axes, semi)
    closest[finite] = center + x_local @ axes.T
    return signed.reshape(points.shape[:-1]), closest.reshape(points.shape)


def distance_to_ellipsoid(points, ellipsoid: Ellipsoid) -> tuple[np.ndarray, np.ndarray]:
    """Signed orthogonal distance and closest point from points to an ellipsoid.

    Parameters
    ----------
    points : array_like, shape (..., 3)
        In the units of the ellipsoid (metres in wristlib). Rows with NaN give NaN.
    ellipsoid : Ellipsoid
        Or any object with ``center`` (3,), ``radii`` (3,, positive) and ``axes`` (3, 3,
        orthonormal columns).

    Returns
    -------
    signed_distance : ndarray, shape (...,)
        Negative inside, zero on the surface, positive outside.
    closest_point : ndarray, shape (..., 3)
        The nearest point of the surface. For a point with several nearest points (the
        centre of a sphere, a point on the medial axis), one of them.

    Raises
    ------
    WristlibError
        If ``ellipsoid`` is not an ellipsoid (for instance a Sphere's function was meant, or
        ``None``), or a duck-typed one has a bad centre, radii or axes.
    """
    return _distance_to_quadric(points, *_shape_fields(ellipsoid, "ellipsoid", 3), 3)


def distance_to_ellipse(points, ellipse: Ellipse) -> tuple[np.ndarray, np.ndarray]:
    """Signed orthogonal distance and closest point from points in the plane to an ellipse.

    Parameters
    ----------
    points : array_like, shape (..., 2)
    ellipse : Ellipse
        Or any object with ``center`` (2,), ``semi_axes`` (2,, positive) and ``axes`` (2, 2,
        orthonormal columns).

    Returns
    -------
    signed_distance : ndarray, shape (...,)
        Negative inside.
    closest_point : ndarray, shape (..., 2)

    Raises
    ------
    WristlibError
        If ``ellipse`` is not an ellipse, as for :func:`distance_to_ellipsoid`.
    """
    return _distance_to_quadric(points, *_shape_fields(ellipse, "ellipse", 2), 2)


def distance_to_sphere(points, sphere: Sphere) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance and closest point from points to a sphere (the ball joint).

    Parameters
    ----------
    points : array_like, shape (..., 3)
        Rows with NaN or infinity give NaN.
    sphere : Sphere
        Or any object with ``center`` (3,) and a positive ``radius``.

    Returns
    -------
    signed_distance : ndarray, shape (...,)
        ``|x - c| - radius``: negative inside.
    closest_point : ndarray, shape (..., 3)
        ``c + radius (x - c) / |x - c|``; for the centre itself, the point on the +x axis.

    Raises
    ------
    WristlibError
        If ``sphere`` is not a sphere (an Ellipsoid belongs to :func:`distance_to_ellipsoid`),
        or a duck-typed one has a bad centre or radius.
    """
    points = as_query_points(points, 3)
    center, radius = _shape_fields(sphere, "sphere", 3)
    offset = points - center
    # A row with NaN or infinity gives NaN, as for the ellipsoid: |inf| - r = inf with a
    # closest point of (nan, 0, 0) is neither a distance nor a point.
    offset = np.where(np.all(np.isfinite(offset), axis=-1)[..., None], offset, np.nan)
    norm = np.linalg.norm(offset, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):  # at the centre, replaced by +x
        direction = np.where((norm == 0)[..., None], np.array([1.0, 0.0, 0.0]),
                             offset / norm[..., None])
    return norm - radius, center + radius * direction
