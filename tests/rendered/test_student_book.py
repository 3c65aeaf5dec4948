"""The student HTML book (`make student`): every chapter's page, with no solution on it.

The page check (``test_pages.py``) runs on this book too, with ``WRISTBOOK_HTML`` pointing to
it (``make rendered``); this file checks what only the student book must hold: no worked
solution, no self-check's confirmation, no teacher's notebook to download, and the exercises
numbered as in the teacher's book.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest
from _support.numbering import book_exercises

from .conftest import REPO
from .test_pages import reader_text

STUDENT = REPO / "_build" / "student" / "html"
CHAPTERS = sorted((REPO / "book").glob("*.ipynb"))


def _solution_lines(path: Path) -> list[str]:
    """Lines of a chapter's worked solutions long enough to be found only there (and not in
    any other cell of the chapter, such as an exercise's setup)."""
    notebook = nbformat.read(path, as_version=4)
    solution, other = set(), set()
    for cell in notebook.cells:
        lines = {line.strip() for line in cell.source.splitlines()}
        (solution if "solution" in cell.metadata.get("tags", []) else other).update(lines)
    return sorted(line for line in solution - other
                  if len(line) > 30 and not line.startswith(("import", "from", "#")))


@pytest.fixture(scope="module")
def student_pages() -> dict[str, str]:
    if not (STUDENT / "index.html").is_file():
        pytest.fail(f"the student book is not built ({STUDENT}); run `make student` first")
    return {path.stem: (STUDENT / "book" / f"{path.stem}.html").read_text()
            for path in CHAPTERS}


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_no_solution_in_the_student_book(student_pages, path):
    html = student_pages[path.stem]
    text = " ".join(reader_text(html).split())
    code = " ".join(re.sub(r"<[^>]+>", "", html).split())
    lines = _solution_lines(path)
    assert lines, f"{path.stem}: no solution code found to look for"
    shown = [line for line in lines if " ".join(line.split()) in code]
    assert not shown, f"{path.stem}: the student book shows solution code: {shown[:3]}"
    assert 'class="solution' not in html and "Solution to" not in text
    assert "tag_check" in html, f"{path.stem}: the self-check cells are missing"
    assert not re.search(r"tag_check.{0,2000}?cell_output", html, re.S), (
        f"{path.stem}: a self-check's output (its confirmation prints the answer) is shown")


def test_no_teacher_notebook_to_download():
    assert not list(STUDENT.rglob("_sources/**/*.ipynb")), "the teacher's chapters are copied"


def test_exercises_numbered_per_chapter(student_pages):
    for exercise in book_exercises(REPO / "book").values():
        chapter = exercise.label.removeprefix("ex-").rsplit("-", 1)[0].replace("-", "_")
        assert f"Exercise {exercise.number}" in student_pages[chapter], exercise
