"""The SymPy forms of wristlib.symbolic.lie agree with each other and with wristlib.lie."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from wristlib import lie
from wristlib.errors import WristlibError
from wristlib.symbolic import lie as slie
from wristlib.symbolic.jacobian import simplify_matrix  # sin² + cos² = 1, exactly

w1, w2, w3, v1, v2, v3 = sp.symbols("omega1:4 v1:4", real=True)
theta = sp.Symbol("theta", real=True)
omega = sp.Matrix([w1, w2, w3])
vel = sp.Matrix([v1, v2, v3])


def numeric(M) -> np.ndarray:
    return np.array(sp.N(M, 30).tolist(), dtype=float)


def test_hat_times_v_is_the_cross_product():
    assert sp.simplify(slie.hat(omega) * vel - omega.cross(vel)) == sp.zeros(3, 1)


def test_vee_inverts_hat():
    assert slie.vee(slie.hat(omega)) == omega


def test_hat_cubed():
    # the identity behind eq. (12): ω̂³ = -‖ω‖² ω̂
    W = slie.hat(omega)
    assert sp.expand(W**3 + omega.dot(omega) * W) == sp.zeros(3, 3)


@pytest.mark.parametrize("terms", [1, 2, 5, 9])
def test_series_coefficients_regroup_the_series(terms):
    # for a unit axis (here z, so ‖ω‖ = 1 exactly) the partial sums equal I + b ω̂ + c ω̂²
    axis = sp.Matrix([0, 0, 1])
    W = slie.hat(axis)
    b, c = slie.series_coefficients(terms, theta)
    diff = slie.exp_so3_series(axis, terms, theta) - (sp.eye(3) + b * W + c * W**2)
    assert sp.expand(diff) == sp.zeros(3, 3)


def test_series_coefficients_are_the_sin_and_cos_series():
    n = 12
    b, c = slie.series_coefficients(n, theta)
    assert sp.expand(b - sp.series(sp.sin(theta), theta, 0, n).removeO()) == 0
    assert sp.expand(c - sp.series(1 - sp.cos(theta), theta, 0, n).removeO()) == 0


def test_rodrigues_with_an_angle_is_the_rotation_about_z():
    R = slie.exp_so3(sp.Matrix([0, 0, 1]), theta)
    Rz = sp.Matrix([[sp.cos(theta), -sp.sin(theta), 0], [sp.sin(theta), sp.cos(theta), 0],
                    [0, 0, 1]])
    assert sp.simplify(R - Rz) == sp.zeros(3, 3)


@pytest.mark.parametrize("w", [[0.3, -0.2, 0.9], [1.0, 2.0, -0.5], [0.0, 3.1, 0.0],
                               [1e-3, 0.0, 2e-3]])
def test_rodrigues_agrees_with_exp_so3(w):
    assert np.allclose(numeric(slie.exp_so3(sp.Matrix(w))), lie.exp_so3(w), atol=1e-15)


@pytest.mark.parametrize("terms", [1, 3, 8])
def test_exp_series_agrees_with_exp_so3_series(terms):
    w = [0.4, -1.2, 0.7]
    sym = numeric(slie.exp_so3_series(sp.Matrix(w), terms))
    assert np.allclose(sym, lie.exp_so3_series(w, terms), atol=1e-15)


# Angles on both sides of the switch between the closed forms and the Taylor branches of
# wristlib.lie (0.1); the SymPy closed form is evaluated to 30 digits, so any difference is
# the error of the numeric code, which must be at rounding level.
ANGLES = [1e-6, 1e-3, 0.05, 0.0999, 0.1001, 0.5, 2.0, 3.0]


@pytest.mark.parametrize("angle", ANGLES)
def test_exp_se3_agrees_with_the_closed_form(angle):
    axis = np.array([1.0, -2.0, 0.5]) / np.sqrt(5.25)
    xi = np.concatenate([axis * angle, [0.3, -0.7, 1.1]])
    sym = numeric(slie.exp_se3(sp.Matrix([sp.Float(x, 30) for x in xi])))
    # entries are O(1): eight ulps is what the few products of exp_se3 can lose
    assert np.allclose(lie.exp_se3(xi), sym, atol=8 * np.finfo(float).eps, rtol=0)


@pytest.mark.parametrize("angle", ANGLES)
def test_log_se3_inverts_the_closed_form(angle):
    axis = np.array([0.2, 0.9, -0.4]) / np.sqrt(0.81 + 0.04 + 0.16)
    xi = np.concatenate([axis * angle, [-0.5, 0.25, 0.8]])
    G = numeric(slie.exp_se3(sp.Matrix([sp.Float(x, 30) for x in xi])))
    assert np.allclose(lie.log_se3(G), xi, atol=1e-14, rtol=0)


def test_twist_hat_vee_and_se3():
    xi = sp.Matrix([w1, w2, w3, v1, v2, v3])
    X = slie.twist_hat(xi)
    assert slie.twist_vee(X) == xi
    assert X[3, :] == sp.zeros(1, 4)
    G = slie.se3(sp.eye(3), vel)
    assert G[:3, 3] == vel and G[3, :] == sp.Matrix([[0, 0, 0, 1]])


def test_adjoint_identity_symbolically():
    # Ad_G ξ = (G ξ̂ G⁻¹)^∨ for G = Rz(a) Rx(b) with a symbolic translation
    a, b = sp.symbols("a b", real=True)
    p = sp.Matrix(sp.symbols("p1:4", real=True))
    R = slie.exp_so3(sp.Matrix([0, 0, 1]), a) * slie.exp_so3(sp.Matrix([1, 0, 0]), b)
    R = simplify_matrix(R)
    G = slie.se3(R, p)
    xi = sp.Matrix([w1, w2, w3, v1, v2, v3])
    lhs = slie.adjoint(G) * xi
    rhs = slie.twist_vee(G * slie.twist_hat(xi) * slie.inv_se3(G))
    assert simplify_matrix(lhs - rhs) == sp.zeros(6, 1)
    assert simplify_matrix(slie.inv_se3(G) * G) == sp.eye(4)


def test_adjoint_agrees_with_numeric():
    G = lie.exp_se3([0.3, -0.2, 0.9, 0.1, 0.5, -0.4])
    assert np.allclose(numeric(slie.adjoint(sp.Matrix(G))), lie.adjoint(G), atol=1e-15)
    assert np.allclose(numeric(slie.inv_se3(sp.Matrix(G))), lie.inv_se3(G), atol=1e-15)


@pytest.mark.parametrize(("f", "arg"), [(slie.hat, [1, 2]), (slie.vee, sp.eye(2)),
                                        (slie.twist_hat, [1, 2, 3]), (slie.adjoint, sp.eye(3))])
def test_bad_shapes(f, arg):
    with pytest.raises(ValueError, match="must be"):
        f(arg)


@pytest.mark.parametrize("terms", [0, 1.5, True])
def test_bad_terms(terms):
    with pytest.raises(ValueError, match="terms"):
        slie.exp_so3_series(sp.Matrix([0, 0, 1]), terms)
    with pytest.raises(ValueError, match="terms"):
        slie.series_coefficients(terms, theta)


def test_exp_se3_is_the_matrix_exponential_of_the_twist():
    # SymPy's own exponential of ξ̂θ (via its Jordan form) against the closed form
    h = sp.Symbol("h", real=True)
    xi = sp.Matrix([0, 0, 1, sp.Rational(1, 10), 0, h])
    assert sp.simplify(slie.twist_hat(xi * theta).exp() - slie.exp_se3(xi, theta)) == sp.zeros(4)
    axis = sp.Matrix([1, 2, 2]) / 3
    assert sp.simplify(slie.hat(axis * theta).exp() - slie.exp_so3(axis, theta)) == sp.zeros(3)


# --------------------------------------------------------------------------------------------
# bad input: a WristlibError (a ValueError) that names the argument


@pytest.mark.parametrize("omega", ["abc", None, object()])
def test_hat_refuses_what_is_not_a_vector(omega):
    """These gave SymPy's TypeError 'Data type not understood'."""
    with pytest.raises(WristlibError, match="omega must be a 3-vector"):
        slie.hat(omega)


