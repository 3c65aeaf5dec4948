"""Every built page, as a reader's browser shows it, offline.

Each page is opened in headless Chromium from a loopback server: every formula must be typeset
by MathJax (no raw ``$$``, ``\\tag`` or ``\\begin`` left in the visible text), every image must
load, no table may be wider than the page, no code block, output or displayed equation may be
wider than its column (a reader at 1280 px would find it cut off), and no request may leave the
build. A full-page screenshot of each page is kept under ``_build/screenshots``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from _support.browser import refuse_outside

from .conftest import HTML

PAGES = sorted(
    path.relative_to(HTML).as_posix()
    for path in HTML.rglob("*.html")
    if path.name not in {"genindex.html", "search.html"} and "_static" not in path.parts
)
RAW_TEX = re.compile(r"\$\$|\\tag\{|\\begin\{|\\end\{|\\frac\{|\\mathbf\{")
# A Markdown table that did not parse (a row with another number of cells than its header, or
# displayed Markdown parsed without tables) shows as text with its delimiter row, whose
# hyphens the typography may have turned into en or em dashes.
RAW_TABLE = re.compile(r"\|\s*:?(?:-{3,}|[—–]+-?):?\s*\|")

# The visible text of the page, without code and without what MathJax rendered.
VISIBLE_TEXT = """() => {
  const body = document.body.cloneNode(true);
  body.querySelectorAll('mjx-container, script, style, pre, code, .MathJax_Preview')
      .forEach(el => el.remove());
  return body.innerText;
}"""

MATH_STATE = """async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  const sources = document.querySelectorAll('div.math, span.math').length;
  const typeset = document.querySelectorAll('mjx-container').length;
  const errors = Array.from(document.querySelectorAll('mjx-merror, [data-mjx-error]'))
      .map(el => el.getAttribute('data-mjx-error') || el.textContent).slice(0, 5);
  return {sources, typeset, errors, mathjax: !!window.MathJax};
}"""

# Search fields a reader can see (the header's; the sidebar's copy sat under the header).
VISIBLE_SEARCH_BOXES = """() => Array.from(
    document.querySelectorAll('.search-button-field, form.bd-search'))
  .filter(el => el.getClientRects().length > 0 && getComputedStyle(el).visibility !== 'hidden')
  .length"""

UNFOLDED_SOLUTIONS = """() => document.querySelectorAll('.solution:not(.dropdown)').length"""

BROKEN_IMAGES = """() => Array.from(document.images)
  .filter(img => !(img.complete && img.naturalWidth > 0))
  .map(img => img.getAttribute('src'))"""


# Tables that a reader would have to scroll sideways to read: wider than the text column.
OVERFLOWING_TABLES = """() => Array.from(document.querySelectorAll('article table'))
  .filter(table => table.scrollWidth > table.closest('article').clientWidth + 1)
  .map(table => (table.querySelector('th, td') || table).innerText.slice(0, 40))"""


# Code blocks, outputs and displayed equations a reader would find cut off at the right: wider
# than their own box (the theme lets them scroll, with no sign that they do) or reaching past the
# text column. Folded parts (solutions, hidden inputs) are unfolded first, as a reader would.
OVERFLOWING_BLOCKS = """() => {
  document.querySelectorAll('details').forEach(d => { d.open = true; });
  document.querySelectorAll('.toggle-hidden').forEach(el => el.classList.remove('toggle-hidden'));
  const article = document.querySelector('article.bd-article') || document.querySelector('main');
  const column = article.getBoundingClientRect().right;
  const selector = 'div.highlight pre, .cell_output pre, .output pre, div.math, '
      + 'mjx-container[display="true"]';
  const blocks = Array.from(article.querySelectorAll(selector));
  const described = el => {
    const kind = el.matches('div.math, mjx-container') ? 'equation'
        : el.closest('.cell_output, .output') ? 'output' : 'code';
    const id = (el.closest('[id]') || {}).id || '';
    const text = (el.matches('mjx-container') ? el.closest('div.math') || el : el)
        .textContent.replace(/\\s+/g, ' ').trim().slice(0, 60);
    return `${kind} #${id}: ${text}`;
  };
  return blocks
    .filter(el => el.getClientRects().length > 0)
    .filter(el => el.scrollWidth > el.clientWidth + 1
                  || el.getBoundingClientRect().right > column + 1)
    .map(el => {
      const width = Math.max(el.scrollWidth, el.getBoundingClientRect().width);
      return `${described(el)} (${Math.round(width)} px)`;
    });
}"""


def open_page(browser, url: str):
    """A new page whose requests are watched: anything not on the loopback server is refused."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    outside = refuse_outside(page, url)
    page.goto(url, wait_until="networkidle")
    return page, outside


