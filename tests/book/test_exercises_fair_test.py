"""Self-checks of the fair-test chapter's exercises: right passes, stub and wrong fail, and no
message gives the answer away."""

from __future__ import annotations

import numpy as np
import pytest
from _support.exercises import ExerciseNotDone, ExerciseWrong
from _support.exercises.fair_test import (
    check_heldout_sphere,
    check_long_radius_halfwidth,
    check_two_axis_misfit,
    narrow_flexion_range,
)
from answer_leaks import leaks
from mistakes import wrong

from wristlib.capture import hand_in_forearm
from wristlib.distance import distance_to_sphere
from wristlib.evaluate import block_folds, cross_validate
from wristlib.fit import ellipsoid_intervals, fit_ellipsoid, fit_sphere, refine_ellipsoid
from wristlib.synth import FLEXION_RANGE_RAD, simulate_capture


@pytest.fixture(scope="module")
def points():
    capture, _ = simulate_capture(mechanism="two_axis", duration_s=20.0, seed=11)
    return hand_in_forearm(capture)[0]


def test_heldout_sphere_right_wrong_and_stub(points, capsys):
    fold, k = 2, 5
    test = block_folds(len(points), k)[fold].test
    sphere = fit_sphere(points[~test])
    distance = distance_to_sphere(points[test], sphere)[0]
    right = np.sqrt(np.mean(distance**2))
    # the same number as cross_validate's record of that fold: the exercise is the library's
    record = cross_validate(points, block_folds(len(points), k), ("sphere",),
                            n_resamples=100)["sphere"].folds[fold]
    assert right == pytest.approx(record["heldout_rms"], rel=1e-12)
    check_heldout_sphere(right, points=points, fold=fold, k=k)
    assert "Correct" in capsys.readouterr().out
    with pytest.raises(ExerciseNotDone):
        check_heldout_sphere(..., points=points, fold=fold, k=k)
    with pytest.raises(ExerciseWrong, match="millimetres"):
        check_heldout_sphere(1000 * right, points=points, fold=fold, k=k)
    with pytest.raises(ExerciseWrong, match="fitted to") as err:
        check_heldout_sphere(sphere.rms, points=points, fold=fold, k=k)
    assert not leaks(str(err.value), right)
    on_all = distance_to_sphere(points[test], fit_sphere(points))[0]
    with pytest.raises(ExerciseWrong, match="block included"):
        check_heldout_sphere(np.sqrt(np.mean(on_all**2)), points=points, fold=fold, k=k)
    with pytest.raises(ExerciseWrong, match="mean absolute"):
        check_heldout_sphere(np.mean(np.abs(distance)), points=points, fold=fold, k=k)
    with pytest.raises(ExerciseWrong, match="too small") as err:
        check_heldout_sphere(0.5 * right, points=points, fold=fold, k=k)
    assert not leaks(str(err.value), right)


def test_narrowed_flexion_is_the_papers_scaled():
    low, high = narrow_flexion_range(0.5)
    assert (low, high) == pytest.approx((FLEXION_RANGE_RAD[0] / 2, FLEXION_RANGE_RAD[1] / 2))


def test_long_radius_halfwidth_right_and_wrong(capsys):
    fraction, seed = 0.5, 3
    capture, _ = simulate_capture(seed=seed, flexion_range_rad=narrow_flexion_range(fraction))
    pts, valid = hand_in_forearm(capture)
    radii = ellipsoid_intervals(pts[valid]).radii
    half = 500 * (radii[:, 1] - radii[:, 0])
    check_long_radius_halfwidth(half[0], fraction=fraction, seed=seed)
    out = capsys.readouterr().out
    assert "Correct" in out and "shorter arc" in out
    with pytest.raises(ExerciseNotDone):
        check_long_radius_halfwidth(None, fraction=fraction, seed=seed)
    with pytest.raises(ExerciseWrong, match="full width"):
        check_long_radius_halfwidth(2 * half[0], fraction=fraction, seed=seed)
    with pytest.raises(ExerciseWrong, match="metres"):
        check_long_radius_halfwidth(half[0] / 1000, fraction=fraction, seed=seed)
    with pytest.raises(ExerciseWrong, match="shorter radius") as err:
        check_long_radius_halfwidth(half[2], fraction=fraction, seed=seed)
    assert not leaks(str(err.value), half[0])
    paper, _ = simulate_capture(seed=seed)
    pts, valid = hand_in_forearm(paper)
    full = ellipsoid_intervals(pts[valid]).radii[0]
    # the check and the chapter's solution skip the bias correction: it moves an interval
    # by the estimated bias, leaving its width as it is
    uncorrected = ellipsoid_intervals(pts[valid], correct_bias=False).radii[0]
    assert np.ptp(uncorrected) == pytest.approx(np.ptp(full), rel=1e-12)
    assert not np.allclose(uncorrected, full, rtol=0, atol=1e-6), "the correction moves it"
    with pytest.raises(ExerciseWrong, match="full\nflexion|full flexion"):
        check_long_radius_halfwidth(500 * (full[1] - full[0]), fraction=fraction, seed=seed)
    with pytest.raises(ExerciseWrong, match="too small"):
        check_long_radius_halfwidth(-1.0, fraction=fraction, seed=seed)


