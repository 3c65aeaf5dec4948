"""What the hand path determines of the ellipsoid (wristlib.identifiability), and the fits to
use instead, on points made here and on the real arm captures."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wristlib.capture import read_capture
from wristlib.errors import WristlibError, WristlibWarning
from wristlib.fit import FitError
from wristlib.identifiability import diagnose, fit_radius_held, fit_with_prior
from wristlib.markersets import hand_points, resolve

RADII = np.array([0.11, 0.0773, 0.0614])  # the paper's, m


def _on_ellipsoid(flexion_deg, deviation_deg, n=400, noise=0.2e-3, seed=1):
    """Points of the paper's ellipsoid over a patch of the given spans (degrees), noisy."""
    rng = np.random.default_rng(seed)
    a = np.radians(rng.uniform(-flexion_deg / 2, flexion_deg / 2, n))
    b = np.radians(rng.uniform(-deviation_deg / 2, deviation_deg / 2, n))
    direction = np.column_stack([np.sin(a) * np.cos(b), np.sin(b), np.cos(a) * np.cos(b)])
    return direction * RADII + rng.normal(scale=noise, size=(n, 3))


def test_a_well_covered_ellipsoid_is_identified_and_the_prior_changes_little():
    points = _on_ellipsoid(200, 120)
    report = diagnose(points)
    assert report.unidentified == [] and report.coverage > 0.2
    # The scatter about the sphere stands in for the noise; on a surface far from a sphere it
    # is mostly misfit, which makes the z-scores conservative (here 3.4 to 10).
    assert report.curvature_z.min() > 3
    fitted = fit_with_prior(points, radius_m=0.08, log_sd=1.0)
    # The data pin each radius to well under a millimetre; a weak prior moves them by < 2 %.
    np.testing.assert_allclose(np.sort(fitted.radii)[::-1], RADII, rtol=0.02)
    assert fitted.method.startswith("MAP") and "converged" not in fitted.method


def test_a_small_patch_leaves_radii_unidentified_and_says_which():
    points = _on_ellipsoid(30, 10, noise=0.5e-3)
    report = diagnose(points)
    # At the pole of the shortest axis, the curvature across the patch's short span is the
    # one the data leave free (z 1.3, against 23 and 67 for the others).
    assert report.unidentified == ["tangent 2"]
    assert report.coverage < 0.05 and report.spans_deg[0] > report.spans_deg[1]
    assert report.condition > 1e3
    text = report.summary()
    assert "not identified" in text and "tangent 2" in text
    held = fit_radius_held(points, radius_m=0.0614)
    assert "held at 61.4 mm (not estimated)" in held.method
    assert np.isclose(held.radii, 0.0614, rtol=1e-9).any()


def test_bad_points_and_arguments_are_refused():
    with pytest.raises(WristlibError, match="shape"):
        diagnose(np.zeros((10, 2)))
    with pytest.raises(FitError, match="at least 9 points"):
        diagnose(np.full((20, 3), np.nan))
    with pytest.raises(WristlibError, match="radius_m must be a finite number > 0"):
        fit_radius_held(_on_ellipsoid(40, 20), radius_m=-1.0)
    with pytest.raises(WristlibError, match="log_sd must be a finite number > 0"):
        fit_with_prior(_on_ellipsoid(40, 20), radius_m=0.08, log_sd=0.0)


def _arm(real_captures, name, side):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        capture = read_capture(real_captures / name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)
        points, valid = hand_points(capture, resolve(capture, "plugingait", side))
    return points[valid]


@pytest.mark.parametrize(("name", "side"), [("biomechzoo_hockey_ti003.c3d", "R"),
                                            ("biomechzoo_hockey_ti003.c3d", "L"),
                                            ("kinematics_tennis_serve.c3d", "R")])
def test_the_real_arm_captures_do_not_determine_the_radius_along_the_normal(real_captures,
                                                                           name, side):
    report = diagnose(_arm(real_captures, name, side))
    # Measured: 2.9-6.3 % of the directions, curvature z of the normal 0.3-0.6.
    assert report.coverage < 0.1 and report.curvature_z[2] < 1
    assert "normal" in report.unidentified and report.condition > 1e4
