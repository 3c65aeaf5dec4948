"""Self-checks for the exercises of the chapter on the joint Jacobian (eqs. 24–29).

Each check recomputes the answer with :mod:`wristlib.joints` and :mod:`wristlib.chain`,
recognises the usual mistakes and names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import chain, lie
from wristlib.joints import NEUTRAL_Q, CircleJoint, EllipsoidJoint, SphereJoint

from ..present import PAPER_RADII
from .feedback import (
    ExerciseWrong,
    Mistake,
    matches,
    passed,
    require_answer,
    require_array,
    require_close,
    require_number,
)

__all__ = [
    "check_circle_jacobian",
    "check_hand_twist",
    "check_flexion_speeds",
    "check_singular_thetas",
]

#: Exercise 1: the circle joint's radius (m) and the joint variable (rad).
CIRCLE_RADIUS = 0.05
CIRCLE_Q = 0.7
#: Exercise 3: the least-squares ball of the paper's wrist (§5), m.
PAPER_SPHERE_RADIUS = 0.0456


def _close(a: np.ndarray, b: np.ndarray, atol: float) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=0))


def check_circle_jacobian(S_fd, radius: float = CIRCLE_RADIUS, q: float = CIRCLE_Q) -> None:
    """Exercise 1: ``S_fd`` is eq. (29) for the circle joint, from differences of ``G``."""
    hint = ("in eq. (29*) G⁻¹ stands on the left of ∂G/∂q; a central difference with a "
            "small step is exact to about 1e-10 here.")
    require_answer(S_fd, "S_fd")
    shape = np.shape(S_fd)
    if shape in ((1, 6), (6,)):
        raise ExerciseWrong(f"`S_fd` has the shape {shape}, a row, as eq. (29) is printed "
                            "(with its transpose); u = S q̇ (eq. 28) needs one column per "
                            "joint variable: shape (6, 1).", mistake="printed form")
    joint = CircleJoint(radius)
    expected = joint.S(q)
    G, dG = joint.G(q), joint.dG(q)[0]
    S = require_array(S_fd, "S_fd", (6, 1), hint)
    if not _close(S, expected, 1e-7) and _close(S, expected, 1e-3):
        raise ExerciseWrong("`S_fd` is nearly the twist but less precise than a central "
                            "difference with a small step gives: is it a forward difference, "
                            "or is h large?", mistake="precision")
    require_close(S, expected, "S_fd", hint, atol=1e-7, rtol=0.0, what="twist",
                  labels=["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"], mistakes=[
                      Mistake("spatial", lie.twist_vee(dG @ lie.inv_se3(G))[:, None],
                              "`S_fd` is the twist with G⁻¹ on the right, (∂G/∂q G⁻¹)^∨: the "
                              "spatial twist, seen from the parent's frame, not eq. (29)'s."),
                      Mistake("order", np.r_[expected[3:], expected[:3]],
                              "`S_fd` has v before ω; the book orders twists (ω, v), as in "
                              "eq. (24)."),
                      Mistake("sign", np.r_[expected[:3], -expected[3:]],
                              "the angular part of `S_fd` is right but its linear part has "
                              "the wrong sign."),
                      Mistake("no inverse", np.r_[dG[2, 1], dG[0, 2], dG[1, 0], dG[:3, 3]][:, None],
                              "`S_fd` is the vee of ∂G/∂q itself; eq. (29) multiplies it by "
                              "G⁻¹ first."),
                  ])
    passed("that is the circle joint's twist per radian: a turn about z at 1 rad/rad and "
           "a slide along the child's y axis at the radius.")


def check_hand_twist(hand_twist, *, forearm_twist, joint, q, q_dot) -> None:
    """Exercise 2: the hand's body twist by eq. (26), ``Ad_{G⁻¹} v_forearm + S(q) q̇``."""
    hint = ("eq. (26) adds two twists; they can be added only once both are expressed in "
            "the hand's frame.")
    V = np.asarray(forearm_twist, dtype=float)
    G = joint.G(q)
    u = joint.S(q) @ np.asarray(q_dot, dtype=float)
    expected = chain.child_twist(V, joint, q, q_dot)
    require_close(hand_twist, expected, "hand_twist", hint, atol=1e-10, rtol=0.0,
                  what="body twist", labels=["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"],
                  mistakes=[
                      Mistake("frame", V + u, "`hand_twist` adds the forearm's twist without "
                              "carrying it into the hand's frame: twists in different frames "
                              "cannot be added."),
                      Mistake("inverse", lie.adjoint(G) @ V + u, "`hand_twist` carries the "
                              "forearm's twist with Ad_G; eq. (25) conjugates with G⁻¹ … G, "
                              "i.e. Ad_{G⁻¹}."),
                      Mistake("left out", u, "`hand_twist` leaves out the forearm's motion: "
                              "that is the hand relative to the forearm only."),
                      Mistake("left out", chain.transport(G, V), "`hand_twist` leaves out the "
                              "joint's own twist S(q) q̇."),
                      Mistake("order", np.r_[expected[3:], expected[:3]], "`hand_twist` has v "
                              "before ω; the book orders twists (ω, v), as in eq. (24)."),
                  ])
    passed("the hand turns with the forearm and slides on the ellipsoid at the same time.")


