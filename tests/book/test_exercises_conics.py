"""The self-checks of the conics chapter: right answers pass, stubs and wrong answers fail with
a hint that does not give the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import (
    ExerciseNotDone,
    ExerciseWrong,
    check_arc_fit,
    check_conic_constraint,
    check_noise_sweep,
    exercise_arc,
)
from _support.exercises.conics import EXERCISE_CONIC
from answer_leaks import leaks
from mistakes import flat, wrong

from wristlib import fit

A = np.array(EXERCISE_CONIC)
CONSTRAINT = float(A @ fit.ellipse_constraint_matrix() @ A)


def test_conic_constraint_right_answer_passes(capsys):
    check_conic_constraint(CONSTRAINT, "ellipse")
    assert "Correct" in capsys.readouterr().out


def test_conic_constraint_stub_is_not_done():
    with pytest.raises(ExerciseNotDone):
        check_conic_constraint(..., ...)
    with pytest.raises(ExerciseNotDone):
        check_conic_constraint(CONSTRAINT, ...)


@pytest.mark.parametrize(("value", "kind", "needle"), [
    (CONSTRAINT + 1.0, "ellipse", "`constraint_value` is too large"),
    (CONSTRAINT, "circle", "must be one of"),
])
def test_conic_constraint_wrong_answers_explain_without_leaking(value, kind, needle):
    with pytest.raises(ExerciseWrong) as err:
        check_conic_constraint(value, kind)
    assert needle in flat(str(err.value))
    assert not leaks(str(err.value), CONSTRAINT, ignore_units=False)


def test_arc_fit_right_answer_passes_for_any_setting(capsys):
    for noise, arc in ((0.05, 1.6), (0.2, 1.0)):
        ellipse = fit.fit_ellipse(exercise_arc(noise=noise, arc=arc))
        check_arc_fit(ellipse.semi_axes, ellipse.center, noise=noise, arc=arc)
    assert capsys.readouterr().out.count("Correct") == 2


def test_arc_fit_stub_and_wrong_answers():
    ellipse = fit.fit_ellipse(exercise_arc())
    with pytest.raises(ExerciseNotDone):
        check_arc_fit(..., ...)
    with pytest.raises(ExerciseWrong) as err:
        check_arc_fit(fit.fit_ellipse(exercise_arc(noise=0.0)).semi_axes, ellipse.center)
    assert not leaks(str(err.value), ellipse.semi_axes, ignore_units=False)
    with pytest.raises(ExerciseWrong, match="centre"):
        check_arc_fit(ellipse.semi_axes, ellipse.center + 0.1)
    # Answers for one setting fail the check of another: it recomputes.
    with pytest.raises(ExerciseWrong):
        check_arc_fit(ellipse.semi_axes, ellipse.center, noise=0.2)


NOISES = [0.0, 0.02, 0.05, 0.1, 0.2, 0.4]


def _sweep():
    kinds, rms = [], []
    for noise in NOISES:
        points = exercise_arc(noise=noise)
        kinds.append(fit.conic_type(fit.fit_conic(points)))
        rms.append(fit.fit_ellipse(points).rms)
    return kinds, rms


def test_noise_sweep_right_answer_passes(capsys):
    kinds, rms = _sweep()
    assert kinds[0] == "ellipse" and "hyperbola" in kinds  # the exercise has a point to make
    check_noise_sweep(kinds, rms, NOISES)
    assert "first turns into a hyperbola" in capsys.readouterr().out


def test_noise_sweep_stub_and_wrong_answers():
    kinds, rms = _sweep()
    with pytest.raises(ExerciseNotDone):
        check_noise_sweep(..., ..., NOISES)
    with pytest.raises(ExerciseNotDone):
        check_noise_sweep(kinds, ..., NOISES)
    with pytest.raises(ExerciseWrong, match="one entry per noise"):
        check_noise_sweep(kinds[:-1], rms, NOISES)
    wrong_kinds = list(kinds)
    wrong_kinds[-1] = "ellipse" if kinds[-1] != "ellipse" else "hyperbola"
    with pytest.raises(ExerciseWrong, match="wrong at noise level"):
        check_noise_sweep(wrong_kinds, rms, NOISES)
    with pytest.raises(ExerciseWrong) as err:
        check_noise_sweep(kinds, np.array(rms) * 2, NOISES)
    assert not leaks(str(err.value), rms, ignore_units=False)


ELLIPSE = fit.fit_ellipse(exercise_arc())
KINDS, RMS = _sweep()

MISTAKES = [
    wrong(check_conic_constraint, "wrong sign", -CONSTRAINT, "ellipse", right=CONSTRAINT),
    wrong(check_conic_constraint, "cross term as 2bxy", 4 * A[0] * A[2] - (A[1] / 2) ** 2,
          "ellipse", right=CONSTRAINT),
    wrong(check_conic_constraint, "‖a‖²", float(A @ A), "ellipse", right=CONSTRAINT),
    wrong(check_conic_constraint, "does not follow", CONSTRAINT, "hyperbola"),
    wrong(check_arc_fit, "wrong order", ELLIPSE.semi_axes[::-1], ELLIPSE.center,
          right=ELLIPSE.semi_axes),
    wrong(check_arc_fit, "full axis lengths", 2 * ELLIPSE.semi_axes, ELLIPSE.center,
          right=ELLIPSE.semi_axes),
    wrong(check_arc_fit, "true ellipse's", np.array([4.0, 1.5]),
          ELLIPSE.center, right=ELLIPSE.semi_axes),
    wrong(check_arc_fit, "x and y swapped", ELLIPSE.semi_axes, ELLIPSE.center[::-1],
          right=ELLIPSE.center),
    wrong(check_noise_sweep, "ellipse at every level", ["ellipse"] * len(NOISES), RMS, NOISES),
    wrong(check_noise_sweep, "mean squared", KINDS, np.square(RMS), NOISES, right=RMS),
    wrong(check_noise_sweep, "one entry per noise level", KINDS[:-1], RMS, NOISES),
]
