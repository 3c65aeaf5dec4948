"""Self-checks for the exercises of the chapter on planar joints (eqs. 13–19).

Each check recomputes the answer with :mod:`wristlib.joints`, names the usual mistakes in a
hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie
from wristlib.joints import CircleJoint, EllipseJoint

from .feedback import ExerciseWrong, passed, require_answer, require_array

__all__ = [
    "check_circle_pose",
    "check_largest_gap",
    "check_ellipse_twist",
]


def _close(x: np.ndarray, y: np.ndarray, atol: float = 1e-9) -> bool:
    return x.shape == y.shape and bool(np.allclose(x, y, atol=atol, rtol=0))


def check_circle_pose(G_world, *, radius: float, q: float, G0) -> None:
    """Exercise 1: ``G_world = G0 G^circle(q)``, eqs. (14) and (19)."""
    hint = ("eq. (14) puts e^{ω̂ q} (ω = e_z, the joint variable in the exponent) beside "
            "p = (r cos q, r sin q, 0); eq. (19) multiplies G0 on the left.")
    G = require_array(G_world, "G_world", (4, 4), hint)
    G0 = np.asarray(G0, dtype=float)
    local = CircleJoint(radius).G(q)
    if _close(G, G0 @ local):
        passed("the child sits on the circle, turned so that its x axis is the circle's "
               "normal, and G0 carries the whole joint to its place.")
        return
    if _close(G, local @ G0):
        raise ExerciseWrong("`G_world` multiplies G0 on the wrong side: that turns the child "
                            "about its own frame instead of moving the joint. Hint: " + hint)
    if _close(G, local):
        raise ExerciseWrong("`G_world` leaves out G0 (eq. 19). Hint: " + hint)
    printed = CircleJoint(radius).G(0.0)
    printed[:3, :3] = lie.exp_so3([0.0, 0.0, 1.0])  # e^{ω̂} without q, as eq. (14) prints it
    printed[:3, 3] = local[:3, 3]
    if _close(G, G0 @ printed):
        raise ExerciseWrong("`G_world` uses the rotation e^{ω̂} of eq. (14) as printed, "
                            "which lacks q: the child would not turn as it moves. Hint: " + hint)
    raise ExerciseWrong("`G_world` is not the circle joint's pose at this q. Hint: " + hint)


def check_largest_gap(theta_max, gap_max, *, a: float, b: float) -> None:
    """Exercise 2: where, and by how much, eq. (17)'s radial axis misses the ellipse's normal."""
    hint = ("with tan ψ = (a/b) tan θ and tan θ′ = (b/a) tan θ, set the derivative of ψ − θ′ "
            "to zero; answer in radians, θ in (0, π/2).")
    t = float(require_array(theta_max, "theta_max", (), hint))
    g = float(require_array(gap_max, "gap_max", (), hint))
    joint_n, joint_r = EllipseJoint(a, b, "normal"), EllipseJoint(a, b, "radial")
    grid = np.linspace(0.0, np.pi / 2, 20001)[:, None]
    gaps = np.abs(joint_n.angle(grid) - joint_r.angle(grid))
    best = float(np.max(gaps))
    if abs(g) > np.pi:
        raise ExerciseWrong("`gap_max` is larger than π: is it in degrees? Hint: " + hint)
    if not np.isclose(abs(g), best, atol=1e-6):
        side = "large" if abs(g) > best else "small"
        raise ExerciseWrong(f"`gap_max` is too {side} for the largest angle between the radial "
                            f"axis and the normal. Hint: " + hint)
    if np.isclose(a, b):
        passed("on a circle the radius is the normal: there is no gap, at any θ.")
        return
    if not 0 < t < np.pi / 2:
        raise ExerciseWrong("`theta_max` should lie in the first quadrant, (0, π/2) rad. "
                            "Hint: " + hint)
    here = float(np.abs(joint_n.angle(t) - joint_r.angle(t)))
    if not np.isclose(here, best, atol=1e-6):
        raise ExerciseWrong("`gap_max` is right, but at `theta_max` the gap is smaller than "
                            "that. Hint: " + hint)
    passed(f"the radial axis misses the normal by at most {np.degrees(best):.1f}° for "
           f"a/b = {a / b:.3g}; the gap grows with the ratio and vanishes only for a circle.")


def check_ellipse_twist(S_ellipse, *, a: float, b: float, q: float) -> None:
    """Exercise 3: the joint Jacobian of eq. (29) for the ``"normal"`` ellipse joint at ``q``."""
    hint = ("S = (G⁻¹ ∂G/∂q)^∨ as a (6,) vector ordered (ω, v): ω = (0, 0, dψ/dq) and "
            "v = Rz(ψ)ᵀ ∂p/∂q, with ψ the normal's angle atan2(a sin q, b cos q).")
    answer = require_answer(S_ellipse, "S_ellipse", hint)
    S = require_array(np.ravel(np.asarray(answer, dtype=float)), "S_ellipse", (6,), hint)
    joint = EllipseJoint(a, b, "normal")
    expected = joint.S(q)[:, 0]
    if _close(S, expected, atol=1e-8):
        passed("the child turns at dψ/dq and slides along its own y axis only: its x axis "
               "(the normal) never has a velocity component, as for the circle.")
        return
    if _close(S, np.concatenate([expected[3:], expected[:3]]), atol=1e-8):
        raise ExerciseWrong("`S_ellipse` has v before ω. Hint: the book orders twists (ω, v), "
                            "eq. (24).")
    R = joint.G(q)[:3, :3]
    if _close(S[3:], R @ expected[3:], atol=1e-8):
        raise ExerciseWrong("`S_ellipse`'s v is the child origin's velocity in the parent's "
                            "frame; eq. (29)'s G⁻¹ expresses it in the child's. Hint: " + hint)
    radial = EllipseJoint(a, b, "radial").S(q)[:, 0]
    if _close(S, radial, atol=1e-8):
        raise ExerciseWrong("`S_ellipse` is the twist of the radial (eq. 17) ellipse joint. "
                            "Hint: " + hint)
    raise ExerciseWrong("`S_ellipse` is not the joint's twist at this q. Hint: " + hint)
