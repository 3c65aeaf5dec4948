"""What ezc3d reads from a C3D file, with wristlib's documented rules applied by hand.

The tests compare :func:`wristlib.capture.read_capture` with this: the same values, NaN
masks, rates, times and labels, except for the rules that ``wristlib.formats._c3d`` documents
(metres; an exact (0, 0, 0) or a negative residual is a drop-out; points listed as angles,
forces, ... are not markers; a repeated label gets ``_2``, ``_3``). It is written apart from
the reader, from ezc3d's dictionary, so that a fault of the reader's is not repeated here.
"""

from __future__ import annotations

import numpy as np

METRES = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6}
MODEL_OUTPUTS = ("ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS")


def as_ezc3d_reads(path, units: str | None = None) -> dict:
    """``{"markers": {name: (n, 3) m}, "rate_hz", "time", "units"}`` from ezc3d's reading."""
    import ezc3d

    c3d = ezc3d.c3d(str(path))
    point = c3d["parameters"]["POINT"]
    unit = units or str(point["UNITS"]["value"][0]).strip()
    data = np.asarray(c3d["data"]["points"], dtype=float)
    labels = []
    for key in ["LABELS"] + [f"LABELS{i}" for i in range(2, 10)]:
        if key in point:
            labels += [str(v).strip() for v in point[key]["value"]]
    labels = labels[:data.shape[1]]
    counts: dict[str, int] = {}
    names = []
    for label in labels:
        counts[label] = counts.get(label, 0) + 1
        names.append(label if counts[label] == 1 else f"{label}_{counts[label]}")
    outputs = {str(v).strip() for key in MODEL_OUTPUTS if key in point
               for v in point[key]["value"]}
    residual = np.asarray(c3d["data"]["meta_points"]["residuals"], dtype=float)[0]
    markers = {}
    for i, name in enumerate(names):
        if name in outputs:
            continue
        xyz = data[:3, i, :].T * METRES[unit.lower()]
        gap = np.isnan(xyz).any(axis=1) | (data[:3, i, :].T == 0).all(axis=1) | (residual[i] < 0)
        xyz[gap] = np.nan
        markers[name] = xyz
    rate = float(point["RATE"]["value"][0])
    first = c3d["header"]["points"]["first_frame"]
    return {"markers": markers, "rate_hz": rate, "units": unit,
            "time": (first + np.arange(data.shape[2])) / rate}


def assert_reads_as_ezc3d(capture, path, units: str | None = None) -> None:
    """``capture`` (wristlib's reading of ``path``) holds exactly what ezc3d reads there."""
    expected = as_ezc3d_reads(path, units)
    assert capture.names == list(expected["markers"]), "labels differ from ezc3d's"
    assert capture.rate_hz == expected["rate_hz"]
    assert capture.source_units == expected["units"]
    np.testing.assert_array_equal(capture.time, expected["time"])
    for name, xyz in expected["markers"].items():
        got = capture.markers[name]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(xyz), err_msg=f"NaN mask of {name}")
        # Both are ezc3d's float32 values times the same factor: equal to the last bit.
        np.testing.assert_array_equal(got, xyz, err_msg=f"values of {name}")
