"""Tests of wristlib.joints: eqs. (13)–(23) and the joint Jacobian of eq. (29)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wristlib import lie
from wristlib.errors import WristlibError
from wristlib.joints import (
    ELLIPSE_ORIENTATIONS,
    ELLIPSOID_ORIENTATIONS,
    NEUTRAL_Q,
    SPHERE_ORIENTATIONS,
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    HingeJoint,
    SimbodyEllipsoidJoint,
    SphereJoint,
    circle,
    ellipse,
    ellipse_normal_angle,
    ellipsoid,
    hinge,
    polar_direction,
    scaled_point_angle,
    scaled_point_angle_as_printed,
    sphere,
    sphere_rotation_as_printed,
    wrist_angles,
    wrist_q,
)

RADII = (0.110, 0.0773, 0.0614)  # the paper's fitted wrist, Section 3.3, in metres
rng = np.random.default_rng(20090101)
# A fixed rigid G0 for eq. (19): a rotation about a skew axis and an offset of a few cm.
G0 = lie.exp_se3(np.array([0.3, -0.5, 0.8, 0.02, -0.01, 0.05]))


def all_joints(G0=None):
    """One of every joint and convention, with the wrist's radii where radii are needed."""
    joints = [HingeJoint(G0=G0), CircleJoint(0.05, G0=G0), SphereJoint(0.0, G0=G0),
              SphereJoint(0.07, G0=G0), SphereJoint(0.07, "as_printed", G0=G0),
              SimbodyEllipsoidJoint(RADII, G0=G0)]
    joints += [EllipseJoint(0.11, 0.06, o, G0=G0) for o in ELLIPSE_ORIENTATIONS]
    joints += [EllipsoidJoint(RADII, o, G0=G0) for o in ELLIPSOID_ORIENTATIONS]
    return joints


JOINTS = all_joints() + all_joints(G0)
IDS = [repr(j) for j in JOINTS]


def random_q(joint, n=64):
    return rng.uniform(-np.pi, np.pi, (n, joint.dof))


def rest_pose(joint):
    """``G_local(0)`` written out from the equations: no rotation, child at its rest point."""
    G = np.eye(4)
    if isinstance(joint, CircleJoint):
        G[0, 3] = joint.radius
    elif isinstance(joint, EllipseJoint):
        G[0, 3] = joint.a
    elif isinstance(joint, SphereJoint):
        G[2, 3] = joint.radius
    elif isinstance(joint, EllipsoidJoint | SimbodyEllipsoidJoint):
        G[2, 3] = joint.radii[2]
    return G


# ------------------------------------------------------------------------------------------
# every joint


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_G_is_in_SE3(joint):
    G = joint.G(random_q(joint))
    R = G[..., :3, :3]
    assert np.allclose(np.swapaxes(R, -1, -2) @ R, np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0, atol=1e-12)
    assert np.array_equal(G[..., 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], G[..., 3, :].shape))


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_G_at_zero_is_G0_times_rest_pose(joint):
    assert np.allclose(joint.G(np.zeros(joint.dof)), joint.G0 @ rest_pose(joint), atol=1e-15)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_dG_matches_central_differences(joint):
    q = random_q(joint, 16)
    h = 1e-6  # truncation ~h² |G'''| ≈ 1e-12, rounding ~1e-16/h = 1e-10: 1e-8 has margin
    numeric = np.stack([(joint.G(q + h * e) - joint.G(q - h * e)) / (2 * h)
                        for e in np.eye(joint.dof)], axis=-3)
    assert np.allclose(joint.dG(q), numeric, atol=1e-8)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_S_is_the_vee_of_G_inverse_dG(joint):
    q = random_q(joint, 16)
    G, dG = joint.G(q), joint.dG(q)
    expected = lie.twist_vee(lie.inv_se3(G)[..., None, :, :] @ dG)  # (n, dof, 6), eq. (29)
    assert np.allclose(joint.S(q), np.swapaxes(expected, -1, -2), atol=1e-12)


@pytest.mark.parametrize(("joint", "moved"), list(zip(all_joints(), all_joints(G0), strict=True)),
                         ids=[repr(j) for j in all_joints()])
