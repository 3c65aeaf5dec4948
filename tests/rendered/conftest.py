"""Serve the built book on loopback and drive headless Chromium over it."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
HTML = Path(os.environ.get("WRISTBOOK_HTML", REPO / "_build" / "html"))
SCREENSHOTS = REPO / "_build" / "screenshots"
# The book's own machinery (book/_support) is importable here as it is from the chapters.
if str(REPO / "book") not in sys.path:
    sys.path.insert(0, str(REPO / "book"))

from _support.browser import CHROMIUM_FLAGS, find_chromium, serve  # noqa: E402


def chromium_path() -> str:
    return find_chromium() or pytest.fail(
        "no Chromium on this machine: `make chromium` installs Debian's package")


@pytest.fixture(scope="session")
def book_url():
    if not (HTML / "index.html").is_file():
        pytest.fail(f"the book is not built ({HTML}); run `make book` first")
    with serve(HTML) as url:
        yield url


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)
        yield browser
        browser.close()


@pytest.fixture(scope="session")
def screenshots() -> Path:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    return SCREENSHOTS
