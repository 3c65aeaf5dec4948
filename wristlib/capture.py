"""A marker capture, the forearm frame of eq. (1), and the hand expressed in it.

The paper (Section 3.1) puts three markers ``q1``, ``q2``, ``q3`` on the forearm over the
radius and one marker ``p`` on the back of the hand, and expresses ``p`` in a frame carried by
the forearm markers:

* origin at ``q1``;
* ``x'`` along ``q1 -> q2``;
* ``y'`` the unit normal of the plane of the three markers, ``(q2 - q1) x (q3 - q1)``
  normalised (the paper does not say which of the two normals; this one makes the markers
  ``q1, q2, q3`` run counter-clockwise seen from ``+y'``);
* ``z' = x' x y'`` (the paper writes ``x̄ × n̄_q`` with an unprimed ``x̄``; it is the same
  ``x'``), so that ``(x', y', z')`` is right-handed;
* ``p' = R (p - q1)`` where the rows of ``R`` are ``x'``, ``y'``, ``z'``: eq. (1).

Degenerate forearm markers (coincident, or collinear so that the plane has no normal) give
**NaN in exactly those frames and a** :class:`DropoutWarning` **naming them** by
default, or a :class:`DegenerateFrameError` with ``on_degenerate="raise"``. A frame in which a
marker is missing (NaN, a drop-out) stays NaN; it is counted, never filled in.

Everything is in metres; the readers convert from the file's units.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from types import MappingProxyType

import numpy as np

from . import _checks
from ._checks import require
from .errors import (
    DegenerateFrameError,
    DropoutWarning,
    FileFormatError,
    MarkerNotFoundError,
    WristlibError,
)
from .formats import LENGTH_UNITS, format_for, metres_per_unit, warn

__all__ = ["Capture", "LENGTH_UNITS", "metres_per_unit", "forearm_frame", "to_forearm",
           "hand_in_forearm", "nan_runs", "read_capture", "write_capture"]

# A forearm frame is refused when sin(angle q2-q1-q3) is below this: the normal of eq. (1)
# would then be dominated by rounding, not by where the markers are.
DEFAULT_MIN_SINE = 1e-6
# Markers closer than this (m) are taken as coincident: 1 µm is far below any marker size.
DEFAULT_MIN_SEPARATION_M = 1e-6


def nan_runs(missing: np.ndarray) -> list[tuple[int, int]]:
    """Runs of consecutive missing frames as ``(start, stop)`` index pairs, stop exclusive.

    Parameters
    ----------
    missing : (n,) bool array
        True where a frame is missing, for example ``capture.missing("p")``.

    Raises
    ------
    WristlibError
        When ``missing`` is not a 1-D boolean array: a float column (``marker[:, 0]``) or a
        2-D array would otherwise be read as a mask and give runs that mean nothing.
    """
    array = np.asarray(missing)
    require(array.dtype == bool and array.ndim == 1, "nan_runs needs a 1-D boolean mask (True "
            f"= missing frame), got {type(missing).__name__} of dtype {array.dtype} and shape "
            f"{array.shape}; pass for example capture.missing(name) or np.isnan(xyz).any(axis=1)")
    # The changes of the mask, padded with False at both ends, alternate: start, stop, ...
    edges = np.flatnonzero(np.diff(np.concatenate(([0], array.astype(np.int8), [0]))))
    return [(int(a), int(b)) for a, b in edges.reshape(-1, 2)]


def _marker_name(name, what: str = "marker name") -> str:
    """``name`` if it is a string; a clear WristlibError otherwise (not a TypeError from str)."""
    require(isinstance(name, str), f"{what} must be a string (a marker name or a unique suffix "
            f"of one), got {type(name).__name__} {name!r}")
    return name


@dataclass(frozen=True)
class Capture:
    """Marker trajectories sampled at a fixed rate, in metres.

    Parameters
    ----------
    time : (n,) array
        Sample times in seconds, strictly increasing.
    markers : mapping of str to (n, 3) arrays
        Marker positions in metres, NaN where a marker is missing (a drop-out).
    rate_hz : float
        Sampling rate in hertz.
    source_units : str
        The length unit of the file the capture came from (the data are in metres regardless).
    description : str
        Free text: where the capture came from.

    Raises
    ------
    WristlibError
        For an empty capture (no frames), a rate that is not one positive number, times that are
        not finite and strictly increasing, or markers of the wrong shape.

    Notes
    -----
    The arrays are copied and made read-only, so a capture can be shared safely. A frame in
    which any coordinate of a marker is NaN is a missing frame of that marker: all three of its
    coordinates are set to NaN.
    Look markers up with :meth:`marker`, which also accepts a unique suffix
    (``"RWRA"`` finds ``"Derrick:RWRA"``).
    """

    time: np.ndarray
    markers: Mapping[str, np.ndarray]
    rate_hz: float
    source_units: str = "m"
    description: str = ""
    units: str = field(default="m", init=False)

    def __post_init__(self):
        # NaN or infinity refused: every frame needs a time.
        time = np.array(_checks.shaped(self.time, (), "time", "seconds", leading=1))
        # Every summary, duration and fit needs at least one frame; an empty capture is a
        # reader or slicing mistake upstream, so say so here rather than fail later.
        require(time.size, "a capture needs at least one frame; time is empty")
        bad = np.flatnonzero(np.diff(time) <= 0)
        require(not bad.size, f"time must be strictly increasing; it is not after frame(s) "
                f"{bad[:10].tolist()}")
        rate = _checks.positive(self.rate_hz, "rate_hz", "the sampling rate in hertz")
        metres_per_unit(self.source_units)
        require(isinstance(self.markers, Mapping) and self.markers,
                "markers must be a non-empty mapping of name -> (n, 3) array")
        frozen = {}
        for name, value in self.markers.items():
            require(isinstance(name, str) and name.strip(),
                    f"marker names must be non-empty strings, got {name!r}")
            array = np.array(_checks.shaped(value, (time.size, 3), f"marker {name!r}",
                                            "x, y, z in metres, a row per time", leading=0,
                                            nan=True))
            # A marker with one coordinate missing is missing: keep no half-known points.
            array[np.isnan(array).any(axis=1)] = np.nan
            array.flags.writeable = False
            frozen[name] = array
        time.flags.writeable = False
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "rate_hz", rate)
        object.__setattr__(self, "markers", MappingProxyType(frozen))

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.time.size)

    @property
    def names(self) -> list[str]:
        """Marker names in file order."""
        return list(self.markers)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame, in seconds."""
        return float(self.time[-1] - self.time[0])

    def resolve(self, name: str) -> str:
        """The full name of a marker given its name or a unique suffix of it.

        A suffix must follow a separator (``:``, ``_``, ``.``, ``/`` or a space) or be the whole
        name: ``"RWRA"`` resolves to ``"Derrick:RWRA"``, but ``"WRA"`` does not.

        Raises
        ------
        MarkerNotFoundError
            When no marker, or more than one, matches; the message lists the names available.
        WristlibError
            When ``name`` is not a string.
        """
        if _marker_name(name) in self.markers:
            return name
        matches = [m for m in self.markers if any(m.endswith(s + name) for s in ":_./ ")]
        if len(matches) == 1:
            return matches[0]
        raise MarkerNotFoundError(
            f"marker {name!r} is ambiguous: it matches {matches}; give the full name" if matches
            else f"no marker {name!r} in this capture; available: {', '.join(self.markers)}")

    def marker(self, name: str) -> np.ndarray:
        """Positions of one marker, (n, 3) metres, looked up by name or unique suffix."""
        return self.markers[self.resolve(name)]

    def missing(self, name: str) -> np.ndarray:
        """(n,) bool: frames where the marker is missing (any coordinate NaN)."""
        return np.isnan(self.marker(name)).any(axis=1)

    def dropouts(self) -> dict[str, int]:
        """Number of missing frames of every marker, by name."""
        return {name: int(np.isnan(xyz).any(axis=1).sum()) for name, xyz in self.markers.items()}

    def select(self, names: Iterable[str], rename: Mapping[str, str] | None = None) -> Capture:
        """A capture with only the named markers (by name or suffix), optionally renamed.

        Parameters
        ----------
        names : iterable of str
            Markers to keep, by name or unique suffix, in the order wanted.
        rename : mapping of str to str, optional
            New names, keyed by the name given in ``names`` or by the full name.

        Raises
        ------
        WristlibError
            When a marker would appear twice under one name (two markers renamed to one name,
            or one marker asked for twice), or when a key of ``rename`` names no selected
            marker: either would silently drop data or ignore the renaming.
        """
        require(isinstance(names, Iterable) and not isinstance(names, str),
                f"names must be a list of marker names, got {names!r}")
        require(rename is None or isinstance(rename, Mapping), "rename must be a mapping of old "
                f"name -> new name, got {type(rename).__name__}")
        rename = dict(rename or {})
        source: dict[str, str] = {}  # new name -> full name
        for name in names:
            full = self.resolve(name)
            new = _marker_name(rename.pop(name if name in rename else full, full),
                               f"the new name of {name!r}")
            require(new not in source, f"marker {new!r} would appear twice in the selection "
                    f"(from {source.get(new)!r} and {full!r}); give each a different name")
            source[new] = full
        require(not rename, f"rename names marker(s) {sorted(rename, key=str)} that are not "
                f"selected; selected: {list(source.values())}")
        return Capture(self.time, {new: self.markers[full] for new, full in source.items()},
                       self.rate_hz, self.source_units, self.description)

    def summary(self) -> str:
        """A human-readable account: markers, rate, units, frames, drop-outs."""
        lines = [f"frames: {self.n_frames}", f"rate: {self.rate_hz:g} Hz",
                 f"time: {self.time[0]:.3f} to {self.time[-1]:.3f} s",
                 f"units: {self.source_units} in the file (metres in wristlib)",
                 f"markers ({len(self.markers)}):"]
        for name, xyz in self.markers.items():
            runs = nan_runs(np.isnan(xyz).any(axis=1))
            count = sum(b - a for a, b in runs)
            lines.append(f"  {name}: " + (
                f"{count} missing frame(s) ({100 * count / self.n_frames:.1f} %) in {len(runs)} "
                f"run(s), longest {max(b - a for a, b in runs)}" if runs else "complete"))
        total, cells = sum(self.dropouts().values()), self.n_frames * len(self.markers)
        lines.append(f"drop-outs: {total} of {cells} marker-frames ({100 * total / cells:.1f} %)")
        return "\n".join(lines)


