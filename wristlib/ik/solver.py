"""Damped least squares on the position rows of eq. (29): the solver of Section 5.

One iteration, for every target still running (:func:`_step`):

    (H + λ s I) Δq = Jᵀ e,   e = target − p(q),   s = tr(JᵀJ) / dof,

with ``H = JᵀJ`` completed by the curvature term ``−Σ e_i ∇²p_i`` where that is safely positive
definite (:func:`_newton_matrix`). A step that lowers ``‖e‖`` is taken and λ shrinks; otherwise
λ grows and the step is tried again. A point stops when it reaches the target, or when the
residual is normal to the surface and the distance is a minimum there (:func:`_classify`, then
the second-order test of :mod:`.saddle`). Here too: what a solve returns (:class:`IKResult`)
and the reasons it stops (:data:`REASONS`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import WristlibError
from ._inputs import _as_points, _as_q, _Options, _options
from .derivatives import _STALE, _curvature_term, _evaluate, _State
from .guess import _grid_guess
from .saddle import _second_order

# λ bounds of the Levenberg–Marquardt update. Below _LAMBDA_MIN the step is Gauss–Newton to
# rounding; above _LAMBDA_MAX no step of any length lowers the cost in floating point, so the
# point is stationary to rounding and is classified as such.
_LAMBDA_MIN = 1e-12
_LAMBDA_MAX = 1e12
_LAMBDA_DOWN = 1 / 3
_LAMBDA_UP = 4.0
_EPS = np.finfo(float).eps
# The Newton matrix is used where its smallest eigenvalue exceeds this fraction of tr(JᵀJ)/dof.
_NEWTON_MARGIN = 1e-2
# σ_min/σ_max of the position Jacobian below which a stationary point is called singular: within
# ~1e-6 rad of a pole of the polar parametrisation the residual may look normal to the surface
# only because a column of J vanishes.
_RANK_RATIO = 1e-6
# The residual's rounding floor in the first-order test, in units of ε (‖p‖ + ‖t‖): the
# cost test's slack uses 8; 16 leaves a factor of two.
_NORMAL_ROUNDING = 16
# Largest change of any coordinate in one step (rad): far from the target a Newton step can be
# long enough to land on an equivalent parametrisation several turns away.
_MAX_STEP = 0.5


#: Why a solve stopped. ``converged`` is True for the first three.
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
    reason = _NAMES[code.reshape(-1)].reshape(code.shape)  # 0-d stays an array
    return IKResult(q, p, np.linalg.norm(p - targets, axis=-1), iterations,
                    np.isin(reason, _CONVERGED), reason.astype(str))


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


@dataclass
class _Run:
    """One batch solve: the problem (fixed) and, per point, its state, cost, λ and counters."""

    joint: object
    targets: np.ndarray
    opts: _Options
    state: _State
    cost: np.ndarray
    lam: np.ndarray
    iterations: np.ndarray
    code: np.ndarray


def _classify(run: _Run, active):
    """First-order tests of the active points: gradient, held coordinates, what is finished."""
    state, targets, opts = run.state, run.targets, run.opts
    Ja, ea = state.J[active], targets[active] - state.p[active]
    qa, err = state.q[active], np.sqrt(run.cost[active])
    g = np.einsum("ikj,ik->ij", Ja, ea)  # Jᵀe: the descent direction of ½‖e‖²
    held = None
    if opts.bounded:
        # A coordinate at a limit whose descent direction points out of the box is held
        # there: it drops out of the projected gradient and of the step.
        held = ((qa <= opts.lower) & (g < 0)) | ((qa >= opts.upper) & (g > 0))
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
    reached = err <= opts.tol
    stationary = ~reached & ((gnorm <= jnorm * (opts.normal_tol * err + floor))
                             | (run.lam[active] > _LAMBDA_MAX))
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


def _step(run: _Run, active, Ja, ea, g, held):
    """The damped (Newton) step of the active points, capped and clipped to the limits."""
    dof = Ja.shape[-1]
    JtJ = np.einsum("ikj,ikl->ijl", Ja, Ja)
    scale = np.trace(JtJ, axis1=1, axis2=2) / dof
    H = _newton_matrix(JtJ, run.state.D2[active], ea, scale, held) if run.opts.curvature else JtJ
    A = H + (run.lam[active] * scale)[:, None, None] * np.eye(dof)
    step = np.linalg.solve(A, g[..., None])[..., 0]
    longest = np.max(np.abs(step), axis=-1)
    step *= np.minimum(1.0, _MAX_STEP / np.maximum(longest, 1e-300))[:, None]
    return np.clip(run.state.q[active] + step, run.opts.lower, run.opts.upper)


def _levenberg_marquardt(joint, targets, q, opts: _Options, state: _State | None = None):
    """Damped least squares on ``m`` independent targets (m, 3) at once, from ``q`` (m, dof).

    ``state``, if given, is the start's own :class:`_State` at ``q`` (it is updated in place),
    which saves evaluating the joint there. Each iteration evaluates the joint twice for the
    points still running: ``p`` at the trial step and ``J`` where it is accepted; ``D2`` is
    re-taken when a point has moved more than :data:`_STALE` from where it was taken, and at
    every candidate closest point (the second-order test needs it there). Returns the final
    :class:`_State`, iterations (m,) and reason codes (m,).
    """
    m = len(q)
    state = state or _State.at(joint, q, opts.curvature)
    e = targets - state.p
    # Per point: the cost ‖e‖², λ, the iterations and the reason code.
    run = _Run(joint, targets, opts, state, np.einsum("ij,ij->i", e, e), np.full(m, opts.damping),
               np.zeros(m, dtype=int), np.full(m, _RUNNING))
    active = np.arange(m)
    for k in range(opts.max_iterations + 1):
        active, gradient = _finish(run, active, last=k == opts.max_iterations)
        if active.size == 0:
            break
        _try_step(run, active, *gradient)
    return run.state, run.iterations, run.code


def _finish(run: _Run, active, last: bool):
    """Give the points that are done their reason; the rest, and their ``J``, ``e``, ``Jᵀe``."""
    Ja, ea, g, held, reached, stationary, singular, at_limit = _classify(run, active)
    saddle = escaped = np.zeros_like(stationary)  # (only read unless there are candidates)
    candidate = stationary & ~singular & ~at_limit
    if np.any(candidate):
        # First order is not enough: from the rest pose a target deep inside along the
        # long axis is stationary at the tip, a saddle of the distance. Step out of it.
        saddle, escaped = _second_order(run, active, candidate)
        stationary &= ~escaped
    keep = ~(reached | stationary)  # not done
    # The first that applies; a stationary point that is none of the others is a closest point.
    reasons = {"reached": reached, "singular": stationary & singular, "at_limit": at_limit,
               "saddle": saddle, "closest": stationary, "max_iterations": keep & last}
    run.code[active] = np.select(list(reasons.values()), [_CODES[r] for r in reasons], _RUNNING)
    if last:
        return active[:0], ()
    active = active[keep]
    if np.any(escaped[keep]):
        # The escaped points moved: their Jacobian, residual and gradient are new.
        return active, _classify(run, active)[:4]
    return active, (Ja[keep], ea[keep], g[keep], None if held is None else held[keep])


def _try_step(run: _Run, active, Ja, ea, g, held) -> None:
    """Try the damped step of the active points; keep it where it lowers the distance."""
    state, targets, cost, lam = run.state, run.targets, run.cost, run.lam
    trial = _step(run, active, Ja, ea, g, held)
    pt, Jt = _evaluate(run.joint, trial)
    et = targets[active] - pt
    ct = np.einsum("ij,ij->i", et, et)
    run.iterations[active] += 1
    # The cost ‖e‖² is known only to its rounding, ~2‖e‖ · ε (‖p‖ + ‖t‖): near a closest
    # point the remaining decrease is smaller than that, and a cost test alone would
    # reject every step there. A step that keeps the cost within its rounding is taken.
    slack = 8 * _EPS * np.sqrt(cost[active]) * (
        np.linalg.norm(pt, axis=-1) + np.linalg.norm(targets[active], axis=-1))
    better = ct <= cost[active] + slack
    lam[active] = np.where(better, np.maximum(lam[active] * _LAMBDA_DOWN, _LAMBDA_MIN),
                           lam[active] * _LAMBDA_UP)
    moved = active[better]
    state.q[moved], state.p[moved], cost[moved] = trial[better], pt[better], ct[better]
    state.J[moved] = Jt[better]
    far = np.max(np.abs(state.q[moved] - state.qD2[moved]), axis=-1) > _STALE
    # NaN compares False: without curvature D2 is taken only when needed.
    far &= run.opts.curvature
    state.refresh(run.joint, moved[far], True)


def _first_q(q0, joint, t, opts: _Options) -> np.ndarray:
    """The start (m, dof) for targets ``t`` (..., 3): ``q0`` broadcast, or :func:`grid_guess`."""
    if q0 is None:
        return _grid_guess(joint, t.reshape(-1, 3), opts.lower, opts.upper)
    q = _as_q(q0, opts.dof, t.shape[:-1], "q0").reshape(-1, opts.dof)
    outside = np.any((q < opts.lower) | (q > opts.upper), axis=-1)
    if np.any(outside):
        i = int(np.argmax(outside))
        raise WristlibError(f"q0 lies outside the joint limits (first at index {i}: {q[i].tolist()}"
                            f", limits {np.stack([opts.lower, opts.upper], axis=-1).tolist()}).")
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
    WristlibError
        NaN or wrongly shaped targets, ``q0`` outside the limits, bad options.

    Examples
    --------
    A target on the paper's wrist surface is reached; one 10 % farther out ends at the
    closest surface point, the remaining distance being the error:

    >>> from wristlib.joints import EllipsoidJoint
    >>> wrist = EllipsoidJoint([0.110, 0.0773, 0.0614])
    >>> target = wrist.position([1.2, 0.3])
    >>> result = solve(wrist, target, q0=[1.0, 0.0])
    >>> str(result.reason), result.q.round(9) + 0.0, bool(result.error <= 1e-10)
    ('reached', array([1.2, 0.3]), True)
    >>> far = solve(wrist, 1.1 * target, q0=[1.0, 0.0])
    >>> str(far.reason), float(far.error.round(6))
    ('closest', 0.009534)
    """
    opts = _options(joint, damping, tol, normal_tol, max_iterations, limits, curvature)
    t = _as_points(target, "target")
    lead = t.shape[:-1]
    state, it, code = _levenberg_marquardt(joint, t.reshape(-1, 3), _first_q(q0, joint, t, opts),
                                           opts)
    return _result(state.q.reshape(lead + (opts.dof,)), state.p.reshape(lead + (3,)), t,
                   it.reshape(lead), code.reshape(lead))
