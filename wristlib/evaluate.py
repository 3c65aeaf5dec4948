"""A fair test of a wrist model: the two-axis fit, and held-out errors with intervals.

:func:`fit_two_axis` fits the two-axis wrist (:class:`~wristlib.joints.TwoAxisJoint`) to the
hand marker's positions in the forearm frame by nonlinear least squares, each frame's two
angles eliminated (variable projection): for a given geometry every frame's closest point on
the surface is found by a small Gauss–Newton solve, and the geometry's Jacobian is projected
off the directions the angles can absorb. The fit lives here, after :mod:`wristlib.joints`,
because :mod:`wristlib.fit` must not import the joints.

For a point marker the IK residual at a frame is the distance from the marker to the model's
surface (Section 5): :func:`two_axis_distance` gives it for the fitted two-axis surface, as
:func:`wristlib.distance.distance_to_ellipsoid` does for the ellipsoid.

:func:`cross_validate` scores any of :data:`MODELS` (sphere, ellipsoid ``k = 4`` and refined,
two-axis) on frames it was **not** fitted to: blocked cross-validation over time, one movement
segment left out (:func:`segment_folds`, extrapolation) or one of ``k`` contiguous blocks
(:func:`block_folds`, interpolation) — never random frames, since frames next to each other
are correlated. Per model: the fitted RMS (all frames), the held-out RMS pooled over the
folds, and its interval: the held-out frames' squared distances are cut into contiguous
sub-blocks of :data:`BLOCK_FRAMES` frames (1 s at 60 Hz) within each fold, and the sub-blocks
are resampled with replacement :data:`N_RESAMPLES` times (percentile interval). The fitted
surfaces stay fixed, so the interval is the sampling error of the held-out frames, not of the
fits. A fold in which a model cannot be fitted (a :class:`~wristlib.fit.FitError`, too few
training frames) is reported as unidentified and left out of the pooled error, never averaged
in.

What a marker's path can show: on the paper's protocol the two-axis wrist with the
literature's offsets sweeps a surface within a few micrometres of an ellipsoid (see
``data/README.md``), so its axes are barely determined and the fit may not converge; the
errors and warnings say which.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from . import _checks
from ._points import prepare
from .distance import distance_to_ellipsoid, distance_to_sphere
from .errors import FitError, WristlibError, WristlibWarning
from .fit import fit_ellipsoid, fit_sphere, refine_ellipsoid
from .joints import TwoAxisJoint
from .joints.two_axis import _turn
from .lie import _exp_so3, _hat
from .synth import _in_segment

__all__ = ["WristlibError", "FitError", "WristlibWarning", "TwoAxisFit", "fit_two_axis",
           "two_axis_distance", "Fold", "segment_folds", "block_folds", "Model", "MODELS",
           "ModelScore", "cross_validate", "BLOCK_FRAMES", "N_RESAMPLES"]

#: Relative singular value of a fit's Jacobian below which its parameters are not determined.
IDENTIFIABLE = 1e-6


# ----------------------------------------------------------------------------------------------
# the two-axis fit


def _frame_from(d: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Rotation with x along ``d`` and z along ``d × t`` (the flexion axis)."""
    x = d / np.linalg.norm(d)
    z = np.cross(x, t)
    z /= np.linalg.norm(z)
    return np.column_stack([x, np.cross(z, x), z])


def _geometry(theta: np.ndarray, origin: np.ndarray, frame: np.ndarray):
    """``c1, a1, c2, a2, m0`` from the nine parameters (unit coordinates).

    ``theta = (w1x, w1y, t1x, t1y, r, z, nx, nz, rho)``: the flexion axis is turned by the
    rotation vector (w1x, w1y, 0) and shifted by (t1x, t1y, 0) across itself; the deviation
    circle has its centre at (r, 0, z) in the turned frame (its turn about the flexion axis is
    the gauge of α), its normal is −y turned by (nx, 0, nz), and radius ``rho``.
    """
    B = frame @ _exp_so3(np.array([theta[0], theta[1], 0.0]))
    c1 = origin + frame @ np.array([theta[2], theta[3], 0.0])
    c2 = c1 + B @ np.array([theta[4], 0.0, theta[5]])
    a2 = B @ _exp_so3(np.array([theta[6], 0.0, theta[7]])) @ np.array([0, -1.0, 0])
    e = B[:, 0] - (B[:, 0] @ a2) * a2
    m0 = c2 + theta[8] * e / np.linalg.norm(e)
    return c1, B[:, 2], c2, a2, m0


def _point_and_tangents(geometry, angles):
    """``p (n, 3)``, ``∂p/∂(α, β) (n, 3, 2)`` of :class:`TwoAxisJoint`'s eq. and the turned
    deviation axis ``R(a1, α) a2 (n, 3)``."""
    c1, a1, c2, a2, m0 = geometry
    R1, R2 = _turn(a1, angles[:, 0]), _turn(a2, angles[:, 1])
    arm = (R2 @ (m0 - c2))
    p = c1 + np.einsum("nij,nj->ni", R1, (c2 - c1) + arm)
    d_alpha = np.cross(a1, p - c1)
    d_beta = np.einsum("nij,nj->ni", R1, np.cross(a2, arm))
    return p, np.stack([d_alpha, d_beta], axis=-1), R1 @ a2


