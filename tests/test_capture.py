"""The capture type and the forearm frame of eq. (1)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from wristlib.capture import (
    Capture,
    forearm_frame,
    hand_in_forearm,
    metres_per_unit,
    nan_runs,
    read_capture,
    to_forearm,
    write_capture,
)
from wristlib.errors import (
    DegenerateFrameError,
    DropoutWarning,
    FileFormatError,
    MarkerNotFoundError,
    WristlibError,
)

# Marker coordinates within a 2 m capture volume; finite, so the strategies stay physical.
coordinate = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
point = arrays(float, (3,), elements=coordinate)


def _triangle_ok(q1, q2, q3):
    """Markers at least 1 cm apart and 5° from collinear: a frame a capture would accept."""
    u, v = q2 - q1, q3 - q1
    if np.linalg.norm(u) < 0.01 or np.linalg.norm(v) < 0.01:
        return False
    sine = np.linalg.norm(np.cross(u, v)) / (np.linalg.norm(u) * np.linalg.norm(v))
    return sine > np.sin(np.deg2rad(5))


@given(point, point, point)
def test_frame_is_a_rotation_whose_rows_are_the_axes_of_eq_1(q1, q2, q3):
    assume(_triangle_ok(q1, q2, q3))
    R, origin = forearm_frame(q1, q2, q3)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_array_equal(origin, q1)
    x, y, z = R
    # x' along q1 -> q2; y' normal to the marker plane, on the side of (q2-q1) x (q3-q1).
    np.testing.assert_allclose(x, (q2 - q1) / np.linalg.norm(q2 - q1), atol=1e-12)
    assert abs(y @ (q2 - q1)) < 1e-12 and abs(y @ (q3 - q1)) < 1e-12
    assert y @ np.cross(q2 - q1, q3 - q1) > 0
    np.testing.assert_allclose(z, np.cross(x, y), atol=1e-12)


@given(point, point, point, point, arrays(float, (3,), elements=st.floats(-np.pi, np.pi)),
       point)
def test_hand_in_forearm_is_invariant_under_any_rigid_motion_of_the_scene(p, q1, q2, q3,
                                                                           rotvec, shift):
    assume(_triangle_ok(q1, q2, q3))
    rotation = Rotation.from_rotvec(rotvec).as_matrix()
    moved = [rotation @ m + shift for m in (p, q1, q2, q3)]
    # 1e-11 m: rounding of coordinates up to ~4 m after a rotation, far below any marker noise.
    np.testing.assert_allclose(to_forearm(*moved), to_forearm(p, q1, q2, q3), atol=1e-11)


@given(point, point, point, point)
def test_eq_1_keeps_distances_from_q1(p, q1, q2, q3):
    assume(_triangle_ok(q1, q2, q3))
    local = to_forearm(p, q1, q2, q3)
    assert np.linalg.norm(local) == pytest.approx(np.linalg.norm(p - q1), abs=1e-12)


def test_markers_land_where_eq_1_puts_them():
    q1, q2, q3 = np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.1, 3.0]), np.array([1.05, 2.0, 3.0])
    np.testing.assert_allclose(to_forearm(q1, q1, q2, q3), [0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(to_forearm(q2, q1, q2, q3), [0.1, 0, 0], atol=1e-15)
    local3 = to_forearm(q3, q1, q2, q3)
    assert local3[1] == pytest.approx(0.0, abs=1e-15)  # q3 lies in the plane y' = 0
    # x' = +Y, normal (0.1 Y) x (0.05 X) = -0.005 Z, so y' = -Z and z' = x' x y' = -X.
    R, _ = forearm_frame(q1, q2, q3)
    np.testing.assert_allclose(R, [[0, 1, 0], [0, 0, -1], [-1, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(local3, [0, 0, -0.05], atol=1e-15)


def test_frame_agrees_with_pytransform3d(peer):
    pr = peer("pytransform3d.rotations")
    rng = np.random.default_rng(3)
    for _ in range(20):
        q1, q2, q3 = rng.normal(size=(3, 3))
        peer_R = pr.matrix_from_two_vectors(q2 - q1, q3 - q1)  # columns: x, rejection, normal
        R, _ = forearm_frame(q1, q2, q3)
        # Ours: x' = peer x, y' = peer normal, z' = x' x y' = -(peer rejection).
        np.testing.assert_allclose(R, np.stack([peer_R[:, 0], peer_R[:, 2], -peer_R[:, 1]]),
                                   atol=1e-12)


def test_vectorised_over_any_leading_shape():
    rng = np.random.default_rng(4)
    q = rng.normal(size=(3, 2, 5, 3))
    p = rng.normal(size=(2, 5, 3))
    local = to_forearm(p, *q)
    assert local.shape == (2, 5, 3)
    for i in range(2):
        for j in range(5):
            np.testing.assert_allclose(local[i, j], to_forearm(p[i, j], q[0, i, j], q[1, i, j],
                                                               q[2, i, j]), atol=1e-14)
    # A fixed forearm broadcasts against a moving hand.
    assert to_forearm(rng.normal(size=(7, 3)), *q[:, 0, 0]).shape == (7, 3)


def _frames(n=6):
    q1 = np.zeros((n, 3))
    q2 = np.tile([0.1, 0.0, 0.0], (n, 1))
    q3 = np.tile([0.05, 0.0, -0.04], (n, 1))
    return q1, q2, q3


def test_collinear_frames_become_nan_with_a_warning_naming_them():
    q1, q2, q3 = _frames()
    q3[2] = [0.05, 0.0, 0.0]  # on the line q1 q2
    q3[4] = [0.2, 0.0, 1e-9]  # collinear to within rounding
    with pytest.warns(DropoutWarning, match=r"2 frame\(s\) \[2, 4\]"):
        R, _ = forearm_frame(q1, q2, q3)
    bad = np.isnan(R).any(axis=(1, 2))
    np.testing.assert_array_equal(bad, [False, False, True, False, True, False])
    np.testing.assert_allclose(R[~bad], np.broadcast_to(np.eye(3), (4, 3, 3)), atol=1e-15)


def test_coincident_markers_raise_when_asked_naming_the_frame():
    q1, q2, q3 = _frames()
    q2[3] = q1[3]
    with pytest.raises(DegenerateFrameError, match=r"\[3\]"):
        forearm_frame(q1, q2, q3, on_degenerate="raise")
    assert issubclass(DegenerateFrameError, ValueError)


def test_many_degenerate_frames_are_summarised_not_listed_in_full():
    q1, q2, q3 = _frames(40)
    q3[:] = q2
    with pytest.raises(DegenerateFrameError, match="40 frame.*and 30 more"):
        forearm_frame(q1, q2, q3, on_degenerate="raise")


def test_nan_frames_stay_nan_without_a_warning_and_are_counted():
    q1, q2, q3 = _frames(8)
    p = np.tile([0.2, 0.01, 0.0], (8, 1))
    q2[1] = np.nan
    p[5, 2] = np.nan
    capture = Capture(np.arange(8) / 60, {"q1": q1, "q2": q2, "q3": q3, "p": p}, 60)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a drop-out is not a degenerate frame
        points, valid = hand_in_forearm(capture)
    np.testing.assert_array_equal(valid, [True, False, True, True, True, False, True, True])
    assert np.isnan(points[~valid]).all()
    np.testing.assert_allclose(points[valid], np.tile([0.2, 0.01, 0.0], (6, 1)), atol=1e-15)
    assert capture.dropouts() == {"q1": 0, "q2": 1, "q3": 0, "p": 1}


@pytest.mark.parametrize("shape", [(5, 2), (3,) * 0, (5, 4)])
def test_wrong_shapes_are_refused(shape):
    q1, q2, q3 = _frames(5)
    with pytest.raises(WristlibError, match=r"shape \(\.\.\., 3\)"):
        to_forearm(np.zeros(shape), q1, q2, q3)


def test_unbroadcastable_markers_are_refused():
    with pytest.raises(WristlibError, match="broadcast"):
        forearm_frame(np.zeros((4, 3)), np.ones((5, 3)), np.ones((4, 3)))
    with pytest.raises(WristlibError, match="broadcast"):
        to_forearm(np.zeros((6, 3)), *_frames(4))


def test_infinite_coordinates_and_bad_options_are_refused():
    q1, q2, q3 = _frames(3)
    q2[0, 0] = np.inf
    with pytest.raises(WristlibError, match="infinite"):
        forearm_frame(q1, q2, q3)
    with pytest.raises(WristlibError, match="on_degenerate"):
        forearm_frame(*_frames(3), on_degenerate="ignore")
    with pytest.raises(WristlibError, match="numbers"):
        forearm_frame("a", "b", "c")


def _capture(n=5):
    rng = np.random.default_rng(1)
    names = ["Derrick:RWRA", "Derrick:RWRB", "Derrick:RFRM", "Derrick:RFIN", "LFIN"]
    return Capture(np.arange(n) / 50, {m: rng.normal(size=(n, 3)) for m in names}, 50)


def test_capture_validates_and_freezes_its_arrays():
    capture = _capture()
    assert capture.n_frames == 5 and capture.units == "m" and capture.rate_hz == 50.0
    with pytest.raises(ValueError):
        capture.marker("LFIN")[0, 0] = 1.0
    with pytest.raises(TypeError):
        capture.markers["new"] = np.zeros((5, 3))
    with pytest.raises(WristlibError, match=r"shape \(5, 3\)"):
        Capture(np.arange(5), {"a": np.zeros((4, 3))}, 1)
    with pytest.raises(WristlibError, match="strictly increasing"):
        Capture([0, 1, 1], {"a": np.zeros((3, 3))}, 1)
    with pytest.raises(WristlibError, match="rate_hz"):
        Capture([0, 1], {"a": np.zeros((2, 3))}, 0)
    with pytest.raises(WristlibError, match="unknown length unit"):
        Capture([0, 1], {"a": np.zeros((2, 3))}, 1, source_units="inch")
    with pytest.raises(WristlibError, match="non-empty"):
        Capture([0, 1], {}, 1)


def test_markers_are_found_by_name_or_unique_suffix_and_missing_ones_listed():
    capture = _capture()
    assert capture.resolve("RWRA") == "Derrick:RWRA"
    assert capture.resolve("LFIN") == "LFIN"
    with pytest.raises(MarkerNotFoundError, match="available: Derrick:RWRA, .*LFIN"):
        capture.marker("WRA")  # a suffix must follow a separator
    with pytest.raises(MarkerNotFoundError, match="no marker 'q1'"):
        hand_in_forearm(capture)
    points, valid = hand_in_forearm(capture, ("RWRA", "RWRB", "RFRM"), "RFIN")
    assert points.shape == (5, 3) and valid.all()


def test_ambiguous_suffix_is_refused():
    capture = Capture([0, 1], {"A:FIN": np.zeros((2, 3)), "B:FIN": np.ones((2, 3))}, 1)
    with pytest.raises(MarkerNotFoundError, match="ambiguous"):
        capture.marker("FIN")


def test_hand_in_forearm_checks_its_arguments():
    with pytest.raises(WristlibError, match="Capture"):
        hand_in_forearm({"q1": 0})
    with pytest.raises(WristlibError, match="three markers"):
        hand_in_forearm(_capture(), ("RWRA", "RWRB"), "RFIN")


def test_units_and_runs():
    assert metres_per_unit("mm") == 1e-3 and metres_per_unit(" M ") == 1.0
    with pytest.raises(WristlibError, match="furlong"):
        metres_per_unit("furlong")
    assert nan_runs(np.array([0, 1, 1, 0, 0, 1], bool)) == [(1, 3), (5, 6)]
    assert nan_runs(np.zeros(4, bool)) == []


def test_summary_reports_dropouts():
    capture = _capture(10)
    markers = dict(capture.markers)
    gap = markers["LFIN"].copy()
    gap[2:5] = np.nan
    markers["LFIN"] = gap
    text = Capture(capture.time, markers, 50).summary()
    assert "LFIN: 3 missing frame(s) (30.0 %) in 1 run(s), longest 3" in text
    assert "drop-outs: 3 of 50 marker-frames" in text


def test_read_and_write_refuse_unknown_extensions_and_missing_files(tmp_path):
    with pytest.raises(FileFormatError, match="unknown capture format '.xlsx'"):
        write_capture(tmp_path / "a.xlsx", _capture())
    (tmp_path / "a.xlsx").write_text("x")
    with pytest.raises(FileFormatError, match="supported: .csv, .trc, .c3d"):
        read_capture(tmp_path / "a.xlsx")
    with pytest.raises(FileFormatError, match="no capture file"):
        read_capture(tmp_path / "missing.csv")
    with pytest.raises(WristlibError, match="Capture"):
        write_capture(tmp_path / "a.csv", {"q1": np.zeros((2, 3))})


def test_select_keeps_and_renames_markers():
    capture = _capture()
    chosen = capture.select(["RWRA", "RWRB", "RFRM", "RFIN"],
                            rename={"RWRA": "q1", "RWRB": "q2", "RFRM": "q3", "RFIN": "p"})
    assert chosen.names == ["q1", "q2", "q3", "p"]
    np.testing.assert_array_equal(chosen.marker("q1"), capture.marker("Derrick:RWRA"))
    np.testing.assert_array_equal(hand_in_forearm(chosen)[0],
                                  hand_in_forearm(capture, ("RWRA", "RWRB", "RFRM"), "RFIN")[0])
    assert chosen.duration_s == pytest.approx(4 / 50)


def test_an_empty_capture_is_refused():
    with pytest.raises(WristlibError, match="at least one frame; time is empty"):
        Capture(np.empty(0), {"a": np.empty((0, 3))}, 60)


@pytest.mark.parametrize("rate", [None, [60, 70], "abc", "60", True, np.nan, -1])
def test_a_rate_that_is_not_one_positive_number_is_refused_by_name(rate):
    with pytest.raises(WristlibError, match=r"rate_hz must be a finite number > 0 \(the "
                                            r"sampling rate in hertz\)"):
        Capture([0, 1], {"a": np.zeros((2, 3))}, rate)


@pytest.mark.parametrize(("time", "message"), [
    (["a", "b"], r"time must be an array of numbers \(seconds\)"),
    ([[0.0, 1.0]], r"time must have shape \(n,\)"),
    ([0.0, np.nan], "time contains NaN or infinity"),
])
def test_times_that_are_not_numbers_are_refused(time, message):
    with pytest.raises(WristlibError, match=message):
        Capture(time, {"a": np.zeros((2, 3))}, 1)


@pytest.mark.parametrize("name", [5, None, ("RWRA",), b"RWRA"])
def test_marker_names_must_be_strings(name):
    capture = _capture()
    for lookup in (capture.resolve, capture.marker, capture.missing):
        with pytest.raises(WristlibError, match="must be a string"):
            lookup(name)
    with pytest.raises(WristlibError, match="hand must be a string"):
        hand_in_forearm(capture, ("RWRA", "RWRB", "RFRM"), name)
    with pytest.raises(WristlibError, match="each forearm marker must be a string"):
        hand_in_forearm(capture, ("RWRA", "RWRB", name), "RFIN")


def test_forearm_must_be_three_names_and_may_be_any_iterable():
    capture = _capture()
    with pytest.raises(WristlibError, match="three markers"):
        hand_in_forearm(capture, None, "RFIN")
    with pytest.raises(WristlibError, match="three markers"):
        hand_in_forearm(capture, 3, "RFIN")
    points, _ = hand_in_forearm(capture, (n for n in ("RWRA", "RWRB", "RFRM")), "RFIN")
    np.testing.assert_array_equal(points, hand_in_forearm(capture, ("RWRA", "RWRB", "RFRM"),
                                                          "RFIN")[0])
    with pytest.raises(WristlibError, match="unknown option.*bogus"):
        hand_in_forearm(capture, ("RWRA", "RWRB", "RFRM"), "RFIN", bogus=1)


def test_select_refuses_two_markers_under_one_name_and_unused_renames():
    capture = _capture()
    with pytest.raises(WristlibError, match=r"'RWRB' would appear twice .*'Derrick:RWRA'"):
        capture.select(["RWRA", "RWRB"], rename={"RWRA": "RWRB", "RWRB": "RWRB"})
    with pytest.raises(WristlibError, match="would appear twice"):
        capture.select(["RWRA", "Derrick:RWRA"])
    with pytest.raises(WristlibError, match=r"rename names marker\(s\) \['RFIN'\] that are not"):
        capture.select(["RWRA"], rename={"RFIN": "p"})
    # A rename may be keyed by the full name as well as by the name given.
    assert capture.select(["RWRA"], rename={"Derrick:RWRA": "q1"}).names == ["q1"]
    with pytest.raises(WristlibError, match="new name of 'RWRA' must be a string"):
        capture.select(["RWRA"], rename={"RWRA": 1})


@pytest.mark.parametrize("mask", [np.array([0.0, 1.0, 0.5]), "abc", np.zeros((2, 3), bool),
                                  [0, 1, 1], np.True_])
def test_nan_runs_needs_a_1d_boolean_mask(mask):
    with pytest.raises(WristlibError, match="nan_runs needs a 1-D boolean mask"):
        nan_runs(mask)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"min_sine": -1}, "min_sine must be finite with 0 < min_sine < 1"),
        ({"min_sine": 0}, "0 < min_sine < 1"),
        ({"min_sine": 2}, "0 < min_sine < 1"),
        ({"min_sine": np.nan}, "min_sine must be a finite number"),
        ({"min_separation_m": "a"}, "min_separation_m must be a finite number"),
        ({"min_separation_m": -1e-3}, "0 <= min_separation_m"),
        ({"min_separation_m": [1, 2]}, "min_separation_m must be a finite number"),
    ],
)
def test_frame_thresholds_are_checked(options, message):
    q1, q2, q3 = _frames(3)
    q3[1] = q2[1] * 2  # collinear: a bad threshold would let it through half NaN, unwarned
    with pytest.raises(WristlibError, match=message):
        forearm_frame(q1, q2, q3, **options)


def test_to_forearm_refuses_an_unknown_option():
    with pytest.raises(WristlibError, match=r"to_forearm got unknown option\(s\) \['bogus'\]"):
        to_forearm(np.zeros(3), *_frames(1), bogus=1)
