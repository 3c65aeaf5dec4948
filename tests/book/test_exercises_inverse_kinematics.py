"""The self-checks of the inverse-kinematics chapter: right answers pass, stubs and wrong
answers fail with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_closest_point,
    check_dls_step,
    check_hollow_depth,
    check_noise_study,
)
from _support.exercises.inverse_kinematics import HOLLOW_DEPTHS, HOLLOW_WIDTH, _central_inside
from answer_leaks import leaks

from wristlib import ik, lie
from wristlib.capture import hand_in_forearm
from wristlib.fit import Ellipsoid, fit_ellipsoid, fit_sphere, refine_ellipsoid
from wristlib.joints import NEUTRAL_Q, EllipsoidJoint, SphereJoint, wrist_q
from wristlib.synth import segment_mask, simulate_capture

RADII = np.array([0.110, 0.0773, 0.0614])
AXES = lie.exp_so3(np.array([0.1, -0.2, 0.15]))
CENTER = np.array([0.135, 0.018, 0.004])
WRIST = EllipsoidJoint(RADII, G0=lie.se3(AXES, CENTER))
ELLIPSOID = Ellipsoid(center=CENTER, radii=RADII, axes=AXES)



def section5(capture, truth):
    """The chapter's pipeline, with the IK: both joints track the flexion–extension frames."""
    points, valid = hand_in_forearm(capture)
    E = refine_ellipsoid(points[valid], fit_ellipsoid(points[valid]))
    S = fit_sphere(points[valid])
    wrist = EllipsoidJoint(E.radii, G0=lie.se3(E.axes, E.center))
    ball = SphereJoint(S.radius, G0=lie.se3(E.axes, S.center))
    frames = segment_mask(truth, "flexion_extension") & valid
    t = points[frames]
    return (np.asarray(truth.flexion_rad)[frames], ik.signed_error(wrist, ik.track(wrist, t), t),
            ik.signed_error(ball, ik.track(ball, t), t))


# exercise 1 -----------------------------------------------------------------------------------

Q = wrist_q(0.4, -0.1)
TARGET = WRIST.position(NEUTRAL_Q) + np.array([0.0, 0.004, -0.003])
GIVEN = {"joint": WRIST, "q": Q, "target": TARGET, "damping": 0.05}


def dls(J, lam, e, scaled=True):
    JtJ = J.T @ J
    s = np.trace(JtJ) / 2 if scaled else 1.0
    return np.linalg.solve(JtJ + lam * s * np.eye(2), J.T @ e)


G, S = WRIST.G(Q), WRIST.S(Q)
J = G[:3, :3] @ S[3:]
E_VEC = TARGET - G[:3, 3]
STEP = dls(J, 0.05, E_VEC)


def test_dls_right_answer_passes(capsys):
    check_dls_step(STEP, **GIVEN)
    assert "Correct" in capsys.readouterr().out


def test_dls_step_lowers_the_error():
    """The exercise's claim: the damped step brings the child origin nearer the target."""
    before = np.linalg.norm(TARGET - WRIST.position(Q))
    after = np.linalg.norm(TARGET - WRIST.position(Q + STEP))
    assert after < before


def test_dls_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_dls_step(..., **GIVEN)