def test_S_does_not_depend_on_G0(joint, moved):
    q = random_q(joint, 8)
    assert np.allclose(joint.S(q), moved.S(q), atol=1e-12)
    assert np.allclose(moved.G(q), G0 @ joint.G(q), atol=1e-15)
    assert not np.allclose(joint.G(q), moved.G(q))


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_S_predicts_the_motion(joint):
    """A small step dq moves the child by G(q) exp(S dq) to second order (eqs. 24, 28)."""
    q = random_q(joint, 8)
    dq = 1e-5 * rng.standard_normal(q.shape)
    predicted = joint.G(q) @ lie.exp_se3((joint.S(q) @ dq[..., None])[..., 0])
    assert np.allclose(joint.G(q + dq), predicted, atol=1e-8)  # error O(|dq|²) = 1e-10


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_position_is_the_translation(joint):
    q = random_q(joint, 8)
    assert np.array_equal(joint.position(q), joint.G(q)[..., :3, 3])


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_vectorised_over_leading_axes(joint):
    q = rng.uniform(-2, 2, (2, 3, joint.dof))
    G, dG, S = joint.G(q), joint.dG(q), joint.S(q)
    assert G.shape == (2, 3, 4, 4)
    assert dG.shape == (2, 3, joint.dof, 4, 4)
    assert S.shape == (2, 3, 6, joint.dof)
    assert joint.position(q).shape == (2, 3, 3)
    assert np.allclose(G[1, 2], joint.G(q[1, 2]))
    assert np.allclose(S[0, 1], joint.S(q[0, 1]))


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_wrong_q_shapes_raise(joint):
    with pytest.raises(WristlibError, match=rf"\(\.\.\., {joint.dof}\)"):
        joint.G(np.zeros(joint.dof + 1))
    with pytest.raises(WristlibError, match="NaN"):
        joint.S(np.full(joint.dof, np.nan))
    with pytest.raises(WristlibError):
        joint.dG("not a number")


@given(angle=arrays(float, 6, elements=st.floats(-10, 10)))
def test_axis_rotation_is_rodrigues(angle):
    from wristlib.joints.base import axis_hat

    for axis in range(3):
        assert np.allclose(lie._exp_so3_axis(axis, angle), lie.exp_so3(np.eye(3)[axis], angle))
        assert np.allclose(axis_hat(axis), lie.hat(np.eye(3)[axis]))


def test_one_variable_joints_take_a_scalar():
    joint = CircleJoint(0.05)
    assert joint.G(0.4).shape == (4, 4)
    assert joint.S(0.4).shape == (6, 1)
    assert joint.dG(0.4).shape == (1, 4, 4)
    assert np.array_equal(joint.G(0.4), joint.G([0.4]))
    with pytest.raises(WristlibError, match=r"q\[\.\.\., None\]"):
        joint.G(np.zeros(5))
    with pytest.raises(WristlibError, match="2 joint variables"):
        SphereJoint(0.1).G(0.3)


# ------------------------------------------------------------------------------------------
# bad parameters


@pytest.mark.parametrize("bad", [0.0, -0.01, np.nan, np.inf, "r", None])
def test_bad_radius_raises(bad):
    with pytest.raises(WristlibError):
        CircleJoint(bad)
    with pytest.raises(WristlibError):
        EllipseJoint(0.1, bad)
    with pytest.raises(WristlibError):
        EllipsoidJoint([0.1, bad, 0.1])
    with pytest.raises(WristlibError):
        SimbodyEllipsoidJoint([bad, 0.1, 0.1])


def test_sphere_radius_zero_is_allowed_but_negative_is_not():
    assert np.array_equal(SphereJoint(0.0).position(rng.uniform(-3, 3, (5, 2))), np.zeros((5, 3)))
    for bad in (-1e-3, np.nan):
        with pytest.raises(WristlibError):
            SphereJoint(bad)


@pytest.mark.parametrize("radii", [[0.1, 0.1], [0.1, 0.1, 0.1, 0.1], [[0.1, 0.1, 0.1]]])
def test_wrong_number_of_radii_raises(radii):
    with pytest.raises(WristlibError, match=r"shape \(3,\)"):
        EllipsoidJoint(radii)


def test_bad_orientation_and_G0_raise():
    with pytest.raises(WristlibError, match="orientation"):
        EllipsoidJoint(RADII, "tangent")
    with pytest.raises(WristlibError, match="orientation"):
        EllipseJoint(0.1, 0.05, "sphere")
    with pytest.raises(WristlibError, match="SE\\(3\\)"):
        HingeJoint(G0=np.diag([2.0, 1.0, 1.0, 1.0]))  # a scaling, like M R of Section 4.1
    with pytest.raises(WristlibError, match="4x4"):
        HingeJoint(G0=np.eye(3))


