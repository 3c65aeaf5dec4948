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
from mistakes import flat, wrong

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


def test_k4_value_accepts_what_the_chapter_prints(capsys):
    printed = float(f"{_k4(RADII_CM):.4g}")  # the "Correct" message's 0.0005509
    check_k4_value(printed, True)
    assert "Correct" in capsys.readouterr().out


def test_k4_value_an_unrecognised_answer_is_wrong_without_leaking():
    with pytest.raises(ExerciseWrong) as err:
        check_k4_value(_k4(RADII_CM) * 1.5, True)
    assert "`k4_value` is too large" in flat(str(err.value))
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
    with pytest.raises(ExerciseWrong) as err:
        check_cap_fits(algebraic, refined * 1.01)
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
    with pytest.raises(ExerciseWrong) as err:
        check_flattest_ellipsoid(0.04, k4, searched)
    assert not leaks(str(err.value), 0.05, ignore_units=False)
    with pytest.raises(ExerciseNotDone):
        check_flattest_ellipsoid(0.05, k4, ...)


K4 = _k4(RADII_CM)
ALGEBRAIC, REFINED = _cap_fits()
FLAT_K4, FLAT_SEARCH = _flat_fits()

MISTAKES = [
    wrong(check_k4_value, "wrong sign", -K4, True, right=K4),
    wrong(check_k4_value, "in metres", _k4(RADII_CM / 100), True, right=K4),
    wrong(check_k4_value, "in millimetres", _k4(RADII_CM * 10), True, right=K4),
    wrong(check_k4_value, "1/r where", _k4(np.sqrt(RADII_CM)), True, right=K4),
    wrong(check_k4_value, "radii themselves", _k4(1 / np.sqrt(RADII_CM)), True, right=K4),
    wrong(check_k4_value, "at least 4 significant digits", float(f"{K4:.2g}"), True, right=K4),
    wrong(check_k4_value, "does not match the sign", K4, False),
    wrong(check_cap_fits, "millimetres", ALGEBRAIC * 1000, REFINED, right=ALGEBRAIC),
    wrong(check_cap_fits, "centimetres", ALGEBRAIC * 100, REFINED, right=ALGEBRAIC),
    wrong(check_cap_fits, "are the refined radii", REFINED, ALGEBRAIC, right=ALGEBRAIC),
    wrong(check_cap_fits, "has not been applied", ALGEBRAIC, ALGEBRAIC, right=REFINED),
    wrong(check_cap_fits, "true radii", np.array([0.110, 0.0773, 0.0614]), REFINED,
          right=ALGEBRAIC),
    wrong(check_flattest_ellipsoid, "short radius", 0.2, FLAT_K4, FLAT_SEARCH, right=0.05),
    wrong(check_flattest_ellipsoid, "centimetres", 5.0, FLAT_K4, FLAT_SEARCH, right=0.05),
    wrong(check_flattest_ellipsoid, "swapped", 0.05, FLAT_SEARCH, FLAT_K4, right=FLAT_K4),
    wrong(check_flattest_ellipsoid, "k=\"search\"", 0.05, FLAT_K4, FLAT_K4, right=FLAT_SEARCH),
]
