"""What a solve returns: :class:`IKResult` and the reasons a solve stops."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Why a solve stopped. ``converged`` is True for the first two.
REASONS = {
    "reached": "the child origin is on the target (error <= tol)",
    "closest": "the residual is normal to the joint surface and the distance is a local "
               "minimum there (first- and second-order tests): a local closest point of an "
               "off-surface target",
    "at_limit": "the closest point within the joint limits: a coordinate is held at a limit, "
                "so the residual is not normal to the surface there",
    "singular": "stopped where the position Jacobian loses rank (a pole of the joint's "
                "parametrisation, or a joint whose origin does not move); restart from another "
                "q0 — unless the closest point is the pole itself, where error is still right",
    "saddle": "the residual is normal to the surface but the distance is not a minimum there "
              "(a saddle or a farthest point) and no step along the negative curvature lowered "
              "it; restart from another q0",
    "max_iterations": "max_iterations reached before the target or a closest point",
    "nan_target": "the target was NaN (track with nan_policy='omit')",
}
_CONVERGED = ("reached", "closest", "at_limit")
_CODES = {name: code for code, name in enumerate(REASONS)}
_NAMES = np.array(list(REASONS), dtype=object)
_RUNNING = -1




@dataclass(frozen=True)
class IKResult:
    """The outcome of :func:`solve` or :func:`track`.

    Attributes
    ----------
    q : ndarray, shape (..., dof)
        Joint coordinates where the solver stopped (radians).
    position : ndarray, shape (..., 3)
        The child origin ``p(q)`` there (metres).
    error : ndarray, shape (...)
        ``‖position − target‖`` (metres): the paper's remaining shortest distance.
    iterations : ndarray of int, shape (...)
        Levenberg–Marquardt iterations used (accepted and rejected steps).
    converged : ndarray of bool, shape (...)
        True when the target was reached or a closest point was certified.
    reason : ndarray of str, shape (...)
        One of :data:`REASONS`.

    For a single target ``(3,)`` the leading shape is ``()``: ``error`` is a 0-d array and
    ``q`` has shape ``(dof,)``.
    """

    q: np.ndarray
    position: np.ndarray
    error: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    reason: np.ndarray


def _result(q, p, targets, iterations, code) -> IKResult:
    error = np.linalg.norm(p - targets, axis=-1)
    reason = _NAMES[code]
    converged = np.isin(reason, _CONVERGED)
    return IKResult(q=q, position=p, error=error, iterations=iterations, converged=converged,
                    reason=reason.astype(str))
