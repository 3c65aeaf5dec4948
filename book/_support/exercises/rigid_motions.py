"""Self-checks for the exercises of the chapter on rigid motions (eqs. 8–12).

Each check recomputes the answer with :mod:`wristlib.lie`, recognises the usual mistakes and
names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie
from wristlib.errors import WristlibError

from .feedback import (
    ExerciseWrong,
    Mistake,
    passed,
    require_answer,
    require_array,
    require_close,
)

__all__ = [
    "check_rodrigues",
    "check_hand_pose",
    "check_series_terms",
    "check_half_turn_axis",
]

#: The rotation vector of exercise 1: deliberately not a unit vector.
RODRIGUES_OMEGA = (0.3, -0.4, 1.2)


def _close(a: np.ndarray, b: np.ndarray, atol: float = 1e-9) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=0))


def check_rodrigues(rotation, omega=RODRIGUES_OMEGA) -> None:
    """Exercise 1: ``rotation`` must be ``e^{ω̂}`` of eq. (12) for the given ``omega``."""
    hint = ("eq. (12) is written for a unit axis and an angle θ: with ‖ω‖ ≠ 1, which are "
            "they here?")
    w = np.asarray(omega, dtype=float)
    theta = np.linalg.norm(w)
    W = lie.hat(w)
    expected = lie.exp_so3(w)
    mistakes = [
        Mistake("transposed", expected.T,
                "`rotation` turns the wrong way: it is the transpose (the inverse) of the "
                "rotation by ω.", "ω̂ v must equal ω × v (eq. 11): check the signs of your ω̂."),
        Mistake("not unit", np.eye(3) + W * np.sin(theta) + W @ W * (1 - np.cos(theta)),
                "`rotation` uses ω̂ itself where eq. (12) needs the unit axis's hat; with "
                "‖ω‖ ≠ 1 that is not a rotation."),
        Mistake("degrees", lie.exp_so3(w / theta * np.radians(theta)),
                "`rotation` turns by ‖ω‖ degrees: the angle ‖ω‖ is in radians, as NumPy's sin "
                "and cos expect."),
        Mistake("swapped", np.eye(3) + W / theta * (1 - np.cos(theta))
                + W @ W / theta**2 * np.sin(theta),
                "`rotation` has sin θ and 1 − cos θ swapped: sin θ multiplies the unit axis's "
                "hat, 1 − cos θ its square."),
    ]
    R = require_array(rotation, "rotation", (3, 3), hint)
    gram = float(np.max(np.abs(R.T @ R - np.eye(3))))
    if gram > 1e-6 and not any(_close(R, m.value) for m in mistakes):
        raise ExerciseWrong("`rotation` is not orthonormal (RᵀR is not I), so it cannot be a "
                            "rotation.", hint, mistake="not orthonormal")
    require_close(R, expected, "rotation", hint, atol=1e-9, rtol=0.0, what="rotation",
                  mistakes=mistakes)
    passed(f"that is Rodrigues' formula for a turn of {theta:.4g} rad; the matrix is "
           "orthonormal with det +1.")


def check_hand_pose(hand_pose, fingertip_world, *, forearm_pose, joint_pose,
                    fingertip_in_hand) -> None:
    """Exercise 2: ``hand_pose`` is ``T_i = T_{i-1} G_i`` (eq. 8) and the fingertip follows."""
    hint = ("the joint's pose is expressed in the forearm's frame (eq. 8); a point needs "
            "homogeneous coordinates before a 4×4 matrix can move it (eq. 9).")
    T0 = np.asarray(forearm_pose, dtype=float)
    G = np.asarray(joint_pose, dtype=float)
    expected = T0 @ G
    require_close(hand_pose, expected, "hand_pose", hint, atol=1e-9, rtol=0.0, what="pose",
                  mistakes=[
                      Mistake("order", G @ T0,
                              "`hand_pose` has the two poses in the wrong order: the joint's "
                              "pose acts first on hand points, in the forearm's frame."),
                      Mistake("inverse", T0 @ lie.inv_se3(G),
                              "`hand_pose` uses the inverse of the joint's pose, which eq. (8) "
                              "does not have."),
                      Mistake("inverse", lie.inv_se3(T0) @ G,
                              "`hand_pose` uses the inverse of the forearm's pose, which eq. (8) "
                              "does not have."),
                      Mistake("transposed", expected.T,
                              "`hand_pose` is transposed: the translation belongs in the last "
                              "column, and the last row is [0, 0, 0, 1] (eq. 9)."),
                  ])
    p = np.asarray(fingertip_in_hand, dtype=float)
    target = (expected @ np.append(p, 1.0))[:3]
    require_close(fingertip_world, target, "fingertip_world", hint, atol=1e-9, rtol=0.0,
                  what="point", mistakes=[
                      Mistake("not translated", expected[:3, :3] @ p,
                              "`fingertip_world` is rotated but not translated: with a 0 "
                              "appended (or the 3×3 block alone) the p of eq. (9) is not "
                              "added.", "append a 1, not a 0."),
                      Mistake("order", ((G @ T0) @ np.append(p, 1.0))[:3],
                              "`fingertip_world` is moved by the poses in the wrong order."),
                      Mistake("wrong pose", (G @ np.append(p, 1.0))[:3],
                              "`fingertip_world` is moved by the joint's pose alone: that is "
                              "the fingertip in the forearm's frame, not the lab's."),
                  ])
    passed("the hand pose is T_forearm G_wrist, and the fingertip moved with it.")


#: Beyond this many terms the exercise's loop gives up: at large angles rounding in the big
#: middle terms of eq. (10) keeps the partial sums from ever reaching a tight tolerance.
MAX_TERMS = 200


def _series_error(angle: float, axis, n: int) -> float:
    w = np.asarray(axis, dtype=float)
    w = w / np.linalg.norm(w) * angle
    try:
        return float(np.max(np.abs(lie.exp_so3_series(w, n) - lie.exp_so3(w))))
    except WristlibError:  # refused: rounding in the sum would exceed its entries' tolerance
        return np.inf


def _smallest_terms(angle: float, tolerance: float, axis) -> int | None:
    for n in range(1, MAX_TERMS + 1):
        if _series_error(angle, axis, n) <= tolerance:
            return n
    return None


def check_series_terms(terms_needed, angle: float = 3.0, tolerance: float = 1e-6,
                       axis=(0.0, 0.0, 1.0)) -> None:
    """Exercise 3: the fewest terms of eq. (10) within ``tolerance`` of eq. (12)."""
    hint = ("count terms as exp_so3_series does (terms=1 is I alone) and stop at the first "
            "count within the tolerance.")
    n = require_answer(terms_needed, "terms_needed")
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ExerciseWrong(f"`terms_needed` should be a whole number of terms, at least 1; "
                            f"got {n!r}.", hint, mistake="type")
    right = _smallest_terms(float(angle), float(tolerance), axis)
    if right is None:
        errors = [_series_error(float(angle), axis, k) for k in range(1, MAX_TERMS + 1)]
        best = min(errors)
        # exp_so3_series refuses a sum once the rounding of its terms could spoil it
        refused = (f" from {errors.index(np.inf) + 1} terms on exp_so3_series refuses the sum, "
                   f"because the rounding of its terms (up to ε e^θ) could exceed 1e-6 of the "
                   f"result; the closest sum it returns is {best:.2g} from the exact rotation"
                   if np.inf in errors else
                   f" the closest the series comes in floating point is {best:.2g}")
        raise ExerciseWrong(f"at {angle} rad no number of terms up to {MAX_TERMS} gets within "
                            f"{tolerance:g}:{refused}. Explain why, then pick a smaller angle "
                            f"or a looser tolerance to answer the question.",
                            mistake="unreachable")
    if n == right - 1:
        raise ExerciseWrong(f"`terms_needed` is one short: with {n} terms the series is not "
                            f"yet within {tolerance:g}. Are you counting the powers of ω̂ "
                            "(from 0) rather than the terms (I is the first)?",
                            mistake="off by one")
    if n == right + 1:
        raise ExerciseWrong(f"`terms_needed` is one too many: {n - 1} terms already reach "
                            f"{tolerance:g}. Does your loop add a term after the test "
                            "succeeds?", mistake="off by one")
    if n < right:
        raise ExerciseWrong(f"`terms_needed` is too small: with {n} terms the series is not "
                            f"yet within {tolerance:g} of Rodrigues' formula at {angle} rad.",
                            hint)
    if n > right:
        raise ExerciseWrong(f"{n} terms are enough at {angle} rad, but fewer also are: the "
                            f"question asks for the smallest number.", hint)
    passed(f"{n} terms of eq. (10) reach {tolerance:g} at {angle} rad. Try another angle.")


def check_half_turn_axis(axis, rotation) -> None:
    """Exercise 4: the unit axis of a half turn (the case where the skew part vanishes)."""
    hint = ("at θ = π, eq. (12) makes R + I a multiple of a aᵀ: what do its columns have in "
            "common?")
    a = require_array(axis, "axis", (3,), hint)
    R = np.asarray(rotation, dtype=float)
    n = float(np.linalg.norm(a))
    if n < 1e-9:
        raise ExerciseWrong("`axis` is zero: at a half turn the skew part R − Rᵀ vanishes, so "
                            "the usual formula for the axis gives nothing.", hint,
                            mistake="skew part")
    if abs(n - 1.0) > 1e-9:
        raise ExerciseWrong("`axis` should be a unit vector; it is not normalised.", hint,
                            mistake="not unit")
    # either sign is right: a half turn about a is also a half turn about -a
    if _close(lie.exp_so3(a * np.pi), R, atol=1e-8):
        passed("a half turn about that axis is the given rotation (and so is one about -axis).")
        return
    if any(_close(np.abs(a), np.abs(R[:, j])) for j in range(3)):
        raise ExerciseWrong("`axis` is a column of R itself; it is R + I whose columns lie "
                            "along the axis.", hint, mistake="column of R")
    raise ExerciseWrong("a half turn about `axis` does not give the rotation.", hint)
