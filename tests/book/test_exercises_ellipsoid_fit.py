"""The self-checks of the ellipsoid-fit chapter: right answers pass, stubs and wrong answers
fail with a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_cap_fits,
    check_flattest_ellipsoid,
    check_k4_value,
    exercise_cap,
)
from answer_leaks import leaks

from wristlib import fit
from wristlib.mesh import sample_surface

RADII_CM = np.array([11.0, 7.73, 6.14])


def _k4(radii):
    a = np.zeros(10)
    a[:3] = 1 / np.asarray(radii) ** 2
    a[9] = -1
    return float(a @ fit.constraint_matrix(4) @ a)


def test_k4_value_right_answer_passes(capsys):
    check_k4_value(_k4(RADII_CM), True)
    assert "Correct" in capsys.readouterr().out
    # A flat ellipsoid is not admissible, and the check knows.
    check_k4_value(_k4([10, 10, 4]), False, radii_cm=(10, 10, 4))


@pytest.mark.parametrize(("value", "needle"), [
    (-_k4(RADII_CM), "wrong sign"),
    (_k4(RADII_CM / 100), "metres"),
    (_k4(np.sqrt(RADII_CM)), "1/r instead"),
    (_k4(RADII_CM) * 1.5, "not 4J - I"),
])
def test_k4_value_wrong_answers_explain_without_leaking(value, needle):
    with pytest.raises(ExerciseWrong, match=needle) as err:
        check_k4_value(value, True)
    assert not leaks(str(err.value), _k4(RADII_CM), ignore_units=False)


def test_k4_value_stub_and_wrong_admissibility():
    with pytest.raises(ExerciseNotDone):
        check_k4_value(..., ...)
    with pytest.raises(ExerciseNotDone):
        check_k4_value(_k4(RADII_CM), ...)
    with pytest.raises(ExerciseWrong, match="admissible"):
        check_k4_value(_k4(RADII_CM), False)


def _cap_fits(half_angle_deg=45.0, noise_mm=0.5):
    points = exercise_cap(half_angle_deg=half_angle_deg, noise_mm=noise_mm)
    algebraic = fit.fit_ellipsoid(points)
    return algebraic.radii, fit.refine_ellipsoid(points, algebraic).radii


def test_cap_fits_right_answer_passes(capsys):
    check_cap_fits(*_cap_fits())
    check_cap_fits(*_cap_fits(90, 0.2), half_angle_deg=90, noise_mm=0.2)
    assert capsys.readouterr().out.count("Correct") == 2


def test_cap_fits_stub_and_wrong_answers():
    algebraic, refined = _cap_fits()
    with pytest.raises(ExerciseNotDone):
        check_cap_fits(..., ...)
    with pytest.raises(ExerciseNotDone):
        check_cap_fits(algebraic, ...)
    with pytest.raises(ExerciseWrong, match="cm or mm"):
        check_cap_fits(algebraic * 1000, refined)
    with pytest.raises(ExerciseWrong, match="refined radii"):
        check_cap_fits(refined, refined)
    with pytest.raises(ExerciseWrong) as err:
        check_cap_fits(algebraic, algebraic)
    assert not leaks(str(err.value), refined, ignore_units=False)
    with pytest.raises(ExerciseWrong):
        check_cap_fits(algebraic, refined, noise_mm=0.2)  # recomputed for the new setting


def _flat_fits(r1=0.10, r3=0.045):
    flat = fit.Ellipsoid(center=[0, 0, 0], radii=[r1, r1, r3], axes=np.eye(3))
    points = sample_surface(flat, 500, seed=2009)
    return fit.fit_ellipsoid(points).radii, fit.fit_ellipsoid(points, k="search").radii


def test_flattest_ellipsoid_right_answer_passes(capsys):
    k4, searched = _flat_fits()
    check_flattest_ellipsoid(0.05, k4, searched)
    out = capsys.readouterr().out
    assert "Correct" in out and "recovers" in out


def test_flattest_ellipsoid_stub_and_wrong_answers():
    k4, searched = _flat_fits()
    with pytest.raises(ExerciseNotDone):
        check_flattest_ellipsoid(..., ..., ...)
    with pytest.raises(ExerciseWrong, match="short radius"):
        check_flattest_ellipsoid(0.2, k4, searched)
    with pytest.raises(ExerciseWrong) as err:
        check_flattest_ellipsoid(0.04, k4, searched)
    assert not leaks(str(err.value), 0.05, ignore_units=False)
    with pytest.raises(ExerciseWrong, match="k4_radii"):
        check_flattest_ellipsoid(0.05, searched, searched)
    with pytest.raises(ExerciseNotDone):
        check_flattest_ellipsoid(0.05, k4, ...)
