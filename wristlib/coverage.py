"""The coverage study of :func:`wristlib.fit.ellipsoid_intervals`: how often do they hold the truth?

Over ``n_captures`` simulated captures like the book's (the paper's protocol and noise, seeds
``first_seed, first_seed + 1, ...``), fit and refine the ellipsoid, take its intervals at
``level`` and count how often each holds the true radius and centre coordinate. The rate's
sampling error is ``sqrt(rate (1 - rate) / n_captures)``. Too slow for a chapter (about 2 s a
capture here); ``wristlib coverage OUT.json`` runs it and ``data/coverage_study.json`` holds
the book's run (``data/README.md`` gives the command).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .capture import hand_in_forearm
from .fit import FitError, ellipsoid_intervals
from .synth import simulate_capture

__all__ = ["capture_hits", "coverage_study", "write_study"]


def capture_hits(seed: int, level: float = 0.95, method: str = "jacobian") -> dict:
    """One capture of the study: which true radius and centre coordinate the intervals hold.

    Returns
    -------
    dict
        ``seed``, ``radii`` and ``center`` (three booleans each; None when the refinement or
        the interval failed), ``error`` (why, or None).
    """
    capture, truth = simulate_capture(seed=int(seed))
    points, valid = hand_in_forearm(capture)
    try:
        ci = ellipsoid_intervals(points[valid], level=level, method=method)
    except FitError as err:
        return {"seed": int(seed), "radii": None, "center": None, "error": str(err)}
    inside = [bool(lo <= v <= hi) for (lo, hi), v in zip(ci.radii, truth.radii, strict=True)]
    centre = [bool(lo <= v <= hi) for (lo, hi), v in zip(ci.center, truth.center, strict=True)]
    return {"seed": int(seed), "radii": inside, "center": centre, "error": None}


def coverage_study(n_captures: int = 100, first_seed: int = 10_000, level: float = 0.95,
                   method: str = "jacobian") -> dict:
    """Run the study; returns the per-capture hits and the rates with their sampling errors."""
    if isinstance(n_captures, bool) or int(n_captures) < 1:
        raise ValueError(f"n_captures must be a positive integer, got {n_captures!r}")
    captures = [capture_hits(first_seed + i, level, method) for i in range(int(n_captures))]
    done = [c for c in captures if c["error"] is None]
    summary = {}
    for key in ("radii", "center"):
        hits = np.array([c[key] for c in done], dtype=float).reshape(-1, 3)
        rate = hits.mean(axis=0) if len(hits) else np.full(3, np.nan)
        summary[key] = {"rate": rate.tolist(),
                        "standard_error": np.sqrt(rate * (1 - rate) / max(len(hits), 1)).tolist()}
    return {"level": level, "method": method, "first_seed": int(first_seed),
            "n_captures": int(n_captures), "n_failed": len(captures) - len(done),
            "coverage": summary, "captures": captures}


def write_study(path, study: dict) -> Path:
    """Write a study as JSON, one capture per line."""
    path = Path(path)
    head = {k: v for k, v in study.items() if k != "captures"}
    lines = [json.dumps(c) for c in study["captures"]]
    text = json.dumps(head, indent=2)[:-2] + ',\n  "captures": [\n    ' + ",\n    ".join(lines)
    path.write_text(text + "\n  ]\n}\n", encoding="utf-8")
    return path
