"""Write the student edition of the book: solutions removed, self-checks kept.

``python -m _support.student book _build/student`` reads every chapter notebook and writes a
copy in which

- the markdown of every solution (from ``{solution-start}`` to ``{solution-end}``) is removed,
- every code cell tagged ``solution`` becomes a stub that assigns ``...`` to each name the
  solution assigned (``rotation = ...``), keeping its imports, so the self-check cells that
  follow fail with their helpful "not answered yet" message until the student answers,
- every other cell, the exercises and the ``check`` cells included, is kept as it is,
- paths to the book's data (``../data/``) point to the ``data/`` folder copied beside the
  notebooks, so that the edition can be handed out as one folder,
- the markdown is plain Markdown (:mod:`_support.plain_markdown`): exercises are headings with
  their numbers (``### Exercise 5.2: …``), references are their text, so that the notebooks
  read the same in any notebook front end,
- every answer and self-check cell carries its exercise in its metadata
  (``"wristbook": {"exercise": "5.2", "label": "ex-planar-joints-2"}``), which the grading
  report (:mod:`_support.grading`) reads.

``make student`` also builds the student HTML book (:mod:`_support.student_book`).
"""

from __future__ import annotations

import argparse
import ast
import re
import shutil
import sys
from pathlib import Path

import nbformat

from _support.numbering import exercise_labels
from _support.plain_markdown import PlainMarkdownError, References, plain_notebook

SOLUTION_TAG = "solution"
CHECK_TAG = "check"
SOLUTION_START = re.compile(r"^(`{3,}|:{3,})\{solution-start\}")
SOLUTION_END = re.compile(r"^(`{3,}|:{3,})\{solution-end\}")
DATA_PATH = re.compile(r"""(["'])\.\./data/""")


class StudentEditionError(ValueError):
    """A chapter cannot be turned into a student edition (e.g. an unclosed solution)."""


def assigned_names(source: str) -> list[str]:
    """Top-level names a code cell binds, in order of first appearance."""
    try:
        tree = ast.parse(source)
    except SyntaxError as err:
        raise StudentEditionError(f"a solution cell is not valid Python: {err}") from None
    names: list[str] = []

    def add_target(target: ast.AST) -> None:
        if isinstance(target, ast.Name):
            if target.id not in names:
                names.append(target.id)
        elif isinstance(target, ast.Tuple | ast.List):
            for element in target.elts:
                add_target(element)
        elif isinstance(target, ast.Starred):
            add_target(target.value)

    for node in tree.body:
        if isinstance(node, ast.Assign):
            for target in node.targets:
                add_target(target)
        elif isinstance(node, ast.AnnAssign | ast.AugAssign):
            add_target(node.target)
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            if node.name not in names:
                names.append(node.name)
    return names


def stub_source(source: str) -> str:
    """The student's stub for a solution cell: its imports, then ``name = ...`` for each name."""
    tree = ast.parse(source)
    lines = source.splitlines()
    imports = [
        "\n".join(lines[node.lineno - 1 : node.end_lineno])
        for node in tree.body
        if isinstance(node, ast.Import | ast.ImportFrom)
    ]
    names = assigned_names(source)
    body = ["# Your answer: replace each ... below."]
    body += imports
    body += [f"{name} = ..." for name in names]
    if not names:
        body.append("# (this step has no named result: write your own code here)")
    return "\n".join(body)


def _strip_solution_markdown(source: str, inside: bool) -> tuple[str, bool]:
    """Remove the lines of a markdown cell that lie inside a solution; return (text, inside)."""
    kept: list[str] = []
    lines = iter(source.splitlines())
    for line in lines:
        if not inside and SOLUTION_START.match(line.strip()):
            inside = True
            # The directive's own closing fence follows its options: skip to it.
            fence = SOLUTION_START.match(line.strip()).group(1)
            for rest in lines:
                if rest.strip() == fence:
                    break
            continue
        if inside and SOLUTION_END.match(line.strip()):
            fence = SOLUTION_END.match(line.strip()).group(1)
            for rest in lines:
                if rest.strip() == fence:
                    break
            inside = False
            continue
        if not inside:
            kept.append(line)
    return "\n".join(kept).strip("\n"), inside


def exercise_metadata(label: str | None, refs: References | None) -> dict:
    """The ``wristbook`` metadata of an answer or check cell of exercise ``label``."""
    if label is None or refs is None or label not in refs.exercises:
        return {}
    return {"wristbook": {"exercise": refs.exercises[label].number, "label": label}}


