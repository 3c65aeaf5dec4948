"""The SymPy joints of wristlib.symbolic.joints agree with the numeric ones and prove the errata."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from wristlib import joints as nj
from wristlib.errors import WristlibError
from wristlib.symbolic import joints as sj

th, ph, q1, q2, q3 = sp.symbols("theta phi q1 q2 q3", real=True)
a, b, c, r = sp.symbols("a b c r", positive=True)
RADII = (0.110, 0.0773, 0.0614)
rng = np.random.default_rng(13)


def _numeric(expr, variables, values):
    # cse: the frames are long expressions; lambdify is handed the shared form, as
    # lambdify_jacobian does, since walking the whole tree again is most of its time
    shared = sp.cse(expr, list=False)
    f = sp.lambdify(variables, shared[1], "numpy", cse=lambda _: shared)
    return np.array([np.array(f(*v), dtype=float) for v in values])


PLANAR = [(nj.HingeJoint(), sj.hinge(th)),
          (nj.CircleJoint(0.05), sj.circle(th, 0.05))]
PLANAR += [(nj.EllipseJoint(0.11, 0.06, o), sj.ellipse(th, 0.11, 0.06, o))
           for o in nj.ELLIPSE_ORIENTATIONS]
SPATIAL = [(nj.SphereJoint(0.07, o), sj.sphere(th, ph, 0.07, o)) for o in ("radial", "as_printed")]
SPATIAL += [(nj.SphereJoint(0.0), sj.sphere(th, ph, 0))]
SPATIAL += [(nj.EllipsoidJoint(RADII, o), sj.ellipsoid(th, ph, RADII, o))
            for o in nj.ELLIPSOID_ORIENTATIONS]


@pytest.mark.parametrize(("joint", "G"), PLANAR, ids=[repr(j) for j, _ in PLANAR])
def test_planar_symbolic_G_and_S_match_numeric(joint, G):
    q = rng.uniform(-np.pi, np.pi, (12, 1))
    assert np.allclose(_numeric(G, [th], q), joint.G(q), atol=1e-12)
    S = sj.joint_jacobian(G, [th], simplify="none")
    assert np.allclose(_numeric(S, [th], q), joint.S(q), atol=1e-10)


@pytest.mark.parametrize(("joint", "G"), SPATIAL, ids=[repr(j) for j, _ in SPATIAL])
def test_spatial_symbolic_G_and_S_match_numeric(joint, G):
    q = rng.uniform([0.1, -np.pi], [np.pi - 0.1, np.pi], (12, 2))
    assert np.allclose(_numeric(G, [th, ph], q), joint.G(q), atol=1e-12)
    S = sj.joint_jacobian(G, [th, ph], simplify="none")
    assert np.allclose(_numeric(S, [th, ph], q), joint.S(q), atol=1e-10)


def test_simbody_symbolic_matches_numeric():
    q = rng.uniform(-np.pi, np.pi, (12, 3))
    G = sj.simbody_ellipsoid(q1, q2, q3, RADII)
    joint = nj.SimbodyEllipsoidJoint(RADII)
    assert np.allclose(_numeric(G, [q1, q2, q3], q), joint.G(q), atol=1e-12)
    S = sj.joint_jacobian(G, [q1, q2, q3], simplify="none")
    assert np.allclose(_numeric(S, [q1, q2, q3], q), joint.S(q), atol=1e-10)


def test_closed_form_jacobians():
    """Eq. (29) in closed form: the circle's twist is constant, the hinge's is a pure spin."""
    assert sj.joint_jacobian(sj.hinge(th), [th]) == sp.Matrix([0, 0, 1, 0, 0, 0])
    assert sj.joint_jacobian(sj.circle(th, r), [th]) == sp.Matrix([0, 0, 1, 0, r, 0])
    S = sj.joint_jacobian(sj.sphere(th, ph, r), [th, ph])
    assert sp.simplify(S - sp.Matrix([[0, -sp.sin(th)], [1, 0], [0, sp.cos(th)], [r, 0],
                                      [0, r * sp.sin(th)], [0, 0]])) == sp.zeros(6, 2)


def test_as_printed_exponents_lack_the_variable():
    """Eqs. (13)–(14) as printed: e^{ω̂} does not move, so the hinge's S is zero."""
    assert sj.joint_jacobian(sj.hinge_as_printed(), [th]) == sp.zeros(6, 1)
    S = sj.joint_jacobian(sj.circle_as_printed(th, r), [th])
    assert S[:3, :] == sp.zeros(3, 1)  # no rotation rate: the child does not turn


