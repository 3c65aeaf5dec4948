"""The second-order test at a stationary point, and the way out of one that is no minimum.

From the rest pose a target deep inside the ellipsoid along its long axis is stationary at the
tip: the residual is normal to the surface there, but the distance is a saddle. The solver asks
these functions at every candidate closest point.
"""

from __future__ import annotations

import numpy as np

from .derivatives import _STALE, _curvature_term

# A stationary point whose Hessian of ½‖e‖² has an eigenvalue below −_SADDLE_MARGIN · tr(JᵀJ)/dof
# is not a minimum: the differences of the Jacobian are good to ~1e-10 relative, so this margin
# is far above their noise and far below any real negative curvature of a joint surface.
_SADDLE_MARGIN = 1e-6
# Largest curvature term, relative to the smallest eigenvalue of JᵀJ, at which a D2 taken
# nearby decides the second-order test (see _clear_minimum).
_CLEAR = 0.25
# Trial lengths (rad) of the step along the most negative curvature out of a saddle, either sign.
_ESCAPE_STEPS = np.array([sign * step for step in (1e-3, 1e-2, 1e-1, 0.3, 1.0) for sign in (1, -1)])


def _clear_minimum(state, targets, ids) -> np.ndarray:
    """Rows of ``ids`` whose ``D2``, taken up to :data:`_STALE` rad away, settles the test.

    Where the curvature term ``Σ e_i ∇²p_i`` is at most :data:`_CLEAR` of the smallest
    eigenvalue of ``JᵀJ`` (Frobenius norm, which bounds the spectral one), the Hessian
    ``JᵀJ − Σ e_i ∇²p_i`` stays positive definite unless the term grew fourfold since ``D2``
    was taken: the point is a minimum, and ``D2`` need not be taken again there. (A target a
    few millimetres off a wrist surface has a term of a few percent.) The others, and rows
    whose ``D2`` was never taken or is farther, get a new one, so the decision near the
    margin is made exactly as before.
    """
    # NaN (never taken) compares False.
    taken = np.max(np.abs(state.q[ids] - state.qD2[ids]), axis=-1, initial=0.0) <= _STALE
    J = state.J[ids]
    term = _curvature_term(np.where(taken[:, None, None, None], state.D2[ids], 0.0),
                           targets[ids] - state.p[ids])
    smallest = np.linalg.eigvalsh(np.einsum("ikj,ikl->ijl", J, J))[:, 0]
    return taken & (np.linalg.norm(term, axis=(1, 2)) <= _CLEAR * smallest)


def _second_order(run, active, candidate):
    """Second-order test of the candidates; moves the escaped ones. Returns (saddle, escaped).

    ``D2`` is taken again at the candidates whose ``D2`` was not taken at their ``q`` and does
    not settle the test (:func:`_clear_minimum`). A candidate whose Hessian of ½‖e‖² has an
    eigenvalue clearly below zero is not a minimum; it escapes by a step along that
    eigenvector, the first of :data:`_ESCAPE_STEPS` that lowers the distance, or else is a
    saddle. ``run`` is the solver's ``_Run``: the escaped points get
    their new ``q``, ``p``, ``J``, cost and λ there, and one more iteration.
    """
    state, targets, opts = run.state, run.targets, run.opts
    sub = np.flatnonzero(candidate)
    ids = active[sub]
    stale = ids[~np.all(state.qD2[ids] == state.q[ids], axis=-1)]  # D2 not taken at this q
    state.refresh(run.joint, stale[~_clear_minimum(state, targets, stale)], True)
    J = state.J[ids]
    JtJ = np.einsum("ikj,ikl->ijl", J, J)
    scale = np.trace(JtJ, axis1=1, axis2=2) / opts.dof
    w, V = np.linalg.eigh(JtJ - _curvature_term(state.D2[ids], targets[ids] - state.p[ids]))
    idx = np.flatnonzero(w[:, 0] < -_SADDLE_MARGIN * scale)  # not minima
    saddle, escaped = np.zeros_like(candidate), np.zeros_like(candidate)
    if idx.size:
        trial = state.q[ids[idx], None, :] + _ESCAPE_STEPS[None, :, None] * V[idx, None, :, 0]
        trial = np.clip(trial, opts.lower, opts.upper)
        pt = np.asarray(run.joint.position(trial), dtype=float)
        ct = np.sum((targets[ids[idx], None, :] - pt) ** 2, axis=-1)
        lower_cost = ct < run.cost[ids[idx], None] * (1 - 1e-12)
        first = np.argmax(lower_cost, axis=1)
        ok = lower_cost[np.arange(idx.size), first]
        saddle[sub[idx[~ok]]] = True
        escaped[sub[idx[ok]]] = True
        out = ids[idx[ok]]
        state.q[out], state.p[out] = trial[ok, first[ok]], pt[ok, first[ok]]
        state.refresh(run.joint, out, opts.curvature)
        e_out = targets[out] - state.p[out]
        run.cost[out] = np.einsum("ij,ij->i", e_out, e_out)
        run.lam[out] = opts.damping
        run.iterations[out] += 1
    return saddle, escaped
