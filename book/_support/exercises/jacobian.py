"""Self-checks for the exercises of the chapter on the joint Jacobian (eqs. 24–29).

Each check recomputes the answer with :mod:`wristlib.joints` and :mod:`wristlib.chain`,
recognises the usual mistakes and names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import chain, lie
from wristlib.joints import NEUTRAL_Q, CircleJoint, EllipsoidJoint, SphereJoint

from .feedback import ExerciseWrong, passed, require_answer, require_array

__all__ = [
    "check_circle_jacobian",
    "check_hand_twist",
    "check_flexion_speeds",
    "check_singular_thetas",
]

#: Exercise 1: the circle joint's radius (m) and the joint variable (rad).
CIRCLE_RADIUS = 0.05
CIRCLE_Q = 0.7
#: Exercise 3: the paper's wrist ellipsoid (Section 3.3) and its least-squares ball (§5), m.
PAPER_RADII = (0.110, 0.0773, 0.0614)
PAPER_SPHERE_RADIUS = 0.0456


def _close(a: np.ndarray, b: np.ndarray, atol: float) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=0))


def check_circle_jacobian(S_fd, radius: float = CIRCLE_RADIUS, q: float = CIRCLE_Q) -> None:
    """Exercise 1: ``S_fd`` is eq. (29) for the circle joint, from differences of ``G``."""
    hint = ("eq. (29) is the vee of G⁻¹ ∂G/∂q with G⁻¹ on the left; approximate ∂G/∂q by "
            "(G(q + h) − G(q − h)) / 2h with h around 1e-6, and keep the result as a column "
            "of shape (6, 1) — (ω, v) stacked.")
    require_answer(S_fd, "S_fd", hint)
    shape = np.shape(S_fd)
    if shape in ((1, 6), (6,)):
        raise ExerciseWrong(f"`S_fd` has shape {shape}: eq. (29) as printed, with its transpose, "
                            f"would make S a row, but u = S q̇ (eq. 28) needs one column per "
                            f"joint variable. Hint: {hint}")
    S = require_array(S_fd, "S_fd", (6, 1), hint)
    joint = CircleJoint(radius)
    expected = joint.S(q)
    if _close(S, expected, 1e-7):
        passed("that is the circle joint's twist per radian: a turn about z at 1 rad/rad and "
               "a slide along the child's y axis at the radius.")
        return
    G, dG = joint.G(q), joint.dG(q)[0]
    spatial = lie.twist_vee(dG @ lie.inv_se3(G))[:, None]
    if _close(S, spatial, 1e-6):
        raise ExerciseWrong("`S_fd` is the twist with G⁻¹ on the right, (∂G/∂q G⁻¹)^∨: that is "
                            "the velocity seen from the parent's frame (the spatial twist), not "
                            "eq. (29)'s. Hint: " + hint)
    if _close(S[:3], expected[:3], 1e-7) and _close(S[3:], -expected[3:], 1e-6):
        raise ExerciseWrong("the angular part of `S_fd` is right but its linear part has the "
                            "wrong sign. Hint: " + hint)
    error = float(np.max(np.abs(S - expected)))
    if error < 1e-3:
        raise ExerciseWrong(f"`S_fd` is close but off by up to {error:.1g}: a forward difference "
                            f"or a large step h? Hint: {hint}")
    raise ExerciseWrong("`S_fd` is not the joint's twist per radian. Hint: " + hint)


def check_hand_twist(hand_twist, *, forearm_twist, joint, q, q_dot) -> None:
    """Exercise 2: the hand's body twist by eq. (26), ``Ad_{G⁻¹} v_forearm + S(q) q̇``."""
    hint = ("eq. (26): carry the forearm's twist into the hand's frame with Ad_{G⁻¹} "
            "(lie.adjoint of lie.inv_se3(G)), then add the joint's own twist S(q) q̇ (eq. 28).")
    v = require_array(hand_twist, "hand_twist", (6,), hint)
    V = np.asarray(forearm_twist, dtype=float)
    G = joint.G(q)
    u = joint.S(q) @ np.asarray(q_dot, dtype=float)
    expected = chain.child_twist(V, joint, q, q_dot)
    if _close(v, expected, 1e-10):
        passed("the hand turns with the forearm and slides on the ellipsoid at the same time.")
        return
    wrong = {
        "adds the forearm's twist without carrying it into the hand's frame: twists in "
        "different frames cannot be added": V + u,
        "uses Ad_G where eq. (25) conjugates with G⁻¹ … G, i.e. Ad_{G⁻¹}":
            lie.adjoint(G) @ V + u,
        "leaves out the forearm's motion: that is the hand relative to the forearm only": u,
        "leaves out the joint's own twist S(q) q̇": chain.transport(G, V),
    }
    for what, value in wrong.items():
        if _close(v, value, 1e-10):
            raise ExerciseWrong(f"`hand_twist` {what}. Hint: {hint}")
    raise ExerciseWrong("`hand_twist` is not the hand's body twist. Hint: " + hint)


