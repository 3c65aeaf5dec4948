"""Identities behind the fits, checked symbolically, and the numeric twins against SymPy."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from wristlib import fit
from wristlib.errors import WristlibError
from wristlib.symbolic import conics as sc


def test_quadric_is_the_design_vector_dotted_with_the_coefficients():
    # eqs. (2)-(4): F(x, y, z) = x . a.
    x, y, z = sp.symbols("x y z", real=True)
    a = sc.coefficient_vector()
    assert sp.expand((sc.design_vector(x, y, z).T * a)[0] - sc.quadric(x, y, z)) == 0
    X = sp.Matrix([x, y, z, 1])
    assert sp.expand((X.T * sc.quadric_matrix() * X)[0] - sc.quadric(x, y, z)) == 0


def test_eq_7_makes_the_constraint_4J_minus_I_squared():
    a = sc.coefficient_vector()
    form = (a.T * sc.constraint_matrix(4) * a)[0]
    assert sp.expand(form - sc.ellipsoid_constraint(4)) == 0


def test_general_k_constraint_matrix_gives_kJ_minus_I_squared():
    k = sp.Symbol("k", positive=True)
    a = sc.coefficient_vector()
    assert sp.expand((a.T * sc.constraint_matrix(k) * a)[0] - sc.ellipsoid_constraint(k)) == 0


def test_printed_C1_is_the_k4_block():
    C1 = sp.Matrix([[-1, 1, 1, 0, 0, 0], [1, -1, 1, 0, 0, 0], [1, 1, -1, 0, 0, 0],
                    [0, 0, 0, -4, 0, 0], [0, 0, 0, 0, -4, 0], [0, 0, 0, 0, 0, -4]])
    C = sc.constraint_matrix(4)
    assert C[:6, :6] == C1
    assert C[6:, :] == sp.zeros(4, 10) and C[:, 6:] == sp.zeros(10, 4)


def test_C1_has_exactly_one_positive_eigenvalue_for_k_above_3():
    # Why eq. (5) has a single admissible eigenvector: the inertia of C1 is (1, 5).
    k = sp.Symbol("k", positive=True)
    eigenvalues = sc.constraint_matrix(k)[:6, :6].eigenvals()
    assert eigenvalues == {k - 3: 1, -k / 2: 2, -k: 3}


@pytest.mark.parametrize("k", [4, 3.5, 10, 250])
def test_numeric_constraint_matrix_equals_the_symbolic_one(k):
    np.testing.assert_array_equal(fit.constraint_matrix(k),
                                  np.array(sc.constraint_matrix(sp.nsimplify(k)), dtype=float))


@given(st.lists(st.fractions(-5, 5, max_denominator=20), min_size=3, max_size=3))
def test_numeric_design_matrix_equals_the_symbolic_design_vector(point):
    symbolic = np.array(sc.design_vector(*[sp.Rational(p.numerator, p.denominator)
                                           for p in point]), dtype=float).ravel()
    numeric = fit.design_matrix(np.array([[float(p) for p in point]]))[0]
    np.testing.assert_allclose(numeric, symbolic, rtol=1e-15)


def test_invariants_are_trace_and_sum_of_principal_minors():
    A = sc.quadric_matrix()[:3, :3]
    I, J = sc.invariants()
    assert sp.expand(I - A.trace()) == 0
    minors = sum(A.extract([i, j], [i, j]).det() for i, j in ((0, 1), (1, 2), (0, 2)))
    assert sp.expand(J - minors) == 0


def test_k4_condition_in_radii_is_the_triangle_inequality_of_inverse_radii():
    r = sp.symbols("r1:4", positive=True)
    in_eigenvalues = sc.constraint_in_eigenvalues(4, [1 / ri**2 for ri in r])
    assert sp.cancel(in_eigenvalues - sc.constraint_in_radii(r)) == 0  # rational functions
    # The paper's radii (cm) pass: 1/6.14 < 1/11.0 + 1/7.73.
    paper = sc.constraint_in_radii([sp.Rational(110, 10), sp.Rational(773, 100),
                                    sp.Rational(614, 100)])
    assert paper > 0
    # Flatter than the boundary 2 : 2 : 1 fails; a prolate 2.5 : 1 : 1 passes.
    assert sc.constraint_in_radii([2, 2, sp.Rational(9, 10)]) < 0
    assert sc.constraint_in_radii([sp.Rational(5, 2), 1, 1]) > 0
    assert sc.constraint_in_radii([2, 2, 1]) == 0


@given(st.tuples(*[st.floats(0.01, 1.0)] * 3))
def test_numeric_invariants_of_an_ellipsoid_match_the_radii_formula(radii):
    e = fit.Ellipsoid(center=[0.1, 0.2, 0.3], radii=radii, axes=np.eye(3))
    # Scale the coefficients so the quadratic part is diag(1/r^2) (F = -1 at the centre is
    # already that scaling), then 4J - I^2 is the Heron product of the inverse radii.
    I, J = fit.quadric_invariants(e.coefficients)
    heron = float(sc.constraint_in_radii([sp.Float(r) for r in e.radii]))
    assert 4 * J - I**2 == pytest.approx(heron, rel=1e-9, abs=1e-9 * I**2)


def test_fitzgibbon_constraint_is_4ac_minus_b_squared():
    a = sc.conic_coefficient_vector()
    A, B, C = a[0], a[1], a[2]
    assert sp.expand((a.T * sc.ellipse_constraint_matrix() * a)[0] - (4 * A * C - B**2)) == 0
    np.testing.assert_array_equal(fit.ellipse_constraint_matrix(),
                                  np.array(sc.ellipse_constraint_matrix(), dtype=float))


def test_conic_is_its_design_vector_dotted_with_coefficients_numerically():
    x, y = sp.symbols("x y", real=True)
    coefficients = [2, -1, 3, sp.Rational(1, 2), -4, 7]
    point = np.array([[0.3, -1.7]])
    value = sc.conic(x, y, coefficients).subs({x: 0.3, y: -1.7})
    numeric = fit.conic_design_matrix(point)[0] @ np.array(coefficients, dtype=float)
    assert float(value) == pytest.approx(numeric, rel=1e-14)


def test_ellipsoid_coefficients_vanish_symbolically_on_its_surface():
    e = fit.Ellipsoid(center=[0.1, 0.0, -0.2], radii=[0.11, 0.0773, 0.0614], axes=np.eye(3))
    u = sp.Symbol("u", real=True)
    # A point on the x-z section: x = c + r1 cos u, z = c + r3 sin u.
    point = (0.1 + 0.11 * sp.cos(u), 0.0, -0.2 + 0.0614 * sp.sin(u))
    F = sc.quadric(*point, [sp.Float(v, 30) for v in e.coefficients])
    for value in (0.0, 0.7, 2.5):
        assert abs(float(F.subs(u, value))) < 1e-12


@pytest.mark.parametrize("k", [2, 3, -1, sp.I, "abc"])
def test_constraint_matrix_refuses_the_k_the_numeric_one_refuses(k):
    with pytest.raises(WristlibError, match="k must be"):
        sc.constraint_matrix(k)


def test_the_constraint_in_radii_and_eigenvalues_needs_three_values():
    with pytest.raises(WristlibError, match="radii must be three"):
        sc.constraint_in_radii([1, 2])
    with pytest.raises(WristlibError, match="eigenvalues must be three"):
        sc.constraint_in_eigenvalues(4, [1, 2])
