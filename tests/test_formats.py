"""The CSV, TRC and C3D readers and writers (wristlib.formats), on files made here."""

from __future__ import annotations

import re
import struct
import subprocess
import sys
import warnings

import numpy as np
import pytest
from ezc3d_reference import as_ezc3d_reads, assert_reads_as_ezc3d
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wristlib.capture import (
    Capture,
    read_capture,
    write_capture,
)
from wristlib.errors import DropoutWarning, FileFormatError, FileFormatWarning, WristlibError


def _capture(n=12, rate=60.0, gaps=True):
    rng = np.random.default_rng(7)
    markers = {m: rng.uniform(-1.5, 1.5, size=(n, 3)) for m in ("q1", "q2", "q3", "p")}
    if gaps:
        markers["p"][3:5] = np.nan
        markers["q2"][7, 1] = np.nan
    return Capture(np.arange(n) / rate, markers, rate, description="test capture")


def _same(a: Capture, b: Capture, atol: float, rate_rtol: float = 1e-12):
    assert a.names == b.names and a.n_frames == b.n_frames
    assert a.rate_hz == pytest.approx(b.rate_hz, rel=rate_rtol)
    # Time is printed with 6 decimals.
    np.testing.assert_allclose(a.time, b.time, atol=5.1e-7)
    for name in a.names:
        np.testing.assert_array_equal(np.isnan(a.marker(name)), np.isnan(b.marker(name)))
        np.testing.assert_allclose(a.marker(name), b.marker(name), atol=atol, equal_nan=True)


# Printing 7 decimals in metres (or 4 in mm) rounds by at most 0.05 µm; 1e-12 covers the
# binary representation of the printed value.
ROUNDING_M = 0.5e-7 + 1e-12


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_text_formats_round_trip_to_their_printed_precision(tmp_path, suffix):
    original = _capture()
    path = write_capture(tmp_path / f"c{suffix}", original)
    with pytest.warns(DropoutWarning) if suffix == ".trc" else warnings.catch_warnings():
        back = read_capture(path)
    _same(original, back, ROUNDING_M)


def test_c3d_round_trips_names_rate_units_and_gaps(tmp_path):
    original = _capture(rate=69.99)
    path = write_capture(tmp_path / "c.c3d", original)
    with pytest.warns(DropoutWarning, match="kept as NaN"):
        back = read_capture(path)
    assert back.source_units == "mm"
    # C3D stores 32-bit floats: 1500 mm is held to about 1e-4 mm = 1e-7 m, and the rate to
    # float32's relative 6e-8.
    _same(original, back, 2e-7, rate_rtol=1.2e-7)


@settings(max_examples=25)
@given(arrays(float, (4, 3), elements=st.floats(-3, 3, allow_nan=False)),
       st.sampled_from(["m", "mm", "cm"]))
def test_csv_round_trip_in_any_unit(tmp_path_factory, values, units):
    path = tmp_path_factory.mktemp("csv") / "c.csv"
    original = Capture(np.arange(4) / 100, {"a": values}, 100)
    write_capture(path, original, units=units)
    assert f"# units: {units}" in path.read_text()
    _same(original, read_capture(path), ROUNDING_M)


def test_csv_in_millimetres_is_read_in_metres(tmp_path):
    path = tmp_path / "mm.csv"
    path.write_text("# rate_hz: 100\n# units: mm\ntime,a_x,a_y,a_z\n0,1000,2,nan\n0.01,,0,5\n")
    capture = read_capture(path)
    # A point with any coordinate missing is missing as a whole.
    np.testing.assert_allclose(capture.marker("a"), np.full((2, 3), np.nan))
    assert capture.dropouts() == {"a": 2} and capture.source_units == "mm"
    path.write_text("# rate_hz: 100\n# units: mm\ntime,a_x,a_y,a_z\n0,1000,2,-3\n")
    np.testing.assert_allclose(read_capture(path).marker("a"), [[1.0, 0.002, -0.003]])


CSV_HEAD = "# rate_hz: 60\n# units: m\n"


# Malformed CSV files, with what the message must say.
MALFORMED_CSV = [
    ("# units: m\ntime,a_x,a_y,a_z\n0,1,2,3\n", r"no '# rate_hz: \.\.\.' line"),
    ("# rate_hz: 60\ntime,a_x,a_y,a_z\n0,1,2,3\n",
     r"the '# units:' line is missing.*give it: read_capture\(path, units='mm'\)"),
    ("# rate_hz: 60\n# units: furlong\ntime,a_x,a_y,a_z\n0,1,2,3\n", "unknown length unit"),
    ("# rate_hz: fast\n# units: m\ntime,a_x,a_y,a_z\n0,1,2,3\n", "not a number"),
    (CSV_HEAD + "time,a_x,a_y,a_z\n0,1,2,3\n0.1,1,2\n", r"line 5: 3 field\(s\).*truncated"),
    (CSV_HEAD + "# frames: 3\ntime,a_x,a_y,a_z\n0,1,2,3\n", "says 3 frames but 1 rows"),
    (CSV_HEAD + "time,a_x,a_y\n0,1,2\n", "three columns per marker"),
    (CSV_HEAD + "t,a_x,a_y,a_z\n0,1,2,3\n", "must start with 'time'"),
    (CSV_HEAD + "time,a_x,b_y,a_z\n0,1,2,3\n", "are not '<name>_x"),
    (CSV_HEAD + "time,a_x,a_y,a_z\n0,1,two,3\n", "'two' is not a number"),
    (CSV_HEAD + "time,a_x,a_y,a_z\n", "no data rows"),
    (CSV_HEAD, "no header row"),
    (CSV_HEAD + "time,a_x,a_y,a_z\n1,1,2,3\n0,1,2,3\n", "strictly increasing"),
    (CSV_HEAD + "time,a_x,a_y,a_z\n0,1,2,3\n,1,2,3\n", "the time column has empty fields"),
    (CSV_HEAD + "# frames: many\ntime,a_x,a_y,a_z\n0,1,2,3\n", "frames 'many' is not an integer"),
    # A field over the csv module's size limit: binary data, not a capture.
    (CSV_HEAD + "time,a_x,a_y,a_z\n" + "1" * 140000 + "\n", "not readable as CSV"),
]


