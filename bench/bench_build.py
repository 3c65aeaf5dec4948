"""The cold build of the book against its floor, and the warm rebuild.

The builds run in a temporary clone of the repository's committed state with this checkout's
``.venv``, so they measure the book and not the installation of its packages:

- ``book_build``: the warm rebuild (nothing changed, everything cached) against the cold one;
- ``book_parallel_execution``: the cold build of ``make book`` (the chapters executed into the
  cache one per core first, by ``book/_support/execute.py``) against the cold build in which
  jupyter-book executes them itself, one after another;
- ``book_cold_vs_floor``: the cold build (every chapter executed, empty cache) against its
  floor, the same build with execution off plus every chapter's floor (a fresh kernel and
  the chapter's imports, from :mod:`bench.bench_chapters` in the same run, or measured here
  when that did not run). The target is at most 2 x the floor: ``ratio = floor / cold``;
  the cold build is ``make book``'s.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _build(source: Path, jobs: int | None = None) -> float:
    """``make book``: the chapters the cache lacks executed ``jobs`` at a time (the default:
    one per core; none with ``jobs=0``, which leaves them to jupyter-book, one after another),
    then the build."""
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    start = time.perf_counter()
    if jobs != 0:
        env = {**os.environ, "PYTHONPATH": str(source / "book")}
        subprocess.run([sys.executable, "-m", "_support.execute", ".",
                        *(["--jobs", str(jobs)] if jobs else [])], cwd=source, check=True,
                       env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    subprocess.run([str(jupyter_book), "build", ".", "-q"], cwd=source, check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def _execution_off(clone: Path) -> None:
    config = clone / "_config.yml"
    text = config.read_text(encoding="utf-8")
    config.write_text(text.replace("execute_notebooks: cache", "execute_notebooks: \"off\""),
                      encoding="utf-8")


def run() -> dict:
    from bench import bench_chapters

    with tempfile.TemporaryDirectory(prefix="wristbook-bench-") as tmp:
        clone = Path(tmp) / "book"
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        cold = _build(clone)
        warm = _build(clone)
        shutil.rmtree(clone / "_build", ignore_errors=True)
        serial = _build(clone, jobs=0)
        shutil.rmtree(clone / "_build", ignore_errors=True)
        _execution_off(clone)
        no_execution = _build(clone, jobs=0)
        shutil.rmtree(clone / "_build", ignore_errors=True)
    chapter_floors = bench_chapters.floors()
    if not chapter_floors:
        bench_chapters.run()
        chapter_floors = bench_chapters.floors()
    floor = no_execution + sum(chapter_floors.values())
    return {
        "book_cold_vs_floor": {
            "ours_s": cold,
            "peer_s": floor,
            "ratio": floor / cold,
            "peer": "floor: the build with execution off + every chapter's floor",
            "note": f"cold {cold:.1f} s = {cold / floor:.2g} x the floor {floor:.1f} s (build "
                    f"without execution {no_execution:.1f} s + {len(chapter_floors)} chapter "
                    f"floors {sum(chapter_floors.values()):.1f} s); target 2 x",
        },
        "book_parallel_execution": {
            "ours_s": cold,
            "peer_s": serial,
            "ratio": serial / cold,
            "peer": "cold build with jupyter-book executing the chapters one after another",
            "note": f"ours = make book's cold build, the chapters executed {os.cpu_count()} at a "
                    "time into the cache first (book/_support/execute.py); ratio = serial / ours",
        },
        "book_build": {
            "ours_s": warm,
            "peer_s": cold,
            "ratio": cold / warm,
            "peer": "cold build (every chapter executed, empty cache)",
            "note": "ours = warm rebuild of the same clone, nothing changed; ratio = cold / warm",
        }
    }


if __name__ == "__main__":
    for name, entry in run().items():
        print(f"{name}: cold {entry['peer_s']:.1f} s, warm {entry['ours_s']:.1f} s, "
              f"ratio {entry['ratio']:.1f}")
