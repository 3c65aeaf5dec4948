"""The student HTML book: the book as the class reads it, without its solutions.

``python -m _support.student_book . _build/student/html`` builds the book from the same
chapters and the same ``_config.yml`` as ``make book``, with ``student_edition`` set. This
module is also the Sphinx extension that, with ``student_edition`` on, takes out of every page

- every solution (a ``{solution}`` or everything between ``{solution-start}`` and
  ``{solution-end}``: its text, its code cells and their outputs, figures included),
- the output of every self-check cell (cell tag ``check``), whose confirmation in the
  teacher's build prints the right answer,
- the notebooks' sources and the download button, which would hand out the teacher's chapters.

sphinx-exercise's own ``hide_solutions`` is not used: it drops the ``{solution-start}``
directive alone, and with the book's gated solutions the build then fails (sphinx-exercise
1.2.1: "departing unknown node type: solution_end_node"); the content between the gates would
be left on the page.
The chapters execute as for the teacher's book and share its execution cache.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

STUDENT_OVERRIDES = {
    "student_edition": True,
    "html_copy_source": False,
    "html_show_sourcelink": False,
}


def remove_solutions(app, doctree) -> None:
    """Take the solutions and the self-checks' outputs out of a page of the student book."""
    if not app.config.student_edition:
        return
    from docutils import nodes
    from sphinx_exercise.nodes import solution_node

    for node in list(doctree.findall(solution_node)):
        node.parent.remove(node)
    for cell in list(doctree.findall(nodes.container)):
        if "tag_check" in cell.get("classes", []):
            for output in [c for c in cell.children if "cell_output" in c.get("classes", [])]:
                cell.remove(output)


def hide_download_button(app, config) -> None:
    if config.student_edition:
        options = dict(config.html_theme_options or {})
        options["use_download_button"] = False
        config.html_theme_options = options


def setup(app) -> dict:
    app.add_config_value("student_edition", False, "env")
    app.connect("config-inited", hide_download_button)
    # before Sphinx's collectors (priority 500), so that a removed solution's images, labels
    # and text reach neither the build's files nor its search index
    app.connect("doctree-read", remove_solutions, priority=400)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}


def build(source: Path, out: Path, *, strict: bool = False, quiet: bool = False) -> int:
    """Build the student HTML book of the book in ``source`` into ``out``; Sphinx's status."""
    from jupyter_book.sphinx import build_sphinx

    source, out = Path(source).resolve(), Path(out).resolve()
    overrides = {**STUDENT_OVERRIDES, "external_toc_path": (source / "_toc.yml").as_posix(),
                 "latex_individualpages": False}
    if strict:
        overrides["nitpicky"] = True
    return build_sphinx(source, out, noconfig=True, path_config=str(source / "_config.yml"),
                        confoverrides=overrides, builder="html", doctreedir=out.parent /
                        ".doctrees", warningiserror=strict, keep_going=strict, quiet=quiet)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path, help="the book's folder (with _config.yml)")
    parser.add_argument("out", type=Path, help="where to write the HTML (_build/student/html)")
    parser.add_argument("--strict", action="store_true", help="warnings are errors (-W -n)")
    args = parser.parse_args(argv)
    if not (args.source / "_config.yml").is_file():
        print(f"error: no _config.yml in {args.source}", file=sys.stderr)
        return 2
    status = build(args.source, args.out, strict=args.strict)
    return int(status) if isinstance(status, int) else 1


if __name__ == "__main__":
    raise SystemExit(main())
