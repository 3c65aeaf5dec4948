"""The result types of the fits (ellipse, ellipsoid, sphere) and their implicit equations.

An :class:`Ellipsoid` is held both ways the paper needs it: geometrically (centre, radii,
axes) for the joint of Section 4, and as the ten coefficients of the quadric, eq. (2), in
the order of eq. (3), for the fit of Section 3. The coefficients are scaled so that the
implicit function is ``F(center) = -1``: then ``F < 0`` inside, ``F = 0`` on the surface and
``F > 0`` outside, whatever the units. Radii are sorted longest first, which is the order the
paper reports (11.0, 7.73, 6.14 cm), and the axes form a right-handed frame.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, fields
from functools import cached_property

import numpy as np
from scipy.linalg import lapack

from . import _checks
from .errors import FitError, WristlibError


def as_query_points(points, dim: int) -> np.ndarray:
    """Points at which to evaluate a shape or its distance: shape (..., dim) of real numbers,
    any number of leading axes, NaN and infinity allowed; else a WristlibError."""
    array = _checks.real_array(points, "points", "positions in the shape's units")
    if array.ndim == 0 or array.shape[-1] != dim:
        raise WristlibError(f"points must have shape (..., {dim}), got {array.shape}")
    return array


def _frozen(array) -> np.ndarray:
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


def _canonical_axes(axes: np.ndarray) -> np.ndarray:
    """Fix the sign ambiguity of 3D eigenvectors: the largest component of each of the first
    two columns is positive and the third is their cross product (a right-handed frame)."""
    # In Python floats: on 3 x 3, numpy's per-call cost is most of the time (np.cross alone
    # takes 20 µs); the products are np.cross's, term by term.
    u, v, _ = np.asarray(axes, dtype=float).T.tolist()
    u = [-x for x in u] if max(u, key=abs) < 0 else u
    v = [-x for x in v] if max(v, key=abs) < 0 else v
    return np.array([u, v, [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                            u[0] * v[1] - u[1] * v[0]]]).T


def _eigh(a: np.ndarray, vectors: bool = True):
    """``numpy.linalg.eigh`` of a small symmetric matrix, by LAPACK's ``dsyevd`` directly.

    A fit solves several 3 x 3 to 6 x 6 eigenproblems, and numpy's wrapper costs three times
    the solve itself.
    """
    values, v, info = lapack.dsyevd(a, compute_v=vectors)
    if info:
        raise np.linalg.LinAlgError(f"the symmetric eigensolver did not converge ({info})")
    return (values, v) if vectors else values


class _Shape:
    """What the three result types share: their JSON form and the implicit function."""

    def as_dict(self) -> dict:
        """JSON-ready description (lists of floats, SI units)."""
        return {f.name: (value.tolist() if isinstance(value := getattr(self, f.name), np.ndarray)
                         else value) for f in fields(self)}

    def _residuals(self, points: np.ndarray) -> np.ndarray:
        """Signed orthogonal distances of ``points`` (n, dim), by the shape's own function."""
        from . import distance  # distance builds on this module

        return getattr(distance, f"distance_to_{type(self).__name__.lower()}")(points, self)[0]

    def _implicit(self, points, semi: np.ndarray) -> np.ndarray:
        local = (as_query_points(points, len(semi)) - self.center) @ self.axes / semi
        return np.sum(local**2, axis=-1) - 1.0


class _Residual:
    """A residual field (``rms``, ``max_abs``) of a fitted shape, computed when first read.

    The exact orthogonal distances of the fitted points take most of a fit's time (far more
    than the algebraic fit), and many callers never look at them. A fit leaves both fields
    unset and keeps its prepared points (:func:`pending_residuals`); the first read of either
    computes both, once, from the shape's own ``_residuals(points)``. A value given to the
    constructor is kept as given.
    """

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return float("nan")  # the dataclass default: "not fitted"
        if self.name not in obj.__dict__:
            distances = obj._residuals(obj.__dict__["_prepared"].points)
            obj.__dict__["rms"] = float(np.sqrt(np.mean(distances**2)))
            obj.__dict__["max_abs"] = float(np.max(np.abs(distances)))
        return obj.__dict__[self.name]

    def __set__(self, obj, value):
        obj.__dict__[self.name] = value


