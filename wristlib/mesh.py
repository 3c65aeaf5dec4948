"""Surfaces of the fitted joints: trimesh meshes, GLB/STL export, and points sampled on them.

The fitted ellipsoid is a smooth surface; to draw it, turn it in a 3D viewer or hand it to a
mesh library it is triangulated as an icosphere mapped by ``x = c + R diag(r) u``. That
mapping sends the unit sphere onto the ellipsoid exactly, so only the facets' chords deviate
from it, by at most :func:`mesh_deviation` (the bound used when comparing distances to the
mesh with the exact distances of :mod:`wristlib.distance`).

:func:`sample_surface` draws points on a cap of an ellipsoid or sphere, with or without
noise: the simulated captures of the tests and of the chapters' accuracy studies.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from . import _checks
from ._shapes import Ellipsoid, Sphere

__all__ = ["ellipsoid_mesh", "mesh_deviation", "export_surface", "sample_surface"]

_FORMATS = {".glb": "glb", ".stl": "stl"}


def _center_radii_axes(shape) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    _checks.require(isinstance(shape, Ellipsoid | Sphere),
                    f"expected an Ellipsoid or a Sphere, got {type(shape).__name__}")
    return shape.center, shape.radii, shape.axes  # a Sphere has radii (r, r, r) and axes I


def _unit_icosphere(subdivisions: int) -> trimesh.Trimesh:
    subdivisions = _checks.count(subdivisions, "subdivisions", "7 has 327,680 faces", maximum=7)
    return trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)


def ellipsoid_mesh(shape: Ellipsoid | Sphere, subdivisions: int = 4) -> trimesh.Trimesh:
    """A closed triangle mesh of an ellipsoid (or sphere), outward normals.

    Parameters
    ----------
    shape : Ellipsoid or Sphere
    subdivisions : int
        Icosphere subdivisions: ``20 * 4**subdivisions`` faces (4 gives 5120).

    Returns
    -------
    trimesh.Trimesh
        Vertices on the exact surface, in the units of ``shape``.
    """
    center, radii, axes = _center_radii_axes(shape)
    sphere = _unit_icosphere(subdivisions)
    return trimesh.Trimesh(vertices=center + (sphere.vertices * radii) @ axes.T,
                           faces=sphere.faces, process=False)


def mesh_deviation(shape: Ellipsoid | Sphere, subdivisions: int = 4) -> float:
    """Upper bound on the Hausdorff distance between :func:`ellipsoid_mesh` and the surface.

    A face of the unit icosphere lies at distance ``cos(alpha) >= cos(alpha_max)`` from the
    centre, where ``alpha`` is the angular circumradius of the face. A face point ``t u``
    (``|u| = 1``, ``cos(alpha_max) <= t <= 1``) maps to ``M t u`` with ``M = R diag(r)``, and
    ``M u`` is on the ellipsoid, so the two are ``|M u| (1 - t) <= r_max (1 - cos alpha_max)``
    apart; conversely a surface point ``M u`` is as close to the mesh point on the same ray.
    Hence distances to the mesh and to the ellipsoid differ by at most this bound.

    Returns
    -------
    float
        ``r_max (1 - cos(alpha_max))``, in the units of ``shape``.
    """
    _, radii, _ = _center_radii_axes(shape)
    sphere = _unit_icosphere(subdivisions)
    triangles = sphere.vertices[sphere.faces]
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    plane_distance = np.abs(np.sum(normals * triangles[:, 0], axis=1))
    return float(np.max(radii) * (1.0 - np.min(plane_distance)))


def export_surface(shape: Ellipsoid | Sphere, path, subdivisions: int = 4) -> Path:
    """Write the joint surface as GLB or STL (chosen by the suffix) for any 3D viewer.

    Parameters
    ----------
    shape : Ellipsoid or Sphere
    path : str or Path
        Ending in ``.glb`` or ``.stl``; parent folders are created.
    subdivisions : int

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    file_type = _FORMATS.get(path.suffix.lower())
    _checks.require(file_type is not None,
                    f"export_surface writes {sorted(_FORMATS)} files; got {path.name!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    # both formats are binary: trimesh (>= 4) exports them as bytes
    path.write_bytes(ellipsoid_mesh(shape, subdivisions).export(file_type=file_type))
    return path


def sample_surface(shape: Ellipsoid | Sphere, n: int, *, cap_half_angle: float = np.pi,
                   axis: int = 0, noise: float = 0.0, seed: int | None = 0) -> np.ndarray:
    """Points on a cap of an ellipsoid or sphere, optionally with Gaussian noise.

    Directions ``u`` are uniform on the unit-sphere cap of half-angle ``cap_half_angle``
    around ``+e_axis`` and mapped to ``c + R diag(r) u``; then independent Gaussian noise of
    standard deviation ``noise`` is added to each coordinate (like marker noise).

    Parameters
    ----------
    shape : Ellipsoid or Sphere
    n : int
        Number of points, at least 1.
    cap_half_angle : float
        Half-angle of the cap (rad), in (0, π]; ``pi`` for the whole surface.
    axis : int
        Index of the ellipsoid axis at the cap's pole (0 = longest): 0, 1 or 2.
    noise : float
        Standard deviation per coordinate, in the units of ``shape``; finite and >= 0.
    seed : int, numpy.random.Generator or None
        Seed (an integer >= 0) of ``numpy.random.default_rng``, or a generator to draw from.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    WristlibError
        If ``shape`` is not an Ellipsoid or a Sphere or an argument is out of its range.
    """
    center, radii, axes = _center_radii_axes(shape)
    n = _checks.count(n, "n", "the number of points", minimum=1)
    cap_half_angle = _checks.number(cap_half_angle, "cap_half_angle", "radians")
    _checks.require(0 < cap_half_angle <= np.pi, f"cap_half_angle must be in (0, pi] radians, "
                    f"got {cap_half_angle}" + (" (degrees?)" if cap_half_angle > np.pi else ""))
    axis = _checks.count(axis, "axis", "the ellipsoid axis at the cap's pole", maximum=2)
    noise = _checks.positive(noise, "noise", "a standard deviation in the units of the shape",
                             zero=True)
    _checks.require(seed is None or (_checks.is_count(seed) and seed >= 0)
                    or isinstance(seed, np.random.Generator | np.random.SeedSequence),
                    f"seed must be None, an integer >= 0 or a numpy.random.Generator, got {seed!r}")
    rng = np.random.default_rng(seed)
    # Uniform on the cap: cos(polar angle) is uniform on [cos(half angle), 1].
    cos_polar = rng.uniform(np.cos(cap_half_angle), 1.0, n)
    azimuth = rng.uniform(0.0, 2 * np.pi, n)
    sin_polar = np.sqrt(1 - cos_polar**2)
    # the pole's coordinate goes in column ``axis``, the other two keep their order
    local = np.insert(sin_polar[:, None] * np.column_stack([np.cos(azimuth), np.sin(azimuth)]),
                      axis, cos_polar, axis=1)
    points = center + (local * radii) @ axes.T
    if noise:
        points = points + rng.normal(scale=noise, size=points.shape)
    return points
