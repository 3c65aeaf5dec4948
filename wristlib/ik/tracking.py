"""Following a trajectory of targets frame by frame, and the sign of the remaining error."""

from __future__ import annotations

import numpy as np

from .. import _checks
from ._inputs import _as_points, _as_q, _options
from .derivatives import _State
from .solver import _CODES, _RUNNING, IKResult, _first_q, _levenberg_marquardt, _result

# Frames per vectorised solve in track: bounds the memory of a long capture (the joint's
# arrays for 1 + 2 dof configurations per frame) without costing speed.
_TRACK_BATCH = 16384
# A frame whose start differs from the answer of the frame before it by at most this (rad)
# counts as started from it: converged answers are determined to ~1e-12 rad.
_SAME_START = 1e-10
# A re-solved frame whose answer moved by more than this (rad) has changed branch or minimum:
# the frames after it are guessed again from it.
_JUMP = 0.1


class _Tracker:
    """The frames of one :func:`track` call: their answers, states and where each started."""

    def __init__(self, joint, targets, opts, warm_state: bool):
        # warm_state: a frame starts from the whole final state of its source frame (p, J,
        # D2), not only its q, which saves evaluating the joint there again.
        self.joint, self.targets, self.opts, self.warm_state = joint, targets, opts, warm_state
        n = len(targets)
        self.state = _State.empty(n, opts.dof)
        self.iterations = np.zeros(n, dtype=int)
        self.code = np.full(n, _RUNNING)
        self.source = np.full(n, -2)  # the frame whose answer started each frame (-1: q0)
        self.start_q = np.full((n, opts.dof), np.nan)  # ... and that answer

    def run(self, index, q_start=None, source=None):
        """Solve frames ``index``, each from the present answer of frame ``source`` (or, without
        ``source``, from the coordinates ``q_start``: the first frame)."""
        for lo in range(0, len(index), _TRACK_BATCH):  # bounded memory on long captures
            batch = slice(lo, lo + _TRACK_BATCH)
            part = index[batch]
            q = q_start[batch] if source is None else self.state.q[source[batch]]
            warm = self.warm_state and source is not None
            start = self.state.take(source[batch]) if warm else None
            state, self.iterations[part], self.code[part] = _levenberg_marquardt(
                self.joint, self.targets[part], q, self.opts, start)
            self.state.put(part, state)
            self.start_q[part] = q
            self.source[part] = -1 if source is None else source[batch]

    def seed(self, first: int, stop: int) -> None:
        """Answers for frames ``first + 1 .. stop - 1`` from frame ``first``'s, by halving.

        Frames at odd multiples of ``s`` past ``first`` start from the frame ``s`` before them,
        for ``s`` = the largest power of two down to 1: ``log2`` vectorised solves, and half the
        frames start from the frame right before them.
        """
        span = stop - first
        s = 1 << max(span - 1, 1).bit_length() - 1
        while s >= 1:
            index = first + np.arange(s, span, 2 * s)
            self.run(index, source=index - s)
            s //= 2

    def pending(self) -> np.ndarray:
        """Frames not (yet) started from the present answer of the frame before them."""
        same = (self.source[1:] == np.arange(len(self.targets) - 1)) & np.all(
            np.abs(self.start_q[1:] - self.state.q[:-1]) <= _SAME_START, axis=-1)
        return np.flatnonzero(~same) + 1


def _track_frames(tracker: _Tracker) -> None:
    """Every frame warm-started from the answer of the frame before it, all frames at once.

    The frame-by-frame loop, ``q_j = solve(t_j, from q_{j−1})``, is a fixed point: the answers
    ``a`` are the loop's exactly when every ``a_j`` is what ``solve`` returns from ``a_{j−1}``
    (by induction from the first frame). So: guess every frame (:meth:`_Tracker.seed`), then
    re-solve, all at once, the frames whose start was not the present answer of the frame
    before them, until there are none. Each round makes at least one more frame final (the
    first pending one starts from a final answer), so this ends; on a smooth trajectory it
    ends after one or two rounds. The first frame whose answer jumps (another branch of the
    parametrisation, another local minimum) re-seeds all the frames after it from there, so
    that a wrong guess does not take one round per frame to undo (re-seeding each jump only
    up to the next one took a round per jump on the hollow captures of the
    inverse-kinematics chapter, where far starts land on other local minima).
    """
    n = len(tracker.targets)
    tracker.seed(0, n)
    for _ in range(n):
        pending = tracker.pending()
        if pending.size == 0:
            break
        before = tracker.state.q[pending]  # (a copy: pending is an index array)
        tracker.run(pending, source=pending - 1)
        jumped = pending[np.max(np.abs(tracker.state.q[pending] - before), axis=-1) > _JUMP]
        if jumped.size:
            tracker.seed(int(jumped[0]), n)


