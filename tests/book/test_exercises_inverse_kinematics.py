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
from mistakes import flat, wrong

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


@pytest.mark.parametrize(("answer", "match"), [
    (STEP * 2, "not the right damped step"),
    (np.zeros(3), "shape"),
])
def test_dls_wrong_answers(answer, match):
    with pytest.raises(ExerciseWrong) as info:
        check_dls_step(answer, **GIVEN)
    assert match in flat(str(info.value))
    assert not leaks(str(info.value), STEP)


def own_test(step, J_used=J) -> bool:
    """The exercise's own test of the step, as the chapter's solution makes it: J agrees with
    a central difference of ``position``, the step zeroes the gradient of the damped model
    ‖e − JΔq‖² + λ s ‖Δq‖², and the child origin comes nearer the target."""
    h = 1e-6
    J_fd = np.column_stack([(WRIST.position(Q + d) - WRIST.position(Q - d)) / (2 * h)
                            for d in h * np.eye(2)])
    scale = np.trace(J_used.T @ J_used) / 2
    gradient = J_used.T @ (J_used @ step - E_VEC) + 0.05 * scale * step
    nearer = np.linalg.norm(TARGET - WRIST.position(Q + step)) < np.linalg.norm(E_VEC)
    return bool(np.allclose(J_used, J_fd, atol=1e-8) and nearer
                and np.allclose(gradient, 0, atol=1e-10 * np.linalg.norm(J_used.T @ E_VEC)))


def test_dls_the_exercises_own_test_refuses_the_wrong_steps():
    """"Nearer the target" alone passes every wrong step below (the undamped one gets nearer
    than the right one); the exercise's tightened test passes only the right step."""
    assert own_test(STEP)
    wrongs = {"frame": (dls(S[3:], 0.05, E_VEC), S[3:]), "undamped": (dls(J, 0.0, E_VEC), J),
              "unscaled": (dls(J, 0.05, E_VEC, scaled=False), J)}
    for step, _ in wrongs.values():
        assert np.linalg.norm(TARGET - WRIST.position(Q + step)) < np.linalg.norm(E_VEC)
    for name, (step, J_used) in wrongs.items():
        assert not own_test(step, J_used), name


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
    (float(ik.solve(WRIST, OUTSIDE, max_iterations=1).error), SOLVED.position, "converged"),
    (float(SOLVED.error), SOLVED.position + 1e-4, "not the right point"),
    ("far", SOLVED.position, "one number"),
])
def test_closest_wrong_answers(error, closest, match):
    with pytest.raises(ExerciseWrong) as info:
        check_closest_point(error, closest, target=OUTSIDE, ellipsoid=ELLIPSOID)
    assert match in flat(str(info.value))
    assert not leaks(str(info.value), SOLVED.position)
    assert not leaks(str(info.value), float(SOLVED.error))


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
    for answer, match in [((s, e), "swapped"), ((1000 * e, 1000 * s), "millimetres"),
                          ((e * 1.2, s), "`rms_ellipsoid` is too large")]:
        with pytest.raises(ExerciseWrong) as info:
            check_noise_study(*answer, noise_m=NOISE, seed=SEED)
        assert match in flat(str(info.value))
        assert not leaks(str(info.value), noise_answer)
    check_noise_study(float(f"{e:.3g}"), float(f"{s:.3g}"), noise_m=NOISE, seed=SEED)


def central_inside(depth):
    flexion, e, s = section5(*simulate_capture(depression_depth_m=depth,
                                               depression_width_rad=HOLLOW_WIDTH, seed=2009))
    central = np.abs(flexion) < np.radians(15)
    return np.mean(e[central]) < 0 and np.mean(s[central]) < 0


def test_hollow_right_answer_passes(capsys):
    # the check decides with exact distances, as the chapter's solution does
    # (reproduce(..., method="distance")); tracking with the IK must agree with them at the
    # first depth found and at the one before it
    # depth by depth up to the first inside, as the check goes (the deeper ones are not needed)
    k = next(i for i, d in enumerate(HOLLOW_DEPTHS) if _central_inside(d, HOLLOW_WIDTH, 2009))
    assert k > 0, "the list should start with depths too shallow to matter"
    assert central_inside(HOLLOW_DEPTHS[k]) and not central_inside(HOLLOW_DEPTHS[k - 1])
    check_hollow_depth(HOLLOW_DEPTHS[k])
    assert "Correct" in capsys.readouterr().out


def test_hollow_stub_and_wrong_answers():
    with pytest.raises(ExerciseNotDone):
        check_hollow_depth(...)
    with pytest.raises(ExerciseWrong, match="not inside both"):
        check_hollow_depth(0.002)
    check_hollow_depth(None, depths=(0.0, 0.001))  # none deep enough: None is right


def _noise_answer():
    _, e, s = section5(*simulate_capture(noise_m=NOISE, seed=SEED))
    return np.array([np.sqrt(np.mean(e**2)), np.sqrt(np.mean(s**2))]), e, s


NOISE_RIGHT, NOISE_E, NOISE_S = _noise_answer()
DISTANCE = float(SOLVED.error)
STUDY = {"noise_m": NOISE, "seed": SEED}
CLOSEST = {"target": OUTSIDE, "ellipsoid": ELLIPSOID}

MISTAKES = [
    wrong(check_dls_step, "child's frame", dls(S[3:], 0.05, E_VEC), right=STEP, **GIVEN),
    wrong(check_dls_step, "Gauss–Newton", dls(J, 0.0, E_VEC), right=STEP, **GIVEN),
    wrong(check_dls_step, "away from the target", dls(J, 0.05, -E_VEC), right=STEP, **GIVEN),
    wrong(check_dls_step, "depends on the units", dls(J, 0.05, E_VEC, scaled=False),
          right=STEP, **GIVEN),
    wrong(check_closest_point, "in millimetres", 1000 * DISTANCE, SOLVED.position,
          right=DISTANCE, **CLOSEST),
    wrong(check_closest_point, "negative", -DISTANCE, SOLVED.position, right=DISTANCE,
          **CLOSEST),
    wrong(check_closest_point, "target itself", DISTANCE, OUTSIDE, right=SOLVED.position,
          **CLOSEST),
    wrong(check_noise_study, "swapped", *NOISE_RIGHT[::-1], **STUDY),
    wrong(check_noise_study, "millimetres", *(1000 * NOISE_RIGHT), right=NOISE_RIGHT, **STUDY),
    wrong(check_noise_study, "mean absolute", float(np.mean(np.abs(NOISE_E))),
          float(np.mean(np.abs(NOISE_S))), right=NOISE_RIGHT, **STUDY),
    wrong(check_hollow_depth, "shallower one", HOLLOW_DEPTHS[-1]),
    wrong(check_hollow_depth, "one of the depths", 0.007),
    wrong(check_hollow_depth, "None", None),
    wrong(check_hollow_depth, "millimetres", 1000 * HOLLOW_DEPTHS[2]),
]
