"""The coverage study of :func:`wristlib.fit.ellipsoid_intervals`: how often do they hold the truth?

Over ``n_captures`` simulated captures like the book's (the paper's protocol and noise, seeds
``first_seed, first_seed + 1, ...``), fit and refine the ellipsoid, take its intervals at
``level`` (bias-corrected unless ``correct_bias`` is off) and count how often each holds the
true radius and centre coordinate. The rate's sampling error is
``sqrt(rate (1 - rate) / n_captures)``. Every capture also records its z-scores, (corrected
estimate − truth) / standard error, whose mean over the study is the bias left in units of
the standard error and whose spread says whether the widths are right (1 when they are).
Too slow for a chapter (several seconds a capture); ``wristlib coverage OUT.json`` runs it,
``data/coverage_study.json`` holds the book's run (``data/README.md`` gives the command) and
:func:`load_study` reads it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from scipy.stats import norm

from . import _checks
from .capture import hand_in_forearm
from .errors import FitError, WristlibError
from .fit import ellipsoid_intervals
from .synth import _read_json, simulate_capture

__all__ = ["capture_hits", "coverage_study", "write_study", "load_study", "WristlibError"]

# z-scores are stored to this many decimals: enough for any summary, and short.
_DECIMALS = 4


def capture_hits(seed: int, level: float = 0.95, method: str = "jacobian",
                 correct_bias: bool = True) -> dict:
    """One capture of the study: which true radius and centre coordinate the intervals hold.

    Returns
    -------
    dict
        ``seed``; ``radii`` and ``center`` (three booleans each; None when the refinement or
        the interval failed); ``radii_z`` and ``center_z`` (three z-scores each, or None);
        ``error`` (why, or None).
    """
    capture, truth = simulate_capture(seed=int(seed))
    points, _ = hand_in_forearm(capture)
    try:
        ci = ellipsoid_intervals(points, level=level, method=method, correct_bias=correct_bias)
    except FitError as err:
        return {"seed": int(seed), "radii": None, "center": None, "radii_z": None,
                "center_z": None, "error": str(err)}
    record = {"seed": int(seed)}
    for key, bounds, true in (("radii", ci.radii, truth.radii),
                              ("center", ci.center, truth.center)):
        low, high = np.asarray(bounds).T
        middle, half = (low + high) / 2, (high - low) / 2
        record[key] = [bool(lo <= v <= hi) for lo, v, hi in zip(low, true, high, strict=True)]
        z = (middle - np.asarray(true)) / (half / norm.ppf((1 + level) / 2))
        record[f"{key}_z"] = np.round(z, _DECIMALS).tolist()
    record["error"] = None
    return record


def _coverage_summary(done: list[dict], key: str) -> dict:
    hits = np.array([c[key] for c in done], dtype=float).reshape(-1, 3)
    z = np.array([c[f"{key}_z"] for c in done], dtype=float).reshape(-1, 3)
    count = max(len(hits), 1)
    rate = hits.mean(axis=0) if len(hits) else np.full(3, np.nan)
    return {"rate": rate.tolist(), "standard_error": np.sqrt(rate * (1 - rate) / count).tolist(),
            "mean_z": z.mean(axis=0).tolist() if len(z) else [None] * 3,
            "sd_z": z.std(axis=0, ddof=1).tolist() if len(z) > 1 else [None] * 3}


def coverage_study(n_captures: int = 100, first_seed: int = 10_000, level: float = 0.95,
                   method: str = "jacobian", correct_bias: bool = True) -> dict:
    """Run the study; returns the per-capture hits and the rates with their sampling errors.

    Returns
    -------
    dict
        ``level``, ``method``, ``correct_bias``, ``first_seed``, ``n_captures``, ``n_failed``,
        ``coverage`` (``radii`` and ``center``: ``rate``, ``standard_error``, ``mean_z``,
        ``sd_z``, three each) and ``captures`` (one :func:`capture_hits` record each).
    """
    n_captures = _checks.count(n_captures, "n_captures", "simulated captures", minimum=1)
    _checks.require(0 < level < 1, f"level must be in (0, 1), e.g. 0.95; got {level!r}")
    _checks.choice(method, "method", ("jacobian", "bootstrap"))
    captures = [capture_hits(first_seed + i, level, method, correct_bias)
                for i in range(int(n_captures))]
    done = [c for c in captures if c["error"] is None]
    return {"level": level, "method": method, "correct_bias": bool(correct_bias),
            "first_seed": int(first_seed), "n_captures": int(n_captures),
            "n_failed": len(captures) - len(done),
            "coverage": {key: _coverage_summary(done, key) for key in ("radii", "center")},
            "captures": captures}


def write_study(path, study: dict) -> Path:
    """Write a study as JSON, one capture per line (a design chart likewise, one row per line).

    The result's one top-level list (a study's ``captures``, a chart's ``rows``) goes last, a
    record per line; its other keys are indented above it.
    """
    path = Path(path)
    rows = next(key for key, value in study.items() if isinstance(value, list))
    head = {k: v for k, v in study.items() if k != rows}
    lines = [json.dumps(c) for c in study[rows]]
    text = json.dumps(head, indent=2)[:-2] + f',\n  "{rows}": [\n    ' + ",\n    ".join(lines)
    path.write_text(text + "\n  ]\n}\n", encoding="utf-8")
    return path


def load_study(path) -> dict:
    """Read a study written by :func:`write_study` (e.g. ``data/coverage_study.json``).

    Returns
    -------
    dict
        As :func:`coverage_study` returns it.

    Raises
    ------
    WristlibError
        The file is missing, not JSON, or lacks a study's keys.
    """
    study = _read_json(path, "coverage study", f"; make one with 'wristlib coverage {path}'")
    missing = {"level", "n_captures", "coverage", "captures"} - set(study) \
        if isinstance(study, dict) else {"a JSON object"}
    _checks.require(not missing, f"{path} is not a coverage study: it lacks "
                                 f"{', '.join(sorted(missing))}")
    return study
