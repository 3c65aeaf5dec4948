"""The checks of the inverse kinematics' arguments, made once where they enter the public API."""

from __future__ import annotations

import numpy as np

from .. import _checks
from ..errors import WristlibError

# Largest normal_tol (a sine) that still means "normal to the surface": 1e-2 is 0.6°.
_MAX_NORMAL_TOL = 1e-2


def _check_joint(joint) -> int:
    # dG is optional: without it the position Jacobian comes from S.
    return _checks.joint(joint, "joint", ("dof", "G", "S", "position"))


def _as_points(x, name: str) -> np.ndarray:
    """Target points (..., 3); NaN rows are left to :func:`_check_finite_targets` or ``omit``."""
    return _checks.points(x, name, "target points in metres", nan=True)


def _check_finite_targets(t: np.ndarray, name: str) -> None:
    bad = ~np.all(np.isfinite(t), axis=-1)
    if np.any(bad):
        where = np.argwhere(np.atleast_1d(bad))[:5].tolist()
        raise WristlibError(f"{name} has {int(np.count_nonzero(bad))} NaN point(s) (first at "
                            f"index {where}); drop or interpolate missing frames first, or "
                            f"call track(..., nan_policy='omit').")


def _as_q(q, dof: int, lead: tuple[int, ...], name: str) -> np.ndarray:
    a = _checks.shaped(q, (dof,), name, f"joint coordinates in radians, for a joint with {dof} "
                       f"degree(s) of freedom")
    try:
        return np.broadcast_to(a, lead + (dof,)).copy()
    except ValueError:
        raise WristlibError(f"{name} of shape {a.shape} does not broadcast against the "
                            f"targets' leading shape {lead}.") from None


def _as_limits(limits, dof: int) -> tuple[np.ndarray, np.ndarray]:
    if limits is None:
        return np.full(dof, -np.inf), np.full(dof, np.inf)
    lim = _checks.real_array(limits, "limits", f"(lower, upper) per coordinate in radians, "
                             f"shape ({dof}, 2)")
    if lim.shape != (dof, 2):
        raise WristlibError(f"limits must have shape ({dof}, 2): (lower, upper) per "
                            f"coordinate; got shape {lim.shape}. Use ±inf for an unbounded "
                            f"coordinate.")
    if np.any(np.isnan(lim)):
        raise WristlibError("limits contain NaN; use -inf / inf for an unbounded side.")
    if np.any(lim[:, 0] >= lim[:, 1]):
        k = int(np.argmax(lim[:, 0] >= lim[:, 1]))
        raise WristlibError(f"limits of coordinate {k} are not increasing: lower "
                            f"{lim[k, 0]} >= upper {lim[k, 1]}.")
    return lim[:, 0].copy(), lim[:, 1].copy()


def _options(joint, damping, tol, normal_tol, max_iterations, limits):
    dof = _check_joint(joint)
    normal = _checks.positive(normal_tol, "normal_tol", "a sine of an angle")
    if normal >= _MAX_NORMAL_TOL:
        # ‖Jᵀe‖ ≤ ‖J‖‖e‖ always (Cauchy–Schwarz): a sine of 1 or more would certify any start.
        raise WristlibError(f"normal_tol is the sine of the angle the residual may make with "
                            f"the surface normal at a closest point; it must be below "
                            f"{_MAX_NORMAL_TOL} (default 1e-10), got {normal_tol!r}.")
    return (dof, _checks.positive(damping, "damping", "the relative damping λ"),
            _checks.positive(tol, "tol", "a distance in metres"), normal,
            _checks.count(max_iterations, "max_iterations", "iterations per target"),
            *_as_limits(limits, dof))
