"""Tests of wristlib.figures.joints: the arguments of Figures 5–8 and the animation.

That the figures build with their defaults is tested in tests/test_joints.py; here the
arguments a reader can get wrong.
"""

from __future__ import annotations

import numpy as np
import pytest

from wristlib.errors import WristlibError
from wristlib.figures import joints as figures
from wristlib.joints import HingeJoint, SimbodyEllipsoidJoint
from wristlib.synth import PAPER_RADII_M


@pytest.mark.parametrize("n", [2.5, -1, 0, None, "36", True])
def test_circumduction_q_needs_a_positive_integer_count(n):
    with pytest.raises(WristlibError, match="n must be an integer >= 1"):
        figures.circumduction_q(n)


@pytest.mark.parametrize(("flexion_range", "match"), [
    ((-70, 60), "degrees"),  # in degrees: went round the wrist many times, silently
    ((1, 2, 3), "a pair"),
    ((0.1, np.nan), "finite number"),
    (None, "a pair"),
])
def test_circumduction_q_needs_ranges_in_radians(flexion_range, match):
    with pytest.raises(WristlibError, match=match):
        figures.circumduction_q(4, flexion_range)


@pytest.mark.parametrize("n_frames", [2.9, None, "a", 1, 41])
def test_animation_frame_count_is_an_integer_from_2_to_40(n_frames):
    """2.9 was drawn as 2 frames and None gave a TypeError."""
    with pytest.raises(WristlibError, match="n_frames must be an integer from 2 to 40"):
        figures.circumduction_animation(n_frames=n_frames)


def test_animation_needs_a_two_variable_ellipsoid_joint_and_a_positive_interval():
    with pytest.raises(WristlibError, match="got HingeJoint"):
        figures.circumduction_animation(HingeJoint())
    with pytest.raises(WristlibError, match="got SimbodyEllipsoidJoint"):
        figures.circumduction_animation(SimbodyEllipsoidJoint(PAPER_RADII_M))
    with pytest.raises(WristlibError, match="interval_ms"):
        figures.circumduction_animation(interval_ms=-5)


@pytest.mark.parametrize("b", [0, -1.0, np.nan, "1"])
def test_figure6_needs_positive_scale_factors(b):
    """b = 0 ended in a ZeroDivisionError in the title."""
    with pytest.raises(WristlibError, match="b must be a finite number > 0"):
        figures.figure6(b=b)


def test_the_other_figures_check_their_arguments():
    with pytest.raises(WristlibError, match="a must be a finite number > 0"):
        figures.figure5(a=-1)
    with pytest.raises(WristlibError, match="n must be an integer >= 1"):
        figures.figure5(n=-3)
    with pytest.raises(WristlibError, match="theta must be a finite number"):
        figures.figure6(theta="a")
    with pytest.raises(WristlibError, match="theta must be a finite number"):
        figures.figure7(theta="a")
    with pytest.raises(WristlibError, match="radius must be a finite number > 0"):
        figures.figure7(radius=0)
    with pytest.raises(WristlibError, match="n_frames must be an integer >= 1"):
        figures.figure8(n_frames=-2)
    with pytest.raises(WristlibError, match="n must be an integer >= 2"):
        figures.conventions_figure(n=1)


def test_animation_draws_each_frame_once(monkeypatch):
    """Saved frames used to be drawn twice each: savefig lays out (a draw) a figure that has a
    layout engine, even the placeholder "none" leaves, before it draws the frame."""
    from matplotlib.figure import Figure

    draws = []
    draw = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda fig, renderer: draws.append(draw(fig, renderer)))
    animation = figures.circumduction_animation(n_frames=3)
    html = animation.to_jshtml()
    assert html.count("data:image/png;base64") == 3 and len(draws) == 3
