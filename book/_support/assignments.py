"""Write the book's chapters as an nbgrader course: one assignment per chapter.

``python -m _support.assignments book _build/assignments`` (run with ``book/`` on the path, as
``make assignments`` does) writes a course directory::

    _build/assignments/
        nbgrader_config.py
        source/<chapter>/<chapter>.ipynb   the nbgrader *source* notebook (the instructor's)
        source/<chapter>/data/             the book's data, which the chapter reads

In each source notebook

- every code cell tagged ``solution`` is an *autograded answer* cell: the student edition's stub
  (``rotation = ...``), then the worked solution between ``### BEGIN SOLUTION`` and
  ``### END SOLUTION``, which ``nbgrader generate_assignment`` removes. The solution's written
  explanation (the markdown between ``{solution-start}`` and ``{solution-end}``) goes into that
  region as comments, so it reaches the instructor and never the student;
- every self-check cell (tag ``check``) is a read-only *autograded test* cell worth
  :func:`points` points, passed exactly when the self-check passes;
- every other cell is read-only, so a student cannot edit the chapter around the answers;
- the markdown is plain Markdown with numbered exercise headings, as in the student edition,
  and the answer and check cells carry their exercise's number (``wristbook`` metadata), from
  which :func:`course_exercises` and the grading report (:mod:`_support.grading`) name the
  exercises of nbgrader's gradebook.

The self-checks live in the book's ``_support`` package (``_support.exercises``); a chapter
that imports a package kept in ``book/`` gets a copy of it beside the notebook, since nbgrader
runs the notebook from the assignment's folder.
"""

from __future__ import annotations

import ast
import shutil
from dataclasses import dataclass
from pathlib import Path

import nbformat

from _support.numbering import EXERCISE, HEADING, exercise_labels
from _support.plain_markdown import PlainMarkdownError, References, plain_notebook
from _support.student import (
    CHECK_TAG,
    DATA_PATH,
    SOLUTION_END,
    SOLUTION_START,
    SOLUTION_TAG,
    StudentEditionError,
    edition_main,
    exercise_metadata,
    stub_source,
    without_cell_ids,
)

SCHEMA_VERSION = 3
COURSE_ID = "wrist-ellipsoid-joint"
BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"

CONFIG = f'''"""nbgrader configuration of the course, written by `make assignments`."""

c = get_config()  # noqa: F821 - nbgrader provides it
c.CourseDirectory.course_id = "{COURSE_ID}"
# The student edition's stub stays above the removed solution, so that an untouched answer
# reaches its self-check and fails there with the check's "not answered yet" message.
c.ClearSolutions.code_stub = {{"python": "# YOUR CODE HERE"}}
# Every chapter runs in well under a minute; a generous limit for a loaded grading machine.
c.Execute.timeout = 600
c.Execute.interrupt_on_timeout = True
'''


class AssignmentError(StudentEditionError):
    """A chapter cannot be written as an nbgrader assignment (e.g. a check outside an exercise)."""


@dataclass(frozen=True)
class Exercise:
    """One exercise of a chapter as the course grades it."""

    label: str
    title: str
    points: int


def points(position: int, count: int) -> int:
    """Points of exercise ``position`` (from 0) of ``count``: warm-up 1, challenge 3, others 2.

    Every chapter orders its exercises from a warm-up to a challenge (CONTRIBUTING.md).
    """
    if position == 0:
        return 1
    return 3 if position == count - 1 else 2


def exercises(notebook: nbformat.NotebookNode) -> list[Exercise]:
    """The exercises of a chapter, in order, with their labels, titles and points."""
    try:
        found = exercise_labels(notebook)
    except ValueError as err:
        raise AssignmentError(str(err)) from None
    return [Exercise(label, title, points(i, len(found))) for i, (label, title) in enumerate(found)]


def _split_markdown(source: str, inside: bool) -> tuple[list[tuple[bool, str]], bool]:
    """Split a markdown cell into (inside a solution?, text) pieces, dropping the gate fences."""
    pieces: list[tuple[bool, list[str]]] = [(inside, [])]
    lines = iter(source.splitlines())
    for line in lines:
        gate = (SOLUTION_END if inside else SOLUTION_START).match(line.strip())
        if gate is None:
            pieces[-1][1].append(line)
            continue
        for rest in lines:  # the directive's options, up to its own closing fence
            if rest.strip() == gate.group(1):
                break
        inside = not inside
        pieces.append((inside, []))
    texts = [(flag, "\n".join(body).strip("\n")) for flag, body in pieces]
    return [(flag, text) for flag, text in texts if text.strip()], inside


