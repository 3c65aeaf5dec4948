"""Starting coordinates for the solver: the closest configuration of a coarse grid."""

from __future__ import annotations

import numpy as np

from .. import _checks
from ..errors import WristlibError
from ._inputs import _as_limits, _as_points, _check_finite_targets, _check_joint

# Largest number of grid_guess configurations (samples ** dof): a million positions cost a
# second; beyond that a finer grid buys nothing that the solver does not do better.
_GRID_MAX = 1_000_000
# Memory budget (float64 entries) of one block of grid_guess distances.
_GRID_BLOCK = 2_000_000


def _grid_axes(lower: np.ndarray, upper: np.ndarray, samples: int) -> list[np.ndarray]:
    axes = []
    for lo, hi in zip(lower, upper, strict=True):
        a = lo if np.isfinite(lo) else -np.pi
        b = hi if np.isfinite(hi) else np.pi
        # Cell centres, not edges: on (−π, π) with an even count they avoid 0, ±π/2 and ±π,
        # where the polar parametrisations have their poles and singular Jacobians.
        axes.append(a + (np.arange(samples) + 0.5) * (b - a) / samples)
    return axes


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
    """
    dof = _check_joint(joint)
    t = _as_points(targets, "targets")
    _check_finite_targets(t, "targets")
    lower, upper = _as_limits(limits, dof)
    if samples is None:
        samples = 12 if dof <= 2 else 8
    samples = _checks.count(samples, "samples", "grid points per coordinate", minimum=1)
    if samples ** dof > _GRID_MAX:
        raise WristlibError(f"samples={samples} makes a grid of {samples}^{dof} "
                            f"configurations; at most {_GRID_MAX} are allowed (the solver "
                            f"refines the start anyway).")
    mesh = np.meshgrid(*_grid_axes(lower, upper, samples), indexing="ij")
    grid_q = np.stack([m.ravel() for m in mesh], axis=-1)
    grid_p = np.asarray(joint.position(grid_q), dtype=float)
    flat = t.reshape(-1, 3)
    best = np.empty(len(flat), dtype=int)
    step = max(1, _GRID_BLOCK // max(1, len(grid_q)))
    for start in range(0, len(flat), step):
        block = flat[start:start + step]
        d2 = np.sum((block[:, None, :] - grid_p[None, :, :]) ** 2, axis=-1)
        best[start:start + step] = np.argmin(d2, axis=1)
    return grid_q[best].reshape(t.shape[:-1] + (dof,))