def _derived_coefficients(coefficients):
    """The ``coefficients`` field of a shape, ``coefficients(shape)`` computed when first read:
    a fit builds its result from the geometry, and most callers never read them."""
    return field(init=False, repr=False,
                 default=cached_property(lambda shape: _frozen(coefficients(shape))))


def _quadric_coefficients(ellipsoid: Ellipsoid) -> np.ndarray:
    """The coefficients of eq. (2) in the order of eq. (3), -1 at the centre."""
    A, center = ellipsoid.shape_matrix, ellipsoid.center
    b = -A @ center
    return np.concatenate([A[[0, 1, 2, 1, 0, 0], [0, 1, 2, 2, 2, 1]], b, [-b @ center - 1.0]])


def _conic_coefficients(ellipse: Ellipse) -> np.ndarray:
    """``(a, b, c, d, e, f)`` of the ellipse's conic, -1 at the centre."""
    axes, center = ellipse.axes, ellipse.center
    A = (axes / ellipse.semi_axes**2) @ axes.T
    lin = -2 * A @ center
    f = float(center @ A @ center) - 1.0
    return np.array([A[0, 0], 2 * A[0, 1], A[1, 1], *lin, f])


def pending_residuals(shape, prepared):
    """``shape`` fitted to ``prepared`` points: kept for a refinement, residuals on first read."""
    shape.__dict__.pop("rms", None)
    shape.__dict__.pop("max_abs", None)
    shape.__dict__["_prepared"] = prepared
    return shape


@dataclass(frozen=True, eq=False)
class Ellipsoid(_Shape):
    """An ellipsoid ``(x - c)^T R diag(r)^-2 R^T (x - c) = 1``, and how well it fits.

    Attributes
    ----------
    center : ndarray, shape (3,)
        Centre ``c`` in metres.
    radii : ndarray, shape (3,)
        Semi-axis lengths ``r`` in metres, longest first.
    axes : ndarray, shape (3, 3)
        Columns are the unit axis directions, in the order of ``radii``; right-handed.
    coefficients : ndarray, shape (10,)
        ``(a, b, c, f, g, h, p, q, r, d)`` of eq. (2) in the order of eq. (3), scaled so that
        the quadric equals -1 at the centre; derived from the geometry when first read (not
        an argument).
    rms : float
        Root-mean-square signed orthogonal distance of the fitted points (m); NaN when the
        ellipsoid was not fitted. A fit computes it (and ``max_abs``) when first read.
    max_abs : float
        Largest absolute orthogonal distance of the fitted points (m); NaN when not fitted.
    n_points : int
        Points used by the fit.
    n_dropped : int
        Rows dropped because they contained NaN (``nan_policy="omit"``).
    method : str
        How it was obtained, e.g. ``"li-griffiths k=4"`` or ``"orthogonal distance"``.
    k : float or None
        The ``k`` of the constraint ``kJ - I^2 = 1`` for an algebraic fit.
    """

    center: np.ndarray
    radii: np.ndarray
    axes: np.ndarray
    coefficients: np.ndarray = _derived_coefficients(_quadric_coefficients)
    rms: float = _Residual()
    max_abs: float = _Residual()
    n_points: int = 0
    n_dropped: int = 0
    method: str = "given"
    k: float | None = None

    def __post_init__(self):
        center = _checks.shaped(self.center, (3,), "center", "metres", leading=0)
        radii = _checks.lengths(self.radii, (3,), "radii")
        what = "columns are unit axis directions"
        axes = _checks.rotation(_checks.shaped(self.axes, (3, 3), "axes", what, leading=0),
                                "axes", what)
        order = np.argsort(-radii, kind="stable")
        if np.any(order != np.arange(3)):
            # Keep the documented order (longest first) whatever the caller passed.
            radii = radii[order]
            axes = axes[:, order]
            if np.linalg.det(axes) < 0:
                axes[:, 2] = -axes[:, 2]
        self._set(_frozen(center), _frozen(radii), _frozen(axes))

    def _set(self, center, radii, axes):
        """Store the geometry (arrays of this object's own, made read-only here)."""
        for array in (center, radii, axes):
            array.setflags(write=False)
        self.__dict__.update(center=center, radii=radii, axes=axes)

    @classmethod
    def _fitted(cls, center, radii, axes, prepared, **diagnostics) -> Ellipsoid:
        """A fit's result, unchecked: radii longest first, ``axes`` a right-handed rotation.

        The residuals are pending on the ``prepared`` points (see :func:`pending_residuals`).
        """
        ellipsoid = object.__new__(cls)
        ellipsoid.__dict__.update(diagnostics)
        ellipsoid._set(center, radii, axes)
        return pending_residuals(ellipsoid, prepared)

    @property
    def shape_matrix(self) -> np.ndarray:
        """``A = R diag(r)^-2 R^T``, shape (3, 3): ``(x - c)^T A (x - c) = 1`` on the surface."""
        return (self.axes / self.radii**2) @ self.axes.T

    def implicit(self, points) -> np.ndarray:
        """The quadric of eq. (2), ``F(x)``, with this object's scaling: -1 at the centre.

        Parameters
        ----------
        points : array_like, shape (..., 3)

        Returns
        -------
        ndarray, shape (...,)
        """
        return self._implicit(points, self.radii)

    def replace(self, **changes) -> Ellipsoid:
        """A copy with some fields changed (the coefficients are recomputed)."""
        return dataclasses.replace(self, **changes)

