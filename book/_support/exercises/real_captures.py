"""Self-checks for the exercises of the chapter on real captures (eq. 1, the marker sets, what a
partial cap determines).

Each check recomputes the answer with :mod:`wristlib.capture`, :mod:`wristlib.markersets`,
:mod:`wristlib.identifiability` and :mod:`wristlib.synth`, names the usual mistakes in a hint,
and never prints the expected value. None needs the real captures, so the exercises run on a
fresh clone too.
"""

from __future__ import annotations

import warnings

import numpy as np

from wristlib.capture import Capture, hand_in_forearm, to_forearm
from wristlib.errors import WristlibWarning
from wristlib.identifiability import diagnose
from wristlib.markersets import forearm_rigidity
from wristlib.synth import simulate_capture

from .capture import EXERCISE_MARKERS
from .feedback import ExerciseWrong, passed, require_array, require_number

__all__ = [
    "left_arm_markers",
    "swaying_capture",
    "check_mirrored_point",
    "check_rigidity_spread",
    "check_normal_z",
]


def left_arm_markers() -> dict:
    """The capture chapter's frame of four markers, reflected (x -> -x): a left arm's."""
    return {name: np.array(xyz) * np.array([-1.0, 1.0, 1.0])
            for name, xyz in EXERCISE_MARKERS.items()}


def check_mirrored_point(p_mirrored) -> None:
    """Exercise 1: the left arm's ``p'`` of eq. (1), mirrored so that it means a right arm's."""
    hint = ("apply eq. (1) to the left arm's markers (to_forearm), then negate the y' "
            "coordinate only: that is the reflection that maps a left arm onto a right one.")
    answer = require_array(p_mirrored, "p_mirrored", (3,), hint)
    left = left_arm_markers()
    raw = to_forearm(left["p"], left["q1"], left["q2"], left["q3"])
    right = to_forearm(*(np.array(EXERCISE_MARKERS[n]) for n in ("p", "q1", "q2", "q3")))
    if np.allclose(answer, right, atol=1e-9):
        passed("mirrored, the left arm's hand has exactly the right arm's coordinates: +y' is "
               "the same anatomical direction on both sides.")
        return
    if np.allclose(answer, raw, atol=1e-9):
        raise ExerciseWrong("`p_mirrored` is eq. (1) on the left arm without the mirror: its "
                            "y' points the other way anatomically. Hint: " + hint)
    if np.allclose(answer, raw * np.array([1.0, -1.0, -1.0]), atol=1e-9):
        raise ExerciseWrong("`p_mirrored` negates y' and z': that is a half turn about x', a "
                            "rotation, not a mirror. Hint: " + hint)
    raise ExerciseWrong("`p_mirrored` is not the mirrored p' of the left arm. Hint: " + hint)


def swaying_capture(amplitude_m: float, seed: int) -> Capture:
    """A simulated capture whose q1 sways along the forearm by ``amplitude_m`` (1 Hz)."""
    capture, _ = simulate_capture(duration_s=20.0, seed=seed)
    markers = dict(capture.markers)
    sway = amplitude_m * np.sin(2 * np.pi * capture.time)[:, None]
    direction = np.nanmean(markers["q2"] - markers["q1"], axis=0)
    markers["q1"] = markers["q1"] + sway * direction / np.linalg.norm(direction)
    return Capture(capture.time, markers, capture.rate_hz)


def check_rigidity_spread(spread_mm, *, amplitude_m, seed) -> None:
    """Exercise 2: the 5-95 % range of the distance q1-q2, in millimetres."""
    hint = ("take the distance |q1 - q2| in every frame, then the 95th minus the 5th "
            "percentile (np.percentile), and give it in millimetres.")
    value = require_number(spread_mm, "spread_mm", hint, "mm")
    capture = swaying_capture(amplitude_m, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)
        spreads = forearm_rigidity(capture, ("q1", "q2", "q3"))
    expected = 1000 * spreads[("q1", "q2")]
    if np.isclose(value, expected, rtol=1e-6):
        passed(f"q1 and q2 change their distance by {expected:.1f} mm, more than the 10 mm "
               "two skin markers would: wristlib warns before any fit.")
        return
    if np.isclose(value * 1000, expected, rtol=1e-6):
        raise ExerciseWrong("`spread_mm` is off by a factor of 1000: give it in millimetres.")
    distance = np.linalg.norm(capture.marker("q1") - capture.marker("q2"), axis=1)
    if np.isclose(value, 1000 * np.ptp(distance[np.isfinite(distance)]), rtol=1e-6):
        raise ExerciseWrong("`spread_mm` is the full range (max - min); the exercise asks for "
                            "the 5-95 % range, which a few bad frames cannot inflate.")
    raise ExerciseWrong(f"`spread_mm` is not the 5-95 % range of |q1 - q2|. Hint: {hint}")


def _patch_points(flexion_deg, deviation_deg, seed):
    capture, _ = simulate_capture(
        duration_s=20.0, seed=seed,
        flexion_range_rad=(-np.radians(flexion_deg) / 2, np.radians(flexion_deg) / 2),
        deviation_range_rad=(-np.radians(deviation_deg) / 2, np.radians(deviation_deg) / 2))
    points, valid = hand_in_forearm(capture)
    return points[valid]


def check_normal_z(z_normal, *, flexion_deg, deviation_deg, seed) -> None:
    """Exercise 3: the curvature z-score along the patch normal for the narrowed motion."""
    hint = ("simulate with the given flexion and deviation ranges (radians, centred on 0), take "
            "hand_in_forearm's valid points, and read diagnose(points).curvature_z[2].")
    value = require_number(z_normal, "z_normal", hint)
    report = diagnose(_patch_points(flexion_deg, deviation_deg, seed))
    expected = float(report.curvature_z[2])
    if np.isclose(value, expected, rtol=1e-6):
        verdict = ("cannot" if expected < 2 else "can")
        passed(f"with {flexion_deg:g} x {deviation_deg:g} degrees of motion the data {verdict} "
               "tell the radius along the normal from an infinite one.")
        return
    if any(np.isclose(value, z, rtol=1e-6) for z in report.curvature_z[:2]):
        raise ExerciseWrong("`z_normal` is a tangent direction's z; the normal is the third "
                            "column of the frame. Hint: " + hint)
    raise ExerciseWrong(f"`z_normal` is not the normal's z of this simulation. Hint: {hint}")
