"""Twists and their recursion along a chain, eqs. (24)–(28) (wristlib.chain)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wristlib import chain, lie
from wristlib.errors import WristlibError
from wristlib.joints import EllipsoidJoint, SimbodyEllipsoidJoint, SphereJoint, wrist_q

RADII = (0.110, 0.0773, 0.0614)
G0 = lie.exp_se3(np.array([0.1, 0.2, -0.3, 0.12, 0.02, 0.0]))
WRIST = EllipsoidJoint(RADII, G0=G0)
twists = st.lists(st.floats(-3, 3), min_size=6, max_size=6).map(np.array)


def forearm_motion(t):
    """A forearm pose that turns and slides in the laboratory, (n, 4, 4)."""
    xi = np.stack([0.8 * np.sin(t), 0.3 * t, 0.5 * np.cos(2 * t),
                   0.2 * t, -0.1 + 0 * t, 0.05 * t**2], axis=-1)
    return lie.exp_se3(xi)


def wrist_motion(t):
    """Flexion–extension with some deviation, and its rates."""
    q = wrist_q(1.1 * np.sin(2 * t), 0.2 * np.sin(3 * t))
    q_dot = np.stack([-0.6 * np.cos(3 * t), 2.2 * np.cos(2 * t)], axis=-1)
    return q, q_dot


@given(xi=twists, base=twists, t=st.floats(-2, 2))
def test_body_twist_of_a_constant_twist_motion(xi, base, t):
    """T(t) = T₀ e^{ξ̂t} has Ṫ = T ξ̂, so eq. (24) returns ξ at every t."""
    T = lie.exp_se3(base) @ lie.exp_se3(xi, t)
    np.testing.assert_allclose(chain.body_twist(T, T @ lie.twist_hat(xi)), xi, atol=1e-9)


@given(xi=twists, base=twists)
def test_body_twist_trajectory_is_exact_for_constant_twists(xi, base):
    xi = xi / max(1.0, np.linalg.norm(xi[:3]))  # below half a turn between samples
    t = np.linspace(0.0, 1.0, 11)
    T = lie.exp_se3(base) @ lie.exp_se3(np.outer(t, xi))
    np.testing.assert_allclose(chain.body_twist_trajectory(T, t), np.tile(xi, (11, 1)),
                               atol=1e-9)


def test_body_twist_trajectory_is_second_order_inside():
    errors = []
    for n in (201, 401, 801):
        t = np.linspace(0, 1, n)
        T = forearm_motion(t)
        # the reference: a central difference with a step far below the sampling step
        h = 1e-6
        Td = (forearm_motion(t + h) - forearm_motion(t - h)) / (2 * h)
        exact = chain.body_twist(T, Td)
        errors.append(np.abs(chain.body_twist_trajectory(T, t) - exact)[1:-1].max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    # halving the step divides the error by four (order 2); 3.5 leaves room for the
    # higher-order terms at these steps, and order 1 would give 2
    assert np.all(ratios > 3.5), ratios


@given(G=twists, xi=twists)
def test_transport_is_conjugation(G, xi):
    """Eq. (25)'s first term: Ad_{G⁻¹} ξ equals (G⁻¹ ξ̂ G)^∨."""
    g = lie.exp_se3(G)
    explicit = lie.twist_vee(lie.inv_se3(g) @ lie.twist_hat(xi) @ g)
    np.testing.assert_allclose(chain.transport(g, xi), explicit, atol=1e-10)


def test_transport_keeps_a_point_velocity():
    """The child's origin moves with the parent: its velocity is the same seen from both."""
    g = lie.exp_se3(np.array([0.3, -0.2, 0.5, 0.05, 0.01, -0.02]))
    xi = np.array([0.4, 0.1, -0.7, 0.2, -0.3, 0.1])
    child = chain.transport(g, xi)
    # parent-frame velocity of the child's origin: ω × p + v, resolved in the child's axes
    R, p = g[:3, :3], g[:3, 3]
    np.testing.assert_allclose(child[3:], R.T @ (np.cross(xi[:3], p) + xi[3:]), atol=1e-15)
    np.testing.assert_allclose(child[:3], R.T @ xi[:3], atol=1e-15)


@pytest.mark.parametrize("joint", [WRIST, SphereJoint(0.0456, G0=G0),
                                   SimbodyEllipsoidJoint(RADII)], ids=repr)
def test_joint_twist_is_G_inverse_G_dot(joint):
    """Eqs. (27)–(28): S(q) q̇ = (G⁻¹ Σ_k ∂G/∂q_k q̇_k)^∨."""
    rng = np.random.default_rng(27)
    q = rng.uniform(0.3, 2.8, (20, joint.dof))
    q_dot = rng.normal(size=(20, joint.dof))
    G_dot = np.einsum("nkij,nk->nij", joint.dG(q), q_dot)
    np.testing.assert_allclose(chain.joint_twist(joint, q, q_dot),
                               chain.body_twist(joint.G(q), G_dot), atol=1e-12)