def test_no_surface_no_normal():
    with pytest.raises(WristlibError, match="no curve or surface"):
        HingeJoint().surface_normal(0.1)
    with pytest.raises(WristlibError, match="eq. 21"):
        SphereJoint(0.0).surface_normal([0.1, 0.2])


# ------------------------------------------------------------------------------------------
# the child origin lies where it should


radius = st.floats(0.01, 0.2)
angles1 = arrays(float, (8, 1), elements=st.floats(-10, 10))
angles2 = arrays(float, (8, 2), elements=st.floats(-10, 10))


@given(r=radius, q=angles1)
def test_circle_child_on_circle_and_along_normal(r, q):
    joint = CircleJoint(r)
    p = joint.position(q)
    assert np.allclose(np.linalg.norm(p, axis=-1), r, rtol=1e-12)
    assert np.allclose(p[..., 2], 0.0)
    assert np.allclose(joint.child_axis(q), p / r, atol=1e-12)
    assert np.allclose(joint.S(q)[..., 0], [0, 0, 1, 0, r, 0], atol=1e-15)


@given(q=angles1)
def test_hinge_is_a_pure_rotation_about_z(q):
    G = HingeJoint().G(q)
    assert np.array_equal(G[..., :3, 3], np.zeros((8, 3)))
    assert np.allclose(HingeJoint().S(q)[..., 0], [0, 0, 1, 0, 0, 0])


@given(a=radius, b=radius, q=angles1)
def test_ellipse_child_on_ellipse(a, b, q):
    for orientation in ELLIPSE_ORIENTATIONS:
        p = EllipseJoint(a, b, orientation).position(q)
        assert np.allclose((p[..., 0] / a) ** 2 + (p[..., 1] / b) ** 2, 1.0, rtol=1e-12)
        assert np.allclose(p[..., 2], 0.0)


@given(a=radius, b=radius, q=angles1)
def test_ellipse_orientations_do_what_they_promise(a, b, q):
    normal, radial = EllipseJoint(a, b, "normal"), EllipseJoint(a, b, "radial")
    p = radial.position(q)
    assert np.allclose(normal.child_axis(q), normal.surface_normal(q), atol=1e-12)
    assert np.allclose(radial.child_axis(q), p / np.linalg.norm(p, axis=-1, keepdims=True),
                       atol=1e-12)
    # the normal is orthogonal to the tangent dp/dq: it really is the curve's normal
    tangent = normal.dG(q)[..., 0, :3, 3]
    assert np.allclose(np.sum(normal.surface_normal(q) * tangent, axis=-1), 0.0, atol=1e-14)


def test_ellipse_as_printed_orientation_turns_by_eq_17_with_atan():
    a, b = 0.11, 0.06
    q = np.linspace(-3, 3, 61)[:, None]
    paper = EllipseJoint(a, b, "as_printed")
    expected = np.arctan(b * np.sin(q[:, 0]) / (a * np.cos(q[:, 0])))
    assert np.allclose(paper.angle(q), expected)
    # where cos q < 0, atan puts the child's axis into the ellipse: off the radial one by π
    left = np.cos(q[:, 0]) < 0
    deviation = np.abs(np.angle(np.exp(1j * (paper.angle(q) - EllipseJoint(a, b, "radial")
                                             .angle(q)))))
    assert np.allclose(deviation[left], np.pi)
    assert np.allclose(deviation[~left], 0.0, atol=1e-12)


@given(a=radius, b=radius, t=arrays(float, 16, elements=st.floats(-10, 10)))
def test_eq_17_angle_is_the_polar_angle_of_the_scaled_point(a, b, t):
    theta = scaled_point_angle(t, a, b)
    assert np.allclose(np.exp(1j * theta),
                       (a * np.cos(t) + 1j * b * np.sin(t)) / np.hypot(a * np.cos(t),
                                                                       b * np.sin(t)))
    # as printed (atan) it is the same up to a multiple of π
    printed = scaled_point_angle_as_printed(t, a, b)
    assert np.allclose(np.sin(theta - printed), 0.0, atol=1e-9)