def test_a_csv_cut_in_the_middle_of_a_row_is_refused(tmp_path):
    path = write_capture(tmp_path / "c.csv", _capture(gaps=False))
    text = path.read_text()
    path.write_text(text[: len(text) - 40])
    with pytest.raises(FileFormatError, match="truncated"):
        read_capture(path)


def _trc(rows: list[str], frames: int = 2, markers: str = "a\t\t\tb", count: int = 2,
         units: str = "mm", sep: str = "\t") -> str:
    head = [
        "PathFileType\t4\t(X/Y/Z)\tx.trc",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits",
        f"100\t100\t{frames}\t{count}\t{units}",
        f"Frame#\tTime\t{markers}",
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2",
        "",
    ]
    return "\n".join(line.replace("\t", sep) for line in head + rows) + "\n"


GOOD_ROWS = ["1\t0.00\t1\t2\t3\t4\t5\t6", "2\t0.01\t1.5\t2\t3\t\t\t"]


def test_trc_reads_names_rate_units_and_empty_fields_as_dropouts(tmp_path):
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS))
    with pytest.warns(DropoutWarning, match="1 of 4 marker-frames missing"):
        capture = read_capture(path)
    assert capture.names == ["a", "b"] and capture.rate_hz == 100
    np.testing.assert_allclose(capture.marker("a"), [[0.001, 0.002, 0.003], [0.0015, 0.002, 0.003]])
    assert np.isnan(capture.marker("b")[1]).all() and capture.dropouts()["b"] == 1


def test_comma_separated_trc_is_tolerated_with_a_warning(tmp_path):
    path = tmp_path / "x.trc"
    path.write_text(_trc([r.replace("\t", ",") for r in GOOD_ROWS[:1]], frames=1, sep=","))
    with pytest.warns(FileFormatWarning, match="comma-separated"):
        capture = read_capture(path)
    assert capture.n_frames == 1
    with pytest.raises(FileFormatError, match="comma-separated"):
        read_capture(path, strict=True)


def test_trc_frame_count_disagreement_warns_or_refuses_never_invents(tmp_path):
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS[:1], frames=5))
    with pytest.warns(FileFormatWarning, match="NumFrames = 5 but 1 data rows"):
        capture = read_capture(path)
    assert capture.n_frames == 1
    with pytest.raises(FileFormatError, match="NumFrames = 5 but 1"):
        read_capture(path, strict=True)


# Malformed TRC files, with what the message must say.
MALFORMED_TRC = [
    (_trc(["1\t0.00\t1\t2\t3\t4\t5"]),
     r"line 7: 7 field\(s\), expected 8.*columns are missing"),
    (_trc(GOOD_ROWS, units="inch"),
     r"line 3: Units: unknown length unit 'inch'.*--units mm on the command line"),
    (_trc(["1\t0.00\t1\t2\t3\t4\t5\tsix"], frames=1), "'six' is not a number"),
    (_trc(["1\t0.00\t1\t2\t3\t4\t5\t6\t7"], frames=1), r"9 field\(s\), expected 8"),
    (_trc([]), "no data rows"),
    (_trc([GOOD_ROWS[0], "2\t\t1\t2\t3\t4\t5\t6"]), "the Time column has empty fields"),
    ("PathFileType\t4\n", "five header lines"),
    ("Hello\n" * 6, "starts with 'PathFileType'"),
]


def test_a_trc_marker_count_that_disagrees_with_its_names_is_read_from_the_names(tmp_path):
    # BTK reads such a file from the names on line 4, with a warning; OpenSim 4.6 refuses it.
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS[:1], frames=1, count=4))
    with pytest.warns(FileFormatWarning, match="the header says NumMarkers = 4 but lines 4-5 "
                                              "give 2 markers; read the 2"):
        capture = read_capture(path)
    assert capture.names == ["a", "b"]
    np.testing.assert_allclose(capture.marker("a")[0], [0.001, 0.002, 0.003])
    with pytest.raises(FileFormatError, match="NumMarkers = 4 but lines 4-5 give 2"):
        read_capture(path, strict=True)


