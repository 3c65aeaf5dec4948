"""The chapters executed into the build's cache (``make notebooks``, ``make book``)."""

from __future__ import annotations

from pathlib import Path

import nbformat
from _support.execute import STAMP, main
from jupyter_cache import get_cache


def _toy_root(root: Path) -> None:
    """A book root with a chapter that runs (reading a file beside it) and one that raises."""
    (root / "_config.yml").write_text(
        "execute:\n  execute_notebooks: cache\n  cache: _build/.jupyter_cache\n  timeout: 120\n")
    book = root / "book"
    book.mkdir()
    (book / "beside.txt").write_text("21")
    cells = {
        "good": ["from pathlib import Path\nx = 2 * int(Path('beside.txt').read_text())",
                 "print(x)"],
        "bad": ["y = 1", "assert y == 2, 'y is not 2'", "print('never reached')"],
    }
    for name, sources in cells.items():
        notebook = nbformat.v4.new_notebook(
            cells=[nbformat.v4.new_code_cell(source) for source in sources])
        notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                           "language": "python"}
        nbformat.write(notebook, book / f"{name}.ipynb")


def test_a_cell_that_raises_fails_and_the_rest_is_cached_for_the_build(tmp_path, capsys):
    _toy_root(tmp_path)
    assert main([str(tmp_path), "--jobs", "2"]) == 1
    captured = capsys.readouterr()
    assert "bad.ipynb failed" in captured.err and "y is not 2" in captured.err
    assert "chapter(s) failed: bad.ipynb" in captured.err
    assert "good.ipynb executed" in captured.out
    cache = get_cache(str(tmp_path / "_build" / ".jupyter_cache"))
    # The build looks a chapter up by its code and kernel, as MyST-NB's cache mode does.
    good = nbformat.read(tmp_path / "book" / "good.ipynb", as_version=4)
    _, merged = cache.merge_match_into_notebook(good)
    assert merged.cells[1].outputs[0]["text"] == "42\n", "executed in the chapter's folder"
    bad = nbformat.read(tmp_path / "book" / "bad.ipynb", as_version=4)
    assert len(cache.list_cache_records()) == 1, "a failed chapter is not cached"
    try:
        cache.match_cache_notebook(bad)
    except KeyError:
        pass
    else:
        raise AssertionError("the failed chapter was cached: the build would not run it")
    # Fixed, the failing chapter alone runs again; the cached one is not executed twice.
    bad.cells[0].source = "y = 2"
    nbformat.write(bad, tmp_path / "book" / "bad.ipynb")
    assert main([str(tmp_path), "--jobs", "2"]) == 0
    out = capsys.readouterr().out
    assert "bad.ipynb executed" in out and "good.ipynb" not in out
    assert len(cache.list_cache_records()) == 2
    # Complete, the cache is stamped: the next run stops at the stamp and executes nothing.
    assert (tmp_path / "_build" / ".jupyter_cache" / STAMP).is_file()
    assert main([str(tmp_path)]) == 0
    assert "nothing to execute" in capsys.readouterr().out
    # A changed chapter is executed again, and only it.
    good.cells[1].source = "print(x + 1)"
    nbformat.write(good, tmp_path / "book" / "good.ipynb")
    assert main([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "good.ipynb executed" in out and "bad.ipynb" not in out
    _, merged = cache.merge_match_into_notebook(good)
    assert merged.cells[1].outputs[0]["text"] == "43\n"
    # A record gone from the cache (pruned, or removed by hand) is seen despite the stamp.
    cache.remove_cache(cache.match_cache_notebook(bad).pk)
    assert main([str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "bad.ipynb executed" in out and "good.ipynb" not in out
