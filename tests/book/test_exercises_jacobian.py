"""The self-checks of the Jacobian chapter: right answers pass, stubs and wrong answers fail
with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_circle_jacobian,
    check_flexion_speeds,
    check_hand_twist,
    check_singular_thetas,
)
from _support.exercises.jacobian import CIRCLE_Q, CIRCLE_RADIUS, PAPER_RADII
from answer_leaks import leaks

from wristlib import chain, lie
from wristlib.joints import NEUTRAL_Q, CircleJoint, EllipsoidJoint, SphereJoint, wrist_q

# exercise 1 -----------------------------------------------------------------------------------

CIRCLE = CircleJoint(CIRCLE_RADIUS)
S_EXACT = CIRCLE.S(CIRCLE_Q)


def central_difference(h=1e-6):
    dG = (CIRCLE.G(CIRCLE_Q + h) - CIRCLE.G(CIRCLE_Q - h)) / (2 * h)
    return lie.twist_vee(lie.inv_se3(CIRCLE.G(CIRCLE_Q)) @ dG)[:, None]


def test_circle_right_answer_passes(capsys):
    check_circle_jacobian(central_difference())
    assert "Correct" in capsys.readouterr().out


def test_circle_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="S_fd"):
        check_circle_jacobian(...)


def spatial():
    G = CIRCLE.G(CIRCLE_Q)
    return lie.twist_vee(CIRCLE.dG(CIRCLE_Q)[0] @ lie.inv_se3(G))[:, None]


def forward(h=1e-3):
    dG = (CIRCLE.G(CIRCLE_Q + h) - CIRCLE.G(CIRCLE_Q)) / h
    return lie.twist_vee(lie.inv_se3(CIRCLE.G(CIRCLE_Q)) @ dG, atol=1e-2)[:, None]


@pytest.mark.parametrize(("wrong", "match"), [
    (S_EXACT.T, "transpose"),
    (S_EXACT[:, 0], "transpose"),
    (spatial(), "spatial"),
    (np.vstack([S_EXACT[:3], -S_EXACT[3:]]), "sign"),
    (forward(), "close but off"),
    (2 * S_EXACT, "not the joint"),
])
def test_circle_wrong_answers(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_circle_jacobian(wrong)
    assert not leaks(str(info.value), S_EXACT)


# exercise 2 -----------------------------------------------------------------------------------

WRIST = EllipsoidJoint(PAPER_RADII, G0=lie.exp_se3(np.array([0, 0, 0, 0.135, 0.018, 0.004])))
GIVEN = {"forearm_twist": np.array([0.3, -0.1, 0.8, 0.05, 0.02, -0.01]), "joint": WRIST,
         "q": wrist_q(np.radians(35.0), np.radians(-8.0)), "q_dot": np.array([0.2, -1.5])}
HAND = chain.child_twist(GIVEN["forearm_twist"], WRIST, GIVEN["q"], GIVEN["q_dot"])


def test_hand_twist_right_answer_passes(capsys):
    G = WRIST.G(GIVEN["q"])
    answer = lie.adjoint(lie.inv_se3(G)) @ GIVEN["forearm_twist"] + WRIST.S(GIVEN["q"]) @ \
        GIVEN["q_dot"]
    check_hand_twist(answer, **GIVEN)
    assert "Correct" in capsys.readouterr().out


def test_hand_twist_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_hand_twist(..., **GIVEN)


def test_hand_twist_wrong_answers():
    G = WRIST.G(GIVEN["q"])
    u = WRIST.S(GIVEN["q"]) @ GIVEN["q_dot"]
    V = GIVEN["forearm_twist"]
    for wrong, match in [(V + u, "without carrying"), (lie.adjoint(G) @ V + u, "Ad_G"),
                         (u, "leaves out the forearm"), (chain.transport(G, V), "own twist"),
                         (HAND * 1.1, "not the hand")]:
        with pytest.raises(ExerciseWrong, match=match) as info:
            check_hand_twist(wrong, **GIVEN)
        assert not leaks(str(info.value), HAND)


# exercise 3 -----------------------------------------------------------------------------------


def speeds(radii=PAPER_RADII, r=0.0456, column=1, rows=slice(3, 6)):
    return (float(np.linalg.norm(EllipsoidJoint(radii).S(NEUTRAL_Q)[rows, column])),
            float(np.linalg.norm(SphereJoint(r).S(NEUTRAL_Q)[rows, column])))


def test_flexion_speeds_right_answer_passes(capsys):
    check_flexion_speeds(*speeds())
    assert "Correct" in capsys.readouterr().out
    # changing the radius, as the exercise asks, is checked against the changed radius
    check_flexion_speeds(*speeds(r=0.0773), sphere_radius=0.0773)


def test_flexion_speed_of_the_ellipsoid_is_its_flexion_semi_axis():
    assert speeds()[0] == pytest.approx(PAPER_RADII[1], rel=1e-12)


def test_flexion_speeds_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_flexion_speeds(..., 0.1)
    with pytest.raises(ExerciseNotDone):
        check_flexion_speeds(0.1, ...)


@pytest.mark.parametrize(("wrong", "match"), [
    (speeds(column=0), "deviation"),
    (speeds(rows=slice(0, 3)), "angular"),
    (speeds()[::-1], "swapped"),
    ((0.2, 0.3), "not those"),
    (("fast", 0.3), "one number"),
])
def test_flexion_speeds_wrong_answers(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_flexion_speeds(*wrong)
    assert not leaks(str(info.value), speeds())


# exercise 4 -----------------------------------------------------------------------------------


def test_singular_thetas_right_answer_passes(capsys):
    check_singular_thetas([np.pi, 0.0])
    assert "Correct" in capsys.readouterr().out


def test_singular_thetas_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_singular_thetas(...)


@pytest.mark.parametrize(("wrong", "match"), [
    ([0.0], "more than one"),
    ([0.0, np.pi / 2, np.pi], "rank 2"),
    ([np.pi / 2], "rank 2"),
    ([-1.0, 0.0], r"\[0, π\]"),
    ("poles", "list of angles"),
])
def test_singular_thetas_wrong_answers(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_singular_thetas(wrong)
    assert "3.14" not in str(info.value)
