"""Self-checks for the exercises of the chapter on conics (the 2D warm-up of eqs. 5–7).

Each check recomputes the answer with :mod:`wristlib.fit` from the same seeded data the
chapter uses (:func:`exercise_arc`), recognises the usual mistakes and names them in a hint,
and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib import fit

from .feedback import (
    ExerciseWrong,
    Mistake,
    passed,
    require_answer,
    require_close,
    require_number,
)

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
    hint = ("the quadratic form a^T C a picks out a, b and c only; its sign decides the "
            "kind.")
    a = np.asarray(coefficients, dtype=float)
    expected = float(a @ fit.ellipse_constraint_matrix() @ a)
    A, B, C = a[:3]
    value = require_number(constraint_value, "constraint_value", hint)
    require_close(value, expected, "constraint_value", hint, atol=1e-12, rtol=1e-9, digits=4,
                  what="constraint value", mistakes=[
                      Mistake("sign", -expected,
                              "`constraint_value` has the wrong sign: that is the "
                              "discriminant b² − 4ac, minus Fitzgibbon's constraint."),
                      Mistake("cross term", 4 * A * C - (B / 2) ** 2,
                              "`constraint_value` treats the cross term as 2bxy; here the "
                              "conic is a x² + b xy + c y² + …, as in conic_design_matrix."),
                      Mistake("cross term", 4 * A * C - (2 * B) ** 2,
                              "`constraint_value` treats the cross term as bxy/2; here the "
                              "conic is a x² + b xy + c y² + …, as in conic_design_matrix."),
                      Mistake("norm", float(a @ a),
                              "`constraint_value` is aᵀa, the general fit's normalisation "
                              "‖a‖²; Fitzgibbon's puts C between the two."),
                  ])
    require_answer(kind, "kind")
    if kind not in _KINDS:
        raise ExerciseWrong(f"`kind` must be one of {_KINDS}, got {kind!r}.", mistake="type")
    if kind != fit.conic_type(a):
        raise ExerciseWrong("`kind` does not follow from the sign of `constraint_value`.",
                            "which sign of 4ac − b² makes the conic closed?", mistake="kind")
    passed(f"4ac - b^2 is {'positive' if value > 0 else 'not positive'}, so the conic is "
           f"{'an' if kind == 'ellipse' else 'a'} {kind}.")


def check_arc_fit(semi_axes, center, *, noise: float = 0.05, arc: float = 1.6) -> None:
    """Exercise 2: semi-axes and centre of the direct ellipse fit of :func:`exercise_arc`."""
    hint = "use the points of exercise_arc with this `noise` and `arc`, and fit_ellipse."
    ellipse = fit.fit_ellipse(exercise_arc(noise=noise, arc=arc))
    truth = ARC_ELLIPSE
    require_close(semi_axes, ellipse.semi_axes, "semi_axes", hint, rtol=1e-6, atol=1e-9,
                  what="semi-axes", mistakes=[
                      Mistake("order", ellipse.semi_axes[::-1], "`semi_axes` is in the wrong "
                              "order: wristlib lists the major semi-axis first."),
                      Mistake("full axes", 2 * ellipse.semi_axes, "`semi_axes` are the full "
                              "axis lengths; the semi-axes are half of them."),
                      Mistake("truth", truth.semi_axes, "`semi_axes` are the true ellipse's, "
                              "not the fit's: fit the points."),
                      Mistake("default data", fit.fit_ellipse(exercise_arc()).semi_axes,
                              "`semi_axes` are those of the default arc; fit the points made "
                              "with your `noise` and `arc`."),
                  ])
    require_close(center, ellipse.center, "center", hint, rtol=1e-6, atol=1e-9, what="centre",
                  mistakes=[Mistake("order", ellipse.center[::-1],
                                    "`center` has x and y swapped."),
                            Mistake("truth", truth.center, "`center` is the true ellipse's, "
                                    "not the fit's: fit the points.")])
    error = ellipse.semi_axes - ARC_ELLIPSE.semi_axes
    passed(f"on this arc the fit is off the true semi-axes by ({error[0]:+.3g}, "
           f"{error[1]:+.3g}); change `noise` and `arc` and watch that error.")


def check_noise_sweep(kinds, ellipse_rms, noises, *, arc: float = 1.6) -> None:
    """Exercise 3: for each noise level, the kind of the general conic fit and the RMS
    orthogonal residual of the direct ellipse fit, on :func:`exercise_arc`."""
    hint = ("two different fits at each noise level: the kind comes from the general fit "
            "(fit_conic), the residual from the direct one (fit_ellipse).")
    require_answer(kinds, "kinds")
    require_answer(ellipse_rms, "ellipse_rms")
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
                            f"not {len(kinds)}.", mistake="shape")
    wrong = [i for i, (k, e) in enumerate(zip(kinds, expected_kinds, strict=True)) if k != e]
    if wrong and all(k == "ellipse" for k in kinds):
        raise ExerciseWrong("`kinds` says ellipse at every level: is that the direct fit's "
                            "kind? fit_ellipse always returns an ellipse; the exercise asks "
                            "what the general fit returns.", hint, mistake="wrong fit")
    if wrong:
        levels = ", ".join(f"{noises[i]:g}" for i in wrong)
        raise ExerciseWrong(f"`kinds` is wrong at noise level{'s' * (len(wrong) > 1)} "
                            f"{levels}.", hint)
    rms = np.asarray(expected_rms)
    require_close(ellipse_rms, rms, "ellipse_rms", hint, rtol=1e-6, atol=1e-12,
                  what="list of residuals", labels=[f"noise {x:g}" for x in noises],
                  mistakes=[Mistake("squared", rms**2, "`ellipse_rms` holds mean squared "
                                    "residuals; take their root."),
                            Mistake("units", rms * 1000, "`ellipse_rms` is scaled by 1000: "
                                    "the points' units are the residuals' units.")])
    first = next((noises[i] for i, k in enumerate(kinds) if k == "hyperbola"), None)
    passed("the general fit " + (f"first turns into a hyperbola at noise {first:g}"
                                 if first is not None else "stays an ellipse on this arc")
           + ", while Fitzgibbon's fit is an ellipse at every level.")