def _signed_angle(axis, start, end):
    """Angle turning ``start`` to ``end`` (both (n, 3)) about ``axis``, projected across it."""
    s = start - np.outer(start @ axis, axis)
    e = end - np.outer(end @ axis, axis)
    return np.arctan2(np.cross(s, e) @ axis, np.sum(s * e, axis=-1))


#: Deviation angles of the coarse profile search, radians (every 7.5°), and the finer steps
#: each cell between two of them that could hold the nearest point is searched at (0.94°). Of
#: the grids tried (24 to 72 cells, 8 or 16 steps) this was the fastest, as fast as the 72
#: starts without the finer search.
_DEVIATION_STARTS = np.linspace(-np.pi, np.pi, 48, endpoint=False)
_CELL_POINTS = 8


def _circle(geometry):
    """``(centre, u, v)`` from ``c1`` of the deviation circle, ``R(a2, β)(m0 - c2) + c2 - c1 =
    centre + cos β u + sin β v``, with ``u ⊥ a2`` and ``v = a2 × u``."""
    c1, a1, c2, a2, m0 = geometry
    w = m0 - c2
    u = w - (w @ a2) * a2
    return c2 - c1 + (w @ a2) * a2, u, np.cross(a2, u)


def _profile(geometry, turn, offset):
    """(m, j) distance from the flexion axis and height along it of the deviation circle's
    points at ``β + δ``, from ``turn = exp(iβ)`` (m,) and ``offset = exp(iδ)`` (j,): both are
    sums of ``cos`` and ``sin`` terms, ``Re(exp(i(β + δ)) (x - iy)) = x cos + y sin``."""
    a1 = geometry[1]
    centre, u, v = _circle(geometry)
    height = centre @ a1 + np.multiply.outer(turn * complex(u @ a1, -(v @ a1)), offset).real
    square = np.multiply.outer(turn * complex(centre @ u, -(centre @ v)), 2 * offset).real
    return np.sqrt(np.maximum(square + centre @ centre + u @ u - height**2, 0.0)), height


def _initial_angles(geometry, points):
    """Frame indices (m,) and angles (m, 2) to start the closest-point solves from: every
    profile point, on a fine grid, that could lie in the basin of the nearest point.

    The surface is the deviation circle turned about the flexion axis, a surface of
    revolution, so a point's closest point lies in the point's own half-plane through that
    axis, on the circle's profile ``(distance from the axis, height along it)``. A profile
    point moves by at most the circle's radius ``ρ`` per radian of ``β``, so the distance in
    a cell between grid points ``d_k, d_k+1`` apart by ``Δ`` is at least
    ``(d_k + d_k+1 - ρΔ)/2``. Every cell whose bound is below the nearest grid point is
    searched at :data:`_CELL_POINTS` finer steps, and every fine local minimum within ``ρδ/2``
    of the nearest fine point (``δ`` the fine step) is a start, turned into the point's
    half-plane. Where the circle passes close to the flexion axis the profile folds: on a real
    capture a frame's two minima, 0.17 rad apart in β, held one 5° point nearer than its
    neighbours between them, the solve from it ended on the farther (0.42 instead of 0.19 mm),
    and the fit's cost jumped under changes of the geometry.
    """
    c1, a1 = geometry[:2]
    centre, u, v = _circle(geometry)
    rho = np.linalg.norm(u)
    along = (points - c1) @ a1
    across = np.linalg.norm(points - c1 - along[:, None] * a1, axis=-1)
    turn = np.exp(1j * np.append(_DEVIATION_STARTS, np.pi))  # the first again, to close
    radius, height = _profile(geometry, turn, np.ones(1))
    d = np.sqrt((across - radius) ** 2 + (along - height) ** 2)  # (g + 1, n)
    step = 2 * np.pi / len(_DEVIATION_STARTS)
    cell, frame = np.nonzero((d[:-1] + d[1:] - rho * step) / 2 <= np.min(d, axis=0))
    offset = np.exp(1j * np.linspace(0, step, _CELL_POINTS + 1))
    radius, height = _profile(geometry, turn[cell], offset)  # (m, j)
    fine = (across[frame, None] - radius) ** 2 + (along[frame, None] - height) ** 2
    local = np.ones(fine.shape, bool)  # no nearer neighbour in the cell
    local[:, 1:] &= fine[:, 1:] <= fine[:, :-1]
    local[:, :-1] &= fine[:, :-1] <= fine[:, 1:]
    row, col = np.nonzero(local)
    gap = np.sqrt(fine[row, col])
    nearest = np.full(len(points), np.inf)
    np.minimum.at(nearest, frame[row], gap)
    keep = np.flatnonzero(gap <= nearest[frame[row]] + rho * step / _CELL_POINTS / 2)
    # a cell's end is also the next cell's start: one start for it
    size = _CELL_POINTS * len(_DEVIATION_STARTS)
    index = (cell[row] * _CELL_POINTS + col) % size + frame[row] * size
    keep = keep[np.unique(index[keep], return_index=True)[1]]
    row, col = row[keep], col[keep]
    # the vertex of the parabola through a point inside a cell and its neighbours: a start
    # nearer to the minimum saves Newton a step
    inner = np.clip(col, 1, _CELL_POINTS - 1)
    low, mid, high = (fine[row, inner + k] for k in (-1, 0, 1))
    curve = np.where((inner == col) & (low + high > 2 * mid), low - 2 * mid + high, np.inf)
    shift = np.clip((low - high) / (2 * curve), -0.5, 0.5) * step / _CELL_POINTS
    frame, turn = frame[row], turn[cell[row]] * offset[col] * np.exp(1j * shift)
    circle = centre + turn.real[:, None] * u + turn.imag[:, None] * v
    return frame, np.column_stack([_signed_angle(a1, circle, points[frame] - c1), np.angle(turn)])


