"""What a capture's hand path can and cannot tell about the wrist's ellipsoid, and what to use.

On real captures the orthogonal-distance refinement of :func:`wristlib.fit.refine_ellipsoid`
often runs away: a radius grows without bound while the distances keep falling. This module
says why, in numbers, and offers three fits that a researcher can use instead, each labelled
for what it is.

**Why.** The hand marker covers a patch of the surface, and a patch determines, besides its
place, little more than its two curvatures. :func:`diagnose` measures

* the **coverage**: the share of directions seen from the centre of the best sphere (412 cells
  of equal area) that hold data, and the patch's angular spans along its two tangent
  directions;
* the **Jacobian** of the ellipsoid's orthogonal distances with respect to its 9 parameters
  (centre and the 6 entries of the shape matrix ``A`` of ``(x - c)^T A (x - c) = 1``),
  evaluated at the best sphere on points scaled to unit size: its singular values and
  condition number;
* for each direction of the patch's frame (two tangents and the **normal**, the mean direction
  of the data from the centre), the curvature ``e^T A e = 1/r^2`` divided by its linearised
  standard error (from the residual scatter about the sphere): below 2, the data cannot tell
  that radius from an infinite one, i.e. it is **not identified**. Two approximations pull
  the z-scores in opposite directions. On a surface far from a sphere the scatter is partly
  misfit, which makes the standard errors too large and the z-scores too small (on the real
  captures the best ellipsoid with one radius held scatters 6-24 % less than the sphere, so
  the z-scores would rise by 7-31 %). And the standard errors treat the frames as
  independent; consecutive frames of a capture are not, which makes the z-scores too large,
  by the square root of the residuals' correlation time in frames (about 2 to 4 on the real
  captures). So a z above 2 is a necessary condition for a determined radius, not a
  guarantee, and a z well below 2 (as on most real captures) is telling.

**Instead.** :func:`fit_radius_held` refines the ellipsoid with the radius along the normal
held at a value the researcher chooses (by default the best sphere's); :func:`fit_with_prior`
refines all radii under a log-normal prior towards a radius the researcher gives (a MAP
estimate: the prior, not the data, sets what the data leave free); and the least-squares
sphere of :func:`wristlib.fit.fit_sphere` has one curvature, which is what a small patch shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from . import _checks, lie
from .distance import distance_to_ellipsoid
from .fit import Ellipsoid, FitError, Sphere, _OrthogonalDistance, fit_sphere

__all__ = ["Identifiability", "diagnose", "fit_radius_held", "fit_with_prior", "Z_IDENTIFIED"]

# A curvature less than two standard errors from zero cannot be told from a flat direction.
Z_IDENTIFIED = 2.0
_CELLS = 412  # equal-area cells of the sphere of directions for the coverage (~10 deg each)
_NUDGE = 0.05  # log-radius offset of the start from the sphere (5 %)
# The Jacobian's 9 columns are c_x, c_y, c_z, A_xx, A_yy, A_zz, A_yz, A_xz, A_xy: the entries of
# the symmetric A in that order; an off-diagonal one counts twice in eᵀAe.
_I, _J = np.array([0, 1, 2, 1, 0, 0]), np.array([0, 1, 2, 2, 2, 1])
_WEIGHT = np.where(_I == _J, 1.0, 2.0)


def _points(points) -> np.ndarray:
    array = _checks.shaped(points, (3,), "points", "the hand path in metres", leading=1, nan=True)
    array = array[np.isfinite(array).all(axis=1)]
    _checks.require(len(array) >= 9, f"an ellipsoid needs at least 9 points with no NaN, got "
                    f"{len(array)}", FitError)
    return array


@dataclass(frozen=True, eq=False)
class Identifiability:
    """What the points determine of an ellipsoid (see the module docstring).

    Attributes
    ----------
    sphere : Sphere
        The least-squares sphere, where the Jacobian is evaluated.
    noise_m : float
        RMS distance of the points to that sphere (m).
    frame : (3, 3) array
        Columns: the patch's two tangent directions and its normal (unit vectors).
    coverage : float
        Share of the directions from the sphere's centre that hold data, 0 to 1.
    spans_deg : (2,) array
        5-95 % angular extents of the patch along the two tangent directions (degrees).
    singular_values : (9,) array
        Of the scaled Jacobian, largest first; ``condition`` is their ratio.
    curvature_z : (3,) array
        For the frame's three directions: ``1/r^2`` over its standard error.
    """

    sphere: Sphere
    noise_m: float
    frame: np.ndarray
    coverage: float
    spans_deg: np.ndarray
    singular_values: np.ndarray
    curvature_z: np.ndarray
    n_points: int

    @property
    def condition(self) -> float:
        return float(self.singular_values[0] / self.singular_values[-1])

    @property
    def unidentified(self) -> list[str]:
        """The frame directions whose radius the data do not determine."""
        names = ("tangent 1", "tangent 2", "normal")
        return [n for n, z in zip(names, self.curvature_z, strict=True) if z < Z_IDENTIFIED]

    def summary(self) -> str:
        """A few lines for people: coverage, conditioning, which radius is free."""
        free = self.unidentified
        lines = [
            f"the hand path covers {100 * self.coverage:.1f} % of the directions around the "
            f"best sphere's centre (spans {self.spans_deg[0]:.0f} x {self.spans_deg[1]:.0f} "
            f"degrees; sphere radius {1000 * self.sphere.radius:.1f} mm, scatter "
            f"{1000 * self.noise_m:.2f} mm RMS over {self.n_points} frames)",
            f"Jacobian of the ellipsoid's distances at that sphere: condition number "
            f"{self.condition:.3g} (singular values {self.singular_values[0]:.3g} to "
            f"{self.singular_values[-1]:.3g})",
            "curvature 1/r^2 over its standard error along tangent 1, tangent 2, normal: "
            + ", ".join(f"{z:.2g}" for z in self.curvature_z),
        ]
        if free:
            which = ", ".join(free[:-1]) + (" and " if len(free) > 1 else "") + free[-1]
            lines.append(f"not identified (|z| < {Z_IDENTIFIED:g}): the radius along {which}: "
                         "the data cannot tell it from an infinite one; hold a radius "
                         "(fit_radius_held), give a prior (fit_with_prior), or use the sphere")
        else:
            lines.append("every radius is determined to better than half its curvature")
        return "\n".join(lines)


def _patch_frame(directions: np.ndarray) -> np.ndarray:
    """Columns t1, t2, n: n the mean direction, t1 the main spread of the rest about it."""
    normal = directions.mean(axis=0)
    normal /= np.linalg.norm(normal)
    tangent = directions - np.outer(directions @ normal, normal)
    _, _, vt = np.linalg.svd(tangent - tangent.mean(axis=0), full_matrices=False)
    t1 = vt[0] - (vt[0] @ normal) * normal
    t1 /= np.linalg.norm(t1)
    return np.column_stack([t1, np.cross(normal, t1), normal])


def _direction_coverage(directions: np.ndarray) -> float:
    """Share of equal-area cells (a Fibonacci lattice's nearest points) holding a direction."""
    k = np.arange(_CELLS) + 0.5
    z = 1 - 2 * k / _CELLS
    phi = np.pi * (1 + 5**0.5) * k
    cells = np.column_stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z])
    return np.unique(np.argmax(directions @ cells.T, axis=1)).size / _CELLS  # occupied cells