def test_printed_M_is_singular_and_the_2x2_block_is_not():
    assert sj.scale_matrix_as_printed(a, b).det() == 0
    assert sp.simplify(sj.scale_matrix(a, b).det() - a * b) == 0
    n = sj.ellipse_normal(th, a, b)
    tangent = sj.ellipse_translation(th, a, b).diff(th)[:2, 0]
    assert sp.simplify(n.dot(tangent)) == 0  # (M⁻¹)ᵀ n^circle is the ellipse's normal
    assert sp.simplify(n.dot(n).subs(th, sp.pi / 4) - 1) != 0  # ... but not a unit vector


def test_eq_18_swaps_sine_and_cosine():
    printed = sj.ellipse_translation_as_printed(th, a, b)
    assert printed.subs(th, 0) == sp.Matrix([0, b, 0])
    assert sj.ellipse_translation(th, a, b).subs(th, 0) == sp.Matrix([a, 0, 0])
    # the printed point is the corrected one at π/2 - q: it runs the other way round
    assert sp.simplify(printed - sj.ellipse_translation(sp.pi / 2 - th, a, b)) == sp.zeros(3, 1)


def test_normal_radial_and_circle_angles():
    """tan ψ = (a/b) tan θ, tan θ′ = (b/a) tan θ, so tan ψ tan θ′ = tan² θ."""
    x = sp.symbols("x", positive=True)  # θ in the first quadrant, where atan2 = atan
    tan_psi = sp.tan(sj.ellipse_normal_angle(x, a, b))
    tan_prime = sp.tan(sj.scaled_point_angle(x, a, b))
    assert sp.simplify(tan_psi - a / b * sp.tan(x)) == 0
    assert sp.simplify(tan_prime - b / a * sp.tan(x)) == 0
    assert sp.simplify(tan_psi * tan_prime - sp.tan(x) ** 2) == 0


def test_atan_loses_the_quadrant():
    theta = 3 * sp.pi / 4
    assert sp.simplify(sj.scaled_point_angle(theta, 2, 1) - sj.scaled_point_angle_as_printed(
        theta, 2, 1) - sp.pi) == 0


def test_sphere_as_printed_child_frame_does_not_follow_p():
    """Eq. (20)'s Rx(θ) Rz(φ) against eq. (22)'s p^sphere: Rᵀ u is not constant."""
    R = sj.sphere_rotation_as_printed(th, ph)
    in_child = sp.simplify(R.T * sj.polar_direction(th, ph))
    assert in_child.subs({th: 0, ph: 0}) == sp.Matrix([0, 0, 1])
    assert sp.simplify(in_child.subs({th: sp.pi / 2, ph: 0})) == sp.Matrix([1, 0, 0])
    # the corrected rotation keeps u on the child's z axis everywhere
    R_ok = sj.sphere_rotation(th, ph)
    assert sp.simplify(R_ok.T * sj.polar_direction(th, ph)) == sp.Matrix([0, 0, 1])


def test_eq_20_form_never_puts_z_along_p_off_the_yz_plane():
    """Any Rx(α) Rz(β) has its z axis (0, -sin α, cos α) in the yz plane."""
    al, be = sp.symbols("alpha beta", real=True)
    z = (sj.rotation_about(0, al) * sj.rotation_about(2, be))[:, 2]
    assert sp.simplify(z - sp.Matrix([0, -sp.sin(al), sp.cos(al)])) == sp.zeros(3, 1)


def test_bad_orientation_names_raise():
    with pytest.raises(ValueError, match="orientation"):
        sj.ellipse(th, a, b, "sphere")
    with pytest.raises(ValueError, match="orientation"):
        sj.sphere(th, ph, r, "normal")
    with pytest.raises(ValueError, match="orientation"):
        sj.ellipsoid(th, ph, RADII, "tangent")


@pytest.mark.parametrize("axis", [-1, 3, 1.5, True, "x", None])
def test_rotation_about_needs_an_axis_0_1_or_2(axis):
    """-1 was silently the z rotation (a Python index) and 3 an IndexError."""
    q = sp.Symbol("q")
    with pytest.raises(WristlibError, match="axis must be 0, 1 or 2"):
        sj.rotation_about(axis, q)


