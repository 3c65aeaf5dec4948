"""Capture file formats, chosen by extension: CSV (the project's own), TRC and C3D.

Each private module holds one format: :mod:`._csv`, :mod:`._trc`, :mod:`._c3d` (its structure
check in :mod:`._c3d_layout`). Readers take ``strict`` and ``units``; they return a
:class:`Recording` (time, markers in metres, rate, units, description), of which
:func:`wristlib.capture.read_capture` makes a :class:`~wristlib.capture.Capture`; writers take
a capture. This package imports nothing from :mod:`wristlib.capture`: data flow one way, from
the file to the capture, and the formats raise the errors of :mod:`wristlib.errors`.
"""

from __future__ import annotations

from collections.abc import Collection
from importlib import import_module
from pathlib import Path

from ._common import LENGTH_UNITS, Recording, metres_per_unit, require

__all__ = ["FORMATS", "LENGTH_UNITS", "Recording", "metres_per_unit", "format_for"]

# Each format by extension: its module, the options its reader takes, those its writer takes.
FORMATS = {".csv": ("_csv", ("strict", "units"), ("units", "decimals")),
           ".trc": ("_trc", ("strict", "units"), ("units", "decimals")),
           ".c3d": ("_c3d", ("strict", "units"), ("units",))}


def format_for(path, options: Collection[str] = (), kind: str = "reader"):
    """The module of the format of ``path``, by its extension; refuses an unknown one.

    ``options`` are the names of the options given to its ``kind`` (``"reader"`` or
    ``"writer"``): one that it does not take is refused, listing those it does.
    """
    suffix = Path(path).suffix.lower()
    require(suffix in FORMATS, f"unknown capture format {suffix or '(no extension)'!r} for "
            f"{path}; supported: {', '.join(FORMATS)}")
    name, read_options, write_options = FORMATS[suffix]
    accepted = read_options if kind == "reader" else write_options
    unknown = sorted(set(options) - set(accepted))
    takes = f"it accepts {', '.join(accepted)}" if accepted else "it takes no options"
    require(not unknown, f"the {suffix} {kind} does not understand option(s) "
            f"{', '.join(unknown)} (for {path}); {takes}")
    return import_module(f"{__name__}.{name}")
