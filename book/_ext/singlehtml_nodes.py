"""MyST-NB's folded inputs (the ``hide-input`` tag) in the single-page HTML build.

The single-page build is the source of the PDF edition. MyST-NB registers the folded cell's
visitors for the ``html`` builder only; Sphinx lets the single-page builder fall back to them
only while no extension has registered visitors under its own name, and the book's extensions
do, so the build stopped at the first folded cell ("unknown node type: HideCodeCellNode").
"""

from __future__ import annotations

from myst_nb.sphinx_ import HideCodeCellNode, depart_HideCellInput, visit_HideCellInput


def setup(app):
    app.registry.add_translation_handlers(
        HideCodeCellNode, singlehtml=(visit_HideCellInput, depart_HideCellInput))
    return {"parallel_read_safe": True, "parallel_write_safe": True}
