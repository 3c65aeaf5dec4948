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

The package: :mod:`.solver` holds the damped least-squares step and its loop (and
:func:`solve`, :class:`IKResult` and :data:`REASONS`); around it, :mod:`.derivatives` (the
position Jacobian of eq. (29) and its differences), :mod:`.saddle` (the second-order test and
the way out of a saddle), :mod:`.guess` (:func:`grid_guess`) and :mod:`.tracking`
(:func:`track`, :func:`signed_error`).
Arguments are checked once, in :mod:`._inputs`, where they enter.
"""

from .derivatives import position_jacobian
from .guess import grid_guess
from .solver import REASONS, IKResult, solve
from .tracking import signed_error, track

__all__ = ["IKResult", "REASONS", "position_jacobian", "grid_guess", "solve", "track",
           "signed_error"]