def check_flexion_speeds(speed_ellipsoid, speed_sphere, *, radii=PAPER_RADII,
                         sphere_radius: float = PAPER_SPHERE_RADIUS) -> None:
    """Exercise 3: how fast the hand's origin moves per radian of flexion at the neutral pose."""
    hint = ("flexion is one of the two joint variables; its column of S holds (ω, v), and "
            "v is the origin's velocity per radian.")
    require_answer(speed_ellipsoid, "speed_ellipsoid")
    require_answer(speed_sphere, "speed_sphere")
    mine = np.array([require_number(speed_ellipsoid, "speed_ellipsoid", hint, "m/rad"),
                     require_number(speed_sphere, "speed_sphere", hint, "m/rad")])
    S_e, S_s = EllipsoidJoint(radii).S(NEUTRAL_Q), SphereJoint(sphere_radius).S(NEUTRAL_Q)
    expected = np.array([np.linalg.norm(S_e[3:, 1]), np.linalg.norm(S_s[3:, 1])])
    require_close(mine, expected, "the speeds", hint, atol=1e-9, rtol=0.0, digits=3,
                  what="pair of speeds", labels=["`speed_ellipsoid`", "`speed_sphere`"],
                  mistakes=[
                      Mistake("wrong column", np.array([np.linalg.norm(S_e[3:, 0]),
                                                        np.linalg.norm(S_s[3:, 0])]),
                              "these are the speeds per radian of θ, the deviation variable, "
                              "not of flexion."),
                      Mistake("angular", np.array([np.linalg.norm(S_e[:3, 1]),
                                                   np.linalg.norm(S_s[:3, 1])]),
                              "these are the angular rates |ω| (rad/rad), not the linear "
                              "speeds |v|."),
                      Mistake("swapped", expected[::-1], "the two speeds are swapped."),
                      Mistake("centimetres", 100 * expected, "the speeds are in cm/rad; give "
                              "m/rad."),
                  ])
    passed("per radian of flexion the ellipsoid's hand travels its flexion semi-axis, the "
           "ball's its radius; the ratio of the two is how much more the hand translates.")


def check_singular_thetas(singular_thetas) -> None:
    """Exercise 4: the polar angles θ in [0, π] where the sphere joint's position rows lose rank."""
    hint = ("det(JᵀJ) is a product of factors in θ: where does one of them vanish in "
            "[0, π], and what does ∂p/∂φ do there?")
    require_answer(singular_thetas, "singular_thetas")
    try:
        t = np.sort(np.atleast_1d(np.asarray(singular_thetas, dtype=float)).ravel())
    except (TypeError, ValueError):
        raise ExerciseWrong("`singular_thetas` should be a list of angles in radians.", hint,
                            mistake="type") from None
    if t.size and np.all(np.isfinite(t)) and matches(np.unique(np.round(t, 6)), [0.0, 180.0],
                                                     atol=1e-6):
        raise ExerciseWrong("`singular_thetas` is in degrees; give the angles in radians.",
                            mistake="degrees")
    if np.any(~np.isfinite(t)) or np.any((t < -1e-9) | (t > np.pi + 1e-9)):
        raise ExerciseWrong("the angles should lie in [0, π] (θ is a polar angle).", hint,
                            mistake="range")
    joint = SphereJoint(1.0)
    phi = 0.37  # any φ: the rank of J does not depend on it

    def rank_deficient(theta):
        J = (joint.G([theta, phi])[:3, :3] @ joint.S([theta, phi])[3:, :])
        s = np.linalg.svd(J, compute_uv=False)
        return s[-1] <= 1e-9 * s[0]

    wrong = [x for x in t if not rank_deficient(x)]
    if wrong:
        many = len(wrong) > 1
        raise ExerciseWrong(f"at {'some' if many else 'one'} of your angles the position rows "
                            f"still have rank 2: both columns move the hand there.", hint,
                            mistake="not singular")
    unique = np.unique(np.round(t, 9))
    if len(unique) < 2:
        raise ExerciseWrong("`singular_thetas` misses one: there is more than one such angle "
                            "in [0, π].", hint, mistake="missing")
    passed("those are the poles of the polar parametrisation: there φ turns the hand about its "
           "own axis without moving it. The wrist's range keeps well away from them.")