def test_ellipse_normal_equals_scaled_angle_only_at_vertices():
    a, b = 0.11, 0.06
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    gap = np.abs(np.angle(np.exp(1j * (ellipse_normal_angle(t, a, b)
                                       - scaled_point_angle(t, a, b)))))
    at_vertex = np.isclose(np.sin(2 * t), 0.0, atol=1e-12)
    assert np.all(gap[at_vertex] < 1e-12)
    assert np.all(gap[~at_vertex] > 1e-6)
    # and with a = b (a circle) they coincide everywhere
    assert np.allclose(ellipse_normal_angle(t, a, a), scaled_point_angle(t, a, a))


@given(r=radius, q=angles2)
def test_sphere_child_on_sphere(r, q):
    for orientation in ("radial", "as_printed"):
        joint = SphereJoint(r, orientation, G0=G0)
        local = lie.inv_se3(G0) @ joint.G(q)  # undo G0 (eq. 19) to get G_local
        assert np.allclose(np.linalg.norm(local[..., :3, 3], axis=-1), r, rtol=1e-12)


@given(r=radius, q=angles2)
def test_sphere_radial_axis_is_along_the_translation(r, q):
    joint = SphereJoint(r)
    assert np.allclose(joint.child_axis(q) * r, joint.position(q), atol=1e-14)
    assert np.allclose(joint.child_axis(q), joint.surface_normal(q), atol=1e-12)


def test_sphere_as_printed_axis_does_not_follow_the_translation():
    """Eqs. (20)–(22): no column of Rx(θ) Rz(φ) stays along p^sphere (erratum)."""
    q = rng.uniform([0.2, -1.0], [1.4, 1.0], (50, 2))
    joint = SphereJoint(1.0, "as_printed")
    R, p = joint.rotation(q), joint.position(q)
    along = np.abs(np.einsum("nij,ni->nj", R, p))  # |cos| of each child axis with p
    assert np.all(along.max(axis=-1) < 1 - 1e-3)


radii3 = st.tuples(radius, radius, radius)


@given(radii=radii3, q=angles2)
def test_ellipsoid_child_on_ellipsoid_and_conventions(radii, q):
    M = np.array(radii)
    for orientation in ELLIPSOID_ORIENTATIONS:
        joint = EllipsoidJoint(M, orientation, G0=G0)
        local = lie.inv_se3(G0) @ joint.G(q)
        p = local[..., :3, 3]
        assert np.allclose(np.sum((p / M) ** 2, axis=-1), 1.0, rtol=1e-12)
        z = local[..., :3, 2]  # the child's axis in the joint frame
        if orientation == "normal":
            n = (p / M**2) / np.linalg.norm(p / M**2, axis=-1, keepdims=True)
            assert np.allclose(z, n, atol=1e-10)
        elif orientation == "radial":
            assert np.allclose(z, p / np.linalg.norm(p, axis=-1, keepdims=True), atol=1e-10)
        elif orientation == "sphere":
            assert np.allclose(M * z, p, atol=1e-12)  # the unscaled point, scaled by M
        else:
            paper_R = (lie.exp_so3([1.0, 0, 0], np.arctan(M[1] * np.sin(q[:, 0])
                                                         / (M[0] * np.cos(q[:, 0]))))
                       @ lie.exp_so3([0, 0, 1.0], np.arctan(M[1] * np.sin(q[:, 1])
                                                           / (M[0] * np.cos(q[:, 1])))))
            assert np.allclose(local[..., :3, :3], paper_R, atol=1e-10)


@given(r=radius, q=angles2)
def test_on_a_sphere_three_conventions_agree(r, q):
    Gs = [EllipsoidJoint([r, r, r], o).G(q) for o in ("normal", "radial", "sphere")]
    assert np.allclose(Gs[0], Gs[1], atol=1e-12)
    assert np.allclose(Gs[0], Gs[2], atol=1e-12)
    assert np.allclose(Gs[0], SphereJoint(r).G(q), atol=1e-12)


def test_normal_convention_x_axis_is_tangent():
    joint = EllipsoidJoint(RADII)
    q = rng.uniform([0.1, -3], [3.0, 3], (100, 2))
    x = joint.rotation(q)[..., :, 0]
    meridian = joint.dG(q)[..., 0, :3, 3]
    assert np.allclose(x, meridian / np.linalg.norm(meridian, axis=-1, keepdims=True))