def _closest_angles(geometry, points, iterations: int = 100):
    """(n, 2) angles of every frame's closest point of the surface: Newton's method from the
    starts of :func:`_initial_angles`, the nearest end of each frame kept.

    Newton, not Gauss–Newton: near the flexion axis the surface can curve so tightly that the
    points lie beyond its centres of curvature, where Gauss–Newton's steps cycle (on a real
    capture three frames were still 0.01 off stationary after 100 steps, so that the fit's
    gradient was wrong). Where the Hessian ``TᵀT - r·∂²p`` (``∂²p/∂α² = a1 × ∂p/∂α``,
    ``∂²p/∂α∂β = a1 × ∂p/∂β``, ``∂²p/∂β² = R(a1, α) a2 × ∂p/∂β``) is not positive definite,
    far from a minimum, the step is Gauss–Newton's. Each solve is iterated until what is left
    of its own error is below the rounding of the angles, so that the residuals are a smooth
    function of the geometry (a common limit of 30 steps left two frames of a real capture
    0.02 rad off).
    """
    frame, angles = _initial_angles(geometry, points)
    targets = points[frame]
    a1 = geometry[1]
    active = np.arange(len(angles))
    for _ in range(iterations):
        p, T, turned = _point_and_tangents(geometry, angles[active])
        r = targets[active] - p
        bends = np.stack([np.cross(a1, T[..., 0]), np.cross(a1, T[..., 1]),
                          np.cross(turned, T[..., 1])], axis=1)
        bend = np.einsum("nk,nik->ni", r, bends)[:, [[0, 1], [1, 2]]]
        H = np.einsum("nki,nkj->nij", T, T)
        definite = (H[:, 0, 0] > bend[:, 0, 0]) & (np.linalg.det(H - bend) > 0)
        H[definite] -= bend[definite]
        step = np.linalg.solve(H + 1e-12 * np.eye(2),
                               np.einsum("nki,nk->ni", T, r)[..., None])[..., 0]
        angles[active] += step
        # Newton converges quadratically: after a step below 1e-10 what is left is of the
        # order of its square, below the rounding of the angles.
        active = active[np.max(np.abs(step), axis=1) >= 1e-10]
        if not len(active):
            break
    many = np.flatnonzero(np.bincount(frame)[frame] > 1)  # frames with more than one start
    gap = np.zeros(len(frame))
    gap[many] = np.sum((targets[many] - _point_and_tangents(geometry, angles[many])[0]) ** 2,
                       axis=1)
    order = np.lexsort((gap, frame))
    return angles[order[np.unique(frame[order], return_index=True)[1]]]


def _turn_axis_derivative(axis, angle, v):
    """(n, 3, 3) ``∂(R(a, θ) v)/∂a`` of Rodrigues' ``R = I + sin θ K + (1 - cos θ) K²``."""
    s, c = np.sin(angle)[:, None, None], (1 - np.cos(angle))[:, None, None]
    V = _hat(v)
    return -s * V - c * (_hat(np.cross(axis, v)) + _hat(axis) @ V)


def _point_geometry_jacobian(geometry, angles) -> np.ndarray:
    """(n, 3, 15) analytic ``∂p/∂(c1, a1, c2, a2, m0)`` of every frame's point at its angles."""
    c1, a1, c2, a2, m0 = geometry
    R1, R2 = _turn(a1, angles[:, 0]), _turn(a2, angles[:, 1])
    u = np.broadcast_to(m0 - c2, (len(angles), 3))
    w = np.einsum("nij,nj->ni", R2, u)
    v = (c2 - c1) + w
    eye = np.eye(3)
    return np.concatenate([eye - R1, _turn_axis_derivative(a1, angles[:, 0], v),
                           R1 @ (eye - R2), R1 @ _turn_axis_derivative(a2, angles[:, 1], u),
                           R1 @ R2], axis=-1)


