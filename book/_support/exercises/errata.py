"""Self-checks for the exercises of the errata chapter (``book/errata.ipynb``).

Each check recomputes the expected result by a route independent of the one the exercise asks
for (a closed form, or finite differences instead of a recursion), compares, and reports only
how far off an answer is and why that might be, never the expected value itself.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie

from .feedback import (
    ExerciseWrong,
    Mistake,
    passed,
    require_answer,
    require_array,
    require_close,
    require_number,
)

__all__ = [
    "check_normal_claim",
    "check_two_link_velocity",
    "check_stray_angles",
    "check_cap_spheres",
]


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles folded into (-π, π], so that θ and θ + 2π compare equal."""
    return np.angle(np.exp(1j * np.asarray(angle, dtype=float)))


def check_normal_claim(theta_prime, normal_angle, *, a: float = 2.0, b: float = 1.0,
                       theta: float = np.pi / 4) -> None:
    """Exercise 1: the angle θ′ of eq. (17) and the ellipse's normal angle at the same point.

    Parameters
    ----------
    theta_prime : float
        The polar angle of the scaled point ``(a cos θ, b sin θ)``, radians.
    normal_angle : float
        The angle of the ellipse's outward normal at that point, radians.
    a, b, theta : float
        The semi-axes and the circle angle of the exercise.
    """
    hint_prime = "θ′ is a direction from the centre; atan2 keeps its quadrant."
    hint_normal = ("the outward normal of a level curve is its gradient, taken at the scaled "
                   "point.")
    require_answer(theta_prime, "theta_prime")
    require_answer(normal_angle, "normal_angle")
    tp = require_number(theta_prime, "theta_prime", hint_prime, "radians")
    na = require_number(normal_angle, "normal_angle", hint_normal, "radians")
    expected_prime = float(np.arctan2(b * np.sin(theta), a * np.cos(theta)))
    expected_normal = float(np.arctan2(a * np.sin(theta), b * np.cos(theta)))
    def close(x, y):
        # right to the four digits the chapter prints (in degrees there), up to whole turns
        return abs(float(_wrap(x - y))) <= max(1e-9, 0.5e-4 * abs(y))

    if close(tp, expected_normal) and close(na, expected_prime):
        raise ExerciseWrong("`theta_prime` and `normal_angle` are swapped: one is the "
                            "direction of the point, the other the direction of the normal.",
                            mistake="swapped")
    if close(na, theta) and not close(theta, expected_normal):
        raise ExerciseWrong("`normal_angle` equals the circle's normal angle θ: that is the "
                            "paper's claim, which the exercise asks you to test at the scaled "
                            "point, not to assume.", hint_normal, mistake="printed claim")
    if abs(tp) > 4 * np.pi or abs(na) > 4 * np.pi:
        raise ExerciseWrong("the angles look like degrees; give them in radians, as "
                            "np.arctan2 returns them.", mistake="degrees")
    if close(tp, expected_prime + np.pi) or close(na, expected_normal + np.pi):
        raise ExerciseWrong("an angle is off by π: it points the opposite way. Is it atan "
                            "rather than atan2, or the inward normal?", mistake="quadrant")
    if not close(tp, expected_prime):
        side = "large" if _wrap(tp - expected_prime) > 0 else "small"
        raise ExerciseWrong(f"`theta_prime` is too {side}.", hint_prime)
    if not close(na, expected_normal):
        side = "large" if _wrap(na - expected_normal) > 0 else "small"
        raise ExerciseWrong(f"`normal_angle` is too {side}.", hint_normal)
    passed("θ′, the circle's normal angle θ and the ellipse's normal angle are three different "
           "angles here: at the scaled point, where eq. (18) puts the child, the normal is not the "
           "circle's. The claim beside eq. (17) holds at the eccentric parameter θ′ instead.")


