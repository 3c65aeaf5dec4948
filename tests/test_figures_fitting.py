"""Tests of wristlib.figures.fitting: Figure 3, the radii table and the fitting plots."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

# The figures are made without pyplot, so no backend is chosen or needed.
from wristlib.errors import WristlibError
from wristlib.figures.fitting import (
    PAPER_RADII_CM,
    bias_figure,
    conic_figure,
    figure3,
    radii_table,
    residuals_figure,
)
from wristlib.fit import Ellipse, Ellipsoid, Sphere, fit_conic
from wristlib.mesh import sample_surface

E = Ellipsoid(center=[0.135, 0.018, 0.004], radii=[0.110, 0.0773, 0.0614], axes=np.eye(3))


def test_figure3_draws_points_surface_axes_and_sphere(tmp_path):
    points = sample_surface(E, 3000, cap_half_angle=1.0, noise=2e-4, seed=1)
    points[5] = np.nan  # a drop-out is skipped, not drawn
    fig = figure3(points, E, Sphere(center=[0.17, 0.01, 0.007], radius=0.069), unit="mm",
                  max_points=500)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert ax.name == "3d"
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert "fitted ellipsoid" in labels and "least-squares sphere" in labels
    assert "hand trajectory (500 frames shown)" in labels
    assert any(label.startswith("x: r = 110 mm") for label in labels)
    assert ax.get_xlabel() == "x' (mm)"
    # Equal scales on the three axes, so the ellipsoid is not distorted.
    spans = [np.ptp(getattr(ax, f"get_{a}lim")()) for a in "xyz"]
    np.testing.assert_allclose(spans, spans[0])
    fig.savefig(tmp_path / "fig3.png", dpi=60)
    assert (tmp_path / "fig3.png").stat().st_size > 1000


def test_figure3_refuses_bad_input():
    with pytest.raises(ValueError, match="unit"):
        figure3(np.zeros((10, 3)), E, unit="inch")
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        figure3(np.zeros((10, 2)), E)


def test_radii_table_converts_units_and_orders_the_columns():
    table = radii_table({"paper": PAPER_RADII_CM, "truth": E, "sphere": Sphere([0, 0, 0], 0.05)},
                        units_of={"paper": "cm"}, unit="mm", digits=1)
    lines = table.splitlines()
    assert lines[0] == "| semi-axis | paper | truth | sphere |"
    assert lines[2] == "| r1 (x, longest) (mm) | 110.0 | 110.0 | 50.0 |"
    assert lines[4].endswith("| 61.4 | 61.4 | 50.0 |")
    with pytest.raises(ValueError, match="three radii"):
        radii_table({"bad": [1.0, 2.0]})


def test_the_other_plots_return_figures():
    rng = np.random.default_rng(0)
    fig = residuals_figure({"a": rng.normal(size=100) * 1e-3, "b": rng.normal(size=100) * 2e-3})
    assert len(fig.axes[0].get_legend().get_texts()) == 2
    fig = bias_figure([30, 60, 90], [0.1, 0.5], np.zeros((2, 3)), refined_mm=np.ones((2, 3)))
    assert len(fig.axes[0].get_lines()) == 5  # 2 x 2 curves and the zero line
    # the quantity drawn, not the shape check's description of the array (as it once was)
    assert fig.axes[0].get_ylabel() == "error of the longest radius (mm)"
    t = np.linspace(-0.5, 0.5, 40)
    xy = np.column_stack([3 * np.cos(t), np.sin(t)]) + rng.normal(scale=0.05, size=(40, 2))
    fig = conic_figure(xy, ellipse=Ellipse([0, 0], [3, 1], 0), conic=fit_conic(xy),
                       truth=Ellipse([0, 0], [3, 1], 0), title="arc")
    assert fig.axes[0].get_title() == "arc"


@pytest.mark.parametrize(("errors_mm", "refined_mm"), [
    (np.zeros((3, 3)), None),  # one noise level: the extra rows were silently ignored
    (np.zeros((1, 2)), None),
    (np.zeros(3), None),
    (np.zeros((1, 3)), np.zeros((2, 3))),
])
def test_bias_figure_needs_one_row_per_noise_and_one_column_per_cap(errors_mm, refined_mm):
    with pytest.raises(WristlibError, match=r"must (have|have the) shape"):
        bias_figure([1, 2, 3], [0.1], errors_mm, refined_mm=refined_mm)


def test_bias_figure_with_too_few_rows_is_a_figure_error_not_an_index_error():
    with pytest.raises(WristlibError, match=r"errors_mm must have shape \(3, 3\)"):
        bias_figure([1, 2, 3], [0.1, 0.2, 0.3], np.zeros((2, 3)))


@pytest.mark.parametrize(("options", "match"), [
    ({"max_points": 2.5}, "max_points must be an integer >= 0"),
    ({"max_points": -1}, "max_points must be an integer >= 0"),
    ({"elev": "a"}, "elev must be a finite number"),
    ({"azim": np.nan}, "azim must be a finite number"),
    ({"seed": -1}, "seed must be an integer >= 0"),
    ({"sphere": "s"}, "sphere must be an Ellipsoid or a Sphere"),
])
def test_figure3_checks_its_options(options, match):
    with pytest.raises(WristlibError, match=match):
        figure3(np.zeros((10, 3)), E, **options)


def test_figure3_refuses_what_is_not_an_ellipsoid_or_points():
    with pytest.raises(WristlibError, match="ellipsoid must be an Ellipsoid or a Sphere"):
        figure3(np.zeros((10, 3)), {"center": 0})
    with pytest.raises(WristlibError, match="points must be an array of numbers"):
        figure3("abc", E)


def test_radii_table_needs_a_mapping_and_sane_digits():
    with pytest.raises(WristlibError, match="columns must be a mapping"):
        radii_table([E])  # a list of shapes: was a TypeError from str.join
    with pytest.raises(WristlibError, match="digits must be an integer from 0 to 15"):
        radii_table({"a": E}, digits=-1)
    with pytest.raises(WristlibError, match=r"columns\['a'\] must be an array of numbers"):
        radii_table({"a": "abc"})


def test_residuals_and_conic_figures_check_their_input():
    with pytest.raises(WristlibError, match="residuals is empty"):
        residuals_figure({})
    with pytest.raises(WristlibError, match="bins must be an integer >= 1"):
        residuals_figure({"a": [1.0, 2.0]}, bins=0)
    with pytest.raises(WristlibError, match="residuals must be a mapping"):
        residuals_figure([1.0, 2.0])
    xy = np.random.default_rng(0).normal(size=(5, 2))
    with pytest.raises(WristlibError, match=r"xy must have shape \(n, 2\)"):
        conic_figure(np.zeros((5, 3)))
    with pytest.raises(WristlibError, match="no points"):
        conic_figure(np.empty((0, 2)))
    with pytest.raises(WristlibError, match="six finite coefficients"):
        conic_figure(xy, conic=[1, 2, 3])


def test_radii_table_quotes_printed_numbers_as_they_are():
    from wristlib.figures.fitting import PAPER_RADII_PRINTED_CM, radii_table

    table = radii_table({"paper": PAPER_RADII_PRINTED_CM, "fit": [0.11, 0.0773, 0.0614]},
                        digits=3)
    assert "| 11.0 | 11.000 |" in table and "| 6.14 | 6.140 |" in table