def _path(offset_m, deviation_deg, noise_m):
    half = np.radians(deviation_deg)
    capture, _ = simulate_capture(mechanism="two_axis", noise_m=noise_m, offset_m=offset_m,
                                  deviation_range_rad=(-half, half), duration_s=20.0,
                                  rate_hz=30.0)
    pts, valid = hand_in_forearm(capture)
    return pts[valid]


def test_two_axis_misfit_right_and_wrong(capsys):
    offset, deviation, threshold = 0.024, 55.0, 1e-4
    clean = _path(offset, deviation, 0.0)
    right = refine_ellipsoid(clean, fit_ellipsoid(clean)).rms
    check_two_axis_misfit(right, offset_m=offset, deviation_deg=deviation, threshold_m=threshold)
    out = capsys.readouterr().out
    # measured: about 155 µm at 24 mm and ±55°, above 0.1 mm
    assert "Correct" in out and "above" in out
    with pytest.raises(ExerciseNotDone):
        check_two_axis_misfit(..., offset_m=offset, deviation_deg=deviation,
                              threshold_m=threshold)
    with pytest.raises(ExerciseWrong, match="give it in metres"):
        check_two_axis_misfit(1e6 * right, offset_m=offset, deviation_deg=deviation,
                              threshold_m=threshold)
    noisy = _path(offset, deviation, 0.0002)
    with pytest.raises(ExerciseWrong, match="noise_m=0.0") as err:
        check_two_axis_misfit(refine_ellipsoid(noisy, fit_ellipsoid(noisy)).rms,
                              offset_m=offset, deviation_deg=deviation, threshold_m=threshold)
    assert not leaks(str(err.value), right)
    with pytest.raises(ExerciseWrong, match="sphere"):
        check_two_axis_misfit(fit_sphere(clean).rms, offset_m=offset, deviation_deg=deviation,
                              threshold_m=threshold)
    with pytest.raises(ExerciseWrong, match="k = 4"):
        check_two_axis_misfit(fit_ellipsoid(clean).rms, offset_m=offset,
                              deviation_deg=deviation, threshold_m=threshold)


def test_two_axis_misfit_below_the_threshold_says_so(capsys):
    # the literature's 6 mm over the paper's deviation range is far below any threshold
    clean = _path(0.006, 20.0, 0.0)
    right = refine_ellipsoid(clean, fit_ellipsoid(clean)).rms
    check_two_axis_misfit(right, offset_m=0.006, deviation_deg=20.0, threshold_m=1e-4)
    assert "below" in capsys.readouterr().out


# the common wrong answers each check names (held to two or more by test_exercises_mistakes.py)
_CAPTURE, _ = simulate_capture(mechanism="two_axis", duration_s=20.0, seed=11)
_POINTS = hand_in_forearm(_CAPTURE)[0]
_BLOCK = {"points": _POINTS, "fold": 2, "k": 5}
_TEST = block_folds(len(_POINTS), 5)[2].test
_SPHERE = fit_sphere(_POINTS[~_TEST])
_HELD = np.sqrt(np.mean(distance_to_sphere(_POINTS[_TEST], _SPHERE)[0] ** 2))
_NARROW = {"fraction": 0.5, "seed": 3}
_PTS, _VALID = hand_in_forearm(simulate_capture(
    seed=3, flexion_range_rad=narrow_flexion_range(0.5))[0])
_RADII = ellipsoid_intervals(_PTS[_VALID]).radii
_HALF = 500 * (_RADII[:, 1] - _RADII[:, 0])
_MISFIT = {"offset_m": 0.024, "deviation_deg": 55.0, "threshold_m": 1e-4}
_CLEAN = _path(0.024, 55.0, 0.0)
_RIGHT = refine_ellipsoid(_CLEAN, fit_ellipsoid(_CLEAN)).rms

MISTAKES = [
    wrong(check_heldout_sphere, "in millimetres", 1000 * _HELD, right=_HELD, **_BLOCK),
    wrong(check_heldout_sphere, "frames it was fitted to", _SPHERE.rms, right=_HELD, **_BLOCK),
    wrong(check_heldout_sphere, "mean absolute distance",
          np.mean(np.abs(distance_to_sphere(_POINTS[_TEST], _SPHERE)[0])), right=_HELD,
          **_BLOCK),
    wrong(check_long_radius_halfwidth, "full width", 2 * _HALF[0], right=_HALF[0], **_NARROW),
    wrong(check_long_radius_halfwidth, "in metres", _HALF[0] / 1000, right=_HALF[0], **_NARROW),
    wrong(check_long_radius_halfwidth, "shorter radius", _HALF[2], right=_HALF[0], **_NARROW),
    wrong(check_two_axis_misfit, "in micrometres", 1e6 * _RIGHT, right=_RIGHT, **_MISFIT),
    wrong(check_two_axis_misfit, "sphere's RMS", fit_sphere(_CLEAN).rms, right=_RIGHT,
          **_MISFIT),
    wrong(check_two_axis_misfit, "algebraic (k = 4)", fit_ellipsoid(_CLEAN).rms, right=_RIGHT,
          **_MISFIT),
]