def forearm_frame(q1, q2, q3, *, on_degenerate: str = "warn",
                  min_sine: float = DEFAULT_MIN_SINE,
                  min_separation_m: float = DEFAULT_MIN_SEPARATION_M):
    """The forearm frame of eq. (1): rotation with rows x', y', z' and origin q1.

    Parameters
    ----------
    q1, q2, q3 : (..., 3) arrays
        Forearm marker positions in metres (broadcast against each other).
    on_degenerate : {"warn", "raise"}
        What to do with frames whose markers are coincident or collinear: ``"warn"`` sets those
        frames to NaN and issues a :class:`DropoutWarning` naming them; ``"raise"``
        raises :class:`DegenerateFrameError` naming them.
    min_sine : float
        Frames with ``|sin(angle between q2 - q1 and q3 - q1)|`` below this are collinear;
        ``0 < min_sine < 1``.
    min_separation_m : float
        Frames with ``q2`` or ``q3`` closer than this to ``q1`` (metres) are coincident;
        finite and ``>= 0``.

    Returns
    -------
    R : (..., 3, 3) array
        Rows are the unit axes ``x' = (q2 - q1)/|q2 - q1|``, ``y' = n̄_q`` (normal of the marker
        plane, along ``(q2 - q1) x (q3 - q1)``) and ``z' = x' x y'``; ``R`` is a rotation
        (``det R = +1``) and ``p' = R (p - q1)``.
    origin : (..., 3) array
        ``q1``.

    Frames where a marker is NaN give NaN and are neither warned about nor refused: they are
    drop-outs, which :meth:`Capture.dropouts` counts.
    """
    options = _frame_options("forearm_frame", {"on_degenerate": on_degenerate,
                                               "min_sine": min_sine,
                                               "min_separation_m": min_separation_m})
    return _forearm_rotation(*_forearm_points(q1, q2, q3), **options)


