"""Self-checks for the exercises of the inverse-kinematics chapter (Section 5, Figure 9).

Each check recomputes the answer with wristlib (for the studies, the chapter's simulate → fit
→ distance pipeline), recognises the usual mistakes and names them in a hint, and never prints
the expected value.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from wristlib.distance import distance_to_ellipsoid
from wristlib.section5 import reproduce
from wristlib.synth import simulate_capture

from .feedback import (
    ExerciseWrong,
    Mistake,
    passed,
    require_answer,
    require_array,
    require_close,
    require_number,
)

__all__ = [
    "check_dls_step",
    "check_closest_point",
    "check_noise_study",
    "check_hollow_depth",
]

#: Exercise 4: the depression depths to try (m), its width (rad) and the central band (rad).
HOLLOW_DEPTHS = (0.0, 0.002, 0.004, 0.006, 0.008, 0.010)
HOLLOW_WIDTH = 0.2
CENTRAL_BAND = np.radians(15.0)


def check_dls_step(step, *, joint, q, target, damping: float) -> None:
    """Exercise 1: one damped-least-squares step ``(JᵀJ + λ s I)⁻¹ Jᵀ e``, s = tr(JᵀJ)/dof."""
    hint = ("J is ∂p/∂q in the parent's frame, e points from p(q) to the target, and λ is "
            "scaled by s = tr(JᵀJ)/dof so that it has no units.")
    q = np.asarray(q, dtype=float)
    d = require_array(step, "step", q.shape, hint)
    G, S = joint.G(q), joint.S(q)
    e = np.asarray(target, dtype=float) - G[:3, 3]

    def dls(J, lam, err=e, scaled=True):
        JtJ = J.T @ J
        s = np.trace(JtJ) / len(q) if scaled else 1.0
        return np.linalg.solve(JtJ + lam * s * np.eye(len(q)), J.T @ err)

    J = G[:3, :3] @ S[3:, :]
    expected = dls(J, damping)
    scale = float(np.max(np.abs(expected))) or 1.0
    require_close(d, expected, "step", hint, atol=1e-9 * scale + 1e-15, rtol=0.0,
                  what="damped step", mistakes=[
                      Mistake("frame", dls(S[3:, :], damping), "`step` uses the v rows of S as "
                              "they are: they are in the child's frame and must be rotated by "
                              "R into the parent's."),
                      Mistake("undamped", dls(J, 0.0), "`step` is the undamped Gauss–Newton "
                              "step: the λ term is missing."),
                      Mistake("sign", dls(J, damping, -e), "`step` points away from the "
                              "target: e is target − p(q), not p(q) − target."),
                      Mistake("unscaled", dls(J, damping, scaled=False), "`step` adds λ "
                              "without the scale s = tr(JᵀJ)/dof, so the damping depends on "
                              "the units."),
                      Mistake("gradient", J.T @ e, "`step` is Jᵀe, the gradient's direction, "
                              "without solving the damped normal equations."),
                  ])
    passed("that is the damped step; it lowers ‖e‖ and vanishes only where Jᵀe = 0.")


def check_closest_point(ik_error, closest, *, target, ellipsoid) -> None:
    """Exercise 2: the IK's remaining distance and end point equal the exact closest point."""
    hint = ("the result of wristlib.ik.solve says how far from the target it stopped, where, "
            "and whether it converged (`converged`, `reason`); lengths in metres.")
    err = require_number(ik_error, "ik_error", hint, "metres")
    t = np.asarray(target, dtype=float)
    signed, point = distance_to_ellipsoid(t, ellipsoid)
    distance = abs(float(signed))
    require_close(err, distance, "ik_error", hint, atol=1e-9, rtol=0.0, digits=None,
                  what="remaining distance", mistakes=[
                      Mistake("millimetres", 1000 * distance, "`ik_error` is in millimetres; "
                              "give it in metres."),
                      Mistake("centimetres", 100 * distance, "`ik_error` is in centimetres; "
                              "give it in metres."),
                      Mistake("sign", -distance, "`ik_error` is negative: the remaining "
                              "distance is a length."),
                      Mistake("squared", distance**2, "`ik_error` is a squared distance; take "
                              "its root."),
                  ])
    require_close(closest, point, "closest", hint, atol=1e-9, rtol=0.0, what="point",
                  mistakes=[
                      Mistake("target", t, "`closest` is the target itself; the joint cannot "
                              "reach it, and `closest` is where the solve stopped."),
                      Mistake("millimetres", 1000 * point, "`closest` is in millimetres; give "
                              "it in metres."),
                  ])
    passed("the IK stopped exactly at the closest point of the surface: the residual is "
           "normal there, which is what Jᵀe = 0 says.")


#: The chapter prints the RMS errors in millimetres to three significant digits.
RMS_DIGITS = 3