def test_pages_were_found():
    assert "book/intro.html" in PAGES, f"no intro among the built pages: {PAGES}"


@pytest.mark.parametrize("name", PAGES)
def test_page_renders_offline(browser, book_url, screenshots, name):
    page, outside = open_page(browser, f"{book_url}/{name}")
    try:
        math = page.evaluate(MATH_STATE)
        page.wait_for_timeout(200)
        stem = Path(name).with_suffix("").as_posix().replace("/", "__")
        screenshot = screenshots / f"{stem}.png"
        # A full-page picture of the longest pages (the errata: some 34 000 px) takes longer
        # than Playwright's 30 s default on a busy machine; it is a picture, not a check.
        page.screenshot(path=str(screenshot), full_page=True, timeout=120_000)
        text = page.evaluate(VISIBLE_TEXT)
        broken = page.evaluate(BROKEN_IMAGES)
        unfolded = page.evaluate(UNFOLDED_SOLUTIONS)
        search_boxes = page.evaluate(VISIBLE_SEARCH_BOXES)
        overflowing = page.evaluate(OVERFLOWING_TABLES)
        cut_off = page.evaluate(OVERFLOWING_BLOCKS)
    finally:
        page.close()

    assert not outside, f"{name} asked for resources outside the build: {outside[:5]}"
    if math["sources"]:
        assert math["mathjax"], f"{name} has formulas but MathJax did not load"
        assert math["typeset"] >= math["sources"], (
            f"{name}: {math['sources']} formulas but only {math['typeset']} typeset")
    assert not math["errors"], f"{name}: MathJax reported errors: {math['errors']}"
    raw = sorted(set(RAW_TEX.findall(text)))
    assert not raw, f"{name} shows raw TeX in its text: {raw}"
    assert not RAW_TABLE.search(text), f"{name} shows a Markdown table as text"
    # A figure returned without the inline backend shows as its repr instead of a picture.
    unrendered = re.findall(r"<Figure size [^>]*>", text)
    assert not unrendered, f"{name} shows figures as text: {unrendered[:3]}"
    assert not broken, f"{name} has images that do not load: {broken}"
    assert unfolded == 0, f"{name} shows {unfolded} solutions unfolded (use :class: dropdown)"
    assert not overflowing, f"{name} has tables wider than the page: {overflowing}"
    assert search_boxes == 1, f"{name} shows {search_boxes} search boxes, not one"
    assert not cut_off, (
        f"{name}: {len(cut_off)} code blocks, outputs or equations are wider than the column "
        "at 1280 px:\n" + "\n".join(cut_off))


def test_search_works_offline(browser, book_url):
    page, outside = open_page(browser, f"{book_url}/search.html?q=ellipsoid")
    try:
        page.wait_for_selector("#search-results ul.search li", timeout=15000)
        hits = page.locator("#search-results ul.search li").count()
    finally:
        page.close()
    assert not outside, f"search asked for resources outside the build: {outside[:5]}"
    assert hits > 0, "searching the book for 'ellipsoid' found nothing"


# What NumPy 2 prints for its scalars inside containers and f-strings' !r: a reader should see
# plain values (`2400`, `'closest'`), so a chapter prints them with int(), float() or str().
NUMPY_REPR = re.compile(
    r"\bnp\.(?:float|int|uint|complex)\d+\(|\bnp\.(?:str_|bytes_|bool_|void)\(|\bnp\.(?:True|False)_\b")


def reader_text(html: str) -> str:
    """The text of a built page that a reader sees, without the code cells' source."""
    from bs4 import BeautifulSoup

    soup = BeautifulSoup(html, "html.parser")
    for element in soup.select(".cell_input, script, style, code.literal"):
        element.decompose()
    return soup.get_text(" ")


def test_no_numpy_reprs():
    offending = {}
    for name in PAGES:
        found = sorted(set(NUMPY_REPR.findall(reader_text((HTML / name).read_text()))))
        if found:
            offending[name] = found
    assert PAGES and not offending, f"pages show NumPy reprs instead of plain values: {offending}"