def _geometry_jacobian(theta, origin, frame, step: float = 1e-6) -> np.ndarray:
    """(15, 9) central differences of the five vectors of :func:`_geometry` in ``theta``.

    Only the five vectors are differenced, never the frames' points (those go through the
    analytic :func:`_point_geometry_jacobian`), so this costs 18 calls of a 3-vector function.
    """
    def vectors(t):
        return np.concatenate(_geometry(t, origin, frame))

    return np.column_stack([(vectors(theta + dx) - vectors(theta - dx)) / (2 * step)
                            for dx in step * np.eye(len(theta))])


def _orthonormal_columns(T: np.ndarray) -> np.ndarray:
    """(n, 3, 2) Gram–Schmidt of the two tangents of every frame (a batched QR's Q)."""
    q1 = T[..., 0] / np.linalg.norm(T[..., 0], axis=-1, keepdims=True)
    q2 = T[..., 1] - np.sum(q1 * T[..., 1], axis=-1, keepdims=True) * q1
    q2 /= np.linalg.norm(q2, axis=-1, keepdims=True)
    return np.stack([q1, q2], axis=-1)


class _Stalled(Exception):
    """Raised inside the solver when the fit has stopped improving by a meaningful amount."""


#: Evaluations over which the two-axis fit must improve its sum of squares by more than
#: :data:`STALL_FRACTION` of one residual's variance, or it is stopped as stalled.
STALL_WINDOW = 25
#: See :data:`STALL_WINDOW`: a change of the sum of squares by a small fraction of one
#: residual's variance moves the fit by that fraction of a standard error at most in the
#: directions the data determine, which no held-out error can see.
STALL_FRACTION = 0.01


class _Projected:
    """Residuals ``x - p(θ, angles*(θ))`` and their variable-projection Jacobian."""

    def __init__(self, unit, origin, frame):
        self.unit, self.origin, self.frame = unit, origin, frame
        self.angles = None
        self._key = None
        self.history = []  # (sum of squares, theta) of every evaluation, to detect a stall

    def evaluate(self, theta):
        key = theta.tobytes()
        if key == self._key:
            return self._value
        geometry = _geometry(theta, self.origin, self.frame)
        # Each frame's closest point is found afresh from the profile's starts, never
        # warm-started from the last trial: the residuals must be a function of theta, not of
        # which trial steps the solver happened to try and reject.
        self.angles = _closest_angles(geometry, self.unit)
        p, T, _ = _point_and_tangents(geometry, self.angles)
        Q = _orthonormal_columns(T)  # (n, 3, 2): the angles' directions
        dp = _point_geometry_jacobian(geometry, self.angles) @ _geometry_jacobian(
            theta, self.origin, self.frame)
        dp -= Q @ (np.swapaxes(Q, 1, 2) @ dp)  # what the angles cannot absorb
        residuals = (self.unit - p).ravel()
        self._key, self._value = key, (residuals, -dp.reshape(-1, len(theta)))
        self.history.append((float(residuals @ residuals), theta.copy()))
        return self._value

    def residuals(self, theta):
        """The residuals; raises :class:`_Stalled` once the fit has stopped improving."""
        value = self.evaluate(theta)[0]
        if len(self.history) > STALL_WINDOW:
            costs = [h[0] for h in self.history]
            variance = min(costs) / (len(value) - len(theta))
            if min(costs[:-STALL_WINDOW]) - min(costs) < STALL_FRACTION * variance:
                raise _Stalled
        return value

    def best(self) -> np.ndarray:
        """The parameters of the smallest sum of squares evaluated."""
        return min(self.history, key=lambda h: h[0])[1]


@dataclass(frozen=True)
class TwoAxisFit:
    """A fitted two-axis wrist.

    Attributes
    ----------
    joint : TwoAxisJoint
        The fitted joint, in the points' frame (metres).
    angles : (n, 2) array
        Each fitted point's (α, β), radians (α = 0 where the fit placed the rest posture).
    rms, max_abs : float
        RMS and largest distance of the points to the fitted surface, m.
    n_points, n_dropped : int
    singular_values : (9,) array
        Of the scaled Jacobian at the solution, largest first: how well each direction of the
        geometry is determined.
    """

    joint: TwoAxisJoint
    angles: np.ndarray = field(repr=False)
    rms: float
    max_abs: float
    n_points: int
    n_dropped: int
    singular_values: np.ndarray = field(repr=False)

    @property
    def offset(self) -> float:
        """Common perpendicular of the fitted axes, m."""
        return self.joint.offset

    @property
    def axes_angle(self) -> float:
        """Angle between the fitted axes, radians."""
        return self.joint.axes_angle


