"""Execute the chapters into the build's cache, several at once; the build then reads them.

Jupyter Book 1 executes one chapter after another (MyST-NB runs notebooks in parallel only
under ``sphinx-build -j``, which ``jupyter-book build`` does not offer). This runs every chapter
that the cache does not hold yet in a pool of kernels, exactly as MyST-NB's ``cache`` mode
would (jupyter-cache's ``single_nb_execution``, the chapter's folder as working directory, the
``timeout`` of ``_config.yml``, no errors allowed), and stores each executed chapter in the same
jupyter-cache; the build that follows finds every chapter there by the hash of its code and
kernel, and executes none again. A chapter whose cell raises is not stored: the command prints
its traceback and fails, and so does ``make test``, as nbval would.

When the cache is complete, the command leaves a stamp in it: the hashes of ``_config.yml``
and of every chapter's bytes, and the cache records they matched. A warm ``make book`` whose
files hash the same and whose records are all still there stops at that comparison (a few
milliseconds), without importing nbformat and jupyter-cache or reading the chapters (about
2.5 s of CPU, most of it the import of jsonschema's IRI grammar).

Usage: ``python -m _support.execute [--jobs N] ROOT`` (ROOT holds ``_config.yml``).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

#: In the cache folder, so that it goes when the cache is cleared.
STAMP = "wristbook-complete.json"


def _settings(root: Path) -> tuple[Path, int]:
    """The cache folder and the cell timeout of the book's ``_config.yml``."""
    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    execute = config.get("execute", {})
    return root / execute.get("cache", "_build/.jupyter_cache"), int(execute.get("timeout", 30))


def _hashes(root: Path, chapters: list[Path]) -> dict[str, str]:
    """The SHA-256 of the config's and of every chapter's bytes, by path under ``root``."""
    files = [root / "_config.yml", *chapters]
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in files}


def _complete(folder: Path, hashes: dict[str, str]) -> bool:
    """Whether the stamp says the cache was complete for these very files, and the cache
    records it names are all still there (a cleared or pruned cache is checked afresh)."""
    try:
        stamp = json.loads((folder / STAMP).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return stamp.get("files") == hashes and all(
        (folder / "executed" / key / "base.ipynb").is_file() for key in stamp["records"])


def _run(path: str, timeout: int):
    """Execute one chapter in a fresh kernel, in its own folder (a pool worker)."""
    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    notebook = nbformat.read(path, as_version=4)
    result = single_nb_execution(notebook, cwd=str(Path(path).parent), timeout=timeout,
                                 allow_errors=False)
    return path, notebook, result.time, result.exc_string if result.err else None


def execute(root: Path, chapters: list[Path], jobs: int) -> list[str]:
    """Execute the chapters the cache lacks, ``jobs`` at a time, longest first; return the
    names of those that failed (their tracebacks printed to stderr). Stamp a complete cache."""
    folder, timeout = _settings(root)
    hashes = _hashes(root, chapters)
    if _complete(folder, hashes):
        print(f"every chapter is in the cache as it is now ({STAMP}): nothing to execute")
        return []
    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    cache = get_cache(str(folder))
    (folder / STAMP).unlink(missing_ok=True)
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
    if not failed:
        records = [cache.match_cache_notebook(nbformat.read(p, as_version=4)).hashkey
                   for p in chapters]
        (folder / STAMP).write_text(json.dumps({"files": hashes, "records": records}),
                                    encoding="utf-8")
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
