"""The checks of the inverse kinematics' arguments, made once where they enter the public API."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import _checks
from ..errors import WristlibError

# Largest normal_tol (a sine) that still means "normal to the surface": 1e-2 is 0.6°.
_MAX_NORMAL_TOL = 1e-2


class _Options(NamedTuple):
    """The checked options of a solve, shared by every target: limits ``lower``, ``upper``."""

    dof: int
    damping: float
    tol: float
    normal_tol: float
    max_iterations: int
    lower: np.ndarray
    upper: np.ndarray
    curvature: bool
    bounded: bool  # limits were given (held coordinates are looked for)


def _check_joint(joint) -> int:
    return _checks.joint(joint, "joint", ("dof", "G", "S", "position"))  # dG is optional


def _as_points(x, name: str, finite: bool = True, frames: bool = False) -> np.ndarray:
    """Target points (..., 3), or (n, 3) with ``frames``; NaN rows are refused with ``finite``."""
    what = ("target points in metres, one per frame" if frames else
            "x, y, z: target points in metres")  # the wording of _checks.points
    t = _checks.shaped(x, (3,), name, what, leading=1 if frames else None, nan=True)
    bad = ~np.all(np.isfinite(t), axis=-1)
    where = np.argwhere(np.atleast_1d(bad))[:5].tolist()
    _checks.require(not (finite and np.any(bad)), f"{name} has {int(np.count_nonzero(bad))} NaN "
                    f"point(s) (first at index {where}); drop or interpolate missing frames "
                    f"first, or call track(..., nan_policy='omit').")
    return t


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
    _checks.require(lim.shape == (dof, 2), f"limits must have shape ({dof}, 2): (lower, upper) "
                    f"per coordinate; got shape {lim.shape}. Use ±inf for an unbounded coordinate.")
    _checks.require(not np.any(np.isnan(lim)), "limits contain NaN; use -inf / inf for an "
                    "unbounded side.")
    k = int(np.argmax(lim[:, 0] >= lim[:, 1]))
    _checks.require(lim[k, 0] < lim[k, 1], f"limits of coordinate {k} are not increasing: "
                    f"lower {lim[k, 0]} >= upper {lim[k, 1]}.")
    return lim[:, 0].copy(), lim[:, 1].copy()


def _options(joint, damping, tol, normal_tol, max_iterations, limits, curvature) -> _Options:
    dof = _check_joint(joint)
    normal = _checks.positive(normal_tol, "normal_tol", "a sine of an angle")
    # ‖Jᵀe‖ ≤ ‖J‖‖e‖ always (Cauchy–Schwarz): a sine of 1 or more would certify any start.
    _checks.require(normal < _MAX_NORMAL_TOL, f"normal_tol is the sine of the angle the "
                    f"residual may make with the surface normal at a closest point; it must be "
                    f"below {_MAX_NORMAL_TOL} (default 1e-10), got {normal_tol!r}.")
    return _Options(dof, _checks.positive(damping, "damping", "the relative damping λ"),
                    _checks.positive(tol, "tol", "a distance in metres"), normal,
                    _checks.count(max_iterations, "max_iterations", "iterations per target"),
                    *_as_limits(limits, dof), bool(curvature), limits is not None)
