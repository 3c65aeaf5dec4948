"""The simulated capture and its ground truth (wristlib.synth) and the data/ folder."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wristlib.capture import forearm_frame, hand_in_forearm, read_capture
from wristlib.cli import main
from wristlib.errors import WristlibError
from wristlib.synth import (
    DEFAULT_SEED,
    PAPER_RADII_M,
    SEGMENT_NAMES,
    CaptureTruth,
    TwoAxisTruth,
    hand_path,
    hand_surface,
    load_truth,
    save_truth,
    segment_mask,
    simulate_capture,
)


@pytest.fixture(scope="module")
def default():
    return simulate_capture()


@pytest.fixture(scope="module")
def clean():
    """The default capture without measurement noise."""
    return simulate_capture(noise_m=0.0)


def _ellipsoid_level(points, truth):
    """(x - c)^T A diag(r)^-2 A^T (x - c): 1 on the ellipsoid, below 1 inside."""
    local = (points - truth.center) @ truth.axes / truth.radii
    return np.sum(local**2, axis=-1)


def test_default_capture_is_the_papers_protocol(default):
    capture, truth = default
    assert capture.names == ["q1", "q2", "q3", "p"]
    assert capture.n_frames == 3600 and capture.rate_hz == 60.0
    np.testing.assert_allclose(capture.time[[0, -1]], [0.0, 3599 / 60])
    np.testing.assert_array_equal(truth.radii, PAPER_RADII_M)
    assert truth.noise_m == 2e-4 and truth.seed == DEFAULT_SEED
    assert sum(capture.dropouts().values()) == 0


def test_truth_has_the_contracted_fields_by_key_and_attribute(default):
    _, truth = default
    for key in ("center", "axes", "radii", "noise_m", "seed", "rate_hz", "segments",
                "flexion_rad", "deviation_rad"):
        assert key in truth
        assert truth[key] is getattr(truth, key)
    assert truth["center"].shape == (3,) and truth["axes"].shape == (3, 3)
    np.testing.assert_allclose(truth.axes.T @ truth.axes, np.eye(3), atol=1e-12)
    assert np.linalg.det(truth.axes) == pytest.approx(1.0)
    with pytest.raises(KeyError, match="no field 'centre'"):
        truth["centre"]
    assert truth.flexion_rad.shape == truth.deviation_rad.shape == (3600,)


def test_without_noise_eq_1_recovers_the_true_path_exactly(clean):
    capture, truth = clean
    points, valid = hand_in_forearm(capture)
    assert valid.all()
    # Only rounding separates the two: the forearm frame of the true markers is the truth's.
    np.testing.assert_allclose(points, hand_path(truth), atol=1e-12)
    np.testing.assert_allclose(_ellipsoid_level(points, truth), 1.0, atol=1e-10)


def test_the_true_forearm_markers_define_the_truth_frame(clean):
    _, truth = clean
    R, origin = forearm_frame(*(truth.forearm_markers[m] for m in ("q1", "q2", "q3")))
    np.testing.assert_allclose(R, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(origin, 0.0, atol=1e-15)


def test_the_forearm_moves_in_the_laboratory_so_eq_1_matters(clean):
    capture, truth = clean
    q1 = capture.marker("q1")
    assert np.ptp(q1, axis=0).max() > 0.05  # metres of travel
    R, _ = forearm_frame(capture.marker("q1"), capture.marker("q2"), capture.marker("q3"))
    relative = np.einsum("ij,nkj->nik", R[0], R)  # R_0 R_n^T
    angles = np.degrees(np.arccos(np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    assert angles.max() > 15
    # In the laboratory, the hand marker is far from the ellipsoid: only eq. (1) puts it on.
    lab_level = _ellipsoid_level(capture.marker("p"), truth)
    assert np.abs(lab_level - 1).max() > 10


def test_still_forearm_is_a_fixed_frame():
    capture, _ = simulate_capture(forearm_motion=0.0, noise_m=0.0, duration_s=5)
    assert np.ptp(capture.marker("q1"), axis=0).max() == 0.0


def test_motion_reaches_the_papers_ranges_in_its_segments(default):
    _, truth = default
    alpha, beta = np.degrees(truth.flexion_rad), np.degrees(truth.deviation_rad)
    # The envelope is 1 at the peaks of the cycles, so the ends of the ranges are reached.
    assert alpha.min() == pytest.approx(-70, abs=0.05)
    assert alpha.max() == pytest.approx(60, abs=0.05)
    assert beta.min() == pytest.approx(-25, abs=0.05)
    assert beta.max() == pytest.approx(15, abs=0.05)
    names = [seg["name"] for seg in truth.segments]
    assert names == list(SEGMENT_NAMES)
    starts = [seg["start_s"] for seg in truth.segments]
    stops = [seg["stop_s"] for seg in truth.segments]
    assert starts[0] == 0 and stops[-1] == 60 and starts[1:] == stops[:-1]
    masks = [segment_mask(truth, name) for name in names]
    np.testing.assert_array_equal(np.sum(masks, axis=0), 1)  # every frame in exactly one
    flexion = masks[0]
    # The flexion segment is flexion: its deviation stays within the 3° crosstalk.
    assert np.abs(beta[flexion]).max() <= 3 + 1e-9
    assert np.ptp(alpha[flexion]) > 125
    # The deviation segment is deviation, and circumduction combines both.
    assert np.abs(alpha[masks[1]]).max() <= 3 + 1e-9 and np.ptp(beta[masks[1]]) > 35
    assert np.ptp(alpha[masks[2]]) > 125 and np.ptp(beta[masks[2]]) > 35
    with pytest.raises(WristlibError, match="no segment 'rest'"):
        segment_mask(truth, "rest")


def test_motion_is_smooth_across_segment_boundaries(clean):
    _, truth = clean
    # At 60 Hz a wrist that is continuous moves well under 5° between frames.
    assert np.degrees(np.abs(np.diff(truth.flexion_rad))).max() < 5
    assert np.degrees(np.abs(np.diff(truth.deviation_rad))).max() < 5


def test_noise_has_the_requested_standard_deviation(default, clean):
    noisy, _ = default
    still, _ = clean
    residual = np.concatenate([noisy.marker(m) - still.marker(m) for m in noisy.names])
    # 43 200 samples: the sample s.d. is within 2 % of the truth with overwhelming probability.
    assert residual.std() == pytest.approx(2e-4, rel=0.02)
    assert abs(residual.mean()) < 1e-5


def test_random_streams_are_independent_and_seeded(default):
    capture, _ = default
    gappy, truth = simulate_capture(dropout_fraction=0.1)
    present = ~gappy.missing("p")
    np.testing.assert_array_equal(gappy.marker("p")[present], capture.marker("p")[present])
    again, _ = simulate_capture()
    np.testing.assert_array_equal(again.marker("p"), capture.marker("p"))
    other, _ = simulate_capture(seed=7)
    assert np.abs(other.marker("p") - capture.marker("p")).max() > 1e-4
    assert truth.dropout_fraction == 0.1


@settings(max_examples=10)
@given(st.floats(0.01, 0.5))
def test_dropouts_cover_exactly_the_requested_share_in_runs(fraction):
    capture, _ = simulate_capture(duration_s=10, dropout_fraction=fraction, noise_m=0)
    for name, count in capture.dropouts().items():
        assert count == round(fraction * capture.n_frames)
        assert np.isnan(capture.marker(name)[capture.missing(name)]).all()


def test_soft_tissue_moves_markers_by_at_most_its_amplitude(clean):
    still, truth = clean
    soft, _ = simulate_capture(noise_m=0.0, soft_tissue_m=0.005)
    slide = np.stack([np.linalg.norm(soft.marker(m) - still.marker(m), axis=1)
                      for m in still.names])
    assert slide.max() <= 0.005 + 1e-12 and slide.max() > 0.002
    points, _ = hand_in_forearm(soft)
    error = np.linalg.norm(points - hand_path(truth), axis=1)
    assert error.max() > 0.003  # the artefact reaches p' through eq. (1)


def test_central_depression_pushes_the_middle_of_the_range_inwards():
    capture, truth = simulate_capture(noise_m=0.0, depression_depth_m=0.004)
    level = _ellipsoid_level(hand_path(truth), truth)
    assert level.max() <= 1 + 1e-12 and level.min() < 0.95
    middle = truth.depression_center_rad
    at_middle = hand_surface(truth, middle[0], middle[1])
    plain = hand_surface(CaptureTruth.from_dict({**truth.to_dict(), "depression_depth_m": 0.0}),
                         middle[0], middle[1])
    assert np.linalg.norm(at_middle - plain) == pytest.approx(0.004, rel=1e-9)
    points, _ = hand_in_forearm(capture)
    np.testing.assert_allclose(points, hand_path(truth), atol=1e-12)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"duration_s": 0}, "duration_s"),
        ({"rate_hz": -60}, "rate_hz"),
        ({"duration_s": 0.1}, "at least 10"),
        ({"radii_m": (0.1, -0.05, 0.06)}, "radii_m"),
        ({"radii_m": (0.1, 0.05)}, "radii_m"),
        ({"center_m": (0, 0)}, "center_m"),
        ({"axes": np.diag([1.0, 1.0, -1.0])}, "rotation"),
        ({"axes": np.ones((3, 3))}, "rotation"),
        ({"flexion_range_rad": (0.2, 1.0)}, "neutral inside"),
        ({"deviation_range_rad": (-2.0, 0.2)}, "neutral inside"),
        ({"noise_m": -1e-4}, "noise_m"),
        ({"noise_m": float("nan")}, "noise_m"),
        ({"soft_tissue_m": -1}, "soft_tissue_m"),
        ({"dropout_fraction": 1.0}, "below 1"),
        ({"depression_depth_m": 0.07}, "smaller than the smallest radius"),
        ({"depression_width_rad": 0}, "depression_width_rad"),
        ({"forearm_motion": 5}, "turn over"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_out_of_range_parameters_are_refused(options, message):
    with pytest.raises(WristlibError, match=message):
        simulate_capture(**options)
    assert issubclass(WristlibError, ValueError)


@pytest.mark.parametrize(("mechanism", "kind"), [("ellipsoid", CaptureTruth),
                                              ("two_axis", TwoAxisTruth)])
def test_truth_survives_json(tmp_path, mechanism, kind):
    """Both truths read back field for field (merged with the two-axis round trip)."""
    _, truth = simulate_capture(mechanism=mechanism, duration_s=10.0)
    back = load_truth(save_truth(tmp_path / "t.json", truth))
    assert isinstance(back, kind)
    for key in truth.keys():
        if isinstance(truth[key], np.ndarray):
            np.testing.assert_array_equal(back[key], truth[key], err_msg=key)
        elif key == "forearm_markers":
            assert truth[key].keys() == back[key].keys()
            for name in truth[key]:
                np.testing.assert_array_equal(back[key][name], truth[key][name])
        else:
            assert back[key] == truth[key], key


def test_a_truth_file_that_is_not_one_says_so(tmp_path):
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(WristlibError, match="not JSON"):
        load_truth(tmp_path / "bad.json")
    (tmp_path / "short.json").write_text('{"center": [0, 0, 0]}')
    with pytest.raises(WristlibError, match="lacks the field"):
        load_truth(tmp_path / "short.json")
    with pytest.raises(WristlibError, match="no truth file"):
        load_truth(tmp_path / "none.json")


@pytest.mark.parametrize("target", ["data/wrist_capture.csv", "data/wrist_capture_two_axis.csv"])
def test_data_folder_is_what_the_documented_command_makes(repo, tmp_path, capsys, target):
    """Each shipped capture and truth is what data/README.md's command makes (merged with the
    two-axis twin of this test)."""
    text = (repo / "data" / "README.md").read_text()
    commands = re.findall(rf"^wristlib simulate .* {re.escape(target)}$", text, re.MULTILINE)
    assert len(commands) == 1, f"data/README.md must give exactly one command that makes {target}"
    argv = shlex.split(commands[0])[1:]
    out = tmp_path / Path(target).name
    assert main(argv[:-1] + [str(out)]) == 0
    made, shipped = out.read_text().splitlines(), (repo / target).read_text().splitlines()
    assert made[:6] == shipped[:6]  # comment header and column names, exactly
    assert len(made) == len(shipped) == 3600 + 6
    # Same numbers to the printed precision: 7 decimals in metres (one unit of the last place
    # allows a different libm to round a last digit the other way).
    a = np.array([row.split(",") for row in made[6:]], dtype=float)
    b = np.array([row.split(",") for row in shipped[6:]], dtype=float)
    np.testing.assert_allclose(a, b, atol=1.01e-7, rtol=0)
    truth_name = Path(target).stem + "_truth.json"
    made_truth = json.loads((tmp_path / truth_name).read_text())
    shipped_truth = json.loads((repo / "data" / truth_name).read_text())
    assert list(made_truth) == list(shipped_truth)  # the fields in the file's order
    for key, value in shipped_truth.items():
        if isinstance(value, list | float) and key != "segments":
            np.testing.assert_allclose(np.asarray(made_truth[key], dtype=float),
                                       np.asarray(value, dtype=float), atol=1e-12, err_msg=key)
        else:
            assert made_truth[key] == value, key


def test_shipped_data_hold_the_contracted_capture(repo):
    capture = read_capture(repo / "data" / "wrist_capture.csv")
    truth = load_truth(repo / "data" / "wrist_capture_truth.json")
    assert capture.names == ["q1", "q2", "q3", "p"] and capture.n_frames == 3600
    assert capture.rate_hz == 60 and truth.rate_hz == 60
    np.testing.assert_allclose(truth.radii, [0.110, 0.0773, 0.0614])
    points, valid = hand_in_forearm(capture)
    assert valid.all()
    # With 0.2 mm noise on every marker, p' scatters about the true surface by ~1 mm: the
    # forearm markers' noise is levered out to the hand (13-25 cm from q1).
    error = np.linalg.norm(points - hand_path(truth), axis=1)
    assert 0.3e-3 < np.sqrt(np.mean(error**2)) < 2e-3


@pytest.mark.parametrize(("options", "message"), [
    ({"radii_m": (110, 77.3, 61.4)}, "did you give millimetres"),
    ({"center_m": (135, 18, 4)}, "did you give millimetres"),
    ({"crosstalk_rad": 3.0}, "did you give degrees"),
    ({"depression_width_rad": 20.0}, "did you give degrees"),
    ({"noise_m": 0.2}, "did you give millimetres"),
    ({"soft_tissue_m": 5.0}, "did you give millimetres"),
    ({"duration_s": 1e9}, "at most 1e\\+07"),
    ({"duration_s": None}, "duration_s must be a finite number"),
    ({"dropout_fraction": 0.9999}, "rounds to all of them"),
])
def test_parameters_in_the_wrong_unit_are_caught(options, message):
    with pytest.raises(WristlibError, match=message):
        simulate_capture(**options)


def test_short_dropout_runs_are_fast_and_exact():
    """A mean run shorter than a frame once made the drop-outs quadratic in the frame count."""
    capture, _ = simulate_capture(duration_s=600, rate_hz=100, dropout_fraction=0.3,
                                  dropout_mean_run_s=0.005, seed=3)
    missing = np.isnan(capture.marker("p")).any(axis=1)
    assert missing.sum() == round(0.3 * 60000)


@pytest.mark.parametrize(("edit", "message"), [
    (lambda d: None, "JSON object"),
    (lambda d: {**d, "radii": [-1, 2, 3]}, "radii must be positive"),
    (lambda d: {**d, "radii": [1, 2]}, r"radii must have shape \(3,\)"),
    (lambda d: {**d, "axes": (2 * np.eye(3)).tolist()}, "rotation"),
    (lambda d: {**d, "n_frames": 10}, "n_frames = 10 but 3600"),
    (lambda d: {**d, "rate_hz": 0}, "rate_hz must be positive"),
    (lambda d: {**d, "segments": [1, 2]}, "segments"),
    (lambda d: {**d, "forearm_markers": [1, 2]}, "forearm_markers"),
])
def test_a_malformed_truth_file_is_refused_with_its_field(tmp_path, edit, message):
    _, truth = simulate_capture(noise_m=0.0)
    path = tmp_path / "truth.json"
    path.write_text(json.dumps(edit(truth.to_dict())), encoding="utf-8")
    with pytest.raises(WristlibError, match=message):
        load_truth(path)


def test_default_axes_are_the_rotation_their_comment_names():
    from wristlib import lie
    from wristlib.synth import DEFAULT_AXES

    # Written out to the bit of the shipped truth; Rodrigues' formula gives the same rotation
    # to rounding (a few units of 1e-17), so the literal is that rotation and no other.
    np.testing.assert_allclose(DEFAULT_AXES, lie.exp_so3(np.array([0.06, 0.04, -0.15])),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(DEFAULT_AXES.T @ DEFAULT_AXES, np.eye(3), rtol=0, atol=1e-15)
    assert np.linalg.det(DEFAULT_AXES) == pytest.approx(1.0, abs=1e-15)
