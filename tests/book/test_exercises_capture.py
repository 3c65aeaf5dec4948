"""Self-checks of the capture chapter's exercises: right passes, stub and wrong fail helpfully."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import ExerciseNotDone, ExerciseWrong
from _support.exercises.capture import (
    EXERCISE_MARKERS,
    check_dropout_frames,
    check_flipped_normal,
    check_forearm_point,
    check_noise_error,
)

from wristlib.capture import forearm_frame, hand_in_forearm, to_forearm
from wristlib.synth import hand_path, simulate_capture

P, Q1, Q2, Q3 = (np.array(EXERCISE_MARKERS[m]) for m in ("p", "q1", "q2", "q3"))
RIGHT = to_forearm(P, Q1, Q2, Q3)


def _no_leak(err, *values):
    text = str(err.value)
    for value in values:
        for number in np.atleast_1d(value):
            assert f"{number:.4f}" not in text and f"{number:.3g}" not in text, text


def test_forearm_point_right_answer_passes(capsys):
    check_forearm_point(RIGHT.copy())
    assert "Correct" in capsys.readouterr().out


def test_forearm_point_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="p_local"):
        check_forearm_point(...)


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        (forearm_frame(Q1, Q2, Q3)[0].T @ (P - Q1), "transpose"),
        (forearm_frame(Q1, Q2, Q3)[0] @ P, "subtracts q1"),
        (RIGHT * [1, 1, -1], "third coordinate"),
        (RIGHT * [1, -1, -1], "other normal"),
        (2 * RIGHT, "not a rotation"),
        (np.linalg.norm(RIGHT) * np.array([0.0, 1.0, 0.0]), "wrong direction"),
        ([1.0, 2.0], "shape"),
    ],
)
def test_forearm_point_wrong_answers_are_named(answer, message):
    with pytest.raises(ExerciseWrong, match=message) as err:
        check_forearm_point(answer)
    _no_leak(err, RIGHT)


def test_flipped_normal(capsys):
    check_flipped_normal(RIGHT * [1, -1, -1])
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone):
        check_flipped_normal(...)
    with pytest.raises(ExerciseWrong, match="unchanged") as err:
        check_flipped_normal(RIGHT)
    _no_leak(err, RIGHT)
    with pytest.raises(ExerciseWrong, match="left-handed"):
        check_flipped_normal(RIGHT * [1, -1, 1])
    with pytest.raises(ExerciseWrong, match="not p'"):
        check_flipped_normal(RIGHT + 0.01)


OPTIONS = {"noise_m": 0.001, "seed": 11, "duration_s": 5.0}


def _rms(**options):
    capture, truth = simulate_capture(**options)
    points, valid = hand_in_forearm(capture)
    return float(np.sqrt(np.mean(np.sum((points[valid] - hand_path(truth)[valid]) ** 2, 1))))


def test_noise_error(capsys):
    right = _rms(**OPTIONS)
    check_noise_error(right, **OPTIONS)
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone, match="rms_error_m"):
        check_noise_error(..., **OPTIONS)
    with pytest.raises(ExerciseWrong, match="factor of 1000") as err:
        check_noise_error(1000 * right, **OPTIONS)
    _no_leak(err, right)
    with pytest.raises(ExerciseWrong, match="per-coordinate"):
        check_noise_error(right / np.sqrt(3), **OPTIONS)
    with pytest.raises(ExerciseWrong, match="not the RMS error"):
        check_noise_error(_rms(noise_m=0.0002, seed=11, duration_s=5.0), **OPTIONS)
    with pytest.raises(ExerciseWrong, match="one number"):
        check_noise_error("small", **OPTIONS)


DROP = {"dropout_fraction": 0.15, "seed": 5, "duration_s": 10.0}


def test_dropout_frames(capsys):
    capture, _ = simulate_capture(**DROP)
    _, valid = hand_in_forearm(capture)
    count = int(valid.sum())
    lost = 1 - count / capture.n_frames
    check_dropout_frames(count, lost, **DROP)
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone):
        check_dropout_frames(..., lost, **DROP)
    with pytest.raises(ExerciseNotDone):
        check_dropout_frames(count, ..., **DROP)
    one_marker = capture.n_frames - round(0.15 * capture.n_frames)
    with pytest.raises(ExerciseWrong, match="one marker only") as err:
        check_dropout_frames(one_marker, 1 - one_marker / capture.n_frames, **DROP)
    _no_leak(err, count)
    with pytest.raises(ExerciseWrong, match="too many"):
        check_dropout_frames(count + 1, lost, **DROP)
    with pytest.raises(ExerciseWrong, match="percentage"):
        check_dropout_frames(count, 100 * lost, **DROP)
    with pytest.raises(ExerciseWrong, match="does not follow"):
        check_dropout_frames(count, lost / 2, **DROP)
