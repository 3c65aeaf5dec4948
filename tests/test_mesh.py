"""Tests of wristlib.mesh: the joint surface as a trimesh mesh, its export, cap samples."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from wristlib.distance import distance_to_ellipsoid
from wristlib.errors import WristlibError
from wristlib.fit import Ellipsoid, Sphere
from wristlib.mesh import ellipsoid_mesh, export_surface, mesh_deviation, sample_surface

PAPER = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614],
                  axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())


def test_mesh_vertices_lie_on_the_ellipsoid_and_enclose_its_volume():
    mesh = ellipsoid_mesh(PAPER, subdivisions=4)
    assert len(mesh.faces) == 20 * 4**4
    assert mesh.is_watertight and mesh.is_winding_consistent
    np.testing.assert_allclose(PAPER.implicit(mesh.vertices), 0, atol=1e-12)
    exact = 4 / 3 * np.pi * np.prod(PAPER.radii)
    # An inscribed polyhedron: slightly smaller than the ellipsoid, by the chord error.
    assert exact * (1 - 3 * mesh_deviation(PAPER, 4) / PAPER.radii[-1]) < mesh.volume < exact
    # Outward normals: the centroid of each face plus its normal moves away from the centre.
    outward = np.sum(mesh.face_normals * (mesh.triangles_center - PAPER.center), axis=1)
    assert np.all(outward > 0)


@pytest.mark.parametrize("subdivisions", [2, 3, 4])
def test_mesh_deviation_bounds_the_distance_of_the_facets_to_the_surface(subdivisions):
    mesh = ellipsoid_mesh(PAPER, subdivisions)
    bound = mesh_deviation(PAPER, subdivisions)
    # Face centroids are the farthest points of the facets from the surface, nearly.
    d, _ = distance_to_ellipsoid(mesh.triangles_center, PAPER)
    assert np.all(d < 0) and np.max(-d) <= bound
    assert np.max(-d) > 0.3 * bound  # the bound is not vacuous
    assert mesh_deviation(PAPER, subdivisions + 1) < bound / 3


@pytest.mark.parametrize("suffix", [".glb", ".stl"])
def test_export_writes_a_file_that_loads_back(tmp_path, suffix):
    path = export_surface(PAPER, tmp_path / "joint" / f"wrist{suffix}", subdivisions=3)
    assert path.is_file() and path.stat().st_size > 1000
    loaded = trimesh.load(path, force="mesh")
    assert len(loaded.faces) == 20 * 4**3
    np.testing.assert_allclose(np.sort(loaded.bounds[1] - loaded.bounds[0]),
                               np.sort(ellipsoid_mesh(PAPER, 3).extents), rtol=1e-6)


def test_export_refuses_an_unknown_format(tmp_path):
    with pytest.raises(ValueError, match=r"\.glb"):
        export_surface(PAPER, tmp_path / "wrist.obj")


def test_samples_lie_on_the_requested_cap():
    half = np.radians(40)
    points = sample_surface(PAPER, 2000, cap_half_angle=half, seed=3)
    np.testing.assert_allclose(PAPER.implicit(points), 0, atol=1e-12)
    unit = (points - PAPER.center) @ PAPER.axes / PAPER.radii  # back on the unit sphere
    polar = np.arccos(np.clip(unit[:, 0], -1, 1))
    assert polar.max() <= half + 1e-12 and polar.max() > 0.95 * half
    # Uniform on the cap: the share of points within half the polar angle is its area share.
    share = np.mean(polar < half / 2)
    expected = (1 - np.cos(half / 2)) / (1 - np.cos(half))
    assert abs(share - expected) < 0.03


def test_samples_are_seeded_and_noise_has_the_requested_size():
    a = sample_surface(PAPER, 500, noise=0.2e-3, seed=1)
    np.testing.assert_array_equal(a, sample_surface(PAPER, 500, noise=0.2e-3, seed=1))
    clean = sample_surface(PAPER, 500, seed=1)
    assert np.std(a - clean) == pytest.approx(0.2e-3, rel=0.05)


def test_sphere_surfaces_and_bad_arguments():
    sphere = Sphere(center=[0, 0, 0], radius=0.0456)
    np.testing.assert_allclose(np.linalg.norm(ellipsoid_mesh(sphere, 2).vertices, axis=1),
                               0.0456, rtol=1e-12)
    with pytest.raises(WristlibError, match="subdivisions"):
        ellipsoid_mesh(PAPER, 9)
    with pytest.raises(WristlibError, match="Ellipsoid or a Sphere"):
        ellipsoid_mesh((0, 0, 0), 2)
    with pytest.raises(WristlibError, match="cap_half_angle"):
        sample_surface(PAPER, 10, cap_half_angle=0)
    with pytest.raises(WristlibError, match="noise"):
        sample_surface(PAPER, 10, noise=-1)


@pytest.mark.parametrize(("options", "match"), [
    ({"noise": float("nan")}, "noise must be a finite number"),  # gave all-NaN points
    ({"noise": float("inf")}, "noise must be a finite number"),  # gave ±inf points
    ({"noise": "a"}, "noise must be a finite number"),
    ({"noise": [0.1, 0.2]}, "noise must be a finite number"),
    ({"cap_half_angle": "a"}, "cap_half_angle must be a finite number"),
    ({"cap_half_angle": [1, 2]}, "cap_half_angle must be a finite number"),
    ({"cap_half_angle": np.nan}, "cap_half_angle must be a finite number"),
    ({"cap_half_angle": 90}, r"\(0, pi\] radians, got 90.0 \(degrees\?\)"),
    ({"axis": 1.0}, "axis must be an integer from 0 to 2"),  # gave an IndexError
    ({"axis": True}, "axis must be an integer from 0 to 2"),  # was taken as 1
    ({"axis": -1}, "axis must be an integer from 0 to 2"),
    ({"seed": "a"}, "seed must be None, an integer >= 0"),
    ({"seed": 1.5}, "seed must be None, an integer >= 0"),
    ({"seed": -1}, "seed must be None, an integer >= 0"),
])
def test_sample_surface_checks_its_options(options, match):
    with pytest.raises(WristlibError, match=match):
        sample_surface(PAPER, 3, **options)


@pytest.mark.parametrize("n", [0, -1, 2.5, "5", None, True])
def test_sample_surface_needs_a_positive_integer_count(n):
    with pytest.raises(WristlibError, match="n must be an integer >= 1"):
        sample_surface(PAPER, n)


def test_sample_surface_accepts_numpy_integers_and_generators():
    a = sample_surface(PAPER, np.int64(4), axis=np.int32(2), seed=np.uint8(3))
    b = sample_surface(PAPER, 4, axis=2, seed=3)
    np.testing.assert_array_equal(a, b)
    assert sample_surface(PAPER, 4, seed=np.random.default_rng(3)).shape == (4, 3)


def test_subdivisions_true_is_not_taken_as_one():
    with pytest.raises(WristlibError, match="subdivisions"):
        ellipsoid_mesh(PAPER, True)


def test_export_to_an_unknown_format_is_refused(tmp_path):
    with pytest.raises(WristlibError, match="writes"):
        export_surface(PAPER, tmp_path / "joint.obj")
