"""A design chart for an experimenter: how wide are the radii's intervals for a given protocol?

For a protocol (the flexion and deviation spans the hand goes through, with or without the
circumduction segment, and the markers' noise), :func:`protocol_halfwidths` simulates captures
with :func:`wristlib.synth.simulate_capture` and returns the mean half-width of the 95 %
interval of each refined radius (:func:`wristlib.fit.ellipsoid_intervals`, the linearised
interval; its width does not depend on the bias correction, which only moves it, so the
correction is skipped here).

The protocol is the paper's, scaled: a flexion span ``F`` (degrees) is the paper's −70°…+60°
times ``F / 130``, a deviation span ``D`` the paper's −25°…+15° times ``D / 40``, so neutral stays
inside and the asymmetry of the real wrist is kept; everything else (60 s at 60 Hz, the three
segments and their shares, the forearm's sway) is the book's. Without circumduction the capture
is its first two segments only (35 of the 60 s; the circumduction frames are dropped, not
replaced). The noise is the standard deviation per coordinate of every marker, the forearm's
included (the paper's system: 0.2 mm).

:func:`design_chart` runs a grid of protocols, ``wristlib design OUT.json`` writes it (the book's
run is ``data/design_chart.json``, made by the command in ``data/README.md``) and
:func:`load_chart` reads it.
"""

from __future__ import annotations

import itertools

import numpy as np

from . import _checks, synth
from .capture import hand_in_forearm
from .coverage import write_study as write_chart
from .errors import WristlibError
from .fit import ellipsoid_intervals
from .synth import DEVIATION_RANGE_RAD, FLEXION_RANGE_RAD, segment_mask, simulate_capture

__all__ = ["DEFAULT_GRID", "WristlibError", "protocol_halfwidths", "design_chart", "write_chart",
           "load_chart", "row_seed"]

#: The grid of the book's chart (``data/design_chart.json``).
DEFAULT_GRID = {"flexion_span_deg": [40.0, 65.0, 90.0, 115.0, 140.0],
                "deviation_span_deg": [20.0, 40.0, 60.0],
                "circumduction": [True, False],
                "noise_mm": [0.2, 0.5, 1.0, 2.0]}
#: The seed of the book's chart.
DEFAULT_SEED = 2009
_KEYS = ("flexion_span_deg", "deviation_span_deg", "circumduction", "noise_mm")
_PAPER_FLEXION_SPAN = float(np.ptp(FLEXION_RANGE_RAD))
_PAPER_DEVIATION_SPAN = float(np.ptp(DEVIATION_RANGE_RAD))


def _check_protocol(flexion, deviation, circumduction, noise) -> tuple:
    spans = []
    for value, name, unit, largest in (
            (flexion, "flexion_span_deg", "degrees", 170.0),
            (deviation, "deviation_span_deg", "degrees", 90.0),
            (noise, "noise_mm", "millimetres", 10.0)):
        value = _checks.positive(value, name, unit)
        _checks.require(value <= largest, f"{name} must be in (0, {largest:g}] {unit}, got "
                                          f"{value!r}")
        spans.append(value)
    _checks.require(isinstance(circumduction, bool | np.bool_),
                    f"circumduction must be True or False, got {circumduction!r}")
    return spans[0], spans[1], bool(circumduction), spans[2]


def _capture_points(flexion, deviation, circumduction, noise, seed) -> np.ndarray:
    """The hand marker in the forearm frame of one simulated capture of the protocol (m)."""
    flex = np.asarray(FLEXION_RANGE_RAD) * np.deg2rad(flexion) / _PAPER_FLEXION_SPAN
    dev = np.asarray(DEVIATION_RANGE_RAD) * np.deg2rad(deviation) / _PAPER_DEVIATION_SPAN
    capture, truth = simulate_capture(flexion_range_rad=flex, deviation_range_rad=dev,
                                      noise_m=noise * 1e-3, seed=int(seed))
    points, _ = hand_in_forearm(capture)
    if not circumduction:
        points = points[~segment_mask(truth, "circumduction")]
    return points


