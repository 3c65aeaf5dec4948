"""The student edition: solutions removed, stubs in their place, self-checks kept and failing."""

from __future__ import annotations

import ast
import builtins
import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from _support.student import (
    StudentEditionError,
    assigned_names,
    stub_source,
    student_notebook,
    write_student_edition,
)
from nbclient import NotebookClient

REPO = Path(__file__).resolve().parents[2]
CHAPTERS = sorted((REPO / "book").glob("*.ipynb"))


def _exercise_notebook() -> nbformat.NotebookNode:
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [
        nbformat.v4.new_markdown_cell("# A chapter\n\nText."),
        nbformat.v4.new_code_cell("import numpy as np\ndata = np.loadtxt('../data/x.csv')"),
        nbformat.v4.new_markdown_cell("```{exercise} Square\n:label: ex-a-1\n\nSquare 3.\n```"),
        nbformat.v4.new_markdown_cell(
            "```{solution-start} ex-a-1\n:class: dropdown\n```\nThe square of 3 is nine."),
        nbformat.v4.new_code_cell("import math\nsquare = 3 ** 2\nroot, other = 1, 2",
                                  metadata={"tags": ["solution"]}),
        nbformat.v4.new_markdown_cell("More of the solution.\n```{solution-end}\n```\nAfter."),
        nbformat.v4.new_code_cell("check(square)", metadata={"tags": ["check"]}),
    ]
    return notebook


def test_assigned_names_in_order():
    source = "a = 1\nb, (c, *d) = 2, (3, 4)\ne: int = 5\nf += 1\ndef g(): pass\na = 2"
    assert assigned_names(source) == ["a", "b", "c", "d", "e", "f", "g"]


def test_stub_keeps_imports_and_stubs_names():
    stub = stub_source("import numpy as np\nfrom math import (\n    pi,\n)\nx = np.ones(3) * pi")
    assert "import numpy as np" in stub
    assert "from math import (\n    pi,\n)" in stub
    assert "x = ..." in stub
    assert "np.ones" not in stub


def test_edition_removes_solutions_and_keeps_checks():
    edition = student_notebook(_exercise_notebook(), name="a.ipynb")
    text = "\n".join(cell.source for cell in edition.cells)
    assert "solution-start" not in text and "solution-end" not in text
    assert "nine" not in text and "More of the solution" not in text
    assert "After." in text and "Square 3." in text
    assert "square = ...\nroot = ...\nother = ..." in text
    assert "3 ** 2" not in text
    assert "check(square)" in text
    assert "'data/x.csv'" in text, "data paths point to the edition's own data folder"
    tags = [set(cell.metadata.get("tags", [])) for cell in edition.cells]
    assert not any("solution" in t for t in tags)
    assert sum("check" in t for t in tags) == 1


def test_unclosed_solution_is_refused():
    notebook = _exercise_notebook()
    del notebook.cells[5:]
    with pytest.raises(StudentEditionError, match="no \\{solution-end\\}"):
        student_notebook(notebook, name="a.ipynb")


def test_untagged_code_inside_a_solution_is_refused():
    notebook = _exercise_notebook()
    notebook.cells[4].metadata = {}
    with pytest.raises(StudentEditionError, match="not tagged 'solution'"):
        student_notebook(notebook, name="a.ipynb")


def test_every_chapter_has_three_exercises_with_checks():
    for path in CHAPTERS:
        notebook = nbformat.read(path, as_version=4)
        markdown = "\n".join(c.source for c in notebook.cells if c.cell_type == "markdown")
        exercises = markdown.count("{exercise}")
        solutions = markdown.count("{solution-start}")
        checks = sum("check" in c.metadata.get("tags", []) for c in notebook.cells)
        assert exercises >= 3, f"{path.name} has {exercises} exercises, fewer than three"
        assert solutions >= exercises, f"{path.name}: {exercises} exercises, {solutions} solutions"
        assert checks >= exercises, f"{path.name}: {exercises} exercises, {checks} self-checks"


