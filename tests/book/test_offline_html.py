"""Animations embed as HTML that asks nothing of the network."""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from _support.offline_html import animation_html  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402


def _small_animation() -> FuncAnimation:
    figure, axes = plt.subplots(figsize=(2, 2))
    (line,) = axes.plot([0, 1], [0, 1])
    animation = FuncAnimation(figure, lambda i: line.set_ydata([0, i]), frames=3)
    plt.close(figure)
    return animation


def test_player_has_no_remote_assets_and_keeps_its_buttons():
    raw = _small_animation().to_jshtml()
    assert "https://" in raw, "matplotlib's player no longer links a CDN: simplify animation_html"
    html = animation_html(_small_animation())
    assert not re.search(r"(src|href)=\"https?://", html)
    assert "fa fa-" not in html
    assert html.count("<button") == raw.count("<button")
    assert "\u25b6" in html and "\u275a" in html
    assert html.count("data:image/png;base64") == 3
