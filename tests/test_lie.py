"""Tests of wristlib.lie: eqs. (8)–(12) and the hat/vee of eq. (24)."""

from __future__ import annotations

import time
import warnings

import mpmath
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wristlib import lie
from wristlib.errors import WristlibError
from wristlib.lie import (
    adjoint,
    exp_se3,
    exp_so3,
    exp_so3_series,
    hat,
    inv_se3,
    log_se3,
    log_so3,
    se3,
    twist_hat,
    twist_vee,
    vee,
)

# Entries of size ≤ 10 keep products well inside double precision; the tolerances below are a
# few hundred ulps of the largest entry involved, what one or two 3x3 products can lose.
finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vec3 = arrays(float, 3, elements=finite)
vec6 = arrays(float, 6, elements=finite)


@st.composite
def rotation_vectors(draw, max_angle: float = 10.0, min_angle: float = 0.0):
    """A unit axis times an angle in [min_angle, max_angle]."""
    axis = draw(arrays(float, 3, elements=st.floats(-1, 1)))
    n = np.linalg.norm(axis)
    if n < 1e-3:
        axis, n = np.array([0.0, 0.0, 1.0]), 1.0
    angle = draw(st.floats(min_angle, max_angle))
    return axis / n * angle


@st.composite
def poses(draw):
    w = draw(rotation_vectors())
    p = draw(arrays(float, 3, elements=st.floats(-2, 2)))
    return se3(exp_so3(w), p)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


AXES = [unit(a) for a in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, -2, 0.5],
                          [-0.3, 0.1, -0.9], [1e-9, 1, 0])]
HARD_ANGLES = [0.0, 1e-12, 1e-8, 1e-4, 0.1 - 1e-12, 0.1, 0.1 + 1e-12, 1.0, np.pi / 2,
               np.pi - 1e-4, np.pi - 1e-6, np.pi - 1e-9, np.pi]


# --------------------------------------------------------------------------------------------
# hat / vee, eq. (11)


@given(vec3, vec3)
def test_hat_is_the_cross_product(w, v):
    assert np.allclose(hat(w) @ v, np.cross(w, v), atol=1e-12)


@given(vec3)
def test_hat_is_skew_and_vee_inverts_it(w):
    W = hat(w)
    assert np.array_equal(W, -W.T)
    assert np.array_equal(vee(W), w)


def test_hat_matches_eq_11_entry_by_entry():
    w1, w2, w3 = 2.0, 3.0, 5.0
    expected = np.array([[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]])
    assert np.array_equal(hat([w1, w2, w3]), expected)


def test_vee_averages_rounding_noise():
    W = hat([1.0, 2.0, 3.0])
    W[0, 1] += 1e-12  # not exactly skew: vee takes the skew part
    assert np.allclose(vee(W), [1.0, 2.0, 3.0], atol=1e-12)


def test_vee_rejects_a_symmetric_matrix():
    with pytest.raises(WristlibError, match="skew"):
        vee(np.eye(3))


@given(vec6)
def test_twist_hat_and_vee_are_inverse(xi):
    X = twist_hat(xi)
    assert np.array_equal(X[3], np.zeros(4))
    assert np.array_equal(X[:3, :3], hat(xi[:3]))
    assert np.array_equal(X[:3, 3], xi[3:])
    assert np.array_equal(twist_vee(X), xi)


def test_twist_vee_rejects_a_pose():
    with pytest.raises(WristlibError, match="zero last row"):
        twist_vee(np.eye(4))


# --------------------------------------------------------------------------------------------
# SO(3): eqs. (10) and (12)


@given(rotation_vectors())
def test_exp_so3_is_a_rotation(w):
    R = exp_so3(w)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert np.isclose(np.linalg.det(R), 1.0, atol=1e-14)


