"""Checking and normalising the point clouds that the fits receive.

Every fit goes through :func:`prepare`: it refuses what cannot be fitted with a message that
says what is wrong (:class:`~wristlib.fit.FitError`), drops NaN rows only when asked, and
centres and scales the points so that the design matrices are well conditioned. Raw
laboratory coordinates, say 2 m from the origin with a 5 cm spread, lose about eight digits
in ``x**2`` otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._direct import tall_r_factor
from ._shapes import FitError, _query

NAN_POLICIES = ("raise", "omit")

# Relative size of the smallest singular value of the centred cloud below which the points
# are treated as lying on a plane (or a line): float64 data on a true plane gives ~1e-16,
# a real surface patch of a few millimetres on a 10 cm joint gives ~1e-2.
FLAT_TOLERANCE = 1e-9
# Relative singular value of the points above which their Gram matrix decides the flatness
# test alone: it carries singular values to about 1e-8 of the largest.
_GRAM_FLOOR = 1e-6


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


@dataclass(frozen=True)
class Prepared:
    """Points centred and scaled: ``points = mean + scale * unit``."""

    points: np.ndarray  # (n, dim), the finite rows as given
    unit: np.ndarray  # (n, dim), RMS distance from the origin 1
    mean: np.ndarray  # (dim,)
    scale: float
    n_dropped: int


def prepare(points, dim: int, min_points: int, what: str, nan_policy: str = "raise",
            *, allow_flat: bool = False) -> Prepared:
    """Validate ``points`` (n, dim) for fitting ``what`` and normalise them.

    Parameters
    ----------
    points : array_like, shape (n, dim)
    dim : int
        2 for an ellipse, 3 for an ellipsoid or a sphere.
    min_points : int
        The number of free parameters of the shape: fewer points cannot determine it.
    what : str
        Name of the shape, for the messages.
    nan_policy : {"raise", "omit"}
        ``"raise"`` refuses rows with NaN or infinity; ``"omit"`` drops them and counts them.
    allow_flat : bool
        Accept points on a hyperplane (in 2D a line is the degenerate case; never allowed).

    Raises
    ------
    FitError
        Wrong shape, non-numeric or complex, NaN (with ``"raise"``), too few (distinct)
        points, points on a line or a plane.
    """
    if nan_policy not in NAN_POLICIES:
        raise FitError(f"nan_policy must be one of {NAN_POLICIES}, got {nan_policy!r}")
    array = rows(points, dim, f"points for the {what} fit")
    n_bad = 0
    if not np.isfinite(array).all():
        finite = np.isfinite(array).all(axis=1)
        n_bad = len(array) - int(np.count_nonzero(finite))
        if nan_policy == "raise":
            raise FitError(f"{n_bad} of {len(array)} rows contain NaN or infinity (marker "
                           f"drop-outs?); drop them, e.g. "
                           f"points[np.isfinite(points).all(axis=1)], or pass nan_policy='omit'")
        array = array[finite]
    n = len(array)
    if n < min_points:
        raise FitError(f"{_article(what)} {what} has {min_points} free parameters, so it needs "
                       f"at least {min_points} points; got {n}"
                       + (f" after dropping {n_bad} rows with NaN" if n_bad else ""))
    _check_distinct(array, min_points, what)
    if np.abs(array).max() > 1e100:
        raise FitError(f"coordinates up to {np.max(np.abs(array)):.3g} cannot be squared in "
                       f"floating point; are the points in metres?")
    # (A BLAS mean would be faster, but its rounding differs, and the stored comparisons
    # are sensitive to it at their nine digits.)
    mean = array.mean(axis=0)
    centred = array - mean
    scale = float(np.sqrt(np.mean(np.sum(centred**2, axis=1))))
    if scale == 0 or not np.isfinite(scale):
        raise FitError(f"all {n} points coincide: {_article(what)} {what} cannot be fitted to "
                       f"one point")
    unit = centred / scale
    _check_spread(unit, dim, what, allow_flat)
    return Prepared(points=array, unit=unit, mean=mean, scale=scale, n_dropped=n_bad)


def rows(points, dim: int, name: str) -> np.ndarray:
    """``points`` as real floats of shape (n, ``dim``), or a FitError naming them ``name``."""
    if np.iscomplexobj(points):
        raise FitError(f"{name} must be real numbers, got complex ones")
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as err:
        raise FitError(f"{name} must be numbers: {err}") from None
    if array.ndim != 2 or array.shape[1] != dim:
        raise FitError(f"{name} must have shape (n, {dim}), got {array.shape}")
    return array


def _check_distinct(array: np.ndarray, min_points: int, what: str) -> None:
    """Refuse fewer than ``min_points`` distinct rows.

    Repeated rows (a marker frozen by a tracker, a copied block) add no information: the
    shape must be determined by distinct points, or the fit returns one of a whole family of
    curves with a residual of zero. The first rows nearly always settle it (as raw bytes,
    cheaply; ``+ 0.0`` makes -0.0 the same as 0.0); only when they do not is the whole cloud
    sorted.
    """
    head = np.ascontiguousarray(array[:4 * min_points] + 0.0)
    distinct = len(np.unique(head.view(np.dtype((np.void, head.itemsize * head.shape[1])))))
    if distinct < min_points:
        distinct = len(np.unique(array, axis=0))
    if distinct == 1:
        raise FitError(f"all {len(array)} points coincide: {_article(what)} {what} cannot be "
                       f"fitted to one point")
    if distinct < min_points:
        raise FitError(f"only {distinct} distinct points among {len(array)}; {_article(what)} "
                       f"{what} has {min_points} free parameters, so it needs at least "
                       f"{min_points} distinct points")


def _check_spread(unit: np.ndarray, dim: int, what: str, allow_flat: bool) -> None:
    """Refuse points on a line (or, in 3D unless ``allow_flat``, a plane).

    The singular values of the points come from their Gram matrix when it leaves no doubt
    (relative values above :data:`_GRAM_FLOOR`: the Gram matrix carries them to ~1e-8), and
    otherwise from the triangular factor of the points themselves (cheap; see there).
    """
    singular = np.sqrt(np.clip(np.linalg.eigvalsh(unit.T @ unit)[::-1], 0.0, None))
    ratio = singular / singular[0]
    if ratio[-1] < _GRAM_FLOOR:
        singular = np.linalg.svd(tall_r_factor(unit), compute_uv=False)
        ratio = singular / singular[0]
    if dim >= 2 and ratio[1] < FLAT_TOLERANCE:
        raise FitError(f"the points lie on a line (singular values of the centred points "
                       f"{singular}); {_article(what)} {what} needs points spread over a "
                       + ("curve" if dim == 2 else "surface"))
    if dim == 3 and not allow_flat and ratio[2] < FLAT_TOLERANCE:
        raise FitError(f"the points lie on a plane (relative thickness {ratio[2]:.2g}); an "
                       f"{what} through them is not unique. Record motion that leaves the "
                       f"plane (e.g. both flexion-extension and radial-ulnar deviation)")


def as_query_points(points, dim: int) -> np.ndarray:
    """Points for a distance query: shape (..., dim), any number of leading axes; NaN allowed.

    The same check as a shape's own evaluation points (a :class:`WristlibError`, a ValueError).
    """
    return _query(points, dim)
