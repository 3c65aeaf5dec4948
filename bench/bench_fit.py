"""Benchmarks of the fits and distances: ratios against a lower bound and against peers.

``run()`` returns, each timed in this one run (best of a few repeats):

- ``fit_ellipsoid`` on 3600 points (the paper's capture size) against forming the 10x10
  scatter matrix ``D^T D`` of those points (the design matrix once, then one BLAS product),
  which any algebraic fit must do at least; and the
  algebraic part alone (``reduced_eigensystem``) against the same bound, since most of a fit's
  time goes into the exact orthogonal residuals it reports;
- ``fit_ellipse`` against scikit-image's ``EllipseModel`` (the same Halir–Flusser reduction) on
  the same 3600 points in the plane;
- ``distance_to_ellipsoid`` on 10^5 points against ``trimesh.proximity.closest_point`` on an
  icosphere mesh of the ellipsoid with 5 subdivisions (20,480 faces, facets within 31 µm of the
  surface for the paper's radii, i.e. ~3e-4 of the radius; ours is exact to rounding). The
  peer is timed on 2000 points and scaled by 50: its cost is linear in the number of queries.

Ratios are ``peer_s / ours_s`` (above 1: ours is faster; for the lower bound, the fraction of
our time that the unavoidable part takes).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from bench import best_time
from wristlib.distance import distance_to_ellipsoid
from wristlib.fit import (
    Ellipse,
    Ellipsoid,
    design_matrix,
    fit_ellipse,
    fit_ellipsoid,
    reduced_eigensystem,
)
from wristlib.mesh import ellipsoid_mesh, mesh_deviation, sample_surface

N_FIT = 3600
N_DISTANCE = 100_000
N_PEER = 2_000
SUBDIVISIONS = 5
REPEATS = 5
# The millisecond entries (the fits, their bound, the peer) take the best of more repeats: on
# a busy machine the best of five of a 1 ms call still carries the others' load.
FAST_REPEATS = 50

PAPER = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614],
                  axes=Rotation.from_rotvec([0.05, 0.04, 0.15]).as_matrix())


def _entry(ours: float, peer: float, name: str, note: str) -> dict:
    return {"ours_s": ours, "peer_s": peer, "ratio": peer / ours, "peer": name, "note": note}


def run() -> dict:
    """Time the three comparisons; return ``{name: {ours_s, peer_s, ratio, peer, note}}``."""
    from skimage.measure import EllipseModel
    from trimesh.proximity import closest_point

    points = sample_surface(PAPER, N_FIT, cap_half_angle=np.radians(70), noise=0.2e-3,
                            seed=20090801)
    results = {}

    def form_scatter():  # D once, then D^T D by one BLAS call, float64 like the fit
        design = design_matrix(points)
        return design.T @ design

    ours = best_time(lambda: fit_ellipsoid(points), FAST_REPEATS)
    scatter = best_time(form_scatter, FAST_REPEATS)
    results["fit_ellipsoid_3600"] = _entry(
        ours, scatter, "forming D^T D (lower bound)",
        "checks, centring/scaling, D and one D^T D (the bound's own work), the 6+4 "
        "reduction and 6x6 eig, the result; its coefficients and exact orthogonal residuals "
        "(rms, max_abs) are computed when first read (the residuals: see the next entry). "
        "Target 3x the bound (ratio >= 0.33). What bounds the rest: the checks, copy, "
        "centring and scaling of the points (about 0.06 ms) and some sixty calls of 1-5 us "
        "each (the 6+4 reduction, the small eigenproblems by LAPACK directly, the geometry), "
        "per-call overhead rather than arithmetic. Tried: one D^T D in place of CholeskyQR2, "
        "LAPACK without numpy's wrappers, the flatness test on a block of D^T D (all kept); "
        "dsyrk for D^T D (slower than the product here); without the distinct-rows test "
        "(4-8 us) or also the flatness test (ratio 0.30): checks kept")
    with_rms = best_time(lambda: fit_ellipsoid(points).rms, REPEATS)
    results["fit_ellipsoid_with_rms_3600"] = _entry(
        with_rms, scatter, "forming D^T D (lower bound)",
        "the fit and then its rms read: the exact distances of all 3600 points (Eberly)")
    core = best_time(lambda: reduced_eigensystem(points), FAST_REPEATS)
    results["li_griffiths_core_3600"] = _entry(
        core, scatter, "forming D^T D (lower bound)",
        "the algebraic part alone (reduced_eigensystem): checks, D^T D, the 6+4 reduction, "
        "6x6 eig; no residuals")

    truth = Ellipse(center=[0.2, -0.1], semi_axes=[0.11, 0.0773], angle=0.3)
    rng = np.random.default_rng(7)
    t = rng.uniform(-1.2, 1.2, N_FIT)
    xy = truth.center + (np.column_stack([np.cos(t), np.sin(t)]) * truth.semi_axes) \
        @ truth.axes.T + rng.normal(scale=0.2e-3, size=(N_FIT, 2))
    if hasattr(EllipseModel, "from_estimate"):
        def peer_ellipse():
            return EllipseModel.from_estimate(xy)
    else:  # older scikit-image
        def peer_ellipse():
            return EllipseModel().estimate(xy)
    ours = best_time(lambda: fit_ellipse(xy), FAST_REPEATS)
    peer = best_time(peer_ellipse, FAST_REPEATS)
    results["fit_ellipse_3600"] = _entry(
        ours, peer, "skimage EllipseModel",
        "both fit only; ours computes its exact orthogonal residuals when rms is read")

    queries = PAPER.center + np.random.default_rng(11).normal(scale=0.08, size=(N_DISTANCE, 3))
    mesh = ellipsoid_mesh(PAPER, SUBDIVISIONS)
    closest_point(mesh, queries[:10])  # build trimesh's spatial index outside the timing
    signed, _ = distance_to_ellipsoid(queries[:N_PEER], PAPER)
    _, mesh_distance, _ = closest_point(mesh, queries[:N_PEER])
    # The two must agree to the mesh's accuracy, or the timing compares different things.
    bound = mesh_deviation(PAPER, SUBDIVISIONS)
    assert np.max(np.abs(mesh_distance - np.abs(signed))) <= bound + 1e-12
    ours = best_time(lambda: distance_to_ellipsoid(queries, PAPER), repeats=3)
    peer = (best_time(lambda: closest_point(mesh, queries[:N_PEER]), repeats=1)
            * (N_DISTANCE / N_PEER))
    results["distance_to_ellipsoid_1e5"] = _entry(
        ours, peer, f"trimesh.proximity.closest_point ({len(mesh.faces)} faces)",
        f"mesh within {bound * 1e6:.0f} um of the surface; peer timed on {N_PEER} points x "
        f"{N_DISTANCE // N_PEER}")
    return results


if __name__ == "__main__":
    for key, entry in run().items():
        print(f"{key}: ours {entry['ours_s']:.4g} s, {entry['peer']} {entry['peer_s']:.4g} s, "
              f"ratio {entry['ratio']:.3g} ({entry['note']})")
