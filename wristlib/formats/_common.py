"""Checks shared by the text readers and the writers: encoding, rate against time, options.

Kept apart from the format modules so that CSV and TRC say the same thing for the same fault.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..capture import (
    Capture,
    CaptureFormatError,
    RateMismatchWarning,
    UnitsOverrideWarning,
    metres_per_unit,
)

__all__ = ["read_text", "check_rate", "check_decimals", "check_names", "time_decimals",
           "file_units"]

# The header rate and the time column agree when the time step is within this relative
# tolerance of 1 / rate: 1 % is far above the rounding of printed times (6 decimals) and far
# below any real mismatch (a 120 Hz header over 60 Hz times is 100 % off).
RATE_TOLERANCE = 0.01


def read_text(path: Path, format_name: str) -> str:
    """The text of ``path`` as UTF-8, a leading byte-order mark (as Excel writes) dropped.

    Raises
    ------
    CaptureFormatError
        When the bytes are not UTF-8, naming the file, the line and the byte, with the fix.
    """
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        byte = data[err.start]
        raise CaptureFormatError(
            f"{path}, line {line}: byte 0x{byte:02x} at offset {err.start} is not UTF-8 text "
            f"({err.reason}); a {format_name} file must be UTF-8: save it again as UTF-8 (it may "
            "be Latin-1 / Windows-1252 text, or not a text file at all)") from None


def check_rate(path: Path, time: np.ndarray, rate: float, key: str, strict: bool,
               stacklevel: int = 4) -> None:
    """Warn (or refuse, when ``strict``) when the header ``rate`` disagrees with ``time``.

    Both the median step (immune to a few gaps) and the mean step over the whole span (immune
    to coarsely printed times) must disagree with ``1 / rate`` before this speaks, so that
    neither a dropped row nor times printed with 3 decimals is mistaken for a wrong rate.
    """
    if time.size < 2 or not np.isfinite(rate) or rate <= 0:
        return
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
        raise CaptureFormatError(message)
    warnings.warn(message + f"; read with rate_hz = {rate:g} and the times as written",
                  RateMismatchWarning, stacklevel=stacklevel)


def check_decimals(decimals, default: int) -> int:
    """``decimals`` as a whole number of places from 0 to 17, ``default`` for None."""
    if decimals is None:
        return default
    if isinstance(decimals, bool) or not isinstance(decimals, int | np.integer):
        raise CaptureFormatError(f"decimals must be a whole number of decimal places, got "
                                 f"{type(decimals).__name__} {decimals!r}")
    # 17 significant decimals already hold every double; more only adds noise digits.
    if not 0 <= decimals <= 17:
        raise CaptureFormatError(f"decimals must be from 0 to 17, got {decimals}")
    return int(decimals)


def check_names(capture: Capture, format_name: str, forbidden: str) -> None:
    """Refuse marker names the format cannot carry, or that its reader would read differently.

    Every reader strips blanks around a name, so ``" a"`` would come back as ``"a"`` (and
    ``"a "`` next to ``"a"`` as a duplicate): such names are refused rather than changed.
    """
    for name in capture.names:
        if name != name.strip():
            raise CaptureFormatError(f"marker name {name!r} has blanks around it, which the "
                                     f"{format_name} reader strips; rename it (Capture.select "
                                     "with rename=...)")
        bad = [c for c in forbidden if c in name]
        if bad:
            raise CaptureFormatError(f"marker name {name!r} cannot be written to "
                                     f"{format_name}: it contains {bad}")


def _how_to_give_units(message: str) -> str:
    return (f"{message}; if you know the unit of its coordinates, give it: "
            "read_capture(path, units='mm') in Python, --units mm on the command line (one of "
            "m, cm, mm, um)")


def file_units(path: Path, stated: str | None, given: str | None, where: str,
               stacklevel: int = 4) -> tuple[float, str]:
    """Metres per unit of a file's coordinates and the unit's name: ``given``, or ``stated``.

    ``stated`` is what the file says (None when it says nothing), ``given`` the reader's
    ``units=`` option, ``where`` the place of the unit in the file, written after the path
    (``": POINT:UNITS"``). A file without a unit, or with one wristlib does not know, is
    refused with a message that says how to give it; ``given`` is used when it is there, with
    a :class:`~wristlib.capture.UnitsOverrideWarning` when the file states another unit that
    wristlib knows.
    """
    stated = stated.strip() if isinstance(stated, str) and stated.strip() else None
    if given is not None:
        try:
            scale = metres_per_unit(given)
        except ValueError as err:
            raise CaptureFormatError(f"{path}: units={given!r}: {err}") from None
        try:
            # A stated unit wristlib does not know is what units= is for: nothing to say.
            differs = stated is not None and metres_per_unit(stated) != scale
        except ValueError:
            differs = False
        if differs:
            warnings.warn(f"{path}{where} says {stated!r} but units={given!r} was given; read "
                          f"as {str(given).strip()}", UnitsOverrideWarning, stacklevel=stacklevel)
        return scale, str(given).strip()
    if stated is None:
        raise CaptureFormatError(_how_to_give_units(
            f"{path}{where} is missing, so the length unit of the markers is unknown"))
    try:
        return metres_per_unit(stated), stated
    except ValueError as err:
        raise CaptureFormatError(_how_to_give_units(f"{path}{where}: {err}")) from None


def time_decimals(rate_hz: float) -> int:
    """Decimals of the printed time: 6 (1 µs), more when frames are closer than 100 µs.

    Two more digits than the frame period needs keep printed times strictly increasing and
    within 1 % of a frame of the true ones at any rate.
    """
    return max(6, int(np.ceil(np.log10(rate_hz))) + 2)
