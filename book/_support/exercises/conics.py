"""Self-checks for the exercises of the chapter on conics (the 2D warm-up of eqs. 5–7).

Each check recomputes the answer with :mod:`wristlib.fit` from the same seeded data the
chapter uses (:func:`exercise_arc`), recognises the usual mistakes and names them in a hint,
and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import fit

from .feedback import ExerciseWrong, passed, require_answer, require_array, require_close

__all__ = [
    "ARC_ELLIPSE",
    "EXERCISE_CONIC",
    "exercise_arc",
    "check_conic_constraint",
    "check_arc_fit",
    "check_noise_sweep",
]

#: The ellipse the exercises sample: centre (2, 1), semi-axes 4 and 1.5, major axis at 0.5 rad.
ARC_ELLIPSE = fit.Ellipse(center=[2.0, 1.0], semi_axes=[4.0, 1.5], angle=0.5)

#: The conic of exercise 1, ``a x^2 + b xy + c y^2 + d x + e y + f``.
EXERCISE_CONIC = (2.0, 1.0, 3.0, -1.0, 0.5, -4.0)

_KINDS = ("ellipse", "parabola", "hyperbola")


def exercise_arc(noise: float = 0.05, arc: float = 1.6, n: int = 60,
                 seed: int = 2009) -> np.ndarray:
    """Points on an arc of :data:`ARC_ELLIPSE` centred on the end of its major axis.

    Parameters
    ----------
    noise : float
        Standard deviation of the Gaussian noise added to each coordinate.
    arc : float
        Angular length (rad) of the arc in the ellipse's parameter, ``2 pi`` for all of it.
    n : int
        Number of points.
    seed : int

    Returns
    -------
    ndarray, shape (n, 2)
    """
    rng = np.random.default_rng(seed)
    t = rng.uniform(-arc / 2, arc / 2, n)
    xy = ARC_ELLIPSE.center + (np.column_stack([np.cos(t), np.sin(t)])
                               * ARC_ELLIPSE.semi_axes) @ ARC_ELLIPSE.axes.T
    return xy + rng.normal(scale=noise, size=xy.shape)


def check_conic_constraint(constraint_value, kind, coefficients=EXERCISE_CONIC) -> None:
    """Exercise 1: ``a^T C a`` with Fitzgibbon's ``C`` and the kind of conic it implies."""
    hint = ("the quadratic form a^T C a with C = wristlib.fit.ellipse_constraint_matrix() "
            "picks out a, b, c only; its sign decides the kind.")
    a = np.asarray(coefficients, dtype=float)
    expected = float(a @ fit.ellipse_constraint_matrix() @ a)
    value = float(require_array(constraint_value, "constraint_value", (), hint))
    if not np.isclose(value, expected, rtol=1e-9, atol=1e-12):
        if np.isclose(value, -expected, rtol=1e-9):
            raise ExerciseWrong("`constraint_value` has the wrong sign: you computed the "
                                "discriminant b^2 - 4ac, which is minus Fitzgibbon's constraint. "
                                "Hint: " + hint)
        A, B, C = a[:3]
        if np.isclose(value, 4 * A * C - (B / 2) ** 2) or np.isclose(value, 4 * A * C
                                                                    - (2 * B) ** 2):
            raise ExerciseWrong("`constraint_value` treats b as if the cross term were 2bxy (or "
                                "bxy/2). Here the conic is a x^2 + b xy + c y^2 + ..., as in "
                                "conic_design_matrix. Hint: " + hint)
        raise ExerciseWrong(f"`constraint_value` is not a^T C a for these coefficients. "
                            f"Hint: {hint}")
    require_answer(kind, "kind", "one of 'ellipse', 'parabola', 'hyperbola'.")
    if kind not in _KINDS:
        raise ExerciseWrong(f"`kind` must be one of {_KINDS}, got {kind!r}.")
    if kind != fit.conic_type(a):
        raise ExerciseWrong("`kind` does not follow from the sign of `constraint_value`. Hint: "
                            "4ac - b^2 > 0 is an ellipse, = 0 a parabola, < 0 a hyperbola.")
    passed(f"4ac - b^2 is {'positive' if value > 0 else 'not positive'}, so the conic is "
           f"{'an' if kind == 'ellipse' else 'a'} {kind}.")


def check_arc_fit(semi_axes, center, *, noise: float = 0.05, arc: float = 1.6) -> None:
    """Exercise 2: semi-axes and centre of the direct ellipse fit of :func:`exercise_arc`."""
    hint = ("fit the points of exercise_arc(noise=noise, arc=arc) with "
            "wristlib.fit.fit_ellipse and read .semi_axes and .center.")
    ellipse = fit.fit_ellipse(exercise_arc(noise=noise, arc=arc))
    answer = require_array(semi_axes, "semi_axes", (2,), hint)
    if np.allclose(answer, ellipse.semi_axes[::-1], rtol=1e-6):
        raise ExerciseWrong("`semi_axes` is in the wrong order: wristlib lists the major "
                            "semi-axis first.")
    if np.allclose(answer, 2 * ellipse.semi_axes, rtol=1e-6):
        raise ExerciseWrong("`semi_axes` are the full axis lengths; the semi-axes are half of "
                            "them.")
    require_close(answer, ellipse.semi_axes, "semi_axes", hint, rtol=1e-6, what="semi-axes")
    require_close(center, ellipse.center, "center", hint, rtol=1e-6, atol=1e-9, what="centre")
    error = ellipse.semi_axes - ARC_ELLIPSE.semi_axes
    passed(f"on this arc the fit is off the true semi-axes by ({error[0]:+.3g}, "
           f"{error[1]:+.3g}); change `noise` and `arc` and watch that error.")


def check_noise_sweep(kinds, ellipse_rms, noises, *, arc: float = 1.6) -> None:
    """Exercise 3: for each noise level, the kind of the general conic fit and the RMS
    orthogonal residual of the direct ellipse fit, on :func:`exercise_arc`."""
    hint = ("for each noise in `noises`, make exercise_arc(noise=noise, arc=arc), then "
            "conic_type(fit_conic(points)) and fit_ellipse(points).rms.")
    require_answer(kinds, "kinds", hint)
    noises = [float(s) for s in noises]
    expected_kinds = []
    expected_rms = []
    for noise in noises:
        points = exercise_arc(noise=noise, arc=arc)
        expected_kinds.append(fit.conic_type(fit.fit_conic(points)))
        expected_rms.append(fit.fit_ellipse(points).rms)
    kinds = list(kinds)
    if len(kinds) != len(noises):
        raise ExerciseWrong(f"`kinds` should have one entry per noise level ({len(noises)}), "
                            f"got {len(kinds)}.")
    wrong = [i for i, (k, e) in enumerate(zip(kinds, expected_kinds, strict=True)) if k != e]
    if wrong:
        raise ExerciseWrong(f"`kinds` is wrong at noise level(s) "
                            f"{[noises[i] for i in wrong]}. Hint: {hint}")
    require_close(ellipse_rms, expected_rms, "ellipse_rms", hint, rtol=1e-6, atol=1e-12,
                  what="list of residuals")
    first = next((noises[i] for i, k in enumerate(kinds) if k == "hyperbola"), None)
    passed("the general fit " + (f"first turns into a hyperbola at noise {first:g}"
                                 if first is not None else "stays an ellipse on this arc")
           + ", while Fitzgibbon's fit is an ellipse at every level.")
