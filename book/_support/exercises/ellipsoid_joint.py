"""Self-checks for the exercises of the chapter on the ellipsoid joint (eqs. 20–23).

Each check recomputes the answer with :mod:`wristlib.joints`, names the usual mistakes in a
hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib.joints import EllipsoidJoint, SimbodyEllipsoidJoint, SphereJoint, wrist_q

from .feedback import ExerciseWrong, passed, require_array

__all__ = [
    "check_sphere_point",
    "check_max_deviation",
    "check_opensim_coordinates",
]


def _close(x: np.ndarray, y: np.ndarray, atol: float = 1e-9) -> bool:
    return x.shape == y.shape and bool(np.allclose(x, y, atol=atol, rtol=0))


def check_sphere_point(p_sphere, *, radius: float, theta: float, phi: float) -> None:
    """Exercise 1: ``p^sphere`` of eq. (22) at (θ, φ), metres."""
    hint = ("p^sphere = r (sin θ cos φ, sin θ sin φ, cos θ): θ is measured from the z axis, "
            "φ about it from the x axis; angles in radians.")
    p = require_array(p_sphere, "p_sphere", (3,), hint)
    expected = SphereJoint(radius).position([theta, phi])
    if _close(p, expected, atol=1e-12):
        passed("the child origin is r u(θ, φ); the corrected sphere joint's z axis points "
               "along it.")
        return
    if not np.isclose(np.linalg.norm(p), radius, rtol=1e-9):
        raise ExerciseWrong(f"`p_sphere` is not on the sphere of radius {radius:g} m: its "
                            f"length is {np.linalg.norm(p):.4g} m. Hint: " + hint)
    swapped = SphereJoint(radius).position([phi, theta])
    if _close(p, swapped, atol=1e-12):
        raise ExerciseWrong("`p_sphere` swaps θ and φ. Hint: " + hint)
    if _close(p, radius * SphereJoint(1.0, "as_printed").rotation([theta, phi])[:, 1], atol=1e-12):
        raise ExerciseWrong("`p_sphere` follows eq. (20)'s rotation (the child on its y axis), "
                            "not eq. (22)'s polar formula. Hint: " + hint)
    raise ExerciseWrong("`p_sphere` is on the sphere but at the wrong point. Hint: " + hint)


def check_max_deviation(max_deviation_deg, *, radii, q_grid) -> None:
    """Exercise 2: the largest angle between the ``"sphere"`` convention's axis and the normal."""
    hint = ("build EllipsoidJoint(radii, orientation='sphere'), take normal_deviation over "
            "q_grid, and report the maximum in degrees.")
    d = float(require_array(max_deviation_deg, "max_deviation_deg", (), hint))
    joint = EllipsoidJoint(radii, "sphere")
    expected = float(np.degrees(np.max(joint.normal_deviation(q_grid))))
    if np.isclose(d, expected, atol=1e-6):
        passed(f"OpenSim's and Pinocchio's convention tilts the hand by up to {expected:.1f}° "
               f"from the surface normal over this range, for these radii.")
        return
    if np.isclose(d, np.radians(expected), atol=1e-8):
        raise ExerciseWrong("`max_deviation_deg` is in radians; the exercise asks for degrees.")
    for other in ("radial", "normal", "as_printed"):
        value = np.degrees(np.max(EllipsoidJoint(radii, other).normal_deviation(q_grid)))
        if np.isclose(d, value, atol=1e-6):
            raise ExerciseWrong(f"`max_deviation_deg` is that of the {other!r} convention. "
                                f"Hint: " + hint)
    side = "large" if d > expected else "small"
    raise ExerciseWrong(f"`max_deviation_deg` is too {side}. Hint: " + hint)


def check_opensim_coordinates(q_opensim, *, radii, flexion: float, deviation: float) -> None:
    """Exercise 3: OpenSim coordinates reaching the point of ``wrist_q(flexion, deviation)``."""
    hint = ("OpenSim's child origin is diag(radii) R e_z with R e_z = (sin q2, -sin q1 cos q2, "
            "cos q1 cos q2); match it to u = (cos δ cos φ, cos δ sin φ, sin δ). q3 spins the "
            "hand about its z axis and does not move the origin.")
    q = require_array(q_opensim, "q_opensim", (3,), hint)
    target = EllipsoidJoint(radii).position(wrist_q(flexion, deviation))
    reached = SimbodyEllipsoidJoint(radii).position(q)
    error = float(np.linalg.norm(reached - target))
    if error < 1e-9:
        tilt = float(np.degrees(SimbodyEllipsoidJoint(radii).normal_deviation(q)))
        passed(f"same point on the ellipsoid; OpenSim's hand z axis is {tilt:.1f}° off the "
               f"surface normal there, and no q3 can change that (q3 turns about z).")
        return
    swapped = SimbodyEllipsoidJoint(radii).position(q[[1, 0, 2]])
    if np.linalg.norm(swapped - target) < 1e-9:
        raise ExerciseWrong("`q_opensim` has q1 and q2 swapped: q1 turns about x, q2 about y. "
                            "Hint: " + hint)
    raise ExerciseWrong(f"`q_opensim` puts the child origin {error * 1000:.3g} mm from the "
                        f"target point. Hint: " + hint)
