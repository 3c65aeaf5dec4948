"""MyST turned into the plain Markdown that every notebook front end shows as it is meant.

The student notebooks are read in JupyterLab with or without a MyST extension, in VS Code and
in Colab, which know CommonMark, GitHub's tables and ``$…$`` math, and no MyST. So

- ``{exercise}`` becomes a heading with the exercise's number, ``### Exercise 5.2: Title``;
- admonitions become quotes with their title in bold, ``{container}`` its content, a
  definition list a bullet list, and targets ``(label)=`` and ``%`` comments disappear;
- ``{eq}`` becomes the paper's number, ``(14*)``, and a labelled display gets it as ``\\tag``;
- ``{ref}`` and ``{numref}`` become the text they show in the book (``Exercise 3.2``, the
  section's title), ``{doc}`` the page's title, ``{cite}`` the author and year
  (``(Park et al. 2009)``), with the full references listed at the end of the notebook;
- math stays math.

Anything else MyST (a role or a directive this module does not know) is refused with a
:class:`PlainMarkdownError`, so that nothing reaches a student half converted.
"""

from __future__ import annotations

import importlib.util
import re
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from _support.numbering import NumberedExercise, book_exercises

ROLE = re.compile(r"\{(?P<role>[a-zA-Z][\w:+-]*)\}`(?P<content>[^`]*)`")
DIRECTIVE = re.compile(r"^(?P<indent>\s*)(?P<fence>`{3,}|:{3,})\{(?P<name>[\w-]+)\}\s*(?P<arg>.*)$")
CODE_FENCE = re.compile(r"^(?P<indent>\s*)(?P<fence>`{3,}|~{3,})")
TARGET = re.compile(r"^\s*\((?P<label>[\w.:-]+)\)=\s*$")
HEADING = re.compile(r"^#{1,6}\s+(?P<title>.+?)\s*#*\s*$")
CLOSING_MATH = re.compile(r"\$\$\s*\((?P<label>[\w.:-]+)\)\s*$")
OPTION_LABEL = re.compile(r"^\s*:label:\s*(?P<label>\S+)\s*$")
EXPLICIT = re.compile(r"^(?P<text>.*?)\s*<(?P<target>[^<>]+)>$", re.DOTALL)
ADMONITIONS = {"note", "tip", "hint", "important", "warning", "caution", "attention", "danger",
               "error", "seealso", "admonition", "dropdown"}
TRANSPARENT = {"container", "div", "margin", "sidebar", "epigraph", "card"}


class PlainMarkdownError(ValueError):
    """A piece of MyST that has no plain Markdown form here (an unknown role or label)."""


