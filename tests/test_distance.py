"""Tests of wristlib.distance: exact signed distances after Eberly, against brute force."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from wristlib.distance import distance_to_ellipse, distance_to_ellipsoid, distance_to_sphere
from wristlib.errors import WristlibError
from wristlib.fit import Ellipse, Ellipsoid, Sphere

PAPER = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614],
                  axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())


def _parametric(ellipsoid, angles):
    theta, phi = angles[..., 0], angles[..., 1]
    u = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
    return ellipsoid.center + (u * ellipsoid.radii) @ ellipsoid.axes.T


def _brute_force(point, ellipsoid):
    """Dense sampling of the surface, then Gauss–Newton on the angles from the best samples."""
    theta, phi = np.meshgrid(np.linspace(0, np.pi, 61), np.linspace(0, 2 * np.pi, 121))
    grid = np.stack([theta.ravel(), phi.ravel()], -1)
    d2 = np.sum((_parametric(ellipsoid, grid) - point) ** 2, axis=1)
    best = np.inf
    for start in grid[np.argsort(d2)[:3]]:
        result = least_squares(lambda a: _parametric(ellipsoid, a) - point, start,
                               method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
        best = min(best, np.linalg.norm(result.fun))
    return best


def _normal(ellipsoid, surface_points):
    gradient = (surface_points - ellipsoid.center) @ ellipsoid.shape_matrix
    return gradient / np.linalg.norm(gradient, axis=-1, keepdims=True)


def test_distances_match_brute_force_inside_and_outside():
    rng = np.random.default_rng(0)
    points = PAPER.center + rng.normal(scale=0.08, size=(16, 3))
    signed, _ = distance_to_ellipsoid(points, PAPER)
    brute = np.array([_brute_force(p, PAPER) for p in points])
    # Gauss–Newton from the grid converges to the nearest point to rounding (~1e-16 m).
    np.testing.assert_allclose(np.abs(signed), brute, rtol=0, atol=1e-10)
    inside = PAPER.implicit(points) < 0
    assert inside.any() and (~inside).any()
    np.testing.assert_array_equal(signed < 0, inside)


@given(rotvec=st.tuples(*[st.floats(-np.pi, np.pi)] * 3),
       radii=st.tuples(*[st.floats(0.01, 0.2)] * 3),
       point=st.tuples(*[st.floats(-0.4, 0.4)] * 3))
def test_closest_point_is_on_the_surface_and_the_offset_is_normal(rotvec, radii, point):
    ellipsoid = Ellipsoid(center=[0.1, -0.2, 0.05], radii=radii,
                          axes=Rotation.from_rotvec(rotvec).as_matrix())
    point = ellipsoid.center + np.array(point)
    signed, closest = distance_to_ellipsoid(point, ellipsoid)
    # On the surface: sum (x_i / r_i)^2 = 1 to rounding.
    assert abs(ellipsoid.implicit(closest)) < 1e-11
    offset = point - closest
    assert np.linalg.norm(offset) == pytest.approx(abs(signed), rel=1e-12, abs=1e-15)
    # Optimality: the offset is along the normal (its tangential part vanishes) ...
    n = _normal(ellipsoid, closest)
    assert np.linalg.norm(offset - (offset @ n) * n) < 1e-10 * max(1.0, abs(signed))
    # ... and no point of a dense surface sample is closer.
    samples = _parametric(ellipsoid, np.stack(np.meshgrid(np.linspace(0, np.pi, 40),
                                                          np.linspace(0, 2 * np.pi, 80)), -1))
    assert np.min(np.linalg.norm(samples - point, axis=-1)) >= abs(signed) - 1e-12
    assert (signed < 0) == (ellipsoid.implicit(point) < 0)


def test_special_points_centre_axes_and_surface():
    e = Ellipsoid(center=[0, 0, 0], radii=[3.0, 2.0, 1.0], axes=np.eye(3))
    points = np.array([
        [0, 0, 0],  # centre: nearest is the end of the shortest axis
        [5, 0, 0], [0, 4, 0], [0, 0, -3],  # outside, on the axes
        [0, 0, 0.5],  # inside on the shortest axis
        [3, 0, 0], [0, -2, 0], [0, 0, 1],  # on the surface at the vertices
        [0.5, 0, 0],  # inside on the longest axis, within the evolute: nearest is off-axis
    ], dtype=float)
    signed, closest = distance_to_ellipsoid(points, e)
    np.testing.assert_allclose(signed[:8], [-1, 2, 2, 2, -0.5, 0, 0, 0], atol=1e-15)
    assert abs(closest[0, 2]) == pytest.approx(1.0) and np.allclose(closest[0, :2], 0)
    np.testing.assert_allclose(closest[5:8], points[5:8], atol=1e-15)
    # For (x0, 0, 0) inside near the centre, Eberly's closed form on the plane y2 = 0:
    # x0* = e0^2 x / (e0^2 - e2^2), x2* = e2 sqrt(1 - (x0*/e0)^2).
    x0 = 9 * 0.5 / (9 - 1)
    expected = np.array([x0, 0.0, np.sqrt(1 - (x0 / 3) ** 2)])
    np.testing.assert_allclose(np.abs(closest[8]), expected, atol=1e-15)
    assert signed[8] == pytest.approx(-np.linalg.norm(expected - points[8]), abs=1e-15)


def test_points_exactly_on_the_surface_have_distance_zero():
    rng = np.random.default_rng(2)
    angles = np.column_stack([rng.uniform(0, np.pi, 200), rng.uniform(0, 2 * np.pi, 200)])
    on = _parametric(PAPER, angles)
    signed, closest = distance_to_ellipsoid(on, PAPER)
    assert np.max(np.abs(signed)) < 1e-15
    np.testing.assert_allclose(closest, on, atol=1e-15)


@pytest.mark.parametrize("radii", [[0.1, 0.1, 0.05], [0.1, 0.05, 0.05], [0.07, 0.07, 0.07]])
def test_spheroids_and_spheres_are_handled(radii):
    e = Ellipsoid(center=[0.0, 0.0, 0.0], radii=radii, axes=np.eye(3))
    rng = np.random.default_rng(5)
    points = rng.normal(scale=0.1, size=(300, 3))
    points[:20, 2] = 0.0  # on a coordinate plane, where the special cases live
    points[20:30, :2] = 0.0  # on the z axis
    signed, closest = distance_to_ellipsoid(points, e)
    assert np.max(np.abs(e.implicit(closest))) < 1e-12
    if len(set(radii)) == 1:
        np.testing.assert_allclose(signed, np.linalg.norm(points, axis=1) - radii[0],
                                   atol=1e-15)
    brute = np.array([_brute_force(p, e) for p in points[:6]])
    np.testing.assert_allclose(np.abs(signed[:6]), brute, atol=1e-10)


def test_points_on_the_coordinate_planes_of_a_rotated_ellipsoid_match_brute_force():
    # Points on the ellipsoid's own principal planes exercise Eberly's branches for zero
    # coordinates (y2 = 0 inside may have its closest point off the plane).
    rng = np.random.default_rng(8)
    local = rng.normal(scale=0.05, size=(12, 3))
    local[:4, 0] = 0
    local[4:8, 1] = 0
    local[8:, 2] = 0
    points = PAPER.center + local @ PAPER.axes.T
    signed, _ = distance_to_ellipsoid(points, PAPER)
    brute = np.array([_brute_force(p, PAPER) for p in points])
    np.testing.assert_allclose(np.abs(signed), brute, atol=1e-10)


def test_vectorised_over_leading_axes_and_nan_propagates():
    rng = np.random.default_rng(3)
    points = PAPER.center + rng.normal(scale=0.05, size=(4, 5, 3))
    points[1, 2] = np.nan
    signed, closest = distance_to_ellipsoid(points, PAPER)
    assert signed.shape == (4, 5) and closest.shape == (4, 5, 3)
    assert np.isnan(signed[1, 2]) and np.isnan(closest[1, 2]).all()
    flat_signed, _ = distance_to_ellipsoid(points.reshape(-1, 3), PAPER)
    np.testing.assert_array_equal(signed.ravel(), flat_signed)


def test_far_points_are_exact():
    # Far away the distance tends to |x - c| - r along the axis; on an axis it is exact.
    e = Ellipsoid(center=[0, 0, 0], radii=[0.11, 0.0773, 0.0614], axes=np.eye(3))
    signed, _ = distance_to_ellipsoid([[1e6, 0, 0], [0, 0, -1e6]], e)
    np.testing.assert_allclose(signed, [1e6 - 0.11, 1e6 - 0.0614], rtol=1e-15)


def test_wrong_shape_is_refused():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        distance_to_ellipsoid(np.zeros((4, 2)), PAPER)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2\)"):
        distance_to_ellipse(np.zeros((4, 3)), Ellipse(center=[0, 0], semi_axes=[2, 1],
                                                      angle=0))


# --- the ellipse --------------------------------------------------------------------------


@given(angle=st.floats(-np.pi, np.pi), semi=st.tuples(st.floats(0.1, 3), st.floats(0.1, 3)),
       point=st.tuples(st.floats(-5, 5), st.floats(-5, 5)))
def test_ellipse_distance_is_optimal(angle, semi, point):
    ellipse = Ellipse(center=[0.3, -0.2], semi_axes=semi, angle=angle)
    point = np.array(point)
    signed, closest = distance_to_ellipse(point, ellipse)
    assert abs(ellipse.implicit(closest)) < 1e-11
    t = np.linspace(0, 2 * np.pi, 20001)
    curve = ellipse.center + (np.column_stack([np.cos(t), np.sin(t)]) * ellipse.semi_axes) \
        @ ellipse.axes.T
    sampled = np.min(np.linalg.norm(curve - point, axis=1))
    assert abs(signed) <= sampled + 1e-12
    # Some sample y_s lies within arc length delta of the true nearest point y*, and
    # |p - y_s|^2 = d^2 + |y_s - y*|^2 - 2 d n.(y_s - y*) with |n.(y_s - y*)| <= kappa delta^2/2.
    delta = 2 * np.pi * max(semi) / 20000
    kappa = max(semi) / min(semi) ** 2
    assert sampled <= np.sqrt(signed**2 + delta**2 * (1 + abs(signed) * kappa)) + 1e-12
    assert (signed < 0) == (ellipse.implicit(point) < 0)


def test_ellipse_centre_and_axes():
    ellipse = Ellipse(center=[0, 0], semi_axes=[2.0, 1.0], angle=0.0)
    signed, closest = distance_to_ellipse([[0, 0], [3, 0], [0, -4], [0.2, 0]], ellipse)
    np.testing.assert_allclose(signed[:3], [-1, 1, 3], atol=1e-15)
    x0 = 4 * 0.2 / (4 - 1)
    np.testing.assert_allclose(np.abs(closest[3]), [x0, np.sqrt(1 - (x0 / 2) ** 2)],
                               atol=1e-15)


# --- the sphere ---------------------------------------------------------------------------


def test_sphere_distance():
    sphere = Sphere(center=[1.0, 2.0, 3.0], radius=0.5)
    signed, closest = distance_to_sphere([[1.0, 2.0, 4.0], [1.0, 2.0, 3.0], [1.2, 2.0, 3.0]],
                                         sphere)
    np.testing.assert_allclose(signed, [0.5, -0.5, -0.3], atol=1e-15)
    np.testing.assert_allclose(closest, [[1, 2, 3.5], [1.5, 2, 3], [1.5, 2, 3]], atol=1e-15)


def test_sphere_distance_equals_the_ellipsoid_distance_with_equal_radii():
    sphere = Sphere(center=[0.1, 0.2, 0.3], radius=0.0456)
    as_ellipsoid = Ellipsoid(center=sphere.center, radii=[sphere.radius] * 3, axes=np.eye(3))
    points = np.random.default_rng(1).normal(scale=0.06, size=(200, 3)) + sphere.center
    np.testing.assert_allclose(distance_to_sphere(points, sphere)[0],
                               distance_to_ellipsoid(points, as_ellipsoid)[0], atol=1e-15)


@pytest.mark.parametrize("tiny", [1e-300, 1e-18, 1e-12, 1e-8])
def test_interior_points_a_hair_off_a_principal_plane_are_continuous(tiny):
    # Inside, near the plane z = 0, the nearest point is off the plane; the secular root is
    # then s = -1 + t with t ~ tiny, which bisection in s could not resolve (s + 1 would
    # round to 0). The result must approach the on-plane closed form continuously.
    e = Ellipsoid(center=[0, 0, 0], radii=[3.0, 2.0, 1.0], axes=np.eye(3))
    on_plane = np.array([0.4, 0.3, 0.0])
    signed0, closest0 = distance_to_ellipsoid(on_plane, e)
    signed, closest = distance_to_ellipsoid(on_plane + [0, 0, tiny], e)
    assert abs(e.implicit(closest)) < 1e-14
    # Moving the point by `tiny` moves the distance by at most `tiny` (1-Lipschitz).
    assert abs(signed - signed0) <= tiny * (1 + 1e-6) + 1e-15
    # The nearest point is a smooth function of the point here: it moves by O(tiny) too.
    np.testing.assert_allclose(closest, closest0, rtol=0, atol=10 * tiny + 1e-15)


def test_sphere_distance_of_a_non_finite_point_is_nan_like_the_ellipsoids():
    """(inf, 0, 0) gave (inf, [nan, 0, 0]); the docstrings promise NaN for such rows."""
    sphere = Sphere(center=[0.01, 0.0, 0.0], radius=0.05)
    points = [[np.inf, 0, 0], [0, -np.inf, 0], [np.nan, 0, 0], [0.2, 0, 0]]
    d, x = distance_to_sphere(points, sphere)
    d_e, x_e = distance_to_ellipsoid(points, sphere)
    assert np.all(np.isnan(d[:3])) and np.all(np.isnan(x[:3]))
    np.testing.assert_array_equal(np.isnan(d), np.isnan(d_e))
    np.testing.assert_array_equal(np.isnan(x), np.isnan(x_e))
    assert d[3] == pytest.approx(0.14)


@pytest.mark.parametrize(("function", "shape", "match"), [
    (distance_to_sphere, PAPER, "sphere must be a Sphere.*call distance_to_ellipsoid"),
    (distance_to_ellipsoid, Ellipse([0, 0], [2, 1], 0.3), "call distance_to_ellipse"),
    (distance_to_ellipse, PAPER, "ellipse must be an Ellipse.*call distance_to_ellipsoid"),
    (distance_to_ellipsoid, None, "ellipsoid must be an Ellipsoid, got NoneType"),
    (distance_to_ellipsoid, {"center": [0, 0, 0]}, "ellipsoid must be an Ellipsoid, got dict"),
    (distance_to_sphere, None, "sphere must be a Sphere, got NoneType"),
])
def test_a_shape_of_the_wrong_kind_is_a_shape_error(function, shape, match):
    """These were AttributeErrors ('Ellipsoid' object has no attribute 'radius')."""
    point = [0.3, 0.0] if function is distance_to_ellipse else [0.3, 0.0, 0.0]
    with pytest.raises(WristlibError, match=match):
        function(point, shape)


class _Duck:
    def __init__(self, **fields):
        self.__dict__.update(fields)


@pytest.mark.parametrize(("duck", "match"), [
    (_Duck(center=[0, 0, 0], radii=[1, -1, 1], axes=np.eye(3)), "must be positive .*positive"),
    (_Duck(center=[0, 0, 0], radii=[1, 0, 1], axes=np.eye(3)), "must be positive .*positive"),
    (_Duck(center=[0, 0, 0], radii=[1, 1, 1], axes=2 * np.eye(3)), "orthonormal"),  # gave 3
    (_Duck(center=[0, 0], radii=[1, 1, 1], axes=np.eye(3)), r"shape \(3,\)"),
    (_Duck(center=[0, 0, 0], radii="abc", axes=np.eye(3)), "must be an array of numbers"),
])
def test_duck_typed_ellipsoids_are_checked(duck, match):
    with pytest.raises(WristlibError, match=match):
        distance_to_ellipsoid([[2.0, 0.0, 0.0]], duck)


def test_duck_typed_shapes_that_are_valid_still_work():
    d, _ = distance_to_ellipsoid([[2.0, 0, 0]], _Duck(center=[0, 0, 0], radii=[1, 1, 1],
                                                     axes=np.eye(3)))
    assert d[0] == pytest.approx(1.0)
    d, _ = distance_to_sphere([2.0, 0, 0], _Duck(center=[0, 0, 0], radius=1.0))
    assert d == pytest.approx(1.0)
    with pytest.raises(WristlibError, match="positive"):
        distance_to_sphere([2.0, 0, 0], _Duck(center=[0, 0, 0], radius=-1.0))