def _shape_jacobian(directions: np.ndarray, radius: float) -> np.ndarray:
    """d(distance)/d(c, A) at the sphere, first order at the closest points: (n, 9).

    At the closest point ``c + w``, ``w = r d``, the gradient of ``(x - c)ᵀA(x - c)`` with
    ``A = I / r²`` is ``2 w / r²``, of length ``2 / r``: the distance moves by the gradient
    over its length, ``d`` per unit of ``c`` and ``-w_i w_j r / 2`` per unit of ``A_ij``.
    """
    w = radius * directions
    return np.hstack([directions, -w[:, _I] * w[:, _J] * _WEIGHT * (radius / 2)])


def diagnose(points) -> Identifiability:
    """Coverage, conditioning and identified radii of an ellipsoid fit to ``points``.

    Parameters
    ----------
    points : (n, 3) array
        The hand path in the forearm frame (m); rows with NaN are left out.
    """
    points = _points(points)
    sphere = fit_sphere(points)
    mean = points.mean(axis=0)
    scale = float(np.sqrt(np.mean(np.sum((points - mean) ** 2, axis=1))))
    unit = (points - mean) / scale
    center, radius = (sphere.center - mean) / scale, sphere.radius / scale
    offset = unit - center
    directions = offset / np.linalg.norm(offset, axis=1, keepdims=True)
    frame = _patch_frame(directions)
    local = directions @ frame
    angles = np.degrees(np.arctan2(local[:, :2], local[:, 2:]))
    spans = np.percentile(angles, 95, axis=0) - np.percentile(angles, 5, axis=0)
    jacobian = _shape_jacobian(directions, radius)
    singular = np.linalg.svd(jacobian, compute_uv=False)
    # the scatter about the sphere, in the scaled units, stands for the noise
    covariance = (sphere.rms / scale) ** 2 * np.linalg.pinv(jacobian.T @ jacobian)[3:, 3:]
    # the curvature eᵀAe along each column e of the frame depends on A alone
    gradient = frame[_I].T * frame[_J].T * _WEIGHT
    z = (1 / radius**2) / np.sqrt(np.einsum("ki,ij,kj->k", gradient, covariance, gradient))
    return Identifiability(sphere, float(sphere.rms), frame, _direction_coverage(directions), spans,
                           singular, z, len(points))