@dataclass(frozen=True, eq=False)
class Ellipse(_Shape):
    """An ellipse in the plane, and how well it fits.

    Attributes
    ----------
    center : ndarray, shape (2,)
    semi_axes : ndarray, shape (2,)
        Semi-axis lengths, major first.
    angle : float
        Angle (rad) from the x axis to the major axis, in ``(-pi/2, pi/2]``.
    coefficients : ndarray, shape (6,)
        ``(a, b, c, d, e, f)`` of ``a x^2 + b xy + c y^2 + d x + e y + f = 0`` (Fitzgibbon's
        order), scaled so that the conic equals -1 at the centre; derived when first read,
        not an argument.
    rms, max_abs : float
        Orthogonal-distance residuals of the fitted points; NaN when not fitted. A fit
        computes them when first read.
    n_points, n_dropped : int
    method : str
    """

    center: np.ndarray
    semi_axes: np.ndarray
    angle: float
    coefficients: np.ndarray = _derived_coefficients(_conic_coefficients)
    rms: float = _Residual()
    max_abs: float = _Residual()
    n_points: int = 0
    n_dropped: int = 0
    method: str = "given"

    def __post_init__(self):
        center = _checks.shaped(self.center, (2,), "center", "metres", leading=0)
        semi = _checks.lengths(self.semi_axes, (2,), "semi_axes")
        angle = _checks.number(self.angle, "angle", "radians from the x axis to the major axis")
        if semi[1] > semi[0]:
            semi = semi[::-1]
            angle += np.pi / 2
        # Wrap into (-pi/2, pi/2]: an axis is a line, so angle and angle + pi are one axis.
        angle = float(np.pi / 2 - np.mod(np.pi / 2 - angle, np.pi))
        self.__dict__.update(center=_frozen(center), semi_axes=_frozen(semi), angle=angle)

    @property
    def axes(self) -> np.ndarray:
        """Columns: unit directions of the major and minor axes, shape (2, 2)."""
        c, s = np.cos(self.angle), np.sin(self.angle)
        return np.array([[c, -s], [s, c]])

    def implicit(self, points) -> np.ndarray:
        """The conic ``F(x, y)`` with this object's scaling (-1 at the centre), shape (...,)."""
        return self._implicit(points, self.semi_axes)

