"""The self-checks of the rigid-motions chapter: right answers pass, stubs and wrong answers fail
with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_half_turn_axis,
    check_hand_pose,
    check_rodrigues,
    check_series_terms,
)
from _support.exercises.rigid_motions import RODRIGUES_OMEGA
from answer_leaks import leaks
from mistakes import flat, wrong

from wristlib import lie

# --------------------------------------------------------------------------------------------
# exercise 1


def test_rodrigues_right_answer_passes(capsys):
    check_rodrigues(lie.exp_so3(RODRIGUES_OMEGA))
    assert "Correct" in capsys.readouterr().out


def test_rodrigues_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="rotation"):
        check_rodrigues(...)


R_RIGHT = lie.exp_so3(RODRIGUES_OMEGA)


@pytest.mark.parametrize(
    ("answer", "says"),
    [
        (lie.exp_so3(np.array(RODRIGUES_OMEGA) * 1.01), "not the right rotation"),
        (np.eye(3) * 2, "not orthonormal"),
        (np.zeros((4, 4)), "shape"),
    ],
)
def test_rodrigues_other_wrong_answers(answer, says):
    with pytest.raises(ExerciseWrong) as info:
        check_rodrigues(answer)
    assert says in flat(str(info.value))
    assert not leaks(str(info.value), R_RIGHT)


def _unnormalised():
    w = np.array(RODRIGUES_OMEGA)
    t = np.linalg.norm(w)
    W = lie.hat(w)
    return np.eye(3) + W * np.sin(t) + W @ W * (1 - np.cos(t))


# --------------------------------------------------------------------------------------------
# exercise 2

GIVENS = {
    "forearm_pose": lie.se3(lie.exp_so3([0, 0, np.radians(30)]), [0.20, 0.10, 1.00]),
    "joint_pose": lie.se3(lie.exp_so3([np.radians(40), 0, 0]), [0.0, 0.02, 0.0]),
    "fingertip_in_hand": np.array([0.0, 0.08, 0.0]),
}
HAND = GIVENS["forearm_pose"] @ GIVENS["joint_pose"]
TIP = (HAND @ np.append(GIVENS["fingertip_in_hand"], 1))[:3]


def test_hand_pose_right_answer_passes(capsys):
    check_hand_pose(HAND, TIP, **GIVENS)
    assert "Correct" in capsys.readouterr().out


@pytest.mark.parametrize("stub", ["pose", "tip"])
def test_hand_pose_stub_is_not_done(stub):
    with pytest.raises(ExerciseNotDone):
        check_hand_pose(... if stub == "pose" else HAND, ... if stub == "tip" else TIP,
                        **GIVENS)


def test_hand_pose_an_unrecognised_fingertip_is_wrong():
    with pytest.raises(ExerciseWrong) as info:
        check_hand_pose(HAND, TIP + 0.01, **GIVENS)
    assert info.value.mistake is None and "`fingertip_world`" in str(info.value)
    assert not leaks(str(info.value), TIP)


# --------------------------------------------------------------------------------------------
# exercise 3


def smallest_terms(angle, tol=1e-6):
    w = np.array([0.0, 0.0, angle])
    n = 1
    while np.max(np.abs(lie.exp_so3_series(w, n) - lie.exp_so3(w))) > tol:
        n += 1
    return n


@pytest.mark.parametrize("angle", [0.5, 3.0, 6.0])
def test_series_terms_right_answer_passes(angle, capsys):
    check_series_terms(smallest_terms(angle), angle=angle)
    assert "Correct" in capsys.readouterr().out


def test_series_terms_grow_with_the_angle():
    # the point of the exercise: larger angles need more terms
    assert smallest_terms(0.5) < smallest_terms(3.0) < smallest_terms(6.0)


def test_series_terms_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="terms_needed"):
        check_series_terms(...)


@pytest.mark.parametrize(("offset", "says"), [(-3, "too small"), (-1, "one short"),
                                             (1, "one too many"), (5, "smallest number")])
def test_series_terms_off_by_some(offset, says):
    right = smallest_terms(3.0)
    with pytest.raises(ExerciseWrong) as info:
        check_series_terms(right + offset, angle=3.0)
    message = flat(str(info.value))
    assert says in message
    assert str(right) not in message.replace(str(right + offset), "").replace(
        str(right + offset - 1), "")
    assert "away" not in message, "the error at that count is not told"


def test_series_terms_must_be_an_integer():
    for answer, says in ((17.0, "whole number"), (0, "at least 1")):
        with pytest.raises(ExerciseWrong) as info:
            check_series_terms(answer)
        assert says in flat(str(info.value))


# --------------------------------------------------------------------------------------------
# exercise 4

AXIS = np.array([2.0, -1.0, 2.0]) / 3.0
HALF_TURN = 2 * np.outer(AXIS, AXIS) - np.eye(3)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_half_turn_axis_either_sign_passes(sign, capsys):
    check_half_turn_axis(sign * AXIS, HALF_TURN)
    assert "Correct" in capsys.readouterr().out


def test_half_turn_axis_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="axis"):
        check_half_turn_axis(..., HALF_TURN)


@pytest.mark.parametrize("axis", [np.array([1.0, 0, 0]), np.array([2.0, 1.0, 2.0]) / 3.0])
def test_half_turn_axis_wrong_answers(axis):
    with pytest.raises(ExerciseWrong) as info:
        check_half_turn_axis(axis, HALF_TURN)
    assert "does not give" in flat(str(info.value))
    assert not leaks(str(info.value), AXIS)


def test_series_terms_unreachable_tolerance_is_explained():
    # at 40 rad the terms reach ~1e16 and their rounding exceeds the rotation's entries
    with pytest.raises(ExerciseWrong) as info:
        check_series_terms(200, angle=40.0, tolerance=1e-6)
    message = flat(str(info.value))
    assert "no number of terms" in message
    # exp_so3_series refuses those sums: the feedback says so instead of quoting a minimum
    # over the sums it let through as the closest the series comes
    assert "from 85 terms on exp_so3_series refuses the sum" in message
    assert "closest the series comes" not in message


def test_series_terms_unreachable_below_the_refusal_quotes_the_closest_sum():
    # at 6 rad nothing is refused; 1e-17 is below the rounding floor of about 1e-15
    with pytest.raises(ExerciseWrong) as info:
        check_series_terms(200, angle=6.0, tolerance=1e-17)
    message = flat(str(info.value))
    assert "closest the series comes in floating point" in message
    assert "refuses" not in message


RIGHT_TERMS = smallest_terms(3.0)

MISTAKES = [
    wrong(check_rodrigues, "turns the wrong way", R_RIGHT.T, right=R_RIGHT),
    wrong(check_rodrigues, "unit axis", _unnormalised(), right=R_RIGHT),
    wrong(check_rodrigues, "degrees",
          lie.exp_so3(np.array(RODRIGUES_OMEGA) / 1.3 * np.radians(1.3)), right=R_RIGHT),
    wrong(check_hand_pose, "wrong order", GIVENS["joint_pose"] @ GIVENS["forearm_pose"], TIP,
          right=HAND, **GIVENS),
    wrong(check_hand_pose, "inverse of the joint's pose",
          GIVENS["forearm_pose"] @ lie.inv_se3(GIVENS["joint_pose"]), TIP, right=HAND, **GIVENS),
    wrong(check_hand_pose, "is transposed", HAND.T, TIP, right=HAND, **GIVENS),
    wrong(check_hand_pose, "not translated", HAND, HAND[:3, :3] @ GIVENS["fingertip_in_hand"],
          right=TIP, **GIVENS),
    wrong(check_series_terms, "one short", RIGHT_TERMS - 1, angle=3.0),
    wrong(check_series_terms, "one too many", RIGHT_TERMS + 1, angle=3.0),
    wrong(check_series_terms, "whole number", 17.0),
    wrong(check_half_turn_axis, "unit vector", 2 * AXIS, HALF_TURN, right=AXIS),
    wrong(check_half_turn_axis, "is zero", np.zeros(3), HALF_TURN, right=AXIS),
    wrong(check_half_turn_axis, "a column of R itself",
          HALF_TURN[:, 0] / np.linalg.norm(HALF_TURN[:, 0]), HALF_TURN, right=AXIS),
]
