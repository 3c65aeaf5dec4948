"""The fair test (wristlib.evaluate): the two-axis fit, and held-out errors with intervals."""

from __future__ import annotations

import numpy as np
import pytest

from wristlib.capture import hand_in_forearm
from wristlib.evaluate import (
    TwoAxisFitError,
    TwoAxisUndetermined,
    fit_two_axis,
    two_axis_distance,
)
from wristlib.fit import FitError, fit_sphere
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
    assert fit.axes_angle == pytest.approx(truth.axes_angle_rad, abs=1e-9)
    # The fitted angles put the fitted joint's marker on every captured point.
    np.testing.assert_allclose(fit.joint.position(fit.angles), points, atol=1e-8)


def test_the_ellipsoid_truth_is_not_a_two_axis_surface():
    """Measured: on the noise-free ellipsoid truth the two-axis fit leaves 1.29 mm RMS (the
    sphere 1.65 mm), and warns that it ended where its axes are not determined."""
    capture, _ = simulate_capture(noise_m=0.0, duration_s=20.0, rate_hz=30.0)
    points, _ = hand_in_forearm(capture)
    with pytest.warns(TwoAxisUndetermined, match="do not determine the two axes"):
        fit = fit_two_axis(points)
    assert 1e-3 < fit.rms < fit_sphere(points).rms


def test_a_fit_that_has_not_converged_says_so(wide):
    points, _, _ = wide
    with pytest.raises(TwoAxisFitError, match="did not converge in"):
        fit_two_axis(points, max_nfev=2)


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
