"""Checking and normalising the point clouds that the fits receive.

Every fit goes through :func:`prepare`: it refuses what cannot be fitted with a message that
says what is wrong (:class:`~wristlib.fit.FitError`), drops NaN rows only when asked, and
centres and scales the points so that the design matrices are well conditioned. Raw
laboratory coordinates, say 2 m from the origin with a 5 cm spread, lose about eight digits
in ``x**2`` otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import require
from ._direct import _GRAM_FLOOR, tall_r_factor
from ._shapes import FitError, _eigh

NAN_POLICIES = ("raise", "omit")

# Relative size of the smallest singular value of the centred cloud below which the points
# are treated as lying on a plane (or a line): float64 data on a true plane gives ~1e-16,
# a real surface patch of a few millimetres on a 10 cm joint gives ~1e-2.
FLAT_TOLERANCE = 1e-9


# The direction of the projections in _check_distinct (any with unrelated components).
_KEY = np.array([1.0, np.sqrt(2.0), np.sqrt(3.0)])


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
            spread: bool = True) -> Prepared:
    """Validate ``points`` (n, dim) for fitting ``what`` and normalise them.

    The coordinates are copied once into rows (``dim`` x n, contiguous), where the sums, the
    centring, the Gram matrix of the spread test and the fits' design matrices are single
    passes; ``unit`` is the transposed view of those rows. NaN or infinity anywhere makes a
    coordinate's sum non-finite, so the rows are inspected one by one only then.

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
    spread : bool
        False leaves the test for points on a line or a plane to the caller, who runs it
        (:func:`checked_scatter`) before anything else can fail: an algebraic fit has the
        Gram matrix of the points as a block of its scatter matrix.

    Raises
    ------
    FitError
        Wrong shape, non-numeric or complex, NaN (with ``"raise"``), too few (distinct)
        points, points on a line or a plane.
    """
    require(nan_policy in NAN_POLICIES,
            f"nan_policy must be one of {NAN_POLICIES}, got {nan_policy!r}", FitError)
    array = rows(points, dim, f"points for the {what} fit")
    coordinates = array.T.copy()
    total = coordinates.sum(axis=1)
    n_bad = 0
    if not math.isfinite(sum(total.tolist())):
        finite = np.isfinite(array).all(axis=1)
        n_bad = len(array) - int(np.count_nonzero(finite))
        require(nan_policy == "omit" or n_bad == 0,
                f"{n_bad} of {len(array)} rows contain NaN or infinity (marker drop-outs?); "
                f"drop them, e.g. points[np.isfinite(points).all(axis=1)], or pass "
                f"nan_policy='omit'", FitError)
        array = array[finite]
        coordinates = array.T.copy()
        total = coordinates.sum(axis=1)
    n = len(array)
    require(n >= min_points, f"{_article(what)} {what} has {min_points} free parameters, so "
            f"it needs at least {min_points} points; got {n}"
            + (f" after dropping {n_bad} rows with NaN" if n_bad else ""), FitError)
    _check_distinct(array, min_points, what)
    mean = total / n
    coordinates -= mean[:, None]
    with np.errstate(over="ignore", invalid="ignore"):  # huge coordinates are refused below
        # The RMS distance from the mean, added up point by point: the geometric sphere stops
        # on its cost's relative change, free to about 1e-9 of itself, and the stored
        # comparisons (data/compare_*.json, to nine digits) follow the last digit of the scale.
        scale = math.sqrt((coordinates * coordinates).sum(axis=0).sum() / n)
    # |x| <= |mean| + sqrt(n) scale bounds every coordinate; only past it are they searched.
    if not max(map(abs, mean.tolist())) + math.sqrt(n) * scale <= 1e100:
        largest = float(np.max(np.abs(array)))
        require(largest <= 1e100, f"coordinates up to {largest:.3g} cannot be squared in "
                f"floating point; are the points in metres?", FitError)
    require(scale > 0, f"all {n} points coincide: {_article(what)} {what} cannot be fitted to "
            f"one point", FitError)
    coordinates /= scale
    if spread:
        _check_spread(coordinates @ coordinates.T, coordinates, what)
    return Prepared(points=array, unit=coordinates.T, mean=mean, scale=scale, n_dropped=n_bad)


def rows(points, dim: int, name: str) -> np.ndarray:
    """``points`` as real floats of shape (n, ``dim``), or a FitError naming them ``name``."""
    require(not np.iscomplexobj(points), f"{name} must be real numbers, got complex ones",
            FitError)
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as err:
        raise FitError(f"{name} must be numbers: {err}") from None
    require(array.ndim == 2 and array.shape[1] == dim,
            f"{name} must have shape (n, {dim}), got {array.shape}", FitError)
    return array


def _check_distinct(array: np.ndarray, min_points: int, what: str) -> None:
    """Refuse fewer than ``min_points`` distinct rows.

    Repeated rows (a marker frozen by a tracker, a copied block) add no information: the
    shape must be determined by distinct points, or the fit returns one of a whole family of
    curves with a residual of zero. The first rows nearly always settle it, cheaply: equal rows
    have equal projections on a fixed direction, so distinct projections count distinct rows
    (or fewer, when two rows happen to project alike); only when they are too few is the whole
    cloud sorted.
    """
    distinct = len(set((array[:4 * min_points] @ _KEY[:array.shape[1]]).tolist()))
    if distinct < min_points:
        distinct = len(np.unique(array, axis=0))
    require(distinct > 1, f"all {len(array)} points coincide: {_article(what)} {what} cannot "
            f"be fitted to one point", FitError)
    require(distinct >= min_points, f"only {distinct} distinct points among {len(array)}; "
            f"{_article(what)} {what} has {min_points} free parameters, so it needs at least "
            f"{min_points} distinct points", FitError)


def checked_scatter(prepared: Prepared, design_matrix, linear: int, what: str):
    """``D = design_matrix(prepared.unit)`` (n, m) and ``D^T D``, after the spread test that
    ``prepare(..., spread=False)`` left: columns ``linear`` to ``linear + dim`` of ``D`` are
    the points times a constant, so that block of ``D^T D`` is their Gram matrix."""
    design = design_matrix(prepared.unit)
    scatter = design.T @ design
    block = slice(linear, linear + prepared.unit.shape[1])
    _check_spread(scatter[block, block], prepared.unit.T, what)
    return design, scatter


def _check_spread(gram: np.ndarray, coordinates: np.ndarray, what: str) -> None:
    """Refuse points on a line (or, in 3D, a plane).

    The singular values of the points come from their Gram matrix ``gram`` when it leaves no
    doubt (relative values above :data:`_GRAM_FLOOR`: the Gram matrix carries them to ~1e-8),
    and otherwise from the triangular factor of the ``coordinates`` (dim x n) themselves.
    """
    singular = [math.sqrt(max(value, 0.0)) for value in _eigh(gram, False).tolist()[::-1]]
    if singular[-1] < _GRAM_FLOOR * singular[0]:
        singular = np.linalg.svd(tall_r_factor(coordinates.T), compute_uv=False).tolist()
    ratio = [value / singular[0] for value in singular]
    if ratio[1] < FLAT_TOLERANCE:  # (not require: the message prints an array, which is slow)
        shown = ", ".join(f"{value:.3g}" for value in singular)
        raise FitError(f"the points lie on a line (singular values of the centred points "
                       f"[{shown}]); {_article(what)} {what} needs points spread over a "
                       + ("curve" if len(gram) == 2 else "surface"))
    require(ratio[-1] >= FLAT_TOLERANCE, f"the points lie on a plane (relative thickness "
            f"{ratio[-1]:.2g}); {_article(what)} {what} through them is not unique. Record "
            f"motion that leaves the plane (e.g. both flexion-extension and radial-ulnar "
            f"deviation)", FitError)
