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
from .fit import Ellipsoid, FitError, Sphere, _left_jacobian_so3, fit_sphere

__all__ = ["Identifiability", "diagnose", "fit_radius_held", "fit_with_prior", "Z_IDENTIFIED"]

# A curvature less than two standard errors from zero cannot be told from a flat direction.
Z_IDENTIFIED = 2.0
_CELLS = 412  # equal-area cells of the sphere of directions for the coverage (~10 deg each)
_PARAMETERS = ("c_x", "c_y", "c_z", "A_xx", "A_yy", "A_zz", "A_yz", "A_xz", "A_xy")
_NUDGE = 0.05  # log-radius offset of the start from the sphere (5 %)
_PAIRS = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))


def _points(points) -> np.ndarray:
    array = _checks.shaped(points, (3,), "points", "the hand path in metres", leading=1, nan=True)
    array = array[np.isfinite(array).all(axis=1)]
    if len(array) < 9:
        raise FitError(f"an ellipsoid needs at least 9 points with no NaN, got {len(array)}")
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
    occupied = np.unique(np.argmax(directions @ cells.T, axis=1))
    return occupied.size / _CELLS


def _shape_jacobian(unit: np.ndarray, center: np.ndarray, radius: float) -> np.ndarray:
    """d(distance)/d(c, A) at the sphere, first order at the closest points: (n, 9)."""
    offset = unit - center
    w = radius * offset / np.linalg.norm(offset, axis=1, keepdims=True)  # closest - centre
    shape = np.eye(3) / radius**2
    gradient = 2 * w @ shape
    norm = np.linalg.norm(gradient, axis=1, keepdims=True)
    columns = [gradient] + [-(w[:, i] * w[:, j] * (1 if i == j else 2))[:, None]
                            for i, j in _PAIRS]
    return np.hstack(columns) / norm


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
    jacobian = _shape_jacobian(unit, center, radius)
    singular = np.linalg.svd(jacobian, compute_uv=False)
    noise = sphere.rms / scale
    covariance = noise**2 * np.linalg.pinv(jacobian.T @ jacobian)
    z = []
    for k in range(3):
        e = frame[:, k]
        gradient = np.zeros(9)
        gradient[3:] = [e[i] * e[j] * (1 if i == j else 2) for i, j in _PAIRS]
        z.append((1 / radius**2) / np.sqrt(gradient @ covariance @ gradient))
    return Identifiability(sphere, float(sphere.rms), frame, _direction_coverage(directions), spans,
                           singular, np.array(z), len(points))


class _Problem:
    """Orthogonal distances to the ellipsoid (centre, log radii, rotation about ``axes0``),
    with the radius of axis 3 held or under a prior; residuals in units of ``noise``."""

    def __init__(self, points, axes0, noise, held=None, prior=None):
        self.points, self.axes0, self.noise = points, axes0, noise
        self.held, self.prior = held, prior  # held: log r3; prior: (log r0, sd)

    def unpack(self, x):
        log_radii = np.append(x[3:5], self.held) if self.held is not None else x[3:6]
        rotvec = x[5:8] if self.held is not None else x[6:9]
        return x[:3], np.exp(log_radii), rotvec

    def ellipsoid(self, x) -> Ellipsoid:
        center, radii, rotvec = self.unpack(x)
        return Ellipsoid(center=center, radii=radii,
                         axes=lie._exp_so3(rotvec) @ self.axes0)

    def _terms(self, x):
        center, radii, rotvec = self.unpack(x)
        axes = lie._exp_so3(rotvec) @ self.axes0
        local = (self.points - center) @ axes
        e = Ellipsoid(center=np.zeros(3), radii=radii, axes=np.eye(3))
        signed, closest = distance_to_ellipsoid(local, e)
        normal = closest / radii**2
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        jac_c = -normal @ axes.T
        jac_r = -normal * closest
        moment = np.cross(closest @ axes.T, normal @ axes.T)
        jac_w = -moment @ _left_jacobian_so3(rotvec)
        if self.held is not None:
            jac_r = jac_r[:, :2]
        return signed, np.hstack([jac_c, jac_r, jac_w])

    def residuals(self, x):
        signed, _ = self._terms(x)
        out = signed / self.noise
        if self.prior is not None:
            log_r0, sd = self.prior
            out = np.append(out, (x[3:6] - log_r0) / sd)
        return out

    def jacobian(self, x):
        _, jac = self._terms(x)
        jac = jac / self.noise
        if self.prior is not None:
            extra = np.zeros((3, jac.shape[1]))
            extra[:, 3:6] = np.eye(3) / self.prior[1]
            jac = np.vstack([jac, extra])
        return jac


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


def _initial_fit(points):
    report = diagnose(points)
    sphere = report.sphere
    return report, sphere.center, np.log(sphere.radius), report.frame


def fit_radius_held(points, radius_m: float | None = None, *, max_nfev: int = 200) -> Ellipsoid:
    """Orthogonal-distance ellipsoid with the radius along the patch's normal **held**.

    The other eight parameters (centre, two radii, orientation) are fitted from the best
    sphere; the held radius is ``radius_m`` (default: the sphere's radius), chosen, not
    estimated, and the result's ``method`` says so.
    """
    points = _points(points)
    report, center, log_r, frame = _initial_fit(points)
    held = report.sphere.radius if radius_m is None else _checks.positive(
        radius_m, "radius_m", "the held radius in metres")
    problem = _Problem(points, frame, report.noise_m, held=np.log(held))
    # The sphere is a stationary point of the held problem (its symmetry makes every
    # rotation and the split of the two free radii neutral), so start just off it.
    x0 = np.concatenate([center, [log_r + _NUDGE, log_r - _NUDGE], np.zeros(3)])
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
    report, center, log_r, frame = _initial_fit(points)
    problem = _Problem(points, frame, report.noise_m, prior=(np.log(radius_m), log_sd))
    x0 = np.concatenate([center, [log_r + _NUDGE, log_r - _NUDGE, log_r], np.zeros(3)])
    method = (f"MAP: orthogonal distance with a log-normal prior on each radius (median "
              f"{1000 * radius_m:.1f} mm, log sd {log_sd:g}); the prior sets what the data "
              "leave free")
    return _solve_problem(problem, x0, method, max_nfev)
