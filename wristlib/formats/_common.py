"""What the readers and writers share: length units, what a reader returns, and the checks.

Kept apart from the format modules so that CSV, TRC and C3D say the same thing for the same
fault.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .. import _checks
from ..errors import DropoutWarning, FileFormatError, FileFormatWarning, WristlibError

__all__ = ["LENGTH_UNITS", "metres_per_unit", "Recording", "read_text", "check_rate",
           "check_decimals", "check_names", "time_decimals", "file_units", "is_number",
           "warn_dropouts"]

# Factors to metres for the length units that capture files use.
LENGTH_UNITS: Mapping[str, float] = MappingProxyType(
    {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6}
)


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
    key = str(units).strip()
    key = key if key in LENGTH_UNITS else key.lower()
    if key not in LENGTH_UNITS:
        raise WristlibError(
            f"unknown length unit {units!r}; expected one of {', '.join(LENGTH_UNITS)}"
        )
    return LENGTH_UNITS[key]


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


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a float (to name the field that does not)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def warn_dropouts(path: Path, markers: Mapping[str, np.ndarray],
                  stacklevel: int = 5) -> None:
    """A DropoutWarning counting the frames where a marker is missing, if any is."""
    missing = {name: int(np.isnan(xyz).any(axis=1).sum()) for name, xyz in markers.items()}
    dropouts = {k: v for k, v in missing.items() if v}
    if dropouts:
        total = sum(dropouts.values())
        cells = sum(len(xyz) for xyz in markers.values())
        warnings.warn(f"{path}: {total} of {cells} marker-frames missing "
                      f"({100 * total / cells:.1f} %) in {len(dropouts)} marker(s), kept as NaN",
                      DropoutWarning, stacklevel=stacklevel)

# The header rate and the time column agree when the time step is within this relative
# tolerance of 1 / rate: 1 % is far above the rounding of printed times (6 decimals) and far
# below any real mismatch (a 120 Hz header over 60 Hz times is 100 % off).
RATE_TOLERANCE = 0.01


def read_text(path: Path, format_name: str) -> str:
    """The text of ``path`` as UTF-8, a leading byte-order mark (as Excel writes) dropped.

    Raises
    ------
    FileFormatError
        When the bytes are not UTF-8, naming the file, the line and the byte, with the fix.
    """
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        byte = data[err.start]
        raise FileFormatError(
            f"{path}, line {line}: byte 0x{byte:02x} at offset {err.start} is not UTF-8 text "
            f"({err.reason}); a {format_name} file must be UTF-8: save it again as UTF-8 (it may "
            "be Latin-1 / Windows-1252 text, or not a text file at all)") from None


def check_rate(path: Path, time: np.ndarray, rate: float, key: str, strict: bool,
               stacklevel: int = 5) -> None:
    """Warn (or refuse, when ``strict``) when the header ``rate`` disagrees with ``time``.

    Both the median step (immune to a few gaps) and the mean step over the whole span (immune
    to coarsely printed times) must disagree with ``1 / rate`` before this speaks, so that
    neither a dropped row nor times printed with 3 decimals is mistaken for a wrong rate.
    """
    if time.size < 2 or not np.isfinite(rate) or rate <= 0 or not np.all(np.diff(time) > 0):
        return  # the capture refuses such a time axis or rate, saying why
    steps = np.diff(time)
    median_step = float(np.median(steps))
    mean_step = float(time[-1] - time[0]) / (time.size - 1)
    if not (abs(median_step * rate - 1) > RATE_TOLERANCE
            and abs(mean_step * rate - 1) > RATE_TOLERANCE):
        return
    # The mean step over the span is the better estimate of the rate the times were taken at.
    message = (f"{path}: the header says {key} = {rate:g} Hz but the time column advances by "
               f"{mean_step:.6g} s per frame, i.e. {1 / mean_step:.4g} Hz; one of them is "
               "wrong: correct the header or the time column")
    if strict:
        raise FileFormatError(message)
    warnings.warn(message + f"; read with rate_hz = {rate:g} and the times as written",
                  FileFormatWarning, stacklevel=stacklevel)


def check_decimals(decimals, default: int) -> int:
    """``decimals`` as a whole number of places from 0 to 17, ``default`` for None."""
    if decimals is None:
        return default
    # 17 significant decimals already hold every double; more only adds noise digits.
    return _checks.count(decimals, "decimals", "a whole number of decimal places", maximum=17)


def check_names(capture, format_name: str, forbidden: str) -> None:
    """Refuse marker names the format cannot carry, or that its reader would read differently.

    Every reader strips blanks around a name, so ``" a"`` would come back as ``"a"`` (and
    ``"a "`` next to ``"a"`` as a duplicate): such names are refused rather than changed.
    """
    for name in capture.names:
        if name != name.strip():
            raise FileFormatError(f"marker name {name!r} has blanks around it, which the "
                                  f"{format_name} reader strips; rename it (Capture.select "
                                     "with rename=...)")
        bad = [c for c in forbidden if c in name]
        if bad:
            raise FileFormatError(f"marker name {name!r} cannot be written to "
                                  f"{format_name}: it contains {bad}")


def _how_to_give_units(message: str) -> str:
    return (f"{message}; if you know the unit of its coordinates, give it: "
            "read_capture(path, units='mm') in Python, --units mm on the command line (one of "
            "m, cm, mm, um)")


def file_units(path: Path, stated: str | None, given: str | None, where: str,
               stacklevel: int = 5) -> tuple[float, str]:
    """Metres per unit of a file's coordinates and the unit's name: ``given``, or ``stated``.

    ``stated`` is what the file says (None when it says nothing), ``given`` the reader's
    ``units=`` option, ``where`` the place of the unit in the file, written after the path
    (``": POINT:UNITS"``). A file without a unit, or with one wristlib does not know, is
    refused with a message that says how to give it; ``given`` is used when it is there, with
    a :class:`~wristlib.errors.FileFormatWarning` when the file states another unit that
    wristlib knows.
    """
    stated = stated.strip() if isinstance(stated, str) and stated.strip() else None
    if given is not None:
        try:
            scale = metres_per_unit(given)
        except ValueError as err:
            raise FileFormatError(f"{path}: units={given!r}: {err}") from None
        try:
            # A stated unit wristlib does not know is what units= is for: nothing to say.
            differs = stated is not None and metres_per_unit(stated) != scale
        except ValueError:
            differs = False
        if differs:
            warnings.warn(f"{path}{where} says {stated!r} but units={given!r} was given; read "
                          f"as {str(given).strip()}", FileFormatWarning, stacklevel=stacklevel)
        return scale, str(given).strip()
    if stated is None:
        raise FileFormatError(_how_to_give_units(
            f"{path}{where} is missing, so the length unit of the markers is unknown"))
    try:
        return metres_per_unit(stated), stated
    except ValueError as err:
        raise FileFormatError(_how_to_give_units(f"{path}{where}: {err}")) from None


def time_decimals(rate_hz: float) -> int:
    """Decimals of the printed time: 6 (1 µs), more when frames are closer than 100 µs.

    Two more digits than the frame period needs keep printed times strictly increasing and
    within 1 % of a frame of the true ones at any rate.
    """
    return max(6, int(np.ceil(np.log10(rate_hz))) + 2)
