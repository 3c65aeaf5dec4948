"""The Section 5 experiment: both joints from the fits, tracked or measured by exact distance."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wristlib import section5
from wristlib.capture import read_capture
from wristlib.fit import Ellipsoid, Sphere
from wristlib.joints import NEUTRAL_Q
from wristlib.synth import load_truth

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture(scope="module")
def book_capture():
    return read_capture(DATA / "wrist_capture.csv"), load_truth(DATA / "wrist_capture_truth.json")


@pytest.fixture(scope="module")
def runs(book_capture):
    return (section5.reproduce(*book_capture),
            section5.reproduce(*book_capture, method="distance"))


def test_tracked_distances_are_the_exact_distances(runs):
    tracked, exact = runs
    assert len(tracked.targets) == 1200  # the 20 s flexion–extension segment at 60 Hz
    np.testing.assert_allclose(tracked.signed_ellipsoid, exact.signed_ellipsoid, atol=1e-9)
    np.testing.assert_allclose(tracked.signed_sphere, exact.signed_sphere, atol=1e-9)


def test_the_ellipsoid_follows_flexion_better_than_the_ball(runs):
    tracked, _ = runs
    rms = [np.sqrt(np.mean(tracked.signed_ellipsoid ** 2)),
           np.sqrt(np.mean(tracked.signed_sphere ** 2))]
    assert rms[0] < 0.5e-3 < 1e-3 < rms[1]  # noise level against a shape error
    assert np.ptp(np.degrees(tracked.flexion)) > 120


def test_joints_share_the_ellipsoid_axes_and_sit_on_their_fits():
    axes = np.linalg.qr(np.random.default_rng(3).normal(size=(3, 3)))[0]
    axes *= np.sign(np.linalg.det(axes))
    ellipsoid = Ellipsoid(center=[0.13, 0.02, 0.0], radii=[0.11, 0.0773, 0.0614], axes=axes)
    sphere = Sphere(center=[0.16, 0.02, 0.0], radius=0.07)
    wrist, ball = section5.joints_from_fits(ellipsoid, sphere)
    np.testing.assert_allclose(wrist.position(NEUTRAL_Q),
                               ellipsoid.center + ellipsoid.radii[0] * ellipsoid.axes[:, 0],
                               atol=1e-15)
    np.testing.assert_allclose(ball.position(NEUTRAL_Q),
                               sphere.center + sphere.radius * ellipsoid.axes[:, 0], atol=1e-15)


def test_bad_input_says_what_is_wrong(book_capture):
    with pytest.raises(ValueError, match="method must be one of 'ik', 'distance'"):
        section5.reproduce(*book_capture, method="exact")
    with pytest.raises(ValueError, match="needs an Ellipsoid and a Sphere"):
        section5.joints_from_fits(Sphere(center=[0, 0, 0], radius=1.0),
                                  Sphere(center=[0, 0, 0], radius=1.0))
