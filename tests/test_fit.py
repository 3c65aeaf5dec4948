"""Tests of wristlib.fit: Li–Griffiths' ellipsoid fit (eqs. 2–7), the sphere, the refinement.

Core properties use points sampled here (wristlib.mesh.sample_surface), not the simulated
capture; the capture is used only for the chapter's accuracy claims at the end.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from wristlib._shapes import conic_matrices
from wristlib.distance import distance_to_ellipsoid
from wristlib.errors import WristlibError
from wristlib.fit import (
    Ellipse,
    Ellipsoid,
    FitError,
    Sphere,
    conic_type,
    constraint_matrix,
    design_matrix,
    ellipse_from_conic,
    ellipsoid_from_quadric,
    fit_conic,
    fit_ellipse,
    fit_ellipsoid,
    fit_sphere,
    quadric_invariants,
    reduced_eigensystem,
    refine_ellipsoid,
)
from wristlib.mesh import sample_surface

# The paper's radii (Section 3.3) about a centre like the wrist's in the forearm frame.
PAPER = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614],
                  axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())

# Exact data: float64 rounding of points ~0.1 m is ~1e-17 m; the fit's linear algebra on
# scaled points loses a few digits, so 1e-9 m (the bar) leaves a wide margin.
EXACT = 1e-9


def _assert_same_ellipsoid(fitted: Ellipsoid, truth: Ellipsoid, atol: float):
    np.testing.assert_allclose(fitted.center, truth.center, rtol=0, atol=atol)
    np.testing.assert_allclose(fitted.radii, truth.radii, rtol=0, atol=atol)
    # The shape matrix R diag(r)^-2 R^T fixes the orientation even where axes are not unique
    # (equal radii); scaled by r_min^2 its entries are <= 1 and errors ~ atol / r_min.
    r_min = truth.radii[-1]
    np.testing.assert_allclose(fitted.shape_matrix * r_min**2, truth.shape_matrix * r_min**2,
                               rtol=0, atol=10 * atol / r_min)


# --- eqs. (3), (6), (7) -------------------------------------------------------------------


def test_constraint_matrix_is_eq_7_for_k_4():
    C = constraint_matrix(4)
    C1 = np.array([[-1, 1, 1, 0, 0, 0], [1, -1, 1, 0, 0, 0], [1, 1, -1, 0, 0, 0],
                   [0, 0, 0, -4, 0, 0], [0, 0, 0, 0, -4, 0], [0, 0, 0, 0, 0, -4]], float)
    np.testing.assert_array_equal(C[:6, :6], C1)
    np.testing.assert_array_equal(C[6:, :], 0)
    np.testing.assert_array_equal(C[:, 6:], 0)


@given(st.lists(st.floats(-10, 10), min_size=10, max_size=10),
       st.floats(3.5, 50))
def test_constraint_quadratic_form_is_kJ_minus_I_squared(a, k):
    a = np.array(a)
    I, J = quadric_invariants(a)
    assert a @ constraint_matrix(k) @ a == pytest.approx(k * J - I**2, rel=1e-9, abs=1e-9)


def test_design_matrix_rows_are_eq_3_and_give_the_quadric_on_the_surface():
    points = sample_surface(PAPER, 50, seed=3)
    D = design_matrix(points)
    x, y, z = points[4]
    np.testing.assert_allclose(D[4], [x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y,
                                      2 * x, 2 * y, 2 * z, 1])
    # eq. (4): x . a = 0 on the surface, with a the ellipsoid's coefficients.
    np.testing.assert_allclose(D @ PAPER.coefficients, 0, atol=1e-12)


def test_coefficients_are_minus_one_at_the_centre_and_positive_outside():
    D = design_matrix(np.array([PAPER.center, PAPER.center + [0.5, 0, 0]]))
    np.testing.assert_allclose(D[0] @ PAPER.coefficients, -1.0, rtol=1e-12)
    assert D[1] @ PAPER.coefficients > 0


# --- fit_ellipsoid: exact recovery and invariance -----------------------------------------


@pytest.mark.parametrize("half_angle_deg", [50, 70, 90, 180])
def test_exact_points_on_a_partial_cap_recover_centre_radii_axes(half_angle_deg):
    points = sample_surface(PAPER, 400, cap_half_angle=np.radians(half_angle_deg), seed=7)
    fitted = fit_ellipsoid(points)
    _assert_same_ellipsoid(fitted, PAPER, EXACT)
    assert fitted.rms < EXACT
    assert fitted.n_points == 400 and fitted.n_dropped == 0 and fitted.k == 4
    I, J = quadric_invariants(fitted.coefficients)
    assert 4 * J - I**2 > 0


@pytest.mark.parametrize(("scale", "offset"), [(1.0, 0.0), (1000.0, 0.0), (1.0, 2.0),
                                               (1000.0, 2000.0)])
def test_fit_is_invariant_to_units_and_to_a_far_origin(scale, offset):
    # Metres, millimetres, and the laboratory 2 m (2000 mm) from the origin: float64 on raw
    # x**2 would lose ~8 digits there; the fit normalises first.
    points = sample_surface(PAPER, 300, cap_half_angle=np.radians(70), seed=11)
    fitted = fit_ellipsoid(points * scale + offset)
    np.testing.assert_allclose((fitted.center - offset) / scale, PAPER.center, atol=EXACT)
    np.testing.assert_allclose(fitted.radii / scale, PAPER.radii, atol=EXACT)


@given(rotvec=st.tuples(*[st.floats(-np.pi, np.pi)] * 3),
       center=st.tuples(*[st.floats(-3, 3)] * 3),
       longest=st.floats(0.01, 1.0), short=st.floats(0.52, 1.0), mid=st.floats(0.0, 1.0),
       half_angle=st.floats(np.radians(60), np.pi), seed=st.integers(0, 2**16))
def test_exact_recovery_for_any_ellipsoid_that_k4_admits(rotvec, center, longest, short, mid,
                                                        half_angle, seed):
    # Short radius more than half the long one: Li–Griffiths' guaranteed range (at exactly
    # half with r1 = r2, 4J - I^2 = 0). The chosen eigenvector has eigenvalue ~0 here, of
    # either sign; the fit must still find it.
    radii = longest * np.array([1.0, short + mid * (1 - short), short])
    truth = Ellipsoid(center=center, radii=radii, axes=Rotation.from_rotvec(rotvec).as_matrix())
    points = sample_surface(truth, 120, cap_half_angle=half_angle, seed=seed)
    fitted = fit_ellipsoid(points)
    np.testing.assert_allclose(fitted.center, truth.center, atol=1e-8 * longest + 1e-12)
    np.testing.assert_allclose(fitted.radii, truth.radii, atol=1e-8 * longest)


def test_eigenvector_is_chosen_by_its_constraint_not_by_the_sign_of_its_eigenvalue():
    # On exact data the admissible eigenvalue is 0 up to rounding: across these seeds it comes
    # out of eig() positive for some and negative for others. "Take the positive eigenvalue"
    # would then find nothing; u^T C1 u > 0 singles it out every time.
    signs = set()
    for seed in range(6):
        points = sample_surface(PAPER, 300, cap_half_angle=1.2, seed=seed)
        system = reduced_eigensystem(points)
        assert np.count_nonzero(system.constraint_values > 0) == 1
        assert system.constraint_values[system.chosen] > 0
        assert abs(system.eigenvalues[system.chosen]) < 1e-10
        signs.add(np.sign(system.eigenvalues[system.chosen]))
        _assert_same_ellipsoid(fit_ellipsoid(points), PAPER, EXACT)
    assert signs == {-1.0, 1.0}


def test_noisy_data_have_one_positive_eigenvalue_with_positive_constraint():
    points = sample_surface(PAPER, 300, cap_half_angle=1.2, noise=0.2e-3, seed=1)
    system = reduced_eigensystem(points)
    assert np.count_nonzero(system.eigenvalues > 0) == 1
    assert system.eigenvalues[system.chosen] > 0
    # lambda u^T C1 u = u^T S u >= 0 ties the two signs together.
    np.testing.assert_allclose(system.eigenvalues * system.constraint_values,
                               system.objectives, rtol=1e-6, atol=1e-12)


def test_nine_points_determine_the_ellipsoid():
    points = sample_surface(PAPER, 9, seed=5)
    _assert_same_ellipsoid(fit_ellipsoid(points), PAPER, 1e-8)


# --- the k of the constraint: what k = 4 excludes, and the search ------------------------


def test_k4_excludes_flat_ellipsoids_and_the_search_recovers_them():
    # 1/r3 = 25 > 1/r1 + 1/r2 = 20: 4J - I^2 < 0, so no scaling satisfies 4J - I^2 = 1.
    flat = Ellipsoid(center=[0.01, 0.0, 0.02], radii=[0.1, 0.1, 0.04], axes=np.eye(3))
    I, J = quadric_invariants(flat.coefficients)
    assert 4 * J - I**2 < 0
    points = sample_surface(flat, 500, seed=2)
    k4 = fit_ellipsoid(points)
    assert np.max(np.abs(k4.radii - flat.radii)) > 1e-3  # at least a millimetre off
    assert k4.rms > 1e-4
    searched = fit_ellipsoid(points, k="search")
    _assert_same_ellipsoid(searched, flat, EXACT)
    assert searched.k > 4


def test_k4_admits_elongated_prolate_ellipsoids():
    # Long/short = 2.5, beyond "short at least half the long", yet 1/r3 < 1/r1 + 1/r2: the
    # exact condition is the triangle inequality of the inverse radii, not the ratio.
    prolate = Ellipsoid(center=[0, 0, 0], radii=[0.1, 0.04, 0.04], axes=np.eye(3))
    I, J = quadric_invariants(prolate.coefficients)
    assert 4 * J - I**2 > 0
    fitted = fit_ellipsoid(sample_surface(prolate, 300, seed=4))
    np.testing.assert_allclose(fitted.radii, prolate.radii, atol=EXACT)


def test_a_k_other_than_4_may_fail_with_a_message_while_4_and_search_answer():
    # A hyperboloid patch: with k = 1e4 the constraint no longer forces an ellipsoid.
    rng = np.random.default_rng(3)
    u, v = rng.uniform(0, 2 * np.pi, 400), rng.uniform(-1.0, 1.0, 400)
    points = np.column_stack([np.cosh(v) * np.cos(u), np.cosh(v) * np.sin(u), np.sinh(v)])
    with pytest.raises(FitError, match="k=10000 is not an ellipsoid.*hyperboloid.*use k=4"):
        fit_ellipsoid(points, k=1e4)
    for k in (4, "search"):
        fitted = fit_ellipsoid(points, k=k)
        assert np.all(np.isfinite(fitted.radii))
        assert fitted.rms > 0.01


@pytest.mark.parametrize("k", [3, 2.5, -1, float("nan"), "large", None])
def test_invalid_k_is_refused(k):
    with pytest.raises(FitError, match="k must be"):
        fit_ellipsoid(sample_surface(PAPER, 50), k=k)


# --- bad input ------------------------------------------------------------------------------


def test_nan_rows_are_refused_with_their_count_or_omitted_on_request():
    points = sample_surface(PAPER, 100, cap_half_angle=1.2, seed=1)
    points[[3, 10, 11], 1] = np.nan
    with pytest.raises(FitError, match="3 of 100 rows contain NaN"):
        fit_ellipsoid(points)
    fitted = fit_ellipsoid(points, nan_policy="omit")
    assert fitted.n_points == 97 and fitted.n_dropped == 3
    _assert_same_ellipsoid(fitted, PAPER, EXACT)


def test_unknown_nan_policy_is_refused():
    with pytest.raises(FitError, match="nan_policy"):
        fit_ellipsoid(sample_surface(PAPER, 50), nan_policy="ignore")


@pytest.mark.parametrize(("points", "message"), [
    (np.zeros((20, 2)), r"shape \(n, 3\)"),
    (np.zeros(30), r"shape \(n, 3\)"),
    (np.zeros((5, 20, 3)), r"shape \(n, 3\)"),
    ([["a", "b", "c"]] * 10, "must be numbers"),
    (np.ones((20, 3)), "coincide"),
])
def test_wrong_shapes_and_values_are_refused(points, message):
    with pytest.raises(FitError, match=message):
        fit_ellipsoid(points)


def test_fewer_than_nine_points_are_refused():
    with pytest.raises(FitError, match="at least 9 points; got 8"):
        fit_ellipsoid(sample_surface(PAPER, 8))


def test_points_on_a_plane_or_a_line_are_refused():
    rng = np.random.default_rng(1)
    plane = np.column_stack([rng.normal(size=(50, 2)), np.zeros(50)]) @ \
        Rotation.from_rotvec([0.3, 0.2, 0.1]).as_matrix().T + 2.0
    with pytest.raises(FitError, match="plane"):
        fit_ellipsoid(plane)
    line = np.outer(rng.normal(size=40), [1.0, 2.0, 3.0])
    with pytest.raises(FitError, match="line"):
        fit_ellipsoid(line)


def test_points_on_a_space_curve_shared_by_two_quadrics_are_refused():
    # Viviani's curve: on the sphere |x| = 1 and the cylinder (x - 1/2)^2 + y^2 = 1/4, not on
    # a plane; every combination of the two quadrics passes through it.
    t = np.linspace(0, 4 * np.pi, 200, endpoint=False)
    curve = np.column_stack([(1 + np.cos(t)) / 2, np.sin(t) / 2, np.sin(t / 2)])
    with pytest.raises(FitError, match="curve"):
        fit_ellipsoid(curve)


def _fit_both_ways(points, monkeypatch):
    """The fit as it runs (one DᵀD), and with the 6+4 reduction by a Householder QR of D."""
    import wristlib._direct as direct

    fast = fit_ellipsoid(points)
    with monkeypatch.context() as patched:
        patched.setattr(direct, "reduce_linear_block",
                        lambda design, _, n_quadratic, what:
                        direct._reduce_by_qr(design, n_quadratic, what))
        return fast, fit_ellipsoid(points)


def _largest_difference(a: Ellipsoid, b: Ellipsoid) -> float:
    return float(max(np.abs(a.radii - b.radii).max(), np.abs(a.center - b.center).max()))


@pytest.mark.parametrize("half_angle_deg", [30, 45, 70])
def test_the_scatter_matrix_gives_the_qr_fit_far_below_what_the_noise_moves(half_angle_deg,
                                                                            monkeypatch):
    """Squaring D loses digits, but on centred and scaled points not ones that matter: on
    noisy partial caps the two reductions agree to ~1e-14 m (measured), the noise moves the
    fit by ~1e-4 m between seeds."""
    fits, gaps = [], []
    for seed in range(4):
        points = sample_surface(PAPER, 2000, cap_half_angle=np.radians(half_angle_deg),
                                noise=0.3e-3, seed=seed)
        fast, qr = _fit_both_ways(points, monkeypatch)
        fits.append(np.concatenate([fast.radii, fast.center]))
        gaps.append(_largest_difference(fast, qr))
    spread = np.std(fits, axis=0).max()
    assert spread > 1e-5
    assert max(gaps) < 1e-11 and max(gaps) < 1e-7 * spread


@pytest.mark.parametrize("half_angle_deg", [3, 5, 10])
def test_narrow_noise_free_caps_are_fitted_by_the_qr(half_angle_deg, monkeypatch):
    """Exact points on a narrow cap: the scatter matrix would lose the digits such data have
    (1e-6 m on 3 degrees, against the QR's 3e-8 m), so the fit takes the QR itself."""
    points = sample_surface(PAPER, 3600, cap_half_angle=np.radians(half_angle_deg), noise=0.0,
                            seed=1)
    fast, qr = _fit_both_ways(points, monkeypatch)
    assert _largest_difference(fast, qr) == 0.0
    assert _largest_difference(fast, PAPER) < 1e-7


def test_the_scatter_matrix_gives_the_qr_fit_on_real_hand_paths(real_captures, monkeypatch):
    """Two real hand paths in the forearm frame: the reductions agree to ~1e-15 m (measured),
    while fitting the even and the odd frames apart moves the fit by millimetres."""
    import warnings

    from wristlib.capture import hand_in_forearm, read_capture

    for name, forearm, hand in [("kinematics_racing_full.c3d",
                                 ("ForearmR1", "ForearmR2", "ForearmR3"), "GloveR1"),
                                ("kinematics_tennis_serve.c3d", ("RWRA", "RWRB", "RFRM"),
                                 "RFIN")]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            points, valid = hand_in_forearm(read_capture(real_captures / name), forearm, hand)
        points = points[valid]
        fast, qr = _fit_both_ways(points, monkeypatch)
        halves = _largest_difference(fit_ellipsoid(points[::2]), fit_ellipsoid(points[1::2]))
        assert halves > 1e-3
        assert _largest_difference(fast, qr) < 1e-11


@pytest.mark.parametrize("noise", [0.0, 1e-13, 1e-11])
def test_points_within_rounding_of_a_space_curve_are_refused_by_the_qr(noise):
    """The scatter matrix cannot tell singular values below ~1e-8 apart; the QR decides."""
    t = np.linspace(0, 4 * np.pi, 200, endpoint=False)
    curve = np.column_stack([(1 + np.cos(t)) / 2, np.sin(t) / 2, np.sin(t / 2)])
    curve += np.random.default_rng(0).normal(scale=noise, size=curve.shape)
    with pytest.raises(FitError, match="curve shared by several quadrics"):
        fit_ellipsoid(curve)


def test_non_ellipsoidal_points_give_an_ellipsoid_and_say_how_bad_it_is():
    # A patch of the hyperboloid x^2 + y^2 - z^2 = 1: k = 4 still answers with an ellipsoid
    # (finite radii), and the residuals show it does not fit.
    rng = np.random.default_rng(3)
    u, v = rng.uniform(0, 2 * np.pi, 400), rng.uniform(-1.0, 1.0, 400)
    points = np.column_stack([np.cosh(v) * np.cos(u), np.cosh(v) * np.sin(u), np.sinh(v)])
    fitted = fit_ellipsoid(points)
    assert np.all(np.isfinite(fitted.radii)) and np.all(fitted.radii < 10)
    assert fitted.rms > 0.05  # of a shape of size ~1
    residuals, _ = distance_to_ellipsoid(points, fitted)
    assert fitted.rms == pytest.approx(np.sqrt(np.mean(residuals**2)), rel=1e-12)
    assert fitted.max_abs == pytest.approx(np.max(np.abs(residuals)), rel=1e-12)


# --- noise: the algebraic bias and the refinement -----------------------------------------


def test_algebraic_bias_grows_as_the_cap_shrinks_and_the_noise_grows():
    def long_radius_error(half_angle_deg, noise):
        points = sample_surface(PAPER, 1000, cap_half_angle=np.radians(half_angle_deg),
                                noise=noise, seed=1)
        return fit_ellipsoid(points).radii[0] - PAPER.radii[0]

    by_cap = [long_radius_error(a, 0.5e-3) for a in (45, 60, 90, 180)]
    assert by_cap[0] < -0.01  # shrunk by more than a centimetre on a 45-degree cap
    assert np.all(np.diff(np.abs(by_cap)) < 0)
    assert abs(by_cap[-1]) < 1e-4  # the whole surface: no visible bias
    by_noise = [long_radius_error(60, s) for s in (0.1e-3, 0.2e-3, 0.5e-3, 1e-3)]
    assert np.all(np.diff(np.abs(by_noise)) > 0)
    assert all(e < 0 for e in by_noise)  # the bias shrinks the ellipsoid


def test_refinement_reduces_the_error_and_never_increases_the_residual():
    points = sample_surface(PAPER, 1500, cap_half_angle=np.radians(70), noise=0.2e-3, seed=9)
    algebraic = fit_ellipsoid(points)
    refined = refine_ellipsoid(points, algebraic)
    assert refined.rms <= algebraic.rms
    assert (np.max(np.abs(refined.radii - PAPER.radii))
            < 0.5 * np.max(np.abs(algebraic.radii - PAPER.radii)))
    assert refined.method == "orthogonal distance"
    # The RMS orthogonal residual of the best fit is about the noise (0.2 mm per coordinate,
    # so 0.2 mm along the normal).
    assert 0.18e-3 < refined.rms < 0.22e-3


def test_refinement_of_exact_points_from_a_perturbed_start_finds_the_truth():
    points = sample_surface(PAPER, 400, cap_half_angle=np.radians(80), seed=12)
    start = Ellipsoid(center=PAPER.center + [0.004, -0.003, 0.002], radii=PAPER.radii * 0.95,
                      axes=Rotation.from_rotvec([0.05, -0.03, 0.04]).as_matrix() @ PAPER.axes)
    refined = refine_ellipsoid(points, start)
    _assert_same_ellipsoid(refined, PAPER, EXACT)


def test_refinement_is_invariant_to_units_and_origin():
    points = sample_surface(PAPER, 600, cap_half_angle=np.radians(70), noise=0.3e-3, seed=2)
    metres = refine_ellipsoid(points)
    millimetres = refine_ellipsoid(points * 1000 + 2000)
    np.testing.assert_allclose((millimetres.center - 2000) / 1000, metres.center, atol=1e-9)
    np.testing.assert_allclose(millimetres.radii / 1000, metres.radii, atol=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_refinement_is_determined_by_the_points_to_rounding(seed):
    """Two nearly equal radii leave the turn about the third axis nearly free: a fit that
    stopped on its cost's relative change (ftol) moved with a 1e-15 m nudge of the points by
    up to 1e-10 m (seeds 0 and 3); converged to its step's rounding it moves by ~1e-14 m."""
    nearly_round = Ellipsoid(center=PAPER.center, radii=[0.110, 0.1098, 0.0614], axes=PAPER.axes)
    points = sample_surface(nearly_round, 1500, cap_half_angle=np.radians(60), noise=0.3e-3,
                            seed=seed)
    nudged = points + np.random.default_rng(seed).standard_normal(points.shape) * 1e-15
    fitted, again = refine_ellipsoid(points), refine_ellipsoid(nudged)
    probe = sample_surface(nearly_round, 300, noise=1e-3, seed=99)
    moved = distance_to_ellipsoid(probe, fitted)[0] - distance_to_ellipsoid(probe, again)[0]
    assert np.max(np.abs(moved)) < 1e-12
    np.testing.assert_allclose(again.radii, fitted.radii, rtol=0, atol=1e-12)


def test_refinement_jacobian_matches_finite_differences():
    from wristlib.fit import _OrthogonalDistance

    rng = np.random.default_rng(4)
    unit = rng.normal(size=(30, 3)) * [1.2, 0.9, 0.7]
    problem = _OrthogonalDistance(unit, Rotation.from_rotvec([0.2, 0.1, -0.3]).as_matrix())
    params = np.array([0.1, -0.05, 0.02, np.log(1.3), np.log(0.9), np.log(0.6), 0.1, -0.2, 0.3])
    analytic = problem.jacobian(params)
    numeric = np.empty_like(analytic)
    step = 1e-6
    for j in range(9):
        delta = np.zeros(9)
        delta[j] = step
        numeric[:, j] = (problem.residuals(params + delta)
                         - problem.residuals(params - delta)) / (2 * step)
    # Central differences: error ~ step^2 * third derivative, ~1e-10 here.
    np.testing.assert_allclose(analytic, numeric, atol=1e-7)


def test_refine_refuses_a_start_that_is_not_an_ellipsoid():
    with pytest.raises(FitError, match="initial must be an Ellipsoid"):
        refine_ellipsoid(sample_surface(PAPER, 50), initial=(0, 0, 0))


def test_a_fit_hands_its_prepared_points_to_the_refinement(monkeypatch):
    """Points are checked, centred and scaled once: the refinement takes them from the fit."""
    import wristlib.fit as fit_module

    points = sample_surface(PAPER, 600, cap_half_angle=np.radians(70), noise=0.3e-3, seed=5)
    points[::50] = np.nan
    algebraic = fit_ellipsoid(points, nan_policy="omit")
    calls = []
    real = fit_module.prepare
    monkeypatch.setattr(fit_module, "prepare",
                        lambda *args, **kwargs: calls.append(args) or real(*args, **kwargs))
    handed = refine_ellipsoid(initial=algebraic)
    assert calls == []
    again = refine_ellipsoid(points, algebraic, nan_policy="omit")
    assert len(calls) == 1
    for name in ("center", "radii", "axes"):
        np.testing.assert_array_equal(getattr(handed, name), getattr(again, name))
    assert handed.n_dropped == again.n_dropped == 12
    refine_ellipsoid(points, nan_policy="omit")  # its own algebraic start: still one check
    assert len(calls) == 2


def test_refine_needs_points_or_a_start_that_a_fit_returned():
    with pytest.raises(FitError, match="needs the points"):
        refine_ellipsoid()
    with pytest.raises(FitError, match="needs the points"):
        refine_ellipsoid(initial=PAPER)  # built by hand: it has no points


# --- the sphere of Section 5 ----------------------------------------------------------------


@pytest.mark.parametrize("method", ["algebraic", "geometric"])
@pytest.mark.parametrize(("scale", "offset"), [(1.0, 0.0), (1000.0, 2000.0)])
def test_sphere_fit_recovers_an_exact_sphere_in_any_units(method, scale, offset):
    truth = Sphere(center=[0.17, 0.01, 0.007], radius=0.0456)
    points = sample_surface(truth, 200, cap_half_angle=np.radians(60), seed=3)
    fitted = fit_sphere(points * scale + offset, method=method)
    np.testing.assert_allclose((fitted.center - offset) / scale, truth.center, atol=EXACT)
    assert fitted.radius / scale == pytest.approx(truth.radius, abs=EXACT)
    assert fitted.method == method


def test_geometric_sphere_has_the_smallest_orthogonal_residual():
    points = sample_surface(PAPER, 800, cap_half_angle=np.radians(70), noise=0.2e-3, seed=5)
    algebraic = fit_sphere(points, method="algebraic")
    geometric = fit_sphere(points, method="geometric")
    assert geometric.rms < algebraic.rms
    # Perturbing the optimum in any direction cannot lower its residual.
    for delta in np.eye(4) * 1e-4:
        moved = Sphere(center=geometric.center + delta[:3], radius=geometric.radius + delta[3])
        d = np.linalg.norm(points - moved.center, axis=1) - moved.radius
        assert np.sqrt(np.mean(d**2)) >= geometric.rms


def test_sphere_fit_refuses_bad_input():
    with pytest.raises(FitError, match="method"):
        fit_sphere(sample_surface(PAPER, 50), method="kasa")
    with pytest.raises(FitError, match="at least 4 points"):
        fit_sphere(sample_surface(PAPER, 3))
    flat = np.column_stack([np.random.default_rng(0).normal(size=(20, 2)), np.zeros(20)])
    with pytest.raises(FitError, match="plane"):
        fit_sphere(flat)


# --- the result types -----------------------------------------------------------------------


def test_ellipsoid_sorts_radii_longest_first_and_keeps_the_surface():
    given_axes = Rotation.from_rotvec([0.4, -0.1, 0.2]).as_matrix()
    shuffled = Ellipsoid(center=[0, 0, 0], radii=[0.05, 0.1, 0.07], axes=given_axes)
    np.testing.assert_array_equal(shuffled.radii, [0.1, 0.07, 0.05])
    assert np.linalg.det(shuffled.axes) == pytest.approx(1.0)
    local = np.array([0.0, 0.1, 0.0]) @ given_axes.T  # on the surface along the 0.1 radius
    assert shuffled.implicit(local) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"radii": [0.1, -0.05, 0.02]}, "positive"),
    ({"radii": [0.1, 0.05]}, "shape"),
    ({"axes": np.diag([1.0, 1.0, 2.0])}, "orthonormal"),
    ({"axes": np.diag([1.0, 1.0, -1.0])}, "right-handed"),
    ({"center": [0.0, np.nan, 0.0]}, "finite"),
])
def test_ellipsoid_refuses_parameters_that_are_not_an_ellipsoid(kwargs, message):
    values = {"center": [0, 0, 0], "radii": [0.1, 0.05, 0.02], "axes": np.eye(3)} | kwargs
    with pytest.raises(WristlibError, match=message):
        Ellipsoid(**values)