def test_ellipsoid_radii_must_be_three_positive_semi_axes_not_a_string():
    th, ph = sp.symbols("theta phi")
    with pytest.raises(WristlibError, match="not a string.*; got 'abc'"):
        sj.ellipsoid(th, ph, "abc")  # iterated per character: the symbols a, b, c
    with pytest.raises(WristlibError, match=r"three positive semi-axes.*got \[1, -1, 1\]"):
        sj.ellipsoid(th, ph, [1, -1, 1])
    with pytest.raises(WristlibError, match=r"three positive semi-axes.*got \[1, 0, 1\]"):
        sj.ellipsoid(th, ph, [1, 0, 1])
    assert sj.ellipsoid(th, ph, [a, b, c]).shape == (4, 4)


def test_the_normal_and_radial_frames_need_a_symbolic_theta():
    """Their x axis is ∂p/∂θ; a number gave SymPy's "Can't calculate derivative wrt 0.3"."""
    ph = sp.Symbol("phi")
    with pytest.raises(WristlibError, match="theta must be a SymPy symbol"):
        sj.ellipsoid(0.3, ph, [a, b, c], "normal")
    assert sj.ellipsoid(0.3, ph, [a, b, c], "sphere").shape == (4, 4)


def test_eq_19_moves_the_joint_rigidly_and_leaves_S_unchanged():
    beta = sp.symbols("beta", real=True)
    p0 = sp.Matrix(sp.symbols("x0 y0 z0", real=True))
    G0 = sp.Matrix.vstack(sp.Matrix.hstack(sj.rotation_about(2, beta), p0),
                          sp.Matrix([[0, 0, 0, 1]]))
    x = sp.symbols("x", positive=True)
    local = sj.ellipse(x, a, b, "normal")
    placed = G0 * local
    # The child's point and axes move by the one rigid motion G0 ...
    moved = G0[:3, :3] * local[:3, 3] + p0
    # (products of sums: equal once expanded)
    assert (placed[:3, 3] - moved).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (placed[:3, :3] - G0[:3, :3] * local[:3, :3]).applyfunc(sp.expand) == sp.zeros(3, 3)
    # ... the initial pose is G0 times the ellipse joint's rest, the child at (a, 0, 0) ...
    rest = placed.subs(x, 0)
    at_rest = G0[:3, :3] * sp.Matrix([a, 0, 0]) + p0
    assert (rest[:3, 3] - at_rest).applyfunc(sp.expand) == sp.zeros(3, 1)
    # ... and the twist in the child's frame, S = (G⁻¹ ∂G/∂q)^∨, does not see G0.
    # (simplified, β and p0 are gone from S_placed: the two are the same expression)
    assert sj.joint_jacobian(placed, [x]) == sj.joint_jacobian(local, [x])


def test_eq_20_is_a_rotation_and_turns_the_childs_axes():
    R = sj.sphere_rotation_as_printed(th, ph)
    assert R == sj.rotation_about(0, th) * sj.rotation_about(2, ph)
    assert (R.T * R).applyfunc(sp.simplify) == sp.eye(3)
    assert sp.simplify(R.det()) == 1
    expected_y = sp.Matrix([-sp.sin(ph), sp.cos(ph) * sp.cos(th), sp.cos(ph) * sp.sin(th)])
    assert (R[:, 1] - expected_y).applyfunc(sp.simplify) == sp.zeros(3, 1)
    # Its y axis is a polar parametrisation of the sphere with the pole on x: unit length and
    # θ the longitude about x (the x component does not depend on θ).
    assert sp.simplify(expected_y.dot(expected_y)) == 1
    assert not R[0, 1].has(th)
    # And its twist is the pair of axes seen from the child: e_x turned back by Rz(φ), then e_z.
    S = sj.joint_jacobian(sj.sphere(th, ph, 0, "as_printed"), [th, ph])
    assert (S[:3, 0] - sj.rotation_about(2, ph).T * sp.Matrix([1, 0, 0])).applyfunc(
        sp.simplify) == sp.zeros(3, 1)
    assert S[:3, 1] == sp.Matrix([0, 0, 1])
    assert S[3:, :] == sp.zeros(3, 2)
