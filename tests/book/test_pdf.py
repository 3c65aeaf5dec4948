"""The PDF edition (`make pdf`): the whole book, typeset, with its figures.

Read with poppler's `pdfinfo`, `pdftotext` and `pdfimages` (`make poppler` installs them).
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import nbformat
import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
PDF = REPO / "_build" / "pdf" / "wrist-ellipsoid-joint.pdf"
SINGLE = REPO / "_build" / "singlehtml" / "book" / "intro.html"
# 386 pages when measured (A4, 18 mm margins): eleven chapters executed, with their worked
# solutions, code at 79 columns. A chapter is 15-50 pages, so a missing one falls out of the
# range below, and a print stylesheet that lost its margins would push the count past it.
PAGES = range(330, 450)

pytestmark = pytest.mark.classroom


def _poppler(tool: str, *args: str) -> str:
    if shutil.which(tool) is None:
        pytest.fail(f"no {tool}: `make poppler` installs Debian's poppler-utils")
    return subprocess.run([tool, *args], capture_output=True, text=True, check=True).stdout


@pytest.fixture(scope="module")
def pdf() -> Path:
    if not PDF.is_file():
        pytest.fail(f"no PDF at {PDF}: run `make pdf` first")
    return PDF


@pytest.fixture(scope="module")
def text(pdf) -> str:
    return _poppler("pdftotext", str(pdf), "-")


def _titles() -> list[str]:
    """The first heading of every page of the table of contents."""
    toc = yaml.safe_load((REPO / "_toc.yml").read_text())
    files = [toc["root"]] + [ch["file"] for part in toc["parts"] for ch in part["chapters"]]
    titles = []
    for name in files:
        path = next(REPO.glob(f"{name}.*"))
        if path.suffix == ".ipynb":
            cells = nbformat.read(path, as_version=4).cells
            source = next(c.source for c in cells if c.cell_type == "markdown")
        else:
            source = path.read_text()
        heading = next(line for line in source.splitlines() if line.startswith("# "))
        titles.append(heading[2:].strip())
    return titles


def test_page_count(pdf):
    info = _poppler("pdfinfo", str(pdf))
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.M)[1])
    assert pages in PAGES, f"the PDF has {pages} pages, expected {PAGES.start}-{PAGES.stop - 1}"


def test_every_paper_equation_is_numbered(text):
    # A display's number is printed at the right of the formula, on its own line of the text.
    numbers = set(re.findall(r"^\((\d+)\*?\)$", text, re.M))
    missing = [n for n in range(1, 30) if str(n) not in numbers]
    assert not missing, f"equations without their paper number in the PDF: {missing}"


def _plain(text: str) -> str:
    """Runs of white space as one space; Sphinx's typographic quotes as the typed ones."""
    text = text.translate(str.maketrans({"\u2018": "'", "\u2019": "'", "\u201c": '"',
                                         "\u201d": '"'}))
    return re.sub(r"\s+", " ", text)


def test_every_chapter_title_is_there(text):
    flat = _plain(text)
    missing = [title for title in _titles() if _plain(title) not in flat]
    assert not missing, f"chapters missing from the PDF: {missing}"


def test_no_raw_tex(text):
    raw = sorted(set(re.findall(r"\$\$|\\frac|\\begin\{|\\tag\{|\\mathbf\{", text)))
    assert not raw, f"the PDF shows raw TeX: {raw}"


def test_every_figure_is_printed(pdf):
    """Each image of the single-page build is in the PDF at its own pixel size."""
    from PIL import Image

    if not SINGLE.is_file():
        pytest.fail(f"no single-page build at {SINGLE}: run `make pdf`")
    sources = sorted(set(re.findall(r'<img[^>]*\ssrc="([^"]+)"', SINGLE.read_text())))
    assert len(sources) >= 20, f"only {len(sources)} images in the single-page build"
    rows = _poppler("pdfimages", "-list", str(pdf)).splitlines()[2:]
    printed = {(int(row.split()[3]), int(row.split()[4])) for row in rows}
    missing = [src for src in sources
               if Image.open(SINGLE.parent.parent / src).size not in printed]
    assert not missing, f"{len(missing)} of {len(sources)} figures are not in the PDF: {missing}"
