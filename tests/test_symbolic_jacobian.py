"""The SymPy forms of eqs. (24)–(29) (wristlib.symbolic.jacobian) and their numeric twins."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from wristlib import chain
from wristlib.errors import WristlibError
from wristlib.joints import EllipseJoint, SphereJoint
from wristlib.symbolic import joints as sj
from wristlib.symbolic import lie as slie
from wristlib.symbolic.jacobian import (
    body_twist,
    chain_twist_residual,
    joint_jacobian,
    joint_jacobian_columns,
    lambdify_jacobian,
    position_jacobian,
    simplify_matrix,
    transport,
)

t = sp.symbols("t", real=True)
th, ph, q = sp.symbols("theta phi q", real=True)
r, a, b = sp.symbols("r a b", positive=True)


def test_eq_25_follows_from_eqs_8_and_24():
    """T_i = T_{i-1} G_i: T_i⁻¹Ṫ_i = G⁻¹(T_{i-1}⁻¹Ṫ_{i-1})G + G⁻¹Ġ for time-varying poses."""
    alpha, x, y, z = (sp.Function(n)(t) for n in ("alpha", "x", "y", "z"))
    T_parent = slie.se3(sj.rotation_about(0, alpha), sp.Matrix([x, y, z]))
    qt = sp.Function("q")(t)
    G = sj.circle(qt, r)
    assert chain_twist_residual(T_parent, G, t) == sp.zeros(4, 4)


def test_twists_do_not_simply_add():
    """The transport term matters: v_i ≠ v_{i-1} + u_i unless G leaves the twist unchanged."""
    alpha = sp.Function("alpha")(t)
    qt = sp.Function("q")(t)
    T_parent = slie.se3(sj.rotation_about(0, alpha), sp.Matrix([1, 0, 0]))
    G = sj.circle(qt, r)
    naive = body_twist(T_parent, t) + body_twist(G, t)
    exact = body_twist(T_parent * G, t)
    # at one configuration, so that the claim does not rest on what the simplifier leaves
    rates = {alpha.diff(t): 1, qt.diff(t): sp.Rational(1, 2)}
    gap = (exact - naive).subs(rates).subs({alpha: sp.Rational(1, 5), qt: sp.Rational(3, 10),
                                            r: 1})
    assert max(abs(float(value)) for value in gap) > 0.1
    assert simplify_matrix(exact - transport(G, body_twist(T_parent, t)) - body_twist(G, t)) \
        == sp.zeros(6, 1)


def test_body_twist_of_a_screw_motion():
    """Eq. (24) for T(t) = exp(ξ̂ t): the constant twist ξ (Murray et al.)."""
    xi = sp.Matrix([0, 0, 1, 0, 0, sp.Rational(1, 2)])  # a screw about z of pitch 1/2
    T = slie.exp_se3(xi, t)
    assert simplify_matrix(body_twist(T, t) - xi) == sp.zeros(6, 1)


def test_columns_are_in_se3_and_stack_to_S():
    G = sj.sphere(th, ph, r)
    cols = joint_jacobian_columns(G, [th, ph])
    for X in cols:
        assert X[3, :] == sp.zeros(1, 4)
        assert simplify_matrix(X[:3, :3] + X[:3, :3].T) == sp.zeros(3, 3)
    S = joint_jacobian(G, [th, ph])
    assert S.shape == (6, 2)
    assert S == sp.Matrix.hstack(*[slie.twist_vee(X) for X in cols])


def test_position_jacobian_is_the_derivative_of_the_translation():
    for G, v in ((sj.sphere(th, ph, r), [th, ph]), (sj.ellipse(q, a, b, "normal"), [q])):
        J = position_jacobian(G, v)
        assert simplify_matrix(J - G[:3, 3].jacobian(v)) == sp.zeros(3, len(v))


def test_transport_against_the_adjoint_and_numbers():
    xi = sp.Matrix(sp.symbols("w1 w2 w3 v1 v2 v3", real=True))
    G = sj.sphere(th, ph, r)
    assert simplify_matrix(transport(G, xi) - slie.adjoint(slie.inv_se3(G)) * xi) \
        == sp.zeros(6, 1)
    values = {th: 0.7, ph: -1.1, r: 0.0456}
    x = np.array([0.3, -0.2, 0.5, 0.01, 0.02, -0.03])
    sym = transport(G.subs(values), sp.Matrix(x))
    num = chain.transport(SphereJoint(0.0456).G([0.7, -1.1]), x)
    np.testing.assert_allclose(np.array(sym, dtype=float).ravel(), num, atol=1e-15)


def test_lambdified_jacobian_matches_the_joint():
    f = lambdify_jacobian(sj.ellipse(q, a, b, "radial"), q, (a, b), simplify="none")
    joint = EllipseJoint(0.11, 0.0773, "radial")
    for qi in np.linspace(-3, 3, 7):
        np.testing.assert_allclose(joint.S(qi), np.asarray(f(qi, 0.11, 0.0773), dtype=float),
                                   atol=1e-14)


def test_simplify_methods_agree():
    G = sj.circle(q, r)
    S = [joint_jacobian(G, q, simplify=m) for m in ("none", "trigsimp", "simplify")]
    for other in S[1:]:
        assert sp.simplify(other - S[0]) == sp.zeros(6, 1)
    assert S[1] == sp.Matrix([0, 0, 1, 0, r, 0])


def test_trigsimp_uses_only_sin2_plus_cos2_and_keeps_the_value():
    """The default simplification: exact (the same values), and zero exactly on the identity."""
    x, y = sp.symbols("x y", real=True)
    s, c = sp.sin(x), sp.cos(x)
    assert simplify_matrix([s**2 + c**2 - 1, s**4 - c**4 - s**2 + c**2]) == sp.zeros(2, 1)
    assert simplify_matrix([a**2 * s**2 + a**2 * c**2]) == sp.Matrix([a**2])
    M = sp.Matrix([s**3 * sp.cos(y) ** 2 + s * c**2 * sp.cos(y) ** 2 - s**2,
                   a * b / (a**2 * s**4 + a**2 * s**2 * c**2 + b**2 * c**2),
                   sp.sqrt(a**2 * s**2 + b**2 - b**2 * s**2) * c / (1 - s**2),
                   s**2 - c**2])
    simplified = simplify_matrix(M)
    assert sp.expand(simplified[0]) == s * sp.cos(y) ** 2 - s**2  # s³ + s c² = s
    assert simplified[1] == a * b / (a**2 * s**2 + b**2 * c**2)
    assert simplified[3] != 0
    values = np.random.default_rng(3).uniform(-3, 3, (20, 4))
    f, g = (sp.lambdify([x, y, a, b], m, "numpy") for m in (M, simplified))
    for v in values:
        np.testing.assert_allclose(np.asarray(g(*v), float), np.asarray(f(*v), float),
                                   rtol=1e-9)


def test_trigsimp_reduces_a_sum_that_another_angle_frees():
    """A rotation's Gram matrix is the identity: cos²φ + sin²φ cos²θ + sin²φ sin²θ becomes
    cos²φ + sin²φ only after the pass over θ, and must still reach 1."""
    th_, ph_ = sp.symbols("theta phi", real=True)
    R = sj.sphere_rotation_as_printed(th_, ph_)
    assert simplify_matrix(R.T * R) == sp.eye(3)
    s, c = sp.sin(ph_), sp.cos(ph_)
    assert simplify_matrix([c**2 + s**2 * sp.cos(th_) ** 2 + s**2 * sp.sin(th_) ** 2]) \
        == sp.Matrix([1])


def test_numeric_S_equals_numeric_body_twist():
    """S(q)q̇ from the symbolic form equals eq. (24) applied to the numeric pose."""
    f = lambdify_jacobian(sj.sphere(th, ph, r), [th, ph], (r,))
    joint = SphereJoint(0.05)
    qv, qd = np.array([0.9, 0.4]), np.array([0.3, -1.2])
    G_dot = np.einsum("kij,k->ij", joint.dG(qv), qd)
    np.testing.assert_allclose(np.asarray(f(*qv, 0.05), dtype=float) @ qd,
                               chain.body_twist(joint.G(qv), G_dot), atol=1e-15)


def test_bad_input():
    with pytest.raises(ValueError, match="4x4"):
        joint_jacobian(sp.eye(3), [q])
    with pytest.raises(ValueError, match="last row"):
        joint_jacobian(sp.ones(4, 4), [q])
    with pytest.raises(ValueError, match="symbol"):
        joint_jacobian(sj.circle(q, r), [1])
    with pytest.raises(ValueError, match="method"):
        simplify_matrix(sp.eye(2), method="fast")


def test_lambdify_jacobian_params_must_be_symbols():
    """A number in params gave a SyntaxError from inside lambdify."""
    with pytest.raises(WristlibError, match="params must be SymPy symbols"):
        lambdify_jacobian(sj.hinge(q), q, params=[1])
    r = sp.Symbol("r", positive=True)
    f = lambdify_jacobian(sj.circle(q, r), q, params=[r])
    assert np.asarray(f(0.3, 0.05), dtype=float).shape == (6, 1)


def test_body_twist_needs_a_time_symbol():
    with pytest.raises(WristlibError, match="t must be the SymPy symbol of time"):
        body_twist(sj.hinge(t), 1)


def test_eq_27_is_the_chain_rule_and_gives_eq_28():
    # Any G(q1(t), q2(t)): its time derivative is the sum of the partials times the rates.
    q1, q2 = sp.symbols("q1 q2", real=True)
    Q1, Q2 = sp.Function("Q1")(t), sp.Function("Q2")(t)
    entries = [sp.Function(f"g{i}{j}")(q1, q2) for i in range(4) for j in range(4)]
    G = sp.Matrix(4, 4, entries)
    along = {q1: Q1, q2: Q2}
    chain_rule = G.diff(q1).subs(along) * Q1.diff(t) + G.diff(q2).subs(along) * Q2.diff(t)
    assert G.subs(along).diff(t) - chain_rule == sp.zeros(4, 4)  # term by term, no simplify
    # For the sphere joint, G⁻¹ Ġ of the moving joint is S(q) q̇ (eq. (28) with q̇, eq. (29)).
    G_sphere = sj.sphere(th, ph, r)
    moving = G_sphere.subs({th: Q1, ph: Q2})
    S = joint_jacobian(G_sphere, [th, ph]).subs({th: Q1, ph: Q2})
    rates = sp.Matrix([Q1.diff(t), Q2.diff(t)])
    assert simplify_matrix(body_twist(moving, t) - S * rates) == sp.zeros(6, 1)
