"""The nbgrader course: source notebooks marked for nbgrader, and nbgrader's own round trip.

The fast tests check the marking of every chapter. The ``classroom`` tests run nbgrader's own
commands in a temporary course: ``generate_assignment``, then ``autograde`` of two submissions
per chapter, one with the book's worked solutions and one the untouched release, and read the
scores from nbgrader's gradebook.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from _support.assignments import (
    BEGIN,
    END,
    AssignmentError,
    assignment_notebook,
    exercises,
    points,
    write_course,
)
from _support.grading import gradebook_report
from _support.numbering import book_exercises

REPO = Path(__file__).resolve().parents[2]
CHAPTERS = sorted((REPO / "book").glob("*.ipynb"))
BIN = Path(sys.executable).parent


def _chapter(name: str) -> nbformat.NotebookNode:
    return nbformat.read(REPO / "book" / f"{name}.ipynb", as_version=4)


def _toy() -> nbformat.NotebookNode:
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [
        nbformat.v4.new_markdown_cell("# A chapter"),
        nbformat.v4.new_code_cell("x = open('../data/x.csv')"),
        nbformat.v4.new_markdown_cell("```{exercise} Square\n:label: ex-a-1\n\nSquare 3.\n```\n"
                                      "```{solution-start} ex-a-1\n:class: dropdown\n```\n"
                                      "Before the code."),
        nbformat.v4.new_code_cell("square = 3 ** 2", metadata={"tags": ["solution"]}),
        nbformat.v4.new_markdown_cell("The square of 3 is nine.\n```{solution-end}\n```\nAfter."),
        nbformat.v4.new_code_cell("check(square)", metadata={"tags": ["check"]}),
        nbformat.v4.new_markdown_cell("```{exercise} Cube\n:label: ex-a-2\n\nCube 3.\n```"),
        nbformat.v4.new_code_cell("cube = 27", metadata={"tags": ["solution"]}),
        nbformat.v4.new_code_cell("check(cube)", metadata={"tags": ["check"]}),
    ]
    return notebook


def test_points_rise_from_warm_up_to_challenge():
    assert [points(i, 4) for i in range(4)] == [1, 2, 2, 3]
    assert [points(i, 3) for i in range(3)] == [1, 2, 3]


def test_toy_chapter_is_marked_for_nbgrader():
    source = assignment_notebook(_toy(), "toy")
    meta = [cell.metadata["nbgrader"] for cell in source.cells]
    answers = [c for c, m in zip(source.cells, meta, strict=True) if m["solution"]]
    checks = [(c, m) for c, m in zip(source.cells, meta, strict=True) if m["grade"]]
    assert len(answers) == 2 and len(checks) == 2
    assert [m["points"] for _, m in checks] == [1, 3]
    assert [m["grade_id"] for _, m in checks] == ["ex-a-1-check", "ex-a-2-check"]
    assert all(m["locked"] for _, m in checks)
    assert all(m["locked"] for m in meta if not m["solution"]), "everything else is read-only"
    assert len({m["grade_id"] for m in meta}) == len(meta), "grade ids are unique"
    first = answers[0].source
    # The stub first, then the worked solution with its text as comments, inside the region.
    assert first.index("square = ...") < first.index(BEGIN) < first.index("square = 3 ** 2")
    assert first.index("# Before the code.") < first.index("square = 3 ** 2")
    assert first.index("# The square of 3 is nine.") < first.index(END)
    text = "\n".join(c.source for c in source.cells if c.cell_type == "markdown")
    assert "nine" not in text and "Before the code" not in text and "solution-" not in text
    assert "After." in text and "Square 3." in text
    assert "open('data/x.csv')" in "\n".join(c.source for c in source.cells)


def test_a_check_without_an_exercise_is_refused():
    notebook = _toy()
    notebook.cells.insert(1, nbformat.v4.new_code_cell("check()", metadata={"tags": ["check"]}))
    with pytest.raises(AssignmentError, match="before any exercise"):
        assignment_notebook(notebook, "toy")


def test_an_exercise_without_a_check_is_refused():
    notebook = _toy()
    del notebook.cells[-1]
    with pytest.raises(AssignmentError, match="2 exercises but 1 self-check"):
        assignment_notebook(notebook, "toy")


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_chapter_becomes_a_source_notebook(path):
    chapter = nbformat.read(path, as_version=4)
    source = assignment_notebook(chapter, path.stem)
    meta = [cell.metadata["nbgrader"] for cell in source.cells]
    graded = [m for m in meta if m["grade"]]
    marked = exercises(chapter)
    assert len(graded) == len(marked) >= 3
    assert [m["points"] for m in graded] == [e.points for e in marked]
    solutions = sum("solution" in c.metadata.get("tags", []) for c in chapter.cells)
    assert sum(m["solution"] for m in meta) == solutions
    for cell, m in zip(source.cells, meta, strict=True):
        if m["solution"]:
            assert cell.source.count(BEGIN) == cell.source.count(END) == 1
        else:
            assert m["locked"] and BEGIN not in cell.source
    # The worked solutions' text reaches no read-only cell: it is what nbgrader removes.
    shown = "\n".join(c.source for c, m in zip(source.cells, meta, strict=True)
                      if not m["solution"])
    assert "{solution-start}" not in shown and "{solution-end}" not in shown


def test_course_directory(tmp_path):
    written = write_course(REPO / "book", tmp_path)
    assert (tmp_path / "nbgrader_config.py").is_file()
    assert [p.parent.name for p in written] == [p.stem for p in CHAPTERS]
    for path in written:
        assert (path.parent / "data" / "wrist_capture.csv").is_file(), "the data is beside it"


def test_instructors_page_lists_the_points():
    """The instructors' page's table of points is the one the course grades with."""
    page = (REPO / "book" / "instructors.md").read_text()
    for path in CHAPTERS:
        for exercise in exercises(nbformat.read(path, as_version=4)):
            row = re.search(rf"<{re.escape(exercise.label)}>`\s*\|\s*(\d+)\s*\|", page)
            assert row, f"the instructors' page has no points row for {exercise.label}"
            assert int(row[1]) == exercise.points, (
                f"{exercise.label}: the page says {row[1]} points, the course gives "
                f"{exercise.points}")


# --- nbgrader's own round trip -------------------------------------------------------------


def _nbgrader(course: Path, *args: str) -> subprocess.CompletedProcess:
    # nbgrader upgrades its gradebook with the `alembic` command: the venv's bin on the PATH.
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}
    result = subprocess.run([str(BIN / "nbgrader"), *args], cwd=course, env=env,
                            capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, f"nbgrader {' '.join(args)} failed:\n{result.stderr[-4000:]}"
    return result


def _worked(release: nbformat.NotebookNode, source: nbformat.NotebookNode):
    """The release with every answer cell filled in with the book's worked solution."""
    solutions = {c.metadata["nbgrader"]["grade_id"]: c.source for c in source.cells
                 if c.metadata.get("nbgrader", {}).get("solution")}
    filled = 0
    for cell in release.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if grade_id in solutions:
            lines = solutions[grade_id].splitlines()
            cell.source = "\n".join(line for line in lines if line not in (BEGIN, END))
            filled += 1
    assert filled == len(solutions), "every answer cell of the release was found"
    return release


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> Path:
    course = tmp_path_factory.mktemp("course")
    write_course(REPO / "book", course)
    return course


