"""What chapters share to show results: the paper's radii, tables, numbers, differences."""

from __future__ import annotations

import numpy as np
import pytest
from _support.present import (
    PAPER_RADII,
    central_difference,
    difference_jacobian,
    markdown_table,
    number,
    show,
)
from hypothesis import given
from hypothesis import strategies as st

from wristlib.synth import PAPER_RADII_M


def test_paper_radii_are_the_papers_in_metres_and_read_only():
    assert PAPER_RADII.tolist() == [0.110, 0.0773, 0.0614]
    assert tuple(PAPER_RADII) == PAPER_RADII_M
    with pytest.raises(ValueError):
        PAPER_RADII[0] = 1.0


def test_markdown_table_has_a_header_a_delimiter_and_one_line_per_row():
    text = markdown_table(["depth", "radius (cm)"], [["2 mm", "10.98"], ["4 mm", "10.91"]]).data
    assert text.splitlines() == [
        "| depth | radius (cm) |", "|:---|---:|", "| 2 mm | 10.98 |", "| 4 mm | 10.91 |"]


def test_a_pipe_in_a_cell_does_not_split_it():
    assert "| a \\| b |" in markdown_table(["x"], [["a | b"]], align="l").data


@pytest.mark.parametrize(("rows", "align", "message"), [
    ([["1", "2", "3"]], None, "row 0 has 3 cells where the header has 2"),
    ([["1", "2"]], "lrr", "align needs one of 'l' or 'r' per column"),
    ([["1", "2"]], "lc", "align needs one of 'l' or 'r' per column"),
])
def test_a_table_that_would_not_parse_is_refused(rows, align, message):
    with pytest.raises(ValueError, match=message):
        markdown_table(["a", "b"], rows, align=align)


@pytest.mark.parametrize(("value", "unit", "digits", "text"), [
    (1.7507154580209683e-16, "m", 3, "1.75e-16 m"),
    (0.0005509, "", 3, "0.000551"),
    (6, "iterations", 3, "6 iterations"),
    (11.0412, "cm", 4, "11.04 cm"),
    (-2.5e7, "", 2, "-2.5e7"),
])
def test_number_prints_significant_digits_with_the_unit(value, unit, digits, text):
    assert number(value, unit, digits) == text


@given(st.floats(-1e6, 1e6, allow_nan=False), st.integers(1, 8))
def test_number_reads_back_to_its_digits(value, digits):
    assert float(number(value, digits=digits)) == pytest.approx(value, rel=10.0 ** (1 - digits),
                                                                abs=1e-300)


def test_central_difference_of_a_cubic_is_second_order():
    # f''' = 6, so the error is exactly h² f'''/6 = h²: 1e-4 at h = 1e-2, 1e-6 at h = 1e-3.
    # Rounding adds about 8 ε / h ≈ 2e-12 at h = 1e-3, a part in 1e6 of h²; 1e-4 allows it.
    for step in (1e-2, 1e-3):
        derivative = central_difference(lambda x: x**3, 2.0, step)
        assert derivative - 12.0 == pytest.approx(step**2, rel=1e-4)


def test_difference_jacobian_of_a_linear_map_is_its_matrix():
    A = np.arange(6.0).reshape(3, 2)
    J = difference_jacobian(lambda q: q @ A.T, np.array([0.3, -0.7]))
    assert J.shape == (3, 2)
    assert np.allclose(J, A, atol=1e-8)


def test_difference_jacobian_works_on_a_batch_of_points():
    q = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]])
    J = difference_jacobian(lambda q: np.stack([q[..., 0] * q[..., 1], q[..., 0]], -1), q)
    assert J.shape == (3, 2, 2)
    assert np.allclose(J[:, 0, 0], q[:, 1]) and np.allclose(J[:, 1], [[1, 0]] * 3)


def test_show_typesets_after_the_prefix_or_below_it(monkeypatch):
    import IPython.display
    import sympy as sp

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda item: shown.append(item.data))
    x = sp.Symbol("x")
    show(x**2, "y = ")
    show(x**2, "y =", below=True)
    assert shown == ["y = x^{2}", r"\begin{aligned}&y =\\ &x^{2}\end{aligned}"]