@pytest.mark.parametrize(("markers", "names"), [
    ("a\t\t\t\t\t", ["a", "Unlabeled2"]),
    ("\t\t\t\t\t", ["Unlabeled1", "Unlabeled2"]),
    ("\t\t\tUnlabeled1", ["Unlabeled1_2", "Unlabeled1"]),
])
def test_trc_markers_without_names_get_generated_names_with_a_warning(tmp_path, markers, names):
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS[:1], frames=1, markers=markers))
    with pytest.warns(FileFormatWarning, match=r"line 4: marker\(s\) \[.*\] have no name"):
        capture = read_capture(path)
    assert capture.names == names
    np.testing.assert_allclose(capture.marker(names[1])[0], [0.004, 0.005, 0.006])
    with pytest.raises(FileFormatError, match="have no name"):
        read_capture(path, strict=True)


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_text_formats_take_units_for_a_file_without_them(tmp_path, suffix):
    capture = Capture(np.arange(3) / 100, {"a": np.full((3, 3), 0.25)}, 100)
    path = write_capture(tmp_path / f"c{suffix}", capture, units="mm")
    text = path.read_text()
    path.write_text(text.replace("# units: mm\n", "") if suffix == ".csv"
                    else text.replace("\tmm\t", "\t\t", 1))
    with pytest.raises(FileFormatError, match=r"is missing, so the length unit .*units='mm'"):
        read_capture(path)
    back = read_capture(path, units="mm")
    np.testing.assert_allclose(back.marker("a"), capture.marker("a"), atol=1e-9)
    assert back.source_units == "mm"
    with pytest.warns(FileFormatWarning, match="units='cm' was given; read as cm"):
        read_capture(write_capture(tmp_path / f"d{suffix}", capture, units="mm"), units="cm")


def test_trc_header_missing_a_value_is_refused(tmp_path):
    path = tmp_path / "bad.trc"
    path.write_text(_trc(GOOD_ROWS).replace("100\t100\t2\t2\tmm", "100\t100\t2\t2\t"))
    with pytest.raises(FileFormatError, match=r"line 3: Units is missing, so the length "
                                                 r"unit .* read_capture\(path, units='mm'\)"):
        read_capture(path)


def test_a_damaged_c3d_is_refused(tmp_path):
    path = tmp_path / "bad.c3d"
    path.write_bytes(b"\x02P" + bytes(100))
    with pytest.raises(FileFormatError, match="C3D"):
        read_capture(path)


def test_c3d_reader_converts_units_and_treats_negative_residuals_as_missing(tmp_path):
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([50.0])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("S:A", "S:B")
    points = np.ones((4, 2, 3))
    points[:3] = np.arange(18, dtype=float).reshape(3, 2, 3) + 1.0
    points[:3, 1, 2] = 0.0  # a gap written as the origin
    c3d["data"]["points"] = points
    c3d.add_parameter("POINT", "UNITS", ["cm"])
    path = tmp_path / "cm.c3d"
    c3d.write(str(path))
    with pytest.warns(DropoutWarning):
        capture = read_capture(path)
    np.testing.assert_allclose(capture.marker("A")[0], [0.01, 0.07, 0.13])
    assert np.isnan(capture.marker("B")[2]).all() and capture.dropouts() == {"S:A": 0, "S:B": 1}


def _c3d_with_units(tmp_path, units):
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([50.0])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("A",)
    c3d["data"]["points"] = np.ones((4, 1, 2))
    if units is not None:
        c3d.add_parameter("POINT", "UNITS", [units])
    path = tmp_path / "u.c3d"
    c3d.write(str(path))
    return path


def test_c3d_with_unknown_or_missing_units_is_refused(tmp_path):
    with pytest.raises(FileFormatError, match="POINT:UNITS: unknown length unit 'furlong'"):
        read_capture(_c3d_with_units(tmp_path, "furlong"))
    with pytest.raises(FileFormatError, match="POINT:UNITS is missing"):
        read_capture(_c3d_with_units(tmp_path, None))


# --- the text readers: header keys, the X1/Y1/Z1 line, encodings, rate against time ---------


# A CSV header key given twice: the message names both values and lines.
CSV_KEY_TWICE = [
    ("# rate_hz: 60\n# units: m\n# units: mm\ntime,a_x,a_y,a_z\n0,1,2,3\n",
     r"line 3: 'units' given twice \('m' on line 2, then 'mm'; keep the one that is right"),
    ("# rate_hz: 60\n# units: m\n# Rate_Hz: 120\ntime,a_x,a_y,a_z\n0,1,2,3\n",
     r"line 3: 'rate_hz' given twice \('60' on line 1, then '120';"),
    ("# units: m\n# rate_hz: 60\n# units: m\ntime,a_x,a_y,a_z\n0,1,2,3\n",
     r"line 3: 'units' given twice \(both 'm'; delete one\)"),
]


