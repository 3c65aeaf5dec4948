"""Headless Chromium over a loopback server: what the PDF edition and the page checks share.

The book is read offline, so every page is opened with every request outside the server
refused and recorded (:func:`refuse_outside`). Chromium is Debian's (``make chromium``); a
browser that a test tool would download cannot be fetched on the book's machines.
"""

from __future__ import annotations

import functools
import http.server
import shutil
import threading
from contextlib import contextmanager
from pathlib import Path
from urllib.parse import urlparse

# Without the background-networking flags Chromium keeps calling out, and a closed network
# refuses it many times a second.
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def find_chromium() -> str | None:
    """The path of Debian's Chromium (or another installed Chrome), or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


@contextmanager
def serve(folder: Path):
    """Serve ``folder`` on a free loopback port; yield its URL."""
    handler = functools.partial(_QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()


def refuse_outside(page, url: str) -> list[str]:
    """Let ``page`` load only from ``url``'s host (and data, blob, about URLs).

    Returns the list into which every refused request's URL is appended as the page loads.
    """
    outside: list[str] = []
    host = urlparse(url).netloc

    def route(route, request):
        target = urlparse(request.url)
        if target.scheme in {"data", "blob", "about"} or target.netloc == host:
            route.continue_()
        else:
            outside.append(request.url)
            route.abort()

    page.route("**/*", route)
    return outside