@pytest.mark.parametrize("R", [2 * sp.eye(3), sp.diag(1, 1, -1), sp.ones(3, 3),
                               sp.Matrix(lie.exp_so3([0.1, 0.2, 0.3]) * 1.01)])
def test_se3_refuses_a_numeric_matrix_that_is_not_a_rotation(R):
    with pytest.raises(WristlibError, match="not a rotation"):
        slie.se3(R, [0, 0, 0])


def test_inv_se3_and_adjoint_refuse_what_is_not_a_rigid_transform():
    with pytest.raises(WristlibError, match="last row"):
        slie.inv_se3(sp.ones(4, 4))
    with pytest.raises(WristlibError, match="not a rotation"):
        slie.adjoint(sp.diag(2, 2, 2, 1))


def test_rigid_checks_accept_symbols_and_poses_from_numpy():
    R = slie.exp_so3(sp.Matrix([0, 0, 1]), theta)
    assert slie.se3(R, vel).shape == (4, 4)  # symbolic: taken as given
    G = lie.exp_se3([0.3, -0.2, 0.9, 0.1, 0.5, -0.4])  # floats: last row Float(0.0), Float(1)
    np.testing.assert_allclose(np.array(slie.inv_se3(sp.Matrix(G)), dtype=float),
                               lie.inv_se3(G), atol=1e-15)