def _nbgrader(grade_id: str, *, solution=False, grade=False, points_=None) -> dict:
    meta = {"grade": grade, "grade_id": grade_id, "locked": not solution,
            "schema_version": SCHEMA_VERSION, "solution": solution, "task": False}
    if grade:
        meta["points"] = points_
    return meta


def _as_comments(text: str) -> list[str]:
    return ["# " + line if line.strip() else "#" for line in text.splitlines()]


class _Builder:
    """Walks a chapter's cells once and collects the source notebook's cells."""

    def __init__(self, name: str, marked: list[Exercise], refs: References | None = None):
        self.name, self.cells, self.exercises, self.refs = name, [], iter(marked), refs
        self.current: Exercise | None = None
        self.answer: nbformat.NotebookNode | None = None  # this solution's answer cell
        self.pending: list[str] = []  # solution text met before its answer cell
        self.inside = False

    def locked(self, cell: nbformat.NotebookNode) -> None:
        cell.metadata["nbgrader"] = _nbgrader(f"{self.name}-cell-{len(self.cells)}")
        self.cells.append(cell)

    def markdown(self, cell: nbformat.NotebookNode) -> None:
        pieces, self.inside = _split_markdown(cell.source, self.inside)
        for inside, text in pieces:
            if not inside:
                for line in text.splitlines():
                    if EXERCISE.match(line.strip()):
                        self.current, self.answer = next(self.exercises), None
                new = nbformat.v4.new_markdown_cell(text)
                new.metadata = {k: v for k, v in cell.metadata.items() if k != "nbgrader"}
                self.locked(new)
            elif self.answer is not None:
                end = self.answer.source.rindex(END)
                comments = "\n".join(["#", *_as_comments(text)])
                self.answer.source = f"{self.answer.source[:end]}{comments}\n{END}"
            else:
                self.pending += _as_comments(text) + ["#"]

    def solution(self, cell: nbformat.NotebookNode) -> None:
        if self.current is None:
            raise AssignmentError(f"{self.name}: a solution cell comes before any exercise")
        body = [stub_source(cell.source), BEGIN, *self.pending, cell.source, END]
        self.pending = []
        new = nbformat.v4.new_code_cell("\n".join(body))
        tags = sorted(set(cell.metadata.get("tags", [])) - {SOLUTION_TAG} | {"answer"})
        new.metadata = {"tags": tags, "nbgrader": _nbgrader(
            f"{self.current.label}-answer-{len(self.cells)}", solution=True),
            **exercise_metadata(self.current.label, self.refs)}
        self.answer = new
        self.cells.append(new)

    def check(self, cell: nbformat.NotebookNode) -> None:
        if self.current is None:
            raise AssignmentError(f"{self.name}: a self-check cell comes before any exercise")
        if self.pending:
            raise AssignmentError(f"{self.name}: the solution of {self.current.label} has text "
                                  "but no code cell tagged 'solution' to carry it")
        new = nbformat.v4.new_code_cell(cell.source)
        new.metadata = {"tags": list(cell.metadata.get("tags", [])), "nbgrader": _nbgrader(
            f"{self.current.label}-check", grade=True, points_=self.current.points),
            **exercise_metadata(self.current.label, self.refs)}
        self.cells.append(new)
        self.current = None  # one graded check per exercise


