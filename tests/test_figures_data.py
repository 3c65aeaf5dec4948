"""The data behind Figures 3 and 8 (``figure3_data``, ``figure8_data``) and the book's
interactive rendering of it (``book/_support/interactive.py``, plotly).

The interactive figures must show the numbers the static ones draw, so these tests compare
the data with what Matplotlib drew and with what plotly was given.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from wristlib.errors import WristlibError
from wristlib.figures.fitting import figure3, figure3_data
from wristlib.figures.joints import circumduction_q, figure8, figure8_data
from wristlib.fit import Ellipsoid, Sphere
from wristlib.joints import EllipsoidJoint
from wristlib.mesh import sample_surface
from wristlib.synth import PAPER_RADII_M

E = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614], axes=np.eye(3))
S = Sphere(center=[0.17, 0.01, 0.007], radius=0.069)
BOOK = Path(__file__).resolve().parents[1] / "book"


@pytest.fixture(scope="module")
def interactive():
    sys.path.insert(0, str(BOOK))
    try:
        from _support import interactive
    finally:
        sys.path.remove(str(BOOK))
    return interactive


def _points():
    points = sample_surface(E, 3000, cap_half_angle=1.0, noise=2e-4, seed=1)
    points[5] = np.nan
    return points


def test_figure3_data_is_what_figure3_draws():
    data = figure3_data(_points(), E, S, unit="mm", max_points=500)
    assert data["points"].shape == (500, 3) and np.isfinite(data["points"]).all()
    fig = figure3(_points(), E, S, unit="mm", max_points=500)
    scatter = fig.axes[0].collections[2]  # ellipsoid, sphere, then the trajectory
    drawn = np.column_stack(scatter._offsets3d)
    assert np.allclose(drawn, data["points"])
    assert np.allclose(data["center"], E.center * 1000)
    for (_, tip, radius), r, axis in zip(data["axes"], E.radii, E.axes.T, strict=True):
        assert np.isclose(radius, r * 1000) and np.allclose(tip, (E.center + r * axis) * 1000)
    v = data["ellipsoid"]["vertices"] / 1000 - E.center
    assert np.allclose(np.sum((v / E.radii) ** 2, axis=1), 1.0, atol=1e-9), "on the ellipsoid"
    assert data["sphere"]["faces"].max() < len(data["sphere"]["vertices"])
    assert figure3_data(_points(), E)["sphere"] is None


def test_figure3_data_checks_like_figure3():
    with pytest.raises(WristlibError, match="unit"):
        figure3_data(_points(), E, unit="inch")
    with pytest.raises(WristlibError, match="Ellipsoid"):
        figure3_data(_points(), {"center": 0})


def test_figure8_data_is_the_joint():
    data = figure8_data(PAPER_RADII_M, "normal", 6)
    joint = EllipsoidJoint(PAPER_RADII_M)
    q = circumduction_q(6)
    assert np.allclose(data["q"], q)
    assert np.allclose(data["frames"][:, :3, :3], joint.G(q)[:, :3, :3])
    assert np.allclose(data["frames"][:, :3, 3], joint.position(q) * 100)
    assert np.allclose(data["path"], joint.position(circumduction_q(120)) * 100)
    x, y, z = data["wireframe"]
    assert np.allclose((x / 11.0) ** 2 + (y / 7.73) ** 2 + (z / 6.14) ** 2, 1.0)
    assert len(figure8(PAPER_RADII_M, n_frames=6).axes) == 1
    with pytest.raises(WristlibError, match="n_frames"):
        figure8_data(PAPER_RADII_M, n_frames=0)


def test_interactive_figure3_draws_the_same_numbers(interactive):
    data = figure3_data(_points(), E, S, unit="cm", max_points=300)
    fig = interactive.figure3(data)
    meshes = [t for t in fig.data if t.type == "mesh3d"]
    assert [t.name for t in meshes] == ["fitted ellipsoid", "least-squares sphere"]
    assert np.allclose(np.column_stack([meshes[0].x, meshes[0].y, meshes[0].z]),
                       data["ellipsoid"]["vertices"])
    trajectory = next(t for t in fig.data if t.name.startswith("hand trajectory"))
    assert np.allclose(np.column_stack([trajectory.x, trajectory.y, trajectory.z]),
                       data["points"])
    assert fig.layout.scene.aspectmode == "data", "equal scales, as in the static figure"


def test_interactive_figure8_draws_every_child_frame(interactive):
    data = figure8_data(PAPER_RADII_M, "sphere", 5)
    fig = interactive.figure8(data)
    children = [t for t in fig.data if t.legendgroup == "child"]
    assert len(children) == 5 * 3
    blue = [t for t in children if t.line.color == "#1f77b4"]
    for trace, G in zip(blue, data["frames"], strict=True):
        start, end = np.array([trace.x, trace.y, trace.z]).T
        assert np.allclose(start, G[:3, 3])
        assert np.allclose((end - start) / data["length"], G[:3, 2])


def test_show_writes_no_script_source(interactive):
    html = interactive.show(interactive.figure8(figure8_data()), "test").data
    assert 'id="wrist-test"' in html and "Plotly.newPlot" in html
    spec = html.split('id="wrist-test-figure">')[1].split("</script>")[0]
    assert len(json.loads(spec)["data"]) > 0, "the figure's JSON is embedded whole"
    assert "<script src" not in html and "cdn" not in html.lower(), "plotly.js is not inlined"
    assert len(html) < 200_000, "the library itself is served from the build, once"
