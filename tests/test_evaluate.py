"""The fair test (wristlib.evaluate): the two-axis fit, and held-out errors with intervals."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wristlib.capture import hand_in_forearm
from wristlib.evaluate import (
    FitError,
    WristlibWarning,
    fit_two_axis,
    two_axis_distance,
)
from wristlib.fit import fit_sphere, refine_ellipsoid
from wristlib.synth import simulate_capture

#: A two-axis wrist the marker's path determines: a large offset, a tilted deviation axis and
#: a wide deviation range (±69°), noise-free, so that the fit has to be exact.
WIDE = dict(mechanism="two_axis", noise_m=0.0, offset_m=0.03, skew_rad=0.3,
            deviation_range_rad=(-1.2, 1.2), duration_s=20.0, rate_hz=30.0)


@pytest.fixture(scope="module")
def wide():
    capture, truth = simulate_capture(**WIDE)
    points, _ = hand_in_forearm(capture)
    return points, truth, fit_two_axis(points)


def test_on_exact_data_the_fit_recovers_the_surface_and_the_flexion_axis(wide):
    points, truth, fit = wide
    assert fit.rms < 1e-9
    joint = fit.joint
    assert abs(joint.flexion_axis @ truth.flexion_axis) == pytest.approx(1.0, abs=1e-9)
    # the fitted flexion axis is the true line: the true axis point lies on it
    v = truth.flexion_axis_point - joint.flexion_axis_point
    assert np.linalg.norm(v - (v @ joint.flexion_axis) * joint.flexion_axis) < 1e-8
    # every true posture is reached by the fitted joint: distance of the path to its surface
    distance, _ = two_axis_distance(points, fit)
    assert np.max(distance) < 1e-8


def test_on_exact_data_the_fit_recovers_the_offset_and_the_angle_of_the_axes(wide):
    points, truth, fit = wide
    assert fit.offset == pytest.approx(truth.offset_m, abs=1e-9)
    # An axis and its reverse, with the angle negated, are the same joint: compare the lines.
    def line_angle(angle):
        return min(angle, np.pi - angle)

    assert line_angle(fit.axes_angle) == pytest.approx(line_angle(truth.axes_angle_rad), abs=1e-9)
    # The fitted angles put the fitted joint's marker on every captured point.
    np.testing.assert_allclose(fit.joint.position(fit.angles), points, atol=1e-8)


def test_the_ellipsoid_truth_is_not_a_two_axis_surface():
    """Measured: on the noise-free ellipsoid truth the two-axis fit leaves 1.29 mm RMS (the
    sphere 1.65 mm), and warns that it ended where its axes are not determined."""
    capture, _ = simulate_capture(noise_m=0.0, duration_s=20.0, rate_hz=30.0)
    points, _ = hand_in_forearm(capture)
    with pytest.warns(WristlibWarning, match="do not determine the two axes"):
        fit = fit_two_axis(points)
    assert 1e-3 < fit.rms < fit_sphere(points).rms


def test_a_fit_that_has_not_converged_says_so(wide):
    points, _, _ = wide
    with pytest.raises(FitError, match="did not converge in"):
        fit_two_axis(points, max_nfev=2)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from wristlib import evaluate  # noqa: E402


@settings(max_examples=20)
@given(st.integers(0, 10_000))
def test_the_points_geometry_jacobian_is_the_derivative_of_the_point(seed):
    """The analytic ∂p/∂(c1, a1, c2, a2, m0) against central differences of the point.

    Twenty random geometries of seven postures each: a wrong term of the Jacobian shows at
    almost every random geometry, so a larger budget would only repeat the finding."""
    rng = np.random.default_rng(seed)
    geometry = [rng.normal(size=3) for _ in range(5)]
    angles = rng.uniform(-1.5, 1.5, size=(7, 2))
    analytic = evaluate._point_geometry_jacobian(geometry, angles)
    flat = np.concatenate(geometry)
    h = 1e-6
    for k in range(15):
        step = np.zeros(15)
        step[k] = h
        plus = evaluate._point_and_tangents(np.split(flat + step, 5), angles)[0]
        minus = evaluate._point_and_tangents(np.split(flat - step, 5), angles)[0]
        np.testing.assert_allclose(analytic[..., k], (plus - minus) / (2 * h), atol=1e-7)


def test_on_the_papers_protocol_the_fit_ends_without_an_error():
    """The two-axis capture's protocol (20 s at 30 Hz): its path is micrometres from an
    ellipsoid, so the fit moves along a nearly flat valley. It converges (measured: in about
    220 evaluations, beyond the 200 it was once limited to); it may instead
    stop where its sum of squares no longer moves, with a warning that the axes are not
    determined. Either way it fits the surface to the noise, as the ellipsoid does."""
    capture, truth = simulate_capture(mechanism="two_axis", duration_s=20.0, rate_hz=30.0)
    points, _ = hand_in_forearm(capture)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)
        fit = fit_two_axis(points)
    assert fit.rms < 1.05 * refine_ellipsoid(points).rms


def test_a_fit_whose_sum_of_squares_stops_moving_is_stopped_with_a_warning(monkeypatch, wide):
    """With the stall window shortened to 3 evaluations and the threshold raised to a million
    residual variances, any fit counts as stalled: the warning names it, and the best
    parameters evaluated are returned."""
    monkeypatch.setattr(evaluate, "STALL_WINDOW", 3)
    monkeypatch.setattr(evaluate, "STALL_FRACTION", 1e6)
    with pytest.warns(WristlibWarning, match="stopped after"):
        fit = fit_two_axis(wide[0])
    assert np.isfinite(fit.rms)


#: Two geometries of the two-axis surface on the ice-hockey shot: the one its fit reached before
#: the closest points were searched from the profile, and one on the way between the fits of
#: the capture and of the capture nudged by 1e-13 m, where the deviation circle passes close
#: to the flexion axis and the profile folds.
HOCKEY_GEOMETRIES = {
    "old fit": ([0.06068712395908335, 0.005672378857615894, -0.025147805853548658],
                [0.7169680467365718, 0.40323180054057534, 0.568648340357686],
                [0.09583681466169733, -0.03196829907564359, -0.07713202868173451],
                [-0.6831652514590606, 0.2893682106806939, 0.6704858520851368],
                [0.10072127820481147, -0.061184348806226585, -0.059546136657760915]),
    "folded profile": ([0.06292065472478264, -0.005233559398207719, -0.03157273206615012],
                       [0.6091905817795605, -0.69361734102322, -0.3844240097899174],
                       [0.041041564620316155, -0.02132077372519837, -0.07427244750052334],
                       [0.3509865542199017, 0.2832290277638216, 0.8925187710008123],
                       [-0.011592679054348964, 0.0031150905882335778, -0.06132851545883458]),
}


@pytest.mark.parametrize("geometry", HOCKEY_GEOMETRIES)
def test_the_distance_is_to_the_nearest_point_of_the_surface(real_captures, geometry):
    """On a real capture (an ice-hockey shot's hand marker): a million points of the surface
    sampled on a grid of (α, β), and no frame's distance exceeds the nearest sample's.
    (At the old fit's geometry a closest-point solve started from each axis's turn alone ended
    at seven frames on a farther stationary point, up to 3.5 mm farther. On the folded
    profile, starts from the nearest 5° profile points that are nearer than their neighbours
    ended at one frame 0.42 mm away instead of 0.19 mm: its profile's two minima, 0.17 rad
    apart in β, hold one such point between them, 0.09 µm nearer than the next.)"""
    from scipy.spatial import cKDTree

    from wristlib.capture import read_capture
    from wristlib.joints import TwoAxisJoint

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)  # its drop-outs, reported on reading
        capture = read_capture(real_captures / "biomechzoo_hockey_ti003.c3d")
    points, valid = hand_in_forearm(capture, forearm=("RFRM", "RWRA", "RWRB"), hand="RFIN")
    joint = TwoAxisJoint(*HOCKEY_GEOMETRIES[geometry])
    fit = evaluate.TwoAxisFit(joint, None, 0.0, 0.0, int(valid.sum()), 0, None)
    distance, _ = two_axis_distance(points[valid], fit)
    grid = np.linspace(-np.pi, np.pi, 1000, endpoint=False)
    samples = joint.position(np.stack(np.meshgrid(grid, grid), axis=-1).reshape(-1, 2))
    nearest, _ = cKDTree(samples).query(points[valid])
    assert np.max(distance - nearest) < 1e-12


@pytest.mark.slow
def test_the_fit_does_not_follow_the_rounding_of_its_input(repo):
    """A nudge of 1e-15 m (about 10 units in the last place) of every coordinate of the
    two-axis capture: the fit stops in the same flat valley and keeps the same start. Measured:
    its distances move by 9e-13 m and its axes' angle by 7e-8 rad, where a choice of the
    better start by any difference of their sums of squares (1e-12 of it) swapped starts and
    moved the angle by 0.1 rad and the marker at rest by 50 mm."""
    from wristlib.capture import read_capture

    points, valid = hand_in_forearm(read_capture(repo / "data" / "wrist_capture_two_axis.csv"))
    points = points[valid]
    nudged = points + 1e-15 * np.random.default_rng(1).standard_normal(points.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)  # it stalls, as documented
        fit, again = fit_two_axis(points), fit_two_axis(nudged)
    assert abs(fit.axes_angle - again.axes_angle) < 1e-6
    assert np.linalg.norm(fit.joint.marker_rest - again.joint.marker_rest) < 1e-6
    np.testing.assert_allclose(two_axis_distance(points, again)[0],
                               two_axis_distance(points, fit)[0], rtol=0, atol=1e-11)


@pytest.mark.parametrize(("points", "message"), [
    (np.zeros((5, 3)), "at least"),
    (np.ones((20, 2)), "shape"),
])
def test_bad_points_are_refused(points, message):
    with pytest.raises(FitError, match=message):
        fit_two_axis(points)


def test_bad_max_nfev_is_refused(wide):
    with pytest.raises(FitError, match="max_nfev"):
        fit_two_axis(wide[0], max_nfev=0)


# held-out evaluation ---------------------------------------------------------------------------

from wristlib.evaluate import (  # noqa: E402
    Fold,
    WristlibError,
    block_folds,
    cross_validate,
    segment_folds,
)

QUICK = ("sphere", "ellipsoid_k4", "ellipsoid")


@pytest.fixture(scope="module")
def book():
    capture, truth = simulate_capture()
    points, valid = hand_in_forearm(capture)
    return capture, truth, points


def test_blocks_are_contiguous_disjoint_and_cover_every_frame():
    folds = block_folds(103, 5)
    assert len(folds) == 5
    stacked = np.stack([f.test for f in folds])
    np.testing.assert_array_equal(stacked.sum(axis=0), 1)
    for fold in folds:
        idx = np.flatnonzero(fold.test)
        assert np.all(np.diff(idx) == 1) and 20 <= len(idx) <= 21


@pytest.mark.parametrize("k", [1, 0, 104, 2.5, True])
def test_a_bad_number_of_blocks_is_refused(k):
    with pytest.raises(WristlibError, match="folds"):
        block_folds(103, k)


def test_segment_folds_are_the_truths_segments(book):
    capture, truth, _ = book
    folds = segment_folds(truth.segments, capture.time)
    assert [f.name for f in folds] == [s["name"] for s in truth.segments]
    assert [int(f.test.sum()) for f in folds] == [1200, 900, 1500]


def test_segment_folds_without_segments_say_what_to_do():
    with pytest.raises(WristlibError, match="contiguous blocks"):
        segment_folds([], np.arange(10.0))


@pytest.mark.parametrize("scheme", ["segments", "blocks"])
def test_on_the_ellipsoid_capture_the_ellipsoid_beats_the_ball_beyond_the_intervals(book, scheme):
    """Measured (segments): ellipsoid 0.530 mm [0.459, 0.594], sphere 2.006 mm [1.877, 2.135].

    The two-axis model is left out here: its fit takes minutes on 3600 frames.
    """
    capture, truth, points = book
    folds = (segment_folds(truth.segments, capture.time) if scheme == "segments"
             else block_folds(len(points), 5))
    scores = cross_validate(points, folds, QUICK)
    sphere, ellipsoid = scores["sphere"], scores["ellipsoid"]
    assert not sphere.unidentified_folds and not ellipsoid.unidentified_folds
    assert ellipsoid.heldout_rms_ci[1] < sphere.heldout_rms_ci[0]
    for score in scores.values():
        low, high = score.heldout_rms_ci
        assert low < score.heldout_rms < high
        # held-out frames are never fitted better than the frames a fit saw, on average
        assert score.heldout_rms >= 0.99 * score.fit_rms


def test_on_the_two_axis_capture_the_ball_extrapolates_best(book):
    """What the two-axis truth shows under segment folds (measured): its nearly spherical
    surface (0.1 mm from a sphere, 1.6 µm from an ellipsoid) is extrapolated to a left-out
    movement best by the 4-parameter ball, 0.343 mm, against 0.547 mm for the 9-parameter
    refined ellipsoid, whose extra freedom bends away where it saw no frame."""
    capture, truth = simulate_capture(mechanism="two_axis")
    points, _ = hand_in_forearm(capture)
    scores = cross_validate(points, segment_folds(truth.segments, capture.time), QUICK)
    assert scores["sphere"].heldout_rms_ci[1] < scores["ellipsoid"].heldout_rms_ci[0]


def test_a_fold_with_too_few_training_frames_is_unidentified_not_averaged(book):
    points = book[2][:100]
    first = np.zeros(100, dtype=bool)
    first[:97] = True
    folds = [Fold("most", first), Fold("rest", ~first)]
    with pytest.warns(UserWarning, match="only 1 sub-blocks"):
        score = cross_validate(points, folds, ("sphere",))["sphere"]
    assert score.unidentified_folds == ["most"]
    assert "training frames" in score.folds[0]["reason"]
    assert score.heldout_rms == pytest.approx(score.folds[1]["heldout_rms"])


def test_dropped_frames_are_left_out_of_fits_and_scores():
    capture, truth = simulate_capture(dropout_fraction=0.1, duration_s=20.0, rate_hz=30.0)
    points, valid = hand_in_forearm(capture)
    points = np.where(valid[:, None], points, np.nan)
    folds = segment_folds(truth.segments, capture.time)
    with pytest.warns(UserWarning, match="sub-blocks"):  # 20 s give few 1 s blocks per fold
        score = cross_validate(points, folds, ("sphere",), block_frames=60)["sphere"]
    assert sum(f["frames"] for f in score.folds) == int(valid.sum())
    assert np.isfinite(score.heldout_rms)


def test_the_interval_is_deterministic(book):
    points = book[2]
    folds = block_folds(len(points), 5)
    a = cross_validate(points, folds, ("sphere",), seed=3)["sphere"]
    b = cross_validate(points, folds, ("sphere",), seed=3)["sphere"]
    assert a.heldout_rms_ci == b.heldout_rms_ci


@pytest.mark.parametrize(("folds", "kwargs", "message"), [
    ("one", {}, "at least two folds"),
    ("overlap", {}, "overlap"),
    ("short", {}, "masks"),
    ("blocks", {"models": ("ball",)}, "unknown model"),
    ("blocks", {"n_resamples": 10}, "n_resamples"),
])
def test_bad_cross_validations_are_refused(book, folds, kwargs, message):
    points = book[2][:300]
    chosen = {"one": [Fold("all", np.ones(300, bool))],
              "overlap": [Fold("a", np.ones(300, bool)), Fold("b", np.ones(300, bool))],
              "short": block_folds(299, 3), "blocks": block_folds(300, 3)}[folds]
    with pytest.raises(WristlibError, match=message):
        cross_validate(points, chosen, **({"models": ("sphere",)} | kwargs))
