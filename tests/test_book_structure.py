"""The book's sources: clean notebooks, a table of contents that lists every chapter."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BOOK = REPO / "book"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))

sys.path.insert(0, str(BOOK / "_ext"))
import paper_equations  # noqa: E402


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_stored_without_outputs(path):
    notebook = json.loads(path.read_text(encoding="utf-8"))
    dirty = [
        index
        for index, cell in enumerate(notebook["cells"])
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count"))
    ]
    assert not dirty, f"{path.name}: cells {dirty} carry outputs or execution counts; strip them"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_code_fits_the_column_a_reader_sees(path):
    """79 columns fit the rendered code box at 1280 px; ``ruff format`` leaves long strings and
    comments as they are, so this reads every line (the page check sees the rendered boxes)."""
    notebook = json.loads(path.read_text(encoding="utf-8"))
    wide = [
        (index, len(line))
        for index, cell in enumerate(notebook["cells"])
        if cell["cell_type"] == "code"
        for line in "".join(cell["source"]).splitlines()
        if len(line) > 79
    ]
    assert not wide, f"{path.name}: (cell, columns) of code lines over 79: {wide}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_chapter_figures_fit_the_column_with_legible_legends(path):
    """A figure wider than the column is shown scaled down, its legend with it; the legends'
    size comes from ``book/matplotlibrc`` (the chapters run in ``book/``)."""
    from wristlib.figures._style import COLUMN_WIDTH_IN, LEGEND_PT

    notebook = json.loads(path.read_text(encoding="utf-8"))
    code = "\n".join("".join(c["source"]) for c in notebook["cells"] if c["cell_type"] == "code")
    widths = [float(w) for w in re.findall(r"figsize=\(\s*([0-9.]+)\s*,", code)]
    assert all(w <= COLUMN_WIDTH_IN for w in widths), f"{path.name}: figure widths {widths}"
    sizes = [float(x) for x in re.findall(r"legend\([^)]*fontsize=([0-9.]+)", code)]
    assert all(x >= LEGEND_PT for x in sizes), f"{path.name}: legend sizes {sizes}"


def test_the_chapters_legends_are_as_large_as_the_body_text():
    from wristlib.figures._style import LEGEND_PT

    settings = dict(
        line.split(":", 1) for line in (BOOK / "matplotlibrc").read_text().splitlines()
        if line.strip() and not line.startswith("#")
    )
    assert float(settings["legend.fontsize"]) == LEGEND_PT


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_uses_the_book_kernel(path):
    notebook = json.loads(path.read_text(encoding="utf-8"))
    assert notebook["metadata"]["kernelspec"]["name"] == "python3"


def test_toc_lists_every_chapter_and_nothing_else():
    toc = (REPO / "_toc.yml").read_text(encoding="utf-8")
    listed = set(re.findall(r"file:\s*book/(\S+)", toc))
    chapters = {p.stem for p in BOOK.glob("*.ipynb")} | {p.stem for p in BOOK.glob("*.md")}
    assert listed - chapters == set(), f"the toc lists missing files: {listed - chapters}"
    assert chapters - listed - {"intro"} == set(), f"not in the toc: {chapters - listed}"


@pytest.mark.parametrize(
    ("label", "number"),
    [("eq-1", "1"), ("eq-17", "17"), ("eq-17-errata", "17"), ("eq-29", "29"),
     ("eq-17-corrected", "17*"), ("eq-23-corrected-radial", "23*")],
)
def test_paper_labels_get_the_paper_number(label, number):
    assert paper_equations.paper_number(label) == number


@pytest.mark.parametrize("label", ["eq-0", "eq-30", "fig-3", "eq-x", "equation-1"])
def test_other_labels_are_left_alone(label):
    assert paper_equations.paper_number(label) is None


def exercise_equations() -> dict[str, tuple[str, set[int]]]:
    """Every exercise label of the book, with its chapter and the paper equations it practises.

    The equations are read from the exercise's first sentence, "Practises ...", where a range
    such as (5)–(7) counts every equation in it and a starred form counts as its paper number.
    """
    found = {}
    for path in NOTEBOOKS:
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            text = "".join(cell["source"])
            label = re.search(r":label: (ex-[a-z0-9-]+)", text)
            if cell["cell_type"] != "markdown" or not label:
                continue
            sentence = re.search(r"Practises(.*?)\.(?:\s+[A-Z*]|\s*$)", text, re.S)
            assert sentence, f"{label[1]} does not say what it practises"
            found[label[1]] = (path.name, equation_numbers(sentence[1]))
    return found


def equation_numbers(text: str) -> set[int]:
    numbers = set()
    for first, last in re.findall(r"`eq-(\d+)[a-z-]*`(?:\s*–\s*\{eq\}`eq-(\d+)[a-z-]*`)?", text):
        numbers.update(range(int(first), int(last or first) + 1))
    return numbers


def test_equation_numbers_reads_ranges_and_starred_forms():
    assert equation_numbers("{eq}`eq-5`–{eq}`eq-7` and {eq}`eq-29-corrected`") == {5, 6, 7, 29}
    assert equation_numbers("Section 5's error measure") == set()


def test_instructors_table_gives_every_exercise_in_its_chapter_with_its_equations():
    rows = {}
    for line in (BOOK / "instructors.md").read_text(encoding="utf-8").splitlines():
        chapter = re.match(r"\| \[[^]]+\]\(([a-z_]+\.ipynb)\)", line)
        if chapter:  # the first table lists the exercises; later ones (points) are not read
            rows.setdefault(chapter[1], line.rsplit("|", 2)[-2])
    exercises = exercise_equations()
    assert set(rows) == {chapter for chapter, _ in exercises.values()}
    for label, (chapter, practised) in exercises.items():
        entries = dict(re.findall(r"\{(?:num)?ref\}`[^`<]*<(ex-[a-z0-9-]+)>`:([^·]*)",
                                  rows[chapter]))
        assert label in entries, f"the instructors' table does not list {label} under {chapter}"
        assert equation_numbers(entries[label]) == practised, (
            f"{label} practises {sorted(practised)}, the table says "
            f"{sorted(equation_numbers(entries[label]))}")
    listed = {label for row in rows.values() for label in re.findall(r"<(ex-[a-z0-9-]+)>`", row)}
    assert listed == set(exercises), f"not exercises of the book: {listed - set(exercises)}"


# --------------------------------------------------------------------------------------------
# A check that prints cannot fail: every chapter asserts what it checks (tests/printed_checks.py)

sys.path.insert(0, str(REPO / "tests"))
from printed_checks import notebook_shown_checks, shown_checks  # noqa: E402


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_chapter_shows_a_check_instead_of_asserting_it(path):
    found = notebook_shown_checks(path)
    assert not found, (
        f"{path.name} shows checks that cannot fail under nbval-lax; assert them (with a message) "
        "or call a wristlib check that raises:\n" + "\n".join(map(str, found)))


def shown(*sources: str) -> list[str]:
    return [f.text for f in shown_checks(list(enumerate(sources)))]


@pytest.mark.parametrize("source", [
    'print("agrees:", a == b)',
    "print(x < 1e-9)",
    'print("c in R:", c in R.free_symbols)',
    "print(c not in R.free_symbols)",
    "print(a is None)",
    "print(np.allclose(a, b) and ok)",
    "print(ok or a < b)",
    "print(not ok)",
    "print(all(x > 0 for x in xs))",
    "print(any(v for v in values))",
    "print((a == b).all())",
    'print("close:", np.allclose(a, b))',
    "print(np.isclose(a, b, atol=1e-9))",
    "print(math.isclose(a, b))",
    "print(np.array_equal(a, b))",
    "print(expr.is_zero)",
    "print(sp.simplify(e).equals(0))",
    "print(M.is_symmetric())",
    'print(f"same: {np.allclose(a, b)}")',
    'print("same: {}".format(a == b))',
    "print(str(a == b))",
    "print(bool(x))",
    'print("yes" if a == b else "no")',
    "print((a == b, c))",
    'print({"ok": a == b})',
    "a == b",
    "np.allclose(a, b)",
    "display(a == b)",
    "x, np.allclose(a, b)",
    "for k in ks:\n    print(k, np.allclose(f(k), g(k)))",
    'print("agree: " + str(np.allclose(a, b)))',
    'print("agree: %s" % np.allclose(a, b))',
    "print([np.isclose(x, y) for x, y in pairs])",
    "print(*(a == b for a, b in pairs))",
    "print({k: np.allclose(v, w) for k, v in d.items()})",
    'print(", ".join(str(a == b) for a, b in pairs))',
    'display(Markdown(f"the two agree: {np.allclose(a, b)}"))',
    'display(HTML(f"<b>{a == b}</b>"))',
    "print(ok := np.allclose(a, b))",
])
def test_the_rule_catches_every_shown_check(source):
    assert shown(source), f"not caught: {source!r}"


def test_the_rule_catches_chapter_predicates_and_names_bound_to_checks():
    predicate = "def is_zero(m):\n    return all(e == 0 for e in m)"
    assert shown(predicate, "print(is_zero(M))")
    assert shown("def agrees(a, b):\n    return np.allclose(a, b)", "print(agrees(x, y))")
    assert shown("near = lambda a, b: abs(a - b) < 1e-9", "print(near(x, y))")
    assert shown("ok = np.allclose(a, b)", "print('ok:', ok)")
    assert shown("ok = a == b", "ok")
    assert shown("ok, err = np.allclose(a, b), 0.1", "print(ok, err)")
    assert not shown("err, n = np.abs(a - b).max(), 3", "print(err, n)")
    assert shown("def worse(a):\n    return agrees(a, 0)",
                 "def agrees(a, b):\n    return a == b", "print(worse(1))")


@pytest.mark.parametrize("source", [
    "assert np.allclose(a, b), 'agree'",
    'print("largest difference:", np.abs(a - b).max())',
    "print(np.sum(x > 0), 'frames outside')",
    'print(f"{np.degrees(angle):.2f}°")',
    "fig",
    "ok = np.allclose(a, b)\nassert ok, 'message'",
    "%matplotlib inline\nimport numpy as np",
    "print(sp.simplify(W * v - omega.cross(v)))",
    "x = [a == b for a, b in pairs]\nassert all(x), 'all pairs'",
])
def test_the_rule_leaves_assertions_and_plain_values_alone(source):
    assert not shown(source), f"caught by mistake: {source!r}"