@pytest.mark.classroom
@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_nbgrader_round_trip(course, path):
    from nbgrader.api import Gradebook

    name = path.stem
    _nbgrader(course, "generate_assignment", name)
    release = course / "release" / name
    released = nbformat.read(release / f"{name}.ipynb", as_version=4)
    released_text = "\n".join(c.source for c in released.cells)
    assert BEGIN not in released_text and "# YOUR CODE HERE" in released_text

    source = nbformat.read(course / "source" / name / f"{name}.ipynb", as_version=4)
    for student, notebook in (("worked", _worked(released, source)),
                              ("untouched", nbformat.read(release / f"{name}.ipynb", 4))):
        folder = course / "submitted" / student / name
        shutil.copytree(release, folder)
        nbformat.write(notebook, folder / f"{name}.ipynb")
    _nbgrader(course, "autograde", name)

    marked = exercises(_chapter(name))
    total = sum(e.points for e in marked)
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        worked = gradebook.find_submission(name, "worked")
        untouched = gradebook.find_submission(name, "untouched")
        scores = {g.name: g.score for g in gradebook.find_submission_notebook(
            name, name, "untouched").grades}
        assert worked.max_score == untouched.max_score == total
        lost = {g.name: g.score for g in gradebook.find_submission_notebook(
            name, name, "worked").grades if g.score < g.max_score}
        assert worked.score == total, f"{name}: the worked solutions lose points at {lost}"
        assert untouched.score == 0, f"{name}: the untouched release scores {scores}"
    # the report by exercise: each exercise by its number and title, with its score
    numbers = book_exercises(REPO / "book")
    text = gradebook_report(course)
    untouched_part, worked_part = text.split("\nworked\n")  # students in alphabetical order
    for exercise in marked:
        number = numbers[exercise.label].number
        line = f"    Exercise {number:<6} {exercise.title}  {{}} of {exercise.points}"
        assert line.format(exercise.points) in worked_part, f"{name}: {line!r} not in:\n{text}"
        assert line.format(0) in untouched_part, f"{name}: {line!r} not in:\n{text}"
    graded = nbformat.read(course / "autograded" / "untouched" / name / f"{name}.ipynb", 4)
    errors = [o for c in graded.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert errors and {o.ename for o in errors} == {"ExerciseNotDone"}, (
        f"{name}: the untouched release should fail only at its checks, with ExerciseNotDone: "
        f"{sorted({o.ename for o in errors})}")


# --- the instructors' page: numbers, class time, schedules ---------------------------------

PAGE = REPO / "book" / "instructors.md"
ROW = re.compile(r"^\| \[(?P<title>[^\]]+)\]\((?P<file>[\w.]+\.ipynb)\) \| [^|]* \| "
                 r"(?P<minutes>\d+) min \|", re.M)
SCHEDULE_ROW = re.compile(r"^\| (?P<week>\d+) \| (?P<session>\d+) \| \[[^\]]+\]"
                          r"\((?P<file>[\w.]+\.ipynb)\) \| (?P<minutes>\d+) min \|$", re.M)


def _class_times(page: str) -> dict[str, int]:
    return {m["file"]: int(m["minutes"]) for m in ROW.finditer(page)}


def _schedules(page: str) -> list[list[re.Match]]:
    """The schedule tables of the page, each a list of its rows."""
    tables, current = [], []
    for line in page.splitlines():
        match = SCHEDULE_ROW.match(line)
        if match:
            current.append(match)
        elif current:
            tables.append(current)
            current = []
    return tables + ([current] if current else [])


def test_instructors_page_names_exercises_by_number():
    """Every exercise the page names is a {numref} (it shows the number), and every exercise
    of the book is named on it."""
    page = PAGE.read_text()
    assert not re.search(r"\{ref\}`[^`]*<ex-", page), "an exercise named without its number"
    named = set(re.findall(r"\{numref\}`[^`]*<(ex-[\w-]+)>`", page))
    for path in CHAPTERS:
        for exercise in exercises(nbformat.read(path, as_version=4)):
            assert exercise.label in named, f"the instructors' page misses {exercise.label}"


def test_class_time_total_and_schedules_agree_with_the_table():
    page = PAGE.read_text()
    times = _class_times(page)
    chapters = {p.name for p in CHAPTERS}
    assert set(times) == chapters, f"chapters without a class time: {chapters ^ set(times)}"
    total = sum(times.values())
    assert f"add up to {total} minutes, {total / 60:g} hours" in page, (
        f"the page's total does not match its table ({total} min)")
    two, four = _schedules(page)
    for schedule, weeks in ((two, 2), (four, 4)):
        files = [row["file"] for row in schedule]
        assert len(files) == len(set(files)), f"a chapter twice in the {weeks}-week schedule"
        assert {int(row["week"]) for row in schedule} == set(range(1, weeks + 1))
        for row in schedule:
            assert int(row["minutes"]) == times[row["file"]], (
                f"{row['file']}: {row['minutes']} min in a schedule, {times[row['file']]} "
                "in the table")
        # a chapter comes after the chapters it needs: the table's order here
        order = [name for name in times if name in files]
        assert files == order, f"the {weeks}-week schedule is out of the chapters' order"
    assert {row["file"] for row in four} == chapters, "the four weeks cover the whole book"
    core = sum(int(row["minutes"]) for row in two)
    assert f"{core} minutes in class ({core / 60:g} h)" in page