def _start(prepared, initial):
    """Origin, frame and parameters to start from: the two-axis wrist that osculates an
    ellipsoid fit at the middle of the path.

    At the point ``P`` of the ellipsoid under the path's mean, with outward normal ``n``, the
    flexion axis is normal to ``n`` and to the path's longest principal direction ``t`` (the
    widest arc, flexion's), and each axis sits at the radius of curvature of its own motion:
    ``1/κ(t)`` below ``P`` for flexion, ``1/κ(n × t)`` for deviation, with the normal curvature
    ``κ(u) = uᵀAu / |A(P - c)|`` of the ellipsoid ``(x - c)ᵀA(x - c) = 1``.
    """
    unit = prepared.unit
    if initial is None:
        initial = _ellipsoid_start(unit)
        scale, mean = 1.0, np.zeros(3)
    else:
        scale, mean = prepared.scale, prepared.mean
    A = (initial.axes / (initial.radii / scale) ** 2) @ initial.axes.T
    c = (np.asarray(initial.center, float) - mean) / scale
    m = unit.mean(axis=0) - c
    P = c + m / np.sqrt(m @ A @ m)
    gradient = A @ (P - c)
    n = gradient / np.linalg.norm(gradient)
    _, _, vt = np.linalg.svd(unit - unit.mean(axis=0), full_matrices=False)
    t = vt[0] - (vt[0] @ n) * n
    t /= np.linalg.norm(t)
    frame = _frame_from(n, t)
    rho_flexion = np.linalg.norm(gradient) / (t @ A @ t)
    rho_deviation = np.linalg.norm(gradient) / (frame[:, 2] @ A @ frame[:, 2])
    origin = P - rho_flexion * n
    theta = np.array([0, 0, 0, 0, rho_flexion - rho_deviation, 0, 0, 0, rho_deviation])
    return origin, frame, theta


def _ellipsoid_start(unit):
    """The refined ellipsoid of the points, or the algebraic one when the refinement fails."""
    algebraic = fit_ellipsoid(unit)
    try:
        return refine_ellipsoid(unit, algebraic)
    except FitError:
        return algebraic


#: Tilts of the deviation axis the fit starts from, radians. Not zero: with the axes
#: perpendicular and meeting the circle's plane, a tilt of the deviation circle moves the
#: surface only to second order (flexion absorbs the first), so the fit could not leave it.
_TILT_STARTS = (0.1, -0.1)


def _solve(unit, origin, frame, theta0, max_nfev):
    """Levenberg–Marquardt over the nine parameters from the osculating start, tilted.

    Returns the problem, the parameters, how the better start ended (``"converged"``,
    ``"stalled"``: stopped because it no longer improved meaningfully, or ``"max_nfev"``) and
    the evaluations spent over both starts.
    """
    best, spent = None, 0
    for tilt in _TILT_STARTS:
        theta = theta0.copy()
        theta[6] = tilt
        problem = _Projected(unit, origin, frame)
        # Tolerances of 1e-10, not machine precision: the geometry's own derivatives are
        # central differences, good to about 1e-10.
        # Scaled by the Jacobian's columns (the nine parameters mix angles and lengths): SciPy's
        # default for "lm" since 1.16, said here so that older SciPy does the same.
        try:
            result = least_squares(problem.residuals, theta,
                                   jac=lambda t, pr=problem: pr.evaluate(t)[1], method="lm",
                                   x_scale="jac", xtol=1e-10, ftol=1e-10, gtol=1e-10,
                                   max_nfev=max_nfev)
            x, status = result.x, "max_nfev" if result.status == 0 else "converged"
        except _Stalled:
            x, status = problem.best(), "stalled"
        spent += len(problem.history)
        residuals = problem.evaluate(x)[0]
        cost = residuals @ residuals
        # A later start is kept only where it fits better by a difference the data can see,
        # as the stall rule measures it: two starts that end in one flat valley differ by the
        # rounding of their paths (by 1e-12 of the sum of squares on the two-axis capture, at
        # axes 0.1 rad apart), and the choice must not follow it.
        if best is None or cost < best[3] - STALL_FRACTION * cost / (len(residuals) - len(x)):
            best = (problem, x, status, cost)
    problem, x, status, _ = best
    problem.evaluate(x)
    return problem, x, status, spent


