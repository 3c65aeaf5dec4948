"""Self-checks for the exercises of the chapter "Is the wrist an ellipsoid? A fair test"
(held-out errors, the intervals of the radii, what a two-axis wrist looks like to a fit).

Each check recomputes the answer with :mod:`wristlib.fit`, :mod:`wristlib.distance`,
:mod:`wristlib.evaluate` and :mod:`wristlib.synth`, names the usual mistakes, and never
prints the expected value. The slow recomputations (an interval, a refined fit) are
cached, so that a student who checks twice waits once, and the values of the mistakes that
need a fit of their own are computed only for an answer that is not the right one (the
checks hand ``require_close`` a generator, which it reads only then).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from wristlib.capture import hand_in_forearm
from wristlib.distance import distance_to_sphere
from wristlib.evaluate import block_folds
from wristlib.fit import ellipsoid_intervals, fit_ellipsoid, fit_sphere, refine_ellipsoid
from wristlib.synth import FLEXION_RANGE_RAD, simulate_capture

from .feedback import Mistake, passed, require_close, require_number

__all__ = [
    "narrow_flexion_range",
    "check_heldout_sphere",
    "check_long_radius_halfwidth",
    "check_two_axis_misfit",
]


# ----------------------------------------------------------------------------------------------
# exercise 1: a held-out error by hand


def _sphere_errors(points, fold: int, k: int) -> tuple[dict, np.ndarray, np.ndarray]:
    """The right held-out RMS of the sphere and the cheap mistakes (m), and the held-out
    frames and all valid frames, for the mistake that needs a fit of its own."""
    points = np.asarray(points, dtype=float)
    valid = np.all(np.isfinite(points), axis=1)
    test = block_folds(len(points), k)[fold].test
    train, held = points[valid & ~test], points[valid & test]
    sphere = fit_sphere(train)
    distance = distance_to_sphere(held, sphere)[0]
    errors = {
        "right": float(np.sqrt(np.mean(distance**2))),
        "training": float(sphere.rms),
        "mean": float(np.mean(np.abs(distance))),
    }
    return errors, held, points[valid]


def _not_held_out(held, every) -> float:
    """The block scored against the sphere fitted to every frame, the block included, m."""
    return float(np.sqrt(np.mean(distance_to_sphere(held, fit_sphere(every))[0] ** 2)))


def check_heldout_sphere(heldout_sphere_m, *, points, fold: int, k: int) -> None:
    """Exercise 1: the sphere's RMS distance on block ``fold`` of ``k``, fitted without it."""
    hint = ("the sphere is fitted to every frame but the block's, and scored on the block's "
            "frames alone, as a root mean square in metres.")
    value = require_number(heldout_sphere_m, "heldout_sphere_m", hint, "m")
    errors, held, every = _sphere_errors(points, fold, k)

    def mistakes():
        yield Mistake("millimetres", 1000 * errors["right"],
                      "`heldout_sphere_m` is in millimetres; give it in metres.")
        yield Mistake("training", errors["training"],
                      "`heldout_sphere_m` is the sphere's RMS on the frames it was fitted to "
                      "(its `.rms`): that is the score the fair test replaces.")
        yield Mistake("not held out", _not_held_out(held, every),
                      "`heldout_sphere_m` scores the block against the sphere fitted to every "
                      "frame, the block included: fit it without the block.")
        yield Mistake("mean", errors["mean"],
                      "`heldout_sphere_m` is the mean absolute distance; the exercise asks for "
                      "the root mean square, as cross_validate reports.")

    require_close(value, errors["right"], "heldout_sphere_m", hint, atol=0.0, rtol=1e-6,
                  what="held-out RMS", mistakes=mistakes())
    ratio = errors["right"] / errors["training"]
    passed(f"held out, the sphere's RMS on this block is {ratio:.2f} times its RMS on the "
           "frames it was fitted to.")


# ----------------------------------------------------------------------------------------------
# exercise 2: how sure is the long radius with less flexion


def narrow_flexion_range(fraction: float) -> tuple[float, float]:
    """The paper's flexion range (−70° to +60°) scaled by ``fraction``, radians."""
    low, high = FLEXION_RANGE_RAD
    return (fraction * low, fraction * high)


@lru_cache(maxsize=8)
def _halfwidths(flexion: tuple[float, float], seed: int) -> tuple[float, ...]:
    """Half-widths of the radii's 95 % intervals (mm) for a capture with this flexion range."""
    capture, _ = simulate_capture(seed=seed, flexion_range_rad=flexion)
    points, valid = hand_in_forearm(capture)
    # The bias correction moves an interval without changing its width (the same shift is
    # taken from both ends), so the half-widths are those of the default intervals, at less
    # than half the cost: the correction's two refits are skipped.
    ci = ellipsoid_intervals(points[valid], correct_bias=False)
    return tuple(500 * float(hi - lo) for lo, hi in ci.radii)