@pytest.mark.parametrize(
    ("suffix", "text", "message"),
    [(".csv", *case) for case in MALFORMED_CSV + CSV_KEY_TWICE]
    + [(".trc", *case) for case in MALFORMED_TRC],
)
def test_malformed_text_files_are_refused_with_a_clear_message(tmp_path, suffix, text,
                                                               message):
    path = tmp_path / f"bad{suffix}"
    path.write_text(text)
    with pytest.raises(FileFormatError, match=message):
        read_capture(path)


def test_trc_without_its_coordinate_label_line_is_refused_not_short_of_a_frame(tmp_path):
    path = tmp_path / "x.trc"
    lines = _trc(GOOD_ROWS).splitlines()
    # Line 5 (X1 Y1 Z1 ...) and the blank line gone: the first data row is now line 5.
    path.write_text("\n".join(lines[:4] + lines[6:]) + "\n")
    for strict in (False, True):
        with pytest.raises(FileFormatError, match="line 5: expected the X1/Y1/Z1 coordinate "
                                                     "labels, got a data row"):
            read_capture(path, strict=strict)


def test_trc_coordinate_labels_out_of_order_are_refused_naming_the_marker(tmp_path):
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS).replace("X2\tY2\tZ2", "Y2\tX2\tZ2"))
    with pytest.raises(FileFormatError, match=r"marker 2 \('b'\) are \['Y2', 'X2', 'Z2'\]"):
        read_capture(path)
    path.write_text(_trc(GOOD_ROWS).replace("\tX2\tY2\tZ2", ""))
    with pytest.raises(FileFormatError, match=r"marker 2 \('b'\) are \[\]"):
        read_capture(path)


def test_trc_with_a_blank_line_5_is_read_with_a_warning(tmp_path):
    path = tmp_path / "x.trc"
    path.write_text(_trc(GOOD_ROWS[:1], frames=1).replace("\t\tX1\tY1\tZ1\tX2\tY2\tZ2", ""))
    with pytest.warns(FileFormatWarning, match="line 5: blank"):
        capture = read_capture(path)
    assert capture.n_frames == 1 and capture.time[0] == 0
    with pytest.raises(FileFormatError, match="line 5: blank"):
        read_capture(path, strict=True)


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_text_that_is_not_utf8_is_refused_naming_file_line_and_byte(tmp_path, suffix):
    good = write_capture(tmp_path / f"good{suffix}", _capture(gaps=False))
    lines = good.read_bytes().split(b"\n")
    lines[1] += b" caf\xe9" if suffix == ".csv" else b""
    if suffix == ".trc":
        lines[3] = lines[3].replace(b"q1", b"q\xe9")
    path = tmp_path / f"latin1{suffix}"
    path.write_bytes(b"\n".join(lines))
    line = 2 if suffix == ".csv" else 4
    with pytest.raises(FileFormatError, match=rf"latin1\{suffix}, line {line}: byte 0xe9 .* "
                                                 "is not UTF-8 text"):
        read_capture(path)


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_utf8_with_a_byte_order_mark_is_read(tmp_path, suffix):
    original = _capture(gaps=False)
    path = write_capture(tmp_path / f"c{suffix}", original)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())  # as Excel saves UTF-8
    _same(original, read_capture(path), ROUNDING_M)


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_a_header_rate_that_disagrees_with_the_times_warns_or_is_refused(tmp_path, suffix):
    capture = _capture(n=20, rate=60.0, gaps=False)
    path = write_capture(tmp_path / f"c{suffix}", capture)
    key = "rate_hz" if suffix == ".csv" else "DataRate"
    text = path.read_text()
    text = (text.replace("# rate_hz: 60", "# rate_hz: 120") if suffix == ".csv"
            else text.replace("\n60\t60\t", "\n120\t60\t"))
    path.write_text(text)
    with pytest.warns(FileFormatWarning, match=rf"{key} = 120 Hz but the time column advances "
                                                 r"by 0.0166\d* s per frame, i.e. 60 Hz"):
        back = read_capture(path)
    assert back.rate_hz == 120 and back.time[1] == pytest.approx(1 / 60, abs=1e-6)
    with pytest.raises(FileFormatError, match=f"{key} = 120 Hz"):
        read_capture(path, strict=True)


