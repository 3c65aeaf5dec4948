"""Tests of wristlib.figures.tracking: the arguments of Figure 9 and the IK plots.

What the figures draw from a real IK run is tested in tests/test_ik.py; here the arguments a
reader can get wrong: many series, bin widths, planes and shapes.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from wristlib.errors import WristlibError
from wristlib.figures.tracking import convergence_figure, figure9, straight_path_figure

FLEXION = np.linspace(-1.0, 1.0, 50)


def _legend(fig) -> list[str]:
    return [text.get_text() for text in fig.axes[0].get_legend().get_texts()]


def test_figure9_draws_every_series_past_the_fifth():
    """zip(..., _COLOURS, strict=False) used to drop the sixth and later series silently."""
    errors = {f"j{i}": np.full(50, 0.001 * i) for i in range(12)}
    fig = figure9(FLEXION, errors)
    assert _legend(fig) == [f"j{i} (RMS {i:.2f} mm)" for i in range(12)]
    lines = [line for line in fig.axes[0].get_lines() if not line.get_label().startswith("_")]
    styles = {(line.get_color(), line.get_linestyle()) for line in lines}
    assert len(styles) == 12  # colours repeat after ten, with another line style


def test_convergence_figure_draws_every_series():
    fig = convergence_figure({f"m{i}": [1.0, 0.1, 0.01] for i in range(7)})
    assert _legend(fig) == [f"m{i}" for i in range(7)]


@pytest.mark.parametrize("bin_deg", [0.0, -5.0, np.nan, np.inf, "5", None])
def test_figure9_bin_width_must_be_a_positive_number(bin_deg):
    """0 gave 'arange: cannot compute length', -5 drew no median line at all."""
    with pytest.raises(WristlibError, match="bin_deg must be a finite number > 0"):
        figure9(FLEXION, {"a": np.zeros(50)}, bin_deg=bin_deg)


def test_figure9_refuses_a_bin_width_that_would_take_hours_and_does_so_at_once():
    """bin_deg=1e-7 looped over ~1e9 bins in Python."""
    start = time.perf_counter()
    with pytest.raises(WristlibError, match="more than 10000"):
        figure9(FLEXION, {"a": np.zeros(50)}, bin_deg=1e-7)
    assert time.perf_counter() - start < 1.0
    # the finest width allowed for this span still draws, and quickly
    start = time.perf_counter()
    figure9(np.linspace(-1.2, 1.0, 100_000), {"a": np.zeros(100_000)}, bin_deg=0.0127)
    assert time.perf_counter() - start < 10.0


def test_figure9_median_line_is_the_median_of_each_bin():
    flexion = np.radians(np.repeat([-12.5, -7.5, 2.5], 5))
    errors = np.repeat([1.0, 2.0, 3.0], 5) * 1e-3
    errors[::5] = 0.1  # one outlier per bin: the median ignores it
    fig = figure9(flexion, {"e": errors})
    line = next(line for line in fig.axes[0].get_lines() if line.get_label().startswith("e"))
    np.testing.assert_allclose(line.get_xdata(), [-12.5, -7.5, 2.5])
    np.testing.assert_allclose(line.get_ydata(), [1.0, 2.0, 3.0])


def test_figure9_refuses_degrees_and_says_when_a_series_has_no_finite_frame():
    with pytest.raises(WristlibError, match="degrees"):
        figure9(np.degrees(FLEXION), {"a": np.zeros(50)})
    fig = figure9(FLEXION, {"a": np.full(50, np.nan), "b": np.zeros(50)})
    assert _legend(fig)[0] == "a (no finite frames)"
    with pytest.raises(WristlibError, match="errors must be a mapping"):
        figure9(FLEXION, [np.zeros(50)])
    with pytest.raises(WristlibError, match=r"flexion_rad must have shape \(n,\)"):
        figure9(np.zeros((5, 2)), {"a": np.zeros((5, 2))})


@pytest.mark.parametrize(("plane", "match"), [
    ((0, 5), "plane"),  # was an IndexError
    ((0, -1), "plane"),
    ((1, 1), "two different coordinates"),
    ((0, 1, 2), "plane must be a pair"),
    ((0.0, 1.0), "plane"),
    (0, "plane must be a pair"),
])
def test_straight_path_plane_must_be_two_coordinates(plane, match):
    with pytest.raises(WristlibError, match=match):
        straight_path_figure(np.zeros((5, 3)), np.zeros((5, 3)), plane=plane)


def test_straight_path_needs_matching_3d_paths():
    with pytest.raises(WristlibError, match=r"targets must have shape \(n, 3\)"):
        straight_path_figure(np.zeros((5, 2)), np.zeros((5, 2)), plane=(0, 1))
    with pytest.raises(WristlibError, match=r"reached must have shape \(5, 3\)"):
        straight_path_figure(np.zeros((5, 3)), np.zeros((4, 3)))
    with pytest.raises(WristlibError, match=r"start must have shape \(3,\)"):
        straight_path_figure(np.zeros((5, 3)), np.zeros((5, 3)), start=[0, 0])
    fig = straight_path_figure(np.zeros((5, 3)), np.zeros((5, 3)), plane=(2, 0))
    assert fig.axes[0].get_xlabel() == "z (cm)"
