"""The errata of the paper, each proven: a SymPy identity or a numeric counterexample per erratum.

The numbering follows ``book/errata.ipynb`` (``Erratum N``); its two notes, which are not
errata, are tested as ``test_note_*``. Where the book's corrected form
lives in wristlib, the test also checks that wristlib computes the corrected form, so a proof
here is at the same time a test of the library the chapters run on.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from wristlib import lie
from wristlib.capture import forearm_frame, to_forearm
from wristlib.fit import design_matrix, fit_ellipsoid, fit_sphere
from wristlib.joints import (
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    HingeJoint,
    SphereJoint,
    ellipse_normal_angle,
    scaled_point_angle,
    scaled_point_angle_as_printed,
    wrist_q,
)
from wristlib.symbolic import lie as slie

REPO = Path(__file__).resolve().parents[1]

#: The paper's fitted semi-axes (Section 3.3), metres.
PAPER_RADII = np.array([0.110, 0.0773, 0.0614])

finite = dict(allow_nan=False, allow_infinity=False)
angles = st.floats(-np.pi, np.pi, **finite)
lengths = st.floats(0.01, 0.2, **finite)


def rz(angle):
    return lie.exp_so3(np.array([0.0, 0.0, 1.0]), angle)


def rx(angle):
    return lie.exp_so3(np.array([1.0, 0.0, 0.0]), angle)


# --------------------------------------------------------------------------------------------
# Erratum 1, eq. (1): z' = x̄ × n̄ with an unprimed x̄ and an unsigned normal


def forearm_markers(seed: int = 1):
    rng = np.random.default_rng(seed)
    q1, q2, q3, p = rng.normal(scale=0.1, size=(4, 3))
    return q1, q2, q3, p


def test_erratum_1_the_unprimed_x_is_not_a_frame():
    # Read literally, z' = x̄ × n̄ with x̄ the laboratory's x axis: the "frame" is not orthonormal.
    q1, q2, q3, _ = forearm_markers()
    x = (q2 - q1) / np.linalg.norm(q2 - q1)
    n = np.cross(q2 - q1, q3 - q1)
    n /= np.linalg.norm(n)
    literal = np.stack([x, n, np.cross([1.0, 0.0, 0.0], n)])
    assert not np.allclose(literal @ literal.T, np.eye(3), atol=1e-3)
    primed = np.stack([x, n, np.cross(x, n)])
    np.testing.assert_allclose(primed @ primed.T, np.eye(3), atol=1e-12)


@given(st.integers(0, 10_000))
def test_erratum_1_either_normal_gives_a_right_handed_frame_turned_by_pi(seed):
    # The candidate "the handedness depends on the marker order" is false: z' = x' × y' makes
    # the frame right-handed for either sign of n̄. The sign only turns the frame by π about x'.
    q1, q2, q3, p = forearm_markers(seed)
    R, origin = forearm_frame(q1, q2, q3)
    R_other = np.stack([R[0], -R[1], np.cross(R[0], -R[1])])
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-12)
    assert np.linalg.det(R_other) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(R_other, np.diag([1.0, -1.0, -1.0]) @ R, atol=1e-12)
    p_book = to_forearm(p, q1, q2, q3)
    np.testing.assert_allclose(R_other @ (p - origin), p_book * [1, -1, -1], atol=1e-12)


def test_erratum_1_p_prime_is_invariant_under_every_rigid_motion():
    # Eq. (1*) symbolically: markers moved by x -> Q x + t, Q any rotation (a quaternion, not
    # necessarily of unit length), give the same p'. The unnormalised axes turn by Q, so their
    # lengths (and the normalisation) are unchanged, and so is each row times p - q1.
    qa, qb, qc, qd = sp.symbols("q_a q_b q_c q_d", real=True)
    n2 = qa**2 + qb**2 + qc**2 + qd**2
    # Q = P / n2, and every claim about Q below is a polynomial identity about P (n2 > 0),
    # proven by expansion: Q rotates because PᵀP = n2² I and det P = n2³.
    P = sp.Matrix([
        [qa**2 + qb**2 - qc**2 - qd**2, 2 * (qb * qc - qa * qd), 2 * (qb * qd + qa * qc)],
        [2 * (qb * qc + qa * qd), qa**2 - qb**2 + qc**2 - qd**2, 2 * (qc * qd - qa * qb)],
        [2 * (qb * qd - qa * qc), 2 * (qc * qd + qa * qb), qa**2 - qb**2 - qc**2 + qd**2],
    ])
    assert (P.T * P - n2**2 * sp.eye(3)).applyfunc(sp.expand) == sp.zeros(3, 3)
    assert sp.expand(P.det() - n2**3) == 0
    u, v = (sp.Matrix(sp.symbols(f"{n}1:4", real=True)) for n in ("u", "v"))
    X, N = u, u.cross(v)  # q2 - q1 and the normal
    Z = X.cross(N)
    # n2 X2, n2² N2, n2³ Z2 for the moved markers (the translation cancels in differences)
    X2, N2 = P * u, (P * u).cross(P * v)
    Z2 = X2.cross(N2)
    # X2 = Q X, N2 = Q N, Z2 = Q Z, each multiplied through by its power of n2
    for new, old, power in ((X2, X, 0), (N2, N, 1), (Z2, Z, 2)):
        assert (new - n2**power * P * old).applyfunc(sp.expand) == sp.zeros(3, 1)
    # Each axis turns by Q and so does w: with QᵀQ = I every length and every row · w, hence
    # the normalised rows of eq. (1*) times p - q1, is unchanged: (Qa)·(Qb) = aᵀQᵀQb = a·b.
    a_, b_ = sp.Matrix(sp.symbols("a1:4", real=True)), sp.Matrix(sp.symbols("b1:4", real=True))
    assert sp.expand((P * a_).dot(P * b_) - n2**2 * a_.dot(b_)) == 0


def test_erratum_1_wristlib_fixes_the_normal_by_the_marker_order():
    q1, q2, q3, _ = forearm_markers()
    R, _ = forearm_frame(q1, q2, q3)
    assert np.dot(R[1], np.cross(q2 - q1, q3 - q1)) > 0
    R_swapped, _ = forearm_frame(q1, q3, q2)  # another marker order: the other normal
    assert np.dot(R_swapped[1], R[1]) < 0


# --------------------------------------------------------------------------------------------
# Erratum 2, eqs. (3)–(4): H lifts a point to x; a belongs to the surface, not to the point

x_, y_, z_ = sp.symbols("x y z", real=True)
a_, b_, c_, f_, g_, h_, p_, q_, r_, d_ = sp.symbols("a b c f g h p q r d", real=True)
DESIGN = sp.Matrix([x_**2, y_**2, z_**2, 2 * y_ * z_, 2 * x_ * z_, 2 * x_ * y_,
                    2 * x_, 2 * y_, 2 * z_, 1])
COEFFS = sp.Matrix([a_, b_, c_, f_, g_, h_, p_, q_, r_, d_])
QUADRIC = (a_ * x_**2 + b_ * y_**2 + c_ * z_**2 + 2 * f_ * y_ * z_ + 2 * g_ * x_ * z_
           + 2 * h_ * x_ * y_ + 2 * p_ * x_ + 2 * q_ * y_ + 2 * r_ * z_ + d_)


def test_erratum_2_design_vector_dotted_with_coefficients_is_the_quadric():
    assert sp.expand(DESIGN.dot(COEFFS) - QUADRIC) == 0
    # x depends on the point only and a on the surface only: H cannot map a point to (a, x).
    assert DESIGN.free_symbols == {x_, y_, z_}
    assert COEFFS.free_symbols.isdisjoint({x_, y_, z_})


# --------------------------------------------------------------------------------------------
# Erratum 3, eq. (5): D = [x_1 ... x_n] is 10 × n, so ‖D a‖ needs Dᵀ


def design_columns(points: np.ndarray) -> np.ndarray:
    """The paper's D = [x_1, ..., x_n], one column per point (10, n), from the SymPy form."""
    lifted = sp.lambdify((x_, y_, z_), list(DESIGN), "numpy")
    x, y, z = points.T
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), x.shape)
                     for v in lifted(x, y, z)])


