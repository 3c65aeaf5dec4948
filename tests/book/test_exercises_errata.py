"""The self-checks of the errata chapter: right answers pass, stubs and wrong answers do not.

A wrong answer's message must not leak the expected value: each test below checks that the
numbers of the right answer do not appear in the message.
"""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_cap_spheres,
    check_normal_claim,
    check_stray_angles,
    check_two_link_velocity,
)
from mistakes import flat, wrong

from wristlib import lie
from wristlib.fit import fit_sphere
from wristlib.joints import EllipseJoint


def assert_no_leak(message: str, values) -> None:
    for value in np.atleast_1d(np.asarray(values, dtype=float)):
        for digits in (3, 4, 6):
            assert f"{value:.{digits}f}" not in message
            assert f"{value:.{digits}g}" not in message


# --------------------------------------------------------------------------------------------
# Exercise 1


A, B, THETA = 2.0, 1.0, np.pi / 4
RIGHT_PRIME = float(np.arctan2(B * np.sin(THETA), A * np.cos(THETA)))
RIGHT_NORMAL = float(np.arctan2(A * np.sin(THETA), B * np.cos(THETA)))


def test_normal_claim_right_answer_passes(capsys):
    check_normal_claim(RIGHT_PRIME, RIGHT_NORMAL)
    assert "Correct" in capsys.readouterr().out
    check_normal_claim(RIGHT_PRIME + 2 * np.pi, RIGHT_NORMAL - 2 * np.pi)  # same angles


@pytest.mark.parametrize("answer", [(..., RIGHT_NORMAL), (RIGHT_PRIME, ...), (None, None)])
def test_normal_claim_stub_is_not_done(answer):
    with pytest.raises(ExerciseNotDone):
        check_normal_claim(*answer)


@pytest.mark.parametrize(
    ("answer", "says"),
    [
        ((np.arctan(-0.5), RIGHT_NORMAL), "`theta_prime` is too small"),
        ((RIGHT_PRIME, RIGHT_NORMAL + 0.1), "`normal_angle` is too large"),
        (("left", RIGHT_NORMAL), "one number"),
    ],
)
def test_normal_claim_wrong_answers(answer, says):
    with pytest.raises(ExerciseWrong) as info:
        check_normal_claim(*answer)
    assert says in flat(str(info.value))
    assert_no_leak(str(info.value), [RIGHT_PRIME, RIGHT_NORMAL])


def test_normal_claim_respects_other_problem_data():
    a, b, theta = 1.0, 3.0, 2.5  # second quadrant: only atan2 gets it
    prime = np.arctan2(b * np.sin(theta), a * np.cos(theta))
    normal = np.arctan2(a * np.sin(theta), b * np.cos(theta))
    check_normal_claim(prime, normal, a=a, b=b, theta=theta)
    with pytest.raises(ExerciseWrong):
        check_normal_claim(np.arctan(b * np.tan(theta) / a), normal, a=a, b=b, theta=theta)


# --------------------------------------------------------------------------------------------
# Exercise 2

XI1 = np.array([0.0, 0.0, 1.2, 0.05, 0.0, 0.0])
XI2 = np.array([0.7, -0.4, 0.0, 0.0, 0.03, 0.02])
T = 0.6


def right_v2() -> np.ndarray:
    G2 = lie.exp_se3(XI2 * T)
    return lie.adjoint(lie.inv_se3(G2)) @ XI1 + XI2


def test_two_link_right_answer_passes(capsys):
    check_two_link_velocity(right_v2(), XI1, XI2, T)
    assert "Correct" in capsys.readouterr().out


def test_two_link_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_two_link_velocity(..., XI1, XI2, T)


@pytest.mark.parametrize(
    ("wrong", "says"),
    [
        (lambda: right_v2() * 1.1, "not the right body twist"),
        (lambda: np.zeros(6), "too small"),
        (lambda: right_v2()[:3], "shape"),
    ],
)
def test_two_link_wrong_answers(wrong, says):
    with pytest.raises(ExerciseWrong) as info:
        check_two_link_velocity(wrong(), XI1, XI2, T)
    assert says in flat(str(info.value))
    assert_no_leak(str(info.value), right_v2())


# --------------------------------------------------------------------------------------------
# Exercise 3

RATIOS = np.array([1.0, 1.25, 1.5, 2.0, 3.0])
GRID = np.linspace(-np.pi / 2, np.pi / 2, 181)[:, None]


def stray_by_joints(ratios, grid=GRID) -> np.ndarray:
    out = []
    for k in ratios:
        radial = EllipseJoint(k, 1.0, orientation="radial").child_axis(grid)
        normal = EllipseJoint(k, 1.0, orientation="normal").child_axis(grid)
        cos = np.clip(np.sum(radial * normal, axis=-1), -1, 1)
        out.append(np.arccos(cos).max())
    return np.array(out)


def test_stray_right_answer_passes(capsys):
    check_stray_angles(RATIOS, stray_by_joints(RATIOS))
    assert "Correct" in capsys.readouterr().out


