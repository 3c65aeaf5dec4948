"""Capture file formats, chosen by extension: CSV (the project's own), TRC and C3D.

Each private module holds one format: :mod:`._csv`, :mod:`._trc`, :mod:`._c3d` (its structure
check in :mod:`._c3d_layout`). Readers take ``strict`` and ``units``; they return a
:class:`Recording` (time, markers in metres, rate, units, description), of which
:func:`wristlib.capture.read_capture` makes a :class:`~wristlib.capture.Capture`; writers take
a capture. This package imports nothing from :mod:`wristlib.capture`: data flow one way, from
the file to the capture, and the formats raise the errors of :mod:`wristlib.errors`.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import FileFormatError
from ._common import LENGTH_UNITS, Recording, metres_per_unit

__all__ = ["FORMATS", "LENGTH_UNITS", "Recording", "metres_per_unit", "reader_for",
           "writer_for", "read_options", "write_options"]

FORMATS = {".csv": "_csv", ".trc": "_trc", ".c3d": "_c3d"}


def _module(path: Path):
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise FileFormatError(f"unknown capture format {suffix or '(no extension)'!r} for "
                                 f"{path}; supported: {', '.join(FORMATS)}")
    from importlib import import_module

    return import_module(f"{__name__}.{FORMATS[suffix]}")


def reader_for(path):
    """The ``read(path, **options) -> Recording`` function for the extension of ``path``."""
    return _module(Path(path)).read


def writer_for(path):
    """The ``write(path, capture, **options)`` function for the extension of ``path``."""
    return _module(Path(path)).write


def read_options(path) -> tuple[str, ...]:
    """The keyword options the reader for the extension of ``path`` accepts."""
    return tuple(_module(Path(path)).READ_OPTIONS)


def write_options(path) -> tuple[str, ...]:
    """The keyword options the writer for the extension of ``path`` accepts."""
    return tuple(_module(Path(path)).WRITE_OPTIONS)
