"""The position Jacobian of eq. (29), its derivatives, and what the solver knows at a point."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..joints import Joint
from ._inputs import _as_q, _check_joint

# Step of the central differences of the Jacobian (rad): truncation ~h² ≈ 1e-10, rounding
# ~ε/h ≈ 1e-11, both relative.
_CURVATURE_STEP = 1e-5
# A point that has moved more than this (rad, any coordinate) from where its second
# derivatives were taken gets new ones for the Newton matrix; within it the step converges
# at a rate of about this times the distance over the radius of curvature.
_STALE = 0.05


def _jacobian_from_S(joint, q: np.ndarray) -> np.ndarray:
    """``∂p/∂q`` (..., 3, dof) from ``G`` and the ``S`` of eq. (29)."""
    G = np.asarray(joint.G(q), dtype=float)
    S = np.asarray(joint.S(q), dtype=float)
    # ∂G/∂q_k = G (G⁻¹ ∂G/∂q_k): its translation column is R v_k (the last row of the
    # twist matrix is zero, so p does not enter).
    return G[..., :3, :3] @ S[..., 3:, :]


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

    Examples
    --------
    At θ = π/2, φ = 0 the child origin is at the tip of the x semi-axis of the paper's wrist
    surface: θ moves it along −z, φ along y, each at the rate of that semi-axis (m/rad).

    >>> import numpy as np
    >>> from wristlib.joints import EllipsoidJoint
    >>> J = position_jacobian(EllipsoidJoint([0.110, 0.0773, 0.0614]), [np.pi / 2, 0.0])
    >>> J.round(6) + 0.0
    array([[ 0.    ,  0.    ],
           [ 0.    ,  0.0773],
           [-0.0614,  0.    ]])
    """
    return _jacobian_from_S(joint, _as_q(q, _check_joint(joint), np.shape(q)[:-1], "q"))


def _evaluate(joint, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``p(q)`` (..., 3) and ``J = ∂p/∂q`` (..., 3, dof), from one evaluation of the joint.

    A joint of :mod:`wristlib.joints` whose pose is ``G0 G_local(q)`` computes its local pose
    and its derivatives together, so both come from one call (``Joint._position_and_jacobian``).
    Any other joint, or one that redefines its pose, is asked for ``position`` and for the
    translation columns of ``∂G/∂q_k`` (``R v_k``, read from its analytic ``dG`` so that
    ``G⁻¹ ∂G/∂q_k`` is not formed), or, without ``dG``, for ``S``.
    """
    kind = type(joint)
    if isinstance(joint, Joint) and all(getattr(kind, name) is getattr(Joint, name)
                                        for name in ("G", "dG", "position")):
        return joint._position_and_jacobian(q)
    p = np.asarray(joint.position(q), dtype=float)
    if not hasattr(joint, "dG"):
        return p, _jacobian_from_S(joint, q)
    return p, np.swapaxes(np.asarray(joint.dG(q), dtype=float)[..., :3, 3], -1, -2)


def _derivatives(joint, q: np.ndarray, second: bool):
    """``p``, ``J = ∂p/∂q`` (m, 3, dof) and, with ``second``, ``D2 = ∂J/∂q_k`` (m, dof, 3, dof).

    ``D2[:, k, i, l] = ∂²p_i / ∂q_k ∂q_l`` comes from central differences of the analytic
    Jacobian, accurate to ~1e-10 relative: plenty for a Newton matrix and for telling a minimum
    from a saddle. ``J`` and its differences come from one call of the joint on the stacked
    configurations ``q, q ± h e_k``.
    """
    if not second:
        return (*_evaluate(joint, q), None)
    dof = q.shape[-1]
    shifts = _CURVATURE_STEP * np.eye(dof)
    stack = np.concatenate([q[:, None, :], q[:, None, :] + shifts, q[:, None, :] - shifts],
                           axis=1)
    ps, Js = _evaluate(joint, stack)  # (m, 1 + 2 dof, 3, dof)
    return ps[:, 0], Js[:, 0], (Js[:, 1:1 + dof] - Js[:, 1 + dof:]) / (2 * _CURVATURE_STEP)


def _curvature_term(D2, e, held=None):
    """``Σ_i e_i ∇²p_i`` (m, dof, dof), symmetrised; coordinates ``held`` at a limit drop out."""
    C = np.einsum("mkil,mi->mkl", D2, e)
    C = 0.5 * (C + np.swapaxes(C, 1, 2))
    if held is not None:
        C = np.where(held[:, :, None] | held[:, None, :], 0.0, C)
    return C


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
    def empty(cls, m: int, dof: int) -> _State:
        return cls(np.zeros((m, dof)), np.zeros((m, 3)), np.zeros((m, 3, dof)),
                   np.zeros((m, dof, 3, dof)), np.full((m, dof), np.nan))

    @classmethod
    def at(cls, joint, q: np.ndarray, second: bool) -> _State:
        # The arrays keep the memory layout the joint gives them: einsum's rounding, and so
        # the last bits of every answer, depend on it.
        q = np.array(q, dtype=float)
        p, J, D2 = _derivatives(joint, q, second)
        qD2 = q.copy()
        if not second:
            D2, qD2 = np.zeros(q.shape + (3, q.shape[1])), np.full(q.shape, np.nan)
        return cls(q, np.array(p), np.array(J), D2, qD2)

    def take(self, index) -> _State:
        return _State(*(a[index] for a in vars(self).values()))

    def put(self, index, other: _State) -> None:
        for name, a in vars(other).items():
            getattr(self, name)[index] = a

    def refresh(self, joint, index, second: bool) -> None:
        """Re-evaluate ``J`` (and ``D2`` with ``second``) at the current ``q`` of ``index``."""
        if index.size:
            _, self.J[index], D2 = _derivatives(joint, self.q[index], second)
            if second:
                self.D2[index], self.qD2[index] = D2, self.q[index]
