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

from pathlib import Path

import numpy as np

from . import (
    Recording,
    check_names,
    check_rate,
    file_units,
    is_number,
    numbers,
    read_text,
    refuse_or_warn,
    require,
    warn_dropouts,
    write_table,
)

_HEADER_KEYS = ("DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate",
                "OrigDataStartFrame", "OrigNumFrames")


def _fields(line: str, delimiter: str) -> list[str]:
    """The fields of ``line``, blanks around them and empty ones at the end dropped."""
    fields = [f.strip() for f in line.split(delimiter)]
    while fields and not fields[-1]:
        fields.pop()
    return fields


def read(path, *, strict: bool = False, units: str | None = None) -> Recording:
    """Read a TRC file; coordinates in metres.

    Parameters
    ----------
    path : Path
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
    lines = read_text(path, "TRC")
    require(len(lines) >= 5, f"{path}: a TRC file has five header lines; this one has "
            f"{len(lines)} lines in all")
    require(lines[0].startswith("PathFileType"), f"{path}, line 1: a TRC file starts with "
            f"'PathFileType', got {lines[0][:40]!r}")
    require("\t" in lines[0] or "," in lines[0],
            f"{path}, line 1: no tab (or comma) between the fields")
    delimiter = "\t" if "\t" in lines[0] else ","
    if delimiter == ",":
        refuse_or_warn(strict, f"{path}: comma-separated, not tab-separated as TRC is",
                       "; read anyway")
    header = dict(zip(_fields(lines[1], delimiter), _fields(lines[2], delimiter), strict=False))
    for key in ("DataRate", "NumFrames", "NumMarkers"):
        require(header.get(key), f"{path}, lines 2-3: the header has no {key} value")
    values = [header[key] for key in ("DataRate", "NumFrames", "NumMarkers")]
    require(all(is_number(v) and np.isfinite(float(v)) for v in values), f"{path}, line 3: "
            f"DataRate, NumFrames and NumMarkers must be numbers, got {values}")
    rate, frames, declared = float(values[0]), int(float(values[1])), int(float(values[2]))
    scale, unit = file_units(path, header.get("Units"), units, ", line 3: Units")
    names = _trc_marker_names(path, lines, delimiter, declared, strict)
    table = numbers(path, enumerate((line.split(delimiter) for line in lines[5:]), start=6),
                    2 + 3 * len(names), f"Frame#, Time and x, y, z of {len(names)} markers",
                    "columns are missing or extra, or the row is cut short")
    if len(table) != frames:
        refuse_or_warn(strict, f"{path}: the header says NumFrames = {frames} but "
                       f"{len(table)} data rows follow",
                       f"; read the {len(table)} rows present, no frames invented")
    require(not np.isnan(table[:, 1]).any(), f"{path}: the Time column has empty fields")
    markers = {name: table[:, 2 + 3 * i:5 + 3 * i] * scale for i, name in enumerate(names)}
    check_rate(path, table[:, 1], rate, "DataRate", strict)
    warn_dropouts(path, markers)
    return Recording(table[:, 1], markers, rate, unit, f"TRC file {path.name}")


def _trc_marker_names(path: Path, lines: list[str], delimiter: str, declared: int,
                  strict: bool) -> list[str]:
    """The markers' names: line 4, every third column from the third, as BTK reads them.

    The number of markers is that of line 5's coordinate labels (X1 Y1 Z1 ...) when it has
    them, else that of the names; an unnamed one gets ``Unlabeled<i>``, and a NumMarkers that
    disagrees is said so. Each departure warns, or is refused when ``strict``.
    """
    require(delimiter in lines[3] and lines[3].split(delimiter)[0].strip() == "Frame#",
            f"{path}, line 4: expected 'Frame#', 'Time', marker names")
    labels = _fields(lines[4], delimiter)
    require(not any(is_number(f) for f in labels[:3] if f), f"{path}, line 5: expected the "
            f"X1/Y1/Z1 coordinate labels, got a data row ({lines[4][:40]!r}...); the label "
            "line is missing: insert a line '<tab><tab>X1<tab>Y1<tab>Z1<tab>X2...' after the "
            "marker names (line 4)")
    names = _fields(lines[3], delimiter)[2::3]
    # More names than labels is left to the label check, which names the marker concerned.
    count = max(-(-len(labels[2:]) // 3), len(names))
    require(count, f"{path}, line 4: no marker names and, on line 5, no coordinate labels: "
            "the file holds no markers")
    names += [""] * (count - len(names))
    unnamed = [i for i, name in enumerate(names, start=1) if not name]
    for i in unnamed:
        names[i - 1] = _generated_name(i, names)
    if unnamed:
        refuse_or_warn(strict, f"{path}, line 4: marker(s) {unnamed[:10]} have no name (their "
                       "columns hold data)", "; read as " + ", ".join(
                           names[i - 1] for i in unnamed[:3]) + ", ..." * (len(unnamed) > 3))
    if declared != count:
        refuse_or_warn(strict, f"{path}, the header says NumMarkers = {declared} but lines 4-5 "
                       f"give {count} markers", f"; read the {count} that lines 4-5 name")
    require(len(set(names)) == len(names), f"{path}, line 4: some marker names appear twice")
    if not labels:
        refuse_or_warn(strict, f"{path}, line 5: blank where the X1/Y1/Z1 coordinate labels "
                       "belong", "; the data are read from line 6 as x, y, z of each marker")
        return names
    got = [label.upper() for label in labels[2:]]
    want = [f"{axis}{i}" for i in range(1, count + 1) for axis in "XYZ"]
    rule = (f"the reader takes each marker's three columns as x, y, z in that order, so line 5 "
            f"must read X1 Y1 Z1 ... Z{count} after two empty fields")
    # Name the first marker whose labels are off: its axes would be silently swapped. The
    # count covers every label (3 * count >= len(got)), so this checks all of them.
    for i, name in enumerate(names):
        require(got[3 * i:3 * i + 3] == want[3 * i:3 * i + 3], f"{path}, line 5: the coordinate "
                f"labels of marker {i + 1} ({name!r}) are {got[3 * i:3 * i + 3]}, expected "
                f"{want[3 * i:3 * i + 3]}; {rule}")
    return names


def _generated_name(index: int, names: list[str]) -> str:
    """``Unlabeled<index>``, or with a suffix when the file already uses that name."""
    name, extra = f"Unlabeled{index}", 1
    while name in names:
        extra += 1
        name = f"Unlabeled{index}_{extra}"
    return name


def write(path, capture, *, units: str = "mm", decimals: int | None = None) -> None:
    """Write a tab-separated TRC file (``units`` mm by default, as OpenSim expects).

    Coordinates get ``decimals`` places (by default 0.1 µm); a missing marker is ``NaN``.
    """
    check_names(capture, "TRC", "\t\n\r")
    n, m = capture.n_frames, len(capture.names)
    rate = np.format_float_positional(capture.rate_hz, trim="-")
    head = [
        f"PathFileType\t4\t(X/Y/Z)\t{path.name}",
        "\t".join(_HEADER_KEYS),
        "\t".join([rate, rate, str(n), str(m), units, rate, "1", str(n)]),
        "\t".join(["Frame#", "Time"] + [f"{name}\t\t" for name in capture.names]).rstrip("\t"),
        "\t".join(["", ""] + [f"X{i}\tY{i}\tZ{i}" for i in range(1, m + 1)]),
        "",
    ]
    # A drop-out is written NaN, not left empty: OpenSim's reader drops trailing empty fields
    # and then refuses a row whose last marker is missing.
    write_table(path, capture, head, units, decimals, separator="\t", nan="NaN",
                frame_numbers=True)
