"""Self-checks for the exercises of the chapter on the capture (eq. 1, Section 3.1).

Each check recomputes the answer with :mod:`wristlib.capture` and :mod:`wristlib.synth`,
recognises the usual mistakes and names them in a hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib.capture import hand_in_forearm, to_forearm
from wristlib.synth import hand_path, simulate_capture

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


def _frame_mistakes(p, q1, q2, q3, name) -> list[Mistake]:
    """The common wrong versions of eq. (1), for ``p'`` named ``name``."""
    x = (q2 - q1) / np.linalg.norm(q2 - q1)
    n = np.cross(q2 - q1, q3 - q1)
    n /= np.linalg.norm(n)
    R = np.stack([x, n, np.cross(x, n)])
    right = R @ (p - q1)
    printed = np.stack([x, n, np.cross([1.0, 0.0, 0.0], n)])  # z' = x × n as printed
    return [
        Mistake("transposed", R.T @ (p - q1),
                f"`{name}` multiplies by the transpose: the frame's axes are the ROWS of the "
                "matrix of eq. (1), so that each coordinate is a dot product with one axis."),
        Mistake("origin", R @ p,
                f"`{name}` is measured from the laboratory's origin: eq. (1) subtracts q1 "
                "first, the origin of the forearm frame."),
        Mistake("handedness", np.stack([x, n, np.cross(n, x)]) @ (p - q1),
                f"`{name}` has its third coordinate with the wrong sign: z' = x' × y', in that "
                "order, makes the frame right-handed."),
        Mistake("printed form", printed @ (p - q1),
                f"`{name}` builds z' from the laboratory's x axis, as eq. (1) is printed "
                "(x̄ × n̄); the corrected axes use the forearm's x'."),
        Mistake("millimetres", 1000 * right,
                f"`{name}` is in millimetres; the markers are in metres, and so is p'."),
    ]


def check_forearm_point(p_local, markers=None) -> None:
    """Exercise 1: ``p_local`` must be ``p'`` of eq. (1) for the exercise's frame."""
    hint = ("check each of the three axes against eq. (1*): is it a unit vector, and is "
            "every cross product in the book's order?")
    answer = require_array(p_local, "p_local", (3,), hint)
    p, q1, q2, q3 = _markers(markers)
    expected = to_forearm(p, q1, q2, q3)
    mistakes = [*_frame_mistakes(p, q1, q2, q3, "p_local"),
                Mistake("other normal", expected * np.array([1, -1, -1]),
                        "`p_local` uses the other normal, (q3 − q1) × (q2 − q1); this book "
                        "takes y' along (q2 − q1) × (q3 − q1).",
                        "mind the order of the cross product.")]
    close = np.abs(np.linalg.norm(answer) - np.linalg.norm(p - q1)) <= 1e-9
    if not close and not any(_close(answer, m.value) for m in mistakes):
        raise ExerciseWrong("`p_local` is not as far from the origin as p is from q1, so the "
                            "matrix you used is not a rotation: are all three axes unit "
                            "vectors?", hint, mistake="not unit")
    require_close(answer, expected, "p_local", hint, atol=1e-9, rtol=0.0, what="point",
                  mistakes=mistakes)
    passed(f"p' is {1000 * np.linalg.norm(answer):.1f} mm from q1, as p is in the "
           "laboratory: eq. (1) only rotates about q1.")


def check_flipped_normal(p_flipped, markers=None) -> None:
    """Exercise 2: ``p_flipped`` is ``p'`` with the other normal, y' = -n̄ (z' = x' × y')."""
    hint = "with y' flipped, recompute z' = x' × y' so that the frame stays right-handed."
    answer = require_array(p_flipped, "p_flipped", (3,), hint)
    p, q1, q2, q3 = _markers(markers)
    ours = to_forearm(p, q1, q2, q3)
    expected = ours * np.array([1.0, -1.0, -1.0])
    require_close(answer, expected, "p_flipped", hint, atol=1e-9, rtol=0.0, what="point",
                  mistakes=[
                      Mistake("unchanged", ours, "`p_flipped` is the book's p', unchanged: "
                              "the normal has not been flipped."),
                      Mistake("handedness", ours * np.array([1.0, -1.0, 1.0]),
                              "`p_flipped` flips y' but keeps z': that frame is left-handed "
                              "(a mirror, not a rotation)."),
                      Mistake("wrong axis", ours * np.array([-1.0, -1.0, 1.0]),
                              "`p_flipped` flips x' with y': the exercise keeps x' along "
                              "q2 − q1 and flips the normal only."),
                      *_frame_mistakes(p, q1, q2, q3, "p_flipped")[:2],
                  ])
    passed("flipping the normal turns the frame half a turn about x': y' and z' both change "
           "sign, x' does not.")