def test_forearm_to_hand_recursion_matches_differentiating_the_hand_pose():
    """Eq. (26) against eq. (24) applied to T_hand = T_forearm G(q) (eq. 8) numerically."""
    t = np.linspace(0.0, 2.0, 4001)
    T_f = forearm_motion(t)
    q, q_dot = wrist_motion(t)
    h = 1e-6
    V_f = chain.body_twist(T_f, (forearm_motion(t + h) - forearm_motion(t - h)) / (2 * h))
    state = chain.chain_kinematics(T_f, V_f, [WRIST], [q], [q_dot])
    np.testing.assert_allclose(state.poses[1], T_f @ WRIST.G(q), atol=1e-15)
    q_p, _ = wrist_motion(t + h)
    q_m, _ = wrist_motion(t - h)
    T_h_dot = (forearm_motion(t + h) @ WRIST.G(q_p) - forearm_motion(t - h) @ WRIST.G(q_m))
    V_h = chain.body_twist(state.poses[1], T_h_dot / (2 * h))
    # central differences with h = 1e-6 on O(1) quantities: ~1e-9 accurate
    np.testing.assert_allclose(state.twists[1], V_h, atol=1e-8)
    np.testing.assert_allclose(chain.child_twist(V_f, WRIST, q, q_dot), state.twists[1],
                               atol=1e-15)


def test_two_joint_chain():
    """Two joints in series: the recursion applied twice equals the twist of the product."""
    t = np.linspace(0, 1, 5)
    inner = SphereJoint(0.03)
    outer = EllipsoidJoint(RADII, G0=G0)
    qa, qad = wrist_motion(t)
    qb, qbd = wrist_motion(t + 0.3)
    base = forearm_motion(t)
    state = chain.chain_kinematics(base, np.zeros((5, 6)), [inner, outer], [qa, qb],
                                   [qad, qbd])
    h = 1e-6

    def pose(s):
        return (inner.G(wrist_motion(s)[0]) @ outer.G(wrist_motion(s + 0.3)[0]))

    T_dot = base @ (pose(t + h) - pose(t - h)) / (2 * h)
    np.testing.assert_allclose(state.twists[2], chain.body_twist(state.poses[2], T_dot),
                               atol=1e-8)
    assert len(state.poses) == len(state.twists) == 3


def test_bad_input():
    T = np.eye(4)
    with pytest.raises(WristlibError, match="not the derivative"):
        chain.body_twist(T, np.eye(4))  # last row not zero
    with pytest.raises(WristlibError, match="rigid"):
        chain.body_twist(2 * T, np.zeros((4, 4)))
    with pytest.raises(WristlibError, match="NaN"):
        chain.transport(T, [np.nan, 0, 0, 0, 0, 0])
    with pytest.raises(WristlibError, match=r"\(\.\.\., 6\)"):
        chain.transport(T, [0, 0, 0])
    with pytest.raises(WristlibError, match="increase"):
        chain.body_twist_trajectory(np.stack([T, T, T]), [0.0, 1.0, 1.0])
    with pytest.raises(WristlibError, match="one time per pose"):
        chain.body_twist_trajectory(np.stack([T, T]), [0.0])
    with pytest.raises(WristlibError, match="n >= 2"):
        chain.body_twist_trajectory(T[None], [0.0])
    with pytest.raises(WristlibError, match="one entry per joint"):
        chain.chain_kinematics(T, np.zeros(6), [WRIST], [], [])
    with pytest.raises(WristlibError, match="rates"):
        chain.joint_twist(WRIST, [1.0, 0.0], [1.0])
    assert issubclass(WristlibError, ValueError)


@given(axis=st.lists(st.floats(-1, 1), min_size=3, max_size=3),
       point=st.lists(st.floats(-0.2, 0.2), min_size=3, max_size=3),
       pitch=st.floats(-0.1, 0.1), rate=st.floats(0.1, 5))
def test_screw_axis_recovers_axis_point_and_pitch(axis, point, pitch, rate):
    w = np.array(axis)
    if np.linalg.norm(w) < 0.1:
        w = w + np.array([0.0, 0.0, 1.0])
    w = w / np.linalg.norm(w)
    c = np.array(point)
    twist = rate * np.concatenate([w, -np.cross(w, c) + pitch * w])
    direction, foot, h = chain.screw_axis(twist)
    np.testing.assert_allclose(direction, w, atol=1e-12)
    np.testing.assert_allclose(foot, c - np.dot(c, w) * w, atol=1e-12)  # nearest the origin
    assert h == pytest.approx(pitch, abs=1e-12)


