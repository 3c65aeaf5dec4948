"""The loaders and eq. (1) on real third-party captures (../shared/real-captures/).

These files were recorded by other people with other systems; nothing here was made to suit
wristlib. The ``real_captures`` fixture skips where the folder is absent and fails in CI.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest
from ezc3d_reference import assert_reads_as_ezc3d

from wristlib.capture import (
    forearm_frame,
    hand_in_forearm,
    read_capture,
    to_forearm,
)
from wristlib.errors import DropoutWarning, FileFormatError, FileFormatWarning, MarkerNotFoundError


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DropoutWarning)
        return read_capture(path)


@pytest.fixture(scope="module")
def racing(real_captures):
    return _read(real_captures / "kinematics_racing_full.c3d")


@pytest.fixture(scope="module")
def tennis(real_captures):
    return _read(real_captures / "kinematics_tennis_serve.c3d")


def test_racing_c3d_loads_by_name_with_rate_units_and_dropouts(real_captures):
    with pytest.warns(DropoutWarning, match=r"6384 of 32200 marker-frames missing \(19.8 %\)"):
        capture = read_capture(real_captures / "kinematics_racing_full.c3d")
    assert capture.n_frames == 700 and len(capture.names) == 46
    assert capture.rate_hz == pytest.approx(69.99, abs=0.01) and capture.source_units == "m"
    for name in ("ForearmR1", "ForearmR2", "ForearmR3", "GloveR1", "RadialStyloidR"):
        assert name in capture.names
    # The README's "about 15 % of the samples" counts the homogeneous fourth row of ezc3d's
    # array too: 19.8 % of marker-frames is 14.9 % of its 4 x 46 x 700 numbers.
    assert 6384 * 3 / (4 * 46 * 700) == pytest.approx(0.149, abs=0.001)
    assert capture.dropouts()["GloveR1"] == 11 and capture.dropouts()["ForearmR1"] == 0


def test_racing_forearm_cluster_gives_a_rigid_frame(racing):
    q1, q2, q3 = (racing.marker(f"ForearmR{i}") for i in (1, 2, 3))
    R, _ = forearm_frame(q1, q2, q3)
    ok = np.isfinite(R).all(axis=(1, 2))
    assert ok.all()  # the cluster is never missing in this file
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", R, R), np.broadcast_to(np.eye(3),
                               R.shape), atol=1e-12)
    # Markers of a rigid cluster sit still in their own frame: q3 is in the plane y' = 0 by
    # construction, and its x', z' move only by the system's noise (well under 1 mm).
    local = to_forearm(q3, q1, q2, q3)
    np.testing.assert_allclose(local[:, 1], 0.0, atol=1e-12)
    assert local[:, [0, 2]].std(axis=0).max() < 1e-3


def test_racing_hand_in_forearm_frame(racing):
    points, valid = hand_in_forearm(racing, ("ForearmR1", "ForearmR2", "ForearmR3"), "GloveR1")
    missing = racing.missing("GloveR1") | racing.missing("ForearmR1")
    np.testing.assert_array_equal(valid, ~missing)
    assert valid.sum() == 689 and np.isnan(points[~valid]).all()
    # Eq. (1) is a rotation about q1: distances from q1 survive it, frame by frame.
    lab = np.linalg.norm(racing.marker("GloveR1") - racing.marker("ForearmR1"), axis=1)
    np.testing.assert_allclose(np.linalg.norm(points[valid], axis=1), lab[valid], atol=1e-12)
    # The glove is 16-20 cm from the forearm cluster and moves with the wrist: the hand path
    # in the forearm frame spans centimetres, not the metres the hand travels in the lab.
    reach = np.linalg.norm(points[valid], axis=1)
    assert 0.15 < reach.min() and reach.max() < 0.21
    lab_span = np.ptp(racing.marker("GloveR1")[valid], axis=0).max()
    local_span = np.ptp(points[valid], axis=0).max()
    assert lab_span > 0.3 and 0.02 < local_span < lab_span / 2


def test_tennis_c3d_finds_prefixed_markers_by_suffix(tennis):
    assert tennis.n_frames == 1092 and tennis.rate_hz == 50
    assert all(name.startswith("Derrick:") for name in tennis.names)
    assert tennis.resolve("RWRA") == "Derrick:RWRA"
    points, valid = hand_in_forearm(tennis, ("RWRA", "RWRB", "RFRM"), "RFIN")
    assert valid.all()
    # The finger marker sits about 10 cm from the wrist marker RWRA in nearly every frame; the
    # handful of frames beyond are mislabelled markers during the fast serve (the recording's,
    # not eq. (1)'s: the lab distance RFIN-RWRA jumps in exactly those frames).
    reach = np.linalg.norm(points, axis=1)
    assert np.median(reach) == pytest.approx(0.10, abs=0.01)
    odd = np.abs(reach - np.median(reach)) > 0.02
    assert odd.sum() < 0.01 * tennis.n_frames
    lab = np.linalg.norm(tennis.marker("RFIN") - tennis.marker("RWRA"), axis=1)
    np.testing.assert_allclose(reach, lab, atol=1e-12)


def test_tennis_missing_marker_lists_what_is_there(tennis):
    with pytest.raises(MarkerNotFoundError, match=r"no marker 'RHND'.*Derrick:RWRA"):
        hand_in_forearm(tennis, ("RWRA", "RWRB", "RFRM"), "RHND")


def test_malformed_trc_is_read_as_far_as_it_goes_and_said_so(real_captures):
    path = real_captures / "pyomeca_markers.trc"
    with pytest.warns(FileFormatWarning) as record:
        capture = read_capture(path)
    messages = [str(w.message) for w in record]
    assert any("comma-separated" in m for m in messages)
    assert any(issubclass(w.category, FileFormatWarning) and "NumFrames = 652 but 93" in
               str(w.message) for w in record)
    assert capture.n_frames == 93 and len(capture.names) == 51 and capture.rate_hz == 100
    assert capture.source_units == "mm"
    # Millimetres became metres: the first value of ASISl is 733.7041 mm.
    assert capture.marker("ASISl")[0, 0] == pytest.approx(0.7337041, abs=1e-12)
    np.testing.assert_allclose(capture.time[[0, -1]], [0.0, 0.92])
    with pytest.raises(FileFormatError, match="comma-separated"):
        read_capture(path, strict=True)


def test_malformed_trc_forearm_and_hand(real_captures):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FileFormatWarning)
        capture = read_capture(real_captures / "pyomeca_markers.trc")
    # Forearm markers of this set: the styloids and the lateral epicondyle; hand: INDEX.
    points, valid = hand_in_forearm(capture, ("STYLr", "STYLu", "EPICl"), "INDEX")
    assert valid.all()
    reach = np.linalg.norm(points, axis=1)
    assert 0.03 < reach.min() and reach.max() < 0.25


@pytest.mark.parametrize(("keep", "frames"), [(-1, 1091), (342496, 543), (10000, 10)])
def test_a_truncated_c3d_is_read_with_a_warning_or_refused_never_silently_short(
        real_captures, tmp_path, keep, frames):
    data = (real_captures / "kinematics_tennis_serve.c3d").read_bytes()
    path = tmp_path / "cut.c3d"
    path.write_bytes(data[:keep])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DropoutWarning)
        with pytest.warns(FileFormatWarning, match=rf"frames 1 to 1092 \(1092 frames\) but the "
                                                      rf"file holds only {frames}: it was cut"):
            capture = read_capture(path)
        assert capture.n_frames == frames
        with pytest.raises(FileFormatError, match=f"holds only {frames}"):
            read_capture(path, strict=True)


def test_complete_real_c3d_files_give_no_frame_count_warning(real_captures):
    for name in ("kinematics_tennis_serve.c3d", "kinematics_racing_full.c3d"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DropoutWarning)
            warnings.simplefilter("error", FileFormatWarning)
            read_capture(real_captures / name, strict=True)


# ezc3d crashes the interpreter (SIGSEGV) on these files, so each is read in a child process:
# a crash there fails the test instead of killing the test run.
_READ_IN_CHILD = """
import sys
from wristlib.capture import read_capture
from wristlib.errors import FileFormatError
try:
    read_capture(sys.argv[1])