def _body_twist_by_differences(pose_of_t, t: float, h: float = 1e-6) -> np.ndarray:
    """``(T⁻¹ Ṫ)^∨`` with Ṫ by a central difference: eq. (24*), by a route that uses no (26)."""
    T = pose_of_t(t)
    T_dot = (pose_of_t(t + h) - pose_of_t(t - h)) / (2 * h)
    return lie.twist_vee(lie.inv_se3(T) @ T_dot, atol=1e-6)


def check_two_link_velocity(v2, xi1, xi2, t) -> None:
    """Exercise 2: the body twist of link 2 of ``T2 = G1 G2``, ``G_i(t) = exp(ξ̂_i t)``.

    Parameters
    ----------
    v2 : array_like, shape (6,)
        The body twist of link 2 at time ``t``, ordered (ω, v), from the recursion of (26).
    xi1, xi2 : array_like, shape (6,)
        The joints' twists (ω, v) of the exercise.
    t : float
        The time of the exercise, seconds.
    """
    hint = ("in eq. (26) the parent's twist is carried into the child's frame before the "
            "child's own twist is added; twists are ordered (ω, v).")
    require_answer(v2, "v2")
    xi1 = np.asarray(xi1, dtype=float)
    xi2 = np.asarray(xi2, dtype=float)
    value = require_array(v2, "v2", (6,), hint)

    def pose(s):
        return lie.exp_se3(xi1 * s) @ lie.exp_se3(xi2 * s)

    expected = _body_twist_by_differences(pose, float(t))
    # The central difference is exact to O(h²) ~ 1e-12 relative for these smooth poses; 1e-6
    # leaves room for it while catching any real mistake (those are of order |ξ|).
    G2 = lie.exp_se3(xi2 * float(t))
    spatial = lie.adjoint(pose(float(t))) @ expected
    require_close(value, expected, "v2", hint, atol=1e-6, rtol=0.0, what="body twist",
                  labels=["ω1", "ω2", "ω3", "v1", "v2", "v3"], mistakes=[
                      Mistake("frame", xi1 + xi2, "`v2` is u1 + u2: the parent's twist has to "
                              "be expressed in the child's frame before it is added."),
                      Mistake("spatial", spatial, "`v2` is the spatial twist (in the base "
                              "frame); eq. (24*) defines the body twist T⁻¹Ṫ, in the link's "
                              "own frame."),
                      Mistake("inverse", lie.adjoint(G2) @ xi1 + xi2, "`v2` carries u1 with "
                              "the adjoint of G2; into frame {2} it is the adjoint of G2⁻¹."),
                      Mistake("order", np.r_[expected[3:], expected[:3]], "`v2` has v before "
                              "ω; the book orders twists (ω, v), as in eq. (24)."),
                  ])
    passed("the recursion of eq. (26) gives the same twist as differentiating T2 = G1 G2 "
           "directly, so eq. (25) does follow from eqs. (8) and (24*).")


def check_stray_angles(ratios, max_stray) -> None:
    """Exercise 3: the largest angle between the child axes of (17) and of the normal.

    Parameters
    ----------
    ratios : array_like, shape (m,)
        Semi-axis ratios ``a / b`` (each ≥ 1), as given in the exercise.
    max_stray : array_like, shape (m,)
        For each ratio, the largest angle (radians) over ``q`` in [-π/2, π/2] between the
        ellipse joint's child x axis with ``orientation="radial"`` and with ``"normal"``.
    """
    hint = ("the angle between two unit axes is the arccos of their dot product; the "
            "largest over the exercise's grid of q, in radians.")
    require_answer(ratios, "ratios")
    k = np.asarray(ratios, dtype=float)
    if k.ndim != 1 or k.size == 0 or np.any(~np.isfinite(k)) or np.any(k < 1):
        raise ExerciseWrong("`ratios` should be a 1-D array of ratios a/b ≥ 1, as the exercise "
                            "gives them.", mistake="ratios")
    value = require_array(max_stray, "max_stray", k.shape, hint)
    if np.any(value > np.pi):
        raise ExerciseWrong("`max_stray` looks like degrees (above π); give radians, and "
                            "use np.degrees only for printing.", mistake="degrees")
    # Closed form: tan ψn = k tan q and tan ψr = tan q / k, so tan(ψn − ψr) =
    # (k − 1/k) tan q / (1 + tan² q), largest at tan q = 1, where it is (k − 1/k) / 2.
    expected = np.arctan((k - 1.0 / k) / 2.0)
    if np.all(value <= expected + 1e-6) and np.any(value < expected - 1e-6) and np.all(
            value >= 0.5 * expected):
        raise ExerciseWrong("`max_stray` is a little short of the largest angle for some ratios:"
                            " the stray peaks between grid points of yours. Use the exercise's "
                            "grid, which contains q = ±π/4.", mistake="grid")
    require_close(value, expected, "max_stray", hint, atol=1e-6, rtol=0.0,
                  what="largest angle", labels=[f"a/b = {x:g}" for x in k], mistakes=[
                      Mistake("cosine", np.cos(expected), "`max_stray` holds cosines; take "
                              "the arccos to get the angles."),
                  ])
    passed("the radial axis of eq. (17) strays from the normal more and more as a/b grows; "
           "the two coincide only for a circle.")


