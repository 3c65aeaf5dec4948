"""Self-checks for the exercises of the chapter "Is the wrist an ellipsoid? A fair test"
(held-out errors, the intervals of the radii, what a two-axis wrist looks like to a fit).

Each check recomputes the answer with :mod:`wristlib.fit`, :mod:`wristlib.distance`,
:mod:`wristlib.evaluate` and :mod:`wristlib.synth`, names the usual mistakes in a hint, and
never prints the expected value. The slow recomputations (an interval, a refined fit) are
cached, so that a student who checks twice waits once.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from wristlib.capture import hand_in_forearm
from wristlib.distance import distance_to_sphere
from wristlib.evaluate import block_folds
from wristlib.fit import ellipsoid_intervals, fit_ellipsoid, fit_sphere, refine_ellipsoid
from wristlib.synth import FLEXION_RANGE_RAD, simulate_capture

from .feedback import ExerciseWrong, passed, require_number

__all__ = [
    "narrow_flexion_range",
    "check_heldout_sphere",
    "check_long_radius_halfwidth",
    "check_two_axis_misfit",
]


# ----------------------------------------------------------------------------------------------
# exercise 1: a held-out error by hand


def _sphere_errors(points, fold: int, k: int) -> dict[str, float]:
    """The right held-out RMS of the sphere and the values of the usual mistakes, m."""
    points = np.asarray(points, dtype=float)
    valid = np.all(np.isfinite(points), axis=1)
    test = block_folds(len(points), k)[fold].test
    train, held = points[valid & ~test], points[valid & test]
    sphere = fit_sphere(train)
    distance = distance_to_sphere(held, sphere)[0]
    on_all = distance_to_sphere(held, fit_sphere(points[valid]))[0]
    return {
        "right": float(np.sqrt(np.mean(distance**2))),
        "training": float(sphere.rms),
        "not held out": float(np.sqrt(np.mean(on_all**2))),
        "mean": float(np.mean(np.abs(distance))),
    }


def check_heldout_sphere(heldout_sphere_m, *, points, fold: int, k: int) -> None:
    """Exercise 1: the sphere's RMS distance on block ``fold`` of ``k``, fitted without it."""
    hint = ("take the frames of block_folds(len(points), k)[fold].test out, fit_sphere to the "
            "others, and take the root mean square of distance_to_sphere of the held-out frames "
            "(the first value it returns), in metres.")
    value = require_number(heldout_sphere_m, "heldout_sphere_m", hint, "m")
    errors = _sphere_errors(points, fold, k)
    close = lambda x: np.isclose(value, x, rtol=1e-6, atol=0)  # noqa: E731
    if close(errors["right"]):
        ratio = errors["right"] / errors["training"]
        passed(f"held out, the sphere's RMS on this block is {ratio:.2f} times its RMS on the "
               "frames it was fitted to.")
        return
    if close(errors["right"] * 1000):
        raise ExerciseWrong("`heldout_sphere_m` is in millimetres; give it in metres.")
    if close(errors["training"]):
        raise ExerciseWrong("`heldout_sphere_m` is the sphere's RMS on the frames it was fitted "
                            "to (its `.rms`): that is the score the fair test replaces. Hint: "
                            + hint)
    if close(errors["not held out"]):
        raise ExerciseWrong("`heldout_sphere_m` scores the block against the sphere fitted to "
                            "every frame, the block included: fit it without the block. Hint: "
                            + hint)
    if close(errors["mean"]):
        raise ExerciseWrong("`heldout_sphere_m` is the mean absolute distance; the exercise "
                            "asks for the root mean square, as cross_validate reports. Hint: "
                            + hint)
    raise ExerciseWrong(f"`heldout_sphere_m` is not the held-out RMS of this block. Hint: {hint}")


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
    ci = ellipsoid_intervals(points[valid])
    return tuple(500 * float(hi - lo) for lo, hi in ci.radii)


