"""The checks of the inverse kinematics' arguments, made once where they enter the public API."""

from __future__ import annotations

import math

import numpy as np

from .._joint_like import joint_dof
from ._result import IKError

# Largest normal_tol (a sine) that still means "normal to the surface": 1e-2 is 0.6°.
_MAX_NORMAL_TOL = 1e-2


def _check_joint(joint) -> int:
    # dG is optional: without it the position Jacobian comes from S.
    return joint_dof(joint, "joint", ("dof", "G", "S", "position"), IKError)


def _as_points(x, name: str) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as err:
        raise IKError(f"{name} must be an array of numbers; got {type(x).__name__}: "
                      f"{err}") from None
    if a.ndim < 1 or a.shape[-1] != 3:
        raise IKError(f"{name} must have shape (..., 3) (points in metres); got shape "
                      f"{a.shape}.")
    return a


def _check_finite_targets(t: np.ndarray, name: str) -> None:
    bad = ~np.all(np.isfinite(t), axis=-1)
    if np.any(bad):
        where = np.argwhere(np.atleast_1d(bad))[:5].tolist()
        raise IKError(f"{name} has {int(np.count_nonzero(bad))} NaN or infinite point(s) "
                      f"(first at index {where}); drop or interpolate missing frames first, "
                      f"or call track(..., nan_policy='omit').")


def _as_q(q, dof: int, lead: tuple[int, ...], name: str) -> np.ndarray:
    try:
        a = np.asarray(q, dtype=float)
    except (TypeError, ValueError) as err:
        raise IKError(f"{name} must be an array of numbers; got {type(q).__name__}: "
                      f"{err}") from None
    if a.ndim == 0 or a.shape[-1] != dof:
        raise IKError(f"{name} must have shape (..., {dof}) for a joint with {dof} degree(s) "
                      f"of freedom; got shape {a.shape}.")
    if not np.all(np.isfinite(a)):
        raise IKError(f"{name} contains NaN or infinity.")
    try:
        return np.broadcast_to(a, lead + (dof,)).copy()
    except ValueError:
        raise IKError(f"{name} of shape {a.shape} does not broadcast against the targets' "
                      f"leading shape {lead}.") from None


def _as_limits(limits, dof: int) -> tuple[np.ndarray, np.ndarray]:
    if limits is None:
        return np.full(dof, -np.inf), np.full(dof, np.inf)
    try:
        lim = np.array(limits, dtype=float)
    except (TypeError, ValueError) as err:
        raise IKError(f"limits must be numbers of shape ({dof}, 2): (lower, upper) per "
                      f"coordinate in radians; got {limits!r}: {err}") from None
    if lim.shape != (dof, 2):
        raise IKError(f"limits must have shape ({dof}, 2): (lower, upper) per coordinate; got "
                      f"shape {lim.shape}. Use ±inf for an unbounded coordinate.")
    if np.any(np.isnan(lim)):
        raise IKError("limits contain NaN; use -inf / inf for an unbounded side.")
    if np.any(lim[:, 0] >= lim[:, 1]):
        k = int(np.argmax(lim[:, 0] >= lim[:, 1]))
        raise IKError(f"limits of coordinate {k} are not increasing: lower {lim[k, 0]} >= "
                      f"upper {lim[k, 1]}.")
    return lim[:, 0].copy(), lim[:, 1].copy()


def _check_positive(value, name: str, *, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise IKError(f"{name} must be a number; got {value!r}.") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise IKError(f"{name} must be a finite {'non-negative' if allow_zero else 'positive'} "
                      f"number; got {value!r}.")
    return v


def _check_iterations(value) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
        raise IKError(f"max_iterations must be a non-negative integer; got {value!r}.")
    return int(value)


def _options(joint, damping, tol, normal_tol, max_iterations, limits):
    dof = _check_joint(joint)
    normal = _check_positive(normal_tol, "normal_tol")
    if normal >= _MAX_NORMAL_TOL:
        # ‖Jᵀe‖ ≤ ‖J‖‖e‖ always (Cauchy–Schwarz): a sine of 1 or more would certify any start.
        raise IKError(f"normal_tol is the sine of the angle the residual may make with the "
                      f"surface normal at a closest point; it must be below {_MAX_NORMAL_TOL} "
                      f"(default 1e-10), got {normal_tol!r}.")
    return (dof, _check_positive(damping, "damping"), _check_positive(tol, "tol"),
            normal, _check_iterations(max_iterations), *_as_limits(limits, dof))
