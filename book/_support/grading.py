"""A grading report by exercise: which exercises of which notebook pass, not which cell failed.

Two sources, one report::

    cd _build/student && python -m _support.grading run ~/returned/alice/*.ipynb
    python -m _support.grading gradebook _build/assignments  # nbgrader's gradebook, by exercise

``run`` executes each notebook in the current folder, or the one given with ``--in`` (the
student edition's folder, which holds ``data/`` and ``_support/``), keeps going after an
error, and reports every exercise as passed, not done (the self-check raised
``ExerciseNotDone``), wrong (``ExerciseWrong``) or broken (the answer cell or the check raised
something else), with the first line of the message. The exercises are found by the
``wristbook`` metadata of the student edition's cells, else by the ``Exercise 5.2`` headings
or ``{exercise}`` directives before them. It exits with 1 when any exercise does not pass.

``gradebook`` reads the gradebook that ``nbgrader autograde`` filled and prints, for each
student and assignment, the score of each exercise (its self-check cell) with its number.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import nbformat

from _support.numbering import EXERCISE, HEADING, LABEL

PASSED, NOT_DONE, WRONG, BROKEN = "passed", "not done", "wrong", "broken"


class GradingError(ValueError):
    """A notebook or a gradebook cannot be graded (e.g. no self-check cells)."""


@dataclass
class ExerciseResult:
    """The outcome of one exercise of a notebook."""

    number: str
    title: str
    status: str = PASSED
    message: str = ""


def _tags(cell) -> set[str]:
    return set(cell.get("metadata", {}).get("tags", []))


def _error(cell) -> dict | None:
    return next((o for o in cell.get("outputs", []) if o.get("output_type") == "error"), None)


def _first_line(text: str) -> str:
    # IPython colours tracebacks; the message is what the check wrote
    text = re.sub(r"\x1b\[[0-9;]*m", "", text or "").strip()
    return text.splitlines()[0] if text else ""


def _exercise_heading(cell, numbers: dict[str, str]) -> tuple[str, str] | None:
    """(number, title) of the last exercise that a markdown cell opens, if any."""
    found = None
    lines = cell.source.splitlines()
    for i, line in enumerate(lines):
        heading = HEADING.match(line.strip())
        if heading:
            found = (heading["number"], heading["title"].strip())
        directive = EXERCISE.match(line.strip())
        if directive:
            label = next((m["label"] for m in map(LABEL.match, lines[i + 1:i + 6]) if m), "")
            found = (numbers.get(label, label), directive["title"].strip())
    return found


def exercise_results(notebook: nbformat.NotebookNode,
                     numbers: dict[str, str] | None = None) -> list[ExerciseResult]:
    """The result of each exercise of an executed notebook, from its cells' outputs.

    ``numbers`` maps labels to numbers for a chapter that still has ``{exercise}`` directives.
    """
    numbers = numbers or {}
    results: dict[str, ExerciseResult] = {}
    current: ExerciseResult | None = None
    for cell in notebook.cells:
        if cell.cell_type == "markdown":
            opened = _exercise_heading(cell, numbers)
            if opened:
                current = results.setdefault(opened[0], ExerciseResult(*opened))
            continue
        meta = cell.get("metadata", {}).get("wristbook", {})
        if "exercise" in meta:
            current = results.setdefault(meta["exercise"],
                                         ExerciseResult(meta["exercise"], ""))
        if current is None or cell.cell_type != "code":
            continue
        error = _error(cell)
        if error is None or current.status != PASSED:
            continue
        if "check" in _tags(cell) and error["ename"] == "ExerciseNotDone":
            current.status = NOT_DONE
        elif "check" in _tags(cell) and error["ename"] == "ExerciseWrong":
            current.status = WRONG
        else:
            current.status = BROKEN
        current.message = f"{error['ename']}: {_first_line(error['evalue'])}"
    if not results:
        raise GradingError("the notebook has no exercises (no 'Exercise N.M' headings)")
    return list(results.values())


def run_notebook(path: Path, folder: Path, timeout: int = 600) -> list[ExerciseResult]:
    """Execute a returned notebook in ``folder`` and grade it exercise by exercise."""
    from nbclient import NotebookClient

    if not (Path(folder) / "data").is_dir():
        raise GradingError(f"{folder} has no data/ folder: run in the student edition's folder "
                           "(_build/student) or give it with --in")
    notebook = nbformat.read(path, as_version=4)
    NotebookClient(notebook, timeout=timeout, allow_errors=True,
                   resources={"metadata": {"path": str(folder)}}).execute()
    return exercise_results(notebook)


def report(name: str, results: list[ExerciseResult]) -> str:
    """The lines of the report of one notebook."""
    width = max(len(r.title) for r in results)
    lines = [name]
    for r in results:
        line = f"  Exercise {r.number:<6} {r.title:<{width}}  {r.status}"
        lines.append(f"{line}  {r.message}".rstrip())
    passed = sum(r.status == PASSED for r in results)
    lines.append(f"  {passed} of {len(results)} exercises passed")
    return "\n".join(lines)


def gradebook_report(course: Path) -> str:
    """Scores by student, assignment and exercise from the course's ``gradebook.db``."""
    from nbgrader.api import Gradebook

    from _support.assignments import course_exercises

    course = Path(course)
    database = course / "gradebook.db"
    if not database.is_file():
        raise GradingError(f"no gradebook in {course}: run `nbgrader autograde` there first")
    exercises = course_exercises(course)
    lines = []
    with Gradebook(f"sqlite:///{database}") as gradebook:
        for student in sorted(s.id for s in gradebook.students):
            lines.append(student)
            for assignment in gradebook.assignments:
                try:
                    submission = gradebook.find_submission(assignment.name, student)
                except Exception:  # nbgrader's MissingEntry: nothing handed in
                    continue
                lines.append(f"  {assignment.name}: {submission.score:g} of "
                             f"{submission.max_score:g} points")
                for notebook in submission.notebooks:
                    for grade in sorted(notebook.grades, key=lambda g: g.name):
                        label = grade.name.removesuffix("-check")
                        number, title = exercises.get(label, (label, ""))
                        lines.append(f"    Exercise {number:<6} {title}  "
                                     f"{grade.score:g} of {grade.max_score:g}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run returned notebooks and report each exercise")
    run.add_argument("notebooks", type=Path, nargs="+")
    run.add_argument("--in", dest="folder", type=Path, default=Path.cwd(),
                     help="the folder to run them in (default: here), with data/ and _support/")
    book = sub.add_parser("gradebook", help="report nbgrader's gradebook by exercise")
    book.add_argument("course", type=Path, help="the course directory (_build/assignments)")
    args = parser.parse_args(argv)
    try:
        if args.command == "gradebook":
            print(gradebook_report(args.course))
            return 0
        failed = False
        for path in args.notebooks:
            results = run_notebook(path, args.folder)
            failed |= any(r.status != PASSED for r in results)
            print(report(path.name, results))
    except (GradingError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