def check_long_radius_halfwidth(halfwidth_mm, *, fraction: float, seed: int) -> None:
    """Exercise 2: the half-width of the longest radius's 95 % interval, in millimetres."""
    hint = ("simulate_capture(seed=seed, flexion_range_rad=narrow_flexion_range(fraction)), take "
            "hand_in_forearm's valid points, call ellipsoid_intervals on them and take half of "
            "high - low of the first row of .radii (the longest radius), in millimetres.")
    value = require_number(halfwidth_mm, "halfwidth_mm", hint, "mm")
    narrow = _halfwidths(narrow_flexion_range(float(fraction)), int(seed))
    close = lambda x: np.isclose(value, x, rtol=1e-4, atol=0)  # noqa: E731
    if close(narrow[0]):
        passed("with less flexion every radius is known over a shorter arc; compare the "
               "half-width with the paper's protocol in the chapter's table, and with the "
               "design chart.")
        return
    if close(2 * narrow[0]):
        raise ExerciseWrong("`halfwidth_mm` is the interval's full width (high - low); the "
                            "half-width is half of it, the ± of 'radius ± half-width'.")
    if close(narrow[0] / 1000):
        raise ExerciseWrong("`halfwidth_mm` is in metres; give it in millimetres.")
    if close(narrow[2]) or close(narrow[1]):
        raise ExerciseWrong("`halfwidth_mm` is the interval of a shorter radius: .radii lists "
                            "the radii longest first, so the long radius is row 0. Hint: " + hint)
    if close(_halfwidths(FLEXION_RANGE_RAD, int(seed))[0]):
        raise ExerciseWrong("`halfwidth_mm` is the long radius's half-width on the paper's full "
                            "flexion range; simulate with the narrowed range. Hint: " + hint)
    raise ExerciseWrong(f"`halfwidth_mm` is not the long radius's half-width. Hint: {hint}")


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
    """The refined ellipsoid's RMS on the noise-free path, and the usual mistakes', m."""
    clean = _two_axis_points(offset_m, deviation_deg, 0.0)
    noisy = _two_axis_points(offset_m, deviation_deg, 0.0002)
    return {
        "right": float(refine_ellipsoid(clean, fit_ellipsoid(clean)).rms),
        "k4": float(fit_ellipsoid(clean).rms),
        "sphere": float(fit_sphere(clean).rms),
        "noisy": float(refine_ellipsoid(noisy, fit_ellipsoid(noisy)).rms),
    }


def check_two_axis_misfit(misfit_m, *, offset_m: float, deviation_deg: float,
                          threshold_m: float) -> None:
    """Exercise 3: how far the noise-free two-axis path is from its refined ellipsoid, m."""
    hint = ("simulate_capture(mechanism='two_axis', noise_m=0.0, offset_m=offset_m, "
            "deviation_range_rad=(-d, d) with d in radians, duration_s=20.0, rate_hz=30.0), take "
            "hand_in_forearm's valid points, refine_ellipsoid(points, fit_ellipsoid(points)) "
            "and its .rms, in metres.")
    value = require_number(misfit_m, "misfit_m", hint, "m")
    misfits = _misfits(float(offset_m), float(deviation_deg))
    close = lambda x: np.isclose(value, x, rtol=1e-3, atol=0)  # noqa: E731
    if close(misfits["right"]):
        verdict = ("above" if misfits["right"] > threshold_m else "below")
        passed(f"{1000 * offset_m:g} mm of offset and ±{deviation_deg:g}° of deviation put the "
               f"path {verdict} the misfit the noise lets a held-out test see.")
        return
    if close(misfits["right"] * 1e6) or close(misfits["right"] * 1e3):
        raise ExerciseWrong("`misfit_m` is in micrometres or millimetres; give it in metres.")
    if close(misfits["noisy"]):
        raise ExerciseWrong("`misfit_m` is measured on a noisy path: what it shows is the "
                            "noise, not the shape. Simulate with noise_m=0.0. Hint: " + hint)
    if close(misfits["sphere"]):
        raise ExerciseWrong("`misfit_m` is the sphere's RMS; the question is how far the path is "
                            "from an ellipsoid. Hint: " + hint)
    if close(misfits["k4"]):
        raise ExerciseWrong("`misfit_m` is the algebraic (k = 4) fit's RMS, which minimises "
                            "eq. (5), not the distances: refine it. Hint: " + hint)
    raise ExerciseWrong(f"`misfit_m` is not the refined ellipsoid's RMS on this path. "
                        f"Hint: {hint}")
