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
from mistakes import flat, wrong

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
        (2 * RIGHT, "not a rotation"),
        (np.linalg.norm(RIGHT) * np.array([0.0, 1.0, 0.0]), "is not the right point"),
        ([1.0, 2.0], "shape"),
    ],
)
def test_forearm_point_other_wrong_answers(answer, message):
    with pytest.raises(ExerciseWrong) as err:
        check_forearm_point(answer)
    assert message in flat(str(err.value))
    _no_leak(err, RIGHT)


def test_flipped_normal(capsys):
    check_flipped_normal(RIGHT * [1, -1, -1])
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone):
        check_flipped_normal(...)
    with pytest.raises(ExerciseWrong) as err:
        check_flipped_normal(RIGHT + 0.01)
    assert err.value.mistake is None
    _no_leak(err, RIGHT)


OPTIONS = {"noise_m": 0.001, "seed": 11, "duration_s": 5.0}


def _errors(**options):
    capture, truth = simulate_capture(**options)
    points, valid = hand_in_forearm(capture)
    return points[valid] - hand_path(truth)[valid]


def _rms(**options):
    return float(np.sqrt(np.mean(np.sum(_errors(**options) ** 2, 1))))


RMS = _rms(**OPTIONS)


def test_noise_error(capsys):
    check_noise_error(RMS, **OPTIONS)
    assert "Correct" in capsys.readouterr().out
    check_noise_error(float(f"{RMS:.3g}"), **OPTIONS)  # the three digits the chapter prints
    with pytest.raises(ExerciseNotDone):
        check_noise_error(..., **OPTIONS)
    with pytest.raises(ExerciseWrong) as err:
        check_noise_error(_rms(noise_m=0.0002, seed=11, duration_s=5.0), **OPTIONS)
    assert "%" not in str(err.value), "the size of the error is not told"
    with pytest.raises(ExerciseWrong, match="one number"):
        check_noise_error("small", **OPTIONS)


DROP = {"dropout_fraction": 0.15, "seed": 5, "duration_s": 10.0}
DROP_CAPTURE, _ = simulate_capture(**DROP)
COUNT = int(hand_in_forearm(DROP_CAPTURE)[1].sum())
LOST = 1 - COUNT / DROP_CAPTURE.n_frames
ONE_MARKER = DROP_CAPTURE.n_frames - round(0.15 * DROP_CAPTURE.n_frames)


def test_dropout_frames(capsys):
    check_dropout_frames(COUNT, LOST, **DROP)
    assert "Correct" in capsys.readouterr().out
    check_dropout_frames(COUNT, round(LOST, 3), **DROP)  # as printed, 47.8 %
    with pytest.raises(ExerciseNotDone):
        check_dropout_frames(..., LOST, **DROP)
    with pytest.raises(ExerciseNotDone):
        check_dropout_frames(COUNT, ..., **DROP)
    with pytest.raises(ExerciseWrong, match="too many"):
        check_dropout_frames(COUNT + 1, LOST, **DROP)
    with pytest.raises(ExerciseWrong, match="`lost_fraction` is too small"):
        check_dropout_frames(COUNT, LOST / 2, **DROP)


MISTAKES = [
    wrong(check_forearm_point, "transpose", forearm_frame(Q1, Q2, Q3)[0].T @ (P - Q1),
          right=RIGHT),
    wrong(check_forearm_point, "subtracts q1", forearm_frame(Q1, Q2, Q3)[0] @ P, right=RIGHT),
    wrong(check_forearm_point, "third coordinate", RIGHT * [1, 1, -1], right=RIGHT),
    wrong(check_forearm_point, "other normal", RIGHT * [1, -1, -1], right=RIGHT),
    wrong(check_forearm_point, "as eq. (1) is printed", np.stack([
        forearm_frame(Q1, Q2, Q3)[0][0], forearm_frame(Q1, Q2, Q3)[0][1],
        np.cross([1.0, 0.0, 0.0], forearm_frame(Q1, Q2, Q3)[0][1])]) @ (P - Q1), right=RIGHT),
    wrong(check_forearm_point, "millimetres", 1000 * RIGHT, right=RIGHT),
    wrong(check_flipped_normal, "unchanged", RIGHT, right=RIGHT),
    wrong(check_flipped_normal, "left-handed", RIGHT * [1, -1, 1], right=RIGHT),
    wrong(check_flipped_normal, "flips x'", RIGHT * [-1, -1, 1], right=RIGHT),
    wrong(check_noise_error, "millimetres", 1000 * RMS, right=RMS, **OPTIONS),
    wrong(check_noise_error, "per-coordinate", float(np.sqrt(np.mean(_errors(**OPTIONS) ** 2))),
          right=RMS, **OPTIONS),
    wrong(check_noise_error, "mean distance",
          float(np.mean(np.linalg.norm(_errors(**OPTIONS), axis=1))), right=RMS, **OPTIONS),
    wrong(check_noise_error, "at least 3 significant digits", float(f"{RMS:.1g}"), right=RMS,
          **OPTIONS),
    wrong(check_dropout_frames, "one marker only", ONE_MARKER,
          1 - ONE_MARKER / DROP_CAPTURE.n_frames, right=COUNT, **DROP),
    wrong(check_dropout_frames, "percentage", COUNT, 100 * LOST, **DROP),
    wrong(check_dropout_frames, "kept", COUNT, 1 - LOST, **DROP),
    wrong(check_dropout_frames, "lost, not those where", DROP_CAPTURE.n_frames - COUNT, LOST,
          **DROP),
]
