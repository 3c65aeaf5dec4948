"""The self-checks of the planar-joints chapter: right answers pass, stubs and wrong answers fail
with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_circle_pose,
    check_ellipse_twist,
    check_largest_gap,
)
from answer_leaks import leaks

from wristlib import lie
from wristlib.joints import CircleJoint, EllipseJoint

R, Q = 0.05, 2.0
G0 = lie.se3(lie.exp_so3([0.0, 0.0, 1.0], 0.5), [0.02, 0.01, 0.0])
A, B = 0.11, 0.0773
RIGHT_GAP = (np.pi / 4, np.arctan(A / B) - np.arctan(B / A))


def test_circle_pose_right_answer_passes(capsys):
    check_circle_pose(G0 @ CircleJoint(R).G(Q), radius=R, q=Q, G0=G0)
    assert "Correct" in capsys.readouterr().out


def test_circle_pose_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="G_world"):
        check_circle_pose(..., radius=R, q=Q, G0=G0)


@pytest.mark.parametrize(("wrong", "match"), [
    (CircleJoint(R).G(Q) @ G0, "wrong side"),
    (CircleJoint(R).G(Q), "leaves out G0"),
    (G0 @ CircleJoint(R).G(Q + 0.1), "not the circle joint"),
])
def test_circle_pose_wrong_answers_explain(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as err:
        check_circle_pose(wrong, radius=R, q=Q, G0=G0)
    assert not leaks(str(err.value), (G0 @ CircleJoint(R).G(Q))[:3])


def test_circle_pose_printed_exponent_is_named():
    printed = G0 @ CircleJoint(R).G(Q)
    local = CircleJoint(R).G(Q)
    local[:3, :3] = lie.exp_so3([0.0, 0.0, 1.0])
    with pytest.raises(ExerciseWrong, match="lacks q"):
        check_circle_pose(G0 @ local, radius=R, q=Q, G0=G0)
    assert not np.allclose(printed, G0 @ local)


def test_largest_gap_right_answer_passes(capsys):
    check_largest_gap(*RIGHT_GAP, a=A, b=B)
    assert "Correct" in capsys.readouterr().out


def test_largest_gap_on_a_circle_is_zero(capsys):
    check_largest_gap(0.3, 0.0, a=A, b=A)
    assert "circle" in capsys.readouterr().out


def test_largest_gap_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="theta_max"):
        check_largest_gap(..., ..., a=A, b=B)


@pytest.mark.parametrize(("theta", "gap", "match"), [
    (RIGHT_GAP[0], np.degrees(RIGHT_GAP[1]), "degrees"),
    (RIGHT_GAP[0], 1.1 * RIGHT_GAP[1], "too large"),
    (0.3, RIGHT_GAP[1], "smaller"),
    (2.0, RIGHT_GAP[1], "first quadrant"),
])
def test_largest_gap_wrong_answers_explain(theta, gap, match):
    with pytest.raises(ExerciseWrong, match=match) as err:
        check_largest_gap(theta, gap, a=A, b=B)
    assert not leaks(str(err.value), RIGHT_GAP)


def test_ellipse_twist_right_answer_passes(capsys):
    check_ellipse_twist(EllipseJoint(A, B).S(0.7), a=A, b=B, q=0.7)
    assert "Correct" in capsys.readouterr().out


def test_ellipse_twist_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="S_ellipse"):
        check_ellipse_twist(..., a=A, b=B, q=0.7)


def test_ellipse_twist_wrong_answers_explain():
    S = EllipseJoint(A, B).S(0.7)[:, 0]
    R = EllipseJoint(A, B).G(0.7)[:3, :3]
    for wrong, match in [(np.concatenate([S[3:], S[:3]]), "v before"),
                         (np.concatenate([S[:3], R @ S[3:]]), "parent's"),
                         (EllipseJoint(A, B, "radial").S(0.7), "radial"),
                         (S * 1.01, "not the joint")]:
        with pytest.raises(ExerciseWrong, match=match) as err:
            check_ellipse_twist(wrong, a=A, b=B, q=0.7)
        assert not leaks(str(err.value), S)
