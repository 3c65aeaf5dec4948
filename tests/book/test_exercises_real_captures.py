"""Self-checks of the real-captures chapter's exercises: right passes, stub and wrong fail."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import ExerciseNotDone, ExerciseWrong
from _support.exercises.real_captures import (
    check_mirrored_point,
    check_normal_z,
    check_rigidity_spread,
    left_arm_markers,
    swaying_capture,
)
from mistakes import flat, wrong

from wristlib.capture import hand_in_forearm, to_forearm
from wristlib.identifiability import diagnose
from wristlib.synth import simulate_capture

LEFT = left_arm_markers()
RAW = to_forearm(LEFT["p"], LEFT["q1"], LEFT["q2"], LEFT["q3"])


def test_mirrored_point_right_wrong_and_stub(capsys):
    check_mirrored_point(RAW * np.array([1.0, -1.0, 1.0]))
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone):
        check_mirrored_point(...)
    with pytest.raises(ExerciseWrong) as err:
        check_mirrored_point(RAW * np.array([1.1, -1.0, 1.0]))
    assert err.value.mistake is None and "`p_mirrored[0]`" in flat(str(err.value))


def test_rigidity_spread_right_and_wrong(capsys):
    capture = swaying_capture(0.008, 4)
    distance = np.linalg.norm(capture.marker("q1") - capture.marker("q2"), axis=1)
    distance = distance[np.isfinite(distance)]
    spread = 1000 * (np.percentile(distance, 95) - np.percentile(distance, 5))
    check_rigidity_spread(spread, amplitude_m=0.008, seed=4)
    assert "Correct" in capsys.readouterr().out and spread > 10
    check_rigidity_spread(float(f"{spread:.3g}"), amplitude_m=0.008, seed=4)  # as printed
    with pytest.raises(ExerciseNotDone):
        check_rigidity_spread(..., amplitude_m=0.008, seed=4)


def test_normal_z_right_and_wrong(capsys):
    half = np.radians([20.0, 8.0]) / 2
    capture, _ = simulate_capture(duration_s=20.0, seed=7, flexion_range_rad=(-half[0], half[0]),
                                  deviation_range_rad=(-half[1], half[1]))
    points, valid = hand_in_forearm(capture)
    z = diagnose(points[valid]).curvature_z
    check_normal_z(z[2], flexion_deg=20.0, deviation_deg=8.0, seed=7)
    assert "cannot tell" in capsys.readouterr().out and z[2] < 2
    with pytest.raises(ExerciseNotDone):
        check_normal_z(None, flexion_deg=20.0, deviation_deg=8.0, seed=7)


SWAY = {"amplitude_m": 0.008, "seed": 4}
PATCH = {"flexion_deg": 20.0, "deviation_deg": 8.0, "seed": 7}


def _spread_and_distance():
    capture = swaying_capture(0.008, 4)
    distance = np.linalg.norm(capture.marker("q1") - capture.marker("q2"), axis=1)
    distance = distance[np.isfinite(distance)]
    return 1000 * (np.percentile(distance, 95) - np.percentile(distance, 5)), distance


def _z(flexion, deviation):
    capture, _ = simulate_capture(duration_s=20.0, seed=7,
                                  flexion_range_rad=(-flexion / 2, flexion / 2),
                                  deviation_range_rad=(-deviation / 2, deviation / 2))
    points, valid = hand_in_forearm(capture)
    return diagnose(points[valid]).curvature_z


SPREAD, DISTANCE = _spread_and_distance()
Z = _z(*np.radians([20.0, 8.0]))

MISTAKES = [
    wrong(check_mirrored_point, "without the mirror", RAW, right=RAW),
    wrong(check_mirrored_point, "half turn", RAW * np.array([1.0, -1.0, -1.0]), right=RAW),
    wrong(check_mirrored_point, "negates x'", RAW * np.array([-1.0, 1.0, 1.0]), right=RAW),
    wrong(check_rigidity_spread, "in metres", SPREAD / 1000, right=SPREAD, **SWAY),
    wrong(check_rigidity_spread, "full range", 1000 * np.ptp(DISTANCE), right=SPREAD, **SWAY),
    wrong(check_rigidity_spread, "standard deviation", 1000 * np.std(DISTANCE), right=SPREAD,
          **SWAY),
    wrong(check_normal_z, "tangent direction", Z[0], right=Z[2], **PATCH),
    wrong(check_normal_z, "twice as wide", _z(*np.radians([40.0, 16.0]))[2], right=Z[2], **PATCH),
]