@given(rotation_vectors())
def test_exp_so3_matches_the_matrix_exponential(w):
    # scipy's Padé expm is an independent route to e^{ω̂} (eq. 10)
    assert np.allclose(exp_so3(w), scipy.linalg.expm(hat(w)), atol=1e-13)


@given(rotation_vectors())
def test_exp_so3_fixes_its_axis(w):
    assert np.allclose(exp_so3(w) @ w, w, atol=1e-13)


@given(rotation_vectors(max_angle=np.pi - 1e-9))
def test_log_so3_inverts_exp_below_pi(w):
    assert np.allclose(log_so3(exp_so3(w)), w, atol=1e-12)


@given(rotation_vectors(max_angle=30.0))
def test_exp_inverts_log_for_any_angle(w):
    R = exp_so3(w)
    v = log_so3(R)
    assert np.linalg.norm(v) <= np.pi + 1e-15
    assert np.allclose(exp_so3(v), R, atol=1e-13)


@pytest.mark.parametrize("angle", HARD_ANGLES)
@pytest.mark.parametrize("axis", AXES, ids=range(len(AXES)))
def test_hard_angles_round_trip(axis, angle):
    w = axis * angle
    R = exp_so3(w)
    # e^{ω̂} against the Padé exponential, then log back: near π the axis comes from the
    # symmetric part and must still be accurate to rounding, not to sqrt(eps).
    assert np.allclose(R, scipy.linalg.expm(hat(w)), atol=1e-14)
    v = log_so3(R)
    if angle < np.pi:
        assert np.allclose(v, w, atol=1e-13)
    else:  # exactly π: ω and -ω are both right
        assert np.allclose(v, w, atol=1e-13) or np.allclose(v, -w, atol=1e-13)
    assert np.allclose(exp_so3(v), R, atol=1e-14)


@pytest.mark.parametrize("excess", [1e-9, 1e-6, 1e-3, 0.5, np.pi])
@pytest.mark.parametrize("axis", AXES, ids=range(len(AXES)))
def test_beyond_pi_wraps_to_the_other_side(axis, excess):
    R = exp_so3(axis * (np.pi + excess))
    v = log_so3(R)
    # a turn by π + ε about a is a turn by π - ε about -a
    assert np.allclose(v, -axis * (np.pi - excess), atol=1e-12)


def test_log_of_the_identity_is_exactly_zero():
    assert np.array_equal(log_so3(np.eye(3)), np.zeros(3))


def test_log_so3_accepts_slightly_non_orthonormal_input():
    R = exp_so3([0.3, -0.2, 0.9]) + 1e-8
    assert np.allclose(log_so3(R), [0.3, -0.2, 0.9], atol=1e-7)


def test_theta_scales_the_axis():
    axis = unit([1, 2, 3])
    thetas = np.array([0.0, 0.5, 2.0, np.pi])
    assert np.allclose(exp_so3(axis, thetas), exp_so3(axis * thetas[:, None]), atol=0)
    assert exp_so3(axis, thetas).shape == (4, 3, 3)


@pytest.mark.parametrize("angle", [0.0, 0.3, 1.0, 2.5, 6.0])
def test_series_converges_to_rodrigues(angle):
    w = unit([0.2, -1, 0.4]) * angle
    errors = [np.max(np.abs(exp_so3_series(w, n) - exp_so3(w))) for n in (1, 5, 10, 20, 40)]
    assert errors[-1] < 1e-13
    # the error never grows once the terms have started to shrink (n > angle)
    tail = [e for n, e in zip((1, 5, 10, 20, 40), errors, strict=True) if n > angle + 1]
    assert all(a >= b for a, b in zip(tail, tail[1:], strict=False))


