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
from mistakes import flat, wrong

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


def test_circle_an_unrecognised_answer_is_wrong():
    with pytest.raises(ExerciseWrong) as info:
        check_circle_jacobian(2 * S_EXACT)
    assert info.value.mistake is None and "not the right twist" in flat(str(info.value))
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


def test_hand_twist_an_unrecognised_answer_is_wrong():
    with pytest.raises(ExerciseWrong) as info:
        check_hand_twist(HAND * 1.1, **GIVEN)
    assert info.value.mistake is None and "not the right body twist" in flat(str(info.value))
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


@pytest.mark.parametrize(("answer", "match"), [
    ((0.2, 0.3), "The speeds are not the right pair of speeds"),
    (("fast", 0.3), "one number"),
])
def test_flexion_speeds_wrong_answers(answer, match):
    with pytest.raises(ExerciseWrong) as info:
        check_flexion_speeds(*answer)
    assert match in flat(str(info.value))
    assert not leaks(str(info.value), speeds())


def test_flexion_speeds_accept_the_printed_digits(capsys):
    check_flexion_speeds(*(round(x, 4) for x in speeds()))
    assert "Correct" in capsys.readouterr().out


# exercise 4 -----------------------------------------------------------------------------------


def test_singular_thetas_right_answer_passes(capsys):
    check_singular_thetas([np.pi, 0.0])
    assert "Correct" in capsys.readouterr().out


def test_singular_thetas_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_singular_thetas(...)


@pytest.mark.parametrize(("answer", "match"), [
    ([0.0, np.pi / 2, np.pi], "rank 2"),
    ([-1.0, 0.0], "[0, π]"),
    ("poles", "list of angles"),
])
def test_singular_thetas_wrong_answers(answer, match):
    with pytest.raises(ExerciseWrong) as info:
        check_singular_thetas(answer)
    assert match in flat(str(info.value))
    assert "3.14" not in str(info.value)


G_Q = WRIST.G(GIVEN["q"])
U_Q = WRIST.S(GIVEN["q"]) @ GIVEN["q_dot"]
V_F = GIVEN["forearm_twist"]

MISTAKES = [
    wrong(check_circle_jacobian, "a row, as eq. (29) is printed", S_EXACT.T),
    wrong(check_circle_jacobian, "a row, as eq. (29) is printed", S_EXACT[:, 0]),
    wrong(check_circle_jacobian, "spatial twist", spatial(), right=S_EXACT),
    wrong(check_circle_jacobian, "wrong sign", np.vstack([S_EXACT[:3], -S_EXACT[3:]]),
          right=S_EXACT),
    wrong(check_circle_jacobian, "forward difference", forward(), right=S_EXACT),
    wrong(check_circle_jacobian, "v before ω", np.vstack([S_EXACT[3:], S_EXACT[:3]]),
          right=S_EXACT),
    wrong(check_hand_twist, "without carrying", V_F + U_Q, right=HAND, **GIVEN),
    wrong(check_hand_twist, "with Ad_G", lie.adjoint(G_Q) @ V_F + U_Q, right=HAND, **GIVEN),
    wrong(check_hand_twist, "leaves out the forearm", U_Q, right=HAND, **GIVEN),
    wrong(check_hand_twist, "own twist", chain.transport(G_Q, V_F), right=HAND, **GIVEN),
    wrong(check_hand_twist, "v before ω", np.r_[HAND[3:], HAND[:3]], right=HAND, **GIVEN),
    wrong(check_flexion_speeds, "deviation variable", *speeds(column=0), right=speeds()),
    wrong(check_flexion_speeds, "angular rates", *speeds(rows=slice(0, 3)), right=speeds()),
    wrong(check_flexion_speeds, "swapped", *speeds()[::-1]),
    wrong(check_flexion_speeds, "cm/rad", *(100 * np.array(speeds())), right=speeds()),
    wrong(check_singular_thetas, "misses one", [0.0]),
    wrong(check_singular_thetas, "in degrees", [0.0, 180.0]),
    wrong(check_singular_thetas, "still have rank 2", [np.pi / 2]),
]
