"""The learning objectives of every chapter, collected from the chapters for the instructors.

A Sphinx extension with one directive, ``{chapter-objectives}``: for each chapter of
``_toc.yml`` with a list of objectives in its opening cell (the bullet list after "In this
chapter you will learn", "You will learn" or "What you will learn here"), the chapter's number,
its title linked, and the list as the chapter states it. A chapter without such a list is
named with a warning, so that the instructors' page cannot silently miss one.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat

from _support.numbering import chapter_numbers

INTRO = re.compile(r"(you will learn(?: here)?|what you will learn here)\**\s*:?\s*$", re.I)
TITLE = re.compile(r"^#\s+(?P<title>.+)$", re.M)


def objectives(notebook: nbformat.NotebookNode) -> list[str]:
    """The bullet items (MyST, as written) that follow "you will learn" in the first cells."""
    markdown = [c.source for c in notebook.cells[:3] if c.cell_type == "markdown"]
    lines = "\n".join(markdown).splitlines()
    start = next((i for i, line in enumerate(lines) if INTRO.search(line)), None)
    if start is None:
        return []
    items: list[str] = []
    for line in lines[start + 1:]:
        if line.startswith("- "):
            items.append(line[2:])
        elif items and line.startswith("  ") and line.strip():
            items[-1] += " " + line.strip()
        elif items or line.strip():
            break
    return items


def chapters_objectives(root: Path, toc: Path) -> list[tuple[int, str, str, list[str]]]:
    """(number, document name, title, objectives) of every notebook chapter of ``toc``."""
    found = []
    for name, number in chapter_numbers(toc).items():
        path = Path(root) / f"{name}.ipynb"
        if path.is_file():
            notebook = nbformat.read(path, as_version=4)
            first = notebook.cells[0].source if notebook.cells else ""
            title = TITLE.search(first)
            found.append((number, name, title["title"] if title else name, objectives(notebook)))
    return found


def _directive():
    from docutils import nodes
    from docutils.statemachine import StringList
    from sphinx.util import logging
    from sphinx.util.docutils import SphinxDirective

    from _support.numbering import _toc_path

    logger = logging.getLogger(__name__)

    class ChapterObjectives(SphinxDirective):
        """``{chapter-objectives}``: every chapter's learning objectives, from the chapter."""

        def run(self):
            toc = _toc_path(self.env.app)
            here = Path(self.env.docname).parent
            text: list[str] = []
            for number, name, title, items in chapters_objectives(self.env.srcdir, toc):
                self.env.note_dependency(str(Path(self.env.srcdir) / f"{name}.ipynb"))
                if not items:
                    logger.warning("chapter %s has no list of objectives after 'In this "
                                   "chapter you will learn'", name, location=self.get_location())
                link = Path(name).relative_to(here) if here != Path() else Path(name)
                text += [f"**{number}. [{title}]({link}.ipynb)**", ""]
                text += [f"- {item}" for item in items] + [""]
            container = nodes.container(classes=["chapter-objectives"])
            self.state.nested_parse(StringList(text, source=self.env.docname), 0, container)
            return [container]

    return ChapterObjectives


def setup(app) -> dict:
    app.add_directive("chapter-objectives", _directive())
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
