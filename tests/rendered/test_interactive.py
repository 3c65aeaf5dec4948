"""The interactive 3-D figures of the built book: drawn, served offline, and turning when dragged.

Every page with a plotly figure (a ``div.plotly-graph-div``) is opened in headless Chromium
from the loopback server. For each figure: plotly.js came from the build's ``_static`` (no
request leaves the build), the figure drew (its WebGL canvas and SVG are there, and a
screenshot of it is not blank), and a drag across it changes the view — the camera of the
plot's layout moves and the pixels change. Screenshots before and after the drag are kept
under ``_build/screenshots`` as ``interactive__<figure>__{before,after}.png``.
"""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from .conftest import HTML
from .test_pages import open_page

MARKER = "plotly-graph-div"
PAGES = sorted(
    path.relative_to(HTML).as_posix()
    for path in HTML.rglob("*.html")
    if "_static" not in path.parts and MARKER in path.read_text(encoding="utf-8")
)
# The figures the book promises; a page that loses one fails here rather than going unchecked.
EXPECTED = {"book/ellipsoid_fit.html": ["wrist-figure3"],
            "book/ellipsoid_joint.html": ["wrist-figure8"]}

FIGURES = """() => Array.from(document.querySelectorAll('div.plotly-graph-div')).map(gd => ({
  id: gd.id,
  drawn: !!gd._fullLayout,
  canvases: Array.from(gd.querySelectorAll('canvas')).filter(c => c.width > 0 && c.height > 0)
      .length,
  svgs: gd.querySelectorAll('svg.main-svg').length,
  traces: (gd.data || []).length,
}))"""
PLOTLY_SOURCE = """() => Array.from(document.scripts).map(s => s.getAttribute('src') || '')
  .filter(src => src.includes('plotly'))"""
CAMERA = """id => JSON.stringify(document.getElementById(id)._fullLayout.scene.camera.eye)"""


def test_the_promised_figures_are_built():
    for page, ids in EXPECTED.items():
        assert page in PAGES, f"{page} has no interactive figure (pages with one: {PAGES})"
        text = (HTML / page).read_text(encoding="utf-8")
        for figure in ids:
            assert f'id="{figure}"' in text, f"{page} lost the figure {figure}"


def _image(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


@pytest.mark.parametrize("name", PAGES)
def test_interactive_figures_draw_and_turn(browser, book_url, screenshots, name):
    page, outside = open_page(browser, f"{book_url}/{name}")
    try:
        sources = page.evaluate(PLOTLY_SOURCE)
        # plotly.js is deferred and the figures drawn after the page's load event; on a
        # loaded machine with software WebGL that can take a while
        page.wait_for_function(
            "() => window.Plotly !== undefined && Array.from(document.querySelectorAll("
            "'div.plotly-graph-div')).every(gd => gd._fullLayout)", timeout=120000)
        figures = page.evaluate(FIGURES)
        turned = {}
        for figure in figures:
            plot = page.locator(f"#{figure['id']}")
            plot.scroll_into_view_if_needed()
            page.wait_for_timeout(300)
            before = plot.screenshot(path=str(screenshots / f"interactive__{figure['id']}"
                                                              f"__before.png"))
            eye = page.evaluate(CAMERA, figure["id"])
            box = plot.bounding_box()
            x, y = box["x"] + box["width"] * 0.6, box["y"] + box["height"] * 0.55
            page.mouse.move(x, y)
            page.mouse.down()
            page.mouse.move(x + 160, y + 60, steps=12)
            page.mouse.up()
            page.wait_for_timeout(500)
            after = plot.screenshot(path=str(screenshots / f"interactive__{figure['id']}"
                                                             f"__after.png"))
            turned[figure["id"]] = (eye, page.evaluate(CAMERA, figure["id"]),
                                    _image(before), _image(after))
    finally:
        page.close()

    assert not outside, f"{name} asked for resources outside the build: {outside[:5]}"
    assert sources and all(src.startswith("../_static/") or src.startswith("_static/")
                           for src in sources), f"{name} loads plotly.js from {sources}"
    assert figures, f"{name} has no plotly figure although its HTML has one"
    for figure in figures:
        assert figure["drawn"] and figure["traces"] > 0, f"{figure['id']} was not drawn"
        assert figure["canvases"] >= 1 and figure["svgs"] >= 1, (
            f"{figure['id']}: no WebGL canvas or SVG layer ({figure})")
        eye_before, eye_after, before, after = turned[figure["id"]]
        # not blank: a drawn 3-D scene has many colours, not a white box
        colours = len(np.unique(before.reshape(-1, 3), axis=0))
        assert colours > 50, f"{figure['id']} looks blank ({colours} colours)"
        assert eye_after != eye_before, f"dragging {figure['id']} did not move the camera"
        changed = np.mean(np.any(before != after, axis=-1)) if before.shape == after.shape else 1
        assert changed > 0.02, f"dragging {figure['id']} changed only {changed:.1%} of its pixels"