def _track_blocks(tracker: _Tracker, chunk: int) -> None:
    """The blocked scheme of ``track(..., chunk=...)``; ``chunk=n`` is the plain loop."""
    n = len(tracker.targets)
    heads = np.arange(0, n, chunk)
    for h in heads[1:]:  # the first frame of each block, in order
        tracker.run(np.array([h]), source=np.array([h - chunk]))
    for j in range(1, min(chunk, n)):  # then every block one frame further, together
        index = heads + j
        index = index[index < n]
        tracker.run(index, source=index - 1)


def track(joint, targets, q0=None, *, chunk: int | None = None, nan_policy: str = "raise",
          damping: float = 1e-3, tol: float = 1e-10, normal_tol: float = 1e-10,
          max_iterations: int = 200, limits=None, curvature: bool = True) -> IKResult:
    """Follow a trajectory of targets with :func:`solve`, each frame warm-started, Section 5.

    Each frame starts from the solution of the frame before it, so the joint moves a short,
    nearly straight way from its current pose to the next target, as in the paper, and the
    coordinates stay continuous (no jumps between equivalent parametrisations).

    By default the answers are those of that frame-by-frame loop, computed for all frames at
    once: every frame gets a first answer from a frame a power of two before it, then the
    frames whose start was not the answer of the frame right before them are solved again
    from it, together, until none is left (the loop's answers are the fixed point of that
    rest; see :func:`_track_frames`). On a smooth trajectory that takes about log2(n) + 2
    vectorised solves (13 for the book's 1200 frames of flexion), more where answers jump
    between nearby closest points. The reported ``iterations`` of a frame are those of its
    last solve, from the frame before it.

    With ``chunk``, the trajectory is instead cut into consecutive blocks of ``chunk`` frames:
    the first frames of the blocks are tracked in order, each warm-started from the first frame
    of the block before (the first from ``q0``); then all blocks advance together, frame ``j``
    of every block warm-started from frame ``j − 1`` of the same block. ``chunk=n`` is the
    plain frame-by-frame loop, one frame per solve. A block's first frame, started a block
    away, may settle on another closest point than the loop where a target has several.

    Parameters
    ----------
    joint : Joint
    targets : array_like, shape (n, 3)
        Target points (m), in time order.
    q0 : array_like, shape (dof,), optional
        Start of the first frame; default :func:`grid_guess` of the first target.
    chunk : int, optional
        Block length (frames) of the blocked scheme, see above; default: all frames at once.
    nan_policy : {"raise", "omit"}
        ``"raise"``: NaN targets raise :class:`WristlibError`. ``"omit"``: NaN frames are skipped
        (warm starts bridge them) and get NaN ``q``, ``position`` and ``error``,
        ``converged=False`` and reason ``"nan_target"``.
    damping, tol, normal_tol, max_iterations, limits, curvature
        As in :func:`solve`.

    Returns
    -------
    IKResult
        Fields with leading shape ``(n,)``.

    Examples
    --------
    Five frames of flexion on the paper's wrist surface, from a known start:

    >>> import numpy as np
    >>> from wristlib.joints import EllipsoidJoint
    >>> wrist = EllipsoidJoint([0.110, 0.0773, 0.0614])
    >>> q = np.stack([np.linspace(0.8, 1.6, 5), np.zeros(5)], axis=-1)
    >>> result = track(wrist, wrist.position(q), q0=[0.8, 0.0])
    >>> result.reason.tolist(), result.q[:, 0].round(9) + 0.0
    (['reached', 'reached', 'reached', 'reached', 'reached'], array([0.8, 1. , 1.2, 1.4, 1.6]))
    """
    opts = _options(joint, damping, tol, normal_tol, max_iterations, limits, curvature)
    # NaN is refused for nan_policy="raise" (and only then: another policy is refused next).
    t = _as_points(targets, "targets", finite=nan_policy == "raise", frames=True)
    _checks.choice(nan_policy, "nan_policy", ("raise", "omit"))
    valid = np.all(np.isfinite(t), axis=-1)
    q, p = np.full((len(t), opts.dof), np.nan), np.full((len(t), 3), np.nan)
    iterations, code = np.zeros(len(t), dtype=int), np.full(len(t), _CODES["nan_target"])
    if chunk is not None:
        chunk = _checks.count(chunk, "chunk", "frames per block", minimum=1)
    tv = t[valid]
    if q0 is not None and not len(tv):
        _as_q(q0, opts.dof, (), "q0")  # checked even when no frame is left to start
    if len(tv):
        tracker = _Tracker(joint, tv, opts, warm_state=chunk is None)
        tracker.run(np.array([0]), q_start=_first_q(q0, joint, tv[0], opts))
        if chunk is None:
            _track_frames(tracker)
        else:
            _track_blocks(tracker, chunk)
        q[valid], p[valid] = tracker.state.q, tracker.state.p
        iterations[valid], code[valid] = tracker.iterations, tracker.code
    return _result(q, p, t, iterations, code)


