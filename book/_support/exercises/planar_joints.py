"""Self-checks for the exercises of the chapter on planar joints (eqs. 13–19).

Each check recomputes the answer with :mod:`wristlib.joints`, recognises the usual mistakes
(the paper's printed forms among them) and names them, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie
from wristlib.joints import CircleJoint, EllipseJoint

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
    "check_circle_pose",
    "check_largest_gap",
    "check_ellipse_twist",
]


def _circle_mistakes(radius: float, q: float, G0: np.ndarray) -> list[Mistake]:
    local = CircleJoint(radius).G(q)
    printed = local.copy()
    printed[:3, :3] = lie.exp_so3([0.0, 0.0, 1.0])  # e^{ω̂}: eq. (14) as printed, without q
    unturned = local.copy()
    unturned[:3, :3] = np.eye(3)
    backwards = local.copy()
    backwards[:3, :3] = local[:3, :3].T
    right = G0 @ local
    return [
        Mistake("order", local @ G0,
                "`G_world` multiplies G0 on the wrong side: G0 @ G would move the joint; "
                "G @ G0 turns the child about its own frame instead.",
                "eq. (19) places the whole joint: which factor is applied last to a point?"),
        Mistake("left out", local, "`G_world` leaves out the initial pose G0 of eq. (19): it "
                "is the joint's pose in its own frame."),
        Mistake("printed form", G0 @ printed,
                "`G_world` uses the rotation e^{ω̂} of eq. (14) as the paper prints it, "
                "without q: the child slides round the circle without turning.",
                "the corrected form, eq. (14*), turns the child by the joint variable."),
        Mistake("not turned", G0 @ unturned,
                "`G_world` does not turn the child: its rotation block is the identity, so "
                "the child's x axis is not the circle's normal.",
                "eq. (14*) rotates the child about z as it moves."),
        Mistake("transposed", G0 @ backwards,
                "`G_world` turns the child the wrong way: its rotation is the transpose "
                "(the inverse) of the joint's.",
                "ω̂ v must equal ω × v (eq. 11); check the signs of your rotation's sines."),
        Mistake("transposed", right.T,
                "`G_world` is transposed: the translation belongs in the last column, "
                "and the last row is [0, 0, 0, 1] (eq. 9)."),
        Mistake("degrees", G0 @ CircleJoint(radius).G(np.radians(q)),
                "`G_world` treats `q` as degrees: it is in radians, as NumPy's sin and cos "
                "expect."),
    ]


def check_circle_pose(G_world, *, radius: float, q: float, G0) -> None:
    """Exercise 1: ``G_world = G0 G^circle(q)``, eqs. (14*) and (19)."""
    hint = ("eq. (14*) gives the child's pose on the circle in the joint's own frame; "
            "eq. (19) then places the joint.")
    G0 = np.asarray(G0, dtype=float)
    right = G0 @ CircleJoint(radius).G(q)
    require_close(G_world, right, "G_world", hint, atol=1e-9, rtol=0.0, what="pose",
                  mistakes=_circle_mistakes(radius, q, G0))
    passed("the child sits on the circle, turned so that its x axis is the circle's normal, "
           "and G0 carries the whole joint to its place.")


def _gap_at(theta, a: float, b: float) -> np.ndarray:
    theta = np.asarray(theta, dtype=float)[..., None]
    return np.abs(EllipseJoint(a, b, "normal").angle(theta)
                  - EllipseJoint(a, b, "radial").angle(theta))


#: The answers are right to four significant digits, the precision the chapter prints.
GAP_DIGITS = 4


def check_largest_gap(theta_max, gap_max, *, a: float, b: float) -> None:
    """Exercise 2: where, and by how much, eq. (17)'s radial axis misses the ellipse's normal."""
    hint = ("ψ − θ′ is a function of θ alone: where its derivative vanishes it is largest. "
            "Both answers in radians.")
    require_answer(theta_max, "theta_max")
    require_answer(gap_max, "gap_max")
    t = require_number(theta_max, "theta_max", hint, "radians")
    g = require_number(gap_max, "gap_max", hint, "radians")
    grid = np.linspace(0.0, np.pi / 2, 20001)
    gaps = _gap_at(grid, a, b)
    best = float(np.max(gaps))
    where = float(grid[np.argmax(gaps)])

    def near(x, y):
        return matches(x, y, atol=1e-6, digits=GAP_DIGITS)

    if not np.isclose(a, b) and near(t, best) and near(g, where):
        raise ExerciseWrong("`theta_max` and `gap_max` are swapped: the first is where the "
                            "gap is largest, the second how large it is.", mistake="swapped")
    if abs(g) > np.pi / 2 or t > np.pi / 2 + 1e-9:
        raise ExerciseWrong("the answers look like degrees (above π/2); give both in radians.",
                            "np.radians converts; the gap can never reach π/2.",
                            mistake="degrees")
    require_close(g, best, "gap_max", hint, atol=1e-6, rtol=0.0, digits=GAP_DIGITS,
                  what="largest angle between the radial axis and the normal",
                  mistakes=[Mistake("sign", -best, "`gap_max` is negative: it is the size "
                                    "|ψ − θ′| of the gap.")])
    if np.isclose(a, b):
        passed("on a circle the radius is the normal: there is no gap, at any θ.")
        return
    if not 0 < t < np.pi / 2:
        raise ExerciseWrong("`theta_max` should lie in the first quadrant, (0, π/2) rad.",
                            hint, mistake="quadrant")
    if not near(float(_gap_at(t, a, b)), best):
        raise ExerciseWrong("`gap_max` is right, but at `theta_max` the gap is smaller than "
                            "that.", hint, mistake="wrong place")
    passed(f"the radial axis misses the normal by at most {np.degrees(best):.1f}° for "
           f"a/b = {a / b:.3g}; the gap grows with the ratio and vanishes only for a circle.")


def check_ellipse_twist(S_ellipse, *, a: float, b: float, q: float) -> None:
    """Exercise 3: the joint Jacobian of eq. (29) for the ``"normal"`` ellipse joint at ``q``."""
    hint = ("in eq. (29) G⁻¹ stands on the left: in which frame does that express the "
            "velocity?")
    answer = require_answer(S_ellipse, "S_ellipse")
    S = require_array(np.ravel(np.asarray(answer, dtype=float)), "S_ellipse", (6,), hint)
    joint = EllipseJoint(a, b, "normal")
    G = joint.G(q)
    expected = joint.S(q)[:, 0]
    spatial = lie.twist_vee(joint.dG(q)[0] @ lie.inv_se3(G))
    mistakes = [
        Mistake("order", np.concatenate([expected[3:], expected[:3]]),
                "`S_ellipse` has v before ω; the book orders twists (ω, v), as in eq. (24)."),
        Mistake("frame", np.concatenate([expected[:3], G[:3, :3] @ expected[3:]]),
                "`S_ellipse`'s v is the child origin's velocity in the parent's frame; the G⁻¹ "
                "of eq. (29) expresses it in the child's."),
        Mistake("spatial", spatial,
                "`S_ellipse` is the spatial twist (∂G/∂q G⁻¹)^∨, with G⁻¹ on the right; "
                "eq. (29) puts G⁻¹ on the left (the body twist)."),
        Mistake("printed form", EllipseJoint(a, b, "radial").S(q)[:, 0],
                "`S_ellipse` is the twist of the ellipse joint as the paper prints it, whose "
                "child follows the radius (eq. 18); the exercise's child follows the normal "
                "(eq. 18*)."),
        Mistake("sign", -expected, "`S_ellipse` has the opposite sign: it is the twist of "
                "G(q) moving backwards, (G ∂G⁻¹/∂q)^∨."),
    ]
    require_close(S, expected, "S_ellipse", hint, atol=1e-8, rtol=0.0, what="twist",
                  mistakes=mistakes, labels=["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"])
    passed("the child turns at dψ/dq and slides along its own y axis only: its x axis (the "
           "normal) never has a velocity component, as for the circle.")