def fit_two_axis(points, initial=None, *, nan_policy: str = "raise",
                 max_nfev: int = 400) -> TwoAxisFit:
    """Fit the two-axis wrist to the hand marker's path, by nonlinear least squares.

    Minimises ``sum_i min_(α, β) |x_i - p(α, β)|^2`` over the geometry of
    :class:`~wristlib.joints.TwoAxisJoint` (nine parameters: the flexion axis, and the
    deviation circle it carries modulo its turn about that axis). It starts from the two-axis
    wrist that osculates an ellipsoid fit in the middle of the path (:func:`_start`), the
    deviation axis tilted by ±0.1 rad (two starts; the better fit is kept).

    What a single marker can determine: the surface the marker moves on, hence the flexion
    axis and the offset, but not always the tilt of the deviation axis (different tilts can
    sweep the same surface; ``tests/test_evaluate.py`` shows one). Use :attr:`TwoAxisFit.rms`
    and the surface, not the fitted deviation axis, to compare with other models.

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 9
    initial : Ellipsoid, optional
        The ellipsoid to osculate (default: the refined ellipsoid of the points, or the
        algebraic one when the refinement fails).
    nan_policy : {"raise", "omit"}
    max_nfev : int
        Limit on evaluations of the outer problem, per start (measured: on 20 s of the
        paper's protocol at 30 Hz the fit converges in about 220).

    Returns
    -------
    TwoAxisFit

    Raises
    ------
    FitError
        Bad points (as :func:`wristlib.fit.fit_ellipsoid`).
    FitError
        No convergence within ``max_nfev`` while the fit was still improving by more than a
        fraction :data:`STALL_FRACTION` of one residual's variance every :data:`STALL_WINDOW`
        evaluations.

    Warns
    -----
    WristlibWarning
        The fit stopped in a flat valley: over the last :data:`STALL_WINDOW` evaluations its
        sum of squares fell by less than :data:`STALL_FRACTION` of one residual's variance
        (on the two-axis capture, whose path is micrometres from an ellipsoid, it stops so
        after about 110 evaluations); or it converged, but a singular value of the Jacobian
        is below 1e-6 of the largest: some change of the axes moves the surface only to
        second order (e.g. a sphere-like path, or an ellipsoid the two-axis surface cannot
        follow). Either way the distances are usable, the axes are not.
    """
    _checks.require(_checks.is_count(max_nfev) and max_nfev >= 1,
                    f"max_nfev must be a positive integer, got {max_nfev!r}", FitError)
    prepared = prepare(points, 3, 9, "two-axis", nan_policy)
    origin, frame, theta0 = _start(prepared, initial)
    problem, theta, status, spent = _solve(prepared.unit, origin, frame, theta0, max_nfev)
    rms = prepared.scale * np.sqrt(np.mean(problem.evaluate(theta)[0] ** 2) * 3)
    _checks.require(status != "max_nfev" and np.all(np.isfinite(theta)), f"the two-axis fit "
                    f"did not converge in {spent} evaluations (RMS distance {rms:.3g} m) and was "
                    f"still improving: pass a larger max_nfev, or a better initial ellipsoid",
                    FitError)
    singular = np.linalg.svd(problem.evaluate(theta)[1], compute_uv=False)
    if status == "stalled":
        # A flat valley: the surface is fitted to within a fraction of the noise, and moving
        # along the valley changes the axes, not the distances.
        warnings.warn(f"the two-axis fit stopped after {spent} evaluations: over the last "
                      f"{STALL_WINDOW} its sum of squares fell by less than {STALL_FRACTION} "
                      f"of one residual's variance, so the points do not determine the axes "
                      f"(relative singular value {singular[-1] / singular[0]:.2g}); the fitted "
                      f"surface (RMS {rms:.3g} m) is usable, its axes are not",
                      WristlibWarning, stacklevel=2)
    elif singular[-1] < IDENTIFIABLE * singular[0]:
        # The surface is fitted, but some change of the axes moves it only to second order:
        # the distances are meaningful, the axes' parameters are not.
        warnings.warn(f"the points do not determine the two axes (relative singular value "
                      f"{singular[-1] / singular[0]:.2g} of the fit's Jacobian): the fitted "
                      f"surface is usable, its axes are not", WristlibWarning, stacklevel=2)
    return _two_axis_result(theta, problem, prepared, singular)


def _two_axis_result(theta, problem, prepared, singular) -> TwoAxisFit:
    c1, a1, c2, a2, m0 = _geometry(theta, problem.origin, problem.frame)
    to_metres = lambda v: prepared.mean + prepared.scale * v  # noqa: E731
    joint = TwoAxisJoint(to_metres(c1), a1, to_metres(c2), a2, to_metres(m0))
    distances = prepared.scale * np.linalg.norm(problem.evaluate(theta)[0].reshape(-1, 3),
                                                axis=1)
    return TwoAxisFit(joint=joint, angles=problem.angles.copy(),
                      rms=float(np.sqrt(np.mean(distances**2))),
                      max_abs=float(np.max(distances)), n_points=len(distances),
                      n_dropped=prepared.n_dropped, singular_values=singular)


def two_axis_distance(points, fit: TwoAxisFit) -> tuple[np.ndarray, np.ndarray]:
    """Distance of each point to the fitted two-axis surface, and the closest point's angles.

    Parameters
    ----------
    points : (n, 3) array, m (finite)
    fit : TwoAxisFit

    Returns
    -------
    distance : (n,) array, m (unsigned)
    angles : (n, 2) array, radians
    """
    j = fit.joint
    geometry = (j.flexion_axis_point, j.flexion_axis, j.deviation_axis_point,
                j.deviation_axis, j.marker_rest)
    points = np.asarray(points, float)
    angles = _closest_angles(geometry, points)
    p = _point_and_tangents(geometry, angles)[0]
    return np.linalg.norm(points - p, axis=1), angles


# ----------------------------------------------------------------------------------------------
# held-out evaluation