def _paper_number():
    """The book's rule for an equation's printed number (``book/_ext/paper_equations.py``)."""
    path = Path(__file__).resolve().parents[1] / "_ext" / "paper_equations.py"
    spec = importlib.util.spec_from_file_location("_wristbook_paper_equations", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.paper_number


def _authors(entry) -> str:
    people = entry.persons.get("author", [])
    last = [" ".join(person.last_names) for person in people]
    if len(last) > 2:
        return f"{last[0]} et al."
    return " and ".join(last) or "Anon."


def _reference(entry) -> str:
    people = entry.persons.get("author", [])
    names = ", ".join(" ".join(p.last_names) + ", " + " ".join(f"{n[0]}." for n in
                      p.first_names + p.middle_names) for p in people)
    fields = entry.fields
    where = fields.get("journal") or fields.get("booktitle") or fields.get("publisher", "")
    title = str(fields.get("title", "")).replace("{", "").replace("}", "")
    return f"{names} ({fields.get('year', 'n.d.')}). *{title}*. {where}".rstrip(". ") + "."


@dataclass
class References:
    """What the book's roles resolve to: equations, exercises, sections, pages, citations."""

    exercises: dict[str, NumberedExercise]
    sections: dict[str, str]
    pages: dict[str, str]
    citations: dict[str, tuple[str, str]]  # key: (author and year, full reference)
    cited: list[str] = field(default_factory=list)

    @classmethod
    def from_book(cls, book: Path) -> References:
        book = Path(book)
        sections: dict[str, str] = {}
        pages: dict[str, str] = {}
        for path in sorted(book.glob("*.ipynb")) + sorted(book.glob("*.md")):
            if path.suffix == ".ipynb":
                cells = nbformat.read(path, as_version=4).cells
                texts = [c.source for c in cells if c.cell_type == "markdown"]
            else:
                texts = [path.read_text()]
            lines = "\n".join(texts).splitlines()
            title = next((m["title"] for m in map(HEADING.match, lines) if m), path.stem)
            pages[path.stem] = title
            for i, line in enumerate(lines):
                target = TARGET.match(line)
                following = next((rest for rest in lines[i + 1:] if rest.strip()), "")
                if target and HEADING.match(following):
                    sections[target["label"]] = HEADING.match(following)["title"]
        citations = {}
        bib = book / "references.bib"
        if bib.is_file():
            from pybtex.database import parse_file

            for key, entry in parse_file(str(bib)).entries.items():
                year = entry.fields.get("year", "n.d.")
                citations[key] = (f"{_authors(entry)} {year}", _reference(entry))
        return cls(book_exercises(book), sections, pages, citations)

    def start_notebook(self) -> None:
        self.cited = []

    # --- roles ---------------------------------------------------------------------------

    def role(self, name: str, content: str, equation) -> str:
        content = " ".join(content.split())
        explicit = EXPLICIT.match(content)
        text, target = (explicit["text"], explicit["target"]) if explicit else ("", content)
        if name == "eq":
            number = equation(target)
            if number is None:
                raise PlainMarkdownError(f"{{eq}}`{content}`: not a paper equation's label")
            return text or f"({number})"
        if name == "math":
            return f"${content}$"
        if name in ("ref", "numref"):
            return self._ref(name, text, target)
        if name == "doc":
            page = Path(target).stem
            if not text and page not in self.pages:
                raise PlainMarkdownError(f"{{doc}}`{content}`: no such page in the book")
            return text or self.pages[page]
        if name.startswith("cite"):
            return self._cite(name, content)
        raise PlainMarkdownError(f"the role {{{name}}} has no plain Markdown form here")

    def _ref(self, name: str, text: str, target: str) -> str:
        exercise = self.exercises.get(target)
        if exercise is not None:
            if name == "numref" and text:
                return text.replace("%s", exercise.number).replace("{number}", exercise.number)
            return text or f"Exercise {exercise.number}"
        if text:
            return text
        if target in self.sections:
            return self.sections[target]
        raise PlainMarkdownError(f"{{{name}}}`{target}`: no exercise or section has this label")

    def _cite(self, name: str, content: str) -> str:
        keys = [key.strip() for key in content.split(",") if key.strip()]
        missing = [key for key in keys if key not in self.citations]
        if missing:
            raise PlainMarkdownError(f"{{{name}}}: {missing} not in the book's references.bib")
        self.cited += [key for key in keys if key not in self.cited]
        if name in ("cite:t", "cite:ts"):
            return "; ".join(self._textual(key) for key in keys)
        return "(" + "; ".join(self.citations[key][0] for key in keys) + ")"

    def _textual(self, key: str) -> str:
        author, year = self.citations[key][0].rsplit(" ", 1)
        return f"{author} ({year})"

    def bibliography(self) -> str | None:
        """A Markdown list of the works cited since :meth:`start_notebook`, or ``None``."""
        if not self.cited:
            return None
        items = sorted(self.citations[key][1] for key in self.cited)
        return "## References\n\n" + "\n".join(f"- {item}" for item in items)


# --- blocks -------------------------------------------------------------------------------


def _options(lines: list[str], start: int) -> int:
    """Index of the first body line after a directive's ``:key: value`` or ``---`` options."""
    i = start
    if i < len(lines) and lines[i].strip() == "---":
        i += 1
        while i < len(lines) and lines[i].strip() != "---":
            i += 1
        return i + 1
    while i < len(lines) and re.match(r"^\s*:[\w-]+:", lines[i]):
        i += 1
    return i


def _closing(lines: list[str], start: int, fence: str) -> int:
    """Index of the line that closes a fence opened with ``fence``."""
    for i in range(start, len(lines)):
        stripped = lines[i].strip()
        if stripped and set(stripped) == {fence[0]} and len(stripped) >= len(fence):
            return i
    raise PlainMarkdownError(f"a block opened with {fence} is never closed")


class _Converter:
    def __init__(self, refs: References, equation):
        self.refs, self.equation = refs, equation

    def convert(self, source: str) -> str:
        return "\n".join(self.block(source.splitlines())).strip("\n")

    def block(self, lines: list[str]) -> list[str]:
        out: list[str] = []
        prose: list[str] = []
        i = 0
        while i < len(lines):
            line = lines[i]
            directive, code = DIRECTIVE.match(line), CODE_FENCE.match(line)
            if directive or code:
                out += self.prose(prose)
                prose = []
                fence = (directive or code)["fence"]
                end = _closing(lines, i + 1, fence)
                if directive:
                    first = min(_options(lines, i + 1), end)
                    out += self.directive(directive["name"], directive["arg"].strip(),
                                          lines[i + 1:first], lines[first:end])
                else:
                    out += lines[i:end + 1]
                i = end + 1
                continue
            prose.append(line)
            i += 1
        return out + self.prose(prose)

    def directive(self, name: str, arg: str, options: list[str], body: list[str]) -> list[str]:
        inner = self.block(body)
        if name == "exercise":
            label = next((m["label"] for m in map(OPTION_LABEL.match, options) if m), None)
            exercise = self.refs.exercises.get(label or "")
            if exercise is None:
                raise PlainMarkdownError(f"the exercise {arg!r} ({label}) is not in the book")
            title = self.inline(arg)
            return ["", f"### Exercise {exercise.number}: {title}", "", *inner, ""]
        if name in ADMONITIONS:
            title = self.inline(arg) if arg else name.capitalize()
            quoted = [f"> {line}" if line.strip() else ">" for line in inner]
            return ["", f"> **{title}**", ">", *quoted, ""]
        if name in TRANSPARENT:
            return ["", *inner, ""]
        if name == "math":
            return ["", "$$", *body, "$$", ""]
        if name in ("figure", "image"):
            caption = " ".join(line.strip() for line in inner if line.strip())
            return ["", f"![{caption}]({arg})", ""]
        raise PlainMarkdownError(f"the directive {{{name}}} has no plain Markdown form here")

    def prose(self, lines: list[str]) -> list[str]:
        out: list[str] = []
        in_math = False
        for line in lines:
            if TARGET.match(line) or (not in_math and re.match(r"^%", line)):
                continue
            closing = CLOSING_MATH.search(line)
            if closing and (in_math or line.count("$$") >= 2):
                number = self.equation(closing["label"])
                tag = f"\\tag{{{number}}} " if number else ""
                line = line[:closing.start()] + tag + "$$"
            if line.strip().startswith(": ") and out and out[-1].strip():
                line = f"- {out.pop().strip()}: {line.strip()[2:]}"  # a definition list
            out.append(line)
            in_math ^= line.count("$$") % 2 == 1
        return self.inline("\n".join(out)).split("\n") if out else []

    def inline(self, text: str) -> str:
        def replace(match: re.Match) -> str:
            return self.refs.role(match["role"], match["content"], self.equation)

        return ROLE.sub(replace, text)


def plain_notebook(notebook: nbformat.NotebookNode, refs: References) -> nbformat.NotebookNode:
    """The notebook with every markdown cell in plain Markdown (changed in place and returned),
    the works it cites listed in a last cell."""
    converter = _Converter(refs, _paper_number())
    refs.start_notebook()
    for cell in notebook.cells:
        if cell.cell_type == "markdown":
            cell.source = converter.convert(cell.source)
    bibliography = refs.bibliography()
    if bibliography:
        notebook.cells.append(nbformat.v4.new_markdown_cell(bibliography))
    return notebook


def myst_left(source: str) -> list[str]:
    """The MyST roles, directives and targets left in a piece of Markdown (for the tests)."""
    found = [m.group(0) for m in ROLE.finditer(source)]
    found += [line.strip() for line in source.splitlines()
              if DIRECTIVE.match(line) or TARGET.match(line)]
    found += [m.group(0) for m in CLOSING_MATH.finditer(source)]
    return found