def assignment_notebook(notebook: nbformat.NotebookNode, name: str,
                        refs: References | None = None) -> nbformat.NotebookNode:
    """The nbgrader source notebook of one chapter (a new notebook; the input is not changed).

    With ``refs`` (the book's :class:`References`) the markdown is made plain Markdown and the
    answer and check cells are marked with their exercise's number.
    """
    marked = exercises(notebook)
    builder = _Builder(name, marked, refs)
    for cell in notebook.cells:
        tags = set(cell.get("metadata", {}).get("tags", []))
        if cell.cell_type == "markdown":
            builder.markdown(cell)
        elif cell.cell_type != "code":
            continue
        elif SOLUTION_TAG in tags:
            builder.solution(cell)
        elif builder.inside:
            raise AssignmentError(f"{name}: a code cell inside a solution is not tagged "
                                  f"{SOLUTION_TAG!r}, so its answer would be handed out")
        elif CHECK_TAG in tags:
            builder.check(cell)
        else:
            new = nbformat.v4.new_code_cell(DATA_PATH.sub(r"\1data/", cell.source))
            new.metadata = {k: v for k, v in cell.metadata.items() if k != "nbgrader"}
            builder.locked(new)
    if builder.inside:
        raise AssignmentError(f"{name}: a {{solution-start}} has no {{solution-end}}")
    graded = sum(bool(c.metadata["nbgrader"]["grade"]) for c in builder.cells)
    if graded != len(marked):
        raise AssignmentError(f"{name}: {len(marked)} exercises but {graded} self-check cells; "
                              "each exercise needs exactly one cell tagged 'check'")
    source = nbformat.v4.new_notebook(cells=builder.cells, metadata=dict(notebook.metadata))
    source.nbformat, source.nbformat_minor = notebook.nbformat, notebook.nbformat_minor
    if refs is not None:
        try:
            plain_notebook(source, refs)
        except PlainMarkdownError as err:
            raise AssignmentError(f"{name}: {err}") from None
        for index, cell in enumerate(source.cells):  # the list of references, read-only
            cell.metadata.setdefault("nbgrader", _nbgrader(f"{name}-cell-{index}"))
    return without_cell_ids(source)


def course_exercises(course: Path) -> dict[str, tuple[str, str]]:
    """(number, title) of every exercise of a course directory's source notebooks, by label."""
    found: dict[str, tuple[str, str]] = {}
    for path in sorted((Path(course) / "source").glob("*/*.ipynb")):
        titles: dict[str, str] = {}
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown":
                for heading in filter(None, map(HEADING.match, cell.source.splitlines())):
                    titles[heading["number"]] = heading["title"].strip()
            meta = cell.metadata.get("wristbook", {})
            if "label" in meta:
                found[meta["label"]] = (meta["exercise"], titles.get(meta["exercise"], ""))
    return found


def local_packages(notebook: nbformat.NotebookNode, book: Path) -> list[Path]:
    """Packages and modules kept in ``book/`` that the chapter's code imports."""
    found: list[Path] = []
    for cell in notebook.cells:
        if cell.cell_type != "code":
            continue
        try:
            tree = ast.parse("\n".join(line for line in cell.source.splitlines()
                                       if not line.lstrip().startswith(("%", "!"))))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            names = ([alias.name for alias in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            for top in (name.split(".")[0] for name in names):
                for path in (book / top, book / f"{top}.py"):
                    if top and path.exists() and path not in found:
                        found.append(path)
    return found


def write_course(book: Path, out: Path, data: Path | None = None) -> list[Path]:
    """Write the nbgrader course of every chapter in ``book`` to ``out``; return the notebooks."""
    book, out = Path(book), Path(out)
    chapters = sorted(book.glob("*.ipynb"))
    if not chapters:
        raise AssignmentError(f"no chapter notebooks in {book}")
    data = Path(data) if data is not None else book.parent / "data"
    out.mkdir(parents=True, exist_ok=True)
    (out / "nbgrader_config.py").write_text(CONFIG)
    refs = References.from_book(book)
    written = []
    for path in chapters:
        notebook = nbformat.read(path, as_version=4)
        folder = out / "source" / path.stem
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        target = folder / path.name
        nbformat.write(assignment_notebook(notebook, path.stem, refs), target)
        if data.is_dir():
            shutil.copytree(data, folder / "data")
        for package in local_packages(notebook, book):
            if package.is_dir():
                shutil.copytree(package, folder / package.name,
                                ignore=shutil.ignore_patterns("__pycache__"))
            else:
                shutil.copy(package, folder / package.name)
        written.append(target)
    return written


def main(argv: list[str] | None = None) -> int:
    return edition_main(write_course, __doc__.splitlines()[0],
                        "the course directory (_build/assignments)", argv)


if __name__ == "__main__":
    raise SystemExit(main())
