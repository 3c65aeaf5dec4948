"""The two-axis wrist as a joint (wristlib.joints.TwoAxisJoint): G, dG, S, position."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wristlib import ik, lie
from wristlib.errors import WristlibError
from wristlib.joints import TwoAxisJoint
from wristlib.synth import TWO_AXIS_OFFSET_M, TWO_AXIS_SKEW_RAD, simulate_capture


@pytest.fixture(scope="module")
def truth():
    return simulate_capture(mechanism="two_axis", duration_s=2.0)[1]


def _joint(truth, G0=None):
    return TwoAxisJoint(truth.flexion_axis_point, truth.flexion_axis, truth.deviation_axis_point,
                        truth.deviation_axis, truth.marker_rest, G0=G0)


def _vee(M):
    return np.array([M[2, 1], M[0, 2], M[1, 0], M[0, 3], M[1, 3], M[2, 3]])


def test_rest_pose_is_the_marker_at_rest_unturned(truth):
    joint = _joint(truth)
    np.testing.assert_allclose(joint.G([0.0, 0.0])[:3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(joint.position([0.0, 0.0]), truth.marker_rest, atol=1e-15)


def test_offset_and_angle_are_the_truths(truth):
    joint = _joint(truth)
    assert joint.offset == pytest.approx(TWO_AXIS_OFFSET_M, abs=1e-12)
    assert joint.axes_angle == pytest.approx(np.pi / 2 - TWO_AXIS_SKEW_RAD, abs=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.floats(-1.4, 1.4), st.floats(-1.4, 1.4))
def test_dG_and_S_agree_with_finite_differences(alpha, beta):
    joint = _joint(simulate_capture(mechanism="two_axis", duration_s=1.0)[1],
                   G0=lie.se3(lie.exp_so3(np.array([0.2, -0.1, 0.3])), np.array([0.1, 0, 0.2])))
    q, h = np.array([alpha, beta]), 1e-6
    G, dG, S = joint.G(q), joint.dG(q), joint.S(q)
    for k in range(2):
        step = np.eye(2)[k] * h
        numeric = (joint.G(q + step) - joint.G(q - step)) / (2 * h)
        np.testing.assert_allclose(dG[k], numeric, atol=1e-8)
        # eq. (29): the k-th column of S is (G^-1 dG/dq_k)^vee, in (omega, v) order
        np.testing.assert_allclose(S[:, k], _vee(lie.inv_se3(G) @ numeric), atol=1e-8)


@settings(max_examples=30, deadline=None)
@given(st.floats(-1.4, 1.4), st.floats(-1.4, 1.4), st.floats(-1.0, 1.0))
def test_flexion_keeps_the_distance_to_the_flexion_axis(alpha, beta, turn):
    """A turn about the fixed axis cannot change how far the child is from that axis."""
    joint = _joint(simulate_capture(mechanism="two_axis", duration_s=1.0)[1])
    a, c = joint.flexion_axis, joint.flexion_axis_point

    def distance(q):
        v = joint.position(q) - c
        return np.linalg.norm(v - (v @ a) * a)

    assert distance([alpha + turn, beta]) == pytest.approx(distance([alpha, beta]), abs=1e-12)


def test_the_joint_moves_the_marker_along_the_simulated_path(truth):
    joint = _joint(truth)
    from wristlib.synth import hand_path

    q = np.column_stack([truth.flexion_rad, truth.deviation_rad])
    np.testing.assert_allclose(joint.position(q), hand_path(truth), atol=1e-14)


def test_surface_normal_is_normal_and_outward(truth):
    joint = _joint(truth)
    q = np.array([[0.3, -0.2], [-0.8, 0.1], [0.0, 0.0]])
    n = joint.surface_normal(q)
    dp = joint.dG(q)[..., :3, 3]
    np.testing.assert_allclose(np.einsum("nki,ni->nk", dp, n), 0, atol=1e-14)
    outward = joint.position(q) - joint.flexion_axis_point
    assert np.all(np.sum(n * outward, axis=-1) > 0)


def test_ik_of_section5_runs_on_it_unchanged(truth):
    joint = _joint(truth)
    target = joint.position([0.5, -0.2])
    result = ik.solve(joint, target, q0=np.zeros(2))
    assert result.error < 1e-9
    np.testing.assert_allclose(result.q, [0.5, -0.2], atol=1e-7)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"flexion_axis": [0, 0, 0]}, "zero vector"),
    ({"deviation_axis": [0, 0, np.nan]}, "finite"),
    ({"marker_rest": [0.1, 0.0]}, "three"),
    ({"marker_rest": [0.0, 0.0, 0.5]}, "lies on the deviation axis"),
])
def test_bad_parameters_are_refused(kwargs, message):
    args = {"flexion_axis_point": [0, 0, 0], "flexion_axis": [0, 0, 1],
            "deviation_axis_point": [0.006, 0, 0], "deviation_axis": [0, -1, 0],
            "marker_rest": [0.11, 0, 0]} | kwargs
    if "marker_rest" in kwargs and kwargs["marker_rest"] == [0.0, 0.0, 0.5]:
        args["deviation_axis"] = [0.0, 0.0, 1.0]
        args["deviation_axis_point"] = [0.0, 0.0, 0.0]
    with pytest.raises(WristlibError, match=message):
        TwoAxisJoint(**args)


def test_bad_q_is_refused(truth):
    with pytest.raises(WristlibError, match="shape"):
        _joint(truth).G([0.1, 0.2, 0.3])
