"""Whether a self-check's message gives the answer away, for the tests of every chapter's checks."""

from __future__ import annotations

import numpy as np

FORMATS = ("{:.3f}", "{:.4f}", "{:.3g}", "{:.4g}", "{:.6g}")


def leaks(message: str, value, *, ignore_units: bool = True) -> bool:
    """Whether any entry of ``value`` appears in ``message`` to 3 or more significant digits.

    Entries below 1e-3 are not looked for, nor, with ``ignore_units``, entries of ±1: 0 and ±1
    appear in every message about a matrix without telling anything.
    """
    for x in np.ravel(np.asarray(value, dtype=float)):
        if abs(x) < 1e-3 or (ignore_units and abs(abs(x) - 1) < 1e-12):
            continue
        if any(fmt.format(x) in message or fmt.format(abs(x)) in message for fmt in FORMATS):
            return True
    return False