def test_stray_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_stray_angles(RATIOS, ...)
    with pytest.raises(ExerciseNotDone):
        check_stray_angles(..., ...)


@pytest.mark.parametrize(
    ("wrong", "says"),
    [
        (lambda: stray_by_joints(RATIOS)[:-1], "shape"),
        (lambda: np.zeros(len(RATIOS)), "a/b = 1.25, a/b = 1.5, a/b = 2 and a/b = 3 are too small"),
        (lambda: 2 * stray_by_joints(RATIOS), "too large"),
    ],
)
def test_stray_wrong_answers(wrong, says):
    with pytest.raises(ExerciseWrong) as info:
        check_stray_angles(RATIOS, wrong())
    assert says in flat(str(info.value))
    assert_no_leak(str(info.value), stray_by_joints(RATIOS)[1:])


def test_stray_rejects_bad_ratios():
    with pytest.raises(ExerciseWrong):
        check_stray_angles([0.5, 2.0], [0.1, 0.3])


# --------------------------------------------------------------------------------------------
# Exercise 4

RADII = np.array([0.110, 0.0773, 0.0614])
WIDTHS = np.radians([10.0, 40.0, 70.0])


def cap_fits(widths=WIDTHS, seed=7):
    rng = np.random.default_rng(seed)
    radius, centre_x = [], []
    for w in widths:
        u = rng.normal(size=(20000, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        u = u[u[:, 0] >= np.cos(w)][:3000]
        sphere = fit_sphere(u * RADII)
        radius.append(sphere.radius)
        centre_x.append(sphere.center[0])
    return np.array(radius), np.array(centre_x)


def test_cap_spheres_right_answer_passes(capsys):
    radius, centre_x = cap_fits()
    check_cap_spheres(WIDTHS, radius, centre_x)
    assert "Correct" in capsys.readouterr().out


def test_cap_spheres_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_cap_spheres(WIDTHS, ..., ...)


@pytest.mark.parametrize(
    ("wrong", "says"),
    [
        (lambda r, c: (r[:2], c), "shape"),
    ],
)
def test_cap_spheres_wrong_answers(wrong, says):
    radius, centre_x = cap_fits()
    with pytest.raises(ExerciseWrong) as info:
        check_cap_spheres(WIDTHS, *wrong(radius, centre_x))
    assert says in flat(str(info.value))
    assert_no_leak(str(info.value), np.r_[radius, centre_x])


def test_cap_spheres_rejects_unordered_widths():
    radius, centre_x = cap_fits()
    with pytest.raises(ExerciseWrong):
        check_cap_spheres(WIDTHS[::-1], radius, centre_x)


V2 = right_v2()
STRAY = stray_by_joints(RATIOS)
CAP_R, CAP_X = cap_fits()

MISTAKES = [
    wrong(check_normal_claim, "swapped", RIGHT_NORMAL, RIGHT_PRIME),
    wrong(check_normal_claim, "circle's normal angle θ", RIGHT_PRIME, THETA),
    wrong(check_normal_claim, "degrees", np.degrees(RIGHT_PRIME), np.degrees(RIGHT_NORMAL)),
    wrong(check_normal_claim, "off by π", RIGHT_PRIME, RIGHT_NORMAL + np.pi),
    wrong(check_two_link_velocity, "u1 + u2", XI1 + XI2, XI1, XI2, T, right=V2),
    wrong(check_two_link_velocity, "spatial twist",
          lie.adjoint(lie.exp_se3(XI1 * T) @ lie.exp_se3(XI2 * T)) @ V2, XI1, XI2, T, right=V2),
    wrong(check_two_link_velocity, "adjoint of G2;", lie.adjoint(lie.exp_se3(XI2 * T)) @ XI1
          + XI2, XI1, XI2, T, right=V2),
    wrong(check_two_link_velocity, "v before ω", np.r_[V2[3:], V2[:3]], XI1, XI2, T, right=V2),
    wrong(check_stray_angles, "degrees", RATIOS, np.degrees(STRAY), right=STRAY[1:]),
    wrong(check_stray_angles, "grid", RATIOS,
          stray_by_joints(RATIOS, np.linspace(-np.pi / 2, np.pi / 2, 10)[:, None]),
          right=STRAY[1:]),
    wrong(check_stray_angles, "cosines", RATIOS, np.cos(STRAY), right=STRAY[1:]),
    wrong(check_cap_spheres, "metres", WIDTHS, CAP_R * 100, CAP_X * 100,
          right=np.r_[CAP_R, CAP_X]),
    wrong(check_cap_spheres, "grow", WIDTHS, CAP_R[[0, 2, 1]], CAP_X, right=np.r_[CAP_R, CAP_X]),
    wrong(check_cap_spheres, "hand's side", WIDTHS, CAP_R, -CAP_X, right=np.r_[CAP_R, CAP_X]),
    wrong(check_cap_spheres, "curvature", WIDTHS, CAP_R + 0.05, CAP_X,
          right=np.r_[CAP_R, CAP_X]),
]
