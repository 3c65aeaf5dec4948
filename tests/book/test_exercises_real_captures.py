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
    with pytest.raises(ExerciseWrong, match="without the mirror"):
        check_mirrored_point(RAW)
    with pytest.raises(ExerciseWrong, match="half turn"):
        check_mirrored_point(RAW * np.array([1.0, -1.0, -1.0]))


def test_rigidity_spread_right_and_wrong(capsys):
    capture = swaying_capture(0.008, 4)
    distance = np.linalg.norm(capture.marker("q1") - capture.marker("q2"), axis=1)
    distance = distance[np.isfinite(distance)]
    spread = 1000 * (np.percentile(distance, 95) - np.percentile(distance, 5))
    check_rigidity_spread(spread, amplitude_m=0.008, seed=4)
    assert "Correct" in capsys.readouterr().out and spread > 10
    with pytest.raises(ExerciseWrong, match="factor of 1000"):
        check_rigidity_spread(spread / 1000, amplitude_m=0.008, seed=4)
    with pytest.raises(ExerciseWrong, match="full range"):
        check_rigidity_spread(1000 * np.ptp(distance), amplitude_m=0.008, seed=4)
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
    with pytest.raises(ExerciseWrong, match="tangent direction"):
        check_normal_z(z[0], flexion_deg=20.0, deviation_deg=8.0, seed=7)
    with pytest.raises(ExerciseNotDone):
        check_normal_z(None, flexion_deg=20.0, deviation_deg=8.0, seed=7)