def test_times_printed_coarsely_or_with_a_gap_are_no_rate_mismatch(tmp_path):
    path = tmp_path / "coarse.csv"
    times = np.round(np.arange(500) / 240, 3)  # 3 decimals at 240 Hz: steps of 4 and 5 ms
    rows = "".join(f"{t:.3f},1,2,3\n" for t in np.delete(times, 200))  # and one row dropped
    path.write_text("# rate_hz: 240\n# units: mm\ntime,a_x,a_y,a_z\n" + rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error", FileFormatWarning)
        assert read_capture(path).n_frames == 499


# --- options and paths of read_capture / write_capture ------------------------------------------


@pytest.mark.parametrize(("suffix", "accepted"), [(".csv", "strict"), (".trc", "strict"),
                                                  (".c3d", "strict")])
def test_an_unknown_reader_option_is_refused_naming_those_accepted(tmp_path, suffix, accepted):
    path = write_capture(tmp_path / f"c{suffix}", _capture(gaps=False))
    with pytest.raises(FileFormatError, match=rf"the \{suffix} reader does not understand "
                                                 rf"option\(s\) bogus .*it accepts {accepted}"):
        read_capture(path, bogus=1)


def test_an_unknown_writer_option_is_refused_naming_those_accepted(tmp_path):
    with pytest.raises(FileFormatError, match=r"\.c3d writer does not understand option\(s\) "
                                                 "decimals .*it accepts units"):
        write_capture(tmp_path / "c.c3d", _capture(), decimals=3)
    assert not (tmp_path / "c.c3d").exists()


def test_read_and_write_need_a_path_and_an_existing_folder(tmp_path):
    with pytest.raises(FileFormatError, match="must be a file path .* got NoneType None"):
        read_capture(None)
    with pytest.raises(FileFormatError, match="must be a file path"):
        write_capture(None, _capture())
    with pytest.raises(FileFormatError, match=r"the folder .*nodir does not exist; create it"):
        write_capture(tmp_path / "nodir" / "x.csv", _capture())
    with pytest.raises(FileFormatError, match="is a folder, not a capture file"):
        read_capture(tmp_path)


@pytest.mark.parametrize("decimals", [-1, 1.5, "a", 18, True])
@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_writers_refuse_decimals_that_are_not_a_number_of_places(tmp_path, suffix, decimals):
    with pytest.raises(WristlibError, match="decimals must be an integer from 0 to 17"):
        write_capture(tmp_path / f"c{suffix}", _capture(), decimals=decimals)


@pytest.mark.parametrize("suffix", [".csv", ".trc", ".c3d"])
def test_writers_refuse_names_their_reader_would_change(tmp_path, suffix):
    capture = Capture(np.arange(3) / 60, {"a ": np.zeros((3, 3)), "a": np.ones((3, 3))}, 60)
    with pytest.raises(FileFormatError, match="'a ' has blanks around it"):
        write_capture(tmp_path / f"c{suffix}", capture)


@pytest.mark.parametrize("suffix", [".csv", ".trc"])
def test_time_at_megahertz_rates_is_printed_finely_enough_to_read_back(tmp_path, suffix):
    original = Capture(np.arange(5) / 2e6, {"a": np.ones((5, 3))}, 2e6)
    back = read_capture(write_capture(tmp_path / f"c{suffix}", original))
    np.testing.assert_allclose(back.time, original.time, rtol=0, atol=1e-10)


# --- C3D: the structure checked before ezc3d, the rate, and the writer's time axis --------------


def _small_c3d(tmp_path, name="s.c3d"):
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([50.0])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("A", "B")
    c3d["data"]["points"] = np.ones((4, 2, 6))
    c3d.add_parameter("POINT", "UNITS", ["mm"])
    path = tmp_path / name
    c3d.write(str(path))
    return path


def _record(data: bytes, group: str, name: str) -> int:
    """Byte offset of the record of parameter ``name`` of ``group`` (found by its name)."""
    start = (data[0] - 1) * 512
    at = data.index(name.encode(), start)
    while data[at - 2] != len(name) & 0x7F and 256 - data[at - 2] != len(name):
        at = data.index(name.encode(), at + 1)
    return at - 2


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        (lambda b: b[:300], "300 bytes, fewer than the 512 of a C3D header"),
        (lambda b: b"\x02\x51" + b[2:], "header byte 2: 0x51 where every C3D file has the key"),
        (lambda b: b"\x01" + b[1:], "the parameter section pointer is 1"),
        (lambda b: b"\x7f" + b[1:], "would start at byte 64513, past the end"),
        (lambda b: b[:512 + 3] + b"\x07" + b[516:], r"byte 516 \(processor type\)"),
        (lambda b: b[:512 + 3] + b"\x56" + b[516:],
         r"big-endian \(MIPS/SGI\) C3D file, a variant of the format that wristlib does not "
         "support"),
    ],
)
def test_a_c3d_with_a_damaged_header_is_refused_before_ezc3d(tmp_path, damage, message):
    path = _small_c3d(tmp_path)
    path.write_bytes(damage(path.read_bytes()))
    with pytest.raises(FileFormatError, match=message):
        read_capture(path)


_RECORD_DAMAGE = [
    (1, 0x00, "group number 0"),  # the record's group id
    (2 + len("FRAMES"), 0x02, "next record starts at byte .* inside its own data"),
    (2 + len("FRAMES") + 2, 0x07, "data type 7"),
    (2 + len("FRAMES") + 3, 0xFF, "-1 dimensions"),
    (2 + len("FRAMES") + 3, 0x09, "9 dimensions"),
    (2 + len("FRAMES") + 6, 0x90, "description length 144"),
    (2, 0x01, "holds byte 0x01, which is not printable 7-bit ASCII"),
]

# ezc3d can crash the interpreter (SIGSEGV) on such files, so they are read in a child
# process: a crash there fails this test instead of killing the test run.
_READ_EACH = """
import sys
from wristlib.capture import read_capture
from wristlib.errors import FileFormatError
for path in sys.argv[1:]:
    try:
        read_capture(path)
        print("read", flush=True)
    except FileFormatError as err:
        print("FileFormatError:", err, flush=True)
"""


