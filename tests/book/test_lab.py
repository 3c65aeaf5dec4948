"""A chapter in JupyterLab, as a class meets it: MyST rendered by jupyterlab-myst.

The test starts its own JupyterLab on a loopback port (a token, no browser, its own settings,
runtime and workspace folders), opens the first chapter and the same chapter of the student
edition in Debian's Chromium, and checks that every exercise renders, as an exercise block in
the teacher's chapter and as its numbered heading ("Exercise 1.2: …", plain Markdown) in the
student edition, with typeset math, and that no raw MyST (a ```` ```{exercise} ```` fence,
``$$``, a role) is left in the rendered markdown. A screenshot of each is kept under
``_build/screenshots``.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import nbformat
import pytest
from _support.assignments import exercises
from _support.browser import CHROMIUM_FLAGS, find_chromium
from _support.numbering import book_exercises
from _support.student import write_student_edition

REPO = Path(__file__).resolve().parents[2]
SCREENSHOTS = REPO / "_build" / "screenshots"
CHAPTER = "rigid_motions"
# Every cell rendered, not only those in view (JupyterLab 4 renders lazily by default), and no
# news or update checks, which would go to the network.
SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {
        "fetchNews": "false", "checkForUpdates": False},
}

pytestmark = pytest.mark.classroom

# What the notebook shows, once jupyterlab-myst has rendered it. The text is taken without
# formulas and code, where TeX and backticks belong.
RENDERED = """(labels) => {
  const cells = Array.from(document.querySelectorAll('.jp-MarkdownCell'));
  const rendered = cells.filter(c => c.querySelector('.jp-RenderedMarkdown, .myst'));
  const texts = rendered.map(c => {
    const copy = c.querySelector('.jp-RenderedMarkdown, .myst').cloneNode(true);
    copy.querySelectorAll('.katex, code, pre').forEach(el => el.remove());
    return copy.innerText;
  });
  const headings = Array.from(document.querySelectorAll('.jp-MarkdownCell h3'));
  const blocks = labels.map(label => {
    if (label.startsWith('Exercise ')) {  // the student edition: a heading, then the task
      const h = headings.find(h => h.innerText.trim().startsWith(label + ':'));
      const cell = h && h.closest('.jp-MarkdownCell');
      return h && {title: h.innerText.trim(), math: cell.querySelectorAll('.katex').length};
    }
    const aside = document.querySelector(`aside.myst-exercise[id="${label}"]`);
    return aside && {
      title: aside.querySelector('.myst-exercise-title')?.innerText || '',
      math: aside.querySelectorAll('.katex').length};
  });
  return {cells: cells.length, rendered: rendered.length, texts, blocks,
          inline: document.querySelectorAll('.jp-MarkdownCell .katex').length,
          display: document.querySelectorAll('.jp-MarkdownCell .katex-display').length,
          errors: Array.from(document.querySelectorAll('.katex-error')).map(e => e.title),
          // a gated solution: a folded block "Start of Solution to Exercise N"
          solutions: Array.from(document.querySelectorAll('details.myst-exercise'))
              .filter(d => d.textContent.includes('Solution to')).length};
}"""
RAW = ("```", ":::", "{exercise}", "{solution", "{eq}", "{ref}", "$$", "\\frac", "\\begin{")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _answers(url: str, timeout: float) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=timeout) as response:
            return response.status == 200
    except OSError:
        return False


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """JupyterLab serving the chapter (``teacher/``) and its student edition (``student/``)."""
    root = tmp_path_factory.mktemp("lab")
    (root / "teacher").mkdir()
    shutil.copy(REPO / "book" / f"{CHAPTER}.ipynb", root / "teacher")
    write_student_edition(REPO / "book", root / "student")
    home = tmp_path_factory.mktemp("jupyter")
    for name, value in SETTINGS.items():
        path = home / "settings" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value))
    env = {**os.environ,
           "JUPYTER_CONFIG_DIR": str(home / "config"),
           "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
           "JUPYTERLAB_SETTINGS_DIR": str(home / "settings"),
           "JUPYTERLAB_WORKSPACES_DIR": str(home / "workspaces")}
    port, token = _free_port(), secrets.token_hex(16)
    command = [sys.executable, "-m", "jupyterlab", "--no-browser", "--ip=127.0.0.1",
               f"--port={port}", f"--IdentityProvider.token={token}",
               f"--ServerApp.root_dir={root}", "--ServerApp.port_retries=0",
               "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    if os.geteuid() == 0:
        command.append("--allow-root")
    log = (home / "lab.log").open("w")
    server = subprocess.Popen(command, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 180
        while not _answers(f"{url}/api/status?token={token}", timeout=5):
            if server.poll() is not None or time.monotonic() > deadline:
                pytest.fail("JupyterLab did not start:\n" + (home / "lab.log").read_text()[-3000:])
            time.sleep(1)
        yield url, token
    finally:
        server.terminate()
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        log.close()


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    chromium = find_chromium() or pytest.fail(
        "no Chromium on this machine: `make chromium` installs Debian's package")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=CHROMIUM_FLAGS)
        yield browser
        browser.close()


@pytest.mark.parametrize("edition", ["teacher", "student"])
def test_chapter_renders_as_myst_in_jupyterlab(lab, browser, edition):
    url, token = lab
    labels = [e.label for e in exercises(nbformat.read(REPO / "book" / f"{CHAPTER}.ipynb", 4))]
    if edition == "student":
        numbers = book_exercises(REPO / "book")
        labels = [f"Exercise {numbers[label].number}" for label in labels]
        last = f'.jp-MarkdownCell h3:has-text("{labels[-1]}:")'
        first = f'.jp-MarkdownCell h3:has-text("{labels[0]}:")'
    else:
        last = f'aside.myst-exercise[id="{labels[-1]}"]'
        first = f'aside.myst-exercise[id="{labels[0]}"]'
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    try:
        page.goto(f"{url}/lab/tree/{edition}/{CHAPTER}.ipynb?token={token}&reset")
        page.wait_for_selector(last, timeout=120_000)
        page.wait_for_timeout(1000)  # the last cells' math
        state = page.evaluate(RENDERED, labels)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.locator(first).scroll_into_view_if_needed()
        page.screenshot(path=str(SCREENSHOTS / f"lab-{edition}-{CHAPTER}.png"))
    finally:
        page.close()

    assert state["rendered"] == state["cells"] > 10, (
        f"{edition}: {state['rendered']} of {state['cells']} markdown cells rendered")
    for label, block in zip(labels, state["blocks"], strict=True):
        assert block, f"{edition}: exercise {label} is not rendered as an exercise or heading"
        assert block["title"].startswith("Exercise"), f"{edition}: {label} titled {block}"
    assert any(block["math"] for block in state["blocks"]), "no typeset math in any exercise"
    assert state["inline"] > 50 and state["display"] > 5, (
        f"{edition}: only {state['inline']} typeset formulas, {state['display']} displayed")
    assert not state["errors"], f"{edition}: KaTeX could not typeset {state['errors'][:3]}"
    raw = sorted({token for text in state["texts"] for token in RAW if token in text})
    assert not raw, f"{edition}: raw MyST left in the rendered chapter: {raw}"
    if edition == "student":
        assert state["solutions"] == 0, "the student edition shows a solution block"
    else:
        assert state["solutions"] == len(labels), "each worked solution shows as a block"
