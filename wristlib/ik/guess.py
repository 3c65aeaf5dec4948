"""Starting coordinates for the solver: the closest configuration of a coarse grid."""

from __future__ import annotations

import numpy as np

from .. import _checks
from ._inputs import _as_limits, _as_points, _check_joint

# Largest number of grid_guess configurations (samples ** dof): a million positions cost a
# second; beyond that a finer grid buys nothing that the solver does not do better.
_GRID_MAX = 1_000_000
# Memory budget (float64 entries) of one block of grid_guess distances.
_GRID_BLOCK = 2_000_000


def grid_guess(joint, targets, *, limits=None, samples: int | None = None) -> np.ndarray:
    """Starting coordinates: the configuration of a coarse grid closest to each target.

    The grid has ``samples`` cell centres per coordinate across the limits (or (−π, π) where a
    coordinate is unbounded), which keeps the start off the poles of polar parametrisations and
    near the global closest point.

    Parameters
    ----------
    joint : Joint
    targets : array_like, shape (..., 3)
        Target points (m), finite.
    limits : array_like, shape (dof, 2), optional
        Joint limits (radians).
    samples : int, optional
        Grid points per coordinate; default 12 for one or two degrees of freedom, 8 for more.

    Returns
    -------
    ndarray, shape (..., dof)

    Examples
    --------
    With 4 samples per coordinate the grid's cell centres are at ±π/4 and ±3π/4:

    >>> from wristlib.joints import EllipsoidJoint
    >>> wrist = EllipsoidJoint([0.110, 0.0773, 0.0614])
    >>> grid_guess(wrist, wrist.position([1.2, 0.3]), samples=4).round(4)
    array([0.7854, 0.7854])
    """
    dof = _check_joint(joint)
    t = _as_points(targets, "targets")
    lower, upper = _as_limits(limits, dof)
    if samples is not None:
        samples = _checks.count(samples, "samples", "grid points per coordinate", minimum=1)
    return _grid_guess(joint, t.reshape(-1, 3), lower, upper, samples).reshape(
        t.shape[:-1] + (dof,))


def _grid_guess(joint, flat, lower, upper, samples: int | None = None) -> np.ndarray:
    """:func:`grid_guess` of checked targets ``flat`` (m, 3): the start (m, dof)."""
    dof = len(lower)
    samples = samples or (12 if dof <= 2 else 8)  # (0 is refused by grid_guess)
    _checks.require(samples ** dof <= _GRID_MAX, f"samples={samples} makes a grid of "
                    f"{samples}^{dof} configurations; at most {_GRID_MAX} are allowed (the "
                    f"solver refines the start anyway).")
    a = np.where(np.isfinite(lower), lower, -np.pi)
    b = np.where(np.isfinite(upper), upper, np.pi)
    # Cell centres, not edges: on (−π, π) with an even count they avoid 0, ±π/2 and ±π,
    # where the polar parametrisations have their poles and singular Jacobians.
    axes = a[:, None] + (np.arange(samples) + 0.5) * (b - a)[:, None] / samples
    grid_q = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dof)
    grid_p = np.asarray(joint.position(grid_q), dtype=float)
    best = np.empty(len(flat), dtype=int)
    step = max(1, _GRID_BLOCK // max(1, len(grid_q)))
    for start in range(0, len(flat), step):
        d2 = np.sum((flat[start:start + step, None, :] - grid_p[None, :, :]) ** 2, axis=-1)
        best[start:start + step] = np.argmin(d2, axis=1)
    return grid_q[best]
