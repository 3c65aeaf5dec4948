"""The ledger of equations (book/equations.md) says the truth about every equation.

Each of the paper's 29 equations has a row naming the section that derives it, the one public
wristlib function that computes it and the test that checks it; this test makes sure that the
label is displayed in that chapter, the function can be imported and names the equation in the
first line of its docstring, and the test exists.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import json
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BOOK = REPO / "book"
LEDGER = BOOK / "equations.md"
ROW = re.compile(r"^\|\s*\{eq\}`eq-(\d+)`\s*\|")


HOW_HEADING = "## How each equation is checked"
SYMPY_BACKED = ("derived with SymPy", "SymPy identity")
HOW_KINDS = SYMPY_BACKED + ("numeric only",)


def ledger_rows(section: int = 0) -> dict[int, list[str]]:
    """The rows of the first table (``section=0``) or of the "how checked" table (1)."""
    text = LEDGER.read_text(encoding="utf-8").split(HOW_HEADING)[section]
    if section == 1:
        text = text.split("\n## ")[0]
    rows = {}
    for line in text.splitlines():
        match = ROW.match(line)
        if match:
            assert int(match[1]) not in rows, f"eq. ({match[1]}) has two rows in one table"
            rows[int(match[1])] = [cell.strip() for cell in line.strip().strip("|").split("|")]
    return rows


def chapter_text(name: str) -> str:
    path = BOOK / name
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return path.read_text(encoding="utf-8")


def labels_in_book() -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for path in sorted(BOOK.glob("*.ipynb")) + sorted(BOOK.glob("*.md")):
        for label in re.findall(r"\$\$\s*\((eq-[a-z0-9-]+)\)", chapter_text(path.name)):
            found.setdefault(label, []).append(path.name)
    return found


def resolve(dotted: str) -> object | None:
    """The object a dotted name denotes: the longest importable module, then attributes.

    ``wristlib.joints.Joint.S`` imports ``wristlib.joints`` and looks up ``Joint`` then ``S``;
    any part that is neither a module nor an attribute gives None.
    """
    parts = dotted.split(".")
    for split in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for name in parts[split:]:
            if not hasattr(target, name):
                return None
            target = getattr(target, name)
        return target
    return None


def test_resolve_finds_class_attributes_and_refuses_misspellings():
    from wristlib.joints import Joint

    assert resolve("wristlib.joints.Joint.S") is Joint.S
    assert resolve("wristlib.joints.Joint.no_such_thing") is None
    assert resolve("wristlib.no_such_module.f") is None


#: "eq. (12)", "eqs. (15)–(18)", "eq. 8", "eqs. (24) and (26)": the numbers after "eq." / "eqs.".
EQ_LIST = re.compile(r"\beqs?\.\s*((?:\(?\d+\*?\)?(?:\s*(?:–|-|,|and)\s*)?)+)", re.I)


def equations_named(line: str) -> set[int]:
    """The paper's equation numbers a line names, ranges ``(15)–(18)`` expanded."""
    found: set[int] = set()
    for match in EQ_LIST.finditer(line):
        text = match[1]
        for low, high in re.findall(r"(\d+)\*?\)?\s*[–-]\s*\(?(\d+)", text):
            found |= set(range(int(low), int(high) + 1))
        found |= {int(x) for x in re.findall(r"\d+", text)}
    return found


def test_equations_named_reads_single_numbers_ranges_and_lists():
    assert equations_named("Rodrigues' formula, eq. (12): the rotation") == {12}
    assert equations_named("The ellipse joint of eqs. (15)–(18): ...") == {15, 16, 17, 18}
    assert equations_named("Poses (eq. 8) and body twists (eq. 26) of a chain") == {8, 26}
    assert equations_named("The vee of eqs. (24) and (26): the twist") == {24, 26}
    assert equations_named("Eq. (16): the angle of the normal") == {16}
    assert equations_named("The rotation of (22*), no equation named") == set()


ROWS = ledger_rows()


def test_every_equation_has_a_row():
    assert sorted(ROWS) == list(range(1, 30)), f"rows for {sorted(ROWS)}"


def test_no_row_is_pending():
    pending = [n for n, row in ROWS.items() if "pending" in row[-1].lower()]
    assert not pending, f"equations still pending: {pending}"


def test_every_paper_label_is_displayed_exactly_once():
    labels = labels_in_book()
    for number in range(1, 30):
        places = labels.get(f"eq-{number}", [])
        assert len(places) == 1, f"eq-{number} is displayed in {places or 'no chapter'}"


@pytest.mark.parametrize("number", sorted(ROWS))
def test_row_points_at_real_things(number):
    _, _, derived, function, test, status = ROWS[number][:6]
    chapter = re.search(r"\]\(([a-z_]+\.(?:ipynb|md))(?:#[^)]*)?\)", derived)
    assert chapter, f"eq. ({number}): no chapter link in {derived!r}"
    assert labels_in_book().get(f"eq-{number}") == [chapter[1]], (
        f"eq. ({number}) is not displayed in {chapter[1]}")
    for dotted in re.findall(r"`(wristlib\.[A-Za-z0-9_.]+)`", function):
        assert resolve(dotted) is not None, f"eq. ({number}): {dotted} does not exist"
    tests = re.findall(r"`(tests/[a-z_/]+\.py)::([A-Za-z0-9_]+)`", test)
    assert tests, f"eq. ({number}): no test named in {test!r}"
    for file, name in tests:
        tree = ast.parse((REPO / file).read_text(encoding="utf-8"))
        defined = {node.name for node in ast.walk(tree)
                   if isinstance(node, ast.FunctionDef | ast.ClassDef)}
        assert name in defined, f"eq. ({number}): {file} has no {name}"
    assert re.match(r"(reproduced|corrected)", status), f"eq. ({number}): status {status!r}"
    if status.startswith("corrected"):
        assert "erratum" in status, f"eq. ({number}) is corrected but names no erratum"


