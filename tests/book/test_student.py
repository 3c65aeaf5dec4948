"""The student edition: solutions removed, stubs in their place, self-checks kept and failing."""

from __future__ import annotations

import ast
import builtins
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from _support.grading import GradingError, exercise_results, report
from _support.numbering import (
    NumberingError,
    book_exercises,
    chapter_number,
    chapter_numbers,
    exercise_labels,
)
from _support.plain_markdown import PlainMarkdownError, References, myst_left, plain_notebook
from _support.student import (
    StudentEditionError,
    assigned_names,
    stub_source,
    student_notebook,
    write_student_edition,
)
from _support.syllabus import chapters_objectives, objectives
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


# Once per process: the groups of this module that read it (below) may run apart under xdist,
# each of which would otherwise write it again; no test changes its notebooks.
@pytest.fixture(scope="session")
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


def _always_bound(source: str) -> set[str]:
    """The names a cell binds whenever it runs to its end: its top-level imports, definitions
    and plain assignments (not those inside an ``if``, a loop or a ``try``, nor ``x += 1``)."""
    names: set[str] = set()
    for node in ast.parse(source).body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            names |= {(alias.asname or alias.name).split(".")[0] for alias in node.names}
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign) and node.value is not None:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            names |= {n.id for target in targets for n in ast.walk(target)
                      if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    return names


def _checks_and_what_they_need(notebook) -> nbformat.NotebookNode:
    """The notebook cut to its stubs, its check cells and the cells those read from (a backward
    slice over the names the cells bind and read), in their order. A name that a kept cell
    always binds is no longer needed from the cells before it (unless that cell reads it
    first): the stubs' ``...`` and a check's own inputs hide the chapter's earlier values."""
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
            needed = (needed - _always_bound(_code(cell))) | reads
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


# The four slow parts of this module (a kernel over every chapter, two command runs of a chapter,
# two Sphinx builds) each in a group of its own, so that pytest-xdist can run them side by side.
@pytest.mark.xdist_group("student-edition-run")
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


@pytest.mark.xdist_group("student-nbval")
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


# --- plain notebooks, one numbering, the student HTML book, the grading report ---------------

TOC = REPO / "_toc.yml"


def test_chapters_are_numbered_in_the_order_of_the_table_of_contents(tmp_path):
    toc = tmp_path / "_toc.yml"
    toc.write_text("format: jb-book\nroot: book/intro\nparts:\n"
                   "  - caption: A\n    chapters:\n      - file: book/one\n      - file: book/two\n"
                   "  - caption: B\n    chapters:\n      - file: book/three.ipynb\n")
    assert chapter_numbers(toc) == {"book/one": 1, "book/two": 2, "book/three": 3}
    # a chapter inserted earlier moves the later ones on: nothing is hard-coded
    toc.write_text(toc.read_text().replace("book/one\n", "book/one\n      - file: book/new\n"))
    assert chapter_numbers(toc)["book/three"] == 4
    (tmp_path / "bad.yml").write_text("- just a list\n")
    with pytest.raises(NumberingError, match="no 'root'"):
        chapter_numbers(tmp_path / "bad.yml")


def test_the_book_numbers_exercises_per_chapter():
    exercises = book_exercises(REPO / "book")
    numbers = chapter_numbers(TOC)
    assert exercises, "no exercises found"
    for name, chapter in numbers.items():
        path = REPO / f"{name}.ipynb"
        if not path.is_file():
            continue
        labels = [label for label, _ in exercise_labels(nbformat.read(path, as_version=4))]
        assert [exercises[label].number for label in labels] == [
            f"{chapter}.{i}" for i in range(1, len(labels) + 1)], name


@pytest.fixture(scope="module")
def refs() -> References:
    return References.from_book(REPO / "book")


def _markdown(notebook) -> str:
    return "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "markdown")


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_student_notebooks_are_plain_markdown(edition, refs, path):
    """No MyST role, directive or target is left; exercises are numbered headings."""
    notebook = nbformat.read(edition / path.name, as_version=4)
    text = _markdown(notebook)
    assert not myst_left(text), f"{path.name}: MyST left: {myst_left(text)[:5]}"
    chapter = chapter_number(TOC, path.stem)
    titles = [title for _, title in exercise_labels(nbformat.read(path, as_version=4))]
    for i, title in enumerate(titles, 1):
        heading = f"### Exercise {chapter}.{i}: {title}"
        assert heading in text, f"{path.name}: no heading {heading!r}"
    assert text.count("### Exercise ") == len(titles)
    marked = [c.metadata["wristbook"]["exercise"] for c in notebook.cells
              if "check" in _tags(c)]
    assert marked == [f"{chapter}.{i}" for i in range(1, len(titles) + 1)], path.name


def test_plain_markdown_of_each_construct(refs):
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(
        "(sec-x)=\n## A section\n\n% a comment\nAs {cite}`park2009` shows in eq. {eq}`eq-14`,"
        " and {eq}`eq-14-corrected`, see {ref}`ex-planar-joints-2`, {numref}`ex-conics-1`,"
        " {ref}`the fit <ex-conics-3>`, {ref}`erratum-lifting`\nand {doc}`errata`.\n\n"
        "$$\nx = 1\n$$ (eq-8)\n\n```{note}\nMind $x$.\n```\n\n`term`\n: its meaning\n\n"
        "```{container} ledger\n| a |\n|---|\n| 1 |\n```\n\n```python\n{eq}`kept in code`\n```")])
    text = plain_notebook(notebook, refs).cells[0].source
    planar, conics = chapter_number(TOC, "planar_joints"), chapter_number(TOC, "conics")
    assert "As (Park et al. 2009) shows in eq. (14), and (14*)" in text
    assert f"see Exercise {planar}.2, Exercise {conics}.1, the fit, Erratum 2: " in text
    assert "and Errata." in text
    assert "x = 1\n\\tag{8} $$" in text, "a labelled display keeps the paper's number"
    assert "> **Note**\n>\n> Mind $x$." in text
    assert "- `term`: its meaning" in text
    assert "| a |\n|---|\n| 1 |" in text and "ledger" not in text
    assert "(sec-x)=" not in text and "a comment" not in text
    assert "{eq}`kept in code`" in text, "code blocks are left alone"
    assert notebook.cells[-1].source.startswith("## References\n\n- Park, J., Kyota, F.")


