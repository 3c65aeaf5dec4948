"""The joint Jacobian S(q) of eq. (29) for every joint: finite differences of G, and SymPy."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from wristlib import lie
from wristlib.ik import position_jacobian
from wristlib.joints import (
    ELLIPSE_ORIENTATIONS,
    ELLIPSOID_ORIENTATIONS,
    CircleJoint,
    EllipseJoint,
    EllipsoidJoint,
    HingeJoint,
    SimbodyEllipsoidJoint,
    SphereJoint,
)
from wristlib.symbolic import joints as sj
from wristlib.symbolic.jacobian import joint_jacobian, lambdify_jacobian

RADII = (0.110, 0.0773, 0.0614)  # the paper's wrist ellipsoid, Section 3.3 (m)
G0 = lie.exp_se3(np.array([0.4, -0.2, 0.7, 0.03, -0.02, 0.01]))
rng = np.random.default_rng(29)


def joints(G0=None):
    out = [HingeJoint(G0=G0), CircleJoint(0.05, G0=G0), SphereJoint(0.0, G0=G0),
           SphereJoint(0.0456, G0=G0), SphereJoint(0.0456, "as_printed", G0=G0),
           SimbodyEllipsoidJoint(RADII, G0=G0)]
    out += [EllipseJoint(0.11, 0.0773, o, G0=G0) for o in ELLIPSE_ORIENTATIONS]
    out += [EllipsoidJoint(RADII, o, G0=G0) for o in ELLIPSOID_ORIENTATIONS]
    return out


JOINTS = joints() + joints(G0)
IDS = [repr(j) + (" G0" if k >= len(JOINTS) // 2 else "") for k, j in enumerate(JOINTS)]


def sample_q(joint, n=40):
    """Joint variables away from where the 'as_printed' conventions jump (atan at cos = 0)."""
    q = rng.uniform(-np.pi, np.pi, (n, joint.dof))
    # keep |cos q| >= 0.1 so that a central difference never straddles atan's jump
    return np.where(np.abs(np.cos(q)) < 0.1, q + 0.3, q)


def fd_twists(joint, q, h=1e-6):
    """``(G⁻¹ (G(q + h e_k) − G(q − h e_k)) / 2h)^∨``, shape (n, 6, dof)."""
    Ginv = lie.inv_se3(joint.G(q))
    cols = []
    for k in range(joint.dof):
        e = np.zeros(joint.dof)
        e[k] = h
        dG = (joint.G(q + e) - joint.G(q - e)) / (2 * h)
        cols.append(lie.twist_vee(Ginv @ dG, atol=1e-6))
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_S_against_finite_differences_of_G(joint):
    q = sample_q(joint)
    S = joint.S(q)
    assert S.shape == (len(q), 6, joint.dof)
    # central difference: truncation ~ h²|G'''| ≈ 1e-12, rounding ~ ε/h ≈ 1e-10 (joint
    # quantities are O(1) rad and O(0.1) m), so 1e-8 leaves a margin of 100 and no more.
    np.testing.assert_allclose(S, fd_twists(joint, q), atol=1e-8)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_S_is_the_vee_of_G_inverse_dG(joint):
    """Eq. (27): the analytic dG gives matrices in se(3), and S holds their vees as columns."""
    q = sample_q(joint)
    X = lie.inv_se3(joint.G(q))[:, None] @ joint.dG(q)  # (n, dof, 4, 4)
    np.testing.assert_allclose(X[..., 3, :], 0.0, atol=1e-15)
    np.testing.assert_allclose(X[..., :3, :3] + np.swapaxes(X[..., :3, :3], -1, -2), 0.0,
                               atol=1e-12)
    np.testing.assert_allclose(joint.S(q), np.swapaxes(lie.twist_vee(X), -1, -2), atol=1e-13)


@pytest.mark.parametrize("make", [
    lambda G: SphereJoint(0.0456, G0=G),
    lambda G: EllipsoidJoint(RADII, "normal", G0=G),
    lambda G: SimbodyEllipsoidJoint(RADII, G0=G),
    lambda G: EllipseJoint(0.11, 0.0773, "radial", G0=G),
], ids=["sphere", "ellipsoid-normal", "simbody", "ellipse-radial"])
@given(xi=st.lists(st.floats(-2, 2), min_size=6, max_size=6),
       seed=st.integers(0, 2**16))
# A dependence on G0 would show for almost every G0 and q (it is not a property of special
# poses), so 25 examples of 8 configurations each falsify it as surely as the default 100.
@settings(max_examples=25)
def test_S_does_not_depend_on_G0(make, xi, seed):
    """G0 cancels in G⁻¹ ∂G/∂q (eq. 19 into eq. 29): body twists see only the joint."""
    base = make(None)
    moved = make(lie.exp_se3(np.array(xi)))
    q = np.random.default_rng(seed).uniform(-3, 3, (8, base.dof))
    np.testing.assert_allclose(moved.S(q), base.S(q), atol=1e-13)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_position_rows_are_R_times_v(joint):
    """∂p/∂q_k = R v_k: the position rows used by the inverse kinematics."""
    q = sample_q(joint)
    J = position_jacobian(joint, q)
    h = 1e-6
    fd = np.stack([(joint.position(q + h * e) - joint.position(q - h * e)) / (2 * h)
                   for e in np.eye(joint.dof)], axis=-1)
    np.testing.assert_allclose(J, fd, atol=1e-9)  # position only: rounding ε·0.1/h ≈ 1e-11
    np.testing.assert_allclose(J, np.swapaxes(joint.dG(q)[..., :3, 3], -1, -2), atol=1e-15)


# --------------------------------------------------------------------------------------------
# against the SymPy forms of eq. (29)

q_, th_, ph_ = sp.symbols("q theta phi", real=True)
r_, a_, b_, c_ = sp.symbols("r a b c", positive=True)

SYMBOLIC = [
    ("hinge", HingeJoint(), sj.hinge(q_), [q_], ()),
    ("circle", CircleJoint(0.05), sj.circle(q_, r_), [q_], (0.05,)),
    *[(f"ellipse-{o}", EllipseJoint(0.11, 0.0773, o), sj.ellipse(q_, a_, b_, o), [q_],
       (0.11, 0.0773)) for o in ELLIPSE_ORIENTATIONS],
    ("sphere-0", SphereJoint(0.0), sj.sphere(th_, ph_, 0), [th_, ph_], ()),
    ("sphere", SphereJoint(0.0456), sj.sphere(th_, ph_, r_), [th_, ph_], (0.0456,)),
    ("sphere-as_printed", SphereJoint(0.0456, "as_printed"), sj.sphere(th_, ph_, r_, "as_printed"),
     [th_, ph_], (0.0456,)),
    ("ellipsoid-sphere", EllipsoidJoint(RADII, "sphere"),
     sj.ellipsoid(th_, ph_, (a_, b_, c_), "sphere"), [th_, ph_], RADII),
]


def _params(G, values):
    """The free parameters of a symbolic joint, in the order r, a, b, c, that it uses."""
    used = [s for s in (r_, a_, b_, c_) if G.has(s)]
    assert len(used) == len(values)
    return used


@pytest.mark.parametrize("name, joint, G, variables, values", SYMBOLIC,
                         ids=[s[0] for s in SYMBOLIC])
def test_S_against_sympy(name, joint, G, variables, values):
    # unsimplified: the comparison is numeric, and simplifying the atan forms of the 'as_printed'
    # conventions costs seconds
    f = lambdify_jacobian(G, variables, _params(G, values), simplify="none")
    q = sample_q(joint, 12)
    expected = np.stack([np.asarray(f(*qi, *values), dtype=float) for qi in q])
    np.testing.assert_allclose(joint.S(q), expected, atol=1e-13)


def test_S_of_the_normal_ellipsoid_against_sympy_unsimplified():
    """The book's default convention: too large to simplify, so compare it unsimplified."""
    G = sj.ellipsoid(th_, ph_, (a_, b_, c_), "normal")
    f = lambdify_jacobian(G, [th_, ph_], (a_, b_, c_), simplify="none")
    joint = EllipsoidJoint(RADII, "normal")
    q = sample_q(joint, 6)
    expected = np.stack([np.asarray(f(*qi, *RADII), dtype=float) for qi in q])
    np.testing.assert_allclose(joint.S(q), expected, atol=1e-12)
    # the child's z axis is the normal, so the origin's velocity has no z component
    np.testing.assert_allclose(joint.S(q)[:, 5, :], 0.0, atol=1e-15)


def test_sphere_jacobian_in_closed_form():
    """The radial sphere joint's S(θ, φ) as derived in the chapter."""
    S = joint_jacobian(sj.sphere(th_, ph_, r_), [th_, ph_])
    expected = sp.Matrix([[0, -sp.sin(th_)], [1, 0], [0, sp.cos(th_)],
                          [r_, 0], [0, r_ * sp.sin(th_)], [0, 0]])
    assert S == expected


def test_ellipse_jacobian_in_closed_form():
    """Normal convention: the child slides along its y axis at the speed |dp/dq| and turns at
    the curvature times that speed — nothing along its x axis, the normal."""
    S = joint_jacobian(sj.ellipse(q_, a_, b_, "normal"), [q_])
    speed = sp.sqrt(a_**2 * sp.sin(q_)**2 + b_**2 * sp.cos(q_)**2)
    expected = sp.Matrix([0, 0, a_ * b_ / speed**2, 0, speed, 0])
    assert S == expected
