"""Inverse kinematics of a joint's child origin, Section 5 of the paper.

The paper reproduces the flexion–extension frames of its capture with the ellipsoid joint: each
captured hand position is a target, the joint moves towards it along a straight line, and the
distance that remains when it stops is the error (Figure 9). Here that is damped least squares
(Levenberg–Marquardt) on the *position rows* of the joint Jacobian of eq. (29):

    p(q) = translation of G(q),   ∂p/∂q_k = R(q) v_k(q),

where ``(ω_k, v_k) = (G⁻¹ ∂G/∂q_k)^∨`` is column ``k`` of ``S(q)``. Each iteration solves

    (JᵀJ + λ s I) Δq = Jᵀ e,   e = target − p(q),   s = tr(JᵀJ) / dof,

accepts the step if it brings the child origin closer to the target (then λ shrinks) and
otherwise retries with a larger λ. The scale ``s`` makes λ dimensionless, so the damping does
not depend on the size of the joint or on the units. Whatever λ, a fixed point has ``Jᵀe = 0``:
the residual is normal to the joint surface, so for a target off the surface the solver stops
at a (local) closest surface point — the paper's "remaining shortest distance".

For such targets plain damped least squares converges only linearly, at a rate set by the
distance over the surface's radius of curvature (and it overshoots beyond that radius). By
default (``curvature=True``) ``JᵀJ`` is therefore completed by the second-order term
``−Σ_i e_i ∇²p_i`` of the Hessian of ½‖e‖², taken from differences of the analytic Jacobian:
a damped Newton step with the same fixed points, quadratic near them.

Every solver here works on a whole batch of targets at once (NumPy over frames); :func:`track`
warm-starts each frame of a trajectory from the previous one while still working on many frames
per NumPy call (see its notes).

A joint is any object with ``dof``, ``G(q)`` (..., 4, 4), ``S(q)`` (..., 6, dof) and
``position(q)`` (..., 3), as the joints of :mod:`wristlib.joints`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._joint_like import joint_dof

__all__ = [
    "IKError",
    "IKResult",
    "REASONS",
    "position_jacobian",
    "grid_guess",
    "solve",
    "track",
    "signed_error",
]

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

# λ bounds of the Levenberg–Marquardt update. Below _LAMBDA_MIN the step is Gauss–Newton to
# rounding; above _LAMBDA_MAX no step of any length lowers the cost in floating point, so the
# point is stationary to rounding and is classified as such.
_LAMBDA_MIN = 1e-12
_LAMBDA_MAX = 1e12
_LAMBDA_DOWN = 1 / 3
_LAMBDA_UP = 4.0
_EPS = np.finfo(float).eps
# Step of the central differences of the Jacobian (rad): truncation ~h² ≈ 1e-10, rounding
# ~ε/h ≈ 1e-11, both relative.
_CURVATURE_STEP = 1e-5
# The Newton matrix is used where its smallest eigenvalue exceeds this fraction of tr(JᵀJ)/dof.
_NEWTON_MARGIN = 1e-2
# σ_min/σ_max of the position Jacobian below which a stationary point is called singular: within
# ~1e-6 rad of a pole of the polar parametrisation the residual may look normal to the surface
# only because a column of J vanishes.
_RANK_RATIO = 1e-6
# A stationary point whose Hessian of ½‖e‖² has an eigenvalue below −_SADDLE_MARGIN · tr(JᵀJ)/dof
# is not a minimum: the differences of the Jacobian are good to ~1e-10 relative, so this margin
# is far above their noise and far below any real negative curvature of a joint surface.
_SADDLE_MARGIN = 1e-6
# The residual's rounding floor in the first-order test, in units of ε (‖p‖ + ‖t‖): the
# cost test's slack uses 8; 16 leaves a factor of two.
_NORMAL_ROUNDING = 16
# A point that has moved more than this (rad, any coordinate) from where its second
# derivatives were taken gets new ones for the Newton matrix; within it the step converges
# at a rate of about this times the distance over the radius of curvature.
_STALE = 0.05
# Frames per vectorised solve in track: bounds the memory of a long capture (the joint's
# arrays for 1 + 2 dof configurations per frame) without costing speed.
_TRACK_BATCH = 16384
# A frame whose start differs from the answer of the frame before it by at most this (rad)
# counts as started from it: converged answers are determined to ~1e-12 rad.
_SAME_START = 1e-10
# A re-solved frame whose answer moved by more than this (rad) has changed branch or minimum:
# the frames after it are guessed again from it.
_JUMP = 0.1
# Trial lengths (rad) of the step along the most negative curvature out of a saddle.
_ESCAPE_STEPS = (1e-3, 1e-2, 1e-1, 0.3, 1.0)
# Largest change of any coordinate in one step (rad): far from the target a Newton step can be
# long enough to land on an equivalent parametrisation several turns away.
_MAX_STEP = 0.5
# Largest normal_tol (a sine) that still means "normal to the surface": 1e-2 is 0.6°.
_MAX_NORMAL_TOL = 1e-2
# Largest number of grid_guess configurations (samples ** dof): a million positions cost a
# second; beyond that a finer grid buys nothing that the solver does not do better.
_GRID_MAX = 1_000_000
# Memory budget (float64 entries) of one block of grid_guess distances.
_GRID_BLOCK = 2_000_000


class IKError(ValueError):
    """Bad input to the inverse kinematics (shape, NaN, limits, tolerances)."""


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


# --------------------------------------------------------------------------------------------
# input checks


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


# --------------------------------------------------------------------------------------------
# the position Jacobian


def _jacobian_from_S(joint, q: np.ndarray) -> np.ndarray:
    """``∂p/∂q`` (..., 3, dof) from ``G`` and the ``S`` of eq. (29)."""
    G = np.asarray(joint.G(q), dtype=float)
    S = np.asarray(joint.S(q), dtype=float)
    # ∂G/∂q_k = G (G⁻¹ ∂G/∂q_k): its translation column is R v_k (the last row of the
    # twist matrix is zero, so p does not enter).
    return G[..., :3, :3] @ S[..., 3:, :]


def _jacobian_from_dG(joint, q: np.ndarray) -> np.ndarray:
    """``∂p/∂q`` (..., 3, dof): the translation columns of ``∂G/∂q_k``.

    The same numbers as :func:`_jacobian_from_S` (``R v_k`` is that column), read straight
    from the analytic ``dG`` so that the solver skips forming ``G⁻¹ ∂G/∂q_k``. A joint
    without ``dG`` gets them from ``S``.
    """
    if not hasattr(joint, "dG"):
        return _jacobian_from_S(joint, q)
    dG = np.asarray(joint.dG(q), dtype=float)
    return np.swapaxes(dG[..., :3, 3], -1, -2)


def position_jacobian(joint, q) -> np.ndarray:
    """The position rows of the joint Jacobian, from eq. (29): ``∂p/∂q_k = R(q) v_k(q)``.

    ``S(q)`` of eq. (29) holds body twists ``(ω_k, v_k)`` in the child frame; rotating their
    linear parts into the parent frame gives the derivative of the child origin ``p(q)``.

    Parameters
    ----------
    joint : Joint
        Any joint of :mod:`wristlib.joints`.
    q : array_like, shape (..., dof)
        Joint coordinates (radians).

    Returns
    -------
    ndarray, shape (..., 3, dof)
        Column ``k`` is ``∂p/∂q_k`` in metres per radian, in the parent frame.
    """
    dof = _check_joint(joint)
    q = np.asarray(q, dtype=float)
    qa = _as_q(q, dof, q.shape[:-1] if q.ndim else (), "q")
    return _jacobian_from_S(joint, qa)


# --------------------------------------------------------------------------------------------
# initial guesses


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
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 1:
        raise IKError(f"samples must be a positive integer; got {samples!r}.")
    if int(samples) ** dof > _GRID_MAX:
        raise IKError(f"samples={samples} makes a grid of {int(samples)}^{dof} configurations; "
                      f"at most {_GRID_MAX} are allowed (the solver refines the start anyway).")
    mesh = np.meshgrid(*_grid_axes(lower, upper, int(samples)), indexing="ij")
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


# --------------------------------------------------------------------------------------------
# the batch solver


def _derivatives(joint, q: np.ndarray, second: bool):
    """``J = ∂p/∂q`` (m, 3, dof) and, with ``second``, ``D2 = ∂J/∂q_k`` (m, dof, 3, dof).

    ``D2[:, k, i, l] = ∂²p_i / ∂q_k ∂q_l`` comes from central differences of the analytic
    Jacobian, accurate to ~1e-10 relative: plenty for a Newton matrix and for telling a minimum
    from a saddle. ``J`` and its differences come from one call of the joint on the stacked
    configurations ``q, q ± h e_k``.
    """
    if not second:
        return _jacobian_from_dG(joint, q), None
    dof = q.shape[-1]
    shifts = _CURVATURE_STEP * np.eye(dof)
    stack = np.concatenate([q[:, None, :], q[:, None, :] + shifts, q[:, None, :] - shifts],
                           axis=1)
    Js = _jacobian_from_dG(joint, stack)  # (m, 1 + 2 dof, 3, dof)
    return Js[:, 0], (Js[:, 1:1 + dof] - Js[:, 1 + dof:]) / (2 * _CURVATURE_STEP)


def _curvature_term(D2, e, held=None):
    """``Σ_i e_i ∇²p_i`` (m, dof, dof), symmetrised; coordinates ``held`` at a limit drop out."""
    C = np.einsum("mkil,mi->mkl", D2, e)
    C = 0.5 * (C + np.swapaxes(C, 1, 2))
    if held is not None:
        C = np.where(held[:, :, None] | held[:, None, :], 0.0, C)
    return C


def _newton_matrix(JtJ, D2, e, scale, held):
    """The Hessian ``JᵀJ − Σ e_i ∇²p_i`` of ½‖e‖² where safely positive definite, else ``JᵀJ``.

    For a target outside a convex surface the curvature term stiffens the Gauss–Newton matrix
    ``JᵀJ``, whose step overshoots at a rate of the distance over the radius of curvature (and
    diverges, undamped, beyond that radius); inside it softens it, whose step creeps at that
    rate. Where the Hessian is not comfortably positive definite (a target near a centre of
    curvature) ``JᵀJ`` is kept. ``D2`` may be a few steps old (see :data:`_STALE`): only the
    speed depends on it, never the fixed points.
    """
    H = JtJ - _curvature_term(D2, e, held)
    safe = np.linalg.eigvalsh(H)[:, 0] > _NEWTON_MARGIN * scale
    return np.where(safe[:, None, None], H, JtJ)


def _escape_saddles(joint, targets, q, e, J, D2, cost, lower, upper):
    """Second-order test at stationary points, and a way out of those that are not minima.

    ``D2`` must be the second derivatives at ``q`` itself. Returns ``not_minimum`` (m,),
    ``escaped`` (m,) and, for the escaped ones, the new ``q`` and ``p``: a step along the
    eigenvector of the most negative curvature, of the first of :data:`_ESCAPE_STEPS` lengths
    (either sign) that lowers the distance.
    """
    m, dof = q.shape
    JtJ = np.einsum("ikj,ikl->ijl", J, J)
    scale = np.trace(JtJ, axis1=1, axis2=2) / dof
    w, V = np.linalg.eigh(JtJ - _curvature_term(D2, e))
    not_minimum = w[:, 0] < -_SADDLE_MARGIN * scale
    escaped = np.zeros(m, dtype=bool)
    q_new, p_new = q.copy(), np.zeros((m, 3))
    idx = np.flatnonzero(not_minimum)
    if idx.size:
        lengths = np.array([sign * step for step in _ESCAPE_STEPS for sign in (1.0, -1.0)])
        trial = q[idx, None, :] + lengths[None, :, None] * V[idx, None, :, 0]
        trial = np.clip(trial, lower, upper)
        pt = np.asarray(joint.position(trial), dtype=float)
        ct = np.sum((targets[idx, None, :] - pt) ** 2, axis=-1)
        lower_cost = ct < cost[idx, None] * (1 - 1e-12)
        first = np.argmax(lower_cost, axis=1)
        ok = lower_cost[np.arange(idx.size), first]
        chosen = idx[ok]
        escaped[chosen] = True
        q_new[chosen] = trial[ok, first[ok]]
        p_new[chosen] = pt[ok, first[ok]]
    return not_minimum, escaped, q_new, p_new


@dataclass
class _State:
    """What the solver knows at each point: ``q``, ``p(q)``, ``J(q)`` and ``D2`` (at ``qD2``).

    ``qD2`` is where ``D2`` was taken (NaN where it was not); :func:`track` hands a frame's
    final state to the next frame as its start, so that a warm start costs no evaluation.
    """

    q: np.ndarray
    p: np.ndarray
    J: np.ndarray
    D2: np.ndarray
    qD2: np.ndarray

    @classmethod
    def at(cls, joint, q: np.ndarray, second: bool) -> _State:
        q = np.array(q, dtype=float)
        m, dof = q.shape
        J, D2 = _derivatives(joint, q, second)
        if D2 is None:
            D2, qD2 = np.zeros((m, dof, 3, dof)), np.full((m, dof), np.nan)
        else:
            qD2 = q.copy()
        return cls(q, np.array(joint.position(q), dtype=float), np.array(J), D2, qD2)

    def take(self, index) -> _State:
        return _State(self.q[index], self.p[index], self.J[index], self.D2[index],
                      self.qD2[index])

    def put(self, index, other: _State) -> None:
        for name in ("q", "p", "J", "D2", "qD2"):
            getattr(self, name)[index] = getattr(other, name)

    def refresh(self, joint, index, second: bool) -> None:
        """Re-evaluate ``J`` (and ``D2`` with ``second``) at the current ``q`` of ``index``."""
        if index.size:
            J, D2 = _derivatives(joint, self.q[index], second)
            self.J[index] = J
            if second:
                self.D2[index], self.qD2[index] = D2, self.q[index]


def _stale(state: _State, index) -> np.ndarray:
    """Rows of ``index`` whose ``D2`` was not taken at their present ``q``."""
    return ~np.all(state.qD2[index] == state.q[index], axis=-1)


def _classify(state, targets, active, cost, lam, lower, upper, tol, normal_tol, bounded):
    """First-order tests of the active points: gradient, held coordinates, what is finished."""
    Ja, ea = state.J[active], targets[active] - state.p[active]
    qa, err = state.q[active], np.sqrt(cost[active])
    g = np.einsum("ikj,ik->ij", Ja, ea)  # Jᵀe: the descent direction of ½‖e‖²
    held = None
    if bounded:
        # A coordinate at a limit whose descent direction points out of the box is held
        # there: it drops out of the projected gradient and of the step.
        held = ((qa <= lower) & (g < 0)) | ((qa >= upper) & (g > 0))
        g = np.where(held, 0.0, g)
        Ja = np.where(held[:, None, :], 0.0, Ja)
    jnorm = np.sqrt(np.einsum("ikj,ikj->i", Ja, Ja))
    gnorm = np.linalg.norm(g, axis=-1)
    # The residual e is known only to its rounding, ~ε (‖p‖ + ‖t‖) per component; a
    # tangential part below that cannot be measured, so a point whose gradient is at that
    # level is as normal as the arithmetic can tell. Without this floor a target a few
    # 1e-8 m off the surface (above tol) was certified or not depending on the last bit.
    floor = _NORMAL_ROUNDING * _EPS * (np.linalg.norm(state.p[active], axis=-1)
                                       + np.linalg.norm(targets[active], axis=-1))
    reached = err <= tol
    stationary = ~reached & ((gnorm <= jnorm * (normal_tol * err + floor))
                             | (lam[active] > _LAMBDA_MAX))
    singular = np.zeros_like(stationary)
    if np.any(stationary):
        # The rank test uses the whole Jacobian: a coordinate held at a limit is a
        # constraint, not a singularity.
        Js = state.J[active[stationary]]
        ev = np.linalg.eigvalsh(np.einsum("ikj,ikl->ijl", Js, Js))
        singular[stationary] = ev[:, 0] <= (_RANK_RATIO ** 2) * ev[:, -1] + 1e-300
    at_limit = np.zeros_like(stationary)
    if held is not None:
        at_limit = stationary & ~singular & np.any(held, axis=-1)
    return Ja, ea, g, held, reached, stationary, singular, at_limit


def _second_order(joint, state, targets, active, candidate, cost, lam, iterations, damping,
                  lower, upper, curvature):
    """Second-order test of the candidates; moves the escaped ones. Returns (saddle, escaped)."""
    sub = np.flatnonzero(candidate)
    ids = active[sub]
    state.refresh(joint, ids[_stale(state, ids)], True)
    e = targets[ids] - state.p[ids]
    not_minimum, escaped, q_new, p_new = _escape_saddles(
        joint, targets[ids], state.q[ids], e, state.J[ids], state.D2[ids], cost[ids],
        lower, upper)
    saddle = np.zeros_like(candidate)
    saddle[sub[not_minimum & ~escaped]] = True
    out = ids[escaped]
    if out.size:
        state.q[out], state.p[out] = q_new[escaped], p_new[escaped]
        state.refresh(joint, out, curvature)
        e_out = targets[out] - state.p[out]
        cost[out] = np.einsum("ij,ij->i", e_out, e_out)
        lam[out] = damping
        iterations[out] += 1
    moved = np.zeros_like(candidate)
    moved[sub[escaped]] = True
    return saddle, moved


def _step(state, targets, active, Ja, ea, g, held, lam, lower, upper, curvature):
    """The damped (Newton) step of the active points, capped and clipped to the limits."""
    dof = Ja.shape[-1]
    JtJ = np.einsum("ikj,ikl->ijl", Ja, Ja)
    scale = np.trace(JtJ, axis1=1, axis2=2) / dof
    H = _newton_matrix(JtJ, state.D2[active], ea, scale, held) if curvature else JtJ
    A = H + (lam[active] * scale)[:, None, None] * np.eye(dof)
    step = np.linalg.solve(A, g[..., None])[..., 0]
    longest = np.max(np.abs(step), axis=-1)
    step *= np.minimum(1.0, _MAX_STEP / np.maximum(longest, 1e-300))[:, None]
    return np.clip(state.q[active] + step, lower, upper)


def _levenberg_marquardt(joint, targets, q, lower, upper, damping, tol, normal_tol,
                         max_iterations, curvature, state: _State | None = None):
    """Damped least squares on ``m`` independent targets at once.

    Each iteration evaluates the joint twice for the points still running: ``p`` at the
    trial step and ``J`` where it is accepted; ``D2`` is re-taken when a point has moved
    more than :data:`_STALE` from where it was taken, and at every candidate closest point
    (the second-order test needs it there). Returns the final :class:`_State`, iterations
    (m,) and reason codes (m,).
    """
    m, dof = q.shape
    if state is None:
        state = _State.at(joint, q, curvature)
    else:
        state = state.take(np.arange(m))  # an own copy: the caller's start stays as it was
    lam = np.full(m, damping)
    iterations = np.zeros(m, dtype=int)
    code = np.full(m, _RUNNING)
    e = targets - state.p
    cost = np.einsum("ij,ij->i", e, e)
    bounded = bool(np.any(np.isfinite(lower)) or np.any(np.isfinite(upper)))
    active = np.arange(m)

    for k in range(max_iterations + 1):
        Ja, ea, g, held, reached, stationary, singular, at_limit = _classify(
            state, targets, active, cost, lam, lower, upper, tol, normal_tol, bounded)
        saddle = np.zeros_like(stationary)
        escaped = np.zeros_like(stationary)
        candidate = stationary & ~singular & ~at_limit
        if np.any(candidate):
            # First order is not enough: from the rest pose a target deep inside along the
            # long axis is stationary at the tip, a saddle of the distance. Step out of it.
            saddle, escaped = _second_order(joint, state, targets, active, candidate, cost,
                                            lam, iterations, damping, lower, upper, curvature)
            stationary &= ~escaped
        done = reached | stationary
        code[active[reached]] = _CODES["reached"]
        code[active[stationary & ~singular & ~at_limit & ~saddle]] = _CODES["closest"]
        code[active[at_limit]] = _CODES["at_limit"]
        code[active[saddle]] = _CODES["saddle"]
        code[active[stationary & singular]] = _CODES["singular"]
        if k == max_iterations:
            code[active[~done]] = _CODES["max_iterations"]
            break
        keep = ~done
        active, Ja, ea, g = active[keep], Ja[keep], ea[keep], g[keep]
        held = None if held is None else held[keep]
        escaped = escaped[keep]
        if active.size == 0:
            break
        if np.any(escaped):
            # The escaped points moved: their Jacobian, residual and gradient are new.
            Ja, ea, g, held, *_ = _classify(state, targets, active, cost, lam, lower, upper,
                                            tol, normal_tol, bounded)
        trial = _step(state, targets, active, Ja, ea, g, held, lam, lower, upper, curvature)
        pt = np.asarray(joint.position(trial), dtype=float)
        et = targets[active] - pt
        ct = np.einsum("ij,ij->i", et, et)
        iterations[active] += 1
        # The cost ‖e‖² is known only to its rounding, ~2‖e‖ · ε (‖p‖ + ‖t‖): near a closest
        # point the remaining decrease is smaller than that, and a cost test alone would
        # reject every step there. A step that keeps the cost within its rounding is taken.
        slack = 8 * _EPS * np.sqrt(cost[active]) * (
            np.linalg.norm(pt, axis=-1) + np.linalg.norm(targets[active], axis=-1))
        better = ct <= cost[active] + slack
        lam[active] = np.where(better, np.maximum(lam[active] * _LAMBDA_DOWN, _LAMBDA_MIN),
                               lam[active] * _LAMBDA_UP)
        moved = active[better]
        if moved.size:
            state.q[moved], state.p[moved], cost[moved] = trial[better], pt[better], ct[better]
            far = np.max(np.abs(state.q[moved] - state.qD2[moved]), axis=-1) > _STALE
            far &= curvature  # NaN compares False: without curvature D2 is taken only when needed
            state.refresh(joint, moved[~far], False)
            state.refresh(joint, moved[far], True)
    return state, iterations, code


def _result(q, p, targets, iterations, code) -> IKResult:
    error = np.linalg.norm(p - targets, axis=-1)
    reason = _NAMES[code]
    converged = np.isin(reason, _CONVERGED)
    return IKResult(q=q, position=p, error=error, iterations=iterations, converged=converged,
                    reason=reason.astype(str))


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


def _start(q0, joint, targets, dof, lower, upper, lead):
    if q0 is None:
        return grid_guess(joint, targets.reshape(lead + (3,)),
                          limits=np.stack([lower, upper], axis=-1)).reshape(-1, dof)
    q = _as_q(q0, dof, lead, "q0").reshape(-1, dof)
    outside = np.any((q < lower) | (q > upper), axis=-1)
    if np.any(outside):
        i = int(np.argmax(outside))
        raise IKError(f"q0 lies outside the joint limits (first at index {i}: {q[i].tolist()}"
                      f", limits {np.stack([lower, upper], axis=-1).tolist()}).")
    return q


def solve(joint, target, q0=None, *, damping: float = 1e-3, tol: float = 1e-10,
          normal_tol: float = 1e-10, max_iterations: int = 200, limits=None,
          curvature: bool = True) -> IKResult:
    """Move a joint's child origin to a target by damped least squares on eq. (29), Section 5.

    A target on the joint surface is reached (``reason == "reached"``); a target off it ends at
    a local closest surface point, where the residual is normal to the surface (``"closest"``),
    and ``error`` is then the paper's remaining shortest distance. Several targets are solved
    independently in one vectorised run.

    Parameters
    ----------
    joint : Joint
        A joint of :mod:`wristlib.joints` (anything with ``dof``, ``G``, ``S``, ``position``).
    target : array_like, shape (..., 3)
        Target point(s) in the joint's parent frame, metres. NaN is refused.
    q0 : array_like, shape (..., dof) or (dof,), optional
        Start. Default: :func:`grid_guess`, the closest configuration of a coarse grid.
    damping : float
        Initial relative damping λ (dimensionless; adapted per target as the solve proceeds).
    tol : float
        Distance (m) at which the target counts as reached.
    normal_tol : float
        A point counts as a closest point when ``‖Jᵀe‖ ≤ normal_tol ‖J‖ ‖e‖``: the residual is
        normal to the surface to within this sine of an angle.
    max_iterations : int
        Bound on the iterations per target (a solve never loops without end).
    limits : array_like, shape (dof, 2), optional
        Lower and upper bound of each coordinate (radians, ±inf for none); steps are clipped to
        the box and a coordinate pressed against a bound is held there.
    curvature : bool
        Add the surface-curvature term ``−Σ e_i ∇²p_i`` to ``JᵀJ`` (a damped Newton step, from
        differences of the Jacobian). The fixed points are the same; only the speed differs:
        plain damped least squares (``False``) converges linearly for targets off the
        surface, slowly once the distance nears the surface's radius of curvature.

    Returns
    -------
    IKResult
        Fields with leading shape ``target.shape[:-1]``.

    Raises
    ------
    IKError
        NaN or wrongly shaped targets, ``q0`` outside the limits, bad options.
    """
    dof, damping, tol, normal_tol, max_iterations, lower, upper = _options(
        joint, damping, tol, normal_tol, max_iterations, limits)
    t = _as_points(target, "target")
    _check_finite_targets(t, "target")
    lead = t.shape[:-1]
    flat = t.reshape(-1, 3)
    q = _start(q0, joint, flat, dof, lower, upper, lead)
    state, it, code = _levenberg_marquardt(joint, flat, q, lower, upper, damping, tol,
                                           normal_tol, max_iterations, bool(curvature))
    r = _result(state.q, state.p, flat, it, code)
    return IKResult(q=r.q.reshape(lead + (dof,)), position=r.position.reshape(lead + (3,)),
                    error=r.error.reshape(lead), iterations=r.iterations.reshape(lead),
                    converged=r.converged.reshape(lead), reason=r.reason.reshape(lead))


class _Tracker:
    """The frames of one :func:`track` call: their answers, states and where each started."""

    def __init__(self, joint, targets, options, warm_state: bool):
        # warm_state: a frame starts from the whole final state of its source frame (p, J,
        # D2), not only its q, which saves evaluating the joint there again.
        self.joint, self.targets, self.options = joint, targets, options
        self.warm_state = warm_state
        n = len(targets)
        self.state = None
        self.iterations = np.zeros(n, dtype=int)
        self.code = np.full(n, _RUNNING)
        self.source = np.full(n, -2)  # the frame whose answer started each frame (-1: q0)
        self.start_q = np.full((n, options[-1]), np.nan)  # ... and that answer

    def run(self, index, q_start=None, source=None):
        """Solve frames ``index``, each from the present answer of frame ``source``."""
        *opts, curvature, _ = self.options
        for lo in range(0, len(index), _TRACK_BATCH):  # bounded memory on long captures
            part = index[lo:lo + _TRACK_BATCH]
            start_state = None
            if source is None:
                q = q_start[lo:lo + _TRACK_BATCH]
            elif self.warm_state:
                start_state = self.state.take(source[lo:lo + _TRACK_BATCH])
                q = start_state.q
            else:
                q = self.state.q[source[lo:lo + _TRACK_BATCH]]
            state, it, code = _levenberg_marquardt(self.joint, self.targets[part], q, *opts,
                                                   curvature, state=start_state)
            if self.state is None:
                n, dof = len(self.targets), q.shape[-1]
                self.state = _State(np.zeros((n, dof)), np.zeros((n, 3)),
                                    np.zeros((n, 3, dof)), np.zeros((n, dof, 3, dof)),
                                    np.full((n, dof), np.nan))
            self.state.put(part, state)
            self.iterations[part], self.code[part] = it, code
            self.start_q[part] = q
            self.source[part] = -1 if source is None else source[lo:lo + _TRACK_BATCH]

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
            if index.size:
                self.run(index, source=index - s)
            s //= 2

    def pending(self) -> np.ndarray:
        """Frames not (yet) started from the present answer of the frame before them."""
        q = self.state.q
        same = (self.source[1:] == np.arange(len(q) - 1)) & np.all(
            np.abs(self.start_q[1:] - q[:-1]) <= _SAME_START, axis=-1)
        return np.flatnonzero(~same) + 1


def _track_frames(joint, targets, start, options) -> _Tracker:
    """Every frame warm-started from the answer of the frame before it, all frames at once.

    The frame-by-frame loop, ``q_j = solve(t_j, from q_{j−1})``, is a fixed point: the answers
    ``a`` are the loop's exactly when every ``a_j`` is what ``solve`` returns from ``a_{j−1}``
    (by induction from the first frame). So: guess every frame (:meth:`_Tracker.seed`), then
    re-solve, all at once, the frames whose start was not the present answer of the frame
    before them, until there are none. Each round makes at least one more frame final (the
    first pending one starts from a final answer), so this ends; on a smooth trajectory it
    ends after one or two rounds. A frame whose answer jumps (another branch of the
    parametrisation, another local minimum) re-seeds the frames after it from there, so that
    a wrong guess does not take one round per frame to undo.
    """
    tracker = _Tracker(joint, targets, options, warm_state=True)
    n = len(targets)
    tracker.run(np.array([0]), q_start=start[None, :])
    tracker.seed(0, n)
    for _ in range(n):
        pending = tracker.pending()
        if pending.size == 0:
            break
        before = tracker.state.q[pending].copy()
        tracker.run(pending, source=pending - 1)
        jumped = pending[np.max(np.abs(tracker.state.q[pending] - before), axis=-1) > _JUMP]
        if jumped.size:
            ends = np.append(jumped[1:], n)
            for first, stop in zip(jumped, ends, strict=True):
                tracker.seed(int(first), int(stop))
    return tracker


def _track_blocks(joint, targets, start, options, chunk: int) -> _Tracker:
    """The blocked scheme of ``track(..., chunk=...)``; ``chunk=n`` is the plain loop."""
    tracker = _Tracker(joint, targets, options, warm_state=False)
    n = len(targets)
    heads = np.arange(0, n, chunk)
    tracker.run(heads[:1], q_start=start[None, :])
    for h in heads[1:]:  # the first frame of each block, in order
        tracker.run(np.array([h]), source=np.array([h - chunk]))
    for j in range(1, chunk):  # then every block one frame further, together
        index = heads + j
        index = index[index < n]
        if index.size == 0:
            break
        tracker.run(index, source=index - 1)
    return tracker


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
    rest; see :func:`_track_frames`). That takes a few dozen vectorised solves whatever
    ``n``. The reported ``iterations`` of a frame are those of its last solve, from the frame
    before it.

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
        ``"raise"``: NaN targets raise :class:`IKError`. ``"omit"``: NaN frames are skipped
        (warm starts bridge them) and get NaN ``q``, ``position`` and ``error``,
        ``converged=False`` and reason ``"nan_target"``.
    damping, tol, normal_tol, max_iterations, limits, curvature
        As in :func:`solve`.

    Returns
    -------
    IKResult
        Fields with leading shape ``(n,)``.
    """
    dof, damping, tol, normal_tol, max_iterations, lower, upper = _options(
        joint, damping, tol, normal_tol, max_iterations, limits)
    t = _as_points(targets, "targets")
    if t.ndim != 2:
        raise IKError(f"targets must have shape (n, 3), one point per frame; got {t.shape}.")
    if nan_policy not in ("raise", "omit"):
        raise IKError(f"nan_policy must be 'raise' or 'omit'; got {nan_policy!r}.")
    valid = np.all(np.isfinite(t), axis=-1)
    if nan_policy == "raise":
        _check_finite_targets(t, "targets")
    n_all = len(t)
    q_out = np.full((n_all, dof), np.nan)
    p_out = np.full((n_all, 3), np.nan)
    it_out = np.zeros(n_all, dtype=int)
    code_out = np.full(n_all, _CODES["nan_target"])
    tv = t[valid]
    n = len(tv)
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int | np.integer)
                              or chunk < 1):
        raise IKError(f"chunk must be a positive integer (frames per block); got {chunk!r}.")
    if q0 is not None and not n:
        _as_q(q0, dof, (), "q0")
    if n:
        if q0 is None:
            start = grid_guess(joint, tv[0], limits=np.stack([lower, upper], axis=-1))
        else:
            start = _start(q0, joint, tv[:1], dof, lower, upper, ())[0]
        options = (lower, upper, damping, tol, normal_tol, max_iterations, bool(curvature),
                   dof)
        if chunk is None:
            tracker = _track_frames(joint, tv, start, options)
        else:
            tracker = _track_blocks(joint, tv, start, options, int(chunk))
        q_out[valid], p_out[valid] = tracker.state.q, tracker.state.p
        it_out[valid], code_out[valid] = tracker.iterations, tracker.code
    r_error = np.linalg.norm(p_out - t, axis=-1)
    reason = _NAMES[code_out]
    return IKResult(q=q_out, position=p_out, error=r_error, iterations=it_out,
                    converged=np.isin(reason, _CONVERGED), reason=reason.astype(str))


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
    """
    if not isinstance(result, IKResult):
        raise IKError(f"result must be the IKResult of solve() or track(); got "
                      f"{type(result).__name__}.")
    t = _as_points(targets, "targets")
    if t.shape != np.shape(result.position):
        raise IKError(f"targets of shape {t.shape} do not match the result's positions of shape "
                      f"{np.shape(result.position)}.")
    if not hasattr(joint, "surface_normal"):
        raise IKError(f"{type(joint).__name__} has no surface_normal(q), so inside and outside "
                      f"are undefined.")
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