def test_as_printed_convention_flips_at_the_wrist_rest_pose():
    """atan in eq. (23): the child frame turns by π between θ = π/2 - ε and π/2 + ε."""
    joint = EllipsoidJoint(RADII, "as_printed")
    eps = 1e-6
    below = joint.child_axis(NEUTRAL_Q - [eps, 0])
    above = joint.child_axis(NEUTRAL_Q + [eps, 0])
    assert np.dot(below, above) < -0.999
    # while the position moves continuously
    assert np.allclose(joint.position(NEUTRAL_Q - [eps, 0]),
                       joint.position(NEUTRAL_Q + [eps, 0]), atol=1e-6)


def test_neutral_pose_is_on_the_x_axis():
    joint = EllipsoidJoint(RADII)
    assert np.allclose(joint.position(NEUTRAL_Q), [RADII[0], 0, 0], atol=1e-15)
    assert np.allclose(joint.child_axis(NEUTRAL_Q), [1, 0, 0], atol=1e-15)
    # phi moves the child along y (flexion–extension), theta along z (abduction–adduction)
    dp = joint.dG(NEUTRAL_Q)[:, :3, 3]
    assert np.allclose(dp, [[0, 0, -RADII[2]], [0, RADII[1], 0]], atol=1e-15)


@given(radii=radii3, q=arrays(float, (8, 2), elements=st.floats(0.01, 3.13)))
def test_q_from_position_inverts_position(radii, q):
    joint = EllipsoidJoint(radii, G0=G0)
    q[:, 1] = (q[:, 1] - 1.57) * 2  # φ in (-π, π)
    back = joint.q_from_position(joint.position(q))
    assert np.allclose(back, q, atol=1e-9)
    # and a point off the surface lands on the same scaled ray
    far = G0[:3, :3] @ (3.0 * (lie.inv_se3(G0) @ joint.G(q))[..., :3, 3][..., None]) \
        + G0[:3, 3, None]
    assert np.allclose(joint.q_from_position(far[..., 0]), q, atol=1e-9)


def test_q_from_position_rejects_bad_points():
    joint = EllipsoidJoint(RADII)
    with pytest.raises(WristlibError, match="centre"):
        joint.q_from_position([0.0, 0.0, 0.0])
    with pytest.raises(WristlibError, match=r"\(\.\.\., 3\)"):
        joint.q_from_position([1.0, 2.0])
    with pytest.raises(WristlibError, match="zero-radius"):
        SphereJoint(0.0).q_from_position([1.0, 0.0, 0.0])


def test_polar_direction_is_unit_and_matches_eq_22():
    q = rng.uniform(-4, 4, (20, 2))
    u = polar_direction(q)
    assert np.allclose(np.linalg.norm(u, axis=-1), 1.0)
    assert np.allclose(SphereJoint(0.07).position(q), 0.07 * u)


# ------------------------------------------------------------------------------------------
# Simbody's convention


@given(q=arrays(float, (8, 3), elements=st.floats(-3, 3)))
def test_simbody_child_origin_is_scaled_child_z(q):
    joint = SimbodyEllipsoidJoint(RADII)
    R, p = joint.rotation(q), joint.position(q)
    assert np.allclose(p, np.array(RADII) * R[..., :, 2], atol=1e-15)
    assert np.allclose(np.sum((p / RADII) ** 2, axis=-1), 1.0)


def test_simbody_is_the_sphere_convention_plus_a_spin():
    simbody = SimbodyEllipsoidJoint(RADII)
    sphere = EllipsoidJoint(RADII, "sphere")
    q = rng.uniform(-1.2, 1.2, (40, 3))
    q2 = sphere.q_from_position(simbody.position(q))
    assert np.allclose(sphere.position(q2), simbody.position(q), atol=1e-14)
    assert np.allclose(sphere.child_axis(q2), simbody.child_axis(q), atol=1e-12)
    # the remaining difference is a rotation about that common z axis only
    relative = np.swapaxes(sphere.rotation(q2), -1, -2) @ simbody.rotation(q)
    assert np.allclose(relative[..., :, 2], [0, 0, 1], atol=1e-12)


def test_simbody_axis_is_not_the_normal():
    q = rng.uniform(-0.8, 0.8, (40, 3))
    deviation = SimbodyEllipsoidJoint(RADII).normal_deviation(q)
    assert np.max(deviation) > np.radians(5)
    # on the axes (q1 = q2 = 0) it is the normal
    assert np.allclose(SimbodyEllipsoidJoint(RADII).normal_deviation([0, 0, 0.7]), 0, atol=1e-12)