def generic_pose(rotation: str, translation: str):
    """A pose of eq. (9) whose rotation block has nine free entries and translation three."""
    R = sp.Matrix(3, 3, sp.symbols(f"{rotation}_1:4(1:4)", real=True))
    p = sp.Matrix(sp.symbols(f"{translation}_1:4", real=True))
    return R, p, slie.se3(R, p)


def test_eq_8_composes_two_eq_9_poses_into_an_eq_9_pose():
    # T_{i-1} G_i = [[R1 R2, R1 p2 + p1], [0, 1]]: rotate the child's origin, then shift.
    R1, p1, T1 = generic_pose("r", "p")
    R2, p2, T2 = generic_pose("s", "u")
    assert (T1 * T2 - slie.se3(R1 * R2, R1 * p2 + p1)).expand() == sp.zeros(4, 4)
    # G_i = T_{i-1}^-1 T_i recovers the joint from the two link poses when R1 is a rotation.
    R1_rot = slie.exp_so3(sp.Matrix([1, 2, 2]) / 3, theta)
    T1_rot = slie.se3(R1_rot, p1)
    recovered = slie.inv_se3(T1_rot) * (T1_rot * T2)
    assert simplify_matrix(recovered - T2) == sp.zeros(4, 4)


def test_eq_9_inverse_and_closure():
    R, p, T = generic_pose("r", "p")
    undone = (slie.inv_se3(T) * T).expand()
    # No translation is left, the bottom row is eq. (9)'s, the rotation block is RᵀR: the
    # inverse formula is the inverse exactly when R is a rotation.
    assert undone[:3, 3] == sp.zeros(3, 1)
    assert undone[3, :] == sp.Matrix([[0, 0, 0, 1]])
    assert undone[:3, :3] == (R.T * R).expand()
    # Closure: (R1R2)ᵀ(R1R2) = R2ᵀ(R1ᵀR1)R2 and det is multiplicative.
    R2, _, _ = generic_pose("s", "u")
    assert ((R * R2).T * (R * R2) - R2.T * (R.T * R) * R2).expand() == sp.zeros(3, 3)
    assert sp.expand((R * R2).det() - R.det() * R2.det()) == 0
    # A numeric product of poses is a pose (lie.se3 would refuse a non-rotation).
    G = lie.exp_se3(np.array([0.3, -0.2, 0.9, 0.05, 0.1, -0.02]))
    H = lie.exp_se3(np.array([-1.1, 0.4, 0.2, 0.0, -0.3, 0.2]))
    product = G @ H
    np.testing.assert_allclose(product[:3, :3].T @ product[:3, :3], np.eye(3), atol=1e-14)
    np.testing.assert_array_equal(product[3], [0, 0, 0, 1])