def test_screw_axes_of_the_wrist():
    """A ball joint turns about its centre; the ellipsoid's flexion axis moves (Section 1)."""
    ball = SphereJoint(0.0456)
    ellipsoid = EllipsoidJoint(RADII)
    q = wrist_q(np.radians([-70.0, 0.0, 60.0]), 0.0)
    _, c, h = chain.screw_axis(ball.S(q)[..., 1])
    np.testing.assert_allclose(c, [[0, 0, -0.0456]] * 3, atol=1e-15)
    np.testing.assert_allclose(h, 0.0, atol=1e-15)
    _, c, _ = chain.screw_axis(ellipsoid.S(q)[..., 1])
    a, b = RADII[0], RADII[1]
    # at neutral the flexion axis passes through the centre of curvature of the y-x section
    assert np.linalg.norm(c[1]) == pytest.approx(b**2 / a, rel=1e-12)
    assert np.linalg.norm(c[0]) > 2 * b**2 / a and np.linalg.norm(c[2]) > 2 * b**2 / a
    d, c, h = chain.screw_axis(np.array([0, 0, 0, 1.0, 0, 0]))
    assert np.all(np.isnan(d)) and np.all(np.isnan(c)) and h == np.inf


# --------------------------------------------------------------------------------------------
# frames that do not match, and arguments that are not what they should be


def test_chain_kinematics_refuses_base_pose_and_twist_with_different_frame_counts():
    """3 base poses with 2 base twists gave 3-frame poses and 2-frame twists."""
    with pytest.raises(WristlibError, match=r"base_pose \(3,\), base_twist \(2,\)"):
        chain.chain_kinematics(np.stack([np.eye(4)] * 3), np.zeros((2, 6)), [WRIST],
                               [[1.5, 0.0]], [[0.0, 0.0]])


def test_chain_kinematics_refuses_q_dot_broadcast_against_q():
    """A q_dot of 1 frame against a q of 5 was broadcast silently."""
    q = np.zeros((5, 2)) + [1.5, 0.0]
    with pytest.raises(WristlibError, match=r"q\[0\] \(5,\), q_dot\[0\] \(1,\)"):
        chain.chain_kinematics(np.eye(4), np.zeros(6), [WRIST], [q], [np.zeros((1, 2))])
    with pytest.raises(WristlibError, match=r"base_pose \(3,\).*q\[0\] \(4,\)"):
        chain.chain_kinematics(np.stack([np.eye(4)] * 3), np.zeros((3, 6)), [WRIST],
                               [np.zeros((4, 2))], [np.zeros((4, 2))])


def test_chain_kinematics_repeats_an_input_given_once_for_every_frame():
    """A single base pose (no leading axes) holds for every frame; all links get 5 frames."""
    t = np.linspace(0, 1, 5)
    q, q_dot = wrist_motion(t)
    base = forearm_motion(np.array(0.3))
    state = chain.chain_kinematics(base, np.zeros(6), [WRIST], [q], [q_dot])
    assert [p.shape for p in state.poses] == [(5, 4, 4)] * 2
    assert [v.shape for v in state.twists] == [(5, 6)] * 2
    np.testing.assert_array_equal(state.poses[0], np.broadcast_to(base, (5, 4, 4)))
    np.testing.assert_allclose(state.twists[1], chain.child_twist(np.zeros(6), WRIST, q, q_dot),
                               atol=1e-15)
    state.poses[0][0, 0, 0] = 2.0  # a copy, not a read-only view of the base pose
    assert base[0, 0] != 2.0


def test_body_twist_and_transport_refuse_frames_that_do_not_broadcast():
    with pytest.raises(WristlibError, match=r"T \(3,\), T_dot \(2,\)"):
        chain.body_twist(np.stack([np.eye(4)] * 3), np.zeros((2, 4, 4)))
    with pytest.raises(WristlibError, match=r"G \(3,\), twist \(2,\)"):
        chain.transport(np.stack([np.eye(4)] * 3), np.zeros((2, 6)))


@pytest.mark.parametrize(("joint", "match"), [
    (None, "joint must be a joint of wristlib.joints.*NoneType"),
    ({"dof": 2}, "joint must be a joint.*dict"),
    (EllipsoidJoint, "the class EllipsoidJoint"),
])
def test_joint_twist_refuses_what_is_not_a_joint(joint, match):
    with pytest.raises(WristlibError, match=match):
        chain.joint_twist(joint, [0.0, 0.0], [0.0, 0.0])


def test_chain_kinematics_refuses_bad_joint_lists():
    T, v = np.eye(4), np.zeros(6)
    with pytest.raises(WristlibError, match="joints must be a sequence"):
        chain.chain_kinematics(T, v, None, None, None)
    with pytest.raises(WristlibError, match=r"joints\[0\] must be a joint.*str"):
        chain.chain_kinematics(T, v, ["x"], [[0, 0]], [[0, 0]])
    with pytest.raises(WristlibError, match=r"q\[0\] does not suit joints\[0\]"):
        chain.chain_kinematics(T, v, [WRIST], [[0, 0, 0]], [[0, 0]])
    # a generator of joints is read once, like a list
    state = chain.chain_kinematics(T, v, (j for j in [WRIST]), [[1.5, 0]], [[0, 0]])
    assert len(state.poses) == 2


@pytest.mark.parametrize("tiny", [np.nan, -1.0, np.inf, "a", None])
def test_screw_axis_tiny_must_be_finite_and_non_negative(tiny):
    with pytest.raises(WristlibError, match="tiny"):
        chain.screw_axis(np.ones(6), tiny=tiny)