def test_wrist_angles_match_the_synthetic_capture_parametrisation():
    """data/wrist_capture_truth.json: u = (cos δ cos φ, cos δ sin φ, sin δ)."""
    flexion = rng.uniform(-1.2, 1.0, 30)
    deviation = rng.uniform(-0.4, 0.3, 30)
    q = wrist_q(flexion, deviation)
    expected = np.stack([np.cos(deviation) * np.cos(flexion),
                         np.cos(deviation) * np.sin(flexion), np.sin(deviation)], axis=-1)
    assert np.allclose(polar_direction(q), expected)
    back = wrist_angles(q)
    assert np.allclose(back[0], flexion) and np.allclose(back[1], deviation)
    assert np.allclose(wrist_q(0.0, 0.0), NEUTRAL_Q)


# ------------------------------------------------------------------------------------------
# the figures draw what the joints compute


def test_figures_and_animation_build():
    from wristlib.figures import joints as figures

    for make in (figures.figure5, figures.figure6, figures.figure7, figures.figure8,
                 figures.conventions_figure):
        assert len(make().axes) >= 1
    html = figures.circumduction_animation(n_frames=3).to_jshtml()
    assert html.count("data:image/png;base64") == 3  # embedded frames: plays offline
    with pytest.raises(ValueError, match="between 2 and 40"):
        figures.circumduction_animation(n_frames=100)


def test_circumduction_reaches_the_ends_of_both_ranges():
    from wristlib.figures.joints import (
        WRIST_DEVIATION_RANGE,
        WRIST_FLEXION_RANGE,
        circumduction_q,
    )

    flexion, deviation = wrist_angles(circumduction_q(4))  # s = 0, 90, 180, 270 degrees
    assert np.allclose(flexion[[0, 2]], WRIST_FLEXION_RANGE[::-1])
    assert np.allclose(deviation[[3, 1]], WRIST_DEVIATION_RANGE)


def test_repr_names_the_parameters_and_a_placed_joint():
    placed = lie.se3(np.eye(3), [0.01, 0.0, 0.0])
    assert repr(HingeJoint()) == "HingeJoint()"
    assert repr(HingeJoint(G0=placed)) == "HingeJoint(G0=...)"
    assert repr(CircleJoint(0.05, G0=placed)).endswith(", G0=...)")


# ------------------------------------------------------------------------------------------
# the free functions check their arguments as the joints do


@pytest.mark.parametrize("q", [[1.0, 2.0, 3.0], 0.5, [0.5], np.zeros((4, 3)), np.zeros((2, 0))])
def test_polar_direction_needs_theta_phi_pairs(q):
    """[1, 2, 3] used θ = 1, φ = 2 and dropped the 3; 0.5 and [0.5] gave an IndexError."""
    with pytest.raises(WristlibError, match=r"shape \(\.\.\., 2\)"):
        polar_direction(q)


def test_polar_direction_and_wrist_functions_refuse_what_is_not_numbers():
    with pytest.raises(WristlibError, match="q must be an array of numbers"):
        polar_direction("ab")
    with pytest.raises(WristlibError, match="flexion must be an array of numbers"):
        wrist_q("a", 0.0)
    with pytest.raises(WristlibError, match="do not broadcast"):
        wrist_q(np.zeros(3), np.zeros(4))
    with pytest.raises(WristlibError, match="q must be an array of numbers"):
        wrist_angles("ab")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning: complex is refused, not cast
        with pytest.raises(WristlibError, match="real"):
            polar_direction(np.array([1.0, 0.5]) + 0j)
        with pytest.raises(WristlibError, match="real"):
            EllipsoidJoint(RADII).G(np.array([1.0 + 1j, 0.0]))


@pytest.mark.parametrize("f", [scaled_point_angle, scaled_point_angle_as_printed,
                               ellipse_normal_angle])
@pytest.mark.parametrize(("a", "b", "match"), [
    (0.0, 1.0, "a must be a finite number > 0"),
    (-1.0, 1.0, "a must be a finite number > 0"),
    (1.0, 0.0, "b must be a finite number > 0"),
    (1.0, -2.0, "b must be a finite number > 0"),
    ("a", 1.0, "a must be a finite number"),
    ([1.0, 2.0], 1.0, "a must be a finite number"),
    (1.0, None, "b must be a finite number"),
    (1.0, np.nan, "b must be a finite number"),
])
def test_angle_functions_need_positive_semi_axes(f, a, b, match):
    """a = 0 or a < 0 gave an angle (±π/2, or the mirrored quadrant) of no ellipse."""
    with pytest.raises(WristlibError, match=match):
        f(0.5, a, b)