except FileFormatError as err:
    print("FileFormatError:", err)
"""


@pytest.mark.parametrize(("start", "stop"), [(600, 601), (600, 700)])
def test_a_corrupted_c3d_parameter_section_is_refused_not_a_crash(real_captures, tmp_path,
                                                                   start, stop):
    data = bytearray((real_captures / "kinematics_tennis_serve.c3d").read_bytes())
    data[start:stop] = b"\xff" * (stop - start)  # inside the POINT group's FRAMES record
    path = tmp_path / "damaged.c3d"
    path.write_bytes(bytes(data))
    result = subprocess.run([sys.executable, "-c", _READ_IN_CHILD, str(path)],
                            capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 0, f"the reader crashed (status {result.returncode})"
    assert "FileFormatError:" in result.stdout
    assert "not a readable C3D file: parameter FRAMES (byte 590)" in result.stdout


REAL_FILES = ["qualisys_walk.c3d", "biomechzoo_hockey_ti003.c3d", "kinematics_tennis_serve.c3d",
              "kinematics_racing_full.c3d", "pyomeca_markers.trc"]


@pytest.mark.parametrize("name", REAL_FILES)
def test_every_real_capture_loads(real_captures, name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DropoutWarning)
        warnings.simplefilter("ignore", FileFormatWarning)  # the TRC's faults, tested above
        capture = read_capture(real_captures / name)
    assert capture.n_frames > 90 and len(capture.names) > 30


@pytest.mark.parametrize("name", [n for n in REAL_FILES if n.endswith(".c3d")])
def test_real_c3d_files_read_exactly_as_ezc3d_reads_them(real_captures, name):
    path = real_captures / name
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DropoutWarning)
        capture = read_capture(path, strict=True)
    assert_reads_as_ezc3d(capture, path)


def test_the_qualisys_file_with_spaces_in_its_parameter_names_reads_completely(real_captures):
    path = real_captures / "qualisys_walk.c3d"
    assert b"Uncropped Measurement Length" in path.read_bytes()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # complete: no drop-out, no frame-count warning
        capture = read_capture(path, strict=True)
    assert capture.n_frames == 340 and len(capture.names) == 55 and capture.rate_hz == 200
    assert capture.source_units == "mm"
    # Its first frame is frame 705 of the recording: time starts at 704 / 200 Hz.
    assert capture.time[0] == pytest.approx(3.52) and capture.time[-1] == pytest.approx(5.215)
    for name in ("R_RSP", "R_UHE", "R_HM2", "R_WAND3", "R_WAND4", "L_RSP"):
        assert name in capture.names
