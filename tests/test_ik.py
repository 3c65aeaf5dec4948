"""Inverse kinematics (Section 5): damped least squares on the position rows of eq. (29)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wristlib import ik, lie
from wristlib.distance import distance_to_ellipsoid, distance_to_sphere
from wristlib.errors import WristlibError
from wristlib.fit import Ellipsoid, Sphere
from wristlib.ik import grid_guess, solve, track
from wristlib.joints import (
    NEUTRAL_Q,
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    HingeJoint,
    SimbodyEllipsoidJoint,
    SphereJoint,
    wrist_q,
)

RADII = np.array([0.110, 0.0773, 0.0614])  # the paper's wrist ellipsoid, Section 3.3 (m)
AXES = lie.exp_so3(np.array([0.2, -0.3, 0.5]))
CENTER = np.array([0.135, 0.018, 0.004])
G0 = np.eye(4)
G0[:3, :3], G0[:3, 3] = AXES, CENTER
WRIST = EllipsoidJoint(RADII, G0=G0)
ELLIPSOID = Ellipsoid(center=CENTER, radii=RADII, axes=AXES)
BALL = SphereJoint(0.0456, G0=G0)
SPHERE = Sphere(center=CENTER, radius=0.0456)
rng = np.random.default_rng(5)

# Closest points agree with the exact distance to 1e-9 m: the solver stops once the residual
# is normal to the surface to 1e-10 (a tangential slip of ~1e-10 |e| ≈ 1e-12 m) and the
# distance is exact to rounding; 1e-9 m is a thousand times that and a millionth of the
# capture's 0.2 mm noise.
CLOSEST_ATOL = 1e-9


def surface_targets(joint, q, offset):
    """Points at signed distance ``offset`` along the outward normal from ``p(q)``."""
    return joint.position(q) + np.asarray(offset)[..., None] * joint.surface_normal(q)


def random_polar_q(n, margin=0.2):
    """(θ, φ) away from the poles θ = 0, π of the polar parametrisation."""
    return np.stack([rng.uniform(margin, np.pi - margin, n), rng.uniform(-np.pi, np.pi, n)], -1)


# --------------------------------------------------------------------------------------------
# targets on the surface are reached


@pytest.mark.parametrize("joint", [CircleJoint(0.05, G0=G0), EllipseJoint(0.11, 0.06, G0=G0),
                                   BALL, WRIST, EllipsoidJoint(RADII, "as_printed"),
                                   SimbodyEllipsoidJoint(RADII, G0=G0)],
                         ids=repr)
def test_targets_on_the_surface_are_reached(joint):
    if joint.dof == 1:
        q = rng.uniform(-np.pi, np.pi, (50, 1))
    elif joint.dof == 2:
        q = random_polar_q(50)
    else:
        q = rng.uniform(-1.2, 1.2, (50, 3))
    targets = joint.position(q)
    r = solve(joint, targets)
    assert np.all(r.converged) and set(r.reason) == {"reached"}
    assert np.all(r.error <= 1e-10)
    np.testing.assert_allclose(joint.position(r.q), targets, atol=1e-10)
    np.testing.assert_allclose(r.position, joint.position(r.q), atol=0)


def test_a_single_target_gives_scalar_fields():
    r = solve(WRIST, WRIST.position(NEUTRAL_Q), q0=NEUTRAL_Q + 0.2)
    assert r.q.shape == (2,) and r.position.shape == (3,) and r.error.shape == ()
    assert bool(r.converged) and str(r.reason) == "reached"
    np.testing.assert_allclose(r.q, NEUTRAL_Q, atol=1e-9)


# --------------------------------------------------------------------------------------------
# targets off the surface: the closest surface point, as wristlib.distance computes it


def test_off_surface_targets_land_on_the_exact_closest_points_of_the_ellipsoid():
    q = random_polar_q(400)
    # outside up to 3 cm; inside up to 1.5 cm, less than the smallest radius of curvature
    # c²/a = 3.4 cm, so the foot point is the unique closest point
    offset = rng.uniform(-0.015, 0.03, len(q))
    targets = surface_targets(WRIST, q, offset)
    r = solve(WRIST, targets)
    signed, closest = distance_to_ellipsoid(targets, ELLIPSOID)
    assert np.all(r.converged) and set(r.reason) == {"closest"}
    np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
    np.testing.assert_allclose(r.error, np.abs(signed), atol=CLOSEST_ATOL)
    np.testing.assert_allclose(signed, offset, atol=1e-12)  # the targets are what we meant


@settings(max_examples=30)
@given(theta=st.floats(0.15, np.pi - 0.15), phi=st.floats(-np.pi, np.pi),
       offset=st.floats(-0.012, 0.05).filter(lambda x: abs(x) > 1e-6))
def test_closest_point_property(theta, phi, offset):
    """For any foot point and offset the solver stops at the exact closest point.

    Thirty examples: the closest point itself is checked on many random targets at once by
    ``test_off_surface_targets_land_on_the_exact_closest_points_of_the_ellipsoid``; this one
    adds the normal direction of the residual and hypothesis's edge values."""
    target = surface_targets(WRIST, np.array([theta, phi]), offset)
    r = solve(WRIST, target)
    signed, closest = distance_to_ellipsoid(target, ELLIPSOID)
    assert bool(r.converged), r.reason
    np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
    assert abs(float(r.error) - abs(float(signed))) <= CLOSEST_ATOL
    # the residual is along the surface normal at the point reached
    n = WRIST.surface_normal(r.q)
    residual = target - r.position
    assert np.linalg.norm(np.cross(n, residual)) <= 1e-9 * max(np.linalg.norm(residual), 1e-12)