@pytest.mark.parametrize(("wrong", "match"), [
    (dls(S[3:], 0.05, E_VEC), "child's frame"),
    (dls(J, 0.0, E_VEC), "Gauss–Newton"),
    (dls(J, 0.05, -E_VEC), "away from the target"),
    (dls(J, 0.05, E_VEC, scaled=False), "units"),
    (STEP * 2, "not the damped"),
    (np.zeros(3), "shape"),
])
def test_dls_wrong_answers(wrong, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_dls_step(wrong, **GIVEN)
    assert not leaks(str(info.value), STEP)


# exercise 2 -----------------------------------------------------------------------------------

OUTSIDE = WRIST.position(wrist_q(0.3, 0.1)) + 0.01 * WRIST.surface_normal(wrist_q(0.3, 0.1))
SOLVED = ik.solve(WRIST, OUTSIDE)


def test_closest_right_answer_passes(capsys):
    check_closest_point(float(SOLVED.error), SOLVED.position, target=OUTSIDE, ellipsoid=ELLIPSOID)
    assert "Correct" in capsys.readouterr().out


def test_closest_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_closest_point(..., SOLVED.position, target=OUTSIDE, ellipsoid=ELLIPSOID)
    with pytest.raises(ExerciseNotDone):
        check_closest_point(0.01, ..., target=OUTSIDE, ellipsoid=ELLIPSOID)


@pytest.mark.parametrize(("error", "closest", "match"), [
    (-float(SOLVED.error), SOLVED.position, "negative"),
    (float(ik.solve(WRIST, OUTSIDE, max_iterations=1).error), SOLVED.position, "converge"),
    (float(SOLVED.error), OUTSIDE, "target itself"),
    (float(SOLVED.error), SOLVED.position + 1e-4, "not the nearest"),
    ("far", SOLVED.position, "one number"),
])
def test_closest_wrong_answers(error, closest, match):
    with pytest.raises(ExerciseWrong, match=match) as info:
        check_closest_point(error, closest, target=OUTSIDE, ellipsoid=ELLIPSOID)
    assert not leaks(str(info.value), SOLVED.position)


# exercises 3 and 4: the studies ---------------------------------------------------------------

NOISE, SEED = 0.001, 7


@pytest.fixture(scope="module")
def noise_answer():
    _, e, s = section5(*simulate_capture(noise_m=NOISE, seed=SEED))
    return float(np.sqrt(np.mean(e**2))), float(np.sqrt(np.mean(s**2)))


def test_noise_right_answer_passes(noise_answer, capsys):
    check_noise_study(*noise_answer, noise_m=NOISE, seed=SEED)
    assert "Correct" in capsys.readouterr().out


def test_noise_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_noise_study(..., 0.001, noise_m=NOISE, seed=SEED)


def test_noise_wrong_answers(noise_answer):
    e, s = noise_answer
    for wrong, match in [((s, e), "swapped"), ((1000 * e, 1000 * s), "millimetres"),
                         ((e * 1.2, s), "differ")]:
        with pytest.raises(ExerciseWrong, match=match) as info:
            check_noise_study(*wrong, noise_m=NOISE, seed=SEED)
        assert not leaks(str(info.value), noise_answer)


def central_inside(depth):
    flexion, e, s = section5(*simulate_capture(depression_depth_m=depth,
                                               depression_width_rad=HOLLOW_WIDTH, seed=2009))
    central = np.abs(flexion) < np.radians(15)
    return np.mean(e[central]) < 0 and np.mean(s[central]) < 0


def test_hollow_right_answer_passes(capsys):
    # the check decides with exact distances; the student decides with the IK, as the chapter
    # does: the IK must agree at the first depth found and at the one before it
    inside = [_central_inside(d, HOLLOW_WIDTH, 2009) for d in HOLLOW_DEPTHS]
    k = inside.index(True)
    assert k > 0, "the list should start with depths too shallow to matter"
    assert central_inside(HOLLOW_DEPTHS[k]) and not central_inside(HOLLOW_DEPTHS[k - 1])
    check_hollow_depth(HOLLOW_DEPTHS[k])
    assert "Correct" in capsys.readouterr().out


def test_hollow_stub_and_wrong_answers():
    with pytest.raises(ExerciseNotDone):
        check_hollow_depth(...)
    with pytest.raises(ExerciseWrong, match="not inside both"):
        check_hollow_depth(0.002)
    with pytest.raises(ExerciseWrong, match="shallower"):
        check_hollow_depth(HOLLOW_DEPTHS[-1])
    with pytest.raises(ExerciseWrong, match="one of the depths"):
        check_hollow_depth(0.007)
    with pytest.raises(ExerciseWrong, match="does put"):
        check_hollow_depth(None)
    check_hollow_depth(None, depths=(0.0, 0.001))  # none deep enough: None is right
