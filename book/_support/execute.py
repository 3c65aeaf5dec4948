"""Execute the chapters into the build's cache, several at once; the build then reads them.

Jupyter Book 1 executes one chapter after another (MyST-NB runs notebooks in parallel only
under ``sphinx-build -j``, which ``jupyter-book build`` does not offer). This runs every chapter
that the cache does not hold yet in a pool of kernels, exactly as MyST-NB's ``cache`` mode
would (jupyter-cache's ``single_nb_execution``, the chapter's folder as working directory, the
``timeout`` of ``_config.yml``, no errors allowed), and stores each executed chapter in the same
jupyter-cache; the build that follows finds every chapter there by the hash of its code and
kernel, and executes none again. A chapter whose cell raises is not stored: the command prints
its traceback and fails, and so does ``make test``, as nbval would.

Usage: ``python -m _support.execute [--jobs N] ROOT`` (ROOT holds ``_config.yml``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import nbformat
import yaml


def _settings(root: Path) -> tuple[Path, int]:
    """The cache folder and the cell timeout of the book's ``_config.yml``."""
    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    execute = config.get("execute", {})
    return root / execute.get("cache", "_build/.jupyter_cache"), int(execute.get("timeout", 30))


def _run(path: str, timeout: int) -> tuple[str, nbformat.NotebookNode, float, str | None]:
    """Execute one chapter in a fresh kernel, in its own folder (a pool worker)."""
    from jupyter_cache.executors.utils import single_nb_execution

    notebook = nbformat.read(path, as_version=4)
    result = single_nb_execution(notebook, cwd=str(Path(path).parent), timeout=timeout,
                                 allow_errors=False)
    return path, notebook, result.time, result.exc_string if result.err else None


def execute(root: Path, chapters: list[Path], jobs: int) -> list[str]:
    """Execute the chapters the cache lacks, ``jobs`` at a time, longest first; return the
    names of those that failed (their tracebacks printed to stderr)."""
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    folder, timeout = _settings(root)
    cache = get_cache(str(folder))
    todo = []
    for path in chapters:
        try:
            cache.match_cache_notebook(nbformat.read(path, as_version=4))
        except KeyError:
            todo.append(path)
    # The largest chapters first, so that the pool does not end on one long chapter alone.
    todo.sort(key=lambda p: p.stat().st_size, reverse=True)
    failed = []
    with ProcessPoolExecutor(max_workers=max(1, min(jobs, len(todo)))) as pool:
        runs = [pool.submit(_run, str(path), timeout) for path in todo]
        for run in runs:
            path, notebook, seconds, error = run.result()
            name = Path(path).name
            if error is not None:
                print(f"{name} failed:\n{error}", file=sys.stderr)
                failed.append(name)
                continue
            cache.cache_notebook_bundle(
                CacheBundleIn(notebook, path, data={"execution_seconds": seconds}),
                check_validity=False, overwrite=True)
            print(f"{name} executed in {seconds:.1f} s")
    return failed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path, help="the book's root, which holds _config.yml")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="kernels at once (default: the number of cores)")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    chapters = sorted((args.root / "book").glob("*.ipynb"))
    failed = execute(args.root.resolve(), [p.resolve() for p in chapters], args.jobs)
    print(f"{len(chapters)} chapters checked in {time.perf_counter() - start:.1f} s")
    if failed:
        print(f"error: {len(failed)} chapter(s) failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
