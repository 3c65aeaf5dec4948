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
from .feedback import Mistake, passed, require_close, require_number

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
    hint = ("a mirror changes the sign of one coordinate only: which axis of the forearm "
            "frame points the other way anatomically on a left arm?")
    left = left_arm_markers()
    raw = to_forearm(left["p"], left["q1"], left["q2"], left["q3"])
    right = to_forearm(*(np.array(EXERCISE_MARKERS[n]) for n in ("p", "q1", "q2", "q3")))
    require_close(p_mirrored, right, "p_mirrored", hint, atol=1e-9, rtol=0.0, what="point",
                  mistakes=[
                      Mistake("not mirrored", raw, "`p_mirrored` is eq. (1) on the left arm "
                              "without the mirror: its y' points the other way "
                              "anatomically."),
                      Mistake("rotation", raw * np.array([1.0, -1.0, -1.0]), "`p_mirrored` "
                              "negates y' and z': that is a half turn about x', a rotation, "
                              "not a mirror."),
                      Mistake("wrong axis", raw * np.array([-1.0, 1.0, 1.0]), "`p_mirrored` "
                              "negates x', the laboratory's mirrored axis; in the forearm "
                              "frame it is y' that the reflection turns round."),
                      Mistake("millimetres", 1000 * right, "`p_mirrored` is in millimetres; "
                              "the markers are in metres, and so is p'."),
                  ])
    passed("mirrored, the left arm's hand has exactly the right arm's coordinates: +y' is "
           "the same anatomical direction on both sides.")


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
    hint = ("the distance |q1 − q2| of every frame where both are seen; the range between "
            "its 5th and 95th percentiles, in millimetres.")
    value = require_number(spread_mm, "spread_mm", hint, "mm")
    capture = swaying_capture(amplitude_m, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)
        spreads = forearm_rigidity(capture, ("q1", "q2", "q3"))
    expected = 1000 * spreads[("q1", "q2")]
    distance = np.linalg.norm(capture.marker("q1") - capture.marker("q2"), axis=1)
    distance = distance[np.isfinite(distance)]
    require_close(value, expected, "spread_mm", hint, atol=0.0, rtol=1e-6, digits=3,
                  what="5–95 % range", mistakes=[
                      Mistake("metres", expected / 1000, "`spread_mm` is in metres; give it "
                              "in millimetres."),
                      Mistake("full range", 1000 * np.ptp(distance), "`spread_mm` is the "
                              "full range (max − min); the exercise asks for the 5–95 % "
                              "range, which a few bad frames cannot inflate."),
                      Mistake("amplitude", 1000 * amplitude_m, "`spread_mm` is the sway's "
                              "amplitude, the input; the exercise asks what the capture "
                              "shows."),
                      Mistake("standard deviation", 1000 * np.std(distance), "`spread_mm` is "
                              "the standard deviation; the exercise asks for the 5–95 % "
                              "range."),
                  ])
    passed(f"q1 and q2 change their distance by {expected:.1f} mm, more than the 10 mm "
           "two skin markers would: wristlib warns before any fit.")


def _patch_points(flexion_deg, deviation_deg, seed):
    flexion, deviation = np.radians(flexion_deg), np.radians(deviation_deg)
    capture, _ = simulate_capture(
        duration_s=20.0, seed=seed,
        flexion_range_rad=(-flexion / 2, flexion / 2),
        deviation_range_rad=(-deviation / 2, deviation / 2))
    points, valid = hand_in_forearm(capture)
    return points[valid]


def check_normal_z(z_normal, *, flexion_deg, deviation_deg, seed) -> None:
    """Exercise 3: the curvature z-score along the patch normal for the narrowed motion."""
    hint = ("the motion ranges are given in degrees and the simulation takes radians, "
            "centred on zero; diagnose reports one z-score per direction of its frame.")
    value = require_number(z_normal, "z_normal", hint)
    report = diagnose(_patch_points(flexion_deg, deviation_deg, seed))
    expected = float(report.curvature_z[2])
    doubled = diagnose(_patch_points(2 * flexion_deg, 2 * deviation_deg, seed))
    mistakes = [Mistake("tangent", z, "`z_normal` is a tangent direction's z-score; the "
                        "normal is the third direction of the frame.")
                for z in report.curvature_z[:2]]
    mistakes.append(Mistake("range", float(doubled.curvature_z[2]), "`z_normal` comes from "
                            "ranges twice as wide: a motion over a degrees, centred on zero, "
                            "goes from −a/2 to a/2."))
    require_close(value, expected, "z_normal", hint, atol=0.0, rtol=1e-6, digits=2,
                  what="z-score", mistakes=mistakes)
    verdict = "cannot" if expected < 2 else "can"
    passed(f"with {flexion_deg:g} x {deviation_deg:g} degrees of motion the data {verdict} "
           "tell the radius along the normal from an infinite one.")