@pytest.mark.parametrize("source, message", [
    ("{eq}`eq-99`", "not a paper equation"),
    ("{ref}`no-such-label`", "no exercise or section"),
    ("{cite}`nobody2020`", "not in the book's references"),
    ("{abbr}`MyST`", "no plain Markdown form"),
    ("```{mermaid}\ngraph\n```", "no plain Markdown form"),
    ("```{note}\nnever closed", "never closed"),
])
def test_myst_without_a_plain_form_is_refused(refs, source, message):
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(source)])
    with pytest.raises(PlainMarkdownError, match=message):
        plain_notebook(notebook, refs)


def _toy_book(root: Path) -> None:
    """A two-chapter book whose solutions, check outputs and exercises are easy to find."""
    (root / "_config.yml").write_text(
        "title: toy\nonly_build_toc_files: true\nexecute:\n  execute_notebooks: 'off'\n"
        "sphinx:\n  extra_extensions: [sphinx_exercise]\n  local_extensions:\n"
        f"    _support.numbering: {REPO / 'book'}\n    _support.student_book: {REPO / 'book'}\n")
    (root / "_toc.yml").write_text(
        "format: jb-book\nroot: intro\nparts:\n  - caption: One\n    chapters:\n"
        "      - file: first\n  - caption: Two\n    chapters:\n      - file: second\n")
    (root / "intro.md").write_text("# Intro\n\nHello.\n")
    for name, count in (("first", 2), ("second", 3)):
        cells = [nbformat.v4.new_markdown_cell(f"# {name}\n\nSee {{numref}}`ex-{name}-2`.")]
        for i in range(1, count + 1):
            cells.append(nbformat.v4.new_markdown_cell(
                f"```{{exercise}} Task {i}\n:label: ex-{name}-{i}\n\nDo {i}.\n```\n"
                f"```{{solution-start}} ex-{name}-{i}\n:class: dropdown\n```\n"
                f"SECRET-TEXT-{name}-{i}"))
            solution = nbformat.v4.new_code_cell(f"x = 'SECRET-CODE-{name}-{i}'",
                                                 metadata={"tags": ["solution"]})
            solution.outputs = [nbformat.v4.new_output(
                "stream", name="stdout", text=f"SECRET-OUT-{name}-{i}\n")]
            check = nbformat.v4.new_code_cell(f"check({i})", metadata={"tags": ["check"]})
            check.outputs = [nbformat.v4.new_output(
                "stream", name="stdout", text=f"Correct: CHECK-OUT-{name}-{i}\n")]
            cells += [solution, nbformat.v4.new_markdown_cell("```{solution-end}\n```"), check]
        notebook = nbformat.v4.new_notebook(cells=cells)
        notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                           "language": "python"}
        nbformat.write(notebook, root / f"{name}.ipynb")


@pytest.fixture(scope="module")
def toy_books(tmp_path_factory) -> tuple[Path, Path]:
    """The toy book built as the teacher's book and as the student book."""
    from _support.student_book import build
    from jupyter_book.sphinx import build_sphinx

    root = tmp_path_factory.mktemp("toybook")
    _toy_book(root)
    teacher = root / "_build" / "html"
    build_sphinx(root, teacher, noconfig=True, path_config=str(root / "_config.yml"),
                 confoverrides={"external_toc_path": str(root / "_toc.yml"),
                                "latex_individualpages": False}, quiet=True)
    student = root / "_build" / "student" / "html"
    assert build(root, student, quiet=True) == 0
    return teacher, student