def test_off_surface_targets_of_the_ball_joint():
    q = random_polar_q(200)
    targets = surface_targets(BALL, q, rng.uniform(-0.03, 0.1, len(q)))
    r = solve(BALL, targets)
    signed, closest = distance_to_sphere(targets, SPHERE)
    assert np.all(r.converged)
    np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
    np.testing.assert_allclose(r.error, np.abs(signed), atol=CLOSEST_ATOL)


def test_far_targets_converge_in_bounded_iterations():
    """A metre away (ten ellipsoid radii) the Gauss–Newton step overshoots; damping saves it."""
    directions = rng.normal(size=(50, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    targets = CENTER + 1.0 * directions
    r = solve(WRIST, targets, max_iterations=200)
    signed, closest = distance_to_ellipsoid(targets, ELLIPSOID)
    assert np.all(r.converged)
    np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
    assert r.iterations.max() < 200


def test_the_centre_of_the_ball_joint_is_equidistant_from_every_point():
    r = solve(BALL, CENTER, q0=np.array([1.0, 0.5]))
    assert bool(r.converged) and str(r.reason) == "closest"
    assert abs(float(r.error) - BALL.radius) < 1e-15
    assert int(r.iterations) == 0


# --------------------------------------------------------------------------------------------
# singular configurations, limits, iteration bound


def test_a_pole_of_the_polar_parametrisation_is_reported_singular():
    """At θ = 0, ∂p/∂φ = 0; a target whose residual is normal to ∂p/∂θ there gives Jᵀe = 0."""
    joint = SphereJoint(0.05)
    target = np.array([0.0, 0.05, 0.0])  # on the sphere, a quarter turn from the pole
    r = solve(joint, target, q0=np.array([0.0, 0.0]))
    assert not bool(r.converged) and str(r.reason) == "singular"
    assert int(r.iterations) == 0
    # from anywhere else the same target is reached
    r2 = solve(joint, target, q0=np.array([0.3, 0.2]))
    assert str(r2.reason) == "reached"


def test_a_joint_whose_origin_does_not_move_is_singular():
    for joint in (HingeJoint(), SphereJoint(0.0)):
        r = solve(joint, np.array([0.1, 0.0, 0.0]))
        assert not bool(r.converged) and str(r.reason) == "singular"
        assert float(r.error) == pytest.approx(0.1)


def test_limits_hold_and_the_answer_is_the_closest_point_within_them():
    joint = CircleJoint(0.05)
    target = 0.05 * np.array([np.cos(2.0), np.sin(2.0), 0.0])
    r = solve(joint, target, q0=np.array([0.2]), limits=[(0.0, 1.0)])
    assert str(r.reason) == "at_limit" and bool(r.converged)
    assert float(r.q[0]) == 1.0
    np.testing.assert_allclose(float(r.error), 2 * 0.05 * np.sin(0.5), rtol=1e-12)
    # Held at a limit, the residual is not along the normal: it tells no side of the surface.
    assert np.isnan(ik.signed_error(joint, r, target))


# The limits hold by construction (every trial is clipped to the box), so a violation would
# show on any example: a small budget falsifies it as well as a large one.
@settings(max_examples=25)
@given(lo=st.floats(-1.0, 0.5), width=st.floats(0.1, 1.0), seed=st.integers(0, 1000))
def test_limits_are_never_violated(lo, width, seed):
    limits = [(np.pi / 2 - 0.4, np.pi / 2 + 0.4), (lo, lo + width)]
    target = CENTER + np.random.default_rng(seed).normal(scale=0.08, size=3)
    r = solve(WRIST, target, limits=limits)
    assert limits[0][0] <= r.q[0] <= limits[0][1]
    assert limits[1][0] <= r.q[1] <= limits[1][1]
    assert str(r.reason) in {"reached", "closest", "at_limit", "singular", "saddle",
                             "max_iterations"}


def test_max_iterations_bounds_the_work():
    target = surface_targets(WRIST, NEUTRAL_Q, 0.02)
    r = solve(WRIST, target, q0=NEUTRAL_Q + 1.0, max_iterations=2)
    assert int(r.iterations) == 2 and str(r.reason) == "max_iterations"
    assert not bool(r.converged)
    r0 = solve(WRIST, WRIST.position(NEUTRAL_Q), q0=NEUTRAL_Q, max_iterations=0)
    assert str(r0.reason) == "reached" and int(r0.iterations) == 0


def test_damping_does_not_move_the_answer():
    """The fixed point of damped least squares has Jᵀe = 0 whatever the damping."""
    target = surface_targets(WRIST, np.array([1.2, 0.4]), 0.01)
    answers = [solve(WRIST, target, damping=d).position for d in (1e-6, 1e-2, 10.0)]
    for a in answers[1:]:
        np.testing.assert_allclose(a, answers[0], atol=CLOSEST_ATOL)


def test_units_do_not_matter():
    """λ is relative to tr(JᵀJ): the same joint in millimetres takes the same path."""
    q = random_polar_q(20)
    targets = surface_targets(WRIST, q, 0.01)
    metres = solve(WRIST, targets, q0=NEUTRAL_Q)
    G0_mm = G0.copy()
    G0_mm[:3, 3] *= 1000
    mm = solve(EllipsoidJoint(RADII * 1000, G0=G0_mm), targets * 1000, q0=NEUTRAL_Q,
               tol=1e-7, normal_tol=1e-10)
    np.testing.assert_allclose(mm.q, metres.q, atol=1e-9)
    np.testing.assert_array_equal(mm.iterations, metres.iterations)


# --------------------------------------------------------------------------------------------
# initial guesses


def test_grid_guess_avoids_poles_and_is_near_the_target():
    targets = WRIST.position(random_polar_q(100))
    q = grid_guess(WRIST, targets)
    assert q.shape == (100, 2)
    assert np.all(np.abs(np.sin(q[:, 0])) > 0.2)  # 12 cell centres: θ never within 15° of 0, π
    # the grid is 30° apart: the guess is within a grid cell's diagonal of the answer
    d = np.linalg.norm(WRIST.position(q) - targets, axis=1)
    assert np.all(d < 0.11 * np.radians(30) * np.sqrt(2))


def test_grid_guess_respects_limits():
    limits = [(1.0, 1.5), (-0.3, 0.2)]
    q = grid_guess(WRIST, WRIST.position(random_polar_q(30)), limits=limits, samples=5)
    assert np.all((q[:, 0] > 1.0) & (q[:, 0] < 1.5) & (q[:, 1] > -0.3) & (q[:, 1] < 0.2))


# --------------------------------------------------------------------------------------------
# tracking a trajectory


def flexion_targets(n=600, offset_amplitude=0.003):
    """A flexion–extension sweep from −70° to +60° and back, a few mm off the surface."""
    s = np.linspace(0, 1, n)
    flexion = np.radians(-70 + 130 * np.sin(np.pi * s) ** 2)
    q = wrist_q(flexion, np.radians(5) * np.sin(2 * np.pi * s))
    return surface_targets(WRIST, q, offset_amplitude * np.sin(6 * np.pi * s)), q


def test_track_follows_the_trajectory_and_finds_the_closest_points():
    targets, q_true = flexion_targets()
    r = track(WRIST, targets)
    signed, closest = distance_to_ellipsoid(targets, ELLIPSOID)
    assert np.all(r.converged)
    np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
    np.testing.assert_allclose(r.error, np.abs(signed), atol=CLOSEST_ATOL)
    np.testing.assert_allclose(r.q, q_true, atol=1e-7)  # continuous, no 2π jumps
    assert np.max(np.abs(np.diff(r.q, axis=0))) < 0.02


@pytest.fixture(scope="module")
def frame_by_frame():
    """200 frames solved one by one, each from the answer before: what track must equal."""
    targets, _ = flexion_targets(200)
    sequential = [solve(WRIST, targets[0], q0=grid_guess(WRIST, targets[0]))]
    for t in targets[1:]:
        sequential.append(solve(WRIST, t, q0=sequential[-1].q))
    return targets, sequential


@pytest.mark.parametrize("chunk", [None, 1, 7, 600])
def test_blocked_tracking_equals_the_frame_by_frame_loop(frame_by_frame, chunk):
    targets, sequential = frame_by_frame
    q_seq = np.array([s.q for s in sequential])
    r = track(WRIST, targets, chunk=chunk)
    np.testing.assert_allclose(r.q, q_seq, atol=1e-8)
    if chunk is not None and chunk >= 200:  # one block: exactly the loop above
        np.testing.assert_array_equal(r.iterations, [int(s.iterations) for s in sequential])


@pytest.mark.parametrize("offset", [3e-10, 1e-9, 4.5e-8, 1e-7, -1e-8, -4.5e-8])
def test_targets_just_off_the_surface_converge_whatever_the_last_bits(offset):
    """Between tol (1e-10 m) and ~1e-7 m off the surface the tangential part of the residual
    that the normal test asks for (1e-10 of the distance) is below the rounding of p(q); the
    test must allow for that rounding, or whether such a target converges depends on the last
    bit of its coordinates (it did: perturbing them by 1e-15 flipped most of these)."""
    q = random_polar_q(100)
    base = surface_targets(WRIST, q, offset)
    for scale in (1.0, 1 + 1e-15, 1 - 1e-15, 1 + 3e-15):
        targets = base * scale
        r = solve(WRIST, targets, q0=q + 0.01)
        assert np.all(r.converged), (scale, sorted(set(r.reason[~r.converged])))
        signed, closest = distance_to_ellipsoid(targets, ELLIPSOID)
        np.testing.assert_allclose(r.position, closest, atol=CLOSEST_ATOL)
        np.testing.assert_allclose(r.error, np.abs(signed), atol=CLOSEST_ATOL)


def test_every_frame_of_the_book_capture_converges():
    """Frame 2958 of the capture lies 4.5e-8 m off the refined ellipsoid: on one machine it
    ended at max_iterations, on another it converged. Now it converges from its warm start
    with its coordinates perturbed in the last bits, and so does every frame."""
    from wristlib.capture import hand_in_forearm, read_capture
    from wristlib.fit import fit_ellipsoid, refine_ellipsoid

    data = Path(__file__).resolve().parents[1] / "data"
    points, valid = hand_in_forearm(read_capture(data / "wrist_capture.csv"))
    points = points[valid]
    E = refine_ellipsoid(points, fit_ellipsoid(points))
    wrist = EllipsoidJoint(E.radii, G0=lie.se3(E.axes, E.center))
    r = track(wrist, points)
    assert np.all(r.converged), np.flatnonzero(~r.converged)
    frame = points[2958]
    for scale in (1.0, 1 + 1e-15, 1 - 1e-15, 1 + 3e-15, 1 - 3e-15):
        s = solve(wrist, frame * scale, q0=r.q[2957])
        assert bool(s.converged) and str(s.reason) == "closest", (scale, str(s.reason))
        assert abs(float(s.error) - float(r.error[2958])) < CLOSEST_ATOL


@pytest.mark.parametrize("depth", [0.008, 0.010])
def test_every_frame_of_a_hollow_capture_converges_to_the_exact_distance(depth):
    """The inverse-kinematics chapter's hollow captures: central targets inside a dent, where
    a start from a far frame lands on another local minimum than the frame-by-frame loop.
    Every frame converges, to the exact distance (the tracked points are the closest ones),
    and the points reached do not depend on the last bits of the targets."""
    from wristlib.section5 import joints_from_fits, reproduce
    from wristlib.synth import simulate_capture

    run = reproduce(*simulate_capture(depression_depth_m=depth, depression_width_rad=0.2),
                    method="distance")
    for joint, exact in zip(joints_from_fits(run.ellipsoid, run.sphere),
                            (run.signed_ellipsoid, run.signed_sphere), strict=True):
        results = [track(joint, run.targets * scale) for scale in (1.0, 1 + 1e-15)]
        for r in results:
            assert np.all(r.converged), (type(joint).__name__, np.flatnonzero(~r.converged))
            signed = ik.signed_error(joint, r, run.targets)
            np.testing.assert_allclose(signed, exact, atol=CLOSEST_ATOL)
        # The same points; q may differ by the polar parametrisation's twin (-θ, φ + π), to
        # which the grid guess of the first frame ties.
        np.testing.assert_allclose(results[1].position, results[0].position,
                                   atol=CLOSEST_ATOL)


def test_warm_starts_take_few_iterations():
    targets, _ = flexion_targets(600)
    r = track(WRIST, targets)
    assert np.median(r.iterations) <= 6


def test_track_with_nan_frames():
    targets, _ = flexion_targets(100)
    targets[[10, 11, 50]] = np.nan
    with pytest.raises(WristlibError, match="NaN"):
        track(WRIST, targets)
    r = track(WRIST, targets, nan_policy="omit")
    assert list(np.flatnonzero(~r.converged)) == [10, 11, 50]
    assert set(r.reason[[10, 11, 50]]) == {"nan_target"}
    assert np.all(np.isnan(r.q[[10, 11, 50]])) and np.all(np.isnan(r.error[[10, 11, 50]]))
    full = track(WRIST, np.delete(targets, [10, 11, 50], axis=0), chunk=100)
    np.testing.assert_allclose(np.delete(r.q, [10, 11, 50], axis=0), full.q, atol=1e-8)


def test_track_q0_starts_the_first_frame():
    targets, q_true = flexion_targets(50)
    r = track(WRIST, targets, q0=q_true[0])  # the first target lies on the surface at q_true[0]
    assert int(r.iterations[0]) == 0 and r.reason[0] == "reached"


# --------------------------------------------------------------------------------------------
# bad input


@pytest.mark.parametrize("target, match", [
    (np.array([np.nan, 0.0, 0.0]), "NaN"),
    (np.array([0.1, 0.2]), r"\(\.\.\., 3\)"),
    ("abc", "numbers"),
])
def test_bad_targets(target, match):
    with pytest.raises(WristlibError, match=match):
        solve(WRIST, target)


@pytest.mark.parametrize("kwargs, match", [
    ({"q0": np.array([1.0, 2.0, 3.0])}, r"\(\.\.\., 2\)"),
    ({"q0": np.array([np.nan, 0.0])}, "NaN"),
    ({"q0": np.array([0.0, 0.0]), "limits": [(0.5, 1.0), (-1.0, 1.0)]}, "outside the joint"),
    ({"limits": [(1.0, 0.0), (-1.0, 1.0)]}, "not increasing"),
    ({"limits": [(0.0, 1.0)]}, r"shape \(2, 2\)"),
    ({"limits": [(np.nan, 1.0), (0.0, 1.0)]}, "NaN"),
    ({"damping": 0.0}, "damping"),
    ({"tol": -1.0}, "tol"),
    ({"normal_tol": np.inf}, "normal_tol"),
    ({"max_iterations": 2.5}, "max_iterations"),
    ({"max_iterations": -1}, "max_iterations"),
])
def test_bad_options(kwargs, match):
    with pytest.raises(WristlibError, match=match):
        solve(WRIST, WRIST.position(NEUTRAL_Q), **kwargs)


def test_bad_joint_and_track_options():
    with pytest.raises(WristlibError, match="position"):
        solve(object(), np.zeros(3))
    targets, _ = flexion_targets(10)
    with pytest.raises(WristlibError, match="nan_policy"):
        track(WRIST, targets, nan_policy="drop")
    with pytest.raises(WristlibError, match="chunk"):
        track(WRIST, targets, chunk=0)
    with pytest.raises(WristlibError, match=r"\(n, 3\)"):
        track(WRIST, targets[0])


def test_errors_are_value_errors():
    assert issubclass(WristlibError, ValueError)
    assert set(ik.REASONS) == {"reached", "closest", "at_limit", "singular", "saddle",
                               "max_iterations", "nan_target"}


def test_signed_error_is_negative_inside():
    q = random_polar_q(50)
    offset = rng.uniform(-0.01, 0.02, 50)
    targets = surface_targets(WRIST, q, offset)
    r = solve(WRIST, targets)
    np.testing.assert_allclose(ik.signed_error(WRIST, r, targets), offset, atol=CLOSEST_ATOL)
    one = solve(WRIST, targets[0])
    assert float(ik.signed_error(WRIST, one, targets[0])) == pytest.approx(offset[0], abs=1e-9)
    targets[3] = np.nan
    rt = track(WRIST, targets, nan_policy="omit")
    s = ik.signed_error(WRIST, rt, targets)
    assert np.isnan(s[3]) and np.all(np.isfinite(np.delete(s, 3)))
    with pytest.raises(WristlibError, match="do not match"):
        ik.signed_error(WRIST, r, targets[:3])


# --------------------------------------------------------------------------------------------
# the figures of the chapter


def test_figure9_draws_one_median_line_per_joint():
    from wristlib.figures.tracking import figure9

    targets, q = flexion_targets(300)
    flexion = q[:, 1]
    r = track(WRIST, targets)
    signed = ik.signed_error(WRIST, r, targets)
    fig = figure9(flexion, {"ellipsoid": signed, "ball": 2 * signed})
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.get_lines() if not line.get_label().startswith("_")]
    assert len(labels) == 2 and labels[0].startswith("ellipsoid (RMS")
    rms = np.sqrt(np.mean((1000 * signed) ** 2))
    assert f"{rms:.2f} mm" in labels[0]
    unsigned = figure9(flexion, {"e": signed}, signed=False)
    assert np.all(unsigned.axes[0].collections[0].get_offsets()[:, 1] >= 0)
    with pytest.raises(ValueError, match="shape"):
        figure9(flexion, {"e": signed[:-1]})


def test_path_and_convergence_figures():
    from wristlib.figures.tracking import convergence_figure, straight_path_figure

    line = np.linspace(WRIST.position(NEUTRAL_Q), CENTER, 5)
    r = track(WRIST, line, q0=NEUTRAL_Q)
    fig = straight_path_figure(line, r.position, start=line[0], surface=line)
    assert fig.axes[0].get_xlabel() == "x (cm)"
    fig = convergence_figure({"a": [1.0, 0.1, 0.0]})
    assert fig.axes[0].get_yscale() == "log"


# --------------------------------------------------------------------------------------------
# second order: a stationary point that is not a minimum is left


@pytest.mark.parametrize("depth", [0.04, 0.06, 0.08])
def test_a_saddle_of_the_distance_is_left_for_the_closest_point(depth):
    """From the rest pose a target on the long axis, deeper inside than c²/a, is stationary at
    the tip, where the distance is a saddle: the solver must step off it to the true minimum."""
    joint = EllipsoidJoint(RADII)
    target = np.array([RADII[0] - depth, 0.0, 0.0])
    start = NEUTRAL_Q  # the child at the tip (a, 0, 0)
    assert np.allclose(joint.position(start), [RADII[0], 0.0, 0.0])
    exact, _ = distance_to_ellipsoid(target, Ellipsoid(center=[0, 0, 0], radii=RADII,
                                                       axes=np.eye(3)))
    assert abs(float(exact)) < depth - 1e-4  # the tip is not the closest point
    r = solve(joint, target, q0=start)
    assert str(r.reason) == "closest" and bool(r.converged)
    assert float(r.error) == pytest.approx(abs(float(exact)), abs=CLOSEST_ATOL)


def test_a_farthest_point_is_left_too():
    joint = EllipsoidJoint(RADII)
    target = np.array([0.05, 0.0, 0.0])
    exact, _ = distance_to_ellipsoid(target, Ellipsoid(center=[0, 0, 0], radii=RADII,
                                                       axes=np.eye(3)))
    r = solve(joint, target, q0=wrist_q(np.pi, 0.0))  # the far tip (−a, 0, 0): a maximum
    assert float(r.error) == pytest.approx(abs(float(exact)), abs=CLOSEST_ATOL)


def test_a_joint_without_dG_is_solved_from_S():
    class Minimal:
        """Only what the module docstring asks of a joint."""
        dof, G, S, position = WRIST.dof, WRIST.G, WRIST.S, WRIST.position

    target = surface_targets(WRIST, np.array([1.3, 0.2]), 0.005)
    a, b = solve(Minimal(), target), solve(WRIST, target)
    assert str(a.reason) == "closest"
    np.testing.assert_allclose(a.position, b.position, atol=1e-12)


def test_track_in_blocks_keeps_the_coordinates_of_the_frame_by_frame_loop():
    """The first frame of a block starts a block away; a long Newton step from there must not
    land on an equivalent parametrisation turns away (the ball of Section 5 once did)."""
    from wristlib.capture import hand_in_forearm, read_capture
    from wristlib.fit import fit_sphere
    from wristlib.synth import load_truth, segment_mask

    data = Path(__file__).resolve().parents[1] / "data"
    capture = read_capture(data / "wrist_capture.csv")
    truth = load_truth(data / "wrist_capture_truth.json")
    points, valid = hand_in_forearm(capture)
    sphere = fit_sphere(points[valid])
    ball = SphereJoint(sphere.radius, G0=lie.se3(np.eye(3), sphere.center))
    targets = points[segment_mask(truth, "flexion_extension") & valid]
    blocks, loop = track(ball, targets), track(ball, targets, chunk=len(targets))
    assert np.all(blocks.converged)
    np.testing.assert_allclose(blocks.q, loop.q, atol=1e-8)
    assert np.max(np.abs(np.diff(blocks.q, axis=0))) < 0.5


def test_options_that_would_certify_anything_are_refused():
    target = surface_targets(WRIST, np.array([1.3, 0.2]), 0.0)
    with pytest.raises(WristlibError, match="normal_tol is the sine"):
        solve(WRIST, target, normal_tol=10.0)
    with pytest.raises(WristlibError, match="at most 1000000"):
        grid_guess(WRIST, target, samples=3000)
    with pytest.raises(WristlibError, match="a joint object, e.g. EllipsoidJoint"):
        solve(EllipsoidJoint, target)
    with pytest.raises(WristlibError, match="IKResult"):
        ik.signed_error(WRIST, None, target)
    all_missing = np.full((4, 3), np.nan)
    with pytest.raises(WristlibError, match="chunk"):
        track(WRIST, all_missing, nan_policy="omit", chunk=-3)
    with pytest.raises(WristlibError, match="q0"):
        track(WRIST, all_missing, nan_policy="omit", q0="abc")


def test_signed_error_has_no_side_for_a_missing_target():
    target = surface_targets(WRIST, np.array([1.3, 0.2]), 0.003)
    result = solve(WRIST, target)
    assert np.isnan(ik.signed_error(WRIST, result, np.full(3, np.nan)))


def test_track_does_not_depend_on_how_the_frames_are_batched(monkeypatch):
    """The vectorised solves see the frames in batches; other batch sizes take other
    SIMD paths through the joint's arithmetic, and must give the same answers."""
    targets, _ = flexion_targets(300)
    whole = track(WRIST, targets)
    monkeypatch.setattr(ik.tracking, "_TRACK_BATCH", 7)  # the batch size of track
    batched = track(WRIST, targets)
    assert np.all(whole.converged) and np.all(batched.converged)
    np.testing.assert_allclose(batched.q, whole.q, atol=1e-10)