def test_series_first_terms_are_those_of_eq_10():
    w = np.array([0.3, 0.1, -0.2])
    W = hat(w)
    assert np.array_equal(exp_so3_series(w, 1), np.eye(3))
    assert np.allclose(exp_so3_series(w, 2), np.eye(3) + W, atol=0)
    assert np.allclose(exp_so3_series(w, 3), np.eye(3) + W + W @ W / 2, atol=1e-16)
    assert np.allclose(exp_so3_series([0, 0, 1], 3, theta=0.3), exp_so3_series([0, 0, 0.3], 3))


@pytest.mark.parametrize("terms", [0, -1, 2.5, True, "3"])
def test_series_rejects_bad_terms(terms):
    with pytest.raises(WristlibError, match="terms must be an integer"):
        exp_so3_series([0, 0, 1], terms)


# --------------------------------------------------------------------------------------------
# SE(3): eq. (9), exp/log, inverse, adjoint


def test_se3_builds_eq_9():
    R = exp_so3([0, 0, np.pi / 2])
    p = [0.1, 0.2, 0.3]
    G = se3(R, p)
    assert np.array_equal(G[:3, :3], R)
    assert np.array_equal(G[:3, 3], p)
    assert np.array_equal(G[3], [0, 0, 0, 1])
    # G maps a point x to R x + p
    x = np.array([1.0, 0.0, 0.0])
    assert np.allclose((G @ np.append(x, 1))[:3], R @ x + p)


def test_se3_broadcasts_rotation_against_translations():
    G = se3(np.eye(3), np.arange(12.0).reshape(4, 3))
    assert G.shape == (4, 4, 4)
    assert np.array_equal(G[2, :3, 3], [6, 7, 8])


def test_se3_rejects_a_scaled_rotation():
    # the M R of the paper's §4.1: scaling a rotation takes it out of SO(3)
    M = np.diag([1.0, 0.8, 1.0])
    with pytest.raises(WristlibError, match="not a rotation"):
        se3(M @ exp_so3([0, 0, 0.4]), [0, 0, 0])


@given(vec6)
def test_exp_se3_matches_the_matrix_exponential(xi):
    assert np.allclose(exp_se3(xi), scipy.linalg.expm(twist_hat(xi)), atol=1e-11, rtol=1e-12)


@pytest.mark.parametrize("angle", HARD_ANGLES)
def test_exp_se3_hard_angles(angle):
    xi = np.concatenate([unit([1, -2, 0.5]) * angle, [0.3, -0.7, 1.1]])
    G = exp_se3(xi)
    assert np.allclose(G, scipy.linalg.expm(twist_hat(xi)), atol=1e-14)
    assert np.allclose(exp_se3(log_se3(G)), G, atol=1e-14)
    if angle < np.pi:
        assert np.allclose(log_se3(G), xi, atol=1e-12)


def test_exp_se3_of_a_pure_translation():
    G = exp_se3([0, 0, 0, 1.0, 2.0, 3.0])
    assert np.array_equal(G, se3(np.eye(3), [1, 2, 3]))


@given(rotation_vectors(max_angle=np.pi - 1e-6), arrays(float, 3, elements=finite))
def test_log_se3_inverts_exp_below_pi(w, v):
    xi = np.concatenate([w, v])
    assert np.allclose(log_se3(exp_se3(xi)), xi, atol=1e-9)


@given(poses())
def test_exp_inverts_log_se3(G):
    assert np.allclose(exp_se3(log_se3(G)), G, atol=1e-12)


def test_exp_se3_theta_is_a_screw_motion():
    xi = np.array([0, 0, 1.0, 0.1, 0, 0.05])
    assert np.allclose(exp_se3(xi, 2.0), exp_se3(2.0 * xi), atol=0)
    # one parameter subgroup: e^{ξ̂ s} e^{ξ̂ t} = e^{ξ̂ (s + t)}
    assert np.allclose(exp_se3(xi, 0.4) @ exp_se3(xi, 1.1), exp_se3(xi, 1.5), atol=1e-15)


