"""Print the single-page HTML build of the book to a PDF with Debian's Chromium.

``python -m _support.pdf _build/singlehtml _build/pdf/wrist-ellipsoid-joint.pdf --page
book/intro.html`` (run with ``book/`` on the path, as ``make pdf`` does; Jupyter Book writes the
single page under the root chapter's name) serves the build on a loopback port, opens it in
headless Chromium with every request outside the build refused, waits until MathJax has typeset
every formula and its fonts have loaded, and prints the page. Jupyter Book's own ``pdfhtml``
builder would download a browser of its own, which the book's machines cannot fetch.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from .browser import CHROMIUM_FLAGS, find_chromium, refuse_outside, serve

# Resolves once MathJax has typeset the page: the number of formulas and of typeset ones.
TYPESET = """async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
    if (MathJax.typesetPromise) { await MathJax.typesetPromise(); }
  }
  await document.fonts.ready;
  return {sources: document.querySelectorAll('div.math, span.math').length,
          typeset: document.querySelectorAll('mjx-container').length};
}"""

# On paper a code line cannot scroll sideways: wrap it instead of cutting it off at the margin.
PRINT_CSS = """@media print {
  pre, .highlight pre, .cell_output pre { white-space: pre-wrap; overflow-wrap: anywhere; }
  figure, img, table, mjx-container { break-inside: avoid; }
}"""


class PdfError(ValueError):
    """The book could not be printed (no build, no Chromium, formulas left untypeset)."""


def chromium_path() -> str:
    found = find_chromium()
    if found is None:
        raise PdfError("no Chromium on this machine: `make chromium` installs Debian's package")
    return found


def print_pdf(build: Path, out: Path, page_path: str = "index.html") -> dict:
    """Print ``build/page_path`` (a single-page HTML build) to ``out``; return what it saw."""
    from playwright.sync_api import sync_playwright

    build, out = Path(build), Path(out)
    if not (build / page_path).is_file():
        raise PdfError(f"no single-page build in {build}: run "
                       "`jupyter-book build . --builder singlehtml` first")
    out.parent.mkdir(parents=True, exist_ok=True)
    # Sphinx links the single page's assets from the build's root (``_static/``, ``_images/``)
    # even when the root chapter sits in a folder (``book/intro.html``): read it from the root.
    single = build / f"{out.stem}.html"
    shutil.copy(build / page_path, single)
    with serve(build) as url, sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport={"width": 1100, "height": 1400})
            outside = refuse_outside(page, url)
            page.goto(f"{url}/{single.name}", wait_until="networkidle", timeout=300_000)
            page.emulate_media(media="print")
            page.add_style_tag(content=PRINT_CSS)
            math = page.evaluate(TYPESET)
            if math["typeset"] < math["sources"]:
                raise PdfError(f"only {math['typeset']} of {math['sources']} formulas typeset")
            page.pdf(path=str(out), format="A4", print_background=True,
                     margin={"top": "18mm", "bottom": "18mm", "left": "16mm", "right": "16mm"})
        finally:
            browser.close()
    if outside:
        raise PdfError(f"the book asked for resources outside the build: {outside[:5]}")
    return math


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", type=Path, help="the single-page HTML build (_build/singlehtml)")
    parser.add_argument("out", type=Path, help="the PDF to write")
    parser.add_argument("--page", default="index.html", help="the page, relative to the build")
    args = parser.parse_args(argv)
    try:
        math = print_pdf(args.build, args.out, args.page)
    except PdfError as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    print(f"{args.out}: {math['typeset']} formulas typeset")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
