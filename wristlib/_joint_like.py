"""``joint_dof`` with the caller's own error class, for the modules not yet on wristlib.errors.

The check itself is :func:`wristlib._checks.joint`; this module only re-raises its error as
``error``. It goes when its last importers (chain, ik) raise WristlibError.
"""

from __future__ import annotations

from . import _checks
from .errors import WristlibError


def joint_dof(joint, name: str, needs: tuple[str, ...], error: type[ValueError]) -> int:
    """:func:`wristlib._checks.joint`, raising ``error`` with its message."""
    try:
        return _checks.joint(joint, name, needs)
    except WristlibError as err:
        raise error(str(err)) from None