def test_ellipsoid_is_immutable_and_serialisable():
    with pytest.raises(ValueError):
        PAPER.radii[0] = 1.0
    data = json.loads(json.dumps(PAPER.as_dict()))
    np.testing.assert_allclose(data["radii"], PAPER.radii)


@pytest.mark.parametrize(("coefficients", "message"), [
    ([1, 1, -1, 0, 0, 0, 0, 0, 0, -1], "hyperboloid"),
    ([1, 1, 0, 0, 0, 0, 0, 0, 1, 0], "paraboloid or cylinder"),
    ([1, 1, 1, 0, 0, 0, 0, 0, 0, 1], "imaginary"),
    ([0, 0, 0, 0, 0, 0, 1, 0, 0, 0], "plane"),
])
def test_quadrics_that_are_not_ellipsoids_are_named(coefficients, message):
    with pytest.raises(FitError, match=message):
        ellipsoid_from_quadric(coefficients)


def test_ellipsoid_from_quadric_accepts_any_scale_and_sign():
    for factor in (1e-6, -3.0, 250.0):
        recovered = ellipsoid_from_quadric(factor * PAPER.coefficients)
        _assert_same_ellipsoid(recovered, PAPER, 1e-12)


# --- the 2D fits ----------------------------------------------------------------------------