def test_angle_functions_refuse_a_theta_that_is_not_numbers():
    with pytest.raises(WristlibError, match="theta must be an array of numbers"):
        scaled_point_angle("x", 2.0, 1.0)
    with pytest.raises(WristlibError, match="theta must be real"):
        ellipse_normal_angle(np.array([0.5 + 1j]), 2.0, 1.0)


def test_axis_deviations_find_the_axis_along_the_normal():
    q = np.array([[np.pi / 2 - 0.2, 0.4], [np.pi / 2 + 0.1, -0.7]])
    normal_joint = EllipsoidJoint(RADII)
    angles = normal_joint.axis_deviations(q)
    assert angles.shape == (2, 6)
    np.testing.assert_allclose(angles[:, 4], 0.0, atol=1e-7)  # +z is the normal
    np.testing.assert_allclose(angles[:, 5], np.pi, atol=1e-7)
    np.testing.assert_allclose(angles[:, :4], np.pi / 2, atol=1e-7)
    np.testing.assert_allclose(angles[:, 4], normal_joint.normal_deviation(q), atol=1e-7)


# --- the functions of the equations --------------------------------------------------------


def equation_functions():
    """Each public function of eqs. (13)–(23) beside the joint that applies ``G0`` to it."""
    pairs = [(hinge, HingeJoint()), (lambda q: circle(q, 0.05), CircleJoint(0.05))]
    pairs += [(lambda q, o=o: ellipse(q, 0.11, 0.06, o), EllipseJoint(0.11, 0.06, o))
              for o in ELLIPSE_ORIENTATIONS]
    pairs += [(lambda q, o=o: sphere(q, 0.07, o), SphereJoint(0.07, o))
              for o in SPHERE_ORIENTATIONS]
    pairs += [(lambda q, o=o: ellipsoid(q, RADII, o), EllipsoidJoint(RADII, o))
              for o in ELLIPSOID_ORIENTATIONS]
    return pairs


@pytest.mark.parametrize("index", range(len(equation_functions())))
def test_each_equation_function_is_its_joint_before_G0(index):
    function, joint = equation_functions()[index]
    q = rng.uniform(0.2, 1.3, size=(7, joint.dof))
    # The same kernel: bit for bit, and G0 moves it rigidly (eq. 19).
    np.testing.assert_array_equal(function(q), joint.G(q))
    moved = type(joint)(*_params(joint), G0=G0)
    np.testing.assert_allclose(moved.G(q), G0 @ function(q), atol=1e-15)


def _params(joint):
    if isinstance(joint, CircleJoint):
        return (joint.radius,)
    if isinstance(joint, EllipseJoint):
        return (joint.a, joint.b, joint.orientation)
    if isinstance(joint, SphereJoint):
        return (joint.radius, joint.orientation)
    if isinstance(joint, EllipsoidJoint):
        return (joint.radii, joint.orientation)
    return ()


def test_eq_20_is_the_rotation_of_the_as_printed_sphere_joint():
    q = rng.uniform(-1.0, 1.0, size=(5, 2))
    np.testing.assert_array_equal(sphere_rotation_as_printed(q),
                                  SphereJoint(0.0, "as_printed").rotation(q))
    expected = lie.exp_so3([1.0, 0, 0], q[:, 0]) @ lie.exp_so3([0, 0, 1.0], q[:, 1])
    np.testing.assert_allclose(sphere_rotation_as_printed(q), expected, atol=1e-15)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: hinge([0.1, 0.2]), r"shape \(\.\.\., 1\)"),
    (lambda: circle(0.1, -1.0), "radius must be a finite number > 0"),
    (lambda: ellipse(0.1, 0.1, 0.05, "paper"), "orientation must be one of"),
    (lambda: sphere([0.1, 0.2], -0.01), "radius must be a finite number >= 0"),
    (lambda: sphere([0.1, 0.2], 0.05, "normal"), "orientation must be one of"),
    (lambda: ellipsoid([0.1, np.nan], RADII), "NaN"),
    (lambda: ellipsoid([0.1, 0.2], RADII[:2]), r"shape \(3,\)"),
    (lambda: sphere_rotation_as_printed(0.3), "2 joint variables"),
])
def test_equation_functions_check_their_arguments(call, match):
    with pytest.raises(WristlibError, match=match):
        call()
