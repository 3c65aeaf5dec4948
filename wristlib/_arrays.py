"""``real_array`` with the caller's own error class, for the modules not yet on wristlib.errors.

The check itself is :func:`wristlib._checks.real_array`; this module only re-raises its error
as ``error``. It goes when its last importers (lie, joints, chain, ik) raise WristlibError.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .errors import WristlibError


def real_array(x, name: str, what: str, error: type[ValueError]) -> np.ndarray:
    """:func:`wristlib._checks.real_array`, raising ``error`` with its message."""
    try:
        return _checks.real_array(x, name, what)
    except WristlibError as err:
        raise error(str(err)) from None
