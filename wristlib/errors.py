"""The errors and warnings of wristlib.

Every error is a :class:`WristlibError`, itself a ``ValueError``: ``except ValueError`` keeps
working, and ``except WristlibError`` catches all that wristlib refuses. A subclass exists
only where a caller would act on it differently:

- :class:`FileFormatError`: a capture (or truth) file cannot be read or written as its
  format requires; fix or re-export the file.
- :class:`MarkerNotFoundError`: a marker (or a marker set's marker) is not in the capture;
  the message lists those that are.
- :class:`DegenerateFrameError`: the forearm markers are coincident or collinear in some
  frames, so eq. (1) has no frame there.
- :class:`FitError`: the points do not determine the shape or the model asked for (too few,
  on a plane, not an ellipsoid, no convergence).

Everything else (a wrong shape, NaN, a negative radius, a value out of range, a wrong
option) is a plain :class:`WristlibError` whose message names the argument, what it must be
and what was given.

Warnings: :class:`WristlibWarning` (a result that holds but should be looked at: axes the
data do not determine, forearm markers that are not rigid), and two kinds a reader of real
files filters on their own: :class:`DropoutWarning` (frames missing or set to NaN, never
filled in) and :class:`FileFormatWarning` (a file departs from its format, or from its own
header, in a way the reader could still make sense of; ``strict=True`` turns these into
:class:`FileFormatError`).
"""

__all__ = [
    "WristlibError",
    "FileFormatError",
    "MarkerNotFoundError",
    "DegenerateFrameError",
    "FitError",
    "WristlibWarning",
    "DropoutWarning",
    "FileFormatWarning",
]


class WristlibError(ValueError):
    """An argument wristlib cannot use; the message says what is wrong and what to do."""


class FileFormatError(WristlibError):
    """A file cannot be read (or written) as its format requires."""


class MarkerNotFoundError(WristlibError):
    """A marker asked for by name is not in the capture; the message lists those that are."""


class DegenerateFrameError(WristlibError):
    """The forearm markers are coincident or collinear in some frames (named in the message)."""


class FitError(WristlibError):
    """A fit cannot be made from these points, or did not converge; the message says why."""


class WristlibWarning(UserWarning):
    """A result that holds but should be looked at (the message says why)."""


class DropoutWarning(WristlibWarning):
    """Frames are missing, or were set to NaN; reported, kept as NaN, never filled in."""


class FileFormatWarning(WristlibWarning):
    """A file departs from its format (or its header from its data) in a way still readable."""