@pytest.mark.parametrize("number", sorted(ROWS))
def test_row_names_one_public_function_that_names_its_equation(number):
    names = re.findall(r"`(wristlib\.[A-Za-z0-9_.]+)`", ROWS[number][3])
    assert len(names) == 1, f"eq. ({number}): name one wristlib function, not {names}"
    dotted = names[0]
    assert not any(part.startswith("_") for part in dotted.split(".")), (
        f"eq. ({number}): {dotted} is private; the ledger names the public function")
    function = resolve(dotted)
    assert inspect.isfunction(function), (
        f"eq. ({number}): {dotted} is a {type(function).__name__}, not a function")
    first = (inspect.getdoc(function) or "").splitlines()[:1]
    assert first and number in equations_named(first[0]), (
        f"eq. ({number}): the first line of {dotted}'s docstring does not name it: {first}")


# --------------------------------------------------------------------------------------------
# How each equation is checked, and the claim of the introduction and the README

HOW = ledger_rows(1)
#: The sentence of the introduction and the README that the "how" table must bear out.
CLAIM = re.compile(r"every\s+equation\s+\(1\)–\(29\)[^.;]*?deriving\s+or\s+checking\s+each\s+"
                   r"with\s+SymPy", re.I)


def test_every_equation_says_how_it_is_checked():
    assert sorted(HOW) == list(range(1, 30)), f"how-rows for {sorted(HOW)}"
    for number, (_, how, _what, test) in HOW.items():
        assert how in HOW_KINDS, f"eq. ({number}): how {how!r} is not one of {HOW_KINDS}"
        assert re.fullmatch(r"`tests/[a-z_/]+\.py::[A-Za-z0-9_]+`", test), (
            f"eq. ({number}): name one test, not {test!r}")


def sympy_names(tree: ast.Module) -> set[str]:
    """The names a test module binds to SymPy or to wristlib's symbolic twins."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.asname or a.name for a in node.names if a.name.startswith("sympy")}
        elif isinstance(node, ast.ImportFrom) and node.module and (
                node.module.startswith(("sympy", "wristlib.symbolic"))
                or (node.module == "wristlib" and any(a.name == "symbolic" for a in node.names))):
            names |= {a.asname or a.name for a in node.names}
    return names


def uses_sympy(file: str, name: str) -> bool:
    """Whether test ``name`` of ``file`` calls SymPy, directly or through a helper of its module."""
    tree = ast.parse((REPO / file).read_text(encoding="utf-8"))
    functions = {n.name: n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
    symbolic = sympy_names(tree)
    seen, todo = set(), [name]
    while todo:
        current = todo.pop()
        if current in seen or current not in functions:
            continue
        seen.add(current)
        used = {n.id for n in ast.walk(functions[current]) if isinstance(n, ast.Name)}
        if used & symbolic:
            return True
        todo += sorted(used & set(functions))
    # Module-level SymPy objects (symbols, matrices) used by the test count too.
    assigned = {t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets
                if isinstance(t, ast.Name) and {m.id for m in ast.walk(n.value)
                                                if isinstance(m, ast.Name)} & symbolic}
    used = {n.id for f in seen for n in ast.walk(functions[f]) if isinstance(n, ast.Name)}
    return bool(used & assigned)


@pytest.mark.parametrize("number", sorted(HOW))
def test_sympy_backed_rows_name_a_test_that_uses_sympy(number):
    _, how, _what, test = HOW[number]
    file, name = re.fullmatch(r"`(tests/[a-z_/]+\.py)::([A-Za-z0-9_]+)`", test).groups()
    tree = ast.parse((REPO / file).read_text(encoding="utf-8"))
    assert name in {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}, (
        f"eq. ({number}): {file} has no {name}")
    if how in SYMPY_BACKED:
        assert uses_sympy(file, name), f"eq. ({number}) is {how!r} but {name} uses no SymPy"


@pytest.mark.parametrize("path", ["book/intro.md", "README.md"])
def test_the_claim_of_every_equation_with_sympy_holds(path):
    text = " ".join((REPO / path).read_text(encoding="utf-8").replace("*", "").split())
    numeric = [n for n, row in HOW.items() if row[1] not in SYMPY_BACKED]
    if CLAIM.search(text):
        assert not numeric, f"{path} claims every equation is SymPy-backed; not {numeric}"
    else:
        assert numeric, f"{path} no longer makes the claim the ledger bears out; restore it"


def test_uses_sympy_tells_a_numeric_test_from_a_symbolic_one():
    assert uses_sympy("tests/test_symbolic_lie.py", "test_hat_times_v_is_the_cross_product")
    assert not uses_sympy("tests/test_lie.py", "test_exp_so3_matches_the_matrix_exponential")