def check_flexion_speeds(speed_ellipsoid, speed_sphere, *, radii=PAPER_RADII,
                         sphere_radius: float = PAPER_SPHERE_RADIUS) -> None:
    """Exercise 3: how fast the hand's origin moves per radian of flexion at the neutral pose."""
    hint = ("flexion is φ, the second joint variable; column 1 of S(q) at NEUTRAL_Q holds its "
            "twist, whose last three entries v are the origin's velocity per radian (its length "
            "is the speed). Build the joints with the radii you chose.")
    a = require_answer(speed_ellipsoid, "speed_ellipsoid", hint)
    b = require_answer(speed_sphere, "speed_sphere", hint)
    values = []
    for name, value in (("speed_ellipsoid", a), ("speed_sphere", b)):
        try:
            values.append(float(value))
        except (TypeError, ValueError):
            raise ExerciseWrong(f"`{name}` should be one number (m/rad); got "
                                f"{type(value).__name__}. Hint: {hint}") from None
    mine = np.array(values)
    wrist = EllipsoidJoint(radii)
    ball = SphereJoint(sphere_radius)
    S_e, S_s = wrist.S(NEUTRAL_Q), ball.S(NEUTRAL_Q)
    expected = np.array([np.linalg.norm(S_e[3:, 1]), np.linalg.norm(S_s[3:, 1])])
    if _close(mine, expected, 1e-9):
        passed("per radian of flexion the ellipsoid's hand travels its flexion semi-axis, the "
               "ball's its radius; the ratio of the two is how much more the hand translates.")
        return
    deviation = np.array([np.linalg.norm(S_e[3:, 0]), np.linalg.norm(S_s[3:, 0])])
    if _close(mine, deviation, 1e-9):
        raise ExerciseWrong("these are the speeds per radian of θ, the deviation variable. "
                            "Hint: " + hint)
    if _close(mine, np.array([np.linalg.norm(S_e[:3, 1]), np.linalg.norm(S_s[:3, 1])]), 1e-9):
        raise ExerciseWrong("these are the angular rates |ω| (rad/rad), not the linear speeds. "
                            "Hint: " + hint)
    if _close(mine, expected[::-1], 1e-9):
        raise ExerciseWrong("the two speeds are swapped. Hint: " + hint)
    raise ExerciseWrong("the speeds are not those of the hand's origin under flexion. "
                        "Hint: " + hint)


def check_singular_thetas(singular_thetas) -> None:
    """Exercise 4: the polar angles θ in [0, π] where the sphere joint's position rows lose rank."""
    hint = ("write the position rows R v of the sphere joint's S(θ, φ) with SymPy (or "
            "differentiate p = r u(θ, φ)), form det(JᵀJ) and solve it for θ in [0, π]: "
            "where does ∂p/∂φ vanish?")
    require_answer(singular_thetas, "singular_thetas", hint)
    try:
        t = np.sort(np.atleast_1d(np.asarray(singular_thetas, dtype=float)).ravel())
    except (TypeError, ValueError):
        raise ExerciseWrong("`singular_thetas` should be a list of angles in radians. Hint: "
                            + hint) from None
    if np.any(~np.isfinite(t)) or np.any((t < -1e-9) | (t > np.pi + 1e-9)):
        raise ExerciseWrong("the angles should lie in [0, π] (θ is a polar angle). Hint: " + hint)
    joint = SphereJoint(1.0)
    phi = 0.37  # any φ: the rank of J does not depend on it

    def rank_deficient(theta):
        J = (joint.G([theta, phi])[:3, :3] @ joint.S([theta, phi])[3:, :])
        s = np.linalg.svd(J, compute_uv=False)
        return s[-1] <= 1e-9 * s[0]

    wrong = [x for x in t if not rank_deficient(x)]
    if wrong:
        raise ExerciseWrong(f"at {len(wrong)} of your angles the position rows still have rank "
                            f"2: both columns move the hand there. Hint: {hint}")
    unique = np.unique(np.round(t, 9))
    expected = np.array([0.0, np.pi])
    if len(unique) < 2:
        raise ExerciseWrong("there is more than one such angle in [0, π]. Hint: " + hint)
    if not _close(unique, expected, 1e-9):
        raise ExerciseWrong("not all of these angles are singular. Hint: " + hint)
    passed("those are the poles of the polar parametrisation: there φ turns the hand about its "
           "own axis without moving it. The wrist's range keeps well away from them.")