def _all_text(html: Path) -> str:
    return "\n".join(p.read_text(errors="replace") for p in html.rglob("*") if p.is_file()
                     and p.suffix in {".html", ".js", ".ipynb", ".txt", ".md"})


@pytest.mark.xdist_group("student-toy-books")
def test_student_book_has_no_solution_and_no_check_output(toy_books):
    teacher, student = toy_books
    everything = _all_text(teacher)
    for secret in ("SECRET-TEXT-second-2", "SECRET-CODE-first-1", "SECRET-OUT-second-3",
                   "CHECK-OUT-first-2"):
        assert secret in everything, f"the teacher's book lost {secret}: the test sees nothing"
    left = sorted(set(re.findall(r"(?:SECRET-[A-Z]+|CHECK-OUT)-\w+-\d", _all_text(student))))
    assert not left, f"the student book (pages, search index, sources) gives away {left}"
    assert not list(student.rglob("_sources/*.ipynb")), "the teacher's notebooks are copied"
    assert (student / "second.html").read_text().count("tag_check") == 3, "the self-checks stay"


@pytest.mark.xdist_group("student-toy-books")
def test_both_books_number_exercises_per_chapter(toy_books):
    for html in toy_books:
        second = (html / "second.html").read_text()
        assert {"Exercise 2.1", "Exercise 2.2", "Exercise 2.3"} <= set(
            re.findall(r"Exercise \d+\.\d+", second)), html
        assert "Exercise 3" not in second and "Exercise 5" not in second
        first = (html / "first.html").read_text()
        assert "Exercise 1.2" in first, "{numref} shows the chapter's number"


def test_grading_report_names_the_exercises(edition, tmp_path):
    """An untouched notebook is reported exercise by exercise as not done; a wrong answer as
    wrong; a right one as passed."""
    path = min(CHAPTERS, key=lambda p: p.stat().st_size)
    chapter = chapter_number(TOC, path.stem)
    notebook = nbformat.read(edition / path.name, as_version=4)
    checks = [c for c in notebook.cells if "check" in _tags(c)]
    # Run only the exercise cells' outcome, as a kernel would leave them: the first check
    # fails as not done, the second as wrong, the rest pass.
    for index, cell in enumerate(checks):
        cell.outputs = []
        if index == 0:
            cell.outputs = [nbformat.v4.new_output("error", ename="ExerciseNotDone",
                                                   evalue="`x` is not answered yet.",
                                                   traceback=[])]
        elif index == 1:
            cell.outputs = [nbformat.v4.new_output("error", ename="ExerciseWrong",
                                                   evalue="\x1b[0m`x` is in degrees.\nHint:",
                                                   traceback=[])]
    results = exercise_results(notebook)
    assert [r.number for r in results] == [f"{chapter}.{i}" for i in range(1, len(checks) + 1)]
    assert [r.status for r in results][:3] == ["not done", "wrong", "passed"]
    assert results[1].message == "ExerciseWrong: `x` is in degrees."
    text = report(path.name, results)
    assert f"Exercise {chapter}.2" in text and results[1].title in text
    assert f"{len(checks) - 2} of {len(checks)} exercises passed" in text
    with pytest.raises(GradingError, match="no exercises"):
        exercise_results(nbformat.v4.new_notebook())


@pytest.mark.xdist_group("student-grading")
def test_grading_command_runs_a_returned_notebook(edition):
    """The command itself, on the untouched student edition of the smallest chapter."""
    path = min(CHAPTERS, key=lambda p: p.stat().st_size)
    env = {**os.environ, "PYTHONPATH": str(edition), "PYTHONDONTWRITEBYTECODE": "1"}
    result = subprocess.run([sys.executable, "-m", "_support.grading", "run",
                             str(edition / path.name)], capture_output=True, text=True,
                            cwd=edition, env=env, timeout=900)
    assert result.returncode == 1, result.stderr[-2000:]
    count = len(exercise_labels(nbformat.read(path, as_version=4)))
    assert f"0 of {count} exercises passed" in result.stdout, result.stdout
    assert result.stdout.count("not done  ExerciseNotDone") == count, result.stdout


def test_every_chapter_states_its_objectives():
    """The instructors' page collects them ({chapter-objectives}); a chapter without a list
    after "In this chapter you will learn" would be missing there (and warn in the build)."""
    found = chapters_objectives(REPO, TOC)
    assert [name for _, name, _, _ in found] == [
        name for name in chapter_numbers(TOC) if (REPO / f"{name}.ipynb").is_file()]
    for number, name, title, items in found:
        assert len(items) >= 3, f"{number}. {title} ({name}) lists {len(items)} objectives"
        assert all(item.strip() and not item.startswith("- ") for item in items), items
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(
        "# T\n\nText. You will learn\n\n- one\n  continued;\n- two.\n\nAfter.")])
    assert objectives(notebook) == ["one continued;", "two."]
