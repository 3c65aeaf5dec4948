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
from mistakes import flat, wrong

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


def _printed_circle():
    local = CircleJoint(R).G(Q)
    local[:3, :3] = lie.exp_so3([0.0, 0.0, 1.0])  # e^{ω̂}, eq. (14) as printed
    return G0 @ local


RIGHT_POSE = G0 @ CircleJoint(R).G(Q)
CIRCLE = {"radius": R, "q": Q, "G0": G0}


def test_circle_pose_printed_form_is_named_consistently():
    with pytest.raises(ExerciseWrong) as err:
        check_circle_pose(_printed_circle(), **CIRCLE)
    message = flat(str(err.value))
    assert "as the paper prints it, without q" in message
    assert "(14*)" in message, "the hint names the corrected form, not the printed one"


def test_circle_pose_an_unrecognised_answer_names_entries(capsys):
    with pytest.raises(ExerciseWrong) as err:
        check_circle_pose(G0 @ CircleJoint(R).G(Q + 0.1), **CIRCLE)
    assert err.value.mistake is None
    assert "`G_world[0, 3]`" in flat(str(err.value))


def test_largest_gap_right_answer_passes(capsys):
    check_largest_gap(*RIGHT_GAP, a=A, b=B)
    assert "Correct" in capsys.readouterr().out


def test_largest_gap_on_a_circle_is_zero(capsys):
    check_largest_gap(0.3, 0.0, a=A, b=A)
    assert "circle" in capsys.readouterr().out


def test_largest_gap_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="theta_max"):
        check_largest_gap(..., ..., a=A, b=B)


def test_largest_gap_accepts_the_printed_digits(capsys):
    check_largest_gap(round(RIGHT_GAP[0], 4), round(RIGHT_GAP[1], 4), a=A, b=B)
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseWrong) as err:
        check_largest_gap(RIGHT_GAP[0], round(RIGHT_GAP[1], 2), a=A, b=B)
    assert "at least 4 significant digits" in flat(str(err.value))


def test_ellipse_twist_right_answer_passes(capsys):
    check_ellipse_twist(EllipseJoint(A, B).S(0.7), a=A, b=B, q=0.7)
    assert "Correct" in capsys.readouterr().out


def test_ellipse_twist_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="S_ellipse"):
        check_ellipse_twist(..., a=A, b=B, q=0.7)


S_RIGHT = EllipseJoint(A, B).S(0.7)[:, 0]
ROT = EllipseJoint(A, B).G(0.7)[:3, :3]
TWIST = {"a": A, "b": B, "q": 0.7}


def test_ellipse_twist_hint_is_not_the_recipe():
    with pytest.raises(ExerciseWrong) as err:
        check_ellipse_twist(S_RIGHT * 1.01, **TWIST)
    assert err.value.mistake is None
    assert "atan2" not in str(err.value) and "Rz(ψ)ᵀ" not in str(err.value)


MISTAKES = [
    wrong(check_circle_pose, "wrong side", CircleJoint(R).G(Q) @ G0, right=RIGHT_POSE[:3],
          **CIRCLE),
    wrong(check_circle_pose, "leaves out the initial pose G0", CircleJoint(R).G(Q),
          right=RIGHT_POSE[:3], **CIRCLE),
    wrong(check_circle_pose, "as the paper prints it", _printed_circle(), right=RIGHT_POSE[:3],
          **CIRCLE),
    wrong(check_circle_pose, "is transposed", RIGHT_POSE.T, right=RIGHT_POSE[:3], **CIRCLE),
    wrong(check_circle_pose, "treats `q` as degrees", G0 @ CircleJoint(R).G(np.radians(Q)),
          right=RIGHT_POSE[:3], **CIRCLE),
    wrong(check_largest_gap, "degrees", RIGHT_GAP[0], np.degrees(RIGHT_GAP[1]), right=RIGHT_GAP,
          a=A, b=B),
    wrong(check_largest_gap, "degrees", 45.0, np.degrees(RIGHT_GAP[1]), right=RIGHT_GAP,
          a=A, b=B),
    wrong(check_largest_gap, "swapped", RIGHT_GAP[1], RIGHT_GAP[0], right=RIGHT_GAP, a=A, b=B),
    wrong(check_largest_gap, "at `theta_max` the gap is smaller", 0.3, RIGHT_GAP[1],
          right=RIGHT_GAP, a=A, b=B),
    wrong(check_largest_gap, "first quadrant", -RIGHT_GAP[0], RIGHT_GAP[1], right=RIGHT_GAP,
          a=A, b=B),
    wrong(check_largest_gap, "negative", RIGHT_GAP[0], -RIGHT_GAP[1], right=RIGHT_GAP, a=A, b=B),
    wrong(check_largest_gap, "4 significant digits", RIGHT_GAP[0], round(RIGHT_GAP[1], 2),
          right=RIGHT_GAP, a=A, b=B),
    wrong(check_ellipse_twist, "v before ω", np.r_[S_RIGHT[3:], S_RIGHT[:3]], right=S_RIGHT,
          **TWIST),
    wrong(check_ellipse_twist, "in the parent's frame", np.r_[S_RIGHT[:3], ROT @ S_RIGHT[3:]],
          right=S_RIGHT, **TWIST),
    wrong(check_ellipse_twist, "as the paper prints it",
          EllipseJoint(A, B, "radial").S(0.7), right=S_RIGHT, **TWIST),
    wrong(check_ellipse_twist, "spatial twist",
          lie.twist_vee(EllipseJoint(A, B).dG(0.7)[0] @ lie.inv_se3(EllipseJoint(A, B).G(0.7))),
          right=S_RIGHT, **TWIST),
]
