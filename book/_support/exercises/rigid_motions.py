"""Self-checks for the exercises of the chapter on rigid motions (eqs. 8–12).

Each check recomputes the answer with :mod:`wristlib.lie`, recognises the usual mistakes and
names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import lie

from .feedback import ExerciseWrong, passed, require_answer, require_array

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
    hint = ("apply eq. (12) with θ = ‖ω‖: divide ω̂ by ‖ω‖ and ω̂² by ‖ω‖² before "
            "multiplying by sin θ and 1 - cos θ.")
    R = require_array(rotation, "rotation", (3, 3), hint)
    w = np.asarray(omega, dtype=float)
    expected = lie.exp_so3(w)
    if _close(R, expected):
        passed(f"that is Rodrigues' formula for a turn of {np.linalg.norm(w):.4g} rad; the "
               "matrix is orthonormal with det +1.")
        return
    theta = np.linalg.norm(w)
    W = lie.hat(w)
    if _close(R, expected.T):
        raise ExerciseWrong("`rotation` turns the wrong way: it is the inverse (the transpose) "
                            "of the right answer. Hint: check the signs in your ω̂ against "
                            "eq. (11); ω̂ v must equal ω × v.")
    if _close(R, np.eye(3) + W * np.sin(theta) + W @ W * (1 - np.cos(theta))):
        raise ExerciseWrong("`rotation` uses ω̂ itself where eq. (12) needs the unit axis "
                            "ω̂/‖ω‖; with ‖ω‖ ≠ 1 that is not a rotation. Hint: " + hint)
    gram = float(np.max(np.abs(R.T @ R - np.eye(3))))
    if gram > 1e-6:
        raise ExerciseWrong(f"`rotation` is not orthonormal (max |RᵀR - I| = {gram:.2g}), so "
                            f"it cannot be a rotation. Hint: {hint}")
    raise ExerciseWrong("`rotation` is a rotation, but not the one of this ω: its axis or "
                        "angle differ. Hint: the axis is ω/‖ω‖ and the angle is ‖ω‖ in "
                        "radians.")


def check_hand_pose(hand_pose, fingertip_world, *, forearm_pose, joint_pose,
                    fingertip_in_hand) -> None:
    """Exercise 2: ``hand_pose`` is ``T_i = T_{i-1} G_i`` (eq. 8) and the fingertip follows."""
    hint = ("eq. (8) multiplies the parent's pose on the left of the joint's; a point in "
            "hand coordinates needs a 1 appended before a 4x4 matrix can move it (eq. 9).")
    T = require_array(hand_pose, "hand_pose", (4, 4), hint)
    x = require_array(fingertip_world, "fingertip_world", (3,), hint)
    T0 = np.asarray(forearm_pose, dtype=float)
    G = np.asarray(joint_pose, dtype=float)
    expected = T0 @ G
    if not _close(T, expected):
        if _close(T, G @ T0):
            raise ExerciseWrong("`hand_pose` has the two poses in the wrong order. Hint: the "
                                "joint's pose is expressed in the forearm's frame, so it acts "
                                "first on hand points; " + hint)
        if _close(T, T0 @ lie.inv_se3(G)) or _close(T, lie.inv_se3(T0) @ G):
            raise ExerciseWrong("`hand_pose` uses an inverse that eq. (8) does not have. "
                                "Hint: " + hint)
        if np.max(np.abs(T[3] - [0, 0, 0, 1])) > 1e-9:
            raise ExerciseWrong("`hand_pose` does not end with the row [0, 0, 0, 1] of an "
                                "SE(3) matrix (eq. 9). Hint: " + hint)
        raise ExerciseWrong("`hand_pose` is not the composition of the two given poses. "
                            "Hint: " + hint)
    p = np.asarray(fingertip_in_hand, dtype=float)
    target = (expected @ np.append(p, 1.0))[:3]
    if not _close(x, target):
        if _close(x, expected[:3, :3] @ p):
            raise ExerciseWrong("`fingertip_world` is rotated but not translated. Hint: use "
                                "homogeneous coordinates, [x, y, z, 1], so that the p of "
                                "eq. (9) is added.")
        raise ExerciseWrong("`hand_pose` is right but `fingertip_world` is not where that pose "
                            "puts the fingertip. Hint: " + hint)
    passed("the hand pose is T_forearm G_wrist, and the fingertip moved with it.")


#: Beyond this many terms the exercise's loop gives up: at large angles rounding in the big
#: middle terms of eq. (10) keeps the partial sums from ever reaching a tight tolerance.
MAX_TERMS = 200


def _series_error(angle: float, axis, n: int) -> float:
    w = np.asarray(axis, dtype=float)
    w = w / np.linalg.norm(w) * angle
    return float(np.max(np.abs(lie.exp_so3_series(w, n) - lie.exp_so3(w))))


def _smallest_terms(angle: float, tolerance: float, axis) -> int | None:
    for n in range(1, MAX_TERMS + 1):
        if _series_error(angle, axis, n) <= tolerance:
            return n
    return None


def check_series_terms(terms_needed, angle: float = 3.0, tolerance: float = 1e-6,
                       axis=(0.0, 0.0, 1.0)) -> None:
    """Exercise 3: the fewest terms of eq. (10) within ``tolerance`` of eq. (12)."""
    hint = ("count terms as exp_so3_series does: terms=1 is I alone; compare with exp_so3 "
            "by the largest absolute entry of the difference and stop at the first count "
            "within the tolerance.")
    n = require_answer(terms_needed, "terms_needed", hint)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ExerciseWrong(f"`terms_needed` should be a whole number of terms, at least 1; "
                            f"got {n!r}. Hint: {hint}")
    right = _smallest_terms(float(angle), float(tolerance), axis)
    if right is None:
        best = min(_series_error(float(angle), axis, k) for k in range(1, MAX_TERMS + 1))
        raise ExerciseWrong(f"at {angle} rad no number of terms up to {MAX_TERMS} gets within "
                            f"{tolerance:g}: the closest the series comes in floating point is "
                            f"{best:.2g}. Explain why, then pick a smaller angle or a looser "
                            f"tolerance to answer the question.")
    if n < right:
        err = _series_error(float(angle), axis, int(n))
        raise ExerciseWrong(f"with {n} terms the series is still {err:.2g} away from "
                            f"Rodrigues' formula at {angle} rad, more than {tolerance:g}. "
                            f"Hint: {hint}")
    if n > right:
        raise ExerciseWrong(f"{n} terms are enough at {angle} rad, but fewer also are: the "
                            f"question asks for the smallest number. Hint: {hint}")
    passed(f"{n} terms of eq. (10) reach {tolerance:g} at {angle} rad. Try another angle.")


def check_half_turn_axis(axis, rotation) -> None:
    """Exercise 4: the unit axis of a half turn (the case where the skew part vanishes)."""
    hint = ("at θ = π, eq. (12) gives R = I + 2 â², so R + I = 2 a aᵀ: every column of R + I "
            "is a multiple of the axis; take the one with the largest norm and normalise it.")
    a = require_array(axis, "axis", (3,), hint)
    R = np.asarray(rotation, dtype=float)
    n = float(np.linalg.norm(a))
    if abs(n - 1.0) > 1e-9:
        raise ExerciseWrong(f"`axis` should be a unit vector; its length is {n:.6g}. "
                            f"Hint: {hint}")
    # either sign is right: a half turn about a is also a half turn about -a
    if not _close(lie.exp_so3(a * np.pi), R, atol=1e-8):
        raise ExerciseWrong("a half turn about `axis` does not give the rotation. Hint: "
                            + hint)
    passed("a half turn about that axis is the given rotation (and so is one about -axis).")