def signed_error(joint, result: IKResult, targets) -> np.ndarray:
    """The error of :func:`solve` / :func:`track` with a sign: negative for a target inside.

    The sign is that of the residual along the joint surface's outward normal at the point
    reached, ``(target − p(q)) · n(q)``; at a closest point the residual is along the normal, so
    the magnitude is ``result.error``. Figure 9 uses it to show which frames lie inside the
    joint surface.

    Parameters
    ----------
    joint : Joint
        The joint that was solved; it must have ``surface_normal(q)``.
    result : IKResult
    targets : array_like, shape (..., 3)
        The targets that were solved for.

    Returns
    -------
    ndarray, shape (...)
        Metres; NaN where the result is NaN (omitted frames) and where the solve did not end
        with the residual along the normal (reasons other than ``"reached"`` and
        ``"closest"``: at a limit, at a pole, at a saddle, out of iterations), since the side
        of the surface is not defined by such a residual.

    Examples
    --------
    >>> from wristlib.ik import solve
    >>> from wristlib.joints import EllipsoidJoint
    >>> wrist = EllipsoidJoint([0.110, 0.0773, 0.0614])
    >>> target = wrist.position([1.2, 0.3])
    >>> [float(signed_error(wrist, solve(wrist, t, q0=[1.0, 0.0]), t).round(6))
    ...  for t in (1.1 * target, 0.9 * target)]  # outside, inside
    [0.009534, -0.009236]
    """
    _checks.require(isinstance(result, IKResult), f"result must be the IKResult of solve() or "
                    f"track(); got {type(result).__name__}.")
    t = _as_points(targets, "targets", finite=False)
    _checks.require(t.shape == np.shape(result.position), f"targets of shape {t.shape} do not "
                    f"match the result's positions of shape {np.shape(result.position)}.")
    _checks.require(hasattr(joint, "surface_normal"), f"{type(joint).__name__} has no "
                    f"surface_normal(q), so inside and outside are undefined.")
    q = np.asarray(result.q, dtype=float)
    # Only where the residual is along the normal does its side tell inside from outside.
    normal_residual = np.isin(np.asarray(result.reason), ("reached", "closest"))
    ok = np.all(np.isfinite(q), axis=-1) & normal_residual & np.all(np.isfinite(t), axis=-1)
    out = np.full(np.shape(result.error), np.nan)
    if np.any(ok):
        n = np.asarray(joint.surface_normal(q[ok]), dtype=float)
        side = np.sign(np.einsum("...i,...i->...", t[ok] - np.asarray(result.position)[ok], n))
        out[ok] = np.where(side < 0, -1.0, 1.0) * np.asarray(result.error)[ok]
    return out
