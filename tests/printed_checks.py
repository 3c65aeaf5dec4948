"""Where a chapter shows a check instead of asserting it: a small analysis of its code cells.

Under ``pytest --nbval-lax`` a cell that prints ``False`` passes, so a check that is only shown
cannot fail. A *check* is an expression whose value says whether something holds: a comparison
(``==``, ``<``, ``in``, ``is`` ...), ``and``/``or``/``not`` of checks, ``all``/``any`` and the
``.all()``/``.any()`` methods, NumPy's and the standard library's closeness and equality tests
(``allclose``, ``isclose``, ``array_equal`` ...), SymPy's ``equals`` and ``is_zero`` (and any
``is_*`` attribute or method), a ``True``/``False`` literal, a call of a predicate the chapter
defines (a function or lambda whose result is a check), and a name the chapter has bound to a
check. A check is *shown* when it reaches the value of a ``print()`` or ``display()`` argument,
or the bare expression that ends a cell, through tuples, lists, sets, dictionaries,
comprehensions, f-strings, ``+`` and ``%`` of strings, ``str``/``repr``/``bool``/``format``/
``join``, IPython's ``Markdown``/``HTML``/``Latex``/``Math``, ``:=`` and conditional
expressions. A check inside another call (``np.sum(x > 0)``, a count)
is a number, not a check, and is not reported.
"""

from __future__ import annotations

import ast
import json
from dataclasses import dataclass
from pathlib import Path

#: Calls whose value is a check, by the last part of their dotted name.
CHECK_CALLS = frozenset({
    "all", "any", "allclose", "isclose", "array_equal", "array_equiv", "equals",
    "issubset", "issuperset", "isdisjoint", "startswith", "endswith", "isinstance", "has",
})
#: Calls that pass their argument's truth on to what is shown (IPython's display objects too).
TRANSPARENT_CALLS = frozenset({"str", "repr", "bool", "format", "join",
                               "Markdown", "HTML", "Latex", "Math"})


@dataclass(frozen=True)
class Finding:
    """One shown check: the chapter, the code cell's index among all cells, the source line."""

    chapter: str
    cell: int
    line: int
    text: str

    def __str__(self) -> str:
        return f"{self.chapter} cell {self.cell} line {self.line}: {self.text}"


def call_name(node: ast.Call) -> str | None:
    func = node.func
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return None


class Checks:
    """What counts as a check in one chapter: the built-in forms plus its predicates and names."""

    def __init__(self) -> None:
        self.predicates: set[str] = set()
        self.names: set[str] = set()

    def is_check(self, node: ast.AST) -> bool:
        if isinstance(node, ast.Compare):
            return True
        if isinstance(node, ast.BoolOp):
            return any(self.is_check(value) for value in node.values)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            return True
        if isinstance(node, ast.Attribute):
            return node.attr.startswith("is_")
        if isinstance(node, ast.Name):
            return node.id in self.names
        if isinstance(node, ast.Constant):
            return isinstance(node.value, bool)
        if isinstance(node, ast.Call):
            name = call_name(node)
            if name is None:
                return False
            return (name in CHECK_CALLS or name.startswith("is_") or name in self.predicates
                    or (name == "bool" and bool(node.args)))
        return False

    def learn(self, tree: ast.AST) -> bool:
        """Add the predicates and check names that ``tree`` defines; whether any was new."""
        before = len(self.predicates) + len(self.names)
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                returns = [n.value for n in ast.walk(node)
                           if isinstance(n, ast.Return) and n.value is not None]
                if any(self.is_check(value) for value in returns):
                    self.predicates.add(node.name)
            elif isinstance(node, ast.Assign | ast.AnnAssign):
                value = node.value
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                if value is None:
                    continue
                if isinstance(value, ast.Lambda) and self.is_check(value.body):
                    self.predicates.update(t.id for t in targets if isinstance(t, ast.Name))
                elif self.is_check(value):
                    self.names.update(t.id for t in targets if isinstance(t, ast.Name))
                else:  # ok, err = np.allclose(a, b), 0.1
                    self.names.update(
                        t.id for target in targets if isinstance(target, ast.Tuple | ast.List)
                        and isinstance(value, ast.Tuple | ast.List)
                        and len(target.elts) == len(value.elts)
                        for t, v in zip(target.elts, value.elts, strict=True)
                        if isinstance(t, ast.Name) and self.is_check(v))
        return len(self.predicates) + len(self.names) > before

    def shown(self, node: ast.AST) -> list[ast.AST]:
        """The checks that reach the shown value of ``node``."""
        if self.is_check(node):
            return [node]
        parts: list[ast.AST] = []
        if isinstance(node, ast.Tuple | ast.List | ast.Set):
            parts = list(node.elts)
        elif isinstance(node, ast.Dict):
            parts = [v for v in node.values if v is not None]
        elif isinstance(node, ast.JoinedStr):
            parts = [v.value for v in node.values if isinstance(v, ast.FormattedValue)]
        elif isinstance(node, ast.IfExp):
            parts = [node.test, node.body, node.orelse]
        elif isinstance(node, ast.Starred | ast.NamedExpr):
            parts = [node.value]
        elif isinstance(node, ast.BinOp):  # "ok: " + str(check), "%s" % check
            parts = [node.left, node.right]
        elif isinstance(node, ast.ListComp | ast.SetComp | ast.GeneratorExp):
            parts = [node.elt]
        elif isinstance(node, ast.DictComp):
            parts = [node.value]
        elif isinstance(node, ast.Call) and call_name(node) in TRANSPARENT_CALLS:
            parts = list(node.args)
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "format"):
            parts = list(node.args) + [k.value for k in node.keywords]
        return [found for part in parts for found in self.shown(part)]


def code_of(source: str) -> str:
    """A cell's Python: IPython magics and shell lines are blanked, keeping line numbers."""
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line
                     for line in source.splitlines())


def shown_checks(cells: list[tuple[int, str]], chapter: str = "<cells>") -> list[Finding]:
    """Every shown check in a chapter whose code cells are ``cells`` (index, source) pairs."""
    trees = {}
    for index, source in cells:
        try:
            trees[index] = ast.parse(code_of(source))
        except SyntaxError as error:  # a cell that does not parse fails nbval anyway
            raise ValueError(f"{chapter} cell {index} does not parse: {error}") from error
    checks = Checks()
    while any([checks.learn(tree) for tree in trees.values()]):
        pass
    findings = []
    for index, tree in trees.items():
        shown: list[ast.AST] = []
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and call_name(node) in {"print", "display"}:
                for argument in node.args:
                    shown += checks.shown(argument)
        if tree.body and isinstance(tree.body[-1], ast.Expr):
            last = tree.body[-1].value
            if not (isinstance(last, ast.Call) and call_name(last) in {"print", "display"}):
                shown += checks.shown(last)
        lines = code_of(cells_source(cells, index)).splitlines()
        for node in shown:
            text = lines[node.lineno - 1].strip() if node.lineno <= len(lines) else ""
            findings.append(Finding(chapter, index, node.lineno, text))
    return findings


def cells_source(cells: list[tuple[int, str]], index: int) -> str:
    return dict(cells)[index]


def notebook_code_cells(path: Path) -> list[tuple[int, str]]:
    notebook = json.loads(path.read_text(encoding="utf-8"))
    return [(index, "".join(cell["source"])) for index, cell in enumerate(notebook["cells"])
            if cell["cell_type"] == "code"]


def notebook_shown_checks(path: Path) -> list[Finding]:
    return shown_checks(notebook_code_cells(path), path.name)
