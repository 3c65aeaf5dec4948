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

from .feedback import ExerciseWrong, passed, require_answer, require_array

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


def _close(a: np.ndarray, b: np.ndarray, atol: float, rtol: float = 0.0) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=rtol))


def _number(value, name: str, hint: str) -> float:
    require_answer(value, name, hint)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ExerciseWrong(f"`{name}` should be one number; got {type(value).__name__}. "
                            f"Hint: {hint}") from None
    if not np.isfinite(x):
        raise ExerciseWrong(f"`{name}` is NaN or infinite. Hint: {hint}")
    return x


def check_dls_step(step, *, joint, q, target, damping: float) -> None:
    """Exercise 1: one damped-least-squares step ``(JᵀJ + λ s I)⁻¹ Jᵀ e``, s = tr(JᵀJ)/dof."""
    hint = ("J = R · (rows 3–5 of S(q)) is ∂p/∂q in the parent's frame; e = target − p(q); "
            "solve (JᵀJ + λ s I) Δq = Jᵀ e with s = trace(JᵀJ)/dof, so that λ has no units.")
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
    if _close(d, expected, 1e-9 * scale + 1e-15):
        passed("that is the damped step; it lowers ‖e‖ and vanishes only where Jᵀe = 0.")
        return
    wrong = {
        "uses the v rows of S as they are: they are in the child's frame and must be rotated "
        "by R into the parent's": dls(S[3:, :], damping),
        "is the undamped Gauss–Newton step: the λ term is missing": dls(J, 0.0),
        "points away from the target: e is target − p(q), not p(q) − target": dls(J, damping,
                                                                                  -e),
        "adds λ without the scale s = tr(JᵀJ)/dof, so the damping depends on the units":
            dls(J, damping, scaled=False),
    }
    for what, value in wrong.items():
        if _close(d, value, 1e-9 * scale + 1e-15):
            raise ExerciseWrong(f"`step` {what}. Hint: {hint}")
    raise ExerciseWrong("`step` is not the damped least-squares step. Hint: " + hint)


def check_closest_point(ik_error, closest, *, target, ellipsoid) -> None:
    """Exercise 2: the IK's remaining distance and end point equal the exact closest point."""
    hint = ("solve the IK for the target with wristlib.ik.solve; `ik_error` is its `error` (a "
            "distance, so not negative) and `closest` its `position`.")
    err = _number(ik_error, "ik_error", hint)
    c = require_array(closest, "closest", (3,), hint)
    signed, point = distance_to_ellipsoid(np.asarray(target, dtype=float), ellipsoid)
    if err < 0:
        raise ExerciseWrong("`ik_error` is negative: the remaining distance is a length. "
                            "Hint: " + hint)
    if abs(err - abs(float(signed))) > 1e-9:
        raise ExerciseWrong(f"`ik_error` differs from the exact distance to the surface by "
                            f"{abs(err - abs(float(signed))):.2g} m: did the solve converge "
                            f"(look at `converged` and `reason`)? Hint: {hint}")
    if not _close(c, point, 1e-9):
        if _close(c, np.asarray(target, dtype=float), 1e-12):
            raise ExerciseWrong("`closest` is the target itself; the joint cannot reach it. "
                                "Hint: " + hint)
        raise ExerciseWrong("`closest` is not the nearest surface point. Hint: " + hint)
    passed("the IK stopped exactly at the closest point of the surface: the residual is "
           "normal there, which is what Jᵀe = 0 says.")


def check_noise_study(rms_ellipsoid, rms_sphere, *, noise_m: float, seed: int) -> None:
    """Exercise 3: RMS IK error of both joints over flexion–extension at another noise level."""
    hint = ("simulate with simulate_capture(noise_m=noise_m, seed=seed), run `reproduce` "
            "(wristlib.section5) on it and take the root mean square of each joint's "
            "error over the flexion–extension frames, in metres.")
    e = _number(rms_ellipsoid, "rms_ellipsoid", hint)
    s = _number(rms_sphere, "rms_sphere", hint)
    cap, truth = simulate_capture(noise_m=noise_m, seed=seed)
    r = reproduce(cap, truth, method="distance")
    expected = np.array([np.sqrt(np.mean(r.signed_ellipsoid ** 2)),
                         np.sqrt(np.mean(r.signed_sphere ** 2))])
    mine = np.array([e, s])
    if _close(mine, expected, 1e-9):
        passed(f"at {noise_m * 1000:g} mm of noise. Compare with the chapter's numbers at "
               f"0.2 mm: which joint's error is mostly noise, and which mostly shape?")
        return
    if _close(mine, expected[::-1], 1e-9):
        raise ExerciseWrong("the two values are swapped. Hint: " + hint)
    if _close(mine, 1000 * expected, 1e-6):
        raise ExerciseWrong("the values look like millimetres; the answer is in metres. "
                            "Hint: " + hint)
    mean_abs = np.array([np.mean(np.abs(r.signed_ellipsoid)),
                         np.mean(np.abs(r.signed_sphere))])
    if _close(mine, mean_abs, 1e-9):
        raise ExerciseWrong("that is the mean absolute error, not the root mean square. "
                            "Hint: " + hint)
    raise ExerciseWrong("the RMS errors differ from the pipeline's at this noise level and "
                        "seed. Hint: " + hint)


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
    hint = ("for each depth, simulate with depression_depth_m=depth and depression_width_rad="
            "width, run `reproduce`, and test whether the mean signed error of "
            "the frames with |flexion| < 15° is negative for both joints; answer the first "
            "depth where it is (or None if none is).")
    if depth_inside is Ellipsis:
        require_answer(depth_inside, "depth_inside", hint)
    inside = [_central_inside(float(d), width, seed) for d in depths]
    first = next((float(d) for d, ok in zip(depths, inside, strict=True) if ok), None)
    if depth_inside is None:
        if first is None:
            passed("no hollow in this list is deep enough; try wider or deeper ones.")
            return
        raise ExerciseWrong("one of the depths does put the central frames inside both "
                            "surfaces. Hint: " + hint)
    d = _number(depth_inside, "depth_inside", hint)
    if first is not None and abs(d - first) < 1e-12:
        passed("from that depth on the hollow is deeper than the fits can absorb: the fitted "
               "shapes bridge it, and the central frames fall inside both, as the paper saw.")
        return
    if not any(abs(d - float(x)) < 1e-12 for x in depths):
        raise ExerciseWrong("`depth_inside` should be one of the depths of the list (m). "
                            "Hint: " + hint)
    if first is None or d < first:
        raise ExerciseWrong("at that depth the central frames are not inside both surfaces "
                            "yet. Hint: " + hint)
    raise ExerciseWrong("that hollow is deep enough, but a shallower one in the list already "
                        "is. Hint: " + hint)
