"""The error of the symbolic twins (no SymPy needed to import it): wristlib's one error."""

from __future__ import annotations

from ..errors import WristlibError

__all__ = ["WristlibError"]