@lru_cache(maxsize=8)  # deterministic in its arguments; checks are re-run while answering
def _signed_errors(noise_m: float | None, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Signed distances of both joints (m) on a capture at ``noise_m`` (None: the paper's)."""
    options = {} if noise_m is None else {"noise_m": noise_m}
    r = reproduce(*simulate_capture(seed=seed, **options), method="distance")
    return r.signed_ellipsoid, r.signed_sphere


def check_noise_study(rms_ellipsoid, rms_sphere, *, noise_m: float, seed: int) -> None:
    """Exercise 3: RMS IK error of both joints over flexion–extension at another noise level."""
    hint = ("the error of each frame is the signed distance `reproduce` reports, per joint; "
            "the RMS is the root of the mean of its square, in metres.")
    require_answer(rms_ellipsoid, "rms_ellipsoid")
    require_answer(rms_sphere, "rms_sphere")
    mine = np.array([require_number(rms_ellipsoid, "rms_ellipsoid", hint, "metres"),
                     require_number(rms_sphere, "rms_sphere", hint, "metres")])
    errors = _signed_errors(noise_m, seed)
    expected = np.array([np.sqrt(np.mean(x**2)) for x in errors])

    def mistakes():  # read by require_close only for a wrong answer: the last needs a run
        yield Mistake("swapped", expected[::-1], "the two values are swapped.")
        yield Mistake("millimetres", 1000 * expected, "the values look like millimetres; the "
                      "answer is in metres.")
        yield Mistake("mean", np.array([np.mean(np.abs(x)) for x in errors]),
                      "that is the mean absolute error, not the root mean square.")
        yield Mistake("noise level", np.array([np.sqrt(np.mean(x**2)) for x in
                                               _signed_errors(None, seed)]),
                      "those are the errors at the paper's noise; simulate with `noise_m`.")

    require_close(mine, expected, "the RMS errors", hint, atol=1e-9, rtol=0.0,
                  digits=RMS_DIGITS, what="pair of errors",
                  labels=["`rms_ellipsoid`", "`rms_sphere`"], mistakes=mistakes())
    passed(f"at {noise_m * 1000:g} mm of noise. Compare with the chapter's numbers at "
           f"0.2 mm: which joint's error is mostly noise, and which mostly shape?")


@lru_cache(maxsize=64)  # deterministic in its arguments; checks are re-run while answering
def _central_inside(depth: float, width: float, seed: int) -> bool:
    cap, truth = simulate_capture(depression_depth_m=depth, depression_width_rad=width,
                                  seed=seed)
    r = reproduce(cap, truth, method="distance")
    central = np.abs(r.flexion) < CENTRAL_BAND
    return bool(np.mean(r.signed_ellipsoid[central]) < 0
                and np.mean(r.signed_sphere[central]) < 0)


def check_hollow_depth(depth_inside, *, depths=HOLLOW_DEPTHS, width: float = HOLLOW_WIDTH,
                       seed: int = 2009) -> None:
    """Exercise 4: the shallowest hollow that puts the central frames inside both surfaces."""
    hint = ("for each depth in turn, the test is on the mean signed error of the frames with "
            "|flexion| < 15°, for both joints at once; stop at the first that passes.")
    if depth_inside is Ellipsis:
        require_answer(depth_inside, "depth_inside")
    # depth by depth up to the first that is inside, as the exercise asks: the depths beyond
    # it are simulated only if the answer names one of them
    first = next((float(d) for d in depths if _central_inside(float(d), width, seed)), None)
    if depth_inside is None:
        if first is None:
            passed("no hollow in this list is deep enough; try wider or deeper ones.")
            return
        raise ExerciseWrong("`depth_inside` is None, but one of the depths does put the "
                            "central frames inside both surfaces.", hint, mistake="none")
    d = require_number(depth_inside, "depth_inside", hint, "metres")
    if first is not None and abs(d - first) < 1e-12:
        passed("from that depth on the hollow is deeper than the fits can absorb: the fitted "
               "shapes bridge it, and the central frames fall inside both, as the paper saw.")
        return
    in_list = [float(x) for x in depths]
    if any(abs(d / f - float(x)) < 1e-12 for x in in_list for f in (1000, 100)):
        unit = "millimetres" if any(abs(d / 1000 - x) < 1e-12 for x in in_list) else "centimetres"
        raise ExerciseWrong(f"`depth_inside` is in {unit}; the depths are in metres.",
                            mistake="units")
    if not any(abs(d - x) < 1e-12 for x in in_list):
        raise ExerciseWrong("`depth_inside` should be one of the depths of the list (m).",
                            hint, mistake="not listed")
    if first is None or d < first:
        raise ExerciseWrong("at that depth the central frames are not inside both surfaces "
                            "yet.", hint)
    if _central_inside(min(in_list, key=lambda x: abs(x - d)), width, seed):
        raise ExerciseWrong("that hollow is deep enough, but a shallower one in the list "
                            "already is: the exercise asks for the first.",
                            mistake="not the first")
    raise ExerciseWrong("at that depth the central frames are not inside both surfaces.",
                        hint)