@given(poses())
def test_inv_se3_is_the_inverse(G):
    assert np.allclose(inv_se3(G) @ G, np.eye(4), atol=1e-14)
    assert np.allclose(inv_se3(G), np.linalg.inv(G), atol=1e-13)


@given(poses(), vec6)
def test_adjoint_maps_twist_coordinates(G, xi):
    lhs = adjoint(G) @ xi
    rhs = twist_vee(G @ twist_hat(xi) @ inv_se3(G))
    assert np.allclose(lhs, rhs, atol=1e-12)


@given(poses(), poses())
def test_adjoint_is_a_homomorphism(G, H):
    assert np.allclose(adjoint(G @ H), adjoint(G) @ adjoint(H), atol=1e-12)
    assert np.allclose(adjoint(inv_se3(G)), np.linalg.inv(adjoint(G)), atol=1e-11)


def test_adjoint_block_layout():
    R = exp_so3([0.1, 0.2, 0.3])
    p = np.array([1.0, -2.0, 0.5])
    A = adjoint(se3(R, p))
    assert np.array_equal(A[:3, :3], R)
    assert np.array_equal(A[:3, 3:], np.zeros((3, 3)))
    assert np.allclose(A[3:, :3], hat(p) @ R)
    assert np.array_equal(A[3:, 3:], R)


def test_eq_8_composes_link_poses():
    # T_i = T_{i-1} G_i: a hand point in hand coordinates reaches the world through both
    forearm = se3(exp_so3([0, 0, 0.5]), [0.1, 0.0, 1.0])
    wrist = se3(exp_so3([0.4, 0, 0]), [0.0, 0.25, 0.0])
    hand = forearm @ wrist
    x = np.array([0.0, 0.08, 0.0, 1.0])
    assert np.allclose(hand @ x, forearm @ (wrist @ x))
    assert np.allclose(inv_se3(forearm) @ hand, wrist, atol=1e-15)


# --------------------------------------------------------------------------------------------
# vectorisation


FUNCTIONS_3 = [hat, exp_so3, lambda w: exp_so3_series(w, 7)]


@pytest.mark.parametrize("f", FUNCTIONS_3, ids=["hat", "exp_so3", "exp_so3_series"])
def test_vectorised_over_leading_axes_so3(f):
    rng = np.random.default_rng(1)
    w = rng.normal(size=(2, 5, 3)) * 2
    w[0, 0] = 0.0
    w[1, 1] = unit([1, 2, 3]) * np.pi
    out = f(w)
    assert out.shape == (2, 5, 3, 3)
    for idx in np.ndindex(2, 5):
        assert np.array_equal(out[idx], f(w[idx]))


def test_vectorised_log_so3_and_vee():
    rng = np.random.default_rng(2)
    w = rng.normal(size=(3, 4, 3))
    w[0, 0] = 0.0
    w[0, 1] = unit([1, 0, 1]) * (np.pi - 1e-7)
    R = exp_so3(w)
    out = log_so3(R)
    assert out.shape == (3, 4, 3)
    for idx in np.ndindex(3, 4):
        assert np.array_equal(out[idx], log_so3(R[idx]))
    assert np.array_equal(vee(hat(w)), w)


@pytest.mark.parametrize("f", [exp_se3, twist_hat], ids=["exp_se3", "twist_hat"])
def test_vectorised_over_leading_axes_twists(f):
    rng = np.random.default_rng(3)
    xi = rng.normal(size=(4, 2, 6))
    xi[0, 0, :3] = 0.0
    xi[1, 0, :3] = 1e-9
    out = f(xi)
    assert out.shape == (4, 2, 4, 4)
    for idx in np.ndindex(4, 2):
        assert np.array_equal(out[idx], f(xi[idx]))


@pytest.mark.parametrize("f", [log_se3, inv_se3, adjoint, twist_vee],
                         ids=["log_se3", "inv_se3", "adjoint", "twist_vee"])