def test_a_c3d_with_a_damaged_parameter_record_is_refused_before_ezc3d(tmp_path):
    original = _small_c3d(tmp_path).read_bytes()
    at = _record(original, "POINT", "FRAMES")
    paths = []
    for i, (offset, value, _) in enumerate(_RECORD_DAMAGE):
        data = bytearray(original)
        data[at + offset] = value
        paths.append(tmp_path / f"damaged{i}.c3d")
        paths[-1].write_bytes(bytes(data))
    result = subprocess.run([sys.executable, "-c", _READ_EACH, *map(str, paths)],
                            capture_output=True, text=True, timeout=120, check=False)
    lines = result.stdout.splitlines()
    assert result.returncode == 0, (f"the reader crashed (status {result.returncode}) on case "
                                    f"{len(lines)}: {_RECORD_DAMAGE[len(lines)]}")
    for line, (_, _, message) in zip(lines, _RECORD_DAMAGE, strict=True):
        assert re.search("FileFormatError: .*not a readable C3D file: .*" + message, line), line


def test_a_c3d_parameter_ezc3d_reads_blindly_must_hold_a_value(tmp_path):
    path = _small_c3d(tmp_path)
    data = bytearray(path.read_bytes())
    at = _record(bytes(data), "POINT", "FRAMES") + 2 + len("FRAMES") + 2
    # FRAMES as a 1-D integer array of 0 values: same record length, but nothing to read.
    assert data[at:at + 2] == b"\x02\x00"
    data[at + 1:at + 4] = b"\x01\x00\x00"
    path.write_bytes(bytes(data))
    with pytest.raises(FileFormatError, match="POINT:FRAMES: it must hold a number"):
        read_capture(path)


@pytest.mark.parametrize("rate", [0.0, -50.0])
def test_a_c3d_rate_that_is_not_positive_is_refused_naming_point_rate(tmp_path, rate):
    path = _small_c3d(tmp_path)  # ezc3d aborts the process when asked to write such a rate
    data = bytearray(path.read_bytes())
    at = _record(bytes(data), "POINT", "RATE") + 2 + len("RATE") + 4
    assert struct.unpack("<f", data[at:at + 4]) == (50.0,)
    data[at:at + 4] = struct.pack("<f", rate)
    data[20:24] = struct.pack("<f", rate)  # the header's rate, which ezc3d falls back on
    path.write_bytes(bytes(data))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no division by zero on the way
        with pytest.raises(FileFormatError, match=rf"s\.c3d: POINT:RATE is {rate:g}; a C3D "
                                                     "file needs a positive frame rate"):
            read_capture(path)


def test_c3d_keeps_the_start_of_the_time_axis(tmp_path):
    original = Capture(5.0 + np.arange(20) / 60, {"a": np.ones((20, 3))}, 60)
    back = read_capture(write_capture(tmp_path / "late.c3d", original))
    np.testing.assert_allclose(back.time, original.time, rtol=0, atol=1e-12)
    assert (tmp_path / "late.c3d").read_bytes()[6:8] == (301).to_bytes(2, "little")


@pytest.mark.parametrize(
    ("time", "message"),
    [
        (np.arange(20) / 100, r"advances by 0.01 s per frame \(100 Hz\), which disagrees"),
        (np.arange(20) / 60 + np.r_[np.zeros(10), 0.004, np.zeros(9)],
         r"frame 10 is at .* off the uniform axis"),
        (np.arange(20) / 60 - 1.0, "starts at -1 s"),
        (np.arange(20) / 60 + 2000.0, "past the largest first frame number"),
    ],
)
def test_c3d_writer_refuses_a_time_axis_it_cannot_hold(tmp_path, time, message):
    capture = Capture(time, {"a": np.ones((20, 3))}, 60)
    with pytest.raises(FileFormatError, match="C3D stores the time axis as a first frame "
                                                 ".*" + message):
        write_capture(tmp_path / "t.c3d", capture)
    assert not (tmp_path / "t.c3d").exists()


def test_a_c3d_longer_than_ezc3d_reads_back_is_said_so_and_not_written(tmp_path):
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([100.0])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ("A",)
    c3d["data"]["points"] = np.ones((4, 1, 70000))
    c3d.add_parameter("POINT", "UNITS", ["mm"])
    path = tmp_path / "long.c3d"
    c3d.write(str(path))  # ezc3d writes all 70000 frames but reads back 65535
    with pytest.warns(FileFormatWarning, match=r"holds at least 69984 frames of 16 bytes but "
                                                  r"only 65535 were read \(ezc3d reads at most "):
        assert read_capture(path).n_frames == 65535
    with pytest.raises(FileFormatError, match="only 65535 were read"):
        read_capture(path, strict=True)
    long = Capture(np.arange(65536) / 100, {"a": np.ones((65536, 3))}, 100)
    with pytest.raises(FileFormatError, match="65536 frames, more than the 65535"):
        write_capture(tmp_path / "again.c3d", long)


def test_a_c3d_rate_that_is_nan_is_refused_naming_point_rate(tmp_path):
    path = _small_c3d(tmp_path)
    data = bytearray(path.read_bytes())
    at = _record(bytes(data), "POINT", "RATE") + 2 + len("RATE") + 4
    data[at:at + 4] = struct.pack("<f", np.nan)
    path.write_bytes(bytes(data))
    with pytest.raises(FileFormatError, match=r"s\.c3d: POINT:RATE is nan; a C3D file needs"):
        read_capture(path)


