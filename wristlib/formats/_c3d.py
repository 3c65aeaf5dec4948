"""C3D files through ``ezc3d``: marker names, rate and units, converted to metres.

What a C3D file gives, read as ezc3d reads it, with these rules of wristlib's:

* **Names.** Marker names are ``POINT:LABELS`` (and ``LABELS2``, ... when a file has more than
  255), blanks around them stripped; a label given twice gets ``_2``, ``_3`` ... after its
  second and later uses, an empty one ``point<i>``. Points listed in ``POINT:ANGLES``,
  ``FORCES``, ``MOMENTS``, ``POWERS``, ``SCALARS`` or ``REACTIONS`` (Plug-in Gait's outputs)
  are left out: they are not positions. Everything else that ezc3d reads as a point is kept,
  with its values, including a model's virtual points (a segment's origin, a centre of mass).
* **Units.** ``POINT:UNITS`` (``m``, ``cm``, ``mm``, ``um``; any case) is converted to metres.
  A file without it, or with a unit wristlib does not know, is refused with a message that
  says how to give the unit: ``read_capture(path, units="mm")`` (``--units mm`` on the command
  line). ``units=`` given for a file whose ``POINT:UNITS`` says otherwise is used, with a
  :class:`~wristlib.errors.FileFormatWarning` that names both.
* **Time.** ``POINT:RATE`` (or, when a file has no such parameter, the header's frame rate)
  must be a positive number of hertz; time is ``(first frame - 1) / rate`` onwards.
* **Drop-outs.** A missing sample is NaN: where ezc3d gives NaN, where the residual is
  negative (the C3D convention for an invalid point), and where a point is exactly (0, 0, 0)
  (what many systems write for a gap). Drop-outs are reported with a
  :class:`~wristlib.errors.DropoutWarning`.
* **Frames.** ezc3d reads a file cut short as a shorter capture and rewrites the frame count
  to match; the header's frame range is compared with the frames read, and a shortfall gives
  a :class:`~wristlib.errors.FileFormatWarning` (``strict=True``: refused). The size of a
  frame in the data section is taken from the parameters, as ezc3d and BTK do: 4 values per
  point and ``ANALOG:USED`` times ``ANALOG:RATE / POINT:RATE`` analog values, 4 bytes each
  for float data (``POINT:SCALE < 0``) and 2 for integers. Header word 3 is not used for it:
  some writers (The MotionMonitor) store the channel count there instead of the analog values
  per frame. A data section that holds more frames than were read is said so (ezc3d reads at
  most 65535 frames), and refused with ``strict=True``.

Before ezc3d sees a file, its structure is checked by :mod:`._c3d_layout` (what the format
allows is accepted, what would crash the decoder is refused naming the byte). Every refusal
says which of these it is: the file is **damaged** (and where), it uses a **feature wristlib
does not support** (and which), its **unit is missing or unknown** (and how to give it), or it
holds **no marker data**.

The writer stores the time axis as C3D does, a first frame number and ``POINT:RATE``: it
refuses a capture whose time is not uniform at ``rate_hz``, rather than drop its times.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from . import (
    Recording,
    check_names,
    file_units,
    metres_per_unit,
    refuse_or_warn,
    require,
    warn_dropouts,
)
from ._c3d_layout import BLOCK, Layout, layout

_NOT_POSITIONS = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS")
_LAST_FRAME_MAX = 0xFFFF  # header frame numbers are 16-bit; longer files saturate here
# A time axis is uniform when every time is within 1 % of a frame (or 1 µs, the printing
# precision of the text formats) of first/rate + k/rate: C3D can then hold it exactly enough.
_TIME_TOLERANCE_FRAMES = 0.01
_TIME_TOLERANCE_S = 1e-6


def _first_value(group: dict, name: str):
    """The first value of an ezc3d parameter, or None when it is absent or empty."""
    values = np.ravel(group.get(name, {}).get("value", []))
    return values[0] if values.size else None


def _expected_frames(layout: Layout) -> int | None:
    """Frames the raw header (or POINT:FRAMES, for a long file) says the file holds."""
    first, last = layout.first_frame, layout.last_frame
    if last != _LAST_FRAME_MAX:
        return last - first + 1 if last >= first else None
    # Past 65535 frames the header saturates; POINT:FRAMES then holds the count, unless it too
    # overflowed (ezc3d writes -1, i.e. 0xFFFF).
    frames = layout.first("POINT", "FRAMES")
    return None if frames in (None, 0xFFFF) else max(frames, last - first + 1)


def _frame_bytes(parameters: dict, points: int) -> int | None:
    """Bytes of one frame of the data section, from the parameters; None if it cannot be told.

    ``points`` values of 4 numbers and ``ANALOG:USED x ANALOG:RATE / POINT:RATE`` analog
    values, 4 bytes each for float data (``POINT:SCALE < 0``), 2 for integers.
    """
    point, analog = parameters.get("POINT", {}), parameters.get("ANALOG", {})
    if _first_value(parameters.get("ROTATION", {}), "USED"):
        return None  # rotations follow the points in a layout not counted here
    scale = _first_value(point, "SCALE")
    channels = int(_first_value(analog, "USED") or 0)
    point_rate, analog_rate = _first_value(point, "RATE"), _first_value(analog, "RATE")
    ratio = analog_rate / point_rate if channels and (point_rate or 0) > 0 and (
        analog_rate or 0) > 0 else 0
    # The format requires a whole number of analog samples per frame.
    if channels and (not ratio or abs(ratio - round(ratio)) > 1e-6 * ratio):
        return None
    per_frame = (4 * points + channels * round(ratio)) * (4 if scale is None or scale < 0 else 2)
    return per_frame or None


def _check_frame_count(path: Path, layout: Layout, frames: int, c3d, strict: bool) -> None:
    """Warn (refuse if ``strict``) when the frames read disagree with the file's frames.

    ezc3d reads a file cut short as a shorter one and rewrites its frame count to match, and
    it reads at most 65535 frames of a longer file; both would otherwise pass unnoticed.
    """
    expected = _expected_frames(layout)
    if expected is not None and frames < expected:
        return refuse_or_warn(
            strict, f"{path}: the header says frames {layout.first_frame} to "
            f"{layout.last_frame} ({expected} frames) but the file holds only {frames}: it was "
            f"cut short, {expected - frames} frame(s) at the end are missing",
            f"; read the {frames} frames present, none invented", "; get a complete copy of "
            "the file")
    per_frame = _frame_bytes(c3d["parameters"], c3d["data"]["points"].shape[1])
    if per_frame is None or layout.data_start < 2:
        return
    # Up to a block less one of the data section may be the padding of its last block, so
    # only the frames beyond that are surely there (none, when the file ends before the data).
    at_least = (layout.size - (layout.data_start - 1) * BLOCK - (BLOCK - 1)) // per_frame
    if at_least <= frames:
        return
    if frames == _LAST_FRAME_MAX:
        why, fix = ("ezc3d reads at most 65535 frames of a file",
                    "split the file or export it as TRC")
    else:
        why = (f"the header says frames {layout.first_frame} to {layout.last_frame} and "
               f"POINT:FRAMES = {layout.first('POINT', 'FRAMES')}; ezc3d reads no more")
        fix = ("check the frame count (header word 5, POINT:FRAMES) against the capture "
               "software's export")
    refuse_or_warn(strict, f"{path}: the data section holds at least {at_least} frames of "
                   f"{per_frame} bytes but only {frames} were read ({why})",
                   f"; at least {at_least - frames} frame(s) at the end are left out",
                   f"; {fix}")


def _c3d_marker_names(point: dict, count: int) -> tuple[list[str], set[str]]:
    """The names of the ``count`` points, and those of points that are not positions.

    A label given twice gets ``_2``, ``_3`` ... after its later uses, an empty one ``point<i>``.
    """
    labels = [str(v).strip() for key in ["LABELS"] + [f"LABELS{i}" for i in range(2, 10)]
              if key in point for v in point[key]["value"]]
    names, seen = [], {}
    for i, label in enumerate((labels + [""] * count)[:count]):
        label = label or f"point{i + 1}"
        seen[label] = seen.get(label, 0) + 1
        names.append(label if seen[label] == 1 else f"{label}_{seen[label]}")
    excluded = {str(v).strip() for key in _NOT_POSITIONS if key in point
                for v in point[key]["value"]}
    return names, excluded


def _decode(path: Path, structure: Layout):
    """ezc3d's reading of a file whose structure has been checked, and its frame rate.

    The rate is POINT:RATE, or the header's for a file without it; a positive number of hertz.
    """
    import ezc3d

    # An IEEE float (Intel files; DEC floats differ): NaN here makes ezc3d fail obscurely.
    raw_rate = structure.first("POINT", "RATE", kind=4)
    require(raw_rate is None or np.isfinite(raw_rate), f"{path}: POINT:RATE is {raw_rate}; a "
            "C3D file needs a positive frame rate in hertz there, so its time axis is unknown")
    try:
        c3d = ezc3d.c3d(str(path))
    except Exception as err:  # ezc3d raises bare RuntimeError/IOError on what it cannot read
        raise FileFormatError(f"{path}: the C3D decoder (ezc3d) could not read this file: "
                              f"{err}") from None
    rate, source = _first_value(c3d["parameters"].get("POINT", {}), "RATE"), "POINT:RATE"
    if ("POINT", "RATE") not in structure.parameters or rate is None:
        # ezc3d fills in POINT:RATE = 0 when a file has none; the header has a rate too.
        rate = c3d["header"]["points"]["frame_rate"]
        source = "the header's frame rate (the file has no POINT:RATE)"
    rate = float(rate)
    require(np.isfinite(rate) and rate > 0, f"{path}: {source} is {rate:g}; a C3D file needs "
            "a positive frame rate in hertz there, so its time axis is unknown")
    return c3d, rate


def read(path, *, strict: bool = False, units: str | None = None) -> Recording:
    """Read the marker positions of a C3D file, in metres, drop-outs as NaN.

    Parameters
    ----------
    path : Path
    strict : bool
        Refuse (instead of warning about) a file whose frames disagree with its header.
    units : str, optional
        The length unit of the coordinates (``m``, ``cm``, ``mm``, ``um``), for a file whose
        ``POINT:UNITS`` is missing, unknown or wrong; by default the file's.

    Raises
    ------
    FileFormatError
        For a damaged file (the message names the byte or parameter), a variant of the format
        wristlib does not read, missing or unknown units, a rate that is not a positive number
        of hertz, or no marker positions.
    """
    structure = layout(path)
    c3d, rate = _decode(path, structure)
    point = c3d["parameters"].get("POINT", {})
    data = np.asarray(c3d["data"]["points"], dtype=float)
    require(data.shape[1] and data.shape[2], f"{path}: the C3D file holds no marker data "
            f"(POINT:USED = {_first_value(point, 'USED')}, {data.shape[2]} frames)")
    stated = [str(u) for u in point.get("UNITS", {}).get("value", [])]
    scale, unit = file_units(path, stated[0] if stated else None, units, ": POINT:UNITS")
    # A missing sample: NaN from ezc3d, a negative residual (the C3D convention for an invalid
    # point), or exactly (0, 0, 0) (what many systems write for a gap).
    xyz = data[:3].transpose(1, 2, 0) * scale
    missing = ~np.isfinite(xyz).all(axis=-1) | np.all(xyz == 0, axis=-1)
    residuals = c3d["data"].get("meta_points", {}).get("residuals")
    if residuals is not None and np.size(residuals):
        missing |= np.asarray(residuals, dtype=float)[0] < 0
    xyz[missing] = np.nan
    _check_frame_count(path, structure, xyz.shape[1], c3d, strict)
    first = int(c3d["header"]["points"].get("first_frame", 0))
    names, excluded = _c3d_marker_names(point, data.shape[1])
    markers = {name: xyz[i] for i, name in enumerate(names) if name not in excluded}
    require(markers, f"{path}: no marker positions: its {len(names)} points are all model "
            "outputs (angles, forces, moments, powers, scalars)")
    warn_dropouts(path, markers)
    time = (first + np.arange(xyz.shape[1])) / rate
    return Recording(time, markers, rate, unit, f"C3D file {path.name}")


def _first_frame(path: Path, capture) -> int:
    """The 0-based first frame number whose uniform axis is ``capture.time``; or refuse."""
    rate, time = capture.rate_hz, capture.time
    # ezc3d writes a longer file but reads back only its first 65535 frames.
    require(time.size <= _LAST_FRAME_MAX, f"cannot write {path}: {time.size} frames, more than "
            f"the {_LAST_FRAME_MAX} a C3D file can give back through ezc3d; write CSV or TRC, "
            "or split the capture")
    stored = float(np.float32(rate))
    require(np.isfinite(stored) and stored > 0, f"cannot write {path}: rate_hz = {rate:g} Hz "
            "does not fit the 32-bit float of POINT:RATE")
    prefix = (f"cannot write {path}: C3D stores the time axis as a first frame number and "
              f"POINT:RATE only, so time must be uniform at rate_hz = {rate:g} Hz")
    first = round(float(time[0]) * rate)
    require(first >= 0, f"{prefix}, and frames are numbered from 1 (time 0 s); this capture "
            f"starts at {time[0]:g} s: shift its time to start at 0 s or later")
    require(first + 1 <= _LAST_FRAME_MAX, f"{prefix}; this capture starts at {time[0]:g} s, "
            f"frame {first + 1}, past the largest first frame number C3D holds "
            f"({_LAST_FRAME_MAX}); shift its time to start earlier")
    off = np.abs(time - (first + np.arange(time.size)) / rate)
    worst = int(np.argmax(off))
    if off[worst] > max(_TIME_TOLERANCE_FRAMES / rate, _TIME_TOLERANCE_S):
        step = float(np.median(np.diff(time))) if time.size > 1 else 1 / rate
        if abs(step * rate - 1) > _TIME_TOLERANCE_FRAMES:
            why = (f"its time advances by {step:.6g} s per frame ({1 / step:.6g} Hz), which "
                   "disagrees with rate_hz")
        else:
            why = (f"its frame {worst} is at {time[worst]:.9g} s, {off[worst]:.3g} s "
                   f"({off[worst] * rate:.3g} frames) off the uniform axis")
        raise FileFormatError(f"{prefix}, and {why}; write CSV or TRC, which keep the "
                              "times, or resample the capture to a uniform time axis")
    return first


def write(path, capture, *, units: str = "mm") -> None:
    """Write the markers as a C3D file (``units`` mm by default); NaN stays a missing point.

    The time axis is written as the first frame number ``round(time[0] * rate_hz) + 1`` and
    ``POINT:RATE``.

    Raises
    ------
    FileFormatError
        When the time is not uniform at ``rate_hz`` (to 1 % of a frame), starts before 0 s or
        too late for C3D's 16-bit frame numbers, when there are more than 65535 frames, or
        when a marker name has blanks around it.
    """
    import ezc3d

    scale = metres_per_unit(units)
    check_names(capture, "C3D", "")
    first = _first_frame(path, capture)
    c3d = ezc3d.c3d()
    c3d["header"]["points"]["first_frame"] = first
    c3d["parameters"]["POINT"]["RATE"]["value"] = np.array([capture.rate_hz])
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(capture.names)
    points = np.ones((4, len(capture.names), capture.n_frames))
    points[:3] = np.stack([capture.markers[name] / scale for name in capture.names]).transpose(
        2, 0, 1)
    c3d["data"]["points"] = points
    c3d.add_parameter("POINT", "UNITS", [units])
    c3d.write(str(path))
