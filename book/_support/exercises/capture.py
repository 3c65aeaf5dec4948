"""Self-checks for the exercises of the chapter on the capture (eq. 1, Section 3.1).

Each check recomputes the answer with :mod:`wristlib.capture` and :mod:`wristlib.synth`,
recognises the usual mistakes and names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib.capture import hand_in_forearm, to_forearm
from wristlib.synth import hand_path, simulate_capture

from .feedback import ExerciseWrong, passed, require_answer, require_array, require_number

__all__ = [
    "EXERCISE_MARKERS",
    "check_forearm_point",
    "check_flipped_normal",
    "check_noise_error",
    "check_dropout_frames",
]

#: One frame of the four markers for exercises 1 and 2, metres (laboratory coordinates).
EXERCISE_MARKERS = {
    "q1": (0.412, 0.118, 0.951),
    "q2": (0.505, 0.150, 0.940),
    "q3": (0.449, 0.081, 0.917),
    "p": (0.648, 0.204, 0.906),
}


def _close(a: np.ndarray, b: np.ndarray, atol: float = 1e-9) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=0))


def _markers(markers):
    markers = EXERCISE_MARKERS if markers is None else markers
    return [np.asarray(markers[m], dtype=float) for m in ("p", "q1", "q2", "q3")]


def _frame_mistakes(answer, p, q1, q2, q3, name, hint):
    """Raise ExerciseWrong for the common wrong versions of eq. (1)."""
    x = (q2 - q1) / np.linalg.norm(q2 - q1)
    n = np.cross(q2 - q1, q3 - q1)
    n /= np.linalg.norm(n)
    z = np.cross(x, n)
    R = np.stack([x, n, z])
    if _close(answer, R.T @ (p - q1)):
        raise ExerciseWrong(f"`{name}` multiplies by the transpose: the frame axes must be the "
                            "ROWS of the matrix in eq. (1), so that each coordinate is a dot "
                            "product with one axis.")
    if _close(answer, R @ p):
        raise ExerciseWrong(f"`{name}` is measured from the laboratory origin: eq. (1) "
                            "subtracts q1 first, because q1 is the origin of the forearm frame.")
    if _close(answer, np.stack([x, n, np.cross(n, x)]) @ (p - q1)):
        raise ExerciseWrong(f"`{name}` has its third coordinate with the wrong sign: z' = x' × "
                            "y', in that order, makes the frame right-handed. Hint: " + hint)


def check_forearm_point(p_local, markers=None) -> None:
    """Exercise 1: ``p_local`` must be ``p'`` of eq. (1) for the exercise's frame."""
    hint = ("x' = (q2 - q1)/|q2 - q1|, y' the unit normal along (q2 - q1) × (q3 - q1), "
            "z' = x' × y'; stack them as rows and apply them to p - q1.")
    answer = require_array(p_local, "p_local", (3,), hint)
    p, q1, q2, q3 = _markers(markers)
    expected = to_forearm(p, q1, q2, q3)
    if _close(answer, expected):
        passed(f"p' is {1000 * np.linalg.norm(answer):.1f} mm from q1, as p is in the "
               "laboratory: eq. (1) only rotates about q1.")
        return
    _frame_mistakes(answer, p, q1, q2, q3, "p_local", hint)
    if _close(answer * np.array([1, -1, -1]), expected):
        raise ExerciseWrong("`p_local` uses the other normal, (q3 - q1) × (q2 - q1). This book "
                            "takes y' along (q2 - q1) × (q3 - q1). Hint: mind the order of the "
                            "cross product.")
    if abs(np.linalg.norm(answer) - np.linalg.norm(p - q1)) > 1e-9:
        raise ExerciseWrong("`p_local` is not at the same distance from the origin as p is from "
                            "q1, so the matrix you used is not a rotation. Hint: normalise each "
                            "axis. " + hint)
    raise ExerciseWrong("`p_local` is at the right distance from q1 but in the wrong direction. "
                        "Hint: " + hint)


def check_flipped_normal(p_flipped, markers=None) -> None:
    """Exercise 2: ``p_flipped`` is ``p'`` with the other normal, y' = -n̄ (z' = x' × y')."""
    hint = ("take y' = -(unit normal), keep x', and recompute z' = x' × y' so the frame stays "
            "right-handed.")
    answer = require_array(p_flipped, "p_flipped", (3,), hint)
    p, q1, q2, q3 = _markers(markers)
    ours = to_forearm(p, q1, q2, q3)
    expected = ours * np.array([1.0, -1.0, -1.0])
    if _close(answer, expected):
        passed("flipping the normal turns the frame half a turn about x': y' and z' both change "
               "sign, x' does not.")
        return
    if _close(answer, ours):
        raise ExerciseWrong("`p_flipped` is the book's p', unchanged. Hint: " + hint)
    if _close(answer, ours * np.array([1.0, -1.0, 1.0])):
        raise ExerciseWrong("`p_flipped` flips y' but keeps z': that frame is left-handed (a "
                            "mirror, not a rotation). Hint: " + hint)
    raise ExerciseWrong("`p_flipped` is not p' in the frame with the other normal. Hint: " + hint)


def _rms_error(noise_m, seed, duration_s):
    capture, truth = simulate_capture(noise_m=noise_m, seed=seed, duration_s=duration_s)
    points, valid = hand_in_forearm(capture)
    error = np.linalg.norm(points[valid] - hand_path(truth)[valid], axis=1)
    return float(np.sqrt(np.mean(error**2)))


def check_noise_error(rms_error_m, *, noise_m, seed, duration_s) -> None:
    """Exercise 3: RMS distance (m) between ``p'`` and the true path for the given noise."""
    hint = ("simulate with these noise_m, seed and duration_s, take hand_in_forearm, subtract "
            "hand_path(truth), and take the root of the mean squared DISTANCE (metres).")
    value = require_number(rms_error_m, "rms_error_m", hint, "metres")
    expected = _rms_error(noise_m, seed, duration_s)
    if np.isclose(value, expected, rtol=1e-6, atol=0):
        passed(f"with {1000 * noise_m:g} mm of marker noise, p' is off by "
               f"{expected / noise_m:.1f} times as much: the forearm markers' noise is levered "
               "out to the hand.")
        return
    if np.isclose(value * 1000, expected, rtol=1e-6) or np.isclose(value / 1000, expected,
                                                                    rtol=1e-6):
        raise ExerciseWrong("`rms_error_m` is off by a factor of 1000: give it in metres.")
    if np.isclose(value, expected / np.sqrt(3), rtol=0.05):
        raise ExerciseWrong("`rms_error_m` looks like a per-coordinate RMS; the exercise asks "
                            "for the RMS of the 3-D distance. Hint: " + hint)
    raise ExerciseWrong(f"`rms_error_m` is not the RMS error of this simulation "
                        f"(it is off by {abs(value / expected - 1):.0%}). Hint: {hint}")


def check_dropout_frames(valid_frames, lost_fraction, *, dropout_fraction, seed,
                         duration_s) -> None:
    """Exercise 4: frames where p' exists, and the share of frames lost, for the drop-outs."""
    hint = ("a frame is usable only if all four markers are there; hand_in_forearm returns "
            "the mask of those frames.")
    count = require_answer(valid_frames, "valid_frames", hint)
    share = require_answer(lost_fraction, "lost_fraction", hint)
    capture, _ = simulate_capture(dropout_fraction=dropout_fraction, seed=seed,
                                  duration_s=duration_s)
    _, valid = hand_in_forearm(capture)
    expected = int(valid.sum())
    try:
        count = int(count)
        share = float(share)
    except (TypeError, ValueError):
        raise ExerciseWrong("`valid_frames` must be a whole number of frames and "
                            "`lost_fraction` a number between 0 and 1.") from None
    if count != expected:
        if count == capture.n_frames - round(dropout_fraction * capture.n_frames):
            raise ExerciseWrong("`valid_frames` counts the frames of one marker only; p' needs "
                                "all four. Hint: " + hint)
        side = "too many" if count > expected else "too few"
        raise ExerciseWrong(f"`valid_frames` counts {side} frames. Hint: {hint}")
    lost = 1 - expected / capture.n_frames
    if not np.isclose(share, lost, atol=1e-9):
        if np.isclose(share, lost * 100, atol=1e-6):
            raise ExerciseWrong("`lost_fraction` is a percentage; give it as a fraction (0-1).")
        raise ExerciseWrong("`lost_fraction` does not follow from `valid_frames`: it is the "
                            "share of all frames that are not valid.")
    independent = 1 - (1 - dropout_fraction) ** 4
    passed(f"{lost:.1%} of the frames are lost although each marker misses only "
           f"{dropout_fraction:.0%}; four independent markers would lose {independent:.1%}.")
