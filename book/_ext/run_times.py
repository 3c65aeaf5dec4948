"""The table of how long each chapter took to execute, as a reader of the book reads it.

MyST-NB's ``{nb-exec-table}`` prints its execution method (``cache``, an internal of the build)
and a status as an emoji that the book's fonts may not have (a blank box). This post-transform
runs just before MyST-NB's own and writes the table in words: the chapter, its run time, and
whether it ran (or the error it stopped at).
"""

from __future__ import annotations

import posixpath

from docutils import nodes
from myst_nb.ext.execution_tables import ExecutionStatsNode
from myst_nb.sphinx_ import NbMetadataCollector
from sphinx.addnodes import pending_xref
from sphinx.application import Sphinx
from sphinx.transforms.post_transforms import SphinxPostTransform

HEADER = ("Chapter", "Run time (s)", "Result")


def outcome(data: dict) -> str:
    """``ran`` for a chapter that executed without error, else what stopped it."""
    if data.get("succeeded"):
        return "ran"
    error = (data.get("error") or "").strip().splitlines()
    return "failed" + (f": {error[-1]}" if error else "")


def run_time(data: dict) -> str:
    seconds = data.get("runtime")
    return "–" if seconds is None else f"{seconds:.1f}"


def _row(cells: list[nodes.Node]) -> nodes.row:
    row = nodes.row()
    for cell in cells:
        paragraph = nodes.paragraph()
        paragraph += cell
        row += nodes.entry("", paragraph)
    return row


def run_time_table(docname: str, metadata: dict) -> nodes.table:
    """A three-column table, one row per executed chapter, in the order of their names."""
    table = nodes.table(classes=["colwidths-auto", "run-times"])
    group = nodes.tgroup(cols=len(HEADER))
    table += group
    group += [nodes.colspec(colwidth=1) for _ in HEADER]
    head = nodes.thead()
    head += _row([nodes.Text(name) for name in HEADER])
    body = nodes.tbody()
    for name in sorted(metadata):
        data = metadata[name].get("exec_data")
        if not data:
            continue
        link = pending_xref(refdoc=docname, reftype="doc", refdomain="std", refexplicit=False,
                            reftarget=posixpath.relpath(name, posixpath.dirname(docname)),
                            refwarn=True, classes=["xref", "doc"])
        link += nodes.inline(text=name)
        body += _row([link, nodes.Text(run_time(data)), nodes.Text(outcome(data))])
    group += [head, body]
    return table


class RunTimeTable(SphinxPostTransform):
    """Replace MyST-NB's execution-statistics placeholder before MyST-NB does (priority 8)."""

    default_priority = 7

    def run(self, **kwargs) -> None:
        metadata = NbMetadataCollector.get_doc_data(self.env)
        for node in list(self.document.findall(ExecutionStatsNode)):
            node.replace_self(run_time_table(self.env.docname, metadata))


def setup(app: Sphinx) -> dict:
    app.add_post_transform(RunTimeTable)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
