"""Capture file formats, chosen by extension: CSV (the project's own), TRC and C3D.

Each private module holds one format: :mod:`._csv`, :mod:`._trc`, :mod:`._c3d` (its structure
check in :mod:`._c3d_layout`). Readers take ``strict`` and ``units``; they return a
:class:`Recording` (time, markers in metres, rate, units, description), of which
:func:`wristlib.capture.read_capture` makes a :class:`~wristlib.capture.Capture`; writers take
a capture. This package imports nothing from :mod:`wristlib.capture`: data flow one way, from
the file to the capture, and the formats raise the errors of :mod:`wristlib.errors`.

What the formats share lives here, so that CSV, TRC and C3D say the same thing for the same
fault: :func:`require` refuses, :func:`refuse_or_warn` refuses when ``strict`` and warns
otherwise, :func:`warn` shows a warning at the caller's line (outside wristlib).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Collection, Mapping
from functools import partial
from importlib import import_module
from pathlib import Path
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .. import _checks
from ..errors import DropoutWarning, FileFormatError, FileFormatWarning

__all__ = ["FORMATS", "LENGTH_UNITS", "Recording", "metres_per_unit", "format_for"]

# Each format's module by extension. The options a format takes are the keywords of its
# ``read`` and ``write``, so that this table cannot disagree with them.
FORMATS = {".csv": "_csv", ".trc": "_trc", ".c3d": "_c3d"}
# Factors to metres for the length units that capture files use.
LENGTH_UNITS: Mapping[str, float] = MappingProxyType(
    {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
)
# The header rate and the time column agree when the time step is within this relative
# tolerance of 1 / rate: 1 % is far above the rounding of printed times (6 decimals) and far
# below any real mismatch (a 120 Hz header over 60 Hz times is 100 % off).
RATE_TOLERANCE = 0.01
_HOW_TO_GIVE_UNITS = ("; if you know the unit of its coordinates, give it: read_capture(path, "
                      "units='mm') in Python, --units mm on the command line (one of m, cm, "
                      "mm, um)")

# A FileFormatError with the message (the file, the field, what to do) unless the condition.
require = partial(_checks.require, error=FileFormatError)


def format_for(path, options: Collection[str] = (), kind: str = "reader"):
    """The module of the format of ``path``, by its extension; refuses an unknown one.

    ``options`` are the names of the options given to its ``kind`` (``"reader"`` or
    ``"writer"``): one that it does not take is refused, listing those it does.
    """
    suffix = Path(path).suffix.lower()
    require(suffix in FORMATS, f"unknown capture format {suffix or '(no extension)'!r} for "
            f"{path}; supported: {', '.join(FORMATS)}")
    module = import_module(f"{__name__}.{FORMATS[suffix]}")
    # Every option of a reader or writer is keyword-only with a default, in signature order.
    accepted = (module.read if kind == "reader" else module.write).__kwdefaults__
    unknown = sorted(set(options) - set(accepted))
    require(not unknown, f"the {suffix} {kind} does not understand option(s) "
            f"{', '.join(unknown)} (for {path}); it accepts {', '.join(accepted)}")
    return module


def metres_per_unit(units: str) -> float:
    """The factor that turns a length in ``units`` into metres.

    Parameters
    ----------
    units : str
        One of ``m``, ``cm``, ``mm``, ``um`` (case-insensitive, surrounding blanks ignored).

    Raises
    ------
    WristlibError
        For any other unit, listing the ones understood.
    """
    factor = LENGTH_UNITS.get(str(units).strip().lower())
    _checks.require(factor, f"unknown length unit {units!r}; expected one of "
                    f"{', '.join(LENGTH_UNITS)}")
    return factor


class Recording(NamedTuple):
    """What a reader returns: the arguments of :class:`wristlib.capture.Capture`, in metres.

    The formats come before the capture (data flow one way), so a reader hands over the
    arrays and :func:`wristlib.capture.read_capture` makes the capture of them.
    """

    time: np.ndarray
    markers: dict[str, np.ndarray]
    rate_hz: float
    source_units: str
    description: str


def warn(message: str, category=FileFormatWarning) -> None:
    """Warn at the first line outside wristlib: where the user called it, whatever the depth."""
    frame, level = sys._getframe(1), 2
    while frame is not None and frame.f_globals.get("__name__", "").startswith("wristlib."):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)


def refuse_or_warn(strict: bool, message: str, read_as: str, fix: str = "") -> None:
    """Refuse ``message`` (with ``fix``) when ``strict``; else warn it with how it was read."""
    require(not strict, message + fix)
    warn(message + read_as)


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a float (to name the field that does not)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def file_units(path: Path, stated: str | None, given: str | None,
               where: str) -> tuple[float, str]:
    """Metres per unit of a file's coordinates and the unit's name: ``given``, or ``stated``.

    ``stated`` is what the file says (None when it says nothing), ``given`` the reader's
    ``units=`` option, ``where`` the place of the unit in the file, written after the path
    (``": POINT:UNITS"``). A file without a unit, or with one wristlib does not know, is
    refused with a message that says how to give it; ``given`` is used when it is there, with
    a :class:`~wristlib.errors.FileFormatWarning` when the file states another unit that
    wristlib knows.
    """
    stated = (stated or "").strip()
    scale = LENGTH_UNITS.get(stated.lower())
    if given is None:
        require(stated, f"{path}{where} is missing, so the length unit of the markers is "
                f"unknown{_HOW_TO_GIVE_UNITS}")
        require(scale, f"{path}{where}: unknown length unit {stated!r}; expected one of "
                f"{', '.join(LENGTH_UNITS)}{_HOW_TO_GIVE_UNITS}")
        return scale, stated
    try:
        factor = metres_per_unit(given)
    except ValueError as err:
        raise FileFormatError(f"{path}: units={given!r}: {err}") from None
    # A stated unit wristlib does not know is what units= is for: nothing to say.
    if scale and scale != factor:
        warn(f"{path}{where} says {stated!r} but units={given!r} was given; read as "
             f"{str(given).strip()}")
    return factor, str(given).strip()


def warn_dropouts(path: Path, markers: Mapping[str, np.ndarray]) -> None:
    """A DropoutWarning counting the frames where a marker is missing, if any is."""
    missing = [int(np.isnan(xyz).any(axis=1).sum()) for xyz in markers.values()]
    total, cells = sum(missing), sum(len(xyz) for xyz in markers.values())
    if total:
        warn(f"{path}: {total} of {cells} marker-frames missing ({100 * total / cells:.1f} %) "
             f"in {np.count_nonzero(missing)} marker(s), kept as NaN", DropoutWarning)


def check_names(capture, format_name: str, forbidden: str) -> None:
    """Refuse marker names the format cannot carry, or that its reader would read differently.

    Every reader strips blanks around a name, so ``" a"`` would come back as ``"a"`` (and
    ``"a "`` next to ``"a"`` as a duplicate): such names are refused rather than changed.
    """
    for name in capture.names:
        require(name == name.strip(), f"marker name {name!r} has blanks around it, which the "
                f"{format_name} reader strips; rename it (Capture.select with rename=...)")
        bad = [c for c in forbidden if c in name]
        require(not bad, f"marker name {name!r} cannot be written to {format_name}: it "
                f"contains {bad}")


# --- what the text formats (CSV, TRC) share --------------------------------------------------


def read_text(path: Path, format_name: str) -> list[str]:
    """The lines of ``path`` as UTF-8, a leading byte-order mark (as Excel writes) dropped.

    Raises
    ------
    FileFormatError
        When the bytes are not UTF-8, naming the file, the line and the byte, with the fix.
    """
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig").splitlines()
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        raise FileFormatError(
            f"{path}, line {line}: byte 0x{data[err.start]:02x} at offset {err.start} is not "
            f"UTF-8 text ({err.reason}); a {format_name} file must be UTF-8: save it again as "
            "UTF-8 (it may be Latin-1 / Windows-1252 text, or not a text file at all)") from None


def numbers(path: Path, rows, width: int, expected: str, fix: str) -> np.ndarray:
    """The ``(line number, fields)`` rows as a (rows, ``width``) float array, empty fields NaN.

    Rows whose fields are all blank are skipped. A row with fewer than ``width`` fields, or
    more that are not empty, is refused naming its line, what it should hold (``expected``)
    and ``fix``; so is a field that is not a number.
    """
    rows = [(number, fields) for number, fields in rows if "".join(fields).strip()]
    require(rows, f"{path}: no data rows after the header")
    for number, fields in rows:
        if len(fields) < width or any(f.strip() for f in fields[width:]):
            count = len(fields) if len(fields) < width else max(
                i + 1 for i, f in enumerate(fields) if f.strip())
            raise FileFormatError(f"{path}, line {number}: {count} field(s), expected {width} "
                                  f"({expected}); {fix}")
    cells = [[v if v.strip() else "nan" for v in fields[:width]] for _, fields in rows]
    try:
        return np.array(cells, dtype=float)
    except ValueError:
        line, bad = next((n, v) for (n, _), row in zip(rows, cells, strict=True) for v in row
                         if not is_number(v))
        raise FileFormatError(f"{path}, line {line}: {bad!r} is not a number") from None


def check_rate(path: Path, time: np.ndarray, rate: float, key: str, strict: bool) -> None:
    """Warn (or refuse, when ``strict``) when the header ``rate`` disagrees with ``time``.

    Both the median step (immune to a few gaps) and the mean step over the whole span (immune
    to coarsely printed times) must disagree with ``1 / rate`` before this speaks, so that
    neither a dropped row nor times printed with 3 decimals is mistaken for a wrong rate.
    """
    steps = np.diff(time)
    if time.size < 2 or not np.isfinite(rate) or rate <= 0 or not np.all(steps > 0):
        return  # the capture refuses such a time axis or rate, saying why
    mean_step = float(time[-1] - time[0]) / (time.size - 1)
    if min(abs(float(np.median(steps)) * rate - 1), abs(mean_step * rate - 1)) > RATE_TOLERANCE:
        # The mean step over the span is the better estimate of the rate the times were taken at.
        refuse_or_warn(strict, f"{path}: the header says {key} = {rate:g} Hz but the time column "
                       f"advances by {mean_step:.6g} s per frame, i.e. {1 / mean_step:.4g} Hz; "
                       "one of them is wrong: correct the header or the time column",
                       f"; read with rate_hz = {rate:g} and the times as written")


def write_table(path, capture, head: list[str], units: str, decimals, *, separator: str,
                nan: str, frame_numbers: bool = False) -> None:
    """Write the ``head`` lines, then per frame its time and coordinates in ``units``.

    ``decimals`` is the places of the coordinates (a whole number from 0 to 17; by default
    enough for 0.1 µm), ``nan`` the text of a drop-out; ``frame_numbers`` puts the frame
    number (from 1) first. Time gets 6 decimals (1 µs), more when frames are closer than
    100 µs: two more digits than the frame period needs keep printed times strictly increasing
    and within 1 % of a frame of the true ones at any rate.
    """
    scale = metres_per_unit(units)
    if decimals is None:
        decimals = max(0, int(round(-np.log10(1e-7 / scale))))
    # 17 significant decimals already hold every double; more only adds noise digits.
    decimals = _checks.count(decimals, "decimals", "a whole number of decimal places",
                             maximum=17)
    clock = max(6, int(np.ceil(np.log10(capture.rate_hz))) + 2)
    table = np.column_stack([capture.markers[name] / scale for name in capture.names])
    row = separator.join(["{}"] * frame_numbers + [f"{{:.{clock}f}}"]
                         + [f"{{:.{decimals}f}}"] * table.shape[1])
    # Python writes NaN as "nan" whatever its sign; the format may want another text.
    rows = (row.format(*[frame] * frame_numbers, t, *values).replace("nan", nan)
            for frame, (t, values) in enumerate(zip(capture.time, table, strict=True), start=1))
    Path(path).write_text("\n".join([*head, *rows]) + "\n", encoding="utf-8")