#: Length of the contiguous sub-blocks the held-out interval resamples, frames (1 s at 60 Hz).
BLOCK_FRAMES = 60
#: Bootstrap resamples of the held-out interval.
N_RESAMPLES = 1000
#: Fewer sub-blocks than this and a bootstrap interval is not worth its name.
MIN_BLOCKS = 10


@dataclass(frozen=True)
class Fold:
    """One fold of a blocked cross-validation: the frames it leaves out (``test``, a mask)."""

    name: str
    test: np.ndarray = field(repr=False)


def segment_folds(segments, time) -> list[Fold]:
    """Leave one movement segment out: one fold per segment (extrapolation).

    Parameters
    ----------
    segments : sequence of dict
        ``{"name", "start_s", "stop_s"}``, as in a simulated capture's truth; a frame at ``t``
        belongs to the segment with ``start_s <= t < stop_s`` (the last includes its stop).
    time : (n,) array, s

    Raises
    ------
    WristlibError
        No segments, or a segment with no frame.
    """
    time = np.asarray(time, float)
    _checks.require(segments, "segment folds need the capture's movement segments; this "
                              "capture has none: use contiguous blocks (--folds K) instead")
    folds = [Fold(str(seg["name"]), _in_segment(segments, i, time))
             for i, seg in enumerate(segments)]
    for seg, fold in zip(segments, folds, strict=True):
        _checks.require(fold.test.any(), f"the segment {seg['name']!r} ({seg['start_s']}-"
                                         f"{seg['stop_s']} s) holds no frame of the capture")
    return folds


def block_folds(n_frames: int, k: int) -> list[Fold]:
    """``k`` contiguous blocks of (nearly) equal length, each left out once (interpolation).

    Raises
    ------
    WristlibError
        ``k`` below 2 or above the number of frames.
    """
    k = _checks.count(k, "the number of folds", "blocks of frames, each held out once",
                      minimum=2)
    _checks.require(k <= n_frames, f"{k} folds of {n_frames} frames: each fold needs a frame; "
                                   f"ask for at most {n_frames}")
    edges = np.linspace(0, n_frames, k + 1).round().astype(int)
    frame = np.arange(n_frames)
    return [Fold(f"block {i + 1} of {k}", (frame >= edges[i]) & (frame < edges[i + 1]))
            for i in range(k)]


def _fit_two_axis(points):
    with warnings.catch_warnings():
        # undetermined axes still give a usable surface, which is all a distance needs
        warnings.simplefilter("ignore", WristlibWarning)
        return fit_two_axis(points)


@dataclass(frozen=True)
class Model:
    """A joint model as cross-validation sees it: a fit, a distance to its surface, a size."""

    name: str
    fit: object = field(repr=False)
    distance: object = field(repr=False)
    n_parameters: int


#: The models of the fair test: the ball, the ellipsoid (algebraic k = 4 and refined), the
#: two-axis wrist. ``"ellipsoid"`` is the refined fit.
MODELS = {model.name: model for model in (
    Model("sphere", fit_sphere, lambda p, s: np.abs(distance_to_sphere(p, s)[0]), 4),
    Model("ellipsoid_k4", fit_ellipsoid, lambda p, e: np.abs(distance_to_ellipsoid(p, e)[0]), 9),
    Model("ellipsoid", lambda p: refine_ellipsoid(initial=fit_ellipsoid(p)),
          lambda p, e: np.abs(distance_to_ellipsoid(p, e)[0]), 9),
    Model("two_axis", _fit_two_axis, lambda p, fit: two_axis_distance(p, fit)[0], 9),
)}


@dataclass(frozen=True)
class ModelScore:
    """One model's fitted and held-out RMS distance, m.

    Attributes
    ----------
    name : str
    n_parameters : int
    fit_rms : float or None
        RMS distance of all valid frames to the model fitted to all of them (None: that fit
        failed, ``fit_error`` says why).
    heldout_rms : float or None
        RMS distance of the held-out frames to the surfaces fitted without them, pooled over
        the identified folds (None when no fold is identified).
    heldout_rms_ci : (2,) tuple or None
        Percentile bootstrap interval of ``heldout_rms`` (module docstring).
    folds : tuple of dict
        Per fold ``name``, ``frames`` (held out), ``identified``, ``reason`` (why not),
        ``fit_rms`` (of its training frames) and ``heldout_rms``.
    fit_error : str or None
    """

    name: str
    n_parameters: int
    fit_rms: float | None
    heldout_rms: float | None
    heldout_rms_ci: tuple | None
    folds: tuple
    fit_error: str | None = None

    @property
    def unidentified_folds(self) -> list[str]:
        """Names of the folds the model could not be fitted or scored on."""
        return [fold["name"] for fold in self.folds if not fold["identified"]]