def test_vectorised_over_leading_axes_poses(f):
    rng = np.random.default_rng(4)
    xi = rng.normal(size=(3, 3, 6))
    X = exp_se3(xi) if f is not twist_vee else twist_hat(xi)
    out = f(X)
    for idx in np.ndindex(3, 3):
        assert np.array_equal(out[idx], f(X[idx]))


def test_empty_batches_keep_their_shape():
    assert exp_so3(np.zeros((0, 3))).shape == (0, 3, 3)
    assert log_se3(np.zeros((0, 4, 4))).shape == (0, 6)
    assert adjoint(np.zeros((2, 0, 4, 4))).shape == (2, 0, 6, 6)


def test_integer_input_is_accepted():
    assert np.array_equal(hat([1, 2, 3]), hat([1.0, 2.0, 3.0]))
    assert log_so3(np.eye(3, dtype=int)).dtype == float


# --------------------------------------------------------------------------------------------
# bad input


@pytest.mark.parametrize(
    ("f", "x", "match"),
    [
        (hat, [1.0, 2.0], r"shape \(\.\.\., 3\)"),
        (hat, np.zeros((3, 2)), r"shape \(\.\.\., 3\)"),
        (exp_so3, [np.nan, 0, 0], "NaN"),
        (exp_so3, [np.inf, 0, 0], "NaN or infinit"),
        (exp_so3, "abc", "array of numbers"),
        (vee, np.zeros(3), r"shape \(\.\.\., 3, 3\)"),
        (log_so3, np.eye(4), r"shape \(\.\.\., 3, 3\)"),
        (log_so3, 2 * np.eye(3), "not a rotation"),
        (log_so3, np.diag([1.0, 1.0, -1.0]), "det"),
        (exp_se3, np.zeros(3), r"shape \(\.\.\., 6\)"),
        (log_se3, np.eye(3), r"shape \(\.\.\., 4, 4\)"),
        (twist_hat, np.zeros((6, 1)), r"shape \(\.\.\., 6\)"),
        (inv_se3, np.zeros((4, 4)), "last row"),
        (adjoint, np.full((4, 4), np.nan), "NaN"),
    ],
)
def test_bad_input_raises_a_clear_value_error(f, x, match):
    with pytest.raises(ValueError, match=match) as info:
        f(x)
    assert isinstance(info.value, WristlibError)


def test_non_rotation_in_a_batch_reports_its_index():
    R = np.stack([np.eye(3)] * 3)
    R[1] *= 1.1
    with pytest.raises(WristlibError, match=r"index \(1,\)"):
        log_so3(R)


def test_pose_with_a_reflection_is_rejected():
    G = np.eye(4)
    G[0, 0] = -1.0
    with pytest.raises(WristlibError, match="not a rotation"):
        inv_se3(G)


def test_theta_must_broadcast():
    with pytest.raises(WristlibError, match="broadcast"):
        exp_so3(np.zeros((4, 3)), np.zeros(3))
    with pytest.raises(WristlibError, match="NaN"):
        exp_se3(np.zeros(6), np.nan)


def test_atol_is_the_rotation_tolerance():
    R = exp_so3([0.1, 0.2, 0.3]) * (1 + 1e-5)
    with pytest.raises(WristlibError):
        log_so3(R)
    assert np.all(np.isfinite(log_so3(R, atol=1e-4)))
    assert lie.ROTATION_ATOL == pytest.approx(1e-6)


# The functions that take a tolerance, each called on a valid argument.
WITH_ATOL = [
    (vee, np.zeros((3, 3))),
    (log_so3, np.eye(3)),
    (lambda R, atol: se3(R, np.zeros(3), atol=atol), np.eye(3)),
    (twist_vee, np.zeros((4, 4))),
    (log_se3, np.eye(4)),
    (inv_se3, np.eye(4)),
    (adjoint, np.eye(4)),
]


