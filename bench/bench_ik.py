"""Benchmarks of the inverse kinematics (Section 5) and of the batch joint Jacobian, eq. (29).

``run()`` returns, measured in one run:

- ``track_3600``: :func:`wristlib.ik.track` of the wrist ellipsoid joint over all 3600 frames of
  ``data/wrist_capture.csv`` (flexion–extension, deviation and circumduction), against a
  per-frame ``scipy.optimize.least_squares`` loop on the same residual and analytic Jacobian,
  warm-started the same way. The loop is timed on the first frames and scaled.
- ``track_ball_3600``: ``track`` of the radial ball joint against a per-frame loop of
  ``modern_robotics.IKinBody`` on the same targets. IKinBody solves for a full pose, so both
  are given targets *on* the ball (each frame's hand position projected onto the fitted
  sphere; IKinBody gets the ball joint's pose there). Timed on the first frames and scaled.
- ``S_batch_3600``: ``EllipsoidJoint.S`` for 3600 configurations in one call, against a loop
  of the SymPy-lambdified S(q) of :mod:`wristlib.symbolic.jacobian` (its build is not timed;
  the loop is timed on the first configurations and scaled).

Each entry has ``ours_s``, ``peer_s``, ``ratio`` (peer / ours), ``peer`` and ``note``; times are
the best of a few repeats with ``time.perf_counter``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench import best_time
from wristlib import ik, lie
from wristlib.capture import hand_in_forearm, read_capture
from wristlib.fit import fit_ellipsoid, fit_sphere, refine_ellipsoid
from wristlib.joints import EllipsoidJoint, SphereJoint

DATA = Path(__file__).resolve().parents[1] / "data" / "wrist_capture.csv"
REPEATS = 3
N_SCIPY = 300  # frames of the scipy loop that are timed
N_MR = 300  # frames of the modern_robotics loop that are timed
N_SYMPY = 360  # configurations of the lambdified loop that are timed


def _entry(ours: float, peer: float, name: str, note: str, frames: int | None = None) -> dict:
    entry = {"ours_s": ours, "peer_s": peer, "ratio": peer / ours, "peer": name, "note": note}
    if frames is not None:
        entry["frames_per_s"] = frames / ours
    return entry


def _joints():
    points, valid = hand_in_forearm(read_capture(DATA))
    points = points[valid]
    E = refine_ellipsoid(points, fit_ellipsoid(points))
    S = fit_sphere(points)
    wrist = EllipsoidJoint(E.radii, G0=lie.se3(E.axes, E.center))
    ball = SphereJoint(S.radius, G0=lie.se3(E.axes, S.center))
    return points, wrist, ball, S


def _scipy_loop(joint, targets, q0):
    from scipy.optimize import least_squares

    def jac(x):
        return np.swapaxes(joint.dG(x)[:, :3, 3], 0, 1)

    q, out = np.asarray(q0, dtype=float), []
    for t in targets:
        q = least_squares(lambda x, t=t: joint.position(x) - t, q, jac=jac,
                          xtol=1e-12, ftol=1e-12, gtol=1e-12).x
        out.append(q)
    return np.array(out)


def _ball_screws(ball):
    """modern_robotics' body screws (columns φ, θ) and home pose of the radial ball joint."""
    Tz = np.eye(4)
    Tz[2, 3] = ball.radius
    Ad = lie.adjoint(lie.inv_se3(Tz))
    B = np.stack([Ad @ [0, 0, 1, 0, 0, 0], Ad @ [0, 1, 0, 0, 0, 0]], axis=-1)
    return B, ball.G0 @ Tz


def _mr_loop(mr, B, M, poses, q0):
    theta, out, ok = np.asarray(q0, dtype=float)[::-1], [], 0
    for T in poses:
        theta, success = mr.IKinBody(B, M, T, theta, 1e-10, 1e-10)
        ok += bool(success)
        out.append(theta[::-1])
    return np.array(out), ok


def run() -> dict:
    """Time the three comparisons above; return their entries."""
    import modern_robotics as mr
    import sympy as sp

    from wristlib.symbolic import joints as sj
    from wristlib.symbolic.jacobian import lambdify_jacobian

    points, wrist, ball, sphere = _joints()
    n = len(points)
    results = {}

    # ellipsoid joint: track vs a scipy least_squares loop --------------------------------------
    ours = best_time(lambda: ik.track(wrist, points), REPEATS)
    r = ik.track(wrist, points)
    peer = best_time(lambda: _scipy_loop(wrist, points[:N_SCIPY], r.q[0]), 1) * (n / N_SCIPY)
    agree = float(np.max(np.abs(wrist.position(_scipy_loop(wrist, points[:N_SCIPY], r.q[0]))
                                - r.position[:N_SCIPY])))
    results["track_3600"] = _entry(
        ours, peer, "scipy.optimize.least_squares per-frame loop",
        f"{n} frames ({n / ours:.0f} frames/s); peer timed on {N_SCIPY} frames and "
        f"scaled; both warm-started from the previous frame; max |Δ position| "
        f"{agree:.1e} m; {int(np.count_nonzero(r.converged))}/{n} converged", frames=n)

    # ball joint: track vs modern_robotics.IKinBody on targets on the sphere ------------------
    c = sphere.center
    on_ball = c + sphere.radius * (points - c) / np.linalg.norm(points - c, axis=1)[:, None]
    rb = ik.track(ball, on_ball)
    ours_b = best_time(lambda: ik.track(ball, on_ball), REPEATS)
    B, M = _ball_screws(ball)
    poses = ball.G(rb.q[:N_MR])
    peer_b = best_time(lambda: _mr_loop(mr, B, M, poses, rb.q[0]), 1) * (n / N_MR)
    q_mr, ok = _mr_loop(mr, B, M, poses, rb.q[0])
    agree_b = float(np.max(np.abs(ball.position(q_mr) - rb.position[:N_MR])))
    results["track_ball_3600"] = _entry(
        ours_b, peer_b, "modern_robotics.IKinBody per-frame loop",
        f"targets on the fitted ball; IKinBody solves the 6-D pose, ours the 3-D position; "
        f"peer timed on {N_MR} frames and scaled ({ok}/{N_MR} succeeded); max |Δ position| "
        f"{agree_b:.1e} m", frames=n)

    # S(q) for 3600 configurations vs a lambdified SymPy loop ---------------------------------
    th, ph = sp.symbols("theta phi", real=True)
    G_sym = sj.ellipsoid(th, ph, tuple(float(x) for x in wrist.radii), "normal")
    f = lambdify_jacobian(G_sym, [th, ph], simplify="none")
    q = r.q
    ours_s = best_time(lambda: wrist.S(q), REPEATS)
    peer_s = best_time(lambda: [f(*qi) for qi in q[:N_SYMPY]], 1) * (len(q) / N_SYMPY)
    agree_s = float(np.max(np.abs(np.stack([np.asarray(f(*qi), dtype=float) for qi in q[:200]])
                                  - wrist.S(q[:200]))))
    results["S_batch_3600"] = _entry(
        ours_s, peer_s, "loop over the SymPy-lambdified S(q) (normal ellipsoid joint)",
        f"{len(q)} configurations of the tracked trial; loop timed on {N_SYMPY} and scaled; "
        f"lambdify (with common subexpressions) not timed; max |difference| on 200 of them "
        f"{agree_s:.1e}")
    return results


if __name__ == "__main__":
    import json

    print(json.dumps(run(), indent=2))