def _score_fold(model, points, train, test):
    """One fold: (record, held-out squared distances in time order or None)."""
    record = {"frames": int(test.sum()), "identified": False, "reason": None,
              "fit_rms": None, "heldout_rms": None}
    if train.sum() < 2 * model.n_parameters:
        record["reason"] = (f"{int(train.sum())} training frames for {model.n_parameters} "
                            f"parameters")
        return record, None
    try:
        shape = model.fit(points[train])
    except FitError as err:
        record["reason"] = f"the fit failed: {err}"
        return record, None
    squared = model.distance(points[test], shape) ** 2
    record.update(identified=True, fit_rms=float(shape.rms),
                  heldout_rms=float(np.sqrt(np.mean(squared))))
    return record, squared


def _block_sums(squared_by_fold, block):
    """Sums of squared distances and counts of contiguous sub-blocks of ``block`` frames."""
    sums, counts = [], []
    for squared in squared_by_fold:
        for start in range(0, len(squared), block):
            chunk = squared[start:start + block]
            sums.append(chunk.sum())
            counts.append(len(chunk))
    return np.array(sums), np.array(counts)


def _interval(squared_by_fold, block, n_resamples, level, rng):
    """Percentile interval of the pooled RMS, resampling sub-blocks with replacement."""
    sums, counts = _block_sums(squared_by_fold, block)
    if len(sums) < MIN_BLOCKS:
        warnings.warn(f"only {len(sums)} sub-blocks of {block} frames to resample: the "
                      f"interval of the held-out RMS is rough; use shorter blocks", stacklevel=3)
    pick = rng.integers(0, len(sums), size=(n_resamples, len(sums)))
    rms = np.sqrt(sums[pick].sum(axis=1) / counts[pick].sum(axis=1))
    tail = 100 * (1 - level) / 2
    return tuple(float(v) for v in np.percentile(rms, [tail, 100 - tail]))


def cross_validate(points, folds, models=tuple(MODELS), *, block_frames: int = BLOCK_FRAMES,
                   n_resamples: int = N_RESAMPLES, level: float = 0.95,
                   seed: int = 0) -> dict[str, ModelScore]:
    """Blocked cross-validation of joint models on a hand marker's path.

    Parameters
    ----------
    points : (n, 3) array, m
        The hand marker in the forearm frame, in time order; rows with NaN (drop-outs) are
        left out of every fit and score.
    folds : list of Fold
        Disjoint masks of ``n`` frames (:func:`segment_folds`, :func:`block_folds`).
    models : sequence of str
        Keys of :data:`MODELS`.
    block_frames : int
        Length of the contiguous sub-blocks of held-out frames the interval resamples.
    n_resamples : int
        Bootstrap resamples.
    level : float
        Coverage of the interval.
    seed : int
        Seed of the resampling; every model gets the same stream, so with the same folds
        identified their intervals resample the same blocks.

    Returns
    -------
    dict of str to ModelScore

    Raises
    ------
    WristlibError
        Points not (n, 3); fewer than two folds, folds of the wrong length or overlapping, a
        fold without a valid frame; an unknown model; a bad bootstrap setting.
    """
    points = _checks.shaped(points, (3,), "points", "the hand marker in metres", leading=1,
                            nan=True)
    valid = np.all(np.isfinite(points), axis=1)
    _check_folds(folds, valid)
    unknown = [name for name in models if name not in MODELS]
    _checks.require(not unknown, f"unknown model(s) {unknown}; the models are {list(MODELS)}")
    _checks.require(0 < level < 1 and int(n_resamples) >= 100 and int(block_frames) >= 1,
                    f"level must be in (0, 1), n_resamples >= 100 and block_frames >= 1; got "
                    f"{level}, {n_resamples}, {block_frames}")
    return {name: _score_model(MODELS[name], points, valid, folds, int(block_frames),
                               int(n_resamples), level, seed) for name in models}


def _check_folds(folds, valid):
    require = _checks.require
    require(len(folds) >= 2, f"a cross-validation needs at least two folds, got {len(folds)}")
    covered = np.zeros(len(valid), dtype=int)
    for fold in folds:
        test = np.asarray(fold.test, dtype=bool)
        require(test.shape == valid.shape, f"fold {fold.name!r} masks {test.shape[0]} frames, "
                                           f"the points have {valid.shape[0]}")
        require(np.any(test & valid), f"fold {fold.name!r} holds no valid frame to score")
        covered += test
    require(np.all(covered <= 1), "the folds overlap: each frame may be held out once at most")


def _score_model(model, points, valid, folds, block, n_resamples, level, seed):
    fit_rms, fit_error = None, None
    try:
        fit_rms = float(model.fit(points[valid]).rms)
    except FitError as err:
        fit_error = str(err)
    records, squared = [], []
    for fold in folds:
        test = np.asarray(fold.test, dtype=bool)
        record, values = _score_fold(model, points, valid & ~test, valid & test)
        records.append({"name": fold.name, **record})
        if values is not None:
            squared.append(values)
    heldout, interval = None, None
    if squared:
        heldout = float(np.sqrt(np.mean(np.concatenate(squared))))
        interval = _interval(squared, block, n_resamples, level, np.random.default_rng(seed))
    return ModelScore(model.name, model.n_parameters, fit_rms, heldout, interval,
                      tuple(records), fit_error)