def student_notebook(notebook: nbformat.NotebookNode, name: str = "",
                     refs: References | None = None) -> nbformat.NotebookNode:
    """The student edition of one chapter (a new notebook; the input is not changed).

    With ``refs`` (the book's :class:`References`) the markdown is made plain Markdown and the
    answer and check cells are marked with their exercise's number.
    """
    cells = []
    inside = False
    current = None  # the label of the exercise the cells belong to
    for cell in notebook.cells:
        tags = set(cell.get("metadata", {}).get("tags", []))
        if cell.cell_type == "markdown":
            found = exercise_labels(nbformat.v4.new_notebook(cells=[cell]))
            current = found[-1][0] if found else current
            text, inside = _strip_solution_markdown(cell.source, inside)
            if text.strip():
                new = nbformat.v4.new_markdown_cell(text)
                new.metadata = dict(cell.metadata)
                cells.append(new)
            continue
        if cell.cell_type != "code":
            continue
        if SOLUTION_TAG in tags:
            new = nbformat.v4.new_code_cell(stub_source(cell.source))
            new.metadata = {"tags": sorted((tags - {SOLUTION_TAG}) | {"answer"}),
                            **exercise_metadata(current, refs)}
            cells.append(new)
            continue
        if inside:
            raise StudentEditionError(
                f"{name}: a code cell inside a solution is not tagged {SOLUTION_TAG!r}, so its "
                "answer would be handed out; tag it or move it out of the solution")
        new = nbformat.v4.new_code_cell(DATA_PATH.sub(r"\1data/", cell.source))
        new.metadata = dict(cell.metadata)
        if CHECK_TAG in tags:
            new.metadata.update(exercise_metadata(current, refs))
        cells.append(new)
    if inside:
        raise StudentEditionError(f"{name}: a {{solution-start}} has no {{solution-end}}")
    edition = nbformat.v4.new_notebook(cells=cells, metadata=dict(notebook.metadata))
    edition.nbformat, edition.nbformat_minor = notebook.nbformat, notebook.nbformat_minor
    if refs is not None:
        try:
            plain_notebook(edition, refs)
        except PlainMarkdownError as err:
            raise StudentEditionError(f"{name}: {err}") from None
    return without_cell_ids(edition)


def without_cell_ids(notebook: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """Drop the ids that new cells get if the notebook's format (before 4.5) has none."""
    if (notebook.nbformat, notebook.nbformat_minor) < (4, 5):
        for cell in notebook.cells:
            cell.pop("id", None)
    return notebook


def write_student_edition(book: Path, out: Path, data: Path | None = None) -> list[Path]:
    """Write the student edition of every notebook in ``book`` to ``out``; return the paths."""
    book, out = Path(book), Path(out)
    notebooks = sorted(book.glob("*.ipynb"))
    if not notebooks:
        raise StudentEditionError(f"no chapter notebooks in {book}")
    out.mkdir(parents=True, exist_ok=True)
    refs = References.from_book(book)
    written = []
    for path in notebooks:
        edition = student_notebook(nbformat.read(path, as_version=4), name=path.name, refs=refs)
        target = out / path.name
        nbformat.write(edition, target)
        written.append(target)
    data = Path(data) if data is not None else book.parent / "data"
    if data.is_dir():
        shutil.copytree(data, out / "data", dirs_exist_ok=True)
    # the book's own helpers (book/_support), which chapters import as they run in book/
    support = book / "_support"
    if support.is_dir():
        shutil.copytree(support, out / "_support", dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns("__pycache__"))
    # the chapters' figure style, which matplotlib reads from the working directory
    if (book / "matplotlibrc").is_file():
        shutil.copy2(book / "matplotlibrc", out / "matplotlibrc")
    return written


def edition_main(write, description: str, out_help: str, argv: list[str] | None) -> int:
    """The command line of a writer of an edition (``BOOK OUT``): the paths it wrote printed, or
    its error and exit status 1. Shared by this module and :mod:`_support.assignments`."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("book", type=Path, help="folder of the chapter notebooks (book/)")
    parser.add_argument("out", type=Path, help=out_help)
    args = parser.parse_args(argv)
    try:
        written = write(args.book, args.out)
    except StudentEditionError as err:
        print(f"error: {err}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0


def main(argv: list[str] | None = None) -> int:
    return edition_main(write_student_edition, __doc__.splitlines()[0],
                        "where to write the edition (_build/student)", argv)


if __name__ == "__main__":
    raise SystemExit(main())
