"""Self-checks for the exercises of the chapter on the ellipsoid fit (eqs. 2–7, Figure 3).

Each check recomputes the answer with :mod:`wristlib.fit` from the same seeded data the
chapter uses (:func:`exercise_cap`), recognises the usual mistakes and names them in a hint,
and never prints the expected value.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from wristlib import fit
from wristlib.figures.fitting import PAPER_RADII_CM
from wristlib.mesh import sample_surface
from wristlib.synth import DEFAULT_CENTER_M, PAPER_RADII_M

from .feedback import (
    ExerciseWrong,
    Mistake,
    passed,
    require_answer,
    require_close,
    require_number,
)

__all__ = [
    "PAPER_ELLIPSOID",
    "exercise_cap",
    "check_k4_value",
    "check_cap_fits",
    "check_flattest_ellipsoid",
]

#: The paper's radii (Section 3.3) about a wrist-like centre, slightly turned in the forearm
#: frame: the ellipsoid the exercises sample.
PAPER_ELLIPSOID = fit.Ellipsoid(center=DEFAULT_CENTER_M, radii=PAPER_RADII_M,
                                axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())


def exercise_cap(half_angle_deg: float = 45.0, noise_mm: float = 0.5, n: int = 1000,
                 seed: int = 2009) -> np.ndarray:
    """Points on a cap of :data:`PAPER_ELLIPSOID` about its long axis, with noise.

    Parameters
    ----------
    half_angle_deg : float
        Half-angle of the cap (degrees), 180 for the whole surface.
    noise_mm : float
        Standard deviation of the noise per coordinate, in millimetres.
    n : int
    seed : int

    Returns
    -------
    ndarray, shape (n, 3)
        In metres.
    """
    return sample_surface(PAPER_ELLIPSOID, n, cap_half_angle=np.radians(half_angle_deg),
                          noise=noise_mm * 1e-3, seed=seed)


def _k4_of_radii(radii) -> float:
    coefficients = np.zeros(10)
    coefficients[:3] = 1.0 / np.asarray(radii, dtype=float) ** 2
    coefficients[9] = -1.0
    return float(coefficients @ fit.constraint_matrix(4) @ coefficients)


#: The chapter prints 4J − I² to four significant digits.
K4_DIGITS = 4


def check_k4_value(k4_value, admissible, radii_cm=PAPER_RADII_CM) -> None:
    """Exercise 1: ``4J - I^2`` (eqs. 6–7) of the axis-aligned ellipsoid with these radii."""
    hint = ("each coefficient of x², y², z² is one over a radius squared (eq. 2), in "
            "centimetres; the others but d are zero.")
    value = require_number(k4_value, "k4_value", hint, "cm⁻⁴")
    expected = _k4_of_radii(radii_cm)
    r = np.asarray(radii_cm, dtype=float)
    require_close(value, expected, "k4_value", hint, atol=0.0, rtol=1e-9, digits=K4_DIGITS,
                  what="value of 4J − I²", mistakes=[
                      Mistake("radii", _k4_of_radii(1 / np.sqrt(r)), "`k4_value` uses the "
                              "radii themselves as the coefficients, not 1/r²."),
                      Mistake("inverse radii", _k4_of_radii(np.sqrt(r)), "`k4_value` uses "
                              "1/r where eq. (2) has 1/r²."),
                      Mistake("metres", _k4_of_radii(r / 100), "`k4_value` is in metres "
                              "(m⁻⁴); the exercise asks for centimetres."),
                      Mistake("millimetres", _k4_of_radii(r * 10), "`k4_value` is in "
                              "millimetres (mm⁻⁴); the exercise asks for centimetres."),
                      Mistake("sign", -expected, "`k4_value` has the wrong sign: it is "
                              "I² − 4J."),
                  ])
    require_answer(admissible, "admissible")
    if bool(admissible) != (expected > 0):
        raise ExerciseWrong("`admissible` does not match the sign of `k4_value`.",
                            "which sign does the k = 4 constraint, eq. (7), ask for?",
                            mistake="sign")
    passed(f"4J - I^2 = {value:.4g} cm^-4 is {'positive' if expected > 0 else 'not positive'}:"
           f" the k = 4 fit {'can' if expected > 0 else 'cannot'} represent these radii.")


def check_cap_fits(algebraic_radii, refined_radii, *, half_angle_deg: float = 45.0,
                   noise_mm: float = 0.5) -> None:
    """Exercise 2: radii of the algebraic (k = 4) and refined fits of :func:`exercise_cap`."""
    hint = ("fit the points of exercise_cap with this `half_angle_deg` and `noise_mm`; the "
            "refinement starts from the algebraic fit. Radii in metres.")
    points = exercise_cap(half_angle_deg=half_angle_deg, noise_mm=noise_mm)
    algebraic = fit.fit_ellipsoid(points)
    refined = fit.refine_ellipsoid(points, algebraic)
    truth = PAPER_ELLIPSOID.radii
    units = [Mistake("centimetres", algebraic.radii * 100, "`algebraic_radii` is in "
                     "centimetres; wristlib and this check use metres."),
             Mistake("millimetres", algebraic.radii * 1000, "`algebraic_radii` is in "
                     "millimetres; wristlib and this check use metres.")]
    require_close(algebraic_radii, algebraic.radii, "algebraic_radii", hint, rtol=1e-6,
                  atol=1e-9, what="radii", mistakes=[
                      *units,
                      Mistake("swapped", refined.radii, "`algebraic_radii` are the refined "
                              "radii: store those of fit_ellipsoid before refining."),
                      Mistake("truth", truth, "`algebraic_radii` are the true radii of "
                              "PAPER_ELLIPSOID, not the fit's."),
                  ])
    require_close(refined_radii, refined.radii, "refined_radii", hint, rtol=1e-5, atol=1e-8,
                  what="radii", mistakes=[
                      Mistake("not refined", algebraic.radii, "`refined_radii` are the "
                              "algebraic fit's radii: refine_ellipsoid has not been applied."),
                      Mistake("millimetres", refined.radii * 1000, "`refined_radii` is in "
                              "millimetres; give metres."),
                      Mistake("truth", truth, "`refined_radii` are the true radii of "
                              "PAPER_ELLIPSOID, not the fit's."),
                  ])
    passed(f"the long radius is off by {1000 * (algebraic.radii[0] - truth[0]):+.2f} mm "
           f"(algebraic) and {1000 * (refined.radii[0] - truth[0]):+.2f} mm (refined) on a "
           f"{half_angle_deg:g}-degree cap with {noise_mm:g} mm of noise.")


def check_flattest_ellipsoid(r3_min, k4_radii, search_radii, *, r1: float = 0.10,
                             r3: float = 0.045) -> None:
    """Exercise 3: the smallest ``r3`` that ``k = 4`` admits with ``r1 = r2``, and the fits of
    exact points on the flatter ellipsoid ``(r1, r1, r3)`` with ``k = 4`` and ``k = 'search'``."""
    hint = ("with r1 = r2, write 4J − I² in the inverse squared radii and find where it "
            "changes sign as r3 shrinks.")
    value = require_number(r3_min, "r3_min", hint, "metres")
    expected = r1 / 2
    require_close(value, expected, "r3_min", hint, rtol=1e-6, atol=1e-9, digits=4,
                  what="radius", mistakes=[
                      Mistake("larger", 2 * r1, "`r3_min` is larger than r1: it must be the "
                              "short radius."),
                      Mistake("centimetres", 100 * expected, "`r3_min` is in centimetres; "
                              "give metres."),
                      Mistake("squared", expected**2, "`r3_min` is a squared radius (or the "
                              "inverse of one inverted twice): solve for r3 itself."),
                  ])
    flat = fit.Ellipsoid(center=[0.0, 0.0, 0.0], radii=[r1, r1, r3], axes=np.eye(3))
    points = sample_surface(flat, 500, seed=2009)
    k4 = fit.fit_ellipsoid(points).radii
    search = fit.fit_ellipsoid(points, k="search").radii
    fit_hint = "sample the exercise's ellipsoid as it says, and fit it twice."
    require_close(k4_radii, k4, "k4_radii", fit_hint, rtol=1e-6, atol=1e-9, what="radii",
                  mistakes=[Mistake("swapped", search, "`k4_radii` and `search_radii` are "
                                    "swapped: k = 4 is fit_ellipsoid's default."),
                            Mistake("truth", flat.radii, "`k4_radii` are the true radii; the "
                                    "exercise asks what the k = 4 fit returns.")])
    require_close(search_radii, search, "search_radii", fit_hint, rtol=1e-6, atol=1e-9,
                  what="radii", mistakes=[Mistake("same fit", k4, "`search_radii` are the "
                                                  "k = 4 fit's: pass k=\"search\".")])
    miss = 1000 * float(np.max(np.abs(np.asarray(k4_radii) - flat.radii)))
    passed(f"r3 must exceed r1/2 when r1 = r2; on the flatter ellipsoid the k = 4 fit misses "
           f"by up to {miss:.1f} mm, and the search recovers it.")
