"""TRC marker files (OpenSim and most capture software), tab-separated.

Layout (``\\t`` between fields)::

    PathFileType  4  (X/Y/Z)  name.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  ...
    60  60  3600  4  mm  60  1  3600
    Frame#  Time  q1  <empty>  <empty>  q2  ...
    <empty>  <empty>  X1  Y1  Z1  X2  Y2  Z2 ...
    <blank line>
    1  0.000000  ...

The reader

* reads UTF-8 text (a leading byte-order mark allowed) and refuses any other encoding;
* accepts comma-separated files too (with a :class:`~wristlib.errors.FileFormatWarning`,
  since that is not TRC);
* checks that line 5 holds the coordinate labels ``X1 Y1 Z1 X2 ...`` in that order (a blank
  line 5 is read with a :class:`~wristlib.errors.FileFormatWarning`); a data row there means
  the label line is missing, and is refused rather than read as labels, which would lose the
  first frame;
* converts ``Units`` (``m``, ``cm``, ``mm``, ``um``) to metres; a missing or unknown unit is
  refused with a message that says how to give it (``read_capture(path, units="mm")``,
  ``--units mm``), and ``units=`` overrides a stated unit with a
  :class:`~wristlib.errors.FileFormatWarning`;
* takes the marker names from line 4 (every third column from the third) and their number
  from line 5's coordinate labels, as BTK does: a ``NumMarkers`` that disagrees with them is
  read with a :class:`~wristlib.errors.FileFormatWarning` naming both counts (BTK warns the
  same way; OpenSim 4.6 refuses such a file), and a marker whose name is empty but whose
  columns are labelled is read as ``Unlabeled<i>`` (``i`` its place, as in ``X<i>``) with a
  warning (BTK skips empty names and OpenSim refuses them); ``strict=True`` refuses both;
* reads an empty field as a missing marker (NaN, a drop-out) and reports drop-outs with a
  :class:`~wristlib.errors.DropoutWarning`;
* when ``NumFrames`` disagrees with the rows that follow, reads the rows that are there and
  warns (``strict=False``, the default) or refuses (``strict=True``); it never invents frames;
* refuses a data row with fewer fields than ``2 + 3 * markers``, naming the line;
* warns with a :class:`~wristlib.errors.FileFormatWarning` when ``DataRate`` disagrees with
  the Time column (``strict=True``: refuses).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..errors import FileFormatError, FileFormatWarning
from ._common import (
    Recording,
    check_decimals,
    check_names,
    check_rate,
    file_units,
    is_number,
    metres_per_unit,
    read_text,
    time_decimals,
    warn_dropouts,
)

__all__ = ["read", "write", "READ_OPTIONS", "WRITE_OPTIONS"]

READ_OPTIONS = ("strict", "units")
WRITE_OPTIONS = ("units", "decimals")

_HEADER_KEYS = ("DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate",
                "OrigDataStartFrame", "OrigNumFrames")


def _trim(fields: list[str]) -> list[str]:
    while fields and not fields[-1].strip():
        fields.pop()
    return fields


def read(path, *, strict: bool = False, units: str | None = None) -> Recording:
    """Read a TRC file; coordinates in metres.

    Parameters
    ----------
    path : str or Path
    strict : bool
        Refuse (instead of warning about) a frame count or marker count that disagrees with
        the file's rows or names, unnamed markers, a comma-separated file, a blank line 5, and
        a DataRate that disagrees with the times.
    units : str, optional
        The length unit of the coordinates (``m``, ``cm``, ``mm``, ``um``), for a file whose
        ``Units`` is missing, unknown or wrong; by default the file's.

    Raises
    ------
    FileFormatError
        For a file that is not UTF-8 or breaks the format; the message names the line.
    """
    path = Path(path)
    lines = read_text(path, "TRC").splitlines()
    delimiter = _delimiter(path, lines, strict)
    header = _header(path, lines, delimiter)
    scale, unit = file_units(path, header.get("Units") or None, units, ", line 3: Units")
    names = _marker_names(path, lines, delimiter, int(header["NumMarkers"]), strict)
    table = _rows(path, lines[5:], delimiter, len(names))
    if len(table) != header["NumFrames"]:
        message = (f"{path}: the header says NumFrames = {header['NumFrames']} but {len(table)} "
                   "data rows follow")
        if strict:
            raise FileFormatError(message)
        warnings.warn(message + f"; read the {len(table)} rows present, no frames invented",
                      FileFormatWarning, stacklevel=4)
    if np.isnan(table[:, 1]).any():
        raise FileFormatError(f"{path}: the Time column has empty fields")
    markers = {name: table[:, 2 + 3 * i:5 + 3 * i] * scale for i, name in enumerate(names)}
    check_rate(path, table[:, 1], header["DataRate"], "DataRate", strict)
    warn_dropouts(path, markers)
    return Recording(table[:, 1], markers, header["DataRate"], unit, f"TRC file {path.name}")


def _delimiter(path: Path, lines: list[str], strict: bool) -> str:
    """Tab, or a comma with a warning (refused when ``strict``), after the first checks."""
    if len(lines) < 5:
        raise FileFormatError(f"{path}: a TRC file has five header lines; this one has "
                              f"{len(lines)} lines in all")
    if not lines[0].startswith("PathFileType"):
        raise FileFormatError(f"{path}, line 1: a TRC file starts with 'PathFileType', "
                              f"got {lines[0][:40]!r}")
    if "\t" in lines[0]:
        return "\t"
    if "," in lines[0]:
        message = f"{path}: comma-separated, not tab-separated as TRC is"
        if strict:
            raise FileFormatError(message)
        warnings.warn(message + "; read anyway", FileFormatWarning, stacklevel=5)
        return ","
    raise FileFormatError(f"{path}, line 1: no tab (or comma) between the fields")


def _header(path: Path, lines: list[str], delimiter: str) -> dict:
    """The keys of line 2 with the values of line 3; the numbers as numbers."""
    keys = [k.strip() for k in _trim(lines[1].split(delimiter))]
    values = [v.strip() for v in lines[2].split(delimiter)][:len(keys)]
    header: dict = dict(zip(keys, values, strict=False))
    for key in ("DataRate", "NumFrames", "NumMarkers"):
        if not header.get(key):
            raise FileFormatError(f"{path}, lines 2-3: the header has no {key} value")
    try:
        header["DataRate"] = float(header["DataRate"])
        header["NumFrames"] = int(float(header["NumFrames"]))
        header["NumMarkers"] = int(float(header["NumMarkers"]))
    except ValueError:
        raise FileFormatError(f"{path}, line 3: DataRate, NumFrames and NumMarkers must be "
                              f"numbers, got {values[:4]}") from None
    return header


def _marker_names(path: Path, lines: list[str], delimiter: str, declared: int,
                  strict: bool) -> list[str]:
    """The markers' names: line 4, every third column from the third, as BTK reads them.

    The number of markers is that of line 5's coordinate labels (X1 Y1 Z1 ...) when it has
    them, else that of the names; an unnamed one gets ``Unlabeled<i>``, and a NumMarkers that
    disagrees is said so. Each departure warns, or is refused when ``strict``.
    """
    name_fields = lines[3].split(delimiter)
    if len(name_fields) < 2 or name_fields[0].strip() != "Frame#":
        raise FileFormatError(f"{path}, line 4: expected 'Frame#', 'Time', marker names")
    names = [n.strip() for n in _trim(name_fields)[2::3]]
    labelled = _coordinate_count(lines[4], delimiter)
    # More names than labels is left to the label check, which names the marker concerned.
    count = max(labelled, len(names))
    names += [""] * (count - len(names))
    if count == 0:
        raise FileFormatError(f"{path}, line 4: no marker names and, on line 5, no "
                              "coordinate labels: the file holds no markers")
    unnamed = [i for i, name in enumerate(names, start=1) if not name]
    for i in unnamed:
        names[i - 1] = _generated_name(i, names)
    notes = []
    if unnamed:
        notes.append(f"line 4: marker(s) {unnamed[:10]} have no name (their columns hold "
                     f"data); read as {', '.join(names[i - 1] for i in unnamed[:3])}"
                     + (", ..." if len(unnamed) > 3 else ""))
    if declared != count:
        notes.append(f"the header says NumMarkers = {declared} but lines 4-5 give {count} "
                     f"markers; read the {count} that lines 4-5 name")
    for note in notes:
        if strict:
            raise FileFormatError(f"{path}, {note}")
        warnings.warn(f"{path}, {note}", FileFormatWarning, stacklevel=5)
    if len(set(names)) != len(names):
        raise FileFormatError(f"{path}, line 4: some marker names appear twice")
    _check_coordinate_labels(path, lines[4], delimiter, names, strict)
    return names


def _generated_name(index: int, names: list[str]) -> str:
    """``Unlabeled<index>``, or with a suffix when the file already uses that name."""
    name, extra = f"Unlabeled{index}", 1
    while name in names:
        extra += 1
        name = f"Unlabeled{index}_{extra}"
    return name


def _coordinate_count(line: str, delimiter: str) -> int:
    """Markers labelled on line 5 (``X1 Y1 Z1 ... Zn`` -> n), 0 for a line without labels."""
    fields = [f.strip() for f in _trim(line.split(delimiter))][2:]
    if not fields or any(is_number(f) for f in fields[:3] if f):
        return 0
    return -(-len(fields) // 3)


def _rows(path: Path, lines: list[str], delimiter: str, markers: int) -> np.ndarray:
    """The data rows from line 6 as a (frames, 2 + 3 markers) array, empty fields NaN."""
    width = 2 + 3 * markers
    rows = []
    for number, line in enumerate(lines, start=6):
        fields = line.split(delimiter)
        if not "".join(fields).strip():
            continue  # the blank line after the header, or a trailing one
        if len(_trim(list(fields))) > width:
            raise FileFormatError(f"{path}, line {number}: {len(_trim(fields))} fields, more "
                                  f"than the {width} of Frame#, Time and {markers} markers")
        if len(fields) < width:
            raise FileFormatError(f"{path}, line {number}: {len(fields)} fields, expected "
                                  f"{width} (Frame#, Time and x, y, z of {markers} "
                                     "markers); columns are missing or the row is cut short")
        try:
            rows.append([float(v) if v.strip() else np.nan for v in fields[:width]])
        except ValueError:
            bad = next(v for v in fields[:width] if v.strip() and not is_number(v))
            raise FileFormatError(f"{path}, line {number}: {bad!r} is not a number") from None
    if not rows:
        raise FileFormatError(f"{path}: no data rows after the header")
    return np.asarray(rows)


def _check_coordinate_labels(path: Path, line: str, delimiter: str, names: list[str],
                             strict: bool) -> None:
    """Line 5 must be ``<empty> <empty> X1 Y1 Z1 X2 ...``: the reader takes columns in order."""
    fields = [f.strip() for f in _trim(line.split(delimiter))]
    if not fields:
        message = (f"{path}, line 5: blank where the X1/Y1/Z1 coordinate labels belong; the "
                   "data are read from line 6 as x, y, z of each marker")
        if strict:
            raise FileFormatError(message)
        warnings.warn(message, FileFormatWarning, stacklevel=6)
        return
    if any(is_number(f) for f in fields[:3] if f):
        raise FileFormatError(
            f"{path}, line 5: expected the X1/Y1/Z1 coordinate labels, got a data row "
                              f"({line[:40]!r}...); the label line is missing: insert a line "
            "'<tab><tab>X1<tab>Y1<tab>Z1<tab>X2...' after the marker names (line 4)")
    labels = [label.upper() for label in fields[2:]]
    expected = [f"{axis}{i}" for i in range(1, len(names) + 1) for axis in "XYZ"]
    if labels == expected:
        return
    rule = (f"the reader takes each marker's three columns as x, y, z in that order, so line 5 "
            f"must read X1 Y1 Z1 ... Z{len(names)} after two empty fields")
    # Name the first marker whose labels are off: its axes would be silently swapped.
    for i, name in enumerate(names):
        got, want = labels[3 * i:3 * i + 3], expected[3 * i:3 * i + 3]
        if got != want:
            raise FileFormatError(f"{path}, line 5: the coordinate labels of marker {i + 1} "
                                  f"({name!r}) are {got}, expected {want}; {rule}")
    raise FileFormatError(f"{path}, line 5: {len(labels)} coordinate labels for "
                          f"{len(names)} markers (expected {len(expected)}); {rule}")


def write(path, capture, *, units: str = "mm", decimals: int | None = None) -> None:
    """Write a tab-separated TRC file (``units`` mm by default, as OpenSim expects).

    Coordinates get ``decimals`` places (by default 0.1 µm); a missing marker is ``NaN``.
    """
    path = Path(path)
    scale = metres_per_unit(units)
    decimals = check_decimals(decimals, max(0, int(round(-np.log10(1e-7 / scale)))))
    check_names(capture, "TRC", "\t\n\r")
    n, m = capture.n_frames, len(capture.names)
    rate = np.format_float_positional(capture.rate_hz, trim="-")
    lines = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "\t".join(_HEADER_KEYS),
        "\t".join([rate, rate, str(n), str(m), units, rate, "1", str(n)]),
        "\t".join(["Frame#", "Time"] + [f"{name}\t\t" for name in capture.names]).rstrip("\t"),
        "\t".join(["", ""] + [f"X{i}\tY{i}\tZ{i}" for i in range(1, m + 1)]),
        "",
    ]
    table = np.column_stack([capture.markers[name] / scale for name in capture.names])
    number = f"{{:.{decimals}f}}"
    clock = f"{{:.{time_decimals(capture.rate_hz)}f}}"
    for frame, (t, row) in enumerate(zip(capture.time, table, strict=True), start=1):
        # A drop-out is written NaN, not left empty: OpenSim's reader drops trailing empty
        # fields and then refuses a row whose last marker is missing.
        cells = ["NaN" if np.isnan(v) else number.format(v) for v in row]
        lines.append("\t".join([str(frame), clock.format(t)] + cells))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
