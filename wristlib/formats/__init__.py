"""Capture file formats, chosen by extension: CSV (the project's own), TRC and C3D.

Each private module holds one format: :mod:`._csv`, :mod:`._trc`, :mod:`._c3d` (its structure
check in :mod:`._c3d_layout`). Readers take ``strict`` and ``units``; they return a
:class:`Recording` (time, markers in metres, rate, units, description), of which
:func:`wristlib.capture.read_capture` makes a :class:`~wristlib.capture.Capture`; writers take
a capture. This package imports nothing from :mod:`wristlib.capture`: data flow one way, from
the file to the capture, and the formats raise the errors of :mod:`wristlib.errors`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from ..errors import FileFormatError
from ._common import LENGTH_UNITS, Recording, metres_per_unit

__all__ = ["FORMATS", "LENGTH_UNITS", "Recording", "metres_per_unit", "format_for",
           "check_options", "read"]

FORMATS = {".csv": "_csv", ".trc": "_trc", ".c3d": "_c3d"}


def format_for(path):
    """The module of the format of ``path``, by its extension; refuses an unknown one."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise FileFormatError(f"unknown capture format {suffix or '(no extension)'!r} for "
                              f"{path}; supported: {', '.join(FORMATS)}")
    from importlib import import_module

    return import_module(f"{__name__}.{FORMATS[suffix]}")


def check_options(path: Path, options: Mapping, accepted: Sequence[str], kind: str) -> None:
    """Refuse options that the ``kind`` (reader or writer) of a format does not take."""
    unknown = sorted(set(options) - set(accepted))
    if unknown:
        suffix = path.suffix.lower()
        takes = (f"it accepts {', '.join(accepted)}" if accepted else "it takes no options")
        raise FileFormatError(f"the {suffix} {kind} does not understand option(s) "
                              f"{', '.join(unknown)} (for {path}); {takes}")


def read(path: Path, **options) -> Recording:
    """The :class:`Recording` of the file at ``path``, read by the reader of its format."""
    module = format_for(path)
    check_options(path, options, module.READ_OPTIONS, "reader")
    return module.read(path, **options)
