"""What several chapters use to show their results: one definition each, beside the book.

- :data:`PAPER_RADII`, the semi-axes the paper fits to its wrist (Section 3.3), in metres;
- :func:`show`, a SymPy expression typeset in the executed page;
- :func:`markdown_table`, a table in the book's one table style (a Markdown table, which the
  notebook and the built book both show as a table);
- :func:`number`, a measured value printed to the digits it deserves, with its unit;
- :func:`central_difference` and :func:`difference_jacobian`, the numerical derivatives the
  chapters check analytic ones against.

Chapters import it as ``from _support.present import show`` (they run in ``book/``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from wristlib.synth import PAPER_RADII_M

__all__ = [
    "PAPER_RADII",
    "central_difference",
    "difference_jacobian",
    "markdown_table",
    "number",
    "show",
]

#: The semi-axes a, b, c of the paper's fitted wrist (Section 3.3, its Figure 3), metres.
PAPER_RADII = np.array(PAPER_RADII_M)
PAPER_RADII.setflags(write=False)


def show(expression, prefix: str = "", *, below: bool = False):
    """Typeset a SymPy expression (a matrix, an equation) in the page, after ``prefix`` (TeX).

    With ``below`` the expression starts a line of its own under ``prefix``, for one that
    needs the column's whole width.
    """
    import sympy as sp
    from IPython.display import Math, display

    if below:
        display(Math(rf"\begin{{aligned}}&{prefix}\\ &{sp.latex(expression)}\end{{aligned}}"))
    else:
        display(Math(prefix + sp.latex(expression)))


def _cell(value) -> str:
    # A pipe inside a cell would end it.
    return str(value).replace("|", r"\|").replace("\n", " ")


def markdown_table(header: Sequence, rows: Sequence[Sequence], align: str | None = None):
    """A Markdown table of ``rows`` under ``header``, ready for ``display``.

    ``align`` is one character per column, ``l`` or ``r`` (default: the first column left, the
    others right, as a column of numbers reads). Every row must have as many cells as the header:
    a row of another length would show the table as text.
    """
    from IPython.display import Markdown

    header = [_cell(name) for name in header]
    align = align or "l" + "r" * (len(header) - 1)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align needs one of 'l' or 'r' per column, got {align!r}")
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(":---" if a == "l" else "---:" for a in align) + "|"]
    for index, row in enumerate(rows):
        if len(row) != len(header):
            raise ValueError(
                f"row {index} has {len(row)} cells where the header has {len(header)}")
        lines.append("| " + " | ".join(_cell(value) for value in row) + " |")
    return Markdown("\n".join(lines))


def number(value: float, unit: str = "", digits: int = 3) -> str:
    """``value`` to ``digits`` significant digits, with its unit: ``number(1.75e-16, "m")``
    reads ``1.75e-16 m``, ``number(0.0005509)`` reads ``0.000551``.
    """
    value = float(value)
    text = f"{value:.{digits}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return f"{text} {unit}".strip()


def central_difference(f: Callable, x, step: float = 1e-6, direction=1.0) -> np.ndarray:
    """The derivative of ``f`` at ``x`` along ``direction`` by a central difference,
    ``(f(x + h d) - f(x - h d)) / (2 h)``, whose error shrinks as ``h²``.

    ``f`` maps an array (or a float) to an array of any shape; the result has that shape.
    """
    x = np.asarray(x, dtype=float)
    d = np.asarray(direction, dtype=float)
    return (np.asarray(f(x + step * d)) - np.asarray(f(x - step * d))) / (2 * step)


def difference_jacobian(f: Callable, x, step: float = 1e-6) -> np.ndarray:
    """The partial derivatives of ``f`` at ``x`` (shape ``(..., n)``), one central difference
    per coordinate, stacked on a new last axis: shape ``f(x).shape + (n,)``.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[-1]
    return np.stack([central_difference(f, x, step, e) for e in np.eye(n)], axis=-1)
