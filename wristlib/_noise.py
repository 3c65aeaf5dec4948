"""The measurement noise of a marker trajectory, estimated from the trajectory itself.

A wrist moves smoothly at 60 Hz; white measurement noise does not. The third difference
``e_t = p_{t+3} - 3 p_{t+2} + 3 p_{t+1} - p_t`` removes any motion that is quadratic over four
frames (what is left of the book's motion is about 2 µm, against 0.3 mm of noise) and turns
white noise of covariance ``Σ`` into noise of covariance ``(1 + 9 + 9 + 1) Σ = 20 Σ``. So
``e eᵀ / 20``, averaged over a short window, estimates the full 3 x 3 covariance of the noise
at every frame, including its correlation between directions, which the residuals of a fit
(their normal components only) cannot show.
"""

from __future__ import annotations

import numpy as np

from ._checks import require
from .errors import FitError

# Third-difference weights and their white-noise gain.
_WEIGHTS = np.array([-1.0, 3.0, -3.0, 1.0])
_GAIN = float(_WEIGHTS @ _WEIGHTS)
# A difference this many times the median is a jump (a gap the caller removed, a swap of
# markers), not noise.
_JUMP = 10.0


def noise_covariance(points: np.ndarray, window: int = 31) -> np.ndarray:
    """Per-frame covariance of the white noise of a trajectory, from its third differences.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        In time order at a constant rate; NaN rows (drop-outs) break the differences there.
    window : int
        Frames averaged about each frame (odd): the noise of the hand marker in the forearm
        frame changes with the posture, so the average is local.

    Returns
    -------
    ndarray, shape (n, 3, 3)
        The estimate at every frame (frames with no difference in their window get the mean
        over the trajectory).

    Raises
    ------
    FitError
        No four consecutive finite frames: the noise cannot be told from the motion.
    """
    n = len(points)
    diff = np.full((n, 3), np.nan)
    if n >= 4:
        diff[1:n - 2] = sum(w * points[k:n - 3 + k] for k, w in enumerate(_WEIGHTS))
    ok = np.isfinite(diff).all(axis=1)
    require(ok.any(), "no four consecutive frames without drop-outs: the noise of the "
                      "trajectory cannot be told from its motion", FitError)
    size = np.linalg.norm(diff, axis=1)
    ok &= size <= _JUMP * np.median(size[ok])
    outer = np.where(ok[:, None, None], diff[:, :, None] * diff[:, None, :], 0.0) / _GAIN
    kernel = np.ones(int(window))
    summed = np.stack([np.convolve(c, kernel, "same") for c in outer.reshape(n, 9).T], axis=1)
    counts = np.convolve(ok.astype(float), kernel, "same")
    covariance = (summed / np.maximum(counts, 1.0)[:, None]).reshape(n, 3, 3)
    covariance[counts == 0] = outer[ok].mean(axis=0)
    return covariance