# --- C3D files the format allows, read as ezc3d reads them -----------------------------------


def _c3d(path, *, labels=("A", "B"), frames=6, rate=50.0, units="mm", analog=None, extra=(),
         seed=0):
    """Write a C3D file with ezc3d: random markers, optional analog channels and parameters.

    ``analog`` is ``(channels, samples per frame)``; ``extra`` holds (group, name, value).
    """
    import ezc3d

    rng = np.random.default_rng(seed)
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([rate])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    points = np.ones((4, len(labels), frames))
    points[:3] = rng.uniform(-500, 500, size=(3, len(labels), frames))
    c3d["data"]["points"] = points
    if analog:
        channels, per_frame = analog
        c3d["parameters"]["ANALOG"]["RATE"]["value"] = np.array([rate * per_frame])
        c3d["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(f"EMG{i}" for i in range(channels))
        c3d["data"]["analogs"] = rng.normal(size=(1, channels, frames * per_frame))
    if units is not None:
        c3d.add_parameter("POINT", "UNITS", [units])
    for group, name, value in extra:
        c3d.add_parameter(group, name, value)
    c3d.write(str(path))
    return path


def _read_quietly(path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a complete, valid file gives no warning at all
        return read_capture(path, **options)


def test_c3d_names_with_spaces_are_read_as_ezc3d_reads_them(tmp_path):
    # Qualisys writes PROCESSING:Uncropped Measurement Length, Vicon SUBJECTS:Marker Diameter;
    # the format asks for 7-bit ASCII names, and every reader accepts the space.
    path = _c3d(tmp_path / "spaces.c3d", labels=("Stick 1", "Stick 2", "RFIN"),
                extra=[("PROCESSING", "Uncropped Measurement Length", [12.5]),
                       ("SUBJECTS", "Marker Diameter", [14.0])])
    assert b"Uncropped Measurement Length" in path.read_bytes()
    capture = _read_quietly(path, strict=True)
    assert capture.names == ["Stick 1", "Stick 2", "RFIN"]
    assert capture.resolve("1") == "Stick 1"  # a space separates a suffix too
    assert_reads_as_ezc3d(capture, path)


def _parameter_blocks(path) -> int:
    data = path.read_bytes()
    return data[(data[0] - 1) * 512 + 2]


@pytest.mark.parametrize("blocks", [0, 1, 200])
def test_a_parameter_block_count_that_disagrees_with_the_data_start_is_not_trusted(tmp_path,
                                                                                  blocks):
    # 300 labels need two blocks of parameters; Peak Performance files store a count shorter
    # than the gap to the data, others store 0; ezc3d and BTK walk the records instead.
    labels = tuple(f"M{i:03d}" for i in range(300))
    path = _c3d(tmp_path / "blocks.c3d", labels=labels, frames=3)
    data = bytearray(path.read_bytes())
    start = (data[0] - 1) * 512
    assert _parameter_blocks(path) >= 2 and struct.unpack("<H", data[16:18])[0] > 3
    data[start + 2] = blocks
    path.write_bytes(bytes(data))
    capture = _read_quietly(path, strict=True)
    assert capture.names == list(labels)
    assert_reads_as_ezc3d(capture, path)


def test_the_frame_size_comes_from_analog_used_and_the_rate_ratio_not_header_word_3(tmp_path):
    # The MotionMonitor case: 840 frames of 8 markers and 16 channels at 7 samples per frame,
    # with header word 3 holding the channel count (16) instead of the 112 values per frame.
    path = _c3d(tmp_path / "analog.c3d", labels=tuple(f"M{i}" for i in range(8)), frames=840,
                rate=100.0, analog=(16, 7))
    data = bytearray(path.read_bytes())
    data_start = struct.unpack("<H", data[16:18])[0]
    section = len(data) - (data_start - 1) * 512
    assert 840 * (8 * 4 + 16 * 7) * 4 == 483840 and 0 <= section - 483840 <= 512
    assert struct.unpack("<HH", data[2:6]) == (8, 112)
    data[4:6] = struct.pack("<H", 16)
    path.write_bytes(bytes(data))
    assert as_ezc3d_reads(path)["time"].size == 840  # ezc3d sizes frames from the parameters
    capture = _read_quietly(path, strict=True)
    assert capture.n_frames == 840 and capture.rate_hz == 100
    assert_reads_as_ezc3d(capture, path)


def test_a_data_section_longer_than_the_header_counts_is_said_so(tmp_path):
    path = _c3d(tmp_path / "long.c3d", frames=400, analog=(2, 4))
    data = bytearray(path.read_bytes())
    data[8:10] = struct.pack("<H", 300)  # header word 5: the last frame
    value = _record(bytes(data), "POINT", "FRAMES") + 2 + len("FRAMES") + 4
    assert struct.unpack("<H", data[value:value + 2]) == (400,)
    data[value:value + 2] = struct.pack("<H", 300)  # ezc3d counts frames from POINT:FRAMES
    path.write_bytes(bytes(data))
    assert as_ezc3d_reads(path)["time"].size == 300
    with pytest.warns(FileFormatWarning, match=r"holds at least 400 frames of 64 bytes but "
                                                  r"only 300 were read \(the header says frames "
                                                  r"1 to 300 and POINT:FRAMES = 300; ezc3d reads "
                                                  "no more"):
        assert read_capture(path).n_frames == 300
    with pytest.raises(FileFormatError, match=r"check the frame count \(header word 5"):
        read_capture(path, strict=True)


def test_a_c3d_without_units_says_how_to_give_them_and_reads_with_them(tmp_path):
    path = _c3d(tmp_path / "nounits.c3d", units=None)
    with pytest.raises(FileFormatError, match=r"POINT:UNITS is missing, so the length unit "
                                                 r"of the markers is unknown; .*"
                                                 r"read_capture\(path, units='mm'\) in Python, "
                                                 r"--units mm on the command line"):
        read_capture(path)
    capture = _read_quietly(path, units="mm")
    assert_reads_as_ezc3d(capture, path, units="mm")
    with pytest.raises(FileFormatError, match="units='furlong': unknown length unit"):
        read_capture(path, units="furlong")


def test_units_given_for_a_file_that_states_others_are_used_with_a_warning(tmp_path):
    path = _c3d(tmp_path / "cm.c3d", units="cm")
    with pytest.warns(FileFormatWarning, match="POINT:UNITS says 'cm' but units='mm' was "
                                                  "given; read as mm"):
        capture = read_capture(path, units="mm")
    assert_reads_as_ezc3d(capture, path, units="mm")
    assert capture.source_units == "mm"
    _read_quietly(path, units="CM")  # the same unit, spelt otherwise: nothing to say


def test_an_unknown_c3d_unit_says_how_to_give_it(tmp_path):
    path = _c3d(tmp_path / "odd.c3d", units="millimetre")
    with pytest.raises(FileFormatError, match=r"POINT:UNITS: unknown length unit "
                                                 r"'millimetre'.*units='mm'"):
        read_capture(path)
    assert_reads_as_ezc3d(_read_quietly(path, units="mm"), path, units="mm")


def test_model_outputs_are_left_out_and_repeated_labels_renamed_as_documented(tmp_path):
    path = _c3d(tmp_path / "pig.c3d", labels=("RFIN", "RFIN", "RWristAngles", "RWRA"),
                extra=[("POINT", "ANGLES", ["RWristAngles"])])
    capture = _read_quietly(path)
    assert capture.names == ["RFIN", "RFIN_2", "RWRA"]
    assert_reads_as_ezc3d(capture, path)


def test_a_c3d_with_analog_channels_only_says_it_holds_no_marker_data(tmp_path):
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([100.0])
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = np.array([1000.0])
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ("EMG1",)
    c3d["data"]["analogs"] = np.zeros((1, 1, 100))
    c3d["data"]["points"] = np.zeros((4, 0, 10))
    path = tmp_path / "emg.c3d"
    c3d.write(str(path))
    with pytest.raises(FileFormatError, match=r"holds no marker data \(POINT:USED = 0, 10 "
                                                 "frames"):
        read_capture(path)


@pytest.mark.parametrize("byte", [0x00, 0x09, 0x7F, 0xC9])
def test_a_name_with_a_control_or_non_ascii_byte_is_damage_named_at_its_byte(tmp_path, byte):
    path = _c3d(tmp_path / "name.c3d")
    data = bytearray(path.read_bytes())
    at = _record(bytes(data), "POINT", "FRAMES")
    data[at + 3] = byte  # the second letter of FRAMES
    path.write_bytes(bytes(data))
    with pytest.raises(FileFormatError, match=rf"parameter record at byte {at + 1}: its name "
                                                 rf".* holds byte 0x{byte:02x}, which is not "
                                                 "printable 7-bit ASCII"):
        read_capture(path)


@given(name=st.text(alphabet=st.characters(min_codepoint=0x21, max_codepoint=0x7E),
                    min_size=1, max_size=12).map(lambda s: f"{s} {s[::-1]}"))
@settings(max_examples=20)
def test_any_printable_ascii_parameter_name_is_accepted(tmp_path_factory, name):
    # The format asks for 7-bit ASCII names; whatever a writer puts there, ezc3d reads it,
    # and so must the structure check.
    path = _c3d(tmp_path_factory.mktemp("names") / "n.c3d", extra=[("PROCESSING", name, [1.0])])
    assert_reads_as_ezc3d(_read_quietly(path, strict=True), path)


@pytest.mark.parametrize("suffix", [".trc", ".c3d"])
def test_reader_warnings_point_at_the_line_that_read_the_file(tmp_path, suffix):
    # A warning shown at the caller's line says where the capture was read; one shown inside
    # wristlib (as when a reader's stacklevel is one short) says nothing to the reader.
    path = write_capture(tmp_path / f"c{suffix}", _capture())
    with pytest.warns(DropoutWarning) as record:
        read_capture(path)
    assert {w.filename for w in record} == {__file__}