@pytest.fixture(scope="module")
def edition(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("student")
    write_student_edition(REPO / "book", out)
    return out


def _bindings(source: str) -> tuple[set[str], set[str]]:
    """Names a cell binds, and the names it reads before binding them in that cell (free)."""
    tree = ast.parse(source)
    first_store: dict[str, int] = {}
    first_load: dict[str, int] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            seen = first_load if isinstance(node.ctx, ast.Load) else first_store
            seen[node.id] = min(seen.get(node.id, node.lineno), node.lineno)
        elif isinstance(node, ast.alias):
            name = (node.asname or node.name).split(".")[0]
            first_store[name] = min(first_store.get(name, node.lineno), node.lineno)
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            first_store[node.name] = min(first_store.get(node.name, node.lineno), node.lineno)
    free = {name for name, line in first_load.items()
            if name not in first_store or line <= first_store[name]}
    return set(first_store), free - set(dir(builtins))


def _code(cell) -> str:
    """A code cell's Python, without IPython magics."""
    return "\n".join(line for line in cell.source.splitlines()
                     if not line.lstrip().startswith(("%", "!")))


def _tags(cell) -> set[str]:
    return set(cell.metadata.get("tags", []))


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_cell_but_a_check_reads_what_a_solution_computed(path):
    """The first half of "only the self-checks fail in the student edition": outside the check
    cells, no cell reads a name that a solution cell bound (a stub binds it to ``...``) and
    no later cell bound again. nbval runs every other cell in the full edition (``make
    test``), so in the student edition they run the same."""
    notebook = nbformat.read(path, as_version=4)
    stubbed: dict[str, int] = {}
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type != "code":
            continue
        binds, reads = _bindings(_code(cell))
        tags = _tags(cell)
        if "solution" in tags:
            stubbed.update({name: index for name in assigned_names(cell.source)})
            continue
        if "check" not in tags:
            bad = sorted(reads & set(stubbed))
            assert not bad, (f"{path.name} cell {index} reads {bad}, which the solution in cell "
                             f"{[stubbed[name] for name in bad]} computes: in the student edition "
                             f"it is ... and this cell fails")
        for name in binds:
            stubbed.pop(name, None)


def _checks_and_what_they_need(notebook) -> nbformat.NotebookNode:
    """The notebook cut to its stubs, its check cells and the cells those read from (a backward
    slice over the names the cells bind and read), in their order."""
    cells = notebook.cells
    keep = [False] * len(cells)
    needed: set[str] = set()
    for index in range(len(cells) - 1, -1, -1):
        cell = cells[index]
        if cell.cell_type != "code":
            continue
        binds, reads = _bindings(_code(cell))
        magic = any(line.lstrip().startswith("%") for line in cell.source.splitlines())
        stub = cell.source.startswith("# Your answer")
        if "check" in _tags(cell) or stub or magic or binds & needed:
            keep[index] = True
            needed |= reads
    cut = nbformat.v4.new_notebook(metadata=notebook.metadata)
    cut.cells = [cell for cell, kept in zip(cells, keep, strict=True) if kept]
    return cut


@pytest.fixture(scope="module")
def executed_edition(edition) -> dict[str, nbformat.NotebookNode]:
    """Every chapter of the edition, cut to what its checks need, run in one kernel: each
    after ``%reset -f`` (the student's names start empty, as in a fresh kernel), so that the
    kernel starts and the libraries are imported once rather than nine times."""
    marker = "# -- next chapter: "
    combined = nbformat.v4.new_notebook()
    parts = {}
    for path in CHAPTERS:
        cut = _checks_and_what_they_need(nbformat.read(edition / path.name, as_version=4))
        combined.cells.append(nbformat.v4.new_code_cell(f"{marker}{path.name}\n%reset -f"))
        parts[path.name] = len(combined.cells)
        combined.cells.extend(cut.cells)
    NotebookClient(combined, timeout=600, allow_errors=True,
                   resources={"metadata": {"path": str(edition)}}).execute()
    out = {}
    ends = [*list(parts.values())[1:], len(combined.cells) + 1]
    for (name, begin), end in zip(parts.items(), ends, strict=True):
        out[name] = nbformat.v4.new_notebook(cells=combined.cells[begin:end - 1])
    return out


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_untouched_student_chapter_fails_only_at_its_checks(executed_edition, path):
    """The second half: run the edition as a student receives it, cut to what its self-checks
    need, and every self-check fails, helpfully, with "not done" (and nothing else fails).
    The cells left out are those no check reads from; the test above shows that none of them
    fails for the lack of a solution."""
    notebook = executed_edition[path.name]
    failures = {}
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type != "code":
            continue
        for output in cell.get("outputs", []):
            if output.get("output_type") == "error":
                failures[index] = (_tags(cell), output)
    assert failures, f"{path.name}: the untouched student edition passes; its checks check nothing"
    for index, (tags, output) in failures.items():
        assert "check" in tags, (
            f"{path.name} cell {index} (not a self-check) fails in the student edition: "
            f"{output['ename']}: {output['evalue']}")
        assert output["ename"] == "ExerciseNotDone", (
            f"{path.name} cell {index}: a stub should give ExerciseNotDone, got "
            f"{output['ename']}: {output['evalue']}")
        assert "Hint:" not in output["evalue"], (
            f"{path.name} cell {index}: a hint before any attempt")
    checks = [i for i, cell in enumerate(notebook.cells) if "check" in _tags(cell)]
    assert sorted(failures) == checks, f"{path.name}: a self-check passes on a stub"


def test_nbval_fails_on_the_student_edition(edition):
    smallest = min(CHAPTERS, key=lambda p: p.stat().st_size, default=None)
    if smallest is None:
        pytest.fail("no chapters")
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "--nbval-lax", "--nbval-current-env", "-q",
         "-p", "no:cacheprovider", str(edition / smallest.name)],
        capture_output=True, text=True, cwd=edition, env=env, timeout=900)
    assert result.returncode == 1, result.stdout[-2000:]
    assert "ExerciseNotDone" in result.stdout and "not answered yet" in result.stdout
