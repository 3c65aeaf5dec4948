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
)

__all__ = ["read", "write", "READ_OPTIONS", "WRITE_OPTIONS"]

READ_OPTIONS = ("strict", "units")
WRITE_OPTIONS = ("units", "decimals")

_AXES = ("x", "y", "z")


def _header(path: Path, lines: list[str]):
    meta: dict[str, str] = {}
    where: dict[str, int] = {}
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            return meta, number
        body = stripped.lstrip("#").strip()
        if ":" in body:
            key, value = body.split(":", 1)
            key, value = key.strip().lower(), value.strip()
            if key in meta:
                # Keeping either value could be wrong by a factor of 1000 (units) or 2 (rate).
                if value == meta[key]:
                    fix = f"both {value!r}; delete one"
                else:
                    fix = (f"{meta[key]!r} on line {where[key]}, then {value!r}; keep the one "
                           "that is right and delete the other")
                raise FileFormatError(f"{path}, line {number}: {key!r} given twice ({fix})")
            meta[key] = value
            where[key] = number
    raise FileFormatError(f"{path}: no header row (a line starting with 'time,') was found")


def _marker_names(path: Path, columns: list[str], line: int) -> list[str]:
    if not columns or columns[0].strip().lower() != "time":
        raise FileFormatError(f"{path}, line {line}: the header row must start with 'time', "
                              f"got {columns[:1]}")
    rest = [c.strip() for c in columns[1:]]
    if not rest or len(rest) % 3:
        raise FileFormatError(f"{path}, line {line}: after 'time' there must be three columns "
                              f"per marker (<name>_x, <name>_y, <name>_z); got {len(rest)}")
    names = []
    for i in range(0, len(rest), 3):
        triple = rest[i:i + 3]
        name = triple[0][:-2]
        if not name or [c[-2:] for c in triple] != ["_x", "_y", "_z"] or any(
                c[:-2] != name for c in triple):
            raise FileFormatError(f"{path}, line {line}: columns {triple} are not "
                                  f"'<name>_x, <name>_y, <name>_z' of one marker")
        if name in names:
            raise FileFormatError(f"{path}, line {line}: marker {name!r} appears twice")
        names.append(name)
    return names


def read(path, *, strict: bool = False, units: str | None = None) -> Recording:
    """Read a capture in the project's CSV format (module docstring); coordinates in metres.

    Parameters
    ----------
    path : str or Path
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
    path = Path(path)
    text = read_text(path, "CSV")
    lines = text.splitlines()
    meta, header_line = _header(path, lines)
    if "rate_hz" not in meta:
        raise FileFormatError(f"{path}: the header has no '# rate_hz: ...' line; add it "
                              "(for example '# rate_hz: 60')")
    try:
        rate = float(meta["rate_hz"])
    except ValueError:
        raise FileFormatError(f"{path}: rate_hz {meta['rate_hz']!r} is not a number") from None
    scale, unit = file_units(path, meta.get("units"), units, ": the '# units:' line")
    try:
        rows = list(csv.reader(lines[header_line - 1:]))
    except csv.Error as err:  # e.g. a field over csv's size limit: binary data, not a capture
        raise FileFormatError(f"{path}: not readable as CSV ({err})") from None
    names = _marker_names(path, rows[0], header_line)
    width = 1 + 3 * len(names)
    values = np.empty((len(rows) - 1, width))
    count = 0
    for offset, row in enumerate(rows[1:], start=1):
        number = header_line + offset
        if not row or not "".join(row).strip():
            continue
        if len(row) != width:
            raise FileFormatError(f"{path}, line {number}: {len(row)} field(s), expected "
                                  f"{width}; the file looks truncated or damaged")
        try:
            values[count] = [float(v) if v.strip() else np.nan for v in row]
        except ValueError:
            bad = next(v for v in row if v.strip() and not is_number(v))
            raise FileFormatError(f"{path}, line {number}: {bad!r} is not a number") from None
        count += 1
    values = values[:count]
    if "frames" in meta:
        try:
            declared = int(meta["frames"])
        except ValueError:
            raise FileFormatError(
                                  f"{path}: frames {meta['frames']!r} is not an integer") from None
        if declared != count:
            raise FileFormatError(f"{path}: the header says {declared} frames but {count} rows "
                                  "follow; the file looks truncated")
    if count == 0:
        raise FileFormatError(f"{path}: no data rows after the header")
    if np.isnan(values[:, 0]).any():
        raise FileFormatError(f"{path}: the time column has empty fields")
    markers = {name: values[:, 1 + 3 * i:4 + 3 * i] * scale for i, name in enumerate(names)}
    check_rate(path, values[:, 0], rate, "rate_hz", strict)
    return Recording(values[:, 0], markers, rate, unit, meta.get("description", ""))


def write(path, capture, *, units: str = "m", decimals: int | None = None) -> None:
    """Write ``capture`` in the project's CSV format.

    Parameters
    ----------
    path : str or Path
    capture : Capture
    units : str
        Length unit of the file (``m`` by default).
    decimals : int, optional
        Decimal places of the coordinates; by default enough for 0.1 µm in ``units``.
    """
    path = Path(path)
    scale = metres_per_unit(units)
    decimals = check_decimals(decimals, max(0, int(round(-np.log10(1e-7 / scale)))))
    check_names(capture, "CSV", ",\n\r\"")
    header = ["time"] + [f"{name}_{axis}" for name in capture.names for axis in _AXES]
    table = np.column_stack([capture.markers[name] / scale for name in capture.names])
    description = " ".join(capture.description.split())
    rate = np.format_float_positional(capture.rate_hz, trim="-")
    lines = ["# wristlib capture", f"# rate_hz: {rate}", f"# units: {units}",
             f"# frames: {capture.n_frames}"]
    if description:
        lines.append(f"# description: {description}")
    lines.append(",".join(header))
    number = f"{{:.{decimals}f}}"
    clock = f"{{:.{time_decimals(capture.rate_hz)}f}}"
    for t, row in zip(capture.time, table, strict=True):
        lines.append(",".join([clock.format(t)] + [number.format(v) for v in row]))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