def check_cap_spheres(half_widths, sphere_radii, centre_x, *, radii=(0.110, 0.0773, 0.0614)
                      ) -> None:
    """Exercise 4: least-squares spheres fitted to caps of the paper's ellipsoid.

    Parameters
    ----------
    half_widths : array_like, shape (m,)
        Angular half-widths (radians) of the caps about the +x tip, increasing.
    sphere_radii : array_like, shape (m,)
        The fitted sphere radius of each cap, metres.
    centre_x : array_like, shape (m,)
        The x coordinate of each fitted sphere's centre, metres, in the ellipsoid's frame.
    radii : (3,) floats
        The ellipsoid's semi-axes (a, b, c), metres, descending.
    """
    hint = ("a cap is the points whose direction from the centre is within the half-width "
            "of +x, mapped onto the ellipsoid; fit each cap on its own, in metres.")
    require_answer(half_widths, "half_widths")
    w = np.asarray(half_widths, dtype=float)
    if w.ndim != 1 or w.size < 2 or np.any(np.diff(w) <= 0) or np.any(w <= 0):
        raise ExerciseWrong("`half_widths` should be increasing positive angles in radians, as "
                            "the exercise gives them.", mistake="half-widths")
    r = require_array(sphere_radii, "sphere_radii", w.shape, hint)
    cx = require_array(centre_x, "centre_x", w.shape, hint)
    a, b, c = (float(x) for x in radii)
    if np.any(r > 5 * a) or np.any(np.abs(cx) > 5 * a):
        raise ExerciseWrong("`sphere_radii` and `centre_x` should be in metres; some are far "
                            "larger than the ellipsoid itself: centimetres or millimetres?",
                            mistake="units")
    # Principal radii of curvature at the +x tip: b²/a and c²/a. A sphere fitted to a small
    # cap there cannot be curved more than the most curved section or less than the flattest.
    if not c * c / a <= r[0] <= b * b / a:
        raise ExerciseWrong("the smallest cap's sphere should have a radius between the two "
                            "radii of curvature of the ellipsoid at its +x tip; yours does "
                            "not.", hint, mistake="curvature")
    if np.any(np.diff(r) <= 0):
        raise ExerciseWrong("the fitted radius should grow as the cap grows (the cap reaches "
                            "flatter parts of the ellipsoid); yours does not: are the radii "
                            "in the order of `half_widths`?", hint, mistake="order")
    if np.any(cx <= 0) or np.any(cx >= a):
        raise ExerciseWrong("each sphere's centre should lie on the hand's side of the "
                            "ellipsoid's centre (0 < x < a); some of yours do not: is the "
                            "sign of x right?", hint, mistake="side")
    passed("small caps give small spheres whose centres sit towards the hand, as Section 5 "
           "reports; the radius grows with the cap.")
