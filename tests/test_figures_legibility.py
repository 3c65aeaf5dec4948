"""Figures' text in the book's column: legends no smaller than the body's smallest text."""

from __future__ import annotations

import numpy as np
import pytest

from wristlib.figures import joints as fig_joints
from wristlib.figures._style import COLUMN_WIDTH_IN, LEGEND_PT
from wristlib.figures.fitting import bias_figure, residuals_figure
from wristlib.figures.tracking import convergence_figure, figure9

# The body's smallest text in the built book: code and outputs, 0.875 rem = 14 px.
SMALLEST_BODY_PX = 14.0

FIGURES = {
    "figure5": lambda: fig_joints.figure5(),
    "figure6": lambda: fig_joints.figure6(),
    "conventions": lambda: fig_joints.conventions_figure(n=12),
    "residuals": lambda: residuals_figure({"a": np.linspace(-1e-3, 1e-3, 50),
                                           "b": np.linspace(-2e-3, 2e-3, 50)}),
    "bias": lambda: bias_figure([30, 60], [0.1, 0.2], np.ones((2, 2))),
    "figure9": lambda: figure9(np.linspace(-1, 1, 20), {"ellipsoid": np.zeros(20),
                                                       "ball": np.ones(20) * 1e-3}),
    "convergence": lambda: convergence_figure({"plain": [1.0, 0.1], "curved": [1.0, 1e-3]}),
}


def shown_size_px(size_pt: float, width_in: float, dpi: float = 100.0,
                  column_px: float = 688.0) -> float:
    """The height in CSS px of ``size_pt`` text in a figure ``width_in`` wide, in the column.

    The notebooks' inline backend draws at 100 dpi and the book's column is 688 px wide at a
    1280 px window: a figure wider than that is scaled down, its text with it.
    """
    return size_pt * dpi / 72 * min(1.0, column_px / (width_in * dpi))


def legend_texts(fig):
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    return [text for legend in legends for text in legend.get_texts()]


def test_shown_size_scales_a_wide_figure_down():
    assert shown_size_px(10.5, COLUMN_WIDTH_IN) == pytest.approx(10.5 * 100 / 72)
    assert shown_size_px(8, 9.5) == pytest.approx(8 * 100 / 72 * 688 / 950)  # Figure 6 before


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_legends_are_as_large_as_the_body_text_in_the_column(name):
    fig = FIGURES[name]()
    width_in = fig.get_size_inches()[0]
    texts = legend_texts(fig)
    assert texts, f"{name} has no legend to check"
    sizes = {text.get_text(): shown_size_px(text.get_fontsize(), width_in) for text in texts}
    small = {label: round(px, 1) for label, px in sizes.items() if px < SMALLEST_BODY_PX}
    assert not small, f"{name}: legend entries shown under {SMALLEST_BODY_PX} px: {small}"
    assert width_in <= COLUMN_WIDTH_IN, f"{name} is {width_in} in wide: the column scales it down"


def test_legend_size_is_the_styles():
    assert all(t.get_fontsize() == LEGEND_PT for t in legend_texts(fig_joints.figure6()))


@pytest.mark.parametrize(("kwargs", "title"), [({}, "r = 6 cm"), ({"r": 0.05}, "r = 5 cm")])
def test_figure5_title_gives_the_circle_radius_it_draws(kwargs, title):
    fig = fig_joints.figure5(**kwargs)
    assert title in fig.axes[0].get_title()


def test_figure5_refuses_a_radius_that_is_not_a_length():
    with pytest.raises(ValueError, match="r"):
        fig_joints.figure5(r=-0.05)