def check_long_radius_halfwidth(halfwidth_mm, *, fraction: float, seed: int) -> None:
    """Exercise 2: the half-width of the longest radius's 95 % interval, in millimetres."""
    hint = ("the capture is simulated with the narrowed flexion range, and the half-width is "
            "the ± of 'radius ± half-width' for the longest radius, in millimetres.")
    value = require_number(halfwidth_mm, "halfwidth_mm", hint, "mm")
    narrow = _halfwidths(narrow_flexion_range(float(fraction)), int(seed))

    def mistakes():
        yield Mistake("full width", 2 * narrow[0], "`halfwidth_mm` is the interval's full "
                      "width (high - low); the half-width is half of it, the ± of 'radius ± "
                      "half-width'.")
        yield Mistake("metres", narrow[0] / 1000, "`halfwidth_mm` is in metres; give it in "
                      "millimetres.")
        for name, i in (("shorter radius", 1), ("shortest radius", 2)):
            yield Mistake(name, narrow[i], "`halfwidth_mm` is the interval of a shorter "
                          "radius: .radii lists the radii longest first, so the long radius "
                          "is row 0.")
        yield Mistake("full flexion", _halfwidths(FLEXION_RANGE_RAD, int(seed))[0],
                      "`halfwidth_mm` is the long radius's half-width on the paper's full "
                      "flexion range; simulate with the narrowed range.")

    require_close(value, narrow[0], "halfwidth_mm", hint, atol=0.0, rtol=1e-4,
                  what="half-width", mistakes=mistakes())
    passed("with less flexion every radius is known over a shorter arc; compare the half-width "
           "with the paper's protocol in the chapter's table, and with the design chart.")


# ----------------------------------------------------------------------------------------------
# exercise 3: what a two-axis wrist looks like to an ellipsoid fit


def _two_axis_points(offset_m, deviation_deg, noise_m):
    half = np.radians(deviation_deg)
    capture, _ = simulate_capture(mechanism="two_axis", noise_m=noise_m, offset_m=offset_m,
                                  deviation_range_rad=(-half, half), duration_s=20.0,
                                  rate_hz=30.0)
    points, valid = hand_in_forearm(capture)
    return points[valid]


@lru_cache(maxsize=8)
def _misfits(offset_m: float, deviation_deg: float) -> dict[str, float]:
    """The refined ellipsoid's RMS on the noise-free path and the algebraic one's, m."""
    clean = _two_axis_points(offset_m, deviation_deg, 0.0)
    first = fit_ellipsoid(clean)
    return {"right": float(refine_ellipsoid(clean, first).rms), "k4": float(first.rms)}


@lru_cache(maxsize=8)
def _other_misfits(offset_m: float, deviation_deg: float) -> dict[str, float]:
    """The mistakes that need fits of their own: the sphere's RMS, the noisy path's, m."""
    clean = _two_axis_points(offset_m, deviation_deg, 0.0)
    noisy = _two_axis_points(offset_m, deviation_deg, 0.0002)
    return {"sphere": float(fit_sphere(clean).rms),
            "noisy": float(refine_ellipsoid(noisy, fit_ellipsoid(noisy)).rms)}


def check_two_axis_misfit(misfit_m, *, offset_m: float, deviation_deg: float,
                          threshold_m: float) -> None:
    """Exercise 3: how far the noise-free two-axis path is from its refined ellipsoid, m."""
    hint = ("the path is simulated without noise, over ±deviation_deg of deviation, and the "
            "ellipsoid is the refined (orthogonal-distance) one; its RMS is in metres.")
    value = require_number(misfit_m, "misfit_m", hint, "m")
    misfits = _misfits(float(offset_m), float(deviation_deg))

    def mistakes():
        yield Mistake("micrometres", 1e6 * misfits["right"], "`misfit_m` is in micrometres; "
                      "give it in metres.")
        yield Mistake("millimetres", 1e3 * misfits["right"], "`misfit_m` is in millimetres; "
                      "give it in metres.")
        other = _other_misfits(float(offset_m), float(deviation_deg))
        yield Mistake("noisy", other["noisy"], "`misfit_m` is measured on a noisy path: what "
                      "it shows is the noise, not the shape. Simulate with noise_m=0.0.")
        yield Mistake("sphere", other["sphere"], "`misfit_m` is the sphere's RMS; the question "
                      "is how far the path is from an ellipsoid.")
        yield Mistake("k = 4", misfits["k4"], "`misfit_m` is the algebraic (k = 4) fit's RMS, "
                      "which minimises eq. (5), not the distances: refine it.")

    require_close(value, misfits["right"], "misfit_m", hint, atol=0.0, rtol=1e-3,
                  what="misfit", mistakes=mistakes())
    verdict = "above" if misfits["right"] > threshold_m else "below"
    passed(f"{1000 * offset_m:g} mm of offset and ±{deviation_deg:g}° of deviation put the "
           f"path {verdict} the misfit the noise lets a held-out test see.")
