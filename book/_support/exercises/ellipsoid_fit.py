"""Self-checks for the exercises of the chapter on the ellipsoid fit (eqs. 2–7, Figure 3).

Each check recomputes the answer with :mod:`wristlib.fit` from the same seeded data the
chapter uses (:func:`exercise_cap`), recognises the usual mistakes and names them in a hint,
and never prints the expected value.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from wristlib import fit
from wristlib.mesh import sample_surface

from .feedback import ExerciseWrong, passed, require_answer, require_array, require_close

__all__ = [
    "PAPER_ELLIPSOID",
    "exercise_cap",
    "check_k4_value",
    "check_cap_fits",
    "check_flattest_ellipsoid",
]

#: The paper's radii (Section 3.3) about a wrist-like centre, slightly turned in the forearm
#: frame: the ellipsoid the exercises sample.
PAPER_ELLIPSOID = fit.Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614],
                                axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())

PAPER_RADII_CM = (11.0, 7.73, 6.14)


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


def check_k4_value(k4_value, admissible, radii_cm=PAPER_RADII_CM) -> None:
    """Exercise 1: ``4J - I^2`` (eqs. 6–7) of the axis-aligned ellipsoid with these radii."""
    hint = ("the axis-aligned ellipsoid x^2/r1^2 + y^2/r2^2 + z^2/r3^2 = 1 has a = 1/r1^2, "
            "b = 1/r2^2, c = 1/r3^2, f = g = h = 0 (and d = -1); evaluate a^T C a with "
            "C = wristlib.fit.constraint_matrix(4), in cm.")
    value = float(require_array(k4_value, "k4_value", (), hint))
    expected = _k4_of_radii(radii_cm)
    if not np.isclose(value, expected, rtol=1e-6):
        r = np.asarray(radii_cm, dtype=float)
        alternatives = {
            "the radii themselves": _k4_of_radii(1 / np.sqrt(r)),
            "1/r instead of 1/r^2": _k4_of_radii(np.sqrt(r)),
            "metres instead of centimetres": _k4_of_radii(r / 100),
        }
        for mistake, alternative in alternatives.items():
            if np.isclose(value, alternative, rtol=1e-6):
                raise ExerciseWrong(f"`k4_value` uses {mistake} as the coefficients. Hint: "
                                    f"{hint}")
        if np.isclose(value, -expected, rtol=1e-6):
            raise ExerciseWrong("`k4_value` has the wrong sign: it is I^2 - 4J. Hint: " + hint)
        raise ExerciseWrong(f"`k4_value` is not 4J - I^2 for these radii. Hint: {hint}")
    require_answer(admissible, "admissible", "True when 4J - I^2 > 0.")
    if bool(admissible) != (expected > 0):
        raise ExerciseWrong("`admissible` does not match the sign of `k4_value`. Hint: the "
                            "k = 4 fit can return exactly the ellipsoids with 4J - I^2 > 0.")
    passed(f"4J - I^2 = {value:.4g} cm^-4 is {'positive' if expected > 0 else 'not positive'}:"
           f" the k = 4 fit {'can' if expected > 0 else 'cannot'} represent these radii.")


def check_cap_fits(algebraic_radii, refined_radii, *, half_angle_deg: float = 45.0,
                   noise_mm: float = 0.5) -> None:
    """Exercise 2: radii of the algebraic (k = 4) and refined fits of :func:`exercise_cap`."""
    hint = ("points = exercise_cap(half_angle_deg, noise_mm); fit them with fit_ellipsoid, "
            "then refine_ellipsoid(points, that fit); store both .radii (metres).")
    points = exercise_cap(half_angle_deg=half_angle_deg, noise_mm=noise_mm)
    algebraic = fit.fit_ellipsoid(points)
    refined = fit.refine_ellipsoid(points, algebraic)
    answer = require_array(algebraic_radii, "algebraic_radii", (3,), hint)
    if np.allclose(answer, algebraic.radii * 100, rtol=1e-6) or np.allclose(
            answer, algebraic.radii * 1000, rtol=1e-6):
        raise ExerciseWrong("`algebraic_radii` is in cm or mm; wristlib and this check use "
                            "metres.")
    if np.allclose(answer, refined.radii, rtol=1e-9) and not np.allclose(
            answer, algebraic.radii, rtol=1e-6):
        raise ExerciseWrong("`algebraic_radii` are the refined radii: store the radii of "
                            "fit_ellipsoid before refining. Hint: " + hint)
    require_close(answer, algebraic.radii, "algebraic_radii", hint, rtol=1e-6, atol=1e-9,
                  what="radii")
    require_close(refined_radii, refined.radii, "refined_radii", hint, rtol=1e-5, atol=1e-8,
                  what="radii")
    truth = PAPER_ELLIPSOID.radii
    passed(f"the long radius is off by {1000 * (algebraic.radii[0] - truth[0]):+.2f} mm "
           f"(algebraic) and {1000 * (refined.radii[0] - truth[0]):+.2f} mm (refined) on a "
           f"{half_angle_deg:g}-degree cap with {noise_mm:g} mm of noise.")


def check_flattest_ellipsoid(r3_min, k4_radii, search_radii, *, r1: float = 0.10,
                             r3: float = 0.045) -> None:
    """Exercise 3: the smallest ``r3`` that ``k = 4`` admits with ``r1 = r2``, and the fits of
    exact points on the flatter ellipsoid ``(r1, r1, r3)`` with ``k = 4`` and ``k = 'search'``."""
    hint = ("with r1 = r2 the condition 4J - I^2 > 0 becomes 1/r3 < 2/r1 (the inverse radii "
            "must satisfy the triangle inequality); solve 4J - I^2 = 0 for r3.")
    value = float(require_array(r3_min, "r3_min", (), hint))
    expected = r1 / 2
    if np.isclose(value, 2 * r1, rtol=1e-4):
        raise ExerciseWrong("`r3_min` is larger than r1: it must be the short radius. Hint: "
                            + hint)
    require_close(value, expected, "r3_min", hint, rtol=1e-6, atol=1e-9, what="radius")
    flat = fit.Ellipsoid(center=[0.0, 0.0, 0.0], radii=[r1, r1, r3], axes=np.eye(3))
    points = sample_surface(flat, 500, seed=2009)
    fit_hint = ("points = sample_surface(Ellipsoid(center=[0, 0, 0], radii=[r1, r1, r3], "
                "axes=np.eye(3)), 500, seed=2009); fit with k=4 and with k='search'.")
    require_close(k4_radii, fit.fit_ellipsoid(points).radii, "k4_radii", fit_hint, rtol=1e-6,
                  atol=1e-9, what="radii")
    require_close(search_radii, fit.fit_ellipsoid(points, k="search").radii, "search_radii",
                  fit_hint, rtol=1e-6, atol=1e-9, what="radii")
    miss = 1000 * float(np.max(np.abs(np.asarray(k4_radii) - flat.radii)))
    passed(f"r3 must exceed r1/2 when r1 = r2; on the flatter ellipsoid the k = 4 fit misses "
           f"by up to {miss:.1f} mm, and the search recovers it.")