def protocol_halfwidths(flexion_span_deg, deviation_span_deg, circumduction: bool, noise_mm,
                        *, captures: int = 1, seed: int = DEFAULT_SEED,
                        level: float = 0.95) -> dict:
    """Half-widths of the radii's intervals for one protocol, averaged over simulated captures.

    Parameters
    ----------
    flexion_span_deg, deviation_span_deg : float
        Total spans of flexion–extension and radial–ulnar deviation, degrees (the paper: 130
        and 40).
    circumduction : bool
        Whether the capture includes the circumduction segment.
    noise_mm : float
        Marker noise, standard deviation per coordinate, millimetres.
    captures : int
        Captures simulated, seeds ``seed, seed + 1, ...``.
    level : float

    Returns
    -------
    dict
        ``radii_halfwidth_mm`` (three half-widths, longest radius first; None when no capture
        could be fitted), ``captures`` (how many were), ``errors`` (why the others were not).

    Raises
    ------
    WristlibError
        A span, the noise or ``captures`` out of range.
    """
    protocol = _check_protocol(flexion_span_deg, deviation_span_deg, circumduction, noise_mm)
    _checks.count(captures, "captures", "simulated captures per protocol", minimum=1)
    _checks.require(0 < level < 1, f"level must be in (0, 1), e.g. 0.95; got {level!r}")
    widths, errors = [], []
    for k in range(int(captures)):
        try:
            points = _capture_points(*protocol, int(seed) + k)
            ci = ellipsoid_intervals(points, level=level, correct_bias=False)
        except WristlibError as err:  # a FitError too
            errors.append(str(err))
        else:
            widths.append(np.ptp(ci.radii, axis=1) / 2)
    half = (np.mean(widths, axis=0) * 1e3).tolist() if widths else None
    return {"radii_halfwidth_mm": half, "captures": len(widths), "errors": errors}


def row_seed(seed: int, index: int, captures: int) -> int:
    """The first seed of row ``index`` of a chart: rows never share a capture."""
    return int(seed) + int(index) * int(captures)


def _check_grid(grid) -> dict:
    _checks.require(isinstance(grid, dict) and set(grid) == set(_KEYS),
                    f"a grid must have exactly the keys {', '.join(_KEYS)}")
    out = {key: [(bool if key == "circumduction" else float)(v) for v in grid[key]]
           for key in _KEYS}
    empty = [key for key in _KEYS if not out[key]]
    _checks.require(not empty, f"the grid's {', '.join(empty)} is empty")
    return out


def design_chart(grid=None, *, captures: int = 1, seed: int = DEFAULT_SEED,
                 rows: list[int] | None = None) -> dict:
    """The chart over a grid of protocols (every combination, in the grid's order).

    Parameters
    ----------
    grid : dict, optional
        ``flexion_span_deg``, ``deviation_span_deg``, ``circumduction``, ``noise_mm`` lists
        (default :data:`DEFAULT_GRID`).
    captures, seed : int
        Captures per protocol; row ``i`` uses seeds from :func:`row_seed`.
    rows : list of int, optional
        Compute only these rows (indices into the full product), e.g. to check a stored chart.

    Returns
    -------
    dict
        The schema of :func:`load_chart` (``command`` is filled in by the command).
    """
    grid = _check_grid(DEFAULT_GRID if grid is None else grid)
    product = list(itertools.product(*(grid[k] for k in _KEYS)))
    out = []
    for index in range(len(product)) if rows is None else rows:
        result = protocol_halfwidths(*product[index], captures=captures,
                                     seed=row_seed(seed, index, captures))
        del result["errors"]  # a chart keeps the half-widths and how many captures gave them
        out.append(dict(zip(_KEYS, product[index], strict=True)) | result)
    return {"grid": grid, "rows": out, "command": None, "seed": int(seed)}


def load_chart(path) -> dict:
    """Read a design chart (e.g. ``data/design_chart.json``).

    Returns
    -------
    dict
        ``{"grid": {"flexion_span_deg": [...], "deviation_span_deg": [...],
        "circumduction": [true, false], "noise_mm": [...]}, "rows": [{"flexion_span_deg": f,
        "deviation_span_deg": d, "circumduction": bool, "noise_mm": s,
        "radii_halfwidth_mm": [h1, h2, h3], "captures": n}, ...], "command": "wristlib design
        ...", "seed": ...}``; half-widths of the 95 % intervals in millimetres, longest radius
        first (None for a protocol none of whose captures could be fitted, ``captures`` 0).

    Raises
    ------
    WristlibError
        The file is missing, not JSON or not a chart.
    """
    chart = synth._read_json(path, "design chart", f"; make one with 'wristlib design {path}'")
    _checks.require(isinstance(chart, dict) and set(chart) == {"grid", "rows", "command", "seed"},
                    f"{path} is not a design chart: it needs exactly the keys grid, rows, "
                    f"command, seed")
    _check_grid(chart["grid"])
    need = set(_KEYS) | {"radii_halfwidth_mm", "captures"}
    for i, row in enumerate(chart["rows"]):
        _checks.require(isinstance(row, dict) and set(row) == need,
                        f"row {i} of {path} needs exactly the keys {', '.join(sorted(need))}")
    return chart