class _Problem:
    """The orthogonal distances of :func:`wristlib.fit.refine_ellipsoid` (centre, log radii,
    rotation about ``axes0``) in units of ``noise``, with the radius of axis 3 held (``held``,
    its log; the parameter left out) or a log-normal prior on the radii (``prior``: log r0,
    sd)."""

    def __init__(self, points, axes0, noise, held=None, prior=None):
        self.points, self.noise, self.held, self.prior = points, noise, held, prior
        self.distance = _OrthogonalDistance(points, axes0)

    def full(self, x) -> np.ndarray:
        """The nine parameters of the unconstrained problem."""
        return x if self.held is None else np.concatenate([x[:5], [self.held], x[5:]])

    def ellipsoid(self, x) -> Ellipsoid:
        p = self.full(x)
        return Ellipsoid(center=p[:3], radii=np.exp(p[3:6]),
                         axes=lie._exp_so3(p[6:]) @ self.distance.axes0)

    def residuals(self, x):
        out = self.distance.residuals(self.full(x)) / self.noise
        if self.prior is None:
            return out
        return np.append(out, (x[3:6] - self.prior[0]) / self.prior[1])

    def jacobian(self, x):
        jac = self.distance.jacobian(self.full(x)) / self.noise
        if self.held is not None:
            return np.delete(jac, 5, axis=1)
        return jac if self.prior is None else np.vstack([jac, np.eye(3, 9, 3) / self.prior[1]])


def _solve_problem(problem: _Problem, x0: np.ndarray, method: str, max_nfev: int) -> Ellipsoid:
    result = least_squares(problem.residuals, x0, jac=problem.jacobian, method="lm",
                           max_nfev=max_nfev)
    ellipsoid = problem.ellipsoid(result.x)
    signed, _ = distance_to_ellipsoid(problem.points, ellipsoid)
    if not result.success:
        method += f"; stopped after {result.nfev} evaluations, not converged"
    return ellipsoid.replace(rms=float(np.sqrt(np.mean(signed**2))),
                             max_abs=float(np.max(np.abs(signed))),
                             n_points=len(problem.points), method=method)


def fit_radius_held(points, radius_m: float | None = None, *, max_nfev: int = 200) -> Ellipsoid:
    """Orthogonal-distance ellipsoid with the radius along the patch's normal **held**.

    The other eight parameters (centre, two radii, orientation) are fitted from the best
    sphere; the held radius is ``radius_m`` (default: the sphere's radius), chosen, not
    estimated, and the result's ``method`` says so.
    """
    points = _points(points)
    report = diagnose(points)
    held = report.sphere.radius if radius_m is None else _checks.positive(
        radius_m, "radius_m", "the held radius in metres")
    problem = _Problem(points, report.frame, report.noise_m, held=np.log(held))
    # The sphere is a stationary point of the held problem (its symmetry makes every
    # rotation and the split of the two free radii neutral), so start just off it.
    log_r = np.log(report.sphere.radius)
    x0 = np.concatenate([report.sphere.center, [log_r + _NUDGE, log_r - _NUDGE], np.zeros(3)])
    method = (f"orthogonal distance, radius along the patch normal held at "
              f"{1000 * held:.1f} mm (not estimated)")
    return _solve_problem(problem, x0, method, max_nfev)


def fit_with_prior(points, radius_m: float, log_sd: float = 0.5, *,
                   max_nfev: int = 200) -> Ellipsoid:
    """Orthogonal-distance ellipsoid under a log-normal prior on each radius (MAP).

    Each radius has the prior median ``radius_m`` and log standard deviation ``log_sd``
    (0.5: within a factor 1.65 at one sd); the distances are weighted by the scatter about
    the best sphere. What the data do not determine, the prior sets: the ``method`` says so.
    """
    points = _points(points)
    radius_m = _checks.positive(radius_m, "radius_m", "the prior's median radius in metres")
    log_sd = _checks.positive(log_sd, "log_sd", "the prior's log standard deviation")
    report = diagnose(points)
    problem = _Problem(points, report.frame, report.noise_m, prior=(np.log(radius_m), log_sd))
    log_r = np.log(report.sphere.radius)
    x0 = np.concatenate([report.sphere.center, [log_r + _NUDGE, log_r - _NUDGE, log_r],
                         np.zeros(3)])
    method = (f"MAP: orthogonal distance with a log-normal prior on each radius (median "
              f"{1000 * radius_m:.1f} mm, log sd {log_sd:g}); the prior sets what the data "
              "leave free")
    return _solve_problem(problem, x0, method, max_nfev)
