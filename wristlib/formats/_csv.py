"""The project's CSV capture format.

A file is UTF-8 text (a leading byte-order mark, as Excel writes, is allowed): comment lines
starting with ``#`` that hold ``key: value`` pairs, then a header row, then one row per frame::

    # wristlib capture
    # rate_hz: 60
    # units: m
    # frames: 3600
    # description: simulated wrist capture (seed 2009)
    time,q1_x,q1_y,q1_z,q2_x,q2_y,q2_z,q3_x,q3_y,q3_z,p_x,p_y,p_z
    0.000000,0.0213512,...

* ``rate_hz`` (hertz) and ``units`` (``m``, ``cm``, ``mm`` or ``um``) are required, so that a
  file in millimetres can never be read as metres (a file without ``units``, or with one
  wristlib does not know, is refused unless the reader is given ``units=``); ``frames`` is
  optional and, when present, must equal the number of rows (a mismatch means the file was
  cut short). A key given twice
  is refused, whatever its values: which one was meant cannot be known.
* A ``rate_hz`` that disagrees with the time column gives a
  :class:`~wristlib.errors.FileFormatWarning` (``strict=True``: refused).
* ``time`` is in seconds; every marker has three columns ``<name>_x``, ``<name>_y``,
  ``<name>_z`` in that order.
* A missing marker (a drop-out) is written ``nan`` (an empty field is read as NaN too).
* The writer prints coordinates with ``decimals`` places in the file's unit (7 in metres:
  0.1 µm) and time with 6 (more above 10 kHz), so that the same capture always gives the same
  bytes.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from . import (
    Recording,
    check_names,
    check_rate,
    file_units,
    is_number,
    numbers,
    read_text,
    require,
    write_table,
)


def _header(path: Path, lines: list[str]) -> tuple[dict[str, str], int]:
    """The ``# key: value`` pairs before the header row, and that row's 1-based line number."""
    meta: dict[str, tuple[str, int]] = {}
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            return {key: value for key, (value, _) in meta.items()}, number
        key, colon, value = stripped.lstrip("#").partition(":")
        key, value = key.strip().lower(), value.strip()
        if colon and key in meta:
            # Keeping either value could be wrong by a factor of 1000 (units) or 2 (rate).
            first, where = meta[key]
            fix = (f"both {value!r}; delete one" if value == first else f"{first!r} on line "
                   f"{where}, then {value!r}; keep the one that is right and delete the other")
            raise FileFormatError(f"{path}, line {number}: {key!r} given twice ({fix})")
        if colon:
            meta[key] = (value, number)
    raise FileFormatError(f"{path}: no header row (a line starting with 'time,') was found")


def _csv_marker_names(path: Path, columns: list[str], line: int) -> list[str]:
    """The marker names of the header row ``time,<name>_x,<name>_y,<name>_z,...``."""
    where = f"{path}, line {line}"
    require(columns and columns[0].strip().lower() == "time",
            f"{where}: the header row must start with 'time', got {columns[:1]}")
    rest = [c.strip() for c in columns[1:]]
    require(rest and not len(rest) % 3, f"{where}: after 'time' there must be three columns "
            f"per marker (<name>_x, <name>_y, <name>_z); got {len(rest)}")
    names = [x[:-2] for x in rest[::3]]
    for i, name in enumerate(names):
        triple = rest[3 * i:3 * i + 3]
        require(name and triple == [f"{name}_{axis}" for axis in "xyz"],
                f"{where}: columns {triple} are not '<name>_x, <name>_y, <name>_z' of "
                "one marker")
    twice = sorted({name for name in names if names.count(name) > 1})
    require(not twice, f"{where}: marker {twice[0] if twice else ''!r} appears twice")
    return names


def read(path, *, strict: bool = False, units: str | None = None) -> Recording:
    """Read a capture in the project's CSV format (module docstring); coordinates in metres.

    Parameters
    ----------
    path : Path
    strict : bool
        Refuse (instead of warning about) a ``rate_hz`` that disagrees with the time column.
    units : str, optional
        The length unit of the coordinates, for a file whose ``units`` line is missing,
        unknown or wrong; by default the file's.

    Raises
    ------
    FileFormatError
        For a file that is not UTF-8 or breaks the format; the message names the line.
    """
    lines = read_text(path, "CSV")
    meta, start = _header(path, lines)
    rate, frames = meta.get("rate_hz"), meta.get("frames")
    require(rate is not None, f"{path}: the header has no '# rate_hz: ...' line; add it "
            "(for example '# rate_hz: 60')")
    require(is_number(rate), f"{path}: rate_hz {rate!r} is not a number")
    require(frames is None or frames.lstrip("+-").isdigit(),
            f"{path}: frames {frames!r} is not an integer")
    scale, unit = file_units(path, meta.get("units"), units, ": the '# units:' line")
    try:
        rows = list(csv.reader(lines[start - 1:]))
    except csv.Error as err:  # e.g. a field over csv's size limit: binary data, not a capture
        raise FileFormatError(f"{path}: not readable as CSV ({err})") from None
    names = _csv_marker_names(path, rows[0], start)
    values = numbers(path, enumerate(rows[1:], start=start + 1), 1 + 3 * len(names),
                     "time and x, y, z of each marker", "the file looks truncated or damaged")
    require(frames is None or int(frames) == len(values), f"{path}: the header says {frames} "
            f"frames but {len(values)} rows follow; the file looks truncated")
    require(not np.isnan(values[:, 0]).any(), f"{path}: the time column has empty fields")
    markers = {name: values[:, 1 + 3 * i:4 + 3 * i] * scale for i, name in enumerate(names)}
    check_rate(path, values[:, 0], float(rate), "rate_hz", strict)
    return Recording(values[:, 0], markers, float(rate), unit, meta.get("description", ""))


def write(path, capture, *, units: str = "m", decimals: int | None = None) -> None:
    """Write ``capture`` in the project's CSV format.

    Parameters
    ----------
    path : Path
    capture : Capture
    units : str
        Length unit of the file (``m`` by default).
    decimals : int, optional
        Decimal places of the coordinates; by default enough for 0.1 µm in ``units``.
    """
    check_names(capture, "CSV", ",\n\r\"")
    description = " ".join(capture.description.split())
    rate = np.format_float_positional(capture.rate_hz, trim="-")
    head = ["# wristlib capture", f"# rate_hz: {rate}", f"# units: {units}",
            f"# frames: {capture.n_frames}"]
    head += [f"# description: {description}"] * bool(description)
    head.append(",".join(["time"] + [f"{name}_{axis}" for name in capture.names
                                     for axis in "xyz"]))
    write_table(path, capture, head, units, decimals, separator=",", nan="nan")
