"""Each chapter's execution against its floor: a fresh kernel running only its imports.

``run()`` executes every chapter of ``book/`` as the build does (a fresh kernel, working
directory ``book/``) and, in the same run, its floor: a notebook of one cell holding the
chapter's import statements (every ``import`` and ``from ... import`` of its code cells), in a
fresh kernel. Both times include starting the kernel. The target of the chapters is at most
2.5 times the floor; ``ratio = floor / chapter``, so 0.4 or more meets it.

:func:`floors` keeps the floors of this run for the cold-build entry of :mod:`bench.bench_build`.
"""

from __future__ import annotations

import ast
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

BOOK = Path(__file__).resolve().parents[1] / "book"
TARGET = 2.5
_FLOORS: dict[str, float] = {}


def imports_of(notebook) -> str:
    """The import statements of a notebook's code cells, in order, as one cell's source."""
    lines = []
    for cell in notebook.cells:
        if cell.cell_type != "code":
            continue
        source = "\n".join(line for line in cell.source.splitlines()
                           if not line.lstrip().startswith(("%", "!")))
        try:
            tree = ast.parse(source)
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                lines.append(ast.unparse(node))
    return "\n".join(dict.fromkeys(lines))


def _execute(notebook) -> float:
    start = time.perf_counter()
    NotebookClient(notebook, timeout=900, record_timing=True,
                   resources={"metadata": {"path": str(BOOK)}}).execute()
    return time.perf_counter() - start


def slowest_cells(notebook, count: int = 4) -> list[dict]:
    """Where an executed notebook's time went: its slowest code cells (index, s, first line)."""
    from datetime import datetime

    timed = []
    for index, cell in enumerate(notebook.cells):
        timing = cell.get("metadata", {}).get("execution", {})
        begin, end = timing.get("iopub.execute_input"), timing.get("shell.execute_reply")
        if cell.cell_type != "code" or not (begin and end):
            continue
        seconds = (datetime.fromisoformat(end.replace("Z", "+00:00"))
                   - datetime.fromisoformat(begin.replace("Z", "+00:00"))).total_seconds()
        first = next((line for line in cell.source.splitlines()
                      if line.strip() and not line.lstrip().startswith("#")), "")
        timed.append({"cell": index, "s": round(seconds, 2), "first_line": first[:80]})
    return sorted(timed, key=lambda c: -c["s"])[:count]


def floors() -> dict[str, float]:
    """The floors measured by the last :func:`run` of this process (chapter name -> s)."""
    return dict(_FLOORS)


def run() -> dict:
    results = {}
    for path in sorted(BOOK.glob("*.ipynb")):
        notebook = nbformat.read(path, as_version=4)
        floor_nb = nbformat.v4.new_notebook()
        floor_nb.cells = [nbformat.v4.new_code_cell(imports_of(notebook))]
        floor_nb.metadata = notebook.metadata
        floor = _execute(floor_nb)
        chapter = _execute(notebook)
        _FLOORS[path.stem] = floor
        met = "meets" if chapter <= TARGET * floor else "misses"
        results[f"chapter_{path.stem}"] = {
            "ours_s": chapter, "peer_s": floor, "ratio": floor / chapter,
            "peer": "floor: fresh kernel + the chapter's imports",
            "slowest_cells": slowest_cells(notebook),
            "note": f"chapter {chapter:.1f} s = {chapter / floor:.2g} x its floor "
                    f"{floor:.1f} s; {met} the target of {TARGET} x",
        }
    return results


if __name__ == "__main__":
    for key, entry in run().items():
        print(key, entry["note"])
