"""The experiment of Section 5: an ellipsoid joint against a ball joint on one capture.

The paper fits an ellipsoid (eqs. (2)–(7)) and a least-squares sphere to the hand marker in the
forearm frame (eq. (1)), lets inverse kinematics with the ellipsoid joint follow the
flexion–extension frames, and compares the distances that remain with the distances from the
same frames to the sphere (Figure 9); it runs no inverse kinematics on the ball. The book runs
it on both joints: at convergence the ball's remaining distance is the distance to the sphere,
the same number. The chapter on inverse kinematics and the self-checks of its exercises both run
it through :func:`reproduce`, so that the two cannot drift apart.

On a capture simulated on an ellipsoid (:mod:`wristlib.synth`), the ellipsoid's advantage is
built into the data: a run there checks the pipeline, not the paper's claim.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks, ik, lie
from .capture import Capture, hand_in_forearm
from .distance import distance_to_ellipsoid, distance_to_sphere
from .fit import Ellipsoid, Sphere, fit_ellipsoid, fit_sphere, refine_ellipsoid
from .joints import EllipsoidJoint, SphereJoint
from .synth import CaptureTruth, segment_mask

__all__ = ["Section5", "joints_from_fits", "reproduce"]


@dataclass(frozen=True)
class Section5:
    """One run of Section 5.

    Attributes
    ----------
    ellipsoid : Ellipsoid
        The refined ellipsoid fit of every valid frame.
    sphere : Sphere
        The geometric least-squares sphere of the same frames (the ball joint).
    flexion : ndarray, shape (n,)
        The true flexion angle of each frame of the segment (rad).
    targets : ndarray, shape (n, 3)
        The hand marker of those frames in the forearm frame (m).
    signed_ellipsoid, signed_sphere : ndarray, shape (n,)
        The remaining distance of each frame for both joints (m), negative inside.
    """

    ellipsoid: Ellipsoid
    sphere: Sphere
    flexion: np.ndarray
    targets: np.ndarray
    signed_ellipsoid: np.ndarray
    signed_sphere: np.ndarray


def joints_from_fits(ellipsoid: Ellipsoid, sphere: Sphere) -> tuple[EllipsoidJoint, SphereJoint]:
    """The two joints of Section 5, placed by their initial pose ``G0`` of eq. (19).

    The ellipsoid joint's centre and axes are the fit's; the ball is centred on the sphere and
    turned onto the same axes, so that both share the wrist's coordinates ``q = (θ, φ)``.

    Parameters
    ----------
    ellipsoid : Ellipsoid
    sphere : Sphere

    Returns
    -------
    (EllipsoidJoint, SphereJoint)
    """
    _checks.require(isinstance(ellipsoid, Ellipsoid) and isinstance(sphere, Sphere),
                    f"joints_from_fits needs an Ellipsoid and a Sphere; got "
                    f"{type(ellipsoid).__name__} and {type(sphere).__name__}.")
    wrist = EllipsoidJoint(ellipsoid.radii, G0=lie.se3(ellipsoid.axes, ellipsoid.center))
    ball = SphereJoint(sphere.radius, G0=lie.se3(ellipsoid.axes, sphere.center))
    return wrist, ball


def reproduce(capture: Capture, truth: CaptureTruth, *, segment: str = "flexion_extension",
              method: str = "ik") -> Section5:
    """Fit both shapes to a capture and measure the remaining distance of a segment's frames.

    Parameters
    ----------
    capture : Capture
        Markers ``q1``, ``q2``, ``q3`` and ``p``.
    truth : CaptureTruth
        Its ground truth, for the segment's frames and their flexion angles.
    segment : str
        The motion segment whose frames are the targets (Section 5: flexion–extension).
    method : {"ik", "distance"}
        ``"ik"`` tracks the frames with :func:`wristlib.ik.track` for both joints and signs the
        remaining distance with :func:`wristlib.ik.signed_error`, as the paper does for the
        ellipsoid joint. ``"distance"``
        takes the exact signed distances of :mod:`wristlib.distance` instead: at convergence
        they are the same numbers (the tests check it to 1e-9 m), at a fraction of the time.

    Returns
    -------
    Section5
    """
    _checks.choice(method, "method", ("ik", "distance"))
    points, valid = hand_in_forearm(capture)
    ellipsoid = refine_ellipsoid(points[valid], fit_ellipsoid(points[valid]))
    sphere = fit_sphere(points[valid])
    frames = segment_mask(truth, segment) & valid
    targets = points[frames]
    if method == "ik":  # the wrist joint, then the ball
        signed_e, signed_s = (ik.signed_error(joint, ik.track(joint, targets), targets)
                              for joint in joints_from_fits(ellipsoid, sphere))
    else:
        signed_e = distance_to_ellipsoid(targets, ellipsoid)[0]
        signed_s = distance_to_sphere(targets, sphere)[0]
    return Section5(ellipsoid=ellipsoid, sphere=sphere,
                    flexion=np.asarray(truth.flexion_rad)[frames], targets=targets,
                    signed_ellipsoid=signed_e, signed_sphere=signed_s)