@dataclass(frozen=True, eq=False)
class Sphere(_Shape):
    """A sphere ``|x - c| = radius`` (the ball joint of Section 5), and how well it fits.

    Attributes
    ----------
    center : ndarray, shape (3,)
    radius : float
    rms, max_abs : float
        Orthogonal-distance residuals of the fitted points (m); NaN when not fitted. A fit
        computes them when first read.
    n_points, n_dropped : int
    method : str
        ``"algebraic"`` or ``"geometric"`` for a fit.
    """

    center: np.ndarray
    radius: float
    rms: float = _Residual()
    max_abs: float = _Residual()
    n_points: int = 0
    n_dropped: int = 0
    method: str = "given"

    def __post_init__(self):
        center = _checks.shaped(self.center, (3,), "center", "metres", leading=0)
        radius = _checks.positive(self.radius, "radius", "a length in metres")
        self.__dict__.update(center=_frozen(center), radius=radius)

    @property
    def radii(self) -> np.ndarray:
        """The radius three times, so a sphere can stand where an ellipsoid is expected."""
        return np.full(3, self.radius)

    @property
    def axes(self) -> np.ndarray:
        return np.eye(3)

# --- implicit equations <-> geometry -------------------------------------------------------


def coefficient_vector(coefficients, n: int, what: str) -> np.ndarray:
    """The ``n`` coefficients of a conic (6) or quadric (10) as finite floats, or a FitError."""
    try:
        return _checks.shaped(coefficients, (n,), f"the {what} coefficients",
                              f"a {what} has {n} coefficients", leading=0)
    except WristlibError as err:
        raise FitError(str(err)) from None


def quadric_matrices(coefficients) -> tuple[np.ndarray, np.ndarray, float]:
    """Split the coefficients of eq. (2) into ``F(x) = x^T A x + 2 b^T x + d``.

    Parameters
    ----------
    coefficients : array_like, shape (10,)
        ``(a, b, c, f, g, h, p, q, r, d)`` in the order of eq. (3).

    Returns
    -------
    A : ndarray, shape (3, 3)
    b : ndarray, shape (3,)
    d : float

    Examples
    --------
    The sphere of radius 2 about (1, 0, 0), ``x² + y² + z² − 2x − 3``:

    >>> A, b, d = quadric_matrices([1, 1, 1, 0, 0, 0, -1, 0, 0, -3])
    >>> A.tolist(), b.tolist(), d
    ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [-1.0, 0.0, 0.0], -3.0)
    """
    return _quadric_parts(coefficient_vector(coefficients, 10, "quadric"))