def _rms_error(noise_m, seed, duration_s):
    capture, truth = simulate_capture(noise_m=noise_m, seed=seed, duration_s=duration_s)
    points, valid = hand_in_forearm(capture)
    error = points[valid] - hand_path(truth)[valid]
    return (float(np.sqrt(np.mean(np.sum(error**2, axis=1)))),
            float(np.sqrt(np.mean(error**2))),
            float(np.mean(np.linalg.norm(error, axis=1))))


#: The chapter prints the RMS error in millimetres to three significant digits.
RMS_DIGITS = 3


def check_noise_error(rms_error_m, *, noise_m, seed, duration_s) -> None:
    """Exercise 3: RMS distance (m) between ``p'`` and the true path for the given noise."""
    hint = ("the error of a frame is the 3-D distance between p' and the true point; the "
            "RMS is the root of the mean of its square, in metres.")
    value = require_number(rms_error_m, "rms_error_m", hint, "metres")
    expected, per_coordinate, mean_distance = _rms_error(noise_m, seed, duration_s)
    require_close(value, expected, "rms_error_m", hint, atol=0.0, rtol=1e-6,
                  digits=RMS_DIGITS, what="RMS error", mistakes=[
                      Mistake("millimetres", 1000 * expected,
                              "`rms_error_m` is in millimetres; give it in metres."),
                      Mistake("per coordinate", per_coordinate,
                              "`rms_error_m` is a per-coordinate RMS; the exercise asks for the "
                              "RMS of the 3-D distance."),
                      Mistake("mean", mean_distance,
                              "`rms_error_m` is the mean distance, not the root of the mean "
                              "squared distance."),
                      Mistake("noise", noise_m, "`rms_error_m` is the marker noise itself; "
                              "the exercise asks for the error it causes at the hand."),
                  ])
    passed(f"with {1000 * noise_m:g} mm of marker noise, p' is off by "
           f"{expected / noise_m:.1f} times as much: the forearm markers' noise is levered "
           "out to the hand.")


def check_dropout_frames(valid_frames, lost_fraction, *, dropout_fraction, seed,
                         duration_s) -> None:
    """Exercise 4: frames where p' exists, and the share of frames lost, for the drop-outs."""
    hint = "p' needs every marker of eq. (1) in a frame; hand_in_forearm knows which frames."
    count = require_answer(valid_frames, "valid_frames")
    share = require_answer(lost_fraction, "lost_fraction")
    capture, _ = simulate_capture(dropout_fraction=dropout_fraction, seed=seed,
                                  duration_s=duration_s)
    _, valid = hand_in_forearm(capture)
    expected = int(valid.sum())
    n = capture.n_frames
    try:
        count = int(count)
        share = float(share)
    except (TypeError, ValueError):
        raise ExerciseWrong("`valid_frames` must be a whole number of frames and "
                            "`lost_fraction` a number between 0 and 1.", mistake="type"
                            ) from None
    if count == n - expected and count != expected:
        raise ExerciseWrong("`valid_frames` counts the frames that are lost, not those where "
                            "p' is defined.", mistake="complement")
    if count == n - round(dropout_fraction * n) and count != expected:
        raise ExerciseWrong("`valid_frames` counts the frames of one marker only; p' needs "
                            "all four.", hint, mistake="one marker")
    if count != expected:
        side = "too many" if count > expected else "too few"
        raise ExerciseWrong(f"`valid_frames` counts {side} frames.", hint)
    lost = 1 - expected / n
    require_close(share, lost, "lost_fraction", atol=1e-9, rtol=0.0, digits=3,
                  what="share of lost frames", mistakes=[
                      Mistake("percentage", 100 * lost, "`lost_fraction` is a percentage; "
                              "give it as a fraction (0–1)."),
                      Mistake("complement", 1 - lost, "`lost_fraction` is the share of the "
                              "frames that are kept, not of those lost."),
                      Mistake("independent", 1 - (1 - dropout_fraction) ** 4,
                              "`lost_fraction` is what four independent markers would lose, "
                              "the prediction; the exercise asks for the share lost in this "
                              "capture."),
                  ], hint="it is the share of all frames that are not valid.")
    independent = 1 - (1 - dropout_fraction) ** 4
    passed(f"{lost:.1%} of the frames are lost although each marker misses only "
           f"{dropout_fraction:.0%}; four independent markers would lose {independent:.1%}.")