@pytest.mark.parametrize(("f", "x"), WITH_ATOL)
@pytest.mark.parametrize("atol", [np.nan, -1.0, np.inf, None, "x", [1e-6], True, 1e-6 + 0j])
def test_atol_must_be_a_finite_non_negative_number(f, x, atol):
    with pytest.raises(WristlibError, match="atol"):
        f(x, atol=atol)


@pytest.mark.parametrize(("f", "x"), WITH_ATOL)
def test_atol_zero_and_numpy_scalars_are_accepted(f, x):
    assert np.all(np.isfinite(f(x, atol=0)))
    assert np.all(np.isfinite(f(x, atol=np.float32(1e-6))))


def test_nan_atol_no_longer_accepts_a_scaled_matrix():
    """NaN > atol is False, so a NaN tolerance used to pass 2 I as a rotation (log = 0)."""
    with pytest.raises(WristlibError, match="atol must be a finite number"):
        log_so3(2 * np.eye(3), atol=float("nan"))
    with pytest.raises(WristlibError, match="atol must be a finite number"):
        inv_se3(np.diag([2.0, 2.0, 2.0, 1.0]), atol=float("nan"))


@pytest.mark.parametrize(
    "call",
    [
        lambda: exp_so3([1e200, 0, 0]),
        lambda: exp_so3([1e300, 1e300, 0]),
        lambda: exp_so3([1e151, 0, 0]),
        lambda: exp_so3([0, 0, 1], 1e200),
        lambda: exp_so3([1e200, 0, 0], 1e200),  # ω θ itself overflows to inf
        lambda: exp_se3([1e200, 0, 0, 0, 0, 0]),
        lambda: exp_se3([0, 0, 1, 0, 0, 0], 1e200),
        lambda: exp_so3_series([1e200, 0, 0], 5),
    ],
)
def test_exponentials_refuse_rotation_vectors_too_long_for_float64(call):
    """These gave all-NaN matrices with only RuntimeWarnings; now a WristlibError, no warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(WristlibError, match="rotation angle"):
            call()


def test_exponentials_accept_the_largest_angle_allowed():
    for R in (exp_so3([1e150, 0, 0]), exp_se3([0, 1e150, 0, 1, 2, 3])[:3, :3],
              exp_so3([0, 0, 1], 1e150)):
        assert np.all(np.isfinite(R))
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)


def test_exp_se3_refuses_a_translation_that_overflows():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(WristlibError, match="translation"):
            exp_se3([0, 0, 1, 1.7e308, 1.7e308, 0])  # |V v| up to 1.3 |v| here
        with pytest.raises(WristlibError, match="translation"):
            exp_se3([0, 0, 1, 1e300, 0, 0], 1e10)


def test_series_refuses_an_angle_whose_terms_overflow():
    """θ^k / k! reaches ~e^θ before it shrinks: past θ ≈ 700 that is inf, then NaN."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(WristlibError, match="overflows"):
            exp_so3_series([800.0, 0, 0], 1000)
        # finite, but terms up to 1e259 cancelling to entries ≤ 1: no digit right
        with pytest.raises(WristlibError, match="cannot be summed accurately"):
            exp_so3_series([600.0, 0, 0], 1000)
    # few terms at that angle are summed exactly: I + ω̂ + ω̂²/2
    W = hat([600.0, 0, 0])
    assert np.array_equal(exp_so3_series([600.0, 0, 0], 3), np.eye(3) + W + W @ W / 2)