def _frame_options(caller: str, options: Mapping) -> dict:
    """The options of :func:`forearm_frame`, checked, with their defaults filled in.

    The options and their defaults are forearm_frame's keywords. NaN would silently switch the
    degeneracy test off, and ``min_sine <= 0`` would pass exactly collinear markers as a frame
    (half of it NaN, no warning).
    """
    defaults = forearm_frame.__kwdefaults__
    unknown = sorted(set(options) - set(defaults))
    require(not unknown, f"{caller} got unknown option(s) {unknown}; it passes only "
            f"{', '.join(defaults)} to forearm_frame")
    options = {**defaults, **options}
    _checks.choice(options["on_degenerate"], "on_degenerate", ("warn", "raise"))
    sine, separation = (_checks.number(options[key], key, "a threshold")
                        for key in ("min_sine", "min_separation_m"))
    require(0 < sine < 1 and separation >= 0, "min_sine must be finite with 0 < min_sine < 1 "
            f"and min_separation_m finite with 0 <= min_separation_m; got min_sine = "
            f"{options['min_sine']!r}, min_separation_m = {options['min_separation_m']!r}")
    return {**options, "min_sine": sine, "min_separation_m": separation}


def _forearm_points(q1, q2, q3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three forearm markers as (..., 3) arrays of one broadcast shape (NaN allowed)."""
    points = [_checks.points(q, name, "x, y, z in metres", nan=True)
              for q, name in ((q1, "q1"), (q2, "q2"), (q3, "q3"))]
    _checks.broadcast(q1=points[0].shape[:-1], q2=points[1].shape[:-1], q3=points[2].shape[:-1])
    return tuple(np.broadcast_arrays(*points))


def _forearm_rotation(a, b, c, on_degenerate, min_sine, min_separation_m):
    """:func:`forearm_frame` of checked markers and options."""
    u, v = b - a, c - a
    normal = np.cross(u, v)
    nu, nv, nn = (np.linalg.norm(w, axis=-1) for w in (u, v, normal))
    with np.errstate(invalid="ignore", divide="ignore"):
        finite = np.isfinite(u).all(axis=-1) & np.isfinite(v).all(axis=-1)
        degenerate = finite & ((nu < min_separation_m) | (nv < min_separation_m)
                               | ~(nn / (nu * nv) >= min_sine))
        x_axis, y_axis = u / nu[..., None], normal / nn[..., None]
    rotation = np.stack([x_axis, y_axis, np.cross(x_axis, y_axis)], axis=-2)
    if degenerate.any():
        # Flat indices: for (n, 3) markers these are the frame numbers.
        frames = np.flatnonzero(degenerate)
        shown = ", ".join(str(int(f)) for f in frames[:10])
        more = f" and {frames.size - 10} more" if frames.size > 10 else ""
        message = (f"forearm markers are coincident or collinear in {frames.size} frame(s) "
                   f"[{shown}{more}]: the plane of q1, q2, q3 has no normal there, so eq. (1) "
                   "has no frame")
        if on_degenerate == "raise":
            raise DegenerateFrameError(message + "; check the marker labels of those frames")
        warn(message + "; those frames are NaN", DropoutWarning)
        rotation = np.where(degenerate[..., None, None], np.nan, rotation)
    return rotation, a.copy()


def to_forearm(p, q1, q2, q3, **frame_options) -> np.ndarray:
    """The hand marker in the forearm frame, ``p' = R (p - q1)``: eq. (1).

    Parameters
    ----------
    p : (..., 3) array
        Hand marker positions in metres.
    q1, q2, q3 : (..., 3) arrays
        Forearm marker positions in metres, broadcast against ``p``.
    **frame_options
        Passed to :func:`forearm_frame` (``on_degenerate``, ``min_sine``,
        ``min_separation_m``).

    Returns
    -------
    (..., 3) array
        ``p'`` in metres; NaN in frames with a missing marker or degenerate forearm markers.

    Examples
    --------
    With ``q2`` along x from ``q1`` and ``q3`` along z, the plane's normal ``y'`` is ``-y``:

    >>> import numpy as np
    >>> q1, q2, q3 = np.zeros(3), np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    >>> to_forearm(np.array([0.5, 0.2, 0.1]), q1, q2, q3)
    array([ 0.5, -0.2, -0.1])
    """
    options = _frame_options("to_forearm", frame_options)
    point = _checks.points(p, "p", "x, y, z in metres", nan=True)
    q1, q2, q3 = _forearm_points(q1, q2, q3)
    _checks.broadcast(p=point.shape[:-1], **{"q1, q2, q3": q1.shape[:-1]})
    rotation, origin = _forearm_rotation(q1, q2, q3, **options)
    return np.einsum("...ij,...j->...i", rotation, point - origin)


def hand_in_forearm(capture: Capture, forearm: Sequence[str] = ("q1", "q2", "q3"),
                    hand: str = "p", **frame_options):
    """The hand marker of a capture in its forearm frame, eq. (1), with the valid frames.

    Parameters
    ----------
    capture : Capture
    forearm : three marker names (or unique suffixes) playing ``q1``, ``q2``, ``q3``.
    hand : marker name (or unique suffix) playing ``p``.
    **frame_options
        Passed to :func:`forearm_frame`.

    Returns
    -------
    points : (n, 3) array
        ``p'`` in metres, NaN where a frame is not valid.
    valid : (n,) bool array
        Frames where all four markers are present and the forearm frame is defined.
    """
    require(isinstance(capture, Capture), f"capture must be a Capture, got "
            f"{type(capture).__name__}")
    names = tuple(forearm) if isinstance(forearm, Iterable) and not isinstance(
        forearm, str | bytes) else ()  # a generator is read once, here
    require(len(names) == 3, f"forearm must name three markers (q1, q2, q3), got {forearm!r}")
    for name in names:
        _marker_name(name, "each forearm marker")
    options = _frame_options("hand_in_forearm", frame_options)
    _marker_name(hand, "hand")
    # A Capture's markers are checked already: straight to the kernel.
    rotation, origin = _forearm_rotation(*(capture.marker(name) for name in names), **options)
    points = np.einsum("...ij,...j->...i", rotation, capture.marker(hand) - origin)
    return points, np.isfinite(points).all(axis=1)


def _file_path(path, what: str) -> Path:
    """``path`` as a Path, or a FileFormatError when it is not a path at all (e.g. None)."""
    if isinstance(path, bytes):
        path = path.decode(errors="surrogateescape")
    require(isinstance(path, str | PathLike) and str(path).strip(), f"{what} must be a file "
            f"path (str or pathlib.Path), got {type(path).__name__} {path!r}", FileFormatError)
    return Path(path)


def read_capture(path, **options) -> Capture:
    """Read a capture from CSV (``.csv``), TRC (``.trc``) or C3D (``.c3d``), in metres.

    Parameters
    ----------
    path : str or Path
    **options
        Passed to the format's reader. Every reader accepts ``strict``: ``strict=True`` refuses
        what it otherwise reads with a warning (CSV and TRC: a header rate that disagrees with
        the time column; TRC: a frame or marker count that disagrees with the rows or names,
        unnamed markers, a comma-separated file, a blank line 5; C3D: a file whose frames
        disagree with its header). Every reader accepts ``units`` (``"m"``, ``"cm"``, ``"mm"``,
        ``"um"``): the length unit of a file that states none, or one wristlib does not know;
        given for a file that states another unit, it is used with a
        :class:`~wristlib.errors.FileFormatWarning`.
        Drop-outs are data, not a fault of the file: they are kept as NaN and counted, strict
        or not.

    Raises
    ------
    FileFormatError
        Unknown extension, missing file, an option the format does not accept (the message
        lists those it does), or a file that breaks its format (the message says where).
    """
    path = _file_path(path, "the capture path")
    require(not path.is_dir(), f"{path} is a folder, not a capture file", FileFormatError)
    require(path.is_file(), f"no capture file at {path}", FileFormatError)
    module = format_for(path, options, "reader")
    recording = module.read(path, **options)
    try:
        return Capture(*recording)
    except WristlibError as err:
        raise FileFormatError(f"{path}: {err}") from None


def write_capture(path, capture: Capture, **options) -> Path:
    """Write a capture as CSV, TRC or C3D, chosen by the extension of ``path``.

    Parameters
    ----------
    path : str or Path
        The file to write; its folder must exist.
    capture : Capture
    **options
        Passed to the format's writer (``units`` for all three, ``decimals`` for CSV and TRC).

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    FileFormatError
        Unknown extension, a missing folder, an option the format does not accept, or a
        capture the format cannot hold (the message says why).
    """
    require(isinstance(capture, Capture), f"capture must be a Capture, got "
            f"{type(capture).__name__}")
    path = _file_path(path, "the output path")
    module = format_for(path, options, "writer")
    require(not path.is_dir(), f"cannot write {path}: it is a folder", FileFormatError)
    require(path.parent.is_dir(), f"cannot write {path}: the folder {path.parent} does not "
            "exist; create it first", FileFormatError)
    module.write(path, capture, **options)
    return path