def test_erratum_3_D_as_printed_cannot_multiply_a():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(25, 3))
    D = design_columns(points)
    assert D.shape == (10, 25)
    # wristlib's design matrix holds the same vectors as rows: it is the paper's Dᵀ.
    np.testing.assert_allclose(design_matrix(points), D.T, rtol=1e-15)
    a = rng.normal(size=10)
    with pytest.raises(ValueError):
        D @ a
    # Dᵀ a is the vector of algebraic residuals F(p_i), and ‖Dᵀa‖² = aᵀ (D Dᵀ) a.
    F = sp.lambdify((x_, y_, z_), QUADRIC.subs(dict(zip(COEFFS, a, strict=True))), "numpy")
    np.testing.assert_allclose(D.T @ a, F(*points.T), rtol=1e-12, atol=1e-12)
    assert np.linalg.norm(D.T @ a) ** 2 == pytest.approx(a @ (D @ D.T) @ a, rel=1e-12)


def test_erratum_3_fit_coefficients_annihilate_Dt_on_exact_points():
    rng = np.random.default_rng(4)
    u = rng.normal(size=(200, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    points = u * PAPER_RADII + [0.01, -0.02, 0.03]
    ellipsoid = fit_ellipsoid(points)
    D = design_columns(points)
    a = np.asarray(ellipsoid.coefficients, dtype=float)
    # Scale-free measure: the residuals relative to the size of the terms they cancel.
    assert np.linalg.norm(D.T @ a) / np.linalg.norm(np.abs(D.T) @ np.abs(a)) < 1e-10


# --------------------------------------------------------------------------------------------
# Checked, correct: eq. (7) is Li and Griffiths' constraint 4J − I² exactly

C1_PAPER = sp.Matrix([[-1, 1, 1, 0, 0, 0], [1, -1, 1, 0, 0, 0], [1, 1, -1, 0, 0, 0],
                      [0, 0, 0, -4, 0, 0], [0, 0, 0, 0, -4, 0], [0, 0, 0, 0, 0, -4]])


def test_eq7_is_the_li_griffiths_constraint_with_k_4():
    v = sp.Matrix([a_, b_, c_, f_, g_, h_])
    I = a_ + b_ + c_
    J = a_ * b_ + b_ * c_ + a_ * c_ - f_**2 - g_**2 - h_**2
    assert sp.expand((v.T * C1_PAPER * v)[0] - (4 * J - I**2)) == 0


def four_j_minus_i_squared(radii) -> float:
    lam = 1.0 / np.asarray(radii, dtype=float) ** 2  # axis-aligned ellipsoid: a, b, c = 1/r²
    I = lam.sum()
    J = lam[0] * lam[1] + lam[1] * lam[2] + lam[0] * lam[2]
    return 4 * J - I**2


def test_eq7_admits_the_papers_ellipsoid_but_not_every_ellipsoid():
    assert four_j_minus_i_squared(PAPER_RADII) > 0
    # An ellipsoid whose short radius is under half the long one fails 4J − I² > 0: k = 4 is a
    # sufficient condition for an ellipsoid, not a necessary one (Li and Griffiths).
    assert four_j_minus_i_squared([1.0, 1.0, 0.4]) < 0


# --------------------------------------------------------------------------------------------
# Note (not an erratum), eqs. (10) and (12): two conventions; (12)'s 0/0 at ω = 0 is removable


def test_note_eq12_rodrigues_with_the_angle_folded_in_is_eq10():
    th = sp.symbols("theta", positive=True)
    u1, u2 = sp.symbols("u1 u2", real=True)
    u3 = sp.sqrt(1 - u1**2 - u2**2)  # a unit axis
    u = sp.Matrix([u1, u2, u3])
    printed = slie.exp_so3(u * th)  # eq. (12): e^{ω̂} with ω = θ u
    W = slie.hat(u)
    eq10 = sp.eye(3) + W * sp.sin(th) + W * W * (1 - sp.cos(th))
    # expanded, ‖θu‖ = sqrt(θ²) = θ, and the two are the same expression
    difference = (printed - eq10).applyfunc(sp.expand)
    assert difference == sp.zeros(3, 3)


def test_note_eq12_eq12_needs_its_limit_at_zero():
    w = sp.symbols("w1:4", real=True)
    printed = slie.exp_so3(sp.Matrix(w))
    at_zero = printed.subs(dict.fromkeys(w, 0))
    assert any(entry.has(sp.nan) or entry == sp.nan for entry in at_zero)
    s = sp.symbols("s", positive=True)
    along_axis = printed.subs({w[0]: s, w[1]: 0, w[2]: 0})
    assert along_axis.applyfunc(lambda e: sp.limit(e, s, 0)) == sp.eye(3)
    np.testing.assert_array_equal(lie.exp_so3(np.zeros(3)), np.eye(3))


@given(st.floats(-3.0, 3.0, **finite))
def test_note_eq12_both_conventions_agree_in_wristlib(theta):
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    np.testing.assert_allclose(lie.exp_so3(axis * theta), lie.exp_so3(axis, theta),
                               atol=1e-15)


# --------------------------------------------------------------------------------------------
# Erratum 4, eqs. (13), (14), (20): ω̂ = [0, 0, 1]ᵀ and exponents without the joint variable


def test_erratum_4_hinge_as_printed_cannot_move():
    q = sp.symbols("q", real=True)
    printed = slie.se3(slie.exp_so3(sp.Matrix([0, 0, 1])), sp.zeros(3, 1))
    assert printed.diff(q) == sp.zeros(4, 4)  # a joint with no joint variable: S = 0
    assert sp.simplify(printed[0, 0] - sp.cos(1)) == 0  # a fixed turn of 1 rad
    assert lie.hat([0.0, 0.0, 1.0]).shape == (3, 3)  # ω̂ is a matrix, not [0, 0, 1]ᵀ


@given(angles)
def test_erratum_4_hinge_and_circle_with_the_joint_variable(q):
    hinge = HingeJoint()
    np.testing.assert_allclose(hinge.G(q)[:3, :3], rz(q), atol=1e-15)
    np.testing.assert_allclose(hinge.S(q)[:, 0], [0, 0, 1, 0, 0, 0], atol=1e-15)
    circle = CircleJoint(0.05)
    # With e^{ω̂q} the child's direction (x axis) is the circle's normal for every q, as the
    # paper says of (14); with the printed e^{ω̂} it would be only at q = 1 rad.
    np.testing.assert_allclose(circle.child_axis(q), circle.position(q) / 0.05, atol=1e-15)


# --------------------------------------------------------------------------------------------
# Erratum 5, eqs. (15)–(16): M is singular, and (16) normalises on the wrong side

a_s, b_s = sp.symbols("a b", positive=True)
t_s = sp.symbols("theta", real=True)


def test_erratum_5_M_of_eq15_has_no_inverse():
    M = sp.diag(a_s, b_s, 0)
    assert M.det() == 0
    with pytest.raises(ValueError):
        M.inv()


def test_erratum_5_corrected_normal_transform():
    M = sp.diag(a_s, b_s, 1)  # the third entry never meets p^circle, whose z is 0
    n_circle = sp.Matrix([sp.cos(t_s), sp.sin(t_s), 0])
    n_ellipse = M.inv().T * n_circle
    tangent = (M * n_circle).diff(t_s)  # p^ellipse = M p^circle with r = 1
    assert sp.simplify(n_ellipse.dot(tangent)) == 0  # M⁻ᵀ n is normal to the ellipse ...
    norm = n_ellipse.subs({a_s: 2, b_s: 1, t_s: 0}).norm()
    assert norm == sp.Rational(1, 2)  # ... but not a unit vector, against (16)'s left side
    joint = EllipseJoint(2.0, 1.0)
    n = np.array(n_ellipse.subs({a_s: 2, b_s: 1, t_s: sp.Rational(7, 10)}).evalf(),
                 dtype=float)[:, 0]
    np.testing.assert_allclose(joint.surface_normal(0.7), n / np.linalg.norm(n), atol=1e-14)


# --------------------------------------------------------------------------------------------
# Erratum 6, eq. (18): (17) is right; (18) turns the child by θ′ at M p(θ), along the radius


def test_erratum_6_eq17_holds_at_the_eccentric_parameter():
    # θ′ = atan((b/a) tan θ) read as an eccentric parameter: the ellipse's normal at
    # (a cos θ′, b sin θ′) has the circle's angle θ, as the paper says beside (17).
    x, y = sp.symbols("x y", real=True)
    gradient = sp.Matrix([(x**2 / a_s**2 + y**2 / b_s**2).diff(v) for v in (x, y)])
    theta_prime = sp.atan(b_s * sp.sin(t_s) / (a_s * sp.cos(t_s)))
    at_eccentric = gradient.subs({x: a_s * sp.cos(theta_prime), y: b_s * sp.sin(theta_prime)})
    assert sp.simplify(at_eccentric[1] / at_eccentric[0] - sp.tan(t_s)) == 0


def test_erratum_6_eq18_places_the_child_where_theta_prime_is_the_radius():
    # (18) puts the child at the scaled point M p(θ), whose direction is θ′; the normal there
    # has tan ψ = (a/b) tan θ: equal to θ′'s (b/a) tan θ only for a = b or sin θ cos θ = 0.
    point = sp.Matrix([a_s * sp.cos(t_s), b_s * sp.sin(t_s)])
    x, y = sp.symbols("x y", real=True)
    gradient = sp.Matrix([(x**2 / a_s**2 + y**2 / b_s**2).diff(v) for v in (x, y)])
    normal = gradient.subs({x: point[0], y: point[1]})
    assert sp.simplify(normal[1] / normal[0] - a_s / b_s * sp.tan(t_s)) == 0
    assert sp.simplify(point[1] / point[0] - b_s / a_s * sp.tan(t_s)) == 0
    gap = sp.factor(sp.simplify(a_s / b_s * sp.tan(t_s) - sp.tan(t_s)))
    assert sp.solve(gap.subs(a_s, 2 * b_s), t_s) == [0]
    # wristlib's "as_printed" ellipse joint (eq. (18) as printed, corrected translation) turns its
    # child by θ′ at M p(θ): along the radius, where cos θ > 0.
    paper = EllipseJoint(0.11, 0.0773, orientation="as_printed")
    q = np.linspace(-1.2, 1.2, 25)[:, None]
    radius = paper.position(q) / np.linalg.norm(paper.position(q), axis=-1, keepdims=True)
    np.testing.assert_allclose(paper.child_axis(q), radius, atol=1e-12)


def test_erratum_6_counterexample_at_45_degrees():
    a, b, theta = 2.0, 1.0, np.pi / 4
    theta_prime = float(scaled_point_angle(theta, a, b))
    normal = float(ellipse_normal_angle(theta, a, b))
    assert np.degrees(theta_prime) == pytest.approx(np.degrees(np.arctan(0.5)), abs=1e-12)
    assert np.degrees(normal) == pytest.approx(np.degrees(np.arctan(2.0)), abs=1e-12)
    # Three different angles: circle normal 45°, θ' 26.57°, ellipse normal 63.43°.
    assert len({round(np.degrees(v), 6) for v in (theta, theta_prime, normal)}) == 3


@given(lengths, lengths, st.floats(0.05, np.pi / 2 - 0.05, **finite))
def test_erratum_6_the_radial_axis_strays_from_the_normal(a, b, q):
    radial = EllipseJoint(a, b, orientation="radial")
    normal = EllipseJoint(a, b, orientation="normal")
    assert float(normal.normal_deviation(q)) == pytest.approx(0.0, abs=1e-12)
    # Closed form of the stray: tan(ψn − ψr) = (k − 1/k) tan q / (1 + tan² q), k = a / b.
    k = a / b
    expected = abs(np.arctan((k - 1 / k) * np.tan(q) / (1 + np.tan(q) ** 2)))
    assert float(radial.normal_deviation(q)) == pytest.approx(expected, abs=1e-12)


def test_erratum_6_largest_stray_for_the_papers_xy_section():
    q = np.linspace(-np.pi / 2, np.pi / 2, 181)[:, None]  # contains ±π/4, where it peaks
    radial = EllipseJoint(PAPER_RADII[0], PAPER_RADII[1], orientation="radial")
    k = PAPER_RADII[0] / PAPER_RADII[1]
    largest = radial.normal_deviation(q).max()
    assert largest == pytest.approx(np.arctan((k - 1 / k) / 2), abs=1e-12)
    assert 19.0 < np.degrees(largest) < 20.5


# --------------------------------------------------------------------------------------------
# Erratum 7, eqs. (17), (18), (23): atan loses the quadrant


def test_erratum_7_atan_points_the_child_into_the_ellipse():
    theta = 3 * np.pi / 4
    printed = scaled_point_angle_as_printed(theta, 1.0, 1.0)
    assert printed == pytest.approx(-np.pi / 4)  # a circle, and still not θ
    assert scaled_point_angle(theta, 1.0, 1.0) == pytest.approx(theta)
    paper = EllipseJoint(0.110, 0.0773, orientation="as_printed")
    assert np.dot(paper.child_axis(theta), paper.surface_normal(theta)) < 0  # inward
    radial = EllipseJoint(0.110, 0.0773, orientation="radial")
    assert np.dot(radial.child_axis(theta), radial.surface_normal(theta)) > 0


@given(st.floats(-np.pi / 2 + 1e-6, np.pi / 2 - 1e-6, **finite))
def test_erratum_7_atan_is_right_on_the_wrists_range(theta):
    # |θ| < 90°, the half where cos θ > 0: atan and atan2 agree, so the paper's results stand.
    assert scaled_point_angle_as_printed(theta, 0.11, 0.0773) == pytest.approx(
        scaled_point_angle(theta, 0.11, 0.0773), abs=1e-15)


# --------------------------------------------------------------------------------------------
# Erratum 8, eq. (18): sine and cosine swapped against (14), θ and q mixed


def test_erratum_8_eq18_as_printed_is_not_the_circle_joint_at_a_equal_b():
    q = sp.symbols("q", real=True)
    r = sp.symbols("r", positive=True)
    rotation = slie.exp_so3(sp.Matrix([0, 0, 1]), q)  # e^{ω̂ atan(b sin q / a cos q)}, a = b
    p_printed = sp.Matrix([r * sp.sin(q), r * sp.cos(q), 0])
    alignment = sp.simplify(rotation[:, 0].dot(p_printed / r))
    assert sp.simplify(alignment - sp.sin(2 * q)) == 0  # cos of the angle from the radius
    assert alignment.subs(q, 0) == 0  # at rest the child is perpendicular to its radius


@given(angles, lengths)
def test_erratum_8_corrected_ellipse_joint_reduces_to_the_circle_joint(q, r):
    for orientation in ("normal", "radial"):
        np.testing.assert_allclose(EllipseJoint(r, r, orientation=orientation).G(q),
                                   CircleJoint(r).G(q), atol=1e-15)


# --------------------------------------------------------------------------------------------
# Note (not an erratum), text beside (18): 長径 ar, 短径 br are the semi-axes; ar is the
# longer only if a ≥ b


def test_note_semi_axes_ar_and_br_are_semi_axes():
    joint = EllipseJoint(0.03, 0.05)  # a < b: "ar" is then the short one
    q = np.linspace(-np.pi, np.pi, 3601)[:, None]
    p = joint.position(q)
    assert np.ptp(p[:, 0]) == pytest.approx(2 * 0.03, rel=1e-6)  # the axis is 2a, not a
    assert np.abs(p[:, 0]).max() == pytest.approx(0.03, rel=1e-12)
    assert np.abs(p[:, 1]).max() > np.abs(p[:, 0]).max()


# --------------------------------------------------------------------------------------------
# Erratum 9, eqs. (20) and (22): the rotation and p^sphere use different polar conventions

th_s, ph_s = sp.symbols("theta phi", real=True)


def rotation_20():
    return (slie.exp_so3(sp.Matrix([1, 0, 0]), th_s)
            * slie.exp_so3(sp.Matrix([0, 0, 1]), ph_s))


def polar_22():
    return sp.Matrix([sp.sin(th_s) * sp.cos(ph_s), sp.sin(th_s) * sp.sin(ph_s), sp.cos(th_s)])


def test_erratum_9_no_body_axis_of_eq20_follows_p_sphere():
    R, u = rotation_20(), polar_22()
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    # At θ = 0 the axis must be e_z for every φ ...
    at_pole = sp.solve(list((R * w - u).subs(th_s, 0)), list(w), dict=True)
    assert at_pole == [{w[0]: 0, w[1]: 0, w[2]: 1}]
    # ... and then it misses p^sphere at θ = π/2 for every φ but one.
    miss = (R * sp.Matrix([0, 0, 1]) - u).subs(th_s, sp.pi / 2)
    assert sp.simplify(miss.dot(miss)) == sp.simplify(2 + 2 * sp.sin(ph_s))
    # The text's child on the Y axis: R e_y is not p^sphere at rest either.
    assert (R * sp.Matrix([0, 1, 0])).subs({th_s: 0, ph_s: 0}) != u.subs({th_s: 0, ph_s: 0})


def test_erratum_9_consistent_rotation_has_p_sphere_as_its_z_axis():
    R = slie.exp_so3(sp.Matrix([0, 0, 1]), ph_s) * slie.exp_so3(sp.Matrix([0, 1, 0]), th_s)
    assert (R[:, 2] - polar_22()).applyfunc(sp.simplify) == sp.zeros(3, 1)


@given(angles, st.floats(0.2, np.pi - 0.2, **finite), lengths)
def test_erratum_9_wristlib_sphere_joints(phi, theta, r):
    q = np.array([theta, phi])
    consistent = SphereJoint(r)
    np.testing.assert_allclose(consistent.child_axis(q), consistent.position(q) / r, atol=1e-14)
    printed = SphereJoint(r, orientation="as_printed")
    np.testing.assert_allclose(printed.rotation(q), rx(theta) @ rz(phi), atol=1e-14)
    np.testing.assert_allclose(printed.position(q), consistent.position(q), atol=1e-15)


def test_erratum_9_printed_sphere_axis_is_off_its_radius():
    printed = SphereJoint(0.05, orientation="as_printed")
    q = np.array([np.pi / 2, 0.3])
    assert printed.normal_deviation(q) > np.radians(45)


# --------------------------------------------------------------------------------------------
# Erratum 10, eq. (23): the same (a, b) in both factors, c in none, no G0


def test_erratum_10_printed_rotation_ignores_c():
    a, b, c = sp.symbols("a b c", positive=True)
    factor_1 = sp.atan(b * sp.sin(th_s) / (a * sp.cos(th_s)))
    factor_2 = sp.atan(b * sp.sin(ph_s) / (a * sp.cos(ph_s)))
    R = (slie.exp_so3(sp.Matrix([1, 0, 0]), factor_1)
         * slie.exp_so3(sp.Matrix([0, 0, 1]), factor_2))
    M = sp.diag(a, b, c)
    normal = M.inv() * polar_22()  # the outward normal of the ellipsoid at M p^sphere
    assert c not in R.free_symbols
    assert c in normal.free_symbols
    # θ is measured from z (semi-axis c) in a plane that turns with φ: the polar angle of the
    # scaled point M u depends on c and on φ, the printed first factor on neither.
    scaled = M * polar_22()
    tan_polar = sp.sqrt(scaled[0] ** 2 + scaled[1] ** 2) / scaled[2]
    assert {c, ph_s} <= tan_polar.free_symbols
    assert not {c, ph_s} & factor_1.free_symbols
    expected = sp.sqrt(a**2 * sp.cos(ph_s) ** 2 + b**2 * sp.sin(ph_s) ** 2) * sp.tan(th_s) / c
    assert sp.simplify(tan_polar**2 - expected**2) == 0


def test_erratum_10_printed_rotation_is_far_from_the_normal_at_the_wrists_rest():
    q = np.array([np.pi / 2 - 0.2, 0.4])  # near the wrist's rest on the x semi-axis
    paper = EllipsoidJoint(PAPER_RADII, orientation="as_printed")
    normal = EllipsoidJoint(PAPER_RADII, orientation="normal")
    assert normal.normal_deviation(q) == pytest.approx(0.0, abs=1e-12)
    assert paper.normal_deviation(q) > np.radians(45)
    np.testing.assert_allclose(paper.position(q), normal.position(q), atol=1e-15)


@given(st.floats(0.2, np.pi - 0.2, **finite), angles)
def test_erratum_10_corrected_normal_convention_on_the_ellipsoid(theta, phi):
    q = np.array([theta, phi])
    joint = EllipsoidJoint(PAPER_RADII, orientation="normal")
    p = joint.position(q)
    assert np.sum((p / PAPER_RADII) ** 2) == pytest.approx(1.0, abs=1e-12)
    n = (p / PAPER_RADII**2) / np.linalg.norm(p / PAPER_RADII**2)  # gradient of the quadric
    np.testing.assert_allclose(joint.child_axis(q), n, atol=1e-12)


# The headline numbers that the errata and the ellipsoid-joint chapter print, over the wrist's
# range of motion of the errata chapter: flexion φ from −70° to +60°, deviation within ±25°.


def wrist_range() -> np.ndarray:
    theta = np.pi / 2 + np.radians(np.linspace(-25, 25, 51))
    theta = theta[np.abs(theta - np.pi / 2) > 1e-9]  # atan's jump (erratum 7) is not a pose
    phi = np.radians(np.linspace(-70, 60, 131))
    return np.stack(np.meshgrid(theta, phi, indexing="ij"), axis=-1)


def best_signed_axis_degrees(joint, q) -> float:
    return float(np.degrees(joint.axis_deviations(q).reshape(-1, 6).max(axis=0).min()))


def test_headline_numbers_of_the_errata():
    q = wrist_range()
    worst = {o: float(np.degrees(EllipsoidJoint(PAPER_RADII, orientation=o)
                                 .normal_deviation(q).max()))
             for o in ("sphere", "radial", "normal")}
    assert round(worst["sphere"], 1) == 14.9  # OpenSim's convention
    assert round(worst["radial"], 1) == 26.2  # 26.15: nearly twice the sphere's
    assert worst["normal"] < 1e-9
    printed = EllipsoidJoint(PAPER_RADII, orientation="as_printed")
    printed_ellipsoid = best_signed_axis_degrees(printed, q)
    assert round(printed_ellipsoid, 1) == 83.4
    assert printed_ellipsoid > 80  # "no axis of the child stays within 80° of the normal"
    printed_sphere = best_signed_axis_degrees(SphereJoint(0.05, orientation="as_printed"), q)
    assert round(printed_sphere, 1) == 113.1  # "more than 100°"
    assert best_signed_axis_degrees(SphereJoint(0.05), q) < 1e-4


def test_headline_numbers_of_the_ellipsoid_joint_chapter():
    # The chapter's grid spans the capture's ranges: flexion −70° to +60°, deviation −25° to 15°.
    truth = json.loads((REPO / "data" / "wrist_capture_truth.json").read_text(encoding="utf-8"))
    radii = np.array(truth["radii"])
    flex, dev = np.meshgrid(np.linspace(*truth["flexion_range_rad"], 53),
                            np.linspace(*truth["deviation_range_rad"], 29))
    q = wrist_q(flex, dev)
    worst = {o: float(np.degrees(EllipsoidJoint(radii, orientation=o).normal_deviation(q).max()))
             for o in ("sphere", "radial")}
    assert (round(worst["sphere"], 1), round(worst["radial"], 1)) == (14.9, 26.1)
    best = best_signed_axis_degrees(EllipsoidJoint(radii, orientation="as_printed"), q)
    assert round(best, 1) == 83.4  # "even the best of its six signed axes strays up to 83°"


def angle_between(u, v):
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.sum(u * v, axis=-1))


@given(st.lists(st.floats(0.01, 0.3, **finite), min_size=3, max_size=3),
       st.lists(st.floats(-1.0, 1.0, **finite), min_size=3, max_size=3))
def test_u_is_never_farther_from_the_normal_than_M_u(radii, direction):
    # Power-mean inequality: with w_i = u_i², (Σ w_i / m_i)⁻¹ ≤ (Σ w_i m_i²)^(1/2), which is
    # cos∠(u, M⁻¹u) ≥ cos∠(Mu, M⁻¹u); both angles are below 90°.
    u = np.asarray(direction)
    if np.linalg.norm(u) < 1e-3:
        return
    u = u / np.linalg.norm(u)
    m = np.asarray(radii)
    normal = u / m
    assert angle_between(u, normal) <= angle_between(m * u, normal) + 1e-12
    w = u**2
    assert 1 / np.sum(w / m) <= np.sqrt(np.sum(w * m**2)) * (1 + 1e-12)


def test_u_between_radius_and_normal_symbolically_in_the_plane():
    # In the plane the three tangents obey tan ψ · tan θ′ = tan² θ: θ lies between them.
    a, b = sp.symbols("a b", positive=True)
    x = sp.symbols("x", positive=True)
    assert sp.simplify((a / b * sp.tan(x)) * (b / a * sp.tan(x)) - sp.tan(x) ** 2) == 0


# --------------------------------------------------------------------------------------------
# Erratum 11, eq. (24): T⁻¹ T̂ for T⁻¹ Ṫ


def test_erratum_11_body_twist_is_T_inverse_T_dot():
    t = sp.symbols("t", real=True)
    alpha = sp.Function("alpha")(t)
    position = sp.Matrix([sp.Function(n)(t) for n in ("x", "y", "z")])
    T = slie.se3(slie.exp_so3(sp.Matrix([0, 0, 1]), alpha), position)
    twist = (slie.inv_se3(T) * T.diff(t)).applyfunc(sp.simplify)
    assert twist[3, :] == sp.zeros(1, 4)  # bottom row of an element of se(3)
    assert (twist[:3, :3] + twist[:3, :3].T).applyfunc(sp.simplify) == sp.zeros(3, 3)
    omega_v = slie.twist_vee(twist)
    assert sp.simplify(omega_v[2] - alpha.diff(t)) == 0
    expected_v = slie.exp_so3(sp.Matrix([0, 0, 1]), alpha).T * position.diff(t)
    assert (omega_v[3:, 0] - expected_v).applyfunc(sp.simplify) == sp.zeros(3, 1)


# --------------------------------------------------------------------------------------------
# Checked, correct: (25) and (26) follow from (8) and (24*)


def test_eq25_follows_from_eq8_and_eq24_symbolically():
    # Non-commuting symbols stand for the 4x4 matrices: T_{i-1} = A, G_i = B, their inverses
    # and derivatives. d(AB) = dA B + A dB is the only rule used.
    A, B, Ai, Bi, dA, dB = sp.symbols("A B A_inv B_inv dA dB", commutative=False)
    lhs = Bi * Ai * (dA * B + A * dB)  # T_i⁻¹ Ṫ_i with T_i = A B
    rhs = Bi * (Ai * dA) * B + Bi * dB  # G⁻¹ v̂_{i-1} G + G⁻¹ Ġ, eq. (25)
    difference = sp.expand(lhs - rhs).subs(Ai * A, 1)
    assert sp.expand(difference) == 0


@given(st.lists(st.floats(-1.0, 1.0, **finite), min_size=13, max_size=13))
def test_eq25_and_eq26_numerically_for_a_two_link_chain(values):
    xi1 = np.array(values[:6])
    xi2 = np.array(values[6:12])
    t = values[12]
    h = 1e-6

    def pose(s):
        return lie.exp_se3(xi1 * s) @ lie.exp_se3(xi2 * s)

    T = pose(t)
    direct = lie.twist_vee(lie.inv_se3(T) @ (pose(t + h) - pose(t - h)) / (2 * h), atol=1e-6)
    G2 = lie.exp_se3(xi2 * t)
    recursive = lie.adjoint(lie.inv_se3(G2)) @ xi1 + xi2  # eq. (26), u_i = ξ_i here
    # Central differences: error ~ h² |ξ|³ ≈ 1e-12 for |ξ| ≤ 2.5; 1e-7 is far above that and far
    # below any real disagreement.
    np.testing.assert_allclose(direct, recursive, atol=1e-7)


# --------------------------------------------------------------------------------------------
# Erratum 12, eqs. (28)–(29): θ̇ for q̇, and a transpose that makes S n × 6


@given(st.floats(0.3, np.pi - 0.3, **finite), angles, st.floats(-2, 2, **finite),
       st.floats(-2, 2, **finite))
def test_erratum_12_S_is_6_by_dof_and_u_is_S_q_dot(theta, phi, rate_theta, rate_phi):
    joint = EllipsoidJoint(PAPER_RADII)
    q = np.array([theta, phi])
    q_dot = np.array([rate_theta, rate_phi])
    S = joint.S(q)
    assert S.shape == (6, 2)
    with pytest.raises(ValueError):
        S.T @ q_dot  # the paper's transposed S has 6 columns for 2 joint rates
    h = 1e-6
    G_dot = (joint.G(q + h * q_dot) - joint.G(q - h * q_dot)) / (2 * h)
    u = lie.twist_vee(lie.inv_se3(joint.G(q)) @ G_dot, atol=1e-6)
    np.testing.assert_allclose(S @ q_dot, u, atol=1e-7)  # eq. (28) with q̇, error ~ h²


# --------------------------------------------------------------------------------------------
# Checked, plausible: Section 5's 4.56 cm sphere on a cap of an 11 cm ellipsoid


def cap_points(half_width: float, n: int = 4000, seed: int = 5) -> np.ndarray:
    """Points of the paper's ellipsoid whose direction is within ``half_width`` of +x."""
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(4 * n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    u = u[u[:, 0] >= np.cos(half_width)][:n]
    return u * PAPER_RADII


def test_section5_small_sphere_on_a_cap_is_plausible():
    a, b, c = PAPER_RADII
    small = fit_sphere(cap_points(np.radians(10)))
    # A sphere on a small cap at the +x tip has the cap's curvature, between the principal radii
    # of curvature there, c²/a = 3.4 cm and b²/a = 5.4 cm — far below the radii 11, 7.7, 6.1 cm.
    assert c**2 / a < small.radius < b**2 / a
    assert 0 < small.center[0] < a  # its centre sits on the hand's side of the ellipsoid's
    radii = [fit_sphere(cap_points(np.radians(w))).radius for w in (10, 40, 70)]
    assert np.all(np.diff(radii) > 0)