def _quadric_parts(coefficients: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """The kernel of :func:`quadric_matrices`, for checked coefficients (10,)."""
    A = coefficients[[0, 5, 4, 5, 1, 3, 4, 3, 2]].reshape(3, 3)
    return A, coefficients[6:9], float(coefficients[9])


def conic_matrices(coefficients) -> tuple[np.ndarray, np.ndarray, float]:
    """Split ``a x^2 + b xy + c y^2 + d x + e y + f`` into ``x^T A x + l^T x + f``.

    Returns ``A`` (2, 2), ``l`` (2,), ``f``.
    """
    a, b, c, d, e, f = coefficient_vector(coefficients, 6, "conic")
    return np.array([[a, b / 2], [b / 2, c]]), np.array([d, e]), float(f)


def _center_and_axes(A: np.ndarray, half_linear: np.ndarray, const: float, what: str,
                     names: tuple[str, str, str, str, str]):
    """Centre, semi-axes (longest first) and eigenvectors of ``xᵀAx + 2bᵀx + d = 0``.

    ``names`` are the shape and what the quadratic form is instead: (ellipse or ellipsoid,
    without a quadratic part, hyperbolic, parabolic, imaginary); each refusal is a FitError.
    """
    shape, flat, hyperbolic, parabolic, imaginary = names
    eigenvalues, vectors = _eigh(A)
    values = eigenvalues.tolist()  # the tests in Python floats: cheaper than numpy's on 2 or 3
    scale = max(map(abs, values))
    if scale == 0:
        raise FitError(f"the {what} has no quadratic part: it is {flat}, not {shape}")
    degenerate = min(map(abs, values)) < 1e-13 * scale
    if values[0] * values[-1] <= 0 or degenerate:
        kind = hyperbolic if values[0] * values[-1] < 0 and not degenerate else parabolic
        raise FitError(f"the {what} is {kind} (eigenvalues of its quadratic part "
                       f"{eigenvalues}), not {shape}")
    if values[0] < 0:  # the same curve or surface with the opposite sign
        eigenvalues, vectors, half_linear, const = -eigenvalues[::-1], vectors[:, ::-1], \
            -half_linear, -const
    center = -vectors @ ((vectors.T @ half_linear) / eigenvalues)  # A is definite here
    rho = -float(center @ half_linear) - const  # c^T A c - d, as A c = -b
    if not rho > 0:
        raise FitError(f"the {what} is {imaginary} or a single point (no real points): the "
                       f"points are not near any {shape.split()[-1]}")
    # eigh sorts ascending, so the semi-axes come out longest first.
    return center, np.sqrt(rho / eigenvalues), vectors


def ellipsoid_from_quadric(coefficients, **diagnostics) -> Ellipsoid:
    """The centre, radii and axes of the quadric of eq. (2), if it is a real ellipsoid.

    Parameters
    ----------
    coefficients : array_like, shape (10,)
        In the order of eq. (3); any non-zero scale or sign.
    **diagnostics
        Passed to :class:`Ellipsoid` (``rms``, ``n_points``, ``method``...).

    Raises
    ------
    FitError
        If the quadric is not an ellipsoid (a hyperboloid, a paraboloid, an imaginary
        ellipsoid or a point), naming which.
    """
    center, radii, axes = _ellipsoid_geometry(coefficient_vector(coefficients, 10, "quadric"))
    return Ellipsoid(center=center, radii=radii, axes=axes, **diagnostics)


def _ellipsoid_geometry(coefficients: np.ndarray):
    """Centre, radii (longest first) and right-handed axes of a quadric (checked coefficients
    (10,)), or a FitError."""
    center, radii, vectors = _center_and_axes(
        *_quadric_parts(coefficients), "quadric", ("an ellipsoid", "a plane", "a hyperboloid",
                                                   "a paraboloid or cylinder",
                                                   "an imaginary ellipsoid"))
    return center, radii, _canonical_axes(vectors)


def ellipse_from_conic(coefficients, **diagnostics) -> Ellipse:
    """Centre, semi-axes and angle of the conic ``a x^2 + b xy + c y^2 + d x + e y + f = 0``.

    Raises
    ------
    FitError
        If the conic is a hyperbola, a parabola or an imaginary ellipse, naming which.
    """
    center, semi, angle = _ellipse_geometry(coefficients)
    return Ellipse(center=center, semi_axes=semi, angle=angle, **diagnostics)


def _ellipse_geometry(coefficients):
    """Centre, semi-axes (major first) and angle of the major axis of a conic, or a FitError."""
    A, lin, f = conic_matrices(coefficients)
    center, semi, vectors = _center_and_axes(
        A, lin / 2, f, "conic", ("an ellipse", "a line", "a hyperbola", "a parabola",
                                 "an imaginary ellipse"))
    return center, semi, float(np.arctan2(vectors[1, 0], vectors[0, 0]))
