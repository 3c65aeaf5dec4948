"""The self-checks of the ellipsoid-joint chapter: right answers pass, stubs and wrong answers fail
with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_max_deviation,
    check_opensim_coordinates,
    check_sphere_point,
)
from answer_leaks import leaks
from mistakes import flat, wrong

from wristlib.joints import EllipsoidJoint, SphereJoint, wrist_q

RADII = (0.110, 0.0773, 0.0614)
R, TH, PH = 0.06, 1.1, -0.4
GRID = wrist_q(*np.meshgrid(np.linspace(-1.2, 1.0, 23), np.linspace(-0.4, 0.25, 14)))


def test_sphere_point_right_answer_passes(capsys):
    check_sphere_point(SphereJoint(R).position([TH, PH]), radius=R, theta=TH, phi=PH)
    assert "Correct" in capsys.readouterr().out


def test_sphere_point_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="p_sphere"):
        check_sphere_point(..., radius=R, theta=TH, phi=PH)


def test_sphere_point_wrong_answers_explain():
    right = SphereJoint(R).position([TH, PH])
    for answer, match in [(2 * right, "not on the sphere"),
                          (SphereJoint(R).position([TH + 0.2, PH]), "not the right point")]:
        with pytest.raises(ExerciseWrong, match=match) as err:
            check_sphere_point(answer, radius=R, theta=TH, phi=PH)
        assert not leaks(str(err.value), right)


def test_max_deviation_right_answer_passes(capsys):
    right = np.degrees(np.max(EllipsoidJoint(RADII, "sphere").normal_deviation(GRID)))
    check_max_deviation(right, radii=RADII, q_grid=GRID)
    assert "Correct" in capsys.readouterr().out


def test_max_deviation_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="max_deviation_deg"):
        check_max_deviation(..., radii=RADII, q_grid=GRID)


def test_max_deviation_wrong_answers_explain():
    right = np.degrees(np.max(EllipsoidJoint(RADII, "sphere").normal_deviation(GRID)))
    for answer, match in [(right + 1.0, "too large"), (right - 1.0, "too small")]:
        with pytest.raises(ExerciseWrong, match=match) as err:
            check_max_deviation(answer, radii=RADII, q_grid=GRID)
        assert err.value.mistake is None
        assert not leaks(str(err.value), right)


def _opensim_answer(flexion, deviation, spin=0.0):
    u = np.array([np.cos(deviation) * np.cos(flexion), np.cos(deviation) * np.sin(flexion),
                  np.sin(deviation)])
    return np.array([np.arctan2(-u[1], u[2]), np.arcsin(u[0]), spin])


def test_opensim_coordinates_right_answer_passes(capsys):
    for spin in (0.0, 0.7):  # q3 is free: any spin reaches the same point
        check_opensim_coordinates(_opensim_answer(0.5, -0.2, spin), radii=RADII, flexion=0.5,
                                  deviation=-0.2)
    assert capsys.readouterr().out.count("Correct") == 2


def test_opensim_coordinates_stub_is_not_done():
    with pytest.raises(ExerciseNotDone, match="q_opensim"):
        check_opensim_coordinates(..., radii=RADII, flexion=0.5, deviation=-0.2)


def test_opensim_coordinates_wrong_answers_explain():
    right = _opensim_answer(0.5, -0.2)
    with pytest.raises(ExerciseWrong) as err:
        check_opensim_coordinates(right + [0.1, 0, 0], radii=RADII, flexion=0.5, deviation=-0.2)
    assert "does not put the child origin at the target" in flat(str(err.value))
    assert "mm" not in str(err.value), "the size of the miss is not told"
    assert not leaks(str(err.value), right[:2])


P_RIGHT = SphereJoint(R).position([TH, PH])
SPHERE = {"radius": R, "theta": TH, "phi": PH}
DEVIATION = float(np.degrees(np.max(EllipsoidJoint(RADII, "sphere").normal_deviation(GRID))))
TILT = {"radii": RADII, "q_grid": GRID}
Q_RIGHT = _opensim_answer(0.5, -0.2)
OPENSIM = {"radii": RADII, "flexion": 0.5, "deviation": -0.2}

MISTAKES = [
    wrong(check_sphere_point, "swaps θ and φ", SphereJoint(R).position([PH, TH]),
          right=P_RIGHT, **SPHERE),
    wrong(check_sphere_point, "eq. (20) as printed",
          R * SphereJoint(1.0, "as_printed").rotation([TH, PH])[:, 1], right=P_RIGHT, **SPHERE),
    wrong(check_sphere_point, "latitude", R * np.array([np.cos(TH) * np.cos(PH),
                                                          np.cos(TH) * np.sin(PH), np.sin(TH)]),
          right=P_RIGHT, **SPHERE),
    wrong(check_sphere_point, "centimetres", 100 * P_RIGHT, right=P_RIGHT, **SPHERE),
    wrong(check_max_deviation, "in radians", np.radians(DEVIATION), right=DEVIATION, **TILT),
    wrong(check_max_deviation, "'radial' convention",
          float(np.degrees(np.max(EllipsoidJoint(RADII, "radial").normal_deviation(GRID)))),
          right=DEVIATION, **TILT),
    wrong(check_max_deviation, "the mean over the grid",
          float(np.degrees(np.mean(EllipsoidJoint(RADII, "sphere").normal_deviation(GRID)))),
          right=DEVIATION, **TILT),
    wrong(check_opensim_coordinates, "q1 and q2 swapped", Q_RIGHT[[1, 0, 2]], right=Q_RIGHT[:2],
          **OPENSIM),
    wrong(check_opensim_coordinates, "in degrees", np.degrees(Q_RIGHT), right=Q_RIGHT[:2],
          **OPENSIM),
    wrong(check_opensim_coordinates, "q1 has the wrong sign", Q_RIGHT * [-1, 1, 1],
          right=Q_RIGHT[:2], **OPENSIM),
]
