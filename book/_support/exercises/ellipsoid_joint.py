"""Self-checks for the exercises of the chapter on the ellipsoid joint (eqs. 20–23).

Each check recomputes the answer with :mod:`wristlib.joints`, names the usual mistakes in a
hint, and never prints the expected value.
"""

from __future__ import annotations

import numpy as np

from wristlib.joints import EllipsoidJoint, SimbodyEllipsoidJoint, SphereJoint, wrist_q

from .feedback import (
    ExerciseWrong,
    Mistake,
    matches,
    passed,
    require_array,
    require_close,
    require_number,
)

__all__ = [
    "check_sphere_point",
    "check_max_deviation",
    "check_opensim_coordinates",
]


def check_sphere_point(p_sphere, *, radius: float, theta: float, phi: float) -> None:
    """Exercise 1: ``p^sphere`` of eq. (22) at (θ, φ), metres."""
    hint = ("in eq. (22) θ is the polar angle, measured from the z axis, and φ the angle "
            "about z from the x axis; both in radians.")
    p = require_array(p_sphere, "p_sphere", (3,), hint)
    joint = SphereJoint(radius)
    expected = joint.position([theta, phi])
    mistakes = [
        Mistake("swapped", joint.position([phi, theta]), "`p_sphere` swaps θ and φ: θ is "
                "measured from the z axis, φ about it."),
        Mistake("printed form",
                radius * SphereJoint(1.0, "as_printed").rotation([theta, phi])[:, 1],
                "`p_sphere` follows the rotation of eq. (20) as printed (the child on its y "
                "axis), not eq. (22)'s polar formula."),
        Mistake("latitude", radius * np.array([np.cos(theta) * np.cos(phi),
                                               np.cos(theta) * np.sin(phi), np.sin(theta)]),
                "`p_sphere` takes θ as a latitude, from the xy plane; in eq. (22) it is the "
                "polar angle, from the z axis."),
        Mistake("degrees", joint.position(np.radians([theta, phi])),
                "`p_sphere` treats the angles as degrees; they are in radians."),
        Mistake("centimetres", 100 * expected, "`p_sphere` is in centimetres; the radius is "
                "in metres, and so is the point."),
        Mistake("millimetres", 1000 * expected, "`p_sphere` is in millimetres; the radius is "
                "in metres, and so is the point."),
    ]
    if not np.isclose(np.linalg.norm(p), radius, rtol=1e-9) and not any(
            matches(p, m.value, atol=1e-12) for m in mistakes):
        raise ExerciseWrong(f"`p_sphere` is not on the sphere of radius {radius:g} m.", hint,
                            mistake="not on sphere")
    require_close(p, expected, "p_sphere", hint, atol=1e-12, rtol=0.0, what="point",
                  mistakes=mistakes)
    passed("the child origin is r u(θ, φ); the corrected sphere joint's z axis points "
           "along it.")


def check_max_deviation(max_deviation_deg, *, radii, q_grid) -> None:
    """Exercise 2: the largest angle between the ``"sphere"`` convention's axis and the normal."""
    hint = ("EllipsoidJoint has an orientation for each convention and measures how far its "
            "child's axis is from the normal. The answer in degrees.")
    d = require_number(max_deviation_deg, "max_deviation_deg", hint, "degrees")
    deviation = EllipsoidJoint(radii, "sphere").normal_deviation(q_grid)
    expected = float(np.degrees(np.max(deviation)))
    mistakes = [Mistake("radians", np.radians(expected), "`max_deviation_deg` is in "
                        "radians; the exercise asks for degrees."),
                Mistake("mean", float(np.degrees(np.mean(deviation))), "`max_deviation_deg` "
                        "is the mean over the grid; the exercise asks for the largest.")]
    for other in ("radial", "normal", "as_printed"):
        value = np.degrees(np.max(EllipsoidJoint(radii, other).normal_deviation(q_grid)))
        mistakes.append(Mistake("convention", value, f"`max_deviation_deg` is that of the "
                                f"{other!r} convention; the exercise asks for OpenSim's."))
    require_close(d, expected, "max_deviation_deg", hint, atol=1e-6, rtol=0.0, digits=3,
                  what="largest angle", mistakes=mistakes)
    passed(f"OpenSim's and Pinocchio's convention tilts the hand by up to {expected:.1f}° "
           f"from the surface normal over this range, for these radii.")


def check_opensim_coordinates(q_opensim, *, radii, flexion: float, deviation: float) -> None:
    """Exercise 3: OpenSim coordinates reaching the point of ``wrist_q(flexion, deviation)``."""
    hint = ("match OpenSim's direction R e_z to the book's polar direction u, component by "
            "component; q3 turns the hand about its own z axis.")
    q = require_array(q_opensim, "q_opensim", (3,), hint)
    target = EllipsoidJoint(radii).position(wrist_q(flexion, deviation))
    simbody = SimbodyEllipsoidJoint(radii)

    def reaches(x) -> bool:
        return float(np.linalg.norm(simbody.position(x) - target)) < 1e-9

    if reaches(q):
        tilt = float(np.degrees(simbody.normal_deviation(q)))
        passed(f"same point on the ellipsoid; OpenSim's hand z axis is {tilt:.1f}° off the "
               f"surface normal there, and no q3 can change that (q3 turns about z).")
        return
    if reaches(q[[1, 0, 2]]):
        raise ExerciseWrong("`q_opensim` has q1 and q2 swapped: q1 turns about x, q2 about "
                            "y.", mistake="swapped")
    if reaches(np.radians(q)):
        raise ExerciseWrong("`q_opensim` is in degrees; OpenSim's coordinates here are in "
                            "radians.", mistake="degrees")
    if reaches(q * np.array([-1.0, 1.0, 1.0])):
        raise ExerciseWrong("`q_opensim`'s q1 has the wrong sign: R e_z has −sin q1 cos q2 "
                            "as its y component.", mistake="sign")
    if reaches(q * np.array([1.0, -1.0, 1.0])):
        raise ExerciseWrong("`q_opensim`'s q2 has the wrong sign.", hint, mistake="sign")
    raise ExerciseWrong("`q_opensim` does not put the child origin at the target point.", hint)