def _exact_series_about_z(theta: float, terms: int) -> tuple[float, float]:
    """cos and sin entries of Σ_{k<terms} (ẑθ)^k / k!, summed to 400 digits.

    The terms stay below e^720 ≈ 1e313, so the sum is right to about 1e-87.
    """
    with mpmath.workdps(400):
        t, term, cos, sin = mpmath.mpf(theta), mpmath.mpf(1), mpmath.mpf(1), mpmath.mpf(0)
        for k in range(1, terms):
            term = term * t / k
            sign = 1 if (k // 2) % 2 == 0 else -1  # the powers of ẑ: ẑ, ẑ², -ẑ, -ẑ², ẑ, ...
            if k % 2:
                sin += sign * term
            else:
                cos += sign * term
        return float(cos), float(sin)


@settings(max_examples=60, deadline=None)
@given(st.floats(0, 720), st.integers(1, 400))
def test_series_is_refused_or_accurate(theta, terms):
    """A silent answer is the partial sum to ROTATION_ATOL; [40, 0, 0] with 400 terms was
    -3.58 where the sum is -0.667 (cos entry), now refused with the reason."""
    try:
        R = exp_so3_series([0.0, 0.0, theta], terms)
    except WristlibError as err:
        assert "overflows" in str(err) or "cannot be summed accurately" in str(err)
        assert "exp_so3" in str(err)  # what to do instead
        assert theta > 20  # rounding only becomes large past 20 rad: e^20 ε ≈ 1e-7
        return
    cos, sin = _exact_series_about_z(theta, terms)
    scale = max(abs(cos), abs(sin), 1.0)
    expected = np.array([[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]])
    assert np.max(np.abs(R - expected)) <= lie.ROTATION_ATOL * scale


def test_series_refuses_where_rounding_swamps_the_sum():
    for omega, terms in (([40.0, 0, 0], 400), ([0, 700.0, 0], 2000), ([25.0, 0, 0], 200)):
        with pytest.raises(WristlibError, match="cannot be summed accurately.*Use exp_so3"):
            exp_so3_series(omega, terms)
    # a batch names the angle of its worst entry
    with pytest.raises(WristlibError, match="angle of 40 rad with 200 terms"):
        exp_so3_series([[0, 0, 1.0], [40.0, 0, 0], [0, 30.0, 0]], 200)
    # 20 rad converges to Rodrigues' formula within the rounding it allows
    np.testing.assert_allclose(exp_so3_series([20.0, 0, 0], 200), exp_so3([20.0, 0, 0]),
                               atol=1e-7)
    # a correct partial sum is not refused for being far from the rotation: at 700 rad the
    # 400-term sum has entries ~7e268, and that is its exact value
    cos, sin = _exact_series_about_z(700.0, 400)
    np.testing.assert_allclose(exp_so3_series([0, 0, 700.0], 400)[:2, 0], [cos, sin], rtol=1e-12)


def test_series_refuses_absurd_term_counts_at_once():
    start = time.perf_counter()
    with pytest.raises(WristlibError, match="from 1 to 10000"):
        exp_so3_series([0, 0, 1], 10**7)
    assert time.perf_counter() - start < 1.0
    np.testing.assert_allclose(exp_so3_series([0, 0, 1], 10_000), exp_so3([0, 0, 1]),
                               atol=1e-15)


@pytest.mark.parametrize(
    "call",
    [
        lambda: hat(np.array([1j, 0, 0])),
        lambda: hat(np.array([1.0, 2.0, 3.0]) + 0j),
        lambda: exp_so3([0, 0, 1], 1j),
        lambda: exp_so3([0, 0, 1], np.array([0.5 + 0j])),
        lambda: exp_se3(np.zeros(6), np.array(1 + 0j)),
        lambda: log_so3(np.eye(3) + 0j),
        lambda: inv_se3(np.eye(4, dtype=complex)),
    ],
)
def test_complex_input_is_refused(call):
    """Casting to float would drop the imaginary part with only a ComplexWarning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(WristlibError, match="real"):
            call()


def test_theta_that_is_not_a_number_is_a_lie_input_error():
    with pytest.raises(WristlibError, match="theta must be an array of numbers"):
        exp_so3([0, 0, 1], "a")
    with pytest.raises(WristlibError, match="theta must be an array of numbers"):
        exp_se3(np.zeros(6), [None, "x"])
