"""Benchmarks of the fair test: ``wristlib compare`` and ``wristlib fit --ci``, each against one
plain refinement of the ellipsoid in the same run.

``run()`` returns, each timed in this one run on the book's 3600-frame capture:

- ``compare_quick``: :func:`wristlib.evaluate.cross_validate` of the sphere and both ellipsoids
  over 5 contiguous blocks (what ``wristlib compare --models sphere,ellipsoid_k4,ellipsoid
  --folds 5`` computes);
- ``compare_two_axis``: the two-axis model alone over the same 5 blocks, once (it dominates a
  full ``compare``: each fold is a nonlinear fit of 9 parameters with 2 angles per frame
  eliminated);
- ``fit_ci_jacobian``: :func:`wristlib.fit.ellipsoid_intervals` with the sandwich interval,
  given the refined fit, bias-corrected (what ``wristlib fit --ci 0.95`` computes: one
  antithetic pair of warm-started refits for the bias);
- ``fit_ci_uncorrected``: the same without the bias correction;
- ``fit_ci_bootstrap``: the same with 200 warm-started block-bootstrap refits;
- ``fit_two_axis``: one :func:`wristlib.evaluate.fit_two_axis` on the two-axis capture
  (``data/wrist_capture_two_axis.csv``, 3600 frames).

The peer of each is one :func:`wristlib.fit.refine_ellipsoid` from the Li–Griffiths fit, so
``1 / ratio`` says how many plain refinements the request costs.
"""

from __future__ import annotations

import warnings
from pathlib import Path

from bench import best_time
from wristlib.capture import hand_in_forearm, read_capture
from wristlib.errors import WristlibWarning
from wristlib.evaluate import block_folds, cross_validate, fit_two_axis
from wristlib.fit import ellipsoid_intervals, fit_ellipsoid, refine_ellipsoid
from wristlib.synth import simulate_capture


def _entry(ours: float, peer: float, note: str) -> dict:
    return {"ours_s": ours, "peer_s": peer, "ratio": peer / ours,
            "peer": "one refine_ellipsoid", "note": note}


def run() -> dict:
    capture, _ = simulate_capture()
    points, _ = hand_in_forearm(capture)
    refine = best_time(lambda: refine_ellipsoid(points, fit_ellipsoid(points)), repeats=3)
    refined = refine_ellipsoid(points, fit_ellipsoid(points))
    folds = block_folds(len(points), 5)
    quick = best_time(lambda: cross_validate(points, folds, ("sphere", "ellipsoid_k4",
                                                         "ellipsoid")), repeats=1)
    two_axis = best_time(lambda: cross_validate(points, folds, ("two_axis",)), repeats=1)
    jacobian = best_time(lambda: ellipsoid_intervals(points, refined), repeats=3)
    plain = best_time(lambda: ellipsoid_intervals(points, refined, correct_bias=False),
                      repeats=3)
    two_axis_points, valid = hand_in_forearm(read_capture(
        Path(__file__).resolve().parents[1] / "data" / "wrist_capture_two_axis.csv"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WristlibWarning)  # it stalls, as documented
        one_two_axis = best_time(lambda: fit_two_axis(two_axis_points[valid]), repeats=1)
    bootstrap = best_time(lambda: ellipsoid_intervals(points, refined, method="bootstrap",
                                                  n_resamples=200))
    return {
        "compare_quick": _entry(quick, refine, "sphere and both ellipsoids, 5 blocks"),
        "compare_two_axis": _entry(two_axis, refine, "the two-axis model, 5 blocks"),
        "fit_ci_jacobian": _entry(jacobian, refine, "sandwich interval, 18 distance "
                                                    "evaluations, 2 refits for the bias"),
        "fit_ci_uncorrected": _entry(plain, refine, "sandwich interval, no bias correction"),
        "fit_two_axis": _entry(one_two_axis, refine, "one two-axis fit, two-axis capture"),
        "fit_ci_bootstrap": _entry(bootstrap, refine, "200 warm-started refits"),
    }
