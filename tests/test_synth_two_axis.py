"""The second ground truth of wristlib.synth: a two-axis wrist, and its data/ files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wristlib.capture import hand_in_forearm, read_capture
from wristlib.cli import main
from wristlib.errors import WristlibError
from wristlib.fit import fit_sphere, refine_ellipsoid
from wristlib.synth import (
    SEGMENT_NAMES,
    TWO_AXIS_LEVER_M,
    TWO_AXIS_OFFSET_M,
    TWO_AXIS_SKEW_RAD,
    CaptureTruth,
    TwoAxisTruth,
    hand_path,
    load_truth,
    segment_mask,
    simulate_capture,
)


@pytest.fixture(scope="module")
def two_axis():
    return simulate_capture(mechanism="two_axis")


@pytest.fixture(scope="module")
def clean_two_axis():
    return simulate_capture(mechanism="two_axis", noise_m=0.0)


def test_the_default_mechanism_is_unchanged():
    a_capture, a_truth = simulate_capture(duration_s=5.0)
    b_capture, b_truth = simulate_capture(duration_s=5.0, mechanism="ellipsoid")
    for name in a_capture.names:
        np.testing.assert_array_equal(a_capture.marker(name), b_capture.marker(name))
    assert isinstance(b_truth, CaptureTruth) and "mechanism" not in b_truth


def test_two_axis_truth_has_mechanism_axes_offset_angles_and_segments(two_axis):
    capture, truth = two_axis
    assert isinstance(truth, TwoAxisTruth) and truth["mechanism"] == "two_axis"
    assert capture.n_frames == truth.n_frames == 3600
    assert [seg["name"] for seg in truth.segments] == list(SEGMENT_NAMES)
    assert truth.flexion_rad.shape == truth.deviation_rad.shape == (3600,)
    assert truth.offset_m == TWO_AXIS_OFFSET_M
    assert truth.axes_angle_rad == pytest.approx(np.pi / 2 - TWO_AXIS_SKEW_RAD)
    # the common perpendicular of the two lines is the offset
    n = np.cross(truth.flexion_axis, truth.deviation_axis)
    gap = truth.deviation_axis_point - truth.flexion_axis_point
    assert abs(gap @ n) / np.linalg.norm(n) == pytest.approx(TWO_AXIS_OFFSET_M, abs=1e-12)
    # the marker at rest is as far from the flexion axis as the lever
    v = truth.marker_rest - truth.flexion_axis_point
    assert np.linalg.norm(v - (v @ truth.flexion_axis) * truth.flexion_axis) == pytest.approx(
        TWO_AXIS_LEVER_M, abs=1e-12)
    assert segment_mask(truth, "circumduction").sum() == 25 * 60  # 35 s to the last frame


def test_the_same_seed_gives_the_same_protocol_as_the_ellipsoid(two_axis):
    _, ellipsoid_truth = simulate_capture()
    _, truth = two_axis
    np.testing.assert_array_equal(truth.flexion_rad, ellipsoid_truth.flexion_rad)
    np.testing.assert_array_equal(truth.deviation_rad, ellipsoid_truth.deviation_rad)
    np.testing.assert_allclose(hand_path(truth)[0], hand_path(ellipsoid_truth)[0], atol=1e-15)


def test_the_forearm_frame_recovers_the_noise_free_path(clean_two_axis):
    capture, truth = clean_two_axis
    points, valid = hand_in_forearm(capture)
    assert valid.all()
    np.testing.assert_allclose(points, hand_path(truth), atol=1e-12)


def test_the_two_axis_path_is_nearly_an_ellipsoid(clean_two_axis):
    """What the two-axis truth can show: its path is not a sphere, and barely not an ellipsoid.

    Measured: the refined ellipsoid fits the noise-free path to 1.6 µm RMS, the sphere to
    107 µm; the noise leaves about 300 µm in the forearm frame.
    """
    capture, truth = clean_two_axis
    points, _ = hand_in_forearm(capture)
    ellipsoid, sphere = refine_ellipsoid(points), fit_sphere(points)
    assert 1e-7 < ellipsoid.rms < 5e-6
    assert 5e-5 < sphere.rms < 2e-4
    noisy, _ = hand_in_forearm(simulate_capture(mechanism="two_axis")[0])
    assert refine_ellipsoid(noisy).rms > 50 * ellipsoid.rms


def test_no_offset_and_perpendicular_axes_is_a_sphere():
    capture, truth = simulate_capture(mechanism="two_axis", noise_m=0.0, offset_m=0.0,
                                      skew_rad=0.0, duration_s=10.0)
    points, _ = hand_in_forearm(capture)
    assert fit_sphere(points).rms < 1e-12


def test_soft_tissue_and_dropouts_work_for_both_mechanisms():
    capture, truth = simulate_capture(mechanism="two_axis", soft_tissue_m=0.002,
                                      dropout_fraction=0.05, duration_s=10.0)
    assert truth.soft_tissue_m == 0.002 and sum(capture.dropouts().values()) > 0


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"mechanism": "hinge"}, "mechanism must be one of"),
    ({"mechanism": "two_axis", "radii_m": (0.1, 0.08, 0.06)}, "describe the ellipsoid"),
    ({"mechanism": "two_axis", "depression_depth_m": 0.002}, "describe the ellipsoid"),
    ({"offset_m": 0.01}, "describe the two-axis wrist"),
    ({"mechanism": "two_axis", "offset_m": 6.0}, "millimetres or degrees"),
    ({"mechanism": "two_axis", "skew_rad": 5.0}, "millimetres or degrees"),
    ({"mechanism": "two_axis", "offset_m": float("nan")}, "finite"),
])
def test_bad_mechanism_parameters_are_refused(kwargs, message):
    with pytest.raises(WristlibError, match=message):
        simulate_capture(duration_s=1.0, **kwargs)


def test_a_malformed_two_axis_truth_is_refused(two_axis, tmp_path):
    data = two_axis[1].to_dict()
    del data["flexion_axis"]
    (tmp_path / "a.json").write_text(json.dumps(data))
    with pytest.raises(WristlibError, match="lacks the field"):
        load_truth(tmp_path / "a.json")
    data = two_axis[1].to_dict() | {"flexion_axis": [0.0, 0.0, 2.0]}
    (tmp_path / "b.json").write_text(json.dumps(data))
    with pytest.raises(WristlibError, match="unit vector"):
        load_truth(tmp_path / "b.json")


@pytest.mark.parametrize("spelling", ["two-axis", "two_axis"])
def test_the_cli_accepts_both_spellings(spelling, tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["simulate", "--mechanism", spelling, "--duration-s", "2", str(out)]) == 0
    assert json.loads((tmp_path / "c_truth.json").read_text())["mechanism"] == "two_axis"


def test_the_cli_refuses_two_axis_options_for_the_ellipsoid(tmp_path, capsys):
    assert main(["simulate", "--offset-mm", "4", str(tmp_path / "c.csv")]) == 1
    assert "--mechanism two-axis" in capsys.readouterr().err
    assert not (tmp_path / "c.csv").exists()


def test_the_cli_passes_offset_and_skew_in_mm_and_degrees(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert main(["simulate", "--mechanism", "two-axis", "--offset-mm", "3", "--skew-deg", "10",
                 "--duration-s", "2", str(out)]) == 0
    truth = load_truth(tmp_path / "c_truth.json")
    assert truth.offset_m == pytest.approx(0.003)
    assert truth.axes_angle_rad == pytest.approx(np.deg2rad(80))


def test_shipped_two_axis_capture_reads_back(repo):
    capture = read_capture(repo / "data" / "wrist_capture_two_axis.csv")
    truth = load_truth(repo / "data" / "wrist_capture_two_axis_truth.json")
    assert isinstance(truth, TwoAxisTruth) and capture.n_frames == truth.n_frames
    assert "two-axis" in capture.description
