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

from wristlib import lie

# --------------------------------------------------------------------------------------------
# exercise 1


def test_rodrigues_right_answer_passes(capsys):
    check_rodrigues(lie.exp_so3(RODRIGUES_OMEGA))
    assert "Correct" in capsys.readouterr().out


def test_rodrigues_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="rotation"):
        check_rodrigues(...)


@pytest.mark.parametrize(
    ("wrong", "match"),
    [
        (lie.exp_so3(RODRIGUES_OMEGA).T, "wrong way"),
        (lie.exp_so3(np.array(RODRIGUES_OMEGA) * 1.01), "not the one"),
        (np.eye(3) * 2, "not orthonormal"),
        (np.zeros((4, 4)), "shape"),
    ],
)
def test_rodrigues_wrong_answers(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_rodrigues(wrong)
    assert not leaks(str(info.value), lie.exp_so3(RODRIGUES_OMEGA))


def test_rodrigues_forgetting_to_normalise_is_named():
    w = np.array(RODRIGUES_OMEGA)
    t = np.linalg.norm(w)
    W = lie.hat(w)
    wrong = np.eye(3) + W * np.sin(t) + W @ W * (1 - np.cos(t))
    with pytest.raises(ExerciseWrong, match="unit axis") as info:
        check_rodrigues(wrong)
    assert not leaks(str(info.value), lie.exp_so3(w))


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


@pytest.mark.parametrize(
    ("pose", "tip", "match"),
    [
        (GIVENS["joint_pose"] @ GIVENS["forearm_pose"], TIP, "wrong order"),
        (GIVENS["forearm_pose"] @ lie.inv_se3(GIVENS["joint_pose"]), TIP, "inverse"),
        (HAND, HAND[:3, :3] @ GIVENS["fingertip_in_hand"], "not translated"),
        (HAND, TIP + 0.01, "not where"),
        (np.ones((4, 4)), TIP, "row"),
    ],
)
def test_hand_pose_wrong_answers(pose, tip, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_hand_pose(pose, tip, **GIVENS)
    assert not leaks(str(info.value), HAND)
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


@pytest.mark.parametrize("offset", [-3, -1, 1, 5])
def test_series_terms_off_by_some(offset):
    right = smallest_terms(3.0)
    with pytest.raises(ExerciseWrong, match="smallest" if offset > 0 else "still") as info:
        check_series_terms(right + offset, angle=3.0)
    assert str(right) not in str(info.value).replace(str(right + offset), "")


def test_series_terms_must_be_an_integer():
    with pytest.raises(ExerciseWrong, match="whole number"):
        check_series_terms(17.0)
    with pytest.raises(ExerciseWrong, match="at least 1"):
        check_series_terms(0)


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


@pytest.mark.parametrize(
    ("axis", "match"),
    [(2 * AXIS, "unit vector"), (np.array([1.0, 0, 0]), "does not give"),
     (np.array([2.0, 1.0, 2.0]) / 3.0, "does not give")],
)
def test_half_turn_axis_wrong_answers(axis, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_half_turn_axis(axis, HALF_TURN)
    assert not leaks(str(info.value), AXIS)


def test_series_terms_unreachable_tolerance_is_explained():
    # at 40 rad the terms reach ~1e16 and their rounding exceeds the rotation's entries
    with pytest.raises(ExerciseWrong, match="no number of terms"):
        check_series_terms(200, angle=40.0, tolerance=1e-6)
