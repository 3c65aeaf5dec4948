"""One exercise numbering everywhere: chapter.exercise (5.2), the chapter's place in ``_toc.yml``.

The chapters are numbered 1, 2, … in the order of the table of contents (the root page, the
introduction, has no number), and the exercises 1, 2, … within each chapter. The same numbers
are used by the HTML book (this module is also a Sphinx extension that renumbers
sphinx-exercise's exercises), the student notebooks, the nbgrader course and the grading report.

Sphinx alone numbers exercises across the whole book unless the table of contents is numbered
(then the headings would be numbered as well), so the extension replaces the numbers that
Sphinx assigns with chapter.exercise after it has assigned them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import nbformat
import yaml

EXERCISE = re.compile(r"^(`{3,}|:{3,})\{exercise\}\s*(?P<title>.*)$")
LABEL = re.compile(r"^:label:\s*(?P<label>\S+)\s*$")
#: An exercise's heading in the student notebooks, ``### Exercise 5.2: Title``.
HEADING = re.compile(r"^#{1,6}\s+Exercise\s+(?P<number>\d+\.\d+)\s*:?\s*(?P<title>.*)$")


class NumberingError(ValueError):
    """The table of contents or a chapter cannot be numbered (e.g. an exercise without a label)."""


@dataclass(frozen=True)
class NumberedExercise:
    """An exercise with its label, its title and its number ("5.2")."""

    label: str
    title: str
    number: str


def chapter_numbers(toc: Path) -> dict[str, int]:
    """Chapter numbers by document name (``book/planar_joints``), in the order of ``toc``.

    Only the top-level chapters are numbered; their sections, if any, share their number.
    """
    try:
        data = yaml.safe_load(Path(toc).read_text())
    except (OSError, yaml.YAMLError) as err:
        raise NumberingError(f"cannot read the table of contents {toc}: {err}") from None
    if not isinstance(data, dict) or "root" not in data:
        raise NumberingError(f"{toc} is not a jb-book table of contents (no 'root')")
    chapters = [entry for part in data.get("parts", []) for entry in part.get("chapters", [])]
    chapters += data.get("chapters", [])
    files = [str(entry["file"]) for entry in chapters if "file" in entry]
    return {Path(name).with_suffix("").as_posix(): i for i, name in enumerate(files, 1)}


def chapter_number(toc: Path, stem: str) -> int:
    """The number of the chapter whose file is named ``stem`` (``planar_joints``)."""
    found = [n for name, n in chapter_numbers(toc).items() if Path(name).name == stem]
    if not found:
        raise NumberingError(f"{stem} is not a chapter of the table of contents {toc}")
    return found[0]


def exercise_labels(notebook: nbformat.NotebookNode) -> list[tuple[str, str]]:
    """(label, title) of each ``{exercise}`` directive of a chapter, in order."""
    found: list[tuple[str, str]] = []
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            continue
        lines = cell.source.splitlines()
        for i, line in enumerate(lines):
            match = EXERCISE.match(line.strip())
            if match is None:
                continue
            labels = [LABEL.match(rest.strip()) for rest in lines[i + 1 : i + 6]]
            label = next((m["label"] for m in labels if m), None)
            if label is None:
                raise NumberingError(f"the exercise {match['title']!r} has no :label:")
            found.append((label, match["title"].strip()))
    return found


def numbered_exercises(notebook: nbformat.NotebookNode, chapter: int) -> list[NumberedExercise]:
    """The exercises of chapter number ``chapter``, numbered ``chapter.1``, ``chapter.2``, …"""
    return [NumberedExercise(label, title, f"{chapter}.{i}")
            for i, (label, title) in enumerate(exercise_labels(notebook), 1)]


def book_exercises(book: Path, toc: Path | None = None) -> dict[str, NumberedExercise]:
    """Every exercise of the book by label, numbered as the HTML book numbers it."""
    book = Path(book)
    toc = Path(toc) if toc is not None else book.parent / "_toc.yml"
    found: dict[str, NumberedExercise] = {}
    for name, number in chapter_numbers(toc).items():
        path = book.parent / f"{name}.ipynb"
        if path.is_file():
            for exercise in numbered_exercises(nbformat.read(path, as_version=4), number):
                found[exercise.label] = exercise
    return found


# --- the Sphinx extension -------------------------------------------------------------------


def _toc_path(app) -> Path:
    path = Path(getattr(app.config, "external_toc_path", "_toc.yml") or "_toc.yml")
    return path if path.is_absolute() else Path(app.srcdir) / path


def renumber_exercises(app, env) -> list[str]:
    """Replace Sphinx's book-wide exercise numbers (15, 16, …) by chapter.exercise (5.1, …)."""
    chapters = chapter_numbers(_toc_path(app))
    changed = []
    for docname, fignumbers in env.toc_fignumbers.items():
        numbers = fignumbers.get("exercise")
        if not numbers or docname not in chapters:
            continue
        ordered = sorted(numbers, key=numbers.get)  # Sphinx numbered them in document order
        new = {ident: (chapters[docname], i) for i, ident in enumerate(ordered, 1)}
        if new != numbers:
            fignumbers["exercise"] = new
            changed.append(docname)
    return changed


def setup(app) -> dict:
    # after Sphinx's own toctree collector (priority 500), which assigns the numbers
    app.connect("env-get-updated", renumber_exercises, priority=900)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