def _ellipse_points(ellipse: Ellipse, n: int, arc=(0.0, 2 * np.pi), noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    t = rng.uniform(*arc, n)
    xy = ellipse.center + (np.column_stack([np.cos(t), np.sin(t)]) * ellipse.semi_axes) \
        @ ellipse.axes.T
    return xy + rng.normal(scale=noise, size=xy.shape)


ELLIPSE = Ellipse(center=[1.5, -0.4], semi_axes=[3.0, 1.2], angle=0.6)


@pytest.mark.parametrize(("scale", "offset"), [(1.0, 0.0), (1e-3, 0.0), (1.0, 2000.0)])
def test_fit_ellipse_recovers_an_exact_ellipse_in_any_units(scale, offset):
    xy = _ellipse_points(ELLIPSE, 40, arc=(0.0, 2.0), seed=1) * scale + offset
    fitted = fit_ellipse(xy)
    np.testing.assert_allclose((fitted.center - offset) / scale, ELLIPSE.center, atol=1e-9)
    np.testing.assert_allclose(fitted.semi_axes / scale, ELLIPSE.semi_axes, atol=1e-9)
    assert fitted.angle == pytest.approx(ELLIPSE.angle, abs=1e-9)
    assert fitted.rms / scale < 1e-9


def test_general_conic_fit_returns_a_hyperbola_where_fitzgibbon_returns_an_ellipse():
    # A short noisy arc near the flat end of a long ellipse: the unconstrained conic prefers
    # a hyperbola (seeded example), the ellipse-specific fit cannot.
    xy = _ellipse_points(ELLIPSE, 60, arc=(-0.5, 0.5), noise=0.05, seed=0)
    assert conic_type(fit_conic(xy)) == "hyperbola"
    with pytest.raises(FitError, match="hyperbola"):
        ellipse_from_conic(fit_conic(xy))
    assert isinstance(fit_ellipse(xy), Ellipse)


def test_conic_type_names_the_three_cases():
    assert conic_type([1, 0, 1, 0, 0, -1]) == "ellipse"
    assert conic_type([1, 0, -1, 0, 0, -1]) == "hyperbola"
    assert conic_type([1, 0, 0, 0, 1, 0]) == "parabola"


def test_fit_ellipse_refuses_bad_input():
    with pytest.raises(FitError, match="at least 5 points"):
        fit_ellipse(_ellipse_points(ELLIPSE, 4))
    with pytest.raises(FitError, match="line"):
        fit_ellipse(np.outer(np.arange(10.0), [1.0, 2.0]))
    with pytest.raises(FitError, match=r"shape \(n, 2\)"):
        fit_ellipse(np.zeros((10, 3)))
    xy = _ellipse_points(ELLIPSE, 20)
    xy[0, 0] = np.nan
    with pytest.raises(FitError, match="1 of 20 rows"):
        fit_ellipse(xy)
    assert fit_ellipse(xy, nan_policy="omit").n_dropped == 1


# --- the book's capture ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def default_capture(repo):
    from wristlib.capture import hand_in_forearm, read_capture

    capture = read_capture(repo / "data" / "wrist_capture.csv")
    points, valid = hand_in_forearm(capture)
    truth = json.loads((repo / "data" / "wrist_capture_truth.json").read_text())
    return points[valid], {key: np.asarray(truth[key]) for key in ("center", "radii", "axes")}


def test_default_capture_refined_radii_within_0_3_mm_of_the_truth(default_capture):
    points, truth = default_capture
    algebraic = fit_ellipsoid(points)
    refined = refine_ellipsoid(points, algebraic)
    refined_error = np.abs(refined.radii - truth["radii"])
    algebraic_error = np.abs(algebraic.radii - truth["radii"])
    assert np.all(refined_error < 0.3e-3)
    assert np.max(refined_error) < np.max(algebraic_error)
    assert np.linalg.norm(refined.center - truth["center"]) < 1e-3
    np.testing.assert_allclose(np.abs(np.sum(refined.axes * truth["axes"], axis=0)), 1,
                               atol=1e-3)


def test_default_capture_sphere_centre_is_nearer_the_hand(default_capture):
    # Section 5: the least-squares ball joint's centre is nearer the hand than the
    # ellipsoid's. The hand is where the points are.
    points, _ = default_capture
    ellipsoid = refine_ellipsoid(points)
    sphere = fit_sphere(points)
    hand = points.mean(axis=0)
    assert np.linalg.norm(sphere.center - hand) < np.linalg.norm(ellipsoid.center - hand)
    assert sphere.radius < ellipsoid.radii[0]


def test_refinement_that_keeps_drifting_is_an_error_not_a_fit():
    """A patch of an elliptic cylinder: every longer ellipsoid fits it better, without end."""
    rng = np.random.default_rng(8)
    angle = rng.uniform(-0.6, 0.6, 400)
    length = rng.uniform(-0.05, 0.05, 400)
    points = np.column_stack([0.08 * np.cos(angle), 0.05 * np.sin(angle), length])
    points += rng.normal(scale=2e-4, size=points.shape)
    with pytest.raises(FitError, match="did not converge in 50 evaluations; its largest radius"):
        refine_ellipsoid(points, max_nfev=50)


def test_repeated_rows_do_not_count_as_points():
    """Three distinct points repeated to ten rows determine no ellipse: refused, not fitted."""
    t = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    ring = np.column_stack([2 * np.cos(t), np.sin(t)])
    with pytest.raises(FitError, match="only 3 distinct points among 10; an ellipse"):
        fit_ellipse(np.resize(ring[[0, 7, 14]], (10, 2)))
    with pytest.raises(FitError, match="only 4 distinct points among 10; a conic"):
        fit_conic(np.resize(ring[[0, 7, 14, 21]], (10, 2)))
    points = sample_surface(PAPER, 8)
    with pytest.raises(FitError, match="only 8 distinct points among 16"):
        fit_ellipsoid(np.vstack([points, points]))


def test_coefficients_and_evaluation_points_are_checked():
    with pytest.raises(FitError, match="NaN"):
        conic_type([np.nan] * 6)
    with pytest.raises(FitError, match=r"a quadric has 10 coefficients"):
        quadric_invariants([1.0, 2.0, 3.0])
    with pytest.raises(FitError, match=r"a conic has 6 coefficients"):
        conic_matrices([1.0, 2.0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        PAPER.implicit([1.0])
    with pytest.raises(FitError, match="complex"):
        fit_ellipsoid(sample_surface(PAPER, 50) + 0j)
    with pytest.raises(FitError, match="cannot be squared"):
        fit_sphere(sample_surface(PAPER, 50) * 1e200)
    with pytest.raises(FitError, match="max_nfev must be a positive integer"):
        refine_ellipsoid(sample_surface(PAPER, 50), max_nfev=1.5)
